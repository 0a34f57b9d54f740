//! The Gaussian-only lobe of the Gabor kernels (paper §5, "Importance
//! sampling"), the renderer's BSDF for indirect light on wave surfaces.
//!
//! Dropping the cross terms of `|Σ_k T_k|²` leaves the incoherent sum
//! `Σ_k |T_k|²`, a mixture of Gaussians in ψ̄ (docs/kernel-lobe.md derives
//! it). [`KernelLobe`] is that mixture, normalised, cut at three standard
//! deviations in position and in direction, defined so that its sampler and
//! its density agree (to rounding, and the f32 exponentials' 10⁻⁷):
//!
//! - one kernel per texel `k = (r, c)` of the tiled plane, centre
//!   `m_k = ((c + ½)l, (r + ½)l)`, slope `H'_k` = [`Heightfield::slope`] of
//!   texel `(r mod H, c mod W)` (held as f32), `σ_k = l/2`;
//! - position weights `P_k = Px(c) Py(r)`: the Gaussian of standard deviation
//!   `σ_p = σ_c/√2` about x_c (`P_k ∝ w_k²`) integrated over the texel's part
//!   of the square `Q = {s : |s − x_c|_∞ ≤ 3σ_p}`, normalised over Q;
//! - given k, ψ̄ is Gaussian about `−ξ3 H'_k` with standard deviation
//!   `s_d = λ/(2√2 π σ_k)` in each axis, truncated to the disc
//!   `|ψ̄ + ξ3 H'_k| ≤ 3 s_d`; for curvature kernels
//!   ([`WaveSettings::kernel`]) with covariance
//!   `Σ_k = s_d² I + ½ σ_k² ξ3² H''_k²` instead (`|T_k|²` of the curvature
//!   term: curvature spreads a kernel's light as a curved mirror does),
//!   truncated to the ellipse `dᵀΣ_k⁻¹d ≤ 9`, H''_k = [`Heightfield::hessian`]
//!   as f32;
//! - `ξ3` is the model's at the mirror direction, `c_o = c_i`: 2 for OHS and
//!   R-OHS, `2c_i` for GHS, R-GHS and Kirchhoff (whose true ξ3 = c_i + c_o
//!   depends on ω_o; MIS or the weight absorbs the difference);
//! - `ω_o.xy = ψ̄ − ω_i.xy`; a ψ̄ with `|ω_o.xy| ≥ 1` lies below the horizon
//!   and its mass is lost, like absorbed light.
//!
//! The density `p(ψ̄) = Σ_k P_k T(ψ̄ + ξ3 H'_k)`, with
//! `T(d) = exp(−|d|²/2s_d²) / (2π s_d² (1 − e^{−9/2}))` for `|d| ≤ 3 s_d`
//! and 0 beyond (for curvature kernels `exp(−½dᵀΣ_k⁻¹d) / (2π √det Σ_k
//! (1 − e^{−9/2}))` within the ellipse), is per unit ψ̄ area, which is per unit projected solid angle
//! of ω_o (`dψ̄ = cos θ_o dω_o`). The lobe's BRDF is `f(ω_i, ω_o) = p(ψ̄)`
//! in 1/sr, its pdf per solid angle `p(ψ̄) cos θ_o`, and a sample's weight
//! `f cos θ_o / pdf` is exactly 1: the paper's "sampling weight of 1".
//!
//! [`KernelLobe::density`] skips whole 8×8 blocks of the tile whose slope box,
//! mapped by `−ξ3` and grown by `3 s_d` (for curvature kernels by
//! `3 √(s_d² + ½σ_k²ξ3²ρ²)`, ρ a bound on the block's Hessians' spectral
//! radius: the largest standard deviation of its ellipses), misses ψ̄; its oracle is
//! [`KernelLobe::density_brute`], every kernel of Q with slopes read afresh
//! from the heightfield. The pruning is exact: a skipped block's terms would
//! each have been 0 (the box test rounds as the terms' f64 |d|² do). Linear
//! kernels' exponentials are f32 ones (`simd::lanes::exp2`): the density is the
//! oracle's to a few 10⁻⁷ relative, curvature kernels' to rounding.

use std::cell::RefCell;
use std::f64::consts::{PI, SQRT_2, TAU};

use rayon::prelude::*;

use super::hierarchy::BLOCK;
use super::kernel::GaborKernel;
use super::kernel_subset::{lattice_point, Drawn, KernelSubset, MAX_DRAWN};
use super::query::{WaveSettings, CUT_SIGMAS};
use crate::error::{Error, Result};
use crate::heightfield::curvature::spectral_radius;
use crate::heightfield::slopes::RowStencil;
use crate::heightfield::{Heightfield, HeightfieldRef};
use crate::memory::prefetch_line;
use crate::optics::Direction;
use crate::simd::lanes::{self, round_f64};
use crate::simd::{self, Kernel, Level, Simd};

/// The most kernels [`KernelLobe`] takes along one side of Q (`6σ_p/l + 1`):
/// a larger σ_c is refused rather than allocated for on every call.
pub const MAX_KERNELS_PER_SIDE: usize = 4096;

/// The Gaussian-only lobe of one heightfield's Gabor kernels (see the module
/// documentation and docs/kernel-lobe.md for its definition).
///
/// ```
/// use waveglint::heightfield::Isotropic;
/// use waveglint::optics::Direction;
/// use waveglint::wave::{KernelLobe, WaveSettings};
/// let hf = Isotropic::default().generate(64, 64, 1.0, 1)?;
/// let lobe = KernelLobe::new(&hf, WaveSettings::default())?;
/// let wi = Direction::from_xy(0.3, 0.1)?;
/// let wo = lobe.sample([20.0, 30.0], wi, 0.5, [0.3, 0.6, 0.2, 0.9]).unwrap();
/// // BRDF f = p(ψ̄) in 1/sr, pdf per solid angle p(ψ̄) cos θ_o: weight 1.
/// let f = lobe.density([20.0, 30.0], wi, wo, 0.5);
/// assert!(f > 0.0);
/// assert!((f - lobe.density_brute([20.0, 30.0], wi, wo, 0.5)).abs() <= 1e-6 * f);
/// # Ok::<(), waveglint::Error>(())
/// ```
pub struct KernelLobe<'a> {
    hf: HeightfieldRef<'a>,
    settings: WaveSettings,
    /// `H'_k` of every texel ([`Heightfield::slope`] as f32) by 8×8 blocks
    /// of the tile, blocks row by row: a block row of Q is one stretch of
    /// memory, and a block is prefetched whole.
    blocks: Vec<SlopeBlock>,
    /// Per block, the box `[min H'x, max H'x, min H'y, max H'y]` of its slopes.
    boxes: Vec<[f64; 4]>,
    /// Blocks per row of the tile.
    blocks_across: usize,
    /// For curvature kernels, their Hessians by the same blocks.
    curvature: Option<Curvature>,
    /// `1 − e^{−9/2}`: the mass of a 2-D Gaussian within 3 standard deviations.
    disc_mass: f64,
}

