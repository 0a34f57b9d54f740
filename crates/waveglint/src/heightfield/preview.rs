//! Colour-mapped previews of heightfields, like the paper's Fig. 8.

use std::path::Path;

use super::Heightfield;
use crate::error::Result;
use crate::image::write_rgb8_png;

/// Longest side of a preview image in pixels; larger grids are box-filtered.
const MAX_PREVIEW_SIDE: usize = 2048;

/// Writes `hf` as an 8-bit RGB PNG, one pixel per texel, with heights mapped
/// linearly from [min, max] through the viridis colour map (low = dark
/// purple, high = yellow). Grids with a side over 2048 texels are first
/// averaged over square boxes of an integer size so that the longer side fits
/// in 2048 pixels. A flat heightfield comes out in the map's middle colour.
/// The file is written atomically.
pub fn write_preview_png(hf: &Heightfield, path: &Path) -> Result<()> {
    let factor = hf.width.max(hf.height).div_ceil(MAX_PREVIEW_SIDE);
    let (values, w, h) = box_downsample(hf, factor);
    let (min, max) = hf
        .data
        .iter()
        .fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
    let (min, range) = (f64::from(min), f64::from(max) - f64::from(min));
    let mut rgb = Vec::with_capacity(w * h * 3);
    for v in values {
        let t = if range > 0.0 { (v - min) / range } else { 0.5 };
        rgb.extend_from_slice(&viridis(t));
    }

    write_rgb8_png(path, w, h, &rgb)
}

/// Means of `factor`×`factor` boxes of texels, row-major, with the size of the
/// result; boxes at the right and bottom edges may be partial.
fn box_downsample(hf: &Heightfield, factor: usize) -> (Vec<f64>, usize, usize) {
    let (w, h) = (hf.width.div_ceil(factor), hf.height.div_ceil(factor));
    let mut sums = vec![0.0f64; w * h];
    let mut counts = vec![0u32; w * h];
    for r in 0..hf.height {
        let row = &hf.data[r * hf.width..(r + 1) * hf.width];
        let out = (r / factor) * w;
        for (c, &v) in row.iter().enumerate() {
            sums[out + c / factor] += f64::from(v);
            counts[out + c / factor] += 1;
        }
    }
    let means = sums
        .iter()
        .zip(&counts)
        .map(|(s, &n)| s / f64::from(n))
        .collect();
    (means, w, h)
}

/// The viridis colour at `t` ∈ [0, 1] (clamped) as 8-bit sRGB, by linear
/// interpolation between every fifth entry of the 256-entry table.
pub(crate) fn viridis(t: f64) -> [u8; 3] {
    let x = t.clamp(0.0, 1.0) * (VIRIDIS.len() - 1) as f64;
    let i = (x.floor() as usize).min(VIRIDIS.len() - 2);
    let f = x - i as f64;
    let (a, b) = (VIRIDIS[i], VIRIDIS[i + 1]);
    let mix = |k: usize| ((a[k] + (b[k] - a[k]) * f) * 255.0).round() as u8;
    [mix(0), mix(1), mix(2)]
}

