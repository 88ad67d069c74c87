//! One instance: the generic behaviour of every FMI function around a [`Model`].
//!
//! Safe Rust only; [`crate::abi`] converts the host's pointers and calls the `*_body`
//! methods inside [`Instance::call`], the public methods (used by tests and benchmarks) do the
//! same without pointers. Every call goes through [`Instance::call`]: the transition table is
//! checked there, a success moves the instance to the table's next state, a failure is logged
//! with the function's name and moves it to `error`.

use crate::logger::{Logger, CATEGORIES};
use crate::state::Snapshot;
use crate::transitions::{Function, Mode, Next};
use crate::{Context, Model};
use serde::{Deserialize, Serialize};

type F = Function;

/// The result of a call, mapped to `fmi2Status` at the C ABI.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    Ok,
    Warning,
    Discard,
    Error,
    Fatal,
}

/// The experiment: `fmi2SetupExperiment`'s times and the instance's time (part of every FMU
/// state).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Experiment {
    /// The simulation time [s]: the start time, then the end of the last step.
    pub time: f64,
    pub start_time: f64,
    pub stop_time: Option<f64>,
}

impl Default for Experiment {
    fn default() -> Self {
        Experiment {
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
        }
    }
}

/// Relative tolerance on `currentCommunicationPoint` against the instance's time.
pub const TIME_TOLERANCE: f64 = 1e-9;

/// One instance.
pub struct Instance<M: Model> {
    pub(crate) logger: Logger,
    mode: Mode,
    experiment: Experiment,
    /// Status of the last `fmi2DoStep` (for `fmi2GetStatus`).
    last_step: Status,
    model: M,
}

impl<M: Model> Instance<M> {
    /// A new instance in the `instantiated` state.
    pub fn new(model: M, logger: Logger) -> Instance<M> {
        Instance {
            logger,
            mode: Mode::Instantiated,
            experiment: Experiment::default(),
            last_step: Status::Ok,
            model,
        }
    }

    /// The current state-machine state.
    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// The instance's simulation time [s].
    pub fn time(&self) -> f64 {
        self.experiment.time
    }

    /// Status of the last `fmi2DoStep`.
    pub fn last_step_status(&self) -> Status {
        self.last_step
    }

    /// The model.
    pub fn model(&self) -> &M {
        &self.model
    }

    /// The host's logger.
    pub fn logger(&self) -> &Logger {
        &self.logger
    }

    /// Log an error, move to `error` (unless `fatal`) and return [`Status::Error`].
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

    /// The one entry of every function with an instance: check the transition table, run
    /// `body`, and move to the table's next state (success), to `error` (failure, the reason
    /// logged prefixed with the function's name).
    pub fn call(
        &mut self,
        f: Function,
        body: impl FnOnce(&mut Self) -> Result<Status, String>,
    ) -> Status {
        if !f.allowed().contains(self.mode) {
            let name = f.name();
            if self.mode == Mode::Fatal {
                self.logger.error(
                    true,
                    &format!("{name}: the instance is in the fatal state; only fmi2FreeInstance is allowed"),
                );
                return Status::Fatal;
            }
            let names = f.allowed().names();
            let allowed = if names.is_empty() {
                "none".to_string()
            } else {
                names.join(", ")
            };
            return self.fail(&format!(
                "{name} is not allowed in state {} (allowed in: {allowed})",
                self.mode.name()
            ));
        }
        match body(self) {
            Ok(s) => {
                if let (Status::Ok | Status::Warning, Next::To(m)) = (s, f.next()) {
                    self.mode = m;
                }
                s
            }
            Err(message) => self.fail(&format!("{}: {message}", f.name())),
        }
    }

    /// The model with the context of the call.
    fn parts(&mut self) -> (&mut M, Context<'_>) {
        let cx = Context {
            mode: self.mode,
            time: self.experiment.time,
            logger: &self.logger,
        };
        (&mut self.model, cx)
    }

    pub(crate) fn set_debug_logging_body(
        &mut self,
        on: bool,
        categories: &[String],
    ) -> Result<Status, String> {
        let unknown = self.logger.set_debug_logging(on, categories);
        if unknown.is_empty() {
            return Ok(Status::Ok);
        }
        self.logger.warning(&format!(
            "fmi2SetDebugLogging: unknown log categories ignored: {} (known: {})",
            unknown.join(", "),
            CATEGORIES.join(", ")
        ));
        Ok(Status::Warning)
    }

