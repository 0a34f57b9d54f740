//! A measured surface: heights on a grid that need not tile, may have
//! rectangular pixels and may lack points (docs/measured-surfaces.md).
//!
//! Profilometers and AFMs deliver this; [`Heightfield`] is what the BRDF
//! needs. The preparation steps between them ([`Measurement::fill`],
//! [`Measurement::level`], [`Measurement::crop`], [`Measurement::resample`],
//! [`Measurement::periodize`]) and the ISO 25178 parameters
//! ([`Measurement::areal_parameters`]) work on this type.

use std::path::Path;

use super::io::{check_size, HeightfieldFormat};
use super::Heightfield;
use crate::error::{Error, Result};

/// Heights `z[row][col]` in µm on a grid of `spacing` = (dx, dy) µm, the
/// first point at `origin` µm; NaN marks a point that was not measured (an
/// invalid point). Column c lies at x = origin.x + c·dx, row r at y =
/// origin.y + r·dy.
#[derive(Clone, Debug, PartialEq)]
pub struct Measurement {
    width: usize,
    height: usize,
    spacing: [f64; 2],
    origin: [f64; 2],
    data: Vec<f64>,
}

impl Measurement {
    /// A measurement of `width` columns by `height` rows from row-major
    /// heights in µm, any non-finite one an invalid point. Fails on an empty
    /// grid, a length mismatch or a spacing that is not positive.
    pub fn new(width: usize, height: usize, spacing: [f64; 2], data: Vec<f64>) -> Result<Self> {
        if width == 0 || height == 0 {
            return Err(Error::invalid(format!(
                "measurement size {width}x{height} is empty; expected at least 1x1"
            )));
        }
        if data.len() != width * height {
            return Err(Error::invalid(format!(
                "a measurement of {width}x{height} needs {} heights, got {}",
                width * height,
                data.len()
            )));
        }
        for s in spacing {
            check_spacing(s)?;
        }
        let mut data = data;
        for z in &mut data {
            if !z.is_finite() {
                *z = f64::NAN;
            }
        }
        Ok(Self {
            width,
            height,
            spacing,
            origin: [0.0, 0.0],
            data,
        })
    }

    /// A measurement whose height at point (x, y) = (c·dx, r·dy) µm is
    /// `f(x, y)`.
    pub fn from_fn(
        width: usize,
        height: usize,
        spacing: [f64; 2],
        f: impl Fn(f64, f64) -> f64,
    ) -> Result<Self> {
        let data = (0..width * height)
            .map(|i| {
                f(
                    (i % width) as f64 * spacing[0],
                    (i / width) as f64 * spacing[1],
                )
            })
            .collect();
        Self::new(width, height, spacing, data)
    }

    /// The same measurement with its first point at `origin` µm.
    #[must_use]
    pub fn with_origin(mut self, origin: [f64; 2]) -> Self {
        self.origin = origin;
        self
    }

    /// The heights of `hf`, its texel as the spacing, its first texel at the
    /// origin.
    #[must_use]
    pub fn from_heightfield(hf: &Heightfield) -> Self {
        Self {
            width: hf.width(),
            height: hf.height(),
            spacing: [hf.texel(); 2],
            origin: [0.0, 0.0],
            data: hf.data().iter().map(|&v| f64::from(v)).collect(),
        }
    }

    /// Number of columns (along x).
    #[must_use]
    pub fn width(&self) -> usize {
        self.width
    }
    /// Number of rows (along y).
    #[must_use]
    pub fn height(&self) -> usize {
        self.height
    }
    /// Point spacing (dx, dy) in µm.
    #[must_use]
    pub fn spacing(&self) -> [f64; 2] {
        self.spacing
    }
    /// Position (x, y) of the first point in µm.
    #[must_use]
    pub fn origin(&self) -> [f64; 2] {
        self.origin
    }
    /// Row-major heights in µm, NaN where a point is invalid.
    #[must_use]
    pub fn data(&self) -> &[f64] {
        &self.data
    }
    /// Number of invalid (unmeasured) points.
    #[must_use]
    pub fn invalid_count(&self) -> usize {
        self.data.iter().filter(|z| z.is_nan()).count()
    }

