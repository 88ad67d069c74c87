//! mooring-fmu: a mooring system as a fast, embeddable force model.
//!
//! Data flows one way, and the module tree shows it:
//! [`io`] (system files, motions, bounded file reading) -> [`physics`] (catenary, statics,
//! seabed, line, lumped mass) -> [`identification`] (signals, basis, fit, coefficients, the
//! equivalent model) -> [`fmu`] (the FMI adapter). Every force model implements
//! [`model::ForceModel`]; the FMI adapter drives models only through that trait and nothing
//! below it knows of FMI.
//!
//! Units are SI everywhere (m, s, kg, N); conventions are those of `docs/method.md`:
//! `R` is the horizontal reaction (positive restoring), `Fx = -R` the force on the vessel.

pub mod cputime;
pub mod fmu;
pub mod identification;
pub mod io;
pub mod model;
pub mod physics;
