//! Stanford PLY meshes (ascii, binary_little_endian, binary_big_endian),
//! read by hand.
//!
//! Used: the `vertex` element's `x y z`, optional `nx ny nz` and optional uv
//! as `u v`, `s t`, `texture_u texture_v` or `texture_s texture_t` (any
//! numeric types), and the `face` element's list `vertex_indices` (or
//! `vertex_index`) with any integer types; polygons become triangle fans.
//! Every other element and property is skipped.

use std::path::Path;

use glam::{DVec2, DVec3};

use crate::error::{Error, Result};
use crate::shape::TriangleMesh;

/// Loads a PLY file as a triangle mesh.
///
/// # Errors
/// [`Error::Io`] if the file cannot be read; [`Error::Mesh`] for a bad
/// header, truncated or malformed data, or a face index out of range.
pub fn load_ply(path: &Path) -> Result<TriangleMesh> {
    let bytes = std::fs::read(path).map_err(|source| Error::Io {
        path: path.to_owned(),
        source,
    })?;
    parse(&bytes).map_err(|message| Error::Mesh {
        path: path.to_owned(),
        message,
    })
}

/// A PLY scalar type.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    /// Both the PLY 1.0 names and the sized aliases.
    fn from_name(name: &str) -> Option<Self> {
        Some(match name {
            "char" | "int8" => Self::I8,
            "uchar" | "uint8" => Self::U8,
            "short" | "int16" => Self::I16,
            "ushort" | "uint16" => Self::U16,
            "int" | "int32" => Self::I32,
            "uint" | "uint32" => Self::U32,
            "float" | "float32" => Self::F32,
            "double" | "float64" => Self::F64,
            _ => return None,
        })
    }

    fn size(self) -> usize {
        match self {
            Self::I8 | Self::U8 => 1,
            Self::I16 | Self::U16 => 2,
            Self::I32 | Self::U32 | Self::F32 => 4,
            Self::F64 => 8,
        }
    }
}

/// A property's type.
#[derive(Clone, Copy, Debug)]
enum Kind {
    Scalar(Scalar),
    List { count: Scalar, item: Scalar },
}

#[derive(Debug)]
struct Property {
    name: String,
    kind: Kind,
}

#[derive(Debug)]
struct Element {
    name: String,
    count: usize,
    props: Vec<Property>,
}

impl Element {
    fn find(&self, name: &str) -> Option<usize> {
        self.props.iter().position(|p| p.name == name)
    }

