//! The memory model of the mooring reaction:
//! `R(t) = R_qs(x) + sum_n c_n phi_n(x, v, a, z_1..z_m)` [N], positive restoring, with
//! * `R_qs(x)` the system's exact quasi-static (elastic catenary with seabed) reaction,
//!   tabulated with a stated interpolation error ([`quasistatic`]);
//! * `z_k` [m/s] the fairlead velocity through first-order low-pass filters
//!   `dz_k/dt = (v - z_k) / tau_k`, stepped exactly ([`filters`]);
//! * `phi_n` monomials over `x, v, a, z_1..z_m` ([`terms`]), fitted by linear least squares
//!   ([`identify`]); the model ([`model`]) implements [`crate::model::ForceModel`]; the
//!   coefficient file version 2 ([`file`]).
pub mod file;
pub mod filters;
pub mod identify;
pub mod jacobian;
pub mod model;
pub mod quasistatic;
pub mod terms;
