//! The ESN's activation: a vectorisable double-precision tanh, and the leaky update that uses it.
//!
//! glibc's scalar `tanh` took ≈ 70 % of an ESN step at 100 units (perf, `benches/esn_step.rs`).
//! This one is branch-free so the compiler runs 8 lanes at once:
//!
//! ```text
//! a = min(|x|, 20)                      (tanh(20) = 1 − 8.5e−18 rounds to 1)
//! e = expm1(2a)                         2a = k·ln2 + r, |r| ≤ ln2/2 (Cody–Waite, k = round(2a/ln2))
//!     expm1(r) = r + r²/2! + … + r¹³/13!   (Horner with fused multiply-adds; truncation < 2e−17)
//!     expm1(2a) = 2ᵏ·expm1(r) + (2ᵏ − 1)
//! tanh(x) = sign(x) · e / (e + 2)
//! ```
//!
//! Accuracy: within 4 units in the last place of the correctly rounded value over the whole
//! range (checked against glibc's `tanh` in the tests below); the arithmetic is a fixed sequence
//! of IEEE operations, so it gives the same bits on every CPU, unlike a platform libm.

use super::matrix::Kernel;

const LN2_HI: f64 = 6.931_471_803_691_238_164_90e-1;
const LN2_LO: f64 = 1.908_214_929_270_587_700_02e-10;
const INV_LN2: f64 = std::f64::consts::LOG2_E;
/// 1.5·2⁵²: adding it rounds to an integer held in the low mantissa bits.
const SHIFT: f64 = 6_755_399_441_055_744.0;

/// 1/n! for n = 2 ..= 13, highest first (Horner order).
const INV_FACT: [f64; 12] = [
    1.0 / 6_227_020_800.0,
    1.0 / 479_001_600.0,
    1.0 / 39_916_800.0,
    1.0 / 3_628_800.0,
    1.0 / 362_880.0,
    1.0 / 40_320.0,
    1.0 / 5_040.0,
    1.0 / 720.0,
    1.0 / 120.0,
    1.0 / 24.0,
    1.0 / 6.0,
    1.0 / 2.0,
];

/// tanh(x) for finite x (see the module for the method and its accuracy).
#[inline(always)]
pub fn tanh(x: f64) -> f64 {
    let a = x.abs().min(20.0);
    let y = 2.0 * a;
    let t = y.mul_add(INV_LN2, SHIFT);
    let k = t - SHIFT;
    let r = (-k).mul_add(LN2_LO, (-k).mul_add(LN2_HI, y));
    let mut p = INV_FACT[0];
    for c in &INV_FACT[1..] {
        p = p.mul_add(r, *c);
    }
    // expm1(r) = r + r²·(1/2 + r/6 + …)
    let em = (p * r).mul_add(r, r);
    let pow2 = f64::from_bits((t.to_bits().wrapping_add(1023)) << 52);
    let e = pow2.mul_add(em, pow2 - 1.0);
    (e / (e + 2.0)).copysign(x)
}

/// One leaky update, the formula every variant uses.
#[inline(always)]
fn leak_one(p: f64, xp: f64, keep: f64, lr: f64) -> f64 {
    keep * xp + lr * tanh(p)
}

/// [`leak_one`] behind a call the loop vectoriser cannot look through (the scalar variant).
#[inline(never)]
fn leak_one_outlined(p: f64, xp: f64, keep: f64, lr: f64) -> f64 {
    leak_one(p, xp, keep, lr)
}

#[inline(always)]
fn leak_body(pre: &[f64], prev: &[f64], out: &mut [f64], keep: f64, lr: f64) {
    for ((o, &p), &xp) in out.iter_mut().zip(pre).zip(prev) {
        *o = leak_one(p, xp, keep, lr);
    }
}

fn leak_scalar(pre: &[f64], prev: &[f64], out: &mut [f64], keep: f64, lr: f64) {
    for ((o, &p), &xp) in out.iter_mut().zip(pre).zip(prev) {
        *o = leak_one_outlined(p, xp, keep, lr);
    }
}

/// `out[i] = keep·prev[i] + lr·tanh(pre[i])` (keep = 1 − lr), on the given kernel.
///
/// # Panics
/// If the three slices differ in length (checked in every build).
#[inline]
pub fn leak(kernel: Kernel, pre: &[f64], prev: &[f64], out: &mut [f64], keep: f64, lr: f64) {
    assert!(
        pre.len() == out.len() && prev.len() == out.len(),
        "leak: pre {}, prev {}, out {} entries",
        pre.len(),
        prev.len(),
        out.len()
    );
    leak_on(kernel, pre, prev, out, keep, lr)
}

crate::simd::multiversion! {
    #[inline]
    fn leak_on(pre: &[f64], prev: &[f64], out: &mut [f64], keep: f64, lr: f64) {
        scalar => leak_scalar(pre, prev, out, keep, lr),
        vector => leak_body(pre, prev, out, keep, lr),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Distance in units in the last place between two finite doubles of the same sign.
    fn ulps(a: f64, b: f64) -> u64 {
        if a == b {
            return 0;
        }
        assert_eq!(a.is_sign_negative(), b.is_sign_negative(), "{a} vs {b}");
        (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs()
    }

    #[test]
    fn matches_libm_to_a_few_ulp_over_the_whole_range() {
        let mut worst = (0u64, 0.0);
        let mut check = |x: f64| {
            let u = ulps(tanh(x), x.tanh());
            if u > worst.0 {
                worst = (u, x);
            }
        };
        for i in 0..=400_000 {
            check(-25.0 + 50.0 * i as f64 / 400_000.0);
        }
        for e in -320..2 {
            for m in [1.0, 1.234_567, 3.3, 7.77] {
                check(m * 10f64.powi(e));
                check(-m * 10f64.powi(e));
            }
        }
        for x in [0.0, -0.0, 19.99, 20.0, 20.01, 1e300, -1e300, f64::MIN_POSITIVE, f64::MAX] {
            check(x);
        }
        eprintln!("worst {} ulp at x = {:e}", worst.0, worst.1);
        assert!(worst.0 <= 4, "worst {} ulp at x = {:e}", worst.0, worst.1);
        assert_eq!(tanh(-0.0).to_bits(), (-0.0f64).to_bits());
        assert_eq!(tanh(1e-310), 1e-310f64.tanh());
    }

    #[test]
    fn every_kernel_gives_the_same_bits() {
        let pre: Vec<f64> = (0..103).map(|i| (i as f64 - 51.0) * 0.173).collect();
        let prev: Vec<f64> = (0..103).map(|i| (i as f64 * 0.7).sin()).collect();
        let mut a = vec![0.0; 103];
        leak(Kernel::SCALAR, &pre, &prev, &mut a, 0.3, 0.7);
        for k in Kernel::available() {
            let mut b = vec![0.0; 103];
            leak(k, &pre, &prev, &mut b, 0.3, 0.7);
            assert_eq!(a.iter().map(|v| v.to_bits()).collect::<Vec<_>>(), b.iter().map(|v| v.to_bits()).collect::<Vec<_>>(), "{k}");
        }
        for i in 0..103 {
            assert!((a[i] - (0.3 * prev[i] + 0.7 * pre[i].tanh())).abs() < 1e-15);
        }
    }
}
