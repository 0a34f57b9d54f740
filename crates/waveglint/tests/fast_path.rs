//! The vectorised f32 leaf loops against the plain f64 evaluation of the same
//! terms (issue 4): where pruning keeps every kernel of the disc, the two sum
//! identical term sets, so they must agree to float rounding.

mod common;

use common::dir;
use waveglint::heightfield::{Heightfield, Isotropic};
use waveglint::optics::{Direction, Model};
use waveglint::wave::{Optics, Query, WaveBrdf, WaveSettings};

/// A rough 100×76 surface: sides that are no multiples of the 8-texel
/// leaves, so that edge blocks are exercised, and small enough that discs
/// at x_c near its corners wrap around the tile.
fn wrapped_surface() -> Heightfield {
    Isotropic {
        rms_height: 0.3,
        correlation: 6.0,
    }
    .generate(100, 76, 1.0, 21)
    .unwrap()
}

#[test]
fn fast_path_equals_scalar_evaluation_of_the_same_terms() {
    let hf = wrapped_surface();
    let mut compared = 0;
    for model in [Model::Rohs, Model::Ghs, Model::Kirchhoff] {
        let brdf = WaveBrdf::new(
            &hf,
            WaveSettings {
                model,
                coherence: 10.0,
                ..WaveSettings::default()
            },
        )
        .unwrap();
        for (k, center) in [[50.0, 38.0], [2.0, 3.5], [99.5, 75.0], [-30.0, 120.25]]
            .into_iter()
            .enumerate()
        {
            for (wi, wo) in [
                ([0.0, 0.0], [0.0, 0.0]),
                ([0.3, 0.1], [-0.25, -0.2]),
                ([-0.6, 0.2], [0.55, -0.1]),
            ] {
                let q = Query {
                    center,
                    incident: dir(wi[0], wi[1]),
                    outgoing: dir(wo[0], wo[1]),
                    wavelength: 0.4 + 0.1 * k as f64,
                };
                let (fast, n_fast) = brdf.eval_counted(Optics::Wave, &q).unwrap();
                let (slow, n_slow) = brdf.eval_counted(Optics::Brute, &q).unwrap();
                if n_fast != n_slow {
                    continue; // pruning dropped kernels: not the same sum
                }
                compared += 1;
                let rel = (fast - slow).abs() / slow;
                assert!(
                    rel <= 1e-4,
                    "{model} x_c {center:?} ω_i {wi:?} ω_o {wo:?}: fast {fast:.7e}, scalar {slow:.7e}, rel {rel:.2e}"
                );
            }
        }
    }
    assert!(compared >= 24, "only {compared} queries kept every kernel");
}

/// Relative difference, against the larger of the two.
fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs()).max(1e-300)
}

/// Whether two f32 evaluations of the same pruned term set agree to float
/// rounding. Each term's rounding error is relative to the term, so the error
/// of the field `Σ T_k` scales with `Σ |T_k|`, not with `|Σ T_k|`: far from
/// the mirror direction, where the terms cancel, f_r has few correct digits
/// in either path (against the f64 brute force the tabled path is the more
/// accurate). So compare fields, `√f_r`, relative to the coherent field
/// `√peak` (f_r at the mirror direction), as well as f_r itself near the peak.
fn fields_agree(a: f64, b: f64, peak: f64) -> bool {
    rel(a, b) <= 1e-4 || (a.sqrt() - b.sqrt()).abs() <= 1e-5 * peak.sqrt()
}

/// f_r at the mirror direction of `wi`.
fn peak(brdf: &WaveBrdf, center: [f64; 2], wi: [f64; 2], wavelength: f64) -> f64 {
    let q = Query {
        center,
        incident: dir(wi[0], wi[1]),
        outgoing: dir(-wi[0], -wi[1]),
        wavelength,
    };
    brdf.eval(Optics::Wave, &q).unwrap()
}

