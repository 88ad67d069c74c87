//! The filter bank of the memory model: `m` first-order low-pass filters of the fairlead
//! velocity, `dz_k/dt = (v - z_k) / tau_k` (`z_k` [m/s], `tau_k` [s] > 0).
//!
//! Exact step: over a step of length `h` [s] the fairlead follows the constant-acceleration
//! path of [`crate::model::Surge::extrapolate`], `v(s) = v0 + a0 s`, for which the filter ODE
//! has the closed-form solution
//! `z(h) = e z0 + (1 - e)(v0 - a0 tau) + a0 h`, `e = exp(-h / tau)`.
//! It is exact for any `h > 0` (two steps of `h/2` along the same path equal one step of `h`
//! to rounding), so the model's response does not depend on the host's step.

use crate::model::ModelError;
use serde::{Deserialize, Serialize};

/// Largest number of filters of a bank.
pub const MAX_FILTERS: usize = 8;

/// The time constants of the bank [s] (validated: finite, > 0, distinct).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FilterBank {
    taus: Vec<f64>,
}

impl FilterBank {
    /// A bank with time constants `taus` [s]; refused unless each is finite and > 0 and no two
    /// are equal.
    pub fn new(taus: Vec<f64>) -> Result<FilterBank, String> {
        if taus.len() > MAX_FILTERS {
            return Err(format!(
                "{} filters; at most {MAX_FILTERS} are supported",
                taus.len()
            ));
        }
        for (k, &t) in taus.iter().enumerate() {
            if !(t.is_finite() && t > 0.0) {
                return Err(format!(
                    "time constant {} must be finite and > 0, got {t}",
                    k + 1
                ));
            }
            if taus[..k].contains(&t) {
                return Err(format!("time constant {t} s appears twice"));
            }
        }
        Ok(FilterBank { taus })
    }

    /// The time constants [s].
    pub fn taus(&self) -> &[f64] {
        &self.taus
    }

    /// Number of filters `m`.
    pub fn len(&self) -> usize {
        self.taus.len()
    }

    /// True without filters.
    pub fn is_empty(&self) -> bool {
        self.taus.is_empty()
    }

    /// Advance the states `z` (length [`FilterBank::len`]) over `h` [s] with the fairlead
    /// velocity `v0 + a0 s` (module docs).
    pub fn step(&self, z: &mut [f64], v0: f64, a0: f64, h: f64) {
        for (zk, &tau) in z.iter_mut().zip(&self.taus) {
            *zk = step_one(*zk, tau, v0, a0, h);
        }
    }

    /// The decay factors `exp(-h / tau_k)` of a step of `h` [s] (the first [`FilterBank::len`]
    /// entries), to step several inputs through the same `h` with [`FilterBank::step_with`].
    pub fn decays(&self, h: f64) -> [f64; MAX_FILTERS] {
        let mut e = [0.0; MAX_FILTERS];
        for (ek, &tau) in e.iter_mut().zip(&self.taus) {
            *ek = (-h / tau).exp();
        }
        e
    }

    /// [`FilterBank::step`] with the decays of [`FilterBank::decays`] for the same `h`
    /// (bit-identical to it).
    pub fn step_with(&self, z: &mut [f64], v0: f64, a0: f64, h: f64, decays: &[f64]) {
        for ((zk, &tau), &e) in z.iter_mut().zip(&self.taus).zip(decays) {
            *zk = step_decayed(*zk, e, tau, v0, a0, h);
        }
    }
}

/// One filter's exact step (module docs).
#[inline]
pub fn step_one(z0: f64, tau: f64, v0: f64, a0: f64, h: f64) -> f64 {
    step_decayed(z0, (-h / tau).exp(), tau, v0, a0, h)
}

/// [`step_one`] with `e = exp(-h / tau)` given.
#[inline(always)]
pub(crate) fn step_decayed(z0: f64, e: f64, tau: f64, v0: f64, a0: f64, h: f64) -> f64 {
    e * z0 + (1.0 - e) * (v0 - a0 * tau) + a0 * h
}

/// The filter output at every sample of a record (`t` [s], velocity `v` [m/s], acceleration
/// `a` [m/s2]): `z_0 = v_0`, then the exact step from sample `i` over `t[i+1] - t[i]` with
/// `v_i`, `a_i` held as the model's host does ([`crate::model::host::run_samples`]).
pub fn filter_record(tau: f64, t: &[f64], v: &[f64], a: &[f64]) -> Vec<f64> {
    let mut out = Vec::with_capacity(t.len());
    if t.is_empty() {
        return out;
    }
    let mut z = v[0];
    out.push(z);
    for i in 0..t.len() - 1 {
        z = step_one(z, tau, v[i], a[i], t[i + 1] - t[i]);
        out.push(z);
    }
    out
}

/// Restore the filter states `z` of the model `what` from `state` (written by its
/// `save_state`, i.e. `z` itself): the same length and every value finite, or an error and `z`
/// unchanged.
pub fn restore_states(what: &str, z: &mut [f64], state: &[f64]) -> Result<(), ModelError> {
    if state.len() != z.len() {
        return Err(ModelError::InvalidInput(format!(
            "the {what} has {} filter states, got {} values",
            z.len(),
            state.len()
        )));
    }
    if let Some(k) = state.iter().position(|v| !v.is_finite()) {
        return Err(ModelError::InvalidInput(format!(
            "filter state z{} is not finite ({})",
            k + 1,
            state[k]
        )));
    }
    z.copy_from_slice(state);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn half_steps_equal_one_step() {
        // Along v(s) = v0 + a0 s, the state after h/2 then h/2 (the second half starting at
        // v0 + a0 h/2) equals the state after h.
        for &(tau, v0, a0, h, z0) in &[
            (0.3, 0.4, -0.2, 0.05, 0.1),
            (10.0, -1.2, 0.7, 3.0, 0.5),
            (1.5, 0.0, 1.0, 0.001, -0.3),
            (0.6, 2.0, -3.0, 7.0, 1.0),
        ] {
            let one = step_one(z0, tau, v0, a0, h);
            let half = step_one(z0, tau, v0, a0, h / 2.0);
            let two = step_one(half, tau, v0 + a0 * h / 2.0, a0, h / 2.0);
            assert!(
                (one - two).abs() <= 1e-12 * (1.0 + one.abs()),
                "{one} {two}"
            );
        }
    }

    #[test]
    fn step_with_decays_is_bit_identical() {
        let bank = FilterBank::new(vec![0.3, 1.0, 6.0]).unwrap();
        for &(v0, a0, h) in &[(0.4, -0.2, 0.05), (-1.2, 0.7, 3.0), (2.0, -3.0, 7.0)] {
            let mut a = [0.1, -0.5, 0.9];
            let mut b = a;
            bank.step(&mut a, v0, a0, h);
            bank.step_with(&mut b, v0, a0, h, &bank.decays(h));
            assert_eq!(a.map(f64::to_bits), b.map(f64::to_bits));
        }
    }

    #[test]
    fn steady_ramp_lags_by_tau() {
        // Under constant a, z tends to v - a tau.
        let z = step_one(0.0, 2.0, 1.0, 0.5, 200.0);
        assert!((z - (1.0 + 0.5 * 200.0 - 0.5 * 2.0)).abs() < 1e-9);
        assert!(FilterBank::new(vec![1.0, 1.0]).is_err());
        assert!(FilterBank::new(vec![0.0]).is_err());
        assert!(FilterBank::new(vec![f64::NAN]).is_err());
    }
}
