//! Lobes on a regular grid of ω_o as one complex matrix product, for the
//! models whose reflection function is the same for every pair of directions
//! (OHS, R-OHS: ξ2 = 1, ξ3 = 2).
//!
//! Each term (docs/physics.md, "The Gabor term"; paper eqs. 7–17), with
//! `d = m_k − x_c` and `D = 2π²σ_k²/λ²`,
//!
//! `T_k = w_k e^{−i2πξ3H_k/λ} · e^{−D(ψ̄x + ξ3H'x)²} e^{−i2πψ̄x dx/λ} · e^{−D(ψ̄y + ξ3H'y)²} e^{−i2πψ̄y dy/λ}`,
//!
//! is a constant of the kernel times a factor of ψ̄x alone and one of ψ̄y
//! alone. A lobe's columns share ψ̄x and its rows ψ̄y, so its fields are
//! `S[row][col] = Σ_k Y[row][k] X[k][col]` over the K kernels of the 3σ_c
//! disc: N² K complex multiply-adds from registers, where evaluating each
//! pixel costs N² K exponentials and sine/cosine pairs (fewer after
//! pruning). The terms are those of the brute-force evaluator, every kernel
//! of the disc and no pruning; factors in f32, sums in f32 over blocks of
//! [`SUM_BLOCK`] kernels and in f64 across blocks. Oracle: brute force pixel
//! by pixel (`tests/fast_path.rs`, `grids_equal_the_brute_force_evaluator`).

use num_complex::Complex64;
use rayon::prelude::*;
use std::f64::consts::TAU;
use std::ops::Range;

use super::query::{Query, TermConstants, WaveSettings};
use crate::disc::for_each_in_disc;
use crate::heightfield::Heightfield;
use crate::optics::Direction;
use crate::simd::{self, lanes, Avx512, Kernel, Level, Simd};

/// Kernels summed in f32 before the partial sums join the f64 totals.
const SUM_BLOCK: usize = 256;

/// Columns whose factors are held at once (8 bytes a kernel each), so that
/// memory stays bounded for large lobes; a multiple of every level's 2C.
const COLUMN_CHUNK: usize = 512;

/// A query's lobe: the shared x_c, ω_i and λ, and the pixels' ω_o.
pub(crate) struct GridQuery<'a> {
    pub center: [f64; 2],
    pub incident: Direction,
    pub wavelength: f64,
    /// ω_o.x of each column.
    pub xs: &'a [f64],
    /// ω_o.y of each row.
    pub ys: &'a [f64],
}

/// f_r in 1/sr at every pixel, `[row · xs.len() + col]`, 0 outside the unit
/// disc. `settings.model` must not depend on the directions.
pub(crate) fn eval(hf: &Heightfield, settings: &WaveSettings, q: &GridQuery) -> Vec<f64> {
    debug_assert!(!settings.model.depends_on_directions());
    // The constants that do not depend on ω_o (ξ1 does, per pixel below).
    let query = Query {
        center: q.center,
        incident: q.incident,
        outgoing: q.incident,
        wavelength: q.wavelength,
    };
    let t = TermConstants::new(&query, settings, hf.texel());
    let disc = Disc::gather(hf, &t, q.center);
    let axis = |w: &[f64], i: f64| w.iter().map(|&o| (o + i) as f32).collect::<Vec<_>>();
    let psi_x = axis(q.xs, q.incident.x);
    let psi_y = axis(q.ys, q.incident.y);
    // Only tiles with a pixel inside the unit disc.
    let nearest = |w: &[f64], r: Range<usize>| {
        w[r.start.min(w.len())..r.end.min(w.len())]
            .iter()
            .fold(f64::INFINITY, |m, v| m.min(v * v))
    };
    let wanted =
        |rows: Range<usize>, cols: Range<usize>| nearest(q.ys, rows) + nearest(q.xs, cols) < 1.0;
    // Tiles of 16 rows by 8 columns in AVX-512, else 8 by 4.
    let fields = match Simd::detect() {
        Simd::Avx512 => fields::<16, 8>(&disc, &psi_x, &psi_y, &wanted),
        Simd::Avx2 | Simd::Baseline => fields::<8, 4>(&disc, &psi_x, &psi_y, &wanted),
    };
    let n = q.xs.len();
    fields
        .iter()
        .enumerate()
        .map(
            |(p, &s2)| match Direction::in_disc(q.xs[p % n], q.ys[p / n]) {
                Some(wo) => settings.model.xi1(q.incident.z, wo.z, q.wavelength) * t.norm2 * s2,
                None => 0.0,
            },
        )
        .collect()
}

