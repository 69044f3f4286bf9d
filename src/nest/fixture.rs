//! Reading and writing the files of a NEST fixture directory, for both replays ([`super::replay`],
//! the LSM's, and [`super::lif`], the Maass column's; formats in the READMEs of
//! `tests/fixtures/nest-replay-n200/` and `tests/fixtures/nest-lif-n200/`). One reader, so that
//! every file of either directory is read the same way, and a damaged one is an error naming the
//! file, the row (its line, the header being row 1) and the column, never a panic:
//!
//! * tables with a header, by column name ([`table`], through [`crate::csv_io::ByName`]: the
//!   files are written by NEST's Python scripts as well as by this crate), each into a serde row
//!   type of the replay that reads it; the two files both replays read are here: [`spikes`] and
//!   [`final_synapses`];
//! * header-less numeric tables (`input.csv`, `states.csv`), [`matrix`];
//! * `meta.json`, [`Meta`].
//!
//! The export side has one float formatter, [`repr`].

use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::csv_io::{self, ByName, Trim};
use crate::error::{Error, Result};

/// Python-`repr`-like float: shortest round-trip decimal, always with a decimal point or an
/// exponent (what NEST's scripts read back bit for bit).
pub(super) fn repr(v: f64) -> String {
    format!("{v:?}")
}

/// A bad cell: `file`, row `row`, column `column`.
pub(super) fn cell(file: &Path, row: usize, column: &str, msg: impl Into<String>) -> Error {
    Error::Cell { file: file.to_path_buf(), row, column: column.to_string(), msg: msg.into() }
}

/// Open the table `path` for reading by column name: `required` columns, then `optional` ones,
/// in the order of the row type's fields. Spaces around fields are trimmed (Python may pad).
pub(super) fn table(path: &Path, required: &[&'static str], optional: &[&'static str]) -> Result<ByName> {
    ByName::open(path, Trim::All, required, optional)
}

/// A header-less table of numbers, every row as long as the first (the field is named
/// `field k`, counted from 1, in errors).
pub(super) fn matrix(path: &Path) -> Result<Vec<Vec<f64>>> {
    let rows = csv_io::records(path, Trim::All)?;
    let width = rows.first().map_or(0, |r| r.1.len());
    let mut out = Vec::with_capacity(rows.len());
    for (line, fields) in rows {
        if fields.len() != width {
            let k = fields.len().min(width) + 1;
            return Err(cell(path, line, &format!("field {k}"), format!("the row has {} values, the first row {width}", fields.len())));
        }
        let row = fields.iter().enumerate().map(|(k, v)| v.parse::<f64>().map_err(|_| cell(path, line, &format!("field {}", k + 1), format!("`{v}` is not a number"))));
        out.push(row.collect::<Result<Vec<f64>>>()?);
    }
    Ok(out)
}

/// NEST's spikes, `spikes.csv` (columns `index`, `step` = the stamp), as (stamp, index).
pub(super) fn spikes(path: &Path) -> Result<Vec<(u64, usize)>> {
    let rows: Vec<(usize, (usize, u64))> = table(path, &["index", "step"], &[])?.all()?;
    Ok(rows.into_iter().map(|(_, (i, s))| (s, i)).collect())
}

/// The tsodyks (u, x, y) of `connections_final.csv` after the run, in row order: every row, or
/// where the file has a `synapse_model` column (the LSM's), its `tsodyks_synapse` rows.
pub(super) fn final_synapses(path: &Path) -> Result<Vec<(f64, f64, f64)>> {
    type Row = (Option<f64>, Option<f64>, Option<f64>, Option<String>);
    let mut out = Vec::new();
    for (line, (u, x, y, model)) in table(path, &["u", "x", "y"], &["synapse_model"])?.all::<Row>()? {
        if model.as_deref().is_some_and(|m| m != "tsodyks_synapse") {
            continue;
        }
        let need = |v: Option<f64>, column: &str| v.ok_or_else(|| cell(path, line, column, "empty cell; a tsodyks synapse needs a number"));
        out.push((need(u, "u")?, need(x, "x")?, need(y, "y")?));
    }
    Ok(out)
}

/// A directory's `meta.json`.
pub(super) struct Meta {
    path: PathBuf,
    json: serde_json::Value,
}

impl Meta {
    /// Read `dir/meta.json` (a missing file or bad JSON is an error naming it; serde's message
    /// gives the line and column).
    pub fn load(dir: &Path) -> Result<Meta> {
        let path = dir.join("meta.json");
        let text = std::fs::read_to_string(&path).map_err(|e| Error::io(&path, e))?;
        let json = serde_json::from_str(&text).map_err(|e| Error::data(&path, format!("not JSON: {e}")))?;
        Ok(Meta { path, json })
    }

    /// The value at a dotted key (`"args.u_init"`), `null` where there is none.
    pub fn get(&self, key: &str) -> &serde_json::Value {
        key.split('.').fold(&self.json, |v, k| &v[k])
    }

    /// The number at `key`.
    pub fn num(&self, key: &str) -> Result<f64> {
        self.get(key).as_f64().ok_or_else(|| self.error(format!("`{key}` missing or not a number")))
    }

    /// The text at `key`, if any.
    pub fn text(&self, key: &str) -> Option<&str> {
        self.get(key).as_str()
    }

    /// The value at `key` as `T`.
    pub fn parse<T: for<'de> Deserialize<'de>>(&self, key: &str) -> Result<T> {
        T::deserialize(self.get(key)).map_err(|e| self.error(format!("`{key}`: {e}")))
    }

    /// An error about the file as a whole.
    pub fn error(&self, msg: impl Into<String>) -> Error {
        Error::data(&self.path, msg)
    }
}
