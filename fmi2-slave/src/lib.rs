//! A generic FMI 2.0 Co-Simulation slave: the C ABI, the state machine and the FMU states,
//! over a small [`Model`] trait (in the spirit of the Modelica Reference FMUs'
//! `fmi2Functions.c` + `cosimulation.c` over `model.c`).
//!
//! * [`transitions`]: the one table of the 34 functions, their allowed states and the state
//!   each leads to, checked on entry of every call by [`Instance::call`];
//! * [`instance`]: one instance, safe Rust: the generic behaviour of every function around
//!   the model (time, experiment, step status, FMU states);
//! * [`state`]: the FMU-state byte format (header, postcard body, checksum);
//! * [`abi`]: the `unsafe` half: pointers from the host, `catch_unwind`, state boxes;
//! * [`export_fmi2!`]: expands the 34 `#[no_mangle] extern "C"` functions for a model in
//!   the cdylib crate, each delegating to [`abi`], with the compile-time check of its
//!   signature against `fmi-sys` (this crate's test build);
//! * [`logger`], [`ffi`], [`resources`]: the host's logger (always called with `"%s"`), the
//!   C types, the `fmuResourceLocation` URI.
//!
//! A model implements [`Model`]: its variables by value reference, initialisation, the step,
//! reset, and its run state as one serialisable type ([`Model::State`]).
//!
//! All `unsafe` code of an FMU built on this crate is in [`abi`], [`ffi`], [`logger`] and the
//! macro, each block with a `SAFETY` comment.

pub mod abi;
mod export;
pub mod ffi;
mod finite;
pub mod instance;
pub mod logger;
pub mod resources;
pub mod state;
pub mod transitions;

#[cfg(test)]
mod tests;

pub use instance::{Experiment, Instance, Status};
pub use logger::Logger;
pub use state::{fnv1a, Snapshot, FNV_OFFSET};
pub use transitions::{Function, Mode};

use serde::de::DeserializeOwned;
use serde::Serialize;

/// What a model sees of its instance during a call.
pub struct Context<'a> {
    /// The state of the instance when the call started.
    pub mode: Mode,
    /// The instance's simulation time [s]: the start time until the first step, then the end
    /// of the last step.
    pub time: f64,
    /// The host's logger.
    pub logger: &'a Logger,
}

impl Context<'_> {
    /// True before `fmi2ExitInitializationMode`: when variables of variability `fixed` may be
    /// set.
    pub fn before_initialization_end(&self) -> bool {
        matches!(self.mode, Mode::Instantiated | Mode::InitializationMode)
    }
}

/// The arguments of `fmi2Instantiate` a model needs (the generic layer has checked them for
/// null, the instance name for emptiness and the FMU type for Co-Simulation).
pub struct Instantiation<'a> {
    pub instance_name: &'a str,
    pub guid: &'a str,
    pub resource_location: &'a str,
    pub logger: &'a Logger,
}

/// The refusal of [`Model::directional_derivative`]'s default.
pub const NO_DIRECTIONAL_DERIVATIVE: &str =
    "not provided by this FMU (providesDirectionalDerivative=\"false\")";

/// The refusal of an unknown value reference: the first one, if any.
pub fn unknown(kind: &str, vrs: &[u32]) -> Result<(), String> {
    match vrs.first() {
        Some(vr) => Err(format!("unknown {kind} value reference {vr}")),
        None => Ok(()),
    }
}