/// Lobe grids summed as one matrix product (`WaveBrdf::eval_grid`) against
/// the f64 brute force pixel by pixel: the same terms, every kernel of the
/// disc, so they must agree to float rounding. Over the whole hemisphere and
/// a narrow window, on a wrapped 100×76 surface (discs crossing the tile's
/// corners) and a subdivided one, for both models that factor; the others
/// are refused.
#[test]
fn grids_equal_the_brute_force_evaluator() {
    let hf = wrapped_surface();
    let mut compared = 0;
    for (model, n) in [(Model::Rohs, 1), (Model::Ohs, 1), (Model::Rohs, 2)] {
        let settings = WaveSettings {
            model,
            coherence: 6.0,
            ..WaveSettings::default()
        };
        let brdf = WaveBrdf::subdivided(&hf, settings, n).unwrap();
        assert!(brdf.evaluates_grids());
        for (center, wi, wavelength) in [
            ([50.0, 38.0], [0.2, 0.1], 0.5),
            ([2.0, 75.5], [-0.5, 0.3], 0.42),
            ([-30.0, 120.25], [0.0, 0.0], 0.7),
        ] {
            let incident = dir(wi[0], wi[1]);
            let p = brdf
                .eval(
                    Optics::Brute,
                    &Query {
                        center,
                        incident,
                        outgoing: dir(-wi[0], -wi[1]),
                        wavelength,
                    },
                )
                .unwrap();
            // 19 columns by 21 rows: neither a multiple of the tiles; 530
            // columns: more than one chunk of columns.
            let windows = [
                ([0.0, 0.0], 1.0, 19, 21),
                ([-wi[0] + 0.03, -wi[1]], 0.25, 19, 21),
                ([-wi[0], -wi[1]], 0.3, 530, 2),
            ];
            for (c, h, nx, ny) in windows {
                let axis = |c: f64, k: usize| -> Vec<f64> {
                    (0..k)
                        .map(|j| c + h * (2.0 * j as f64 / (k - 1) as f64 - 1.0))
                        .collect()
                };
                let (xs, ys) = (axis(c[0], nx), axis(c[1], ny));
                let grid = brdf
                    .eval_grid(center, incident, wavelength, &xs, &ys)
                    .unwrap();
                for (i, &y) in ys.iter().enumerate() {
                    for (j, &x) in xs.iter().enumerate() {
                        let a = grid[i * xs.len() + j];
                        let Ok(outgoing) = Direction::from_xy(x, y) else {
                            assert_eq!(a, 0.0);
                            continue;
                        };
                        let q = Query {
                            center,
                            incident,
                            outgoing,
                            wavelength,
                        };
                        let b = brdf.eval(Optics::Brute, &q).unwrap();
                        compared += 1;
                        assert!(
                            fields_agree(a, b, p),
                            "{model} n {n} x_c {center:?} ω_i {wi:?} ω_o ({x}, {y}) λ {wavelength}: grid {a:.7e}, brute {b:.7e}, peak {p:.3e}"
                        );
                    }
                }
            }
        }
    }
    assert!(compared > 3 * 3 * 1500, "only {compared} pixels compared");
    let brdf = WaveBrdf::new(&hf, WaveSettings::default()).unwrap();
    let wi = dir(0.2, 0.1);
    assert!(brdf
        .eval_grid([0.0; 2], wi, 0.5, &[], &[0.0])
        .unwrap()
        .is_empty());
    assert!(brdf
        .eval_grid([0.0; 2], wi, 0.5, &[f64::NAN], &[0.0])
        .is_err());
    for model in [Model::Ghs, Model::Rghs, Model::Kirchhoff] {
        let settings = WaveSettings {
            model,
            coherence: 6.0,
            ..WaveSettings::default()
        };
        let brdf = WaveBrdf::new(&hf, settings).unwrap();
        assert!(!brdf.evaluates_grids());
        assert!(brdf
            .eval_grid([0.0; 2], dir(0.0, 0.0), 0.5, &[0.0], &[0.0])
            .is_err());
    }
}

