//! `waveglint figures`: the paper's lobe figures (Figs. 9, 10, 11 and a
//! wavelength sweep) regenerated on the project's own heightfields, as PNGs
//! and an `index.html` that lays them out with captions and parameters.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::Args;
use rayon::prelude::*;
use waveglint::geometric::{GeometricBrdf, GeometricSettings};
use waveglint::heightfield::{write_preview_png, Brushed, Isotropic, Scratched};
use waveglint::image::write_heatmap_png;
use waveglint::lobe::{relative_l2, Lobe, LobeGrid};
use waveglint::optics::{Direction, SpectralSampling};
use waveglint::wave::{Optics, Query, WaveBrdf, WaveSettings};
use waveglint::Heightfield;

use crate::progress;

#[derive(Args, Debug)]
pub struct FiguresArgs {
    /// Folder to write into (created if missing)
    #[arg(long, default_value = "waveglint-figures", value_parser = crate::args::output_folder)]
    pub out: PathBuf,
    /// Heightfield size in texels (1 µm each)
    #[arg(long, default_value_t = 1024, value_parser = crate::args::tile_side)]
    pub size: usize,
    /// Lobe resolution
    #[arg(long, default_value_t = 160, value_parser = crate::args::resolution)]
    pub resolution: usize,
}

const WAVELENGTH: f64 = 0.5;
const INCIDENT: [f64; 2] = [0.2, 0.1];
const HALF_WIDTH: f64 = 0.3;

struct Surface {
    name: &'static str,
    hf: Heightfield,
    center: [f64; 2],
}

/// One image of the page: file name and caption.
struct Cell {
    file: String,
    caption: String,
}

