//! The shading frame at a surface point.

use glam::DVec3;

/// An orthonormal frame (t, b, n): n the shading normal, t along ∂p/∂u (so
/// that a heightfield's x axis follows the texture's u), b = n × t.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    pub t: DVec3,
    pub b: DVec3,
    pub n: DVec3,
}

impl Frame {
    /// The frame with normal `n` (unit) and t the part of `dpdu` orthogonal
    /// to n; any tangent when dpdu is (nearly) parallel to n or zero.
    #[must_use]
    pub fn new(n: DVec3, dpdu: DVec3) -> Self {
        let t = dpdu - n * n.dot(dpdu);
        let t = if t.length_squared() > 1e-24 * dpdu.length_squared().max(1e-300) {
            t.normalize()
        } else {
            n.any_orthonormal_vector()
        };
        Self {
            t,
            b: n.cross(t),
            n,
        }
    }

    /// `v` in local coordinates (x along t, y along b, z along n).
    #[must_use]
    pub fn to_local(&self, v: DVec3) -> DVec3 {
        DVec3::new(v.dot(self.t), v.dot(self.b), v.dot(self.n))
    }

    /// A local vector back in world coordinates (the inverse of
    /// [`Frame::to_local`]).
    #[must_use]
    pub fn to_world(&self, v: DVec3) -> DVec3 {
        v.x * self.t + v.y * self.b + v.z * self.n
    }
}
