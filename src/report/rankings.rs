//! Rankings (REPORT.md "Rankings", `comparisons.csv`, docs/protocol.md §15): per dataset of
//! Table I, the selected models ordered by clean test MSE (four-leg mean; mean ± std over the
//! reservoir seeds), each with its ratio to the best and whether it is *separated* from the
//! best: Welch's t-test across seeds, two-sided at 5 %, Holm's correction over the dataset's
//! comparisons with the best. Every pair of models per dataset goes to `comparisons.csv`, Holm
//! over the dataset's pairs.
//!
//! Welch (1947), with sample variances s² (n − 1 in the denominator):
//!
//! ```text
//! t = (m_a − m_b) / √(s_a²/n_a + s_b²/n_b)
//! ν = (s_a²/n_a + s_b²/n_b)² / ((s_a²/n_a)²/(n_a − 1) + (s_b²/n_b)²/(n_b − 1))
//! p = 2·(1 − F_ν(|t|))          F_ν: Student's t CDF (statrs)
//! ```
//!
//! A model with the same result on every seed (identity, tdl, NVAR: nothing random) has s = 0;
//! when both have, p = 0 if the means differ and 1 if they are equal (no spread: any difference
//! is real), and ν is then reported as infinite.
//!
//! Holm (1979): with the m p-values sorted, p₍₁₎ ≤ … ≤ p₍ₘ₎, the adjusted
//! p̃₍ᵢ₎ = max_{j ≤ i} min(1, (m − j + 1)·p₍ⱼ₎); separated when p̃ < 0.05.
//!
//! `comparisons.csv` columns:
//!
//! ```text
//! group, dataset, model_a, model_b, seeds_a, seeds_b, mse_a, mse_b, ratio_b_over_a, t, df, p,
//! p_holm, separated, test
//! ```

use std::path::Path;

use statrs::distribution::{ContinuousCDF, StudentsT};

use crate::error::Result;

use super::context::Ctx;
use super::csv_table::Table;
use super::stats::mean_sd;

/// The level of every test.
pub const ALPHA: f64 = 0.05;
/// How the tests are named in the report and in `comparisons.csv`.
pub const TEST: &str = "Welch's t across seeds, two-sided, Holm-corrected, 5 %";

/// Welch's t-test of two samples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Welch {
    pub t: f64,
    /// Welch–Satterthwaite degrees of freedom (infinite when neither sample varies).
    pub df: f64,
    /// Two-sided p-value.
    pub p: f64,
}

fn mean_var(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    let v = if x.len() > 1 { x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (n - 1.0) } else { 0.0 };
    (m, v)
}

/// Welch's t-test of `a` against `b` (module doc); `None` when a sample is empty.
pub fn welch(a: &[f64], b: &[f64]) -> Option<Welch> {
    if a.is_empty() || b.is_empty() {
        return None;
    }
    let ((ma, va), (mb, vb)) = (mean_var(a), mean_var(b));
    let (qa, qb) = (va / a.len() as f64, vb / b.len() as f64);
    let se2 = qa + qb;
    if se2 == 0.0 {
        let same = ma == mb;
        return Some(Welch { t: if same { 0.0 } else { f64::INFINITY.copysign(ma - mb) }, df: f64::INFINITY, p: if same { 1.0 } else { 0.0 } });
    }
    let t = (ma - mb) / se2.sqrt();
    // a sample of one seed (or with no spread) contributes no term to the denominator
    let term = |q: f64, n: usize| if n > 1 && q > 0.0 { q * q / (n as f64 - 1.0) } else { 0.0 };
    let df = se2 * se2 / (term(qa, a.len()) + term(qb, b.len()));
    let p = match StudentsT::new(0.0, 1.0, df) {
        Ok(d) => (2.0 * (1.0 - d.cdf(t.abs()))).clamp(0.0f64, 1.0),
        Err(_) => f64::NAN,
    };
    Some(Welch { t, df, p })
}

/// Holm's step-down adjustment of `p` (module doc), in the input order.
pub fn holm(p: &[f64]) -> Vec<f64> {
    let m = p.len();
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by(|&i, &j| p[i].total_cmp(&p[j]));
    let mut out = vec![0.0; m];
    let mut running = 0.0f64;
    for (rank, &i) in order.iter().enumerate() {
        running = running.max(((m - rank) as f64 * p[i]).min(1.0));
        out[i] = running;
    }
    out
}

/// One model's line of a ranking.
#[derive(Debug, Clone)]
pub struct Ranked {
    pub rank: usize,
    pub model: String,
    /// Test MSE, mean ± population std over the seeds (as Table I).
    pub mse: (f64, f64),
    pub r: f64,
    pub seeds: usize,
    /// Test MSE over the best model's.
    pub ratio: f64,
    /// Holm-adjusted p of the comparison with the best (`None` for the best itself).
    pub p_holm: Option<f64>,
}

impl Ranked {
    /// Separated from the best at [`ALPHA`].
    pub fn separated(&self) -> bool {
        self.p_holm.is_some_and(|p| p < ALPHA)
    }
}

