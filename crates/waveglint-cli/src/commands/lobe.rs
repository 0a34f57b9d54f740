//! `waveglint lobe`: an image of f_r over the projected hemisphere.

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use waveglint::lobe::{Lobe, LobeGrid};
use waveglint::wave::Optics;

use waveglint::geometric::{binned_lobe, GeometricBrdf};

use crate::args::{exr_path, png_path, resolution, BrdfArgs, Evaluator, SurfaceArgs};

/// Normals sampled by `--optics binning`.
const BINNING_SAMPLES: usize = 4_000_000;
use crate::failure::Failure;
use crate::progress;

#[derive(Args, Debug)]
pub struct LobeArgs {
    #[command(flatten)]
    pub surface: SurfaceArgs,
    #[command(flatten)]
    pub brdf: BrdfArgs,
    /// The lobe EXR to write (float32 RGB, f_r in 1/sr; column ↔ ω_o.x, row ↔ ω_o.y)
    #[arg(long, value_name = "L.exr", value_parser = exr_path)]
    pub out: PathBuf,
    /// Pixels on a side
    #[arg(long, default_value_t = 128, value_parser = resolution)]
    pub resolution: usize,
    /// Also write a tone-mapped PNG to look at
    #[arg(long, value_name = "P.png", value_parser = png_path)]
    pub png: Option<PathBuf>,
    /// PNG exposure: f_r (or linear sRGB) times this, then sRGB-encoded [default: from the image]
    #[arg(long, value_parser = crate::args::positive)]
    pub exposure: Option<f64>,
    /// Print the process's peak resident memory at the end (Linux)
    #[arg(long, hide = true)]
    pub report_memory: bool,
    /// Zoom: image only the square of ω_o.xy centred at (X, Y) with half-width H [default: 0,0,1, the whole disc]
    #[arg(long, value_name = "X,Y,H", value_parser = window, allow_hyphen_values = true)]
    pub window: Option<([f64; 2], f64)>,
}

/// The evaluator's name, with what the grid product is.
fn describe(e: Evaluator) -> String {
    match e {
        Evaluator::Wave(Optics::Grid) => {
            "grid (unpruned Gabor kernels, all pixels as one matrix product)".into()
        }
        other => other.to_string(),
    }
}

fn window(s: &str) -> Result<([f64; 2], f64), String> {
    let parts: Vec<&str> = s.split(',').collect();
    let num = |t: &str| t.trim().parse::<f64>().ok().filter(|v| v.is_finite());
    match parts.as_slice() {
        [x, y, h] => match (num(x), num(y), num(h)) {
            (Some(x), Some(y), Some(h)) if h > 0.0 => Ok(([x, y], h)),
            _ => Err(format!("expected X,Y,H with H > 0, got '{s}'")),
        },
        _ => Err(format!("expected three numbers X,Y,H, got '{s}'")),
    }
}

/// Bytes a lobe of `pixels` directions at `k` wavelengths holds at its peak
/// (values, colours and the images written), measured with `--report-memory`
/// at 1024² and 2048²: about 36 B a pixel at one wavelength, 120 at eight.
fn lobe_bytes(pixels: usize, k: usize) -> f64 {
    pixels as f64 * (24.0 + 12.0 * k as f64)
}

/// The memory the system can still give, from /proc/meminfo (Linux).
fn memory_available() -> Option<f64> {
    let info = std::fs::read_to_string("/proc/meminfo").ok()?;
    let kb: f64 = info
        .lines()
        .find_map(|l| l.strip_prefix("MemAvailable:"))?
        .trim()
        .trim_end_matches("kB")
        .trim()
        .parse()
        .ok()?;
    Some(kb * 1024.0)
}

/// Says what a large lobe will cost before it starts, and refuses one that
/// cannot fit in memory.
fn check_cost(a: &LobeArgs) -> Result<(), Failure> {
    let n = a.resolution;
    let k = a.brdf.sampling().map_or(1, |s| s.bin_count());
    let bytes = lobe_bytes(n * n, k);
    let gb = bytes / 1e9;
    if let Some(available) = memory_available() {
        if bytes > available {
            return Err(Failure::usage(format!(
                "--resolution {n}: a {n}×{n} lobe at {k} wavelength(s) needs about {gb:.1} GB of memory and {:.1} GB are available; use a smaller --resolution, or a --window to zoom",
                available / 1e9
            )));
        }
    }
    if n > 2048 {
        eprintln!(
            "a {n}×{n} lobe: {:.0} M directions at {k} wavelength(s), about {gb:.1} GB of memory",
            (n * n) as f64 / 1e6
        );
    }
    Ok(())
}