/// The kernels of the 3σ_c disc, in the forms the two factors need.
struct Disc {
    /// `D = 2π²σ_k²/λ²`.
    dir_factor: f32,
    /// `(m_k − x_c)/λ`, per axis.
    dx: Vec<f32>,
    dy: Vec<f32>,
    /// `ξ3 H'_k`, per axis.
    sx: Vec<f32>,
    sy: Vec<f32>,
    /// `w_k e^{−i2πξ3H_k/λ}`, the normalisation `l²/(√π σ_c)` left out.
    a_re: Vec<f32>,
    a_im: Vec<f32>,
}

impl Disc {
    fn gather(hf: &Heightfield, t: &TermConstants, center: [f64; 2]) -> Self {
        let mut d = Self {
            dir_factor: t.dir_factor as f32,
            dx: Vec::new(),
            dy: Vec::new(),
            sx: Vec::new(),
            sy: Vec::new(),
            a_re: Vec::new(),
            a_im: Vec::new(),
        };
        for_each_in_disc(hf, center, t.radius, |m, row, col| {
            let slope = hf.slope(row, col);
            let w = (-(m[0] * m[0] + m[1] * m[1]) * t.inv_two_sigma_c2).exp();
            // The height's phase in f64: ξ3 H/λ can be many cycles.
            let h = hf.at(row, col) as f64;
            let a = Complex64::from_polar(w, -TAU * t.xi3 * h * t.inv_lambda);
            d.dx.push((m[0] * t.inv_lambda) as f32);
            d.dy.push((m[1] * t.inv_lambda) as f32);
            d.sx.push((t.xi3 * slope[0]) as f32);
            d.sy.push((t.xi3 * slope[1]) as f32);
            d.a_re.push(a.re as f32);
            d.a_im.push(a.im as f32);
        });
        d
    }

    fn len(&self) -> usize {
        self.dx.len()
    }
}

/// One factor for a tile of L pixels along an axis, kernel by kernel.
struct Factor<const L: usize> {
    re: Vec<[f32; L]>,
    im: Vec<[f32; L]>,
}

/// `e^{−D(ψ + s_k)²} e^{−i2πψ d_k}` for each kernel k and each of the
/// tile's L values of ψ (one axis; `live` zeroes the padding), times
/// `a_k` where given.
#[inline(always)]
fn factor<const L: usize>(
    disc: &Disc,
    psi: &[f32; L],
    live: &[f32; L],
    d: &[f32],
    s: &[f32],
    scale: Option<(&[f32], &[f32])>,
) -> Factor<L> {
    let k = disc.len();
    let mut f = Factor {
        re: vec![[0.0; L]; k],
        im: vec![[0.0; L]; k],
    };
    for i in 0..k {
        let (re, im) = (&mut f.re[i], &mut f.im[i]);
        for j in 0..L {
            let e = psi[j] + s[i];
            let g = lanes::exp(-disc.dir_factor * e * e) * live[j];
            let (sin, cos) = lanes::sin_cos_turns(psi[j] * d[i]);
            re[j] = g * cos;
            im[j] = -g * sin;
        }
        if let Some((ar, ai)) = scale {
            let (ar, ai) = (ar[i], ai[i]);
            for j in 0..L {
                let (r, m) = (re[j], im[j]);
                re[j] = ar.mul_add(r, -ai * m);
                im[j] = ar.mul_add(m, ai * r);
            }
        }
    }
    f
}

/// The L values of an axis from `start`, padded, and which of them are real.
fn tile<const L: usize>(psi: &[f32], start: usize) -> ([f32; L], [f32; L]) {
    let mut p = [0.0; L];
    let mut live = [0.0; L];
    for (j, &v) in psi.iter().skip(start).take(L).enumerate() {
        p[j] = v;
        live[j] = 1.0;
    }
    (p, live)
}

/// The widest level an R-row tile runs: 16 rows fill an AVX-512 register,
/// 8 an AVX2 one.
fn level_for<const R: usize>() -> Simd {
    if R == 16 {
        Simd::Avx512
    } else {
        Simd::Avx2
    }
}

/// [`columns`] through the SIMD dispatch.
struct Columns<'a, const R: usize, const C: usize> {
    disc: &'a Disc,
    psi_x: &'a [f32],
    tile: usize,
}

impl<const R: usize, const C: usize> Kernel for Columns<'_, R, C> {
    type Output = [Factor<C>; 2];
    #[inline(always)]
    fn run(self, _: Level) -> [Factor<C>; 2] {
        columns::<R, C>(self.disc, self.psi_x, self.tile)
    }
}