    /// The same heights on a square grid of `texel` µm (a file's own
    /// spacing overridden).
    pub fn with_texel(mut self, texel: f64) -> Result<Self> {
        check_spacing(texel)?;
        self.spacing = [texel; 2];
        Ok(self)
    }

    /// Heights multiplied by `scale`.
    pub fn scaled(mut self, scale: f64) -> Result<Self> {
        if !scale.is_finite() {
            return Err(Error::invalid(format!(
                "vertical scale {scale} is not a finite number"
            )));
        }
        if scale != 1.0 {
            for z in &mut self.data {
                *z *= scale;
            }
        }
        Ok(self)
    }

    /// The `width`×`height` points whose first is column `col`, row `row`.
    pub fn crop(&self, col: usize, row: usize, width: usize, height: usize) -> Result<Self> {
        let fits = |start: usize, len: usize, total: usize| {
            len > 0 && start.checked_add(len).is_some_and(|end| end <= total)
        };
        if !fits(col, width, self.width) || !fits(row, height, self.height) {
            return Err(Error::invalid(format!(
                "crop of {width}x{height} points from column {col}, row {row} does not fit in \
                 {}x{} points",
                self.width, self.height
            )));
        }
        let mut data = Vec::with_capacity(width * height);
        for r in row..row + height {
            data.extend_from_slice(&self.data[r * self.width + col..][..width]);
        }
        Ok(Self {
            width,
            height,
            spacing: self.spacing,
            origin: [
                self.origin[0] + col as f64 * self.spacing[0],
                self.origin[1] + row as f64 * self.spacing[1],
            ],
            data,
        })
    }

    /// The heightfield of these heights. Fails, saying why, while any point
    /// is invalid or the pixels are not square (the BRDF needs square
    /// texels).
    pub fn to_heightfield(&self) -> Result<Heightfield> {
        let n = self.invalid_count();
        if n > 0 {
            return Err(Error::invalid(format!(
                "{n} of {} points are invalid (not measured: NaN or masked out); fill them \
                 first (--fill, or `waveglint heightfield fill`)",
                self.data.len()
            )));
        }
        let [dx, dy] = self.spacing;
        if (dx - dy).abs() > 1e-9 * dx.max(dy) {
            return Err(Error::invalid(format!(
                "points are {dx} x {dy} µm apart, but a heightfield needs square texels; \
                 resample first (`waveglint heightfield resample --texel`) or give --texel"
            )));
        }
        let data = self.data.iter().map(|&z| z as f32).collect();
        Heightfield::new(self.width, self.height, dx, data)
    }

    /// Reads a measurement from `path`, its format chosen by the extension:
    /// X3P and GSF with their spacing, offsets and invalid points; EXR, PNG
    /// and `.npy` as [`Heightfield::load`] reads them (texel from the EXR
    /// attribute, else 1 µm), any NaN an invalid point.
    pub fn load(path: &Path) -> Result<Self> {
        match HeightfieldFormat::from_path(path)? {
            HeightfieldFormat::X3p => super::io::x3p::read(path),
            HeightfieldFormat::Gsf => super::io::gsf::read(path),
            _ => super::io::read_raster(path),
        }
    }

    /// Reads `path` as [`Measurement::load`] does, with square texels of
    /// `texel` µm when given (the file's spacing overridden) and every
    /// height times `vertical_scale`: what `--texel` and `--vertical-scale`
    /// do.
    pub fn load_with(path: &Path, texel: Option<f64>, vertical_scale: f64) -> Result<Self> {
        if let Some(t) = texel {
            check_spacing(t)?;
        }
        let m = Self::load(path)?.scaled(vertical_scale)?;
        match texel {
            Some(t) => m.with_texel(t),
            None => Ok(m),
        }
    }

