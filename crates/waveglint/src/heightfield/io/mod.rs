//! Reading and writing heightfield files (docs/architecture.md, "Heightfield
//! files"): the format by the extension, one file a format. OpenEXR
//! (`exr.rs`), greyscale PNG (`png.rs`) and NumPy `.npy` (`npy.rs`) hold a
//! raster of heights; X3P (`x3p.rs`) and GSF (`gsf.rs`), the measured
//! formats, their spacing and invalid points too, and come in through
//! [`Measurement`].

mod exr;
pub(super) mod gsf;
mod npy;
mod png;
pub(super) mod x3p;

use std::fs::File;
use std::io::BufReader;
use std::path::Path;

use super::{Heightfield, Measurement};
use crate::atomic::write_atomic;
use crate::error::{Error, Result};

/// Largest grid a file may declare (16384² texels, 1 GiB of f32 heights):
/// checked before allocating from header values.
pub(super) const MAX_TEXELS: usize = 1 << 28;

/// The file formats a heightfield can be read from and written to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HeightfieldFormat {
    /// OpenEXR: one half or float channel (or the R of RGB(A)), heights in µm.
    Exr,
    /// 8- or 16-bit greyscale PNG: height = sample value × vertical scale.
    Png,
    /// NumPy `.npy`: a 2-D little-endian f32 or f64 array (rows, cols) in µm.
    Npy,
    /// ISO 25178-72 X3P: a zip of `main.xml` and binary heights in metres.
    X3p,
    /// Gwyddion Simple Field: a text header and f32 heights.
    Gsf,
}

impl HeightfieldFormat {
    /// The format named by the extension of `path`, compared without regard
    /// to case: `.exr`, `.png`, `.npy`, `.x3p` or `.gsf`.
    pub fn from_path(path: &Path) -> Result<Self> {
        let ext = path
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase());
        match ext.as_deref() {
            Some("exr") => Ok(Self::Exr),
            Some("png") => Ok(Self::Png),
            Some("npy") => Ok(Self::Npy),
            Some("x3p") => Ok(Self::X3p),
            Some("gsf") => Ok(Self::Gsf),
            Some(other) => Err(Error::invalid(format!(
                "{}: unknown heightfield extension '.{other}'; expected .exr, .png, .npy, \
                 .x3p or .gsf",
                path.display()
            ))),
            None => Err(Error::invalid(format!(
                "{}: no file extension; expected .exr, .png, .npy, .x3p or .gsf",
                path.display()
            ))),
        }
    }
}

/// Heights as read from a file, before scaling and validation.
struct Raster {
    width: usize,
    height: usize,
    data: Vec<f32>,
    /// Texel size stored in the file, if any.
    texel: Option<f64>,
}

impl Heightfield {
    /// Reads a heightfield from `path`, its format chosen by the extension.
    ///
    /// - EXR: the only channel whatever its name, or the R channel of an
    ///   RGB(A) image; half or float samples; heights in µm.
    /// - PNG: 8- or 16-bit greyscale; height = sample value (0..=65535).
    /// - NPY: a 2-D C-order little-endian f32 or f64 array of shape
    ///   (rows, cols), heights in µm.
    /// - X3P and GSF: heights and spacing in the file's units, converted to
    ///   µm (see [`Measurement::load`]).
    ///
    /// Every height is multiplied by `vertical_scale`. The texel size is
    /// `texel` if given, else the file's own (the EXR attribute
    /// `waveglint.texel_um` as [`Heightfield::save`] writes it, the X3P or
    /// GSF spacing), else 1 µm. Fails with an I/O or format error naming the
    /// file on anything unreadable or malformed, on invalid points (NaN or
    /// masked out: see [`Heightfield::load_filled`]) and on rectangular
    /// pixels (see [`Measurement::resample`]).
    pub fn load(path: &Path, texel: Option<f64>, vertical_scale: f64) -> Result<Heightfield> {
        Measurement::load_with(path, texel, vertical_scale)?
            .to_heightfield()
            .map_err(|e| Error::format(path, e.to_string()))
    }

    /// Writes the heightfield to `path` by its extension: `.exr` (one f32
    /// channel "Y" in µm plus the texel size as the attribute
    /// `waveglint.texel_um`), `.npy` (f32, shape (rows, cols), µm), `.x3p`
    /// or `.gsf` (as [`Measurement::save`]). For PNG use
    /// [`Heightfield::save_png16`], which needs a vertical scale. The file
    /// is written atomically.
    pub fn save(&self, path: &Path) -> Result<()> {
        let bytes = match HeightfieldFormat::from_path(path)? {
            HeightfieldFormat::Exr => {
                exr::encode(path, self.width, self.height, self.texel, &self.data)?
            }
            HeightfieldFormat::Npy => npy::encode(self.width, self.height, &self.data),
            HeightfieldFormat::X3p | HeightfieldFormat::Gsf => {
                return Measurement::from_heightfield(self).save(path)
            }
            HeightfieldFormat::Png => {
                return Err(Error::invalid(format!(
                    "{}: a PNG needs a vertical scale; use save_png16, or save as .exr, .npy, \
                     .x3p or .gsf",
                    path.display()
                )))
            }
        };
        write_atomic(path, &bytes)
    }

