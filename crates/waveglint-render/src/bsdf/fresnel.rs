//! A conductor's reflectance F(λ, θ_d): a named metal's table, a given
//! complex IOR, or a perfect mirror, times a colour.

use glam::{DVec2, DVec3};
use num_complex::Complex64;
use waveglint::optics::{conductor_reflectance, Metal};

use crate::scene::xml::Spectrum;
use crate::spectrum::{SampledSpectrum, Upsampler, Wavelengths, MAX_WAVELENGTHS};
use crate::texture::{SpectralTexture, Texture};

/// Where a conductor's η + iκ comes from.
#[derive(Clone, Debug, PartialEq)]
pub enum Ior {
    /// Mitsuba's `material="none"`: reflectance 1 at every angle.
    Perfect,
    /// A metal of [`Metal`], from its published table.
    Metal(Metal),
    /// Given η and κ, each a constant or a spectrum in nm.
    Given { eta: Spectrum, k: Spectrum },
    /// Given η and κ as RGB colours (not both grey: a grey one is
    /// [`Ior::Given`] with that constant). Each becomes the spectrum of an
    /// unbounded colour, `2 max(rgb) · s(λ)` with s the smooth spectrum
    /// fitted to `rgb / (2 max)`, the upsampling of an emitter's colour
    /// ([`Upsampler::illuminant`]; η and κ are not reflectances and exceed
    /// 1): a spectrum whose colour is the given rgb. Mitsuba's RGB variants
    /// instead evaluate the Fresnel equations once per channel with that
    /// channel's η + iκ, so a coloured IOR renders differently there, by
    /// design (F is not linear in η and κ); a grey one renders the same.
    Rgb { eta: DVec3, k: DVec3 },
}

/// A conductor's Fresnel term times `specular_reflectance`.
#[derive(Clone, Debug, PartialEq)]
pub struct ConductorFresnel {
    pub ior: Ior,
    pub specular_reflectance: Texture,
}

impl ConductorFresnel {
    /// The complex IOR at λ (µm), or None for a perfect mirror (and for an
    /// [`Ior::Rgb`], which only has values at a render's wavelengths: see
    /// [`ConductorFresnel::prepare`]).
    #[must_use]
    pub fn ior_at(&self, wavelength: f64) -> Option<Complex64> {
        match &self.ior {
            Ior::Perfect | Ior::Rgb { .. } => None,
            Ior::Metal(m) => Some(m.ior(wavelength)),
            Ior::Given { eta, k } => {
                let nm = wavelength * 1000.0;
                Some(Complex64::new(eta.eval(nm), k.eval(nm)))
            }
        }
    }

    /// The IOR at each of the render's wavelengths and the tint as a
    /// spectrum, so that a path evaluates F without table look-ups.
    #[must_use]
    pub fn prepare(&self, wavelengths: &Wavelengths, up: &Upsampler) -> FresnelSpectrum {
        let mut ior = [None; MAX_WAVELENGTHS];
        for (slot, &l) in ior.iter_mut().zip(wavelengths.values()) {
            *slot = self.ior_at(l);
        }
        if let Ior::Rgb { eta, k } = &self.ior {
            let (eta, k) = (up.illuminant(*eta), up.illuminant(*k));
            for (j, slot) in ior.iter_mut().take(wavelengths.len()).enumerate() {
                *slot = Some(Complex64::new(eta.get(j), k.get(j)));
            }
        }
        FresnelSpectrum {
            ior,
            len: wavelengths.len(),
            tint: self.specular_reflectance.prepare(up),
        }
    }
}

/// F(λ_j, θ_d) at a render's wavelengths.
#[derive(Clone, Debug, PartialEq)]
pub struct FresnelSpectrum {
    ior: [Option<Complex64>; MAX_WAVELENGTHS],
    len: usize,
    tint: SpectralTexture,
}

impl FresnelSpectrum {
    /// 0 at each of its wavelengths.
    #[must_use]
    pub fn zero(&self) -> SampledSpectrum {
        SampledSpectrum::zero(self.len)
    }

