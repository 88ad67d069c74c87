//! The lumped-mass (MoorDyn-like) dynamic model of a whole mooring system.
//!
//! Every line is discretised as in [`crate::physics::line`] (module docs there: masses, added mass,
//! drag, axial elasticity without compression, internal damping on every segment); the seabed is
//! [`crate::physics::seabed`]. Units SI; global frame of [`crate::io::config`]. The fairlead of every line
//! is driven by the vessel: through the surge interface ([`ForceModel`], [`LumpedMass::advance_with`])
//! by the surge `x(t)` [m] (position = mean fairlead + `(x, 0, 0)`, velocity `(v, 0, 0)`), and in
//! three degrees of freedom ([`crate::physics::spread`], [`LumpedMass::advance_motion`]) by the
//! rigid-body map of [`crate::physics::kinematics`], of which surge is the case `y = psi = 0`, to
//! the last bit. A line of sections has per-segment constants ([`crate::physics::sections`]).
//!
//! # Fairlead force and reaction
//! The force of a line on the fairlead is the tension (elastic plus internal damping) of its
//! last segment acting on the fairlead node; the fairlead node's own mass, weight and drag are
//! not included (the vessel simulator owns the fairlead's inertia). The reaction is
//! `R = -(sum over lines of the x-force on the fairlead)` [N] (docs/method.md's sign: positive
//! restoring).
//!
//! # Time integration
//! Symplectic (semi-implicit) Euler, one force evaluation per step:
//! `v[n+1] = v[n] + dt a(x[n], v[n])`, `x[n+1] = x[n] + dt v[n+1]`. Among one-evaluation
//! explicit schemes it is the natural one for a stiff spring-mass chain: it is symplectic
//! (no secular energy drift of the undamped system, verified by the tests), its stability
//! limit for an oscillator is `dt < 2/w` (the same as leapfrog, twice forward Euler's zero;
//! forward Euler is unconditionally unstable for undamped oscillators), and read as leapfrog
//! with staggered velocities it is second order in positions. RK2 needs two evaluations per
//! step for the same stability limit.
//!
//! `simulation.integrator = {"implicit": {...}}` replaces this by generalised-alpha with
//! Newton iterations per line ([`crate::physics::implicit_step`]), at the file's `dt`; its
//! state then includes the nodes' accelerations (saved state tag 7150002).
//!
//! # Stable time step
//! [`LumpedMass::stable_time_step`] is `dt = 0.8 * min over lines of dt_crit`, with
//! `dt_crit = 4 / (g + sqrt(g^2 + 4 w^2))` the exact stability limit of symplectic Euler
//! for a damped oscillator (`w^2 dt^2 + 2 g dt < 4`), and, for the lightest free node
//! (`m* = mu l0 + rho min(Can, Cat) A_b l0`),
//! `w^2 = 4 EA/(l0 m*) + k_b d l0 / m*` (highest axial chain mode plus seabed contact spring)
//! and `g = 4 BA/(l0 m*) + c_b d l0 / m*` (internal damping of that mode plus seabed
//! damper; without stiffness this is `dt < 2 m / c`). See
//! [`crate::physics::line::LineParams::critical_time_step`]. The factor 0.8 covers what the bound
//! leaves out (transverse geometric stiffness `T/l`, drag, the mean-tangent mass matrix).
//! `cfg.simulation.dt` overrides it.
//!
//! # Initial state
//! [`ForceModel::initialize`] puts each line on its catenary at the start offset and then
//! solves the discrete static equilibrium (see [`crate::physics::line::LumpedLine::place_at_rest`]), so a
//! fairlead held still sees a constant force from `t = 0` on. An offset at which the lines
//! cannot reach (the static shape would strain a segment beyond [`MAX_STRAIN`]) is refused
//! with [`ModelError::OutOfRange`].
//!
//! # Divergence
//! A non-finite state, a node faster than 1e3 m/s or a segment strain above 50% ends the
//! run with [`ModelError::Diverged`]; the lines are put back as they were at the start of the
//! failed [`ForceModel::advance`] (so a saved state is always finite), and the model refuses
//! [`ForceModel::loads`] and [`ForceModel::advance`] until it is initialised or restored
//! again. A communication step needing more than [`MAX_SEGMENT_STEPS`] segment sub-steps is
//! refused before any work.

