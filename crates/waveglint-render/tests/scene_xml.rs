//! The scene XML parser against hand-computed values and error messages.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use glam::{DMat4, DVec3, DVec4};
use waveglint_render::scene::transform;
use waveglint_render::scene::xml::{parse_file, parse_str, Element, Spectrum, Value};
use waveglint_render::Error;

/// The name parse_str is given for in-memory scenes.
const FILE: &str = "/virtual/scene.xml";

fn parse(xml: &str) -> Element {
    parse_str(xml, Path::new(FILE), &[]).unwrap_or_else(|e| panic!("{e}"))
}

fn parse_with(xml: &str, defaults: &[(&str, &str)]) -> Element {
    let defaults: Vec<(String, String)> = defaults
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    parse_str(xml, Path::new(FILE), &defaults).unwrap_or_else(|e| panic!("{e}"))
}

/// The message of a parse that must fail.
fn parse_err(xml: &str) -> String {
    match parse_str(xml, Path::new(FILE), &[]) {
        Ok(_) => panic!("parsed but should not have:\n{xml}"),
        Err(e) => e.to_string(),
    }
}

/// Asserts `message` is at `line` of FILE and mentions every one of `parts`.
fn assert_at(message: &str, line: u32, parts: &[&str]) {
    let prefix = format!("{FILE}:{line}: ");
    assert!(
        message.starts_with(&prefix),
        "expected {prefix:?} at the start of: {message}"
    );
    for part in parts {
        assert!(message.contains(part), "expected {part:?} in: {message}");
    }
}

fn value<'a>(e: &'a Element, name: &str) -> &'a Value {
    &e.property(name)
        .unwrap_or_else(|| panic!("no property {name}"))
        .value
}

fn assert_mat(actual: DMat4, expected: DMat4) {
    assert!(
        actual.abs_diff_eq(expected, 1e-12),
        "got {actual:?}, expected {expected:?}"
    );
}

/// A 4×4 matrix from its rows, written as one reads them.
fn rows(r: [[f64; 4]; 4]) -> DMat4 {
    DMat4::from_cols_array_2d(&r).transpose()
}

/// The `to_world` of a scene whose only element is `<transform>` with `ops`.
fn transform_of(ops: &str) -> DMat4 {
    let xml = format!(
        "<scene version=\"3.0.0\">\n<shape type=\"sphere\">\n<transform name=\"to_world\">\n{ops}\n</transform>\n</shape>\n</scene>"
    );
    parse(&xml).children[0].transform("to_world").unwrap()
}

#[test]
fn every_property_kind_parses() {
    let scene = parse(
        r#"<scene version="3.0.0">
    <integer name="i" value="-42"/>
    <float name="f" value="2.5e-1"/>
    <boolean name="b" value="true"/>
    <boolean name="nb" value="False"/>
    <string name="s" value="hello world"/>
    <rgb name="c" value="0.1, 0.2 0.3"/>
    <rgb name="c2" value="0.1 0.2 0.3"/>
    <rgb name="grey" value="0.5"/>
    <spectrum name="k" value="0.75"/>
    <spectrum name="ks" value="400:0.1, 500:0.2 600:0.4"/>
    <point name="p" x="1" z="3"/>
    <point name="pv" value="1, 2, 3"/>
    <vector name="v" y="-1"/>
    <vector name="vv" value="4 5 6"/>
</scene>"#,
    );
    assert_eq!(scene.tag, "scene");
    assert_eq!(scene.plugin, "");
    assert_eq!(scene.line, 1);
    assert_eq!(value(&scene, "i"), &Value::Integer(-42));
    assert_eq!(value(&scene, "f"), &Value::Float(0.25));
    assert_eq!(value(&scene, "b"), &Value::Boolean(true));
    assert_eq!(value(&scene, "nb"), &Value::Boolean(false));
    assert_eq!(value(&scene, "s"), &Value::String("hello world".into()));
    assert_eq!(value(&scene, "c"), &Value::Rgb(DVec3::new(0.1, 0.2, 0.3)));
    assert_eq!(value(&scene, "c2"), &Value::Rgb(DVec3::new(0.1, 0.2, 0.3)));
    assert_eq!(value(&scene, "grey"), &Value::Rgb(DVec3::splat(0.5)));
    assert_eq!(
        value(&scene, "k"),
        &Value::Spectrum(Spectrum::Constant(0.75))
    );
    assert_eq!(
        value(&scene, "ks"),
        &Value::Spectrum(Spectrum::Samples(vec![
            (400.0, 0.1),
            (500.0, 0.2),
            (600.0, 0.4)
        ]))
    );
    assert_eq!(value(&scene, "p"), &Value::Point(DVec3::new(1.0, 0.0, 3.0)));
    assert_eq!(
        value(&scene, "pv"),
        &Value::Point(DVec3::new(1.0, 2.0, 3.0))
    );
    assert_eq!(
        value(&scene, "v"),
        &Value::Vector(DVec3::new(0.0, -1.0, 0.0))
    );
    assert_eq!(
        value(&scene, "vv"),
        &Value::Vector(DVec3::new(4.0, 5.0, 6.0))
    );
    // Properties keep their own lines.
    assert_eq!(scene.property("i").unwrap().line, 2);
    assert_eq!(scene.property("vv").unwrap().line, 15);
    assert_eq!(scene.properties.len(), 14);
}

