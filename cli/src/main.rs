//! `mooring`: the command-line interface.
use clap::{Parser, Subcommand};

mod commands;

/// Mooring-system force models: quasi-static catenary, lumped-mass dynamics and the
/// identified equivalent-force model.
#[derive(Parser)]
#[command(name = "mooring", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Static horizontal reaction R(x) of the system versus surge offset (CSV `x,R`).
    Static(commands::static_cmd::Args),
    /// Write an excitation motion (slow drift, Schroeder multisine, tones) as CSV `t,x,v,a`.
    Signal(commands::signal::Args),
    /// Identify the equivalent-force coefficients and write the coefficient file (JSON).
    Identify(commands::identify::Args),
    /// Compare an identified model with the lumped-mass model on a motion (CSV output).
    Predict(commands::predict::Args),
    /// Lumped-mass dynamics driven by a fairlead motion file (CSV `t,x,v,a,R,T_<line>...`).
    Simulate(commands::simulate::Args),
    /// Reproduce the paper's study on the three example systems: identification, validation
    /// and cross-case predictions, tables and figures (index.md, index.html, results.json).
    Report(commands::report::Args),
    /// Write the JSON Schema of the system file (docs/system.schema.json).
    Schema(commands::schema::Args),
    /// Convert a MoorDyn v2 input file (lines.dat) into a system file (JSON).
    ImportMoordyn(commands::import_moordyn::Args),
}

fn main() -> std::process::ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Static(a) => commands::static_cmd::run(a),
        Command::Signal(a) => commands::signal::run(a),
        Command::Identify(a) => commands::identify::run(a),
        Command::Predict(a) => commands::predict::run(a),
        Command::Simulate(a) => commands::simulate::run(a),
        Command::Report(a) => commands::report::run(a),
        Command::Schema(a) => commands::schema::run(a),
        Command::ImportMoordyn(a) => commands::import_moordyn::run(a),
    };
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            std::process::ExitCode::FAILURE
        }
    }
}
