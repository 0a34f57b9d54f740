//! Global illumination against closed forms and against itself (issue 14):
//! white furnaces, the depth of paths, MIS against each of its techniques,
//! and convergence as 1/√spp.

mod common;

use std::path::Path;

use common::images::{agreement, blocks, noise};
use waveglint_render::{render, Image, RenderSettings, Scene, Wavelengths};

fn load(xml: &str) -> Scene {
    Scene::from_str(xml, Path::new("gi.xml"), &[]).unwrap_or_else(|e| panic!("{e}\n{xml}"))
}

fn settings(spp: u32, seed: u64) -> RenderSettings {
    RenderSettings {
        sample_count: Some(spp),
        seed,
        ..RenderSettings::default()
    }
}

fn go(scene: &Scene, s: RenderSettings) -> Image {
    render(scene, s, None, &|_| {}).unwrap()
}

/// The mean of (R + G + B)/3 over the `n × n` pixels at the image's centre.
fn centre(img: &Image, n: u32) -> f64 {
    let (x0, y0) = ((img.width - n) / 2, (img.height - n) / 2);
    let mut sum = 0.0;
    for y in y0..y0 + n {
        for x in x0..x0 + n {
            let p = img.at(x, y);
            sum += (f64::from(p[0]) + f64::from(p[1]) + f64::from(p[2])) / 3.0;
        }
    }
    sum / f64::from(n * n)
}

/// A unit sphere at the origin filling the middle of a small frame, with
/// `bsdf`, under a constant environment of radiance 1, rendered by
/// `integrator` (an `<integrator>` element, or "" for Mitsuba's default `path`).
fn furnace(bsdf: &str, integrator: &str) -> String {
    format!(
        r#"<scene version="3.0.0">
    {integrator}
    <sensor type="perspective">
        <float name="fov" value="30"/>
        <transform name="to_world"><lookat origin="0, -6, 0" target="0, 0, 0" up="0, 0, 1"/></transform>
        <film type="hdrfilm"><integer name="width" value="24"/><integer name="height" value="24"/><rfilter type="box"/></film>
        <sampler type="independent"/>
    </sensor>
    <emitter type="constant"><rgb name="radiance" value="1"/></emitter>
    <shape type="sphere">{bsdf}</shape>
</scene>"#
    )
}

/// White furnace: a non-absorbing sphere inside a uniform environment
/// reflects exactly the environment, so it vanishes against it. The centre
/// of the frame faces the camera; tolerances are the Monte Carlo noise of
/// 1024 samples × 36 pixels (measured: 1.3e-3 diffuse, 2.7e-3 for `wave` at
/// 256), none for the mirror; `wave` loses no mass below the horizon at
/// normal incidence. The same with the `direct` integrator, which sees the
/// environment through one bounce too: it must prepare `wave`'s kernel lobe
/// (`PrepareContext::kernel_lobes`), which it skips under point lights alone.
#[test]
fn white_furnace() {
    let cases = [
        (
            "diffuse ρ = 1",
            r#"<bsdf type="diffuse"><rgb name="reflectance" value="1"/></bsdf>"#,
            3e-3,
        ),
        (
            "mirror conductor",
            r#"<bsdf type="conductor"><string name="material" value="none"/></bsdf>"#,
            1e-6,
        ),
        (
            "wave, F = 1",
            r#"<bsdf type="wave">
                <string name="material" value="none"/>
                <float name="uv_scale" value="1000"/>
                <heightfield type="isotropic"><integer name="size" value="256"/></heightfield>
            </bsdf>"#,
            3e-3,
        ),
    ];
    for integrator in ["", r#"<integrator type="direct"/>"#] {
        for (name, bsdf, tol) in cases {
            let img = go(&load(&furnace(bsdf, integrator)), settings(1024, 1));
            let c = centre(&img, 6);
            assert!(
                (c - 1.0).abs() < tol,
                "{name}, {integrator}: the centre reflects {c}, not 1"
            );
        }
    }
}

/// The depth of a path, exactly as Mitsuba counts it: inside a closed sphere
/// whose inner surface emits L = 1 and is diffuse of albedo ρ = ½, every
/// path sees L after each bounce, so `max_depth` d gives Σ_{k<d} ρ^k (and
/// −1 the limit 1/(1 − ρ) = 2, Russian roulette included). The estimate
/// has no variance at all but from Russian roulette: each path's terms are
/// exact.
#[test]
fn path_depth_counts_segments() {
    let scene = |depth: i64| {
        load(&format!(
            r#"<scene version="3.0.0">
    <integrator type="path"><integer name="max_depth" value="{depth}"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="60"/>
        <transform name="to_world"><lookat origin="0.2, 0.1, 0" target="1, 0, 0" up="0, 0, 1"/></transform>
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/><rfilter type="box"/></film>
        <sampler type="independent"/>
    </sensor>
    <shape type="sphere">
        <boolean name="flip_normals" value="true"/>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.5"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="1"/></emitter>
    </shape>
</scene>"#
        ))
    };
    for depth in [0, 1, 2, 3, 5] {
        let want: f64 = (0..depth).map(|k| 0.5f64.powi(k)).sum();
        let got = centre(&go(&scene(i64::from(depth)), settings(16, 2)), 8);
        assert!(
            (got - want).abs() < 1e-5,
            "max_depth {depth}: {got}, want {want}"
        );
    }
    let got = centre(&go(&scene(-1), settings(256, 2)), 8);
    assert!((got - 2.0).abs() < 0.01, "unbounded: {got}");
}

