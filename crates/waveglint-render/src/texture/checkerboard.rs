//! `checkerboard`: two colours in a 2 × 2 checker pattern over each unit
//! square of (u, v).
//!
//! | parameter | type      | default  | meaning |
//! |-----------|-----------|----------|---------|
//! | color0    | rgb, float | 0.4     | where the fractional parts of u and v are both ≤ ½ or both > ½ |
//! | color1    | rgb, float | 0.2     | elsewhere |
//! | to_uv     | transform | identity | applied to (u, v) first |
//!
//! `color0` and `color1` are colours here; Mitsuba also takes nested
//! textures for them.
//!
//! Where a number is read (a roughconductor's `alpha`), Mitsuba 3.9's
//! `eval_1` swaps the two cells: `color0` where exactly one of the parts
//! exceeds ½ (checkerboard.cpp, and checked with its Python package); so
//! does [`Checkerboard::eval_rgb_1`], so that such scenes render as in
//! Mitsuba.

use glam::{DVec2, DVec3};

use super::UvTransform;

/// A checkerboard of two colours.
#[derive(Clone, Debug, PartialEq)]
pub struct Checkerboard {
    pub color0: DVec3,
    pub color1: DVec3,
    pub to_uv: UvTransform,
}

impl Checkerboard {
    /// 0 where `color0` shows, 1 where `color1` does.
    #[must_use]
    pub fn which(&self, uv: DVec2) -> usize {
        let uv = self.to_uv.apply(uv);
        let high = |t: f64| t - t.floor() > 0.5;
        usize::from(high(uv.x) != high(uv.y))
    }

    /// The colour at `uv`.
    #[must_use]
    pub fn eval_rgb(&self, uv: DVec2) -> DVec3 {
        [self.color0, self.color1][self.which(uv)]
    }

    /// The colour whose luminance is the number at `uv`: the other cell's
    /// colour, as Mitsuba's `eval_1` reads it.
    #[must_use]
    pub fn eval_rgb_1(&self, uv: DVec2) -> DVec3 {
        [self.color1, self.color0][self.which(uv)]
    }
}

#[cfg(test)]
mod tests {
    use glam::DMat4;

    use super::*;

    /// The cells as Mitsuba 3.9's `checkerboard` evaluates them (checked
    /// with its Python package): color0 at (¼, ¼), (¾, ¾), (½, ½) and
    /// (1¼, ¼); color1 at (¾, ¼) and (¼, ¾); to_uv scales first.
    #[test]
    fn cells_are_mitsubas() {
        let c = Checkerboard {
            color0: DVec3::splat(0.4),
            color1: DVec3::splat(0.2),
            to_uv: UvTransform::default(),
        };
        for (uv, want) in [
            ((0.25, 0.25), 0),
            ((0.75, 0.25), 1),
            ((0.25, 0.75), 1),
            ((0.75, 0.75), 0),
            ((0.5, 0.5), 0),
            ((1.25, 0.25), 0),
            ((-0.25, 0.25), 1),
        ] {
            assert_eq!(c.which(DVec2::new(uv.0, uv.1)), want, "{uv:?}");
        }
        let scaled = Checkerboard {
            to_uv: UvTransform::from_mat4(DMat4::from_scale(glam::DVec3::new(2.0, 1.0, 1.0))),
            ..c
        };
        // u = 0.3 → 0.6 in the scaled pattern.
        assert_eq!(scaled.which(DVec2::new(0.3, 0.25)), 1);
        assert_eq!(scaled.eval_rgb(DVec2::new(0.3, 0.25)), DVec3::splat(0.2));
        // Mitsuba's eval_1 with color0 0.05, color1 0.5, to_uv scale (6, 3):
        // 0.5 at (0.05, 0.1) where eval gives 0.05, 0.05 at (0.1, 0.1).
        let alpha = Checkerboard {
            color0: DVec3::splat(0.05),
            color1: DVec3::splat(0.5),
            to_uv: UvTransform::from_mat4(DMat4::from_scale(glam::DVec3::new(6.0, 3.0, 1.0))),
        };
        assert_eq!(alpha.eval_rgb(DVec2::new(0.05, 0.1)), DVec3::splat(0.05));
        assert_eq!(alpha.eval_rgb_1(DVec2::new(0.05, 0.1)), DVec3::splat(0.5));
        assert_eq!(alpha.eval_rgb_1(DVec2::new(0.1, 0.1)), DVec3::splat(0.05));
    }
}
