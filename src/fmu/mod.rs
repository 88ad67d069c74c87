//! The FMI 2.0 Co-Simulation layer: a thin adapter from the FMI C ABI to [`ForceModel`].
//!
//! * [`exports`]: the `extern "C"` functions of the FMU (the only symbols the cdylib exports);
//! * [`instance`]: the per-instance state machine (safe Rust);
//! * [`variables`]: the value references (stable, documented there);
//! * [`state`]: FMU-state snapshots and their versioned byte format;
//! * [`resources`]: resource location, GUID, and the model factory trait;
//! * [`models`]: the factory of the shipped models (equivalent and lumped mass);
//! * [`logger`]: the host's logger callback and the log categories.
//!
//! `unsafe` code exists only in this module, each block with a `SAFETY` comment.
//!
//! [`ForceModel`]: crate::model::ForceModel

pub mod estimator;
pub mod exports;
pub mod ffi;
pub mod instance;
pub mod logger;
pub mod models;
pub mod resources;
pub mod state;
pub mod variables;

/// The FMU's `modelIdentifier`: the shared library inside the FMU is
/// `binaries/linux64/Mooring.so`.
pub const MODEL_IDENTIFIER: &str = "Mooring";
