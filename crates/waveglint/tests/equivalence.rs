//! Before/after equivalence of the engine's restructuring (issue 18): a fixed
//! set of point queries (every model, pruned and tabled, with kernel
//! counts), spectral queries, 2×2 subdivision, brute force, lobes (grid
//! product, pruned, spectral), a renderer's pattern of queries, and the
//! geometric evaluator, against the values the code at a362438 computed for
//! them: `tests/data/a362438.txt`, f64 bit patterns, one a line, the
//! AVX-512 value first and, where AVX2 and the baseline (which agree) give
//! another, that one second. Bit for bit, at the level this CPU runs,
//! except the two sections of [`TABLED_SPECTRAL`] and those of [`GEOMETRIC`].
//!
//! The fixture is small (41 kB) and was written by this file's `cases` run
//! on the code at a362438 (with `WAVEGLINT_WRITE_FIXTURE=path`, under
//! `WAVEGLINT_SIMD=avx512`, `avx2` and `baseline`), where `Optics::Wave` on a
//! lobe of OHS or R-OHS meant the grid product, `Optics::Grid` now: the only
//! change made to `cases` since. Never regenerate it from the code under
//! test.

use std::fmt::Write as _;

use waveglint::geometric::{GeometricBrdf, GeometricSettings};
use waveglint::heightfield::{Isotropic, Scratched};
use waveglint::lobe::{Lobe, LobeGrid};
use waveglint::optics::{BinSpacing, Direction, Model, SpectralSampling};
use waveglint::simd::Simd;
use waveglint::wave::{Optics, Query, WaveBrdf, WaveSettings};
use waveglint::Heightfield;

fn dir(x: f64, y: f64) -> Direction {
    Direction::from_xy(x, y).expect("inside the unit disc")
}

/// A rough 100×76 surface: partial leaf blocks at the edges, discs that wrap.
fn rough() -> Heightfield {
    Isotropic {
        rms_height: 0.3,
        correlation: 6.0,
    }
    .generate(100, 76, 1.0, 21)
    .unwrap()
}

const CENTERS: [[f64; 2]; 4] = [[50.0, 38.0], [2.0, 3.5], [99.5, 75.0], [-30.0, 120.25]];

/// Near the mirror direction (nothing pruned), far from it (all pruned) and
/// in between (part of the disc pruned).
const PAIRS: [([f64; 2], [f64; 2]); 5] = [
    ([0.0, 0.0], [0.0, 0.0]),
    ([0.3, 0.1], [-0.25, -0.2]),
    ([-0.6, 0.2], [0.55, -0.1]),
    ([0.2, 0.1], [0.5, 0.4]),
    ([0.2, 0.1], [0.35, -0.1]),
];

fn query(center: [f64; 2], (wi, wo): ([f64; 2], [f64; 2]), wavelength: f64) -> Query {
    Query {
        center,
        incident: dir(wi[0], wi[1]),
        outgoing: dir(wo[0], wo[1]),
        wavelength,
    }
}

fn settings(model: Model, coherence: f64) -> WaveSettings {
    WaveSettings {
        model,
        coherence,
        ..WaveSettings::default()
    }
}

