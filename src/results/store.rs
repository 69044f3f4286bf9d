//! The results store `reports/results.csv`: one flat row per finished trial, appended as soon as
//! it finishes; everything in the report is drawn from it (and from the trace CSVs).
//!
//! Columns (in this order):
//!
//! ```text
//! key, model, kind, params, terrain, scenario, seed, ridge, n_train, n_val, n_test,
//! neurons, state_dim, trainable_params, fixed_params,
//! synaptic_events, neuron_updates, multiply_adds, ops_per_sample, silent,
//! {train,val,test}_{FR,HR,FL,HL,mean}_{mse,std_pct,err_std,r},
//! test_contact_{FR,HR,FL,HL}_{acc,f1}
//! ```
//!
//! Metrics are in target units (per-leg min–max on training data); `std_pct` is 100·std(|e|);
//! `err_std` the std of the signed error. `val_*` are empty when the trial had no validation
//! tail (the final, test-set trials). No timings here, so the file is byte-identical whatever the
//! thread count: measured times go to `timings.csv` (key, run_s, fit_s, samples).
//! Text fields never contain commas or quotes (keys use `|` and `;`).
//!
//! The contact columns (foot-contact accuracy and F1 on the test part, `readout::contact`) came
//! last and later: a file written before them (its header ends at `test_mean_r`) is still read,
//! its rows with no contact scores, and rows appended to it keep its columns.

use std::io::Write;
use std::path::Path;

use crate::data::channels::{LEGS, N_LEGS};
use crate::readout::contact::ContactScore;
use crate::error::{Error, Result};
use crate::metrics::{LegMetrics, Metrics};
use crate::reservoir::Epoch;

use super::Part;
use crate::csv_io::{self, Rows, Trim};

/// File name of the store inside the output directory.
pub const RESULTS: &str = "results.csv";
/// File name of the timings inside the output directory.
pub const TIMINGS: &str = "timings.csv";

const META: [&str; 20] = [
    "key", "model", "kind", "params", "terrain", "scenario", "seed", "ridge", "n_train", "n_val", "n_test",
    "neurons", "state_dim", "trainable_params", "fixed_params", "synaptic_events", "neuron_updates",
    "multiply_adds", "ops_per_sample", "silent",
];
/// Parts with metrics.
pub const PARTS: [&str; 3] = ["train", "val", "test"];
/// Metric names.
pub const METRICS: [&str; 4] = ["mse", "std_pct", "err_std", "r"];

/// Contact score names.
pub const CONTACT: [&str; 2] = ["acc", "f1"];
/// Number of contact columns (4 legs × accuracy, F1).
const N_CONTACT: usize = 8;

/// The header of results.csv.
pub fn header() -> Vec<String> {
    let mut h = header_without_contact();
    for leg in LEGS {
        for m in CONTACT {
            h.push(format!("test_contact_{leg}_{m}"));
        }
    }
    h
}

/// The header of a file written before the contact columns.
fn header_without_contact() -> Vec<String> {
    let mut h: Vec<String> = META.iter().map(|s| s.to_string()).collect();
    for p in PARTS {
        for leg in LEGS.iter().copied().chain(["mean"]) {
            for m in METRICS {
                h.push(format!("{p}_{leg}_{m}"));
            }
        }
    }
    h
}

/// One finished trial.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ResultRow {
    pub key: String,
    pub model: String,
    pub kind: String,
    pub params: String,
    pub terrain: String,
    pub scenario: String,
    pub seed: u64,
    pub ridge: f64,
    pub n_train: usize,
    pub n_val: usize,
    pub n_test: usize,
    pub neurons: usize,
    pub state_dim: usize,
    pub trainable_params: usize,
    pub fixed_params: usize,
    pub synaptic_events: u64,
    pub neuron_updates: u64,
    pub multiply_adds: u64,
    pub ops_per_sample: f64,
    pub silent: bool,
    pub train: Metrics,
    pub val: Option<Metrics>,
    pub test: Metrics,
    /// Contact accuracy and F1 per leg on the test part (none in files written before them).
    pub contact: Option<[ContactScore; N_LEGS]>,
}

