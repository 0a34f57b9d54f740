//! A frame rendered in parts, on as many machines as there are parts: tile
//! I of N, the EXR header that says where a part belongs and what made it,
//! and the assembly of the parts into the frame.
//!
//! Every pixel depends only on the scene, the settings and its coordinates
//! (the samplers are keyed by pixel), so parts rendered anywhere assemble
//! into exactly the frame one process renders. A part's header holds
//!
//! | attribute           | value |
//! |---------------------|-------|
//! | `waveglint.frame`   | `W,H`: the frame's size in pixels |
//! | `waveglint.crop`    | `X,Y,W,H`: the part's place in it |
//! | `waveglint.tile`    | `I/N`: tile I of N (`-` for a crop given by hand) |
//! | `waveglint.key`     | the MD5 of the scene (its elements, values and the files they name) and the render settings |
//!
//! [`assemble`] refuses parts that do not cover the frame exactly once or
//! that come from different scenes or settings.

use std::path::{Path, PathBuf};

use md5::{Digest, Md5};

use crate::error::{Error, Result};
use crate::film::{Crop, Image};
use crate::integrator::RenderSettings;
use crate::scene::xml::{Element, Value};
use crate::scene::Scene;

/// Where a part belongs and what made it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Part {
    /// The frame's width and height in pixels.
    pub frame: [u32; 2],
    pub crop: Crop,
    /// Tile I of N, or `None` for a crop given by hand.
    pub tile: Option<[u32; 2]>,
    /// [`render_key`] of the scene and settings.
    pub key: String,
}

/// Tile `tile` (0-based) of `tiles`: the frame cut into `tiles` bands of
/// whole rows, as equal as the height allows (band I is rows ⌊I·H/N⌋ to
/// ⌊(I+1)·H/N⌋).
pub fn tile_crop(frame: [u32; 2], tiles: u32, tile: u32) -> Result<Crop> {
    let [width, height] = frame;
    if tiles == 0 || tiles > height {
        return Err(Error::Invalid(format!(
            "{tiles} tiles: a {width}×{height} frame is cut into 1 to {height} bands of rows"
        )));
    }
    if tile >= tiles {
        return Err(Error::Invalid(format!(
            "tile {tile} of {tiles}: tiles are numbered 0 to {}",
            tiles - 1
        )));
    }
    let row = |i: u32| (u64::from(i) * u64::from(height) / u64::from(tiles)) as u32;
    Ok(Crop {
        x: 0,
        y: row(tile),
        width,
        height: row(tile + 1) - row(tile),
    })
}

/// The MD5, as hex, of what decides a scene's pixels: its element tree
/// (tags, plugins, ids, names, property names and values, not the files'
/// paths or lines, so that a copy of the scene elsewhere has the same key)
/// and the bytes of every file a `filename` names.
pub fn scene_key(root: &Element) -> Result<String> {
    let mut h = Md5::new();
    hash_element(root, &mut h)?;
    Ok(hex(&h.finalize()))
}

fn hash_element(e: &Element, h: &mut Md5) -> Result<()> {
    let field = |h: &mut Md5, s: &str| {
        h.update((s.len() as u64).to_le_bytes());
        h.update(s.as_bytes());
    };
    field(h, &e.tag);
    field(h, &e.plugin);
    field(h, e.id.as_deref().unwrap_or(""));
    field(h, e.name.as_deref().unwrap_or(""));
    for p in &e.properties {
        field(h, &p.name);
        field(h, &format!("{:?}", p.value));
        if p.name == "filename" {
            if let (Value::String(_), Some(path)) = (&p.value, e.path("filename")?) {
                // A file that cannot be read fails the load itself, with its message.
                if let Ok(bytes) = std::fs::read(&path) {
                    h.update(Md5::digest(&bytes));
                }
            }
        }
    }
    h.update((e.children.len() as u64).to_le_bytes());
    for c in &e.children {
        hash_element(c, h)?;
    }
    Ok(())
}

