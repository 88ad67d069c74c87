//! The C ABI of Mooring.fmu: every function FMI 2.0 requires of a co-simulation FMU, and
//! nothing else, expanded by the generic slave for [`Mooring`] (the null checks,
//! `catch_unwind`, the state machine and the compile-time signature checks are the slave's:
//! see the `fmi2_slave` crate). The model itself is `mooring_fmu::fmu`.
//!
//! `fmu-build` packages this library as `binaries/<platform>/Mooring.<so|dll|dylib>`.

use mooring_fmu::fmu::instance::Mooring;

fmi2_slave::export_fmi2!(Mooring);
