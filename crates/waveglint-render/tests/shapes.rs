//! Ray–shape intersections against hand-computed hits, and the BVH against
//! brute force.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use glam::{DMat4, DVec2, DVec3};
use waveglint_render::accel::Accel;
use waveglint_render::shape::{Cylinder, Disk, Rectangle, Shape, Sphere, SurfaceHit, TriangleMesh};
use waveglint_render::Ray;

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + b.abs())
}

#[track_caller]
fn assert_vec(a: DVec3, b: DVec3, what: &str) {
    assert!(
        (a - b).length() <= 1e-12 * (1.0 + b.length()),
        "{what}: {a} != {b}"
    );
}

#[track_caller]
fn assert_uv(a: DVec2, b: DVec2) {
    assert!((a - b).length() <= 1e-12, "uv: {a} != {b}");
}

fn ray(o: [f64; 3], d: [f64; 3]) -> Ray {
    Ray::new(DVec3::from(o), DVec3::from(d))
}

fn hit(shape: &Shape, r: &Ray) -> SurfaceHit {
    shape
        .intersect(0, r, 0.0, f64::INFINITY)
        .expect("the ray should hit")
}

fn miss(shape: &Shape, r: &Ray) -> bool {
    shape.intersect(0, r, 0.0, f64::INFINITY).is_none()
}

// ---- rectangle ----------------------------------------------------------

#[test]
fn rectangle_hit_with_non_unit_direction() {
    let s = Shape::Rectangle(Rectangle::new(DMat4::IDENTITY, false));
    let h = hit(&s, &ray([0.2, -0.4, 3.0], [0.0, 0.0, -2.0]));
    assert!(close(h.t, 1.5, 1e-15));
    assert_vec(h.p, DVec3::new(0.2, -0.4, 0.0), "p");
    assert_vec(h.ng, DVec3::Z, "ng");
    assert_vec(h.ns, DVec3::Z, "ns");
    assert_uv(h.uv, DVec2::new(0.6, 0.3));
    assert_vec(h.dpdu, DVec3::new(2.0, 0.0, 0.0), "dpdu");
    assert_vec(h.dpdv, DVec3::new(0.0, 2.0, 0.0), "dpdv");
    assert_eq!(h.shape, 0);
    // From below: the normal is not turned toward the ray.
    let h = hit(&s, &ray([0.2, -0.4, -3.0], [0.0, 0.0, 1.0]));
    assert_vec(h.ng, DVec3::Z, "ng from below");
}

#[test]
fn rectangle_scaled_non_uniformly_and_rotated() {
    // Object (x, y, 0) → (1 − 0.5 y, 2 + 2 x, 3).
    let m = DMat4::from_translation(DVec3::new(1.0, 2.0, 3.0))
        * DMat4::from_rotation_z(FRAC_PI_2)
        * DMat4::from_scale(DVec3::new(2.0, 0.5, 1.0));
    let s = Shape::Rectangle(Rectangle::new(m, false));
    let h = hit(&s, &ray([1.25, 3.0, 10.0], [0.0, 0.0, -1.0]));
    assert!(close(h.t, 7.0, 1e-14));
    assert_vec(h.p, DVec3::new(1.25, 3.0, 3.0), "p");
    assert_vec(h.ng, DVec3::Z, "ng");
    assert_uv(h.uv, DVec2::new(0.75, 0.25));
    assert_vec(h.dpdu, DVec3::new(0.0, 4.0, 0.0), "dpdu");
    assert_vec(h.dpdv, DVec3::new(-1.0, 0.0, 0.0), "dpdv");
    assert!(close(s.area(), 4.0, 1e-14));
    // Outside the 4 × 1 footprint.
    assert!(miss(&s, &ray([1.25, 4.1, 10.0], [0.0, 0.0, -1.0])));
    assert!(miss(&s, &ray([1.6, 3.0, 10.0], [0.0, 0.0, -1.0])));
    // Bounds are the image of the corners.
    let (lo, hi) = s.primitive_bounds(0);
    assert_vec(lo, DVec3::new(0.5, 0.0, 3.0), "lo");
    assert_vec(hi, DVec3::new(1.5, 4.0, 3.0), "hi");
}

#[test]
fn rectangle_sheared_normal_uses_inverse_transpose() {
    // Object (x, y, 0) → (x, y, y): the plane z = y, normal ∝ (0, −1, 1).
    let m = DMat4::from_cols(
        DVec3::X.extend(0.0),
        DVec3::new(0.0, 1.0, 1.0).extend(0.0),
        DVec3::Z.extend(0.0),
        DVec3::ZERO.extend(1.0),
    );
    let s = Shape::Rectangle(Rectangle::new(m, false));
    let h = hit(&s, &ray([0.5, 0.5, 5.0], [0.0, 0.0, -1.0]));
    assert!(close(h.t, 4.5, 1e-14));
    assert_vec(h.ng, DVec3::new(0.0, -1.0, 1.0).normalize(), "ng");
    assert_uv(h.uv, DVec2::new(0.75, 0.75));
    assert_vec(h.dpdv, DVec3::new(0.0, 2.0, 2.0), "dpdv");
    assert!(close(s.area(), 4.0 * 2f64.sqrt(), 1e-14));
}

