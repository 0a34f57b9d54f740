//! The laptop (the paper's Laptop, §6.2, Fig. 2): its base and its lid,
//! rounded boxes, each centred at the origin, to be placed by the scene.
//!
//! Touches nothing but the meshes it builds.

use glam::DVec3;

use super::rounded_box::RoundedBox;
use crate::error::Result;
use crate::shape::TriangleMesh;

/// The base: 30 × 21 × 1.5 cm, edges rounded with 4 mm.
pub const BASE: RoundedBox = RoundedBox {
    size: DVec3::new(0.30, 0.21, 0.015),
    radius: 0.004,
    step: 0.005,
    arc_segments: 8,
};

/// The lid: 30 × 21 × 0.7 cm, edges rounded with 3 mm.
pub const LID: RoundedBox = RoundedBox {
    size: DVec3::new(0.30, 0.21, 0.007),
    radius: 0.003,
    step: 0.005,
    arc_segments: 8,
};

/// The base's mesh.
///
/// # Errors
/// None for these fixed sizes; [`RoundedBox::mesh`]'s checks stay on.
pub fn base() -> Result<TriangleMesh> {
    BASE.mesh()
}

/// The lid's mesh.
///
/// # Errors
/// As [`base`].
pub fn lid() -> Result<TriangleMesh> {
    LID.mesh()
}
