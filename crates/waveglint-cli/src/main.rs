//! `waveglint`: the command-line program. Argument parsing, progress and
//! messages only; the physics lives in the `waveglint` library.

mod args;
mod commands;
mod failure;
mod paper_scenes;
mod patch;
mod progress;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

use commands::{
    animate, assemble, bench, demo, envmap, eval, figures, heightfield, lobe, render, scene,
};

/// Huge pages behind the large tables renders read at random (BENCHMARKS.md,
/// "Table 1 on the AVX2 host, and huge pages …").
#[global_allocator]
static ALLOC: waveglint::memory::HugePageAlloc = waveglint::memory::HugePageAlloc;

/// Wave-optics reflection from micron-scale surface detail (Yan et al., SIGGRAPH 2018).
#[derive(Parser, Debug)]
#[command(name = "waveglint", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Generate, inspect and preview heightfields
    Heightfield {
        #[command(subcommand)]
        command: heightfield::HeightfieldCommand,
    },
    /// Render the BRDF of one coherence area as an image over the projected hemisphere
    Lobe(lobe::LobeArgs),
    /// Print f_r for given outgoing directions, one line each
    Eval(eval::EvalArgs),
    /// Generate surfaces and lobes to look at: everything a newcomer needs to see it work
    Demo(demo::DemoArgs),
    /// Regenerate the paper's lobe figures (Figs. 9, 10, 11, a wavelength sweep) into an HTML page
    Figures(figures::FiguresArgs),
    /// Render a scene (Mitsuba 3 XML subset) with wave-optics surfaces: point, area and environment light, direct and indirect
    Render(render::RenderArgs),
    /// Render frames of a scene in which one <default> (e.g. a light's position) moves linearly, and an animated PNG of them
    Animate(animate::AnimateArgs),
    /// Put the parts of a frame rendered in tiles (render --tiles N --tile I, on many machines) together into the frame
    Assemble(assemble::AssembleArgs),
    /// Make the files the paper's scenes in scenes/ open (meshes, the studio environment)
    Scene {
        #[command(subcommand)]
        command: scene::SceneCommand,
    },
    /// Make environment maps (the grey studio)
    Envmap {
        #[command(subcommand)]
        command: envmap::EnvmapCommand,
    },
    /// Measure the figures of BENCHMARKS.md on data generated on the fly
    Bench(bench::BenchArgs),
}

fn main() -> ExitCode {
    // A closed pipe (`waveglint heightfield info F | head`) ends the program
    // quietly, as it does other Unix tools; Rust ignores SIGPIPE, and
    // println! then panicked.
    // SAFETY: sets a signal's disposition to its default before any other
    // thread exists; no handler runs Rust code.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion)
                || e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
            {
                let _ = e.print();
                return if e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
                    ExitCode::from(2)
                } else {
                    ExitCode::SUCCESS
                };
            }
            // One line: clap's first, without its usage and hints; where
            // it ends in a colon (missing arguments), with the indented
            // lines that follow it (the arguments).
            let text = e.to_string();
            let mut lines = text.lines().skip_while(|l| l.trim().is_empty());
            let mut line = lines.next().unwrap_or("error").to_string();
            if line.ends_with(':') {
                let items: Vec<&str> = lines
                    .take_while(|l| l.starts_with(' ') && !l.trim().is_empty())
                    .map(str::trim)
                    .collect();
                line = format!("{line} {}", items.join(", "));
            }
            eprintln!("{}", line.trim_end());
            return ExitCode::from(2);
        }
    };
    let result = match cli.command {
        Command::Heightfield { command } => heightfield::run(command),
        Command::Lobe(a) => lobe::run(a),
        Command::Eval(a) => eval::run(a),
        // Every input of these is a flag.
        Command::Demo(a) => demo::run(a).map_err(failure::Failure::of_flags_boxed),
        Command::Bench(a) => bench::run(a).map_err(failure::Failure::of_flags_boxed),
        Command::Figures(a) => figures::run(a).map_err(failure::Failure::of_flags),
        Command::Render(a) => render::run(a),
        Command::Animate(a) => animate::run(a),
        Command::Assemble(a) => assemble::run(a),
        Command::Scene { command } => scene::run(command).map_err(failure::Failure::from),
        Command::Envmap { command } => envmap::run(command).map_err(failure::Failure::from),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", e.message());
            ExitCode::from(e.code())
        }
    }
}