#[test]
fn rectangle_flip_normals() {
    let s = Shape::Rectangle(Rectangle::new(DMat4::IDENTITY, true));
    let h = hit(&s, &ray([0.0, 0.0, 1.0], [0.0, 0.0, -1.0]));
    assert_vec(h.ng, -DVec3::Z, "ng");
    assert_vec(h.ns, -DVec3::Z, "ns");
    // The parameterisation is unchanged.
    assert_vec(h.dpdu, DVec3::new(2.0, 0.0, 0.0), "dpdu");
}

#[test]
fn rectangle_misses_and_windows() {
    let s = Shape::Rectangle(Rectangle::new(DMat4::IDENTITY, false));
    // Parallel to the plane, in it and beside it.
    assert!(miss(&s, &ray([-2.0, 0.0, 0.0], [1.0, 0.0, 0.0])));
    assert!(miss(&s, &ray([-2.0, 0.0, 0.5], [1.0, 0.0, 0.0])));
    // Pointing away.
    assert!(miss(&s, &ray([0.0, 0.0, 1.0], [0.0, 0.0, 1.0])));
    // Beside it.
    assert!(miss(&s, &ray([1.01, 0.0, 1.0], [0.0, 0.0, -1.0])));
    // Exactly on the edge: inclusive.
    assert!(!miss(&s, &ray([1.0, -1.0, 1.0], [0.0, 0.0, -1.0])));
    let r = ray([0.0, 0.0, 1.0], [0.0, 0.0, -1.0]);
    assert!(s.intersect(0, &r, 0.0, 0.999).is_none());
    assert!(s.intersect(0, &r, 1.001, 5.0).is_none());
    assert!(s.intersect(0, &r, 0.999, 1.001).is_some());
    // The window is open at both ends.
    assert!(s.intersect(0, &r, 1.0, 5.0).is_none());
    assert!(s.intersect(0, &r, 0.0, 1.0).is_none());
}

// ---- disk ---------------------------------------------------------------

#[test]
fn disk_hit() {
    let s = Shape::Disk(Disk::new(DMat4::IDENTITY, false));
    let h = hit(&s, &ray([0.3, 0.4, 1.0], [0.0, 0.0, -1.0]));
    assert!(close(h.t, 1.0, 1e-15));
    assert_vec(h.p, DVec3::new(0.3, 0.4, 0.0), "p");
    assert_vec(h.ng, DVec3::Z, "ng");
    let phi = 0.4f64.atan2(0.3);
    assert_uv(h.uv, DVec2::new(0.5, phi / TAU));
    assert_vec(h.dpdu, DVec3::new(0.6, 0.8, 0.0), "dpdu");
    assert_vec(h.dpdv, TAU * DVec3::new(-0.4, 0.3, 0.0), "dpdv");
    // φ wraps to [0, 2π): the −y axis is φ = 3π/2.
    let h = hit(&s, &ray([0.0, -0.5, 1.0], [0.0, 0.0, -1.0]));
    assert_uv(h.uv, DVec2::new(0.5, 0.75));
    assert!(miss(&s, &ray([0.8, 0.61, 1.0], [0.0, 0.0, -1.0])));
    assert!(miss(&s, &ray([0.0, 0.0, 1.0], [1.0, 0.0, 0.0])));
}

#[test]
fn disk_scaled_and_flipped() {
    let m = DMat4::from_translation(DVec3::new(0.0, 0.0, -2.0))
        * DMat4::from_scale(DVec3::new(2.0, 3.0, 1.0));
    let s = Shape::Disk(Disk::new(m, true));
    let h = hit(&s, &ray([1.0, 1.5, 0.0], [0.0, 0.0, -1.0]));
    assert!(close(h.t, 2.0, 1e-15));
    assert_vec(h.ng, -DVec3::Z, "ng");
    // Object point (0.5, 0.5): r = 1/√2, φ = π/4.
    assert_uv(h.uv, DVec2::new(0.5f64.sqrt(), 0.125));
    assert!(close(s.area(), 6.0 * PI, 1e-14));
    assert!(miss(&s, &ray([2.1, 0.0, 1.0], [0.0, 0.0, -1.0])));
    let (lo, hi) = s.primitive_bounds(0);
    assert_vec(lo, DVec3::new(-2.0, -3.0, -2.0), "lo");
    assert_vec(hi, DVec3::new(2.0, 3.0, -2.0), "hi");
}

// ---- sphere -------------------------------------------------------------

