//! From the parsed XML tree to a [`Scene`]: one function per element kind.

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::Arc;

use glam::DVec3;
use waveglint::optics::{Metal, Model};
use waveglint::wave::{GaborKernel, WaveSettings};
use waveglint::Heightfield;

use crate::accel::Accel;
use crate::bsdf::{
    Bsdf, Conductor, ConductorFresnel, Diffuse, Distribution, Glint, Ior, Material, Microfacet,
    Microgeometry, RoughConductor, Wave,
};
use crate::camera::{Camera, FovAxis};
use crate::emitter::envmap::LatLong;
use crate::emitter::{Emitter, EmitterFlags};
use crate::error::Result;
use crate::film::Film;
use crate::mesh::{obj::load_obj, ply::load_ply};
use crate::sampler::Sampler;
use crate::scene::xml::{Element, Spectrum};
use crate::scene::Scene;
use crate::scene::{emitter, heightfield, integrator};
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
    let (camera, film, sampler) = perspective(&sensor)?;
    Ok(Scene {
        camera,
        film,
        sampler,
        integrator: integrator.unwrap_or_default(),
        accel: Accel::new(shapes),
        shape_material,
        materials: b.materials,
        shape_emitter,
        emitters: b.emitters,
        surfaces: b.surfaces,
    })
}

/// Materials and heightfields shared between the shapes that refer to the
/// same element (by `<ref>`), keyed by [`Key`].
#[derive(Default)]
struct Builder {
    materials: Vec<Material>,
    material_of: HashMap<Key, usize>,
    surfaces: Vec<Heightfield>,
    surface_of: HashMap<Key, usize>,
    emitters: Vec<Emitter>,
    /// Environment maps by file, read once.
    maps: HashMap<PathBuf, std::sync::Arc<LatLong>>,
}

/// What identifies an element for sharing: its id, which is unique in a
/// scene and survives the copy that a renaming `<ref name=..>` makes, or
/// else its address.
#[derive(PartialEq, Eq, Hash)]
enum Key {
    Id(String),
    Address(*const Element),
}

impl Key {
    fn of(e: &Arc<Element>) -> Self {
        match &e.id {
            Some(id) => Key::Id(id.clone()),
            None => Key::Address(Arc::as_ptr(e)),
        }
    }
}

/// `perspective` sensor with its `hdrfilm` and sampler.
///
/// | parameter  | type      | default     |
/// |------------|-----------|-------------|
/// | fov        | float     | (required)  |
/// | fov_axis   | string    | x           |
/// | to_world   | transform | identity    |
/// | film: `hdrfilm` width, height | integer | 768, 576 |
/// | sampler: `independent` or `stratified` sample_count (and jitter) | integer | 4 |
fn perspective(e: &Element) -> Result<(Camera, Film, Sampler)> {
    if e.plugin != "perspective" {
        return Err(e.error(format!(
            "unknown sensor type \"{}\"; expected perspective",
            e.plugin
        )));
    }
    e.check_known(&[
        "fov",
        "fov_axis",
        "to_world",
        "near_clip",
        "far_clip",
        "focus_distance",
    ])?;
    let mut film = Film {
        width: 768,
        height: 576,
    };
    let mut sampler = Sampler::Independent { sample_count: 4 };
    for child in &e.children {
        match child.tag.as_str() {
            "film" => film = hdrfilm(child)?,
            "sampler" => sampler = sampler_of(child)?,
            // Reconstruction filters: each pixel averages its own samples (box).
            "rfilter" => {}
            _ => return Err(child.error("is not allowed inside a sensor")),
        }
    }
    let fov = e
        .float("fov")?
        .ok_or_else(|| e.error("needs a \"fov\" (degrees)"))?;
    let axis: FovAxis = e
        .string_or("fov_axis", "x")?
        .parse()
        .map_err(|m| e.error(m))?;
    let camera = Camera::new(e.transform("to_world")?, fov, axis, film.width, film.height)
        .map_err(|err| e.error(err))?;
    Ok((camera, film, sampler))
}

fn hdrfilm(e: &Element) -> Result<Film> {
    if e.plugin != "hdrfilm" {
        return Err(e.error(format!(
            "unknown film type \"{}\"; expected hdrfilm",
            e.plugin
        )));
    }
    e.check_known(&[
        "width",
        "height",
        "pixel_format",
        "component_format",
        "file_format",
    ])?;
    let side = |name: &str, default: i64| -> Result<u32> {
        let v = e.integer_or(name, default)?;
        if !(1..=65536).contains(&v) {
            return Err(e.error(format!("{name} = {v} is not within 1 to 65536 pixels")));
        }
        Ok(v as u32)
    };
    Ok(Film {
        width: side("width", 768)?,
        height: side("height", 576)?,
    })
}

