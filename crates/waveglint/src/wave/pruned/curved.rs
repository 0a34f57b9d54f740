//! The curvature kernels' terms in f32 lanes (docs/physics.md, "Curvature
//! kernels"), for the untabled leaves (`leaf.rs`). Oracle: the complex
//! Gaussian in f64 (`wave/gabor.rs`, `curvature_factor`), through brute
//! force (`tests/curvature.rs`).
//!
//! With `N = I + iτH''`, `D = det N = 1 − τ² det H'' + iτ tr H''` and
//! `e = ψ̄ + ξ3H'`, a term is
//! `ξ2 w · exp(−κ Re Q) · conj(√D)/|D| · e^{i2π(p/λ − κ Im Q/2π)}`,
//! `Q = eᵀ adj(N) e / D = (|e|² + iτ q)/D`, `q = H''yy ex² − 2H''xy ex ey + H''xx ey²`:
//! one real exponential and one sine/cosine pair as a linear kernel's, plus
//! two square roots, two divisions and a few multiply-adds. The leaves take
//! rows in pairs for these terms (`leaf.rs`, `leaf_pairs`).

use super::leaf::TermInputs;
use super::{Lanes, LeafConstants};
use crate::simd::lanes;

/// The wavelength-independent curvature parts of a row's terms, per lane:
/// `q`, `tr H''` and `det H''`.
pub(super) struct CurvedInputs<const W: usize> {
    q: [f32; W],
    tr: [f32; W],
    det: [f32; W],
}

impl<const W: usize> CurvedInputs<W> {
    /// The parts of texels with slopes `sx`, `sy` and Hessians `m`
    /// (`[H''xx, H''yy, H''xy]` lane by lane).
    #[inline(always)]
    pub fn new(c: &LeafConstants, [sx, sy]: [&[f32; W]; 2], m: &[[f32; W]; 3]) -> Self {
        let [px, py, _] = c.psi;
        let mut k = Self {
            q: [0.0; W],
            tr: [0.0; W],
            det: [0.0; W],
        };
        for i in 0..W {
            let ex = px + c.xi3 * sx[i];
            let ey = py + c.xi3 * sy[i];
            let [mxx, myy, mxy] = [m[0][i], m[1][i], m[2][i]];
            k.q[i] = myy * ex * ex - 2.0 * mxy * ex * ey + mxx * ey * ey;
            k.tr[i] = mxx + myy;
            k.det[i] = mxx * myy - mxy * mxy;
        }
        k
    }
}

