//! The generated meshes (`mesh::generate`): closed and outward facing where
//! they are solids, with the uv metric each generator documents, measured
//! triangle by triangle from positions and uvs alone; and the PLY round
//! trip through the reader.

use std::collections::HashMap;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

use glam::{DVec2, DVec3};
use waveglint_render::mesh::generate::{
    cutlery::Piece, laptop, tumbler, Lathe, Profile, RoundedBox, SceneAssets, Sheet,
};
use waveglint_render::mesh::{ply::load_ply, ply_write::write_ply};
use waveglint_render::shape::TriangleMesh;

/// The triangles over positions merged within 1 nm, so that seams (the
/// lathe's u = 0 and 2πR, a face meeting a band) count as shared.
fn welded(mesh: &TriangleMesh) -> Vec<[usize; 3]> {
    let mut ids: HashMap<[i64; 3], usize> = HashMap::new();
    let id: Vec<usize> = mesh
        .positions
        .iter()
        .map(|p| {
            let key = [p.x, p.y, p.z].map(|c| (c * 1e9).round() as i64);
            let next = ids.len();
            *ids.entry(key).or_insert(next)
        })
        .collect();
    mesh.triangles
        .iter()
        .map(|t| t.map(|i| id[i as usize]))
        .collect()
}

/// Every edge of the welded mesh is used by exactly two triangles, once in
/// each direction: closed, and consistently wound.
fn assert_closed(mesh: &TriangleMesh, what: &str) {
    let tris = welded(mesh);
    let mut directed: HashMap<(usize, usize), u32> = HashMap::new();
    for (t, raw) in tris.iter().zip(&mesh.triangles) {
        assert!(
            t[0] != t[1] && t[1] != t[2] && t[0] != t[2],
            "{what}: a triangle collapses when welded: {:?}",
            corners(mesh, *raw)
        );
        for k in 0..3 {
            *directed.entry((t[k], t[(k + 1) % 3])).or_default() += 1;
        }
    }
    for (&(a, b), &n) in &directed {
        assert_eq!(
            n, 1,
            "{what}: edge {a}→{b} is used {n} times in one direction"
        );
        assert_eq!(
            directed.get(&(b, a)),
            Some(&1),
            "{what}: edge {a}→{b} has no twin (a hole or a flipped triangle)"
        );
    }
}

fn corners(mesh: &TriangleMesh, t: [u32; 3]) -> [DVec3; 3] {
    t.map(|i| mesh.positions[i as usize])
}

/// Signed volume (positive when the triangles face outward) and area.
fn volume_area(mesh: &TriangleMesh) -> (f64, f64) {
    mesh.triangles.iter().fold((0.0, 0.0), |(v, a), &t| {
        let [p, q, r] = corners(mesh, t);
        (
            v + p.dot(q.cross(r)) / 6.0,
            a + 0.5 * (q - p).cross(r - p).length(),
        )
    })
}

/// Per triangle: its area, |∂p/∂u|, |∂p/∂v|, the cosine between them and
/// ∂p/∂u itself, from the linear map of its uv triangle onto its positions.
struct Metric {
    area: f64,
    su: f64,
    sv: f64,
    cos: f64,
    dpdu: DVec3,
}

fn metric(mesh: &TriangleMesh) -> Vec<Metric> {
    let uvs = mesh.uvs.as_ref().expect("generated meshes have uvs");
    mesh.triangles
        .iter()
        .map(|&t| {
            let [p0, p1, p2] = corners(mesh, t);
            let [t0, t1, t2] = t.map(|i| uvs[i as usize]);
            let (e1, e2) = (p1 - p0, p2 - p0);
            let (d1, d2) = (t1 - t0, t2 - t0);
            let det = d1.x * d2.y - d1.y * d2.x;
            assert!(det.abs() > 0.0, "a triangle with a degenerate uv image");
            let dpdu = (d2.y * e1 - d1.y * e2) / det;
            let dpdv = (d1.x * e2 - d2.x * e1) / det;
            Metric {
                area: 0.5 * e1.cross(e2).length(),
                su: dpdu.length(),
                sv: dpdv.length(),
                cos: dpdu.dot(dpdv) / (dpdu.length() * dpdv.length()),
                dpdu,
            }
        })
        .collect()
}

