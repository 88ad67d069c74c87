//! Do the columns of a motion agree with each other? A motion file gives `x`, `v` and
//! optionally `a` independently, and a file whose `v` is not the rate of its `x` (a `v` column
//! left at zero, a unit slip, a time shift) runs without complaint and gives forces for a
//! motion that does not exist. This check integrates `v` by the trapezoidal rule from the first
//! `x`,
//! `X_0 = x_0`, `X_{k+1} = X_k + (t_{k+1} - t_k) (v_k + v_{k+1}) / 2`,
//! and reports when `|X_k - x_k|` exceeds the tolerance
//! `0.01 (max x - min x) + 0.001 m` (1% of the record's range of `x` plus 1 mm); likewise `a`
//! against `v` (tolerance `0.01 (max v - min v) + 0.001 m/s`). The trapezoidal rule's own error
//! on a smooth motion is `h^2 / 12` times the range of the next derivative, bounded in time for
//! oscillations (for a sine of period `T` sampled at `h`, `(2 pi h / T)^2 / 12` of its
//! amplitude: 0.05% at `h = T / 50`), so the check does not fire on an honest, adequately
//! sampled record; a constant velocity bias `b` fires after `(0.01 range + 1 mm) / |b|`
//! seconds.
//!
//! The callers (the CLI's `simulate`, `predict`, `identify --data`) warn on standard error and go
//! on: the data are the user's.

use crate::io::motion::{estimate_acceleration, MotionSeries};
use std::fmt;

/// Relative part of the tolerance: this fraction of the range of the integrated-against column.
pub const RELATIVE_TOLERANCE: f64 = 0.01;
/// Absolute part of the tolerance [m for `x`, m/s for `v`].
pub const ABSOLUTE_TOLERANCE: f64 = 1e-3;

/// A column that departs from the integral of its rate beyond the tolerance.
#[derive(Clone, Debug, PartialEq)]
pub struct Disagreement {
    /// The column compared (`x` or `v`).
    pub column: &'static str,
    /// The rate integrated (`v` or `a`).
    pub rate: &'static str,
    /// Unit of the column (`m` or `m/s`).
    pub unit: &'static str,
    /// Time [s] of the first sample beyond the tolerance.
    pub first_time: f64,
    /// Time [s] of the largest departure.
    pub worst_time: f64,
    /// The largest departure `|integral - column|` [unit].
    pub worst: f64,
    /// The tolerance in use [unit].
    pub tolerance: f64,
}

impl fmt::Display for Disagreement {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "`{c}` and `{r}` disagree: integrating `{r}` (trapezoidal rule, from the first `{c}`) \
             departs from `{c}` by {w:.4} {u} at t = {wt} s (the largest; first beyond the \
             tolerance at t = {ft} s); tolerance {tol:.4} {u} = 1% of the range of `{c}` + {abs} {u}",
            c = self.column,
            r = self.rate,
            u = self.unit,
            w = self.worst,
            wt = self.worst_time,
            ft = self.first_time,
            tol = self.tolerance,
            abs = ABSOLUTE_TOLERANCE,
        )
    }
}

