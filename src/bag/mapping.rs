//! The mapping from a bag's topics and names to the dataset schema (docs/deployment.md §1): a
//! small TOML file, every key optional, unknown keys refused; without a file, the defaults.
//!
//! ```toml
//! [torque]                      # sensor_msgs/msg/JointState, `effort` by joint name
//! topic = "/joint_states"       # default
//! unit = "N.m"                  # N.m (default), mN.m, N.cm, kgf.cm
//! scale = 1.0                   # extra factor (e.g. N·m per reported ampere), > 0
//! stamps = "header"             # this topic's time: header (default: --stamps) or log
//! [torque.joints]               # schema joint = name in the message; default the schema name
//! FR_h1 = "FR_hip_joint"
//! [torque.sign]                 # 1 (default) or -1 per schema joint
//! FR_k = -1
//!
//! [grf]
//! kind = "wrench"               # wrench (default): geometry_msgs/msg/WrenchStamped per foot;
//!                               # array: one std_msgs/msg/Float64MultiArray (or Float32…) with an index per leg
//! component = "z"               # wrench: force.x, force.y or force.z (default)
//! unit = "N"                    # N (default), mN, kN, kgf
//! scale = 1.0
//! stamps = "log"                # an array message has no header: its topic needs log times
//! [grf.topics]                  # wrench: leg = topic; default /foot_force/<leg>
//! FR = "/foot_force/FR"
//! # array: topic = "/foot_forces" and [grf.index] FR = 0, HR = 1, FL = 2, HL = 3
//! [grf.sign]                    # 1 (default) or -1 per leg
//! FR = -1
//! ```
//!
//! A dataset value is `sign × unit × scale × the message's value`; the estimate bag writes its
//! forces back through the inverse (`GrfMap::to_message`), so they overlay the measured ones.
//! Every error names the key.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::data::channels::{JOINTS, LEGS, N_JOINTS, N_LEGS, N_TORQUES};
use crate::error::{Error, Result};

/// Which time a message is placed at.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum Stamps {
    /// The message's `header.stamp` (when the sensor sampled; default).
    #[default]
    Header,
    /// The bag's log time (when the recorder received it).
    Log,
}

impl Stamps {
    pub fn name(self) -> &'static str {
        match self {
            Stamps::Header => "header",
            Stamps::Log => "log",
        }
    }
}

/// Force component of a WrenchStamped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Axis {
    X,
    Y,
    #[default]
    Z,
}

/// How the GRFs are published.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GrfKind {
    #[default]
    Wrench,
    Array,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileMapping {
    torque: Option<FileTorque>,
    grf: Option<FileGrf>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileTorque {
    topic: Option<String>,
    unit: Option<String>,
    scale: Option<f64>,
    stamps: Option<Stamps>,
    joints: Option<BTreeMap<String, String>>,
    sign: Option<BTreeMap<String, i64>>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileGrf {
    kind: Option<GrfKind>,
    topic: Option<String>,
    topics: Option<BTreeMap<String, String>>,
    index: Option<BTreeMap<String, i64>>,
    component: Option<Axis>,
    unit: Option<String>,
    scale: Option<f64>,
    stamps: Option<Stamps>,
    sign: Option<BTreeMap<String, i64>>,
}

/// Torques: one JointState topic.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TorqueMap {
    pub topic: String,
    /// The name in the message of each schema joint, in schema order (FR_h1 … HL_k).
    pub names: Vec<String>,
    /// +1 or −1 per schema joint.
    pub sign: Vec<f64>,
    pub unit: String,
    /// unit factor × scale: N·m per message unit.
    pub factor: f64,
    /// `None`: the command line's `--stamps`.
    pub stamps: Option<Stamps>,
}

/// Where the GRFs come from.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum GrfSource {
    /// One WrenchStamped topic per leg (FR, HR, FL, HL), this force component.
    Wrench { topics: Vec<String>, component: Axis },
    /// One array topic, `data[index[leg]]`.
    Array { topic: String, index: Vec<usize> },
}

/// GRFs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GrfMap {
    pub source: GrfSource,
    /// +1 or −1 per leg.
    pub sign: Vec<f64>,
    pub unit: String,
    /// unit factor × scale: N per message unit.
    pub factor: f64,
    pub stamps: Option<Stamps>,
}

