//! Rendered frames against what the physics predicts, determinism and crops.

use std::f64::consts::PI;
use std::path::Path;

use glam::DVec3;
use waveglint::optics::Metal;
use waveglint::wave::CUT_SIGMAS;
use waveglint_render::{
    render, Crop, Image, RenderSettings, Scene, SurfaceOptics, Wavelengths, COMPONENT_NAMES,
};

/// The paper's regular sub-pixel grid, one sample at each pixel's centre.
const REGULAR: &str = r#"<sampler type="stratified">
    <integer name="sample_count" value="1"/>
    <boolean name="jitter" value="false"/>
</sampler>"#;

/// A 5 cm patch in z = 0 seen from `camera`, lit by one point light.
fn patch(camera: DVec3, light: DVec3, size: (u32, u32), fov: f64, bsdf: &str) -> Scene {
    patch_sampled(camera, light, size, fov, bsdf, REGULAR)
}

/// [`patch`] with the given `<sampler>`.
fn patch_sampled(
    camera: DVec3,
    light: DVec3,
    size: (u32, u32),
    fov: f64,
    bsdf: &str,
    sampler: &str,
) -> Scene {
    let xml = format!(
        r#"<scene version="3.0.0">
            <sensor type="perspective">
                <float name="fov" value="{fov}"/>
                <transform name="to_world">
                    <lookat origin="{}, {}, {}" target="0, 0, 0" up="0, 0, 1"/>
                </transform>
                <film type="hdrfilm">
                    <integer name="width" value="{}"/>
                    <integer name="height" value="{}"/>
                </film>
                {sampler}
            </sensor>
            <emitter type="point">
                <point name="position" x="{}" y="{}" z="{}"/>
                <rgb name="intensity" value="0.5"/>
            </emitter>
            <shape type="rectangle">
                <transform name="to_world"><scale value="0.025"/></transform>
                {bsdf}
            </shape>
        </scene>"#,
        camera.x, camera.y, camera.z, size.0, size.1, light.x, light.y, light.z
    );
    Scene::from_str(&xml, Path::new("test.xml"), &[]).unwrap()
}

fn single(l: f64) -> RenderSettings {
    RenderSettings {
        wavelengths: Wavelengths::Single(l),
        ..RenderSettings::default()
    }
}

fn brightest(img: &Image) -> (u32, u32, f32) {
    let mut best = (0, 0, f32::MIN);
    for y in 0..img.height {
        for x in 0..img.width {
            let v = img.at(x, y)[1];
            if v > best.2 {
                best = (x, y, v);
            }
        }
    }
    best
}

const FLAT_WAVE: &str = r#"<bsdf type="wave">
    <float name="uv_scale" value="50000"/>
    <float name="coherence" value="10"/>
    <string name="material" value="Al"/>
    <heightfield type="flat"><integer name="size" value="64"/></heightfield>
</bsdf>"#;

/// A flat wave patch mirrors the light where geometry puts it, with the
/// radiance `f_r F I cosθ_i / r²` that the BRDF predicts: at the mirror
/// direction `f_r = ξ1 (∫w)² = 4πσ_c²/λ²` for R-OHS with ∫w² = 1, times
/// `(1 − e^{−9/2})²` for the coherence kernel cut at 3σ_c.
#[test]
fn flat_wave_patch_peak_radiance() {
    let d = 0.1;
    let camera = DVec3::new(0.0, -d, d);
    let light = DVec3::new(0.0, d, d);
    // An odd film: the centre pixel's centre looks exactly at the origin,
    // the mirror point.
    let scene = patch(camera, light, (33, 33), 2.0, FLAT_WAVE);
    let lambda = 0.5;
    let img = render(&scene, single(lambda), None, &|_| {}).unwrap();
    let (x, y, peak) = brightest(&img);
    assert_eq!((x, y), (16, 16));

    let sigma: f64 = 10.0;
    let cut = 1.0 - (-CUT_SIGMAS * CUT_SIGMAS / 2.0).exp();
    let f_r = 4.0 * PI * sigma * sigma / (lambda * lambda) * cut * cut;
    let cos_i = 0.5f64.sqrt();
    let r2 = 2.0 * d * d;
    let fresnel = Metal::Al.reflectance(cos_i, lambda);
    let want = f_r * fresnel * 0.5 * cos_i / r2;
    let got = f64::from(peak);
    assert!(
        (got - want).abs() <= 0.01 * want,
        "peak radiance {got}, predicted {want}"
    );
    let rgb = img.at(16, 16);
    assert!(
        rgb[0] == rgb[1] && rgb[1] == rgb[2],
        "single λ is grey: {rgb:?}"
    );
}

