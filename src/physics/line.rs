//! One mooring line of the lumped-mass model: discretisation, nodal forces, one explicit
//! time step, the static (discrete) equilibrium and the line's energy.
//!
//! Units SI (m, s, kg, N); global frame of [`crate::io::config`] (`z` up, surface at `z = 0`,
//! seabed at `z = -depth`).
//!
//! # Discretisation (MoorDyn-like)
//! A line of unstretched length `L` has `N` equal segments of unstretched length
//! `l0 = L / N` and `N + 1` nodes: node 0 is the anchor (fixed), node `N` the fairlead
//! (kinematically driven by the vessel). Every free node (1..N-1) has the tributary length
//! `l0` (half of each adjacent segment) and carries
//! * structural mass `m = mu l0` (`mu` the mass per length in air [kg/m]);
//! * added mass on the displaced volume `V = A_b l0` (`A_b` = [`LineType::displaced_area`]):
//!   `a_n = rho Can V` normal and `a_t = rho Cat V` tangential to the node's mean tangent
//!   `q = (r[i+1] - r[i-1]) / |r[i+1] - r[i-1]|`; the node mass matrix is
//!   `M = m I + a_n (I - q q^T) + a_t q q^T`, whose exact inverse is
//!   `M^-1 F = (F - (q.F) q) / (m + a_n) + (q.F) q / (m + a_t)`;
//! * its net weight `w l0` downwards (`w` = [`LineType::weight_in_water`], N/m);
//! * Morison drag in still water on the node velocity `u`, split along `q`:
//!   normal `-1/2 rho CDn d l0 |u_n| u_n`, tangential `-1/2 rho CDt (pi d) l0 |u_t| u_t`
//!   (MoorDyn's convention: CDt acts on the circumference);
//! * seabed contact ([`crate::physics::seabed`]) on the area `d l0`.
//!
//! Segment `j` joins nodes `j` and `j+1`. With stretched length `l`, strain
//! `e = l / l0 - 1` and strain rate `de/dt = u_seg . (v[j+1] - v[j]) / l0`, its tension is
//! `T = max(0, EA e + BA de/dt)` while the segment is stretched (`e > 0`) and `T = 0` when
//! it is not: a rope transmits no compression, neither elastic nor viscous. `BA` is the
//! internal damping [N s] (MoorDyn's `BA`, axial force per unit strain rate).
//!
//! # Force on the fairlead
//! The force of the line on the fairlead is the tension (elastic plus internal damping) of the
//! last segment acting on node `N`, `-T u` with `u` the unit vector from node `N-1` to node
//! `N`. The fairlead node's own mass, weight and drag are not included: the vessel
//! simulator owns the fairlead's inertia. (Hence the vertical force is smaller than the
//! continuous catenary's by about half a segment's weight in water, `w l0 / 2`; the
//! horizontal force, which makes `R`, is not affected.)
//!
//! [`LineType::displaced_area`]: crate::io::config::LineType::displaced_area
//! [`LineType::weight_in_water`]: crate::io::config::LineType::weight_in_water

use crate::io::config::SystemConfig;
use crate::model::ModelError;
use crate::physics::catenary::{Catenary, LineProps};
use crate::physics::seabed::SeabedContact;
use nalgebra::{Matrix3, Vector3};

/// A 3-vector in the global frame (position [m], velocity [m/s] or force [N]).
pub type V3 = [f64; 3];

/// `a - b`.
#[inline]
pub(crate) fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
#[inline]
fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
/// The Euclidean length of `a`.
#[inline]
pub(crate) fn norm(a: V3) -> f64 {
    dot(a, a).sqrt()
}

/// The constants of one discretised line (per free node and per segment).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LineParams {
    /// Number of segments `N`.
    pub segments: usize,
    /// Unstretched segment length `l0 = L / N` [m].
    pub l0: f64,
    /// Axial stiffness `EA` [N].
    pub ea: f64,
    /// Internal axial damping `BA` [N s].
    pub ba: f64,
    /// Structural mass of a free node `mu l0` [kg].
    pub mass: f64,
    /// Normal added mass of a free node `rho Can A_b l0` [kg].
    pub added_normal: f64,
    /// Tangential added mass of a free node `rho Cat A_b l0` [kg].
    pub added_tangential: f64,
    /// Net weight (in water) of a free node `w l0` [N].
    pub weight: f64,
    /// Normal drag factor `1/2 rho CDn d l0` [kg/m].
    pub drag_normal: f64,
    /// Tangential drag factor `1/2 rho CDt pi d l0` [kg/m].
    pub drag_tangential: f64,
    /// Seabed contact area of a free node `d l0` [m2].
    pub contact_area: f64,
    /// The seabed.
    pub seabed: SeabedContact,
}

impl LineParams {
    /// The constants of line `i` of a validated configuration.
    pub fn new(cfg: &SystemConfig, i: usize) -> LineParams {
        let line = &cfg.lines[i];
        let lt = cfg.line_type(i);
        let env = &cfg.environment;
        let n = line.segments;
        let l0 = line.length / n as f64;
        let rho = env.water_density;
        let vol = lt.displaced_area() * l0;
        LineParams {
            segments: n,
            l0,
            ea: lt.ea(),
            ba: lt.internal_damping,
            mass: lt.mass_per_length * l0,
            added_normal: rho * lt.can * vol,
            added_tangential: rho * lt.cat * vol,
            weight: lt.weight_in_water(env) * l0,
            drag_normal: 0.5 * rho * lt.cdn * lt.diameter * l0,
            drag_tangential: 0.5 * rho * lt.cdt * std::f64::consts::PI * lt.diameter * l0,
            contact_area: lt.diameter * l0,
            seabed: SeabedContact::new(&cfg.seabed, env.water_depth),
        }
    }

