//! The GRU's weights and its inference step in order-fixed f64 Rust (the same code for `run`,
//! the stepper and the trainer's held-out error), so that the states are a deterministic
//! function of the weights on every CPU: the matrix–vector products are the ESN's dense kernels
//! (`esn::matrix`, exactly rounded fused multiply-adds in a fixed order on every SIMD level),
//! tanh is the crate's own (`esn::tanh`, the same bits everywhere) and σ(x) = ½ + ½·tanh(x/2).

use ndarray::ArrayView2;
use rand::RngExt;

use crate::reservoir::esn::tanh::leak;
use crate::reservoir::esn::{Kernel, Matrix, Storage};
use crate::seed::{self, Purpose};

/// The weights, in the layout trainer and inference share: input-major matrices (row k
/// multiplies input k), the 3H gate columns in the order r, z, n.
#[derive(Debug, Clone, PartialEq)]
pub struct Weights {
    /// D, input channels.
    pub d: usize,
    /// H, hidden units.
    pub h: usize,
    /// Q, outputs of the training head (0 before training).
    pub q: usize,
    /// D × 3H.
    pub w_ih: Vec<f64>,
    /// H × 3H.
    pub w_hh: Vec<f64>,
    /// 3H.
    pub b_ih: Vec<f64>,
    /// 3H.
    pub b_hh: Vec<f64>,
    /// H × Q, the linear head the network is trained through.
    pub w_out: Vec<f64>,
    /// Q.
    pub b_out: Vec<f64>,
}

/// `n` draws from U(−a, a), rounded to f32 (the trainer's precision).
fn uniform(r: &mut impl rand::Rng, n: usize, a: f64) -> Vec<f64> {
    (0..n).map(|_| r.random_range(-a..a) as f32 as f64).collect()
}

impl Weights {
    /// PyTorch's GRU initialisation, every weight and bias ~ U(−1/√H, 1/√H), from the `Weights`
    /// stream of `seed` (sub-stream 0, in the order W_ih, W_hh, b_ih, b_hh); no head yet.
    pub fn init(d: usize, h: usize, seed: u64) -> Weights {
        let a = 1.0 / (h as f64).sqrt();
        let mut r = seed::rng_sub(seed, Purpose::Weights, 0);
        let w_ih = uniform(&mut r, d * 3 * h, a);
        let w_hh = uniform(&mut r, h * 3 * h, a);
        let b_ih = uniform(&mut r, 3 * h, a);
        let b_hh = uniform(&mut r, 3 * h, a);
        Weights { d, h, q: 0, w_ih, w_hh, b_ih, b_hh, w_out: vec![], b_out: vec![] }
    }

    /// The head for `q` outputs, ~ U(−1/√H, 1/√H) (PyTorch's `Linear`), from sub-stream 1.
    pub fn with_head(mut self, q: usize, seed: u64) -> Weights {
        let a = 1.0 / (self.h as f64).sqrt();
        let mut r = seed::rng_sub(seed, Purpose::Weights, 1);
        self.w_out = uniform(&mut r, self.h * q, a);
        self.b_out = uniform(&mut r, q, a);
        self.q = q;
        self
    }

    /// Trained parameters: the recurrent part and the head.
    pub fn count(&self) -> usize {
        self.w_ih.len() + self.w_hh.len() + self.b_ih.len() + self.b_hh.len() + self.w_out.len() + self.b_out.len()
    }

    /// Multiply-adds of one step: the two affine maps and the 3H gate products.
    pub fn ops_per_step(&self) -> u64 {
        (3 * self.h * (self.d + self.h) + 3 * self.h) as u64
    }
}

/// The weights ready for inference: W_ihᵀ and W_hhᵀ as the ESN's dense matrices (every output a
/// fixed sequence of exactly rounded fused multiply-adds, the same bits on every SIMD level).
#[derive(Debug, Clone)]
pub struct Cell {
    w: Weights,
    ih: Matrix,
    hh: Matrix,
    kernel: Kernel,
}

/// Buffers of one step (allocated once per run or stepper).
#[derive(Debug, Clone)]
pub struct Scratch {
    gi: Vec<f64>,
    gh: Vec<f64>,
    half: Vec<f64>,
    t: Vec<f64>,
    pn: Vec<f64>,
    tn: Vec<f64>,
    zeros: Vec<f64>,
}

impl Cell {
    /// For `w`, on `kernel`.
    pub fn new(w: Weights, kernel: Kernel) -> Cell {
        let (d, h) = (w.d, w.h);
        let ih = ArrayView2::from_shape((d, 3 * h), &w.w_ih).expect("D × 3H weights");
        let hh = ArrayView2::from_shape((h, 3 * h), &w.w_hh).expect("H × 3H weights");
        let (ih, hh) = (Matrix::from_dense(ih.t(), Storage::Dense), Matrix::from_dense(hh.t(), Storage::Dense));
        Cell { w, ih, hh, kernel }
    }

