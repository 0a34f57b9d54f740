//! NumPy `.npy` heightfields: a 2-D C-order little-endian f32 or f64 array
//! of shape (rows, cols), heights in µm (docs/architecture.md, "Heightfield
//! files"). Versions 1 to 3 are read, 1.0 written, as NumPy does.

use std::path::Path;

use super::{check_size, Raster};
use crate::error::{Error, Result};

/// Heights as a version 1.0 `.npy` file of f32, shape (rows, cols).
pub(super) fn encode(width: usize, height: usize, data: &[f32]) -> Vec<u8> {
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

/// Reads a 2-D C-order little-endian f32 or f64 `.npy` array.
pub(super) fn read(path: &Path) -> Result<Raster> {
    let bad = |what: String| Error::format(path, what);
    // A header (at most 1 MiB here) and the largest grid in f64.
    let bytes = super::read_at_most(path, (1 << 20) + 8 * super::MAX_TEXELS as u64)?;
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

#[cfg(test)]
mod tests {
    use super::super::tests::{npy_bytes, sample, tmp};
    use super::*;
    use crate::Heightfield;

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

    /// A valid header padded (sparsely) to 3 GiB is refused from its
    /// length, not read into memory first.
    #[test]
    fn a_file_past_the_largest_map_is_not_read() {
        let dir = tempfile::tempdir().unwrap();
        let path = tmp(&dir, "padded.npy");
        std::fs::write(&path, npy_bytes("<f4", "(2, 3)", &[0; 24])).unwrap();
        let file = std::fs::OpenOptions::new().write(true).open(&path).unwrap();
        file.set_len(3 << 30).unwrap();
        let err = Heightfield::load(&path, None, 1.0).unwrap_err().to_string();
        assert!(
            err.contains("is 3221225472 bytes or more, larger than any map"),
            "{err}"
        );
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
}