impl<'a> KernelLobe<'a> {
    /// The lobe of `hf`'s kernels with `settings` (model and σ_c): tabulates
    /// every texel's slope (8 bytes a texel) and every block's slope box.
    /// Fails unless σ_c is a positive number with at most
    /// [`MAX_KERNELS_PER_SIDE`] kernels across Q.
    pub fn new(hf: impl Into<HeightfieldRef<'a>>, settings: WaveSettings) -> Result<Self> {
        settings.validate()?;
        let hf = hf.into();
        let side = 2.0 * CUT_SIGMAS * settings.coherence / SQRT_2 / hf.texel() + 1.0;
        if side > MAX_KERNELS_PER_SIDE as f64 {
            return Err(Error::invalid(format!(
                "coherence σ_c = {} µm spans {side:.0} kernels of {} µm across the lobe's square; at most {MAX_KERNELS_PER_SIDE} are supported",
                settings.coherence,
                hf.texel()
            )));
        }
        let (w, h) = (hf.width(), hf.height());
        let blocks_across = w.div_ceil(BLOCK);
        let mut blocks = vec![SlopeBlock::default(); blocks_across * h.div_ceil(BLOCK)];
        let boxes = blocks
            .par_iter_mut()
            .enumerate()
            .map(|(b, block)| {
                let (r0, c0) = ((b / blocks_across) * BLOCK, (b % blocks_across) * BLOCK);
                let mut bx = [
                    f64::INFINITY,
                    f64::NEG_INFINITY,
                    f64::INFINITY,
                    f64::NEG_INFINITY,
                ];
                for r in r0..(r0 + BLOCK).min(h) {
                    // [`kernel_slope`] from the rows' slices: no modulo per height.
                    let s = RowStencil::new(&hf, r);
                    for c in c0..(c0 + BLOCK).min(w) {
                        let [x, y] = s.slope_f64(c, hf.texel()).map(|v| v as f32);
                        (block.x[r - r0][c - c0], block.y[r - r0][c - c0]) = (x, y);
                        let (x, y) = (f64::from(x), f64::from(y));
                        bx = [bx[0].min(x), bx[1].max(x), bx[2].min(y), bx[3].max(y)];
                    }
                }
                bx
            })
            .collect();
        let curvature =
            (settings.kernel == GaborKernel::Curvature).then(|| Curvature::new(&hf, blocks_across));
        Ok(Self {
            hf,
            settings,
            blocks,
            boxes,
            blocks_across,
            curvature,
            disc_mass: -(-0.5 * CUT_SIGMAS * CUT_SIGMAS).exp_m1(),
        })
    }

    /// The surface.
    #[must_use]
    pub fn heightfield(&self) -> &Heightfield {
        &self.hf
    }

    /// The settings.
    #[must_use]
    pub fn settings(&self) -> &WaveSettings {
        &self.settings
    }

    /// ω_o drawn from the lobe at x_c = `center` (µm, anywhere in the plane)
    /// for ω_i = `incident` and λ = `wavelength` (µm), from four uniform
    /// numbers in [0, 1): `u[0]` picks the column and `u[1]` the row of the
    /// kernel by the discrete CDFs of Px and Py; `u[2]` the radius
    /// `|ψ̄ + ξ3 H'_k| = s_d √(−2 ln(1 − u₂(1 − e^{−9/2})))` (the truncated
    /// Rayleigh CDF inverted) and `u[3]` its angle `2π u₃`. Its density is
    /// [`KernelLobe::density`] per unit projected solid angle.
    ///
    /// `None` when ω_o falls below the horizon (`|ω_o.xy| ≥ 1`, mass lost),
    /// and for invalid input: a non-finite centre, λ not a positive number,
    /// ω_i not above the surface, a `u` outside [0, 1).
    #[must_use]
    pub fn sample(
        &self,
        center: [f64; 2],
        incident: Direction,
        wavelength: f64,
        u: [f64; 4],
    ) -> Option<Direction> {
        // One kernel drawn by (u₀, u₁), the lattice's only point, then its
        // Gaussian by (u₂, u₃).
        self.draw(center, incident, wavelength, 1, [u[0], u[1]])?
            .sample([0.0, u[2], u[3]])
    }

    /// `m` kernels (1 to [`MAX_DRAWN`]) of the lobe at x_c = `center`, ω_i =
    /// `incident` and λ = `wavelength`, drawn by their weights `P_k` with the
    /// `m` points of a rank-1 lattice shifted by `u` (each point alone
    /// uniform, as `u[0]`, `u[1]` of [`KernelLobe::sample`]): a
    /// [`KernelSubset`] whose expectation over `u` is this lobe. `None` for
    /// invalid input (as [`KernelLobe::sample`], or `m` out of range).
    #[must_use]
    pub fn draw(
        &self,
        center: [f64; 2],
        incident: Direction,
        wavelength: f64,
        m: usize,
        u: [f64; 2],
    ) -> Option<KernelSubset> {
        if !(1..=MAX_DRAWN).contains(&m) || !u.iter().all(|v| (0.0..1.0).contains(v)) {
            return None;
        }
        let q = self.frame(center, incident, wavelength)?;
        let mut subset = KernelSubset {
            incident,
            kernels: [Drawn::default(); MAX_DRAWN],
            len: m,
            disc_mass: self.disc_mass,
        };
        let s2 = q.sd * q.sd;
        let linear = Drawn::new([0.0; 2], [s2, s2, 0.0], self.disc_mass);
        // The kernels' places first, each slope asked for as it is found:
        // they lie in memory apart, and their misses then overlap.
        let mut at = [(0, 0, 0); MAX_DRAWN];
        SCRATCH.with_borrow_mut(|s| {
            s.fill(self, &q);
            for (i, a) in at[..m].iter_mut().enumerate() {
                let [ux, uy] = lattice_point(i, m, u);
                let (r, c) = q.wrap(&self.hf, pick(&s.row_cdf, uy), pick(&s.col_cdf, ux));
                *a = (
                    r / BLOCK * self.blocks_across + c / BLOCK,
                    r % BLOCK,
                    c % BLOCK,
                );
                let block = &self.blocks[a.0];
                prefetch_lines([&block.x[a.1][a.2], &block.y[a.1][a.2]]);
            }
        });
        for (k, &(b, i, j)) in subset.kernels[..m].iter_mut().zip(&at[..m]) {
            let block = &self.blocks[b];
            let mean = [
                -q.xi3 * f64::from(block.x[i][j]),
                -q.xi3 * f64::from(block.y[i][j]),
            ];
            *k = match &self.curvature {
                None => Drawn { mean, ..linear },
                Some(curv) => {
                    let cov = covariance(s2, q.curvature, curv.blocks[b].at(i, j));
                    Drawn::new(mean, cov, self.disc_mass)
                }
            };
        }
        Some(subset)
    }

