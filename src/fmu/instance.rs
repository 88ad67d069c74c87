//! One FMU instance: the FMI 2.0 co-simulation state machine around a [`ForceModel`].
//!
//! Safe Rust only; the C ABI in [`super::exports`] converts pointers and calls these methods.
//! Every method that fails logs the reason and returns [`Status::Error`]; the instance then
//! moves to the `error` state (FMI 2.0, 4.2.4), from which only getters, `fmi2SetFMUstate`,
//! `fmi2Reset`, `fmi2SetDebugLogging` and `fmi2FreeInstance` are accepted.

use super::logger::Logger;
use super::resources::ModelFactory;
use super::state::{Mode, Snapshot};
use super::variables::{ModelKind, RealVar, VR_MODEL, VR_USE_ACCELERATION};
use crate::fmu::estimator::AccelerationEstimator;
use crate::io::number::Num;
use crate::model::{ForceModel, ModelError, Surge};

/// The result of a call, mapped to `fmi2Status` at the C ABI.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    Ok,
    Warning,
    Discard,
    Error,
    Fatal,
}

/// Sets of states in which a call is allowed.
mod allowed {
    use super::Mode::{self, *};
    pub const SETUP: &[Mode] = &[Instantiated];
    pub const ENTER_INIT: &[Mode] = &[Instantiated];
    pub const EXIT_INIT: &[Mode] = &[InitializationMode];
    pub const TERMINATE: &[Mode] = &[StepComplete, StepFailed];
    pub const DO_STEP: &[Mode] = &[StepComplete];
    pub const GET: &[Mode] = &[
        InitializationMode,
        StepComplete,
        StepFailed,
        Terminated,
        Error,
    ];
    pub const SET_INPUT: &[Mode] = &[Instantiated, InitializationMode, StepComplete];
    pub const SET_FIXED: &[Mode] = &[Instantiated, InitializationMode];
    pub const STATE: &[Mode] = &[
        Instantiated,
        InitializationMode,
        StepComplete,
        StepFailed,
        Terminated,
        Error,
    ];
    pub const STATUS: &[Mode] = &[StepComplete, StepFailed];
}

/// One instance.
pub struct Instance {
    pub(crate) logger: Logger,
    factory: Box<dyn ModelFactory>,
    mode: Mode,
    kind: ModelKind,
    use_acceleration_input: bool,
    time: f64,
    start_time: f64,
    stop_time: Option<f64>,
    inputs: [f64; 3],
    estimator: AccelerationEstimator,
    coefficients: Vec<f64>,
    /// The model and the coefficients it was built with (from `fmi2ExitInitializationMode`).
    model: Option<Built>,
    /// Status of the last `fmi2DoStep` (for `fmi2GetStatus`).
    last_step: Status,
    /// The fairlead at the end of the last step, until the master sets an input.
    held: Option<Surge>,
}

struct Built {
    kind: ModelKind,
    coefficients: Vec<f64>,
    model: Box<dyn ForceModel>,
}

/// Relative tolerance on `currentCommunicationPoint` against the instance's time.
const TIME_TOLERANCE: f64 = 1e-9;

impl Instance {
    /// A new instance in the `instantiated` state, parameters at their start values.
    pub fn new(factory: Box<dyn ModelFactory>, logger: Logger) -> Instance {
        let coefficients = factory.coefficient_starts().to_vec();
        Instance {
            logger,
            factory,
            mode: Mode::Instantiated,
            kind: ModelKind::Equivalent,
            use_acceleration_input: true,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            inputs: [0.0; 3],
            estimator: AccelerationEstimator::new(),
            coefficients,
            model: None,
            last_step: Status::Ok,
            held: None,
        }
    }

    /// The current state-machine state.
    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// The instance's simulation time [s].
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Log an error, move to `error` and return [`Status::Error`].
    pub fn fail(&mut self, message: &str) -> Status {
        self.logger.error(false, message);
        if self.mode != Mode::Fatal {
            self.mode = Mode::Error;
        }
        Status::Error
    }

