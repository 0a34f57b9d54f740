//! One file a command.

pub mod animate;
pub mod assemble;
pub mod bench;
pub mod bench_path;
pub mod demo;
pub mod envmap;
pub mod eval;
pub mod figures;
pub mod heightfield;
pub mod lobe;
pub mod render;
pub mod scene;
