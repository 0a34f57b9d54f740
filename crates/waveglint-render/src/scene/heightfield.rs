//! The `<heightfield>` element: a microgeometry surface generated at load.
//!
//! | type        | parameter         | type    | default | meaning                                   |
//! |-------------|-------------------|---------|---------|-------------------------------------------|
//! | all         | size              | integer | 1024    | texels along each side (the tile is square) |
//! |             | texel             | float   | 1       | µm per texel                              |
//! |             | seed              | integer | 1       | random seed                               |
//! | isotropic   | rms_height        | float   | 0.25    | h in µm                                   |
//! |             | correlation       | float   | 10      | ℓ in µm                                   |
//! | brushed     | rms_height        | float   | 0.1     | groove height in µm                       |
//! |             | length_along      | float   | 200     | correlation along the grooves, µm         |
//! |             | length_across     | float   | 2       | correlation across, µm                    |
//! |             | direction         | float   | 90      | groove direction, degrees from x (90: along v) |
//! |             | noise_rms, noise_correlation | float | 0.01, 1 | isotropic noise added on top     |
//! | scratched   | count             | integer | 200 per 1024² µm² | scratches in the tile           |
//! |             | depth, width, length | float | 0.2, 1, 300 | µm                                  |
//! |             | noise_rms, noise_correlation | float | 0.01, 1 | isotropic noise added on top     |
//! | flat        | —                 |         |         | zero everywhere (a mirror)                |
//! | file        | filename          | string  | —       | EXR, 16-bit PNG, .npy, X3P or GSF heights |
//! |             | vertical_scale    | float   | 1       | µm per unit of a PNG's [0, 1] values      |
//!
//! A `wave` or `glint` BSDF may instead carry `filename` (and `texel`,
//! `vertical_scale`) itself.

use waveglint::heightfield::{Brushed, Isotropic, Scratched};
use waveglint::Heightfield;

use crate::error::Result;
use crate::scene::xml::Element;

/// Builds the heightfield that `e` (a `<heightfield>`) describes.
pub fn build(e: &Element) -> Result<Heightfield> {
    let common = ["size", "texel", "seed"];
    let known = |extra: &[&str]| -> Result<()> {
        let all: Vec<&str> = common.iter().chain(extra).copied().collect();
        e.check_known(&all)
    };
    let size = e.integer_or("size", 1024)?;
    if !(4..=16384).contains(&size) {
        return Err(e.error_for(
            "size",
            format!("size = {size} is not within 4 to 16384 texels"),
        ));
    }
    let n = size as usize;
    let texel = e.float_or("texel", 1.0)?;
    let seed = e.integer_or("seed", 1)? as u64;
    let wrap = |r: waveglint::Result<Heightfield>| r.map_err(|err| e.error(err));
    match e.plugin.as_str() {
        "isotropic" => {
            known(&["rms_height", "correlation"])?;
            let d = Isotropic::default();
            let g = Isotropic {
                rms_height: e.float_or("rms_height", d.rms_height)?,
                correlation: e.float_or("correlation", d.correlation)?,
            };
            wrap(g.generate(n, n, texel, seed))
        }
        "brushed" => {
            known(&[
                "rms_height",
                "length_along",
                "length_across",
                "direction",
                "noise_rms",
                "noise_correlation",
            ])?;
            let d = Brushed::default();
            let g = Brushed {
                rms_height: e.float_or("rms_height", d.rms_height)?,
                length_along: e.float_or("length_along", d.length_along)?,
                length_across: e.float_or("length_across", d.length_across)?,
                direction_deg: e.float_or("direction", d.direction_deg)?,
                noise_rms: e.float_or("noise_rms", d.noise_rms)?,
                noise_correlation: e.float_or("noise_correlation", d.noise_correlation)?,
            };
            wrap(g.generate(n, n, texel, seed))
        }
        "scratched" => {
            known(&[
                "count",
                "depth",
                "width",
                "length",
                "noise_rms",
                "noise_correlation",
            ])?;
            let d = Scratched::default();
            // The default keeps the library's density of 200 per 1024² µm².
            let area = (n as f64 * texel).powi(2);
            let default_count = (d.count as f64 * area / (1024.0 * 1024.0)).round() as i64;
            let count = e.integer_or("count", default_count.max(1))?;
            if count < 0 {
                return Err(e.error_for("count", format!("count = {count} is negative")));
            }
            let g = Scratched {
                count: count as usize,
                depth: e.float_or("depth", d.depth)?,
                width: e.float_or("width", d.width)?,
                length: e.float_or("length", d.length)?,
                noise_rms: e.float_or("noise_rms", d.noise_rms)?,
                noise_correlation: e.float_or("noise_correlation", d.noise_correlation)?,
            };
            wrap(g.generate(n, n, texel, seed))
        }
        "flat" => {
            known(&[])?;
            wrap(Heightfield::flat(n, n, texel))
        }
        "file" => {
            e.check_known(&["filename", "texel", "vertical_scale"])?;
            from_file(e)
        }
        other => Err(e.error(format!(
            "unknown heightfield type \"{other}\"; expected isotropic, brushed, scratched, flat or file"
        ))),
    }
}

/// Loads the heightfield file named by `e`'s `filename`, with its optional
/// `texel` and `vertical_scale`.
pub fn from_file(e: &Element) -> Result<Heightfield> {
    let path = e
        .path("filename")?
        .ok_or_else(|| e.error("needs a \"filename\""))?;
    let texel = e.float("texel")?;
    let vertical = e.float_or("vertical_scale", 1.0)?;
    Heightfield::load(&path, texel, vertical).map_err(|err| e.error(err))
}
