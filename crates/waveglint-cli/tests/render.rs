//! The `render` command through the real binary: its files, crops, single
//! wavelengths, errors, a paper scene's missing assets and a scene's
//! automatic subdivision.

use std::path::Path;

mod common;
use common::{fails, p, read_rgb_exr, stderr, waveglint};

/// A tiny scene in `dir`: a 5 cm wave patch with a small isotropic
/// heightfield, seen at 45° with the light opposite, `$width`×16 pixels.
fn render_scene(dir: &Path) -> String {
    let f = p(dir, "scene.xml");
    std::fs::write(
        &f,
        r#"<scene version="3.0.0">
    <default name="width" value="24"/>
    <sensor type="perspective">
        <float name="fov" value="30"/>
        <transform name="to_world">
            <lookat origin="0, -0.085, 0.085" target="0, 0, 0" up="0, 0, 1"/>
        </transform>
        <film type="hdrfilm">
            <integer name="width" value="$width"/>
            <integer name="height" value="16"/>
            <!-- One sample at each pixel's centre, the paper's grid. -->
            <rfilter type="box"/>
        </film>
        <sampler type="stratified">
            <integer name="sample_count" value="1"/>
            <boolean name="jitter" value="false"/>
        </sampler>
    </sensor>
    <emitter type="point">
        <point name="position" x="0" y="0.085" z="0.085"/>
        <spectrum name="intensity" value="0.002"/>
    </emitter>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.025"/></transform>
        <bsdf type="wave">
            <float name="uv_scale" value="50000"/>
            <heightfield type="isotropic">
                <integer name="size" value="32"/>
                <float name="correlation" value="4"/>
            </heightfield>
        </bsdf>
    </shape>
</scene>
"#,
    )
    .unwrap();
    f
}

