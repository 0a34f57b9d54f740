//! Cross-checks against independent readers and metrology from PyPI:
//! surfalize (X3P, ISO 25178 parameters, polynomial levelling) and gsffile
//! (GSF). `.ci/run` installs them (`.ci/requirements.txt`) and sets
//! WAVEGLINT_CI=1, under which a missing package fails these tests; without
//! it they print a notice and pass, so that `cargo test --release` works on
//! a machine without them.

use std::path::Path;
use std::process::Command;

use waveglint::heightfield::{Brushed, Isotropic, MeasuredLike, Measurement};

/// Runs `script` with `python3 -c` and the given arguments; its stdout.
/// `None` (after a notice) when python3 cannot import surfalize and gsffile
/// and WAVEGLINT_CI is not 1.
fn python(script: &str, args: &[&Path]) -> Option<String> {
    // Looked up, not imported: importing surfalize takes seconds.
    let probe = Command::new("python3")
        .args([
            "-c",
            "import importlib.util as u, sys\n\
             missing = [m for m in ('surfalize', 'gsffile', 'numpy') if u.find_spec(m) is None]\n\
             sys.exit('missing ' + ', '.join(missing) if missing else 0)",
        ])
        .output();
    let why = match &probe {
        Ok(o) if o.status.success() => None,
        Ok(o) => Some(String::from_utf8_lossy(&o.stderr).trim().to_string()),
        Err(e) => Some(format!("python3 does not run: {e}")),
    };
    if let Some(why) = why {
        let why = why.lines().last().unwrap_or("").to_string();
        if std::env::var("WAVEGLINT_CI").as_deref() == Ok("1") {
            panic!("WAVEGLINT_CI=1, but python3 cannot import surfalize and gsffile: {why}");
        }
        eprintln!(
            "NOTICE: skipped: python3 with surfalize and gsffile is needed for this cross-check \
             (python3 -m pip install -r .ci/requirements.txt): {why}"
        );
        return None;
    }
    let out = Command::new("python3")
        .arg("-c")
        .arg(script)
        .args(args)
        .output()
        .expect("python3 runs");
    assert!(
        out.status.success(),
        "python failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    Some(String::from_utf8(out.stdout).unwrap())
}

/// Python's printout of a grid: "nx ny step_x step_y" then one value a line.
const PRINT_GRID: &str = r#"
def print_grid(data, step_x, step_y):
    ny, nx = data.shape
    print(nx, ny, repr(float(step_x)), repr(float(step_y)))
    for v in data.ravel():
        print(repr(float(v)))
"#;

/// (width, height, [dx, dy], values) from [`PRINT_GRID`]'s output.
fn parse_grid(text: &str) -> (usize, usize, [f64; 2], Vec<f64>) {
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split_whitespace().collect();
    let n = |i: usize| head[i].parse::<usize>().unwrap();
    let f = |i: usize| head[i].parse::<f64>().unwrap();
    let values = lines.map(|l| l.trim().parse::<f64>().unwrap()).collect();
    (n(0), n(1), [f(2), f(3)], values)
}

/// Heights agree to `rel` of the largest |z|, and are invalid at the same points.
fn same_heights(ours: &[f64], theirs: &[f64], rel: f64) {
    assert_eq!(ours.len(), theirs.len());
    let scale = ours
        .iter()
        .filter(|v| !v.is_nan())
        .fold(0.0f64, |a, v| a.max(v.abs()));
    for (i, (a, b)) in ours.iter().zip(theirs).enumerate() {
        assert_eq!(a.is_nan(), b.is_nan(), "point {i}: {a} vs {b}");
        if !a.is_nan() {
            assert!((a - b).abs() <= rel * scale, "point {i}: {a} vs {b}");
        }
    }
}

/// A measured-like map on rectangular points, with invalid ones.
fn sample() -> Measurement {
    let m = MeasuredLike::default().generate(48, 40, 0.5, 9).unwrap();
    let data = m.data().to_vec();
    Measurement::new(48, 40, [0.5, 0.75], data)
        .unwrap()
        .with_origin(m.origin())
}

#[test]
fn x3p_we_write_is_read_by_surfalize() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("ours.x3p");
    let m = sample();
    assert!(m.invalid_count() > 0);
    m.save(&path).unwrap();
    let script = format!(
        "{PRINT_GRID}
import sys
from surfalize import Surface
s = Surface.load(sys.argv[1])
print_grid(s.data, s.step_x, s.step_y)"
    );
    let Some(out) = python(&script, &[&path]) else {
        return;
    };
    let (w, h, spacing, values) = parse_grid(&out);
    assert_eq!((w, h), (48, 40));
    assert!(
        (spacing[0] - 0.5).abs() < 1e-12 && (spacing[1] - 0.75).abs() < 1e-12,
        "{spacing:?}"
    );
    same_heights(m.data(), &values, 1e-12);
}