use crate::io::config::{Integrator, SystemConfig};
use crate::io::number::Num;
use crate::model::{ForceModel, Loads, ModelError, Surge};
use crate::physics::implicit::Implicit;
use crate::physics::implicit_step::NewtonStats;
use crate::physics::kinematics::VesselMotion;
use crate::physics::line::{LineParams, LumpedLine};
use crate::physics::nodes::Nodes;
use crate::physics::sections::SectionLaws;
use crate::physics::vector::Vec3;

/// Safety factor on the critical time step.
pub const TIME_STEP_SAFETY: f64 = 0.8;
/// A node faster than this [m/s] means the integration blew up.
pub const MAX_NODE_SPEED: f64 = 1e3;
/// A segment strain above this [-] means the integration blew up.
pub const MAX_STRAIN: f64 = 0.5;
/// The most work one [`LumpedMass::advance_with`] call takes, in segment sub-steps (sub-steps
/// times the segments of all lines): a longer step is refused before any work, so that a
/// host's single communication step cannot hang it (about 2 to 15 s of CPU time for the
/// explicit integrator, more for the implicit one's Newton iterations).
pub const MAX_SEGMENT_STEPS: f64 = 5e7;
/// First number of a saved state (format tag).
const STATE_TAG: f64 = 7_150_001.0;
/// First number of a saved state of the implicit integrator (its accelerations follow).
const STATE_TAG_IMPLICIT: f64 = 7_150_002.0;

/// Energies of the whole system [J] (see [`LumpedLine::energy`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Energy {
    /// Kinetic energy of the free nodes, including added mass [J].
    pub kinetic: f64,
    /// Potential energy of the net weight relative to `z = 0` [J].
    pub gravitational: f64,
    /// Elastic energy of the segments [J].
    pub elastic: f64,
    /// Elastic energy of the seabed contact springs [J].
    pub seabed: f64,
}

impl Energy {
    /// The sum of the four [J].
    pub fn total(&self) -> f64 {
        self.kinetic + self.gravitational + self.elastic + self.seabed
    }
}

/// The lumped-mass model of all lines of a system.
#[derive(Clone, Debug)]
pub struct LumpedMass {
    pub(crate) lines: Vec<LumpedLine>,
    pub(crate) dt_max: f64,
    pub(crate) t: f64,
    pub(crate) diverged: Option<(f64, String)>,
    /// The node positions and velocities of each line at the start of the current
    /// [`LumpedMass::advance_with`] call (reused buffers).
    pub(crate) checkpoint: Vec<[Nodes; 2]>,
    /// Mean position of the vessel's reference point [m] (earth frame).
    pub(crate) origin: Vec3,
    /// The implicit integrator when the system file asks for it (`None`: explicit).
    pub(crate) implicit: Option<Implicit>,
}

impl LumpedMass {
    /// The model at rest in static equilibrium with the fairlead at `x = 0`.
    pub fn new(cfg: &SystemConfig) -> Result<LumpedMass, ModelError> {
        cfg.validate()
            .map_err(|e| ModelError::InvalidInput(e.to_string()))?;
        let lines = (0..cfg.lines.len())
            .map(|i| LumpedLine::new(cfg, i))
            .collect();
        let mut m = LumpedMass {
            lines,
            dt_max: cfg
                .simulation
                .dt
                .unwrap_or_else(|| Self::stable_time_step(cfg)),
            t: 0.0,
            diverged: None,
            checkpoint: Vec::new(),
            origin: Vec3::from(cfg.reference_point()),
            implicit: match cfg.simulation.integrator {
                Integrator::Explicit => None,
                Integrator::Implicit(s) => Some(Implicit::new(s)),
            },
        };
        m.initialize_motion(&VesselMotion::default())?;
        Ok(m)
    }

    /// The derived stable time step [s] of a configuration, including the safety factor
    /// [`TIME_STEP_SAFETY`] (formula in the module docs); ignores `cfg.simulation.dt`.
    pub fn stable_time_step(cfg: &SystemConfig) -> f64 {
        (0..cfg.lines.len())
            .map(|i| match SectionLaws::new(cfg, i) {
                None => LineParams::new(cfg, i).critical_time_step(),
                Some(s) => s.critical_time_step(),
            })
            .fold(f64::INFINITY, f64::min)
            * TIME_STEP_SAFETY
    }

    /// The largest step in use [s]: `cfg.simulation.dt` when given, else the derived one.
    pub fn time_step(&self) -> f64 {
        self.dt_max
    }