/// The ranking of one dataset.
#[derive(Debug, Clone)]
pub struct Ranking {
    pub group: String,
    pub dataset: String,
    /// Best first.
    pub rows: Vec<Ranked>,
}

/// One pairwise comparison of `comparisons.csv`.
#[derive(Debug, Clone)]
pub struct Pair {
    pub group: String,
    pub dataset: String,
    pub a: String,
    pub b: String,
    pub n: (usize, usize),
    pub mse: (f64, f64),
    pub test: Welch,
    pub p_holm: f64,
}

struct Sample {
    model: String,
    mse: Vec<f64>,
    r: Vec<f64>,
}

fn samples(ctx: &Ctx, dataset: &str) -> Vec<Sample> {
    ctx.selected
        .iter()
        .filter_map(|m| {
            let rows = ctx.final_rows(&m.name, Some(dataset), "clean");
            (!rows.is_empty()).then(|| Sample {
                model: m.name.clone(),
                mse: rows.iter().map(|r| r.test.mean.mse).collect(),
                r: rows.iter().map(|r| r.test.mean.r).collect(),
            })
        })
        .collect()
}

/// The group of a dataset (`[[datasets]] group`, or the dataset itself).
pub fn group_of(ctx: &Ctx, dataset: &str) -> String {
    ctx.config.datasets.iter().find(|d| d.name == dataset).and_then(|d| d.group.clone()).unwrap_or_else(|| dataset.to_string())
}

/// Every Table I dataset's ranking and pairwise comparisons, in config order.
pub fn compute(ctx: &Ctx) -> (Vec<Ranking>, Vec<Pair>) {
    let mut rankings = vec![];
    let mut pairs = vec![];
    for d in ctx.terrains() {
        let mut s = samples(ctx, &d);
        if s.is_empty() {
            continue;
        }
        let group = group_of(ctx, &d);
        let means: Vec<f64> = s.iter().map(|x| mean_sd(&x.mse).0).collect();
        let order = crate::selection::ranking(&means);
        s = order.iter().map(|&i| Sample { model: s[i].model.clone(), mse: s[i].mse.clone(), r: s[i].r.clone() }).collect();
        let best = &s[0];
        let vs_best: Vec<f64> = s[1..].iter().map(|x| welch(&x.mse, &best.mse).map_or(f64::NAN, |w| w.p)).collect();
        let adj = holm(&vs_best);
        let best_mse = mean_sd(&best.mse).0;
        let rows = s
            .iter()
            .enumerate()
            .map(|(i, x)| {
                let mse = mean_sd(&x.mse);
                Ranked { rank: i + 1, model: x.model.clone(), mse, r: mean_sd(&x.r).0, seeds: x.mse.len(), ratio: mse.0 / best_mse, p_holm: (i > 0).then(|| adj[i - 1]) }
            })
            .collect();
        let mut mine = vec![];
        for i in 0..s.len() {
            for j in i + 1..s.len() {
                if let Some(w) = welch(&s[j].mse, &s[i].mse) {
                    mine.push(Pair {
                        group: group.clone(),
                        dataset: d.clone(),
                        a: s[i].model.clone(),
                        b: s[j].model.clone(),
                        n: (s[i].mse.len(), s[j].mse.len()),
                        mse: (mean_sd(&s[i].mse).0, mean_sd(&s[j].mse).0),
                        test: w,
                        p_holm: f64::NAN,
                    });
                }
            }
        }
        let adj = holm(&mine.iter().map(|p| p.test.p).collect::<Vec<_>>());
        for (p, a) in mine.iter_mut().zip(adj) {
            p.p_holm = a;
        }
        pairs.extend(mine);
        rankings.push(Ranking { group, dataset: d, rows });
    }
    (rankings, pairs)
}

/// Write `comparisons.csv` and return the rankings.
pub fn write(ctx: &Ctx, path: &Path) -> Result<Vec<Ranking>> {
    let (rankings, pairs) = compute(ctx);
    Table::of(&pairs)
        .text("group", |x| &x.group)
        .text("dataset", |x| &x.dataset)
        .text("model_a", |x| &x.a)
        .text("model_b", |x| &x.b)
        .int("seeds_a", |x| x.n.0 as u64)
        .int("seeds_b", |x| x.n.1 as u64)
        .num("mse_a", |x| x.mse.0)
        .num("mse_b", |x| x.mse.1)
        .num("ratio_b_over_a", |x| x.mse.1 / x.mse.0)
        .num("t", |x| x.test.t)
        .num("df", |x| x.test.df)
        .num("p", |x| x.test.p)
        .num("p_holm", |x| x.p_holm)
        .string("separated", |x| (x.p_holm < ALPHA).to_string())
        .text("test", |_| TEST)
        .write(path)?;
    Ok(rankings)
}