fn leg_values(m: &LegMetrics) -> [f64; 4] {
    [m.mse, m.std_pct, m.signed_std, m.r]
}

impl ResultRow {
    /// Metrics of a part (none for the washout).
    pub fn part(&self, p: Part) -> Option<&Metrics> {
        match p {
            Part::Train => Some(&self.train),
            Part::Val => self.val.as_ref(),
            Part::Test => Some(&self.test),
            Part::Washout => None,
        }
    }

    /// The row's fields as text, in column order (the project's float formatting: Rust's
    /// shortest round-trip `Display`; empty fields for the metrics a trial does not have).
    pub fn fields(&self) -> Vec<String> {
        let mut f: Vec<String> = vec![
            self.key.clone(),
            self.model.clone(),
            self.kind.clone(),
            self.params.clone(),
            self.terrain.clone(),
            self.scenario.clone(),
            self.seed.to_string(),
            self.ridge.to_string(),
            self.n_train.to_string(),
            self.n_val.to_string(),
            self.n_test.to_string(),
            self.neurons.to_string(),
            self.state_dim.to_string(),
            self.trainable_params.to_string(),
            self.fixed_params.to_string(),
            self.synaptic_events.to_string(),
            self.neuron_updates.to_string(),
            self.multiply_adds.to_string(),
            self.ops_per_sample.to_string(),
            self.silent.to_string(),
        ];
        for m in [Some(&self.train), self.val.as_ref(), Some(&self.test)] {
            for l in 0..5 {
                let v = m.map(|m| leg_values(if l < 4 { &m.legs[l] } else { &m.mean }));
                for i in 0..4 {
                    f.push(v.map(|v| v[i].to_string()).unwrap_or_default());
                }
            }
        }
        for l in 0..N_LEGS {
            match &self.contact {
                Some(c) => f.extend([c[l].accuracy.to_string(), c[l].f1.to_string()]),
                None => f.extend([String::new(), String::new()]),
            }
        }
        f
    }

    /// The CSV line (no newline): [`ResultRow::fields`] joined by commas, as the file holds it
    /// (no field needs quoting, see the module documentation).
    pub fn to_line(&self) -> String {
        self.fields().join(",")
    }

    fn from_record(rows: &Rows, line: usize, r: Record) -> Result<ResultRow> {
        let b = META.len();
        let metrics = |base: usize, v: &[Option<f64>; 20]| -> Result<Option<Metrics>> {
            let Some(vals) = all_or_none(rows, line, base, v)? else { return Ok(None) };
            let mut m = Metrics::default();
            for l in 0..5 {
                let lm = LegMetrics { mse: vals[4 * l], std_pct: vals[4 * l + 1], signed_std: vals[4 * l + 2], r: vals[4 * l + 3] };
                if l < 4 { m.legs[l] = lm } else { m.mean = lm }
            }
            Ok(Some(m))
        };
        let missing = |p: &str| Error::data(rows.path(), format!("row {line}: the {p} metrics are empty"));
        let contact = all_or_none(rows, line, b + 60, &r.contact)?.map(|v| {
            let mut c = [ContactScore::default(); N_LEGS];
            for (l, s) in c.iter_mut().enumerate() {
                *s = ContactScore { accuracy: v[2 * l], f1: v[2 * l + 1] };
            }
            c
        });
        Ok(ResultRow {
            key: r.key,
            model: r.model,
            kind: r.kind,
            params: r.params,
            terrain: r.terrain,
            scenario: r.scenario,
            seed: r.seed,
            ridge: r.ridge,
            n_train: r.n_train,
            n_val: r.n_val,
            n_test: r.n_test,
            neurons: r.neurons,
            state_dim: r.state_dim,
            trainable_params: r.trainable_params,
            fixed_params: r.fixed_params,
            synaptic_events: r.synaptic_events,
            neuron_updates: r.neuron_updates,
            multiply_adds: r.multiply_adds,
            ops_per_sample: r.ops_per_sample,
            silent: r.silent,
            train: metrics(b, &r.train)?.ok_or_else(|| missing("train"))?,
            val: metrics(b + 20, &r.val)?,
            test: metrics(b + 40, &r.test)?.ok_or_else(|| missing("test"))?,
            contact,
        })
    }
}

