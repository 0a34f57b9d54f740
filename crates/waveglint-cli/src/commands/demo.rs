//! `waveglint demo`: the paper's three surfaces, their previews and lobes,
//! and the Patch gallery of Fig. 12 (rows spectral, single wavelength,
//! geometric optics; columns the three surfaces), all made from nothing and
//! laid out in `index.html`.

use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::Args;
use waveglint::heightfield::{write_preview_png, Brushed, Isotropic, Scratched};
use waveglint::lobe::{relative_l2, Lobe, LobeGrid};
use waveglint::optics::Direction;
use waveglint::wave::{Optics, WaveBrdf, WaveSettings};
use waveglint::Heightfield;

use waveglint_render::{render, RenderSettings, Scene, SurfaceOptics, Wavelengths};

use crate::progress;

#[derive(Args, Debug)]
pub struct DemoArgs {
    /// Folder to write into (created if missing)
    #[arg(long, default_value = "waveglint-demo", value_parser = crate::args::output_folder)]
    pub out: PathBuf,
    /// Heightfield size in texels (1 µm each)
    #[arg(long, default_value_t = 1024, value_parser = crate::args::tile_side)]
    pub size: usize,
    /// Lobe resolution
    #[arg(long, default_value_t = 256, value_parser = crate::args::resolution)]
    pub resolution: usize,
    /// Heightfield tile of the Patch gallery, in texels: the paper's 8192²; smaller loads faster but shows the tile's period
    #[arg(long, default_value_t = 8192, value_parser = crate::args::tile_side)]
    pub patch_size: usize,
    /// Width of the Patch gallery's renders (1280 for the paper's size)
    #[arg(long, default_value_t = 384, value_parser = crate::args::count(8, 8192, "a width in pixels"))]
    pub width: u32,
    /// Samples per pixel of the gallery (a regular sub-pixel grid)
    #[arg(long, default_value_t = 4, value_parser = crate::args::count(1, 64, "a sample count"))]
    pub spp: u32,
    /// Width of the renders of Cutlery, Laptop and Tumbler and of the moving-light animation
    #[arg(long, default_value_t = 256, value_parser = crate::args::count(8, 8192, "a width in pixels"))]
    pub scene_width: u32,
    /// Skip the renders: the Patch gallery, the other scenes and the animation (lobes only, a few seconds)
    #[arg(long)]
    pub no_gallery: bool,
}

/// The gallery's PNG exposure: the Patch light's highlight near 1.
const GALLERY_EXPOSURE: f64 = 0.3;

const WAVELENGTH: f64 = 0.5;

