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

use crate::error::{Error, Result};
pub use crate::reservoir::spikes::SpikeTrace;

impl SpikeTrace {
    /// Write the trace atomically.
    pub fn write(&self, path: &Path) -> Result<()> {
        let mut s = String::from("event,neuron,t_ms\n");
        s.push_str(&format!("tau_ms,,{}\nwindow_ms,,{}\n", self.tau_ms, self.window_ms));
        for (i, sp) in self.spikes_ms.iter().enumerate() {
            let e = if i < self.n_exc { "E" } else { "I" };
            for t in sp {
                s.push_str(&format!("{e},{i},{t}\n"));
            }
        }
        for r in &self.readout_ms {
            s.push_str(&format!("readout,,{r}\n"));
        }
        crate::atomic_file::write(path, s.as_bytes())
    }

    /// Read a trace file.
    pub fn read(path: &Path) -> Result<SpikeTrace> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        let mut t = SpikeTrace::new(vec![], 0, vec![], 20.0, 60.0);
        let mut n_exc = 0;
        for (row, line) in text.lines().enumerate().skip(1) {
            let f: Vec<&str> = line.split(',').collect();
            let bad = || Error::data(path, format!("row {}: expected event,neuron,t_ms", row + 1));
            if f.len() != 3 {
                return Err(bad());
            }
            let v: f64 = f[2].parse().map_err(|_| bad())?;
            match f[0] {
                "tau_ms" => t.tau_ms = v,
                "window_ms" => t.window_ms = v,
                "readout" => t.readout_ms.push(v),
                "E" | "I" => {
                    let i: usize = f[1].parse().map_err(|_| bad())?;
                    if t.spikes_ms.len() <= i {
                        t.spikes_ms.resize(i + 1, vec![]);
                    }
                    t.spikes_ms[i].push(v);
                    if f[0] == "E" {
                        n_exc = n_exc.max(i + 1);
                    }
                }
                _ => return Err(bad()),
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
