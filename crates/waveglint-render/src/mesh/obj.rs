//! Wavefront OBJ meshes, read with `tobj`.

use std::fs::File;
use std::io::BufReader;
use std::path::Path;

use glam::{DVec2, DVec3};

use crate::error::{Error, Result};
use crate::shape::TriangleMesh;

/// Loads every model of an OBJ file into one triangle mesh (polygons
/// triangulated, one index per vertex). uvs and normals are kept only when
/// every model has them for every vertex; the v axis is kept as in the file.
/// Materials (`mtllib`) are ignored.
///
/// # Errors
/// [`Error::Io`] if the file cannot be opened, [`Error::Mesh`] if it does not
/// parse (e.g. a face index out of range).
pub fn load_obj(path: &Path) -> Result<TriangleMesh> {
    let file = File::open(path).map_err(|source| Error::Io {
        path: path.to_owned(),
        source,
    })?;
    // single_index, triangulate, ignore points and lines (and, whatever
    // features are enabled, no merging or reordering).
    let options = tobj::GPU_LOAD_OPTIONS;
    // Materials are not ours to use; refusing them keeps tobj from opening
    // other files.
    let (models, _materials) = tobj::load_obj_buf(&mut BufReader::new(file), &options, |_| {
        Err(tobj::LoadError::OpenFileFailed)
    })
    .map_err(|e| Error::Mesh {
        path: path.to_owned(),
        message: format!("not a valid OBJ file: {e}"),
    })?;

    let vertex_count = |m: &tobj::Mesh| m.positions.len() / 3;
    // tobj leaves texcoords/normals short when some face vertices lack them.
    let all_uvs = !models.is_empty()
        && models
            .iter()
            .all(|m| m.mesh.texcoords.len() == 2 * vertex_count(&m.mesh));
    let all_normals = !models.is_empty()
        && models
            .iter()
            .all(|m| m.mesh.normals.len() == 3 * vertex_count(&m.mesh));

    let mut mesh = TriangleMesh {
        uvs: all_uvs.then(Vec::new),
        normals: all_normals.then(Vec::new),
        ..Default::default()
    };
    for model in &models {
        let m = &model.mesh;
        let base = mesh.positions.len();
        mesh.positions.extend(
            m.positions
                .chunks_exact(3)
                .map(|p| DVec3::new(f64::from(p[0]), f64::from(p[1]), f64::from(p[2]))),
        );
        if let Some(uvs) = &mut mesh.uvs {
            uvs.extend(
                m.texcoords
                    .chunks_exact(2)
                    .map(|t| DVec2::new(f64::from(t[0]), f64::from(t[1]))),
            );
        }
        if let Some(normals) = &mut mesh.normals {
            normals.extend(
                m.normals
                    .chunks_exact(3)
                    .map(|n| DVec3::new(f64::from(n[0]), f64::from(n[1]), f64::from(n[2]))),
            );
        }
        let base = u32::try_from(base).map_err(|_| Error::Mesh {
            path: path.to_owned(),
            message: "more than 2³² vertices".into(),
        })?;
        mesh.triangles.extend(
            m.indices
                .chunks_exact(3)
                .map(|t| [t[0] + base, t[1] + base, t[2] + base]),
        );
    }
    mesh.check_finite().map_err(|message| Error::Mesh {
        path: path.to_owned(),
        message,
    })?;
    Ok(mesh)
}
