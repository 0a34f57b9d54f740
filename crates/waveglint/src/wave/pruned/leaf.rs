//! The untabled leaves: each texel's term computed from its height and
//! slope (and Hessian, for curvature kernels), for one wavelength or several (oracle: `wave/brute.rs`, the same
//! terms in f64; `tests/fast_path.rs`).

use super::curved::{self, CurvedInputs};
use super::progression::{RowPairs, StepStart};
use super::{Lanes, LeafConstants, MAX_LANES};
use crate::heightfield::slopes::{RowStencil, StencilRows};
use crate::heightfield::Heightfield;
use crate::memory::prefetch_line;
use crate::simd::lanes;
use crate::wave::hierarchy::BLOCK;

/// One row of a leaf block as the leaf loops read it: heights, central
/// difference slopes and a validity mask (zero past the heightfield's
/// edge), `BLOCK` lanes.
struct RowInputs {
    h: [f32; BLOCK],
    sx: [f32; BLOCK],
    sy: [f32; BLOCK],
    valid: [f32; BLOCK],
    /// The Hessians `[H''xx, H''yy, H''xy]`, read only for curvature kernels.
    m: [[f32; BLOCK]; 3],
}

impl RowInputs {
    /// Row `row`, columns `c0..c1`, with periodic neighbours; the Hessians
    /// too if `CURVED`.
    #[inline(always)]
    fn read<const CURVED: bool>(hf: &Heightfield, row: usize, [c0, c1]: [usize; 2]) -> Self {
        let s = RowStencil::new(hf, row);
        let w = hf.width();
        let mut x = Self {
            h: [0.0; BLOCK],
            sx: [0.0; BLOCK],
            sy: [0.0; BLOCK],
            valid: [0.0; BLOCK],
            m: [[0.0; BLOCK]; 3],
        };
        // A full-width block away from the left and right edges needs no wrap-around.
        if c1 - c0 == BLOCK && c0 > 0 && c1 < w {
            [x.h, x.sx, x.sy] = s.interior::<BLOCK>(c0);
            x.valid = [1.0; BLOCK];
            if CURVED {
                x.m = s.interior_hessian::<BLOCK>(c0);
            }
        } else {
            for (i, col) in (c0..c1).enumerate() {
                x.h[i] = s.row[col];
                [x.sx[i], x.sy[i]] = s.slope(col);
                x.valid[i] = 1.0;
                if CURVED {
                    [x.m[0][i], x.m[1][i], x.m[2][i]] = s.hessian(col);
                }
            }
        }
        x
    }
}

/// The wavelength-independent parts of a row's (or rows') terms, per lane:
/// the exponents of the position weight and of the directional Gaussian
/// (before its per-wavelength factor), the path length and the weight
/// (ξ2 inside the disc, else 0).
pub(super) struct TermInputs<const W: usize> {
    pub e_pos: [f32; W],
    pub e_dir: [f32; W],
    pub path: [f32; W],
    pub weight: [f32; W],
}

impl<const W: usize> TermInputs<W> {
    /// The parts of the texels with heights `h`, slopes `sx`, `sy`, mask
    /// `valid` and offsets from x_c `(dx0 + (i % BLOCK) l, dy_i)`; counts
    /// the texels inside the disc into `count`.
    #[inline(always)]
    fn new(
        c: &LeafConstants,
        [h, sx, sy, valid, dy]: [&[f32; W]; 5],
        (dx0, lf): (f32, f32),
        r2: f32,
        count: &mut [f32; W],
    ) -> Self {
        let [px, py, _] = c.psi;
        let mut t = Self {
            e_pos: [0.0; W],
            e_dir: [0.0; W],
            path: [0.0; W],
            weight: [0.0; W],
        };
        for i in 0..W {
            let dx = dx0 + (i % BLOCK) as f32 * lf;
            let d2 = dx * dx + dy[i] * dy[i];
            let inside = if d2 <= r2 { valid[i] } else { 0.0 };
            count[i] += inside;
            let ex = px + c.xi3 * sx[i];
            let ey = py + c.xi3 * sy[i];
            t.e_pos[i] = -d2 * c.k_pos;
            t.e_dir[i] = -(ex * ex + ey * ey);
            t.path[i] = -(c.xi3 * h[i] + px * dx + py * dy[i]);
            t.weight[i] = inside * (c.xi2[0] - c.xi2[1] * sx[i] - c.xi2[2] * sy[i]);
        }
        t
    }
}