/// A results.csv row as the file holds it, deserialised by position (`crate::csv_io`): the 20
/// leading columns, the three parts' 20 metrics each (empty for a part the trial lacks), then
/// the contact scores (8 columns, none in a file from before them).
#[derive(serde::Deserialize)]
struct Record {
    key: String,
    model: String,
    kind: String,
    params: String,
    terrain: String,
    scenario: String,
    seed: u64,
    ridge: f64,
    n_train: usize,
    n_val: usize,
    n_test: usize,
    neurons: usize,
    state_dim: usize,
    trainable_params: usize,
    fixed_params: usize,
    synaptic_events: u64,
    neuron_updates: u64,
    multiply_adds: u64,
    ops_per_sample: f64,
    silent: bool,
    train: [Option<f64>; 20],
    val: [Option<f64>; 20],
    test: [Option<f64>; 20],
    /// Empty in a file from before the contact columns.
    #[serde(default)]
    contact: Vec<Option<f64>>,
}

/// A group of columns that is either all present or all empty (columns `base` …).
fn all_or_none(rows: &Rows, line: usize, base: usize, v: &[Option<f64>]) -> Result<Option<Vec<f64>>> {
    if v.iter().all(Option::is_none) {
        return Ok(None);
    }
    match v.iter().position(Option::is_none) {
        Some(i) => Err(rows.cell(line, base + i, "empty cell; expected a number (the other columns of its group are filled)")),
        None => Ok(Some(v.iter().map(|x| x.expect("checked")).collect())),
    }
}

/// Crash safety: drop a torn last line (a write cut short by a kill or a crash) so that every
/// whole row is kept and the rerun recomputes only the lost trial. Rows are appended whole
/// (one `write_all` + flush per append), so only the last line can be torn. Returns the
/// dropped text, if any, and warns on stderr.
pub fn repair(path: &Path) -> Result<Option<String>> {
    let bytes = match std::fs::read(path) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(Error::io(path, e)),
    };
    if bytes.is_empty() || bytes.ends_with(b"\n") {
        return Ok(None);
    }
    let cut = bytes.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
    let torn = String::from_utf8_lossy(&bytes[cut..]).into_owned();
    let f = std::fs::OpenOptions::new().write(true).open(path).map_err(|e| Error::io(path, e))?;
    f.set_len(cut as u64).and_then(|_| f.sync_all()).map_err(|e| Error::io(path, e))?;
    eprintln!(
        "warning: {}: dropped a torn last line ({} bytes, an interrupted write); its trial will be rerun",
        path.display(),
        torn.len()
    );
    Ok(Some(torn))
}

/// Read every row of a results file (missing or empty file = no rows).
pub fn read(path: &Path) -> Result<Vec<ResultRow>> {
    let Some(mut rows) = Rows::open_if_exists(path, Trim::None)? else { return Ok(vec![]) };
    header_kind(path, rows.header())?;
    let mut out = vec![];
    while let Some((line, r)) = rows.next::<Record>()? {
        out.push(ResultRow::from_record(&rows, line, r)?);
    }
    Ok(out)
}

/// True for this version's header, false for one written before the contact columns.
fn header_kind(path: &Path, h: &[String]) -> Result<bool> {
    if h == header() {
        Ok(true)
    } else if h == header_without_contact() {
        Ok(false)
    } else {
        Err(Error::data(path, "the header differs from this version's results columns; move the file away and rerun"))
    }
}

