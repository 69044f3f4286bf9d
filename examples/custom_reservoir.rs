//! A reservoir defined outside the crate, run through the same harness as the built-in models.
//!
//! `ema` keeps exponential moving averages of every input channel at a few time constants, a
//! cheap linear "reservoir" with memory. It implements `resbench::reservoir::Reservoir`, is
//! added to the harness with `Kinds::add` (its builder receives the parameters, the number of
//! input channels and a seed), and is then named in a config like any registered kind
//! (`kind = "ema"`); the report gets the same kinds (`report::write_all_with`). Run: `cargo run --release --example custom_reservoir`; the report goes
//! to `target/custom_reservoir/REPORT.md`.

use std::path::Path;

use ndarray::{Array2, ArrayView2};
use resbench::data::encoding::Encoding;
use resbench::experiment::{Harness, Kinds};
use resbench::reservoir::{check_inputs, params, Ops, ParamMap, Reservoir, Run};

/// Hyperparameters of `ema`.
#[derive(Debug, Clone, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
struct EmaParams {
    /// Smoothing factors α in (0, 1], one bank per value: m ← (1−α)·m + α·u. Default [1, 0.5, 0.2].
    alphas: Vec<f64>,
}

impl Default for EmaParams {
    fn default() -> Self {
        EmaParams { alphas: vec![1.0, 0.5, 0.2] }
    }
}

struct Ema {
    alphas: Vec<f64>,
    inputs: usize,
}

impl Reservoir for Ema {
    fn name(&self) -> &str {
        "ema"
    }
    fn input_dim(&self) -> usize {
        self.inputs
    }
    fn state_dim(&self) -> usize {
        self.inputs * self.alphas.len()
    }
    fn neurons(&self) -> usize {
        0
    }
    fn fixed_params(&self) -> usize {
        self.alphas.len()
    }
    fn encoding(&self) -> Encoding {
        Encoding::UNIT
    }
    fn run(&self, u: ArrayView2<f64>) -> resbench::Result<Run> {
        check_inputs(self, u)?;
        let (k, d) = (self.alphas.len(), self.inputs);
        let mut s = Array2::<f64>::zeros((u.nrows(), d * k));
        let mut m = vec![0.0; d * k];
        for (t, row) in u.rows().into_iter().enumerate() {
            for (b, a) in self.alphas.iter().enumerate() {
                for c in 0..d {
                    let i = b * d + c;
                    m[i] += a * (row[c] - m[i]);
                    s[[t, i]] = m[i];
                }
            }
        }
        Ok(Run { states: s, ops: Ops { multiply_adds: (2 * u.nrows() * d * k) as u64, ..Ops::default() } })
    }
}

fn build(p: &ParamMap, input_dim: usize, _seed: u64) -> resbench::Result<Box<dyn Reservoir>> {
    let ep: EmaParams = params::from_map("ema", p)?;
    if ep.alphas.is_empty() {
        return Err(resbench::Error::param("alphas", "[]", "at least one smoothing factor"));
    }
    for a in &ep.alphas {
        resbench::validate::in_range("alphas", *a, f64::MIN_POSITIVE, 1.0)?;
    }
    Ok(Box::new(Ema { alphas: ep.alphas, inputs: input_dim }))
}

const CONFIG: &str = r#"
[protocol]
seeds = 3
selection_seeds = 1
ridges = [1e-4, 1e-2]

[[datasets]]
name = "flat"
path = "tests/fixtures/synthetic.csv"

[[models]]
name = "ema"
kind = "ema"
params = { alphas = [1.0, 0.5, 0.2] }

[[models]]
name = "identity"
kind = "identity"

[scenarios]
window = { leg = "FR", start = 20, end = 80 }
"#;

fn main() -> resbench::Result<()> {
    // Paths from the package directory, so the example runs from any working directory.
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config = CONFIG.replace("path = \"tests/", &format!("path = \"{}/tests/", root.display()));
    let mut kinds = Kinds::registry();
    kinds.add("ema", build)?;
    let out = root.join("target/custom_reservoir");
    let h = Harness::from_text(&config, Path::new("custom_reservoir.toml"), &out, kinds)?;
    let s = h.reproduce()?;
    println!("{} test trials run, {} reused", s.final_.ran, s.final_.skipped);
    let report = resbench::report::write_all_with(&out, h.kinds())?;
    println!("report: {}", report.display());
    Ok(())
}
