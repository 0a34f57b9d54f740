//! Timing probe of the point queries a renderer makes, on one thread:
//! `cargo bench -p waveglint --bench probe`. Near the mirror direction on a
//! 1024² isotropic surface, one wavelength (0.4 µm) and eight (the
//! renderer's default wavenumber bins), each as a plain `WaveBrdf` and as
//! one prepared by `with_wavelengths` for them (the renderer's), at
//! scattered x_c and at one x_c (cache-hot), interleaved so that the
//! machine's drift hits both alike; medians of 5 passes over 4,000 queries.
//!
//! `WAVEGLINT_PROBE_CASE=single-hot` (or `spectral-scattered`, …) runs one
//! case, `WAVEGLINT_PROBE=prepared|plain` one of the two (for a profiler).

use std::time::Instant;

use waveglint::heightfield::Isotropic;
use waveglint::optics::{BinSpacing, Direction, SpectralSampling};
use waveglint::wave::{Optics, Query, WaveBrdf, WaveSettings};

fn dir(x: f64, y: f64) -> Direction {
    Direction::from_xy(x, y).expect("inside the unit disc")
}

fn main() {
    let hf = Isotropic {
        rms_height: 0.25,
        correlation: 10.0,
    }
    .generate(1024, 1024, 1.0, 1)
    .unwrap();
    let sampling =
        SpectralSampling::with_spacing(SpectralSampling::DEFAULT_BINS, BinSpacing::default())
            .unwrap();
    let spectral = sampling.wavelengths();
    let plain = WaveBrdf::new(&hf, WaveSettings::default()).unwrap();
    let prepared1 = WaveBrdf::new(&hf, WaveSettings::default())
        .unwrap()
        .with_wavelengths(&[0.4]);
    let prepared8 = WaveBrdf::new(&hf, WaveSettings::default())
        .unwrap()
        .with_wavelengths(spectral);
    let n = 4000;
    let mut seed = 12345u64;
    let mut rnd = move || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let queries: Vec<([f64; 2], [f64; 2], [f64; 2])> = (0..n)
        .map(|_| {
            let c = [1024.0 * rnd(), 1024.0 * rnd()];
            let wi = [0.4 * rnd() - 0.2, 0.4 * rnd() - 0.2];
            let wo = [-wi[0] + 0.2 * rnd() - 0.1, -wi[1] + 0.2 * rnd() - 0.1];
            (c, wi, wo)
        })
        .collect();
    for spectral_run in [false, true] {
        for scattered in [true, false] {
            let case = format!(
                "{}-{}",
                if spectral_run { "spectral" } else { "single" },
                if scattered { "scattered" } else { "hot" }
            );
            if std::env::var("WAVEGLINT_PROBE_CASE").is_ok_and(|c| c != case) {
                continue;
            }
            let mut times = [vec![], vec![]];
            for _ in 0..5 {
                let prepared = if spectral_run { &prepared8 } else { &prepared1 };
                for (k, brdf) in [&plain, prepared].into_iter().enumerate() {
                    match std::env::var("WAVEGLINT_PROBE").as_deref() {
                        Ok("prepared") if k == 0 => continue,
                        Ok("plain") if k == 1 => continue,
                        _ => {}
                    }
                    let start = Instant::now();
                    let mut sink = 0.0f64;
                    for (i, &(c, wi, wo)) in queries.iter().enumerate() {
                        let c = if scattered { c } else { [512.3, 498.7] };
                        let (wi, wo) = (dir(wi[0], wi[1]), dir(wo[0], wo[1]));
                        sink += if spectral_run {
                            brdf.eval_spectral(Optics::Wave, c, wi, wo, spectral)
                                .unwrap()[i % 8]
                        } else {
                            let q = Query {
                                center: c,
                                incident: wi,
                                outgoing: wo,
                                wavelength: 0.4,
                            };
                            brdf.eval(Optics::Wave, &q).unwrap()
                        };
                    }
                    times[k].push(start.elapsed().as_secs_f64() / n as f64 * 1e6);
                    assert!(sink.is_finite());
                }
            }
            for t in &mut times {
                t.sort_by(f64::total_cmp);
                t.resize(5, f64::NAN);
            }
            println!(
                "{case}: plain {:.2} µs/query, prepared {:.2} µs/query (medians of 5), ratio {:.2}",
                times[0][2],
                times[1][2],
                times[0][2] / times[1][2]
            );
        }
    }
}
