//! The Gaussian-only lobe of the Gabor kernels (`wave::KernelLobe`, paper §5,
//! docs/kernel-lobe.md): its sampler against its density (χ²), its energy,
//! its pruning against the oracle, and its shape against the incoherent sum
//! of the kernels computed here from the definition.

use std::f64::consts::{PI, SQRT_2, TAU};

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use waveglint::heightfield::{Brushed, Isotropic};
use waveglint::optics::{Direction, Model};
use waveglint::wave::{GaborKernel, KernelLobe, WaveSettings};
use waveglint::Heightfield;

fn dir(x: f64, y: f64) -> Direction {
    Direction::from_xy(x, y).expect("test directions lie inside the unit disc")
}

fn settings(model: Model, coherence: f64) -> WaveSettings {
    WaveSettings {
        model,
        coherence,
        ..WaveSettings::default()
    }
}

fn isotropic(seed: u64) -> Heightfield {
    Isotropic::default().generate(128, 128, 1.0, seed).unwrap()
}

fn brushed(seed: u64) -> Heightfield {
    Brushed::default().generate(128, 128, 1.0, seed).unwrap()
}

/// ξ3 at the mirror direction, c_o = c_i, written out from the model table.
fn mirror_xi3(model: Model, ci: f64) -> f64 {
    match model {
        Model::Ohs | Model::Rohs => 2.0,
        _ => 2.0 * ci,
    }
}

/// The largest |H'| of the texels within `reach` µm (in x and in y) of `center`.
fn max_slope(hf: &Heightfield, center: [f64; 2], reach: f64) -> f64 {
    let l = hf.texel();
    let span = |x: f64| ((x - reach) / l).floor() as isize..=((x + reach) / l).ceil() as isize;
    let mut m: f64 = 0.0;
    for r in span(center[1]) {
        for c in span(center[0]) {
            let s = hf.slope(
                r.rem_euclid(hf.height() as isize),
                c.rem_euclid(hf.width() as isize),
            );
            m = m.max(s[0].hypot(s[1]));
        }
    }
    m
}

/// A query of the lobe: x_c, ω_i, λ.
#[derive(Clone, Copy)]
struct At {
    center: [f64; 2],
    wi: Direction,
    lambda: f64,
}

impl At {
    fn density(&self, lobe: &KernelLobe, o: [f64; 2]) -> f64 {
        Direction::in_disc(o[0], o[1]).map_or(0.0, |wo| {
            lobe.density(self.center, self.wi, wo, self.lambda)
        })
    }

    fn sample(&self, lobe: &KernelLobe, rng: &mut Pcg64) -> Option<Direction> {
        lobe.sample(
            self.center,
            self.wi,
            self.lambda,
            std::array::from_fn(|_| rng.random()),
        )
    }

    /// The square of ω_o.xy outside which the lobe is 0: the kernels lie
    /// within 3σ_c/√2 of x_c in x and in y, each kernel's centre
    /// −ξ3 H'_k − ω_i.xy within ξ3 max|H'| of the mirror, and its disc
    /// reaches 3 s_d further (s_d = λ/(√2 π l) for σ_k = l/2).
    fn support(&self, hf: &Heightfield, model: Model, sigma_c: f64) -> [f64; 4] {
        let sd = self.lambda / (SQRT_2 * PI * hf.texel());
        let slope = max_slope(hf, self.center, 3.0 * sigma_c / SQRT_2 + hf.texel());
        let r = 3.0 * sd + mirror_xi3(model, self.wi.z) * slope + 1e-3;
        [
            -self.wi.x - r,
            -self.wi.x + r,
            -self.wi.y - r,
            -self.wi.y + r,
        ]
    }
}

/// Midpoint quadrature over the rectangle `[x0, x1] × [y0, y1]` of ω_o.xy
/// with n×n cells: calls `f(ω_o.xy, density × area)` for each cell, or for
/// each of 16×16 sub-cells of a cell the unit circle (the horizon) crosses.
fn integrate(
    lobe: &KernelLobe,
    at: &At,
    rect: [f64; 4],
    n: usize,
    f: &mut impl FnMut([f64; 2], f64),
) {
    integrate_density(&|o| at.density(lobe, o), rect, n, f);
}

