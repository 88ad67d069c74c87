//! The force assembly of one free node of a lumped-mass line and its acceleration: the one
//! place it is written (used by the time step and by the accelerations the energy and the
//! tests read).
//!
//! Units SI (m, s, kg, N); global frame of [`crate::io::config`] (`z` up). A free node `i`
//! between segment `i-1` (vector `db`, force `fb` on its first node `i-1`) and segment `i`
//! (vector `da`, force `fa` on node `i`), see [`crate::physics::segment`], at height `z` [m]
//! moving at `u` [m/s], with tributary length `l0` (half of each adjacent segment), carries
//! * the segment tensions `fa - fb` [N];
//! * its net weight `w l0` downwards (`w` the weight in water per length [N/m]);
//! * Morison drag in still water on `u`, split along the node's mean tangent
//!   `q = (da + db) / |da + db|` (`q = z` for a degenerate node): normal
//!   `-1/2 rho CDn d l0 |u_n| u_n`, tangential `-1/2 rho CDt (pi d) l0 |u_t| u_t`
//!   (MoorDyn's convention: CDt acts on the circumference);
//! * seabed contact ([`crate::physics::seabed`]) on the area `d l0`;
//!
//! and its mass matrix is `M = m I + a_n (I - q q^T) + a_t q q^T` (structural mass
//! `m = mu l0`, added masses `a_n = rho Can A_b l0` normal and `a_t = rho Cat A_b l0`
//! tangential to `q`), whose exact inverse gives the acceleration [m/s2]
//! `a = M^-1 F = F / (m + a_n) + (q.F) q (1/(m + a_t) - 1/(m + a_n))`.
//!
//! # The seabed damper treated implicitly (the time step's `A`)
//! The time step ([`crate::physics::line`]) advances `v+ = v + dt A^-1 F(x, v)` with
//! `A = M + dt c_b e_z e_z^T` instead of `M^-1 F`, `c_b = c d l0` [N s/m] the seabed damper of
//! a node that presses on the seabed (0 otherwise): `M (v+ - v)/dt = F(x, v) - c_b e_z
//! e_z^T (v+ - v)`, the seabed damping taken at the new vertical velocity (linearly implicit)
//! and the rest explicit, so the seabed damper no longer limits the stable step (see
//! [`crate::physics::line::LineParams::critical_time_step`]). It is a rank-one update of `M`,
//! inverted by Sherman-Morrison: with `w = M^-1 e_z = e_z / (m + a_n) + q q_z k`,
//! `k = 1/(m + a_t) - 1/(m + a_n)`, and `a0 = M^-1 F`,
//! `a = a0 - w (s a0_z) / (1 + s w_z)`, `s = dt c_b`. With `dt = 0`, no contact or no seabed
//! damping, `A = M` to the last bit. (The internal axial damping stays explicit: taken
//! implicitly along the node's tangent, `A = M + 2 dt (BA/l0) q q^T`, the same device adds
//! `2 dt BA/l0` to the tangential inertia of every motion, and a surging catenary moves along
//! itself: measured on the 840 s comparison run of the slack system, its error against the
//! 160-segment reference went from 5.2% to 12.5% at 20 segments and from 1.9% to 21% at 80.)

use crate::physics::line::LineParams;
use crate::physics::seabed::NodeContact;
use crate::physics::vector::Vec3;

/// The constants of the force assembly of a free node, derived from [`LineParams`].
#[derive(Clone, Copy, Debug)]
pub(crate) struct NodeLaw {
    /// `1 / (m + a_n)` [1/kg].
    inv_mn: f64,
    /// `1 / (m + a_t) - 1 / (m + a_n)` [1/kg].
    inv_mt_minus_mn: f64,
    /// `s = dt c_b` [kg]: the implicit seabed damping (module docs).
    bed_implicit: f64,
    /// Net weight of a node `w l0` [N].
    weight: f64,
    /// Normal drag factor `1/2 rho CDn d l0` [kg/m].
    drag_normal: f64,
    /// Tangential drag factor `1/2 rho CDt pi d l0` [kg/m].
    drag_tangential: f64,
    /// The seabed contact of a node (its contact area folded in).
    bed: NodeContact,
}

impl NodeLaw {
    /// The node constants of a line for the time step `dt` [s] (a few divisions); `dt = 0`
    /// gives the plain `M^-1 F`.
    #[inline]
    pub(crate) fn new(p: &LineParams, dt: f64) -> NodeLaw {
        let inv_mn = 1.0 / (p.mass + p.added_normal);
        let inv_mt = 1.0 / (p.mass + p.added_tangential);
        let bed = p.seabed.node(p.contact_area);
        NodeLaw {
            inv_mn,
            inv_mt_minus_mn: inv_mt - inv_mn,
            bed_implicit: dt * bed.damping(),
            weight: p.weight,
            drag_normal: p.drag_normal,
            drag_tangential: p.drag_tangential,
            bed,
        }
    }

    /// Acceleration [m/s2] of a free node between the segments `db` (before, force `fb` on
    /// its first node) and `da` (after, force `fa` on this node), moving at `u` [m/s], at
    /// height `z` [m] (the law of the module docs).
    #[inline(always)]
    pub(crate) fn acceleration(
        &self,
        fa: Vec3,
        fb: Vec3,
        da: Vec3,
        db: Vec3,
        u: Vec3,
        z: f64,
    ) -> Vec3 {
        let mut f = fa - fb;
        f.z -= self.weight;
        // Mean tangent at the node.
        let q0 = da + db;
        let ql = q0.norm();
        let q = if ql > 0.0 {
            q0 * (1.0 / ql)
        } else {
            Vec3::new(0.0, 0.0, 1.0)
        };
        // Drag in still water.
        let ut = u.dot(&q);
        let un = u - q * ut;
        let cn = self.drag_normal * un.norm();
        let ct = self.drag_tangential * ut.abs() * ut;
        f -= un * cn + q * ct;
        // Seabed.
        let bed = self.bed.force(z, u.z);
        f.z += bed;
        // a0 = M^-1 f = f / (m + a_n) + (q.f) q (1/(m + a_t) - 1/(m + a_n)).
        let s = f.dot(&q) * self.inv_mt_minus_mn;
        let a = f * self.inv_mn + q * s;
        if bed > 0.0 && self.bed_implicit > 0.0 {
            // The seabed damper at the new velocity (Sherman-Morrison, module docs).
            let k = q.z * self.inv_mt_minus_mn;
            let w = Vec3::new(q.x * k, q.y * k, self.inv_mn + q.z * k);
            let c = self.bed_implicit * a.z / (1.0 + self.bed_implicit * w.z);
            a - w * c
        } else {
            a
        }
    }
}