/// The CSV text of a header and records.
fn csv_text(path: &Path, header: &[String], records: impl IntoIterator<Item = Vec<String>>, with_header: bool) -> Result<Vec<u8>> {
    let mut w = csv_io::Writer::new(path);
    if with_header {
        w.record(header)?;
    }
    for r in records {
        w.record(&r)?;
    }
    w.into_bytes()
}

/// A whole results file: this version's header, then the rows in the given order.
pub fn file_bytes(path: &Path, rows: &[ResultRow]) -> Result<Vec<u8>> {
    csv_text(path, &header(), rows.iter().map(ResultRow::fields), true)
}

/// Append records (one write and sync), the header first if the file is new or empty.
fn append_records(path: &Path, header: &[String], records: Vec<Vec<String>>) -> Result<()> {
    if records.is_empty() {
        return Ok(());
    }
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    }
    let fresh = std::fs::metadata(path).map(|m| m.len() == 0).unwrap_or(true);
    let mut f = std::fs::OpenOptions::new().create(true).append(true).open(path).map_err(|e| Error::io(path, e))?;
    let buf = csv_text(path, header, records, fresh)?;
    f.write_all(&buf).and_then(|_| f.sync_data()).map_err(|e| Error::io(path, e))
}

/// Append rows (in the given order), writing the header first if the file is new.
pub fn append(path: &Path, rows: &[ResultRow]) -> Result<()> {
    let mut records: Vec<Vec<String>> = rows.iter().map(ResultRow::fields).collect();
    if let Some(existing) = Rows::open_if_exists(path, Trim::None)? {
        if !header_kind(path, existing.header())? {
            // a file from before the contact columns keeps its columns
            for r in &mut records {
                r.truncate(r.len() - N_CONTACT);
            }
        }
    }
    append_records(path, &header(), records)
}

/// One trial's measured stage times.
#[derive(Debug, Clone, PartialEq)]
pub struct Timing {
    pub key: String,
    pub run_s: f64,
    pub fit_s: f64,
    pub samples: usize,
}

/// The columns of timings.csv.
pub const TIMING_COLUMNS: [&str; 4] = ["key", "run_s", "fit_s", "samples"];

impl Timing {
    fn fields(&self) -> Vec<String> {
        vec![self.key.clone(), self.run_s.to_string(), self.fit_s.to_string(), self.samples.to_string()]
    }
}

/// A timings.csv row as the file holds it.
#[derive(serde::Deserialize)]
struct TimingRecord(String, f64, f64, usize);

fn timing_header() -> Vec<String> {
    TIMING_COLUMNS.iter().map(|s| s.to_string()).collect()
}

/// Append timings (never part of determinism checks).
pub fn append_timings(path: &Path, t: &[Timing]) -> Result<()> {
    append_records(path, &timing_header(), t.iter().map(Timing::fields).collect())
}

/// A whole timings file: the header, then the timings in the given order.
pub fn timings_bytes(path: &Path, t: &[&Timing]) -> Result<Vec<u8>> {
    csv_text(path, &timing_header(), t.iter().map(|t| t.fields()), true)
}

/// Read timings (missing file = none; a malformed row is an error naming the row and column).
pub fn read_timings(path: &Path) -> Result<Vec<Timing>> {
    let Some(rows) = Rows::open_if_exists(path, Trim::None)? else { return Ok(vec![]) };
    rows.expect_header(&TIMING_COLUMNS)?;
    Ok(rows.all::<TimingRecord>()?.into_iter().map(|TimingRecord(key, run_s, fit_s, samples)| Timing { key, run_s, fit_s, samples }).collect())
}

/// File name of the training curves of models that train their own weights.
pub const TRAINING: &str = "training.csv";