/// The phase tables of `WaveBrdf::with_wavelengths` (per-texel phasors,
/// row/column phasors per query) against the untabled fast path and the
/// brute-force reference, on a wrapped 100×76 surface (edge blocks, discs
/// crossing the tile's corners), for the models that table (OHS, R-OHS) and
/// those that fall back (GHS, Kirchhoff).
#[test]
fn phase_tables_equal_the_untabled_and_brute_evaluators() {
    let hf = wrapped_surface();
    let mut compared_brute = 0;
    for (model, tabled_wavelength) in [
        (Model::Rohs, 0.4),
        (Model::Rohs, 0.6),
        (Model::Ohs, 0.4),
        (Model::Ghs, 0.4),
        (Model::Kirchhoff, 0.6),
    ] {
        let settings = WaveSettings {
            model,
            coherence: 10.0,
            ..WaveSettings::default()
        };
        let plain = WaveBrdf::new(&hf, settings).unwrap();
        let tabled = WaveBrdf::new(&hf, settings)
            .unwrap()
            .with_wavelengths(&[tabled_wavelength]);
        let tables = matches!(model, Model::Rohs | Model::Ohs);
        assert_eq!(tabled.phase_table_bytes() > 0, tables, "{model}");
        for center in [[50.0, 38.0], [2.0, 3.5], [99.5, 75.0], [-30.0, 120.25]] {
            for (wi, wo) in [
                ([0.0, 0.0], [0.0, 0.0]),
                ([0.3, 0.1], [-0.25, -0.2]),
                ([-0.6, 0.2], [0.55, -0.1]),
                ([0.2, 0.1], [0.5, 0.4]),
            ] {
                for wavelength in [tabled_wavelength, 0.55] {
                    let q = Query {
                        center,
                        incident: dir(wi[0], wi[1]),
                        outgoing: dir(wo[0], wo[1]),
                        wavelength,
                    };
                    let (a, na) = tabled.eval_counted(Optics::Wave, &q).unwrap();
                    let (b, nb) = plain.eval_counted(Optics::Wave, &q).unwrap();
                    assert_eq!(na, nb, "{model} {center:?} λ {wavelength}");
                    let p = peak(&plain, center, wi, wavelength);
                    assert!(
                        fields_agree(a, b, p),
                        "{model} x_c {center:?} ω_i {wi:?} ω_o {wo:?} λ {wavelength}: tabled {a:.7e}, untabled {b:.7e}"
                    );
                    let (c, nc) = tabled.eval_counted(Optics::Brute, &q).unwrap();
                    if nc == na {
                        compared_brute += 1;
                        assert!(
                            rel(a, c) <= 1e-4,
                            "{model} x_c {center:?} ω_i {wi:?} ω_o {wo:?} λ {wavelength}: tabled {a:.7e}, brute {c:.7e}"
                        );
                    }
                }
            }
        }
    }
    assert!(
        compared_brute >= 50,
        "only {compared_brute} queries kept every kernel"
    );
}

