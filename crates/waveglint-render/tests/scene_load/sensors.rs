//! Sensors, films, samplers and reconstruction filters: Mitsuba 3's
//! values and defaults.

use super::*;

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
