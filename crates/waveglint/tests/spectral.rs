//! Spectral lobes (paper §5): K wavelengths from one traversal, combined
//! through the CIE 1931 colour-matching functions into linear sRGB.

mod common;

use common::{dir, window};
use waveglint::heightfield::Isotropic;
use waveglint::lobe::{relative_l2, Lobe};
use waveglint::optics::{BinSpacing, Model, SpectralSampling};
use waveglint::wave::{Optics, Query, WaveBrdf, WaveSettings};
use waveglint::Heightfield;

/// A flat surface reflects every wavelength fully, so its integrated spectral
/// lobe is grey: each sRGB channel within 1.5% of 1 (the Gabor kernels keep
/// 0.9975 of the energy at σ_c = 10 µm).
#[test]
fn flat_surface_spectral_lobe_is_grey() {
    let hf = Heightfield::flat(80, 80, 1.0).unwrap();
    let brdf = WaveBrdf::new(&hf, WaveSettings::default()).unwrap();
    let sampling = SpectralSampling::default();
    for inc in [[0.0, 0.0], [0.3, 0.2]] {
        // ±0.075 holds ±8 std of the widest (0.80 µm) lobe; 112 pixels give
        // 3 a std to the narrowest (0.39 µm).
        let grid = window(112, [-inc[0], -inc[1]], 0.075);
        let l = Lobe::compute_spectral(
            &brdf,
            Optics::Wave,
            [40.0, 40.0],
            dir(inc[0], inc[1]),
            &sampling,
            grid,
            &|_| {},
        )
        .unwrap();
        let rgb = l.albedo_rgb().unwrap();
        for (c, v) in ["R", "G", "B"].iter().zip(rgb) {
            assert!(
                (v - 1.0).abs() <= 0.015,
                "incident {inc:?}: {c} = {v:.5}, expected 1 ± 1.5% (rgb {rgb:?})"
            );
        }
    }
}

/// One traversal for all K wavelengths gives exactly what K separate
/// single-wavelength queries give (to 1e-4 relative).
#[test]
fn spectral_equals_separate_single_wavelength_queries() {
    let hf = Isotropic {
        rms_height: 0.3,
        correlation: 5.0,
    }
    .generate(160, 160, 1.0, 4)
    .unwrap();
    for model in [Model::Rohs, Model::Kirchhoff] {
        let brdf = WaveBrdf::new(
            &hf,
            WaveSettings {
                model,
                coherence: 10.0,
                ..WaveSettings::default()
            },
        )
        .unwrap();
        let sampling = SpectralSampling::new(8).unwrap();
        for (k, (wi, wo)) in [
            ([0.2, 0.1], [-0.25, -0.05]),
            ([0.0, 0.0], [0.1, 0.3]),
            ([-0.5, 0.2], [0.45, -0.3]),
        ]
        .into_iter()
        .enumerate()
        {
            let (wi, wo) = (dir(wi[0], wi[1]), dir(wo[0], wo[1]));
            let center = [13.0 + 50.0 * k as f64, 150.0];
            let spectral = brdf
                .eval_spectral(Optics::Wave, center, wi, wo, sampling.wavelengths())
                .unwrap();
            for (&lambda, &s) in sampling.wavelengths().iter().zip(&spectral) {
                let q = Query {
                    center,
                    incident: wi,
                    outgoing: wo,
                    wavelength: lambda,
                };
                let single = brdf.eval(Optics::Wave, &q).unwrap();
                let rel = (s - single).abs() / single.abs().max(1e-300);
                assert!(
                    single > 0.0 && rel <= 1e-4,
                    "{model} λ = {lambda}: spectral {s:.6e}, single {single:.6e}"
                );
            }
        }
    }
}

