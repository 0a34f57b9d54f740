//! A thin metal sheet cut to an outline and bent along its length: the
//! cutlery's shape, with uv that are lengths on its faces.
//!
//! Touches nothing but the mesh it builds.
//!
//! The sheet is described in its own flat coordinates: x the arc length
//! along its centreline (the stations `xs`), y across, z through the
//! thickness t. At each station the outline is one or more strips
//! [lo, hi] side by side (a fork's tines are four; where neighbouring strips
//! touch, they are one piece of metal). The centreline is then bent in the
//! x–z plane to the angle θ(x) (from +x towards +z), and a flat point
//! (x, y, z) lands at C(x) + y ŷ + z N(x), N = (−sin θ, 0, cos θ). Bending a
//! sheet about lines of constant x is developable, so its uv stay lengths:
//! - top face (z = t/2) uv = (x, y), bottom (z = −t/2) uv = (x, −y): exact
//!   but for the bend's stretch of the faces, 1 ∓ κ t/2 along x (κ = dθ/dx);
//! - the walls around the outline: u = arc length along the outline, v = z
//!   (the walls on the +y side take v = −z); exact but for the same stretch;
//! - the caps across the first and last station (where they are not a
//!   point): uv = (∓y, z).
//!
//! Each piece's uv are right-handed about its outward normal.

use glam::{DVec2, DVec3};

use super::builder::MeshBuilder;
use super::rounded_box::MAX_VERTICES;
use crate::error::{Error, Result};
use crate::shape::TriangleMesh;

/// A bent sheet; see the module's description.
#[derive(Clone, Debug, PartialEq)]
pub struct Sheet {
    /// The stations: increasing arc lengths along the centreline, metres.
    pub xs: Vec<f64>,
    /// `strips[m][i] = (lo, hi)` at station i, lo ≤ hi, and strip m + 1
    /// starts at or beyond the end of strip m.
    pub strips: Vec<Vec<(f64, f64)>>,
    /// The centreline's angle θ at each station, radians.
    pub angles: Vec<f64>,
    /// t, metres.
    pub thickness: f64,
}

impl Sheet {
    /// The mesh, closed and outward facing.
    ///
    /// # Errors
    /// [`Error::Invalid`] when the stations are fewer than 2 or not
    /// increasing, the strips or angles do not have one entry a station, a
    /// strip is reversed or overlaps the next, t is not positive, or the
    /// mesh would exceed [`MAX_VERTICES`].
    pub fn mesh(&self) -> Result<TriangleMesh> {
        self.check()?;
        let n = self.xs.len();
        // The centreline: each step a chord of its length at the mean angle.
        let mut centre = vec![DVec3::ZERO; n];
        for i in 1..n {
            let theta = 0.5 * (self.angles[i - 1] + self.angles[i]);
            let dx = self.xs[i] - self.xs[i - 1];
            centre[i] = centre[i - 1] + dx * DVec3::new(theta.cos(), 0.0, theta.sin());
        }
        let tangent = |i: usize| DVec3::new(self.angles[i].cos(), 0.0, self.angles[i].sin());
        let normal = |i: usize| DVec3::new(-self.angles[i].sin(), 0.0, self.angles[i].cos());
        let at = |i: usize, y: f64, z: f64| centre[i] + DVec3::new(0.0, y, 0.0) + z * normal(i);
        let half = 0.5 * self.thickness;

        let mut m = MeshBuilder::default();
        let last = self.strips.len() - 1;
        for (k, strip) in self.strips.iter().enumerate() {
            // Faces.
            for side in [1.0, -1.0] {
                m.grid(n, 2, |i, j| {
                    let y = if j == 0 { strip[i].0 } else { strip[i].1 };
                    (
                        at(i, y, side * half),
                        side * normal(i),
                        DVec2::new(self.xs[i], side * y),
                    )
                });
            }
            // Walls: on the −y side (lo) and the +y side (hi), left out
            // where this strip touches its neighbour at both ends of a step.
            let touches_prev = |i: usize| k > 0 && self.strips[k - 1][i].1 >= strip[i].0;
            let touches_next = |i: usize| k < last && strip[i].1 >= self.strips[k + 1][i].0;
            for (edge, sign, touches) in [
                (0, -1.0, &touches_prev as &dyn Fn(usize) -> bool),
                (1, 1.0, &touches_next as &dyn Fn(usize) -> bool),
            ] {
                let y = |i: usize| if edge == 0 { strip[i].0 } else { strip[i].1 };
                let mut s = 0.0;
                let mut rows = Vec::with_capacity(n);
                for i in 0..n {
                    if i > 0 {
                        s += DVec2::new(self.xs[i] - self.xs[i - 1], y(i) - y(i - 1)).length();
                    }
                    // The outline's outward normal in the flat (x, y) plane,
                    // from the neighbouring stations.
                    let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
                    let d = DVec2::new(self.xs[b] - self.xs[a], y(b) - y(a));
                    let flat = sign * DVec2::new(-d.y, d.x).normalize();
                    let nrm = flat.x * tangent(i) + DVec3::new(0.0, flat.y, 0.0);
                    let [lo, hi] = [-half, half]
                        .map(|z| m.vertex(at(i, y(i), z), nrm, DVec2::new(s, -sign * z)));
                    rows.push((lo, hi));
                }
                for i in 1..n {
                    if touches(i - 1) && touches(i) {
                        continue;
                    }
                    let ((a, b), (c, d)) = (rows[i - 1], rows[i]);
                    m.quad(a, c, d, b);
                }
            }
            // Caps at the two ends.
            for (i, out) in [(0, -1.0), (n - 1, 1.0)] {
                let (lo, hi) = strip[i];
                let nrm = out * tangent(i);
                let v = [(lo, -half), (hi, -half), (hi, half), (lo, half)]
                    .map(|(y, z)| m.vertex(at(i, y, z), nrm, DVec2::new(out * y, z)));
                m.quad(v[0], v[1], v[2], v[3]);
            }
        }
        Ok(m.finish())
    }

    fn check(&self) -> Result<()> {
        let n = self.xs.len();
        let bad = |why: String| Err(Error::Invalid(format!("not a sheet: {why}")));
        if n < 2
            || self
                .xs
                .windows(2)
                .any(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
        {
            return bad("the stations must be 2 or more, increasing".into());
        }
        if self.angles.len() != n || self.strips.iter().any(|s| s.len() != n) {
            return bad("every strip and the angles need one entry a station".into());
        }
        if self.strips.is_empty() || !(self.thickness > 0.0 && self.thickness.is_finite()) {
            return bad("it needs a strip and a positive thickness".into());
        }
        for i in 0..n {
            for (k, s) in self.strips.iter().enumerate() {
                let (lo, hi) = s[i];
                if !(lo <= hi && lo.is_finite() && hi.is_finite()) {
                    return bad(format!("strip {k} is reversed at station {i}"));
                }
                if let Some(next) = self.strips.get(k + 1) {
                    if next[i].0 < hi {
                        return bad(format!("strip {k} overlaps the next at station {i}"));
                    }
                }
            }
        }
        let vertices = n * self.strips.len() * 8 + 8 * self.strips.len();
        if vertices > MAX_VERTICES {
            return bad(format!("{vertices} vertices, more than {MAX_VERTICES}"));
        }
        Ok(())
    }
}
