//! Parsers for argument values and the option groups that commands share.
//!
//! Every value is checked here, while parsing, so that a bad one is a usage
//! error (exit code 2) with a sentence that says what was expected.

use std::path::PathBuf;

use clap::Args;
use waveglint::geometric::GeometricSettings;
use waveglint::optics::{BinSpacing, Direction, Model, SpectralSampling};
use waveglint::wave::accuracy::{self, Roughness};
use waveglint::wave::{GaborKernel, Optics, WaveBrdf, WaveSettings};
use waveglint::Heightfield;

/// "X,Y" → two finite numbers.
pub fn pair(s: &str) -> Result<[f64; 2], String> {
    let (a, b) = s
        .split_once(',')
        .ok_or_else(|| format!("expected two numbers X,Y, got '{s}'"))?;
    let num = |t: &str| {
        t.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| format!("'{t}' is not a finite number (expected X,Y)"))
    };
    Ok([num(a)?, num(b)?])
}

/// "X,Y" → a direction whose projection (X, Y) lies inside the unit disc.
pub fn direction(s: &str) -> Result<Direction, String> {
    let [x, y] = pair(s)?;
    Direction::from_xy(x, y).map_err(|e| e.to_string())
}

/// A finite number > 0.
pub fn positive(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        Ok(v) => Err(format!("{v} is not a positive number")),
        Err(_) => Err(format!("'{s}' is not a number")),
    }
}

/// A texel size or point spacing in µm, within the library's
/// [`waveglint::heightfield::TEXEL_RANGE`].
pub fn texel(s: &str) -> Result<f64, String> {
    let range = waveglint::heightfield::TEXEL_RANGE;
    match s.trim().parse::<f64>() {
        Ok(v) if range.contains(&v) => Ok(v),
        _ => Err(format!(
            "'{s}' is not a texel size; expected {:e} to {:e} µm",
            range.start(),
            range.end()
        )),
    }
}

/// A finite number ≥ 0.
pub fn non_negative(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(v),
        Ok(v) => Err(format!("{v} is not a number ≥ 0")),
        Err(_) => Err(format!("'{s}' is not a number")),
    }
}

/// A finite number.
pub fn finite(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(format!("'{s}' is not a finite number")),
    }
}

/// "N" or "WxH", each side 1 to `max`.
pub fn size(max: usize) -> impl Fn(&str) -> Result<[usize; 2], String> + Clone + Send + Sync {
    move |s: &str| {
        let side = |t: &str| match t.trim().parse::<usize>() {
            Ok(v) if (1..=max).contains(&v) => Ok(v),
            _ => Err(format!(
                "'{t}' is not a size; expected N or WxH with sides from 1 to {max}"
            )),
        };
        match s.split_once(['x', 'X']) {
            Some((w, h)) => Ok([side(w)?, side(h)?]),
            None => {
                let n = side(s)?;
                Ok([n, n])
            }
        }
    }
}

/// A lobe resolution from 1 to 16384.
pub fn resolution(s: &str) -> Result<usize, String> {
    match s.trim().parse::<usize>() {
        Ok(v) if (1..=16384).contains(&v) => Ok(v),
        _ => Err(format!("'{s}' is not a resolution; expected 1 to 16384")),
    }
}

/// A generated heightfield tile's side, 1 to the generators' limit.
pub fn tile_side(s: &str) -> Result<usize, String> {
    let max = waveglint::heightfield::MAX_SIDE;
    match s.trim().parse::<usize>() {
        Ok(v) if (1..=max).contains(&v) => Ok(v),
        _ => Err(format!(
            "'{s}' is not a tile side; expected 1 to {max} texels"
        )),
    }
}

/// An output file name ending in one of `exts`, which can be written: both
/// checked while parsing, before any work is done.
fn output_with(s: &str, exts: &[&str]) -> Result<PathBuf, String> {
    let p = path_with(s, exts)?;
    waveglint::atomic::check_writable(&p).map_err(|e| e.to_string())?;
    Ok(p)
}

