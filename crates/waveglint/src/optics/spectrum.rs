//! Spectral sampling and colour (docs/physics.md, "Spectral queries"; paper §5).
//!
//! The BRDF is evaluated at K wavelengths, one a bin of [0.36, 0.83] µm, and
//! treated as constant over each bin. The spectrum is turned into CIE 1931 XYZ
//! with the colour-matching functions integrated over each bin, and XYZ into
//! linear sRGB.
//!
//! # Bin spacing
//!
//! Two ways to cut the range into K bins ([`BinSpacing`]):
//! - [`BinSpacing::Wavelength`], the paper's (§5): K equal bins in λ, the BRDF
//!   sampled at their midpoints in λ;
//! - [`BinSpacing::Wavenumber`]: K equal bins in the wavenumber 1/λ over
//!   [1/0.83, 1/0.36] µm⁻¹, sampled at their midpoints in 1/λ. The sample
//!   wavenumbers then form an arithmetic progression, so per-wavelength
//!   factors of the form e^{−i2π p/λ_j} (and Gaussians in 1/λ_j) follow exact
//!   recurrences from one wavelength to the next. The bins are narrower in λ
//!   at the blue end (27 nm at K = 8) than at the red (116 nm), and the
//!   samples lie below the bins' λ midpoints.
//!
//! Either way the colour-matching functions are integrated over each bin's λ
//! range, so the bins add up to the whole-range integral and the white
//! balance below is the same.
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

use std::fmt;
use std::str::FromStr;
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

/// How [`SpectralSampling`] cuts [0.36, 0.83] µm into bins.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum BinSpacing {
    /// The paper's (§5): K equal bins in λ, the samples at the bins' λ midpoints.
    Wavelength,
    /// K equal bins in the wavenumber 1/λ over [1/0.83, 1/0.36] µm⁻¹, the
    /// samples at the bins' wavenumber midpoints, so that the sample
    /// wavenumbers form an arithmetic progression.
    #[default]
    Wavenumber,
}

impl BinSpacing {
    /// Every spacing.
    pub const ALL: [BinSpacing; 2] = [BinSpacing::Wavelength, BinSpacing::Wavenumber];

    /// The spacing's name: `wavelength` or `wavenumber`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            BinSpacing::Wavelength => "wavelength",
            BinSpacing::Wavenumber => "wavenumber",
        }
    }
}

impl fmt::Display for BinSpacing {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for BinSpacing {
    type Err = Error;
    /// `wavelength` or `wavenumber`, in any case.
    fn from_str(s: &str) -> Result<Self> {
        BinSpacing::ALL
            .into_iter()
            .find(|b| b.name().eq_ignore_ascii_case(s.trim()))
            .ok_or_else(|| {
                Error::invalid(format!(
                    "unknown bin spacing '{s}'; expected wavenumber or wavelength"
                ))
            })
    }
}

/// K bins over [0.36, 0.83] µm, equal in λ (the paper's, §5) or in 1/λ
/// ([`BinSpacing`]), the BRDF sampled at one wavelength a bin and taken as
/// constant over the bin, with the CIE 1931 colour-matching functions
/// integrated over each bin for the conversion to XYZ and linear sRGB.
#[derive(Clone, Debug, PartialEq)]
pub struct SpectralSampling {
    /// How the bins were cut.
    spacing: BinSpacing,
    /// K + 1 bin edges, µm, ascending.
    edges: Vec<f64>,
    /// K sample wavelengths, µm, ascending: the bins' midpoints in λ or in 1/λ.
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
    /// [`Self::LAMBDA_MIN`] to [`Self::LAMBDA_MAX`]: the visible range the
    /// CIE tables (and the metals' IOR tables) cover.
    pub const VISIBLE: std::ops::RangeInclusive<f64> = Self::LAMBDA_MIN..=Self::LAMBDA_MAX;
    /// The paper's number of bins.
    pub const DEFAULT_BINS: usize = 8;
    /// The most bins allowed.
    pub const MAX_BINS: usize = 64;

    /// `bins` equal bins in λ over [0.36, 0.83] µm, the paper's spacing
    /// ([`BinSpacing::Wavelength`]); `bins` must be in 1..=64.
    pub fn new(bins: usize) -> Result<Self> {
        Self::with_spacing(bins, BinSpacing::Wavelength)
    }

