//! Plane curves made of lines and circular arcs, sampled with their normals
//! and arc length: the profiles that [`super::lathe`] revolves and
//! [`super::rounded_box`] sweeps.
//!
//! Touches nothing but the curve it builds.

use glam::DVec2;

/// One sample of a profile.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProfilePoint {
    /// The point (x, y) of the curve's plane (for a lathe, x is the radius
    /// and y the height).
    pub p: DVec2,
    /// The unit normal: the tangent turned clockwise by 90°, which is the
    /// outward side when the curve runs with the solid on its left.
    pub n: DVec2,
    /// Arc length from the start, summed over the chords between samples
    /// (so that it is exact for the polygon the mesh is made of).
    pub s: f64,
}

/// A piecewise curve of lines and arcs, each piece sampled uniformly.
/// Where two pieces meet the point appears twice, once with each piece's
/// normal, so that a crease stays sharp and a smooth joint costs one
/// zero-length step (whose triangles the mesh builder drops).
#[derive(Clone, Debug, PartialEq)]
pub struct Profile {
    points: Vec<ProfilePoint>,
}

impl Profile {
    /// A profile starting at `p` (with no samples yet).
    #[must_use]
    pub fn start(p: DVec2) -> ProfileBuilder {
        ProfileBuilder {
            at: p,
            points: Vec::new(),
        }
    }

    /// The samples in order.
    #[must_use]
    pub fn points(&self) -> &[ProfilePoint] {
        &self.points
    }

    /// The total arc length.
    #[must_use]
    pub fn length(&self) -> f64 {
        self.points.last().map_or(0.0, |q| q.s)
    }
}

/// Builds a [`Profile`] piece by piece.
#[derive(Clone, Debug)]
pub struct ProfileBuilder {
    at: DVec2,
    points: Vec<ProfilePoint>,
}

impl ProfileBuilder {
    /// Appends the samples `p(t)` for t = 0, 1/n, …, 1 with normals `n(t)`.
    fn piece(&mut self, n: usize, p: impl Fn(f64) -> DVec2, normal: impl Fn(f64) -> DVec2) {
        let n = n.max(1);
        for k in 0..=n {
            let t = k as f64 / n as f64;
            let q = p(t);
            let s = self
                .points
                .last()
                .map_or(0.0, |last: &ProfilePoint| last.s + (q - last.p).length());
            self.points.push(ProfilePoint {
                p: q,
                n: normal(t).normalize(),
                s,
            });
        }
        self.at = p(1.0);
    }

    /// A straight line to `to` in `n` steps; a zero-length line adds nothing.
    #[must_use]
    pub fn line_to(mut self, to: DVec2, n: usize) -> Self {
        let from = self.at;
        let d = to - from;
        if d.length() > 0.0 {
            let normal = DVec2::new(d.y, -d.x);
            self.piece(n, |t| from + t * d, |_| normal);
        }
        self
    }

    /// A circular arc about `center` from the current point's angle by
    /// `sweep` radians (positive: counter-clockwise) in `n` steps.
    #[must_use]
    pub fn arc(mut self, center: DVec2, sweep: f64, n: usize) -> Self {
        let r0 = self.at - center;
        let radius = r0.length();
        let a0 = r0.y.atan2(r0.x);
        let at = |t: f64| {
            let a = a0 + t * sweep;
            center + radius * DVec2::new(a.cos(), a.sin())
        };
        // The tangent (−sin, cos)·sign(sweep) turned clockwise is
        // ±(cos, sin): away from the centre when counter-clockwise.
        let sign = sweep.signum();
        self.piece(n, at, |t| {
            sign * DVec2::new((a0 + t * sweep).cos(), (a0 + t * sweep).sin())
        });
        self
    }

    /// The finished profile.
    #[must_use]
    pub fn finish(self) -> Profile {
        Profile {
            points: self.points,
        }
    }
}
