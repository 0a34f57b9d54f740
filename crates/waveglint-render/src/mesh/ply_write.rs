//! Writing triangle meshes as binary little-endian PLY, the format
//! [`super::ply`] reads and Mitsuba 3 opens.
//!
//! Touches only the file it writes (atomically: a temporary name, then a
//! rename).

use std::path::Path;

use crate::error::{Error, Result};
use crate::shape::TriangleMesh;

/// Writes `mesh` to `path`: `vertex` with float `x y z`, `nx ny nz` when the
/// mesh has normals, `u v` when it has uvs; `face` with a `uchar`-counted
/// list of `int` `vertex_indices`. Positions, normals and uvs are rounded to
/// f32.
///
/// # Errors
/// [`Error::Invalid`] when normals or uvs do not have one entry a vertex or
/// a triangle indexes no vertex (nothing is written); [`Error::Physics`] for
/// a file that cannot be written.
pub fn write_ply(path: &Path, mesh: &TriangleMesh) -> Result<()> {
    let n = mesh.positions.len();
    let bad = |why: &str| {
        Err(Error::Invalid(format!(
            "{}: cannot write the mesh: {why}",
            path.display()
        )))
    };
    if mesh.normals.as_ref().is_some_and(|v| v.len() != n)
        || mesh.uvs.as_ref().is_some_and(|v| v.len() != n)
    {
        return bad("normals or uvs are not one a vertex");
    }
    if mesh.triangles.iter().flatten().any(|&i| i as usize >= n) || n > i32::MAX as usize {
        return bad("a triangle indexes no vertex");
    }
    let mut header =
        String::from("ply\nformat binary_little_endian 1.0\ncomment made by waveglint\n");
    header +=
        &format!("element vertex {n}\nproperty float x\nproperty float y\nproperty float z\n");
    if mesh.normals.is_some() {
        header += "property float nx\nproperty float ny\nproperty float nz\n";
    }
    if mesh.uvs.is_some() {
        header += "property float u\nproperty float v\n";
    }
    header += &format!(
        "element face {}\nproperty list uchar int vertex_indices\nend_header\n",
        mesh.triangles.len()
    );
    let mut bytes = header.into_bytes();
    let stride =
        4 * (3 + 3 * usize::from(mesh.normals.is_some()) + 2 * usize::from(mesh.uvs.is_some()));
    bytes.reserve(n * stride + mesh.triangles.len() * 13);
    let put = |bytes: &mut Vec<u8>, v: f64| bytes.extend_from_slice(&(v as f32).to_le_bytes());
    for i in 0..n {
        let p = mesh.positions[i];
        [p.x, p.y, p.z].into_iter().for_each(|v| put(&mut bytes, v));
        if let Some(normals) = &mesh.normals {
            let q = normals[i];
            [q.x, q.y, q.z].into_iter().for_each(|v| put(&mut bytes, v));
        }
        if let Some(uvs) = &mesh.uvs {
            put(&mut bytes, uvs[i].x);
            put(&mut bytes, uvs[i].y);
        }
    }
    for t in &mesh.triangles {
        bytes.push(3);
        for &i in t {
            bytes.extend_from_slice(&(i as i32).to_le_bytes());
        }
    }
    waveglint::atomic::write_atomic(path, &bytes)?;
    Ok(())
}
