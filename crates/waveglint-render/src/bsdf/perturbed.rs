//! A nested BSDF evaluated in a tilted shading frame: what `normalmap` and
//! `bumpmap` share, as Mitsuba 3 evaluates them.
//!
//! With F the tilted frame (in the shading frame's coordinates), ω' = F
//! applied to ω for ω_i and ω_o, and the nested BSDF f_n:
//!
//! - a direction ω_i on the other side of the tilted surface than of the
//!   shading frame (ω_i.z · ω_i'.z ≤ 0) has f = 0 and pdf = 0;
//! - `f cos θ_i = f_n(ω_i', ω_o') cos θ_i' · S`, so f is f_n times
//!   |cos θ_i'| / |cos θ_i| (Mitsuba's `eval` holds the foreshortening of
//!   the frame it evaluates in), with S Estevez et al.'s shadowing term for
//!   the bump terminator, `2 / (1 + √(1 + α² tan² θ_i))`, α² = min(⅛ tan²
//!   θ_n, 1) of the tilted normal n;
//! - a sample is the nested one's, ω_i turned back, its weight times S;
//!   the pdf is the nested one's.

use glam::{DVec2, DVec3};

use super::{bumpmap, normalmap, BsdfFlags, BsdfSample, Lobe, Prepared};
use crate::error::Result;
use crate::frame::Frame;
use crate::spectrum::SampledSpectrum;
use crate::texture::Texture;

/// The surface's ∂p/∂u, ∂p/∂v and geometric normal (on ω_o's side) in the
/// shading frame: what a bump map's frame depends on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Geometry {
    pub dpdu: DVec3,
    pub dpdv: DVec3,
    pub ng: DVec3,
}

impl Geometry {
    /// A unit square's: ∂p/∂u = x, ∂p/∂v = y, the normal z (the geometry
    /// [`Prepared::eval`] assumes).
    pub const FLAT: Self = Self {
        dpdu: DVec3::X,
        dpdv: DVec3::Y,
        ng: DVec3::Z,
    };
}

/// How the frame is tilted.
pub enum Tilt {
    /// By a normal map's colours.
    Normal(Texture),
    /// By the gradient of `scale` times a height.
    Bump { height: Texture, scale: f64 },
}

/// A nested BSDF in a tilted frame, prepared.
pub struct PerturbedBsdf<'s> {
    pub(super) tilt: Tilt,
    pub(super) nested: Box<Prepared<'s>>,
    /// The render's wavelength count.
    pub(super) len: usize,
}

/// The shadowing term S for the tilted normal `n` and ω_i (shading frame).
fn shadowing(n: DVec3, wi: DVec3) -> f64 {
    let tan2 = |v: DVec3| (1.0 - v.z * v.z).max(0.0) / (v.z * v.z);
    let alpha2 = (0.125 * tan2(n)).min(1.0);
    if alpha2 == 0.0 {
        return 1.0;
    }
    2.0 / (1.0 + (1.0 + alpha2 * tan2(wi)).sqrt())
}

