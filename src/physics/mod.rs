//! The physics of one mooring system: the vessel's rigid-body kinematics ([`kinematics`]),
//! the elastic catenary with seabed contact of a uniform line ([`catenary`]) and of a line of
//! sections ([`multisection`]), both solved by [`newton2`], and the quasi-static loads and stiffness of the system
//! ([`statics`]), the seabed contact law ([`seabed`]) and the lumped-mass cable dynamics: the
//! vector type ([`vector`]), the segment tension law ([`segment`]), the nodal force assembly
//! ([`node`]), the per-segment constants of a line of sections ([`sections`]), one line's state
//! and time step ([`line`]; the step's loops [`line_step`] over the structure-of-arrays
//! node state [`nodes`]; the optional implicit step [`implicit_step`], per system [`implicit`]), its static equilibrium ([`static_shape`], with the
//! block-tridiagonal solver [`tridiagonal`]), the system of lines ([`lumped`]) and its
//! three-degree-of-freedom drive and loads ([`spread`]).
pub mod catenary;
pub mod implicit;
pub mod implicit_step;
pub mod kinematics;
pub mod line;
pub mod line_step;
pub mod lumped;
pub mod lumped_jacobian;
pub mod multisection;
pub mod newton2;
pub mod node;
pub mod nodes;
pub mod seabed;
pub mod sections;
pub mod segment;
pub mod spread;
pub mod static_shape;
pub mod statics;
pub mod tridiagonal;
pub mod vector;
