//! Spectral sampling and colour (PHYSICS.md, "Spectral rendering"; paper §5).
//!
//! The BRDF is evaluated at K wavelengths, the midpoints of K equal bins over
//! [0.36, 0.83] µm, and treated as constant over each bin. The spectrum is
//! turned into CIE 1931 XYZ with the colour-matching functions integrated over
//! each bin, and XYZ into linear sRGB.
//!
//! # Colour-matching functions
//!
//! The CIE 1931 2° standard observer x̄, ȳ, z̄, 360–830 nm at 1 nm (CIE 15:2004,
//! *Colorimetry*, 3rd ed., as distributed with Mitsuba), compiled in from
//! `data/cie1931_2deg_1nm.csv` and parsed once. Between table rows the functions
//! are linearly interpolated, so the integral over a bin is the trapezoid rule
//! (where a bin edge falls on a row, that row gets half weight in each of the
//! two bins it bounds) and the bins add up exactly to the integral over the
//! whole table.
//!
//! # White balance
//!
//! sRGB's white is D65, but a wavelength-independent spectrum is the
//! equal-energy white E (x = y ≈ 1/3), which the bare XYZ → sRGB matrix would
//! show as pinkish (R ≈ 1.20, G ≈ 0.95, B ≈ 0.91). Since the renderer's
//! illumination is spectrally flat, a grey BRDF must come out grey, so
//! [`SpectralSampling::to_rgb`] first adapts E to D65 with the linearised
//! Bradford transform (the chromatic adaptation of ICC.1:2010, Annex E): a
//! von Kries diagonal scaling in Bradford's cone-like space, taking the XYZ of
//! a constant spectrum (computed from the same table) to the D65 white of the
//! sRGB matrix, `M⁻¹ (1, 1, 1)` = (0.9505, 1.0000, 1.0890). A constant
//! spectrum of value v therefore gives R = G = B = v, up to rounding.

use std::sync::OnceLock;

use crate::error::{Error, Result};

/// The CIE table, as compiled in.
const CIE_CSV: &str = include_str!("../../data/cie1931_2deg_1nm.csv");

/// First and last wavelength of the table, in nm.
const CIE_FIRST_NM: usize = 360;
const CIE_LAST_NM: usize = 830;
/// Rows in the table: 360..=830 nm at 1 nm.
const CIE_ROWS: usize = CIE_LAST_NM - CIE_FIRST_NM + 1;

/// The XYZ → linear sRGB matrix of IEC 61966-2-1:1999 (D65 white), rows R, G, B.
const XYZ_TO_SRGB: [[f64; 3]; 3] = [
    [3.2406, -1.5372, -0.4986],
    [-0.9689, 1.8758, 0.0415],
    [0.0557, -0.2040, 1.0570],
];

/// The Bradford XYZ → cone-response matrix (Lam 1985; ICC.1:2010, Annex E).
const BRADFORD: [[f64; 3]; 3] = [
    [0.8951, 0.2664, -0.1614],
    [-0.7502, 1.7135, 0.0367],
    [0.0389, -0.0685, 1.0296],
];

/// The CIE 1931 2° colour-matching functions at 1 nm, row i at 360 + i nm.
struct Cie1931 {
    x: [f64; CIE_ROWS],
    y: [f64; CIE_ROWS],
    z: [f64; CIE_ROWS],
}

/// The parsed table, parsed on first use.
fn cie1931() -> &'static Cie1931 {
    static TABLE: OnceLock<Cie1931> = OnceLock::new();
    TABLE.get_or_init(|| parse_cie(CIE_CSV))
}

/// Parses `wavelength_nm,xbar,ybar,zbar` rows (after `#` comments and the
/// header). Panics on a malformed table: it is compiled in, and the tests parse it.
fn parse_cie(text: &str) -> Cie1931 {
    let mut t = Cie1931 {
        x: [0.0; CIE_ROWS],
        y: [0.0; CIE_ROWS],
        z: [0.0; CIE_ROWS],
    };
    let mut n = 0;
    for (line, f) in super::table::rows("CIE table", text) {
        assert!(
            f.len() == 4 && n < CIE_ROWS && f[0] == (CIE_FIRST_NM + n) as f64,
            "CIE table: row '{line}' is not wavelength {} nm and three values",
            CIE_FIRST_NM + n
        );
        (t.x[n], t.y[n], t.z[n]) = (f[1], f[2], f[3]);
        n += 1;
    }
    assert_eq!(n, CIE_ROWS, "CIE table: {n} rows, expected {CIE_ROWS}");
    t
}

