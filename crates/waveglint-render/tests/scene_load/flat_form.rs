//! The flat form of a wave BSDF's heightfield (the generator's parameters
//! on the BSDF, as Mitsuba's parser reads them): the same heights as the
//! nested form, shared surfaces, and its errors.

use super::*;

/// Generators and their parameters (an `<integer>` among the floats too), to
/// write in the nested and in the flat form.
const FLAT_FORMS: [(&str, &str); 5] = [
    (
        "isotropic",
        r#"<integer name="size" value="32"/><float name="texel" value="0.5"/><float name="rms_height" value="0.1"/><integer name="correlation" value="2"/><integer name="seed" value="3"/>"#,
    ),
    (
        "brushed",
        r#"<integer name="size" value="32"/><float name="rms_height" value="0.05"/><float name="length_along" value="16"/><float name="length_across" value="1.5"/><float name="direction" value="0"/><float name="noise_rms" value="0.002"/><float name="noise_correlation" value="1"/><integer name="seed" value="2"/>"#,
    ),
    (
        "scratched",
        r#"<integer name="size" value="48"/><integer name="count" value="5"/><float name="depth" value="0.1"/><float name="width" value="1"/><float name="length" value="20"/><float name="noise_rms" value="0.001"/>"#,
    ),
    // The default count (200 per 1024² µm², at least 1).
    ("scratched", r#"<integer name="size" value="16"/>"#),
    (
        "flat",
        r#"<integer name="size" value="16"/><float name="texel" value="2"/>"#,
    ),
];

/// The flat form (`<string name="heightfield">` and the generator's
/// parameters on the bsdf, what Mitsuba's parser reads too) gives the same
/// heights, bit for bit, as the nested `<heightfield>` with the same
/// parameters.
#[test]
fn flat_form_heightfields_are_the_nested_ones() {
    let bits = |h: &Heightfield| h.data().iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    for (kind, params) in FLAT_FORMS {
        let nested = load(&scene(&rect(&format!(
            "<bsdf type=\"wave\"><heightfield type=\"{kind}\">{params}</heightfield></bsdf>"
        ))));
        let flat = load(&scene(&rect(&format!(
            "<bsdf type=\"wave\"><string name=\"heightfield\" value=\"{kind}\"/>{params}</bsdf>"
        ))));
        let glint = load(&scene(&rect(&format!(
            "<bsdf type=\"glint\">{params}<string name=\"heightfield\" value=\"{kind}\"/></bsdf>"
        ))));
        for s in [&flat, &glint] {
            assert_eq!(s.surfaces.len(), 1, "{kind}");
            let (a, b) = (&nested.surfaces[0], &s.surfaces[0]);
            assert_eq!((a.width(), a.height()), (b.width(), b.height()), "{kind}");
            assert_eq!(a.texel().to_bits(), b.texel().to_bits(), "{kind}");
            assert_eq!(bits(a), bits(b), "{kind} {params}");
        }
        // And the bsdf is the same, but for the surface's source.
        assert_eq!(material(&nested, 0), material(&flat, 0), "{kind}");
    }
    // The defaults: a 1024² tile of 1 µm, seed 1.
    let s = load(&scene(&rect(
        r#"<bsdf type="wave"><string name="heightfield" value="flat"/></bsdf>"#,
    )));
    assert_eq!(s.surfaces[0], Heightfield::flat(1024, 1024, 1.0).unwrap());
    // A define reaches a flat form's parameter, as the scenes' hf_size does.
    let xml = scene(&rect(
        r#"<bsdf type="wave"><string name="heightfield" value="$kind"/><integer name="size" value="$n"/></bsdf>"#,
    ))
    .replace(
        "<scene version=\"3.0.0\">\n",
        "<scene version=\"3.0.0\">\n<default name=\"kind\" value=\"isotropic\"/><default name=\"n\" value=\"64\"/>",
    );
    let s = load_with(&xml, &[("n", "24")]);
    assert_eq!(s.surfaces[0].width(), 24);
}

/// Two bsdfs whose flat forms give the same generator and parameters share
/// one surface, whatever their other parameters or the parameters' order;
/// a different parameter makes another.
#[test]
fn flat_forms_with_the_same_parameters_share_one_surface() {
    let hf = r#"<string name="heightfield" value="isotropic"/><integer name="size" value="32"/><float name="rms_height" value="0.1"/><integer name="seed" value="3"/>"#;
    let reordered = r#"<integer name="seed" value="3"/><float name="rms_height" value="0.1"/><integer name="size" value="32"/><string name="heightfield" value="isotropic"/>"#;
    let other_seed = hf.replace("value=\"3\"", "value=\"4\"");
    let s = load(&scene(
        &[
            rect(&format!("<bsdf type=\"wave\">{hf}</bsdf>")),
            rect(&format!(
                "<bsdf type=\"wave\"><string name=\"model\" value=\"ghs\"/><float name=\"coherence\" value=\"5\"/>{reordered}</bsdf>"
            )),
            rect(&format!(
                "<bsdf type=\"glint\"><float name=\"roughness\" value=\"0.01\"/>{hf}</bsdf>"
            )),
            rect(&format!("<bsdf type=\"wave\">{other_seed}</bsdf>")),
            // A nested heightfield is its own, as before.
            rect(
                r#"<bsdf type="wave"><heightfield type="isotropic"><integer name="size" value="32"/><float name="rms_height" value="0.1"/><integer name="seed" value="3"/></heightfield></bsdf>"#,
            ),
        ]
        .join("\n"),
    ));
    assert_eq!(s.materials.len(), 5);
    let surface = |i| match &material(&s, i).bsdf {
        Bsdf::Wave(w) => w.micro.surface,
        Bsdf::Glint(g) => g.micro.surface,
        other => panic!("{other:?}"),
    };
    assert_eq!(surface(0), surface(1));
    assert_eq!(surface(0), surface(2));
    assert_ne!(surface(0), surface(3));
    assert_eq!(s.surfaces.len(), 3);
    assert_ne!(s.surfaces[surface(0)], s.surfaces[surface(3)]);
    assert_eq!(s.surfaces[surface(0)], s.surfaces[surface(4)]);
}

#[test]
fn flat_form_errors() {
    let hf = |kind: &str| format!("<string name=\"heightfield\" value=\"{kind}\"/>");
    let file = r#"<string name="filename" value="hf.exr"/>"#;
    // Two sources, each pair, name both.
    for (a, b, parts) in [
        (
            hf("flat"),
            file.to_string(),
            ["a \"heightfield\"", "a \"filename\""],
        ),
        (
            hf("flat"),
            flat(16),
            ["a \"heightfield\"", "a nested <heightfield>"],
        ),
        (
            file.to_string(),
            flat(16),
            ["a \"filename\"", "a nested <heightfield>"],
        ),
    ] {
        fails_at(
            &scene(&rect(&format!("<bsdf type=\"wave\">\n{a}\n{b}\n</bsdf>"))),
            "type=\"wave\"",
            &[
                "<bsdf type=\"wave\">",
                "one heightfield",
                parts[0],
                parts[1],
            ],
        );
    }
    // An unknown generator names the kinds.
    fails_at(
        &scene(&rect(&format!(
            "<bsdf type=\"glint\">\n{}\n</bsdf>",
            hf("bumpy")
        ))),
        "type=\"glint\"",
        &[
            "<bsdf type=\"glint\">",
            "unknown heightfield type \"bumpy\"",
            "isotropic, brushed, scratched, flat",
            "filename",
        ],
    );
    // heightfield is a string.
    fails_at(
        &scene(&rect(
            "<bsdf type=\"wave\">\n<float name=\"heightfield\" value=\"1\"/>\n</bsdf>",
        )),
        "name=\"heightfield\"",
        &["\"heightfield\"", "a string"],
    );
    // A generator's parameter without "heightfield".
    fails_at(
        &scene(&rect(&format!(
            "<bsdf type=\"wave\">\n{file}\n<float name=\"rms_height\" value=\"0.1\"/>\n</bsdf>"
        ))),
        "type=\"wave\"",
        &["<bsdf type=\"wave\">", "\"rms_height\"", "\"heightfield\""],
    );
    fails_at(
        &scene(&rect(&format!(
            "<bsdf type=\"wave\">\n<integer name=\"size\" value=\"64\"/>\n{}\n</bsdf>",
            flat(16)
        ))),
        "type=\"wave\"",
        &["<bsdf type=\"wave\">", "\"size\"", "nested <heightfield>"],
    );
    fails_at(
        &scene(&rect(
            "<bsdf type=\"wave\">\n<float name=\"rms_height\" value=\"0.1\"/>\n</bsdf>",
        )),
        "type=\"wave\"",
        &["<bsdf type=\"wave\">", "needs a heightfield", "filename"],
    );
    // Another generator's parameter, or a file's, is unknown at its line.
    fails_at(
        &scene(&rect(&format!(
            "<bsdf type=\"wave\">\n{}\n<float name=\"correlation\" value=\"2\"/>\n</bsdf>",
            hf("brushed")
        ))),
        "correlation",
        &[
            "<bsdf type=\"wave\">",
            "unknown parameter \"correlation\"",
            "length_along",
        ],
    );
    fails_at(
        &scene(&rect(&format!(
            "<bsdf type=\"wave\">\n{}\n<float name=\"vertical_scale\" value=\"2\"/>\n</bsdf>",
            hf("flat")
        ))),
        "vertical_scale",
        &["unknown parameter \"vertical_scale\""],
    );
    // size, seed and count are integers; values the generator refuses name
    // the bsdf.
    fails_at(
        &scene(&rect(&format!(
            "<bsdf type=\"wave\">\n{}\n<float name=\"count\" value=\"5\"/>\n</bsdf>",
            hf("scratched")
        ))),
        "name=\"count\"",
        &["\"count\"", "an integer"],
    );
    fails_at(
        &scene(&rect(&format!(
            "<bsdf type=\"wave\">\n{}\n<integer name=\"size\" value=\"2\"/>\n</bsdf>",
            hf("flat")
        ))),
        "type=\"wave\"",
        &["<bsdf type=\"wave\">", "size = 2"],
    );
    fails_at(
        &scene(&rect(&format!(
            "<bsdf type=\"wave\">\n{}\n<integer name=\"size\" value=\"16\"/>\n<float name=\"correlation\" value=\"-1\"/>\n</bsdf>",
            hf("isotropic")
        ))),
        "type=\"wave\"",
        &["<bsdf type=\"wave\">", "-1"],
    );
}