#[test]
fn x3p_surfalize_writes_is_read_by_us() {
    let dir = tempfile::tempdir().unwrap();
    let paths = ["D", "F"].map(|t| dir.path().join(format!("theirs_{t}.x3p")));
    let script = format!(
        "{PRINT_GRID}
import sys
import numpy as np
from surfalize import Surface
rng = np.random.default_rng(3)
data = rng.normal(0.0, 0.2, (30, 45)) + np.linspace(0, 1, 45)[None, :]
data[4, 7] = np.nan
data[20, 0:5] = np.nan
Surface(data, 0.8, 1.1).save(sys.argv[1], dtype='D')
print_grid(data, 0.8, 1.1)
single = data.astype(np.float32).astype(np.float64)
Surface(single, 0.8, 1.1).save(sys.argv[2], dtype='F')
print_grid(single, 0.8, 1.1)"
    );
    let Some(out) = python(&script, &[&paths[0], &paths[1]]) else {
        return;
    };
    let lines: Vec<&str> = out.lines().collect();
    let half = lines.len() / 2;
    for (k, dtype) in ["D", "F"].into_iter().enumerate() {
        let (w, h, spacing, values) = parse_grid(&lines[k * half..(k + 1) * half].join("\n"));
        let m = Measurement::load(&paths[k]).unwrap();
        assert_eq!((m.width(), m.height()), (w, h));
        assert_eq!(m.spacing(), spacing, "{dtype}");
        assert_eq!(m.invalid_count(), 6);
        same_heights(m.data(), &values, if dtype == "D" { 1e-15 } else { 1e-7 });
    }
}

#[test]
fn gsf_both_ways_with_gsffile() {
    let dir = tempfile::tempdir().unwrap();
    let ours = dir.path().join("ours.gsf");
    let theirs = dir.path().join("theirs.gsf");
    let m = sample();
    m.save(&ours).unwrap();
    let script = format!(
        "{PRINT_GRID}
import sys
import numpy as np
from gsffile import read_gsf, write_gsf
data, meta = read_gsf(sys.argv[1])
assert meta['XYUnits'] == 'm' and meta['ZUnits'] == 'm', meta
print_grid(data.astype(np.float64) * 1e6, meta['XReal'] * 1e6 / data.shape[1], meta['YReal'] * 1e6 / data.shape[0])
print(repr(meta['XOffset'] * 1e6), repr(meta['YOffset'] * 1e6))
rng = np.random.default_rng(5)
mine = (rng.normal(0.0, 3e-7, (20, 33))).astype(np.float32)
mine[3, 3] = np.nan
write_gsf(sys.argv[2], mine, {{'XReal': 33 * 0.4e-6, 'YReal': 20 * 0.9e-6, 'XOffset': 5e-6, 'XYUnits': 'm', 'ZUnits': 'm'}})
print_grid(mine.astype(np.float64) * 1e6, 0.4, 0.9)"
    );
    let Some(out) = python(&script, &[&ours, &theirs]) else {
        return;
    };
    let split = 1 + 48 * 40;
    let lines: Vec<&str> = out.lines().collect();
    let (w, h, spacing, values) = parse_grid(&lines[..split].join("\n"));
    assert_eq!((w, h), (48, 40));
    assert!(
        (spacing[0] - 0.5).abs() < 1e-9 && (spacing[1] - 0.75).abs() < 1e-9,
        "{spacing:?}"
    );
    same_heights(m.data(), &values, 1e-6);
    let offsets: Vec<f64> = lines[split]
        .split_whitespace()
        .map(|t| t.parse().unwrap())
        .collect();
    assert!(
        (offsets[0] - 12.5).abs() < 1e-9 && (offsets[1] + 40.0).abs() < 1e-9,
        "{offsets:?}"
    );

    let (w, h, spacing, values) = parse_grid(&lines[split + 1..].join("\n"));
    let back = Measurement::load(&theirs).unwrap();
    assert_eq!((back.width(), back.height()), (w, h));
    assert!(
        (back.spacing()[0] - spacing[0]).abs() < 1e-12,
        "{:?}",
        back.spacing()
    );
    assert!(
        (back.spacing()[1] - spacing[1]).abs() < 1e-12,
        "{:?}",
        back.spacing()
    );
    assert_eq!(back.origin(), [5.0, 0.0]);
    same_heights(back.data(), &values, 1e-12);
}

