//! `Scene`: a scene of waveglint's renderer, loaded and prepared once,
//! rendered tile by tile (`waveglint.distributed` sends the tiles to Dask
//! workers), and the assembly of the tiles into the frame
//! (`waveglint_render::parts`).

use std::path::PathBuf;
use std::sync::{Arc, Mutex};

use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray3, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use waveglint::optics::BinSpacing;
use waveglint_render::animation::Vary;
use waveglint_render::parts::{self, Part};
use waveglint_render::prepared::PreparedScene;
use waveglint_render::sampler::MAX_SAMPLE_COUNT;
use waveglint_render::{render_prepared, Image, Layer, RenderSettings, Wavelengths};

use crate::errors::{invalid, render_to_py as to_py};

/// The varied default of `vary` (`NAME=FROM:TO`, as `waveglint animate
/// --vary`) and its value in each of `frames` frames, as defines.
#[pyfunction]
pub fn animation_defines(vary: &str, frames: u32) -> PyResult<(String, Vec<String>)> {
    let max = waveglint_render::animation::MAX_FRAMES;
    if !(1..=max).contains(&frames) {
        return Err(invalid(format!(
            "an animation has 1 to {max} frames, not {frames}"
        )));
    }
    let v: Vary = vary.parse().map_err(to_py)?;
    let values = (0..frames)
        .map(|k| Vary::define_value(v.at(k, frames)))
        .collect();
    Ok((v.name, values))
}

/// Fails, as the command line does before its work, unless a frame can be
/// written at `out` (`.exr`) and its PNG at `png` (`.png`): their temporary
/// names are created and removed (`parts::check_outputs`).
#[pyfunction]
#[pyo3(signature = (out, png=None))]
pub fn check_outputs(out: PathBuf, png: Option<PathBuf>) -> PyResult<()> {
    parts::check_outputs(&out, png.as_deref()).map_err(to_py)
}

/// A loaded scene (the library's `waveglint_render::Scene`) and its
/// preparation for the last wavelengths and optics rendered, which the
/// following tiles with the same share.
#[pyclass(name = "Scene", module = "waveglint._waveglint", frozen)]
pub struct PyScene {
    /// Borrows `scene`; declared before it, so dropped before it.
    prepared: Mutex<Option<Arc<PreparedScene<'static>>>>,
    /// Boxed, so that its address never changes; never mutated.
    scene: Box<waveglint_render::Scene>,
}

impl PyScene {
    /// The scene prepared for `settings`, from the cache or made now.
    fn prepared(
        &self,
        settings: &RenderSettings,
    ) -> waveglint_render::Result<Arc<PreparedScene<'static>>> {
        let mut cache = self
            .prepared
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        if let Some(ps) = cache.as_ref() {
            if ps.wavelengths == settings.wavelengths && ps.optics == settings.optics {
                return Ok(Arc::clone(ps));
            }
        }
        // SAFETY: the scene lives in a Box this frozen object owns and never
        // moves, replaces or mutates, so the reference stays valid while the
        // object lives; the preparation that holds it is in `prepared`,
        // dropped before `scene`, and its clones live only within a call of
        // `render_tile`, on a borrowed `self`.
        let scene: &'static waveglint_render::Scene =
            unsafe { &*std::ptr::from_ref(self.scene.as_ref()) };
        let ps = Arc::new(PreparedScene::new(scene, settings)?);
        *cache = Some(Arc::clone(&ps));
        Ok(ps)
    }
}

#[pymethods]
impl PyScene {
    /// Loads `path` with `defines` overriding its `<default>`s (`-D`).
    #[new]
    fn new(py: Python<'_>, path: PathBuf, defines: Vec<(String, String)>) -> PyResult<Self> {
        let scene = py
            .detach(|| waveglint_render::Scene::load(&path, &defines))
            .map_err(to_py)?;
        Ok(Self {
            prepared: Mutex::new(None),
            scene: Box::new(scene),
        })
    }

