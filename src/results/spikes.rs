//! The file format of a spiking model's recorded run ([`SpikeTrace`], for Figs. 6 and 7): spike
//! times per neuron and the readout times, `reports/traces/spikes.csv`:
//!
//! ```text
//! event, neuron, t_ms      event ∈ {E, I, readout, tau_ms, window_ms}
//! ```
//!
//! `E`/`I` rows are spikes of liquid neuron `neuron` (E neurons first);
//! `readout` rows are the times at which the state is read (neuron empty); `tau_ms` and
//! `window_ms` carry the state's decay constant and window in `t_ms` (docs/models.md §2.3:
//! state_i(r) = Σ_{r−W < t_s < r} exp(−(r − t_s)/τ) over neuron i's spikes t_s).
//!
//! A spiking model fills a [`SpikeTrace`] in `Reservoir::record_spikes`; the harness writes it for
//! the figure model, and the report reads it back.

use std::path::Path;

use crate::csv_io::{self, Rows, Trim};
use crate::error::Result;
pub use crate::reservoir::spikes::SpikeTrace;

/// The columns of the spike trace.
const COLUMNS: [&str; 3] = ["event", "neuron", "t_ms"];

/// A spike-trace row as the file holds it (deserialised by position, `crate::csv_io`).
#[derive(serde::Deserialize)]
struct Record {
    event: String,
    neuron: Option<usize>,
    t_ms: f64,
}

impl SpikeTrace {
    /// Write the trace atomically.
    pub fn write(&self, path: &Path) -> Result<()> {
        let mut w = csv_io::Writer::new(path);
        w.record(COLUMNS)?;
        w.record(["tau_ms".to_string(), String::new(), self.tau_ms.to_string()])?;
        w.record(["window_ms".to_string(), String::new(), self.window_ms.to_string()])?;
        for (i, sp) in self.spikes_ms.iter().enumerate() {
            let e = if i < self.n_exc { "E" } else { "I" };
            for t in sp {
                w.record([e.to_string(), i.to_string(), t.to_string()])?;
            }
        }
        for r in &self.readout_ms {
            w.record([String::from("readout"), String::new(), r.to_string()])?;
        }
        crate::atomic_file::write(path, &w.into_bytes()?)
    }

    /// Read a trace file.
    pub fn read(path: &Path) -> Result<SpikeTrace> {
        let mut rows = Rows::open(path, Trim::None)?;
        rows.expect_header(&COLUMNS)?;
        let mut t = SpikeTrace::new(vec![], 0, vec![], 20.0, 60.0);
        let mut n_exc = 0;
        while let Some((line, r)) = rows.next::<Record>()? {
            let v = r.t_ms;
            match (r.event.as_str(), r.neuron) {
                ("tau_ms", None) => t.tau_ms = v,
                ("window_ms", None) => t.window_ms = v,
                ("readout", None) => t.readout_ms.push(v),
                ("E" | "I", Some(i)) => {
                    if t.spikes_ms.len() <= i {
                        t.spikes_ms.resize(i + 1, vec![]);
                    }
                    t.spikes_ms[i].push(v);
                    if r.event == "E" {
                        n_exc = n_exc.max(i + 1);
                    }
                }
                ("E" | "I", None) => return Err(rows.cell(line, 1, "empty cell; a spike names its neuron")),
                ("tau_ms" | "window_ms" | "readout", Some(_)) => return Err(rows.cell(line, 1, format!("a `{}` row names no neuron", r.event))),
                (e, _) => return Err(rows.cell(line, 0, format!("`{e}` is not one of E, I, readout, tau_ms, window_ms"))),
            }
        }
        t.n_exc = n_exc;
        Ok(t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn trace() -> SpikeTrace {
        // neuron 0 (E): spikes at 10, 50 and 60 ms; neuron 1 (I): one at 100 ms
        SpikeTrace::new(vec![vec![10.0, 50.0, 60.0], vec![100.0]], 1, vec![60.0, 120.0], 20.0, 60.0)
    }

    #[test]
    fn state_is_the_window_sum_of_decays_with_strict_bounds() {
        let s = trace().state(0);
        // readout 60: window (0, 60) holds 10 and 50 (60 is not < 60)
        assert!((s[0] - ((-50.0f64 / 20.0).exp() + (-10.0f64 / 20.0).exp())).abs() < 1e-15);
        // readout 120: window (60, 120) is empty (60 is not > 60)
        assert_eq!(s[1], 0.0);
        assert!((trace().state(1)[1] - (-1.0f64).exp()).abs() < 1e-15);
    }

    #[test]
    fn file_round_trip() {
        let dir = std::env::temp_dir().join(format!("resbench-spikes-{}", std::process::id()));
        let p = dir.join("spikes.csv");
        trace().write(&p).unwrap();
        assert_eq!(SpikeTrace::read(&p).unwrap(), trace());
        if std::env::var_os("RESBENCH_KEEP").is_none() {
            let _ = std::fs::remove_dir_all(dir);
        }
    }
}
