//! Row-typed CSV files through the `csv` crate: the results store and timings, the figure traces,
//! the spike trace, the diagnostics table, the scaling measurements, comparisons of two runs'
//! tables and the NEST export directories. (Whole numeric tables that are read by column name,
//! the datasets, go through polars: `crate::data::csv`.)
//!
//! One reader for all of them, so every file gets the same CSV: RFC 4180 quoting (a field may be
//! quoted, and hold commas or quotes), LF or CRLF line ends, a UTF-8 byte-order mark at the start
//! ignored, blank lines skipped, and every record the header's number of fields. A row is
//! deserialised *by position* into a serde row type (nested structs and arrays take consecutive
//! fields), after the header has been checked against the file format's columns, so the row
//! type's field names need not repeat the column names. Errors name the file, the row (its line
//! number, the header being row 1, as a spreadsheet shows it) and the column by its header name,
//! with the offending text.
//!
//! Files another program writes (the NEST fixture directories) are read by column name instead,
//! [`ByName`], with the same row numbers and errors.
//!
//! Writers format their numbers themselves (the project's float formatting is part of the
//! byte-identical results, see `results::store`) and hand [`Writer`] the fields as text; it
//! quotes a field only where CSV needs it (never for the project's own fields, which hold no
//! comma, quote or line break), ends records with `\n`, and writes nothing else.

use std::io::Cursor;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use serde::de::DeserializeOwned;

use crate::error::{Error, Result};

mod by_name;
pub use by_name::ByName;

/// Whether the reader trims spaces around fields (the NEST export files, written by Python's
/// `csv`/NumPy, may pad them).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Trim {
    /// Fields as they are (the project's own files: a space is part of the value).
    None,
    /// Leading and trailing whitespace of every field (and of the header's names) removed.
    All,
}

/// A CSV file being read row by row: its header has been read, [`Rows::next`] gives the rows.
///
/// The file is held in memory, and the row numbers are counted from its bytes: the `csv`
/// crate's record positions are those of the end of the previous record (one line early after a
/// blank line, or with CRLF line ends).
pub struct Rows {
    path: PathBuf,
    bytes: Bytes,
    reader: csv::Reader<Cursor<Bytes>>,
    header: Vec<String>,
    record: csv::StringRecord,
    /// Line (1-based) of the current record.
    line: usize,
    /// Newlines in `bytes[..counted]`.
    newlines: usize,
    counted: usize,
}

/// The file's bytes, shared by the reader and the line count.
#[derive(Clone)]
struct Bytes(Arc<[u8]>);

impl AsRef<[u8]> for Bytes {
    fn as_ref(&self) -> &[u8] {
        &self.0
    }
}

fn builder(trim: Trim, flexible: bool) -> csv::ReaderBuilder {
    let mut b = csv::ReaderBuilder::new();
    // The header is read as the first record, so that rows deserialise by position.
    b.has_headers(false).flexible(flexible).trim(match trim {
        Trim::None => csv::Trim::None,
        Trim::All => csv::Trim::All,
    });
    b
}

impl Rows {
    /// Open `path` and read its header (an error if the file is missing or has no header).
    pub fn open(path: &Path, trim: Trim) -> Result<Self> {
        let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
        Rows::from_bytes(path, bytes, trim)
    }

    /// [`Rows::open`], or `None` if the file does not exist or is empty.
    pub fn open_if_exists(path: &Path, trim: Trim) -> Result<Option<Self>> {
        match std::fs::read(path) {
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
            Err(e) => Err(Error::io(path, e)),
            Ok(b) if b.is_empty() => Ok(None),
            Ok(b) => Rows::new(path, b, trim, false).map(Some),
        }
    }

    /// Read CSV text held in memory; `path` names it in errors.
    pub fn from_bytes(path: &Path, bytes: Vec<u8>, trim: Trim) -> Result<Self> {
        Rows::new(path, bytes, trim, false)
    }

    fn new(path: &Path, bytes: Vec<u8>, trim: Trim, flexible: bool) -> Result<Self> {
        let bytes = Bytes(bytes.into());
        let reader = builder(trim, flexible).from_reader(Cursor::new(bytes.clone()));
        let mut rows = Rows { path: path.to_path_buf(), bytes, reader, header: vec![], record: csv::StringRecord::new(), line: 0, newlines: 0, counted: 0 };
        if !rows.advance()? {
            return Err(Error::data(path, "the file is empty: expected a header row"));
        }
        rows.header = rows.record.iter().map(str::to_string).collect();
        Ok(rows)
    }

    /// The header's column names.
    pub fn header(&self) -> &[String] {
        &self.header
    }

    /// The file (as errors name it).
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// An error unless the header is exactly `columns`.
    pub fn expect_header<S: AsRef<str>>(&self, columns: &[S]) -> Result<()> {
        if self.header.len() == columns.len() && self.header.iter().zip(columns).all(|(h, c)| h == c.as_ref()) {
            return Ok(());
        }
        let want: Vec<&str> = columns.iter().map(AsRef::as_ref).collect();
        Err(Error::data(&self.path, format!("row 1: the header is `{}`, expected `{}`", self.header.join(","), want.join(","))))
    }

