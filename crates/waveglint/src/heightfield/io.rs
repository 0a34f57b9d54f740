//! Reading and writing heightfield files: OpenEXR, 16-bit grey PNG and NumPy
//! `.npy` (docs/architecture.md, "Heightfield files"); X3P and GSF, the measured
//! formats, live in `x3p.rs` and `gsf.rs` and come in through [`Measurement`].

use std::fs::File;
use std::io::{BufReader, Cursor, Seek, SeekFrom};
use std::path::Path;

use super::{Heightfield, Measurement};
use crate::atomic::write_atomic;
use crate::error::{Error, Result};
use crate::image::encode_png;

/// Name of the EXR attribute (f32) holding the texel size in µm.
const TEXEL_ATTRIBUTE: &str = "waveglint.texel_um";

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
                encode_exr(path, self.width, self.height, self.texel, &self.data)?
            }
            HeightfieldFormat::Npy => encode_npy(self.width, self.height, &self.data),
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
        let (min, max) = self
            .data
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                (lo.min(f64::from(v)), hi.max(f64::from(v)))
            });
        let top = ((max - min) / vertical_scale).round();
        if top > f64::from(u16::MAX) {
            return Err(Error::invalid(format!(
                "heights span {} µm, {top} units of {vertical_scale} µm, but a 16-bit PNG \
                 holds at most 65535 units; use a vertical scale of at least {} µm",
                max - min,
                (max - min) / f64::from(u16::MAX)
            )));
        }
        let mut samples = Vec::with_capacity(self.data.len() * 2);
        for &h in &self.data {
            let v = ((f64::from(h) - min) / vertical_scale)
                .round()
                .clamp(0.0, f64::from(u16::MAX)) as u16;
            samples.extend_from_slice(&v.to_be_bytes());
        }
        let bytes = encode_png(
            path,
            self.width,
            self.height,
            png::ColorType::Grayscale,
            png::BitDepth::Sixteen,
            &samples,
        )?;
        write_atomic(path, &bytes)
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
        HeightfieldFormat::Npy => encode_npy(width, height, &data),
        _ => encode_exr(path, width, height, texel, &data)?,
    };
    write_atomic(path, &bytes)
}

/// Heights as an OpenEXR file in memory: f32, uncompressed, since ZIP saved
/// under 2% on rough heights and tripled the time to read them (a 1024²
/// surface: 7 ms against 20 ms).
fn encode_exr(
    path: &Path,
    width: usize,
    height: usize,
    texel: f64,
    data: &[f32],
) -> Result<Vec<u8>> {
    use crate::error::Error; // not exr's, from the glob below
    use exr::prelude::*;
    let pixels = SpecificChannels::build()
        .with_channel("Y")
        .with_pixel_fn(|p: Vec2<usize>| (data[p.y() * width + p.x()],));
    let mut attributes = LayerAttributes::default();
    attributes.other.insert(
        Text::from(TEXEL_ATTRIBUTE),
        AttributeValue::F32(texel as f32),
    );
    let layer = Layer::new((width, height), attributes, Encoding::UNCOMPRESSED, pixels);
    let mut out = Cursor::new(Vec::new());
    Image::from_layer(layer)
        .write()
        .to_buffered(&mut out)
        .map_err(|e| Error::format(path, format!("cannot encode OpenEXR: {e}")))?;
    Ok(out.into_inner())
}

