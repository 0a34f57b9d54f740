//! Spectral complex refractive indices of five metals, and their reflectance.
//!
//! Each metal's index η(λ) + iκ(λ) is a measured table compiled in from
//! `data/ior/<symbol>.csv` (columns `wavelength_nm,eta,k`; lines starting with
//! `#` are comments, the first of which cites the source) and parsed once, on
//! first use. Between rows η and κ are linearly interpolated in wavelength;
//! outside the table they are held at the first or last row.
//!
//! - Al, Ag, Au, Cu: the luxpop.com database, as distributed with Mitsuba 0.6
//!   (`data/ior`), about 0.30–0.89 µm.
//! - Fe: P. B. Johnson and R. W. Christy, Phys. Rev. B 9, 5056 (1974), digits
//!   from the refractiveindex.info database, 0.188–1.937 µm.

use std::fmt;
use std::str::FromStr;
use std::sync::OnceLock;

use num_complex::Complex64;

use super::fresnel::conductor_reflectance;
use crate::error::Error;

/// A metal with a tabulated complex refractive index η(λ) + iκ(λ).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Metal {
    /// Aluminium (luxpop.com, via Mitsuba 0.6).
    Al,
    /// Silver (luxpop.com, via Mitsuba 0.6).
    Ag,
    /// Gold (luxpop.com, via Mitsuba 0.6).
    Au,
    /// Copper (luxpop.com, via Mitsuba 0.6).
    Cu,
    /// Iron (Johnson & Christy 1974, via refractiveindex.info).
    Fe,
}

/// The citation of the four luxpop.com tables.
const LUXPOP: &str = "luxpop.com database, as distributed with Mitsuba 0.6 (data/ior)";

/// The citation of the iron table.
const JOHNSON_CHRISTY_FE: &str = "P. B. Johnson and R. W. Christy, \"Optical constants of \
    transition metals: Ti, V, Cr, Mn, Fe, Co, Ni, and Pd\", Phys. Rev. B 9, 5056-5070 (1974), \
    doi:10.1103/PhysRevB.9.5056; digits from the refractiveindex.info database \
    (database/data-nk/main/Fe/Johnson.yml, CC0)";

/// The accepted names, for the error message of [`Metal::from_str`].
const ACCEPTED: &str = "Al, Ag, Au, Cu, Fe (or aluminium/aluminum, silver, gold, copper, iron; \
    case-insensitive)";

/// One metal's table, wavelengths in nm, strictly increasing.
struct Table {
    nm: Vec<f64>,
    ior: Vec<Complex64>,
}

impl Metal {
    /// Every metal, in declaration order.
    pub const ALL: [Metal; 5] = [Metal::Al, Metal::Ag, Metal::Au, Metal::Cu, Metal::Fe];

    /// The chemical symbol: "Al", "Ag", "Au", "Cu" or "Fe".
    pub fn symbol(self) -> &'static str {
        match self {
            Metal::Al => "Al",
            Metal::Ag => "Ag",
            Metal::Au => "Au",
            Metal::Cu => "Cu",
            Metal::Fe => "Fe",
        }
    }

    /// The citation of the metal's table.
    pub fn source(self) -> &'static str {
        match self {
            Metal::Al | Metal::Ag | Metal::Au | Metal::Cu => LUXPOP,
            Metal::Fe => JOHNSON_CHRISTY_FE,
        }
    }

    /// The complex refractive index η + iκ at `wavelength_um` (λ in µm).
    ///
    /// Between table rows λ₀ ≤ λ ≤ λ₁ the index is linearly interpolated,
    ///
    /// ```text
    /// η̃(λ) = (1 − t) η̃(λ₀) + t η̃(λ₁),   t = (λ − λ₀) / (λ₁ − λ₀),
    /// ```
    ///
    /// (η and κ each linearly), and outside the table it is clamped to the
    /// first or last row. A NaN wavelength gives NaN.
    pub fn ior(self, wavelength_um: f64) -> Complex64 {
        let t = self.table();
        let nm = wavelength_um * 1000.0;
        if nm.is_nan() {
            return Complex64::new(f64::NAN, f64::NAN);
        }
        let last = t.nm.len() - 1;
        if nm <= t.nm[0] {
            return t.ior[0];
        }
        if nm >= t.nm[last] {
            return t.ior[last];
        }
        // First row strictly above λ: 1 ≤ i ≤ last.
        let i = t.nm.partition_point(|&w| w <= nm);
        let (w0, w1) = (t.nm[i - 1], t.nm[i]);
        let s = (nm - w0) / (w1 - w0);
        t.ior[i - 1] * (1.0 - s) + t.ior[i] * s
    }

    /// The unpolarised Fresnel reflectance of a smooth surface of the metal in
    /// air (or vacuum) at incidence cosine `cos_theta_i` and wavelength
    /// `wavelength_um` (µm):
    ///
    /// ```text
    /// R = conductor_reflectance(cos θᵢ, η̃(λ)),   η̃(λ) = Metal::ior(λ),
    /// ```
    ///
    /// (see [`conductor_reflectance`] and [`Metal::ior`]); at normal incidence
    /// R = ((η − 1)² + κ²) / ((η + 1)² + κ²).
    pub fn reflectance(self, cos_theta_i: f64, wavelength_um: f64) -> f64 {
        conductor_reflectance(cos_theta_i, self.ior(wavelength_um))
    }

    /// The wavelength range of the table, (first, last) in µm; [`Metal::ior`]
    /// is clamped outside it.
    pub fn range_um(self) -> (f64, f64) {
        let t = self.table();
        (t.nm[0] / 1000.0, t.nm[t.nm.len() - 1] / 1000.0)
    }

    /// The parsed table, parsed on first use.
    fn table(self) -> &'static Table {
        static TABLES: [OnceLock<Table>; 5] = [const { OnceLock::new() }; 5];
        let (slot, csv) = match self {
            Metal::Al => (0, include_str!("../../data/ior/Al.csv")),
            Metal::Ag => (1, include_str!("../../data/ior/Ag.csv")),
            Metal::Au => (2, include_str!("../../data/ior/Au.csv")),
            Metal::Cu => (3, include_str!("../../data/ior/Cu.csv")),
            Metal::Fe => (4, include_str!("../../data/ior/Fe.csv")),
        };
        TABLES[slot].get_or_init(|| parse_table(self.symbol(), csv))
    }
}

