//! `WaveBrdf` and `GeometricBrdf`: the library's BRDFs over a shared
//! heightfield (`WaveBrdf<'static>` holds the `Arc`), evaluated in batches
//! with the GIL released.

use std::sync::{Arc, OnceLock};

use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyAny, PyDict};
use waveglint::geometric::{GeometricBrdf, GeometricSettings};
use waveglint::lobe::{Lobe, LobeGrid};
use waveglint::optics::{BinSpacing, Direction, Model, SpectralSampling};
use waveglint::wave::accuracy::{self, Plan, Roughness, MAX_SUBDIVISION};
use waveglint::wave::{
    check_wavelength, GaborKernel, KernelLobe, Optics, Query, WaveBrdf, WaveSettings,
};
use waveglint::Heightfield;

use crate::arrays::{directions, points, rows, values};
use crate::errors::{invalid, to_py};
use crate::heightfield::PyHeightfield;

/// The wave-optics BRDF of a heightfield (the library's `WaveBrdf`).
#[pyclass(name = "WaveBrdf", module = "waveglint._waveglint", frozen)]
pub struct PyWaveBrdf {
    hf: Arc<Heightfield>,
    brdf: WaveBrdf<'static>,
    subdivide: usize,
    /// What `subdivide = "auto"` chose ([`accuracy::plan`]).
    plan: Option<Plan>,
    /// The Gaussian lobe of the kernels, built on first use (sampling).
    kernels: OnceLock<Result<KernelLobe<'static>, String>>,
}

