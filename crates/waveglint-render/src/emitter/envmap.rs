//! `envmap`: an environment map at infinity, a latitude-longitude image.
//!
//! | parameter | type      | default  | meaning |
//! |-----------|-----------|----------|---------|
//! | filename  | string    | —        | a float EXR (RGB(A) or one channel) or a Radiance `.hdr`, width = 2 × height |
//! | scale     | float     | 1        | a factor on the radiance |
//! | to_world  | transform | identity | orients it |
//!
//! Mitsuba 3's conventions, so that the same file lights a scene the same:
//! in the map's own frame +y is up; texture coordinates (u, v) ∈ [0, 1]²
//! are the direction `(sin φ sin θ, cos θ, −cos φ sin θ)` with φ = 2πu and
//! θ = πv (u = 0 looks along −z, u = ¼ along +x; row 0 is the zenith).
//! Radiance is interpolated bilinearly: in u between texel centres
//! (u = (x + ½)/W at column x), periodically; in v from row 0 at v = 0 to
//! row H − 1 at v = 1.
//!
//! Importance sampling: a piecewise-constant density over the cells between
//! those texel centres, each ∝ the largest luminance of its four corners ×
//! sin θ at its centre (so that it is positive wherever the radiance is),
//! uniform within a cell; per solid angle `p(ω) = p(u, v) / (2π² sin θ)`.

use std::f64::consts::PI;
use std::path::Path;
use std::sync::Arc;

use glam::{DMat4, DVec3};
use rayon::prelude::*;

use super::DirectionSample;
use crate::distribution::Distribution2D;
use crate::error::{Error, Result};
use crate::spectrum::{SampledSpectrum, Upsampler, MAX_WAVELENGTHS};

/// The largest width a map may have (its height is half of it), to refuse
/// absurd files before reading: 16384 × 8192 is the largest HDRI in common
/// use, already 1.6 GB of RGB.
pub const MAX_WIDTH: usize = 1 << 14;

/// A latitude-longitude image: `width = 2 · height` linear RGB texels,
/// row-major from the zenith.
#[derive(Clone, Debug, PartialEq)]
pub struct LatLong {
    pub width: usize,
    pub height: usize,
    pub rgb: Vec<[f32; 3]>,
}

impl LatLong {
    /// Checks the shape and the values: width = 2 · height ≥ 4, every texel
    /// finite and non-negative.
    pub fn validate(&self) -> std::result::Result<(), String> {
        if self.height < 2 || self.width != 2 * self.height {
            return Err(format!(
                "is {}×{}; an environment map is latitude-longitude, width = 2 × height (at least 4×2)",
                self.width, self.height
            ));
        }
        if self.rgb.len() != self.width * self.height {
            return Err(format!(
                "holds {} texels, not {}",
                self.rgb.len(),
                self.width * self.height
            ));
        }
        if let Some(i) = self
            .rgb
            .iter()
            .position(|p| !p.iter().all(|c| c.is_finite() && *c >= 0.0))
        {
            let p = self.rgb[i];
            return Err(format!(
                "texel ({}, {}) is ({}, {}, {}); radiance must be finite and non-negative",
                i % self.width,
                i / self.width,
                p[0],
                p[1],
                p[2]
            ));
        }
        Ok(())
    }

    /// Reads a float EXR (R, G, B; a single channel as grey) or a Radiance
    /// `.hdr`, by extension, and validates it.
    pub fn load(path: &Path) -> Result<Self> {
        let bad = |message: String| Error::Mesh {
            path: path.to_path_buf(),
            message,
        };
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        let map = match ext.as_deref() {
            Some("exr") => read_exr(path, [MAX_WIDTH, MAX_WIDTH / 2]).map_err(bad)?,
            Some("hdr") => read_hdr(path).map_err(bad)?,
            _ => {
                return Err(bad(
                    "unknown environment map extension; expected .exr or .hdr".into(),
                ))
            }
        };
        map.validate().map_err(bad)?;
        Ok(map)
    }

    /// Writes it as a float RGB EXR, atomically.
    pub fn write_exr(&self, path: &Path) -> Result<()> {
        Ok(waveglint::image::write_rgb_exr(
            path,
            self.width,
            self.height,
            &self.rgb,
        )?)
    }
}

