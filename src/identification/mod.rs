//! The equivalent-force method: excitation signals ([`signal`]), the monomial basis
//! ([`basis`]), the least-squares identification ([`identify`]), spectra ([`spectrum`]), the
//! coefficient file ([`coefficients`]) and the identified model ([`equivalent`]).
pub mod basis;
pub mod coefficients;
pub mod equivalent;
pub mod identify;
pub mod signal;
pub mod spectrum;
