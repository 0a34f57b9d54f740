//! The Mitsuba-3-style scene XML subset: the tree of [`Element`]s and typed
//! access to their properties (here), and the parser that builds it
//! (`parser.rs`).
//!
//! Parsing resolves everything that is about the file format rather than the
//! scene — `<default>`s and `$name` substitution, `<include>`s, `<ref>`s and
//! `<transform>` ops — so that the scene builder only sees objects with typed
//! properties and nested objects, each carrying its file and line for errors.

use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use glam::{DMat4, DVec3};

use crate::error::{Error, Result};

/// The value of a property.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// `<integer>`.
    Integer(i64),
    /// `<float>`.
    Float(f64),
    /// `<boolean>`.
    Boolean(bool),
    /// `<string>`.
    String(String),
    /// `<rgb>`; a single number is stored as grey.
    Rgb(DVec3),
    /// `<spectrum>`.
    Spectrum(Spectrum),
    /// `<point>`.
    Point(DVec3),
    /// `<vector>`.
    Vector(DVec3),
    /// `<transform>`, its ops already composed.
    Transform(DMat4),
}

/// A function of wavelength, as given by `<spectrum>`.
#[derive(Debug, Clone, PartialEq)]
pub enum Spectrum {
    /// The same value at every wavelength.
    Constant(f64),
    /// (wavelength nm, value) pairs, increasing
    Samples(Vec<(f64, f64)>),
}

impl Spectrum {
    /// The value at `wavelength_nm`: interpolated linearly between samples
    /// and held constant beyond the first and last one.
    pub fn eval(&self, wavelength_nm: f64) -> f64 {
        match self {
            Spectrum::Constant(value) => *value,
            Spectrum::Samples(samples) => {
                let (Some(first), Some(last)) = (samples.first(), samples.last()) else {
                    return 0.0;
                };
                if wavelength_nm <= first.0 {
                    return first.1;
                }
                if wavelength_nm >= last.0 {
                    return last.1;
                }
                // First sample strictly above; the range checks above keep
                // it in 1..len.
                let upper = samples.partition_point(|&(w, _)| w <= wavelength_nm);
                let (w0, v0) = samples[upper - 1];
                let (w1, v1) = samples[upper];
                let t = (wavelength_nm - w0) / (w1 - w0);
                v0 + t * (v1 - v0)
            }
        }
    }
}

/// A named property of an object, with the line it was written on.
#[derive(Debug, Clone, PartialEq)]
pub struct Property {
    /// The `name` attribute.
    pub name: String,
    /// The parsed value.
    pub value: Value,
    /// 1-based line of the property's element.
    pub line: u32,
    /// `name=value` of the caller's define (`-D`) that its value came from
    /// through a `$name`, if any, so that a bad value blames the flag.
    pub define: Option<String>,
}

/// An object of the scene (or the `<scene>` root itself): its plugin, its
/// properties and the objects nested in it.
#[derive(Debug, Clone, PartialEq)]
pub struct Element {
    /// The tag: "scene", "shape", "bsdf", "emitter", "sensor", "film",
    /// "sampler", "integrator", "heightfield", "texture" or "rfilter".
    pub tag: String,
    /// The `type` attribute, "" if none.
    pub plugin: String,
    /// The `id` attribute.
    pub id: Option<String>,
    /// The `name` attribute (nested objects may have one; on a `<ref>` it
    /// replaces the referenced element's).
    pub name: Option<String>,
    /// The file this element was read from (included files have their own).
    pub file: Arc<PathBuf>,
    /// 1-based line of the element's start tag.
    pub line: u32,
    /// The properties, in the order written (those of included files spliced
    /// in at the `<include>`).
    pub properties: Vec<Property>,
    /// Nested objects, with `<ref>` already resolved to the referenced
    /// element (shared, not copied, unless the `<ref>` renames it).
    pub children: Vec<Arc<Element>>,
}

mod parser;

/// Reads and parses the scene file at `path`, whose root must be `<scene>`.
/// `defaults` override the file's `<default>` values (like `mitsuba -D
/// name=value`).
pub fn parse_file(path: &Path, defaults: &[(String, String)]) -> Result<Element> {
    let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
        path: path.to_owned(),
        source,
    })?;
    parse_str(&text, path, defaults)
}

