//! `Heightfield`: a shared [`waveglint::Heightfield`] (an `Arc`, so that
//! BRDFs made from it keep it alive without copying it).

use std::path::PathBuf;
use std::sync::Arc;

use numpy::ndarray::ArrayView2;
use numpy::{PyArray2, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use waveglint::heightfield::{self, HeightfieldFormat, Tile};
use waveglint::Heightfield;

use crate::errors::{invalid, to_py};

/// A periodic grid of heights in µm (the library's `Heightfield`).
#[pyclass(name = "Heightfield", module = "waveglint._waveglint", frozen)]
pub struct PyHeightfield {
    pub hf: Arc<Heightfield>,
}

#[pymethods]
impl PyHeightfield {
    /// From a C-contiguous float32 array of shape (rows, columns), copied.
    #[new]
    fn new(heights: PyReadonlyArray2<'_, f32>, texel: f64) -> PyResult<Self> {
        let [rows, cols] = [heights.shape()[0], heights.shape()[1]];
        let data = heights
            .as_slice()
            .map_err(|_| invalid("heights must be C-contiguous"))?
            .to_vec();
        let hf = Heightfield::new(cols, rows, texel, data).map_err(to_py)?;
        Ok(Self { hf: Arc::new(hf) })
    }

    /// A generated tile: `kind` and `params` as in
    /// `waveglint::heightfield::generate_named`.
    #[staticmethod]
    fn generate(
        py: Python<'_>,
        kind: &str,
        size: usize,
        texel: f64,
        seed: u64,
        params: Vec<(String, f64)>,
    ) -> PyResult<Self> {
        let tile = Tile {
            width: size,
            height: size,
            texel,
            seed,
        };
        let params: Vec<(&str, f64)> = params.iter().map(|(n, v)| (n.as_str(), *v)).collect();
        let hf = py
            .detach(|| heightfield::generate_named(kind, tile, &params))
            .map_err(to_py)?;
        Ok(Self { hf: Arc::new(hf) })
    }

    /// A heightfield file (EXR, 16-bit PNG, .npy, X3P, GSF).
    #[staticmethod]
    #[pyo3(signature = (path, texel=None, vertical_scale=1.0))]
    fn load(
        py: Python<'_>,
        path: PathBuf,
        texel: Option<f64>,
        vertical_scale: f64,
    ) -> PyResult<Self> {
        let hf = py
            .detach(|| Heightfield::load(&path, texel, vertical_scale))
            .map_err(to_py)?;
        Ok(Self { hf: Arc::new(hf) })
    }

    /// Writes the heightfield (format by extension), atomically; a `.png`
    /// (16-bit grey) needs `vertical_scale`, µm per unit, and only it takes one.
    #[pyo3(signature = (path, vertical_scale=None))]
    fn save(&self, py: Python<'_>, path: PathBuf, vertical_scale: Option<f64>) -> PyResult<()> {
        let png = HeightfieldFormat::from_path(&path).map_err(to_py)? == HeightfieldFormat::Png;
        match (png, vertical_scale) {
            (true, Some(scale)) => py.detach(|| self.hf.save_png16(&path, scale)),
            (false, None) => py.detach(|| self.hf.save(&path)),
            (true, None) => {
                return Err(invalid(format!(
                    "{}: a PNG needs vertical_scale= (µm per unit), or save as .exr, .npy, .x3p or .gsf",
                    path.display()
                )))
            }
            (false, Some(_)) => {
                return Err(invalid(format!(
                    "{}: vertical_scale applies to a .png only",
                    path.display()
                )))
            }
        }
        .map_err(to_py)
    }

    /// The heights as a read-only float32 array of shape (height, width),
    /// a view of this object's memory (no copy).
    #[getter]
    fn heights<'py>(slf: Bound<'py, Self>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let hf = &slf.get().hf;
        let view = ArrayView2::from_shape((hf.height(), hf.width()), hf.data())
            .map_err(|e| invalid(e.to_string()))?;
        // SAFETY: `slf` becomes the array's base object, so the heightfield
        // (behind an Arc this frozen object holds and never replaces) lives
        // as long as the array; its Vec is never resized or written.
        let array = unsafe { PyArray2::borrow_from_array(&view, slf.clone().into_any()) };
        let kwargs = PyDict::new(slf.py());
        kwargs.set_item("write", false)?;
        array.call_method("setflags", (), Some(&kwargs))?;
        Ok(array)
    }

    #[getter]
    fn width(&self) -> usize {
        self.hf.width()
    }
    #[getter]
    fn height(&self) -> usize {
        self.hf.height()
    }
    #[getter]
    fn texel(&self) -> f64 {
        self.hf.texel()
    }

    /// The statistics of `waveglint heightfield info`, as a dict.
    fn info<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = py.detach(|| self.hf.stats());
        let d = PyDict::new(py);
        d.set_item("width", s.width)?;
        d.set_item("height", s.height)?;
        d.set_item("texel", s.texel)?;
        d.set_item("min", s.min)?;
        d.set_item("max", s.max)?;
        d.set_item("mean", s.mean)?;
        d.set_item("rms_height", s.rms_height)?;
        d.set_item("rms_slope", (s.rms_slope[0], s.rms_slope[1]))?;
        d.set_item("rms_gradient", s.rms_gradient)?;
        d.set_item("max_slope", s.max_slope)?;
        Ok(d)
    }

    /// The statistics as `waveglint heightfield info` prints them.
    fn describe(&self, py: Python<'_>) -> String {
        py.detach(|| self.hf.stats().to_string())
    }
}

/// The parameters of the generator `kind`, besides size, texel and seed.
#[pyfunction]
pub fn generator_parameters(kind: &str) -> PyResult<Vec<&'static str>> {
    Ok(heightfield::generator_parameters(kind)
        .map_err(to_py)?
        .to_vec())
}
