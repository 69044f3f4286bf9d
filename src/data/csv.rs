//! Dataset CSV I/O and the JSON sidecar: polars reads and writes the table, the `csv` crate
//! reads the header (before polars, to name a missing or misspelt column) and finds a ragged row
//! when polars refuses the file.
//!
//! Reading validates everything a hand-made or foreign file can get wrong and names the file, the
//! row (1-based as a spreadsheet shows it: the header is row 1, the first sample row 2) and the
//! column: empty file, missing or duplicated column, wrong delimiter, empty or non-numeric cell,
//! NaN/inf, non-increasing `t_s`, negative GRF, too few rows. A UTF-8 BOM, CRLF line ends and
//! extra columns are accepted: the simulator's command columns (`cmd_…`, [`COMMAND_PREFIX`]) are
//! read, validated like the required ones and kept in `Dataset::extra`; other extra columns are
//! ignored. The sidecar is `<name>.json` beside
//! `<name>.csv`; if present it must be valid JSON.

use std::io::{BufReader, Read};
use std::path::{Path, PathBuf};

use ndarray::{Array1, Array2};
use polars::prelude::*;

use super::channels::{grf_columns, required_columns, torque_columns, N_LEGS, N_TORQUES, TIME_COLUMN};
use super::Dataset;
use crate::error::{Error, Result};

/// Extra columns with this prefix are the simulator's commands (docs/robot.md §5), e.g.
/// `cmd_phase` (commanded gait phase, cycles): read and kept, in header order.
pub const COMMAND_PREFIX: &str = "cmd_";

/// The longest header line accepted.
pub const MAX_HEADER_BYTES: usize = 1 << 20;

/// The sidecar path of a dataset: `x.csv` → `x.json`.
pub fn sidecar_path(csv: &Path) -> PathBuf {
    csv.with_extension("json")
}

/// Read a dataset, requiring at least `min_rows` samples.
pub fn read_dataset(path: &Path, min_rows: usize) -> Result<Dataset> {
    let header = read_header(path)?;
    let index = locate_columns(path, &header)?;
    let df = CsvReadOptions::default()
        .with_has_header(true)
        .with_infer_schema_length(Some(0))
        .with_ignore_errors(false)
        .try_into_reader_with_file_path(Some(path.to_path_buf()))
        .and_then(|r| r.finish())
        .map_err(|e| ragged_row(path, header.len()).unwrap_or_else(|| Error::data(path, format!("cannot parse as CSV: {e}"))))?;
    let n = df.height();
    if n == 0 {
        return Err(Error::data(path, "the file has a header but no data rows"));
    }
    let cols = df.columns();
    let mut values: Vec<Vec<f64>> = Vec::with_capacity(index.len());
    for (name, &i) in required_columns().iter().zip(index.iter()) {
        let col = cols.get(i).ok_or_else(|| Error::data(path, format!("column `{name}` has no data")))?;
        values.push(parse_column(path, name, col)?);
    }
    check_time(path, &values[0])?;
    for (l, name) in grf_columns().iter().enumerate() {
        if let Some((r, v)) = values[1 + N_TORQUES + l].iter().enumerate().find(|(_, v)| **v < 0.0) {
            return Err(Error::Cell {
                file: path.into(),
                row: r + 2,
                column: name.clone(),
                msg: format!("negative vertical GRF {v} N; expected ≥ 0"),
            });
        }
    }
    if n < min_rows {
        return Err(Error::data(path, format!("only {n} data row(s); the protocol needs at least {min_rows}")));
    }
    let t_s = Array1::from(values[0].clone());
    let torques = Array2::from_shape_fn((n, N_TORQUES), |(r, c)| values[1 + c][r]);
    let grf = Array2::from_shape_fn((n, N_LEGS), |(r, c)| values[1 + N_TORQUES + c][r]);
    let mut ds = Dataset::new(path, t_s, torques, grf);
    for (i, name) in header.iter().enumerate() {
        if name.starts_with(COMMAND_PREFIX) && !required_columns().contains(name) {
            let col = cols.get(i).ok_or_else(|| Error::data(path, format!("column `{name}` has no data")))?;
            ds.extra.push((name.clone(), parse_column(path, name, col)?));
        }
    }
    ds.sidecar = read_sidecar(&sidecar_path(path))?;
    Ok(ds)
}

/// The header's column names, read by the `csv` crate (quoted names, a byte-order mark and CRLF
/// are handled as in the rows polars reads; spaces around a name are trimmed).
fn read_header(path: &Path) -> Result<Vec<String>> {
    let f = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    let mut rd = header_reader().from_reader(BufReader::new(f).take(MAX_HEADER_BYTES as u64 + 1));
    let mut rec = ::csv::ByteRecord::new();
    let got = rd.read_byte_record(&mut rec).map_err(|e| match e.into_kind() {
        ::csv::ErrorKind::Io(e) => Error::io(path, e),
        other => Error::data(path, format!("row 1 (header): cannot read it as CSV ({other:?})")),
    })?;
    if rd.position().byte() > MAX_HEADER_BYTES as u64 {
        return Err(Error::data(path, format!("the header line is longer than {MAX_HEADER_BYTES} bytes; is this a CSV dataset?")));
    }
    let names = rec
        .iter()
        .map(|f| String::from_utf8(f.to_vec()).map_err(|_| Error::data(path, "the header is not UTF-8 text")))
        .collect::<Result<Vec<String>>>()?;
    if !got || names.iter().all(|n| n.is_empty()) {
        return Err(Error::data(path, "the file is empty (no header row); expected the columns t_s, tau_FR_h1 … grf_HL"));
    }
    Ok(names)
}

