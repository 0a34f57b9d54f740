//! Curvature Gabor kernels (docs/physics.md, "Curvature kernels") against
//! the FFT ground truth, against brute force, and where they must equal the
//! linear kernels.

mod common;

use common::{dir, lobe, window};
use waveglint::heightfield::Isotropic;
use waveglint::lobe::{relative_l2, LobeGrid};
use waveglint::optics::Model;
use waveglint::wave::{GaborKernel, Optics, Query, WaveBrdf, WaveSettings};
use waveglint::Heightfield;

fn settings(model: Model, kernel: GaborKernel, coherence: f64) -> WaveSettings {
    WaveSettings {
        model,
        coherence,
        kernel,
        ..WaveSettings::default()
    }
}

/// One curvature kernel per texel against the FFT ground truth of the
/// bicubic surface, R-OHS, λ = 0.5 µm, three incidences and σ_c = 10 and
/// 15 µm, through the pruned evaluator: ≤ 1% relative L2 on a smooth
/// surface (rms slope 0.035) and ≤ 2% on a rough one (0.10), where linear
/// kernels are 1.5–2.6% and 10–12% off (measured: 0.7–1.1% and 1.0–1.5%).
#[test]
fn one_curvature_kernel_per_texel_matches_the_fft() {
    let smooth = Isotropic {
        rms_height: 0.4,
        correlation: 16.0,
    }
    .generate(1024, 1024, 1.0, 42)
    .unwrap();
    let rough = Isotropic {
        rms_height: 0.7,
        correlation: 10.0,
    }
    .generate(512, 512, 1.0, 8)
    .unwrap();
    for (name, hf, bound, slope) in [
        ("smooth", &smooth, 0.01, 0.035),
        ("rough", &rough, 0.02, 0.10),
    ] {
        let s = hf.stats().rms_slope;
        assert!(
            (s[0] - slope).abs() < 0.1 * slope,
            "{name}: rms slope {s:?}"
        );
        for sc in [10.0, 15.0] {
            let linear = WaveBrdf::new(hf, settings(Model::Rohs, GaborKernel::Linear, sc)).unwrap();
            let curved =
                WaveBrdf::new(hf, settings(Model::Rohs, GaborKernel::Curvature, sc)).unwrap();
            for (inc, center) in [
                ([0.0, 0.0], [256.0, 256.0]),
                ([0.3, 0.1], [100.5, 400.2]),
                ([-0.4, 0.25], [500.0, 3.0]),
            ] {
                let wi = dir(inc[0], inc[1]);
                let grid = window(48, [-inc[0], -inc[1]], 0.45);
                let truth = lobe(&linear, Optics::Fft, center, wi, 0.5, grid);
                let err = |brdf| {
                    relative_l2(
                        &lobe(brdf, Optics::Wave, center, wi, 0.5, grid).values,
                        &truth.values,
                    )
                };
                let (el, ec) = (err(&linear), err(&curved));
                eprintln!(
                    "{name}, σ_c {sc}, incident {inc:?}: linear {:.2}%, curvature {:.2}%",
                    100.0 * el,
                    100.0 * ec
                );
                assert!(
                    ec <= bound,
                    "{name}, σ_c {sc}, incident {inc:?}: curvature kernels {:.2}% > {:.0}%",
                    100.0 * ec,
                    100.0 * bound
                );
                assert!(el > 1.3 * ec, "{name}: linear {el:.4} vs curvature {ec:.4}");
            }
        }
    }
}

fn rough_small() -> Heightfield {
    // rms slope per axis ≈ 0.1 at a correlation of 4 texels: strong
    // curvature, so the widened directional windows have work to do.
    Isotropic {
        rms_height: 0.3,
        correlation: 4.0,
    }
    .generate(256, 192, 1.0, 11)
    .unwrap()
}

/// The pruned evaluator with curvature kernels (its f32 complex Gaussian and
/// its widened windows, `pruned/curved.rs`) against brute force in f64 over
/// the whole disc: ≤ 2e-3 relative L2 over a lobe, for three models and two
/// incidences, and for several wavelengths sharing a traversal.
#[test]
fn pruned_curvature_kernels_match_brute_force() {
    let hf = rough_small();
    for model in [Model::Rohs, Model::Ghs, Model::Kirchhoff] {
        let brdf = WaveBrdf::new(&hf, settings(model, GaborKernel::Curvature, 10.0)).unwrap();
        for inc in [[0.0, 0.0], [0.4, -0.3]] {
            let wi = dir(inc[0], inc[1]);
            let grid = LobeGrid::full(48);
            let w = lobe(&brdf, Optics::Wave, [100.3, 60.7], wi, 0.5, grid);
            let b = lobe(&brdf, Optics::Brute, [100.3, 60.7], wi, 0.5, grid);
            assert!(b.values.iter().any(|&v| v > 0.0));
            let e = relative_l2(&w.values, &b.values);
            assert!(
                e <= 2e-3,
                "{model} incident {inc:?}: relative L2 {e:.3e} > 2e-3"
            );
        }
    }
    // Several wavelengths in one traversal (the renderer's spectral query)
    // equal one brute-force query each.
    let brdf = WaveBrdf::new(&hf, settings(Model::Rohs, GaborKernel::Curvature, 10.0)).unwrap();
    let wavelengths = [0.4, 0.47, 0.55, 0.62, 0.7];
    let (wi, mut worst) = (dir(0.2, 0.1), 0.0f64);
    for wo in [dir(-0.2, -0.1), dir(-0.25, -0.05), dir(-0.1, -0.2)] {
        for center in [[12.0, 180.0], [128.5, 96.2]] {
            let f = brdf
                .eval_spectral(Optics::Wave, center, wi, wo, &wavelengths)
                .unwrap();
            for (&l, &fw) in wavelengths.iter().zip(&f) {
                let q = Query {
                    center,
                    incident: wi,
                    outgoing: wo,
                    wavelength: l,
                };
                let fb = brdf.eval(Optics::Brute, &q).unwrap();
                worst = worst.max((fw - fb).abs() / fb.max(1e-3));
            }
        }
    }
    assert!(worst <= 2e-3, "spectral against brute force: {worst:.2e}");
}

