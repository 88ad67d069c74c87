//! Fairlead surge excitation signals with exact analytic velocity and acceleration.
//!
//! A [`Signal`] is a sum of [`Component`]s (sinusoids and Schroeder multisines, docs/method.md's
//! "Excitation") multiplied by a smooth ramp-in window `w(t)`:
//!
//! * `x(t) = w(t) y(t)`, `v = w' y + w y'`, `a = w'' y + 2 w' y' + w y''` (product rule, exact),
//! * `w(t) = 10 s^3 - 15 s^4 + 6 s^5` with `s = t / ramp` clamped to `[0, 1]` (the C2 "smootherstep":
//!   `w`, `w'` and `w''` are continuous and vanish at `t = 0`, so the fairlead starts at rest at
//!   its mean position with zero acceleration; `w = 1` from `t = ramp` on).
//!
//! A multisine `sum_k A cos(theta_k)`, `theta_k = 2 pi f_k t + phi_k`, is evaluated without one
//! `sin_cos` per harmonic: its phase is quadratic in `k` (`f_k` linear, `phi_k` the Schroeder
//! phase `-pi k (k-1) / N`), so `theta_{k+1} - theta_k = 2 pi (df t - k / N)` and the second
//! difference is the constant `-2 pi / N`. The phasor `z_k = e^{i theta_k}` then follows by two
//! complex products per harmonic, `z_{k+1} = z_k r_k`, `r_{k+1} = r_k e^{-2 pi i / N}`, restarted
//! from exact `sin_cos` every [`PHASOR_BLOCK`] harmonics so that the rounding stays below that
//! of the phases `theta_k` themselves (the time-stepping models evaluate the motion at every sub-step, and
//! one `sin_cos` per harmonic was half the cost of an identification).
//!
//! Lengths in m, times in s, frequencies in Hz. The type is serde-serialisable so that it can be
//! recorded in a coefficient file.

use crate::io::number::Num;
use crate::model::Surge;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Number of harmonics of docs/method.md's identification multisine.
pub const MULTISINE_HARMONICS: usize = 161;
/// Lowest frequency of the identification multisine [Hz].
pub const MULTISINE_F0: f64 = 0.05;
/// Harmonic spacing of the identification multisine [Hz] (period 800 s).
pub const MULTISINE_DF: f64 = 0.00125;
/// Default peak of the identification multisine [m] (docs/method.md).
pub const DEFAULT_MULTISINE_PEAK: f64 = 3.0;

/// One additive part of a signal.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Component {
    /// `amplitude sin(2 pi t / period + phase)`: the slow drift, or any tone.
    Sine {
        /// Period [s] (> 0).
        period: f64,
        /// Amplitude [m].
        amplitude: f64,
        /// Phase [rad].
        #[serde(default)]
        phase: f64,
    },
    /// A flat-spectrum multisine with Schroeder phases.
    Multisine(Multisine),
}

/// `sum_{k=1..harmonics} amplitude cos(2 pi f_k t + phi_k)`, `f_k = f0 + (k-1) df`,
/// `phi_k = -pi k (k-1) / harmonics` (Schroeder phases, docs/method.md).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Multisine {
    /// Number of harmonics.
    pub harmonics: usize,
    /// Frequency of the first harmonic [Hz].
    pub f0: f64,
    /// Harmonic spacing [Hz]; the signal repeats every `1 / df` s when `f0 / df` is an integer.
    pub df: f64,
    /// Amplitude of each harmonic [m].
    pub amplitude: f64,
}

impl Multisine {
    /// The identification multisine of docs/method.md (161 harmonics, 0.05-0.25 Hz, 0.00125 Hz
    /// apart, period 800 s) with amplitude `amplitude` [m] per harmonic.
    pub fn schroeder(amplitude: f64) -> Multisine {
        Multisine {
            harmonics: MULTISINE_HARMONICS,
            f0: MULTISINE_F0,
            df: MULTISINE_DF,
            amplitude,
        }
    }

    /// The identification multisine scaled so that its largest excursion `max |x|` over one
    /// period is `peak` [m]. The peak of the unit-amplitude sum is found numerically
    /// ([`Multisine::unit_peak`]), not assumed.
    pub fn with_peak(peak: f64) -> Multisine {
        let unit = Multisine::schroeder(1.0);
        Multisine::schroeder(peak / unit.unit_peak())
    }

