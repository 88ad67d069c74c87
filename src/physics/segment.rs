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
//! In floating point the dynamic law ([`SegmentLaw::evaluate`]: time step, fairlead force) is
//! evaluated as `e = l (1/l0) - 1` and, for `e > 0`,
//! `T = max(0, EA e + (BA/l0) (d . dv) (1/l))`, the force `(T (1/l)) d`: one square root and
//! one division per segment (the reciprocals `1/l0` and `BA/l0` are constants of the line).
//! The force on the fairlead and the static solve use [`SegmentLaw::tension`] and
//! [`SegmentLaw::force`], the same law evaluated with divisions, `e = l / l0 - 1`,
//! `T = max(0, EA e + BA (d . dv) / l / l0)`, the force `(T / l) d`, as they always did (why
//! two roundings: see there); the static law is that with `dv = 0`.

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
    /// Internal damping `BA` [N s].
    ba: f64,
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
            ba,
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

    /// Tension [N] at stretched length `l` [m] with `d . dv = l dl/dt` [m2/s]: the law
    /// `T = max(0, EA e + BA de/dt)` for `e > 0`, else 0, evaluated with divisions,
    /// `e = l / l0 - 1`, `de/dt = (d . dv) / l / l0`. With `d . dv = 0` this is the static
    /// (elastic-only) law `max(0, EA e)` to the last bit (`BA` times zero adds zero).
    ///
    /// The same law as [`SegmentLaw::evaluate`] in another rounding: the force on the fairlead
    /// and the static solve ([`crate::physics::static_shape`]) have always divided, the time
    /// step multiplies by reciprocals. One rounding for all would move the outputs: the strain
    /// `l (1/l0) - 1` and `l / l0 - 1` differ by an ulp of 1, i.e. about 1e-13 of a tension
    /// at strains near 1e-3; measured on 360 s simulate runs of the examples, the reaction
    /// moved by up to 7.6e-11 of itself near its zero crossings with the fairlead force in the
    /// step's rounding, and the forces by up to 4e-11 of their peak with the static solve in
    /// it (its converged start state, within `1e-9` of a node weight, moves with the rounding
    /// of its iterates).
    #[inline]
    pub fn tension(&self, l: f64, d_dot_dv: f64) -> f64 {
        if l / self.l0 - 1.0 > 0.0 {
            self.tension_continued(l, d_dot_dv)
        } else {
            0.0
        }
    }

    /// [`SegmentLaw::tension`] without the switch on the strain: `max(0, EA e + BA de/dt)`
    /// for any strain, the law's continuation through `e = 0` (at `e = 0` it jumps to
    /// `max(0, BA de/dt)` where the switched law is 0). Used by the implicit step, which
    /// holds a segment's taut/slack switch over the Newton iterations of a step
    /// ([`crate::physics::implicit_step`]).
    #[inline]
    pub fn tension_continued(&self, l: f64, d_dot_dv: f64) -> f64 {
        let strain = l / self.l0 - 1.0;
        (self.ea * strain + self.ba * (d_dot_dv / l / self.l0)).max(0.0)
    }

    /// Force [N] of a segment `d = rb - ra` [m] with relative velocity `dv = vb - va` [m/s]
    /// on its first node `a`: `T d / l`, `T` by [`SegmentLaw::tension`].
    #[inline]
    pub fn force(&self, d: Vec3, dv: Vec3) -> Vec3 {
        let l = d.norm();
        d * (self.tension(l, d.dot(&dv)) / l)
    }

    /// The partials of [`SegmentLaw::force`] (the force `F = T d / l` on node `a`) with
    /// respect to `d` and `dv`: `(dF/dd, dF/ddv)`, `m[r][c] = dF_r / dq_c`. With `u = d / l`,
    /// while `e > 0` and `T > 0`:
    /// `dT/dd = (EA/l0) u + (BA/l0) (dv - (u . dv) u) / l`, `dT/ddv = (BA/l0) u`,
    /// `dF/dd = u dT/dd^T + T (I - u u^T) / l`, `dF/ddv = u dT/ddv^T`; both 0 where the
    /// segment is slack (`e <= 0`) or the tension clipped at 0 (one-sided there: the force
    /// is 0 on the slack side).
    pub fn force_partials(&self, d: Vec3, dv: Vec3) -> ([[f64; 3]; 3], [[f64; 3]; 3]) {
        let l = d.norm();
        // Never NaN: `tension` is 0 for a NaN strain and clips at 0.
        let t = self.tension(l, d.dot(&dv));
        let (mut dd, mut ddv) = ([[0.0; 3]; 3], [[0.0; 3]; 3]);
        if t <= 0.0 {
            return (dd, ddv);
        }
        let u = d / l;
        let udv = u.dot(&dv);
        let dt_dd = u * (self.ea / self.l0) + (dv - u * udv) * (self.ba / self.l0 / l);
        let dt_ddv = u * (self.ba / self.l0);
        for r in 0..3 {
            for c in 0..3 {
                let eye = if r == c { 1.0 } else { 0.0 };
                dd[r][c] = u[r] * dt_dd[c] + t * (eye - u[r] * u[c]) / l;
                ddv[r][c] = u[r] * dt_ddv[c];
            }
        }
        (dd, ddv)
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
    fn force_partials_match_central_differences() {
        let law = SegmentLaw::new(10.0, 5e8, 2e7);
        let d = Vec3::new(6.0, -2.0, 8.1);
        let dv = Vec3::new(0.3, 0.1, -0.2);
        let (dd, ddv) = law.force_partials(d, dv);
        for c in 0..3 {
            let mut e = Vec3::zeros();
            e[c] = 1e-6;
            let fd = (law.force(d + e, dv) - law.force(d - e, dv)) / 2e-6;
            let fv = (law.force(d, dv + e) - law.force(d, dv - e)) / 2e-6;
            for r in 0..3 {
                assert!(
                    (fd[r] - dd[r][c]).abs() < 1e-6 * dd[0][0].abs(),
                    "dd {r}{c}"
                );
                assert!(
                    (fv[r] - ddv[r][c]).abs() < 1e-6 * ddv[2][2].abs(),
                    "ddv {r}{c}"
                );
            }
        }
        let slack = law.force_partials(Vec3::new(1.0, 0.0, 0.0), dv);
        assert_eq!(slack, ([[0.0; 3]; 3], [[0.0; 3]; 3]));
    }

    #[test]
    fn no_compression_and_damping_only_while_stretched() {
        let law = SegmentLaw::new(10.0, 1e6, 1e4);
        let a = Vec3::zeros();
        // Slack: no force whatever the velocity.
        let s = law.evaluate(a, Vec3::new(9.0, 0.0, 0.0), Vec3::new(100.0, 0.0, 0.0));
        assert_eq!(s.tension, 0.0);
        assert_eq!(s.force, Vec3::zeros());
        // Stretched by 1%, at rest: EA e, towards b, by the dynamic and the static law.
        let b = Vec3::new(0.0, 0.0, 10.1);
        let s = law.evaluate(a, b, Vec3::zeros());
        assert!((s.tension - 1e4).abs() < 1e-6, "{}", s.tension);
        assert!((s.force.z - 1e4).abs() < 1e-6 && s.force.x == 0.0);
        assert!((law.tension(10.1, 0.0) - s.tension).abs() < 1e-9);
        assert!((law.force(b, Vec3::zeros()) - s.force).norm() < 1e-9);
        assert_eq!(law.tension(9.0, 0.0), 0.0);
        // Shortening fast enough: the damper cannot push.
        let s = law.evaluate(a, Vec3::new(10.1, 0.0, 0.0), Vec3::new(-20.0, 0.0, 0.0));
        assert_eq!(s.tension, 0.0);
        assert_eq!(law.tension(10.1, -20.0 * 10.1), 0.0);
        // Lengthening: EA e + BA de/dt = 1e4 + 1e4 * (1 / 10), in both roundings.
        let s = law.evaluate(a, Vec3::new(10.1, 0.0, 0.0), Vec3::new(1.0, 0.0, 0.0));
        assert!((s.tension - 11e3).abs() < 1e-6, "{}", s.tension);
        assert!((law.tension(10.1, 10.1) - 11e3).abs() < 1e-6);
        // The static law's potential: its derivative is the tension.
        let h = 1e-6;
        let de = (law.elastic_energy(10.1 + h) - law.elastic_energy(10.1 - h)) / (2.0 * h);
        assert!((de - 1e4).abs() < 1e-3, "{de}");
        assert_eq!(law.elastic_energy(9.0), 0.0);
    }
}