/// surfalize's [Sa, Sq, Ssk, Sku, Sp, Sv, Sz, Sdq, Sdr, Sal, Str] of each
/// file, one line each.
const SURFALIZE_PARAMETERS: &str = "
import sys, warnings
warnings.simplefilter('ignore')
from surfalize import Surface
names = ['Sa', 'Sq', 'Ssk', 'Sku', 'Sp', 'Sv', 'Sz', 'Sdq', 'Sdr', 'Sal', 'Str']
for path in sys.argv[1:]:
    s = Surface.load(path)
    print(' '.join(repr(float(getattr(s, n)())) for n in names))";

/// Ours, in the same order.
fn our_parameters(m: &Measurement) -> [f64; 11] {
    let p = m.areal_parameters().unwrap();
    let nan = f64::NAN;
    [
        p.sa,
        p.sq,
        p.ssk,
        p.sku,
        p.sp,
        p.sv,
        p.sz,
        p.sdq,
        p.sdr,
        p.sal.unwrap_or(nan),
        p.str.unwrap_or(nan),
    ]
}

#[test]
fn iso_parameters_agree_with_surfalize() {
    let dir = tempfile::tempdir().unwrap();
    let names = [
        "Sa", "Sq", "Ssk", "Sku", "Sp", "Sv", "Sz", "Sdq", "Sdr", "Sal", "Str",
    ];
    let iso = Isotropic {
        rms_height: 0.2,
        correlation: 6.0,
    }
    .generate(160, 120, 0.5, 2)
    .unwrap();
    // Brushed at 30°, cut so that it does not tile, on rectangular points.
    let brushed = Brushed {
        length_along: 40.0,
        length_across: 3.0,
        direction_deg: 30.0,
        ..Brushed::default()
    }
    .generate(200, 160, 1.0, 4)
    .unwrap();
    let cut = Measurement::from_heightfield(&brushed)
        .crop(20, 10, 150, 120)
        .unwrap();
    let rect = Measurement::new(150, 120, [1.0, 0.6], cut.data().to_vec()).unwrap();
    let surfaces = [
        ("isotropic", Measurement::from_heightfield(&iso)),
        ("brushed", rect),
    ];
    let paths: Vec<_> = surfaces
        .iter()
        .map(|(name, m)| {
            let path = dir.path().join(format!("{name}.x3p"));
            m.save(&path).unwrap();
            path
        })
        .collect();
    let refs: Vec<&Path> = paths.iter().map(|p| p.as_path()).collect();
    let Some(out) = python(SURFALIZE_PARAMETERS, &refs) else {
        return;
    };
    for ((name, m), line) in surfaces.iter().zip(out.lines()) {
        let theirs: Vec<f64> = line
            .split_whitespace()
            .map(|t| t.parse().unwrap())
            .collect();
        let ours = our_parameters(m);
        for (i, n) in names.iter().enumerate() {
            let (a, b) = (ours[i], theirs[i]);
            // Same formulas: rounding only (measured ≤ 1e-13). Sal and Str
            // are found along rays in the autocorrelation function by two
            // different interpolations (ours bilinear at 720 directions,
            // surfalize's cubic towards each boundary pixel): measured within
            // 1%, allowed 2%.
            let tol = if i >= 9 { 0.02 } else { 1e-9 };
            assert!(
                (a - b).abs() <= tol * b.abs() || (a.is_nan() && b.is_nan()),
                "{name} {n}: ours {a}, surfalize {b}"
            );
        }
        eprintln!("{name}: ours {ours:?}\n{name}: surfalize {theirs:?}");
    }
}

#[test]
fn levelling_agrees_with_surfalize_detrend() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("raw.x3p");
    let m = sample();
    m.save(&path).unwrap();
    let script = format!(
        "{PRINT_GRID}
import sys
from surfalize import Surface
s = Surface.load(sys.argv[1]).detrend_polynomial(degree=3)
print_grid(s.data, s.step_x, s.step_y)"
    );
    let Some(out) = python(&script, &[&path]) else {
        return;
    };
    let (_, _, _, values) = parse_grid(&out);
    same_heights(m.level(3).unwrap().data(), &values, 1e-9);
}
