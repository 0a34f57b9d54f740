//! The `<bsdf>` elements: each plugin's parameters (the tables of
//! [`crate::bsdf`]'s modules) into a [`Material`], and the heightfields of
//! `wave` and `glint`.

use std::sync::Arc;

use glam::DVec3;
use waveglint::optics::{Metal, Model};
use waveglint::wave::accuracy::{self, Roughness};
use waveglint::wave::kernel_subset::MAX_DRAWN;
use waveglint::wave::{GaborKernel, WaveSettings};
use waveglint::Heightfield;

use crate::bsdf::ior::named_ior;
use crate::bsdf::{
    Bsdf, BumpMap, Conductor, ConductorFresnel, Dielectric, Diffuse, Distribution, Glint, Ior,
    Mask, Material, Microfacet, Microgeometry, NormalMap, Plastic, RoughConductor, RoughDielectric,
    RoughPlastic, Subdivide, ThinDielectric, Wave, DEFAULT_DRAWN,
};
use crate::error::Result;
use crate::scene::heightfield;
use crate::scene::load::{positive, Builder, Key};
use crate::scene::texture::check_textures;
use crate::scene::xml::{Element, Spectrum, Value};
use crate::texture::Texture;

impl Builder {
    /// The index of the material that `e` (a `bsdf`) describes, built once
    /// per element however many shapes refer to it.
    pub(super) fn material(&mut self, e: &Arc<Element>) -> Result<usize> {
        let key = Key::of(e);
        if let Some(&i) = self.material_of.get(&key) {
            return Ok(i);
        }
        let material = self.material_value(e)?;
        self.materials.push(material);
        self.material_of.insert(key, self.materials.len() - 1);
        Ok(self.materials.len() - 1)
    }

    /// The material `e` (a `bsdf`, maybe `twosided`) describes.
    fn material_value(&mut self, e: &Arc<Element>) -> Result<Material> {
        Ok(if e.plugin == "twosided" {
            e.check_known(&[])?;
            if let Some(c) = e.children.iter().find(|c| c.tag != "bsdf") {
                return Err(c.error("is not allowed inside a twosided bsdf"));
            }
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
        })
    }

