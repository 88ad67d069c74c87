//! Input and output: the system file, the one CSV reading policy ([`csv`]) and the files read
//! under it (motions, [`motion`]; kinematics-and-force records, [`dataset`]), bounded
//! text-file reading ([`textfile`]), the one writer of output files ([`output`]) and the
//! formatting of numbers in messages.
pub mod config;
mod config_check;
pub mod csv;
pub mod dataset;
pub mod moordyn;
pub mod motion;
pub mod motion_check;
pub mod number;
pub mod output;
pub mod schema;
pub mod textfile;
