//! Rendering a frame, or a crop of it, in parallel tiles: the paper's
//! components ([`crate::integrator`]) from their own samples, summed.

use glam::{DVec2, DVec3};
use rayon::prelude::*;

use crate::error::{Error, Result};
use crate::film::{Crop, Image};
use crate::integrator::{point::point_direct, Integrator, Passes, RenderSettings, COMPONENT_NAMES};
use crate::prepared::PreparedScene;
use crate::sampler::{SampleStream, Sampler};
use crate::scene::Scene;

/// Side of the square tiles that threads take in turn.
pub const TILE: u32 = 16;

/// The seed salt of the indirect pass's sample positions and numbers.
const INDIRECT_PASS: u64 = 1;

/// The samplers of the two passes for `settings`: the direct samples
/// (component 1; the scene's sampler, or `--spp`) and the indirect ones
/// (components 2 and 3; `--spp-indirect`, by default the direct count).
#[must_use]
pub fn samplers(scene: &Scene, settings: &RenderSettings) -> (Sampler, Sampler) {
    let direct = settings
        .sample_count
        .map_or(scene.sampler, |n| scene.sampler.with_sample_count(n));
    let indirect = settings
        .indirect_sample_count
        .map_or(direct, |n| scene.sampler.with_sample_count(n));
    (direct, indirect)
}

/// What a render did: its camera samples (direct and indirect) and the rays
/// it traced (camera, continuation and shadow rays).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct RenderStats {
    pub camera_samples: u64,
    pub rays: u64,
}

