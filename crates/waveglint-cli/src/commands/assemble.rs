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
use waveglint_render::parts::{assemble, read_part, write_assembled};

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

pub fn run(a: AssembleArgs) -> Result<(), Failure> {
    let t0 = Instant::now();
    let parts = a
        .parts
        .iter()
        .map(|path| read_part(path).map(|(part, image)| (path.clone(), part, image)))
        .collect::<waveglint_render::Result<Vec<_>>>()?;
    let frame = assemble(&parts)?;
    write_assembled(&a.out, a.png.as_deref(), a.exposure, &frame, &parts)?;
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