    /// Critical time step [s] of the explicit scheme for this discretisation, without a
    /// safety factor.
    ///
    /// Symplectic Euler applied to a damped oscillator `x'' + g x' + w^2 x = 0`
    /// (`v += dt (-w^2 x - g v); x += dt v`) is stable iff `w^2 dt^2 + 2 g dt < 4`, i.e.
    /// `dt < 4 / (g + sqrt(g^2 + 4 w^2))` (which is `2/w` without damping and `2/g` = `2m/c`
    /// without stiffness). The highest mode of a free node is bounded (Gershgorin) by the sum
    /// of what acts on it, with the lightest node mass `m* = m + min(a_n, a_t)`:
    /// * axial chain: `w_a^2 = 4 EA / (l0 m*)` (two segments of stiffness `EA/l0`, the
    ///   highest chain mode is `2 sqrt(k/m)`), `g_a = 4 BA / (l0 m*)` (the damper `BA/l0`
    ///   of each segment, same mode shape);
    /// * seabed contact: `w_s^2 = k_b d l0 / m*`, `g_s = c_b d l0 / m*`;
    ///
    /// and `w^2 = w_a^2 + w_s^2`, `g = g_a + g_s`. The geometric (transverse) stiffness
    /// `T / l` is below 1% of `EA / l0` for these lines and the drag is a weak, velocity
    /// dependent damping: both are left to the safety factor.
    pub fn critical_time_step(&self) -> f64 {
        let m = self.mass + self.added_normal.min(self.added_tangential);
        let (kb, cb) = self.seabed.node_coefficients(self.contact_area);
        let w2 = 4.0 * self.ea / (self.l0 * m) + kb / m;
        let g = 4.0 * self.ba / (self.l0 * m) + cb / m;
        4.0 / (g + (g * g + 4.0 * w2).sqrt())
    }
}

/// The health of the state after a step: the largest segment strain and node speed
/// (NaN when any value was not finite).
#[derive(Clone, Copy, Debug)]
pub struct StepHealth {
    /// Largest segment strain [-].
    pub max_strain: f64,
    /// Largest free-node speed [m/s].
    pub max_speed: f64,
}

/// NaN-propagating maximum (a NaN, once in, stays).
#[inline]
fn nan_max(acc: f64, x: f64) -> f64 {
    if x > acc || x.is_nan() {
        x
    } else {
        acc
    }
}

/// The constants of [`LumpedLine::step`], derived from [`LineParams`] once per step (a few
/// divisions, negligible next to the `O(N)` loop; recomputed each step so that a caller who
/// edits the public `params` is never served stale values).
#[derive(Clone, Copy, Debug)]
struct StepConstants {
    /// `1 / l0` [1/m].
    inv_l0: f64,
    /// `EA` [N].
    ea: f64,
    /// `BA / l0` [N s/m] (damping force per unit elongation rate).
    ba_l0: f64,
    /// `1 / (m + a_n)` [1/kg].
    inv_mn: f64,
    /// `1 / (m + a_t) - 1 / (m + a_n)` [1/kg].
    inv_mt_minus_mn: f64,
    /// Net weight of a node [N].
    weight: f64,
    /// Drag factors [kg/m].
    drag_normal: f64,
    drag_tangential: f64,
    /// Seabed height `-depth` [m].
    bed_z: f64,
    /// Node contact stiffness `k d l0` [N/m] and damping `c d l0` [N s/m].
    bed_k: f64,
    bed_c: f64,
}

impl StepConstants {
    #[inline]
    fn new(p: &LineParams) -> StepConstants {
        let inv_mn = 1.0 / (p.mass + p.added_normal);
        let inv_mt = 1.0 / (p.mass + p.added_tangential);
        let (bed_k, bed_c) = p.seabed.node_coefficients(p.contact_area);
        StepConstants {
            inv_l0: 1.0 / p.l0,
            ea: p.ea,
            ba_l0: p.ba / p.l0,
            inv_mn,
            inv_mt_minus_mn: inv_mt - inv_mn,
            weight: p.weight,
            drag_normal: p.drag_normal,
            drag_tangential: p.drag_tangential,
            bed_z: -p.seabed.depth,
            bed_k,
            bed_c,
        }
    }

    /// Segment from node `ra` (velocity `va`) to node `rb` (`vb`): its vector `d = rb - ra`
    /// [m], its force on node `a` (towards `b`) [N] and its strain [-] (NaN-propagating).
    /// Same law as [`accelerations`]: `T = max(0, EA e + BA de/dt)` while `e > 0`, else 0.
    #[inline(always)]
    fn segment(&self, ra: V3, rb: V3, va: V3, vb: V3) -> (V3, V3, f64) {
        let d = sub(rb, ra);
        let l = norm(d);
        let strain = l * self.inv_l0 - 1.0;
        if strain > 0.0 {
            let inv_l = 1.0 / l;
            // EA e + BA (d . dv) / (l l0)
            let t = (self.ea * strain + self.ba_l0 * dot(d, sub(vb, va)) * inv_l).max(0.0);
            let s = t * inv_l;
            (d, [s * d[0], s * d[1], s * d[2]], strain)
        } else {
            (d, [0.0; 3], strain)
        }
    }