    /// Log a fatal error (a caught panic), move to `fatal` and return [`Status::Fatal`].
    pub fn fatal(&mut self, message: &str) -> Status {
        self.logger.error(true, message);
        self.mode = Mode::Fatal;
        Status::Fatal
    }

    /// Check that `function` may be called in the current state.
    fn check(&mut self, function: &str, allowed: &[Mode]) -> Result<(), Status> {
        if self.mode == Mode::Fatal {
            self.logger.error(
                true,
                &format!("{function}: the instance is in the fatal state; only fmi2FreeInstance is allowed"),
            );
            return Err(Status::Fatal);
        }
        if allowed.contains(&self.mode) {
            Ok(())
        } else {
            let names: Vec<&str> = allowed.iter().map(|m| m.name()).collect();
            Err(self.fail(&format!(
                "{function} is not allowed in state {} (allowed in: {})",
                self.mode.name(),
                names.join(", ")
            )))
        }
    }

    /// The surge kinematics the model is driven with now.
    ///
    /// After `fmi2DoStep` and until the master sets an input, this is the fairlead where the
    /// step left it: the step's start kinematics extrapolated through the step (constant
    /// acceleration), which is the path the model followed. Reading `Fx` there (as fmpy's
    /// `simulate_fmu` does before it sets the next inputs) gives the force at the end of the
    /// step, not the force of stale inputs against the advanced line state.
    fn surge(&self) -> Surge {
        if let Some(h) = self.held {
            return h;
        }
        let [x, v, a] = self.inputs;
        let a = if self.use_acceleration_input {
            a
        } else {
            self.estimator.estimate(self.time, v)
        };
        Surge { x, v, a }
    }

    fn model_error(&mut self, function: &str, e: &ModelError) -> Status {
        self.fail(&format!("{function}: {e}"))
    }

