//! The per-query row and column factors of the tabled path: the parts of a
//! term's position weight and phase that depend on the texel's column or
//! row alone (docs/physics.md, "Phase tables").

use crate::disc::centre_span;
use crate::heightfield::Heightfield;
use crate::simd::lanes;
use crate::wave::hierarchy::BLOCK;

/// The row and column factors of one periodic copy of the disc, for each
/// set ([`Wave`]) of a wavenumber k and a position factor: `e^{−k_pos d²}
/// e^{−i2πkψ̄·d}` with `d = dx` for the columns and `d = dy` for the rows
/// that the leaves meeting the disc cover (whole leaves, one leaf of margin
/// each side, clipped to the tile). With `k = 1/λ` and `k_pos = 1/2σ_c²`
/// their product is a term's position weight times its phase apart from
/// `ξ3 H_k`. See [`axis_factors`] for how they are computed.
/// One set of [`Axes`]: a wavenumber k (1/µm) and the position factor
/// `k_pos` (1/µm², 0 for none).
#[derive(Clone, Copy, Debug)]
pub(super) struct Wave {
    pub k: f64,
    pub k_pos: f64,
}

#[derive(Default)]
pub(super) struct Axes {
    c_base: usize,
    c_len: usize,
    r_base: usize,
    r_len: usize,
    /// `c_len` entries per set (a multiple of BLOCK), real and imaginary
    /// parts apart, in f32 for the lanes.
    col_re: Vec<f32>,
    col_im: Vec<f32>,
    /// `r_len` entries per set, in f32 for the leaf loop.
    row: Vec<[f32; 2]>,
    /// One set's rows, real parts then imaginary, before they are
    /// interleaved into `row`.
    row_parts: Vec<f32>,
}

impl Axes {
    /// The factors of the disc of radius `r` around `local` (in the base
    /// tile) for direction ψ and each of `sets`.
    #[inline(always)]
    pub fn build(
        &mut self,
        hf: &Heightfield,
        (local, r): ([f64; 2], f64),
        psi: [f64; 3],
        sets: &[Wave],
    ) {
        let l = hf.texel();
        // Whole leaves, with one of margin each side, clipped to the tile.
        let span = |x: f64, n: usize| -> (usize, usize) {
            let [lo, hi] = centre_span(x - r, x + r, l).map(|i| i.clamp(0.0, n as f64) as usize);
            let base = (lo / BLOCK * BLOCK).saturating_sub(BLOCK);
            let end = ((hi / BLOCK + 2) * BLOCK).min(n.next_multiple_of(BLOCK));
            (base, end.max(base))
        };
        let (c_base, c_end) = span(local[0], hf.width());
        let (r_base, r_end) = span(local[1], hf.height());
        self.c_base = c_base;
        self.c_len = c_end - c_base;
        self.r_base = r_base;
        self.r_len = r_end - r_base;
        let n_cols = sets.len() * self.c_len;
        self.col_re.resize(n_cols, 0.0);
        self.col_im.resize(n_cols, 0.0);
        let r_len = self.r_len;
        self.row_parts.resize(2 * r_len, 0.0);
        self.row.resize(sets.len() * r_len, [0.0; 2]);
        for (j, set) in sets.iter().enumerate() {
            let k = |axis: usize| -psi[axis] * set.k;
            let cols = j * self.c_len..(j + 1) * self.c_len;
            axis_factors(
                [&mut self.col_re[cols.clone()], &mut self.col_im[cols]],
                (c_base, l, local[0]),
                set.k_pos,
                k(0),
            );
            let (re, im) = self.row_parts.split_at_mut(r_len);
            axis_factors([re, im], (r_base, l, local[1]), set.k_pos, k(1));
            for (q, (&a, &b)) in self.row[j * r_len..]
                .iter_mut()
                .zip(re.iter().zip(im.iter()))
            {
                *q = [a, b];
            }
        }
    }

    /// The column factors of set `j` for columns `c0..c0 + BLOCK`.
    #[inline(always)]
    pub fn cols(&self, j: usize, c0: usize) -> (&[f32; BLOCK], &[f32; BLOCK]) {
        let (re, im) = self.cols_from(j, c0, BLOCK);
        (
            re.try_into().expect("BLOCK wide"),
            im.try_into().expect("BLOCK wide"),
        )
    }

    /// The column factors of set `j` for columns `c0..c0 + n`.
    #[inline(always)]
    pub fn cols_from(&self, j: usize, c0: usize, n: usize) -> (&[f32], &[f32]) {
        let at = j * self.c_len + c0 - self.c_base;
        (&self.col_re[at..at + n], &self.col_im[at..at + n])
    }

    /// The row factors of set `j` from `r0` on.
    #[inline(always)]
    pub fn rows(&self, j: usize, r0: usize) -> &[[f32; 2]] {
        &self.row[j * self.r_len + r0 - self.r_base..(j + 1) * self.r_len]
    }
}

/// `e^{−k_pos d²} e^{i2π k_turns d}` at `d = (base + i + ½) l − x` for
/// each entry i of `re` and `im`: one axis of [`Axes`] for one wavelength
/// (`k_turns = −ψ/λ`, `k_pos = 1/2σ_c²`). The offset, the phase in turns
/// reduced to [−½, ½] and the Gaussian's exponent are computed in f64, the
/// lane sine, cosine and exponential in f32 (a few f32 ulp of error), 16
/// entries at a time.
#[inline(always)]
fn axis_factors(
    [re, im]: [&mut [f32]; 2],
    (base, l, x): (usize, f64, f64),
    k_pos: f64,
    k_turns: f64,
) {
    const N: usize = 16;
    let d0 = (base as f64 + 0.5) * l - x;
    for (m, (re, im)) in re.chunks_mut(N).zip(im.chunks_mut(N)).enumerate() {
        let (mut u, mut g) = ([0f32; N], [0f32; N]);
        let first = d0 + (m * N) as f64 * l;
        for i in 0..N {
            let d = (i as f64).mul_add(l, first);
            let t = k_turns * d;
            u[i] = (t - lanes::round_f64(t)) as f32;
            g[i] = (-(d * d * k_pos)) as f32;
        }
        for i in 0..N {
            let (s, c) = lanes::sin_cos_turns(u[i]);
            let e = lanes::exp(g[i]);
            u[i] = e * c;
            g[i] = e * s;
        }
        re.copy_from_slice(&u[..re.len()]);
        im.copy_from_slice(&g[..im.len()]);
    }
}