/// Strong curvature (correlation 2 texels: τρ of order 1, a kernel's
/// window widened up to about twofold, `TermConstants::grow_with`): the
/// pruned evaluator still matches brute force to 2e-3 over whole lobes,
/// which it does not with the windows left at the linear kernels' width.
#[test]
fn widened_windows_keep_strongly_curved_kernels() {
    let hf = Isotropic {
        rms_height: 0.3,
        correlation: 2.0,
    }
    .generate(128, 128, 1.0, 5)
    .unwrap();
    let brdf = WaveBrdf::new(&hf, settings(Model::Rohs, GaborKernel::Curvature, 10.0)).unwrap();
    for inc in [[0.0, 0.0], [0.3, -0.2]] {
        let wi = dir(inc[0], inc[1]);
        let grid = LobeGrid::full(48);
        let w = lobe(&brdf, Optics::Wave, [60.3, 70.7], wi, 0.5, grid);
        let b = lobe(&brdf, Optics::Brute, [60.3, 70.7], wi, 0.5, grid);
        let e = relative_l2(&w.values, &b.values);
        eprintln!("incident {inc:?}: relative L2 {e:.3e}");
        assert!(e <= 2e-3, "incident {inc:?}: relative L2 {e:.3e} > 2e-3");
    }
}

/// Where the Hessian vanishes a curvature kernel is a linear one: on a
/// surface that is flat up to a constant, both kernels give the same lobe
/// to f32 rounding, so the flat surface's energy is unchanged.
#[test]
fn a_flat_surface_is_unchanged() {
    let hf = Heightfield::from_fn(96, 96, 1.0, |_, _| 0.37).unwrap();
    let wi = dir(0.3, -0.2);
    let grid = window(32, [-0.3, 0.2], 0.1);
    let l = |kernel| {
        let brdf = WaveBrdf::new(&hf, settings(Model::Rohs, kernel, 10.0)).unwrap();
        lobe(&brdf, Optics::Wave, [40.0, 50.0], wi, 0.5, grid)
    };
    let (a, b) = (l(GaborKernel::Linear), l(GaborKernel::Curvature));
    let e = relative_l2(&b.values, &a.values);
    assert!(e <= 1e-5, "flat surface: curvature against linear {e:.2e}");
    assert!((a.albedo() - b.albedo()).abs() <= 1e-5 * a.albedo());
    assert!(a.albedo() > 0.5, "the window misses the mirror lobe");
}

/// Curvature kernels are never tabled, and a grid lobe asks for linear
/// kernels: both say so rather than computing something else.
#[test]
fn grid_lobes_and_tables_need_linear_kernels() {
    let hf = rough_small();
    let brdf = WaveBrdf::new(&hf, settings(Model::Rohs, GaborKernel::Curvature, 10.0))
        .unwrap()
        .with_wavelengths(&[0.5]);
    assert_eq!(brdf.phase_table_bytes(), 0);
    assert!(!brdf.evaluates_grids());
    let err = brdf
        .eval_grid([10.0, 10.0], dir(0.1, 0.1), 0.5, &[0.0], &[0.0])
        .unwrap_err();
    assert!(err.to_string().contains("linear kernels"), "{err}");
}

/// `--subdivide 2` with curvature kernels: the sub-kernels' Hessians are
/// second differences of the bicubic interpolant sampled at l/2, and they
/// stay as accurate as one curvature kernel a texel on the rough surface
/// (≤ 2%, and better than 2×2 linear kernels; measured 0.94%, against 1.10%
/// for one curvature kernel a texel and 3.0% for 2×2 linear kernels).
#[test]
fn subdivided_curvature_kernels_stay_accurate() {
    let rough = Isotropic {
        rms_height: 0.7,
        correlation: 10.0,
    }
    .generate(512, 512, 1.0, 8)
    .unwrap();
    let (wi, center) = (dir(0.3, 0.1), [100.5, 400.2]);
    let grid = window(48, [-0.3, -0.1], 0.45);
    let brdf =
        |kernel, n| WaveBrdf::subdivided(&rough, settings(Model::Rohs, kernel, 10.0), n).unwrap();
    let truth = lobe(
        &brdf(GaborKernel::Linear, 1),
        Optics::Fft,
        center,
        wi,
        0.5,
        grid,
    );
    let err = |kernel, n| {
        relative_l2(
            &lobe(&brdf(kernel, n), Optics::Wave, center, wi, 0.5, grid).values,
            &truth.values,
        )
    };
    let (c1, c2, l2) = (
        err(GaborKernel::Curvature, 1),
        err(GaborKernel::Curvature, 2),
        err(GaborKernel::Linear, 2),
    );
    eprintln!(
        "curvature 1×1 {:.2}%, 2×2 {:.2}%; linear 2×2 {:.2}%",
        100.0 * c1,
        100.0 * c2,
        100.0 * l2
    );
    assert!(
        c2 <= 0.02 && c2 < l2,
        "curvature 2×2 {c2:.4}, linear 2×2 {l2:.4}"
    );
}