    /// Acceleration of a free node between the segments `db` (before, force `fb` on its
    /// first node) and `da` (after, force `fa` on this node), moving at `u`, at height `z`:
    /// net weight, elastic and damping tensions, drag, seabed and the exact inverse of the
    /// node's mass matrix, as in [`accelerations`].
    #[inline(always)]
    fn node_acceleration(&self, fa: V3, fb: V3, da: V3, db: V3, u: V3, z: f64) -> V3 {
        let mut f = [fa[0] - fb[0], fa[1] - fb[1], fa[2] - fb[2] - self.weight];
        // Mean tangent at the node.
        let q0 = [da[0] + db[0], da[1] + db[1], da[2] + db[2]];
        let ql = norm(q0);
        let q = if ql > 0.0 {
            let s = 1.0 / ql;
            [q0[0] * s, q0[1] * s, q0[2] * s]
        } else {
            [0.0, 0.0, 1.0]
        };
        // Drag in still water.
        let ut = dot(u, q);
        let un = [u[0] - ut * q[0], u[1] - ut * q[1], u[2] - ut * q[2]];
        let cn = self.drag_normal * norm(un);
        let ct = self.drag_tangential * ut.abs() * ut;
        f[0] -= cn * un[0] + ct * q[0];
        f[1] -= cn * un[1] + ct * q[1];
        f[2] -= cn * un[2] + ct * q[2];
        // Seabed (crate::physics::seabed's law with the node's contact area folded in).
        let pen = self.bed_z - z;
        if pen > 0.0 {
            f[2] += (self.bed_k * pen - self.bed_c * u[2]).max(0.0);
        }
        // a = M^-1 f = f / (m + a_n) + (q.f) q (1/(m + a_t) - 1/(m + a_n)).
        let s = dot(f, q) * self.inv_mt_minus_mn;
        [
            f[0] * self.inv_mn + s * q[0],
            f[1] * self.inv_mn + s * q[1],
            f[2] * self.inv_mn + s * q[2],
        ]
    }
}

/// One line: constants and state (node positions and velocities).
#[derive(Clone, Debug)]
pub struct LumpedLine {
    /// The line's name (from the configuration).
    pub name: String,
    /// Its constants.
    pub params: LineParams,
    /// Anchor position [m].
    pub anchor: V3,
    /// Fairlead position at zero offset [m].
    pub fairlead_mean: V3,
    /// Node positions [m], `N + 1`, node 0 at the anchor, node `N` at the fairlead.
    pub(crate) pos: Vec<V3>,
    /// Node velocities [m/s].
    pub(crate) vel: Vec<V3>,
    // Scratch of `step`, reused every step (no allocation in the time loop): the segment
    // vectors and the forces of the segments on their first nodes.
    seg_d: Vec<V3>,
    seg_f: Vec<V3>,
    acc: Vec<V3>,
}

/// Nodal accelerations of the free nodes (into `acc[1..N]`) for the state `pos`, `vel`,
/// using `seg_d`, `seg_f` (length `N`) as scratch; returns the largest segment strain
/// (NaN-propagating).
fn accelerations(
    p: &LineParams,
    pos: &[V3],
    vel: &[V3],
    seg_d: &mut [V3],
    seg_f: &mut [V3],
    acc: &mut [V3],
) -> f64 {
    let n = p.segments;
    let inv_l0 = 1.0 / p.l0;
    let mut max_strain = f64::NEG_INFINITY;
    for j in 0..n {
        let d = sub(pos[j + 1], pos[j]);
        let l = norm(d);
        let strain = l * inv_l0 - 1.0;
        max_strain = nan_max(max_strain, strain);
        let mut f = [0.0; 3];
        if strain > 0.0 {
            let dv = sub(vel[j + 1], vel[j]);
            let rate = dot(d, dv) / l * inv_l0;
            let t = (p.ea * strain + p.ba * rate).max(0.0);
            let s = t / l;
            f = [s * d[0], s * d[1], s * d[2]];
        }
        seg_d[j] = d;
        seg_f[j] = f; // force of segment j on node j (towards node j+1)
    }
    let inv_mn = 1.0 / (p.mass + p.added_normal);
    let inv_mt = 1.0 / (p.mass + p.added_tangential);
    for i in 1..n {
        let (fa, fb) = (seg_f[i], seg_f[i - 1]);
        let mut f = [fa[0] - fb[0], fa[1] - fb[1], fa[2] - fb[2] - p.weight];
        // Mean tangent at the node.
        let (da, db) = (seg_d[i], seg_d[i - 1]);
        let mut q = [da[0] + db[0], da[1] + db[1], da[2] + db[2]];
        let ql = norm(q);
        if ql > 0.0 {
            let s = 1.0 / ql;
            q = [q[0] * s, q[1] * s, q[2] * s];
        } else {
            q = [0.0, 0.0, 1.0];
        }
        // Drag in still water.
        let u = vel[i];
        let ut = dot(u, q);
        let un = [u[0] - ut * q[0], u[1] - ut * q[1], u[2] - ut * q[2]];
        let cn = p.drag_normal * norm(un);
        let ct = p.drag_tangential * ut.abs() * ut;
        f[0] -= cn * un[0] + ct * q[0];
        f[1] -= cn * un[1] + ct * q[1];
        f[2] -= cn * un[2] + ct * q[2];
        // Seabed.
        f[2] += p.seabed.force(pos[i][2], u[2], p.contact_area);
        // a = M^-1 f with M = m I + a_n (I - q q^T) + a_t q q^T.
        let ft = dot(f, q);
        let fn_ = [f[0] - ft * q[0], f[1] - ft * q[1], f[2] - ft * q[2]];
        acc[i] = [
            fn_[0] * inv_mn + ft * q[0] * inv_mt,
            fn_[1] * inv_mn + ft * q[1] * inv_mt,
            fn_[2] * inv_mn + ft * q[2] * inv_mt,
        ];
    }
    max_strain
}

