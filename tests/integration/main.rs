//! The integration tests of the `mooring_fmu` package, one test binary: each file of this
//! directory is one module (one concern: the lumped-mass model, identification, the FMU through
//! the `fmi` crate, its raw ABI, ...), and cargo links and optimises the package's library into
//! one executable instead of one per file. Run one concern with its module's name as the
//! filter, e.g. `cargo test --release --test integration fmu_reliability::`.
//!
//! A new test file goes here with a `mod` line below.

#[path = "../common/mod.rs"]
mod common;

mod fmu_derivatives;
mod fmu_foreign_state;
mod fmu_import;
mod fmu_memory;
mod fmu_reliability;
mod fmu_spread3dof;
mod fmu_spread_equivalent;
mod identify;
mod implicit;
mod lumped;
mod memory;
mod moordyn_import;
mod schema;
mod spread;
mod spread_equivalent;
mod start;