/// ∫ f(λ) dλ over [a, b] nm (within the table) of the table `f`, linearly
/// interpolated between rows; in nm × the table's unit.
fn integrate_nm(f: &[f64; CIE_ROWS], a: f64, b: f64) -> f64 {
    let (a, b) = (a - CIE_FIRST_NM as f64, b - CIE_FIRST_NM as f64);
    let at = |i: usize, x: f64| f[i] + (f[i + 1] - f[i]) * (x - i as f64);
    let first = (a.floor().max(0.0) as usize).min(CIE_ROWS - 2);
    let last = (b.ceil().max(1.0) as usize).min(CIE_ROWS - 1);
    (first..last)
        .map(|i| {
            let s = a.max(i as f64);
            let t = b.min(i as f64 + 1.0);
            if t > s {
                0.5 * (t - s) * (at(i, s) + at(i, t))
            } else {
                0.0
            }
        })
        .sum()
}

fn mat_vec(m: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    m.map(|r| r[0] * v[0] + r[1] * v[1] + r[2] * v[2])
}

fn mat_mul(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| a[i][k] * b[k][j]).sum()))
}

/// The inverse of an invertible 3×3 matrix, by cofactors.
fn mat_inv(m: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let c = |i: usize, j: usize| {
        let (r0, r1) = ((i + 1) % 3, (i + 2) % 3);
        let (c0, c1) = ((j + 1) % 3, (j + 2) % 3);
        m[r0][c0] * m[r1][c1] - m[r0][c1] * m[r1][c0]
    };
    let det = m[0][0] * c(0, 0) + m[0][1] * c(0, 1) + m[0][2] * c(0, 2);
    // inverse = adjugate / det, the adjugate being the transposed cofactors.
    std::array::from_fn(|i| std::array::from_fn(|j| c(j, i) / det))
}

/// K equal wavelength bins over [0.36, 0.83] µm, the BRDF sampled at each
/// bin's midpoint and taken as constant over the bin (paper §5), with the
/// CIE 1931 colour-matching functions integrated over each bin for the
/// conversion to XYZ and linear sRGB.
#[derive(Clone, Debug, PartialEq)]
pub struct SpectralSampling {
    /// K + 1 bin edges, µm.
    edges: Vec<f64>,
    /// K bin midpoints, µm.
    wavelengths: Vec<f64>,
    /// ∫ (x̄, ȳ, z̄) dλ over each bin, nm.
    cmf: Vec<[f64; 3]>,
    /// ∫ ȳ dλ over the whole range, nm: the Y of a constant spectrum of value 1.
    y_total: f64,
    /// Linear sRGB of value 1 in each bin (white-balanced), summing to (1, 1, 1).
    rgb: Vec<[f64; 3]>,
}

impl SpectralSampling {
    /// Shortest wavelength, µm.
    pub const LAMBDA_MIN: f64 = 0.36;
    /// Longest wavelength, µm.
    pub const LAMBDA_MAX: f64 = 0.83;
    /// The paper's number of bins.
    pub const DEFAULT_BINS: usize = 8;
    /// The most bins allowed.
    pub const MAX_BINS: usize = 64;

    /// `bins` equal bins over [0.36, 0.83] µm; `bins` must be in 1..=64.
    pub fn new(bins: usize) -> Result<Self> {
        if !(1..=Self::MAX_BINS).contains(&bins) {
            return Err(Error::invalid(format!(
                "number of wavelength bins must be in 1..={}, got {bins}",
                Self::MAX_BINS
            )));
        }
        let span_nm = (CIE_LAST_NM - CIE_FIRST_NM) as f64;
        let edge_nm = |k: usize| CIE_FIRST_NM as f64 + span_nm * k as f64 / bins as f64;
        let edges = (0..=bins)
            .map(|k| {
                Self::LAMBDA_MIN + (Self::LAMBDA_MAX - Self::LAMBDA_MIN) * k as f64 / bins as f64
            })
            .collect();
        let wavelengths = (0..bins)
            .map(|k| {
                Self::LAMBDA_MIN
                    + (Self::LAMBDA_MAX - Self::LAMBDA_MIN) * (k as f64 + 0.5) / bins as f64
            })
            .collect();
        let t = cie1931();
        let cmf: Vec<[f64; 3]> = (0..bins)
            .map(|k| {
                let (a, b) = (edge_nm(k), edge_nm(k + 1));
                [
                    integrate_nm(&t.x, a, b),
                    integrate_nm(&t.y, a, b),
                    integrate_nm(&t.z, a, b),
                ]
            })
            .collect();
        let y_total: f64 = cmf.iter().map(|c| c[1]).sum();

        // White balance: Bradford adaptation from the XYZ of a constant spectrum
        // (illuminant E, Y = 1) to the sRGB matrix's own white M⁻¹ (1, 1, 1).
        let white_e: [f64; 3] =
            std::array::from_fn(|i| cmf.iter().map(|c| c[i]).sum::<f64>() / y_total);
        let white_d65 = mat_vec(&mat_inv(&XYZ_TO_SRGB), [1.0; 3]);
        let (lms_e, lms_d65) = (mat_vec(&BRADFORD, white_e), mat_vec(&BRADFORD, white_d65));
        let scale: [[f64; 3]; 3] = std::array::from_fn(|i| {
            std::array::from_fn(|j| if i == j { lms_d65[i] / lms_e[i] } else { 0.0 })
        });
        let adapt = mat_mul(&mat_inv(&BRADFORD), &mat_mul(&scale, &BRADFORD));
        let to_rgb = mat_mul(&XYZ_TO_SRGB, &adapt);
        let rgb = cmf
            .iter()
            .map(|c| mat_vec(&to_rgb, c.map(|v| v / y_total)))
            .collect();

        Ok(SpectralSampling {
            edges,
            wavelengths,
            cmf,
            y_total,
            rgb,
        })
    }

