//! `waveglint render`: a scene file to an EXR (and a PNG to look at).

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use waveglint::optics::BinSpacing;
use waveglint_render::bsdf::{Bsdf, Wave};
use waveglint_render::parts::{render_key, tile_crop, write_part, Part};
use waveglint_render::sampler::MAX_SAMPLE_COUNT;
use waveglint_render::{
    render, Crop, Image, Passes, RenderSettings, Scene, SurfaceOptics, Wavelengths,
};

use crate::args::{exr_path, png_path};
use crate::failure::Failure;
use crate::progress;

#[derive(Args, Debug)]
pub struct RenderArgs {
    /// The scene (Mitsuba 3 XML subset; see scenes/)
    pub scene: PathBuf,
    /// The image to write: linear sRGB, float32 EXR, with the part header that `assemble` reads (docs/distributed.md)
    #[arg(long, short, value_name = "OUT.exr", value_parser = exr_path)]
    pub out: PathBuf,
    /// Also write an sRGB PNG to look at (of the part only, with --tiles or --crop)
    #[arg(long, value_name = "OUT.png", value_parser = png_path)]
    pub png: Option<PathBuf>,
    #[command(flatten)]
    pub flags: RenderFlags,
}

/// The flags `render` and `animate` share: how to render a scene.
#[derive(Args, Debug)]
pub struct RenderFlags {
    /// PNG exposure: linear values times this before sRGB encoding
    #[arg(long, default_value_t = 1.0, value_parser = crate::args::positive)]
    pub exposure: f64,
    /// Render at this one wavelength in µm, within 0.36–0.83 (grey image) instead of spectrally
    #[arg(long, value_name = "λ", value_parser = crate::args::visible_wavelength, conflicts_with = "samples")]
    pub wavelength: Option<f64>,
    /// Spectral samples over 0.36–0.83 µm (the default mode)
    #[arg(long, default_value_t = 8, value_parser = crate::args::samples)]
    pub samples: usize,
    /// Spectral bins: wavenumber = equal in 1/λ, sampled at the 1/λ midpoints; wavelength = the paper's equal-λ bins, sampled at the λ midpoints
    #[arg(long, value_name = "wavenumber|wavelength", default_value_t = BinSpacing::default(), value_parser = crate::args::spacing, conflicts_with = "wavelength")]
    pub spacing: BinSpacing,
    /// How `wave` surfaces are evaluated: wave optics, or geometric optics on the same heightfield
    #[arg(long, default_value = "wave", value_parser = surface_optics)]
    pub optics: SurfaceOptics,
    /// Samples per pixel of direct light from point lights, on the scene's sampler pattern [default: the scene's sampler]
    #[arg(long, value_parser = crate::args::count(1, MAX_SAMPLE_COUNT, "a sample count"))]
    pub spp: Option<u32>,
    /// Samples per pixel of all other light (indirect, environment, area) [default: --spp]
    #[arg(long, value_parser = crate::args::count(1, MAX_SAMPLE_COUNT, "a sample count"))]
    pub spp_indirect: Option<u32>,
    /// Seed of the sample positions and of every random number
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Which components to render: all, direct (point lights' direct light only) or indirect (everything else)
    #[arg(long, value_name = "all|direct|indirect", default_value = "all", value_parser = passes)]
    pub passes: Passes,
    /// Render only the pixels x..x+w, y..y+h of the frame (crops reassemble exactly)
    #[arg(long, value_name = "X,Y,W,H", value_parser = crop)]
    pub crop: Option<Crop>,
    /// Cut the frame into N bands of whole rows and render only the one --tile names; `waveglint assemble` puts the parts together (docs/distributed.md)
    #[arg(long, value_name = "N", requires = "tile", conflicts_with = "crop", value_parser = crate::args::count(1, 1_000_000, "a tile count"))]
    pub tiles: Option<u32>,
    /// Which tile of --tiles N to render: 0 to N−1 (the top band is 0)
    #[arg(long, value_name = "I", requires = "tiles", value_parser = crate::args::count(0, 999_999, "a tile number"))]
    pub tile: Option<u32>,
    /// Override a scene `<default>`: -D name=value (repeatable)
    #[arg(short = 'D', value_name = "NAME=VALUE", value_parser = define)]
    pub define: Vec<(String, String)>,
}

fn surface_optics(s: &str) -> Result<SurfaceOptics, String> {
    s.parse()
        .map_err(|e: waveglint_render::Error| e.to_string())
}

fn passes(s: &str) -> Result<Passes, String> {
    s.parse()
        .map_err(|e: waveglint_render::Error| e.to_string())
}

fn crop(s: &str) -> Result<Crop, String> {
    let v: Vec<Option<u32>> = s.split(',').map(|t| t.trim().parse().ok()).collect();
    match v.as_slice() {
        [Some(x), Some(y), Some(w), Some(h)] if *w > 0 && *h > 0 => Ok(Crop {
            x: *x,
            y: *y,
            width: *w,
            height: *h,
        }),
        _ => Err(format!("expected X,Y,W,H (pixels, W and H > 0), got '{s}'")),
    }
}

pub fn define(s: &str) -> Result<(String, String), String> {
    match s.split_once('=') {
        Some((k, v)) if !k.trim().is_empty() => Ok((k.trim().to_string(), v.to_string())),
        _ => Err(format!("expected NAME=VALUE, got '{s}'")),
    }
}

impl RenderFlags {
    /// The flags as an empty command line gives them (every default).
    pub fn defaults() -> Self {
        #[derive(clap::Parser)]
        struct Only {
            #[command(flatten)]
            flags: RenderFlags,
        }
        <Only as clap::Parser>::parse_from(["waveglint"]).flags
    }

