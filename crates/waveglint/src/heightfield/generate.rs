//! Procedural heightfields: the paper's three kinds (§6, Fig. 8), isotropic
//! bumps, brushed metal and scratched metal, made "by inverse FFT noise
//! generation, and (in the case of scratches) by drawing lines with randomized
//! positions, depths, and widths".
//!
//! Every generator is seeded (a `Pcg64` from the `u64` seed, the same result
//! on any number of threads) and periodic: Gaussian noise is shaped on the
//! tile's own frequency grid, and scratches wrap around the edges, so the
//! tiles repeat seamlessly. All lengths are in µm.

use std::f64::consts::PI;

use num_complex::Complex32;
use rand::{Rng, RngCore, SeedableRng};
use rand_pcg::Pcg64;
use rayon::prelude::*;
use rustfft::{FftDirection, FftPlanner};

use super::Heightfield;
use crate::error::{Error, Result};

/// Largest side of a generated tile, in texels.
pub const MAX_SIDE: usize = 8192;

/// The tile a generator makes: its size in texels, the texel size and the
/// seed (the `heightfield generate` command's defaults: 1024², 1 µm, seed 1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tile {
    pub width: usize,
    pub height: usize,
    /// Texel size l in µm.
    pub texel: f64,
    /// The same seed gives the same surface.
    pub seed: u64,
}

impl Default for Tile {
    fn default() -> Self {
        Self {
            width: 1024,
            height: 1024,
            texel: 1.0,
            seed: 1,
        }
    }
}

impl Tile {
    /// A square tile of `size`² texels, 1 µm each, seed 1.
    #[must_use]
    pub fn square(size: usize) -> Self {
        Self {
            width: size,
            height: size,
            ..Self::default()
        }
    }
}

/// Isotropic Gaussian bumps: a Gaussian random surface with autocorrelation
/// `C(r) = h² exp(−r²/ℓ²)` (h = `rms_height`, ℓ = `correlation`).
///
/// Its slopes then have rms `√2 h/ℓ` along each axis and its gradient
/// magnitude rms `2h/ℓ` (from `−C''(0) = 2h²/ℓ²`), for ℓ well above the
/// texel size; central differences read a little lower (1.5% at ℓ = 8
/// texels).
#[derive(Clone, Debug, PartialEq)]
pub struct Isotropic {
    /// Root-mean-square height h in µm (exact in the generated tile).
    pub rms_height: f64,
    /// Correlation length ℓ in µm.
    pub correlation: f64,
}

impl Default for Isotropic {
    /// h = 0.25 µm, ℓ = 10 µm: rms slope 0.035 per axis, with bumps wide
    /// enough against a 1 µm texel for one Gabor kernel per texel to be
    /// accurate (the error grows as (l/ℓ)²; at ℓ = 4 µm it is about 11%).
    fn default() -> Self {
        Self {
            rms_height: 0.25,
            correlation: 10.0,
        }
    }
}

impl Isotropic {
    /// The surface over `tile` ([`Isotropic::generate`] with a [`Tile`]).
    pub fn tile(&self, tile: Tile) -> Result<Heightfield> {
        self.generate(tile.width, tile.height, tile.texel, tile.seed)
    }

    /// A `width`×`height` tile of texels of `texel` µm, from `seed`.
    pub fn generate(
        &self,
        width: usize,
        height: usize,
        texel: f64,
        seed: u64,
    ) -> Result<Heightfield> {
        check_grid(width, height, texel)?;
        positive("isotropic rms_height", self.rms_height)?;
        positive("isotropic correlation", self.correlation)?;
        seeded([width, height], texel, seed, None, |rng| {
            self.field(width, height, texel, rng)
        })
    }

    /// The heights, drawing the noise from `rng`. The amplitude filter is
    /// `sqrt(PSD) = exp(−π² ℓ² |f|² / 2)` with f in cycles/µm, the square root
    /// of the Fourier transform of `exp(−r²/ℓ²)` up to a constant.
    fn field(&self, width: usize, height: usize, texel: f64, rng: &mut Pcg64) -> Result<Vec<f32>> {
        let k = PI * PI * self.correlation * self.correlation / 2.0;
        gaussian_field(width, height, texel, self.rms_height, rng, |fx, fy| {
            (-k * (fx * fx + fy * fy)).exp()
        })
    }
}

