//! The geometric-optics comparison BRDF (docs/physics.md, "Geometric optics"; Yan et al.
//! 2016): the patch-NDF of Gaussian position-normal elements against closed
//! forms, its own brute force, binning of sampled normals, and the wave lobe
//! in the geometric limit.

use std::f64::consts::PI;

use waveglint::geometric::{binned_ndf, GeometricBrdf, GeometricSettings};
use waveglint::heightfield::Isotropic;
use waveglint::lobe::{relative_l2, Lobe, LobeGrid};
use waveglint::optics::{Direction, Model};
use waveglint::wave::{Optics, WaveBrdf, WaveSettings};
use waveglint::Heightfield;

fn dir(x: f64, y: f64) -> Direction {
    Direction::from_xy(x, y).expect("test directions lie inside the unit disc")
}

fn grid(resolution: usize, center: [f64; 2], half_width: f64) -> LobeGrid {
    LobeGrid {
        resolution,
        center,
        half_width,
    }
}

/// An isotropic surface of rms slope `slope` per axis: for the generator's
/// autocorrelation `h² exp(−r²/ℓ²)` the slope variance per axis is 2h²/ℓ².
fn isotropic(size: usize, correlation: f64, slope: f64, seed: u64) -> Heightfield {
    Isotropic {
        rms_height: slope * correlation / 2f64.sqrt(),
        correlation,
    }
    .generate(size, size, 1.0, seed)
    .expect("valid isotropic surface")
}

/// `[m0, mean x, mean y, cov xx, cov xy, cov yy]` of a lobe weighted by f
/// times the projected solid angle of each pixel (f cos θ_o dω_o).
fn moments(lobe: &Lobe) -> [f64; 6] {
    let (g, n) = (lobe.grid, lobe.grid.resolution);
    let a = g.pixel_area();
    let mut m = [0.0; 6];
    for row in 0..n {
        for col in 0..n {
            let w = lobe.values[row * n + col] * a;
            let [x, y] = g.xy(row, col);
            m[0] += w;
            m[1] += w * x;
            m[2] += w * y;
        }
    }
    let (mx, my) = (m[1] / m[0], m[2] / m[0]);
    for row in 0..n {
        for col in 0..n {
            let w = lobe.values[row * n + col] * a;
            let [x, y] = g.xy(row, col);
            m[3] += w * (x - mx) * (x - mx);
            m[4] += w * (x - mx) * (y - my);
            m[5] += w * (y - my) * (y - my);
        }
    }
    [m[0], mx, my, m[3] / m[0], m[4] / m[0], m[5] / m[0]]
}

/// The mirror direction of ω_i about the unit normal n.
fn reflect(wi: Direction, n: [f64; 3]) -> Direction {
    let d = 2.0 * (wi.x * n[0] + wi.y * n[1] + wi.z * n[2]);
    dir(d * n[0] - wi.x, d * n[1] - wi.y)
}

/// Every element of a flat surface is `N(s; 0, σ_r²)`, so D_P is that Gaussian
/// exactly, wherever the footprint lies.
#[test]
fn flat_plane_is_a_gaussian_of_the_roughness() {
    let hf = Heightfield::flat(64, 48, 1.0).unwrap();
    let sr = 0.007;
    let settings = GeometricSettings {
        footprint: 10.0,
        roughness: sr,
        ..GeometricSettings::default()
    };
    let b = GeometricBrdf::new(&hf, settings).unwrap();
    let mut worst: f64 = 0.0;
    for c in [[3.0, 4.0], [63.9, 0.1], [-100.0, 1e4]] {
        for s in [
            [0.0, 0.0],
            [sr, 0.0],
            [0.0, -2.0 * sr],
            [2.5 * sr, 1.5 * sr],
        ] {
            let want =
                (-(s[0] * s[0] + s[1] * s[1]) / (2.0 * sr * sr)).exp() / (2.0 * PI * sr * sr);
            let got = b.ndf(c, s);
            let rel = (got - want).abs() / want;
            worst = worst.max(rel);
            assert!(
                rel < 1e-12,
                "centre {c:?}, s = {s:?}: D_P = {got}, Gaussian {want}"
            );
        }
    }
    eprintln!("flat plane: worst relative error against N(s; 0, σ_r²) = {worst:.2e}");
}