    /// Writes the heightfield as a 16-bit greyscale PNG with sample value
    /// `round((h − min) / vertical_scale)`: loading it with the same
    /// `vertical_scale` gives back the heights to within half a unit, less
    /// the offset `min`. Fails if the range of heights spans more than 65535
    /// units. The file is written atomically.
    pub fn save_png16(&self, path: &Path, vertical_scale: f64) -> Result<()> {
        check_positive("vertical scale", vertical_scale)?;
        write_atomic(path, &png::encode16(path, self, vertical_scale)?)
    }
}

/// Writes f32 heights (NaN allowed) as `.exr` or `.npy`, atomically: the
/// measured path's way to these formats.
pub(super) fn save_raster(
    path: &Path,
    width: usize,
    height: usize,
    texel: f64,
    data: Vec<f32>,
) -> Result<()> {
    let bytes = match HeightfieldFormat::from_path(path)? {
        HeightfieldFormat::Npy => npy::encode(width, height, &data),
        _ => exr::encode(path, width, height, texel, &data)?,
    };
    write_atomic(path, &bytes)
}

/// `Ok` if `value` is finite and positive, else an error naming `what`.
fn check_positive(what: &str, value: f64) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(format!(
            "{what} {value} µm is not a positive number"
        )))
    }
}

/// Reads an EXR, PNG or `.npy` file as a measurement: square texels of the
/// EXR's `waveglint.texel_um`, else 1 µm; non-finite heights invalid.
pub(super) fn read_raster(path: &Path) -> Result<Measurement> {
    let raster = match HeightfieldFormat::from_path(path)? {
        HeightfieldFormat::Exr => exr::read(path)?,
        HeightfieldFormat::Png => png::read(path)?,
        _ => npy::read(path)?,
    };
    let data = raster.data.into_iter().map(f64::from).collect();
    let texel = raster.texel.unwrap_or(1.0);
    Measurement::new(raster.width, raster.height, [texel; 2], data)
        .map_err(|e| Error::format(path, e.to_string()))
}

/// An error unless a `width`×`height` grid is within [`MAX_TEXELS`].
pub(super) fn check_size(path: &Path, width: usize, height: usize) -> Result<()> {
    match width.checked_mul(height) {
        Some(n) if n <= MAX_TEXELS => Ok(()),
        _ => Err(Error::format(
            path,
            format!("declares {width} x {height} texels; at most {MAX_TEXELS} are supported"),
        )),
    }
}

/// The bytes of `path`, refusing a file of more than `max` bytes before
/// reading it (and a stream, which has no length, once it passes `max`):
/// a file padded past what its header can declare is not read into memory.
fn read_at_most(path: &Path, max: u64) -> Result<Vec<u8>> {
    use std::io::Read;
    let file = File::open(path).map_err(|e| Error::io(path, e))?;
    let len = file.metadata().map_err(|e| Error::io(path, e))?.len();
    let too_large = |len: u64| {
        Error::format(
            path,
            format!(
                "is {len} bytes or more, larger than any map of {MAX_TEXELS} texels in this format"
            ),
        )
    };
    if len > max {
        return Err(too_large(len));
    }
    let mut bytes = Vec::new();
    file.take(max + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| Error::io(path, e))?;
    if bytes.len() as u64 > max {
        return Err(too_large(bytes.len() as u64));
    }
    Ok(bytes)
}

