//! The Mooring FMU: an adapter from the generic FMI 2.0 Co-Simulation slave (`fmi2_slave`) to
//! [`ForceModel`].
//!
//! * the `extern "C"` functions of the FMU are expanded by `fmi2_slave::export_fmi2!` for
//!   [`instance::Mooring`] in the crate `mooring-fmu-binary` (`build-support/fmu-binary/`), the cdylib;
//! * [`instance`]: the model the slave serves: variables, the run state (one struct), model
//!   building;
//! * [`variables`]: the value references (stable, documented there);
//! * [`resources`]: resource files, GUID and fingerprint, and the model factory trait;
//! * [`models`]: the factory of the shipped models (equivalent and lumped mass);
//! * [`range`]: the equivalent mode's `range_ratio`, its gradient and the range warning;
//! * [`derivatives`]: `fmi2GetDirectionalDerivative`, the value references on the models'
//!   Jacobians;
//! * [`estimator`]: the acceleration estimated from velocity samples;
//! * [`ffi`]: the C types (the slave's).
//!
//! Everything here is safe Rust: the C ABI (pointers, `catch_unwind`) is the slave crate's.
//!
//! [`ForceModel`]: crate::model::ForceModel

pub mod derivatives;
pub mod estimator;
pub mod ffi;
pub mod instance;
pub mod models;
pub mod range;
pub mod resources;
pub mod validity;
pub mod variables;

/// The FMU's `modelIdentifier`: the shared library inside the FMU is
/// `binaries/linux64/Mooring.so`.
pub const MODEL_IDENTIFIER: &str = "Mooring";
