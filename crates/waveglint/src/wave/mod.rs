//! The BRDF of one coherence area (paper eqs. 1–4, 6) by four evaluators
//! (docs/architecture.md, "The query's path").
//!
//! - [`Optics::Wave`]: Gabor kernels, one per texel, with hierarchical
//!   pruning (`pruned/`): the fast path, for point queries and lobes;
//! - [`Optics::Grid`]: the brute-force terms of a whole lobe of OHS or R-OHS
//!   summed for every pixel at once as one matrix product (`grid.rs`,
//!   [`WaveBrdf::eval_grid`]);
//! - [`Optics::Brute`]: the same terms over the whole 3σ_c disc, no
//!   directional pruning, in plain f64: the oracle of both (`brute.rs`);
//! - [`Optics::Fft`]: the ground truth by FFT of the finely sampled surface
//!   (`fft.rs`).
//!
//! The query's constants are in `query.rs`, the directional test of the
//! pruning in `slope_box.rs`, the hierarchy in `hierarchy.rs`, one kernel's
//! f64 term in `gabor.rs` and the order of a batch in `batch.rs`. The
//! renderer's Gaussian-only lobe for indirect light is `kernel_lobe/` (the
//! lobe in `mod.rs`, its terms and box test in `window.rs`, the position
//! weights in `position.rs`, curvature kernels' parts in `curvature.rs`, the
//! per-thread buffers in `scratch.rs`), and its estimate from a few drawn
//! kernels `kernel_subset.rs`.

pub mod accuracy;
mod batch;
mod brute;
mod fft;
mod gabor;
mod grid;
pub(crate) mod hierarchy;
mod kernel;
pub mod kernel_lobe;
pub mod kernel_subset;
mod pruned;
pub(crate) mod query;
mod slope_box;

pub use crate::disc::MAX_KERNELS_PER_SIDE;
pub use hierarchy::{Hierarchy, BLOCK};
pub use kernel::GaborKernel;
pub use kernel_lobe::KernelLobe;
pub use kernel_subset::KernelSubset;
pub use query::{check_wavelength, Query, WaveSettings, CUT_SIGMAS, POSITION_CUTS};

use std::fmt;
use std::str::FromStr;

use rayon::prelude::*;

use crate::disc::check_across;
use crate::error::{Error, Result};
use crate::heightfield::{Heightfield, HeightfieldRef};
use crate::optics::Direction;
use pruned::PhaseTables;
use query::TermConstants;

/// Which wave-optics evaluator answers a query.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Optics {
    /// Gabor kernels with pruning: the fast path, for point queries and
    /// lobes alike.
    Wave,
    /// The Gabor terms of every kernel of the disc, unpruned, for a whole
    /// lobe at once as one matrix product ([`WaveBrdf::eval_grid`]; OHS and
    /// R-OHS only); a point query is a lobe of one pixel.
    Grid,
    /// Gabor kernels without directional pruning, in f64: the oracle of
    /// `Wave` and `Grid`.
    Brute,
    /// FFT of the sampled bicubic surface: the ground truth.
    Fft,
}

impl Optics {
    /// Every evaluator.
    pub const ALL: [Optics; 4] = [Optics::Wave, Optics::Grid, Optics::Brute, Optics::Fft];

    /// The name used on the command line.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Optics::Wave => "wave",
            Optics::Grid => "grid",
            Optics::Brute => "brute",
            Optics::Fft => "fft",
        }
    }
}

impl fmt::Display for Optics {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Optics {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        Optics::ALL
            .into_iter()
            .find(|o| o.name().eq_ignore_ascii_case(s))
            .ok_or_else(|| {
                Error::invalid(format!(
                    "unknown optics '{s}'; expected one of wave, grid, brute, fft"
                ))
            })
    }
}

/// A heightfield prepared for BRDF queries: the surface, its pruning
/// hierarchy and the settings (model, σ_c). It borrows the surface
/// (`WaveBrdf<'a>`) or shares it (`WaveBrdf<'static>` from an
/// `Arc<Heightfield>`, for owners without a lifetime such as a Python
/// object).
pub struct WaveBrdf<'a> {
    /// The surface, as given: the FFT ground truth's.
    surface: HeightfieldRef<'a>,
    /// The grid the Gabor kernels sit on: the surface, or its subdivision.
    hf: HeightfieldRef<'a>,
    tree: Hierarchy,
    settings: WaveSettings,
    /// Per-texel phase tables for the wavelengths of [`WaveBrdf::with_wavelengths`].
    phases: Option<PhaseTables>,
}