/// Direct light from a sphere light against its closed form: a sphere of
/// radius R and radiance L whose centre is at distance d from a point, at
/// angle θ from its normal and wholly above its horizon, gives irradiance
/// `E = π L (R/d)² cos θ`, so a diffuse floor of albedo ρ there has radiance
/// `ρ L (R/d)² cos θ`. Emitter sampling alone (uniform in the cone the
/// sphere subtends), whose every shadow ray must reach the light; seen
/// through a 2° field of view, over which the closed form varies by 0.02%.
#[test]
fn sphere_light_irradiance_closed_form() {
    let scene = load(
        r#"<scene version="3.0.0">
    <integrator type="direct"><integer name="bsdf_samples" value="0"/><boolean name="hide_emitters" value="true"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="2"/>
        <transform name="to_world"><lookat origin="0.3, 0.2, 3" target="0.3, 0.2, 0" up="0, 1, 0"/></transform>
        <film type="hdrfilm"><integer name="width" value="4"/><integer name="height" value="4"/><rfilter type="box"/></film>
        <sampler type="independent"/>
    </sensor>
    <shape type="sphere"><point name="center" x="0" y="0" z="2"/><float name="radius" value="0.5"/>
        <emitter type="area"><rgb name="radiance" value="5"/></emitter></shape>
    <shape type="rectangle"><transform name="to_world"><scale value="4"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.5"/></bsdf></shape>
</scene>"#,
    );
    let d2: f64 = 0.3 * 0.3 + 0.2 * 0.2 + 4.0;
    let want = 0.5 * 5.0 * (0.25 / d2) * (2.0 / d2.sqrt());
    let got = centre(&go(&scene, settings(1024, 4)), 4);
    assert!((got / want - 1.0).abs() < 2e-3, "{got}, closed form {want}");
}

/// A 48×32 frame of `shapes` lit by the studio environment and a spherical
/// area light, rendered by `integrator` (an `<integrator>` element).
fn studio_lit(integrator: &str, shapes: &str) -> Scene {
    let dir = tempfile::tempdir().unwrap();
    let studio = dir.path().join("studio.exr");
    waveglint_render::emitter::studio::studio(64)
        .write_exr(&studio)
        .unwrap();
    load(&format!(
        r#"<scene version="3.0.0">
    {integrator}
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world"><lookat origin="0, -5, 2" target="0, 0, 0.5" up="0, 0, 1"/></transform>
        <film type="hdrfilm"><integer name="width" value="48"/><integer name="height" value="32"/><rfilter type="box"/></film>
        <sampler type="independent"/>
    </sensor>
    <emitter type="envmap">
        <string name="filename" value="{}"/>
        <transform name="to_world"><rotate x="1" angle="90"/></transform>
    </emitter>
    <shape type="sphere">
        <point name="center" x="1.5" y="1" z="2.5"/><float name="radius" value="0.8"/>
        <emitter type="area"><rgb name="radiance" value="1.2, 1, 0.8"/></emitter>
    </shape>
    {shapes}
</scene>"#,
        studio.display()
    ))
}

/// A studio-lit scene with an area light, as `direct` sees it.
fn direct_scene(emitter_samples: u32, bsdf_samples: u32) -> Scene {
    studio_lit(
        &format!(
            r#"<integrator type="direct">
        <integer name="emitter_samples" value="{emitter_samples}"/>
        <integer name="bsdf_samples" value="{bsdf_samples}"/>
    </integrator>"#
        ),
        r#"<shape type="rectangle"><transform name="to_world"><scale value="3"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.6"/></bsdf></shape>
    <shape type="sphere"><point name="center" x="-0.6" y="0" z="0.5"/><float name="radius" value="0.5"/>
        <bsdf type="roughconductor"><float name="alpha" value="0.15"/></bsdf></shape>
    <shape type="sphere"><point name="center" x="0.6" y="0" z="0.5"/><float name="radius" value="0.5"/>
        <bsdf type="roughconductor"><string name="distribution" value="ggx"/><float name="alpha" value="0.4"/></bsdf></shape>"#,
    )
}

