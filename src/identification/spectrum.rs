//! One-sided power spectral densities of uniformly sampled signals (rustfft).
//!
//! Units: frequency in Hz; density in (signal unit)^2 / Hz, i.e. N^2 s for a force in N.
//! The mean is removed first, so the density integrates (sum times `df`) to the variance.
//! One-sided: the bins strictly between 0 and the Nyquist frequency are doubled.

use rustfft::{num_complex::Complex, FftPlanner};

/// A one-sided PSD.
#[derive(Clone, Debug, PartialEq)]
pub struct Psd {
    /// Bin frequencies [Hz], from 0 to the Nyquist frequency.
    pub frequency: Vec<f64>,
    /// Density [unit^2/Hz].
    pub density: Vec<f64>,
}

impl Psd {
    /// Frequency resolution [Hz].
    pub fn df(&self) -> f64 {
        if self.frequency.len() > 1 {
            self.frequency[1] - self.frequency[0]
        } else {
            0.0
        }
    }

    /// `sum density * df` [unit^2]: the variance captured.
    pub fn integral(&self) -> f64 {
        self.density.iter().sum::<f64>() * self.df()
    }

    /// The variance in the band `lo <= f < hi` [unit^2]: `sum density * df` over its bins.
    /// Bands that tile `[0, inf)` add up to [`Psd::integral`].
    pub fn band(&self, lo: f64, hi: f64) -> f64 {
        self.frequency
            .iter()
            .zip(&self.density)
            .filter(|(f, _)| **f >= lo && **f < hi)
            .map(|(_, d)| d)
            .sum::<f64>()
            * self.df()
    }
}

/// One-sided spectrum of `x` (mean removed) with window `w` (same length), normalised by
/// `fs * sum w^2`: the periodogram for a rectangular window.
fn windowed(x: &[f64], w: &[f64], dt: f64, planner: &mut FftPlanner<f64>) -> Vec<f64> {
    let n = x.len();
    let m = x.iter().sum::<f64>() / n as f64;
    let mut buf: Vec<Complex<f64>> = x
        .iter()
        .zip(w)
        .map(|(v, wi)| Complex::new((v - m) * wi, 0.0))
        .collect();
    planner.plan_fft_forward(n).process(&mut buf);
    let norm = dt / w.iter().map(|v| v * v).sum::<f64>();
    (0..=n / 2)
        .map(|k| {
            let p = buf[k].norm_sqr() * norm;
            if k == 0 || (n.is_multiple_of(2) && k == n / 2) {
                p
            } else {
                2.0 * p
            }
        })
        .collect()
}

/// The sample interval [s] of the times `t` [s] if they are uniformly spaced: the mean
/// interval `(t_last - t_0) / (n - 1)` when every interval is within a relative 1e-6 of it;
/// `None` for fewer than two samples, a non-positive mean interval or an uneven spacing.
pub fn uniform_interval(t: &[f64]) -> Option<f64> {
    let n = t.len();
    if n < 2 {
        return None;
    }
    let dt = (t[n - 1] - t[0]) / (n - 1) as f64;
    let even = t
        .windows(2)
        .all(|w| ((w[1] - w[0]) / dt - 1.0).abs() <= 1e-6);
    (dt.is_finite() && dt > 0.0 && even).then_some(dt)
}

/// Unsmoothed periodogram (rectangular window, whole record) of `x` sampled every `dt` s.
/// Resolution `1 / (n dt)`; by Parseval its integral equals the variance of `x` exactly.
pub fn periodogram(x: &[f64], dt: f64) -> Psd {
    let n = x.len();
    if n < 2 || dt.is_nan() || dt <= 0.0 {
        return Psd {
            frequency: vec![],
            density: vec![],
        };
    }
    let mut planner = FftPlanner::new();
    let density = windowed(x, &vec![1.0; n], dt, &mut planner);
    let df = 1.0 / (n as f64 * dt);
    Psd {
        frequency: (0..density.len()).map(|k| k as f64 * df).collect(),
        density,
    }
}