/// Adds the curvature terms of one row (`t`, `k`) to the lane accumulators
/// of each wavelength in `active`.
#[inline(always)]
pub(super) fn add_terms<const W: usize>(
    c: &LeafConstants,
    active: &[usize],
    t: &TermInputs<W>,
    k: &CurvedInputs<W>,
    lanes: &mut [Lanes],
) {
    const INV_TAU: f32 = 1.0 / std::f32::consts::TAU;
    for &j in active {
        let (inv_lambda, dir_factor, tau) = (c.inv_lambda[j], c.dir_factor[j], c.tau[j]);
        let [re, im] = &mut lanes[j];
        for i in 0..W {
            let e2 = -t.e_dir[i];
            let q = tau * k.q[i];
            let dr = 1.0 - tau * tau * k.det[i];
            let di = tau * k.tr[i];
            let n2 = dr.mul_add(dr, di * di);
            // −κ/|D|² by its own division, so that the exponential and the
            // phase do not wait for the square roots.
            let scale = -dir_factor / n2;
            // 1/√D = conj(√D)/|D|, √D = √h + i Im D/(2√h), h = (|D| + Re D)/2:
            // h ≥ |D|/2 where Re D ≥ 0, and h ≥ 1 where Re D < 0 (then
            // τ² det H'' > 1, and (tr H'')² ≥ 4 det H'' gives |D| ≥ |Re D| + 2),
            // so h never cancels and one branch serves every Hessian.
            let abs_d = n2.sqrt();
            let h = 0.5 * (abs_d + dr);
            let root_h = h.sqrt();
            let inv = 1.0 / (root_h * abs_d);
            let (root_re, root_im) = (h * inv, 0.5 * di * inv);
            let arg = e2.mul_add(dr, q * di).mul_add(scale, t.e_pos[i]);
            let amp = t.weight[i] * lanes::exp(arg);
            let turns = (q.mul_add(dr, -e2 * di) * scale).mul_add(INV_TAU, t.path[i] * inv_lambda);
            let (s, co) = lanes::sin_cos_turns(turns);
            // (1/√D) · e^{iφ}, with 1/√D = root_re − i root_im.
            let pr = root_re.mul_add(co, root_im * s);
            let pi = root_re.mul_add(s, -root_im * co);
            re[i] = amp.mul_add(pr, re[i]);
            im[i] = amp.mul_add(pi, im[i]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wave::gabor::curvature_factor;
    use crate::wave::hierarchy::BLOCK;

    /// The lanes' term against the f64 complex Gaussian (`wave/gabor.rs`)
    /// with the position weight, ξ2 and the path set to 1, 1 and 0: from
    /// nearly flat to Hessians so strong that Re D < 0 (the other branch of
    /// the square root), saddles included.
    #[test]
    fn lanes_match_the_f64_curvature_factor() {
        let mut c = LeafConstants {
            psi: [0.1, -0.05, 1.9],
            xi3: 2.0,
            ..LeafConstants::default()
        };
        let (dir_factor, tau) = (19.7f32, 6.3f32);
        c.inv_lambda.push(2.0);
        c.dir_factor.push(dir_factor);
        c.tau.push(tau);
        let sx: [f32; BLOCK] = std::array::from_fn(|i| 0.02 * i as f32 - 0.07);
        let sy: [f32; BLOCK] = std::array::from_fn(|i| 0.05 - 0.015 * i as f32);
        let mut negative_re_d = 0;
        for scale in [1e-4f32, 0.02, 0.1, 0.4] {
            let m: [[f32; BLOCK]; 3] = [
                std::array::from_fn(|i| scale * (0.8 - 0.2 * i as f32)),
                std::array::from_fn(|i| scale * (0.5 + 0.1 * i as f32)),
                std::array::from_fn(|i| scale * 0.3 * (i as f32 - 3.0)),
            ];
            let mut t = TermInputs::<BLOCK> {
                e_pos: [0.0; BLOCK],
                e_dir: [0.0; BLOCK],
                path: [0.0; BLOCK],
                weight: [1.0; BLOCK],
            };
            let e: [[f64; 2]; BLOCK] = std::array::from_fn(|i| {
                [
                    f64::from(c.psi[0] + c.xi3 * sx[i]),
                    f64::from(c.psi[1] + c.xi3 * sy[i]),
                ]
            });
            for (d, e) in t.e_dir.iter_mut().zip(&e) {
                *d = -(e[0] * e[0] + e[1] * e[1]) as f32;
            }
            negative_re_d += (0..BLOCK)
                .filter(|&i| 1.0 - tau * tau * (m[0][i] * m[1][i] - m[2][i] * m[2][i]) < 0.0)
                .count();
            let k = CurvedInputs::new(&c, [&sx, &sy], &m);
            let mut lanes = vec![[[0f32; 2 * BLOCK]; 2]];
            add_terms(&c, &[0], &t, &k, &mut lanes);
            for i in 0..BLOCK {
                let mi = [m[0][i], m[1][i], m[2][i]].map(f64::from);
                let want = curvature_factor(f64::from(dir_factor), f64::from(tau), e[i], mi);
                let got = num_complex::Complex64::new(lanes[0][0][i].into(), lanes[0][1][i].into());
                assert!(
                    (got - want).norm() <= 2e-5 * want.norm().max(1e-3),
                    "scale {scale}, lane {i}: {got} against {want}"
                );
            }
        }
        assert!(negative_re_d > 0, "no lane had Re D < 0");
    }
}