fn sampler_of(e: &Element) -> Result<Sampler> {
    let count = e.integer_or("sample_count", 4)?;
    if !(1..=1 << 20).contains(&count) {
        return Err(e.error(format!("sample_count = {count} is not within 1 to 2^20")));
    }
    let sample_count = count as u32;
    match e.plugin.as_str() {
        "independent" => {
            e.check_known(&["sample_count", "seed"])?;
            Ok(Sampler::Independent { sample_count })
        }
        "stratified" => {
            e.check_known(&["sample_count", "seed", "jitter"])?;
            Ok(Sampler::Stratified {
                sample_count,
                jitter: e.boolean_or("jitter", true)?,
            })
        }
        other => Err(e.error(format!(
            "unknown sampler type \"{other}\"; expected independent or stratified"
        ))),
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
                        reflectance: DVec3::splat(albedo),
                    }),
                    two_sided: false,
                });
                self.materials.len() - 1
            }
        };
        Ok((shape, material, area))
    }

    /// The index of the material that `e` (a `bsdf`) describes, built once
    /// per element however many shapes refer to it.
    fn material(&mut self, e: &Arc<Element>) -> Result<usize> {
        let key = Key::of(e);
        if let Some(&i) = self.material_of.get(&key) {
            return Ok(i);
        }
        let material = if e.plugin == "twosided" {
            e.check_known(&[])?;
            let mut inner = e.children_tagged("bsdf");
            let (Some(b), None) = (inner.next(), inner.next()) else {
                return Err(e.error("needs exactly one nested bsdf"));
            };
            Material {
                bsdf: self.bsdf(b)?,
                two_sided: true,
            }
        } else {
            Material {
                bsdf: self.bsdf(e)?,
                two_sided: false,
            }
        };
        self.materials.push(material);
        self.material_of.insert(key, self.materials.len() - 1);
        Ok(self.materials.len() - 1)
    }

    fn bsdf(&mut self, e: &Arc<Element>) -> Result<Bsdf> {
        const FRESNEL: [&str; 4] = ["material", "eta", "k", "specular_reflectance"];
        fn with_fresnel<'a>(names: &[&'a str]) -> Vec<&'a str> {
            names.iter().chain(FRESNEL.iter()).copied().collect()
        }
        Ok(match e.plugin.as_str() {
            "diffuse" => {
                e.check_known(&["reflectance"])?;
                Bsdf::Diffuse(Diffuse {
                    reflectance: colour(e, "reflectance", 0.5)?,
                })
            }
            "conductor" => {
                e.check_known(&FRESNEL)?;
                Bsdf::Conductor(Conductor {
                    fresnel: fresnel(e, "none")?,
                })
            }
            "roughconductor" => {
                e.check_known(&with_fresnel(&["distribution", "alpha", "alpha_u", "alpha_v", "sample_visible"]))?;
                let distribution = match e.string_or("distribution", "beckmann")? {
                    "beckmann" => Distribution::Beckmann,
                    "ggx" => Distribution::Ggx,
                    other => {
                        return Err(e.error(format!(
                            "unknown distribution \"{other}\"; expected beckmann or ggx"
                        )))
                    }
                };
                let alpha = e.float_or("alpha", 0.1)?;
                let alpha_u = positive(e, "alpha_u", e.float_or("alpha_u", alpha)?)?;
                let alpha_v = positive(e, "alpha_v", e.float_or("alpha_v", alpha)?)?;
                Bsdf::RoughConductor(RoughConductor {
                    microfacet: Microfacet {
                        distribution,
                        alpha_u,
                        alpha_v,
                    },
                    fresnel: fresnel(e, "none")?,
                })
            }
            "wave" => {
                e.check_known(&with_fresnel(&[
                    "filename",
                    "texel",
                    "vertical_scale",
                    "uv_scale",
                    "model",
                    "coherence",
                    "subdivide",
                    "kernel",
                ]))?;
                let micro = self.microgeometry(e)?;
                let model: Model = e
                    .string_or("model", "rohs")?
                    .parse()
                    .map_err(|err| e.error(err))?;
                let kernel: GaborKernel = e
                    .string_or("kernel", GaborKernel::default().name())?
                    .parse()
                    .map_err(|err| e.error(err))?;
                let settings = WaveSettings {
                    model,
                    coherence: positive(e, "coherence", e.float_or("coherence", 10.0)?)?,
                    kernel,
                };
                let subdivide = e.integer_or("subdivide", 1)?;
                if !(1..=8).contains(&subdivide) {
                    return Err(e.error(format!("subdivide = {subdivide} is not within 1 to 8")));
                }
                Bsdf::Wave(Wave {
                    micro,
                    settings,
                    subdivide: subdivide as usize,
                    fresnel: fresnel(e, "Al")?,
                })
            }
            "glint" => {
                e.check_known(&with_fresnel(&[
                    "filename",
                    "texel",
                    "vertical_scale",
                    "uv_scale",
                    "coherence",
                    "roughness",
                ]))?;
                let roughness = match e.float("roughness")? {
                    Some(r) if r >= 0.0 && r.is_finite() => Some(r),
                    Some(r) => return Err(e.error(format!("roughness = {r} is not a non-negative number"))),
                    None => None,
                };
                Bsdf::Glint(Glint {
                    micro: self.microgeometry(e)?,
                    coherence: positive(e, "coherence", e.float_or("coherence", 10.0)?)?,
                    roughness,
                    fresnel: fresnel(e, "Al")?,
                    lobe_model: Model::Rohs,
                })
            }
            "twosided" => return Err(e.error("twosided cannot nest inside another bsdf")),
            other => {
                return Err(e.error(format!(
                    "unknown bsdf type \"{other}\"; expected diffuse, conductor, roughconductor, wave, glint or twosided"
                )))
            }
        })
    }

    /// The heightfield of a `wave` or `glint` BSDF (a nested `<heightfield>`
    /// or a `filename`) and its uv scale.
    fn microgeometry(&mut self, e: &Arc<Element>) -> Result<Microgeometry> {
        let mut nested = e.children_tagged("heightfield");
        let surface = match (nested.next(), nested.next(), e.property("filename")) {
            (Some(h), None, None) => {
                // texel and vertical_scale here go with "filename" only.
                for name in ["texel", "vertical_scale"] {
                    if let Some(p) = e.property(name) {
                        return Err(e.error(format!(
                            "\"{}\" applies to a \"filename\"; give it in the nested <heightfield>",
                            p.name
                        )));
                    }
                }
                let key = Key::of(h);
                match self.surface_of.get(&key) {
                    Some(&i) => i,
                    None => {
                        self.surfaces.push(heightfield::build(h)?);
                        self.surface_of.insert(key, self.surfaces.len() - 1);
                        self.surfaces.len() - 1
                    }
                }
            }
            (None, None, Some(_)) => {
                self.surfaces.push(heightfield::from_file(e)?);
                self.surfaces.len() - 1
            }
            (None, None, None) => {
                return Err(e.error("needs a nested <heightfield> or a \"filename\""))
            }
            _ => {
                return Err(
                    e.error("takes one heightfield: a nested <heightfield> or a \"filename\"")
                )
            }
        };
        for child in &e.children {
            if child.tag != "heightfield" {
                return Err(child.error("is not allowed inside a wave or glint bsdf"));
            }
        }
        Ok(Microgeometry {
            surface,
            uv_scale: positive(e, "uv_scale", e.float_or("uv_scale", 10_000.0)?)?,
        })
    }
}

