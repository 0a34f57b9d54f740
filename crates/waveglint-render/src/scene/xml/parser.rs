//! The parser of the scene XML (docs/scenes.md): resolves `<default>`s and
//! `$name` substitution, `<include>`s, `<ref>`s and `<transform>` ops into the
//! tree of [`Element`]s of `mod.rs`, each carrying its file and line.

use std::collections::HashMap;
use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use glam::{DMat4, DVec3};
use roxmltree::{Document, Node, NodeType};

use super::{base_dir, Element, Property, Spectrum, Value};
use crate::error::{Error, Result};
use crate::scene::transform;

/// Tags of the objects that may nest. Anything else that is neither a
/// property nor a format element is rejected, to catch typos.
const OBJECT_TAGS: &[&str] = &[
    "shape",
    "bsdf",
    "emitter",
    "sensor",
    "film",
    "sampler",
    "integrator",
    "heightfield",
    "texture",
    "rfilter",
];

/// The deepest an element may lie in its file (`<scene>` is at 1): scenes
/// nest a few levels, and the parser recurses, so a deeper file is refused
/// rather than allowed to overflow the stack.
const MAX_DEPTH: usize = 64;

/// Tags of the transform ops, only valid inside `<transform>`.
const OP_TAGS: &[&str] = &["translate", "rotate", "scale", "matrix", "lookat"];
/// [`parse_str`](super::parse_str), and the names of the `<default>`s declared.
pub(super) fn parse(
    text: &str,
    file: &Path,
    defaults: &[(String, String)],
) -> Result<(Element, std::collections::BTreeSet<String>)> {
    let mut parser = Parser {
        declared: std::collections::BTreeSet::new(),
        ids: HashMap::new(),
        // The top file need not exist on disk (parse_str); when it does, an
        // include of it is a cycle.
        include_stack: vec![std::fs::canonicalize(file).unwrap_or_else(|_| file.to_owned())],
        given: defaults.iter().cloned().collect(),
        used: Default::default(),
    };
    let vars = defaults.iter().cloned().collect();
    let file = Arc::new(file.to_owned());
    let mut root = None;
    parser.parse_document(text, file, vars, &mut |ctx, node| {
        let mut element = Element {
            tag: "scene".to_owned(),
            plugin: String::new(),
            id: None,
            name: None,
            file: ctx.file.clone(),
            line: ctx.line(node),
            properties: Vec::new(),
            children: Vec::new(),
        };
        ctx.check_attributes(node, &["version"])?;
        ctx.substituted_attributes(node)?;
        let result = ctx.parse_children(node, &mut element);
        root = Some(element);
        result
    })?;
    // A define that names nothing in the scene is a typo (`-D widht=32`).
    for (name, value) in defaults {
        if !parser.declared.contains(name) && !parser.used.borrow().contains(name) {
            let known: Vec<&str> = parser.declared.iter().map(String::as_str).collect();
            let known = if known.is_empty() {
                "none".to_owned()
            } else {
                known.join(", ")
            };
            return Err(Error::Define {
                define: format!("{name}={value}"),
                source: Box::new(Error::Invalid(format!(
                    "the scene has no <default name=\"{name}\"> and no \"${name}\"; its defaults are {known}"
                ))),
            });
        }
    }
    Ok((
        root.expect("parse_document calls back on success"),
        parser.declared,
    ))
}
/// How far an id has got: reserved at the start tag (so a `<ref>` inside the
/// element itself is caught) and filled in at the end.
enum IdState {
    Open,
    Done(Arc<Element>),
}

/// An id's state and where it was defined, for duplicate-id messages.
struct IdEntry {
    state: IdState,
    file: Arc<PathBuf>,
    line: u32,
}

/// State shared across a scene file and everything it includes.
struct Parser {
    /// The names of every `<default>` read, in any file.
    declared: std::collections::BTreeSet<String>,
    /// Ids are global across includes, as in Mitsuba.
    ids: HashMap<String, IdEntry>,
    /// Canonical paths of the files being parsed, outermost first.
    include_stack: Vec<PathBuf>,
    /// The caller's defines (`-D`), which no `<default>` replaces.
    given: HashMap<String, String>,
    /// The names substituted for a `$name` anywhere.
    used: std::cell::RefCell<std::collections::BTreeSet<String>>,
}

