//! The one vector type of the physics: a 3-vector in the global frame of
//! [`crate::io::config`] (position [m], velocity [m/s], acceleration [m/s2] or force [N]).
//!
//! It is nalgebra's `Vector3<f64>`, so the vector maths of the dynamic step and the matrices
//! of the Newton static solve ([`crate::physics::static_shape`]) are one algebra: `a - b`,
//! `a.dot(&b)`, `a.norm()`, `a * s`, components `a.x`, `a.y`, `a.z` or `a[k]`. For fixed-size
//! vectors nalgebra's operations compile to the same scalar code the hand-written
//! component maths did (its `dot` of 3-vectors is `a0 b0 + a1 b1 + a2 b2` in that order, and
//! `norm` the square root of that), so the lumped-mass hot loop is as fast as before (measured
//! with `cargo bench -p mooring-bench --bench lumped`, see `benches/PERFORMANCE.md`). The
//! configuration keeps plain `[f64; 3]` arrays; they are converted once, when a line is built.

/// A 3-vector in the global frame [m, m/s, m/s2 or N].
pub type Vec3 = nalgebra::Vector3<f64>;
