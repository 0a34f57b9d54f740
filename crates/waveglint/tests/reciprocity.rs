//! Reciprocity: R-OHS, R-GHS and Kirchhoff give f(ω_i, ω_o) = f(ω_o, ω_i),
//! with linear and curvature kernels;
//! OHS and GHS do not (their ξ1 = c_o/(λ² c_i) is not symmetric).

mod common;

use common::dir;
use waveglint::heightfield::Isotropic;
use waveglint::optics::Model;
use waveglint::wave::{GaborKernel, Optics, Query, WaveBrdf, WaveSettings};

fn pairs() -> Vec<([f64; 2], [f64; 2])> {
    vec![
        ([0.3, 0.1], [-0.25, -0.15]),
        ([0.6, -0.2], [-0.5, 0.25]),
        ([0.0, 0.4], [0.05, -0.45]),
        ([-0.7, 0.0], [0.6, 0.1]),
    ]
}

fn f(brdf: &WaveBrdf, optics: Optics, wi: [f64; 2], wo: [f64; 2]) -> f64 {
    let q = Query {
        center: [70.2, 33.9],
        incident: dir(wi[0], wi[1]),
        outgoing: dir(wo[0], wo[1]),
        wavelength: 0.55,
    };
    brdf.eval(optics, &q).unwrap()
}

#[test]
fn reciprocal_models_are_reciprocal() {
    let hf = Isotropic {
        rms_height: 0.3,
        correlation: 5.0,
    }
    .generate(128, 128, 1.0, 9)
    .unwrap();
    for (model, kernel) in [Model::Rohs, Model::Rghs, Model::Kirchhoff]
        .into_iter()
        .flat_map(|m| GaborKernel::ALL.map(|k| (m, k)))
    {
        let brdf = WaveBrdf::new(
            &hf,
            WaveSettings {
                model,
                coherence: 10.0,
                kernel,
                ..WaveSettings::default()
            },
        )
        .unwrap();
        // The FFT ground truth has no kernels: once is enough.
        let optics: &[Optics] = match kernel {
            GaborKernel::Linear => &[Optics::Wave, Optics::Brute, Optics::Fft],
            GaborKernel::Curvature => &[Optics::Wave, Optics::Brute],
        };
        for &optics in optics {
            for (a, b) in pairs() {
                let (ab, ba) = (f(&brdf, optics, a, b), f(&brdf, optics, b, a));
                assert!(ab > 0.0, "{model} {kernel} {optics}: f = 0 at {a:?} {b:?}");
                let rel = (ab - ba).abs() / ab.max(ba);
                assert!(
                    rel <= 1e-4,
                    "{model} {kernel} {optics}: f({a:?},{b:?}) = {ab:.6e}, swapped {ba:.6e}, rel {rel:.2e}"
                );
            }
        }
    }
}

#[test]
fn ohs_and_ghs_are_not_reciprocal() {
    let hf = Isotropic {
        rms_height: 0.3,
        correlation: 5.0,
    }
    .generate(128, 128, 1.0, 9)
    .unwrap();
    for model in [Model::Ohs, Model::Ghs] {
        let brdf = WaveBrdf::new(
            &hf,
            WaveSettings {
                model,
                coherence: 10.0,
                ..WaveSettings::default()
            },
        )
        .unwrap();
        for (a, b) in pairs() {
            let (ab, ba) = (f(&brdf, Optics::Wave, a, b), f(&brdf, Optics::Wave, b, a));
            // Swapping turns ξ1 = c_o/(λ² c_i) into c_i/(λ² c_o): the ratio is (c_o/c_i)².
            let (ci, co) = (dir(a[0], a[1]).z, dir(b[0], b[1]).z);
            let expected = (co / ci).powi(2);
            let ratio = ab / ba;
            assert!(
                (ratio - expected).abs() <= 1e-4 * expected,
                "{model}: ratio {ratio:.6}, expected {expected:.6}"
            );
            assert!(
                (ratio - 1.0).abs() > 1e-3,
                "{model}: f({a:?},{b:?}) looks reciprocal"
            );
        }
    }
}
