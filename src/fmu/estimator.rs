//! Fairlead acceleration estimated from velocity samples, for hosts that give only `x` and `v`.
//!
//! The estimator is a backward difference of the velocity between the previous communication
//! point and now:
//!
//! `a_est(t_k) = (v(t_k) - v(t_{k-1})) / (t_k - t_{k-1})`
//!
//! This is the exact mean acceleration over the last step, i.e. the acceleration at the middle
//! of the last step: it lags the true acceleration by about `h/2` (for a harmonic of angular
//! frequency `w` a phase lag of `w h / 2` and an amplitude factor `sin(w h/2)/(w h/2)`). Before
//! the first step (no previous sample) it gives 0.

use serde::{Deserialize, Serialize};

/// Memory of the velocity estimator: the velocity at the last communication point.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct AccelerationEstimator {
    /// `(t, v)` at the previous communication point, `None` before the first step.
    last: Option<(f64, f64)>,
}

impl AccelerationEstimator {
    /// An estimator with no history (estimates 0 until the first step is recorded).
    pub fn new() -> Self {
        Self::default()
    }

    /// The estimate at time `t` for the velocity `v` now: the backward difference against the
    /// last recorded sample, or 0 without one (or when `t` is not after it).
    pub fn estimate(&self, t: f64, v: f64) -> f64 {
        match self.last {
            Some((tp, vp)) if t > tp => {
                let a = (v - vp) / (t - tp);
                if a.is_finite() {
                    a
                } else {
                    0.0
                }
            }
            _ => 0.0,
        }
    }

    /// `d estimate(t, v) / d v` [1/s]: `1 / (t - t_prev)`, 0 where [`estimate`] is 0 by
    /// default (no sample, `t` not after it, or a non-finite difference).
    ///
    /// [`estimate`]: AccelerationEstimator::estimate
    pub fn d_estimate_dv(&self, t: f64, v: f64) -> f64 {
        match self.last {
            Some((tp, vp)) if t > tp && ((v - vp) / (t - tp)).is_finite() => 1.0 / (t - tp),
            _ => 0.0,
        }
    }

    /// Record the sample `(t, v)` of a communication point (called at the start of each step).
    pub fn record(&mut self, t: f64, v: f64) {
        self.last = Some((t, v));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_step_is_zero_then_backward_difference() {
        let mut e = AccelerationEstimator::new();
        assert_eq!(e.estimate(0.0, 3.0), 0.0);
        e.record(0.0, 3.0);
        assert_eq!(e.estimate(0.0, 5.0), 0.0);
        assert!((e.estimate(0.5, 4.0) - 2.0).abs() < 1e-15);
    }

    #[test]
    fn lag_is_half_a_step_for_a_harmonic() {
        // v = sin(w t): the estimate at t equals the true acceleration at t - h/2 times
        // sin(w h/2)/(w h/2).
        let (w, h) = (2.0 * std::f64::consts::PI / 10.0, 0.1);
        let mut e = AccelerationEstimator::new();
        let t0 = 3.0;
        e.record(t0, (w * t0).sin());
        let t1 = t0 + h;
        let est = e.estimate(t1, (w * t1).sin());
        let mid = w * (w * (t1 - h / 2.0)).cos() * (w * h / 2.0).sin() / (w * h / 2.0);
        assert!((est - mid).abs() < 1e-12, "{est} {mid}");
    }
}