#[test]
fn sphere_hits() {
    let c = DVec3::new(1.0, 2.0, 3.0);
    let s = Shape::Sphere(Sphere::new(c, 2.0, DMat4::IDENTITY, false));
    // Equator at φ = 0, with a non-unit direction.
    let h = hit(&s, &ray([10.0, 2.0, 3.0], [-2.0, 0.0, 0.0]));
    assert!(close(h.t, 3.5, 1e-14));
    assert_vec(h.p, DVec3::new(3.0, 2.0, 3.0), "p");
    assert_vec(h.ng, DVec3::X, "ng");
    assert_uv(h.uv, DVec2::new(0.0, 0.5));
    assert_vec(h.dpdu, DVec3::new(0.0, 4.0 * PI, 0.0), "dpdu");
    assert_vec(h.dpdv, DVec3::new(0.0, 0.0, -2.0 * PI), "dpdv");
    // φ = π/2.
    let h = hit(&s, &ray([1.0, 10.0, 3.0], [0.0, -1.0, 0.0]));
    assert!(close(h.t, 6.0, 1e-14));
    assert_vec(h.ng, DVec3::Y, "ng");
    assert_uv(h.uv, DVec2::new(0.25, 0.5));
    assert_vec(h.dpdu, DVec3::new(-4.0 * PI, 0.0, 0.0), "dpdu");
    // An oblique hit: θ = π/3 at φ = π (−x side).
    let local = DVec3::new(-(PI / 3.0).sin(), 0.0, (PI / 3.0).cos());
    let target = c + 2.0 * local;
    let o = target + DVec3::new(-1.0, 0.5, 2.0);
    let h = hit(&s, &Ray::new(o, target - o));
    assert!(close(h.t, 1.0, 1e-12));
    assert_vec(h.p, target, "p");
    assert_vec(h.ng, local, "ng");
    assert!((h.uv - DVec2::new(0.5, 1.0 / 3.0)).length() < 1e-12);
    // The top pole from above: uv (·, 0) and a normal +z.
    let h = hit(&s, &ray([1.0, 2.0, 10.0], [0.0, 0.0, -1.0]));
    assert!(close(h.t, 5.0, 1e-14));
    assert_vec(h.ng, DVec3::Z, "ng");
    assert!(h.uv.y.abs() < 1e-12);
    assert!(h.ng.is_finite() && h.dpdu.is_finite() && h.dpdv.is_finite());
}

#[test]
fn sphere_from_inside_and_windows() {
    let c = DVec3::new(1.0, 2.0, 3.0);
    let s = Shape::Sphere(Sphere::new(c, 2.0, DMat4::IDENTITY, false));
    let r = Ray::new(c, DVec3::Z);
    let h = hit(&s, &r);
    assert!(close(h.t, 2.0, 1e-15));
    assert_vec(h.p, c + 2.0 * DVec3::Z, "p");
    // Outward, not toward the ray.
    assert_vec(h.ng, DVec3::Z, "ng");
    // The far side when the near one is outside the window.
    let r = ray([1.0, 2.0, 10.0], [0.0, 0.0, -1.0]);
    let h = s.intersect(0, &r, 5.5, f64::INFINITY).unwrap();
    assert!(close(h.t, 9.0, 1e-14));
    assert_vec(h.ng, -DVec3::Z, "ng");
    assert!(s.intersect(0, &r, 0.0, 4.9).is_none());
    assert!(s.intersect(0, &r, 9.1, 100.0).is_none());
    // Flipped: inward.
    let f = Shape::Sphere(Sphere::new(c, 2.0, DMat4::IDENTITY, true));
    assert_vec(hit(&f, &r).ng, -DVec3::Z, "flipped ng");
    // Misses, and a grazing (tangent) ray stays finite.
    assert!(miss(&s, &ray([10.0, 10.0, 10.0], [1.0, 0.0, 0.0])));
    assert!(miss(&s, &ray([10.0, 2.0, 3.0], [1.0, 0.0, 0.0])));
    assert!(miss(&s, &ray([3.0001, 2.0, 10.0], [0.0, 0.0, -1.0])));
    if let Some(h) = s.intersect(0, &ray([3.0, 2.0, 10.0], [0.0, 0.0, -1.0]), 0.0, 1e9) {
        assert!((h.p - DVec3::new(3.0, 2.0, 3.0)).length() < 1e-6);
        assert!(h.ng.is_finite());
    }
    // A far origin keeps precision.
    let h = hit(&s, &ray([1.0e7, 2.0, 3.0], [-1.0, 0.0, 0.0]));
    assert!(close(h.t, 1.0e7 - 3.0, 1e-15));
}

