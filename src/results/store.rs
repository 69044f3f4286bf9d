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

    /// The CSV line (no newline).
    pub fn to_line(&self) -> String {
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
        f.join(",")
    }

    fn parse(file: &Path, row: usize, line: &str, with_contact: bool) -> Result<ResultRow> {
        let f: Vec<&str> = line.split(',').collect();
        let n = header().len() - if with_contact { 0 } else { N_CONTACT };
        let cell = |c: usize, msg: String| Error::Cell { file: file.into(), row, column: header()[c].clone(), msg };
        if f.len() != n {
            return Err(Error::data(file, format!("row {row} has {} fields; expected {n}", f.len())));
        }
        let num = |c: usize| -> Result<f64> { f[c].parse::<f64>().map_err(|_| cell(c, format!("`{}` is not a number", f[c]))) };
        let int = |c: usize| -> Result<u64> { f[c].parse::<u64>().map_err(|_| cell(c, format!("`{}` is not an integer", f[c]))) };
        let metrics = |base: usize| -> Result<Option<Metrics>> {
            if f[base].is_empty() {
                return Ok(None);
            }
            let mut m = Metrics::default();
            for l in 0..5 {
                let c = base + 4 * l;
                let lm = LegMetrics { mse: num(c)?, std_pct: num(c + 1)?, signed_std: num(c + 2)?, r: num(c + 3)? };
                if l < 4 { m.legs[l] = lm } else { m.mean = lm }
            }
            Ok(Some(m))
        };
        let b = META.len();
        let missing = |p: &str| Error::data(file, format!("row {row}: the {p} metrics are empty"));
        let c0 = b + 60;
        let contact = if with_contact && !f[c0].is_empty() {
            let mut c = [ContactScore::default(); N_LEGS];
            for (l, s) in c.iter_mut().enumerate() {
                *s = ContactScore { accuracy: num(c0 + 2 * l)?, f1: num(c0 + 2 * l + 1)? };
            }
            Some(c)
        } else {
            None
        };
        Ok(ResultRow {
            key: f[0].into(),
            model: f[1].into(),
            kind: f[2].into(),
            params: f[3].into(),
            terrain: f[4].into(),
            scenario: f[5].into(),
            seed: int(6)?,
            ridge: num(7)?,
            n_train: int(8)? as usize,
            n_val: int(9)? as usize,
            n_test: int(10)? as usize,
            neurons: int(11)? as usize,
            state_dim: int(12)? as usize,
            trainable_params: int(13)? as usize,
            fixed_params: int(14)? as usize,
            synaptic_events: int(15)?,
            neuron_updates: int(16)?,
            multiply_adds: int(17)?,
            ops_per_sample: num(18)?,
            silent: f[19] == "true",
            train: metrics(b)?.ok_or_else(|| missing("train"))?,
            val: metrics(b + 20)?,
            test: metrics(b + 40)?.ok_or_else(|| missing("test"))?,
            contact,
        })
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

/// Read every row of a results file (missing file = no rows).
pub fn read(path: &Path) -> Result<Vec<ResultRow>> {
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(vec![]),
        Err(e) => return Err(Error::io(path, e)),
    };
    let mut lines = text.lines();
    let with_contact = match lines.next() {
        None => return Ok(vec![]),
        Some(h) => header_kind(path, h)?,
    };
    lines.enumerate().filter(|(_, l)| !l.trim().is_empty()).map(|(i, l)| ResultRow::parse(path, i + 2, l, with_contact)).collect()
}

/// True for this version's header, false for one written before the contact columns.
fn header_kind(path: &Path, h: &str) -> Result<bool> {
    if h == header().join(",") {
        Ok(true)
    } else if h == header_without_contact().join(",") {
        Ok(false)
    } else {
        Err(Error::data(path, "the header differs from this version's results columns; move the file away and rerun"))
    }
}

fn append_lines(path: &Path, header: &str, lines: &[String]) -> Result<()> {
    if lines.is_empty() {
        return Ok(());
    }
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    }
    let fresh = std::fs::metadata(path).map(|m| m.len() == 0).unwrap_or(true);
    let mut f = std::fs::OpenOptions::new().create(true).append(true).open(path).map_err(|e| Error::io(path, e))?;
    let mut buf = String::new();
    if fresh {
        buf.push_str(header);
        buf.push('\n');
    }
    for l in lines {
        buf.push_str(l);
        buf.push('\n');
    }
    f.write_all(buf.as_bytes()).and_then(|_| f.sync_data()).map_err(|e| Error::io(path, e))
}