#[test]
fn typed_getters_convert_and_default() {
    let scene = parse(
        r#"<scene version="3.0.0">
    <bsdf type="wave">
        <integer name="n" value="3"/>
        <float name="x" value="1.5"/>
        <spectrum name="k" value="0.25"/>
        <spectrum name="ks" value="400:1, 500:3"/>
        <string name="mesh" value="meshes/a.obj"/>
        <string name="abs" value="/data/b.obj"/>
        <boolean name="flag" value="true"/>
        <point name="p" value="1 2 3"/>
        <vector name="v" value="0 0 1"/>
        <rgb name="c" value="0.1 0.2 0.3"/>
    </bsdf>
</scene>"#,
    );
    let b = &scene.children[0];
    assert_eq!(b.float("x").unwrap(), Some(1.5));
    assert_eq!(b.float("n").unwrap(), Some(3.0));
    assert_eq!(b.float("missing").unwrap(), None);
    assert_eq!(b.float_or("missing", 7.0).unwrap(), 7.0);
    assert_eq!(b.integer_or("n", 0).unwrap(), 3);
    assert_eq!(b.integer_or("missing", 9).unwrap(), 9);
    assert!(b.boolean_or("flag", false).unwrap());
    assert!(!b.boolean_or("missing", false).unwrap());
    assert_eq!(b.string("mesh").unwrap(), Some("meshes/a.obj"));
    assert_eq!(b.string_or("missing", "dflt").unwrap(), "dflt");
    assert_eq!(b.rgb("c").unwrap(), Some(DVec3::new(0.1, 0.2, 0.3)));
    assert_eq!(b.rgb("x").unwrap(), Some(DVec3::splat(1.5)));
    assert_eq!(b.rgb("n").unwrap(), Some(DVec3::splat(3.0)));
    assert_eq!(b.rgb("k").unwrap(), Some(DVec3::splat(0.25)));
    assert_eq!(b.rgb("missing").unwrap(), None);
    assert_eq!(b.spectrum("k").unwrap(), Some(Spectrum::Constant(0.25)));
    assert_eq!(b.spectrum("x").unwrap(), Some(Spectrum::Constant(1.5)));
    assert_eq!(b.spectrum("n").unwrap(), Some(Spectrum::Constant(3.0)));
    assert_eq!(
        b.spectrum("ks").unwrap(),
        Some(Spectrum::Samples(vec![(400.0, 1.0), (500.0, 3.0)]))
    );
    assert_eq!(
        b.point_or("p", DVec3::ZERO).unwrap(),
        DVec3::new(1.0, 2.0, 3.0)
    );
    assert_eq!(b.point_or("missing", DVec3::ONE).unwrap(), DVec3::ONE);
    assert_eq!(b.vector_or("v", DVec3::ZERO).unwrap(), DVec3::Z);
    assert_eq!(b.vector_or("missing", DVec3::X).unwrap(), DVec3::X);
    assert_eq!(b.transform("missing").unwrap(), DMat4::IDENTITY);
    assert_eq!(
        b.path("mesh").unwrap(),
        Some(PathBuf::from("/virtual/meshes/a.obj"))
    );
    assert_eq!(b.path("abs").unwrap(), Some(PathBuf::from("/data/b.obj")));
    assert_eq!(b.path("missing").unwrap(), None);
    b.check_known(&["n", "x", "k", "ks", "mesh", "abs", "flag", "p", "v", "c"])
        .unwrap();
}