    /// The identification multisine with RMS value `rms` [m]: each harmonic has amplitude
    /// `rms / sqrt(harmonics / 2)` (exact for distinct frequencies over one period).
    pub fn with_rms(rms: f64) -> Multisine {
        Multisine::schroeder(rms / (MULTISINE_HARMONICS as f64 / 2.0).sqrt())
    }

    /// Frequency of harmonic `k` (1-based) [Hz].
    pub fn frequency(&self, k: usize) -> f64 {
        self.f0 + (k as f64 - 1.0) * self.df
    }

    /// Schroeder phase of harmonic `k` (1-based) [rad].
    pub fn phase(&self, k: usize) -> f64 {
        let kf = k as f64;
        -PI * kf * (kf - 1.0) / self.harmonics as f64
    }

    /// Period [s]: `1 / df`.
    pub fn period(&self) -> f64 {
        1.0 / self.df
    }

    /// RMS value over one period [m].
    pub fn rms(&self) -> f64 {
        self.amplitude.abs() * (self.harmonics as f64 / 2.0).sqrt()
    }

    /// `max |x(t)| / amplitude` over one period, i.e. the peak of the sum with unit harmonic
    /// amplitude: sampled every 0.02 / f_max s, then refined by Newton iterations on `x' = 0`
    /// around the largest samples.
    pub fn unit_peak(&self) -> f64 {
        let unit = Multisine {
            amplitude: 1.0,
            ..self.clone()
        };
        let fmax = unit.frequency(unit.harmonics).max(unit.f0).abs().max(1e-12);
        let step = 0.02 / fmax;
        let n = (unit.period() / step).ceil() as usize;
        let mut samples: Vec<(f64, f64)> = (0..n)
            .map(|i| {
                let t = i as f64 * step;
                (t, unit.eval(t)[0].abs())
            })
            .collect();
        samples.sort_by(|a, b| b.1.total_cmp(&a.1));
        samples
            .iter()
            .take(8)
            .map(|&(t0, _)| {
                let mut t = t0;
                for _ in 0..20 {
                    let d = unit.eval(t);
                    if d[2] == 0.0 {
                        break;
                    }
                    let dt = -d[1] / d[2];
                    if !dt.is_finite() || dt.abs() > step {
                        break;
                    }
                    t += dt;
                    if dt.abs() < 1e-13 {
                        break;
                    }
                }
                unit.eval(t)[0].abs().max(unit.eval(t0)[0].abs())
            })
            .fold(0.0, f64::max)
    }

    /// `[x, x', x'']` at `t` [s], by the phasor recurrence of the module docs: exact
    /// `sin_cos` at the first harmonic of every block of [`PHASOR_BLOCK`], rotations between.
    pub fn eval(&self, t: f64) -> [f64; 3] {
        // e^{i Delta^2 theta} = e^{-2 pi i / N}, the same for every t.
        let (qs, qc) = (-2.0 * PI / self.harmonics as f64).sin_cos();
        let mut out = [0.0; 3];
        let mut k0 = 1;
        while k0 <= self.harmonics {
            let end = (k0 + PHASOR_BLOCK - 1).min(self.harmonics);
            // z = e^{i theta_k0}, r = e^{i (theta_{k0+1} - theta_k0)}.
            let (mut zs, mut zc) = (2.0 * PI * self.frequency(k0) * t + self.phase(k0)).sin_cos();
            let (mut rs, mut rc) =
                (2.0 * PI * (self.df * t - k0 as f64 / self.harmonics as f64)).sin_cos();
            for k in k0..=end {
                let w = 2.0 * PI * self.frequency(k);
                out[0] += zc;
                out[1] -= w * zs;
                out[2] -= w * w * zc;
                (zc, zs) = (zc * rc - zs * rs, zc * rs + zs * rc);
                (rc, rs) = (rc * qc - rs * qs, rc * qs + rs * qc);
            }
            k0 = end + 1;
        }
        out.map(|q| q * self.amplitude)
    }
}

/// Harmonics per exact `sin_cos` in [`Multisine::eval`]. The recurrence's rounding grows with
/// the block length; at 32 (and at 64) the result differs from the direct sum by less than the
/// direct sum's own rounding of its phases, `eps |theta|` (the test
/// `phasor_recurrence_matches_direct_sum`: at most 0.42 of it over 1460 s).
pub const PHASOR_BLOCK: usize = 32;