    /// The implicit integrator's counters (`None` for the explicit scheme).
    pub fn newton_stats(&self) -> Option<NewtonStats> {
        self.implicit.as_ref().map(|i| i.stats)
    }

    /// Model time since the last [`ForceModel::initialize`] [s].
    pub fn time(&self) -> f64 {
        self.t
    }

    /// The lines (state included), in configuration order.
    pub fn lines(&self) -> &[LumpedLine] {
        &self.lines
    }

    /// Force of each line on the fairlead [N], global frame, in the current state.
    pub fn fairlead_forces(&self) -> Vec<Vec3> {
        self.lines.iter().map(LumpedLine::fairlead_force).collect()
    }

    /// Force of each line on the fairlead [N], global frame, with the fairlead at `now`
    /// (other nodes as in the state), as in [`ForceModel::loads`].
    pub fn fairlead_forces_at(&self, now: Surge) -> Vec<Vec3> {
        self.lines
            .iter()
            .map(|l| l.fairlead_force_at(now.x, now.v))
            .collect()
    }

    /// Fairlead tension magnitude of each line [N], in the current state.
    pub fn tensions(&self) -> Vec<f64> {
        self.fairlead_forces().iter().map(|f| f.norm()).collect()
    }

    /// Fairlead tension magnitude of each line [N] with the fairlead at `now`.
    pub fn tensions_at(&self, now: Surge) -> Vec<f64> {
        self.fairlead_forces_at(now)
            .iter()
            .map(|f| f.norm())
            .collect()
    }

    /// The lines' names, in configuration order.
    pub fn line_names(&self) -> Vec<String> {
        self.lines.iter().map(|l| l.name.clone()).collect()
    }

    /// Energies of the system [J] in the current state (see [`LumpedLine::energy`]).
    pub fn energy(&self) -> Energy {
        let mut e = Energy::default();
        // The implicit scheme's velocities are at the positions' time: `1/2 v^T M v`.
        let dt = if self.implicit.is_some() {
            0.0
        } else {
            self.dt_max
        };
        for l in &self.lines {
            let (k, g, el, b) = l.energy(dt);
            e.kinetic += k;
            e.gravitational += g;
            e.elastic += el;
            e.seabed += b;
        }
        e
    }

    fn check_usable(&self) -> Result<(), ModelError> {
        match &self.diverged {
            Some((t, reason)) => Err(ModelError::Diverged {
                t: *t,
                reason: format!("{reason} (the model must be initialised again)"),
            }),
            None => Ok(()),
        }
    }

    /// Each line at rest with its fairlead at the vessel motion `start`; refuses a pose the
    /// lines cannot reach.
    pub(crate) fn place_lines_at(&mut self, start: &VesselMotion) -> Result<(), ModelError> {
        let map = start.rigid_map(self.origin);
        let q = start.pose;
        for l in &mut self.lines {
            // Quick refusal of an offset no stretch the model accepts can reach.
            let (fair, vf) = l.fairlead_kinematics(&map);
            let d = (fair - l.anchor).norm();
            let length = match &l.sections {
                None => l.params.l0 * l.params.segments as f64,
                Some(_) => l.length,
            };
            let reach = length * (1.0 + MAX_STRAIN);
            if d.is_nan() || d > reach {
                return Err(ModelError::OutOfRange(format!(
                    "line `{}`: at pose x = {:.4e} m, y = {:.4e} m, psi = {:.4e} rad the \
                     fairlead is {d:.4e} m from the anchor, beyond the {reach:.4e} m the line \
                     reaches at the strain limit {MAX_STRAIN}",
                    l.name, q.x, q.y, q.psi
                )));
            }
            l.place_at_rest_at(fair, vf)?;
            let strain = l.max_strain();
            if strain.is_nan() || strain > MAX_STRAIN {
                return Err(ModelError::OutOfRange(format!(
                    "line `{}`: at pose x = {:.4e} m, y = {:.4e} m, psi = {:.4e} rad the static \
                     shape has a segment strain of {strain:.4} (limit {MAX_STRAIN})",
                    l.name, q.x, q.y, q.psi
                )));
            }
        }
        Ok(())
    }

    fn save_checkpoint(&mut self) {
        self.checkpoint
            .resize_with(self.lines.len(), Default::default);
        for (saved, l) in self.checkpoint.iter_mut().zip(&self.lines) {
            saved[0].copy_from(&l.pos);
            saved[1].copy_from(&l.vel);
        }
        if let Some(imp) = &mut self.implicit {
            imp.save_checkpoint();
        }
    }