pub fn run(a: FiguresArgs) -> waveglint::Result<()> {
    let start = Instant::now();
    let dir = &a.out;
    let n = a.size;
    let surfaces = [
        ("isotropic", Isotropic::default().generate(n, n, 1.0, 1)?),
        ("brushed", Brushed::default().generate(n, n, 1.0, 2)?),
        ("scratched", Scratched::default().generate(n, n, 1.0, 3)?),
    ]
    .map(|(name, hf)| {
        let center = if name == "scratched" {
            hf.lowest_point()
        } else {
            [0.5 * hf.extent()[0], 0.5 * hf.extent()[1]]
        };
        Surface { name, hf, center }
    });
    // Made once the surfaces are, so a size they refuse leaves no folder.
    std::fs::create_dir_all(dir).map_err(|e| waveglint::Error::Io {
        path: dir.clone(),
        source: e,
    })?;
    let wi = Direction::from_xy(INCIDENT[0], INCIDENT[1])?;
    let settings = WaveSettings::default();
    let grid = LobeGrid {
        resolution: a.resolution,
        center: [-wi.x, -wi.y],
        half_width: HALF_WIDTH,
    };
    let sampling = SpectralSampling::default();
    let mut page = Page::default();

    // Fig. 8: the heightfields.
    let mut row = Vec::new();
    for s in &surfaces {
        let f = format!("{}-heights.png", s.name);
        write_preview_png(&s.hf, &dir.join(&f))?;
        let st = s.hf.stats();
        row.push(Cell {
            file: f,
            caption: format!(
                "{}: rms height {:.3} µm, rms slope {:.3}/{:.3} (x/y)",
                s.name, st.rms_height, st.rms_slope[0], st.rms_slope[1]
            ),
        });
    }
    page.section(
        "The heightfields (paper Fig. 8)",
        &format!("{n}×{n} texels of 1 µm, colour = height (viridis, low = dark). Generated with the defaults of <code>waveglint heightfield generate</code>, seeds 1, 2, 3."),
        vec![row],
    );

    // Fig. 10: geometric, single wavelength, spectral.
    let mut rows = Vec::new();
    let mut fig11 = Vec::new();
    for s in &surfaces {
        let brdf = WaveBrdf::new(&s.hf, settings)?;
        let geo = GeometricBrdf::new(
            &s.hf,
            GeometricSettings::matching_wave(settings.coherence, WAVELENGTH),
        )?;
        let single = timed(&format!("{} λ = {WAVELENGTH} µm", s.name), || {
            Lobe::compute(&brdf, Optics::Grid, s.center, wi, WAVELENGTH, grid, &|_| {})
        })?;
        let g = geo.lobe(s.center, wi, grid)?;
        let spectral = timed(&format!("{} spectral", s.name), || {
            Lobe::compute_spectral(&brdf, Optics::Grid, s.center, wi, &sampling, grid, &|_| {})
        })?;
        let e = single.write_png(&dir.join(format!("{}-wave.png", s.name)), None)?;
        g.write_png(&dir.join(format!("{}-geometric.png", s.name)), Some(e))?;
        spectral.write_png(&dir.join(format!("{}-spectral.png", s.name)), None)?;
        rows.push(vec![
            Cell {
                file: format!("{}-geometric.png", s.name),
                caption: format!("{}: geometric optics", s.name),
            },
            Cell {
                file: format!("{}-wave.png", s.name),
                caption: format!("{}: wave, λ = {WAVELENGTH} µm", s.name),
            },
            Cell {
                file: format!("{}-spectral.png", s.name),
                caption: format!(
                    "{}: wave, spectral ({} wavelengths)",
                    s.name,
                    sampling.bin_count()
                ),
            },
        ]);
        // Fig. 11: Gabor beside FFT ground truth.
        let fft = timed(&format!("{} FFT", s.name), || {
            Lobe::compute(&brdf, Optics::Fft, s.center, wi, WAVELENGTH, grid, &|_| {})
        })?;
        fft.write_png(&dir.join(format!("{}-fft.png", s.name)), Some(e))?;
        let err = relative_l2(&single.values, &fft.values);
        fig11.push(vec![
            Cell {
                file: format!("{}-wave.png", s.name),
                caption: format!("{}: Gabor kernels", s.name),
            },
            Cell {
                file: format!("{}-fft.png", s.name),
                caption: format!(
                    "{}: FFT ground truth; relative L2 difference {:.1}%",
                    s.name,
                    100.0 * err
                ),
            },
        ]);
    }
    let params = format!(
        "R-OHS, σ<sub>c</sub> = {} µm, incident ω<sub>i</sub> = ({}, {}), ω<sub>o</sub> within ±{HALF_WIDTH} of the mirror direction ({}×{} pixels, the mirror direction at the centre, x right, y down); x<sub>c</sub> at the tile's centre (on the deepest scratch for 'scratched').",
        settings.coherence, INCIDENT[0], INCIDENT[1], a.resolution, a.resolution
    );
    page.section(
        "Geometric vs wave optics, single wavelength vs spectral (paper Fig. 10)",
        &format!("{params} Geometric optics: the patch-NDF of Gaussian position-normal elements over the same footprint (the intensity |w|², σ<sub>c</sub>/√2) with intrinsic roughness λ/(4√2 π σ<sub>c</sub>), f = D/(4 c<sub>i</sub> c<sub>o</sub>), shown at the exposure of the wave lobe beside it. Spectral: 8 wavelengths over 0.36–0.83 µm, CIE 1931 → linear sRGB, its own exposure."),
        rows,
    );
    page.section(
        "Gabor kernels vs FFT ground truth (paper Fig. 11)",
        &format!("{params} λ = {WAVELENGTH} µm. Both at the same exposure. The FFT samples the Catmull-Rom bicubic surface at 0.125 µm over ±4σ<sub>c</sub>."),
        fig11,
    );

    // Fig. 9: how many kernels each direction evaluated, over the whole disc.
    let full = LobeGrid::full(a.resolution);
    let mut row = Vec::new();
    for s in &surfaces {
        let brdf = WaveBrdf::new(&s.hf, settings)?;
        let counts = kernel_counts(&brdf, s.center, wi, full)?;
        let f = format!("{}-evaluations.png", s.name);
        write_heatmap_png(&dir.join(&f), full.resolution, full.resolution, &counts)?;
        let max = counts.iter().cloned().fold(0.0, f64::max);
        let mean = counts.iter().sum::<f64>() / counts.len() as f64;
        row.push(Cell {
            file: f,
            caption: format!("{}: up to {max:.0} kernels, mean {mean:.0}", s.name),
        });
    }
    page.section(
        "Kernels evaluated per direction (paper Fig. 9)",
        &format!("The whole projected hemisphere, λ = {WAVELENGTH} µm, log scale (viridis; dark = 0). Directions far from every kernel's directional window cost nothing: the pruning skips their nodes."),
        vec![row],
    );

    // A wavelength sweep of one lobe.
    let s = &surfaces[2];
    let brdf = WaveBrdf::new(&s.hf, settings)?;
    let mut row = Vec::new();
    let mut exposure = None;
    for lambda in [0.4, 0.5, 0.6, 0.7] {
        let l = Lobe::compute(&brdf, Optics::Grid, s.center, wi, lambda, grid, &|_| {})?;
        let f = format!("sweep-{lambda:.1}.png");
        let e = l.write_png(&dir.join(&f), exposure)?;
        exposure.get_or_insert(e);
        row.push(Cell {
            file: f,
            caption: format!("λ = {lambda} µm"),
        });
    }
    page.section(
        "A wavelength sweep",
        &format!("The scratched lobe at four wavelengths, one exposure. {params} Diffraction spreads the light by ∝ λ: longer waves blur the speckle and the scratches' lines, and fine detail fades."),
        vec![row],
    );

    let secs = start.elapsed().as_secs_f64();
    let index = dir.join("index.html");
    page.write(&index, secs)?;
    println!(
        "wrote {} in {secs:.0} s: open it in a browser",
        index.display()
    );
    Ok(())
}

