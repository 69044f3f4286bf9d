//! `estimate` as a library function: torque rows in (CSV text in the dataset schema, GRF columns
//! optional, or the rows of an imported bag), one output row per input row out, flushed at once.
//!
//! Input: a header naming at least `t_s` and the 12 torque columns (any order, extra columns
//! ignored; the four `grf_*` columns all or none), then one sample per line. Lines are read one at
//! a time as they arrive (a partial line waits for its newline or the end of input), so a robot
//! can pipe its samples in. A malformed row (wrong field count, a cell that is not a finite
//! number) is an error naming the line (1-based, header = line 1) and the column; with
//! `skip_bad` it is skipped (no output row, the reservoir does not advance) and counted.
//!
//! Time: each row's `t_s` is checked against the estimator's sample period P (the training
//! data's, `format::DatasetInfo::sample_period_s`) by the rule of `data::timing`: a row more than
//! half a period late is a gap (with the number of samples missing), one less than half a period
//! after the previous is a repeat, one before it a step back (docs/deployment.md §3). By
//! `on_gap`: `Warn` (default) reports each as it happens (the first `TimeLog::KEEP`) and counts
//! them all; `Error` stops with an error naming the line, the time and the size; `Reset` reports,
//! counts and restarts the reservoir and its washout before stepping the row.
//!
//! Output: `t_s,grf_FR,grf_HR,grf_FL,grf_HL,contact_FR,contact_HR,contact_FL,contact_HL` — the
//! GRFs in newtons (shortest decimal that reads back as the same f64), contact 1 = stance; with a
//! [`Sinks::bag`], the same estimates as ROS 2 messages (`bag::writer`). With GRF columns, the
//! summary carries the metrics of the rows after the washout (min–max units, as Table I; after a
//! reset, the washout counts again) and the contact accuracy and F1 per leg.

use std::io::{BufRead, Write};

use ndarray::Array2;

use super::{Estimator, OnlineEstimator};
use crate::bag::{EstimateBag, Imported};
use crate::data::channels::{grf_column, torque_columns, N_LEGS, N_TORQUES, TIME_COLUMN};
use crate::data::timing::{classify, OnGap, Step, TimeLog};
use crate::error::{Error, Result};
use crate::metrics::{metrics, Metrics};
use crate::readout::contact::{Confusion, ContactScore};
use crate::readout::Rls;

/// How to stream.
#[derive(Debug, Clone, Default)]
pub struct StreamOptions {
    /// Name of the input in error messages (`<stdin>` or a path).
    pub source: String,
    /// Skip malformed rows (counted) instead of stopping at the first.
    pub skip_bad: bool,
    /// Update the GRF readout by RLS whenever a GRF row arrives.
    pub adapt: Option<Rls>,
    /// What to do about a row that is not one period after the previous.
    pub on_gap: OnGap,
    /// The sample period, s, for an estimator file that does not record one (an older file);
    /// if the file has one, this must agree with it.
    pub period_s: Option<f64>,
}

/// What a stream did.
#[derive(Debug, Clone)]
pub struct StreamSummary {
    /// Output rows written.
    pub rows: u64,
    /// Malformed rows skipped, and the first one's error.
    pub skipped: u64,
    pub first_skipped: Option<String>,
    /// RLS updates applied.
    pub updates: u64,
    /// With GRF columns: metrics over the rows after the washout and their count.
    pub metrics: Option<(Metrics, [ContactScore; N_LEGS], usize)>,
    /// The period the rows were checked against (`None`: not checked, the file has none).
    pub period_s: Option<f64>,
    /// Gaps, repeats, step backs (and resets), counted, with the first descriptions.
    pub time: TimeLog,
}

/// Where a stream reports besides its CSV output.
pub struct Sinks<'s> {
    /// Warnings as they happen (one line each, without a trailing newline).
    pub warn: &'s mut dyn FnMut(&str),
    /// Estimates as a ROS 2 bag too.
    pub bag: Option<&'s mut EstimateBag>,
    /// Bag time (ns since the epoch) of `t_s = 0`, for the bag's stamps.
    pub origin_ns: i64,
}

