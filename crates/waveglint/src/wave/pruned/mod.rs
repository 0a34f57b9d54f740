//! The `wave` evaluator: Gabor kernels with hierarchical pruning (paper §5),
//! for one wavelength or several sharing one traversal (docs/architecture.md,
//! "The query's path"). Oracle: `wave/brute.rs`, every kernel of the disc in
//! f64 (`tests/pruning.rs`, `tests/fast_path.rs`).
//!
//! - `traversal.rs`: the leaf blocks that survive the pruning;
//! - `leaf.rs`: untabled leaves, each term from its texel's height and slope;
//! - `curved.rs`: the terms of curvature kernels in those leaves;
//! - `progression.rs`: the recurrences of wavenumbers in progression;
//! - `tables.rs`, `axes.rs`: the tabled path's per-texel phase tables and
//!   per-query row and column factors;
//! - `block_row.rs`, `block_row_avx512.rs`: the tabled kernel of one
//!   wavelength, portable and in AVX-512 intrinsics;
//! - `spectral_row.rs`, `spectral_row_avx512.rs`: the tabled kernel of
//!   wavenumbers in progression (a renderer's spectral queries);
//! - `constants.rs`: the query's constants in f32.
//!
//! Each periodic copy of the heightfield that meets the disc is traversed
//! with x_c moved into the base tile. Leaves are evaluated in f32 with
//! positions relative to x_c (phases stay exact only that way).

mod axes;
mod block_row;
#[cfg(target_arch = "x86_64")]
mod block_row_avx512;
mod constants;
mod curved;
mod leaf;
mod progression;
mod spectral_row;
#[cfg(target_arch = "x86_64")]
mod spectral_row_avx512;
mod tables;
mod traversal;

pub(crate) use tables::PhaseTables;

use std::cell::RefCell;

use axes::{Axes, Wave};
use block_row::disc_tabled;
use constants::LeafConstants;
use leaf::{leaf, leaf_pairs, prefetch_rows};
use traversal::leaves_meeting;

use super::hierarchy::{Hierarchy, BLOCK};
use super::query::TermConstants;
use super::slope_box::box_excess;
use crate::disc::periodic_copies;
use crate::heightfield::Heightfield;
use crate::simd::{self, Avx512, Kernel, Level, Simd};

/// The most lanes a leaf loop uses: two rows of a leaf block, one AVX-512
/// register of f32.
const MAX_LANES: usize = 2 * BLOCK;

/// One wavelength's lane accumulators, real and imaginary parts; lane i
/// holds column `i % BLOCK` of the leaf (a loop of W lanes uses the first W).
type Lanes = [[f32; MAX_LANES]; 2];

/// `f_r ≈ ξ1 |Σ_k T_k|²` for each wavelength of `t` (one [`TermConstants`]
/// per wavelength, same directions and model), over the kernels that
/// survive pruning, written to `out`. Returns the number of kernels evaluated
/// for the longest wavelength.
///
/// A node is skipped when its texel centres all miss the disc of radius
/// `CUT_SIGMAS·σ_c` around x_c, or when ψ̄ lies outside `−ξ3·(slope box)`
/// grown by its `grow` (`slope_box.rs`). The traversal uses the longest
/// wavelength, whose window is the widest; each leaf then adds its terms only
/// to the wavelengths whose own window it meets, so the result for every
/// wavelength is exactly that of a query for it alone (a leaf's box lies
/// inside its ancestors', so passing the leaf test implies passing theirs).
/// `tables` serve the queries they were built for ([`PhaseTables::serve`]).
pub(crate) fn eval(
    hf: &Heightfield,
    tree: &Hierarchy,
    center: [f64; 2],
    t: &[TermConstants],
    out: &mut [f64],
    tables: Option<&PhaseTables>,
) -> u64 {
    SCRATCH.with_borrow_mut(|s| {
        let query = Pruned {
            s,
            hf,
            tree,
            center,
            t,
            out,
            tables,
        };
        simd::dispatch(widest_worth_running(t, tables), query)
    })
}

