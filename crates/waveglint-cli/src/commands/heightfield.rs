//! `waveglint heightfield generate|info|preview|convert|fill|level|crop|resample|periodize`.

use std::path::{Path, PathBuf};

use clap::{Args, Subcommand};
use waveglint::heightfield::{
    write_preview_png, Brushed, Isotropic, MeasuredLike, Measurement, Periodize, Scratched, Tile,
    MAX_HOLES, MAX_LEVEL_ORDER, MAX_SIDE,
};
use waveglint::Heightfield;

use crate::args::{
    finite, heightfield_path, index_pair, non_negative, pair, png_path, positive, size, texel,
};
use crate::failure::Failure;

#[derive(Subcommand, Debug)]
pub enum HeightfieldCommand {
    /// Generate one of the paper's three kinds of surface (seeded, periodic)
    Generate {
        #[command(subcommand)]
        kind: Kind,
    },
    /// Print size, spacing, invalid points, height and slope statistics and the ISO 25178-2 areal parameters
    Info {
        /// Heightfield file (EXR, 16-bit PNG, .npy, X3P or GSF)
        file: PathBuf,
        #[command(flatten)]
        read: Read,
        /// Fill invalid points (Laplace interpolation) before the statistics
        #[arg(long)]
        fill: bool,
    },
    /// Write a colour-mapped PNG of the heights (paper Fig. 8)
    Preview {
        /// Heightfield file (EXR, 16-bit PNG, .npy, X3P or GSF)
        file: PathBuf,
        /// The PNG to write
        #[arg(long, value_name = "P.png", value_parser = png_path)]
        out: PathBuf,
        /// Heights are file values times this (µm per unit)
        #[arg(long, value_name = "µm", default_value_t = 1.0, value_parser = finite, allow_negative_numbers = true)]
        vertical_scale: f64,
    },
    /// Convert between formats (.x3p, .gsf, .exr, .npy; PNG in), keeping invalid points, spacing and origin where the format can
    Convert {
        #[command(flatten)]
        io: InOut,
        #[command(flatten)]
        read: Read,
    },
    /// Fill invalid points by Laplace interpolation (valid points kept, zero slope across the edges)
    Fill {
        #[command(flatten)]
        io: InOut,
    },
    /// Subtract the least-squares plane, or polynomial of a given order, of the valid points
    Level {
        #[command(flatten)]
        io: InOut,
        /// Polynomial order: 0 the mean, 1 a plane, 2 a bow, up to 10
        #[arg(long, default_value_t = 1, value_parser = crate::args::count(0, MAX_LEVEL_ORDER as u32, "a polynomial order"))]
        order: u32,
    },
    /// Keep a rectangle of points
    Crop {
        #[command(flatten)]
        io: InOut,
        /// First column and row kept
        #[arg(long, value_name = "COL,ROW", value_parser = index_pair)]
        from: [usize; 2],
        /// Points kept: N, or WxH
        #[arg(long, value_parser = size(16384))]
        size: [usize; 2],
    },
    /// Resample onto square texels by bicubic (Catmull-Rom) interpolation
    Resample {
        #[command(flatten)]
        io: InOut,
        /// The new texel size in µm
        #[arg(long, value_name = "µm", value_parser = texel, allow_negative_numbers = true)]
        texel: f64,
    },
    /// Make the map tile: mirrored tiling (2W x 2H) or a blend window (W and H shorter by its width)
    #[command(group(clap::ArgGroup::new("how").required(true).args(["mirror", "blend"])))]
    Periodize {
        #[command(flatten)]
        io: InOut,
        /// The map beside its mirror images: continuous heights, slopes flip at the seams
        #[arg(long)]
        mirror: bool,
        /// Cross-fade the last WIDTH µm of each axis into the first: continuous heights and slopes
        #[arg(long, value_name = "WIDTH", value_parser = positive, allow_negative_numbers = true)]
        blend: Option<f64>,
    },
}

/// The input and output of a preparation step.
#[derive(Args, Debug)]
pub struct InOut {
    /// Input file (.x3p, .gsf, .exr, .npy, or 16-bit PNG)
    input: PathBuf,
    /// Output file (.x3p, .gsf, .exr or .npy)
    #[arg(value_parser = heightfield_path)]
    out: PathBuf,
}