/// [`integrate`] for any density of ω_o.xy.
fn integrate_density(
    density: &impl Fn([f64; 2]) -> f64,
    rect: [f64; 4],
    n: usize,
    f: &mut impl FnMut([f64; 2], f64),
) {
    let (hx, hy) = (
        (rect[1] - rect[0]) / n as f64,
        (rect[3] - rect[2]) / n as f64,
    );
    for i in 0..n {
        for j in 0..n {
            let (x0, y0) = (rect[0] + j as f64 * hx, rect[2] + i as f64 * hy);
            let near = |a: f64, b: f64| {
                if a > 0.0 {
                    a
                } else if b < 0.0 {
                    -b
                } else {
                    0.0
                }
            };
            let inner = near(x0, x0 + hx).hypot(near(y0, y0 + hy));
            let outer = x0
                .abs()
                .max((x0 + hx).abs())
                .hypot(y0.abs().max((y0 + hy).abs()));
            if inner >= 1.0 {
                continue;
            }
            let m = if outer <= 1.0 { 1 } else { 16 };
            let (sx, sy) = (hx / m as f64, hy / m as f64);
            for a in 0..m {
                for b in 0..m {
                    let o = [x0 + (b as f64 + 0.5) * sx, y0 + (a as f64 + 0.5) * sy];
                    f(o, density(o) * sx * sy);
                }
            }
        }
    }
}

/// Mass, mean and covariance of ψ̄ = ω_o.xy + ω_i.xy under the density, by
/// [`integrate`] over `rect` with n×n cells.
fn moments(lobe: &KernelLobe, at: &At, rect: [f64; 4], n: usize) -> (f64, [f64; 2], [f64; 3]) {
    let (mut m0, mut m1, mut m2) = (0.0, [0.0; 2], [0.0; 3]);
    integrate(lobe, at, rect, n, &mut |o, w| {
        let p = [o[0] + at.wi.x, o[1] + at.wi.y];
        m0 += w;
        m1 = [m1[0] + w * p[0], m1[1] + w * p[1]];
        m2 = [
            m2[0] + w * p[0] * p[0],
            m2[1] + w * p[0] * p[1],
            m2[2] + w * p[1] * p[1],
        ];
    });
    let mean = [m1[0] / m0, m1[1] / m0];
    let cov = [
        m2[0] / m0 - mean[0] * mean[0],
        m2[1] / m0 - mean[0] * mean[1],
        m2[2] / m0 - mean[1] * mean[1],
    ];
    (m0, mean, cov)
}

/// The regularised upper incomplete gamma function Q(a, x) (series below
/// a + 1, Lentz's continued fraction above): the χ² tail is Q(k/2, χ²/2).
fn gamma_q(a: f64, x: f64) -> f64 {
    let prefactor = (a * x.ln() - x - libm::lgamma(a)).exp();
    if x < a + 1.0 {
        let (mut sum, mut term, mut ap) = (1.0 / a, 1.0 / a, a);
        while term.abs() > 1e-17 * sum {
            ap += 1.0;
            term *= x / ap;
            sum += term;
        }
        1.0 - sum * prefactor
    } else {
        let tiny = 1e-300;
        let (mut b, mut c) = (x + 1.0 - a, 1.0 / tiny);
        let mut d = 1.0 / b;
        let mut h = d;
        for i in 1..100_000 {
            let an = -(i as f64) * (i as f64 - a);
            b += 2.0;
            d = an * d + b;
            d = if d.abs() < tiny { tiny } else { d };
            c = b + an / c;
            c = if c.abs() < tiny { tiny } else { c };
            d = 1.0 / d;
            h *= d * c;
            if (d * c - 1.0).abs() < 1e-16 {
                break;
            }
        }
        prefactor * h
    }
}

#[test]
fn gamma_q_matches_closed_forms() {
    for x in [0.01, 0.5, 1.0, 3.0, 20.0, 200.0] {
        assert!(
            (gamma_q(1.0, x) / (-x).exp() - 1.0).abs() < 1e-12,
            "Q(1, {x})"
        );
        let half = libm::erfc(x.sqrt());
        assert!((gamma_q(0.5, x) / half - 1.0).abs() < 1e-10, "Q(½, {x})");
    }
    // Q(a, a) → ½ for large a; the χ² median lies a little below k.
    assert!((gamma_q(500.0, 500.0) - 0.5).abs() < 0.02);
}

/// The χ² test of Mitsuba 3's `chi2` module: samples binned over ω_o.xy
/// (a grid over the square the pilot samples span, plus one cell for the rest
/// and for rejected samples) against the density integrated over each bin;
/// cells expected to hold fewer than 5 pooled. Returns the p-value.
fn chi2_p_value(lobe: &KernelLobe, at: At, samples: usize, seed: u64) -> f64 {
    chi2_of(
        |rng| at.sample(lobe, rng),
        &|o| at.density(lobe, o),
        samples,
        seed,
    )
}