/// One file being parsed.
struct FileCtx<'p, 'a, 'input> {
    parser: &'p mut Parser,
    doc: &'a Document<'input>,
    file: Arc<PathBuf>,
    /// Byte offsets at which lines 2, 3, … start.
    line_starts: Vec<usize>,
    /// `$name` values: the caller's and including files' first, then this
    /// file's `<default>`s for names not set already.
    vars: HashMap<String, String>,
}

impl Parser {
    /// Parses `text` as a file whose root must be `<scene>`, collects its
    /// `<default>`s into `vars` and hands the root to `body`.
    fn parse_document(
        &mut self,
        text: &str,
        file: Arc<PathBuf>,
        vars: HashMap<String, String>,
        body: &mut dyn FnMut(&mut FileCtx, Node) -> Result<()>,
    ) -> Result<()> {
        let doc = Document::parse(text).map_err(|e| Error::Scene {
            file: file.as_ref().clone(),
            line: e.pos().row,
            message: format!("malformed XML: {e}"),
        })?;
        let line_starts = text
            .bytes()
            .enumerate()
            .filter(|&(_, b)| b == b'\n')
            .map(|(i, _)| i + 1)
            .collect();
        let mut ctx = FileCtx {
            parser: self,
            doc: &doc,
            file,
            line_starts,
            vars,
        };
        let root = doc.root_element();
        if root.tag_name().name() != "scene" {
            return Err(ctx.error(
                root,
                format_args!(
                    "the root element must be <scene>, found <{}>",
                    root.tag_name().name()
                ),
            ));
        }
        ctx.collect_defaults(root)?;
        body(&mut ctx, root)
    }
}

