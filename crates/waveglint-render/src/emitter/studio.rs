//! The grey studio environment (`waveglint envmap studio`): a deterministic
//! latitude-longitude map made by the project, since no HDRI can be
//! downloaded with it, for the paper's "static grayscale environment
//! lighting" (§6.2, Cutlery) and the tests.
//!
//! In the map's frame (+y up, Mitsuba's, see [`super::envmap`]), with
//! elevation e above the horizon and azimuth a measured from −z towards +x
//! (a = 2πu), radiance in W/(m² sr), grey (R = G = B):
//!
//! | part | where | radiance |
//! |------|-------|----------|
//! | floor | e < 0 | 0.04, rising to 0.08 at the horizon |
//! | walls and ceiling | e ≥ 0 | 0.12 at the horizon to 0.30 at the zenith |
//! | key soft box | a = 45°, e = 30°, 40° × 26° | 12 |
//! | fill soft box | a = 290°, e = 20°, 30° × 20° | 4 |
//! | strip light | a = 180°, e = 65°, 70° × 8° | 6 |
//!
//! Each box is a rectangle in (a, e) with edges softened over 2° by a
//! smoothstep, so that highlights have shape but no aliasing; the map is
//! sampled at texel centres. A scene with +z up turns it with
//! `<rotate x="1" angle="90"/>` in the emitter's `to_world`.

use std::f64::consts::PI;

use super::envmap::LatLong;

/// A soft box: centre azimuth and elevation, full width and height, all in
/// degrees, and its radiance.
struct SoftBox {
    azimuth: f64,
    elevation: f64,
    width: f64,
    height: f64,
    radiance: f64,
}

const BOXES: [SoftBox; 3] = [
    SoftBox {
        azimuth: 45.0,
        elevation: 30.0,
        width: 40.0,
        height: 26.0,
        radiance: 12.0,
    },
    SoftBox {
        azimuth: 290.0,
        elevation: 20.0,
        width: 30.0,
        height: 20.0,
        radiance: 4.0,
    },
    SoftBox {
        azimuth: 180.0,
        elevation: 65.0,
        width: 70.0,
        height: 8.0,
        radiance: 6.0,
    },
];

/// Width, in degrees, over which a box's edge fades.
const SOFT_EDGE: f64 = 2.0;

fn smoothstep(x: f64) -> f64 {
    let t = x.clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// The studio's radiance towards azimuth and elevation (degrees).
#[must_use]
pub fn radiance(azimuth: f64, elevation: f64) -> f64 {
    let base = if elevation < 0.0 {
        0.04 + 0.04 * (1.0 + elevation / 90.0)
    } else {
        0.12 + 0.18 * (elevation / 90.0)
    };
    let lights: f64 = BOXES
        .iter()
        .map(|b| {
            // Azimuth difference wrapped to (−180, 180].
            let da = (azimuth - b.azimuth + 540.0).rem_euclid(360.0) - 180.0;
            let de = elevation - b.elevation;
            let inside = |d: f64, half: f64| smoothstep((half - d.abs()) / SOFT_EDGE + 0.5);
            b.radiance * inside(da, 0.5 * b.width) * inside(de, 0.5 * b.height)
        })
        .sum();
    base + lights
}

/// The studio map, `width × width/2` texels (`width` even, ≥ 4).
#[must_use]
pub fn studio(width: usize) -> LatLong {
    let height = width / 2;
    let mut rgb = Vec::with_capacity(width * height);
    for y in 0..height {
        // Row y's centre, as Mitsuba reads it: v = y / (H − 1).
        let theta = PI * y as f64 / (height - 1).max(1) as f64;
        let elevation = 90.0 - theta.to_degrees();
        for x in 0..width {
            let azimuth = 360.0 * (x as f64 + 0.5) / width as f64;
            let v = radiance(azimuth, elevation) as f32;
            rgb.push([v; 3]);
        }
    }
    LatLong { width, height, rgb }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn studio_is_a_valid_grey_latlong_with_its_lights() {
        let map = studio(256);
        assert_eq!((map.width, map.height), (256, 128));
        map.validate().unwrap();
        assert!(map.rgb.iter().all(|p| p[0] == p[1] && p[1] == p[2]));
        // The key light is the brightest part, the floor the darkest.
        assert!((radiance(45.0, 30.0) - 12.18).abs() < 1e-9);
        assert!(radiance(200.0, -45.0) < 0.07);
        assert_eq!(studio(256), map, "deterministic");
    }
}