/// [`chi2_p_value`] for any sampler of ω_o and its density of ω_o.xy.
fn chi2_of(
    mut sample: impl FnMut(&mut Pcg64) -> Option<Direction>,
    density: &impl Fn([f64; 2]) -> f64,
    samples: usize,
    seed: u64,
) -> f64 {
    const BINS: usize = 32;
    let mut rng = Pcg64::seed_from_u64(seed);
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for _ in 0..20_000 {
        if let Some(d) = sample(&mut rng) {
            lo = [lo[0].min(d.x), lo[1].min(d.y)];
            hi = [hi[0].max(d.x), hi[1].max(d.y)];
        }
    }
    let grow = |a: f64, b: f64| [a - 0.05 * (b - a), b + 0.05 * (b - a)];
    let (gx, gy) = (grow(lo[0], hi[0]), grow(lo[1], hi[1]));
    let (bx, by) = ((gx[1] - gx[0]) / BINS as f64, (gy[1] - gy[0]) / BINS as f64);
    let mut observed = vec![0.0; BINS * BINS + 1];
    for _ in 0..samples {
        let cell = sample(&mut rng).and_then(|d| {
            let (j, i) = ((d.x - gx[0]) / bx, (d.y - gy[0]) / by);
            (j >= 0.0 && i >= 0.0 && j < BINS as f64 && i < BINS as f64)
                .then(|| i as usize * BINS + j as usize)
        });
        observed[cell.unwrap_or(BINS * BINS)] += 1.0;
    }
    let mut expected = vec![0.0; BINS * BINS + 1];
    for i in 0..BINS {
        for j in 0..BINS {
            let (x0, y0) = (gx[0] + j as f64 * bx, gy[0] + i as f64 * by);
            let mut p = 0.0;
            integrate_density(density, [x0, x0 + bx, y0, y0 + by], 6, &mut |_, w| p += w);
            expected[i * BINS + j] = p * samples as f64;
        }
    }
    let inside: f64 = expected.iter().sum();
    expected[BINS * BINS] = samples as f64 - inside;
    let (mut chi2, mut cells, mut pool_o, mut pool_e) = (0.0, 0, 0.0, 0.0);
    for (o, e) in observed.iter().zip(&expected) {
        assert!(
            *e > 0.0 || *o == 0.0,
            "{o} samples in a bin of zero density"
        );
        if *e < 5.0 {
            (pool_o, pool_e) = (pool_o + o, pool_e + e);
        } else {
            chi2 += (o - e) * (o - e) / e;
            cells += 1;
        }
    }
    if pool_e >= 5.0 {
        chi2 += (pool_o - pool_e) * (pool_o - pool_e) / pool_e;
        cells += 1;
    }
    let dof = cells - 1;
    let p = gamma_q(dof as f64 / 2.0, chi2 / 2.0);
    eprintln!(
        "χ² = {chi2:.1} over {dof} degrees of freedom: p = {p:.4}; rejected or outside {:.4}",
        observed[BINS * BINS] / samples as f64
    );
    assert!(dof > 200, "only {dof} degrees of freedom");
    p
}

/// Six χ² tests at an overall significance of 1% (Šidák's correction).
fn chi2_threshold() -> f64 {
    1.0 - 0.99f64.powf(1.0 / 6.0)
}

const CHI2_SAMPLES: usize = 400_000;

#[test]
fn chi2_rohs_isotropic() {
    let hf = isotropic(11);
    let lobe = KernelLobe::new(&hf, settings(Model::Rohs, 10.0)).unwrap();
    let at = At {
        center: [40.3, 77.9],
        wi: dir(0.3, 0.2),
        lambda: 0.5,
    };
    assert!(chi2_p_value(&lobe, at, CHI2_SAMPLES, 1) > chi2_threshold());
}

#[test]
fn chi2_rohs_brushed() {
    let hf = brushed(12);
    let lobe = KernelLobe::new(&hf, settings(Model::Rohs, 10.0)).unwrap();
    let at = At {
        center: [-1000.6, 5.2],
        wi: dir(0.3, 0.2),
        lambda: 0.45,
    };
    assert!(chi2_p_value(&lobe, at, CHI2_SAMPLES, 2) > chi2_threshold());
}

/// Kirchhoff at an oblique incidence: ξ3 = 2c_i, and part of the lobe lies
/// below the horizon (the last cell holds the rejected samples).
#[test]
fn chi2_kirchhoff_oblique_isotropic() {
    let hf = isotropic(13);
    let lobe = KernelLobe::new(&hf, settings(Model::Kirchhoff, 10.0)).unwrap();
    let at = At {
        center: [64.0, 3.5],
        wi: dir(0.8, 0.35),
        lambda: 0.7,
    };
    assert!(chi2_p_value(&lobe, at, CHI2_SAMPLES, 3) > chi2_threshold());
}

#[test]
fn chi2_kirchhoff_oblique_brushed() {
    let hf = brushed(14);
    let lobe = KernelLobe::new(&hf, settings(Model::Kirchhoff, 10.0)).unwrap();
    let at = At {
        center: [12.0, 99.0],
        wi: dir(-0.85, 0.1),
        lambda: 0.6,
    };
    assert!(chi2_p_value(&lobe, at, CHI2_SAMPLES, 4) > chi2_threshold());
}

