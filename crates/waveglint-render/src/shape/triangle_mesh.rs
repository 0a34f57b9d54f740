//! Indexed triangle meshes and their watertight ray test.

use glam::{DMat3, DMat4, DVec2, DVec3};

use super::SurfaceHit;
use crate::ray::Ray;

/// An indexed triangle mesh in world space (after [`TriangleMesh::transformed`]).
///
/// Every index in `triangles` must be below `positions.len()`, and `normals`
/// and `uvs`, when present, have one entry per position (the loaders check
/// this; intersecting a mesh that breaks it panics).
///
/// Without `uvs` the hit's uv is Mitsuba's default, the barycentrics
/// `(b1, b2)`, with `dpdu = p1 − p0` and `dpdv = p2 − p0`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriangleMesh {
    /// Vertex positions.
    pub positions: Vec<DVec3>,
    /// Per-vertex shading normals (need not be unit).
    pub normals: Option<Vec<DVec3>>,
    /// Per-vertex texture coordinates.
    pub uvs: Option<Vec<DVec2>>,
    /// Vertex indices, counter-clockwise about the geometric normal.
    pub triangles: Vec<[u32; 3]>,
    /// Turn the geometric (and so the shading) normal around.
    pub flip_normals: bool,
}

impl TriangleMesh {
    /// The mesh mapped by the affine `to_world`: positions by the map,
    /// normals by its inverse transpose, renormalised.
    ///
    /// A mirroring map (negative determinant) turns the winding, and so the
    /// geometric normal, inside out; this toggles `flip_normals` to keep `ng`
    /// on the side the vertex normals (and the analytic shapes under the same
    /// map) point to. So set `flip_normals` *before* calling this.
    #[must_use]
    pub fn transformed(mut self, to_world: DMat4) -> Self {
        let linear = DMat3::from_mat4(to_world);
        let normal_matrix = linear.inverse().transpose();
        for p in &mut self.positions {
            *p = to_world.transform_point3(*p);
        }
        if let Some(normals) = &mut self.normals {
            for n in normals {
                *n = (normal_matrix * *n).normalize_or_zero();
            }
        }
        if linear.determinant() < 0.0 {
            self.flip_normals = !self.flip_normals;
        }
        self
    }

    /// `Err` naming the first vertex whose position, normal or uv is not
    /// finite (a NaN or infinite coordinate in the file), which would make
    /// its triangles vanish or poison the hierarchy's bounds.
    pub fn check_finite(&self) -> Result<(), String> {
        let bad = |what: &str, i: usize, v: &dyn std::fmt::Debug| {
            Err(format!("vertex {i} has a non-finite {what} {v:?}"))
        };
        if let Some(i) = self.positions.iter().position(|p| !p.is_finite()) {
            return bad("position", i, &self.positions[i]);
        }
        if let Some(n) = &self.normals {
            if let Some(i) = n.iter().position(|v| !v.is_finite()) {
                return bad("normal", i, &n[i]);
            }
        }
        if let Some(uv) = &self.uvs {
            if let Some(i) = uv.iter().position(|v| !v.is_finite()) {
                return bad("uv", i, &uv[i]);
            }
        }
        Ok(())
    }

    /// Vertex positions of triangle `i`.
    fn vertices(&self, i: usize) -> [DVec3; 3] {
        self.triangles[i].map(|k| self.positions[k as usize])
    }

    /// World AABB of triangle `i`.
    pub(super) fn triangle_bounds(&self, i: usize) -> (DVec3, DVec3) {
        let [a, b, c] = self.vertices(i);
        (a.min(b).min(c), a.max(b).max(c))
    }

    /// Area of triangle `i`.
    pub(super) fn triangle_area(&self, i: usize) -> f64 {
        let [a, b, c] = self.vertices(i);
        0.5 * (b - a).cross(c - a).length()
    }

    /// A point of triangle `i` uniform in area and its geometric normal (as
    /// oriented by `flip_normals`).
    pub(super) fn sample_triangle(&self, i: usize, u: [f64; 2]) -> (DVec3, DVec3) {
        let [a, b, c] = self.vertices(i);
        let (b1, b2) = crate::warp::square_to_triangle(u);
        let p = (1.0 - b1 - b2) * a + b1 * b + b2 * c;
        let n = (b - a).cross(c - a).normalize_or_zero();
        (p, if self.flip_normals { -n } else { n })
    }

