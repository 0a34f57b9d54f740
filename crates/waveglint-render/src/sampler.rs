//! Sub-pixel sample positions (the `<sampler>`) and the random numbers of
//! each camera sample ([`SampleStream`]).
//!
//! Mitsuba 3's samplers, with their sample counts rounded as Mitsuba
//! rounds them, map onto two placements: independent uniform positions, or
//! a jittered grid of cells (each sample uniform in its own cell). The grid
//! gives the sub-pixel positions the stratification the stratified and
//! low-discrepancy samplers are for; the numbers of the rest of a path
//! (lights, BSDFs) are independent in every case ([`SampleStream`]).
//!
//! | type          | parameters (default)                             | samples a pixel        | positions |
//! |---------------|--------------------------------------------------|------------------------|-----------|
//! | `independent` | sample_count (4), seed                           | sample_count           | uniform |
//! | `stratified`  | sample_count (4), seed, jitter (true)            | n², n = ⌈√count⌉       | n×n grid, jittered or at the cell centres |
//! | `multijitter` | sample_count (4), seed, jitter (true)            | r_x·r_y, r_y = ⌊√count⌋, r_x = ⌈count / r_y⌉ | r_x×r_y grid, jittered or centred |
//! | `orthogonal`  | sample_count (4), seed, jitter (true), strength (2) | p², p the least prime ≥ 2 with p² ≥ count | p×p grid, jittered or centred |
//! | `ldsampler`   | sample_count (4), seed                           | 4^k ≥ count, k ≥ 1    | 2^k×2^k jittered grid |
//!
//! `seed` is accepted; the render's seed (`--seed`) decides the numbers.
//! Multi-jitter's and orthogonal arrays' extra stratification of each axis
//! alone, and the (0,2)-sequence of `ldsampler`, are not reproduced: each
//! of them places one sample in each cell of its grid, as the jittered grid
//! does.
//!
//! Every number is a pure function of (seed, pass, pixel, sample index,
//! dimension), so a frame renders identically whatever the tiling, thread
//! count or crop.

use glam::DVec2;

/// The most samples a pixel a render takes, from a `<sampler>`'s
/// `sample_count`, an integrator's sample counts or `--spp`.
pub const MAX_SAMPLE_COUNT: u32 = 65536;

/// How the samples of a pixel are placed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sampler {
    /// `sample_count` uniform random positions.
    Independent { sample_count: u32 },
    /// An n×n grid (n² = `sample_count` rounded up to a square, as Mitsuba
    /// does), jittered within each cell or, with `jitter` false, at the cell
    /// centres: the paper's regular sub-pixel grid.
    Stratified { sample_count: u32, jitter: bool },
    /// Mitsuba's `multijitter`: an r_x×r_y grid, jittered or centred.
    MultiJitter { sample_count: u32, jitter: bool },
    /// Mitsuba's `orthogonal`: a p×p grid with p prime, jittered or centred.
    Orthogonal { sample_count: u32, jitter: bool },
    /// Mitsuba's `ldsampler`: a 2^k×2^k jittered grid.
    LowDiscrepancy { sample_count: u32 },
}

impl Sampler {
    /// Samples per pixel.
    #[must_use]
    pub fn sample_count(&self) -> u32 {
        match self.grid() {
            None => self.requested(),
            Some((nx, ny, _)) => nx * ny,
        }
    }

    /// The sample count as given, before rounding.
    fn requested(&self) -> u32 {
        match *self {
            Sampler::Independent { sample_count }
            | Sampler::LowDiscrepancy { sample_count }
            | Sampler::Stratified { sample_count, .. }
            | Sampler::MultiJitter { sample_count, .. }
            | Sampler::Orthogonal { sample_count, .. } => sample_count,
        }
    }