/// Welch estimate: Hann-windowed segments of `segment` samples with 50% overlap, averaged.
/// Resolution `1 / (segment dt)`. `segment` is clamped to the record length.
pub fn welch(x: &[f64], dt: f64, segment: usize) -> Psd {
    let n = x.len();
    let l = segment.min(n);
    if l < 2 || dt.is_nan() || dt <= 0.0 {
        return Psd {
            frequency: vec![],
            density: vec![],
        };
    }
    // Periodic Hann window.
    let w: Vec<f64> = (0..l)
        .map(|i| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * i as f64 / l as f64).cos())
        .collect();
    let hop = (l / 2).max(1);
    let mut planner = FftPlanner::new();
    let mut acc = vec![0.0; l / 2 + 1];
    let mut count = 0usize;
    let mut start = 0;
    while start + l <= n {
        for (a, p) in acc
            .iter_mut()
            .zip(windowed(&x[start..start + l], &w, dt, &mut planner))
        {
            *a += p;
        }
        count += 1;
        start += hop;
    }
    let df = 1.0 / (l as f64 * dt);
    Psd {
        frequency: (0..acc.len()).map(|k| k as f64 * df).collect(),
        density: acc.into_iter().map(|a| a / count as f64).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn variance(x: &[f64]) -> f64 {
        let m = x.iter().sum::<f64>() / x.len() as f64;
        x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / x.len() as f64
    }

    #[test]
    fn uniform_interval_of_even_and_uneven_times() {
        let t: Vec<f64> = (0..=200).map(|k| 40.0 + k as f64 * 0.1).collect();
        let dt = uniform_interval(&t).unwrap();
        assert!((dt - 0.1).abs() < 1e-12, "{dt}");
        let mut uneven = t.clone();
        uneven[100] += 1e-3;
        assert_eq!(uniform_interval(&uneven), None);
        assert_eq!(uniform_interval(&t[..1]), None);
        assert_eq!(uniform_interval(&[1.0, 1.0]), None);
        assert_eq!(uniform_interval(&[2.0, 1.0, 0.0]), None);
    }

    #[test]
    fn band_variance_finds_each_tone_and_tiles_the_total() {
        // Two tones on exact bins of a 100 s record: 0.1 Hz (amplitude 2, variance 2) and
        // 0.4 Hz (amplitude 1, variance 0.5).
        let dt = 0.05;
        let x: Vec<f64> = (0..2000)
            .map(|i| {
                let t = i as f64 * dt;
                2.0 * (2.0 * std::f64::consts::PI * 0.1 * t).sin()
                    + (2.0 * std::f64::consts::PI * 0.4 * t).cos()
            })
            .collect();
        let p = periodogram(&x, dt);
        assert!((p.band(0.05, 0.25) - 2.0).abs() < 1e-9);
        assert!((p.band(0.25, f64::INFINITY) - 0.5).abs() < 1e-9);
        assert!(p.band(0.0, 0.05).abs() < 1e-9);
        let tiles = p.band(0.0, 0.05) + p.band(0.05, 0.25) + p.band(0.25, f64::INFINITY);
        assert!((tiles - p.integral()).abs() < 1e-12 * p.integral());
    }

    #[test]
    fn parseval_periodogram_and_welch() {
        let dt = 0.05;
        // A deterministic broadband signal: tones plus a pseudo-random sequence.
        let mut seed = 12345u64;
        let x: Vec<f64> = (0..16001)
            .map(|k| {
                seed = seed
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                let noise = (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
                let t = k as f64 * dt;
                3e5 * (0.2 * t).sin() + 5e4 * (1.3 * t + 0.4).cos() + 2e4 * noise + 1e6
            })
            .collect();
        let var = variance(&x);
        let p = periodogram(&x, dt);
        assert!(
            (p.integral() / var - 1.0).abs() < 0.01,
            "{} {var}",
            p.integral()
        );
        assert!((p.frequency.last().unwrap() - 10.0).abs() < 1e-3);
        let w = welch(&x, dt, 4096);
        assert!(
            (w.integral() / var - 1.0).abs() < 0.05,
            "{} {var}",
            w.integral()
        );
    }

    #[test]
    fn tone_lands_in_its_bin() {
        let dt = 0.1;
        let n = 1000;
        let f = 0.5; // exactly bin 50
        let x: Vec<f64> = (0..n)
            .map(|k| 2.0 * (2.0 * std::f64::consts::PI * f * k as f64 * dt).sin())
            .collect();
        let p = periodogram(&x, dt);
        let (kmax, _) = p
            .density
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .unwrap();
        assert_eq!(kmax, 50);
        // Power of the tone A^2/2 = 2 in one bin.
        assert!((p.density[50] * p.df() - 2.0).abs() < 1e-9);
    }
}