/// Reads a float OpenEXR file's R, G, B (or its one channel) as linear RGB
/// texels (also used by the `bitmap` texture), refusing one larger than
/// `max` (width, height) before reading its pixels.
pub(crate) fn read_exr(path: &Path, max: [usize; 2]) -> std::result::Result<LatLong, String> {
    use exr::prelude::*;
    let unreadable = |e: exr::error::Error| format!("not a readable OpenEXR file ({e})");
    let file = std::fs::File::open(path).map_err(|e| e.to_string())?;
    let meta = exr::meta::MetaData::read_from_buffered(std::io::BufReader::new(file), false)
        .map_err(unreadable)?;
    let header = meta.headers.first().ok_or("OpenEXR file has no layers")?;
    let size = header.layer_size;
    if size.0 > max[0] || size.1 > max[1] {
        return Err(format!(
            "is {}×{}, larger than {}×{}",
            size.0, size.1, max[0], max[1]
        ));
    }
    let names: Vec<String> = header
        .channels
        .list
        .iter()
        .map(|c| c.name.to_string())
        .collect();
    let grey = names.len() == 1;
    if !grey && !["R", "G", "B"].iter().all(|c| names.iter().any(|n| n == c)) {
        return Err(format!(
            "has channels {}; expected R, G, B or one channel",
            names.join(", ")
        ));
    }
    let image = read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .first_valid_layer()
        .all_attributes()
        .from_file(path)
        .map_err(unreadable)?;
    let layer = image.layer_data;
    let (w, h) = (layer.size.0, layer.size.1);
    let channel = |name: &str| -> Vec<f32> {
        let c = if grey {
            &layer.channel_data.list[0]
        } else {
            layer
                .channel_data
                .list
                .iter()
                .find(|c| c.name.eq(name))
                .expect("checked in the header")
        };
        c.sample_data.values_as_f32().collect()
    };
    let (r, g, b) = (channel("R"), channel("G"), channel("B"));
    Ok(LatLong {
        width: w,
        height: h,
        rgb: (0..w * h).map(|i| [r[i], g[i], b[i]]).collect(),
    })
}

fn read_hdr(path: &Path) -> std::result::Result<LatLong, String> {
    use image::codecs::hdr::HdrDecoder;
    use image::ImageDecoder;
    let file = std::fs::File::open(path).map_err(|e| e.to_string())?;
    let decoder = HdrDecoder::new(std::io::BufReader::new(file))
        .map_err(|e| format!("not a readable Radiance .hdr file ({e})"))?;
    let (w, h) = decoder.dimensions();
    let (w, h) = (w as usize, h as usize);
    if w > MAX_WIDTH || h > MAX_WIDTH / 2 {
        return Err(format!(
            "is {w}×{h}, larger than {MAX_WIDTH}×{}",
            MAX_WIDTH / 2
        ));
    }
    let mut bytes = zeroed(decoder.total_bytes())?;
    decoder
        .read_image(&mut bytes)
        .map_err(|e| format!("not a readable Radiance .hdr file ({e})"))?;
    let rgb = bytes
        .chunks_exact(12)
        .map(|p| {
            let f = |i: usize| f32::from_ne_bytes([p[i], p[i + 1], p[i + 2], p[i + 3]]);
            [f(0), f(4), f(8)]
        })
        .collect();
    Ok(LatLong {
        width: w,
        height: h,
        rgb,
    })
}

/// `len` zero bytes, or an error where they cannot be had (a file's header
/// may ask for gigabytes that its data will not fill).
pub(crate) fn zeroed(len: u64) -> std::result::Result<Vec<u8>, String> {
    let too_large = || format!("needs {len} bytes to decode, more than this machine can give");
    let len = usize::try_from(len).map_err(|_| too_large())?;
    let mut bytes = Vec::new();
    bytes.try_reserve_exact(len).map_err(|_| too_large())?;
    bytes.resize(len, 0);
    Ok(bytes)
}

/// An environment map: the image, a scale and an orientation.
#[derive(Clone, Debug, PartialEq)]
pub struct Envmap {
    pub map: Arc<LatLong>,
    pub scale: f64,
    pub to_world: DMat4,
}

