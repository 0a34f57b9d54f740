//! A sinusoidal grating diffracts into orders at the grating equation's
//! directions with the strengths scalar theory predicts.
//!
//! Derivation. Let `H(x) = A sin(2πx/d)` and write `z = 2π ξ3 A/λ`. The
//! reflection function is `R = e^{−i z sin(2πx/d)}`, and by the Jacobi–Anger
//! expansion `e^{−i z sin θ} = Σ_n J_n(z) e^{−i n θ}`, so
//! `R(s) = Σ_n J_n(z) e^{−i2π n x/d}`. The transform of `w R` is then
//! `Σ_n J_n(z) F[w](v + (n/d, 0))`: copies of the coherence kernel's transform
//! centred at `v = ψ̄/λ = −(n/d, 0)`, i.e. at `ψ̄_x = −nλ/d` (the grating
//! equation, docs/physics.md). For `d ≫ σ_c⁻¹` they do not overlap, and since
//! `∫ |F[w](ψ̄/λ)|² dψ̄ = λ² ∫ |w|² = λ²`, order n carries
//! `∫ f_r cosθ_o dω_o = ξ1 λ² J_n(z)²`, ξ1 taken at the order's direction.
//! The Gabor kernels keep σ_c²/(σ_c² + σ_k²) of it (docs/physics.md, "Accuracy").

mod common;

use common::{dir, lobe, window};
use waveglint::optics::Model;
use waveglint::wave::{GaborKernel, Optics, WaveBrdf, WaveSettings};
use waveglint::Heightfield;

/// Bessel function of the first kind J_n(z) by its power series (|z| small).
fn bessel_j(n: i32, z: f64) -> f64 {
    let m = n.unsigned_abs() as i32;
    let mut term = (0.5 * z).powi(m) / (1..=m).map(f64::from).product::<f64>();
    let mut sum = 0.0;
    for k in 0..40 {
        sum += term;
        let k = f64::from(k);
        term *= -(0.25 * z * z) / ((k + 1.0) * (k + 1.0 + f64::from(m)));
    }
    if n < 0 && m % 2 == 1 {
        -sum
    } else {
        sum
    }
}

#[test]
fn bessel_series_matches_tabulated_values() {
    // Abramowitz & Stegun, Table 9.1.
    assert!((bessel_j(0, 1.0) - 0.765_197_686_6).abs() < 1e-9);
    assert!((bessel_j(1, 1.0) - 0.440_050_585_7).abs() < 1e-9);
    assert!((bessel_j(2, 2.0) - 0.352_834_028_6).abs() < 1e-9);
}

#[test]
fn grating_orders_follow_the_grating_equation_and_bessel_strengths() {
    let (a, d, lambda, texel) = (0.06, 8.0, 0.5, 0.25);
    // 32 texels a period, 8 periods across, 16 rows: the tiling repeats the grating exactly.
    let hf = Heightfield::from_fn(256, 16, texel, |x, _| {
        a * (std::f64::consts::TAU * x / d).sin()
    })
    .unwrap();
    let sigma_c = 10.0;
    for kernel in GaborKernel::ALL {
        let brdf = WaveBrdf::new(
            &hf,
            WaveSettings {
                model: Model::Rohs,
                coherence: sigma_c,
                kernel,
                ..WaveSettings::default()
            },
        )
        .unwrap();
        orders_match(&brdf, a, d, lambda, texel, sigma_c);
    }
}

/// The orders −2…2 of `brdf` on the grating `a sin(2πx/d)` sit at the
/// grating equation's directions with the Bessel strengths.
fn orders_match(brdf: &WaveBrdf, a: f64, d: f64, lambda: f64, texel: f64, sigma_c: f64) {
    let kernel = brdf.settings().kernel;
    let wi = dir(0.2, 0.1);
    let z = std::f64::consts::TAU * 2.0 * a / lambda;
    let keep = sigma_c * sigma_c / (sigma_c * sigma_c + 0.25 * texel * texel);
    for n in -2..=2 {
        let expected_x = -wi.x - f64::from(n) * lambda / d;
        let grid = window(40, [expected_x, -wi.y], 0.025);
        let l = lobe(brdf, Optics::Wave, [31.0, 2.0], wi, lambda, grid);
        // Position: the energy-weighted centroid of the order.
        let (mut sx, mut sy, mut s) = (0.0, 0.0, 0.0);
        for (k, &v) in l.values.iter().enumerate() {
            let xy = l.grid.xy(k / 40, k % 40);
            sx += v * xy[0];
            sy += v * xy[1];
            s += v;
        }
        let (cx, cy) = (sx / s, sy / s);
        assert!(
            (cx - expected_x).abs() < 5e-4 && (cy + wi.y).abs() < 5e-4,
            "{kernel}, order {n}: centroid ({cx:.5}, {cy:.5}), grating equation says ({expected_x:.5}, {:.5})",
            -wi.y
        );
        // Strength: ξ1 λ² J_n(z)², ξ1 at the order's direction.
        let wo = dir(expected_x, -wi.y);
        let xi1 = Model::Rohs.xi1(wi.z, wo.z, lambda);
        let expected = xi1 * lambda * lambda * bessel_j(n, z).powi(2) * keep;
        let got = l.albedo();
        // Curvature kernels follow the sinusoid's bend within each texel:
        // 0.02–0.1% from scalar theory here, against linear kernels' 0.4–1.6%.
        let bound = match kernel {
            GaborKernel::Linear => 0.02,
            GaborKernel::Curvature => 0.005,
        };
        assert!(
            (got - expected).abs() <= bound * expected,
            "{kernel}, order {n}: energy {got:.5}, scalar theory {expected:.5} (J_{n}({z:.3})² = {:.5})",
            bessel_j(n, z).powi(2)
        );
    }
}
