//! `cargo bench --bench kernel_lobe`: the Gaussian-only lobe of the Gabor
//! kernels (`wave::KernelLobe`), σ_c = 10 µm on 1 µm texels (~44×44 kernels),
//! density pruned and brute, and sampling, on 1024² isotropic and brushed
//! surfaces. Each iteration takes the next of 4096 queries: x_c uniform over
//! the tile, ω_o either drawn from the lobe (as a BSDF sample's MIS weight
//! asks) or uniform over the projected disc (as a light sample's asks).

use criterion::{criterion_group, criterion_main, Criterion};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use std::hint::black_box;
use std::time::Duration;
use waveglint::heightfield::{Brushed, Isotropic};
use waveglint::optics::Direction;
use waveglint::wave::{KernelLobe, WaveSettings};
use waveglint::Heightfield;

const LAMBDA: f64 = 0.5;

struct Case {
    center: [f64; 2],
    wo: Direction,
    u: [f64; 4],
}

fn cases(lobe: &KernelLobe, wi: Direction, from_lobe: bool) -> Vec<Case> {
    let mut rng = Pcg64::seed_from_u64(3);
    let mut out = Vec::new();
    while out.len() < 4096 {
        let center = [rng.random::<f64>() * 1024.0, rng.random::<f64>() * 1024.0];
        let u: [f64; 4] = std::array::from_fn(|_| rng.random());
        let wo = if from_lobe {
            lobe.sample(center, wi, LAMBDA, u)
        } else {
            let (r, phi) = (
                rng.random::<f64>().sqrt(),
                std::f64::consts::TAU * rng.random::<f64>(),
            );
            Direction::in_disc(r * phi.cos(), r * phi.sin())
        };
        if let Some(wo) = wo {
            out.push(Case { center, wo, u });
        }
    }
    out
}

fn surface(c: &mut Criterion, name: &str, hf: &Heightfield) {
    let lobe = KernelLobe::new(hf, WaveSettings::default()).unwrap();
    let wi = Direction::from_xy(0.2, 0.1).unwrap();
    let mut g = c.benchmark_group(format!("kernel lobe {name}"));
    g.measurement_time(Duration::from_secs(4));
    for (what, from_lobe) in [("at lobe samples", true), ("at uniform directions", false)] {
        let cs = cases(&lobe, wi, from_lobe);
        let mut i = 0;
        g.bench_function(format!("density {what}"), |b| {
            b.iter(|| {
                i = (i + 1) % cs.len();
                let q = &cs[i];
                lobe.density(black_box(q.center), wi, q.wo, LAMBDA)
            })
        });
        g.bench_function(format!("density_brute {what}"), |b| {
            b.iter(|| {
                i = (i + 1) % cs.len();
                let q = &cs[i];
                lobe.density_brute(black_box(q.center), wi, q.wo, LAMBDA)
            })
        });
        if from_lobe {
            g.bench_function("sample", |b| {
                b.iter(|| {
                    i = (i + 1) % cs.len();
                    let q = &cs[i];
                    lobe.sample(black_box(q.center), wi, LAMBDA, q.u)
                })
            });
        }
    }
    g.finish();
}

fn benches(c: &mut Criterion) {
    let iso = Isotropic::default().generate(1024, 1024, 1.0, 1).unwrap();
    surface(c, "isotropic", &iso);
    let brushed = Brushed::default().generate(1024, 1024, 1.0, 1).unwrap();
    surface(c, "brushed", &brushed);
}

criterion_group!(lobe, benches);
criterion_main!(lobe);
