//! Vessel accelerations estimated from velocity samples, for hosts that give only the pose and
//! its rates.
//!
//! The estimator is, for each degree of freedom (`vx`, `vy`, `r` to `ax`, `ay`, `r_dot`), a
//! backward difference of the velocity between the previous communication point and now:
//!
//! `a_est(t_k) = (v(t_k) - v(t_{k-1})) / (t_k - t_{k-1})`
//!
//! This is the exact mean acceleration over the last step, i.e. the acceleration at the middle
//! of the last step: it lags the true acceleration by about `h/2` (for a harmonic of angular
//! frequency `w` a phase lag of `w h / 2` and an amplitude factor `sin(w h/2)/(w h/2)`). Before
//! the first step (no previous sample) it gives 0.

use serde::{Deserialize, Serialize};

/// Memory of the velocity estimator: the velocities at the last communication point.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct AccelerationEstimator {
    /// `(t, [vx, vy, r])` at the previous communication point, `None` before the first step.
    last: Option<(f64, [f64; 3])>,
}

impl AccelerationEstimator {
    /// An estimator with no history (estimates 0 until the first step is recorded).
    pub fn new() -> Self {
        Self::default()
    }

    /// The estimates at time `t` for the velocities `v` (`vx`, `vy`, `r`) now: the backward
    /// differences against the last recorded sample, each 0 without one (or when `t` is not
    /// after it, or where the difference is not finite).
    pub fn estimate(&self, t: f64, v: [f64; 3]) -> [f64; 3] {
        match self.last {
            Some((tp, vp)) if t > tp => {
                let mut a = [0.0; 3];
                for k in 0..3 {
                    let d = (v[k] - vp[k]) / (t - tp);
                    a[k] = if d.is_finite() { d } else { 0.0 };
                }
                a
            }
            _ => [0.0; 3],
        }
    }

    /// `d estimate(t, v)_k / d v_k` [1/s] for each degree of freedom: `1 / (t - t_prev)`, 0
    /// where [`estimate`] is 0 by default (no sample, `t` not after it, or a non-finite
    /// difference).
    ///
    /// [`estimate`]: AccelerationEstimator::estimate
    pub fn d_estimate_dv(&self, t: f64, v: [f64; 3]) -> [f64; 3] {
        match self.last {
            Some((tp, vp)) if t > tp => {
                let mut d = [0.0; 3];
                for k in 0..3 {
                    if ((v[k] - vp[k]) / (t - tp)).is_finite() {
                        d[k] = 1.0 / (t - tp);
                    }
                }
                d
            }
            _ => [0.0; 3],
        }
    }

    /// Record the sample `(t, v)` of a communication point (called at the start of each step).
    pub fn record(&mut self, t: f64, v: [f64; 3]) {
        self.last = Some((t, v));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_step_is_zero_then_backward_difference() {
        let mut e = AccelerationEstimator::new();
        assert_eq!(e.estimate(0.0, [3.0, 1.0, 0.1]), [0.0; 3]);
        e.record(0.0, [3.0, 1.0, 0.1]);
        assert_eq!(e.estimate(0.0, [5.0, 2.0, 0.2]), [0.0; 3]);
        let a = e.estimate(0.5, [4.0, 0.0, 0.3]);
        assert!((a[0] - 2.0).abs() < 1e-15);
        assert!((a[1] + 2.0).abs() < 1e-15);
        assert!((a[2] - 0.4).abs() < 1e-15);
    }

    #[test]
    fn lag_is_half_a_step_for_a_harmonic() {
        // v = sin(w t): the estimate at t equals the true acceleration at t - h/2 times
        // sin(w h/2)/(w h/2).
        let (w, h) = (2.0 * std::f64::consts::PI / 10.0, 0.1);
        let mut e = AccelerationEstimator::new();
        let t0 = 3.0;
        e.record(t0, [(w * t0).sin(); 3]);
        let t1 = t0 + h;
        let est = e.estimate(t1, [(w * t1).sin(); 3])[2];
        let mid = w * (w * (t1 - h / 2.0)).cos() * (w * h / 2.0).sin() / (w * h / 2.0);
        assert!((est - mid).abs() < 1e-12, "{est} {mid}");
    }
}