    /// `p(ψ̄) = Σ_k P_k T(ψ̄ + ξ3 H'_k)` for ψ̄ = xy of ω_i + ω_o, per unit ψ̄
    /// area (per unit projected solid angle of ω_o): the lobe's BRDF
    /// `f(ω_i, ω_o)` in 1/sr at x_c = `center` (µm) and λ = `wavelength` (µm).
    /// 8×8 blocks whose slope box, mapped by `−ξ3` and grown by `3 s_d`,
    /// misses ψ̄ are skipped; equal to [`KernelLobe::density_brute`] to a
    /// few 10⁻⁷ relative (linear kernels' f32 exponentials; curvature
    /// kernels' to rounding). 0 for invalid input (a non-finite centre, λ not a positive
    /// number, a direction not above the surface).
    #[must_use]
    pub fn density(
        &self,
        center: [f64; 2],
        incident: Direction,
        outgoing: Direction,
        wavelength: f64,
    ) -> f64 {
        self.density_in::<false>(self.window(center, incident, outgoing, wavelength))
    }

    /// [`KernelLobe::density`] (`BRUTE` false) or
    /// [`KernelLobe::density_brute`] in `window`: 0 for none (invalid
    /// input), else the sum over the kernels of Q times T's normalisation.
    fn density_in<const BRUTE: bool>(&self, window: Option<Window>) -> f64 {
        let Some(w) = window else {
            return 0.0;
        };
        SCRATCH.with_borrow_mut(|s| {
            s.fill(self, &w.frame);
            let total = if BRUTE {
                self.sum_brute(&w, s)
            } else {
                s.fill_runs(self, &w.frame);
                simd::dispatch(
                    Simd::Avx512,
                    Sum {
                        lobe: self,
                        w: &w,
                        s,
                    },
                )
            };
            total * w.norm(self.disc_mass)
        })
    }

    /// `Σ_k P_k exp(−|ψ̄ + ξ3 H'_k|²/2s_d²)` over the blocks that
    /// [`Window::misses`] keeps, one block row at a time
    /// ([`Window::accumulate`]); `FMA` where the caller is compiled with it.
    #[inline(always)]
    fn sum<const FMA: bool>(&self, w: &Window, s: &mut Scratch) -> f64 {
        // The blocks that survive, with their rows of Q (first, count).
        s.todo.clear();
        for (ry, r0, ny) in runs(w.frame.first[1], s.rows.len(), self.hf.height(), BLOCK) {
            let first_block = (r0 / BLOCK) * self.blocks_across;
            for (k, run) in s.col_runs.iter().enumerate() {
                let b = first_block + run.block;
                let cut2 = self
                    .curvature
                    .as_ref()
                    .map_or(w.cut2, |c| w.curved_cut2(c.rho2[b]));
                if !w.misses(&self.boxes[b], cut2) {
                    s.todo.push(Visit {
                        block: b,
                        run: k,
                        rows: [ry, ny],
                        line: r0 % BLOCK,
                    });
                }
            }
        }
        // Every block asked for at once (a query's are a few dozen, 512 bytes
        // each): on a large tile they come from memory, and the misses then
        // overlap instead of one block's following another's.
        for v in &s.todo {
            prefetch(&self.blocks[v.block]);
        }
        let mut total = 0.0;
        for v in &s.todo {
            let block = &self.blocks[v.block];
            let run = &s.col_runs[v.run];
            let [ry, ny] = v.rows;
            let rows = s.rows[ry..ry + ny].iter().enumerate();
            match &self.curvature {
                None => {
                    let mut acc = [0.0f32; BLOCK];
                    for (i, &py) in rows {
                        let line = v.line + i;
                        w.accumulate(
                            &mut acc,
                            py as f32,
                            &run.px32,
                            &block.x[line],
                            &block.y[line],
                        );
                    }
                    total += acc.iter().map(|&a| f64::from(a)).sum::<f64>();
                }
                Some(c) => {
                    let h = &c.blocks[v.block];
                    let mut acc = [0.0; BLOCK];
                    for (i, &py) in rows {
                        let line = v.line + i;
                        let slopes = [&block.x[line], &block.y[line]];
                        let hessians = [&h.xx[line], &h.yy[line], &h.xy[line]];
                        w.accumulate_curved::<FMA>(&mut acc, py, &run.px, slopes, hessians);
                    }
                    total += acc.iter().sum::<f64>();
                }
            }
        }
        total
    }

    /// [`KernelLobe::density`] by its definition: every kernel of Q, no
    /// pruning, each slope read from [`Heightfield::slope`] rather than the
    /// table. The oracle of the pruning.
    #[must_use]
    pub fn density_brute(
        &self,
        center: [f64; 2],
        incident: Direction,
        outgoing: Direction,
        wavelength: f64,
    ) -> f64 {
        self.density_in::<true>(self.window(center, incident, outgoing, wavelength))
    }

    /// `Σ_k P_k T_k` over every kernel of Q, in order, each slope (and
    /// Hessian) read afresh: [`KernelLobe::density_brute`]'s sum.
    fn sum_brute(&self, w: &Window, s: &Scratch) -> f64 {
        let mut total = 0.0;
        for (i, py) in s.rows.iter().enumerate() {
            for (j, px) in s.cols.iter().enumerate() {
                let (r, c) = w.frame.wrap(&self.hf, i, j);
                let slope = kernel_slope(&self.hf, r, c);
                let term = if self.curvature.is_some() {
                    let h = self.hf.hessian(r as isize, c as isize).map(|v| v as f32);
                    w.curved_term::<false>(slope, h)
                } else {
                    w.term::<false>(w.d2(slope))
                };
                total += py * px * term;
            }
        }
        total
    }

