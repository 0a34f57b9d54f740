//! The command-line contract (docs/architecture.md and the README), through the real binary.

use std::path::{Path, PathBuf};

mod common;
use common::{fails, generate, p, read_rgb_exr, stderr, stdout, waveglint};

/// A small isotropic heightfield in `dir`.
fn surface(dir: &Path) -> String {
    let f = p(dir, "hf.exr");
    generate(&["isotropic", "--size", "96x80", "--out", &f, "--seed", "3"]);
    f
}

#[test]
fn generate_info_preview_lobe_eval_work_together() {
    let dir = tempfile::tempdir().unwrap();
    let hf = surface(dir.path());
    let info = waveglint(&["heightfield", "info", &hf]);
    assert!(info.status.success(), "{}", stderr(&info));
    assert!(stdout(&info).contains("96"), "info: {}", stdout(&info));
    let prev = p(dir.path(), "prev.png");
    assert!(waveglint(&["heightfield", "preview", &hf, "--out", &prev])
        .status
        .success());
    assert!(Path::new(&prev).exists());

    let (exr, png) = (p(dir.path(), "l.exr"), p(dir.path(), "l.png"));
    // Negative values in both spellings.
    let o = waveglint(&[
        "lobe",
        "--heightfield",
        &hf,
        "--center=-10,20",
        "--incident",
        "-0.3,0.2",
        "--out",
        &exr,
        "--png",
        &png,
        "--resolution",
        "24",
    ]);
    assert!(o.status.success(), "lobe failed: {}", stderr(&o));
    assert!(Path::new(&exr).exists() && Path::new(&png).exists());

    let o = waveglint(&[
        "eval",
        "--heightfield",
        &hf,
        "--center",
        "-10,20",
        "--incident=-0.3,0.2",
        "--outgoing",
        "0.3,-0.2",
        "--outgoing=0.25,-0.2",
        "--optics",
        "brute",
    ]);
    assert!(o.status.success(), "eval failed: {}", stderr(&o));
    let values: Vec<f64> = stdout(&o)
        .lines()
        .map(|l| l.trim().parse().unwrap())
        .collect();
    assert_eq!(values.len(), 2);
    assert!(
        values.iter().all(|v| v.is_finite() && *v > 0.0),
        "{values:?}"
    );

    // eval agrees with the lobe pixel it shares a direction with: the lobe EXR
    // holds f_r in its R channel at column j ↔ ω_o.x = (j + 0.5)·2/N − 1.
    let o = waveglint(&[
        "eval",
        "--heightfield",
        &hf,
        "--center",
        "-10,20",
        "--incident",
        "-0.3,0.2",
        "--outgoing",
        &format!(
            "{},{}",
            (13.5f64) * 2.0 / 24.0 - 1.0,
            (10.5f64) * 2.0 / 24.0 - 1.0
        ),
    ]);
    let v: f64 = stdout(&o).trim().parse().unwrap();
    let img = exr::prelude::read_first_rgba_layer_from_file(
        &exr,
        |res, _| vec![0f32; res.width() * res.height()],
        |px: &mut Vec<f32>, pos, (r, _g, _b, _a): (f32, f32, f32, f32)| {
            px[pos.y() * 24 + pos.x()] = r
        },
    )
    .unwrap();
    let pixel = img.layer_data.channel_data.pixels[10 * 24 + 13] as f64;
    assert!(
        (pixel - v).abs() <= 1e-5 * v.abs().max(1e-30),
        "lobe pixel {pixel} vs eval {v}"
    );
}