    /// The grid of cells (columns, rows, whether jittered), None for
    /// independent positions.
    fn grid(&self) -> Option<(u32, u32, bool)> {
        let count = self.requested().max(1);
        match *self {
            Sampler::Independent { .. } => None,
            Sampler::Stratified { jitter, .. } => {
                let n = grid_side(count);
                Some((n, n, jitter))
            }
            Sampler::MultiJitter { jitter, .. } => {
                let ry = (f64::from(count).sqrt() as u32).max(1);
                Some((count.div_ceil(ry), ry, jitter))
            }
            Sampler::Orthogonal { jitter, .. } => {
                let mut p = 2;
                while p * p < count || !is_prime(p) {
                    p += 1;
                }
                Some((p, p, jitter))
            }
            Sampler::LowDiscrepancy { .. } => {
                let mut n = 2;
                while n * n < count {
                    n *= 2;
                }
                Some((n, n, true))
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
            Sampler::MultiJitter { jitter, .. } => Sampler::MultiJitter {
                sample_count: n,
                jitter,
            },
            Sampler::Orthogonal { jitter, .. } => Sampler::Orthogonal {
                sample_count: n,
                jitter,
            },
            Sampler::LowDiscrepancy { .. } => Sampler::LowDiscrepancy { sample_count: n },
        }
    }

    /// Sample `index` of pixel (x, y), as an offset in [0,1)² within the pixel.
    #[must_use]
    pub fn offset(&self, seed: u64, x: u32, y: u32, index: u32) -> DVec2 {
        let key = mix(seed ^ mix((u64::from(y) << 32 | u64::from(x)) ^ mix(u64::from(index))));
        let random = DVec2::new(unit(key), unit(mix(key)));
        match self.grid() {
            None => random,
            Some((nx, ny, jitter)) => {
                let cell = DVec2::new(f64::from(index % nx), f64::from(index / nx % ny));
                let within = if jitter { random } else { DVec2::splat(0.5) };
                (cell + within) / DVec2::new(f64::from(nx), f64::from(ny))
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

    /// The number that the `ahead`-th next draw will give (1: the next), without
    /// drawing it.
    #[must_use]
    pub fn peek(&self, ahead: u64) -> f64 {
        unit(mix(self.key ^ mix(self.dimension + ahead)))
    }
}

fn grid_side(sample_count: u32) -> u32 {
    let mut n = (f64::from(sample_count).sqrt()) as u32;
    while n * n < sample_count {
        n += 1;
    }
    n.max(1)
}

fn is_prime(n: u32) -> bool {
    n >= 2
        && (2..)
            .take_while(|d| d * d <= n)
            .all(|d| !n.is_multiple_of(d))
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

    /// A peek gives what the draws then give, and draws nothing.
    #[test]
    fn peeks_are_the_next_draws() {
        let mut s = SampleStream::new(3, 1, 17, 5, 9);
        s.next_1d();
        let ahead = [s.peek(1), s.peek(2), s.peek(3)];
        assert_eq!(ahead, [s.next_1d(), s.next_1d(), s.next_1d()]);
    }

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

    /// Mitsuba's roundings of the sample count (multijitter.cpp,
    /// orthogonal.cpp, ldsampler.cpp), and one sample in each cell.
    #[test]
    fn grids_round_as_mitsuba_and_fill_every_cell() {
        let count = |s: Sampler| s.sample_count();
        let mj = |n| Sampler::MultiJitter {
            sample_count: n,
            jitter: true,
        };
        let oa = |n| Sampler::Orthogonal {
            sample_count: n,
            jitter: true,
        };
        let ld = |n| Sampler::LowDiscrepancy { sample_count: n };
        // multijitter: 10 → 3 rows of 4; 16 → 4×4; 2 → 1 row of 2.
        assert_eq!([count(mj(10)), count(mj(16)), count(mj(2))], [12, 16, 2]);
        // orthogonal: p prime, p² ≥ n: 4 → 2², 16 → 5², 50 → 11².
        assert_eq!(
            [count(oa(1)), count(oa(4)), count(oa(16)), count(oa(50))],
            [4, 4, 25, 121]
        );
        // ldsampler: powers of four from 4: 1 → 4, 5 → 16, 64 → 64, 65 → 256.
        assert_eq!(
            [count(ld(1)), count(ld(5)), count(ld(64)), count(ld(65))],
            [4, 16, 64, 256]
        );
        for (s, nx, ny) in [(mj(10), 4, 3), (oa(16), 5, 5), (ld(5), 4, 4)] {
            let mut seen = vec![false; (nx * ny) as usize];
            for i in 0..s.sample_count() {
                let o = s.offset(3, 1, 2, i);
                let (cx, cy) = ((o.x * f64::from(nx)) as u32, (o.y * f64::from(ny)) as u32);
                seen[(cy * nx + cx) as usize] = true;
            }
            assert!(seen.iter().all(|&b| b), "{s:?}");
        }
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