/// Brushed metal: an anisotropic Gaussian surface whose grooves run along
/// `direction_deg` (degrees from the x axis towards y), with autocorrelation
/// `h² exp(−(r·d)²/L_along² − (r·d⊥)²/L_across²)`, plus fine isotropic noise.
///
/// The default direction, 90°, makes the grooves run along y (down the
/// columns), so the slopes, and with them the spread of the reflection, lie
/// mostly along x.
#[derive(Clone, Debug, PartialEq)]
pub struct Brushed {
    /// Root-mean-square height of the grooves in µm (exact when there is no
    /// noise; the noise adds in quadrature).
    pub rms_height: f64,
    /// Correlation length along the grooves in µm.
    pub length_along: f64,
    /// Correlation length across the grooves in µm.
    pub length_across: f64,
    /// Direction of the grooves in degrees from the x axis.
    pub direction_deg: f64,
    /// Root-mean-square height of the added isotropic noise in µm; 0 for none.
    pub noise_rms: f64,
    /// Correlation length of the noise in µm.
    pub noise_correlation: f64,
}

impl Default for Brushed {
    /// h = 0.1 µm, grooves 200 µm long and 2 µm across, along y, with noise
    /// of 0.01 µm rms and 1 µm correlation.
    fn default() -> Self {
        Self {
            rms_height: 0.1,
            length_along: 200.0,
            length_across: 2.0,
            direction_deg: 90.0,
            noise_rms: 0.01,
            noise_correlation: 1.0,
        }
    }
}

impl Brushed {
    /// The surface over `tile` ([`Brushed::generate`] with a [`Tile`]).
    pub fn tile(&self, tile: Tile) -> Result<Heightfield> {
        self.generate(tile.width, tile.height, tile.texel, tile.seed)
    }

    /// A `width`×`height` tile of texels of `texel` µm, from `seed`.
    pub fn generate(
        &self,
        width: usize,
        height: usize,
        texel: f64,
        seed: u64,
    ) -> Result<Heightfield> {
        check_grid(width, height, texel)?;
        positive("brushed rms_height", self.rms_height)?;
        positive("brushed length_along", self.length_along)?;
        positive("brushed length_across", self.length_across)?;
        if !self.direction_deg.is_finite() {
            return Err(Error::invalid(format!(
                "brushed direction_deg must be a finite angle in degrees, got {}",
                self.direction_deg
            )));
        }
        let noise = noise_layer(self.noise_rms, self.noise_correlation, "brushed")?;

        let (s, c) = self.direction_deg.to_radians().sin_cos();
        let ka = PI * PI * self.length_along * self.length_along / 2.0;
        let kc = PI * PI * self.length_across * self.length_across / 2.0;
        seeded([width, height], texel, seed, noise, |rng| {
            gaussian_field(width, height, texel, self.rms_height, rng, |fx, fy| {
                let along = fx * c + fy * s;
                let across = -fx * s + fy * c;
                (-(ka * along * along + kc * across * across)).exp()
            })
        })
    }
}

/// Scratched metal: `count` straight scratches at random over isotropic
/// noise. Each has a centre uniform over the tile, a direction uniform in
/// angle, and depth, width and length each uniform in [0.5, 1.5] times the
/// nominal value. Across, a scratch is the groove `−d exp(−u²/2w²)` (u the
/// distance to its centre line); along, its depth falls smoothly to zero over
/// the last eighth of its length at each end. Where scratches cross, the
/// deeper one wins. Scratches wrap around the tile's edges.
///
/// `count` is per tile: the default, 200, suits a 1024 × 1024 µm tile (about
/// one scratch per 5200 µm²); scale it with the area for other tiles.
#[derive(Clone, Debug, PartialEq)]
pub struct Scratched {
    /// Number of scratches in the tile.
    pub count: usize,
    /// Nominal depth d in µm.
    pub depth: f64,
    /// Nominal width w in µm (the Gaussian's standard deviation across).
    pub width: f64,
    /// Nominal length in µm.
    pub length: f64,
    /// Root-mean-square height of the isotropic noise in µm; 0 for none.
    pub noise_rms: f64,
    /// Correlation length of the noise in µm.
    pub noise_correlation: f64,
}

