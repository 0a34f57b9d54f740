//! The paper's scenes through the real binary: `scene generate` makes what
//! scenes/cutlery.xml, laptop.xml and tumbler.xml open, and each renders in
//! wave optics, geometric optics and at a single wavelength.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn waveglint(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_waveglint"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn scene_file(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenes")
        .join(format!("{name}.xml"))
        .to_string_lossy()
        .into_owned()
}

/// An EXR's RGB pixels.
fn read_rgb_exr(path: &Path) -> Vec<[f32; 3]> {
    let img = exr::prelude::read_first_rgba_layer_from_file(
        path,
        |res, _| (res.width(), vec![[0f32; 3]; res.width() * res.height()]),
        |(w, px): &mut (usize, Vec<[f32; 3]>), pos, (r, g, b, _a): (f32, f32, f32, f32)| {
            px[pos.y() * *w + pos.x()] = [r, g, b]
        },
    )
    .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    img.layer_data.channel_data.pixels.1
}

/// `scene generate all` into a fresh folder.
fn assets(dir: &Path) -> PathBuf {
    let out = dir.join("assets");
    let o = waveglint(&["scene", "generate", "all", "--out", &out.to_string_lossy()]);
    assert!(o.status.success(), "scene generate: {}", stderr(&o));
    out
}

/// The tiny-size defines every scene takes.
fn tiny(assets: &Path) -> Vec<String> {
    [
        format!("assets={}", assets.display()),
        "width=24".into(),
        "height=16".into(),
        "spp=1".into(),
        "hf_size=64".into(),
    ]
    .into_iter()
    .flat_map(|d| ["-D".to_string(), d])
    .collect()
}

#[test]
fn each_scene_renders_wave_geometric_and_single_wavelength() {
    let dir = tempfile::tempdir().unwrap();
    let assets = assets(dir.path());
    for name in ["cutlery", "laptop", "tumbler"] {
        for (mode, flags) in [
            ("spectral", &[][..]),
            ("geometric", &["--optics", "geometric"][..]),
            ("single", &["--wavelength", "0.55"][..]),
        ] {
            let out = dir.path().join(format!("{name}_{mode}.exr"));
            let scene = scene_file(name);
            let out_s = out.to_string_lossy().into_owned();
            let mut args = vec!["render", &scene, "-o", &out_s, "--spp-indirect", "1"];
            args.extend_from_slice(flags);
            let defines = tiny(&assets);
            args.extend(defines.iter().map(String::as_str));
            let o = waveglint(&args);
            assert!(o.status.success(), "{name} {mode}: {}", stderr(&o));
            let px = read_rgb_exr(&out);
            assert_eq!(px.len(), 24 * 16);
            // Finite; a spectral pixel may be slightly negative in linear
            // sRGB, where a diffracted colour lies outside its gamut.
            assert!(px.iter().flatten().all(|v| v.is_finite()), "{name} {mode}");
            let mean = px.iter().map(|p| f64::from(p[1])).sum::<f64>() / px.len() as f64;
            assert!(mean > 1e-3, "{name} {mode}: black ({mean})");
            if mode == "single" {
                assert!(
                    px.iter().all(|p| p[0] == p[1] && p[1] == p[2]),
                    "{name}: not grey"
                );
            }
        }
    }
}

#[test]
fn scene_generate_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let o = waveglint(&[
        "scene",
        "generate",
        "plate",
        "--out",
        &dir.path().to_string_lossy(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("cutlery, laptop or tumbler or all"));
    // A folder that cannot be made: below a file.
    let file = dir.path().join("file");
    std::fs::write(&file, b"x").unwrap();
    let under = file.join("assets");
    let o = waveglint(&[
        "scene",
        "generate",
        "tumbler",
        "--out",
        &under.to_string_lossy(),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert_eq!(stderr(&o).trim_end().lines().count(), 1, "{}", stderr(&o));
    // A scene whose files were not made says which file is missing.
    let scene = scene_file("tumbler");
    let o = waveglint(&[
        "render",
        &scene,
        "-o",
        &dir.path().join("t.exr").to_string_lossy(),
        "-D",
        &format!("assets={}", dir.path().join("none").display()),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("studio.exr") || stderr(&o).contains("tumbler.ply"),
        "{}",
        stderr(&o)
    );
}
