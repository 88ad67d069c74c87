//! The implicit time step of one lumped-mass line: generalised-alpha with modified
//! Newton iterations on the line's block-tridiagonal iteration matrix. Selected by
//! `simulation.integrator = {"implicit": {...}}` ([`crate::io::config::Integrator`]); the
//! explicit symplectic Euler of [`crate::physics::line`] stays the default.
//!
//! Units SI (m, s, kg, N); global frame of [`crate::io::config`].
//!
//! # Equations
//! The free nodes `1..N-1` of a line obey `M(q) qdd = F(q, v)` (node mass matrix `M` and
//! force `F` of [`crate::physics::node`], the segment law of [`crate::physics::segment`], the
//! seabed of [`crate::physics::seabed`]); the anchor is fixed and the fairlead node
//! prescribed by the vessel. The force evaluation is the explicit step's
//! ([`crate::physics::line_step::accelerations`], which returns `A(q, v) = M^-1 F`): one
//! place for the physics.
//!
//! # Scheme: generalised-alpha (Chung and Hulbert 1993), acceleration form
//! In the form of Arnold and Bruls (2007) for `M(q) qdd = F(q, v)`, with the accelerations
//! `qdd_n` [m/s2] satisfying the equations of motion at every step and the auxiliary
//! ("pseudo") accelerations `a_n` [m/s2], a step of `h` [s] is
//!
//! * `q+ = q + h v + h^2 (1/2 - beta) a + h^2 beta a+`,
//! * `v+ = v + h (1 - gamma) a + h gamma a+`,
//! * `(1 - alpha_m) a+ + alpha_m a = (1 - alpha_f) qdd+ + alpha_f qdd`,
//! * `M(q+) qdd+ = F(q+, v+)`,
//!
//! with, from the spectral radius at infinite frequency `rho_inf` in [0, 1],
//! `alpha_m = (2 rho_inf - 1) / (rho_inf + 1)`, `alpha_f = rho_inf / (rho_inf + 1)`,
//! `gamma = 1/2 - alpha_m + alpha_f`, `beta = (1 - alpha_m + alpha_f)^2 / 4`.
//! It is second order, unconditionally stable for linear systems, and its amplification of
//! a mode of frequency `w` tends to `rho_inf` per step as `w h -> infinity` (the unresolved
//! axial modes of a stiff line are damped by that factor per step) while the resolved modes
//! are damped least among schemes with that `rho_inf` (Chung and Hulbert). `rho_inf = 1` is
//! the trapezoidal rule (average acceleration: no numerical damping, energy-conserving for a
//! linear system, `a = qdd` throughout). Why this scheme: one solve per Newton iteration of
//! the same block-tridiagonal structure as the static solve, second order, and the
//! high-frequency damping is a parameter instead of a side effect of the step (HHT's
//! `alpha` is the special case `alpha_m = 0`, with less control; backward Euler damps the
//! resolved modes too, first order).
//!
//! # Newton iterations
//! The unknown is `x = qdd+` of the free nodes; `q+ = q^ + c_q x`, `v+ = v^ + c_v x` with
//! `c_q = h^2 beta (1 - alpha_f) / (1 - alpha_m)` [s2], `c_v = h gamma (1 - alpha_f) /
//! (1 - alpha_m)` [s] and the predictor terms `q^`, `v^` from the old state. The residual is
//! the nodal force imbalance `r_i = M_i (x_i - A_i(q+, v+))` [N]; the iteration matrix [kg]
//! is `S = M - c_q K - c_v C` with `K = dF/dq` [N/m] and `C = dF/dv` [N s/m]:
//!
//! * segments: `SegmentLaw::force_partials_held` of each segment (`P_d`, `P_dv`, exact, the
//!   elastic part's as held for the step; a slack segment has its damping's): node `i` gets
//!   `-P(i) - P(i-1)` on its diagonal and `P(i)` at `(i, i+1)` and at `(i+1, i)` (block
//!   tridiagonal, not symmetric: the internal damping makes `P_d` non-symmetric);
//! * seabed, while the contact pushes: `-k d l0` in `K_zz`, `-c d l0` in `C_zz`;
//! * drag, the tangent `q` held: `-c_n |u_n| (I - q q^T + n n^T) - 2 c_t |u_t| q q^T`
//!   in `C` (`n = u_n / |u_n|`);
//! * the dependence of `M` and of the drag directions on the tangent `q` is left out
//!   (modified Newton: it converges linearly at the rate of what is left out).
//!
//! `S` is factored once ([`crate::physics::tridiagonal::BlockLu`]) and kept over iterations
//! and over the sub-steps of one advance (communication step) of the same `h` while the
//! iterations contract by at least [`REFACTOR_RATE`] per iteration; otherwise it is
//! assembled again at the current iterate. It is not kept from one advance to the next (a
//! restored state continues bit-identically).
//! An iteration is converged when the largest `|r_i|` is at most `tolerance` times the
//! line's largest segment force (or its heaviest node's weight when every segment is slack).
//! Slack segments and seabed contact switch `K` and `C`: when the iterations grow with a
//! fresh matrix, or exceed `max_iterations`, the step is undone and taken as two halves,
//! at most [`MAX_CUTS`] times deep; beyond that the step fails
//! ([`crate::physics::lumped::LumpedMass`] rolls the call back and reports a divergence).
//!
//! # Energy
//! With no physical dissipation the energy `1/2 v^T M v + U(q)` of a released line is
//! constant to `O(h^2)` at `rho_inf = 1` and decays at `rho_inf < 1` by the scheme's
//! numerical damping of each mode, most for the unresolved modes; it does not grow
//! (measured in tests/integration/implicit.rs).