/// A grating's first order sits at ψ̄_x = −λ/d for each wavelength, so it runs
/// from blue nearest the mirror direction to red farthest out.
#[test]
fn grating_first_order_runs_from_blue_to_red() {
    let (a, d, texel) = (0.05, 8.0, 0.25);
    let hf = Heightfield::from_fn(256, 16, texel, |x, _| {
        a * (std::f64::consts::TAU * x / d).sin()
    })
    .unwrap();
    let brdf = WaveBrdf::new(&hf, WaveSettings::default()).unwrap();
    let sampling = SpectralSampling::default();
    let n = 48;
    // Normal incidence: order +1 at ω_o.x = −λ/d, from −0.049 (0.39 µm) to −0.100 (0.80 µm).
    let grid = window(n, [-0.075, 0.0], 0.04);
    let l = Lobe::compute_spectral(
        &brdf,
        Optics::Wave,
        [31.0, 2.0],
        dir(0.0, 0.0),
        &sampling,
        grid,
        &|_| {},
    )
    .unwrap();
    let k = sampling.bin_count();
    let row = n / 2;
    // Each wavelength peaks where the grating equation puts it.
    for (j, &lambda) in sampling.wavelengths().iter().enumerate() {
        let (col, _) = (0..n)
            .map(|c| (c, l.values[(row * n + c) * k + j]))
            .fold((0, 0.0), |m, (c, v)| if v > m.1 { (c, v) } else { m });
        let x = l.grid.xy(row, col)[0];
        let expected = -lambda / d;
        assert!(
            (x - expected).abs() <= l.grid.half_width / n as f64 * 1.01,
            "λ = {lambda}: peak at ω_o.x = {x:.4}, grating equation says {expected:.4}"
        );
    }
    // Colour: blue near the mirror direction, red farther out: at the first
    // orders of 0.448 µm (x = −0.056) and 0.683 µm (x = −0.085). (Beyond that
    // the eye barely sees the reddest bins, and blue's second order at
    // −2λ/d overlaps them.)
    let rgb = l.rgb.as_ref().unwrap();
    let at = |x: f64| {
        let col = ((x - (l.grid.center[0] - l.grid.half_width)) / (2.0 * l.grid.half_width)
            * n as f64) as usize;
        rgb[row * n + col]
    };
    let (inner, outer) = (at(-0.056), at(-0.0854));
    assert!(inner[2] > inner[0], "inner end is not blue: {inner:?}");
    assert!(outer[0] > outer[2], "outer end is not red: {outer:?}");
}

/// Wavenumber bins: edges ascending from 0.36 to 0.83 µm, equal steps in
/// 1/λ, samples at the wavenumber midpoints (an arithmetic progression in 1/λ,
/// each inside its bin), the colour-matching integrals adding up to the
/// equal-λ sampling's, and a constant spectrum grey.
#[test]
fn wavenumber_bins_are_equal_in_one_over_lambda() {
    for k in [1, 2, 5, 8, 16, 64] {
        let s = SpectralSampling::with_spacing(k, BinSpacing::Wavenumber).unwrap();
        let paper = SpectralSampling::new(k).unwrap();
        assert_eq!(s.spacing(), BinSpacing::Wavenumber);
        assert_eq!(paper.spacing(), BinSpacing::Wavelength);
        assert_eq!((s.bin_count(), s.edges().len()), (k, k + 1));
        let e = s.edges();
        assert!(
            (e[0] - 0.36).abs() < 1e-15 && (e[k] - 0.83).abs() < 1e-15,
            "{e:?}"
        );
        assert!(e.windows(2).all(|w| w[1] > w[0]), "K = {k}: {e:?}");
        // Equal steps in 1/λ, from 1/0.36 down to 1/0.83.
        let dk = (1.0 / 0.36 - 1.0 / 0.83) / k as f64;
        for w in e.windows(2) {
            let step = 1.0 / w[0] - 1.0 / w[1];
            assert!((step - dk).abs() <= 1e-12 * dk, "K = {k}: {step} vs {dk}");
        }
        // Samples: ascending in λ, each in its bin, at its wavenumber midpoint,
        // their wavenumbers in arithmetic progression.
        let nu: Vec<f64> = s.wavelengths().iter().map(|l| 1.0 / l).collect();
        for (j, (b, &l)) in s.bins().iter().zip(s.wavelengths()).enumerate() {
            assert!(b[0] < l && l < b[1], "K = {k}, bin {j}: {l} not in {b:?}");
            let mid = 0.5 * (1.0 / b[0] + 1.0 / b[1]);
            assert!((nu[j] - mid).abs() <= 1e-12 * mid, "K = {k}, bin {j}");
            let expect = 1.0 / 0.36 - (j as f64 + 0.5) * dk;
            assert!((nu[j] - expect).abs() <= 1e-12 * expect, "K = {k}, bin {j}");
        }
        for j in 2..k {
            let second = nu[j] - 2.0 * nu[j - 1] + nu[j - 2];
            assert!(second.abs() <= 1e-12 * nu[j], "K = {k}: Δ² = {second:e}");
        }
        // The bins' λ widths add to the range; blue bins are the narrow ones.
        let widths = s.bin_widths();
        assert!((widths.iter().sum::<f64>() - 0.47).abs() < 1e-14);
        assert!(widths.windows(2).all(|w| w[1] > w[0]), "{widths:?}");
        // The CMF integrals partition the same total as the paper's bins.
        for i in 0..3 {
            let total: f64 = s.cmf_integrals().iter().map(|c| c[i]).sum();
            let reference: f64 = paper.cmf_integrals().iter().map(|c| c[i]).sum();
            assert!(
                (total - reference).abs() <= 1e-12 * reference,
                "K = {k}, component {i}: {total} vs {reference}"
            );
        }
        for v in [1.0, 0.3, 2.5] {
            let rgb = s.to_rgb(&vec![v; k]);
            assert!(
                rgb.iter().all(|c| (c - v).abs() < 1e-12),
                "K = {k}: {rgb:?}"
            );
        }
    }
    // The paper's spacing is what `new` and `default` still give.
    assert_eq!(
        SpectralSampling::default(),
        SpectralSampling::new(8).unwrap()
    );
    assert_eq!(
        SpectralSampling::new(8).unwrap(),
        SpectralSampling::with_spacing(8, BinSpacing::Wavelength).unwrap()
    );
}