/// [`render_counted`] without the counts.
pub fn render(
    scene: &Scene,
    settings: RenderSettings,
    crop: Option<Crop>,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<Image> {
    Ok(render_counted(scene, settings, crop, progress)?.0)
}

/// Renders `crop` of `scene`'s frame (the whole frame when `None`):
/// linear sRGB, the sum of the three components, each also a layer named
/// as [`COMPONENT_NAMES`]. `progress` is called from worker threads with the
/// number of pixels each finished tile holds. Every pixel depends only on
/// the scene, the settings and its own coordinates, so the image is the same
/// whatever the thread count, and crops of a frame reassemble into it
/// exactly.
pub fn render_counted(
    scene: &Scene,
    settings: RenderSettings,
    crop: Option<Crop>,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<(Image, RenderStats)> {
    let ps = PreparedScene::new(scene, &settings)?;
    render_prepared(&ps, &settings, crop, progress)
}

/// [`render_counted`] of a scene already prepared for `settings`'
/// wavelengths and optics: the preparation (pruning hierarchies, tables)
/// is then shared by every crop rendered from it, e.g. the tiles of a
/// frame that one process renders. The rays are counted since the
/// preparation.
pub fn render_prepared(
    ps: &PreparedScene<'_>,
    settings: &RenderSettings,
    crop: Option<Crop>,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<(Image, RenderStats)> {
    if ps.wavelengths != settings.wavelengths || ps.optics != settings.optics {
        return Err(Error::Invalid(
            "the scene was prepared for other wavelengths or optics than these settings'".into(),
        ));
    }
    let scene = ps.scene;
    let crop = crop.unwrap_or(scene.film.full());
    scene.film.check(crop)?;
    let (direct, indirect) = samplers(scene, settings);
    let seed = settings.seed;
    let size = DVec2::new(f64::from(scene.film.width), f64::from(scene.film.height));
    let integrator = scene.integrator;
    let hide = match integrator {
        Integrator::Direct(d) => d.hide_emitters,
        Integrator::Path(p) => p.hide_emitters,
    };
    let do_direct = settings.passes != Passes::Indirect
        && integrator.has_point_direct()
        && !ps.delta.is_empty();
    let do_indirect = settings.passes != Passes::Direct
        && integrator.lights_beyond_point_direct(!ps.delta.is_empty(), !ps.other.is_empty());
    let filter = scene.filter.sampler();
    // A camera ray of pixel (x, y): its sub-pixel offset warped through the
    // reconstruction filter axis by axis, so each has weight 1 (crate::filter).
    let camera_ray = |sampler: &Sampler, salt: u64, x: u32, y: u32, i: u32| {
        let u = sampler.offset(seed ^ salt, x, y, i);
        let film = DVec2::new(
            filter.sample(u.x, x, scene.film.width),
            filter.sample(u.y, y, scene.film.height),
        );
        scene.camera.ray(film / size)
    };

    // One pixel: its three components in linear sRGB.
    let pixel = |x: u32, y: u32| -> Result<[DVec3; 3]> {
        let wl = &ps.wavelengths;
        let mut c = [DVec3::ZERO; 3];
        if do_direct {
            let spp = direct.sample_count();
            let mut sum = DVec3::ZERO;
            for i in 0..spp {
                sum += wl.rgb(&point_direct(ps, &camera_ray(&direct, 0, x, y, i), hide)?);
            }
            c[0] = sum / f64::from(spp);
        }
        if do_indirect {
            let spp = indirect.sample_count();
            let (mut point, mut other) = (DVec3::ZERO, DVec3::ZERO);
            for i in 0..spp {
                let ray = camera_ray(&indirect, INDIRECT_PASS, x, y, i);
                let mut s = SampleStream::new(seed, INDIRECT_PASS, x, y, i);
                match integrator {
                    Integrator::Path(p) => {
                        let (a, b) = p.trace(ps, ray, &mut s)?;
                        point += wl.rgb(&a);
                        other += wl.rgb(&b);
                    }
                    Integrator::Direct(d) => other += wl.rgb(&d.trace(ps, ray, &mut s)?),
                }
            }
            c[1] = point / f64::from(spp);
            c[2] = other / f64::from(spp);
        }
        Ok(c)
    };

    let tiles_x = crop.width.div_ceil(TILE);
    let tiles_y = crop.height.div_ceil(TILE);
    let tiles: Vec<(u32, u32)> = (0..tiles_y)
        .flat_map(|ty| (0..tiles_x).map(move |tx| (tx, ty)))
        .collect();
    let rendered: Vec<Vec<[DVec3; 3]>> = tiles
        .par_iter()
        .map(|&(tx, ty)| -> Result<Vec<[DVec3; 3]>> {
            let x0 = crop.x + tx * TILE;
            let y0 = crop.y + ty * TILE;
            let x1 = (x0 + TILE).min(crop.x + crop.width);
            let y1 = (y0 + TILE).min(crop.y + crop.height);
            let mut out = Vec::with_capacity(((x1 - x0) * (y1 - y0)) as usize);
            for y in y0..y1 {
                for x in x0..x1 {
                    out.push(pixel(x, y)?);
                }
            }
            progress(out.len() as u64);
            Ok(out)
        })
        .collect::<Result<_>>()?;

    let mut image = Image::black(crop.width, crop.height, &COMPONENT_NAMES);
    let f32s = |v: DVec3| [v.x as f32, v.y as f32, v.z as f32];
    for (&(tx, ty), px) in tiles.iter().zip(&rendered) {
        let w = (crop.width - tx * TILE).min(TILE);
        for (k, c) in px.iter().enumerate() {
            let (row, col) = (k as u32 / w, k as u32 % w);
            let i = ((ty * TILE + row) * crop.width + tx * TILE + col) as usize;
            image.rgb[i] = f32s(c[0] + c[1] + c[2]);
            for (layer, v) in image.layers.iter_mut().zip(c) {
                layer.rgb[i] = f32s(*v);
            }
        }
    }
    let pixels = u64::from(crop.width) * u64::from(crop.height);
    let per_pixel = u64::from(if do_direct { direct.sample_count() } else { 0 })
        + u64::from(if do_indirect {
            indirect.sample_count()
        } else {
            0
        });
    let stats = RenderStats {
        camera_samples: pixels * per_pixel,
        rays: ps.rays_traced(),
    };
    Ok((image, stats))
}
