//! Meshes the project makes itself for the paper's scenes (§6.2: Cutlery,
//! Laptop, Tumbler), each with normals and with uv in metres of surface,
//! orthogonal and length preserving wherever the surface allows (the
//! paper's mapping of a heightfield onto a surface assumes it, §5); each
//! generator's file says where, and by how much, its uv depart from that.
//!
//! Touches nothing outside the meshes it builds, but for [`assets`], which
//! writes a scene's files into a folder.

pub mod assets;
pub mod builder;
pub mod cutlery;
pub mod laptop;
pub mod lathe;
pub mod profile;
pub mod rounded_box;
pub mod sheet;
pub mod tumbler;

pub use assets::SceneAssets;
pub use builder::MeshBuilder;
pub use cutlery::Piece;
pub use lathe::Lathe;
pub use profile::Profile;
pub use rounded_box::RoundedBox;
pub use sheet::Sheet;
