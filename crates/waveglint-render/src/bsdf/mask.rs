//! `mask`: a surface only partly there (leaves cut out of a card): where it
//! is transparent, light passes straight through.
//!
//! | parameter | type  | default | meaning                                        |
//! |-----------|-------|---------|------------------------------------------------|
//! | opacity   | float | 0.5     | α in [0, 1]: the share of the nested bsdf      |
//! | (nested)  | bsdf  | —       | exactly one: what the opaque part is (it may be `twosided`) |
//!
//! `f = α f_nested`, plus a "null" delta of weight 1 − α straight through
//! (ω_i = −ω_o, from both sides, without bending or colouring the light),
//! as Mitsuba 3's `mask`. A sample takes the nested BSDF's with probability
//! α (its density scaled by α) and the null lobe otherwise. Shadow rays do
//! not pass the mask (as in Mitsuba's `path` and `direct`): light through
//! its transparent part is found by continuing paths.

use glam::{DVec2, DVec3};

use super::{BsdfFlags, BsdfSample, Lobe, Material, PrepareContext, Prepared};
use crate::error::Result;
use crate::spectrum::SampledSpectrum;

/// A mask over a nested BSDF.
#[derive(Clone, Debug, PartialEq)]
pub struct Mask {
    pub opacity: f64,
    pub nested: Box<Material>,
}

impl Mask {
    pub(super) fn prepare<'s>(&'s self, ctx: &PrepareContext<'_, 's>) -> Result<MaskBsdf<'s>> {
        Ok(MaskBsdf {
            opacity: self.opacity,
            nested: Box::new(self.nested.bsdf.prepare(ctx)?),
            nested_two_sided: self.nested.two_sided,
            len: ctx.wavelengths.len(),
        })
    }
}

/// A mask at the render's wavelengths.
pub struct MaskBsdf<'s> {
    opacity: f64,
    nested: Box<Prepared<'s>>,
    nested_two_sided: bool,
    /// The render's wavelength count.
    len: usize,
}

/// z mirrored: the nested BSDF's view of a direction from its back.
fn flip(w: DVec3) -> DVec3 {
    DVec3::new(w.x, w.y, -w.z)
}

impl MaskBsdf<'_> {
    /// The nested BSDF's flags, with the null lobe's.
    #[must_use]
    pub fn flags(&self) -> BsdfFlags {
        self.nested.flags() | BsdfFlags::DELTA | BsdfFlags::TRANSMISSION | BsdfFlags::NULL
    }

    /// The nested BSDF's η_t/η_i from ω_o's side (the null lobe's is 1).
    #[must_use]
    pub fn eta(&self, wo: DVec3) -> f64 {
        match self.nested_side(wo) {
            Some(false) => self.nested.eta(wo),
            Some(true) => self.nested.eta(flip(wo)),
            None => 1.0,
        }
    }

    /// How the nested BSDF sees ω_o: as is, mirrored (a `twosided` one seen
    /// from behind), or not at all (a one-sided one from behind: black).
    fn nested_side(&self, wo: DVec3) -> Option<bool> {
        if wo.z >= 0.0 || self.nested.both_sides() {
            Some(false)
        } else if self.nested_two_sided {
            Some(true)
        } else {
            None
        }
    }

    /// α f_nested(ω_i, ω_o).
    pub fn eval(&self, wi: DVec3, wo: DVec3, uv: DVec2, lobe: Lobe) -> Result<SampledSpectrum> {
        Ok(match self.nested_side(wo) {
            Some(false) => self.nested.eval(wi, wo, uv, lobe)? * self.opacity,
            Some(true) => self.nested.eval(flip(wi), flip(wo), uv, lobe)? * self.opacity,
            None => SampledSpectrum::zero(self.len),
        })
    }

    /// The nested BSDF's sample with probability α (`u[0]` chooses and is
    /// rescaled for the nested draw), the null lobe −ω_o otherwise.
    #[must_use]
    pub fn sample(&self, wo: DVec3, uv: DVec2, u: [f64; 4]) -> Option<BsdfSample> {
        if wo.z == 0.0 {
            return None;
        }
        if u[0] < self.opacity {
            let flipped = self.nested_side(wo)?;
            let v = [u[0] / self.opacity, u[1], u[2], u[3]];
            let w = if flipped { flip(wo) } else { wo };
            let mut s = self.nested.sample(w, uv, v)?;
            if flipped {
                s.wi = flip(s.wi);
            }
            s.f *= self.opacity;
            s.pdf *= self.opacity;
            return Some(s);
        }
        let t = 1.0 - self.opacity;
        Some(BsdfSample {
            wi: -wo,
            f: SampledSpectrum::splat(self.len, t / wo.z.abs()),
            pdf: t,
            flags: BsdfFlags::DELTA | BsdfFlags::TRANSMISSION | BsdfFlags::NULL,
        })
    }

    /// α times the nested BSDF's density.
    #[must_use]
    pub fn pdf(&self, wi: DVec3, wo: DVec3, uv: DVec2) -> f64 {
        match self.nested_side(wo) {
            Some(false) => self.opacity * self.nested.pdf(wi, wo, uv),
            Some(true) => self.opacity * self.nested.pdf(flip(wi), flip(wo), uv),
            None => 0.0,
        }
    }
}
