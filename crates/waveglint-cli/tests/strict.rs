//! Input that used to be accepted silently, or refused only after the work
//! (issue 19): each is now refused before any work, with one line naming
//! what is wrong and exit code 2 (a bad flag or value), and nothing written.

use std::path::Path;

mod common;
use common::{fails, generate, stderr, stdout, waveglint};

/// A tiny scene with `<default>`s width and height: a diffuse square under
/// a point light.
fn scene(dir: &Path) -> String {
    let f = dir.join("tiny.xml");
    std::fs::write(
        &f,
        r#"<scene version="3.0.0">
    <default name="width" value="16"/>
    <default name="height" value="12"/>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world"><lookat origin="0, 0, 4" target="0, 0, 0" up="0, 1, 0"/></transform>
        <film type="hdrfilm"><integer name="width" value="$width"/><integer name="height" value="$height"/></film>
    </sensor>
    <shape type="rectangle"><bsdf type="diffuse"/></shape>
    <emitter type="point"><point name="position" x="0" y="0" z="3"/><rgb name="intensity" value="5"/></emitter>
</scene>
"#,
    )
    .unwrap();
    f.to_string_lossy().into_owned()
}

fn render_args<'a>(scene: &'a str, out: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut a = vec!["render", scene, "-o", out, "--wavelength", "0.5"];
    a.extend_from_slice(extra);
    a
}

#[test]
fn defines_that_name_nothing_or_hold_bad_values_blame_the_flag() {
    let dir = tempfile::tempdir().unwrap();
    let s = scene(dir.path());
    let out = dir.path().join("o.exr").to_string_lossy().into_owned();
    fails(
        &render_args(&s, &out, &["-D", "widht=32"]),
        2,
        "-D widht=32: the scene has no <default name=\"widht\"> and no \"$widht\"; its defaults are height, width",
        Some(&out),
    );
    fails(
        &render_args(&s, &out, &["-D", "width=0"]),
        2,
        "-D width=0: ",
        Some(&out),
    );
    fails(
        &render_args(&s, &out, &["-D", "width=0"]),
        2,
        "width = 0 is not within 1 to 65536 pixels",
        Some(&out),
    );
    // A value that does not parse blames the flag too (it was exit 1).
    fails(
        &render_args(&s, &out, &["-D", "height=nan"]),
        2,
        "-D height=nan: ",
        Some(&out),
    );
    // A good define still renders.
    let o = waveglint(&render_args(&s, &out, &["-D", "width=8"]));
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("8×12 pixels"), "{}", stderr(&o));
}

#[test]
fn flags_checked_before_the_work() {
    let dir = tempfile::tempdir().unwrap();
    let s = scene(dir.path());
    let out = dir.path().join("o.exr").to_string_lossy().into_owned();
    let missing = dir.path().join("no/such/folder/o.png");
    let missing = missing.to_string_lossy();
    // An output that cannot be written: refused before the EXR is written.
    fails(
        &render_args(&s, &out, &["--png", &missing]),
        2,
        "cannot be written: the folder",
        Some(&out),
    );
    fails(
        &render_args(&s, &out, &["--crop", "0,0,64,64"]),
        2,
        "--crop 0,0,64,64: the crop reaches column 64 and row 64, past the 16×12 frame",
        Some(&out),
    );
    fails(
        &render_args(&s, &out, &["--spp", "0"]),
        2,
        "'0' is not a sample count; expected a whole number from 1 to 65536",
        Some(&out),
    );
    // Outside the visible range the metals' IOR and the colours are not
    // tabulated: a render refuses it.
    let mut far = render_args(&s, &out, &[]);
    far[5] = "50";
    fails(
        &far,
        2,
        "outside the visible range 0.36–0.83 µm",
        Some(&out),
    );
}

#[test]
fn a_generated_tile_past_the_generators_limit_is_a_bad_flag() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("hf.exr").to_string_lossy().into_owned();
    for size in ["8193", "64x9000"] {
        fails(
            &[
                "heightfield",
                "generate",
                "isotropic",
                "--size",
                size,
                "--out",
                &out,
            ],
            2,
            "expected N or WxH with sides from 1 to 8192",
            Some(&out),
        );
    }
    // The figures' tile too (it was exit 1 after making the folder).
    let folder = dir.path().join("figs").to_string_lossy().into_owned();
    fails(
        &["figures", "--size", "8193", "--out", &folder],
        2,
        "'8193' is not a tile side; expected 1 to 8192 texels",
        Some(&folder),
    );
}