    /// Writes the measurement to `path` by its extension, atomically: `.x3p`
    /// (f64 heights in metres, NaN for invalid points), `.gsf` (f32 in
    /// metres), or `.exr`/`.npy` as [`Heightfield::save`] writes them (NaN
    /// for invalid points; square pixels only, origin not kept).
    pub fn save(&self, path: &Path) -> Result<()> {
        let bytes = match HeightfieldFormat::from_path(path)? {
            HeightfieldFormat::X3p => super::io::x3p::encode(self, path)?,
            HeightfieldFormat::Gsf => super::io::gsf::encode(self),
            HeightfieldFormat::Png => {
                return Err(Error::invalid(format!(
                    "{}: a measurement is written as .x3p, .gsf, .exr or .npy, not PNG",
                    path.display()
                )))
            }
            _ => {
                let [dx, dy] = self.spacing;
                if dx != dy {
                    return Err(Error::invalid(format!(
                        "{}: points are {dx} x {dy} µm apart and EXR and .npy hold square \
                         texels; write .x3p or .gsf, or resample first",
                        path.display()
                    )));
                }
                let data = self.data.iter().map(|&z| z as f32).collect();
                return super::io::save_raster(path, self.width, self.height, dx, data);
            }
        };
        crate::atomic::write_atomic(path, &bytes)
    }
}

impl Heightfield {
    /// Reads a heightfield as [`Heightfield::load`] does, first filling any
    /// invalid points by [`Measurement::fill`]; also returns how many it
    /// filled.
    pub fn load_filled(
        path: &Path,
        texel: Option<f64>,
        vertical_scale: f64,
    ) -> Result<(Heightfield, usize)> {
        let m = Measurement::load_with(path, texel, vertical_scale)?;
        let n = m.invalid_count();
        let m = m.fill().map_err(|e| Error::format(path, e.to_string()))?;
        let hf = m
            .to_heightfield()
            .map_err(|e| Error::format(path, e.to_string()))?;
        Ok((hf, n))
    }
}

/// `Ok` if a spacing (µm) is within [`super::TEXEL_RANGE`].
fn check_spacing(s: f64) -> Result<()> {
    super::check_texel("point spacing", s)
}

/// An error unless a grid declared by a file is within the size limit.
pub(super) fn check_declared(path: &Path, width: usize, height: usize) -> Result<()> {
    if width == 0 || height == 0 {
        return Err(Error::format(
            path,
            format!("declares {width} x {height} points; expected at least 1 x 1"),
        ));
    }
    check_size(path, width, height)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid() -> Measurement {
        let data = (0..12).map(f64::from).collect();
        Measurement::new(4, 3, [0.5, 0.25], data).unwrap()
    }

    #[test]
    fn crop_keeps_spacing_and_moves_origin() {
        let m = grid().with_origin([10.0, 20.0]);
        let c = m.crop(1, 1, 2, 2).unwrap();
        assert_eq!(c.data(), &[5.0, 6.0, 9.0, 10.0]);
        assert_eq!(c.origin(), [10.5, 20.25]);
        assert_eq!(c.spacing(), [0.5, 0.25]);
        assert!(m.crop(3, 0, 2, 1).is_err());
        assert!(m.crop(0, 0, 0, 1).is_err());
        assert!(m.crop(usize::MAX, 0, 2, 1).is_err());
    }

    #[test]
    fn heightfield_needs_valid_points_and_square_texels() {
        let e = grid().to_heightfield().unwrap_err().to_string();
        assert!(e.contains("0.5 x 0.25") && e.contains("resample"), "{e}");
        let mut data: Vec<f64> = (0..12).map(f64::from).collect();
        data[5] = f64::NAN;
        data[7] = f64::INFINITY;
        let m = Measurement::new(4, 3, [1.0, 1.0], data).unwrap();
        assert_eq!(m.invalid_count(), 2);
        let e = m.to_heightfield().unwrap_err().to_string();
        assert!(
            e.contains("2 of 12 points are invalid") && e.contains("fill"),
            "{e}"
        );
        let ok = grid().with_texel(2.0).unwrap().to_heightfield().unwrap();
        assert_eq!((ok.width(), ok.height(), ok.texel()), (4, 3, 2.0));
        assert_eq!(ok.at(2, 3), 11.0);
    }
}