/// Every triangle's geometric normal agrees with its vertex normals, and
/// its uv are right-handed about it (∂p/∂u × ∂p/∂v along the normal).
fn assert_facing(mesh: &TriangleMesh, what: &str) {
    let normals = mesh
        .normals
        .as_ref()
        .expect("generated meshes have normals");
    let uvs = mesh.uvs.as_ref().unwrap();
    for &t in &mesh.triangles {
        let [p0, p1, p2] = corners(mesh, t);
        let ng = (p1 - p0).cross(p2 - p0).normalize();
        for &i in &t {
            assert!(
                normals[i as usize].dot(ng) > 0.3,
                "{what}: a vertex normal disagrees with its triangle's at {p0}"
            );
        }
        let [t0, t1, t2] = t.map(|i| uvs[i as usize]);
        let det = (t1 - t0).perp_dot(t2 - t0);
        assert!(
            det > 0.0,
            "{what}: uv wound clockwise about the normal at {p0}"
        );
    }
}

#[test]
fn lathed_sphere_is_closed_with_orthogonal_uv_along_the_profile() {
    let r = 0.05;
    let (rows, segments) = (64, 64);
    let lathe = Lathe {
        profile: Profile::start(DVec2::new(0.0, -r))
            .arc(DVec2::ZERO, PI, rows)
            .finish(),
        segments,
        reference_radius: r,
    };
    let mesh = lathe.mesh();
    assert_closed(&mesh, "sphere");
    assert_facing(&mesh, "sphere");
    let (v, a) = volume_area(&mesh);
    // Inscribed polyhedron: a little less than the sphere, by O(1/n²).
    let (v0, a0) = (4.0 / 3.0 * PI * r.powi(3), 4.0 * PI * r * r);
    assert!(v < v0 && v > 0.995 * v0, "volume {v} against {v0}");
    assert!(a < a0 && a > 0.995 * a0, "area {a} against {a0}");
    let dphi = TAU / segments as f64;
    for (m, &t) in metric(&mesh).iter().zip(&mesh.triangles) {
        // v is arc length along the profile's chords exactly.
        assert!((m.sv - 1.0).abs() < 1e-9, "|∂p/∂v| = {}", m.sv);
        // u = Rφ: |∂p/∂u| = r/R times the chord's sinc, r within the
        // triangle's radii.
        let radii = corners(&mesh, t).map(|p| p.truncate().length());
        let (lo, hi) = (
            radii.iter().copied().fold(f64::MAX, f64::min),
            radii.iter().copied().fold(0.0, f64::max),
        );
        let sinc = (0.5 * dphi).sin() / (0.5 * dphi);
        assert!(
            m.su * r >= lo * sinc - 1e-12 && m.su * r <= hi + 1e-12,
            "|∂p/∂u| = {} outside r/R ∈ [{}, {}]",
            m.su,
            lo / r,
            hi / r
        );
        // A triangle's meridian edge and circle edge meet at angle Δφ/2
        // from a right one at most (the chord is tangent at the mid angle).
        assert!(m.cos.abs() <= (0.5 * dphi).sin() + 1e-9, "cos = {}", m.cos);
    }
}

