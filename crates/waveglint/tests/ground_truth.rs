//! The Gabor evaluator against the FFT ground truth (paper §6.1, Fig. 11).

mod common;

use common::{dir, lobe, window};
use waveglint::heightfield::Isotropic;
use waveglint::lobe::relative_l2;
use waveglint::optics::Model;
use waveglint::wave::{Optics, WaveBrdf, WaveSettings};

/// A smooth 1024² isotropic surface, rms slope ≈ 0.035 per axis
/// (h = 0.4 µm, ℓ = 16 µm: √2 h/ℓ = 0.035), λ = 0.5 µm, σ_c = 10 µm, R-OHS,
/// at normal and two oblique incidences: relative L2 ≤ 3% (issue 2).
///
/// Why not 0: one kernel per texel over-weights the surface's spectrum at
/// frequency v by about π²(vl)²/2 (the kernel's directional Gaussian times its
/// slope term), so the error is set by the correlation length against the
/// texel, 1–2% here.
#[test]
fn gabor_matches_fft_on_a_smooth_surface() {
    let hf = Isotropic {
        rms_height: 0.4,
        correlation: 16.0,
    }
    .generate(1024, 1024, 1.0, 42)
    .unwrap();
    let s = hf.stats();
    for a in 0..2 {
        assert!(
            (0.03..0.04).contains(&s.rms_slope[a]),
            "rms slope {:?} is not ≈ 0.035",
            s.rms_slope
        );
    }
    let brdf = WaveBrdf::new(
        &hf,
        WaveSettings {
            model: Model::Rohs,
            coherence: 10.0,
            ..WaveSettings::default()
        },
    )
    .unwrap();
    for (inc, center) in [
        ([0.0, 0.0], [512.0, 512.0]),
        ([0.3, 0.2], [200.5, 731.2]),
        ([-0.5, 0.45], [1000.0, 3.0]),
    ] {
        let wi = dir(inc[0], inc[1]);
        // The lobe lives within ~0.2 of the mirror direction; image that window finely.
        let grid = window(64, [-inc[0], -inc[1]], 0.25);
        let f = lobe(&brdf, Optics::Fft, center, wi, 0.5, grid);
        // Pruned, and unpruned as the grid product.
        for optics in [Optics::Wave, Optics::Grid] {
            let g = lobe(&brdf, optics, center, wi, 0.5, grid);
            let e = relative_l2(&g.values, &f.values);
            eprintln!(
                "incident {inc:?}: Gabor ({optics}) vs FFT relative L2 {:.2}%",
                100.0 * e
            );
            assert!(
                e <= 0.03,
                "incident {inc:?}: Gabor ({optics}) vs FFT relative L2 {:.2}% > 3%",
                100.0 * e
            );
        }
        // And the comparison is not vacuous: the lobe carries the energy.
        assert!(
            f.albedo() > 0.9,
            "FFT lobe holds only {:.3} of the energy",
            f.albedo()
        );
    }
}
