//! Finer Gabor kernels (paper Fig. 7): n×n kernels per texel on the bicubic
//! interpolant approach the FFT ground truth on a rough surface, where one
//! kernel per texel does not (docs/physics.md, "Accuracy"; issue 4).

mod common;

use common::{dir, lobe, window};
use waveglint::heightfield::Isotropic;
use waveglint::lobe::relative_l2;
use waveglint::wave::{Optics, WaveBrdf, WaveSettings};

/// rms slope ≈ 0.1 per axis (h = 0.7 µm, ℓ = 10 µm), λ = 0.5 µm, σ_c = 10 µm,
/// R-OHS: one kernel per texel is off by about 10% (8–11% here), 2×2
/// kernels are within 6% (2–3% here).
#[test]
fn two_by_two_kernels_per_texel_reach_six_percent_on_a_rough_surface() {
    let hf = Isotropic {
        rms_height: 0.7,
        correlation: 10.0,
    }
    .generate(512, 512, 1.0, 8)
    .unwrap();
    let s = hf.stats();
    assert!(
        (0.09..0.11).contains(&s.rms_slope[0]),
        "rms slope {:?}",
        s.rms_slope
    );
    let settings = WaveSettings::default();
    let coarse = WaveBrdf::new(&hf, settings).unwrap();
    let fine = WaveBrdf::subdivided(&hf, settings, 2).unwrap();
    for (inc, center) in [([0.0, 0.0], [256.0, 256.0]), ([0.3, 0.2], [100.5, 400.2])] {
        let wi = dir(inc[0], inc[1]);
        let grid = window(48, [-inc[0], -inc[1]], 0.45);
        let truth = lobe(&coarse, Optics::Fft, center, wi, 0.5, grid);
        let e1 = relative_l2(
            &lobe(&coarse, Optics::Wave, center, wi, 0.5, grid).values,
            &truth.values,
        );
        let e2 = relative_l2(
            &lobe(&fine, Optics::Wave, center, wi, 0.5, grid).values,
            &truth.values,
        );
        eprintln!(
            "incident {inc:?}: 1 kernel/texel {:.1}%, 2×2 {:.1}%",
            100.0 * e1,
            100.0 * e2
        );
        assert!(
            e2 <= 0.06,
            "incident {inc:?}: 2×2 kernels per texel {:.2}% > 6%",
            100.0 * e2
        );
        assert!(
            e1 > 1.5 * e2,
            "incident {inc:?}: subdividing did not help: {e1:.4} vs {e2:.4}"
        );
    }
}

/// A subdivision whose kernels would exceed 2²⁸ is refused with a sentence
/// that names the sizes, before anything is allocated (5 × 4096 a side
/// would be 1.6 GiB of heights).
#[test]
fn oversized_subdivisions_are_refused() {
    let hf = waveglint::Heightfield::flat(4096, 4096, 1.0).unwrap();
    // Not unwrap_err: on failure it would print all 4·10⁸ heights.
    let Err(err) = hf.subdivided(5) else {
        panic!("a 20480×20480 subdivision was allowed");
    };
    let err = err.to_string();
    assert!(
        err.contains("20480×20480 kernels") && err.contains("268435456"),
        "{err}"
    );
    assert!(hf.subdivided(17).is_err());
}