    /// `fmi2SetupExperiment`.
    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Status {
        if let Err(s) = self.check("fmi2SetupExperiment", allowed::SETUP) {
            return s;
        }
        if !start.is_finite() || stop.is_some_and(|s| !s.is_finite() || s < start) {
            return self.fail(&format!(
                "fmi2SetupExperiment: invalid times start = {start}, stop = {stop:?}"
            ));
        }
        self.start_time = start;
        self.time = start;
        self.stop_time = stop;
        Status::Ok
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization_mode(&mut self) -> Status {
        if let Err(s) = self.check("fmi2EnterInitializationMode", allowed::ENTER_INIT) {
            return s;
        }
        self.mode = Mode::InitializationMode;
        self.logger.event("entered initialization mode");
        Status::Ok
    }

    /// `fmi2ExitInitializationMode`: build the model and put it in static equilibrium at the
    /// current inputs.
    pub fn exit_initialization_mode(&mut self) -> Status {
        if let Err(s) = self.check("fmi2ExitInitializationMode", allowed::EXIT_INIT) {
            return s;
        }
        let mut model = match self.factory.build(self.kind, &self.coefficients) {
            Ok(m) => m,
            Err(e) => {
                return self.fail(&format!(
                    "fmi2ExitInitializationMode: cannot build the {} model: {e}",
                    self.kind.name()
                ))
            }
        };
        let start = self.surge();
        if let Err(e) = model.initialize(start) {
            return self.model_error("fmi2ExitInitializationMode", &e);
        }
        self.model = Some(Built {
            kind: self.kind,
            coefficients: self.coefficients.clone(),
            model,
        });
        self.mode = Mode::StepComplete;
        self.logger.event(&format!(
            "initialized the {} model at t = {} s, x = {} m",
            self.kind.name(),
            self.time,
            start.x
        ));
        Status::Ok
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> Status {
        if let Err(s) = self.check("fmi2Terminate", allowed::TERMINATE) {
            return s;
        }
        self.mode = Mode::Terminated;
        self.logger.event("terminated");
        Status::Ok
    }

    /// `fmi2Reset`: back to the state after `fmi2Instantiate`, parameters at their start values.
    pub fn reset(&mut self) -> Status {
        if self.mode == Mode::Fatal {
            return self.check("fmi2Reset", &[]).unwrap_err();
        }
        let logger = std::mem::replace(&mut self.logger, Logger::silent());
        let starts = self.factory.coefficient_starts().to_vec();
        self.mode = Mode::Instantiated;
        self.kind = ModelKind::Equivalent;
        self.use_acceleration_input = true;
        self.time = 0.0;
        self.start_time = 0.0;
        self.stop_time = None;
        self.inputs = [0.0; 3];
        self.estimator = AccelerationEstimator::new();
        self.coefficients = starts;
        self.model = None;
        self.last_step = Status::Ok;
        self.held = None;
        self.logger = logger;
        self.logger.event("reset");
        Status::Ok
    }

    /// `fmi2GetReal`.
    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Status {
        if let Err(s) = self.check("fmi2GetReal", allowed::GET) {
            return s;
        }
        let n = self.coefficients.len();
        let mut force: Option<f64> = None;
        for (vr, o) in vrs.iter().zip(out.iter_mut()) {
            let value = match RealVar::from_vr(*vr, n) {
                Some(RealVar::X) => self.inputs[0],
                Some(RealVar::V) => self.inputs[1],
                Some(RealVar::A) => self.inputs[2],
                Some(RealVar::AUsed) => self.surge().a,
                Some(RealVar::Coefficient(i)) => self.coefficients[i],
                Some(RealVar::Fx) => match force {
                    Some(f) => f,
                    None => match self.force() {
                        Ok(f) => {
                            force = Some(f);
                            f
                        }
                        Err(s) => return s,
                    },
                },
                None => {
                    return self.fail(&format!("fmi2GetReal: unknown Real value reference {vr}"))
                }
            };
            *o = value;
        }
        Status::Ok
    }

    /// `Fx = -R` for the current inputs, refusing to return a non-finite number.
    fn force(&mut self) -> Result<f64, Status> {
        self.sync_coefficients()?;
        let now = self.surge();
        let Some(built) = &self.model else {
            // Initialization mode: the model is built at fmi2ExitInitializationMode.
            // Build a temporary one to report the initial value.
            let mut m = match self.factory.build(self.kind, &self.coefficients) {
                Ok(m) => m,
                Err(e) => {
                    return Err(self.fail(&format!("fmi2GetReal: cannot build the model: {e}")))
                }
            };
            let r = m.initialize(now).and_then(|()| m.reaction(now));
            return match r {
                Ok(r) if r.0.is_finite() => Ok(r.on_vessel()),
                Ok(r) => Err(self.fail(&format!(
                    "fmi2GetReal: the model gave a non-finite force {}",
                    r.0
                ))),
                Err(e) => Err(self.model_error("fmi2GetReal", &e)),
            };
        };
        match built.model.reaction(now) {
            Ok(r) if r.0.is_finite() => Ok(r.on_vessel()),
            Ok(r) => Err(self.fail(&format!(
                "fmi2GetReal: the {} model gave a non-finite force ({}) at t = {} s",
                self.kind.name(),
                r.0,
                self.time
            ))),
            Err(e) => Err(self.model_error("fmi2GetReal", &e)),
        }
    }

    /// `fmi2SetReal`: inputs and tunable coefficients; non-finite values are refused.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        if let Err(s) = self.check("fmi2SetReal", allowed::SET_INPUT) {
            return s;
        }
        let n = self.coefficients.len();
        // Validate everything first, so a refused call changes nothing.
        for (vr, v) in vrs.iter().zip(values) {
            match RealVar::from_vr(*vr, n) {
                Some(RealVar::Fx | RealVar::AUsed) => {
                    return self.fail(&format!(
                        "fmi2SetReal: value reference {vr} is an output and cannot be set"
                    ))
                }
                None => {
                    return self.fail(&format!("fmi2SetReal: unknown Real value reference {vr}"))
                }
                Some(_) if !v.is_finite() => {
                    return self.fail(&format!(
                        "fmi2SetReal: non-finite value {v} for value reference {vr}"
                    ))
                }
                Some(_) => {}
            }
        }
        for (vr, v) in vrs.iter().zip(values) {
            if matches!(
                RealVar::from_vr(*vr, n),
                Some(RealVar::X | RealVar::V | RealVar::A)
            ) {
                self.held = None;
            }
            match RealVar::from_vr(*vr, n) {
                Some(RealVar::X) => self.inputs[0] = *v,
                Some(RealVar::V) => self.inputs[1] = *v,
                Some(RealVar::A) => self.inputs[2] = *v,
                Some(RealVar::Coefficient(i)) => self.coefficients[i] = *v,
                _ => unreachable!("validated above"),
            }
        }
        Status::Ok
    }