/// The most memory [`WaveBrdf::with_wavelengths`] spends on its tables.
const PHASE_TABLE_BUDGET: usize = 256 << 20;

impl<'a> WaveBrdf<'a> {
    /// Builds the hierarchy of `hf` for queries with `settings`: one Gabor
    /// kernel per texel.
    pub fn new(hf: impl Into<HeightfieldRef<'a>>, settings: WaveSettings) -> Result<Self> {
        Self::subdivided(hf, settings, 1)
    }

    /// As [`WaveBrdf::new`] with n×n kernels per texel, placed on the bicubic
    /// interpolant (paper Fig. 7): more accurate on rough surfaces, where the
    /// phase turns by radians within a texel, at n² times the cost.
    pub fn subdivided(
        hf: impl Into<HeightfieldRef<'a>>,
        settings: WaveSettings,
        n: usize,
    ) -> Result<Self> {
        settings.validate()?;
        let hf = hf.into();
        // The disc of kernels a query sums, bounded as the kernel lobe's
        // square is: a σ_c out of proportion to the texel would take hours.
        let across = 2.0 * settings.position_cut * settings.coherence * n as f64 / hf.texel();
        check_across(
            across,
            ["coherence σ_c", "kernels", "its disc"],
            settings.coherence,
            hf.texel() / n as f64,
        )?;
        let kernels = match n {
            1 => hf.clone(),
            n => hf.subdivided(n)?.into(),
        };
        let tree = Hierarchy::build_for(&kernels, settings.kernel);
        Ok(Self {
            surface: hf,
            hf: kernels,
            tree,
            settings,
            phases: None,
        })
    }

    /// Prepares for queries at `wavelengths` (µm), e.g. the fixed samples of
    /// a renderer. For a model whose ξ3 does not depend on the directions
    /// (OHS and R-OHS, ξ3 = 2) this tables every kernel's slope and
    /// `e^{−i2πξ3H_k/λ}` for a single wavelength (16 bytes a kernel), or for
    /// up to 16 wavelengths whose wavenumbers are in arithmetic progression
    /// (the default spectral bins) `e^{−i2πξ3H_k k_0}` and the step's
    /// `e^{−i2πξ3H_k Δ}` (24 bytes a kernel): the Gabor evaluator then
    /// factors each term's phase into that table times row and column
    /// phasors of the query (docs/physics.md, "Phase tables"), and a kernel
    /// costs one exponential instead of an exponential and a sine/cosine
    /// pair, or for a progression three exponentials and a recurrence for
    /// all wavelengths. Results equal the untabled evaluator's to float
    /// rounding; queries at other wavelengths (compared exactly, in the same
    /// order) take the untabled path. Nothing is tabled for curvature
    /// kernels, other models, other sets of wavelengths (tables of each
    /// would be read from wherever x_c falls, which cost a renderer's
    /// scattered queries more than the sine/cosine pairs saved:
    /// BENCHMARKS.md, "Phase tables / spans"), invalid wavelengths, or past
    /// 256 MiB. Replaces earlier tables.
    #[must_use]
    pub fn with_wavelengths(mut self, wavelengths: &[f64]) -> Self {
        self.phases = None;
        let constant_xi3 = !self.settings.model.depends_on_directions()
            && self.settings.kernel == GaborKernel::Linear;
        let valid = wavelengths.iter().all(|l| l.is_finite() && *l > 0.0);
        let fits = PhaseTables::bytes_for(&self.hf, wavelengths)
            .is_some_and(|bytes| bytes <= PHASE_TABLE_BUDGET);
        if constant_xi3 && valid && fits {
            // ξ3 does not depend on the directions: any pair gives the constant.
            let xi3 = self.settings.model.xi3(1.0, 1.0);
            self.phases = PhaseTables::build(&self.hf, xi3, wavelengths);
        }
        self
    }

    /// Bytes held by the phase tables of [`WaveBrdf::with_wavelengths`].
    #[must_use]
    pub fn phase_table_bytes(&self) -> usize {
        self.phases.as_ref().map_or(0, PhaseTables::memory_bytes)
    }

    /// The surface.
    #[must_use]
    pub fn heightfield(&self) -> &Heightfield {
        &self.surface
    }
    /// The settings.
    #[must_use]
    pub fn settings(&self) -> &WaveSettings {
        &self.settings
    }