impl Default for Scratched {
    /// 200 scratches 0.2 µm deep, 1 µm wide and 300 µm long, over noise of
    /// 0.01 µm rms and 1 µm correlation.
    fn default() -> Self {
        Self {
            count: 200,
            depth: 0.2,
            width: 1.0,
            length: 300.0,
            noise_rms: 0.01,
            noise_correlation: 1.0,
        }
    }
}

impl Scratched {
    /// The default density, 200 scratches per 1024 × 1024 µm, for `tile`
    /// (at least 1).
    #[must_use]
    pub fn default_count(tile: Tile) -> usize {
        let area = tile.width as f64 * tile.height as f64 * tile.texel * tile.texel;
        let count = Self::default().count as f64 * area / (1024.0 * 1024.0);
        (count.round() as usize).max(1)
    }

    /// The surface over `tile` ([`Scratched::generate`] with a [`Tile`]).
    pub fn tile(&self, tile: Tile) -> Result<Heightfield> {
        self.generate(tile.width, tile.height, tile.texel, tile.seed)
    }

    /// About how many texels of `texel` µm the scratches carve: each visits
    /// the texels of its length by 8 widths, again at every turn it wraps
    /// around the tile.
    fn carved(&self, texel: f64) -> f64 {
        self.count as f64 * (self.length / texel + 1.0) * (8.0 * self.width / texel + 1.0)
    }

    /// A `width`×`height` tile of texels of `texel` µm, from `seed`.
    pub fn generate(
        &self,
        width: usize,
        height: usize,
        texel: f64,
        seed: u64,
    ) -> Result<Heightfield> {
        check_grid(width, height, texel)?;
        positive("scratch depth", self.depth)?;
        positive("scratch width", self.width)?;
        positive("scratch length", self.length)?;
        let carved = self.carved(texel);
        if carved.is_nan() || carved > MAX_CARVED {
            return Err(Error::invalid(format!(
                "{} scratches {} µm long and {} µm wide would carve about {carved:.1e} texels, \
                 more than {MAX_CARVED:.0e}; use fewer, shorter or narrower scratches",
                self.count, self.length, self.width
            )));
        }
        let noise = noise_layer(self.noise_rms, self.noise_correlation, "scratched")?;

        let period = [width as f64 * texel, height as f64 * texel];
        seeded([width, height], texel, seed, noise, |rng| {
            let mut data = vec![0.0f32; width * height];
            for _ in 0..self.count {
                let scratch = Scratch {
                    depth: self.depth * (0.5 + rng.random::<f64>()),
                    width: self.width * (0.5 + rng.random::<f64>()),
                    half_length: 0.5 * self.length * (0.5 + rng.random::<f64>()),
                    centre: [
                        rng.random::<f64>() * period[0],
                        rng.random::<f64>() * period[1],
                    ],
                    dir: (rng.random::<f64>() * PI).sin_cos(),
                };
                scratch.carve(&mut data, width, height, texel);
            }
            Ok(data)
        })
    }
}

/// The most texels [`Scratched::generate`] carves (a few seconds' work):
/// the default's 200 scratches a mm² carve 2.4·10³ each.
const MAX_CARVED: f64 = 2e9;

/// One straight scratch, in µm.
struct Scratch {
    depth: f64,
    width: f64,
    half_length: f64,
    centre: [f64; 2],
    /// (sin θ, cos θ) of its direction θ from the x axis.
    dir: (f64, f64),
}

