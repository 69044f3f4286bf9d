//! ROS 2 bags (MCAP storage) in and out: a robot's recording to a dataset in the suite's schema
//! (`resbench import`), and estimates back into a bag (`resbench estimate --out`). The formats
//! and rules are in docs/deployment.md; the dataset schema in docs/protocol.md §1.
//!
//! ```text
//! IN.mcap ─ reader (chunk by chunk; unreadable chunks reported, never half-used)
//!         ─ messages (checked CDR decode: JointState, WrenchStamped, Float64/32MultiArray)
//!         ─ mapping (topics, joint names, signs, units; TOML, unknown keys refused)
//!         ─ resample (windows (T − P, T] on the bag clock: mean or last; gaps, repeats and
//!                     step backs counted or fatal, `data::timing::OnGap`)
//!         ─ Imported ─► Dataset (CSV + sidecar) or the estimator's stream (deploy::stream)
//! estimates ─ writer (WrenchStamped + Bool per foot, ros2msg schemas) ─► OUT.mcap
//! ```
//!
//! Layering: `bag` uses `data` (schema, timing rule, CSV writing) and nothing above it; `deploy`
//! uses `bag`.

pub mod mapping;
pub mod messages;
pub mod reader;
pub mod resample;
pub mod writer;

use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

use ndarray::{Array1, Array2};
use serde_json::json;

use crate::data::channels::{grf_column, LEGS, N_LEGS, N_TORQUES};
use crate::data::timing::{secs, OnGap, TimeLog};
use crate::data::Dataset;
use crate::error::{Error, Result};
pub use mapping::{GrfSource, Mapping, Stamps};
use messages::names;
use reader::{ns_text, Bag, Unreadable};
pub use resample::Resample;
pub use writer::EstimateBag;

/// The resbench version (for the sidecar and the bag's metadata).
pub const RESBENCH_VERSION: &str = env!("CARGO_PKG_VERSION");

/// The extra CSV column holding the torque topic's messages per sample window.
pub const TORQUE_COUNT_COLUMN: &str = "msgs_torque";

/// How to import.
#[derive(Debug, Clone)]
pub struct ImportOptions {
    pub mapping: Mapping,
    /// Sample period, s (default 0.05).
    pub period_s: f64,
    pub resample: Resample,
    /// Default time source (a mapping section may override it for its topic).
    pub stamps: Stamps,
    /// Gaps, repeats, step backs and unreadable chunks: error, or warn and count (`Reset` is
    /// the same as `Warn` here: the import has no reservoir).
    pub on_gap: OnGap,
    /// GRF topics are required (`import`); without, a bag with none of them gives torques only
    /// (`estimate --bag`), but one with some of them and not others is an error.
    pub require_grf: bool,
    /// Resampled GRFs below 0 N are set to 0 and counted (else they are an error).
    pub clamp_grf: bool,
}

impl Default for ImportOptions {
    fn default() -> Self {
        ImportOptions {
            mapping: Mapping::default(),
            period_s: 0.05,
            resample: Resample::Mean,
            stamps: Stamps::Header,
            on_gap: OnGap::Warn,
            require_grf: true,
            clamp_grf: false,
        }
    }
}

/// A bag resampled onto the sample grid.
#[derive(Debug, Clone)]
pub struct Imported {
    pub bag: PathBuf,
    /// Bag time of the first row (`t_s = 0`), ns since the epoch.
    pub origin_ns: i64,
    pub period_ns: i64,
    /// Row times, s since `origin_ns` (`k · period` for the row of window `start + k`).
    pub t_s: Vec<f64>,
    /// Bag time of each row, ns.
    pub stamps_ns: Vec<i64>,
    pub torques: Vec<[f64; N_TORQUES]>,
    /// `None`: the bag has no GRF topic (allowed without `require_grf`).
    pub grf: Option<Vec<[f64; N_LEGS]>>,
    /// Extra columns: messages per window of each topic.
    pub counts: Vec<(String, Vec<f64>)>,
    /// Irregular times, counted.
    pub time: TimeLog,
    /// Unreadable parts of the file, described.
    pub unreadable: Vec<String>,
    /// Why the file was read linearly instead of chunk by chunk, if it was.
    pub linear_reason: Option<String>,
    /// Per leg, resampled GRFs below 0 N set to 0 (`clamp_grf`).
    pub clamped: [u64; N_LEGS],
    /// Messages read, and the seconds it took (decode and resampling included).
    pub messages: u64,
    pub seconds: f64,
    /// The sidecar: how the dataset was made.
    pub sidecar: serde_json::Value,
}

