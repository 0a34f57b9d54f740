//! A BRDF value and a lobe from a generated heightfield.
//!
//! ```sh
//! cargo run --release -p waveglint --example brdf_value_and_lobe
//! ```

use waveglint::heightfield::{Isotropic, Tile};
use waveglint::lobe::Lobe;
use waveglint::optics::Direction;
use waveglint::wave::{Optics, Query, WaveBrdf, WaveSettings};

fn main() -> Result<(), waveglint::Error> {
    // Isotropic bumps (0.25 µm rms, 10 µm correlation) on 256² texels of 1 µm.
    let hf = Isotropic::default().tile(Tile::square(256))?;
    // R-OHS, σ_c = 10 µm, one linear Gabor kernel a texel: the paper's.
    let brdf = WaveBrdf::new(&hf, WaveSettings::default())?;

    // f_r at one pair of directions, λ = 0.5 µm, x_c at the middle of the tile.
    let incident = Direction::from_xy(0.2, 0.1)?;
    let query = Query {
        center: hf.middle(),
        incident,
        outgoing: Direction::from_xy(-0.2, -0.1)?,
        wavelength: 0.5,
    };
    println!(
        "f_r at the mirror direction: {:.4e} /sr",
        brdf.eval(Optics::Wave, &query)?
    );

    // The lobe within ±0.3 of the mirror direction, 128² pixels.
    let lobe = Lobe::of(&brdf, incident)
        .window([-0.2, -0.1], 0.3)
        .compute()?;
    let peak = lobe.values.iter().cloned().fold(0.0, f64::max);
    println!(
        "lobe: peak f_r {peak:.4e} /sr, ∫ f_r cos θ_o over the window {:.4}",
        lobe.albedo()
    );
    lobe.write_exr(std::path::Path::new("lobe.exr"))?;
    println!("wrote lobe.exr (f_r in 1/sr, float32)");
    Ok(())
}
