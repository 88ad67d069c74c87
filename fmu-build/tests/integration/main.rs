//! The integration tests of the packager `fmu-build`, one test binary (one module per file:
//! its options, its refusals, reproducible archives, the quality gate of an identification, the
//! checks of a given coefficient file and of the libraries), so cargo links one executable
//! instead of one per file. One concern: `cargo test --release -p fmu-build --test integration
//! refuse::`. A new test file goes here with a `mod` line below; [`common`] holds what they
//! share (the real libraries the packager packages).

mod common;
mod gate;
mod given;
mod libraries;
mod options;
mod outputs;
mod refuse;
mod reproducible;
