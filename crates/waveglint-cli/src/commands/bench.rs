//! `waveglint bench`: the figures of BENCHMARKS.md, each beside the project's
//! own reference evaluator measured in the same run (issue 4).

use std::path::PathBuf;
use std::process::Command;
use std::time::Instant;

use clap::Args;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use waveglint::heightfield::Isotropic;
use waveglint::lobe::{relative_l2, Lobe, LobeGrid};
use waveglint::optics::{BinSpacing, Direction, SpectralSampling};
use waveglint::wave::{GaborKernel, Optics, Query, WaveBrdf, WaveSettings};
use waveglint::Heightfield;
use waveglint_render::sampler::MAX_SAMPLE_COUNT;

#[derive(Args, Debug)]
pub struct BenchArgs {
    /// Side of the lobe and point-query heightfield
    #[arg(long, default_value_t = 1024, value_parser = crate::args::tile_side)]
    pub size: usize,
    /// Side of the big heightfield for the load + hierarchy figure (0: skip)
    #[arg(long, default_value_t = 8192, value_parser = big_side)]
    pub big: usize,
    /// Repetitions of each timing (the median is reported)
    #[arg(long, default_value_t = 5, value_parser = crate::args::count(1, 100, "a repetition count"))]
    pub runs: u32,
    /// Number of random point queries
    #[arg(long, default_value_t = 200_000, value_parser = crate::args::count(1, 100_000_000, "a query count"))]
    pub queries: u32,
    /// Instead: Table 1 for a scene: patch (the default), cutlery, laptop or tumbler, rendered geometric, single-wavelength and spectral
    #[arg(long, value_name = "NAME", num_args = 0..=1, default_missing_value = "patch", value_parser = table1_scene)]
    pub scene: Option<String>,
    /// Instead: path-tracing throughput on a scene of standard plugins, against Mitsuba 3 (python3 with mitsuba) in the same run
    #[arg(long, conflicts_with = "scene")]
    pub mitsuba: bool,
    /// Width of the Table 1 renders (height 9/16 of it)
    #[arg(long, default_value_t = 1280, value_parser = crate::args::count(8, 8192, "a width in pixels"))]
    pub scene_width: u32,
    /// Samples per pixel of Table 1's "Indirect + env." column
    #[arg(long, default_value_t = 64, value_parser = crate::args::count(1, MAX_SAMPLE_COUNT, "a sample count"))]
    pub spp_indirect: u32,
    /// Override a Table 1 scene's `<default>`: -D name=value (repeatable), e.g. -D hf_size=2048
    #[arg(short = 'D', value_name = "NAME=VALUE", value_parser = crate::commands::render::define)]
    pub define: Vec<(String, String)>,
}

