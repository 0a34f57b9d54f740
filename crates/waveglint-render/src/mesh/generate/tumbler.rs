//! The tumbler (the paper's Tumbler, §6.2, Fig. 13): a lathed cup with a
//! rounded rim, a thick base and fillets, standing on z = 0 about the z axis.
//!
//! Touches nothing but the mesh it builds.

use std::f64::consts::{FRAC_PI_2, PI};

use glam::DVec2;

use super::lathe::Lathe;
use super::profile::Profile;
use crate::shape::TriangleMesh;

/// The outer radius of the body, metres: the lathe's reference radius, so
/// that the outside of the body, where the highlights are, has exact uv.
pub const RADIUS: f64 = 0.040;
/// The height, metres.
pub const HEIGHT: f64 = 0.110;
/// The wall's thickness, metres.
pub const WALL: f64 = 0.003;
/// The base's thickness, metres.
pub const BASE: f64 = 0.008;

/// The tumbler's profile, from the centre of its underside out, up the
/// outside, over the rim, down the inside and in to the centre of the inner
/// floor: a closed solid once turned.
#[must_use]
pub fn profile() -> Profile {
    let (r, h, w, b) = (RADIUS, HEIGHT, WALL, BASE);
    let (foot, floor) = (0.004, 0.006);
    Profile::start(DVec2::ZERO)
        .line_to(DVec2::new(r - foot, 0.0), 18)
        .arc(DVec2::new(r - foot, foot), FRAC_PI_2, 8)
        .line_to(DVec2::new(r, h), 12)
        .arc(DVec2::new(r - 0.5 * w, h), PI, 12)
        .line_to(DVec2::new(r - w, b + floor), 12)
        .arc(DVec2::new(r - w - floor, b + floor), -FRAC_PI_2, 8)
        .line_to(DVec2::new(0.0, b), 16)
        .finish()
}

/// The tumbler's mesh, 256 steps around.
#[must_use]
pub fn mesh() -> TriangleMesh {
    Lathe {
        profile: profile(),
        segments: 256,
        reference_radius: RADIUS,
    }
    .mesh()
}
