//! The surface of a `wave` or `glint` BSDF: a heightfield generated at load
//! or read from a file, given in one of three ways.
//!
//! - The **flat form**, the one Mitsuba 3 (with waveglint's `wave` plugin)
//!   reads too: `<string name="heightfield" value="brushed"/>` on the BSDF,
//!   the generator's parameters beside it, directly on the BSDF, with the
//!   names of the table below (`heightfield` takes the generators, not
//!   `file`).
//! - A `filename` on the BSDF (with its optional `texel` and
//!   `vertical_scale`).
//! - A nested `<heightfield type="…">` element (waveglint's own; Mitsuba's
//!   parser refuses the unknown tag), with the same parameters, or `type`
//!   `file` and a `filename`.
//!
//! A BSDF takes exactly one of them.
//!
//! | type        | parameter         | type    | default | meaning                                   |
//! |-------------|-------------------|---------|---------|-------------------------------------------|
//! | all         | size              | integer | 1024    | texels along each side (the tile is square), 4 to 8192 (flat: 16384) |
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
//! | file (nested only) | filename   | string  | —       | EXR, 8/16-bit PNG, .npy, X3P or GSF heights |
//! |             | vertical_scale    | float   | 1       | µm per unit of a PNG's sample values      |
//!
//! The generators and their parameters are the library's one table
//! ([`waveglint::heightfield::generator_parameters`]). The float
//! parameters take an `<integer>` too; `size`, `seed` and `count` must be
//! `<integer>`s.
//!
//! ```xml
//! <bsdf type="wave">
//!     <string name="heightfield" value="brushed"/>
//!     <integer name="size" value="1024"/>
//!     <float name="rms_height" value="0.1"/>
//!     <float name="direction" value="0"/>
//!     <integer name="seed" value="2"/>
//!     <float name="uv_scale" value="50000"/>
//! </bsdf>
//! ```
//!
//! BSDFs whose flat forms give the same generator and parameters share one
//! generated surface, whatever their other parameters (model, coherence…);
//! a nested `<heightfield>` is shared by the BSDFs that refer to it.

use std::sync::Arc;

use waveglint::heightfield::{generate_named, generator_parameters, Tile, GENERATORS, MAX_SIDE};
use waveglint::Heightfield;

use crate::error::Result;
use crate::scene::xml::Element;

/// The tile's parameters, those of every generator.
const TILE: [&str; 3] = ["size", "texel", "seed"];

/// The parameters of a heightfield file given on the BSDF.
const FILE: [&str; 3] = ["filename", "texel", "vertical_scale"];

