//! Conductor Fresnel reflectance and the metal IOR tables.

use num_complex::Complex64;
use waveglint::optics::{conductor_reflectance, Metal};
use waveglint::Error;

/// Normal-incidence reflectance ((n − 1)² + k²) / ((n + 1)² + k²).
fn normal(n: f64, k: f64) -> f64 {
    ((n - 1.0).powi(2) + k * k) / ((n + 1.0).powi(2) + k * k)
}

/// Dielectric Fresnel reflectance, from the angles (Fresnel's sine and
/// tangent laws): R_s = sin²(θᵢ − θₜ)/sin²(θᵢ + θₜ),
/// R_p = tan²(θᵢ − θₜ)/tan²(θᵢ + θₜ), with sin θₜ = sin θᵢ / n; 1 past the
/// critical angle. θᵢ in (0, π/2).
fn dielectric(theta_i: f64, n: f64) -> f64 {
    let sin_t = theta_i.sin() / n;
    if sin_t >= 1.0 {
        return 1.0;
    }
    let theta_t = sin_t.asin();
    let rs = ((theta_i - theta_t).sin() / (theta_i + theta_t).sin()).powi(2);
    let rp = ((theta_i - theta_t).tan() / (theta_i + theta_t).tan()).powi(2);
    0.5 * (rs + rp)
}

/// The rows (λ in µm, η + iκ) of a compiled-in table, parsed here independently.
fn rows(csv: &str) -> Vec<(f64, Complex64)> {
    csv.lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("wavelength") && !l.is_empty())
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|f| f.parse().unwrap()).collect();
            (v[0] / 1000.0, Complex64::new(v[1], v[2]))
        })
        .collect()
}

fn table(m: Metal) -> Vec<(f64, Complex64)> {
    rows(match m {
        Metal::Al => include_str!("../data/ior/Al.csv"),
        Metal::Ag => include_str!("../data/ior/Ag.csv"),
        Metal::Au => include_str!("../data/ior/Au.csv"),
        Metal::Cu => include_str!("../data/ior/Cu.csv"),
        Metal::Fe => include_str!("../data/ior/Fe.csv"),
    })
}

const ETAS: [(f64, f64); 6] = [
    (0.2, 3.0),
    (1.5, 1.9),
    (2.9, 3.0),
    (0.05, 5.0),
    (1.5, 0.0),
    (0.7, 0.0),
];

#[test]
fn normal_incidence_is_the_textbook_formula() {
    for (n, k) in ETAS {
        let r = conductor_reflectance(1.0, Complex64::new(n, k));
        assert!((r - normal(n, k)).abs() < 1e-14, "η = {n} + {k}i: {r}");
    }
}

#[test]
fn grazing_incidence_tends_to_one() {
    for (n, k) in ETAS {
        let eta = Complex64::new(n, k);
        assert_eq!(conductor_reflectance(0.0, eta), 1.0, "η = {eta}");
        let mut prev = 0.0;
        for c in [1e-2, 1e-3, 1e-4, 1e-6] {
            let r = conductor_reflectance(c, eta);
            assert!(r >= prev - 1e-12, "η = {eta}, cos = {c}: not increasing");
            prev = r;
        }
        assert!(1.0 - prev < 1e-4, "η = {eta}: R(cos = 1e-6) = {prev}");
    }
}

#[test]
fn zero_extinction_is_the_dielectric_formula() {
    for n in [1.33, 1.5, 2.4, 0.7] {
        for deg in [5.0, 20.0, 35.0, 44.0, 45.0, 50.0, 60.0, 75.0, 85.0, 89.0] {
            let theta = f64::to_radians(deg);
            let r = conductor_reflectance(theta.cos(), Complex64::new(n, 0.0));
            let want = dielectric(theta, n);
            assert!(
                (r - want).abs() < 1e-12,
                "n = {n}, θ = {deg}°: {r} vs {want}"
            );
        }
    }
}

#[test]
fn reflectance_is_in_the_unit_interval() {
    for m in Metal::ALL {
        for l in 0..=60 {
            let lambda = 0.3 + 0.01 * f64::from(l);
            for c in 0..=50 {
                let r = m.reflectance(f64::from(c) / 50.0, lambda);
                assert!(
                    (0.0..=1.0).contains(&r),
                    "{m}, λ = {lambda}, cos = {c}/50: {r}"
                );
            }
        }
    }
    // Out-of-range cosines are clamped.
    assert_eq!(
        Metal::Au.reflectance(1.5, 0.5),
        Metal::Au.reflectance(1.0, 0.5)
    );
    assert_eq!(Metal::Au.reflectance(-0.5, 0.5), 1.0);
}