    /// The per-query quantities of x_c, ω_i and λ; `None` for invalid input.
    fn frame(&self, center: [f64; 2], incident: Direction, wavelength: f64) -> Option<Frame> {
        let valid = center.iter().all(|v| v.is_finite())
            && wavelength.is_finite()
            && wavelength > 0.0
            && above(incident);
        if !valid {
            return None;
        }
        let l = self.hf.texel();
        let extent = self.hf.extent();
        // Local coordinates stay small: x_c moved into the base tile.
        let local = [
            center[0].rem_euclid(extent[0]),
            center[1].rem_euclid(extent[1]),
        ];
        let sigma_p = self.settings.coherence / SQRT_2;
        // The model's ξ3 at the mirror direction, c_o = c_i: 2 for OHS and
        // R-OHS, 2c_i for GHS, R-GHS and Kirchhoff.
        let xi3 = self.settings.model.xi3(incident.z, incident.z);
        let half = CUT_SIGMAS * sigma_p;
        Some(Frame {
            local,
            sigma_p,
            first: [
                ((local[0] - half) / l).floor() as isize,
                ((local[1] - half) / l).floor() as isize,
            ],
            xi3,
            // σ_k = l/2: s_d = λ/(2√2 π σ_k) = λ/(√2 π l).
            sd: wavelength / (SQRT_2 * PI * l),
            // ½ σ_k² ξ3², the weight of H''² in Σ_k.
            curvature: 0.125 * l * l * xi3 * xi3,
        })
    }

    /// [`KernelLobe::frame`] with ψ̄; `None` for invalid input.
    fn window(
        &self,
        center: [f64; 2],
        incident: Direction,
        outgoing: Direction,
        wavelength: f64,
    ) -> Option<Window> {
        if !above(outgoing) {
            return None;
        }
        let frame = self.frame(center, incident, wavelength)?;
        let sd = frame.sd;
        Some(Window {
            psi: [incident.x + outgoing.x, incident.y + outgoing.y],
            cut2: (CUT_SIGMAS * sd) * (CUT_SIGMAS * sd),
            inv_2s2: 0.5 / (sd * sd),
            neg_log2e_inv_2s2: -std::f64::consts::LOG2_E * 0.5 / (sd * sd),
            frame,
        })
    }
}

/// `H'_k` of texel (r, c) of the tile: [`Heightfield::slope`], as f32.
fn kernel_slope(hf: &Heightfield, r: usize, c: usize) -> [f32; 2] {
    let s = hf.slope(r as isize, c as isize);
    [s[0] as f32, s[1] as f32]
}

/// Whether `d` is a finite direction above the surface.
pub(super) fn above(d: Direction) -> bool {
    d.x.is_finite() && d.y.is_finite() && d.z.is_finite() && d.z > 0.0
}

/// What a query's x_c, ω_i and λ fix.
struct Frame {
    /// x_c moved into the base tile, µm.
    local: [f64; 2],
    /// σ_p = σ_c/√2, µm.
    sigma_p: f64,
    /// Unwrapped column and row of the first texel that meets Q.
    first: [isize; 2],
    xi3: f64,
    /// s_d, the directional standard deviation in ψ̄.
    sd: f64,
    /// `½ σ_k² ξ3²`, the weight of `H''²` in a curvature kernel's Σ_k.
    curvature: f64,
}

impl Frame {
    /// Texel (r, c) of the tile of the `i`-th row and `j`-th column of Q.
    fn wrap(&self, hf: &Heightfield, i: usize, j: usize) -> (usize, usize) {
        (
            (self.first[1] + i as isize).rem_euclid(hf.height() as isize) as usize,
            (self.first[0] + j as isize).rem_euclid(hf.width() as isize) as usize,
        )
    }
}

/// A [`Frame`] with ψ̄: what the density's terms need.
struct Window {
    frame: Frame,
    psi: [f64; 2],
    /// (3 s_d)²: the directional cut.
    cut2: f64,
    /// 1/(2 s_d²).
    inv_2s2: f64,
    /// −log₂e/(2 s_d²): the f32 terms' exponent in base 2 per unit |d|².
    neg_log2e_inv_2s2: f64,
}

impl Window {
    /// `|d|²` for `d = ψ̄ + ξ3 H'_k`.
    #[inline(always)]
    fn d2(&self, slope: [f32; 2]) -> f64 {
        let dx = offset(self.psi[0], self.frame.xi3, f64::from(slope[0]));
        let dy = offset(self.psi[1], self.frame.xi3, f64::from(slope[1]));
        dx * dx + dy * dy
    }

    /// `exp(−|d|²/2s_d²)`, 0 beyond `|d| = 3 s_d` (branch-free: the
    /// exponential is computed and then dropped).
    #[inline(always)]
    fn term<const FMA: bool>(&self, d2: f64) -> f64 {
        let t = exp_neg::<FMA>(-d2 * self.inv_2s2);
        if d2 <= self.cut2 {
            t
        } else {
            0.0
        }
    }

    /// `acc[j] += py px[j] term(d2(H'_j))` for one row of a block, lane
    /// by lane so that the compiler keeps the row in one f32 vector; the
    /// rows of a block are independent, so their exponentials overlap.
    /// |d|² and the cut are computed in f64 as in [`Window::term`] (so a
    /// term is 0 exactly where the oracle's is, and where the box test
    /// skips), the exponential in f32 ([`lanes::exp2`], 2.1·10⁻⁷ relative)
    /// and the products and sums in f32: the density is the oracle's to a
    /// few 10⁻⁷ relative, for a third of the f64 term's cost.
    #[inline(always)]
    fn accumulate(
        &self,
        acc: &mut [f32; BLOCK],
        py: f32,
        px: &[f32; BLOCK],
        hx: &[f32; BLOCK],
        hy: &[f32; BLOCK],
    ) {
        for j in 0..BLOCK {
            let d2 = self.d2([hx[j], hy[j]]);
            let t = lanes::exp2((d2 * self.neg_log2e_inv_2s2) as f32);
            let t = if d2 <= self.cut2 { t } else { 0.0 };
            acc[j] += py * px[j] * t;
        }
    }

