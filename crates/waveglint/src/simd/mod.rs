//! The vector instruction sets the hot loops are compiled for, picked once
//! at run time, and the f32 lane math they share (docs/architecture.md,
//! "SIMD dispatch").
//!
//! A hot loop is written once, as portable Rust over fixed-width arrays, in
//! a `Kernel`; `dispatch` runs it inside a function compiled for the
//! widest level this CPU runs, where the compiler vectorises it for that
//! level. Code that needs intrinsics takes the level's proof token
//! (`Avx512`), which only `dispatch` makes. The `unsafe` of entering code
//! compiled for features the caller was not is written here, once a level.

pub(crate) mod lanes;

use std::sync::OnceLock;

/// The vector instruction sets the hot loops are compiled for, one of which
/// is picked at run time; narrowest first, so that `min` caps a level.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Simd {
    /// The compiler's default vectors for the target.
    Baseline,
    /// AVX2 with FMA: 8 f32 lanes, one row of a leaf block.
    Avx2,
    /// AVX-512 (F, VL, DQ) with FMA and POPCNT: 16 f32 lanes, two rows of a
    /// leaf block.
    Avx512,
}

impl Simd {
    /// The widest level this CPU runs, or the one the environment variable
    /// `WAVEGLINT_SIMD` (`avx512`, `avx2`, `baseline`) caps it at, so that a
    /// benchmark can compare levels on one machine. Detected once.
    pub fn detect() -> Simd {
        static LEVEL: OnceLock<Simd> = OnceLock::new();
        *LEVEL.get_or_init(|| {
            let cap = match std::env::var("WAVEGLINT_SIMD").as_deref() {
                Ok("avx2") => Simd::Avx2,
                Ok("baseline") => Simd::Baseline,
                _ => Simd::Avx512,
            };
            Self::widest().min(cap)
        })
    }

    /// The widest level this CPU runs.
    fn widest() -> Simd {
        #[cfg(target_arch = "x86_64")]
        {
            use std::is_x86_feature_detected as has;
            if has!("avx2") && has!("fma") {
                let avx512 = has!("avx512f") && has!("avx512vl") && has!("avx512dq");
                return if avx512 && has!("popcnt") {
                    Simd::Avx512
                } else {
                    Simd::Avx2
                };
            }
        }
        Simd::Baseline
    }

    /// A line for reports: the instruction set and its lanes.
    #[must_use]
    pub fn describe(self) -> &'static str {
        match self {
            Simd::Avx512 => "AVX-512+FMA (16 f32 lanes)",
            Simd::Avx2 => "AVX2+FMA (8 f32 lanes)",
            Simd::Baseline => "baseline (compiler's default vectors)",
        }
    }
}

/// Proof that this CPU runs the features of [`Simd::Avx512`]: only
/// [`dispatch`] makes one, inside code compiled for them.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Avx512(());

/// The level a [`Kernel`] runs at, with its proof token where it has
/// intrinsics.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Level {
    Baseline,
    Avx2,
    Avx512(Avx512),
}

/// A hot loop compiled once per level. `run` must be `#[inline(always)]`,
/// and so must what it calls, so that its body is compiled inside the
/// level's function below. Closures handed to other threads (rayon) are
/// compiled on their own, without the level's features: dispatch inside them.
pub(crate) trait Kernel {
    type Output;
    fn run(self, level: Level) -> Self::Output;
}

/// Runs `kernel` compiled for the widest level this CPU runs
/// ([`Simd::detect`]), at most `cap`.
#[inline(always)]
pub(crate) fn dispatch<K: Kernel>(cap: Simd, kernel: K) -> K::Output {
    match Simd::detect().min(cap) {
        #[cfg(target_arch = "x86_64")]
        Simd::Avx512 => {
            // SAFETY: `Simd::detect` reports AVX-512 only where the CPU runs
            // AVX-512 F, VL and DQ, AVX2, FMA and POPCNT, and `min` only lowers it.
            unsafe { run_avx512(kernel) }
        }
        #[cfg(target_arch = "x86_64")]
        Simd::Avx2 => {
            // SAFETY: as above, for AVX2 and FMA.
            unsafe { run_avx2(kernel) }
        }
        _ => kernel.run(Level::Baseline),
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma,avx512f,avx512vl,avx512dq,popcnt")]
fn run_avx512<K: Kernel>(kernel: K) -> K::Output {
    kernel.run(Level::Avx512(Avx512(())))
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn run_avx2<K: Kernel>(kernel: K) -> K::Output {
    kernel.run(Level::Avx2)
}
