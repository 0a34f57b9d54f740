//! The `<bsdf>` elements: each plugin's parameters (the tables of
//! [`crate::bsdf`]'s modules) into a [`Material`], and the heightfields of
//! `wave` and `glint`.

use std::sync::Arc;

use glam::DVec3;
use waveglint::optics::{Metal, Model};
use waveglint::wave::{GaborKernel, WaveSettings};

use crate::bsdf::{
    Bsdf, Conductor, ConductorFresnel, Diffuse, Distribution, Glint, Ior, Material, Microfacet,
    Microgeometry, RoughConductor, Wave,
};
use crate::error::Result;
use crate::scene::heightfield;
use crate::scene::load::{positive, Builder, Key};
use crate::scene::texture::check_textures;
use crate::scene::xml::{Element, Spectrum};
use crate::texture::Texture;

impl Builder {
    /// The index of the material that `e` (a `bsdf`) describes, built once
    /// per element however many shapes refer to it.
    pub(super) fn material(&mut self, e: &Arc<Element>) -> Result<usize> {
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
                let distribution = match e.string_or("distribution", "beckmann")? {
                    "beckmann" => Distribution::Beckmann,
                    "ggx" => Distribution::Ggx,
                    other => {
                        return Err(e.error(format!(
                            "unknown distribution \"{other}\"; expected beckmann or ggx"
                        )))
                    }
                };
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
                    fresnel: fresnel(e, "Al", colour(e, "specular_reflectance", 1.0)?.into())?,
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
                    fresnel: fresnel(e, "Al", colour(e, "specular_reflectance", 1.0)?.into())?,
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

/// A conductor's Fresnel term from `material` or `eta` and `k`, times
/// `specular_reflectance`.
fn fresnel(
    e: &Element,
    default_material: &str,
    specular_reflectance: Texture,
) -> Result<ConductorFresnel> {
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
pub(super) fn colour(e: &Element, name: &str, default: f64) -> Result<DVec3> {
    let c = e.rgb(name)?.unwrap_or(DVec3::splat(default));
    if !(c.is_finite() && c.min_element() >= 0.0) {
        return Err(e.error(format!("{name} = {c} is not a non-negative colour")));
    }
    Ok(c)
}