impl PerturbedBsdf<'_> {
    /// The nested BSDF's flags.
    #[must_use]
    pub fn flags(&self) -> BsdfFlags {
        self.nested.flags()
    }

    /// The tilted frame at `uv` for ω_o = `wo`.
    #[must_use]
    pub fn frame(&self, wo: DVec3, uv: DVec2, geo: &Geometry) -> Frame {
        match &self.tilt {
            Tilt::Normal(map) => normalmap::frame(map, uv, wo),
            Tilt::Bump { height, scale } => bumpmap::frame(height, *scale, uv, wo, geo),
        }
    }

    /// f(ω_i, ω_o): the nested BSDF's in the tilted frame, rescaled to the
    /// shading frame's foreshortening and shadowed.
    pub fn eval(
        &self,
        wi: DVec3,
        wo: DVec3,
        uv: DVec2,
        geo: &Geometry,
        lobe: Lobe,
    ) -> Result<SampledSpectrum> {
        let f = self.frame(wo, uv, geo);
        let wi_t = f.to_local(wi);
        if wi.z * wi_t.z <= 0.0 {
            return Ok(SampledSpectrum::zero(self.len));
        }
        let f_nested = self.nested.eval(wi_t, f.to_local(wo), uv, lobe)?;
        Ok(f_nested * (wi_t.z.abs() / wi.z.abs() * shadowing(f.n, wi)))
    }

    /// The nested BSDF's sample in the tilted frame, turned back; None where
    /// it ends on the other side of the shading frame.
    #[must_use]
    pub fn sample(&self, wo: DVec3, uv: DVec2, u: [f64; 4], geo: &Geometry) -> Option<BsdfSample> {
        let f = self.frame(wo, uv, geo);
        let mut s = self.nested.sample(f.to_local(wo), uv, u)?;
        let wi = f.to_world(s.wi);
        if wi.z * s.wi.z <= 0.0 {
            return None;
        }
        s.f *= s.wi.z.abs() / wi.z.abs() * shadowing(f.n, wi);
        s.wi = wi;
        Some(s)
    }

    /// The nested BSDF's density in the tilted frame (rotations keep solid
    /// angle).
    #[must_use]
    pub fn pdf(&self, wi: DVec3, wo: DVec3, uv: DVec2, geo: &Geometry) -> f64 {
        let f = self.frame(wo, uv, geo);
        let wi_t = f.to_local(wi);
        if wi.z * wi_t.z <= 0.0 {
            return 0.0;
        }
        self.nested.pdf(wi_t, f.to_local(wo), uv)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bsdf::{Bsdf, ConductorFresnel, Diffuse, Distribution, Ior, Microfacet};
    use crate::bsdf::{PrepareContext, RoughConductor};
    use crate::integrator::SurfaceOptics;
    use crate::spectrum::{Upsampler, Wavelengths};

    /// A flat normal map (0.5, 0.5, 1) and a constant bump map evaluate,
    /// sample and weigh exactly as their nested BSDF.
    #[test]
    fn flat_maps_change_nothing() {
        let wl = Wavelengths::Single(0.55);
        let up = Upsampler::new(&wl);
        let ctx = PrepareContext {
            wavelengths: &wl,
            upsampler: &up,
            optics: SurfaceOptics::Wave,
            surfaces: &[],
            kernel_lobes: true,
        };
        let nested = [
            Bsdf::Diffuse(Diffuse {
                reflectance: DVec3::new(0.3, 0.5, 0.7).into(),
            }),
            Bsdf::RoughConductor(RoughConductor {
                microfacet: Microfacet {
                    distribution: Distribution::Ggx,
                    alpha_u: 0.3,
                    alpha_v: 0.3,
                },
                alpha: None,
                fresnel: ConductorFresnel {
                    ior: Ior::Perfect,
                    specular_reflectance: DVec3::ONE.into(),
                },
            }),
        ];
        let geo = Geometry {
            dpdu: DVec3::new(2.0, 0.0, 0.1),
            dpdv: DVec3::new(0.3, 1.5, -0.2),
            ng: DVec3::new(0.1, 0.0, 1.0).normalize(),
        };
        let uv = DVec2::new(0.3, 0.7);
        let wo = DVec3::new(0.3, -0.2, 0.9).normalize();
        for b in &nested {
            let base = b.prepare(&ctx).unwrap();
            for tilt in [
                Tilt::Normal(Texture::Constant(DVec3::new(0.5, 0.5, 1.0))),
                Tilt::Bump {
                    height: Texture::Constant(DVec3::splat(0.4)),
                    scale: 3.0,
                },
            ] {
                let p = PerturbedBsdf {
                    tilt,
                    nested: Box::new(b.prepare(&ctx).unwrap()),
                    len: 1,
                };
                let mut compared = 0;
                for k in 0..50 {
                    let u = [0.1 + 0.017 * f64::from(k), 0.5, 0.02 * f64::from(k), 0.7];
                    let (s, t) = match (base.sample(wo, uv, u), p.sample(wo, uv, u, &geo)) {
                        (Some(s), Some(t)) => (s, t),
                        (None, None) => continue,
                        other => panic!("one draw failed: {other:?}"),
                    };
                    assert!((s.wi - t.wi).length() < 1e-12);
                    assert!((s.pdf - t.pdf).abs() <= 1e-12 * s.pdf);
                    let want = base.eval(s.wi, wo, uv, Lobe::Kernels).unwrap().get(0);
                    let got = p.eval(s.wi, wo, uv, &geo, Lobe::Kernels).unwrap().get(0);
                    assert!(
                        (want - got).abs() <= 1e-12 * want.max(1.0),
                        "{want} vs {got}"
                    );
                    assert!((base.pdf(s.wi, wo, uv) - p.pdf(s.wi, wo, uv, &geo)).abs() < 1e-12);
                    compared += 1;
                }
                assert!(compared >= 40, "{compared} draws compared");
            }
        }
    }

    /// The shadowing term is 1 for the untilted normal, below 1 for a
    /// tilted one at grazing ω_i.
    #[test]
    fn shadowing_term() {
        assert_eq!(shadowing(DVec3::Z, DVec3::new(0.99, 0.0, 0.141)), 1.0);
        let n = DVec3::new(0.5, 0.0, 0.8).normalize();
        let s = shadowing(n, DVec3::new(0.99, 0.0, 0.141).normalize());
        assert!(s > 0.5 && s < 0.99, "{s}");
    }
}
