//! The Mooring FMU's model on the generic slave ([`fmi2_slave::Model`]): the variables of
//! [`super::variables`] over a [`ForceModel`] from the factory (a [`Linearized`] one, for
//! `fmi2GetDirectionalDerivative`).
//!
//! The run state is one value, [`RunState`]: start values at instantiation and `fmi2Reset`,
//! cloned into every FMU state (with the force model's own state, [`ForceModel::save_state`])
//! and serialised by the slave. A new piece of run state is a new field of it, nothing else.
//! The force model itself is derived: built from the run state's kind and coefficients (by
//! [`Mooring::build`], the one place that builds models) at `fmi2ExitInitializationMode`,
//! rebuilt when a tuned coefficient or a restored state asks for another one.
//!
//! The inputs are the vessel's motion in three degrees of freedom ([`MOTION_INPUTS`]); the
//! outputs the loads of [`ForceModel::loads`] (`Fx, Fy, Fz, Mz`, `T_<line>`), computed once
//! per `fmi2GetReal` call that reads any of them, into one buffer the instance reuses. In the
//! equivalent mode (surge-only models) `Fy = Mz = 0`, a nonzero sway or yaw input is refused
//! once the mode is fixed (and by the model itself at initialization), and `Fz`, `T_<line>`
//! are the quasi-static values at the pose, computed only when read (so reading `Fx` alone
//! costs what it did).
//!
//! [`ForceModel`]: crate::model::ForceModel
//! [`ForceModel::loads`]: crate::model::ForceModel::loads
//! [`ForceModel::save_state`]: crate::model::ForceModel::save_state

use super::derivatives::{self, Point};
use super::estimator::AccelerationEstimator;
use super::models;
use super::resources::{self, ModelFactory};
use super::validity::RANGE_LIMIT_RATIO;
use super::variables::{
    array_of, motion_of, pick, surge_of, ModelKind, RealVar, MOTION_INPUTS, RANGE_WARNING_RATIO,
    VR_MODEL, VR_USE_ACCELERATION,
};
use crate::model::jacobian::{Input, Linearized, Output};
use crate::model::Loads;
use crate::physics::kinematics::{PoseAccel, VesselMotion};
use fmi2_slave::{Context, Instantiation};
use serde::{Deserialize, Serialize};

/// Everything of an instance that changes while it runs, except the force model's own state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunState {
    /// The `model` parameter.
    pub kind: ModelKind,
    /// The `use_acceleration_input` parameter.
    pub use_acceleration_input: bool,
    /// The motion inputs of [`MOTION_INPUTS`]: `x` [m], `v` [m/s], `a` [m/s2], `y` [m],
    /// `psi` [rad], `vy` [m/s], `r` [rad/s], `ay` [m/s2], `r_dot` [rad/s2].
    pub inputs: [f64; 9],
    /// The equivalent model's coefficients (tunable parameters).
    pub coefficients: Vec<f64>,
    /// The velocity samples of the last communication point, for the accelerations from the
    /// velocities.
    pub estimator: AccelerationEstimator,
    /// The vessel motion at the end of the last step (layout of `inputs`), until the master
    /// sets an input.
    pub held: Option<[f64; 9]>,
    /// True from the range warning of an excursion (`range_ratio` above
    /// [`RANGE_WARNING_RATIO`] at the start of a step) until the ratio is back at or below 1.
    pub range_warned: bool,
}

impl RunState {
    /// The start values.
    fn start(factory: &dyn ModelFactory) -> RunState {
        RunState {
            kind: factory.default_kind(),
            use_acceleration_input: true,
            inputs: [0.0; 9],
            coefficients: factory.coefficient_starts().to_vec(),
            estimator: AccelerationEstimator::new(),
            held: None,
            range_warned: false,
        }
    }
}

/// An FMU state of the Mooring model: the run state and the force model's state (`None`
/// before a model exists, i.e. before `fmi2ExitInitializationMode`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Saved {
    pub run: RunState,
    pub model: Option<Vec<f64>>,
}

/// A force model and what it was built from.
struct Built {
    kind: ModelKind,
    coefficients: Vec<f64>,
    model: Box<dyn Linearized>,
}