/// The period to check rows against: the estimator's, or `opts.period_s` for a file without one.
pub fn stream_period(est: &Estimator, opts: &StreamOptions) -> Result<Option<f64>> {
    match (est.body.dataset.sample_period_s, opts.period_s) {
        (Some(a), Some(b)) if (a - b).abs() > 1e-9 * a.abs().max(b.abs()) => Err(Error::param(
            "period",
            b,
            &format!("the estimator's sample period {a} s (it was trained on samples that far apart; estimate at that rate or retrain)"),
        )),
        (Some(a), _) => Ok(Some(a)),
        (None, Some(b)) => {
            crate::validate::positive("period", b)?;
            Ok(Some(b))
        }
        (None, None) => Ok(None),
    }
}

/// The output header line.
pub const OUTPUT_HEADER: &str = "t_s,grf_FR,grf_HR,grf_FL,grf_HL,contact_FR,contact_HR,contact_FL,contact_HL";

/// Where the needed columns are.
struct Columns {
    fields: usize,
    time: usize,
    torques: [usize; N_TORQUES],
    grf: Option<[usize; N_LEGS]>,
    names: Vec<String>,
}

fn columns(source: &str, header: &str) -> Result<Columns> {
    let bad = |m: String| Error::data(source, format!("line 1 (header): {m}"));
    let names: Vec<String> = header.split(',').map(|c| c.trim().trim_matches('"').to_string()).collect();
    if names.len() == 1 && names[0].contains([';', '\t']) {
        return Err(bad("the delimiter must be a comma".into()));
    }
    for (i, n) in names.iter().enumerate() {
        if names[..i].contains(n) {
            return Err(bad(format!("column `{n}` is duplicated")));
        }
    }
    let find = |n: &str| names.iter().position(|h| h == n);
    let need = |n: &str| find(n).ok_or_else(|| bad(format!("required column `{n}` is missing (expected t_s and the 12 torque columns tau_FR_h1 … tau_HL_k)")));
    let time = need(TIME_COLUMN)?;
    let tc = torque_columns();
    let mut torques = [0; N_TORQUES];
    for (c, n) in tc.iter().enumerate() {
        torques[c] = need(n)?;
    }
    let g: Vec<Option<usize>> = (0..N_LEGS).map(|l| find(&grf_column(l))).collect();
    let grf = if g.iter().all(Option::is_some) {
        let mut a = [0; N_LEGS];
        for (x, v) in a.iter_mut().zip(&g) {
            *x = v.unwrap_or(0);
        }
        Some(a)
    } else if g.iter().any(Option::is_some) {
        let missing: Vec<String> = (0..N_LEGS).filter(|l| g[*l].is_none()).map(grf_column).collect();
        return Err(bad(format!("GRF columns are all four or none; missing {}", missing.join(", "))));
    } else {
        None
    };
    Ok(Columns { fields: names.len(), time, torques, grf, names })
}

/// Parse one data line into (t, torques, grf); the error names the line and column.
fn parse_row(source: &str, line_no: u64, line: &str, cols: &Columns, buf: &mut Row) -> Result<()> {
    let bad = |m: String| Error::data(source, format!("line {line_no}: {m}"));
    let parts: Vec<&str> = line.split(',').collect();
    if parts.len() != cols.fields {
        return Err(bad(format!("{} fields, the header has {}", parts.len(), cols.fields)));
    }
    let cell = |i: usize| -> Result<f64> {
        let raw = parts[i].trim();
        let name = &cols.names[i];
        if raw.is_empty() {
            return Err(bad(format!("column `{name}`: empty cell; expected a number")));
        }
        let v: f64 = raw.parse().map_err(|_| bad(format!("column `{name}`: `{raw}` is not a number")))?;
        if v.is_finite() { Ok(v) } else { Err(bad(format!("column `{name}`: `{raw}` is not a finite number"))) }
    };
    buf.t = cell(cols.time)?;
    for (c, i) in cols.torques.iter().enumerate() {
        buf.tau[c] = cell(*i)?;
    }
    if let Some(g) = &cols.grf {
        for (l, i) in g.iter().enumerate() {
            buf.grf[l] = cell(*i)?;
        }
    }
    Ok(())
}

struct Row {
    t: f64,
    tau: [f64; N_TORQUES],
    grf: [f64; N_LEGS],
}