#[test]
fn sphere_under_non_uniform_to_world() {
    // Unit sphere → ellipsoid with semi-axes (1, 1, 2).
    let m = DMat4::from_scale(DVec3::new(1.0, 1.0, 2.0));
    let s = Shape::Sphere(Sphere::new(DVec3::ZERO, 1.0, m, false));
    // Object point (sin θ, 0, cos θ) with θ = π/4 → world (√½, 0, 2√½).
    let k = 0.5f64.sqrt();
    let target = DVec3::new(k, 0.0, 2.0 * k);
    let h = hit(&s, &Ray::new(target + DVec3::X, -DVec3::X));
    assert!(close(h.t, 1.0, 1e-12));
    assert_vec(h.p, target, "p");
    // Normal by the inverse transpose: ∝ (k, 0, k/2).
    assert_vec(h.ng, DVec3::new(1.0, 0.0, 0.5).normalize(), "ng");
    assert!((h.uv - DVec2::new(0.0, 0.25)).length() < 1e-12);
    assert_vec(h.dpdv, PI * DVec3::new(k, 0.0, -2.0 * k), "dpdv");
    // Prolate spheroid: 2πa²(1 + c/(a e) asin e), e = √(1 − a²/c²).
    let e = (1.0 - 0.25f64).sqrt();
    let exact = TAU * (1.0 + 2.0 / e * e.asin());
    assert!(close(s.area(), exact, 1e-9), "{} vs {exact}", s.area());
    let (lo, hi) = s.primitive_bounds(0);
    assert_vec(lo, DVec3::new(-1.0, -1.0, -2.0), "lo");
    assert_vec(hi, DVec3::new(1.0, 1.0, 2.0), "hi");
}

// ---- cylinder -----------------------------------------------------------

#[test]
fn cylinder_hits() {
    let s = Shape::Cylinder(Cylinder::new(
        DVec3::ZERO,
        DVec3::new(0.0, 0.0, 2.0),
        0.5,
        DMat4::IDENTITY,
        false,
    ));
    let h = hit(&s, &ray([5.0, 0.0, 1.0], [-1.0, 0.0, 0.0]));
    assert!(close(h.t, 4.5, 1e-14));
    assert_vec(h.p, DVec3::new(0.5, 0.0, 1.0), "p");
    assert_vec(h.ng, DVec3::X, "ng");
    assert_uv(h.uv, DVec2::new(0.0, 0.5));
    assert_vec(h.dpdu, DVec3::new(0.0, PI, 0.0), "dpdu");
    assert_vec(h.dpdv, DVec3::new(0.0, 0.0, 2.0), "dpdv");
    // From inside: the normal stays outward.
    let h = hit(&s, &ray([0.0, 0.0, 1.5], [0.0, 2.0, 0.0]));
    assert!(close(h.t, 0.25, 1e-14));
    assert_vec(h.ng, DVec3::Y, "ng");
    assert_uv(h.uv, DVec2::new(0.25, 0.75));
    // In through the open end, onto the inner wall.
    let h = hit(&s, &ray([0.0, 0.0, -1.0], [0.25, 0.0, 1.0]));
    assert!(close(h.t, 2.0, 1e-14));
    assert_vec(h.p, DVec3::new(0.5, 0.0, 1.0), "p");
    assert_vec(h.ng, DVec3::X, "ng");
    // No caps: along the axis, and past the ends.
    assert!(miss(&s, &ray([0.0, 0.0, -1.0], [0.0, 0.0, 1.0])));
    assert!(miss(&s, &ray([5.0, 0.0, 2.01], [-1.0, 0.0, 0.0])));
    assert!(miss(&s, &ray([5.0, 0.0, -0.01], [-1.0, 0.0, 0.0])));
    // The far wall when the window starts past the near one.
    let r = ray([5.0, 0.0, 1.0], [-1.0, 0.0, 0.0]);
    let h = s.intersect(0, &r, 4.6, 10.0).unwrap();
    assert!(close(h.t, 5.5, 1e-14));
    assert_vec(h.ng, -DVec3::X, "ng");
    let f = Shape::Cylinder(Cylinder::new(
        DVec3::ZERO,
        DVec3::new(0.0, 0.0, 2.0),
        0.5,
        DMat4::IDENTITY,
        true,
    ));
    assert_vec(hit(&f, &r).ng, -DVec3::X, "flipped ng");
    assert!(close(s.area(), TAU * 0.5 * 2.0, 1e-12));
}

#[test]
fn cylinder_oblique_axis_and_to_world() {
    let p0 = DVec3::new(1.0, 1.0, 1.0);
    let p1 = DVec3::new(3.0, 1.0, 1.0);
    let m = DMat4::from_translation(DVec3::new(0.0, 0.0, 5.0));
    let s = Shape::Cylinder(Cylinder::new(p0, p1, 0.25, m, false));
    // Axis along +x through (·, 1, 6): a ray down −z at x = 2.5 hits the top.
    let h = hit(&s, &ray([2.5, 1.0, 10.0], [0.0, 0.0, -1.0]));
    assert!(close(h.t, 3.75, 1e-14));
    assert_vec(h.ng, DVec3::Z, "ng");
    assert!(close(h.uv.y, 0.75, 1e-14));
    assert!(close(s.area(), TAU * 0.25 * 2.0, 1e-12));
    let (lo, hi) = s.primitive_bounds(0);
    assert_vec(lo, DVec3::new(1.0, 0.75, 5.75), "lo");
    assert_vec(hi, DVec3::new(3.0, 1.25, 6.25), "hi");
}