impl LumpedLine {
    /// Line `i` of a validated configuration, its nodes not yet placed (call
    /// [`LumpedLine::place_at_rest`]).
    pub fn new(cfg: &SystemConfig, i: usize) -> LumpedLine {
        let params = LineParams::new(cfg, i);
        let n = params.segments;
        let l = &cfg.lines[i];
        LumpedLine {
            name: l.name.clone(),
            params,
            anchor: l.anchor,
            fairlead_mean: l.fairlead,
            pos: vec![l.anchor; n + 1],
            vel: vec![[0.0; 3]; n + 1],
            seg_d: vec![[0.0; 3]; n],
            seg_f: vec![[0.0; 3]; n],
            acc: vec![[0.0; 3]; n + 1],
        }
    }

    /// Fairlead position [m] at surge offset `x` [m].
    #[inline]
    pub fn fairlead_at(&self, x: f64) -> V3 {
        [
            self.fairlead_mean[0] + x,
            self.fairlead_mean[1],
            self.fairlead_mean[2],
        ]
    }

    /// Node positions [m] (node 0 the anchor, the last the fairlead).
    pub fn positions(&self) -> &[V3] {
        &self.pos
    }

    /// The largest segment strain of the current shape [-] (NaN-propagating).
    pub fn max_strain(&self) -> f64 {
        self.pos
            .windows(2)
            .map(|w| norm(sub(w[1], w[0])) / self.params.l0 - 1.0)
            .fold(f64::NEG_INFINITY, nan_max)
    }

    /// Node velocities [m/s].
    pub fn velocities(&self) -> &[V3] {
        &self.vel
    }

    /// Put the line at rest in static equilibrium with the fairlead at offset `x` [m]
    /// moving at `v` [m/s] (only the fairlead node moves; the others are at rest).
    ///
    /// The nodes are first placed on the elastic catenary ([`Catenary::point_at`]) at their
    /// unstretched arc lengths `k l0`, in the vertical plane through the anchor and the
    /// fairlead. That shape is not the discrete equilibrium (a chord is shorter than its arc,
    /// so the segments are less stretched than the continuous line: for the slack example at
    /// 20 segments one segment's tension is 24% off), and started from it the line would ring.
    /// So the discrete static equilibrium is then solved for, by Newton's method on the free
    /// node positions (block-tridiagonal tangent stiffness, Levenberg damping, steps accepted
    /// when they lower the force imbalance or the potential energy), with the seabed contact:
    /// held still from there, the line stays still.
    pub fn place_at_rest(&mut self, x: f64, v: f64) -> Result<(), ModelError> {
        let n = self.params.segments;
        let fair = self.fairlead_at(x);
        let a = self.anchor;
        let dx = fair[0] - a[0];
        let dy = fair[1] - a[1];
        let span = dx.hypot(dy);
        let height = fair[2] - a[2];
        let props = LineProps {
            length: self.params.l0 * n as f64,
            weight: self.params.weight / self.params.l0,
            ea: self.params.ea,
        };
        let cat = Catenary::solve(props, span, height).map_err(|e| {
            ModelError::OutOfRange(format!(
                "line `{}`: no static shape at offset {x} m: {e}",
                self.name
            ))
        })?;
        let eh = if span > 0.0 {
            [dx / span, dy / span]
        } else {
            [1.0, 0.0]
        };
        for k in 0..=n {
            let (xc, zc, _) = cat.point_at(k as f64 * self.params.l0);
            self.pos[k] = [a[0] + xc * eh[0], a[1] + xc * eh[1], a[2] + zc];
            self.vel[k] = [0.0; 3];
        }
        self.pos[0] = a;
        self.pos[n] = fair;
        self.relax()?;
        self.vel[n] = [v, 0.0, 0.0];
        Ok(())
    }

    /// Static net force on each free node (index `i - 1` for node `i`) [N].
    fn static_residual(&self, pos: &[V3], out: &mut [Vector3<f64>]) -> f64 {
        let p = &self.params;
        let n = p.segments;
        let mut seg = vec![Vector3::zeros(); n];
        for (j, s) in seg.iter_mut().enumerate() {
            let d = Vector3::from(sub(pos[j + 1], pos[j]));
            let l = d.norm();
            let t = (p.ea * (l / p.l0 - 1.0)).max(0.0);
            *s = d * (t / l);
        }
        let mut worst: f64 = 0.0;
        for i in 1..n {
            let mut f = seg[i] - seg[i - 1];
            f.z += -p.weight + p.seabed.force(pos[i][2], 0.0, p.contact_area);
            worst = worst.max(f.amax());
            out[i - 1] = f;
        }
        worst
    }

    /// Static potential energy [J] of the free nodes and all segments: elastic, net weight
    /// and seabed (the merit function of the static solve).
    fn static_energy(&self, pos: &[V3]) -> f64 {
        let p = &self.params;
        let n = p.segments;
        let mut e = 0.0;
        for j in 0..n {
            let stretch = (norm(sub(pos[j + 1], pos[j])) - p.l0).max(0.0);
            e += 0.5 * p.ea / p.l0 * stretch * stretch;
        }
        for r in &pos[1..n] {
            e += p.weight * r[2] + p.seabed.energy(r[2], p.contact_area);
        }
        e
    }

