//! The streaming estimator: one torque row in, GRFs and contacts out, no look-ahead.
//!
//! Per sample t (physical torques τ(t) in N·m, optionally the measured GRF g(t) in N):
//!
//! ```text
//! u_c = centre + half_range · (τ_c / s_c)          (the fitted encoding, data::encoding)
//! x   = Stepper::step(u)                           (the reservoir, reservoir::stream)
//! ŷ   = Σᵢ xᵢ W_i + W_bias                         (GRF readout, min–max units)
//! ĝ_l = ŷ_l · span_l + min_l                       (newtons, data::normalise)
//! c_l = Σᵢ xᵢ C_i + C_bias,  stance_l = c_l > 0.5  (contact readout, readout::contact)
//! ```
//!
//! With `adapt` (RLS, `readout::rls`), after the prediction and once the washout is over, a
//! measured g(t) updates W from the target (g − min)/span. `step` allocates nothing. `reset`
//! restarts the reservoir (a fresh `Stepper`) and the washout, keeping the readouts.

use super::Estimator;
use crate::data::channels::N_LEGS;
use crate::error::Result;
use crate::linalg::mul_add_bias;
use crate::readout::contact::DECISION;
use crate::readout::{Rls, RlsState};
use crate::reservoir::Stepper;

/// The outputs of one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// Estimated vertical GRF per leg (FR, HR, FL, HL), newtons.
    pub grf_n: [f64; N_LEGS],
    /// Estimated GRF in min–max units (what the metrics compare).
    pub grf_scaled: [f64; N_LEGS],
    /// Contact classifier outputs.
    pub contact_score: [f64; N_LEGS],
    /// Stance per leg (`contact_score > 0.5`).
    pub stance: [bool; N_LEGS],
}

/// A trained estimator stepped one sample at a time.
pub struct OnlineEstimator<'a> {
    est: &'a Estimator,
    stepper: Box<dyn Stepper + 'a>,
    input: Vec<f64>,
    state: Vec<f64>,
    target: [f64; N_LEGS],
    rls: Option<RlsState>,
    samples: u64,
    /// Samples since the fresh start or the last [`OnlineEstimator::reset`].
    warm: u64,
}

impl<'a> OnlineEstimator<'a> {
    pub(super) fn new(est: &'a Estimator, adapt: Option<Rls>) -> Result<Self> {
        let stepper = est.model().start()?;
        let b = &est.body;
        let rls = match adapt {
            Some(r) => Some(r.start_from(b.state_dim, N_LEGS, &b.grf.weights.0)?),
            None => None,
        };
        Ok(OnlineEstimator {
            input: vec![0.0; b.input_dim],
            state: vec![0.0; b.state_dim],
            target: [0.0; N_LEGS],
            est,
            stepper,
            rls,
            samples: 0,
            warm: 0,
        })
    }

    /// Samples stepped so far.
    pub fn samples(&self) -> u64 {
        self.samples
    }

    /// Samples stepped since the fresh start or the last [`OnlineEstimator::reset`] (the
    /// washout counts from there).
    pub fn since_reset(&self) -> u64 {
        self.warm
    }

    /// Restart the reservoir from its fresh state (as after a gap in the samples): the next
    /// sample is its first, and the washout starts again. The readouts stay as they are,
    /// including what `adapt` has learnt so far.
    pub fn reset(&mut self) -> Result<()> {
        self.stepper = self.est.model().start()?;
        self.state.iter_mut().for_each(|x| *x = 0.0);
        self.warm = 0;
        Ok(())
    }

    /// Leading samples whose states are transients (no adaptation; `estimate` leaves them out
    /// of its metrics).
    pub fn washout(&self) -> u64 {
        self.est.body.washout as u64
    }

    /// RLS updates applied so far (0 without `adapt`).
    pub fn updates(&self) -> u64 {
        self.rls.as_ref().map_or(0, |r| r.updates())
    }

    /// The reservoir state of the last sample.
    pub fn state(&self) -> &[f64] {
        &self.state
    }

    /// Advance by one torque row (`input_dim` values, N·m); `grf`: the measured GRFs (newtons),
    /// if any, for `adapt`. On an error the state is unchanged and the row may be skipped.
    pub fn step(&mut self, torques: &[f64], grf: Option<&[f64]>) -> Result<Estimate> {
        let b = &self.est.body;
        crate::reservoir::stream::check_step(&b.kind, self.samples, torques, b.input_dim, &self.state, b.state_dim)?;
        crate::reservoir::stream::check_finite(&b.kind, self.samples, torques)?;
        let crate::data::encoding::Encoding::Symmetric { centre, half_range } = b.encoding.encoding;
        for ((u, t), s) in self.input.iter_mut().zip(torques).zip(&b.encoding.scale.0) {
            *u = centre + half_range * (*t / s);
        }
        self.stepper.step(&self.input, &mut self.state)?;
        let index = self.warm;
        self.samples += 1;
        self.warm += 1;

        let mut out = Estimate { grf_n: [0.0; N_LEGS], grf_scaled: [0.0; N_LEGS], contact_score: [0.0; N_LEGS], stance: [false; N_LEGS] };
        let p = b.state_dim;
        match &self.rls {
            Some(r) => r.predict(&self.state, &mut out.grf_scaled),
            None => mul_add_bias(&self.state, 1, p, &b.grf.weights.0, N_LEGS, &mut out.grf_scaled),
        }
        for l in 0..N_LEGS {
            out.grf_n[l] = out.grf_scaled[l] * b.grf_scaling.span.0[l] + b.grf_scaling.min.0[l];
        }
        mul_add_bias(&self.state, 1, p, &b.contact.readout.weights.0, N_LEGS, &mut out.contact_score);
        for l in 0..N_LEGS {
            out.stance[l] = out.contact_score[l] > DECISION;
        }
        if let (Some(r), Some(g)) = (self.rls.as_mut(), grf) {
            if index >= b.washout as u64 && g.len() == N_LEGS {
                for (l, (t, &gl)) in self.target.iter_mut().zip(g).enumerate() {
                    *t = (gl - b.grf_scaling.min.0[l]) / b.grf_scaling.span.0[l];
                }
                r.update(&self.state, &self.target)?;
            }
        }
        Ok(out)
    }
}
