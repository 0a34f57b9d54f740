//! Component 1 of the paper's pipeline: direct light from point-like
//! (delta) emitters at the first surface a camera ray meets, with the full
//! BRDF of `wave` and `glint` surfaces — one coherence-area query per
//! emitter and camera sample, `Σ f(ω_i, ω_o) L_i cos θ_i` with `L_i` the
//! emitter's I/r² (or E), behind a shadow ray.

use crate::bsdf::Lobe;
use crate::error::Result;
use crate::prepared::PreparedScene;
use crate::ray::Ray;
use crate::spectrum::SampledSpectrum;

/// Component 1 along a camera ray; `hide_emitters` looks through area
/// emitters, as the integrators do for camera rays.
pub(crate) fn point_direct(
    ps: &PreparedScene,
    ray: &Ray,
    hide_emitters: bool,
) -> Result<SampledSpectrum> {
    let mut sum = SampledSpectrum::zero(ps.wavelengths.len());
    if ps.delta.is_empty() {
        return Ok(sum);
    }
    let Some(hit) = ps.intersect(ray, hide_emitters) else {
        return Ok(sum);
    };
    let Some(sh) = ps.shade(hit, ray.d) else {
        return Ok(sum);
    };
    if !sh.bsdf.flags().is_smooth() {
        // A delta BSDF never meets a delta emitter's direction.
        return Ok(sum);
    }
    for &i in &ps.delta {
        let Some(ds) = ps.emitters[i].sample_direction(sh.hit.p, [0.5, 0.5]) else {
            continue;
        };
        let wi = sh.frame.to_local(ds.wi);
        if !sh.admits(ds.wi, wi) || !ps.unoccluded(sh.hit.p, sh.ng, ds.wi, ds.distance) {
            continue;
        }
        let f = sh.eval(wi, Lobe::Full)?;
        sum += f * ds.radiance * wi.z.abs();
    }
    Ok(sum)
}
