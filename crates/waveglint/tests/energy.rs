//! Energy of a flat surface (docs/physics.md, "Energy"): the lobe is a Gaussian around the
//! mirror direction and ∫ f_r cosθ_o dω_o = ξ1 ξ2² λ² = 1 for every model;
//! the Gabor kernels keep σ_c²/(σ_c² + σ_k²) = 0.9975 of it at σ_c = 10 µm.

mod common;

use common::{dir, lobe, window};
use waveglint::optics::Model;
use waveglint::wave::{Optics, WaveBrdf, WaveSettings};
use waveglint::Heightfield;

#[test]
fn flat_surface_albedo_is_one_for_every_model() {
    let hf = Heightfield::flat(96, 80, 1.0).unwrap();
    for model in Model::ALL {
        let brdf = WaveBrdf::new(
            &hf,
            WaveSettings {
                model,
                coherence: 10.0,
                ..WaveSettings::default()
            },
        )
        .unwrap();
        for inc in [[0.0, 0.0], [0.35, -0.2], [-0.7, 0.3]] {
            let wi = dir(inc[0], inc[1]);
            // The lobe's std in ω_o is λ/(2√2 π σ_c) ≈ 0.0056: a window of ±8 std.
            let grid = window(64, [-inc[0], -inc[1]], 0.045);
            // The FFT oracle sums directly for GHS-type models (R changes with
            // ω_o), too slow for a whole lobe here; it is checked on OHS and
            // R-OHS, as is the grid product, which only they allow.
            let oracles: &[Optics] = if model.depends_on_directions() {
                &[Optics::Wave]
            } else {
                &[Optics::Wave, Optics::Grid, Optics::Fft]
            };
            for &optics in oracles {
                let a = lobe(&brdf, optics, [13.0, 57.0], wi, 0.5, grid).albedo();
                assert!(
                    (a - 1.0).abs() <= 0.01,
                    "{model}, {optics}, incident {inc:?}: albedo {a:.5}, expected 1 ± 1%"
                );
            }
        }
    }
}

/// The whole-disc lobe of the contract (128², σ_c = 10 µm) cannot resolve a
/// 0.0056-wide Gaussian; at 512² it can, and the albedo is 1 again.
#[test]
fn full_disc_lobe_integrates_to_one() {
    let hf = Heightfield::flat(64, 64, 1.0).unwrap();
    let brdf = WaveBrdf::new(&hf, WaveSettings::default()).unwrap();
    let l = lobe(
        &brdf,
        Optics::Wave,
        [0.0, 0.0],
        dir(0.2, 0.1),
        0.5,
        waveglint::lobe::LobeGrid::full(512),
    );
    let a = l.albedo();
    assert!((a - 1.0).abs() <= 0.01, "albedo {a:.5}");
    // The peak sits at the mirror direction's pixel.
    let (k, _) = l
        .values
        .iter()
        .enumerate()
        .fold((0, 0.0), |m, (k, &v)| if v > m.1 { (k, v) } else { m });
    let xy = l.grid.xy(k / 512, k % 512);
    assert!(
        (xy[0] + 0.2).abs() < 2e-3 && (xy[1] + 0.1).abs() < 2e-3,
        "peak at {xy:?}"
    );
}
