//! The FMI 2.0 Co-Simulation state machine (FMI 2.0.4, section 4.2.4) as one table.
//!
//! [`transitions!`] below declares every exported function once: its name (the C symbol, and
//! the prefix of every message it logs), the states in which it may be called, and the state
//! it leads to when it succeeds. [`crate::Instance::call`] checks the table on entry of every
//! function that has an instance; nothing else decides whether a call is allowed.
//!
//! A failed call (`fmi2Error`) always leads to `error`, a caught panic (`fmi2Fatal`) to
//! `fatal`; from `fatal` only the functions allowed in [`ANY`] state are accepted.

use serde::{Deserialize, Serialize};

/// The state of an instance.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Mode {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
    Fatal,
}

impl Mode {
    /// The name the FMI 2.0 standard uses for this state.
    pub fn name(self) -> &'static str {
        match self {
            Mode::Instantiated => "instantiated",
            Mode::InitializationMode => "initializationMode",
            Mode::StepComplete => "stepComplete",
            Mode::StepFailed => "stepFailed",
            Mode::Terminated => "terminated",
            Mode::Error => "error",
            Mode::Fatal => "fatal",
        }
    }

    /// Every state, in the standard's order.
    pub const ALL: [Mode; 7] = [
        Mode::Instantiated,
        Mode::InitializationMode,
        Mode::StepComplete,
        Mode::StepFailed,
        Mode::Terminated,
        Mode::Error,
        Mode::Fatal,
    ];
}

/// A set of states.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Modes(u8);

impl Modes {
    /// The set of the listed states.
    pub const fn of(modes: &[Mode]) -> Modes {
        let mut bits = 0u8;
        let mut i = 0;
        while i < modes.len() {
            bits |= 1 << modes[i] as u8;
            i += 1;
        }
        Modes(bits)
    }

    /// Whether `mode` is in the set.
    pub fn contains(self, mode: Mode) -> bool {
        self.0 & (1 << mode as u8) != 0
    }

    /// The standard's names of the states in the set.
    pub fn names(self) -> Vec<&'static str> {
        Mode::ALL
            .iter()
            .filter(|m| self.contains(**m))
            .map(|m| m.name())
            .collect()
    }
}

use Mode::*;

/// Every state (also `fatal`).
pub const ANY: Modes = Modes::of(&Mode::ALL);
/// Every state but `fatal`.
pub const NOT_FATAL: Modes = Modes::of(&[
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
]);
/// Where variables can be read.
pub const GET: Modes = Modes::of(&[
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
]);
/// Where variables can be set (the model refuses what its variability forbids).
pub const SET: Modes = Modes::of(&[Instantiated, InitializationMode, StepComplete]);
/// Where the status of the last step can be asked.
pub const STATUS: Modes = Modes::of(&[StepComplete, StepFailed]);
/// No state of this slave: `fmi2CancelStep` needs `stepPending`, and `fmi2DoStep` never
/// returns `fmi2Pending`.
pub const NONE: Modes = Modes::of(&[]);

/// The state a successful call leads to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Next {
    /// The state does not change.
    Stay,
    /// This state.
    To(Mode),
    /// The state stored in the FMU state (`fmi2SetFMUstate`).
    Restored,
    /// The instance no longer exists (`fmi2FreeInstance`).
    Freed,
}

macro_rules! transitions {
    ($($f:ident: $allowed:expr => $next:expr;)*) => {
        /// An exported FMI 2.0 function (the variant's name is the C symbol).
        #[allow(non_camel_case_types)]
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub enum Function {
            $($f,)*
        }

        impl Function {
            /// Every exported function.
            pub const ALL: &'static [Function] = &[$(Function::$f,)*];

            /// The C name, `fmi2...`.
            pub fn name(self) -> &'static str {
                match self {
                    $(Function::$f => stringify!($f),)*
                }
            }

            /// The states in which the function may be called.
            pub fn allowed(self) -> Modes {
                match self {
                    $(Function::$f => $allowed,)*
                }
            }

            /// The state after a successful call.
            pub fn next(self) -> Next {
                match self {
                    $(Function::$f => $next,)*
                }
            }
        }
    };
}

// The functions without an instance (the first two, and fmi2Instantiate which creates one)
// are declared ANY: there is no state to check.
transitions! {
    fmi2GetTypesPlatform: ANY => Next::Stay;
    fmi2GetVersion: ANY => Next::Stay;
    fmi2SetDebugLogging: NOT_FATAL => Next::Stay;
    fmi2Instantiate: ANY => Next::To(Instantiated);
    fmi2FreeInstance: ANY => Next::Freed;
    fmi2SetupExperiment: Modes::of(&[Instantiated]) => Next::Stay;
    fmi2EnterInitializationMode: Modes::of(&[Instantiated]) => Next::To(InitializationMode);
    fmi2ExitInitializationMode: Modes::of(&[InitializationMode]) => Next::To(StepComplete);
    fmi2Terminate: Modes::of(&[StepComplete, StepFailed]) => Next::To(Terminated);
    fmi2Reset: NOT_FATAL => Next::To(Instantiated);
    fmi2GetReal: GET => Next::Stay;
    fmi2GetInteger: GET => Next::Stay;
    fmi2GetBoolean: GET => Next::Stay;
    fmi2GetString: GET => Next::Stay;
    fmi2SetReal: SET => Next::Stay;
    fmi2SetInteger: SET => Next::Stay;
    fmi2SetBoolean: SET => Next::Stay;
    fmi2SetString: SET => Next::Stay;
    fmi2GetFMUstate: NOT_FATAL => Next::Stay;
    fmi2SetFMUstate: NOT_FATAL => Next::Restored;
    fmi2FreeFMUstate: ANY => Next::Stay;
    fmi2SerializedFMUstateSize: NOT_FATAL => Next::Stay;
    fmi2SerializeFMUstate: NOT_FATAL => Next::Stay;
    fmi2DeSerializeFMUstate: NOT_FATAL => Next::Stay;
    fmi2GetDirectionalDerivative: GET => Next::Stay;
    fmi2SetRealInputDerivatives: SET => Next::Stay;
    fmi2GetRealOutputDerivatives: Modes::of(&[StepComplete, StepFailed, Terminated, Error]) => Next::Stay;
    fmi2DoStep: Modes::of(&[StepComplete]) => Next::To(StepComplete);
    fmi2CancelStep: NONE => Next::Stay;
    fmi2GetStatus: STATUS => Next::Stay;
    fmi2GetRealStatus: STATUS => Next::Stay;
    fmi2GetIntegerStatus: STATUS => Next::Stay;
    fmi2GetBooleanStatus: STATUS => Next::Stay;
    fmi2GetStringStatus: STATUS => Next::Stay;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thirty_four_functions_with_their_c_names() {
        assert_eq!(Function::ALL.len(), 34);
        for f in Function::ALL {
            assert!(f.name().starts_with("fmi2"), "{f:?}");
        }
        assert_eq!(Function::fmi2DoStep.name(), "fmi2DoStep");
    }

    #[test]
    fn sets() {
        assert!(STATUS.contains(StepFailed) && !STATUS.contains(Terminated));
        assert!(!NOT_FATAL.contains(Fatal) && ANY.contains(Fatal));
        assert_eq!(
            SET.names(),
            ["instantiated", "initializationMode", "stepComplete"]
        );
        assert!(NONE.names().is_empty());
    }
}