#[pymethods]
impl PyWaveBrdf {
    /// `subdivide` None: the kernels and position cut of [`accuracy::plan`]
    /// for `accuracy` per cent at wavelengths down to `shortest_wavelength`
    /// µm (`subdivide = "auto"` in Python).
    #[new]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        hf: &PyHeightfield,
        model: &str,
        coherence: f64,
        subdivide: Option<usize>,
        kernel: &str,
        accuracy: Option<f64>,
        shortest_wavelength: f64,
    ) -> PyResult<Self> {
        let mut settings = WaveSettings {
            model: model.parse::<Model>().map_err(to_py)?,
            coherence,
            kernel: kernel.parse::<GaborKernel>().map_err(to_py)?,
            ..WaveSettings::default()
        };
        let (subdivide, plan) = match (subdivide, accuracy) {
            (Some(n), None) if (1..=MAX_SUBDIVISION).contains(&n) => (n, None),
            (Some(n), None) => {
                return Err(invalid(format!(
                    "subdivide = {n} is not within 1 to {MAX_SUBDIVISION}"
                )))
            }
            (Some(_), Some(_)) => {
                return Err(invalid("accuracy applies to subdivide = \"auto\" only"))
            }
            (None, percent) => {
                let target =
                    accuracy::target_from_percent(percent.unwrap_or(1.0)).map_err(to_py)?;
                settings.validate().map_err(to_py)?;
                let roughness = py.detach(|| Roughness::of(&hf.hf));
                let p = accuracy::plan(&roughness, &settings, shortest_wavelength, target)
                    .map_err(to_py)?;
                settings.position_cut = p.position_cut;
                (p.subdivide, Some(p))
            }
        };
        let hf = Arc::clone(&hf.hf);
        let shared = Arc::clone(&hf);
        let brdf = py
            .detach(|| WaveBrdf::subdivided(shared, settings, subdivide))
            .map_err(to_py)?;
        Ok(Self {
            hf,
            brdf,
            subdivide,
            plan,
            kernels: OnceLock::new(),
        })
    }

    /// The heightfield (shared, not copied).
    #[getter]
    fn heightfield(&self) -> PyHeightfield {
        PyHeightfield {
            hf: Arc::clone(&self.hf),
        }
    }
    #[getter]
    fn model(&self) -> &'static str {
        self.brdf.settings().model.name()
    }
    #[getter]
    fn coherence(&self) -> f64 {
        self.brdf.settings().coherence
    }
    #[getter]
    fn kernel(&self) -> &'static str {
        self.brdf.settings().kernel.name()
    }
    #[getter]
    fn subdivide(&self) -> usize {
        self.subdivide
    }
    #[getter]
    fn position_cut(&self) -> f64 {
        self.brdf.settings().position_cut
    }
    /// What `subdivide = "auto"` chose and predicts, None for a fixed count.
    #[getter]
    fn plan<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Some(p) = &self.plan else {
            return Ok(None);
        };
        let d = PyDict::new(py);
        d.set_item("subdivide", p.subdivide)?;
        d.set_item("position_cut", p.position_cut)?;
        d.set_item("shortest_wavelength", p.lambda_min)?;
        d.set_item("predicted", p.predicted.total)?;
        d.set_item("predicted_kernels", p.predicted.kernels)?;
        d.set_item("predicted_cut", p.predicted.cut)?;
        Ok(Some(d))
    }

    /// f_r (1/sr) of N queries at K wavelengths, (N, K): x_c (N, 2) in µm,
    /// ω_i and ω_o as (N, 2) projections or (N, 3) vectors (`arrays::directions`),
    /// through `WaveBrdf::eval_batch`.
    fn eval<'py>(
        &self,
        py: Python<'py>,
        centers: PyReadonlyArray2<'py, f64>,
        incident: PyReadonlyArray2<'py, f64>,
        outgoing: PyReadonlyArray2<'py, f64>,
        wavelengths: PyReadonlyArray1<'py, f64>,
        optics: &str,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let optics: Optics = optics.parse().map_err(to_py)?;
        let (c, wi, wo) = batch(&centers, &incident, &outgoing)?;
        let lambdas = values(&wavelengths, "wavelengths")?.to_vec();
        let k = lambdas.len();
        let f = py
            .detach(|| {
                let queries: Vec<Query> = c
                    .iter()
                    .zip(&wi)
                    .zip(&wo)
                    .flat_map(|((&center, &incident), &outgoing)| {
                        lambdas.iter().map(move |&wavelength| Query {
                            center,
                            incident,
                            outgoing,
                            wavelength,
                        })
                    })
                    .collect();
                self.brdf.eval_batch(optics, &queries)
            })
            .map_err(to_py)?;
        PyArray1::from_vec(py, f).reshape([c.len(), k])
    }

    /// The lobe image over ω_o: (N, N) at one wavelength, or the linear
    /// sRGB (N, N, 3) of `bins` wavelength bins.
    #[allow(clippy::too_many_arguments)] // the Python method's keywords
    fn lobe<'py>(
        &self,
        py: Python<'py>,
        incident: (f64, f64),
        center: Option<(f64, f64)>,
        resolution: usize,
        wavelength: f64,
        bins: Option<usize>,
        window: Option<(f64, f64, f64)>,
        optics: Option<&str>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let wi = Direction::from_xy(incident.0, incident.1).map_err(to_py)?;
        let mut b = Lobe::of(&self.brdf, wi)
            .resolution(resolution)
            .wavelength(wavelength);
        if let Some((x, y)) = center {
            b = b.center([x, y]);
        }
        if let Some(n) = bins {
            // The command line's bins (equal in 1/λ), as `spectral_wavelengths`.
            let sampling =
                SpectralSampling::with_spacing(n, BinSpacing::default()).map_err(to_py)?;
            b = b.spectral(sampling);
        }
        if let Some((x, y, half)) = window {
            b = b.window([x, y], half);
        }
        if let Some(o) = optics {
            b = b.optics(o.parse().map_err(to_py)?);
        }
        let lobe = py.detach(|| b.compute()).map_err(to_py)?;
        image(py, lobe)
    }

    /// The density p(ψ̄) (1/sr) of the kernels' Gaussian lobe at x_c for
    /// the pairs (ω_i, ω_o), (N,): what `sample_kernels` draws from (per
    /// solid angle of ω_i, times cos θ_i).
    fn kernel_lobe<'py>(
        &self,
        py: Python<'py>,
        centers: PyReadonlyArray2<'py, f64>,
        incident: PyReadonlyArray2<'py, f64>,
        outgoing: PyReadonlyArray2<'py, f64>,
        wavelength: f64,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        check_wavelength(wavelength).map_err(to_py)?;
        let (c, wi, wo) = batch(&centers, &incident, &outgoing)?;
        let f = py.detach(|| -> PyResult<Vec<f64>> {
            let lobe = self.kernels()?;
            Ok(c.iter()
                .zip(&wi)
                .zip(&wo)
                .map(|((&c, &wi), &wo)| lobe.density(c, wo, wi, wavelength))
                .collect())
        })?;
        Ok(PyArray1::from_vec(py, f))
    }

    /// ω_i (N, 3) drawn from the kernels' Gaussian lobe for each ω_o and
    /// four uniform numbers u (N, 4) in [0, 1); rows of zeros where no
    /// direction is drawn (below the horizon).
    fn sample_kernels<'py>(
        &self,
        py: Python<'py>,
        centers: PyReadonlyArray2<'py, f64>,
        outgoing: PyReadonlyArray2<'py, f64>,
        u: PyReadonlyArray2<'py, f64>,
        wavelength: f64,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        check_wavelength(wavelength).map_err(to_py)?;
        let c = points(rows(&centers, 2, "centers")?);
        let wo = directions(&outgoing, "outgoing")?;
        let u = rows(&u, 4, "u")?;
        if c.len() != wo.len() || u.len() != 4 * c.len() {
            return Err(invalid("centers, outgoing and u must have the same length"));
        }
        if let Some(v) = u.iter().find(|v| !(0.0..1.0).contains(*v)) {
            return Err(invalid(format!("u must lie in [0, 1), not {v}")));
        }
        let out = py.detach(|| -> PyResult<Vec<f64>> {
            let lobe = self.kernels()?;
            Ok(c.iter()
                .zip(&wo)
                .zip(u.chunks_exact(4))
                .flat_map(|((&c, &wo), u)| {
                    let u = [u[0], u[1], u[2], u[3]];
                    match lobe.sample(c, wo, wavelength, u) {
                        Some(d) if d.z > 0.0 => [d.x, d.y, d.z],
                        _ => [0.0; 3],
                    }
                })
                .collect())
        })?;
        PyArray1::from_vec(py, out).reshape([c.len(), 3])
    }
}