    /// Solve the discrete static equilibrium from the current node positions (fairlead and
    /// anchor fixed). See [`LumpedLine::place_at_rest`].
    fn relax(&mut self) -> Result<(), ModelError> {
        let p = self.params;
        let n = p.segments;
        let m = n - 1; // free nodes
        if m == 0 {
            return Ok(());
        }
        // Converged when the largest nodal force imbalance is below 1e-9 of a node's weight.
        let tol = 1e-9 * p.weight;
        let mut f = vec![Vector3::zeros(); m];
        let mut f_trial = vec![Vector3::zeros(); m];
        let mut r = self.static_residual(&self.pos, &mut f);
        let mut pi = self.static_energy(&self.pos);
        let mut lambda = 1e-9; // Levenberg damping, relative to EA / l0
        let k_axial = p.ea / p.l0;
        let mut trial = self.pos.clone();
        let mut diag = vec![Matrix3::zeros(); m];
        let mut off = vec![Matrix3::zeros(); m]; // off[i]: coupling of free node i and i+1
        for _ in 0..500 {
            if r <= tol {
                return Ok(());
            }
            // Tangent stiffness K = -df/dr, block tridiagonal.
            for d in diag.iter_mut() {
                *d = Matrix3::zeros();
            }
            for j in 0..n {
                let d = Vector3::from(sub(self.pos[j + 1], self.pos[j]));
                let l = d.norm();
                let strain = l / p.l0 - 1.0;
                // A slack segment has no stiffness, but the search direction keeps its axial
                // stiffness: with zero stiffness Newton could not find where it tightens
                // (the residual, and so the solution, uses the true no-compression law).
                let u = d / l;
                let t = (p.ea * strain).max(0.0);
                let uu = u * u.transpose();
                let kseg = uu * k_axial + (Matrix3::identity() - uu) * (t / l);
                // Segment j joins nodes j and j+1, i.e. free nodes j-1 and j.
                if j >= 1 {
                    diag[j - 1] += kseg;
                }
                if j < m {
                    diag[j] += kseg;
                }
                if j >= 1 && j < m {
                    off[j - 1] = -kseg;
                }
            }
            for (d, r) in diag.iter_mut().zip(&self.pos[1..n]) {
                if p.seabed.penetration(r[2]) > 0.0 {
                    d[(2, 2)] += p.seabed.stiffness * p.contact_area;
                }
            }
            // Levenberg-damped Newton step with backtracking on the damping.
            let mut accepted = false;
            for _ in 0..30 {
                let mu = lambda * k_axial;
                let step = solve_block_tridiagonal(&diag, &off, &f, mu);
                if let Some(step) = step {
                    trial.copy_from_slice(&self.pos);
                    for (i, s) in step.iter().enumerate() {
                        for c in 0..3 {
                            trial[i + 1][c] += s[c];
                        }
                    }
                    let rt = self.static_residual(&trial, &mut f_trial);
                    let pit = self.static_energy(&trial);
                    // Accept when the force imbalance or the potential energy decreases:
                    // the imbalance is flat while segments are slack (only weight acts), the
                    // energy decreases along the (descent) direction there; near the solution
                    // the imbalance converges quadratically.
                    if rt < r || pit < pi {
                        self.pos.copy_from_slice(&trial);
                        std::mem::swap(&mut f, &mut f_trial);
                        r = rt;
                        pi = pit;
                        lambda = (lambda * 0.1).max(1e-12);
                        accepted = true;
                        break;
                    }
                }
                lambda *= 10.0;
            }
            if !accepted {
                break;
            }
        }
        if r <= 1e-6 * p.weight {
            return Ok(());
        }
        Err(ModelError::OutOfRange(format!(
            "line `{}`: the static equilibrium of the discretised line was not found \
             (largest nodal force imbalance {r:.3e} N)",
            self.name
        )))
    }

    /// Set the fairlead node's position and velocity for surge `x` [m], `v` [m/s].
    #[inline]
    pub fn set_fairlead(&mut self, x: f64, v: f64) {
        let n = self.params.segments;
        self.pos[n] = self.fairlead_at(x);
        self.vel[n] = [v, 0.0, 0.0];
    }

    /// One explicit step of `dt` [s] (symplectic Euler: `v += dt a(x, v)`, then
    /// `x += dt v`), the fairlead node being at its current position and velocity during the
    /// force evaluation and moved to surge `(x_next, v_next)` at the end; returns the health
    /// of the state (largest strain before the update, largest speed after it).
    pub fn step(&mut self, dt: f64, x_next: f64, v_next: f64) -> StepHealth {
        // Limits no value meets: the health is always computed.
        self.step_within(dt, x_next, v_next, f64::NEG_INFINITY, f64::NEG_INFINITY)
            .expect("the health is reported when a limit is exceeded")
    }

