//! Tables as polars DataFrames written to CSV atomically.
//!
//! A table is built row-type first: [`Table::of`] takes the rows, and every column is a name and
//! a function of one row, so a writer lists its columns once, in order:
//!
//! ```text
//! Table::of(&cells).text("model", |c| &c.model).int("seeds", |c| c.seeds as u64).write(path)?;
//! ```

use std::path::Path;

use polars::prelude::*;

use crate::error::{Error, Result};

/// A column of a table under construction.
pub enum Col {
    Text(&'static str, Vec<String>),
    Int(&'static str, Vec<u64>),
    Num(&'static str, Vec<f64>),
}

/// Columns computed from the rows `T`, in the order they are added.
pub struct Table<'a, T> {
    rows: &'a [T],
    cols: Vec<Col>,
}

impl<'a, T> Table<'a, T> {
    /// A table with one line per row and no column yet.
    pub fn of(rows: &'a [T]) -> Self {
        Table { rows, cols: vec![] }
    }

    /// A text column of a field.
    pub fn text(mut self, name: &'static str, f: impl Fn(&T) -> &str) -> Self {
        self.cols.push(Col::Text(name, self.rows.iter().map(|r| f(r).to_string()).collect()));
        self
    }

    /// A text column computed from the row.
    pub fn string(mut self, name: &'static str, f: impl Fn(&T) -> String) -> Self {
        self.cols.push(Col::Text(name, self.rows.iter().map(f).collect()));
        self
    }

    /// An unsigned integer column.
    pub fn int(mut self, name: &'static str, f: impl Fn(&T) -> u64) -> Self {
        self.cols.push(Col::Int(name, self.rows.iter().map(f).collect()));
        self
    }

    /// A floating-point column.
    pub fn num(mut self, name: &'static str, f: impl Fn(&T) -> f64) -> Self {
        self.cols.push(Col::Num(name, self.rows.iter().map(f).collect()));
        self
    }

    /// Add columns through a function (columns shared by several tables).
    pub fn with(self, f: impl FnOnce(Self) -> Self) -> Self {
        f(self)
    }

    /// Write the table as CSV at `path`.
    pub fn write(self, path: &Path) -> Result<()> {
        write(path, self.cols)
    }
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
