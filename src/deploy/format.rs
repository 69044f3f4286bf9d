//! The estimator file (JSON): an envelope with the format name, its version, the resbench version
//! that wrote it and a checksum, around the estimator's body.
//!
//! ```text
//! { "format": "resbench-estimator", "format_version": 1, "resbench_version": "0.1.0",
//!   "checksum": "fnv1a64:<16 hex>", "estimator": { kind, params, seed, … } }
//! ```
//!
//! Every number that enters a computation (encoding scales, GRF scaling, readout weights, the
//! stance threshold) is stored as its IEEE-754 bit pattern (16 hex digits), so a file read on any
//! machine gives back the very bits that were trained; metrics are informational decimals (12
//! significant digits). The
//! checksum is FNV-1a (64 bit) over the compact, key-sorted JSON text of the `estimator` object
//! after one parse, so any edit of the body (a weight, the kind, a parameter) is refused.

use serde::{Deserialize, Serialize};

use crate::data::encoding::Encoding;
use crate::data::split::Split;
use crate::error::{Error, Result};
use crate::metrics::Metrics;
use crate::readout::contact::ContactScore;
use crate::readout::Rls;
use crate::reservoir::ParamMap;

/// The `format` field.
pub const FORMAT: &str = "resbench-estimator";
/// The version of the body layout this build reads and writes.
pub const FORMAT_VERSION: u64 = 1;
/// The resbench version of this build.
pub const RESBENCH_VERSION: &str = env!("CARGO_PKG_VERSION");

/// f64 values stored as 16-hex-digit bit patterns.
#[derive(Debug, Clone, PartialEq)]
pub struct Bits(pub Vec<f64>);

impl Serialize for Bits {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        s.collect_seq(self.0.iter().map(|v| format!("{:016x}", v.to_bits())))
    }
}

impl<'de> Deserialize<'de> for Bits {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        let v: Vec<String> = Vec::deserialize(d)?;
        v.iter()
            .map(|h| {
                if h.len() != 16 {
                    return Err(serde::de::Error::custom(format!("`{h}` is not 16 hex digits (an f64 bit pattern)")));
                }
                u64::from_str_radix(h, 16)
                    .map(f64::from_bits)
                    .map_err(|_| serde::de::Error::custom(format!("`{h}` is not 16 hex digits (an f64 bit pattern)")))
            })
            .collect::<std::result::Result<Vec<f64>, _>>()
            .map(Bits)
    }
}

/// The fitted input encoding.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EncodingPart {
    /// The model's encoding (checked against the rebuilt model's).
    pub encoding: Encoding,
    /// Per-channel max |τ| on the training rows, N·m.
    pub scale: Bits,
}

/// Per-leg min–max GRF scaling fitted on the training rows (newtons).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scaling {
    pub min: Bits,
    pub span: Bits,
}

/// A linear readout: (state_dim + 1) × 4 weights, row-major, the last row the bias.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Linear {
    /// How it was fitted: `ridge` or `rls`.
    pub solver: String,
    /// The ridge k used (ridge) or 1/δ (rls).
    pub ridge: f64,
    /// RLS hyperparameters when the solver is `rls`.
    pub rls: Option<Rls>,
    pub weights: Bits,
}

/// The contact readout: stance when the classifier output exceeds 0.5; labels were GRF > threshold.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Contact {
    /// θ in newtons (one value).
    pub threshold_n: Bits,
    pub readout: Linear,
}

/// Where the training data came from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DatasetInfo {
    /// The path as given to `train`.
    pub source: String,
    /// 16 hex digits hashing every number of the dataset (the results' trial-key fingerprint).
    pub fingerprint: String,
    pub samples: usize,
    pub split: Split,
    /// The training data's sample period, s (its median step, 12 significant digits): what
    /// `estimate` checks each row's time against (docs/deployment.md §3). Absent in files
    /// written before it was recorded; `estimate` then needs `--period` for its time checks.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sample_period_s: Option<f64>,
}

/// The estimator's own scores on its test split.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TestScores {
    /// GRF metrics in min–max units (as Table I).
    pub grf: Metrics,
    /// Contact accuracy and F1 per leg (FR, HR, FL, HL).
    pub contact: Vec<ContactScore>,
}