    /// Whether every term of a block with slope box `b` is 0, its terms
    /// vanishing beyond `|d|² = cut2`. ψ̄ + ξ3 H' is computed by [`offset`]
    /// as in [`Window::d2`]; rounding is monotone, so each term's |d|² is at
    /// least the box's least |d|² as computed here.
    #[inline]
    fn misses(&self, b: &[f64; 4], cut2: f64) -> bool {
        let gap = |psi: f64, lo: f64, hi: f64| {
            let (lo, hi) = (
                offset(psi, self.frame.xi3, lo),
                offset(psi, self.frame.xi3, hi),
            );
            if lo > 0.0 {
                lo
            } else if hi < 0.0 {
                -hi
            } else {
                0.0
            }
        };
        let gx = gap(self.psi[0], b[0], b[1]);
        let gy = gap(self.psi[1], b[2], b[3]);
        gx * gx + gy * gy > cut2
    }

    /// The `|d|²` beyond which every curvature term of a block vanishes,
    /// for `rho2` ≥ its Hessians' squared spectral radii: `dᵀΣ⁻¹d ≥
    /// |d|²/λ_max(Σ)` and `λ_max(Σ) ≤ s_d² + ½σ_k²ξ3²ρ²`; widened by 10⁻⁶
    /// over the rounding of the terms' quadratic forms.
    #[inline]
    fn curved_cut2(&self, rho2: f64) -> f64 {
        let f = &self.frame;
        CUT_SIGMAS * CUT_SIGMAS * (f.sd * f.sd + f.curvature * rho2) * (1.0 + 1e-6)
    }

    /// A curvature kernel's term relative to a linear one's normalisation,
    /// `(s_d²/√det Σ) exp(−½ dᵀΣ⁻¹d)` with `d = ψ̄ + ξ3 H'`, 0 where
    /// `dᵀΣ⁻¹d > 9`; for H'' = 0 the linear term (to rounding).
    #[inline(always)]
    fn curved_term<const FMA: bool>(&self, slope: [f32; 2], h: [f32; 3]) -> f64 {
        let dx = offset(self.psi[0], self.frame.xi3, f64::from(slope[0]));
        let dy = offset(self.psi[1], self.frame.xi3, f64::from(slope[1]));
        let s2 = self.frame.sd * self.frame.sd;
        let [m11, m22, m12] = covariance(s2, self.frame.curvature, h);
        let inv_det = 1.0 / (m11 * m22 - m12 * m12);
        let q = (m22 * dx * dx - 2.0 * m12 * dx * dy + m11 * dy * dy) * inv_det;
        let t = exp_neg::<FMA>(-0.5 * q) * s2 * inv_det.sqrt();
        if q <= CUT_SIGMAS * CUT_SIGMAS {
            t
        } else {
            0.0
        }
    }

    /// [`Window::accumulate`] for curvature kernels: `slopes` = (H'x, H'y)
    /// and `hessians` = (H''xx, H''yy, H''xy) of one row of a block.
    #[inline(always)]
    fn accumulate_curved<const FMA: bool>(
        &self,
        acc: &mut [f64; BLOCK],
        py: f64,
        px: &[f64; BLOCK],
        slopes: [&[f32; BLOCK]; 2],
        hessians: [&[f32; BLOCK]; 3],
    ) {
        for j in 0..BLOCK {
            let h = [hessians[0][j], hessians[1][j], hessians[2][j]];
            acc[j] += py * px[j] * self.curved_term::<FMA>([slopes[0][j], slopes[1][j]], h);
        }
    }

    /// `1/(2π s_d² (1 − e^{−9/2}))`, the normalisation of T.
    fn norm(&self, disc_mass: f64) -> f64 {
        1.0 / (TAU * self.frame.sd * self.frame.sd * disc_mass)
    }
}

/// `Σ_k = s_d² I + c H''²` as `[Σxx, Σyy, Σxy]`, for `c = ½σ_k²ξ3²` and
/// `h` = `[H''xx, H''yy, H''xy]`.
#[inline(always)]
fn covariance(s2: f64, c: f64, h: [f32; 3]) -> [f64; 3] {
    let [xx, yy, xy] = h.map(f64::from);
    [
        s2 + c * (xx * xx + xy * xy),
        s2 + c * (yy * yy + xy * xy),
        c * xy * (xx + yy),
    ]
}

/// The Hessians of curvature kernels, by the blocks of [`KernelLobe::blocks`].
struct Curvature {
    blocks: Vec<HessianBlock>,
    /// Per block, a bound on the square of its Hessians' spectral radii.
    rho2: Vec<f64>,
}

impl Curvature {
    fn new(hf: &Heightfield, blocks_across: usize) -> Self {
        let (w, h) = (hf.width(), hf.height());
        let mut blocks = vec![HessianBlock::default(); blocks_across * h.div_ceil(BLOCK)];
        let rho2 = blocks
            .par_iter_mut()
            .enumerate()
            .map(|(b, block)| {
                let (r0, c0) = ((b / blocks_across) * BLOCK, (b % blocks_across) * BLOCK);
                let mut rho: f64 = 0.0;
                for r in r0..(r0 + BLOCK).min(h) {
                    for c in c0..(c0 + BLOCK).min(w) {
                        let m = hf.hessian(r as isize, c as isize).map(|v| v as f32);
                        let (i, j) = (r - r0, c - c0);
                        (block.xx[i][j], block.yy[i][j], block.xy[i][j]) = (m[0], m[1], m[2]);
                        rho = rho.max(f64::from(spectral_radius(m)));
                    }
                }
                // Above the f32 rounding of the radius and of the terms' Σ.
                rho * rho * (1.0 + 1e-5)
            })
            .collect();
        Self { blocks, rho2 }
    }
}

/// The Hessians of an 8×8 block of the tile (0 past the tile's edges).
#[derive(Clone, Copy, Default)]
#[repr(C, align(64))]
struct HessianBlock {
    xx: [[f32; BLOCK]; BLOCK],
    yy: [[f32; BLOCK]; BLOCK],
    xy: [[f32; BLOCK]; BLOCK],
}

impl HessianBlock {
    fn at(&self, i: usize, j: usize) -> [f32; 3] {
        [self.xx[i][j], self.yy[i][j], self.xy[i][j]]
    }
}

/// `ψ + ξ3 h`: one coordinate of `d = ψ̄ + ξ3 H'_k`, monotone in h for ξ3 > 0.
#[inline(always)]
fn offset(psi: f64, xi3: f64, h: f64) -> f64 {
    psi + xi3 * h
}