#[test]
fn areas() {
    let sphere = Shape::Sphere(Sphere::new(DVec3::ONE, 1.5, DMat4::IDENTITY, false));
    assert!(close(sphere.area(), 4.0 * PI * 2.25, 1e-14));
    let scaled = Shape::Sphere(Sphere::new(
        DVec3::ZERO,
        1.5,
        DMat4::from_rotation_x(0.3) * DMat4::from_scale(DVec3::splat(2.0)),
        false,
    ));
    assert!(close(scaled.area(), 4.0 * PI * 9.0, 1e-12));
    let rect = Shape::Rectangle(Rectangle::new(
        DMat4::from_scale(DVec3::new(3.0, 0.5, 7.0)),
        false,
    ));
    assert!(close(rect.area(), 6.0, 1e-14));
    let disk = Shape::Disk(Disk::new(DMat4::from_scale(DVec3::splat(2.0)), false));
    assert!(close(disk.area(), 4.0 * PI, 1e-14));
    let cyl = Shape::Cylinder(Cylinder::new(
        DVec3::ZERO,
        DVec3::new(1.0, 2.0, 2.0),
        0.5,
        DMat4::from_scale(DVec3::splat(2.0)),
        false,
    ));
    // r = 1, L = 6 after the scale.
    assert!(close(cyl.area(), TAU * 6.0, 1e-12));
    let tri = Shape::Mesh(TriangleMesh {
        positions: vec![DVec3::ZERO, DVec3::X * 2.0, DVec3::Y * 3.0],
        triangles: vec![[0, 1, 2]],
        ..Default::default()
    });
    assert!(close(tri.area(), 3.0, 1e-15));
}

// ---- triangle meshes ----------------------------------------------------

fn one_triangle() -> TriangleMesh {
    TriangleMesh {
        positions: vec![
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(2.0, 0.0, 0.0),
            DVec3::new(0.0, 2.0, 0.0),
        ],
        triangles: vec![[0, 1, 2]],
        ..Default::default()
    }
}

#[test]
fn mesh_hit_default_uv_is_barycentric() {
    let s = Shape::Mesh(one_triangle());
    let h = hit(&s, &ray([0.5, 0.25, 2.0], [0.0, 0.0, -4.0]));
    assert!(close(h.t, 0.5, 1e-15));
    assert_vec(h.p, DVec3::new(0.5, 0.25, 0.0), "p");
    assert_vec(h.ng, DVec3::Z, "ng");
    assert_vec(h.ns, DVec3::Z, "ns");
    // b1 = x/2, b2 = y/2.
    assert_uv(h.uv, DVec2::new(0.25, 0.125));
    assert_vec(h.dpdu, DVec3::new(2.0, 0.0, 0.0), "dpdu");
    assert_vec(h.dpdv, DVec3::new(0.0, 2.0, 0.0), "dpdv");
    // Edges and vertices are inclusive; outside misses.
    assert!(!miss(&s, &ray([1.0, 1.0, 1.0], [0.0, 0.0, -1.0])));
    assert!(!miss(&s, &ray([0.0, 0.0, 1.0], [0.0, 0.0, -1.0])));
    assert!(miss(&s, &ray([1.01, 1.0, 1.0], [0.0, 0.0, -1.0])));
    // In the triangle's plane.
    assert!(miss(&s, &ray([-1.0, 0.5, 0.0], [1.0, 0.0, 0.0])));
}

