//! The rows of an existing diagnostics file, kept instead of recomputed. A diagnostics row is a
//! pure function of its identity (model, params, seed and, on the ladder, the rung and its
//! dataset's fingerprint), like a trial row of `results.csv`; a reproduction whose models did
//! not change rewrites the file from these rows in milliseconds, and `reproduce --check`
//! recomputes every row into an empty directory.

use std::collections::HashMap;
use std::path::Path;

/// The rows of `path` by `key(columns)`, as text (empty when the file is missing, unreadable,
/// has another header or a malformed row from there on: those rows are then recomputed).
pub fn rows(path: &Path, header: &str, key: impl Fn(&[&str]) -> String) -> HashMap<String, String> {
    let Ok(mut r) = csv::ReaderBuilder::new().has_headers(true).from_path(path) else { return HashMap::new() };
    if r.headers().map(|h| h.iter().collect::<Vec<_>>().join(",")).ok().as_deref() != Some(header) {
        return HashMap::new();
    }
    r.records()
        .map_while(|rec| rec.ok())
        .map(|rec| {
            let cols: Vec<&str> = rec.iter().collect();
            (key(&cols), cols.join(","))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_are_kept_by_identity_and_a_foreign_header_keeps_none() {
        let dir = std::env::temp_dir().join(format!("resbench-diag-cache-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("d.csv");
        std::fs::write(&p, "model,params,seed,mc\nesn,units=10,1,0.5\n\"lsm\",n_exc=4,1,0.25\n").unwrap();
        let r = rows(&p, "model,params,seed,mc", |c| c[..3].join(","));
        assert_eq!(r.len(), 2);
        assert_eq!(r["esn,units=10,1"], "esn,units=10,1,0.5");
        // a quoted field reads as its value, and the row is rewritten as the writer writes it
        assert_eq!(r["lsm,n_exc=4,1"], "lsm,n_exc=4,1,0.25");
        assert!(rows(&p, "model,params,seed,mc,extra", |c| c[0].to_string()).is_empty(), "another header: recompute all");
        assert!(rows(&dir.join("missing.csv"), "model", |c| c[0].to_string()).is_empty());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