impl Scratch {
    /// Lowers `data` to this scratch's groove wherever the groove is deeper,
    /// touching only texels within 4 widths of the centre line.
    fn carve(&self, data: &mut [f32], width: usize, height: usize, l: f64) {
        let (dy, dx) = self.dir;
        let [cx, cy] = self.centre;
        let a = self.half_length;
        let reach = 4.0 * self.width;
        let taper = a / 4.0; // the last eighth of the length at each end
        let inv_2w2 = 1.0 / (2.0 * self.width * self.width);

        // Rows (unwrapped: they may run past the edges) the scratch can reach.
        let half_h = a * dy.abs() + reach * dx.abs();
        let r0 = ((cy - half_h) / l - 0.5).ceil() as i64;
        let r1 = ((cy + half_h) / l - 0.5).floor() as i64;
        for r in r0..=r1 {
            let y = (r as f64 + 0.5) * l - cy;
            // Along s = x'·dx + y·dy ∈ [−a, a] and across v = −x'·dy + y·dx ∈
            // [−reach, reach], with x' = x − cx: two intervals in x'.
            let (lo_s, hi_s) = interval(dx, -y * dy, a);
            let (lo_v, hi_v) = interval(-dy, y * dx, reach);
            let (lo, hi) = (lo_s.max(lo_v) + cx, hi_s.min(hi_v) + cx);
            if lo > hi {
                continue;
            }
            let row = r.rem_euclid(height as i64) as usize * width;
            let c0 = (lo / l - 0.5).ceil() as i64;
            let c1 = (hi / l - 0.5).floor() as i64;
            for c in c0..=c1 {
                let x = (c as f64 + 0.5) * l - cx;
                let s = x * dx + y * dy;
                let v = -x * dy + y * dx;
                let t = ((a - s.abs()) / taper).clamp(0.0, 1.0);
                let smooth = t * t * (3.0 - 2.0 * t);
                let groove = (-self.depth * smooth * (-v * v * inv_2w2).exp()) as f32;
                let h = &mut data[row + c.rem_euclid(width as i64) as usize];
                *h = h.min(groove);
            }
        }
    }
}

/// The `width`×`height` heightfield of texels of `texel` µm whose
/// `heights` are drawn from the `Pcg64` of `seed`, plus the isotropic
/// `noise` layer (if any) drawn after them from the same generator: every
/// generator's last step, one sequence of draws a seed.
fn seeded(
    [width, height]: [usize; 2],
    texel: f64,
    seed: u64,
    noise: Option<Isotropic>,
    heights: impl FnOnce(&mut Pcg64) -> Result<Vec<f32>>,
) -> Result<Heightfield> {
    let mut rng = Pcg64::seed_from_u64(seed);
    let mut data = heights(&mut rng)?;
    if let Some(noise) = noise {
        add(&mut data, &noise.field(width, height, texel, &mut rng)?);
    }
    Heightfield::new(width, height, texel, data)
}

/// The interval of x with `|x·k + offset| ≤ bound` (all x if k = 0 and the
/// offset is within bound, none if it is not).
fn interval(k: f64, offset: f64, bound: f64) -> (f64, f64) {
    if k.abs() < 1e-12 {
        if offset.abs() <= bound {
            (f64::NEG_INFINITY, f64::INFINITY)
        } else {
            (f64::INFINITY, f64::NEG_INFINITY)
        }
    } else {
        let (p, q) = ((-bound - offset) / k, (bound - offset) / k);
        (p.min(q), p.max(q))
    }
}

/// The isotropic noise to add, if any, after checking its parameters.
fn noise_layer(rms: f64, correlation: f64, kind: &str) -> Result<Option<Isotropic>> {
    if !(rms.is_finite() && rms >= 0.0) {
        return Err(Error::invalid(format!(
            "{kind} noise_rms must be zero or a positive number of µm, got {rms}"
        )));
    }
    positive(&format!("{kind} noise_correlation"), correlation)?;
    Ok((rms > 0.0).then_some(Isotropic {
        rms_height: rms,
        correlation,
    }))
}

fn positive(what: &str, value: f64) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(format!(
            "{what} must be a positive number of µm, got {value}"
        )))
    }
}

fn check_grid(width: usize, height: usize, texel: f64) -> Result<()> {
    if width == 0 || height == 0 || width > MAX_SIDE || height > MAX_SIDE {
        return Err(Error::invalid(format!(
            "tile size {width}x{height} is out of range; each side must be 1 to {MAX_SIDE} texels"
        )));
    }
    // Central differences on a periodic side of 1 or 2 texels read the
    // same texel twice: a tile with no side of 3 has no slopes at all.
    if width.max(height) < 3 {
        return Err(Error::invalid(format!(
            "a {width}x{height} tile has no slopes (on a periodic side of 1 or 2 texels \
             the central differences read the same texel twice); make a side at least 3"
        )));
    }
    positive("texel size", texel)
}

fn add(data: &mut [f32], other: &[f32]) {
    data.par_iter_mut().zip(other).for_each(|(a, b)| *a += b);
}

