//! `fmi2GetDirectionalDerivative` of the Mooring FMU: the value references of the
//! `ModelStructure` mapped onto the force model's [`Jacobian`], and the chain through
//! `a_used`.
//!
//! The derivative is taken at the kinematics the outputs are computed from now
//! ([`Point::now`]; after a step and until the master sets an input these are the held
//! end-of-step kinematics, so it is the derivative the outputs have once the inputs are set
//! there), with the model's state (filter states, line nodes) held: the derivative of the
//! outputs at this instant, what a master needs for the algebraic loop of the acceleration
//! feedthrough.
//!
//! The model is driven with the motion `(x, v, a_used, y, psi, vy, r, ay_used, r_dot_used)`.
//! Each acceleration it uses is the input when `use_acceleration_input` is true
//! (`d a_used/da = 1`, `d a_used/dv = 0`), or when false the backward difference of its
//! velocity of [`super::estimator`] (`d a_used/dv = 1 / (t - t_prev)`, 0 before the first
//! step, `d a_used/da = 0`: the acceleration input is ignored); the same for sway (`vy`, `ay`)
//! and yaw (`r`, `r_dot`). So, per degree of freedom,
//! `dF = dF/dq dq + dF/dv dv + dF/da_used (d a_used/dv dv + d a_used/da da)`.
//!
//! `range_ratio`'s derivative is its gradient with respect to the nine motion columns
//! ([`super::range`]) applied to the seed's change of the motion.
//!
//! The tables [`KNOWNS`] and [`UNKNOWNS`] (and the tension outputs from [`VR_TENSION0`]) are
//! the whole mapping: a new input is a row of `KNOWNS` (its motion column), a new output a row
//! of `UNKNOWNS` (its Jacobian row).

use super::variables::{
    VR_A, VR_AY, VR_AY_USED, VR_A_USED, VR_FX, VR_FY, VR_FZ, VR_MZ, VR_PSI, VR_R, VR_RANGE_RATIO,
    VR_R_DOT, VR_R_DOT_USED, VR_TENSION0, VR_V, VR_VY, VR_X, VR_Y,
};
use crate::model::jacobian::{Input, Jacobian, Output};
use crate::physics::kinematics::VesselMotion;

/// A degree of freedom's velocity column, acceleration column: surge, sway, yaw.
const DOF: [(Input, Input); 3] = [
    (Input::Vx, Input::Ax),
    (Input::Vy, Input::Ay),
    (Input::R, Input::RDot),
];

/// What a known (input) value reference drives.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Known {
    /// A pose or velocity component fed to the model directly (a velocity also feeds its
    /// estimated acceleration, module docs).
    Motion(Input),
    /// The acceleration input of degree of freedom `k` (0 surge, 1 sway, 2 yaw), fed through
    /// its `*_used` acceleration (module docs).
    Acceleration(usize),
}

/// What an unknown (output) value reference is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Unknown {
    /// A row of the model's Jacobian.
    Load(Output),
    /// `a_used`, `ay_used`, `r_dot_used` (degree of freedom 0, 1, 2).
    AccelerationUsed(usize),
    /// `range_ratio`.
    RangeRatio,
}

/// The inputs of the FMU's `ModelStructure`: value reference and what it drives. The surge
/// velocity `v` is the column `vx`, `a` the surge acceleration.
pub const KNOWNS: [(u32, Known); 9] = [
    (VR_X, Known::Motion(Input::X)),
    (VR_V, Known::Motion(Input::Vx)),
    (VR_A, Known::Acceleration(0)),
    (VR_Y, Known::Motion(Input::Y)),
    (VR_PSI, Known::Motion(Input::Psi)),
    (VR_VY, Known::Motion(Input::Vy)),
    (VR_R, Known::Motion(Input::R)),
    (VR_AY, Known::Acceleration(1)),
    (VR_R_DOT, Known::Acceleration(2)),
];

