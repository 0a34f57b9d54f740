//! `<default>`s, `-D` overrides and `<include>`s.

use super::*;

#[test]
fn defaults_and_overrides() {
    let xml = r#"<scene version="3.0.0">
    <default name="w" value="32"/>
    <default name="fov" value="20"/>
    <default name="model" value="ghs"/>
    <default name="size" value="16"/>
    <sensor type="perspective">
        <float name="fov" value="$fov"/>
        <film type="hdrfilm"><integer name="width" value="$w"/><integer name="height" value="$w"/></film>
    </sensor>
    <shape type="rectangle">
        <bsdf type="wave">
            <string name="model" value="$model"/>
            <heightfield type="flat"><integer name="size" value="$size"/></heightfield>
        </bsdf>
    </shape>
</scene>"#;
    let model = |s: &Scene| match &material(s, 0).bsdf {
        Bsdf::Wave(w) => w.settings.model,
        other => panic!("{other:?}"),
    };
    let s = load(xml);
    assert_eq!((s.film.width, s.film.height), (32, 32));
    assert_eq!(model(&s), Model::Ghs);
    assert_eq!(s.surfaces[0].width(), 16);
    let t = (10.0f64).to_radians().tan();
    assert_dir(&s.camera, (0.0, 0.5), DVec3::new(t, 0.0, 1.0));

    let s = load_with(xml, &[("w", "12"), ("model", "kirchhoff"), ("size", "24")]);
    assert_eq!((s.film.width, s.film.height), (12, 12));
    assert_eq!(model(&s), Model::Kirchhoff);
    assert_eq!(s.surfaces[0].width(), 24);
    // An override that makes the scene wrong fails where it is used.
    let e = match Scene::from_str(xml, Path::new(FILE), &[("model".into(), "xhs".into())]) {
        Ok(_) => panic!("an unknown model loaded"),
        Err(e) => e.to_string(),
    };
    assert_at(&e, FILE, line_of(xml, "type=\"wave\""), &["xhs"]);
}

#[test]
fn includes() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("camera.xml"),
        format!(
            "<scene version=\"3.0.0\">\n<default name=\"w\" value=\"10\"/>\n{}\n</scene>\n",
            r#"<sensor type="perspective"><float name="fov" value="30"/><film type="hdrfilm"><integer name="width" value="$w"/><integer name="height" value="5"/></film></sensor>"#
        ),
    )
    .unwrap();
    std::fs::write(
        dir.path().join("bad.xml"),
        "<scene version=\"3.0.0\">\n\n<shape type=\"cube\"/>\n</scene>\n",
    )
    .unwrap();
    let main = dir.path().join("main.xml");
    std::fs::write(
        &main,
        r#"<scene version="3.0.0">
    <include filename="camera.xml"/>
    <emitter type="point"><point name="position" x="0" y="0" z="1"/></emitter>
</scene>"#,
    )
    .unwrap();
    let s = Scene::load(&main, &[]).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((s.film.width, s.film.height), (10, 5));
    assert_eq!(s.emitters.len(), 1);
    let s = Scene::load(&main, &[("w".into(), "7".into())]).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.film.width, 7);

    // An error in an included file names that file and its line.
    std::fs::write(
        &main,
        "<scene version=\"3.0.0\">\n<include filename=\"camera.xml\"/>\n<include filename=\"bad.xml\"/>\n</scene>\n",
    )
    .unwrap();
    let e = match Scene::load(&main, &[]) {
        Ok(_) => panic!("loaded a cube"),
        Err(e) => e.to_string(),
    };
    let bad = dir.path().join("bad.xml");
    assert_at(
        &e,
        &bad.display().to_string(),
        3,
        &["<shape type=\"cube\">", "unknown shape type"],
    );

    // A missing scene file names itself.
    let missing = dir.path().join("nope.xml");
    let e = match Scene::load(&missing, &[]) {
        Ok(_) => panic!("loaded a missing file"),
        Err(e) => e.to_string(),
    };
    assert!(e.contains("nope.xml"), "{e}");
}
