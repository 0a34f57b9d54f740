//! Points on a shape for an area emitter: uniform in area (every shape), or
//! uniform in the solid angle a sphere subtends (seen from outside it).

use std::f64::consts::TAU;

use glam::DVec3;

use super::Shape;
use crate::distribution::Distribution1D;
use crate::ray::Ray;

/// A point drawn on a shape as seen from a shading point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShapeSample {
    /// The point, world space.
    pub p: DVec3,
    /// Its unit geometric normal (`flip_normals` applied).
    pub n: DVec3,
    /// Density per solid angle at the shading point.
    pub pdf: f64,
}

/// How a shape is sampled.
#[derive(Clone, Debug)]
enum Strategy {
    /// Uniform in area over one analytic primitive.
    Area,
    /// Uniform in area over a mesh: a triangle by its area, then a point.
    Triangles(Distribution1D),
    /// A round sphere: uniform in the cone it subtends from outside it.
    Sphere { center: DVec3, radius: f64 },
}

/// Samples points of one shape.
#[derive(Clone, Debug)]
pub struct ShapeSampler<'s> {
    shape: &'s Shape,
    strategy: Strategy,
    /// 1 / area.
    inv_area: f64,
}

impl<'s> ShapeSampler<'s> {
    /// A sampler for `shape`, or the reason it cannot be sampled: a sphere or
    /// cylinder under a non-uniform scale (uniform parameters are not uniform
    /// in area there) or a shape of no area.
    pub fn new(shape: &'s Shape) -> Result<Self, String> {
        let strategy = match shape {
            Shape::Rectangle(_) | Shape::Disk(_) => Strategy::Area,
            Shape::Cylinder(c) if c.is_circular() => Strategy::Area,
            Shape::Cylinder(_) => {
                return Err("an area emitter cannot be sampled on a cylinder that to_world makes elliptic; use a uniform scale".into())
            }
            Shape::Sphere(s) => match s.round() {
                Some((center, radius)) => Strategy::Sphere { center, radius },
                None => {
                    return Err("an area emitter cannot be sampled on a sphere that to_world makes an ellipsoid; use a uniform scale".into())
                }
            },
            Shape::Mesh(m) => {
                let areas: Vec<f64> = (0..m.triangles.len()).map(|i| m.triangle_area(i)).collect();
                Strategy::Triangles(
                    Distribution1D::new(&areas)
                        .ok_or("an area emitter needs a mesh with area")?,
                )
            }
        };
        let area = shape.area();
        if !(area > 0.0 && area.is_finite()) {
            return Err(format!(
                "an area emitter needs a shape of positive area, not {area}"
            ));
        }
        Ok(Self {
            shape,
            strategy,
            inv_area: 1.0 / area,
        })
    }

    /// A point uniform in area and its normal.
    fn sample_area(&self, u: [f64; 2]) -> (DVec3, DVec3) {
        match (&self.strategy, self.shape) {
            (Strategy::Triangles(d), Shape::Mesh(m)) => {
                let (i, _, rest) = d.sample(u[0]);
                m.sample_triangle(i, [rest, u[1]])
            }
            (_, Shape::Rectangle(s)) => s.sample(u),
            (_, Shape::Disk(s)) => s.sample(u),
            (_, Shape::Cylinder(s)) => s.sample(u),
            (Strategy::Sphere { center, radius }, Shape::Sphere(s)) => {
                let d = crate::warp::square_to_uniform_sphere(u);
                (*center + *radius * d, if s.flipped() { -d } else { d })
            }
            _ => unreachable!("the strategy is chosen from the shape in new"),
        }
    }

    /// A point drawn for shading point `p`, with its density per solid angle.
    #[must_use]
    pub fn sample(&self, p: DVec3, u: [f64; 2]) -> Option<ShapeSample> {
        if let Strategy::Sphere { center, radius } = self.strategy {
            if let Some(s) = self.sample_cone(p, center, radius, u) {
                return Some(s);
            }
        }
        let (q, n) = self.sample_area(u);
        let pdf = self.pdf_area_to_solid_angle(p, q, n);
        (pdf > 0.0 && pdf.is_finite()).then_some(ShapeSample { p: q, n, pdf })
    }

    /// The density per solid angle of drawing point `q` (normal `n`) from `p`.
    #[must_use]
    pub fn pdf(&self, p: DVec3, q: DVec3, n: DVec3) -> f64 {
        if let Strategy::Sphere { center, radius } = self.strategy {
            if let Some(cos_max) = cone_cos(p, center, radius) {
                return 1.0 / (TAU * (1.0 - cos_max));
            }
        }
        self.pdf_area_to_solid_angle(p, q, n)
    }

    fn pdf_area_to_solid_angle(&self, p: DVec3, q: DVec3, n: DVec3) -> f64 {
        let to = q - p;
        let d2 = to.length_squared();
        let cos = n.dot(to).abs() / d2.sqrt();
        if cos == 0.0 {
            return 0.0;
        }
        self.inv_area * d2 / cos
    }

    /// Uniform in the cone the sphere subtends from `p`; None from inside it.
    fn sample_cone(
        &self,
        p: DVec3,
        center: DVec3,
        radius: f64,
        u: [f64; 2],
    ) -> Option<ShapeSample> {
        let cos_max = cone_cos(p, center, radius)?;
        let axis = (center - p).normalize();
        let local = crate::warp::square_to_uniform_cone(u, cos_max);
        let (s, t) = axis.any_orthonormal_pair();
        let d = (local.x * s + local.y * t + local.z * axis).normalize();
        // The nearer intersection with the sphere; at the cone's rim the
        // ray grazes it, so take the closest approach there.
        let oc = p - center;
        let b = oc.dot(d);
        let c = oc.length_squared() - radius * radius;
        let disc = (b * b - c).max(0.0);
        let t_hit = -b - disc.sqrt();
        let q = Ray::new(p, d).at(t_hit.max(0.0));
        let outward = (q - center).normalize();
        let flipped = matches!(self.shape, Shape::Sphere(s) if s.flipped());
        Some(ShapeSample {
            p: q,
            n: if flipped { -outward } else { outward },
            pdf: 1.0 / (TAU * (1.0 - cos_max)),
        })
    }
}

/// cos of the half-angle of the cone a sphere subtends from `p`, or None
/// when p is inside (or on) it.
fn cone_cos(p: DVec3, center: DVec3, radius: f64) -> Option<f64> {
    let d2 = (center - p).length_squared();
    let r2 = radius * radius;
    if d2 <= r2 * (1.0 + 1e-9) {
        return None;
    }
    Some((1.0 - r2 / d2).max(0.0).sqrt())
}