    /// The byte size of a row when every property is a scalar.
    fn fixed_row_size(&self) -> Option<usize> {
        self.props
            .iter()
            .map(|p| match p.kind {
                Kind::Scalar(s) => Some(s.size()),
                Kind::List { .. } => None,
            })
            .sum()
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Format {
    Ascii,
    Binary { big_endian: bool },
}

/// The parsed header and where the data starts.
struct Header {
    format: Format,
    elements: Vec<Element>,
    body: usize,
}

fn parse_header(bytes: &[u8]) -> Result<Header, String> {
    let mut pos = 0;
    // Header lines end in \n (or \r\n); the data starts right after the
    // end_header line, which matters for binary files.
    let mut next_line = || -> Option<&[u8]> {
        if pos >= bytes.len() {
            return None;
        }
        let end = bytes[pos..]
            .iter()
            .position(|&b| b == b'\n')
            .map_or(bytes.len(), |i| pos + i);
        let line = &bytes[pos..end];
        pos = (end + 1).min(bytes.len());
        Some(line.strip_suffix(b"\r").unwrap_or(line))
    };
    if next_line() != Some(b"ply".as_slice()) {
        return Err("not a PLY file (the first line is not 'ply')".into());
    }
    let mut format = None;
    let mut elements: Vec<Element> = Vec::new();
    loop {
        let Some(raw) = next_line() else {
            return Err("PLY header has no 'end_header' line".into());
        };
        let line = std::str::from_utf8(raw)
            .map_err(|_| "PLY header contains non-text bytes before 'end_header'".to_string())?;
        let words: Vec<&str> = line.split_ascii_whitespace().collect();
        match words.as_slice() {
            [] | ["comment" | "obj_info", ..] => {}
            ["format", f, _version] => {
                format = Some(match *f {
                    "ascii" => Format::Ascii,
                    "binary_little_endian" => Format::Binary { big_endian: false },
                    "binary_big_endian" => Format::Binary { big_endian: true },
                    _ => return Err(format!("unknown PLY format '{f}'")),
                });
            }
            ["element", name, count] => {
                let count = count
                    .parse()
                    .map_err(|_| format!("bad count '{count}' for PLY element '{name}'"))?;
                elements.push(Element {
                    name: (*name).to_owned(),
                    count,
                    props: Vec::new(),
                });
            }
            ["property", rest @ ..] => {
                let scalar = |t: &str| {
                    Scalar::from_name(t).ok_or_else(|| format!("unknown PLY property type '{t}'"))
                };
                let (kind, name) = match rest {
                    ["list", count, item, name] => (
                        Kind::List {
                            count: scalar(count)?,
                            item: scalar(item)?,
                        },
                        name,
                    ),
                    [t, name] => (Kind::Scalar(scalar(t)?), name),
                    _ => return Err(format!("bad PLY property line '{line}'")),
                };
                let Some(element) = elements.last_mut() else {
                    return Err(format!("PLY property '{name}' comes before any element"));
                };
                element.props.push(Property {
                    name: (*name).to_owned(),
                    kind,
                });
            }
            ["end_header"] => break,
            _ => return Err(format!("unexpected PLY header line '{line}'")),
        }
    }
    let format = format.ok_or("PLY header has no 'format' line")?;
    Ok(Header {
        format,
        elements,
        body: pos,
    })
}

/// Reads the data section value by value.
enum Reader<'a> {
    Ascii(std::str::SplitAsciiWhitespace<'a>),
    Binary {
        data: &'a [u8],
        pos: usize,
        big_endian: bool,
    },
}

impl Reader<'_> {
    /// One value of type `t`, as f64 (exact for every PLY integer type).
    fn value(&mut self, t: Scalar) -> Result<f64, String> {
        match self {
            Reader::Ascii(tokens) => {
                let token = tokens
                    .next()
                    .ok_or("the data ends early (truncated file?)")?;
                token
                    .parse()
                    .map_err(|_| format!("'{token}' is not a number"))
            }
            Reader::Binary {
                data,
                pos,
                big_endian,
            } => {
                let n = t.size();
                let b = data
                    .get(*pos..*pos + n)
                    .ok_or("the data ends early (truncated file?)")?;
                *pos += n;
                Ok(decode(t, b, *big_endian))
            }
        }
    }

    /// A list length or an index: a value that must be an integer.
    fn integer(&mut self, t: Scalar) -> Result<f64, String> {
        let v = self.value(t)?;
        if v.fract() == 0.0 {
            Ok(v)
        } else {
            Err(format!("{v} is not an integer"))
        }
    }

    /// A list's length.
    fn count(&mut self, t: Scalar) -> Result<usize, String> {
        let v = self.integer(t)?;
        if v < 0.0 {
            return Err(format!("negative list length {v}"));
        }
        Ok(v as usize)
    }

    /// Skips one property value (a whole list for a list property).
    fn skip(&mut self, kind: Kind) -> Result<(), String> {
        match kind {
            Kind::Scalar(t) => self.skip_n(t, 1),
            Kind::List { count, item } => {
                let n = self.count(count)?;
                self.skip_n(item, n)
            }
        }
    }

    fn skip_n(&mut self, t: Scalar, n: usize) -> Result<(), String> {
        match self {
            Reader::Ascii(_) => (0..n).try_for_each(|_| self.value(t).map(drop)),
            Reader::Binary { data, pos, .. } => {
                let end = n
                    .checked_mul(t.size())
                    .and_then(|b| pos.checked_add(b))
                    .filter(|&e| e <= data.len())
                    .ok_or("the data ends early (truncated file?)")?;
                *pos = end;
                Ok(())
            }
        }
    }
}

fn decode(t: Scalar, b: &[u8], big_endian: bool) -> f64 {
    macro_rules! num {
        ($ty:ty) => {{
            let a = b.try_into().expect("slice of the type's size");
            f64::from(if big_endian {
                <$ty>::from_be_bytes(a)
            } else {
                <$ty>::from_le_bytes(a)
            })
        }};
    }
    match t {
        Scalar::I8 => num!(i8),
        Scalar::U8 => num!(u8),
        Scalar::I16 => num!(i16),
        Scalar::U16 => num!(u16),
        Scalar::I32 => num!(i32),
        Scalar::U32 => num!(u32),
        Scalar::F32 => num!(f32),
        Scalar::F64 => num!(f64),
    }
}

/// Where the vertex element keeps what we use.
struct VertexLayout {
    position: [usize; 3],
    normal: Option<[usize; 3]>,
    uv: Option<[usize; 2]>,
}

impl VertexLayout {
    fn new(e: &Element) -> Result<Self, String> {
        let scalar = |name: &str| -> Result<Option<usize>, String> {
            match e.find(name) {
                Some(i) if matches!(e.props[i].kind, Kind::List { .. }) => Err(format!(
                    "PLY vertex property '{name}' is a list, not a number"
                )),
                found => Ok(found),
            }
        };
        let all = |names: &[&str]| -> Result<Option<Vec<usize>>, String> {
            let found = names
                .iter()
                .map(|n| scalar(n))
                .collect::<Result<Vec<_>, _>>()?;
            Ok(found.into_iter().collect())
        };
        let position = all(&["x", "y", "z"])?
            .ok_or("PLY vertex element lacks one of the properties x, y, z")?;
        let normal = all(&["nx", "ny", "nz"])?.map(|n| [n[0], n[1], n[2]]);
        let mut uv = None;
        for pair in [
            ["u", "v"],
            ["s", "t"],
            ["texture_u", "texture_v"],
            ["texture_s", "texture_t"],
        ] {
            if let Some(found) = all(&pair)? {
                uv = Some([found[0], found[1]]);
                break;
            }
        }
        Ok(Self {
            position: [position[0], position[1], position[2]],
            normal,
            uv,
        })
    }
}

fn parse(bytes: &[u8]) -> Result<TriangleMesh, String> {
    let header = parse_header(bytes)?;
    let body = &bytes[header.body..];
    let mut reader = match header.format {
        Format::Ascii => Reader::Ascii(
            std::str::from_utf8(body)
                .map_err(|_| "ascii PLY data contains non-text bytes")?
                .split_ascii_whitespace(),
        ),
        Format::Binary { big_endian } => Reader::Binary {
            data: body,
            pos: 0,
            big_endian,
        },
    };
    let mut mesh = TriangleMesh::default();
    let mut seen_vertices = false;
    let mut seen_faces = false;
    // A header can claim any count: never reserve more than the data holds.
    let cap = |n: usize| n.min(body.len());

    for e in &header.elements {
        let at = |row: usize| {
            move |m: String| format!("{m} in PLY element '{}' row {row} of {}", e.name, e.count)
        };
        if e.name == "vertex" && !seen_vertices {
            seen_vertices = true;
            let layout = VertexLayout::new(e)?;
            let mut row = vec![0.0; e.props.len()];
            mesh.positions.reserve(cap(e.count));
            let mut normals = layout.normal.map(|_| Vec::with_capacity(cap(e.count)));
            let mut uvs = layout.uv.map(|_| Vec::with_capacity(cap(e.count)));
            for r in 0..e.count {
                for (slot, p) in row.iter_mut().zip(&e.props) {
                    match p.kind {
                        Kind::Scalar(t) => *slot = reader.value(t).map_err(at(r))?,
                        list => reader.skip(list).map_err(at(r))?,
                    }
                }
                let [x, y, z] = layout.position.map(|i| row[i]);
                mesh.positions.push(DVec3::new(x, y, z));
                if let (Some(n), Some([a, b, c])) = (&mut normals, layout.normal) {
                    n.push(DVec3::new(row[a], row[b], row[c]));
                }
                if let (Some(t), Some([u, v])) = (&mut uvs, layout.uv) {
                    t.push(DVec2::new(row[u], row[v]));
                }
            }
            mesh.normals = normals;
            mesh.uvs = uvs;
        } else if e.name == "face" && !seen_faces {
            seen_faces = true;
            let index_prop = e
                .props
                .iter()
                .position(|p| {
                    matches!(p.kind, Kind::List { .. })
                        && (p.name == "vertex_indices" || p.name == "vertex_index")
                })
                .ok_or("PLY face element has no list property 'vertex_indices'")?;
            let mut polygon: Vec<f64> = Vec::new();
            mesh.triangles.reserve(cap(e.count));
            for r in 0..e.count {
                for (k, p) in e.props.iter().enumerate() {
                    match p.kind {
                        Kind::List { count, item } if k == index_prop => {
                            let n = reader.count(count).map_err(at(r))?;
                            polygon.clear();
                            for _ in 0..n {
                                polygon.push(reader.integer(item).map_err(at(r))?);
                            }
                        }
                        kind => reader.skip(kind).map_err(at(r))?,
                    }
                }
                let index = |v: f64| -> Result<u32, String> {
                    // Checked against the vertex count once all is read.
                    if (0.0..=f64::from(u32::MAX)).contains(&v) {
                        Ok(v as u32)
                    } else {
                        Err(format!("PLY face {r} has vertex index {v}, out of range"))
                    }
                };
                // Fewer than 3 vertices (points, lines) make no triangle.
                for i in 1..polygon.len().saturating_sub(1) {
                    mesh.triangles.push([
                        index(polygon[0])?,
                        index(polygon[i])?,
                        index(polygon[i + 1])?,
                    ]);
                }
            }
        } else {
            skip_element(&mut reader, e).map_err(|m| format!("{m} in PLY element '{}'", e.name))?;
        }
    }
    if !seen_vertices {
        return Err("PLY file has no 'vertex' element".into());
    }
    let n = mesh.positions.len();
    for (f, tri) in mesh.triangles.iter().enumerate() {
        if let Some(&bad) = tri.iter().find(|&&i| i as usize >= n) {
            return Err(format!(
                "PLY face triangle {f} refers to vertex {bad}, but there are only {n} vertices (index out of range)"
            ));
        }
    }
    mesh.check_finite()?;
    Ok(mesh)
}

/// Skips every row of an element we do not use; in binary, scalar-only rows
/// are skipped by size in one step.
fn skip_element(reader: &mut Reader<'_>, e: &Element) -> Result<(), String> {
    if let (Reader::Binary { .. }, Some(size)) = (&*reader, e.fixed_row_size()) {
        let total = size
            .checked_mul(e.count)
            .ok_or("element larger than memory")?;
        return reader.skip_n(Scalar::U8, total);
    }
    for _ in 0..e.count {
        for p in &e.props {
            reader.skip(p.kind)?;
        }
    }
    Ok(())
}
