//! The ray-tracing acceleration structure: an `obvhs` BVH2 over every
//! primitive of every shape, or, for a scene of a few primitives, none.
//!
//! Rays are intersected in two phases, as in Mitsuba 3: every candidate
//! primitive gets the cheap [`Shape::preliminary`] test, and only the
//! nearest hit gets its surface data ([`Shape::surface`]); shadow rays never
//! do. A scene of at most [`LINEAR_UP_TO`] primitives is traced by testing
//! them all in f64: on the 5-primitive scene of `waveglint bench --mitsuba`
//! that is about 8% faster than the BVH (BENCHMARKS.md), and the BVH is its
//! oracle (the test `linear_scan_equals_the_bvh`).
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
use crate::shape::{PreliminaryHit, Shape, SurfaceHit};

/// Box padding relative to the scene's largest coordinate: 160 f32 ulps,
/// far above the f32 error of the traversal's slab tests.
const PAD: f64 = 1e-5;

/// Scenes of up to this many primitives are traced without a BVH.
pub const LINEAR_UP_TO: usize = 8;

/// The shapes of a scene and a BVH over their primitives. Immutable once
/// built, so it is `Sync` and traced from many threads at once.
#[derive(Clone)]
pub struct Accel {
    shapes: Vec<Shape>,
    /// Absent when the scene has at most [`LINEAR_UP_TO`] (finite) primitives.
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
    /// Builds the BVH, if the scene has more than [`LINEAR_UP_TO`]
    /// primitives. A scene with no primitives is allowed (every ray misses);
    /// primitives with non-finite bounds are left out.
    #[must_use]
    pub fn new(shapes: Vec<Shape>) -> Self {
        Self::build(shapes, LINEAR_UP_TO)
    }