    /// [`LumpedLine::step`], returning the health only when a segment strain exceeds
    /// `strain_limit` [-] or a free node's squared speed exceeds `speed2_limit` [m2/s2]
    /// (or a value is NaN): `None` for a healthy step.
    ///
    /// This is the hot loop of the whole program (see `benches/PERFORMANCE.md`). It computes
    /// the forces of `accelerations` (the reference implementation, still used by
    /// [`LumpedLine::energy`] and compared with this one by the tests) in three passes over
    /// contiguous arrays: segments (vector, tension and force on its first node, into
    /// scratch), node accelerations, and the update. The per-step constants
    /// (`StepConstants`) are hoisted out of the loops, no memory is allocated, each
    /// segment costs one square root and one division, each node two square roots and one
    /// division, and the health check is a compare-and-or per value: the exact largest strain
    /// and speed are computed (from the scratch segment vectors and the updated velocities)
    /// only when a limit is exceeded. Results differ from `accelerations` only by rounding
    /// (reciprocals multiplied instead of divisions, the mass-matrix inverse in the form
    /// `F/(m+a_n) + (q.F) q (1/(m+a_t) - 1/(m+a_n))`). (Measured: fusing the three passes
    /// into one, or splitting the square roots into a loop of their own where they vectorise,
    /// was slower or no faster.)
    pub fn step_within(
        &mut self,
        dt: f64,
        x_next: f64,
        v_next: f64,
        strain_limit: f64,
        speed2_limit: f64,
    ) -> Option<StepHealth> {
        let c = StepConstants::new(&self.params);
        let n = self.params.segments;
        let pos = &mut self.pos[..=n];
        let vel = &mut self.vel[..=n];
        let seg_d = &mut self.seg_d[..n];
        let seg_f = &mut self.seg_f[..n];
        // Pass 1: segments (independent iterations: the square roots and divisions of
        // consecutive segments overlap in the pipeline).
        let mut healthy = true;
        for j in 0..n {
            let (d, f, strain) = c.segment(pos[j], pos[j + 1], vel[j], vel[j + 1]);
            healthy &= strain <= strain_limit; // false for NaN
            seg_d[j] = d;
            seg_f[j] = f;
        }
        // Pass 2: accelerations of the free nodes.
        let acc = &mut self.acc[..=n];
        for i in 1..n {
            acc[i] = c.node_acceleration(
                seg_f[i],
                seg_f[i - 1],
                seg_d[i],
                seg_d[i - 1],
                vel[i],
                pos[i][2],
            );
        }
        // Pass 3: symplectic Euler update.
        for i in 1..n {
            let a = acc[i];
            let v = &mut vel[i];
            v[0] += dt * a[0];
            v[1] += dt * a[1];
            v[2] += dt * a[2];
            let vv = *v;
            healthy &= dot(vv, vv) <= speed2_limit; // false for NaN
            let r = &mut pos[i];
            r[0] += dt * vv[0];
            r[1] += dt * vv[1];
            r[2] += dt * vv[2];
        }
        let health = if healthy {
            None
        } else {
            // The exact values, as pass 1 and pass 3 computed them.
            let max_strain = seg_d
                .iter()
                .map(|d| norm(*d) * c.inv_l0 - 1.0)
                .fold(f64::NEG_INFINITY, nan_max);
            let max_v2 = vel[1..n].iter().map(|v| dot(*v, *v)).fold(0.0, nan_max);
            Some(StepHealth {
                max_strain,
                max_speed: max_v2.sqrt(),
            })
        };
        self.set_fairlead(x_next, v_next);
        health
    }

    /// Force of the line on the fairlead [N] (global frame) with the fairlead node at
    /// surge `x` [m], `v` [m/s] and the other nodes as in the state: the last segment's
    /// tension (elastic plus internal damping), see the module docs.
    pub fn fairlead_force_at(&self, x: f64, v: f64) -> V3 {
        self.last_segment_force(self.fairlead_at(x), [v, 0.0, 0.0])
    }

    /// Force of the line on the fairlead [N] in the current state (fairlead node as stored).
    pub fn fairlead_force(&self) -> V3 {
        let n = self.params.segments;
        self.last_segment_force(self.pos[n], self.vel[n])
    }

    /// Force of the last segment on a fairlead node at `fair` [m] moving at `vf` [m/s].
    fn last_segment_force(&self, fair: V3, vf: V3) -> V3 {
        let n = self.params.segments;
        let p = &self.params;
        let d = sub(fair, self.pos[n - 1]);
        let l = norm(d);
        let strain = l / p.l0 - 1.0;
        if strain > 0.0 {
            let dv = sub(vf, self.vel[n - 1]);
            let rate = dot(d, dv) / l / p.l0;
            let t = (p.ea * strain + p.ba * rate).max(0.0);
            let s = -t / l;
            [s * d[0], s * d[1], s * d[2]]
        } else {
            [0.0; 3]
        }
    }

    /// Energies of the line [J]: `(kinetic, gravitational, elastic, seabed)`.
    ///
    /// * kinetic: of the free nodes, with the added mass (the fluid's kinetic energy), in the
    ///   leapfrog form `1/2 v-^T M v+`: symplectic Euler is leapfrog with staggered
    ///   velocities, the stored `v- = v[n-1/2]` and the next `v+ = v- + dt a(x[n], v-)`
    ///   bracket the positions `x[n]`. With the potential energy `U(x[n])` this is the discrete
    ///   energy the scheme conserves exactly for a linear undamped system (and to
    ///   `O(dt^2)` otherwise); it tends to `1/2 v^T M v` as `dt -> 0` and is positive while
    ///   the step is stable. (`1/2 v^T M v` with any single velocity would oscillate by up to
    ///   `(w dt / 2)^2` of the energy of a mode of frequency `w`, tens of % for the
    ///   highest axial modes at the derived step.) `dt` [s] is the step in use;
    /// * gravitational: of the net weight (weight in water), `w l0 z` per free node,
    ///   relative to the surface `z = 0`;
    /// * elastic: `EA/(2 l0) max(0, l - l0)^2` per segment;
    /// * seabed: the contact springs' energy.
    pub fn energy(&self, dt: f64) -> (f64, f64, f64, f64) {
        let p = &self.params;
        let n = p.segments;
        let mut seg_d = vec![[0.0; 3]; n];
        let mut seg_f = vec![[0.0; 3]; n];
        let mut acc = vec![[0.0; 3]; n + 1];
        accelerations(p, &self.pos, &self.vel, &mut seg_d, &mut seg_f, &mut acc);
        let (mut kin, mut grav, mut ela, mut bed) = (0.0, 0.0, 0.0, 0.0);
        for i in 1..n {
            let v = self.vel[i];
            let a = acc[i];
            let w = [v[0] + dt * a[0], v[1] + dt * a[1], v[2] + dt * a[2]];
            let (da, db) = (seg_d[i], seg_d[i - 1]);
            let q0 = [da[0] + db[0], da[1] + db[1], da[2] + db[2]];
            let ql = norm(q0);
            let (vt, wt) = if ql > 0.0 {
                (dot(v, q0) / ql, dot(w, q0) / ql)
            } else {
                (0.0, 0.0)
            };
            kin += 0.5
                * ((p.mass + p.added_normal) * (dot(v, w) - vt * wt)
                    + (p.mass + p.added_tangential) * vt * wt);
            grav += p.weight * self.pos[i][2];
            bed += p.seabed.energy(self.pos[i][2], p.contact_area);
        }
        for d in &seg_d {
            let e = (norm(*d) - p.l0).max(0.0);
            ela += 0.5 * p.ea / p.l0 * e * e;
        }
        (kin, grav, ela, bed)
    }
}

