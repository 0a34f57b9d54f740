//! The paper's Cutlery, Laptop and Tumbler scenes of `scenes/` (§6.2,
//! Figs. 1, 2, 13), embedded so that `demo` needs no files beside the
//! binary; their meshes and studio.exr are generated next to them.

use std::path::{Path, PathBuf};

use waveglint_render::mesh::generate::SceneAssets;

/// The scenes, with what the paper's figure shows and what to look for.
pub const SCENES: [(SceneAssets, &str, &str); 3] = [
    (
        SceneAssets::Cutlery,
        include_str!("../../../scenes/cutlery.xml"),
        "Cutlery (paper Fig. 1): silver with strong scratches under one point light and a grey environment, so that every colour comes from diffraction. Look for coloured scratches along arcs about the highlights; geometric optics gives harsher glints.",
    ),
    (
        SceneAssets::Laptop,
        include_str!("../../../scenes/laptop.xml"),
        "Laptop (paper Fig. 2): roughened aluminium (an isotropic Gaussian heightfield) under one point light and the environment. Look for coloured glints in the highlight on the deck; geometric optics gives much noisier glints.",
    ),
    (
        SceneAssets::Tumbler,
        include_str!("../../../scenes/tumbler.xml"),
        "Tumbler (paper Fig. 13): iron brushed around the body under two point lights and the environment. Look for two vertical highlight lines, one a light, with coloured glints; geometric optics gives wider peaks but narrower lines.",
    ),
];

/// Writes the scene files into `dir` and their generated files into
/// `dir/assets` (where the scenes look), and returns each scene's path.
pub fn write_scenes(dir: &Path) -> waveglint_render::Result<Vec<PathBuf>> {
    let mut paths = Vec::new();
    for (assets, text, _) in SCENES {
        assets.write(&dir.join("assets"))?;
        let path = dir.join(format!("{}.xml", assets.name()));
        waveglint::atomic::write_atomic(&path, text.as_bytes())?;
        paths.push(path);
    }
    Ok(paths)
}
