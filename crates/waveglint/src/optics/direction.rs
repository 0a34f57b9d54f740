//! Unit directions above the surface, given by their projection on the plane.

use crate::error::{Error, Result};

/// A unit vector ω with ω.z > 0 in the local frame (z the macro normal, x along
/// the heightfield's columns, y along its rows).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Direction {
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

impl Direction {
    /// The direction whose projection on the surface plane is (x, y);
    /// z = √(1 − x² − y²). Fails unless (x, y) lies strictly inside the unit disc.
    pub fn from_xy(x: f64, y: f64) -> Result<Self> {
        Self::in_disc(x, y).ok_or_else(|| {
            Error::invalid(format!(
                "direction ({x},{y}) lies outside the unit disc; expected x² + y² < 1"
            ))
        })
    }

    /// As [`Direction::from_xy`], `None` outside the unit disc (no message
    /// built: for loops over many directions).
    #[must_use]
    pub fn in_disc(x: f64, y: f64) -> Option<Self> {
        let r2 = x * x + y * y;
        (x.is_finite() && y.is_finite() && r2 < 1.0).then(|| Self {
            x,
            y,
            z: (1.0 - r2).sqrt(),
        })
    }

    /// The mirror direction of `self` about the macro normal: (−x, −y, z).
    #[must_use]
    pub fn mirror(self) -> Self {
        Self {
            x: -self.x,
            y: -self.y,
            z: self.z,
        }
    }
}