/// How to read an input's units.
#[derive(Args, Debug)]
pub struct Read {
    /// Texel size in µm [default: the file's own spacing, else 1]
    #[arg(long, value_name = "µm", value_parser = texel, allow_negative_numbers = true)]
    texel: Option<f64>,
    /// Heights are file values times this (µm per unit)
    #[arg(long, value_name = "µm", default_value_t = 1.0, value_parser = finite, allow_negative_numbers = true)]
    vertical_scale: f64,
}

impl Read {
    fn load(&self, path: &Path) -> waveglint::Result<Measurement> {
        Measurement::load_with(path, self.texel, self.vertical_scale)
    }
}

/// Options every generated kind shares.
#[derive(Args, Debug)]
pub struct Common {
    /// Size in texels: N, or WxH, each side up to the generators' limit
    #[arg(long, value_parser = size(MAX_SIDE), default_value = "1024")]
    size: [usize; 2],
    /// The file to write (.exr, .npy, .x3p or .gsf)
    #[arg(long, value_name = "F.exr", value_parser = heightfield_path)]
    out: PathBuf,
    /// Texel size in µm
    #[arg(long, value_name = "µm", default_value_t = 1.0, value_parser = texel, allow_negative_numbers = true)]
    texel: f64,
    /// Random seed: the same seed gives the same surface
    #[arg(long, default_value_t = 1)]
    seed: u64,
}

#[derive(Subcommand, Debug)]
pub enum Kind {
    /// Isotropic bumps: Gaussian noise with a Gaussian autocorrelation h² exp(−r²/ℓ²)
    Isotropic {
        #[command(flatten)]
        common: Common,
        /// rms height h in µm [default: 0.25]
        #[arg(long, value_name = "µm", value_parser = positive, allow_negative_numbers = true)]
        rms_height: Option<f64>,
        /// Correlation length ℓ in µm [default: 10]
        #[arg(long, value_name = "µm", value_parser = positive, allow_negative_numbers = true)]
        correlation: Option<f64>,
    },
    /// Brushed metal: long correlation along the brush, short across, plus fine noise
    Brushed {
        #[command(flatten)]
        common: Common,
        /// rms height of the brushing in µm [default: 0.1]
        #[arg(long, value_name = "µm", value_parser = positive, allow_negative_numbers = true)]
        rms_height: Option<f64>,
        /// Correlation length along the brush in µm [default: 200]
        #[arg(long, value_name = "µm", value_parser = positive, allow_negative_numbers = true)]
        length_along: Option<f64>,
        /// Correlation length across the brush in µm [default: 2]
        #[arg(long, value_name = "µm", value_parser = positive, allow_negative_numbers = true)]
        length_across: Option<f64>,
        /// Brush direction in degrees from the x axis [default: 90, grooves along y]
        #[arg(long, value_name = "deg", value_parser = finite, allow_negative_numbers = true)]
        direction: Option<f64>,
        /// rms height of the added isotropic noise in µm (0: none) [default: 0.01]
        #[arg(long, value_name = "µm", value_parser = non_negative, allow_negative_numbers = true)]
        noise_rms: Option<f64>,
        /// Correlation length of the added noise in µm [default: 1]
        #[arg(long, value_name = "µm", value_parser = positive, allow_negative_numbers = true)]
        noise_correlation: Option<f64>,
    },
    /// Scratched metal: random straight scratches over isotropic noise
    Scratched {
        #[command(flatten)]
        common: Common,
        /// Number of scratches [default: 200 per 1024 × 1024 µm of tile, at least 1]
        #[arg(long)]
        count: Option<usize>,
        /// Typical scratch depth in µm [default: 0.2]
        #[arg(long, value_name = "µm", value_parser = positive, allow_negative_numbers = true)]
        depth: Option<f64>,
        /// Typical scratch width in µm [default: 1]
        #[arg(long, value_name = "µm", value_parser = positive, allow_negative_numbers = true)]
        width: Option<f64>,
        /// Typical scratch length in µm [default: 300]
        #[arg(long, value_name = "µm", value_parser = positive, allow_negative_numbers = true)]
        length: Option<f64>,
        /// rms height of the isotropic noise underneath in µm (0: none) [default: 0.01]
        #[arg(long, value_name = "µm", value_parser = non_negative, allow_negative_numbers = true)]
        noise_rms: Option<f64>,
        /// Correlation length of the noise in µm [default: 1]
        #[arg(long, value_name = "µm", value_parser = positive, allow_negative_numbers = true)]
        noise_correlation: Option<f64>,
    },
    /// A stand-in for a measurement: the brushed surface cut so that it does not tile, with a tilt, a bow and missing points (write it as .x3p)
    MeasuredLike {
        #[command(flatten)]
        common: Common,
        /// Tilt: slope along x and y [default: 0.002,-0.001]
        #[arg(long, value_name = "X,Y", value_parser = pair, allow_hyphen_values = true)]
        tilt: Option<[f64; 2]>,
        /// Bow: the paraboloid's rise from the middle to the middle of each edge, µm [default: 0.3]
        #[arg(long, value_name = "µm", value_parser = finite, allow_negative_numbers = true)]
        bow: Option<f64>,
        /// Probability that a point is missing [default: 0.005]
        #[arg(long, value_parser = non_negative)]
        dropout: Option<f64>,
        /// Number of missing discs [default: 3]
        #[arg(long, value_parser = crate::args::count(0, MAX_HOLES as u32, "a number of discs"))]
        holes: Option<u32>,
    },
}