/// e^x for x ∈ [−5, 0] (the terms' exponents lie in [−9/2, 0]), branch-free
/// so that it vectorises: `x = n ln 2 + r` with n an integer and
/// |r| ≤ ½ ln 2 (Cody–Waite, ln 2 in two parts), the Taylor series of e^r to
/// degree 13 (truncation below 1e-17) by Estrin's scheme, whose products
/// overlap, and 2^n set in the exponent bits: within 5e-16 relative of
/// `f64::exp` (tested). With `FMA` each a·b + c is
/// one fused operation (callers compiled for AVX2 or AVX-512; elsewhere
/// `mul_add` is a slow library call): results differ by an ulp or so.
#[inline(always)]
fn exp_neg<const FMA: bool>(x: f64) -> f64 {
    const LN2_HI: f64 = 6.931_471_803_691_238e-1;
    const LN2_LO: f64 = 1.908_214_929_270_587_7e-10;
    let madd = |a: f64, b: f64, c: f64| if FMA { a.mul_add(b, c) } else { a * b + c };
    let x = x.clamp(-5.0, 0.0);
    let n = round_f64(x * std::f64::consts::LOG2_E);
    let r = madd(n, -LN2_LO, madd(n, -LN2_HI, x));
    let c = &INV_FACTORIAL;
    let pair = |k: usize| madd(c[k + 1], r, c[k]);
    let r2 = r * r;
    let r4 = r2 * r2;
    let low = madd(madd(pair(6), r2, pair(4)), r4, madd(pair(2), r2, pair(0)));
    let high = madd(pair(12), r4, madd(pair(10), r2, pair(8)));
    let p = madd(high, r4 * r4, low);
    let two_n = f64::from_bits((n + TWO_52_PLUS_BIAS).to_bits() << 52);
    p * two_n
}

/// 1/k! for k = 0..=13.
const INV_FACTORIAL: [f64; 14] = [
    1.0,
    1.0,
    1.0 / 2.0,
    1.0 / 6.0,
    1.0 / 24.0,
    1.0 / 120.0,
    1.0 / 720.0,
    1.0 / 5040.0,
    1.0 / 40_320.0,
    1.0 / 362_880.0,
    1.0 / 3_628_800.0,
    1.0 / 39_916_800.0,
    1.0 / 479_001_600.0,
    1.0 / 6_227_020_800.0,
];

/// 2⁵² + 1023: adding it to an integer n ∈ [−1022, 0] leaves n + 1023 in the
/// low mantissa bits, which a shift by 52 moves into the exponent: 2^n.
const TWO_52_PLUS_BIAS: f64 = 4_503_599_627_371_519.0;

/// [`KernelLobe::sum`] through the SIMD dispatch: with FMA wherever the
/// level has it (a block row is one AVX-512 vector, or two AVX2 ones).
struct Sum<'a, 'b> {
    lobe: &'b KernelLobe<'a>,
    w: &'b Window,
    s: &'b mut Scratch,
}

impl Kernel for Sum<'_, '_> {
    type Output = f64;
    #[inline(always)]
    fn run(self, level: Level) -> f64 {
        match level {
            Level::Baseline => self.lobe.sum::<false>(self.w, self.s),
            _ => self.lobe.sum::<true>(self.w, self.s),
        }
    }
}

/// Per-thread buffers of the position weights, reused from call to call.
#[derive(Default)]
struct Scratch {
    cols: Vec<f64>,
    rows: Vec<f64>,
    /// Their running sums, which [`pick`] searches.
    col_cdf: Vec<f64>,
    row_cdf: Vec<f64>,
    /// The (x_c in the tile, σ_p, l) that `cols` and `rows` hold the
    /// weights of, as bits: a path vertex asks for one x_c three times (its
    /// sample, the sample's density, an emitter sample's density).
    filled: Option<[u64; 4]>,
    /// Q's columns in runs within blocks of the tile, for [`KernelLobe::sum`].
    col_runs: Vec<ColumnRun>,
    /// The blocks [`KernelLobe::sum`] evaluates.
    todo: Vec<Visit>,
}

/// A block of Q that survives pruning.
struct Visit {
    /// Index into [`KernelLobe::blocks`].
    block: usize,
    /// Index into [`Scratch::col_runs`].
    run: usize,
    /// The first of its rows in [`Scratch::rows`], and how many.
    rows: [usize; 2],
    /// The block's line of the first of those rows.
    line: usize,
}

/// The slopes of an 8×8 block of the tile, `x[i][j]` = H'x of its row i,
/// column j (0 past the tile's edges).
#[derive(Clone, Copy, Default)]
#[repr(C, align(64))]
struct SlopeBlock {
    x: [[f32; BLOCK]; BLOCK],
    y: [[f32; BLOCK]; BLOCK],
}

/// Asks the cache for a block ahead of its use: a query's blocks lie a block
/// row of the tile apart, so they miss wherever x_c falls.
#[inline(always)]
fn prefetch(block: &SlopeBlock) {
    let base: *const SlopeBlock = block;
    for line in 0..std::mem::size_of::<SlopeBlock>() / 64 {
        prefetch_line(base.cast::<u8>().wrapping_add(64 * line));
    }
}

/// Asks the cache for the lines that hold `values`.
#[inline(always)]
fn prefetch_lines(values: [&f32; 2]) {
    for v in values {
        prefetch_line(std::ptr::from_ref(v).cast());
    }
}

/// Consecutive columns of Q in one block column of the tile.
struct ColumnRun {
    /// The block column.
    block: usize,
    /// Px of the block's columns: those of the run, 0 for the others.
    px: [f64; BLOCK],
    /// The same in f32, for linear kernels' terms.
    px32: [f32; BLOCK],
}

thread_local! {
    static SCRATCH: RefCell<Scratch> = RefCell::new(Scratch::default());
}

impl Scratch {
    /// Px and Py of the query (see [`axis_weights`]).
    /// Px and Py depend on nothing else (`first` follows from them), so
    /// they are kept for the next query of the same x_c.
    fn fill(&mut self, lobe: &KernelLobe, q: &Frame) {
        let l = lobe.hf.texel();
        let key = [q.local[0], q.local[1], q.sigma_p, l].map(f64::to_bits);
        if self.filled == Some(key) {
            return;
        }
        axis_weights(&mut self.cols, q.local[0], q.first[0], q.sigma_p, l);
        axis_weights(&mut self.rows, q.local[1], q.first[1], q.sigma_p, l);
        running_sums(&mut self.col_cdf, &self.cols);
        running_sums(&mut self.row_cdf, &self.rows);
        self.filled = Some(key);
    }

