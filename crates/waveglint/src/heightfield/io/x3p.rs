//! ISO 25178-72 X3P files (docs/measured-surfaces.md, "X3P").
//!
//! An X3P file is a zip archive holding `main.xml` (the ISO 5436-2 header:
//! Record1 the axes, Record2 the instrument, Record3 the grid and a link to
//! the points, Record4 the name of the file with main.xml's MD5 checksum),
//! that checksum file, and the points: `bindata/data.bin`, little-endian
//! with x varying fastest, of Z type I (i16), L (i32), F (f32) or D (f64),
//! each z = value · increment + offset in metres; optionally
//! `bindata/valid.bin`, one bit a point (least significant first, 1 =
//! valid). Floating-point files mark invalid points as NaN. Lateral axes are
//! incremental: point i lies at offset + i · increment, in metres.

use std::fs::File;
use std::io::{BufReader, Cursor, Read, Write};
use std::path::Path;

use md5::{Digest, Md5};
use roxmltree::{Document, Node};
use zip::result::ZipError;
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, ZipArchive, ZipWriter};

use crate::error::{Error, Result, Shown};
use crate::heightfield::measurement::check_declared;
use crate::heightfield::Measurement;

/// µm per metre: X3P stores every length in metres.
const UM_PER_M: f64 = 1e6;
/// Largest `main.xml` or checksum file read, in bytes: real headers are a
/// few kB, and a text DataList of the largest grid would not fit in memory
/// anyway.
const MAX_XML: u64 = 64 << 20;
/// Where [`encode`] puts the points and the checksum.
const DATA_PATH: &str = "bindata/data.bin";
const CHECKSUM_PATH: &str = "md5checksum.hex";

/// The Z data types of ISO 25178-72.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum ZType {
    I,
    L,
    F,
    D,
}

impl ZType {
    fn parse(s: &str) -> Option<Self> {
        match s {
            "I" => Some(Self::I),
            "L" => Some(Self::L),
            "F" => Some(Self::F),
            "D" => Some(Self::D),
            _ => None,
        }
    }
    fn bytes(self) -> usize {
        match self {
            Self::I => 2,
            Self::L | Self::F => 4,
            Self::D => 8,
        }
    }
    /// The value of one little-endian point.
    fn value(self, b: &[u8]) -> f64 {
        match self {
            Self::I => f64::from(i16::from_le_bytes([b[0], b[1]])),
            Self::L => f64::from(i32::from_le_bytes([b[0], b[1], b[2], b[3]])),
            Self::F => f64::from(f32::from_le_bytes([b[0], b[1], b[2], b[3]])),
            Self::D => f64::from_le_bytes([b[0], b[1], b[2], b[3], b[4], b[5], b[6], b[7]]),
        }
    }
}