/// Runs a heightfield command. Values that only the library can judge (a
/// tile that comes out flat, a crop past the edge, a blend wider than the
/// map) are still the flags' fault: exit code 2.
pub fn run(cmd: HeightfieldCommand) -> Result<(), Failure> {
    match cmd {
        HeightfieldCommand::Generate { kind } => generate(kind).map_err(Failure::of_flags),
        HeightfieldCommand::Info { file, read, fill } => Ok(info(&file, &read, fill)?),
        HeightfieldCommand::Preview {
            file,
            out,
            vertical_scale,
        } => {
            let hf = Heightfield::load(&file, None, vertical_scale)?;
            write_preview_png(&hf, &out)?;
            eprintln!("wrote {}", out.display());
            Ok(())
        }
        HeightfieldCommand::Convert { io, read } => Ok(io.write(&read.load(&io.input)?)?),
        HeightfieldCommand::Fill { io } => {
            let m = io.read()?;
            let filled = m.fill()?;
            eprintln!("filled {} invalid points", m.invalid_count());
            Ok(io.write(&filled)?)
        }
        HeightfieldCommand::Level { io, order } => {
            Ok(io.write(&io.read()?.level(order as usize)?)?)
        }
        HeightfieldCommand::Crop { io, from, size } => {
            let m = io.read()?;
            let cropped = m
                .crop(from[0], from[1], size[0], size[1])
                .map_err(Failure::of_flags)?;
            Ok(io.write(&cropped)?)
        }
        HeightfieldCommand::Resample { io, texel } => Ok(io.write(&io.read()?.resample(texel)?)?),
        HeightfieldCommand::Periodize { io, mirror, blend } => {
            let how = match (mirror, blend) {
                (_, Some(width)) => Periodize::Blend { width },
                _ => Periodize::Mirror,
            };
            let m = io.read()?;
            // Invalid points are the file's fault; with none, a refusal is
            // the blend's.
            let complete = m.invalid_count() == 0;
            let periodic = m.periodize(how).map_err(|e| match complete {
                true => Failure::of_flags(e),
                false => e.into(),
            })?;
            Ok(io.write(&periodic)?)
        }
    }
}

impl InOut {
    fn read(&self) -> waveglint::Result<Measurement> {
        Measurement::load(&self.input)
    }
    fn write(&self, m: &Measurement) -> waveglint::Result<()> {
        m.save(&self.out)?;
        eprintln!("wrote {} ({})", self.out.display(), describe(m));
        Ok(())
    }
}

/// "W x H points of dx x dy µm, N invalid".
fn describe(m: &Measurement) -> String {
    let [dx, dy] = m.spacing();
    format!(
        "{} x {} points of {dx} x {dy} µm, {} invalid",
        m.width(),
        m.height(),
        m.invalid_count()
    )
}