/// The colour of a spectral wave-optics lobe with 8 bins equal in 1/λ is
/// about as close to a fine reference (64 equal-λ bins) as the paper's 8
/// equal-λ bins are: the wavenumber spacing costs no accuracy worth the name.
/// Measured (relative L2 of the sRGB lobe): rough, speckled surface
/// 0.167 equal-λ / 0.157 wavenumber (8 bins under-resolve speckle colour
/// either way); smoother surface 0.018 / 0.025. Bounds: wavenumber ≤ 1.5 ×
/// equal-λ + 0.01, and each below twice what was measured.
#[test]
fn wavenumber_bins_colour_a_lobe_as_well_as_equal_lambda_bins() {
    // (rms height, correlation length, seed, bound on each error)
    for (rms_height, correlation, seed, bound) in [(0.3, 5.0, 11, 0.34), (0.1, 10.0, 5, 0.05)] {
        let hf = Isotropic {
            rms_height,
            correlation,
        }
        .generate(128, 128, 1.0, seed)
        .unwrap();
        let brdf = WaveBrdf::new(&hf, WaveSettings::default()).unwrap();
        let wi = dir(0.2, 0.1);
        let grid = window(40, [-0.2, -0.1], 0.3);
        let rgb = |s: &SpectralSampling| -> Vec<f64> {
            let l = Lobe::compute_spectral(&brdf, Optics::Wave, [64.0, 64.0], wi, s, grid, &|_| {})
                .unwrap();
            l.rgb.unwrap().into_iter().flatten().collect()
        };
        let reference = rgb(&SpectralSampling::new(64).unwrap());
        let error = |spacing| {
            let s = SpectralSampling::with_spacing(8, spacing).unwrap();
            relative_l2(&rgb(&s), &reference)
        };
        let (e_lambda, e_nu) = (error(BinSpacing::Wavelength), error(BinSpacing::Wavenumber));
        println!(
            "rms height {rms_height} µm, correlation {correlation} µm: sRGB lobe relative L2 \
             against 64 equal-λ bins: 8 equal-λ bins {e_lambda:.4}, 8 wavenumber bins {e_nu:.4}"
        );
        assert!(
            e_nu <= 1.5 * e_lambda + 0.01,
            "rms height {rms_height}: wavenumber {e_nu:.4} vs equal-λ {e_lambda:.4}"
        );
        assert!(
            e_lambda > 0.0 && e_lambda <= bound && e_nu > 0.0 && e_nu <= bound,
            "rms height {rms_height}: equal-λ {e_lambda:.4}, wavenumber {e_nu:.4}, bound {bound}"
        );
    }
}
