//! Seabed contact of the lumped-mass model: a vertical, frictionless spring-damper.
//!
//! The seabed is the plane `z = -depth` (global frame of [`crate::io::config`], `z` up). A node
//! below it is pushed up with the pressure `k p - c vz` (`p = -depth - z > 0` the penetration
//! [m], `vz` the node's vertical velocity [m/s]) acting on the node's contact area
//! `d l`: line diameter `d` [m] times the node's tributary (unstretched) length `l` [m].
//! `k` [N/m3] and `c` [N s/m3] are the per-area stiffness and damping of
//! [`crate::io::config::Seabed`] (MoorDyn's `kBot`, `cBot`). There is no friction: the contact
//! force is vertical.
//!
//! The seabed can push but not pull: the total contact force is clipped at zero, so a node
//! leaving the seabed quickly is not held down by the damper (no suction).

/// The seabed plane with its contact law.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SeabedContact {
    /// Water depth [m]: the seabed is at `z = -depth`.
    pub depth: f64,
    /// Contact stiffness per unit area [N/m3].
    pub stiffness: f64,
    /// Contact damping per unit area [N s/m3].
    pub damping: f64,
}

impl SeabedContact {
    /// From the system's seabed parameters and water depth [m].
    pub fn new(seabed: &crate::io::config::Seabed, depth: f64) -> SeabedContact {
        SeabedContact {
            depth,
            stiffness: seabed.stiffness,
            damping: seabed.damping,
        }
    }

    /// Penetration [m] of a point at height `z` [m] (positive below the seabed, else 0).
    #[inline]
    pub fn penetration(&self, z: f64) -> f64 {
        (-self.depth - z).max(0.0)
    }

    /// Vertical contact force [N] (>= 0, upwards) on a node at height `z` [m] moving at
    /// `vz` [m/s], with contact area `area = d l` [m2]: `max(0, area (k p - c vz))` (used by
    /// the static solve; the time step uses the same law with the area folded in,
    /// [`NodeContact::force`], which rounds differently).
    #[inline]
    pub fn force(&self, z: f64, vz: f64, area: f64) -> f64 {
        let p = -self.depth - z;
        if p > 0.0 {
            (area * (self.stiffness * p - self.damping * vz)).max(0.0)
        } else {
            0.0
        }
    }

    /// The contact of a node with contact area `area = d l` [m2] (its stiffness and damping
    /// per area multiplied by the area once).
    #[inline]
    pub fn node(&self, area: f64) -> NodeContact {
        let (stiffness, damping) = self.node_coefficients(area);
        NodeContact {
            bed_z: -self.depth,
            stiffness,
            damping,
        }
    }

    /// Elastic energy [J] stored in the contact of a node at height `z` [m] with contact
    /// area `area` [m2]: `k area p^2 / 2`.
    #[inline]
    pub fn energy(&self, z: f64, area: f64) -> f64 {
        let p = self.penetration(z);
        0.5 * self.stiffness * area * p * p
    }

    /// Contact stiffness [N/m] and damping [N s/m] of a node with contact area `area` [m2]
    /// (used by the stable time-step estimate).
    pub fn node_coefficients(&self, area: f64) -> (f64, f64) {
        (self.stiffness * area, self.damping * area)
    }
}

/// The seabed contact of one node: [`SeabedContact`] with the node's contact area folded
/// into the stiffness and damping.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NodeContact {
    /// Seabed height `-depth` [m].
    bed_z: f64,
    /// Node contact stiffness `k d l` [N/m].
    stiffness: f64,
    /// Node contact damping `c d l` [N s/m].
    damping: f64,
}

impl NodeContact {
    /// Vertical contact force [N] (>= 0, upwards) on the node at height `z` [m] moving at
    /// `vz` [m/s]: `max(0, k d l p - c d l vz)` for a penetration `p = -depth - z > 0`, else 0.
    #[inline(always)]
    pub fn force(&self, z: f64, vz: f64) -> f64 {
        let p = self.bed_z - z;
        // Evaluated on both sides of the branch, which then is a select (the node loop of
        // [`crate::physics::line_step`] vectorises); the same value where `p > 0`.
        let f = self.force_continued(z, vz);
        if p > 0.0 {
            f
        } else {
            0.0
        }
    }

    /// [`NodeContact::force`] without the switch on the penetration: `max(0, k d l p -
    /// c d l vz)` for any `p = -depth - z` (negative above the seabed), the law's
    /// continuation through `p = 0`, where the switched law jumps from 0 to `max(0, -c d l vz)`
    /// for a landing node. Used by the implicit step, which holds a node's contact switch
    /// over the Newton iterations of a step ([`crate::physics::implicit_step`]).
    #[inline(always)]
    pub fn force_continued(&self, z: f64, vz: f64) -> f64 {
        (self.stiffness * (self.bed_z - z) - self.damping * vz).max(0.0)
    }

    /// Whether a node at height `z` [m] is below the seabed (the switch of [`NodeContact::force`]).
    #[inline]
    pub fn in_contact(&self, z: f64) -> bool {
        self.bed_z - z > 0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bed() -> SeabedContact {
        SeabedContact {
            depth: 400.0,
            stiffness: 3e6,
            damping: 3e4,
        }
    }

    #[test]
    fn force_only_below_the_seabed_and_never_pulls() {
        let b = bed();
        assert_eq!(b.force(-399.0, 0.0, 1.0), 0.0);
        assert_eq!(b.force(-400.0, -1.0, 1.0), 0.0);
        let f = b.force(-400.001, 0.0, 2.0);
        assert!((f - 2.0 * 3e6 * 0.001).abs() < 1e-6, "{f}");
        // Penetrating (moving down) adds damping; leaving fast cannot pull.
        assert!(b.force(-400.001, -0.1, 2.0) > f);
        assert_eq!(b.force(-400.001, 10.0, 2.0), 0.0);
        assert!((b.energy(-400.002, 1.0) - 0.5 * 3e6 * 4e-6).abs() < 1e-8);
        assert_eq!(b.energy(-10.0, 1.0), 0.0);
    }
}