/// `path` opened for buffered reading, or an I/O error naming it.
fn open(path: &Path) -> Result<BufReader<File>> {
    File::open(path)
        .map(BufReader::new)
        .map_err(|e| Error::io(path, e))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    /// A 37 x 23 field with features along both axes and negative heights.
    pub(super) fn sample() -> Heightfield {
        Heightfield::from_fn(37, 23, 0.5, |x, y| {
            0.3 * (x * 0.7).sin() - 0.2 * (y * 1.1).cos() + 0.01 * x
        })
        .unwrap()
    }

    pub(super) fn tmp(dir: &tempfile::TempDir, name: &str) -> PathBuf {
        dir.path().join(name)
    }

    /// A `.npy` file written by hand: version 1.0, the given descr and shape.
    pub(super) fn npy_bytes(descr: &str, shape: &str, payload: &[u8]) -> Vec<u8> {
        let dict = format!("{{'descr': '{descr}', 'fortran_order': False, 'shape': {shape}, }}");
        let mut header = dict.into_bytes();
        while (10 + header.len() + 1) % 64 != 0 {
            header.push(b' ');
        }
        header.push(b'\n');
        let mut bytes = b"\x93NUMPY\x01\x00".to_vec();
        bytes.extend_from_slice(&(header.len() as u16).to_le_bytes());
        bytes.extend_from_slice(&header);
        bytes.extend_from_slice(payload);
        bytes
    }

    /// An EXR of the given channels, written by the exr crate.
    pub(super) fn write_exr_channels(
        path: &Path,
        channels: Vec<::exr::prelude::AnyChannel<::exr::prelude::FlatSamples>>,
        size: (usize, usize),
    ) {
        use ::exr::prelude::*;
        let layer = Layer::new(
            size,
            LayerAttributes::default(),
            Encoding::FAST_LOSSLESS,
            AnyChannels::sort(SmallVec::from_vec(channels)),
        );
        Image::from_layer(layer).write().to_file(path).unwrap();
    }

    #[test]
    fn format_from_extension_ignores_case_and_rejects_unknown() {
        let f = |p: &str| HeightfieldFormat::from_path(Path::new(p));
        assert_eq!(f("a/b.EXR").unwrap(), HeightfieldFormat::Exr);
        assert_eq!(f("b.Png").unwrap(), HeightfieldFormat::Png);
        assert_eq!(f("c.npy").unwrap(), HeightfieldFormat::Npy);
        let e = f("d.tif").unwrap_err().to_string();
        assert!(e.contains(".tif") && e.contains(".exr"), "{e}");
        assert!(matches!(f("noext"), Err(crate::Error::Invalid(_))));
    }

    #[test]
    fn nan_in_a_file_is_an_invalid_point() {
        use ::exr::prelude::*;
        let dir = tempfile::tempdir().unwrap();
        let npy = tmp(&dir, "nan.npy");
        let payload: Vec<u8> = [0.0f32, f32::NAN, 1.0, 2.0]
            .iter()
            .flat_map(|v| v.to_le_bytes())
            .collect();
        std::fs::write(&npy, npy_bytes("<f4", "(2, 2)", &payload)).unwrap();
        let e = Heightfield::load(&npy, None, 1.0).unwrap_err().to_string();
        assert!(
            e.contains("nan.npy") && e.contains("1 of 4 points are invalid"),
            "{e}"
        );
        // Filled on request: the Laplace fill gives the mean of its two
        // neighbours in the 2 x 2 grid, 0 and 2.
        let (hf, n) = Heightfield::load_filled(&npy, None, 1.0).unwrap();
        assert_eq!(n, 1);
        assert!((hf.at(0, 1) - 1.0).abs() < 1e-6, "{}", hf.at(0, 1));

        let exr_path = tmp(&dir, "nan.exr");
        write_exr_channels(
            &exr_path,
            vec![AnyChannel::new(
                "Y",
                FlatSamples::F32(vec![0.0, f32::INFINITY]),
            )],
            (2, 1),
        );
        let e = Heightfield::load(&exr_path, None, 1.0).unwrap_err();
        assert!(matches!(e, crate::Error::Format { .. }), "{e}");
    }

    #[test]
    fn missing_file_is_an_io_error() {
        let dir = tempfile::tempdir().unwrap();
        for name in ["none.exr", "none.png", "none.npy"] {
            let e = Heightfield::load(&tmp(&dir, name), None, 1.0).unwrap_err();
            assert!(matches!(e, crate::Error::Io { .. }), "{name}: {e}");
            assert!(e.to_string().contains(name), "{e}");
        }
    }

    #[test]
    fn truncated_and_corrupt_files_give_errors_not_panics() {
        let dir = tempfile::tempdir().unwrap();
        let hf = sample();
        for name in ["t.exr", "t.png", "t.npy"] {
            let path = tmp(&dir, name);
            if name.ends_with("png") {
                hf.save_png16(&path, 1e-4).unwrap();
            } else {
                hf.save(&path).unwrap();
            }
            let full = std::fs::read(&path).unwrap();
            for cut in [0, 1, 8, 20, full.len() / 3, full.len() / 2, full.len() - 1] {
                std::fs::write(&path, &full[..cut]).unwrap();
                let r = Heightfield::load(&path, None, 1.0);
                assert!(
                    r.is_err(),
                    "{name} cut at {cut} of {} bytes loaded",
                    full.len()
                );
            }
            // Corruption need not be detected, but it must not panic.
            for step in [7, 13, 31] {
                let mut bytes = full.clone();
                for i in (0..bytes.len()).step_by(step) {
                    bytes[i] ^= 0x5a;
                }
                std::fs::write(&path, &bytes).unwrap();
                let _ = Heightfield::load(&path, None, 1.0);
            }
        }
    }
}