    /// The render settings these arguments ask for.
    pub fn settings(&self) -> waveglint_render::Result<RenderSettings> {
        Ok(RenderSettings {
            wavelengths: Wavelengths::from_flags(self.wavelength, self.samples, self.spacing)?,
            optics: self.optics,
            sample_count: self.spp,
            indirect_sample_count: self.spp_indirect,
            seed: self.seed,
            passes: self.passes,
        })
    }
}

/// Loads a scene; where a file it names is missing and the scene declares
/// an `assets` default (the paper's scenes, whose meshes are generated), the
/// error says how to make them.
pub fn load_scene(
    path: &std::path::Path,
    defines: &[(String, String)],
) -> waveglint_render::Result<Scene> {
    Scene::load(path, defines).map_err(|e| match e {
        waveglint_render::Error::Scene {
            file,
            line,
            message,
        } if message.contains("No such file")
            && waveglint_render::scene::xml::default_names(path, defines)
                .is_ok_and(|names| names.iter().any(|n| n == "assets")) =>
        {
            waveglint_render::Error::Scene {
                file,
                line,
                message: format!(
                    "{message}; make the scene's files with `waveglint scene generate` (docs/scenes.md)"
                ),
            }
        }
        e => e,
    })
}

/// The crop of `film` that the flags ask for: tile I of N with `--tiles N
/// --tile I`, else `--crop`, else the whole frame; a usage error naming the
/// flags when it does not fit.
pub fn crop_of(flags: &RenderFlags, film: &waveglint_render::film::Film) -> Result<Crop, Failure> {
    if let (Some(n), Some(i)) = (flags.tiles, flags.tile) {
        return tile_crop([film.width, film.height], n, i)
            .map_err(|e| Failure::usage(format!("--tiles {n} --tile {i}: {e}")));
    }
    let crop = flags.crop.unwrap_or(film.full());
    film.check(crop).map_err(|e| {
        Failure::usage(format!(
            "--crop {},{},{},{}: {e}",
            crop.x, crop.y, crop.width, crop.height
        ))
    })?;
    Ok(crop)
}

/// Where `crop` of `scene`'s frame belongs and what made it: the header
/// every EXR of `render` and `animate` carries (a whole frame's too, as a
/// crop of all of it), so that `assemble` can put parts together and check
/// that they belong together.
pub fn part_of(flags: &RenderFlags, scene: &Scene, settings: &RenderSettings, crop: Crop) -> Part {
    Part {
        frame: [scene.film.width, scene.film.height],
        crop,
        tile: flags.tiles.zip(flags.tile).map(|(n, i)| [i, n]),
        key: render_key(scene, settings),
    }
}

/// Renders `crop` of `scene` with `settings` and writes it to `out` with
/// its part header (atomically).
pub fn render_part(
    scene: &Scene,
    settings: &RenderSettings,
    part: &Part,
    out: &std::path::Path,
    progress: &(dyn Fn(u64) + Sync),
) -> waveglint_render::Result<Image> {
    let image = render(scene, settings.clone(), Some(part.crop), progress)?;
    write_part(out, &image, part)?;
    Ok(image)
}

/// For each `wave` BSDF with `subdivide` `auto` (a material's own or inside
/// its masks), the kernels and position cut its plan picks at the render's
/// wavelengths and the predicted error, on stderr (as `lobe --subdivide
/// auto` prints them).
fn print_plans(scene: &Scene, settings: &RenderSettings) -> waveglint_render::Result<()> {
    /// The wave BSDF of `b`, itself or inside a mask (normalmap and bumpmap
    /// take none).
    fn wave_of(b: &Bsdf) -> Option<&Wave> {
        match b {
            Bsdf::Wave(w) => Some(w),
            Bsdf::Mask(m) => wave_of(&m.nested.bsdf),
            _ => None,
        }
    }
    for (i, m) in scene.materials.iter().enumerate() {
        let Some(w) = wave_of(&m.bsdf) else {
            continue;
        };
        if let (_, _, Some(p)) = w.plan(settings.wavelengths.values())? {
            eprintln!(
                "material {i}: subdivide auto: {}",
                crate::args::describe_plan(&p, w.settings.kernel)
            );
        }
    }
    Ok(())
}

pub fn run(a: RenderArgs) -> Result<(), Failure> {
    let t0 = Instant::now();
    let scene = load_scene(&a.scene, &a.flags.define)?;
    let t_load = t0.elapsed().as_secs_f64();
    let crop = crop_of(&a.flags, &scene.film)?;
    let settings = a.flags.settings()?;
    print_plans(&scene, &settings)?;
    let part = part_of(&a.flags, &scene, &settings, crop);
    let bar = progress::bar(u64::from(crop.width) * u64::from(crop.height), "render");
    let t1 = Instant::now();
    let image = render_part(&scene, &settings, &part, &a.out, &|n| bar.inc(n))?;
    bar.finish_and_clear();
    let t_render = t1.elapsed().as_secs_f64();
    if let Some(png) = &a.png {
        image.write_png(png, a.flags.exposure)?;
    }
    let mut luminance: Vec<f32> = image.rgb.iter().map(|p| p[1]).collect();
    luminance.sort_by(f32::total_cmp);
    let mean = luminance.iter().map(|&v| f64::from(v)).sum::<f64>() / luminance.len() as f64;
    let p99 = luminance[(luminance.len() - 1) * 99 / 100];
    let layers: Vec<String> = image
        .layers
        .iter()
        .map(|l| {
            let m = l.rgb.iter().map(|p| f64::from(p[1])).sum::<f64>() / l.rgb.len() as f64;
            format!("{} {m:.4}", l.name)
        })
        .collect();
    let tile = part
        .tile
        .map_or(String::new(), |[i, n]| format!(" (tile {i} of {n})"));
    eprintln!(
        "{}×{} pixels{tile} in {t_render:.2} s (scene load {t_load:.2} s) → {}; G channel mean {mean:.4} ({}), 99th percentile {p99:.4}",
        crop.width,
        crop.height,
        a.out.display(),
        layers.join(", ")
    );
    Ok(())
}
