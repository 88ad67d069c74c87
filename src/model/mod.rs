//! The one small interface that every mooring force model implements.
//!
//! The FMI layer (and any other host) drives a model only through [`ForceModel`]; the
//! models know nothing of the host. Conventions follow `docs/method.md`:
//! * [`Surge`] is the fairlead's horizontal offset from its mean position, in the
//!   global x direction: `x` [m], `v = dx/dt` [m/s], `a = d2x/dt2` [m/s2].
//! * [`Reaction`] is `R` [N], the horizontal force that must be applied at the fairlead to
//!   impose the motion (positive restoring). The force of the lines on the vessel is
//!   `Fx = -R`, given by [`Reaction::on_vessel`].
//!
//! The host's calling pattern (initialize, then per sample the reaction and the advance) is
//! written once, in [`host`].

pub mod host;
pub mod jacobian;

use crate::io::number::Num;
use std::fmt;

/// The check of [`ForceModel::advance`]'s step `h` [s]: positive and finite, written once for
/// every model.
pub fn check_step(h: f64) -> Result<(), ModelError> {
    if h.is_finite() && h > 0.0 {
        Ok(())
    } else {
        Err(ModelError::InvalidInput(format!(
            "the step must be positive and finite, got {} s",
            Num(h)
        )))
    }
}

/// [`ForceModel::restore_state`] of a memoryless model (`what` names it): only the empty
/// state its `save_state` gives is accepted.
pub fn restore_memoryless(what: &str, state: &[f64]) -> Result<(), ModelError> {
    if state.is_empty() {
        Ok(())
    } else {
        Err(ModelError::InvalidInput(format!(
            "the {what} is memoryless: expected an empty state, got {} values",
            state.len()
        )))
    }
}

/// Fairlead surge kinematics relative to the mean (static) position.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Surge {
    /// Offset [m].
    pub x: f64,
    /// Velocity [m/s].
    pub v: f64,
    /// Acceleration [m/s2].
    pub a: f64,
}

impl Surge {
    /// Kinematics `s` seconds later, extrapolated at constant acceleration from `self`.
    ///
    /// This is the fairlead path that every model follows inside one communication step
    /// (or one sample interval of a motion file): `x + v s + a s^2 / 2`, `v + a s`.
    #[inline]
    pub fn extrapolate(&self, s: f64) -> Surge {
        Surge {
            x: self.x + s * (self.v + 0.5 * s * self.a),
            v: self.v + s * self.a,
            a: self.a,
        }
    }

    /// True when all three components are finite.
    pub fn is_finite(&self) -> bool {
        self.x.is_finite() && self.v.is_finite() && self.a.is_finite()
    }
}

/// Horizontal mooring reaction `R` [N]: the force applied at the fairlead to impose the
/// motion, positive restoring (docs/method.md's sign).
#[derive(Clone, Copy, Debug, Default, PartialEq, PartialOrd)]
pub struct Reaction(pub f64);

impl Reaction {
    /// The horizontal force of the lines on the vessel, `Fx = -R` [N].
    #[inline]
    pub fn on_vessel(self) -> f64 {
        -self.0
    }

    /// The reaction value in N.
    #[inline]
    pub fn newtons(self) -> f64 {
        self.0
    }
}

/// Why a model could not produce a force.
#[derive(Clone, Debug, PartialEq)]
pub enum ModelError {
    /// The state became non-finite or grew without bound (a blow-up), at time `t` [s].
    Diverged { t: f64, reason: String },
    /// The requested kinematics are outside what the model can represent.
    OutOfRange(String),
    /// An input was not acceptable (non-finite, non-positive step, malformed state).
    InvalidInput(String),
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModelError::Diverged { t, reason } => {
                write!(
                    f,
                    "the lumped-mass model diverged at t = {t:.6} s: {reason}"
                )
            }
            ModelError::OutOfRange(s) => write!(f, "out of range: {s}"),
            ModelError::InvalidInput(s) => write!(f, "invalid input: {s}"),
        }
    }
}

impl std::error::Error for ModelError {}

/// A mooring force model driven by fairlead surge kinematics.
///
/// The calling pattern of a host is: [`initialize`](ForceModel::initialize) once with the
/// initial kinematics, then repeatedly [`reaction`](ForceModel::reaction) (the force for the
/// kinematics now) and [`advance`](ForceModel::advance) (move time forward by one step).
pub trait ForceModel: Send {
    /// Put the model at rest in static equilibrium with the fairlead at `start`.
    fn initialize(&mut self, start: Surge) -> Result<(), ModelError>;

    /// The reaction for the fairlead at `now`, given the model's current internal state.
    /// Does not change the state.
    fn reaction(&self, now: Surge) -> Result<Reaction, ModelError>;

    /// Advance the internal state by `h` [s] (> 0), the fairlead starting at `start` and
    /// following [`Surge::extrapolate`] through the step.
    fn advance(&mut self, start: Surge, h: f64) -> Result<(), ModelError>;

    /// The complete internal state as numbers (empty for a memoryless model).
    fn save_state(&self) -> Vec<f64>;

    /// Restore a state produced by [`save_state`](ForceModel::save_state) of a model built
    /// from the same configuration. A state of the wrong length or with non-finite values is
    /// refused.
    fn restore_state(&mut self, state: &[f64]) -> Result<(), ModelError>;
}