impl Component {
    /// `[y, y', y'']` at `t` [s].
    pub fn eval(&self, t: f64) -> [f64; 3] {
        match self {
            Component::Sine {
                period,
                amplitude,
                phase,
            } => {
                let w = 2.0 * PI / period;
                let (s, c) = (w * t + phase).sin_cos();
                [amplitude * s, amplitude * w * c, -amplitude * w * w * s]
            }
            Component::Multisine(m) => m.eval(t),
        }
    }

    fn check(&self) -> Result<(), String> {
        let bad = |v: f64| !v.is_finite();
        match self {
            Component::Sine {
                period,
                amplitude,
                phase,
            } => {
                if bad(*period) || *period <= 0.0 {
                    return Err(format!(
                        "a sine period must be positive, got {} s",
                        Num(*period)
                    ));
                }
                if bad(*amplitude) || bad(*phase) {
                    return Err("a sine amplitude and phase must be finite".into());
                }
            }
            Component::Multisine(m) => {
                if m.harmonics == 0 || m.harmonics > 100_000 {
                    return Err(format!(
                        "a multisine needs 1 to 100000 harmonics, got {}",
                        m.harmonics
                    ));
                }
                if bad(m.f0) || bad(m.df) || m.f0 <= 0.0 || m.df <= 0.0 || bad(m.amplitude) {
                    return Err(
                        "a multisine needs positive f0 and df and a finite amplitude".into(),
                    );
                }
            }
        }
        Ok(())
    }
}

/// A fairlead surge motion: a sum of components with a smooth ramp-in.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Signal {
    /// The parts summed.
    pub components: Vec<Component>,
    /// Ramp-in duration [s] (0: none; the signal then starts abruptly at `t = 0`).
    pub ramp: f64,
}

/// The C2 ramp window `[w, w', w'']` at `t` [s] for ramp duration `ramp` [s].
pub fn ramp_window(t: f64, ramp: f64) -> [f64; 3] {
    if ramp <= 0.0 || t >= ramp {
        return [1.0, 0.0, 0.0];
    }
    if t <= 0.0 {
        return [0.0, 0.0, 0.0];
    }
    let s = t / ramp;
    let s2 = s * s;
    let w = s2 * s * (10.0 - 15.0 * s + 6.0 * s2);
    let dw = 30.0 * s2 * (1.0 - s) * (1.0 - s) / ramp;
    let ddw = 60.0 * s * (1.0 - s) * (1.0 - 2.0 * s) / (ramp * ramp);
    [w, dw, ddw]
}

