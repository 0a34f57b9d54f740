//! `waveglint bench --mitsuba`: path-tracing throughput on a scene of
//! standard plugins only (an environment map, an area light, diffuse and
//! metal spheres, path depth 4), this renderer against Mitsuba 3 in the same
//! run, at the same resolution, samples and depth (issue 14).

use std::io::{BufRead, BufReader, Read, Write};
use std::path::Path;
use std::process::{Child, ChildStdout, Command, Stdio};
use std::time::Instant;

use super::bench::median_of;
use waveglint_render::prepared::PreparedScene;
use waveglint_render::{render_prepared, RenderSettings, Scene, Wavelengths};

/// The scene: the studio environment and a rectangular area light over a
/// diffuse floor with a diffuse, a rough (Beckmann) and a rough (GGX) sphere.
const SCENE: &str = r#"<scene version="3.0.0">
    <integrator type="path"><integer name="max_depth" value="4"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world"><lookat origin="0, -6, 2.5" target="0, 0, 0.7" up="0, 0, 1"/></transform>
        <film type="hdrfilm"><integer name="width" value="256"/><integer name="height" value="192"/><rfilter type="box"/></film>
        <sampler type="independent"><integer name="sample_count" value="16"/></sampler>
    </sensor>
    <emitter type="envmap">
        <string name="filename" value="studio.exr"/>
        <float name="scale" value="0.5"/>
        <transform name="to_world"><rotate x="1" angle="90"/></transform>
    </emitter>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.6"/><rotate x="1" angle="180"/><translate x="1.5" y="0" z="3"/></transform>
        <emitter type="area"><rgb name="radiance" value="8, 7, 6"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="4"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.5"/></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="-1.2" y="0" z="0.7"/><float name="radius" value="0.6"/>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.7"/></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="0" y="0.3" z="0.7"/><float name="radius" value="0.6"/>
        <bsdf type="roughconductor"><float name="alpha" value="0.2"/></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="1.2" y="0" z="0.7"/><float name="radius" value="0.6"/>
        <bsdf type="roughconductor"><string name="distribution" value="ggx"/><float name="alpha" value="0.3"/></bsdf>
    </shape>
</scene>
"#;

/// Mitsuba's side: loads the scene, renders once to warm up (which compiles
/// the kernels of the vectorised variants), prints `ready`, then renders
/// once for each line read and prints its seconds.
const SCRIPT: &str = r#"
import sys, time
import numpy as np
import mitsuba as mi
variant, scene_path, spp = sys.argv[1], sys.argv[2], int(sys.argv[3])
mi.set_variant(variant)
scene = mi.load_file(scene_path)
np.array(mi.render(scene, spp=spp, seed=0))
print("ready", flush=True)
for r, _ in enumerate(sys.stdin):
    t = time.perf_counter()
    np.array(mi.render(scene, spp=spp, seed=r + 1))
    print(time.perf_counter() - t, flush=True)
"#;

/// A Mitsuba 3 process that renders the scene on request.
struct Mitsuba {
    child: Child,
    stdout: BufReader<ChildStdout>,
}

impl Mitsuba {
    /// Starts `variant` on the scene in `dir` and waits for its warm-up.
    fn start(dir: &Path, variant: &str, spp: u32) -> Result<Self, String> {
        let script = dir.join("mitsuba_bench.py");
        std::fs::write(&script, SCRIPT).map_err(|e| e.to_string())?;
        let mut cmd = Command::new("python3");
        cmd.arg(&script)
            .arg(variant)
            .arg(dir.join("scene.xml"))
            .arg(spp.to_string())
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped());
        // Mitsuba's LLVM variants need an LLVM it does not crash with.
        if variant.starts_with("llvm") && std::env::var_os("DRJIT_LIBLLVM_PATH").is_none() {
            let llvm = Path::new("/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1");
            if llvm.exists() {
                cmd.env("DRJIT_LIBLLVM_PATH", llvm);
            }
        }
        let mut child = cmd.spawn().map_err(|e| format!("python3: {e}"))?;
        let stdout = BufReader::new(child.stdout.take().expect("piped"));
        let mut m = Self { child, stdout };
        match m.line() {
            Some(l) if l == "ready" => Ok(m),
            _ => Err(m.failure()),
        }
    }

    fn line(&mut self) -> Option<String> {
        let mut l = String::new();
        (self.stdout.read_line(&mut l).ok()? > 0).then(|| l.trim().to_string())
    }

    /// The last line the process wrote to stderr, once it has ended.
    fn failure(&mut self) -> String {
        drop(self.child.stdin.take());
        let mut err = String::new();
        if let Some(mut e) = self.child.stderr.take() {
            let _ = e.read_to_string(&mut err);
        }
        let _ = self.child.wait();
        err.lines()
            .rev()
            .find(|l| !l.trim().is_empty())
            .unwrap_or("failed")
            .to_string()
    }

    /// The seconds of one render.
    fn render(&mut self) -> Result<f64, String> {
        let stdin = self.child.stdin.as_mut().expect("piped");
        if writeln!(stdin).and_then(|()| stdin.flush()).is_err() {
            return Err(self.failure());
        }
        match self.line().and_then(|l| l.parse().ok()) {
            Some(t) => Ok(t),
            None => Err(self.failure()),
        }
    }
}