    /// Read the next record into `self.record`, with its line; false at the end of the file.
    fn advance(&mut self) -> Result<bool> {
        // The record starts after the line end of the previous one and any blank lines, which
        // the reader skips.
        let buf: &[u8] = &self.bytes.0;
        let end = (self.reader.position().byte() as usize).min(buf.len());
        let start = end + buf[end..].iter().take_while(|&&b| b == b'\r' || b == b'\n').count();
        self.newlines += buf[self.counted..start].iter().filter(|&&b| b == b'\n').count();
        self.counted = start;
        self.line = 1 + self.newlines;
        let Rows { reader, record, path, line, .. } = self;
        reader.read_record(record).map_err(|e| read_error(path, *line, e))
    }

    /// The next row as raw fields with its row number, `None` at the end of the file.
    pub fn next_record(&mut self) -> Result<Option<(usize, &csv::StringRecord)>> {
        if !self.advance()? {
            return Ok(None);
        }
        Ok(Some((self.line, &self.record)))
    }

    /// The next row deserialised by position into `T`, with its row number.
    pub fn next<T: DeserializeOwned>(&mut self) -> Result<Option<(usize, T)>> {
        if !self.advance()? {
            return Ok(None);
        }
        match self.record.deserialize::<T>(None) {
            Ok(t) => Ok(Some((self.line, t))),
            Err(e) => Err(self.field_error(self.line, e)),
        }
    }

    /// Every remaining row as `T`.
    pub fn all<T: DeserializeOwned>(mut self) -> Result<Vec<T>> {
        let mut out = vec![];
        while let Some((_, t)) = self.next()? {
            out.push(t);
        }
        Ok(out)
    }

    /// A bad cell of row `line`, column `c` (by position).
    pub fn cell(&self, line: usize, c: usize, msg: impl Into<String>) -> Error {
        Error::Cell { file: self.path.clone(), row: line, column: self.column_name(c), msg: msg.into() }
    }

    fn column_name(&self, c: usize) -> String {
        self.header.get(c).cloned().unwrap_or_else(|| format!("field {}", c + 1))
    }

    fn field_error(&self, line: usize, e: csv::Error) -> Error {
        deserialize_error(&self.path, line, e, &self.record, |c| self.column_name(c))
    }
}

/// A failed deserialisation of `record` (row `line`) as an error naming the column (`name` of
/// the field's position) and the offending text.
fn deserialize_error(path: &Path, line: usize, e: csv::Error, record: &csv::StringRecord, name: impl Fn(usize) -> String) -> Error {
    let csv::ErrorKind::Deserialize { err, .. } = e.kind() else { return read_error(path, line, e) };
    let Some(c) = err.field().map(|f| f as usize) else {
        return Error::data(path, format!("row {line}: {err}"));
    };
    let raw = record.get(c).unwrap_or("");
    let msg = match err.kind() {
        csv::DeserializeErrorKind::ParseFloat(_) if raw.is_empty() => "empty cell; expected a number".to_string(),
        csv::DeserializeErrorKind::ParseInt(_) if raw.is_empty() => "empty cell; expected an integer".to_string(),
        csv::DeserializeErrorKind::ParseFloat(_) => format!("`{raw}` is not a number"),
        csv::DeserializeErrorKind::ParseInt(_) => format!("`{raw}` is not a non-negative integer"),
        csv::DeserializeErrorKind::ParseBool(_) => format!("`{raw}` is not `true` or `false`"),
        csv::DeserializeErrorKind::UnexpectedEndOfRow => "missing".to_string(),
        csv::DeserializeErrorKind::InvalidUtf8(_) => "not UTF-8 text".to_string(),
        other => other.to_string(),
    };
    Error::Cell { file: path.to_path_buf(), row: line, column: name(c), msg }
}

/// Every record of a file as text fields with its row number, records of any length (header-less
/// numeric tables, and finding a ragged row); a record that is one empty field (a line of
/// spaces, trimmed) is skipped like a blank line.
pub fn records(path: &Path, trim: Trim) -> Result<Vec<(usize, Vec<String>)>> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    let mut rows = Rows::new(path, bytes, trim, true)?;
    let mut out = vec![(rows.line, rows.header.clone())];
    while let Some((line, r)) = rows.next_record()? {
        if !(r.len() == 1 && r[0].is_empty()) {
            out.push((line, r.iter().map(str::to_string).collect()));
        }
    }
    if out[0].1.len() == 1 && out[0].1[0].is_empty() {
        out.remove(0);
    }
    Ok(out)
}

/// A reading error that is not about one cell's value: I/O, UTF-8, a row of another length.
fn read_error(path: &Path, line: usize, e: csv::Error) -> Error {
    match e.kind() {
        csv::ErrorKind::UnequalLengths { expected_len, len, .. } => {
            return Error::data(path, format!("row {line} has {len} fields; expected {expected_len} (as the header)"));
        }
        csv::ErrorKind::Utf8 { err, .. } => {
            return Error::data(path, format!("row {line}, field {}: not UTF-8 text", err.field() + 1));
        }
        _ => {}
    }
    if e.is_io_error() {
        if let csv::ErrorKind::Io(io) = e.into_kind() {
            return Error::io(path, io);
        }
        unreachable!("an I/O error");
    }
    Error::data(path, format!("row {line}: {e}"))
}