    /// (width, height) of the frame.
    #[getter]
    fn frame(&self) -> (u32, u32) {
        (self.scene.film.width, self.scene.film.height)
    }

    /// Fails, with the library's sentence, unless the frame can be cut into
    /// `tiles` bands of rows.
    fn check_tiles(&self, tiles: u32) -> PyResult<()> {
        let frame = [self.scene.film.width, self.scene.film.height];
        parts::tile_crop(frame, tiles, 0).map(|_| ()).map_err(to_py)
    }

    /// The hash of what decides the scene's pixels.
    #[getter]
    fn key(&self) -> &str {
        &self.scene.key
    }

    /// Tile `tile` of `tiles` (bands of rows) with `settings` (see
    /// `render_settings`): (header attributes, rgb (h, w, 3) float32,
    /// [(layer, rgb)]).
    #[pyo3(signature = (tiles, tile, settings=None))]
    fn render_tile<'py>(
        &self,
        py: Python<'py>,
        tiles: u32,
        tile: u32,
        settings: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let settings = render_settings(settings)?;
        let frame = [self.scene.film.width, self.scene.film.height];
        let crop = parts::tile_crop(frame, tiles, tile).map_err(to_py)?;
        let part = Part {
            frame,
            crop,
            tile: Some([tile, tiles]),
            key: parts::render_key(&self.scene, &settings),
        };
        // Prepared and rendered without the GIL (a second thread waits for
        // the preparation on the cache's lock, not on the GIL).
        let image = py
            .detach(|| {
                let ps = self.prepared(&settings)?;
                render_prepared(&ps, &settings, Some(crop), &|_| {}).map(|(image, _)| image)
            })
            .map_err(to_py)?;
        let attributes = PyDict::new(py);
        for (name, value) in part.attributes() {
            attributes.set_item(name, value)?;
        }
        let (w, h) = (image.width as usize, image.height as usize);
        let array = |rgb: &[[f32; 3]]| {
            PyArray1::from_vec(py, rgb.iter().flatten().copied().collect()).reshape([h, w, 3])
        };
        let layers = image
            .layers
            .iter()
            .map(|l| Ok((l.name.clone(), array(&l.rgb)?)))
            .collect::<PyResult<Vec<_>>>()?;
        Ok((attributes, array(&image.rgb)?, layers)
            .into_pyobject(py)?
            .into_any())
    }
}

/// The render settings a dict gives with the render command's flags as keys
/// (`wavelength`, `samples`, `spacing`, `optics`, `spp`, `spp_indirect`,
/// `seed`, `passes`), each missing one at the command's default.
fn render_settings(d: Option<&Bound<'_, PyDict>>) -> PyResult<RenderSettings> {
    const KEYS: [&str; 8] = [
        "wavelength",
        "samples",
        "spacing",
        "optics",
        "spp",
        "spp_indirect",
        "seed",
        "passes",
    ];
    let get = |key: &str| -> Option<Bound<'_, PyAny>> {
        d.and_then(|d| d.get_item(key).ok().flatten())
            .filter(|v| !v.is_none())
    };
    if let Some(d) = d {
        for k in d.keys() {
            let k: String = k.extract()?;
            if !KEYS.contains(&k.as_str()) {
                return Err(invalid(format!(
                    "unknown render setting '{k}'; expected one of {}",
                    KEYS.join(", ")
                )));
            }
        }
    }
    let typed = |key: &str, e: PyErr| invalid(format!("render setting '{key}': {e}"));
    let wavelength: Option<f64> = get("wavelength")
        .map(|v| v.extract().map_err(|e| typed("wavelength", e)))
        .transpose()?;
    let count = |key: &str, default: Option<u32>| -> PyResult<Option<u32>> {
        match get(key) {
            None => Ok(default),
            Some(v) => match v.extract::<u32>() {
                Ok(n) if (1..=MAX_SAMPLE_COUNT).contains(&n) => Ok(Some(n)),
                _ => Err(invalid(format!(
                    "render setting {key} = {v}: expected a whole number from 1 to {MAX_SAMPLE_COUNT}"
                ))),
            },
        }
    };
    let text = |key: &str, default: &str| -> PyResult<String> {
        get(key).map_or(Ok(default.to_string()), |v| {
            v.extract().map_err(|e| typed(key, e))
        })
    };
    let spacing: BinSpacing = text("spacing", "wavenumber")?
        .parse()
        .map_err(crate::errors::to_py)?;
    let samples = count("samples", Some(8))?.unwrap_or(8) as usize;
    let wavelengths = Wavelengths::from_flags(wavelength, samples, spacing).map_err(to_py)?;
    wavelengths.validate().map_err(to_py)?;
    let seed: u64 = get("seed")
        .map(|v| v.extract().map_err(|e| typed("seed", e)))
        .transpose()?
        .unwrap_or(0);
    Ok(RenderSettings {
        wavelengths,
        optics: text("optics", "wave")?.parse().map_err(to_py)?,
        sample_count: count("spp", None)?,
        indirect_sample_count: count("spp_indirect", None)?,
        seed,
        passes: text("passes", "all")?.parse().map_err(to_py)?,
    })
}