pub fn run(a: LobeArgs) -> Result<(), Failure> {
    check_cost(&a)?;
    a.brdf.note_wavelength();
    let t0 = Instant::now();
    let hf = a.surface.load()?;
    let t_load = t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    let evaluator = a.brdf.lobe_evaluator();
    let wave = match evaluator {
        Evaluator::Wave(_) => Some(a.brdf.brdf(&hf).map_err(Failure::of_flags)?),
        _ => None,
    };
    let t_tree = t1.elapsed().as_secs_f64();
    let start = Instant::now();
    let (center, half_width) = a.window.unwrap_or(([0.0, 0.0], 1.0));
    let grid = LobeGrid {
        resolution: a.resolution,
        center,
        half_width,
    };
    let bar = progress::bar((a.resolution * a.resolution) as u64, "lobe");
    let (center, incident) = (a.brdf.center_on(&hf), a.brdf.incident);
    let progress = |k| bar.inc(k);
    // The file has been read: what the library refuses now is a flag.
    let lobe = match (evaluator, a.brdf.sampling()) {
        (Evaluator::Geometric, _) => {
            GeometricBrdf::new(&hf, a.brdf.geometric()).and_then(|g| g.lobe(center, incident, grid))
        }
        (Evaluator::Binning, _) => {
            let g = a.brdf.geometric();
            binned_lobe(&hf, center, g, incident, grid, BINNING_SAMPLES, 1)
        }
        (Evaluator::Wave(o), sampling) => {
            let brdf = wave.as_ref().expect("built for the wave evaluators");
            let lobe = Lobe::of(brdf, incident)
                .center(center)
                .optics(o)
                .resolution(grid.resolution)
                .window(grid.center, grid.half_width)
                .progress(&progress);
            match sampling {
                Some(s) => lobe.spectral(s),
                None => lobe.wavelength(a.brdf.wavelength),
            }
            .compute()
        }
    }
    .map_err(Failure::of_flags)?;
    bar.finish_and_clear();
    let secs = start.elapsed().as_secs_f64();
    lobe.write_exr(&a.out)?;
    eprintln!("wrote {}", a.out.display());
    if let Some(p) = &a.png {
        let e = lobe.write_png(p, a.exposure)?;
        eprintln!("wrote {} (exposure {e:.4e})", p.display());
    }
    let peak = lobe.values.iter().cloned().fold(0.0, f64::max);
    let energy = match lobe.albedo_rgb() {
        Some([r, g, b]) => format!("(R, G, B) = ({r:.5}, {g:.5}, {b:.5})"),
        None => format!("{:.5}", lobe.albedo()),
    };
    let model = match evaluator {
        Evaluator::Wave(_) => format!("{}, ", a.brdf.model),
        _ => String::new(),
    };
    println!(
        "{}x{} lobe by {} ({model}{}) in {secs:.3} s (load {t_load:.3} s, hierarchy {t_tree:.3} s): peak f_r {peak:.4e} /sr, ∫ f_r cosθ_o dω_o over the window = {energy}",
        a.resolution,
        a.resolution,
        describe(evaluator),
        match (evaluator, a.brdf.sampling()) {
            (Evaluator::Wave(_), Some(s)) => format!("{} wavelengths", s.bin_count()),
            (Evaluator::Wave(_), None) => format!("λ = {} µm", a.brdf.wavelength),
            _ => "wavelength-independent".to_string(),
        },
    );
    if a.report_memory {
        let peak = std::fs::read_to_string("/proc/self/status")
            .ok()
            .and_then(|s| {
                s.lines()
                    .find_map(|l| l.strip_prefix("VmHWM:").map(|v| v.trim().to_string()))
            });
        println!(
            "peak resident memory: {}",
            peak.unwrap_or_else(|| "unknown".into())
        );
    }
    Ok(())
}
