//! `waveglint eval`: f_r for a few outgoing directions, one line each.

use clap::Args;
use waveglint::optics::Direction;

use waveglint::geometric::GeometricBrdf;
use waveglint::Heightfield;

use crate::args::{direction, BrdfArgs, Evaluator, SurfaceArgs};
use crate::failure::Failure;

#[derive(Args, Debug)]
pub struct EvalArgs {
    #[command(flatten)]
    pub surface: SurfaceArgs,
    #[command(flatten)]
    pub brdf: BrdfArgs,
    /// Outgoing direction ω_o (towards the viewer) as X,Y; repeat for more
    #[arg(long, value_name = "X,Y", required = true, value_parser = direction, allow_hyphen_values = true)]
    pub outgoing: Vec<Direction>,
}

pub fn run(a: EvalArgs) -> Result<(), Failure> {
    a.brdf.note_wavelength();
    let hf = a.surface.load()?;
    // The file has been read: what the library refuses now is a flag.
    evaluate(&a, &hf).map_err(Failure::of_flags)
}

/// Prints f_r for each `--outgoing` direction.
fn evaluate(a: &EvalArgs, hf: &Heightfield) -> waveglint::Result<()> {
    let (center, incident) = (a.brdf.center_on(hf), a.brdf.incident);
    if a.brdf.evaluator() == Evaluator::Geometric {
        // Wavelength-independent: one value a direction, spectral or not.
        let geo = GeometricBrdf::new(hf, a.brdf.geometric())?;
        for v in geo.eval_many(center, incident, &a.outgoing) {
            println!("{v:.9e}");
        }
        return Ok(());
    }
    let optics = a.brdf.wave_optics()?;
    let brdf = a.brdf.brdf(hf)?;
    match a.brdf.sampling() {
        // A header naming the wavelengths (a comment to numpy.loadtxt), then
        // one line a direction: f_r at each wavelength, shortest first.
        Some(s) => {
            let lambdas: Vec<String> = s.wavelengths().iter().map(|l| format!("{l:.6}")).collect();
            println!("# wavelengths (µm): {}", lambdas.join(" "));
            for &wo in &a.outgoing {
                let v = brdf.eval_spectral(optics, center, incident, wo, s.wavelengths())?;
                let line: Vec<String> = v.iter().map(|x| format!("{x:.9e}")).collect();
                println!("{}", line.join(" "));
            }
        }
        None => {
            for v in brdf.eval_many(optics, center, incident, a.brdf.wavelength, &a.outgoing)? {
                println!("{v:.9e}");
            }
        }
    }
    Ok(())
}