/// Stream `input` through a fresh online estimator into `output` (warnings only counted in the
/// summary).
pub fn run_stream(est: &Estimator, input: impl BufRead, output: impl Write, opts: &StreamOptions) -> Result<StreamSummary> {
    run_stream_with(est, input, output, opts, &mut Sinks { warn: &mut |_| {}, bag: None, origin_ns: 0 })
}

/// [`run_stream`] with warnings as they happen and an optional bag of the estimates.
pub fn run_stream_with(est: &Estimator, mut input: impl BufRead, output: impl Write, opts: &StreamOptions, sinks: &mut Sinks) -> Result<StreamSummary> {
    let src = opts.source.as_str();
    let io = |e: std::io::Error| Error::io(src, e);
    let mut line = String::new();
    if input.read_line(&mut line).map_err(io)? == 0 {
        return Err(Error::data(src, "the input is empty; expected a header line t_s,tau_FR_h1,…"));
    }
    let cols = columns(src, line.trim_start_matches('\u{feff}').trim_end_matches(['\n', '\r']))?;
    let mut core = Core::new(est, output, opts, sinks, cols.grf.is_some())?;
    let mut row = Row { t: 0.0, tau: [0.0; N_TORQUES], grf: [0.0; N_LEGS] };
    let mut line_no = 1u64;
    loop {
        line.clear();
        if input.read_line(&mut line).map_err(io)? == 0 {
            break;
        }
        line_no += 1;
        let text = line.trim_end_matches(['\n', '\r']);
        if text.trim().is_empty() {
            continue;
        }
        match parse_row(src, line_no, text, &cols, &mut row) {
            Ok(()) => {
                let grf = cols.grf.as_ref().map(|_| &row.grf);
                core.row(&format!("line {line_no}"), row.t, &row.tau, grf, None)?;
            }
            Err(err) if opts.skip_bad => core.skip(err),
            Err(err) => return Err(err),
        }
    }
    core.finish()
}

/// Stream the rows of an imported bag (`bag::import`): the same checks and outputs as
/// [`run_stream_with`], rows named by their number and bag time, bag stamps the rows' own.
pub fn run_imported(est: &Estimator, bag: &Imported, output: impl Write, opts: &StreamOptions, sinks: &mut Sinks) -> Result<StreamSummary> {
    let mut core = Core::new(est, output, opts, sinks, bag.grf.is_some())?;
    for r in 0..bag.len() {
        let grf = bag.grf.as_ref().map(|g| &g[r]);
        let at = format!("sample {} (bag time {})", r + 1, crate::bag::reader::ns_text(bag.stamps_ns[r] as u64));
        core.row(&at, bag.t_s[r], &bag.torques[r], grf, Some(bag.stamps_ns[r]))?;
    }
    core.finish()
}

/// The per-row work shared by both inputs: time check, step, outputs, metrics.
struct Core<'e, 's, 'k, W: Write> {
    est: &'e Estimator,
    online: OnlineEstimator<'e>,
    out: W,
    opts: &'s StreamOptions,
    sinks: &'s mut Sinks<'k>,
    period: Option<f64>,
    prev_t: Option<f64>,
    has_grf: bool,
    s: StreamSummary,
    truth: Vec<f64>,
    pred: Vec<f64>,
    confusion: [Confusion; N_LEGS],
}

fn out_io(e: std::io::Error) -> Error {
    Error::io("<output>", e)
}

impl<'e, 's, 'k, W: Write> Core<'e, 's, 'k, W> {
    fn new(est: &'e Estimator, mut out: W, opts: &'s StreamOptions, sinks: &'s mut Sinks<'k>, has_grf: bool) -> Result<Self> {
        let period = stream_period(est, opts)?;
        if period.is_none() {
            (sinks.warn)(&format!(
                "warning: {}: the estimator file records no sample period (it was written before resbench did): the rows' t_s are not checked; pass --period SECONDS or retrain",
                opts.source
            ));
        }
        let online = est.online(opts.adapt)?;
        writeln!(out, "{OUTPUT_HEADER}").map_err(out_io)?;
        out.flush().map_err(out_io)?;
        let s = StreamSummary { rows: 0, skipped: 0, first_skipped: None, updates: 0, metrics: None, period_s: period, time: TimeLog::default() };
        Ok(Core { est, online, out, opts, sinks, period, prev_t: None, has_grf, s, truth: vec![], pred: vec![], confusion: [Confusion::default(); N_LEGS] })
    }