/// Curvature kernels on a strongly curved surface (correlation 4 texels):
/// each kernel's Gaussian is an ellipse of its own.
#[test]
fn chi2_rohs_curvature() {
    let hf = Isotropic {
        rms_height: 0.3,
        correlation: 4.0,
    }
    .generate(128, 128, 1.0, 15)
    .unwrap();
    let settings = WaveSettings {
        kernel: GaborKernel::Curvature,
        ..settings(Model::Rohs, 8.0)
    };
    let lobe = KernelLobe::new(&hf, settings).unwrap();
    let at = At {
        center: [20.5, 90.1],
        wi: dir(0.25, -0.3),
        lambda: 0.45,
    };
    assert!(chi2_p_value(&lobe, at, CHI2_SAMPLES, 5) > chi2_threshold());
}

/// ∫ p over ω_o's projected disc (quadrature) plus the fraction of samples
/// rejected below the horizon (Monte Carlo) is 1, where the horizon cuts the
/// lobe and where it does not.
#[test]
fn density_and_rejections_account_for_all_mass() {
    let hf = isotropic(21);
    let cases = [
        (Model::Kirchhoff, dir(0.78, 0.3), 0.7),
        (Model::Ghs, dir(-0.2, 0.9), 0.55),
        (Model::Rohs, dir(0.2, -0.1), 0.5),
    ];
    for (k, (model, wi, lambda)) in cases.into_iter().enumerate() {
        let lobe = KernelLobe::new(&hf, settings(model, 10.0)).unwrap();
        let at = At {
            center: [33.3, -70.1],
            wi,
            lambda,
        };
        let (mass, _, _) = moments(&lobe, &at, at.support(&hf, model, 10.0), 160);
        let n = 200_000;
        let mut rng = Pcg64::seed_from_u64(k as u64);
        let rejected = (0..n)
            .filter(|_| at.sample(&lobe, &mut rng).is_none())
            .count();
        let rate = rejected as f64 / n as f64;
        let noise = (rate * (1.0 - rate) / n as f64).sqrt();
        eprintln!("{model}: ∫p = {mass:.5}, rejected {rate:.5} ± {noise:.5}");
        assert!(
            (mass + rate - 1.0).abs() < 4.0 * noise + 1e-3,
            "{model}: ∫p = {mass} + rejected {rate} ≠ 1"
        );
        if k == 0 {
            assert!(rate > 0.05, "the horizon should cut this lobe: {rate}");
        } else if k == 2 {
            assert_eq!(rejected, 0);
        }
    }
}

/// On a flat surface the lobe is the closed form of one kernel's intensity
/// window, `|exp(−2π²σ_k²|ψ̄|²/λ²)|²` cut where it falls to e^{−9/2} and
/// normalised over that disc (of area integral λ²/(4πσ_k²) (1 − e^{−9/2})),
/// about the mirror direction; the mass it loses below the horizon is the
/// part of that disc outside the unit disc, by the angle subtended there.
/// The density's exponentials are f32 ones: 10⁻⁶ relative.
#[test]
fn flat_surface_is_the_closed_form() {
    let hf = Heightfield::flat(24, 24, 1.0).unwrap();
    let sigma_k = 0.5;
    for (model, wi, lambda) in [
        (Model::Rohs, dir(0.1, 0.2), 0.5),
        (Model::Kirchhoff, dir(0.5, -0.3), 0.8),
        (Model::Ohs, dir(-0.85, 0.35), 0.65),
    ] {
        let lobe = KernelLobe::new(&hf, settings(model, 7.0)).unwrap();
        let a = 4.0 * PI * PI * sigma_k * sigma_k / (lambda * lambda);
        let cut = 4.5 / a; // |ψ̄|² where the window falls to e^{−9/2}
        let z = lambda * lambda / (4.0 * PI * sigma_k * sigma_k) * (1.0 - (-4.5f64).exp());
        let mut rng = Pcg64::seed_from_u64(5);
        for _ in 0..2000 {
            let d = [
                rng.random::<f64>() * 0.8 - 0.4,
                rng.random::<f64>() * 0.8 - 0.4,
            ];
            let Some(wo) = Direction::in_disc(d[0] - wi.x, d[1] - wi.y) else {
                continue;
            };
            let p2 = d[0] * d[0] + d[1] * d[1];
            let want = if p2 <= cut { (-a * p2).exp() / z } else { 0.0 };
            let got = lobe.density([rng.random::<f64>() * 1e4, 3.0], wi, wo, lambda);
            assert!(
                (got - want).abs() <= 1e-6 * want,
                "{model}: {got} vs {want}"
            );
        }
        // The closed form's mass inside the unit disc: at distance ρ from the
        // mirror point m, the fraction of the circle with |m + ρe| < 1.
        let m = wi.x.hypot(wi.y);
        let steps = 20_000;
        let rmax = cut.sqrt();
        let mut inside = 0.0;
        for i in 0..steps {
            let rho = (i as f64 + 0.5) * rmax / steps as f64;
            let cos = (1.0 - m * m - rho * rho) / (2.0 * m * rho);
            let frac = if cos >= 1.0 {
                1.0
            } else if cos <= -1.0 {
                0.0
            } else {
                1.0 - cos.acos() / PI
            };
            inside += TAU * rho * (-a * rho * rho).exp() / z * frac * rmax / steps as f64;
        }
        let at = At {
            center: [5.0, 5.0],
            wi,
            lambda,
        };
        let (mass, mean, _) = moments(&lobe, &at, at.support(&hf, model, 7.0), 200);
        eprintln!("{model}: closed-form mass above the horizon {inside:.5}, quadrature {mass:.5}");
        assert!((mass - inside).abs() < 1e-3, "{model}: {mass} vs {inside}");
        if inside > 0.999_999 {
            // Wholly above the horizon: the mean is the mirror direction.
            assert!(mean[0].hypot(mean[1]) < 1e-4, "{mean:?}");
        }
    }
}

