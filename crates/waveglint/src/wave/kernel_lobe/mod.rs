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
//!
//! Here: the lobe, its slope table, sampling and the density's sum. A
//! query's terms and the box test are in `window.rs`, the position weights
//! in `position.rs`, curvature kernels' covariances and Hessians in
//! `curvature.rs`, the per-thread buffers in `scratch.rs`.

mod curvature;
mod position;
mod scratch;
mod window;

use std::f64::consts::{PI, SQRT_2};

use rayon::prelude::*;

use super::hierarchy::BLOCK;
use super::kernel::GaborKernel;
use super::kernel_subset::{lattice_point, Drawn, KernelSubset, MAX_DRAWN};
use super::query::{WaveSettings, CUT_SIGMAS};
use crate::disc::check_across;
use crate::error::Result;
use crate::heightfield::slopes::RowStencil;
use crate::heightfield::{Heightfield, HeightfieldRef};
use crate::memory::prefetch_line;
use crate::optics::Direction;
use crate::simd::{self, Kernel, Level, Simd};
use curvature::{covariance, Curvature};
use position::{pick, runs};
use scratch::{Scratch, Visit, SCRATCH};
use window::Window;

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
    /// [`MAX_KERNELS_PER_SIDE`](crate::wave::MAX_KERNELS_PER_SIDE) kernels across Q.
    pub fn new(hf: impl Into<HeightfieldRef<'a>>, settings: WaveSettings) -> Result<Self> {
        settings.validate()?;
        let hf = hf.into();
        // Q's side in kernels, `6σ_p/l + 1`.
        let side = 2.0 * CUT_SIGMAS * settings.coherence / SQRT_2 / hf.texel() + 1.0;
        check_across(
            side,
            ["coherence σ_c", "kernels", "the lobe's square"],
            settings.coherence,
            hf.texel(),
        )?;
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

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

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
}