    /// f_r(ω_i, ω_o) in 1/sr for one query with the number of kernels
    /// evaluated (0 for [`Optics::Grid`] and [`Optics::Fft`], which do not
    /// count them).
    pub fn eval_counted(&self, optics: Optics, q: &Query) -> Result<(f64, u64)> {
        q.validate()?;
        let t = TermConstants::new(q, &self.settings, self.hf.texel());
        Ok(match optics {
            Optics::Wave => {
                let mut f = [0.0];
                let n = self.pruned(q.center, &[t], &mut f);
                (f[0], n)
            }
            Optics::Brute => brute::eval(&self.hf, q.center, &t),
            Optics::Grid => {
                let (x, y) = (q.outgoing.x, q.outgoing.y);
                let f = self.eval_grid(q.center, q.incident, q.wavelength, &[x], &[y])?;
                (f[0], 0)
            }
            Optics::Fft => (
                self.eval_many(optics, q.center, q.incident, q.wavelength, &[q.outgoing])?[0],
                0,
            ),
        })
    }

    /// The pruned Gabor evaluator for the terms `t` (one a wavelength, one
    /// x_c and pair of directions), into `out`; the kernels evaluated.
    fn pruned(&self, center: [f64; 2], t: &[TermConstants], out: &mut [f64]) -> u64 {
        pruned::eval(&self.hf, &self.tree, center, t, out, self.phases.as_ref())
    }

    /// f_r(ω_i, ω_o) in 1/sr for one query.
    pub fn eval(&self, optics: Optics, q: &Query) -> Result<f64> {
        Ok(self.eval_counted(optics, q)?.0)
    }

    /// f_r for each of `queries`, in parallel, in their order. They are
    /// evaluated along a Hilbert curve over x_c rather than as given, so
    /// that queries near each other on the surface share cached leaves; each
    /// value is exactly [`WaveBrdf::eval`]'s. Fails with the error of the
    /// first invalid query.
    ///
    /// ```
    /// use waveglint::heightfield::Isotropic;
    /// use waveglint::optics::Direction;
    /// use waveglint::wave::{Optics, Query, WaveBrdf, WaveSettings};
    /// let hf = Isotropic::default().generate(64, 64, 1.0, 1)?;
    /// let brdf = WaveBrdf::new(&hf, WaveSettings::default())?;
    /// let query = |x: f64| Query {
    ///     center: [x, 32.0],
    ///     incident: Direction::from_xy(0.2, 0.1).unwrap(),
    ///     outgoing: Direction::from_xy(-0.2, -0.1).unwrap(),
    ///     wavelength: 0.5,
    /// };
    /// let queries: Vec<Query> = (0..64).map(|i| query(i as f64)).collect();
    /// let f = brdf.eval_batch(Optics::Wave, &queries)?;
    /// assert_eq!(f[5], brdf.eval(Optics::Wave, &queries[5])?);
    /// # Ok::<(), waveglint::Error>(())
    /// ```
    pub fn eval_batch(&self, optics: Optics, queries: &[Query]) -> Result<Vec<f64>> {
        for q in queries {
            q.validate()?;
        }
        let order = batch::locality_order(queries, self.hf.extent(), self.hf.texel());
        let sorted: Vec<Query> = order.par_iter().map(|&i| queries[i]).collect();
        let values = sorted
            .par_iter()
            .map(|q| self.eval(optics, q))
            .collect::<Result<Vec<f64>>>()?;
        let mut out = vec![0.0; queries.len()];
        for (&i, f) in order.iter().zip(values) {
            out[i] = f;
        }
        Ok(out)
    }

    /// f_r for many outgoing directions sharing x_c, ω_i and λ, in parallel.
    /// The FFT evaluator transforms the surface once for all of them.
    pub fn eval_many(
        &self,
        optics: Optics,
        center: [f64; 2],
        incident: Direction,
        wavelength: f64,
        outgoing: &[Direction],
    ) -> Result<Vec<f64>> {
        let query = |wo: Direction| Query {
            center,
            incident,
            outgoing: wo,
            wavelength,
        };
        query(incident).validate()?;
        Ok(match optics {
            Optics::Fft => fft::eval_many(
                &self.surface,
                &self.settings,
                center,
                incident,
                wavelength,
                outgoing,
            )?,
            Optics::Grid => outgoing
                .iter()
                .map(|&wo| self.eval(optics, &query(wo)))
                .collect::<Result<_>>()?,
            Optics::Wave | Optics::Brute => outgoing
                .par_iter()
                .map(|&wo| {
                    let t = TermConstants::new(&query(wo), &self.settings, self.hf.texel());
                    match optics {
                        Optics::Wave => {
                            let mut f = [0.0];
                            self.pruned(center, &[t], &mut f);
                            f[0]
                        }
                        _ => brute::eval(&self.hf, center, &t).0,
                    }
                })
                .collect(),
        })
    }

