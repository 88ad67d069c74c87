//! The FMI 2.0 C types, as the exported functions use them (defined in the slave crate).

pub use fmi2_slave::ffi::*;
