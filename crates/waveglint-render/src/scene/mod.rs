//! Scenes: the XML format and what it describes.
//!
//! [`Scene::load`] reads a subset of Mitsuba 3's scene format (see
//! [`xml`]) and builds the camera, film, sampler, integrator, shapes in a
//! BVH, materials, emitters and the heightfields of the microgeometry
//! surfaces.

mod bsdf;
mod emitter;
pub mod heightfield;
mod integrator;
mod load;
mod sensor;
mod texture;
pub mod transform;
pub mod xml;

use std::path::Path;

use waveglint::Heightfield;

use crate::accel::Accel;
use crate::bsdf::Material;
use crate::camera::Camera;
use crate::emitter::Emitter;
use crate::error::Result;
use crate::film::Film;
use crate::filter::Filter;
use crate::integrator::Integrator;
use crate::sampler::Sampler;

/// A loaded scene.
pub struct Scene {
    pub camera: Camera,
    pub film: Film,
    /// The film's `<rfilter>`, or Mitsuba's default (`gaussian`).
    pub filter: Filter,
    pub sampler: Sampler,
    /// The `<integrator>`, or Mitsuba's default (`path`).
    pub integrator: Integrator,
    /// The shapes and their BVH.
    pub accel: Accel,
    /// For each shape of `accel`, its index in `materials`.
    pub shape_material: Vec<usize>,
    pub materials: Vec<Material>,
    /// For each shape of `accel`, the index in `emitters` of its area
    /// emitter, if it has one.
    pub shape_emitter: Vec<Option<usize>>,
    /// Every emitter: those at the top level and the shapes' area emitters.
    pub emitters: Vec<Emitter>,
    /// The heightfields that `wave` and `glint` BSDFs refer to by index.
    pub surfaces: Vec<Heightfield>,
    /// What decides its pixels, as a hash ([`crate::parts::scene_key`]):
    /// parts of a frame must share it.
    pub key: String,
}

impl Scene {
    /// Loads a scene file; `defaults` override its `<default>` values, as
    /// Mitsuba's `-D name=value` does.
    pub fn load(path: &Path, defaults: &[(String, String)]) -> Result<Self> {
        let root = xml::parse_file(path, defaults)?;
        load::build(&root)
    }

    /// Builds a scene from XML text; relative paths resolve against `file`'s
    /// folder.
    pub fn from_str(text: &str, file: &Path, defaults: &[(String, String)]) -> Result<Self> {
        let root = xml::parse_str(text, file, defaults)?;
        load::build(&root)
    }
}
