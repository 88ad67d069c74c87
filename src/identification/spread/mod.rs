//! The equivalent model of a whole spread, identified line by line
//! (docs/method.md "Equivalent model for a spread"):
//! * the distinct lines and their canonical one-line systems ([`lines`]);
//! * a line's own frame, its kinematics and the split of its force ([`frame`]);
//! * the analytic three-degree-of-freedom motion and the lumped-mass record under it
//!   ([`record`]);
//! * one line's model: exact quasi-static in-line and vertical force, identified in-line and
//!   transverse remainders with filter states ([`line_model`]), and its identification
//!   ([`identify`]);
//! * the composed model of the spread ([`composed`]), a whole spread's identification
//!   ([`system`]), the coefficient file version 3 ([`file`]) and the validation against the
//!   lumped-mass spread ([`validate`]).
pub mod composed;
pub mod file;
pub mod frame;
pub mod identify;
pub mod line_model;
pub mod lines;
pub mod record;
pub mod system;
pub mod validate;
