//! The files a scene of `scenes/` needs beside it: its generated meshes
//! (PLY) and the studio environment (EXR), written into one folder.
//!
//! Touches only the files it writes there, each atomically.

use std::path::{Path, PathBuf};

use super::cutlery::Piece;
use super::{laptop, tumbler};
use crate::emitter::studio::studio;
use crate::error::{Error, Result};
use crate::mesh::ply_write::write_ply;
use crate::shape::TriangleMesh;

/// The scenes whose geometry the project generates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SceneAssets {
    /// A fork, a spoon and a knife: `fork.ply`, `spoon.ply`, `knife.ply`.
    Cutlery,
    /// A laptop: `laptop_base.ply`, `laptop_lid.ply`.
    Laptop,
    /// A tumbler: `tumbler.ply`.
    Tumbler,
}

/// The studio environment's file name, shared by every scene.
pub const STUDIO: &str = "studio.exr";
/// The studio environment's width in texels (height half of it).
pub const STUDIO_WIDTH: usize = 1024;

impl SceneAssets {
    /// Every scene.
    pub const ALL: [SceneAssets; 3] = [
        SceneAssets::Cutlery,
        SceneAssets::Laptop,
        SceneAssets::Tumbler,
    ];

    /// Its name (the scene file is `scenes/NAME.xml`).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            SceneAssets::Cutlery => "cutlery",
            SceneAssets::Laptop => "laptop",
            SceneAssets::Tumbler => "tumbler",
        }
    }

    /// The meshes, by file name.
    ///
    /// # Errors
    /// Only if a generator refuses its own fixed parameters.
    pub fn meshes(self) -> Result<Vec<(&'static str, TriangleMesh)>> {
        Ok(match self {
            SceneAssets::Cutlery => Piece::ALL
                .iter()
                .map(|&p| {
                    let name = match p {
                        Piece::Fork => "fork.ply",
                        Piece::Spoon => "spoon.ply",
                        Piece::Knife => "knife.ply",
                    };
                    p.mesh().map(|m| (name, m))
                })
                .collect::<Result<_>>()?,
            SceneAssets::Laptop => vec![
                ("laptop_base.ply", laptop::base()?),
                ("laptop_lid.ply", laptop::lid()?),
            ],
            SceneAssets::Tumbler => vec![("tumbler.ply", tumbler::mesh())],
        })
    }

    /// Writes the meshes and the studio environment into `dir` (made if
    /// missing) and returns the paths written. Each file is written to a
    /// temporary name and renamed, so a file there is always complete.
    ///
    /// # Errors
    /// [`Error::Io`] when `dir` cannot be made; a file that cannot be
    /// written.
    pub fn write(self, dir: &Path) -> Result<Vec<PathBuf>> {
        std::fs::create_dir_all(dir).map_err(|source| Error::Io {
            path: dir.to_owned(),
            source,
        })?;
        let mut written = Vec::new();
        for (name, mesh) in self.meshes()? {
            let path = dir.join(name);
            write_ply(&path, &mesh)?;
            written.push(path);
        }
        let env = dir.join(STUDIO);
        if !written.contains(&env) {
            studio(STUDIO_WIDTH).write_exr(&env)?;
            written.push(env);
        }
        Ok(written)
    }
}

impl std::str::FromStr for SceneAssets {
    type Err = String;

    fn from_str(s: &str) -> std::result::Result<Self, String> {
        Self::ALL
            .into_iter()
            .find(|a| a.name() == s)
            .ok_or_else(|| format!("unknown scene '{s}'; expected cutlery, laptop or tumbler"))
    }
}