/// What the rows of a leaf block's columns `c0..c1` share against the
/// disc of radius `r` around x_c: the texel size, x_c's y, r², the first
/// column's x offset from x_c and the nearest column's, which alone decides
/// whether a row has a texel centre in the disc (`nearest2`).
struct Span {
    l: f64,
    lf: f32,
    y: f64,
    r2: f32,
    dx0: f32,
    nearest: f32,
}

impl Span {
    #[inline(always)]
    fn new(hf: &Heightfield, [c0, c1]: [usize; 2], center: [f64; 2], r: f64) -> Self {
        let l = hf.texel();
        let lf = l as f32;
        let dx0 = ((c0 as f64 + 0.5) * l - center[0]) as f32;
        Self {
            l,
            lf,
            y: center[1],
            r2: (r * r) as f32,
            dx0,
            nearest: dx0.max(0.0).min(dx0 + (c1 - c0 - 1) as f32 * lf),
        }
    }

    /// Row `row`'s offset from x_c along y.
    #[inline(always)]
    fn dy(&self, row: usize) -> f32 {
        ((row as f64 + 0.5) * self.l - self.y) as f32
    }

    /// The squared distance from x_c of the nearest texel centre of a row
    /// `dy` from x_c: the row meets the disc where it is at most r².
    #[inline(always)]
    fn nearest2(&self, dy: f32) -> f32 {
        self.nearest * self.nearest + dy * dy
    }
}

/// Adds the linear kernels' terms of one leaf block's texels within `r` of
/// `center` to the lane accumulators of each wavelength in `active`; returns
/// how many texels it evaluated. Rows go eight texels at a time: the
/// wavelength-independent parts (position weight, slope offset, path length,
/// ξ2) once, then the exponential and the phasor per wavelength (or, for
/// wavenumbers in progression, by [`steps`]' recurrences), all in
/// fixed-width arrays that the compiler vectorises. Rows whose texels all
/// miss the disc are skipped.
///
/// [`steps`]: super::progression::steps
#[inline(always)]
pub(super) fn leaf(
    hf: &Heightfield,
    [c0, c1, r0, r1]: [usize; 4],
    center: [f64; 2],
    r: f64,
    c: &LeafConstants,
    (active, active_steps): (&[usize], u64),
    lanes: &mut [Lanes],
) -> u64 {
    let span = Span::new(hf, [c0, c1], center, r);
    let mut count = [0f32; BLOCK];
    let mut pairs = RowPairs::<BLOCK>::default();
    for row in r0..r1 {
        let dy = span.dy(row);
        // Skip rows whose nearest texel centre misses the disc.
        if span.nearest2(dy) > span.r2 {
            continue;
        }
        let x = RowInputs::read::<false>(hf, row, [c0, c1]);
        let dy = [dy; BLOCK];
        let inputs = [&x.h, &x.sx, &x.sy, &x.valid, &dy];
        let t = TermInputs::new(c, inputs, (span.dx0, span.lf), span.r2, &mut count);
        if let Some(p) = &c.progression {
            let st = StepStart::from_paths(p, c, &t);
            pairs.push(p, active_steps, st, lanes);
            continue;
        }
        plain_terms(c, active, &t, lanes);
    }
    if let Some(p) = &c.progression {
        pairs.finish(p, active_steps, lanes);
    }
    lanes::lane_sum(&count) as u64
}