impl Imported {
    /// Number of rows.
    pub fn len(&self) -> usize {
        self.t_s.len()
    }

    /// True when there are no rows.
    pub fn is_empty(&self) -> bool {
        self.t_s.is_empty()
    }

    /// As a dataset (needs the GRFs), with the counts as extra columns and the sidecar.
    pub fn to_dataset(&self, source: &Path) -> Result<Dataset> {
        let grf = self.grf.as_ref().ok_or_else(|| Error::data(&self.bag, "the bag has no GRF topic; a dataset needs the four GRFs"))?;
        let n = self.len();
        let t = Array1::from(self.t_s.clone());
        let tau = Array2::from_shape_fn((n, N_TORQUES), |(r, c)| self.torques[r][c]);
        let g = Array2::from_shape_fn((n, N_LEGS), |(r, c)| grf[r][c]);
        let mut ds = Dataset::new(source, t, tau, g);
        ds.extra = self.counts.clone();
        ds.sidecar = Some(self.sidecar.clone());
        Ok(ds)
    }
}

/// What a topic carries, by its schema name.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    JointState,
    Wrench,
    Array64,
    Array32,
}

/// One source of the resampler: a topic and how to turn its messages into values.
struct Src {
    topic: String,
    kinds: &'static [Kind],
    stamps: Stamps,
    /// GRF leg (wrench) or legs (array); torque: none.
    grf: bool,
}

fn expected_types(kinds: &[Kind]) -> String {
    kinds
        .iter()
        .map(|k| match k {
            Kind::JointState => names::JOINT_STATE,
            Kind::Wrench => names::WRENCH_STAMPED,
            Kind::Array64 => names::FLOAT64_MULTI_ARRAY,
            Kind::Array32 => names::FLOAT32_MULTI_ARRAY,
        })
        .collect::<Vec<_>>()
        .join(" or ")
}

fn kind_of(schema: &str) -> Option<Kind> {
    match messages::normalise_type(schema).as_str() {
        names::JOINT_STATE => Some(Kind::JointState),
        names::WRENCH_STAMPED => Some(Kind::Wrench),
        names::FLOAT64_MULTI_ARRAY => Some(Kind::Array64),
        names::FLOAT32_MULTI_ARRAY => Some(Kind::Array32),
        _ => None,
    }
}

/// The period in whole nanoseconds.
pub fn period_ns(period_s: f64) -> Result<i64> {
    crate::validate::in_range("period", period_s, 1e-6, 60.0)?;
    Ok((period_s * 1e9).round() as i64)
}

