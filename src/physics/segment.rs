//! The axial law of one segment of a lumped-mass line: the one place the tension law is
//! written (used by the dynamic step, the force on the fairlead, the static residual, the
//! Newton tangent and the energies).
//!
//! Units SI (m, s, N). A segment of unstretched length `l0` [m] joins node `a` (position
//! `ra`, velocity `va`) and node `b` (`rb`, `vb`). With `d = rb - ra`, stretched length
//! `l = |d|` [m], strain `e = l / l0 - 1` [-] and elongation rate
//! `dl/dt = d . (vb - va) / l` [m/s] (so the strain rate is `de/dt = (dl/dt) / l0` [1/s]), the
//! tension [N] is
//!
//! `T = max(0, EA e + BA de/dt)` while the segment is stretched (`e > 0`), `T = 0` when not:
//!
//! a rope transmits no compression, neither elastic nor viscous. `EA` [N] is the axial
//! stiffness, `BA` [N s] the internal damping (MoorDyn's `BA`, axial force per unit strain
//! rate). The segment pulls node `a` towards `b` with `T d / l` and node `b` with the opposite
//! force. The static (elastic-only) law is the same law at zero elongation rate: `BA` drops
//! out, `T = max(0, EA e)`; its potential is `EA / (2 l0) max(0, l - l0)^2` [J].
//!
//! In floating point the law is evaluated as `e = l (1/l0) - 1` and, for `e > 0`,
//! `T = max(0, EA e + (BA/l0) (d . dv) (1/l))`, the force `(T (1/l)) d`: one square root and
//! one division per segment (the reciprocals `1/l0` and `BA/l0` are constants of the line).

use crate::physics::vector::Vec3;

/// The axial law of the segments of one line (all of them have the same constants).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SegmentLaw {
    /// Unstretched segment length `l0` [m].
    l0: f64,
    /// `1 / l0` [1/m].
    inv_l0: f64,
    /// Axial stiffness `EA` [N].
    ea: f64,
    /// `BA / l0` [N s/m]: damping force per unit elongation rate.
    ba_l0: f64,
}

/// The state of one segment under [`SegmentLaw`]: its vector, strain and the force on its
/// first node.
#[derive(Clone, Copy, Debug)]
pub struct SegmentForce {
    /// `d = rb - ra` [m].
    pub d: Vec3,
    /// Strain `e = l / l0 - 1` [-] (NaN when a position is not finite).
    pub strain: f64,
    /// Tension `T` [N] (>= 0).
    pub tension: f64,
    /// `1 / l` [1/m] (only computed, and only meaningful, while `e > 0`; else 0).
    pub inv_l: f64,
    /// Force of the segment on node `a`, `T d / l` [N] (towards `b`); node `b` gets `-force`.
    pub force: Vec3,
}

impl SegmentLaw {
    /// The law of segments of unstretched length `l0` [m], axial stiffness `ea` [N] and
    /// internal damping `ba` [N s].
    #[inline]
    pub fn new(l0: f64, ea: f64, ba: f64) -> SegmentLaw {
        SegmentLaw {
            l0,
            inv_l0: 1.0 / l0,
            ea,
            ba_l0: ba / l0,
        }
    }

    /// Unstretched length `l0` [m].
    #[inline]
    pub fn l0(&self) -> f64 {
        self.l0
    }

    /// Axial stiffness of one segment `EA / l0` [N/m].
    #[inline]
    pub fn axial_stiffness(&self) -> f64 {
        self.ea / self.l0
    }

    /// Strain `e = l / l0 - 1` [-] at stretched length `l` [m].
    #[inline(always)]
    pub fn strain(&self, l: f64) -> f64 {
        l * self.inv_l0 - 1.0
    }

    /// The segment from node `ra` [m] to node `rb` [m] with relative velocity
    /// `dv = vb - va` [m/s]: `T = max(0, EA e + BA de/dt)` while `e > 0`, else 0
    /// (NaN-propagating in the strain; a NaN strain gives no force).
    #[inline(always)]
    pub fn evaluate(&self, ra: Vec3, rb: Vec3, dv: Vec3) -> SegmentForce {
        let d = rb - ra;
        let l = d.norm();
        let strain = self.strain(l);
        if strain > 0.0 {
            let inv_l = 1.0 / l;
            // EA e + BA (d . dv) / (l l0)
            let tension = (self.ea * strain + self.ba_l0 * d.dot(&dv) * inv_l).max(0.0);
            SegmentForce {
                d,
                strain,
                tension,
                inv_l,
                force: d * (tension * inv_l),
            }
        } else {
            SegmentForce {
                d,
                strain,
                tension: 0.0,
                inv_l: 0.0,
                force: Vec3::zeros(),
            }
        }
    }

    /// The static (elastic-only) law: [`SegmentLaw::evaluate`] at zero elongation rate
    /// (`T = max(0, EA e)`).
    #[inline]
    pub fn evaluate_static(&self, ra: Vec3, rb: Vec3) -> SegmentForce {
        self.evaluate(ra, rb, Vec3::zeros())
    }

    /// Elastic energy [J] of a segment of stretched length `l` [m]:
    /// `EA / (2 l0) max(0, l - l0)^2` (the potential of the static law).
    #[inline]
    pub fn elastic_energy(&self, l: f64) -> f64 {
        let stretch = (l - self.l0).max(0.0);
        0.5 * self.ea / self.l0 * stretch * stretch
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_compression_and_damping_only_while_stretched() {
        let law = SegmentLaw::new(10.0, 1e6, 1e4);
        let a = Vec3::zeros();
        // Slack: no force whatever the velocity.
        let s = law.evaluate(a, Vec3::new(9.0, 0.0, 0.0), Vec3::new(100.0, 0.0, 0.0));
        assert_eq!(s.tension, 0.0);
        assert_eq!(s.force, Vec3::zeros());
        // Stretched by 1%, at rest: EA e, towards b.
        let s = law.evaluate_static(a, Vec3::new(0.0, 0.0, 10.1));
        assert!((s.tension - 1e4).abs() < 1e-6, "{}", s.tension);
        assert!((s.force.z - 1e4).abs() < 1e-6 && s.force.x == 0.0);
        // Shortening fast enough: the damper cannot push.
        let s = law.evaluate(a, Vec3::new(10.1, 0.0, 0.0), Vec3::new(-20.0, 0.0, 0.0));
        assert_eq!(s.tension, 0.0);
        // Lengthening: EA e + BA de/dt = 1e4 + 1e4 * (1 / 10).
        let s = law.evaluate(a, Vec3::new(10.1, 0.0, 0.0), Vec3::new(1.0, 0.0, 0.0));
        assert!((s.tension - 11e3).abs() < 1e-6, "{}", s.tension);
        // The static law's potential: its derivative is the tension.
        let h = 1e-6;
        let de = (law.elastic_energy(10.1 + h) - law.elastic_energy(10.1 - h)) / (2.0 * h);
        assert!((de - 1e4).abs() < 1e-3, "{de}");
        assert_eq!(law.elastic_energy(9.0), 0.0);
    }
}
