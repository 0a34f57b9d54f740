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
const MAX_STEPS: usize = 64;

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
    /// Δ, 1/µm.
    pub step: f32,
    /// `c(k_1² − k_0²) = cΔ(2k_0 + Δ)`: the exponent factor of ρ_1.
    pub first_ratio: f32,
    /// `2cΔ²`: the exponent factor of q.
    pub ratio_step: f32,
}

impl Progression {
    /// Whether `t`'s wavenumbers are at least two and equally spaced to 10⁻⁹
    /// relative; `order` becomes the term indices by ascending wavenumber.
    pub fn detect(t: &[TermConstants], order: &mut Vec<usize>) -> bool {
        if t.len() < 2 || t.len() > MAX_STEPS {
            return false;
        }
        order.clear();
        order.extend(0..t.len());
        order.sort_by(|&a, &b| t[a].inv_lambda.total_cmp(&t[b].inv_lambda));
        let k0 = t[order[0]].inv_lambda;
        let step = (t[order[t.len() - 1]].inv_lambda - k0) / (t.len() - 1) as f64;
        step > 0.0
            && order
                .iter()
                .enumerate()
                .all(|(j, &o)| (t[o].inv_lambda - (k0 + j as f64 * step)).abs() <= 1e-9 * k0)
    }

    /// The steps whose terms are active, as bits.
    #[inline(always)]
    pub fn active_steps(&self, active: impl Fn(usize) -> bool) -> u64 {
        self.order
            .iter()
            .enumerate()
            .fold(0, |bits, (step, &o)| bits | (active(o) as u64) << step)
    }

    /// The recurrences' constants for the progression `order` of `t`.
    pub fn new(t: &[TermConstants], order: Vec<usize>) -> Self {
        let k0 = t[order[0]].inv_lambda;
        let step = (t[order[t.len() - 1]].inv_lambda - k0) / (t.len() - 1) as f64;
        let c = t[order[0]].dir_factor / (k0 * k0);
        Self {
            order,
            step: step as f32,
            first_ratio: (c * step * (2.0 * k0 + step)) as f32,
            ratio_step: (2.0 * c * step * step) as f32,
        }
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
