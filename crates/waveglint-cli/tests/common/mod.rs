//! Running the real binary, shared by the command-line tests (included with
//! `mod common;`).
#![allow(dead_code)]

use std::path::Path;
use std::process::{Command, Output};

/// `dir/name` as a command-line argument.
pub fn p(dir: &Path, name: &str) -> String {
    dir.join(name).to_string_lossy().into_owned()
}

/// An EXR's size and its RGB pixels, row-major.
pub fn read_rgb_exr(path: impl AsRef<Path>) -> (usize, usize, Vec<[f32; 3]>) {
    let path = path.as_ref();
    let img = exr::prelude::read_first_rgba_layer_from_file(
        path,
        |res, _| (res.width(), vec![[0f32; 3]; res.width() * res.height()]),
        |(w, px): &mut (usize, Vec<[f32; 3]>), pos, (r, g, b, _a): (f32, f32, f32, f32)| {
            px[pos.y() * *w + pos.x()] = [r, g, b]
        },
    )
    .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let size = img.layer_data.size;
    let (_, px) = img.layer_data.channel_data.pixels;
    (size.width(), size.height(), px)
}

/// `waveglint ARGS`, run to completion.
pub fn waveglint(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_waveglint"))
        .args(args)
        .output()
        .expect("the binary runs")
}

/// `waveglint ARGS`, which must succeed: its stdout, then its stderr.
pub fn succeeds(args: &[&str]) -> String {
    let o = waveglint(args);
    assert!(o.status.success(), "{args:?} failed: {}", stderr(&o));
    stdout(&o) + &stderr(&o)
}

/// `waveglint heightfield generate ARGS`, which must succeed.
pub fn generate(args: &[&str]) {
    let mut all = vec!["heightfield", "generate"];
    all.extend_from_slice(args);
    succeeds(&all);
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Runs a command that must fail with `code`, one line on stderr mentioning
/// `needle`, no panic, and no file at `out`.
pub fn fails(args: &[&str], code: i32, needle: &str, out: Option<&str>) {
    let o = waveglint(args);
    let err = stderr(&o);
    assert_eq!(
        o.status.code(),
        Some(code),
        "{args:?}: exit {:?}, stderr {err}",
        o.status.code()
    );
    assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
    assert_eq!(
        err.trim_end().lines().count(),
        1,
        "{args:?}: stderr is not one line: {err}"
    );
    assert!(
        err.to_lowercase().contains(&needle.to_lowercase()),
        "{args:?}: stderr {err:?} does not mention {needle:?}"
    );
    if let Some(out) = out {
        assert!(!Path::new(out).exists(), "{args:?} left {out} behind");
        let dir = Path::new(out).parent().unwrap();
        for e in std::fs::read_dir(dir).unwrap() {
            let name = e.unwrap().file_name().to_string_lossy().into_owned();
            assert!(
                !name.ends_with(".tmp"),
                "{args:?} left a temporary file {name}"
            );
        }
    }
}