/// The CSV dialect of a dataset for the `csv` crate: comma-separated, records of any length
/// (the length is checked here, against the header), fields trimmed.
fn header_reader() -> ::csv::ReaderBuilder {
    let mut b = ::csv::ReaderBuilder::new();
    b.has_headers(false).flexible(true).trim(::csv::Trim::All);
    b
}

/// Position of each required column in the header.
fn locate_columns(path: &Path, header: &[String]) -> Result<Vec<usize>> {
    if header.len() == 1 {
        for (d, name) in [(';', "semicolon"), ('\t', "tab"), ('|', "pipe")] {
            if header[0].contains(d) {
                return Err(Error::data(path, format!("row 1 (header) is split by {name}s; the delimiter must be a comma")));
            }
        }
    }
    for (i, c) in header.iter().enumerate() {
        if header[..i].contains(c) {
            return Err(Error::Cell { file: path.into(), row: 1, column: c.clone(), msg: "duplicated column name".into() });
        }
    }
    required_columns()
        .iter()
        .map(|name| {
            header.iter().position(|h| h == name).ok_or_else(|| {
                let hint = header
                    .iter()
                    .find(|h| h.eq_ignore_ascii_case(name))
                    .map(|h| format!(" (found `{h}`: column names are case-sensitive)"))
                    .unwrap_or_default();
                Error::Cell { file: path.into(), row: 1, column: name.clone(), msg: format!("required column is missing{hint}") }
            })
        })
        .collect()
}

/// After a parse failure: the first row whose field count differs from the header's, as an error.
fn ragged_row(path: &Path, n_header: usize) -> Option<Error> {
    let rows = crate::csv_io::records(path, crate::csv_io::Trim::All).ok()?;
    rows.iter().skip(1).find(|(_, r)| r.len() != n_header).map(|(line, r)| Error::Cell {
        file: path.into(),
        row: *line,
        column: format!("field {}", r.len().min(n_header) + 1),
        msg: format!("this row has {} fields but the header has {n_header}", r.len()),
    })
}

fn parse_column(path: &Path, name: &str, col: &Column) -> Result<Vec<f64>> {
    let s = col.as_materialized_series();
    let ca = s.str().map_err(|e| Error::data(path, format!("column `{name}`: {e}")))?;
    let cell = |row: usize, msg: String| Error::Cell { file: path.into(), row: row + 2, column: name.to_string(), msg };
    ca.iter()
        .enumerate()
        .map(|(r, v)| {
            let raw = v.map(str::trim).filter(|t| !t.is_empty()).ok_or_else(|| cell(r, "empty cell; expected a number".into()))?;
            let x: f64 = raw.parse().map_err(|_| cell(r, format!("`{raw}` is not a number")))?;
            if x.is_finite() { Ok(x) } else { Err(cell(r, format!("`{raw}` is not a finite number"))) }
        })
        .collect()
}

fn check_time(path: &Path, t: &[f64]) -> Result<()> {
    for r in 1..t.len() {
        if t[r] <= t[r - 1] {
            return Err(Error::Cell {
                file: path.into(),
                row: r + 2,
                column: TIME_COLUMN.into(),
                msg: format!("time {} s is not after the previous row's {} s; t_s must increase strictly", t[r], t[r - 1]),
            });
        }
    }
    Ok(())
}

fn read_sidecar(path: &Path) -> Result<Option<serde_json::Value>> {
    match std::fs::read_to_string(path) {
        Ok(text) => serde_json::from_str(&text)
            .map(Some)
            .map_err(|e| Error::data(path, format!("the sidecar is not valid JSON: {e}"))),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(Error::io(path, e)),
    }
}

/// The dataset as CSV text (schema order, full f64 precision).
pub fn to_csv_bytes(ds: &Dataset) -> Result<Vec<u8>> {
    let mut columns: Vec<Column> = Vec::with_capacity(1 + N_TORQUES + N_LEGS);
    columns.push(Column::new(TIME_COLUMN.into(), ds.t_s.to_vec()));
    for (c, name) in torque_columns().iter().enumerate() {
        columns.push(Column::new(name.as_str().into(), ds.torques.column(c).to_vec()));
    }
    for (c, name) in grf_columns().iter().enumerate() {
        columns.push(Column::new(name.as_str().into(), ds.grf.column(c).to_vec()));
    }
    for (name, values) in &ds.extra {
        if values.len() != ds.len() || required_columns().contains(name) {
            return Err(Error::data(&ds.source, format!("extra column `{name}`: expected {} values and a name not among the required columns", ds.len())));
        }
        columns.push(Column::new(name.as_str().into(), values.clone()));
    }
    let mut df = DataFrame::new_infer_height(columns).map_err(|e| Error::data(&ds.source, e.to_string()))?;
    let mut buf = Vec::new();
    CsvWriter::new(&mut buf)
        .include_header(true)
        .finish(&mut df)
        .map_err(|e| Error::data(&ds.source, format!("cannot write CSV: {e}")))?;
    Ok(buf)
}

/// Write the dataset CSV, and its sidecar if it has one, each atomically.
pub fn write_dataset(ds: &Dataset, path: &Path) -> Result<()> {
    crate::atomic_file::write(path, &to_csv_bytes(ds)?)?;
    if let Some(meta) = &ds.sidecar {
        let text = serde_json::to_string_pretty(meta).expect("JSON values serialise");
        crate::atomic_file::write(&sidecar_path(path), format!("{text}\n").as_bytes())?;
    }
    Ok(())
}