/// Read a bag and resample it onto the sample grid. `warn` receives warnings as they are found
/// (the first [`TimeLog::KEEP`] irregularities, every unreadable chunk).
pub fn import(path: &Path, opts: &ImportOptions, warn: &mut dyn FnMut(&str)) -> Result<Imported> {
    let started = std::time::Instant::now();
    let p = period_ns(opts.period_s)?;
    let m = &opts.mapping;
    let mut bag = Bag::open(path)?;
    let err = |msg: String| Error::data(path, msg);

    // Sources: the torque topic, then the GRF topic(s).
    let torque_stamps = m.torque.stamps.unwrap_or(opts.stamps);
    let grf_stamps = m.grf.stamps.unwrap_or(opts.stamps);
    let mut srcs = vec![Src { topic: m.torque.topic.clone(), kinds: &[Kind::JointState], stamps: torque_stamps, grf: false }];
    let mut widths = vec![(m.torque.topic.clone(), N_TORQUES)];
    match &m.grf.source {
        GrfSource::Wrench { topics, .. } => {
            for t in topics {
                srcs.push(Src { topic: t.clone(), kinds: &[Kind::Wrench], stamps: grf_stamps, grf: true });
                widths.push((t.clone(), 1));
            }
        }
        GrfSource::Array { topic, .. } => {
            srcs.push(Src { topic: topic.clone(), kinds: &[Kind::Array64, Kind::Array32], stamps: grf_stamps, grf: true });
            widths.push((topic.clone(), N_LEGS));
        }
    }
    let by_topic: HashMap<String, usize> = srcs.iter().enumerate().map(|(i, s)| (s.topic.clone(), i)).collect();

    // With a summary, check topics and types before reading any message.
    let listed = bag.summary_channels();
    let describe_listed = || {
        listed
            .values()
            .map(|c| format!("{} ({})", c.topic, c.schema.as_ref().map_or("no schema".to_string(), |s| s.name.clone())))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut grf_present = true;
    if !listed.is_empty() {
        let grf_missing: Vec<&str> = srcs.iter().filter(|s| s.grf && !listed.contains_key(&s.topic)).map(|s| s.topic.as_str()).collect();
        let n_grf = srcs.iter().filter(|s| s.grf).count();
        if !opts.require_grf && grf_missing.len() == n_grf {
            grf_present = false;
        }
        for s in &srcs {
            if s.grf && !grf_present {
                continue;
            }
            let Some(c) = listed.get(&s.topic) else {
                let key = if s.grf { "[grf]" } else { "[torque] topic" };
                return Err(err(format!(
                    "topic {} is not in the bag; it has {}; name the right topic in a mapping file ({key}, --map)",
                    s.topic,
                    describe_listed()
                )));
            };
            check_channel(path, c, s)?;
        }
    }

    let mut rs = resample::Resampler::new(p, opts.resample, opts.on_gap, &widths);
    let mut checked: HashMap<u16, Option<usize>> = HashMap::new();
    let mut ignored: BTreeMap<String, (String, u64)> = BTreeMap::new();
    let mut unreadable: Vec<String> = Vec::new();
    let mut name_cache: Vec<String> = Vec::new();
    let mut index_cache: Vec<usize> = Vec::new();
    let mut values = [0.0; N_TORQUES];
    let warn = std::cell::RefCell::new(warn);
    let stats = bag.for_each(
        |msg| {
            let c = msg.channel;
            let slot = match checked.get(&c.id) {
                Some(s) => *s,
                None => {
                    let s = by_topic.get(&c.topic).copied();
                    if let Some(i) = s {
                        check_channel(path, c, &srcs[i])?;
                    }
                    checked.insert(c.id, s);
                    s
                }
            };
            let Some(i) = slot else {
                let e = ignored.entry(c.topic.clone()).or_insert_with(|| (c.schema.as_ref().map_or(String::new(), |s| s.name.clone()), 0));
                e.1 += 1;
                return Ok(());
            };
            let src = &srcs[i];
            let at = || format!("topic {} at log time {}", src.topic, ns_text(msg.log_time));
            let kind = kind_of(c.schema.as_ref().map_or("", |s| s.name.as_str())).unwrap_or(src.kinds[0]);
            let (header_stamp, width) = match kind {
                Kind::JointState => {
                    let js = messages::joint_state(msg.data).map_err(|e| err(format!("{}: cannot decode sensor_msgs/msg/JointState: {e}", at())))?;
                    if js.name != name_cache {
                        index_cache.clear();
                        for (c, want) in m.torque.names.iter().enumerate() {
                            let k = js.name.iter().position(|n| n == want).ok_or_else(|| {
                                err(format!(
                                    "{}: joint `{want}` (schema joint {}) is missing; the message names {}; map the names in a mapping file ([torque.joints], --map)",
                                    at(),
                                    mapping::schema_joints()[c],
                                    if js.name.is_empty() { "no joint".to_string() } else { js.name.join(", ") }
                                ))
                            })?;
                            index_cache.push(k);
                        }
                        name_cache = js.name.clone();
                    }
                    if js.effort.len() != js.name.len() {
                        return Err(err(format!(
                            "{}: `effort` has {} values for {} joint names (a driver that publishes no effort cannot give torques)",
                            at(),
                            js.effort.len(),
                            js.name.len()
                        )));
                    }
                    for (c, &k) in index_cache.iter().enumerate() {
                        let v = js.effort[k];
                        if !v.is_finite() {
                            return Err(err(format!("{}: effort of joint `{}` is {v}; expected a finite number", at(), m.torque.names[c])));
                        }
                        values[c] = m.torque.sign[c] * m.torque.factor * v;
                    }
                    (js.header.stamp, N_TORQUES)
                }
                Kind::Wrench => {
                    let w = messages::wrench_stamped(msg.data).map_err(|e| err(format!("{}: cannot decode geometry_msgs/msg/WrenchStamped: {e}", at())))?;
                    let leg = i - 1;
                    let f = w.wrench.force;
                    let raw = match &m.grf.source {
                        GrfSource::Wrench { component: mapping::Axis::X, .. } => f.x,
                        GrfSource::Wrench { component: mapping::Axis::Y, .. } => f.y,
                        _ => f.z,
                    };
                    if !raw.is_finite() {
                        return Err(err(format!("{}: the force is {raw}; expected a finite number", at())));
                    }
                    values[0] = m.grf.sign[leg] * m.grf.factor * raw;
                    (w.header.stamp, 1)
                }
                Kind::Array64 | Kind::Array32 => {
                    let a = messages::multi_array(msg.data, kind == Kind::Array32)
                        .map_err(|e| err(format!("{}: cannot decode the array message: {e}", at())))?;
                    let GrfSource::Array { index, .. } = &m.grf.source else {
                        return Err(err(format!("{}: an array message on a topic mapped as a WrenchStamped", at())));
                    };
                    for (l, &k) in index.iter().enumerate() {
                        let v = *a.data.get(k).ok_or_else(|| {
                            err(format!("{}: `data` has {} values; [grf.index] {} = {k} needs at least {}", at(), a.data.len(), LEGS[l], k + 1))
                        })?;
                        if !v.is_finite() {
                            return Err(err(format!("{}: data[{k}] ({}) is {v}; expected a finite number", at(), LEGS[l])));
                        }
                        values[l] = m.grf.sign[l] * m.grf.factor * v;
                    }
                    (messages::Time::default(), N_LEGS)
                }
            };
            let stamp = match src.stamps {
                Stamps::Log => i64::try_from(msg.log_time).map_err(|_| err(format!("{}: log time out of range", at())))?,
                Stamps::Header => {
                    if matches!(kind, Kind::Array64 | Kind::Array32) {
                        return Err(err(format!(
                            "topic {}: {} has no header stamp; import with --stamps log, or set stamps = \"log\" in the mapping's [grf]",
                            src.topic,
                            c.schema.as_ref().map_or("this message type", |s| s.name.as_str())
                        )));
                    }
                    if header_stamp.sec < 0 || header_stamp.nanosec >= 1_000_000_000 {
                        return Err(err(format!("{}: header stamp {}.{} is not a valid time", at(), header_stamp.sec, header_stamp.nanosec)));
                    }
                    if header_stamp.ns() == 0 {
                        return Err(err(format!(
                            "{}: header stamp is 0 (the publisher does not set it); import with --stamps log, or set stamps = \"log\" for this topic in the mapping",
                            at()
                        )));
                    }
                    header_stamp.ns()
                }
            };
            match rs.push(i, stamp, &values[..width]) {
                Ok(Some(w)) => (warn.borrow_mut())(&format!("warning: {}: {w}", path.display())),
                Ok(None) => {}
                Err(e) => return Err(err(format!("{e} (--on-gap error)"))),
            }
            Ok(())
        },
        |u: Unreadable| {
            let text = u.describe();
            if opts.on_gap == OnGap::Error {
                return Err(err(format!("{text} (--on-gap error)")));
            }
            (warn.borrow_mut())(&format!("warning: {}: {text}", path.display()));
            unreadable.push(text);
            Ok(())
        },
    )?;
    let warn = warn.into_inner();

    // Topics never seen (no summary, or listed without messages).
    let seen_grf = srcs.iter().enumerate().any(|(i, s)| s.grf && rs.messages(i) > 0);
    if !opts.require_grf && !seen_grf {
        grf_present = false;
    }
    let used: Vec<bool> = srcs.iter().map(|s| !s.grf || grf_present).collect();
    for (i, s) in srcs.iter().enumerate() {
        if used[i] && rs.messages(i) == 0 {
            let others: Vec<String> = ignored.iter().map(|(t, (ty, n))| format!("{t} ({ty}, {n} messages)")).collect();
            return Err(err(format!(
                "topic {} has no message in the bag{}; name the right topic in a mapping file (--map)",
                s.topic,
                if others.is_empty() { String::new() } else { format!(" (unused topics: {})", others.join(", ")) }
            )));
        }
    }
    let (out, time) = rs
        .finish(&used, &mut |w| warn(&format!("warning: {}: {w}", path.display())))
        .map_err(|e| err(if opts.on_gap == OnGap::Error && e.starts_with("gap:") { format!("{e} (--on-gap error)") } else { e }))?;
    if out.windows.is_empty() {
        return Err(err("no sample window has messages of every topic".into()));
    }
    let start = out.windows[0];
    let origin_ns = start * p;
    let period = p as f64 * 1e-9;
    let t_s: Vec<f64> = out.windows.iter().map(|w| (w - start) as f64 * period).collect();
    let stamps_ns: Vec<i64> = out.windows.iter().map(|w| w * p).collect();
    let torques: Vec<[f64; N_TORQUES]> = out.values.iter().map(|r| r[..N_TORQUES].try_into().expect("12 torques")).collect();
    let mut clamped = [(0u64, 0.0f64); N_LEGS];
    let grf = if grf_present {
        let mut rows = Vec::with_capacity(out.values.len());
        for (r, v) in out.values.iter().enumerate() {
            let mut g = [0.0; N_LEGS];
            g.copy_from_slice(&v[N_TORQUES..N_TORQUES + N_LEGS]);
            for (l, x) in g.iter_mut().enumerate() {
                if *x < 0.0 {
                    if !opts.clamp_grf {
                        return Err(err(format!(
                            "{} at t_s = {} s (bag time {}) resamples to {} N; the dataset schema needs vertical GRFs ≥ 0 (docs/protocol.md §1): \
                             if the sensor reports support as negative, set [grf.sign] {} = -1 in the mapping; if it is noise around zero, --clamp-grf sets values below 0 to 0 (counted)",
                            grf_column(l),
                            secs(t_s[r]),
                            ns_text(stamps_ns[r] as u64),
                            x,
                            LEGS[l]
                        )));
                    }
                    clamped[l].0 += 1;
                    clamped[l].1 = clamped[l].1.min(*x);
                    *x = 0.0;
                }
            }
            rows.push(g);
        }
        Some(rows)
    } else {
        None
    };

    // Count columns: one per used topic.
    let mut counts = Vec::new();
    let mut j = 0;
    for (i, s) in srcs.iter().enumerate() {
        if !used[i] {
            continue;
        }
        let name = if !s.grf {
            TORQUE_COUNT_COLUMN.to_string()
        } else {
            match &m.grf.source {
                GrfSource::Wrench { .. } => format!("msgs_grf_{}", LEGS[i - 1]),
                GrfSource::Array { .. } => "msgs_grf".to_string(),
            }
        };
        counts.push((name, out.counts.iter().map(|c| c[j] as f64).collect()));
        j += 1;
    }

    let topic_info: serde_json::Map<String, serde_json::Value> = srcs
        .iter()
        .enumerate()
        .filter(|(i, _)| used[*i])
        .enumerate()
        .map(|(j, (i, s))| {
            let ty = listed.get(&s.topic).and_then(|c| c.schema.as_ref().map(|x| x.name.clone())).unwrap_or_else(|| expected_types(s.kinds));
            (
                s.topic.clone(),
                json!({
                    "type": ty,
                    "stamps": s.stamps.name(),
                    "messages_used": out.messages[i],
                    "messages_per_window": out.per_window[j],
                    "count_column": counts[j].0,
                }),
            )
        })
        .collect();
    let ignored_info: serde_json::Map<String, serde_json::Value> =
        ignored.iter().map(|(t, (ty, n))| (t.clone(), json!({"type": ty, "messages": n}))).collect();
    let seconds = started.elapsed().as_secs_f64();
    let sidecar = json!({
        "generator": "resbench import",
        "version": RESBENCH_VERSION,
        "bag": {
            "path": path.display().to_string(),
            "bytes": stats.bytes,
            "messages": stats.messages,
            "chunks": stats.chunks,
            "read": if stats.indexed { "indexed (chunk by chunk)".to_string() } else { format!("linearly: {}", stats.linear_reason.clone().unwrap_or_default()) },
            "unreadable_chunks": unreadable,
        },
        "sample_period_s": period,
        "time_origin_ns": origin_ns,
        "time_origin": ns_text(origin_ns as u64),
        "window": "the sample at bag time T summarises each topic's messages stamped in (T − period, T]; t_s = T − time_origin",
        "resample": opts.resample.name(),
        "stamps": opts.stamps.name(),
        "on_gap": opts.on_gap.name(),
        "mapping": m,
        "topics": topic_info,
        "ignored_topics": ignored_info,
        "samples": t_s.len(),
        "time_irregularities": time,
        "grf_clamped_to_zero": if opts.clamp_grf {
            json!(LEGS.iter().zip(clamped).map(|(l, (n, min))| (l.to_string(), json!({"count": n, "min_n": min}))).collect::<serde_json::Map<_, _>>())
        } else { serde_json::Value::Null },
        "leg_order": LEGS,
        "units": {"t_s": "s", "tau": "N·m", "grf": "N, vertical, ≥ 0 (docs/protocol.md §1)", "msgs_*": "messages in the sample window"},
    });
    Ok(Imported {
        bag: path.to_path_buf(),
        origin_ns,
        period_ns: p,
        t_s,
        stamps_ns,
        torques,
        grf,
        counts,
        time,
        unreadable,
        clamped: clamped.map(|c| c.0),
        linear_reason: stats.linear_reason.clone(),
        messages: stats.messages,
        seconds,
        sidecar,
    })
}

/// A channel that the mapping reads must carry CDR messages of an expected type.
fn check_channel(path: &Path, c: &mcap::Channel, s: &Src) -> Result<()> {
    let ty = c.schema.as_ref().map(|x| x.name.clone()).unwrap_or_default();
    let kind = kind_of(&ty);
    if !kind.is_some_and(|k| s.kinds.contains(&k)) {
        let hint = if s.grf {
            "set the GRF source in a mapping file ([grf] kind = \"wrench\" or \"array\", --map)"
        } else {
            "name the JointState topic in a mapping file ([torque] topic, --map)"
        };
        return Err(Error::data(
            path,
            format!(
                "topic {} has message type `{}`; expected {}: {hint}",
                s.topic,
                if ty.is_empty() { "(no schema)" } else { &ty },
                expected_types(s.kinds)
            ),
        ));
    }
    if c.message_encoding != "cdr" {
        return Err(Error::data(path, format!("topic {} has message encoding `{}`; expected `cdr` (ROS 2)", s.topic, c.message_encoding)));
    }
    Ok(())
}
