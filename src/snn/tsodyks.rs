//! `tsodyks_synapse` (Tsodyks, Uziel & Markram 2000; 3-state model), docs/nest-semantics.md §1.6.
//!
//! For each presynaptic spike with stamp time t = `0.001·(100·stamp)` ms:
//!
//! ```text
//! Δ   = t − t_last
//! Fu  = exp(−Δ/τ_fac)  (0 if τ_fac = 0);   Fy = exp(−Δ/τ_psc);   Gr = expm1(−Δ/τ_rec)
//! Kxy = (Gr·τ_rec − (Fy − 1)·τ_psc) / (τ_psc − τ_rec)
//! z   = 1 − x − y
//! u ← u·Fu;   x ← x + (Kxy·y − Gr·z);   y ← y·Fy          # exact propagation, this grouping
//! u ← u + U·(1 − u)                                      # facilitation jump
//! Δy = u·x;   x ← x − Δy;   y ← y + Δy                     # release
//! deliver w·Δy;   t_last ← t
//! ```
//!
//! t_last starts at 0 (not −∞), so a depleted initial state (IGITUGraz u0/x0, docs/models.md §2.4) recovers
//! from t = 0 on. The state is updated when the presynaptic neuron spikes; NEST runs the same code
//! at the next slice boundary with the same stamp, so the delivered weights are identical (§1.1).

use crate::error::{Error, Result};

/// One tsodyks synapse: parameters and state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tsodyks {
    /// Target neuron.
    pub target: u32,
    /// Delay in steps (≥ 1).
    pub delay: u32,
    /// Weight w (mV jump at full release).
    pub w: f64,
    /// Utilisation increment U, in (0, 1].
    pub big_u: f64,
    /// τ_psc (ms) > 0.
    pub tau_psc: f64,
    /// τ_fac (ms) ≥ 0 (0 = no facilitation).
    pub tau_fac: f64,
    /// τ_rec (ms) > 0, ≠ τ_psc.
    pub tau_rec: f64,
    /// Utilisation u.
    pub u: f64,
    /// Recovered fraction x.
    pub x: f64,
    /// Active fraction y.
    pub y: f64,
    /// Time of the last spike (ms); starts at 0.
    pub t_last: f64,
}

/// The synaptic parameters shared by a class (EE, EI, IE, II).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TsodyksParams {
    /// U.
    pub big_u: f64,
    /// τ_psc (ms).
    pub tau_psc: f64,
    /// τ_fac (ms).
    pub tau_fac: f64,
    /// τ_rec (ms).
    pub tau_rec: f64,
    /// Initial u.
    pub u0: f64,
    /// Initial x.
    pub x0: f64,
}

impl TsodyksParams {
    /// Range checks; `name` prefixes the field names in errors.
    pub fn validate(&self, name: &str) -> Result<()> {
        use crate::validate;
        validate::in_range(&format!("{name}.big_u"), self.big_u, 1e-9, 1.0)?;
        validate::positive(&format!("{name}.tau_psc"), self.tau_psc)?;
        validate::non_negative(&format!("{name}.tau_fac"), self.tau_fac)?;
        validate::positive(&format!("{name}.tau_rec"), self.tau_rec)?;
        if self.tau_rec == self.tau_psc {
            return Err(Error::param(&format!("{name}.tau_rec"), self.tau_rec, "a value ≠ tau_psc"));
        }
        validate::in_range(&format!("{name}.u0"), self.u0, 0.0, 1.0)?;
        validate::in_range(&format!("{name}.x0"), self.x0, 0.0, 1.0)?;
        Ok(())
    }

    /// A synapse of this class with fresh y = 0 and t_last = 0.
    pub fn synapse(&self, target: u32, delay: u32, w: f64) -> Tsodyks {
        Tsodyks {
            target,
            delay,
            w,
            big_u: self.big_u,
            tau_psc: self.tau_psc,
            tau_fac: self.tau_fac,
            tau_rec: self.tau_rec,
            u: self.u0,
            x: self.x0,
            y: 0.0,
            t_last: 0.0,
        }
    }
}

/// The propagation factors of one inter-spike interval Δ for one (τ_fac, τ_psc, τ_rec): pure
/// functions of those four doubles, so synapses that share them (all outgoing synapses of one
/// neuron share t_last, hence Δ; a class shares the τs) can share one computation bit for bit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Factors {
    /// exp(−Δ/τ_fac), or 0 without facilitation.
    pub fu: f64,
    /// exp(−Δ/τ_psc).
    pub fy: f64,
    /// expm1(−Δ/τ_rec).
    pub gr: f64,
    /// (Gr·τ_rec − (Fy − 1)·τ_psc) / (τ_psc − τ_rec).
    pub kxy: f64,
}

/// The factors of the synapses of one presynaptic spike, each recomputed only when its own
/// inputs change: F_u from (Δ, τ_fac), F_y from (Δ, τ_psc), G_r from (Δ, τ_rec), K_xy from
/// those two. Every factor is a pure function of its inputs, so a reused value has the bits a
/// fresh computation would. The synapses of one spike share Δ (all were last updated at the
/// neuron's previous spike) and a class shares its τs; the LSM's four classes also share τ_psc
/// (docs/models.md §2.4), so an E neuron's spike into both its classes makes five libm calls, not
/// six. (Measured: no change of the paper LSM's or a 256-neuron LSM's run time beyond the noise
/// of machine C, docs/performance.md "What bounds the full step"; the memo lives here so that
/// the engine knows nothing of the factors.)
#[derive(Debug, Clone, Copy)]
pub struct FactorMemo {
    /// Bits of (Δ, τ_fac, τ_psc, τ_rec) of `f`, or `None` before the first synapse.
    key: Option<[u64; 4]>,
    f: Factors,
}

