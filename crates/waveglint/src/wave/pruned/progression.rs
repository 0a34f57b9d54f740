//! Wavenumbers in arithmetic progression (equal wavenumber bins, the
//! renderer's default): the exact recurrences that give each kernel's terms
//! for all wavelengths from three exponentials and two sine/cosine pairs
//! (docs/physics.md, "Spectral queries"). Oracle: the same wavelengths as
//! separate queries (`tests/fast_path.rs`).

use super::leaf::TermInputs;
use super::{Lanes, LeafConstants};
use crate::simd::lanes;
use crate::wave::query::TermConstants;

/// Most wavelengths a progression holds: its active steps are bits of a u64.
pub(super) const MAX_STEPS: usize = 64;

/// The first wavenumber and the step of the `n` wavenumbers `k(i)` if they
/// are at least two, at most [`MAX_STEPS`], and equally spaced to 10⁻⁹
/// relative; `order` becomes their indices by ascending wavenumber.
pub(super) fn arithmetic(
    n: usize,
    k: impl Fn(usize) -> f64,
    order: &mut Vec<usize>,
) -> Option<(f64, f64)> {
    if !(2..=MAX_STEPS).contains(&n) {
        return None;
    }
    order.clear();
    order.extend(0..n);
    order.sort_by(|&a, &b| k(a).total_cmp(&k(b)));
    let k0 = k(order[0]);
    let step = (k(order[n - 1]) - k0) / (n - 1) as f64;
    let equal = order
        .iter()
        .enumerate()
        .all(|(j, &o)| (k(o) - (k0 + j as f64 * step)).abs() <= 1e-9 * k0);
    (step > 0.0 && equal).then_some((k0, step))
}

/// Wavenumbers `1/λ_j = k_0 + jΔ` (in the order `order`, ascending), as
/// equal wavenumber bins give them. The terms of consecutive wavelengths
/// then follow exact recurrences: the phasor `e^{−i2πp k_j}` gains
/// `S = e^{−i2πpΔ}` a step, and the amplitude `exp(e_pos − c k_j² e)`, with
/// `c = 2π²σ_k²` and `e = |ψ̄ + ξ3H'|²`, gains `ρ_j = exp(−c(k_j² − k_{j−1}²) e)`,
/// where `ρ_{j+1} = ρ_j q`, `q = exp(−2cΔ² e)`. A texel then costs three
/// exponentials, two sine/cosine pairs and a few multiplies a step instead
/// of an exponential and a sine/cosine pair per wavelength.
pub(super) struct Progression {
    /// Term index of step j.
    pub order: Vec<usize>,
    /// k_0 and Δ, 1/µm.
    pub k0: f64,
    pub step64: f64,
    /// Δ, 1/µm.
    pub step: f32,
    /// `c(k_1² − k_0²) = cΔ(2k_0 + Δ)`: the exponent factor of ρ_1.
    pub first_ratio: f32,
    /// `2cΔ²`: the exponent factor of q.
    pub ratio_step: f32,
}

impl Progression {
    /// The progression of `t`'s wavenumbers ([`arithmetic`]), its order
    /// built in `order`'s allocation.
    pub fn of(t: &[TermConstants], mut order: Vec<usize>) -> Option<Self> {
        let (k0, step) = arithmetic(t.len(), |i| t[i].inv_lambda, &mut order)?;
        let c = t[order[0]].dir_factor / (k0 * k0);
        Some(Self {
            order,
            k0,
            step64: step,
            step: step as f32,
            first_ratio: (c * step * (2.0 * k0 + step)) as f32,
            ratio_step: (2.0 * c * step * step) as f32,
        })
    }

    /// The steps whose terms are active, as bits.
    #[inline(always)]
    pub fn active_steps(&self, active: impl Fn(usize) -> bool) -> u64 {
        self.order
            .iter()
            .enumerate()
            .fold(0, |bits, (step, &o)| bits | (active(o) as u64) << step)
    }

    /// `r_1 = (k_1² − k_0²)/k_0²` and `r_2 = 2Δ²/k_0²`: the exponents of
    /// ρ_1 and q in units of the first step's amplitude exponent.
    pub fn ratios(&self) -> [f32; 2] {
        let (k0, step) = (self.k0, self.step64);
        [
            step * (2.0 * k0 + step) / (k0 * k0),
            2.0 * step * step / (k0 * k0),
        ]
        .map(|r| r as f32)
    }
}

