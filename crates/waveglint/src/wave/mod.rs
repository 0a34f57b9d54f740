//! The BRDF of one coherence area (paper eqs. 1–4, 6) by three evaluators.
//!
//! - [`Optics::Wave`]: Gabor kernels, one per texel, with hierarchical pruning;
//! - [`Optics::Brute`]: the same terms over the whole 3σ_c disc, no
//!   directional pruning, in plain f64;
//! - [`Optics::Fft`]: the ground truth by FFT of the finely sampled surface.
//!
//! Whole lobes of OHS and R-OHS also have [`WaveBrdf::eval_grid`], the
//! brute-force terms summed for every pixel at once as a matrix product.

mod batch;
mod brute;
mod fft;
mod gabor;
mod hierarchy;
pub mod kernel_lobe;
pub(crate) mod lanes;
mod pruned;
mod query;
mod separable;

pub use fft::FFT_SPACING;
pub use hierarchy::{Hierarchy, BLOCK};
pub use kernel_lobe::KernelLobe;
pub use query::{Query, WaveSettings, CUT_SIGMAS};

use std::borrow::Cow;
use std::fmt;
use std::str::FromStr;

use rayon::prelude::*;

use crate::error::{Error, Result};
use crate::heightfield::Heightfield;
use crate::optics::Direction;
use pruned::PhaseTables;
use query::TermConstants;

/// The vector instructions the Gabor leaf loops run with on this CPU.
#[must_use]
pub fn simd_level() -> &'static str {
    lanes::Simd::detect().describe()
}

/// Which wave-optics evaluator answers a query.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Optics {
    /// Gabor kernels with pruning: the fast path.
    Wave,
    /// Gabor kernels without directional pruning: the oracle of the pruning.
    Brute,
    /// FFT of the sampled bicubic surface: the ground truth.
    Fft,
}

impl Optics {
    /// Every evaluator.
    pub const ALL: [Optics; 3] = [Optics::Wave, Optics::Brute, Optics::Fft];

    /// The name used on the command line.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Optics::Wave => "wave",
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
                    "unknown optics '{s}'; expected one of wave, brute, fft"
                ))
            })
    }
}

/// A heightfield prepared for BRDF queries: the surface, its pruning
/// hierarchy and the settings (model, σ_c).
pub struct WaveBrdf<'a> {
    /// The surface, as given: the FFT ground truth's.
    surface: &'a Heightfield,
    /// The grid the Gabor kernels sit on: the surface, or its subdivision.
    hf: Cow<'a, Heightfield>,
    tree: Hierarchy,
    settings: WaveSettings,
    /// Per-texel phase tables for the wavelengths of [`WaveBrdf::with_phase_tables`].
    phases: Option<PhaseTables>,
}

/// The most memory [`WaveBrdf::with_phase_tables`] spends on its tables.
pub const PHASE_TABLE_BUDGET: usize = 256 << 20;

/// [`WaveBrdf::with_wavelengths`] tables at most this many wavelengths: a
/// single one was measured faster with tables, eight slower.
pub const MAX_TABLED_WAVELENGTHS: usize = 1;

impl<'a> WaveBrdf<'a> {
    /// Builds the hierarchy of `hf` for queries with `settings`: one Gabor
    /// kernel per texel.
    pub fn new(hf: &'a Heightfield, settings: WaveSettings) -> Result<Self> {
        Self::subdivided(hf, settings, 1)
    }

    /// As [`WaveBrdf::new`] with n×n kernels per texel, placed on the bicubic
    /// interpolant (paper Fig. 7): more accurate on rough surfaces, where the
    /// phase turns by radians within a texel, at n² times the cost.
    pub fn subdivided(hf: &'a Heightfield, settings: WaveSettings, n: usize) -> Result<Self> {
        settings.validate()?;
        let kernels = match n {
            1 => Cow::Borrowed(hf),
            n => Cow::Owned(hf.subdivided(n)?),
        };
        let tree = Hierarchy::build(&kernels);
        Ok(Self {
            surface: hf,
            hf: kernels,
            tree,
            settings,
            phases: None,
        })
    }

    /// Prepares for queries at `wavelengths` (µm), e.g. the fixed samples of
    /// a renderer: [`WaveBrdf::with_phase_tables`] where the tables pay, that
    /// is for at most [`MAX_TABLED_WAVELENGTHS`] wavelengths; otherwise none
    /// (earlier tables dropped). Each wavelength adds 8 bytes a kernel that a query
    /// reads from wherever its x_c falls: with 8 wavelengths (72 MB for a
    /// 1024² surface) the memory traffic of a renderer's scattered queries
    /// cost more than the sine/cosine pairs saved (BENCHMARKS.md, "Phase
    /// tables / spans").
    #[must_use]
    pub fn with_wavelengths(self, wavelengths: &[f64]) -> Self {
        if wavelengths.len() <= MAX_TABLED_WAVELENGTHS {
            self.with_phase_tables(wavelengths)
        } else {
            self.with_phase_tables(&[])
        }
    }