#[test]
fn mesh_uvs_normals_and_transform() {
    let mut m = one_triangle();
    m.uvs = Some(vec![
        DVec2::new(0.0, 0.0),
        DVec2::new(0.0, 1.0),
        DVec2::new(1.0, 0.0),
    ]);
    // Vertex normals tilted, and given against the winding on purpose.
    m.normals = Some(vec![
        DVec3::new(0.0, 0.0, -1.0),
        DVec3::new(-1.0, 0.0, -1.0),
        DVec3::new(0.0, 0.0, -1.0),
    ]);
    let s = Shape::Mesh(m.clone());
    let h = hit(&s, &ray([1.0, 0.5, 1.0], [0.0, 0.0, -1.0]));
    // b = (0.25, 0.5, 0.25): uv = 0.5 (0, 1) + 0.25 (1, 0).
    assert_uv(h.uv, DVec2::new(0.25, 0.5));
    // u runs along +y (2 per unit), v along +x.
    assert_vec(h.dpdu, DVec3::new(0.0, 2.0, 0.0), "dpdu");
    assert_vec(h.dpdv, DVec3::new(2.0, 0.0, 0.0), "dpdv");
    // Interpolated (−0.5, 0, −1), turned into ng's hemisphere.
    assert_vec(h.ns, DVec3::new(0.5, 0.0, 1.0).normalize(), "ns");
    assert_vec(h.ng, DVec3::Z, "ng");

    // Degenerate uvs fall back to an orthonormal tangent pair.
    let mut d = one_triangle();
    d.uvs = Some(vec![DVec2::ZERO; 3]);
    let h = hit(&Shape::Mesh(d), &ray([0.5, 0.5, 1.0], [0.0, 0.0, -1.0]));
    assert!(close(h.dpdu.length(), 1.0, 1e-12) && close(h.dpdv.length(), 1.0, 1e-12));
    assert!(h.dpdu.dot(h.ng).abs() < 1e-12 && h.dpdv.dot(h.ng).abs() < 1e-12);

    // An affine map: positions by it, normals by its inverse transpose.
    let mut n = one_triangle();
    n.normals = Some(vec![DVec3::new(0.0, 1.0, 1.0); 3]);
    let t = n.transformed(DMat4::from_scale(DVec3::new(1.0, 2.0, 1.0)));
    assert_vec(t.positions[2], DVec3::new(0.0, 4.0, 0.0), "position");
    assert_vec(
        t.normals.as_ref().unwrap()[0],
        DVec3::new(0.0, 0.5, 1.0).normalize(),
        "normal",
    );
    assert!(!t.flip_normals);
    // A mirror keeps ng on the side of the vertex normals.
    let mirrored = one_triangle().transformed(DMat4::from_scale(DVec3::new(-1.0, 1.0, 1.0)));
    assert!(mirrored.flip_normals);
    let h = hit(
        &Shape::Mesh(mirrored),
        &ray([-0.5, 0.5, 1.0], [0.0, 0.0, -1.0]),
    );
    assert_vec(h.ng, DVec3::Z, "mirrored ng");
}

/// A `n × n` grid of the unit square, two triangles a cell.
fn grid(n: u32) -> TriangleMesh {
    let mut m = TriangleMesh::default();
    for j in 0..=n {
        for i in 0..=n {
            m.positions.push(DVec3::new(
                f64::from(i) / f64::from(n),
                f64::from(j) / f64::from(n),
                0.0,
            ));
        }
    }
    let at = |i: u32, j: u32| j * (n + 1) + i;
    for j in 0..n {
        for i in 0..n {
            m.triangles.push([at(i, j), at(i + 1, j), at(i + 1, j + 1)]);
            m.triangles.push([at(i, j), at(i + 1, j + 1), at(i, j + 1)]);
        }
    }
    m
}

#[test]
fn mesh_has_no_cracks_on_edges_and_vertices() {
    let n = 8;
    let accel = Accel::new(vec![Shape::Mesh(grid(n))]);
    let mut rng = Rng(7);
    let mut tested = 0;
    for j in 0..=n {
        for i in 0..=n {
            let (x, y) = (f64::from(i) / f64::from(n), f64::from(j) / f64::from(n));
            // Vertices, points on the axis-aligned edges and on diagonals.
            let h = 0.5 / f64::from(n);
            for (px, py) in [(x, y), (x + h, y), (x, y + h), (x + h, y + h)] {
                // Only interior points: on the outer boundary, rounding of
                // the origin may legitimately miss.
                if !(px > 0.0 && px < 1.0 && py > 0.0 && py < 1.0) {
                    continue;
                }
                for _ in 0..4 {
                    let d = DVec3::new(rng.sym(), rng.sym(), -1.0 - rng.unit());
                    let target = DVec3::new(px, py, 0.0);
                    let o = target - 3.0 * d;
                    let hit = accel.intersect(&Ray::new(o, d), 0.0, f64::INFINITY);
                    let hit = hit.unwrap_or_else(|| panic!("crack at ({px}, {py}) for {d}"));
                    assert!((hit.p - target).length() < 1e-12);
                    tested += 1;
                }
            }
        }
    }
    assert!(tested > 700, "{tested}");
}

// ---- the accelerator ------------------------------------------------------

fn small_scene() -> Vec<Shape> {
    vec![
        // 0: a floor 20 × 20 at z = 0.
        Shape::Rectangle(Rectangle::new(
            DMat4::from_scale(DVec3::new(10.0, 10.0, 1.0)),
            false,
        )),
        // 1: a sphere floating above it, z in [0.5, 2.5].
        Shape::Sphere(Sphere::new(
            DVec3::new(0.0, 0.0, 1.5),
            1.0,
            DMat4::IDENTITY,
            false,
        )),
        // 2: a disk above, at z = 5.
        Shape::Disk(Disk::new(
            DMat4::from_translation(DVec3::new(0.0, 0.0, 5.0)),
            false,
        )),
        // 3: a triangle standing at x = 4.
        Shape::Mesh(TriangleMesh {
            positions: vec![
                DVec3::new(4.0, -1.0, 0.0),
                DVec3::new(4.0, 1.0, 0.0),
                DVec3::new(4.0, 0.0, 2.0),
            ],
            triangles: vec![[0, 1, 2]],
            ..Default::default()
        }),
    ]
}

