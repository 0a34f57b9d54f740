//! A scene prepared for one render: its BSDFs and emitters at the render's
//! wavelengths (with the hierarchies of the microgeometry surfaces), and the
//! queries the integrators share: the first hit along a ray, the shading
//! point there, and shadow rays.

use std::sync::atomic::{AtomicU64, Ordering};

use glam::{DVec2, DVec3};

use crate::bsdf::{self, PrepareContext};
use crate::emitter;
use crate::error::Result;
use crate::frame::Frame;
use crate::integrator::{RenderSettings, SurfaceOptics};
use crate::ray::Ray;
use crate::scene::Scene;
use crate::shape::SurfaceHit;
use crate::spectrum::{SampledSpectrum, Upsampler, Wavelengths};

impl Shading<'_, '_> {
    /// Whether light can go from direction `wi` (world) to ω_o here: the
    /// geometric and the shading normal agree on whether it is reflected
    /// (same side as ω_o) or transmitted, and transmitted only by a BSDF
    /// that transmits. `wi_local` is `wi` in the shading frame.
    #[must_use]
    pub fn admits(&self, wi: DVec3, wi_local: DVec3) -> bool {
        let reflected = wi.dot(self.ng) > 0.0;
        let shading_reflected = wi_local.z * self.wo.z > 0.0;
        reflected == shading_reflected
            && wi_local.z != 0.0
            && (reflected || self.bsdf.flags().contains(bsdf::BsdfFlags::TRANSMISSION))
    }

    /// The BSDF's f(ω_i, ω_o) here, `wi` in the shading frame.
    pub fn eval(&self, wi: DVec3, lobe: bsdf::Lobe) -> Result<SampledSpectrum> {
        self.bsdf
            .eval_at(wi, self.wo, self.uv, &self.geometry, lobe)
    }

    /// [`Shading::eval`] and [`Shading::pdf`] of `wi` at once.
    pub fn eval_pdf(&self, wi: DVec3, lobe: bsdf::Lobe) -> Result<(SampledSpectrum, f64)> {
        self.bsdf
            .eval_pdf_at(wi, self.wo, self.uv, &self.geometry, lobe)
    }

    /// The BSDF's density of drawing `wi` (shading frame) here.
    #[must_use]
    pub fn pdf(&self, wi: DVec3) -> f64 {
        self.bsdf.pdf_at(wi, self.wo, self.uv, &self.geometry)
    }

    /// A direction drawn from the BSDF here (in the shading frame).
    #[must_use]
    pub fn sample(&self, u: [f64; 4]) -> Option<bsdf::BsdfSample> {
        self.bsdf.sample_at(self.wo, self.uv, u, &self.geometry)
    }
}

/// A scene ready to trace.
pub struct PreparedScene<'s> {
    pub scene: &'s Scene,
    pub wavelengths: Wavelengths,
    /// How its `wave` surfaces are evaluated.
    pub optics: SurfaceOptics,
    /// One per material of the scene, in its order.
    bsdfs: Vec<bsdf::Prepared<'s>>,
    /// One per emitter of the scene, in its order.
    pub emitters: Vec<emitter::Prepared<'s>>,
    /// Indices of the delta emitters (components 1 and 2).
    pub delta: Vec<usize>,
    /// Indices of the other emitters (component 3).
    pub other: Vec<usize>,
    /// Indices of the emitters at infinity.
    pub infinite: Vec<usize>,
    /// Offset of ray origins from surfaces, relative to the scene's size.
    epsilon: f64,
    /// Rays traced, one counter a thread (each on its own cache line).
    rays: Vec<RayCounter>,
}

#[repr(align(64))]
#[derive(Default)]
struct RayCounter(AtomicU64);

/// A surface point seen along a ray, ready to shade.
pub struct Shading<'p, 's> {
    pub hit: SurfaceHit,
    /// The geometric normal on the side the ray came from.
    pub ng: DVec3,
    /// The shading frame on that side, or for a BSDF that tells its sides
    /// apart ([`bsdf::Prepared::both_sides`]) the surface's own (ω_o.z < 0
    /// from behind).
    pub frame: Frame,
    /// ω_o, towards where the ray came from, in the local frame.
    pub wo: DVec3,
    pub uv: DVec2,
    /// ∂p/∂u, ∂p/∂v and `ng` in the shading frame (for bump maps).
    pub geometry: bsdf::Geometry,
    pub bsdf: &'p bsdf::Prepared<'s>,
}

