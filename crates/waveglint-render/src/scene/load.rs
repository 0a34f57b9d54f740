//! From the parsed XML tree to a [`Scene`]: one function per element kind.

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::Arc;

use glam::DVec3;
use waveglint::Heightfield;

use crate::accel::Accel;
use crate::bsdf::{Bsdf, Diffuse, Material};
use crate::emitter::envmap::LatLong;
use crate::emitter::{Emitter, EmitterFlags};
use crate::error::Result;
use crate::mesh::{obj::load_obj, ply::load_ply};
use crate::scene::heightfield::GeneratorKey;
use crate::scene::sensor;
use crate::scene::xml::Element;
use crate::scene::Scene;
use crate::scene::{emitter, integrator};
use crate::shape::{Cylinder, Disk, Rectangle, Shape, Sphere};

/// Builds the scene under `root`, a `<scene>` element.
pub(super) fn build(root: &Element) -> Result<Scene> {
    let mut b = Builder::default();
    let mut sensor = None;
    let mut integrator = None;
    let mut shapes = Vec::new();
    let mut shape_material = Vec::new();
    let mut shape_emitter = Vec::new();
    let mut environment = false;
    for child in &root.children {
        match child.tag.as_str() {
            "sensor" => {
                if sensor.is_some() {
                    return Err(child.error("a second sensor; the renderer uses one"));
                }
                sensor = Some(child.clone());
            }
            "shape" => {
                let (shape, material, area) = b.shape(child, shapes.len())?;
                shapes.push(shape);
                shape_material.push(material);
                shape_emitter.push(area.map(|a| {
                    b.emitters.push(a);
                    b.emitters.len() - 1
                }));
            }
            "emitter" => {
                let e = emitter::top_level(child, &mut b.maps)?;
                if e.flags().contains(EmitterFlags::INFINITE) {
                    if environment {
                        return Err(child.error(
                            "a second environment emitter; a scene has at most one (constant or envmap), as in Mitsuba",
                        ));
                    }
                    environment = true;
                }
                b.emitters.push(e);
            }
            "integrator" => {
                if integrator.is_some() {
                    return Err(child.error("a second integrator; a scene has one"));
                }
                integrator = Some(integrator::build(child)?);
            }
            // Declared for later <ref>s.
            "bsdf" | "heightfield" | "texture" => {}
            _ => return Err(child.error("is not allowed at the top level of a scene")),
        }
    }
    let sensor = sensor.ok_or_else(|| root.error("has no <sensor>"))?;
    let sensor = sensor::sensor(&sensor)?;
    Ok(Scene {
        camera: sensor.camera,
        film: sensor.film,
        filter: sensor.filter,
        sampler: sensor.sampler,
        integrator: integrator.unwrap_or_default(),
        accel: Accel::new(shapes),
        shape_material,
        materials: b.materials,
        shape_emitter,
        emitters: b.emitters,
        surfaces: b.surfaces,
        key: crate::parts::scene_key(root)?,
    })
}

/// Materials and heightfields shared between the shapes that refer to the
/// same element (by `<ref>`), keyed by [`Key`].
#[derive(Default)]
pub(super) struct Builder {
    pub(super) materials: Vec<Material>,
    pub(super) material_of: HashMap<Key, usize>,
    pub(super) surfaces: Vec<Heightfield>,
    pub(super) surface_of: HashMap<Key, usize>,
    pub(super) emitters: Vec<Emitter>,
    /// Environment maps by file, read once.
    pub(super) maps: HashMap<PathBuf, std::sync::Arc<LatLong>>,
    /// Bitmap textures by file and `raw`, read once.
    pub(super) bitmaps: HashMap<(PathBuf, bool), std::sync::Arc<crate::texture::BitmapImage>>,
}

/// What identifies an element for sharing: its id, which is unique in a
/// scene and survives the copy that a renaming `<ref name=..>` makes, or
/// else its address; or, for the surface of a BSDF in the flat form, its
/// generator and parameters alone.
#[derive(PartialEq, Eq, Hash)]
pub(super) enum Key {
    Id(String),
    Address(*const Element),
    Generated(GeneratorKey),
}

