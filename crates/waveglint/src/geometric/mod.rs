//! Geometric optics, the paper's comparison (Fig. 1 left, Fig. 10; docs/physics.md,
//! "Geometric optics"): the BRDF of one footprint from the patch-NDF of its normals,
//! Yan et al. 2016, "Position-normal distributions for efficient rendering of
//! specular microstructure".
//!
//! `f(ω_i, ω_o) = D(ω_h) F G / (4 c_i c_o)` with F = G = 1,
//! `ω_h = (ω_i + ω_o)/|ω_i + ω_o|` and `D(ω_h) = D_P(ω_h.xy)`, where D_P is the
//! density of the projected normals s = n.xy inside the footprint,
//! `∫ D_P(s) ds = ∫ D cos θ_h dω_h = 1` (ds = cos θ_h dω_h).
//!
//! - [`GeometricBrdf`]: D_P from Gaussian position-normal elements fitted per
//!   texel, in closed form per element (derivation below):
//!   `D_P(s) = Σ_k A_k N(s; ŝ_k, Σ_k) / Σ_k A_k`, pruned by a quadtree of normal
//!   boxes ([`NormalHierarchy`]), or over every element of the footprint
//!   ([`GeometricBrdf::ndf_brute`]).
//! - [`binned_ndf`]: the slow reference, a histogram of sampled normals.
//!
//! # The element
//! Texel k, centred at m_k, carries the projected normal field of the surface
//! linearised about its centre,
//!
//! `s(u) ≈ s_k + J_k (u − m_k)`,  `s = n.xy`,  `n = (−H'x, −H'y, 1)/q`,  `q = √(1 + |H'|²)`,
//!
//! with s_k from the central-difference slope g = H'_k
//! ([`Heightfield::slope`](crate::Heightfield::slope)) and
//! J_k = ∂s/∂u = (∂s/∂g)(∂g/∂u), where `∂s/∂g = −(I − g gᵀ/q²)/q` and
//! ∂g/∂u is the Hessian of H by periodic second differences
//! (`Hxx = (H[c+1] − 2H[c] + H[c−1])/l²`, the same for y, and
//! `Hxy = (H[r+1][c+1] − H[r+1][c−1] − H[r−1][c+1] + H[r−1][c−1])/4l²`).
//! It is the 4-D Gaussian
//!
//! `G_k(u, s) = G(u; m_k, σ_h²) · N(s; s_k + J_k (u − m_k), σ_r²)`
//!
//! of positional standard deviation σ_h and normal standard deviation σ_r
//! (the intrinsic roughness). N is a normalised 2-D Gaussian density, so
//! every element has unit mass in s at every u.
//!
//! **σ_h = l/2**, as the Gabor kernels of the wave evaluator: the positional
//! Gaussians of the lattice then sum to a constant over the plane (a partition
//! of unity up to the ripple `2·exp(−2π²σ_h²/l²) = 1.4%` per axis, by Poisson
//! summation), so each point u of the surface is counted once, with the normal
//! of the element(s) around it. Against binning of the bicubic surface it is
//! also the best choice measured: 0.7% relative L2 between the two NDFs on a
//! surface of ℓ = 10 texels, against 1.3% at σ_h = 0.4 l and 1.4% at 0.6 l
//! (a narrower element ripples more, a wider one extrapolates its linear
//! normal field further).
//!
//! # The integral against the footprint
//! With the footprint `G_fp(u) = exp(−|u − x_c|²/2σ_c²)` and
//! `G(u; m_k, σ_h²) ∝ exp(−|u − m_k|²/2σ_h²)`, complete the square:
//!
//! `G_fp(u) G(u; m_k) ∝ A_k · exp(−|u − μ_k|²/2τ²)`, with
//! `A_k = exp(−|m_k − x_c|²/2(σ_c² + σ_h²))`,
//! `τ² = σ_c²σ_h²/(σ_c² + σ_h²)`,
//! `μ_k = (σ_h² x_c + σ_c² m_k)/(σ_c² + σ_h²)`, i.e. `μ_k − m_k = −β d_k`,
//! `d_k = m_k − x_c`, `β = σ_h²/(σ_c² + σ_h²)`.
//!
//! Under that Gaussian u ~ N(μ_k, τ² I), the linearised normal
//! `s_k + J_k(u − m_k)` is Gaussian with mean `ŝ_k = s_k − β J_k d_k` and
//! covariance `τ² J_k J_kᵀ`; convolving with `N(·; σ_r²)` adds `σ_r² I`. So
//!
//! `∫ G_fp(u) G_k(u, s) du = c · A_k · N(s; ŝ_k, Σ_k)`,  `Σ_k = σ_r² I + τ² J_k J_kᵀ`,
//!
//! and `∫ G_fp(u) G(u; m_k) du = c · A_k` with the same constant c = 2πτ²
//! (times the normalisation of G), which cancels in the patch-NDF
//!
//! `D_P(s) = Σ_k A_k N(s; ŝ_k, Σ_k) / Σ_k A_k`.
//!
//! Both sums run over the same elements, `|d_k| ≤ R = cut·√(σ_c² + σ_h²)`
//! ([`GeometricSettings::cut_sigmas`] standard deviations of A_k, 3 by
//! default), so D_P integrates to 1 over the s-plane exactly (each N does)
//! whatever the cut; the denominator factors into `a(dx) a(dy)` and takes
//! O(R/l) work. Periodic copies of the tile are distinct elements at their
//! own positions.
//! `det Σ_k = σ_r⁴ + σ_r²τ²‖J_k‖²_F + τ⁴ (det J_k)²` (the product of the
//! eigenvalues σ_r² + τ²μ_i of Σ_k), which is exact with no cancellation.
//!
//! # Pruning
//! See [`NormalHierarchy`]: a node is skipped when its texel centres all miss
//! the disc `|m_k − x_c| ≤ R` in every periodic copy of the tile, or when s
//! lies outside its box of reachable normals. Inside a leaf the boxes keep,
//! each element is tested in f32 (8 lanes) against its own Mahalanobis
//! distance from s, and skipped beyond 6 standard deviations (`ndf.rs`):
//! with narrow elements most of a kept leaf adds nothing, and the test is far
//! cheaper than a term. The terms kept are evaluated in f64 in vectorised
//! batches (`terms.rs`).