/// A periodic Gaussian random field of zero mean and rms exactly `rms`,
/// whose amplitude spectrum is `filter(fx, fy)` (f in cycles/µm).
///
/// Complex white noise is shaped by the filter on the tile's frequency grid
/// (frequencies k / period, k the signed index) and inverse transformed; the
/// real part of the result is a real Gaussian field with power spectrum
/// proportional to the symmetrised `filter²`. Each row draws from its own
/// `Pcg64`, itself drawn from `rng`, so the result does not depend on the
/// number of threads.
fn gaussian_field(
    width: usize,
    height: usize,
    texel: f64,
    rms: f64,
    rng: &mut Pcg64,
    filter: impl Fn(f64, f64) -> f64 + Sync,
) -> Result<Vec<f32>> {
    let row_rngs: Vec<Pcg64> = (0..height).map(|_| Pcg64::from_rng(rng)).collect();
    let (px, py) = (width as f64 * texel, height as f64 * texel);
    let mut buf = vec![Complex32::default(); width * height];
    buf.par_chunks_mut(width)
        .zip(row_rngs)
        .enumerate()
        .for_each(|(r, (row, mut rng))| {
            let fy = signed_index(r, height) / py;
            for (c, z) in row.iter_mut().enumerate() {
                let a = filter(signed_index(c, width) / px, fy) as f32;
                // Bins this far down are below f32 resolution of the result;
                // skipping them saves most of the work for long correlations.
                if a > NEGLIGIBLE {
                    let (g0, g1) = gaussian_pair(&mut rng);
                    *z = Complex32::new(a * g0, a * g1);
                }
            }
        });
    fft_2d(&mut buf, width, height, FftDirection::Inverse);
    let mut data: Vec<f32> = buf.par_iter().map(|z| z.re).collect();
    drop(buf);

    let n = data.len() as f64;
    let mean = row_sum(&data, width, f64::from) / n;
    let var = row_sum(&data, width, |v| (f64::from(v) - mean).powi(2)) / n;
    if !(var.is_finite() && var > 0.0) {
        return Err(Error::invalid(format!(
            "a {width}x{height} tile of {texel} µm texels comes out flat: it is a single \
             texel, or the correlation length is far longer than the tile"
        )));
    }
    let scale = rms / var.sqrt();
    data.par_iter_mut()
        .for_each(|v| *v = ((f64::from(*v) - mean) * scale) as f32);
    Ok(data)
}

/// Σ f(v) over `data`, summed per row in parallel and then over rows in order,
/// so that the result is the same on any number of threads.
fn row_sum(data: &[f32], width: usize, f: impl Fn(f32) -> f64 + Sync) -> f64 {
    let rows: Vec<f64> = data
        .par_chunks(width)
        .map(|row| row.iter().map(|&v| f(v)).sum())
        .collect();
    rows.iter().sum()
}

/// The signed frequency index of FFT bin `k` of `n`: k, or k − n past the
/// middle.
fn signed_index(k: usize, n: usize) -> f64 {
    if k <= n / 2 {
        k as f64
    } else {
        k as f64 - n as f64
    }
}

/// Filter values below this (relative to 1 at zero frequency) count as 0.
const NEGLIGIBLE: f32 = 1e-7;

/// Two independent standard normal numbers by the Box–Muller transform, in
/// f32 from the two halves of one 64-bit draw (24 bits each are plenty for
/// noise: the radius reaches 5.8 standard deviations).
fn gaussian_pair(rng: &mut Pcg64) -> (f32, f32) {
    const UNIT: f32 = 1.0 / (1u32 << 24) as f32;
    let bits = rng.next_u64();
    let u = ((bits >> 40) + 1) as f32 * UNIT; // in (0, 1], so ln is finite
    let angle = (bits & 0xff_ffff) as f32 * UNIT * std::f32::consts::TAU;
    let radius = (-2.0 * u.ln()).sqrt();
    let (s, c) = angle.sin_cos();
    (radius * c, radius * s)
}

/// Columns are transformed in groups of this many, gathered into contiguous
/// buffers: a bounded extra memory instead of a full transposed copy.
const COLUMN_GROUP: usize = 256;

