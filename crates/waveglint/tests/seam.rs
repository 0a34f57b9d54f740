//! What periodizing does to a lobe at the seam (docs/measured-surfaces.md,
//! "Periodizing"): a measured-like brushed map (grooves along y) that does
//! not tile, its lobes at coherence areas well inside it against lobes
//! centred on the seams of the map tiled as it is, mirrored, and blended.
//! Run with `-- --nocapture` for the table the docs quote.

use waveglint::heightfield::{MeasuredLike, Measurement, Periodize};
use waveglint::lobe::{Lobe, LobeGrid};
use waveglint::optics::Direction;
use waveglint::wave::{Optics, WaveBrdf, WaveSettings};
use waveglint::Heightfield;

const SIDE: usize = 256;
const SIGMA_C: f64 = 6.0;
const BLEND: f64 = 48.0;
/// ω_i, and the lobe window: ±0.25 about the mirror direction.
const INCIDENT: [f64; 2] = [0.1, 0.05];

/// Albedo over the window, spread (rms of ω_o.x, ω_o.y about the centroid),
/// and the fraction of the albedo more than 0.06 from the mirror direction
/// along y (the tail a seam across the grooves throws).
#[derive(Clone, Copy, Debug)]
struct Shape {
    albedo: f64,
    spread: [f64; 2],
    tail_y: f64,
}

fn shape(lobe: &Lobe) -> Shape {
    let g = &lobe.grid;
    let n = g.resolution;
    let (mut sum, mut mx, mut my) = (0.0, 0.0, 0.0);
    let mut pixels = Vec::new();
    for r in 0..n {
        for c in 0..n {
            let [x, y] = g.xy(r, c);
            let z2 = 1.0 - x * x - y * y;
            if z2 <= 0.0 {
                continue;
            }
            let q = lobe.values[r * n + c] * z2.sqrt() * g.pixel_area();
            sum += q;
            mx += q * x;
            my += q * y;
            pixels.push((x, y, q));
        }
    }
    let (cx, cy) = (mx / sum, my / sum);
    let (mut vx, mut vy, mut tail) = (0.0, 0.0, 0.0);
    for &(x, y, q) in &pixels {
        vx += q * (x - cx).powi(2);
        vy += q * (y - cy).powi(2);
        if (y + INCIDENT[1]).abs() > 0.06 {
            tail += q;
        }
    }
    Shape {
        albedo: sum,
        spread: [(vx / sum).sqrt(), (vy / sum).sqrt()],
        tail_y: tail / sum,
    }
}

/// The mean shape of the lobes of `hf` centred at `centers`.
fn mean_shape(hf: &Heightfield, centers: &[[f64; 2]]) -> Shape {
    let settings = WaveSettings {
        coherence: SIGMA_C,
        ..WaveSettings::default()
    };
    let brdf = WaveBrdf::new(hf, settings).unwrap();
    let grid = LobeGrid {
        resolution: 48,
        center: [-INCIDENT[0], -INCIDENT[1]],
        half_width: 0.25,
    };
    let wi = Direction::from_xy(INCIDENT[0], INCIDENT[1]).unwrap();
    let all: Vec<Shape> = centers
        .iter()
        .map(|&c| shape(&Lobe::compute(&brdf, Optics::Wave, c, wi, 0.5, grid, &|_| {}).unwrap()))
        .collect();
    let k = all.len() as f64;
    let mean = |f: &dyn Fn(&Shape) -> f64| all.iter().map(f).sum::<f64>() / k;
    Shape {
        albedo: mean(&|s| s.albedo),
        spread: [mean(&|s| s.spread[0]), mean(&|s| s.spread[1])],
        tail_y: mean(&|s| s.tail_y),
    }
}

/// Twelve points 16 µm apart along a line over the middle of the map.
fn line(fixed: f64, horizontal: bool) -> Vec<[f64; 2]> {
    (0..12)
        .map(|k| {
            let t = 40.0 + 16.0 * k as f64;
            if horizontal {
                [t, fixed]
            } else {
                [fixed, t]
            }
        })
        .collect()
}

