//! `waveglint bench --mitsuba`: path-tracing throughput on a scene of
//! standard plugins only (an environment map, an area light, diffuse and
//! metal spheres, path depth 4), this renderer against Mitsuba 3 in the same
//! run, at the same resolution, samples and depth (issue 14).

use std::path::Path;
use std::process::Command;
use std::time::Instant;

use waveglint_render::{render_counted, RenderSettings, Scene, Wavelengths};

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

/// Times Mitsuba's `mi.render` (after one warm-up render, which compiles the
/// kernels of the vectorised variants), one line of seconds a run.
const SCRIPT: &str = r#"
import sys, time
import numpy as np
import mitsuba as mi
variant, scene_path, spp, runs = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
mi.set_variant(variant)
scene = mi.load_file(scene_path)
np.array(mi.render(scene, spp=spp, seed=0))
for r in range(runs):
    t = time.perf_counter()
    np.array(mi.render(scene, spp=spp, seed=r + 1))
    print(time.perf_counter() - t)
"#;

/// Mitsuba's median render time for `variant`, or why it could not run.
fn mitsuba(dir: &Path, variant: &str, spp: u32, runs: u32) -> Result<f64, String> {
    let script = dir.join("mitsuba_bench.py");
    std::fs::write(&script, SCRIPT).map_err(|e| e.to_string())?;
    let mut cmd = Command::new("python3");
    cmd.arg(&script)
        .arg(variant)
        .arg(dir.join("scene.xml"))
        .arg(spp.to_string())
        .arg(runs.to_string());
    // Mitsuba's LLVM variants need an LLVM it does not crash with.
    if variant.starts_with("llvm") && std::env::var_os("DRJIT_LIBLLVM_PATH").is_none() {
        let llvm = Path::new("/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1");
        if llvm.exists() {
            cmd.env("DRJIT_LIBLLVM_PATH", llvm);
        }
    }
    let out = cmd.output().map_err(|e| format!("python3: {e}"))?;
    if !out.status.success() {
        let err = String::from_utf8_lossy(&out.stderr);
        let last = err
            .lines()
            .rev()
            .find(|l| !l.trim().is_empty())
            .unwrap_or("failed");
        return Err(last.to_string());
    }
    let mut t: Vec<f64> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|l| l.trim().parse().ok())
        .collect();
    if t.is_empty() {
        return Err("printed no timings".into());
    }
    t.sort_by(f64::total_cmp);
    Ok(t[t.len() / 2])
}

pub fn run(runs: u32) -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::env::temp_dir().join(format!("waveglint-bench-path-{}", std::process::id()));
    std::fs::create_dir_all(&dir)?;
    let result = compare(&dir, runs);
    let _ = std::fs::remove_dir_all(&dir);
    result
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
        "path tracing, standard plugins only (studio envmap + area light, diffuse and rough metal, path max_depth 4): {w}×{h}, {spp} spp = {samples} samples; median of {runs} runs, {} threads",
        rayon::current_num_threads()
    );
    let mut rays_per_sample = 0.0;
    for (label, wavelengths) in [
        (
            "waveglint, spectral (8 wavelengths)",
            Wavelengths::default(),
        ),
        ("waveglint, one wavelength", Wavelengths::Single(0.55)),
    ] {
        let settings = RenderSettings {
            wavelengths,
            ..RenderSettings::default()
        };
        let mut t = Vec::new();
        let mut rays = 0;
        for _ in 0..runs {
            let start = Instant::now();
            let (_, stats) = render_counted(&scene, settings.clone(), None, &|_| {})?;
            t.push(start.elapsed().as_secs_f64());
            rays = stats.rays;
        }
        t.sort_by(f64::total_cmp);
        let secs = t[t.len() / 2];
        rays_per_sample = rays as f64 / samples as f64;
        println!(
            "  {label:<38} {secs:7.2} s   {:6.2} M samples/s   {:6.2} M rays/s ({rays_per_sample:.2} rays a sample, counted)",
            samples as f64 / secs / 1e6,
            rays as f64 / secs / 1e6
        );
    }
    for variant in ["scalar_rgb", "llvm_ad_rgb"] {
        match mitsuba(dir, variant, spp, runs) {
            Ok(secs) => println!(
                "  Mitsuba 3 {variant:<28} {secs:7.2} s   {:6.2} M samples/s   {:6.2} M rays/s (same algorithm: waveglint's rays a sample)",
                samples as f64 / secs / 1e6,
                samples as f64 * rays_per_sample / secs / 1e6
            ),
            Err(e) => println!("  Mitsuba 3 {variant:<28} unavailable: {e}"),
        }
    }
    Ok(())
}