pub fn run(a: BenchArgs) -> Result<(), Box<dyn std::error::Error>> {
    println!("machine: {}", machine());
    match a.scene.as_deref() {
        Some("patch") => return table1(&a),
        Some(name) => return paper_table1(&a, name),
        None => {}
    }
    if a.mitsuba {
        return crate::commands::bench_path::run(a.runs);
    }
    println!(
        "figures: median of {} runs unless noted; ratios against the reference measured in this run\n",
        a.runs
    );
    let iso = Isotropic::default().generate(a.size, a.size, 1.0, 1)?;
    let s = iso.stats();
    println!(
        "heightfield: {n}x{n} isotropic, rms slope {:.4} per axis, texel 1 µm; σ_c = 10 µm, R-OHS, incident (0.2, 0.1)",
        s.rms_slope[0],
        n = a.size
    );
    let brdf = WaveBrdf::new(&iso, WaveSettings::default())?;
    let center = [0.5 * iso.extent()[0], 0.5 * iso.extent()[1]];
    let wi = Direction::from_xy(0.2, 0.1)?;
    let grid = LobeGrid::full(128);
    let none = |_| {};

    // The CLI's default spectral sampling: 8 bins equal in wavenumber.
    let sampling =
        SpectralSampling::with_spacing(SpectralSampling::DEFAULT_BINS, BinSpacing::default())?;
    // Grid, pruned and spectral lobes in turn, so that the spectral ratio
    // is a median of rounds that met the machine alike.
    let lobes = interleaved_times(
        a.runs,
        [
            &|| Lobe::compute(&brdf, Optics::Grid, center, wi, 0.5, grid, &none).map(drop),
            &|| Lobe::compute(&brdf, Optics::Wave, center, wi, 0.5, grid, &none).map(drop),
            &|| {
                Lobe::compute_spectral(&brdf, Optics::Grid, center, wi, &sampling, grid, &none)
                    .map(drop)
            },
        ],
    )?;
    let [single, pruned, spectral] =
        [0, 1, 2].map(|j| median_of(lobes.iter().map(|t| t[j]).collect()));
    let brute = median(a.runs.min(3), || {
        Lobe::compute(&brdf, Optics::Brute, center, wi, 0.5, grid, &none).map(drop)
    })?;
    println!(
        "128² lobe, λ = 0.5 µm     grid {single:8.4} s   brute {brute:8.4} s   brute/grid {:6.1}×",
        brute / single
    );
    println!(
        "  the same lobe pixel by pixel, pruned   wave {pruned:8.4} s   brute/wave {:6.1}×",
        brute / pruned
    );
    println!(
        "128² lobe, 8 λ ({} bins)   grid {spectral:8.4} s   spectral/single {:6.2}× (interleaved)",
        sampling.spacing(),
        median_ratio(&lobes, 2, 0)
    );

    lobe_processes(&iso, a.runs)?;

    // Without tables (as `eval` and `lobe`), then with the phase tables a
    // renderer builds for a fixed wavelength.
    let tabled = WaveBrdf::new(&iso, WaveSettings::default())?.with_wavelengths(&[0.5]);
    for (label, brdf) in [("", &brdf), (", phase tables", &tabled)] {
        let [qps, qps_batch, qps_brute, speedup] = point_queries(brdf, a.queries as usize, a.runs)?;
        println!(
            "point queries, λ = 0.5 µm{label:<14}  wave {qps:10.0}/s   brute {qps_brute:10.0}/s   wave/brute {:6.1}×",
            qps / qps_brute
        );
        println!(
            "  the same as one batch (eval_batch)    wave {qps_batch:10.0}/s   batch/one by one {speedup:6.2}× (interleaved)"
        );
    }
    // Curvature kernels: never tabled (their phase depends on ψ̄ and H'').
    let curved = WaveSettings {
        kernel: GaborKernel::Curvature,
        ..WaveSettings::default()
    };
    let curved = WaveBrdf::new(&iso, curved)?.with_wavelengths(&[0.5]);
    // Timed in turn with both linear forms: the ratios are medians of
    // rounds, which a noisy machine's drift does not skew.
    let queries = scattered_queries(&iso, a.queries as usize);
    let points = |brdf: &WaveBrdf| one_by_one(brdf, Optics::Wave, &queries);
    let rounds = interleaved_times(
        a.runs,
        [&|| points(&brdf), &|| points(&tabled), &|| points(&curved)],
    )?;
    let qps_c = a.queries as f64 / median_of(rounds.iter().map(|t| t[2]).collect());
    println!(
        "point queries, curvature kernels       wave {qps_c:10.0}/s   cost against linear, untabled {:.2}×, tabled {:.2}× (interleaved)",
        median_ratio(&rounds, 2, 0),
        median_ratio(&rounds, 2, 1)
    );
    // The same lobe with linear then curvature kernels (a lobe takes a few
    // hundredths of a second: at least nine rounds).
    let lobe =
        |brdf: &WaveBrdf| Lobe::compute(brdf, Optics::Wave, center, wi, 0.5, grid, &none).map(drop);
    let rounds = interleaved_times(a.runs.max(9), [&|| lobe(&brdf), &|| lobe(&curved)])?;
    let pruned_c = median_of(rounds.iter().map(|t| t[1]).collect());
    println!(
        "128² lobe pixel by pixel, curvature kernels   wave {pruned_c:8.4} s   against linear wave {:.2}× (interleaved), grid {:.2}×",
        median_ratio(&rounds, 1, 0),
        pruned_c / single
    );

    subdivision()?;
    if a.big > 0 {
        big(a.big)?;
    }
    Ok(())
}