/// The outputs of the FMU's `ModelStructure` but the line tensions (`T_<line i>` is
/// `VR_TENSION0 + i`, the row `Tension(i)`).
pub const UNKNOWNS: [(u32, Unknown); 8] = [
    (VR_FX, Unknown::Load(Output::Fx)),
    (VR_FY, Unknown::Load(Output::Fy)),
    (VR_FZ, Unknown::Load(Output::Fz)),
    (VR_MZ, Unknown::Load(Output::Mz)),
    (VR_A_USED, Unknown::AccelerationUsed(0)),
    (VR_AY_USED, Unknown::AccelerationUsed(1)),
    (VR_R_DOT_USED, Unknown::AccelerationUsed(2)),
    (VR_RANGE_RATIO, Unknown::RangeRatio),
];

/// The operating point of a directional derivative.
pub struct Point<'a> {
    /// The model's Jacobian at [`Point::now`] (one tension row per line).
    pub jacobian: &'a Jacobian,
    /// The motion the outputs are computed from (accelerations: the `*_used` ones).
    pub now: VesselMotion,
    /// Per degree of freedom, `d a_used / d v` [1/s] and `d a_used / d a` [-] (module docs).
    pub a_used_partials: [[f64; 2]; 3],
    /// The gradient of `range_ratio` with respect to the nine motion columns
    /// ([`Input::ALL`] order, [`super::range`]).
    pub range_gradient: [f64; 9],
}

fn known(vr: u32) -> Result<Known, String> {
    KNOWNS
        .iter()
        .find(|(v, _)| *v == vr)
        .map(|(_, k)| *k)
        .ok_or_else(|| {
            let list: Vec<String> = KNOWNS.iter().map(|(v, _)| v.to_string()).collect();
            format!(
                "value reference {vr} is not an input of this FMU's ModelStructure (the knowns \
                 are the inputs {})",
                list.join(", ")
            )
        })
}

fn unknown(vr: u32, lines: usize) -> Result<Unknown, String> {
    if vr >= VR_TENSION0 && ((vr - VR_TENSION0) as usize) < lines {
        return Ok(Unknown::Load(Output::Tension((vr - VR_TENSION0) as usize)));
    }
    UNKNOWNS
        .iter()
        .find(|(v, _)| *v == vr)
        .map(|(_, u)| *u)
        .ok_or_else(|| {
            let list: Vec<String> = UNKNOWNS.iter().map(|(v, _)| v.to_string()).collect();
            let tensions = if lines > 0 {
                format!(
                    " and the tensions {}..={}",
                    VR_TENSION0,
                    VR_TENSION0 + lines as u32 - 1
                )
            } else {
                String::new()
            };
            format!(
                "value reference {vr} is not an output of this FMU's ModelStructure (the \
                 unknowns are the outputs {}{tensions})",
                list.join(", ")
            )
        })
}

/// Check every reference (before anything is computed: a refused call computes nothing) of an
/// FMU with `lines` lines.
pub fn check(unknowns: &[u32], knowns: &[u32], lines: usize) -> Result<(), String> {
    unknowns
        .iter()
        .try_for_each(|vr| unknown(*vr, lines).map(|_| ()))?;
    knowns.iter().try_for_each(|vr| known(*vr).map(|_| ()))
}