    fn restore_checkpoint(&mut self) {
        for (saved, l) in self.checkpoint.iter().zip(&mut self.lines) {
            l.pos.copy_from(&saved[0]);
            l.vel.copy_from(&saved[1]);
        }
        if let Some(imp) = &mut self.implicit {
            imp.restore_checkpoint();
        }
    }

    /// Advance by `h` [s] with the fairlead following `path(s)` for `s` in `[0, h]` (`s` the
    /// time since the start of this call): `n = ceil(h / dt_max)` sub-steps of
    /// `dt = h / n`, the fairlead at `path(k dt)` during sub-step `k`.
    ///
    /// A step needing more than [`MAX_SEGMENT_STEPS`] segment sub-steps is refused before any
    /// work. On an error the lines are put back as they were at the start of the call (time
    /// included), so the state stays finite and can be saved; after a divergence the model
    /// still refuses to go on until it is initialised or restored.
    pub fn advance_with(&mut self, h: f64, path: &dyn Fn(f64) -> Surge) -> Result<(), ModelError> {
        self.advance_motion(h, &|s| {
            let q = path(s);
            VesselMotion::surge(q.x, q.v, q.a)
        })
    }

    /// [`LumpedMass::advance_with`] for a vessel in three degrees of freedom: each fairlead
    /// follows `path(s)` by rigid-body kinematics ([`crate::physics::kinematics`]).
    pub fn advance_motion(
        &mut self,
        h: f64,
        path: &dyn Fn(f64) -> VesselMotion,
    ) -> Result<(), ModelError> {
        self.check_usable()?;
        crate::model::check_step(h)?;
        let ratio = (h / self.dt_max).ceil();
        let segments: usize = self.lines.iter().map(|l| l.params.segments).sum();
        let work = ratio * segments as f64;
        if work.is_nan() || work > MAX_SEGMENT_STEPS {
            let most = (MAX_SEGMENT_STEPS / segments as f64).floor() * self.dt_max;
            return Err(ModelError::InvalidInput(format!(
                "the step {h:.4e} s needs {ratio:.4e} sub-steps of {:.4e} s over {segments} \
                 segments, more than the {MAX_SEGMENT_STEPS:e} segment sub-steps one step may \
                 take (at most {most:.4e} s here); use shorter communication steps",
                self.dt_max
            )));
        }
        let n = (ratio as usize).max(1);
        let dt = h / n as f64;
        let start = path(0.0);
        if !start.is_finite() {
            return Err(ModelError::InvalidInput(format!(
                "non-finite fairlead kinematics ({start}) at t = {} s",
                self.t
            )));
        }
        self.save_checkpoint();
        let map = start.rigid_map(self.origin);
        for l in &mut self.lines {
            let (p, v) = l.fairlead_kinematics(&map);
            l.set_fairlead_state(p, v);
        }
        for k in 0..n {
            let s = if k + 1 == n { h } else { (k + 1) as f64 * dt };
            let next = path(s);
            if !next.is_finite() {
                self.restore_checkpoint();
                return Err(ModelError::InvalidInput(format!(
                    "non-finite fairlead kinematics ({next}) at t = {} s",
                    self.t + s
                )));
            }
            let map = next.rigid_map(self.origin);
            for (i, l) in self.lines.iter_mut().enumerate() {
                let health = match &mut self.implicit {
                    None => {
                        let (p, v) = l.fairlead_kinematics(&map);
                        l.step_to(dt, p, v, MAX_STRAIN, MAX_NODE_SPEED * MAX_NODE_SPEED)
                    }
                    Some(imp) => {
                        let (body, origin, s0) = (l.fairlead_body, self.origin, s - dt);
                        let fair = |u: f64| {
                            let at = if u == dt { s } else { s0 + u };
                            path(at).rigid_map(origin).position_velocity(body)
                        };
                        match imp.step_line(i, l, dt, &fair) {
                            Ok(h) => Some(h),
                            Err(why) => {
                                let (t, name) = (self.t + s, l.name.clone());
                                self.restore_checkpoint();
                                let reason = format!("line `{name}`: {why}");
                                self.diverged = Some((t, reason.clone()));
                                return Err(ModelError::Diverged { t, reason });
                            }
                        }
                    }
                };
                let Some(health) = health else {
                    continue;
                };
                let bad = if health.max_strain.is_nan() || health.max_strain > MAX_STRAIN {
                    Some(format!(
                        "line `{}`: segment strain {:.4} (limit {MAX_STRAIN}); \
                         time step {dt:.3e} s (derived stable step {:.3e} s)",
                        l.name,
                        health.max_strain,
                        l.critical_time_step() * TIME_STEP_SAFETY
                    ))
                } else if health.max_speed.is_nan() || health.max_speed > MAX_NODE_SPEED {
                    Some(format!(
                        "line `{}`: node speed {:.4e} m/s (limit {MAX_NODE_SPEED} m/s); \
                         time step {dt:.3e} s (derived stable step {:.3e} s)",
                        l.name,
                        health.max_speed,
                        l.critical_time_step() * TIME_STEP_SAFETY
                    ))
                } else {
                    None
                };
                if let Some(reason) = bad {
                    let t = self.t + s;
                    self.restore_checkpoint();
                    self.diverged = Some((t, reason.clone()));
                    return Err(ModelError::Diverged { t, reason });
                }
            }
        }
        self.t += h;
        Ok(())
    }
}