mod binned_lobe;
mod binning;
mod element;
mod hierarchy;
mod ndf;
mod settings;
mod terms;

pub use binned_lobe::binned_lobe;
pub use binning::binned_ndf;
pub use element::{Element, MIN_ROUGHNESS, NORMAL_CUT_SIGMAS, POSITION_SIGMA_PER_TEXEL};
pub use hierarchy::{NormalHierarchy, LEAF};
pub use settings::{GeometricSettings, DEFAULT_CUT_SIGMAS};

use rayon::prelude::*;

use crate::disc::check_across;
use crate::error::Result;
use crate::heightfield::{Heightfield, HeightfieldRef};
use crate::lobe::{Lobe, LobeGrid};
use crate::optics::Direction;
use element::FootprintConstants;

/// A heightfield prepared for geometric-optics queries: the surface, the
/// normal-box hierarchy of its elements and the settings (σ_c, σ_r).
pub struct GeometricBrdf<'a> {
    hf: HeightfieldRef<'a>,
    tree: NormalHierarchy,
    settings: GeometricSettings,
    k: FootprintConstants,
}

impl<'a> GeometricBrdf<'a> {
    /// Fits the elements' hierarchy of `hf` for queries with `settings`.
    pub fn new(hf: impl Into<HeightfieldRef<'a>>, settings: GeometricSettings) -> Result<Self> {
        settings.validate()?;
        let hf = hf.into();
        let k = FootprintConstants::new(
            settings.footprint,
            settings.roughness,
            settings.cut_sigmas,
            hf.texel(),
        );
        // The disc of elements a query sums, bounded as the wave BRDF's is.
        let across = 2.0 * k.radius / hf.texel();
        check_across(
            across,
            ["the footprint σ", "elements", "its disc"],
            settings.footprint,
            hf.texel(),
        )?;
        Ok(Self {
            tree: NormalHierarchy::build(&hf, &k),
            hf,
            settings,
            k,
        })
    }

