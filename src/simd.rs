//! Which compiled variant of the vectorised loops runs: a [`Simd`] level, obtained only from CPU
//! detection, so safe code cannot select an instruction set the CPU lacks.
//!
//! The hot loops (the ESN's mat-vec and tanh, the spiking engine's neuron pass) are written once
//! and compiled several times:
//!
//! | level | name | what runs |
//! |---|---|---|
//! | scalar | `scalar` | one element at a time through a non-inlined call (no packed arithmetic) |
//! | baseline | `sse2` (x86-64; `baseline` elsewhere) | the loops as the target is compiled (x86-64: SSE2, 2 lanes; fused multiply-add in software) |
//! | AVX2 | `avx2` | `#[target_feature(enable = "avx2,fma")]` ([`AVX2_FEATURES`]) |
//! | AVX-512 | `avx512` | `#[target_feature(enable = "avx512f,avx2,fma")]` ([`AVX512_FEATURES`]), plus the ESN's gather kernel |
//!
//! Every dispatching function is written with [`multiversion!`](crate::simd::multiversion): one
//! macro holds the feature sets above, the per-level wrappers and the one `unsafe` call into
//! them, so no loop can be compiled for a feature set other than its level's.
//!
//! Every level performs the same IEEE operations in the same order (no reassociation, no FMA
//! contraction; where the formula has a fused multiply-add it is exactly rounded on every level),
//! so all levels give the same bits; they differ in speed only.
//!
//! [`Simd::chosen`] is the widest level the CPU runs, unless the environment variable
//! `RESBENCH_SIMD` (`scalar`, `sse2`, `avx2`, `avx512`) asks for one; it is read once per
//! process. Asking for a level the CPU lacks, or an unknown name, is an error (the model that
//! would run it is not built), never undefined behaviour.

use std::sync::OnceLock;

use crate::error::{Error, Result};

/// The environment variable that forces a level.
pub const ENV: &str = "RESBENCH_SIMD";

/// The target features the AVX2 level's code is compiled with (what [`multiversion!`] enables;
/// `Simd` has this level only where the CPU has them all).
pub const AVX2_FEATURES: &str = "avx2,fma";
/// The target features of the AVX-512 level's code.
pub const AVX512_FEATURES: &str = "avx512f,avx2,fma";

/// Define a function compiled once per level that runs, given a [`Simd`] as its first
/// argument, the variant of that level: the `scalar` body at the scalar level, the `vector` body
/// as the target is compiled (baseline), and the `vector` body again inside functions compiled
/// with `#[target_feature(enable = "avx2,fma")]` and `"avx512f,avx2,fma"` ([`AVX2_FEATURES`],
/// [`AVX512_FEATURES`]); an `avx512` body, if given, replaces the vector body at that level
/// (the ESN's gather kernel). The bodies should call `#[inline(always)]` code, so that it is
/// compiled inside each level's function.
///
/// ```ignore
/// crate::simd::multiversion! {
///     /// Docs.
///     pub fn step_all<T: Trains>(st: &mut State, t: &mut T) -> bool {
///         scalar => body::<T, true>(st, t),
///         vector => body::<T, false>(st, t),
///     }
/// }
/// // called as step_all(simd, &mut st, &mut t)
/// ```
///
/// Generic parameters take at most one bound each (`T: Trait`), the arguments are plain
/// identifiers.
macro_rules! multiversion {
    (
        $(#[$meta:meta])*
        $vis:vis fn $name:ident $(<$($g:ident $(: $bound:path)?),* $(,)?>)? ($($arg:ident : $ty:ty),* $(,)?) $(-> $ret:ty)? {
            scalar => $scalar:expr,
            vector => $vector:expr
            $(, avx512 => $avx512:expr)? $(,)?
        }
    ) => {
        $(#[$meta])*
        $vis fn $name $(<$($g $(: $bound)?),*>)? (simd: $crate::simd::Simd, $($arg: $ty),*) $(-> $ret)? {
            #[cfg(target_arch = "x86_64")]
            #[target_feature(enable = "avx2,fma")]
            fn avx2 $(<$($g $(: $bound)?),*>)? ($($arg: $ty),*) $(-> $ret)? {
                $vector
            }
            #[cfg(target_arch = "x86_64")]
            #[target_feature(enable = "avx512f,avx2,fma")]
            fn avx512 $(<$($g $(: $bound)?),*>)? ($($arg: $ty),*) $(-> $ret)? {
                $crate::simd::multiversion!(@first $($avx512,)? $vector)
            }
            match simd.path() {
                $crate::simd::Path::Scalar => $scalar,
                $crate::simd::Path::Baseline => $vector,
                // SAFETY: a `Simd` with this path exists only if the CPU has AVX2 and FMA, checked
                // by `crate::simd` before constructing it (`supported`).
                #[cfg(target_arch = "x86_64")]
                $crate::simd::Path::Avx2 => unsafe { avx2 $(::<$($g),*>)? ($($arg),*) },
                // SAFETY: as above, for AVX-512F, AVX2 and FMA.
                #[cfg(target_arch = "x86_64")]
                $crate::simd::Path::Avx512 => unsafe { avx512 $(::<$($g),*>)? ($($arg),*) },
            }
        }
    };
    (@first $e:expr, $($rest:expr),*) => { $e };
    (@first $e:expr) => { $e };
}
pub(crate) use multiversion;

#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Level {
    Scalar,
    Baseline,
    #[cfg(target_arch = "x86_64")]
    Avx2,
    #[cfg(target_arch = "x86_64")]
    Avx512,
}

/// A compiled level this CPU supports. The only constructors check the CPU, so holding a
/// `Simd` proves its features are present (the dispatching `unsafe` calls rely on that).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub struct Simd(Level);

/// What a dispatching function branches on (the variant proves the CPU features, see [`Simd`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Path {
    Scalar,
    Baseline,
    #[cfg(target_arch = "x86_64")]
    Avx2,
    #[cfg(target_arch = "x86_64")]
    Avx512,
}