/// Reads an X3P file: a surface (feature type SUR) on an incremental grid,
/// one layer, points in `bindata` or as a text DataList. The MD5 checksum of
/// `main.xml` is verified, and those of the point and validity files when
/// the header gives them; a mismatch is an error. Heights and positions are
/// converted from metres to µm; points that the validity file marks
/// invalid, and non-finite ones, are invalid.
pub(in crate::heightfield) fn read(path: &Path) -> Result<Measurement> {
    let bad = |what: String| Error::format(path, what);
    let file = File::open(path).map_err(|e| Error::io(path, e))?;
    let mut zip = ZipArchive::new(BufReader::new(file)).map_err(|e| {
        bad(format!(
            "not a zip archive ({e}); an X3P file is a zip holding main.xml"
        ))
    })?;
    let xml = entry(&mut zip, path, "main.xml", MAX_XML)?
        .ok_or_else(|| bad("is a zip but not an X3P file: it has no main.xml".into()))?;
    let text =
        std::str::from_utf8(&xml).map_err(|e| bad(format!("main.xml is not UTF-8 text ({e})")))?;
    let doc = Document::parse(text).map_err(|e| bad(format!("main.xml does not parse: {e}")))?;
    let root = doc.root_element();
    if root.tag_name().name() != "ISO5436_2" {
        return Err(bad(format!(
            "main.xml has root <{}>; expected the ISO 5436-2 <ISO5436_2>",
            root.tag_name().name()
        )));
    }
    let header = Header { root, path };

    // Record4 names the checksum file; the standard's name is the default.
    let sum_name = header
        .find(&["Record4", "ChecksumFile"])
        .and_then(|n| n.text())
        .map_or(CHECKSUM_PATH, str::trim);
    let sum_file = entry(&mut zip, path, sum_name, 4096)?.ok_or_else(|| {
        bad(format!(
            "has no {sum_name}, the MD5 checksum of main.xml that ISO 25178-72 requires"
        ))
    })?;
    let expected = String::from_utf8_lossy(&sum_file)
        .split_whitespace()
        .next()
        .unwrap_or("")
        .to_ascii_lowercase();
    let actual = md5_hex(&xml);
    if expected != actual {
        return Err(bad(format!(
            "checksum mismatch: main.xml has MD5 {actual}, {sum_name} says '{expected}'"
        )));
    }

    let feature = header.text(&["Record1", "FeatureType"])?;
    if feature != "SUR" {
        return Err(bad(format!(
            "holds feature type {feature}; only surfaces (SUR) are supported, not profiles \
             (PRF) or point clouds (PCL)"
        )));
    }
    let mut spacing = [0.0; 2];
    let mut origin = [0.0; 2];
    for (i, axis) in ["CX", "CY"].into_iter().enumerate() {
        let kind = header.text(&["Record1", "Axes", axis, "AxisType"])?;
        if kind != "I" {
            return Err(bad(format!(
                "axis {axis} is of type {kind}; only incremental axes (I, a regular grid) are \
                 supported"
            )));
        }
        let inc = header.number(&["Record1", "Axes", axis, "Increment"])?;
        if !(inc.is_finite() && inc > 0.0) {
            return Err(bad(format!(
                "Record1/Axes/{axis}/Increment is {inc}; expected a positive spacing in metres"
            )));
        }
        spacing[i] = snap(inc * UM_PER_M);
        origin[i] = match header.find(&["Record1", "Axes", axis, "Offset"]) {
            Some(_) => snap(header.number(&["Record1", "Axes", axis, "Offset"])? * UM_PER_M),
            None => 0.0,
        };
    }
    let z_name = header.text(&["Record1", "Axes", "CZ", "DataType"])?;
    let z_type = ZType::parse(z_name).ok_or_else(|| {
        bad(format!(
            "Z data type '{z_name}' is not supported; expected I, L, F or D"
        ))
    })?;
    let optional = |p: &[&str], default: f64| match header.find(p) {
        Some(_) => header.number(p),
        None => Ok(default),
    };
    let z_inc = optional(&["Record1", "Axes", "CZ", "Increment"], 1.0)?;
    let z_off = optional(&["Record1", "Axes", "CZ", "Offset"], 0.0)?;

    let size = |name: &str| -> Result<usize> {
        let p = ["Record3", "MatrixDimension", name];
        let t = header.text(&p)?;
        t.parse::<usize>().map_err(|_| {
            bad(format!(
                "Record3/MatrixDimension/{name} is '{t}'; expected a whole number"
            ))
        })
    };
    let (width, height, layers) = (size("SizeX")?, size("SizeY")?, size("SizeZ")?);
    if layers != 1 {
        return Err(bad(format!(
            "has {layers} layers (SizeZ); only single-layer surfaces are supported"
        )));
    }
    check_declared(path, width, height)?;
    let n = width * height;

    let mut data = if header.find(&["Record3", "DataLink"]).is_some() {
        let link = header.text(&["Record3", "DataLink", "PointDataLink"])?;
        let need = n * z_type.bytes();
        let bytes = entry(&mut zip, path, link, need as u64)?
            .ok_or_else(|| bad(format!("main.xml links {link}, which the archive lacks")))?;
        if bytes.len() != need {
            return Err(bad(format!(
                "{link} holds {} bytes, but {width} x {height} points of type {z_name} need \
                 {need}",
                bytes.len()
            )));
        }
        check_md5(
            &header,
            &["Record3", "DataLink", "MD5ChecksumPointData"],
            &bytes,
            link,
        )?;
        bytes
            .chunks_exact(z_type.bytes())
            .map(|b| z_type.value(b))
            .collect::<Vec<f64>>()
    } else if let Some(list) = header.find(&["Record3", "DataList"]) {
        let values: Vec<f64> = list
            .children()
            .filter(|c| c.is_element() && c.tag_name().name() == "Datum")
            .map(|c| {
                let t = c.text().unwrap_or("").trim();
                // An empty Datum is the standard's invalid point; an
                // infinite one (such as 1e309) is a broken file, not a hole.
                if t.is_empty() {
                    Ok(f64::NAN)
                } else {
                    match t.parse::<f64>() {
                        Ok(v) if !v.is_infinite() => Ok(v),
                        Ok(_) => Err(bad(format!(
                            "DataList has Datum '{t}', not a finite number"
                        ))),
                        Err(_) => Err(bad(format!("DataList has Datum '{t}', not a number"))),
                    }
                }
            })
            .collect::<Result<_>>()?;
        if values.len() != n {
            return Err(bad(format!(
                "DataList has {} points, but the header declares {width} x {height}",
                values.len()
            )));
        }
        values
    } else {
        return Err(bad(
            "main.xml has neither Record3/DataLink nor Record3/DataList: no points".into(),
        ));
    };

    if let Some(link) = header
        .find(&["Record3", "DataLink", "ValidPointsLink"])
        .and_then(|n| n.text())
    {
        let link = link.trim();
        let need = n.div_ceil(8);
        let bits = entry(&mut zip, path, link, need as u64)?
            .ok_or_else(|| bad(format!("main.xml links {link}, which the archive lacks")))?;
        if bits.len() != need {
            return Err(bad(format!(
                "{link} holds {} bytes; {n} validity bits need {need}",
                bits.len()
            )));
        }
        check_md5(
            &header,
            &["Record3", "DataLink", "MD5ChecksumValidPoints"],
            &bits,
            link,
        )?;
        for (i, z) in data.iter_mut().enumerate() {
            if bits[i / 8] >> (i % 8) & 1 == 0 {
                *z = f64::NAN;
            }
        }
    }
    for z in &mut data {
        let raw = *z;
        *z = (raw * z_inc + z_off) * UM_PER_M;
        if raw.is_finite() && !z.is_finite() {
            return Err(bad(format!(
                "the point value {} scaled by the CZ increment and offset overflows",
                Shown(raw)
            )));
        }
    }
    Measurement::new(width, height, spacing, data)
        .map(|m| m.with_origin(origin))
        .map_err(|e| bad(e.to_string()))
}

