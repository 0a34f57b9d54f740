//! Textures, nested and referenced, and their errors.

use super::*;

/// A diffuse rectangle whose reflectance is `texture`.
fn textured(texture: &str) -> String {
    scene(&rect(&format!(
        "<bsdf type=\"diffuse\">\n{texture}\n</bsdf>"
    )))
}

#[test]
fn textures_nested_referenced_and_their_errors() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("t.png");
    {
        let file = std::fs::File::create(&png).unwrap();
        let mut enc = png::Encoder::new(std::io::BufWriter::new(file), 2, 1);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        enc.write_header()
            .unwrap()
            .write_image_data(&[255, 0, 0, 0, 0, 255])
            .unwrap();
    }
    let name = png.display().to_string();
    let reflectance = |s: &Scene| match &material(s, 0).bsdf {
        Bsdf::Diffuse(d) => d.reflectance.clone(),
        other => panic!("{other:?}"),
    };
    // A nested bitmap, nearest: the left texel red, the right blue.
    let s = load(&textured(&format!(
        r#"<texture type="bitmap" name="reflectance"><string name="filename" value="{name}"/><string name="filter_type" value="nearest"/></texture>"#
    )));
    let t = reflectance(&s);
    assert_eq!(t.eval_rgb(DVec2::new(0.25, 0.5)), DVec3::X);
    assert_eq!(t.eval_rgb(DVec2::new(0.75, 0.5)), DVec3::Z);
    // A top-level checkerboard by <ref>, with its defaults 0.4 and 0.2.
    let s = load(&scene(&format!(
        "<texture type=\"checkerboard\" id=\"c\"/>\n{}",
        rect("<bsdf type=\"diffuse\"><ref name=\"reflectance\" id=\"c\"/></bsdf>")
    )));
    let t = reflectance(&s);
    assert_eq!(t.eval_rgb(DVec2::new(0.25, 0.25)), DVec3::splat(0.4));
    assert_eq!(t.eval_rgb(DVec2::new(0.75, 0.25)), DVec3::splat(0.2));
    // roughconductor: a textured alpha and specular_reflectance.
    let s = load(&scene(&rect(
        r#"<bsdf type="roughconductor"><texture type="checkerboard" name="alpha"/><texture type="checkerboard" name="specular_reflectance"/></bsdf>"#,
    )));
    match &material(&s, 0).bsdf {
        Bsdf::RoughConductor(r) => {
            let [u, v] = r.alpha.as_ref().expect("a textured alpha");
            // As numbers, Mitsuba's checkerboard swaps its cells (eval_1).
            assert!((u.eval_1(DVec2::new(0.25, 0.25)) - 0.2).abs() < 1e-12);
            assert!((v.eval_1(DVec2::new(0.75, 0.25)) - 0.4).abs() < 1e-12);
        }
        other => panic!("{other:?}"),
    }
    // Errors, each at its element.
    let missing = dir.path().join("missing.png").display().to_string();
    let xml = textured(&format!(
        "<texture type=\"bitmap\" name=\"reflectance\">\n<string name=\"filename\" value=\"{missing}\"/></texture>"
    ));
    fails_at(
        &xml,
        "<texture",
        &["<texture type=\"bitmap\">", "missing.png"],
    );
    let text = dir.path().join("text.png");
    std::fs::write(&text, "hello").unwrap();
    let xml = textured(&format!(
        "<texture type=\"bitmap\" name=\"reflectance\">\n<string name=\"filename\" value=\"{}\"/></texture>",
        text.display()
    ));
    fails_at(&xml, "<texture", &["text.png", "not a readable PNG"]);
    fails_at(
        &textured("<texture type=\"bitmap\" name=\"reflectance\">\n<string name=\"filename\" value=\"a.jpg\"/></texture>"),
        "<texture",
        &["a.jpg", "expected .png or .exr"],
    );
    fails_at(
        &textured(&format!("<texture type=\"bitmap\" name=\"reflectance\"><string name=\"filename\" value=\"{name}\"/>\n<string name=\"wrap_mode\" value=\"wrap\"/></texture>")),
        "<texture",
        &["wrap_mode \"wrap\" is not one of repeat, mirror, clamp"],
    );
    fails_at(
        &textured("<texture type=\"checkerboard\" name=\"reflectance\">\n<float name=\"colour0\" value=\"1\"/></texture>"),
        "colour0",
        &["<texture type=\"checkerboard\">", "unknown parameter \"colour0\""],
    );
    fails_at(
        &textured("<texture type=\"noise\" name=\"reflectance\"/>"),
        "noise",
        &["unknown texture type \"noise\"; expected bitmap or checkerboard"],
    );
    fails_at(
        &textured("<texture type=\"checkerboard\" name=\"albedo\"/>"),
        "albedo",
        &[
            "<texture type=\"checkerboard\">",
            "\"albedo\"",
            "expected one of: reflectance",
        ],
    );
    fails_at(
        &textured("<rgb name=\"reflectance\" value=\"0.5\"/>\n<texture type=\"checkerboard\" name=\"reflectance\"/>"),
        "<texture",
        &["also given as a property"],
    );
    fails_at(
        &scene(&rect(&format!("<bsdf type=\"wave\">\n<texture type=\"checkerboard\" name=\"specular_reflectance\"/>\n{}\n</bsdf>", flat(16)))),
        "<texture",
        &["not allowed inside a wave or glint bsdf"],
    );
}