/// Append the training curves of trials (`key`, one row per epoch), like the timings outside
/// the determinism contract of `results.csv` (the curve is reproducible on one machine only).
pub fn append_curves(path: &Path, curves: &[(&str, &[Epoch])]) -> Result<()> {
    append_records(path, &curve_header(), curve_records(curves))
}

/// A whole training-curves file: the header, then the curves in the given order.
pub fn curves_bytes(path: &Path, curves: &[(&str, &[Epoch])]) -> Result<Vec<u8>> {
    csv_text(path, &curve_header(), curve_records(curves), true)
}

fn curve_header() -> Vec<String> {
    CURVE_COLUMNS.iter().map(|s| s.to_string()).collect()
}

fn curve_records(curves: &[(&str, &[Epoch])]) -> Vec<Vec<String>> {
    curves
        .iter()
        .flat_map(|(key, c)| c.iter().map(move |e| vec![key.to_string(), e.epoch.to_string(), format!("{:e}", e.train_mse), format!("{:e}", e.val_mse), format!("{:e}", e.lr)]))
        .collect()
}

/// Columns of [`TRAINING`].
const CURVE_COLUMNS: [&str; 5] = ["key", "epoch", "train_mse", "val_mse", "lr"];

#[derive(serde::Deserialize)]
struct CurveRecord(String, usize, f64, f64, f64);