    /// Rebuild the equivalent model when its coefficients were tuned since it was built.
    fn sync_coefficients(&mut self) -> Result<(), Status> {
        let stale = match &self.model {
            Some(b) => b.kind == ModelKind::Equivalent && b.coefficients != self.coefficients,
            None => false,
        };
        if stale {
            // The equivalent model is memoryless; its (empty) state is carried over anyway
            // so that the rebuild is exact for any model.
            let old = self
                .model
                .as_ref()
                .map(|b| b.model.save_state())
                .unwrap_or_default();
            let m = self
                .factory
                .build(ModelKind::Equivalent, &self.coefficients)
                .and_then(|mut m| {
                    m.restore_state(&old).map_err(|e| e.to_string())?;
                    Ok(m)
                });
            match m {
                Ok(m) => {
                    self.model = Some(Built {
                        kind: ModelKind::Equivalent,
                        coefficients: self.coefficients.clone(),
                        model: m,
                    });
                }
                Err(e) => {
                    return Err(self.fail(&format!("cannot rebuild the equivalent model: {e}")))
                }
            }
        }
        Ok(())
    }

    /// `fmi2GetInteger`: the `model` enumeration.
    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Status {
        if let Err(s) = self.check("fmi2GetInteger", allowed::GET) {
            return s;
        }
        for (vr, o) in vrs.iter().zip(out.iter_mut()) {
            if *vr != VR_MODEL {
                return self.fail(&format!(
                    "fmi2GetInteger: unknown Integer value reference {vr}"
                ));
            }
            *o = self.kind.to_int();
        }
        Status::Ok
    }

    /// `fmi2SetInteger`: the `model` enumeration (fixed: before initialization ends).
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Status {
        if let Err(s) = self.check("fmi2SetInteger", allowed::SET_FIXED) {
            return s;
        }
        let mut kind = self.kind;
        for (vr, v) in vrs.iter().zip(values) {
            if *vr != VR_MODEL {
                return self.fail(&format!(
                    "fmi2SetInteger: unknown Integer value reference {vr}"
                ));
            }
            match ModelKind::from_int(*v) {
                Some(k) => kind = k,
                None => {
                    return self.fail(&format!(
                        "fmi2SetInteger: `model` must be 1 (equivalent) or 2 (lumped_mass), got {v}"
                    ))
                }
            }
        }
        self.kind = kind;
        Status::Ok
    }

    /// `fmi2GetBoolean`: `use_acceleration_input`.
    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Status {
        if let Err(s) = self.check("fmi2GetBoolean", allowed::GET) {
            return s;
        }
        for (vr, o) in vrs.iter().zip(out.iter_mut()) {
            if *vr != VR_USE_ACCELERATION {
                return self.fail(&format!(
                    "fmi2GetBoolean: unknown Boolean value reference {vr}"
                ));
            }
            *o = self.use_acceleration_input;
        }
        Status::Ok
    }

