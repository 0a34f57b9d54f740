//! Against Mitsuba 3 itself (issue 14): scenes that use only standard
//! plugins, rendered by the `mitsuba` package from PyPI (variant
//! `scalar_rgb`) and by this renderer, agree within the noise of their
//! sample counts: block means differ by noise alone, measured from two
//! seeds of each renderer (z of the image mean < 3, z_rms of the blocks
//! < 1.3; see `common::images`).
//!
//! This renderer is spectral and Mitsuba's variant RGB: they agree exactly
//! where light meets one colour on its way (a coloured emitter on grey
//! surfaces, or coloured surfaces under white light), since upsampling
//! returns each RGB colour exactly (docs/rendering.md); products of several
//! colours along a path differ by design, so the scenes avoid them.
//!
//! Needs `python3` with `mitsuba` (`pip install mitsuba`). Without it the
//! tests say so and pass, unless `WAVEGLINT_CI=1` (set by `.ci/run`, which
//! installs it), where a missing Mitsuba fails them.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::images::{agreement, blocks, noise};
use waveglint_render::{render, RenderSettings, Scene};

const SCRIPT: &str = r#"
import sys, mitsuba as mi, numpy as np
mi.set_variant('scalar_rgb')
scene = mi.load_file(sys.argv[1])
img = np.array(mi.render(scene, spp=int(sys.argv[3]), seed=int(sys.argv[4])), dtype=np.float32)
img[..., :3].astype('<f4').tofile(sys.argv[2])
"#;