pub fn run(a: DemoArgs) -> Result<(), Box<dyn std::error::Error>> {
    let start = Instant::now();
    let n = a.size;
    let surfaces: [(&str, Heightfield, &str); 3] = [
        (
            "isotropic",
            Isotropic::default().generate(n, n, 1.0, 1)?,
            "a round, speckled highlight around the mirror direction",
        ),
        (
            "brushed",
            Brushed::default().generate(n, n, 1.0, 2)?,
            "a thin streak across the brush direction, broken into speckle",
        ),
        (
            "scratched",
            Scratched::default().generate(n, n, 1.0, 3)?,
            "a mirror peak crossed by lines: each scratch in the coherence area diffracts across itself",
        ),
    ];
    // Made once the surfaces are, so a size they refuse leaves no folder.
    std::fs::create_dir_all(&a.out).map_err(|e| waveglint::Error::Io {
        path: a.out.clone(),
        source: e,
    })?;
    let incident = Direction::from_xy(0.3, 0.2)?;
    let settings = WaveSettings::default();
    // A window of ±0.3 around the mirror direction, where the light goes.
    let grid = LobeGrid {
        resolution: a.resolution,
        center: [-incident.x, -incident.y],
        half_width: 0.3,
    };
    let mut notes = Vec::new();
    let mut lobe_cells = Vec::new();
    for (name, hf, look) in &surfaces {
        let stem = a.out.join(name);
        hf.save(&with_ext(&stem, "exr"))?;
        write_preview_png(hf, &with_ext(&stem, "png"))?;
        let brdf = WaveBrdf::new(hf, settings)?;
        let center = if *name == "scratched" {
            hf.lowest_point()
        } else {
            [0.5 * hf.extent()[0], 0.5 * hf.extent()[1]]
        };
        let lobe = compute(&brdf, Optics::Grid, center, incident, grid, name)?;
        let lobe_png = a.out.join(format!("{name}-lobe.png"));
        lobe.write_png(&lobe_png, None)?;
        lobe.write_exr(&a.out.join(format!("{name}-lobe.exr")))?;
        lobe_cells.push(thumb(
            &format!("{name}-lobe.png"),
            &format!("{name}: {look}"),
        ));
        lobe_cells.push(thumb(
            &format!("{name}.png"),
            &format!("{name} heights (viridis)"),
        ));
        notes.push(format!(
            "  {name:<10} {}  (heights: {})\n             look for {look}",
            lobe_png.display(),
            with_ext(&stem, "png").display()
        ));
        if *name == "isotropic" {
            let fft = compute(
                &brdf,
                Optics::Fft,
                center,
                incident,
                grid,
                "isotropic (FFT)",
            )?;
            let fft_png = a.out.join("isotropic-lobe-fft.png");
            fft.write_png(&fft_png, None)?;
            let l2 = 100.0 * relative_l2(&lobe.values, &fft.values);
            lobe_cells.push(thumb(
                "isotropic-lobe-fft.png",
                &format!("isotropic, FFT ground truth ({l2:.1}% relative L2 from the Gabor lobe)"),
            ));
            notes.push(format!(
                "  ground truth {}  (FFT of the bicubic surface; relative L2 difference from the Gabor lobe: {l2:.1}%)",
                fft_png.display(),
            ));
        }
    }
    println!(
        "waveglint demo: {n}x{n} heightfields at 1 µm; {}x{} lobes of ω_o within ±0.3 of the mirror direction;",
        a.resolution, a.resolution
    );
    println!(
        "R-OHS, σ_c = {} µm, λ = {WAVELENGTH} µm, incident ({}, {}), x_c at the centre (on the deepest scratch for 'scratched'); done in {:.1} s.",
        settings.coherence,
        incident.x,
        incident.y,
        start.elapsed().as_secs_f64()
    );
    println!(
        "Each lobe image is centred on the mirror direction (−0.3, −0.2); x to the right, y down."
    );
    for n in notes {
        println!("{n}");
    }
    println!(
        "Heightfields are saved as EXR beside them: try `waveglint lobe --heightfield {} ...`.",
        a.out.join("isotropic.exr").display()
    );
    let gallery = if a.no_gallery {
        String::new()
    } else {
        gallery(&a)? + &paper_scenes(&a)?
    };
    let index = a.out.join("index.html");
    let html = format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>waveglint demo</title>\n<style>{STYLE}</style></head><body>\n<h1>waveglint demo</h1>\n<p>Yan et al., <i>Rendering Specular Microgeometry with Wave Optics</i> (SIGGRAPH 2018), made from nothing by <code>waveglint demo</code> in {:.0} s.</p>\n{gallery}<h2>BRDF lobes of one coherence area</h2>\n<p>R-OHS, σ<sub>c</sub> = {} µm, λ = {WAVELENGTH} µm, incident ({}, {}); ω<sub>o</sub> within ±0.3 of the mirror direction, x right, y down.</p>\n<div class=\"grid square\">\n{}\n</div>\n</body></html>\n",
        start.elapsed().as_secs_f64(),
        settings.coherence,
        incident.x,
        incident.y,
        lobe_cells.join("\n")
    );
    waveglint::atomic::write_atomic(&index, html.as_bytes())?;
    println!("Open {} to see everything.", index.display());
    Ok(())
}