fn supported(l: Level) -> bool {
    match l {
        Level::Scalar | Level::Baseline => true,
        #[cfg(target_arch = "x86_64")]
        Level::Avx2 => std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma"),
        #[cfg(target_arch = "x86_64")]
        Level::Avx512 => {
            std::arch::is_x86_feature_detected!("avx512f")
                && std::arch::is_x86_feature_detected!("avx2")
                && std::arch::is_x86_feature_detected!("fma")
        }
    }
}

const ALL: &[Level] = &[
    Level::Scalar,
    Level::Baseline,
    #[cfg(target_arch = "x86_64")]
    Level::Avx2,
    #[cfg(target_arch = "x86_64")]
    Level::Avx512,
];

impl Simd {
    /// The portable one-element-at-a-time level (every CPU).
    pub const SCALAR: Simd = Simd(Level::Scalar);

    /// The level to use: the one `RESBENCH_SIMD` names if it is set, else [`Simd::best`]. The
    /// variable is read once per process; an unknown name or a level this CPU lacks is an error
    /// (every call returns it), never a silent fallback.
    pub fn chosen() -> Result<Simd> {
        static CHOSEN: OnceLock<std::result::Result<Simd, (String, String)>> = OnceLock::new();
        let r = CHOSEN.get_or_init(|| match std::env::var(ENV) {
            Ok(v) if !v.trim().is_empty() => Simd::request(v.trim()).map_err(|e| match e {
                Error::Param { value, expected, .. } => (value, expected),
                other => (v.clone(), other.to_string()),
            }),
            _ => Ok(Simd::best()),
        });
        r.clone().map_err(|(value, expected)| Error::param(ENV, value, &expected))
    }

    /// The widest level this CPU runs.
    pub fn best() -> Simd {
        Simd(*ALL.iter().rev().find(|l| supported(**l)).expect("scalar is always supported"))
    }

    /// Every level this CPU runs, narrowest first.
    pub fn available() -> Vec<Simd> {
        ALL.iter().filter(|l| supported(**l)).map(|l| Simd(*l)).collect()
    }

