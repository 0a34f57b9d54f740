//! Scene building: every supported element with the values it must give,
//! and every error with its file, line and what it names.

use std::path::Path;

use glam::{DVec2, DVec3};
use waveglint::optics::{Metal, Model};
use waveglint::wave::accuracy::Roughness;
use waveglint::wave::GaborKernel;
use waveglint::Heightfield;
use waveglint_render::bsdf::{Bsdf, Distribution, Ior, Material, Subdivide};
use waveglint_render::camera::Camera;
use waveglint_render::emitter::{Emitter, PointLight};
use waveglint_render::filter::Filter;
use waveglint_render::integrator::{Integrator, Path as PathTracer};
use waveglint_render::sampler::Sampler;
use waveglint_render::scene::xml::Spectrum;
use waveglint_render::shape::SurfaceHit;
use waveglint_render::{Ray, Scene};

/// The name in-memory scenes are given.
const FILE: &str = "test.xml";

/// A small sensor on one line, so that bodies start on line 3.
const SENSOR: &str = r#"<sensor type="perspective"><float name="fov" value="45"/><film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film></sensor>"#;

/// A scene of `SENSOR` and `body`: `<scene>` on line 1, the sensor on 2.
fn scene(body: &str) -> String {
    format!("<scene version=\"3.0.0\">\n{SENSOR}\n{body}\n</scene>\n")
}

fn load(xml: &str) -> Scene {
    load_with(xml, &[])
}

fn load_with(xml: &str, defaults: &[(&str, &str)]) -> Scene {
    let defaults: Vec<(String, String)> = defaults
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    Scene::from_str(xml, Path::new(FILE), &defaults).unwrap_or_else(|e| panic!("{e}\n{xml}"))
}

/// The message of a scene that must fail to build.
fn load_err(xml: &str) -> String {
    match Scene::from_str(xml, Path::new(FILE), &[]) {
        Ok(_) => panic!("built but should not have:\n{xml}"),
        Err(e) => e.to_string(),
    }
}

/// The 1-based line of the first line of `xml` containing `needle`.
fn line_of(xml: &str, needle: &str) -> u32 {
    let i = xml
        .lines()
        .position(|l| l.contains(needle))
        .unwrap_or_else(|| panic!("{needle:?} is not in:\n{xml}"));
    i as u32 + 1
}

/// Asserts `message` is one line at `file:line:` and mentions every one of
/// `parts`.
#[track_caller]
fn assert_at(message: &str, file: &str, line: u32, parts: &[&str]) {
    let prefix = format!("{file}:{line}: ");
    assert!(
        message.starts_with(&prefix),
        "expected {prefix:?} at the start of: {message}"
    );
    assert_eq!(message.lines().count(), 1, "not one line: {message}");
    for part in parts {
        assert!(message.contains(part), "expected {part:?} in: {message}");
    }
}

/// Builds `xml` (which must fail) and checks the error is at the line of
/// `xml` holding `at` and mentions `parts`.
#[track_caller]
fn fails_at(xml: &str, at: &str, parts: &[&str]) {
    let message = load_err(xml);
    assert_at(&message, FILE, line_of(xml, at), parts);
}

fn close(a: DVec3, b: DVec3) -> bool {
    (a - b).abs().max_element() < 1e-12
}

#[track_caller]
fn assert_dir(camera: &Camera, film: (f64, f64), want: DVec3) {
    let ray = camera.ray(DVec2::new(film.0, film.1));
    let want = want.normalize();
    assert!(
        close(ray.d, want),
        "film {film:?}: direction {}, expected {want}",
        ray.d
    );
}

/// The nearest hit of the ray `o + t d`.
#[track_caller]
fn hit(scene: &Scene, o: DVec3, d: DVec3) -> SurfaceHit {
    scene
        .accel
        .intersect(&Ray::new(o, d), 0.0, f64::INFINITY)
        .unwrap_or_else(|| panic!("ray {o} {d} misses"))
}

/// The material of shape `i`.
fn material(scene: &Scene, i: usize) -> &Material {
    &scene.materials[scene.shape_material[i]]
}

/// A rectangle with `bsdf` inside.
fn rect(bsdf: &str) -> String {
    format!("<shape type=\"rectangle\">\n{bsdf}\n</shape>")
}

/// A flat heightfield of `size` texels.
fn flat(size: u32) -> String {
    format!("<heightfield type=\"flat\"><integer name=\"size\" value=\"{size}\"/></heightfield>")
}

/// A wave bsdf with `params` and a small flat heightfield.
fn wave(params: &str) -> String {
    format!("<bsdf type=\"wave\">\n{params}\n{}\n</bsdf>", flat(16))
}

// ---- sensor, film, sampler ------------------------------------------------

fn sensor_scene(sensor_params: &str, width: u32, height: u32) -> Scene {
    load(&format!(
        r#"<scene version="3.0.0">
            <sensor type="perspective">
                {sensor_params}
                <film type="hdrfilm">
                    <integer name="width" value="{width}"/>
                    <integer name="height" value="{height}"/>
                </film>
            </sensor>
        </scene>"#
    ))
}