#[test]
fn tumbler_is_closed_and_its_body_has_exact_uv_along_the_circumference() {
    let mesh = tumbler::mesh();
    assert_closed(&mesh, "tumbler");
    assert_facing(&mesh, "tumbler");
    let (v, _) = volume_area(&mesh);
    // Between the wall and base alone and the solid cylinder.
    let (r, h) = (tumbler::RADIUS, tumbler::HEIGHT);
    let shell = PI * r * r * tumbler::BASE + TAU * (r - tumbler::WALL) * tumbler::WALL * h;
    assert!(v > 0.8 * shell && v < PI * r * r * h, "volume {v}");
    let mut body_area = 0.0;
    for (m, &t) in metric(&mesh).iter().zip(&mesh.triangles) {
        let p = corners(&mesh, t);
        assert!((m.sv - 1.0).abs() < 1e-9);
        assert!(m.su <= 1.0 + 1e-9, "nowhere wider than the body");
        let on_body = p.iter().all(|q| {
            (q.truncate().length() - r).abs() < 1e-9 && q.z >= 0.004 - 1e-12 && q.z <= h + 1e-12
        });
        if on_body {
            body_area += m.area;
            // Length and area preserving to the chord's sinc (256 steps).
            assert!((m.su - 1.0).abs() < 1e-4, "|∂p/∂u| = {} on the body", m.su);
            assert!(m.cos.abs() < 1e-9);
            // u runs around the body: horizontal, counter-clockwise seen
            // from above (brushed grooves along x follow the circumference).
            let c = (p[0] + p[1] + p[2]) / 3.0;
            let around = DVec3::new(-c.y, c.x, 0.0).normalize();
            assert!(m.dpdu.z.abs() < 1e-9 && m.dpdu.normalize().dot(around) > 0.999);
        }
    }
    let body = TAU * r * (h - 0.004);
    assert!(
        (body_area - body).abs() < 0.01 * body,
        "the body's exact triangles cover {body_area} m² of its {body} m²"
    );
}

#[test]
fn rounded_box_is_closed_with_the_volume_and_area_of_a_grown_box() {
    let b = RoundedBox {
        size: DVec3::new(0.30, 0.21, 0.015),
        radius: 0.004,
        step: 0.01,
        arc_segments: 8,
    };
    let mesh = b.mesh().unwrap();
    assert_closed(&mesh, "rounded box");
    assert_facing(&mesh, "rounded box");
    // Steiner's formula for a box (A, B, C) grown by a ball of radius ρ.
    let rho = b.radius;
    let [x, y, z] = (b.size - DVec3::splat(2.0 * rho)).to_array();
    let v0 = x * y * z
        + 2.0 * (x * y + y * z + z * x) * rho
        + PI * rho * rho * (x + y + z)
        + 4.0 / 3.0 * PI * rho.powi(3);
    let a0 = 2.0 * (x * y + y * z + z * x) + TAU * rho * (x + y + z) + 4.0 * PI * rho * rho;
    let (v, a) = volume_area(&mesh);
    assert!(v < v0 && v > 0.999 * v0, "volume {v} against {v0}");
    assert!(a < a0 && a > 0.999 * a0, "area {a} against {a0}");
    let dphi = FRAC_PI_2 / b.arc_segments as f64;
    let mut distorted = 0.0;
    for m in metric(&mesh) {
        assert!((m.sv - 1.0).abs() < 1e-9, "|∂p/∂v| = {}", m.sv);
        assert!(m.su <= 1.0 + 1e-9);
        assert!(m.cos.abs() <= (0.5 * dphi).sin() + 1e-9, "cos = {}", m.cos);
        if (m.su - 1.0).abs() > 1e-3 || m.cos.abs() > 1e-6 {
            distorted += m.area;
        }
    }
    // Only the eight corners' patches depart from exact lengths: at most
    // the area of their eighth spheres and of the corner columns.
    let corners = 4.0 * PI * rho * rho + TAU * rho * z;
    assert!(
        distorted <= corners * 1.001,
        "{distorted} m² distorted, corners {corners} m²"
    );
}