    /// `fmi2SetBoolean`: `use_acceleration_input` (fixed: before initialization ends).
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Status {
        if let Err(s) = self.check("fmi2SetBoolean", allowed::SET_FIXED) {
            return s;
        }
        if let Some(vr) = vrs.iter().find(|vr| **vr != VR_USE_ACCELERATION) {
            return self.fail(&format!(
                "fmi2SetBoolean: unknown Boolean value reference {vr}"
            ));
        }
        if let Some(v) = values.last() {
            self.use_acceleration_input = *v;
        }
        Status::Ok
    }

    /// `fmi2GetString` / `fmi2SetString`: the FMU has no String variables.
    pub fn string_access(&mut self, function: &str, vrs: &[u32]) -> Status {
        let allowed = if function == "fmi2GetString" {
            allowed::GET
        } else {
            allowed::SET_INPUT
        };
        if let Err(s) = self.check(function, allowed) {
            return s;
        }
        match vrs.first() {
            Some(vr) => self.fail(&format!("{function}: unknown String value reference {vr}")),
            None => Status::Ok,
        }
    }

    /// `fmi2DoStep(t, h)`: advance the model by `h` from the current inputs.
    pub fn do_step(&mut self, t: f64, h: f64) -> Status {
        if let Err(s) = self.check("fmi2DoStep", allowed::DO_STEP) {
            return s;
        }
        if !h.is_finite() || h <= 0.0 {
            return self.fail(&format!(
                "fmi2DoStep: the communication step size must be positive and finite, got {}",
                Num(h)
            ));
        }
        if !t.is_finite() || (t - self.time).abs() > TIME_TOLERANCE * t.abs().max(1.0) {
            return self.fail(&format!(
                "fmi2DoStep: currentCommunicationPoint {t} s differs from the instance's time {} s",
                self.time
            ));
        }
        if let Err(s) = self.sync_coefficients() {
            return s;
        }
        let start = self.surge();
        // The fairlead is held at the end of the step until the next input: refuse a step
        // that takes it to non-finite kinematics (it could be saved in an FMU state, but
        // never read back, and no force exists there).
        let end = start.extrapolate(h);
        if !end.is_finite() {
            return self.fail(&format!(
                "fmi2DoStep: a step of {h:e} s from x = {} m, v = {} m/s, a = {} m/s2 takes the \
                 fairlead to non-finite kinematics",
                start.x, start.v, start.a
            ));
        }
        let Some(built) = self.model.as_mut() else {
            return self.fail("fmi2DoStep: no model (internal error)");
        };
        match built.model.advance(start, h) {
            Ok(()) => {}
            Err(e) => {
                self.last_step = Status::Error;
                return self.model_error("fmi2DoStep", &e);
            }
        }
        self.estimator.record(t, start.v);
        self.held = Some(end);
        self.time = t + h;
        self.last_step = Status::Ok;
        Status::Ok
    }

    /// The snapshot of everything (`fmi2GetFMUstate`).
    pub fn snapshot(&mut self) -> Result<Snapshot, Status> {
        self.check("fmi2GetFMUstate", allowed::STATE)?;
        Ok(Snapshot {
            fingerprint: self.factory.fingerprint(),
            kind: self.kind,
            mode: self.mode,
            use_acceleration_input: self.use_acceleration_input,
            time: self.time,
            start_time: self.start_time,
            stop_time: self.stop_time,
            inputs: self.inputs,
            estimator: self.estimator,
            coefficients: self.coefficients.clone(),
            model_state: self.model.as_ref().map(|b| b.model.save_state()),
            held: self.held,
        })
    }

