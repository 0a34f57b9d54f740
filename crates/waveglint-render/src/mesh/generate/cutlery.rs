//! A fork, a spoon and a knife (the paper's Cutlery, §6.2, Fig. 1) as bent
//! sheets ([`Sheet`]): each lies along +x from its tip (x = 0) to the end of
//! its handle, across y, its flat part (tines, bowl, blade) in the plane
//! z = 0 and its handle rising in +z.
//!
//! Touches nothing but the meshes it builds.
//!
//! The outlines and bends are drawn by hand (dimensions of ordinary table
//! cutlery, metres). The spoon's bowl is flat across: a doubly curved bowl
//! is not developable, and these sheets keep their uv lengths exact.

use super::sheet::Sheet;
use crate::error::Result;
use crate::shape::TriangleMesh;

/// Which piece.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Piece {
    Fork,
    Spoon,
    Knife,
}

impl Piece {
    /// Every piece.
    pub const ALL: [Piece; 3] = [Piece::Fork, Piece::Spoon, Piece::Knife];

    /// Its name, as in file names.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Piece::Fork => "fork",
            Piece::Spoon => "spoon",
            Piece::Knife => "knife",
        }
    }

    /// The piece's outline, bend and thickness.
    #[must_use]
    pub fn sheet(self) -> Sheet {
        match self {
            Piece::Fork => fork(),
            Piece::Spoon => spoon(),
            Piece::Knife => knife(),
        }
    }

    /// The piece's mesh.
    ///
    /// # Errors
    /// None for these fixed outlines; the [`Sheet`]'s checks stay on.
    pub fn mesh(self) -> Result<TriangleMesh> {
        self.sheet().mesh()
    }
}