/// The X3P file of `m` in memory: an ISO 25178-72:2017 `main.xml`
/// (revision "ISO5436 - 2000"), heights as D (f64 metres, NaN for invalid
/// points) in `bindata/data.bin`, the checksums, deflated.
pub(in crate::heightfield) fn encode(m: &Measurement, path: &Path) -> Result<Vec<u8>> {
    let mut points = Vec::with_capacity(8 * m.data().len());
    for &z in m.data() {
        points.extend_from_slice(&(z / UM_PER_M).to_le_bytes());
    }
    let xml = main_xml(m, &md5_hex(&points));
    let sum = format!("{} *main.xml\n", md5_hex(xml.as_bytes()));

    let failed = |e: ZipError| Error::format(path, format!("cannot write the X3P zip: {e}"));
    let mut zip = ZipWriter::new(Cursor::new(Vec::new()));
    let options = SimpleFileOptions::default().compression_method(CompressionMethod::Deflated);
    for (name, bytes) in [
        ("main.xml", xml.as_bytes()),
        (DATA_PATH, &points),
        (CHECKSUM_PATH, sum.as_bytes()),
    ] {
        zip.start_file(name, options).map_err(failed)?;
        zip.write_all(bytes).map_err(|e| failed(ZipError::Io(e)))?;
    }
    Ok(zip.finish().map_err(failed)?.into_inner())
}