/// The key of a part: the MD5 of the scene's key and the settings.
#[must_use]
pub fn render_key(scene: &Scene, settings: &RenderSettings) -> String {
    let mut h = Md5::new();
    h.update(scene.key.as_bytes());
    h.update(format!("{settings:?}").as_bytes());
    hex(&h.finalize())
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

impl Part {
    /// The header attributes of this part.
    #[must_use]
    pub fn attributes(&self) -> Vec<(&'static str, String)> {
        let c = self.crop;
        vec![
            (
                "waveglint.frame",
                format!("{},{}", self.frame[0], self.frame[1]),
            ),
            (
                "waveglint.crop",
                format!("{},{},{},{}", c.x, c.y, c.width, c.height),
            ),
            (
                "waveglint.tile",
                self.tile.map_or("-".into(), |[i, n]| format!("{i}/{n}")),
            ),
            ("waveglint.key", self.key.clone()),
        ]
    }

    /// The part described by header attributes (those of
    /// [`Part::attributes`]); an error naming `file` when one is missing or
    /// malformed.
    pub fn from_attributes(file: &Path, get: impl Fn(&str) -> Option<String>) -> Result<Self> {
        let bad = |what: &str| {
            Error::Invalid(format!(
                "{}: not a waveglint part (its header has no valid {what}; render parts with --tiles and --tile, or --crop)",
                file.display()
            ))
        };
        let numbers = |name: &str, n: usize| -> Result<Vec<u32>> {
            let text = get(name).ok_or_else(|| bad(name))?;
            let v: Vec<u32> = text
                .split(',')
                .map(|t| t.trim().parse())
                .collect::<std::result::Result<_, _>>()
                .map_err(|_| bad(name))?;
            if v.len() == n {
                Ok(v)
            } else {
                Err(bad(name))
            }
        };
        let frame = numbers("waveglint.frame", 2)?;
        let crop = numbers("waveglint.crop", 4)?;
        let tile = match get("waveglint.tile")
            .ok_or_else(|| bad("waveglint.tile"))?
            .as_str()
        {
            "-" => None,
            t => {
                let (i, n) = t.split_once('/').ok_or_else(|| bad("waveglint.tile"))?;
                Some([
                    i.parse().map_err(|_| bad("waveglint.tile"))?,
                    n.parse().map_err(|_| bad("waveglint.tile"))?,
                ])
            }
        };
        Ok(Part {
            frame: [frame[0], frame[1]],
            crop: Crop {
                x: crop[0],
                y: crop[1],
                width: crop[2],
                height: crop[3],
            },
            tile,
            key: get("waveglint.key").ok_or_else(|| bad("waveglint.key"))?,
        })
    }
}

/// Writes `image`, rendered for `part`, as a part file (its header holds
/// [`Part::attributes`]), atomically.
pub fn write_part(path: &Path, image: &Image, part: &Part) -> Result<()> {
    image.write_exr_with(path, &part.attributes())
}

/// Reads a part file written by [`write_part`].
pub fn read_part(path: &Path) -> Result<(Part, Image)> {
    let (image, attributes) = Image::read_exr(path)?;
    let part = Part::from_attributes(path, |name| {
        attributes
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.clone())
    })?;
    if image.width != part.crop.width || image.height != part.crop.height {
        return Err(Error::Invalid(format!(
            "{}: its {}×{} pixels are not its header's {}×{} crop",
            path.display(),
            image.width,
            image.height,
            part.crop.width,
            part.crop.height
        )));
    }
    Ok((part, image))
}

/// The frame the `parts` cover, each given with the file (or task) it came
/// from for messages. They must share one key and frame size, and cover the
/// frame exactly once: a part from another scene or settings, a pixel
/// covered twice and a pixel not covered are errors, and nothing is made.
pub fn assemble(parts: &[(PathBuf, Part, Image)]) -> Result<Image> {
    let Some((first_file, first, first_image)) = parts.first() else {
        return Err(Error::Invalid("no parts to assemble".into()));
    };
    for (file, p, _) in parts {
        if p.key != first.key {
            return Err(Error::Invalid(format!(
                "{} and {} come from different scenes or render settings (keys {} and {})",
                first_file.display(),
                file.display(),
                first.key,
                p.key
            )));
        }
        if p.frame != first.frame {
            return Err(Error::Invalid(format!(
                "{} is a part of a {}×{} frame, {} of a {}×{} one",
                first_file.display(),
                first.frame[0],
                first.frame[1],
                file.display(),
                p.frame[0],
                p.frame[1]
            )));
        }
    }
    let [width, height] = first.frame;
    // Which part covers each pixel, to name both of an overlap.
    let mut owner: Vec<Option<usize>> = vec![None; width as usize * height as usize];
    for (k, (file, p, _)) in parts.iter().enumerate() {
        let c = p.crop;
        if u64::from(c.x) + u64::from(c.width) > u64::from(width)
            || u64::from(c.y) + u64::from(c.height) > u64::from(height)
        {
            return Err(Error::Invalid(format!(
                "{}: its crop {},{},{},{} reaches past the {width}×{height} frame",
                file.display(),
                c.x,
                c.y,
                c.width,
                c.height
            )));
        }
        for y in c.y..c.y + c.height {
            for x in c.x..c.x + c.width {
                let o = &mut owner[(y * width + x) as usize];
                if let Some(j) = *o {
                    return Err(Error::Invalid(format!(
                        "{} and {} both cover pixel ({x}, {y}): a part is given twice or the parts overlap",
                        parts[j].0.display(),
                        file.display()
                    )));
                }
                *o = Some(k);
            }
        }
    }
    if let Some(i) = owner.iter().position(Option::is_none) {
        let (x, y) = (i as u32 % width, i as u32 / width);
        let missing = missing_rows(&owner, width);
        return Err(Error::Invalid(format!(
            "the parts do not cover the {width}×{height} frame: pixel ({x}, {y}) has none{missing}{}",
            missing_tiles(parts)
        )));
    }
    let names: Vec<&str> = first_image.layers.iter().map(|l| l.name.as_str()).collect();
    let mut frame = Image::black(width, height, &names);
    for (file, p, image) in parts {
        frame
            .paste(image, p.crop)
            .map_err(|e| Error::Invalid(format!("{}: {e}", file.display())))?;
    }
    Ok(frame)
}