/// density (pruned by blocks) equals density_brute (every kernel, slopes
/// and Hessians read afresh, all in f64) over random x_c (far outside the
/// tile too), directions, wavelengths, models, σ_c, both kernels and tiles
/// smaller than Q: to 1e-12 relative for curvature kernels, to 1e-6 for
/// linear ones, whose terms take their exponential in f32 (the cut is the
/// oracle's, in f64, so a pruning error shows as a whole term, e^{−9/2}
/// of its peak at least).
#[test]
fn pruned_density_equals_the_oracle() {
    let rough = Isotropic {
        rms_height: 0.6,
        correlation: 6.0,
    };
    let surfaces = [
        isotropic(31),
        brushed(32),
        rough.generate(21, 13, 0.7, 33).unwrap(),
        rough.generate(100, 60, 1.0, 34).unwrap(),
        // Strongly curved (correlation 2 texels): curvature kernels' ellipses
        // reach far beyond s_d, so their blocks' widening is what keeps them.
        Isotropic {
            rms_height: 0.3,
            correlation: 2.0,
        }
        .generate(64, 64, 1.0, 36)
        .unwrap(),
    ];
    let mut rng = Pcg64::seed_from_u64(35);
    let (mut nonzero, mut zero, mut worst) = (0, 0, 0.0f64);
    for hf in &surfaces {
        for (model, kernel) in Model::ALL
            .into_iter()
            .flat_map(|m| [(m, GaborKernel::Linear), (m, GaborKernel::Curvature)])
        {
            for coherence in [10.0, 3.0] {
                let settings = WaveSettings {
                    kernel,
                    ..settings(model, coherence)
                };
                let lobe = KernelLobe::new(hf, settings).unwrap();
                for _ in 0..40 {
                    let scale = [10.0, 1e3, 1e7][rng.random_range(0..3)];
                    let center = [
                        (rng.random::<f64>() - 0.5) * scale,
                        (rng.random::<f64>() - 0.5) * scale,
                    ];
                    let lambda = 0.36 + 0.47 * rng.random::<f64>();
                    let (r, t) = (0.95 * rng.random::<f64>().sqrt(), TAU * rng.random::<f64>());
                    let wi = dir(r * t.cos(), r * t.sin());
                    // ω_o near the mirror, out to where blocks start to drop out.
                    let (r, t) = (0.7 * rng.random::<f64>(), TAU * rng.random::<f64>());
                    let Some(wo) = Direction::in_disc(-wi.x + r * t.cos(), -wi.y + r * t.sin())
                    else {
                        continue;
                    };
                    let fast = lobe.density(center, wi, wo, lambda);
                    let slow = lobe.density_brute(center, wi, wo, lambda);
                    if slow == 0.0 {
                        assert_eq!(fast, 0.0);
                        zero += 1;
                    } else {
                        let rel = (fast - slow).abs() / slow;
                        worst = worst.max(rel);
                        let bound = match kernel {
                            GaborKernel::Linear => 1e-6,
                            GaborKernel::Curvature => 1e-12,
                        };
                        assert!(
                            rel <= bound,
                            "{model} {kernel} at {center:?}: {fast} vs {slow}"
                        );
                        nonzero += 1;
                    }
                }
            }
        }
    }
    eprintln!("{nonzero} nonzero and {zero} zero queries; worst relative difference {worst:e}");
    assert!(
        nonzero > 1000 && zero > 100,
        "{nonzero} nonzero, {zero} zero"
    );
}