#[test]
fn aluminium_reflects_about_ninety_percent_at_half_a_micron() {
    // The two rows either side of 0.5 µm, interpolated here.
    let t = table(Metal::Al);
    let i = t.iter().position(|&(w, _)| w > 0.5).unwrap();
    let ((w0, e0), (w1, e1)) = (t[i - 1], t[i]);
    let s = (0.5 - w0) / (w1 - w0);
    let eta = e0 * (1.0 - s) + e1 * s;
    let want = normal(eta.re, eta.im);
    let r = Metal::Al.reflectance(1.0, 0.5);
    assert!((r - want).abs() < 1e-12, "{r} vs {want}");
    assert!((r - 0.9).abs() < 0.03, "R_Al(0.5 µm) = {r}");
}

#[test]
fn gold_is_yellow() {
    let blue = Metal::Au.reflectance(1.0, 0.45);
    let red = Metal::Au.reflectance(1.0, 0.7);
    assert!(blue < red - 0.3, "R_Au: {blue} at 0.45 µm, {red} at 0.7 µm");
    // Silver and aluminium are nearly grey over the visible by comparison.
    for m in [Metal::Ag, Metal::Al] {
        let (b, r) = (m.reflectance(1.0, 0.45), m.reflectance(1.0, 0.7));
        assert!((b - r).abs() < 0.1, "{m}: {b} vs {r}");
    }
}

#[test]
fn table_rows_are_reproduced_and_ends_clamped() {
    for m in Metal::ALL {
        let t = table(m);
        for &(w, eta) in &t {
            let got = m.ior(w);
            assert!(
                (got - eta).norm() < 1e-12 * eta.norm(),
                "{m} at {w} µm: {got} vs {eta}"
            );
        }
        let (first, last) = (t[0], t[t.len() - 1]);
        assert_eq!(m.range_um(), (first.0, last.0));
        assert_eq!(m.ior(first.0 - 0.1), first.1, "{m}");
        assert_eq!(m.ior(0.0), first.1, "{m}");
        assert_eq!(m.ior(last.0 + 0.5), last.1, "{m}");
        assert_eq!(m.ior(f64::INFINITY), last.1, "{m}");
        assert!(m.ior(f64::NAN).re.is_nan());
        // Between two rows the value lies between them.
        let (w0, e0) = t[t.len() / 2];
        let (w1, e1) = t[t.len() / 2 + 1];
        let mid = m.ior(0.25 * w0 + 0.75 * w1);
        let want = 0.25 * e0 + 0.75 * e1;
        assert!((mid - want).norm() < 1e-12, "{m}: {mid} vs {want}");
    }
}

#[test]
fn iron_is_johnson_and_christy() {
    // Two rows of Johnson & Christy (1974), Table I, as in data/ior/Fe.csv.
    assert_eq!(Metal::Fe.ior(0.549), Complex64::new(2.95, 2.93));
    assert_eq!(Metal::Fe.ior(0.821), Complex64::new(2.94, 3.39));
    assert!(Metal::Fe.source().contains("Phys. Rev. B 9, 5056"));
    assert!(Metal::Au.source().contains("luxpop.com"));
    // Iron is darker than silver across the visible.
    for l in [0.4, 0.5, 0.6, 0.7, 0.8] {
        assert!(Metal::Fe.reflectance(1.0, l) < Metal::Ag.reflectance(1.0, l));
    }
}

#[test]
fn names_round_trip() {
    for m in Metal::ALL {
        let s = m.to_string();
        assert_eq!(s.parse::<Metal>().unwrap(), m);
        assert_eq!(s.to_uppercase().parse::<Metal>().unwrap(), m);
        assert_eq!(s.to_lowercase().parse::<Metal>().unwrap(), m);
    }
    assert_eq!(Metal::Au.to_string(), "Au");
    for (name, m) in [
        ("aluminium", Metal::Al),
        ("Aluminum", Metal::Al),
        ("SILVER", Metal::Ag),
        ("gold", Metal::Au),
        ("Copper", Metal::Cu),
        ("iron", Metal::Fe),
    ] {
        assert_eq!(name.parse::<Metal>().unwrap(), m, "{name}");
    }
}

#[test]
fn unknown_names_are_rejected_with_the_list() {
    for bad in ["", "Pt", "steel", " Au", "golden"] {
        match bad.parse::<Metal>() {
            Err(Error::Invalid(msg)) => {
                assert!(msg.contains(&format!("{bad:?}")), "{msg}");
                for accepted in ["Al", "Ag", "Au", "Cu", "Fe", "aluminium", "aluminum"] {
                    assert!(msg.contains(accepted), "{msg} lacks {accepted}");
                }
                for accepted in ["silver", "gold", "copper", "iron"] {
                    assert!(msg.contains(accepted), "{msg} lacks {accepted}");
                }
            }
            other => panic!("{bad:?} parsed as {other:?}"),
        }
    }
}
