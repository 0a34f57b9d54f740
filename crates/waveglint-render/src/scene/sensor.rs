//! The `<sensor>` element: the camera, its `hdrfilm` with its `<rfilter>`,
//! and its sampler.

use crate::camera::{focal_length_fov, Camera, FovAxis, Orthographic, Perspective};
use crate::error::Result;
use crate::film::Film;
use crate::filter::Filter;
use crate::sampler::{Sampler, MAX_SAMPLE_COUNT};
use crate::scene::load::positive;
use crate::scene::xml::Element;

/// What a `<sensor>` describes.
pub(super) struct Sensor {
    pub camera: Camera,
    pub film: Film,
    pub filter: Filter,
    pub sampler: Sampler,
}

/// A `perspective` or `orthographic` sensor (the parameter tables of
/// [`crate::camera`]'s modules) with its film and sampler.
///
/// | element   | type | parameters | default |
/// |-----------|------|------------|---------|
/// | `<film>`  | `hdrfilm` | width, height (pixel_format, component_format, file_format accepted) | 768 × 576 |
/// | `<rfilter>` in the film | `box`, `tent`, `gaussian` | see [`crate::filter`] | gaussian |
/// | `<sampler>` | see [`crate::sampler`] | sample_count, seed, jitter, strength | independent, 4 |
pub(super) fn sensor(e: &Element) -> Result<Sensor> {
    let mut film = Film {
        width: 768,
        height: 576,
    };
    let mut filter = Filter::default();
    let mut sampler = Sampler::Independent { sample_count: 4 };
    for child in &e.children {
        match child.tag.as_str() {
            "film" => (film, filter) = hdrfilm(child)?,
            "sampler" => sampler = sampler_of(child)?,
            "rfilter" => return Err(child.error("belongs inside the sensor's <film>")),
            _ => return Err(child.error("is not allowed inside a sensor")),
        }
    }
    let to_world = e.transform("to_world")?;
    let camera = match e.plugin.as_str() {
        "perspective" => {
            e.check_known(&[
                "fov",
                "fov_axis",
                "focal_length",
                "to_world",
                "near_clip",
                "far_clip",
                "focus_distance",
            ])?;
            let (fov, axis) = match (e.float("fov")?, e.string("focal_length")?) {
                (Some(_), Some(_)) => {
                    return Err(e.error("give either \"fov\" or \"focal_length\", not both"))
                }
                (Some(fov), None) => {
                    let axis: FovAxis = e
                        .string_or("fov_axis", "x")?
                        .parse()
                        .map_err(|m| e.error(m))?;
                    (fov, axis)
                }
                (None, focal) => {
                    if e.property("fov_axis").is_some() {
                        return Err(e.error("\"fov_axis\" goes with \"fov\", not \"focal_length\""));
                    }
                    let fov = focal_length_fov(focal.unwrap_or("50mm")).map_err(|m| e.error(m))?;
                    (fov, FovAxis::Diagonal)
                }
            };
            Camera::Perspective(
                Perspective::new(to_world, fov, axis, film.width, film.height)
                    .map_err(|err| e.error(err))?,
            )
        }
        "orthographic" => {
            e.check_known(&["to_world", "near_clip", "far_clip"])?;
            let near = e.float_or("near_clip", 0.01)?;
            Camera::Orthographic(
                Orthographic::new(to_world, near, film.width, film.height)
                    .map_err(|err| e.error(err))?,
            )
        }
        other => {
            return Err(e.error(format!(
                "unknown sensor type \"{other}\"; expected perspective or orthographic"
            )))
        }
    };
    Ok(Sensor {
        camera,
        film,
        filter,
        sampler,
    })
}

fn hdrfilm(e: &Element) -> Result<(Film, Filter)> {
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
    let mut filter = None;
    for child in &e.children {
        match child.tag.as_str() {
            "rfilter" if filter.is_none() => filter = Some(rfilter(child)?),
            "rfilter" => return Err(child.error("a film takes one rfilter")),
            _ => return Err(child.error("is not allowed inside a film")),
        }
    }
    let (width, height) = (side("width", 768)?, side("height", 576)?);
    // Each pixel holds its sum and layers (tens of bytes): past 2^28 pixels
    // (16384²) a frame would need tens of GB.
    if u64::from(width) * u64::from(height) > MAX_PIXELS {
        let from_define = e.property("width").is_some_and(|p| p.define.is_some());
        return Err(e.error_for(
            if from_define { "width" } else { "height" },
            format!("{width}×{height} pixels is more than the {MAX_PIXELS} a film may have"),
        ));
    }
    Ok((Film { width, height }, filter.unwrap_or_default()))
}

/// The most pixels a film may have (16384²).
const MAX_PIXELS: u64 = 1 << 28;

/// The largest filter radius accepted, in pixels.
const MAX_FILTER_RADIUS: f64 = 64.0;

fn rfilter(e: &Element) -> Result<Filter> {
    let filter = match e.plugin.as_str() {
        "box" => {
            e.check_known(&[])?;
            Filter::Box
        }
        "tent" => {
            e.check_known(&["radius"])?;
            Filter::Tent {
                radius: positive(e, "radius", e.float_or("radius", 1.0)?)?,
            }
        }
        "gaussian" => {
            e.check_known(&["stddev"])?;
            Filter::Gaussian {
                stddev: positive(e, "stddev", e.float_or("stddev", 0.5)?)?,
            }
        }
        other => {
            return Err(e.error(format!(
                "unknown rfilter type \"{other}\"; expected box, tent or gaussian"
            )))
        }
    };
    if filter.radius() > MAX_FILTER_RADIUS {
        return Err(e.error(format!(
            "its radius {} exceeds {MAX_FILTER_RADIUS} pixels",
            filter.radius()
        )));
    }
    Ok(filter)
}

fn sampler_of(e: &Element) -> Result<Sampler> {
    if let Some(c) = e.children.first() {
        return Err(c.error("is not allowed inside a sampler"));
    }
    let count = e.integer_or("sample_count", 4)?;
    if !(1..=i64::from(MAX_SAMPLE_COUNT)).contains(&count) {
        return Err(e.error_for(
            "sample_count",
            format!("sample_count = {count} is not within 1 to {MAX_SAMPLE_COUNT}"),
        ));
    }
    let sample_count = count as u32;
    let jitter = || e.boolean_or("jitter", true);
    match e.plugin.as_str() {
        "independent" | "ldsampler" => {
            e.check_known(&["sample_count", "seed"])?;
            Ok(if e.plugin == "independent" {
                Sampler::Independent { sample_count }
            } else {
                Sampler::LowDiscrepancy { sample_count }
            })
        }
        "stratified" | "multijitter" => {
            e.check_known(&["sample_count", "seed", "jitter"])?;
            Ok(if e.plugin == "stratified" {
                Sampler::Stratified {
                    sample_count,
                    jitter: jitter()?,
                }
            } else {
                Sampler::MultiJitter {
                    sample_count,
                    jitter: jitter()?,
                }
            })
        }
        "orthogonal" => {
            e.check_known(&["sample_count", "seed", "jitter", "strength"])?;
            let strength = e.integer_or("strength", 2)?;
            if strength < 1 {
                return Err(e.error(format!("strength = {strength} is not a positive integer")));
            }
            Ok(Sampler::Orthogonal {
                sample_count,
                jitter: jitter()?,
            })
        }
        other => Err(e.error(format!(
            "unknown sampler type \"{other}\"; expected independent, stratified, multijitter, orthogonal or ldsampler"
        ))),
    }
}