impl<'s> PreparedScene<'s> {
    /// Prepares every BSDF (building the hierarchies of `wave` and `glint`
    /// surfaces) and emitter of `scene` for `settings`.
    pub fn new(scene: &'s Scene, settings: &RenderSettings) -> Result<Self> {
        settings.wavelengths.validate()?;
        let wavelengths = settings.wavelengths.clone();
        let upsampler = Upsampler::new(&wavelengths);
        let flags: Vec<_> = scene.emitters.iter().map(emitter::Emitter::flags).collect();
        let pick = |f: &dyn Fn(emitter::EmitterFlags) -> bool| -> Vec<usize> {
            (0..flags.len()).filter(|&i| f(flags[i])).collect()
        };
        let delta = pick(&|f| f.is_delta());
        let other = pick(&|f| !f.is_delta());
        let bsdfs = {
            let ctx = PrepareContext {
                wavelengths: &wavelengths,
                upsampler: &upsampler,
                optics: settings.optics,
                surfaces: &scene.surfaces,
                kernel_lobes: scene
                    .integrator
                    .lights_beyond_point_direct(!delta.is_empty(), !other.is_empty()),
            };
            scene
                .materials
                .iter()
                .map(|m| m.bsdf.prepare(&ctx))
                .collect::<Result<Vec<_>>>()?
        };
        let emitters = scene
            .emitters
            .iter()
            .map(|e| e.prepare(&upsampler, scene.accel.shapes()))
            .collect::<Result<Vec<_>>>()?;
        let infinite = pick(&|f| f.contains(emitter::EmitterFlags::INFINITE));
        let (lo, hi) = scene.accel.bounds();
        let extent = [lo, hi]
            .into_iter()
            .filter(|v| v.is_finite())
            .map(|v| v.abs().max_element())
            .fold(scene.camera.position().abs().max_element(), f64::max);
        Ok(Self {
            optics: settings.optics,
            scene,
            wavelengths,
            bsdfs,
            emitters,
            delta,
            other,
            infinite,
            epsilon: 1e-7 * extent.max(1e-3),
            rays: (0..rayon::current_num_threads().max(1))
                .map(|_| RayCounter::default())
                .collect(),
        })
    }

    /// Counts one ray on the calling thread's counter.
    fn count_ray(&self) {
        let i = rayon::current_thread_index().unwrap_or(0) % self.rays.len();
        self.rays[i].0.fetch_add(1, Ordering::Relaxed);
    }

    /// The rays traced so far (camera, continuation and shadow rays).
    #[must_use]
    pub fn rays_traced(&self) -> u64 {
        self.rays.iter().map(|c| c.0.load(Ordering::Relaxed)).sum()
    }

    /// The nearest surface along `ray` beyond `t_min`; with `skip_emitters`,
    /// the nearest that is not an area emitter (Mitsuba's `hide_emitters`
    /// looks through them).
    #[must_use]
    pub fn intersect(&self, ray: &Ray, skip_emitters: bool) -> Option<SurfaceHit> {
        let mut ray = *ray;
        loop {
            self.count_ray();
            let hit = self.scene.accel.intersect(&ray, 0.0, f64::INFINITY)?;
            if !(skip_emitters && self.scene.shape_emitter[hit.shape].is_some()) {
                return Some(hit);
            }
            ray = self.spawn(hit.p, hit.ng, ray.d);
        }
    }

    /// The area emitter of the shape hit, if any.
    #[must_use]
    pub fn emitter_at(&self, hit: &SurfaceHit) -> Option<usize> {
        self.scene.shape_emitter[hit.shape]
    }

    /// The shading point at `hit` seen along `d` (unit), or None when the
    /// surface is one-sided and seen from behind (black, as in Mitsuba).
    #[must_use]
    pub fn shade(&self, hit: SurfaceHit, d: DVec3) -> Option<Shading<'_, 's>> {
        let index = self.scene.shape_material[hit.shape];
        let two_sided = self.scene.materials[index].two_sided;
        let towards = -d;
        let (mut ng, mut ns) = (hit.ng, hit.ns);
        if towards.dot(ng) < 0.0 {
            if two_sided {
                ns = -ns;
            } else if !self.bsdfs[index].both_sides() {
                return None;
            }
            ng = -ng;
        }
        let frame = Frame::new(ns, hit.dpdu);
        Some(Shading {
            hit,
            ng,
            frame,
            wo: frame.to_local(towards),
            uv: hit.uv,
            geometry: bsdf::Geometry {
                dpdu: frame.to_local(hit.dpdu),
                dpdv: frame.to_local(hit.dpdv),
                ng: frame.to_local(ng),
            },
            bsdf: &self.bsdfs[index],
        })
    }

    /// A ray leaving `p` along `d`, its origin moved off the surface of
    /// normal `ng` to the side `d` points to.
    #[must_use]
    pub fn spawn(&self, p: DVec3, ng: DVec3, d: DVec3) -> Ray {
        let side = if d.dot(ng) >= 0.0 { ng } else { -ng };
        Ray::new(p + side * self.epsilon, d)
    }

    /// Whether nothing blocks the segment from `p` (normal `ng`) along `wi`
    /// over `distance` (∞ for an emitter at infinity). A finite segment is
    /// aimed from the offset origin at its end point, so that it stops just
    /// short of a light's own surface even where it meets that surface at a
    /// grazing angle (an origin offset sideways would otherwise meet it
    /// earlier there).
    #[must_use]
    pub fn unoccluded(&self, p: DVec3, ng: DVec3, wi: DVec3, distance: f64) -> bool {
        self.count_ray();
        let ray = self.spawn(p, ng, wi);
        if !distance.is_finite() {
            return !self.scene.accel.occluded(&ray, 0.0, f64::INFINITY);
        }
        let to = p + wi * distance - ray.o;
        let length = to.length();
        length > 0.0
            && !self
                .scene
                .accel
                .occluded(&Ray::new(ray.o, to / length), 0.0, length * (1.0 - 1e-6))
    }
}