/// Every case: a name and its values.
fn cases() -> Vec<(String, Vec<f64>)> {
    let hf = rough();
    let mut out = Vec::new();
    let wavenumber = SpectralSampling::with_spacing(8, BinSpacing::Wavenumber).unwrap();
    let equal_lambda = SpectralSampling::with_spacing(8, BinSpacing::Wavelength).unwrap();

    // Pruned point queries, untabled, every model: values and kernel counts.
    for model in Model::ALL {
        let brdf = WaveBrdf::new(&hf, settings(model, 10.0)).unwrap();
        let (mut f, mut n) = (Vec::new(), Vec::new());
        for (k, &c) in CENTERS.iter().enumerate() {
            for &p in &PAIRS {
                let (v, count) = brdf
                    .eval_counted(Optics::Wave, &query(c, p, [0.4, 0.5, 0.63, 0.5][k]))
                    .unwrap();
                f.push(v);
                n.push(count as f64);
            }
        }
        out.push((format!("point {model}"), f));
        out.push((format!("point {model} counts"), n));
    }

    // Single-wavelength phase tables (the renderer's single-λ path).
    for model in [Model::Rohs, Model::Ohs] {
        let brdf = WaveBrdf::new(&hf, settings(model, 10.0))
            .unwrap()
            .with_wavelengths(&[0.5]);
        let (mut f, mut n) = (Vec::new(), Vec::new());
        for &c in &CENTERS {
            for &p in &PAIRS {
                let (v, count) = brdf.eval_counted(Optics::Wave, &query(c, p, 0.5)).unwrap();
                f.push(v);
                n.push(count as f64);
            }
        }
        out.push((format!("tabled {model}"), f));
        out.push((format!("tabled {model} counts"), n));
    }

    // Spectral queries: 8 wavenumber bins untabled (R-OHS, Kirchhoff), as a
    // renderer prepares them (`with_wavelengths`), and equal-λ bins.
    let spectral = |brdf: &WaveBrdf, s: &SpectralSampling, centers: &[[f64; 2]]| {
        let mut f = Vec::new();
        for &c in centers {
            for &(wi, wo) in &PAIRS {
                f.extend(
                    brdf.eval_spectral(
                        Optics::Wave,
                        c,
                        dir(wi[0], wi[1]),
                        dir(wo[0], wo[1]),
                        s.wavelengths(),
                    )
                    .unwrap(),
                );
            }
        }
        f
    };
    for model in [Model::Rohs, Model::Kirchhoff] {
        let brdf = WaveBrdf::new(&hf, settings(model, 10.0)).unwrap();
        out.push((
            format!("spectral {model}"),
            spectral(&brdf, &wavenumber, &CENTERS[..2]),
        ));
    }
    let render = WaveBrdf::new(&hf, settings(Model::Rohs, 10.0))
        .unwrap()
        .with_wavelengths(wavenumber.wavelengths());
    out.push((
        "spectral rohs, render's tables".into(),
        spectral(&render, &wavenumber, &CENTERS[..2]),
    ));
    let brdf = WaveBrdf::new(&hf, settings(Model::Rohs, 10.0)).unwrap();
    out.push((
        "spectral rohs, equal-λ bins".into(),
        spectral(&brdf, &equal_lambda, &CENTERS[..1]),
    ));

    // 2×2 kernels per texel.
    let fine = WaveBrdf::subdivided(&hf, settings(Model::Rohs, 8.0), 2).unwrap();
    let mut f = Vec::new();
    for &c in &CENTERS[..2] {
        for &p in &PAIRS[..3] {
            f.push(fine.eval(Optics::Wave, &query(c, p, 0.5)).unwrap());
        }
    }
    f.extend(spectral(&fine, &wavenumber, &CENTERS[..1]));
    out.push(("subdivided 2".into(), f));

    // Brute force.
    let f = PAIRS
        .iter()
        .map(|&p| {
            brdf.eval(Optics::Brute, &query(CENTERS[1], p, 0.5))
                .unwrap()
        })
        .collect();
    out.push(("brute".into(), f));

    // Lobes: R-OHS by the grid product (at a362438 `Optics::Wave` on a lobe
    // of a model that factors), GHS pixel by pixel (pruned), spectral.
    let none = |_| {};
    let wi = dir(0.2, 0.1);
    let window = |resolution, half_width| LobeGrid {
        resolution,
        center: [-0.2, -0.1],
        half_width,
    };
    let grid_lobe = Lobe::compute(
        &brdf,
        Optics::Grid,
        CENTERS[0],
        wi,
        0.5,
        LobeGrid::full(16),
        &none,
    )
    .unwrap();
    out.push(("lobe grid rohs".into(), grid_lobe.values));
    let ghs = WaveBrdf::new(&hf, settings(Model::Ghs, 10.0)).unwrap();
    let l = Lobe::compute(
        &ghs,
        Optics::Wave,
        CENTERS[2],
        wi,
        0.5,
        window(10, 0.4),
        &none,
    );
    out.push(("lobe pruned ghs".into(), l.unwrap().values));
    let l = Lobe::compute_spectral(
        &brdf,
        Optics::Grid,
        CENTERS[0],
        wi,
        &wavenumber,
        window(5, 0.5),
        &none,
    );
    out.push(("lobe grid rohs spectral".into(), l.unwrap().values));
    let kirchhoff = WaveBrdf::new(&hf, settings(Model::Kirchhoff, 10.0)).unwrap();
    let l = Lobe::compute_spectral(
        &kirchhoff,
        Optics::Wave,
        CENTERS[1],
        wi,
        &wavenumber,
        window(4, 0.3),
        &none,
    );
    out.push(("lobe pruned kirchhoff spectral".into(), l.unwrap().values));

    // A renderer's pattern: neighbouring x_c a few µm apart, directions
    // drifting slowly, single wavelength with tables and 8 with the render's
    // preparation, on a smooth 256² surface.
    let smooth = Isotropic::default().generate(256, 256, 1.0, 1).unwrap();
    let single = WaveBrdf::new(&smooth, WaveSettings::default())
        .unwrap()
        .with_wavelengths(&[0.4]);
    let eight = WaveBrdf::new(&smooth, WaveSettings::default())
        .unwrap()
        .with_wavelengths(wavenumber.wavelengths());
    let (mut f1, mut f8) = (Vec::new(), Vec::new());
    for j in 0..4 {
        for i in 0..8 {
            let (a, b) = (i as f64, j as f64);
            let c = [40.0 + 2.5 * a, 250.0 + 3.0 * b];
            let wi = dir(0.25 - 0.01 * a, 0.1 + 0.005 * b);
            let wo = dir(-0.22 + 0.008 * a, -0.12 + 0.004 * b);
            let q = Query {
                center: c,
                incident: wi,
                outgoing: wo,
                wavelength: 0.4,
            };
            f1.push(single.eval(Optics::Wave, &q).unwrap());
            f8.extend(
                eight
                    .eval_spectral(Optics::Wave, c, wi, wo, wavenumber.wavelengths())
                    .unwrap(),
            );
        }
    }
    out.push(("render pattern single".into(), f1));
    out.push(("render pattern spectral".into(), f8));

    // Geometric optics (shares the SIMD dispatch and the slope stencil).
    let scratched = Scratched::default().generate(128, 128, 1.0, 3).unwrap();
    for (name, surface) in [("rough", &hf), ("scratched", &scratched)] {
        let g = GeometricBrdf::new(surface, GeometricSettings::matching_wave(10.0, 0.5)).unwrap();
        let (mut f, mut n) = (Vec::new(), Vec::new());
        for &c in &CENTERS {
            for &(wi, wo) in &PAIRS {
                let (v, count) = g.eval_counted(c, dir(wi[0], wi[1]), dir(wo[0], wo[1]));
                f.push(v);
                n.push(count as f64);
            }
        }
        out.push((format!("geometric {name}"), f));
        out.push((format!("geometric {name} counts"), n));
    }
    out
}