/// Counts that used to panic (`bench --queries 0`) or ask for gigabytes
/// (`--holes 1000000000`) are bad flags.
#[test]
fn counts_out_of_range_are_bad_flags() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("m.x3p").to_string_lossy().into_owned();
    fails(
        &[
            "bench",
            "--queries",
            "0",
            "--size",
            "64",
            "--big",
            "0",
            "--runs",
            "1",
        ],
        2,
        "'0' is not a query count; expected a whole number from 1 to 100000000",
        None,
    );
    fails(
        &[
            "heightfield",
            "generate",
            "measured-like",
            "--size",
            "64",
            "--holes",
            "1000000000",
            "--out",
            &out,
        ],
        2,
        "expected a whole number from 0 to 1000",
        Some(&out),
    );
}

#[test]
fn lobe_refuses_before_the_work() {
    fn as_strs(v: &[String]) -> Vec<&str> {
        v.iter().map(String::as_str).collect()
    }
    let dir = tempfile::tempdir().unwrap();
    let hf = dir.path().join("hf.exr").to_string_lossy().into_owned();
    generate(&["isotropic", "--size", "64", "--out", &hf]);
    let out = dir.path().join("l.exr").to_string_lossy().into_owned();
    let lobe = |extra: &[&str]| {
        let mut a = vec![
            "lobe",
            "--heightfield",
            &hf,
            "--incident",
            "0.1,0",
            "--out",
            &out,
        ];
        a.extend_from_slice(extra);
        a.into_iter().map(str::to_owned).collect::<Vec<_>>()
    };
    fails(
        &as_strs(&lobe(&["--png", "/no/such/folder/l.png"])),
        2,
        "cannot be written",
        Some(&out),
    );
    // 16384² directions at 64 wavelengths: about 212 GB, more than any
    // machine running the tests has; said before anything is allocated.
    fails(
        &as_strs(&lobe(&[
            "--resolution",
            "16384",
            "--spectral",
            "--samples",
            "64",
        ])),
        2,
        "needs about 212.",
        Some(&out),
    );
    // A geometric lobe's summary names no wave model.
    let o = waveglint(&as_strs(&lobe(&[
        "--optics",
        "geometric",
        "--resolution",
        "8",
    ])));
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("by geometric"), "{}", stdout(&o));
    assert!(!stdout(&o).contains("rohs"), "{}", stdout(&o));
    // Outside the visible range a lobe is computed, with a note.
    let o = waveglint(&as_strs(&lobe(&[
        "--wavelength",
        "1.5",
        "--resolution",
        "8",
    ])));
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("outside the visible range"),
        "{}",
        stderr(&o)
    );
}

/// A colour PNG given as a heightfield is named as people name it.
#[test]
fn a_colour_png_heightfield_is_described_plainly() {
    let dir = tempfile::tempdir().unwrap();
    let hf = dir.path().join("hf.exr").to_string_lossy().into_owned();
    let rgb = dir.path().join("rgb.png").to_string_lossy().into_owned();
    generate(&["isotropic", "--size", "16", "--out", &hf]);
    let o = waveglint(&["heightfield", "preview", &hf, "--out", &rgb]);
    assert!(o.status.success(), "{}", stderr(&o));
    fails(
        &["heightfield", "info", &rgb],
        1,
        "is an 8-bit RGB PNG; expected a 16-bit (or 8-bit) greyscale one",
        None,
    );
}

/// `--help` of the generators shows the library's defaults.
#[test]
fn generator_help_shows_the_defaults() {
    use waveglint::heightfield::{Brushed, Scratched};
    let help = |kind: &str| {
        let o = waveglint(&["heightfield", "generate", kind, "--help"]);
        assert!(o.status.success());
        stdout(&o)
    };
    let (b, s) = (Brushed::default(), Scratched::default());
    let brushed = help("brushed");
    for (flag, v) in [
        ("--rms-height", b.rms_height),
        ("--length-along", b.length_along),
        ("--length-across", b.length_across),
        ("--direction", b.direction_deg),
        ("--noise-rms", b.noise_rms),
        ("--noise-correlation", b.noise_correlation),
    ] {
        let line = brushed.lines().find(|l| l.contains(flag)).unwrap();
        assert!(line.contains(&format!("[default: {v}")), "{line}");
    }
    let scratched = help("scratched");
    for (flag, v) in [
        ("--depth", s.depth),
        ("--width", s.width),
        ("--length", s.length),
        ("--noise-rms", s.noise_rms),
        ("--noise-correlation", s.noise_correlation),
    ] {
        let line = scratched.lines().find(|l| l.contains(flag)).unwrap();
        assert!(line.contains(&format!("[default: {v}")), "{line}");
    }
}