fn info(file: &Path, read: &Read, fill: bool) -> waveglint::Result<()> {
    let mut m = read.load(file)?;
    println!("{}", file.display());
    let [x0, y0] = m.origin();
    println!("points      {}, first at ({x0}, {y0}) µm", describe(&m));
    if fill && m.invalid_count() > 0 {
        m = m.fill()?;
        println!("            (invalid points filled by Laplace interpolation below)");
    }
    if m.invalid_count() > 0 {
        println!("statistics  need every point: pass --fill, or run `waveglint heightfield fill`");
        return Ok(());
    }
    // The periodic statistics the BRDF sees, where the texels are square.
    match m.to_heightfield() {
        Ok(hf) => println!("{}", hf.stats()),
        Err(e) => println!("statistics  not shown: {e}"),
    }
    match m.areal_parameters() {
        Ok(p) => println!("{p}"),
        Err(e) => println!("ISO 25178   not shown: {e}"),
    }
    Ok(())
}

fn generate(kind: Kind) -> waveglint::Result<()> {
    let (hf, out) = match kind {
        Kind::MeasuredLike {
            common,
            tilt,
            bow,
            dropout,
            holes,
        } => {
            let d = MeasuredLike::default();
            let g = MeasuredLike {
                tilt: tilt.unwrap_or(d.tilt),
                bow: bow.unwrap_or(d.bow),
                dropout: dropout.unwrap_or(d.dropout),
                holes: holes.map_or(d.holes, |n| n as usize),
                ..d
            };
            let [w, h] = common.size;
            let m = g.generate(w, h, common.texel, common.seed)?;
            m.save(&common.out)?;
            eprintln!("wrote {} ({})", common.out.display(), describe(&m));
            return Ok(());
        }
        Kind::Isotropic {
            common,
            rms_height,
            correlation,
        } => {
            let d = Isotropic::default();
            let g = Isotropic {
                rms_height: rms_height.unwrap_or(d.rms_height),
                correlation: correlation.unwrap_or(d.correlation),
            };
            (
                make(&common, |w, h, l, s| g.generate(w, h, l, s))?,
                common.out,
            )
        }
        Kind::Brushed {
            common,
            rms_height,
            length_along,
            length_across,
            direction,
            noise_rms,
            noise_correlation,
        } => {
            let d = Brushed::default();
            let g = Brushed {
                rms_height: rms_height.unwrap_or(d.rms_height),
                length_along: length_along.unwrap_or(d.length_along),
                length_across: length_across.unwrap_or(d.length_across),
                direction_deg: direction.unwrap_or(d.direction_deg),
                noise_rms: noise_rms.unwrap_or(d.noise_rms),
                noise_correlation: noise_correlation.unwrap_or(d.noise_correlation),
            };
            (
                make(&common, |w, h, l, s| g.generate(w, h, l, s))?,
                common.out,
            )
        }
        Kind::Scratched {
            common,
            count,
            depth,
            width,
            length,
            noise_rms,
            noise_correlation,
        } => {
            let d = Scratched::default();
            let [width_texels, height_texels] = common.size;
            let tile = Tile {
                width: width_texels,
                height: height_texels,
                texel: common.texel,
                seed: 0,
            };
            let g = Scratched {
                count: count.unwrap_or_else(|| Scratched::default_count(tile)),
                depth: depth.unwrap_or(d.depth),
                width: width.unwrap_or(d.width),
                length: length.unwrap_or(d.length),
                noise_rms: noise_rms.unwrap_or(d.noise_rms),
                noise_correlation: noise_correlation.unwrap_or(d.noise_correlation),
            };
            (
                make(&common, |w, h, l, s| g.generate(w, h, l, s))?,
                common.out,
            )
        }
    };
    hf.save(&out)?;
    eprintln!("wrote {}", out.display());
    println!("{}", hf.stats());
    Ok(())
}

fn make(
    c: &Common,
    f: impl Fn(usize, usize, f64, u64) -> waveglint::Result<Heightfield>,
) -> waveglint::Result<Heightfield> {
    f(c.size[0], c.size[1], c.texel, c.seed)
}