/// The fixture's text: `# name count`, then one bit pattern a line.
fn format_cases(cases: &[(String, Vec<f64>)]) -> String {
    let mut s = String::new();
    for (name, values) in cases {
        writeln!(s, "# {name} {}", values.len()).unwrap();
        for v in values {
            writeln!(s, "{:016x}", v.to_bits()).unwrap();
        }
    }
    s
}

/// The sections computed since a362438 by the tabled spectral kernel
/// (`with_wavelengths` of wavenumbers in progression, `pruned/spectral_row.rs`),
/// which sums the same terms in another order and rounding: they are held
/// to [`FIELD_TOLERANCE`] instead of bit for bit. Measured: 3.3·10⁻⁷
/// (AVX-512), 3.9·10⁻⁷ (AVX2, baseline).
const TABLED_SPECTRAL: [&str; 2] = ["spectral rohs, render's tables", "render pattern spectral"];

/// The geometric sections since the normal boxes' per-axis bound (issue
/// 15, `geometric/hierarchy.rs`): tighter boxes skip leaves that the old
/// ones kept only because another element of the leaf reached far, and
/// with them elements beyond 4σ̄ that the element test at 6σ would have
/// kept. Their values are held to [`FIELD_TOLERANCE`] (measured 1.2·10⁻⁸),
/// their counts of evaluated elements to at most a362438's and at least
/// 98% of it (measured 99.3%).
const GEOMETRIC: [&str; 2] = ["geometric rough", "geometric scratched"];