/// A single wavelength's tables on a surface subdivided 2×2 (kernels on
/// the bicubic interpolant) equal untabled queries; spectral queries with
/// those tables, which they do not serve, equal untabled ones bit for bit.
#[test]
fn phase_tables_on_subdivided_surfaces() {
    let hf = Isotropic {
        rms_height: 0.25,
        correlation: 5.0,
    }
    .generate(64, 48, 1.0, 5)
    .unwrap();
    let wavelengths: Vec<f64> = (0..8)
        .map(|k| 0.36 + 0.47 * (k as f64 + 0.5) / 8.0)
        .collect();
    let mut compared = 0;
    for (model, n) in [(Model::Rohs, 1), (Model::Ohs, 1), (Model::Rohs, 2)] {
        let settings = WaveSettings {
            model,
            coherence: 8.0,
            ..WaveSettings::default()
        };
        let plain = WaveBrdf::subdivided(&hf, settings, n).unwrap();
        let tabled = WaveBrdf::subdivided(&hf, settings, n)
            .unwrap()
            .with_wavelengths(&[wavelengths[2]]);
        assert!(tabled.phase_table_bytes() > 0);
        for center in [[32.0, 24.0], [1.0, 47.0], [63.7, 0.2]] {
            for (wi, wo) in [
                ([0.2, 0.1], [-0.22, -0.05]),
                ([0.2, 0.1], [0.1, -0.4]),
                ([-0.5, 0.3], [0.9, -0.2]),
            ] {
                let (wi, wo) = (dir(wi[0], wi[1]), dir(wo[0], wo[1]));
                let q = Query {
                    center,
                    incident: wi,
                    outgoing: wo,
                    wavelength: wavelengths[2],
                };
                let (a, b) = (tabled.eval(Optics::Wave, &q), plain.eval(Optics::Wave, &q));
                let p = peak(&plain, center, [wi.x, wi.y], q.wavelength);
                let (a, b) = (a.unwrap(), b.unwrap());
                assert!(
                    fields_agree(a, b, p),
                    "{model} n {n} x_c {center:?}: tabled {a:.7e}, untabled {b:.7e}"
                );
                let spectral = |brdf: &WaveBrdf| {
                    let f = brdf.eval_spectral(Optics::Wave, center, wi, wo, &wavelengths);
                    f.unwrap().iter().map(|v| v.to_bits()).collect::<Vec<_>>()
                };
                assert_eq!(spectral(&tabled), spectral(&plain));
                compared += 1;
            }
        }
    }
    assert_eq!(compared, 27);
}

/// Wavenumbers in arithmetic progression (equal wavenumber bins) take the
/// recurrence path of the spectral leaf loop: its results must equal separate
/// single-wavelength queries and the f64 brute force, for every model, on a
/// subdivided surface, in any order of the wavelengths, and where leaves are
/// pruned for some wavelengths only (far from the mirror direction).
#[test]
fn wavenumber_progression_equals_separate_queries() {
    let hf = Isotropic {
        rms_height: 0.25,
        correlation: 5.0,
    }
    .generate(64, 48, 1.0, 7)
    .unwrap();
    let (k_lo, k_hi) = (1.0 / 0.83, 1.0 / 0.36);
    let ascending: Vec<f64> = (0..8)
        .map(|j| 1.0 / (k_lo + (k_hi - k_lo) * (j as f64 + 0.5) / 8.0))
        .rev()
        .collect();
    let mut shuffled = ascending.clone();
    shuffled.swap(0, 5);
    shuffled.swap(2, 7);
    let two = vec![0.5, 1.0 / (2.0 + 0.3)];
    let mut compared = 0;
    for (model, n) in [
        (Model::Rohs, 1),
        (Model::Ohs, 1),
        (Model::Ghs, 1),
        (Model::Kirchhoff, 1),
        (Model::Rohs, 2),
    ] {
        let settings = WaveSettings {
            model,
            coherence: 8.0,
            ..WaveSettings::default()
        };
        let brdf = WaveBrdf::subdivided(&hf, settings, n).unwrap();
        for center in [[32.0, 24.0], [1.0, 47.0]] {
            for (wi, wo) in [
                ([0.2, 0.1], [-0.22, -0.05]),
                ([0.2, 0.1], [0.1, -0.4]),
                ([-0.5, 0.3], [0.9, -0.2]),
            ] {
                let (wi, wo) = (dir(wi[0], wi[1]), dir(wo[0], wo[1]));
                for wl in [&ascending, &shuffled, &two] {
                    let spectral = brdf
                        .eval_spectral(Optics::Wave, center, wi, wo, wl)
                        .unwrap();
                    let brute = brdf
                        .eval_spectral(Optics::Brute, center, wi, wo, wl)
                        .unwrap();
                    for (k, &lambda) in wl.iter().enumerate() {
                        let q = Query {
                            center,
                            incident: wi,
                            outgoing: wo,
                            wavelength: lambda,
                        };
                        let single = brdf.eval(Optics::Wave, &q).unwrap();
                        let p = peak(&brdf, center, [wi.x, wi.y], lambda);
                        let a = spectral[k];
                        assert!(
                            fields_agree(a, single, p),
                            "{model} n {n} x_c {center:?} λ {lambda}: progression {a:.7e}, single {single:.7e}"
                        );
                        // Pruning drops the terms past the cut, so against the
                        // brute force the recurrences may err only as much as
                        // the per-wavelength path does.
                        let err = |f: f64| (f.sqrt() - brute[k].sqrt()).abs();
                        assert!(
                            err(a) <= err(single) + 1e-5 * p.sqrt(),
                            "{model} n {n} x_c {center:?} λ {lambda}: progression {a:.7e}, single {single:.7e}, brute {:.7e}",
                            brute[k]
                        );
                        compared += 1;
                    }
                }
            }
        }
    }
    assert_eq!(compared, 5 * 2 * 3 * 18);
}