/// With the light off the symmetric position the highlight moves to the
/// mirror point of the plane, projected through the camera.
#[test]
fn flat_wave_highlight_sits_at_the_mirror_point() {
    let camera = DVec3::new(0.0, -0.08, 0.09);
    let light = DVec3::new(0.012, 0.07, 0.06);
    // The lobe is ±0.006 wide: a wide angle per pixel still catches it
    // only near the mirror point.
    let scene = patch(camera, light, (96, 64), 22.0, FLAT_WAVE);
    let img = render(&scene, single(0.5), None, &|_| {}).unwrap();
    let (x, y, _) = brightest(&img);
    // Mirror the light in z = 0 and intersect the segment to the camera.
    let mirrored = DVec3::new(light.x, light.y, -light.z);
    let p = camera + (mirrored - camera) * (camera.z / (camera.z - mirrored.z));
    let film = scene.camera.project(p).unwrap();
    let (px, py) = (film.x * 96.0, film.y * 64.0);
    assert!(
        (f64::from(x) + 0.5 - px).abs() <= 1.0 && (f64::from(y) + 0.5 - py).abs() <= 1.0,
        "brightest pixel ({x}, {y}), mirror point projects to ({px:.2}, {py:.2})"
    );
}

/// The green channel's sum and centroid (x, y) in pixels.
fn green_moments(img: &Image) -> (f64, f64, f64) {
    let (mut s, mut sx, mut sy) = (0.0, 0.0, 0.0);
    for y in 0..img.height {
        for x in 0..img.width {
            let v = f64::from(img.at(x, y)[1]);
            s += v;
            sx += v * f64::from(x);
            sy += v * f64::from(y);
        }
    }
    (s, sx / s, sy / s)
}

fn bumpy(kind: &str) -> String {
    bumpy_with(kind, "")
}

/// [`bumpy`] with `extra` parameters in the bsdf.
fn bumpy_with(kind: &str, extra: &str) -> String {
    format!(
        r#"<bsdf type="{kind}">
            <float name="uv_scale" value="50000"/>
            {extra}
            {model}
            <float name="coherence" value="10"/>
            <string name="material" value="Al"/>
            <heightfield type="isotropic">
                <integer name="size" value="512"/>
                <float name="rms_height" value="{h}"/>
                <float name="correlation" value="{l}"/>
                <integer name="seed" value="5"/>
            </heightfield>
        </bsdf>"#,
        h = 2.0,
        l = 80.0,
        model = if kind == "wave" {
            r#"<string name="model" value="kirchhoff"/>"#
        } else {
            ""
        }
    )
}

/// With bumps far larger than λ (ℓ = 80 µm, rms slope 0.035) the wave and
/// geometric highlights agree in position and in total energy. The wave side
/// uses Kirchhoff, whose ξ3 = c_i + c_o has the geometric limit at any
/// incidence; R-OHS's ξ3 = 2 exceeds it off normal incidence and widens
/// the lobe (in this 45° view it gave 28% more energy).
#[test]
fn wave_and_glint_agree_on_large_features() {
    let camera = DVec3::new(0.0, -0.085, 0.085);
    let light = DVec3::new(0.0, 0.085, 0.085);
    let size = (64, 48);
    let wave = patch(camera, light, size, 30.0, &bumpy("wave"));
    let glint = patch(camera, light, size, 30.0, &bumpy("glint"));
    let settings = RenderSettings {
        sample_count: Some(4),
        ..single(0.5)
    };
    let a = render(&wave, settings.clone(), None, &|_| {}).unwrap();
    let b = render(&glint, settings.clone(), None, &|_| {}).unwrap();
    // And the wave scene rendered with --optics geometric is the glint one.
    let c = render(
        &wave,
        RenderSettings {
            optics: SurfaceOptics::Geometric,
            ..settings
        },
        None,
        &|_| {},
    )
    .unwrap();
    assert_eq!(b, c);
    let (ea, xa, ya) = green_moments(&a);
    let (eb, xb, yb) = green_moments(&b);
    assert!(ea > 0.0 && eb > 0.0);
    eprintln!("energy wave {ea:.1} glint {eb:.1}; centroids ({xa:.2}, {ya:.2}) ({xb:.2}, {yb:.2})");
    assert!(
        (ea - eb).abs() <= 0.05 * eb,
        "total energy: wave {ea:.4}, glint {eb:.4}"
    );
    assert!(
        (xa - xb).abs() <= 0.5 && (ya - yb).abs() <= 0.5,
        "centroids: wave ({xa:.2}, {ya:.2}), glint ({xb:.2}, {yb:.2})"
    );
}

