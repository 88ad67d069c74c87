//! The physics of one mooring system: the vessel kinematics ([`kinematics`]), the elastic catenary with seabed contact
//! ([`catenary`], [`statics`]), the seabed contact law ([`seabed`]) and the lumped-mass
//! cable dynamics: the vector type ([`vector`]), the segment tension law ([`segment`]), the
//! nodal force assembly ([`node`]), one line's state and time step ([`line`]), its static
//! equilibrium ([`static_shape`], with the block-tridiagonal solver [`tridiagonal`]) and the
//! system of lines ([`lumped`]).
pub mod catenary;
pub mod kinematics;
pub mod line;
pub mod lumped;
pub mod multisection;
pub mod node;
pub mod seabed;
pub mod sections;
pub mod segment;
pub mod spread;
pub mod static_shape;
pub mod statics;
pub mod tridiagonal;
pub mod vector;
