//! Direct illumination from point lights, with shadow rays (paper §5: the
//! first of its three components, the one the wave BRDF dominates).

use glam::{DVec2, DVec3};
use waveglint::geometric::GeometricBrdf;
use waveglint::wave::WaveBrdf;

use crate::bsdf::{Bsdf, Glint};
use crate::error::Result;
use crate::frame::Frame;
use crate::ray::Ray;
use crate::scene::Scene;
use crate::spectrum_mode::Wavelengths;

/// How `wave` surfaces are evaluated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum SurfaceOptics {
    /// Wave optics, as the scene says.
    #[default]
    Wave,
    /// Geometric optics on the same heightfields: every `wave` BSDF renders
    /// as a `glint` with the same surface, σ_c and metal (the paper's bottom
    /// row of Fig. 12).
    Geometric,
}

/// What a render computes besides the scene.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct RenderSettings {
    pub wavelengths: Wavelengths,
    pub optics: SurfaceOptics,
    /// Samples per pixel instead of the scene's sampler's.
    pub sample_count: Option<u32>,
    /// The seed of the sample positions.
    pub seed: u64,
}

/// A prepared evaluator for a microgeometry BSDF.
enum Prepared<'s> {
    None,
    Wave(WaveBrdf<'s>),
    Glint(Glint, GeometricBrdf<'s>),
}

/// A scene ready to trace: each microgeometry BSDF's hierarchy built once.
pub struct Integrator<'s> {
    scene: &'s Scene,
    settings: RenderSettings,
    prepared: Vec<Prepared<'s>>,
    /// Offset of shadow-ray origins, relative to the scene's size.
    epsilon: f64,
}

impl<'s> Integrator<'s> {
    /// Builds the pruning hierarchies of the scene's `wave` and `glint`
    /// materials for `settings`.
    pub fn new(scene: &'s Scene, settings: RenderSettings) -> Result<Self> {
        let mut prepared = Vec::with_capacity(scene.materials.len());
        for m in &scene.materials {
            prepared.push(match (&m.bsdf, settings.optics) {
                (Bsdf::Wave(w), SurfaceOptics::Wave) => Prepared::Wave(w.prepare(
                    &scene.surfaces[w.micro.surface],
                    settings.wavelengths.values(),
                )?),
                (Bsdf::Wave(w), SurfaceOptics::Geometric) => {
                    let g = Glint {
                        micro: w.micro,
                        coherence: w.settings.coherence,
                        roughness: None,
                        fresnel: w.fresnel.clone(),
                    };
                    let brdf =
                        g.prepare(&scene.surfaces[w.micro.surface], &settings.wavelengths)?;
                    Prepared::Glint(g, brdf)
                }
                (Bsdf::Glint(g), _) => {
                    let brdf =
                        g.prepare(&scene.surfaces[g.micro.surface], &settings.wavelengths)?;
                    Prepared::Glint(g.clone(), brdf)
                }
                _ => Prepared::None,
            });
        }
        let extent = scene
            .lights
            .iter()
            .map(|l| l.position.abs().max_element())
            .fold(scene.camera.position().abs().max_element(), f64::max);
        Ok(Self {
            scene,
            settings,
            prepared,
            epsilon: 1e-7 * extent.max(1e-3),
        })
    }

    /// The settings.
    #[must_use]
    pub fn settings(&self) -> &RenderSettings {
        &self.settings
    }

    /// The radiance arriving along `ray` (unit direction) in linear sRGB:
    /// `Σ_lights f_r(ω_i, ω_o) I cosθ_i / r²` at the first hit, 0 for a miss.
    #[must_use]
    pub fn radiance(&self, ray: &Ray) -> DVec3 {
        let scene = self.scene;
        let Some(hit) = scene.accel.intersect(ray, 0.0, f64::INFINITY) else {
            return DVec3::ZERO;
        };
        let index = scene.shape_material[hit.shape];
        let material = &scene.materials[index];
        let wo_world = -ray.d;
        let (mut ng, mut ns) = (hit.ng, hit.ns);
        if wo_world.dot(ng) < 0.0 {
            if !material.two_sided {
                return DVec3::ZERO;
            }
            ng = -ng;
            ns = -ns;
        }
        let frame = Frame::new(ns, hit.dpdu);
        let wo = frame.to_local(wo_world);
        let mut total = DVec3::ZERO;
        for light in &scene.lights {
            let to_light = light.position - hit.p;
            let dist2 = to_light.length_squared();
            let dist = dist2.sqrt();
            let wi_world = to_light / dist;
            if wi_world.dot(ng) <= 0.0 {
                continue;
            }
            let wi = frame.to_local(wi_world);
            if wi.z <= 0.0 {
                continue;
            }
            let shadow = Ray::new(hit.p + ng * self.epsilon, wi_world);
            if scene.accel.occluded(&shadow, 0.0, dist * (1.0 - 1e-9)) {
                continue;
            }
            let f = self.eval(index, wi, wo, hit.uv);
            total += f * light.intensity * (wi.z / dist2);
        }
        total
    }

    /// f_r of material `index` in linear sRGB for local directions.
    fn eval(&self, index: usize, wi: DVec3, wo: DVec3, uv: DVec2) -> DVec3 {
        let wl = &self.settings.wavelengths;
        match (&self.scene.materials[index].bsdf, &self.prepared[index]) {
            (Bsdf::Wave(w), Prepared::Wave(brdf)) => w.eval(brdf, wl, wi, wo, uv),
            (_, Prepared::Glint(g, brdf)) => g.eval(brdf, wl, wi, wo, uv),
            (Bsdf::Diffuse(d), _) => d.eval(wi, wo),
            (Bsdf::RoughConductor(r), _) => r.eval(wi, wo, wl),
            // A delta BRDF never meets a point light's direction.
            (Bsdf::Conductor(_), _) => DVec3::ZERO,
            (Bsdf::Wave(_) | Bsdf::Glint(_), _) => unreachable!("prepared in new"),
        }
    }
}
