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
//! `T = EA max(0, e) + BA de/dt`:
//!
//! the elastic part is a rope's, which transmits no compression (zero while the segment is
//! not stretched, `e <= 0`); the internal damping acts on the elongation rate of every
//! segment, stretched or slack, and is therefore compressive (`T < 0`) while a slack segment
//! closes or a taut one shortens faster than its stretch holds. This is MoorDyn's law
//! (`Line.cpp`: `T` zero when slack, `Td = BA ldot / l0` always), and it is what makes the
//! discretisation converge: with the damping switched off on slack segments as well (as before MoorDyn's law
//! was adopted: `T = max(0, EA e + BA de/dt)` for `e > 0`, else 0) the slack segments'
//! snapping between slack and taut had no dissipation, the line's highest modes rang at
//! 1-5 Hz, and the slack system's reaction converged about half as fast in the segment count
//! (docs/performance.md, "the slack segments' damping"). `EA` [N] is the axial stiffness, `BA`
//! [N s] the internal damping (MoorDyn's `BA`, axial force per unit strain rate). The segment
//! pulls node `a` towards `b` with `T d / l` and node `b` with the opposite force (a push
//! where `T < 0`). The static (elastic-only) law is the same law at zero elongation rate:
//! `BA` drops out, `T = EA max(0, e)`; its potential is `EA / (2 l0) max(0, l - l0)^2` [J].
//! A segment of zero length has no direction and no force.
//!
//! In floating point the dynamic law ([`SegmentLaw::evaluate`]: time step) is evaluated as
//! `e = l (1/l0) - 1`, `T = EA max(0, e) + (BA/l0) (d . dv) (1/l)`, the force `(T (1/l)) d`:
//! one square root and one division per segment (the reciprocals `1/l0` and `BA/l0` are
//! constants of the line). The force on the fairlead and the static solve use
//! [`SegmentLaw::tension`] and [`SegmentLaw::force`], the same law evaluated with divisions,
//! `e = l / l0 - 1`, `T = EA max(0, e) + BA ((d . dv) / l / l0)`, the force `(T / l) d`, as they
//! always did (why two roundings: see there); the static law is that with `dv = 0`, bit for
//! bit the elastic law alone (`BA` times zero adds zero).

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
    /// Tension `T` [N] (negative while the damping compresses).
    pub tension: f64,
    /// `1 / l` [1/m] (0 for a segment of zero or non-finite length).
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
    /// `dv = vb - va` [m/s]: `T = EA max(0, e) + BA de/dt` (NaN-propagating in the strain;
    /// a NaN or zero length gives no force).
    #[inline(always)]
    pub fn evaluate(&self, ra: Vec3, rb: Vec3, dv: Vec3) -> SegmentForce {
        let d = rb - ra;
        let l = d.norm();
        let strain = self.strain(l);
        if l > 0.0 {
            let inv_l = 1.0 / l;
            // EA max(0, e) + BA (d . dv) / (l l0)
            let tension = self.ea * strain.max(0.0) + self.ba_l0 * d.dot(&dv) * inv_l;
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
    /// `T = EA max(0, e) + BA de/dt`, evaluated with divisions, `e = l / l0 - 1`,
    /// `de/dt = (d . dv) / l / l0`; 0 for a zero or non-finite length. With `d . dv = 0` this
    /// is the static (elastic-only) law `EA max(0, e)` to the last bit (`BA` times zero adds
    /// zero).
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
        self.tension_held(l, d_dot_dv, self.is_taut(l))
    }

    /// Whether the elastic part pulls at stretched length `l` [m]: `e = l / l0 - 1 > 0`
    /// (false for a NaN length).
    #[inline]
    pub fn is_taut(&self, l: f64) -> bool {
        l / self.l0 - 1.0 > 0.0
    }

    /// [`SegmentLaw::tension`] with the taut/slack switch of the elastic part given: `taut`
    /// gives `EA e + BA de/dt` for any strain (the elastic law continued through `e = 0`),
    /// not `taut` the damping `BA de/dt` alone. Used by the implicit step, which holds each
    /// segment's switch over the Newton iterations of a step
    /// ([`crate::physics::implicit_step`]); the damping is continuous and never switched.
    #[inline]
    pub fn tension_held(&self, l: f64, d_dot_dv: f64, taut: bool) -> f64 {
        if l > 0.0 {
            let elastic = if taut {
                self.ea * (l / self.l0 - 1.0)
            } else {
                0.0
            };
            elastic + self.ba * (d_dot_dv / l / self.l0)
        } else {
            0.0
        }
    }

    /// Force [N] of a segment `d = rb - ra` [m] with relative velocity `dv = vb - va` [m/s]
    /// on its first node `a`: `T d / l`, `T` by [`SegmentLaw::tension`] (0 for `l = 0`).
    #[inline]
    pub fn force(&self, d: Vec3, dv: Vec3) -> Vec3 {
        let l = d.norm();
        self.force_of_length(d, l, dv, self.is_taut(l))
    }

    /// [`SegmentLaw::force`] with the elastic part's switch given ([`SegmentLaw::tension_held`]).
    #[inline]
    pub fn force_held(&self, d: Vec3, dv: Vec3, taut: bool) -> Vec3 {
        self.force_of_length(d, d.norm(), dv, taut)
    }

    /// [`SegmentLaw::force_held`] of `d` with its length `l = |d|` [m] given.
    #[inline]
    fn force_of_length(&self, d: Vec3, l: f64, dv: Vec3, taut: bool) -> Vec3 {
        if l > 0.0 {
            d * (self.tension_held(l, d.dot(&dv), taut) / l)
        } else {
            Vec3::zeros()
        }
    }

    /// The partials of [`SegmentLaw::force`] (the force `F = T d / l` on node `a`) with
    /// respect to `d` and `dv`: `(dF/dd, dF/ddv)`, `m[r][c] = dF_r / dq_c`. With `u = d / l`:
    /// `dT/dd = (EA/l0) u [e > 0] + (BA/l0) (dv - (u . dv) u) / l`, `dT/ddv = (BA/l0) u`,
    /// `dF/dd = u dT/dd^T + T (I - u u^T) / l`, `dF/ddv = u dT/ddv^T` (the elastic term is
    /// one-sided at `e = 0`: the slack side's); both 0 for `l = 0`.
    pub fn force_partials(&self, d: Vec3, dv: Vec3) -> ([[f64; 3]; 3], [[f64; 3]; 3]) {
        let l = d.norm();
        self.partials_of_length(d, l, dv, self.is_taut(l))
    }

    /// [`SegmentLaw::force_partials`] with the elastic part's switch given
    /// ([`SegmentLaw::tension_held`]).
    pub fn force_partials_held(
        &self,
        d: Vec3,
        dv: Vec3,
        taut: bool,
    ) -> ([[f64; 3]; 3], [[f64; 3]; 3]) {
        self.partials_of_length(d, d.norm(), dv, taut)
    }

    /// [`SegmentLaw::force_partials_held`] of `d` with its length `l = |d|` [m] given.
    fn partials_of_length(
        &self,
        d: Vec3,
        l: f64,
        dv: Vec3,
        taut: bool,
    ) -> ([[f64; 3]; 3], [[f64; 3]; 3]) {
        let (mut dd, mut ddv) = ([[0.0; 3]; 3], [[0.0; 3]; 3]);
        if l > 0.0 {
            let t = self.tension_held(l, d.dot(&dv), taut);
            let u = d / l;
            let udv = u.dot(&dv);
            let elastic = if taut { self.ea / self.l0 } else { 0.0 };
            let dt_dd = u * elastic + (dv - u * udv) * (self.ba / self.l0 / l);
            let dt_ddv = u * (self.ba / self.l0);
            for r in 0..3 {
                for c in 0..3 {
                    let eye = if r == c { 1.0 } else { 0.0 };
                    dd[r][c] = u[r] * dt_dd[c] + t * (eye - u[r] * u[c]) / l;
                    ddv[r][c] = u[r] * dt_ddv[c];
                }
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

    type Partials = ([[f64; 3]; 3], [[f64; 3]; 3]);

    /// `partials` of `law` at `(d, dv)` against central differences of [`SegmentLaw::force`],
    /// within `tol_d` (of `dF/dd`) and `tol_v` (of `dF/ddv`) [N/m, N s/m].
    fn assert_partials(law: &SegmentLaw, d: Vec3, dv: Vec3, partials: Partials, tol: (f64, f64)) {
        let (dd, ddv) = partials;
        for c in 0..3 {
            let mut e = Vec3::zeros();
            e[c] = 1e-6;
            let fd = (law.force(d + e, dv) - law.force(d - e, dv)) / 2e-6;
            let fv = (law.force(d, dv + e) - law.force(d, dv - e)) / 2e-6;
            for r in 0..3 {
                assert!((fd[r] - dd[r][c]).abs() < tol.0, "d = {d:?}: dd {r}{c}");
                assert!((fv[r] - ddv[r][c]).abs() < tol.1, "d = {d:?}: ddv {r}{c}");
            }
        }
    }

    #[test]
    fn force_partials_match_central_differences() {
        let law = SegmentLaw::new(10.0, 5e8, 2e7);
        let dv = Vec3::new(0.3, 0.1, -0.2);
        // Taut.
        let d = Vec3::new(6.0, -2.0, 8.1);
        let (dd, ddv) = law.force_partials(d, dv);
        assert_partials(
            &law,
            d,
            dv,
            (dd, ddv),
            (1e-6 * dd[0][0].abs(), 1e-6 * ddv[2][2].abs()),
        );
        // Slack: the damping's partials alone.
        let d = Vec3::new(6.0, -2.0, 5.1);
        let (dd, ddv) = law.force_partials(d, dv);
        assert!(ddv[2][2] > 0.0);
        assert_partials(&law, d, dv, (dd, ddv), (1e-5 * ddv[2][2], 1e-6 * ddv[2][2]));
        let none = law.force_partials(Vec3::zeros(), dv);
        assert_eq!(none, ([[0.0; 3]; 3], [[0.0; 3]; 3]));
    }

    #[test]
    fn no_elastic_compression_and_damping_on_every_segment() {
        let law = SegmentLaw::new(10.0, 1e6, 1e4);
        let a = Vec3::zeros();
        // Slack at rest: no force.
        let s = law.evaluate(a, Vec3::new(9.0, 0.0, 0.0), Vec3::zeros());
        assert_eq!(s.tension, 0.0);
        assert_eq!(s.force, Vec3::zeros());
        // Slack and lengthening at 100 m/s: the damping alone, BA de/dt = 1e4 * 100 / 10,
        // in both roundings; closing, the same compression.
        let s = law.evaluate(a, Vec3::new(9.0, 0.0, 0.0), Vec3::new(100.0, 0.0, 0.0));
        assert!((s.tension - 1e5).abs() < 1e-6, "{}", s.tension);
        assert!((law.tension(9.0, 900.0) - 1e5).abs() < 1e-6);
        let s = law.evaluate(a, Vec3::new(9.0, 0.0, 0.0), Vec3::new(-100.0, 0.0, 0.0));
        assert!((s.tension + 1e5).abs() < 1e-6, "{}", s.tension);
        assert!(
            (s.force.x + 1e5).abs() < 1e-6,
            "pushes a away from b: {:?}",
            s.force
        );
        // Zero length: no direction, no force.
        let s = law.evaluate(a, a, Vec3::new(1.0, 0.0, 0.0));
        assert_eq!((s.tension, s.force), (0.0, Vec3::zeros()));
        assert_eq!(
            law.force(Vec3::zeros(), Vec3::new(1.0, 0.0, 0.0)),
            Vec3::zeros()
        );
        // Stretched by 1%, at rest: EA e, towards b, by the dynamic and the static law.
        let b = Vec3::new(0.0, 0.0, 10.1);
        let s = law.evaluate(a, b, Vec3::zeros());
        assert!((s.tension - 1e4).abs() < 1e-6, "{}", s.tension);
        assert!((s.force.z - 1e4).abs() < 1e-6 && s.force.x == 0.0);
        assert!((law.tension(10.1, 0.0) - s.tension).abs() < 1e-9);
        assert!((law.force(b, Vec3::zeros()) - s.force).norm() < 1e-9);
        assert_eq!(law.tension(9.0, 0.0), 0.0);
        // Shortening fast: EA e + BA de/dt = 1e4 - 1e4 * 2 < 0, the damper pushes.
        let s = law.evaluate(a, Vec3::new(10.1, 0.0, 0.0), Vec3::new(-20.0, 0.0, 0.0));
        assert!((s.tension + 1e4).abs() < 1e-6, "{}", s.tension);
        assert!((law.tension(10.1, -20.0 * 10.1) + 1e4).abs() < 1e-6);
        // The implicit step's held switch: taut continues the elastic law below e = 0.
        assert!((law.tension_held(9.9, 0.0, true) + 1e4).abs() < 1e-6);
        assert_eq!(law.tension_held(10.1, 0.0, false), 0.0);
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