/// A tilted plane H = a x + b y: D_P peaks at its projected normal
/// `(−a, −b)/√(1 + a² + b²)` with the Gaussian's peak `1/(2πσ_r²)`, and the
/// BRDF peaks at the mirror direction about that normal. The plane does not
/// tile, so the footprint stays away from the seams.
#[test]
fn tilted_plane_peaks_at_its_normal() {
    let (a, bb) = (0.1, -0.05);
    let hf = Heightfield::from_fn(128, 128, 1.0, |x, y| a * x + bb * y).unwrap();
    let sr = 0.005;
    let settings = GeometricSettings {
        footprint: 8.0,
        roughness: sr,
        ..GeometricSettings::default()
    };
    let b = GeometricBrdf::new(&hf, settings).unwrap();
    let c = [64.0, 64.0];
    assert!(b.radius() < 30.0, "the disc must not reach the seams");
    let q = (1.0 + a * a + bb * bb).sqrt();
    let n = [-a / q, -bb / q, 1.0 / q];
    let peak = 1.0 / (2.0 * PI * sr * sr);
    let at_normal = b.ndf(c, [n[0], n[1]]);
    assert!(
        (at_normal / peak - 1.0).abs() < 1e-5,
        "D_P at the normal {at_normal}, expected the peak {peak}"
    );
    // The largest value over a grid around the normal is the pixel nearest it.
    let g = grid(41, [n[0] + 0.0003, n[1] - 0.0002], 4.0 * sr);
    let (mut best, mut arg) = (0.0, [0.0, 0.0]);
    for row in 0..41 {
        for col in 0..41 {
            let s = g.xy(row, col);
            let v = b.ndf(c, s);
            if v > best {
                (best, arg) = (v, s);
            }
        }
    }
    let step = 2.0 * g.half_width / 41.0;
    assert!(
        (arg[0] - n[0]).abs() <= 0.5 * step && (arg[1] - n[1]).abs() <= 0.5 * step,
        "grid maximum at {arg:?}, normal at ({}, {})",
        n[0],
        n[1]
    );
    // f at the mirror direction about n: D_peak / (4 c_i c_o).
    let wi = dir(0.3, 0.2);
    let wo = reflect(wi, n);
    let f = b.eval(c, wi, wo);
    let want = peak / (4.0 * wi.z * wo.z);
    assert!(
        (f / want - 1.0).abs() < 1e-5,
        "f at the mirror direction {f}, expected {want}"
    );
    eprintln!(
        "tilted plane: D_P(n)/peak − 1 = {:.1e}, f(mirror)/expected − 1 = {:.1e}",
        at_normal / peak - 1.0,
        f / want - 1.0
    );
}

/// `∫ D_P ds = ∫ D cos θ_h dω_h = 1`, and at normal incidence the albedo
/// `∫ f cos θ_o dω_o = ∫ D h_z dω_h` is the same integral, on an isotropic
/// surface of rms slope 0.03 per axis. The grids' pixels are 0.0031 in s
/// (σ_r = 0.005 is 1.6 of them; the midpoint rule's error on a Gaussian is then
/// ~2·exp(−2π²·1.6²) ≈ 10⁻²¹), so the sums are exact far below the 1% asked.
#[test]
fn ndf_integrates_to_one() {
    let hf = isotropic(256, 10.0, 0.03, 11);
    let b = GeometricBrdf::new(&hf, GeometricSettings::default()).unwrap();
    let sg = grid(128, [0.0, 0.0], 0.2);
    let og = grid(128, [0.0, 0.0], 0.4);
    for c in [[40.0, 200.0], [128.5, 3.2], [250.0, 250.0]] {
        let mut sum = 0.0;
        for row in 0..sg.resolution {
            for col in 0..sg.resolution {
                sum += b.ndf(c, sg.xy(row, col));
            }
        }
        let integral = sum * sg.pixel_area();
        let albedo = b.lobe(c, dir(0.0, 0.0), og).unwrap().albedo();
        eprintln!(
            "centre {c:?}: ∫ D_P ds = {integral:.6}, albedo at normal incidence = {albedo:.6}"
        );
        assert!(
            (integral - 1.0).abs() < 0.01,
            "centre {c:?}: ∫ D_P ds = {integral}"
        );
        assert!((albedo - 1.0).abs() < 0.01, "centre {c:?}: albedo {albedo}");
    }
}