    /// The heightfield.
    #[must_use]
    pub fn heightfield(&self) -> &Heightfield {
        &self.hf
    }
    /// The settings.
    #[must_use]
    pub fn settings(&self) -> &GeometricSettings {
        &self.settings
    }
    /// The pruning hierarchy.
    #[must_use]
    pub fn hierarchy(&self) -> &NormalHierarchy {
        &self.tree
    }
    /// R, the radius of the disc of elements around x_c, `cut·√(σ_c² + σ_h²)` µm.
    #[must_use]
    pub fn radius(&self) -> f64 {
        self.k.radius
    }

    /// x_c moved into the base tile (D_P is periodic in x_c), or None when not finite.
    fn reduce(&self, center: [f64; 2]) -> Option<[f64; 2]> {
        let [ex, ey] = self.hf.extent();
        (center[0].is_finite() && center[1].is_finite())
            .then(|| [center[0].rem_euclid(ex), center[1].rem_euclid(ey)])
    }

    /// D_P(s) at footprint centre x_c (µm), pruned, with the number of elements
    /// evaluated. NaN (and 0 elements) when x_c or s is not finite.
    #[must_use]
    pub fn ndf_counted(&self, center: [f64; 2], s: [f64; 2]) -> (f64, u64) {
        match self.reduce(center) {
            Some(c) if s[0].is_finite() && s[1].is_finite() => {
                let den = ndf::weight_sum(&self.hf, &self.k, c);
                let (num, count) = ndf::pruned(&self.hf, &self.tree, &self.k, c, s);
                (num / den, count)
            }
            _ => (f64::NAN, 0),
        }
    }

    /// D_P(s) at footprint centre x_c, pruned: `Σ_k A_k N(s; ŝ_k, Σ_k) / Σ_k A_k`.
    #[must_use]
    pub fn ndf(&self, center: [f64; 2], s: [f64; 2]) -> f64 {
        self.ndf_counted(center, s).0
    }

    /// D_P(s) over every element in the disc, with their number: the oracle
    /// of the pruning. NaN when x_c or s is not finite.
    #[must_use]
    pub fn ndf_brute_counted(&self, center: [f64; 2], s: [f64; 2]) -> (f64, u64) {
        match self.reduce(center) {
            Some(c) if s[0].is_finite() && s[1].is_finite() => {
                let (num, den, count) = ndf::brute(&self.hf, &self.k, c, s);
                (num / den, count)
            }
            _ => (f64::NAN, 0),
        }
    }

    /// D_P(s) over every element in the disc.
    #[must_use]
    pub fn ndf_brute(&self, center: [f64; 2], s: [f64; 2]) -> f64 {
        self.ndf_brute_counted(center, s).0
    }

    /// `f = D_P(ω_h.xy) / (4 c_i c_o)` in 1/sr with the number of elements
    /// evaluated; 0 when a direction lies below the horizon, NaN when not finite.
    #[must_use]
    pub fn eval_counted(&self, center: [f64; 2], wi: Direction, wo: Direction) -> (f64, u64) {
        let Some(c) = self.reduce(center) else {
            return (f64::NAN, 0);
        };
        let den = ndf::weight_sum(&self.hf, &self.k, c);
        self.eval_with(c, den, wi, wo)
    }

