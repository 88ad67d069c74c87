//! The Jacobian of a model's loads with respect to the vessel motion, for
//! `fmi2GetDirectionalDerivative` (masters use it for the algebraic loop of the acceleration
//! feedthrough).
//!
//! Rows ([`Output`]): `Fx`, `Fy`, `Fz` [N], `Mz` [N m] (the loads of
//! [`crate::physics::statics::Loads`], on the vessel) and the fairlead tensions `T_1..T_n`
//! [N]. Columns ([`Input`]): the nine components of a
//! [`crate::physics::kinematics::VesselMotion`], `x`, `y` [m], `psi` [rad], `vx`, `vy` [m/s],
//! `r` [rad/s], `ax`, `ay` [m/s2], `r_dot` [rad/s2]. Entry `(i, j)` is
//! `d output_i / d input_j` at the motion the model was asked about, with the model's state
//! (filter states, node positions) held; its unit is the row's over the column's.
//!
//! A surge-only model (the equivalent polynomial, the memory model) fills the `x`, `vx`, `ax`
//! columns of `Fx` and leaves every other entry 0; a model's `jacobian` says which entries it
//! fills.

use crate::model::{ForceModel, ModelError};
use crate::physics::kinematics::VesselMotion;

/// A row of a [`Jacobian`]: one output.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Output {
    Fx,
    Fy,
    Fz,
    Mz,
    /// The fairlead tension of line `i` (0-based, configuration order).
    Tension(usize),
}

/// A column of a [`Jacobian`]: one component of the vessel motion.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Input {
    X,
    Y,
    Psi,
    Vx,
    Vy,
    R,
    Ax,
    Ay,
    RDot,
}

impl Input {
    /// The nine columns in order.
    pub const ALL: [Input; 9] = [
        Input::X,
        Input::Y,
        Input::Psi,
        Input::Vx,
        Input::Vy,
        Input::R,
        Input::Ax,
        Input::Ay,
        Input::RDot,
    ];

    /// The column index (0..9).
    pub fn index(self) -> usize {
        self as usize
    }

    /// The pose columns `x, y, psi`, the rate columns `vx, vy, r` and the acceleration columns
    /// `ax, ay, r_dot`, in that order.
    pub const POSE: [Input; 3] = [Input::X, Input::Y, Input::Psi];
    pub const RATE: [Input; 3] = [Input::Vx, Input::Vy, Input::R];
    pub const ACCEL: [Input; 3] = [Input::Ax, Input::Ay, Input::RDot];

    /// The motion `m` with this component moved by `d` (a finite-difference probe).
    pub fn moved(self, m: &VesselMotion, d: f64) -> VesselMotion {
        let mut m = *m;
        let q = match self {
            Input::X => &mut m.pose.x,
            Input::Y => &mut m.pose.y,
            Input::Psi => &mut m.pose.psi,
            Input::Vx => &mut m.rate.vx,
            Input::Vy => &mut m.rate.vy,
            Input::R => &mut m.rate.r,
            Input::Ax => &mut m.accel.ax,
            Input::Ay => &mut m.accel.ay,
            Input::RDot => &mut m.accel.r_dot,
        };
        *q += d;
        m
    }
}

/// `d (Fx, Fy, Fz, Mz, T_1..T_n) / d (x, y, psi, vx, vy, r, ax, ay, r_dot)` (module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct Jacobian {
    lines: usize,
    /// Row-major, `4 + lines` rows of 9.
    values: Vec<f64>,
}

impl Jacobian {
    /// All zeros, for a system of `lines` lines.
    pub fn zeros(lines: usize) -> Jacobian {
        Jacobian {
            lines,
            values: vec![0.0; (4 + lines) * 9],
        }
    }

    /// Number of lines (tension rows).
    pub fn lines(&self) -> usize {
        self.lines
    }

    fn row(&self, o: Output) -> usize {
        match o {
            Output::Fx => 0,
            Output::Fy => 1,
            Output::Fz => 2,
            Output::Mz => 3,
            Output::Tension(i) => {
                assert!(i < self.lines, "tension row {i} of {} lines", self.lines);
                4 + i
            }
        }
    }

    /// Entry `d o / d i`.
    pub fn get(&self, o: Output, i: Input) -> f64 {
        self.values[self.row(o) * 9 + i.index()]
    }

    /// Set entry `d o / d i`.
    pub fn set(&mut self, o: Output, i: Input, value: f64) {
        let r = self.row(o);
        self.values[r * 9 + i.index()] = value;
    }

    /// Add to entry `d o / d i`.
    pub fn add(&mut self, o: Output, i: Input, value: f64) {
        let r = self.row(o);
        self.values[r * 9 + i.index()] += value;
    }

    /// A surge-only model's Jacobian: `dFx/dx`, `dFx/dvx`, `dFx/dax` (every other entry 0).
    pub fn surge(lines: usize, dx: f64, dv: f64, da: f64) -> Jacobian {
        let mut j = Jacobian::zeros(lines);
        j.set(Output::Fx, Input::X, dx);
        j.set(Output::Fx, Input::Vx, dv);
        j.set(Output::Fx, Input::Ax, da);
        j
    }

    /// The first non-finite entry, as an error naming it.
    pub fn check_finite(&self) -> Result<(), ModelError> {
        match self.values.iter().position(|v| !v.is_finite()) {
            None => Ok(()),
            Some(k) => Err(ModelError::OutOfRange(format!(
                "non-finite Jacobian entry (row {}, column {:?}): {}",
                k / 9,
                Input::ALL[k % 9],
                self.values[k]
            ))),
        }
    }
}

/// A [`ForceModel`] that also gives its [`Jacobian`]: what the FMU drives when it answers
/// `fmi2GetDirectionalDerivative` (each shipped model implements it by its inherent
/// `jacobian` method).
pub trait Linearized: ForceModel {
    /// The Jacobian at the motion `now` with the model's current state held.
    fn jacobian(&self, now: &VesselMotion) -> Result<Jacobian, ModelError>;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layout_and_probe() {
        let mut j = Jacobian::zeros(2);
        j.set(Output::Tension(1), Input::RDot, 3.0);
        j.add(Output::Tension(1), Input::RDot, 1.0);
        assert_eq!(j.get(Output::Tension(1), Input::RDot), 4.0);
        assert_eq!(j.get(Output::Tension(0), Input::RDot), 0.0);
        assert_eq!(j.values.len(), 54);
        let m = VesselMotion::surge(1.0, 2.0, 3.0);
        for (k, c) in Input::ALL.iter().enumerate() {
            assert_eq!(c.index(), k);
            let p = c.moved(&m, 0.5);
            assert_ne!(p, m, "{c:?} moves a component");
        }
        assert!(Jacobian::surge(1, 1.0, f64::NAN, 0.0)
            .check_finite()
            .is_err());
    }
}