/// The sizes of a scene's heightfields, e.g. "8192²" (texels).
fn tiles(scene: &waveglint_render::Scene) -> String {
    let sizes: Vec<String> = scene
        .surfaces
        .iter()
        .map(|h| match (h.width(), h.height()) {
            (w, h) if w == h => format!("{w}²"),
            (w, h) => format!("{w}×{h}"),
        })
        .collect();
    sizes.join(", ")
}

/// Table 1 of the paper for Patch (isotropic heightfield, 4 samples per
/// pixel on the regular grid): the time of each column — Direct, Indirect +
/// env. and All for geometric optics, one wavelength and 8 — median of
/// `runs`. Patch has only its point light (the paper's scene, whose
/// "Indirect + env." is empty); "Patch + studio" adds the studio
/// environment and a path tracer with `spp_indirect` samples for the
/// other columns.
fn table1(a: &BenchArgs) -> Result<(), Box<dyn std::error::Error>> {
    use waveglint_render::{render, Passes, RenderSettings, Scene, SurfaceOptics, Wavelengths};
    let dir = std::env::temp_dir().join(format!("waveglint-bench-{}", std::process::id()));
    let scenes = crate::patch::write_scenes(&dir)?;
    let lit = crate::patch::write_studio_variant(&dir, &scenes[0])?;
    let mut defines = vec![
        ("width".to_string(), a.scene_width.to_string()),
        (
            "height".to_string(),
            (a.scene_width * 9 / 16).max(1).to_string(),
        ),
        ("spp".to_string(), "4".to_string()),
    ];
    defines.extend(a.define.iter().cloned());
    let t = Instant::now();
    let patch = Scene::load(&scenes[0], &defines)?;
    let load = t.elapsed().as_secs_f64();
    let mut path_defines = defines.clone();
    path_defines.push(("integrator".to_string(), "path".to_string()));
    let studio = Scene::load(&lit, &path_defines)?;
    let _ = std::fs::remove_dir_all(&dir);
    println!(
        "Table 1, Patch (isotropic {} heightfield, R-OHS, σ_c = 10 µm, aluminium): {}×{}, 4 spp direct, {} spp indirect + env. (Patch + studio); scene load {load:.2} s; median of {} runs",
        tiles(&patch), patch.film.width, patch.film.height, a.spp_indirect, a.runs
    );
    // Spectral: the CLI's and the renderer's default, 8 bins equal in wavenumber.
    let spectral =
        SpectralSampling::with_spacing(SpectralSampling::DEFAULT_BINS, BinSpacing::default())?;
    let modes = [
        (
            "geometric".to_string(),
            Wavelengths::default(),
            SurfaceOptics::Geometric,
        ),
        (
            "single (0.4 µm)".to_string(),
            Wavelengths::Single(0.4),
            SurfaceOptics::Wave,
        ),
        (
            format!("spectral (8, {})", spectral.spacing()),
            Wavelengths::Spectral(spectral),
            SurfaceOptics::Wave,
        ),
    ];
    let time =
        |scene: &Scene, settings: &RenderSettings| -> Result<f64, Box<dyn std::error::Error>> {
            let mut runs = Vec::new();
            for _ in 0..a.runs {
                let t = Instant::now();
                render(scene, settings.clone(), None, &|_| {})?;
                runs.push(t.elapsed().as_secs_f64());
            }
            Ok(median_of(runs))
        };
    println!(
        "  {:<26} {:>10} {:>16} {:>10}",
        "", "Direct", "Indirect + env.", "All"
    );
    let mut direct = Vec::new();
    let mut all = Vec::new();
    for (label, wavelengths, optics) in modes {
        let settings = RenderSettings {
            wavelengths,
            optics,
            indirect_sample_count: Some(a.spp_indirect),
            ..RenderSettings::default()
        };
        let d = time(
            &patch,
            &RenderSettings {
                passes: Passes::Direct,
                ..settings.clone()
            },
        )?;
        let i = time(
            &studio,
            &RenderSettings {
                passes: Passes::Indirect,
                ..settings.clone()
            },
        )?;
        let t = time(&studio, &settings)?;
        println!("  {label:<26} {d:>8.2} s {i:>14.2} s {t:>8.2} s");
        direct.push(d);
        all.push(t);
    }
    println!(
        "  Direct: single / geometric {:.2}×, spectral / single {:.2}×; All (Patch + studio): single / geometric {:.2}×, spectral / geometric {:.2}×",
        direct[1] / direct[0],
        direct[2] / direct[1],
        all[1] / all[0],
        all[2] / all[0]
    );
    Ok(())
}