/// [`rows`] through the SIMD dispatch.
struct Rows<'a, const R: usize> {
    disc: &'a Disc,
    psi_y: &'a [f32],
    tile: usize,
}

impl<const R: usize> Kernel for Rows<'_, R> {
    type Output = Factor<R>;
    #[inline(always)]
    fn run(self, _: Level) -> Factor<R> {
        rows::<R>(self.disc, self.psi_y, self.tile)
    }
}

/// [`product`] through the SIMD dispatch, the block sums in AVX-512
/// intrinsics for 16×8 tiles.
struct Product<'a, const R: usize, const C: usize> {
    rows: &'a Factor<R>,
    columns: &'a Factor<C>,
}

impl<const R: usize, const C: usize> Kernel for Product<'_, R, C> {
    type Output = ([[f64; R]; C], [[f64; R]; C]);
    #[inline(always)]
    fn run(self, level: Level) -> Self::Output {
        let avx512 = match level {
            Level::Avx512(token) if R == 16 && C == 8 => Some(token),
            _ => None,
        };
        product(self.rows, self.columns, avx512)
    }
}

/// `|S|²` for every pixel, `[row · columns + col]`, in tiles of R rows by
/// C columns: for each chunk of [`COLUMN_CHUNK`] columns their factors
/// first, then each band of R rows with its own factor, in parallel. Tiles
/// for which `wanted(rows, columns)` is false are left 0.
fn fields<const R: usize, const C: usize>(
    disc: &Disc,
    psi_x: &[f32],
    psi_y: &[f32],
    wanted: &(dyn Fn(Range<usize>, Range<usize>) -> bool + Sync),
) -> Vec<f64> {
    let n = psi_x.len();
    let level = level_for::<R>();
    let mut out = vec![0.0; n * psi_y.len()];
    for (j, psi_x) in psi_x.chunks(COLUMN_CHUNK).enumerate() {
        let mut columns: Vec<Factor<C>> = (0..psi_x.len().div_ceil(2 * C))
            .into_par_iter()
            .flat_map_iter(|tile| simd::dispatch(level, Columns::<R, C> { disc, psi_x, tile }))
            .collect();
        columns.truncate(psi_x.len().div_ceil(C));
        out.par_chunks_mut(R * n)
            .enumerate()
            .for_each(|(tile, band)| {
                let rows = simd::dispatch(level, Rows::<R> { disc, psi_y, tile });
                for (t_col, col) in columns.iter().enumerate() {
                    let first = j * COLUMN_CHUNK + t_col * C;
                    if !wanted(tile * R..(tile + 1) * R, first..first + C) {
                        continue;
                    }
                    let tiles = Product {
                        rows: &rows,
                        columns: col,
                    };
                    let (re, im) = simd::dispatch(level, tiles);
                    for (r, line) in band.chunks_mut(n).enumerate() {
                        for (c, v) in line.iter_mut().skip(first).take(C).enumerate() {
                            *v = re[c][r] * re[c][r] + im[c][r] * im[c][r];
                        }
                    }
                }
            });
    }
    out
}

/// The factors of the `t`-th pair of tiles of C columns, computed together
/// in L = 2C lanes (as wide as a row tile) and split.
#[inline(always)]
fn columns<const L: usize, const C: usize>(disc: &Disc, psi_x: &[f32], t: usize) -> [Factor<C>; 2] {
    debug_assert_eq!(L, 2 * C);
    let (p, live) = tile::<L>(psi_x, t * L);
    let f = factor(disc, &p, &live, &disc.dx, &disc.sx, None);
    let half = |h: usize| {
        let part = |v: &[[f32; L]]| -> Vec<[f32; C]> {
            v.iter()
                .map(|a| a[h * C..(h + 1) * C].try_into().expect("C lanes"))
                .collect()
        };
        Factor {
            re: part(&f.re),
            im: part(&f.im),
        }
    };
    [half(0), half(1)]
}

/// The factor of the `t`-th tile of R rows, with the kernels' constants.
#[inline(always)]
fn rows<const R: usize>(disc: &Disc, psi_y: &[f32], t: usize) -> Factor<R> {
    let (p, live) = tile::<R>(psi_y, t * R);
    factor(
        disc,
        &p,
        &live,
        &disc.dy,
        &disc.sy,
        Some((&disc.a_re, &disc.a_im)),
    )
}