/// Read training curves (missing file = none): (key, epoch) in file order; a malformed row is
/// an error naming the file, line and column.
pub fn read_curves(path: &Path) -> Result<Vec<(String, Epoch)>> {
    let Some(rows) = Rows::open_if_exists(path, Trim::None)? else { return Ok(vec![]) };
    rows.expect_header(&CURVE_COLUMNS)?;
    Ok(rows.all::<CurveRecord>()?.into_iter().map(|CurveRecord(key, epoch, train_mse, val_mse, lr)| (key, Epoch { epoch, train_mse, val_mse, lr })).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_torn_last_line_is_dropped_and_whole_rows_kept() {
        let dir = std::env::temp_dir().join(format!("resbench-torn-{}", std::process::id()));
        let p = dir.join(RESULTS);
        let _ = std::fs::remove_dir_all(&dir);
        append(&p, &[row(true), row(false)]).unwrap();
        let whole = std::fs::read(&p).unwrap();
        let line = row(true).to_line();
        std::fs::write(&p, [&whole[..], &line.as_bytes()[..line.len() / 2]].concat()).unwrap();
        assert!(read(&p).is_err(), "a torn row does not parse");
        assert!(repair(&p).unwrap().is_some());
        assert_eq!(std::fs::read(&p).unwrap(), whole);
        assert_eq!(read(&p).unwrap().len(), 2);
        assert!(repair(&p).unwrap().is_none(), "a whole file is left alone");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    fn row(val: bool) -> ResultRow {
        let mut m = Metrics::default();
        m.legs[2].mse = 0.125;
        m.legs[3].r = -0.3333333333333333;
        m.mean.std_pct = 6.81;
        ResultRow {
            key: "a|b;c=1|flat".into(),
            model: "m".into(),
            kind: "identity".into(),
            params: "c=1".into(),
            terrain: "flat".into(),
            scenario: "clean".into(),
            seed: 3,
            ridge: 1e-6,
            n_train: 4000,
            n_val: if val { 800 } else { 0 },
            n_test: 1000,
            neurons: 18,
            state_dim: 14,
            trainable_params: 60,
            fixed_params: 99,
            synaptic_events: 1 << 40,
            neuron_updates: 7,
            multiply_adds: 0,
            ops_per_sample: 12.5,
            silent: false,
            train: m,
            val: val.then_some(m),
            test: m,
            contact: val.then_some([ContactScore { accuracy: 0.75, f1: 0.8 }; N_LEGS]),
        }
    }

    #[test]
    fn rows_survive_a_write_read_cycle_exactly() {
        let dir = std::env::temp_dir().join(format!("resbench-store-{}", std::process::id()));
        let p = dir.join(RESULTS);
        let _ = std::fs::remove_file(&p);
        append(&p, &[row(true)]).unwrap();
        append(&p, &[row(false)]).unwrap();
        let back = read(&p).unwrap();
        assert_eq!(back, vec![row(true), row(false)]);
        let text = std::fs::read_to_string(&p).unwrap();
        assert_eq!(text.lines().count(), 3, "one header then one line per row");
        assert_eq!(Rows::open(&p, Trim::None).unwrap().header().len(), 20 + 60 + 8);
        // A file from before the contact columns: read without them, appended to in its columns.
        let old = header_without_contact().join(",");
        let cut = |r: &ResultRow| r.to_line().rsplitn(9, ',').last().unwrap().to_string();
        std::fs::write(&p, format!("{old}\n{}\n", cut(&row(false)))).unwrap();
        append(&p, &[row(true)]).unwrap();
        let back = read(&p).unwrap();
        assert_eq!(back, vec![row(false), ResultRow { contact: None, ..row(true) }]);
        let mut rows = Rows::open(&p, Trim::None).unwrap();
        assert_eq!(rows.header().len(), 80);
        while let Some((_, r)) = rows.next_record().unwrap() {
            assert_eq!(r.len(), 80);
        }
        std::fs::write(&p, "key,other\n").unwrap();
        assert!(read(&p).unwrap_err().to_string().contains("header"));
        let _ = std::fs::remove_dir_all(dir);
    }

    #[test]
    fn a_quoted_crlf_bom_variant_of_a_results_file_reads_the_same_rows() {
        let dir = std::env::temp_dir().join(format!("resbench-store-variant-{}", std::process::id()));
        let (p, q) = (dir.join(RESULTS), dir.join("variant.csv"));
        let _ = std::fs::remove_dir_all(&dir);
        append(&p, &[row(true), row(false)]).unwrap();
        // What a spreadsheet may save: a byte-order mark, CRLF line ends, every field quoted.
        let text = std::fs::read_to_string(&p).unwrap();
        let mut w = csv::WriterBuilder::new().quote_style(csv::QuoteStyle::Always).terminator(csv::Terminator::CRLF).from_writer(b"\xef\xbb\xbf".to_vec());
        let mut rows = Rows::open(&p, Trim::None).unwrap();
        w.write_record(rows.header()).unwrap();
        while let Some((_, r)) = rows.next_record().unwrap() {
            w.write_record(r).unwrap();
        }
        std::fs::write(&q, w.into_inner().unwrap()).unwrap();
        assert!(std::fs::read_to_string(&q).unwrap().starts_with("\u{feff}\"key\",\"model\""));
        assert_eq!(read(&q).unwrap(), read(&p).unwrap());
        assert_eq!(read(&q).unwrap(), vec![row(true), row(false)]);
        // A bad cell is named by row and column.
        std::fs::write(&q, text.replacen(",3,0.000001,", ",three,0.000001,", 1)).unwrap();
        assert_eq!(read(&q).unwrap_err().to_string(), format!("{}: row 2, column `seed`: `three` is not a non-negative integer", q.display()));
        // Timings too.
        let t = Timing { key: "k|1".into(), run_s: 0.25, fit_s: 1e-3, samples: 10 };
        append_timings(&dir.join(TIMINGS), &[t.clone()]).unwrap();
        assert_eq!(std::fs::read_to_string(dir.join(TIMINGS)).unwrap(), "key,run_s,fit_s,samples\nk|1,0.25,0.001,10\n");
        std::fs::write(&q, "\u{feff}key,run_s,fit_s,samples\r\n\"k|1\",0.25,0.001,10\r\n").unwrap();
        assert_eq!(read_timings(&q).unwrap(), vec![t]);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
