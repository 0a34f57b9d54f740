//! The ray-tracing acceleration structure: an `obvhs` BVH2 over every
//! primitive of every shape.
//!
//! `obvhs` works in f32, so its boxes only cull: each primitive's box is
//! padded by a margin far above f32 rounding at the scene's scale, the f32
//! ray starts where the f64 ray enters the scene's box (so its origin is
//! never far from the geometry), and the exact intersection, the choice of
//! the nearest hit and the `t_min`/`t_max` window are all done in f64.

use std::time::Duration;

use glam::{DVec3, Vec3A};
use obvhs::{aabb::Aabb, bvh2::builder::build_bvh2, bvh2::Bvh2, ray::RayHit, BvhBuildParams};

use crate::ray::Ray;
use crate::shape::{Shape, SurfaceHit};

/// Box padding relative to the scene's largest coordinate: 160 f32 ulps,
/// far above the f32 error of the traversal's slab tests.
const PAD: f64 = 1e-5;

/// The shapes of a scene and a BVH over their primitives. Immutable once
/// built, so it is `Sync` and traced from many threads at once.
#[derive(Clone)]
pub struct Accel {
    shapes: Vec<Shape>,
    /// Absent when the scene has no (finite) primitive.
    bvh: Option<Bvh2>,
    /// `(shape, primitive)` in BVH order, so leaves index it directly.
    prims: Vec<(u32, u32)>,
    /// The padded f64 box of the whole scene.
    lo: DVec3,
    hi: DVec3,
    /// Absolute padding, also the slack added to f32 ray extents.
    pad: f64,
}

impl Accel {
    /// Builds the BVH. A scene with no primitives is allowed (every ray
    /// misses); primitives with non-finite bounds are left out.
    #[must_use]
    pub fn new(shapes: Vec<Shape>) -> Self {
        let mut bounds = Vec::new();
        let mut ids = Vec::new();
        for (s, shape) in shapes.iter().enumerate() {
            for p in 0..shape.primitive_count() {
                let (lo, hi) = shape.primitive_bounds(p);
                if lo.is_finite() && hi.is_finite() {
                    bounds.push((lo, hi));
                    ids.push((to_u32(s), to_u32(p)));
                }
            }
        }
        let (lo, hi) = bounds.iter().fold(
            (DVec3::INFINITY, DVec3::NEG_INFINITY),
            |(a, b), &(lo, hi)| (a.min(lo), b.max(hi)),
        );
        if ids.is_empty() {
            return Self {
                shapes,
                bvh: None,
                prims: Vec::new(),
                lo,
                hi,
                pad: 0.0,
            };
        }
        let scale = lo.abs().max(hi.abs()).max_element().max(f64::MIN_POSITIVE);
        let pad = PAD * scale;
        let aabbs: Vec<Aabb> = bounds
            .iter()
            .map(|&(lo, hi)| Aabb::new(to_f32(lo - pad), to_f32(hi + pad)))
            .collect();
        let bvh = build_bvh2(
            &aabbs,
            BvhBuildParams::medium_build(),
            &mut Duration::default(),
        );
        let prims = bvh
            .primitive_indices
            .iter()
            .map(|&i| ids[i as usize])
            .collect();
        Self {
            shapes,
            bvh: Some(bvh),
            prims,
            lo: lo - pad,
            hi: hi + pad,
            pad,
        }
    }

    /// The shapes, indexed by [`SurfaceHit::shape`].
    #[must_use]
    pub fn shapes(&self) -> &[Shape] {
        &self.shapes
    }

    /// The world-space box of the scene's finite primitives (padded), or an
    /// empty box (min > max) for a scene without any.
    #[must_use]
    pub fn bounds(&self) -> (DVec3, DVec3) {
        (self.lo, self.hi)
    }

    /// The nearest hit with `t_min < t < t_max`, with `.shape` set. `ray.d`
    /// need not be unit; t is the ray parameter. Deterministic: the same
    /// scene and ray give the same hit.
    #[must_use]
    pub fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<SurfaceHit> {
        let (bvh, fray) = self.f32_ray(ray, t_min, t_max)?;
        let mut best: Option<SurfaceHit> = None;
        let mut best_t = t_max;
        let mut hit = RayHit::none();
        bvh.ray_traverse(fray.ray, &mut hit, |_, k| {
            let (s, p) = self.prims[k];
            let Some(mut h) = self.shapes[s as usize].intersect(p as usize, ray, t_min, best_t)
            else {
                return f32::INFINITY;
            };
            h.shape = s as usize;
            best_t = h.t;
            best = Some(h);
            fray.extent(h.t)
        });
        best
    }

