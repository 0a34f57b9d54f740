//! Shapes: what a ray can hit, and the surface data at the hit.
//!
//! The analytic shapes follow Mitsuba 3's conventions (object space, uv,
//! `to_world`, `flip_normals`); meshes are indexed triangle lists. Every shape
//! is a list of primitives (one for an analytic shape, one per triangle for a
//! mesh) so that [`crate::accel::Accel`] can bound and intersect each alone.

mod cylinder;
mod disk;
mod rectangle;
mod sampling;
mod sphere;
mod triangle_mesh;

pub use cylinder::Cylinder;
pub use disk::Disk;
pub use rectangle::Rectangle;
pub use sampling::{ShapeSample, ShapeSampler};
pub use sphere::Sphere;
pub use triangle_mesh::TriangleMesh;

use glam::{DMat3, DMat4, DVec2, DVec3};

use crate::ray::Ray;

/// What a ray hits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceHit {
    /// Ray parameter of the hit (`p = o + t d`; a distance only for unit `d`).
    pub t: f64,
    /// World position.
    pub p: DVec3,
    /// Unit geometric normal as oriented by the shape (`flip_normals`
    /// applied); NOT flipped toward the ray.
    pub ng: DVec3,
    /// Unit shading normal: interpolated vertex normals for meshes that have
    /// them, in the same hemisphere as `ng`; otherwise equal to `ng`.
    pub ns: DVec3,
    /// Surface parameterisation at the hit.
    pub uv: DVec2,
    /// ∂p/∂u in world space (not normalised; may be zero at a pole or a
    /// disk's centre).
    pub dpdu: DVec3,
    /// ∂p/∂v in world space (not normalised).
    pub dpdv: DVec3,
    /// Index of the shape in the accel's shape list (set by `Accel`; 0 from
    /// [`Shape::intersect`]).
    pub shape: usize,
}

/// A ray's hit found by the first, cheap phase of intersection (Mitsuba 3's
/// `PreliminaryIntersection`): the ray parameter and what the shape needs to
/// build the [`SurfaceHit`] later, which is done once, for the nearest hit
/// only (shadow rays and farther candidates never need it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PreliminaryHit {
    /// Ray parameter of the hit.
    pub t: f64,
    /// Shape-specific: the object-space point for analytic shapes, the
    /// barycentric coordinates (b0, b1, b2) for a triangle.
    local: [f64; 3],
}

/// A surface in the scene.
#[derive(Clone, Debug)]
pub enum Shape {
    /// Mitsuba's `rectangle`.
    Rectangle(Rectangle),
    /// Mitsuba's `disk`.
    Disk(Disk),
    /// Mitsuba's `sphere`.
    Sphere(Sphere),
    /// Mitsuba's `cylinder` (open tube).
    Cylinder(Cylinder),
    /// A triangle mesh (`obj`, `ply`).
    Mesh(TriangleMesh),
}

impl Shape {
    /// Number of primitives: 1 for analytic shapes, the triangle count for
    /// meshes.
    #[must_use]
    pub fn primitive_count(&self) -> usize {
        match self {
            Shape::Mesh(m) => m.triangles.len(),
            _ => 1,
        }
    }

    /// Conservative world-space AABB `(min, max)` of primitive `i`.
    #[must_use]
    pub fn primitive_bounds(&self, i: usize) -> (DVec3, DVec3) {
        match self {
            Shape::Rectangle(s) => s.bounds(),
            Shape::Disk(s) => s.bounds(),
            Shape::Sphere(s) => s.bounds(),
            Shape::Cylinder(s) => s.bounds(),
            Shape::Mesh(m) => m.triangle_bounds(i),
        }
    }

    /// Nearest hit of primitive `i` with `t_min < t < t_max`; the hit's
    /// `shape` field is left 0. The same as [`Shape::preliminary`] followed
    /// by [`Shape::surface`].
    #[must_use]
    pub fn intersect(&self, i: usize, ray: &Ray, t_min: f64, t_max: f64) -> Option<SurfaceHit> {
        Some(self.surface(i, &self.preliminary(i, ray, t_min, t_max)?))
    }

    /// The first phase of [`Shape::intersect`]: whether and where primitive
    /// `i` is hit, without the surface data.
    #[must_use]
    pub fn preliminary(
        &self,
        i: usize,
        ray: &Ray,
        t_min: f64,
        t_max: f64,
    ) -> Option<PreliminaryHit> {
        let (t, local) = match self {
            Shape::Rectangle(s) => s.preliminary(ray, t_min, t_max),
            Shape::Disk(s) => s.preliminary(ray, t_min, t_max),
            Shape::Sphere(s) => s.preliminary(ray, t_min, t_max),
            Shape::Cylinder(s) => s.preliminary(ray, t_min, t_max),
            Shape::Mesh(m) => m.preliminary(i, ray, t_min, t_max),
        }?;
        Some(PreliminaryHit { t, local })
    }

