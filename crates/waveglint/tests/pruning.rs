//! The pruned Gabor evaluator (`Optics::Wave`, the path a renderer runs)
//! against brute force over the whole 3σ_c disc (`Optics::Brute`): they
//! differ only by the truncated directional tails, so they must agree to
//! 2e-3 relative L2 over a lobe (issue 2); and the kernels the pruned
//! evaluator keeps must be exactly those whose leaf's slope box passes the
//! bound of docs/physics.md ("Pruning"), recomputed here from the surface.

mod common;

use common::{dir, lobe, window};
use waveglint::heightfield::Isotropic;
use waveglint::lobe::{relative_l2, LobeGrid};
use waveglint::optics::{Direction, Model};
use waveglint::wave::{Optics, Query, WaveBrdf, WaveSettings, BLOCK, CUT_SIGMAS};
use waveglint::Heightfield;

fn compare(hf: &Heightfield, model: Model, center: [f64; 2], inc: [f64; 2], grid: LobeGrid) -> f64 {
    let brdf = WaveBrdf::new(
        hf,
        WaveSettings {
            model,
            coherence: 10.0,
            ..WaveSettings::default()
        },
    )
    .unwrap();
    let wi = dir(inc[0], inc[1]);
    let w = lobe(&brdf, Optics::Wave, center, wi, 0.5, grid);
    let b = lobe(&brdf, Optics::Brute, center, wi, 0.5, grid);
    assert!(
        b.values.iter().any(|&v| v > 0.0),
        "brute-force lobe is empty"
    );
    relative_l2(&w.values, &b.values)
}

#[test]
fn pruned_matches_brute_force_on_a_rough_surface() {
    // rms slope per axis ≈ √2·0.3/4 ≈ 0.1: the directional pruning has work to do.
    let hf = Isotropic {
        rms_height: 0.3,
        correlation: 4.0,
    }
    .generate(256, 192, 1.0, 11)
    .unwrap();
    for model in [Model::Rohs, Model::Ghs, Model::Kirchhoff] {
        for inc in [[0.0, 0.0], [0.4, -0.3]] {
            let e = compare(&hf, model, [100.3, 60.7], inc, LobeGrid::full(48));
            assert!(
                e <= 2e-3,
                "{model} incident {inc:?}: relative L2 {e:.3e} > 2e-3"
            );
        }
    }
}

#[test]
fn pruned_matches_brute_force_near_the_mirror_direction() {
    let hf = Isotropic {
        rms_height: 0.25,
        correlation: 10.0,
    }
    .generate(256, 256, 1.0, 5)
    .unwrap();
    let e = compare(
        &hf,
        Model::Rohs,
        [128.0, 128.0],
        [0.2, 0.1],
        window(48, [-0.2, -0.1], 0.2),
    );
    assert!(e <= 2e-3, "relative L2 {e:.3e} > 2e-3");
}

/// The slope boxes of the leaf blocks, `[min H'x, max H'x, min H'y, max
/// H'y]` by block row and column, from f32 central differences written out
/// here (docs/physics.md, "Slopes"), not the library's.
fn leaf_boxes(hf: &Heightfield) -> Vec<Vec<[f32; 4]>> {
    let (w, h) = (hf.width(), hf.height());
    let inv_2l = (0.5 / hf.texel()) as f32;
    let mut boxes = vec![
        vec![
            [
                f32::INFINITY,
                f32::NEG_INFINITY,
                f32::INFINITY,
                f32::NEG_INFINITY
            ];
            w.div_ceil(BLOCK)
        ];
        h.div_ceil(BLOCK)
    ];
    for r in 0..h as isize {
        for c in 0..w as isize {
            let sx = (hf.at(r, c + 1) - hf.at(r, c - 1)) * inv_2l;
            let sy = (hf.at(r + 1, c) - hf.at(r - 1, c)) * inv_2l;
            let b = &mut boxes[r as usize / BLOCK][c as usize / BLOCK];
            *b = [b[0].min(sx), b[1].max(sx), b[2].min(sy), b[3].max(sy)];
        }
    }
    boxes
}

