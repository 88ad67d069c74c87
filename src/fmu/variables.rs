//! Value references of the FMU's variables. These numbers are part of the FMU's interface:
//! they are stable across versions (new variables get new numbers, none is reused).
//!
//! | vr | type | name | causality | unit |
//! |----|------|------|-----------|------|
//! | 0 | Real | `x` | input: surge offset of the reference point | m |
//! | 1 | Real | `v` | input: `vx = dx/dt` (the surge name is kept) | m/s |
//! | 2 | Real | `a` | input: `ax = d2x/dt2` (the surge name is kept) | m/s2 |
//! | 3 | Real | `Fx` | output (= -R for a surge motion) | N |
//! | 4 | Real | `a_used` | output: the surge acceleration the model is driven with | m/s2 |
//! | 5 | Real | `range_ratio` | output: largest `\|u\| / bound_u` over `u = x, v, a_used`, `bound_u` the largest \|value\| of `u` in the coefficient file's identified range (0 when the file records none) | 1 |
//! | 10 | Integer | `model` | parameter, fixed: the [`ModelKind`] value (1 equivalent, 2 lumped_mass, 3 quasi_static) | |
//! | 11 | Boolean | `use_acceleration_input` | parameter, fixed | |
//! | 12 | Real | `y` | input: sway offset | m |
//! | 13 | Real | `psi` | input: yaw, counter-clockwise seen from above | rad |
//! | 14 | Real | `vy` | input: `dy/dt` | m/s |
//! | 15 | Real | `r` | input: `dpsi/dt` | rad/s |
//! | 16 | Real | `ay` | input: `d2y/dt2` | m/s2 |
//! | 17 | Real | `r_dot` | input: `d2psi/dt2` | rad/s2 |
//! | 18 | Real | `Fy` | output | N |
//! | 19 | Real | `Fz` | output | N |
//! | 20 | Real | `Mz` | output: about the reference point's vertical | N m |
//! | 21 | Real | `ay_used` | output: the sway acceleration the model is driven with | m/s2 |
//! | 22 | Real | `r_dot_used` | output: the yaw acceleration the model is driven with | rad/s2 |
//! | 100 + i | Real | coefficient `i` of the coefficient file (`a1` is 100) | parameter, tunable | derived |
//! | 1000 + i | Real | `T_<line i>` | output: line `i`'s fairlead tension, configuration order | N |
//!
//! The surge inputs keep their names `x`, `v`, `a` and value references (a surge-only master
//! is unchanged; the 3-DOF names are `vx = v`, `ax = a`): FMI 2.0 allows at most one input in
//! a set of alias variables, so `vx`, `ax` cannot be input aliases of `v`, `a`. All motion
//! inputs are earth-frame (docs/method.md, "spread moorings"); `y`, `psi` and their rates
//! default to 0.
//!
//! Value references are unique across all types, so a reference of the wrong type is refused
//! as unknown.

use crate::model::Surge;
use crate::physics::kinematics::{Pose, PoseAccel, PoseRate, VesselMotion};

/// Offset input `x` [m].
pub const VR_X: u32 = 0;
/// Velocity input `v` [m/s].
pub const VR_V: u32 = 1;
/// Acceleration input `a` [m/s2].
pub const VR_A: u32 = 2;
/// Output `Fx = -R` [N], the force of the lines on the vessel.
pub const VR_FX: u32 = 3;
/// Output `a_used` [m/s2]: the input `a`, or its estimate from `v` when
/// `use_acceleration_input` is false.
pub const VR_A_USED: u32 = 4;
/// Output `range_ratio` [-]: how far the inputs are outside the range the equivalent model
/// was identified on (`> 1`: outside; the FMU warns once per excursion above
/// [`RANGE_WARNING_RATIO`]).
pub const VR_RANGE_RATIO: u32 = 5;
/// `range_ratio` above which the FMU logs a warning (once per excursion: re-armed when the
/// ratio is back at or below 1).
pub const RANGE_WARNING_RATIO: f64 = 1.1;
/// Inputs `y` [m], `psi` [rad], `vy` [m/s], `r` [rad/s], `ay` [m/s2], `r_dot` [rad/s2].
pub const VR_Y: u32 = 12;
/// See [`VR_Y`].
pub const VR_PSI: u32 = 13;
/// See [`VR_Y`].
pub const VR_VY: u32 = 14;
/// See [`VR_Y`].
pub const VR_R: u32 = 15;
/// See [`VR_Y`].
pub const VR_AY: u32 = 16;
/// See [`VR_Y`].
pub const VR_R_DOT: u32 = 17;
/// Outputs `Fy` [N], `Fz` [N], `Mz` [N m].
pub const VR_FY: u32 = 18;
/// See [`VR_FY`].
pub const VR_FZ: u32 = 19;
/// See [`VR_FY`].
pub const VR_MZ: u32 = 20;
/// Outputs `ay_used` [m/s2] and `r_dot_used` [rad/s2], the siblings of [`VR_A_USED`].
pub const VR_AY_USED: u32 = 21;
/// See [`VR_AY_USED`].
pub const VR_R_DOT_USED: u32 = 22;
/// Value reference of line 0's tension `T_<name>`; line `i` is `VR_TENSION0 + i`.
pub const VR_TENSION0: u32 = 1000;
/// The most coefficients an FMU has (their references stay below [`VR_TENSION0`]).
pub const MAX_COEFFICIENTS: usize = (VR_TENSION0 - VR_COEFFICIENT0) as usize;