/// `dv_unknown = d unknowns / d knowns . dv_known` at `p` (module docs); the references are
/// checked by [`check`] again here.
pub fn directional_derivative(
    p: &Point,
    unknowns: &[u32],
    knowns: &[u32],
    dv_known: &[f64],
    dv_unknown: &mut [f64],
) -> Result<(), String> {
    let lines = p.jacobian.lines();
    check(unknowns, knowns, lines)?;
    // The seed as a change of the motion the model is driven with (its nine columns).
    let mut dm = [0.0f64; 9];
    for (vr, d) in knowns.iter().zip(dv_known) {
        match known(*vr)? {
            Known::Motion(q) => {
                dm[q.index()] += d;
                if let Some(k) = DOF.iter().position(|(v, _)| *v == q) {
                    dm[DOF[k].1.index()] += p.a_used_partials[k][0] * d;
                }
            }
            Known::Acceleration(k) => dm[DOF[k].1.index()] += p.a_used_partials[k][1] * d,
        }
    }
    for (vr, out) in unknowns.iter().zip(dv_unknown.iter_mut()) {
        *out = match unknown(*vr, lines)? {
            Unknown::Load(o) => Input::ALL
                .iter()
                .map(|q| p.jacobian.get(o, *q) * dm[q.index()])
                .sum(),
            Unknown::AccelerationUsed(k) => dm[DOF[k].1.index()],
            Unknown::RangeRatio => p.range_gradient.iter().zip(&dm).map(|(g, d)| g * d).sum(),
        };
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_and_chain() {
        let j = Jacobian::surge(0, -10.0, -2.0, -0.5);
        let p = Point {
            jacobian: &j,
            now: VesselMotion::surge(1.0, -3.0, 0.5),
            a_used_partials: [[4.0, 0.0], [4.0, 0.0], [4.0, 0.0]],
            range_gradient: crate::fmu::range::surge_gradient(
                Some([2.0, 1.0, 10.0]),
                &VesselMotion::surge(1.0, -3.0, 0.5),
            ),
        };
        let mut out = [0.0; 3];
        let (u, k) = ([VR_FX, VR_A_USED, VR_RANGE_RATIO], [VR_X, VR_V, VR_A]);
        directional_derivative(&p, &u, &k, &[1.0, 0.0, 0.0], &mut out).unwrap();
        assert_eq!(
            out,
            [-10.0, 0.0, 0.0],
            "x: range_ratio is led by |v| / 1 = 3"
        );
        directional_derivative(&p, &u, &k, &[0.0, 1.0, 0.0], &mut out).unwrap();
        assert_eq!(
            out,
            [-2.0 - 0.5 * 4.0, 4.0, -1.0],
            "v, through the estimator"
        );
        directional_derivative(&p, &u, &k, &[0.0, 0.0, 1.0], &mut out).unwrap();
        assert_eq!(out, [0.0, 0.0, 0.0], "a is ignored by the estimator");
        // Sway and yaw: their velocities feed their own used accelerations only.
        let (u, k) = ([VR_AY_USED, VR_R_DOT_USED, VR_A_USED], [VR_VY, VR_R, VR_AY]);
        directional_derivative(&p, &u, &k, &[1.0, 0.0, 0.0], &mut out).unwrap();
        assert_eq!(out, [4.0, 0.0, 0.0]);
        directional_derivative(&p, &u, &k, &[0.0, 1.0, 1.0], &mut out).unwrap();
        assert_eq!(out, [0.0, 4.0, 0.0]);
        assert!(check(&[VR_X], &[VR_X], 0)
            .unwrap_err()
            .contains("not an output"));
        assert!(check(&[VR_FX], &[VR_FX], 0)
            .unwrap_err()
            .contains("not an input"));
        assert!(check(&[VR_FX], &[99], 0).is_err());
        assert!(check(&[VR_TENSION0 + 2], &[VR_X], 3).is_ok());
        assert!(check(&[VR_TENSION0 + 3], &[VR_X], 3)
            .unwrap_err()
            .contains("tensions 1000..=1002"));
    }

    #[test]
    fn a_tension_row_takes_every_column() {
        let mut j = Jacobian::zeros(2);
        for (c, q) in Input::ALL.iter().enumerate() {
            j.set(Output::Tension(1), *q, (c + 1) as f64);
        }
        let p = Point {
            jacobian: &j,
            now: VesselMotion::default(),
            a_used_partials: [[0.0, 1.0]; 3],
            range_gradient: [0.0; 9],
        };
        let knowns: Vec<u32> = KNOWNS.iter().map(|(v, _)| *v).collect();
        let mut out = [0.0];
        for (i, vr) in knowns.iter().enumerate() {
            let mut seed = vec![0.0; 9];
            seed[i] = 1.0;
            directional_derivative(&p, &[VR_TENSION0 + 1], &knowns, &seed, &mut out).unwrap();
            let Known::Motion(q) = KNOWNS[i].1 else {
                let k = match KNOWNS[i].1 {
                    Known::Acceleration(k) => k,
                    Known::Motion(_) => unreachable!(),
                };
                assert_eq!(out[0], (DOF[k].1.index() + 1) as f64, "vr {vr}");
                continue;
            };
            assert_eq!(out[0], (q.index() + 1) as f64, "vr {vr}");
        }
    }
}