/// Where only the curvature widening keeps a block: on a bowl in x
/// (H = ½h(x − 32)², H'' = diag(h, 0)), with Q ending at a block's edge so
/// that the block's slope box ends at Q's steepest kernel, ω_o swept across
/// the band that kernel lights only through its ellipse (beyond 3 s_d of
/// its slope, within `3√(s_d² + ½σ_k²ξ3²h²)`): density equals
/// density_brute at every step. Narrowing the widening by 3% fails it.
#[test]
fn curvature_widening_keeps_what_it_must() {
    let h = 0.03;
    let hf = Heightfield::from_fn(64, 64, 1.0, |x, _| 0.5 * h * (x - 32.0) * (x - 32.0)).unwrap();
    let settings = WaveSettings {
        kernel: GaborKernel::Curvature,
        ..settings(Model::Rohs, 3.0)
    };
    let lobe = KernelLobe::new(&hf, settings).unwrap();
    // Q spans 3σ_p = 6.36 µm about x_c = 33: texels 26 to 39, the last
    // being the last of block 4 (columns 32–39); its slope is 7.5 h.
    let (center, wi, lambda) = ([33.0, 32.0], dir(0.0, 0.0), 0.36);
    let (xi3, edge) = (2.0, 2.0 * 7.5 * h);
    let sd = lambda / (SQRT_2 * PI);
    let reach = 3.0 * (sd * sd + 0.5 * 0.25 * xi3 * xi3 * h * h).sqrt();
    let mut only_curved = 0;
    for k in 0..=400 {
        let t = 3.0 * sd + (1.01 * reach - 3.0 * sd) * f64::from(k) / 400.0;
        let wo = dir(-(edge + t), 0.0);
        let fast = lobe.density(center, wi, wo, lambda);
        let slow = lobe.density_brute(center, wi, wo, lambda);
        assert!(
            (fast - slow).abs() <= 1e-12 * slow,
            "t = {t}: {fast} vs {slow}"
        );
        only_curved += usize::from(slow > 0.0);
    }
    assert!(
        only_curved > 300,
        "{only_curved} steps lit by the widening alone"
    );
}

/// The lobe against the incoherent sum `Σ_k w_k² |exp(−2π²σ_k²|ψ̄ + ξ3 H'_k|²/λ²)|²`
/// built here from the definition (kernels at the texel centres within 5σ_c,
/// `w_k² = exp(−|m_k − x_c|²/σ_c²)`): each term is a Gaussian about
/// `−ξ3 H'_k` of variance `λ²/(8π²σ_k²)` per axis and the same integral, so
/// the sum's mean and covariance follow in closed form. The lobe's, by
/// quadrature of its density, match them once the cut at 3 s_d is allowed
/// for: it scales a 2-D Gaussian's variance by (1 − 5.5e^{−4.5})/(1 − e^{−4.5}).
#[test]
fn lobe_moments_match_the_incoherent_sum() {
    let hf = Isotropic {
        rms_height: 0.35,
        correlation: 10.0,
    }
    .generate(128, 128, 1.0, 41)
    .unwrap();
    let (sigma_c, sigma_k, lambda) = (10.0, 0.5, 0.5);
    let lobe = KernelLobe::new(&hf, settings(Model::Rohs, sigma_c)).unwrap();
    let wi = dir(0.1, 0.05);
    let var = lambda * lambda / (8.0 * PI * PI * sigma_k * sigma_k);
    let kappa = (1.0 - 5.5 * (-4.5f64).exp()) / (1.0 - (-4.5f64).exp());
    let mut largest_mean: f64 = 0.0;
    for center in [[20.0f64, 30.0], [64.5, 64.5], [101.2, 7.7], [-40.0, 300.0]] {
        // The sum, from the definition.
        let (mut sw, mut m1, mut m2) = (0.0, [0.0; 2], [0.0; 3]);
        let reach = (5.0 * sigma_c) as isize + 1;
        let (c0, r0) = (center[0].floor() as isize, center[1].floor() as isize);
        for r in r0 - reach..=r0 + reach {
            for c in c0 - reach..=c0 + reach {
                let d = [(c as f64 + 0.5) - center[0], (r as f64 + 0.5) - center[1]];
                let d2 = d[0] * d[0] + d[1] * d[1];
                if d2 > 25.0 * sigma_c * sigma_c {
                    continue;
                }
                let w2 = (-d2 / (sigma_c * sigma_c)).exp();
                let s = hf.slope(r.rem_euclid(128), c.rem_euclid(128));
                let mu = [-2.0 * s[0], -2.0 * s[1]];
                sw += w2;
                m1 = [m1[0] + w2 * mu[0], m1[1] + w2 * mu[1]];
                m2 = [
                    m2[0] + w2 * mu[0] * mu[0],
                    m2[1] + w2 * mu[0] * mu[1],
                    m2[2] + w2 * mu[1] * mu[1],
                ];
            }
        }
        let mean = [m1[0] / sw, m1[1] / sw];
        let spread = [
            m2[0] / sw - mean[0] * mean[0],
            m2[1] / sw - mean[0] * mean[1],
            m2[2] / sw - mean[1] * mean[1],
        ];
        let sum_cov = [var + spread[0], spread[1], var + spread[2]];
        // The lobe, by quadrature.
        let at = At { center, wi, lambda };
        let rect = at.support(&hf, Model::Rohs, sigma_c);
        let (mass, lmean, lcov) = moments(&lobe, &at, rect, 160);
        let cut_cov = [
            sum_cov[0] - (1.0 - kappa) * var,
            sum_cov[1],
            sum_cov[2] - (1.0 - kappa) * var,
        ];
        eprintln!(
            "x_c {center:?}: mean {lmean:.5?} vs {mean:.5?}; covariance {lcov:.6?} vs {sum_cov:.6?} ({cut_cov:.6?} once cut); slopes' share {spread:.6?}"
        );
        assert!((mass - 1.0).abs() < 1e-3, "mass {mass}");
        let sd = var.sqrt();
        for a in 0..2 {
            assert!(
                (lmean[a] - mean[a]).abs() < 0.01 * sd,
                "mean {lmean:?} vs {mean:?}"
            );
        }
        for a in 0..3 {
            assert!(
                (lcov[a] - cut_cov[a]).abs() < 0.01 * var,
                "covariance {lcov:?} vs {cut_cov:?} (uncut {sum_cov:?})"
            );
        }
        largest_mean = largest_mean.max(mean[0].hypot(mean[1]));
    }
    // The slopes must move the lobe measurably for the means to test the centres.
    assert!(largest_mean > 0.2 * var.sqrt(), "{largest_mean}");
}

