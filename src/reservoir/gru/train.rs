//! Training the GRU by truncated backpropagation through time, in candle (CPU, f32).
//!
//! The rows of one trial's training part ([`Supervision`]) are split into
//!
//! ```text
//! fit rows  [0, n − v)     v = ⌊val_frac·n⌋: trained on
//! held out  [n − v, n)     early stopping and the learning-rate schedule
//! ```
//!
//! The fit rows are cut into B contiguous streams of L = ⌊(n − v)/B⌋ rows (the last
//! (n − v) mod B rows are not trained on), stepped side by side; every epoch runs the streams
//! from a zero hidden state through ⌈L/T⌉ segments of T steps, carrying the hidden state from one
//! segment to the next but not its gradient (stateful truncated BPTT). The loss of a segment is
//! the mean squared error of the linear head ŷ = W_out h + b_out over its rows and outputs,
//! without the first `washout` steps of the epoch; each segment is one Adam update (β = 0.9,
//! 0.999, ε = 1e−8, no weight decay) with the gradient's global norm clipped to `clip`.
//!
//! After each epoch the held-out MSE is measured with the f64 inference code (`cell.rs`, the
//! code the trial then runs) from a zero state [`BURN_IN`] rows before the held-out tail. The
//! learning rate is halved after every second consecutive epoch without a new lowest held-out
//! MSE; training stops after `patience` such epochs, or after `epochs`; the weights of the epoch
//! with the lowest held-out MSE are kept. There is no data shuffling: the only random numbers
//! are the initial weights (`cell::Weights::init`), so training is a function of the seed and the
//! data. It is bit-reproducible on one machine with one thread count; candle's matrix products
//! (the `gemm` crate) pick their SIMD kernels at run time and may split work over threads, so
//! another CPU (or another `RAYON_NUM_THREADS`) may round differently and, through the
//! training's feedback, end at slightly different weights. Inference from given weights is
//! order-fixed f64 code and gives the same bits everywhere.

use candle_core::{DType, Device, Tensor, Var};
use candle_nn::{AdamW, Optimizer, ParamsAdamW};

use super::cell::{Cell, Weights};
use crate::reservoir::esn::Kernel;
use super::params::GruParams;
use crate::error::{Error, Result};
use crate::reservoir::{Epoch, Supervision};

/// Rows run before the held-out tail, from a zero state, when measuring the held-out MSE (5 s of
/// 50 ms samples, several times the memory a GRU of this size keeps of a zero start).
pub const BURN_IN: usize = 100;

fn ce(e: candle_core::Error) -> Error {
    Error::numerical("gru training", e.to_string())
}

/// The trainable tensors, in `Weights`' layout.
struct Net {
    w_ih: Var,
    w_hh: Var,
    b_ih: Var,
    b_hh: Var,
    w_out: Var,
    b_out: Var,
}

fn var(v: &[f64], shape: &[usize], dev: &Device) -> Result<Var> {
    let data: Vec<f32> = v.iter().map(|x| *x as f32).collect();
    Var::from_tensor(&Tensor::from_vec(data, shape, dev).map_err(ce)?).map_err(ce)
}

fn values(v: &Var) -> Result<Vec<f64>> {
    Ok(v.as_tensor().flatten_all().and_then(|t| t.to_vec1::<f32>()).map_err(ce)?.into_iter().map(f64::from).collect())
}

impl Net {
    fn new(w: &Weights, dev: &Device) -> Result<Net> {
        let (d, h, q) = (w.d, w.h, w.q);
        Ok(Net {
            w_ih: var(&w.w_ih, &[d, 3 * h], dev)?,
            w_hh: var(&w.w_hh, &[h, 3 * h], dev)?,
            b_ih: var(&w.b_ih, &[3 * h], dev)?,
            b_hh: var(&w.b_hh, &[3 * h], dev)?,
            w_out: var(&w.w_out, &[h, q], dev)?,
            b_out: var(&w.b_out, &[q], dev)?,
        })
    }

    fn vars(&self) -> Vec<Var> {
        vec![self.w_ih.clone(), self.w_hh.clone(), self.b_ih.clone(), self.b_hh.clone(), self.w_out.clone(), self.b_out.clone()]
    }

    fn weights(&self, d: usize, h: usize, q: usize) -> Result<Weights> {
        Ok(Weights {
            d,
            h,
            q,
            w_ih: values(&self.w_ih)?,
            w_hh: values(&self.w_hh)?,
            b_ih: values(&self.b_ih)?,
            b_hh: values(&self.b_hh)?,
            w_out: values(&self.w_out)?,
            b_out: values(&self.b_out)?,
        })
    }

