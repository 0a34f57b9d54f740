//! The generators by name, with their parameters as (name, value) pairs: the
//! one table of names that scene files (`<string name="heightfield">` and
//! `<heightfield type=…>`), the Python package's `Heightfield.generate` and
//! its Mitsuba plugin share.
//!
//! | kind      | parameters (defaults: [`Isotropic`], [`Brushed`], [`Scratched`]) |
//! |-----------|------------------------------------------------------------------|
//! | isotropic | rms_height, correlation                                           |
//! | brushed   | rms_height, length_along, length_across, direction (degrees), noise_rms, noise_correlation |
//! | scratched | count (default 200 per 1024² µm² of tile), depth, width, length, noise_rms, noise_correlation |
//! | flat      | —                                                                 |

use super::{Brushed, Heightfield, Isotropic, Scratched, Tile};
use crate::error::{Error, Result};

/// The generators' names.
pub const GENERATORS: [&str; 4] = ["isotropic", "brushed", "scratched", "flat"];

/// The parameters of the generator `kind`, besides the tile's size, texel
/// and seed; an error naming the kinds for an unknown one.
pub fn generator_parameters(kind: &str) -> Result<&'static [&'static str]> {
    Ok(match kind {
        "isotropic" => &["rms_height", "correlation"],
        "brushed" => &[
            "rms_height",
            "length_along",
            "length_across",
            "direction",
            "noise_rms",
            "noise_correlation",
        ],
        "scratched" => &[
            "count",
            "depth",
            "width",
            "length",
            "noise_rms",
            "noise_correlation",
        ],
        "flat" => &[],
        other => {
            return Err(Error::invalid(format!(
                "unknown heightfield type \"{other}\"; expected {}",
                GENERATORS.join(", ")
            )))
        }
    })
}

/// The `tile` of the generator `kind` with `params` (each name at most once;
/// a missing one takes its default). Unknown names, and a `count` that is
/// not a whole number ≥ 0, are errors.
pub fn generate_named(kind: &str, tile: Tile, params: &[(&str, f64)]) -> Result<Heightfield> {
    let known = generator_parameters(kind)?;
    for (i, (name, _)) in params.iter().enumerate() {
        if !known.contains(name) {
            return Err(Error::invalid(format!(
                "unknown parameter \"{name}\" for a {kind} heightfield; expected {}",
                if known.is_empty() {
                    "none".to_string()
                } else {
                    known.join(", ")
                }
            )));
        }
        if params[..i].iter().any(|(n, _)| n == name) {
            return Err(Error::invalid(format!(
                "parameter \"{name}\" is given twice"
            )));
        }
    }
    let get = |name: &str, default: f64| {
        params
            .iter()
            .find(|(n, _)| *n == name)
            .map_or(default, |&(_, v)| v)
    };
    match kind {
        "isotropic" => {
            let d = Isotropic::default();
            Isotropic {
                rms_height: get("rms_height", d.rms_height),
                correlation: get("correlation", d.correlation),
            }
            .tile(tile)
        }
        "brushed" => {
            let d = Brushed::default();
            Brushed {
                rms_height: get("rms_height", d.rms_height),
                length_along: get("length_along", d.length_along),
                length_across: get("length_across", d.length_across),
                direction_deg: get("direction", d.direction_deg),
                noise_rms: get("noise_rms", d.noise_rms),
                noise_correlation: get("noise_correlation", d.noise_correlation),
            }
            .tile(tile)
        }
        "scratched" => {
            let d = Scratched::default();
            let count = get("count", Scratched::default_count(tile) as f64);
            if !(count >= 0.0 && count.fract() == 0.0 && count <= 1e7) {
                return Err(Error::invalid(format!(
                    "count = {count} is not a whole number of scratches from 0 to 10000000"
                )));
            }
            Scratched {
                count: count as usize,
                depth: get("depth", d.depth),
                width: get("width", d.width),
                length: get("length", d.length),
                noise_rms: get("noise_rms", d.noise_rms),
                noise_correlation: get("noise_correlation", d.noise_correlation),
            }
            .tile(tile)
        }
        _ => Heightfield::flat(tile.width, tile.height, tile.texel),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_reach_the_generators_fields() {
        let tile = Tile::square(32);
        let named =
            generate_named("brushed", tile, &[("rms_height", 0.3), ("direction", 0.0)]).unwrap();
        let direct = Brushed {
            rms_height: 0.3,
            direction_deg: 0.0,
            ..Brushed::default()
        }
        .tile(tile)
        .unwrap();
        assert_eq!(named, direct);
        let scratched =
            generate_named("scratched", tile, &[("count", 3.0), ("depth", 0.5)]).unwrap();
        let direct = Scratched {
            count: 3,
            depth: 0.5,
            ..Scratched::default()
        }
        .tile(tile)
        .unwrap();
        assert_eq!(scratched, direct);
    }

    #[test]
    fn unknown_names_and_bad_counts_are_errors() {
        let tile = Tile::square(16);
        let err = |kind, p: &[(&str, f64)]| generate_named(kind, tile, p).unwrap_err().to_string();
        assert!(err("bumpy", &[]).contains("unknown heightfield type \"bumpy\""));
        assert!(err("isotropic", &[("depth", 1.0)]).contains("unknown parameter \"depth\""));
        assert!(err("flat", &[("depth", 1.0)]).contains("expected none"));
        assert!(err("scratched", &[("count", 2.5)]).contains("count = 2.5"));
        assert!(err("isotropic", &[("correlation", 2.0), ("correlation", 3.0)]).contains("twice"));
        // A value the generator refuses keeps its own message.
        assert!(generate_named("isotropic", tile, &[("correlation", -1.0)]).is_err());
    }
}