impl Drop for Mitsuba {
    fn drop(&mut self) {
        drop(self.child.stdin.take());
        let _ = self.child.wait();
    }
}

pub fn run(runs: u32) -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::env::temp_dir().join(format!("waveglint-bench-path-{}", std::process::id()));
    std::fs::create_dir_all(&dir)?;
    let result = compare(&dir, runs);
    let _ = std::fs::remove_dir_all(&dir);
    result
}

/// One timed renderer: ours at some wavelengths, or a Mitsuba process.
enum Contender {
    Ours(RenderSettings),
    Mitsuba(Mitsuba),
}

fn compare(dir: &Path, runs: u32) -> Result<(), Box<dyn std::error::Error>> {
    waveglint_render::emitter::studio::studio(1024).write_exr(&dir.join("studio.exr"))?;
    let file = dir.join("scene.xml");
    std::fs::write(&file, SCENE)?;
    let scene = Scene::load(&file, &[])?;
    let spp = scene.sampler.sample_count();
    let (w, h) = (scene.film.width, scene.film.height);
    let samples = u64::from(w) * u64::from(h) * u64::from(spp);
    println!(
        "path tracing, standard plugins only (studio envmap + area light, diffuse and rough metal, path max_depth 4): {w}×{h}, {spp} spp = {samples} samples; {runs} rounds, each renderer once a round in turn; {} threads",
        rayon::current_num_threads()
    );
    let ours = |wavelengths| {
        Contender::Ours(RenderSettings {
            wavelengths,
            ..RenderSettings::default()
        })
    };
    let mut contenders = vec![
        (
            "waveglint, spectral (8 wavelengths)".to_string(),
            ours(Wavelengths::default()),
        ),
        (
            "waveglint, one wavelength".to_string(),
            ours(Wavelengths::Single(0.55)),
        ),
    ];
    for variant in ["scalar_rgb", "llvm_ad_rgb"] {
        let label = format!("Mitsuba 3 {variant}");
        match Mitsuba::start(dir, variant, spp) {
            Ok(m) => contenders.push((label, Contender::Mitsuba(m))),
            Err(e) => println!("  {label:<38} unavailable: {e}"),
        }
    }
    // Rounds, so that a busy moment of a shared machine falls on every
    // renderer alike; the ratios are taken within each round. Mitsuba's
    // times leave out its scene loading, which builds its environment map's
    // sampling tables, so ours leave out the preparation for the render's
    // wavelengths, which builds ours (its median is printed).
    let mut times = vec![Vec::new(); contenders.len()];
    let (mut prepare, mut rays) = (Vec::new(), 0);
    for _ in 0..runs {
        for (k, (_, c)) in contenders.iter_mut().enumerate() {
            let secs = match c {
                Contender::Ours(settings) => {
                    let start = Instant::now();
                    let ps = PreparedScene::new(&scene, settings)?;
                    prepare.push(start.elapsed().as_secs_f64());
                    let start = Instant::now();
                    let (_, stats) = render_prepared(&ps, settings, None, &|_| {})?;
                    rays = stats.rays;
                    start.elapsed().as_secs_f64()
                }
                Contender::Mitsuba(m) => m.render()?,
            };
            times[k].push(secs);
        }
    }
    let rays_per_sample = rays as f64 / samples as f64;
    let scalar = contenders
        .iter()
        .position(|(l, _)| l.ends_with("scalar_rgb"));
    for (k, (label, c)) in contenders.iter().enumerate() {
        let secs = median_of(times[k].clone());
        let speed = match scalar {
            Some(j) if j != k => {
                let ratios = times[j].iter().zip(&times[k]).map(|(a, b)| a / b).collect();
                format!("   {:5.2}× scalar_rgb", median_of(ratios))
            }
            _ => String::new(),
        };
        let rays = match c {
            Contender::Ours(_) => format!("{rays_per_sample:.2} rays a sample, counted"),
            Contender::Mitsuba(_) => {
                "the same algorithm: waveglint's rays a sample (it skips shadow rays where the BSDF is 0)"
                    .to_string()
            }
        };
        println!(
            "  {label:<38} {secs:7.2} s   {:6.2} M samples/s   {:6.2} M rays/s{speed}   ({rays})",
            samples as f64 / secs / 1e6,
            samples as f64 * rays_per_sample / secs / 1e6
        );
    }
    println!(
        "  (medians; our preparation for the render's wavelengths, left out above: {:.3} s)",
        median_of(prepare)
    );
    Ok(())
}