impl GrfMap {
    /// A vertical GRF (N, dataset convention) as the value the measured topic would carry.
    pub fn to_message(&self, leg: usize, newtons: f64) -> f64 {
        newtons / (self.factor * self.sign[leg])
    }
}

/// The resolved mapping.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Mapping {
    /// The file it was read from (`None`: the defaults).
    pub file: Option<PathBuf>,
    pub torque: TorqueMap,
    pub grf: GrfMap,
}

const TORQUE_UNITS: [(&str, f64); 6] = [("N.m", 1.0), ("N·m", 1.0), ("Nm", 1.0), ("mN.m", 1e-3), ("N.cm", 1e-2), ("kgf.cm", 0.0980665)];
const FORCE_UNITS: [(&str, f64); 4] = [("N", 1.0), ("mN", 1e-3), ("kN", 1e3), ("kgf", 9.80665)];

/// Schema joint names in data order: `FR_h1` … `HL_k`.
pub fn schema_joints() -> Vec<String> {
    (0..N_TORQUES).map(|c| format!("{}_{}", LEGS[c / N_JOINTS], JOINTS[c % N_JOINTS])).collect()
}

impl Default for Mapping {
    fn default() -> Mapping {
        Mapping {
            file: None,
            torque: TorqueMap {
                topic: "/joint_states".into(),
                names: schema_joints(),
                sign: vec![1.0; N_TORQUES],
                unit: "N.m".into(),
                factor: 1.0,
                stamps: None,
            },
            grf: GrfMap {
                source: GrfSource::Wrench { topics: LEGS.iter().map(|l| format!("/foot_force/{l}")).collect(), component: Axis::Z },
                sign: vec![1.0; N_LEGS],
                unit: "N".into(),
                factor: 1.0,
                stamps: None,
            },
        }
    }
}