/// The Mooring FMU's model.
pub struct Mooring {
    factory: Box<dyn ModelFactory>,
    run: RunState,
    built: Option<Built>,
    /// The loads of the last output read (reused buffer, not state).
    loads: Loads,
    /// The quasi-static model behind `Fz` and `T_<line>` in the equivalent mode, built on
    /// first use (memoryless, not state).
    statics: Option<Box<dyn Linearized>>,
    /// A coefficient was set since the built model was checked against the run state's
    /// coefficients (not state: a build, a restore and a reset bring them together).
    tuned: bool,
}

impl Mooring {
    /// A model at its start values.
    pub fn new(factory: Box<dyn ModelFactory>) -> Mooring {
        let run = RunState::start(&*factory);
        let lines = factory.line_names().len();
        Mooring {
            factory,
            run,
            built: None,
            loads: Loads::with_lines(lines),
            statics: None,
            tuned: false,
        }
    }

    /// A force model of `kind` from the factory.
    fn build(&self, kind: ModelKind, coefficients: &[f64]) -> Result<Built, String> {
        let model = self
            .factory
            .build(kind, coefficients)
            .map_err(|e| format!("cannot build the {} model: {e}", kind.name()))?;
        Ok(Built {
            kind,
            coefficients: coefficients.to_vec(),
            model,
        })
    }

    /// The vessel motion the model is driven with at time `t`.
    ///
    /// After `fmi2DoStep` and until the master sets an input, this is the vessel where the
    /// step left it: the step's start motion extrapolated through the step (constant
    /// accelerations), which is the path the model followed. Reading `Fx` there (as fmpy's
    /// `simulate_fmu` does before it sets the next inputs) gives the force at the end of the
    /// step, not the force of stale inputs against the advanced line state. With
    /// `use_acceleration_input` false the accelerations are the estimator's.
    fn motion(&self, t: f64) -> VesselMotion {
        if let Some(held) = &self.run.held {
            return motion_of(held);
        }
        let mut m = motion_of(&self.run.inputs);
        if !self.run.use_acceleration_input {
            let [ax, ay, r_dot] = self
                .run
                .estimator
                .estimate(t, [m.rate.vx, m.rate.vy, m.rate.r]);
            m.accel = PoseAccel { ax, ay, r_dot };
        }
        m
    }

    /// True when the equivalent mode runs a surge-only model
    /// ([`ModelFactory::equivalent_surge_only`]).
    fn surge_only_equivalent(&self) -> bool {
        self.run.kind == ModelKind::Equivalent && self.factory.equivalent_surge_only()
    }

    /// The range watch at the start of a step from `start`, after the model's advance from
    /// it (equivalent mode only: the other models are valid at any offset): one warning per
    /// excursion of `range_ratio`
    /// ([`super::range`]) above [`RANGE_WARNING_RATIO`], re-armed when the ratio is back at
    /// or below 1.
    fn watch_range(&mut self, cx: &Context, start: &VesselMotion) -> Result<(), String> {
        if self.run.kind != ModelKind::Equivalent {
            return Ok(());
        }
        // The model's own watch (the spread's composed model, from the frames it advanced
        // with) or the factory's.
        let own = self
            .built
            .as_ref()
            .and_then(|b| b.model.start_range_ratio());
        let ratio = match own {
            Some(r) => r,
            None => self.factory.range_ratio(start)?,
        };
        self.refuse_beyond_limit(ratio, start, &|| {
            format!("t = {} s, the start of the step", cx.time)
        })?;
        if self.run.range_warned {
            if ratio <= 1.0 {
                self.run.range_warned = false;
            }
        } else if ratio > RANGE_WARNING_RATIO {
            self.run.range_warned = true;
            cx.logger.warning(&format!(
                "t = {} s: {} by a factor {ratio:.3} (range_ratio); its force is extrapolated \
                 (warned once until the inputs are back inside)",
                cx.time,
                self.factory.range_excursion(start)
            ));
        }
        Ok(())
    }