    /// The segment's head outputs ((len·B) × Q, time-major) and the last hidden state, from
    /// hidden state `h0` (B × H) and inputs `x` ((len·B) × D, time-major).
    fn forward(&self, x: &Tensor, h0: &Tensor, len: usize, b: usize, u: usize) -> candle_core::Result<(Tensor, Tensor)> {
        let mut h = h0.clone();
        let mut hs = Vec::with_capacity(len);
        for t in 0..len {
            // the input projection per step: a projection of the whole segment sliced per step
            // would make every slice's gradient a zero-padded copy of the whole segment
            let gi_t = x.narrow(0, t * b, b)?.matmul(self.w_ih.as_tensor())?.broadcast_add(self.b_ih.as_tensor())?;
            let gh = h.matmul(self.w_hh.as_tensor())?.broadcast_add(self.b_hh.as_tensor())?;
            let rz = candle_nn::ops::sigmoid(&(gi_t.narrow(1, 0, 2 * u)? + gh.narrow(1, 0, 2 * u)?)?)?;
            let (r, z) = (rz.narrow(1, 0, u)?, rz.narrow(1, u, u)?);
            let n = (gi_t.narrow(1, 2 * u, u)? + (r * gh.narrow(1, 2 * u, u)?)?)?.tanh()?;
            h = ((z.affine(-1.0, 1.0)? * n)? + (z * &h)?)?;
            hs.push(h.clone());
        }
        let all = Tensor::cat(&hs, 0)?;
        let y = all.matmul(self.w_out.as_tensor())?.broadcast_add(self.b_out.as_tensor())?;
        Ok((y, h))
    }
}

/// One TBPTT segment: steps [start, start + len) of every stream.
struct Segment {
    x: Tensor,
    y: Tensor,
    len: usize,
    /// Leading steps left out of the loss (the washout, in the first segment only).
    skip: usize,
}

/// The held-out MSE of `w` (head outputs against targets) over rows [fit, n), run from a zero
/// state [`BURN_IN`] rows earlier.
pub fn held_out_mse(c: &Cell, sup: &Supervision, fit: usize) -> f64 {
    let (n, w) = (sup.inputs.nrows(), c.weights());
    let from = fit.saturating_sub(BURN_IN);
    let mut s = c.scratch();
    let (mut h, mut next, mut y) = (vec![0.0; w.h], vec![0.0; w.h], vec![0.0; w.q]);
    let mut x = vec![0.0; w.d];
    let (mut sum, mut count) = (0.0, 0usize);
    for t in from..n {
        x.iter_mut().zip(sup.inputs.row(t).iter()).for_each(|(a, b)| *a = *b);
        c.step(&x, &h, &mut next, &mut s);
        std::mem::swap(&mut h, &mut next);
        if t >= fit {
            c.head(&h, &mut y);
            for (p, target) in y.iter().zip(sup.targets.row(t).iter()) {
                sum += (p - target) * (p - target);
            }
            count += w.q;
        }
    }
    sum / count.max(1) as f64
}

/// What one training produced.
#[derive(Debug, Clone)]
pub struct Fit {
    pub weights: Weights,
    pub curve: Vec<Epoch>,
    pub best_epoch: usize,
}