impl ForceModel for LumpedMass {
    /// At rest in discrete static equilibrium at `start`; time 0
    /// ([`LumpedMass::initialize_motion`]).
    fn initialize(&mut self, start: &VesselMotion) -> Result<(), ModelError> {
        self.initialize_motion(start)
    }

    /// The loads with the fairleads at `now`, the other nodes as in the state
    /// ([`LumpedMass::loads_into`]).
    fn loads(&self, now: &VesselMotion, out: &mut Loads) -> Result<(), ModelError> {
        self.loads_into(now, out)
    }

    fn advance(&mut self, start: &VesselMotion, h: f64) -> Result<(), ModelError> {
        self.advance_from(start, h)
    }

    /// `[tag, t, number of lines, segments of each line..., then per line the positions
    /// (x, y, z of nodes 0..=N) and the velocities (same layout)]`.
    fn save_state(&self) -> Vec<f64> {
        let tag = match self.implicit {
            None => STATE_TAG,
            Some(_) => STATE_TAG_IMPLICIT,
        };
        let mut s = vec![tag, self.t, self.lines.len() as f64];
        s.extend(self.lines.iter().map(|l| l.params.segments as f64));
        for l in &self.lines {
            s.extend(l.pos.iter().flat_map(|r| [r.x, r.y, r.z]));
            s.extend(l.vel.iter().flat_map(|v| [v.x, v.y, v.z]));
        }
        if let Some(imp) = &self.implicit {
            s.extend(imp.state());
        }
        s
    }

    fn restore_state(&mut self, state: &[f64]) -> Result<(), ModelError> {
        let nl = self.lines.len();
        let header = 3 + nl;
        let nodes = self
            .lines
            .iter()
            .map(|l| 6 * (l.params.segments + 1))
            .sum::<usize>();
        let (tag, expected) = match self.implicit {
            None => (STATE_TAG, header + nodes),
            Some(_) => (STATE_TAG_IMPLICIT, header + 2 * nodes),
        };
        if state.len() != expected {
            return Err(ModelError::InvalidInput(format!(
                "a lumped-mass state of this system has {expected} numbers, got {}",
                state.len()
            )));
        }
        if state[0] != tag
            || state[2] != nl as f64
            || self
                .lines
                .iter()
                .enumerate()
                .any(|(i, l)| state[3 + i] != l.params.segments as f64)
        {
            return Err(ModelError::InvalidInput(
                "the state was not saved by a lumped-mass model of this system with this \
                 integrator (format tag, line count or segment counts differ)"
                    .into(),
            ));
        }
        if let Some(k) = state.iter().position(|v| !v.is_finite()) {
            return Err(ModelError::InvalidInput(format!(
                "the state has a non-finite value at index {k}"
            )));
        }
        let mut k = header;
        for l in &mut self.lines {
            for i in 0..l.pos.len() {
                l.pos
                    .set(i, Vec3::new(state[k], state[k + 1], state[k + 2]));
                k += 3;
            }
            for i in 0..l.vel.len() {
                l.vel
                    .set(i, Vec3::new(state[k], state[k + 1], state[k + 2]));
                k += 3;
            }
        }
        if let Some(imp) = &mut self.implicit {
            imp.set_state(&state[k..]);
        }
        self.t = state[1];
        self.diverged = None;
        Ok(())
    }
}

