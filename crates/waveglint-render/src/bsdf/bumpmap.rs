//! `bumpmap`: a nested BSDF seen in a shading frame tilted by the gradient
//! of a height texture, as Mitsuba 3's `bumpmap`.
//!
//! | parameter | type    | default | meaning |
//! |-----------|---------|---------|---------|
//! | (texture) | texture | —       | exactly one nested texture, unnamed or any name: the height h(u, v), its luminance; a `bitmap` (bilinear; `nearest` is flat) or a constant, not a `checkerboard` (not differentiable) |
//! | scale     | float   | 1       | the height is `scale` · h |
//! | (nested)  | bsdf    | —       | exactly one, a BSDF that reflects from its front (not `twosided`, a dielectric, `mask`, `wave` or `glint`) |
//!
//! The surface is displaced along its shading normal n by `scale` · h:
//! ∂p/∂u' = ∂p/∂u + n (s ∂h/∂u − n·∂p/∂u), likewise for v, and the tilted
//! normal is ∂p/∂u' × ∂p/∂v' normalised, turned to the geometric normal's
//! side, then mirrored in x and y where it faces away from ω_o (Mitsuba's
//! `flip_invalid_normals`, always on); its tangent is the part of ∂p/∂u
//! orthogonal to it. The nested BSDF is evaluated there
//! ([`super::perturbed`]), with Mitsuba's shadowing term.

use glam::{DVec2, DVec3};

use super::perturbed::Geometry;
use super::Bsdf;
use crate::frame::Frame;
use crate::texture::Texture;

/// A bump map over a nested BSDF.
#[derive(Clone, Debug, PartialEq)]
pub struct BumpMap {
    /// The height texture (a bitmap or a constant).
    pub height: Texture,
    pub scale: f64,
    pub nested: Box<Bsdf>,
}

/// The tilted frame at `uv` for ω_o = `wo`, in the shading frame, where
/// the surface's ∂p/∂u, ∂p/∂v and geometric normal are `geo`.
#[must_use]
pub fn frame(height: &Texture, scale: f64, uv: DVec2, wo: DVec3, geo: &Geometry) -> Frame {
    let g = scale * height.eval_1_grad(uv).unwrap_or(DVec2::ZERO);
    let dpdu = geo.dpdu + DVec3::Z * (g.x - geo.dpdu.z);
    let dpdv = geo.dpdv + DVec3::Z * (g.y - geo.dpdv.z);
    let mut n = dpdu.cross(dpdv).try_normalize().unwrap_or(DVec3::Z);
    if geo.ng.dot(n) < 0.0 {
        n = -n;
    }
    if wo.z * wo.dot(n) <= 0.0 {
        n = DVec3::new(-n.x, -n.y, n.z);
    }
    Frame::new(n, geo.dpdu)
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use super::*;
    use crate::texture::{Bitmap, BitmapImage, FilterType, UvTransform, WrapMode};

    /// A height ramp h = c·u (a bitmap whose texels step by c / W) over a
    /// surface with ∂p/∂u = (a, 0, 0), ∂p/∂v = (0, e, 0) tilts the normal
    /// to (−s c e, 0, a e)/|…|: the slope s c / a along x.
    #[test]
    fn ramp_tilts_the_normal_by_its_slope() {
        let (w, h) = (16usize, 4usize);
        let c = 0.8;
        let rgb = (0..w * h)
            .map(|i| [(c * ((i % w) as f64 + 0.5) / w as f64) as f32; 3])
            .collect();
        let ramp = Texture::Bitmap(Bitmap {
            image: Arc::new(BitmapImage {
                width: w,
                height: h,
                rgb,
            }),
            filter: FilterType::Bilinear,
            wrap: WrapMode::Clamp,
            to_uv: UvTransform::default(),
        });
        let (a, e, s) = (2.0, 3.0, 1.5);
        let geo = Geometry {
            dpdu: DVec3::new(a, 0.0, 0.0),
            dpdv: DVec3::new(0.0, e, 0.0),
            ng: DVec3::Z,
        };
        let f = frame(&ramp, s, DVec2::new(0.41, 0.5), DVec3::Z, &geo);
        // The bitmap stores f32 texels, and luminance weights sum to 1 − 1e-6.
        let slope = s * c * crate::texture::luminance(DVec3::ONE);
        let want = DVec3::new(-slope * e, 0.0, a * e).normalize();
        assert!((f.n - want).length() < 1e-6, "{:?} vs {want:?}", f.n);
        for (x, y) in [(f.t, f.b), (f.b, f.n), (f.n, f.t)] {
            assert!(x.dot(y).abs() < 1e-12);
        }
        assert!((f.t.cross(f.b) - f.n).length() < 1e-12);
        // A constant height changes nothing.
        let flat = frame(
            &Texture::Constant(DVec3::splat(0.3)),
            s,
            DVec2::ZERO,
            DVec3::Z,
            &geo,
        );
        assert_eq!(flat.n, DVec3::Z);
        assert_eq!(flat.t, DVec3::X);
    }
}