    /// Whether [`WaveBrdf::eval_grid`] applies
    /// ([`WaveSettings::evaluates_grids`]).
    #[must_use]
    pub fn evaluates_grids(&self) -> bool {
        self.settings.evaluates_grids()
    }

    /// f_r in 1/sr at every ω_o = (`xs[col]`, `ys[row]`) for one x_c, ω_i
    /// and λ, as `[row · xs.len() + col]`, 0 outside the unit disc. The
    /// terms are the brute-force evaluator's (every kernel of the 3σ_c disc,
    /// no pruning), and each factors into a part of the column and a part of
    /// the row, so all pixels are summed at once as one complex matrix
    /// product (`grid.rs`): [`Optics::Grid`]. An error for models where
    /// [`WaveBrdf::evaluates_grids`] is false.
    pub fn eval_grid(
        &self,
        center: [f64; 2],
        incident: Direction,
        wavelength: f64,
        xs: &[f64],
        ys: &[f64],
    ) -> Result<Vec<f64>> {
        Query {
            center,
            incident,
            outgoing: incident,
            wavelength,
        }
        .validate()?;
        if self.settings.kernel != GaborKernel::Linear {
            return Err(Error::invalid(format!(
                "grid evaluation needs linear kernels, not {}; use the wave evaluator",
                self.settings.kernel
            )));
        }
        if !self.evaluates_grids() {
            return Err(Error::invalid(format!(
                "grid evaluation needs a model whose reflection function does not depend on the directions (ohs, rohs), not {}",
                self.settings.model.name()
            )));
        }
        if !xs.iter().chain(ys).all(|v| v.is_finite()) {
            return Err(Error::invalid("grid directions must be finite"));
        }
        if xs.is_empty() || ys.is_empty() {
            return Ok(Vec::new());
        }
        let q = grid::GridQuery {
            center,
            incident,
            wavelength,
            xs,
            ys,
        };
        Ok(grid::eval(&self.hf, &self.settings, &q))
    }

    /// f_r(ω_i, ω_o) at each of `wavelengths` for one x_c and pair of
    /// directions. The Gabor evaluator prunes once, with the longest
    /// wavelength, and evaluates every wavelength on the survivors (paper §5);
    /// the result equals separate queries for each wavelength.
    pub fn eval_spectral(
        &self,
        optics: Optics,
        center: [f64; 2],
        incident: Direction,
        outgoing: Direction,
        wavelengths: &[f64],
    ) -> Result<Vec<f64>> {
        let queries: Vec<Query> = wavelengths
            .iter()
            .map(|&wavelength| Query {
                center,
                incident,
                outgoing,
                wavelength,
            })
            .collect();
        for q in &queries {
            q.validate()?;
        }
        let texel = self.hf.texel();
        Ok(match optics {
            Optics::Wave => {
                let t: Vec<TermConstants> = queries
                    .iter()
                    .map(|q| TermConstants::new(q, &self.settings, texel))
                    .collect();
                let mut f = vec![0.0; t.len()];
                if !t.is_empty() {
                    self.pruned(center, &t, &mut f);
                }
                f
            }
            _ => queries
                .iter()
                .map(|q| self.eval(optics, q))
                .collect::<Result<_>>()?,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A σ_c out of proportion to the texel is refused when the BRDF is
    /// built (σ_c = 1e5 µm on 1 µm texels took about 17 minutes a query);
    /// the limit counts the kernels of a subdivided surface.
    #[test]
    fn a_disc_of_too_many_kernels_is_refused() {
        let hf = Heightfield::flat(8, 8, 1.0).unwrap();
        let settings = |coherence| WaveSettings {
            coherence,
            ..WaveSettings::default()
        };
        for coherence in [1e4, 1e300] {
            let err = WaveBrdf::new(&hf, settings(coherence)).err().unwrap();
            assert!(err.to_string().contains("at most 4096"), "{err}");
        }
        // 2 · 3 σ_c / l = 4080 kernels: accepted; subdivided 2×2, refused.
        assert!(WaveBrdf::new(&hf, settings(680.0)).is_ok());
        assert!(WaveBrdf::subdivided(&hf, settings(680.0), 2).is_err());
    }
}