/// In-place unnormalised 2-D FFT of a row-major `width`×`height` grid, any
/// sizes: every row, then every column, in parallel.
pub(super) fn fft_2d(buf: &mut [Complex32], width: usize, height: usize, direction: FftDirection) {
    let mut planner = FftPlanner::<f32>::new();
    let row_fft = planner.plan_fft(width, direction);
    let col_fft = planner.plan_fft(height, direction);
    let zero = Complex32::default();

    buf.par_chunks_mut(width).for_each_init(
        || vec![zero; row_fft.get_inplace_scratch_len()],
        |scratch, row| row_fft.process_with_scratch(row, scratch),
    );

    let mut group = vec![zero; COLUMN_GROUP.min(width) * height];
    for c0 in (0..width).step_by(COLUMN_GROUP) {
        let n = COLUMN_GROUP.min(width - c0);
        let cols = &mut group[..n * height];
        let src = &*buf;
        cols.par_chunks_mut(height).enumerate().for_each_init(
            || vec![zero; col_fft.get_inplace_scratch_len()],
            |scratch, (j, col)| {
                for (r, z) in col.iter_mut().enumerate() {
                    *z = src[r * width + c0 + j];
                }
                col_fft.process_with_scratch(col, scratch);
            },
        );
        let cols = &*cols;
        buf.par_chunks_mut(width).enumerate().for_each(|(r, row)| {
            for (j, z) in row[c0..c0 + n].iter_mut().enumerate() {
                *z = cols[j * height + r];
            }
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Largest and rms neighbour difference along x across the wrap-around
    /// edge (column W−1 to 0) and inside the tile.
    fn edge_and_interior_x(hf: &Heightfield) -> ([f64; 2], [f64; 2]) {
        let (w, h) = (hf.width() as isize, hf.height() as isize);
        let (mut edge, mut inner) = ([0.0f64, 0.0], [0.0f64, 0.0]);
        let (mut ne, mut ni) = (0.0, 0.0);
        for r in 0..h {
            for c in 0..w {
                let d = f64::from(hf.at(r, c + 1) - hf.at(r, c)).abs();
                let acc = if c == w - 1 {
                    (&mut edge, &mut ne)
                } else {
                    (&mut inner, &mut ni)
                };
                acc.0[0] = acc.0[0].max(d);
                acc.0[1] += d * d;
                *acc.1 += 1.0;
            }
        }
        edge[1] = (edge[1] / ne).sqrt();
        inner[1] = (inner[1] / ni).sqrt();
        (edge, inner)
    }

    fn transpose(hf: &Heightfield) -> Heightfield {
        let (w, h) = (hf.width(), hf.height());
        let data = (0..w)
            .flat_map(|c| (0..h).map(move |r| (r, c)))
            .map(|(r, c)| hf.data()[r * w + c])
            .collect();
        Heightfield::new(h, w, hf.texel(), data).unwrap()
    }

    fn assert_seamless(hf: &Heightfield, what: &str) {
        for (axis, field) in [("x", hf.clone()), ("y", transpose(hf))] {
            let (edge, inner) = edge_and_interior_x(&field);
            assert!(
                edge[0] <= 1.2 * inner[0],
                "{what} {axis}: edge max {} vs interior {}",
                edge[0],
                inner[0]
            );
            let ratio = edge[1] / inner[1];
            assert!(
                (0.6..1.5).contains(&ratio),
                "{what} {axis}: edge rms {} vs interior {}",
                edge[1],
                inner[1]
            );
        }
    }

    #[test]
    fn isotropic_has_exact_rms_zero_mean_and_predicted_slopes() {
        // ℓ = 4 µm = 8 texels of 0.5 µm.
        let iso = Isotropic {
            rms_height: 0.1,
            correlation: 4.0,
        };
        let hf = iso.generate(512, 512, 0.5, 7).unwrap();
        let s = hf.stats();
        assert!(
            (s.rms_height / 0.1 - 1.0).abs() < 1e-3,
            "rms {}",
            s.rms_height
        );
        assert!(s.mean.abs() < 1e-6, "mean {}", s.mean);
        let slope = 2f64.sqrt() * 0.1 / 4.0;
        for (axis, v) in s.rms_slope.iter().enumerate() {
            assert!(
                (v / slope - 1.0).abs() < 0.05,
                "axis {axis}: rms slope {v} vs √2h/ℓ = {slope}"
            );
        }
        let grad = 2.0 * 0.1 / 4.0;
        assert!(
            (s.rms_gradient / grad - 1.0).abs() < 0.05,
            "rms gradient {} vs 2h/ℓ = {grad}",
            s.rms_gradient
        );
    }

    #[test]
    fn same_seed_same_tile_other_seed_other_tile() {
        let (iso, br, sc) = (
            Isotropic::default(),
            Brushed::default(),
            Scratched {
                count: 20,
                ..Default::default()
            },
        );
        assert_eq!(
            iso.generate(64, 40, 1.0, 3).unwrap(),
            iso.generate(64, 40, 1.0, 3).unwrap()
        );
        assert_ne!(
            iso.generate(64, 40, 1.0, 3).unwrap(),
            iso.generate(64, 40, 1.0, 4).unwrap()
        );
        assert_eq!(
            br.generate(64, 40, 1.0, 3).unwrap(),
            br.generate(64, 40, 1.0, 3).unwrap()
        );
        assert_ne!(
            br.generate(64, 40, 1.0, 3).unwrap(),
            br.generate(64, 40, 1.0, 4).unwrap()
        );
        assert_eq!(
            sc.generate(64, 40, 1.0, 3).unwrap(),
            sc.generate(64, 40, 1.0, 3).unwrap()
        );
        assert_ne!(
            sc.generate(64, 40, 1.0, 3).unwrap(),
            sc.generate(64, 40, 1.0, 4).unwrap()
        );
    }

    #[test]
    fn tiles_are_seamless() {
        let iso = Isotropic {
            rms_height: 0.1,
            correlation: 8.0,
        }
        .generate(256, 200, 1.0, 1)
        .unwrap();
        assert_seamless(&iso, "isotropic");
        let br = Brushed {
            direction_deg: 30.0,
            length_along: 40.0,
            length_across: 6.0,
            ..Default::default()
        };
        assert_seamless(&br.generate(256, 200, 1.0, 2).unwrap(), "brushed");
        // Scratches longer than the tile, without noise: only the wrap-around
        // drawing can make them continuous across the edges.
        let sc = Scratched {
            count: 40,
            width: 3.0,
            length: 150.0,
            noise_rms: 0.0,
            ..Default::default()
        };
        let hf = sc.generate(96, 80, 1.0, 3).unwrap();
        for (axis, field) in [("x", hf.clone()), ("y", transpose(&hf))] {
            let (edge, inner) = edge_and_interior_x(&field);
            assert!(
                edge[0] <= 1.2 * inner[0],
                "scratched {axis}: edge {} vs interior {}",
                edge[0],
                inner[0]
            );
        }
    }

    #[test]
    fn brushed_is_smooth_along_the_grooves() {
        let br = Brushed {
            noise_rms: 0.0,
            ..Default::default()
        };
        let s = br.generate(256, 256, 1.0, 5).unwrap().stats();
        assert!(
            (s.rms_height / 0.1 - 1.0).abs() < 1e-3,
            "rms {}",
            s.rms_height
        );
        // Grooves along y (90°): steep across (x), nearly flat along (y).
        let [across, along] = s.rms_slope;
        assert!(across > 20.0 * along, "across {across}, along {along}");
        let s = Brushed {
            direction_deg: 0.0,
            ..br
        }
        .generate(256, 256, 1.0, 5)
        .unwrap()
        .stats();
        let [along, across] = s.rms_slope;
        assert!(across > 20.0 * along, "0°: across {across}, along {along}");
    }

    #[test]
    fn scratches_cut_down_to_their_depth() {
        let sc = Scratched {
            count: 60,
            ..Default::default()
        };
        let s = sc.generate(256, 256, 1.0, 9).unwrap().stats();
        let noise = 6.0 * sc.noise_rms;
        assert!(s.min < -0.5 * sc.depth, "min {}", s.min);
        assert!(s.min > -1.5 * sc.depth - noise, "min {}", s.min);
        assert!(s.max < noise, "max {}", s.max);
        // Without noise nothing rises above zero.
        let clean = Scratched {
            noise_rms: 0.0,
            ..sc
        };
        let hf = clean.generate(256, 256, 1.0, 9).unwrap();
        assert!(hf.data().iter().all(|&h| h <= 0.0));
    }

    #[test]
    fn no_scratches_is_pure_noise() {
        let sc = Scratched {
            count: 0,
            ..Default::default()
        };
        let noise = Isotropic {
            rms_height: sc.noise_rms,
            correlation: sc.noise_correlation,
        };
        assert_eq!(
            sc.generate(50, 30, 1.0, 11).unwrap(),
            noise.generate(50, 30, 1.0, 11).unwrap()
        );
    }

    /// Scratches that would take minutes (or forever: a length of 1e300
    /// µm) are refused before any is carved; the paper-size tile's default
    /// count is well within the limit.
    #[test]
    fn scratches_past_the_work_limit_are_refused() {
        for (count, length, width) in [(10_000_000, 300.0, 1.0), (1, 1e9, 1.0), (1, 300.0, 1e300)] {
            let sc = Scratched {
                count,
                length,
                width,
                ..Default::default()
            };
            let err = sc.generate(16, 16, 1.0, 1).unwrap_err().to_string();
            assert!(err.contains("more than 2e9"), "{err}");
        }
        let tile = Tile {
            width: 8192,
            height: 8192,
            texel: 1.0,
            seed: 1,
        };
        let paper = Scratched {
            count: Scratched::default_count(tile),
            ..Default::default()
        };
        let carved = paper.carved(tile.texel);
        assert!(carved < MAX_CARVED / 10.0, "{carved}");
    }

    #[test]
    fn rectangular_non_power_of_two_sizes_work() {
        let iso = Isotropic::default().generate(300, 170, 1.0, 1).unwrap();
        assert_eq!((iso.width(), iso.height()), (300, 170));
        assert!((iso.stats().rms_height / Isotropic::default().rms_height - 1.0).abs() < 1e-3);
        let br = Brushed::default().generate(300, 170, 1.0, 1).unwrap();
        assert_eq!((br.width(), br.height()), (300, 170));
        let sc = Scratched::default().generate(300, 170, 1.0, 1).unwrap();
        assert_eq!((sc.width(), sc.height()), (300, 170));
        // Degenerate but valid strips.
        assert_eq!(
            Isotropic::default()
                .generate(17, 1, 1.0, 1)
                .unwrap()
                .height(),
            1
        );
    }

    #[test]
    fn bad_parameters_are_rejected_with_a_sentence() {
        let iso = Isotropic::default();
        for e in [
            Isotropic {
                rms_height: 0.0,
                ..iso.clone()
            }
            .generate(8, 8, 1.0, 0),
            Isotropic {
                correlation: -1.0,
                ..iso.clone()
            }
            .generate(8, 8, 1.0, 0),
            iso.generate(0, 8, 1.0, 0),
            iso.generate(8, 9000, 1.0, 0),
            iso.generate(8, 8, f64::NAN, 0),
            iso.generate(1, 1, 1.0, 0),
            Brushed::default().generate(2, 2, 1.0, 0),
            Scratched::default().generate(2, 1, 1.0, 0),
            Brushed {
                length_across: 0.0,
                ..Default::default()
            }
            .generate(8, 8, 1.0, 0),
            Brushed {
                noise_rms: -0.1,
                ..Default::default()
            }
            .generate(8, 8, 1.0, 0),
            Scratched {
                width: 0.0,
                ..Default::default()
            }
            .generate(8, 8, 1.0, 0),
            Scratched {
                noise_correlation: 0.0,
                ..Default::default()
            }
            .generate(8, 8, 1.0, 0),
        ] {
            match e {
                Err(Error::Invalid(msg)) => assert!(msg.len() > 20, "{msg}"),
                other => panic!("expected Error::Invalid, got {other:?}"),
            }
        }
    }

    /// The largest tiles: run with `cargo test --release -- --ignored`.
    #[test]
    #[ignore = "8192² tiles take seconds and ~1 GB"]
    fn largest_tiles_generate_quickly() {
        for kind in ["isotropic", "brushed", "scratched"] {
            let t = std::time::Instant::now();
            let hf = match kind {
                "isotropic" => Isotropic::default().generate(8192, 8192, 1.0, 1),
                "brushed" => Brushed::default().generate(8192, 8192, 1.0, 1),
                _ => Scratched {
                    count: 200 * 64,
                    ..Default::default()
                }
                .generate(8192, 8192, 1.0, 1),
            }
            .unwrap();
            eprintln!(
                "{kind} 8192²: {:.2} s, rms {:.4}",
                t.elapsed().as_secs_f64(),
                hf.stats().rms_height
            );
        }
    }
}