/// Parses `wavelength_nm,eta,k` rows (after `#` comments and the header).
/// Panics on a malformed table: it is compiled in, and the tests parse it.
fn parse_table(name: &str, text: &str) -> Table {
    let mut t = Table {
        nm: Vec::new(),
        ior: Vec::new(),
    };
    for (line, v) in super::table::rows(&format!("{name}.csv"), text) {
        assert!(v.len() == 3, "{name}.csv: row {line:?} is not λ,η,κ");
        if let Some(&prev) = t.nm.last() {
            assert!(
                v[0] > prev,
                "{name}.csv: wavelengths not increasing at {line:?}"
            );
        }
        t.nm.push(v[0]);
        t.ior.push(Complex64::new(v[1], v[2]));
    }
    assert!(t.nm.len() >= 2, "{name}.csv: fewer than two rows");
    t
}

impl fmt::Display for Metal {
    /// Writes the chemical symbol, e.g. "Au".
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.symbol())
    }
}

impl FromStr for Metal {
    type Err = Error;

    /// Parses a symbol ("Al", "Ag", "Au", "Cu", "Fe") or a name ("aluminium" or
    /// "aluminum", "silver", "gold", "copper", "iron"), ignoring case; anything
    /// else is [`Error::Invalid`], listing the accepted names.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.to_ascii_lowercase().as_str() {
            "al" | "aluminium" | "aluminum" => Ok(Metal::Al),
            "ag" | "silver" => Ok(Metal::Ag),
            "au" | "gold" => Ok(Metal::Au),
            "cu" | "copper" => Ok(Metal::Cu),
            "fe" | "iron" => Ok(Metal::Fe),
            _ => Err(Error::invalid(format!(
                "unknown metal {s:?}: expected one of {ACCEPTED}"
            ))),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_parse_and_cover_the_visible_range() {
        for m in Metal::ALL {
            let t = m.table();
            assert_eq!(t.nm.len(), t.ior.len());
            assert!(t.nm.len() > 40, "{m}: {} rows", t.nm.len());
            let (lo, hi) = m.range_um();
            assert!(lo <= 0.36 && hi >= 0.83, "{m}: {lo}..{hi} µm");
            assert!(t.ior.iter().all(|c| c.re > 0.0 && c.im > 0.0), "{m}");
        }
        // Spot rows, as in the files.
        assert_eq!(Metal::Al.table().nm.len(), 56);
        assert_eq!(Metal::Fe.table().nm.len(), 49);
        assert_eq!(Metal::Fe.table().ior[35], Complex64::new(2.95, 2.93)); // 549 nm
        assert_eq!(Metal::Al.range_um(), (0.298757, 0.885601));
        assert_eq!(Metal::Fe.range_um(), (0.188, 1.937));
    }

    #[test]
    fn interpolation_is_linear_between_rows() {
        let t = Metal::Fe.table();
        let (w0, w1) = (t.nm[35], t.nm[36]);
        let mid = Metal::Fe.ior(0.5 * (w0 + w1) / 1000.0);
        let want = 0.5 * (t.ior[35] + t.ior[36]);
        assert!((mid - want).norm() < 1e-12, "{mid} vs {want}");
    }
}
