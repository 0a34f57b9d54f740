//! Sub-pixel sample positions (the `independent` and `stratified` samplers)
//! and the random numbers of each camera sample ([`SampleStream`]).
//!
//! Every number is a pure function of (seed, pass, pixel, sample index,
//! dimension), so a frame renders identically whatever the tiling, thread
//! count or crop.

use glam::DVec2;

/// How the samples of a pixel are placed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sampler {
    /// `sample_count` uniform random positions.
    Independent { sample_count: u32 },
    /// An n×n grid (n² = `sample_count` rounded up to a square, as Mitsuba
    /// does), jittered within each cell or, with `jitter` false, at the cell
    /// centres: the paper's regular sub-pixel grid.
    Stratified { sample_count: u32, jitter: bool },
}

impl Sampler {
    /// Samples per pixel.
    #[must_use]
    pub fn sample_count(&self) -> u32 {
        match *self {
            Sampler::Independent { sample_count } => sample_count,
            Sampler::Stratified { sample_count, .. } => {
                let n = grid_side(sample_count);
                n * n
            }
        }
    }

    /// The same kind of sampler with `n` samples per pixel.
    #[must_use]
    pub fn with_sample_count(self, n: u32) -> Self {
        match self {
            Sampler::Independent { .. } => Sampler::Independent { sample_count: n },
            Sampler::Stratified { jitter, .. } => Sampler::Stratified {
                sample_count: n,
                jitter,
            },
        }
    }

    /// Sample `index` of pixel (x, y), as an offset in [0,1)² within the pixel.
    #[must_use]
    pub fn offset(&self, seed: u64, x: u32, y: u32, index: u32) -> DVec2 {
        let key = mix(seed ^ mix((u64::from(y) << 32 | u64::from(x)) ^ mix(u64::from(index))));
        let random = DVec2::new(unit(key), unit(mix(key)));
        match *self {
            Sampler::Independent { .. } => random,
            Sampler::Stratified {
                sample_count,
                jitter,
            } => {
                let n = grid_side(sample_count);
                let cell = DVec2::new(f64::from(index % n), f64::from(index / n));
                let within = if jitter { random } else { DVec2::splat(0.5) };
                (cell + within) / f64::from(n)
            }
        }
    }
}

/// The random numbers of one camera sample: draw `d` is a hash of (seed,
/// pass, pixel, sample index, d), so paths of different pixels, samples or
/// passes never share numbers and no state crosses threads.
#[derive(Clone, Debug)]
pub struct SampleStream {
    key: u64,
    dimension: u64,
}

impl SampleStream {
    /// The stream of sample `index` of pixel (x, y) in pass `pass` (the
    /// render's passes, e.g. direct and indirect light, draw independently).
    #[must_use]
    pub fn new(seed: u64, pass: u64, x: u32, y: u32, index: u32) -> Self {
        let pixel = u64::from(y) << 32 | u64::from(x);
        Self {
            key: mix(mix(seed ^ mix(pass)) ^ mix(pixel ^ mix(u64::from(index)))),
            dimension: 0,
        }
    }

    /// The next number, uniform in [0, 1).
    pub fn next_1d(&mut self) -> f64 {
        self.dimension += 1;
        unit(mix(self.key ^ mix(self.dimension)))
    }

    /// The next two numbers.
    pub fn next_2d(&mut self) -> [f64; 2] {
        [self.next_1d(), self.next_1d()]
    }
}

fn grid_side(sample_count: u32) -> u32 {
    let mut n = (f64::from(sample_count).sqrt()) as u32;
    while n * n < sample_count {
        n += 1;
    }
    n.max(1)
}

/// SplitMix64's finaliser: a bijective 64-bit hash.
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The top 53 bits as a number in [0, 1).
fn unit(z: u64) -> f64 {
    (z >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stratified_without_jitter_is_the_regular_grid() {
        let s = Sampler::Stratified {
            sample_count: 4,
            jitter: false,
        };
        let got: Vec<DVec2> = (0..4).map(|i| s.offset(1, 3, 4, i)).collect();
        let want = [(0.25, 0.25), (0.75, 0.25), (0.25, 0.75), (0.75, 0.75)];
        for (g, w) in got.iter().zip(want) {
            assert_eq!((g.x, g.y), w);
        }
        assert_eq!(
            Sampler::Stratified {
                sample_count: 5,
                jitter: true
            }
            .sample_count(),
            9
        );
    }

    #[test]
    fn independent_samples_are_uniform_and_repeatable() {
        let s = Sampler::Independent { sample_count: 1 };
        let n = 20_000;
        let mean = (0..n)
            .map(|i| s.offset(7, i % 100, i / 100, 0))
            .fold(DVec2::ZERO, |a, b| a + b)
            / f64::from(n);
        assert!(
            (mean - DVec2::splat(0.5)).abs().max_element() < 0.01,
            "{mean}"
        );
        assert_eq!(s.offset(7, 1, 2, 0), s.offset(7, 1, 2, 0));
        assert_ne!(s.offset(7, 1, 2, 0), s.offset(8, 1, 2, 0));
    }

    /// Successive dimensions, passes, pixels and samples draw different
    /// numbers; the same key draws the same; the draws are uniform.
    #[test]
    fn streams_are_independent_and_repeatable() {
        let draws = |pass, x, index| {
            let mut s = SampleStream::new(3, pass, x, 5, index);
            [s.next_1d(), s.next_1d()]
        };
        let a = draws(0, 1, 0);
        assert_eq!(a, draws(0, 1, 0));
        assert_ne!(a[0], a[1]);
        for other in [draws(1, 1, 0), draws(0, 2, 0), draws(0, 1, 1)] {
            assert!(other[0] != a[0] && other[1] != a[1]);
        }
        let mut s = SampleStream::new(1, 0, 0, 0, 0);
        let n = 100_000;
        let mean: f64 = (0..n).map(|_| s.next_1d()).sum::<f64>() / f64::from(n);
        assert!((mean - 0.5).abs() < 0.005, "{mean}");
    }
}
