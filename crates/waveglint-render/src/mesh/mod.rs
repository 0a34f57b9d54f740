//! Triangle meshes from files.

pub mod obj;
pub mod ply;