/// A recorded run of the lumped-mass model: samples at `t` of the imposed motion, the
/// reaction `R` [N] and each line's fairlead tension [N] (`tensions[line][sample]`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Record {
    /// Sample times [s].
    pub t: Vec<f64>,
    /// Fairlead surge offset [m].
    pub x: Vec<f64>,
    /// Fairlead surge velocity [m/s].
    pub v: Vec<f64>,
    /// Fairlead surge acceleration [m/s2].
    pub a: Vec<f64>,
    /// Reaction `R` [N] (positive restoring).
    pub r: Vec<f64>,
    /// Fairlead tension magnitude [N], one vector per line (`tensions[line][sample]`).
    pub tensions: Vec<Vec<f64>>,
    /// The lines' names, in the order of `tensions`.
    pub line_names: Vec<String>,
    /// Each line's largest segment strain over the samples and when (in the order of
    /// `line_names`).
    pub peak_strains: Vec<PeakStrain>,
}

/// A line's largest segment strain over the samples of a run ([`LumpedLine::max_strain`] at
/// each sample).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PeakStrain {
    /// The strain [-].
    pub strain: f64,
    /// The sample time [s] at which it was reached.
    pub t: f64,
}

impl PeakStrain {
    /// Raise each line's peak to its current strain at time `t` (`peaks` in the order of
    /// the model's lines; a NaN strain is kept, so that it is never hidden).
    pub fn update(peaks: &mut [PeakStrain], model: &LumpedMass, t: f64) {
        for (p, l) in peaks.iter_mut().zip(model.lines()) {
            let e = l.max_strain();
            if e > p.strain || (e.is_nan() && !p.strain.is_nan()) {
                *p = PeakStrain { strain: e, t };
            }
        }
    }
}

/// Run from rest under an analytic motion, recording every `output_dt` [s] from `t = 0` to
/// `duration` [s] (the last sample at the largest multiple of `output_dt` not after
/// `duration`); `progress(fraction)` is called now and then. Between samples the fairlead
/// follows `motion` exactly (evaluated at every sub-step).
///
/// At sample `i` the model's state has been advanced to `t_i` and `R_i` is
/// `-Fx` of [`ForceModel::loads`] with the fairlead at `motion(t_i)`.
pub fn simulate(
    cfg: &SystemConfig,
    motion: &dyn Fn(f64) -> Surge,
    duration: f64,
    output_dt: f64,
    progress: &dyn Fn(f64),
) -> Result<Record, ModelError> {
    if !(duration.is_finite() && duration >= 0.0) {
        return Err(ModelError::InvalidInput(format!(
            "the duration must be non-negative and finite, got {} s",
            Num(duration)
        )));
    }
    if !(output_dt.is_finite() && output_dt > 0.0) {
        return Err(ModelError::InvalidInput(format!(
            "the output interval must be positive and finite, got {} s",
            Num(output_dt)
        )));
    }
    let samples = (duration / output_dt * (1.0 + 1e-12)).floor() as usize + 1;
    if samples > 100_000_000 {
        return Err(ModelError::InvalidInput(format!(
            "{samples} output samples are too many (duration {duration} s, interval {output_dt} s)"
        )));
    }
    let mut model = LumpedMass::new(cfg)?;
    let names = model.line_names();
    let mut rec = Record {
        tensions: vec![Vec::with_capacity(samples); names.len()],
        peak_strains: vec![PeakStrain::default(); names.len()],
        line_names: names,
        ..Record::default()
    };
    let t: Vec<f64> = (0..samples).map(|i| i as f64 * output_dt).collect();
    // The host loop, with the advance following the exact imposed path through each interval
    // and the tensions recorded at each sample.
    crate::model::host::drive(
        &mut model,
        &t,
        &|i| motion(t[i]).motion(),
        &mut |m: &mut LumpedMass, i, h| {
            let ti = t[i];
            m.advance_with(h, &|s| motion(ti + s))
        },
        &mut |m: &LumpedMass, i, now, loads| {
            PeakStrain::update(&mut rec.peak_strains, m, t[i]);
            rec.t.push(t[i]);
            rec.x.push(now.pose.x);
            rec.v.push(now.rate.vx);
            rec.a.push(now.accel.ax);
            rec.r.push(-loads.fx);
            for (k, tension) in loads.tensions.iter().enumerate() {
                rec.tensions[k].push(*tension);
            }
        },
        progress,
    )
    .map_err(crate::model::host::HostError::into_model_error)?;
    Ok(rec)
}