/// A scene `bench --scene` measures: patch or one of the paper's others.
fn table1_scene(s: &str) -> Result<String, String> {
    let known = ["patch", "cutlery", "laptop", "tumbler"];
    known
        .iter()
        .find(|k| k.eq_ignore_ascii_case(s))
        .map(|k| k.to_string())
        .ok_or_else(|| format!("unknown scene '{s}'; expected one of {}", known.join(", ")))
}

/// The paper's Table 1 rows for Cutlery, Laptop and Tumbler (seconds, on a
/// 6-core i7-4770K, 12 threads): indirect samples per pixel, Direct
/// (geometric, single, spectral), Indirect + env., All (geometric, single,
/// spectral).
fn paper_row(name: &str) -> (u32, [f64; 3], f64, [f64; 3]) {
    match name {
        "cutlery" => (256, [3.1, 48.0, 144.0], 240.0, [252.0, 288.0, 384.0]),
        "laptop" => (
            1024,
            [37.4, 384.0, 1266.0],
            1506.0,
            [1542.0, 1890.0, 2772.0],
        ),
        _ => (1024, [19.8, 114.0, 384.0], 582.0, [600.0, 696.0, 966.0]),
    }
}

/// Table 1 for Cutlery, Laptop or Tumbler: each column (Direct, Indirect +
/// env., All; geometric, single wavelength, spectral) rendered at
/// `--scene-width` with the scene's own direct samples (the paper's) and
/// `--spp-indirect`, then scaled to 1280×720 and the paper's indirect
/// samples by pixel and sample count (render time is linear in both), and
/// set beside the paper's figures. The preparation for a mode's
/// wavelengths and optics (hierarchies, tables: seconds for 8192²) is timed
/// apart, once per mode, and added to each scaled figure unscaled: it does
/// not grow with pixels or samples.
fn paper_table1(a: &BenchArgs, name: &str) -> Result<(), Box<dyn std::error::Error>> {
    use waveglint_render::prepared::PreparedScene;
    use waveglint_render::{
        render_prepared, Passes, RenderSettings, Scene, SurfaceOptics, Wavelengths,
    };
    let dir = std::env::temp_dir().join(format!("waveglint-bench-{}", std::process::id()));
    let paths = crate::paper_scenes::write_scenes(&dir)?;
    let path = paths
        .iter()
        .find(|p| p.file_stem().is_some_and(|s| s == name))
        .ok_or("the scene was not written")?;
    let (w, h) = (a.scene_width, (a.scene_width * 9 / 16).max(1));
    let mut defines = vec![
        ("width".to_string(), w.to_string()),
        ("height".to_string(), h.to_string()),
    ];
    defines.extend(a.define.iter().cloned());
    let t = Instant::now();
    let scene = Scene::load(path, &defines);
    let load = t.elapsed().as_secs_f64();
    let _ = std::fs::remove_dir_all(&dir);
    let scene = scene?;
    let spp = scene.sampler.sample_count();
    let (paper_spp, paper_direct, paper_indirect, paper_all) = paper_row(name);
    let pixels = 1280.0 * 720.0 / f64::from(w * h);
    let samples = f64::from(paper_spp) / f64::from(a.spp_indirect);
    println!(
        "Table 1, {name}: measured at {w}×{h}, {spp} spp direct, {} spp indirect + env., {} heightfield, median of {} runs (scene load {load:.2} s); scaled to 1280×720 (×{pixels:.1}) and {paper_spp} spp indirect (×{samples:.1})",
        a.spp_indirect, tiles(&scene), a.runs
    );
    let spectral =
        SpectralSampling::with_spacing(SpectralSampling::DEFAULT_BINS, BinSpacing::default())?;
    let modes = [
        (
            "geometric",
            Wavelengths::default(),
            SurfaceOptics::Geometric,
        ),
        (
            "single (0.4 µm)",
            Wavelengths::Single(0.4),
            SurfaceOptics::Wave,
        ),
        (
            "spectral (8)",
            Wavelengths::Spectral(spectral),
            SurfaceOptics::Wave,
        ),
    ];
    let time =
        |ps: &PreparedScene, settings: RenderSettings| -> Result<f64, Box<dyn std::error::Error>> {
            let mut runs = Vec::new();
            for _ in 0..a.runs {
                let t = Instant::now();
                render_prepared(ps, &settings, None, &|_| {})?;
                runs.push(t.elapsed().as_secs_f64());
            }
            Ok(median_of(runs))
        };
    println!(
        "  {:<16} {:>22} {:>22} {:>22}",
        "", "Direct: measured, scaled (paper)", "Indirect + env.", "All"
    );
    let mut preparations = Vec::new();
    for (k, (label, wavelengths, optics)) in modes.into_iter().enumerate() {
        let settings = RenderSettings {
            wavelengths,
            optics,
            indirect_sample_count: Some(a.spp_indirect),
            ..RenderSettings::default()
        };
        let pass = |passes| RenderSettings {
            passes,
            ..settings.clone()
        };
        let t = Instant::now();
        let ps = PreparedScene::new(&scene, &settings)?;
        let prep = t.elapsed().as_secs_f64();
        preparations.push(format!("{label} {prep:.2} s"));
        let d = time(&ps, pass(Passes::Direct))?;
        let i = time(&ps, pass(Passes::Indirect))?;
        let all = time(&ps, settings.clone())?;
        let (d_full, i_full) = (prep + d * pixels, i * pixels * samples);
        let min = |s: f64| s / 60.0;
        println!(
            "  {label:<16} {d:6.2} s, {:6.2} min ({:5.2} min)   {i:6.2} s, {:7.1} min ({:5.1} min)   {all:6.2} s, {:7.1} min ({:5.1} min)",
            min(d_full),
            min(paper_direct[k]),
            min(i_full),
            min(paper_indirect),
            min(d_full + i_full),
            min(paper_all[k])
        );
    }
    println!("  (the paper's Indirect + env. column is one figure for all three modes; measured: the renders after the preparation; scaled Direct adds the preparation, scaled All = scaled Direct + scaled Indirect)");
    println!("  preparation, once a mode: {}", preparations.join(", "));
    Ok(())
}