/// Heights as a version 1.0 `.npy` file of f32, shape (rows, cols).
fn encode_npy(width: usize, height: usize, data: &[f32]) -> Vec<u8> {
    let dict =
        format!("{{'descr': '<f4', 'fortran_order': False, 'shape': ({height}, {width}), }}");
    // NumPy pads the header with spaces and a newline so that the data
    // starts at a multiple of 64 bytes.
    let unpadded = 10 + dict.len() + 1;
    let header_len = unpadded.div_ceil(64) * 64 - 10;
    let mut bytes = Vec::with_capacity(10 + header_len + 4 * data.len());
    bytes.extend_from_slice(b"\x93NUMPY\x01\x00");
    bytes.extend_from_slice(&(header_len as u16).to_le_bytes());
    bytes.extend_from_slice(dict.as_bytes());
    bytes.resize(10 + header_len - 1, b' ');
    bytes.push(b'\n');
    for h in data {
        bytes.extend_from_slice(&h.to_le_bytes());
    }
    bytes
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
        HeightfieldFormat::Exr => read_exr(path)?,
        HeightfieldFormat::Png => read_png(path)?,
        _ => read_npy(path)?,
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

fn open(path: &Path) -> Result<BufReader<File>> {
    File::open(path)
        .map(BufReader::new)
        .map_err(|e| Error::io(path, e))
}

/// Reads one channel of the first layer of an EXR: the only channel, or R.
fn read_exr(path: &Path) -> Result<Raster> {
    use crate::error::Error; // not exr's, from the glob below
    use exr::meta::attribute::{AttributeValue, SampleType, Text};
    use exr::prelude::*;

    let bad = |what: String| Error::format(path, what);
    let unreadable = |e: exr::error::Error| {
        bad(format!(
            "not a readable OpenEXR file ({e}); expected a single-channel or RGB(A) image"
        ))
    };

    // Choose the channel from the header alone, then read only that one.
    let mut reader = open(path)?;
    let meta = exr::meta::MetaData::read_from_buffered(&mut reader, false).map_err(unreadable)?;
    let header = meta
        .headers
        .first()
        .ok_or_else(|| bad("OpenEXR file has no layers".into()))?;
    if header.deep {
        return Err(bad(
            "holds deep data; expected a flat single-channel or RGB(A) image".into(),
        ));
    }
    let channels = &header.channels.list;
    let channel = match channels.iter().find(|c| c.name.eq("R")) {
        _ if channels.len() == 1 => &channels[0],
        Some(r) => r,
        None => {
            let names: Vec<String> = channels.iter().map(|c| c.name.to_string()).collect();
            return Err(bad(format!(
                "has channels {}; expected a single channel or an R channel",
                names.join(", ")
            )));
        }
    };
    if channel.sample_type == SampleType::U32 {
        return Err(bad(format!(
            "channel '{}' holds 32-bit integers; expected half or float heights",
            channel.name
        )));
    }
    let (width, height) = (header.layer_size.width(), header.layer_size.height());
    check_size(path, width, height)?;

    let attribute = header
        .own_attributes
        .other
        .get(&Text::from(TEXEL_ATTRIBUTE))
        .or_else(|| {
            header
                .shared_attributes
                .other
                .get(&Text::from(TEXEL_ATTRIBUTE))
        });
    let texel = match attribute {
        None => None,
        // Via the shortest decimal, so that 0.1 written as f32 reads as 0.1.
        Some(&AttributeValue::F32(v)) => Some(v.to_string().parse::<f64>().unwrap_or(f64::NAN)),
        Some(&AttributeValue::F64(v)) => Some(v),
        Some(_) => {
            return Err(bad(format!(
                "attribute {TEXEL_ATTRIBUTE} is not a float; expected the texel size in µm"
            )))
        }
    };
    if let Some(t) = texel {
        if !(t.is_finite() && t > 0.0) {
            return Err(bad(format!(
                "attribute {TEXEL_ATTRIBUTE} is {t}; expected a positive texel size in µm"
            )));
        }
    }

    reader
        .seek(SeekFrom::Start(0))
        .map_err(|e| Error::io(path, e))?;
    let name = channel.name.clone();
    let image = read()
        .no_deep_data()
        .largest_resolution_level()
        .specific_channels()
        .required(name)
        .collect_pixels(
            |size: Vec2<usize>, _| (size.width(), vec![0.0f32; size.area()]),
            |(w, data): &mut (usize, Vec<f32>), p: Vec2<usize>, (v,): (f32,)| {
                data[p.y() * *w + p.x()] = v;
            },
        )
        .first_valid_layer()
        .all_attributes()
        .from_buffered(reader)
        .map_err(unreadable)?;
    let layer = image.layer_data;
    let (w, data) = layer.channel_data.pixels;
    Ok(Raster {
        width: w,
        height: layer.size.height(),
        data,
        texel,
    })
}

/// Reads an 8- or 16-bit greyscale PNG as sample values.
fn read_png(path: &Path) -> Result<Raster> {
    let bad = |what: String| Error::format(path, what);
    let unreadable = |e: png::DecodingError| {
        bad(format!(
            "not a readable PNG ({e}); expected 16-bit greyscale"
        ))
    };

    let mut reader = png::Decoder::new(open(path)?)
        .read_info()
        .map_err(unreadable)?;
    let info = reader.info();
    let (color, depth) = (info.color_type, info.bit_depth);
    let (width, height) = (info.width as usize, info.height as usize);
    if color != png::ColorType::Grayscale
        || !matches!(depth, png::BitDepth::Eight | png::BitDepth::Sixteen)
    {
        return Err(bad(format!(
            "is {} PNG; expected a 16-bit (or 8-bit) greyscale one",
            describe_png(color, depth)
        )));
    }
    check_size(path, width, height)?;
    let len = reader
        .output_buffer_size()
        .ok_or_else(|| bad("PNG too large".into()))?;
    let mut buf = vec![0u8; len];
    reader.next_frame(&mut buf).map_err(unreadable)?;
    // Read on to IEND so that a truncated file is an error.
    reader.finish().map_err(unreadable)?;
    let data: Vec<f32> = match depth {
        png::BitDepth::Sixteen => buf
            .chunks_exact(2)
            .map(|b| f32::from(u16::from_be_bytes([b[0], b[1]])))
            .collect(),
        _ => buf.iter().map(|&b| f32::from(b)).collect(),
    };
    if data.len() != width * height {
        return Err(bad(format!(
            "decoded {} samples for {width} x {height} pixels",
            data.len()
        )));
    }
    Ok(Raster {
        width,
        height,
        data,
        texel: None,
    })
}

/// Reads a 2-D C-order little-endian f32 or f64 `.npy` array.
fn read_npy(path: &Path) -> Result<Raster> {
    let bad = |what: String| Error::format(path, what);
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    if bytes.len() < 10 || &bytes[..6] != b"\x93NUMPY" {
        return Err(bad(
            "not a .npy file (no \\x93NUMPY magic at the start)".into()
        ));
    }
    let (major, minor) = (bytes[6], bytes[7]);
    let (header_len, start) = match major {
        1 => (
            usize::from(u16::from_le_bytes([bytes[8], bytes[9]])),
            10usize,
        ),
        2 | 3 if bytes.len() >= 12 => (
            u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]) as usize,
            12,
        ),
        _ => {
            return Err(bad(format!(
                "is .npy version {major}.{minor}; expected version 1, 2 or 3"
            )))
        }
    };
    let end = start
        .checked_add(header_len)
        .filter(|&e| e <= bytes.len())
        .ok_or_else(|| bad("truncated .npy header".into()))?;
    let text = std::str::from_utf8(&bytes[start..end])
        .map_err(|_| bad(".npy header is not text".into()))?;
    let header = parse_npy_header(text).map_err(|e| bad(format!("bad .npy header: {e}")))?;

    let item = match header.descr.as_str() {
        "<f4" => 4,
        "<f8" => 8,
        d => {
            return Err(bad(format!(
                "holds dtype '{d}'; expected little-endian float32 or float64 ('<f4' or '<f8')"
            )))
        }
    };
    if header.fortran_order {
        return Err(bad(
            "is in Fortran order; expected C order (save a C-contiguous array)".into(),
        ));
    }
    let [rows, cols] = header.shape[..] else {
        return Err(bad(format!(
            "holds an array of shape {:?}; expected 2-D (rows, cols)",
            header.shape
        )));
    };
    check_size(path, cols, rows)?;
    let payload = &bytes[end..];
    let needed = rows * cols * item;
    if payload.len() != needed {
        return Err(bad(format!(
            "holds {} bytes of data; shape ({rows}, {cols}) of '{}' needs {needed}",
            payload.len(),
            header.descr
        )));
    }
    let data: Vec<f32> = if item == 4 {
        payload
            .chunks_exact(4)
            .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
            .collect()
    } else {
        payload
            .chunks_exact(8)
            .map(|b| {
                let a = [b[0], b[1], b[2], b[3], b[4], b[5], b[6], b[7]];
                f64::from_le_bytes(a) as f32
            })
            .collect()
    };
    Ok(Raster {
        width: cols,
        height: rows,
        data,
        texel: None,
    })
}