    /// The weights.
    pub fn weights(&self) -> &Weights {
        &self.w
    }

    /// Buffers for [`Cell::step`].
    pub fn scratch(&self) -> Scratch {
        let h = self.w.h;
        let v = |n: usize| vec![0.0; n];
        Scratch { gi: v(3 * h), gh: v(3 * h), half: v(2 * h), t: v(2 * h), pn: v(h), tn: v(h), zeros: v(2 * h) }
    }

    /// One GRU step (PyTorch's equations): h' from input `x` and the previous state `h`.
    ///
    /// ```text
    /// r = σ(W_ir x + b_ir + W_hr h + b_hr)
    /// z = σ(W_iz x + b_iz + W_hz h + b_hz)
    /// n = tanh(W_in x + b_in + r ⊙ (W_hn h + b_hn))
    /// h' = (1 − z) ⊙ n + z ⊙ h
    /// ```
    ///
    /// with σ(x) = ½ + ½·tanh(x/2) and the crate's tanh, vectorised on the kernel.
    pub fn step(&self, x: &[f64], h: &[f64], out: &mut [f64], s: &mut Scratch) {
        let (w, u, k) = (&self.w, self.w.h, self.kernel);
        s.gi.copy_from_slice(&w.b_ih);
        self.ih.mul_add_to(x, &mut s.gi, k);
        s.gh.copy_from_slice(&w.b_hh);
        self.hh.mul_add_to(h, &mut s.gh, k);
        for ((a, gi), gh) in s.half.iter_mut().zip(&s.gi[..2 * u]).zip(&s.gh[..2 * u]) {
            *a = 0.5 * (gi + gh);
        }
        // tanh(p) = 0·0 + 1·tanh(p), the ESN's vectorised leaky update with keep 0 and rate 1
        leak(k, &s.half, &s.zeros, &mut s.t, 0.0, 1.0);
        for j in 0..u {
            let r = 0.5 + 0.5 * s.t[j];
            s.pn[j] = s.gi[2 * u + j] + r * s.gh[2 * u + j];
        }
        leak(k, &s.pn, &s.zeros[..u], &mut s.tn, 0.0, 1.0);
        for j in 0..u {
            let z = 0.5 + 0.5 * s.t[u + j];
            out[j] = (1.0 - z) * s.tn[j] + z * h[j];
        }
    }

    /// The head's output for state `h`: y = b_out + Σ_k h[k]·W_out[k, :] (k in order).
    pub fn head(&self, h: &[f64], y: &mut [f64]) {
        let w = &self.w;
        y.copy_from_slice(&w.b_out);
        for (hk, row) in h.iter().zip(w.w_out.chunks_exact(w.q.max(1))) {
            for (yj, wj) in y.iter_mut().zip(row) {
                *yj += hk * wj;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One step by the textbook formulas with a separate slow evaluation (libm's tanh and exp).
    #[test]
    fn step_follows_the_equations_on_every_kernel() {
        let w = Weights::init(3, 4, 9);
        let (x, h) = ([0.3, -0.7, 0.1], [0.2, -0.1, 0.5, 0.0]);
        let col = |m: &[f64], rows: usize, v: &[f64], c: usize| (0..rows).map(|k| m[k * 12 + c] * v[k]).sum::<f64>();
        let sig = |v: f64| 1.0 / (1.0 + (-v).exp());
        let first = {
            let c = Cell::new(w.clone(), Kernel::SCALAR);
            let mut out = [0.0; 4];
            c.step(&x, &h, &mut out, &mut c.scratch());
            out
        };
        for j in 0..4 {
            let g = |gate: usize| (col(&w.w_ih, 3, &x, gate * 4 + j) + w.b_ih[gate * 4 + j], col(&w.w_hh, 4, &h, gate * 4 + j) + w.b_hh[gate * 4 + j]);
            let (r, z) = (sig(g(0).0 + g(0).1), sig(g(1).0 + g(1).1));
            let n = (g(2).0 + r * g(2).1).tanh();
            let want = (1.0 - z) * n + z * h[j];
            assert!((first[j] - want).abs() < 1e-14, "unit {j}: {} vs {want}", first[j]);
        }
        for k in Kernel::available() {
            let c = Cell::new(w.clone(), k);
            let mut out = [0.0; 4];
            c.step(&x, &h, &mut out, &mut c.scratch());
            assert_eq!(out.map(f64::to_bits), first.map(f64::to_bits), "{k}");
        }
        assert_eq!(w.count(), 3 * 4 * (3 + 4) + 6 * 4);
        assert_eq!(w.clone().with_head(2, 9).count(), w.count() + 4 * 2 + 2);
    }
}
