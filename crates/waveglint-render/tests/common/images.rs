//! Comparing noisy images by their noise: two renders of the same expected
//! image differ by noise alone, so the differences of their block means,
//! divided by the noise each block carries, are about N(0, 1).

/// Block means of channel-averaged luminance-like values: the mean of
/// (R + G + B)/3 over `b × b` blocks (the image's size a multiple of b).
pub fn blocks(rgb: &[[f32; 3]], width: usize, b: usize) -> Vec<f64> {
    let height = rgb.len() / width;
    let (bw, bh) = (width / b, height / b);
    let mut out = vec![0.0; bw * bh];
    for y in 0..bh * b {
        for x in 0..bw * b {
            let p = rgb[y * width + x];
            out[(y / b) * bw + x / b] +=
                (f64::from(p[0]) + f64::from(p[1]) + f64::from(p[2])) / 3.0;
        }
    }
    for v in &mut out {
        *v /= (b * b) as f64;
    }
    out
}

/// The noise of each block of one render: half the mean squared difference
/// between two renders `a1`, `a2` of the same settings and different seeds
/// is the variance of one, per block (`σ²`); blocks are pooled over the
/// image for a steadier estimate of the noise level relative to the mean.
pub fn noise(a1: &[f64], a2: &[f64]) -> f64 {
    let ms: f64 = a1.iter().zip(a2).map(|(x, y)| (x - y).powi(2)).sum::<f64>() / a1.len() as f64;
    (ms / 2.0).sqrt()
}

/// The comparison of renders `a` and `b` whose per-block noise is `sa`, `sb`:
/// `z_rms` the root mean square of the block differences in units of the
/// combined noise (≈ 1 when they differ by noise only), `z_mean` the mean
/// difference over the image in units of its standard error (≈ N(0, 1)),
/// `z_max` the largest single block's.
#[derive(Debug)]
pub struct Agreement {
    pub z_rms: f64,
    pub z_mean: f64,
    pub z_max: f64,
    pub mean_a: f64,
    pub mean_b: f64,
}

pub fn agreement(a: &[f64], b: &[f64], sa: f64, sb: f64) -> Agreement {
    let s = (sa * sa + sb * sb).sqrt();
    let n = a.len() as f64;
    let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
    let z_rms = (d.iter().map(|v| v * v).sum::<f64>() / n).sqrt() / s;
    let z_mean = d.iter().sum::<f64>() / n / (s / n.sqrt());
    let z_max = d.iter().map(|v| v.abs()).fold(0.0, f64::max) / s;
    Agreement {
        z_rms,
        z_mean,
        z_max,
        mean_a: a.iter().sum::<f64>() / n,
        mean_b: b.iter().sum::<f64>() / n,
    }
}