impl Key {
    pub(super) fn of(e: &Arc<Element>) -> Self {
        match &e.id {
            Some(id) => Key::Id(id.clone()),
            None => Key::Address(Arc::as_ptr(e)),
        }
    }
}

impl Builder {
    /// A `shape` and the index of its material.
    ///
    /// | type      | parameters                                   |
    /// |-----------|----------------------------------------------|
    /// | rectangle | to_world, flip_normals                       |
    /// | disk      | to_world, flip_normals                       |
    /// | sphere    | center (0), radius (1), to_world, flip_normals |
    /// | cylinder  | p0 (0,0,0), p1 (0,0,1), radius (1), to_world, flip_normals |
    /// | obj, ply  | filename, to_world, flip_normals, face_normals (false) |
    ///
    /// A shape without a `bsdf` is diffuse with reflectance 0.5, or 0 when it
    /// emits, as in Mitsuba. A nested `area` emitter comes back beside it;
    /// `index` is the shape's index in the scene.
    fn shape(&mut self, e: &Element, index: usize) -> Result<(Shape, usize, Option<Emitter>)> {
        let to_world = e.transform("to_world")?;
        let flip = e.boolean_or("flip_normals", false)?;
        let shape = match e.plugin.as_str() {
            "rectangle" | "disk" => {
                e.check_known(&["to_world", "flip_normals"])?;
                if e.plugin == "disk" {
                    Shape::Disk(Disk::new(to_world, flip))
                } else {
                    Shape::Rectangle(Rectangle::new(to_world, flip))
                }
            }
            "sphere" => {
                e.check_known(&["center", "radius", "to_world", "flip_normals"])?;
                let radius = positive(e, "radius", e.float_or("radius", 1.0)?)?;
                let center = e.point_or("center", DVec3::ZERO)?;
                Shape::Sphere(Sphere::new(center, radius, to_world, flip))
            }
            "cylinder" => {
                e.check_known(&["p0", "p1", "radius", "to_world", "flip_normals"])?;
                let radius = positive(e, "radius", e.float_or("radius", 1.0)?)?;
                let p0 = e.point_or("p0", DVec3::ZERO)?;
                let p1 = e.point_or("p1", DVec3::Z)?;
                if (p1 - p0).length() == 0.0 {
                    return Err(e.error("p0 and p1 coincide"));
                }
                Shape::Cylinder(Cylinder::new(p0, p1, radius, to_world, flip))
            }
            "obj" | "ply" => {
                e.check_known(&["filename", "to_world", "flip_normals", "face_normals"])?;
                let path = e
                    .path("filename")?
                    .ok_or_else(|| e.error("needs a \"filename\""))?;
                let mut mesh = if e.plugin == "obj" {
                    load_obj(&path)
                } else {
                    load_ply(&path)
                }
                .map_err(|err| e.error(err))?;
                if e.boolean_or("face_normals", false)? {
                    mesh.normals = None;
                }
                mesh.flip_normals = flip;
                Shape::Mesh(mesh.transformed(to_world))
            }
            other => {
                return Err(e.error(format!(
                    "unknown shape type \"{other}\"; expected rectangle, disk, sphere, cylinder, obj or ply"
                )))
            }
        };
        let mut material = None;
        let mut area = None;
        for child in &e.children {
            match child.tag.as_str() {
                "bsdf" if material.is_none() => material = Some(self.material(child)?),
                "bsdf" => return Err(child.error("a shape takes one bsdf")),
                "emitter" if area.is_none() => area = Some(emitter::area(child, &shape, index)?),
                "emitter" => return Err(child.error("a shape takes one emitter")),
                _ => return Err(child.error("is not allowed inside a shape")),
            }
        }
        let material = match material {
            Some(m) => m,
            None => {
                let albedo = if area.is_some() { 0.0 } else { 0.5 };
                self.materials.push(Material {
                    bsdf: Bsdf::Diffuse(Diffuse {
                        reflectance: DVec3::splat(albedo).into(),
                    }),
                    two_sided: false,
                });
                self.materials.len() - 1
            }
        };
        Ok((shape, material, area))
    }
}

pub(super) fn positive(e: &Element, name: &str, v: f64) -> Result<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(e.error_for(name, format!("{name} = {v} is not a positive number")))
    }
}