/// On a tilted plane H = a·x + b·y the lobe's mean ψ̄ is −ξ3 (a, b): 2 for
/// R-OHS, 2c_i for Kirchhoff. (x_c sits mid-tile, away from the columns and
/// rows where the periodic slope wraps.)
#[test]
fn mean_follows_a_tilted_plane() {
    let (a, b) = (0.06, -0.03);
    let hf = Heightfield::from_fn(64, 64, 1.0, |x, y| a * x + b * y).unwrap();
    for (model, wi) in [
        (Model::Rohs, dir(0.3, 0.1)),
        (Model::Kirchhoff, dir(0.5, -0.2)),
    ] {
        let lobe = KernelLobe::new(&hf, settings(model, 10.0)).unwrap();
        let at = At {
            center: [32.0, 31.5],
            wi,
            lambda: 0.45,
        };
        let xi3 = mirror_xi3(model, wi.z);
        let rect = [-wi.x - 0.5, -wi.x + 0.5, -wi.y - 0.5, -wi.y + 0.5];
        let (mass, mean, _) = moments(&lobe, &at, rect, 160);
        eprintln!("{model}: mean ψ̄ {mean:?}, want {:?}", [-xi3 * a, -xi3 * b]);
        assert!((mass - 1.0).abs() < 1e-3, "{model}: mass {mass}");
        assert!((mean[0] + xi3 * a).abs() < 1e-4, "{model}: {mean:?}");
        assert!((mean[1] + xi3 * b).abs() < 1e-4, "{model}: {mean:?}");
    }
}

/// A strongly curved surface (correlation 4 texels), whose curvature
/// kernels' Gaussians are ellipses of their own.
fn curved(seed: u64) -> Heightfield {
    Isotropic {
        rms_height: 0.3,
        correlation: 4.0,
    }
    .generate(128, 128, 1.0, seed)
    .unwrap()
}

/// Kernels drawn by their weights (`KernelLobe::draw`) average to the lobe:
/// over random lattice shifts, the mean of a subset's density at each of a
/// dozen ω_o (drawn from the lobe) is the lobe's density there within five
/// standard errors. Linear kernels on an isotropic and a brushed surface
/// (R-OHS, and Kirchhoff at oblique incidence), curvature kernels on a
/// curved one; one kernel and eight.
#[test]
fn drawn_kernels_average_to_the_lobe() {
    let curvature = WaveSettings {
        kernel: GaborKernel::Curvature,
        ..settings(Model::Rohs, 8.0)
    };
    let cases = [
        (isotropic(61), settings(Model::Rohs, 10.0), dir(0.3, 0.2)),
        (
            brushed(62),
            settings(Model::Kirchhoff, 10.0),
            dir(-0.5, 0.3),
        ),
        (curved(63), curvature, dir(0.25, -0.3)),
    ];
    const DRAWS: usize = 20_000;
    let (center, lambda) = ([40.3, 77.9], 0.5);
    for (hf, s, wi) in cases {
        let lobe = KernelLobe::new(&hf, s).unwrap();
        let mut rng = Pcg64::seed_from_u64(7);
        let outs: Vec<Direction> = (0..12)
            .filter_map(|_| lobe.sample(center, wi, lambda, rng.random()))
            .collect();
        let want: Vec<f64> = outs
            .iter()
            .map(|&wo| lobe.density(center, wi, wo, lambda))
            .collect();
        for m in [1, 8] {
            let mut sums = vec![[0.0; 2]; outs.len()];
            for _ in 0..DRAWS {
                let subset = lobe.draw(center, wi, lambda, m, rng.random()).unwrap();
                assert_eq!(subset.len(), m);
                for (sum, &wo) in sums.iter_mut().zip(&outs) {
                    let p = subset.density(wo);
                    *sum = [sum[0] + p, sum[1] + p * p];
                }
            }
            for ((sum, want), wo) in sums.iter().zip(&want).zip(&outs) {
                let mean = sum[0] / DRAWS as f64;
                let se = ((sum[1] / DRAWS as f64 - mean * mean) / DRAWS as f64).sqrt();
                assert!(
                    (mean - want).abs() <= 5.0 * se + 1e-9 * want,
                    "{:?}, m = {m}, ω_o {wo:?}: subsets' mean {mean} ± {se} against the lobe's {want}",
                    s.kernel
                );
            }
        }
    }
}