/// [`leaf`] with rows two at a time, in `2·BLOCK` lanes, for wavenumbers in
/// progression under AVX-512 (the recurrences' chains then fill a register
/// each) and, `CURVED`, for curvature kernels at every level (their terms,
/// `curved.rs`, have long chains of square roots and divisions that a
/// second row's independent work hides). Pairs whose rows both miss the
/// disc are skipped.
#[inline(always)]
pub(super) fn leaf_pairs<const CURVED: bool>(
    hf: &Heightfield,
    [c0, c1, r0, r1]: [usize; 4],
    center: [f64; 2],
    r: f64,
    c: &LeafConstants,
    (active, active_steps): (&[usize], u64),
    lanes: &mut [Lanes],
) -> u64 {
    let span = Span::new(hf, [c0, c1], center, r);
    let mut count = [0f32; MAX_LANES];
    let mut pairs = RowPairs::<MAX_LANES>::default();
    for pair in 0..(r1 - r0).div_ceil(2) {
        let first = r0 + 2 * pair;
        let inside = |row: usize, dy: f32| row < r1 && span.nearest2(dy) <= span.r2;
        let dys = [span.dy(first), span.dy(first + 1)];
        let (in_a, in_b) = (inside(first, dys[0]), inside(first + 1, dys[1]));
        if !(in_a || in_b) {
            continue;
        }
        // Both rows read, branch-free (the second repeats the first past the
        // block); a row past the block or missing the disc gets invalid lanes.
        let second = if first + 1 < r1 { first + 1 } else { first };
        let keep = [in_a, in_b].map(|inside| if inside { 1.0 } else { 0.0 });
        let dy = std::array::from_fn(|i| dys[i / BLOCK]);
        // Away from the left and right edges each quantity's lanes come
        // straight from the two rows: two rows' `RowInputs` joined went
        // through memory, and curvature queries took 1.1× as long on AVX2
        // (BENCHMARKS.md, "Curvature leaves read their two rows' lanes").
        // The gain was lost when both reads fed one set of lanes, or when
        // the stencils came from an array's `map`: each read adds its own
        // terms, and the stencils are built one by one.
        if c1 - c0 == BLOCK && c0 > 0 && c1 < hf.width() {
            let s = StencilRows([RowStencil::new(hf, first), RowStencil::new(hf, second)]);
            let [h, sx, sy] = s.interior::<MAX_LANES>(c0);
            let m = if CURVED {
                s.interior_hessian::<MAX_LANES>(c0)
            } else {
                [[0.0; MAX_LANES]; 3]
            };
            let valid = std::array::from_fn(|i| keep[i / BLOCK]);
            let inputs = [&h, &sx, &sy, &valid, &dy];
            let into = (&mut pairs, &mut count, &mut *lanes);
            pair_terms::<CURVED>(c, &span, inputs, &m, (active, active_steps), into);
            continue;
        }
        let (a, b) = (
            RowInputs::read::<CURVED>(hf, first, [c0, c1]),
            RowInputs::read::<CURVED>(hf, second, [c0, c1]),
        );
        let valid = join(&a.valid.map(|v| v * keep[0]), &b.valid.map(|v| v * keep[1]));
        let (h, sx, sy) = (join(&a.h, &b.h), join(&a.sx, &b.sx), join(&a.sy, &b.sy));
        let m = std::array::from_fn(|e| join(&a.m[e], &b.m[e]));
        let inputs = [&h, &sx, &sy, &valid, &dy];
        let into = (&mut pairs, &mut count, &mut *lanes);
        pair_terms::<CURVED>(c, &span, inputs, &m, (active, active_steps), into);
    }
    if let Some(p) = &c.progression {
        pairs.finish(p, active_steps, lanes);
    }
    lanes::lane_sum(&count) as u64
}