    /// `F(λ_j, θ_d) · specular_reflectance(λ_j, uv)` at incidence cosine
    /// `cos_d` (the unpolarised conductor Fresnel equations,
    /// [`conductor_reflectance`]).
    #[must_use]
    pub fn eval(&self, cos_d: f64, uv: DVec2) -> SampledSpectrum {
        let cos_d = cos_d.clamp(0.0, 1.0);
        SampledSpectrum::from_fn(self.len, |j| match self.ior[j] {
            None => 1.0,
            Some(eta) => conductor_reflectance(cos_d, eta),
        }) * self.tint.eval(uv)
    }
}

/// The unpolarised Fresnel reflectance of a dielectric interface and the
/// refracted direction's cosine and scale, for light arriving with cosine
/// `cos_i` (signed: negative from the inside) at an interface of relative
/// IOR `eta` = η_inside / η_outside.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DielectricFresnel {
    /// F = ½ (r_s² + r_p²); 1 under total internal reflection.
    pub r: f64,
    /// cos θ_t, of the sign opposite to `cos_i` (0 under total internal
    /// reflection).
    pub cos_t: f64,
    /// The relative IOR in the direction of travel, η_t / η_i.
    pub eta_it: f64,
    /// Its reciprocal η_i / η_t, which scales the tangential components on
    /// refraction.
    pub eta_ti: f64,
}

/// The Fresnel equations for a dielectric (Hecht, Optics, §4.6.2):
/// `r_s = (cos_i − η cos_t)/(cos_i + η cos_t)`, `r_p = (cos_t − η cos_i)/(cos_t + η cos_i)`
/// with η = η_t/η_i and `cos_t = √(1 − (1 − cos_i²)/η²)` by Snell's law; the
/// side comes from the sign of `cos_i`, as in Mitsuba 3's `fresnel()`.
#[must_use]
pub fn dielectric_fresnel(cos_i: f64, eta: f64) -> DielectricFresnel {
    let (eta_it, eta_ti) = if cos_i >= 0.0 {
        (eta, 1.0 / eta)
    } else {
        (1.0 / eta, eta)
    };
    let cos_t2 = 1.0 - (1.0 - cos_i * cos_i) * eta_ti * eta_ti;
    let ci = cos_i.abs();
    let ct = cos_t2.max(0.0).sqrt();
    let r = if eta == 1.0 {
        0.0
    } else if ci == 0.0 || cos_t2 <= 0.0 {
        1.0
    } else {
        let rs = (ci - eta_it * ct) / (ci + eta_it * ct);
        let rp = (ct - eta_it * ci) / (ct + eta_it * ci);
        0.5 * (rs * rs + rp * rp)
    };
    DielectricFresnel {
        r,
        cos_t: if cos_i >= 0.0 { -ct } else { ct },
        eta_it,
        eta_ti,
    }
}

/// ω refracted through a microfacet of normal `m` (unit): `m (ω·m η_ti +
/// cos_t) − η_ti ω`, with `cos_t` and `η_ti` from [`dielectric_fresnel`] at
/// `ω·m` (Walter et al. 2007, eq. 40).
#[must_use]
pub fn refract(w: DVec3, m: DVec3, cos_t: f64, eta_ti: f64) -> DVec3 {
    m * (w.dot(m) * eta_ti + cos_t) - w * eta_ti
}

/// The diffuse Fresnel reflectance `F_dr(η) = ∫₀¹ 2 F(μ, η) μ dμ`: the share of
/// uniform diffuse light arriving at an interface of relative IOR `eta` that
/// it reflects, by the midpoint rule on 1024 nodes (Mitsuba 3 uses a fit of
/// this integral, within 0.1% for η in 1–2).
#[must_use]
pub fn diffuse_fresnel_reflectance(eta: f64) -> f64 {
    const N: usize = 1024;
    (0..N)
        .map(|i| {
            let mu = (i as f64 + 0.5) / N as f64;
            2.0 * dielectric_fresnel(mu, eta).r * mu
        })
        .sum::<f64>()
        / N as f64
}