/// The three entries of a `.npy` header dictionary.
#[derive(Debug, PartialEq)]
struct NpyHeader {
    descr: String,
    fortran_order: bool,
    shape: Vec<usize>,
}

/// Parses the Python dict literal of a `.npy` header, e.g.
/// `{'descr': '<f4', 'fortran_order': False, 'shape': (3, 4), }`.
fn parse_npy_header(text: &str) -> Result<NpyHeader, String> {
    let mut p = Parser {
        s: text.trim().as_bytes(),
        i: 0,
    };
    let (mut descr, mut fortran_order, mut shape) = (None, None, None);
    p.expect(b'{')?;
    loop {
        p.skip_ws();
        if p.eat(b'}') {
            break;
        }
        let key = p.string()?;
        p.skip_ws();
        p.expect(b':')?;
        p.skip_ws();
        match key.as_str() {
            "descr" => descr = Some(p.string()?),
            "fortran_order" => fortran_order = Some(p.boolean()?),
            "shape" => shape = Some(p.tuple()?),
            other => return Err(format!("unexpected key '{other}'")),
        }
        p.skip_ws();
        if !p.eat(b',') {
            p.skip_ws();
            p.expect(b'}')?;
            break;
        }
    }
    Ok(NpyHeader {
        descr: descr.ok_or("no 'descr'")?,
        fortran_order: fortran_order.ok_or("no 'fortran_order'")?,
        shape: shape.ok_or("no 'shape'")?,
    })
}

