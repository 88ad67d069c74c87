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
//! * The seam is in three degrees of freedom: the vessel's motion [`VesselMotion`] (pose
//!   `x, y, psi`, earth-frame rates and accelerations, [`crate::physics::kinematics`]) in,
//!   the [`Loads`] on the vessel (`Fx, Fy, Fz, Mz`, each line's fairlead tension) out. The
//!   surge vocabulary is the case `y = psi = 0`: `Surge { x, v, a }` is
//!   `VesselMotion::surge(x, v, a)` ([`Surge::motion`]) and `R = -Fx`
//!   ([`SurgeReaction::reaction`]).
//!
//! The host's calling pattern (initialize, then per sample the loads and the advance) is
//! written once, in [`host`].

pub mod host;
pub mod jacobian;
pub mod loads;

use crate::io::number::Num;
pub use crate::model::loads::Loads;
pub use crate::physics::kinematics::VesselMotion;
use std::fmt;

/// The surge part of `now` for a surge-only model (`x = now.pose.x`, `v = now.rate.vx`,
/// `a = now.accel.ax`): `what` names the model in the refusal of a motion with a nonzero
/// (or non-finite) sway or yaw component, which such a model cannot represent.
pub fn surge_only(what: &str, now: &VesselMotion) -> Result<Surge, ModelError> {
    let (p, r, a) = (&now.pose, &now.rate, &now.accel);
    if [p.y, p.psi, r.vy, r.r, a.ay, a.r_dot]
        .iter()
        .any(|q| *q != 0.0)
    {
        return Err(ModelError::InvalidInput(format!(
            "the {what} is surge-only: y = {} m, psi = {} rad, vy = {} m/s, r = {} rad/s, \
             ay = {} m/s2, r_dot = {} rad/s2 must all be 0",
            Num(p.y),
            Num(p.psi),
            Num(r.vy),
            Num(r.r),
            Num(a.ay),
            Num(a.r_dot)
        )));
    }
    Ok(Surge {
        x: p.x,
        v: r.vx,
        a: a.ax,
    })
}

/// `out` for a surge-only model's reaction `r`: `Fx = -R`, `Fy = Fz = Mz = 0`, no tensions.
#[inline]
pub fn surge_loads(r: Reaction, out: &mut Loads) {
    out.clear();
    out.fx = r.on_vessel();
}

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

    /// The vessel motion of this surge: `VesselMotion::surge(x, v, a)`.
    #[inline]
    pub fn motion(&self) -> VesselMotion {
        VesselMotion::surge(self.x, self.v, self.a)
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

/// A mooring force model driven by the vessel's motion in three degrees of freedom.
///
/// The calling pattern of a host is: [`initialize`](ForceModel::initialize) once with the
/// initial motion, then repeatedly [`loads`](ForceModel::loads) (the loads for the motion
/// now) and [`advance`](ForceModel::advance) (move time forward by one step).
pub trait ForceModel: Send {
    /// Put the model at rest in static equilibrium with the vessel at `start`.
    fn initialize(&mut self, start: &VesselMotion) -> Result<(), ModelError>;

    /// The loads of the lines on the vessel (Fx, Fy, Fz, Mz about the reference point, each
    /// line's fairlead tension; [`loads`]) for the vessel at `now`, given the model's current
    /// internal state, written into `out` (the host's, reused). Does not change the state.
    fn loads(&self, now: &VesselMotion, out: &mut Loads) -> Result<(), ModelError>;

    /// Advance the internal state by `h` [s] (> 0), the vessel starting at `start` and
    /// following [`VesselMotion::extrapolate`] (constant accelerations) through the step.
    fn advance(&mut self, start: &VesselMotion, h: f64) -> Result<(), ModelError>;

    /// The complete internal state as numbers (empty for a memoryless model).
    fn save_state(&self) -> Vec<f64>;

    /// Restore a state produced by [`save_state`](ForceModel::save_state) of a model built
    /// from the same configuration. A state of the wrong length or with non-finite values is
    /// refused.
    fn restore_state(&mut self, state: &[f64]) -> Result<(), ModelError>;

    /// For a model that watches its own identified range: the range ratio (the FMU's
    /// `range_ratio`) at the `start` of the last successful [`advance`](ForceModel::advance),
    /// from the quantities that advance computed anyway. `None` (the default): the host
    /// computes it.
    fn start_range_ratio(&self) -> Option<f64> {
        None
    }
}

/// The surge vocabulary over the seam, for surge-only hosts (identification, `predict`, the
/// report, tests): the reaction `R = -Fx` [N] for the surge `now` (`y = psi = 0`). It
/// allocates the loads it reads; a host loop uses [`ForceModel::loads`] with its own.
pub trait SurgeReaction {
    /// `R = -Fx` at `now`.
    fn reaction(&self, now: Surge) -> Result<Reaction, ModelError>;
}

impl<M: ForceModel + ?Sized> SurgeReaction for M {
    fn reaction(&self, now: Surge) -> Result<Reaction, ModelError> {
        let mut out = Loads::default();
        self.loads(&now.motion(), &mut out)?;
        Ok(Reaction(-out.fx))
    }
}