    fn bsdf(&mut self, e: &Arc<Element>) -> Result<Bsdf> {
        const FRESNEL: [&str; 4] = ["material", "eta", "k", "specular_reflectance"];
        fn with_fresnel<'a>(names: &[&'a str]) -> Vec<&'a str> {
            names.iter().chain(FRESNEL.iter()).copied().collect()
        }
        let bsdf = match e.plugin.as_str() {
            "diffuse" => {
                e.check_known(&["reflectance"])?;
                check_textures(e, &["reflectance"])?;
                Bsdf::Diffuse(Diffuse {
                    reflectance: self.colour_texture(e, "reflectance", 0.5)?,
                })
            }
            "conductor" => {
                e.check_known(&FRESNEL)?;
                check_textures(e, &["specular_reflectance"])?;
                let tint = self.colour_texture(e, "specular_reflectance", 1.0)?;
                Bsdf::Conductor(Conductor {
                    fresnel: fresnel(e, "none", tint)?,
                })
            }
            "roughconductor" => {
                e.check_known(&with_fresnel(&["distribution", "alpha", "alpha_u", "alpha_v", "sample_visible"]))?;
                let distribution = distribution(e)?;
                check_textures(e, &["alpha", "alpha_u", "alpha_v", "specular_reflectance"])?;
                let alpha = self.float_texture(e, "alpha")?.unwrap_or(DVec3::splat(0.1).into());
                let alpha_u = self.float_texture(e, "alpha_u")?.unwrap_or(alpha.clone());
                let alpha_v = self.float_texture(e, "alpha_v")?.unwrap_or(alpha);
                // A constant α is checked here; a texture's is floored at 1e-4 where used.
                let constant = |t: &crate::texture::Texture, name| match t.constant() {
                    Some(c) => positive(e, name, c.x).map(Some),
                    None => Ok(None),
                };
                let (u, v) = (constant(&alpha_u, "alpha_u")?, constant(&alpha_v, "alpha_v")?);
                let tint = self.colour_texture(e, "specular_reflectance", 1.0)?;
                Bsdf::RoughConductor(RoughConductor {
                    microfacet: Microfacet {
                        distribution,
                        alpha_u: u.unwrap_or(0.1),
                        alpha_v: v.unwrap_or(0.1),
                    },
                    alpha: (u.is_none() || v.is_none()).then_some([alpha_u, alpha_v]),
                    fresnel: fresnel(e, "none", tint)?,
                })
            }
            "wave" => {
                let source = heightfield::Source::of(e)?;
                let own = ["uv_scale", "model", "coherence", "subdivide", "accuracy", "kernel", "lobe_kernels"];
                e.check_known(&with_fresnel(&[&source.parameters()[..], &own].concat()))?;
                let micro = self.microgeometry(e, source)?;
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
                    ..WaveSettings::default()
                };
                let subdivide = wave_subdivide(e, &self.surfaces[micro.surface])?;
                Bsdf::Wave(Wave {
                    micro,
                    settings,
                    subdivide,
                    fresnel: fresnel(e, "Al", colour(e, "specular_reflectance", 1.0)?.into())?,
                    lobe_kernels: lobe_kernels(e)?,
                })
            }
            "glint" => {
                let source = heightfield::Source::of(e)?;
                let own = ["uv_scale", "coherence", "roughness", "lobe_kernels"];
                e.check_known(&with_fresnel(&[&source.parameters()[..], &own].concat()))?;
                let roughness = match e.float("roughness")? {
                    Some(r) if r >= 0.0 && r.is_finite() => Some(r),
                    Some(r) => return Err(e.error_for("roughness", format!("roughness = {r} is not a non-negative number"))),
                    None => None,
                };
                Bsdf::Glint(Glint {
                    micro: self.microgeometry(e, source)?,
                    wave: WaveSettings {
                        coherence: positive(e, "coherence", e.float_or("coherence", 10.0)?)?,
                        ..WaveSettings::default()
                    },
                    roughness,
                    fresnel: fresnel(e, "Al", colour(e, "specular_reflectance", 1.0)?.into())?,
                    lobe_kernels: lobe_kernels(e)?,
                })
            }
            "dielectric" | "thindielectric" => {
                e.check_known(&DIELECTRIC)?;
                let eta = relative_ior(e, "bk7", false)?;
                let specular_reflectance = colour(e, "specular_reflectance", 1.0)?;
                let specular_transmittance = colour(e, "specular_transmittance", 1.0)?;
                if e.plugin == "dielectric" {
                    Bsdf::Dielectric(Dielectric {
                        eta,
                        specular_reflectance,
                        specular_transmittance,
                    })
                } else {
                    Bsdf::ThinDielectric(ThinDielectric {
                        eta,
                        specular_reflectance,
                        specular_transmittance,
                    })
                }
            }
            "roughdielectric" => {
                e.check_known(&[&DIELECTRIC[..], &MICROFACET[..]].concat())?;
                Bsdf::RoughDielectric(RoughDielectric {
                    microfacet: microfacet(e)?,
                    eta: relative_ior(e, "bk7", true)?,
                    specular_reflectance: colour(e, "specular_reflectance", 1.0)?,
                    specular_transmittance: colour(e, "specular_transmittance", 1.0)?,
                })
            }
            "plastic" => {
                e.check_known(&PLASTIC)?;
                Bsdf::Plastic(Plastic {
                    diffuse_reflectance: colour(e, "diffuse_reflectance", 0.5)?,
                    specular_reflectance: colour(e, "specular_reflectance", 1.0)?,
                    eta: relative_ior(e, "polypropylene", false)?,
                    nonlinear: e.boolean_or("nonlinear", false)?,
                })
            }
            "roughplastic" => {
                e.check_known(&[&PLASTIC[..], &MICROFACET[..]].concat())?;
                let m = microfacet(e)?;
                if m.alpha_u != m.alpha_v {
                    return Err(e.error(
                        "roughplastic is isotropic (as in Mitsuba): give \"alpha\", not alpha_u and alpha_v that differ",
                    ));
                }
                Bsdf::RoughPlastic(RoughPlastic::new(
                    m,
                    colour(e, "diffuse_reflectance", 0.5)?,
                    colour(e, "specular_reflectance", 1.0)?,
                    relative_ior(e, "polypropylene", true)?,
                    e.boolean_or("nonlinear", false)?,
                ))
            }
            "mask" => {
                e.check_known(&["opacity"])?;
                let opacity = e.float_or("opacity", 0.5)?;
                if !(0.0..=1.0).contains(&opacity) {
                    return Err(e.error_for("opacity", format!("opacity = {opacity} is not within 0 to 1")));
                }
                if let Some(c) = e.children.iter().find(|c| c.tag != "bsdf") {
                    return Err(c.error("is not allowed inside a mask; it takes one nested bsdf"));
                }
                let mut inner = e.children_tagged("bsdf");
                let (Some(b), None) = (inner.next(), inner.next()) else {
                    return Err(e.error("needs exactly one nested bsdf"));
                };
                let nested = self.material_value(b)?;
                if matches!(nested.bsdf, Bsdf::BumpMap(_)) {
                    return Err(b.error("cannot nest inside a mask; put the mask inside the bumpmap's nested bsdf instead"));
                }
                Bsdf::Mask(Mask {
                    opacity,
                    nested: Box::new(nested),
                })
            }
            "normalmap" => {
                e.check_known(&["normalmap", "flip_invalid_normals", "use_shadowing_function"])?;
                always_on(e)?;
                let nested = self.tilted_nested(e)?;
                if let Some(c) = e.children_tagged("texture").find(|c| c.name.as_deref() != Some("normalmap")) {
                    return Err(c.error("is not allowed inside a normalmap; its texture is named \"normalmap\""));
                }
                let normalmap = match self.nested_texture(e, "normalmap")? {
                    Some(t) => t,
                    None if e.property("normalmap").is_some() => Texture::Constant(colour(e, "normalmap", 0.0)?),
                    None => return Err(e.error("needs a nested <texture name=\"normalmap\">")),
                };
                Bsdf::NormalMap(NormalMap { normalmap, nested })
            }
            "bumpmap" => {
                e.check_known(&["scale", "flip_invalid_normals", "use_shadowing_function"])?;
                always_on(e)?;
                let nested = self.tilted_nested(e)?;
                let mut textures = e.children_tagged("texture");
                let (Some(t), None) = (textures.next(), textures.next()) else {
                    return Err(e.error("needs exactly one nested texture, the height"));
                };
                let height = self.texture(t)?;
                if matches!(height, Texture::Checkerboard(_)) {
                    return Err(t.error("cannot be a bumpmap's height: a checkerboard has no gradient; use a bitmap"));
                }
                let scale = e.float_or("scale", 1.0)?;
                if !scale.is_finite() {
                    return Err(e.error_for("scale", format!("scale = {scale} is not a finite number")));
                }
                Bsdf::BumpMap(BumpMap { height, scale, nested })
            }
            "twosided" => return Err(e.error("twosided cannot nest inside another bsdf (except mask)")),
            other => {
                return Err(e.error(format!(
                    "unknown bsdf type \"{other}\"; expected diffuse, conductor, roughconductor, dielectric, thindielectric, roughdielectric, plastic, roughplastic, mask, normalmap, bumpmap, wave, glint or twosided"
                )))
            }
        };
        // Nested objects: the heightfield of wave and glint, the bsdf (and
        // textures) of mask, normalmap and bumpmap, and the textures of
        // diffuse, conductor and roughconductor (each checked there); nothing
        // inside the others.
        let nests = matches!(
            bsdf,
            Bsdf::Wave(_)
                | Bsdf::Glint(_)
                | Bsdf::Mask(_)
                | Bsdf::NormalMap(_)
                | Bsdf::BumpMap(_)
                | Bsdf::Diffuse(_)
                | Bsdf::Conductor(_)
                | Bsdf::RoughConductor(_)
        );
        if let (false, Some(c)) = (nests, e.children.first()) {
            return Err(c.error(if c.tag == "texture" {
                format!(
                    "{} takes no textures (they are read by diffuse, conductor, roughconductor, normalmap and bumpmap); give a value",
                    e.plugin
                )
            } else {
                format!("is not allowed inside a {} bsdf", e.plugin)
            }));
        }
        Ok(bsdf)
    }

    /// The one nested bsdf of a `normalmap` or `bumpmap` (`e`): one that
    /// reflects from its front, with no microgeometry or tilt of its own.
    fn tilted_nested(&mut self, e: &Arc<Element>) -> Result<Box<Bsdf>> {
        if let Some(c) = e
            .children
            .iter()
            .find(|c| c.tag != "bsdf" && c.tag != "texture")
        {
            return Err(c.error(format!("is not allowed inside a {}", e.plugin)));
        }
        let mut inner = e.children_tagged("bsdf");
        let (Some(b), None) = (inner.next(), inner.next()) else {
            return Err(e.error("needs exactly one nested bsdf"));
        };
        if b.plugin == "twosided" {
            return Err(b.error(format!(
                "cannot nest inside a {}; put the {} inside the twosided instead",
                e.plugin, e.plugin
            )));
        }
        let nested = self.bsdf(b)?;
        if matches!(
            nested,
            Bsdf::Wave(_)
                | Bsdf::Glint(_)
                | Bsdf::NormalMap(_)
                | Bsdf::BumpMap(_)
                | Bsdf::Mask(_)
                | Bsdf::Dielectric(_)
                | Bsdf::ThinDielectric(_)
                | Bsdf::RoughDielectric(_)
        ) {
            return Err(b.error(format!(
                "cannot nest inside a {}: it takes a bsdf that reflects from its front (diffuse, conductor, roughconductor, plastic or roughplastic){}",
                e.plugin,
                if matches!(nested, Bsdf::Wave(_) | Bsdf::Glint(_)) { "; wave and glint tilt their own microgeometry" } else { "" }
            )));
        }
        Ok(Box::new(nested))
    }

    /// The heightfield of a `wave` or `glint` BSDF `e` from its `source`
    /// (a nested `<heightfield>`, a `filename` or the flat form's
    /// `heightfield`), and its uv scale. A nested heightfield is built once
    /// per element, a flat form's once per generator and parameters.
    fn microgeometry(
        &mut self,
        e: &Arc<Element>,
        source: heightfield::Source<'_>,
    ) -> Result<Microgeometry> {
        let surface = match source {
            heightfield::Source::Nested(h) => {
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
            heightfield::Source::File => {
                self.surfaces.push(heightfield::from_file(e)?);
                self.surfaces.len() - 1
            }
            heightfield::Source::Generated(kind) => {
                let generator = heightfield::Generator::read(e, kind)?;
                let key = Key::Generated(generator.key());
                match self.surface_of.get(&key) {
                    Some(&i) => i,
                    None => {
                        self.surfaces.push(generator.generate(e)?);
                        self.surface_of.insert(key, self.surfaces.len() - 1);
                        self.surfaces.len() - 1
                    }
                }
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

/// The parameters of `dielectric` and `thindielectric`.
const DIELECTRIC: [&str; 4] = [
    "int_ior",
    "ext_ior",
    "specular_reflectance",
    "specular_transmittance",
];
/// The parameters of `plastic`.
const PLASTIC: [&str; 5] = [
    "diffuse_reflectance",
    "specular_reflectance",
    "int_ior",
    "ext_ior",
    "nonlinear",
];
/// The microfacet parameters of the rough BSDFs.
const MICROFACET: [&str; 5] = [
    "distribution",
    "alpha",
    "alpha_u",
    "alpha_v",
    "sample_visible",
];

/// `lobe_kernels` of `wave` and `glint`: 0 (the kernel lobe's whole sum)
/// to [`MAX_DRAWN`], by default [`DEFAULT_DRAWN`].
fn lobe_kernels(e: &Element) -> Result<usize> {
    let n = e.integer_or("lobe_kernels", DEFAULT_DRAWN as i64)?;
    if !(0..=MAX_DRAWN as i64).contains(&n) {
        return Err(e.error_for(
            "lobe_kernels",
            format!("lobe_kernels = {n} is not within 0 (every kernel) to {MAX_DRAWN}"),
        ));
    }
    Ok(n as usize)
}

/// `subdivide` of a `wave` BSDF: an integer from 1 to
/// [`accuracy::MAX_SUBDIVISION`] (1 by default), as `auto` may choose, or
/// the string `auto` with `accuracy` in per cent (1 by default, 0.5 to 50),
/// which only `auto` reads; for `auto`, the roughness of its surface `hf`.
fn wave_subdivide(e: &Element, hf: &Heightfield) -> Result<Subdivide> {
    let accuracy = e.float("accuracy")?;
    if let Some(Value::String(s)) = e.property("subdivide").map(|p| &p.value) {
        if s != "auto" {
            return Err(e.error_for(
                "subdivide",
                format!("subdivide = \"{s}\" is neither auto nor an integer"),
            ));
        }
        let target = accuracy::target_from_percent(accuracy.unwrap_or(1.0))
            .map_err(|err| e.error_for("accuracy", err))?;
        return Ok(Subdivide::Auto {
            target,
            roughness: Roughness::of(hf),
        });
    }
    if accuracy.is_some() {
        return Err(e.error_for("accuracy", "accuracy applies to subdivide = auto only"));
    }
    let n = e.integer_or("subdivide", 1)?;
    let max = accuracy::MAX_SUBDIVISION as i64;
    if !(1..=max).contains(&n) {
        return Err(e.error_for(
            "subdivide",
            format!("subdivide = {n} is not within 1 to {max}"),
        ));
    }
    Ok(Subdivide::Fixed(n as usize))
}

/// A microfacet distribution from `distribution` (beckmann), `alpha` (0.1)
/// and `alpha_u`, `alpha_v` (alpha); `sample_visible` is accepted and must
/// be a boolean.
fn microfacet(e: &Element) -> Result<Microfacet> {
    let distribution = distribution(e)?;
    let alpha = e.float_or("alpha", 0.1)?;
    Ok(Microfacet {
        distribution,
        alpha_u: positive(e, "alpha_u", e.float_or("alpha_u", alpha)?)?,
        alpha_v: positive(e, "alpha_v", e.float_or("alpha_v", alpha)?)?,
    })
}

/// `distribution` (beckmann or ggx; beckmann by default); `sample_visible`
/// beside it is accepted and must be a boolean (visible normals are always
/// sampled).
fn distribution(e: &Element) -> Result<Distribution> {
    e.boolean_or("sample_visible", true)?;
    match e.string_or("distribution", "beckmann")? {
        "beckmann" => Ok(Distribution::Beckmann),
        "ggx" => Ok(Distribution::Ggx),
        other => Err(e.error(format!(
            "unknown distribution \"{other}\"; expected beckmann or ggx"
        ))),
    }
}

/// An index of refraction: a number, or a name from Mitsuba's table
/// ([`named_ior`]), or the named `default`.
fn ior(e: &Element, name: &str, default: &str) -> Result<f64> {
    let v = match e.property(name).map(|p| &p.value) {
        Some(Value::String(s)) => named_ior(s).map_err(|m| e.error(format!("{name}: {m}")))?,
        Some(_) => e.float(name)?.unwrap_or(f64::NAN),
        None => named_ior(default).map_err(|m| e.error(m))?,
    };
    positive(e, name, v)
}

/// `int_ior / ext_ior` (ext_ior defaults to air); with `must_differ`, an
/// error where they are equal (the rough BSDFs' microfacet refraction has
/// no half vector then, as Mitsuba says).
fn relative_ior(e: &Element, default_int: &str, must_differ: bool) -> Result<f64> {
    let (int, ext) = (ior(e, "int_ior", default_int)?, ior(e, "ext_ior", "air")?);
    if must_differ && int == ext {
        return Err(e.error(format!(
            "int_ior and ext_ior are both {int}; {} needs them to differ",
            e.plugin
        )));
    }
    Ok(int / ext)
}

/// A conductor's Fresnel term from `material` or `eta` and `k`, times
/// `specular_reflectance`.
fn fresnel(
    e: &Element,
    default_material: &str,
    specular_reflectance: Texture,
) -> Result<ConductorFresnel> {
    let eta = ior_value(e, "eta")?;
    let k = ior_value(e, "k")?;
    let ior = match (eta, k, e.string("material")?) {
        (Some(eta), Some(k), None) => given_ior(e, eta, k)?,
        (Some(eta), None, None) => given_ior(e, eta, IorValue::Spectrum(Spectrum::Constant(0.0)))?,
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

/// A conductor's η or κ as written: a spectrum (or number), or a coloured rgb.
enum IorValue {
    Spectrum(Spectrum),
    Rgb(DVec3),
}

/// `eta` or `k`: a `<spectrum>`, a number, or an `<rgb>` (a grey one is
/// that number).
fn ior_value(e: &Element, name: &str) -> Result<Option<IorValue>> {
    match e.property(name).map(|p| &p.value) {
        Some(Value::Rgb(c)) if c.x == c.y && c.y == c.z => {
            Ok(Some(IorValue::Spectrum(Spectrum::Constant(c.x))))
        }
        Some(Value::Rgb(c)) => Ok(Some(IorValue::Rgb(*c))),
        _ => Ok(e.spectrum(name)?.map(IorValue::Spectrum)),
    }
}

/// η + iκ from the two values: spectra, or colours where either is one (a
/// constant beside a colour is grey); a sampled spectrum beside a colour is
/// an error.
fn given_ior(e: &Element, eta: IorValue, k: IorValue) -> Result<Ior> {
    let grey = |v: &IorValue| match v {
        IorValue::Rgb(c) => Some(*c),
        IorValue::Spectrum(Spectrum::Constant(c)) => Some(DVec3::splat(*c)),
        IorValue::Spectrum(Spectrum::Samples(_)) => None,
    };
    Ok(match (eta, k) {
        (IorValue::Spectrum(eta), IorValue::Spectrum(k)) => Ior::Given { eta, k },
        (eta, k) => match (grey(&eta), grey(&k)) {
            (Some(eta), Some(k)) => {
                if !(eta.is_finite()
                    && k.is_finite()
                    && eta.min_element() > 0.0
                    && k.min_element() >= 0.0)
                {
                    return Err(e.error(format!(
                        "eta = {eta} and k = {k} must be positive and non-negative"
                    )));
                }
                Ior::Rgb { eta, k }
            }
            _ => {
                return Err(
                    e.error("give \"eta\" and \"k\" both as rgb (or numbers) or both as spectra")
                )
            }
        },
    })
}

/// Fails unless Mitsuba's `flip_invalid_normals` and
/// `use_shadowing_function` of `e`, where given, are true (the only way
/// waveglint tilts a frame).
fn always_on(e: &Element) -> Result<()> {
    for name in ["flip_invalid_normals", "use_shadowing_function"] {
        if !e.boolean_or(name, true)? {
            return Err(e.error_for(
                name,
                format!("{name} = false is not supported; waveglint always applies it"),
            ));
        }
    }
    Ok(())
}

/// An rgb or grey colour parameter with components in [0, ∞).
pub(super) fn colour(e: &Element, name: &str, default: f64) -> Result<DVec3> {
    let c = e.rgb(name)?.unwrap_or(DVec3::splat(default));
    if !(c.is_finite() && c.min_element() >= 0.0) {
        return Err(e.error_for(name, format!("{name} = {c} is not a non-negative colour")));
    }
    Ok(c)
}
