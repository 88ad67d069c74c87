//! One module per subcommand; each has `Args` (clap) and `run`.
pub mod identify;
pub mod import_moordyn;
pub mod output;
pub mod predict;
pub mod report;
pub mod schema;
pub mod signal;
pub mod simulate;
pub mod spread;
pub mod static_cmd;
