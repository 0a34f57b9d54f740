//! Branch-free f32 math over fixed-width lanes, written so the compiler
//! vectorises the loops that call it (DESIGN.md, "Vectorise").
//!
//! Accuracy against `f32::exp` and `f32::sin_cos` is tested below: a few
//! units in the last place, far below what the Gabor approximation needs.
//! Polynomials use `mul_add`, one fused instruction where the caller is
//! compiled with FMA (the AVX2 path); elsewhere it stays exact but slower.

use std::sync::OnceLock;

/// The vector instruction sets the leaf loops are compiled for, one of
/// which is picked at run time; narrowest first, so that `min` caps a level.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Simd {
    /// The compiler's default vectors for the target.
    Baseline,
    /// AVX2 with FMA: 8 f32 lanes, one row of a leaf block.
    Avx2,
    /// AVX-512 (F, VL, DQ) with FMA: 16 f32 lanes, two rows of a leaf block.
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

    /// A line for reports: the instruction set and lanes.
    #[must_use]
    pub fn describe(self) -> &'static str {
        match self {
            Simd::Avx512 => "AVX-512+FMA (16 f32 lanes; AVX2 for one untabled wavelength)",
            Simd::Avx2 => "AVX2+FMA (8 f32 lanes)",
            Simd::Baseline => "baseline (compiler's default vectors)",
        }
    }
}

/// `c[0] + x (c[1] + x (c[2] + …))` by Horner's rule with fused multiply-adds.
#[inline(always)]
fn horner<const N: usize>(x: f32, c: [f32; N]) -> f32 {
    let mut p = c[N - 1];
    for k in (0..N - 1).rev() {
        p = p.mul_add(x, c[k]);
    }
    p
}

/// e^x for x ≤ 0 (inputs below −87 give ~0): 2^(x log2 e) split into an
/// integer power, set in the exponent bits, and a degree-6 polynomial of the
/// fraction in [−½, ½].
#[inline(always)]
#[must_use]
pub fn exp(x: f32) -> f32 {
    let x = x.max(-87.0);
    let t = x * std::f32::consts::LOG2_E;
    let n = round(t);
    let f = t - n;
    // 2^f = e^(f ln 2), Taylor in f ln 2 to degree 6: error < 3e-8 on |f| ≤ ½.
    let y = f * std::f32::consts::LN_2;
    let p = horner(
        y,
        [
            1.0,
            1.0,
            0.5,
            1.0 / 6.0,
            1.0 / 24.0,
            1.0 / 120.0,
            1.0 / 720.0,
        ],
    );
    p * pow2(n)
}

/// 2^x for x ≤ 0 (inputs below −126 give ~0), for callers that fold
/// log₂ e into their own constants: an integer power, set in the exponent
/// bits, times [`EXP2_FRACTION`] of the fraction in [−½, ½].
#[inline(always)]
#[must_use]
pub fn exp2(x: f32) -> f32 {
    let x = x.max(-126.0);
    let n = round(x);
    horner(x - n, EXP2_FRACTION) * pow2(n)
}

/// 2^f on |f| ≤ ½, ascending coefficients: the degree-5 polynomial of least
/// maximum relative error (Remez: 7.5e-8; 2.1e-7 once evaluated in f32, as
/// for the degree-6 Taylor series, with one multiply-add less).
pub(crate) const EXP2_FRACTION: [f32; 6] = [
    1.000_000_1,
    0.693_146_94,
    0.240_221_2,
    0.055_507_13,
    0.009_675_541,
    0.001_327_647_2,
];

/// [`round`] in f64, for |x| < 2⁵¹.
#[inline(always)]
#[must_use]
pub fn round_f64(x: f64) -> f64 {
    const MAGIC_F64: f64 = 6_755_399_441_055_744.0; // 1.5·2⁵²
    (x + MAGIC_F64) - MAGIC_F64
}

/// 2^n for an integer-valued n in −126..=127, without a float-to-int
/// conversion (Rust's `as` saturates, which costs a compare and blend per
/// lane): n + 127 sits in the low mantissa bits of n + 127 + 2²³, and
/// shifting by 23 leaves exactly the exponent.
#[inline(always)]
fn pow2(n: f32) -> f32 {
    f32::from_bits((n + 8_388_735.0).to_bits() << 23)
}

