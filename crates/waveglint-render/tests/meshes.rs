//! OBJ and PLY loading, on small files written to a temporary directory.

use std::path::PathBuf;

use glam::{DVec2, DVec3};
use waveglint_render::mesh::obj::load_obj;
use waveglint_render::mesh::ply::load_ply;
use waveglint_render::shape::Shape;
use waveglint_render::{Error, Ray};

/// Writes `bytes` as `name` in a fresh temporary directory (kept alive by
/// the returned guard).
fn write(name: &str, bytes: &[u8]) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join(name);
    std::fs::write(&path, bytes).unwrap();
    (dir, path)
}

/// The message of an `Error::Mesh`, failing on any other result.
#[track_caller]
fn mesh_error<T: std::fmt::Debug>(r: Result<T, Error>) -> String {
    match r {
        Err(Error::Mesh { message, .. }) => message,
        other => panic!("expected Error::Mesh, got {other:?}"),
    }
}

fn v(x: f64, y: f64, z: f64) -> DVec3 {
    DVec3::new(x, y, z)
}

// ---- OBJ ------------------------------------------------------------------

#[test]
fn obj_quad_without_uvs_or_normals() {
    let (_d, path) = write(
        "quad.obj",
        b"# a unit quad\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n",
    );
    let m = load_obj(&path).unwrap();
    assert_eq!(
        m.positions,
        vec![v(0., 0., 0.), v(1., 0., 0.), v(1., 1., 0.), v(0., 1., 0.)]
    );
    assert_eq!(m.triangles, vec![[0, 1, 2], [0, 2, 3]]);
    assert!(m.uvs.is_none() && m.normals.is_none());
    assert!(!m.flip_normals);
}

#[test]
fn obj_with_uvs_and_normals_and_two_objects() {
    let text = "\
mtllib missing.mtl
o first
v 0 0 0
v 1 0 0
v 0 1 0
vt 0 0
vt 1 0
vt 0 0.25
vn 0 0 1
f 1/1/1 2/2/1 3/3/1
o second
v 0 0 1
v 1 0 1
v 0 1 1
vt 0.5 0.5
vn 0 0 -1
f 4/4/2 6/4/2 5/4/2
";
    let (_d, path) = write("two.obj", text.as_bytes());
    let m = load_obj(&path).unwrap();
    assert_eq!(m.positions.len(), 6);
    assert_eq!(m.positions[4], v(0., 1., 1.));
    assert_eq!(m.triangles, vec![[0, 1, 2], [3, 4, 5]]);
    let uvs = m.uvs.as_ref().unwrap();
    // The v axis is kept as in the file.
    assert_eq!(uvs[2], DVec2::new(0.0, 0.25));
    assert_eq!(uvs[5], DVec2::new(0.5, 0.5));
    let normals = m.normals.as_ref().unwrap();
    assert_eq!(normals[0], v(0., 0., 1.));
    assert_eq!(normals[3], v(0., 0., -1.));
}

#[test]
fn obj_uvs_dropped_unless_every_model_has_them() {
    let text = "\
o a
v 0 0 0
v 1 0 0
v 0 1 0
vt 0 0
f 1/1 2/1 3/1
o b
v 5 0 0
v 6 0 0
v 5 1 0
f 4 5 6
";
    let (_d, path) = write("mixed.obj", text.as_bytes());
    let m = load_obj(&path).unwrap();
    assert_eq!(m.triangles.len(), 2);
    assert!(m.uvs.is_none());
}

