//! Compare two runs' files (`resbench reproduce --check`): results rows matched by trial key and
//! compared field by field (each field byte for byte), and derived CSV tables compared record by
//! record with the measured columns (wall-clock times) left out; both read through
//! `crate::csv_io`.

use std::collections::BTreeMap;
use std::path::Path;

use crate::csv_io::{Rows, Trim};
use crate::error::{Error, Result};

/// Columns that hold measured times (never part of the determinism contract).
pub const MEASURED_COLUMNS: [&str; 2] = ["time_per_sample_us", "train_time_s"];

/// How two results files compare.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Comparison {
    /// Trials in both with identical rows.
    pub matched: usize,
    /// Keys in both whose rows differ, with the names of the differing columns.
    pub differing: Vec<(String, Vec<String>)>,
    /// Keys only in the reference (committed) file.
    pub only_reference: Vec<String>,
    /// Keys only in the recomputed file.
    pub only_recomputed: Vec<String>,
}

impl Comparison {
    /// True when every trial is in both and identical.
    pub fn all_match(&self) -> bool {
        self.differing.is_empty() && self.only_reference.is_empty() && self.only_recomputed.is_empty()
    }
}

/// The header and the rows by their first field (the key), each row's fields as text.
fn rows_by_key(path: &Path) -> Result<(Vec<String>, BTreeMap<String, Vec<String>>)> {
    let mut file = Rows::open(path, Trim::None)?;
    let header = file.header().to_vec();
    let mut rows = BTreeMap::new();
    while let Some((_, r)) = file.next_record()? {
        let f: Vec<String> = r.iter().map(String::from).collect();
        rows.insert(f[0].clone(), f);
    }
    Ok((header, rows))
}

/// Compare `recomputed` with `reference` (two `results.csv` files), trial by trial.
pub fn results(reference: &Path, recomputed: &Path) -> Result<Comparison> {
    let (ha, a) = rows_by_key(reference)?;
    let (hb, b) = rows_by_key(recomputed)?;
    if ha != hb {
        return Err(Error::data(reference, format!("its columns differ from those of {}", recomputed.display())));
    }
    let mut c = Comparison::default();
    for (k, ra) in &a {
        match b.get(k) {
            None => c.only_reference.push(k.clone()),
            Some(rb) if rb == ra => c.matched += 1,
            Some(rb) => {
                let cols = ha.iter().zip(ra.iter().zip(rb)).filter(|(_, (x, y))| x != y).map(|(h, _)| h.clone()).collect();
                c.differing.push((k.clone(), cols));
            }
        }
    }
    c.only_recomputed = b.keys().filter(|k| !a.contains_key(*k)).cloned().collect();
    Ok(c)
}

/// A CSV table's records (header first) without its measured columns.
fn without_measured(path: &Path) -> Result<Vec<Vec<String>>> {
    let mut file = Rows::open(path, Trim::None)?;
    let keep: Vec<bool> = file.header().iter().map(|h| !MEASURED_COLUMNS.contains(&h.as_str())).collect();
    let strip = |r: &mut dyn Iterator<Item = &str>| r.zip(&keep).filter(|(_, k)| **k).map(|(f, _)| f.to_string()).collect::<Vec<_>>();
    let mut out = vec![strip(&mut file.header().iter().map(String::as_str))];
    while let Some((_, r)) = file.next_record()? {
        out.push(strip(&mut r.iter()));
    }
    Ok(out)
}

/// Whether two CSV tables are identical apart from their measured columns.
pub fn same_table(reference: &Path, recomputed: &Path) -> Result<bool> {
    Ok(without_measured(reference)? == without_measured(recomputed)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_are_matched_by_key_and_differences_named() {
        let dir = std::env::temp_dir().join(format!("resbench-compare-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let (a, b) = (dir.join("a.csv"), dir.join("b.csv"));
        std::fs::write(&a, "key,x,y\nk1,1,2\nk2,3,4\nk3,5,6\n").unwrap();
        std::fs::write(&b, "key,x,y\nk2,3,4\nk1,1,9\nk4,0,0\n").unwrap();
        let c = results(&a, &b).unwrap();
        assert_eq!(c.matched, 1, "k2, in another row order");
        assert_eq!(c.differing, vec![("k1".to_string(), vec!["y".to_string()])]);
        assert_eq!((c.only_reference, c.only_recomputed), (vec!["k3".to_string()], vec!["k4".to_string()]));
        assert!(!results(&a, &a).unwrap().differing.iter().any(|_| true) && results(&a, &a).unwrap().all_match());
        std::fs::write(&b, "key,x\nk1,1\n").unwrap();
        assert!(results(&a, &b).is_err(), "different columns are an error, not a mismatch");
        std::fs::write(&a, "model,time_per_sample_us,mse\nm,1.5,0.1\n").unwrap();
        std::fs::write(&b, "model,time_per_sample_us,mse\nm,2.5,0.1\n").unwrap();
        assert!(same_table(&a, &b).unwrap(), "measured times are left out");
        std::fs::write(&b, "model,time_per_sample_us,mse\nm,1.5,0.2\n").unwrap();
        assert!(!same_table(&a, &b).unwrap());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
