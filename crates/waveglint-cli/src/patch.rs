//! The Patch scenes of `scenes/` (paper §6.2, Fig. 12), embedded so that
//! `demo` and `bench --scene` need no files beside the binary.

use std::path::{Path, PathBuf};

/// The surfaces of Fig. 12's columns.
pub const SURFACES: [&str; 3] = ["isotropic", "brushed", "scratched"];

const FILES: [(&str, &str); 4] = [
    (
        "patch_common.xml",
        include_str!("../../../scenes/patch_common.xml"),
    ),
    (
        "patch_isotropic.xml",
        include_str!("../../../scenes/patch_isotropic.xml"),
    ),
    (
        "patch_brushed.xml",
        include_str!("../../../scenes/patch_brushed.xml"),
    ),
    (
        "patch_scratched.xml",
        include_str!("../../../scenes/patch_scratched.xml"),
    ),
];

/// Writes the Patch scene files into `dir` and returns the path of the
/// scene for each of [`SURFACES`].
pub fn write_scenes(dir: &Path) -> waveglint::Result<[PathBuf; 3]> {
    std::fs::create_dir_all(dir).map_err(|e| waveglint::Error::Io {
        path: dir.to_path_buf(),
        source: e,
    })?;
    for (name, text) in FILES {
        waveglint::atomic::write_atomic(&dir.join(name), text.as_bytes())?;
    }
    Ok(SURFACES.map(|s| dir.join(format!("patch_{s}.xml"))))
}

/// Writes, beside the Patch scenes in `dir`, the studio environment
/// (`studio.exr`, 1024 × 512) and a variant of `scene` lit by it as well as
/// by its point light; render it with `-D integrator=path`.
pub fn write_studio_variant(dir: &Path, scene: &Path) -> waveglint_render::Result<PathBuf> {
    waveglint_render::emitter::studio::studio(1024).write_exr(&dir.join("studio.exr"))?;
    let text = std::fs::read_to_string(scene).map_err(|e| waveglint::Error::Io {
        path: scene.to_path_buf(),
        source: e,
    })?;
    let lit = text.replace(
        r#"<include filename="patch_common.xml"/>"#,
        r#"<include filename="patch_common.xml"/>
    <emitter type="envmap">
        <string name="filename" value="studio.exr"/>
        <transform name="to_world"><rotate x="1" angle="90"/></transform>
    </emitter>"#,
    );
    let path = dir.join("patch_studio.xml");
    waveglint::atomic::write_atomic(&path, lit.as_bytes())?;
    Ok(path)
}