/// Median wall time in seconds of `runs` calls of `f`.
fn median(runs: u32, mut f: impl FnMut() -> waveglint::Result<()>) -> waveglint::Result<f64> {
    let mut t = Vec::new();
    for _ in 0..runs {
        let start = Instant::now();
        f()?;
        t.push(start.elapsed().as_secs_f64());
    }
    Ok(median_of(t))
}

/// The median of some timings (the upper one of an even count).
pub(crate) fn median_of(mut t: Vec<f64>) -> f64 {
    t.sort_by(f64::total_cmp);
    t[t.len() / 2]
}

/// Queries per second on [`scattered_queries`], in parallel (medians of
/// `runs` passes): one by one in the order drawn, and as one
/// [`WaveBrdf::eval_batch`], in turn; brute force one by one once, on a
/// smaller batch. Also the median over the rounds of batch / one by one.
fn point_queries(brdf: &WaveBrdf, n: usize, runs: u32) -> waveglint::Result<[f64; 4]> {
    let queries = scattered_queries(brdf.heightfield(), n);
    let rounds = interleaved_times(
        runs,
        [&|| one_by_one(brdf, Optics::Wave, &queries), &|| {
            brdf.eval_batch(Optics::Wave, &queries)
                .map(|f| drop(std::hint::black_box(f)))
        }],
    )?;
    let [wave, wave_batch] = [0, 1].map(|j| median_of(rounds.iter().map(|t| t[j]).collect()));
    let m = (n / 50).max(1);
    let brute = median(1, || one_by_one(brdf, Optics::Brute, &queries[..m]))?;
    let speedup = 1.0 / median_ratio(&rounds, 1, 0);
    Ok([
        n as f64 / wave,
        n as f64 / wave_batch,
        m as f64 / brute,
        speedup,
    ])
}