/// A cursor over the bytes of a `.npy` header.
struct Parser<'a> {
    s: &'a [u8],
    i: usize,
}

impl Parser<'_> {
    fn peek(&self) -> Option<u8> {
        self.s.get(self.i).copied()
    }
    fn skip_ws(&mut self) {
        while self.peek().is_some_and(|b| b.is_ascii_whitespace()) {
            self.i += 1;
        }
    }
    fn eat(&mut self, b: u8) -> bool {
        let hit = self.peek() == Some(b);
        if hit {
            self.i += 1;
        }
        hit
    }
    fn expect(&mut self, b: u8) -> Result<(), String> {
        if self.eat(b) {
            Ok(())
        } else {
            Err(format!("expected '{}' at byte {}", b as char, self.i))
        }
    }
    /// A quoted string, '…' or "…", without escapes.
    fn string(&mut self) -> Result<String, String> {
        let quote = match self.peek() {
            Some(q @ (b'\'' | b'"')) => q,
            _ => return Err(format!("expected a quoted string at byte {}", self.i)),
        };
        self.i += 1;
        let start = self.i;
        while self.peek().is_some_and(|b| b != quote) {
            self.i += 1;
        }
        let s = String::from_utf8_lossy(&self.s[start..self.i]).into_owned();
        self.expect(quote)?;
        Ok(s)
    }
    fn boolean(&mut self) -> Result<bool, String> {
        for (word, value) in [(&b"True"[..], true), (&b"False"[..], false)] {
            if self.s[self.i..].starts_with(word) {
                self.i += word.len();
                return Ok(value);
            }
        }
        Err(format!("expected True or False at byte {}", self.i))
    }
    /// A tuple of non-negative integers such as `(3, 4)`, `(5,)` or `()`.
    fn tuple(&mut self) -> Result<Vec<usize>, String> {
        self.expect(b'(')?;
        let mut items = Vec::new();
        loop {
            self.skip_ws();
            if self.eat(b')') {
                return Ok(items);
            }
            let start = self.i;
            while self.peek().is_some_and(|b| b.is_ascii_digit()) {
                self.i += 1;
            }
            let digits = std::str::from_utf8(&self.s[start..self.i]).unwrap_or("");
            let n = digits
                .parse::<usize>()
                .map_err(|_| format!("expected a dimension at byte {start}"))?;
            items.push(n);
            self.eat(b'L'); // Python 2 long integers
            self.skip_ws();
            if !self.eat(b',') {
                self.skip_ws();
                self.expect(b')')?;
                return Ok(items);
            }
        }
    }
}