impl PyWaveBrdf {
    fn kernels(&self) -> PyResult<&KernelLobe<'static>> {
        self.kernels
            .get_or_init(|| {
                KernelLobe::new(Arc::clone(&self.hf), *self.brdf.settings())
                    .map_err(|e| e.to_string())
            })
            .as_ref()
            .map_err(|e| invalid(e.clone()))
    }
}

/// The geometric-optics BRDF of a heightfield (Yan et al. 2016; the
/// library's `GeometricBrdf`).
#[pyclass(name = "GeometricBrdf", module = "waveglint._waveglint", frozen)]
pub struct PyGeometricBrdf {
    hf: Arc<Heightfield>,
    brdf: GeometricBrdf<'static>,
}

#[pymethods]
impl PyGeometricBrdf {
    /// The footprint and blur that match a wave BRDF of coherence σ_c at
    /// `wavelength` (`GeometricSettings::matching_wave`), or `roughness` σ_r.
    #[new]
    fn new(
        py: Python<'_>,
        hf: &PyHeightfield,
        coherence: f64,
        wavelength: f64,
        roughness: Option<f64>,
    ) -> PyResult<Self> {
        let mut settings = GeometricSettings::matching_wave(coherence, wavelength);
        if let Some(r) = roughness {
            settings.roughness = r;
        }
        let hf = Arc::clone(&hf.hf);
        let shared = Arc::clone(&hf);
        let brdf = py
            .detach(|| GeometricBrdf::new(shared, settings))
            .map_err(to_py)?;
        Ok(Self { hf, brdf })
    }

    #[getter]
    fn heightfield(&self) -> PyHeightfield {
        PyHeightfield {
            hf: Arc::clone(&self.hf),
        }
    }

    /// f_r (1/sr) of N queries, (N,).
    fn eval<'py>(
        &self,
        py: Python<'py>,
        centers: PyReadonlyArray2<'py, f64>,
        incident: PyReadonlyArray2<'py, f64>,
        outgoing: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        use rayon::prelude::*;
        let (c, wi, wo) = batch(&centers, &incident, &outgoing)?;
        let f = py.detach(|| {
            (0..c.len())
                .into_par_iter()
                .map(|i| self.brdf.eval(c[i], wi[i], wo[i]))
                .collect::<Vec<f64>>()
        });
        Ok(PyArray1::from_vec(py, f))
    }

    /// The lobe image over ω_o, (N, N).
    fn lobe<'py>(
        &self,
        py: Python<'py>,
        incident: (f64, f64),
        center: Option<(f64, f64)>,
        resolution: usize,
        window: Option<(f64, f64, f64)>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let wi = Direction::from_xy(incident.0, incident.1).map_err(to_py)?;
        let center = center.map_or(self.hf.middle(), |(x, y)| [x, y]);
        let mut grid = LobeGrid::full(resolution);
        if let Some((x, y, half)) = window {
            (grid.center, grid.half_width) = ([x, y], half);
        }
        let lobe = py
            .detach(|| self.brdf.lobe(center, wi, grid))
            .map_err(to_py)?;
        image(py, lobe)
    }
}

/// The x_c, ω_i and ω_o of a batch's queries.
type Batch = (Vec<[f64; 2]>, Vec<Direction>, Vec<Direction>);

/// The x_c, ω_i and ω_o of a batch, checked to have one row each.
fn batch(
    centers: &PyReadonlyArray2<'_, f64>,
    incident: &PyReadonlyArray2<'_, f64>,
    outgoing: &PyReadonlyArray2<'_, f64>,
) -> PyResult<Batch> {
    let c = points(rows(centers, 2, "centers")?);
    let wi = directions(incident, "incident")?;
    let wo = directions(outgoing, "outgoing")?;
    if c.len() != wi.len() || c.len() != wo.len() {
        return Err(invalid(
            "centers, incident and outgoing must have the same number of rows",
        ));
    }
    if let Some(p) = c.iter().find(|p| !(p[0].is_finite() && p[1].is_finite())) {
        return Err(invalid(format!(
            "centers must be finite, not ({}, {})",
            p[0], p[1]
        )));
    }
    Ok((c, wi, wo))
}

/// A lobe as (N, N) values, or (N, N, 3) linear sRGB for a spectral one.
fn image(py: Python<'_>, lobe: Lobe) -> PyResult<Bound<'_, PyAny>> {
    let n = lobe.grid.resolution;
    Ok(match lobe.rgb {
        Some(rgb) => {
            let flat: Vec<f64> = rgb.into_iter().flatten().collect();
            PyArray1::from_vec(py, flat).reshape([n, n, 3])?.into_any()
        }
        None => PyArray1::from_vec(py, lobe.first_channel())
            .reshape([n, n])?
            .into_any(),
    })
}
