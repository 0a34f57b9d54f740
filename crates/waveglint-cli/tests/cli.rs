//! The command-line contract (docs/architecture.md and the README), through the real binary.

use std::path::{Path, PathBuf};

mod common;
use common::{fails, stderr, stdout, waveglint};

fn p(dir: &Path, name: &str) -> String {
    dir.join(name).to_string_lossy().into_owned()
}

/// A small isotropic heightfield in `dir`.
fn surface(dir: &Path) -> String {
    let f = p(dir, "hf.exr");
    let o = waveglint(&[
        "heightfield",
        "generate",
        "isotropic",
        "--size",
        "96x80",
        "--out",
        &f,
        "--seed",
        "3",
    ]);
    assert!(o.status.success(), "generate failed: {}", stderr(&o));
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
        (&["--texel", "nan"], "number"),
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

// ---- render -----------------------------------------------------------------

/// A tiny scene in `dir`: a 5 cm wave patch with a small isotropic
/// heightfield, seen at 45° with the light opposite, `$width`×16 pixels.
fn render_scene(dir: &Path) -> String {
    let f = p(dir, "scene.xml");
    std::fs::write(
        &f,
        r#"<scene version="3.0.0">
    <default name="width" value="24"/>
    <sensor type="perspective">
        <float name="fov" value="30"/>
        <transform name="to_world">
            <lookat origin="0, -0.085, 0.085" target="0, 0, 0" up="0, 0, 1"/>
        </transform>
        <film type="hdrfilm">
            <integer name="width" value="$width"/>
            <integer name="height" value="16"/>
            <!-- One sample at each pixel's centre, the paper's grid. -->
            <rfilter type="box"/>
        </film>
        <sampler type="stratified">
            <integer name="sample_count" value="1"/>
            <boolean name="jitter" value="false"/>
        </sampler>
    </sensor>
    <emitter type="point">
        <point name="position" x="0" y="0.085" z="0.085"/>
        <spectrum name="intensity" value="0.002"/>
    </emitter>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.025"/></transform>
        <bsdf type="wave">
            <float name="uv_scale" value="50000"/>
            <heightfield type="isotropic">
                <integer name="size" value="32"/>
                <float name="correlation" value="4"/>
            </heightfield>
        </bsdf>
    </shape>
</scene>
"#,
    )
    .unwrap();
    f
}

/// An EXR's size and its RGB pixels, row-major.
fn read_rgb_exr(path: &str) -> (usize, usize, Vec<[f32; 3]>) {
    let img = exr::prelude::read_first_rgba_layer_from_file(
        path,
        |res, _| (res.width(), vec![[0f32; 3]; res.width() * res.height()]),
        |(w, px): &mut (usize, Vec<[f32; 3]>), pos, (r, g, b, _a): (f32, f32, f32, f32)| {
            px[pos.y() * *w + pos.x()] = [r, g, b]
        },
    )
    .unwrap_or_else(|e| panic!("{path}: {e}"));
    let size = img.layer_data.size;
    let (_, px) = img.layer_data.channel_data.pixels;
    (size.width(), size.height(), px)
}

/// A PNG's width and height from its IHDR chunk.
fn png_size(path: &str) -> (u32, u32) {
    let b = std::fs::read(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    assert_eq!(&b[..8], b"\x89PNG\r\n\x1a\n", "{path} is not a PNG");
    assert_eq!(&b[12..16], b"IHDR");
    let be = |i: usize| u32::from_be_bytes([b[i], b[i + 1], b[i + 2], b[i + 3]]);
    (be(16), be(20))
}

#[test]
fn render_writes_exr_and_png() {
    let dir = tempfile::tempdir().unwrap();
    let scene = render_scene(dir.path());
    let (exr, png) = (p(dir.path(), "out.exr"), p(dir.path(), "out.png"));
    let o = waveglint(&["render", &scene, "-o", &exr, "--png", &png]);
    assert!(o.status.success(), "render failed: {}", stderr(&o));
    let (w, h, px) = read_rgb_exr(&exr);
    assert_eq!((w, h), (24, 16));
    // Finite (spectral colours may leave the sRGB gamut, so not clamped).
    assert!(px.iter().flatten().all(|v| v.is_finite()));
    // The highlight is on the patch in the middle of the frame.
    assert!(px.iter().any(|p| p[1] > 0.0), "the image is black");
    assert_eq!(png_size(&png), (24, 16));
    assert!(stderr(&o).contains("24×16"), "{}", stderr(&o));

    // -D overrides the scene's <default>.
    let wide = p(dir.path(), "wide.exr");
    let o = waveglint(&[
        "render", &scene, "-o", &wide, "-D", "width=20", "--spp", "1",
    ]);
    assert!(o.status.success(), "render -D failed: {}", stderr(&o));
    assert_eq!(read_rgb_exr(&wide).0, 20);

    // --spacing: the default is wavenumber; the paper's equal-λ bins colour
    // the same highlight slightly differently.
    let mut images = Vec::new();
    for spacing in ["wavenumber", "wavelength"] {
        let f = p(dir.path(), &format!("{spacing}.exr"));
        let o = waveglint(&["render", &scene, "-o", &f, "--spacing", spacing]);
        assert!(
            o.status.success(),
            "render --spacing {spacing}: {}",
            stderr(&o)
        );
        images.push(read_rgb_exr(&f).2);
    }
    assert_eq!(images[0], px, "the default spacing is wavenumber");
    assert_ne!(images[1], px, "the spacing changes nothing");
    assert!(images[1].iter().flatten().all(|v| v.is_finite()));
}

#[test]
fn render_crop_and_single_wavelength() {
    let dir = tempfile::tempdir().unwrap();
    let scene = render_scene(dir.path());
    let full = p(dir.path(), "full.exr");
    let o = waveglint(&["render", &scene, "-o", &full, "--wavelength", "0.4"]);
    assert!(o.status.success(), "render failed: {}", stderr(&o));
    let (w, h, all) = read_rgb_exr(&full);
    assert_eq!((w, h), (24, 16));
    // One wavelength renders grey.
    assert!(all.iter().all(|p| p[0] == p[1] && p[1] == p[2]));
    assert!(all.iter().any(|p| p[1] > 0.0), "the image is black");

    let (exr, png) = (p(dir.path(), "crop.exr"), p(dir.path(), "crop.png"));
    let o = waveglint(&[
        "render",
        &scene,
        "-o",
        &exr,
        "--png",
        &png,
        "--wavelength",
        "0.4",
        "--crop",
        "5,3,10,7",
    ]);
    assert!(o.status.success(), "render --crop failed: {}", stderr(&o));
    let (cw, ch, crop) = read_rgb_exr(&exr);
    assert_eq!((cw, ch), (10, 7));
    assert_eq!(png_size(&png), (10, 7));
    // A crop is exactly that part of the frame.
    for y in 0..7 {
        for x in 0..10 {
            assert_eq!(crop[y * 10 + x], all[(y + 3) * 24 + x + 5], "pixel {x},{y}");
        }
    }
}

#[test]
fn render_errors() {
    let dir = tempfile::tempdir().unwrap();
    let scene = render_scene(dir.path());
    let out = p(dir.path(), "out.exr");
    let png = p(dir.path(), "out.png");

    // A bad scene: exit 1, one line naming file:line:, no output.
    let bad = p(dir.path(), "bad.xml");
    std::fs::write(
        &bad,
        std::fs::read_to_string(&scene)
            .unwrap()
            .replace("type=\"wave\"", "type=\"velvet\""),
    )
    .unwrap();
    let line = std::fs::read_to_string(&bad)
        .unwrap()
        .lines()
        .position(|l| l.contains("velvet"))
        .unwrap()
        + 1;
    let at = format!("{bad}:{line}:");
    fails(
        &["render", &bad, "-o", &out, "--png", &png],
        1,
        &at,
        Some(&out),
    );
    assert!(!Path::new(&png).exists());
    let o = waveglint(&["render", &bad, "-o", &out]);
    assert!(stderr(&o).contains("velvet"), "{}", stderr(&o));

    // A missing scene file names it.
    let missing = p(dir.path(), "missing.xml");
    fails(
        &["render", &missing, "-o", &out],
        1,
        "missing.xml",
        Some(&out),
    );

    // A crop outside the 24×16 frame: a usage error naming the flag (issue
    // 19: it was exit code 1 with a double negative), no output.
    fails(
        &["render", &scene, "-o", &out, "--crop", "20,0,10,4"],
        2,
        "--crop 20,0,10,4: the crop reaches column 30 and row 4, past the 24×16 frame",
        Some(&out),
    );
    let o = waveglint(&["render", &scene, "-o", &out, "--crop", "0,10,4,10"]);
    assert_ne!(o.status.code(), Some(0));
    assert!(stderr(&o).contains("24×16"), "{}", stderr(&o));

    // Bad --crop syntax and other bad arguments: usage errors.
    for crop in ["1,2,3", "a,b,c,d", "0,0,0,4", "-1,0,4,4", "1,2,3,4,5"] {
        let arg = format!("--crop={crop}");
        fails(
            &["render", &scene, "-o", &out, &arg],
            2,
            "X,Y,W,H",
            Some(&out),
        );
    }
    fails(
        &["render", &scene, "-o", &out, "-D", "width"],
        2,
        "NAME=VALUE",
        Some(&out),
    );
    fails(
        &["render", &scene, "-o", &p(dir.path(), "out.png")],
        2,
        "exr",
        None,
    );
    fails(
        &["render", &scene, "-o", &out, "--wavelength=-0.4"],
        2,
        "wavelength",
        Some(&out),
    );
    // --spacing: two names, and only for spectral renders.
    fails(
        &["render", &scene, "-o", &out, "--spacing", "lambda"],
        2,
        "expected wavenumber or wavelength",
        Some(&out),
    );
    fails(
        &[
            "render",
            &scene,
            "-o",
            &out,
            "--wavelength",
            "0.4",
            "--spacing",
            "wavelength",
        ],
        2,
        "--spacing",
        Some(&out),
    );
    // A -D that breaks the scene is the flag's error, at the scene's place.
    fails(
        &["render", &scene, "-o", &out, "-D", "width=0"],
        2,
        "-D width=0: ",
        Some(&out),
    );

    // An environment map that is not latitude-longitude: at its element.
    let square = p(dir.path(), "square.exr");
    waveglint::image::write_rgb_exr(Path::new(&square), 8, 8, &[[1.0; 3]; 64]).unwrap();
    let env = p(dir.path(), "env.xml");
    std::fs::write(
        &env,
        std::fs::read_to_string(&scene).unwrap().replace(
            "<emitter type=\"point\">",
            &format!("<emitter type=\"envmap\"><string name=\"filename\" value=\"{square}\"/></emitter>\n    <emitter type=\"point\">"),
        ),
    )
    .unwrap();
    fails(
        &["render", &env, "-o", &out, "--png", &png],
        1,
        "width = 2 × height",
        Some(&out),
    );
    assert!(!Path::new(&png).exists());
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
    fails(
        &grid.iter().map(String::as_str).collect::<Vec<_>>(),
        1,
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

/// A paper scene whose generated files are missing fails in one line that
/// names the file and says how to make them.
#[test]
fn missing_scene_assets_say_how_to_make_them() {
    let dir = tempfile::tempdir().unwrap();
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/tumbler.xml");
    let assets = format!("assets={}", dir.path().display());
    let out = p(dir.path(), "t.exr");
    let args = [
        "render", scene, "-D", &assets, "-D", "width=8", "-D", "height=8", "-o", &out,
    ];
    fails(&args, 1, "waveglint scene generate", Some(&out));
}

/// `<string name="subdivide" value="auto"/>` in a scene: `render` prints
/// the plan, and the frame equals the one rendered with the subdivision it
/// names by hand (at this target the plan keeps the paper's position cut,
/// so nothing else differs). An accuracy no plan reaches fails in one line.
#[test]
fn automatic_subdivision_in_a_scene() {
    let dir = tempfile::tempdir().unwrap();
    let scene = |subdivide: &str, rms: f64| {
        let f = p(dir.path(), &format!("auto-{}-{rms}.xml", subdivide.len()));
        let text = format!(
            r#"<scene version="3.0.0">
    <integrator type="direct"/>
    <sensor type="perspective">
        <float name="fov" value="30"/>
        <transform name="to_world"><lookat origin="0, -0.085, 0.085" target="0, 0, 0" up="0, 0, 1"/></transform>
        <film type="hdrfilm"><integer name="width" value="24"/><integer name="height" value="16"/><rfilter type="box"/></film>
        <sampler type="stratified"><integer name="sample_count" value="1"/><boolean name="jitter" value="false"/></sampler>
    </sensor>
    <emitter type="point"><point name="position" x="0" y="0.085" z="0.085"/><rgb name="intensity" value="0.002"/></emitter>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.025"/></transform>
        <bsdf type="wave">
            <float name="uv_scale" value="50000"/>
            <string name="heightfield" value="isotropic"/>
            <integer name="size" value="64"/>
            <float name="rms_height" value="{rms}"/>
            <float name="correlation" value="6"/>
            {subdivide}
        </bsdf>
    </shape>
</scene>"#
        );
        std::fs::write(&f, text).unwrap();
        f
    };
    let render = |file: &str, out: &str| {
        waveglint(&[
            "render",
            file,
            "--wavelength",
            "0.5",
            "-o",
            &p(dir.path(), out),
        ])
    };
    let auto = scene(
        r#"<string name="subdivide" value="auto"/><float name="accuracy" value="5"/>"#,
        0.3,
    );
    let o = render(&auto, "auto.exr");
    assert!(o.status.success(), "{}", stderr(&o));
    let err = stderr(&o);
    let line = err
        .lines()
        .find(|l| l.starts_with("material 0: subdivide auto: "))
        .expect(&err);
    let n: String = line["material 0: subdivide auto: ".len()..]
        .chars()
        .take_while(char::is_ascii_digit)
        .collect();
    assert!(
        line.contains("position cut 3σ_c") && line.contains("predicted"),
        "{line}"
    );
    assert_ne!(
        n, "1",
        "a subdivision that changes nothing tests nothing: {line}"
    );
    let fixed = scene(&format!(r#"<integer name="subdivide" value="{n}"/>"#), 0.3);
    let o = render(&fixed, "fixed.exr");
    assert!(o.status.success(), "{}", stderr(&o));
    let read = |f: &str| {
        waveglint_render::Image::read_exr(Path::new(&p(dir.path(), f)))
            .unwrap()
            .0
            .rgb
    };
    assert_eq!(read("auto.exr"), read("fixed.exr"), "{line}");
    let one = scene(r#"<integer name="subdivide" value="1"/>"#, 0.3);
    assert!(render(&one, "one.exr").status.success());
    assert_ne!(read("auto.exr"), read("one.exr"));
    // Inside a mask, the same plan is printed.
    let masked = p(dir.path(), "masked.xml");
    let text = std::fs::read_to_string(&auto).unwrap().replace(
        r#"<bsdf type="wave">"#,
        r#"<bsdf type="mask"><float name="opacity" value="0.5"/><bsdf type="wave">"#,
    );
    std::fs::write(&masked, text.replace("</bsdf>", "</bsdf></bsdf>")).unwrap();
    let o = render(&masked, "masked.exr");
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).lines().any(|l| l == line), "{}", stderr(&o));
    // 0.5% is beyond 16×16 linear kernels on a rougher surface.
    let hard = scene(
        r#"<string name="subdivide" value="auto"/><float name="accuracy" value="0.5"/>"#,
        1.5,
    );
    fails(
        &[
            "render",
            &hard,
            "--wavelength",
            "0.36",
            "-o",
            &p(dir.path(), "hard.exr"),
        ],
        1,
        "no subdivision up to 16×16",
        Some(&p(dir.path(), "hard.exr")),
    );
}
