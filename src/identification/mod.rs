//! The equivalent-force method: excitation signals ([`signal`]), the monomial basis
//! ([`basis`]), the fit metrics ([`metrics`]), the least-squares fit ([`fit`]), the
//! identification experiment ([`experiment`]: set-up and lumped-mass run), the pipeline from a
//! system to a coefficient file with its defaults ([`pipeline`]), spectra ([`spectrum`]), the
//! coefficient file ([`coefficients`]) and the identified model ([`equivalent`]); the
//! quality gate of a fit ([`quality`]), the fit reports ([`report`]) and the re-evaluation of
//! a coefficient file's recorded fits ([`verify`]).
pub mod basis;
pub mod coefficients;
pub mod equivalent;
pub mod equivalent_jacobian;
pub mod experiment;
pub mod fit;
pub mod memory;
pub mod metrics;
pub mod pipeline;
pub mod quality;
pub mod report;
pub mod signal;
pub mod spectrum;
pub mod spread;
pub mod verify;

use std::fmt;

/// Why an identification could not be done.
#[derive(Clone, Debug, PartialEq)]
pub struct IdentifyError(pub String);

impl fmt::Display for IdentifyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for IdentifyError {}
