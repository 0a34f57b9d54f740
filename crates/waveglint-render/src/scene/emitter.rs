//! The `<emitter>` elements: each plugin's parameters (the tables of
//! [`crate::emitter`]'s modules) into an [`Emitter`].

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::Arc;

use glam::DVec3;
use waveglint::error::Shown;

use crate::emitter::envmap::LatLong;
use crate::emitter::{Area, Constant, Directional, Emitter, Envmap, PointLight, Spot};
use crate::error::Result;
use crate::scene::xml::Element;
use crate::shape::{Shape, ShapeSampler};

/// A top-level emitter. `maps` caches environment maps by file, so that a
/// file is read once.
pub(super) fn top_level(e: &Element, maps: &mut HashMap<PathBuf, Arc<LatLong>>) -> Result<Emitter> {
    no_children(e)?;
    Ok(match e.plugin.as_str() {
        "point" => {
            e.check_known(&["position", "to_world", "intensity"])?;
            let origin = e.transform("to_world")?.transform_point3(DVec3::ZERO);
            Emitter::Point(PointLight {
                position: e.point_or("position", origin)?,
                intensity: colour(e, "intensity")?,
            })
        }
        "spot" => {
            e.check_known(&["to_world", "intensity", "cutoff_angle", "beam_width"])?;
            let cutoff = e.float_or("cutoff_angle", 20.0)?;
            if !(cutoff > 0.0 && cutoff <= 180.0) {
                return Err(e.error_for("cutoff_angle", format!("cutoff_angle = {cutoff} is not within (0, 180] degrees")));
            }
            let beam = e.float_or("beam_width", cutoff * 0.75)?;
            if !(beam >= 0.0 && beam <= cutoff) {
                return Err(e.error(format!(
                    "beam_width = {beam} is not within [0, cutoff_angle = {cutoff}] degrees"
                )));
            }
            Emitter::Spot(Spot {
                to_world: e.transform("to_world")?,
                intensity: colour(e, "intensity")?,
                cutoff_angle: cutoff,
                beam_width: beam,
            })
        }
        "directional" => {
            e.check_known(&["irradiance", "direction", "to_world"])?;
            let direction = match (e.property("direction"), e.property("to_world")) {
                (Some(_), Some(_)) => {
                    return Err(e.error("give either \"direction\" or \"to_world\", not both"))
                }
                (Some(_), None) => e.vector_or("direction", DVec3::Z)?,
                (None, _) => e.transform("to_world")?.transform_vector3(DVec3::Z),
            };
            let direction = direction
                .try_normalize()
                .ok_or_else(|| e.error(format!("direction {direction} has no length")))?;
            Emitter::Directional(Directional {
                direction,
                irradiance: colour(e, "irradiance")?,
            })
        }
        "constant" => {
            e.check_known(&["radiance"])?;
            Emitter::Constant(Constant {
                radiance: colour(e, "radiance")?,
            })
        }
        "envmap" => {
            e.check_known(&["filename", "scale", "to_world"])?;
            let path = e
                .path("filename")?
                .ok_or_else(|| e.error("needs a \"filename\" (a latitude-longitude .exr or .hdr)"))?;
            let map = match maps.get(&path) {
                Some(m) => m.clone(),
                None => {
                    let m = Arc::new(LatLong::load(&path).map_err(|err| e.error(err))?);
                    maps.insert(path, m.clone());
                    m
                }
            };
            let scale = e.float_or("scale", 1.0)?;
            if !(0.0..=MAX_EMISSION).contains(&scale) {
                return Err(e.error_for(
                    "scale",
                    format!(
                        "scale = {} is not a number from 0 to {MAX_EMISSION:e}",
                        Shown(scale)
                    ),
                ));
            }
            Emitter::Envmap(Envmap {
                map,
                scale,
                to_world: e.transform("to_world")?,
            })
        }
        "area" => return Err(e.error("an area emitter goes inside the <shape> that emits")),
        other => {
            return Err(e.error(format!(
                "unknown emitter type \"{other}\"; expected point, spot, directional, constant, envmap, or area inside a shape"
            )))
        }
    })
}

/// The area emitter nested in `shape` (its index `index` in the scene).
pub(super) fn area(e: &Element, shape: &Shape, index: usize) -> Result<Emitter> {
    no_children(e)?;
    if e.plugin != "area" {
        return Err(e.error(format!(
            "a shape can only carry an \"area\" emitter, not \"{}\"",
            e.plugin
        )));
    }
    e.check_known(&["radiance"])?;
    ShapeSampler::new(shape).map_err(|m| e.error(m))?;
    Ok(Emitter::Area(Area {
        shape: index,
        radiance: colour(e, "radiance")?,
    }))
}

/// Emitters take parameters only.
fn no_children(e: &Element) -> Result<()> {
    match e.children.first() {
        Some(c) => Err(c.error("is not allowed inside an emitter")),
        None => Ok(()),
    }
}

/// The largest emitted colour component (and envmap scale) accepted. Far
/// beyond any scene's light, it keeps radiance times BRDF and 1/pdf finite
/// in the float32 image: 10³⁹ wrote an image whose mean was inf.
pub const MAX_EMISSION: f64 = 1e20;

/// An rgb, spectrum or float emitter colour (default 1) with components in
/// [0, [`MAX_EMISSION`]].
fn colour(e: &Element, name: &str) -> Result<DVec3> {
    let c = e.rgb(name)?.unwrap_or(DVec3::ONE);
    if !(c.is_finite() && c.min_element() >= 0.0 && c.max_element() <= MAX_EMISSION) {
        return Err(e.error_for(
            name,
            format!("{name} = {c} is not a colour with components from 0 to {MAX_EMISSION:e}"),
        ));
    }
    Ok(c)
}
