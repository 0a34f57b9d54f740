//! Errors: unknown types and parameters, bad values, structure, meshes and
//! defines, each at its file and line with what it names.

use super::*;

#[test]
fn unknown_plugin_types() {
    fails_at(
        &scene(r#"<shape type="cube"/>"#),
        "cube",
        &["<shape type=\"cube\">", "unknown shape type \"cube\""],
    );
    fails_at(
        &scene(&rect(r#"<bsdf type="velvet"/>"#)),
        "velvet",
        &["<bsdf type=\"velvet\">", "unknown bsdf type \"velvet\""],
    );
    fails_at(
        &scene(r#"<emitter type="sunsky"/>"#),
        "sunsky",
        &[
            "<emitter type=\"sunsky\">",
            "unknown emitter type \"sunsky\"",
        ],
    );
    let sensor = r#"<scene version="3.0.0">
    <sensor type="thinlens">
        <float name="fov" value="40"/>
    </sensor>
</scene>"#;
    fails_at(
        sensor,
        "thinlens",
        &["<sensor type=\"thinlens\">", "unknown sensor type"],
    );
    let inner = |inside: &str| {
        format!(
            "<scene version=\"3.0.0\">\n<sensor type=\"perspective\">\n<float name=\"fov\" value=\"40\"/>\n{inside}\n</sensor>\n</scene>"
        )
    };
    fails_at(
        &inner(r#"<sampler type="halton"/>"#),
        "halton",
        &["<sampler type=\"halton\">", "unknown sampler type"],
    );
    fails_at(
        &inner(r#"<film type="specfilm"/>"#),
        "specfilm",
        &["<film type=\"specfilm\">", "unknown film type"],
    );
    fails_at(
        &inner(r#"<emitter type="point"/>"#),
        "emitter",
        &["<emitter type=\"point\">", "not allowed inside a sensor"],
    );
    fails_at(
        &scene(&rect(
            "<bsdf type=\"wave\">\n<heightfield type=\"perlin\"/>\n</bsdf>",
        )),
        "perlin",
        &["<heightfield type=\"perlin\">", "unknown heightfield type"],
    );
    fails_at(
        &scene(r#"<integrator type="volpath"/>"#),
        "volpath",
        &["<integrator type=\"volpath\">", "unknown integrator"],
    );
    fails_at(
        &scene(&rect(
            r#"<bsdf type="roughconductor"><string name="distribution" value="phong"/></bsdf>"#,
        )),
        "phong",
        &["<bsdf type=\"roughconductor\">", "phong"],
    );
    fails_at(
        &scene(&rect(
            r#"<bsdf type="twosided"><bsdf type="twosided"><bsdf type="diffuse"/></bsdf></bsdf>"#,
        )),
        "twosided",
        &["twosided"],
    );
    fails_at(
        &scene(r#"<shape type="rectangle"><bsdf type="diffuse"/><bsdf type="diffuse"/></shape>"#),
        "rectangle",
        &["<bsdf type=\"diffuse\">", "one bsdf"],
    );
}

/// 20,000 nested shapes overflowed the parser's stack; past 64 levels a
/// file is refused at the first element too deep.
#[test]
fn elements_nested_too_deep() {
    let n = 20_000;
    let xml = format!(
        "<scene version=\"3.0.0\">\n{}{}</scene>",
        "<shape type=\"sphere\">\n".repeat(n),
        "</shape>".repeat(n)
    );
    let message = load_err(&xml);
    assert_at(
        &message,
        FILE,
        65,
        &[
            "<shape type=\"sphere\">",
            "nested more than 64 elements deep",
        ],
    );
}

#[test]
fn unknown_parameters_name_themselves_at_their_line() {
    let xml = scene(&rect(&wave(
        r#"<float name="coherence" value="5"/>
<float name="coherance" value="5"/>"#,
    )));
    fails_at(
        &xml,
        "coherance",
        &[
            "<bsdf type=\"wave\">",
            "unknown parameter \"coherance\"",
            "coherence",
        ],
    );
    fails_at(
        &scene(&rect(
            "<bsdf type=\"diffuse\">\n<rgb name=\"reflectence\" value=\"0.5\"/>\n</bsdf>",
        )),
        "reflectence",
        &["unknown parameter \"reflectence\"", "reflectance"],
    );
    fails_at(
        &scene(&rect(
            "<bsdf type=\"wave\">\n<heightfield type=\"isotropic\">\n<integer name=\"size\" value=\"16\"/>\n<float name=\"rms\" value=\"0.1\"/>\n</heightfield>\n</bsdf>",
        )),
        "rms",
        &["<heightfield type=\"isotropic\">", "unknown parameter \"rms\""],
    );
    fails_at(
        &scene("<shape type=\"sphere\">\n<float name=\"radus\" value=\"2\"/>\n</shape>"),
        "radus",
        &["<shape type=\"sphere\">", "\"radus\""],
    );
    fails_at(
        &scene("<emitter type=\"point\">\n<rgb name=\"radiance\" value=\"1\"/>\n</emitter>"),
        "radiance",
        &["<emitter type=\"point\">", "\"radiance\""],
    );
    // A parameter of the wrong type, at its own line.
    fails_at(
        &scene(&rect(&wave(r#"<string name="coherence" value="5"/>"#))),
        "name=\"coherence\"",
        &["\"coherence\"", "a float"],
    );
}

#[test]
fn wave_heightfield_errors() {
    fails_at(
        &scene(&rect(
            "<bsdf type=\"wave\">\n<float name=\"coherence\" value=\"5\"/>\n</bsdf>",
        )),
        "type=\"wave\"",
        &["<bsdf type=\"wave\">", "heightfield", "filename"],
    );
    fails_at(
        &scene(&rect("<bsdf type=\"glint\"/>")),
        "type=\"glint\"",
        &["<bsdf type=\"glint\">", "heightfield"],
    );
    fails_at(
        &scene(&rect(&format!(
            "<bsdf type=\"wave\">\n<string name=\"filename\" value=\"hf.exr\"/>\n{}\n</bsdf>",
            flat(16)
        ))),
        "type=\"wave\"",
        &["<bsdf type=\"wave\">", "one heightfield"],
    );
    fails_at(
        &scene(&rect(&format!(
            "<bsdf type=\"wave\">\n{}\n{}\n</bsdf>",
            flat(16),
            flat(16)
        ))),
        "type=\"wave\"",
        &["<bsdf type=\"wave\">", "one heightfield"],
    );
    // A missing heightfield file names it.
    fails_at(
        &scene(&rect(
            "<bsdf type=\"wave\">\n<string name=\"filename\" value=\"missing.exr\"/>\n</bsdf>",
        )),
        "type=\"wave\"",
        &["<bsdf type=\"wave\">", "missing.exr"],
    );
    fails_at(
        &scene(&rect(&format!(
            "<bsdf type=\"wave\">\n{}\n<bsdf type=\"diffuse\"/>\n</bsdf>",
            flat(16)
        ))),
        "type=\"diffuse\"",
        &[
            "<bsdf type=\"diffuse\">",
            "not allowed inside a wave or glint",
        ],
    );
    fails_at(
        &scene(&rect(
            "<bsdf type=\"wave\">\n<heightfield type=\"flat\">\n<integer name=\"size\" value=\"2\"/>\n</heightfield>\n</bsdf>",
        )),
        "type=\"flat\"",
        &["<heightfield type=\"flat\">", "size = 2"],
    );
    // A generator's own limit, before it allocates; a flat tile may be larger.
    fails_at(
        &scene(&rect(
            "<bsdf type=\"wave\">\n<heightfield type=\"isotropic\">\n<integer name=\"size\" value=\"16384\"/>\n</heightfield>\n</bsdf>",
        )),
        "type=\"isotropic\"",
        &["<heightfield type=\"isotropic\">", "size = 16384", "4 to 8192"],
    );
    fails_at(
        &scene(&rect(
            "<bsdf type=\"wave\">\n<heightfield type=\"flat\">\n<integer name=\"size\" value=\"16\"/>\n<float name=\"texel\" value=\"-1\"/>\n</heightfield>\n</bsdf>",
        )),
        "type=\"flat\"",
        &["<heightfield type=\"flat\">", "-1"],
    );
    // texel and vertical_scale on the bsdf only go with its filename: with a
    // nested heightfield they would be silently ignored.
    fails_at(
        &scene(&rect(&format!(
            "<bsdf type=\"wave\">\n<float name=\"texel\" value=\"0.5\"/>\n{}\n</bsdf>",
            flat(16)
        ))),
        "type=\"wave\"",
        &["<bsdf type=\"wave\">", "texel"],
    );
}

#[test]
fn mesh_file_errors() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("broken.ply"),
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_header\n1 2\n",
    )
    .unwrap();
    std::fs::write(
        dir.path().join("broken.obj"),
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n",
    )
    .unwrap();
    let file = dir.path().join(FILE);
    let file_name = file.display().to_string();
    let check = |xml: &str, at: &str, parts: &[&str]| {
        let e = match Scene::from_str(xml, &file, &[]) {
            Ok(_) => panic!("loaded:\n{xml}"),
            Err(e) => e.to_string(),
        };
        assert_at(&e, &file_name, line_of(xml, at), parts);
    };
    let missing = dir.path().join("missing.obj").display().to_string();
    check(
        &scene("<shape type=\"obj\">\n<string name=\"filename\" value=\"missing.obj\"/>\n</shape>"),
        "type=\"obj\"",
        &["<shape type=\"obj\">", &missing],
    );
    check(
        &scene("<shape type=\"ply\">\n<string name=\"filename\" value=\"missing.ply\"/>\n</shape>"),
        "type=\"ply\"",
        &["<shape type=\"ply\">", "missing.ply"],
    );
    check(
        &scene("<shape type=\"ply\">\n<string name=\"filename\" value=\"broken.ply\"/>\n</shape>"),
        "type=\"ply\"",
        &["<shape type=\"ply\">", "broken.ply"],
    );
    check(
        &scene("<shape type=\"obj\">\n<string name=\"filename\" value=\"broken.obj\"/>\n</shape>"),
        "type=\"obj\"",
        &["<shape type=\"obj\">", "broken.obj"],
    );
    check(
        &scene("<shape type=\"obj\">\n<boolean name=\"face_normals\" value=\"true\"/>\n</shape>"),
        "type=\"obj\"",
        &["<shape type=\"obj\">", "filename"],
    );
}

#[test]
fn bad_values() {
    fails_at(
        &scene(&rect(&wave(r#"<string name="model" value="hs"/>"#))),
        "type=\"wave\"",
        &["<bsdf type=\"wave\">", "unknown model 'hs'"],
    );
    fails_at(
        &scene("<shape type=\"sphere\">\n<float name=\"radius\" value=\"-1\"/>\n</shape>"),
        "type=\"sphere\"",
        &["<shape type=\"sphere\">", "radius = -1"],
    );
    fails_at(
        &scene("<shape type=\"cylinder\">\n<float name=\"radius\" value=\"0\"/>\n</shape>"),
        "type=\"cylinder\"",
        &["<shape type=\"cylinder\">", "radius = 0"],
    );
    fails_at(
        &scene(
            r#"<shape type="cylinder"><point name="p0" value="1, 1, 1"/><point name="p1" value="1, 1, 1"/></shape>"#,
        ),
        "type=\"cylinder\"",
        &["p0 and p1"],
    );
    fails_at(
        &scene(&rect(&wave(r#"<float name="coherence" value="-3"/>"#))),
        "type=\"wave\"",
        &["<bsdf type=\"wave\">", "coherence = -3"],
    );
    fails_at(
        &scene(&rect(&format!(
            "<bsdf type=\"glint\">\n<float name=\"coherence\" value=\"-3\"/>\n{}\n</bsdf>",
            flat(16)
        ))),
        "type=\"glint\"",
        &["<bsdf type=\"glint\">", "coherence = -3"],
    );
    fails_at(
        &scene(&rect(&wave(r#"<integer name="subdivide" value="17"/>"#))),
        "type=\"wave\"",
        &["subdivide = 17 is not within 1 to 16"],
    );
    fails_at(
        &scene(&rect(&wave(r#"<integer name="lobe_kernels" value="17"/>"#))),
        "type=\"wave\"",
        &["lobe_kernels = 17 is not within 0 (every kernel) to 16"],
    );
    fails_at(
        &scene(&rect(&format!(
            "<bsdf type=\"glint\">\n<integer name=\"lobe_kernels\" value=\"-1\"/>\n{}\n</bsdf>",
            flat(16)
        ))),
        "type=\"glint\"",
        &["lobe_kernels = -1 is not within 0 (every kernel) to 16"],
    );
    fails_at(
        &scene(&rect(&wave(r#"<string name="subdivide" value="many"/>"#))),
        "type=\"wave\"",
        &["subdivide = \"many\"", "auto"],
    );
    fails_at(
        &scene(&rect(&wave(
            r#"<string name="subdivide" value="auto"/><float name="accuracy" value="0.1"/>"#,
        ))),
        "type=\"wave\"",
        &["accuracy", "0.1% is not an accuracy from 0.5% to 50%"],
    );
    fails_at(
        &scene(&rect(&wave(r#"<float name="accuracy" value="2"/>"#))),
        "type=\"wave\"",
        &["accuracy applies to subdivide = auto only"],
    );
    fails_at(
        &scene(&rect(&wave(r#"<string name="kernel" value="cubic"/>"#))),
        "type=\"wave\"",
        &["unknown kernel 'cubic'", "linear, curvature"],
    );
    fails_at(
        &scene(&rect(&wave(r#"<float name="uv_scale" value="0"/>"#))),
        "type=\"wave\"",
        &["uv_scale = 0"],
    );
    fails_at(
        &scene(&rect(
            "<bsdf type=\"roughconductor\">\n<float name=\"alpha_u\" value=\"-0.1\"/>\n</bsdf>",
        )),
        "type=\"roughconductor\"",
        &["alpha_u = -0.1"],
    );
    fails_at(
        &scene(&rect(
            "<bsdf type=\"diffuse\">\n<rgb name=\"reflectance\" value=\"0.5, -1, 0.5\"/>\n</bsdf>",
        )),
        "type=\"diffuse\"",
        &["reflectance"],
    );
    fails_at(
        &scene("<emitter type=\"point\">\n<rgb name=\"intensity\" value=\"-1\"/>\n</emitter>"),
        "type=\"point\"",
        &["<emitter type=\"point\">", "intensity"],
    );
    for bsdf in ["conductor", "roughconductor"] {
        fails_at(
            &scene(&rect(&format!(
                "<bsdf type=\"{bsdf}\">\n<string name=\"material\" value=\"unobtainium\"/>\n</bsdf>"
            ))),
            &format!("type=\"{bsdf}\""),
            &[&format!("<bsdf type=\"{bsdf}\">"), "unobtainium"],
        );
    }
    fails_at(
        &scene(&rect(&wave(r#"<string name="material" value="Pt"/>"#))),
        "type=\"wave\"",
        &["<bsdf type=\"wave\">", "Pt"],
    );
    fails_at(
        &scene(&rect(
            "<bsdf type=\"conductor\">\n<string name=\"material\" value=\"Au\"/>\n<float name=\"eta\" value=\"0.2\"/>\n</bsdf>",
        )),
        "type=\"conductor\"",
        &["<bsdf type=\"conductor\">", "material", "eta", "not both"],
    );
    fails_at(
        &scene(&rect(&wave(
            r#"<string name="material" value="Al"/><float name="eta" value="1.2"/><float name="k" value="7"/>"#,
        ))),
        "type=\"wave\"",
        &["<bsdf type=\"wave\">", "not both"],
    );
    let sensor = |params: &str, film: &str| {
        format!(
            "<scene version=\"3.0.0\">\n<sensor type=\"perspective\">\n{params}\n{film}\n</sensor>\n</scene>"
        )
    };
    // Without fov the sensor has Mitsuba's focal_length of 50mm, which
    // takes no fov_axis.
    load(&sensor("", ""));
    fails_at(
        &sensor(r#"<string name="fov_axis" value="y"/>"#, ""),
        "perspective",
        &[
            "<sensor type=\"perspective\">",
            "\"fov_axis\" goes with \"fov\"",
        ],
    );
    fails_at(
        &sensor(r#"<float name="fov" value="180"/>"#, ""),
        "perspective",
        &["<sensor type=\"perspective\">", "fov = 180"],
    );
    fails_at(
        &sensor(
            r#"<float name="fov" value="40"/><string name="fov_axis" value="z"/>"#,
            "",
        ),
        "perspective",
        &["<sensor type=\"perspective\">", "fov_axis \"z\""],
    );
    fails_at(
        &sensor(
            r#"<float name="fov" value="40"/>"#,
            "<film type=\"hdrfilm\">\n<integer name=\"width\" value=\"0\"/>\n</film>",
        ),
        "hdrfilm",
        &["<film type=\"hdrfilm\">", "width = 0"],
    );
    fails_at(
        &sensor(
            r#"<float name="fov" value="40"/>"#,
            "<sampler type=\"independent\">\n<integer name=\"sample_count\" value=\"0\"/>\n</sampler>",
        ),
        "independent",
        &["<sampler type=\"independent\">", "sample_count = 0"],
    );
    // The same limit as --spp (it was 2^20 here, 65536 there).
    fails_at(
        &sensor(
            r#"<float name="fov" value="40"/>"#,
            "<sampler type=\"independent\">\n<integer name=\"sample_count\" value=\"65537\"/>\n</sampler>",
        ),
        "independent",
        &["sample_count = 65537 is not within 1 to 65536"],
    );
}

#[test]
fn structural_errors() {
    // An area emitter outside a shape, and a second integrator.
    fails_at(
        &scene("<emitter type=\"area\"/>"),
        "type=\"area\"",
        &["<emitter type=\"area\">", "inside the <shape>"],
    );
    fails_at(
        &scene("<integrator type=\"path\"/>\n<integrator type=\"direct\"/>"),
        "type=\"direct\"",
        &["<integrator type=\"direct\">", "a second integrator"],
    );
    // No sensor: at the <scene>.
    let xml = "<!-- a comment -->\n<scene version=\"3.0.0\">\n<shape type=\"sphere\"/>\n</scene>";
    fails_at(xml, "<scene", &["<scene>", "no <sensor>"]);
    // Two sensors: at the second.
    let xml = format!(
        "<scene version=\"3.0.0\">\n{SENSOR}\n<shape type=\"sphere\"/>\n<sensor type=\"perspective\" id=\"second\">\n<float name=\"fov\" value=\"40\"/>\n</sensor>\n</scene>"
    );
    fails_at(
        &xml,
        "second",
        &["<sensor type=\"perspective\">", "second sensor"],
    );
    // Objects where they do not belong.
    fails_at(
        &scene(r#"<film type="hdrfilm"/>"#),
        "hdrfilm\"/>",
        &["<film type=\"hdrfilm\">", "top level"],
    );
    fails_at(
        &scene("<shape type=\"sphere\">\n<shape type=\"disk\"/>\n</shape>"),
        "disk",
        &["<shape type=\"disk\">", "not allowed inside a shape"],
    );
    fails_at(
        &scene(&rect("<bsdf type=\"twosided\"/>")),
        "twosided",
        &["<bsdf type=\"twosided\">", "one nested bsdf"],
    );
    // Objects nested where the plugin takes none used to be dropped without
    // a word (issue 19): an emitter in a bsdf, anything in a sampler, an
    // emitter beside a twosided's bsdf.
    fails_at(
        &scene(&rect(
            "<bsdf type=\"diffuse\">\n<emitter type=\"point\"/>\n</bsdf>",
        )),
        "type=\"point\"",
        &[
            "<emitter type=\"point\">",
            "not allowed inside a diffuse bsdf",
        ],
    );
    fails_at(
        &scene(&rect(
            "<bsdf type=\"roughconductor\">\n<bsdf type=\"diffuse\"/>\n</bsdf>",
        )),
        "type=\"diffuse\"",
        &[
            "<bsdf type=\"diffuse\">",
            "not allowed inside a roughconductor bsdf",
        ],
    );
    fails_at(
        &scene(&rect(
            "<bsdf type=\"plastic\">\n<texture type=\"checkerboard\" name=\"diffuse_reflectance\"/>\n</bsdf>",
        )),
        "checkerboard",
        &["<texture type=\"checkerboard\">", "plastic takes no textures"],
    );
    fails_at(
        &scene(&rect(
            "<bsdf type=\"twosided\"><bsdf type=\"diffuse\"/>\n<emitter type=\"point\"/>\n</bsdf>",
        )),
        "type=\"point\"",
        &[
            "<emitter type=\"point\">",
            "not allowed inside a twosided bsdf",
        ],
    );
    let xml = "<scene version=\"3.0.0\">\n<sensor type=\"perspective\"><float name=\"fov\" value=\"45\"/>\n<sampler type=\"independent\">\n<rfilter type=\"box\"/>\n</sampler>\n</sensor>\n</scene>";
    fails_at(
        xml,
        "type=\"box\"",
        &["<rfilter type=\"box\">", "not allowed inside a sampler"],
    );
}

/// A caller's define (`-D`) that names nothing in the scene, and one whose
/// value the scene cannot use, are errors that name the define first.
#[test]
fn defines_are_checked_and_blamed() {
    let xml = "<scene version=\"3.0.0\">\n<default name=\"width\" value=\"8\"/>\n<sensor type=\"perspective\"><float name=\"fov\" value=\"45\"/><film type=\"hdrfilm\"><integer name=\"width\" value=\"$width\"/></film></sensor>\n</scene>";
    let err = |defines: &[(&str, &str)]| {
        let d: Vec<(String, String)> = defines
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect();
        match Scene::from_str(xml, Path::new(FILE), &d) {
            Ok(_) => panic!("{defines:?} built"),
            Err(e) => (
                matches!(e, waveglint_render::Error::Define { .. }),
                e.to_string(),
            ),
        }
    };
    let (is_define, m) = err(&[("widht", "32")]);
    assert!(is_define, "{m}");
    assert_eq!(
        m,
        "-D widht=32: the scene has no <default name=\"widht\"> and no \"$widht\"; its defaults are width"
    );
    let (is_define, m) = err(&[("width", "0")]);
    assert!(is_define, "{m}");
    assert_eq!(
        m,
        format!("-D width=0: {FILE}:3: <film type=\"hdrfilm\">: width = 0 is not within 1 to 65536 pixels")
    );
    // The same bad value written in the file is the file's error.
    let file_err = load_err(&xml.replace("$width", "0"));
    assert_at(
        &file_err,
        FILE,
        3,
        &["width = 0 is not within 1 to 65536 pixels"],
    );
    // A film of more than 2^28 pixels (65536² asked for 200 GB).
    let tall = xml.replace(
        "</film>",
        "<integer name=\"height\" value=\"8192\"/></film>",
    );
    let d = vec![("width".to_string(), "65536".to_string())];
    let e = Scene::from_str(&tall, Path::new(FILE), &d).err().unwrap();
    assert!(matches!(e, waveglint_render::Error::Define { .. }), "{e}");
    assert!(
        e.to_string()
            .ends_with("65536×8192 pixels is more than the 268435456 a film may have"),
        "{e}"
    );
    let file_err = load_err(&tall.replace("$width", "65536"));
    assert_at(&file_err, FILE, 3, &["65536×8192 pixels is more than"]);
    // A define that a `$name` uses without a <default> is fine.
    let xml2 = xml.replace("$width", "$w");
    let d = vec![("w".to_string(), "4".to_string())];
    let scene = Scene::from_str(&xml2, Path::new(FILE), &d).unwrap();
    assert_eq!(scene.film.width, 4);
}
