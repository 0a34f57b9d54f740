//! Rays in world space.

use glam::DVec3;

/// The half-line `o + t d`, t > 0. `d` need not be unit length unless a
/// caller says so; the renderer's rays have unit `d`, so t is a distance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    pub o: DVec3,
    pub d: DVec3,
}

impl Ray {
    #[must_use]
    pub fn new(o: DVec3, d: DVec3) -> Self {
        Self { o, d }
    }

    /// The point at parameter t.
    #[must_use]
    pub fn at(&self, t: f64) -> DVec3 {
        self.o + t * self.d
    }
}