/// Solve `(K + mu I) x = b` for a symmetric block-tridiagonal `K` (3x3 blocks: `diag[i]`,
/// `off[i]` coupling block rows `i` and `i+1`), by block Gaussian elimination (the Thomas
/// algorithm). `None` when a pivot block is singular.
fn solve_block_tridiagonal(
    diag: &[Matrix3<f64>],
    off: &[Matrix3<f64>],
    b: &[Vector3<f64>],
    mu: f64,
) -> Option<Vec<Vector3<f64>>> {
    let m = diag.len();
    let eye = Matrix3::identity() * mu;
    let mut dinv = Vec::with_capacity(m);
    let mut bp = Vec::with_capacity(m);
    let mut d = diag[0] + eye;
    let mut rhs = b[0];
    for i in 0..m {
        if i > 0 {
            // L = K[i][i-1] D'^-1_{i-1}; K[i][i-1] = off[i-1]^T = off[i-1] (symmetric blocks).
            let l: Matrix3<f64> = off[i - 1].transpose() * dinv[i - 1];
            d = diag[i] + eye - l * off[i - 1];
            rhs = b[i] - l * bp[i - 1];
        }
        let inv = d.try_inverse()?;
        dinv.push(inv);
        bp.push(rhs);
    }
    let mut x = vec![Vector3::zeros(); m];
    x[m - 1] = dinv[m - 1] * bp[m - 1];
    for i in (0..m - 1).rev() {
        x[i] = dinv[i] * (bp[i] - off[i] * x[i + 1]);
    }
    if x.iter().all(|v| v.iter().all(|c| c.is_finite())) {
        Some(x)
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn slack() -> SystemConfig {
        SystemConfig::from_file(format!(
            "{}/examples/slack.json",
            env!("CARGO_MANIFEST_DIR")
        ))
        .unwrap()
    }

    #[test]
    fn block_tridiagonal_solver_matches_dense() {
        // A random-ish SPD block-tridiagonal system of 4 blocks.
        let m = 4;
        let mut diag = Vec::new();
        let mut off = Vec::new();
        for i in 0..m {
            let a = Matrix3::new(
                1.0, 0.2, 0.1, //
                0.3, 2.0, 0.4, //
                0.0, 0.5, 1.5,
            ) * (1.0 + i as f64);
            diag.push(a * a.transpose() + Matrix3::identity() * 10.0);
            off.push(Matrix3::new(0.5, 0.1, 0.0, 0.1, -0.3, 0.2, 0.0, 0.2, 0.7));
        }
        let b: Vec<Vector3<f64>> = (0..m)
            .map(|i| Vector3::new(1.0 + i as f64, -2.0, 0.5 * i as f64))
            .collect();
        let x = solve_block_tridiagonal(&diag, &off[..m - 1], &b, 0.0).unwrap();
        let mut k = nalgebra::DMatrix::<f64>::zeros(3 * m, 3 * m);
        for i in 0..m {
            k.view_mut((3 * i, 3 * i), (3, 3)).copy_from(&diag[i]);
            if i + 1 < m {
                k.view_mut((3 * i, 3 * i + 3), (3, 3)).copy_from(&off[i]);
                k.view_mut((3 * i + 3, 3 * i), (3, 3))
                    .copy_from(&off[i].transpose());
            }
        }
        let bb = nalgebra::DVector::from_iterator(3 * m, b.iter().flat_map(|v| v.iter().copied()));
        let xd = k.lu().solve(&bb).unwrap();
        for i in 0..m {
            for c in 0..3 {
                assert!((x[i][c] - xd[3 * i + c]).abs() < 1e-12, "{i} {c}");
            }
        }
    }

    #[test]
    fn relaxed_line_is_in_static_equilibrium() {
        let cfg = slack();
        let mut line = LumpedLine::new(&cfg, 0);
        line.place_at_rest(0.0, 0.0).unwrap();
        let mut f = vec![Vector3::zeros(); line.params.segments - 1];
        let r = line.static_residual(&line.pos, &mut f);
        assert!(r < 1e-6 * line.params.weight, "imbalance {r} N");
        // Accelerations at rest vanish (no damping or drag at rest).
        let n = line.params.segments;
        let acc = node_accelerations(&line);
        for a in &acc[1..n] {
            assert!(norm(*a) < 1e-6, "{a:?}");
        }
    }

    /// Why the relaxation is needed: on the continuous catenary's points the chords are
    /// shorter than the arcs, so the segment tensions are off and the line would ring.
    #[test]
    fn catenary_points_are_not_the_discrete_equilibrium() {
        let cfg = slack();
        let line = LumpedLine::new(&cfg, 0);
        let p = line.params;
        let props = LineProps {
            length: p.l0 * p.segments as f64,
            weight: p.weight / p.l0,
            ea: p.ea,
        };
        let a = line.anchor;
        let span = (line.fairlead_mean[0] - a[0]).abs();
        let cat = Catenary::solve(props, span, line.fairlead_mean[2] - a[2]).unwrap();
        let mut worst: f64 = 0.0;
        for j in 0..p.segments {
            let (x0, z0, _) = cat.point_at(j as f64 * p.l0);
            let (x1, z1, _) = cat.point_at((j + 1) as f64 * p.l0);
            let (_, _, t_mid) = cat.point_at((j as f64 + 0.5) * p.l0);
            let chord = (x1 - x0).hypot(z1 - z0);
            let t = p.ea * (chord / p.l0 - 1.0);
            worst = worst.max((t / t_mid - 1.0).abs());
        }
        println!(
            "largest segment tension error on the catenary's points: {:.1}%",
            100.0 * worst
        );
        assert!(worst > 0.01, "{worst}");
    }

    /// The accelerations of all nodes [m/s2] (anchor and fairlead entries 0) of the line's
    /// current state, by the reference routine [`accelerations`].
    fn node_accelerations(line: &LumpedLine) -> Vec<V3> {
        let n = line.params.segments;
        let mut sd = vec![[0.0; 3]; n];
        let mut sf = vec![[0.0; 3]; n];
        let mut acc = vec![[0.0; 3]; n + 1];
        accelerations(
            &line.params,
            &line.pos,
            &line.vel,
            &mut sd,
            &mut sf,
            &mut acc,
        );
        acc
    }

    /// The reference step: all forces by [`accelerations`], then symplectic Euler.
    fn reference_step(line: &mut LumpedLine, dt: f64, x_next: f64, v_next: f64) {
        let n = line.params.segments;
        let acc = node_accelerations(line);
        let free = line.pos[1..n].iter_mut().zip(&mut line.vel[1..n]);
        for ((r, v), a) in free.zip(&acc[1..n]) {
            for c in 0..3 {
                v[c] += dt * a[c];
                r[c] += dt * v[c];
            }
        }
        line.set_fairlead(x_next, v_next);
    }

    /// The fused, optimised [`LumpedLine::step`] follows the reference implementation to
    /// rounding: 20 s of a 10 m / 8 s surge with the line on and off the seabed (rounding
    /// differences grow with the dynamics, to about 6e-10 of the peak force here).
    #[test]
    fn fused_step_matches_the_reference_forces() {
        let cfg = slack();
        let mut a = LumpedLine::new(&cfg, 0);
        a.place_at_rest(0.0, 0.0).unwrap();
        let mut b = a.clone();
        let dt = 0.8 * a.params.critical_time_step();
        let w = 2.0 * std::f64::consts::PI / 8.0;
        let steps = (20.0 / dt) as usize;
        let (mut worst, mut peak): (f64, f64) = (0.0, 0.0);
        for k in 1..=steps {
            let t = k as f64 * dt;
            let (x, v) = (10.0 * (w * t).sin(), 10.0 * w * (w * t).cos());
            a.step(dt, x, v);
            reference_step(&mut b, dt, x, v);
            peak = peak.max(norm(b.fairlead_force()));
            worst = worst.max(norm(sub(a.fairlead_force(), b.fairlead_force())));
        }
        let worst = worst / peak;
        println!("largest fairlead-force difference over the peak force: {worst:.2e}");
        assert!(worst < 1e-8, "{worst}");
    }

    #[test]
    fn mass_matrix_inverse_is_exact() {
        // M^-1 (M u) = u for a node whose mean tangent is oblique.
        let cfg = slack();
        let mut line = LumpedLine::new(&cfg, 0);
        line.params.added_tangential = 123.0;
        line.params.weight = 0.0;
        line.params.drag_normal = 0.0;
        line.params.drag_tangential = 0.0;
        line.params.ea = 0.0;
        line.params.ba = 0.0;
        let p = line.params;
        let n = p.segments;
        // Straight oblique line, well above the seabed.
        let dir = [0.6, 0.0, 0.8];
        for k in 0..=n {
            let s = k as f64 * p.l0 * 0.9;
            line.pos[k] = [s * dir[0], 0.0, -300.0 + s * dir[2] * 0.01];
        }
        // With EA = 0 there is no force: set a force via a pseudo weight and check a.
        line.params.weight = 1000.0;
        let acc = node_accelerations(&line);
        let d = sub(line.pos[3], line.pos[1]);
        let q = {
            let l = norm(d);
            [d[0] / l, d[1] / l, d[2] / l]
        };
        let a = acc[2];
        // M a should equal (0, 0, -1000).
        let at = dot(a, q);
        let an = [a[0] - at * q[0], a[1] - at * q[1], a[2] - at * q[2]];
        let ma: Vec<f64> = (0..3)
            .map(|c| (p.mass + p.added_normal) * an[c] + (p.mass + 123.0) * at * q[c])
            .collect();
        assert!(
            ma[0].abs() < 1e-9 && ma[1].abs() < 1e-9 && (ma[2] + 1000.0).abs() < 1e-9,
            "{ma:?}"
        );
    }
}
