//! A frame rendered in tiles through the real binary (issue 20, route 1):
//! `render --tiles N --tile I` and `animate --frame K --tiles N --tile I`
//! write parts that `assemble` puts together into exactly the frame one
//! process renders, and `assemble` refuses parts that do not make a frame.

use std::path::Path;

mod common;
use common::{fails, p, succeeds};
use waveglint_render::Image;

/// A small scene with every layer lit: a wave patch on a diffuse floor
/// beside a diffuse wall, a point light at `$light_x` (direct and indirect point light) and a
/// constant sky (other light), path traced; 32×18 pixels.
fn scene(dir: &Path) -> String {
    let f = p(dir, "scene.xml");
    std::fs::write(
        &f,
        r#"<scene version="3.0.0">
    <default name="width" value="32"/>
    <default name="height" value="18"/>
    <default name="light_x" value="0"/>
    <integrator type="path"/>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0, -0.085, 0.085" target="0, 0, 0" up="0, 0, 1"/>
        </transform>
        <film type="hdrfilm">
            <integer name="width" value="$width"/>
            <integer name="height" value="$height"/>
            <rfilter type="box"/>
        </film>
        <sampler type="independent">
            <integer name="sample_count" value="2"/>
        </sampler>
    </sensor>
    <emitter type="point">
        <point name="position" x="$light_x" y="0.085" z="0.085"/>
        <spectrum name="intensity" value="0.002"/>
    </emitter>
    <emitter type="constant">
        <rgb name="radiance" value="0.2"/>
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
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.2"/>
            <translate z="-0.002"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.5"/>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.05"/>
            <rotate y="1" angle="-90"/>
            <translate x="0.03"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.8"/>
        </bsdf>
    </shape>
</scene>
"#,
    )
    .unwrap();
    f
}

/// An EXR written by waveglint and its header's text attributes.
fn read(path: &str) -> (Image, Vec<(String, String)>) {
    Image::read_exr(Path::new(path)).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn attribute(attributes: &[(String, String)], name: &str) -> Option<String> {
    attributes
        .iter()
        .find(|(n, _)| n == name)
        .map(|(_, v)| v.clone())
}

/// The bits of every value, the sum's and each layer's, with the layers'
/// names: equal exactly when the images are bit for bit the same.
fn bits(image: &Image) -> (u32, u32, Vec<(String, Vec<u32>)>) {
    let of = |px: &[[f32; 3]]| px.iter().flatten().map(|v| v.to_bits()).collect();
    let mut all = vec![(String::new(), of(&image.rgb))];
    all.extend(image.layers.iter().map(|l| (l.name.clone(), of(&l.rgb))));
    (image.width, image.height, all)
}

/// Every layer has light somewhere: the comparison covers them all.
fn assert_lit(image: &Image) {
    let names: Vec<&str> = image.layers.iter().map(|l| l.name.as_str()).collect();
    assert_eq!(
        names,
        ["other_light", "point_direct", "point_indirect"],
        "layers"
    );
    for l in &image.layers {
        assert!(
            l.rgb.iter().any(|p| p[1] > 0.0),
            "layer {} is black",
            l.name
        );
    }
}

#[test]
fn render_in_tiles_and_assemble_is_the_single_process_frame() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let scene = scene(d);
    let flags = ["--spp-indirect", "3", "--seed", "5", "--samples", "4"];
    let run = |extra: &[&str]| {
        let mut args = vec!["render", scene.as_str()];
        args.extend_from_slice(&flags);
        args.extend_from_slice(extra);
        succeeds(&args);
    };
    let full = p(d, "full.exr");
    run(&["-o", &full]);
    let (frame, full_attrs) = read(&full);
    assert_lit(&frame);
    // A whole-frame render writes the header too, as a crop of all of it.
    assert_eq!(
        attribute(&full_attrs, "waveglint.crop").as_deref(),
        Some("0,0,32,18")
    );
    assert_eq!(
        attribute(&full_attrs, "waveglint.tile").as_deref(),
        Some("-")
    );

    let parts: Vec<String> = (0..3).map(|i| p(d, &format!("part_{i}.exr"))).collect();
    for (i, part) in parts.iter().enumerate() {
        let png = p(d, &format!("part_{i}.png"));
        run(&[
            "--tiles",
            "3",
            "--tile",
            &i.to_string(),
            "-o",
            part,
            "--png",
            &png,
        ]);
        let (image, attrs) = read(part);
        assert_eq!((image.width, image.height), (32, 6), "tile {i}");
        let get = |n: &str| attribute(&attrs, n);
        assert_eq!(get("waveglint.frame").as_deref(), Some("32,18"));
        assert_eq!(
            get("waveglint.crop"),
            Some(format!("0,{},32,6", 6 * i)),
            "tile {i}"
        );
        assert_eq!(get("waveglint.tile"), Some(format!("{i}/3")));
        assert_eq!(
            get("waveglint.key"),
            attribute(&full_attrs, "waveglint.key")
        );
        assert!(
            Path::new(&png).exists(),
            "--png with --tiles: the part's PNG"
        );
    }

    // In any order.
    let (out, png) = (p(d, "frame.exr"), p(d, "frame.png"));
    succeeds(&[
        "assemble", &parts[2], &parts[0], &parts[1], "-o", &out, "--png", &png,
    ]);
    let (assembled, attrs) = read(&out);
    assert_eq!(bits(&assembled), bits(&frame), "3 tiles assembled ≠ render");
    assert!(Path::new(&png).exists());
    assert_eq!(
        attribute(&attrs, "waveglint.key"),
        attribute(&full_attrs, "waveglint.key")
    );
    assert_eq!(
        attribute(&attrs, "waveglint.assembled").as_deref(),
        Some("3 parts")
    );

    // Crops given by hand assemble too.
    let (top, bottom) = (p(d, "top.exr"), p(d, "bottom.exr"));
    run(&["--crop", "0,0,32,11", "-o", &top]);
    run(&["--crop", "0,11,32,7", "-o", &bottom]);
    assert_eq!(
        attribute(&read(&top).1, "waveglint.tile").as_deref(),
        Some("-")
    );
    let crops = p(d, "crops.exr");
    succeeds(&["assemble", &top, &bottom, "-o", &crops]);
    assert_eq!(
        bits(&read(&crops).0),
        bits(&frame),
        "crops assembled ≠ render"
    );
}