/// `n` queries at random x_c over `hf`, random ω_i with |ω_i.xy| < 0.7 and
/// ω_o within 0.3 of the mirror direction, λ = 0.5 µm (the same every call).
fn scattered_queries(hf: &Heightfield, n: usize) -> Vec<Query> {
    let [ex, ey] = hf.extent();
    let mut rng = Pcg64::seed_from_u64(7);
    let mut queries = Vec::with_capacity(n);
    while queries.len() < n {
        let (ix, iy) = (rng.random_range(-0.7..0.7), rng.random_range(-0.7..0.7));
        let (ox, oy) = (
            -ix + rng.random_range(-0.3..0.3),
            -iy + rng.random_range(-0.3..0.3),
        );
        let (Ok(incident), Ok(outgoing)) = (Direction::from_xy(ix, iy), Direction::from_xy(ox, oy))
        else {
            continue;
        };
        if (ox + ix).hypot(oy + iy) > 0.3 {
            continue;
        }
        queries.push(Query {
            center: [rng.random_range(0.0..ex), rng.random_range(0.0..ey)],
            incident,
            outgoing,
            wavelength: 0.5,
        });
    }
    queries
}

/// Evaluates `queries` one by one, in parallel.
fn one_by_one(brdf: &WaveBrdf, optics: Optics, queries: &[Query]) -> waveglint::Result<()> {
    use rayon::prelude::*;
    let f = queries.par_iter().map(|q| brdf.eval(optics, q));
    std::hint::black_box(f.collect::<waveglint::Result<Vec<f64>>>()?);
    Ok(())
}

/// Per round, the time of each of `jobs`, run in turn so that the machine's
/// drift hits them alike.
fn interleaved_times<const N: usize>(
    runs: u32,
    jobs: [&dyn Fn() -> waveglint::Result<()>; N],
) -> waveglint::Result<Vec<[f64; N]>> {
    let mut rounds = Vec::new();
    for _ in 0..runs {
        let mut t = [0.0; N];
        for (t, job) in t.iter_mut().zip(jobs) {
            let start = Instant::now();
            job()?;
            *t = start.elapsed().as_secs_f64();
        }
        rounds.push(t);
    }
    Ok(rounds)
}

/// The median over `rounds` of job `of`'s time over job `to`'s.
fn median_ratio<const N: usize>(rounds: &[[f64; N]], of: usize, to: usize) -> f64 {
    median_of(rounds.iter().map(|t| t[of] / t[to]).collect())
}

/// Accuracy at speed on a rough surface (rms slope 0.1): 1 and 2×2 linear
/// kernels and one curvature kernel per texel against the FFT ground truth,
/// each lobe pruned pixel by pixel.
fn subdivision() -> waveglint::Result<()> {
    let hf = Isotropic {
        rms_height: 0.7,
        correlation: 10.0,
    }
    .generate(512, 512, 1.0, 8)?;
    let settings = WaveSettings::default();
    let wi = Direction::from_xy(0.3, 0.2)?;
    let center = [100.5, 400.2];
    let grid = LobeGrid {
        resolution: 64,
        center: [-0.3, -0.2],
        half_width: 0.45,
    };
    let none = |_| {};
    let coarse = WaveBrdf::new(&hf, settings)?;
    let start = Instant::now();
    let truth = Lobe::compute(&coarse, Optics::Fft, center, wi, 0.5, grid, &none)?;
    let t_fft = start.elapsed().as_secs_f64();
    print!(
        "rough surface (rms slope {:.3}), 64² lobe: FFT {t_fft:.3} s",
        hf.stats().rms_slope[0]
    );
    for (kernel, n) in [
        (GaborKernel::Linear, 1),
        (GaborKernel::Linear, 2),
        (GaborKernel::Curvature, 1),
    ] {
        let settings = WaveSettings { kernel, ..settings };
        let brdf = WaveBrdf::subdivided(&hf, settings, n)?;
        let start = Instant::now();
        let l = Lobe::compute(&brdf, Optics::Wave, center, wi, 0.5, grid, &none)?;
        let t = start.elapsed().as_secs_f64();
        print!(
            ";  {kernel} {n}×{n}/texel {t:.3} s, {:.1}% rel. L2",
            100.0 * relative_l2(&l.values, &truth.values)
        );
    }
    println!();
    Ok(())
}

