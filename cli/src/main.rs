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
    /// Quasi-static loads: the surge curve R(x) (CSV `x,R`), or with --sweep/--pose the
    /// 3-DOF loads (CSV `x,y,psi,Fx,Fy,Fz,Mz,T_<line>...`).
    Static(commands::static_cmd::Args),
    /// The 3x3 horizontal stiffness matrix (x, y, psi) of the system at a pose.
    Stiffness(commands::static_cmd::StiffnessArgs),
    /// Write an excitation motion (slow drift, Schroeder multisine, tones) as CSV `t,x,v,a`.
    Signal(commands::signal::Args),
    /// Identify the equivalent-force coefficients and write the coefficient file (JSON).
    Identify(commands::identify::Args),
    /// Compare an identified model with the lumped-mass model on a motion (CSV output).
    Predict(commands::predict::Args),
    /// Lumped-mass dynamics driven by a motion file (CSV `t,x,v,a,R,T_<line>...` for a surge
    /// file, `t,x,y,psi,Fx,Fy,Fz,Mz,T_<line>...` for a 3-DOF file or with --spread).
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
        Command::Stiffness(a) => commands::static_cmd::run_stiffness(a),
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
