//! Rows read by column name, for files whose columns another program writes and may reorder or
//! extend (the NEST fixture directories, `crate::nest::fixture`): the row type's fields are
//! given as header names, required ones first, then optional ones (a file may leave those
//! columns out; their fields then read as empty, so an `Option` gives `None`). Other columns
//! are ignored.
//!
//! Every row must have the header's number of fields. A short row is an error naming the
//! first column it lacks, a long one names the first field past the header, a bad value names
//! its column: never a guess or a panic on a damaged file.

use std::path::Path;

use serde::de::DeserializeOwned;

use super::{deserialize_error, Rows, Trim};
use crate::error::{Error, Result};

/// A CSV file being read by column name (see the module documentation).
pub struct ByName {
    rows: Rows,
    /// The row type's columns, in field order.
    names: Vec<&'static str>,
    /// Header position of each of `names` (`None`: an optional column the file leaves out).
    pick: Vec<Option<usize>>,
    picked: csv::StringRecord,
}

impl ByName {
    /// Open `path` and find the `required` and then `optional` columns in its header; a missing
    /// file, an empty one, a missing or doubled required column is an error naming the file.
    pub fn open(path: &Path, trim: Trim, required: &[&'static str], optional: &[&'static str]) -> Result<ByName> {
        let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
        let rows = Rows::new(path, bytes, trim, true)?;
        let header = rows.header();
        let mut pick = Vec::with_capacity(required.len() + optional.len());
        for (k, &name) in required.iter().chain(optional).enumerate() {
            let mut at = header.iter().enumerate().filter(|(_, h)| *h == name).map(|(i, _)| i);
            let (first, again) = (at.next(), at.next());
            let column_error = |msg: &str| Error::Cell { file: path.to_path_buf(), row: 1, column: name.to_string(), msg: msg.to_string() };
            if again.is_some() {
                return Err(column_error("the column appears twice in the header"));
            }
            if first.is_none() && k < required.len() {
                return Err(column_error(&format!("missing column (the header is `{}`)", header.join(","))));
            }
            pick.push(first);
        }
        Ok(ByName { rows, names: required.iter().chain(optional).copied().collect(), pick, picked: csv::StringRecord::new() })
    }

    /// The file (as errors name it).
    pub fn path(&self) -> &Path {
        self.rows.path()
    }

    /// The next row as `T` (fields in the order of the columns given to [`ByName::open`]) with
    /// its row number, `None` at the end of the file. A record that is one empty field (a line
    /// of spaces, trimmed) is skipped like a blank line.
    pub fn next<T: DeserializeOwned>(&mut self) -> Result<Option<(usize, T)>> {
        loop {
            if !self.rows.advance()? {
                return Ok(None);
            }
            let r = &self.rows.record;
            if !(r.len() == 1 && r[0].is_empty()) {
                break;
            }
        }
        let (line, record, header) = (self.rows.line, &self.rows.record, &self.rows.header);
        if record.len() != header.len() {
            let (n, h) = (record.len(), header.len());
            let column = header.get(n).cloned().unwrap_or_else(|| format!("field {}", h + 1));
            let msg = if n < h { format!("missing (the row has {n} of the header's {h} fields)") } else { format!("past the header's {h} fields (the row has {n})") };
            return Err(Error::Cell { file: self.path().to_path_buf(), row: line, column, msg });
        }
        self.picked.clear();
        for p in &self.pick {
            self.picked.push_field(p.map_or("", |k| &record[k]));
        }
        match self.picked.deserialize::<T>(None) {
            Ok(t) => Ok(Some((line, t))),
            Err(e) => Err(deserialize_error(self.rows.path(), line, e, &self.picked, |c| self.names.get(c).map_or_else(|| format!("field {}", c + 1), |n| n.to_string()))),
        }
    }

    /// Every remaining row as `T`, with its row number.
    pub fn all<T: DeserializeOwned>(mut self) -> Result<Vec<(usize, T)>> {
        let mut out = vec![];
        while let Some(row) = self.next()? {
            out.push(row);
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn open(text: &str, required: &[&'static str], optional: &[&'static str]) -> Result<ByName> {
        static N: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
        let k = N.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let dir = std::env::temp_dir().join(format!("resbench-by-name-{}-{k}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("t.csv");
        std::fs::write(&p, text).unwrap();
        let r = ByName::open(&p, Trim::All, required, optional);
        std::fs::remove_dir_all(&dir).ok();
        r
    }

    fn err(r: Result<impl Sized>) -> String {
        r.err().expect("an error").to_string().replace(&std::env::temp_dir().to_string_lossy().into_owned(), "")
    }

    #[test]
    fn columns_are_found_by_name_in_any_order() {
        let r = open("b, a ,extra\n2,1.5,x\n\n  \n4,-3,y\n", &["a", "b"], &["c"]).unwrap();
        let rows: Vec<(usize, (f64, u32, Option<f64>))> = r.all().unwrap();
        assert_eq!(rows, vec![(2, (1.5, 2, None)), (5, (-3.0, 4, None))]);
    }

    #[test]
    fn a_damaged_file_is_an_error_naming_row_and_column() {
        let e = err(open("a,b\n1,2\n3\n", &["a", "b"], &[]).unwrap().all::<(u32, u32)>());
        assert!(e.ends_with("t.csv: row 3, column `b`: missing (the row has 1 of the header's 2 fields)"), "{e}");
        let e = err(open("a,b\n1,2,3\n", &["a", "b"], &[]).unwrap().all::<(u32, u32)>());
        assert!(e.ends_with("row 2, column `field 3`: past the header's 2 fields (the row has 3)"), "{e}");
        let e = err(open("b,a\n1,x\n", &["a", "b"], &[]).unwrap().all::<(f64, u32)>());
        assert!(e.ends_with("row 2, column `a`: `x` is not a number"), "{e}");
        let e = err(open("a,c\n1,2\n", &["a", "b"], &[]));
        assert!(e.contains("row 1, column `b`: missing column"), "{e}");
        let e = err(open("a,b,a\n1,2,3\n", &["a", "b"], &[]));
        assert!(e.contains("row 1, column `a`: the column appears twice"), "{e}");
    }
}
