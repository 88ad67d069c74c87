//! One mooring line of the lumped-mass model: discretisation, state, one explicit time step,
//! the force on the fairlead and the line's energy. The segment law is
//! [`crate::physics::segment`], the nodal force assembly [`crate::physics::node`], the static
//! (discrete) equilibrium [`crate::physics::static_shape`].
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
//! `T = EA max(0, e) + BA de/dt` ([`crate::physics::segment`], MoorDyn's law): no elastic
//! compression, and the internal damping `BA` [N s] (MoorDyn's `BA`, axial force per unit
//! strain rate) on every segment, slack or stretched, so a closing segment pushes.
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

use crate::io::config::{LineType, SystemConfig};
use crate::physics::kinematics::{BodyPoint, RigidMap};
use crate::physics::line_step::{self, accelerations, nan_max, Isa, Scratch};
use crate::physics::node::NodeLaw;
use crate::physics::nodes::{self, Nodes};
use crate::physics::seabed::SeabedContact;
use crate::physics::sections::{LineLaws, SectionLaws, UniformLaws};
use crate::physics::segment::SegmentLaw;
use crate::physics::vector::Vec3;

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
    /// For a line of sections, those of its first (anchor-end) section with `segments` the
    /// line's total ([`crate::physics::sections`] has each section's).
    pub fn new(cfg: &SystemConfig, i: usize) -> LineParams {
        let line = &cfg.lines[i];
        let first = &line.sections()[0];
        let mut p = Self::of_section(
            cfg,
            &cfg.line_types[&first.line_type],
            first.length,
            first.segments,
        );
        p.segments = line.total_segments();
        p
    }

    /// The constants of a uniform piece of line type `lt`, unstretched length `length` [m],
    /// in `n` segments.
    pub fn of_section(cfg: &SystemConfig, lt: &LineType, length: f64, n: usize) -> LineParams {
        let env = &cfg.environment;
        let l0 = length / n as f64;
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

    /// The axial law of this line's segments ([`crate::physics::segment`]).
    #[inline]
    pub fn segment_law(&self) -> SegmentLaw {
        SegmentLaw::new(self.l0, self.ea, self.ba)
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

/// One line: constants and state (node positions and velocities).
#[derive(Clone, Debug)]
pub struct LumpedLine {
    /// The line's name (from the configuration).
    pub name: String,
    /// Its constants.
    pub params: LineParams,
    /// Anchor position [m].
    pub anchor: Vec3,
    /// Fairlead position at zero offset [m].
    pub fairlead_mean: Vec3,
    /// Fairlead position in the vessel's body frame, relative to the reference point [m].
    pub fairlead_body: BodyPoint,
    /// Total unstretched length [m].
    pub length: f64,
    /// Per-segment and per-node constants of a line of sections (`None`: uniform, `params`).
    pub sections: Option<Box<SectionLaws>>,
    /// Node positions [m], `N + 1`, node 0 at the anchor, node `N` at the fairlead.
    pub(crate) pos: Nodes,
    /// Node velocities [m/s].
    pub(crate) vel: Nodes,
    /// The scratch of the step.
    scratch: Scratch,
    /// The compiled version of the step this line runs ([`Isa::detect`] when built).
    pub isa: Isa,
}

impl LumpedLine {
    /// Line `i` of a validated configuration, its nodes not yet placed (call
    /// [`LumpedLine::place_at_rest`]).
    pub fn new(cfg: &SystemConfig, i: usize) -> LumpedLine {
        let params = LineParams::new(cfg, i);
        let n = params.segments;
        let l = &cfg.lines[i];
        let anchor = Vec3::from(l.anchor);
        LumpedLine {
            name: l.name.clone(),
            params,
            anchor,
            fairlead_mean: Vec3::from(cfg.fairlead_earth(i)),
            fairlead_body: BodyPoint(Vec3::from(l.fairlead)),
            length: l.total_length(),
            sections: SectionLaws::new(cfg, i).map(Box::new),
            pos: Nodes::padded(n + 1, nodes::storage(n), anchor),
            vel: Nodes::padded(n + 1, nodes::storage(n), Vec3::zeros()),
            scratch: Scratch::new(n),
            isa: Isa::detect(),
        }
    }

    /// Fairlead position [m] at surge offset `x` [m].
    #[inline]
    pub fn fairlead_at(&self, x: f64) -> Vec3 {
        let mut r = self.fairlead_mean;
        r.x += x;
        r
    }

    /// Node positions [m] (node 0 the anchor, the last the fairlead).
    pub fn positions(&self) -> Vec<Vec3> {
        self.pos.to_vec()
    }

    /// The largest segment strain of the current shape [-] (NaN-propagating).
    pub fn max_strain(&self) -> f64 {
        let law = self.params.segment_law();
        (0..self.params.segments)
            .map(|j| {
                let d = self.pos.get(j + 1) - self.pos.get(j);
                self.law_of(j, &law).strain(d.norm())
            })
            .fold(f64::NEG_INFINITY, nan_max)
    }

    /// The axial law of segment `j` (`uniform`, the line's, for a uniform line).
    #[inline]
    pub(crate) fn law_of<'a>(&'a self, j: usize, uniform: &'a SegmentLaw) -> &'a SegmentLaw {
        match &self.sections {
            None => uniform,
            Some(s) => &s.seg[j],
        }
    }

    /// The per-node constants of node `i` (the line's for a uniform line).
    #[inline]
    pub(crate) fn node_params(&self, i: usize) -> &LineParams {
        match &self.sections {
            None => &self.params,
            Some(s) => &s.node_params[i],
        }
    }

    /// Unstretched arc length of node `i` from the anchor [m].
    pub fn arc_length(&self, i: usize) -> f64 {
        match &self.sections {
            None => i as f64 * self.params.l0,
            Some(s) => s.arc[i],
        }
    }

    /// Critical time step [s] of this line (no safety factor): the smallest of its
    /// sections' ([`LineParams::critical_time_step`]).
    pub fn critical_time_step(&self) -> f64 {
        match &self.sections {
            None => self.params.critical_time_step(),
            Some(s) => s.critical_time_step(),
        }
    }

    /// Fairlead position [m] and velocity [m/s] under the rigid-body map `map`.
    #[inline]
    pub fn fairlead_kinematics(&self, map: &RigidMap) -> (Vec3, Vec3) {
        map.position_velocity(self.fairlead_body)
    }

    /// Set the fairlead node's position [m] and velocity [m/s].
    #[inline]
    pub fn set_fairlead_state(&mut self, pos: Vec3, vel: Vec3) {
        let n = self.params.segments;
        self.pos.set(n, pos);
        self.vel.set(n, vel);
    }

    /// Node velocities [m/s].
    pub fn velocities(&self) -> Vec<Vec3> {
        self.vel.to_vec()
    }

    /// Set the fairlead node's position and velocity for surge `x` [m], `v` [m/s].
    #[inline]
    pub fn set_fairlead(&mut self, x: f64, v: f64) {
        let n = self.params.segments;
        self.pos.set(n, self.fairlead_at(x));
        self.vel.set(n, Vec3::new(v, 0.0, 0.0));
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
    /// This is the hot loop of the whole program (see `benches/PERFORMANCE.md` and
    /// `docs/performance.md`). It runs in three passes over the structure-of-arrays
    /// node state, [`crate::physics::line_step`], which vectorise: segments (vector, tension
    /// and force on its first node, into scratch) and node accelerations (both in
    /// `accelerations`, the one force evaluation), and the update, on the compiled path
    /// [`LumpedLine::isa`] chosen when the line was built. The per-step constants (the [`SegmentLaw`] and the
    /// `NodeLaw`, a few divisions, negligible next to the `O(N)` loop, derived every step so
    /// that a caller who edits the public `params` is never served stale values) are hoisted
    /// out of the loops, no memory is allocated, each segment costs one square root and one
    /// division, each node two square roots and one division, and the health check is a
    /// compare-and-or per value: the exact largest strain and speed are computed (from the
    /// scratch segment vectors and the updated velocities) only when a limit is exceeded.
    /// (Measured on the array-of-3-vectors layout of the nodes, before the structure of arrays: fusing the three passes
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
        let health = self.step_free(dt, strain_limit, speed2_limit);
        self.set_fairlead(x_next, v_next);
        health
    }

    /// [`LumpedLine::step_within`] with the fairlead moved to position `pos_next` [m] and
    /// velocity `vel_next` [m/s] at the end (any direction: the rigid-body fairlead of a
    /// vessel in three degrees of freedom).
    pub fn step_to(
        &mut self,
        dt: f64,
        pos_next: Vec3,
        vel_next: Vec3,
        strain_limit: f64,
        speed2_limit: f64,
    ) -> Option<StepHealth> {
        let health = self.step_free(dt, strain_limit, speed2_limit);
        self.set_fairlead_state(pos_next, vel_next);
        health
    }

    /// The step of the free nodes (fairlead node as stored), see [`LumpedLine::step_within`].
    #[inline]
    fn step_free(&mut self, dt: f64, strain_limit: f64, speed2_limit: f64) -> Option<StepHealth> {
        let law = self.params.segment_law();
        match self.sections.take() {
            None => {
                let laws = UniformLaws {
                    seg: law,
                    node: NodeLaw::new(&self.params),
                };
                self.step_with(&laws, dt, strain_limit, speed2_limit)
            }
            Some(s) => {
                let h = self.step_with(&*s, dt, strain_limit, speed2_limit);
                self.sections = Some(s);
                h
            }
        }
    }

    /// [`line_step::step`] on this line's state and scratch.
    #[inline(always)]
    fn step_with<L: LineLaws>(
        &mut self,
        laws: &L,
        dt: f64,
        strain_limit: f64,
        speed2_limit: f64,
    ) -> Option<StepHealth> {
        line_step::step(
            self.isa,
            laws,
            &mut self.pos,
            &mut self.vel,
            &mut self.scratch,
            dt,
            strain_limit,
            speed2_limit,
        )
    }

    /// Force of the line on the fairlead [N] (global frame) with the fairlead node at
    /// surge `x` [m], `v` [m/s] and the other nodes as in the state: the last segment's
    /// tension (elastic plus internal damping), see the module docs.
    pub fn fairlead_force_at(&self, x: f64, v: f64) -> Vec3 {
        self.last_segment_force(self.fairlead_at(x), Vec3::new(v, 0.0, 0.0))
    }

    /// Force of the line on the fairlead [N] (global frame) with the fairlead node at `fair`
    /// [m] moving at `vf` [m/s] and the other nodes as in the state.
    pub fn fairlead_force_with(&self, fair: Vec3, vf: Vec3) -> Vec3 {
        self.last_segment_force(fair, vf)
    }

    /// Strain [-] of the last segment with the fairlead node at `fair` [m] and the other nodes
    /// as in the state.
    pub fn fairlead_strain_with(&self, fair: Vec3) -> f64 {
        let n = self.params.segments;
        let law = self.params.segment_law();
        self.law_of(n - 1, &law)
            .strain((fair - self.pos.get(n - 1)).norm())
    }

    /// Force of the line on the fairlead [N] in the current state (fairlead node as stored).
    pub fn fairlead_force(&self) -> Vec3 {
        let n = self.params.segments;
        self.last_segment_force(self.pos.get(n), self.vel.get(n))
    }

    /// Force of the last segment on a fairlead node at `fair` [m] moving at `vf` [m/s]: the
    /// opposite of its force on its first node.
    fn last_segment_force(&self, fair: Vec3, vf: Vec3) -> Vec3 {
        let n = self.params.segments;
        let law = self.params.segment_law();
        -self
            .law_of(n - 1, &law)
            .force(fair - self.pos.get(n - 1), vf - self.vel.get(n - 1))
    }

    /// The accelerations of all nodes [m/s2] (anchor and fairlead entries 0) and the segment
    /// vectors [m] of the current state, by the force evaluation of the step.
    pub(crate) fn node_accelerations(&self) -> (Vec<Vec3>, Vec<Vec3>) {
        let mut s = Scratch::new(self.params.segments);
        self.accelerations_into(&mut s);
        (s.acc.to_vec(), s.seg_d.to_vec())
    }

    /// The force evaluation of the step on the current state into `s` (a scratch of this
    /// line's size): the free nodes' accelerations [m/s2], the segment vectors [m] and the
    /// segments' forces on their first nodes [N] ([`line_step::accelerations`], portable path).
    pub(crate) fn accelerations_into(&self, s: &mut Scratch) {
        match &self.sections {
            None => accelerations::<_, 4>(
                &UniformLaws {
                    seg: self.params.segment_law(),
                    node: NodeLaw::new(&self.params),
                },
                &self.pos,
                &self.vel,
                s,
                f64::INFINITY,
            ),
            Some(l) => accelerations::<_, 4>(&**l, &self.pos, &self.vel, s, f64::INFINITY),
        };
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
    /// * elastic: `EA/(2 l0) max(0, l - l0)^2` per segment ([`SegmentLaw::elastic_energy`]);
    /// * seabed: the contact springs' energy.
    pub fn energy(&self, dt: f64) -> (f64, f64, f64, f64) {
        let p = &self.params;
        let n = p.segments;
        let law = p.segment_law();
        let (acc, seg_d) = self.node_accelerations();
        let (mut kin, mut grav, mut ela, mut bed) = (0.0, 0.0, 0.0, 0.0);
        for i in 1..n {
            let p = self.node_params(i);
            let v = self.vel.get(i);
            let w = v + acc[i] * dt;
            let q0 = seg_d[i] + seg_d[i - 1];
            let ql = q0.norm();
            let (vt, wt) = if ql > 0.0 {
                (v.dot(&q0) / ql, w.dot(&q0) / ql)
            } else {
                (0.0, 0.0)
            };
            kin += 0.5
                * ((p.mass + p.added_normal) * (v.dot(&w) - vt * wt)
                    + (p.mass + p.added_tangential) * vt * wt);
            grav += p.weight * self.pos.z[i];
            bed += p.seabed.energy(self.pos.z[i], p.contact_area);
        }
        for (j, d) in seg_d.iter().enumerate() {
            ela += self.law_of(j, &law).elastic_energy(d.norm());
        }
        (kin, grav, ela, bed)
    }
}

#[cfg(test)]
#[path = "line_tests.rs"]
mod tests;
