//! Gwyddion Simple Field (`.gsf`) files (docs/measured-surfaces.md, "GSF").
//!
//! The magic line `Gwyddion Simple Field 1.0`, header lines `name = value`
//! (XRes and YRes required; XReal, YReal, XOffset, YOffset, XYUnits, ZUnits
//! and others optional), one to four NUL bytes that bring the data to a
//! multiple of 4 bytes, then XRes × YRes little-endian f32, row by row.
//! Non-finite values are invalid points.

use std::path::Path;

use super::x3p::snap;
use crate::error::{Error, Result};
use crate::heightfield::measurement::check_declared;
use crate::heightfield::Measurement;

const MAGIC: &[u8] = b"Gwyddion Simple Field 1.0\n";
/// Largest text header read, in bytes.
const MAX_HEADER: usize = 1 << 20;

/// Reads a GSF file. Lengths are converted to µm from the units that
/// XYUnits and ZUnits name (m, mm, um or µm, nm, pm, A or Å); values
/// without a unit are taken as µm, as this library takes EXR and `.npy`
/// heights. XReal and YReal give the field's
/// width and height, so the spacing is XReal/XRes; without them the texel is
/// 1 µm, as for the other unitless formats.
pub(in crate::heightfield) fn read(path: &Path) -> Result<Measurement> {
    let bad = |what: String| Error::format(path, what);
    // The header, its padding to 4 bytes and the largest grid in f32.
    let bytes = super::read_at_most(path, (MAX_HEADER + 4 + 4 * super::MAX_TEXELS) as u64)?;
    if !bytes.starts_with(MAGIC) {
        return Err(bad(
            "not a GSF file (no 'Gwyddion Simple Field 1.0' line at the start)".into(),
        ));
    }
    let end = bytes
        .iter()
        .take(MAX_HEADER)
        .position(|&b| b == 0)
        .ok_or_else(|| bad("GSF header has no NUL terminator".into()))?;
    let header = std::str::from_utf8(&bytes[MAGIC.len()..end])
        .map_err(|e| bad(format!("GSF header is not UTF-8 ({e})")))?;
    let mut fields = Vec::new();
    for (i, line) in header.lines().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let (k, v) = line.split_once('=').ok_or_else(|| {
            bad(format!(
                "GSF header line {} '{line}' is not 'name = value'",
                i + 2
            ))
        })?;
        fields.push((k.trim(), v.trim()));
    }
    let get = |key: &str| fields.iter().find(|(k, _)| *k == key).map(|&(_, v)| v);
    let res = |key: &str| -> Result<usize> {
        let v = get(key).ok_or_else(|| bad(format!("GSF header lacks {key}")))?;
        v.parse::<usize>()
            .map_err(|_| bad(format!("GSF {key} = {v} is not a whole number")))
    };
    let number = |key: &str| -> Result<Option<f64>> {
        get(key)
            .map(|v| {
                v.parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| bad(format!("GSF {key} = {v} is not a number")))
            })
            .transpose()
    };
    let unit = |key: &str| -> Result<f64> {
        get(key).map_or(Ok(1.0), |u| {
            um_per_unit(u).ok_or_else(|| {
                bad(format!(
                    "GSF {key} = {u} is not a length unit; expected m, mm, um, nm or A"
                ))
            })
        })
    };
    let (width, height) = (res("XRes")?, res("YRes")?);
    check_declared(path, width, height)?;
    let (xy, z) = (unit("XYUnits")?, unit("ZUnits")?);

    let start = end + (4 - end % 4);
    if bytes.len() < start || bytes[end..start].iter().any(|&b| b != 0) {
        return Err(bad(format!(
            "GSF header must end in {} NUL bytes that align the data to 4 bytes",
            start - end
        )));
    }
    let need = 4 * width * height;
    let got = bytes.len() - start;
    if got != need {
        return Err(bad(format!(
            "GSF data is {got} bytes, but {width} x {height} f32 values need {need}"
        )));
    }
    let data = bytes[start..]
        .chunks_exact(4)
        .map(|b| f64::from(f32::from_le_bytes([b[0], b[1], b[2], b[3]])) * z)
        .collect();

    let spacing = |real: &str, n: usize| -> Result<f64> {
        match number(real)? {
            None => Ok(1.0),
            Some(r) if r > 0.0 => Ok(snap(r * xy / n as f64)),
            Some(r) => Err(bad(format!("GSF {real} = {r}; expected a positive size"))),
        }
    };
    let spacing = [spacing("XReal", width)?, spacing("YReal", height)?];
    let origin = [
        snap(number("XOffset")?.unwrap_or(0.0) * xy),
        snap(number("YOffset")?.unwrap_or(0.0) * xy),
    ];
    Measurement::new(width, height, spacing, data)
        .map(|m| m.with_origin(origin))
        .map_err(|e| bad(e.to_string()))
}

/// The GSF file of `m`: lengths and heights in metres (XYUnits = ZUnits =
/// m, as Gwyddion writes them), f32, NaN for invalid points.
pub(in crate::heightfield) fn encode(m: &Measurement) -> Vec<u8> {
    let [dx, dy] = m.spacing();
    let [x0, y0] = m.origin();
    let metres = |um: f64| um * 1e-6;
    let header = format!(
        "Gwyddion Simple Field 1.0\nXRes = {}\nYRes = {}\nXReal = {:e}\nYReal = {:e}\n\
         XOffset = {:e}\nYOffset = {:e}\nTitle = Height\nXYUnits = m\nZUnits = m\n",
        m.width(),
        m.height(),
        metres(m.width() as f64 * dx),
        metres(m.height() as f64 * dy),
        metres(x0),
        metres(y0),
    );
    let mut bytes = header.into_bytes();
    let pad = 4 - bytes.len() % 4;
    bytes.resize(bytes.len() + pad, 0);
    bytes.reserve(4 * m.data().len());
    for &z in m.data() {
        bytes.extend_from_slice(&(metres(z) as f32).to_le_bytes());
    }
    bytes
}