/// The ISO 5436-2 header of `m`, whose points have MD5 `points_md5`.
fn main_xml(m: &Measurement, points_md5: &str) -> String {
    let [dx, dy] = m.spacing();
    let [x0, y0] = m.origin();
    let metres = |um: f64| format!("{:e}", um / UM_PER_M);
    let now = utc_now();
    let version = env!("CARGO_PKG_VERSION");
    format!(
        r#"<?xml version="1.0" encoding="UTF-8" standalone="no"?>
<p:ISO5436_2 xmlns:p="http://www.opengps.eu/2008/ISO5436_2" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:schemaLocation="http://www.opengps.eu/2008/ISO5436_2 http://www.opengps.eu/2008/ISO5436_2/ISO5436_2.xsd">
  <Record1>
    <Revision>ISO5436 - 2000</Revision>
    <FeatureType>SUR</FeatureType>
    <Axes>
      <CX><AxisType>I</AxisType><DataType>D</DataType><Increment>{}</Increment><Offset>{}</Offset></CX>
      <CY><AxisType>I</AxisType><DataType>D</DataType><Increment>{}</Increment><Offset>{}</Offset></CY>
      <CZ><AxisType>A</AxisType><DataType>D</DataType><Increment>1</Increment><Offset>0</Offset></CZ>
    </Axes>
  </Record1>
  <Record2>
    <Date>{now}</Date>
    <Creator>waveglint</Creator>
    <Instrument>
      <Manufacturer>waveglint</Manufacturer>
      <Model>software</Model>
      <Serial>not available</Serial>
      <Version>{version}</Version>
    </Instrument>
    <CalibrationDate>{now}</CalibrationDate>
    <ProbingSystem>
      <Type>Software</Type>
      <Identification>waveglint {version}</Identification>
    </ProbingSystem>
    <Comment>Written by waveglint {version}</Comment>
  </Record2>
  <Record3>
    <MatrixDimension>
      <SizeX>{}</SizeX>
      <SizeY>{}</SizeY>
      <SizeZ>1</SizeZ>
    </MatrixDimension>
    <DataLink>
      <PointDataLink>{DATA_PATH}</PointDataLink>
      <MD5ChecksumPointData>{}</MD5ChecksumPointData>
    </DataLink>
  </Record3>
  <Record4>
    <ChecksumFile>{CHECKSUM_PATH}</ChecksumFile>
  </Record4>
</p:ISO5436_2>
"#,
        metres(dx),
        metres(x0),
        metres(dy),
        metres(y0),
        m.width(),
        m.height(),
        points_md5.to_ascii_uppercase(),
    )
}

/// `main.xml`'s root and the file it came from, for error messages.
struct Header<'a, 'input> {
    root: Node<'a, 'input>,
    path: &'a Path,
}

impl<'a, 'input> Header<'a, 'input> {
    /// The element at `steps` below the root, by local name.
    fn find(&self, steps: &[&str]) -> Option<Node<'a, 'input>> {
        let mut node = self.root;
        for step in steps {
            node = node
                .children()
                .find(|c| c.is_element() && c.tag_name().name() == *step)?;
        }
        Some(node)
    }
    /// The trimmed text of a required element.
    fn text(&self, steps: &[&str]) -> Result<&'a str> {
        match self.find(steps).and_then(|n| n.text()).map(str::trim) {
            Some(t) if !t.is_empty() => Ok(t),
            _ => Err(Error::format(
                self.path,
                format!("main.xml lacks {}", steps.join("/")),
            )),
        }
    }
    /// A required number.
    fn number(&self, steps: &[&str]) -> Result<f64> {
        let t = self.text(steps)?;
        // 1e309 parses as inf: an offset of it marked every point invalid.
        t.parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| {
                Error::format(
                    self.path,
                    format!(
                        "main.xml: {} is '{t}', not a finite number",
                        steps.join("/")
                    ),
                )
            })
    }
}

/// An error if the header gives an MD5 at `steps` and `bytes` do not have it.
fn check_md5(header: &Header, steps: &[&str], bytes: &[u8], name: &str) -> Result<()> {
    let Some(expected) = header.find(steps).and_then(|n| n.text()) else {
        return Ok(());
    };
    let (expected, actual) = (expected.trim().to_ascii_lowercase(), md5_hex(bytes));
    if expected == actual {
        Ok(())
    } else {
        Err(Error::format(
            header.path,
            format!("checksum mismatch: {name} has MD5 {actual}, main.xml says {expected}"),
        ))
    }
}