/// The tabled spectral kernel (`with_wavelengths` of wavenumbers in
/// arithmetic progression, the renderer's spectral path) against the
/// untabled recurrences, separate untabled single-wavelength queries and
/// the f64 brute force: 8 wavenumber bins (the default), 2 and 16
/// wavelengths, R-OHS and OHS, one and 2×2 kernels a texel, on a wrapped
/// 100×76 surface, near the mirror direction and where leaves are pruned
/// for some wavelengths only. Against brute force the tabled path may err
/// only as much as the untabled one, plus f32 rounding.
#[test]
fn spectral_tables_equal_separate_queries_and_brute_force() {
    let hf = wrapped_surface();
    let progression = |n: usize| -> Vec<f64> {
        let (k_lo, k_hi) = (1.0 / 0.83, 1.0 / 0.36);
        (0..n)
            .map(|j| 1.0 / (k_lo + (k_hi - k_lo) * (j as f64 + 0.5) / n as f64))
            .collect()
    };
    use waveglint::optics::{BinSpacing, SpectralSampling};
    let eight = SpectralSampling::with_spacing(8, BinSpacing::Wavenumber)
        .unwrap()
        .wavelengths()
        .to_vec();
    let mut compared = 0;
    for (model, n) in [(Model::Rohs, 1), (Model::Ohs, 1), (Model::Rohs, 2)] {
        let settings = WaveSettings {
            model,
            coherence: 8.0,
            ..WaveSettings::default()
        };
        let plain = WaveBrdf::subdivided(&hf, settings, n).unwrap();
        for wavelengths in [eight.clone(), progression(2), progression(16)] {
            let tabled = WaveBrdf::subdivided(&hf, settings, n)
                .unwrap()
                .with_wavelengths(&wavelengths);
            let blocks = (100 * n).div_ceil(8) * (76 * n).div_ceil(8);
            assert_eq!(tabled.phase_table_bytes(), blocks * 64 * 24);
            for center in [[50.0, 38.0], [2.0, 75.5], [-30.0, 120.25]] {
                for (wi, wo) in [
                    ([0.2, 0.1], [-0.22, -0.05]),
                    ([0.3, 0.1], [0.2, -0.3]),
                    ([-0.5, 0.3], [0.9, -0.2]),
                ] {
                    let (wi, wo) = (dir(wi[0], wi[1]), dir(wo[0], wo[1]));
                    let spectral = |brdf: &WaveBrdf, optics| {
                        brdf.eval_spectral(optics, center, wi, wo, &wavelengths)
                            .unwrap()
                    };
                    let (a, b) = (
                        spectral(&tabled, Optics::Wave),
                        spectral(&plain, Optics::Wave),
                    );
                    let brute = spectral(&plain, Optics::Brute);
                    for (k, &lambda) in wavelengths.iter().enumerate() {
                        let q = Query {
                            center,
                            incident: wi,
                            outgoing: wo,
                            wavelength: lambda,
                        };
                        let single = plain.eval(Optics::Wave, &q).unwrap();
                        // The lobe's peak is at least this direction's value:
                        // f_r at the mirror direction alone can be a speckle
                        // minimum, too small a scale for f32 rounding.
                        let p = peak(&plain, center, [wi.x, wi.y], lambda).max(brute[k]);
                        assert!(
                            fields_agree(a[k], b[k], p) && fields_agree(a[k], single, p),
                            "{model} n {n} x_c {center:?} λ {lambda}: tabled {:.7e}, untabled {:.7e}, single {single:.7e}",
                            a[k],
                            b[k]
                        );
                        let err = |f: f64| (f.sqrt() - brute[k].sqrt()).abs();
                        assert!(
                            err(a[k]) <= err(b[k]) + 1e-5 * p.sqrt(),
                            "{model} n {n} x_c {center:?} λ {lambda}: tabled {:.7e}, untabled {:.7e}, brute {:.7e}",
                            a[k],
                            b[k],
                            brute[k]
                        );
                        compared += 1;
                    }
                }
            }
        }
    }
    assert_eq!(compared, 3 * 9 * (8 + 2 + 16));
}

