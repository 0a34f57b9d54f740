//! The per-query constants of the leaf loops, in f32.

use super::progression::Progression;
use crate::wave::query::TermConstants;

/// A query's constants as the leaf loops read them: shared by its
/// wavelengths (they share ψ̄, ξ3 and the model) or one entry each.
#[derive(Default)]
pub(super) struct LeafConstants {
    pub psi: [f32; 3],
    pub xi3: f32,
    /// ξ2 = a0 − a1 H'x − a2 H'y: (1, 0, 0), or (ψz, ψx, ψy) for Kirchhoff.
    pub xi2: [f32; 3],
    /// 1/2σ_c², the coherence kernel's exponent factor.
    pub k_pos: f32,
    pub inv_lambda: Vec<f32>,
    pub dir_factor: Vec<f32>,
    /// Per wavelength, τ of curvature kernels (`TermConstants::tau`); empty
    /// for linear kernels.
    pub tau: Vec<f32>,
    /// Set when the wavenumbers form an arithmetic progression and the
    /// kernels are linear (a curvature kernel's terms follow no recurrence
    /// in the wavenumber: its A_k depends on it).
    pub progression: Option<Progression>,
}

impl LeafConstants {
    /// The constants of the query `t`, in place.
    pub fn set(&mut self, t: &[TermConstants]) {
        let t0 = &t[0];
        self.psi = t0.psi.map(|v| v as f32);
        self.xi3 = t0.xi3 as f32;
        self.xi2 = if t0.model.xi2_varies() {
            [self.psi[2], self.psi[0], self.psi[1]]
        } else {
            [1.0, 0.0, 0.0]
        };
        self.k_pos = t0.inv_two_sigma_c2 as f32;
        self.inv_lambda.clear();
        self.inv_lambda
            .extend(t.iter().map(|tj| tj.inv_lambda as f32));
        self.dir_factor.clear();
        self.dir_factor
            .extend(t.iter().map(|tj| tj.dir_factor as f32));
        self.tau.clear();
        self.tau
            .extend(t.iter().filter_map(|tj| tj.tau.map(|tau| tau as f32)));
        let order = self.progression.take().map(|p| p.order).unwrap_or_default();
        self.progression = if self.tau.is_empty() {
            Progression::of(t, order)
        } else {
            None
        };
    }
}
