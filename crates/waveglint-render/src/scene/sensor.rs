//! The `<sensor>` element: the camera, its `hdrfilm` and its sampler.

use crate::camera::{Camera, FovAxis};
use crate::error::Result;
use crate::film::Film;
use crate::sampler::Sampler;
use crate::scene::xml::Element;

/// `perspective` sensor with its `hdrfilm` and sampler.
///
/// | parameter  | type      | default     |
/// |------------|-----------|-------------|
/// | fov        | float     | (required)  |
/// | fov_axis   | string    | x           |
/// | to_world   | transform | identity    |
/// | film: `hdrfilm` width, height | integer | 768, 576 |
/// | sampler: `independent` or `stratified` sample_count (and jitter) | integer | 4 |
pub(super) fn perspective(e: &Element) -> Result<(Camera, Film, Sampler)> {
    if e.plugin != "perspective" {
        return Err(e.error(format!(
            "unknown sensor type \"{}\"; expected perspective",
            e.plugin
        )));
    }
    e.check_known(&[
        "fov",
        "fov_axis",
        "to_world",
        "near_clip",
        "far_clip",
        "focus_distance",
    ])?;
    let mut film = Film {
        width: 768,
        height: 576,
    };
    let mut sampler = Sampler::Independent { sample_count: 4 };
    for child in &e.children {
        match child.tag.as_str() {
            "film" => film = hdrfilm(child)?,
            "sampler" => sampler = sampler_of(child)?,
            // Reconstruction filters: each pixel averages its own samples (box).
            "rfilter" => {}
            _ => return Err(child.error("is not allowed inside a sensor")),
        }
    }
    let fov = e
        .float("fov")?
        .ok_or_else(|| e.error("needs a \"fov\" (degrees)"))?;
    let axis: FovAxis = e
        .string_or("fov_axis", "x")?
        .parse()
        .map_err(|m| e.error(m))?;
    let camera = Camera::new(e.transform("to_world")?, fov, axis, film.width, film.height)
        .map_err(|err| e.error(err))?;
    Ok((camera, film, sampler))
}

fn hdrfilm(e: &Element) -> Result<Film> {
    if e.plugin != "hdrfilm" {
        return Err(e.error(format!(
            "unknown film type \"{}\"; expected hdrfilm",
            e.plugin
        )));
    }
    e.check_known(&[
        "width",
        "height",
        "pixel_format",
        "component_format",
        "file_format",
    ])?;
    let side = |name: &str, default: i64| -> Result<u32> {
        let v = e.integer_or(name, default)?;
        if !(1..=65536).contains(&v) {
            return Err(e.error_for(
                name,
                format!("{name} = {v} is not within 1 to 65536 pixels"),
            ));
        }
        Ok(v as u32)
    };
    Ok(Film {
        width: side("width", 768)?,
        height: side("height", 576)?,
    })
}

fn sampler_of(e: &Element) -> Result<Sampler> {
    if let Some(c) = e.children.first() {
        return Err(c.error("is not allowed inside a sampler"));
    }
    let count = e.integer_or("sample_count", 4)?;
    if !(1..=1 << 20).contains(&count) {
        return Err(e.error_for(
            "sample_count",
            format!("sample_count = {count} is not within 1 to 2^20"),
        ));
    }
    let sample_count = count as u32;
    match e.plugin.as_str() {
        "independent" => {
            e.check_known(&["sample_count", "seed"])?;
            Ok(Sampler::Independent { sample_count })
        }
        "stratified" => {
            e.check_known(&["sample_count", "seed", "jitter"])?;
            Ok(Sampler::Stratified {
                sample_count,
                jitter: e.boolean_or("jitter", true)?,
            })
        }
        other => Err(e.error(format!(
            "unknown sampler type \"{other}\"; expected independent or stratified"
        ))),
    }
}