/// The widest SIMD level worth running for a query: AVX-512's two rows of
/// a leaf a vector pay for tabled queries and for several wavelengths, but
/// one untabled wavelength measured faster with AVX2's one row (BENCHMARKS.md,
/// "AVX-512 lanes, huge pages, prefetch, per-column accumulation").
fn widest_worth_running(t: &[TermConstants], tables: Option<&PhaseTables>) -> Simd {
    if tables.is_none() && t.len() == 1 {
        Simd::Avx2
    } else {
        Simd::Avx512
    }
}

/// One query, as [`eval`] hands it to the SIMD dispatch.
struct Pruned<'a> {
    s: &'a mut Scratch,
    hf: &'a Heightfield,
    tree: &'a Hierarchy,
    center: [f64; 2],
    t: &'a [TermConstants],
    out: &'a mut [f64],
    tables: Option<&'a PhaseTables>,
}

impl Kernel for Pruned<'_> {
    type Output = u64;

    /// Leaf loops two rows of a leaf a vector (16 lanes) with AVX-512, one
    /// row (8) otherwise.
    #[inline(always)]
    fn run(self, level: Level) -> u64 {
        match level {
            Level::Avx512(token) => eval_impl::<MAX_LANES>(self, Some(token)),
            Level::Avx2 | Level::Baseline => eval_impl::<BLOCK>(self, None),
        }
    }
}

/// Per-thread buffers of [`eval`], kept between queries: a renderer makes
/// millions, and their allocations showed in the profile.
#[derive(Default)]
struct Scratch {
    axes: Axes,
    consts: LeafConstants,
    /// Per wavelength, f64 sums of the terms by leaf column (real, imaginary).
    acc: Vec<[[f64; BLOCK]; 2]>,
    lanes: Vec<Lanes>,
    active: Vec<usize>,
    leaves: Vec<traversal::Leaf>,
    /// Per wavelength, one periodic copy's tabled sums (real, imaginary).
    sums: Vec<[f64; 2]>,
}

thread_local! {
    static SCRATCH: RefCell<Scratch> = RefCell::default();
}