/// Append rows (in the given order), writing the header first if the file is new.
pub fn append(path: &Path, rows: &[ResultRow]) -> Result<()> {
    let mut lines: Vec<String> = rows.iter().map(ResultRow::to_line).collect();
    let existing = std::fs::File::open(path).ok().and_then(|f| {
        let mut first = String::new();
        std::io::BufRead::read_line(&mut std::io::BufReader::new(f), &mut first).ok()?;
        (!first.trim().is_empty()).then(|| first.trim_end_matches(['\n', '\r']).to_string())
    });
    if let Some(h) = existing {
        if !header_kind(path, &h)? {
            // a file from before the contact columns keeps its columns
            for l in &mut lines {
                for _ in 0..N_CONTACT {
                    l.truncate(l.rfind(',').unwrap_or(l.len()));
                }
            }
        }
    }
    append_lines(path, &header().join(","), &lines)
}

/// One trial's measured stage times.
#[derive(Debug, Clone, PartialEq)]
pub struct Timing {
    pub key: String,
    pub run_s: f64,
    pub fit_s: f64,
    pub samples: usize,
}

/// Append timings (never part of determinism checks).
pub fn append_timings(path: &Path, t: &[Timing]) -> Result<()> {
    let lines: Vec<String> = t.iter().map(|t| format!("{},{},{},{}", t.key, t.run_s, t.fit_s, t.samples)).collect();
    append_lines(path, "key,run_s,fit_s,samples", &lines)
}

/// Read timings (missing file = none; malformed lines are an error naming the row).
pub fn read_timings(path: &Path) -> Result<Vec<Timing>> {
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(vec![]),
        Err(e) => return Err(Error::io(path, e)),
    };
    text.lines()
        .enumerate()
        .skip(1)
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(i, l)| {
            let f: Vec<&str> = l.split(',').collect();
            let bad = || Error::data(path, format!("row {}: expected key,run_s,fit_s,samples", i + 1));
            if f.len() != 4 {
                return Err(bad());
            }
            Ok(Timing {
                key: f[0].into(),
                run_s: f[1].parse().map_err(|_| bad())?,
                fit_s: f[2].parse().map_err(|_| bad())?,
                samples: f[3].parse().map_err(|_| bad())?,
            })
        })
        .collect()
}

/// File name of the training curves of models that train their own weights.
pub const TRAINING: &str = "training.csv";

/// Append the training curves of trials (`key`, one row per epoch), like the timings outside
/// the determinism contract of `results.csv` (the curve is reproducible on one machine only).
pub fn append_curves(path: &Path, curves: &[(&str, &[Epoch])]) -> Result<()> {
    append_lines(path, CURVES_HEADER, &curve_lines(curves))
}

/// Header of [`TRAINING`].
pub const CURVES_HEADER: &str = "key,epoch,train_mse,val_mse,lr";

/// The lines of [`TRAINING`] for `curves` (no header).
pub fn curve_lines(curves: &[(&str, &[Epoch])]) -> Vec<String> {
    curves
        .iter()
        .flat_map(|(key, c)| c.iter().map(move |e| format!("{key},{},{:e},{:e},{:e}", e.epoch, e.train_mse, e.val_mse, e.lr)))
        .collect()
}

/// Read training curves (missing file = none): (key, epoch) in file order.
pub fn read_curves(path: &Path) -> Result<Vec<(String, Epoch)>> {
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(vec![]),
        Err(e) => return Err(Error::io(path, e)),
    };
    text.lines()
        .enumerate()
        .skip(1)
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(i, l)| {
            let f: Vec<&str> = l.split(',').collect();
            let bad = || Error::data(path, format!("row {}: expected key,epoch,train_mse,val_mse,lr", i + 1));
            if f.len() != 5 {
                return Err(bad());
            }
            let num = |s: &str| s.parse::<f64>().map_err(|_| bad());
            Ok((f[0].to_string(), Epoch { epoch: f[1].parse().map_err(|_| bad())?, train_mse: num(f[2])?, val_mse: num(f[3])?, lr: num(f[4])? }))
        })
        .collect()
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
        assert_eq!(text.lines().next().unwrap().split(',').count(), 20 + 60 + 8);
        // A file from before the contact columns: read without them, appended to in its columns.
        let old = header_without_contact().join(",");
        let cut = |r: &ResultRow| r.to_line().rsplitn(9, ',').last().unwrap().to_string();
        std::fs::write(&p, format!("{old}\n{}\n", cut(&row(false)))).unwrap();
        append(&p, &[row(true)]).unwrap();
        let back = read(&p).unwrap();
        assert_eq!(back, vec![row(false), ResultRow { contact: None, ..row(true) }]);
        assert!(std::fs::read_to_string(&p).unwrap().lines().all(|l| l.split(',').count() == 80));
        std::fs::write(&p, "key,other\n").unwrap();
        assert!(read(&p).unwrap_err().to_string().contains("header"));
        let _ = std::fs::remove_dir_all(dir);
    }
}