/// 0 below `a`, 1 above `b`, a smooth cubic between.
fn smoothstep(a: f64, b: f64, x: f64) -> f64 {
    let t = ((x - a) / (b - a)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

fn lerp(a: f64, b: f64, t: f64) -> f64 {
    a + (b - a) * t
}

/// The factor that rounds off an end at x = `end` with radius `r` (a half
/// width times it is a circle of radius r about `end` ∓ r): √(1 − (1 − d/r)²)
/// at distance d < r from the end, else 1.
fn round(x: f64, end: f64, r: f64) -> f64 {
    let d = (end - x).abs() / r;
    if d >= 1.0 {
        1.0
    } else {
        (1.0 - (1.0 - d) * (1.0 - d)).max(0.0).sqrt()
    }
}

/// Stations every 0.5 mm from 0 to `length`, every 0.05 mm within 3 mm of
/// either end and inside each of `fine` (ranges of x).
fn stations(length: f64, fine: &[(f64, f64)]) -> Vec<f64> {
    let mut xs: Vec<f64> = Vec::new();
    // In steps of 0.05 mm, counted in integers so that no station falls a
    // rounding error short of the end.
    let mut k: u64 = 0;
    while (k as f64) * 0.000_05 < length - 0.000_025 {
        let x = k as f64 * 0.000_05;
        xs.push(x);
        let dense = x < 0.003 || x > length - 0.003 || fine.iter().any(|&(a, b)| x >= a && x < b);
        k += if dense { 1 } else { 10 };
    }
    xs.push(length);
    xs
}

/// A handle's half width: `neck` up to x0, widening linearly to `wide` at
/// x1, rounded off at `length` with radius `wide`.
fn handle(x: f64, x0: f64, x1: f64, neck: f64, wide: f64, length: f64) -> f64 {
    let w = lerp(neck, wide, ((x - x0) / (x1 - x0)).clamp(0.0, 1.0));
    w * round(x, length, wide)
}

fn fork() -> Sheet {
    const LENGTH: f64 = 0.185;
    const GAP: f64 = 0.0022;
    // The slots between the tines end in half circles at x = SLOT.
    const SLOT: f64 = 0.034;
    const TINES: usize = 4;
    let head = 0.0125;
    let tip = (2.0 * head - 3.0 * GAP) / TINES as f64 / 2.0;
    let xs = stations(LENGTH, &[(SLOT - 0.0005, SLOT + GAP)]);
    let half_width = |x: f64| {
        lerp(
            head,
            handle(x, 0.075, 0.175, 0.0035, 0.011, LENGTH),
            smoothstep(0.036, 0.072, x),
        )
    };
    // A slot of width GAP ends in a half circle centred at x = SLOT.
    let gap = |x: f64| {
        let d = (x - SLOT) / (0.5 * GAP);
        if d <= 0.0 {
            GAP
        } else if d < 1.0 && (1.0 - d * d).sqrt() > 1e-4 {
            GAP * (1.0 - d * d).sqrt()
        } else {
            // Closed (slivers under 0.2 µm closed too: no sub-µm walls).
            0.0
        }
    };
    let mut strips: Vec<Vec<(f64, f64)>> =
        (0..TINES).map(|_| Vec::with_capacity(xs.len())).collect();
    for &x in &xs {
        let (w, g) = (half_width(x), gap(x));
        let tine = (2.0 * w - 3.0 * g) / TINES as f64;
        let shrink = round(x, 0.0, tip);
        let mut lo = -w;
        for strip in &mut strips {
            let c = lo + 0.5 * tine;
            strip.push((c - 0.5 * tine * shrink, c + 0.5 * tine * shrink));
            lo = lo + tine + g;
        }
        // Where the slots have closed the strips touch exactly.
        if g == 0.0 && shrink == 1.0 {
            let mut lo = -w;
            for strip in &mut strips {
                let hi = lo + tine;
                *strip.last_mut().expect("pushed above") = (lo, hi);
                lo = hi;
            }
        }
    }
    let angles = xs
        .iter()
        .map(|&x| 0.25 * smoothstep(0.05, 0.085, x) - 0.18 * smoothstep(0.10, 0.15, x))
        .collect();
    Sheet {
        xs,
        strips,
        angles,
        thickness: 0.002,
    }
}

fn spoon() -> Sheet {
    const LENGTH: f64 = 0.180;
    let xs = stations(LENGTH, &[]);
    let bowl = |x: f64| {
        let t = (x - 0.034) / 0.034;
        0.020 * (1.0 - t * t).max(0.0).sqrt()
    };
    let half_width = |x: f64| {
        lerp(
            bowl(x),
            handle(x, 0.075, 0.17, 0.0035, 0.011, LENGTH),
            smoothstep(0.042, 0.070, x),
        )
    };
    let strip = xs
        .iter()
        .map(|&x| (-half_width(x), half_width(x)))
        .collect();
    let angles = xs
        .iter()
        .map(|&x| 0.28 * smoothstep(0.055, 0.085, x) - 0.20 * smoothstep(0.10, 0.15, x))
        .collect();
    Sheet {
        xs,
        strips: vec![strip],
        angles,
        thickness: 0.002,
    }
}

fn knife() -> Sheet {
    const LENGTH: f64 = 0.215;
    let xs = stations(LENGTH, &[]);
    let edges = |x: f64| {
        // The blade: a straight back at +9 mm curving down to the tip, the
        // edge sweeping out to −7 mm.
        let back = 0.009 * (1.0 - (1.0 - (x / 0.035).min(1.0)).powi(2));
        let edge = -0.007 * (1.0 - (1.0 - (x / 0.05).min(1.0)).powi(2));
        // The handle: 15 mm wide about y = 1.5 mm, its end rounded.
        let t = smoothstep(0.09, 0.105, x);
        let (c, w) = (0.0015, 0.0075);
        let r = round(x, LENGTH, w);
        let lo = lerp(edge, c - w * r, t);
        let hi = lerp(back, c + w * r, t);
        (lo, hi.max(lo))
    };
    let strip = xs.iter().map(|&x| edges(x)).collect();
    let angles = xs
        .iter()
        .map(|&x| 0.12 * smoothstep(0.09, 0.12, x) - 0.10 * smoothstep(0.13, 0.17, x))
        .collect();
    Sheet {
        xs,
        strips: vec![strip],
        angles,
        thickness: 0.0025,
    }
}