    /// `fmi2SetDebugLogging`.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> Status {
        self.call(F::fmi2SetDebugLogging, |i| {
            i.set_debug_logging_body(on, categories)
        })
    }

    pub(crate) fn setup_experiment_body(
        &mut self,
        start: f64,
        stop: Option<f64>,
    ) -> Result<Status, String> {
        if !start.is_finite() || stop.is_some_and(|s| !s.is_finite() || s < start) {
            return Err(format!("invalid times start = {start}, stop = {stop:?}"));
        }
        self.experiment = Experiment {
            time: start,
            start_time: start,
            stop_time: stop,
        };
        Ok(Status::Ok)
    }

    /// `fmi2SetupExperiment`.
    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Status {
        self.call(F::fmi2SetupExperiment, |i| {
            i.setup_experiment_body(start, stop)
        })
    }

    pub(crate) fn enter_initialization_mode_body(&mut self) -> Result<Status, String> {
        let (m, cx) = self.parts();
        m.enter_initialization_mode(&cx)?;
        cx.logger.event("entered initialization mode");
        Ok(Status::Ok)
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization_mode(&mut self) -> Status {
        self.call(
            F::fmi2EnterInitializationMode,
            Self::enter_initialization_mode_body,
        )
    }

    pub(crate) fn exit_initialization_mode_body(&mut self) -> Result<Status, String> {
        let (m, cx) = self.parts();
        m.exit_initialization_mode(&cx).map(|()| Status::Ok)
    }

    /// `fmi2ExitInitializationMode`.
    pub fn exit_initialization_mode(&mut self) -> Status {
        self.call(
            F::fmi2ExitInitializationMode,
            Self::exit_initialization_mode_body,
        )
    }

    pub(crate) fn terminate_body(&mut self) -> Result<Status, String> {
        self.logger.event("terminated");
        Ok(Status::Ok)
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> Status {
        self.call(F::fmi2Terminate, Self::terminate_body)
    }

    pub(crate) fn reset_body(&mut self) -> Result<Status, String> {
        self.model.reset();
        self.experiment = Experiment::default();
        self.last_step = Status::Ok;
        self.logger.event("reset");
        Ok(Status::Ok)
    }

    /// `fmi2Reset`: back to the state after `fmi2Instantiate`, the model at its start values.
    pub fn reset(&mut self) -> Status {
        self.call(F::fmi2Reset, Self::reset_body)
    }

    pub(crate) fn get_real_body(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<Status, String> {
        let (m, cx) = self.parts();
        m.get_real(&cx, vrs, out).map(|()| Status::Ok)
    }
    pub(crate) fn set_real_body(&mut self, vrs: &[u32], v: &[f64]) -> Result<Status, String> {
        let (m, cx) = self.parts();
        m.set_real(&cx, vrs, v).map(|()| Status::Ok)
    }
    pub(crate) fn get_integer_body(
        &mut self,
        vrs: &[u32],
        out: &mut [i32],
    ) -> Result<Status, String> {
        let (m, cx) = self.parts();
        m.get_integer(&cx, vrs, out).map(|()| Status::Ok)
    }
    pub(crate) fn set_integer_body(&mut self, vrs: &[u32], v: &[i32]) -> Result<Status, String> {
        let (m, cx) = self.parts();
        m.set_integer(&cx, vrs, v).map(|()| Status::Ok)
    }
    pub(crate) fn get_boolean_body(
        &mut self,
        vrs: &[u32],
        out: &mut [bool],
    ) -> Result<Status, String> {
        let (m, cx) = self.parts();
        m.get_boolean(&cx, vrs, out).map(|()| Status::Ok)
    }
    pub(crate) fn set_boolean_body(&mut self, vrs: &[u32], v: &[bool]) -> Result<Status, String> {
        let (m, cx) = self.parts();
        m.set_boolean(&cx, vrs, v).map(|()| Status::Ok)
    }

    /// `fmi2GetReal`.
    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Status {
        self.call(F::fmi2GetReal, |i| i.get_real_body(vrs, out))
    }
    /// `fmi2SetReal`.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        self.call(F::fmi2SetReal, |i| i.set_real_body(vrs, values))
    }
    /// `fmi2GetInteger`.
    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Status {
        self.call(F::fmi2GetInteger, |i| i.get_integer_body(vrs, out))
    }
    /// `fmi2SetInteger`.
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Status {
        self.call(F::fmi2SetInteger, |i| i.set_integer_body(vrs, values))
    }
    /// `fmi2GetBoolean`.
    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Status {
        self.call(F::fmi2GetBoolean, |i| i.get_boolean_body(vrs, out))
    }
    /// `fmi2SetBoolean`.
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Status {
        self.call(F::fmi2SetBoolean, |i| i.set_boolean_body(vrs, values))
    }

    pub(crate) fn directional_derivative_body(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        dv_known: &[f64],
        dv_unknown: &mut [f64],
    ) -> Result<Status, String> {
        if dv_known.len() != knowns.len() || dv_unknown.len() != unknowns.len() {
            return Err(format!(
                "{} knowns with {} seeds, {} unknowns with room for {} results",
                knowns.len(),
                dv_known.len(),
                unknowns.len(),
                dv_unknown.len()
            ));
        }
        if let Some(j) = dv_known.iter().position(|d| !d.is_finite()) {
            return Err(format!(
                "dvKnown[{j}] = {} (for value reference {}) is not finite",
                dv_known[j], knowns[j]
            ));
        }
        let (m, cx) = self.parts();
        m.directional_derivative(&cx, unknowns, knowns, dv_known, dv_unknown)?;
        if let Some(i) = dv_unknown.iter().position(|d| !d.is_finite()) {
            return Err(format!(
                "the derivative of value reference {} is not finite ({})",
                unknowns[i], dv_unknown[i]
            ));
        }
        Ok(Status::Ok)
    }

    /// `fmi2GetDirectionalDerivative`: `dv_unknown = d unknowns / d knowns . dv_known`.
    pub fn directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        dv_known: &[f64],
        dv_unknown: &mut [f64],
    ) -> Status {
        self.call(F::fmi2GetDirectionalDerivative, |i| {
            i.directional_derivative_body(unknowns, knowns, dv_known, dv_unknown)
        })
    }

    pub(crate) fn do_step_body(&mut self, t: f64, h: f64) -> Result<Status, String> {
        if !h.is_finite() || h <= 0.0 {
            return Err(format!(
                "the communication step size must be positive and finite, got {h:e}"
            ));
        }
        let now = self.experiment.time;
        if !t.is_finite() || (t - now).abs() > TIME_TOLERANCE * t.abs().max(1.0) {
            return Err(format!(
                "currentCommunicationPoint {t} s differs from the instance's time {now} s"
            ));
        }
        let (m, cx) = self.parts();
        if let Err(e) = m.do_step(&cx, t, h) {
            self.last_step = Status::Error;
            return Err(e);
        }
        self.experiment.time = t + h;
        self.last_step = Status::Ok;
        Ok(Status::Ok)
    }

    /// `fmi2DoStep(t, h)`.
    pub fn do_step(&mut self, t: f64, h: f64) -> Status {
        self.call(F::fmi2DoStep, |i| i.do_step_body(t, h))
    }

    pub(crate) fn snapshot_body(&self) -> Snapshot<M::State> {
        Snapshot {
            fingerprint: self.model.fingerprint(),
            mode: self.mode,
            experiment: self.experiment,
            model: self.model.save(),
        }
    }

    /// The snapshot of everything (`fmi2GetFMUstate`).
    pub fn snapshot(&mut self) -> Result<Snapshot<M::State>, Status> {
        let mut out = None;
        let s = self.call(F::fmi2GetFMUstate, |i| {
            out = Some(i.snapshot_body());
            Ok(Status::Ok)
        });
        out.ok_or(s)
    }

    pub(crate) fn restore_body(&mut self, s: &Snapshot<M::State>) -> Result<Status, String> {
        if s.fingerprint != self.model.fingerprint() {
            return Err("the state belongs to another FMU configuration".into());
        }
        if s.mode == Mode::Fatal {
            return Err("the state is of an instance in the fatal state".into());
        }
        let (m, cx) = self.parts();
        m.restore(&cx, &s.model)?;
        self.experiment = s.experiment;
        self.mode = s.mode;
        self.last_step = Status::Ok;
        Ok(Status::Ok)
    }

    /// Restore a snapshot (`fmi2SetFMUstate`).
    pub fn restore(&mut self, s: &Snapshot<M::State>) -> Status {
        self.call(F::fmi2SetFMUstate, |i| i.restore_body(s))
    }
}
