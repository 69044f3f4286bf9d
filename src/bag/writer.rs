//! Writing estimates as a ROS 2 bag (MCAP, docs/deployment.md §2).
//!
//! Per sample, stamped with the input sample's time (header stamp, log time and publish time
//! alike, so tools that plot by either agree):
//!
//! * `/grf_estimate/<leg>` (FR, HR, FL, HL): `geometry_msgs/msg/WrenchStamped`, frame
//!   `<leg>_foot`, the estimated vertical GRF in `wrench.force.<component>` — in the mapping's
//!   convention (sign, unit, component: `mapping::GrfMap::to_message`), so that with the mapping
//!   the bag was imported with, estimate and measurement overlay; with the default mapping,
//!   newtons in `force.z`, positive pushing the robot up. The other components are 0.
//! * `/grf_estimate/contact/<leg>`: `std_msgs/msg/Bool`, true = stance (the contact classifier).
//!
//! Schemas are `ros2msg` text (`messages::schema_text`), messages CDR, chunks zstd-compressed,
//! with a summary and message indexes (Foxglove, PlotJuggler, `ros2 bag` and the Python readers
//! open it). A metadata record `resbench` names the estimator and the input. The file is written
//! to a temporary sibling and renamed into place by [`EstimateBag::finish`].

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use mcap::records::MessageHeader;

use super::mapping::{Axis, GrfMap, Mapping};
use super::messages::{self, encode, names, Bool, Header, Time, Vector3, Wrench, WrenchStamped};
use crate::data::channels::{LEGS, N_LEGS};
use crate::error::{Error, Result};

/// The topics written: forces, then contacts, in leg order.
pub fn topics() -> (Vec<String>, Vec<String>) {
    (LEGS.iter().map(|l| format!("/grf_estimate/{l}")).collect(), LEGS.iter().map(|l| format!("/grf_estimate/contact/{l}")).collect())
}

/// An estimate bag being written.
pub struct EstimateBag {
    path: PathBuf,
    tmp: PathBuf,
    writer: Option<mcap::Writer<BufWriter<File>>>,
    force: [u16; N_LEGS],
    contact: [u16; N_LEGS],
    sequence: u32,
    grf: GrfMap,
    last_ns: Option<i64>,
    /// Samples written.
    pub samples: u64,
}

fn werr(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::data(path, format!("cannot write the MCAP bag: {e}"))
}