impl Envmap {
    pub(super) fn prepare(&self, up: &Upsampler) -> EnvmapSpectrum<'_> {
        let map = &*self.map;
        let n = up.len();
        // Each texel's spectrum, times the scale; one value a texel for a
        // grey map (its spectra are flat), so that it stays small in cache.
        let grey = map.rgb.iter().all(|p| p[0] == p[1] && p[1] == p[2]);
        let stride = if grey { 1 } else { n };
        let values: Vec<f32> = map
            .rgb
            .par_iter()
            .flat_map_iter(|p| {
                let s =
                    up.illuminant(DVec3::new(p[0].into(), p[1].into(), p[2].into())) * self.scale;
                (0..stride).map(move |j| s.as_slice()[j])
            })
            .collect();
        let (w, h) = (map.width, map.height);
        let luminance = |x: usize, y: usize| {
            let p = map.rgb[y * w + x % w];
            0.2126 * f64::from(p[0]) + 0.7152 * f64::from(p[1]) + 0.0722 * f64::from(p[2])
        };
        // Cells between texel centres: column i from centre i to i + 1, row j
        // from row j to j + 1.
        let cells: Vec<f64> = (0..h - 1)
            .flat_map(|j| (0..w).map(move |i| (i, j)))
            .map(|(i, j)| {
                let corners =
                    [(i, j), (i + 1, j), (i, j + 1), (i + 1, j + 1)].map(|(x, y)| luminance(x, y));
                let theta = PI * (j as f64 + 0.5) / (h - 1) as f64;
                corners.into_iter().fold(0.0, f64::max) * theta.sin()
            })
            .collect();
        EnvmapSpectrum {
            map,
            values,
            n,
            stride,
            distribution: Distribution2D::new(&cells, w, h - 1),
            to_world: self.to_world,
            to_local: self.to_world.inverse(),
        }
    }
}

/// An environment map at the render's wavelengths.
#[derive(Clone, Debug)]
pub struct EnvmapSpectrum<'s> {
    map: &'s LatLong,
    /// `stride` values a texel, row-major: K, or 1 for a grey map.
    values: Vec<f32>,
    n: usize,
    stride: usize,
    /// None for an all-black map.
    distribution: Option<Distribution2D>,
    to_world: DMat4,
    to_local: DMat4,
}