    /// The number of bins, K.
    #[must_use]
    pub fn bin_count(&self) -> usize {
        self.wavelengths.len()
    }

    /// The K bin midpoints, µm: the wavelengths at which to evaluate the BRDF.
    #[must_use]
    pub fn wavelengths(&self) -> &[f64] {
        &self.wavelengths
    }

    /// The K + 1 bin edges, µm, from 0.36 to 0.83; bin k is `[edges[k], edges[k + 1]]`.
    #[must_use]
    pub fn edges(&self) -> &[f64] {
        &self.edges
    }

    /// The K bins as `[low, high]` wavelengths, µm.
    #[must_use]
    pub fn bins(&self) -> Vec<[f64; 2]> {
        self.edges.windows(2).map(|e| [e[0], e[1]]).collect()
    }

    /// The width of every bin, µm.
    #[must_use]
    pub fn bin_width(&self) -> f64 {
        (Self::LAMBDA_MAX - Self::LAMBDA_MIN) / self.bin_count() as f64
    }

    /// For each bin, ∫ x̄ dλ, ∫ ȳ dλ, ∫ z̄ dλ over the bin (λ in nm), by the
    /// trapezoid rule on the 1 nm CIE 1931 table; the bins sum to the integral
    /// over 360–830 nm (∫ ȳ dλ ≈ 106.857).
    #[must_use]
    pub fn cmf_integrals(&self) -> &[[f64; 3]] {
        &self.cmf
    }

    /// CIE 1931 XYZ of the spectrum with value `values[k]` throughout bin k,
    /// normalised so that a constant spectrum of value 1 (illuminant E) has
    /// Y = 1: `XYZ = Σ_k values[k] ∫_bin k (x̄, ȳ, z̄) dλ / ∫ ȳ dλ`. Not white-balanced.
    ///
    /// # Panics
    /// If `values.len()` is not the number of bins.
    #[must_use]
    pub fn to_xyz(&self, values: &[f64]) -> [f64; 3] {
        self.check_len(values);
        let mut xyz = [0.0; 3];
        for (c, &v) in self.cmf.iter().zip(values) {
            for i in 0..3 {
                xyz[i] += c[i] * v;
            }
        }
        xyz.map(|c| c / self.y_total)
    }

    /// Linear sRGB (IEC 61966-2-1) of the spectrum with value `values[k]`
    /// throughout bin k, white-balanced from E to D65 (see the module's
    /// documentation) so that a constant spectrum of value v gives
    /// R = G = B = v. Equal to `Σ_k rgb_weights()[k] · values[k]`. Not clamped:
    /// saturated spectral colours lie outside the sRGB gamut.
    ///
    /// # Panics
    /// If `values.len()` is not the number of bins.
    #[must_use]
    pub fn to_rgb(&self, values: &[f64]) -> [f64; 3] {
        self.check_len(values);
        let mut rgb = [0.0; 3];
        for (w, &v) in self.rgb.iter().zip(values) {
            for i in 0..3 {
                rgb[i] += w[i] * v;
            }
        }
        rgb
    }

    /// The linear sRGB of value 1 in bin k and 0 elsewhere, for each k, so that
    /// the colour of a spectrum is `Σ_k weights[k] · values[k]` (what
    /// [`to_rgb`](Self::to_rgb) computes); the weights sum to (1, 1, 1).
    #[must_use]
    pub fn rgb_weights(&self) -> Vec<[f64; 3]> {
        self.rgb.clone()
    }

