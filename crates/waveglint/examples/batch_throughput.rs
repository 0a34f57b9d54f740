//! Times `WaveBrdf::eval_batch` on N queries (default 10⁶) over a generated
//! 1024² isotropic surface: the Rust side of the Python package's batch
//! benchmark (crates/waveglint-py/bench/batch.py builds the same queries).
//!
//! ```sh
//! cargo run --release -p waveglint --example batch_throughput -- 1000000
//! ```

use std::time::Instant;

use waveglint::heightfield::{Isotropic, Tile};
use waveglint::optics::Direction;
use waveglint::wave::{Optics, Query, WaveBrdf, WaveSettings};

/// Query i of the benchmark: x_c spread over the tile, ω_o around the mirror
/// direction of ω_i = (0.2, 0.1), λ = 0.5 µm.
fn query(i: u64) -> waveglint::Result<Query> {
    Ok(Query {
        center: [
            ((i * 7919) % 1000) as f64 + 0.5,
            ((i * 104_729) % 1000) as f64 + 0.5,
        ],
        incident: Direction::from_xy(0.2, 0.1)?,
        outgoing: Direction::from_xy(
            -0.2 + 0.1 * ((i % 101) as f64 / 100.0 - 0.5),
            -0.1 + 0.1 * ((i % 37) as f64 / 36.0 - 0.5),
        )?,
        wavelength: 0.5,
    })
}

fn main() -> waveglint::Result<()> {
    let n: u64 = match std::env::args().nth(1) {
        Some(a) => a
            .parse()
            .map_err(|_| waveglint::Error::Invalid(format!("'{a}' is not a query count")))?,
        None => 1_000_000,
    };
    let hf = Isotropic::default().tile(Tile::square(1024))?;
    let brdf = WaveBrdf::new(&hf, WaveSettings::default())?;
    let queries = (0..n).map(query).collect::<waveglint::Result<Vec<_>>>()?;
    let start = Instant::now();
    let f = brdf.eval_batch(Optics::Wave, &queries)?;
    let seconds = start.elapsed().as_secs_f64();
    let mean = f.iter().sum::<f64>() / n as f64;
    println!("{n} queries in {seconds:.3} s (mean f_r {mean:.6})");
    Ok(())
}