#[test]
fn obj_errors() {
    let (_d, path) = write("bad.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
    let msg = mesh_error(load_obj(&path));
    assert!(msg.contains("out of bounds"), "{msg}");
    match load_obj(&path.with_file_name("absent.obj")) {
        Err(Error::Io { .. }) => {}
        other => panic!("expected Error::Io, got {other:?}"),
    }
}

// ---- PLY ------------------------------------------------------------------

#[test]
fn ply_ascii_with_uvs_normals_and_a_quad() {
    let text = "\
ply
format ascii 1.0
comment made by hand
element vertex 4
property float x
property float y
property float z
property float nx
property float ny
property float nz
property float u
property float v
element face 2
property list uchar int vertex_indices
end_header
0 0 0 0 0 1 0 0
1 0 0 0 0 1 1 0
1 1 0 0 0 1 1 1
0 1 0.5 0 0 1 0 1
4 0 1 2 3
3 3 2 1
";
    let (_d, path) = write("quad.ply", text.as_bytes());
    let m = load_ply(&path).unwrap();
    assert_eq!(m.positions[3], v(0., 1., 0.5));
    assert_eq!(m.triangles, vec![[0, 1, 2], [0, 2, 3], [3, 2, 1]]);
    assert_eq!(m.normals.as_ref().unwrap()[1], v(0., 0., 1.));
    assert_eq!(m.uvs.as_ref().unwrap()[2], DVec2::new(1.0, 1.0));
}

#[test]
fn ply_ascii_st_uvs_crlf_and_skipped_parts() {
    // CRLF header, uv as (s, t), a skipped scalar and list property, and an
    // extra element before and after the faces.
    let text = "ply\r\nformat ascii 1.0\r\nelement vertex 3\r\nproperty double x\r\n\
property uchar red\r\nproperty double y\r\nproperty double z\r\nproperty list uchar float junk\r\n\
property float s\r\nproperty float t\r\nelement material 1\r\nproperty int id\r\n\
element face 1\r\nproperty uchar flags\r\nproperty list ushort uint vertex_index\r\n\
element edge 2\r\nproperty int vertex1\r\nproperty int vertex2\r\nend_header\r\n\
0 255 0 0 2 9 9 0.1 0.2\r\n1 0 0 0 0 0.3 0.4\r\n0 1 1 0 1 5 0.5 0.6\r\n7\r\n2 3 0 1 2\r\n0 1\r\n1 2\r\n";
    let (_d, path) = write("st.ply", text.as_bytes());
    let m = load_ply(&path).unwrap();
    assert_eq!(
        m.positions,
        vec![v(0., 0., 0.), v(1., 0., 0.), v(0., 1., 0.)]
    );
    assert_eq!(m.triangles, vec![[0, 1, 2]]);
    let uvs = m.uvs.unwrap();
    assert!((uvs[2] - DVec2::new(0.5, 0.6)).length() < 1e-7);
    assert!(m.normals.is_none());
}

/// A binary PLY: header, then vertices (f32 x y z, a skipped u8), an extra
/// element with a list, then faces (u8 count, i32 indices).
fn binary_ply(big_endian: bool, faces: &[&[i32]]) -> Vec<u8> {
    let fmt = if big_endian {
        "binary_big_endian"
    } else {
        "binary_little_endian"
    };
    let mut out = format!(
        "ply\nformat {fmt} 1.0\nelement vertex 4\nproperty float x\nproperty float y\n\
property float z\nproperty uchar quality\nelement extra 2\nproperty short a\n\
property list uchar double values\nelement face {}\nproperty list uchar int vertex_indices\n\
property float weight\nend_header\n",
        faces.len()
    )
    .into_bytes();
    let f32b = |x: f32| {
        if big_endian {
            x.to_be_bytes()
        } else {
            x.to_le_bytes()
        }
    };
    let i32b = |x: i32| {
        if big_endian {
            x.to_be_bytes()
        } else {
            x.to_le_bytes()
        }
    };
    for p in [
        [0.0f32, 0.0, 0.0],
        [2.0, 0.0, 0.0],
        [2.0, 2.0, 0.0],
        [0.0, 2.0, 0.0],
    ] {
        for c in p {
            out.extend(f32b(c));
        }
        out.push(7);
    }
    for n in [1u8, 2] {
        out.extend(if big_endian {
            5i16.to_be_bytes()
        } else {
            5i16.to_le_bytes()
        });
        out.push(n);
        for _ in 0..n {
            out.extend(if big_endian {
                1f64.to_be_bytes()
            } else {
                1f64.to_le_bytes()
            });
        }
    }
    for f in faces {
        out.push(f.len() as u8);
        for &i in *f {
            out.extend(i32b(i));
        }
        out.extend(f32b(0.5));
    }
    out
}

#[test]
fn ply_binary_little_endian_without_uvs() {
    let (_d, path) = write("le.ply", &binary_ply(false, &[&[0, 1, 2], &[0, 2, 3]]));
    let m = load_ply(&path).unwrap();
    assert_eq!(
        m.positions,
        vec![v(0., 0., 0.), v(2., 0., 0.), v(2., 2., 0.), v(0., 2., 0.)]
    );
    assert_eq!(m.triangles, vec![[0, 1, 2], [0, 2, 3]]);
    assert!(m.uvs.is_none() && m.normals.is_none());
}

#[test]
fn ply_binary_big_endian() {
    let (_d, path) = write("be.ply", &binary_ply(true, &[&[3, 2, 1, 0]]));
    let m = load_ply(&path).unwrap();
    assert_eq!(m.positions[1], v(2., 0., 0.));
    assert_eq!(m.triangles, vec![[3, 2, 1], [3, 1, 0]]);
}

#[test]
fn ply_errors() {
    // Truncated binary data.
    let full = binary_ply(false, &[&[0, 1, 2]]);
    let (_d, path) = write("cut.ply", &full[..full.len() - 6]);
    let msg = mesh_error(load_ply(&path));
    assert!(msg.contains("truncated") && msg.contains("'face'"), "{msg}");
    let (_d, path) = write("cut2.ply", &full[..full.len() - 60]);
    let msg = mesh_error(load_ply(&path));
    assert!(
        msg.contains("truncated") && msg.contains("'vertex'"),
        "{msg}"
    );

    // Index out of range, and a negative one.
    let (_d, path) = write("range.ply", &binary_ply(false, &[&[0, 1, 4]]));
    let msg = mesh_error(load_ply(&path));
    assert!(msg.contains("out of range") && msg.contains('4'), "{msg}");
    let (_d, path) = write("neg.ply", &binary_ply(false, &[&[0, -1, 2]]));
    let msg = mesh_error(load_ply(&path));
    assert!(msg.contains("out of range"), "{msg}");

    // Not a PLY file at all.
    let (_d, path) = write("obj.ply", b"v 0 0 0\n");
    let msg = mesh_error(load_ply(&path));
    assert!(msg.contains("not a PLY file"), "{msg}");

    // Bad headers.
    let cases: [(&str, &str); 5] = [
        ("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n", "end_header"),
        ("ply\nformat utf9 1.0\nend_header\n", "unknown PLY format"),
        ("ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n", "type 'quad'"),
        ("ply\nformat ascii 1.0\nproperty float x\nend_header\n", "before any element"),
        (
            "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n0 0\n",
            "x, y, z",
        ),
    ];
    for (text, want) in cases {
        let (_d, path) = write("h.ply", text.as_bytes());
        let msg = mesh_error(load_ply(&path));
        assert!(msg.contains(want), "{want:?} not in {msg:?}");
    }

    // Ascii: a bad number, and too few values.
    let head = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
    let (_d, path) = write("num.ply", format!("{head}0 zero 0\n").as_bytes());
    let msg = mesh_error(load_ply(&path));
    assert!(msg.contains("'zero' is not a number"), "{msg}");
    let (_d, path) = write("few.ply", format!("{head}0 0\n").as_bytes());
    let msg = mesh_error(load_ply(&path));
    assert!(msg.contains("truncated"), "{msg}");

    // The error names the file.
    let err = load_ply(&path).unwrap_err().to_string();
    assert!(err.contains("few.ply"), "{err}");
    match load_ply(&path.with_file_name("absent.ply")) {
        Err(Error::Io { .. }) => {}
        other => panic!("expected Error::Io, got {other:?}"),
    }
}

#[test]
fn mesh_hit_without_uvs_has_barycentric_uv() {
    let (_d, path) = write("le.ply", &binary_ply(false, &[&[0, 1, 2], &[0, 2, 3]]));
    let shape = Shape::Mesh(load_ply(&path).unwrap());
    // Triangle 0 = (0,0,0), (2,0,0), (2,2,0): p = b1 p1 + b2 p2 with
    // b1 = 0.5, b2 = 0.25 is (1.5, 0.5, 0).
    let r = Ray::new(DVec3::new(1.5, 0.5, 1.0), DVec3::new(0.0, 0.0, -1.0));
    let h = shape.intersect(0, &r, 0.0, f64::INFINITY).unwrap();
    assert!((h.uv - DVec2::new(0.5, 0.25)).length() < 1e-12, "{}", h.uv);
    assert!((h.dpdu - v(2., 0., 0.)).length() < 1e-12);
    assert!((h.dpdv - v(2., 2., 0.)).length() < 1e-12);
    assert!(shape.intersect(1, &r, 0.0, f64::INFINITY).is_none());
    assert!((shape.area() - 4.0).abs() < 1e-12);
}

/// A NaN or infinite coordinate (which both formats' number parsers read)
/// is refused, naming the vertex; it used to render silently.
#[test]
fn non_finite_vertices_are_refused() {
    let (_d, path) = write("nan.obj", b"v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n");
    let msg = mesh_error(load_obj(&path));
    assert!(msg.contains("vertex 1 has a non-finite position"), "{msg}");
    let (_d, path) = write(
        "inf.obj",
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 inf\nf 1/1 2/2 3/3\n",
    );
    let msg = mesh_error(load_obj(&path));
    assert!(msg.contains("vertex 2 has a non-finite uv"), "{msg}");
    let head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nproperty float nx\nproperty float ny\nproperty float nz\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
    let body = "0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 -inf 1\n3 0 1 2\n";
    let (_d, path) = write("inf.ply", format!("{head}{body}").as_bytes());
    let msg = mesh_error(load_ply(&path));
    assert!(msg.contains("vertex 2 has a non-finite normal"), "{msg}");
    let finite = body.replace("-inf", "0");
    let (_d, path) = write("ok.ply", format!("{head}{finite}").as_bytes());
    assert_eq!(load_ply(&path).unwrap().triangles.len(), 1);
}