/// Where all parts are tiles of one frame cut into the same N bands and
/// share a key: " (tiles … of N are missing)" for the tiles none of them is.
fn missing_tiles(parts: &[(PathBuf, Part, Image)]) -> String {
    let first = &parts[0].1;
    let Some([_, n]) = first.tile else {
        return String::new();
    };
    let alike = parts.iter().all(|(_, p, _)| {
        p.key == first.key && p.frame == first.frame && p.tile.is_some_and(|[_, m]| m == n)
    });
    if !alike {
        return String::new();
    }
    let missing: Vec<String> = (0..n)
        .filter(|i| !parts.iter().any(|(_, p, _)| p.tile == Some([*i, n])))
        .map(|i| i.to_string())
        .collect();
    match missing.len() {
        0 => String::new(),
        1 => format!("; tile {} of {n} is missing", missing[0]),
        _ => format!("; tiles {} of {n} are missing", missing.join(", ")),
    }
}

/// `Ok` if a frame can be written to `out` (named `.exr`) and its PNG to
/// `png` (named `.png`): the check [`write_assembled`] makes first, for
/// callers to make before rendering (an EXR named `.txt` was written as one).
pub fn check_outputs(out: &Path, png: Option<&Path>) -> Result<()> {
    for (path, ext) in [(Some(out), "exr"), (png, "png")] {
        let Some(path) = path else { continue };
        if !waveglint::atomic::ends_in(path, &[ext]) {
            return Err(Error::Invalid(format!(
                "{}: expected a file name ending in .{ext}",
                path.display()
            )));
        }
        waveglint::atomic::check_writable(path)?;
    }
    Ok(())
}

/// Writes the assembled `frame` of `parts` to `out` with the header of a
/// whole-frame part (the parts' key, tile `-`) and `waveglint.assembled`
/// = "N parts", and its PNG to `png`: both or neither (the EXR is removed
/// when the PNG fails), each atomically.
pub fn write_assembled(
    out: &Path,
    png: Option<&Path>,
    exposure: f64,
    frame: &Image,
    parts: &[(PathBuf, Part, Image)],
) -> Result<()> {
    check_outputs(out, png)?;
    let first = &parts
        .first()
        .ok_or_else(|| Error::Invalid("no parts to assemble".into()))?
        .1;
    let whole = Part {
        frame: first.frame,
        crop: Crop {
            x: 0,
            y: 0,
            width: frame.width,
            height: frame.height,
        },
        tile: None,
        key: first.key.clone(),
    };
    let mut attributes = whole.attributes();
    attributes.push(("waveglint.assembled", format!("{} parts", parts.len())));
    frame.write_exr_with(out, &attributes)?;
    if let Some(png) = png {
        if let Err(e) = frame.write_png(png, exposure) {
            let _ = std::fs::remove_file(out);
            return Err(e);
        }
    }
    Ok(())
}

/// " (rows a–b missing)" for the first run of rows no part touches, if any.
fn missing_rows(owner: &[Option<usize>], width: u32) -> String {
    let empty = |y: usize| {
        owner[y * width as usize..(y + 1) * width as usize]
            .iter()
            .all(Option::is_none)
    };
    let rows = owner.len() / width as usize;
    match (0..rows).find(|&y| empty(y)) {
        Some(a) => {
            let b = (a..rows).take_while(|&y| empty(y)).last().unwrap_or(a);
            format!(" (rows {a} to {b} are missing)")
        }
        None => String::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tiles_cut_the_frame_into_bands_that_cover_it_once() {
        for (h, n) in [(18, 1), (18, 4), (7, 7), (1080, 13)] {
            let crops: Vec<Crop> = (0..n).map(|i| tile_crop([32, h], n, i).unwrap()).collect();
            assert_eq!(crops[0].y, 0);
            for w in crops.windows(2) {
                assert_eq!(w[0].y + w[0].height, w[1].y);
            }
            let last = crops[n as usize - 1];
            assert_eq!(last.y + last.height, h);
            let (lo, hi) = crops.iter().fold((u32::MAX, 0), |(a, b), c| {
                (a.min(c.height), b.max(c.height))
            });
            assert!(hi - lo <= 1, "bands differ by at most a row");
        }
        assert!(tile_crop([32, 18], 0, 0).is_err());
        assert!(tile_crop([32, 18], 19, 0).is_err());
        assert!(tile_crop([32, 18], 4, 4)
            .unwrap_err()
            .to_string()
            .contains("0 to 3"));
    }

    #[test]
    fn attributes_round_trip() {
        let part = Part {
            frame: [64, 36],
            crop: tile_crop([64, 36], 4, 2).unwrap(),
            tile: Some([2, 4]),
            key: "abc".into(),
        };
        let attrs = part.attributes();
        let back = Part::from_attributes(Path::new("p.exr"), |n| {
            attrs.iter().find(|(k, _)| *k == n).map(|(_, v)| v.clone())
        })
        .unwrap();
        assert_eq!(back, part);
        let err = Part::from_attributes(Path::new("p.exr"), |_| None).unwrap_err();
        assert!(err.to_string().contains("not a waveglint part"));
    }
}