impl Mapping {
    /// Read and check a mapping file.
    pub fn load(path: &Path) -> Result<Mapping> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        Mapping::from_text(path, &text)
    }

    /// Parse and check mapping text (`path` names it in errors).
    pub fn from_text(path: &Path, text: &str) -> Result<Mapping> {
        let bad = |m: String| Error::Config { file: path.into(), msg: m };
        let f: FileMapping = toml::from_str(text).map_err(|e| bad(format!("not a valid mapping file: {}", e.to_string().trim_end())))?;
        let mut m = Mapping { file: Some(path.to_path_buf()), ..Mapping::default() };
        let joints = schema_joints();
        if let Some(t) = f.torque {
            if let Some(topic) = t.topic {
                m.torque.topic = check_topic(&topic, "torque.topic").map_err(bad)?;
            }
            m.torque.stamps = t.stamps;
            let (unit, factor) = unit_factor(t.unit.as_deref(), t.scale, &TORQUE_UNITS, "torque").map_err(bad)?;
            (m.torque.unit, m.torque.factor) = (unit, factor);
            if let Some(names) = t.joints {
                for (k, v) in names {
                    let c = position(&joints, &k, "torque.joints").map_err(bad)?;
                    if v.is_empty() {
                        return Err(bad(format!("key `torque.joints.{k}`: the joint name is empty")));
                    }
                    m.torque.names[c] = v;
                }
                for (i, n) in m.torque.names.iter().enumerate() {
                    if let Some(j) = m.torque.names[..i].iter().position(|o| o == n) {
                        return Err(bad(format!(
                            "keys `torque.joints.{}` and `torque.joints.{}` both name the joint `{n}`; each schema joint needs its own",
                            joints[j], joints[i]
                        )));
                    }
                }
            }
            if let Some(signs) = t.sign {
                for (k, v) in signs {
                    let c = position(&joints, &k, "torque.sign").map_err(bad)?;
                    m.torque.sign[c] = sign(v, &format!("torque.sign.{k}")).map_err(bad)?;
                }
            }
        }
        if let Some(g) = f.grf {
            let kind = g.kind.unwrap_or_default();
            m.grf.stamps = g.stamps;
            let (unit, factor) = unit_factor(g.unit.as_deref(), g.scale, &FORCE_UNITS, "grf").map_err(bad)?;
            (m.grf.unit, m.grf.factor) = (unit, factor);
            let legs: Vec<String> = LEGS.iter().map(|s| s.to_string()).collect();
            m.grf.source = match kind {
                GrfKind::Wrench => {
                    for (key, set) in [("grf.topic", g.topic.is_some()), ("grf.index", g.index.is_some())] {
                        if set {
                            return Err(bad(format!("key `{key}` is for kind = \"array\"; with kind = \"wrench\" set one topic per leg in [grf.topics]")));
                        }
                    }
                    let mut topics: Vec<String> = LEGS.iter().map(|l| format!("/foot_force/{l}")).collect();
                    for (k, v) in g.topics.unwrap_or_default() {
                        let l = position(&legs, &k, "grf.topics").map_err(bad)?;
                        topics[l] = check_topic(&v, &format!("grf.topics.{k}")).map_err(bad)?;
                    }
                    for (i, t) in topics.iter().enumerate() {
                        if let Some(j) = topics[..i].iter().position(|o| o == t) {
                            return Err(bad(format!("keys `grf.topics.{}` and `grf.topics.{}` are both `{t}`; each leg needs its own topic (or use kind = \"array\")", LEGS[j], LEGS[i])));
                        }
                        if *t == m.torque.topic {
                            return Err(bad(format!("key `grf.topics.{}` = `{t}` is the torque topic", LEGS[i])));
                        }
                    }
                    GrfSource::Wrench { topics, component: g.component.unwrap_or_default() }
                }
                GrfKind::Array => {
                    for (key, set) in [("grf.topics", g.topics.is_some()), ("grf.component", g.component.is_some())] {
                        if set {
                            return Err(bad(format!("key `{key}` is for kind = \"wrench\"; with kind = \"array\" set `grf.topic` and [grf.index]")));
                        }
                    }
                    let topic = g.topic.ok_or_else(|| bad("key `grf.topic` is missing: kind = \"array\" reads one topic".into()))?;
                    let topic = check_topic(&topic, "grf.topic").map_err(bad)?;
                    if topic == m.torque.topic {
                        return Err(bad(format!("key `grf.topic` = `{topic}` is the torque topic")));
                    }
                    let given = g.index.ok_or_else(|| bad("key `grf.index` is missing: kind = \"array\" needs the data index of each leg, e.g. [grf.index] FR = 0, HR = 1, FL = 2, HL = 3".into()))?;
                    let mut index: Vec<Option<usize>> = vec![None; N_LEGS];
                    for (k, v) in given {
                        let l = position(&legs, &k, "grf.index").map_err(bad)?;
                        let i = usize::try_from(v).map_err(|_| bad(format!("key `grf.index.{k}` = {v}: expected an index ≥ 0 into the array's data")))?;
                        index[l] = Some(i);
                    }
                    let missing: Vec<&str> = (0..N_LEGS).filter(|l| index[*l].is_none()).map(|l| LEGS[l]).collect();
                    if !missing.is_empty() {
                        return Err(bad(format!("key `grf.index` lacks {}: every leg needs its index", missing.join(", "))));
                    }
                    let index: Vec<usize> = index.into_iter().flatten().collect();
                    for i in 0..N_LEGS {
                        if let Some(j) = index[..i].iter().position(|o| *o == index[i]) {
                            return Err(bad(format!("keys `grf.index.{}` and `grf.index.{}` are both {}", LEGS[j], LEGS[i], index[i])));
                        }
                    }
                    GrfSource::Array { topic, index }
                }
            };
            if let Some(signs) = g.sign {
                for (k, v) in signs {
                    let l = position(&legs, &k, "grf.sign").map_err(bad)?;
                    m.grf.sign[l] = sign(v, &format!("grf.sign.{k}")).map_err(bad)?;
                }
            }
        }
        Ok(m)
    }

    /// Every topic the import reads, torque first.
    pub fn topics(&self) -> Vec<String> {
        let mut v = vec![self.torque.topic.clone()];
        match &self.grf.source {
            GrfSource::Wrench { topics, .. } => v.extend(topics.iter().cloned()),
            GrfSource::Array { topic, .. } => v.push(topic.clone()),
        }
        v
    }
}

fn check_topic(t: &str, key: &str) -> std::result::Result<String, String> {
    if t.starts_with('/') && t.len() > 1 && !t.contains(char::is_whitespace) {
        Ok(t.to_string())
    } else {
        Err(format!("key `{key}` = \"{t}\": expected a ROS 2 topic name such as \"/joint_states\" (a leading /, no spaces)"))
    }
}