    /// The loads at time `t` into `self.loads`, refusing non-finite ones.
    fn compute_loads(&mut self, t: f64) -> Result<(), String> {
        self.sync_coefficients()?;
        let now = self.motion(t);
        let r = match &self.built {
            Some(b) => b.model.loads(&now, &mut self.loads),
            None => {
                // Initialization mode: the model is built at fmi2ExitInitializationMode.
                // Build a temporary one to report the initial value.
                let mut b = self.build(self.run.kind, &self.run.coefficients)?;
                b.model
                    .initialize(&now)
                    .and_then(|()| b.model.loads(&now, &mut self.loads))
            }
        };
        r.map_err(|e| e.to_string())?;
        self.check_loads(t, &self.loads)
    }

    /// The quasi-static loads at the pose of time `t` into `out` (the equivalent mode's `Fz`
    /// and `T_<line>`).
    fn compute_static(&mut self, t: f64, out: &mut Loads) -> Result<(), String> {
        let now = self.motion(t);
        self.statics_model()?
            .loads(&now, out)
            .map_err(|e| e.to_string())?;
        self.check_loads(t, out)
    }

    /// The quasi-static model behind the equivalent mode's `Fz` and `T_<line>`, built on first
    /// use.
    fn statics_model(&mut self) -> Result<&dyn Linearized, String> {
        if self.statics.is_none() {
            let m = self
                .factory
                .build(ModelKind::QuasiStatic, &self.run.coefficients)
                .map_err(|e| format!("cannot build the quasi-static model: {e}"))?;
            self.statics = Some(m);
        }
        match &self.statics {
            Some(m) => Ok(m.as_ref()),
            None => Err("no quasi-static model (internal error)".into()),
        }
    }

    /// Refuse loads outside the validity domain ([`super::validity`]): non-finite ones, ones
    /// beyond the lines' capacity, and the equivalent model's beyond [`RANGE_LIMIT_RATIO`]
    /// times its identified range at the motion of time `t`.
    fn check_loads(&self, t: f64, l: &Loads) -> Result<(), String> {
        if !(l.is_finite() && l.tensions.iter().all(|q| q.is_finite())) {
            return Err(format!(
                "the {} model gave non-finite loads (Fx {}, Fy {}, Fz {}, Mz {}, tensions {:?}) \
                 at t = {t} s",
                self.run.kind.name(),
                l.fx,
                l.fy,
                l.fz,
                l.mz,
                l.tensions
            ));
        }
        // A spread's composed model refuses its own loads beyond the limit (from the frames
        // of its forces); the surge-only models' ratio is the factory's, three divisions.
        if self.surge_only_equivalent() {
            self.check_range(&self.motion(t), &|| format!("t = {t} s"))?;
        }
        if let Some(v) = self.factory.validity() {
            v.check_loads(l, self.run.kind.name())?;
        }
        Ok(())
    }

    /// Refuse a motion beyond [`RANGE_LIMIT_RATIO`] times the equivalent model's identified
    /// range; `at` names where (in the reason).
    fn check_range(&self, now: &VesselMotion, at: &dyn Fn() -> String) -> Result<(), String> {
        self.refuse_beyond_limit(self.factory.range_ratio(now)?, now, at)
    }

    /// Refuse a range ratio `ratio` at `now` beyond [`RANGE_LIMIT_RATIO`].
    fn refuse_beyond_limit(
        &self,
        ratio: f64,
        now: &VesselMotion,
        at: &dyn Fn() -> String,
    ) -> Result<(), String> {
        if ratio > RANGE_LIMIT_RATIO {
            return Err(format!(
                "{}: {} by a factor {ratio:.3} (range_ratio), beyond the {RANGE_LIMIT_RATIO} \
                 up to which the equivalent model is extrapolated; use model = lumped_mass (2) \
                 or quasi_static (3) there, or identify it on a wider motion",
                at(),
                self.factory.range_excursion(now)
            ));
        }
        Ok(())
    }

    /// Rebuild the equivalent model when its coefficients were tuned since it was built.
    fn sync_coefficients(&mut self) -> Result<(), String> {
        if !self.tuned {
            return Ok(());
        }
        let Some(b) = &self.built else { return Ok(()) };
        if b.kind != ModelKind::Equivalent || b.coefficients == self.run.coefficients {
            self.tuned = false;
            return Ok(());
        }
        // The version-1 polynomial is memoryless; the memory model's filter states (version 2)
        // are carried over, so that tuning a coefficient does not reset the filters.
        let old = b.model.save_state();
        let mut new = self.build(ModelKind::Equivalent, &self.run.coefficients)?;
        new.model
            .restore_state(&old)
            .map_err(|e| format!("cannot rebuild the equivalent model: {e}"))?;
        self.built = Some(new);
        self.tuned = false;
        Ok(())
    }

