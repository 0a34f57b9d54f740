//! The Patch scenes' heightfield tile does not show in their renders
//! (issue 15). A tile of T µm repeated across the 5 cm patch is sampled by
//! pixels 50–400 µm apart; where T is a few pixels' pitch, pixels a few
//! apart see the same texels, and the render shows the tile's period as a
//! lattice of dots in the highlight's dim parts (a 1024² tile does, the
//! paper's 8192² does not). The test measures that lattice as the
//! self-similarity of small windows of the image: the largest
//! autocorrelation at a shift of 3–24 pixels, after the highlight's smooth
//! envelope is divided out, whose median over the windows is about 0.09
//! for an image without a lattice.

use std::path::Path;

use waveglint_render::{render, Image, RenderSettings, Scene, Wavelengths};

/// The isotropic Patch at 640×360, 1 sample a pixel, λ = 0.5 µm, with the
/// scene's own tile or one of `hf_size` texels.
fn patch(hf_size: Option<usize>) -> Image {
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/patch_isotropic.xml");
    let mut defines: Vec<(String, String)> = [("width", "640"), ("height", "360"), ("spp", "1")]
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    if let Some(n) = hf_size {
        defines.push(("hf_size".into(), n.to_string()));
    }
    let scene = Scene::load(&scene, &defines).unwrap();
    let settings = RenderSettings {
        wavelengths: Wavelengths::Single(0.5),
        ..RenderSettings::default()
    };
    render(&scene, settings, None, &|_| {}).unwrap()
}

/// `v` (row-major, `w` wide) blurred by a Gaussian of standard deviation
/// `sigma` pixels, edges clamped.
fn blur(v: &[f64], w: usize, sigma: f64) -> Vec<f64> {
    let h = v.len() / w;
    let r = (3.0 * sigma).ceil() as isize;
    let k: Vec<f64> = (-r..=r)
        .map(|i| (-0.5 * (i as f64 / sigma).powi(2)).exp())
        .collect();
    let norm: f64 = k.iter().sum();
    let pass = |src: &[f64], along_x: bool| -> Vec<f64> {
        let mut out = vec![0.0; src.len()];
        for y in 0..h as isize {
            for x in 0..w as isize {
                let mut s = 0.0;
                for (i, kv) in (-r..=r).zip(&k) {
                    let (xx, yy) = if along_x {
                        ((x + i).clamp(0, w as isize - 1), y)
                    } else {
                        (x, (y + i).clamp(0, h as isize - 1))
                    };
                    s += kv * src[yy as usize * w + xx as usize];
                }
                out[y as usize * w + x as usize] = s / norm;
            }
        }
        out
    };
    pass(&pass(v, true), false)
}

/// The median over 64×64 windows (half-overlapping, inside the patch, not
/// black) of each window's largest autocorrelation at a shift of up to 24
/// pixels, shifts within 2 pixels of none left out: the green channel
/// divided by its Gaussian blur (σ = 6 pixels) minus 1, the window's mean
/// removed, the autocorrelation the biased one (the overlap's products over
/// the whole window's sum of squares).
fn lattice(img: &Image) -> f64 {
    const B: usize = 64;
    const L: isize = 24;
    let w = img.width as usize;
    let green: Vec<f64> = img.rgb.iter().map(|p| f64::from(p[1])).collect();
    let envelope = blur(&green, w, 6.0);
    let mut values = Vec::new();
    for r0 in (16..img.height as usize - B).step_by(B / 2) {
        for c0 in (96..w - 96 - B).step_by(B / 2) {
            let at = |i: usize, j: usize| (r0 + i) * w + c0 + j;
            let mean_light =
                (0..B * B).map(|n| green[at(n / B, n % B)]).sum::<f64>() / (B * B) as f64;
            if mean_light < 1e-3 {
                continue;
            }
            let mut win: Vec<f64> = (0..B * B)
                .map(|n| green[at(n / B, n % B)] / (envelope[at(n / B, n % B)] + 1e-6) - 1.0)
                .collect();
            let mean = win.iter().sum::<f64>() / win.len() as f64;
            win.iter_mut().for_each(|v| *v -= mean);
            let energy: f64 = win.iter().map(|v| v * v).sum();
            let mut best = 0.0_f64;
            // The autocorrelation is even: dy ≥ 0 covers every shift.
            for dy in 0..=L {
                for dx in -L..=L {
                    if (dy <= 2 && dx.abs() <= 2) || (dy == 0 && dx < 0) {
                        continue;
                    }
                    let mut s = 0.0;
                    for i in 0..B - dy as usize {
                        for j in dx.max(0) as usize..(B as isize + dx.min(0)) as usize {
                            s += win[i * B + j]
                                * win[(i + dy as usize) * B + (j as isize - dx) as usize];
                        }
                    }
                    best = best.max(s / energy);
                }
            }
            values.push(best);
        }
    }
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

/// Above this median the render shows a lattice: halfway between the
/// paper's 8192² tile (0.091) and a 1024² one (0.175); 512², 2048² and
/// 4096² measured 0.277, 0.103 and 0.085.
const LATTICE: f64 = 0.13;

/// The scene's own tile shows no lattice, and the test sees the one a
/// 1024² tile (the scene's earlier default) makes.
#[test]
fn the_patch_tile_does_not_show() {
    let shipped = lattice(&patch(None));
    assert!(
        shipped < LATTICE,
        "the render shows its tile's period: lattice {shipped:.3} ≥ {LATTICE}"
    );
    let small = lattice(&patch(Some(1024)));
    assert!(
        small > LATTICE,
        "a 1024² tile's lattice went unseen: {small:.3} ≤ {LATTICE}"
    );
}