impl EnvmapSpectrum<'_> {
    /// The radiance at texture coordinates (u, v), bilinear as Mitsuba's.
    fn at_uv(&self, u: f64, v: f64) -> SampledSpectrum {
        let (w, h) = (self.map.width, self.map.height);
        let px = (u - u.floor()) * w as f64 - 0.5;
        let py = v.clamp(0.0, 1.0) * (h - 1) as f64;
        let (x0, y0) = (px.floor(), py.floor().min((h - 2) as f64));
        let (fx, fy) = ((px - x0) as f32, (py - y0) as f32);
        let x0 = (x0 as isize).rem_euclid(w as isize) as usize;
        let x1 = (x0 + 1) % w;
        let y0 = y0 as usize;
        let k = self.stride;
        let at = |x: usize, y: usize| &self.values[(y * w + x) * k..(y * w + x + 1) * k];
        let corners = [
            (at(x0, y0), (1.0 - fx) * (1.0 - fy)),
            (at(x1, y0), fx * (1.0 - fy)),
            (at(x0, y0 + 1), (1.0 - fx) * fy),
            (at(x1, y0 + 1), fx * fy),
        ];
        let mut sum = [0.0f32; MAX_WAVELENGTHS];
        for (texel, weight) in corners {
            for (s, t) in sum.iter_mut().zip(texel) {
                *s += weight * t;
            }
        }
        let grey = k == 1;
        SampledSpectrum::from_fn(self.n, |j| f64::from(sum[if grey { 0 } else { j }]))
    }

    /// (u, v) of a world direction, and sin θ = sin πv.
    fn uv_of(&self, d: DVec3) -> (f64, f64, f64) {
        let l = self.to_local.transform_vector3(d).normalize();
        let u = l.x.atan2(-l.z) / (2.0 * PI);
        let cos_t = l.y.clamp(-1.0, 1.0);
        let sin_t = (1.0 - cos_t * cos_t).max(0.0).sqrt();
        (u - u.floor(), cos_t.acos() / PI, sin_t)
    }

    /// The radiance arriving from world direction `d`.
    #[must_use]
    pub fn eval(&self, d: DVec3) -> SampledSpectrum {
        let (u, v, _) = self.uv_of(d);
        self.at_uv(u, v)
    }

    /// [`EnvmapSpectrum::eval`] and [`EnvmapSpectrum::pdf_direction`] at
    /// once, sharing the direction's texture coordinates.
    #[must_use]
    pub fn eval_pdf(&self, d: DVec3) -> (SampledSpectrum, f64) {
        let (u, v, sin_t) = self.uv_of(d);
        (self.at_uv(u, v), self.pdf_uv(u, v, sin_t))
    }

    /// A direction drawn by luminance × sin θ.
    #[must_use]
    pub fn sample_direction(&self, u: [f64; 2]) -> Option<DirectionSample> {
        let dist = self.distribution.as_ref()?;
        let (cell, pdf_uv) = dist.sample(u);
        let w = self.map.width as f64;
        let tu = (cell[0] * w + 0.5) / w;
        let tv = cell[1];
        let (theta, phi) = (PI * tv, 2.0 * PI * tu);
        let sin_t = theta.sin();
        if sin_t.is_nan() || sin_t <= 0.0 || pdf_uv.is_nan() || pdf_uv <= 0.0 {
            return None;
        }
        let local = DVec3::new(phi.sin() * sin_t, theta.cos(), -phi.cos() * sin_t);
        let wi = self.to_world.transform_vector3(local).normalize();
        Some(DirectionSample {
            wi,
            distance: f64::INFINITY,
            radiance: self.at_uv(tu, tv),
            pdf: pdf_uv / (2.0 * PI * PI * sin_t),
            delta: false,
        })
    }

    /// Asks the cache for what [`EnvmapSpectrum::sample_direction`] of `u`
    /// reads first.
    pub fn prefetch_sample(&self, u: [f64; 2]) {
        if let Some(d) = &self.distribution {
            d.prefetch(u);
        }
    }

    /// The density of [`EnvmapSpectrum::sample_direction`] at world direction `d`.
    #[must_use]
    pub fn pdf_direction(&self, d: DVec3) -> f64 {
        let (u, v, sin_t) = self.uv_of(d);
        self.pdf_uv(u, v, sin_t)
    }

    /// The density per solid angle at texture coordinates (u, v), where
    /// sin θ = `sin_t`.
    fn pdf_uv(&self, u: f64, v: f64, sin_t: f64) -> f64 {
        let Some(dist) = &self.distribution else {
            return 0.0;
        };
        let w = self.map.width as f64;
        let cu = u - 0.5 / w;
        if sin_t.is_nan() || sin_t <= 0.0 {
            return 0.0;
        }
        dist.pdf([cu - cu.floor(), v]) / (2.0 * PI * PI * sin_t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `eval` and `pdf_direction` against the module's definitions written
    /// out from the map's own texels: bilinear between texel centres
    /// (periodic in u), and the density of the cell between them, ∝ its
    /// largest corner luminance × sin θ at its centre. A coloured map (one
    /// value a wavelength a texel) and a grey one (one value a texel).
    #[test]
    fn lookups_follow_the_texels() {
        use crate::spectrum::Wavelengths;
        let (w, h) = (8, 4);
        let colour = |i: usize| {
            let t = i as f32;
            [1.0 + (0.7 * t).sin(), 1.2 + (1.3 * t).cos(), 0.5 + 0.04 * t]
        };
        let coloured = LatLong {
            width: w,
            height: h,
            rgb: (0..w * h).map(colour).collect(),
        };
        let grey = LatLong {
            width: w,
            height: h,
            rgb: (0..w * h).map(|i| [colour(i)[0]; 3]).collect(),
        };
        let up = Upsampler::new(&Wavelengths::default());
        for map in [coloured, grey] {
            let env = Envmap {
                map: Arc::new(map),
                scale: 0.5,
                to_world: DMat4::IDENTITY,
            };
            let (e, map) = (env.prepare(&up), &*env.map);
            let texel = |x: usize, y: usize| {
                let p = map.rgb[y * w + x % w];
                up.illuminant(DVec3::new(p[0].into(), p[1].into(), p[2].into())) * 0.5
            };
            let lum = |x: usize, y: usize| {
                let p = map.rgb[y * w + x % w].map(f64::from);
                0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2]
            };
            let cell = |x: usize, y: usize| {
                let m = [lum(x, y), lum(x + 1, y), lum(x, y + 1), lum(x + 1, y + 1)];
                m.into_iter().fold(0.0, f64::max) * (PI * (y as f64 + 0.5) / (h - 1) as f64).sin()
            };
            let total: f64 = (0..h - 1)
                .flat_map(|y| (0..w).map(move |x| (x, y)))
                .map(|(x, y)| cell(x, y))
                .sum();
            let near_poles = [(0.61, 0.002), (0.13, 0.998)];
            for (u, v) in [(0.3, 0.4), (0.97, 0.2), (0.01, 0.8), (0.52, 0.55)]
                .into_iter()
                .chain(near_poles)
            {
                let (phi, theta) = (2.0 * PI * u, PI * v);
                let d = DVec3::new(
                    phi.sin() * theta.sin(),
                    theta.cos(),
                    -phi.cos() * theta.sin(),
                );
                let px = u * w as f64 - 0.5;
                let py = v * (h - 1) as f64;
                let (x0, y0) = (
                    px.floor().rem_euclid(w as f64) as usize,
                    py.floor() as usize,
                );
                let (fx, fy) = (px - px.floor(), py - py.floor());
                let want = texel(x0, y0) * ((1.0 - fx) * (1.0 - fy))
                    + texel(x0 + 1, y0) * (fx * (1.0 - fy))
                    + texel(x0, y0 + 1) * ((1.0 - fx) * fy)
                    + texel(x0 + 1, y0 + 1) * (fx * fy);
                let (got, pdf) = e.eval_pdf(d);
                for (g, t) in got.as_slice().iter().zip(want.as_slice()) {
                    assert!(
                        (g - t).abs() <= 1e-5 * t,
                        "({u}, {v}): {got:?} against {want:?}"
                    );
                }
                let want_pdf =
                    cell(x0, y0) / total * (w * (h - 1)) as f64 / (2.0 * PI * PI * theta.sin());
                assert!(
                    (pdf - want_pdf).abs() <= 1e-6 * want_pdf,
                    "({u}, {v}): {pdf} against {want_pdf}"
                );
                assert_eq!(pdf, e.pdf_direction(d));
            }
        }
    }

    /// A Radiance `.hdr` (RGBE, 8-bit mantissas) and a float EXR of the same
    /// map load to the same texels, to RGBE's precision.
    #[test]
    fn hdr_and_exr_files_load_alike() {
        let dir = tempfile::tempdir().unwrap();
        let map = crate::emitter::studio::studio(16);
        let exr = dir.path().join("m.exr");
        map.write_exr(&exr).unwrap();
        let hdr = dir.path().join("m.hdr");
        let pixels: Vec<image::Rgb<f32>> = map.rgb.iter().map(|p| image::Rgb(*p)).collect();
        let file = std::fs::File::create(&hdr).unwrap();
        image::codecs::hdr::HdrEncoder::new(file)
            .encode(&pixels, map.width, map.height)
            .unwrap();
        let (a, b) = (LatLong::load(&exr).unwrap(), LatLong::load(&hdr).unwrap());
        assert_eq!(a, map);
        assert_eq!((b.width, b.height), (16, 8));
        for (p, q) in a.rgb.iter().zip(&b.rgb) {
            for c in 0..3 {
                assert!((p[c] - q[c]).abs() <= 0.01 * p[c], "{p:?} vs {q:?}");
            }
        }
        // Not an image, and an unknown extension.
        std::fs::write(dir.path().join("x.hdr"), b"not an image").unwrap();
        assert!(LatLong::load(&dir.path().join("x.hdr")).is_err());
        assert!(LatLong::load(&dir.path().join("x.png")).is_err());
    }

    /// A header past [`MAX_WIDTH`] is refused before its pixels are
    /// allocated: this 60-byte file declares 32768 × 16384 texels (6 GB).
    #[test]
    fn an_hdr_header_past_the_largest_map_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("huge.hdr");
        std::fs::write(
            &path,
            b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 16384 +X 32768\n",
        )
        .unwrap();
        let err = LatLong::load(&path).unwrap_err().to_string();
        assert!(
            err.ends_with("is 32768×16384, larger than 16384×8192"),
            "{err}"
        );
    }
}