impl EstimateBag {
    /// Start a bag at `path`; `mapping` gives the force convention; `meta` goes into the
    /// `resbench` metadata record (estimator, input, …).
    pub fn create(path: &Path, mapping: &Mapping, meta: BTreeMap<String, String>) -> Result<EstimateBag> {
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
        }
        let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        let tmp = path.with_file_name(format!(".{name}.{}.tmp", std::process::id()));
        let file = File::create(&tmp).map_err(|e| Error::io(&tmp, e))?;
        let opts = mcap::WriteOptions::new().profile("ros2").library(format!("resbench {}", super::RESBENCH_VERSION));
        let mut w = opts.create(BufWriter::new(file)).map_err(|e| werr(path, e))?;
        let schema = |w: &mut mcap::Writer<BufWriter<File>>, name: &str| -> Result<u16> {
            let text = messages::schema_text(name).unwrap_or_default();
            w.add_schema(name, "ros2msg", text.as_bytes()).map_err(|e| werr(path, e))
        };
        let ws = schema(&mut w, names::WRENCH_STAMPED)?;
        let bs = schema(&mut w, names::BOOL)?;
        let (ft, ct) = topics();
        let mut force = [0; N_LEGS];
        let mut contact = [0; N_LEGS];
        let none = BTreeMap::new();
        for l in 0..N_LEGS {
            force[l] = w.add_channel(ws, &ft[l], "cdr", &none).map_err(|e| werr(path, e))?;
            contact[l] = w.add_channel(bs, &ct[l], "cdr", &none).map_err(|e| werr(path, e))?;
        }
        w.write_metadata(&mcap::records::Metadata { name: "resbench".into(), metadata: meta }).map_err(|e| werr(path, e))?;
        Ok(EstimateBag { path: path.to_path_buf(), tmp, writer: Some(w), force, contact, sequence: 0, grf: mapping.grf.clone(), last_ns: None, samples: 0 })
    }

    /// Write one sample's estimates at `stamp_ns` (ns since the epoch, ≥ 0).
    pub fn write(&mut self, stamp_ns: i64, grf_n: &[f64; N_LEGS], stance: &[bool; N_LEGS]) -> Result<()> {
        if !(0..=i32::MAX as i64 * 1_000_000_000).contains(&stamp_ns) {
            return Err(Error::data(&self.path, format!("sample time {stamp_ns} ns is outside the ROS 2 time range (0 … 2³¹ s since the epoch)")));
        }
        let w = self.writer.as_mut().ok_or_else(|| Error::data(&self.path, "the bag is already finished"))?;
        let t = stamp_ns as u64;
        self.sequence += 1;
        for l in 0..N_LEGS {
            let v = self.grf.to_message(l, grf_n[l]);
            let axis = match &self.grf.source {
                super::mapping::GrfSource::Wrench { component, .. } => *component,
                super::mapping::GrfSource::Array { .. } => Axis::Z,
            };
            let mut force = Vector3::default();
            match axis {
                Axis::X => force.x = v,
                Axis::Y => force.y = v,
                Axis::Z => force.z = v,
            }
            let msg = WrenchStamped {
                header: Header { stamp: Time::from_ns(stamp_ns), frame_id: format!("{}_foot", LEGS[l]) },
                wrench: Wrench { force, torque: Vector3::default() },
            };
            let h = MessageHeader { channel_id: self.force[l], sequence: self.sequence, log_time: t, publish_time: t };
            w.write_to_known_channel(&h, &encode(&msg)).map_err(|e| werr(&self.path, e))?;
            let h = MessageHeader { channel_id: self.contact[l], sequence: self.sequence, log_time: t, publish_time: t };
            w.write_to_known_channel(&h, &encode(&Bool { data: stance[l] })).map_err(|e| werr(&self.path, e))?;
        }
        self.last_ns = Some(stamp_ns);
        self.samples += 1;
        Ok(())
    }

    /// Finish the file (summary, indexes) and move it into place.
    pub fn finish(mut self) -> Result<PathBuf> {
        let mut w = self.writer.take().ok_or_else(|| Error::data(&self.path, "the bag is already finished"))?;
        w.finish().map_err(|e| werr(&self.path, e))?;
        let inner = w.into_inner();
        let file = inner.into_inner().map_err(|e| Error::io(&self.tmp, e.into_error()))?;
        file.sync_all().map_err(|e| Error::io(&self.tmp, e))?;
        std::fs::rename(&self.tmp, &self.path).map_err(|e| Error::io(&self.path, e))?;
        Ok(self.path.clone())
    }
}