    /// Restore a snapshot (`fmi2SetFMUstate`).
    pub fn restore(&mut self, s: &Snapshot) -> Status {
        if let Err(st) = self.check("fmi2SetFMUstate", allowed::STATE) {
            return st;
        }
        if s.fingerprint != self.factory.fingerprint() {
            return self.fail("fmi2SetFMUstate: the state belongs to another FMU configuration");
        }
        if s.coefficients.len() != self.coefficients.len() {
            return self.fail("fmi2SetFMUstate: the state has another number of coefficients");
        }
        let model = match &s.model_state {
            None => None,
            Some(values) => {
                // Reuse the current model when it is of the same kind and coefficients.
                let reusable = self
                    .model
                    .take()
                    .filter(|b| b.kind == s.kind && b.coefficients == s.coefficients);
                let mut built = match reusable {
                    Some(b) => b,
                    None => match self.factory.build(s.kind, &s.coefficients) {
                        Ok(m) => Built {
                            kind: s.kind,
                            coefficients: s.coefficients.clone(),
                            model: m,
                        },
                        Err(e) => {
                            return self.fail(&format!(
                                "fmi2SetFMUstate: cannot build the {} model: {e}",
                                s.kind.name()
                            ))
                        }
                    },
                };
                if let Err(e) = built.model.restore_state(values) {
                    return self.model_error("fmi2SetFMUstate", &e);
                }
                Some(built)
            }
        };
        self.model = model;
        self.kind = s.kind;
        self.mode = s.mode;
        self.use_acceleration_input = s.use_acceleration_input;
        self.time = s.time;
        self.start_time = s.start_time;
        self.stop_time = s.stop_time;
        self.inputs = s.inputs;
        self.estimator = s.estimator;
        self.coefficients = s.coefficients.clone();
        self.held = s.held;
        self.last_step = Status::Ok;
        Status::Ok
    }

    /// Check that the state functions may be called now (for the free/serialize calls).
    pub fn check_state_call(&mut self, function: &str) -> Result<(), Status> {
        self.check(function, allowed::STATE)
    }

    /// Check for the status getters (`fmi2GetStatus` and friends).
    pub fn check_status_call(&mut self, function: &str) -> Result<(), Status> {
        self.check(function, allowed::STATUS)
    }

    /// Any state but `fatal` (for `fmi2SetDebugLogging`).
    pub fn check_not_fatal(&mut self, function: &str) -> Result<(), Status> {
        self.check(
            function,
            &[
                Mode::Instantiated,
                Mode::InitializationMode,
                Mode::StepComplete,
                Mode::StepFailed,
                Mode::Terminated,
                Mode::Error,
            ],
        )
    }

    /// The fingerprint and coefficient count for reading serialized states.
    pub fn state_format(&self) -> (u64, usize) {
        (self.factory.fingerprint(), self.coefficients.len())
    }