/// A frequency [Hz] for a description: at most six decimals, trailing zeros dropped
/// (`0.05125`, not `0.051250000000000004`).
fn hz(f: f64) -> String {
    let s = format!("{f:.6}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

impl Signal {
    /// docs/method.md's identification signal: slow drift `A_sd sin(2 pi t / T_sd)` plus the
    /// Schroeder multisine `multisine` (when given), ramped in over `ramp` s.
    pub fn identification(
        drift_period: f64,
        drift_amplitude: f64,
        multisine: Option<Multisine>,
        ramp: f64,
    ) -> Signal {
        let mut components = vec![Component::Sine {
            period: drift_period,
            amplitude: drift_amplitude,
            phase: 0.0,
        }];
        components.extend(multisine.map(Component::Multisine));
        Signal { components, ramp }
    }

    /// Check every parameter; the message says what is wrong.
    pub fn validate(&self) -> Result<(), String> {
        if !self.ramp.is_finite() || self.ramp < 0.0 {
            return Err(format!(
                "the ramp must be a non-negative duration, got {} s",
                Num(self.ramp)
            ));
        }
        if self.components.is_empty() {
            return Err("a signal needs at least one component".into());
        }
        self.components.iter().try_for_each(Component::check)
    }

    /// The unramped sum `[y, y', y'']` at `t` [s].
    pub fn raw(&self, t: f64) -> [f64; 3] {
        let mut y = [0.0; 3];
        for c in &self.components {
            let d = c.eval(t);
            for q in 0..3 {
                y[q] += d[q];
            }
        }
        y
    }

    /// Fairlead kinematics at `t` [s]: offset [m], velocity [m/s], acceleration [m/s2].
    pub fn eval(&self, t: f64) -> Surge {
        let [w, dw, ddw] = ramp_window(t, self.ramp);
        if w == 0.0 && dw == 0.0 && ddw == 0.0 {
            return Surge::default();
        }
        let [y, dy, ddy] = self.raw(t);
        Surge {
            x: w * y,
            v: dw * y + w * dy,
            a: ddw * y + 2.0 * dw * dy + w * ddy,
        }
    }

    /// The longest period among the multisines (their repetition period) [s], or `None` when
    /// there is no multisine.
    pub fn multisine_period(&self) -> Option<f64> {
        self.components
            .iter()
            .filter_map(|c| match c {
                Component::Multisine(m) => Some(m.period()),
                _ => None,
            })
            .reduce(f64::max)
    }

    /// One-line human description of a displacement, e.g. `sine 100 s / 20 m + multisine
    /// 161 x 0.1769 m`.
    pub fn describe(&self) -> String {
        self.describe_in("m")
    }

    /// [`Signal::describe`] with the amplitudes in `unit` (`rad` for a yaw).
    pub fn describe_in(&self, unit: &str) -> String {
        let parts: Vec<String> = self
            .components
            .iter()
            .map(|c| match c {
                Component::Sine {
                    period, amplitude, ..
                } => format!("sine {period} s / {amplitude} {unit}"),
                Component::Multisine(m) => format!(
                    "multisine {} x {:.4} {unit} ({}-{} Hz, RMS {:.3} {unit})",
                    m.harmonics,
                    m.amplitude,
                    hz(m.f0),
                    hz(m.frequency(m.harmonics)),
                    m.rms()
                ),
            })
            .collect();
        format!("{}, ramp {} s", parts.join(" + "), self.ramp)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ramp_window_is_c2() {
        let r = 40.0;
        let h = 1e-4;
        for &t in &[0.0, 1.0, 13.0, 20.0, 39.0, 40.0] {
            let [w, dw, ddw] = ramp_window(t, r);
            assert!((0.0..=1.0).contains(&w));
            let fd = (ramp_window(t + h, r)[0] - ramp_window(t - h, r)[0]) / (2.0 * h);
            assert!((fd - dw).abs() < 1e-6, "{t}");
            let fdd = (ramp_window(t + h, r)[1] - ramp_window(t - h, r)[1]) / (2.0 * h);
            assert!((fdd - ddw).abs() < 1e-6, "{t}");
        }
        assert_eq!(ramp_window(40.0, r), [1.0, 0.0, 0.0]);
    }

    /// The direct sum `sum_k A cos(w_k t + phi_k)` and its derivatives, one `sin_cos` per
    /// harmonic.
    fn direct(m: &Multisine, t: f64) -> [f64; 3] {
        let mut out = [0.0; 3];
        for k in 1..=m.harmonics {
            let w = 2.0 * PI * m.frequency(k);
            let (s, c) = (w * t + m.phase(k)).sin_cos();
            out[0] += c;
            out[1] -= w * s;
            out[2] -= w * w * c;
        }
        out.map(|q| q * m.amplitude)
    }

    #[test]
    fn phasor_recurrence_matches_direct_sum() {
        // The identification multisines (161 harmonics, and the disjoint sets of a spread's
        // in-line / transverse signals), over a long record and at odd times.
        let cases = [
            Multisine::with_peak(3.0),
            Multisine {
                harmonics: 80,
                f0: 0.05125,
                df: 0.0025,
                amplitude: 0.4,
            },
            Multisine {
                harmonics: 7,
                f0: 0.3,
                df: 0.01,
                amplitude: 2.0,
            },
        ];
        for m in &cases {
            let mut worst = [0.0f64; 3];
            for i in 0..20_000 {
                let t = i as f64 * 0.0731 + 1e-3 * (i % 7) as f64;
                let (a, b) = (m.eval(t), direct(m, t));
                // Scale: the rounding of the largest phase itself, `eps |theta|max` [rad], on
                // the sum of the harmonics' amplitudes of x, x', x''; the direct sum is no
                // more exact than that.
                let wmax = 2.0 * PI * m.frequency(m.harmonics);
                let theta = wmax * t + PI * m.harmonics as f64;
                let unit = m.amplitude.abs() * m.harmonics as f64 * f64::EPSILON * theta;
                let scale = [unit, unit * wmax, unit * wmax * wmax];
                for q in 0..3 {
                    worst[q] = worst[q].max((a[q] - b[q]).abs() / scale[q]);
                }
            }
            assert!(worst.iter().all(|&e| e < 1.0), "{m:?}: {worst:?}");
        }
    }

    #[test]
    fn rms_scaling() {
        let m = Multisine::with_rms(1.5);
        assert!((m.rms() - 1.5).abs() < 1e-12);
    }
}
