//! The REPORT.md section on the reservoir diagnostics, from `<out>/diagnostics.csv`
//! ([`crate::diagnostics::suite`]): memory capacity, kernel quality / generalisation rank and
//! the input shares of the spiking liquids, with the comparisons the results call for stated
//! in numbers (the grid model at both ends of the grid's y axis; the figure model against the
//! table's best reconstruction of the current input).

use std::fmt::Write as _;
use std::path::Path;

use crate::diagnostics::suite::{FILE, HEADER};
use crate::csv_io::{Rows, Trim};
use crate::error::{Error, Result};
use crate::config::Config;

/// One row of `diagnostics.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct DiagRow {
    pub model: String,
    pub params: String,
    pub state_dim: usize,
    pub rank: usize,
    pub mc: f64,
    pub mc_lag0: f64,
    pub mc_lags_1_5: f64,
    pub mc_lags_6_k: f64,
    pub kq: usize,
    pub gr: usize,
    pub streams: usize,
    /// Pooled shares (liquid E, liquid I, encoders, noise), if the model has synapses.
    pub shares: Option<[f64; 4]>,
}

/// A `diagnostics.csv` row as the file holds it (deserialised by position, `crate::csv_io`).
#[derive(serde::Deserialize)]
struct Record {
    model: String,
    params: String,
    _seed: u64,
    _neurons: usize,
    state_dim: usize,
    rank: usize,
    mc: f64,
    mc_lag0: f64,
    mc_lags_1_5: f64,
    mc_lags_6_k: f64,
    kq: usize,
    gr: usize,
    streams: usize,
    _stream_len: usize,
    shares: [Option<f64>; 4],
    _mc_by_lag: String,
}

/// Read `<out>/diagnostics.csv`; `Ok(None)` if it does not exist.
pub fn read(out: &Path) -> Result<Option<Vec<DiagRow>>> {
    let path = out.join(FILE);
    if !path.exists() {
        return Ok(None);
    }
    let mut file = Rows::open(&path, Trim::None)?;
    if file.header().join(",") != HEADER {
        return Err(Error::data(&path, format!("row 1: expected the header `{HEADER}`")));
    }
    let mut rows = vec![];
    while let Some((line, r)) = file.next::<Record>()? {
        let shares = match r.shares {
            [None, None, None, None] => None,
            [Some(e), Some(i), Some(enc), Some(noise)] => Some([e, i, enc, noise]),
            s => {
                let c = 14 + s.iter().position(Option::is_none).expect("some empty");
                return Err(file.cell(line, c, "empty cell; the four share columns are all filled or all empty"));
            }
        };
        rows.push(DiagRow {
            model: r.model,
            params: r.params,
            state_dim: r.state_dim,
            rank: r.rank,
            mc: r.mc,
            mc_lag0: r.mc_lag0,
            mc_lags_1_5: r.mc_lags_1_5,
            mc_lags_6_k: r.mc_lags_6_k,
            kq: r.kq,
            gr: r.gr,
            streams: r.streams,
            shares,
        });
    }
    Ok(Some(rows))
}

fn pct(v: f64) -> String {
    format!("{:.1} %", 100.0 * v)
}

/// The REPORT.md section.
pub fn markdown(out: &Path, config: &Config) -> Result<String> {
    let mut s = String::from("## Reservoir diagnostics (`diagnostics.csv`)\n\n");
    let Some(rows) = read(out)? else {
        s.push_str("No `diagnostics.csv`: `resbench reproduce` writes it (or run `resbench diagnose --model NAME`).\n\n");
        return Ok(s);
    };
    s.push_str(
        "Probe: u(t) ~ U[−1, 1] i.i.d. into all 12 input channels (encoded as each model encodes torques), 4000 samples after the washout, \
         figure seed. MC_k: adjusted R² of the linear reconstruction of u(t − k) from the state, k = 0…50; KQ / GR: effective rank of the \
         final states of independent / noisy-copy streams (Legenstein & Maass 2007); shares: of the summed |delivered jump| into the \
         liquid neurons (`src/diagnostics/`); for a liquid fed by currents or spike trains \
         directly (no encoder neurons, no noise) the last two columns are its input channels and its background current.\n\n\
         | model | params | state dim (rank) | MC | MC₀ | MC₁…₅ | MC₆…₅₀ | KQ | GR | streams | input: liquid E | liquid I | encoders | noise |\n\
         |---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in &rows {
        let sh = r.shares.map(|v| v.map(pct)).unwrap_or_else(|| ["—".into(), "—".into(), "—".into(), "—".into()]);
        let _ = writeln!(
            s,
            "| {} | {} | {} ({}) | {:.2} | {:.3} | {:.3} | {:.3} | {} | {} | {} | {} | {} | {} | {} |",
            r.model, r.params, r.state_dim, r.rank, r.mc, r.mc_lag0, r.mc_lags_1_5, r.mc_lags_6_k, r.kq, r.gr, r.streams, sh[0], sh[1], sh[2], sh[3]
        );
    }
    s.push('\n');
    if let Some(g) = &config.grid {
        let ends: Vec<&DiagRow> = rows.iter().filter(|r| r.model.starts_with(&format!("{} ({}=", g.model, g.y.param))).collect();
        if let (Some(a), Some(b), Some(sel)) = (ends.first(), ends.last(), rows.iter().find(|r| r.model == g.model)) {
            let inh = |r: &DiagRow| r.shares.map_or("—".to_string(), |v| pct(v[1]));
            let _ = writeln!(
                s,
                "**Along the grid's `{}` axis** (`{}` as selected, `{}`): from `{}` to `{}` the liquid's inhibitory input share goes {} → {} → {}, \
                 MC {:.2} → {:.2} → {:.2}, MC₀ {:.3} → {:.3} → {:.3}, KQ {} → {} → {}.\n",
                g.y.param, g.model, sel.params, a.model, b.model, inh(a), inh(sel), inh(b), a.mc, sel.mc, b.mc, a.mc_lag0, sel.mc_lag0, b.mc_lag0, a.kq, sel.kq, b.kq
            );
        }
    }
    let fig = config.figure_model();
    if let (Some(f), Some(best)) = (rows.iter().find(|r| r.model == fig), rows.iter().max_by(|a, b| a.mc_lag0.total_cmp(&b.mc_lag0))) {
        let _ = write!(
            s,
            "**`{fig}` against the best reconstruction of the current input** (`{}`, MC₀ {:.3}): `{fig}` keeps MC₀ = {:.3} of u(t) and {:.3} of \
             u(t − 1…5), total MC {:.2} with {} state features",
            best.model, best.mc_lag0, f.mc_lag0, f.mc_lags_1_5, f.mc, f.state_dim
        );
        if let Some(v) = f.shares {
            let _ = write!(s, "; its liquid neurons get {} of their input from the encoders, {} from noise and {} from the liquid", pct(v[2]), pct(v[3]), pct(v[0] + v[1]));
        }
        s.push_str(".\n\n");
    }
    Ok(s)
}
