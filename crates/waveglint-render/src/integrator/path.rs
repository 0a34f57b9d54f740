//! `path`: a unidirectional path tracer with next-event estimation and
//! multiple importance sampling, as Mitsuba 3's.
//!
//! | parameter     | type    | default | meaning |
//! |---------------|---------|---------|---------|
//! | max_depth     | integer | −1      | the longest path, in segments (−1: unbounded); 1 shows only emitters seen directly, 2 direct light, and so on |
//! | rr_depth      | integer | 5       | the depth from which Russian roulette may end a path |
//! | hide_emitters | boolean | false   | camera rays look through area emitters and do not see the environment |
//!
//! At every vertex: the emission a BSDF-sampled ray meets (weighted by MIS
//! against emitter sampling of the previous vertex), one emitter sample
//! among the non-delta emitters (weighted against BSDF sampling), every
//! delta emitter from the second vertex on (component 2; at the first
//! vertex it is component 1, [`super::point`]), then a BSDF sample to go on.
//! Russian roulette after `rr_depth` vertices continues with probability
//! min(max_λ throughput · η², 0.95), as Mitsuba's, η the product of the
//! relative IORs the path has refracted into (so that the 1/η² of radiance
//! entering glass does not end paths there early).
//!
//! A sampled direction goes on to either side: reflected, or transmitted
//! (refracted by a dielectric, or straight through a mask's or a thin
//! pane's null lobe, which counts as a vertex as in Mitsuba) where the BSDF
//! transmits and the geometric normal agrees ([`Shading::admits`]); emitter
//! samples likewise.
//!
//! [`Shading::admits`]: crate::prepared::Shading::admits

use crate::bsdf::Lobe;
use crate::error::Result;
use crate::integrator::power_heuristic;
use crate::prepared::PreparedScene;
use crate::ray::Ray;
use crate::sampler::SampleStream;
use crate::spectrum::SampledSpectrum;

/// The `path` integrator's parameters.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Path {
    /// −1 for unbounded.
    pub max_depth: i64,
    pub rr_depth: u32,
    pub hide_emitters: bool,
}

impl Default for Path {
    fn default() -> Self {
        Self {
            max_depth: -1,
            rr_depth: 5,
            hide_emitters: false,
        }
    }
}

impl Path {
    /// Components 2 (point_indirect) and 3 (other_light) along a camera ray.
    pub(crate) fn trace(
        &self,
        ps: &PreparedScene,
        camera: Ray,
        s: &mut SampleStream,
    ) -> Result<(SampledSpectrum, SampledSpectrum)> {
        let n = ps.wavelengths.len();
        let mut point = SampledSpectrum::zero(n);
        let mut other = SampledSpectrum::zero(n);
        let max_depth = u64::try_from(self.max_depth).unwrap_or(u64::MAX);
        if max_depth == 0 {
            return Ok((point, other));
        }
        let n_other = ps.other.len() as f64;
        // The non-delta emitter that `u` picks, uniformly.
        let pick_other = |u: f64| ((u * n_other) as usize).min(ps.other.len() - 1);
        let mut beta = SampledSpectrum::splat(n, 1.0);
        let mut ray = camera;
        // The previous vertex: its position, and its BSDF sample's density
        // (None for a delta lobe, or the camera).
        let mut prev: Option<(glam::DVec3, f64)> = None;
        let mut depth: u64 = 0;
        // η_t/η_i multiplied along the path's refractions.
        let mut eta = 1.0;
        loop {
            let hit = ps.intersect(&ray, depth == 0 && self.hide_emitters);
            let mis = |emitter_pdf: f64| match prev {
                Some((_, bsdf_pdf)) => power_heuristic(bsdf_pdf, emitter_pdf / n_other),
                None => 1.0,
            };
            let Some(hit) = hit else {
                if !(depth == 0 && self.hide_emitters) {
                    for &i in &ps.infinite {
                        if let Some((l, pdf)) = ps.emitters[i].eval_infinite_pdf(ray.d) {
                            other += beta * l * mis(pdf);
                        }
                    }
                }
                break;
            };
            if let Some(i) = ps.emitter_at(&hit) {
                let e = &ps.emitters[i];
                if let Some(l) = e.eval_surface(hit.ng, -ray.d) {
                    let pdf = prev.map_or(0.0, |(p, _)| {
                        e.pdf_direction(p, ray.d, Some((hit.p, hit.ng)))
                    });
                    other += beta * l * mis(pdf);
                }
            }
            if depth + 1 >= max_depth {
                break;
            }
            // The emitter sample below (where the BSDF has a smooth lobe) draws
            // its numbers next; its first read is started while the vertex is
            // shaded.
            if !ps.other.is_empty() {
                ps.emitters[ps.other[pick_other(s.peek(1))]]
                    .prefetch_sample([s.peek(2), s.peek(3)]);
            }
            let Some(sh) = ps.shade(hit, ray.d) else {
                break;
            };
            let p = sh.hit.p;
            if sh.bsdf.flags().is_smooth() {
                // Delta emitters, from the second vertex on.
                if depth >= 1 {
                    for &i in &ps.delta {
                        let Some(ds) = ps.emitters[i].sample_direction(p, [0.5, 0.5]) else {
                            continue;
                        };
                        let wi = sh.frame.to_local(ds.wi);
                        if !sh.admits(ds.wi, wi) {
                            continue;
                        }
                        // The BSDF before the shadow ray: a glinty lobe is
                        // black in most directions, and then no ray is traced.
                        let f = sh.eval(wi, Lobe::Kernels)?;
                        if !f.is_black() && ps.unoccluded(p, sh.ng, ds.wi, ds.distance) {
                            point += beta * f * ds.radiance * wi.z.abs();
                        }
                    }
                }
                // One sample of one non-delta emitter.
                if !ps.other.is_empty() {
                    let pick = pick_other(s.next_1d());
                    let u = s.next_2d();
                    if let Some(ds) = ps.emitters[ps.other[pick]].sample_direction(p, u) {
                        let wi = sh.frame.to_local(ds.wi);
                        let pdf = ds.pdf / n_other;
                        if sh.admits(ds.wi, wi) && pdf > 0.0 && !ds.radiance.is_black() {
                            let (f, bsdf_pdf) = sh.eval_pdf(wi, Lobe::Kernels)?;
                            if !f.is_black() && ps.unoccluded(p, sh.ng, ds.wi, ds.distance) {
                                let w = power_heuristic(pdf, bsdf_pdf);
                                other += beta * f * ds.radiance * (wi.z.abs() * w / pdf);
                            }
                        }
                    }
                }
            }
            // Go on in a direction drawn from the BSDF.
            let u = [s.next_1d(), s.next_1d(), s.next_1d(), s.next_1d()];
            let Some(bs) = sh.sample(u) else {
                break;
            };
            let wi = sh.frame.to_world(bs.wi);
            if !sh.admits(wi, bs.wi) {
                break;
            }
            beta *= bs.weight();
            if bs.is_refraction() {
                eta *= sh.bsdf.eta(sh.wo);
            }
            prev = (!bs.is_delta()).then_some((p, bs.pdf));
            ray = ps.spawn(p, sh.ng, wi);
            depth += 1;
            if depth >= u64::from(self.rr_depth) {
                let q = (beta.max() * eta * eta).min(0.95);
                if s.next_1d() >= q {
                    break;
                }
                beta = beta / q;
            }
            if beta.is_black() {
                break;
            }
        }
        Ok((point, other))
    }
}