    /// Total area of the triangles.
    pub(super) fn area(&self) -> f64 {
        (0..self.triangles.len())
            .map(|i| {
                let [a, b, c] = self.vertices(i);
                0.5 * (b - a).cross(c - a).length()
            })
            .sum()
    }

    /// `(t, barycentrics)` of the hit of triangle `i` in `(t_min, t_max)`;
    /// a degenerate triangle (no normal) is never hit.
    pub(super) fn preliminary(
        &self,
        i: usize,
        ray: &Ray,
        t_min: f64,
        t_max: f64,
    ) -> Option<(f64, [f64; 3])> {
        let [p0, p1, p2] = self.vertices(i);
        let (t, b) = watertight(ray, p0, p1, p2)?;
        if !(t > t_min && t < t_max) {
            return None;
        }
        (p1 - p0).cross(p2 - p0).try_normalize()?;
        Some((t, b))
    }

    /// The surface data of a hit that [`Self::preliminary`] found.
    pub(super) fn surface(&self, i: usize, t: f64, [b0, b1, b2]: [f64; 3]) -> SurfaceHit {
        let [p0, p1, p2] = self.vertices(i);
        let (e1, e2) = (p1 - p0, p2 - p0);
        let mut ng = e1.cross(e2).normalize();
        if self.flip_normals {
            ng = -ng;
        }
        let idx = self.triangles[i].map(|k| k as usize);
        let (uv, dpdu, dpdv) = match &self.uvs {
            None => (DVec2::new(b1, b2), e1, e2),
            Some(uvs) => {
                let [t0, t1, t2] = idx.map(|k| uvs[k]);
                let uv = b0 * t0 + b1 * t1 + b2 * t2;
                let (d1, d2) = (t1 - t0, t2 - t0);
                let det = d1.perp_dot(d2);
                // Relative test: a uv triangle that is (nearly) a line gives
                // no usable parameterisation.
                if det.abs() > 1e-12 * d1.length() * d2.length() && det.is_finite() {
                    let inv = 1.0 / det;
                    (
                        uv,
                        (d2.y * e1 - d1.y * e2) * inv,
                        (d1.x * e2 - d2.x * e1) * inv,
                    )
                } else {
                    let (s, t) = ng.any_orthonormal_pair();
                    (uv, s, t)
                }
            }
        };
        let ns = self
            .normals
            .as_ref()
            .and_then(|normals| {
                let [n0, n1, n2] = idx.map(|k| normals[k]);
                (b0 * n0 + b1 * n1 + b2 * n2).try_normalize()
            })
            .map_or(ng, |n| if n.dot(ng) < 0.0 { -n } else { n });
        SurfaceHit {
            t,
            // Barycentric interpolation is more accurate than o + t d.
            p: b0 * p0 + b1 * p1 + b2 * p2,
            ng,
            ns,
            uv,
            dpdu,
            dpdv,
            shape: 0,
        }
    }
}

/// Woop, Benthin and Wald's watertight ray–triangle test (JCGT 2013) in
/// f64: `(t, [b0, b1, b2])`. Edges are inclusive, and the edge function of an
/// edge shared by two triangles is computed from the same sheared vertices,
/// exactly negated, so a ray through a shared edge hits at least one of them.
fn watertight(ray: &Ray, p0: DVec3, p1: DVec3, p2: DVec3) -> Option<(f64, [f64; 3])> {
    let d = ray.d;
    let kz = d.abs().max_position();
    let (kx, ky) = ((kz + 1) % 3, (kz + 2) % 3);
    let sz = 1.0 / d[kz];
    let (sx, sy) = (d[kx] * sz, d[ky] * sz);
    let shear = |p: DVec3| {
        let q = p - ray.o;
        DVec3::new(q[kx] - sx * q[kz], q[ky] - sy * q[kz], sz * q[kz])
    };
    let (a, b, c) = (shear(p0), shear(p1), shear(p2));
    let u = c.x * b.y - c.y * b.x;
    let v = a.x * c.y - a.y * c.x;
    let w = b.x * a.y - b.y * a.x;
    if (u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0) {
        return None;
    }
    let det = u + v + w;
    // Zero: the ray is in the triangle's plane (or the triangle is a line).
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    let inv = 1.0 / det;
    let t = (u * a.z + v * b.z + w * c.z) * inv;
    Some((t, [u * inv, v * inv, w * inv]))
}