    fn check_len(&self, values: &[f64]) {
        assert_eq!(
            values.len(),
            self.bin_count(),
            "spectrum has {} values for {} wavelength bins",
            values.len(),
            self.bin_count()
        );
    }
}

impl Default for SpectralSampling {
    /// The paper's 8 bins.
    fn default() -> Self {
        Self::new(Self::DEFAULT_BINS).expect("8 bins are valid")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The whole-table trapezoid integral of one column.
    fn trapezoid(f: &[f64; CIE_ROWS]) -> f64 {
        f.iter().sum::<f64>() - 0.5 * (f[0] + f[CIE_ROWS - 1])
    }

    #[test]
    fn cie_table_parses_and_y_sums_to_cie_y_integral() {
        let t = cie1931();
        let sum: f64 = t.y.iter().sum();
        // pbrt-v4's CIE_Y_integral is 106.856895; this table gives 106.856980.
        assert!((sum - 106.857).abs() < 5e-4, "Σ ȳ = {sum}");
        assert!((sum - 106.856_895).abs() < 1e-3, "Σ ȳ = {sum}");
        // Spot values: the first row, and ȳ = 1 at 555 nm.
        assert_eq!(t.x[0], 0.000_129_9);
        assert!((t.y[555 - CIE_FIRST_NM] - 1.0).abs() < 1e-3);
        assert_eq!(t.z[CIE_ROWS - 1], 0.0);
    }

    #[test]
    fn bins_partition_the_cmf_integral() {
        let t = cie1931();
        let whole = [trapezoid(&t.x), trapezoid(&t.y), trapezoid(&t.z)];
        for k in [1, 3, 8, 47, 64] {
            let s = SpectralSampling::new(k).unwrap();
            assert_eq!(s.cmf_integrals().len(), k);
            for i in 0..3 {
                let sum: f64 = s.cmf_integrals().iter().map(|c| c[i]).sum();
                assert!(
                    (sum - whole[i]).abs() < 1e-12 * whole[i],
                    "K = {k}, component {i}: {sum} vs {}",
                    whole[i]
                );
                assert!(s.cmf_integrals().iter().all(|c| c[i] >= 0.0));
            }
        }
    }

    /// With edges on table rows the bin integral is the 1 nm sum with half
    /// weights at the edges.
    #[test]
    fn bin_integral_is_half_weighted_sum_on_integer_edges() {
        let t = cie1931();
        let s = SpectralSampling::new(47).unwrap(); // 10 nm bins
        for (k, c) in s.cmf_integrals().iter().enumerate() {
            let (a, b) = (10 * k, 10 * k + 10);
            let y = t.y[a + 1..b].iter().sum::<f64>() + 0.5 * (t.y[a] + t.y[b]);
            assert!((c[1] - y).abs() < 1e-12, "bin {k}: {} vs {y}", c[1]);
        }
    }

    #[test]
    fn wavelengths_are_bin_midpoints() {
        let s = SpectralSampling::default();
        assert_eq!(s.bin_count(), 8);
        let expect = [
            0.389_375, 0.448_125, 0.506_875, 0.565_625, 0.624_375, 0.683_125, 0.741_875, 0.800_625,
        ];
        for (w, e) in s.wavelengths().iter().zip(expect) {
            assert!((w - e).abs() < 1e-15, "{w} vs {e}");
        }
        assert_eq!(s.edges().len(), 9);
        assert!((s.edges()[0] - 0.36).abs() < 1e-15 && (s.edges()[8] - 0.83).abs() < 1e-15);
        for (b, w) in s.bins().iter().zip(s.wavelengths()) {
            assert!((0.5 * (b[0] + b[1]) - w).abs() < 1e-15);
            assert!((b[1] - b[0] - s.bin_width()).abs() < 1e-15);
        }
        let one = SpectralSampling::new(1).unwrap();
        assert!((one.wavelengths()[0] - 0.595).abs() < 1e-15);
    }

    #[test]
    fn bin_count_is_validated() {
        for k in [0, 65, 1000] {
            assert!(matches!(SpectralSampling::new(k), Err(Error::Invalid(_))));
        }
        for k in [1, 2, 64] {
            assert_eq!(SpectralSampling::new(k).unwrap().bin_count(), k);
        }
    }

    #[test]
    fn constant_spectrum_is_grey() {
        for k in [1, 2, 3, 8, 16, 47, 64] {
            let s = SpectralSampling::new(k).unwrap();
            for v in [1.0, 0.25, 3.7, 0.0] {
                let rgb = s.to_rgb(&vec![v; k]);
                for c in rgb {
                    assert!((c - v).abs() < 1e-12, "K = {k}, v = {v}: {rgb:?}");
                }
                // XYZ: illuminant E with Y = v (chromaticity ≈ 1/3, 1/3).
                let xyz = s.to_xyz(&vec![v; k]);
                assert!((xyz[1] - v).abs() < 1e-12, "K = {k}: {xyz:?}");
                if v > 0.0 {
                    let sum = xyz[0] + xyz[1] + xyz[2];
                    assert!((xyz[0] / sum - 1.0 / 3.0).abs() < 1e-3, "{xyz:?}");
                    assert!((xyz[1] / sum - 1.0 / 3.0).abs() < 1e-3, "{xyz:?}");
                }
            }
        }
    }

    #[test]
    fn rgb_weights_sum_to_white_and_match_to_rgb() {
        let s = SpectralSampling::default();
        let w = s.rgb_weights();
        assert_eq!(w.len(), 8);
        for i in 0..3 {
            let sum: f64 = w.iter().map(|c| c[i]).sum();
            assert!((sum - 1.0).abs() < 1e-12, "channel {i}: {sum}");
        }
        let values = [0.1, 0.7, 0.3, 0.0, 1.2, 0.5, 0.9, 0.05];
        let rgb = s.to_rgb(&values);
        for i in 0..3 {
            let by_weights: f64 = w.iter().zip(values).map(|(c, v)| c[i] * v).sum();
            assert!((rgb[i] - by_weights).abs() < 1e-14);
        }
    }

    /// Without the white balance, E would not be grey: the balance matters.
    #[test]
    fn unbalanced_equal_energy_white_is_not_grey() {
        let s = SpectralSampling::default();
        let rgb = mat_vec(&XYZ_TO_SRGB, s.to_xyz(&[1.0; 8]));
        assert!(rgb[0] > 1.1 && rgb[2] < 0.95, "{rgb:?}");
    }

    /// Value 1 in the bin holding `lambda` µm, 0 elsewhere.
    fn narrow_band(s: &SpectralSampling, lambda: f64) -> [f64; 3] {
        let values: Vec<f64> = s
            .bins()
            .iter()
            .map(|b| {
                if b[0] <= lambda && lambda < b[1] {
                    1.0
                } else {
                    0.0
                }
            })
            .collect();
        assert_eq!(values.iter().sum::<f64>(), 1.0);
        s.to_rgb(&values)
    }

    #[test]
    fn narrow_bands_have_their_hue() {
        for k in [47, 64] {
            let s = SpectralSampling::new(k).unwrap();
            let [r, g, b] = narrow_band(&s, 0.45);
            assert!(
                b > r && r > g && b > 0.0,
                "K = {k}, 450 nm: {:?}",
                [r, g, b]
            );
            let [r, g, b] = narrow_band(&s, 0.55);
            assert!(
                g > r && g > b && g > 0.0,
                "K = {k}, 550 nm: {:?}",
                [r, g, b]
            );
            let [r, g, b] = narrow_band(&s, 0.65);
            assert!(
                r > g && r > b && r > 0.0,
                "K = {k}, 650 nm: {:?}",
                [r, g, b]
            );
        }
        // Even the paper's coarse bins keep blue and red apart.
        let s = SpectralSampling::default();
        let [r, g, b] = narrow_band(&s, 0.45);
        assert!(b > r && b > g, "K = 8, 450 nm: {:?}", [r, g, b]);
        let [r, g, b] = narrow_band(&s, 0.65);
        assert!(r > g && r > b, "K = 8, 650 nm: {:?}", [r, g, b]);
    }

    #[test]
    #[should_panic(expected = "wavelength bins")]
    fn wrong_length_panics() {
        let _ = SpectralSampling::default().to_rgb(&[1.0; 3]);
    }

    #[test]
    fn matrix_inverse_is_inverse() {
        let p = mat_mul(&XYZ_TO_SRGB, &mat_inv(&XYZ_TO_SRGB));
        for (i, row) in p.iter().enumerate() {
            for (j, &v) in row.iter().enumerate() {
                assert!((v - f64::from(u8::from(i == j))).abs() < 1e-12);
            }
        }
        // The sRGB matrix's white is D65 (IEC 61966-2-1: 0.9505, 1.0000, 1.0890).
        let w = mat_vec(&mat_inv(&XYZ_TO_SRGB), [1.0; 3]);
        assert!((w[0] - 0.9505).abs() < 2e-4 && (w[1] - 1.0).abs() < 2e-4);
        assert!((w[2] - 1.089).abs() < 2e-4, "{w:?}");
    }
}
