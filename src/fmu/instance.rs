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
//! [`ForceModel`]: crate::model::ForceModel
//! [`ForceModel::save_state`]: crate::model::ForceModel::save_state

use super::derivatives::{self, Point};
use super::estimator::AccelerationEstimator;
use super::models;
use super::resources::{self, ModelFactory};
use super::variables::{ModelKind, RealVar, RANGE_WARNING_RATIO, VR_MODEL, VR_USE_ACCELERATION};
use crate::model::jacobian::Linearized;
use crate::model::Surge;
use crate::physics::kinematics::VesselMotion;
use fmi2_slave::{Context, Instantiation};
use serde::{Deserialize, Serialize};

/// Everything of an instance that changes while it runs, except the force model's own state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunState {
    /// The `model` parameter.
    pub kind: ModelKind,
    /// The `use_acceleration_input` parameter.
    pub use_acceleration_input: bool,
    /// Inputs `x` [m], `v` [m/s], `a` [m/s2].
    pub inputs: [f64; 3],
    /// The equivalent model's coefficients (tunable parameters).
    pub coefficients: Vec<f64>,
    /// The velocity sample of the last communication point, for `a` from `v`.
    pub estimator: AccelerationEstimator,
    /// The fairlead (x, v, a) at the end of the last step, until the master sets an input.
    pub held: Option<[f64; 3]>,
    /// True from the range warning of an excursion (`range_ratio` above
    /// [`RANGE_WARNING_RATIO`] at the start of a step) until the ratio is back at or below 1.
    pub range_warned: bool,
}