    /// `f = D_P(ω_h.xy) / (4 c_i c_o)` in 1/sr.
    #[must_use]
    pub fn eval(&self, center: [f64; 2], wi: Direction, wo: Direction) -> f64 {
        self.eval_counted(center, wi, wo).0
    }

    /// f for many outgoing directions sharing x_c and ω_i, in parallel; the
    /// footprint's normalisation `Σ_k A_k` is computed once.
    #[must_use]
    pub fn eval_many(&self, center: [f64; 2], wi: Direction, outgoing: &[Direction]) -> Vec<f64> {
        self.eval_many_counted(center, wi, outgoing)
            .into_iter()
            .map(|(f, _)| f)
            .collect()
    }

    /// [`GeometricBrdf::eval_many`] with the number of elements each query
    /// evaluated (paper Fig. 9's heat map).
    #[must_use]
    pub fn eval_many_counted(
        &self,
        center: [f64; 2],
        wi: Direction,
        outgoing: &[Direction],
    ) -> Vec<(f64, u64)> {
        let Some(c) = self.reduce(center) else {
            return vec![(f64::NAN, 0); outgoing.len()];
        };
        let den = ndf::weight_sum(&self.hf, &self.k, c);
        outgoing
            .par_iter()
            .map(|&wo| self.eval_with(c, den, wi, wo))
            .collect()
    }

    /// f over a lobe window (values f in 1/sr, 0 outside the unit disc, as
    /// [`Lobe::compute`]) and the number of elements each pixel evaluated.
    pub fn lobe_counted(
        &self,
        center: [f64; 2],
        incident: Direction,
        grid: LobeGrid,
    ) -> Result<(Lobe, Vec<u64>)> {
        grid.validate()?;
        let n = grid.resolution;
        let (pixels, dirs) = grid.disc_pixels();
        let mut values = vec![0.0; n * n];
        let mut counts = vec![0; n * n];
        for (&p, (v, c)) in pixels
            .iter()
            .zip(self.eval_many_counted(center, incident, &dirs))
        {
            values[p] = v;
            counts[p] = c;
        }
        Ok((Lobe::independent_of_wavelength(grid, values), counts))
    }

    /// f over a lobe window, as [`Lobe::compute`] does for the wave evaluators.
    pub fn lobe(&self, center: [f64; 2], incident: Direction, grid: LobeGrid) -> Result<Lobe> {
        Ok(self.lobe_counted(center, incident, grid)?.0)
    }

    /// f for x_c already in the base tile and its normalisation `den`.
    fn eval_with(&self, c: [f64; 2], den: f64, wi: Direction, wo: Direction) -> (f64, u64) {
        let psi = [wi.x + wo.x, wi.y + wo.y, wi.z + wo.z];
        let len = (psi[0] * psi[0] + psi[1] * psi[1] + psi[2] * psi[2]).sqrt();
        let cos = wi.z * wo.z;
        if !(len.is_finite() && cos.is_finite()) {
            return (f64::NAN, 0);
        }
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return (0.0, 0);
        }
        let s = [psi[0] / len, psi[1] / len];
        let (num, count) = ndf::pruned(&self.hf, &self.tree, &self.k, c, s);
        (num / den / (4.0 * cos), count)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn rejects_bad_settings() {
        let hf = Heightfield::flat(8, 8, 1.0).unwrap();
        for (footprint, roughness) in [
            (0.0, 0.01),
            (-1.0, 0.01),
            (f64::NAN, 0.01),
            (f64::INFINITY, 0.01),
            (10.0, -0.1),
            (10.0, f64::NAN),
        ] {
            let s = GeometricSettings {
                footprint,
                roughness,
                ..GeometricSettings::default()
            };
            assert!(
                matches!(GeometricBrdf::new(&hf, s), Err(crate::Error::Invalid(_))),
                "{s:?} accepted"
            );
        }
        for cut_sigmas in [1.0, 11.0, f64::NAN] {
            let s = GeometricSettings {
                cut_sigmas,
                ..GeometricSettings::default()
            };
            assert!(GeometricBrdf::new(&hf, s).is_err(), "{s:?} accepted");
        }
        // A footprint out of proportion to the texel (1e300 µm panicked on
        // a capacity overflow; 1e4 µm took minutes a query).
        for footprint in [1e4, 1e300] {
            let s = GeometricSettings {
                footprint,
                ..GeometricSettings::default()
            };
            let err = GeometricBrdf::new(&hf, s).err().map(|e| e.to_string());
            assert!(err.is_some_and(|e| e.contains("at most 4096")), "{s:?}");
        }
        let ok = GeometricSettings {
            footprint: 1e-3,
            roughness: 0.0,
            cut_sigmas: 1.5,
        };
        // The tiniest footprint still holds an element, wherever it lies.
        let b = GeometricBrdf::new(&hf, ok).unwrap();
        for c in [[0.0, 0.0], [0.5, 0.5], [1.0, 1.0], [3.99, 7.01]] {
            let (d, n) = b.ndf_brute_counted(c, [0.0, 0.0]);
            assert!(
                n >= 1 && d.is_finite() && d > 0.0,
                "centre {c:?}: {n} elements, D {d}"
            );
        }
    }