/// Whole-process times of the CLI's `lobe` on `hf` (saved to a temporary
/// file): one wavelength and `--spectral`, interleaved, medians of `runs`.
fn lobe_processes(hf: &Heightfield, runs: u32) -> waveglint::Result<()> {
    let dir = temp_dir()?;
    let file = dir.join("surface.exr");
    hf.save(&file)?;
    let [cx, cy] = hf.middle();
    let center = format!("{cx},{cy}");
    let args = |extra: &[&str]| -> Vec<String> {
        let mut v: Vec<String> = ["lobe", "--heightfield", &file.to_string_lossy()]
            .into_iter()
            .chain(["--center", &center, "--incident", "0.2,0.1", "--out"])
            .map(String::from)
            .collect();
        v.push(dir.join("lobe.exr").to_string_lossy().into_owned());
        v.extend(extra.iter().map(|s| s.to_string()));
        v
    };
    let (mut single, mut spectral) = (Vec::new(), Vec::new());
    for _ in 0..runs {
        single.push(run_self(&args(&[]))?.0);
        spectral.push(run_self(&args(&["--spectral"]))?.0);
    }
    let _ = std::fs::remove_dir_all(&dir);
    let (single, spectral) = (median_of(single), median_of(spectral));
    println!(
        "128² lobes, whole process (`waveglint lobe`: load, hierarchy, lobe, write): single {single:.3} s, --spectral {spectral:.3} s ({:.2}×)",
        spectral / single
    );
    Ok(())
}

/// `--big`: 0 (skip the figure) or a tile side.
fn big_side(s: &str) -> Result<usize, String> {
    match s.trim() {
        "0" => Ok(0),
        _ => crate::args::tile_side(s),
    }
}

/// Generates a big heightfield, saves it, and times a separate process that
/// loads it, builds the hierarchy and computes a small lobe, with its peak
/// resident memory.
fn big(n: usize) -> waveglint::Result<()> {
    let dir = temp_dir()?;
    let file: PathBuf = dir.join("big.exr");
    let hf: Heightfield = Isotropic::default().generate(n, n, 1.0, 3)?;
    hf.save(&file)?;
    drop(hf);
    let mut args: Vec<String> = ["lobe", "--heightfield"].map(String::from).to_vec();
    args.push(file.to_string_lossy().into_owned());
    args.extend(
        [
            "--incident",
            "0.2,0.1",
            "--resolution",
            "16",
            "--report-memory",
            "--out",
        ]
        .map(String::from),
    );
    args.push(dir.join("lobe.exr").to_string_lossy().into_owned());
    let mut runs = Vec::new();
    for _ in 0..3 {
        let (t, text) = run_self(&args)?;
        let peak = text
            .lines()
            .find_map(|l| l.strip_prefix("peak resident memory: "))
            .unwrap_or("?")
            .to_string();
        runs.push((t, peak));
    }
    let _ = std::fs::remove_dir_all(&dir);
    runs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (t, peak) = &runs[1];
    println!("{n}² heightfield: load + hierarchy + 16² lobe, whole process {t:.2} s, peak resident {peak} (median of 3)");
    Ok(())
}

/// A fresh temporary directory for this run's files.
fn temp_dir() -> waveglint::Result<PathBuf> {
    let dir = std::env::temp_dir().join(format!("waveglint-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).map_err(|e| waveglint::Error::Io {
        path: dir.clone(),
        source: e,
    })?;
    Ok(dir)
}

/// Runs this executable with `args`: wall seconds and standard output.
fn run_self(args: &[String]) -> waveglint::Result<(f64, String)> {
    let exe = std::env::current_exe().map_err(|e| waveglint::Error::Io {
        path: "waveglint".into(),
        source: e,
    })?;
    let start = Instant::now();
    let out = Command::new(&exe)
        .args(args)
        .output()
        .map_err(|e| waveglint::Error::Io {
            path: exe.clone(),
            source: e,
        })?;
    let t = start.elapsed().as_secs_f64();
    if !out.status.success() {
        return Err(waveglint::Error::Invalid(format!(
            "waveglint {} failed: {}",
            args.join(" "),
            String::from_utf8_lossy(&out.stderr)
        )));
    }
    Ok((t, String::from_utf8_lossy(&out.stdout).into_owned()))
}

/// CPU model, cores and the SIMD level the leaf loops use.
fn machine() -> String {
    let model = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines().find_map(|l| {
                l.strip_prefix("model name")
                    .map(|m| m.trim_start_matches([' ', '\t', ':']).to_string())
            })
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    format!(
        "{model}, {cores} threads, SIMD: {}",
        waveglint::simd::Simd::detect().describe()
    )
}