use crate::io::config::ImplicitSettings;
use crate::physics::line::{LumpedLine, StepHealth};
use crate::physics::line_step::{nan_max, Scratch};
use crate::physics::node::mean_tangent;
use crate::physics::tridiagonal::BlockLu;
use crate::physics::vector::Vec3;
use nalgebra::Matrix3;

/// The iterations keep the factored matrix while each one shrinks the residual by at least
/// this factor; a slower one has the matrix assembled and factored again.
pub const REFACTOR_RATE: f64 = 0.25;
/// The most times a step is cut in half before it fails (`h / 16`).
pub const MAX_CUTS: u32 = 4;

/// The generalised-alpha parameters of a spectral radius `rho_inf` (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GenAlpha {
    /// `alpha_m` [-].
    pub alpha_m: f64,
    /// `alpha_f` [-].
    pub alpha_f: f64,
    /// `beta` [-].
    pub beta: f64,
    /// `gamma` [-].
    pub gamma: f64,
}

impl GenAlpha {
    /// The parameters of Chung and Hulbert for `rho_inf` in [0, 1].
    pub fn new(rho_inf: f64) -> GenAlpha {
        let alpha_m = (2.0 * rho_inf - 1.0) / (rho_inf + 1.0);
        let alpha_f = rho_inf / (rho_inf + 1.0);
        let gamma = 0.5 - alpha_m + alpha_f;
        let s = 1.0 - alpha_m + alpha_f;
        GenAlpha {
            alpha_m,
            alpha_f,
            beta: 0.25 * s * s,
            gamma,
        }
    }
}

/// The counters of the implicit steps (summed over lines and steps).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct NewtonStats {
    /// Line steps taken (the halves of a cut step counted each).
    pub steps: u64,
    /// Newton iterations (linear solves).
    pub iterations: u64,
    /// Assemblies and factorisations of the iteration matrix.
    pub factorizations: u64,
    /// Force evaluations (residuals).
    pub evaluations: u64,
    /// Steps cut in half.
    pub cuts: u64,
}

/// The implicit integrator's state of one line (accelerations) and its reused buffers.
#[derive(Clone, Debug)]
pub struct ImplicitLine {
    /// The accelerations `qdd` of the nodes [m/s2] (`N + 1`; anchor and fairlead unused).
    pub(crate) acc: Vec<Vec3>,
    /// The auxiliary accelerations `a` [m/s2] (same layout).
    pub(crate) pseudo: Vec<Vec3>,
    /// The step `h` [s] the factored matrix is for (`None`: no usable factors).
    factored_for: Option<f64>,
    lu: BlockLu,
    diag: Vec<Matrix3<f64>>,
    off: Vec<Matrix3<f64>>,
    rhs: Vec<Vec3>,
    dx: Vec<Vec3>,
    /// Predictor terms `q^`, `v^` of the free nodes.
    q_hat: Vec<Vec3>,
    v_hat: Vec<Vec3>,
    /// The state at the start of the step (nodes 0..=N, accelerations), for a cut.
    saved: Vec<Vec3>,
    /// The taut/slack switch of each segment held over this step's iterations (module docs).
    taut: Vec<bool>,
    /// The seabed-contact switch of each node held over this step's iterations.
    contact: Vec<bool>,
    /// The same at the start of the caller's step (before any cut).
    start: Vec<Vec3>,
    scratch: Scratch,
}