impl FileCtx<'_, '_, '_> {
    /// 1-based line of `node`'s start.
    fn line(&self, node: Node) -> u32 {
        self.line_at(node.range().start)
    }

    /// 1-based line of the byte `offset`; the same as roxmltree's
    /// `text_pos_at(offset).row` without rescanning the text each time.
    fn line_at(&self, offset: usize) -> u32 {
        (self.line_starts.partition_point(|&s| s <= offset) + 1) as u32
    }

    /// How `node` is named in messages: its tag with the attribute that
    /// identifies it (as written, before substitution).
    fn label(node: Node) -> String {
        let tag = node.tag_name().name();
        for key in ["type", "id", "name", "filename"] {
            if let Some(value) = node.attribute(key) {
                return format!("<{tag} {key}=\"{value}\">");
            }
        }
        format!("<{tag}>")
    }

    /// An [`Error::Scene`] at `node`, the message prefixed with its label.
    fn error(&self, node: Node, message: impl fmt::Display) -> Error {
        Error::Scene {
            file: self.file.as_ref().clone(),
            line: self.line(node),
            message: format!("{}: {message}", Self::label(node)),
        }
    }

    /// Rejects attributes not in `allowed`, so that typos do not pass.
    fn check_attributes(&self, node: Node, allowed: &[&str]) -> Result<()> {
        for attribute in node.attributes() {
            if !allowed.contains(&attribute.name()) {
                return Err(self.error(
                    node,
                    format_args!(
                        "unknown attribute \"{}\"; expected one of: {}",
                        attribute.name(),
                        allowed.join(", ")
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Substitutes every attribute of `node`, only to report an undefined
    /// `$name` in one that is otherwise unused (such as `version`).
    fn substituted_attributes(&self, node: Node) -> Result<()> {
        for attribute in node.attributes() {
            self.attribute(node, attribute.name())?;
        }
        Ok(())
    }

    /// The attribute `key` of `node` with `$name`s substituted.
    fn attribute(&self, node: Node, key: &str) -> Result<Option<String>> {
        let Some(raw) = node.attribute(key) else {
            return Ok(None);
        };
        let mut out = String::with_capacity(raw.len());
        let mut rest = raw;
        while let Some(dollar) = rest.find('$') {
            out.push_str(&rest[..dollar]);
            let after = &rest[dollar + 1..];
            let end = after
                .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
                .unwrap_or(after.len());
            let name = &after[..end];
            if name.is_empty() {
                // A lone `$` is just a character.
                out.push('$');
            } else {
                match self.vars.get(name) {
                    Some(value) => {
                        self.parser.used.borrow_mut().insert(name.to_owned());
                        out.push_str(value);
                    }
                    None => {
                        return Err(self.error(
                            node,
                            format_args!(
                                "undefined \"${name}\" in attribute {key}=\"{raw}\" (no <default name=\"{name}\"> and none given)"
                            ),
                        ));
                    }
                }
            }
            rest = &after[end..];
        }
        out.push_str(rest);
        Ok(Some(out))
    }

    /// The attribute `key` of `node`, substituted; an error when missing.
    fn required(&self, node: Node, key: &str) -> Result<String> {
        self.attribute(node, key)?
            .ok_or_else(|| self.error(node, format_args!("missing attribute \"{key}\"")))
    }

    /// `name=value` of the first caller's define that the raw attribute `key`
    /// of `node` substitutes (`-D` values are never replaced by a
    /// `<default>`, so a name the caller gave has the caller's value).
    fn define_in(&self, node: Node, key: &str) -> Option<String> {
        let raw = node.attribute(key)?;
        raw.split('$').skip(1).find_map(|after| {
            let end = after
                .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
                .unwrap_or(after.len());
            let name = &after[..end];
            self.parser
                .given
                .get(name)
                .map(|value| format!("{name}={value}"))
        })
    }

    /// Reads the `<default>`s among the root's children into `vars`. A
    /// `<default>` never replaces a value given by the caller or by an
    /// including file, as in Mitsuba.
    fn collect_defaults(&mut self, root: Node) -> Result<()> {
        let mut seen = HashMap::new();
        for node in root.children().filter(|n| n.tag_name().name() == "default") {
            self.check_attributes(node, &["name", "value"])?;
            let name = self.required(node, "name")?;
            let value = self.required(node, "value")?;
            if let Some(first) = seen.insert(name.clone(), self.line(node)) {
                return Err(self.error(
                    node,
                    format_args!("default \"{name}\" is already given on line {first}"),
                ));
            }
            self.parser.declared.insert(name.clone());
            self.vars.entry(name).or_insert(value);
        }
        Ok(())
    }

    /// Parses the children of `node` (the root, an object or an include)
    /// into `into`'s properties and nested objects.
    fn parse_children(&mut self, node: Node, into: &mut Element) -> Result<()> {
        let is_root = node == self.doc.root_element();
        for child in node.children() {
            match child.node_type() {
                NodeType::Element => {}
                NodeType::Text => {
                    reject_text(self, child)?;
                    continue;
                }
                _ => continue,
            }
            let tag = child.tag_name().name();
            match tag {
                // Already read by collect_defaults.
                "default" if is_root => {}
                "default" => {
                    return Err(self.error(child, "<default> is only allowed directly in <scene>"));
                }
                "integer" | "float" | "boolean" | "string" | "rgb" | "spectrum" | "point"
                | "vector" | "transform" => {
                    let property = self.property(child)?;
                    if let Some(first) = into.property(&property.name) {
                        return Err(self.error(
                            child,
                            format_args!(
                                "parameter \"{}\" is already given on line {}",
                                property.name, first.line
                            ),
                        ));
                    }
                    into.properties.push(property);
                }
                "ref" => {
                    let referenced = self.reference(child)?;
                    into.children.push(referenced);
                }
                "include" => self.include(child, into)?,
                _ if OBJECT_TAGS.contains(&tag) => {
                    let object = self.object(child)?;
                    into.children.push(object);
                }
                _ if OP_TAGS.contains(&tag) => {
                    return Err(
                        self.error(child, "transform ops are only allowed inside <transform>")
                    );
                }
                _ => {
                    return Err(self.error(
                        child,
                        format_args!(
                            "unknown element <{tag}>; expected a property (integer, float, boolean, string, rgb, spectrum, point, vector, transform), ref, include or an object ({})",
                            OBJECT_TAGS.join(", ")
                        ),
                    ));
                }
            }
        }
        Ok(())
    }

    /// A nested object, its id registered once it is complete.
    fn object(&mut self, node: Node) -> Result<Arc<Element>> {
        // Ancestors: the node itself up to the document's root node.
        if node.ancestors().count() > MAX_DEPTH + 1 {
            return Err(self.error(
                node,
                format_args!("is nested more than {MAX_DEPTH} elements deep"),
            ));
        }
        self.check_attributes(node, &["type", "id", "name"])?;
        let id = self.attribute(node, "id")?;
        if let Some(id) = &id {
            if let Some(first) = self.parser.ids.get(id) {
                return Err(self.error(
                    node,
                    format_args!(
                        "duplicate id \"{id}\" (first defined at {}:{})",
                        first.file.display(),
                        first.line
                    ),
                ));
            }
            let entry = IdEntry {
                state: IdState::Open,
                file: self.file.clone(),
                line: self.line(node),
            };
            self.parser.ids.insert(id.clone(), entry);
        }
        let mut element = Element {
            tag: node.tag_name().name().to_owned(),
            plugin: self.attribute(node, "type")?.unwrap_or_default(),
            id: id.clone(),
            name: self.attribute(node, "name")?,
            file: self.file.clone(),
            line: self.line(node),
            properties: Vec::new(),
            children: Vec::new(),
        };
        self.parse_children(node, &mut element)?;
        let element = Arc::new(element);
        if let Some(entry) = id.and_then(|id| self.parser.ids.get_mut(&id)) {
            entry.state = IdState::Done(element.clone());
        }
        Ok(element)
    }

    /// The element a `<ref>` names, renamed if the `<ref>` has a `name`.
    fn reference(&mut self, node: Node) -> Result<Arc<Element>> {
        self.check_attributes(node, &["id", "name"])?;
        let id = self.required(node, "id")?;
        let name = self.attribute(node, "name")?;
        reject_children(self, node)?;
        match self.parser.ids.get(&id).map(|entry| &entry.state) {
            None => Err(self.error(
                node,
                format_args!(
                    "unknown id \"{id}\" (ids must be defined before they are referenced)"
                ),
            )),
            Some(IdState::Open) => Err(self.error(
                node,
                format_args!("id \"{id}\" refers to an element that encloses this reference"),
            )),
            Some(IdState::Done(element)) => match name {
                Some(name) if element.name.as_deref() != Some(name.as_str()) => {
                    let mut renamed = element.as_ref().clone();
                    renamed.name = Some(name);
                    Ok(Arc::new(renamed))
                }
                _ => Ok(element.clone()),
            },
        }
    }

    /// Splices the children of the included file's `<scene>` into `into`.
    fn include(&mut self, node: Node, into: &mut Element) -> Result<()> {
        self.check_attributes(node, &["filename"])?;
        let filename = self.required(node, "filename")?;
        reject_children(self, node)?;
        let path = base_dir(&self.file).join(&filename);
        let unreadable = |e: std::io::Error| {
            self.error(
                node,
                format_args!("cannot read \"{}\": {e}", path.display()),
            )
        };
        let canonical = std::fs::canonicalize(&path).map_err(unreadable)?;
        if let Some(at) = self
            .parser
            .include_stack
            .iter()
            .position(|p| *p == canonical)
        {
            let chain: Vec<String> = self.parser.include_stack[at..]
                .iter()
                .chain(std::iter::once(&canonical))
                .map(|p| p.display().to_string())
                .collect();
            return Err(self.error(node, format_args!("include cycle: {}", chain.join(" -> "))));
        }
        let text = std::fs::read_to_string(&path).map_err(unreadable)?;
        let vars = self.vars.clone();
        self.parser.include_stack.push(canonical);
        let result = self
            .parser
            .parse_document(&text, Arc::new(path), vars, &mut |ctx, root| {
                ctx.check_attributes(root, &["version"])?;
                ctx.substituted_attributes(root)?;
                ctx.parse_children(root, into)
            });
        self.parser.include_stack.pop();
        result
    }

    /// A property element.
    fn property(&mut self, node: Node) -> Result<Property> {
        let tag = node.tag_name().name();
        let vector_like = matches!(tag, "point" | "vector");
        if tag == "transform" {
            self.check_attributes(node, &["name"])?;
        } else if vector_like {
            self.check_attributes(node, &["name", "value", "x", "y", "z"])?;
        } else {
            self.check_attributes(node, &["name", "value"])?;
        }
        let name = self.required(node, "name")?;
        let define = ["value", "x", "y", "z"]
            .iter()
            .find_map(|key| self.define_in(node, key));
        let value = match tag {
            "transform" => self.transform(node).map(Value::Transform),
            "point" => self.xyz(node, 0.0).map(Value::Point),
            "vector" => self.xyz(node, 0.0).map(Value::Vector),
            _ => {
                reject_children(self, node)?;
                let text = self.required(node, "value")?;
                self.scalar_value(node, tag, &text)
            }
        };
        // A value that does not parse blames the flag it came from.
        let value = value.map_err(|error| match &define {
            Some(define) => Error::Define {
                define: define.clone(),
                source: Box::new(error),
            },
            None => error,
        })?;
        if vector_like {
            reject_children(self, node)?;
        }
        Ok(Property {
            name,
            value,
            line: self.line(node),
            define,
        })
    }

    /// The value of an integer, float, boolean, string, rgb or spectrum
    /// property from its `value` text.
    fn scalar_value(&self, node: Node, tag: &str, text: &str) -> Result<Value> {
        let bad = |what: &str| self.error(node, format_args!("value \"{text}\" is not {what}"));
        Ok(match tag {
            "integer" => Value::Integer(text.trim().parse().map_err(|_| bad("an integer"))?),
            "float" => Value::Float(parse_float(text).ok_or_else(|| bad("a finite number"))?),
            "boolean" => match text.trim().to_ascii_lowercase().as_str() {
                "true" => Value::Boolean(true),
                "false" => Value::Boolean(false),
                _ => return Err(bad("a boolean (true or false)")),
            },
            "string" => Value::String(text.to_owned()),
            "rgb" => match parse_numbers(text).as_deref() {
                Some(&[grey]) => Value::Rgb(DVec3::splat(grey)),
                Some(&[r, g, b]) => Value::Rgb(DVec3::new(r, g, b)),
                _ => return Err(bad("1 or 3 numbers")),
            },
            "spectrum" => Value::Spectrum(self.spectrum(node, text)?),
            _ => unreachable!("scalar_value called for <{tag}>"),
        })
    }

    /// A spectrum's `value`: one number, or `wavelength:value` pairs with
    /// increasing wavelengths.
    fn spectrum(&self, node: Node, text: &str) -> Result<Spectrum> {
        if !text.contains(':') {
            return match parse_numbers(text).as_deref() {
                Some(&[value]) => Ok(Spectrum::Constant(value)),
                _ => Err(self.error(
                    node,
                    format_args!(
                        "value \"{text}\" is neither one number nor wavelength:value pairs"
                    ),
                )),
            };
        }
        let mut samples: Vec<(f64, f64)> = Vec::new();
        for pair in text.split(|c: char| c == ',' || c.is_whitespace()) {
            if pair.is_empty() {
                continue;
            }
            let parsed = pair
                .split_once(':')
                .and_then(|(w, v)| Some((parse_float(w)?, parse_float(v)?)));
            let Some((wavelength, value)) = parsed else {
                return Err(self.error(
                    node,
                    format_args!("\"{pair}\" in value \"{text}\" is not a wavelength:value pair"),
                ));
            };
            if let Some(&(previous, _)) = samples.last() {
                if wavelength <= previous {
                    return Err(self.error(
                        node,
                        format_args!(
                            "wavelengths must increase, but {wavelength} follows {previous}"
                        ),
                    ));
                }
            }
            samples.push((wavelength, value));
        }
        Ok(Spectrum::Samples(samples))
    }

    /// A vector from `value="x, y, z"` or from `x`, `y`, `z` attributes,
    /// each missing one `missing`.
    fn xyz(&self, node: Node, missing: f64) -> Result<DVec3> {
        let components = ["x", "y", "z"].map(|k| self.attribute(node, k));
        if let Some(text) = self.attribute(node, "value")? {
            if components.iter().any(|c| matches!(c, Ok(Some(_)))) {
                return Err(self.error(node, "give either value or x, y, z, not both"));
            }
            return match parse_numbers(&text).as_deref() {
                Some(&[x, y, z]) => Ok(DVec3::new(x, y, z)),
                _ => Err(self.error(node, format_args!("value \"{text}\" is not 3 numbers"))),
            };
        }
        let mut out = [missing; 3];
        for ((slot, key), component) in out.iter_mut().zip(["x", "y", "z"]).zip(components) {
            if let Some(text) = component? {
                *slot = parse_float(&text).ok_or_else(|| {
                    self.error(
                        node,
                        format_args!("{key}=\"{text}\" is not a finite number"),
                    )
                })?;
            }
        }
        Ok(DVec3::from_array(out))
    }

    /// A named 3-vector attribute of `<lookat>`.
    fn vector_attribute(&self, node: Node, key: &str) -> Result<DVec3> {
        let text = self.required(node, key)?;
        match parse_numbers(&text).as_deref() {
            Some(&[x, y, z]) => Ok(DVec3::new(x, y, z)),
            _ => Err(self.error(node, format_args!("{key}=\"{text}\" is not 3 numbers"))),
        }
    }

    /// The ops of a `<transform>`, composed in order (`M = op · M`).
    fn transform(&self, node: Node) -> Result<DMat4> {
        let mut m = DMat4::IDENTITY;
        for op in node.children() {
            match op.node_type() {
                NodeType::Element => {}
                NodeType::Text => {
                    reject_text(self, op)?;
                    continue;
                }
                _ => continue,
            }
            reject_children(self, op)?;
            let located = |message: String| self.error(op, message);
            let op_matrix = match op.tag_name().name() {
                "translate" => {
                    self.check_attributes(op, &["value", "x", "y", "z"])?;
                    transform::translate(self.xyz(op, 0.0)?)
                }
                "rotate" => {
                    self.check_attributes(op, &["value", "x", "y", "z", "angle"])?;
                    let axis = self.xyz(op, 0.0)?;
                    let angle = self.required(op, "angle")?;
                    let angle = parse_float(&angle).ok_or_else(|| {
                        self.error(op, format_args!("angle=\"{angle}\" is not a finite number"))
                    })?;
                    transform::rotate(axis, angle).map_err(located)?
                }
                "scale" => {
                    self.check_attributes(op, &["value", "x", "y", "z"])?;
                    let factors = match self.attribute(op, "value")? {
                        // One number scales uniformly; xyz handles the rest.
                        Some(text) if matches!(parse_numbers(&text).as_deref(), Some(&[_])) => {
                            DVec3::splat(parse_numbers(&text).unwrap()[0])
                        }
                        _ => self.xyz(op, 1.0)?,
                    };
                    transform::scale(factors)
                }
                "matrix" => {
                    self.check_attributes(op, &["value"])?;
                    let text = self.required(op, "value")?;
                    let values = parse_numbers(&text).ok_or_else(|| {
                        self.error(
                            op,
                            format_args!("value \"{text}\" is not a list of numbers"),
                        )
                    })?;
                    transform::matrix(&values).map_err(located)?
                }
                "lookat" => {
                    self.check_attributes(op, &["origin", "target", "up"])?;
                    let up = match self.attribute(op, "up")? {
                        Some(_) => self.vector_attribute(op, "up")?,
                        None => DVec3::ZERO,
                    };
                    transform::look_at(
                        self.vector_attribute(op, "origin")?,
                        self.vector_attribute(op, "target")?,
                        up,
                    )
                    .map_err(located)?
                }
                other => {
                    return Err(self.error(
                        op,
                        format_args!(
                            "unknown transform op <{other}>; expected one of: {}",
                            OP_TAGS.join(", ")
                        ),
                    ));
                }
            };
            m = op_matrix * m;
        }
        Ok(m)
    }
}

/// Fails on non-blank text, which the format has no use for.
fn reject_text(ctx: &FileCtx, node: Node) -> Result<()> {
    let text = node.text().unwrap_or_default().trim();
    if text.is_empty() {
        return Ok(());
    }
    // Report the line of the text itself, not of the blanks before it.
    let raw = &ctx.doc.input_text()[node.range()];
    let offset = node.range().start + (raw.len() - raw.trim_start().len());
    let parent = node.parent().map(FileCtx::label).unwrap_or_default();
    Err(Error::Scene {
        file: ctx.file.as_ref().clone(),
        line: ctx.line_at(offset),
        message: format!("{parent}: unexpected text \"{text}\""),
    })
}

/// Fails if an element that must be empty has element or text children.
fn reject_children(ctx: &FileCtx, node: Node) -> Result<()> {
    for child in node.children() {
        match child.node_type() {
            NodeType::Element => {
                return Err(ctx.error(
                    child,
                    format_args!("<{}> cannot contain elements", node.tag_name().name()),
                ));
            }
            NodeType::Text => reject_text(ctx, child)?,
            _ => {}
        }
    }
    Ok(())
}

/// A finite number, surrounding blanks allowed.
fn parse_float(text: &str) -> Option<f64> {
    text.trim().parse::<f64>().ok().filter(|v| v.is_finite())
}

/// Finite numbers separated by commas and/or whitespace.
fn parse_numbers(text: &str) -> Option<Vec<f64>> {
    text.split(|c: char| c == ',' || c.is_whitespace())
        .filter(|s| !s.is_empty())
        .map(parse_float)
        .collect()
}
