//! A spectral lobe of a brushed surface to a PNG to look at.
//!
//! ```sh
//! cargo run --release -p waveglint --example spectral_lobe_png
//! ```

use waveglint::heightfield::{Brushed, Tile};
use waveglint::lobe::Lobe;
use waveglint::optics::{Direction, SpectralSampling};
use waveglint::wave::{WaveBrdf, WaveSettings};

fn main() -> Result<(), waveglint::Error> {
    // Brushed metal, grooves along y, 512² texels of 1 µm.
    let hf = Brushed::default().tile(Tile::square(512))?;
    let brdf = WaveBrdf::new(&hf, WaveSettings::default())?;
    // 8 wavelengths over 0.36–0.83 µm from one traversal, in linear sRGB.
    let lobe = Lobe::of(&brdf, Direction::from_xy(0.2, 0.0)?)
        .spectral(SpectralSampling::with_spacing(8, Default::default())?)
        .window([-0.2, 0.0], 0.3)
        .resolution(192)
        .compute()?;
    // Exposure from the image (None); returns the one used.
    let exposure = lobe.write_png(std::path::Path::new("spectral_lobe.png"), None)?;
    println!("wrote spectral_lobe.png (exposure {exposure:.3e})");
    Ok(())
}
