//! Input and output: the system file, motion files, bounded text-file reading and the
//! formatting of numbers in messages.
pub mod config;
pub mod motion;
pub mod number;
pub mod textfile;