    /// [`Accel::new`] with a BVH only above `linear_up_to` primitives.
    fn build(shapes: Vec<Shape>, linear_up_to: usize) -> Self {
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
        if ids.len() <= linear_up_to {
            return Self {
                shapes,
                bvh: None,
                prims: ids,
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
        let mut best: Option<(PreliminaryHit, usize, usize)> = None;
        let mut best_t = t_max;
        let mut test = |(s, p): (u32, u32), t_max: f64| {
            let (s, p) = (s as usize, p as usize);
            let h = self.shapes[s].preliminary(p, ray, t_min, t_max)?;
            best = Some((h, s, p));
            Some(h.t)
        };
        if self.bvh.is_none() {
            for &prim in &self.prims {
                if let Some(t) = test(prim, best_t) {
                    best_t = t;
                }
            }
        } else {
            let (bvh, fray) = self.f32_ray(ray, t_min, t_max)?;
            let mut hit = RayHit::none();
            bvh.ray_traverse(fray.ray, &mut hit, |_, k| {
                let Some(t) = test(self.prims[k], best_t) else {
                    return f32::INFINITY;
                };
                best_t = t;
                fray.extent(t)
            });
        }
        // The surface data of the nearest hit only.
        let (h, s, p) = best?;
        Some(SurfaceHit {
            shape: s,
            ..self.shapes[s].surface(p, &h)
        })
    }

    /// Whether anything is hit with `t_min < t < t_max` (shadow rays).
    #[must_use]
    pub fn occluded(&self, ray: &Ray, t_min: f64, t_max: f64) -> bool {
        let blocks = |(s, p): (u32, u32)| {
            self.shapes[s as usize]
                .preliminary(p as usize, ray, t_min, t_max)
                .is_some()
        };
        if self.bvh.is_none() {
            return self.prims.iter().any(|&prim| blocks(prim));
        }
        let Some((bvh, fray)) = self.f32_ray(ray, t_min, t_max) else {
            return false;
        };
        let mut found = false;
        bvh.ray_traverse_miss(fray.ray, |_, k| {
            if blocks(self.prims[k]) {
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

#[cfg(test)]
mod tests {
    use glam::{DMat4, DVec3};

    use super::*;
    use crate::shape::{Cylinder, Disk, Rectangle, Sphere, TriangleMesh};

    /// Every kind of shape, some overlapping, and a mesh of 32 triangles.
    fn shapes() -> Vec<Shape> {
        let mut positions = Vec::new();
        let mut triangles = Vec::new();
        for j in 0..5 {
            for i in 0..5 {
                let (x, y) = (f64::from(i) * 0.5 - 1.0, f64::from(j) * 0.5 - 1.0);
                positions.push(DVec3::new(x, y, 1.5 + 0.3 * (x * y).sin()));
            }
        }
        for j in 0..4 {
            for i in 0..4 {
                let k = j * 5 + i;
                triangles.push([k, k + 1, k + 6]);
                triangles.push([k, k + 6, k + 5]);
            }
        }
        vec![
            Shape::Rectangle(Rectangle::new(DMat4::from_scale(DVec3::splat(3.0)), false)),
            Shape::Sphere(Sphere::new(
                DVec3::new(0.5, 0.0, 0.7),
                0.6,
                DMat4::IDENTITY,
                false,
            )),
            Shape::Sphere(Sphere::new(
                DVec3::new(-0.6, 0.2, 0.5),
                0.5,
                DMat4::IDENTITY,
                true,
            )),
            Shape::Disk(Disk::new(
                DMat4::from_translation(DVec3::new(0.0, 1.0, 1.0)) * DMat4::from_rotation_x(0.7),
                false,
            )),
            Shape::Cylinder(Cylinder::new(
                DVec3::new(1.0, -1.0, 0.0),
                DVec3::new(1.0, -1.0, 2.0),
                0.4,
                DMat4::IDENTITY,
                false,
            )),
            Shape::Mesh(TriangleMesh {
                positions,
                triangles,
                ..Default::default()
            }),
        ]
    }

    /// The linear scan finds exactly the hits and occlusions of the BVH, on
    /// rays from everywhere in and around the scene with random windows.
    #[test]
    fn linear_scan_equals_the_bvh() {
        let (bvh, linear) = (
            Accel::build(shapes(), 0),
            Accel::build(shapes(), usize::MAX),
        );
        assert!(bvh.bvh.is_some() && linear.bvh.is_none());
        let mut z = 1u64;
        let mut next = || {
            z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut x = z;
            x = (x ^ (x >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            x = (x ^ (x >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            ((x ^ (x >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        };
        let (mut hits, mut blocked) = (0, 0);
        for _ in 0..20_000 {
            let o = DVec3::new(next(), next(), next()) * 8.0 - 4.0;
            // Half the rays aimed into the middle of the scene.
            let d = if next() < 0.5 {
                DVec3::new(next() * 2.0 - 1.0, next() * 2.0 - 1.0, next() * 2.0) - o
            } else {
                DVec3::new(next(), next(), next()) * 2.0 - 1.0
            };
            let ray = Ray::new(o, d);
            let t_min = if next() < 0.5 { 0.0 } else { next() * 3.0 };
            let t_max = if next() < 0.5 {
                f64::INFINITY
            } else {
                t_min + next() * 6.0
            };
            let (a, b) = (
                bvh.intersect(&ray, t_min, t_max),
                linear.intersect(&ray, t_min, t_max),
            );
            assert_eq!(a, b, "{ray:?} in ({t_min}, {t_max})");
            hits += usize::from(a.is_some());
            let occluded = bvh.occluded(&ray, t_min, t_max);
            assert_eq!(occluded, linear.occluded(&ray, t_min, t_max));
            assert_eq!(occluded, a.is_some());
            blocked += usize::from(occluded);
        }
        // Both outcomes are well represented.
        assert!((4_000..16_000).contains(&hits), "{hits} hits");
        assert_eq!(hits, blocked);
    }
}