/// The number of kernels the pruning bound keeps for `q`: those of the disc
/// (every periodic copy) whose leaf's box `b` holds ψ̄ within
/// `grow = CUT_SIGMAS·λ/(2πσ_k)`, σ_k = l/2, of `−ξ3·b` on both axes,
/// `grow` scaled by `scale` (1 for the bound itself).
fn kernels_kept(
    hf: &Heightfield,
    boxes: &[Vec<[f32; 4]>],
    model: Model,
    q: &Query,
    coherence: f64,
    scale: f64,
) -> u64 {
    let l = hf.texel();
    let psi = [q.incident.x + q.outgoing.x, q.incident.y + q.outgoing.y];
    let xi3 = model.xi3(q.incident.z, q.outgoing.z);
    let grow = scale * CUT_SIGMAS * q.wavelength / (2.0 * std::f64::consts::PI * 0.5 * l);
    let passes = |b: &[f32; 4]| {
        let axis =
            |p: f64, lo: f32, hi: f32| -xi3 * hi as f64 - grow <= p && p <= -xi3 * lo as f64 + grow;
        axis(psi[0], b[0], b[1]) && axis(psi[1], b[2], b[3])
    };
    let r = CUT_SIGMAS * coherence;
    let span = |x: f64| ((x - r) / l - 0.5).ceil() as isize..=((x + r) / l - 0.5).floor() as isize;
    let (w, h) = (hf.width() as isize, hf.height() as isize);
    let mut n = 0;
    for row in span(q.center[1]) {
        let dy = (row as f64 + 0.5) * l - q.center[1];
        for col in span(q.center[0]) {
            let dx = (col as f64 + 0.5) * l - q.center[0];
            let leaf =
                &boxes[row.rem_euclid(h) as usize / BLOCK][col.rem_euclid(w) as usize / BLOCK];
            if dx * dx + dy * dy <= r * r && passes(leaf) {
                n += 1;
            }
        }
    }
    n
}

