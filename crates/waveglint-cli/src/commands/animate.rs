//! `waveglint animate`: frames of a scene in which one `<default>` (a
//! light's position, say) moves linearly, as EXR and PNG, and an animated
//! PNG of them (the paper's video of a moving light).
//!
//! Touches only the output folder: every file is made in a hidden
//! temporary folder inside it and moved in once all frames are done, so a
//! failed run leaves no frames that look complete.
//!
//! `--frame K` renders only frame K, exactly the frame the whole run writes
//! (the varied default at its value for K of `--frames`), and `--tiles N
//! --tile I` with it only tile I of that frame, `frame_KKKK.part_I_of_N.exr`,
//! for `waveglint assemble` (docs/distributed.md).

use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::Args;
use waveglint_render::animation::{check_size, srgb8, write_apng, Vary};
use waveglint_render::scene::xml::default_names;
use waveglint_render::{Error, Scene};

use super::render::{crop_of, load_scene, part_of, render_part, RenderFlags};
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
    #[arg(long, value_parser = crate::args::count(1, waveglint_render::animation::MAX_FRAMES, "a frame count"))]
    pub frames: u32,
    /// Folder for frame_0000.exr, frame_0000.png, … and animation.png (made if missing)
    #[arg(long, short, value_name = "DIR", value_parser = crate::args::output_folder)]
    pub out: PathBuf,
    /// Frames per second of animation.png
    #[arg(long, default_value_t = 12, value_parser = crate::args::count(1, 120, "a frame rate"))]
    pub fps: u32,
    /// Render only frame K (0 to --frames − 1), the one the whole run writes, as frame_KKKK.exr and .png, without animation.png; with --tiles N --tile I only that tile, as frame_KKKK.part_I_of_N.exr
    #[arg(long, value_name = "K", value_parser = crate::args::count(0, 9999, "a frame number"))]
    pub frame: Option<u32>,
    #[command(flatten)]
    pub flags: RenderFlags,
}

fn vary(s: &str) -> Result<Vary, String> {
    s.parse().map_err(|e: Error| e.to_string())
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
    if let Some(k) = a.frame {
        if k >= a.frames {
            return Err(Failure::usage(format!(
                "--frame {k}: the {} frames of --frames {} are numbered 0 to {}",
                a.frames,
                a.frames,
                a.frames - 1
            )));
        }
    } else if let (Some(n), Some(i)) = (a.flags.tiles, a.flags.tile) {
        return Err(Failure::usage(format!(
            "--tiles {n} --tile {i}: a tile is a part of one frame; give the frame with --frame K"
        )));
    }
    let defines = |value: f64| {
        let mut d = a.flags.define.clone();
        d.push((name.clone(), Vary::define_value(value)));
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
    // The frames to render: all, or the one --frame names.
    let ks = a.frame.map_or(0..a.frames, |k| k..k + 1);
    let first = load_scene(&a.scene, &defines(a.vary.at(ks.start, a.frames)))
        .map_err(|e| vary_error(name, e))?;
    let crop = crop_of(&a.flags, &first.film)?;
    if a.frame.is_none() {
        check_size(crop.width, crop.height, a.frames)?;
    }

    let created = !a.out.exists();
    std::fs::create_dir_all(&a.out).map_err(|source| Error::Io {
        path: a.out.clone(),
        source,
    })?;
    // Named after the frame and tile with --frame, so that the tasks of a
    // cluster writing into one shared folder never share it (their
    // processes' ids may well be the same, in containers).
    let staging = a.out.join(match a.frame {
        None => format!(".animate.{}.tmp", std::process::id()),
        Some(k) => format!(".{}.{}.tmp", stem(&a, k), std::process::id()),
    });
    std::fs::create_dir(&staging).map_err(|source| Error::Io {
        path: staging.clone(),
        source,
    })?;
    let result = frames(&a, ks, first, crop, &settings, &staging, &defines);
    let moved = result.and_then(|files| publish(&staging, &a.out, &files));
    let _ = std::fs::remove_dir_all(&staging);
    if moved.is_err() && created {
        // Nothing was published: leave no empty folder behind either.
        let _ = std::fs::remove_dir(&a.out);
    }
    let files = moved.map_err(|e| vary_error(name, e))?;
    match a.frame {
        None => eprintln!(
            "{} frames, {name} from {} to {} → {} ({} files, animation.png last) in {:.1} s",
            a.frames,
            a.vary.from,
            a.vary.to,
            a.out.display(),
            files.len(),
            t0.elapsed().as_secs_f64()
        ),
        Some(k) => eprintln!(
            "frame {k} of {}, {name} = {} → {} in {:.1} s",
            a.frames,
            a.vary.at(k, a.frames),
            files
                .iter()
                .map(|f| a.out.join(f).display().to_string())
                .collect::<Vec<_>>()
                .join(", "),
            t0.elapsed().as_secs_f64()
        ),
    }
    Ok(())
}

/// The file name (without extension) of frame `k`, or of its tile with
/// `--tiles N --tile I`: `frame_KKKK` or `frame_KKKK.part_I_of_N`.
fn stem(a: &AnimateArgs, k: u32) -> String {
    match (a.flags.tiles, a.flags.tile) {
        (Some(n), Some(i)) => format!("frame_{k:04}.part_{i}_of_{n}"),
        _ => format!("frame_{k:04}"),
    }
}

/// Renders frames `ks` into `staging`, each as EXR (with its part header)
/// and PNG, and the animation when they are all of them (a tile, EXR
/// only); returns the file names in the order they are to be moved out.
fn frames(
    a: &AnimateArgs,
    ks: std::ops::Range<u32>,
    first: Scene,
    crop: waveglint_render::Crop,
    settings: &waveglint_render::RenderSettings,
    staging: &Path,
    defines: &dyn Fn(f64) -> Vec<(String, String)>,
) -> waveglint_render::Result<Vec<String>> {
    let pixels = u64::from(crop.width) * u64::from(crop.height);
    let bar = progress::bar(pixels * u64::from(ks.len() as u32), "animate");
    let whole = a.frame.is_none();
    let tile = a.flags.tiles.is_some();
    let mut first = Some(first);
    let mut rgb8 = Vec::with_capacity(ks.len());
    let mut names = Vec::new();
    for k in ks {
        let scene = match first.take() {
            Some(s) => s,
            None => load_scene(&a.scene, &defines(a.vary.at(k, a.frames)))?,
        };
        // The same settings, seed included, every frame: the same sample
        // positions, so that glints move without flicker.
        let part = part_of(&a.flags, &scene, settings, crop);
        let stem = stem(a, k);
        let image = render_part(
            &scene,
            settings,
            &part,
            &staging.join(format!("{stem}.exr")),
            &|n| bar.inc(n),
        )?;
        names.push(format!("{stem}.exr"));
        if !tile {
            image.write_png(&staging.join(format!("{stem}.png")), a.flags.exposure)?;
            names.push(format!("{stem}.png"));
        }
        if whole {
            rgb8.push(srgb8(&image, a.flags.exposure));
        }
    }
    bar.finish_and_clear();
    if whole {
        write_apng(
            &staging.join("animation.png"),
            crop.width,
            crop.height,
            &rgb8,
            u16::try_from(a.fps).expect("at most 120 by the parser"),
        )?;
        names.push("animation.png".into());
    }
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