/// CSV text built record by record (fields given as text, see the module documentation).
pub struct Writer {
    inner: csv::Writer<Vec<u8>>,
    path: PathBuf,
}

impl Writer {
    /// An empty text; `path` names the destination in errors.
    pub fn new(path: &Path) -> Writer {
        Writer { inner: csv::WriterBuilder::new().has_headers(false).from_writer(Vec::new()), path: path.to_path_buf() }
    }

    /// Append one record.
    pub fn record<I, S>(&mut self, fields: I) -> Result<()>
    where
        I: IntoIterator<Item = S>,
        S: AsRef<[u8]>,
    {
        self.inner.write_record(fields).map_err(|e| Error::data(&self.path, format!("cannot write CSV: {e}")))
    }

    /// The text written so far.
    pub fn into_bytes(self) -> Result<Vec<u8>> {
        let path = self.path;
        self.inner.into_inner().map_err(|e| Error::data(&path, format!("cannot write CSV: {}", e.error())))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, PartialEq, serde::Deserialize)]
    struct Row {
        name: String,
        n: u64,
        xs: [f64; 2],
        opt: Option<f64>,
    }

    fn rows(text: &str) -> Rows {
        Rows::from_bytes(Path::new("t.csv"), text.as_bytes().to_vec(), Trim::None).unwrap()
    }

    #[test]
    fn quoted_crlf_and_bom_variants_read_the_same_rows() {
        let plain = "name,n,x0,x1,opt\na,1,0.5,-2,\nb,2,1e-6,3,7\n";
        let variant = "\u{feff}\"name\",n,x0,x1,opt\r\n\"a\",\"1\",0.5,-2,\"\"\r\n\r\n\"b\",2,1e-6,3,7\r\n";
        let want = vec![
            Row { name: "a".into(), n: 1, xs: [0.5, -2.0], opt: None },
            Row { name: "b".into(), n: 2, xs: [1e-6, 3.0], opt: Some(7.0) },
        ];
        for text in [plain, variant] {
            let r = rows(text);
            r.expect_header(&["name", "n", "x0", "x1", "opt"]).unwrap();
            assert_eq!(r.all::<Row>().unwrap(), want, "{text:?}");
        }
        // A quoted field may hold the delimiter.
        let mut r = rows("name,n,x0,x1,opt\n\"a,b\",1,0,0,\n");
        assert_eq!(r.next::<Row>().unwrap().unwrap().1.name, "a,b");
    }

    #[test]
    fn errors_name_the_file_row_and_column() {
        let mut r = rows("name,n,x0,x1,opt\na,1,0,0,\nb,2,zero,0,\n");
        assert_eq!(r.next::<Row>().unwrap().unwrap().0, 2);
        let e = r.next::<Row>().unwrap_err().to_string();
        assert_eq!(e, "t.csv: row 3, column `x0`: `zero` is not a number");
        let e = rows("name,n,x0,x1,opt\na,-1,0,0,\n").all::<Row>().unwrap_err().to_string();
        assert_eq!(e, "t.csv: row 2, column `n`: `-1` is not a non-negative integer");
        let e = rows("name,n,x0,x1,opt\n\na,1,0,0\n").all::<Row>().unwrap_err().to_string();
        assert!(e.contains("row 3 has 4 fields; expected 5"), "{e}");
        let e = rows("name,n\n").expect_header(&["name", "m"]).unwrap_err().to_string();
        assert!(e.contains("row 1") && e.contains("name,m"), "{e}");
        assert!(Rows::from_bytes(Path::new("e.csv"), vec![], Trim::None).is_err());
        // Row numbers are lines, after blank lines and with CRLF line ends too.
        for text in ["h,x\na,1\n\n\nb,z\n", "h,x\r\na,1\r\n\r\n\r\nb,z\r\n", "\u{feff}h,x\n\"a\n\",1\n\nb,z\n"] {
            let e = Rows::from_bytes(Path::new("t.csv"), text.into(), Trim::None).unwrap().all::<(String, u8)>().unwrap_err().to_string();
            assert_eq!(e, "t.csv: row 5, column `x`: `z` is not a non-negative integer", "{text:?}");
        }
    }

    #[test]
    fn the_writer_quotes_only_where_needed() {
        let mut w = Writer::new(Path::new("w.csv"));
        w.record(["a", "1.5", "", "x|y;z=1"]).unwrap();
        w.record(["b,c", "say \"hi\"", "", ""]).unwrap();
        let text = String::from_utf8(w.into_bytes().unwrap()).unwrap();
        assert_eq!(text, "a,1.5,,x|y;z=1\n\"b,c\",\"say \"\"hi\"\"\",,\n");
    }
}