    /// Refuse setting `kind` variables after initialization: all of them are fixed
    /// parameters (`model`, `use_acceleration_input`).
    fn fixed(cx: &Context, kind: &str) -> Result<(), String> {
        if cx.before_initialization_end() {
            Ok(())
        } else {
            Err(format!(
                "the {kind} variables of this FMU are fixed parameters: they can be set only \
                 before fmi2ExitInitializationMode (the instance is in state {})",
                cx.mode.name()
            ))
        }
    }
}

impl fmi2_slave::Model for Mooring {
    type State = Saved;

    fn instantiate(args: &Instantiation) -> Result<Mooring, String> {
        let dir = resources::resource_dir(args.resource_location)?;
        let files = resources::read_resources(&dir)?;
        let factory = models::factory(&files)?;
        let want = resources::guid(&files.system, &files.coefficients);
        if args.guid != want {
            // An FMU packaged without coefficients has the GUID of empty ones: a missing
            // coefficients.json in an FMU that had one shows here.
            let missing = if files.coefficients.is_empty() {
                format!(
                    " (resources/coefficients.json is missing in {})",
                    dir.display()
                )
            } else {
                String::new()
            };
            return Err(format!(
                "GUID mismatch: the host passed {}, the resources in {} belong to {want}{missing}",
                args.guid,
                dir.display()
            ));
        }
        args.logger
            .event(&format!("instantiated from {}", dir.display()));
        Ok(Mooring::new(factory))
    }

    fn fingerprint(&self) -> u64 {
        self.factory.fingerprint()
    }

    fn reset(&mut self) {
        self.run = RunState::start(&*self.factory);
        self.built = None;
        self.tuned = false;
    }

    fn get_real(&mut self, cx: &Context, vrs: &[u32], out: &mut [f64]) -> Result<(), String> {
        let (n, lines) = (self.run.coefficients.len(), self.factory.line_names().len());
        let equivalent = self.surge_only_equivalent();
        let (mut have, mut statics) = (false, None::<Loads>);
        for (vr, o) in vrs.iter().zip(out.iter_mut()) {
            let var = RealVar::from_vr(*vr, n, lines)
                .ok_or_else(|| format!("unknown Real value reference {vr}"))?;
            *o = match var {
                RealVar::Input(k) => self.run.inputs[k],
                RealVar::AccelUsed(k) => {
                    let a = self.motion(cx.time).accel;
                    [a.ax, a.ay, a.r_dot][k]
                }
                RealVar::RangeRatio => self.factory.range_ratio(&self.motion(cx.time))?,
                RealVar::Coefficient(i) => self.run.coefficients[i],
                RealVar::Fz | RealVar::Tension(_) if equivalent => {
                    if statics.is_none() {
                        let mut l = Loads::with_lines(lines);
                        self.compute_static(cx.time, &mut l)?;
                        statics = Some(l);
                    }
                    let l = statics.as_ref().map_or(&self.loads, |l| l);
                    pick(var, l)?
                }
                _ => {
                    if !have {
                        self.compute_loads(cx.time)?;
                        have = true;
                    }
                    pick(var, &self.loads)?
                }
            };
        }
        Ok(())
    }

