//! `waveglint scene generate`: the meshes and the studio environment that
//! scenes/cutlery.xml, laptop.xml and tumbler.xml open (made by the
//! render crate's `mesh::generate`; this file only parses and reports).

use std::path::PathBuf;

use clap::{Args, Subcommand};
use waveglint_render::mesh::generate::SceneAssets;

#[derive(Subcommand, Debug)]
pub enum SceneCommand {
    /// Write a scene's generated files (PLY meshes with uv, studio.exr) into a folder; the scenes look in scenes/assets by default
    Generate(GenerateArgs),
}

#[derive(Args, Debug)]
pub struct GenerateArgs {
    /// cutlery, laptop, tumbler or all
    #[arg(value_parser = which)]
    pub scene: Which,
    /// The folder to write into (made if missing)
    #[arg(long, short, value_name = "DIR", default_value = "scenes/assets", value_parser = crate::args::output_folder)]
    pub out: PathBuf,
}

/// One scene or all of them.
#[derive(Clone, Copy, Debug)]
pub enum Which {
    One(SceneAssets),
    All,
}

fn which(s: &str) -> Result<Which, String> {
    if s == "all" {
        Ok(Which::All)
    } else {
        s.parse()
            .map(Which::One)
            .map_err(|e: String| format!("{e} or all"))
    }
}

pub fn run(c: SceneCommand) -> waveglint_render::Result<()> {
    match c {
        SceneCommand::Generate(a) => {
            let scenes = match a.scene {
                Which::One(s) => vec![s],
                Which::All => SceneAssets::ALL.to_vec(),
            };
            for s in scenes {
                let files = s.write(&a.out)?;
                let names: Vec<String> = files
                    .iter()
                    .filter_map(|p| p.file_name().map(|n| n.to_string_lossy().into_owned()))
                    .collect();
                eprintln!("{} → {}: {}", s.name(), a.out.display(), names.join(", "));
            }
            Ok(())
        }
    }
}