impl ImplicitLine {
    /// The integrator state of `line`, started from its current state (`a = qdd = A(q, v)`).
    pub fn new(line: &LumpedLine) -> ImplicitLine {
        let n = line.params.segments;
        let mut s = ImplicitLine {
            acc: vec![Vec3::zeros(); n + 1],
            pseudo: vec![Vec3::zeros(); n + 1],
            factored_for: None,
            lu: BlockLu::default(),
            diag: Vec::new(),
            off: Vec::new(),
            rhs: Vec::new(),
            dx: Vec::new(),
            q_hat: Vec::new(),
            v_hat: Vec::new(),
            saved: Vec::new(),
            taut: vec![false; n],
            contact: vec![false; n + 1],
            start: Vec::new(),
            scratch: Scratch::new(n),
        };
        s.restart(line);
        s
    }

    /// Start again from the line's current state: `qdd = a = A(q, v)`, no factors.
    pub fn restart(&mut self, line: &LumpedLine) {
        line.accelerations_into(&mut self.scratch);
        let n = line.params.segments;
        for i in 0..=n {
            let a = if i == 0 || i == n {
                Vec3::zeros()
            } else {
                self.scratch.acc.get(i)
            };
            self.acc[i] = a;
            self.pseudo[i] = a;
        }
        self.factored_for = None;
    }

    /// The factors are stale (after a restore of the state).
    pub fn invalidate(&mut self) {
        self.factored_for = None;
    }

    fn save(&mut self, line: &LumpedLine) {
        self.saved.clear();
        self.saved.extend(line.pos.iter());
        self.saved.extend(line.vel.iter());
        self.saved.extend_from_slice(&self.acc);
        self.saved.extend_from_slice(&self.pseudo);
    }

    fn restore(&mut self, line: &mut LumpedLine) {
        let m = line.pos.len();
        line.pos.assign(&self.saved[..m]);
        line.vel.assign(&self.saved[m..2 * m]);
        self.acc.copy_from_slice(&self.saved[2 * m..3 * m]);
        self.pseudo.copy_from_slice(&self.saved[3 * m..4 * m]);
    }

    /// Advance `line` by `h` [s], the fairlead at `fair(s)` = (position [m], velocity [m/s])
    /// at `s` [s] into the step, cutting the step in half where Newton does not converge
    /// (module docs). Returns the health of the new state, or why the step failed (the line
    /// is then as it was at the start of the step).
    pub fn step(
        &mut self,
        line: &mut LumpedLine,
        ga: &GenAlpha,
        set: &ImplicitSettings,
        h: f64,
        fair: &dyn Fn(f64) -> (Vec3, Vec3),
        stats: &mut NewtonStats,
    ) -> Result<StepHealth, String> {
        self.save(line);
        std::mem::swap(&mut self.start, &mut self.saved);
        let r = self.step_cut(line, ga, set, 0.0, h, fair, stats, 0);
        if r.is_err() {
            std::mem::swap(&mut self.start, &mut self.saved);
            self.restore(line);
            self.factored_for = None;
        }
        r?;
        let n = line.params.segments;
        let max_speed = (1..n)
            .map(|i| line.vel.get(i).norm())
            .fold(f64::NEG_INFINITY, nan_max);
        Ok(StepHealth {
            max_strain: line.max_strain(),
            max_speed,
        })
    }

    /// The step from `s0` to `s0 + h` [s] into the caller's step, as two halves on failure.
    #[allow(clippy::too_many_arguments)]
    fn step_cut(
        &mut self,
        line: &mut LumpedLine,
        ga: &GenAlpha,
        set: &ImplicitSettings,
        s0: f64,
        h: f64,
        fair: &dyn Fn(f64) -> (Vec3, Vec3),
        stats: &mut NewtonStats,
        depth: u32,
    ) -> Result<(), String> {
        self.save(line);
        stats.steps += 1;
        let (p, v) = fair(s0 + h);
        line.set_fairlead_state(p, v);
        match self.newton(line, ga, set, h, stats) {
            Ok(()) => Ok(()),
            Err(why) if depth >= MAX_CUTS => Err(format!(
                "Newton did not converge at step {h:.3e} s after {MAX_CUTS} cuts: {why}"
            )),
            Err(_) => {
                self.restore(line);
                self.factored_for = None;
                stats.cuts += 1;
                let half = 0.5 * h;
                self.step_cut(line, ga, set, s0, half, fair, stats, depth + 1)?;
                self.step_cut(line, ga, set, s0 + half, half, fair, stats, depth + 1)
            }
        }
    }