/// The probe: a hash of the stepper's states for a fixed input sequence.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Probe {
    pub samples: usize,
    pub states_hash: String,
}

/// Everything needed to estimate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Body {
    /// Registry name of the model.
    pub kind: String,
    /// Hyperparameters as given (defaults filled in by the builder).
    pub params: ParamMap,
    pub seed: u64,
    pub input_dim: usize,
    pub state_dim: usize,
    /// Leading samples whose states are transients (no `--adapt` update, no metrics).
    pub washout: usize,
    pub encoding: EncodingPart,
    pub grf_scaling: Scaling,
    pub grf: Linear,
    pub contact: Contact,
    pub dataset: DatasetInfo,
    pub test: TestScores,
    pub probe: Probe,
}

/// FNV-1a, 64 bit.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, b| (h ^ *b as u64).wrapping_mul(0x0000_0100_0000_01b3))
}

/// The checksum of a parsed body (compact, key-sorted text).
fn checksum_of(body: &serde_json::Value) -> String {
    format!("fnv1a64:{:016x}", fnv1a64(body.to_string().as_bytes()))
}

/// The file's text.
pub fn to_text(body: &Body) -> Result<String> {
    let ser = |e: serde_json::Error| Error::numerical("estimator serialisation", e.to_string());
    let compact = serde_json::to_string(body).map_err(ser)?;
    // checksum after one parse, exactly as `from_text` computes it
    let parsed: serde_json::Value = serde_json::from_str(&compact).map_err(ser)?;
    let envelope = serde_json::json!({
        "format": FORMAT,
        "format_version": FORMAT_VERSION,
        "resbench_version": RESBENCH_VERSION,
        "checksum": checksum_of(&parsed),
        "estimator": parsed,
    });
    serde_json::to_string_pretty(&envelope).map(|s| s + "\n").map_err(ser)
}

/// Parse and check a file's text (`file` names it in errors); returns the body and the resbench
/// version that wrote it.
pub fn from_text(file: &std::path::Path, text: &str) -> Result<(Body, String)> {
    let bad = |m: String| Error::data(file, m);
    let v: serde_json::Value = serde_json::from_str(text).map_err(|e| {
        let hint = if e.is_eof() { " (the file is truncated)" } else { "" };
        bad(format!("not a readable estimator file: invalid JSON at line {}, column {}{hint}: {e}", e.line(), e.column()))
    })?;
    let field = |k: &str| v.get(k).ok_or_else(|| bad(format!("field `{k}` is missing; is this a `resbench train` estimator file?")));
    if field("format")?.as_str() != Some(FORMAT) {
        return Err(bad(format!("field `format` = {}: expected \"{FORMAT}\"", field("format")?)));
    }
    let version = field("format_version")?;
    if version.as_u64() != Some(FORMAT_VERSION) {
        let writer = v.get("resbench_version").and_then(|w| w.as_str()).unwrap_or("unknown");
        return Err(bad(format!(
            "estimator format version {version} (written by resbench {writer}); this resbench {RESBENCH_VERSION} reads version {FORMAT_VERSION}: retrain with `resbench train`"
        )));
    }
    let writer = field("resbench_version")?.as_str().unwrap_or("unknown").to_string();
    let body = field("estimator")?;
    // An unknown kind first: a file from a build with other models says so, not "modified".
    if let Some(kind) = body.get("kind").and_then(|k| k.as_str()) {
        crate::reservoir::find(kind).map_err(|e| bad(format!("field `estimator.kind`: {e} (the file was written by resbench {writer})")))?;
    }
    let stored = field("checksum")?.as_str().unwrap_or("");
    let actual = checksum_of(body);
    if stored != actual {
        return Err(bad(format!(
            "checksum mismatch (stored `{stored}`, contents give `{actual}`): the file was modified after `resbench train` wrote it"
        )));
    }
    let body: Body = serde_json::from_value(body.clone()).map_err(|e| bad(format!("field `estimator`: {e}")))?;
    Ok((body, writer))
}
