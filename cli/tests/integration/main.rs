//! The integration tests of the `mooring` CLI, one test binary (one module per file: the
//! commands' errors, identification quality, motion checks, outputs kept on failure, the
//! report), so cargo links one executable instead of one per file. One concern: `cargo test
//! --release -p mooring-cli --test integration report::`. A new test file goes here with a
//! `mod` line below.

mod cli_errors;
mod common;
mod identify_quality;
mod motion_check;
mod outputs;
mod per_line_experiment;
mod report;
mod spread_compare;
