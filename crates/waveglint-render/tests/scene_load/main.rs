//! Scene building: every supported element with the values it must give,
//! and every error with its file, line and what it names.

mod bsdfs;
mod defaults;
mod emitters;
mod errors;
mod flat_form;
mod sensors;
mod shapes;
mod textures;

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
