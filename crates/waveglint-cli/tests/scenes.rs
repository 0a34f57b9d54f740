//! The paper's scenes through the real binary: `scene generate` makes what
//! scenes/cutlery.xml, laptop.xml and tumbler.xml open, and each renders in
//! wave optics, geometric optics and at a single wavelength.

use std::path::{Path, PathBuf};
use std::process::Output;

mod common;
use common::{read_rgb_exr, stderr, waveglint};

fn scene_file(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenes")
        .join(format!("{name}.xml"))
        .to_string_lossy()
        .into_owned()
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
            let px = read_rgb_exr(&out).2;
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
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("is not a folder"), "{}", stderr(&o));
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

/// The highlight's pixels (more than twice the 99th percentile, as in the
/// render crate's tumbler test): their mean column.
fn highlight_column(px: &[[f32; 3]], width: usize) -> f64 {
    let mut g: Vec<f32> = px.iter().map(|p| p[1]).collect();
    g.sort_by(f32::total_cmp);
    let p99 = g[(g.len() - 1) * 99 / 100];
    let cols: Vec<f64> = px
        .iter()
        .enumerate()
        .filter(|(_, p)| p[1] > 2.0 * p99)
        .map(|(i, _)| (i % width) as f64)
        .collect();
    assert!(!cols.is_empty(), "no highlight");
    cols.iter().sum::<f64>() / cols.len() as f64
}

/// The frames of an animated PNG, decoded, and its frame count from acTL.
fn apng_frames(path: &Path) -> (u32, Vec<Vec<u8>>) {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let count = reader
        .info()
        .animation_control
        .expect("an animated PNG")
        .num_frames;
    let mut frames = Vec::new();
    for _ in 0..count {
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        buf.truncate(info.buffer_size());
        frames.push(buf);
    }
    (count, frames)
}

fn png_pixels(path: &Path) -> Vec<u8> {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    buf.truncate(info.buffer_size());
    buf
}

/// The tumbler under its first light only, direct light at one
/// wavelength, 128 × 72.
fn tumbler_flags(assets: &Path) -> Vec<String> {
    let mut f: Vec<String> = [
        format!("assets={}", assets.display()),
        "width=128".into(),
        "height=72".into(),
        "spp=1".into(),
        "hf_size=256".into(),
        "intensity2=0".into(),
    ]
    .into_iter()
    .flat_map(|d| ["-D".to_string(), d])
    .collect();
    f.extend(["--wavelength", "0.55", "--passes", "direct"].map(String::from));
    f
}

/// Moving the light from left to right moves the tumbler's highlight line
/// across the body, monotonically and in even steps; animation.png holds
/// the frames' PNGs in order.
#[test]
fn animate_moves_the_highlight_monotonically() {
    let dir = tempfile::tempdir().unwrap();
    let assets = assets(dir.path());
    let out = dir.path().join("anim");
    let scene = scene_file("tumbler");
    let out_s = out.to_string_lossy().into_owned();
    let mut args = vec![
        "animate",
        &scene,
        "--vary",
        "light_x=-0.3:0.3",
        "--frames",
        "5",
        "--out",
        &out_s,
    ];
    let flags = tumbler_flags(&assets);
    args.extend(flags.iter().map(String::as_str));
    let o = waveglint(&args);
    assert!(o.status.success(), "animate: {}", stderr(&o));

    let columns: Vec<f64> = (0..5)
        .map(|k| highlight_column(&read_rgb_exr(out.join(format!("frame_{k:04}.exr"))).2, 128))
        .collect();
    eprintln!("highlight columns {columns:?}");
    let steps: Vec<f64> = columns.windows(2).map(|w| w[1] - w[0]).collect();
    let mean = steps.iter().sum::<f64>() / steps.len() as f64;
    assert!(mean.abs() > 1.0, "the highlight hardly moves: {columns:?}");
    for s in &steps {
        assert!(
            s / mean > 0.4 && s / mean < 2.5,
            "uneven or backward step {s} (mean {mean}): {columns:?}"
        );
    }

    let (count, frames) = apng_frames(&out.join("animation.png"));
    assert_eq!(count, 5);
    for (k, f) in frames.iter().enumerate() {
        assert_eq!(
            *f,
            png_pixels(&out.join(format!("frame_{k:04}.png"))),
            "frame {k}"
        );
    }
    let names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names.len(), 11, "{names:?}");
}