/// `eval_batch` returns each query's own value, bit for bit, in the order
/// given, whatever order it evaluates them in; a batch with an invalid
/// query fails with that query's error.
#[test]
fn batch_equals_one_by_one() {
    let hf = wrapped_surface();
    let untabled = WaveBrdf::new(&hf, WaveSettings::default()).unwrap();
    let tabled = WaveBrdf::new(&hf, WaveSettings::default())
        .unwrap()
        .with_wavelengths(&[0.5]);
    // Centres over and beyond the tile (periodic), a lattice walked in an
    // order that the Hilbert sort must permute.
    let queries: Vec<Query> = (0..300)
        .map(|k| {
            let (a, b) = ((k * 37) % 300, (k * 101) % 300);
            Query {
                center: [a as f64 * 0.77 - 60.0, b as f64 * 0.61 - 40.0],
                incident: dir(0.2, 0.1),
                outgoing: dir(-0.2 + 0.001 * (k % 7) as f64, -0.1),
                wavelength: if k % 3 == 0 { 0.6 } else { 0.5 },
            }
        })
        .collect();
    for brdf in [&untabled, &tabled] {
        for optics in [Optics::Wave, Optics::Brute] {
            let batch = brdf.eval_batch(optics, &queries).unwrap();
            for (q, f) in queries.iter().zip(&batch) {
                assert_eq!(f.to_bits(), brdf.eval(optics, q).unwrap().to_bits());
            }
        }
    }
    let mut bad = queries.clone();
    bad[123].wavelength = -1.0;
    let err = tabled.eval_batch(Optics::Wave, &bad).unwrap_err();
    assert!(err.to_string().contains("wavelength -1"), "{err}");
}

/// No tables past the memory budget, for invalid wavelengths or for
/// several wavelengths not in wavenumber progression; 16 bytes a kernel for
/// one.
#[test]
fn phase_tables_respect_the_budget() {
    let hf = waveglint::Heightfield::flat(64, 64, 1.0).unwrap();
    let brdf = WaveBrdf::new(&hf, WaveSettings::default()).unwrap();
    let brdf = brdf.with_wavelengths(&[f64::NAN]);
    assert_eq!(brdf.phase_table_bytes(), 0);
    let brdf = brdf.with_wavelengths(&[-1.0]);
    assert_eq!(brdf.phase_table_bytes(), 0);
    let brdf = brdf.with_wavelengths(&[0.5]);
    assert_eq!(brdf.phase_table_bytes(), 64 * 64 * 16);
    let brdf = brdf.with_wavelengths(&[0.5, 0.6, 0.7]);
    assert_eq!(brdf.phase_table_bytes(), 0);
    // Wavenumbers in progression: up to 16, 24 bytes a kernel.
    let brdf = brdf.with_wavelengths(&[0.5, 1.0 / 2.5, 1.0 / 3.0]);
    assert_eq!(brdf.phase_table_bytes(), 64 * 64 * 24);
    let many: Vec<f64> = (0..17).map(|j| 1.0 / (1.2 + 0.1 * j as f64)).collect();
    assert_eq!(brdf.with_wavelengths(&many).phase_table_bytes(), 0);
    // 513 × 512 leaf blocks of 64 kernels, 16 bytes each: past 256 MiB.
    let big = waveglint::Heightfield::flat(4104, 4096, 1.0).unwrap();
    let brdf = WaveBrdf::new(&big, WaveSettings::default()).unwrap();
    assert_eq!(brdf.with_wavelengths(&[0.5]).phase_table_bytes(), 0);
}

