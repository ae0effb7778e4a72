//! The command line: one module per subcommand, each with its typed arguments and a
//! `run` that returns the text for stdout (docs/cli.md).
//!
//! Every command computes everything first and writes only when all of it succeeded, so
//! an error leaves stdout (and `--output`, `--plot`) empty.

// Doc comments here are also the `--help` text, which names case-file sections such as
// [solver]: they are not links.
#![allow(rustdoc::broken_intra_doc_links)]

pub mod args;
pub mod attractors;
pub mod continuation;
pub mod error;
pub mod figures;
pub mod kh;
pub mod mesh_table;
pub mod model_arg;
pub mod modes;
pub mod output;
pub mod progress;
pub mod resonances;
pub mod solve;
pub mod stability_map;
pub mod sweep;
pub mod torque_sweep;

use clap::{Parser, Subcommand};

pub use error::CliError;

const EXIT_CODES: &str = "\
Exit status: 0 success; 1 the case or a value was refused, or a solve failed (the message \
on stderr names the key or flag; nothing is written to stdout or any file); 2 usage error \
(unknown command or option, a value of the wrong type).";

/// gearhbm: periodic vibration of spur gear pairs by harmonic balance (He, Rook & Singh 2008).
#[derive(Parser, Debug)]
#[command(name = "gearhbm", version, about, long_about = None, after_help = EXIT_CODES)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// The periodic response at one speed: DTE harmonics, mesh loads, friction, bearings,
    /// stability.
    #[command(after_help = EXIT_CODES)]
    Solve(solve::SolveArgs),
    /// DTE (and bearing) mesh harmonics over a speed range, one CSV row per speed.
    #[command(after_help = EXIT_CODES)]
    Sweep(sweep::SweepArgs),
    /// The harmonic matrix K_h and its right-hand side at one speed, as JSON.
    #[command(after_help = EXIT_CODES)]
    Kh(kh::KhArgs),
    /// Natural frequencies (Eq. 17) and critical speeds, as JSON.
    #[command(after_help = EXIT_CODES)]
    Modes(modes::ModesArgs),
    /// Resonances over a speed range from the poles of the harmonic pencil (speed, mesh
    /// harmonic, natural frequency, modal damping ratio, pole).
    #[command(after_help = EXIT_CODES)]
    Resonances(resonances::ResonancesArgs),
    /// Mesh harmonics over a pinion torque range, the stiffness recomputed per torque from
    /// the gear geometry ([mesh.stiffness] kind = "geometry"); CSV.
    #[command(after_help = EXIT_CODES)]
    TorqueSweep(torque_sweep::TorqueSweepArgs),
    /// The per-pair stiffness k_i(tau), load shares and loaded static transmission error
    /// from the gear geometry at one torque; CSV.
    #[command(after_help = EXIT_CODES)]
    MeshTable(mesh_table::MeshTableArgs),
    /// The largest Floquet multiplier over speed × one case key (parametric stability
    /// chart), as CSV and optionally as a figure.
    #[command(after_help = EXIT_CODES)]
    StabilityMap(stability_map::StabilityMapArgs),
    /// With [contact] model = "backlash": the branch of periodic solutions from one speed
    /// to another, through its folds, each point with its stability.
    #[command(after_help = EXIT_CODES)]
    Continue(continuation::ContinueArgs),
    /// With [contact] model = "backlash": the stable periodic orbits at one speed and the
    /// share of a grid of initial states each attracts (basins of attraction).
    #[command(after_help = EXIT_CODES)]
    Attractors(attractors::AttractorsArgs),
    /// The paper's figures for a case (SVG, PNG with --png), each with its data as CSV.
    #[command(after_help = EXIT_CODES)]
    Figures(figures::FiguresArgs),
}

/// Runs the command; returns what to print on stdout.
pub fn run(cli: Cli) -> Result<String, CliError> {
    match &cli.command {
        Command::Solve(a) => solve::run(a),
        Command::Sweep(a) => sweep::run(a),
        Command::Kh(a) => kh::run(a),
        Command::Modes(a) => modes::run(a),
        Command::Resonances(a) => resonances::run(a),
        Command::TorqueSweep(a) => torque_sweep::run(a),
        Command::MeshTable(a) => mesh_table::run(a),
        Command::StabilityMap(a) => stability_map::run(a),
        Command::Figures(a) => figures::run(a),
        Command::Continue(a) => continuation::run(a),
        Command::Attractors(a) => attractors::run(a),
    }
}