impl Default for FactorMemo {
    fn default() -> Self {
        FactorMemo { key: None, f: Factors { fu: 0.0, fy: 0.0, gr: 0.0, kxy: 0.0 } }
    }
}

impl FactorMemo {
    /// The factors of synapse `syn` for interval `h` (ms).
    #[inline(always)]
    pub fn get(&mut self, syn: &Tsodyks, h: f64) -> Factors {
        let (kh, kf, kp, kr) = (h.to_bits(), syn.tau_fac.to_bits(), syn.tau_psc.to_bits(), syn.tau_rec.to_bits());
        // Compared word by word: as one array the key was spilled and reloaded as 16-byte
        // words (a store-forwarding stall, 16 % of the engine's deliveries).
        match self.key {
            Some([h0, f0, p0, r0]) if h0 == kh => {
                if f0 == kf && p0 == kp && r0 == kr {
                    return self.f;
                }
                if f0 != kf {
                    self.f.fu = syn.fu(h);
                }
                if p0 != kp {
                    self.f.fy = syn.fy(h);
                }
                if r0 != kr {
                    self.f.gr = syn.gr(h);
                }
                if p0 != kp || r0 != kr {
                    self.f.kxy = syn.kxy(self.f.fy, self.f.gr);
                }
            }
            _ => self.f = syn.factors(h),
        }
        self.key = Some([kh, kf, kp, kr]);
        self.f
    }
}

impl Tsodyks {
    /// The factors for interval `h` (ms) with this synapse's time constants.
    #[inline]
    pub fn factors(&self, h: f64) -> Factors {
        let (fu, fy, gr) = (self.fu(h), self.fy(h), self.gr(h));
        Factors { fu, fy, gr, kxy: self.kxy(fy, gr) }
    }

    /// F_u = exp(−Δ/τ_fac), 0 without facilitation.
    #[inline]
    fn fu(&self, h: f64) -> f64 {
        if self.tau_fac == 0.0 {
            0.0
        } else {
            (-h / self.tau_fac).exp()
        }
    }

    /// F_y = exp(−Δ/τ_psc).
    #[inline]
    fn fy(&self, h: f64) -> f64 {
        (-h / self.tau_psc).exp()
    }

    /// G_r = expm1(−Δ/τ_rec).
    #[inline]
    fn gr(&self, h: f64) -> f64 {
        (-h / self.tau_rec).exp_m1()
    }

    /// K_xy from F_y and G_r.
    #[inline]
    fn kxy(&self, fy: f64, gr: f64) -> f64 {
        (gr * self.tau_rec - (fy - 1.0) * self.tau_psc) / (self.tau_psc - self.tau_rec)
    }

    /// Process a presynaptic spike at time `t` (ms, the stamp time); returns the delivered
    /// weight w·Δy.
    #[inline]
    pub fn on_spike(&mut self, t: f64) -> f64 {
        let f = self.factors(t - self.t_last);
        self.on_spike_with(t, &f)
    }

    /// [`Tsodyks::on_spike`] with the factors of Δ = t − t_last already computed.
    #[inline]
    pub fn on_spike_with(&mut self, t: f64, f: &Factors) -> f64 {
        let z = 1.0 - self.x - self.y;
        self.u *= f.fu;
        self.x += f.kxy * self.y - f.gr * z;
        self.y *= f.fy;
        self.u += self.big_u * (1.0 - self.u);
        let dy = self.u * self.x;
        self.x -= dy;
        self.y += dy;
        self.t_last = t;
        self.w * dy
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    fn bits(f: &Factors) -> [u64; 4] {
        [f.fu.to_bits(), f.fy.to_bits(), f.gr.to_bits(), f.kxy.to_bits()]
    }

    /// The memo gives, synapse after synapse, the bits of a fresh [`Tsodyks::factors`] whatever
    /// changes between two synapses: Δ, any one τ, several, or none (the four LSM classes with
    /// τ_fac = 0 added, and Δ repeated or not).
    #[test]
    fn memo_gives_the_bits_of_a_fresh_computation() {
        let classes = [(1.0, 2.0, 813.0), (1790.0, 2.0, 399.0), (376.0, 2.0, 45.0), (21.0, 2.0, 706.0), (0.0, 3.0, 813.0), (0.0, 2.0, 813.0), (0.0, 2.0, 45.0)];
        let mut r = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let mut memo = FactorMemo::default();
        let mut h = 0.1;
        let (mut reused, mut fresh) = (0, 0);
        for _ in 0..20_000 {
            if r.random_bool(0.3) {
                h = r.random_range(0.1..300.0);
            }
            let (tau_fac, tau_psc, tau_rec) = classes[r.random_range(0..classes.len())];
            let p = TsodyksParams { big_u: 0.5, tau_psc, tau_fac, tau_rec, u0: 0.5, x0: 1.0 };
            let syn = p.synapse(0, 1, 1.0);
            let want = syn.factors(h);
            let before = memo.key;
            let got = memo.get(&syn, h);
            assert_eq!(bits(&got), bits(&want), "h {h}, τ ({tau_fac}, {tau_psc}, {tau_rec})");
            if before == memo.key {
                reused += 1;
            } else {
                fresh += 1;
            }
        }
        assert!(reused > 1000 && fresh > 1000, "both paths taken: {reused} reused, {fresh} recomputed");
    }
}
