//! The fit metrics shared by `identify`, `predict` and the reports: a model's force history
//! against a reference one (std, peak, RMS error, NRMSE, R^2).

use crate::identification::IdentifyError;
use serde::{Deserialize, Serialize};

/// Comparison of a model's force history with a reference one (both in N, same samples).
/// Standard deviations are population values (divide by `n`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    /// Number of samples compared.
    pub samples: usize,
    /// Standard deviation of the reference `R` [N].
    pub std_reference: f64,
    /// Standard deviation of the model `R` [N].
    pub std_model: f64,
    /// `(std_model - std_reference) / std_reference` [-].
    pub relative_std_error: f64,
    /// `max |R|` of the reference [N].
    pub peak_reference: f64,
    /// `max |R|` of the model [N].
    pub peak_model: f64,
    /// `(peak_model - peak_reference) / peak_reference` [-] (phase not considered).
    pub relative_peak_error: f64,
    /// RMS of `R_model - R_reference` [N].
    pub rms_error: f64,
    /// `rms_error / std_reference` [-].
    pub nrmse: f64,
    /// Coefficient of determination `1 - SSE / SST` [-].
    pub r_squared: f64,
}

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

fn std_dev(x: &[f64]) -> f64 {
    let m = mean(x);
    (x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / x.len() as f64).sqrt()
}

fn peak(x: &[f64]) -> f64 {
    x.iter().fold(0.0, |p, v| p.max(v.abs()))
}

/// The metrics of `model` against `reference` (same length, at least 2 samples).
pub fn metrics(reference: &[f64], model: &[f64]) -> Result<Metrics, IdentifyError> {
    if reference.len() != model.len() {
        return Err(IdentifyError(format!(
            "{} reference samples but {} model samples",
            reference.len(),
            model.len()
        )));
    }
    if reference.len() < 2 {
        return Err(IdentifyError("at least 2 samples are needed".into()));
    }
    let n = reference.len() as f64;
    let std_reference = std_dev(reference);
    let std_model = std_dev(model);
    let peak_reference = peak(reference);
    let peak_model = peak(model);
    let sse: f64 = reference
        .iter()
        .zip(model)
        .map(|(r, m)| (m - r) * (m - r))
        .sum();
    let rms_error = (sse / n).sqrt();
    Ok(Metrics {
        samples: reference.len(),
        std_reference,
        std_model,
        relative_std_error: (std_model - std_reference) / std_reference,
        peak_reference,
        peak_model,
        relative_peak_error: (peak_model - peak_reference) / peak_reference,
        rms_error,
        nrmse: rms_error / std_reference,
        r_squared: 1.0 - sse / (n * std_reference * std_reference),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn metrics_of_identical_and_scaled() {
        let r: Vec<f64> = (0..100)
            .map(|k| (2.0 * std::f64::consts::PI * k as f64 / 100.0).sin() * 1e5)
            .collect();
        let m = metrics(&r, &r).unwrap();
        assert_eq!(m.nrmse, 0.0);
        assert_eq!(m.r_squared, 1.0);
        let half: Vec<f64> = r.iter().map(|v| v * 0.5).collect();
        let m = metrics(&r, &half).unwrap();
        assert!((m.relative_std_error + 0.5).abs() < 1e-12);
        assert!((m.relative_peak_error + 0.5).abs() < 1e-12);
        assert!((m.nrmse - 0.5).abs() < 1e-12);
    }
}
