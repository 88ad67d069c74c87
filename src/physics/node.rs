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
    /// The node constants of a line (a few divisions).
    #[inline]
    pub(crate) fn new(p: &LineParams) -> NodeLaw {
        let inv_mn = 1.0 / (p.mass + p.added_normal);
        let inv_mt = 1.0 / (p.mass + p.added_tangential);
        NodeLaw {
            inv_mn,
            inv_mt_minus_mn: inv_mt - inv_mn,
            weight: p.weight,
            drag_normal: p.drag_normal,
            drag_tangential: p.drag_tangential,
            bed: p.seabed.node(p.contact_area),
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
        let q = mean_tangent(da, db);
        // Drag in still water.
        let ut = u.dot(&q);
        let un = u - q * ut;
        let cn = self.drag_normal * un.norm();
        let ct = self.drag_tangential * ut.abs() * ut;
        f -= un * cn + q * ct;
        // Seabed.
        f.z += self.bed.force(z, u.z);
        // a = M^-1 f = f / (m + a_n) + (q.f) q (1/(m + a_t) - 1/(m + a_n)).
        let s = f.dot(&q) * self.inv_mt_minus_mn;
        f * self.inv_mn + q * s
    }
}

/// The node's unit mean tangent `q = (da + db) / |da + db|` of its two segment vectors
/// `da`, `db` [m] (`q = z` for a degenerate node; module docs).
#[inline(always)]
pub(crate) fn mean_tangent(da: Vec3, db: Vec3) -> Vec3 {
    let q0 = da + db;
    let ql = q0.norm();
    // The reciprocal outside the branch, so that the branch is a select and the node loop
    // vectorises ([`crate::physics::line_step`]); the same operations as `q0 * (1 / ql)`
    // inside it.
    let inv_ql = 1.0 / ql;
    if ql > 0.0 {
        q0 * inv_ql
    } else {
        Vec3::new(0.0, 0.0, 1.0)
    }
}