    /// The second phase: the surface data of a hit that
    /// [`Shape::preliminary`] found for the same primitive.
    #[must_use]
    pub fn surface(&self, i: usize, hit: &PreliminaryHit) -> SurfaceHit {
        let (t, l) = (hit.t, hit.local);
        match self {
            Shape::Rectangle(s) => s.surface(t, l),
            Shape::Disk(s) => s.surface(t, l),
            Shape::Sphere(s) => s.surface(t, l),
            Shape::Cylinder(s) => s.surface(t, l),
            Shape::Mesh(m) => m.surface(i, t, l),
        }
    }

    /// World-space surface area (for tests and diagnostics).
    #[must_use]
    pub fn area(&self) -> f64 {
        match self {
            Shape::Rectangle(s) => s.area(),
            Shape::Disk(s) => s.area(),
            Shape::Sphere(s) => s.area(),
            Shape::Cylinder(s) => s.area(),
            Shape::Mesh(m) => m.area(),
        }
    }
}

/// An affine object-to-world map with its inverse and normal matrix, shared
/// by the analytic shapes: they intersect in object space (an affine map
/// keeps the ray parameter t), then map the results back.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Affine {
    /// Linear part of object → world.
    pub linear: DMat3,
    /// Translation of object → world.
    pub translation: DVec3,
    /// Linear part of world → object.
    inv_linear: DMat3,
    /// Inverse transpose of `linear`, for normals.
    normal_matrix: DMat3,
}

impl Affine {
    /// The affine part of `m` (a projective last row is ignored: shapes are
    /// placed by affine maps only). A singular map gives non-finite inverses,
    /// so every ray then misses.
    pub fn new(m: DMat4) -> Self {
        let linear = DMat3::from_mat4(m);
        let inv_linear = linear.inverse();
        Self {
            linear,
            translation: m.w_axis.truncate(),
            inv_linear,
            normal_matrix: inv_linear.transpose(),
        }
    }

    /// The ray in object space; t is unchanged by the affine map.
    pub fn ray_to_object(&self, ray: &Ray) -> Ray {
        Ray::new(
            self.inv_linear * (ray.o - self.translation),
            self.inv_linear * ray.d,
        )
    }

    /// A point to world space.
    pub fn point(&self, p: DVec3) -> DVec3 {
        self.linear * p + self.translation
    }

    /// A tangent vector to world space.
    pub fn vector(&self, v: DVec3) -> DVec3 {
        self.linear * v
    }

    /// A normal to world space, unit length.
    pub fn normal(&self, n: DVec3) -> DVec3 {
        (self.normal_matrix * n).normalize()
    }

    /// Whether the linear part is a rotation times a uniform scale (then
    /// closed-form areas hold); returns that scale.
    pub fn uniform_scale(&self) -> Option<f64> {
        let g = self.linear.transpose() * self.linear;
        let s2 = (g.x_axis.x + g.y_axis.y + g.z_axis.z) / 3.0;
        let tol = 1e-12 * s2;
        let off = [g.x_axis.y, g.x_axis.z, g.y_axis.z];
        let diag = [g.x_axis.x, g.y_axis.y, g.z_axis.z];
        (off.iter().all(|v| v.abs() <= tol) && diag.iter().all(|v| (v - s2).abs() <= tol))
            .then(|| s2.sqrt())
    }
}

/// The roots `[t0 ≤ t1]` of `a t² + 2 b t + c = 0`, computed without
/// cancellation, or `None` if they are not real. `disc` is the reduced
/// discriminant `b² − a c`, passed in so that callers can form it stably.
pub(crate) fn quadratic_roots(a: f64, b: f64, c: f64, disc: f64) -> Option<[f64; 2]> {
    // Written negated so that NaN inputs miss too.
    if !(disc >= 0.0 && a > 0.0) {
        return None;
    }
    let q = -b - disc.sqrt().copysign(b);
    if q == 0.0 {
        // b = 0 and disc = 0 force c = 0: a double root at 0.
        return Some([0.0, 0.0]);
    }
    let (r0, r1) = (c / q, q / a);
    Some([r0.min(r1), r0.max(r1)])
}

/// φ = atan2(y, x) wrapped to [0, 2π).
pub(crate) fn wrapped_phi(y: f64, x: f64) -> f64 {
    use std::f64::consts::TAU;
    // `+ 0.0` turns atan2's −0 into +0.
    let phi = y.atan2(x) + 0.0;
    if phi >= 0.0 {
        phi
    } else if phi + TAU < TAU {
        phi + TAU
    } else {
        // A tiny negative φ rounds to 2π; that is φ = 0 from below.
        0.0
    }
}

/// World-space AABB of the affine image of the ellipse `c + cos φ a + sin φ b`.
pub(crate) fn ellipse_extent(a: DVec3, b: DVec3) -> DVec3 {
    (a * a + b * b).sqrt()
}