/// A conductor's Fresnel term from `material` or `eta` and `k`.
fn fresnel(e: &Element, default_material: &str) -> Result<ConductorFresnel> {
    let specular_reflectance = colour(e, "specular_reflectance", 1.0)?;
    let eta = e.spectrum("eta")?;
    let k = e.spectrum("k")?;
    let ior = match (eta, k, e.string("material")?) {
        (Some(eta), Some(k), None) => Ior::Given { eta, k },
        (Some(eta), None, None) => Ior::Given {
            eta,
            k: Spectrum::Constant(0.0),
        },
        (None, None, material) => match material.unwrap_or(default_material) {
            "none" => Ior::Perfect,
            name => Ior::Metal(name.parse::<Metal>().map_err(|err| e.error(err))?),
        },
        (None, Some(_), None) => return Err(e.error("\"k\" needs an \"eta\" beside it")),
        _ => return Err(e.error("give either \"material\" or \"eta\" (and \"k\"), not both")),
    };
    Ok(ConductorFresnel {
        ior,
        specular_reflectance,
    })
}

/// An rgb or grey colour parameter with components in [0, ∞).
fn colour(e: &Element, name: &str, default: f64) -> Result<DVec3> {
    let c = e.rgb(name)?.unwrap_or(DVec3::splat(default));
    if !(c.is_finite() && c.min_element() >= 0.0) {
        return Err(e.error(format!("{name} = {c} is not a non-negative colour")));
    }
    Ok(c)
}

fn positive(e: &Element, name: &str, v: f64) -> Result<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(e.error(format!("{name} = {v} is not a positive number")))
    }
}