/// Curvature kernels (the `kernel` parameter) render the large bumps of
/// [`wave_and_glint_agree_on_large_features`] as linear kernels do: the same
/// energy to 2% and centroid to a tenth of a pixel, but not the same image.
#[test]
fn curvature_kernels_render_large_features_alike() {
    let camera = DVec3::new(0.0, -0.085, 0.085);
    let light = DVec3::new(0.0, 0.085, 0.085);
    let size = (64, 48);
    let settings = RenderSettings {
        sample_count: Some(4),
        ..single(0.5)
    };
    let curved = bumpy_with("wave", r#"<string name="kernel" value="curvature"/>"#);
    let a = render(
        &patch(camera, light, size, 30.0, &bumpy("wave")),
        settings.clone(),
        None,
        &|_| {},
    )
    .unwrap();
    let b = render(
        &patch(camera, light, size, 30.0, &curved),
        settings,
        None,
        &|_| {},
    )
    .unwrap();
    assert_ne!(a, b);
    let ((ea, xa, ya), (eb, xb, yb)) = (green_moments(&a), green_moments(&b));
    eprintln!(
        "energy linear {ea:.2} curvature {eb:.2}; centroids ({xa:.2}, {ya:.2}) ({xb:.2}, {yb:.2})"
    );
    assert!(
        ea > 0.0 && (ea - eb).abs() <= 0.02 * ea,
        "energy: linear {ea:.4}, curvature {eb:.4}"
    );
    assert!((xa - xb).abs() <= 0.1 && (ya - yb).abs() <= 0.1);
}

/// Spectral renders of a wavelength-dependent surface have colour; the same
/// scene renders bit-identically twice, and crops reassemble into the frame.
#[test]
fn deterministic_and_crops_reassemble() {
    let camera = DVec3::new(0.0, -0.085, 0.085);
    let light = DVec3::new(0.0, 0.085, 0.085);
    // Random sample positions, so that each depends on its pixel's own
    // coordinates (not the tile's or the crop's).
    let scene = patch_sampled(
        camera,
        light,
        (40, 30),
        30.0,
        &bumpy("wave")
            .replace("80", "10")
            .replace("\"2\"", "\"0.25\""),
        r#"<sampler type="independent"/>"#,
    );
    let settings = RenderSettings {
        sample_count: Some(4),
        ..RenderSettings::default()
    };
    let full = render(&scene, settings.clone(), None, &|_| {}).unwrap();
    let again = render(&scene, settings.clone(), None, &|_| {}).unwrap();
    assert_eq!(full, again);
    assert!(full.rgb.iter().any(|p| p[0] > 0.0));

    // NaN everywhere, so that a pixel no crop covers fails the comparison.
    let mut pasted = Image::black(40, 30, &COMPONENT_NAMES);
    pasted.rgb.fill([f32::NAN; 3]);
    for l in &mut pasted.layers {
        l.rgb.fill([f32::NAN; 3]);
    }
    for crop in [
        Crop {
            x: 0,
            y: 0,
            width: 17,
            height: 11,
        },
        Crop {
            x: 17,
            y: 0,
            width: 23,
            height: 11,
        },
        Crop {
            x: 0,
            y: 11,
            width: 40,
            height: 19,
        },
    ] {
        let tile = render(&scene, settings.clone(), Some(crop), &|_| {}).unwrap();
        pasted.paste(&tile, crop).unwrap();
    }
    assert_eq!(pasted, full);
    assert!(render(
        &scene,
        settings,
        Some(Crop {
            x: 30,
            y: 0,
            width: 11,
            height: 1
        }),
        &|_| {}
    )
    .is_err());
}