    /// Status of the last `fmi2DoStep`.
    pub fn last_step_status(&self) -> Status {
        self.last_step
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::fmu::variables::{VR_A, VR_A_USED, VR_COEFFICIENT0, VR_FX, VR_V, VR_X};
    use crate::model::Reaction;

    /// A tiny model for the state machine: R = k x + c v + m a + s, where `s` integrates
    /// `x` over time (a memory, so state save/restore matters). Diverges when |x| > 1e6.
    pub struct TestModel {
        k: [f64; 3],
        s: f64,
    }

    impl ForceModel for TestModel {
        fn initialize(&mut self, _start: Surge) -> Result<(), ModelError> {
            self.s = 0.0;
            Ok(())
        }
        fn reaction(&self, n: Surge) -> Result<Reaction, ModelError> {
            Ok(Reaction(
                self.k[0] * n.x + self.k[1] * n.v + self.k[2] * n.a + self.s,
            ))
        }
        fn advance(&mut self, start: Surge, h: f64) -> Result<(), ModelError> {
            if start.x.abs() > 1e6 {
                return Err(ModelError::Diverged {
                    t: 0.0,
                    reason: "test blow-up".into(),
                });
            }
            let end = start.extrapolate(h);
            self.s += 0.5 * (start.x + end.x) * h;
            Ok(())
        }
        fn save_state(&self) -> Vec<f64> {
            vec![self.s]
        }
        fn restore_state(&mut self, st: &[f64]) -> Result<(), ModelError> {
            match st {
                [s] if s.is_finite() => {
                    self.s = *s;
                    Ok(())
                }
                _ => Err(ModelError::InvalidInput("bad state".into())),
            }
        }
    }

    pub struct TestFactory {
        pub names: Vec<String>,
        pub starts: Vec<f64>,
    }

    impl ModelFactory for TestFactory {
        fn coefficient_names(&self) -> &[String] {
            &self.names
        }
        fn coefficient_starts(&self) -> &[f64] {
            &self.starts
        }
        fn fingerprint(&self) -> u64 {
            42
        }
        fn build(&self, kind: ModelKind, c: &[f64]) -> Result<Box<dyn ForceModel>, String> {
            let k = match kind {
                ModelKind::Equivalent => [c[0], c[1], c[2]],
                ModelKind::LumpedMass => [2.0 * c[0], 0.0, 0.0],
            };
            Ok(Box::new(TestModel { k, s: 0.0 }))
        }
    }

    pub fn instance() -> Instance {
        Instance::new(
            Box::new(TestFactory {
                names: vec!["a1".into(), "a3".into(), "a4".into()],
                starts: vec![10.0, 2.0, 0.5],
            }),
            Logger::silent(),
        )
    }

    fn started(kind: i32) -> Instance {
        let mut i = instance();
        assert_eq!(i.set_integer(&[VR_MODEL], &[kind]), Status::Ok);
        assert_eq!(i.setup_experiment(0.0, None), Status::Ok);
        assert_eq!(i.enter_initialization_mode(), Status::Ok);
        assert_eq!(i.exit_initialization_mode(), Status::Ok);
        i
    }

    fn fx(i: &mut Instance) -> f64 {
        let mut o = [0.0];
        assert_eq!(i.get_real(&[VR_FX], &mut o), Status::Ok);
        o[0]
    }

    #[test]
    fn feedthrough_and_stepping() {
        let mut i = started(1);
        assert_eq!(
            i.set_real(&[VR_X, VR_V, VR_A], &[1.0, 2.0, 4.0]),
            Status::Ok
        );
        assert_eq!(fx(&mut i), -(10.0 + 4.0 + 2.0));
        assert_eq!(i.do_step(0.0, 0.5), Status::Ok);
        assert_eq!(i.time(), 0.5);
        // s = integral of x over the step: x from 1 with v = 2, a = 4 over 0.5 s.
        let s = 0.5 * (1.0 + (1.0 + 0.5 * 2.0 + 0.125 * 4.0)) * 0.5;
        // Until new inputs are set, the fairlead is where the step left it:
        // x = 1 + 2 (0.5) + 4 (0.5^2)/2 = 2.5, v = 2 + 4 (0.5) = 4, a = 4.
        assert!((fx(&mut i) + (25.0 + 8.0 + 2.0) + s).abs() < 1e-12);
        let mut x = [0.0];
        i.get_real(&[VR_X], &mut x);
        assert_eq!(x[0], 1.0, "an input reads back as set");
        assert_eq!(i.set_real(&[VR_A], &[4.0]), Status::Ok);
        assert!((fx(&mut i) + 16.0 + s).abs() < 1e-12);
    }

    #[test]
    fn wrong_state_calls_are_errors() {
        let mut i = instance();
        assert_eq!(i.do_step(0.0, 0.1), Status::Error);
        assert_eq!(i.mode(), Mode::Error);
        assert_eq!(i.reset(), Status::Ok);
        assert_eq!(i.exit_initialization_mode(), Status::Error);
        i.reset();
        let mut o = [0.0];
        assert_eq!(
            i.get_real(&[VR_FX], &mut o),
            Status::Error,
            "no get before init mode"
        );
        let mut i = started(1);
        assert_eq!(
            i.set_integer(&[VR_MODEL], &[2]),
            Status::Error,
            "model is fixed"
        );
        let mut i = started(1);
        assert_eq!(i.terminate(), Status::Ok);
        assert_eq!(i.do_step(0.0, 0.1), Status::Error);
    }

    #[test]
    fn bad_values_are_errors() {
        for (vr, v) in [
            (VR_X, f64::NAN),
            (VR_V, f64::INFINITY),
            (77, 1.0),
            (VR_FX, 1.0),
        ] {
            let mut i = started(1);
            assert_eq!(i.set_real(&[vr], &[v]), Status::Error, "vr {vr} = {v}");
        }
        for h in [0.0, -1.0, f64::NAN] {
            let mut i = started(1);
            assert_eq!(i.do_step(0.0, h), Status::Error, "h = {h}");
        }
        let mut i = started(1);
        assert_eq!(i.do_step(5.0, 0.1), Status::Error, "wrong time");
        let mut i = started(1);
        assert_eq!(i.set_integer(&[VR_MODEL], &[1]), Status::Error);
        let mut i = instance();
        assert_eq!(i.set_integer(&[VR_MODEL], &[3]), Status::Error);
        let mut i = started(1);
        assert_eq!(i.set_real(&[VR_X], &[2e6]), Status::Ok);
        assert_eq!(i.do_step(0.0, 0.1), Status::Error, "divergence");
        assert_eq!(i.mode(), Mode::Error);
        assert_eq!(i.last_step_status(), Status::Error);
    }

    #[test]
    fn estimator_replaces_acceleration() {
        let mut i = instance();
        assert_eq!(i.set_boolean(&[VR_USE_ACCELERATION], &[false]), Status::Ok);
        i.enter_initialization_mode();
        i.exit_initialization_mode();
        i.set_real(&[VR_V, VR_A], &[1.0, 100.0]);
        let mut o = [0.0];
        i.get_real(&[VR_A_USED], &mut o);
        assert_eq!(o[0], 0.0, "first step uses 0");
        i.do_step(0.0, 0.25);
        i.set_real(&[VR_V], &[2.0]);
        i.get_real(&[VR_A_USED], &mut o);
        assert_eq!(o[0], 4.0);
    }

    #[test]
    fn tuned_coefficient_is_used() {
        let mut i = started(1);
        i.set_real(&[VR_X], &[1.0]);
        assert_eq!(fx(&mut i), -10.0);
        i.set_real(&[VR_COEFFICIENT0], &[20.0]);
        i.do_step(0.0, 0.1);
        i.set_real(&[VR_X], &[0.0]);
        let s = 0.1 * (1.0 + 0.5 * 0.0); // x constant 1 over the step (v = a = 0)
        assert!((fx(&mut i) + s).abs() < 1e-12);
        i.set_real(&[VR_X], &[1.0]);
        assert!((fx(&mut i) + 20.0 + s).abs() < 1e-12);
    }

    #[test]
    fn snapshot_restores_and_reset_restores_starts() {
        let mut i = started(2);
        i.set_real(&[VR_X, VR_V], &[1.0, 0.5]);
        i.do_step(0.0, 0.1);
        let snap = i.snapshot().unwrap();
        i.do_step(0.1, 0.1);
        let after = fx(&mut i);
        assert_eq!(i.restore(&snap), Status::Ok);
        assert_eq!(i.time(), 0.1);
        i.do_step(0.1, 0.1);
        assert_eq!(fx(&mut i).to_bits(), after.to_bits());
        i.set_real(&[VR_COEFFICIENT0], &[99.0]);
        i.reset();
        assert_eq!(i.mode(), Mode::Instantiated);
        i.enter_initialization_mode();
        let mut o = [0.0; 2];
        i.get_real(&[VR_COEFFICIENT0, VR_X], &mut o);
        assert_eq!(o, [10.0, 0.0]);
        let mut k = [0];
        i.get_integer(&[VR_MODEL], &mut k);
        assert_eq!(k, [1]);
    }
}