/// A model served by the slave. Every method that fails returns the reason; the slave logs it
/// prefixed with the function's name, returns `fmi2Error` and moves the instance to `error`.
///
/// Arrays of value references and values have the same length. A setter must either apply
/// all values or (when it fails) none.
pub trait Model: Sized + Send + 'static {
    /// Everything that determines the model's future behaviour, as one value: `fmi2GetFMUstate`
    /// stores [`Model::save`], `fmi2SetFMUstate` gives it back to [`Model::restore`], and the
    /// serialized state is its postcard encoding. Non-finite numbers in a deserialized state
    /// are refused by the slave before the model sees it.
    type State: Clone + Serialize + DeserializeOwned + 'static;

    /// A new instance (`fmi2Instantiate`), at its start values.
    fn instantiate(args: &Instantiation) -> Result<Self, String>;

    /// Which configuration a state belongs to (resources, variables): a serialized state with
    /// another fingerprint is refused.
    fn fingerprint(&self) -> u64;

    /// Back to the start values (`fmi2Reset`).
    fn reset(&mut self);

    /// `fmi2GetReal`.
    fn get_real(&mut self, cx: &Context, vrs: &[u32], out: &mut [f64]) -> Result<(), String> {
        let _ = (cx, out);
        unknown("Real", vrs)
    }
    /// `fmi2SetReal`.
    fn set_real(&mut self, cx: &Context, vrs: &[u32], values: &[f64]) -> Result<(), String> {
        let _ = (cx, values);
        unknown("Real", vrs)
    }
    /// `fmi2GetInteger`.
    fn get_integer(&mut self, cx: &Context, vrs: &[u32], out: &mut [i32]) -> Result<(), String> {
        let _ = (cx, out);
        unknown("Integer", vrs)
    }
    /// `fmi2SetInteger`.
    fn set_integer(&mut self, cx: &Context, vrs: &[u32], values: &[i32]) -> Result<(), String> {
        let _ = (cx, values);
        unknown("Integer", vrs)
    }
    /// `fmi2GetBoolean`.
    fn get_boolean(&mut self, cx: &Context, vrs: &[u32], out: &mut [bool]) -> Result<(), String> {
        let _ = (cx, out);
        unknown("Boolean", vrs)
    }
    /// `fmi2SetBoolean`.
    fn set_boolean(&mut self, cx: &Context, vrs: &[u32], values: &[bool]) -> Result<(), String> {
        let _ = (cx, values);
        unknown("Boolean", vrs)
    }

    /// `fmi2GetDirectionalDerivative`: `dv_unknown = J dv_known` with
    /// `J[i][j] = d unknowns[i] / d knowns[j]` at the current values (FMI 2.0, section 2.1.9).
    /// The slave has checked the pointers, the lengths (`dv_known` has `knowns.len()`
    /// entries, `dv_unknown` `unknowns.len()`), the state and that every seed is finite; it
    /// refuses a non-finite result. A model refuses a reference that is not an output (as an
    /// unknown) or an input (as a known) of its `ModelStructure`.
    ///
    /// The default refuses the call: a model that provides it declares
    /// `providesDirectionalDerivative="true"`.
    fn directional_derivative(
        &mut self,
        cx: &Context,
        unknowns: &[u32],
        knowns: &[u32],
        dv_known: &[f64],
        dv_unknown: &mut [f64],
    ) -> Result<(), String> {
        let _ = (cx, unknowns, knowns, dv_known, dv_unknown);
        Err(NO_DIRECTIONAL_DERIVATIVE.to_string())
    }

    /// `fmi2EnterInitializationMode`.
    fn enter_initialization_mode(&mut self, cx: &Context) -> Result<(), String> {
        let _ = cx;
        Ok(())
    }
    /// `fmi2ExitInitializationMode`: compute the initial state from the values set.
    fn exit_initialization_mode(&mut self, cx: &Context) -> Result<(), String>;

    /// `fmi2DoStep` from `t` (equal to `cx.time` within the slave's tolerance) by `h`
    /// (positive, finite; checked by the slave).
    fn do_step(&mut self, cx: &Context, t: f64, h: f64) -> Result<(), String>;

    /// The run state now (`fmi2GetFMUstate`).
    fn save(&self) -> Self::State;
    /// Continue from a saved run state (`fmi2SetFMUstate`, also of a deserialized state with
    /// this model's fingerprint). On failure the model may be left at any valid state.
    fn restore(&mut self, cx: &Context, state: &Self::State) -> Result<(), String>;
}
