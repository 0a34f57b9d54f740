//! A spectrum at the render's wavelengths.

use std::ops::{Add, AddAssign, Div, Mul, MulAssign};

/// The most wavelengths a render carries along its paths.
pub const MAX_WAVELENGTHS: usize = 16;

/// Values at the render's wavelengths (its [`Wavelengths`](super::Wavelengths),
/// in their order), in f32 as pbrt-v4's: a path's throughput needs no more,
/// and 16 lanes fit one 64-byte vector and cache line. The storage has room
/// for [`MAX_WAVELENGTHS`]; the lanes past `len` are kept at zero, so
/// arithmetic runs over the whole array without looking at `len`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SampledSpectrum {
    values: [f32; MAX_WAVELENGTHS],
    len: u8,
}

impl SampledSpectrum {
    /// `len` values equal to `v`.
    ///
    /// # Panics
    /// If `len` exceeds [`MAX_WAVELENGTHS`] (the render checks its wavelengths first).
    #[must_use]
    pub fn splat(len: usize, v: f64) -> Self {
        Self::from_fn(len, |_| v)
    }

    /// `len` zeros.
    #[must_use]
    pub fn zero(len: usize) -> Self {
        Self::splat(len, 0.0)
    }

    /// The values `f(0), …, f(len − 1)`.
    ///
    /// # Panics
    /// If `len` exceeds [`MAX_WAVELENGTHS`].
    #[must_use]
    pub fn from_fn(len: usize, mut f: impl FnMut(usize) -> f64) -> Self {
        assert!(
            len <= MAX_WAVELENGTHS,
            "{len} wavelengths, at most {MAX_WAVELENGTHS}"
        );
        let mut values = [0.0; MAX_WAVELENGTHS];
        for (i, v) in values.iter_mut().take(len).enumerate() {
            *v = f(i) as f32;
        }
        Self {
            values,
            len: len as u8,
        }
    }

    /// The values as a slice of `len`.
    #[must_use]
    pub fn as_slice(&self) -> &[f32] {
        &self.values[..usize::from(self.len)]
    }

    /// Value `i` as f64.
    #[must_use]
    pub fn get(&self, i: usize) -> f64 {
        f64::from(self.as_slice()[i])
    }

    /// The values in f64 (for the library's spectrum → colour conversion).
    #[must_use]
    pub fn to_f64(&self) -> [f64; MAX_WAVELENGTHS] {
        self.values.map(f64::from)
    }

    /// The number of wavelengths.
    #[must_use]
    pub fn len(&self) -> usize {
        usize::from(self.len)
    }

    /// Whether it holds no wavelength.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The largest value (0 for an empty spectrum).
    #[must_use]
    pub fn max(&self) -> f64 {
        f64::from(self.as_slice().iter().copied().fold(0.0, f32::max))
    }

    /// Whether every value is zero.
    #[must_use]
    pub fn is_black(&self) -> bool {
        self.values.iter().all(|&v| v == 0.0)
    }

    /// Whether every value is finite.
    #[must_use]
    pub fn is_finite(&self) -> bool {
        self.values.iter().all(|v| v.is_finite())
    }

    /// Each value mapped by `f` (the unused lanes stay zero).
    #[must_use]
    pub fn map(&self, mut f: impl FnMut(f64) -> f64) -> Self {
        Self::from_fn(self.len(), |i| f(f64::from(self.values[i])))
    }

    fn zip(self, rhs: Self, f: impl Fn(f32, f32) -> f32) -> Self {
        debug_assert_eq!(self.len, rhs.len, "spectra of different lengths");
        let mut values = [0.0; MAX_WAVELENGTHS];
        for ((o, a), b) in values.iter_mut().zip(self.values).zip(rhs.values) {
            *o = f(a, b);
        }
        Self {
            values,
            len: self.len,
        }
    }
}

impl Add for SampledSpectrum {
    type Output = Self;
    fn add(self, rhs: Self) -> Self {
        self.zip(rhs, |a, b| a + b)
    }
}

impl AddAssign for SampledSpectrum {
    fn add_assign(&mut self, rhs: Self) {
        *self = *self + rhs;
    }
}

impl Mul for SampledSpectrum {
    type Output = Self;
    fn mul(self, rhs: Self) -> Self {
        self.zip(rhs, |a, b| a * b)
    }
}

impl MulAssign for SampledSpectrum {
    fn mul_assign(&mut self, rhs: Self) {
        *self = *self * rhs;
    }
}

impl Mul<f64> for SampledSpectrum {
    type Output = Self;
    fn mul(mut self, rhs: f64) -> Self {
        // Only the used lanes, so that a factor of ∞ or NaN leaves the
        // others zero.
        let rhs = rhs as f32;
        for v in &mut self.values[..usize::from(self.len)] {
            *v *= rhs;
        }
        self
    }
}

impl MulAssign<f64> for SampledSpectrum {
    fn mul_assign(&mut self, rhs: f64) {
        *self = *self * rhs;
    }
}

impl Div<f64> for SampledSpectrum {
    type Output = Self;
    fn div(self, rhs: f64) -> Self {
        self * (1.0 / rhs)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arithmetic_keeps_unused_lanes_zero() {
        let a = SampledSpectrum::from_fn(3, |i| i as f64 + 1.0);
        let b = SampledSpectrum::splat(3, 2.0);
        assert_eq!((a * b).as_slice(), &[2.0, 4.0, 6.0]);
        assert_eq!((a + b).as_slice(), &[3.0, 4.0, 5.0]);
        assert_eq!((a * 0.5).as_slice(), &[0.5, 1.0, 1.5]);
        assert_eq!(a.max(), 3.0);
        assert!((a * b).values[3..].iter().all(|&v| v == 0.0));
        assert!(SampledSpectrum::zero(4).is_black());
    }
}