/// Maps (seeds) each row averages over: lobes along one line of one map
/// share its grooves (correlated over 200 µm along them), so the spread
/// between maps is what says how sure a row is.
const SEEDS: u64 = 8;

#[test]
fn periodizing_removes_most_of_what_the_seam_adds_to_the_lobe() {
    let s = SIDE as f64;
    let names = [
        "un-tiled, inside",
        "as is, seam across grooves",
        "as is, seam along grooves",
        "mirror, seam across grooves",
        "mirror, seam along grooves",
        "blend, seam across grooves",
        "blend, seam along grooves",
        "blend, window middle (across)",
    ];
    // per_map[row][seed]: the mean shape of that row's lobes on that map.
    let mut per_map = vec![Vec::new(); names.len()];
    for seed in 1..=SEEDS {
        let raw = MeasuredLike::default()
            .generate(SIDE, SIDE, 1.0, seed)
            .unwrap();
        let map = raw.fill().unwrap().level(2).unwrap();
        let hf = |m: &Measurement| m.to_heightfield().unwrap();
        let plain = hf(&map);
        let mirror = hf(&map.periodize(Periodize::Mirror).unwrap());
        let blend = hf(&map.periodize(Periodize::Blend { width: BLEND }).unwrap());
        // Away from every edge (≥ 40 µm, 6.7 σ_c), both ways round.
        let mut inside = line(100.0, true);
        inside.extend(line(156.0, false));
        // Seams across the grooves (y = 0 ≡ H) and along them (x = 0 ≡ W);
        // the mirrored map's at y = H and x = W.
        let rows = [
            mean_shape(&plain, &inside),
            mean_shape(&plain, &line(0.0, true)),
            mean_shape(&plain, &line(0.0, false)),
            mean_shape(&mirror, &line(s, true)),
            mean_shape(&mirror, &line(s, false)),
            mean_shape(&blend, &line(0.0, true)),
            mean_shape(&blend, &line(0.0, false)),
            mean_shape(&blend, &line(BLEND / 2.0, true)),
        ];
        for (k, r) in rows.into_iter().enumerate() {
            per_map[k].push(r);
        }
    }
    // Mean over maps and its standard error.
    let stat = |v: &[Shape], f: &dyn Fn(&Shape) -> f64| {
        let n = v.len() as f64;
        let m = v.iter().map(f).sum::<f64>() / n;
        let sd = (v.iter().map(|s| (f(s) - m).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
        (m, sd / n.sqrt())
    };
    println!(
        "{SIDE}² µm measured-like brushed maps (grooves along y), σ_c = {SIGMA_C} µm, λ = 0.5 µm, \
         ω_i = {INCIDENT:?}, blend {BLEND} µm; 12 lobes a map (24 inside), mean ± standard error over {SEEDS} maps"
    );
    println!(
        "| where | albedo in window | spread x | spread y | tail y > 0.06 |\n|---|---|---|---|---|"
    );
    let mut table = Vec::new();
    for (name, v) in names.iter().zip(&per_map) {
        let a = stat(v, &|s| s.albedo);
        let x = stat(v, &|s| s.spread[0]);
        let y = stat(v, &|s| s.spread[1]);
        let t = stat(v, &|s| s.tail_y);
        println!(
            "| {name} | {:.3} ± {:.3} | {:.4} ± {:.4} | {:.4} ± {:.4} | {:.4} ± {:.4} |",
            a.0, a.1, x.0, x.1, y.0, y.1, t.0, t.1
        );
        table.push((*name, t.0));
    }
    let tail = |name: &str| table.iter().find(|(n, _)| *n == name).unwrap().1;
    let (inside, seam) = (tail("un-tiled, inside"), tail("as is, seam across grooves"));
    // The seam throws light far out along y that the surface does not ...
    assert!(seam > 1.5 * inside, "seam tail {seam} vs inside {inside}");
    // ... and mirroring or blending leaves at most a quarter more than inside.
    for name in ["mirror, seam across grooves", "blend, seam across grooves"] {
        let t = tail(name);
        assert!(t < 1.25 * inside, "{name}: tail {t} vs inside {inside}");
    }
}
