//! The measured-surface path through the real binary: a measured-like map
//! written as X3P, then fill → level → periodize → lobe and render, and the
//! bad files that must fail cleanly (docs/measured-surfaces.md).

use std::io::{Read, Write};
use std::path::Path;

mod common;
use common::{fails, p, succeeds};

#[test]
fn from_a_measured_like_x3p_to_a_lobe_and_a_render() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let raw = p(d, "raw.x3p");
    succeeds(&[
        "heightfield",
        "generate",
        "measured-like",
        "--size",
        "160x128",
        "--out",
        &raw,
        "--seed",
        "3",
    ]);
    let info = succeeds(&["heightfield", "info", &raw]);
    assert!(
        info.contains("160 x 128 points of 1 x 1 µm") && info.contains("first at (12.5, -40)"),
        "{info}"
    );
    assert!(info.contains("pass --fill"), "{info}");

    // Invalid points are an error unless filled.
    let lobe = p(d, "lobe.exr");
    let lobe_args = |hf: &str| -> Vec<String> {
        [
            "lobe",
            "--heightfield",
            hf,
            "--incident",
            "0.1,0",
            "--coherence",
            "6",
            "--resolution",
            "24",
            "--out",
            &lobe,
        ]
        .map(String::from)
        .to_vec()
    };
    let args = lobe_args(&raw);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    fails(&args, 1, "points are invalid", Some(&lobe));
    let mut filled = args.clone();
    filled.push("--fill");
    assert!(succeeds(&filled).contains("filled"));
    std::fs::remove_file(&lobe).unwrap();

    // fill → level → periodize, through X3P, GSF and EXR.
    let (f, l, t, e) = (p(d, "f.x3p"), p(d, "l.gsf"), p(d, "t.x3p"), p(d, "t.exr"));
    assert!(succeeds(&["heightfield", "fill", &raw, &f]).contains("0 invalid"));
    succeeds(&["heightfield", "level", &f, &l, "--order", "2"]);
    assert!(
        succeeds(&["heightfield", "periodize", &l, &t, "--blend", "16"])
            .contains("144 x 112 points")
    );
    succeeds(&["heightfield", "convert", &t, &e]);
    let info = succeeds(&["heightfield", "info", &e]);
    for needle in [
        "rms slope",
        "Sa ",
        "Sq ",
        "Ssk",
        "Sku",
        "Sp ",
        "Sv ",
        "Sz ",
        "Sdq",
        "Sdr",
        "Sal",
        "Str",
    ] {
        assert!(info.contains(needle), "{needle}: {info}");
    }
    let args = lobe_args(&t);
    succeeds(&args.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(Path::new(&lobe).exists());

    // The renderer's filename takes the X3P as it is.
    let scene = p(d, "scene.xml");
    std::fs::write(
        &scene,
        format!(
            r#"<scene version="3.0.0">
    <sensor type="perspective">
        <float name="fov" value="30"/>
        <transform name="to_world"><lookat origin="0, -0.085, 0.085" target="0, 0, 0" up="0, 0, 1"/></transform>
        <film type="hdrfilm"><integer name="width" value="16"/><integer name="height" value="12"/></film>
        <sampler type="independent"><integer name="sample_count" value="1"/></sampler>
    </sensor>
    <emitter type="point">
        <point name="position" x="0" y="0.085" z="0.085"/>
        <spectrum name="intensity" value="0.002"/>
    </emitter>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.025"/></transform>
        <bsdf type="wave">
            <float name="uv_scale" value="50000"/>
            <heightfield type="file"><string name="filename" value="{t}"/></heightfield>
        </bsdf>
    </shape>
</scene>"#
        ),
    )
    .unwrap();
    let image = p(d, "render.exr");
    succeeds(&["render", &scene, "-o", &image, "--wavelength", "0.5"]);
    let img = exr::prelude::read_first_rgba_layer_from_file(
        &image,
        |res, _| vec![0f32; res.width() * res.height()],
        |px: &mut Vec<f32>, pos, (r, _g, _b, _a): (f32, f32, f32, f32)| {
            px[pos.y() * 16 + pos.x()] = r
        },
    )
    .unwrap();
    assert!(
        img.layer_data.channel_data.pixels.iter().any(|&v| v > 0.0),
        "a black render"
    );
}

#[test]
fn bad_measured_files_fail_with_one_line_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let good = p(d, "good.x3p");
    succeeds(&[
        "heightfield",
        "generate",
        "measured-like",
        "--size",
        "32",
        "--out",
        &good,
    ]);
    let bytes = std::fs::read(&good).unwrap();
    let out = p(d, "out.exr");
    let case = |name: &str, contents: &[u8], needle: &str| {
        let path = p(d, name);
        std::fs::write(&path, contents).unwrap();
        fails(
            &["heightfield", "convert", &path, &out],
            1,
            needle,
            Some(&out),
        );
    };
    case("text.x3p", b"hello, not a zip", "not a zip archive");
    case("cut.x3p", &bytes[..bytes.len() / 2], "not a zip archive");

    // A zip that is not an X3P, and one whose main.xml was edited after
    // its checksum was taken.
    case(
        "nomain.x3p",
        &rezip(&bytes, |n, b| (n != "main.xml").then_some(b)),
        "no main.xml",
    );
    let tampered = rezip(&bytes, |n, b| {
        Some(if n == "main.xml" {
            String::from_utf8(b)
                .unwrap()
                .replace("<SizeX>32", "<SizeX>31")
                .into_bytes()
        } else {
            b
        })
    });
    case("tampered.x3p", &tampered, "checksum mismatch");
    case(
        "huge.gsf",
        b"Gwyddion Simple Field 1.0\nXRes = 100000\nYRes = 100000\n\0\0\0",
        "at most",
    );
    case(
        "short.gsf",
        b"Gwyddion Simple Field 1.0\nXRes = 2\nYRes = 2\n\0\0\0\0\0\0\0\0",
        "need 16",
    );
}

/// The zip `bytes` with each member replaced by `edit(name, contents)`, or
/// left out where that is `None`.
fn rezip(bytes: &[u8], edit: impl Fn(&str, Vec<u8>) -> Option<Vec<u8>>) -> Vec<u8> {
    let mut src = zip::ZipArchive::new(std::io::Cursor::new(bytes)).unwrap();
    let mut w = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    for i in 0..src.len() {
        let mut f = src.by_index(i).unwrap();
        let name = f.name().unwrap().to_string();
        let mut data = Vec::new();
        f.read_to_end(&mut data).unwrap();
        if let Some(data) = edit(&name, data) {
            w.start_file(name, zip::write::SimpleFileOptions::default())
                .unwrap();
            w.write_all(&data).unwrap();
        }
    }
    w.finish().unwrap().into_inner()
}