/// An output folder: one that exists and can be written, or one that can
/// be made (its nearest existing parent is a writable folder).
pub fn output_folder(s: &str) -> Result<PathBuf, String> {
    let p = PathBuf::from(s);
    let mut existing = p.as_path();
    while !existing.as_os_str().is_empty() && !existing.exists() {
        existing = existing.parent().unwrap_or(std::path::Path::new(""));
    }
    let existing = if existing.as_os_str().is_empty() {
        std::path::Path::new(".")
    } else {
        existing
    };
    if !existing.is_dir() {
        return Err(format!("{} is not a folder", existing.display()));
    }
    // A name no folder of the user's is likely to have: the check refuses a
    // folder of that name (a folder called "probe" used to fail it).
    waveglint::atomic::check_writable(&existing.join(".waveglint-write-probe")).map_err(|_| {
        format!(
            "{s} cannot be written: the folder {} is not writable",
            existing.display()
        )
    })?;
    Ok(p)
}

/// A whole number from `lo` to `hi`, with what it counts in the message
/// (clap's own range parser says "0 is not in 1..=65536").
pub fn count(
    lo: u32,
    hi: u32,
    what: &'static str,
) -> impl Fn(&str) -> Result<u32, String> + Clone + Send + Sync + 'static {
    move |s: &str| match s.trim().parse::<u32>() {
        Ok(v) if (lo..=hi).contains(&v) => Ok(v),
        _ => Err(format!(
            "'{s}' is not {what}; expected a whole number from {lo} to {hi}"
        )),
    }
}

/// `--subdivide`: n×n kernels a texel, or as many as `--accuracy` needs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Subdivide {
    Fixed(usize),
    Auto,
}

/// `auto`, or a kernel count from 1 to [`accuracy::MAX_SUBDIVISION`].
pub fn subdivide(s: &str) -> Result<Subdivide, String> {
    if s.trim() == "auto" {
        return Ok(Subdivide::Auto);
    }
    let max = accuracy::MAX_SUBDIVISION as u32;
    match s.trim().parse::<u32>() {
        Ok(v) if (1..=max).contains(&v) => Ok(Subdivide::Fixed(v as usize)),
        _ => Err(format!(
            "'{s}' is not a kernel count; expected auto or a whole number from 1 to {max}"
        )),
    }
}

/// What a plan of [`accuracy::plan`] chose and predicts, as `lobe`, `eval`
/// and `render` print it: "N×N linear kernels a texel, position cut Cσ_c;
/// predicted …".
pub fn describe_plan(p: &accuracy::Plan, kernel: GaborKernel) -> String {
    format!(
        "{n}×{n} {kernel} kernels a texel, position cut {cut}σ_c; predicted {total:.2}% from the FFT ground truth at λ ≥ {lambda:.3} µm (kernels {k:.2}%, cut {c:.2}%)",
        n = p.subdivide,
        cut = p.position_cut,
        lambda = p.lambda_min,
        total = 100.0 * p.predicted.total,
        k = 100.0 * p.predicted.kernels,
        c = 100.0 * p.predicted.cut,
    )
}

/// A target of [`accuracy::plan`] in per cent.
pub fn percent(s: &str) -> Result<f64, String> {
    let v = s
        .trim()
        .parse::<f64>()
        .map_err(|_| format!("'{s}' is not a number"))?;
    accuracy::target_from_percent(v)
        .map(|_| v)
        .map_err(|e| e.to_string())
}

/// A wavelength in µm inside the visible range that renders need (the CIE
/// colour-matching and metal IOR tables cover it).
pub fn visible_wavelength(s: &str) -> Result<f64, String> {
    let l = positive(s)?;
    let (lo, hi) = (SpectralSampling::LAMBDA_MIN, SpectralSampling::LAMBDA_MAX);
    if SpectralSampling::VISIBLE.contains(&l) {
        Ok(l)
    } else {
        Err(format!(
            "{l} µm is outside the visible range {lo}–{hi} µm that a render's colours and metals are tabulated over"
        ))
    }
}

/// A file name ending in one of `exts` (checked before any work is done).
fn path_with(s: &str, exts: &[&str]) -> Result<PathBuf, String> {
    let p = PathBuf::from(s);
    if waveglint::atomic::ends_in(&p, exts) {
        Ok(p)
    } else {
        Err(format!(
            "expected a file name ending in .{}",
            exts.join(" or .")
        ))
    }
}

/// An `.exr` output path.
pub fn exr_path(s: &str) -> Result<PathBuf, String> {
    output_with(s, &["exr"])
}

/// A `.png` output path.
pub fn png_path(s: &str) -> Result<PathBuf, String> {
    output_with(s, &["png"])
}

