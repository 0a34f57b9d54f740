//! `normalmap`: a nested BSDF seen in a shading frame tilted by a normal
//! map, as Mitsuba 3's `normalmap`.
//!
//! | parameter | type    | default | meaning |
//! |-----------|---------|---------|---------|
//! | normalmap | texture | —       | RGB in \[0, 1\]: the tilted normal 2·rgb − 1 in the shading frame (x along ∂p/∂u, z the normal); give its `bitmap` `raw` = true to keep a PNG's values undecoded, as Mitsuba's docs do |
//! | (nested)  | bsdf    | —       | exactly one, a BSDF that reflects from its front (not `twosided`, a dielectric, `mask`, `wave` or `glint`) |
//!
//! The tilted frame's normal n is the map's value normalised, mirrored in x
//! and y where ω_o and n do not face the same way (Mitsuba's
//! `flip_invalid_normals`, always on); its tangent is the part of ∂p/∂u
//! orthogonal to n. The nested BSDF is evaluated there
//! ([`super::perturbed`]), with Mitsuba's shadowing term for the bump
//! terminator (`use_shadowing_function`, always on).

use glam::{DVec2, DVec3};

use super::Bsdf;
use crate::frame::Frame;
use crate::texture::Texture;

/// A normal map over a nested BSDF.
#[derive(Clone, Debug, PartialEq)]
pub struct NormalMap {
    pub normalmap: Texture,
    pub nested: Box<Bsdf>,
}

/// The tilted frame at `uv` for ω_o = `wo`, in the shading frame: normal
/// `2 rgb − 1` (normalised; the unperturbed normal where the map holds
/// (0.5, 0.5, 0.5)), mirrored in x and y where it faces away from ω_o,
/// tangent along x.
#[must_use]
pub fn frame(map: &Texture, uv: DVec2, wo: DVec3) -> Frame {
    let mut n = 2.0 * map.eval_rgb(uv) - DVec3::ONE;
    if wo.z * wo.dot(n) <= 0.0 {
        n = DVec3::new(-n.x, -n.y, n.z);
    }
    let n = n.try_normalize().unwrap_or(DVec3::Z);
    Frame::new(n, DVec3::X)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The frame is orthonormal and right-handed, its normal the map's.
    #[test]
    fn tilted_frame_is_orthonormal() {
        let map = Texture::Constant(DVec3::new(0.8, 0.35, 0.9));
        let f = frame(&map, DVec2::ZERO, DVec3::new(0.1, 0.2, 0.97).normalize());
        let want = DVec3::new(0.6, -0.3, 0.8).normalize();
        assert!((f.n - want).length() < 1e-12, "{:?}", f.n);
        for (a, b) in [(f.t, f.b), (f.b, f.n), (f.n, f.t)] {
            assert!(a.dot(b).abs() < 1e-12);
        }
        for v in [f.t, f.b, f.n] {
            assert!((v.length() - 1.0).abs() < 1e-12);
        }
        assert!((f.t.cross(f.b) - f.n).length() < 1e-12);
        // The tangent is x made orthogonal to n: in the plane of x and n.
        assert!(f.t.dot(DVec3::X.cross(f.n)).abs() < 1e-12);
        assert!(f.t.x > 0.0);
        // Seen from where n leans away, the normal is mirrored in x and y.
        let g = frame(&map, DVec2::ZERO, DVec3::new(-0.9, 0.3, 0.3).normalize());
        assert!((g.n - DVec3::new(-want.x, -want.y, want.z)).length() < 1e-12);
    }
}