    /// `bins` bins over [0.36, 0.83] µm, equal in λ or in 1/λ as `spacing`
    /// says; `bins` must be in 1..=64.
    pub fn with_spacing(bins: usize, spacing: BinSpacing) -> Result<Self> {
        if !(1..=Self::MAX_BINS).contains(&bins) {
            return Err(Error::invalid(format!(
                "{bins} wavelength bins: expected 1 to {}",
                Self::MAX_BINS
            )));
        }
        let k_count = bins as f64;
        // Bin edges in nm (the CIE table's unit) and µm, and the samples in µm.
        let (edges_nm, edges, wavelengths): (Vec<f64>, Vec<f64>, Vec<f64>) = match spacing {
            BinSpacing::Wavelength => {
                let span_nm = (CIE_LAST_NM - CIE_FIRST_NM) as f64;
                let span = Self::LAMBDA_MAX - Self::LAMBDA_MIN;
                (
                    (0..=bins)
                        .map(|k| CIE_FIRST_NM as f64 + span_nm * k as f64 / k_count)
                        .collect(),
                    (0..=bins)
                        .map(|k| Self::LAMBDA_MIN + span * k as f64 / k_count)
                        .collect(),
                    (0..bins)
                        .map(|k| Self::LAMBDA_MIN + span * (k as f64 + 0.5) / k_count)
                        .collect(),
                )
            }
            BinSpacing::Wavenumber => {
                // Wavenumbers in µm⁻¹, descending from 1/0.36 so that λ ascends.
                let (k_max, k_min) = (1.0 / Self::LAMBDA_MIN, 1.0 / Self::LAMBDA_MAX);
                let dk = (k_max - k_min) / k_count;
                let edges: Vec<f64> = (0..=bins)
                    .map(|j| match j {
                        0 => Self::LAMBDA_MIN,
                        j if j == bins => Self::LAMBDA_MAX,
                        j => 1.0 / (k_max - j as f64 * dk),
                    })
                    .collect();
                let edges_nm = (0..=bins)
                    .map(|j| match j {
                        0 => CIE_FIRST_NM as f64,
                        j if j == bins => CIE_LAST_NM as f64,
                        j => 1e3 * edges[j],
                    })
                    .collect();
                let wavelengths = (0..bins)
                    .map(|j| 1.0 / (k_max - (j as f64 + 0.5) * dk))
                    .collect();
                (edges_nm, edges, wavelengths)
            }
        };
        let t = cie1931();
        let cmf: Vec<[f64; 3]> = edges_nm
            .windows(2)
            .map(|e| {
                let (a, b) = (e[0], e[1]);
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
            spacing,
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

    /// How the bins were cut.
    #[must_use]
    pub fn spacing(&self) -> BinSpacing {
        self.spacing
    }

    /// The K sample wavelengths, µm, ascending: the wavelengths at which to
    /// evaluate the BRDF, each bin's midpoint in λ ([`BinSpacing::Wavelength`])
    /// or in 1/λ ([`BinSpacing::Wavenumber`], where the 1/λ of the samples are
    /// in arithmetic progression).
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

    /// The width in λ of each bin, µm: all equal for [`BinSpacing::Wavelength`],
    /// growing with λ for [`BinSpacing::Wavenumber`]; they sum to 0.47 µm.
    #[must_use]
    pub fn bin_widths(&self) -> Vec<f64> {
        self.edges.windows(2).map(|e| e[1] - e[0]).collect()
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
    /// The paper's 8 bins, equal in λ ([`BinSpacing::Wavelength`]).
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
        for (k, spacing) in [1, 3, 8, 47, 64]
            .into_iter()
            .flat_map(|k| BinSpacing::ALL.map(|b| (k, b)))
        {
            let s = SpectralSampling::with_spacing(k, spacing).unwrap();
            assert_eq!(s.spacing(), spacing);
            assert_eq!(s.cmf_integrals().len(), k);
            for i in 0..3 {
                let sum: f64 = s.cmf_integrals().iter().map(|c| c[i]).sum();
                assert!(
                    (sum - whole[i]).abs() < 1e-12 * whole[i],
                    "K = {k} {spacing}, component {i}: {sum} vs {}",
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

    /// ∫ from 360 nm to `x` nm of the linear interpolant of `f`, in closed
    /// form: the whole-row trapezoids, then the partial row's linear piece.
    fn antiderivative(f: &[f64; CIE_ROWS], x: f64) -> f64 {
        let u = x - CIE_FIRST_NM as f64;
        let i = (u.floor() as usize).min(CIE_ROWS - 2);
        let rows: f64 = (0..i).map(|r| 0.5 * (f[r] + f[r + 1])).sum();
        let d = u - i as f64;
        rows + d * f[i] + 0.5 * d * d * (f[i + 1] - f[i])
    }

    /// Non-integer limits (the wavenumber bins' edges) integrate the linear
    /// interpolant exactly: against its antiderivative, within one row, across
    /// rows, from and to the table's ends, and additively.
    #[test]
    fn integral_with_fractional_limits_is_exact() {
        let t = cie1931();
        for f in [&t.x, &t.y, &t.z] {
            for (a, b) in [
                (555.2, 555.7),
                (400.25, 401.0),
                (360.0, 447.131_5),
                (447.131_5, 512.999_9),
                (601.5, 829.75),
                (700.3, 830.0),
                (433.0, 433.0),
            ] {
                let got = integrate_nm(f, a, b);
                let (fa, fb) = (antiderivative(f, a), antiderivative(f, b));
                let want = fb - fa;
                // The difference of two sums of up to 470 rows: their rounding.
                assert!(
                    (got - want).abs() <= 1e-13 * (fa.abs() + fb.abs()) + 1e-15,
                    "[{a}, {b}]: {got} vs {want}"
                );
            }
            let (a, m, b) = (391.37, 523.618, 777.01);
            let whole = integrate_nm(f, a, b);
            let parts = integrate_nm(f, a, m) + integrate_nm(f, m, b);
            assert!((whole - parts).abs() <= 1e-12 * whole, "{whole} vs {parts}");
        }
        // Within one row of ȳ between 555 and 556 nm: the interpolant's mean
        // over [555.2, 555.7] is its value at 555.45.
        let y = &t.y;
        let at = 0.55 * y[195] + 0.45 * y[196];
        assert!((integrate_nm(y, 555.2, 555.7) - 0.5 * at).abs() < 1e-15);
    }

    #[test]
    fn wavenumber_bins_partition_the_cmf_integral() {
        let t = cie1931();
        let whole = [trapezoid(&t.x), trapezoid(&t.y), trapezoid(&t.z)];
        for k in [1, 3, 8, 47, 64] {
            let s = SpectralSampling::with_spacing(k, BinSpacing::Wavenumber).unwrap();
            assert_eq!(s.spacing(), BinSpacing::Wavenumber);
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
            // Each bin's integral is over its own λ range.
            for (c, b) in s.cmf_integrals().iter().zip(s.bins()) {
                let want = antiderivative(&t.y, 1e3 * b[1]) - antiderivative(&t.y, 1e3 * b[0]);
                assert!((c[1] - want).abs() < 1e-9, "K = {k}: {} vs {want}", c[1]);
            }
            let widths: f64 = s.bin_widths().iter().sum();
            assert!((widths - 0.47).abs() < 1e-14, "K = {k}: {widths}");
        }
    }

    #[test]
    fn spacing_names_parse() {
        for b in BinSpacing::ALL {
            assert_eq!(b.name().parse::<BinSpacing>().unwrap(), b);
            assert_eq!(
                b.to_string().to_uppercase().parse::<BinSpacing>().unwrap(),
                b
            );
        }
        assert_eq!(BinSpacing::default(), BinSpacing::Wavenumber);
        let e = "lambda".parse::<BinSpacing>().unwrap_err().to_string();
        assert!(e.contains("wavenumber or wavelength"), "{e}");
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
            assert!((b[1] - b[0] - 0.47 / 8.0).abs() < 1e-15);
        }
        let one = SpectralSampling::new(1).unwrap();
        assert!((one.wavelengths()[0] - 0.595).abs() < 1e-15);
        assert_eq!(s.spacing(), BinSpacing::Wavelength);
        for w in s.bin_widths() {
            assert!((w - 0.47 / 8.0).abs() < 1e-15, "{w}");
        }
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
        for (k, spacing) in [1, 2, 3, 8, 16, 47, 64]
            .into_iter()
            .flat_map(|k| BinSpacing::ALL.map(|b| (k, b)))
        {
            let s = SpectralSampling::with_spacing(k, spacing).unwrap();
            for v in [1.0, 0.25, 3.7, 0.0] {
                let rgb = s.to_rgb(&vec![v; k]);
                for c in rgb {
                    assert!((c - v).abs() < 1e-12, "K = {k} {spacing}, v = {v}: {rgb:?}");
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