    fn skip(&mut self, err: Error) {
        self.s.skipped += 1;
        self.s.first_skipped.get_or_insert_with(|| err.to_string());
    }

    /// One row: `at` names it in messages; `stamp_ns` is its bag time if it has one.
    fn row(&mut self, at: &str, t: f64, tau: &[f64; N_TORQUES], grf: Option<&[f64; N_LEGS]>, stamp_ns: Option<i64>) -> Result<()> {
        let src = self.opts.source.as_str();
        if let (Some(p), Some(prev)) = (self.period, self.prev_t) {
            let step = classify(prev, t, p);
            if step != Step::OnTime {
                let what = step.describe(prev, t, p, "t_s");
                match self.opts.on_gap {
                    OnGap::Error => return Err(Error::data(src, format!("{at}: {what} (--on-gap error)"))),
                    OnGap::Warn => {
                        if self.s.time.add(&step, || format!("{at}: {what}")) {
                            (self.sinks.warn)(&format!("warning: {src}: {at}: {what}"));
                        }
                    }
                    OnGap::Reset => {
                        self.online.reset()?;
                        self.s.time.resets += 1;
                        let washout = self.online.washout();
                        let text = format!("{at}: {what}; the reservoir restarts here ({washout}-sample washout)");
                        if self.s.time.add(&step, || text.clone()) {
                            (self.sinks.warn)(&format!("warning: {src}: {text}"));
                        }
                    }
                }
            }
        }
        let e = match self.online.step(tau, grf.map(|g| &g[..])) {
            Ok(e) => e,
            Err(err) => {
                let err = Error::data(src, format!("{at}: {err}"));
                if self.opts.skip_bad {
                    self.skip(err);
                    return Ok(());
                }
                return Err(err);
            }
        };
        self.prev_t = Some(t);
        let c = |b: bool| if b { 1 } else { 0 };
        writeln!(
            self.out,
            "{},{},{},{},{},{},{},{},{}",
            t, e.grf_n[0], e.grf_n[1], e.grf_n[2], e.grf_n[3],
            c(e.stance[0]), c(e.stance[1]), c(e.stance[2]), c(e.stance[3])
        )
        .map_err(out_io)?;
        self.out.flush().map_err(out_io)?;
        if let Some(bag) = self.sinks.bag.as_deref_mut() {
            let ns = match stamp_ns {
                Some(ns) => ns,
                None => {
                    // whole nanoseconds: an f64 of 1.7e18 ns would round to 256 ns
                    let rel = (t * 1e9).round();
                    let ns = (rel.abs() < 9.0e18).then(|| self.sinks.origin_ns.checked_add(rel as i64)).flatten();
                    ns.ok_or_else(|| Error::data(src, format!("{at}: t_s = {t} s after bag time {} ns is outside the ROS 2 time range", self.sinks.origin_ns)))?
                }
            };
            bag.write(ns, &e.grf_n, &e.stance)?;
        }
        self.s.rows += 1;
        if let (Some(g), true) = (grf, self.online.since_reset() > self.online.washout()) {
            let b = &self.est.body;
            let threshold = b.contact.threshold_n.0[0];
            for (l, &gl) in g.iter().enumerate() {
                self.truth.push((gl - b.grf_scaling.min.0[l]) / b.grf_scaling.span.0[l]);
                self.pred.push(e.grf_scaled[l]);
                self.confusion[l].add(gl > threshold, e.stance[l]);
            }
        }
        Ok(())
    }

    fn finish(mut self) -> Result<StreamSummary> {
        self.s.updates = self.online.updates();
        if self.has_grf && !self.truth.is_empty() {
            let n = self.truth.len() / N_LEGS;
            let y = Array2::from_shape_vec((n, N_LEGS), std::mem::take(&mut self.truth)).expect("n × 4");
            let p = Array2::from_shape_vec((n, N_LEGS), std::mem::take(&mut self.pred)).expect("n × 4");
            let mut scores = [ContactScore::default(); N_LEGS];
            for (sc, cf) in scores.iter_mut().zip(&self.confusion) {
                *sc = cf.score();
            }
            self.s.metrics = Some((metrics(y.view(), p.view()), scores, n));
        }
        Ok(self.s)
    }
}