/// µm per one of `unit`: a metre with an SI prefix, or Ångström.
fn um_per_unit(unit: &str) -> Option<f64> {
    match unit {
        "m" => Some(1e6),
        "mm" => Some(1e3),
        "um" | "µm" | "μm" => Some(1.0),
        "nm" => Some(1e-3),
        "pm" => Some(1e-6),
        "A" | "Å" => Some(1e-4),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Measurement {
        let data = (0..15).map(|i| 0.01 * f64::from(i) - 0.05).collect();
        Measurement::new(5, 3, [0.5, 0.25], data)
            .unwrap()
            .with_origin([3.0, -2.0])
    }

    #[test]
    fn round_trip_keeps_spacing_origin_and_invalid_points() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.gsf");
        let mut m = sample();
        let mut data = m.data().to_vec();
        data[4] = f64::NAN;
        m = Measurement::new(5, 3, m.spacing(), data)
            .unwrap()
            .with_origin(m.origin());
        m.save(&path).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        let start = bytes.len() - 4 * 15;
        assert_eq!(start % 4, 0);
        assert_eq!(bytes[start - 1], 0);
        let back = Measurement::load(&path).unwrap();
        assert_eq!(back.spacing(), [0.5, 0.25]);
        assert_eq!(back.origin(), [3.0, -2.0]);
        assert_eq!(back.invalid_count(), 1);
        for (a, b) in back.data().iter().zip(m.data()) {
            assert!(
                a.is_nan() && b.is_nan() || (a - b).abs() <= 1e-7 * b.abs(),
                "{a} {b}"
            );
        }
    }

    /// A valid file padded (sparsely) to 3 GiB is refused from its length.
    #[test]
    fn a_file_past_the_largest_map_is_not_read() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("padded.gsf");
        sample().save(&path).unwrap();
        let file = std::fs::OpenOptions::new().write(true).open(&path).unwrap();
        file.set_len(3 << 30).unwrap();
        let err = Measurement::load(&path).unwrap_err().to_string();
        assert!(err.contains("larger than any map"), "{err}");
    }

    #[test]
    fn units_and_defaults() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("u.gsf");
        let write = |header: &str, values: &[f32]| {
            let mut b = format!("Gwyddion Simple Field 1.0\n{header}").into_bytes();
            let pad = 4 - b.len() % 4;
            b.resize(b.len() + pad, 0);
            for v in values {
                b.extend_from_slice(&v.to_le_bytes());
            }
            std::fs::write(&path, b).unwrap();
        };
        write(
            "XRes = 2\nYRes = 1\nXReal = 4\nYReal = 1\nXYUnits = nm\nZUnits = A\n",
            &[10.0, -20.0],
        );
        let m = Measurement::load(&path).unwrap();
        assert_eq!(m.spacing(), [0.002, 0.001]);
        assert_eq!(m.data(), &[10.0 * 1e-4, -20.0 * 1e-4]);
        // No sizes and no units: texels of 1 µm, heights in µm.
        write("XRes = 2\nYRes = 1\n", &[1.5, 2.5]);
        let m = Measurement::load(&path).unwrap();
        assert_eq!((m.spacing(), m.data()), ([1.0, 1.0], &[1.5, 2.5][..]));
    }

    #[test]
    fn bad_files_are_one_line_errors() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("bad.gsf");
        let good = encode(&sample());
        let header_end = good.iter().position(|&b| b == 0).unwrap();
        let text = |s: &str| {
            let mut b = s.as_bytes().to_vec();
            let pad = 4 - b.len() % 4;
            b.resize(b.len() + pad, 0);
            b
        };
        let cases: Vec<(Vec<u8>, &str)> = vec![
            (b"not gsf".to_vec(), "not a GSF file"),
            (good[..good.len() - 4].to_vec(), "need 60"),
            (good[..header_end].to_vec(), "NUL"),
            (text("Gwyddion Simple Field 1.0\nYRes = 1\n"), "lacks XRes"),
            (
                text("Gwyddion Simple Field 1.0\nXRes = x\nYRes = 1\n"),
                "XRes = x",
            ),
            (
                text("Gwyddion Simple Field 1.0\nXRes = 1\nYRes = 1\nZUnits = V\n"),
                "ZUnits = V",
            ),
            (
                text("Gwyddion Simple Field 1.0\nXRes = 1\nYRes = 1\noops\n"),
                "name = value",
            ),
            (
                text("Gwyddion Simple Field 1.0\nXRes = 99999999\nYRes = 99999999\n"),
                "at most",
            ),
            (
                text("Gwyddion Simple Field 1.0\nXRes = 0\nYRes = 4\n"),
                "at least 1",
            ),
        ];
        for (i, (bytes, needle)) in cases.iter().enumerate() {
            std::fs::write(&path, bytes).unwrap();
            let e = Measurement::load(&path).unwrap_err().to_string();
            assert!(e.contains(needle) && e.contains("bad.gsf"), "case {i}: {e}");
            assert_eq!(e.lines().count(), 1, "case {i}: {e}");
        }
    }
}