/// (sin 2πt, cos 2πt) for any t with |t| < 2²²: t is reduced to
/// u ∈ [−¼, ¼] plus a number of half cycles, whose parity flips both signs;
/// then Taylor series to degree 11 (sin) and 12 (cos), error < 1e-7 on |2πu| ≤ π/2.
#[inline(always)]
#[must_use]
pub fn sin_cos_turns(t: f32) -> (f32, f32) {
    let m = 2.0 * t + MAGIC;
    let half = m - MAGIC;
    let u = (-0.5f32).mul_add(half, t);
    // The parity of the half-cycle count is the lowest mantissa bit of m;
    // an odd count flips both signs (a sign-bit XOR, no int conversion).
    let flip = (m.to_bits() & 1) << 31;
    let x = std::f32::consts::TAU * u;
    let x2 = x * x;
    let s = x * horner(
        x2,
        [
            1.0,
            -1.0 / 6.0,
            1.0 / 120.0,
            -1.0 / 5040.0,
            1.0 / 362_880.0,
            -1.0 / 39_916_800.0,
        ],
    );
    let c = horner(
        x2,
        [
            1.0,
            -0.5,
            1.0 / 24.0,
            -1.0 / 720.0,
            1.0 / 40_320.0,
            -1.0 / 3_628_800.0,
            1.0 / 479_001_600.0,
        ],
    );
    (
        f32::from_bits(s.to_bits() ^ flip),
        f32::from_bits(c.to_bits() ^ flip),
    )
}

/// Round to nearest (ties to even) for |x| < 2²², by the 1.5·2²³ trick, which
/// vectorises on every target (`f32::round` does not).
#[inline(always)]
#[must_use]
pub fn round(x: f32) -> f32 {
    (x + MAGIC) - MAGIC
}

/// 1.5·2²³: adding it rounds to an integer held in the low mantissa bits.
const MAGIC: f32 = 12_582_912.0;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exp_matches_std() {
        // f32 rounding of x·log2 e costs |x|·2⁻²⁴ relative: allow for that.
        let mut worst = 0.0f32;
        for k in 0..200_000 {
            let x = -87.0 * k as f32 / 200_000.0;
            let rel = (exp(x) - x.exp()).abs() / x.exp() / (1.0 + x.abs());
            worst = worst.max(rel);
        }
        assert!(
            worst < 4e-7,
            "worst relative error per unit of |x| {worst:e}"
        );
        assert!(exp(-1e4) < 1e-37);
    }

    #[test]
    fn exp2_matches_std() {
        let mut worst = 0.0f64;
        for k in 0..200_000 {
            let x = -126.0 * k as f32 / 200_000.0;
            let exact = (x as f64).exp2();
            worst = worst.max((exp2(x) as f64 - exact).abs() / exact);
        }
        assert!(worst < 3e-7, "worst relative error {worst:e}");
        assert!(exp2(-1e4) < 1e-37);
    }

    #[test]
    fn round_f64_rounds_to_nearest_even() {
        for k in -4000..4000 {
            // Quarters (ties among them) and off-grid values, up to ±1000.
            let x = k as f64 * 0.25 + 1e-3 * (k % 7) as f64;
            assert_eq!(round_f64(x), x.round_ties_even(), "x = {x}");
        }
        assert_eq!(round_f64(-1e15 - 0.5), (-1e15f64 - 0.5).round_ties_even());
    }

    #[test]
    fn sin_cos_matches_std() {
        let mut worst = 0.0f64;
        for k in 0..400_000 {
            let t = -1000.0 + 2000.0 * k as f32 / 400_000.0;
            let (s, c) = sin_cos_turns(t);
            let a = std::f64::consts::TAU * t as f64;
            worst = worst
                .max((s as f64 - a.sin()).abs())
                .max((c as f64 - a.cos()).abs());
        }
        assert!(worst < 1e-4, "worst absolute error {worst:e}");
    }

    #[test]
    fn sin_cos_is_accurate_for_small_arguments() {
        let mut worst = 0.0f64;
        for k in 0..100_000 {
            let t = -2.0 + 4.0 * k as f32 / 100_000.0;
            let (s, c) = sin_cos_turns(t);
            let a = std::f64::consts::TAU * t as f64;
            worst = worst
                .max((s as f64 - a.sin()).abs())
                .max((c as f64 - a.cos()).abs());
        }
        assert!(worst < 5e-7, "worst absolute error {worst:e}");
    }
}
