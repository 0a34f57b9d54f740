//! `bitmap`: an image over (u, v), in Mitsuba 3's conventions.
//!
//! | parameter   | type      | default  | meaning |
//! |-------------|-----------|----------|---------|
//! | filename    | string    | —        | an 8- or 16-bit PNG (grey or RGB, alpha dropped) or a float OpenEXR (R, G, B or one channel) |
//! | filter_type | string    | bilinear | `bilinear` or `nearest` |
//! | wrap_mode   | string    | repeat   | `repeat`, `mirror` or `clamp`, outside [0, 1] |
//! | raw         | boolean   | false    | keep a PNG's values as stored instead of decoding them from sRGB |
//! | to_uv       | transform | identity | applied to (u, v) first; its z row and column are dropped |
//!
//! Row 0 of the file is v = 0 and column 0 is u = 0; texel (i, j) is
//! centred at ((i + ½)/W, (j + ½)/H). `nearest` takes the texel containing
//! (u, v); `bilinear` blends the four texels around it, in linear values
//! (each PNG texel decoded from sRGB first), as Mitsuba 3.9's `bitmap`
//! evaluates (checked with its Python package). Wrapping acts on texel
//! indices: `repeat` modulo the size, `mirror` reflecting at the edges
//! (−1 → 0, W → W − 1), `clamp` to the edge. An EXR holds linear values.

use std::path::Path;
use std::sync::Arc;

use glam::{DVec2, DVec3};

use super::UvTransform;

/// The largest side a bitmap may have (16384² texels are 3.2 GB of RGB).
pub const MAX_SIDE: usize = 1 << 14;

/// How values between texel centres are found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FilterType {
    Bilinear,
    Nearest,
}

/// What coordinates outside [0, 1] read.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WrapMode {
    Repeat,
    Mirror,
    Clamp,
}

impl std::str::FromStr for FilterType {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        match s {
            "bilinear" => Ok(Self::Bilinear),
            "nearest" => Ok(Self::Nearest),
            _ => Err(format!(
                "filter_type \"{s}\" is not one of bilinear, nearest"
            )),
        }
    }
}

impl std::str::FromStr for WrapMode {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        match s {
            "repeat" => Ok(Self::Repeat),
            "mirror" => Ok(Self::Mirror),
            "clamp" => Ok(Self::Clamp),
            _ => Err(format!(
                "wrap_mode \"{s}\" is not one of repeat, mirror, clamp"
            )),
        }
    }
}

impl WrapMode {
    /// The texel index that index `i` reads on an axis of `n` texels.
    #[must_use]
    pub fn wrap(self, i: i64, n: usize) -> usize {
        let n = n as i64;
        let w = match self {
            WrapMode::Repeat => i.rem_euclid(n),
            WrapMode::Clamp => i.clamp(0, n - 1),
            WrapMode::Mirror => {
                let m = i.rem_euclid(2 * n);
                if m >= n {
                    2 * n - 1 - m
                } else {
                    m
                }
            }
        };
        w as usize
    }
}

/// An image's linear RGB texels, row-major from row 0 (v = 0).
#[derive(Clone, Debug, PartialEq)]
pub struct BitmapImage {
    pub width: usize,
    pub height: usize,
    pub rgb: Vec<[f32; 3]>,
}