/// Renders the Patch scenes (Fig. 12) in the three modes and returns the
/// gallery's HTML.
fn gallery(a: &DemoArgs) -> Result<String, Box<dyn std::error::Error>> {
    let scenes = crate::patch::write_scenes(&a.out.join("scenes"))?;
    let height = (a.width * 9 / 16).max(1);
    let defines = [
        ("width".to_string(), a.width.to_string()),
        ("height".to_string(), height.to_string()),
        ("spp".to_string(), a.spp.to_string()),
        ("hf_size".to_string(), a.patch_size.to_string()),
    ];
    let rows = [
        (
            "spectral (8 wavelengths)",
            "spectral",
            Wavelengths::default(),
            SurfaceOptics::Wave,
        ),
        (
            "single wavelength, 0.4 µm",
            "single",
            Wavelengths::Single(0.4),
            SurfaceOptics::Wave,
        ),
        (
            "geometric optics",
            "geometric",
            Wavelengths::default(),
            SurfaceOptics::Geometric,
        ),
    ];
    let mut html = format!(
        "<h2>The Patch scene (paper Fig. 12)</h2>\n<p>A 5 cm aluminium patch seen from 45° elevation, a point light opposite; {}×{height} pixels, {} samples per pixel on a regular sub-pixel grid, heightfields of {}² µm, PNG exposure {GALLERY_EXPOSURE}. The scenes are in <code>scenes/</code>; the full size is <code>waveglint render scenes/patch_isotropic.xml -o patch.exr --png patch.png --exposure {GALLERY_EXPOSURE}</code>. Look for a round highlight (isotropic), a vertical streak (brushed) and a spider web of lines (scratched), with colour in the spectral row only. Each image opens at full size.</p>\n",
        a.width, a.spp, a.patch_size
    );
    // Each surface is loaded once (an 8192² heightfield takes seconds to
    // make) and rendered in every row's mode.
    let mut thumbs = vec![String::new(); rows.len()];
    for (surface, path) in crate::patch::SURFACES.iter().zip(&scenes) {
        let scene = Scene::load(path, &defines)?;
        for ((label, key, wavelengths, optics), cell) in rows.iter().zip(&mut thumbs) {
            let settings = RenderSettings {
                wavelengths: wavelengths.clone(),
                optics: *optics,
                ..RenderSettings::default()
            };
            let pixels = u64::from(scene.film.width) * u64::from(scene.film.height);
            let bar = progress::bar(pixels, &format!("Patch {surface}, {key}"));
            let t = Instant::now();
            let image = render(&scene, settings, None, &|n| bar.inc(n))?;
            bar.finish_and_clear();
            let secs = t.elapsed().as_secs_f64();
            let name = format!("patch-{surface}-{key}");
            image.write_exr(&a.out.join(format!("{name}.exr")))?;
            image.write_png(&a.out.join(format!("{name}.png")), GALLERY_EXPOSURE)?;
            println!(
                "  Patch {surface:<10} {label:<26} {secs:6.1} s  {}",
                a.out.join(format!("{name}.png")).display()
            );
            cell.push_str(&thumb(
                &format!("{name}.png"),
                &format!("{surface}, {secs:.1} s"),
            ));
        }
    }
    for ((label, ..), cells) in rows.iter().zip(thumbs) {
        html.push_str(&format!(
            "<h3>{label}</h3>\n<div class=\"grid three wide\">\n{cells}</div>\n"
        ));
    }
    Ok(html)
}

