//! `cargo bench`: the kernels of the hot path, one query at a time, and a
//! whole lobe grid.

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use waveglint::heightfield::Isotropic;
use waveglint::optics::{Direction, SpectralSampling};
use waveglint::wave::{Hierarchy, Optics, Query, WaveBrdf, WaveSettings};

fn queries(c: &mut Criterion) {
    let hf = Isotropic::default().generate(1024, 1024, 1.0, 1).unwrap();
    let brdf = WaveBrdf::new(&hf, WaveSettings::default()).unwrap();
    let incident = Direction::from_xy(0.2, 0.1).unwrap();
    let near = Query {
        center: [512.3, 498.7],
        incident,
        outgoing: Direction::from_xy(-0.15, -0.12).unwrap(),
        wavelength: 0.5,
    };
    let far = Query {
        outgoing: Direction::from_xy(0.6, 0.5).unwrap(),
        ..near
    };
    let mut g = c.benchmark_group("query");
    g.bench_function("wave near the mirror", |b| {
        b.iter(|| brdf.eval(Optics::Wave, black_box(&near)).unwrap())
    });
    g.bench_function("wave far from it (pruned)", |b| {
        b.iter(|| brdf.eval(Optics::Wave, black_box(&far)).unwrap())
    });
    g.bench_function("brute near the mirror", |b| {
        b.iter(|| brdf.eval(Optics::Brute, black_box(&near)).unwrap())
    });
    let sampling = SpectralSampling::default();
    g.bench_function("wave spectral (8 λ) near the mirror", |b| {
        b.iter(|| {
            brdf.eval_spectral(
                Optics::Wave,
                near.center,
                incident,
                near.outgoing,
                sampling.wavelengths(),
            )
            .unwrap()
        })
    });
    let tabled = WaveBrdf::new(&hf, WaveSettings::default())
        .unwrap()
        .with_wavelengths(&[0.5]);
    g.bench_function("wave near the mirror, phase tables", |b| {
        b.iter(|| tabled.eval(Optics::Wave, black_box(&near)).unwrap())
    });
    g.finish();
    // The whole hemisphere at 128² as one matrix product (parallel).
    let axis: Vec<f64> = (0..128).map(|k| (k as f64 + 0.5) / 64.0 - 1.0).collect();
    c.bench_function("wave grid 128² lobe", |b| {
        b.iter(|| {
            brdf.eval_grid(near.center, incident, 0.5, black_box(&axis), &axis)
                .unwrap()
        })
    });
    c.bench_function("hierarchy 1024²", |b| {
        b.iter(|| Hierarchy::build(black_box(&hf)))
    });
}

criterion_group!(benches, queries);
criterion_main!(benches);
