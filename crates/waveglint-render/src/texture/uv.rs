//! `to_uv`: the affine map a texture applies to texture coordinates.

use glam::{DMat4, DVec2};

/// `uv' = A uv + b`, from a 4×4 `<transform>` whose z row and column are
/// dropped, as Mitsuba reads a 3×3 `to_uv` from a 4×4 matrix.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UvTransform {
    /// Rows (a₀₀, a₀₁, b₀) and (a₁₀, a₁₁, b₁).
    rows: [[f64; 3]; 2],
}

impl Default for UvTransform {
    fn default() -> Self {
        Self {
            rows: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
        }
    }
}

impl UvTransform {
    /// The map of `m` restricted to the (x, y) plane.
    #[must_use]
    pub fn from_mat4(m: DMat4) -> Self {
        // glam is column-major: m.col(j)[i] is row i, column j.
        let at = |i: usize, j: usize| m.col(j)[i];
        Self {
            rows: [
                [at(0, 0), at(0, 1), at(0, 3)],
                [at(1, 0), at(1, 1), at(1, 3)],
            ],
        }
    }

    /// The rows of the linear part A.
    #[must_use]
    pub fn linear(&self) -> [[f64; 2]; 2] {
        let [a, b] = self.rows;
        [[a[0], a[1]], [b[0], b[1]]]
    }

    /// The transformed coordinates.
    #[must_use]
    pub fn apply(&self, uv: DVec2) -> DVec2 {
        let [a, b] = self.rows;
        DVec2::new(
            a[0] * uv.x + a[1] * uv.y + a[2],
            b[0] * uv.x + b[1] * uv.y + b[2],
        )
    }
}