/// Compare `y` with the trapezoidal integral of `rate` from `y[0]`; `None` within tolerance.
fn compare(
    t: &[f64],
    y: &[f64],
    rate: &[f64],
    names: (&'static str, &'static str, &'static str),
) -> Option<Disagreement> {
    let n = t.len().min(y.len()).min(rate.len());
    if n < 2 {
        return None;
    }
    let (lo, hi) = y[..n]
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
    let tolerance = RELATIVE_TOLERANCE * (hi - lo) + ABSOLUTE_TOLERANCE;
    let mut integral = y[0];
    let mut first = None;
    let mut worst = (0.0, t[0]);
    for k in 1..n {
        integral += (t[k] - t[k - 1]) * 0.5 * (rate[k - 1] + rate[k]);
        let d = (integral - y[k]).abs();
        if d > tolerance && first.is_none() {
            first = Some(t[k]);
        }
        if d > worst.0 {
            worst = (d, t[k]);
        }
    }
    first.map(|first_time| Disagreement {
        column: names.0,
        rate: names.1,
        unit: names.2,
        first_time,
        worst_time: worst.1,
        worst: worst.0,
        tolerance,
    })
}

/// Check `x` against `v`, and `v` against `a` when `a` is given (see the module docs).
pub fn check(t: &[f64], x: &[f64], v: &[f64], a: Option<&[f64]>) -> Vec<Disagreement> {
    let mut out = Vec::new();
    out.extend(compare(t, x, v, ("x", "v", "m")));
    if let Some(a) = a {
        out.extend(compare(t, v, a, ("v", "a", "m/s")));
    }
    out
}

/// [`check`] of a motion read from a file. Its `a` is checked unless it is exactly the
/// estimate from `v` that the reader makes when the file has no `a` column
/// ([`estimate_acceleration`]): that one agrees with `v` by construction.
pub fn check_motion(m: &MotionSeries) -> Vec<Disagreement> {
    let estimated = m.a == estimate_acceleration(&m.t, &m.v);
    check(&m.t, &m.x, &m.v, (!estimated).then_some(&m.a[..]))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sine(n: usize, h: f64, bias: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
        let w = 2.0 * std::f64::consts::PI / 20.0;
        let t: Vec<f64> = (0..n).map(|i| i as f64 * h).collect();
        let x = t.iter().map(|t| 5.0 * (w * t).sin()).collect();
        let v = t.iter().map(|t| 5.0 * w * (w * t).cos() + bias).collect();
        let a = t.iter().map(|t| -5.0 * w * w * (w * t).sin()).collect();
        (t, x, v, a)
    }

    #[test]
    fn consistent_motion_passes() {
        // 50 samples per period, 50 periods: the trapezoidal error stays far below 1%.
        let (t, x, v, a) = sine(2500, 0.4, 0.0);
        assert!(check(&t, &x, &v, Some(&a)).is_empty());
    }

    #[test]
    fn velocity_bias_is_reported_with_time_and_size() {
        // Bias 0.01 m/s; tolerance 0.01 * 10 m + 1 mm = 0.101 m: first beyond it at 10.1 s.
        let (t, x, v, a) = sine(1001, 0.1, 0.01);
        let d = check(&t, &x, &v, Some(&a));
        assert_eq!(d.len(), 1, "{d:?}");
        assert_eq!((d[0].column, d[0].rate), ("x", "v"));
        assert!((d[0].tolerance - 0.101).abs() < 1e-3, "{}", d[0].tolerance);
        assert!((d[0].first_time - 10.1).abs() < 0.25, "{}", d[0].first_time);
        assert!((d[0].worst - 1.0).abs() < 0.01, "{}", d[0].worst);
        assert!((d[0].worst_time - 100.0).abs() < 1e-9);
        let s = d[0].to_string();
        assert!(
            s.contains("`x` and `v` disagree") && s.contains("t = 100 s"),
            "{s}"
        );
    }

    #[test]
    fn zero_velocity_with_moving_x_and_wrong_acceleration() {
        let t: Vec<f64> = (0..11).map(f64::from).collect();
        let x: Vec<f64> = t.iter().map(|t| 2.0 * t).collect();
        let v = vec![0.0; 11];
        let d = check(&t, &x, &v, None);
        assert_eq!(d.len(), 1);
        assert_eq!(d[0].worst, 20.0);
        let (t, x, v, mut a) = sine(1001, 0.1, 0.0);
        for a in &mut a {
            *a *= 2.0;
        }
        let d = check(&t, &x, &v, Some(&a));
        assert_eq!(d.len(), 1, "{d:?}");
        assert_eq!((d[0].column, d[0].rate, d[0].unit), ("v", "a", "m/s"));
    }

    #[test]
    fn estimated_acceleration_is_not_checked() {
        // A noisy v whose three-point derivative, integrated back, need not reproduce it.
        let t: Vec<f64> = (0..200).map(|i| i as f64 * 0.1).collect();
        let v: Vec<f64> = (0..200)
            .map(|i| if i % 2 == 0 { 1.0 } else { -1.0 })
            .collect();
        let mut x = vec![0.0; 200];
        for k in 1..200 {
            x[k] = x[k - 1] + 0.1 * 0.5 * (v[k - 1] + v[k]);
        }
        let a = estimate_acceleration(&t, &v);
        let m = MotionSeries {
            t,
            x,
            v,
            a,
            sway_yaw: None,
        };
        assert!(check_motion(&m).is_empty());
        let mut m2 = m.clone();
        m2.a = vec![0.0; 200];
        assert_eq!(check_motion(&m2).len(), 1);
    }
}