/// Train from `init` (recurrent weights and head) on `sup` with `p`'s schedule.
pub fn fit(init: Weights, p: &GruParams, sup: &Supervision, kernel: Kernel) -> Result<Fit> {
    let (n, d, q, u) = (sup.inputs.nrows(), init.d, init.q, init.h);
    if sup.targets.nrows() != n || sup.inputs.ncols() != d || sup.targets.ncols() != q {
        return Err(Error::param(
            "gru training rows",
            format!("{n} × {} inputs, {} × {} targets", sup.inputs.ncols(), sup.targets.nrows(), sup.targets.ncols()),
            &format!("n × {d} inputs and n × {q} targets"),
        ));
    }
    if let Some(v) = sup.inputs.iter().chain(sup.targets.iter()).find(|v| !v.is_finite()) {
        return Err(Error::param("gru training rows", v, "finite inputs and targets"));
    }
    let held = ((p.val_frac * n as f64).floor() as usize).max(1);
    let fit_rows = n.saturating_sub(held);
    let b = p.batch.min(fit_rows / p.window).max(1);
    let len = fit_rows / b;
    if len < p.washout + 2 {
        return Err(Error::param(
            "gru training rows",
            n,
            &format!("enough rows that each of the {b} streams has ≥ washout + 2 = {} steps after the held-out {:.0} %", p.washout + 2, 100.0 * p.val_frac),
        ));
    }

    let dev = Device::Cpu;
    let segments = segments(sup, b, len, p, &dev).map_err(ce)?;
    let net = Net::new(&init, &dev)?;
    let mut opt = AdamW::new(net.vars(), ParamsAdamW { lr: p.lr, beta1: 0.9, beta2: 0.999, eps: 1e-8, weight_decay: 0.0 }).map_err(ce)?;
    let zero = Tensor::zeros((b, u), DType::F32, &dev).map_err(ce)?;

    let mut curve = vec![];
    let mut best: Option<(f64, Weights, usize)> = None;
    let mut since = 0usize;
    let mut lr = p.lr;
    for epoch in 1..=p.epochs {
        let mut h = zero.clone();
        let (mut sum, mut rows) = (0.0f64, 0usize);
        let mut diverged = false;
        for seg in &segments {
            let (y, last) = net.forward(&seg.x, &h, seg.len, b, u).map_err(ce)?;
            let k = (seg.len - seg.skip) * b;
            let (y, target) = (y.narrow(0, seg.skip * b, k).map_err(ce)?, seg.y.narrow(0, seg.skip * b, k).map_err(ce)?);
            let loss = (y - target).and_then(|e| e.sqr()).and_then(|e| e.mean_all()).map_err(ce)?;
            let l = loss.to_scalar::<f32>().map_err(ce)? as f64;
            if !l.is_finite() {
                diverged = true;
                break;
            }
            sum += l * k as f64;
            rows += k;
            let mut grads = loss.backward().map_err(ce)?;
            clip(&net, &mut grads, p.clip).map_err(ce)?;
            opt.step(&grads).map_err(ce)?;
            h = last.detach();
        }
        if diverged {
            break;
        }
        let w = net.weights(d, u, q)?;
        let val = held_out_mse(&Cell::new(w.clone(), kernel), sup, fit_rows);
        curve.push(Epoch { epoch, train_mse: sum / rows.max(1) as f64, val_mse: val, lr });
        if !val.is_finite() {
            break;
        }
        if best.as_ref().is_none_or(|(v, _, _)| val < *v) {
            best = Some((val, w, epoch));
            since = 0;
        } else {
            since += 1;
            if since >= p.patience {
                break;
            }
            if since.is_multiple_of(2) {
                lr *= 0.5;
                opt.set_learning_rate(lr);
            }
        }
    }
    let Some((_, weights, best_epoch)) = best else {
        return Err(Error::numerical("gru training", format!("no epoch ended with a finite loss (learning rate {}; try a smaller `lr` or `clip`)", p.lr)));
    };
    Ok(Fit { weights, curve, best_epoch })
}

/// The TBPTT segments of the B streams (stream s = fit rows [s·L, (s+1)·L)), time-major.
fn segments(sup: &Supervision, b: usize, len: usize, p: &GruParams, dev: &Device) -> candle_core::Result<Vec<Segment>> {
    let (d, q) = (sup.inputs.ncols(), sup.targets.ncols());
    let mut out = vec![];
    let mut start = 0;
    while start < len {
        let l = p.window.min(len - start);
        let (mut x, mut y) = (Vec::with_capacity(l * b * d), Vec::with_capacity(l * b * q));
        for t in start..start + l {
            for s in 0..b {
                let row = s * len + t;
                x.extend(sup.inputs.row(row).iter().map(|v| *v as f32));
                y.extend(sup.targets.row(row).iter().map(|v| *v as f32));
            }
        }
        let skip = if start == 0 { p.washout.min(l - 1) } else { 0 };
        out.push(Segment { x: Tensor::from_vec(x, (l * b, d), dev)?, y: Tensor::from_vec(y, (l * b, q), dev)?, len: l, skip });
        start += l;
    }
    Ok(out)
}

/// Scale every gradient by min(1, clip/‖g‖), ‖g‖ the norm over all parameters together.
fn clip(net: &Net, grads: &mut candle_core::backprop::GradStore, clip: f64) -> candle_core::Result<()> {
    let vars = net.vars();
    let mut sq = 0.0f64;
    for v in &vars {
        if let Some(g) = grads.get(v.as_tensor()) {
            sq += g.sqr()?.sum_all()?.to_scalar::<f32>()? as f64;
        }
    }
    let norm = sq.sqrt();
    if norm > clip {
        let scale = clip / norm;
        for v in &vars {
            if let Some(g) = grads.remove(v.as_tensor()) {
                grads.insert(v.as_tensor(), (g * scale)?);
            }
        }
    }
    Ok(())
}