    /// Whether anything is hit with `t_min < t < t_max` (shadow rays).
    #[must_use]
    pub fn occluded(&self, ray: &Ray, t_min: f64, t_max: f64) -> bool {
        let Some((bvh, fray)) = self.f32_ray(ray, t_min, t_max) else {
            return false;
        };
        let mut found = false;
        bvh.ray_traverse_miss(fray.ray, |_, k| {
            let (s, p) = self.prims[k];
            if self.shapes[s as usize]
                .intersect(p as usize, ray, t_min, t_max)
                .is_some()
            {
                found = true;
                // Below any tmax, so traversal stops here.
                f32::NEG_INFINITY
            } else {
                f32::INFINITY
            }
        });
        found
    }

    /// The f32 ray for the BVH, or `None` when the ray misses the scene's
    /// box within the window (or is degenerate).
    fn f32_ray(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<(&Bvh2, F32Ray)> {
        let bvh = self.bvh.as_ref()?;
        let len = ray.d.length();
        if !(len > 0.0 && len.is_finite() && ray.o.is_finite()) {
            return None;
        }
        let (enter, exit) = slab(ray, self.lo, self.hi)?;
        let t0 = t_min.max(enter);
        let t1 = t_max.min(exit);
        // Also false for NaN windows.
        if t0.partial_cmp(&t1).is_none_or(|o| o.is_gt()) {
            return None;
        }
        let origin = ray.at(t0);
        let dir = ray.d / len;
        let inv = dir.map(|c| {
            // Our own reciprocal: obvhs's `safe_inverse` clamps below f32
            // epsilon, which can cull boxes of near-axis-aligned rays.
            if c.abs() >= 1e-30 {
                1.0 / c
            } else {
                1e30_f64.copysign(c)
            }
        });
        let mut fray = F32Ray {
            t0,
            len,
            pad: self.pad,
            ray: obvhs::ray::Ray {
                origin: to_f32(origin),
                direction: to_f32(dir),
                inv_direction: to_f32(inv),
                tmin: 0.0,
                tmax: f32::INFINITY,
            },
        };
        fray.ray.tmax = fray.extent(t_max);
        Some((bvh, fray))
    }
}

impl std::fmt::Debug for Accel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        // The BVH itself is too big to print usefully.
        f.debug_struct("Accel")
            .field("shapes", &self.shapes.len())
            .field("primitives", &self.prims.len())
            .field("bounds", &(self.lo, self.hi))
            .finish_non_exhaustive()
    }
}

/// The f32 traversal ray: origin `o + t0 d`, unit direction, so its extent
/// for ray parameter t is `(t − t0) |d|`.
#[derive(Clone, Copy)]
struct F32Ray {
    t0: f64,
    len: f64,
    pad: f64,
    ray: obvhs::ray::Ray,
}

impl F32Ray {
    /// A conservative (slightly long) f32 extent for ray parameter `t`.
    fn extent(&self, t: f64) -> f32 {
        let s = (t - self.t0) * self.len;
        if s.is_finite() {
            (s * (1.0 + 1e-6) + self.pad) as f32
        } else {
            f32::INFINITY
        }
    }
}

/// The f64 slab test of `ray` against `[lo, hi]`: the parameter interval
/// inside, or `None`. Axis-parallel rays are handled without 0 · ∞.
fn slab(ray: &Ray, lo: DVec3, hi: DVec3) -> Option<(f64, f64)> {
    let (mut enter, mut exit) = (f64::NEG_INFINITY, f64::INFINITY);
    for k in 0..3 {
        let (o, d) = (ray.o[k], ray.d[k]);
        if d == 0.0 {
            if o < lo[k] || o > hi[k] {
                return None;
            }
            continue;
        }
        let (a, b) = ((lo[k] - o) / d, (hi[k] - o) / d);
        enter = enter.max(a.min(b));
        exit = exit.min(a.max(b));
    }
    (enter <= exit).then_some((enter, exit))
}

fn to_f32(v: DVec3) -> Vec3A {
    Vec3A::new(v.x as f32, v.y as f32, v.z as f32)
}

fn to_u32(i: usize) -> u32 {
    u32::try_from(i).expect("more than 2³² shapes or primitives")
}
