//! The `<integrator>` element: `direct` and `path` with Mitsuba 3's
//! parameters and defaults (the tables of [`crate::integrator`]'s modules).

use crate::error::Result;
use crate::integrator::{Direct, Integrator, Path};
use crate::sampler::MAX_SAMPLE_COUNT;
use crate::scene::xml::Element;

pub(super) fn build(e: &Element) -> Result<Integrator> {
    if let Some(c) = e.children.first() {
        return Err(c.error("is not allowed inside an integrator"));
    }
    let count = |name: &str, default: i64| -> Result<u32> {
        let v = e.integer_or(name, default)?;
        u32::try_from(v)
            .ok()
            .filter(|&v| v <= MAX_SAMPLE_COUNT)
            .ok_or_else(|| {
                e.error_for(
                    name,
                    format!("{name} = {v} is not within 0 to {MAX_SAMPLE_COUNT}"),
                )
            })
    };
    Ok(match e.plugin.as_str() {
        "direct" => {
            e.check_known(&[
                "shading_samples",
                "emitter_samples",
                "bsdf_samples",
                "hide_emitters",
            ])?;
            let shading = i64::from(count("shading_samples", 1)?);
            let d = Direct {
                emitter_samples: count("emitter_samples", shading)?,
                bsdf_samples: count("bsdf_samples", shading)?,
                hide_emitters: e.boolean_or("hide_emitters", false)?,
            };
            if d.emitter_samples + d.bsdf_samples == 0 {
                return Err(e.error("needs emitter_samples or bsdf_samples above 0"));
            }
            Integrator::Direct(d)
        }
        "path" => {
            e.check_known(&["max_depth", "rr_depth", "hide_emitters"])?;
            let max_depth = e.integer_or("max_depth", -1)?;
            if max_depth < -1 {
                return Err(e.error(format!(
                    "max_depth = {max_depth}; expected −1 (unbounded) or a depth ≥ 0"
                )));
            }
            let rr_depth = e.integer_or("rr_depth", 5)?;
            let rr_depth = u32::try_from(rr_depth)
                .ok()
                .filter(|&r| r > 0)
                .ok_or_else(|| {
                    e.error_for(
                        "rr_depth",
                        format!("rr_depth = {rr_depth} is not a depth above 0"),
                    )
                })?;
            Integrator::Path(Path {
                max_depth,
                rr_depth,
                hide_emitters: e.boolean_or("hide_emitters", false)?,
            })
        }
        other => {
            return Err(e.error(format!(
                "unknown integrator \"{other}\"; expected direct or path"
            )))
        }
    })
}
