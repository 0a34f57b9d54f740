//! Rendering a scene from Rust: a brushed aluminium patch under a point
//! light, described in Mitsuba 3's XML, at one wavelength and spectrally.
//!
//! ```sh
//! cargo run --release -p waveglint-render --example render_scene
//! ```

use std::path::Path;

use waveglint_render::{render, RenderSettings, Scene, Wavelengths};

const SCENE: &str = r#"<scene version="3.0.0">
    <integrator type="direct"/>
    <sensor type="perspective">
        <float name="fov" value="30"/>
        <transform name="to_world"><lookat origin="0, -0.085, 0.085" target="0, 0, 0" up="0, 0, 1"/></transform>
        <film type="hdrfilm"><integer name="width" value="320"/><integer name="height" value="180"/></film>
        <sampler type="stratified"><integer name="sample_count" value="4"/></sampler>
    </sensor>
    <emitter type="point">
        <point name="position" x="0" y="0.085" z="0.085"/>
        <spectrum name="intensity" value="0.002"/>
    </emitter>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.025"/></transform>
        <bsdf type="wave">
            <float name="uv_scale" value="50000"/>
            <string name="material" value="Al"/>
            <heightfield type="brushed"><integer name="size" value="512"/></heightfield>
        </bsdf>
    </shape>
</scene>"#;

fn main() -> Result<(), waveglint_render::Error> {
    // Relative paths in a scene resolve against the folder of the name given.
    let scene = Scene::from_str(SCENE, Path::new("example.xml"), &[])?;
    for (name, wavelengths) in [
        ("patch_500nm.png", Wavelengths::Single(0.5)),
        ("patch_spectral.png", Wavelengths::default()),
    ] {
        let settings = RenderSettings {
            wavelengths,
            ..RenderSettings::default()
        };
        let image = render(&scene, settings, None, &|_| {})?;
        image.write_png(Path::new(name), 0.3)?;
        println!("wrote {name} ({}×{})", image.width, image.height);
    }
    Ok(())
}