/// A heightfield output path: `.exr`, `.npy`, `.x3p` or `.gsf`.
pub fn heightfield_path(s: &str) -> Result<PathBuf, String> {
    output_with(s, &["exr", "npy", "x3p", "gsf"])
}

/// "C,R": two whole numbers, a column and a row.
pub fn index_pair(s: &str) -> Result<[usize; 2], String> {
    let (a, b) = s
        .split_once(',')
        .ok_or_else(|| format!("expected two whole numbers COL,ROW, got '{s}'"))?;
    let num = |t: &str| {
        t.trim()
            .parse::<usize>()
            .map_err(|_| format!("'{t}' is not a whole number (expected COL,ROW)"))
    };
    Ok([num(a)?, num(b)?])
}

/// A number of spectral samples, 1 to 64.
pub fn samples(s: &str) -> Result<usize, String> {
    match s.trim().parse::<usize>() {
        Ok(v) if (1..=SpectralSampling::MAX_BINS).contains(&v) => Ok(v),
        _ => Err(format!(
            "'{s}' is not a sample count; expected 1 to {}",
            SpectralSampling::MAX_BINS
        )),
    }
}

/// A spectral bin spacing: `wavenumber` or `wavelength`.
pub fn spacing(s: &str) -> Result<BinSpacing, String> {
    s.parse().map_err(|e: waveglint::Error| e.to_string())
}

/// A Gabor kernel name: `linear` or `curvature`.
pub fn kernel(s: &str) -> Result<GaborKernel, String> {
    s.parse().map_err(|e: waveglint::Error| e.to_string())
}

/// A diffraction model name.
pub fn model(s: &str) -> Result<Model, String> {
    s.parse().map_err(|e: waveglint::Error| e.to_string())
}

/// Which BRDF answers: a wave-optics evaluator or the geometric comparison.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Evaluator {
    Wave(Optics),
    /// The patch-NDF of Gaussian position-normal elements (Yan et al. 2016).
    Geometric,
    /// The patch-NDF by binning sampled normals: the slow reference.
    Binning,
}

impl std::fmt::Display for Evaluator {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Evaluator::Wave(o) => o.fmt(f),
            Evaluator::Geometric => f.write_str("geometric"),
            Evaluator::Binning => f.write_str("binning"),
        }
    }
}

/// An evaluator name.
pub fn optics(s: &str) -> Result<Evaluator, String> {
    match s.to_ascii_lowercase().as_str() {
        "geometric" => Ok(Evaluator::Geometric),
        "binning" => Ok(Evaluator::Binning),
        _ => s
            .parse()
            .map(Evaluator::Wave)
            .map_err(|_: waveglint::Error| {
                format!(
                    "unknown optics '{s}'; expected one of wave, grid, brute, fft, geometric, binning"
                )
            }),
    }
}

/// How to read a heightfield file.
#[derive(Args, Debug, Clone)]
pub struct SurfaceArgs {
    /// Heightfield file: EXR (half/float, one channel or R of RGB[A]), 16-bit grey PNG, .npy, X3P or GSF
    #[arg(long, value_name = "FILE")]
    pub heightfield: PathBuf,
    /// Fill invalid points (NaN, or masked out in an X3P) by Laplace interpolation instead of failing
    #[arg(long)]
    pub fill: bool,
    /// Texel size in µm [default: the file's own, else 1]
    #[arg(long, value_name = "µm", value_parser = texel, allow_negative_numbers = true)]
    pub texel: Option<f64>,
    /// Heights are file values times this (µm per unit)
    #[arg(long, value_name = "µm", default_value_t = 1.0, value_parser = finite, allow_negative_numbers = true)]
    pub vertical_scale: f64,
}

impl SurfaceArgs {
    pub fn load(&self) -> waveglint::Result<Heightfield> {
        if !self.fill {
            return Heightfield::load(&self.heightfield, self.texel, self.vertical_scale);
        }
        let (hf, n) = Heightfield::load_filled(&self.heightfield, self.texel, self.vertical_scale)?;
        if n > 0 {
            eprintln!(
                "{}: filled {n} invalid points of {}",
                self.heightfield.display(),
                hf.data().len()
            );
        }
        Ok(hf)
    }
}

