//! The physics of one mooring system: the elastic catenary with seabed contact
//! ([`catenary`], [`statics`]), the seabed contact law ([`seabed`]) and the lumped-mass
//! cable dynamics ([`line`], [`lumped`]).
pub mod catenary;
pub mod line;
pub mod lumped;
pub mod seabed;
pub mod statics;