/// Checks render settings as `Scene.render_tile` reads them.
#[pyfunction]
#[pyo3(signature = (settings=None))]
pub fn check_settings(settings: Option<&Bound<'_, PyDict>>) -> PyResult<()> {
    render_settings(settings).map(|_| ())
}

/// A part as `render_tile` returns it, labelled for messages.
type PyPart<'py> = (
    String,
    Bound<'py, PyDict>,
    PyReadonlyArray3<'py, f32>,
    Vec<(String, PyReadonlyArray3<'py, f32>)>,
);

/// Assembles parts (label, attributes, rgb, layers) into the frame and
/// writes it to `out` (EXR) and `png`, atomically; nothing is written when
/// the parts do not cover the frame exactly once or do not match.
#[pyfunction]
#[pyo3(signature = (parts, out, png=None, exposure=1.0))]
pub fn assemble(
    py: Python<'_>,
    parts: Vec<PyPart<'_>>,
    out: PathBuf,
    png: Option<PathBuf>,
    exposure: f64,
) -> PyResult<()> {
    let pixels = |a: &PyReadonlyArray3<'_, f32>, what: &str| -> PyResult<Vec<[f32; 3]>> {
        if a.shape()[2] != 3 {
            return Err(invalid(format!("{what} must have shape (h, w, 3)")));
        }
        let v = a
            .as_slice()
            .map_err(|_| invalid(format!("{what} must be C-contiguous")))?;
        Ok(v.chunks_exact(3).map(|p| [p[0], p[1], p[2]]).collect())
    };
    let mut all = Vec::with_capacity(parts.len());
    for (label, attributes, rgb, layers) in &parts {
        let file = PathBuf::from(label);
        let part = Part::from_attributes(&file, |name| {
            attributes
                .get_item(name)
                .ok()
                .flatten()
                .and_then(|v| v.extract::<String>().ok())
        })
        .map_err(to_py)?;
        let image = Image {
            width: rgb.shape()[1] as u32,
            height: rgb.shape()[0] as u32,
            rgb: pixels(rgb, label)?,
            layers: layers
                .iter()
                .map(|(name, a)| {
                    Ok(Layer {
                        name: name.clone(),
                        rgb: pixels(a, label)?,
                    })
                })
                .collect::<PyResult<_>>()?,
        };
        all.push((file, part, image));
    }
    py.detach(|| -> waveglint_render::Result<()> {
        let frame = parts::assemble(&all)?;
        parts::write_assembled(&out, png.as_deref(), exposure, &frame, &all)
    })
    .map_err(to_py)
}