/// What a BRDF query needs besides the outgoing directions.
#[derive(Args, Debug, Clone)]
pub struct BrdfArgs {
    /// Centre x_c of the coherence area in µm [default: the heightfield's centre]
    #[arg(long, value_name = "X,Y", value_parser = pair, allow_hyphen_values = true)]
    pub center: Option<[f64; 2]>,
    /// Incident direction ω_i (towards the light) as the x and y of the unit vector
    #[arg(long, value_name = "X,Y", value_parser = direction, allow_hyphen_values = true)]
    pub incident: Direction,
    /// Coherence σ_c: the standard deviation of the Gaussian coherence kernel in µm
    #[arg(long, value_name = "µm", default_value_t = 10.0, value_parser = positive, allow_negative_numbers = true)]
    pub coherence: f64,
    /// Wavelength λ in µm
    #[arg(long, value_name = "µm", default_value_t = 0.5, value_parser = positive, allow_negative_numbers = true)]
    pub wavelength: f64,
    /// Diffraction model: ohs, ghs, rohs, rghs, kirchhoff
    #[arg(long, default_value = "rohs", value_parser = model)]
    pub model: Model,
    /// Evaluator: wave (Gabor kernels, pruned), grid (a lobe's Gabor kernels unpruned, all pixels as one matrix product; ohs and rohs, linear kernels), brute (no directional pruning), fft (ground truth), geometric (patch-NDF of position-normal elements), binning (patch-NDF from sampled normals, slow reference) [default: wave; for `lobe`, grid where the model and kernel allow it]
    #[arg(long, value_parser = optics)]
    pub optics: Option<Evaluator>,
    /// Geometric optics: the elements' intrinsic roughness σ_r [default: λ/(4√2 π σ_c), the wave lobe's own angular blur]
    #[arg(long, value_parser = non_negative, allow_negative_numbers = true)]
    pub roughness: Option<f64>,
    /// Gabor kernel: linear (the paper's: each kernel a tilted plane) or curvature (each kernel also keeps its texel's Hessian: about 10× more accurate on rough surfaces, same kernel count)
    #[arg(long, default_value_t = GaborKernel::default(), value_parser = kernel)]
    pub kernel: GaborKernel,
    /// Gabor kernels per texel side, on the bicubic interpolant (paper Fig. 7): 2 is 4× the cost, more accurate on rough surfaces; auto: the fewest that --accuracy predicts enough (printed), with a wider position cut where the paper's 3σ_c is not
    #[arg(long, value_name = "N|auto", default_value = "1", value_parser = subdivide)]
    pub subdivide: Subdivide,
    /// With --subdivide auto: the largest relative L2 error against the FFT ground truth, in per cent (0.5 to 50)
    #[arg(long, value_name = "PERCENT", default_value_t = 1.0, value_parser = percent)]
    pub accuracy: f64,
    /// Evaluate K wavelengths over 0.36–0.83 µm (one a bin, see --spacing) instead of --wavelength
    #[arg(long, conflicts_with = "wavelength")]
    pub spectral: bool,
    /// K, the number of spectral samples (with --spectral)
    #[arg(long, default_value_t = 8, requires = "spectral", value_parser = samples)]
    pub samples: usize,
    /// Spectral bins (with --spectral): wavenumber = equal in 1/λ, sampled at the 1/λ midpoints; wavelength = the paper's equal-λ bins, sampled at the λ midpoints
    #[arg(long, value_name = "wavenumber|wavelength", default_value_t = BinSpacing::default(), requires = "spectral", value_parser = spacing)]
    pub spacing: BinSpacing,
}