    /// The column runs of Q, after [`Scratch::fill`].
    fn fill_runs(&mut self, lobe: &KernelLobe, q: &Frame) {
        self.col_runs.clear();
        for (j, col, len) in runs(q.first[0], self.cols.len(), lobe.hf.width(), BLOCK) {
            let (block, lane) = (col / BLOCK, col % BLOCK);
            let mut px = [0.0; BLOCK];
            px[lane..lane + len].copy_from_slice(&self.cols[j..j + len]);
            let px32 = px.map(|p| p as f32);
            self.col_runs.push(ColumnRun { block, px, px32 });
        }
    }
}

/// Px(c) for c = `first`, `first` + 1, … into `out`: the normal density of
/// standard deviation σ_p about x integrated over `[c l, (c + 1) l] ∩
/// [x − 3σ_p, x + 3σ_p]`, a difference of [`erf_within_cut`] at the two
/// ends, normalised to sum to 1.
fn axis_weights(out: &mut Vec<f64>, x: f64, first: isize, sigma_p: f64, l: f64) {
    let half = CUT_SIGMAS * sigma_p;
    let (lo, hi) = (x - half, x + half);
    let scale = 1.0 / (SQRT_2 * sigma_p);
    // Texels c = first … first + n − 1 start below hi; n + 1 boundaries.
    let mut n = 0;
    while ((first + n as isize) as f64) * l < hi {
        n += 1;
    }
    out.clear();
    out.extend((0..=n).map(|j| (((first + j as isize) as f64 * l).clamp(lo, hi) - x) * scale));
    simd::dispatch(Simd::Avx512, ErfInPlace(out));
    for j in 0..n {
        out[j] = out[j + 1] - out[j];
    }
    out.truncate(n);
    let norm = 1.0 / out.iter().sum::<f64>();
    for w in out.iter_mut() {
        *w *= norm;
    }
}

/// [`erf_within_cut`] of each value in place, through the SIMD dispatch:
/// the polynomial in vectors, with FMA where the level has it.
struct ErfInPlace<'a>(&'a mut [f64]);

impl Kernel for ErfInPlace<'_> {
    type Output = ();
    #[inline(always)]
    fn run(self, _: Level) {
        for t in self.0 {
            *t = erf_within_cut(*t);
        }
    }
}

/// erf(x) for |x| ≤ 3/√2, the cut at 3σ (within 1e-15 there, tested against
/// libm): x·P(x²) with P of degree 18 interpolating erf(√y)/√y at the
/// Chebyshev nodes of y ∈ [0, 9/2]. A polynomial, so the boundaries of a
/// query's texels are evaluated in vectors.
#[inline(always)]
fn erf_within_cut(x: f64) -> f64 {
    let y = x * x;
    let mut p = ERF_COEFFICIENTS[18];
    for c in ERF_COEFFICIENTS[..18].iter().rev() {
        p = p * y + c;
    }
    x * p
}

/// The coefficients of [`erf_within_cut`]'s P, ascending.
#[allow(clippy::excessive_precision)]
const ERF_COEFFICIENTS: [f64; 19] = [
    std::f64::consts::FRAC_2_SQRT_PI,
    -0.3761263890318374,
    0.1128379167095486,
    -0.026866170645103018,
    0.005223977625283747,
    -0.0008548327018019763,
    0.00012055332857944764,
    -1.4925648373064199e-05,
    1.6462091136526183e-06,
    -1.636564111853983e-07,
    1.4805832854738872e-08,
    -1.2283551581225095e-09,
    9.394790524765668e-11,
    -6.624676407738055e-12,
    4.25545939693629e-13,
    -2.401855206703438e-14,
    1.1040958323888752e-15,
    -3.586154238619412e-17,
    5.99965634540391e-19,
];

/// The index j at which the running sum of the weights first exceeds u ∈
/// [0, 1), from their running sums `cdf` (the last index if rounding leaves
/// the total below u): a binary search.
fn pick(cdf: &[f64], u: f64) -> usize {
    cdf.partition_point(|&c| c <= u).min(cdf.len() - 1)
}

/// The running sums of `w` into `out`, added in order.
fn running_sums(out: &mut Vec<f64>, w: &[f64]) {
    out.clear();
    let mut acc = 0.0;
    out.extend(w.iter().map(|p| {
        acc += p;
        acc
    }));
}