/// The animate run's flags: light_x over three frames.
fn animate_args<'a>(scene: &'a str, out: &'a str) -> Vec<&'a str> {
    vec![
        "animate",
        scene,
        "--vary",
        "light_x=-0.02:0.03",
        "--frames",
        "3",
        "--out",
        out,
        "--spp-indirect",
        "2",
        "--samples",
        "4",
    ]
}

fn names(dir: &str) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn animate_one_frame_in_tiles_assembles_into_the_full_runs_frame() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let scene = scene(d);
    let all = p(d, "all");
    succeeds(&animate_args(&scene, &all));
    let (expected, expected_attrs) = read(&p(Path::new(&all), "frame_0001.exr"));
    assert_lit(&expected);
    // The frames differ: frame 1 is not frame 0 by accident.
    assert_ne!(
        bits(&read(&p(Path::new(&all), "frame_0000.exr")).0),
        bits(&expected)
    );

    // --frame 1 alone: that frame, EXR and PNG, no animation.
    let one = p(d, "one");
    let mut args = animate_args(&scene, &one);
    args.extend(["--frame", "1"]);
    succeeds(&args);
    assert_eq!(names(&one), ["frame_0001.exr", "frame_0001.png"]);
    let (single, _) = read(&p(Path::new(&one), "frame_0001.exr"));
    assert_eq!(
        bits(&single),
        bits(&expected),
        "--frame 1 ≠ the run's frame 1"
    );

    // --frame 1 in two tiles, then assembled.
    let parts = p(d, "parts");
    for i in ["0", "1"] {
        let mut args = animate_args(&scene, &parts);
        args.extend(["--frame", "1", "--tiles", "2", "--tile", i]);
        succeeds(&args);
    }
    assert_eq!(
        names(&parts),
        ["frame_0001.part_0_of_2.exr", "frame_0001.part_1_of_2.exr"]
    );
    let part_files: Vec<String> = names(&parts)
        .iter()
        .map(|n| p(Path::new(&parts), n))
        .collect();
    let (_, attrs) = read(&part_files[1]);
    assert_eq!(attribute(&attrs, "waveglint.tile").as_deref(), Some("1/2"));
    assert_eq!(
        attribute(&attrs, "waveglint.crop").as_deref(),
        Some("0,9,32,9")
    );
    let out = p(d, "frame_0001.exr");
    succeeds(&["assemble", &part_files[0], &part_files[1], "-o", &out]);
    let (assembled, attrs) = read(&out);
    assert_eq!(
        bits(&assembled),
        bits(&expected),
        "2 tiles of --frame 1 assembled ≠ the run's frame 1"
    );
    assert_eq!(
        attribute(&attrs, "waveglint.key"),
        attribute(&expected_attrs, "waveglint.key")
    );

    // Frame K must be one of the frames; a tile must be of one frame.
    let bad = p(d, "bad");
    let mut args = animate_args(&scene, &bad);
    args.extend(["--frame", "3"]);
    fails(&args, 2, "numbered 0 to 2", None);
    let mut args = animate_args(&scene, &bad);
    args.extend(["--tiles", "2", "--tile", "0"]);
    fails(&args, 2, "--frame", None);
    assert!(!Path::new(&bad).exists() || names(&bad).is_empty());
}