/// Integer parameter `model`: a [`ModelKind`] value. Declared `Integer` (min/max and the
/// items in its description, from [`ModelKind::ALL`]) rather than `Enumeration`, which
/// libcosim ignores.
pub const VR_MODEL: u32 = 10;
/// Boolean parameter `use_acceleration_input`.
pub const VR_USE_ACCELERATION: u32 = 11;
/// Value reference of coefficient 0 (`a1`); coefficient `i` is `VR_COEFFICIENT0 + i`.
pub const VR_COEFFICIENT0: u32 = 100;

use serde::{Deserialize, Serialize};

/// Which model the FMU runs (the `model` enumeration parameter).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ModelKind {
    /// The identified equivalent-force model (the coefficient file: a memoryless polynomial,
    /// version 1, or the memory model, version 2), item 1.
    Equivalent,
    /// The lumped-mass cable-dynamics model, item 2.
    LumpedMass,
    /// The exact quasi-static catenary reaction at the offset (no dynamics), item 3.
    QuasiStatic,
}

impl ModelKind {
    /// Every kind, in value order: the packager writes `model`'s min, max and description
    /// from this list (a test checks it against [`ModelKind::from_int`]).
    pub const ALL: [ModelKind; 3] = [
        ModelKind::Equivalent,
        ModelKind::LumpedMass,
        ModelKind::QuasiStatic,
    ];

    /// The enumeration value (1, 2 or 3).
    pub fn to_int(self) -> i32 {
        match self {
            ModelKind::Equivalent => 1,
            ModelKind::LumpedMass => 2,
            ModelKind::QuasiStatic => 3,
        }
    }

    /// The kind of an enumeration value, `None` when it is not an item.
    pub fn from_int(v: i32) -> Option<ModelKind> {
        match v {
            1 => Some(ModelKind::Equivalent),
            2 => Some(ModelKind::LumpedMass),
            3 => Some(ModelKind::QuasiStatic),
            _ => None,
        }
    }

    /// The enumeration item's name.
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::Equivalent => "equivalent",
            ModelKind::LumpedMass => "lumped_mass",
            ModelKind::QuasiStatic => "quasi_static",
        }
    }

    /// What the kind runs, in plain text (the packaged `model` description).
    pub fn description(self) -> &'static str {
        match self {
            ModelKind::Equivalent => {
                "identified equivalent-force model of the coefficient file (the polynomial in x, v, a, or the memory model: exact quasi-static force plus an identified remainder with filtered velocities)"
            }
            ModelKind::LumpedMass => "lumped-mass cable dynamics of every line",
            ModelKind::QuasiStatic => "elastic catenary with seabed contact at the offset, no dynamics",
        }
    }
}

/// The motion inputs, in the order of the run state's `inputs`: `x, v, a` (value references
/// 0, 1, 2), then `y, psi, vy, r, ay, r_dot` (12 to 17).
pub const MOTION_INPUTS: [(u32, &str, &str); 9] = [
    (VR_X, "x", "m"),
    (VR_V, "v", "m/s"),
    (VR_A, "a", "m/s2"),
    (VR_Y, "y", "m"),
    (VR_PSI, "psi", "rad"),
    (VR_VY, "vy", "m/s"),
    (VR_R, "r", "rad/s"),
    (VR_AY, "ay", "m/s2"),
    (VR_R_DOT, "r_dot", "rad/s2"),
];