/// Parses scene XML from `text`. `file` names it in messages and is what
/// relative paths and includes are resolved against; `defaults` override the
/// `<default>` values.
pub fn parse_str(text: &str, file: &Path, defaults: &[(String, String)]) -> Result<Element> {
    parser::parse(text, file, defaults).map(|(root, _)| root)
}

/// The names of the `<default>`s that the scene file at `path` and the
/// files it includes declare, sorted (the names `-D` and `animate --vary`
/// can set), after parsing it with `defaults` as [`parse_file`] does.
pub fn default_names(path: &Path, defaults: &[(String, String)]) -> Result<Vec<String>> {
    let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
        path: path.to_owned(),
        source,
    })?;
    parser::parse(&text, path, defaults).map(|(_, names)| names.into_iter().collect())
}
impl Element {
    /// An [`Error::Scene`] at this element's start tag, the message prefixed
    /// with `<tag type="plugin">: `.
    pub fn error(&self, message: impl fmt::Display) -> Error {
        self.error_at(self.line, message)
    }

    /// [`Element::error`] about the property `name`; when its value came
    /// from a caller's define (`-D name=value`), an [`Error::Define`] that
    /// names the define first.
    pub fn error_for(&self, name: &str, message: impl fmt::Display) -> Error {
        blame(self.property(name), self.error(message))
    }

    /// Like [`Element::error`] but at `line` (that of one of its properties).
    fn error_at(&self, line: u32, message: impl fmt::Display) -> Error {
        let label = if self.plugin.is_empty() {
            format!("<{}>", self.tag)
        } else {
            format!("<{} type=\"{}\">", self.tag, self.plugin)
        };
        Error::Scene {
            file: self.file.as_ref().clone(),
            line,
            message: format!("{label}: {message}"),
        }
    }

    /// An error at `property`'s line saying it is not of the `expected` kind.
    fn wrong_type(&self, property: &Property, expected: &str) -> Error {
        let error = self.error_at(
            property.line,
            format_args!(
                "parameter \"{}\" must be {expected}, found {}",
                property.name,
                describe(&property.value)
            ),
        );
        blame(Some(property), error)
    }

    /// The property called `name`, if any.
    pub fn property(&self, name: &str) -> Option<&Property> {
        self.properties.iter().find(|p| p.name == name)
    }

    /// A float property; an integer is accepted too.
    pub fn float(&self, name: &str) -> Result<Option<f64>> {
        let Some(p) = self.property(name) else {
            return Ok(None);
        };
        match p.value {
            Value::Float(v) => Ok(Some(v)),
            Value::Integer(v) => Ok(Some(v as f64)),
            _ => Err(self.wrong_type(p, "a float")),
        }
    }

    /// A float property, or `default` when absent.
    pub fn float_or(&self, name: &str, default: f64) -> Result<f64> {
        Ok(self.float(name)?.unwrap_or(default))
    }

    /// An integer property, or `default` when absent.
    pub fn integer_or(&self, name: &str, default: i64) -> Result<i64> {
        match self.property(name) {
            None => Ok(default),
            Some(Property {
                value: Value::Integer(v),
                ..
            }) => Ok(*v),
            Some(p) => Err(self.wrong_type(p, "an integer")),
        }
    }

    /// A boolean property, or `default` when absent.
    pub fn boolean_or(&self, name: &str, default: bool) -> Result<bool> {
        match self.property(name) {
            None => Ok(default),
            Some(Property {
                value: Value::Boolean(v),
                ..
            }) => Ok(*v),
            Some(p) => Err(self.wrong_type(p, "a boolean")),
        }
    }

    /// A string property.
    pub fn string(&self, name: &str) -> Result<Option<&str>> {
        match self.property(name) {
            None => Ok(None),
            Some(Property {
                value: Value::String(v),
                ..
            }) => Ok(Some(v)),
            Some(p) => Err(self.wrong_type(p, "a string")),
        }
    }

    /// A string property, or `default` when absent.
    pub fn string_or<'a>(&'a self, name: &str, default: &'a str) -> Result<&'a str> {
        Ok(self.string(name)?.unwrap_or(default))
    }

    /// A colour: an `<rgb>`, or a float, integer or constant spectrum taken
    /// as grey.
    pub fn rgb(&self, name: &str) -> Result<Option<DVec3>> {
        let Some(p) = self.property(name) else {
            return Ok(None);
        };
        match p.value {
            Value::Rgb(v) => Ok(Some(v)),
            Value::Float(v) | Value::Spectrum(Spectrum::Constant(v)) => Ok(Some(DVec3::splat(v))),
            Value::Integer(v) => Ok(Some(DVec3::splat(v as f64))),
            _ => Err(self.wrong_type(p, "an rgb colour")),
        }
    }