/// `|√f − √f_a362438|` at most this fraction of the section's peak field.
const FIELD_TOLERANCE: f64 = 2e-6;

/// The fixture's sections: name, then per value its bit patterns (AVX-512,
/// and AVX2/baseline where they differ).
fn read_fixture() -> Vec<(String, Vec<Vec<u64>>)> {
    let text = include_str!("data/a362438.txt");
    let mut sections: Vec<(String, Vec<Vec<u64>>)> = Vec::new();
    for line in text.lines() {
        if let Some(header) = line.strip_prefix("# ") {
            let (name, _) = header.rsplit_once(' ').expect("# name count");
            sections.push((name.to_string(), Vec::new()));
        } else {
            let bits = line
                .split(' ')
                .map(|h| u64::from_str_radix(h, 16).expect("hex bits"))
                .collect();
            sections.last_mut().expect("a section").1.push(bits);
        }
    }
    sections
}

#[test]
fn values_equal_those_of_a362438() {
    let cases = cases();
    if let Ok(path) = std::env::var("WAVEGLINT_WRITE_FIXTURE") {
        std::fs::write(&path, format_cases(&cases)).unwrap();
        eprintln!("wrote {path}");
        return;
    }
    let column = usize::from(Simd::detect() != Simd::Avx512);
    let fixture = read_fixture();
    assert_eq!(
        cases.iter().map(|c| &c.0).collect::<Vec<_>>(),
        fixture.iter().map(|f| &f.0).collect::<Vec<_>>()
    );
    let mut failures = Vec::new();
    let mut compared = 0;
    for ((name, values), (_, expected)) in cases.iter().zip(&fixture) {
        assert_eq!(values.len(), expected.len(), "{name}");
        let expected: Vec<f64> = expected
            .iter()
            .map(|e| f64::from_bits(*e.get(column).unwrap_or(&e[0])))
            .collect();
        // Fields √f_r relative to the section's peak field, for the
        // sections the tabled spectral kernel now computes.
        let tabled_spectral = TABLED_SPECTRAL.contains(&name.as_str());
        let geometric = GEOMETRIC.contains(&name.as_str());
        let geometric_counts = GEOMETRIC.iter().any(|g| *name == format!("{g} counts"));
        let peak = expected.iter().cloned().fold(0.0, f64::max).sqrt();
        let mut worst = 0.0f64;
        for (i, (v, e)) in values.iter().zip(&expected).enumerate() {
            compared += 1;
            let field = (v.sqrt() - e.sqrt()).abs() / peak;
            worst = worst.max(field);
            let same = if tabled_spectral || geometric {
                field <= FIELD_TOLERANCE
            } else if geometric_counts {
                v <= e && *v >= 0.98 * e
            } else {
                v.to_bits() == e.to_bits()
            };
            if !same {
                let rel = (v - e).abs() / e.abs().max(f64::MIN_POSITIVE);
                failures.push(format!(
                    "{name}[{i}]: {v:e}, at a362438 {e:e} ({rel:.1e} relative, field {field:.1e} of the peak)"
                ));
            }
        }
        if tabled_spectral || geometric {
            eprintln!("{name}: fields within {worst:.1e} of the peak field");
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {compared} values differ:\n{}",
        failures.len(),
        failures[..failures.len().min(30)].join("\n")
    );
    assert_eq!(compared, 1663);
}
