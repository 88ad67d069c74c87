//! mooring-fmu: a mooring system as a fast, embeddable force model.
//!
//! Data flows one way:
//! [`config`] -> ([`catenary`], [`statics`] | [`line`](mod@line), [`lumped`]) -> [`signal`] ->
//! [`identify`] (with [`basis`]) -> [`coefficients`] -> [`equivalent`] -> [`fmi2`].
//! Every force model implements [`model::ForceModel`]; the FMI layer ([`fmi2`]) is a thin
//! adapter over that trait and nothing below it knows of FMI.
//!
//! Units are SI everywhere (m, s, kg, N); conventions are those of `method.md`:
//! `R` is the horizontal reaction (positive restoring), `Fx = -R` the force on the vessel.

pub mod basis;
pub mod catenary;
pub mod coefficients;
pub mod config;
pub mod cputime;
pub mod equivalent;
pub mod estimator;
pub mod fmi2;
pub mod identify;
pub mod line;
pub mod lumped;
pub mod model;
pub mod motion;
pub mod number;
pub mod plot;
pub mod report;
pub mod seabed;
pub mod signal;
pub mod spectrum;
pub mod statics;
pub mod textfile;