/// A PNG's width and height from its IHDR chunk.
fn png_size(path: &str) -> (u32, u32) {
    let b = std::fs::read(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    assert_eq!(&b[..8], b"\x89PNG\r\n\x1a\n", "{path} is not a PNG");
    assert_eq!(&b[12..16], b"IHDR");
    let be = |i: usize| u32::from_be_bytes([b[i], b[i + 1], b[i + 2], b[i + 3]]);
    (be(16), be(20))
}

#[test]
fn render_writes_exr_and_png() {
    let dir = tempfile::tempdir().unwrap();
    let scene = render_scene(dir.path());
    let (exr, png) = (p(dir.path(), "out.exr"), p(dir.path(), "out.png"));
    let o = waveglint(&["render", &scene, "-o", &exr, "--png", &png]);
    assert!(o.status.success(), "render failed: {}", stderr(&o));
    let (w, h, px) = read_rgb_exr(&exr);
    assert_eq!((w, h), (24, 16));
    // Finite (spectral colours may leave the sRGB gamut, so not clamped).
    assert!(px.iter().flatten().all(|v| v.is_finite()));
    // The highlight is on the patch in the middle of the frame.
    assert!(px.iter().any(|p| p[1] > 0.0), "the image is black");
    assert_eq!(png_size(&png), (24, 16));
    assert!(stderr(&o).contains("24×16"), "{}", stderr(&o));

    // -D overrides the scene's <default>.
    let wide = p(dir.path(), "wide.exr");
    let o = waveglint(&[
        "render", &scene, "-o", &wide, "-D", "width=20", "--spp", "1",
    ]);
    assert!(o.status.success(), "render -D failed: {}", stderr(&o));
    assert_eq!(read_rgb_exr(&wide).0, 20);

    // --spacing: the default is wavenumber; the paper's equal-λ bins colour
    // the same highlight slightly differently.
    let mut images = Vec::new();
    for spacing in ["wavenumber", "wavelength"] {
        let f = p(dir.path(), &format!("{spacing}.exr"));
        let o = waveglint(&["render", &scene, "-o", &f, "--spacing", spacing]);
        assert!(
            o.status.success(),
            "render --spacing {spacing}: {}",
            stderr(&o)
        );
        images.push(read_rgb_exr(&f).2);
    }
    assert_eq!(images[0], px, "the default spacing is wavenumber");
    assert_ne!(images[1], px, "the spacing changes nothing");
    assert!(images[1].iter().flatten().all(|v| v.is_finite()));
}

#[test]
fn render_crop_and_single_wavelength() {
    let dir = tempfile::tempdir().unwrap();
    let scene = render_scene(dir.path());
    let full = p(dir.path(), "full.exr");
    let o = waveglint(&["render", &scene, "-o", &full, "--wavelength", "0.4"]);
    assert!(o.status.success(), "render failed: {}", stderr(&o));
    let (w, h, all) = read_rgb_exr(&full);
    assert_eq!((w, h), (24, 16));
    // One wavelength renders grey.
    assert!(all.iter().all(|p| p[0] == p[1] && p[1] == p[2]));
    assert!(all.iter().any(|p| p[1] > 0.0), "the image is black");

    let (exr, png) = (p(dir.path(), "crop.exr"), p(dir.path(), "crop.png"));
    let o = waveglint(&[
        "render",
        &scene,
        "-o",
        &exr,
        "--png",
        &png,
        "--wavelength",
        "0.4",
        "--crop",
        "5,3,10,7",
    ]);
    assert!(o.status.success(), "render --crop failed: {}", stderr(&o));
    let (cw, ch, crop) = read_rgb_exr(&exr);
    assert_eq!((cw, ch), (10, 7));
    assert_eq!(png_size(&png), (10, 7));
    // A crop is exactly that part of the frame.
    for y in 0..7 {
        for x in 0..10 {
            assert_eq!(crop[y * 10 + x], all[(y + 3) * 24 + x + 5], "pixel {x},{y}");
        }
    }
}

#[test]
fn render_errors() {
    let dir = tempfile::tempdir().unwrap();
    let scene = render_scene(dir.path());
    let out = p(dir.path(), "out.exr");
    let png = p(dir.path(), "out.png");

    // A bad scene: exit 1, one line naming file:line:, no output.
    let bad = p(dir.path(), "bad.xml");
    std::fs::write(
        &bad,
        std::fs::read_to_string(&scene)
            .unwrap()
            .replace("type=\"wave\"", "type=\"velvet\""),
    )
    .unwrap();
    let line = std::fs::read_to_string(&bad)
        .unwrap()
        .lines()
        .position(|l| l.contains("velvet"))
        .unwrap()
        + 1;
    let at = format!("{bad}:{line}:");
    fails(
        &["render", &bad, "-o", &out, "--png", &png],
        1,
        &at,
        Some(&out),
    );
    assert!(!Path::new(&png).exists());
    let o = waveglint(&["render", &bad, "-o", &out]);
    assert!(stderr(&o).contains("velvet"), "{}", stderr(&o));

    // A missing scene file names it.
    let missing = p(dir.path(), "missing.xml");
    fails(
        &["render", &missing, "-o", &out],
        1,
        "missing.xml",
        Some(&out),
    );

    // A crop outside the 24×16 frame: a usage error naming the flag (issue
    // 19: it was exit code 1 with a double negative), no output.
    fails(
        &["render", &scene, "-o", &out, "--crop", "20,0,10,4"],
        2,
        "--crop 20,0,10,4: the crop reaches column 30 and row 4, past the 24×16 frame",
        Some(&out),
    );
    let o = waveglint(&["render", &scene, "-o", &out, "--crop", "0,10,4,10"]);
    assert_ne!(o.status.code(), Some(0));
    assert!(stderr(&o).contains("24×16"), "{}", stderr(&o));

    // Bad --crop syntax and other bad arguments: usage errors.
    for crop in ["1,2,3", "a,b,c,d", "0,0,0,4", "-1,0,4,4", "1,2,3,4,5"] {
        let arg = format!("--crop={crop}");
        fails(
            &["render", &scene, "-o", &out, &arg],
            2,
            "X,Y,W,H",
            Some(&out),
        );
    }
    fails(
        &["render", &scene, "-o", &out, "-D", "width"],
        2,
        "NAME=VALUE",
        Some(&out),
    );
    fails(
        &["render", &scene, "-o", &p(dir.path(), "out.png")],
        2,
        "exr",
        None,
    );
    fails(
        &["render", &scene, "-o", &out, "--wavelength=-0.4"],
        2,
        "wavelength",
        Some(&out),
    );
    // --spacing: two names, and only for spectral renders.
    fails(
        &["render", &scene, "-o", &out, "--spacing", "lambda"],
        2,
        "expected wavenumber or wavelength",
        Some(&out),
    );
    fails(
        &[
            "render",
            &scene,
            "-o",
            &out,
            "--wavelength",
            "0.4",
            "--spacing",
            "wavelength",
        ],
        2,
        "--spacing",
        Some(&out),
    );
    // A -D that breaks the scene is the flag's error, at the scene's place.
    fails(
        &["render", &scene, "-o", &out, "-D", "width=0"],
        2,
        "-D width=0: ",
        Some(&out),
    );

    // An environment map that is not latitude-longitude: at its element.
    let square = p(dir.path(), "square.exr");
    waveglint::image::write_rgb_exr(Path::new(&square), 8, 8, &[[1.0; 3]; 64]).unwrap();
    let env = p(dir.path(), "env.xml");
    std::fs::write(
        &env,
        std::fs::read_to_string(&scene).unwrap().replace(
            "<emitter type=\"point\">",
            &format!("<emitter type=\"envmap\"><string name=\"filename\" value=\"{square}\"/></emitter>\n    <emitter type=\"point\">"),
        ),
    )
    .unwrap();
    fails(
        &["render", &env, "-o", &out, "--png", &png],
        1,
        "width = 2 × height",
        Some(&out),
    );
    assert!(!Path::new(&png).exists());
}

/// A paper scene whose generated files are missing fails in one line that
/// names the file and says how to make them.
#[test]
fn missing_scene_assets_say_how_to_make_them() {
    let dir = tempfile::tempdir().unwrap();
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/tumbler.xml");
    let assets = format!("assets={}", dir.path().display());
    let out = p(dir.path(), "t.exr");
    let args = [
        "render", scene, "-D", &assets, "-D", "width=8", "-D", "height=8", "-o", &out,
    ];
    fails(&args, 1, "waveglint scene generate", Some(&out));
}

/// `<string name="subdivide" value="auto"/>` in a scene: `render` prints
/// the plan, and the frame equals the one rendered with the subdivision it
/// names by hand (at this target the plan keeps the paper's position cut,
/// so nothing else differs). An accuracy no plan reaches fails in one line.
#[test]
fn automatic_subdivision_in_a_scene() {
    let dir = tempfile::tempdir().unwrap();
    let scene = |subdivide: &str, rms: f64| {
        let f = p(dir.path(), &format!("auto-{}-{rms}.xml", subdivide.len()));
        let text = format!(
            r#"<scene version="3.0.0">
    <integrator type="direct"/>
    <sensor type="perspective">
        <float name="fov" value="30"/>
        <transform name="to_world"><lookat origin="0, -0.085, 0.085" target="0, 0, 0" up="0, 0, 1"/></transform>
        <film type="hdrfilm"><integer name="width" value="24"/><integer name="height" value="16"/><rfilter type="box"/></film>
        <sampler type="stratified"><integer name="sample_count" value="1"/><boolean name="jitter" value="false"/></sampler>
    </sensor>
    <emitter type="point"><point name="position" x="0" y="0.085" z="0.085"/><rgb name="intensity" value="0.002"/></emitter>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.025"/></transform>
        <bsdf type="wave">
            <float name="uv_scale" value="50000"/>
            <string name="heightfield" value="isotropic"/>
            <integer name="size" value="64"/>
            <float name="rms_height" value="{rms}"/>
            <float name="correlation" value="6"/>
            {subdivide}
        </bsdf>
    </shape>
</scene>"#
        );
        std::fs::write(&f, text).unwrap();
        f
    };
    let render = |file: &str, out: &str| {
        waveglint(&[
            "render",
            file,
            "--wavelength",
            "0.5",
            "-o",
            &p(dir.path(), out),
        ])
    };
    let auto = scene(
        r#"<string name="subdivide" value="auto"/><float name="accuracy" value="5"/>"#,
        0.3,
    );
    let o = render(&auto, "auto.exr");
    assert!(o.status.success(), "{}", stderr(&o));
    let err = stderr(&o);
    let line = err
        .lines()
        .find(|l| l.starts_with("material 0: subdivide auto: "))
        .expect(&err);
    let n: String = line["material 0: subdivide auto: ".len()..]
        .chars()
        .take_while(char::is_ascii_digit)
        .collect();
    assert!(
        line.contains("position cut 3σ_c") && line.contains("predicted"),
        "{line}"
    );
    assert_ne!(
        n, "1",
        "a subdivision that changes nothing tests nothing: {line}"
    );
    let fixed = scene(&format!(r#"<integer name="subdivide" value="{n}"/>"#), 0.3);
    let o = render(&fixed, "fixed.exr");
    assert!(o.status.success(), "{}", stderr(&o));
    let read = |f: &str| {
        waveglint_render::Image::read_exr(Path::new(&p(dir.path(), f)))
            .unwrap()
            .0
            .rgb
    };
    assert_eq!(read("auto.exr"), read("fixed.exr"), "{line}");
    let one = scene(r#"<integer name="subdivide" value="1"/>"#, 0.3);
    assert!(render(&one, "one.exr").status.success());
    assert_ne!(read("auto.exr"), read("one.exr"));
    // Inside a mask, the same plan is printed.
    let masked = p(dir.path(), "masked.xml");
    let text = std::fs::read_to_string(&auto).unwrap().replace(
        r#"<bsdf type="wave">"#,
        r#"<bsdf type="mask"><float name="opacity" value="0.5"/><bsdf type="wave">"#,
    );
    std::fs::write(&masked, text.replace("</bsdf>", "</bsdf></bsdf>")).unwrap();
    let o = render(&masked, "masked.exr");
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).lines().any(|l| l == line), "{}", stderr(&o));
    // 0.5% is beyond 16×16 linear kernels on a rougher surface.
    let hard = scene(
        r#"<string name="subdivide" value="auto"/><float name="accuracy" value="0.5"/>"#,
        1.5,
    );
    fails(
        &[
            "render",
            &hard,
            "--wavelength",
            "0.36",
            "-o",
            &p(dir.path(), "hard.exr"),
        ],
        1,
        "no subdivision up to 16×16",
        Some(&p(dir.path(), "hard.exr")),
    );
}