/// [`eval`] with leaf loops `W` lanes wide (`BLOCK` or `2·BLOCK`: one or
/// two rows of a leaf block a vector), the tabled block rows in AVX-512
/// intrinsics where `avx512` is given and `W = 2·BLOCK`.
#[inline(always)]
fn eval_impl<const W: usize>(q: Pruned, avx512: Option<Avx512>) -> u64 {
    let Pruned {
        s,
        hf,
        tree,
        center,
        t,
        out,
        tables,
    } = q;
    debug_assert_eq!(t.len(), out.len());
    let Scratch {
        axes,
        consts,
        acc,
        lanes,
        active,
        leaves,
        sums,
    } = s;
    let tabled = tables.filter(|tb| tb.serve(t));
    let t0 = &t[0];
    let r = t0.radius;
    // The longest wavelength's window is the widest, with curvature too
    // (`TermConstants::grow_with`: grow·τ does not depend on λ).
    let widest = t
        .iter()
        .max_by(|a, b| a.grow.total_cmp(&b.grow))
        .unwrap_or(t0);
    consts.set(t);
    debug_assert!(t.iter().all(|tj| tj.psi == t0.psi && tj.xi3 == t0.xi3));
    acc.clear();
    acc.resize(t.len(), [[0.0; BLOCK]; 2]);
    lanes.resize(t.len(), [[0.0; MAX_LANES]; 2]);
    let mut count = 0;
    for (_, local) in periodic_copies(hf.extent(), center, r) {
        if let Some(tb) = tabled {
            // One wavelength's row and column factors, or a progression's at
            // k_0 and at Δ (the position weight with the first).
            let position = t0.inv_two_sigma_c2;
            let (k, sets) = match &consts.progression {
                None => (t0.inv_lambda, 1),
                Some(p) => (p.k0, 2),
            };
            let step = consts.progression.as_ref().map_or(0.0, |p| p.step64);
            let waves = [
                Wave { k, k_pos: position },
                Wave {
                    k: step,
                    k_pos: 0.0,
                },
            ];
            axes.build(hf, (local, r), t0.psi, &waves[..sets]);
            sums.clear();
            sums.resize(t.len(), [0.0; 2]);
            count += disc_tabled::<W>(tb, (hf, tree), (local, axes), (t, consts), avx512, sums);
            for (a, s) in acc.iter_mut().zip(sums.iter()) {
                a[0][0] += s[0];
                a[1][0] += s[1];
            }
            continue;
        }
        leaves_meeting(hf, tree, local, widest, leaves);
        for (k, &(range, b, rho)) in leaves.iter().enumerate() {
            // The wavelengths share ψ̄ and ξ3, so one distance serves all.
            let excess = box_excess(t0, b);
            active.clear();
            active.extend((0..t.len()).filter(|&j| excess <= t[j].grow_with(rho)));
            for &j in active.iter() {
                lanes[j] = [[0.0; MAX_LANES]; 2];
            }
            if let Some(&(next, _, _)) = leaves.get(k + 1) {
                prefetch_rows(hf, next);
            }
            let active_steps = consts
                .progression
                .as_ref()
                .map_or(0, |p| p.active_steps(|j| excess <= t[j].grow));
            let which = (active.as_slice(), active_steps);
            // Curvature kernels take rows in pairs at every level: a second
            // row's independent work hides their terms' long chains (1.6× on
            // spectral curvature renders under AVX-512, 1.16× on point
            // queries under AVX2; BENCHMARKS.md). The recurrences take pairs
            // where the level gives sixteen lanes; other wavelength sets keep
            // one row a vector.
            count += if !consts.tau.is_empty() {
                leaf_pairs::<true>(hf, range, local, r, consts, which, lanes)
            } else if W == MAX_LANES && consts.progression.is_some() {
                leaf_pairs::<false>(hf, range, local, r, consts, which, lanes)
            } else {
                leaf(hf, range, local, r, consts, which, lanes)
            };
            // Column by column into f64: no horizontal sum per leaf.
            for &j in active.iter() {
                for (a, l) in acc[j].iter_mut().zip(&lanes[j]) {
                    let folded: [f32; BLOCK] = std::array::from_fn(|i| l[i] + l[BLOCK + i]);
                    for i in 0..BLOCK {
                        a[i] += folded[i] as f64;
                    }
                }
            }
        }
    }
    for ((o, a), tj) in out.iter_mut().zip(acc.iter()).zip(t) {
        let [re, im] = a.map(|column| column.iter().sum::<f64>());
        *o = tj.xi1 * tj.norm2 * (re * re + im * im);
    }
    count
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::heightfield::Isotropic;
    use crate::optics::{Direction, Model};
    use crate::wave::{GaborKernel, Query, WaveSettings};

    /// [`eval_impl`] through the SIMD dispatch with 16 lanes, the AVX-512
    /// intrinsics where this CPU has them.
    struct Wide<'a>(Pruned<'a>);

    impl Kernel for Wide<'_> {
        type Output = u64;
        #[inline(always)]
        fn run(self, level: Level) -> u64 {
            let token = match level {
                Level::Avx512(token) => Some(token),
                _ => None,
            };
            eval_impl::<MAX_LANES>(self.0, token)
        }
    }

    /// The one-row (8 lanes) and two-row (16 lanes, portable and AVX-512)
    /// leaf loops give the same sums to float rounding: one wavelength with
    /// and without tables, wavenumbers in progression (the recurrences)
    /// with and without tables (curvature kernels take rows in pairs at
    /// every width; `tests/curvature.rs` checks them against brute force),
    /// on a surface whose odd size leaves partial blocks at the edges, with
    /// discs that wrap, and with the same kernel counts, also where the
    /// slope-box test prunes part of the disc (the AVX-512 block row has its
    /// own test).
    #[test]
    fn lane_widths_agree() {
        let hf = Isotropic {
            rms_height: 0.3,
            correlation: 6.0,
        }
        .generate(84, 76, 1.0, 3)
        .unwrap();
        let tree = Hierarchy::build_for(&hf, GaborKernel::Linear);
        let settings = WaveSettings {
            model: Model::Rohs,
            coherence: 6.0,
            kernel: GaborKernel::Linear,
            ..WaveSettings::default()
        };
        let (k_lo, k_hi) = (1.0 / 0.8, 1.0 / 0.4);
        let progression: Vec<f64> = (0..8)
            .map(|j| 1.0 / (k_lo + (k_hi - k_lo) * (j as f64 + 0.5) / 8.0))
            .collect();
        let single = [0.5];
        let tabled = PhaseTables::build(&hf, 2.0, &single).unwrap();
        let tabled8 = PhaseTables::build(&hf, 2.0, &progression).unwrap();
        let cases: [(&[f64], Option<&PhaseTables>); 4] = [
            (&single, None),
            (&single, Some(&tabled)),
            (&progression, None),
            (&progression, Some(&tabled8)),
        ];
        let mut compared = 0;
        for (k, &(wavelengths, tables)) in cases.iter().enumerate() {
            for (m, center) in [[3.0, 70.0], [40.2, 37.9], [83.0, 1.0]]
                .into_iter()
                .enumerate()
            {
                // Near the mirror direction, then 0.6 from it towards each
                // side of the slope boxes, where their test prunes some of
                // the disc's leaves and keeps others.
                let (ix, iy) = (0.1 * m as f64 - 0.1, 0.2);
                let near = [0.05 * k as f64, -0.03];
                for [fx, fy] in [near, [0.6, 0.0], [-0.6, 0.0], [0.0, 0.6], [0.0, -0.6]] {
                    let (ox, oy) = (fx - ix, fy - iy);
                    let q = |wavelength| Query {
                        center,
                        incident: Direction::from_xy(ix, iy).unwrap(),
                        outgoing: Direction::from_xy(ox, oy).unwrap(),
                        wavelength,
                    };
                    let t: Vec<TermConstants> = wavelengths
                        .iter()
                        .map(|&l| TermConstants::new(&q(l), &settings, hf.texel()))
                        .collect();
                    let mut f = [vec![0.0; t.len()], vec![0.0; t.len()], vec![0.0; t.len()]];
                    let [narrow, wide, dispatched] = &mut f;
                    let mut s = Scratch::default();
                    macro_rules! query {
                        ($out:expr) => {
                            Pruned {
                                s: &mut s,
                                hf: &hf,
                                tree: &tree,
                                center,
                                t: &t,
                                out: $out,
                                tables,
                            }
                        };
                    }
                    let n8 = eval_impl::<BLOCK>(query!(narrow), None);
                    let n16 = eval_impl::<MAX_LANES>(query!(wide), None);
                    let n_simd = simd::dispatch(Simd::Avx512, Wide(query!(dispatched)));
                    assert_eq!([n8, n8], [n16, n_simd]);
                    assert!(n8 > 100, "case {k}: {n8} kernels");
                    let scale = f[0].iter().cloned().fold(0.0, f64::max);
                    for other in &f[1..] {
                        for (a, b) in f[0].iter().zip(other) {
                            assert!(
                                (a - b).abs() <= 1e-4 * scale,
                                "case {k}, centre {center:?}: {a} vs {b}"
                            );
                            compared += 1;
                        }
                    }
                }
            }
        }
        assert_eq!(compared, 2 * 5 * 3 * (1 + 1 + 8 + 8));
    }
}