/// The sRGB decoding of an encoded value in [0, 1].
#[must_use]
pub fn srgb_decode(c: f64) -> f64 {
    if c <= 0.040_45 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

impl BitmapImage {
    /// Reads a PNG (decoded from sRGB unless `raw`) or an OpenEXR file, by
    /// its extension.
    pub fn load(path: &Path, raw: bool) -> std::result::Result<Self, String> {
        let extension = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        let image = match extension.as_deref() {
            Some("png") => read_png(path, raw)?,
            Some("exr") => {
                let map = crate::emitter::envmap::read_exr(path, [MAX_SIDE; 2])?;
                Self {
                    width: map.width,
                    height: map.height,
                    rgb: map.rgb,
                }
            }
            _ => return Err("unknown image extension; expected .png or .exr".into()),
        };
        if image.width == 0
            || image.height == 0
            || image.width > MAX_SIDE
            || image.height > MAX_SIDE
        {
            return Err(format!(
                "is {}×{}; a bitmap has 1 to {MAX_SIDE} texels a side",
                image.width, image.height
            ));
        }
        if let Some(p) = image
            .rgb
            .iter()
            .find(|p| p.iter().any(|c| !(c.is_finite() && *c >= 0.0)))
        {
            return Err(format!(
                "holds a texel that is negative or not finite ({p:?})"
            ));
        }
        Ok(image)
    }
}

fn read_png(path: &Path, raw: bool) -> std::result::Result<BitmapImage, String> {
    let unreadable = |e: png::DecodingError| format!("not a readable PNG ({e})");
    let file = std::fs::File::open(path).map_err(|e| e.to_string())?;
    let mut decoder = png::Decoder::new(std::io::BufReader::new(file));
    // Palettes and 1-, 2-, 4-bit greys to 8 bits; 16 bits stay.
    decoder.set_transformations(png::Transformations::EXPAND);
    let mut reader = decoder.read_info().map_err(unreadable)?;
    let (width, height) = {
        let info = reader.info();
        (info.width as usize, info.height as usize)
    };
    if width > MAX_SIDE || height > MAX_SIDE {
        return Err(format!(
            "is {width}×{height}, larger than {MAX_SIDE} a side"
        ));
    }
    let (colour, depth) = reader.output_color_type();
    let len = reader
        .output_buffer_size()
        .ok_or_else(|| "PNG too large".to_string())?;
    let mut buf = crate::emitter::envmap::zeroed(len as u64)?;
    reader.next_frame(&mut buf).map_err(unreadable)?;
    let bytes = match depth {
        png::BitDepth::Sixteen => 2,
        png::BitDepth::Eight => 1,
        other => return Err(format!("has {other:?}-bit samples; expected 8 or 16")),
    };
    let sample = |p: &[u8], i: usize| {
        if bytes == 2 {
            f64::from(u16::from_be_bytes([p[2 * i], p[2 * i + 1]])) / 65535.0
        } else {
            f64::from(p[i]) / 255.0
        }
    };
    let channels = match colour {
        png::ColorType::Grayscale => 1,
        png::ColorType::GrayscaleAlpha => 2,
        png::ColorType::Rgb => 3,
        png::ColorType::Rgba => 4,
        png::ColorType::Indexed => return Err("has a palette that did not expand".into()),
    };
    let decode = |p: &[u8], i: usize| {
        let c = sample(p, i);
        (if raw { c } else { srgb_decode(c) }) as f32
    };
    let rgb: Vec<[f32; 3]> = buf
        .chunks_exact(channels * bytes)
        .take(width * height)
        .map(|p| {
            if channels < 3 {
                [decode(p, 0); 3]
            } else {
                [decode(p, 0), decode(p, 1), decode(p, 2)]
            }
        })
        .collect();
    if rgb.len() != width * height {
        return Err(format!("decoded {} texels for {width}×{height}", rgb.len()));
    }
    Ok(BitmapImage { width, height, rgb })
}

/// A bitmap texture: the image and how it is looked up.
#[derive(Clone, Debug, PartialEq)]
pub struct Bitmap {
    pub image: Arc<BitmapImage>,
    pub filter: FilterType,
    pub wrap: WrapMode,
    pub to_uv: UvTransform,
}

impl Bitmap {
    /// The texels a lookup at `uv` reads and their weights (summing to 1).
    pub fn texels(&self, uv: DVec2) -> impl Iterator<Item = (usize, f64)> {
        let uv = self.to_uv.apply(uv);
        let (w, h) = (self.image.width, self.image.height);
        let at = |x: i64, y: i64| self.wrap.wrap(y, h) * w + self.wrap.wrap(x, w);
        // Far or non-finite coordinates read some texel, never overflow.
        let bound = |t: f64| {
            if t.is_finite() {
                t.clamp(-1e15, 1e15)
            } else {
                0.0
            }
        };
        let (px, py) = (bound(uv.x * w as f64), bound(uv.y * h as f64));
        let corners = match self.filter {
            FilterType::Nearest => [
                (at(px.floor() as i64, py.floor() as i64), 1.0),
                (0, 0.0),
                (0, 0.0),
                (0, 0.0),
            ],
            FilterType::Bilinear => {
                let (px, py) = (px - 0.5, py - 0.5);
                let (x0, y0) = (px.floor(), py.floor());
                let (fx, fy) = (px - x0, py - y0);
                let (x0, y0) = (x0 as i64, y0 as i64);
                [
                    (at(x0, y0), (1.0 - fx) * (1.0 - fy)),
                    (at(x0 + 1, y0), fx * (1.0 - fy)),
                    (at(x0, y0 + 1), (1.0 - fx) * fy),
                    (at(x0 + 1, y0 + 1), fx * fy),
                ]
            }
        };
        corners.into_iter().filter(|&(_, weight)| weight != 0.0)
    }

    /// ∇_(u,v) of the luminance at `uv` (Mitsuba's `eval_1_grad`): the
    /// derivative of the bilinear blend within the texel cell, through
    /// `to_uv`'s linear part; zero for `nearest`, whose lookups are flat
    /// almost everywhere.
    #[must_use]
    pub fn eval_1_grad(&self, uv: DVec2) -> DVec2 {
        if self.filter == FilterType::Nearest {
            return DVec2::ZERO;
        }
        let [a, b] = self.to_uv.linear();
        let st = self.to_uv.apply(uv);
        let (w, h) = (self.image.width, self.image.height);
        let (px, py) = (st.x * w as f64 - 0.5, st.y * h as f64 - 0.5);
        if !(px.is_finite() && py.is_finite()) || px.abs() > 1e15 || py.abs() > 1e15 {
            return DVec2::ZERO;
        }
        let (x0, y0) = (px.floor(), py.floor());
        let (fx, fy) = (px - x0, py - y0);
        let (x0, y0) = (x0 as i64, y0 as i64);
        let f = |x: i64, y: i64| {
            let p = self.image.rgb[self.wrap.wrap(y, h) * w + self.wrap.wrap(x, w)];
            super::luminance(DVec3::new(p[0].into(), p[1].into(), p[2].into()))
        };
        let (f00, f10, f01, f11) = (f(x0, y0), f(x0 + 1, y0), f(x0, y0 + 1), f(x0 + 1, y0 + 1));
        // ∂f/∂s and ∂f/∂t in texture space (s = px / W, t = py / H).
        let ds = w as f64 * ((1.0 - fy) * (f10 - f00) + fy * (f11 - f01));
        let dt = h as f64 * ((1.0 - fx) * (f01 - f00) + fx * (f11 - f10));
        // (s, t) = A (u, v) + b, so ∇_(u,v) = Aᵀ ∇_(s,t).
        DVec2::new(a[0] * ds + b[0] * dt, a[1] * ds + b[1] * dt)
    }

    /// The linear RGB colour at `uv`.
    #[must_use]
    pub fn eval_rgb(&self, uv: DVec2) -> DVec3 {
        self.texels(uv).fold(DVec3::ZERO, |sum, (i, weight)| {
            let p = self.image.rgb[i];
            sum + weight * DVec3::new(p[0].into(), p[1].into(), p[2].into())
        })
    }
}

#[cfg(test)]
mod tests {
    use glam::{DMat4, DVec3};

    use super::*;

    /// A 2×2 image: red, green on row 0; blue, grey on row 1.
    fn bitmap(filter: FilterType, wrap: WrapMode) -> Bitmap {
        Bitmap {
            image: Arc::new(BitmapImage {
                width: 2,
                height: 2,
                rgb: vec![
                    [0.8, 0.0, 0.0],
                    [0.0, 0.8, 0.0],
                    [0.0, 0.0, 0.8],
                    [0.4, 0.4, 0.4],
                ],
            }),
            filter,
            wrap,
            to_uv: UvTransform::default(),
        }
    }

    fn at(b: &Bitmap, u: f64, v: f64) -> [f64; 3] {
        let c = b.eval_rgb(DVec2::new(u, v));
        [c.x, c.y, c.z].map(|x| (x * 1e6).round() / 1e6)
    }

    /// The values Mitsuba 3.9's `bitmap` returns for the same 2×2 image
    /// (its red 0.577581 = sRGB 200/255, here 0.8): texel centres, the
    /// midpoint between two, and each wrap mode at u = 1.1, −0.1 and 1.6.
    #[test]
    fn lookups_match_mitsuba_for_each_mode() {
        let near = bitmap(FilterType::Nearest, WrapMode::Repeat);
        assert_eq!(at(&near, 0.25, 0.25), [0.8, 0.0, 0.0]);
        assert_eq!(at(&near, 0.75, 0.25), [0.0, 0.8, 0.0]);
        assert_eq!(at(&near, 0.25, 0.75), [0.0, 0.0, 0.8]);
        assert_eq!(at(&near, 0.5, 0.25), [0.0, 0.8, 0.0]);
        assert_eq!(at(&near, -0.1, 0.25), [0.0, 0.8, 0.0]);
        let lin = |wrap| bitmap(FilterType::Bilinear, wrap);
        let repeat = lin(WrapMode::Repeat);
        assert_eq!(at(&repeat, 0.25, 0.25), [0.8, 0.0, 0.0]);
        assert_eq!(at(&repeat, 0.5, 0.25), [0.4, 0.4, 0.0]);
        assert_eq!(at(&repeat, 0.0, 0.25), [0.4, 0.4, 0.0]);
        // 1.1: 0.7 of texel 0 (wrapped from 2), 0.3 of texel 1.
        assert_eq!(at(&repeat, 1.1, 0.25), [0.56, 0.24, 0.0]);
        assert_eq!(at(&repeat, -0.1, 0.25), [0.24, 0.56, 0.0]);
        assert_eq!(at(&repeat, 1.6, 0.25), [0.24, 0.56, 0.0]);
        let mirror = lin(WrapMode::Mirror);
        assert_eq!(at(&mirror, 1.1, 0.25), [0.0, 0.8, 0.0]);
        assert_eq!(at(&mirror, -0.1, 0.25), [0.8, 0.0, 0.0]);
        assert_eq!(at(&mirror, 1.6, 0.25), [0.56, 0.24, 0.0]);
        let clamp = lin(WrapMode::Clamp);
        assert_eq!(at(&clamp, 1.1, 0.25), [0.0, 0.8, 0.0]);
        assert_eq!(at(&clamp, -0.1, 0.25), [0.8, 0.0, 0.0]);
        assert_eq!(at(&clamp, 1.6, 0.25), [0.0, 0.8, 0.0]);
        // Between all four centres.
        assert_eq!(at(&repeat, 0.5, 0.5), [0.3, 0.3, 0.3]);
        // to_uv: u scaled by ½ reads u = 0.25 at u = 0.5.
        let scaled = Bitmap {
            to_uv: UvTransform::from_mat4(DMat4::from_scale(DVec3::new(0.5, 1.0, 1.0))),
            ..repeat.clone()
        };
        assert_eq!(at(&scaled, 0.5, 0.25), [0.8, 0.0, 0.0]);
        assert!(at(&repeat, f64::NAN, 1e300).iter().all(|c| c.is_finite()));
    }

    /// The sRGB curve at its two pieces (IEC 61966-2-1): 200/255 → 0.577580,
    /// 10/255 → 0.003035, and the ends.
    /// The gradient of a ramp of luminance 0.1 i along u (repeat wraps it
    /// only past the last texel) is 0.1 W in u and 0 in v, through a to_uv
    /// scaling u by 2 twice that; nearest has none.
    #[test]
    fn gradient_of_a_linear_ramp() {
        let (w, h) = (8usize, 4usize);
        let rgb = (0..w * h).map(|i| [0.1 * (i % w) as f32; 3]).collect();
        let mut b = Bitmap {
            image: Arc::new(BitmapImage {
                width: w,
                height: h,
                rgb,
            }),
            filter: FilterType::Bilinear,
            wrap: WrapMode::Clamp,
            to_uv: UvTransform::default(),
        };
        let lum = super::super::luminance(DVec3::ONE);
        let g = b.eval_1_grad(DVec2::new(0.4, 0.3));
        assert!((g.x - 0.1 * w as f64 * lum).abs() < 1e-5, "{g}");
        assert!(g.y.abs() < 1e-12, "{g}");
        // A finite difference of eval_rgb agrees.
        let d = 1e-6;
        let fd = (super::super::luminance(b.eval_rgb(DVec2::new(0.4 + d, 0.3)))
            - super::super::luminance(b.eval_rgb(DVec2::new(0.4 - d, 0.3))))
            / (2.0 * d);
        assert!((fd - g.x).abs() < 1e-4, "{fd} vs {}", g.x);
        b.to_uv = UvTransform::from_mat4(DMat4::from_scale(DVec3::new(2.0, 1.0, 1.0)));
        let g2 = b.eval_1_grad(DVec2::new(0.2, 0.3));
        assert!((g2.x - 2.0 * g.x).abs() < 1e-5, "{g2}");
        b.filter = FilterType::Nearest;
        assert_eq!(b.eval_1_grad(DVec2::new(0.4, 0.3)), DVec2::ZERO);
    }

    #[test]
    fn srgb_decoding() {
        assert!((srgb_decode(200.0 / 255.0) - 0.577_580_4).abs() < 1e-6);
        assert!((srgb_decode(10.0 / 255.0) - 0.003_035_27).abs() < 1e-8);
        assert_eq!(srgb_decode(0.0), 0.0);
        assert!((srgb_decode(1.0) - 1.0).abs() < 1e-15);
    }

    /// 8- and 16-bit PNGs, RGB and grey-alpha, read back decoded from sRGB
    /// (or raw), and EXRs as they are; a file that is not a PNG is an error.
    #[test]
    fn png_files_load() {
        let dir = tempfile::tempdir().unwrap();
        let write = |name: &str, colour, depth, data: &[u8]| {
            let path = dir.path().join(name);
            let file = std::fs::File::create(&path).unwrap();
            let mut enc = png::Encoder::new(std::io::BufWriter::new(file), 2, 1);
            enc.set_color(colour);
            enc.set_depth(depth);
            enc.write_header().unwrap().write_image_data(data).unwrap();
            path
        };
        let p8 = write(
            "a.png",
            png::ColorType::Rgb,
            png::BitDepth::Eight,
            &[200, 10, 0, 255, 255, 255],
        );
        let img = BitmapImage::load(&p8, false).unwrap();
        assert!((f64::from(img.rgb[0][0]) - 0.577_580_4).abs() < 1e-6);
        assert!((f64::from(img.rgb[0][1]) - 0.003_035_27).abs() < 1e-7);
        assert_eq!(img.rgb[1], [1.0; 3]);
        let raw = BitmapImage::load(&p8, true).unwrap();
        assert!((f64::from(raw.rgb[0][0]) - 200.0 / 255.0).abs() < 1e-7);
        // 16-bit grey + alpha: 0x8000 and 0xffff, alpha dropped.
        let p16 = write(
            "b.png",
            png::ColorType::GrayscaleAlpha,
            png::BitDepth::Sixteen,
            &[0x80, 0, 0, 7, 0xff, 0xff, 0, 0],
        );
        let img = BitmapImage::load(&p16, true).unwrap();
        assert!((f64::from(img.rgb[0][1]) - 32768.0 / 65535.0).abs() < 1e-7);
        assert_eq!(img.rgb[1], [1.0; 3]);
        // An EXR keeps its linear values, raw or not; a negative one is an error.
        let exr = dir.path().join("d.exr");
        waveglint::image::write_rgb_exr(&exr, 2, 1, &[[0.25, 2.0, 0.5], [0.0, 0.0, 1.0]]).unwrap();
        let img = BitmapImage::load(&exr, false).unwrap();
        assert_eq!(img.rgb, vec![[0.25, 2.0, 0.5], [0.0, 0.0, 1.0]]);
        waveglint::image::write_rgb_exr(&exr, 1, 1, &[[-0.5, 0.0, 0.0]]).unwrap();
        assert!(BitmapImage::load(&exr, false)
            .unwrap_err()
            .contains("negative"));
        let bad = dir.path().join("c.png");
        std::fs::write(&bad, b"not a png").unwrap();
        assert!(BitmapImage::load(&bad, false)
            .unwrap_err()
            .contains("not a readable PNG"));
    }

    /// A side past [`MAX_SIDE`] is refused from the header, before its
    /// pixels are allocated (a tiny file may declare gigabytes).
    #[test]
    fn a_png_past_the_largest_side_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("wide.png");
        let file = std::fs::File::create(&path).unwrap();
        let mut enc = png::Encoder::new(std::io::BufWriter::new(file), MAX_SIDE as u32 + 1, 1);
        enc.set_color(png::ColorType::Grayscale);
        enc.set_depth(png::BitDepth::Eight);
        let data = vec![7u8; MAX_SIDE + 1];
        enc.write_header().unwrap().write_image_data(&data).unwrap();
        let err = BitmapImage::load(&path, false).unwrap_err();
        assert_eq!(err, "is 16385×1, larger than 16384 a side");
    }
}