impl Drop for EstimateBag {
    fn drop(&mut self) {
        if self.writer.is_some() {
            // Not finished (an error on the way): no half-written bag is left behind.
            if let Some(mut w) = self.writer.take() {
                let _ = w.finish();
            }
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}

/// How [`write_robot_bag`] records a dataset as a robot would.
#[derive(Debug, Clone)]
pub struct RobotBagSpec {
    /// Bag time of the dataset's first sample, ns since the epoch.
    pub base_ns: i64,
    /// JointState rate, Hz, and the stamps' uniform jitter (± ns).
    pub joint_hz: f64,
    pub jitter_ns: i64,
    /// WrenchStamped rate per foot, Hz (`None`: no GRF topics).
    pub force_hz: Option<f64>,
    /// Chunk size in bytes (`None`: the writer's default).
    pub chunk_size: Option<u64>,
    pub seed: u64,
}

impl Default for RobotBagSpec {
    fn default() -> Self {
        RobotBagSpec { base_ns: 1_700_000_000_000_000_000, joint_hz: 500.0, jitter_ns: 1_000_000, force_hz: Some(1000.0), chunk_size: None, seed: 1 }
    }
}

/// Write `ds` as a ROS 2 bag at robot rates with this module's own writer (for benchmarks and
/// tests of the import; the Python tests use an independent writer): JointState on
/// `/joint_states` (names `FR_h1` … `HL_k`) and WrenchStamped on `/foot_force/<leg>`, every value
/// the linear interpolation of the samples at the message's stamp, topics interleaved by log
/// time (= stamp + 0.2 ms). Returns the number of messages written.
pub fn write_robot_bag(path: &Path, ds: &crate::data::Dataset, spec: &RobotBagSpec) -> Result<u64> {
    use rand::RngExt;
    let n = ds.len();
    if n < 2 {
        return Err(Error::data(path, "a robot bag needs at least 2 samples"));
    }
    let t0 = ds.t_s[0];
    let end_ns = ((ds.t_s[n - 1] - t0) * 1e9).round() as i64;
    let interp = |col: ndarray::ArrayView1<f64>, ns: i64| -> f64 {
        let t = t0 + ns.clamp(0, end_ns) as f64 * 1e-9;
        let k = ds.t_s.as_slice().map_or(0, |ts| ts.partition_point(|x| *x <= t)).clamp(1, n - 1);
        let (a, b) = (ds.t_s[k - 1], ds.t_s[k]);
        let f = ((t - a) / (b - a)).clamp(0.0, 1.0);
        col[k - 1] + f * (col[k] - col[k - 1])
    };
    let mut rng = crate::seed::rng(spec.seed, crate::seed::Purpose::Sim);
    // (log time, topic index, stamp): topic 0 = joints, 1 + leg = forces
    let mut events: Vec<(i64, usize, i64)> = Vec::new();
    let js_step = (1e9 / spec.joint_hz).round() as i64;
    let mut s = 0;
    while s <= end_ns {
        let j = if spec.jitter_ns > 0 { rng.random_range(-spec.jitter_ns..=spec.jitter_ns) } else { 0 };
        events.push((s + j + 200_000, 0, s + j));
        s += js_step;
    }
    if let Some(hz) = spec.force_hz {
        let step = (1e9 / hz).round() as i64;
        for l in 0..N_LEGS {
            let mut s = 0;
            while s <= end_ns {
                events.push((s + 100_000 + 10_000 * l as i64, 1 + l, s));
                s += step;
            }
        }
    }
    events.sort_unstable();
    let file = File::create(path).map_err(|e| Error::io(path, e))?;
    let mut opts = mcap::WriteOptions::new().profile("ros2").library(format!("resbench {}", super::RESBENCH_VERSION));
    if let Some(c) = spec.chunk_size {
        opts = opts.chunk_size(Some(c));
    }
    let mut w = opts.create(BufWriter::new(file)).map_err(|e| werr(path, e))?;
    let text = |n: &str| messages::schema_text(n).unwrap_or_default();
    let jss = w.add_schema(names::JOINT_STATE, "ros2msg", text(names::JOINT_STATE).as_bytes()).map_err(|e| werr(path, e))?;
    let wss = w.add_schema(names::WRENCH_STAMPED, "ros2msg", text(names::WRENCH_STAMPED).as_bytes()).map_err(|e| werr(path, e))?;
    let none = BTreeMap::new();
    let mut ch = vec![w.add_channel(jss, "/joint_states", "cdr", &none).map_err(|e| werr(path, e))?];
    if spec.force_hz.is_some() {
        for l in LEGS {
            ch.push(w.add_channel(wss, &format!("/foot_force/{l}"), "cdr", &none).map_err(|e| werr(path, e))?);
        }
    }
    let names_v = super::mapping::schema_joints();
    let mut js = messages::JointState { name: names_v, position: vec![0.0; 12], ..Default::default() };
    let mut seq = [0u32; 1 + N_LEGS];
    for (log, topic, stamp) in &events {
        let ns = spec.base_ns + stamp;
        let data = if *topic == 0 {
            js.header.stamp = Time::from_ns(ns);
            js.effort = (0..crate::data::channels::N_TORQUES).map(|c| interp(ds.torques.column(c), *stamp)).collect();
            encode(&js)
        } else {
            let l = topic - 1;
            let z = interp(ds.grf.column(l), *stamp);
            encode(&WrenchStamped {
                header: Header { stamp: Time::from_ns(ns), frame_id: format!("{}_foot", LEGS[l]) },
                wrench: Wrench { force: Vector3 { x: 0.0, y: 0.0, z }, torque: Vector3::default() },
            })
        };
        seq[*topic] += 1;
        let t = (spec.base_ns + log) as u64;
        let h = MessageHeader { channel_id: ch[*topic], sequence: seq[*topic], log_time: t, publish_time: ns as u64 };
        w.write_to_known_channel(&h, &data).map_err(|e| werr(path, e))?;
    }
    w.finish().map_err(|e| werr(path, e))?;
    Ok(events.len() as u64)
}