/// The REPORT.md section: one table per dataset, under its group's heading.
pub fn markdown(rankings: &[Ranking]) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "## Rankings\n\nPer dataset, every model's clean test MSE (four-leg mean, mean ± std over seeds), R, its MSE over the best model's, and whether it is separated from the best \
         ({TEST}: *yes* when the adjusted p < {ALPHA}; a model with no spread over seeds, having no random weights, is compared by its one value). Every pair of models: `comparisons.csv`.\n"
    );
    let mut group = "";
    for k in rankings {
        if k.group != group {
            group = &k.group;
            let _ = writeln!(s, "### {group}\n");
        }
        let _ = writeln!(s, "`{}`:\n\n| rank | model | test MSE | R | × best | separated from best (p Holm) |\n|---|---|---|---|---|---|", k.dataset);
        for r in &k.rows {
            let sep = match r.p_holm {
                None => "— (best)".to_string(),
                Some(p) => format!("{} ({})", if r.separated() { "yes" } else { "**no**" }, p_text(p)),
            };
            let _ = writeln!(s, "| {} | {} | {:.5} ± {:.5} | {:.3} | {:.2} | {sep} |", r.rank, r.model, r.mse.0, r.mse.1, r.r, r.ratio);
        }
        s.push('\n');
    }
    s
}

/// A p-value in the report: two decimals, two significant digits below 0.01, "< 1e-6" below that.
pub fn p_text(p: f64) -> String {
    if p.is_nan() {
        "n/a".into()
    } else if p < 1e-6 {
        "< 1e-6".into()
    } else if p < 0.01 {
        format!("{p:.1e}")
    } else {
        format!("{p:.2}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn welch_matches_the_closed_form_of_two_point_samples() {
        // a = {0, 2}: mean 1, s² 2; b = {3, 5}: mean 4, s² 2. se² = 1 + 1 = 2, t = −3/√2,
        // ν = 4 / (1 + 1) = 2; Student's t with 2 dof has the closed-form CDF
        // F(t) = 1/2 + t / (2√(2 + t²)), so p = 1 − |t|/√(2 + t²) = 1 − 3/√13.
        let w = welch(&[0.0, 2.0], &[3.0, 5.0]).unwrap();
        assert!((w.t + 3.0 / 2f64.sqrt()).abs() < 1e-12, "{w:?}");
        assert!((w.df - 2.0).abs() < 1e-12, "{w:?}");
        assert!((w.p - (1.0 - 3.0 / 13f64.sqrt())).abs() < 1e-9, "{w:?}");
    }

    #[test]
    fn welch_with_one_dof_is_the_cauchy_tail() {
        // a = {0, 2} (s² 2, n 2), b = {1, 1} (no spread): se² = 1, t = 0/1 … shift b to 3:
        // t = (1 − 3)/1 = −2, ν = 1² / (1² / 1) = 1 (the Cauchy distribution):
        // p = 2·(1/2 − atan(2)/π) = 1 − 2·atan(2)/π.
        let w = welch(&[0.0, 2.0], &[3.0, 3.0]).unwrap();
        assert!((w.t + 2.0).abs() < 1e-12 && (w.df - 1.0).abs() < 1e-12, "{w:?}");
        assert!((w.p - (1.0 - 2.0 * 2f64.atan() / std::f64::consts::PI)).abs() < 1e-9, "{w:?}");
    }

    #[test]
    fn samples_without_spread_are_separated_exactly_when_they_differ() {
        assert_eq!(welch(&[1.0; 10], &[2.0; 10]).unwrap().p, 0.0);
        assert_eq!(welch(&[1.0; 10], &[1.0; 10]).unwrap().p, 1.0);
        assert!(welch(&[], &[1.0]).is_none());
    }

    #[test]
    fn p_values_are_uniform_under_the_null() {
        // two samples of 10 from the same normal law, 4000 times: about 5 % below 0.05
        use rand::SeedableRng;
        use rand_distr::{Distribution, Normal};
        let mut r = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let n = Normal::new(0.0, 1.0).unwrap();
        let mut below = 0;
        let trials = 4000;
        for _ in 0..trials {
            let a: Vec<f64> = (0..10).map(|_| n.sample(&mut r)).collect();
            let b: Vec<f64> = (0..10).map(|_| n.sample(&mut r)).collect();
            below += (welch(&a, &b).unwrap().p < 0.05) as usize;
        }
        let rate = below as f64 / trials as f64;
        // binomial std at 5 %: √(0.05·0.95/4000) ≈ 0.0034; allow 4 of them
        assert!((rate - 0.05).abs() < 0.014, "rate {rate}");
    }

    #[test]
    fn holm_steps_down_and_stays_monotone() {
        // sorted 0.01, 0.03, 0.04 → 3·0.01, max(0.03, 2·0.03), max(0.06, 1·0.04)
        let a = holm(&[0.01, 0.04, 0.03]);
        let want = [0.03, 0.06, 0.06];
        for (x, y) in a.iter().zip(want) {
            assert!((x - y).abs() < 1e-15, "{a:?}");
        }
        assert_eq!(holm(&[0.5, 0.9]), vec![1.0, 1.0]);
        assert!(holm(&[]).is_empty());
    }
}