/// Renders Cutlery, Laptop and Tumbler small, in wave optics and in
/// geometric optics, and a short animation of the tumbler's light moving;
/// returns their HTML.
fn paper_scenes(a: &DemoArgs) -> Result<String, Box<dyn std::error::Error>> {
    let dir = a.out.join("scenes");
    let paths = crate::paper_scenes::write_scenes(&dir)?;
    let (width, height) = (a.scene_width, (a.scene_width * 9 / 16).max(1));
    // Few samples: 1 a pixel of direct light (the regular grid's centre), 4
    // of everything else, and the demo's heightfield size.
    let defines = [
        ("width".to_string(), width.to_string()),
        ("height".to_string(), height.to_string()),
        ("spp".to_string(), "1".to_string()),
        ("hf_size".to_string(), a.size.to_string()),
    ];
    let mut html = format!(
        "<h2>The paper's other scenes (§6.2)</h2>\n<p>{width}×{height} pixels, 1 sample per pixel of direct light and 4 of all other light (the paper uses 9–25 and 256–1024), heightfields of {n}² µm. Their meshes are made by <code>waveglint scene generate all</code>; at full size: <code>waveglint render scenes/tumbler.xml -o tumbler.exr --png tumbler.png --spp-indirect 32</code> (docs/scenes.md).</p>\n",
        n = a.size
    );
    for ((assets, _, caption), path) in crate::paper_scenes::SCENES.iter().zip(&paths) {
        let scene = Scene::load(path, &defines)?;
        let name = assets.name();
        html.push_str(&format!(
            "<p>{caption}</p>\n<div class=\"grid two wide\">\n"
        ));
        for (key, optics) in [
            ("wave", SurfaceOptics::Wave),
            ("geometric", SurfaceOptics::Geometric),
        ] {
            let settings = RenderSettings {
                optics,
                indirect_sample_count: Some(4),
                ..RenderSettings::default()
            };
            let bar = progress::bar(
                u64::from(width) * u64::from(height),
                &format!("{name}, {key}"),
            );
            let t = Instant::now();
            let image = render(&scene, settings, None, &|n| bar.inc(n))?;
            bar.finish_and_clear();
            let secs = t.elapsed().as_secs_f64();
            let file = format!("{name}-{key}.png");
            image.write_exr(&a.out.join(format!("{name}-{key}.exr")))?;
            image.write_png(&a.out.join(&file), 1.0)?;
            println!(
                "  {name:<8} {key:<10} {secs:6.1} s  {}",
                a.out.join(&file).display()
            );
            let what = match optics {
                SurfaceOptics::Wave => "wave optics (spectral)",
                SurfaceOptics::Geometric => "geometric optics",
            };
            html.push_str(&thumb(&file, &format!("{name}, {what}, {secs:.1} s")));
        }
        html.push_str("</div>\n");
    }

    // The moving light: the tumbler's first light from left to right.
    let frames = 8;
    let anim = a.out.join("tumbler-anim");
    let t = Instant::now();
    let mut flags = crate::commands::render::RenderFlags::defaults();
    flags.passes = waveglint_render::Passes::Direct;
    // Half the size of the stills.
    flags.define = vec![
        ("width".to_string(), (width / 2).max(1).to_string()),
        ("height".to_string(), (height / 2).max(1).to_string()),
        ("spp".to_string(), "1".to_string()),
        ("hf_size".to_string(), a.size.to_string()),
        ("intensity2".to_string(), "0".to_string()),
    ];
    super::animate::run(super::animate::AnimateArgs {
        scene: paths[2].clone(),
        vary: waveglint_render::animation::Vary {
            name: "light_x".into(),
            from: -0.3,
            to: 0.3,
        },
        frames,
        out: anim.clone(),
        fps: 6,
        frame: None,
        flags,
    })?;
    let secs = t.elapsed().as_secs_f64();
    println!(
        "  tumbler, moving light, {frames} frames {secs:6.1} s  {}",
        anim.join("animation.png").display()
    );
    html.push_str(&format!(
        "<h2>The moving light (the paper's video)</h2>\n<p>The tumbler's first light moves from x = −0.3 m to 0.3 m over {frames} frames (direct light only, the same sample positions every frame, {secs:.0} s): the vertical highlight line travels across the body without flicker. Made by <code>waveglint animate scenes/tumbler.xml --vary light_x=-0.3:0.3 --frames {frames} --out tumbler-anim</code>.</p>\n<div class=\"grid two wide\">{}</div>\n",
        thumb(
            "tumbler-anim/animation.png",
            "tumbler-anim/animation.png (an animated PNG; the frames are beside it as EXR and PNG)"
        )
    ));
    Ok(html)
}

/// The page's style: grids of same-size thumbnails (`square` for lobes and
/// heightfields, `wide` for 16:9 renders) that fit a laptop's width.
const STYLE: &str = "body{font-family:sans-serif;max-width:1200px;margin:2em auto;padding:0 1em;color:#222} \
.grid{display:grid;gap:12px;grid-template-columns:repeat(auto-fill,minmax(220px,1fr));margin-bottom:1em} \
.grid.three{grid-template-columns:repeat(3,minmax(0,1fr))} .grid.two{grid-template-columns:repeat(2,minmax(0,1fr))} \
figure{margin:0} figure img{display:block;width:100%;background:#000;object-fit:contain} \
.square img{aspect-ratio:1} .wide img{aspect-ratio:16/9} figcaption{font-size:85%} code{overflow-wrap:anywhere}";

/// One thumbnail: `file` shown at the grid's size, opening at full size.
fn thumb(file: &str, caption: &str) -> String {
    format!("<figure><a href=\"{file}\"><img src=\"{file}\" alt=\"{caption}\"></a><figcaption>{caption}</figcaption></figure>\n")
}

fn compute(
    brdf: &WaveBrdf,
    optics: Optics,
    center: [f64; 2],
    incident: Direction,
    grid: LobeGrid,
    label: &str,
) -> waveglint::Result<Lobe> {
    let bar = progress::bar((grid.resolution * grid.resolution) as u64, label);
    let lobe = Lobe::compute(brdf, optics, center, incident, WAVELENGTH, grid, &|k| {
        bar.inc(k)
    })?;
    bar.finish_and_clear();
    Ok(lobe)
}

fn with_ext(stem: &Path, ext: &str) -> PathBuf {
    stem.with_extension(ext)
}