    /// Motion inputs and tunable coefficients; non-finite values are refused, and so is a
    /// nonzero sway or yaw input once the equivalent (surge-only) mode is fixed.
    fn set_real(&mut self, cx: &Context, vrs: &[u32], values: &[f64]) -> Result<(), String> {
        let (n, lines) = (self.run.coefficients.len(), self.factory.line_names().len());
        let surge_only = self.surge_only_equivalent() && !cx.before_initialization_end();
        // Validate everything first, so a refused call changes nothing.
        for (vr, v) in vrs.iter().zip(values) {
            match RealVar::from_vr(*vr, n, lines) {
                Some(var) if var.is_output() => {
                    return Err(format!(
                        "value reference {vr} is an output and cannot be set"
                    ))
                }
                None => return Err(format!("unknown Real value reference {vr}")),
                Some(_) if !v.is_finite() => {
                    return Err(format!("non-finite value {v} for value reference {vr}"))
                }
                Some(RealVar::Input(k)) if k >= 3 && surge_only && *v != 0.0 => {
                    let (_, name, unit) = MOTION_INPUTS[k];
                    return Err(format!(
                        "{name} = {v} {unit}: the equivalent model is surge-only (it was \
                         identified on surge motions); y, psi and their rates must stay 0 \
                         (use model = lumped_mass or quasi_static for sway and yaw)"
                    ));
                }
                Some(_) => {}
            }
        }
        for (vr, v) in vrs.iter().zip(values) {
            match RealVar::from_vr(*vr, n, lines) {
                Some(RealVar::Input(k)) => {
                    self.run.held = None;
                    self.run.inputs[k] = *v;
                }
                Some(RealVar::Coefficient(i)) => {
                    self.run.coefficients[i] = *v;
                    self.tuned = true;
                }
                _ => unreachable!("validated above"),
            }
        }
        Ok(())
    }

    /// The `model` enumeration.
    fn get_integer(&mut self, _: &Context, vrs: &[u32], out: &mut [i32]) -> Result<(), String> {
        for (vr, o) in vrs.iter().zip(out.iter_mut()) {
            if *vr != VR_MODEL {
                return Err(format!("unknown Integer value reference {vr}"));
            }
            *o = self.run.kind.to_int();
        }
        Ok(())
    }

    /// The `model` enumeration (fixed: before initialization ends).
    fn set_integer(&mut self, cx: &Context, vrs: &[u32], values: &[i32]) -> Result<(), String> {
        Self::fixed(cx, "Integer")?;
        let mut kind = self.run.kind;
        for (vr, v) in vrs.iter().zip(values) {
            if *vr != VR_MODEL {
                return Err(format!("unknown Integer value reference {vr}"));
            }
            kind = ModelKind::from_int(*v).ok_or_else(|| {
                format!(
                    "`model` must be 1 (equivalent), 2 (lumped_mass) or 3 (quasi_static), got {v}"
                )
            })?;
        }
        self.run.kind = kind;
        Ok(())
    }

    /// `use_acceleration_input`.
    fn get_boolean(&mut self, _: &Context, vrs: &[u32], out: &mut [bool]) -> Result<(), String> {
        for (vr, o) in vrs.iter().zip(out.iter_mut()) {
            if *vr != VR_USE_ACCELERATION {
                return Err(format!("unknown Boolean value reference {vr}"));
            }
            *o = self.run.use_acceleration_input;
        }
        Ok(())
    }

    /// `use_acceleration_input` (fixed: before initialization ends).
    fn set_boolean(&mut self, cx: &Context, vrs: &[u32], values: &[bool]) -> Result<(), String> {
        Self::fixed(cx, "Boolean")?;
        if let Some(vr) = vrs.iter().find(|vr| **vr != VR_USE_ACCELERATION) {
            return Err(format!("unknown Boolean value reference {vr}"));
        }
        if let Some(v) = values.last() {
            self.run.use_acceleration_input = *v;
        }
        Ok(())
    }

    /// `fmi2GetDirectionalDerivative`: the model's Jacobian at the kinematics the outputs
    /// are computed from, through [`derivatives`] (the value references, the `a_used` chain).
    fn directional_derivative(
        &mut self,
        cx: &Context,
        unknowns: &[u32],
        knowns: &[u32],
        dv_known: &[f64],
        dv_unknown: &mut [f64],
    ) -> Result<(), String> {
        derivatives::check(unknowns, knowns, self.factory.line_names().len())?;
        self.sync_coefficients()?;
        let now = self.motion(cx.time);
        let mut jacobian = match &self.built {
            Some(b) => b.model.jacobian(&now),
            None => {
                // Initialization mode: as `force`, a temporary model at the current inputs.
                let mut b = self.build(self.run.kind, &self.run.coefficients)?;
                b.model
                    .initialize(&now)
                    .and_then(|()| b.model.jacobian(&now))
            }
        }
        .map_err(|e| e.to_string())?;
        if self.surge_only_equivalent() {
            // `Fz` and `T_<line>` are the quasi-static values there (module docs): their rows
            // are the quasi-static model's.
            let statics = self.statics_model()?;
            let mut full = statics.jacobian(&now).map_err(|e| e.to_string())?;
            for o in [Output::Fx, Output::Fy, Output::Mz] {
                for q in Input::ALL {
                    full.set(o, q, jacobian.get(o, q));
                }
            }
            jacobian = full;
        }
        let a_used_partials = if self.run.use_acceleration_input {
            [[0.0, 1.0]; 3]
        } else {
            let r = &now.rate;
            self.run
                .estimator
                .d_estimate_dv(cx.time, [r.vx, r.vy, r.r])
                .map(|d| [d, 0.0])
        };
        let point = Point {
            jacobian: &jacobian,
            now,
            a_used_partials,
            range_gradient: self.factory.range_gradient(&now)?,
        };
        derivatives::directional_derivative(&point, unknowns, knowns, dv_known, dv_unknown)
    }