/// A PNG's pixel format as a message names it: "an 8-bit RGB".
fn describe_png(color: png::ColorType, depth: png::BitDepth) -> String {
    let bits = match depth {
        png::BitDepth::One => 1,
        png::BitDepth::Two => 2,
        png::BitDepth::Four => 4,
        png::BitDepth::Eight => 8,
        png::BitDepth::Sixteen => 16,
    };
    let kind = match color {
        png::ColorType::Grayscale => "greyscale",
        png::ColorType::Rgb => "RGB",
        png::ColorType::Indexed => "palette",
        png::ColorType::GrayscaleAlpha => "greyscale-with-alpha",
        png::ColorType::Rgba => "RGBA",
    };
    let article = if bits == 8 { "an" } else { "a" };
    format!("{article} {bits}-bit {kind}")
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    /// A 37 x 23 field with features along both axes and negative heights.
    fn sample() -> Heightfield {
        Heightfield::from_fn(37, 23, 0.5, |x, y| {
            0.3 * (x * 0.7).sin() - 0.2 * (y * 1.1).cos() + 0.01 * x
        })
        .unwrap()
    }

    fn tmp(dir: &tempfile::TempDir, name: &str) -> PathBuf {
        dir.path().join(name)
    }

    /// A `.npy` file written by hand: version 1.0, the given descr and shape.
    fn npy_bytes(descr: &str, shape: &str, payload: &[u8]) -> Vec<u8> {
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

    fn write_exr_channels(
        path: &Path,
        channels: Vec<exr::prelude::AnyChannel<exr::prelude::FlatSamples>>,
        size: (usize, usize),
    ) {
        use exr::prelude::*;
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
    fn exr_float_round_trip_keeps_heights_and_texel() {
        let dir = tempfile::tempdir().unwrap();
        let path = tmp(&dir, "h.exr");
        let hf = sample().with_texel(0.1).unwrap();
        hf.save(&path).unwrap();
        let back = Heightfield::load(&path, None, 1.0).unwrap();
        assert_eq!(back, hf, "texel {}", back.texel());
        assert_eq!(back.texel(), 0.1);
        // An explicit texel wins over the attribute; the scale multiplies.
        let scaled = Heightfield::load(&path, Some(2.0), 3.0).unwrap();
        assert_eq!(scaled.texel(), 2.0);
        assert!((scaled.at(4, 5) - 3.0 * hf.at(4, 5)).abs() < 1e-6);
    }

    #[test]
    fn exr_half_channel_of_any_name_is_read() {
        use exr::prelude::*;
        let dir = tempfile::tempdir().unwrap();
        let path = tmp(&dir, "half.exr");
        let hf = sample();
        let halves: Vec<f16> = hf.data().iter().map(|&v| f16::from_f32(v)).collect();
        write_exr_channels(
            &path,
            vec![AnyChannel::new("height", FlatSamples::F16(halves.clone()))],
            (37, 23),
        );
        let back = Heightfield::load(&path, None, 1.0).unwrap();
        assert_eq!((back.width(), back.height(), back.texel()), (37, 23, 1.0));
        for (b, h) in back.data().iter().zip(&halves) {
            assert_eq!(*b, h.to_f32());
        }
    }

    #[test]
    fn exr_rgba_reads_the_red_channel() {
        let dir = tempfile::tempdir().unwrap();
        let path = tmp(&dir, "rgba.exr");
        let hf = sample();
        exr::prelude::write_rgba_file(&path, 37, 23, |x, y| {
            (hf.at(y as isize, x as isize), 7.0f32, -7.0f32, 1.0f32)
        })
        .unwrap();
        let back = Heightfield::load(&path, Some(0.5), 1.0).unwrap();
        assert_eq!(back, hf);
    }

    #[test]
    fn exr_with_two_unnamed_channels_is_rejected() {
        use exr::prelude::*;
        let dir = tempfile::tempdir().unwrap();
        let path = tmp(&dir, "two.exr");
        let v = vec![0.0f32; 6];
        write_exr_channels(
            &path,
            vec![
                AnyChannel::new("U", FlatSamples::F32(v.clone())),
                AnyChannel::new("V", FlatSamples::F32(v)),
            ],
            (3, 2),
        );
        let e = Heightfield::load(&path, None, 1.0).unwrap_err();
        assert!(matches!(e, crate::Error::Format { .. }), "{e}");
        assert!(e.to_string().contains("U, V"), "{e}");
    }

    #[test]
    fn png16_round_trip_within_quantisation() {
        let dir = tempfile::tempdir().unwrap();
        let path = tmp(&dir, "h.png");
        let hf = sample();
        let scale = 1e-4;
        hf.save_png16(&path, scale).unwrap();
        let back = Heightfield::load(&path, Some(0.5), scale).unwrap();
        assert_eq!((back.width(), back.height()), (37, 23));
        let min = hf.data().iter().copied().fold(f32::INFINITY, f32::min);
        for (b, h) in back.data().iter().zip(hf.data()) {
            let err = (f64::from(*b) - (f64::from(*h) - f64::from(min))).abs();
            assert!(err <= 0.5 * scale + 1e-6, "{b} vs {h} - {min}");
        }
        // A range that needs more than 65535 units is refused.
        assert!(matches!(
            hf.save_png16(&path, 1e-6),
            Err(crate::Error::Invalid(_))
        ));
        // save() refuses PNG and points to save_png16.
        let e = hf.save(&path).unwrap_err().to_string();
        assert!(e.contains("save_png16"), "{e}");
    }

    #[test]
    fn png8_grey_is_read_and_rgb_refused() {
        let dir = tempfile::tempdir().unwrap();
        let grey = tmp(&dir, "g.png");
        let bytes = encode_png(
            &grey,
            3,
            2,
            png::ColorType::Grayscale,
            png::BitDepth::Eight,
            &[0, 1, 2, 3, 4, 255],
        )
        .unwrap();
        std::fs::write(&grey, bytes).unwrap();
        let hf = Heightfield::load(&grey, None, 0.5).unwrap();
        assert_eq!(hf.data(), &[0.0, 0.5, 1.0, 1.5, 2.0, 127.5]);

        let rgb = tmp(&dir, "c.png");
        let bytes = encode_png(
            &rgb,
            2,
            1,
            png::ColorType::Rgb,
            png::BitDepth::Eight,
            &[0; 6],
        )
        .unwrap();
        std::fs::write(&rgb, bytes).unwrap();
        let e = Heightfield::load(&rgb, None, 1.0).unwrap_err();
        assert!(matches!(e, crate::Error::Format { .. }), "{e}");
        assert!(e.to_string().contains("greyscale"), "{e}");
    }

    #[test]
    fn npy_f32_round_trip() {
        let dir = tempfile::tempdir().unwrap();
        let path = tmp(&dir, "h.npy");
        let hf = sample();
        hf.save(&path).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        assert_eq!(
            (10 + usize::from(u16::from_le_bytes([bytes[8], bytes[9]]))) % 64,
            0
        );
        let back = Heightfield::load(&path, Some(0.5), 1.0).unwrap();
        assert_eq!(back, hf);
    }

    #[test]
    fn npy_f64_written_by_hand_is_read() {
        let dir = tempfile::tempdir().unwrap();
        let path = tmp(&dir, "h64.npy");
        let values: Vec<f64> = (0..6).map(|i| f64::from(i) * 0.25 - 0.5).collect();
        let payload: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
        std::fs::write(&path, npy_bytes("<f8", "(2, 3)", &payload)).unwrap();
        let hf = Heightfield::load(&path, None, 2.0).unwrap();
        assert_eq!((hf.width(), hf.height()), (3, 2));
        assert_eq!(hf.data(), &[-1.0, -0.5, 0.0, 0.5, 1.0, 1.5]);
    }

    #[test]
    fn npy_header_parser_accepts_numpy_variants() {
        let h = parse_npy_header(
            "{\"descr\": \"<f8\", \"fortran_order\": False, \"shape\": (5L, 7L)}  \n",
        )
        .unwrap();
        assert_eq!(
            h,
            NpyHeader {
                descr: "<f8".into(),
                fortran_order: false,
                shape: vec![5, 7]
            }
        );
        let h = parse_npy_header("{'descr':'<f4','fortran_order':True,'shape':(4,),}").unwrap();
        assert_eq!(h.shape, vec![4]);
        assert!(h.fortran_order);
        assert!(parse_npy_header("{'descr': '<f4', 'shape': (2, 2)}").is_err());
        assert!(
            parse_npy_header("{'descr': '<f4', 'fortran_order': False, 'shape': (2, x)}").is_err()
        );
    }

    #[test]
    fn npy_wrong_dtype_shape_or_length_is_a_format_error() {
        let dir = tempfile::tempdir().unwrap();
        let path = tmp(&dir, "bad.npy");
        let cases = [
            npy_bytes("<i4", "(2, 2)", &[0; 16]),
            npy_bytes(">f4", "(2, 2)", &[0; 16]),
            npy_bytes("<f4", "(2, 2, 1)", &[0; 16]),
            npy_bytes("<f4", "(4,)", &[0; 16]),
            npy_bytes("<f4", "(2, 3)", &[0; 16]),
            npy_bytes("<f4", "(99999999999, 99999999999)", &[0; 16]),
            npy_bytes("<f4", "(0, 2)", &[]),
            b"\x93NUMPY\x01\x00\xff\xff{".to_vec(),
            b"\x93NUMPY\x09\x00\x10\x00".to_vec(),
            b"PK\x03\x04 not numpy".to_vec(),
        ];
        for (i, bytes) in cases.iter().enumerate() {
            std::fs::write(&path, bytes).unwrap();
            let e = Heightfield::load(&path, None, 1.0).unwrap_err();
            assert!(matches!(e, crate::Error::Format { .. }), "case {i}: {e}");
            assert!(e.to_string().contains("bad.npy"), "case {i}: {e}");
        }
    }

    #[test]
    fn nan_in_a_file_is_an_invalid_point() {
        use exr::prelude::*;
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
