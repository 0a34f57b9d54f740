//! Where a surface point lies on its heightfield.

use glam::DVec2;
use waveglint::Heightfield;

/// A heightfield laid on a surface: the surface's uv, scaled by `uv_scale`
/// µm per unit, are the heightfield's µm coordinates (x along u, y along v),
/// and the heightfield tiles. As in the paper (§5) the texture coordinates
/// are assumed area preserving and orthogonal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Microgeometry {
    /// Index of the heightfield in [`Scene::surfaces`](crate::scene::Scene).
    pub surface: usize,
    /// µm of surface per unit of u and of v.
    pub uv_scale: f64,
}

impl Microgeometry {
    /// x_c in µm for texture coordinates `uv`, wrapped into the tile so that
    /// the evaluator's local coordinates stay small.
    #[must_use]
    pub fn center(&self, uv: DVec2, hf: &Heightfield) -> [f64; 2] {
        let [w, h] = hf.extent();
        [
            (uv.x * self.uv_scale).rem_euclid(w),
            (uv.y * self.uv_scale).rem_euclid(h),
        ]
    }
}