/// `S[c][r] = Σ_k rows[k][r] · columns[k][c]`, complex, in f32 over blocks of
/// [`SUM_BLOCK`] kernels and in f64 across them; the blocks in AVX-512
/// intrinsics where `avx512` is given (16×8 tiles). The block sum is called
/// here, not passed in: a function or closure handed over is compiled
/// without the SIMD level's features (`simd/mod.rs`), its `mul_add`s as
/// calls to `fmaf`.
#[inline(always)]
fn product<const R: usize, const C: usize>(
    rows: &Factor<R>,
    columns: &Factor<C>,
    avx512: Option<Avx512>,
) -> ([[f64; R]; C], [[f64; R]; C]) {
    let mut tot_re = [[0.0; R]; C];
    let mut tot_im = [[0.0; R]; C];
    let blocks = rows
        .re
        .chunks(SUM_BLOCK)
        .zip(rows.im.chunks(SUM_BLOCK))
        .zip(
            columns
                .re
                .chunks(SUM_BLOCK)
                .zip(columns.im.chunks(SUM_BLOCK)),
        );
    for ((yr, yi), (xr, xi)) in blocks {
        let (sr, si) = match avx512 {
            #[cfg(target_arch = "x86_64")]
            Some(token) => {
                // SAFETY: the token proves this CPU runs AVX-512 (only
                // `simd::dispatch` makes one, after detecting it).
                unsafe { block_sum_avx512(token, yr, yi, xr, xi) }
            }
            _ => block_sum::<R, C>(yr, yi, xr, xi),
        };
        for c in 0..C {
            for l in 0..R {
                tot_re[c][l] += sr[c][l] as f64;
                tot_im[c][l] += si[c][l] as f64;
            }
        }
    }
    (tot_re, tot_im)
}

/// One block's `Σ_k y[k][r] x[k][c]` in f32, real and imaginary sums.
type BlockSums<const R: usize, const C: usize> = ([[f32; R]; C], [[f32; R]; C]);

/// One block's sums from the real and imaginary parts of the rows' (y) and
/// columns' (x) factors, in plain Rust for the compiler to vectorise.
#[inline(always)]
fn block_sum<const R: usize, const C: usize>(
    yr: &[[f32; R]],
    yi: &[[f32; R]],
    xr: &[[f32; C]],
    xi: &[[f32; C]],
) -> BlockSums<R, C> {
    let mut sr = [[0.0f32; R]; C];
    let mut si = [[0.0f32; R]; C];
    for (((yr, yi), xr), xi) in yr.iter().zip(yi).zip(xr).zip(xi) {
        for c in 0..C {
            for l in 0..R {
                sr[c][l] = xr[c].mul_add(yr[l], sr[c][l]);
                sr[c][l] = (-xi[c]).mul_add(yi[l], sr[c][l]);
                si[c][l] = xr[c].mul_add(yi[l], si[c][l]);
                si[c][l] = xi[c].mul_add(yr[l], si[c][l]);
            }
        }
    }
    (sr, si)
}

/// [`block_sum`] for a 16×8 tile (`R = 16`, `C = 8`) in AVX-512
/// intrinsics: the compiler kept the plain version's accumulators in memory.
/// (A product by three real multiplications instead of four gained 2–3%:
/// not kept.)
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma,avx512f,avx512vl,avx512dq,popcnt")]
fn block_sum_avx512<const R: usize, const C: usize>(
    _: Avx512,
    yr: &[[f32; R]],
    yi: &[[f32; R]],
    xr: &[[f32; C]],
    xi: &[[f32; C]],
) -> BlockSums<R, C> {
    use std::arch::x86_64::*;
    assert!(R == 16 && C == 8);
    let mut sr = [_mm512_setzero_ps(); 8];
    let mut si = [_mm512_setzero_ps(); 8];
    for (((yr, yi), xr), xi) in yr.iter().zip(yi).zip(xr).zip(xi) {
        // SAFETY: each array holds the 16 floats a load reads (R = 16).
        let (a, b) = unsafe { (_mm512_loadu_ps(yr.as_ptr()), _mm512_loadu_ps(yi.as_ptr())) };
        for c in 0..8 {
            let (u, v) = (_mm512_set1_ps(xr[c]), _mm512_set1_ps(xi[c]));
            sr[c] = _mm512_fmadd_ps(u, a, sr[c]);
            sr[c] = _mm512_fnmadd_ps(v, b, sr[c]);
            si[c] = _mm512_fmadd_ps(u, b, si[c]);
            si[c] = _mm512_fmadd_ps(v, a, si[c]);
        }
    }
    let mut out = ([[0.0; R]; C], [[0.0; R]; C]);
    for c in 0..8 {
        // SAFETY: as above: each row of `out` holds 16 floats.
        unsafe {
            _mm512_storeu_ps(out.0[c].as_mut_ptr(), sr[c]);
            _mm512_storeu_ps(out.1[c].as_mut_ptr(), si[c]);
        }
    }
    out
}