/// Adds the terms of a pair of rows of [`leaf_pairs`] with heights, slopes,
/// validity and offsets from x_c along y (`inputs`, as [`TermInputs::new`]
/// takes them) and Hessians `m` (read only if `CURVED`) to the recurrences'
/// row pairs, the disc's texel count and the lane accumulators (`into`).
#[inline(always)]
fn pair_terms<const CURVED: bool>(
    c: &LeafConstants,
    span: &Span,
    inputs: [&[f32; MAX_LANES]; 5],
    m: &[[f32; MAX_LANES]; 3],
    (active, active_steps): (&[usize], u64),
    (pairs, count, lanes): (
        &mut RowPairs<MAX_LANES>,
        &mut [f32; MAX_LANES],
        &mut [Lanes],
    ),
) {
    let t = TermInputs::new(c, inputs, (span.dx0, span.lf), span.r2, count);
    // The three kinds of term as in `leaf`: one helper for both loops
    // made `leaf`'s linear single-wavelength queries 5–7% slower
    // (BENCHMARKS.md, "Preparation skipped …").
    if CURVED {
        let k = CurvedInputs::new(c, [inputs[1], inputs[2]], m);
        curved::add_terms(c, active, &t, &k, lanes);
    } else if let Some(p) = &c.progression {
        let st = StepStart::from_paths(p, c, &t);
        pairs.push(p, active_steps, st, lanes);
    } else {
        plain_terms(c, active, &t, lanes);
    }
}

/// Adds the linear kernels' terms of a group of rows to the lane
/// accumulators of each wavelength in `active`: per wavelength, the
/// exponential and the phasor.
#[inline(always)]
fn plain_terms<const W: usize>(
    c: &LeafConstants,
    active: &[usize],
    t: &TermInputs<W>,
    lanes: &mut [Lanes],
) {
    for &j in active {
        let (inv_lambda, dir_factor) = (c.inv_lambda[j], c.dir_factor[j]);
        let [re, im] = &mut lanes[j];
        for i in 0..W {
            let amp = t.weight[i] * lanes::exp(dir_factor.mul_add(t.e_dir[i], t.e_pos[i]));
            let (s, co) = lanes::sin_cos_turns(t.path[i] * inv_lambda);
            re[i] = amp.mul_add(co, re[i]);
            im[i] = amp.mul_add(s, im[i]);
        }
    }
}

/// The lanes of `x` then those of `y`, joined in registers: halves stored
/// apart and loaded whole would stall the store forwarding.
#[inline(always)]
fn join(x: &[f32; BLOCK], y: &[f32; BLOCK]) -> [f32; MAX_LANES] {
    let mut out = [0f32; MAX_LANES];
    out[..BLOCK].copy_from_slice(x);
    out[BLOCK..].copy_from_slice(y);
    out
}

/// Asks the cache for the heightfield rows a leaf block's texels and their
/// central differences read, ahead of [`leaf`]: a query's rows are a
/// heightfield row apart each, so they miss the cache wherever x_c falls.
#[inline(always)]
pub(super) fn prefetch_rows(hf: &Heightfield, [c0, c1, r0, r1]: [usize; 4]) {
    let (w, h) = (hf.width(), hf.height());
    let base = hf.data().as_ptr();
    let (first, last) = (c0.saturating_sub(1), (c1 + 1).min(w) - 1);
    let (above, below) = (if r0 == 0 { h - 1 } else { r0 - 1 }, r1 % h);
    // A plain function: iterator chains here did not compile to a loop.
    #[inline(always)]
    fn fetch(base: *const f32, at: [usize; 2]) {
        for i in at {
            prefetch_line(base.wrapping_add(i).cast());
        }
    }
    let row = |row: usize| [row * w + first, row * w + last];
    fetch(base, row(above));
    for r in r0..r1 {
        fetch(base, row(r));
    }
    fetch(base, row(below));
}
