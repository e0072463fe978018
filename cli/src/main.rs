//! The `eel` command line: simulate the swimmer, optimise its gait, calibrate its coefficients.
use clap::{Parser, Subcommand};

mod calibrate;
mod config;
mod fonts;
mod optimize;
mod plot;
mod simulate;

#[derive(Parser)]
#[command(
    name = "eel",
    version,
    about = "The EelSwimmer model from the command line"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

// Parsed once per process, so the size of the largest variant costs nothing.
#[allow(clippy::large_enum_variant)]
#[derive(Subcommand)]
enum Command {
    /// Run one swim and report its cycle metrics (optionally CSV and a plot).
    Simulate(simulate::SimulateArgs),
    /// Optimise the gait.
    Optimize(optimize::OptimizeArgs),
    /// Fit hydro.cp, hydro.cd2, hydro.cf_scale to glide and steady-swimming data.
    Calibrate(calibrate::CalibrateArgs),
}

fn main() -> std::process::ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Simulate(args) => simulate::run(args),
        Command::Optimize(args) => optimize::run(args),
        Command::Calibrate(args) => calibrate::run(args),
    };
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            std::process::ExitCode::FAILURE
        }
    }
}
