//! `<texture>` elements and the BSDF parameters that take them: a property,
//! a nested `<texture name="...">` or a `<ref name="..." id="..."/>` to a
//! top-level texture (the tables of [`crate::texture`]'s modules).

use std::sync::Arc;

use glam::DVec3;

use crate::error::Result;
use crate::scene::bsdf::colour;
use crate::scene::load::Builder;
use crate::scene::xml::Element;
use crate::texture::{
    Bitmap, BitmapImage, Checkerboard, FilterType, Texture, UvTransform, WrapMode,
};

/// Fails on a nested object of `e` that is not a texture for one of `names`.
pub(super) fn check_textures(e: &Element, names: &[&str]) -> Result<()> {
    for child in &e.children {
        let name = child.name.as_deref().unwrap_or("");
        if child.tag != "texture" {
            return Err(child.error(format!("is not allowed inside a {} bsdf", e.plugin)));
        }
        if !names.contains(&name) {
            return Err(child.error(format!(
                "a texture for \"{name}\", which is not a textured parameter of {}; expected one of: {}",
                e.plugin,
                names.join(", ")
            )));
        }
    }
    Ok(())
}

impl Builder {
    /// The nested texture of `e` for parameter `name`, if any; an error if
    /// there are two or a property of that name beside it.
    pub(super) fn nested_texture(&mut self, e: &Element, name: &str) -> Result<Option<Texture>> {
        let mut nested = e
            .children_tagged("texture")
            .filter(|c| c.name.as_deref() == Some(name));
        let Some(t) = nested.next() else {
            return Ok(None);
        };
        if let Some(second) = nested.next() {
            return Err(second.error(format!("a second texture for \"{name}\"")));
        }
        if let Some(p) = e.property(name) {
            return Err(t.error(format!(
                "\"{name}\" is also given as a property on line {}",
                p.line
            )));
        }
        Ok(Some(self.texture(t)?))
    }

    /// A colour parameter: a texture, or an rgb or grey property (non-negative),
    /// `default` grey when absent.
    pub(super) fn colour_texture(
        &mut self,
        e: &Element,
        name: &str,
        default: f64,
    ) -> Result<Texture> {
        Ok(match self.nested_texture(e, name)? {
            Some(t) => t,
            None => Texture::Constant(colour(e, name, default)?),
        })
    }

    /// A number parameter that may be a texture (its luminance), or None
    /// when absent.
    pub(super) fn float_texture(&mut self, e: &Element, name: &str) -> Result<Option<Texture>> {
        Ok(match self.nested_texture(e, name)? {
            Some(t) => Some(t),
            None => e.float(name)?.map(|v| Texture::Constant(DVec3::splat(v))),
        })
    }

    /// A `<texture>` element.
    pub(super) fn texture(&mut self, e: &Element) -> Result<Texture> {
        if let Some(child) = e.children.first() {
            return Err(child.error(format!("is not allowed inside a {} texture", e.plugin)));
        }
        let to_uv = UvTransform::from_mat4(e.transform("to_uv")?);
        Ok(match e.plugin.as_str() {
            "bitmap" => {
                e.check_known(&["filename", "filter_type", "wrap_mode", "raw", "to_uv"])?;
                let path = e
                    .path("filename")?
                    .ok_or_else(|| e.error("needs a \"filename\""))?;
                let raw = e.boolean_or("raw", false)?;
                let filter: FilterType = e
                    .string_or("filter_type", "bilinear")?
                    .parse()
                    .map_err(|m| e.error(m))?;
                let wrap: WrapMode = e
                    .string_or("wrap_mode", "repeat")?
                    .parse()
                    .map_err(|m| e.error(m))?;
                let key = (path.clone(), raw);
                let image = match self.bitmaps.get(&key) {
                    Some(image) => image.clone(),
                    None => {
                        let image = Arc::new(
                            BitmapImage::load(&path, raw)
                                .map_err(|m| e.error(format!("\"{}\" {m}", path.display())))?,
                        );
                        self.bitmaps.insert(key, image.clone());
                        image
                    }
                };
                Texture::Bitmap(Bitmap {
                    image,
                    filter,
                    wrap,
                    to_uv,
                })
            }
            "checkerboard" => {
                e.check_known(&["color0", "color1", "to_uv"])?;
                Texture::Checkerboard(Checkerboard {
                    color0: colour(e, "color0", 0.4)?,
                    color1: colour(e, "color1", 0.2)?,
                    to_uv,
                })
            }
            other => {
                return Err(e.error(format!(
                    "unknown texture type \"{other}\"; expected bitmap or checkerboard"
                )))
            }
        })
    }
}
