//! A stand-in for a real measurement, for tests, docs and trying the
//! preparation path without an instrument.

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

use super::{Brushed, Measurement};
use crate::error::{Error, Result};

/// Largest side of a measured-like map: its texture tile, half as large
/// again, must stay within the generators' 8192.
const MAX_SIDE: usize = 5461;

/// Most missing discs a map may have: each is tested at every point.
pub const MAX_HOLES: usize = 1000;

/// A "measured-like" brushed surface with what a profilometer adds: a tilt,
/// a bow, missing points and edges that do not tile.
///
/// The texture is [`Brushed`] generated on a tile half as large again in
/// each direction and cut off-centre, so its opposite edges do not match.
/// On it: the plane `tilt[0]·x + tilt[1]·y` (x, y in µm from the first
/// point), the bow `bow·(u² + v²)` with u, v running from −1 to 1 across the
/// map (a paraboloid `2·bow` higher at the corners than in the middle), and
/// invalid points: each point with probability `dropout`, plus `holes`
/// discs of radius `hole_radius` µm at random (dust, or slopes too steep for
/// the instrument).
#[derive(Clone, Debug, PartialEq)]
pub struct MeasuredLike {
    /// The texture.
    pub brushed: Brushed,
    /// Slope of the tilt along x and y (µm per µm).
    pub tilt: [f64; 2],
    /// Height of the bow in µm.
    pub bow: f64,
    /// Probability that any one point is missing.
    pub dropout: f64,
    /// Number of missing discs.
    pub holes: usize,
    /// Radius of each missing disc in µm.
    pub hole_radius: f64,
}

impl Default for MeasuredLike {
    /// The default brushed texture (0.1 µm rms), a tilt of 2 and −1 mµm/µm
    /// (about 1 µm across 512 µm), a bow of 0.3 µm, 0.5% dropouts and three
    /// holes of 6 µm.
    fn default() -> Self {
        Self {
            brushed: Brushed::default(),
            tilt: [0.002, -0.001],
            bow: 0.3,
            dropout: 0.005,
            holes: 3,
            hole_radius: 6.0,
        }
    }
}

impl MeasuredLike {
    /// A `width`×`height` map of points `spacing` µm apart from `seed`, its
    /// first point at (12.5, −40) µm, as a stage's coordinates would be.
    pub fn generate(
        &self,
        width: usize,
        height: usize,
        spacing: f64,
        seed: u64,
    ) -> Result<Measurement> {
        if !(0.0..=1.0).contains(&self.dropout) {
            return Err(Error::invalid(format!(
                "dropout {} is not a probability from 0 to 1",
                self.dropout
            )));
        }
        let finite = self.tilt.iter().all(|t| t.is_finite()) && self.bow.is_finite();
        let radius = self.hole_radius.is_finite() && self.hole_radius >= 0.0;
        if !(finite && radius) {
            return Err(Error::invalid(
                "tilt, bow and hole radius must be finite (the radius ≥ 0)".to_string(),
            ));
        }
        if self.holes > MAX_HOLES {
            return Err(Error::invalid(format!(
                "{} holes is too many; a measured-like map has at most {MAX_HOLES}",
                self.holes
            )));
        }
        // The texture's tile is half as large again: keep it within the
        // generator's limit, and say so in the map's terms.
        if width == 0 || height == 0 || width.max(height) > MAX_SIDE {
            return Err(Error::invalid(format!(
                "measured-like size {width}x{height} is out of range; each side must be 1 to \
                 {MAX_SIDE} points"
            )));
        }
        let (big_w, big_h) = (width + width.div_ceil(2), height + height.div_ceil(2));
        let tile = self.brushed.generate(big_w, big_h, spacing, seed)?;
        let mut m = Measurement::from_heightfield(&tile).crop(
            width.div_ceil(3),
            height.div_ceil(5),
            width,
            height,
        )?;
        let mut rng = Pcg64::seed_from_u64(seed ^ 0x6d65_6173_7572_6564);
        let holes: Vec<[f64; 2]> = (0..self.holes)
            .map(|_| {
                [
                    rng.random::<f64>() * width as f64 * spacing,
                    rng.random::<f64>() * height as f64 * spacing,
                ]
            })
            .collect();
        let unit = |k: usize, n: usize| {
            if n > 1 {
                2.0 * k as f64 / (n - 1) as f64 - 1.0
            } else {
                0.0
            }
        };
        let mut data = m.data().to_vec();
        for (i, z) in data.iter_mut().enumerate() {
            let (c, r) = (i % width, i / width);
            let (x, y) = (c as f64 * spacing, r as f64 * spacing);
            let (u, v) = (unit(c, width), unit(r, height));
            *z += self.tilt[0] * x + self.tilt[1] * y + self.bow * (u * u + v * v);
            let in_hole = holes
                .iter()
                .any(|h| (x - h[0]).powi(2) + (y - h[1]).powi(2) < self.hole_radius.powi(2));
            if in_hole || rng.random::<f64>() < self.dropout {
                *z = f64::NAN;
            }
        }
        m = Measurement::new(width, height, [spacing; 2], data)?;
        Ok(m.with_origin([12.5, -40.0]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn has_what_it_promises() {
        let g = MeasuredLike::default();
        let m = g.generate(128, 96, 1.0, 4).unwrap();
        assert_eq!(
            (m.width(), m.height(), m.origin()),
            (128, 96, [12.5, -40.0])
        );
        let n = m.invalid_count() as f64 / (128.0 * 96.0);
        // Dropouts (0.5%) plus three discs of 6 µm (≈ 113 points each, less
        // where they leave the map or overlap): between 0.5% and 3.5%.
        assert!(n > 0.005 && n < 0.035, "{n}");
        // Tilt and bow add 0.25 and 0.3 µm over the map; level(2) takes
        // them off and leaves about the texture's 0.1 µm rms.
        let sq = |m: &Measurement| m.fill().unwrap().areal_parameters().unwrap().sq;
        let (raw, flat) = (sq(&m), sq(&m.level(2).unwrap()));
        assert!(
            raw > 1.5 * flat && (flat - 0.1).abs() < 0.03,
            "raw {raw}, levelled {flat}"
        );
        assert!(g
            .generate(5462, 4, 1.0, 1)
            .unwrap_err()
            .to_string()
            .contains("5461"));
        let holey = MeasuredLike {
            holes: MAX_HOLES + 1,
            ..MeasuredLike::default()
        };
        assert!(holey
            .generate(8, 8, 1.0, 1)
            .unwrap_err()
            .to_string()
            .contains("at most 1000"));
        // The same seed, the same map.
        assert!(g
            .generate(128, 96, 1.0, 4)
            .unwrap()
            .data()
            .iter()
            .zip(m.data())
            .all(|(a, b)| a == b || a.is_nan() && b.is_nan()));
    }
}