    /// Non-finite inputs give NaN, not a panic or an endless loop.
    #[test]
    fn non_finite_queries_are_nan() {
        let hf = Heightfield::flat(8, 8, 1.0).unwrap();
        let b = GeometricBrdf::new(&hf, GeometricSettings::default()).unwrap();
        assert!(b.ndf([f64::NAN, 0.0], [0.0, 0.0]).is_nan());
        assert!(b.ndf([0.0, 0.0], [f64::INFINITY, 0.0]).is_nan());
        assert!(b.ndf_brute([f64::INFINITY, 0.0], [0.0, 0.0]).is_nan());
        let d = Direction::from_xy(0.0, 0.0).unwrap();
        assert!(b.eval([1e300, f64::NAN], d, d).is_nan());
        // A huge but finite centre is reduced into the tile.
        let far = b.ndf([1e12 + 3.0, -7e11], [0.0, 0.0]);
        assert!(
            (far * 2.0 * PI * 0.005f64.powi(2) - 1.0).abs() < 1e-9,
            "{far}"
        );
    }

    /// D_P is periodic in x_c, and pruned equals brute where the disc covers
    /// several copies of a small tile (each copy is a distinct element).
    #[test]
    fn periodic_copies_and_pruning_agree() {
        let hf = Heightfield::from_fn(12, 9, 1.0, |x, y| {
            0.3 * (2.0 * PI * x / 12.0).sin() + 0.2 * (2.0 * PI * y / 9.0).cos()
        })
        .unwrap();
        let settings = GeometricSettings {
            footprint: 7.0,
            roughness: 0.01,
            ..GeometricSettings::default()
        };
        let b = GeometricBrdf::new(&hf, settings).unwrap();
        let mut worst: f64 = 0.0;
        for s in [[0.0, 0.0], [0.1, -0.05], [-0.12, 0.07], [0.02, 0.09]] {
            let (d, n) = b.ndf_counted([1.3, 8.9], s);
            let (e, m) = b.ndf_brute_counted([1.3, 8.9], s);
            let shifted = b.ndf([1.3 + 12.0, 8.9 - 18.0], s);
            assert!(
                m > 3 * 12 * 9,
                "the disc should cover several tiles: {m} elements"
            );
            assert!(n <= m);
            let rel = (d - e).abs() / e.max(1e-300);
            worst = worst.max(rel);
            assert!(rel < 1e-6, "s = {s:?}: pruned {d} ({n}) vs brute {e} ({m})");
            assert!((shifted - d).abs() <= 1e-9 * d, "{shifted} vs {d}");
        }
        eprintln!("periodic copies: pruned vs brute, worst relative difference {worst:.2e}");
    }
}