/// Builds the heightfield that `e` (a `<heightfield>`) describes.
pub fn build(e: &Element) -> Result<Heightfield> {
    if e.plugin == "file" {
        e.check_known(&FILE)?;
        return from_file(e);
    }
    let Ok(params) = generator_parameters(&e.plugin) else {
        return Err(e.error(format!(
            "unknown heightfield type \"{}\"; expected {} or file",
            e.plugin,
            GENERATORS.join(", ")
        )));
    };
    e.check_known(&[&TILE[..], params].concat())?;
    Generator::read(e, &e.plugin)?.generate(e)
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

/// A generated heightfield as a scene gives it: all that decides its
/// heights.
#[derive(Clone, Debug, PartialEq)]
pub struct Generator {
    /// One of [`GENERATORS`].
    pub kind: &'static str,
    pub tile: Tile,
    /// The parameters given, in the order of the generator's table (the
    /// missing ones take their defaults).
    pub params: Vec<(&'static str, f64)>,
}

/// What identifies a [`Generator`] for sharing its surface: its kind, tile
/// and parameters, the numbers by their bits.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct GeneratorKey {
    kind: &'static str,
    size: usize,
    texel: u64,
    seed: u64,
    params: Vec<(&'static str, u64)>,
}

impl Generator {
    /// The generator `kind` with the tile and the parameters of `e` (a
    /// `<heightfield>`, or a BSDF in the flat form), whose names are already
    /// checked; `size`, `seed` and `count` are read as integers.
    pub fn read(e: &Element, kind: &str) -> Result<Self> {
        let names = generator_parameters(kind).map_err(|err| e.error(err))?;
        let kind = GENERATORS
            .into_iter()
            .find(|&k| k == kind)
            .ok_or_else(|| e.error(format!("unknown heightfield type \"{kind}\"")))?;
        let size = e.integer_or("size", 1024)?;
        // A flat tile is only zeros; the generators stop at their own limit.
        let max = if kind == "flat" {
            16384
        } else {
            MAX_SIDE as i64
        };
        if !(4..=max).contains(&size) {
            return Err(e.error_for(
                "size",
                format!("size = {size} is not within 4 to {max} texels for a {kind} heightfield"),
            ));
        }
        let mut tile = Tile::square(size as usize);
        tile.texel = e.float_or("texel", 1.0)?;
        tile.seed = e.integer_or("seed", 1)? as u64;
        let mut params = Vec::new();
        for &name in names {
            if e.property(name).is_none() {
                continue;
            }
            let value = if name == "count" {
                let count = e.integer_or(name, 0)?;
                if count < 0 {
                    return Err(e.error_for(name, format!("count = {count} is negative")));
                }
                count as f64
            } else {
                e.float_or(name, 0.0)?
            };
            params.push((name, value));
        }
        Ok(Generator { kind, tile, params })
    }

    /// The heightfield; an error names `e`, the element it was read from.
    pub fn generate(&self, e: &Element) -> Result<Heightfield> {
        generate_named(self.kind, self.tile, &self.params).map_err(|err| e.error(err))
    }

    /// Equal for generators that make the same heights.
    pub fn key(&self) -> GeneratorKey {
        GeneratorKey {
            kind: self.kind,
            size: self.tile.width,
            texel: self.tile.texel.to_bits(),
            seed: self.tile.seed,
            params: self.params.iter().map(|&(n, v)| (n, v.to_bits())).collect(),
        }
    }
}

/// Where a `wave` or `glint` BSDF takes its surface from.
#[derive(Clone, Copy, Debug)]
pub enum Source<'a> {
    /// A nested `<heightfield>`.
    Nested(&'a Arc<Element>),
    /// The BSDF's `filename`.
    File,
    /// The flat form: the BSDF's `heightfield`, one of [`GENERATORS`].
    Generated(&'a str),
}

impl<'a> Source<'a> {
    /// The one source of `e`'s surface. None, or two, is an error naming
    /// them; so is a parameter of the surface on the BSDF that its source
    /// does not take (a generator's beside a `filename`, any beside a nested
    /// `<heightfield>`).
    pub fn of(e: &'a Element) -> Result<Self> {
        let mut given: Vec<(Source<'a>, &str)> = Vec::new();
        if let Some(kind) = e.string("heightfield")? {
            given.push((Source::Generated(kind), "a \"heightfield\""));
        }
        if e.property("filename").is_some() {
            given.push((Source::File, "a \"filename\""));
        }
        for h in e.children_tagged("heightfield") {
            given.push((Source::Nested(h), "a nested <heightfield>"));
        }
        let source = match given[..] {
            [(source, _)] => source,
            [] => {
                return Err(e.error(
                    "needs a heightfield: a \"heightfield\" generator, a \"filename\" or a nested <heightfield>",
                ))
            }
            [(_, a), (_, b), ..] => {
                // Only nested heightfields can come twice.
                let both = if a == b {
                    "two nested <heightfield>s".to_string()
                } else {
                    format!("both {a} and {b}")
                };
                return Err(e.error(format!(
                    "takes one heightfield (a \"heightfield\" generator, a \"filename\" or a nested <heightfield>), not {both}"
                )));
            }
        };
        // The names any generator takes, besides texel.
        let generated = |name: &str| {
            name == "size"
                || name == "seed"
                || GENERATORS
                    .into_iter()
                    .any(|k| generator_parameters(k).is_ok_and(|names| names.contains(&name)))
        };
        match source {
            Source::Generated(kind) => {
                if let Err(err) = generator_parameters(kind) {
                    return Err(e.error_for(
                        "heightfield",
                        format!("{err} (a file is given by \"filename\")"),
                    ));
                }
            }
            Source::File => {
                if let Some(p) = e.properties.iter().find(|p| generated(&p.name)) {
                    return Err(e.error_for(
                        &p.name,
                        format!(
                            "\"{}\" is a parameter of a generated heightfield, which needs a \"heightfield\" ({}); a \"filename\" takes texel and vertical_scale",
                            p.name,
                            GENERATORS.join(", ")
                        ),
                    ));
                }
            }
            Source::Nested(_) => {
                if let Some(p) = e
                    .properties
                    .iter()
                    .find(|p| FILE[1..].contains(&p.name.as_str()) || generated(&p.name))
                {
                    return Err(e.error_for(
                        &p.name,
                        format!(
                            "\"{}\" applies to a \"filename\" or a \"heightfield\" on the bsdf; give it in the nested <heightfield>",
                            p.name
                        ),
                    ));
                }
            }
        }
        Ok(source)
    }

    /// The BSDF's own parameters that this source takes.
    pub fn parameters(&self) -> Vec<&'static str> {
        match self {
            Source::Nested(_) => Vec::new(),
            Source::File => FILE.to_vec(),
            Source::Generated(kind) => {
                let names = generator_parameters(kind).unwrap_or(&[]);
                [&["heightfield"][..], &TILE[..], names].concat()
            }
        }
    }
}
