//! Tables as polars DataFrames written to CSV atomically.

use std::path::Path;

use polars::prelude::*;

use crate::error::{Error, Result};

/// A column of a table under construction.
pub enum Col {
    Text(&'static str, Vec<String>),
    Int(&'static str, Vec<u64>),
    Num(&'static str, Vec<f64>),
}

/// Write the columns as a CSV table at `path`.
pub fn write(path: &Path, cols: Vec<Col>) -> Result<()> {
    let columns: Vec<Column> = cols
        .into_iter()
        .map(|c| match c {
            Col::Text(n, v) => Column::new(n.into(), v),
            Col::Int(n, v) => Column::new(n.into(), v),
            Col::Num(n, v) => Column::new(n.into(), v),
        })
        .collect();
    let mut df = DataFrame::new_infer_height(columns).map_err(|e| Error::data(path, e.to_string()))?;
    let mut buf = Vec::new();
    CsvWriter::new(&mut buf).include_header(true).finish(&mut df).map_err(|e| Error::data(path, format!("cannot write CSV: {e}")))?;
    crate::atomic_file::write(path, &buf)
}