    /// Tables, for models whose ξ3 does not depend on the directions (OHS
    /// and R-OHS, ξ3 = 2), every kernel's `e^{−i2πξ3H_k/λ}` at each of
    /// `wavelengths` (µm) and its slope, so that the Gabor evaluator factors
    /// each term's phase (PHYSICS.md, "Gabor kernels"; paper eqs. 7–17) into
    /// that table times row and column phasors of the query,
    /// `e^{−i2πψ̄·(m_k − x_c)/λ}`, and spends one exponential a kernel instead
    /// of an exponential and a sine/cosine pair. Results equal the untabled
    /// evaluator's to float rounding. Queries whose wavelengths are not all
    /// among these (compared exactly), and other models, take the untabled
    /// path. Nothing is tabled when the tables would exceed
    /// [`PHASE_TABLE_BUDGET`] (8 bytes a kernel, plus 8 a kernel and
    /// wavelength), or for invalid wavelengths, which no query accepts
    /// anyway. Replaces earlier tables.
    #[must_use]
    pub fn with_phase_tables(mut self, wavelengths: &[f64]) -> Self {
        self.phases = None;
        let valid: Vec<f64> = wavelengths
            .iter()
            .copied()
            .filter(|l| l.is_finite() && *l > 0.0)
            .collect();
        let constant_xi3 = !self.settings.model.depends_on_directions();
        if constant_xi3
            && !valid.is_empty()
            && PhaseTables::bytes_for(&self.hf, valid.len()) <= PHASE_TABLE_BUDGET
        {
            // ξ3 does not depend on the directions: any pair gives the constant.
            let xi3 = self.settings.model.xi3(1.0, 1.0);
            self.phases = Some(PhaseTables::build(&self.hf, xi3, &valid));
        }
        self
    }

    /// The wavelengths tabled (empty if none).
    #[must_use]
    pub fn tabled_wavelengths(&self) -> &[f64] {
        self.phases.as_ref().map_or(&[], |p| p.wavelengths())
    }

    /// Bytes held by the phase tables.
    #[must_use]
    pub fn phase_table_bytes(&self) -> usize {
        self.phases.as_ref().map_or(0, PhaseTables::memory_bytes)
    }

    /// The surface.
    #[must_use]
    pub fn heightfield(&self) -> &Heightfield {
        self.surface
    }
    /// The settings.
    #[must_use]
    pub fn settings(&self) -> &WaveSettings {
        &self.settings
    }
    /// The pruning hierarchy.
    #[must_use]
    pub fn hierarchy(&self) -> &Hierarchy {
        &self.tree
    }

    /// f_r(ω_i, ω_o) in 1/sr for one query by the Gabor evaluator, pruned
    /// ([`Optics::Wave`]) or not ([`Optics::Brute`]), with the number of
    /// kernels evaluated. For [`Optics::Fft`] use [`WaveBrdf::eval_many`].
    pub fn eval_counted(&self, optics: Optics, q: &Query) -> Result<(f64, u64)> {
        q.validate()?;
        let t = TermConstants::new(q, &self.settings, self.hf.texel());
        Ok(match optics {
            Optics::Wave => {
                let mut f = [0.0];
                let n = pruned::eval(
                    &self.hf,
                    &self.tree,
                    q.center,
                    &[t],
                    &mut f,
                    self.phases.as_ref(),
                );
                (f[0], n)
            }
            Optics::Brute => brute::eval(&self.hf, q.center, &t),
            Optics::Fft => (
                self.eval_many(optics, q.center, q.incident, q.wavelength, &[q.outgoing])?[0],
                0,
            ),
        })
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
                self.surface,
                &self.settings,
                center,
                incident,
                wavelength,
                outgoing,
            ),
            _ => outgoing
                .par_iter()
                .map(|&wo| {
                    let q = query(wo);
                    let t = TermConstants::new(&q, &self.settings, self.hf.texel());
                    match optics {
                        Optics::Wave => {
                            let mut f = [0.0];
                            pruned::eval(
                                &self.hf,
                                &self.tree,
                                center,
                                &[t],
                                &mut f,
                                self.phases.as_ref(),
                            );
                            f[0]
                        }
                        _ => brute::eval(&self.hf, center, &t).0,
                    }
                })
                .collect(),
        })
    }

    /// Whether [`WaveBrdf::eval_grid`] applies: the model's reflection
    /// function R(s) is the same for every pair of directions (OHS, R-OHS).
    #[must_use]
    pub fn evaluates_grids(&self) -> bool {
        !self.settings.model.depends_on_directions()
    }

    /// f_r in 1/sr at every ω_o = (`xs[col]`, `ys[row]`) for one x_c, ω_i
    /// and λ, as `[row · xs.len() + col]`, 0 outside the unit disc. The
    /// terms are the brute-force evaluator's (every kernel of the 3σ_c disc,
    /// no pruning), and each factors into a part of the column and a part of
    /// the row, so all pixels are summed at once as one complex matrix
    /// product (`separable.rs`). An error for models where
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
        let q = separable::GridQuery {
            center,
            incident,
            wavelength,
            xs,
            ys,
        };
        Ok(separable::eval(&self.hf, &self.settings, &q))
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
                    pruned::eval(
                        &self.hf,
                        &self.tree,
                        center,
                        &t,
                        &mut f,
                        self.phases.as_ref(),
                    );
                }
                f
            }
            _ => {
                let mut f = Vec::with_capacity(queries.len());
                for q in &queries {
                    f.push(self.eval(optics, q)?);
                }
                f
            }
        })
    }
}