/// Values that only the library can judge — a tile too small to have
/// relief, a crop past the map's edge, an evaluator the model does not
/// allow, a coherence disc of too many kernels — are still the flags'
/// fault: exit code 2, as the flags the parser refuses (they were exit 1).
/// A file's own fault stays exit code 1.
#[test]
fn values_only_the_library_judges_are_bad_flags() {
    let dir = tempfile::tempdir().unwrap();
    let at = |name: &str| dir.path().join(name).to_string_lossy().into_owned();
    let (hf, out, lobe) = (at("hf.exr"), at("out.exr"), at("lobe.exr"));
    generate(&["isotropic", "--size", "64", "--out", &hf]);
    let generate_refused = |extra: &[&str], needle: &str| {
        let mut args = vec!["heightfield", "generate"];
        args.extend_from_slice(extra);
        args.extend_from_slice(&["--out", &out]);
        fails(&args, 2, needle, Some(&out));
    };
    generate_refused(&["isotropic", "--size", "4"], "comes out flat");
    for kind in ["brushed", "scratched"] {
        generate_refused(&[kind, "--size", "2"], "tile has no slopes");
    }
    generate_refused(
        &["measured-like", "--size", "64", "--dropout", "2"],
        "not a probability",
    );
    generate_refused(&["measured-like", "--size", "6000"], "1 to 5461 points");
    let heightfield = |command: &str, extra: &[&str], needle: &str| {
        let mut args = vec!["heightfield", command];
        args.extend_from_slice(extra);
        args.extend_from_slice(&[&hf, &out]);
        fails(&args, 2, needle, Some(&out));
    };
    heightfield(
        "crop",
        &["--from", "60,60", "--size", "10x10"],
        "does not fit in 64x64",
    );
    heightfield("periodize", &["--blend", "64"], "expected 1 to 63");
    heightfield(
        "resample",
        &["--texel", "1e-9"],
        "not a texel size; expected 1e-6 to 1e6 µm",
    );
    let lobe_with = |extra: &[&str], needle: &str| {
        let mut args = vec![
            "lobe",
            "--heightfield",
            &hf,
            "--incident",
            "0,0",
            "--resolution",
            "8",
            "--out",
            &lobe,
        ];
        args.extend_from_slice(extra);
        fails(&args, 2, needle, Some(&lobe));
    };
    lobe_with(&["--optics", "grid", "--model", "ghs"], "not ghs");
    lobe_with(&["--coherence", "1e9"], "at most 4096 are supported");
    let eval = |extra: &[&str], needle: &str| {
        let mut args = vec![
            "eval",
            "--heightfield",
            &hf,
            "--incident",
            "0,0",
            "--outgoing",
            "0,0",
        ];
        args.extend_from_slice(extra);
        fails(&args, 2, needle, None);
    };
    eval(&["--optics", "binning"], "not available here");
    eval(&["--coherence", "1e5"], "at most 4096 are supported");
    // Refused by the parser, not after the other figures (18 s of work).
    fails(
        &["bench", "--big", "100000"],
        2,
        "'100000' is not a tile side",
        None,
    );
    // A tile too small for the figures' surfaces leaves no folder behind.
    let figures = at("figs");
    fails(
        &["figures", "--size", "2", "--out", &figures],
        2,
        "tile has no slopes",
        Some(&figures),
    );
    // Invalid points are the file's fault, whatever the flags.
    let holes = at("holes.x3p");
    generate(&["measured-like", "--size", "64", "--out", &holes]);
    fails(
        &["heightfield", "periodize", "--blend", "8", &holes, &out],
        1,
        "fill them before periodizing",
        Some(&out),
    );
}

/// `waveglint heightfield info F | head -1` panicked with a backtrace when
/// `head` closed the pipe; now the program ends quietly, as other tools do.
#[test]
fn a_closed_pipe_ends_the_program_quietly() {
    use std::process::{Command, Stdio};
    let dir = tempfile::tempdir().unwrap();
    let hf = dir.path().join("hf.exr").to_string_lossy().into_owned();
    generate(&["isotropic", "--size", "64", "--out", &hf]);
    for _ in 0..3 {
        let mut child = Command::new(env!("CARGO_BIN_EXE_waveglint"))
            .args(["heightfield", "info", &hf])
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take());
        let out = child.wait_with_output().unwrap();
        let err = stderr(&out);
        assert!(!err.contains("panicked"), "{err}");
    }
}
