//! One module per subcommand; each has `Args` (clap) and `run`.
pub mod output;
pub mod simulate;
pub mod static_cmd;
