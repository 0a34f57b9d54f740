//! Collecting the vertices and triangles of a generated mesh.
//!
//! Touches nothing but the mesh it builds.

use glam::{DVec2, DVec3};

use crate::shape::TriangleMesh;

/// A triangle mesh under construction: every vertex has a unit normal and a
/// uv; triangles are oriented by their vertices' normals.
#[derive(Clone, Debug, Default)]
pub struct MeshBuilder {
    positions: Vec<DVec3>,
    normals: Vec<DVec3>,
    uvs: Vec<DVec2>,
    triangles: Vec<[u32; 3]>,
}

impl MeshBuilder {
    /// Adds a vertex at `p` with normal `n` (normalised here) and texture
    /// coordinates `uv`; returns its index.
    pub fn vertex(&mut self, p: DVec3, n: DVec3, uv: DVec2) -> u32 {
        self.positions.push(p);
        self.normals.push(n.normalize_or_zero());
        self.uvs.push(uv);
        u32::try_from(self.positions.len() - 1).expect("generated meshes stay below 2³² vertices")
    }

    /// Adds the triangle (a, b, c), wound counter-clockwise about the sum of
    /// its vertex normals (so the geometric normal points the way they do),
    /// unless it has (nearly) zero area: where a surface of revolution
    /// meets its axis, or a strip narrows to a point, the grid's cells
    /// collapse, and those triangles are dropped.
    pub fn triangle(&mut self, a: u32, b: u32, c: u32) {
        let [pa, pb, pc] = [a, b, c].map(|i| self.positions[i as usize]);
        let (e1, e2) = (pb - pa, pc - pa);
        let cross = e1.cross(e2);
        if cross.length() <= 1e-9 * (e1.length_squared() + e2.length_squared()) {
            return;
        }
        let n = [a, b, c]
            .iter()
            .map(|&i| self.normals[i as usize])
            .sum::<DVec3>();
        if cross.dot(n) < 0.0 {
            self.triangles.push([a, c, b]);
        } else {
            self.triangles.push([a, b, c]);
        }
    }

    /// Adds the quad a, b, c, d (in order around its edge) as the triangles
    /// (a, b, c) and (a, c, d).
    pub fn quad(&mut self, a: u32, b: u32, c: u32, d: u32) {
        self.triangle(a, b, c);
        self.triangle(a, c, d);
    }

    /// Adds a grid of `rows × cols` vertices, `vertex(i, j)` giving the
    /// position, normal and uv of row i, column j, and the quads between
    /// neighbouring rows and columns.
    pub fn grid(
        &mut self,
        rows: usize,
        cols: usize,
        mut vertex: impl FnMut(usize, usize) -> (DVec3, DVec3, DVec2),
    ) {
        let mut index = Vec::with_capacity(rows * cols);
        for i in 0..rows {
            for j in 0..cols {
                let (p, n, uv) = vertex(i, j);
                index.push(self.vertex(p, n, uv));
            }
        }
        for i in 1..rows {
            for j in 1..cols {
                let at = |r: usize, c: usize| index[r * cols + c];
                self.quad(at(i - 1, j - 1), at(i - 1, j), at(i, j), at(i, j - 1));
            }
        }
    }

    /// The mesh, with its normals and uvs.
    #[must_use]
    pub fn finish(self) -> TriangleMesh {
        TriangleMesh {
            positions: self.positions,
            normals: Some(self.normals),
            uvs: Some(self.uvs),
            triangles: self.triangles,
            flip_normals: false,
        }
    }
}