    /// Build the model and put it in static equilibrium at the current inputs.
    fn exit_initialization_mode(&mut self, cx: &Context) -> Result<(), String> {
        let mut built = self.build(self.run.kind, &self.run.coefficients)?;
        let start = self.motion(cx.time);
        built.model.initialize(&start).map_err(|e| e.to_string())?;
        self.built = Some(built);
        let p = start.pose;
        cx.logger.event(&format!(
            "initialized the {} model at t = {} s, x = {} m, y = {} m, psi = {} rad",
            self.run.kind.name(),
            cx.time,
            p.x,
            p.y,
            p.psi
        ));
        Ok(())
    }

    /// Advance the model by `h` from the current inputs.
    fn do_step(&mut self, cx: &Context, t: f64, h: f64) -> Result<(), String> {
        self.sync_coefficients()?;
        let start = self.motion(cx.time);
        // The vessel is held at the end of the step until the next input: refuse a step
        // that takes it to non-finite kinematics (it could be saved in an FMU state, but
        // never read back, and no force exists there).
        let end = start.extrapolate(h);
        if !end.is_finite() {
            let s = surge_of(&start);
            return Err(format!(
                "a step of {h:e} s from x = {} m, v = {} m/s, a = {} m/s2 (y = {} m, \
                 psi = {} rad) takes the vessel to non-finite kinematics",
                s.x, s.v, s.a, start.pose.y, start.pose.psi
            ));
        }
        if let Some(v) = self.factory.validity() {
            v.check_reach(&end, &|| format!("the end of the step of {h:e} s"))?;
        }
        if self.surge_only_equivalent() {
            self.check_range(&end, &|| format!("the end of the step of {h:e} s"))?;
        }
        let Some(built) = self.built.as_mut() else {
            return Err("no model (internal error)".into());
        };
        built.model.advance(&start, h).map_err(|e| e.to_string())?;
        self.watch_range(cx, &start)?;
        let r = start.rate;
        self.run.estimator.record(t, [r.vx, r.vy, r.r]);
        self.run.held = Some(array_of(&end));
        Ok(())
    }

    fn save(&self) -> Saved {
        Saved {
            run: self.run.clone(),
            model: self.built.as_ref().map(|b| b.model.save_state()),
        }
    }

    fn restore(&mut self, _: &Context, s: &Saved) -> Result<(), String> {
        let (n, m) = (s.run.coefficients.len(), self.run.coefficients.len());
        if n != m {
            return Err(format!("the state has {n} coefficients, this FMU has {m}"));
        }
        let built = match &s.model {
            None => None,
            Some(values) => {
                // Reuse the current model when it is of the same kind and coefficients.
                let reusable = self
                    .built
                    .take()
                    .filter(|b| b.kind == s.run.kind && b.coefficients == s.run.coefficients);
                let mut b = match reusable {
                    Some(b) => b,
                    None => self.build(s.run.kind, &s.run.coefficients)?,
                };
                b.model.restore_state(values).map_err(|e| e.to_string())?;
                Some(b)
            }
        };
        self.built = built;
        self.run = s.run.clone();
        self.tuned = false;
        Ok(())
    }
}

#[cfg(test)]
#[path = "instance_tests.rs"]
pub(crate) mod tests;