#[test]
fn bad_arguments_are_usage_errors() {
    let dir = tempfile::tempdir().unwrap();
    let hf = surface(dir.path());
    let out = p(dir.path(), "out.exr");
    let base = |extra: &[&str]| -> Vec<String> {
        let mut v: Vec<String> = [
            "lobe",
            "--heightfield",
            &hf,
            "--incident",
            "0.1,0.1",
            "--out",
            &out,
            "--resolution",
            "8",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        v.extend(extra.iter().map(|s| s.to_string()));
        v
    };
    let cases: &[(&[&str], &str)] = &[
        (&["--wavelength", "0"], "positive"),
        (&["--wavelength", "-0.5"], "positive"),
        (&["--coherence", "0"], "positive"),
        (&["--model", "phong"], "unknown model"),
        (&["--optics", "rays"], "unknown optics"),
        (&["--wavelength", "abc"], "not a number"),
        (&["--resolution", "0"], "resolution"),
        (&["--texel", "nan"], "not a texel size"),
        (&["--center", "1;2"], "X,Y"),
    ];
    for (extra, needle) in cases {
        let args = base(extra);
        let args: Vec<&str> = args.iter().map(|s| s.as_str()).collect();
        fails(&args, 2, needle, Some(&out));
    }
    fails(
        &[
            "lobe",
            "--heightfield",
            &hf,
            "--incident",
            "0.9,0.9",
            "--out",
            &out,
        ],
        2,
        "unit disc",
        Some(&out),
    );
    fails(
        &[
            "lobe",
            "--heightfield",
            &hf,
            "--incident",
            "0.1,0.1",
            "--out",
            &p(dir.path(), "x.txt"),
        ],
        2,
        ".exr",
        None,
    );
    fails(
        &[
            "eval",
            "--heightfield",
            &hf,
            "--incident",
            "0,0",
            "--outgoing",
            "1.2,0",
        ],
        2,
        "unit disc",
        None,
    );
    let g = p(dir.path(), "g.exr");
    fails(
        &[
            "heightfield",
            "generate",
            "isotropic",
            "--size",
            "0",
            "--out",
            &g,
        ],
        2,
        "size",
        Some(&g),
    );
    fails(
        &[
            "heightfield",
            "generate",
            "isotropic",
            "--size",
            "8",
            "--rms-height",
            "-1",
            "--out",
            &g,
        ],
        2,
        "positive",
        Some(&g),
    );
    fails(&["lobe", "--frobnicate"], 2, "frobnicate", None);
}

#[test]
fn bad_files_are_run_time_errors() {
    let dir = tempfile::tempdir().unwrap();
    let out = p(dir.path(), "out.exr");
    let missing = p(dir.path(), "missing.exr");
    fails(
        &[
            "lobe",
            "--heightfield",
            &missing,
            "--incident",
            "0,0",
            "--out",
            &out,
        ],
        1,
        "missing.exr",
        Some(&out),
    );

    let corrupt = dir.path().join("corrupt.exr");
    std::fs::write(&corrupt, b"this is not an EXR file at all").unwrap();
    let corrupt = corrupt.to_string_lossy().into_owned();
    fails(
        &[
            "lobe",
            "--heightfield",
            &corrupt,
            "--incident",
            "0,0",
            "--out",
            &out,
        ],
        1,
        "corrupt.exr",
        Some(&out),
    );
    fails(&["heightfield", "info", &corrupt], 1, "corrupt.exr", None);

    // A .npy of f32 heights with one NaN.
    let nan = dir.path().join("nan.npy");
    let header = "{'descr': '<f4', 'fortran_order': False, 'shape': (4, 4), }";
    let mut h = header.to_string();
    while !(10 + h.len() + 1).is_multiple_of(64) {
        h.push(' ');
    }
    h.push('\n');
    let mut bytes = b"\x93NUMPY\x01\x00".to_vec();
    bytes.extend_from_slice(&(h.len() as u16).to_le_bytes());
    bytes.extend_from_slice(h.as_bytes());
    for k in 0..16 {
        let v = if k == 5 { f32::NAN } else { 0.1 * k as f32 };
        bytes.extend_from_slice(&v.to_le_bytes());
    }
    std::fs::write(&nan, bytes).unwrap();
    let nan = nan.to_string_lossy().into_owned();
    fails(
        &[
            "lobe",
            "--heightfield",
            &nan,
            "--incident",
            "0,0",
            "--out",
            &out,
        ],
        1,
        "nan",
        Some(&out),
    );
    let prev = p(dir.path(), "prev.png");
    fails(
        &["heightfield", "preview", &nan, "--out", &prev],
        1,
        "nan",
        Some(&prev),
    );

    // An output folder that does not exist: a usage error found while the
    // flags are read, before any work; nothing written.
    let hf = surface(dir.path());
    let nowhere = p(&dir.path().join("no/such/dir"), "l.exr");
    fails(
        &[
            "lobe",
            "--heightfield",
            &hf,
            "--incident",
            "0,0",
            "--out",
            &nowhere,
            "--resolution",
            "4",
        ],
        2,
        "does not exist",
        None,
    );
}

#[test]
fn demo_writes_what_it_promises() {
    let dir = tempfile::tempdir().unwrap();
    let out: PathBuf = dir.path().join("demo");
    let o = waveglint(&[
        "demo",
        "--out",
        &out.to_string_lossy(),
        "--size",
        "128",
        "--patch-size",
        "128",
        "--resolution",
        "32",
        "--width",
        "16",
        "--spp",
        "1",
        "--scene-width",
        "16",
    ]);
    assert!(o.status.success(), "demo failed: {}", stderr(&o));
    for f in [
        "patch-isotropic-spectral.png",
        "patch-brushed-single.png",
        "patch-scratched-geometric.png",
        "index.html",
        "isotropic.png",
        "brushed.png",
        "scratched.png",
        "isotropic-lobe.png",
        "brushed-lobe.png",
        "scratched-lobe.png",
        "isotropic-lobe-fft.png",
        "cutlery-wave.png",
        "cutlery-geometric.png",
        "laptop-wave.png",
        "laptop-geometric.png",
        "tumbler-wave.png",
        "tumbler-geometric.png",
        "tumbler-anim/animation.png",
    ] {
        assert!(out.join(f).exists(), "demo did not write {f}");
        assert!(stdout(&o).contains(f), "demo does not say where {f} is");
    }
    // Every image the page shows exists.
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    let srcs: Vec<&str> = html
        .split("src=\"")
        .skip(1)
        .filter_map(|rest| rest.split('"').next())
        .collect();
    assert!(srcs.len() >= 20, "{srcs:?}");
    for src in srcs {
        assert!(
            out.join(src).exists(),
            "index.html shows {src}, which is not there"
        );
    }
}

#[test]
fn figures_writes_a_page_whose_images_exist() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("fig");
    let o = waveglint(&[
        "figures",
        "--out",
        &out.to_string_lossy(),
        "--size",
        "128",
        "--resolution",
        "24",
    ]);
    assert!(o.status.success(), "figures failed: {}", stderr(&o));
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    let images: Vec<&str> = html
        .split("src=\"")
        .skip(1)
        .map(|s| s.split('"').next().unwrap())
        .collect();
    assert!(
        images.len() >= 20,
        "only {} images on the page",
        images.len()
    );
    for f in images {
        assert!(
            out.join(f).exists(),
            "index.html shows {f}, which is missing"
        );
    }
    for needle in [
        "Fig. 9",
        "Fig. 10",
        "Fig. 11",
        "wavelength sweep",
        "relative L2",
    ] {
        assert!(html.contains(needle), "index.html lacks '{needle}'");
    }
}