/// Viridis, entries 0, 5, 10, …, 255 of the 256-entry table (sRGB in [0, 1]),
/// from the mpl-colormaps of Nathaniel J. Smith, Stefan van der Walt and Eric
/// Firing (matplotlib's `_cm_listed.py`), released under CC0. Linear
/// interpolation between them stays within one 8-bit level of the full table.
#[rustfmt::skip]
const VIRIDIS: [[f64; 3]; 52] = [
    [0.267004, 0.004874, 0.329415],
    [0.273809, 0.031497, 0.358853],
    [0.278791, 0.062145, 0.386592],
    [0.281924, 0.089666, 0.412415],
    [0.283197, 0.115680, 0.436115],
    [0.282623, 0.140926, 0.457517],
    [0.280255, 0.165693, 0.476498],
    [0.276194, 0.190074, 0.493001],
    [0.270595, 0.214069, 0.507052],
    [0.263663, 0.237631, 0.518762],
    [0.255645, 0.260703, 0.528312],
    [0.246811, 0.283237, 0.535941],
    [0.237441, 0.305202, 0.541921],
    [0.227802, 0.326594, 0.546532],
    [0.218130, 0.347432, 0.550038],
    [0.208623, 0.367752, 0.552675],
    [0.199430, 0.387607, 0.554642],
    [0.190631, 0.407061, 0.556089],
    [0.182256, 0.426184, 0.557120],
    [0.174274, 0.445044, 0.557792],
    [0.166617, 0.463708, 0.558119],
    [0.159194, 0.482237, 0.558073],
    [0.151918, 0.500685, 0.557587],
    [0.144759, 0.519093, 0.556572],
    [0.137770, 0.537492, 0.554906],
    [0.131172, 0.555899, 0.552459],
    [0.125394, 0.574318, 0.549086],
    [0.121148, 0.592739, 0.544641],
    [0.119423, 0.611141, 0.538982],
    [0.121380, 0.629492, 0.531973],
    [0.128087, 0.647749, 0.523491],
    [0.140210, 0.665859, 0.513427],
    [0.157851, 0.683765, 0.501686],
    [0.180653, 0.701402, 0.488189],
    [0.208030, 0.718701, 0.472873],
    [0.239374, 0.735588, 0.455688],
    [0.274149, 0.751988, 0.436601],
    [0.311925, 0.767822, 0.415586],
    [0.352360, 0.783011, 0.392636],
    [0.395174, 0.797475, 0.367757],
    [0.440137, 0.811138, 0.340967],
    [0.487026, 0.823929, 0.312321],
    [0.535621, 0.835785, 0.281908],
    [0.585678, 0.846661, 0.249897],
    [0.636902, 0.856542, 0.216620],
    [0.688944, 0.865448, 0.182725],
    [0.741388, 0.873449, 0.149561],
    [0.793760, 0.880678, 0.120005],
    [0.845561, 0.887322, 0.099702],
    [0.896320, 0.893616, 0.096335],
    [0.945636, 0.899815, 0.112838],
    [0.993248, 0.906157, 0.143936],
];

#[cfg(test)]
mod tests {
    use super::*;

    fn decode(path: &Path) -> (u32, u32, Vec<u8>) {
        let file = std::io::BufReader::new(std::fs::File::open(path).unwrap());
        let mut reader = png::Decoder::new(file).read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!(info.color_type, png::ColorType::Rgb);
        assert_eq!(info.bit_depth, png::BitDepth::Eight);
        buf.truncate(info.buffer_size());
        (info.width, info.height, buf)
    }

    #[test]
    fn ramp_maps_to_the_ends_of_viridis() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("ramp.png");
        let hf = Heightfield::from_fn(37, 5, 1.0, |x, _| x).unwrap();
        write_preview_png(&hf, &path).unwrap();
        let (w, h, rgb) = decode(&path);
        assert_eq!((w, h), (37, 5));
        let first = [68, 1, 84]; // viridis(0) = (0.267, 0.005, 0.329)
        let last = [253, 231, 37]; // viridis(1) = (0.993, 0.906, 0.144)
        for r in 0..5 {
            let row = &rgb[r * 37 * 3..(r + 1) * 37 * 3];
            assert_eq!(row[..3], first, "row {r} starts at {:?}", &row[..3]);
            assert_eq!(row[36 * 3..], last, "row {r} ends at {:?}", &row[36 * 3..]);
        }
        // Brightness (green) rises monotonically along the ramp.
        let greens: Vec<u8> = rgb[..37 * 3].chunks(3).map(|p| p[1]).collect();
        assert!(greens.windows(2).all(|g| g[0] <= g[1]), "{greens:?}");
    }

    #[test]
    fn large_grids_are_box_downsampled() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("big.png");
        let hf = Heightfield::from_fn(4100, 3, 1.0, |x, _| x).unwrap();
        write_preview_png(&hf, &path).unwrap();
        let (w, h, _) = decode(&path);
        // factor ceil(4100 / 2048) = 3: 1367 x 1 pixels.
        assert_eq!((w, h), (1367, 1));
    }

    #[test]
    fn flat_field_is_the_middle_colour() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("flat.png");
        write_preview_png(&Heightfield::flat(4, 4, 1.0).unwrap(), &path).unwrap();
        let (_, _, rgb) = decode(&path);
        assert!(rgb.chunks(3).all(|p| p == viridis(0.5)));
    }
}
