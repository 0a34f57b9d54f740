//! `waveglint assemble`: the parts of a frame rendered in tiles (`render
//! --tiles N --tile I`, `render --crop`, `animate --frame K --tiles N --tile
//! I`), perhaps on many machines, put together into the frame
//! (docs/distributed.md).
//!
//! Every part is read and checked before anything is written: parts from
//! different scenes or settings, of different frames, overlapping or given
//! twice, or leaving pixels uncovered are one error and no output.

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use waveglint_render::parts::{assemble, read_part, Part};
use waveglint_render::Crop;

use crate::args::{exr_path, png_path};
use crate::failure::Failure;

#[derive(Args, Debug)]
pub struct AssembleArgs {
    /// The parts: EXRs that `render` or `animate` wrote with --tiles/--tile or --crop, in any order
    #[arg(required = true, value_name = "PART.exr")]
    pub parts: Vec<PathBuf>,
    /// The frame to write: linear sRGB, float32 EXR (atomically)
    #[arg(long, short, value_name = "FRAME.exr", value_parser = exr_path)]
    pub out: PathBuf,
    /// Also write an sRGB PNG of the frame to look at
    #[arg(long, value_name = "FRAME.png", value_parser = png_path)]
    pub png: Option<PathBuf>,
    /// PNG exposure: linear values times this before sRGB encoding
    #[arg(long, default_value_t = 1.0, value_parser = crate::args::positive)]
    pub exposure: f64,
}

/// Where all parts are tiles of one frame cut into the same N bands and
/// share a key: " (tiles … of N are missing)" for the tiles none of them is.
fn missing_tiles(parts: &[(PathBuf, Part, waveglint_render::Image)]) -> String {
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

pub fn run(a: AssembleArgs) -> Result<(), Failure> {
    let t0 = Instant::now();
    let parts = a
        .parts
        .iter()
        .map(|path| read_part(path).map(|(part, image)| (path.clone(), part, image)))
        .collect::<waveglint_render::Result<Vec<_>>>()?;
    let frame =
        assemble(&parts).map_err(|e| Failure::Failed(format!("{e}{}", missing_tiles(&parts))))?;
    let first = &parts[0].1;
    // The whole frame's part header, as a whole-frame `render` writes it,
    // and how many parts it was made of.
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
    frame.write_exr_with(&a.out, &attributes)?;
    if let Some(png) = &a.png {
        if let Err(e) = frame.write_png(png, a.exposure) {
            // Both or neither: no frame without the PNG asked for.
            let _ = std::fs::remove_file(&a.out);
            return Err(e.into());
        }
    }
    eprintln!(
        "{} parts → {}×{} frame {}{} in {:.2} s",
        parts.len(),
        frame.width,
        frame.height,
        a.out.display(),
        a.png
            .as_ref()
            .map_or(String::new(), |p| format!(" and {}", p.display())),
        t0.elapsed().as_secs_f64()
    );
    Ok(())
}