/// The pruned D_P equals the brute-force sum over every element of the disc:
/// a skipped element adds at most e⁻⁸ = 3.4·10⁻⁴ of its own peak where it is
/// skipped, and the normal boxes are much looser than that bound.
#[test]
fn pruned_equals_brute() {
    let hf = isotropic(128, 10.0, 0.03, 5);
    let b = GeometricBrdf::new(&hf, GeometricSettings::default()).unwrap();
    let c = [20.0, 100.0];
    let g = grid(48, [0.0, 0.0], 0.15);
    let (mut pruned, mut brute) = (Vec::new(), Vec::new());
    let (mut n_pruned, mut n_brute) = (0u64, 0u64);
    for row in 0..g.resolution {
        for col in 0..g.resolution {
            let (p, np) = b.ndf_counted(c, g.xy(row, col));
            let (q, nq) = b.ndf_brute_counted(c, g.xy(row, col));
            pruned.push(p);
            brute.push(q);
            n_pruned += np;
            n_brute += nq;
        }
    }
    let peak = brute.iter().cloned().fold(0.0, f64::max);
    let max_diff = pruned
        .iter()
        .zip(&brute)
        .map(|(p, q)| (p - q).abs())
        .fold(0.0, f64::max);
    let l2 = relative_l2(&pruned, &brute);
    eprintln!(
        "pruned vs brute: relative L2 {l2:.2e}, max |Δ|/peak {:.2e}; elements per query {:.0} vs {:.0}",
        max_diff / peak,
        n_pruned as f64 / pruned.len() as f64,
        n_brute as f64 / brute.len() as f64
    );
    assert!(l2 < 1e-3, "relative L2 {l2}");
    assert!(
        max_diff < 1e-3 * peak,
        "max difference {max_diff} vs peak {peak}"
    );
    assert!(
        n_pruned * 5 < n_brute,
        "pruning evaluated {n_pruned} of {n_brute}"
    );
}

/// Elements against binning of 4·10⁶ sampled bicubic normals, on 32² bins
/// over s (σ_c = 10 µm, σ_r = 0.005, ℓ = 10 texels, rms slope 0.03). The
/// elements' D_P is averaged over each bin (4×4 points). A bin's count is
/// binomial, so binning's expected relative L2 error is
/// `ε = √(Σ_b p_b (1 − p_b) / N) / (A ‖D‖)` with p_b = D_b A (0.0078 here).
/// The two are different models of the surface between texel centres
/// (Gaussian-blended linearised normals against the bicubic's), which differ
/// by a systematic 0.71% here, measured with 1.6·10⁷ samples (0.45% at
/// ℓ = 20, 1.7% at ℓ = 5; σ_h = 0.4 l or 0.6 l double it). The bound is
/// `√((1.5 ε)² + 1%²)`.
#[test]
fn elements_agree_with_binning() {
    let hf = isotropic(256, 10.0, 0.03, 23);
    let settings = GeometricSettings::default();
    let b = GeometricBrdf::new(&hf, settings).unwrap();
    let c = [77.0, 131.0];
    let g = grid(32, [0.0, 0.0], 0.12);
    let samples = 4_000_000;
    let binned = binned_ndf(&hf, c, settings, g, samples, 99).unwrap();
    let n = g.resolution;
    let sub = 4;
    let h = 2.0 * g.half_width / n as f64;
    let mut elements = Vec::with_capacity(n * n);
    for row in 0..n {
        for col in 0..n {
            let [x, y] = g.xy(row, col);
            let mut acc = 0.0;
            for i in 0..sub {
                for j in 0..sub {
                    let ox = ((i as f64 + 0.5) / sub as f64 - 0.5) * h;
                    let oy = ((j as f64 + 0.5) / sub as f64 - 0.5) * h;
                    acc += b.ndf(c, [x + ox, y + oy]);
                }
            }
            elements.push(acc / (sub * sub) as f64);
        }
    }
    let a = g.pixel_area();
    let inside: f64 = elements.iter().sum::<f64>() * a;
    let var: f64 = elements.iter().map(|d| d * a * (1.0 - d * a)).sum::<f64>() / samples as f64;
    let norm = elements.iter().map(|d| d * d).sum::<f64>().sqrt();
    let noise = var.sqrt() / (a * norm);
    let err = relative_l2(&binned, &elements);
    eprintln!(
        "elements vs binning: relative L2 {err:.4}, expected binomial noise {noise:.4}, \
         excess {:.4}, mass in window {inside:.4}",
        (err * err - noise * noise).max(0.0).sqrt()
    );
    assert!(inside > 0.99, "the window holds only {inside} of D_P");
    let bound = ((1.5 * noise).powi(2) + 0.01f64.powi(2)).sqrt();
    assert!(
        err < bound,
        "relative L2 {err:.4} against an expected noise of {noise:.4} (bound {bound:.4})"
    );
}