/// Whether Mitsuba can be run; panics in CI when it cannot.
fn mitsuba_available() -> bool {
    let ok = Command::new("python3")
        .args(["-c", "import mitsuba; mitsuba.set_variant('scalar_rgb')"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !ok {
        assert!(
            std::env::var("WAVEGLINT_CI").as_deref() != Ok("1"),
            "WAVEGLINT_CI=1 but python3 cannot import mitsuba (pip install mitsuba)"
        );
        eprintln!(
            "skipped: python3 cannot import mitsuba (pip install mitsuba to run this comparison)"
        );
    }
    ok
}

/// Mitsuba's render of `scene` as linear RGB pixels.
fn mitsuba(scene: &Path, spp: u32, seed: u32) -> Vec<[f32; 3]> {
    let dir = scene.parent().unwrap();
    let script = dir.join("render.py");
    std::fs::write(&script, SCRIPT).unwrap();
    let out = dir.join(format!("mitsuba-{seed}.bin"));
    let run = Command::new("python3")
        .arg(&script)
        .arg(scene)
        .arg(&out)
        .arg(spp.to_string())
        .arg(seed.to_string())
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "mitsuba failed: {}",
        String::from_utf8_lossy(&run.stderr)
    );
    let bytes = std::fs::read(&out).unwrap();
    bytes
        .chunks_exact(12)
        .map(|p| {
            std::array::from_fn(|c| f32::from_le_bytes(p[4 * c..4 * c + 4].try_into().unwrap()))
        })
        .collect()
}

/// Writes `xml` (with the studio map beside it as studio.exr) and compares
/// the two renderers at `spp` samples a pixel on `width`-wide frames, by
/// blocks of `b` pixels.
fn compare(name: &str, xml: &str, width: usize, spp: u32, b: usize) {
    if !mitsuba_available() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    compare_in(dir.path(), name, xml, width, spp, b);
}

/// [`compare`] in `dir`, which may hold more files the scene reads.
fn compare_in(dir: &Path, name: &str, xml: &str, width: usize, spp: u32, b: usize) {
    waveglint_render::emitter::studio::studio(128)
        .write_exr(&dir.join("studio.exr"))
        .unwrap();
    let file: PathBuf = dir.join("scene.xml");
    std::fs::write(&file, xml).unwrap();
    let scene = Scene::load(&file, &[]).unwrap_or_else(|e| panic!("{name}: {e}"));
    let ours = |seed| {
        let s = RenderSettings {
            sample_count: Some(spp),
            seed,
            ..RenderSettings::default()
        };
        blocks(&render(&scene, s, None, &|_| {}).unwrap().rgb, width, b)
    };
    let theirs = |seed| blocks(&mitsuba(&file, spp, seed), width, b);
    let (o1, o2, m1, m2) = (ours(1), ours(2), theirs(1), theirs(2));
    let a = agreement(&o1, &m1, noise(&o1, &o2), noise(&m1, &m2));
    eprintln!("{name}: {a:?}");
    assert!(a.z_mean.abs() < 3.0 && a.z_rms < 1.3, "{name}: {a:?}");
}

const CAMERA: &str = r#"<sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world"><lookat origin="0, -6, 2.5" target="0, 0, 0.7" up="0, 0, 1"/></transform>
        <film type="hdrfilm"><integer name="width" value="64"/><integer name="height" value="48"/><rfilter type="box"/></film>
        <sampler type="independent"/>
    </sensor>"#;

const OBJECTS: &str = r#"<shape type="rectangle">
        <transform name="to_world"><scale value="4"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.5"/></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="-1.2" y="0" z="0.7"/><float name="radius" value="0.6"/>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.8"/></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="0" y="0.3" z="0.7"/><float name="radius" value="0.6"/>
        <bsdf type="roughconductor"><float name="alpha" value="0.2"/></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="1.2" y="0" z="0.7"/><float name="radius" value="0.6"/>
        <bsdf type="roughconductor"><string name="distribution" value="ggx"/><float name="alpha_u" value="0.1"/><float name="alpha_v" value="0.4"/></bsdf>
    </shape>"#;

fn scene(integrator: &str, lights: &str, extra: &str) -> String {
    format!(
        "<scene version=\"3.0.0\">\n{integrator}\n{CAMERA}\n{lights}\n{OBJECTS}\n{extra}\n</scene>"
    )
}

#[test]
fn envmap_and_area_light_path_depth_4() {
    let xml = scene(
        r#"<integrator type="path"><integer name="max_depth" value="4"/></integrator>"#,
        r#"<emitter type="envmap"><string name="filename" value="studio.exr"/><float name="scale" value="0.5"/>
            <transform name="to_world"><rotate x="1" angle="90"/></transform></emitter>
        <shape type="rectangle">
            <transform name="to_world"><scale value="0.6"/><rotate x="1" angle="180"/><translate x="1.5" y="0" z="3"/></transform>
            <emitter type="area"><rgb name="radiance" value="8, 7, 6"/></emitter>
        </shape>"#,
        r#"<shape type="sphere"><point name="center" x="0" y="-1.3" z="0.3"/><float name="radius" value="0.3"/>
            <bsdf type="conductor"/></shape>"#,
    );
    compare("envmap + area, path depth 4", &xml, 64, 64, 4);
}

#[test]
fn constant_environment_unbounded_path() {
    let xml = scene(
        r#"<integrator type="path"/>"#,
        r#"<emitter type="constant"><rgb name="radiance" value="0.8"/></emitter>"#,
        "",
    );
    compare("constant, path unbounded", &xml, 64, 64, 4);
}

#[test]
fn point_spot_directional_direct() {
    let xml = scene(
        r#"<integrator type="direct"/>"#,
        r#"<emitter type="point"><point name="position" x="2" y="-2" z="4"/><rgb name="intensity" value="20, 16, 12"/></emitter>
        <emitter type="spot">
            <transform name="to_world"><lookat origin="-3, -1, 3" target="0, 0, 0.5" up="0, 0, 1"/></transform>
            <rgb name="intensity" value="30"/><float name="cutoff_angle" value="25"/>
        </emitter>
        <emitter type="directional"><vector name="direction" x="0.3" y="0.5" z="-1"/><rgb name="irradiance" value="0.6, 0.7, 0.9"/></emitter>"#,
        "",
    );
    compare("point, spot, directional, direct", &xml, 64, 16, 4);
}

#[test]
fn sphere_light_coloured_surfaces_hidden_emitters() {
    let xml = scene(
        r#"<integrator type="path"><integer name="max_depth" value="3"/><boolean name="hide_emitters" value="true"/></integrator>"#,
        r#"<shape type="sphere"><point name="center" x="0.5" y="-1" z="2.2"/><float name="radius" value="0.5"/>
            <emitter type="area"><rgb name="radiance" value="5"/></emitter></shape>
        <shape type="disk"><transform name="to_world"><scale value="0.5"/><rotate x="1" angle="180"/><translate x="-1.5" y="0.5" z="2.5"/></transform>
            <emitter type="area"><rgb name="radiance" value="4"/></emitter></shape>"#,
        r#"<shape type="rectangle"><transform name="to_world"><scale value="0.5"/><rotate x="1" angle="90"/><translate x="0" y="1.5" z="0.5"/></transform>
            <bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="0.7, 0.3, 0.2"/></bsdf></bsdf></shape>"#,
    );
    compare(
        "sphere and disk lights, coloured wall, hide_emitters, depth 3",
        &xml,
        64,
        64,
        4,
    );
}

/// A floor, a diffuse sphere to be seen through the others, and `objects`,
/// under the studio map and an area light, rendered by `path` of `depth`.
fn glass_scene(depth: i64, light: &str, objects: &str) -> String {
    format!(
        r#"<scene version="3.0.0">
    <integrator type="path"><integer name="max_depth" value="{depth}"/></integrator>
    {CAMERA}
    <emitter type="envmap"><string name="filename" value="studio.exr"/><float name="scale" value="0.5"/>
        <transform name="to_world"><rotate x="1" angle="90"/></transform></emitter>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.8"/><rotate x="1" angle="180"/><translate x="1" y="-1" z="3.5"/></transform>
        <emitter type="area"><rgb name="radiance" value="{light}"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="4"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.5"/></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="0" y="2" z="0.7"/><float name="radius" value="0.7"/>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.7"/></bsdf>
    </shape>
    {objects}
</scene>"#
    )
}

#[test]
fn glass_and_rough_glass_spheres_path() {
    let xml = glass_scene(
        8,
        "6, 5, 4",
        r#"<shape type="sphere"><point name="center" x="-0.9" y="0" z="0.7"/><float name="radius" value="0.7"/>
            <bsdf type="dielectric"/></shape>
        <shape type="sphere"><point name="center" x="0.9" y="0" z="0.7"/><float name="radius" value="0.7"/>
            <bsdf type="roughdielectric"><string name="distribution" value="ggx"/><float name="alpha" value="0.25"/>
                <string name="int_ior" value="water"/></bsdf></shape>"#,
    );
    compare(
        "dielectric and roughdielectric spheres, path",
        &xml,
        64,
        64,
        4,
    );
}

#[test]
fn thin_pane_and_masks_path() {
    let xml = glass_scene(
        8,
        "6, 5, 4",
        r#"<shape type="rectangle">
            <transform name="to_world"><scale x="0.8" y="0.6"/><rotate x="1" angle="90"/><translate x="-0.9" y="0" z="0.7"/></transform>
            <bsdf type="thindielectric"><float name="int_ior" value="1.7"/></bsdf></shape>
        <shape type="rectangle">
            <transform name="to_world"><scale x="0.8" y="0.6"/><rotate x="1" angle="90"/><translate x="0.9" y="0" z="0.7"/></transform>
            <bsdf type="mask"><float name="opacity" value="0.4"/>
                <bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="0.8"/></bsdf></bsdf></bsdf></shape>
        <shape type="sphere"><point name="center" x="0" y="-1.2" z="0.35"/><float name="radius" value="0.35"/>
            <bsdf type="mask"><bsdf type="roughconductor"><float name="alpha" value="0.3"/></bsdf></bsdf></shape>"#,
    );
    compare("thindielectric pane, masks, path", &xml, 64, 64, 4);
}

#[test]
fn plastic_and_roughplastic_spheres_path() {
    let xml = glass_scene(
        6,
        "6",
        r#"<shape type="sphere"><point name="center" x="-0.9" y="0" z="0.7"/><float name="radius" value="0.7"/>
            <bsdf type="plastic"><rgb name="diffuse_reflectance" value="0.2, 0.4, 0.8"/></bsdf></shape>
        <shape type="sphere"><point name="center" x="0.9" y="0" z="0.7"/><float name="radius" value="0.7"/>
            <bsdf type="roughplastic"><string name="distribution" value="ggx"/><float name="alpha" value="0.3"/>
                <rgb name="diffuse_reflectance" value="0.6"/><boolean name="nonlinear" value="true"/></bsdf></shape>
        <shape type="sphere"><point name="center" x="0" y="-1.2" z="0.35"/><float name="radius" value="0.35"/>
            <bsdf type="roughplastic"><float name="int_ior" value="1.8"/></bsdf></shape>"#,
    );
    compare("plastic and roughplastic spheres, path", &xml, 64, 64, 4);
}

/// Mitsuba's `direct` picks one of the three emitters per sample where this
/// renderer evaluates every point light, so Mitsuba's noise here is
/// heavier-tailed than the pooled estimate says: z_mean is −2.5 with its
/// seeds 1 and 2, and its image mean moves by up to 0.7 % between seeds 3–6
/// (0.999, 1.0075, 1.0055, 1.0013 of this renderer's at 128 spp).
#[test]
fn point_lights_through_a_rough_pane_and_on_plastic_direct() {
    let xml = format!(
        r#"<scene version="3.0.0">
    <integrator type="direct"/>
    {CAMERA}
    <emitter type="point"><point name="position" x="1" y="-3" z="4"/><rgb name="intensity" value="30"/></emitter>
    <emitter type="point"><point name="position" x="-1" y="2" z="1.2"/><rgb name="intensity" value="10"/></emitter>
    <emitter type="constant"><rgb name="radiance" value="0.3"/></emitter>
    <shape type="rectangle">
        <transform name="to_world"><scale value="4"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.5"/></bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="0.8" y="0.7"/><rotate x="1" angle="90"/><translate x="-0.9" y="0" z="0.8"/></transform>
        <bsdf type="roughdielectric"><float name="alpha" value="0.6"/></bsdf></shape>
    <shape type="sphere"><point name="center" x="0.9" y="0" z="0.7"/><float name="radius" value="0.7"/>
        <bsdf type="plastic"><rgb name="diffuse_reflectance" value="0.7, 0.5, 0.2"/></bsdf></shape>
</scene>"#
    );
    compare(
        "point lights through a roughdielectric pane, on plastic, direct",
        &xml,
        64,
        64,
        4,
    );
}

/// Conductor spheres under a white environment and an area light, with
/// `eta` and `k` as written.
fn conductor_scene(eta: &str, k: &str) -> String {
    format!(
        r#"<scene version="3.0.0">
    <integrator type="path"><integer name="max_depth" value="3"/></integrator>
    {CAMERA}
    <emitter type="constant"><rgb name="radiance" value="0.6"/></emitter>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.8"/><rotate x="1" angle="180"/><translate x="1" y="-1" z="3.5"/></transform>
        <emitter type="area"><rgb name="radiance" value="6"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="4"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.5"/></bsdf>
    </shape>
    <shape type="sphere"><point name="center" x="-0.9" y="0" z="0.7"/><float name="radius" value="0.7"/>
        <bsdf type="conductor">{eta}{k}</bsdf></shape>
    <shape type="sphere"><point name="center" x="0.9" y="0" z="0.7"/><float name="radius" value="0.7"/>
        <bsdf type="roughconductor"><float name="alpha" value="0.2"/>{eta}{k}</bsdf></shape>
</scene>"#
    )
}

#[test]
fn conductors_with_grey_rgb_eta_and_k() {
    let xml = conductor_scene(
        r#"<rgb name="eta" value="0.4"/>"#,
        r#"<rgb name="k" value="2.8, 2.8, 2.8"/>"#,
    );
    compare("conductors, grey rgb eta and k, path", &xml, 64, 64, 4);
}

/// A coloured η, κ (gold's at the sRGB primaries, roughly) becomes one
/// spectrum here and three Fresnel evaluations in Mitsuba's RGB variant:
/// the images differ by design, but only by F's curvature in η and κ
/// between the channels' values — each channel's mean within 4% of
/// Mitsuba's, and the same ordering of the channels (gold's R > G > B).
#[test]
fn conductors_with_coloured_rgb_eta_and_k_stay_near_mitsubas_rgb() {
    if !mitsuba_available() {
        return;
    }
    let xml = conductor_scene(
        r#"<rgb name="eta" value="0.143, 0.374, 1.442"/>"#,
        r#"<rgb name="k" value="3.983, 2.385, 1.603"/>"#,
    );
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("scene.xml");
    std::fs::write(&file, &xml).unwrap();
    let scene = Scene::load(&file, &[]).unwrap();
    let spp = 32;
    let ours = render(
        &scene,
        RenderSettings {
            sample_count: Some(spp),
            seed: 1,
            ..RenderSettings::default()
        },
        None,
        &|_| {},
    )
    .unwrap()
    .rgb;
    let theirs = mitsuba(&file, spp, 1);
    // The two spheres' half of the frame (rows 10..40 of 48), per channel.
    let mean = |img: &[[f32; 3]], c: usize| {
        let rows = 10..40;
        let n = (rows.len() * 64) as f64;
        rows.flat_map(|y| (0..64).map(move |x| y * 64 + x))
            .map(|i| f64::from(img[i][c]))
            .sum::<f64>()
            / n
    };
    let o: Vec<f64> = (0..3).map(|c| mean(&ours, c)).collect();
    let m: Vec<f64> = (0..3).map(|c| mean(&theirs, c)).collect();
    eprintln!("coloured eta, k: ours {o:?}, Mitsuba RGB {m:?}");
    for c in 0..3 {
        assert!(
            (o[c] / m[c] - 1.0).abs() < 0.04,
            "channel {c}: {} vs {}",
            o[c],
            m[c]
        );
    }
    assert!(o[0] > o[1] && o[1] > o[2], "{o:?}");
}

/// Writes a 16×16 8-bit RGB PNG of coloured stripes and a gradient at
/// `path`, to be decoded from sRGB by both renderers.
fn write_pattern_png(path: &Path) {
    let (w, h) = (16u32, 16u32);
    let mut data = Vec::new();
    for y in 0..h {
        for x in 0..w {
            let stripe = (x / 4 + y / 4) % 2 == 0;
            let r = if stripe { 230 } else { 40 };
            let g = (x * 255 / (w - 1)) as u8;
            let b = (y * 200 / (h - 1)) as u8 + 30;
            data.extend_from_slice(&[r, g, b]);
        }
    }
    let file = std::fs::File::create(path).unwrap();
    let mut enc = png::Encoder::new(std::io::BufWriter::new(file), w, h);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    enc.write_header().unwrap().write_image_data(&data).unwrap();
}

/// [`compare`] with a PNG pattern beside the scene as pattern.png.
fn compare_with_pattern(name: &str, xml: &str, width: usize, spp: u32, b: usize) {
    if !mitsuba_available() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    write_pattern_png(&dir.path().join("pattern.png"));
    compare_in(dir.path(), name, xml, width, spp, b);
}

/// A bitmap-textured diffuse floor (bilinear, repeated twice by to_uv) and
/// a nearest-filtered mirrored texture on a wall, and no `<rfilter>`: both
/// renderers use their default, Mitsuba's gaussian. Tried: our default
/// stddev at 0.35 instead of 0.5 gives z_rms = 1.85 and fails (at 64 spp
/// and blocks of 4 it passed, hence 256 spp and blocks of 2).
#[test]
fn bitmap_textures_and_the_default_gaussian_filter() {
    let xml = r#"<scene version="3.0.0">
    <integrator type="path"><integer name="max_depth" value="3"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world"><lookat origin="0, -6, 2.5" target="0, 0, 0.7" up="0, 0, 1"/></transform>
        <film type="hdrfilm"><integer name="width" value="64"/><integer name="height" value="48"/></film>
        <sampler type="independent"/>
    </sensor>
    <emitter type="constant"><rgb name="radiance" value="1"/></emitter>
    <texture type="bitmap" id="pattern">
        <string name="filename" value="pattern.png"/>
        <string name="wrap_mode" value="mirror"/>
        <string name="filter_type" value="nearest"/>
    </texture>
    <shape type="rectangle">
        <transform name="to_world"><scale value="4"/></transform>
        <bsdf type="diffuse">
            <texture type="bitmap" name="reflectance">
                <string name="filename" value="pattern.png"/>
                <transform name="to_uv"><scale x="2" y="2"/></transform>
            </texture>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="1.5" y="1"/><rotate x="1" angle="90"/><translate x="0" y="1.5" z="1"/></transform>
        <bsdf type="twosided"><bsdf type="diffuse"><ref name="reflectance" id="pattern"/></bsdf></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="-1.2" y="-0.5" z="0.6"/><float name="radius" value="0.6"/>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.8"/></bsdf>
    </shape>
</scene>"#;
    // Small blocks and many samples, where a filter's width shows.
    compare_with_pattern("bitmap textures, default gaussian filter", xml, 64, 256, 2);
}

/// A checkerboard floor seen by an orthographic camera through a tent
/// filter, a roughconductor whose α is a checkerboard, and a multijitter
/// sampler, under a point light and the studio map.
#[test]
fn checkerboard_tent_filter_orthographic_textured_alpha() {
    let xml = r#"<scene version="3.0.0">
    <integrator type="path"><integer name="max_depth" value="3"/></integrator>
    <sensor type="orthographic">
        <transform name="to_world"><scale x="3" y="3"/><lookat origin="0, -6, 4" target="0, 0, 0.5" up="0, 0, 1"/></transform>
        <film type="hdrfilm"><integer name="width" value="64"/><integer name="height" value="48"/>
            <rfilter type="tent"><float name="radius" value="1.5"/></rfilter></film>
        <sampler type="multijitter"/>
    </sensor>
    <emitter type="envmap"><string name="filename" value="studio.exr"/><float name="scale" value="0.5"/>
        <transform name="to_world"><rotate x="1" angle="90"/></transform></emitter>
    <emitter type="point"><point name="position" x="2" y="-2" z="4"/><rgb name="intensity" value="20"/></emitter>
    <shape type="rectangle">
        <transform name="to_world"><scale value="4"/></transform>
        <bsdf type="diffuse">
            <texture type="checkerboard" name="reflectance">
                <rgb name="color0" value="0.7, 0.3, 0.2"/>
                <transform name="to_uv"><scale x="4" y="4"/></transform>
            </texture>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="0.6" y="0" z="0.8"/><float name="radius" value="0.8"/>
        <bsdf type="roughconductor">
            <string name="distribution" value="ggx"/>
            <texture type="checkerboard" name="alpha">
                <float name="color0" value="0.15"/><float name="color1" value="0.5"/>
                <transform name="to_uv"><scale x="6" y="3"/></transform>
            </texture>
        </bsdf>
    </shape>
</scene>"#;
    compare(
        "checkerboard, tent filter, orthographic, textured alpha",
        xml,
        64,
        64,
        4,
    );
}

/// Writes an 8-bit PNG of `channels` (1 grey, 3 RGB) from `texel(x, y)`
/// (values in \[0, 1\], row 0 first).
fn write_png(path: &Path, w: u32, h: u32, channels: usize, texel: impl Fn(u32, u32) -> [f64; 3]) {
    let mut data = Vec::new();
    for y in 0..h {
        for x in 0..w {
            let c = texel(x, y);
            data.extend(c[..channels].iter().map(|v| (v * 255.0).round() as u8));
        }
    }
    let file = std::fs::File::create(path).unwrap();
    let mut enc = png::Encoder::new(std::io::BufWriter::new(file), w, h);
    enc.set_color(if channels == 1 {
        png::ColorType::Grayscale
    } else {
        png::ColorType::Rgb
    });
    enc.set_depth(png::BitDepth::Eight);
    enc.write_header().unwrap().write_image_data(&data).unwrap();
}

/// A normal map over a roughconductor wall and sphere (stripes along u
/// tilting the normal by ±0.45 in x, along v by ±0.3 in y) and a bump map
/// over a diffuse floor (sine ripples of a grey height PNG, scale 0.5)
/// under the studio map and an area light (z_rms 0.98, z_mean 0.65 when
/// written). Tried, each fails: the normal map's x tilt negated (z_rms 7.6,
/// z_mean −12.9), its y tilt negated (10.2, 18.1), the bump gradient
/// negated (4.5, 6.3), no shadowing term (1.5, 10.3), the integrators'
/// bump map given a unit square's ∂p/∂u, ∂p/∂v instead of the floor's,
/// 8 long (1.9, −14.6).
#[test]
fn normalmap_roughconductor_and_bumpmap_diffuse_path() {
    if !mitsuba_available() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    write_png(&dir.path().join("normals.png"), 16, 16, 3, |x, y| {
        let nx = if (x / 4) % 2 == 0 { 0.45 } else { -0.45 };
        let ny = if (y / 8) % 2 == 0 { 0.3 } else { -0.3 };
        let n = [nx, ny, (1.0f64 - nx * nx - ny * ny).sqrt()];
        n.map(|c| (c + 1.0) / 2.0)
    });
    write_png(&dir.path().join("height.png"), 32, 32, 1, |x, y| {
        let (u, v) = (f64::from(x) / 32.0, f64::from(y) / 32.0);
        let t = std::f64::consts::TAU;
        [0.5 + 0.25 * (t * 4.0 * u).sin() + 0.2 * (t * 2.0 * v).cos(); 3]
    });
    let xml = r#"<scene version="3.0.0">
    <integrator type="path"><integer name="max_depth" value="3"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world"><lookat origin="0, -6, 2.5" target="0, 0, 0.7" up="0, 0, 1"/></transform>
        <film type="hdrfilm"><integer name="width" value="64"/><integer name="height" value="48"/><rfilter type="box"/></film>
        <sampler type="independent"/>
    </sensor>
    <emitter type="envmap"><string name="filename" value="studio.exr"/><float name="scale" value="0.5"/>
        <transform name="to_world"><rotate x="1" angle="90"/></transform></emitter>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.6"/><rotate x="1" angle="180"/><translate x="1.5" y="-1" z="3"/></transform>
        <emitter type="area"><rgb name="radiance" value="8, 7, 6"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="4"/></transform>
        <bsdf type="bumpmap">
            <texture type="bitmap">
                <string name="filename" value="height.png"/>
                <boolean name="raw" value="true"/>
            </texture>
            <float name="scale" value="0.5"/>
            <bsdf type="diffuse"><rgb name="reflectance" value="0.6"/></bsdf>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="1.6" y="1.1"/><rotate x="1" angle="90"/><translate x="0" y="1.5" z="1.1"/></transform>
        <bsdf type="normalmap">
            <texture name="normalmap" type="bitmap">
                <string name="filename" value="normals.png"/>
                <boolean name="raw" value="true"/>
            </texture>
            <bsdf type="roughconductor"><float name="alpha" value="0.15"/></bsdf>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="-1.5" y="-0.8" z="0.6"/><float name="radius" value="0.6"/>
        <bsdf type="normalmap">
            <texture name="normalmap" type="bitmap">
                <string name="filename" value="normals.png"/>
                <boolean name="raw" value="true"/>
                <transform name="to_uv"><scale x="3" y="2"/></transform>
            </texture>
            <bsdf type="roughconductor"><float name="alpha" value="0.2"/></bsdf>
        </bsdf>
    </shape>
</scene>"#;
    compare_in(
        dir.path(),
        "normalmap and bumpmap, path depth 3",
        xml,
        64,
        64,
        4,
    );
}