    /// The Newton iterations of one step of `h` [s] (fairlead already at its new state).
    #[inline(never)]
    fn newton(
        &mut self,
        line: &mut LumpedLine,
        ga: &GenAlpha,
        set: &ImplicitSettings,
        h: f64,
        stats: &mut NewtonStats,
    ) -> Result<(), String> {
        let n = line.params.segments;
        if n < 2 {
            return Ok(());
        }
        let w = (1.0 - ga.alpha_f) / (1.0 - ga.alpha_m);
        let (cq, cv) = (h * h * ga.beta * w, h * ga.gamma * w);
        // Predictor terms, and the start value x = qdd (constant acceleration).
        self.q_hat.clear();
        self.v_hat.clear();
        for i in 1..n {
            let (q, v, a, qdd) = (
                line.pos.get(i),
                line.vel.get(i),
                self.pseudo[i],
                self.acc[i],
            );
            let a_known = (qdd * ga.alpha_f - a * ga.alpha_m) / (1.0 - ga.alpha_m);
            self.q_hat
                .push(q + v * h + a * (h * h * (0.5 - ga.beta)) + a_known * (h * h * ga.beta));
            self.v_hat
                .push(v + a * (h * (1.0 - ga.gamma)) + a_known * (h * ga.gamma));
        }
        if self.factored_for != Some(h) {
            self.factored_for = None;
        }
        // The switches: as at the start of the step, or at the predictor (first evaluation).
        let law = line.params.segment_law();
        for j in 0..n {
            let d = line.pos.get(j + 1) - line.pos.get(j);
            self.taut[j] = line.law_of(j, &law).strain(d.norm()) > 0.0;
        }
        for i in 1..n {
            let p = line.node_params(i);
            self.contact[i] = p.seabed.node(p.contact_area).in_contact(line.pos.z[i]);
        }
        let mut x: Vec<Vec3> = self.acc[1..n].to_vec();
        let mut last = f64::INFINITY;
        let mut fresh = false;
        let mut iterations = 0;
        loop {
            for i in 1..n {
                line.pos.set(i, self.q_hat[i - 1] + x[i - 1] * cq);
                line.vel.set(i, self.v_hat[i - 1] + x[i - 1] * cv);
            }
            let (norm, scale) = self.residual(line, &x, iterations == 0);
            stats.evaluations += 1;
            if !norm.is_finite() {
                return Err("non-finite residual".into());
            }
            if norm <= set.tolerance * scale {
                break;
            }
            if iterations >= set.max_iterations {
                return Err(format!(
                    "{iterations} iterations left a residual of {norm:.3e} N (tolerance \
                     {:.1e} of {scale:.3e} N)",
                    set.tolerance
                ));
            }
            let rate = norm / last;
            if rate >= 1.0 && fresh {
                return Err(format!("the residual grew ({last:.3e} -> {norm:.3e} N)"));
            }
            fresh = self.factored_for.is_none() || rate > REFACTOR_RATE;
            if fresh {
                if !self.factor(line, cq, cv) {
                    return Err("singular iteration matrix".into());
                }
                stats.factorizations += 1;
                self.factored_for = Some(h);
            }
            if !self.lu.solve(&self.rhs, &mut self.dx) {
                return Err("non-finite Newton update".into());
            }
            for (xi, d) in x.iter_mut().zip(&self.dx) {
                *xi -= *d;
            }
            iterations += 1;
            stats.iterations += 1;
            last = norm;
        }
        for i in 1..n {
            let a_new = (self.acc[i] * ga.alpha_f + x[i - 1] * (1.0 - ga.alpha_f)
                - self.pseudo[i] * ga.alpha_m)
                / (1.0 - ga.alpha_m);
            self.pseudo[i] = a_new;
            self.acc[i] = x[i - 1];
        }
        Ok(())
    }

