//! `--subdivide auto` (`wave::accuracy::plan`) against the FFT ground truth:
//! on surfaces the error model was not fitted to (other seeds and
//! correlation lengths), the subdivision and position cut it picks reach
//! the target, and its prediction bounds the measurement
//! (docs/physics.md, "Accuracy").

mod common;

use common::{dir, lobe, window};
use waveglint::heightfield::Isotropic;
use waveglint::lobe::relative_l2;
use waveglint::wave::accuracy::{plan, Roughness};
use waveglint::wave::{GaborKernel, Optics, WaveBrdf, WaveSettings};

/// Isotropic surfaces of correlation 3, 8 and 16 µm (rms slope 0.04–0.08),
/// σ_c = 7 and 12 µm, λ = 0.45 µm, two incidences: curvature kernels at a
/// 1% target and linear ones at 3%.
#[test]
fn automatic_subdivision_meets_its_target() {
    let lambda = 0.45;
    let mut worst_ratio: f64 = 0.0;
    for (correlation, slope, seed) in [(3.0, 0.06, 21), (8.0, 0.08, 22), (16.0, 0.04, 23)] {
        let hf = Isotropic {
            rms_height: slope * correlation / 2f64.sqrt(),
            correlation,
        }
        .generate(256, 256, 1.0, seed)
        .unwrap();
        let roughness = Roughness::of(&hf);
        for coherence in [7.0, 12.0] {
            for (kernel, target) in [(GaborKernel::Curvature, 0.01), (GaborKernel::Linear, 0.03)] {
                let settings = WaveSettings {
                    kernel,
                    coherence,
                    ..WaveSettings::default()
                };
                let p = plan(&roughness, &settings, lambda, target).unwrap();
                assert!(p.predicted.total <= target, "{p:?}");
                let settings = WaveSettings {
                    position_cut: p.position_cut,
                    ..settings
                };
                let brdf = WaveBrdf::subdivided(&hf, settings, p.subdivide).unwrap();
                for (inc, center) in [([0.0, 0.0], [128.0, 128.0]), ([0.3, 0.2], [50.5, 200.2])] {
                    let wi = dir(inc[0], inc[1]);
                    let grid = window(40, [-inc[0], -inc[1]], 0.45);
                    let truth = lobe(&brdf, Optics::Fft, center, wi, lambda, grid);
                    let got = lobe(&brdf, Optics::Wave, center, wi, lambda, grid);
                    let e = relative_l2(&got.values, &truth.values);
                    eprintln!(
                        "ℓ {correlation} σ_c {coherence} {kernel} {inc:?}: {n}×{n}, cut {c}: measured {:.2}%, predicted {:.2}%",
                        100.0 * e,
                        100.0 * p.predicted.total,
                        n = p.subdivide,
                        c = p.position_cut
                    );
                    assert!(e <= target, "measured {e} > target {target}: {p:?}");
                    assert!(e <= p.predicted.total, "measured {e} > predicted: {p:?}");
                    worst_ratio = worst_ratio.max(e / p.predicted.total);
                }
            }
        }
    }
    // Conservative, and not wildly so.
    assert!(
        worst_ratio > 0.3,
        "the prediction is {worst_ratio} of the measurement at most"
    );
}