fn position(names: &[String], key: &str, table: &str) -> std::result::Result<usize, String> {
    names.iter().position(|n| n == key).ok_or_else(|| {
        let hint = names.iter().find(|n| n.eq_ignore_ascii_case(key)).map(|n| format!(" (names are case-sensitive: `{n}`)")).unwrap_or_default();
        format!("key `{table}.{key}`: `{key}` is not a schema name{hint}; expected one of {}", names.join(", "))
    })
}

fn sign(v: i64, key: &str) -> std::result::Result<f64, String> {
    match v {
        1 => Ok(1.0),
        -1 => Ok(-1.0),
        _ => Err(format!("key `{key}` = {v}: expected 1 or -1")),
    }
}

fn unit_factor(unit: Option<&str>, scale: Option<f64>, units: &[(&str, f64)], table: &str) -> std::result::Result<(String, f64), String> {
    let (name, f) = match unit {
        None => units[0],
        Some(u) => *units.iter().find(|(n, _)| *n == u).ok_or_else(|| {
            format!("key `{table}.unit` = \"{u}\": expected one of {}", units.iter().map(|(n, _)| *n).collect::<Vec<_>>().join(", "))
        })?,
    };
    let s = scale.unwrap_or(1.0);
    if !(s.is_finite() && s > 0.0) {
        return Err(format!("key `{table}.scale` = {s}: expected a finite number > 0 (use `{table}.sign` to flip a direction)"));
    }
    Ok((name.to_string(), f * s))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err(text: &str) -> String {
        Mapping::from_text(Path::new("m.toml"), text).unwrap_err().to_string()
    }

    #[test]
    fn defaults_and_overrides() {
        let m = Mapping::from_text(Path::new("m.toml"), "").unwrap();
        assert_eq!(m.torque.names[0], "FR_h1");
        assert_eq!(m.topics()[1], "/foot_force/FR");
        let m = Mapping::from_text(
            Path::new("m.toml"),
            "[torque]\ntopic = \"/js\"\nunit = \"mN.m\"\n[torque.joints]\nFR_h1 = \"fr_hip\"\n[torque.sign]\nHL_k = -1\n\
             [grf]\nkind = \"array\"\ntopic = \"/f\"\nunit = \"kgf\"\nstamps = \"log\"\n[grf.index]\nFR = 3\nHR = 2\nFL = 1\nHL = 0\n",
        )
        .unwrap();
        assert_eq!((m.torque.topic.as_str(), m.torque.names[0].as_str(), m.torque.sign[11], m.torque.factor), ("/js", "fr_hip", -1.0, 1e-3));
        assert_eq!(m.grf.source, GrfSource::Array { topic: "/f".into(), index: vec![3, 2, 1, 0] });
        assert_eq!(m.grf.stamps, Some(Stamps::Log));
        assert!((m.grf.to_message(0, 9.80665) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn errors_name_the_key() {
        assert!(err("[torque]\ntpoic = \"/x\"\n").contains("tpoic"));
        assert!(err("[torq]\n").contains("torq"));
        assert!(err("[torque.joints]\nFR_h4 = \"x\"\n").contains("key `torque.joints.FR_h4`"));
        assert!(err("[torque.joints]\nfr_h1 = \"x\"\n").contains("case-sensitive"));
        assert!(err("[torque.joints]\nFR_h1 = \"x\"\nFR_h2 = \"x\"\n").contains("both name the joint `x`"));
        assert!(err("[torque.sign]\nFR_k = 2\n").contains("key `torque.sign.FR_k` = 2: expected 1 or -1"));
        assert!(err("[torque]\nunit = \"lbf.ft\"\n").contains("key `torque.unit`"));
        assert!(err("[grf]\nscale = -2.0\n").contains("key `grf.scale`"));
        assert!(err("[grf]\ntopic = \"/f\"\n").contains("key `grf.topic` is for kind = \"array\""));
        assert!(err("[grf]\nkind = \"array\"\ntopic = \"/f\"\n").contains("key `grf.index` is missing"));
        assert!(err("[grf]\nkind = \"array\"\ntopic = \"/f\"\n[grf.index]\nFR = 0\n").contains("lacks HR, FL, HL"));
        assert!(err("[grf.topics]\nFR = \"foot\"\n").contains("key `grf.topics.FR`"));
        assert!(err("[grf]\nkind = \"vector\"\n").contains("vector"));
    }
}
