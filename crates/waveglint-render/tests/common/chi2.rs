//! A χ² goodness-of-fit test of a direction sampler against its density, as
//! Mitsuba 3's `chi2` module does: histogram many samples over bins of a
//! domain, integrate the density over each bin, pool bins with small
//! expected counts, and ask for the p-value of Pearson's statistic.
//!
//! The statistic compares the shape of the distribution of the samples that
//! land in the domain with the density normalised over it; how much mass
//! lies outside (failed draws, directions outside a window) is returned
//! beside it, for the caller to hold against `1 − ∫ pdf`, which the
//! midpoint rule only knows to about 1e-3.

use glam::DVec3;
use rayon::prelude::*;

/// Where the bins lie.
#[derive(Clone, Copy, Debug)]
pub enum Domain {
    /// The whole sphere, in `n` bins of cos θ by `2n` of φ (equal solid
    /// angle), each integrated on a `sub × sub` grid.
    Sphere { n: usize, sub: usize },
    /// A square of the projected upper hemisphere's (x, y), centred at `c`
    /// with half-width `h`, in `n × n` bins integrated on `sub × sub` grids.
    /// For narrow lobes.
    Disc {
        c: [f64; 2],
        h: f64,
        n: usize,
        sub: usize,
    },
}

/// The outcome: Pearson's statistic, degrees of freedom, p-value, and the
/// worst bin (index, observed, expected).
#[derive(Debug)]
pub struct Chi2 {
    pub statistic: f64,
    pub dof: usize,
    pub p_value: f64,
    pub worst: (usize, f64, f64),
    /// ∫ pdf over the domain (1 for a normalised density).
    pub integral: f64,
    /// The fraction of draws that failed or fell outside the domain.
    pub outside: f64,
}

/// Runs the test with `samples` draws of `sample` (from uniform numbers
/// `u ∈ [0,1)⁴`, a failed draw counting as "no direction", i.e. mass the
/// density does not hold) against `pdf` per solid angle.
pub fn chi2(
    domain: Domain,
    samples: usize,
    seed: u64,
    sample: impl Fn([f64; 4]) -> Option<DVec3> + Sync,
    pdf: impl Fn(DVec3) -> f64 + Sync,
) -> Chi2 {
    let bins = bin_count(domain);
    // Observed counts; the last bin is "outside the domain or failed". The
    // draws run in fixed chunks, each with its own stream, so the counts do
    // not depend on the thread count.
    const CHUNK: usize = 4096;
    let mut observed = (0..samples.div_ceil(CHUNK))
        .into_par_iter()
        .map(|chunk| {
            let mut counts = vec![0.0; bins + 1];
            let mut rng = SplitMix(seed ^ (chunk as u64).wrapping_mul(0xa076_1d64_78bd_642f));
            for _ in chunk * CHUNK..((chunk + 1) * CHUNK).min(samples) {
                let u = [rng.next(), rng.next(), rng.next(), rng.next()];
                match sample(u).and_then(|w| bin_of(domain, w)) {
                    Some(b) => counts[b] += 1.0,
                    None => counts[bins] += 1.0,
                }
            }
            counts
        })
        .reduce(
            || vec![0.0; bins + 1],
            |mut a, b| {
                a.iter_mut().zip(b).for_each(|(x, y)| *x += y);
                a
            },
        );
    // Expected counts of the samples inside: the density integrated over
    // each bin (midpoint rule on a fine sub-grid), normalised over the domain.
    let outside = observed.pop().expect("the outside bin") / samples as f64;
    let inside: f64 = observed.iter().sum();
    let mut expected: Vec<f64> = (0..bins)
        .into_par_iter()
        .map(|b| integrate_bin(domain, b, &pdf))
        .collect();
    let integral: f64 = expected.iter().sum();
    for e in &mut expected {
        *e *= inside / integral;
    }
    // Pool bins expected to hold fewer than 5 samples.
    let mut order: Vec<usize> = (0..expected.len()).collect();
    order.sort_by(|&a, &b| expected[a].total_cmp(&expected[b]));
    let (mut pooled_o, mut pooled_e) = (0.0, 0.0);
    let (mut statistic, mut dof) = (0.0, 0usize);
    let mut worst = (0, 0.0, 0.0);
    let mut worst_term = -1.0;
    for &i in &order {
        if expected[i] < 5.0 || pooled_e > 0.0 && pooled_e < 5.0 {
            pooled_o += observed[i];
            pooled_e += expected[i];
            continue;
        }
        let d = observed[i] - expected[i];
        let term = d * d / expected[i];
        if term > worst_term {
            worst_term = term;
            worst = (i, observed[i], expected[i]);
        }
        statistic += term;
        dof += 1;
    }
    if pooled_e > 0.0 {
        let d = pooled_o - pooled_e;
        statistic += d * d / pooled_e;
        dof += 1;
    } else if pooled_o > 0.0 {
        // Samples where the density says none can be.
        statistic = f64::INFINITY;
    }
    let dof = dof.saturating_sub(1).max(1);
    Chi2 {
        statistic,
        dof,
        p_value: 1.0 - gamma_p(dof as f64 / 2.0, statistic / 2.0),
        worst,
        integral,
        outside,
    }
}