    /// A spectrum: a `<spectrum>`, or a float or integer taken as constant.
    pub fn spectrum(&self, name: &str) -> Result<Option<Spectrum>> {
        let Some(p) = self.property(name) else {
            return Ok(None);
        };
        match &p.value {
            Value::Spectrum(s) => Ok(Some(s.clone())),
            Value::Float(v) => Ok(Some(Spectrum::Constant(*v))),
            Value::Integer(v) => Ok(Some(Spectrum::Constant(*v as f64))),
            _ => Err(self.wrong_type(p, "a spectrum")),
        }
    }

    /// A `<point>` property, or `default` when absent.
    pub fn point_or(&self, name: &str, default: DVec3) -> Result<DVec3> {
        match self.property(name) {
            None => Ok(default),
            Some(Property {
                value: Value::Point(v),
                ..
            }) => Ok(*v),
            Some(p) => Err(self.wrong_type(p, "a point")),
        }
    }

    /// A `<vector>` property, or `default` when absent.
    pub fn vector_or(&self, name: &str, default: DVec3) -> Result<DVec3> {
        match self.property(name) {
            None => Ok(default),
            Some(Property {
                value: Value::Vector(v),
                ..
            }) => Ok(*v),
            Some(p) => Err(self.wrong_type(p, "a vector")),
        }
    }

    /// A `<transform>` property; the identity when absent.
    pub fn transform(&self, name: &str) -> Result<DMat4> {
        match self.property(name) {
            None => Ok(DMat4::IDENTITY),
            Some(Property {
                value: Value::Transform(m),
                ..
            }) => Ok(*m),
            Some(p) => Err(self.wrong_type(p, "a transform")),
        }
    }

    /// A string property taken as a path, resolved relative to the directory
    /// of the file this element was read from (absolute paths stay).
    pub fn path(&self, name: &str) -> Result<Option<PathBuf>> {
        Ok(self.string(name)?.map(|s| base_dir(&self.file).join(s)))
    }

    /// The nested objects with tag `tag`, in order.
    pub fn children_tagged<'a>(
        &'a self,
        tag: &'a str,
    ) -> impl Iterator<Item = &'a Arc<Element>> + 'a {
        self.children.iter().filter(move |c| c.tag == tag)
    }

    /// Fails, naming it, on the first property whose name is not in `known`,
    /// so that a misspelt parameter is not silently ignored.
    pub fn check_known(&self, known: &[&str]) -> Result<()> {
        match self
            .properties
            .iter()
            .find(|p| !known.contains(&p.name.as_str()))
        {
            None => Ok(()),
            Some(p) => Err(self.error_at(
                p.line,
                format_args!(
                    "unknown parameter \"{}\"; expected one of: {}",
                    p.name,
                    known.join(", ")
                ),
            )),
        }
    }
}

/// `error`, or, when `property`'s value came from a caller's define, an
/// [`Error::Define`] naming the define and holding `error`.
fn blame(property: Option<&Property>, error: Error) -> Error {
    match property.and_then(|p| p.define.clone()) {
        Some(define) => Error::Define {
            define,
            source: Box::new(error),
        },
        None => error,
    }
}

/// A value as an error message quotes it: its kind and, where short, itself.
fn describe(value: &Value) -> String {
    match value {
        Value::Integer(v) => format!("integer {v}"),
        Value::Float(v) => format!("float {v}"),
        Value::Boolean(v) => format!("boolean {v}"),
        Value::String(v) => format!("string \"{v}\""),
        Value::Rgb(v) => format!("rgb ({}, {}, {})", v.x, v.y, v.z),
        Value::Spectrum(Spectrum::Constant(v)) => format!("spectrum {v}"),
        Value::Spectrum(Spectrum::Samples(_)) => "sampled spectrum".to_owned(),
        Value::Point(v) => format!("point ({}, {}, {})", v.x, v.y, v.z),
        Value::Vector(v) => format!("vector ({}, {}, {})", v.x, v.y, v.z),
        Value::Transform(_) => "transform".to_owned(),
    }
}

/// The directory relative paths in `file` are resolved against.
fn base_dir(file: &Path) -> &Path {
    file.parent().unwrap_or(Path::new(""))
}