#[test]
fn accel_nearest_and_occluded() {
    let accel = Accel::new(small_scene());
    assert_eq!(accel.shapes().len(), 4);
    let down = ray([0.0, 0.0, 10.0], [0.0, 0.0, -1.0]);
    let h = accel.intersect(&down, 0.0, f64::INFINITY).unwrap();
    assert_eq!(h.shape, 2);
    assert!(close(h.t, 5.0, 1e-15));
    let h = accel.intersect(&down, 5.5, f64::INFINITY).unwrap();
    assert_eq!(h.shape, 1);
    assert!(close(h.t, 7.5, 1e-14));
    let h = accel.intersect(&down, 8.0, f64::INFINITY).unwrap();
    assert_eq!(h.shape, 1);
    assert!(close(h.t, 9.5, 1e-14));
    // Past the sphere's far side, the floor.
    let h = accel.intersect(&down, 9.6, f64::INFINITY).unwrap();
    assert_eq!(h.shape, 0);
    assert!(close(h.t, 10.0, 1e-14));
    assert!(accel.intersect(&down, 10.5, f64::INFINITY).is_none());
    assert!(accel.intersect(&down, 0.0, 4.5).is_none());
    // Sideways into the triangle, with a non-unit direction.
    let side = ray([10.0, 0.0, 0.5], [-3.0, 0.0, 0.0]);
    let h = accel.intersect(&side, 0.0, f64::INFINITY).unwrap();
    assert_eq!(h.shape, 3);
    assert!(close(h.t, 2.0, 1e-14));
    // Shadow rays.
    assert!(accel.occluded(&down, 0.0, f64::INFINITY));
    assert!(!accel.occluded(&down, 0.0, 4.9));
    assert!(accel.occluded(&down, 5.5, 8.0));
    assert!(!accel.occluded(&down, 5.5, 7.4));
    assert!(!accel.occluded(&ray([0.0, 0.0, 10.0], [0.0, 0.0, 1.0]), 0.0, f64::INFINITY));
    // A shadow ray leaving the floor upward, beside the sphere.
    let up = ray([3.0, 3.0, 0.0], [0.0, 0.0, 1.0]);
    assert!(!accel.occluded(&up, 1e-6, f64::INFINITY));
    // From the floor towards a light behind the sphere.
    let toward = Ray::new(DVec3::new(-3.0, 0.0, 0.0), DVec3::new(6.0, 0.0, 2.0));
    assert!(accel.occluded(&toward, 1e-6, 1.0));
}

#[test]
fn accel_empty_scene_and_degenerate_rays() {
    let accel = Accel::new(Vec::new());
    let r = ray([0.0, 0.0, 0.0], [0.0, 0.0, 1.0]);
    assert!(accel.intersect(&r, 0.0, f64::INFINITY).is_none());
    assert!(!accel.occluded(&r, 0.0, f64::INFINITY));
    let accel = Accel::new(vec![Shape::Mesh(TriangleMesh::default())]);
    assert!(accel.intersect(&r, 0.0, f64::INFINITY).is_none());
    let accel = Accel::new(small_scene());
    assert!(accel
        .intersect(&ray([0.0, 0.0, 1.0], [0.0, 0.0, 0.0]), 0.0, 1.0)
        .is_none());
    // Axis-parallel rays along a flat shape's plane (zero-thickness box).
    assert!(accel
        .intersect(&ray([-20.0, 0.5, 0.0], [1.0, 0.0, 0.0]), 0.0, f64::INFINITY)
        .is_some_and(|h| h.shape != 0));
    // A single analytic shape.
    let one = Accel::new(vec![Shape::Disk(Disk::new(DMat4::IDENTITY, false))]);
    let h = one
        .intersect(&ray([0.1, 0.1, 3.0], [0.0, 0.0, -1.0]), 0.0, f64::INFINITY)
        .unwrap();
    assert_eq!(h.shape, 0);
    assert!(close(h.t, 3.0, 1e-15));
}

/// A small deterministic generator, so the test needs no dependency.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        // SplitMix64.
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn sym(&mut self) -> f64 {
        2.0 * self.unit() - 1.0
    }
    fn vec(&mut self) -> DVec3 {
        DVec3::new(self.sym(), self.sym(), self.sym())
    }
}

fn random_mesh(rng: &mut Rng, triangles: usize) -> TriangleMesh {
    let mut m = TriangleMesh::default();
    for k in 0..triangles {
        let c = 3.0 * rng.vec();
        for _ in 0..3 {
            m.positions.push(c + 0.6 * rng.vec());
        }
        let b = 3 * k as u32;
        m.triangles.push([b, b + 1, b + 2]);
    }
    m
}

