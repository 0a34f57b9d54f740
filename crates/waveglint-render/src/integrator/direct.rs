//! `direct`: direct illumination only, by emitter and BSDF sampling
//! combined by MIS, as Mitsuba 3's.
//!
//! | parameter       | type    | default         | meaning |
//! |-----------------|---------|-----------------|---------|
//! | shading_samples | integer | 1               | sets both counts below |
//! | emitter_samples | integer | shading_samples | emitter samples per camera sample (0: none, and no point light either) |
//! | bsdf_samples    | integer | shading_samples | BSDF samples per camera sample |
//! | hide_emitters   | boolean | false           | camera rays look through area emitters and do not see the environment |
//!
//! Point-like emitters are component 1 ([`super::point`]); the rest of the
//! direct light, and the emitters seen directly, are component 3. The MIS
//! weights are Mitsuba's: the power heuristic on the densities scaled by
//! each technique's share of the samples.

use crate::bsdf::Lobe;
use crate::error::Result;
use crate::integrator::power_heuristic;
use crate::prepared::PreparedScene;
use crate::ray::Ray;
use crate::sampler::SampleStream;
use crate::spectrum::SampledSpectrum;

/// The `direct` integrator's parameters.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Direct {
    pub emitter_samples: u32,
    pub bsdf_samples: u32,
    pub hide_emitters: bool,
}

impl Default for Direct {
    fn default() -> Self {
        Self {
            emitter_samples: 1,
            bsdf_samples: 1,
            hide_emitters: false,
        }
    }
}

impl Direct {
    /// Component 3 (other_light) along a camera ray.
    pub(crate) fn trace(
        &self,
        ps: &PreparedScene,
        ray: Ray,
        s: &mut SampleStream,
    ) -> Result<SampledSpectrum> {
        let mut other = SampledSpectrum::zero(ps.wavelengths.len());
        let Some(hit) = ps.intersect(&ray, self.hide_emitters) else {
            if !self.hide_emitters {
                for &i in &ps.infinite {
                    if let Some(l) = ps.emitters[i].eval_infinite(ray.d) {
                        other += l;
                    }
                }
            }
            return Ok(other);
        };
        if let Some(i) = ps.emitter_at(&hit) {
            if let Some(l) = ps.emitters[i].eval_surface(hit.ng, -ray.d) {
                other += l;
            }
        }
        let Some(sh) = ps.shade(hit, ray.d) else {
            return Ok(other);
        };
        if ps.other.is_empty() {
            return Ok(other);
        }
        let p = sh.hit.p;
        let n_other = ps.other.len() as f64;
        let (ne, nb) = (
            f64::from(self.emitter_samples),
            f64::from(self.bsdf_samples),
        );
        let (frac_e, frac_b) = (ne / (ne + nb), nb / (ne + nb));
        if sh.bsdf.flags().is_smooth() {
            for _ in 0..self.emitter_samples {
                let pick = ((s.next_1d() * n_other) as usize).min(ps.other.len() - 1);
                let u = s.next_2d();
                let Some(ds) = ps.emitters[ps.other[pick]].sample_direction(p, u) else {
                    continue;
                };
                let wi = sh.frame.to_local(ds.wi);
                let pdf = ds.pdf / n_other;
                if !sh.admits(ds.wi, wi) || pdf.is_nan() || pdf <= 0.0 || ds.radiance.is_black() {
                    continue;
                }
                // The BSDF before the shadow ray, as in `path.rs`.
                let (f, bsdf_pdf) = sh.eval_pdf(wi, Lobe::Kernels)?;
                if f.is_black() || !ps.unoccluded(p, sh.ng, ds.wi, ds.distance) {
                    continue;
                }
                let w = power_heuristic(pdf * frac_e, bsdf_pdf * frac_b) / ne;
                other += f * ds.radiance * (wi.z.abs() * w / pdf);
            }
        }
        for _ in 0..self.bsdf_samples {
            let u = [s.next_1d(), s.next_1d(), s.next_1d(), s.next_1d()];
            let Some(bs) = sh.sample(u) else {
                continue;
            };
            let wi = sh.frame.to_world(bs.wi);
            if !sh.admits(wi, bs.wi) {
                continue;
            }
            let next = ps.spawn(p, sh.ng, wi);
            let weight = bs.weight() / nb;
            // Each emitter the ray meets, weighted against sampling that emitter.
            let mis = |emitter_pdf: f64| {
                if bs.is_delta() {
                    1.0
                } else {
                    power_heuristic(bs.pdf * frac_b, emitter_pdf / n_other * frac_e)
                }
            };
            match ps.intersect(&next, false) {
                Some(h) => {
                    if let Some(i) = ps.emitter_at(&h) {
                        let e = &ps.emitters[i];
                        if let Some(l) = e.eval_surface(h.ng, -wi) {
                            other += weight * l * mis(e.pdf_direction(p, wi, Some((h.p, h.ng))));
                        }
                    }
                }
                None => {
                    for &i in &ps.infinite {
                        if let Some((l, pdf)) = ps.emitters[i].eval_infinite_pdf(wi) {
                            other += weight * l * mis(pdf);
                        }
                    }
                }
            }
        }
        Ok(other)
    }
}
