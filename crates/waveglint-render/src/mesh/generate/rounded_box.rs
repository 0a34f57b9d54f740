//! A box with rounded edges and corners (the laptop's base and lid), with
//! uv that follow its faces and its edge band.
//!
//! Touches nothing but the mesh it builds.
//!
//! The box is centred at the origin, `size` = (W, D, T) along x, y, z, every
//! edge rounded with radius ρ: the inner box [±a, ±b, ±c] = (W/2, D/2, T/2) − ρ
//! grown by ρ. Three pieces, each with uv right-handed about the outward
//! normal and in metres of surface:
//! - the top face (z = T/2), uv = (x, y), and the bottom, uv = (x, −y):
//!   exact lengths;
//! - the band around the edges: the profile of a side (a quarter circle, the
//!   flat side of height 2c, a quarter circle) swept around the inner
//!   rectangle, u the distance along the rectangle's perimeter (ρ φ at its
//!   corners), v the arc length up the profile from the bottom face. On the
//!   straight sides this is exact; at the four corners u is stretched by
//!   d / ρ, d the distance from the corner's axis (exact on the flat side,
//!   shrinking to a point where the band meets the faces), and stays
//!   orthogonal to v.

use std::f64::consts::FRAC_PI_2;

use glam::{DVec2, DVec3};

use super::builder::MeshBuilder;
use super::profile::Profile;
use crate::error::{Error, Result};
use crate::shape::TriangleMesh;

/// A rounded box; see the module's description.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RoundedBox {
    /// (W, D, T) in metres.
    pub size: DVec3,
    /// ρ, the radius of every edge.
    pub radius: f64,
    /// The longest edge of a triangle on the flat parts, metres.
    pub step: f64,
    /// Steps along each quarter circle.
    pub arc_segments: usize,
}

/// Generated meshes stay below this many vertices.
pub const MAX_VERTICES: usize = 4_000_000;

impl RoundedBox {
    /// The mesh, closed and outward facing.
    ///
    /// # Errors
    /// [`Error::Invalid`] unless 0 < 2ρ < W, D and 2ρ ≤ T, the step is
    /// positive and the mesh stays within [`MAX_VERTICES`].
    pub fn mesh(&self) -> Result<TriangleMesh> {
        let (rho, h) = (self.radius, self.size / 2.0);
        let ok = rho > 0.0
            && self.step > 0.0
            && h.x > rho
            && h.y > rho
            && h.z >= rho
            && self.size.is_finite()
            && rho.is_finite();
        if !ok {
            return Err(Error::Invalid(format!(
                "a rounded box of size {} and edge radius {rho} (step {}) is not one: it needs 0 < 2·radius < width, depth, 2·radius ≤ height and a positive step",
                self.size, self.step
            )));
        }
        let (a, b, c) = (h.x - rho, h.y - rho, h.z - rho);
        let steps = |len: f64| (len / self.step).ceil().max(1.0) as usize;
        let (nx, ny, nz) = (steps(2.0 * a), steps(2.0 * b), steps(2.0 * c));
        let na = self.arc_segments.max(1);
        let estimate = (nx + 1) * (ny + 1) * 2 + 4 * (nx + ny + 2 * na + 8) * (nz + 2 * na + 4);
        if estimate > MAX_VERTICES {
            return Err(Error::Invalid(format!(
                "a rounded box with step {} m would have about {estimate} vertices, more than {MAX_VERTICES}",
                self.step
            )));
        }

        let mut m = MeshBuilder::default();
        let x = |i: usize| -a + 2.0 * a * i as f64 / nx as f64;
        let y = |j: usize| -b + 2.0 * b * j as f64 / ny as f64;
        for (z, up) in [(h.z, 1.0), (-h.z, -1.0)] {
            m.grid(ny + 1, nx + 1, |j, i| {
                let p = DVec3::new(x(i), y(j), z);
                (p, DVec3::new(0.0, 0.0, up), DVec2::new(p.x, up * p.y))
            });
        }

        // The side's profile in the (d, z) plane, from the bottom face up.
        let profile = Profile::start(DVec2::new(0.0, -h.z))
            .arc(DVec2::new(0.0, -c), FRAC_PI_2, na)
            .line_to(DVec2::new(rho, c), nz)
            .arc(DVec2::new(0.0, c), FRAC_PI_2, na)
            .finish();
        // Stations around the inner rectangle, counter-clockwise from
        // (−a, −b): (point on the rectangle, outward unit normal, u).
        let mut stations: Vec<(DVec2, DVec2, f64)> = Vec::new();
        let mut u = 0.0;
        let corners = [
            (DVec2::new(-a, -b), DVec2::new(a, -b), nx),
            (DVec2::new(a, -b), DVec2::new(a, b), ny),
            (DVec2::new(a, b), DVec2::new(-a, b), nx),
            (DVec2::new(-a, b), DVec2::new(-a, -b), ny),
        ];
        for (from, to, n) in corners {
            let d = to - from;
            let normal = DVec2::new(d.y, -d.x).normalize();
            for k in 0..=n {
                let t = k as f64 / n as f64;
                stations.push((from + t * d, normal, u + t * d.length()));
            }
            u += d.length();
            // The corner at `to`: the normal turns by 90° about it.
            let a0 = normal.y.atan2(normal.x);
            for k in 0..=na {
                let phi = FRAC_PI_2 * k as f64 / na as f64;
                let nrm = DVec2::new((a0 + phi).cos(), (a0 + phi).sin());
                stations.push((to, nrm, u + rho * phi));
            }
            u += rho * FRAC_PI_2;
        }
        let points = profile.points();
        m.grid(stations.len(), points.len(), |i, j| {
            let (at, normal, u) = stations[i];
            let q = points[j];
            let p = DVec3::new(at.x + q.p.x * normal.x, at.y + q.p.x * normal.y, q.p.y);
            let n = DVec3::new(q.n.x * normal.x, q.n.x * normal.y, q.n.y);
            (p, n, DVec2::new(u, q.s))
        });
        Ok(m.finish())
    }
}
