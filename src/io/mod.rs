//! Input and output: the system file, the one CSV reading policy ([`csv`]) and the files read
//! under it (motions, [`motion`]; kinematics-and-force records, [`dataset`]), bounded
//! text-file reading and the formatting of numbers in messages.
pub mod config;
pub mod csv;
pub mod dataset;
pub mod motion;
pub mod number;
pub mod schema;
pub mod textfile;
