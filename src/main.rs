//! `tribodem`: run, replay and inspect DEM experiments for tribology.

mod analytics;
mod calibrate;
mod converge;
mod diagnose;
mod inspect;
mod interrupt;
mod output;
mod parametric;
mod render;
mod report;
mod restart;
mod run;
mod simulated;
mod sweep;

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

/// Numerical tribology with the discrete element method.
#[derive(Parser, Debug)]
#[command(name = "tribodem", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Run an experiment and record every step to MCAP.
    Run(run::RunArgs),
    /// Summarise a recording, export its channels, or re-run it and check it bit for bit.
    Replay(inspect::ReplayArgs),
    /// Show what a recording holds (metadata, channels, completeness).
    Inspect {
        /// The recording (.mcap).
        file: PathBuf,
    },
    /// Hertz contact analytics: contact size, pressures, stresses, indentation, cone crack.
    Hertz(analytics::HertzArgs),
    /// Convert between a cohesive law (force F_c, attraction distance d_w) and the work of
    /// adhesion W (J/m²) a bead of radius R measures on it (MoS2 study Eq. 1, Derjaguin):
    /// W = N_c F_c / (2π R), N_c = 2√(2(R + d/2) d_w)/d discs within d_w.
    Cohesion(analytics::CohesionArgs),
    /// Run the validation suite (docs/VALIDATION.md cases) and print expected vs obtained.
    Validate(analytics::ValidateArgs),
    /// Calibrate a bonded material's micro-parameters by virtual tests (L27 design,
    /// Pearson table, regression, inverse solve, fine-tuning); resumable.
    Calibrate(calibrate::CalibrateArgs),
    /// Run a wear scenario over loads × sliding speeds in parallel: mean COF table and plot.
    Sweep(sweep::SweepArgs),
    /// The numerical error of a wear scenario's results: run it once per value of the mass
    /// scaling, time step, 2D thickness or seed, and report how each per-cycle quantity moves.
    Converge(converge::ConvergeArgs),
    /// Run a bead-on-coating scenario for several values of one law parameter and plot the
    /// force–displacement curves together (the MoS2 study's Fig. 10).
    Parametric(parametric::ParametricArgs),
    /// Render particle frames of a recording as PNG (and a GIF animation).
    Render(render::RenderArgs),
    /// Plot recorded channels (TOPIC:FIELD) as an SVG line plot.
    Plot(render::PlotArgs),
    /// Run one virtual test (compression, tension, bending, notched_bending, brazilian)
    /// of a bonded material and print its readings.
    MaterialTest(calibrate::MaterialTestArgs),
    /// Diagnose a lab recording against a model: calibrate the baseline with its instrument,
    /// locate the mismatch, attribute it to a mechanism, refit and report.
    Diagnose(diagnose::DiagnoseArgs),
    /// Generate lab-like cases with known contents and score the diagnosis on them
    /// (attribution rate, false-positive rate).
    DiagnoseBench(diagnose::DiagnoseBenchArgs),
    /// Turn a simulated bead's force–displacement (an `indentation` measurement) into a lab
    /// case with noise, offset and drift: case.ron, recording.csv and truth.json.
    MakeCase(simulated::MakeCaseArgs),
}

fn main() -> ExitCode {
    // large blocks in mappings of their own (see the module for why)
    tribodem_core::placement::fix_mmap_threshold();
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run(args) => run::run(args),
        Command::Replay(args) => inspect::replay(args),
        Command::Inspect { file } => inspect::inspect(&file),
        Command::Hertz(args) => analytics::hertz(args),
        Command::Cohesion(args) => analytics::cohesion(args),
        Command::Validate(args) => analytics::validate(args),
        Command::Calibrate(args) => calibrate::calibrate(args),
        Command::Render(args) => render::render(args),
        Command::Sweep(args) => sweep::sweep(args),
        Command::Converge(args) => converge::converge(args),
        Command::Parametric(args) => parametric::parametric(args),
        Command::Plot(args) => render::plot(args),
        Command::MaterialTest(args) => calibrate::material_test(args),
        Command::Diagnose(args) => diagnose::diagnose(args),
        Command::DiagnoseBench(args) => diagnose::bench(args),
        Command::MakeCase(args) => simulated::make_case(args),
    };
    let code = match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    };
    match output::finish() {
        Some(e) => {
            eprintln!("error: cannot write to standard output: {e}");
            ExitCode::from(2)
        }
        None => code,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn cli_is_well_formed() {
        Cli::command().debug_assert();
    }
}