#[test]
fn assemble_refuses_parts_that_do_not_make_a_frame() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let scene = scene(d);
    let part = |i: u32, extra: &[&str]| -> String {
        let tag = if extra.is_empty() { "" } else { "other_" };
        let f = p(d, &format!("{tag}part_{i}.exr"));
        let mut args = vec!["render", scene.as_str(), "--tiles", "3", "--samples", "2"];
        let i_s = i.to_string();
        args.extend(["--tile", &i_s, "-o", &f]);
        args.extend_from_slice(extra);
        succeeds(&args);
        f
    };
    let parts: Vec<String> = (0..3).map(|i| part(i, &[])).collect();
    let other = part(1, &["-D", "light_x=0.01"]);
    let (out, png) = (p(d, "frame.exr"), p(d, "frame.png"));
    let refuse = |inputs: &[&str], needle: &str| {
        let mut args = vec!["assemble"];
        args.extend_from_slice(inputs);
        args.extend(["-o", &out, "--png", &png]);
        fails(&args, 1, needle, Some(&out));
        assert!(!Path::new(&png).exists(), "{inputs:?} left {png}");
    };
    // A part of another scene (another -D).
    refuse(
        &[&parts[0], &other, &parts[2]],
        "come from different scenes or render settings",
    );
    // Another setting is another key too.
    let spp = p(d, "spp_2.exr");
    succeeds(&[
        "render",
        &scene,
        "--tiles",
        "3",
        "--tile",
        "2",
        "--samples",
        "3",
        "-o",
        &spp,
    ]);
    refuse(
        &[&parts[0], &parts[1], &spp],
        "different scenes or render settings",
    );
    // A missing part.
    refuse(&[&parts[0], &parts[2]], "tile 1 of 3 is missing");
    refuse(&[&parts[0], &parts[2]], "rows 6 to 11 are missing");
    // A part given twice.
    refuse(
        &[&parts[0], &parts[1], &parts[1], &parts[2]],
        "a part is given twice or the parts overlap",
    );
    // A file that is not a part: an EXR without the header, not an EXR,
    // not there; each named.
    let env = p(d, "studio.exr");
    succeeds(&["envmap", "studio", "--out", &env]);
    refuse(&[&parts[0], &env], "studio.exr: not a waveglint part");
    let text = p(d, "notes.exr");
    std::fs::write(&text, "not an image").unwrap();
    refuse(&[&text, &parts[0]], "notes.exr: cannot read EXR");
    refuse(&[&parts[0], &p(d, "absent.exr")], "absent.exr");
    // All of them: it works.
    succeeds(&["assemble", &parts[0], &parts[1], &parts[2], "-o", &out]);
}

#[test]
fn bad_tile_flags_are_usage_errors() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let scene = scene(d);
    let out = p(d, "part.exr");
    let render = |extra: &[&str], needle: &str| {
        let mut args = vec!["render", scene.as_str(), "-o", &out];
        args.extend_from_slice(extra);
        fails(&args, 2, needle, Some(&out));
    };
    render(
        &["--tile", "3", "--tiles", "3"],
        "--tiles 3 --tile 3: tile 3 of 3",
    );
    render(&["--tiles", "3", "--tile", "3"], "numbered 0 to 2");
    render(&["--tiles", "19", "--tile", "0"], "1 to 18 bands of rows");
    render(&["--tiles", "0", "--tile", "0"], "not a tile count");
    render(&["--tiles", "3"], "--tile");
    render(&["--tile", "1"], "--tiles");
    render(
        &["--tiles", "3", "--tile", "1", "--crop", "0,0,4,4"],
        "cannot be used with",
    );
    // assemble: no parts, an output that is not an EXR.
    fails(&["assemble", "-o", &out], 2, "PART.exr", Some(&out));
    fails(
        &["assemble", &out, "-o", &p(d, "frame.png")],
        2,
        "ending in .exr",
        None,
    );
}
