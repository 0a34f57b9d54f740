//! Branch-free f32 math over fixed-width lanes, written so the compiler
//! vectorises the loops that call it (docs/architecture.md, "SIMD dispatch").
//!
//! Accuracy against `f32::exp` and `f32::sin_cos` is tested below: a few
//! units in the last place, far below what the Gabor approximation needs.
//! Polynomials use `mul_add`, one fused instruction where the caller is
//! compiled with FMA (the AVX2 and AVX-512 levels); elsewhere it stays exact
//! but slower.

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

/// 2^x for x ≤ 0 (inputs below [`EXP2_FLOOR`] give ~0), for callers that fold
/// log₂ e into their own constants: an integer power, set in the exponent
/// bits, times [`EXP2_FRACTION`] of the fraction in [−½, ½].
#[inline(always)]
#[must_use]
pub fn exp2(x: f32) -> f32 {
    let x = x.max(EXP2_FLOOR);
    let n = round(x);
    horner(x - n, EXP2_FRACTION) * pow2(n)
}

/// 2^x for x ≤ 0 as [`exp2`], with the fraction's Taylor series
/// [`EXP2_TAYLOR`] (one multiply-add more): exact at x = 0 and unbiased near
/// it. For the ratios that recurrences raise to powers: [`EXP2_FRACTION`]'s
/// error, 1·10⁻⁷ at 0 and of one sign near it, would compound with every
/// step.
#[inline(always)]
#[must_use]
pub fn exp2_taylor(x: f32) -> f32 {
    let x = x.max(EXP2_FLOOR);
    let n = round(x);
    horner(x - n, EXP2_TAYLOR) * pow2(n)
}

/// `(ln 2)^k / k!`, k = 0..=6: the Taylor series of 2^f, error below
/// 1.2·10⁻⁷ on |f| ≤ ½ and falling as f⁷ towards 0.
pub(crate) const EXP2_TAYLOR: [f32; 7] = [
    1.0,
    std::f32::consts::LN_2,
    0.240_226_5,
    0.055_504_11,
    0.009_618_129,
    0.001_333_355_8,
    0.000_154_035_3,
];

/// The least exponent of [`exp2`]: 2^−126 is the smallest normal f32, and
/// [`pow2`] needs the power in −126..=127.
pub(crate) const EXP2_FLOOR: f32 = -126.0;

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

/// `acc += a · b` for complex `a`, `b` as four fused multiply-adds, real
/// part first: the one complex multiply-accumulate of the lane loops.
#[inline(always)]
pub(crate) fn complex_mul_add([re, im]: [&mut f32; 2], [ar, ai]: [f32; 2], [br, bi]: [f32; 2]) {
    *re = ar.mul_add(br, *re);
    *re = (-ai).mul_add(bi, *re);
    *im = ar.mul_add(bi, *im);
    *im = ai.mul_add(br, *im);
}

/// `a · b` for complex `a`, `b`: a multiply and a fused multiply-add for
/// each part.
#[inline(always)]
#[must_use]
pub(crate) fn complex_mul([ar, ai]: [f32; 2], [br, bi]: [f32; 2]) -> [f32; 2] {
    [ar.mul_add(br, -(ai * bi)), ar.mul_add(bi, ai * br)]
}

/// The sum of `v`'s lanes by halving, which vectorises (an ordered sum is
/// a serial chain of adds).
#[inline(always)]
pub(crate) fn lane_sum<const N: usize>(v: &[f32; N]) -> f32 {
    let mut v = *v;
    let mut n = N;
    while n > 1 {
        n /= 2;
        for i in 0..n {
            v[i] += v[i + n];
        }
    }
    v[0]
}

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

    /// The Taylor 2^x is as accurate as the minimax one over the range, and
    /// for small arguments, where it serves, unbiased: its mean relative
    /// error over [−0.05, 0] is below 10⁻⁸, the minimax one's is 10⁻⁷.
    #[test]
    fn exp2_taylor_matches_std_and_is_unbiased_near_zero() {
        let (mut worst, mut bias_taylor, mut bias_minimax) = (0.0f64, 0.0f64, 0.0f64);
        let n = 200_000;
        for k in 0..n {
            let x = -126.0 * k as f32 / n as f32;
            let exact = (x as f64).exp2();
            worst = worst.max((exp2_taylor(x) as f64 - exact).abs() / exact);
            let x = -0.05 * k as f32 / n as f32;
            let exact = (x as f64).exp2();
            bias_taylor += (exp2_taylor(x) as f64 - exact) / exact / n as f64;
            bias_minimax += (exp2(x) as f64 - exact) / exact / n as f64;
        }
        assert!(worst < 3e-7, "worst relative error {worst:e}");
        assert_eq!(exp2_taylor(0.0), 1.0);
        assert!(bias_taylor.abs() < 1e-8, "mean error {bias_taylor:e}");
        assert!(bias_minimax.abs() > 5e-8, "mean error {bias_minimax:e}");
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

    /// The worst absolute error of [`sin_cos_turns`] against f64 over `n`
    /// points of [lo, hi] turns.
    fn worst_sin_cos_error(lo: f32, hi: f32, n: usize) -> f64 {
        let mut worst = 0.0f64;
        for k in 0..n {
            let t = lo + (hi - lo) * k as f32 / n as f32;
            let (s, c) = sin_cos_turns(t);
            let a = std::f64::consts::TAU * t as f64;
            worst = worst
                .max((s as f64 - a.sin()).abs())
                .max((c as f64 - a.cos()).abs());
        }
        worst
    }

    #[test]
    fn sin_cos_matches_std() {
        let worst = worst_sin_cos_error(-1000.0, 1000.0, 400_000);
        assert!(worst < 1e-4, "worst absolute error {worst:e}");
    }

    #[test]
    fn sin_cos_is_accurate_for_small_arguments() {
        let worst = worst_sin_cos_error(-2.0, 2.0, 100_000);
        assert!(worst < 5e-7, "worst absolute error {worst:e}");
    }

    #[test]
    fn lane_sum_adds_every_lane() {
        let v: [f32; 16] = std::array::from_fn(|i| (i * i) as f32);
        assert_eq!(lane_sum(&v), v.iter().sum::<f32>());
    }
}
