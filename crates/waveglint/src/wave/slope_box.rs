//! The directional test of the pruning (paper §5; docs/physics.md,
//! "Pruning"): a kernel of slope H' adds more than `e^{−CUT_SIGMAS²/2}` of
//! its peak only where `|ψ̄ + ξ3 H'| ≤ CUT_SIGMAS·λ/(2πσ_k)` (its `grow`),
//! so a node whose slope box `b` = [min H'x, max H'x, min H'y, max H'y]
//! keeps ψ̄ farther than `grow` from `−ξ3·b` along either axis holds no
//! kernel that counts. The test is per axis, hence conservative.

use super::query::TermConstants;

/// Whether ψ̄ lies within `grow` of `−ξ3·b` along both axes.
#[inline]
#[must_use]
pub(crate) fn direction_meets_box(t: &TermConstants, b: [f32; 4], grow: f64) -> bool {
    // `box_excess(t, b) <= grow`, term by term and without branches: a third
    // of the instructions (no NaN-aware max).
    let [a, b, c, d] = box_gaps(t, b);
    (a <= grow) & (b <= grow) & (c <= grow) & (d <= grow)
}

/// How far ψ̄ lies outside the box `−ξ3·b` along the farther axis (≤ 0
/// inside), for ξ3 > 0: [`direction_meets_box`] for every `grow` at once.
#[inline]
#[must_use]
pub(crate) fn box_excess(t: &TermConstants, b: [f32; 4]) -> f64 {
    let [a, b, c, d] = box_gaps(t, b);
    a.max(b).max(c).max(d)
}

/// How far ψ̄ lies outside each of the four sides of the box `−ξ3·b`
/// (≤ 0 on the inner side): `ξ3·b` rounded once, then `±(ξ3·b) ± ψ̄`.
/// The AVX-512 block row (`pruned/block_row_avx512.rs`) makes the same
/// roundings in f64 lanes.
#[inline(always)]
#[must_use]
pub(crate) fn box_gaps(t: &TermConstants, b: [f32; 4]) -> [f64; 4] {
    let (x3, p) = (t.xi3, t.psi);
    let b = b.map(|v| x3 * v as f64);
    [-b[1] - p[0], p[0] + b[0], -b[3] - p[1], p[1] + b[2]]
}