#[test]
fn spectral_and_geometric_evaluators_through_the_cli() {
    let dir = tempfile::tempdir().unwrap();
    let hf = surface(dir.path());
    let o = waveglint(&[
        "eval",
        "--heightfield",
        &hf,
        "--incident",
        "0.2,0.1",
        "--outgoing=-0.2,-0.1",
        "--spectral",
        "--samples",
        "5",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    let (header, rest) = out.split_once('\n').unwrap();
    let values: Vec<f64> = rest
        .split_whitespace()
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(values.len(), 5, "{out}");
    // The header names the 5 wavelengths: midpoints in 1/λ of 5 bins over
    // [0.36, 0.83] µm.
    let lambdas: Vec<f64> = header
        .strip_prefix("# wavelengths (µm): ")
        .unwrap_or_else(|| panic!("no wavelength header: {out}"))
        .split_whitespace()
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(lambdas.len(), 5, "{header}");
    for (j, l) in lambdas.iter().enumerate() {
        let expected = 1.0 / (1.0 / 0.36 - (1.0 / 0.36 - 1.0 / 0.83) * (j as f64 + 0.5) / 5.0);
        assert!((l - expected).abs() < 1e-6, "{j}: {l} vs {expected}");
    }
    for optics in ["geometric", "binning"] {
        let out = p(dir.path(), &format!("{optics}.exr"));
        let o = waveglint(&[
            "lobe",
            "--heightfield",
            &hf,
            "--incident",
            "0.2,0.1",
            "--out",
            &out,
            "--optics",
            optics,
            "--resolution",
            "16",
        ]);
        assert!(o.status.success(), "{optics}: {}", stderr(&o));
        assert!(Path::new(&out).exists());
    }
    let o = waveglint(&[
        "eval",
        "--heightfield",
        &hf,
        "--incident",
        "0.2,0.1",
        "--outgoing=-0.2,-0.1",
        "--optics",
        "geometric",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    fails(
        &[
            "lobe",
            "--heightfield",
            &hf,
            "--incident",
            "0,0",
            "--out",
            &p(dir.path(), "s.exr"),
            "--spectral",
            "--samples",
            "0",
        ],
        2,
        "sample count",
        None,
    );
    fails(
        &[
            "lobe",
            "--heightfield",
            &hf,
            "--incident",
            "0,0",
            "--out",
            &p(dir.path(), "s.exr"),
            "--spectral",
            "--wavelength",
            "0.5",
        ],
        2,
        "wavelength",
        None,
    );
}

/// `--spacing` picks the spectral bins: the K values `eval --spectral` prints
/// are f_r at the bins' 1/λ midpoints (wavenumber, the default) or λ
/// midpoints (wavelength, the paper's); anything else is a usage error.
#[test]
fn spectral_bin_spacing_through_the_cli() {
    let dir = tempfile::tempdir().unwrap();
    let hf = surface(dir.path());
    let eval = |extra: &[&str]| -> Vec<f64> {
        let mut args = vec![
            "eval",
            "--heightfield",
            &hf,
            "--incident",
            "0.2,0.1",
            "--outgoing=-0.2,-0.1",
        ];
        args.extend_from_slice(extra);
        let o = waveglint(&args);
        assert!(o.status.success(), "{extra:?}: {}", stderr(&o));
        stdout(&o)
            .lines()
            .filter(|l| !l.starts_with('#'))
            .flat_map(str::split_whitespace)
            .map(|v| v.parse().unwrap())
            .collect()
    };
    let k = 3;
    let (lo, hi) = (0.36f64, 0.83f64);
    let by_lambda: Vec<f64> = (0..k)
        .map(|j| lo + (hi - lo) * (j as f64 + 0.5) / k as f64)
        .collect();
    let by_wavenumber: Vec<f64> = (0..k)
        .map(|j| 1.0 / (1.0 / lo - (1.0 / lo - 1.0 / hi) * (j as f64 + 0.5) / k as f64))
        .collect();
    let spectral = |spacing: Option<&str>| {
        let mut extra = vec!["--spectral", "--samples", "3"];
        if let Some(s) = spacing {
            extra.extend(["--spacing", s]);
        }
        eval(&extra)
    };
    let default = spectral(None);
    for (spacing, lambdas) in [("wavenumber", &by_wavenumber), ("wavelength", &by_lambda)] {
        let values = spectral(Some(spacing));
        assert_eq!(values.len(), k, "{spacing}: {values:?}");
        if spacing == "wavenumber" {
            assert_eq!(values, default, "the default spacing is wavenumber");
        }
        for (&l, &v) in lambdas.iter().zip(&values) {
            let single = eval(&["--wavelength", &format!("{l:.17}")]);
            let rel = (v - single[0]).abs() / single[0].abs();
            assert!(
                v > 0.0 && rel <= 1e-4,
                "{spacing}, λ = {l}: spectral {v:e}, single {:e}",
                single[0]
            );
        }
    }
    let lobe = |extra: &[&str]| -> Vec<String> {
        let mut v: Vec<String> = [
            "lobe",
            "--heightfield",
            &hf,
            "--incident",
            "0,0",
            "--out",
            &p(dir.path(), "s.exr"),
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        v.extend(extra.iter().map(|s| s.to_string()));
        v
    };
    for bad in ["lambda", "Wave", "", "equal"] {
        let args = lobe(&["--spectral", "--spacing", bad]);
        let args: Vec<&str> = args.iter().map(|s| s.as_str()).collect();
        fails(&args, 2, "expected wavenumber or wavelength", None);
    }
    let args = lobe(&["--spacing", "wavelength"]);
    let args: Vec<&str> = args.iter().map(|s| s.as_str()).collect();
    fails(&args, 2, "required", None);
}

#[test]
fn envmap_studio_writes_a_latlong_map() {
    let dir = tempfile::tempdir().unwrap();
    let out = p(dir.path(), "studio.exr");
    let o = waveglint(&["envmap", "studio", "--out", &out, "--width", "64"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (w, h, px) = read_rgb_exr(&out);
    assert_eq!((w, h), (64, 32));
    assert!(px
        .iter()
        .all(|p| p[0] == p[1] && p[1] == p[2] && p[0] > 0.0));
    fails(
        &["envmap", "studio", "--out", &out, "--width", "33"],
        2,
        "even",
        None,
    );
}

/// `--kernel curvature` changes the BRDF (an `eval` value) without changing
/// its scale, a curvature lobe takes the pruned evaluator by default; an
/// unknown kernel is a usage error, a grid lobe of curvature kernels (as of
/// a model the grid cannot take) a run-time one.
#[test]
fn curvature_kernels_through_the_cli() {
    let dir = tempfile::tempdir().unwrap();
    let hf = surface(dir.path());
    let eval = |kernel: &str| -> f64 {
        let o = waveglint(&[
            "eval",
            "--heightfield",
            &hf,
            "--incident",
            "0.2,0.1",
            "--outgoing=-0.2,-0.1",
            "--kernel",
            kernel,
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        stdout(&o).trim().parse().unwrap()
    };
    let (linear, curved) = (eval("linear"), eval("curvature"));
    assert!(linear > 0.0 && curved > 0.0 && curved != linear);
    assert!((curved / linear - 1.0).abs() < 0.5, "{linear} vs {curved}");
    let out = p(dir.path(), "c.exr");
    let lobe = |extra: &[&str]| {
        let mut args = vec![
            "lobe",
            "--heightfield",
            &hf,
            "--incident",
            "0.2,0.1",
            "--out",
            &out,
        ];
        args.extend(["--resolution", "16", "--kernel", "curvature"]);
        args.extend(extra);
        args.iter().map(|s| s.to_string()).collect::<Vec<_>>()
    };
    let o = waveglint(&lobe(&[]).iter().map(String::as_str).collect::<Vec<_>>());
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(Path::new(&out).exists());
    std::fs::remove_file(&out).unwrap();
    let grid = lobe(&["--optics", "grid"]);
    // Two flags that do not go together: a usage error.
    fails(
        &grid.iter().map(String::as_str).collect::<Vec<_>>(),
        2,
        "linear kernels",
        Some(&out),
    );
    let bad = [
        "eval",
        "--heightfield",
        &hf,
        "--incident",
        "0,0",
        "--outgoing",
        "0,0",
    ];
    let mut bad = bad.to_vec();
    bad.extend(["--kernel", "cubic"]);
    fails(&bad, 2, "unknown kernel", None);
}

/// `--subdivide auto` prints its plan (kernels, cut, prediction) and gives
/// the BRDF of that plan: the same value as asking for it by hand; a target
/// out of range is a usage error.
#[test]
fn automatic_subdivision_through_the_cli() {
    let dir = tempfile::tempdir().unwrap();
    let hf = surface(dir.path());
    let eval = |extra: &[&str]| {
        let mut args = vec![
            "eval",
            "--heightfield",
            &hf,
            "--incident",
            "0.2,0.1",
            "--outgoing=-0.2,-0.1",
        ];
        args.extend(extra);
        waveglint(&args)
    };
    let o = eval(&["--subdivide", "auto", "--accuracy", "3"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let err = stderr(&o);
    let line = err
        .lines()
        .find(|l| l.starts_with("--subdivide auto: "))
        .expect(&err);
    // "--subdivide auto: N×N linear kernels a texel, position cut Cσ_c; predicted …"
    let n: String = line["--subdivide auto: ".len()..]
        .chars()
        .take_while(char::is_ascii_digit)
        .collect();
    let cut = line
        .split("position cut ")
        .nth(1)
        .unwrap()
        .split('σ')
        .next()
        .unwrap();
    assert!(
        line.contains("predicted") && line.contains("target 3%"),
        "{line}"
    );
    let auto: f64 = stdout(&o).trim().parse().unwrap();
    // At 3% this smooth surface keeps the paper's cut, so asking for that
    // subdivision by hand gives the same value.
    assert_eq!(cut, "3", "{line}");
    let by_hand = eval(&["--subdivide", &n]);
    let by_hand: f64 = stdout(&by_hand).trim().parse().unwrap();
    assert_eq!(auto, by_hand, "{line}");
    // At 1% the cut widens, and the value moves with it.
    let o = eval(&["--subdivide", "auto"]);
    let line = stderr(&o);
    assert!(
        line.contains("position cut 3.") && line.contains("target 1%"),
        "{line}"
    );
    let base = [
        "eval",
        "--heightfield",
        &hf,
        "--incident",
        "0,0",
        "--outgoing",
        "0,0",
    ];
    for (extra, code, needle) in [
        (
            ["--subdivide", "0"],
            2,
            "expected auto or a whole number from 1 to 16",
        ),
        (["--subdivide", "sometimes"], 2, "not a kernel count"),
        (
            ["--accuracy", "0.1"],
            2,
            "is not an accuracy from 0.5% to 50%",
        ),
    ] {
        let mut args = base.to_vec();
        args.extend(extra);
        fails(&args, code, needle, None);
    }
}

/// `bench --scene NAME` measures Table 1 for one of the paper's other
/// scenes (here at a tiny size) and names the scaling it applies; an
/// unknown scene is a usage error.
#[test]
fn bench_measures_table1_of_a_paper_scene() {
    let o = waveglint(&[
        "bench",
        "--scene",
        "cutlery",
        "--scene-width",
        "16",
        "--spp-indirect",
        "1",
        "--runs",
        "1",
        "-D",
        "hf_size=64",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(
        out.contains("Table 1, cutlery")
            && out.contains("scaled to 1280×720")
            && out.contains("64² heightfield"),
        "{out}"
    );
    assert_eq!(
        out.lines().filter(|l| l.contains(" min (")).count(),
        3,
        "{out}"
    );
    fails(&["bench", "--scene", "bogus"], 2, "unknown scene", None);
}