impl BrdfArgs {
    /// The BRDF of `hf` with these settings; with `--subdivide auto`, the
    /// kernels and position cut of [`accuracy::plan`], which it prints.
    pub fn brdf<'a>(&self, hf: &'a Heightfield) -> waveglint::Result<WaveBrdf<'a>> {
        let settings = self.settings();
        let (settings, n) = match self.subdivide {
            Subdivide::Fixed(n) => (settings, n),
            Subdivide::Auto => {
                let lambda_min = self.sampling().map_or(self.wavelength, |s| {
                    s.wavelengths()
                        .iter()
                        .copied()
                        .fold(f64::INFINITY, f64::min)
                });
                let p = accuracy::plan(
                    &Roughness::of(hf),
                    &settings,
                    lambda_min,
                    self.accuracy / 100.0,
                )?;
                eprintln!(
                    "--subdivide auto: {}; target {}%",
                    describe_plan(&p, settings.kernel),
                    self.accuracy
                );
                let settings = WaveSettings {
                    position_cut: p.position_cut,
                    ..settings
                };
                (settings, p.subdivide)
            }
        };
        WaveBrdf::subdivided(hf, settings, n)
    }

    /// A note on stderr when the one wavelength asked for lies outside the
    /// visible range: the BRDF is defined there too, so it is computed.
    pub fn note_wavelength(&self) {
        let (lo, hi) = (SpectralSampling::LAMBDA_MIN, SpectralSampling::LAMBDA_MAX);
        let l = self.wavelength;
        if !self.spectral && !SpectralSampling::VISIBLE.contains(&l) {
            eprintln!(
                "note: λ = {l} µm is outside the visible range {lo}–{hi} µm; computed all the same"
            );
        }
    }

    /// The geometric-optics settings matching these wave settings: the
    /// footprint of |w|² and, unless given, its angular blur as roughness.
    pub fn geometric(&self) -> GeometricSettings {
        let mut g = GeometricSettings::matching_wave(self.coherence, self.wavelength);
        if let Some(r) = self.roughness {
            g.roughness = r;
        }
        g
    }

    /// The evaluator asked for, else the pruned Gabor evaluator.
    pub fn evaluator(&self) -> Evaluator {
        self.optics.unwrap_or(Evaluator::Wave(Optics::Wave))
    }

    /// The evaluator of a whole lobe: the one asked for, else the grid
    /// product where the model and kernel allow it (the same terms as brute
    /// force, every pixel at once), else the pruned Gabor evaluator.
    pub fn lobe_evaluator(&self) -> Evaluator {
        self.optics
            .unwrap_or(Evaluator::Wave(self.settings().lobe_optics()))
    }

    /// The wave-optics evaluator, or an error for the geometric ones.
    pub fn wave_optics(&self) -> waveglint::Result<Optics> {
        match self.evaluator() {
            Evaluator::Wave(o) => Ok(o),
            other => Err(waveglint::Error::Invalid(format!(
                "--optics {other} is not available here"
            ))),
        }
    }

    /// The spectral sampling, when `--spectral` was given: `--samples` bins
    /// spaced as `--spacing` says.
    pub fn sampling(&self) -> Option<SpectralSampling> {
        self.spectral.then(|| {
            SpectralSampling::with_spacing(self.samples, self.spacing)
                .expect("checked by the parser")
        })
    }

    pub fn settings(&self) -> WaveSettings {
        WaveSettings {
            model: self.model,
            coherence: self.coherence,
            kernel: self.kernel,
            ..WaveSettings::default()
        }
    }

    /// x_c, or the centre of the heightfield.
    pub fn center_on(&self, hf: &Heightfield) -> [f64; 2] {
        self.center.unwrap_or(hf.middle())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An output folder is accepted in a writable folder whatever that
    /// folder holds, a subfolder named `probe` included; a file where the
    /// folder should be is refused.
    #[test]
    fn output_folders_in_writable_folders() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir(dir.path().join("probe")).unwrap();
        let new = dir.path().join("out");
        assert_eq!(output_folder(&new.to_string_lossy()), Ok(new));
        let file = dir.path().join("file");
        std::fs::write(&file, b"x").unwrap();
        let inside = file.join("out");
        assert!(output_folder(&inside.to_string_lossy()).is_err());
    }

    #[test]
    fn parses_values() {
        assert_eq!(pair("-0.5,0.4").unwrap(), [-0.5, 0.4]);
        assert!(pair("1").is_err());
        assert!(pair("nan,0").is_err());
        assert!(direction("0.8,0.8").is_err());
        assert!(positive("0").is_err());
        assert!(positive("-1").is_err());
        assert_eq!(size(512)("300x170").unwrap(), [300, 170]);
        assert_eq!(size(512)("64").unwrap(), [64, 64]);
        assert_eq!(size(512)("512x1").unwrap(), [512, 1]);
        assert!(size(512)("0").is_err());
        assert!(size(512)("64x513").unwrap_err().contains("from 1 to 512"));
        assert_eq!(spacing("wavenumber").unwrap(), BinSpacing::Wavenumber);
        assert_eq!(spacing("wavelength").unwrap(), BinSpacing::Wavelength);
        assert!(spacing("lambda")
            .unwrap_err()
            .contains("wavenumber or wavelength"));
    }
}
