//! The `mooring` command line's library: the report of the paper's test matrix and plotting.
//! Kept out of `mooring_fmu`, the library the FMU's cdylib links.
pub mod plot;
pub mod report;