/// The geometric limit (docs/physics.md, "Geometric optics"): bumps of ℓ = 40 µm with rms
/// slope 0.03 per axis (heights 0.85 µm: phases of tens of radians) at
/// λ = 0.5 µm, σ_c = 20 µm, normal incidence, three footprints.
///
/// The model is Kirchhoff, whose stationary-phase limit is geometric optics
/// exactly: its phase ξ3 = c_i + c_o = ψ_z puts the reflection of slope H' at
/// ψ̄ = −ψ_z H', i.e. ω_h ∝ (−H', 1), and its ξ2 = ψ·m/m_z carries the
/// Jacobian, so the energies agree too. (R-OHS, ψ̄ = −2H', is paraxial: its
/// covariances come out 1–2% larger here, O(|s|²).)
///
/// What the two lobes share is set by [`GeometricSettings::matching_wave`]:
/// the wave intensity weights the surface by |w|² (std σ_c/√2) cut where the
/// kernels are cut (3σ_c, i.e. 3√2 of those standard deviations), and blurs
/// ψ̄ by λ/(2√2πσ_c) = 0.0028 (a roughness of half that in s). The first
/// moments (mean ω_o.xy) and second (covariance) of f cos θ_o over a window of
/// ±5 geometric standard deviations then agree up to: one Gabor kernel per
/// texel (a few 10⁻³ on so smooth a surface), interference between the
/// footprint's reflecting points, which the moments average out, and pixel
/// sampling of that speckle, whose grain (≈ the blur, 0.0028) is near the
/// pixels (0.0045–0.0056): measured ≤ 0.2% for both moments and 0.15% in
/// energy; halving the pixels changes nothing, but doubling them (a lobe twice
/// as wide) moved the covariance by up to 2.6%. Tolerances: means within 2%
/// of the lobe's standard deviation, covariances within 2% (Frobenius),
/// energies within 1%.
#[test]
fn wave_lobe_approaches_geometric_lobe() {
    let hf = isotropic(256, 40.0, 0.03, 3);
    let (sc, lambda) = (20.0, 0.5);
    let wave = WaveBrdf::new(
        &hf,
        WaveSettings {
            model: Model::Kirchhoff,
            coherence: sc,
            ..WaveSettings::default()
        },
    )
    .unwrap();
    let geo = GeometricBrdf::new(&hf, GeometricSettings::matching_wave(sc, lambda)).unwrap();
    let wi = dir(0.0, 0.0);
    for c in [[128.0, 128.0], [40.0, 200.0], [200.0, 60.0]] {
        // Find the geometric lobe on the whole disc, then frame both on it.
        let coarse = moments(&geo.lobe(c, wi, grid(128, [0.0, 0.0], 0.95)).unwrap());
        let spread = coarse[3].max(coarse[5]).sqrt();
        let g = grid(128, [coarse[1], coarse[2]], 5.0 * spread);
        let mg = moments(&geo.lobe(c, wi, g).unwrap());
        let lw = Lobe::compute(&wave, Optics::Wave, c, wi, lambda, g, &|_| {}).unwrap();
        let mw = moments(&lw);
        let std = (0.5 * (mg[3] + mg[5])).sqrt();
        let dmean = ((mw[1] - mg[1]).powi(2) + (mw[2] - mg[2]).powi(2)).sqrt();
        let frob = |m: &[f64; 6]| (m[3] * m[3] + 2.0 * m[4] * m[4] + m[5] * m[5]).sqrt();
        let dcov = [0.0, 0.0, 0.0, mw[3] - mg[3], mw[4] - mg[4], mw[5] - mg[5]];
        let rel_cov = frob(&dcov) / frob(&mg);
        eprintln!(
            "centre {c:?}: window ±{:.3} at ({:.3}, {:.3}); energy wave {:.4} geo {:.4}; \
             mean wave ({:.4}, {:.4}) geo ({:.4}, {:.4}), |Δ| = {:.4} std; \
             cov wave [{:.3e} {:.3e} {:.3e}] geo [{:.3e} {:.3e} {:.3e}], rel {:.4}",
            g.half_width,
            g.center[0],
            g.center[1],
            mw[0],
            mg[0],
            mw[1],
            mw[2],
            mg[1],
            mg[2],
            dmean / std,
            mw[3],
            mw[4],
            mw[5],
            mg[3],
            mg[4],
            mg[5],
            rel_cov
        );
        assert!(
            (mw[0] / mg[0] - 1.0).abs() < 0.01,
            "centre {c:?}: energy wave {} vs geometric {}",
            mw[0],
            mg[0]
        );
        assert!(
            dmean < 0.02 * std,
            "centre {c:?}: means differ by {:.4} std",
            dmean / std
        );
        assert!(
            rel_cov < 0.02,
            "centre {c:?}: covariances differ by {rel_cov:.4}"
        );
    }
}

/// f(ω_i, ω_o) = f(ω_o, ω_i): the half vector and c_i c_o are symmetric.
#[test]
fn eval_is_reciprocal() {
    let hf = isotropic(64, 8.0, 0.05, 2);
    let b = GeometricBrdf::new(&hf, GeometricSettings::default()).unwrap();
    for (i, o) in [([0.1, 0.2], [-0.15, -0.1]), ([0.5, -0.3], [-0.45, 0.35])] {
        let (wi, wo) = (dir(i[0], i[1]), dir(o[0], o[1]));
        let (f, g) = (b.eval([3.0, 9.0], wi, wo), b.eval([3.0, 9.0], wo, wi));
        assert!((f - g).abs() <= 1e-12 * f.abs().max(1e-300), "{f} vs {g}");
    }
}