/// Runs of consecutive texels of one axis of Q that stay in one block of the
/// tile: (index into the weights, texel of the tile where the run starts,
/// length), for the `n` texels from unwrapped index `first` on an axis of
/// `period` texels.
fn runs(
    first: isize,
    n: usize,
    period: usize,
    block: usize,
) -> impl Iterator<Item = (usize, usize, usize)> {
    let mut j = 0;
    std::iter::from_fn(move || {
        (j < n).then(|| {
            let t = (first + j as isize).rem_euclid(period as isize) as usize;
            let len = (block - t % block).min(period - t).min(n - j);
            let run = (j, t, len);
            j += len;
            run
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The table holds [`kernel_slope`] of every texel, bit for bit, on a
    /// grid whose sides are not multiples of the block (its edges wrap).
    #[test]
    fn tabled_slopes_are_the_kernels_slopes() {
        let hf = crate::quadtree::odd_heightfield();
        let lobe = KernelLobe::new(&hf, WaveSettings::default()).unwrap();
        for r in 0..hf.height() {
            for c in 0..hf.width() {
                let b = &lobe.blocks[r / BLOCK * lobe.blocks_across + c / BLOCK];
                let (i, j) = (r % BLOCK, c % BLOCK);
                assert_eq!(
                    [b.x[i][j], b.y[i][j]],
                    kernel_slope(&hf, r, c),
                    "({r}, {c})"
                );
            }
        }
    }

    /// A curvature kernel's term is `|T_k|²` of the curvature Gabor term
    /// (`gabor::curvature_factor`, checked there against quadrature) for a
    /// bowl, a saddle and a ridge, inside the ellipse; 0 outside it.
    #[test]
    fn curved_terms_are_the_curvature_kernels_intensity() {
        use super::super::gabor::curvature_factor;
        let hf = Heightfield::flat(16, 16, 1.0).unwrap();
        let settings = WaveSettings {
            kernel: GaborKernel::Curvature,
            ..WaveSettings::default()
        };
        let lobe = KernelLobe::new(&hf, settings).unwrap();
        let wi = Direction::from_xy(0.2, -0.1).unwrap();
        let wo = Direction::from_xy(-0.15, 0.12).unwrap();
        let lambda = 0.5;
        let w = lobe.window([5.0, 5.0], wi, wo, lambda).unwrap();
        let (sigma_k, k, xi3) = (0.5, TAU / lambda, w.frame.xi3);
        let kappa = 0.5 * k * k * sigma_k * sigma_k;
        let tau = sigma_k * sigma_k * k * xi3;
        let mut inside = 0;
        for (h, slope) in [
            ([0.05f32, 0.03, 0.01], [-0.02f32, 0.01]),
            ([0.08, -0.06, 0.02], [0.03, -0.05]),
            ([0.0, 0.3, 0.0], [0.01, 0.04]),
            ([0.2, 0.1, -0.05], [0.1, 0.1]),
        ] {
            let e = [
                w.psi[0] + xi3 * f64::from(slope[0]),
                w.psi[1] + xi3 * f64::from(slope[1]),
            ];
            let want = curvature_factor(kappa, tau, e, h.map(f64::from)).norm_sqr();
            let got = w.curved_term::<false>(slope, h);
            // |T|² ≤ exp(−q/2), so above e^{−9/2} the term lies inside the cut.
            if want > (-4.5f64).exp() * 1.01 {
                inside += 1;
                assert!((got - want).abs() <= 1e-12 * want, "{h:?}: {got} vs {want}");
            }
        }
        assert_eq!(inside, 4);
        // Far outside the ellipse.
        assert_eq!(w.curved_term::<false>([0.5, 0.5], [0.05, 0.03, 0.01]), 0.0);
    }

    /// The position weights one query leaves in the thread's scratch are
    /// reused only for the same x_c, σ_c and texel: each density here,
    /// asked right after another lobe's or another x_c's on this thread,
    /// equals the same query on a fresh thread bit for bit.
    #[test]
    fn kept_weights_serve_only_their_own_query() {
        let hf = crate::heightfield::Isotropic::default()
            .generate(64, 64, 1.0, 5)
            .unwrap();
        let coarse =
            Heightfield::from_fn(64, 64, 2.0, |x, y| 0.3 * (0.1 * x + 0.2 * y).sin()).unwrap();
        let lobes = [
            KernelLobe::new(&hf, WaveSettings::default()).unwrap(),
            KernelLobe::new(
                &hf,
                WaveSettings {
                    coherence: 6.0,
                    ..WaveSettings::default()
                },
            )
            .unwrap(),
            KernelLobe::new(&coarse, WaveSettings::default()).unwrap(),
        ];
        let wi = Direction::from_xy(0.2, 0.1).unwrap();
        let wo = Direction::from_xy(-0.15, -0.05).unwrap();
        let queries = [
            (0, [20.0, 30.0]),
            (1, [20.0, 30.0]),
            (2, [20.0, 30.0]),
            (0, [20.5, 30.0]),
            (0, [20.0, 30.0]),
        ];
        let fresh: Vec<f64> = queries
            .iter()
            .map(|&(k, c)| {
                std::thread::scope(|t| t.spawn(|| lobes[k].density(c, wi, wo, 0.5)).join().unwrap())
            })
            .collect();
        for (&(k, c), want) in queries.iter().zip(&fresh) {
            assert_eq!(
                lobes[k].density(c, wi, wo, 0.5).to_bits(),
                want.to_bits(),
                "lobe {k} at {c:?}"
            );
        }
    }

    #[test]
    fn runs_cover_the_axis_within_blocks() {
        for (first, n, period) in [(-5, 44, 1024), (1020, 44, 1024), (-30, 44, 13), (3, 2, 8)] {
            let mut next = 0;
            for (j, t, len) in runs(first, n, period, BLOCK) {
                assert_eq!(j, next);
                assert!(len > 0);
                assert_eq!(t, (first + j as isize).rem_euclid(period as isize) as usize);
                assert_eq!(t / BLOCK, (t + len - 1) / BLOCK, "run crosses a block");
                assert!(t + len <= period, "run crosses the tile's edge");
                next += len;
            }
            assert_eq!(next, n);
        }
    }

    /// The weights are the normal CDF's differences over the texels: for a
    /// texel wholly inside Q, `(Φ(b) − Φ(a)) / (Φ(3) − Φ(−3))` from erfc.
    #[test]
    fn axis_weights_are_normal_cdf_differences() {
        let (x, sp, l) = (3.3f64, 7.0, 1.0);
        let first = ((x - 3.0 * sp) / l).floor() as isize;
        let mut w = Vec::new();
        axis_weights(&mut w, x, first, sp, l);
        assert_eq!(w.len(), 43);
        let phi = |t: f64| 0.5 * libm::erfc(-t / SQRT_2);
        let total = phi(3.0) - phi(-3.0);
        for (j, p) in w.iter().enumerate().skip(1).take(41) {
            let a = ((first + j as isize) as f64 * l - x) / sp;
            let want = (phi(a + l / sp) - phi(a)) / total;
            assert!((p - want).abs() < 1e-14, "texel {j}: {p} vs {want}");
        }
        assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        assert!(w.iter().all(|&p| p > 0.0));
    }

    #[test]
    fn erf_within_cut_matches_libm() {
        let top = 3.0 / SQRT_2 * (1.0 + 1e-9);
        let mut worst = 0.0f64;
        for k in -200_000..=200_000 {
            let x = top * k as f64 / 200_000.0;
            worst = worst.max((erf_within_cut(x) - libm::erf(x)).abs());
        }
        assert!(worst < 1.5e-15, "worst absolute error {worst:e}");
    }

    #[test]
    fn exp_neg_matches_std() {
        let mut worst = [0.0f64; 2];
        for k in 0..=500_000 {
            let x = -5.0 * k as f64 / 500_000.0;
            let e = x.exp();
            worst[0] = worst[0].max((exp_neg::<false>(x) - e).abs() / e);
            worst[1] = worst[1].max((exp_neg::<true>(x) - e).abs() / e);
        }
        assert!(
            worst[0] < 5e-16 && worst[1] < 5e-16,
            "worst relative errors {worst:?}"
        );
        assert_eq!(exp_neg::<false>(0.0), 1.0);
        assert_eq!(exp_neg::<true>(0.0), 1.0);
    }

    #[test]
    fn pick_inverts_the_cdf() {
        let mut w = Vec::new();
        running_sums(&mut w, &[0.25, 0.5, 0.25]);
        assert_eq!(pick(&w, 0.0), 0);
        assert_eq!(pick(&w, 0.2499), 0);
        assert_eq!(pick(&w, 0.25), 1);
        assert_eq!(pick(&w, 0.7499), 1);
        assert_eq!(pick(&w, 0.9999), 2);
        // A total rounded below u: the last index.
        running_sums(&mut w, &[0.5, 0.4999]);
        assert_eq!(pick(&w, 0.99995), 1);
    }
}
