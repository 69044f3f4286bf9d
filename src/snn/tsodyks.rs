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

impl Tsodyks {
    /// The factors for interval `h` (ms) with this synapse's time constants.
    #[inline]
    pub fn factors(&self, h: f64) -> Factors {
        let fu = if self.tau_fac == 0.0 { 0.0 } else { (-h / self.tau_fac).exp() };
        let fy = (-h / self.tau_psc).exp();
        let gr = (-h / self.tau_rec).exp_m1();
        let kxy = (gr * self.tau_rec - (fy - 1.0) * self.tau_psc) / (self.tau_psc - self.tau_rec);
        Factors { fu, fy, gr, kxy }
    }

    /// The inputs of [`Tsodyks::factors`] for interval `h`, as bits: equal keys give identical
    /// [`Factors`].
    #[inline]
    pub fn factors_key(&self, h: f64) -> [u64; 4] {
        [h.to_bits(), self.tau_fac.to_bits(), self.tau_psc.to_bits(), self.tau_rec.to_bits()]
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