    /// The level named `name` (`scalar`, `sse2`/`baseline`, `avx2`, `avx512`), if this CPU runs it.
    pub fn request(name: &str) -> Result<Simd> {
        let known = "scalar, sse2 (or baseline), avx2, avx512";
        let level = match name.to_ascii_lowercase().as_str() {
            "scalar" => Some(Level::Scalar),
            "sse2" | "baseline" => Some(Level::Baseline),
            #[cfg(target_arch = "x86_64")]
            "avx2" => Some(Level::Avx2),
            #[cfg(target_arch = "x86_64")]
            "avx512" => Some(Level::Avx512),
            #[cfg(not(target_arch = "x86_64"))]
            "avx2" | "avx512" => None,
            _ => return Err(Error::param(ENV, name, known)),
        };
        match level {
            Some(l) if supported(l) => Ok(Simd(l)),
            _ => {
                let have: Vec<&str> = Simd::available().iter().map(|s| s.name()).collect();
                Err(Error::param(ENV, name, &format!("a level this CPU runs: {}", have.join(", "))))
            }
        }
    }

    /// The level's name as `RESBENCH_SIMD` takes it.
    pub fn name(self) -> &'static str {
        match self.0 {
            Level::Scalar => "scalar",
            #[cfg(target_arch = "x86_64")]
            Level::Baseline => "sse2",
            #[cfg(not(target_arch = "x86_64"))]
            Level::Baseline => "baseline",
            #[cfg(target_arch = "x86_64")]
            Level::Avx2 => "avx2",
            #[cfg(target_arch = "x86_64")]
            Level::Avx512 => "avx512",
        }
    }

    /// For the dispatching functions of this crate.
    #[inline(always)]
    pub(crate) fn path(self) -> Path {
        match self.0 {
            Level::Scalar => Path::Scalar,
            Level::Baseline => Path::Baseline,
            #[cfg(target_arch = "x86_64")]
            Level::Avx2 => Path::Avx2,
            #[cfg(target_arch = "x86_64")]
            Level::Avx512 => Path::Avx512,
        }
    }
}

impl std::fmt::Display for Simd {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_unknown_or_missing_levels_are_errors() {
        for s in Simd::available() {
            assert_eq!(Simd::request(s.name()).unwrap(), s);
        }
        assert_eq!(Simd::available()[0], Simd::SCALAR);
        assert_eq!(*Simd::available().last().unwrap(), Simd::best());
        let e = Simd::request("neon9").unwrap_err().to_string();
        assert!(e.contains(ENV) && e.contains("avx512"), "{e}");
        // A level the CPU lacks is refused by name (on a CPU that has everything, nothing to test).
        for name in ["avx2", "avx512"] {
            let have = Simd::available().iter().any(|s| s.name() == name);
            assert_eq!(Simd::request(name).is_ok(), have, "{name}");
        }
        #[cfg(target_arch = "x86_64")]
        {
            let cpu = std::arch::is_x86_feature_detected!("avx512f") && std::arch::is_x86_feature_detected!("fma");
            assert_eq!(Simd::available().iter().any(|s| s.name() == "avx512"), cpu);
        }
    }
    #[test]
    fn every_target_feature_set_in_the_crate_is_one_of_the_two_levels() {
        // One feature set per level: each `#[target_feature(enable = …)]` in src/ names exactly
        // AVX2_FEATURES or AVX512_FEATURES (the macro's two, and the ESN's gather kernel).
        fn walk(dir: &std::path::Path, out: &mut Vec<(std::path::PathBuf, String)>) {
            for e in std::fs::read_dir(dir).unwrap() {
                let p = e.unwrap().path();
                if p.is_dir() {
                    walk(&p, out);
                } else if p.extension().is_some_and(|x| x == "rs") {
                    // attribute lines only (not the documentation that quotes them)
                    for line in std::fs::read_to_string(&p).unwrap().lines() {
                        if let Some(rest) = line.trim().strip_prefix("#[target_feature(enable = \"") {
                            out.push((p.clone(), rest[..rest.find('"').unwrap()].to_string()));
                        }
                    }
                }
            }
        }
        let mut found = vec![];
        walk(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src"), &mut found);
        assert!(found.len() >= 3, "{found:?}");
        for (file, features) in &found {
            assert!([AVX2_FEATURES, AVX512_FEATURES].contains(&features.as_str()), "{}: `{features}`", file.display());
        }
    }
}
