//! Where a model's error lives in frequency: the residual `e = R_model - R_lm` [N] split into
//! its mean and three frequency bands of its periodogram, each as a share of the lumped-mass
//! force's standard deviation, so that
//! `NRMSE^2 = mean^2 + low^2 + wave^2 + high^2` (Parseval; every term normalised by
//! `std(R_lm)`).
//!
//! The bands follow the identification signal (docs/method.md): below the multisine's first
//! harmonic `f_0 = 0.05 Hz` (the slow drift, its harmonics and the difference frequencies of the
//! multisine), the multisine band `f_0 .. f_0 + (K - 1) df = 0.25 Hz` (the wave band), and above
//! it (sum frequencies and higher harmonics).

use super::results::{ModelKind, Run};
use mooring_fmu::identification::signal::{MULTISINE_DF, MULTISINE_F0, MULTISINE_HARMONICS};
use mooring_fmu::identification::spectrum::periodogram;
use serde::Serialize;

/// Upper edge of the multisine band [Hz] (exclusive edge of the wave band: half a bin above the
/// last harmonic, so that harmonic is in it).
pub fn wave_band_top() -> f64 {
    MULTISINE_F0 + (MULTISINE_HARMONICS as f64 - 0.5) * MULTISINE_DF
}

/// The lower edge of the wave band [Hz] (half a bin below the first harmonic).
pub fn wave_band_bottom() -> f64 {
    MULTISINE_F0 - 0.5 * MULTISINE_DF
}

/// A residual's parts, each `sqrt(part variance) / std(R_lm)` [-].
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ResidualBands {
    /// `|mean(e)| / std(R_lm)`.
    pub mean: f64,
    /// Below the wave band.
    pub low: f64,
    /// In the wave band.
    pub wave: f64,
    /// Above the wave band.
    pub high: f64,
}

/// The residual bands of `model` on `run` (samples every `dt` s).
pub fn residual_bands(run: &Run, model: ModelKind, dt: f64) -> ResidualBands {
    let reference = &run.data.r;
    let e: Vec<f64> = run
        .response(model)
        .iter()
        .zip(reference)
        .map(|(m, r)| m - r)
        .collect();
    let std = run.metrics(model).std_reference;
    let n = e.len().max(1) as f64;
    let mean = e.iter().sum::<f64>() / n;
    let p = periodogram(&e, dt);
    let part = |lo: f64, hi: f64| p.band(lo, hi).sqrt() / std;
    ResidualBands {
        mean: mean.abs() / std,
        low: part(0.0, wave_band_bottom()),
        wave: part(wave_band_bottom(), wave_band_top()),
        high: part(wave_band_top(), f64::INFINITY),
    }
}