#[test]
fn getter_errors_name_the_parameter_and_its_line() {
    let scene = parse(
        r#"<scene version="3.0.0">
    <bsdf type="wave">
        <string name="coherence" value="abc"/>
        <float name="count" value="2.5"/>
        <rgb name="c" value="1 0 0"/>
        <point name="p" value="1 2 3"/>
    </bsdf>
</scene>"#,
    );
    let b = &scene.children[0];
    let e = b.float("coherence").unwrap_err().to_string();
    assert_eq!(
        e,
        format!(
            "{FILE}:3: <bsdf type=\"wave\">: parameter \"coherence\" must be a float, found string \"abc\""
        )
    );
    assert_at(
        &b.integer_or("count", 1).unwrap_err().to_string(),
        4,
        &["\"count\"", "integer", "float 2.5"],
    );
    assert_at(
        &b.boolean_or("count", true).unwrap_err().to_string(),
        4,
        &["\"count\"", "boolean"],
    );
    assert_at(
        &b.string("count").unwrap_err().to_string(),
        4,
        &["\"count\"", "string"],
    );
    assert_at(
        &b.spectrum("c").unwrap_err().to_string(),
        5,
        &["\"c\"", "spectrum", "rgb (1, 0, 0)"],
    );
    assert_at(
        &b.vector_or("p", DVec3::ZERO).unwrap_err().to_string(),
        6,
        &["\"p\"", "vector", "point (1, 2, 3)"],
    );
    assert_at(
        &b.point_or("c", DVec3::ZERO).unwrap_err().to_string(),
        5,
        &["\"c\"", "point"],
    );
    assert_at(
        &b.transform("p").unwrap_err().to_string(),
        6,
        &["\"p\"", "transform"],
    );
    assert_at(&b.rgb("p").unwrap_err().to_string(), 6, &["\"p\"", "rgb"]);
    assert_at(
        &b.path("count").unwrap_err().to_string(),
        4,
        &["\"count\"", "string"],
    );
}

#[test]
fn check_known_names_the_typo() {
    let scene = parse(
        r#"<scene version="3.0.0">
    <bsdf type="wave">
        <float name="coherence" value="1"/>
        <float name="coherance" value="2"/>
    </bsdf>
</scene>"#,
    );
    let e = scene.children[0]
        .check_known(&["coherence", "alpha"])
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        format!(
            "{FILE}:4: <bsdf type=\"wave\">: unknown parameter \"coherance\"; expected one of: coherence, alpha"
        )
    );
}