impl RunState {
    /// The start values.
    fn start(factory: &dyn ModelFactory) -> RunState {
        RunState {
            kind: ModelKind::Equivalent,
            use_acceleration_input: true,
            inputs: [0.0; 3],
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
}

impl Mooring {
    /// A model at its start values.
    pub fn new(factory: Box<dyn ModelFactory>) -> Mooring {
        let run = RunState::start(&*factory);
        Mooring {
            factory,
            run,
            built: None,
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

    /// The surge kinematics the model is driven with at time `t`.
    ///
    /// After `fmi2DoStep` and until the master sets an input, this is the fairlead where the
    /// step left it: the step's start kinematics extrapolated through the step (constant
    /// acceleration), which is the path the model followed. Reading `Fx` there (as fmpy's
    /// `simulate_fmu` does before it sets the next inputs) gives the force at the end of the
    /// step, not the force of stale inputs against the advanced line state.
    fn surge(&self, t: f64) -> Surge {
        if let Some([x, v, a]) = self.run.held {
            return Surge { x, v, a };
        }
        let [x, v, a] = self.run.inputs;
        let a = if self.run.use_acceleration_input {
            a
        } else {
            self.run.estimator.estimate(t, v)
        };
        Surge { x, v, a }
    }

    /// The `range_ratio` output for the kinematics `s`: the largest `|u| / bound_u` over
    /// `u = x, v, a` (bounds from [`ModelFactory::identified_bounds`]; a zero bound is
    /// skipped), 0 when the bounds are unknown; finite (an overflow reads `f64::MAX`).
    fn range_ratio(&self, s: Surge) -> f64 {
        let Some(bounds) = self.factory.identified_bounds() else {
            return 0.0;
        };
        [s.x, s.v, s.a]
            .iter()
            .zip(bounds)
            .filter(|(_, b)| b > &0.0)
            .fold(0.0f64, |r, (u, b)| r.max(u.abs() / b))
            .min(f64::MAX)
    }

    /// The range watch at the start of a step from `s` (equivalent mode only: the other
    /// models are valid at any offset): one warning per excursion above
    /// [`RANGE_WARNING_RATIO`], re-armed when the ratio is back at or below 1.
    fn watch_range(&mut self, cx: &Context, s: Surge) {
        if self.run.kind != ModelKind::Equivalent {
            return;
        }
        let ratio = self.range_ratio(s);
        if self.run.range_warned {
            if ratio <= 1.0 {
                self.run.range_warned = false;
            }
        } else if ratio > RANGE_WARNING_RATIO {
            self.run.range_warned = true;
            let bounds = self.factory.identified_bounds().unwrap_or_default();
            cx.logger.warning(&format!(
                "t = {} s: the inputs x = {} m, v = {} m/s, a = {} m/s2 are outside the range \
                 the equivalent model was identified on (|x| <= {}, |v| <= {}, |a| <= {}) by a \
                 factor {ratio:.3} (range_ratio); its force is extrapolated (warned once until \
                 the inputs are back inside)",
                cx.time, s.x, s.v, s.a, bounds[0], bounds[1], bounds[2]
            ));
        }
    }

    /// `Fx = -R` at time `t`, refusing to return a non-finite number.
    fn force(&mut self, t: f64) -> Result<f64, String> {
        self.sync_coefficients()?;
        let now = self.surge(t);
        let r = match &self.built {
            Some(b) => b.model.reaction(now),
            None => {
                // Initialization mode: the model is built at fmi2ExitInitializationMode.
                // Build a temporary one to report the initial value.
                let mut b = self.build(self.run.kind, &self.run.coefficients)?;
                b.model.initialize(now).and_then(|()| b.model.reaction(now))
            }
        };
        match r {
            Ok(r) if r.0.is_finite() => Ok(r.on_vessel()),
            Ok(r) => Err(format!(
                "the {} model gave a non-finite force ({}) at t = {t} s",
                self.run.kind.name(),
                r.0
            )),
            Err(e) => Err(e.to_string()),
        }
    }

    /// Rebuild the equivalent model when its coefficients were tuned since it was built.
    fn sync_coefficients(&mut self) -> Result<(), String> {
        let Some(b) = &self.built else { return Ok(()) };
        if b.kind != ModelKind::Equivalent || b.coefficients == self.run.coefficients {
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
            return Err(format!(
                "GUID mismatch: the host passed {}, the resources in {} belong to {want}",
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
    }

    fn get_real(&mut self, cx: &Context, vrs: &[u32], out: &mut [f64]) -> Result<(), String> {
        let n = self.run.coefficients.len();
        let mut force: Option<f64> = None;
        for (vr, o) in vrs.iter().zip(out.iter_mut()) {
            *o = match RealVar::from_vr(*vr, n) {
                Some(RealVar::X) => self.run.inputs[0],
                Some(RealVar::V) => self.run.inputs[1],
                Some(RealVar::A) => self.run.inputs[2],
                Some(RealVar::AUsed) => self.surge(cx.time).a,
                Some(RealVar::RangeRatio) => self.range_ratio(self.surge(cx.time)),
                Some(RealVar::Coefficient(i)) => self.run.coefficients[i],
                Some(RealVar::Fx) => match force {
                    Some(f) => f,
                    None => *force.insert(self.force(cx.time)?),
                },
                None => return Err(format!("unknown Real value reference {vr}")),
            };
        }
        Ok(())
    }

    /// Inputs and tunable coefficients; non-finite values are refused.
    fn set_real(&mut self, _: &Context, vrs: &[u32], values: &[f64]) -> Result<(), String> {
        let n = self.run.coefficients.len();
        // Validate everything first, so a refused call changes nothing.
        for (vr, v) in vrs.iter().zip(values) {
            match RealVar::from_vr(*vr, n) {
                Some(RealVar::Fx | RealVar::AUsed | RealVar::RangeRatio) => {
                    return Err(format!(
                        "value reference {vr} is an output and cannot be set"
                    ))
                }
                None => return Err(format!("unknown Real value reference {vr}")),
                Some(_) if !v.is_finite() => {
                    return Err(format!("non-finite value {v} for value reference {vr}"))
                }
                Some(_) => {}
            }
        }
        for (vr, v) in vrs.iter().zip(values) {
            let var = RealVar::from_vr(*vr, n);
            if matches!(var, Some(RealVar::X | RealVar::V | RealVar::A)) {
                self.run.held = None;
            }
            match var {
                Some(RealVar::X) => self.run.inputs[0] = *v,
                Some(RealVar::V) => self.run.inputs[1] = *v,
                Some(RealVar::A) => self.run.inputs[2] = *v,
                Some(RealVar::Coefficient(i)) => self.run.coefficients[i] = *v,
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
        derivatives::check(unknowns, knowns)?;
        self.sync_coefficients()?;
        let now = self.surge(cx.time);
        let motion = VesselMotion::surge(now.x, now.v, now.a);
        let jacobian = match &self.built {
            Some(b) => b.model.jacobian(&motion),
            None => {
                // Initialization mode: as `force`, a temporary model at the current inputs.
                let mut b = self.build(self.run.kind, &self.run.coefficients)?;
                b.model
                    .initialize(now)
                    .and_then(|()| b.model.jacobian(&motion))
            }
        }
        .map_err(|e| e.to_string())?;
        let a_used_partials = if self.run.use_acceleration_input {
            [0.0, 1.0]
        } else {
            [self.run.estimator.d_estimate_dv(cx.time, now.v), 0.0]
        };
        let point = Point {
            jacobian: &jacobian,
            now,
            a_used_partials,
            bounds: self.factory.identified_bounds(),
        };
        derivatives::directional_derivative(&point, unknowns, knowns, dv_known, dv_unknown)
    }

    /// Build the model and put it in static equilibrium at the current inputs.
    fn exit_initialization_mode(&mut self, cx: &Context) -> Result<(), String> {
        let mut built = self.build(self.run.kind, &self.run.coefficients)?;
        let start = self.surge(cx.time);
        built.model.initialize(start).map_err(|e| e.to_string())?;
        self.built = Some(built);
        cx.logger.event(&format!(
            "initialized the {} model at t = {} s, x = {} m",
            self.run.kind.name(),
            cx.time,
            start.x
        ));
        Ok(())
    }

    /// Advance the model by `h` from the current inputs.
    fn do_step(&mut self, cx: &Context, t: f64, h: f64) -> Result<(), String> {
        self.sync_coefficients()?;
        let start = self.surge(cx.time);
        // The fairlead is held at the end of the step until the next input: refuse a step
        // that takes it to non-finite kinematics (it could be saved in an FMU state, but
        // never read back, and no force exists there).
        let end = start.extrapolate(h);
        if !end.is_finite() {
            return Err(format!(
                "a step of {h:e} s from x = {} m, v = {} m/s, a = {} m/s2 takes the \
                 fairlead to non-finite kinematics",
                start.x, start.v, start.a
            ));
        }
        let Some(built) = self.built.as_mut() else {
            return Err("no model (internal error)".into());
        };
        built.model.advance(start, h).map_err(|e| e.to_string())?;
        self.watch_range(cx, start);
        self.run.estimator.record(t, start.v);
        self.run.held = Some([end.x, end.v, end.a]);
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
        Ok(())
    }
}

#[cfg(test)]
#[path = "instance_tests.rs"]
pub(crate) mod tests;