/// MIS is unbiased: the same scene by emitter sampling only, BSDF sampling
/// only and both converges to one image. Each pair's block means differ by
/// their noise alone (measured from two seeds of each technique), both
/// over the image (z of the mean) and block by block (z_rms ≈ 1). Tried:
/// scaling the emitter samples' MIS weight by 1.02 (a 2% bias between the
/// techniques) gives z = 3.4 and fails.
#[test]
fn mis_agrees_with_each_technique() {
    let spp = 256;
    let techniques = [("emitter only", 1, 0), ("BSDF only", 0, 1), ("MIS", 1, 1)];
    let renders: Vec<(Vec<f64>, f64)> = techniques
        .iter()
        .map(|&(_, e, b)| {
            let scene = direct_scene(e, b);
            let a1 = blocks(&go(&scene, settings(spp, 1)).rgb, 48, 4);
            let a2 = blocks(&go(&scene, settings(spp, 2)).rgb, 48, 4);
            let s = noise(&a1, &a2);
            (a1, s)
        })
        .collect();
    for i in 0..3 {
        for j in i + 1..3 {
            let a = agreement(&renders[i].0, &renders[j].0, renders[i].1, renders[j].1);
            let names = (techniques[i].0, techniques[j].0);
            assert!(a.z_mean.abs() < 3.0 && a.z_rms < 1.3, "{names:?}: {a:?}");
        }
    }
    // MIS has less noise than either technique alone.
    assert!(
        renders[2].1 < renders[0].1 && renders[2].1 < renders[1].1,
        "noise {:?}",
        renders.iter().map(|r| r.1).collect::<Vec<_>>()
    );
}

/// The error against a high-spp render falls as 1/√spp: 16× the samples
/// a quarter of the error (within 20%), on the path-traced scene.
#[test]
fn error_falls_as_one_over_root_spp() {
    let scene = direct_scene(1, 1);
    let single = |spp, seed| RenderSettings {
        wavelengths: Wavelengths::Single(0.55),
        ..settings(spp, seed)
    };
    let reference = blocks(&go(&scene, single(1024, 9)).rgb, 48, 4);
    let rms = |spp: u32| {
        let b = blocks(&go(&scene, single(spp, 3)).rgb, 48, 4);
        (b.iter()
            .zip(&reference)
            .map(|(x, y)| (x - y).powi(2))
            .sum::<f64>()
            / b.len() as f64)
            .sqrt()
    };
    let (e4, e64) = (rms(4), rms(64));
    let ratio = e4 / e64;
    assert!(
        (ratio - 4.0).abs() < 0.8,
        "error at 4 spp {e4}, at 64 spp {e64}: ratio {ratio}, want 4"
    );
}

/// Kernels drawn at each vertex (`lobe_kernels`, docs/kernel-lobe.md) render
/// the whole sum's image: a brushed `wave` floor and an isotropic `wave`
/// sphere under the studio and an area light, path traced, with every kernel
/// of the coherence area (0) and with 1 and 8 drawn; block means agree within
/// their noise (measured from two seeds each), as in
/// [`mis_agrees_with_each_technique`].
#[test]
fn drawn_kernels_render_the_whole_sum() {
    let scene = |lobe_kernels: u32| {
        let wave = |material: &str, heightfield: &str| {
            format!(
                r#"<bsdf type="wave">
            <integer name="lobe_kernels" value="{lobe_kernels}"/>
            <float name="uv_scale" value="2000"/>
            <string name="material" value="{material}"/>
            <heightfield type="{heightfield}"><integer name="size" value="256"/></heightfield>
        </bsdf>"#
            )
        };
        studio_lit(
            r#"<integrator type="path"><integer name="max_depth" value="4"/></integrator>"#,
            &format!(
                r#"<shape type="rectangle"><transform name="to_world"><scale value="3"/></transform>{}</shape>
    <shape type="sphere"><point name="center" x="0" y="0" z="0.6"/><float name="radius" value="0.6"/>{}</shape>"#,
                wave("Al", "brushed"),
                wave("Au", "isotropic")
            ),
        )
    };
    let single = |seed| RenderSettings {
        wavelengths: Wavelengths::Single(0.55),
        ..settings(128, seed)
    };
    // Seeds of their own, so that the renders' noise is independent.
    let renders: Vec<(u32, Vec<f64>, f64)> = [(0, 1), (1, 3), (8, 5)]
        .into_iter()
        .map(|(m, seed)| {
            let s = scene(m);
            let a1 = blocks(&go(&s, single(seed)).rgb, 48, 4);
            let a2 = blocks(&go(&s, single(seed + 1)).rgb, 48, 4);
            let noise = noise(&a1, &a2);
            (m, a1, noise)
        })
        .collect();
    let (_, whole, s0) = &renders[0];
    for (m, drawn, s) in &renders[1..] {
        let a = agreement(whole, drawn, *s0, *s);
        assert!(
            a.z_mean.abs() < 3.0 && a.z_rms < 1.3,
            "lobe_kernels {m} against 0: {a:?}"
        );
    }
}