#[test]
fn element_error_labels_tag_and_plugin() {
    let scene =
        parse("<scene version=\"3.0.0\">\n\n<film type=\"hdrfilm\"/>\n<sampler/>\n</scene>");
    match scene.children[0].error("too small") {
        Error::Scene {
            file,
            line,
            message,
        } => {
            assert_eq!(file, PathBuf::from(FILE));
            assert_eq!(line, 3);
            assert_eq!(message, "<film type=\"hdrfilm\">: too small");
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(
        scene.children[1].error("bad").to_string(),
        format!("{FILE}:4: <sampler>: bad")
    );
    assert_eq!(
        scene.error("empty").to_string(),
        format!("{FILE}:1: <scene>: empty")
    );
}

#[test]
fn spectrum_eval_interpolates_and_clamps() {
    let s = Spectrum::Samples(vec![(400.0, 1.0), (500.0, 3.0), (600.0, 2.0)]);
    assert_eq!(s.eval(300.0), 1.0);
    assert_eq!(s.eval(400.0), 1.0);
    assert_eq!(s.eval(450.0), 2.0);
    assert_eq!(s.eval(500.0), 3.0);
    assert_eq!(s.eval(575.0), 2.25);
    assert_eq!(s.eval(600.0), 2.0);
    assert_eq!(s.eval(900.0), 2.0);
    assert_eq!(Spectrum::Constant(0.3).eval(123.0), 0.3);
    assert_eq!(Spectrum::Samples(vec![(500.0, 4.0)]).eval(400.0), 4.0);
}

#[test]
fn objects_nest_with_type_id_name_and_lines() {
    let scene = parse(
        r#"<scene version="3.0.0">
    <sensor type="perspective" id="cam">
        <film type="hdrfilm">
            <integer name="width" value="64"/>
            <rfilter type="box"/>
        </film>
        <sampler type="independent"/>
    </sensor>
    <!-- a comment -->
    <shape type="obj" id="s1">
        <bsdf type="diffuse" name="front"/>
        <heightfield type="gaussian"/>
    </shape>
    <emitter type="point"/>
    <integrator type="wave"/>
    <texture type="bitmap"/>
</scene>"#,
    );
    let tags: Vec<&str> = scene.children.iter().map(|c| c.tag.as_str()).collect();
    assert_eq!(
        tags,
        ["sensor", "shape", "emitter", "integrator", "texture"]
    );
    let sensor = &scene.children[0];
    assert_eq!(sensor.plugin, "perspective");
    assert_eq!(sensor.id.as_deref(), Some("cam"));
    assert_eq!(sensor.line, 2);
    let film = sensor.children_tagged("film").next().unwrap();
    assert_eq!(film.plugin, "hdrfilm");
    assert_eq!(film.line, 3);
    assert_eq!(film.integer_or("width", 0).unwrap(), 64);
    assert_eq!(film.children[0].tag, "rfilter");
    assert_eq!(sensor.children_tagged("sampler").count(), 1);
    assert_eq!(sensor.children_tagged("bsdf").count(), 0);
    let shape = &scene.children[1];
    assert_eq!(shape.line, 10);
    assert_eq!(shape.children[0].name.as_deref(), Some("front"));
    assert_eq!(shape.children[0].id, None);
    assert_eq!(shape.children[1].tag, "heightfield");
    assert_eq!(*shape.file, PathBuf::from(FILE));
}

#[test]
fn defaults_substitute_and_are_overridden_by_the_caller() {
    let xml = r#"<scene version="3.0.0">
    <default name="spp" value="16"/>
    <default name="rough" value="0.$spp"/>
    <default name="kind" value="wave"/>
    <bsdf type="$kind" id="m_$kind">
        <integer name="spp" value="$spp"/>
        <float name="alpha" value="$rough"/>
        <string name="price" value="$ 5 and $$"/>
    </bsdf>
</scene>"#;
    let scene = parse(xml);
    let b = &scene.children[0];
    assert_eq!(b.plugin, "wave");
    assert_eq!(b.id.as_deref(), Some("m_wave"));
    assert_eq!(b.integer_or("spp", 0).unwrap(), 16);
    assert_eq!(b.float("alpha").unwrap(), Some(0.16));
    assert_eq!(b.string("price").unwrap(), Some("$ 5 and $$"));

    let scene = parse_with(xml, &[("spp", "4"), ("kind", "diffuse")]);
    let b = &scene.children[0];
    assert_eq!(b.plugin, "diffuse");
    assert_eq!(b.integer_or("spp", 0).unwrap(), 4);
    // A default built from another sees the caller's value.
    assert_eq!(b.float("alpha").unwrap(), Some(0.4));

    // Caller values need no <default>.
    let scene = parse_with(
        "<scene version=\"3.0.0\">\n<float name=\"x\" value=\"$x\"/>\n</scene>",
        &[("x", "2")],
    );
    assert_eq!(scene.float("x").unwrap(), Some(2.0));
}

#[test]
fn default_errors() {
    let e = parse_err(
        "<scene version=\"3.0.0\">\n<shape type=\"sphere\">\n<float name=\"radius\" value=\"$radius\"/>\n</shape>\n</scene>",
    );
    assert_at(&e, 3, &["<float name=\"radius\">", "$radius"]);
    let e = parse_err(
        "<scene version=\"3.0.0\">\n<default name=\"a\" value=\"1\"/>\n<default name=\"a\" value=\"2\"/>\n</scene>",
    );
    assert_at(&e, 3, &["<default name=\"a\">", "line 2"]);
    let e = parse_err(
        "<scene version=\"3.0.0\">\n<shape type=\"sphere\">\n<default name=\"a\" value=\"1\"/>\n</shape>\n</scene>",
    );
    assert_at(&e, 3, &["<default name=\"a\">", "<scene>"]);
    let e = parse_err("<scene version=\"3.0.0\">\n<default name=\"a\"/>\n</scene>");
    assert_at(&e, 2, &["<default name=\"a\">", "\"value\""]);
}

#[test]
fn translate_op() {
    let expected = rows([
        [1.0, 0.0, 0.0, 1.0],
        [0.0, 1.0, 0.0, -2.0],
        [0.0, 0.0, 1.0, 3.0],
        [0.0, 0.0, 0.0, 1.0],
    ]);
    assert_mat(transform_of(r#"<translate x="1" y="-2" z="3"/>"#), expected);
    assert_mat(transform_of(r#"<translate value="1, -2, 3"/>"#), expected);
    assert_mat(
        transform_of(r#"<translate y="5"/>"#),
        rows([
            [1.0, 0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0, 5.0],
            [0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
        ]),
    );
    assert_mat(transform::translate(DVec3::new(1.0, -2.0, 3.0)), expected);
}

#[test]
fn rotate_op() {
    // 90° about +z, right-handed: x → y, y → −x.
    let expected = rows([
        [0.0, -1.0, 0.0, 0.0],
        [1.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ]);
    let m = transform_of(r#"<rotate z="1" angle="90"/>"#);
    assert_mat(m, expected);
    assert!(m.transform_vector3(DVec3::X).abs_diff_eq(DVec3::Y, 1e-12));
    // The axis is normalised, and may come from value.
    assert_mat(
        transform_of(r#"<rotate value="0 0 7" angle="90"/>"#),
        expected,
    );
    // 180° about x: y → −y, z → −z.
    assert_mat(
        transform_of(r#"<rotate x="1" angle="180"/>"#),
        rows([
            [1.0, 0.0, 0.0, 0.0],
            [0.0, -1.0, 0.0, 0.0],
            [0.0, 0.0, -1.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
        ]),
    );
    assert_mat(transform::rotate(DVec3::Z, 90.0).unwrap(), expected);
}

#[test]
fn scale_op() {
    let diag = |x: f64, y: f64, z: f64| {
        rows([
            [x, 0.0, 0.0, 0.0],
            [0.0, y, 0.0, 0.0],
            [0.0, 0.0, z, 0.0],
            [0.0, 0.0, 0.0, 1.0],
        ])
    };
    assert_mat(transform_of(r#"<scale value="2"/>"#), diag(2.0, 2.0, 2.0));
    assert_mat(
        transform_of(r#"<scale value="2, 3, 4"/>"#),
        diag(2.0, 3.0, 4.0),
    );
    assert_mat(transform_of(r#"<scale y="3"/>"#), diag(1.0, 3.0, 1.0));
    assert_mat(
        transform_of(r#"<scale x="2" z="-1"/>"#),
        diag(2.0, 1.0, -1.0),
    );
}

#[test]
fn matrix_op_is_row_major() {
    let m = transform_of(r#"<matrix value="1 2 3 4  5 6 7 8  9 10 11 12  0 0 0 1"/>"#);
    assert_mat(
        m,
        rows([
            [1.0, 2.0, 3.0, 4.0],
            [5.0, 6.0, 7.0, 8.0],
            [9.0, 10.0, 11.0, 12.0],
            [0.0, 0.0, 0.0, 1.0],
        ]),
    );
    // Row 0 · (0, 0, 0, 1) = 4: the last column is the translation.
    assert_eq!(m.transform_point3(DVec3::ZERO), DVec3::new(4.0, 8.0, 12.0));
    assert_mat(
        transform_of(r#"<matrix value="1, 2, 3, 4, 5, 6, 7, 8, 9"/>"#),
        rows([
            [1.0, 2.0, 3.0, 0.0],
            [4.0, 5.0, 6.0, 0.0],
            [7.0, 8.0, 9.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
        ]),
    );
}

#[test]
fn lookat_op_matches_mitsuba() {
    let m = transform_of(r#"<lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/>"#);
    // dir = (0,0,-1); left = normalize(cross(y, dir)) = (-1,0,0);
    // up = cross(dir, left) = (0,1,0).
    assert_eq!(m.z_axis, DVec4::new(0.0, 0.0, -1.0, 0.0));
    assert_mat(
        m,
        rows([
            [-1.0, 0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, -1.0, 5.0],
            [0.0, 0.0, 0.0, 1.0],
        ]),
    );
    // The up vector need not be unit nor orthogonal to dir.
    let m2 = transform::look_at(
        DVec3::new(0.0, 0.0, 5.0),
        DVec3::ZERO,
        DVec3::new(0.0, 3.0, 1.0),
    )
    .unwrap();
    assert_mat(m2, m);
    assert!(transform::look_at(DVec3::ZERO, DVec3::Y, DVec3::new(0.0, 2.0, 0.0)).is_err());
}

#[test]
fn ops_compose_in_the_order_written() {
    // Translate by x, then rotate 90° about z: M = R · T.
    let m = transform_of(
        r#"<translate x="1"/>
<rotate z="1" angle="90"/>"#,
    );
    assert_mat(
        m,
        rows([
            [0.0, -1.0, 0.0, 0.0],
            [1.0, 0.0, 0.0, 1.0],
            [0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
        ]),
    );
    assert!(m.transform_point3(DVec3::ZERO).abs_diff_eq(DVec3::Y, 1e-12));
    // The other order: the rotation does not move the origin.
    let m = transform_of(
        r#"<rotate z="1" angle="90"/>
<translate x="1"/>"#,
    );
    assert!(m.transform_point3(DVec3::ZERO).abs_diff_eq(DVec3::X, 1e-12));
    // Three ops: scale 2, translate z 1, scale 3 ⇒ point 1 on x → 6.
    let m = transform_of(r#"<scale value="2"/><translate z="1"/><scale value="3"/>"#);
    assert!(m
        .transform_point3(DVec3::X)
        .abs_diff_eq(DVec3::new(6.0, 0.0, 3.0), 1e-12));
}

#[test]
fn transform_errors_are_located() {
    let wrap = |ops: &str| {
        parse_err(&format!(
            "<scene version=\"3.0.0\">\n<shape type=\"sphere\">\n<transform name=\"to_world\">\n{ops}\n</transform>\n</shape>\n</scene>"
        ))
    };
    assert_at(&wrap("<shear x=\"1\"/>"), 4, &["<shear>", "lookat"]);
    assert_at(
        &wrap("<translate x=\"one\"/>"),
        4,
        &["<translate>", "\"one\""],
    );
    assert_at(&wrap("\n<rotate z=\"1\"/>"), 5, &["<rotate>", "\"angle\""]);
    assert_at(&wrap("<rotate angle=\"90\"/>"), 4, &["<rotate>", "axis"]);
    assert_at(
        &wrap("<lookat origin=\"0 0 0\" target=\"0 1 0\" up=\"0 1 0\"/>"),
        4,
        &["<lookat>", "parallel"],
    );
    assert_at(
        &wrap("<lookat origin=\"0 0 0\" target=\"0 1\" up=\"0 0 1\"/>"),
        4,
        &["<lookat>", "target"],
    );
    assert_at(
        &wrap("<matrix value=\"1 2 3 4\"/>"),
        4,
        &["<matrix>", "16 or 9", "found 4"],
    );
    assert_at(&wrap("<scale value=\"1 2\"/>"), 4, &["<scale>", "\"1 2\""]);
    assert_at(
        &wrap("<translate value=\"1 2 3\" x=\"1\"/>"),
        4,
        &["<translate>", "either"],
    );
    assert_at(
        &wrap("<float name=\"x\" value=\"1\"/>"),
        4,
        &["<float name=\"x\">", "transform op"],
    );
    // An op outside <transform>.
    let e = parse_err("<scene version=\"3.0.0\">\n<shape type=\"sphere\">\n<translate x=\"1\"/>\n</shape>\n</scene>");
    assert_at(&e, 3, &["<translate>", "<transform>"]);
}

#[test]
fn refs_resolve_to_earlier_elements_at_any_depth() {
    let scene = parse(
        r#"<scene version="3.0.0">
    <bsdf type="diffuse" id="white"/>
    <shape type="sphere">
        <bsdf type="wave" id="deep">
            <float name="coherence" value="5"/>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <ref id="white"/>
        <ref id="deep" name="front"/>
    </shape>
    <ref id="white"/>
</scene>"#,
    );
    let white = &scene.children[0];
    let deep = &scene.children[1].children[0];
    let second = &scene.children[2];
    assert!(Arc::ptr_eq(&second.children[0], white));
    // Renaming makes a copy with the new name and otherwise the same content.
    let front = &second.children[1];
    assert_eq!(front.name.as_deref(), Some("front"));
    assert_eq!(front.id.as_deref(), Some("deep"));
    assert_eq!(front.float("coherence").unwrap(), Some(5.0));
    assert_eq!(front.line, deep.line);
    assert!(Arc::ptr_eq(&scene.children[3], white));
}

#[test]
fn ref_and_id_errors() {
    let e = parse_err(
        "<scene version=\"3.0.0\">\n<shape type=\"sphere\">\n<ref id=\"nope\"/>\n</shape>\n</scene>",
    );
    assert_at(&e, 3, &["<ref id=\"nope\">", "unknown id \"nope\""]);
    // A ref before its definition is unknown too.
    let e = parse_err(
        "<scene version=\"3.0.0\">\n<ref id=\"later\"/>\n<bsdf type=\"diffuse\" id=\"later\"/>\n</scene>",
    );
    assert_at(&e, 2, &["\"later\""]);
    let e = parse_err(
        "<scene version=\"3.0.0\">\n<bsdf type=\"diffuse\" id=\"m\"/>\n<shape type=\"sphere\">\n<bsdf type=\"wave\" id=\"m\"/>\n</shape>\n</scene>",
    );
    assert_at(
        &e,
        4,
        &[
            "<bsdf type=\"wave\">",
            "duplicate id \"m\"",
            &format!("{FILE}:2"),
        ],
    );
    let e = parse_err(
        "<scene version=\"3.0.0\">\n<bsdf type=\"blend\" id=\"m\">\n<ref id=\"m\"/>\n</bsdf>\n</scene>",
    );
    assert_at(&e, 3, &["<ref id=\"m\">", "encloses"]);
    let e = parse_err("<scene version=\"3.0.0\">\n<ref/>\n</scene>");
    assert_at(&e, 2, &["<ref>", "\"id\""]);
}

#[test]
fn malformed_values_and_elements_are_located() {
    let cases: &[(&str, u32, &[&str])] = &[
        (
            "<scene version=\"3.0.0\">\n<shape type=\"sphere\">\n<float name=\"radius\" value=\"abc\"/>\n</shape>\n</scene>",
            3,
            &["<float name=\"radius\">", "\"abc\""],
        ),
        (
            "<scene version=\"3.0.0\">\n\n<integer name=\"n\" value=\"1.5\"/>\n</scene>",
            3,
            &["<integer name=\"n\">", "\"1.5\"", "integer"],
        ),
        (
            "<scene version=\"3.0.0\">\n<boolean name=\"b\" value=\"yes\"/>\n</scene>",
            2,
            &["<boolean name=\"b\">", "\"yes\""],
        ),
        (
            "<scene version=\"3.0.0\">\n<rgb name=\"c\" value=\"1 2\"/>\n</scene>",
            2,
            &["<rgb name=\"c\">", "1 or 3"],
        ),
        (
            "<scene version=\"3.0.0\">\n<spectrum name=\"s\" value=\"500:1, 400:2\"/>\n</scene>",
            2,
            &["<spectrum name=\"s\">", "increase"],
        ),
        (
            "<scene version=\"3.0.0\">\n<spectrum name=\"s\" value=\"500:x\"/>\n</scene>",
            2,
            &["<spectrum name=\"s\">", "\"500:x\""],
        ),
        (
            "<scene version=\"3.0.0\">\n<point name=\"p\" value=\"1 2\"/>\n</scene>",
            2,
            &["<point name=\"p\">", "3 numbers"],
        ),
        (
            "<scene version=\"3.0.0\">\n<vector name=\"v\" y=\"up\"/>\n</scene>",
            2,
            &["<vector name=\"v\">", "y=\"up\""],
        ),
        (
            "<scene version=\"3.0.0\">\n<float value=\"1\"/>\n</scene>",
            2,
            &["<float>", "\"name\""],
        ),
        (
            "<scene version=\"3.0.0\">\n<float name=\"x\" vlaue=\"1\"/>\n</scene>",
            2,
            &["<float name=\"x\">", "\"vlaue\""],
        ),
        (
            "<scene version=\"3.0.0\">\n<shape type=\"sphere\">\n<float name=\"r\" value=\"1\"/>\n<float name=\"r\" value=\"2\"/>\n</shape>\n</scene>",
            4,
            &["<float name=\"r\">", "\"r\"", "line 3"],
        ),
        (
            "<scene version=\"3.0.0\">\n<shape type=\"sphere\">\n\n<camera type=\"x\"/>\n</shape>\n</scene>",
            4,
            &["<camera", "unknown element <camera>"],
        ),
        (
            "<scene version=\"3.0.0\">\n<shape type=\"sphere\" idd=\"x\"/>\n</scene>",
            2,
            &["<shape type=\"sphere\">", "\"idd\""],
        ),
        (
            "<scene version=\"3.0.0\">\n<shape type=\"sphere\">\n  stray text\n</shape>\n</scene>",
            3,
            &["<shape type=\"sphere\">", "unexpected text \"stray text\""],
        ),
        (
            "<scene version=\"3.0.0\">\n<float name=\"x\" value=\"1\"><float name=\"y\" value=\"2\"/></float>\n</scene>",
            2,
            &["<float name=\"y\">", "<float>"],
        ),
        (
            "<shape type=\"sphere\">\n</shape>",
            1,
            &["<shape type=\"sphere\">", "<scene>"],
        ),
        (
            "<scene version=\"3.0.0\">\n<scene/>\n</scene>",
            2,
            &["<scene>"],
        ),
    ];
    for (xml, line, parts) in cases {
        assert_at(&parse_err(xml), *line, parts);
    }
}

#[test]
fn malformed_xml_reports_its_line() {
    let e = parse_err("<scene version=\"3.0.0\">\n<shape type=\"sphere\">\n</bsdf>\n</scene>");
    assert_at(&e, 3, &["malformed XML"]);
}

#[test]
fn parse_file_reads_and_reports_io_errors() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("scene.xml");
    std::fs::write(
        &path,
        "<scene version=\"3.0.0\">\n<shape type=\"obj\">\n<string name=\"filename\" value=\"m.obj\"/>\n</shape>\n</scene>",
    )
    .unwrap();
    let scene = parse_file(&path, &[]).unwrap();
    let shape = &scene.children[0];
    assert_eq!(*shape.file, path);
    assert_eq!(
        shape.path("filename").unwrap(),
        Some(dir.path().join("m.obj"))
    );

    let missing = dir.path().join("nope.xml");
    match parse_file(&missing, &[]) {
        Err(Error::Io { path, .. }) => assert_eq!(path, missing),
        other => panic!("{other:?}"),
    }
}

#[test]
fn include_splices_the_included_scene() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("parts")).unwrap();
    // The included file uses its own default, the includer's and a mesh
    // path relative to itself, and includes a sibling relative to itself.
    std::fs::write(
        dir.path().join("parts/materials.xml"),
        r#"<scene version="3.0.0">
    <default name="alpha" value="0.3"/>
    <default name="spp" value="999"/>
    <bsdf type="roughconductor" id="metal">
        <float name="alpha" value="$alpha"/>
        <integer name="spp" value="$spp"/>
    </bsdf>
    <include filename="more.xml"/>
    <float name="from_include" value="1"/>
</scene>"#,
    )
    .unwrap();
    std::fs::write(
        dir.path().join("parts/more.xml"),
        "<scene version=\"3.0.0\">\n<shape type=\"obj\">\n<string name=\"filename\" value=\"m.obj\"/>\n</shape>\n</scene>",
    )
    .unwrap();
    let main = dir.path().join("main.xml");
    std::fs::write(
        &main,
        r#"<scene version="3.0.0">
    <default name="spp" value="8"/>
    <emitter type="point"/>
    <include filename="parts/materials.xml"/>
    <shape type="sphere">
        <ref id="metal"/>
    </shape>
</scene>"#,
    )
    .unwrap();
    let scene = parse_file(&main, &[]).unwrap();
    let tags: Vec<(&str, &str)> = scene
        .children
        .iter()
        .map(|c| (c.tag.as_str(), c.plugin.as_str()))
        .collect();
    assert_eq!(
        tags,
        [
            ("emitter", "point"),
            ("bsdf", "roughconductor"),
            ("shape", "obj"),
            ("shape", "sphere")
        ]
    );
    let metal = &scene.children[1];
    assert_eq!(*metal.file, dir.path().join("parts/materials.xml"));
    assert_eq!(metal.line, 4);
    assert_eq!(metal.float("alpha").unwrap(), Some(0.3));
    // The includer's default wins over the included file's.
    assert_eq!(metal.integer_or("spp", 0).unwrap(), 8);
    assert_eq!(
        scene.children[2].path("filename").unwrap(),
        Some(dir.path().join("parts/m.obj"))
    );
    assert!(Arc::ptr_eq(&scene.children[3].children[0], metal));
    assert_eq!(scene.float("from_include").unwrap(), Some(1.0));
    // The included file's defaults do not leak out.
    let e = parse_str(
        "<scene version=\"3.0.0\">\n<include filename=\"parts/materials.xml\"/>\n<float name=\"x\" value=\"$alpha\"/>\n</scene>",
        &main,
        &[],
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains(":3:") && e.contains("$alpha"), "{e}");
}

#[test]
fn include_errors() {
    let dir = tempfile::tempdir().unwrap();
    let main = dir.path().join("main.xml");
    let main_text = |body: &str| format!("<scene version=\"3.0.0\">\n\n{body}\n</scene>");

    // A missing file: the include's line and the path.
    std::fs::write(&main, main_text("<include filename=\"gone.xml\"/>")).unwrap();
    let e = parse_file(&main, &[]).unwrap_err().to_string();
    let missing = dir.path().join("gone.xml");
    assert!(
        e.starts_with(&format!(
            "{}:3: <include filename=\"gone.xml\">",
            main.display()
        )),
        "{e}"
    );
    assert!(e.contains(&missing.display().to_string()), "{e}");

    // A cycle main → a → main.
    std::fs::write(&main, main_text("<include filename=\"a.xml\"/>")).unwrap();
    std::fs::write(
        dir.path().join("a.xml"),
        "<scene version=\"3.0.0\">\n<include filename=\"main.xml\"/>\n</scene>",
    )
    .unwrap();
    let e = parse_file(&main, &[]).unwrap_err().to_string();
    let a = dir.path().join("a.xml");
    assert!(
        e.starts_with(&format!(
            "{}:2: <include filename=\"main.xml\">",
            a.display()
        )),
        "{e}"
    );
    assert!(e.contains("cycle"), "{e}");

    // A file including itself.
    std::fs::write(&main, main_text("<include filename=\"main.xml\"/>")).unwrap();
    let e = parse_file(&main, &[]).unwrap_err().to_string();
    assert!(e.contains(":3:") && e.contains("cycle"), "{e}");

    // An error inside the included file names that file and its line.
    std::fs::write(&main, main_text("<include filename=\"bad.xml\"/>")).unwrap();
    std::fs::write(
        dir.path().join("bad.xml"),
        "<scene version=\"3.0.0\">\n<bsdf type=\"wave\">\n<float name=\"coherence\" value=\"x\"/>\n</bsdf>\n</scene>",
    )
    .unwrap();
    let e = parse_file(&main, &[]).unwrap_err().to_string();
    let bad = dir.path().join("bad.xml");
    assert!(
        e.starts_with(&format!("{}:3: <float name=\"coherence\">", bad.display())),
        "{e}"
    );

    // The included root must be <scene> too.
    std::fs::write(&bad, "<bsdf type=\"wave\"/>").unwrap();
    let e = parse_file(&main, &[]).unwrap_err().to_string();
    assert!(
        e.starts_with(&format!("{}:1:", bad.display())) && e.contains("<scene>"),
        "{e}"
    );

    // An include without filename.
    std::fs::write(&main, main_text("<include/>")).unwrap();
    let e = parse_file(&main, &[]).unwrap_err().to_string();
    assert!(e.contains(":3:") && e.contains("\"filename\""), "{e}");
}