    /// The residual `r_i = M_i (x_i - A_i)` [N] of the current state into `rhs` (free nodes
    /// in order); returns its largest norm [N] and the force scale of the tolerance [N]
    /// (the largest segment force, at least the heaviest node weight).
    ///
    /// The force is the step's ([`LumpedLine::accelerations_into`]), corrected where a
    /// segment's or a node's switch differs from the one held for the step: a segment held
    /// taut pulls with its elastic law continued, one held slack with its damping alone
    /// ([`SegmentLaw::tension_held`]); a node
    /// held in contact gets [`NodeContact::force_continued`], one held out of contact none.
    /// On the first evaluation of a step (`first`) the switches of the predictor are added.
    ///
    /// [`SegmentLaw::tension_held`]: crate::physics::segment::SegmentLaw::tension_held
    /// [`NodeContact::force_continued`]: crate::physics::seabed::NodeContact::force_continued
    #[inline(never)]
    fn residual(&mut self, line: &LumpedLine, x: &[Vec3], first: bool) -> (f64, f64) {
        line.accelerations_into(&mut self.scratch);
        let n = line.params.segments;
        let s = &self.scratch;
        self.rhs.clear();
        let mut scale = 0.0f64;
        for i in 1..n {
            let p = line.node_params(i);
            let q = mean_tangent(s.seg_d.get(i), s.seg_d.get(i - 1));
            let g = x[i - 1] - s.acc.get(i);
            let (mn, mt) = (p.mass + p.added_normal, p.mass + p.added_tangential);
            let mut r = g * mn + q * ((mt - mn) * q.dot(&g));
            let bed = p.seabed.node(p.contact_area);
            let (z, vz) = (line.pos.z[i], line.vel.z[i]);
            let now = bed.in_contact(z);
            if first {
                self.contact[i] |= now;
            }
            if now != self.contact[i] {
                let held = if self.contact[i] {
                    bed.force_continued(z, vz)
                } else {
                    0.0
                };
                r.z -= held - bed.force(z, vz);
            }
            scale = scale.max(p.weight.abs());
            self.rhs.push(r);
        }
        let law = line.params.segment_law();
        for j in 0..n {
            let f = s.seg_f.get(j);
            scale = scale.max(f.norm());
            let lj = line.law_of(j, &law);
            let d = s.seg_d.get(j);
            let l = d.norm();
            let now = lj.strain(l) > 0.0;
            if first {
                self.taut[j] |= now;
            }
            if now == self.taut[j] {
                continue;
            }
            let dv = line.vel.get(j + 1) - line.vel.get(j);
            let held = lj.force_held(d, dv, self.taut[j]);
            // The segment pulls node j with `held` instead of `f`, node j + 1 with the opposite.
            let delta = held - f;
            if j >= 1 {
                self.rhs[j - 1] -= delta;
            }
            if j + 1 < n {
                self.rhs[j] += delta;
            }
        }
        let norm = self.rhs.iter().fold(0.0f64, |m, r| nan_max(m, r.norm()));
        (norm, scale)
    }

    /// Assemble and factor `S = M - c_q K - c_v C` at the current state (module docs) with
    /// the switches held for the step, the segment vectors in the scratch being those of this
    /// state; false when singular.
    #[inline(never)]
    fn factor(&mut self, line: &LumpedLine, cq: f64, cv: f64) -> bool {
        let n = line.params.segments;
        let law = line.params.segment_law();
        let s = &self.scratch;
        // G(j) = c_q P_d(j) + c_v P_dv(j) of each segment.
        let g: Vec<Matrix3<f64>> = (0..n)
            .map(|j| {
                let dv = line.vel.get(j + 1) - line.vel.get(j);
                let (pd, pdv) =
                    line.law_of(j, &law)
                        .force_partials_held(s.seg_d.get(j), dv, self.taut[j]);
                Matrix3::from_fn(|r, c| cq * pd[r][c] + cv * pdv[r][c])
            })
            .collect();
        self.diag.clear();
        self.off.clear();
        for i in 1..n {
            let p = line.node_params(i);
            let q = mean_tangent(s.seg_d.get(i), s.seg_d.get(i - 1));
            let qq = q * q.transpose();
            let (mn, mt) = (p.mass + p.added_normal, p.mass + p.added_tangential);
            let mut d = Matrix3::identity() * mn + qq * (mt - mn) + g[i] + g[i - 1];
            // Drag, the tangent held.
            let u = line.vel.get(i);
            let ut = u.dot(&q);
            let un = u - q * ut;
            let unl = un.norm();
            if unl > 0.0 {
                let nn = (un / unl) * (un / unl).transpose();
                d += (Matrix3::identity() - qq + nn) * (cv * p.drag_normal * unl);
            }
            d += qq * (cv * 2.0 * p.drag_tangential * ut.abs());
            // Seabed, while it pushes.
            let (kb, cb) = p.seabed.node_coefficients(p.contact_area);
            let bed = p.seabed.node(p.contact_area);
            if self.contact[i] && bed.force_continued(line.pos.z[i], u.z) > 0.0 {
                d[(2, 2)] += cq * kb + cv * cb;
            }
            self.diag.push(d);
            if i + 1 < n {
                self.off.push(-g[i]);
            }
        }
        self.lu.factor(&self.diag, &self.off, &self.off, 0.0)
    }
}