fn brute_force(shapes: &[Shape], r: &Ray, t_min: f64, t_max: f64) -> Option<SurfaceHit> {
    let mut best: Option<SurfaceHit> = None;
    for (s, shape) in shapes.iter().enumerate() {
        for p in 0..shape.primitive_count() {
            let t_hi = best.map_or(t_max, |b| b.t);
            if let Some(mut h) = shape.intersect(p, r, t_min, t_hi) {
                h.shape = s;
                best = Some(h);
            }
        }
    }
    best
}

#[test]
fn accel_matches_brute_force() {
    let mut rng = Rng(2024);
    let shapes = vec![
        Shape::Mesh(random_mesh(&mut rng, 400)),
        Shape::Sphere(Sphere::new(
            DVec3::new(0.5, -0.5, 0.2),
            0.7,
            DMat4::IDENTITY,
            false,
        )),
        Shape::Mesh(random_mesh(&mut rng, 50)),
        Shape::Cylinder(Cylinder::new(
            DVec3::new(-2.0, 0.0, -2.0),
            DVec3::new(-2.0, 0.0, 2.0),
            0.4,
            DMat4::from_rotation_y(0.4),
            false,
        )),
    ];
    let accel = Accel::new(shapes.clone());
    let mut hits = 0;
    for k in 0..1200 {
        let o = 6.0 * rng.vec();
        // Aim at the scene mostly; vary the length of d.
        let target = 2.5 * rng.vec();
        let d = (target - o) * (0.1 + 3.0 * rng.unit());
        let r = Ray::new(o, d);
        let (t_min, t_max) = if k % 4 == 0 {
            (0.3 * rng.unit(), 0.3 + rng.unit())
        } else {
            (0.0, f64::INFINITY)
        };
        let want = brute_force(&shapes, &r, t_min, t_max);
        let got = accel.intersect(&r, t_min, t_max);
        match (want, got) {
            (None, None) => {}
            (Some(w), Some(g)) => {
                assert!((w.t - g.t).abs() <= 1e-9, "ray {k}: t {} vs {}", w.t, g.t);
                assert_eq!(w.shape, g.shape, "ray {k}");
                hits += 1;
            }
            (w, g) => panic!("ray {k}: brute force {w:?}, accel {g:?}"),
        }
        assert_eq!(accel.occluded(&r, t_min, t_max), want.is_some(), "ray {k}");
    }
    assert!(hits > 300, "only {hits} hits");
}

#[test]
fn accel_is_sync_and_deterministic() {
    fn assert_sync<T: Sync + Send>() {}
    assert_sync::<Accel>();
    let mut rng = Rng(99);
    let accel = Accel::new(vec![Shape::Mesh(random_mesh(&mut rng, 300))]);
    let rays: Vec<Ray> = (0..500)
        .map(|_| Ray::new(6.0 * rng.vec(), rng.vec()))
        .collect();
    let trace = || -> Vec<Option<SurfaceHit>> {
        rays.iter()
            .map(|r| accel.intersect(r, 0.0, f64::INFINITY))
            .collect()
    };
    let serial = trace();
    let parallel: Vec<Vec<Option<SurfaceHit>>> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..4).map(|_| s.spawn(trace)).collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for p in parallel {
        assert_eq!(p, serial);
    }
    // A rebuilt accel gives the same hits too.
    let again = Accel::new(accel.shapes().to_vec());
    let rebuilt: Vec<_> = rays
        .iter()
        .map(|r| again.intersect(r, 0.0, f64::INFINITY))
        .collect();
    assert_eq!(rebuilt, serial);
}

#[test]
fn accel_far_origin_and_tiny_scene() {
    // A tiny triangle far from the origin, seen from far away.
    let c = DVec3::new(1000.0, -2000.0, 500.0);
    let m = TriangleMesh {
        positions: vec![
            c,
            c + DVec3::new(1e-3, 0.0, 0.0),
            c + DVec3::new(0.0, 1e-3, 0.0),
        ],
        triangles: vec![[0, 1, 2]],
        ..Default::default()
    };
    let accel = Accel::new(vec![Shape::Mesh(m)]);
    let target = c + DVec3::new(2e-4, 2e-4, 0.0);
    let o = target + DVec3::new(1e4, 3e4, 5e4);
    let h = accel
        .intersect(&Ray::new(o, target - o), 0.0, f64::INFINITY)
        .expect("hit");
    assert!(close(h.t, 1.0, 1e-9));
    // Nearly axis-aligned directions (components far below f32 epsilon).
    let o = target + DVec3::new(1e-12, -1e-12, 7.0);
    let h = accel.intersect(
        &Ray::new(o, DVec3::new(-1e-13, 1e-13, -1.0)),
        0.0,
        f64::INFINITY,
    );
    assert!(h.is_some());
}