/// The pruned point query, pixel by pixel over R-OHS and Kirchhoff lobes of
/// a steep surface (rms slope 0.18), at x_c inside the tile and where the
/// disc wraps, against brute force and against the pruning bound itself.
/// The lobes cover the whole hemisphere, so that a fifth of the pixels or
/// more lie where the pruning drops most of the disc and the kernels left
/// are those of the steepest leaves.
///
/// - Each pixel's field `√f_r` is within 1% of the lobe's peak field of
///   brute force's, and the lobe within 2e-3 relative L2.
/// - Each pixel keeps the kernels of the leaves whose slope box passes the
///   bound, counted here from the surface by [`kernels_kept`], up to 3 at
///   the disc's rim (the pruned evaluator tests the disc in f32).
/// - The same count with the bound's `grow` loosened or tightened by 3%
///   differs from the pruned evaluator's in many pixels: the comparison
///   sees such a change. Tried on the library: `grow` × 1.03 or × 0.97 in
///   `wave/query.rs`, and the leaf boxes of `wave/hierarchy.rs` shrunk by
///   3%, each fail this test.
#[test]
fn pruned_point_queries_keep_the_bound_and_match_brute_force() {
    let hf = Isotropic {
        rms_height: 0.5,
        correlation: 4.0,
    }
    .generate(96, 80, 1.0, 4)
    .unwrap();
    let boxes = leaf_boxes(&hf);
    let coherence = 8.0;
    let grid = LobeGrid::full(26);
    let (pixels, outgoing) = grid.disc_pixels();
    let (mut queries, mut mostly_pruned, mut near_bound) = (0, 0, 0);
    for model in [Model::Rohs, Model::Kirchhoff] {
        let brdf = WaveBrdf::new(
            &hf,
            WaveSettings {
                model,
                coherence,
                ..WaveSettings::default()
            },
        )
        .unwrap();
        for (center, inc) in [([40.3, 37.9], [0.1, 0.2]), ([2.0, 78.5], [-0.5, 0.3])] {
            let incident = dir(inc[0], inc[1]);
            let query = |wo: Direction| Query {
                center,
                incident,
                outgoing: wo,
                wavelength: 0.45,
            };
            let (mut pruned, mut brute) = (Vec::new(), Vec::new());
            for &wo in &outgoing {
                let q = query(wo);
                let (f, n) = brdf.eval_counted(Optics::Wave, &q).unwrap();
                let (g, m) = brdf.eval_counted(Optics::Brute, &q).unwrap();
                let kept = kernels_kept(&hf, &boxes, model, &q, coherence, 1.0);
                assert!(
                    n.abs_diff(kept) <= 3,
                    "{model} x_c {center:?} ω_o ({:.3}, {:.3}): {n} kernels evaluated, the bound keeps {kept}",
                    wo.x,
                    wo.y
                );
                let loose = kernels_kept(&hf, &boxes, model, &q, coherence, 1.03);
                let tight = kernels_kept(&hf, &boxes, model, &q, coherence, 0.97);
                near_bound += usize::from(loose > kept + 3) + usize::from(tight + 3 < kept);
                mostly_pruned += usize::from(2 * n < m);
                queries += 1;
                pruned.push(f);
                brute.push(g);
            }
            let peak = brute.iter().cloned().fold(0.0, f64::max);
            for (k, (f, g)) in pruned.iter().zip(&brute).enumerate() {
                assert!(
                    (f.sqrt() - g.sqrt()).abs() <= 1e-2 * peak.sqrt(),
                    "{model} x_c {center:?} pixel {}: pruned {f:.4e}, brute {g:.4e}, peak {peak:.4e}",
                    pixels[k]
                );
            }
            let e = relative_l2(&pruned, &brute);
            assert!(e <= 2e-3, "{model} x_c {center:?}: relative L2 {e:.2e}");
        }
    }
    assert_eq!(queries, 4 * outgoing.len());
    eprintln!("{mostly_pruned} of {queries} pixels pruned most of their kernels, {near_bound} lie within 3% of the bound");
    assert!(
        mostly_pruned * 5 > queries,
        "only {mostly_pruned} of {queries} pruned most kernels"
    );
    assert!(
        near_bound * 20 > queries,
        "only {near_bound} of {queries} pixels near the bound"
    );
}

/// A tile smaller than the coherence disc: every texel appears several times,
/// at its periodic copies' positions. Brute force walks unwrapped texel
/// indices; the pruned evaluator walks the tree once per copy. They agree only
/// if both place the copies right.
#[test]
fn periodic_copies_are_distinct_kernels() {
    let hf = Isotropic {
        rms_height: 0.2,
        correlation: 3.0,
    }
    .generate(24, 18, 1.0, 3)
    .unwrap();
    let e = compare(
        &hf,
        Model::Rohs,
        [-5.0, 40.0],
        [0.3, 0.0],
        window(40, [-0.3, 0.0], 0.3),
    );
    assert!(e <= 2e-3, "relative L2 {e:.3e} > 2e-3");
}

/// Pruning must actually prune: far from every slope in the surface, the
/// pruned evaluator touches no kernel at all, while brute force touches all.
#[test]
fn pruning_skips_directions_no_kernel_reaches() {
    let hf = Isotropic {
        rms_height: 0.05,
        correlation: 10.0,
    }
    .generate(128, 128, 1.0, 2)
    .unwrap();
    let brdf = WaveBrdf::new(&hf, WaveSettings::default()).unwrap();
    let q = Query {
        center: [64.0, 64.0],
        incident: dir(0.0, 0.0),
        outgoing: dir(0.6, 0.0),
        wavelength: 0.5,
    };
    let (_, pruned) = brdf.eval_counted(Optics::Wave, &q).unwrap();
    let (_, brute) = brdf.eval_counted(Optics::Brute, &q).unwrap();
    assert_eq!(pruned, 0, "pruned evaluator evaluated {pruned} kernels");
    assert!(brute > 2000, "brute force evaluated only {brute} kernels");
}