/// The bytes of the archive member `name`, `None` if there is none. Fails
/// on a member that declares more than `limit` bytes (checked before
/// reading) or cannot be decompressed.
fn entry<R: Read + std::io::Seek>(
    zip: &mut ZipArchive<R>,
    path: &Path,
    name: &str,
    limit: u64,
) -> Result<Option<Vec<u8>>> {
    let bad = |e: String| Error::format(path, format!("{name}: {e}"));
    let mut f = match zip.by_name(name) {
        Ok(f) => f,
        Err(ZipError::FileNotFound) => return Ok(None),
        Err(e) => return Err(bad(format!("cannot read it from the zip ({e})"))),
    };
    if f.size() > limit {
        return Err(bad(format!(
            "declares {} bytes, more than the {limit} expected",
            f.size()
        )));
    }
    let mut bytes = Vec::with_capacity(f.size() as usize);
    f.by_ref()
        .take(limit)
        .read_to_end(&mut bytes)
        .map_err(|e| bad(format!("cannot decompress it ({e})")))?;
    Ok(Some(bytes))
}

fn md5_hex(bytes: &[u8]) -> String {
    Md5::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// `v` to 12 significant digits: a spacing converted from metres reads as
/// the decimal it was written as (5e-7 m is 0.5 µm, not 0.49999999999999994).
pub(super) fn snap(v: f64) -> f64 {
    format!("{v:.11e}").parse().unwrap_or(v)
}

/// The current time as an xsd:dateTime in UTC, e.g. 2025-03-01T12:00:00Z.
fn utc_now() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let (days, rem) = ((secs / 86400) as i64, secs % 86400);
    // Days since 1970-01-01 to a civil date (H. Hinnant, "chrono-compatible
    // low-level date algorithms", days_from_civil inverted).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}-{month:02}-{day:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        rem / 60 % 60,
        rem % 60
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A main.xml of `w`×`h` points of `z_type` with z increment and offset
    /// `z` (metres), x spacing 0.5 µm from 1 µm, y 0.25 µm from −2 µm, and
    /// the given Record3 contents.
    fn header(w: usize, h: usize, z_type: &str, z: [f64; 2], record3: &str) -> String {
        format!(
            r#"<?xml version="1.0" encoding="UTF-8"?>
<p:ISO5436_2 xmlns:p="http://www.opengps.eu/2008/ISO5436_2"><Record1><Revision>ISO5436 - 2000</Revision>
<FeatureType>SUR</FeatureType><Axes>
<CX><AxisType>I</AxisType><DataType>D</DataType><Increment>5.0E-7</Increment><Offset>1e-6</Offset></CX>
<CY><AxisType>I</AxisType><DataType>D</DataType><Increment>2.5e-7</Increment><Offset>-2e-6</Offset></CY>
<CZ><AxisType>A</AxisType><DataType>{z_type}</DataType><Increment>{:e}</Increment><Offset>{:e}</Offset></CZ>
</Axes></Record1><Record3><MatrixDimension><SizeX>{w}</SizeX><SizeY>{h}</SizeY><SizeZ>1</SizeZ></MatrixDimension>
{record3}</Record3><Record4><ChecksumFile>md5checksum.hex</ChecksumFile></Record4></p:ISO5436_2>"#,
            z[0], z[1]
        )
    }

    /// A zip of `main.xml` (with its true checksum unless `sum` is given)
    /// and `files`, stored uncompressed.
    fn archive(xml: &str, files: &[(&str, &[u8])], sum: Option<&str>) -> Vec<u8> {
        let mut zip = ZipWriter::new(Cursor::new(Vec::new()));
        let o = SimpleFileOptions::default().compression_method(CompressionMethod::Stored);
        zip.start_file("main.xml", o).unwrap();
        zip.write_all(xml.as_bytes()).unwrap();
        let sum = sum.map_or_else(|| md5_hex(xml.as_bytes()), str::to_string);
        zip.start_file("md5checksum.hex", o).unwrap();
        zip.write_all(format!("{sum} *main.xml\n").as_bytes())
            .unwrap();
        for (name, bytes) in files {
            zip.start_file(*name, o).unwrap();
            zip.write_all(bytes).unwrap();
        }
        zip.finish().unwrap().into_inner()
    }

    fn load(dir: &tempfile::TempDir, bytes: &[u8]) -> Result<Measurement> {
        let path = dir.path().join("t.x3p");
        std::fs::write(&path, bytes).unwrap();
        Measurement::load(&path)
    }

    #[test]
    fn round_trip_keeps_heights_spacing_origin_and_invalid_points() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("r.x3p");
        let mut data: Vec<f64> = (0..35).map(|i| 0.013 * f64::from(i) - 0.2).collect();
        data[8] = f64::NAN;
        let m = Measurement::new(7, 5, [0.1, 0.3], data)
            .unwrap()
            .with_origin([-1.5, 2.25]);
        m.save(&path).unwrap();
        let back = Measurement::load(&path).unwrap();
        assert_eq!((back.width(), back.height()), (7, 5));
        assert_eq!((back.spacing(), back.origin()), ([0.1, 0.3], [-1.5, 2.25]));
        for (a, b) in back.data().iter().zip(m.data()) {
            assert!(a.is_nan() && b.is_nan() || (a - b).abs() <= 1e-15 * b.abs().max(1.0));
        }
        assert_eq!(back.invalid_count(), 1);
    }

    #[test]
    fn integer_types_scale_by_the_increment_and_the_mask_marks_invalid_points() {
        let dir = tempfile::tempdir().unwrap();
        let values: [i16; 6] = [-3, 0, 5, 7, 100, -32768];
        let points: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
        let mask = [0b0010_1111u8]; // point 4 invalid, 5 valid
        let record3 = format!(
            "<DataLink><PointDataLink>bindata/data.bin</PointDataLink>\
             <MD5ChecksumPointData>{}</MD5ChecksumPointData>\
             <ValidPointsLink>bindata/valid.bin</ValidPointsLink></DataLink>",
            md5_hex(&points).to_uppercase()
        );
        let xml = header(3, 2, "I", [1e-8, 2e-7], &record3);
        let bytes = archive(
            &xml,
            &[("bindata/data.bin", &points), ("bindata/valid.bin", &mask)],
            None,
        );
        let m = load(&dir, &bytes).unwrap();
        assert_eq!((m.spacing(), m.origin()), ([0.5, 0.25], [1.0, -2.0]));
        for (i, v) in values.iter().enumerate() {
            let z = m.data()[i];
            if i == 4 {
                assert!(z.is_nan());
            } else {
                let want = (f64::from(*v) * 1e-8 + 2e-7) * 1e6;
                assert!((z - want).abs() < 1e-12, "{i}: {z} vs {want}");
            }
        }
        // L, F and a text DataList.
        let ints: Vec<u8> = [7i32, -9].iter().flat_map(|v| v.to_le_bytes()).collect();
        let link = "<DataLink><PointDataLink>bindata/data.bin</PointDataLink></DataLink>";
        let xml = header(2, 1, "L", [1e-9, 0.0], link);
        let m = load(&dir, &archive(&xml, &[("bindata/data.bin", &ints)], None)).unwrap();
        assert!((m.data()[0] - 0.007).abs() < 1e-15 && (m.data()[1] + 0.009).abs() < 1e-15);
        let floats: Vec<u8> = [1.5e-6f32, f32::NAN]
            .iter()
            .flat_map(|v| v.to_le_bytes())
            .collect();
        let xml = header(2, 1, "F", [1.0, 0.0], link);
        let m = load(&dir, &archive(&xml, &[("bindata/data.bin", &floats)], None)).unwrap();
        assert!((m.data()[0] - 1.5).abs() < 1e-6 && m.data()[1].is_nan());
        let list = "<DataList><Datum>1e-6</Datum><Datum></Datum><Datum>-2e-6</Datum></DataList>";
        let xml = header(3, 1, "D", [1.0, 0.0], list);
        let m = load(&dir, &archive(&xml, &[], None)).unwrap();
        assert_eq!(m.invalid_count(), 1);
        assert!((m.data()[2] + 2.0).abs() < 1e-12);
    }

    #[test]
    fn bad_files_are_one_line_errors_naming_the_problem() {
        let dir = tempfile::tempdir().unwrap();
        let points = vec![0u8; 8 * 6];
        let link = "<DataLink><PointDataLink>bindata/data.bin</PointDataLink></DataLink>";
        let good = header(3, 2, "D", [1.0, 0.0], link);
        let with = |xml: &str| archive(xml, &[("bindata/data.bin", &points)], None);
        let plain_zip = {
            let mut zip = ZipWriter::new(Cursor::new(Vec::new()));
            zip.start_file("readme.txt", SimpleFileOptions::default())
                .unwrap();
            zip.write_all(b"hello").unwrap();
            zip.finish().unwrap().into_inner()
        };
        let cases: Vec<(Vec<u8>, &str)> = vec![
            (b"not a zip at all".to_vec(), "not a zip archive"),
            (plain_zip, "no main.xml"),
            (with("<p:ISO5436_2 xmlns:p='x'><Record1>"), "does not parse"),
            (
                archive(&good, &[("bindata/data.bin", &points)], Some("0123")),
                "checksum mismatch",
            ),
            (
                with(&good.replace("<FeatureType>SUR", "<FeatureType>PRF")),
                "PRF",
            ),
            (
                with(&good.replace("<SizeY>2</SizeY>", "")),
                "lacks Record3/MatrixDimension/SizeY",
            ),
            (
                with(&good.replace(
                    "<DataType>D</DataType><Increment>1e0",
                    "<DataType>Q</DataType><Increment>1e0",
                )),
                "'Q' is not supported",
            ),
            (
                with(&good.replace("<SizeX>3</SizeX>", "<SizeX>4</SizeX>")),
                "need 64",
            ),
            (
                with(&good.replace(
                    "<SizeX>3</SizeX><SizeY>2</SizeY>",
                    "<SizeX>99999999</SizeX><SizeY>99999999</SizeY>",
                )),
                "at most",
            ),
            (
                with(&good.replace("<SizeZ>1</SizeZ>", "<SizeZ>3</SizeZ>")),
                "3 layers",
            ),
            (
                with(&good.replacen("<AxisType>I</AxisType>", "<AxisType>A</AxisType>", 1)),
                "incremental",
            ),
            (
                with(&good.replace("<Increment>5.0E-7", "<Increment>x")),
                "not a finite number",
            ),
            // 1e309 reads as inf: the offset made every point invalid.
            (
                with(&good.replace("<Offset>0e0</Offset></CZ>", "<Offset>1e309</Offset></CZ>")),
                "CZ/Offset is '1e309', not a finite number",
            ),
            (
                archive(
                    &header(
                        2,
                        1,
                        "D",
                        [1.0, 0.0],
                        "<DataList><Datum>1e309</Datum><Datum>0</Datum></DataList>",
                    ),
                    &[],
                    None,
                ),
                "Datum '1e309', not a finite number",
            ),
            (
                archive(
                    &header(
                        1,
                        1,
                        "D",
                        [1e10, 0.0],
                        "<DataList><Datum>1e300</Datum></DataList>",
                    ),
                    &[],
                    None,
                ),
                "value 1e300 scaled by the CZ increment and offset overflows",
            ),
            (
                with(&good.replace("bindata/data.bin", "bindata/other.bin")),
                "lacks",
            ),
            (
                with(&good.replace(
                    "</PointDataLink>",
                    "</PointDataLink><MD5ChecksumPointData>00</MD5ChecksumPointData>",
                )),
                "checksum mismatch",
            ),
        ];
        for (i, (bytes, needle)) in cases.iter().enumerate() {
            let e = load(&dir, bytes).unwrap_err().to_string();
            assert!(e.contains(needle) && e.contains("t.x3p"), "case {i}: {e}");
            assert_eq!(e.lines().count(), 1, "case {i}: {e}");
        }
        // The good one loads; so truncating it anywhere must fail, not panic.
        let full = with(&good);
        load(&dir, &full).unwrap();
        for cut in [0, 10, full.len() / 3, full.len() / 2, full.len() - 1] {
            assert!(load(&dir, &full[..cut]).is_err(), "cut at {cut}");
        }
    }
}
