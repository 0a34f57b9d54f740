//! Triangle meshes: read from files, written as PLY, and generated for the
//! paper's scenes.

pub mod generate;
pub mod obj;
pub mod ply;
pub mod ply_write;