#[test]
fn cutlery_pieces_are_closed_with_uv_lengths_within_two_percent() {
    for piece in Piece::ALL {
        let mesh = piece.mesh().unwrap();
        let what = piece.name();
        assert_closed(&mesh, what);
        assert_facing(&mesh, what);
        let (v, a) = volume_area(&mesh);
        // A sheet: volume = one face's area × thickness, and the faces are
        // most of the area (less than all: the walls add some).
        let t = piece.sheet().thickness;
        assert!(
            v > 0.3 * a * t && v < 0.5 * a * t,
            "{what}: volume {v}, area {a}"
        );
        let (mut total, mut worst_su, mut worst_sv, mut worst_cos) = (0.0, 0.0f64, 0.0f64, 0.0f64);
        for m in metric(&mesh) {
            total += m.area;
            worst_su = worst_su.max((m.su - 1.0).abs());
            worst_sv = worst_sv.max((m.sv - 1.0).abs());
            worst_cos = worst_cos.max(m.cos.abs());
        }
        eprintln!("{what}: {} triangles, area {total:.5} m²; worst |∂p/∂u| − 1 = {worst_su:.4}, |∂p/∂v| − 1 = {worst_sv:.4}, cos = {worst_cos:.4}", mesh.triangles.len());
        assert!(
            worst_su < 0.02 && worst_sv < 0.02 && worst_cos < 0.02,
            "{what}"
        );
    }
}

#[test]
fn ply_round_trip_through_the_reader() {
    let dir = tempfile::tempdir().unwrap();
    for (name, mesh) in [
        ("base.ply", laptop::base().unwrap()),
        ("fork.ply", Piece::Fork.mesh().unwrap()),
    ] {
        let path = dir.path().join(name);
        write_ply(&path, &mesh).unwrap();
        let back = load_ply(&path).unwrap();
        assert_eq!(back.triangles, mesh.triangles);
        let close = |a: DVec3, b: DVec3| {
            (a - b).abs().max_element() <= 1e-7 * b.abs().max_element() + 1e-12
        };
        assert!(back
            .positions
            .iter()
            .zip(&mesh.positions)
            .all(|(&a, &b)| close(a, b)));
        let (n0, n1) = (
            mesh.normals.as_ref().unwrap(),
            back.normals.as_ref().unwrap(),
        );
        assert!(n1.iter().zip(n0).all(|(&a, &b)| close(a, b)));
        let (u0, u1) = (mesh.uvs.as_ref().unwrap(), back.uvs.as_ref().unwrap());
        assert!(u1
            .iter()
            .zip(u0)
            .all(|(&a, &b)| (a - b).abs().max_element() <= 1e-7 * b.abs().max_element() + 1e-12));
        // No temporary file left beside it.
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert!(names.iter().all(|n| !n.to_string_lossy().ends_with(".tmp")));
    }
}

#[test]
fn scene_assets_are_written_and_load() {
    let dir = tempfile::tempdir().unwrap();
    let files = SceneAssets::Tumbler
        .write(&dir.path().join("made"))
        .unwrap();
    let names: Vec<String> = files
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into())
        .collect();
    assert_eq!(names, ["tumbler.ply", "studio.exr"]);
    assert!(load_ply(&files[0]).unwrap().triangles.len() > 1000);
    assert!("plate"
        .parse::<SceneAssets>()
        .unwrap_err()
        .contains("cutlery, laptop or tumbler"));
}

#[test]
fn bad_generator_parameters_are_refused() {
    let b = RoundedBox {
        size: DVec3::new(0.1, 0.1, 0.01),
        radius: 0.006,
        step: 0.01,
        arc_segments: 4,
    };
    assert!(b.mesh().unwrap_err().to_string().contains("radius"));
    // Refused before allocating: a billion vertices.
    let tiny = RoundedBox {
        radius: 0.004,
        step: 1e-7,
        ..b
    };
    assert!(tiny.mesh().unwrap_err().to_string().contains("vertices"));
    let sheet = Sheet {
        xs: vec![0.0, 0.0],
        strips: vec![vec![(0.0, 1.0); 2]],
        angles: vec![0.0; 2],
        thickness: 0.001,
    };
    assert!(sheet.mesh().is_err());
    let overlapping = Sheet {
        xs: vec![0.0, 1.0],
        strips: vec![vec![(0.0, 1.0); 2], vec![(0.5, 2.0); 2]],
        angles: vec![0.0; 2],
        thickness: 0.001,
    };
    assert!(overlapping
        .mesh()
        .unwrap_err()
        .to_string()
        .contains("overlaps"));
}
