//! Shapes: the analytic ones hit where they are, and OBJ and PLY meshes.

use super::*;

#[test]
fn analytic_shapes_are_hit_where_they_are() {
    let s = load(&scene(
        r#"<shape type="rectangle"><transform name="to_world"><scale value="2"/><translate z="1"/></transform></shape>
<shape type="disk"><transform name="to_world"><scale value="0.5"/><translate x="10"/></transform></shape>
<shape type="sphere"><point name="center" x="0" y="20" z="0"/><float name="radius" value="2"/></shape>
<shape type="cylinder"><point name="p0" x="-20" y="0" z="0"/><point name="p1" x="-20" y="0" z="2"/><float name="radius" value="0.5"/></shape>
<shape type="sphere"><transform name="to_world"><translate y="-20"/></transform></shape>
<shape type="rectangle"><boolean name="flip_normals" value="true"/><transform name="to_world"><translate y="40"/></transform></shape>"#,
    ));
    assert_eq!(s.accel.shapes().len(), 6);
    // No bsdf: diffuse 0.5, one material each.
    assert_eq!(s.shape_material.len(), 6);
    for i in 0..6 {
        match &material(&s, i).bsdf {
            Bsdf::Diffuse(d) => assert_eq!(d.reflectance, DVec3::splat(0.5).into()),
            other => panic!("shape {i}: {other:?}"),
        }
        assert!(!material(&s, i).two_sided);
    }
    let down = DVec3::NEG_Z;

    // Rectangle [-2, 2]² at z = 1; uv = ((x/2 + 1)/2, (y/2 + 1)/2).
    let h = hit(&s, DVec3::new(1.0, -1.0, 5.0), down);
    assert_eq!(h.shape, 0);
    assert!((h.t - 4.0).abs() < 1e-12);
    assert!((h.uv - DVec2::new(0.75, 0.25)).abs().max_element() < 1e-12);
    assert!(close(h.ng, DVec3::Z));
    // Outside it: the ray passes by.
    assert!(s
        .accel
        .intersect(
            &Ray::new(DVec3::new(2.1, 0.0, 5.0), down),
            0.0,
            f64::INFINITY
        )
        .is_none());

    // Disk of radius 0.5 at x = 10: uv = (r, φ/2π).
    let h = hit(&s, DVec3::new(10.25, 0.0, 5.0), down);
    assert_eq!(h.shape, 1);
    assert!((h.t - 5.0).abs() < 1e-12);
    assert!(
        (h.uv - DVec2::new(0.5, 0.0)).abs().max_element() < 1e-9,
        "{}",
        h.uv
    );
    assert!(s
        .accel
        .intersect(
            &Ray::new(DVec3::new(10.6, 0.0, 5.0), down),
            0.0,
            f64::INFINITY
        )
        .is_none());

    // Sphere of radius 2 at (0, 20, 0): top at z = 2.
    let h = hit(&s, DVec3::new(0.0, 20.0, 10.0), down);
    assert_eq!(h.shape, 2);
    assert!((h.t - 8.0).abs() < 1e-9);
    assert!(close(h.ng, DVec3::Z));

    // Cylinder of radius 0.5 along z at x = −20, from a ray along −x.
    let h = hit(&s, DVec3::new(-15.0, 0.0, 1.5), DVec3::NEG_X);
    assert_eq!(h.shape, 3);
    assert!((h.t - 4.5).abs() < 1e-9);
    assert!((h.uv.y - 0.75).abs() < 1e-9, "{}", h.uv);
    assert!(close(h.ng, DVec3::X));
    // Above its end: a miss (an open tube of height 2).
    assert!(s
        .accel
        .intersect(
            &Ray::new(DVec3::new(-15.0, 0.0, 2.5), DVec3::NEG_X),
            0.0,
            f64::INFINITY
        )
        .is_none());

    // Unit sphere by default, moved by to_world.
    let h = hit(&s, DVec3::new(0.0, -20.0, 10.0), down);
    assert_eq!(h.shape, 4);
    assert!((h.t - 9.0).abs() < 1e-9);

    // flip_normals turns the rectangle's normal to −z.
    let h = hit(&s, DVec3::new(0.0, 40.0, 5.0), down);
    assert_eq!(h.shape, 5);
    assert!(close(h.ng, DVec3::NEG_Z));
}

/// The unit quad [0,1]² in z = 0 as OBJ and PLY, with and without uv
/// (uv = (1 − x, y) where given, so that it differs from position).
#[test]
fn obj_and_ply_meshes_with_and_without_uv() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &str| std::fs::write(dir.path().join(name), text).unwrap();
    write(
        "plain.obj",
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n",
    );
    write(
        "uv.obj",
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 1 0\nvt 0 0\nvt 0 1\nvt 1 1\nf 1/1 2/2 3/3 4/4\n",
    );
    let ply_header = |uv: bool| {
        format!(
            "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n{}element face 1\nproperty list uchar int vertex_indices\nend_header\n",
            if uv { "property float u\nproperty float v\n" } else { "" }
        )
    };
    write(
        "plain.ply",
        &format!(
            "{}0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n",
            ply_header(false)
        ),
    );
    write(
        "uv.ply",
        &format!(
            "{}0 0 0 1 0\n1 0 0 0 0\n1 1 0 0 1\n0 1 0 1 1\n4 0 1 2 3\n",
            ply_header(true)
        ),
    );
    let xml = scene(
        r#"<shape type="obj"><string name="filename" value="plain.obj"/></shape>
<shape type="obj"><string name="filename" value="uv.obj"/><transform name="to_world"><translate x="10"/></transform></shape>
<shape type="ply"><string name="filename" value="plain.ply"/><transform name="to_world"><translate x="20"/></transform></shape>
<shape type="ply"><string name="filename" value="uv.ply"/><boolean name="face_normals" value="true"/><transform name="to_world"><translate x="30"/></transform></shape>"#,
    );
    // Relative file names resolve against the scene file's folder.
    let s = Scene::from_str(&xml, &dir.path().join(FILE), &[]).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.accel.shapes().len(), 4);
    let down = DVec3::NEG_Z;
    for (k, with_uv) in [(0, false), (1, true), (2, false), (3, true)] {
        let x0 = 10.0 * k as f64;
        // (0.75, 0.25) lies in the first triangle (0, 1, 2).
        let h = hit(&s, DVec3::new(x0 + 0.75, 0.25, 1.0), down);
        assert_eq!(h.shape, k);
        assert!((h.t - 1.0).abs() < 1e-12);
        assert!((h.p - DVec3::new(x0 + 0.75, 0.25, 0.0)).length() < 1e-12);
        let want = if with_uv {
            DVec2::new(0.25, 0.25)
        } else {
            // Barycentrics (b1, b2) of p = b1 (1,0) + b2 (1,1).
            DVec2::new(0.5, 0.25)
        };
        assert!(
            (h.uv - want).abs().max_element() < 1e-9,
            "shape {k}: uv {}, expected {want}",
            h.uv
        );
        // (0.25, 0.75) lies in the second triangle (0, 2, 3).
        let h = hit(&s, DVec3::new(x0 + 0.25, 0.75, 1.0), down);
        let want = if with_uv {
            DVec2::new(0.75, 0.75)
        } else {
            DVec2::new(0.25, 0.5)
        };
        assert!(
            (h.uv - want).abs().max_element() < 1e-9,
            "shape {k}: uv {}, expected {want}",
            h.uv
        );
    }
}
