//! `waveglint animate`: frames of a scene in which one `<default>` (a
//! light's position, say) moves linearly, as EXR and PNG, and an animated
//! PNG of them (the paper's video of a moving light).
//!
//! Touches only the output folder: every file is made in a hidden
//! temporary folder inside it and moved in once all frames are done, so a
//! failed run leaves no frames that look complete.

use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::Args;
use waveglint_render::animation::{check_size, srgb8, write_apng};
use waveglint_render::scene::xml::default_names;
use waveglint_render::{render, Error, Scene};

use super::render::{crop_of, load_scene, RenderFlags};
use crate::failure::Failure;
use crate::progress;

#[derive(Args, Debug)]
pub struct AnimateArgs {
    /// The scene (Mitsuba 3 XML subset; see scenes/)
    pub scene: PathBuf,
    /// The scene default to move and its range: NAME=FROM:TO (e.g. light_x=-0.3:0.3)
    #[arg(long, value_name = "NAME=FROM:TO", value_parser = vary, allow_hyphen_values = true)]
    pub vary: Vary,
    /// Number of frames: FROM in the first, TO in the last
    #[arg(long, value_parser = crate::args::count(1, 10000, "a frame count"))]
    pub frames: u32,
    /// Folder for frame_0000.exr, frame_0000.png, … and animation.png (made if missing)
    #[arg(long, short, value_name = "DIR", value_parser = crate::args::output_folder)]
    pub out: PathBuf,
    /// Frames per second of animation.png
    #[arg(long, default_value_t = 12, value_parser = crate::args::count(1, 120, "a frame rate"))]
    pub fps: u32,
    #[command(flatten)]
    pub flags: RenderFlags,
}

/// A default's name and the range it moves over.
#[derive(Clone, Debug, PartialEq)]
pub struct Vary {
    pub name: String,
    pub from: f64,
    pub to: f64,
}

impl Vary {
    /// The value at frame `k` of `n`: FROM + (TO − FROM) k / (n − 1),
    /// exactly FROM and TO at the ends.
    fn at(&self, k: u32, n: u32) -> f64 {
        if k == 0 || n == 1 {
            self.from
        } else if k == n - 1 {
            self.to
        } else {
            self.from + (self.to - self.from) * f64::from(k) / f64::from(n - 1)
        }
    }
}

fn vary(s: &str) -> Result<Vary, String> {
    let (name, range) = s
        .split_once('=')
        .ok_or_else(|| format!("expected NAME=FROM:TO, got '{s}'"))?;
    if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
        return Err(format!(
            "'{name}' is not a default's name (letters, digits and _)"
        ));
    }
    let (a, b) = range
        .split_once(':')
        .ok_or_else(|| format!("expected FROM:TO after '{name}=', got '{range}'"))?;
    let num = |t: &str| {
        t.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| format!("'{t}' is not a finite number (in {name}=FROM:TO)"))
    };
    Ok(Vary {
        name: name.to_string(),
        from: num(a)?,
        to: num(b)?,
    })
}

/// A scene error; one that a frame's value of the varied default caused
/// names `--vary` (the value is passed as a define, but the user gave none).
fn vary_error(name: &str, e: Error) -> Failure {
    match e {
        Error::Define { define, source } if define.starts_with(&format!("{name}=")) => {
            Failure::usage(format!("--vary {name}: the frame with {define}: {source}"))
        }
        e => e.into(),
    }
}

pub fn run(a: AnimateArgs) -> Result<(), Failure> {
    let t0 = Instant::now();
    let name = &a.vary.name;
    if a.flags.define.iter().any(|(k, _)| k == name) {
        return Err(Failure::usage(format!(
            "-D {name}=… and --vary {name}=… both set \"{name}\"; give it once"
        )));
    }
    let defines = |value: f64| {
        let mut d = a.flags.define.clone();
        d.push((name.clone(), value.to_string()));
        d
    };
    let declared = default_names(&a.scene, &a.flags.define)?;
    if !declared.contains(name) {
        return Err(Failure::usage(format!(
            "--vary {name}: {} has no <default name=\"{name}\"> to vary (its defaults: {})",
            a.scene.display(),
            if declared.is_empty() {
                "none".to_string()
            } else {
                declared.join(", ")
            }
        )));
    }
    let settings = a.flags.settings()?;
    let first = load_scene(&a.scene, &defines(a.vary.from)).map_err(|e| vary_error(name, e))?;
    let crop = crop_of(&a.flags, &first.film)?;
    check_size(crop.width, crop.height, a.frames)?;

    std::fs::create_dir_all(&a.out).map_err(|source| Error::Io {
        path: a.out.clone(),
        source,
    })?;
    let staging = a.out.join(format!(".animate.{}.tmp", std::process::id()));
    std::fs::create_dir(&staging).map_err(|source| Error::Io {
        path: staging.clone(),
        source,
    })?;
    let result = frames(&a, first, crop, settings, &staging, &defines);
    let moved = result.and_then(|files| publish(&staging, &a.out, &files));
    let _ = std::fs::remove_dir_all(&staging);
    let files = moved.map_err(|e| vary_error(name, e))?;
    eprintln!(
        "{} frames, {name} from {} to {} → {} ({} files, animation.png last) in {:.1} s",
        a.frames,
        a.vary.from,
        a.vary.to,
        a.out.display(),
        files.len(),
        t0.elapsed().as_secs_f64()
    );
    Ok(())
}

/// Renders every frame into `staging` (EXR and PNG) and the animation;
/// returns the file names in the order they are to be moved out.
fn frames(
    a: &AnimateArgs,
    first: Scene,
    crop: waveglint_render::Crop,
    settings: waveglint_render::RenderSettings,
    staging: &Path,
    defines: &dyn Fn(f64) -> Vec<(String, String)>,
) -> waveglint_render::Result<Vec<String>> {
    let pixels = u64::from(crop.width) * u64::from(crop.height);
    let bar = progress::bar(pixels * u64::from(a.frames), "animate");
    let mut first = Some(first);
    let mut rgb8 = Vec::with_capacity(a.frames as usize);
    let mut names = Vec::new();
    for k in 0..a.frames {
        let scene = match first.take() {
            Some(s) => s,
            None => load_scene(&a.scene, &defines(a.vary.at(k, a.frames)))?,
        };
        // The same settings, seed included, every frame: the same sample
        // positions, so that glints move without flicker.
        let image = render(&scene, settings.clone(), Some(crop), &|n| bar.inc(n))?;
        let stem = format!("frame_{k:04}");
        image.write_exr(&staging.join(format!("{stem}.exr")))?;
        image.write_png(&staging.join(format!("{stem}.png")), a.flags.exposure)?;
        names.push(format!("{stem}.exr"));
        names.push(format!("{stem}.png"));
        rgb8.push(srgb8(&image, a.flags.exposure));
    }
    bar.finish_and_clear();
    write_apng(
        &staging.join("animation.png"),
        crop.width,
        crop.height,
        &rgb8,
        u16::try_from(a.fps).expect("at most 120 by the parser"),
    )?;
    names.push("animation.png".into());
    Ok(names)
}

/// Moves `files` from `staging` into `out`, in order.
fn publish(staging: &Path, out: &Path, files: &[String]) -> waveglint_render::Result<Vec<String>> {
    for f in files {
        std::fs::rename(staging.join(f), out.join(f)).map_err(|source| Error::Io {
            path: out.join(f),
            source,
        })?;
    }
    Ok(files.to_vec())
}