/// Every frame has the same sample positions: a default that does not
/// move gives identical frames.
#[test]
fn animate_frames_share_sample_positions() {
    let dir = tempfile::tempdir().unwrap();
    let assets = assets(dir.path());
    let out = dir.path().join("still");
    let scene = scene_file("tumbler");
    let out_s = out.to_string_lossy().into_owned();
    let mut args = vec![
        "animate",
        &scene,
        "--vary",
        "light_x=0.1:0.1",
        "--frames",
        "2",
        "--out",
        &out_s,
        "--seed",
        "7",
    ];
    let flags = tumbler_flags(&assets);
    args.extend(flags.iter().map(String::as_str));
    let o = waveglint(&args);
    assert!(o.status.success(), "animate: {}", stderr(&o));
    let a = read_rgb_exr(out.join("frame_0000.exr")).2;
    let b = read_rgb_exr(out.join("frame_0001.exr")).2;
    assert!(a.iter().any(|p| p[1] > 0.0));
    assert_eq!(a, b);
}

#[test]
fn animate_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let assets = assets(dir.path());
    let scene = scene_file("tumbler");
    let out = dir.path().join("anim");
    let out_s = out.to_string_lossy().into_owned();
    let flags = tumbler_flags(&assets);
    let run = |vary: &str, frames: &str, out: &str| {
        let mut args = vec![
            "animate", &scene, "--vary", vary, "--frames", frames, "--out", out,
        ];
        args.extend(flags.iter().map(String::as_str));
        waveglint(&args)
    };
    let one_line = |o: &Output, code: i32, needle: &str| {
        let err = stderr(o);
        assert_eq!(o.status.code(), Some(code), "{err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(err.contains(needle), "{err:?} does not mention {needle:?}");
        assert!(!err.contains("panicked"));
    };
    one_line(&run("nosuch=0:1", "3", &out_s), 2, "--vary nosuch");
    one_line(
        &run("light_x=a:1", "3", &out_s),
        2,
        "'a' is not a finite number",
    );
    one_line(&run("light_x=0.1", "3", &out_s), 2, "FROM:TO");
    one_line(&run("light_x=0:1", "0", &out_s), 2, "--frames");
    let file = dir.path().join("file");
    std::fs::write(&file, b"x").unwrap();
    one_line(
        &run("light_x=0:1", "2", &file.join("anim").to_string_lossy()),
        2,
        "is not a folder",
    );
    // -D and --vary of the same name.
    let mut args = vec![
        "animate",
        &scene,
        "--vary",
        "light_x=0:1",
        "--frames",
        "2",
        "--out",
        &out_s,
        "-D",
        "light_x=0.2",
    ];
    args.extend(flags.iter().map(String::as_str));
    one_line(&waveglint(&args), 2, "both set");
    // Nothing was written, not even the folder.
    assert!(!out.exists());

    // A frame that fails after others were rendered (the last one's
    // heightfield is 2 texels, refused): no frames left, nor the staging
    // folder, nor the output folder it made.
    let mut args = vec![
        "animate",
        &scene,
        "--vary",
        "hf_size=64:2",
        "--frames",
        "3",
        "--out",
        &out_s,
    ];
    let mut rest = flags.iter().map(String::as_str).peekable();
    while let Some(f) = rest.next() {
        if f == "-D" && rest.peek().is_some_and(|d| d.starts_with("hf_size=")) {
            rest.next();
        } else {
            args.push(f);
        }
    }
    one_line(
        &waveglint(&args),
        2,
        "--vary hf_size: the frame with hf_size=2: ",
    );
    assert!(!out.exists());
    // A folder that was there before is kept, empty.
    std::fs::create_dir(&out).unwrap();
    one_line(&waveglint(&args), 2, "--vary hf_size");
    let left: Vec<_> = std::fs::read_dir(&out).unwrap().collect();
    assert!(left.is_empty(), "{left:?}");
}