/// A Real variable as seen through `fmi2GetReal` / `fmi2SetReal`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RealVar {
    /// Motion input `k` of [`MOTION_INPUTS`].
    Input(usize),
    Fx,
    Fy,
    Fz,
    Mz,
    /// The acceleration used for degree of freedom `k` (0 surge, 1 sway, 2 yaw).
    AccelUsed(usize),
    RangeRatio,
    /// Coefficient `i` of the coefficient file.
    Coefficient(usize),
    /// Line `i`'s fairlead tension.
    Tension(usize),
}

impl RealVar {
    /// The variable of a value reference, given the numbers of coefficients and lines.
    pub fn from_vr(vr: u32, n_coefficients: usize, n_lines: usize) -> Option<RealVar> {
        if let Some(k) = MOTION_INPUTS.iter().position(|(r, _, _)| *r == vr) {
            return Some(RealVar::Input(k));
        }
        match vr {
            VR_FX => Some(RealVar::Fx),
            VR_FY => Some(RealVar::Fy),
            VR_FZ => Some(RealVar::Fz),
            VR_MZ => Some(RealVar::Mz),
            VR_A_USED => Some(RealVar::AccelUsed(0)),
            VR_AY_USED => Some(RealVar::AccelUsed(1)),
            VR_R_DOT_USED => Some(RealVar::AccelUsed(2)),
            VR_RANGE_RATIO => Some(RealVar::RangeRatio),
            _ if (VR_COEFFICIENT0..VR_TENSION0).contains(&vr)
                && ((vr - VR_COEFFICIENT0) as usize) < n_coefficients =>
            {
                Some(RealVar::Coefficient((vr - VR_COEFFICIENT0) as usize))
            }
            _ if vr >= VR_TENSION0 && ((vr - VR_TENSION0) as usize) < n_lines => {
                Some(RealVar::Tension((vr - VR_TENSION0) as usize))
            }
            _ => None,
        }
    }

    /// True for an output (not settable).
    pub fn is_output(self) -> bool {
        !matches!(self, RealVar::Input(_) | RealVar::Coefficient(_))
    }
}

/// The motion of the inputs' layout ([`MOTION_INPUTS`]).
pub fn motion_of(u: &[f64; 9]) -> VesselMotion {
    VesselMotion {
        pose: Pose {
            x: u[0],
            y: u[3],
            psi: u[4],
        },
        rate: PoseRate {
            vx: u[1],
            vy: u[5],
            r: u[6],
        },
        accel: PoseAccel {
            ax: u[2],
            ay: u[7],
            r_dot: u[8],
        },
    }
}

/// The inputs' layout of a motion (inverse of [`motion_of`]).
pub fn array_of(m: &VesselMotion) -> [f64; 9] {
    let (p, r, a) = (&m.pose, &m.rate, &m.accel);
    [p.x, r.vx, a.ax, p.y, p.psi, r.vy, r.r, a.ay, a.r_dot]
}

/// The surge part of a motion.
pub fn surge_of(m: &VesselMotion) -> Surge {
    Surge {
        x: m.pose.x,
        v: m.rate.vx,
        a: m.accel.ax,
    }
}

/// Output `var` of the loads `l`.
pub fn pick(var: RealVar, l: &crate::model::Loads) -> Result<f64, String> {
    Ok(match var {
        RealVar::Fx => l.fx,
        RealVar::Fy => l.fy,
        RealVar::Fz => l.fz,
        RealVar::Mz => l.mz,
        RealVar::Tension(i) => *l.tensions.get(i).ok_or_else(|| {
            format!(
                "the model gave {} tensions, line {} has none (internal error)",
                l.tensions.len(),
                i + 1
            )
        })?,
        _ => return Err(format!("{var:?} is not a load (internal error)")),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn all_kinds_listed_in_value_order() {
        let from_ints: Vec<ModelKind> = (-10..1000).filter_map(ModelKind::from_int).collect();
        assert_eq!(from_ints, ModelKind::ALL.to_vec());
        for (i, k) in ModelKind::ALL.iter().enumerate() {
            assert_eq!(k.to_int(), i as i32 + 1);
            assert_eq!(ModelKind::from_int(k.to_int()), Some(*k));
        }
    }
}
