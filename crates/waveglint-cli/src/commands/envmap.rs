//! `waveglint envmap`: environment maps the project makes itself.

use std::path::PathBuf;

use clap::{Args, Subcommand};
use waveglint_render::emitter::studio::studio;

use crate::args::exr_path;

#[derive(Subcommand, Debug)]
pub enum EnvmapCommand {
    /// The grey studio environment (soft boxes, a ceiling gradient, a floor) as a latitude-longitude EXR, +y up as Mitsuba's envmap
    Studio(StudioArgs),
}

#[derive(Args, Debug)]
pub struct StudioArgs {
    /// The map to write (float RGB EXR, width × width/2)
    #[arg(long, short, value_name = "OUT.exr", value_parser = exr_path)]
    pub out: PathBuf,
    /// Width in texels (even; the height is half of it)
    #[arg(long, default_value_t = 1024, value_parser = width)]
    pub width: usize,
}

fn width(s: &str) -> Result<usize, String> {
    match s.trim().parse::<usize>() {
        Ok(w) if (4..=16384).contains(&w) && w % 2 == 0 => Ok(w),
        _ => Err(format!(
            "'{s}' is not a width; expected an even number from 4 to 16384"
        )),
    }
}

pub fn run(c: EnvmapCommand) -> waveglint_render::Result<()> {
    match c {
        EnvmapCommand::Studio(a) => {
            let map = studio(a.width);
            map.write_exr(&a.out)?;
            eprintln!(
                "{}×{} studio environment → {}",
                map.width,
                map.height,
                a.out.display()
            );
            Ok(())
        }
    }
}