#[test]
fn perspective_fov_along_each_axis() {
    // 200×100 film, fov 90°: tan(45°) = 1 along the axis the fov spans.
    let x = sensor_scene(r#"<float name="fov" value="90"/>"#, 200, 100).camera;
    // Camera +x is the image's left: film (0, 0.5) looks along +x.
    assert_dir(&x, (0.0, 0.5), DVec3::new(1.0, 0.0, 1.0));
    assert_dir(&x, (1.0, 0.5), DVec3::new(-1.0, 0.0, 1.0));
    assert_dir(&x, (0.5, 0.5), DVec3::Z);
    // Top-left looks up (+y) and left; bottom-right down and right.
    assert_dir(&x, (0.0, 0.0), DVec3::new(1.0, 0.5, 1.0));
    assert_dir(&x, (1.0, 1.0), DVec3::new(-1.0, -0.5, 1.0));
    assert_eq!(x.position(), DVec3::ZERO);

    let explicit_x = sensor_scene(
        r#"<float name="fov" value="90"/><string name="fov_axis" value="x"/>"#,
        200,
        100,
    )
    .camera;
    assert_eq!(explicit_x, x);

    let y = sensor_scene(
        r#"<float name="fov" value="90"/><string name="fov_axis" value="y"/>"#,
        200,
        100,
    )
    .camera;
    assert_dir(&y, (0.0, 0.0), DVec3::new(2.0, 1.0, 1.0));
    assert_dir(&y, (0.5, 1.0), DVec3::new(0.0, -1.0, 1.0));

    // The diagonal spans fov: tan_x² + tan_y² = 1 with tan_y = tan_x / 2.
    let d = sensor_scene(
        r#"<float name="fov" value="90"/><string name="fov_axis" value="diagonal"/>"#,
        200,
        100,
    )
    .camera;
    let tx = (1.0f64 / 1.25).sqrt();
    assert_dir(&d, (0.0, 0.0), DVec3::new(tx, tx / 2.0, 1.0));
    assert_dir(&d, (1.0, 1.0), DVec3::new(-tx, -tx / 2.0, 1.0));

    // A wide film: smaller is y, larger is x; a tall film the other way.
    for (axis, want) in [("smaller", &y), ("larger", &x)] {
        let c = sensor_scene(
            &format!(r#"<float name="fov" value="90"/><string name="fov_axis" value="{axis}"/>"#),
            200,
            100,
        )
        .camera;
        assert_eq!(&c, want, "{axis}");
    }
    let tall = |axis: &str| {
        sensor_scene(
            &format!(r#"<float name="fov" value="60"/><string name="fov_axis" value="{axis}"/>"#),
            100,
            200,
        )
        .camera
    };
    let t = (30.0f64).to_radians().tan();
    // Tall: smaller is x, so tan_x = tan 30°, tan_y = 2 tan 30°.
    assert_dir(&tall("smaller"), (0.0, 0.0), DVec3::new(t, 2.0 * t, 1.0));
    assert_eq!(tall("smaller"), tall("x"));
    assert_dir(&tall("larger"), (0.0, 0.0), DVec3::new(t / 2.0, t, 1.0));
    assert_eq!(tall("larger"), tall("y"));
}

#[test]
fn perspective_to_world_lookat_follows_mitsuba() {
    // Looking down −z from z = 5 with +y up: Mitsuba's "left" is −x.
    let c = sensor_scene(
        r#"<float name="fov" value="90"/>
           <transform name="to_world"><lookat origin="1, 2, 5" target="1, 2, 0" up="0, 1, 0"/></transform>"#,
        100,
        100,
    )
    .camera;
    assert!(close(c.position(), DVec3::new(1.0, 2.0, 5.0)));
    assert_dir(&c, (0.5, 0.5), DVec3::NEG_Z);
    assert_dir(&c, (0.0, 0.5), DVec3::new(-1.0, 0.0, -1.0));
    assert_dir(&c, (0.5, 0.0), DVec3::new(0.0, 1.0, -1.0));
    assert_dir(&c, (1.0, 1.0), DVec3::new(1.0, -1.0, -1.0));
    let ray = c.ray(DVec2::new(0.5, 0.5));
    assert!(close(ray.o, DVec3::new(1.0, 2.0, 5.0)));
    // project inverts ray.
    let p = c.project(DVec3::new(1.5, 2.25, 0.0)).unwrap();
    assert!(
        (p - DVec2::new(0.55, 0.475)).abs().max_element() < 1e-12,
        "{p}"
    );
}

#[test]
fn film_and_sampler_values_and_defaults() {
    // No film, no sampler: 768×576 and 4 independent samples.
    let s = load(
        r#"<scene version="3.0.0"><sensor type="perspective"><float name="fov" value="30"/></sensor></scene>"#,
    );
    assert_eq!((s.film.width, s.film.height), (768, 576));
    assert_eq!(s.sampler, Sampler::Independent { sample_count: 4 });
    assert_eq!(s.film.full().width, 768);

    // A film with neither side: the same defaults; one side given.
    let film = |params: &str, sampler: &str| {
        load(&format!(
            r#"<scene version="3.0.0"><sensor type="perspective"><float name="fov" value="30"/>
               <film type="hdrfilm">{params}</film>{sampler}</sensor></scene>"#
        ))
    };
    let s = film("", "");
    assert_eq!((s.film.width, s.film.height), (768, 576));
    let s = film(r#"<integer name="height" value="7"/>"#, "");
    assert_eq!((s.film.width, s.film.height), (768, 7));
    let s = film(
        r#"<integer name="width" value="33"/><integer name="height" value="21"/><string name="pixel_format" value="rgb"/>"#,
        r#"<sampler type="independent"><integer name="sample_count" value="7"/></sampler>"#,
    );
    assert_eq!((s.film.width, s.film.height), (33, 21));
    assert_eq!(s.sampler, Sampler::Independent { sample_count: 7 });
    assert_eq!(s.sampler.sample_count(), 7);

    let s = film(
        "",
        r#"<sampler type="stratified"><integer name="sample_count" value="9"/></sampler>"#,
    );
    assert_eq!(
        s.sampler,
        Sampler::Stratified {
            sample_count: 9,
            jitter: true
        }
    );
    let s = film(
        "",
        r#"<sampler type="stratified"><integer name="sample_count" value="5"/><boolean name="jitter" value="false"/></sampler>"#,
    );
    assert_eq!(
        s.sampler,
        Sampler::Stratified {
            sample_count: 5,
            jitter: false
        }
    );
    // Rounded up to a square, as Mitsuba does.
    assert_eq!(s.sampler.sample_count(), 9);
    let s = film("", r#"<sampler type="stratified"/>"#);
    assert_eq!(s.sampler.sample_count(), 4);

    // An integrator with its parameters; Mitsuba's defaults for the rest.
    let s = load(&scene(
        r#"<integrator type="path"><integer name="max_depth" value="3"/></integrator>"#,
    ));
    assert_eq!((s.film.width, s.film.height), (8, 6));
    assert_eq!(
        s.integrator,
        Integrator::Path(PathTracer {
            max_depth: 3,
            rr_depth: 5,
            hide_emitters: false
        })
    );
    assert_eq!(load(&scene("")).integrator, Integrator::default());
}

/// A sensor `kind` with `params`, a 40×20 film holding `rfilter`, and
/// `sampler`.
fn film_scene(kind: &str, params: &str, rfilter: &str, sampler: &str) -> String {
    format!(
        "<scene version=\"3.0.0\">\n<sensor type=\"{kind}\">\n{params}\n<film type=\"hdrfilm\">\n<integer name=\"width\" value=\"40\"/><integer name=\"height\" value=\"20\"/>\n{rfilter}\n</film>\n{sampler}\n</sensor>\n</scene>"
    )
}

#[test]
fn rfilters_with_mitsubas_defaults() {
    let filter = |rfilter: &str| load(&film_scene("perspective", "", rfilter, "")).filter;
    // No <rfilter>: Mitsuba's default, a gaussian of stddev 0.5 (radius 2).
    assert_eq!(filter(""), Filter::Gaussian { stddev: 0.5 });
    assert_eq!(filter(r#"<rfilter type="box"/>"#), Filter::Box);
    assert_eq!(
        filter(r#"<rfilter type="tent"/>"#),
        Filter::Tent { radius: 1.0 }
    );
    assert_eq!(
        filter(r#"<rfilter type="tent"><float name="radius" value="1.5"/></rfilter>"#),
        Filter::Tent { radius: 1.5 }
    );
    let g = filter(r#"<rfilter type="gaussian"><float name="stddev" value="0.25"/></rfilter>"#);
    assert_eq!(g, Filter::Gaussian { stddev: 0.25 });
    assert_eq!(g.radius(), 1.0);
    let at = |rfilter: &str, needle: &str, parts: &[&str]| {
        fails_at(&film_scene("perspective", "", rfilter, ""), needle, parts);
    };
    at(
        r#"<rfilter type="lanczos"/>"#,
        "lanczos",
        &[
            "<rfilter type=\"lanczos\">",
            "unknown rfilter type \"lanczos\"; expected box, tent or gaussian",
        ],
    );
    at(
        "<rfilter type=\"gaussian\">\n<float name=\"radius\" value=\"2\"/></rfilter>",
        "radius",
        &[
            "<rfilter type=\"gaussian\">",
            "unknown parameter \"radius\"",
        ],
    );
    at(
        "<rfilter type=\"tent\">\n<float name=\"radius\" value=\"-1\"/></rfilter>",
        "tent",
        &["radius = -1 is not a positive number"],
    );
    at(
        r#"<rfilter type="box"/><rfilter type="box"/>"#,
        "rfilter",
        &["a film takes one rfilter"],
    );
    // In the sensor rather than its film.
    fails_at(
        &film_scene("perspective", "<rfilter type=\"box\"/>", "", ""),
        "<rfilter",
        &[
            "<rfilter type=\"box\">",
            "belongs inside the sensor's <film>",
        ],
    );
}

#[test]
fn perspective_focal_length_and_orthographic_sensors() {
    // No fov: focal_length 50mm on 35 mm film, a diagonal field of view of
    // 2 atan(43.2666 / 100) = 46.7930°. On a 2:1 film its x half-width is
    // tan(23.3965°) / √(1 + 1/4).
    let tan_x = |xml: &str| {
        let s = load(xml);
        let r = s.camera.ray(DVec2::new(0.0, 0.5));
        r.d.x / r.d.z
    };
    let want = (46.793_0f64 / 2.0).to_radians().tan() / (1.25f64).sqrt();
    let got = tan_x(&film_scene("perspective", "", "", ""));
    assert!((got - want).abs() < 1e-5, "{got} vs {want}");
    let got = tan_x(&film_scene(
        "perspective",
        r#"<string name="focal_length" value="25mm"/>"#,
        "",
        "",
    ));
    let want25 = (2.0 * (1872.0f64.sqrt() / 50.0).atan() / 2.0).tan() / (1.25f64).sqrt();
    assert!((got - want25).abs() < 1e-12, "{got} vs {want25}");
    fails_at(
        &film_scene(
            "perspective",
            "<float name=\"fov\" value=\"40\"/><string name=\"focal_length\" value=\"30mm\"/>",
            "",
            "",
        ),
        "perspective",
        &["either \"fov\" or \"focal_length\""],
    );
    fails_at(
        &film_scene(
            "perspective",
            r#"<string name="focal_length" value="wide"/>"#,
            "",
            "",
        ),
        "perspective",
        &["focal_length \"wide\" is not a positive length"],
    );
    // Orthographic: the film spans to_world's scale, ±3 along x and ±1.5
    // along y on a 2:1 film; rays start at near_clip and run along +z.
    let s = load(&film_scene(
        "orthographic",
        r#"<transform name="to_world"><scale x="3" y="3"/><translate z="-2"/></transform>"#,
        "",
        "",
    ));
    let top_left = s.camera.ray(DVec2::ZERO);
    assert!(
        close(top_left.o, DVec3::new(3.0, 1.5, -1.99)),
        "{}",
        top_left.o
    );
    assert!(close(top_left.d, DVec3::Z));
    let centre = s.camera.ray(DVec2::splat(0.5));
    assert!(close(centre.o, DVec3::new(0.0, 0.0, -1.99)), "{}", centre.o);
    fails_at(
        &film_scene("orthographic", r#"<float name="fov" value="40"/>"#, "", ""),
        "fov",
        &[
            "<sensor type=\"orthographic\">",
            "unknown parameter \"fov\"",
        ],
    );
}

#[test]
fn mitsubas_other_samplers_map_onto_grids() {
    let sampler = |s: &str| load(&film_scene("perspective", "", "", s)).sampler;
    let s = sampler(
        r#"<sampler type="multijitter"><integer name="sample_count" value="10"/><boolean name="jitter" value="false"/></sampler>"#,
    );
    assert_eq!(
        s,
        Sampler::MultiJitter {
            sample_count: 10,
            jitter: false
        }
    );
    assert_eq!(s.sample_count(), 12);
    let s = sampler(
        r#"<sampler type="orthogonal"><integer name="sample_count" value="16"/><integer name="strength" value="2"/><integer name="seed" value="3"/></sampler>"#,
    );
    assert_eq!(
        s,
        Sampler::Orthogonal {
            sample_count: 16,
            jitter: true
        }
    );
    assert_eq!(s.sample_count(), 25);
    let s = sampler(r#"<sampler type="ldsampler"/>"#);
    assert_eq!(s, Sampler::LowDiscrepancy { sample_count: 4 });
    assert_eq!(s.sample_count(), 4);
    fails_at(
        &film_scene(
            "perspective",
            "",
            "",
            "<sampler type=\"ldsampler\">\n<boolean name=\"jitter\" value=\"true\"/></sampler>",
        ),
        "jitter",
        &[
            "<sampler type=\"ldsampler\">",
            "unknown parameter \"jitter\"",
        ],
    );
}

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

// ---- emitters -------------------------------------------------------------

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

// ---- shapes ---------------------------------------------------------------

#[test]
fn analytic_shapes_are_hit_where_they_are() {
    let s = load(&scene(
        r#"<shape type="rectangle"><transform name="to_world"><scale value="2"/><translate z="1"/></transform></shape>
<shape type="disk"><transform name="to_world"><scale value="0.5"/><translate x="10"/></transform></shape>
<shape type="sphere"><point name="center" x="0" y="20" z="0"/><float name="radius" value="2"/></shape>
<shape type="cylinder"><point name="p0" x="-20" y="0" z="0"/><point name="p1" x="-20" y="0" z="2"/><float name="radius" value="0.5"/></shape>
<shape type="sphere"><transform name="to_world"><translate y="-20"/></transform></shape>
<shape type="rectangle"><boolean name="flip_normals" value="true"/><transform name="to_world"><translate y="40"/></transform></shape>"#,
    ));
    assert_eq!(s.accel.shapes().len(), 6);
    // No bsdf: diffuse 0.5, one material each.
    assert_eq!(s.shape_material.len(), 6);
    for i in 0..6 {
        match &material(&s, i).bsdf {
            Bsdf::Diffuse(d) => assert_eq!(d.reflectance, DVec3::splat(0.5).into()),
            other => panic!("shape {i}: {other:?}"),
        }
        assert!(!material(&s, i).two_sided);
    }
    let down = DVec3::NEG_Z;

    // Rectangle [-2, 2]² at z = 1; uv = ((x/2 + 1)/2, (y/2 + 1)/2).
    let h = hit(&s, DVec3::new(1.0, -1.0, 5.0), down);
    assert_eq!(h.shape, 0);
    assert!((h.t - 4.0).abs() < 1e-12);
    assert!((h.uv - DVec2::new(0.75, 0.25)).abs().max_element() < 1e-12);
    assert!(close(h.ng, DVec3::Z));
    // Outside it: the ray passes by.
    assert!(s
        .accel
        .intersect(
            &Ray::new(DVec3::new(2.1, 0.0, 5.0), down),
            0.0,
            f64::INFINITY
        )
        .is_none());

    // Disk of radius 0.5 at x = 10: uv = (r, φ/2π).
    let h = hit(&s, DVec3::new(10.25, 0.0, 5.0), down);
    assert_eq!(h.shape, 1);
    assert!((h.t - 5.0).abs() < 1e-12);
    assert!(
        (h.uv - DVec2::new(0.5, 0.0)).abs().max_element() < 1e-9,
        "{}",
        h.uv
    );
    assert!(s
        .accel
        .intersect(
            &Ray::new(DVec3::new(10.6, 0.0, 5.0), down),
            0.0,
            f64::INFINITY
        )
        .is_none());

    // Sphere of radius 2 at (0, 20, 0): top at z = 2.
    let h = hit(&s, DVec3::new(0.0, 20.0, 10.0), down);
    assert_eq!(h.shape, 2);
    assert!((h.t - 8.0).abs() < 1e-9);
    assert!(close(h.ng, DVec3::Z));

    // Cylinder of radius 0.5 along z at x = −20, from a ray along −x.
    let h = hit(&s, DVec3::new(-15.0, 0.0, 1.5), DVec3::NEG_X);
    assert_eq!(h.shape, 3);
    assert!((h.t - 4.5).abs() < 1e-9);
    assert!((h.uv.y - 0.75).abs() < 1e-9, "{}", h.uv);
    assert!(close(h.ng, DVec3::X));
    // Above its end: a miss (an open tube of height 2).
    assert!(s
        .accel
        .intersect(
            &Ray::new(DVec3::new(-15.0, 0.0, 2.5), DVec3::NEG_X),
            0.0,
            f64::INFINITY
        )
        .is_none());

    // Unit sphere by default, moved by to_world.
    let h = hit(&s, DVec3::new(0.0, -20.0, 10.0), down);
    assert_eq!(h.shape, 4);
    assert!((h.t - 9.0).abs() < 1e-9);

    // flip_normals turns the rectangle's normal to −z.
    let h = hit(&s, DVec3::new(0.0, 40.0, 5.0), down);
    assert_eq!(h.shape, 5);
    assert!(close(h.ng, DVec3::NEG_Z));
}

/// The unit quad [0,1]² in z = 0 as OBJ and PLY, with and without uv
/// (uv = (1 − x, y) where given, so that it differs from position).
#[test]
fn obj_and_ply_meshes_with_and_without_uv() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &str| std::fs::write(dir.path().join(name), text).unwrap();
    write(
        "plain.obj",
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n",
    );
    write(
        "uv.obj",
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 1 0\nvt 0 0\nvt 0 1\nvt 1 1\nf 1/1 2/2 3/3 4/4\n",
    );
    let ply_header = |uv: bool| {
        format!(
            "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n{}element face 1\nproperty list uchar int vertex_indices\nend_header\n",
            if uv { "property float u\nproperty float v\n" } else { "" }
        )
    };
    write(
        "plain.ply",
        &format!(
            "{}0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n",
            ply_header(false)
        ),
    );
    write(
        "uv.ply",
        &format!(
            "{}0 0 0 1 0\n1 0 0 0 0\n1 1 0 0 1\n0 1 0 1 1\n4 0 1 2 3\n",
            ply_header(true)
        ),
    );
    let xml = scene(
        r#"<shape type="obj"><string name="filename" value="plain.obj"/></shape>
<shape type="obj"><string name="filename" value="uv.obj"/><transform name="to_world"><translate x="10"/></transform></shape>
<shape type="ply"><string name="filename" value="plain.ply"/><transform name="to_world"><translate x="20"/></transform></shape>
<shape type="ply"><string name="filename" value="uv.ply"/><boolean name="face_normals" value="true"/><transform name="to_world"><translate x="30"/></transform></shape>"#,
    );
    // Relative file names resolve against the scene file's folder.
    let s = Scene::from_str(&xml, &dir.path().join(FILE), &[]).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.accel.shapes().len(), 4);
    let down = DVec3::NEG_Z;
    for (k, with_uv) in [(0, false), (1, true), (2, false), (3, true)] {
        let x0 = 10.0 * k as f64;
        // (0.75, 0.25) lies in the first triangle (0, 1, 2).
        let h = hit(&s, DVec3::new(x0 + 0.75, 0.25, 1.0), down);
        assert_eq!(h.shape, k);
        assert!((h.t - 1.0).abs() < 1e-12);
        assert!((h.p - DVec3::new(x0 + 0.75, 0.25, 0.0)).length() < 1e-12);
        let want = if with_uv {
            DVec2::new(0.25, 0.25)
        } else {
            // Barycentrics (b1, b2) of p = b1 (1,0) + b2 (1,1).
            DVec2::new(0.5, 0.25)
        };
        assert!(
            (h.uv - want).abs().max_element() < 1e-9,
            "shape {k}: uv {}, expected {want}",
            h.uv
        );
        // (0.25, 0.75) lies in the second triangle (0, 2, 3).
        let h = hit(&s, DVec3::new(x0 + 0.25, 0.75, 1.0), down);
        let want = if with_uv {
            DVec2::new(0.75, 0.75)
        } else {
            DVec2::new(0.25, 0.5)
        };
        assert!(
            (h.uv - want).abs().max_element() < 1e-9,
            "shape {k}: uv {}, expected {want}",
            h.uv
        );
    }
}

// ---- BSDFs ----------------------------------------------------------------

#[test]
fn simple_bsdfs_and_their_defaults() {
    let s = load(&scene(&[
        rect(r#"<bsdf type="diffuse"><rgb name="reflectance" value="0.1, 0.2, 0.3"/></bsdf>"#),
        rect(r#"<bsdf type="diffuse"/>"#),
        rect(r#"<bsdf type="conductor"/>"#),
        rect(r#"<bsdf type="conductor"><string name="material" value="Au"/><rgb name="specular_reflectance" value="0.5"/></bsdf>"#),
        rect(r#"<bsdf type="conductor"><float name="eta" value="1.5"/><spectrum name="k" value="400:2, 700:3"/></bsdf>"#),
        rect(r#"<bsdf type="roughconductor"/>"#),
        rect(r#"<bsdf type="roughconductor"><string name="distribution" value="ggx"/><float name="alpha_u" value="0.2"/><float name="alpha_v" value="0.3"/><string name="material" value="Cu"/></bsdf>"#),
        rect(r#"<bsdf type="roughconductor"><string name="distribution" value="beckmann"/><float name="alpha" value="0.05"/><float name="alpha_v" value="0.4"/></bsdf>"#),
        rect(r#"<bsdf type="twosided"><bsdf type="roughconductor"><string name="distribution" value="ggx"/></bsdf></bsdf>"#),
        rect(r#"<bsdf type="conductor"><float name="eta" value="0.2"/></bsdf>"#),
    ]
    .join("\n")));
    assert_eq!(s.materials.len(), 10);
    let m = |i| &material(&s, i).bsdf;
    match m(0) {
        Bsdf::Diffuse(d) => assert_eq!(d.reflectance, DVec3::new(0.1, 0.2, 0.3).into()),
        other => panic!("{other:?}"),
    }
    match m(1) {
        Bsdf::Diffuse(d) => assert_eq!(d.reflectance, DVec3::splat(0.5).into()),
        other => panic!("{other:?}"),
    }
    // A conductor's default is Mitsuba's "none": F = 1.
    match m(2) {
        Bsdf::Conductor(c) => {
            assert_eq!(c.fresnel.ior, Ior::Perfect);
            assert_eq!(c.fresnel.specular_reflectance, DVec3::ONE.into());
        }
        other => panic!("{other:?}"),
    }
    match m(3) {
        Bsdf::Conductor(c) => {
            assert_eq!(c.fresnel.ior, Ior::Metal(Metal::Au));
            assert_eq!(c.fresnel.specular_reflectance, DVec3::splat(0.5).into());
        }
        other => panic!("{other:?}"),
    }
    match m(4) {
        Bsdf::Conductor(c) => assert_eq!(
            c.fresnel.ior,
            Ior::Given {
                eta: Spectrum::Constant(1.5),
                k: Spectrum::Samples(vec![(400.0, 2.0), (700.0, 3.0)]),
            }
        ),
        other => panic!("{other:?}"),
    }
    match m(5) {
        Bsdf::RoughConductor(r) => {
            assert_eq!(r.microfacet.distribution, Distribution::Beckmann);
            assert_eq!((r.microfacet.alpha_u, r.microfacet.alpha_v), (0.1, 0.1));
            assert_eq!(r.fresnel.ior, Ior::Perfect);
        }
        other => panic!("{other:?}"),
    }
    match m(6) {
        Bsdf::RoughConductor(r) => {
            assert_eq!(r.microfacet.distribution, Distribution::Ggx);
            assert_eq!((r.microfacet.alpha_u, r.microfacet.alpha_v), (0.2, 0.3));
            assert_eq!(r.fresnel.ior, Ior::Metal(Metal::Cu));
        }
        other => panic!("{other:?}"),
    }
    match m(7) {
        Bsdf::RoughConductor(r) => {
            assert_eq!(r.microfacet.distribution, Distribution::Beckmann);
            assert_eq!((r.microfacet.alpha_u, r.microfacet.alpha_v), (0.05, 0.4));
        }
        other => panic!("{other:?}"),
    }
    assert!(!material(&s, 7).two_sided);
    assert!(material(&s, 8).two_sided);
    match m(8) {
        Bsdf::RoughConductor(r) => assert_eq!(r.microfacet.distribution, Distribution::Ggx),
        other => panic!("{other:?}"),
    }
    // η alone: κ = 0.
    match m(9) {
        Bsdf::Conductor(c) => assert_eq!(
            c.fresnel.ior,
            Ior::Given {
                eta: Spectrum::Constant(0.2),
                k: Spectrum::Constant(0.0),
            }
        ),
        other => panic!("{other:?}"),
    }
}

#[test]
fn wave_defaults_models_and_parameters() {
    let mut shapes = vec![rect(&wave(""))];
    for model in ["ohs", "ghs", "rohs", "rghs", "kirchhoff", "ROHS"] {
        shapes.push(rect(&wave(&format!(
            r#"<string name="model" value="{model}"/>"#
        ))));
    }
    shapes.push(rect(&wave(
        r#"<float name="coherence" value="4.5"/><float name="uv_scale" value="50000"/><integer name="subdivide" value="3"/><string name="kernel" value="curvature"/><string name="material" value="Ag"/><rgb name="specular_reflectance" value="0.5, 0.6, 0.7"/>"#,
    )));
    shapes.push(rect(&format!(
        "<bsdf type=\"twosided\">{}</bsdf>",
        wave(r#"<string name="material" value="none"/>"#)
    )));
    shapes.push(rect(&wave(r#"<string name="subdivide" value="auto"/>"#)));
    shapes.push(rect(&wave(
        r#"<string name="subdivide" value="auto"/><float name="accuracy" value="5"/>"#,
    )));
    let s = load(&scene(&shapes.join("\n")));
    assert_eq!(s.materials.len(), 11);
    // Each wave bsdf has its own nested heightfield.
    assert_eq!(s.surfaces.len(), 11);
    let w = |i: usize| match &material(&s, i).bsdf {
        Bsdf::Wave(w) => w.clone(),
        other => panic!("shape {i}: {other:?}"),
    };
    // Defaults: R-OHS, σ_c = 10 µm, 1 kernel a texel, 1 cm = 10⁴ µm per uv
    // unit, aluminium.
    let d = w(0);
    assert_eq!(d.settings.model, Model::Rohs);
    assert_eq!(d.settings.coherence, 10.0);
    assert_eq!(d.subdivide, Subdivide::Fixed(1));
    assert_eq!(d.settings.kernel, GaborKernel::Linear);
    assert_eq!(d.micro.uv_scale, 10_000.0);
    assert_eq!(d.fresnel.ior, Ior::Metal(Metal::Al));
    assert_eq!(d.fresnel.specular_reflectance, DVec3::ONE.into());
    assert_eq!(d.micro.surface, 0);
    let models = [
        Model::Ohs,
        Model::Ghs,
        Model::Rohs,
        Model::Rghs,
        Model::Kirchhoff,
        Model::Rohs,
    ];
    for (i, model) in models.into_iter().enumerate() {
        assert_eq!(w(i + 1).settings.model, model);
        assert_eq!(w(i + 1).micro.surface, i + 1);
    }
    let g = w(7);
    assert_eq!(g.settings.coherence, 4.5);
    assert_eq!(g.micro.uv_scale, 50_000.0);
    assert_eq!(g.subdivide, Subdivide::Fixed(3));
    for (i, target) in [(9, 0.01), (10, 0.05)] {
        let roughness = Roughness::of(&s.surfaces[i]);
        assert_eq!(w(i).subdivide, Subdivide::Auto { target, roughness });
    }
    assert_eq!(g.settings.kernel, GaborKernel::Curvature);
    assert_eq!(g.fresnel.ior, Ior::Metal(Metal::Ag));
    assert_eq!(
        g.fresnel.specular_reflectance,
        DVec3::new(0.5, 0.6, 0.7).into()
    );
    assert!(material(&s, 8).two_sided);
    assert_eq!(w(8).fresnel.ior, Ior::Perfect);
    assert_eq!(s.surfaces[0], Heightfield::flat(16, 16, 1.0).unwrap());
}

#[test]
fn nested_heightfields_of_each_type() {
    let hf = |ty: &str, params: &str| {
        rect(&format!(
            "<bsdf type=\"wave\"><heightfield type=\"{ty}\">{params}</heightfield></bsdf>"
        ))
    };
    let s = load(&scene(
        &[
            hf(
                "isotropic",
                r#"<integer name="size" value="32"/><float name="texel" value="0.5"/><float name="rms_height" value="0.1"/><float name="correlation" value="2"/><integer name="seed" value="3"/>"#,
            ),
            hf(
                "brushed",
                r#"<integer name="size" value="32"/><float name="rms_height" value="0.05"/><float name="length_along" value="16"/><float name="length_across" value="1.5"/><float name="direction" value="0"/><float name="noise_rms" value="0.002"/><float name="noise_correlation" value="1"/>"#,
            ),
            hf(
                "scratched",
                r#"<integer name="size" value="48"/><integer name="count" value="5"/><float name="depth" value="0.1"/><float name="width" value="1"/><float name="length" value="20"/><float name="noise_rms" value="0.001"/>"#,
            ),
            hf("flat", r#"<integer name="size" value="16"/><float name="texel" value="2"/>"#),
            // The same isotropic parameters and seed: the same heights.
            hf(
                "isotropic",
                r#"<integer name="size" value="32"/><float name="texel" value="0.5"/><float name="rms_height" value="0.1"/><float name="correlation" value="2"/><integer name="seed" value="3"/>"#,
            ),
            // A different seed: different heights.
            hf(
                "isotropic",
                r#"<integer name="size" value="32"/><float name="texel" value="0.5"/><float name="rms_height" value="0.1"/><float name="correlation" value="2"/><integer name="seed" value="4"/>"#,
            ),
            // Scratches with the default count (200 per 1024² µm², at least 1).
            hf("scratched", r#"<integer name="size" value="16"/>"#),
        ]
        .join("\n"),
    ));
    assert_eq!(s.surfaces.len(), 7);
    let sizes: Vec<(usize, usize, f64)> = s
        .surfaces
        .iter()
        .map(|h| (h.width(), h.height(), h.texel()))
        .collect();
    assert_eq!(
        sizes,
        [
            (32, 32, 0.5),
            (32, 32, 1.0),
            (48, 48, 1.0),
            (16, 16, 2.0),
            (32, 32, 0.5),
            (32, 32, 0.5),
            (16, 16, 1.0)
        ]
    );
    let rms = |h: &Heightfield| {
        let d = h.data();
        let mean = d.iter().map(|&v| f64::from(v)).sum::<f64>() / d.len() as f64;
        (d.iter()
            .map(|&v| (f64::from(v) - mean).powi(2))
            .sum::<f64>()
            / d.len() as f64)
            .sqrt()
    };
    for i in [0, 1, 2, 6] {
        assert!(rms(&s.surfaces[i]) > 0.0, "surface {i} is flat");
    }
    assert!(s.surfaces[3].data().iter().all(|&h| h == 0.0));
    assert_eq!(s.surfaces[0], s.surfaces[4]);
    assert_ne!(s.surfaces[0], s.surfaces[5]);
    // Each shape's wave bsdf points at its own surface.
    for i in 0..7 {
        match &material(&s, i).bsdf {
            Bsdf::Wave(w) => assert_eq!(w.micro.surface, i),
            other => panic!("{other:?}"),
        }
    }
}

#[test]
fn glint_bsdf() {
    let s = load(&scene(
        &[
            rect(&format!("<bsdf type=\"glint\">{}</bsdf>", flat(16))),
            rect(&format!(
                r#"<bsdf type="glint"><float name="roughness" value="0.02"/><float name="coherence" value="5"/><float name="uv_scale" value="100"/><string name="material" value="Fe"/>{}</bsdf>"#,
                flat(32)
            )),
        ]
        .join("\n"),
    ));
    let g = |i| match &material(&s, i).bsdf {
        Bsdf::Glint(g) => g.clone(),
        other => panic!("{other:?}"),
    };
    assert_eq!(g(0).roughness, None);
    assert_eq!(g(0).wave.coherence, 10.0);
    assert_eq!(g(0).micro.uv_scale, 10_000.0);
    assert_eq!(g(0).fresnel.ior, Ior::Metal(Metal::Al));
    assert_eq!(g(1).roughness, Some(0.02));
    assert_eq!(g(1).wave.coherence, 5.0);
    assert_eq!(g(1).micro.uv_scale, 100.0);
    assert_eq!(g(1).micro.surface, 1);
    assert_eq!(g(1).fresnel.ior, Ior::Metal(Metal::Fe));
    assert_eq!(s.surfaces[1].width(), 32);
}

#[test]
fn heightfield_files() {
    let dir = tempfile::tempdir().unwrap();
    let hf = Heightfield::from_fn(24, 16, 0.5, |x, y| 0.01 * x - 0.02 * y).unwrap();
    hf.save(&dir.path().join("hf.exr")).unwrap();
    let xml = scene(
        &[
            // The file's own texel, 0.5 µm.
            rect(r#"<bsdf type="wave"><string name="filename" value="hf.exr"/></bsdf>"#),
            // Texel and vertical scale given.
            rect(
                r#"<bsdf type="glint"><string name="filename" value="hf.exr"/><float name="texel" value="2"/><float name="vertical_scale" value="3"/></bsdf>"#,
            ),
            // A nested heightfield of type file.
            rect(
                r#"<bsdf type="wave"><heightfield type="file"><string name="filename" value="hf.exr"/><float name="texel" value="0.25"/></heightfield></bsdf>"#,
            ),
        ]
        .join("\n"),
    );
    let s = Scene::from_str(&xml, &dir.path().join(FILE), &[]).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.surfaces.len(), 3);
    assert_eq!(s.surfaces[0], hf);
    assert_eq!(
        s.surfaces[1],
        hf.clone().with_texel(2.0).unwrap().scaled(3.0).unwrap()
    );
    assert_eq!(s.surfaces[2], hf.clone().with_texel(0.25).unwrap());
    match &material(&s, 1).bsdf {
        Bsdf::Glint(g) => assert_eq!(g.micro.surface, 1),
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_shared_bsdf_is_one_material_and_one_heightfield() {
    let s = load(&scene(&format!(
        r#"<bsdf type="wave" id="metal">
    <float name="coherence" value="5"/>
    <heightfield type="isotropic"><integer name="size" value="32"/></heightfield>
</bsdf>
<heightfield type="brushed" id="grooves"><integer name="size" value="32"/><float name="length_along" value="16"/></heightfield>
<shape type="rectangle"><ref id="metal"/></shape>
<shape type="disk"><ref id="metal"/></shape>
<shape type="sphere"><bsdf type="wave"><ref id="grooves"/></bsdf></shape>
<shape type="sphere"><bsdf type="glint"><ref id="grooves"/></bsdf></shape>
<bsdf type="twosided" id="two">{}</bsdf>
<shape type="rectangle"><ref id="two"/></shape>
<shape type="rectangle"><ref id="two"/></shape>"#,
        wave("")
    )));
    assert_eq!(s.shape_material.len(), 6);
    assert_eq!(s.shape_material[0], s.shape_material[1]);
    assert_eq!(s.shape_material[4], s.shape_material[5]);
    // metal, the two bsdfs on grooves, two.
    assert_eq!(s.materials.len(), 4);
    // metal's, grooves, two's.
    assert_eq!(s.surfaces.len(), 3);
    let surface = |i| match &material(&s, i).bsdf {
        Bsdf::Wave(w) => w.micro.surface,
        Bsdf::Glint(g) => g.micro.surface,
        other => panic!("{other:?}"),
    };
    assert_eq!(surface(2), surface(3));
    assert_ne!(surface(0), surface(2));
    assert!(material(&s, 4).two_sided);
}

/// Mitsuba scenes often write `<ref name="bsdf" id="..."/>`: renaming the
/// reference must not duplicate the material or its heightfield.
#[test]
fn a_shared_bsdf_referenced_by_name_is_still_one_material() {
    let s = load(&scene(
        r#"<bsdf type="wave" id="metal">
    <heightfield type="isotropic" id="bumps"><integer name="size" value="32"/></heightfield>
</bsdf>
<shape type="rectangle"><ref name="bsdf" id="metal"/></shape>
<shape type="disk"><ref name="bsdf" id="metal"/></shape>
<shape type="sphere"><bsdf type="glint"><ref name="surface" id="bumps"/></bsdf></shape>"#,
    ));
    assert_eq!(s.shape_material[0], s.shape_material[1]);
    assert_eq!(s.materials.len(), 2);
    assert_eq!(s.surfaces.len(), 1);
}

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

// ---- errors ---------------------------------------------------------------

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
    // A define that a `$name` uses without a <default> is fine.
    let xml2 = xml.replace("$width", "$w");
    let d = vec![("w".to_string(), "4".to_string())];
    let scene = Scene::from_str(&xml2, Path::new(FILE), &d).unwrap();
    assert_eq!(scene.film.width, 4);
}

// ---- emitters, integrators: parameters and bad input (issue 14) ------------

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
    // An area emitter on a shape that cannot be sampled uniformly in area.
    fails_at(
        &scene("<shape type=\"sphere\">\n<transform name=\"to_world\"><scale x=\"1\" y=\"2\" z=\"1\"/></transform>\n<emitter type=\"area\"/>\n</shape>"),
        "type=\"area\"",
        &["<emitter type=\"area\">", "ellipsoid"],
    );
    fails_at(
        &scene("<shape type=\"disk\">\n<emitter type=\"area\">\n<rgb name=\"radiance\" value=\"1, -1, 1\"/>\n</emitter>\n</shape>"),
        "type=\"area\"",
        &["<emitter type=\"area\">", "radiance", "non-negative"],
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

/// The dielectric and plastic BSDFs with Mitsuba 3's defaults (values from
/// its `ior.h` table: bk7 1.5046, polypropylene 1.49, air 1.000277, water
/// 1.3330, diamond 2.419), given numbers and names, and `mask`.
#[test]
fn dielectrics_plastics_and_masks_take_mitsubas_defaults() {
    let s = load(&scene(&[
        rect(r#"<bsdf type="dielectric"/>"#),
        rect(r#"<bsdf type="thindielectric"><string name="int_ior" value="Water"/><float name="ext_ior" value="1"/><rgb name="specular_transmittance" value="0.5, 0.6, 0.7"/></bsdf>"#),
        rect(r#"<bsdf type="roughdielectric"><string name="int_ior" value="diamond"/><string name="ext_ior" value="water"/><string name="distribution" value="ggx"/><float name="alpha" value="0.3"/></bsdf>"#),
        rect(r#"<bsdf type="plastic"/>"#),
        rect(r#"<bsdf type="roughplastic"><boolean name="nonlinear" value="true"/></bsdf>"#),
        rect(r#"<bsdf type="mask"><bsdf type="twosided"><bsdf type="diffuse"/></bsdf></bsdf>"#),
    ]
    .join("\n")));
    let m = |i| &material(&s, i).bsdf;
    let close = |a: f64, b: f64| (a - b).abs() < 1e-12;
    match m(0) {
        Bsdf::Dielectric(d) => {
            assert!(close(d.eta, 1.5046 / 1.000277), "{}", d.eta);
            assert_eq!(d.specular_reflectance, DVec3::ONE);
            assert_eq!(d.specular_transmittance, DVec3::ONE);
        }
        other => panic!("{other:?}"),
    }
    match m(1) {
        Bsdf::ThinDielectric(d) => {
            assert!(close(d.eta, 1.3330), "{}", d.eta);
            assert_eq!(d.specular_transmittance, DVec3::new(0.5, 0.6, 0.7));
        }
        other => panic!("{other:?}"),
    }
    match m(2) {
        Bsdf::RoughDielectric(d) => {
            assert!(close(d.eta, 2.419 / 1.3330), "{}", d.eta);
            assert_eq!(d.microfacet.distribution, Distribution::Ggx);
            assert_eq!((d.microfacet.alpha_u, d.microfacet.alpha_v), (0.3, 0.3));
        }
        other => panic!("{other:?}"),
    }
    match m(3) {
        Bsdf::Plastic(p) => {
            assert!(close(p.eta, 1.49 / 1.000277), "{}", p.eta);
            assert_eq!(p.diffuse_reflectance, DVec3::splat(0.5));
            assert_eq!(p.specular_reflectance, DVec3::ONE);
            assert!(!p.nonlinear);
        }
        other => panic!("{other:?}"),
    }
    match m(4) {
        Bsdf::RoughPlastic(p) => {
            assert!(close(p.eta, 1.49 / 1.000277), "{}", p.eta);
            assert_eq!(p.microfacet.distribution, Distribution::Beckmann);
            assert_eq!(p.microfacet.alpha_u, 0.1);
            assert!(p.nonlinear);
        }
        other => panic!("{other:?}"),
    }
    match m(5) {
        Bsdf::Mask(k) => {
            assert_eq!(k.opacity, 0.5);
            assert!(k.nested.two_sided);
            assert!(matches!(k.nested.bsdf, Bsdf::Diffuse(_)));
        }
        other => panic!("{other:?}"),
    }
}

/// An rgb η, κ on a conductor: grey is the number itself; coloured is kept
/// as its colours.
#[test]
fn conductors_take_rgb_eta_and_k() {
    let s = load(&scene(&[
        rect(r#"<bsdf type="conductor"><rgb name="eta" value="0.3"/><rgb name="k" value="2.5"/></bsdf>"#),
        rect(r#"<bsdf type="roughconductor"><rgb name="eta" value="0.2, 0.9, 1.1"/><rgb name="k" value="3.9, 2.4, 2.2"/></bsdf>"#),
        rect(r#"<bsdf type="conductor"><rgb name="eta" value="0.2, 0.9, 1.1"/><float name="k" value="2"/></bsdf>"#),
    ]
    .join("\n")));
    match &material(&s, 0).bsdf {
        Bsdf::Conductor(c) => assert_eq!(
            c.fresnel.ior,
            Ior::Given {
                eta: Spectrum::Constant(0.3),
                k: Spectrum::Constant(2.5)
            }
        ),
        other => panic!("{other:?}"),
    }
    match &material(&s, 1).bsdf {
        Bsdf::RoughConductor(c) => assert_eq!(
            c.fresnel.ior,
            Ior::Rgb {
                eta: DVec3::new(0.2, 0.9, 1.1),
                k: DVec3::new(3.9, 2.4, 2.2)
            }
        ),
        other => panic!("{other:?}"),
    }
    match &material(&s, 2).bsdf {
        Bsdf::Conductor(c) => assert_eq!(
            c.fresnel.ior,
            Ior::Rgb {
                eta: DVec3::new(0.2, 0.9, 1.1),
                k: DVec3::splat(2.0)
            }
        ),
        other => panic!("{other:?}"),
    }
}

#[test]
fn dielectric_and_mask_errors_name_the_element() {
    let one = |bsdf: &str| scene(&rect(bsdf));
    fails_at(
        &one("<bsdf type=\"dielectric\">\n<string name=\"int_ior\" value=\"glas\"/>\n</bsdf>"),
        "type=\"dielectric\"",
        &["int_ior", "unknown IOR \"glas\"", "bk7", "diamond"],
    );
    fails_at(
        &one("<bsdf type=\"plastic\">\n<float name=\"int_ior\" value=\"0\"/>\n</bsdf>"),
        "type=\"plastic\"",
        &["int_ior = 0 is not a positive number"],
    );
    fails_at(
        &one("<bsdf type=\"thindielectric\">\n<float name=\"ext_ior\" value=\"-1.2\"/>\n</bsdf>"),
        "type=\"thindielectric\"",
        &["ext_ior = -1.2 is not a positive number"],
    );
    fails_at(
        &one("<bsdf type=\"roughdielectric\">\n<float name=\"int_ior\" value=\"1.000277\"/>\n</bsdf>"),
        "type=\"roughdielectric\"",
        &["int_ior and ext_ior", "differ"],
    );
    fails_at(
        &one("<bsdf type=\"mask\">\n<float name=\"opacity\" value=\"0.3\"/>\n</bsdf>"),
        "type=\"mask\"",
        &["needs exactly one nested bsdf"],
    );
    fails_at(
        &one("<bsdf type=\"mask\">\n<float name=\"opacity\" value=\"1.5\"/>\n<bsdf type=\"diffuse\"/>\n</bsdf>"),
        "type=\"mask\"",
        &["opacity = 1.5 is not within 0 to 1"],
    );
    fails_at(
        &one("<bsdf type=\"roughplastic\">\n<float name=\"alpha_u\" value=\"0.1\"/>\n<float name=\"alpha_v\" value=\"0.3\"/>\n</bsdf>"),
        "type=\"roughplastic\"",
        &["isotropic"],
    );
    fails_at(
        &one("<bsdf type=\"dielectric\">\n<float name=\"intior\" value=\"1.5\"/>\n</bsdf>"),
        "intior",
        &["unknown parameter \"intior\"", "int_ior"],
    );
    fails_at(
        &one("<bsdf type=\"conductor\">\n<rgb name=\"eta\" value=\"0.2, 0.3, 0.4\"/>\n<spectrum name=\"k\" value=\"400:2, 700:3\"/>\n</bsdf>"),
        "type=\"conductor\"",
        &["both as rgb", "both as spectra"],
    );
}

/// `normalmap` and `bumpmap` wrap their nested bsdf; a normal map may be
/// an rgb.
#[test]
fn normalmap_and_bumpmap_wrap_a_nested_bsdf() {
    let s = load(&scene(&rect(
        r#"<bsdf type="normalmap"><rgb name="normalmap" value="0.6, 0.5, 0.9"/><bsdf type="roughconductor"/></bsdf>"#,
    )));
    match &material(&s, 0).bsdf {
        Bsdf::NormalMap(m) => {
            assert_eq!(m.normalmap.constant(), Some(DVec3::new(0.6, 0.5, 0.9)));
            assert!(matches!(*m.nested, Bsdf::RoughConductor(_)));
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn normalmap_and_bumpmap_errors_name_the_element() {
    let one = |bsdf: &str| scene(&rect(bsdf));
    let normal = "<texture name=\"normalmap\" type=\"checkerboard\"/>";
    fails_at(
        &one("<bsdf type=\"normalmap\">\n<bsdf type=\"diffuse\"/>\n</bsdf>"),
        "type=\"normalmap\"",
        &["needs a nested <texture name=\"normalmap\">"],
    );
    fails_at(
        &one(&format!("<bsdf type=\"normalmap\">\n{normal}\n</bsdf>")),
        "type=\"normalmap\"",
        &["needs exactly one nested bsdf"],
    );
    fails_at(
        &one(&format!("<bsdf type=\"normalmap\">\n{normal}\n<float name=\"scale\" value=\"2\"/>\n<bsdf type=\"diffuse\"/>\n</bsdf>")),
        "name=\"scale\"",
        &["unknown parameter \"scale\"", "normalmap"],
    );
    fails_at(
        &one(&format!("<bsdf type=\"normalmap\">\n{normal}\n<texture name=\"bump\" type=\"checkerboard\"/>\n<bsdf type=\"diffuse\"/>\n</bsdf>")),
        "name=\"bump\"",
        &["not allowed inside a normalmap"],
    );
    fails_at(
        &one(&format!("<bsdf type=\"normalmap\">\n{normal}\n<bsdf type=\"twosided\"><bsdf type=\"diffuse\"/></bsdf>\n</bsdf>")),
        "type=\"twosided\"",
        &["put the normalmap inside the twosided"],
    );
    fails_at(
        &one(&format!(
            "<bsdf type=\"normalmap\">\n{normal}\n<bsdf type=\"dielectric\"/>\n</bsdf>"
        )),
        "type=\"dielectric\"",
        &["cannot nest inside a normalmap", "reflects from its front"],
    );
    fails_at(
        &one(&format!("<bsdf type=\"normalmap\">\n{normal}\n<boolean name=\"flip_invalid_normals\" value=\"false\"/>\n<bsdf type=\"diffuse\"/>\n</bsdf>")),
        "type=\"normalmap\"",
        &["flip_invalid_normals = false is not supported"],
    );
    fails_at(
        &one("<bsdf type=\"bumpmap\">\n<bsdf type=\"diffuse\"/>\n</bsdf>"),
        "type=\"bumpmap\"",
        &["needs exactly one nested texture"],
    );
    fails_at(
        &one("<bsdf type=\"bumpmap\">\n<texture type=\"checkerboard\"/>\n<bsdf type=\"diffuse\"/>\n</bsdf>"),
        "type=\"checkerboard\"",
        &["checkerboard has no gradient"],
    );
}