fn timed<T>(label: &str, f: impl FnOnce() -> waveglint::Result<T>) -> waveglint::Result<T> {
    let bar = progress::bar(1, label);
    let v = f();
    bar.finish_and_clear();
    v
}

/// Kernels evaluated by the pruned evaluator for each pixel.
fn kernel_counts(
    brdf: &WaveBrdf,
    center: [f64; 2],
    wi: Direction,
    grid: LobeGrid,
) -> waveglint::Result<Vec<f64>> {
    let n = grid.resolution;
    (0..n * n)
        .into_par_iter()
        .map(|p| {
            let [x, y] = grid.xy(p / n, p % n);
            match Direction::from_xy(x, y) {
                Ok(wo) => {
                    let q = Query {
                        center,
                        incident: wi,
                        outgoing: wo,
                        wavelength: WAVELENGTH,
                    };
                    Ok(brdf.eval_counted(Optics::Wave, &q)?.1 as f64)
                }
                Err(_) => Ok(0.0),
            }
        })
        .collect()
}

/// The HTML page, section by section.
#[derive(Default)]
struct Page {
    body: String,
}

impl Page {
    fn section(&mut self, title: &str, text: &str, rows: Vec<Vec<Cell>>) {
        let _ = write!(self.body, "<h2>{title}</h2>\n<p>{text}</p>\n<table>\n");
        for row in rows {
            self.body.push_str("<tr>");
            for c in row {
                let _ = write!(
                    self.body,
                    "<td><figure><img src=\"{f}\" alt=\"{cap}\"><figcaption>{cap}</figcaption></figure></td>",
                    f = c.file,
                    cap = c.caption
                );
            }
            self.body.push_str("</tr>\n");
        }
        self.body.push_str("</table>\n");
    }

    fn write(&self, path: &Path, secs: f64) -> waveglint::Result<()> {
        let html = format!(
            "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>waveglint figures</title>\n<style>body{{font-family:sans-serif;max-width:1100px;margin:2em auto;color:#222}} td{{vertical-align:top}} img{{width:256px;image-rendering:pixelated;background:#000}} figure{{margin:4px}} figcaption{{font-size:85%;max-width:256px}}</style></head><body>\n<h1>waveglint: the paper's lobe figures</h1>\n<p>Yan et al., <i>Rendering Specular Microgeometry with Wave Optics</i> (SIGGRAPH 2018), regenerated by <code>waveglint figures</code> {} in {secs:.0} s. Lobe images show f<sub>r</sub> over the projected hemisphere (ω<sub>o</sub>.x right, ω<sub>o</sub>.y down), sRGB-encoded.</p>\n{}</body></html>\n",
            env!("CARGO_PKG_VERSION"),
            self.body
        );
        waveglint::atomic::write_atomic(path, html.as_bytes())
    }
}