/// A subset's sampler draws from its own density (χ²), for eight curvature
/// kernels of the curved surface: ellipses of different shapes.
#[test]
fn chi2_drawn_kernels() {
    let hf = curved(64);
    let s = WaveSettings {
        kernel: GaborKernel::Curvature,
        ..settings(Model::Rohs, 8.0)
    };
    let lobe = KernelLobe::new(&hf, s).unwrap();
    let wi = dir(0.2, 0.1);
    let subset = lobe.draw([30.2, 50.7], wi, 0.6, 8, [0.3, 0.7]).unwrap();
    let p = chi2_of(
        |rng| subset.sample(rng.random()),
        &|o| Direction::in_disc(o[0], o[1]).map_or(0.0, |wo| subset.density(wo)),
        CHI2_SAMPLES,
        6,
    );
    assert!(p > chi2_threshold());
}

#[test]
fn invalid_input_gives_nothing() {
    let hf = isotropic(51);
    assert!(KernelLobe::new(&hf, settings(Model::Rohs, 0.0)).is_err());
    assert!(KernelLobe::new(&hf, settings(Model::Rohs, f64::NAN)).is_err());
    assert!(KernelLobe::new(&hf, settings(Model::Rohs, 1e6)).is_err());
    let lobe = KernelLobe::new(&hf, WaveSettings::default()).unwrap();
    let (wi, wo) = (dir(0.2, 0.1), dir(-0.2, -0.1));
    let down = Direction {
        x: 0.0,
        y: 0.0,
        z: -1.0,
    };
    let nan = Direction {
        x: f64::NAN,
        y: 0.0,
        z: 1.0,
    };
    assert!(lobe.density([1.0, 2.0], wi, wo, 0.5) > 0.0);
    for (c, i, o, l) in [
        ([f64::NAN, 2.0], wi, wo, 0.5),
        ([1.0, f64::INFINITY], wi, wo, 0.5),
        ([1.0, 2.0], wi, wo, 0.0),
        ([1.0, 2.0], wi, wo, -0.5),
        ([1.0, 2.0], wi, wo, f64::NAN),
        ([1.0, 2.0], down, wo, 0.5),
        ([1.0, 2.0], wi, down, 0.5),
        ([1.0, 2.0], nan, wo, 0.5),
        ([1.0, 2.0], wi, nan, 0.5),
    ] {
        assert_eq!(lobe.density(c, i, o, l), 0.0);
        assert_eq!(lobe.density_brute(c, i, o, l), 0.0);
    }
    assert!(lobe.sample([1.0, 2.0], wi, 0.5, [0.5; 4]).is_some());
    for u in [
        [1.0, 0.5, 0.5, 0.5],
        [0.5, -0.1, 0.5, 0.5],
        [0.5, 0.5, f64::NAN, 0.5],
    ] {
        assert!(lobe.sample([1.0, 2.0], wi, 0.5, u).is_none());
    }
    for (c, i, l) in [
        ([f64::NAN, 2.0], wi, 0.5),
        ([1.0, 2.0], wi, 0.0),
        ([1.0, 2.0], down, 0.5),
        ([1.0, 2.0], nan, 0.5),
    ] {
        assert!(lobe.sample(c, i, l, [0.5; 4]).is_none());
        assert!(lobe.draw(c, i, l, 8, [0.5; 2]).is_none());
    }
    let subset = lobe.draw([1.0, 2.0], wi, 0.5, 8, [0.5; 2]).unwrap();
    assert!(subset.sample([0.5; 3]).is_some());
    assert!(subset.sample([0.5, 1.0, 0.5]).is_none());
    assert_eq!(subset.density(down), 0.0);
    assert_eq!(subset.density(nan), 0.0);
    for (m, u) in [
        (0, [0.5; 2]),
        (17, [0.5; 2]),
        (8, [1.0, 0.5]),
        (8, [0.5, f64::NAN]),
    ] {
        assert!(
            lobe.draw([1.0, 2.0], wi, 0.5, m, u).is_none(),
            "m = {m}, u = {u:?}"
        );
    }
}
