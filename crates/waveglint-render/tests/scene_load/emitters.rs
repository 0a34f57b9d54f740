//! Emitters and integrators: each type with Mitsuba 3's defaults, and
//! bad input at its line.

use super::*;

#[test]
fn point_emitters() {
    let s = load(&scene(
        r#"<emitter type="point"><point name="position" x="1" y="2" z="3"/><rgb name="intensity" value="0.5, 1, 2"/></emitter>
<emitter type="point"><transform name="to_world"><translate x="-1" y="4" z="0.5"/></transform><spectrum name="intensity" value="3"/></emitter>
<emitter type="point"><float name="intensity" value="0.25"/></emitter>
<emitter type="point"><integer name="intensity" value="2"/><point name="position" value="0, 0, 1"/></emitter>
<emitter type="point"/>"#,
    ));
    let l: Vec<PointLight> = s
        .emitters
        .iter()
        .map(|e| match e {
            Emitter::Point(p) => *p,
            other => panic!("{other:?}"),
        })
        .collect();
    assert_eq!(l.len(), 5);
    assert_eq!(l[0].position, DVec3::new(1.0, 2.0, 3.0));
    assert_eq!(l[0].intensity, DVec3::new(0.5, 1.0, 2.0));
    assert!(close(l[1].position, DVec3::new(-1.0, 4.0, 0.5)));
    assert_eq!(l[1].intensity, DVec3::splat(3.0));
    assert_eq!(l[2].position, DVec3::ZERO);
    assert_eq!(l[2].intensity, DVec3::splat(0.25));
    assert_eq!(l[3].intensity, DVec3::splat(2.0));
    assert_eq!(l[3].position, DVec3::Z);
    // Defaults: at the origin, 1 W/sr.
    assert_eq!(l[4].position, DVec3::ZERO);
    assert_eq!(l[4].intensity, DVec3::ONE);
}

#[test]
fn every_emitter_type_loads_with_mitsuba_defaults() {
    let dir = tempfile::tempdir().unwrap();
    let map = dir.path().join("sky.exr");
    waveglint_render::emitter::studio::studio(16)
        .write_exr(&map)
        .unwrap();
    let s = load(&scene(&format!(
        r#"<emitter type="spot"><transform name="to_world"><lookat origin="0, 0, 5" target="0, 0, 0"/></transform></emitter>
<emitter type="directional"><vector name="direction" x="0" y="0" z="-2"/></emitter>
<emitter type="envmap"><string name="filename" value="{}"/><float name="scale" value="3"/></emitter>
<shape type="sphere"><emitter type="area"><rgb name="radiance" value="2, 3, 4"/></emitter></shape>"#,
        map.display()
    )));
    assert_eq!(s.emitters.len(), 4);
    match &s.emitters[0] {
        Emitter::Spot(sp) => assert_eq!(
            (sp.cutoff_angle, sp.beam_width, sp.intensity),
            (20.0, 15.0, DVec3::ONE)
        ),
        other => panic!("{other:?}"),
    }
    match &s.emitters[1] {
        Emitter::Directional(d) => assert_eq!(d.direction, DVec3::new(0.0, 0.0, -1.0)),
        other => panic!("{other:?}"),
    }
    match &s.emitters[2] {
        Emitter::Envmap(e) => assert_eq!((e.map.width, e.map.height, e.scale), (16, 8, 3.0)),
        other => panic!("{other:?}"),
    }
    match &s.emitters[3] {
        Emitter::Area(a) => assert_eq!((a.shape, a.radiance), (0, DVec3::new(2.0, 3.0, 4.0))),
        other => panic!("{other:?}"),
    }
    assert_eq!(s.shape_emitter, vec![Some(3)]);
    // An emitting shape without a bsdf is black, as in Mitsuba.
    match &s.materials[s.shape_material[0]].bsdf {
        Bsdf::Diffuse(d) => assert_eq!(d.reflectance, DVec3::ZERO.into()),
        other => panic!("{other:?}"),
    }
}

