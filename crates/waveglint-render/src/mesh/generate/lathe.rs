//! Surfaces of revolution about the z axis, with uv along the circumference
//! and along the profile.
//!
//! Touches nothing but the mesh it builds.
//!
//! A profile point (r, z) at arc length s, turned by φ about the z axis, is
//! p = (r cos φ, r sin φ, z) with uv = (R φ, s), R the lathe's reference
//! radius. The lines of constant u (meridians) and of constant v (circles)
//! cross at right angles everywhere, so the uv are orthogonal exactly;
//! |∂p/∂v| = 1 (arc length along the profile) and |∂p/∂u| = r / R, so the
//! map preserves lengths and areas exactly where r = R (the body of a
//! tumbler) and stretches u by r / R elsewhere (no map can do better on a
//! curved surface of revolution: its Gaussian curvature is not zero). u runs
//! counter-clockwise seen from +z, and (∂p/∂u, ∂p/∂v, n) is right-handed
//! with n the outward normal: a heightfield's x axis follows the
//! circumference, so brushed grooves along x run around the body.

use std::f64::consts::TAU;

use glam::{DVec2, DVec3};

use super::builder::MeshBuilder;
use super::profile::Profile;
use crate::shape::TriangleMesh;

/// A profile turned about the z axis.
#[derive(Clone, Debug, PartialEq)]
pub struct Lathe {
    /// The profile in the (r, z) half plane, r ≥ 0; a closed solid starts
    /// and ends on the axis (r = 0).
    pub profile: Profile,
    /// Steps around the circumference.
    pub segments: usize,
    /// R: u = R φ, metres of surface per radian at r = R.
    pub reference_radius: f64,
}

impl Lathe {
    /// The mesh: one row of vertices a profile sample, `segments + 1`
    /// columns (the last repeats the first's position at u = 2πR, the seam);
    /// cells that collapse on the axis are left out.
    #[must_use]
    pub fn mesh(&self) -> TriangleMesh {
        let n = self.segments.max(3);
        let angle: Vec<(f64, f64)> = (0..n)
            .map(|j| (TAU * j as f64 / n as f64).sin_cos())
            .collect();
        let points = self.profile.points();
        let mut b = MeshBuilder::default();
        b.grid(points.len(), n + 1, |i, j| {
            let q = points[i];
            let (sin, cos) = angle[j % n];
            let radial = DVec3::new(cos, sin, 0.0);
            let p = q.p.x * radial + DVec3::new(0.0, 0.0, q.p.y);
            let normal = q.n.x * radial + DVec3::new(0.0, 0.0, q.n.y);
            let phi = TAU * j as f64 / n as f64;
            (p, normal, DVec2::new(self.reference_radius * phi, q.s))
        });
        b.finish()
    }
}
