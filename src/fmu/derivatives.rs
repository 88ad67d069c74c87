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
//! The model is driven with `(x, v, a_used)`: `a_used = a` when `use_acceleration_input` is
//! true (`d a_used/da = 1`, `d a_used/dv = 0`); when false, the backward difference
//! `a_used = (v - v_prev) / (t - t_prev)` of [`super::estimator`] (`d a_used/dv =
//! 1 / (t - t_prev)`, 0 before the first step, `d a_used/da = 0`: `a` is ignored). So
//! `dFx = dFx/dx dx + dFx/dv dv + dFx/da_used (d a_used/dv dv + d a_used/da da)`.
//!
//! `range_ratio = max_u |u| / b_u` over `u = x, v, a_used`: its derivative is that of the
//! largest term, `sign(u) / b_u du` (the first of equal largest terms; 0 where the ratio is 0
//! or no bounds are known). It is not differentiable where two terms tie or `u = 0`.
//!
//! The tables [`KNOWNS`] and [`UNKNOWNS`] are the whole mapping: a new input is a row of
//! `KNOWNS` (its motion column), a new output a row of `UNKNOWNS` (its Jacobian row).

use super::variables::{VR_A, VR_A_USED, VR_FX, VR_RANGE_RATIO, VR_V, VR_X};
use crate::model::jacobian::{Input, Jacobian, Output};
use crate::model::Surge;

/// What a known (input) value reference drives.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Known {
    /// A motion component fed to the model directly.
    Motion(Input),
    /// The acceleration input `a`, fed through `a_used` (module docs).
    Acceleration,
}

/// What an unknown (output) value reference is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Unknown {
    /// A row of the model's Jacobian.
    Load(Output),
    /// `a_used`.
    AUsed,
    /// `range_ratio`.
    RangeRatio,
}

/// The inputs of the FMU's `ModelStructure`: value reference and what it drives. The
/// velocity `v` is the column `vx`, and (through the estimator) feeds `a_used`.
pub const KNOWNS: [(u32, Known); 3] = [
    (VR_X, Known::Motion(Input::X)),
    (VR_V, Known::Motion(Input::Vx)),
    (VR_A, Known::Acceleration),
];

/// The outputs of the FMU's `ModelStructure`.
pub const UNKNOWNS: [(u32, Unknown); 3] = [
    (VR_FX, Unknown::Load(Output::Fx)),
    (VR_A_USED, Unknown::AUsed),
    (VR_RANGE_RATIO, Unknown::RangeRatio),
];

/// The operating point of a directional derivative.
pub struct Point<'a> {
    /// The model's Jacobian at [`Point::now`].
    pub jacobian: &'a Jacobian,
    /// The kinematics the outputs are computed from: `x`, `v`, `a_used`.
    pub now: Surge,
    /// `d a_used / d v` [1/s] and `d a_used / d a` [-] (module docs).
    pub a_used_partials: [f64; 2],
    /// The identified bounds of `range_ratio` (`None`: unknown, the ratio is 0).
    pub bounds: Option<[f64; 3]>,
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

fn unknown(vr: u32) -> Result<Unknown, String> {
    UNKNOWNS
        .iter()
        .find(|(v, _)| *v == vr)
        .map(|(_, u)| *u)
        .ok_or_else(|| {
            let list: Vec<String> = UNKNOWNS.iter().map(|(v, _)| v.to_string()).collect();
            format!(
                "value reference {vr} is not an output of this FMU's ModelStructure (the \
                 unknowns are the outputs {})",
                list.join(", ")
            )
        })
}

/// Check every reference (before anything is computed: a refused call computes nothing).
pub fn check(unknowns: &[u32], knowns: &[u32]) -> Result<(), String> {
    unknowns
        .iter()
        .try_for_each(|vr| unknown(*vr).map(|_| ()))?;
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
    check(unknowns, knowns)?;
    // The seed as a motion change: dx, dv, da_used (the model's columns x, vx, ax).
    let mut dm = [0.0f64; 9];
    let [da_dv, da_da] = p.a_used_partials;
    for (vr, d) in knowns.iter().zip(dv_known) {
        match known(*vr)? {
            Known::Motion(q) => {
                dm[q.index()] += d;
                if q == Input::Vx {
                    dm[Input::Ax.index()] += da_dv * d;
                }
            }
            Known::Acceleration => dm[Input::Ax.index()] += da_da * d,
        }
    }
    let u = [p.now.x, p.now.v, p.now.a];
    let du = [
        dm[Input::X.index()],
        dm[Input::Vx.index()],
        dm[Input::Ax.index()],
    ];
    for (vr, out) in unknowns.iter().zip(dv_unknown.iter_mut()) {
        *out = match unknown(*vr)? {
            Unknown::Load(o) => Input::ALL
                .iter()
                .map(|q| p.jacobian.get(o, *q) * dm[q.index()])
                .sum(),
            Unknown::AUsed => du[2],
            Unknown::RangeRatio => range_ratio_derivative(u, du, p.bounds),
        };
    }
    Ok(())
}

/// The derivative of `max_k |u_k| / b_k` (zero bounds skipped) along `du` (module docs).
fn range_ratio_derivative(u: [f64; 3], du: [f64; 3], bounds: Option<[f64; 3]>) -> f64 {
    let Some(b) = bounds else { return 0.0 };
    let mut best: Option<(f64, usize)> = None;
    for k in 0..3 {
        if b[k] > 0.0 {
            let r = u[k].abs() / b[k];
            if best.is_none_or(|(m, _)| r > m) {
                best = Some((r, k));
            }
        }
    }
    match best {
        Some((r, k)) if r > 0.0 => u[k].signum() / b[k] * du[k],
        _ => 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_and_chain() {
        let j = Jacobian::surge(0, -10.0, -2.0, -0.5);
        let p = Point {
            jacobian: &j,
            now: Surge {
                x: 1.0,
                v: -3.0,
                a: 0.5,
            },
            a_used_partials: [4.0, 0.0],
            bounds: Some([2.0, 1.0, 10.0]),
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
        assert!(check(&[VR_X], &[VR_X])
            .unwrap_err()
            .contains("not an output"));
        assert!(check(&[VR_FX], &[VR_FX])
            .unwrap_err()
            .contains("not an input"));
        assert!(check(&[VR_FX], &[99]).is_err());
    }
}
