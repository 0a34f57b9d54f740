//! The Gaussian lobe of a surface's Gabor kernels as a BSDF lobe (paper §5,
//! "Importance sampling"), shared by `wave` and `glint`: what light other
//! than direct point light sees on those surfaces, and what their samples
//! are drawn from.

use std::cell::RefCell;
use std::sync::atomic::{AtomicU64, Ordering};

use glam::{DVec2, DVec3};
use waveglint::wave::{KernelLobe, KernelSubset, WaveSettings};
use waveglint::Heightfield;

use super::{BsdfFlags, BsdfSample, FresnelSpectrum};
use crate::bsdf::wave::{cos_d, direction, MIN_COSINE};
use crate::error::Result;
use crate::spectrum::Wavelengths;

/// The kernels the kernel lobe draws by default at a vertex (the `lobe_kernels`
/// parameter of `wave` and `glint`).
pub const DEFAULT_DRAWN: usize = 8;

/// [`KernelLobe`] at the render's lobe wavelength, with ω_o (towards the
/// viewer) as its given direction: the whole sum, or (`drawn` > 0) the
/// [`KernelSubset`] of `drawn` kernels drawn at each x_c.
///
/// A vertex's subset is drawn from a hash of its x_c and ω_o, so that
/// its sample, its emitter samples' densities and its BSDF density agree
/// without a random number passed to each: the same vertex, the same
/// kernels. Over the continuous x_c of a pixel's samples the hash's points
/// are uniform, so the subsets' mean is the lobe (docs/kernel-lobe.md,
/// "Drawn kernels").
///
/// Without a lobe (`PrepareContext::kernel_lobes` false: no light in the
/// render asks for it) f and the density are 0 and nothing is sampled.
pub(crate) struct Kernels<'s> {
    lobe: Option<KernelLobe<'s>>,
    wavelength: f64,
    drawn: usize,
    /// Tells this lobe's subsets apart in the per-thread cache.
    id: u64,
}

impl<'s> Kernels<'s> {
    pub fn new(
        hf: &'s Heightfield,
        settings: WaveSettings,
        wl: &Wavelengths,
        drawn: usize,
        build: bool,
    ) -> Result<Self> {
        static NEXT_ID: AtomicU64 = AtomicU64::new(0);
        Ok(Self {
            lobe: build.then(|| KernelLobe::new(hf, settings)).transpose()?,
            wavelength: wl.lobe_wavelength(),
            drawn,
            id: NEXT_ID.fetch_add(1, Ordering::Relaxed),
        })
    }

    /// Calls `f` with the subset at x_c = `center` for ω_o = `wo` (None for
    /// invalid input), drawn once a vertex: the last one is kept per thread.
    fn with_subset<R>(
        &self,
        lobe: &KernelLobe,
        center: [f64; 2],
        wo: DVec3,
        f: impl FnOnce(Option<&KernelSubset>) -> R,
    ) -> R {
        let key = [center[0], center[1], wo.x, wo.y, wo.z].map(f64::to_bits);
        SUBSET.with_borrow_mut(|last| {
            if !matches!(last, Some(l) if l.lobe == self.id && l.key == key) {
                // Not of the id: a frame draws the same kernels in any run.
                let h = mix(key.iter().fold(0, |h, &k| mix(h ^ k)));
                let u = [unit(h), unit(mix(h))];
                let subset = lobe.draw(center, direction(wo), self.wavelength, self.drawn, u);
                *last = Some(LastSubset {
                    lobe: self.id,
                    key,
                    subset,
                });
            }
            f(last.as_ref().and_then(|l| l.subset.as_ref()))
        })
    }

    /// The lobe's f(ω_i, ω_o) at x_c, in 1/sr (= its density p(ψ̄)).
    pub fn f(&self, center: [f64; 2], wi: DVec3, wo: DVec3) -> f64 {
        let Some(lobe) = &self.lobe else {
            return 0.0;
        };
        if wi.z <= MIN_COSINE || wo.z <= MIN_COSINE {
            return 0.0;
        }
        if self.drawn > 0 {
            let density = |s: Option<&KernelSubset>| s.map_or(0.0, |s| s.density(direction(wi)));
            return self.with_subset(lobe, center, wo, density);
        }
        lobe.density(center, direction(wo), direction(wi), self.wavelength)
    }

    /// ω_i drawn for ω_o and its f (the density of ψ̄): from the whole lobe
    /// by `u` ([`KernelLobe::sample`]), or from the vertex's subset by `u[0]`
    /// (the kernel), `u[2]` and `u[3]` ([`KernelSubset::sample`]).
    pub fn sample(&self, center: [f64; 2], wo: DVec3, u: [f64; 4]) -> Option<(DVec3, f64)> {
        let lobe = self.lobe.as_ref()?;
        if wo.z <= MIN_COSINE {
            return None;
        }
        let d = if self.drawn > 0 {
            self.with_subset(lobe, center, wo, |s| s?.sample([u[0], u[2], u[3]]))?
        } else {
            lobe.sample(center, direction(wo), self.wavelength, u)?
        };
        let wi = DVec3::new(d.x, d.y, d.z);
        let f = self.f(center, wi, wo);
        (f > 0.0).then_some((wi, f))
    }

    /// A BSDF sample of `wave` or `glint` from this lobe: ω_i drawn for ω_o
    /// (a kernel picked by its weight, then its directional Gaussian, paper
    /// §5), with f = F(θ_d) times the lobe, so that the weight is F.
    pub fn sample_bsdf(
        &self,
        center: [f64; 2],
        wo: DVec3,
        u: [f64; 4],
        fresnel: &FresnelSpectrum,
        uv: DVec2,
    ) -> Option<BsdfSample> {
        let (wi, f) = self.sample(center, wo, u)?;
        Some(BsdfSample {
            wi,
            f: fresnel.eval(cos_d(wi, wo), uv) * f,
            pdf: f * wi.z,
            flags: BsdfFlags::GLOSSY,
        })
    }

    /// The density of [`Kernels::sample`] per solid angle of ω_i: p(ψ̄) cos θ_i
    /// (dψ̄ = cos θ_i dω_i).
    pub fn pdf(&self, center: [f64; 2], wi: DVec3, wo: DVec3) -> f64 {
        self.f_pdf(center, wi, wo).1
    }

    /// [`Kernels::f`] and [`Kernels::pdf`] from one evaluation of the sum.
    pub fn f_pdf(&self, center: [f64; 2], wi: DVec3, wo: DVec3) -> (f64, f64) {
        let f = self.f(center, wi, wo);
        (f, f * wi.z.max(0.0))
    }
}

/// The last subset drawn on a thread, and what it was drawn for.
struct LastSubset {
    /// The [`Kernels::id`] of its lobe.
    lobe: u64,
    /// x_c and ω_o, as bits.
    key: [u64; 5],
    subset: Option<KernelSubset>,
}

thread_local! {
    static SUBSET: RefCell<Option<LastSubset>> = const { RefCell::new(None) };
}

/// SplitMix64's finaliser: a 64-bit mix whose outputs are uniform.
fn mix(mut h: u64) -> u64 {
    h = (h ^ (h >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    h = (h ^ (h >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    h ^ (h >> 31)
}

/// The top 53 bits of `h` as a number in [0, 1).
fn unit(h: u64) -> f64 {
    (h >> 11) as f64 / (1u64 << 53) as f64
}