/// The state of a group of rows' [`Progression`] at its first step, per
/// lane: the term `z = amp_0 e^{−i2πp k_0}`, the step phasor
/// `s = e^{−i2πpΔ}` and the amplitude ratios `rho = ρ_1` and `q`.
pub(super) struct StepStart<const W: usize> {
    z: [[f32; W]; 2],
    s: [[f32; W]; 2],
    rho: [f32; W],
    q: [f32; W],
}

impl<const W: usize> StepStart<W> {
    /// The start from the path lengths (in µm, the phase is `−2πp/λ`),
    /// amplitude exponents and weights of a group of rows, by sine/cosine pairs.
    #[inline(always)]
    pub fn from_paths(pr: &Progression, c: &LeafConstants, t: &TermInputs<W>) -> Self {
        let TermInputs {
            e_pos,
            e_dir,
            path,
            weight,
        } = t;
        let o0 = pr.order[0];
        let (k0, df0) = (c.inv_lambda[o0], c.dir_factor[o0]);
        let mut st = Self {
            z: [[0.0; W]; 2],
            s: [[0.0; W]; 2],
            rho: [0.0; W],
            q: [0.0; W],
        };
        for i in 0..W {
            let amp = weight[i] * lanes::exp(df0.mul_add(e_dir[i], e_pos[i]));
            let (s, co) = lanes::sin_cos_turns(path[i] * k0);
            st.z[0][i] = amp * co;
            st.z[1][i] = amp * s;
            let (s, co) = lanes::sin_cos_turns(path[i] * pr.step);
            st.s[0][i] = co;
            st.s[1][i] = s;
            st.rho[i] = lanes::exp(pr.first_ratio * e_dir[i]);
            st.q[i] = lanes::exp(pr.ratio_step * e_dir[i]);
        }
        st
    }
}

/// The terms of `N` groups of rows for the wavelengths of a [`Progression`]
/// by its recurrences from `st`, summed into the lanes of the steps set in
/// `active_steps` (bit j: step j); steps past the last active one are not
/// computed. Each group's recurrence is a serial chain of complex
/// multiplies, so groups go two at a time: independent chains in flight.
#[inline(always)]
pub(super) fn steps<const W: usize, const N: usize>(
    p: &Progression,
    active_steps: u64,
    mut st: [StepStart<W>; N],
    lanes: &mut [Lanes],
) {
    if active_steps == 0 {
        return;
    }
    let last = 63 - active_steps.leading_zeros() as usize;
    for (step, &o) in p.order[..=last].iter().enumerate() {
        if step > 0 {
            for group in st.iter_mut() {
                let StepStart {
                    z: [zr, zi],
                    s: [sr, si],
                    rho,
                    q,
                } = group;
                for i in 0..W {
                    let (wr, wi) = (rho[i] * sr[i], rho[i] * si[i]);
                    let r = zr[i].mul_add(wr, -zi[i] * wi);
                    zi[i] = zr[i].mul_add(wi, zi[i] * wr);
                    zr[i] = r;
                    rho[i] *= q[i];
                }
            }
        }
        if active_steps >> step & 1 == 1 {
            let [re, im] = &mut lanes[o];
            for group in &st {
                for i in 0..W {
                    re[i] += group.z[0][i];
                    im[i] += group.z[1][i];
                }
            }
        }
    }
}

/// Groups of rows of a leaf for [`steps`], paired.
pub(super) struct RowPairs<const W: usize> {
    pending: Option<StepStart<W>>,
}

impl<const W: usize> Default for RowPairs<W> {
    fn default() -> Self {
        Self { pending: None }
    }
}

impl<const W: usize> RowPairs<W> {
    /// Queues a group's start; runs [`steps`] on every second.
    #[inline(always)]
    pub fn push(
        &mut self,
        p: &Progression,
        active_steps: u64,
        st: StepStart<W>,
        lanes: &mut [Lanes],
    ) {
        match self.pending.take() {
            Some(first) => steps(p, active_steps, [first, st], lanes),
            None => self.pending = Some(st),
        }
    }

    /// Runs [`steps`] on a group left over.
    #[inline(always)]
    pub fn finish(self, p: &Progression, active_steps: u64, lanes: &mut [Lanes]) {
        if let Some(st) = self.pending {
            steps(p, active_steps, [st], lanes);
        }
    }
}