#[test]
fn bad_emitters_and_integrators_are_errors_at_their_line() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, w: usize, h: usize, value: f32| {
        let p = dir.path().join(name);
        waveglint::image::write_rgb_exr(&p, w, h, &vec![[value, 1.0, 1.0]; w * h]).unwrap();
        p
    };
    let square = write("square.exr", 8, 8, 1.0);
    let nan = write("nan.exr", 8, 4, f32::NAN);
    let negative = write("negative.exr", 8, 4, -1.0);
    let missing = dir.path().join("missing.exr");
    let envmap = |p: &Path| {
        format!(
            "<emitter type=\"envmap\">\n<string name=\"filename\" value=\"{}\"/>\n</emitter>",
            p.display()
        )
    };
    for (path, part) in [
        (&missing, "missing.exr"),
        (&square, "width = 2 × height"),
        (&nan, "must be finite and non-negative"),
        (&negative, "must be finite and non-negative"),
    ] {
        fails_at(
            &scene(&envmap(path)),
            "type=\"envmap\"",
            &["<emitter type=\"envmap\">", part],
        );
    }
    let good = write("good.exr", 8, 4, 1.0);
    fails_at(
        &scene(&envmap(&good).replace(
            "</emitter>",
            "<float name=\"scale\" value=\"1e21\"/>\n</emitter>",
        )),
        "type=\"envmap\"",
        &["scale = 1e21 is not a number from 0 to 1e20"],
    );
    // An area emitter on a shape that cannot be sampled uniformly in area.
    fails_at(
        &scene("<shape type=\"sphere\">\n<transform name=\"to_world\"><scale x=\"1\" y=\"2\" z=\"1\"/></transform>\n<emitter type=\"area\"/>\n</shape>"),
        "type=\"area\"",
        &["<emitter type=\"area\">", "ellipsoid"],
    );
    fails_at(
        &scene("<shape type=\"disk\">\n<emitter type=\"area\">\n<rgb name=\"radiance\" value=\"1, -1, 1\"/>\n</emitter>\n</shape>"),
        "type=\"area\"",
        &["<emitter type=\"area\">", "radiance", "components from 0 to 1e20"],
    );
    // Light past 1e20 overflowed the float32 image to inf (1e39 did).
    fails_at(
        &scene("<shape type=\"disk\">\n<emitter type=\"area\">\n<rgb name=\"radiance\" value=\"1e39\"/>\n</emitter>\n</shape>"),
        "type=\"area\"",
        &["<emitter type=\"area\">", "radiance", "components from 0 to 1e20"],
    );
    fails_at(
        &scene("<emitter type=\"point\">\n<float name=\"intensity\" value=\"2e20\"/>\n</emitter>"),
        "type=\"point\"",
        &["intensity", "components from 0 to 1e20"],
    );
    fails_at(
        &scene("<emitter type=\"spot\">\n<float name=\"beam_width\" value=\"30\"/>\n</emitter>"),
        "type=\"spot\"",
        &["beam_width = 30"],
    );
    fails_at(
        &scene("<emitter type=\"constant\"/>\n<emitter type=\"constant\"><float name=\"radiance\" value=\"2\"/></emitter>"),
        "value=\"2\"",
        &["a second environment emitter"],
    );
    // Bad values at the element; an unknown parameter at its own line.
    for (body, at, part) in [
        (
            "<integer name=\"max_depth\" value=\"-2\"/>",
            "type=\"path\"",
            "max_depth = -2",
        ),
        (
            "<integer name=\"rr_depth\" value=\"0\"/>",
            "type=\"path\"",
            "rr_depth = 0",
        ),
        (
            "<integer name=\"samples\" value=\"3\"/>",
            "\"samples\"",
            "unknown parameter \"samples\"",
        ),
    ] {
        fails_at(
            &scene(&format!(
                "<integrator type=\"path\">\n{body}\n</integrator>"
            )),
            at,
            &["<integrator type=\"path\">", part],
        );
    }
    fails_at(
        &scene("<integrator type=\"path\">\n<sampler type=\"independent\"/>\n</integrator>"),
        "<sampler",
        &["not allowed inside an integrator"],
    );
}