fn bin_count(domain: Domain) -> usize {
    match domain {
        Domain::Sphere { n, .. } => 2 * n * n,
        Domain::Disc { n, .. } => n * n,
    }
}

fn bin_of(domain: Domain, w: DVec3) -> Option<usize> {
    match domain {
        Domain::Sphere { n, .. } => {
            let t = ((w.z.clamp(-1.0, 1.0) + 1.0) / 2.0 * n as f64) as usize;
            let phi = w.y.atan2(w.x).rem_euclid(std::f64::consts::TAU);
            let p = (phi / std::f64::consts::TAU * (2 * n) as f64) as usize;
            Some(t.min(n - 1) * 2 * n + p.min(2 * n - 1))
        }
        Domain::Disc { c, h, n, .. } => {
            if w.z <= 0.0 {
                return None;
            }
            let fx = (w.x - (c[0] - h)) / (2.0 * h);
            let fy = (w.y - (c[1] - h)) / (2.0 * h);
            if !(0.0..1.0).contains(&fx) || !(0.0..1.0).contains(&fy) {
                return None;
            }
            Some((fy * n as f64) as usize * n + (fx * n as f64) as usize)
        }
    }
}

fn integrate_bin(domain: Domain, b: usize, pdf: &(impl Fn(DVec3) -> f64 + Sync)) -> f64 {
    match domain {
        Domain::Sphere { n, sub } => {
            let (ti, pi) = (b / (2 * n), b % (2 * n));
            let dz = 2.0 / n as f64;
            let dphi = std::f64::consts::TAU / (2 * n) as f64;
            let mut sum = 0.0;
            for i in 0..sub {
                for j in 0..sub {
                    let z = -1.0 + (ti as f64 + (i as f64 + 0.5) / sub as f64) * dz;
                    let phi = (pi as f64 + (j as f64 + 0.5) / sub as f64) * dphi;
                    let r = (1.0 - z * z).max(0.0).sqrt();
                    sum += pdf(DVec3::new(r * phi.cos(), r * phi.sin(), z));
                }
            }
            // dω = dz dφ
            sum * dz * dphi / (sub * sub) as f64
        }
        Domain::Disc { c, h, n, sub } => {
            let (yi, xi) = (b / n, b % n);
            let d = 2.0 * h / n as f64;
            let mut sum = 0.0;
            for i in 0..sub {
                for j in 0..sub {
                    let x = c[0] - h + (xi as f64 + (j as f64 + 0.5) / sub as f64) * d;
                    let y = c[1] - h + (yi as f64 + (i as f64 + 0.5) / sub as f64) * d;
                    let r2 = x * x + y * y;
                    if r2 < 1.0 {
                        let z = (1.0 - r2).sqrt();
                        // dω = dx dy / cos θ
                        sum += pdf(DVec3::new(x, y, z)) / z;
                    }
                }
            }
            sum * d * d / (sub * sub) as f64
        }
    }
}

/// The regularised lower incomplete gamma function P(a, x) (Numerical
/// Recipes' series and continued fraction), for χ² p-values.
pub fn gamma_p(a: f64, x: f64) -> f64 {
    if x.is_nan() || x <= 0.0 {
        return 0.0;
    }
    if x.is_infinite() {
        return 1.0;
    }
    let gln = ln_gamma(a);
    if x < a + 1.0 {
        let (mut ap, mut sum, mut del) = (a, 1.0 / a, 1.0 / a);
        for _ in 0..10_000 {
            ap += 1.0;
            del *= x / ap;
            sum += del;
            if del.abs() < sum.abs() * 1e-15 {
                break;
            }
        }
        sum * (-x + a * x.ln() - gln).exp()
    } else {
        let tiny = 1e-300;
        let mut b = x + 1.0 - a;
        let mut c = 1.0 / tiny;
        let mut d = 1.0 / b;
        let mut h = d;
        for i in 1..10_000 {
            let an = -(i as f64) * (i as f64 - a);
            b += 2.0;
            d = an * d + b;
            if d.abs() < tiny {
                d = tiny;
            }
            c = b + an / c;
            if c.abs() < tiny {
                c = tiny;
            }
            d = 1.0 / d;
            let del = d * c;
            h *= del;
            if (del - 1.0).abs() < 1e-15 {
                break;
            }
        }
        1.0 - (-x + a * x.ln() - gln).exp() * h
    }
}

/// ln Γ(x), Lanczos (g = 7, n = 9).
fn ln_gamma(x: f64) -> f64 {
    const G: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    let x = x - 1.0;
    let mut a = G[0];
    let t = x + 7.5;
    for (i, g) in G.iter().enumerate().skip(1) {
        a += g / (x + i as f64);
    }
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

/// SplitMix64, the tests' uniform numbers.
pub struct SplitMix(pub u64);

impl SplitMix {
    pub fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}