/// `Lobe::compute` with the grid product evaluates large lobes in bands of
/// `GRID_BAND` rows (for its progress); the bands must reassemble into the
/// lobe that one product over all rows gives, pixel for pixel.
#[test]
fn grid_lobes_in_bands_equal_one_product() {
    use waveglint::lobe::{Lobe, LobeGrid, GRID_BAND};
    let hf = wrapped_surface();
    // A small coherence area keeps the two products of over 10⁶ pixels cheap.
    let settings = WaveSettings {
        coherence: 3.0,
        ..WaveSettings::default()
    };
    let brdf = WaveBrdf::new(&hf, settings).unwrap();
    let grid = LobeGrid {
        resolution: GRID_BAND + 40,
        center: [0.1, 0.0],
        half_width: 0.3,
    };
    let (center, incident) = ([50.0, 38.0], dir(0.1, 0.0));
    let calls = std::sync::atomic::AtomicU64::new(0);
    let pixels = std::sync::atomic::AtomicU64::new(0);
    let progress = |n| {
        calls.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        pixels.fetch_add(n, std::sync::atomic::Ordering::Relaxed);
    };
    let banded =
        Lobe::compute(&brdf, Optics::Grid, center, incident, 0.5, grid, &progress).unwrap();
    // Progress moves once a band, and adds up to the whole lobe.
    assert_eq!(calls.into_inner(), 2);
    assert_eq!(
        pixels.into_inner(),
        (grid.resolution * grid.resolution) as u64
    );
    let [xs, ys] = grid.axes();
    let whole = brdf.eval_grid(center, incident, 0.5, &xs, &ys).unwrap();
    assert_eq!(banded.values.len(), whole.len());
    let peak = whole.iter().cloned().fold(0.0, f64::max);
    assert!(peak > 0.0);
    let worst = banded
        .values
        .iter()
        .zip(&whole)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(
        worst <= 1e-6 * peak,
        "banded vs whole: {worst:e} of peak {peak:e}"
    );
}

/// `Lobe::of` has the `lobe` command's defaults (the grid product for R-OHS,
/// x_c at the middle of the tile, λ = 0.5 µm, 128 pixels over the disc),
/// and a generator's `tile` is its `generate` with the `Tile`'s values.
#[test]
fn lobe_builder_and_tile_defaults() {
    use waveglint::heightfield::Tile;
    use waveglint::lobe::{Lobe, LobeGrid};
    let iso = Isotropic {
        rms_height: 0.3,
        correlation: 6.0,
    };
    let hf = iso
        .tile(Tile {
            width: 100,
            height: 76,
            seed: 21,
            ..Tile::default()
        })
        .unwrap();
    assert_eq!(hf, wrapped_surface());
    assert_eq!(
        Tile::default(),
        Tile {
            width: 1024,
            height: 1024,
            texel: 1.0,
            seed: 1
        }
    );
    let brdf = WaveBrdf::new(&hf, WaveSettings::default()).unwrap();
    let wi = dir(0.2, 0.1);
    let built = Lobe::of(&brdf, wi).resolution(32).compute().unwrap();
    let grid = LobeGrid {
        resolution: 32,
        center: [0.0, 0.0],
        half_width: 1.0,
    };
    let explicit =
        Lobe::compute(&brdf, Optics::Grid, [50.0, 38.0], wi, 0.5, grid, &|_| {}).unwrap();
    assert_eq!(built.values, explicit.values);
    assert_eq!(built.wavelengths, vec![0.5]);
    assert_eq!(LobeGrid::default().resolution, 128);
}
