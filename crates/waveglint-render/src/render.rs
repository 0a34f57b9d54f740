//! Rendering a frame, or a crop of it, in parallel tiles.

use glam::DVec2;
use rayon::prelude::*;

use crate::error::Result;
use crate::film::{Crop, Image};
use crate::integrator::{Integrator, RenderSettings};
use crate::scene::Scene;

/// Side of the square tiles that threads take in turn.
pub const TILE: u32 = 16;

/// Renders `crop` of `scene`'s frame (the whole frame when `None`).
/// `progress` is called from worker threads with the number of pixels each
/// finished tile holds. Every pixel depends only on the scene, the settings
/// and its own coordinates, so the image is the same whatever the thread
/// count, and crops of a frame reassemble into it exactly.
pub fn render(
    scene: &Scene,
    settings: RenderSettings,
    crop: Option<Crop>,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<Image> {
    let crop = crop.unwrap_or(scene.film.full());
    scene.film.check(crop)?;
    let integrator = Integrator::new(scene, settings)?;
    let sampler = match integrator.settings().sample_count {
        Some(n) => scene.sampler.with_sample_count(n),
        None => scene.sampler,
    };
    let spp = sampler.sample_count();
    let seed = integrator.settings().seed;
    let size = DVec2::new(f64::from(scene.film.width), f64::from(scene.film.height));

    let tiles_x = crop.width.div_ceil(TILE);
    let tiles_y = crop.height.div_ceil(TILE);
    let tiles: Vec<(u32, u32)> = (0..tiles_y)
        .flat_map(|ty| (0..tiles_x).map(move |tx| (tx, ty)))
        .collect();
    let rendered: Vec<Vec<[f32; 3]>> = tiles
        .par_iter()
        .map(|&(tx, ty)| {
            let x0 = crop.x + tx * TILE;
            let y0 = crop.y + ty * TILE;
            let x1 = (x0 + TILE).min(crop.x + crop.width);
            let y1 = (y0 + TILE).min(crop.y + crop.height);
            let mut out = Vec::with_capacity(((x1 - x0) * (y1 - y0)) as usize);
            for y in y0..y1 {
                for x in x0..x1 {
                    let mut sum = glam::DVec3::ZERO;
                    for i in 0..spp {
                        let film = (DVec2::new(f64::from(x), f64::from(y))
                            + sampler.offset(seed, x, y, i))
                            / size;
                        sum += integrator.radiance(&scene.camera.ray(film));
                    }
                    let v = sum / f64::from(spp);
                    out.push([v.x as f32, v.y as f32, v.z as f32]);
                }
            }
            progress(out.len() as u64);
            out
        })
        .collect();

    let mut image = Image {
        width: crop.width,
        height: crop.height,
        rgb: vec![[0.0; 3]; (crop.width * crop.height) as usize],
    };
    for (&(tx, ty), px) in tiles.iter().zip(&rendered) {
        let w = (crop.width - tx * TILE).min(TILE);
        for (row, chunk) in px.chunks(w as usize).enumerate() {
            let start = ((ty * TILE + row as u32) * crop.width + tx * TILE) as usize;
            image.rgb[start..start + chunk.len()].copy_from_slice(chunk);
        }
    }
    Ok(image)
}
