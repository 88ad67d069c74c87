//! Validation of a spread's equivalent model against the lumped-mass spread under a
//! three-degree-of-freedom vessel motion not used for identification
//! ([`validation_motion`]): the metrics ([`crate::identification::metrics`]) of `Fx`, `Fy`,
//! `Mz` and of the most loaded line's tension (the line of the largest peak lumped-mass
//! tension), for the composed model ([`super::composed::run_motion`], driven by the samples
//! as a host drives it) and for the quasi-static model ([`StaticSystem::loads`] at each
//! pose), over the samples from `fit_start` on (after the ramp-in); or the same under a
//! sampled motion of the user's ([`validate_samples`]).

use crate::identification::metrics::{metrics, Metrics};
use crate::identification::signal::{Component, Multisine, Signal};
use crate::identification::spread::composed::{run_motion, SpreadEquivalent};
use crate::identification::spread::record::{simulate_motion, PlanarSignal};
use crate::identification::IdentifyError;
use crate::io::config::SystemConfig;
use crate::model::host;
use crate::physics::kinematics::VesselMotion;
use crate::physics::lumped::LumpedMass;
use crate::physics::statics::{Loads, StaticSystem};
use serde::{Deserialize, Serialize};

/// Frequency spacing of each validation multisine [Hz]: `x` on `0.05 + k 0.00375`, `y` on
/// `0.05125 + k 0.00375`, `psi` on `0.0525 + k 0.00375` (disjoint), 54 harmonics each.
pub const VALIDATION_DF: f64 = 0.00375;
/// Ramp-in of the validation motion [s].
pub const VALIDATION_RAMP: f64 = 40.0;

fn multisine(f0: f64, peak: f64) -> Multisine {
    let unit = Multisine {
        harmonics: 54,
        f0,
        df: VALIDATION_DF,
        amplitude: 1.0,
    };
    Multisine {
        amplitude: peak / unit.unit_peak(),
        ..unit
    }
}

fn drift_and_waves(period: f64, amplitude: f64, f0: f64, peak: f64) -> Signal {
    Signal {
        components: vec![
            Component::Sine {
                period,
                amplitude,
                phase: 0.0,
            },
            Component::Multisine(multisine(f0, peak)),
        ],
        ramp: VALIDATION_RAMP,
    }
}

/// The validation motion: slow drifts `x` 10 m / 130 s, `y` 8 m / 170 s, `psi` 0.03 rad /
/// 230 s, plus wave-frequency multisines of peak 2 m, 2 m and 0.01 rad on disjoint
/// frequency sets ([`VALIDATION_DF`]); none of its frequencies is an identification one's
/// drift, and the identification drives one line, not the vessel.
pub fn validation_motion() -> PlanarSignal {
    PlanarSignal {
        x: Some(drift_and_waves(130.0, 10.0, 0.05, 2.0)),
        y: Some(drift_and_waves(170.0, 8.0, 0.05125, 2.0)),
        psi: Some(drift_and_waves(230.0, 0.03, 0.0525, 0.01)),
    }
}

/// The metrics of one model against the lumped-mass spread.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LoadMetrics {
    /// `Fx`.
    pub fx: Metrics,
    /// `Fy`.
    pub fy: Metrics,
    /// `Mz`.
    pub mz: Metrics,
    /// The most loaded line's tension.
    pub tension: Metrics,
}

/// The validation's result: the traces (after the ramp) and the metrics.
#[derive(Clone, Debug, PartialEq)]
pub struct Validation {
    /// Sample times [s].
    pub t: Vec<f64>,
    /// Lumped-mass loads.
    pub lumped: Vec<Loads>,
    /// The composed equivalent model's loads.
    pub equivalent: Vec<Loads>,
    /// The quasi-static loads.
    pub quasi_static: Vec<Loads>,
    /// Index of the most loaded line.
    pub line: usize,
    /// Equivalent model against the lumped mass.
    pub equivalent_metrics: LoadMetrics,
    /// Quasi-static model against the lumped mass.
    pub quasi_static_metrics: LoadMetrics,
}

fn compare(
    reference: &[Loads],
    model: &[Loads],
    line: usize,
) -> Result<LoadMetrics, IdentifyError> {
    let col = |l: &[Loads], f: &dyn Fn(&Loads) -> f64| l.iter().map(f).collect::<Vec<f64>>();
    let m = |f: &dyn Fn(&Loads) -> f64| metrics(&col(reference, f), &col(model, f));
    Ok(LoadMetrics {
        fx: m(&|l| l.fx)?,
        fy: m(&|l| l.fy)?,
        mz: m(&|l| l.mz)?,
        tension: m(&|l| l.tensions[line])?,
    })
}

/// Run the lumped-mass spread `cfg`, the equivalent `model` and the quasi-static model under
/// `motion` to `duration` [s], sampled every `output_dt` [s], and compare from `fit_start` on.
pub fn validate(
    cfg: &SystemConfig,
    model: &SpreadEquivalent,
    motion: &PlanarSignal,
    duration: f64,
    output_dt: f64,
    fit_start: f64,
    progress: &dyn Fn(f64),
) -> Result<Validation, IdentifyError> {
    let rec = simulate_motion(cfg, motion, duration, output_dt, progress)
        .map_err(|e| IdentifyError(format!("lumped-mass spread `{}`: {e}", cfg.name)))?;
    compare_with(cfg, model, &rec.t, &rec.motion, rec.loads, fit_start)
}

/// [`validate`] under a sampled motion (`motion[i]` at `t[i]` [s], e.g. a motion file of
/// `mooring simulate`): the lumped-mass spread driven through the samples by the one host loop
/// ([`crate::model::host::run_motion`]: the vessel extrapolated from each sample at constant
/// acceleration over the interval, as `mooring simulate` and the FMU drive it), like the two
/// models.
pub fn validate_samples(
    cfg: &SystemConfig,
    model: &SpreadEquivalent,
    t: &[f64],
    motion: &[VesselMotion],
    fit_start: f64,
    progress: &dyn Fn(f64),
) -> Result<Validation, IdentifyError> {
    // A window too short is refused before the lumped-mass run.
    window_start(t, fit_start)?;
    let mut lumped = LumpedMass::new(cfg)
        .map_err(|e| IdentifyError(format!("lumped-mass spread `{}`: {e}", cfg.name)))?;
    let mut loads = Vec::with_capacity(t.len());
    host::run_motion(
        &mut lumped,
        t,
        motion,
        &mut |_, l| loads.push(l.clone()),
        progress,
    )
    .map_err(|e| {
        IdentifyError(format!(
            "lumped-mass spread `{}`: {}",
            cfg.name,
            e.into_model_error()
        ))
    })?;
    compare_with(cfg, model, t, motion, loads, fit_start)
}

/// The first sample of `t` at or after `fit_start`, refusing a window of fewer than two.
fn window_start(t: &[f64], fit_start: f64) -> Result<usize, IdentifyError> {
    let w0 = t.partition_point(|&s| s < fit_start);
    if t.len() - w0 < 2 {
        return Err(IdentifyError(format!(
            "fewer than two samples from t = {fit_start} s on to compare"
        )));
    }
    Ok(w0)
}

/// The equivalent and the quasi-static model under `motion` against the lumped-mass loads
/// `lumped` recorded at the same samples, compared from `fit_start` on.
fn compare_with(
    cfg: &SystemConfig,
    model: &SpreadEquivalent,
    t: &[f64],
    motion: &[VesselMotion],
    mut lumped: Vec<Loads>,
    fit_start: f64,
) -> Result<Validation, IdentifyError> {
    let w0 = window_start(t, fit_start)?;
    let mut run = model.clone();
    let mut eq = run_motion(&mut run, t, motion)
        .map_err(|e| IdentifyError(format!("equivalent model: {e}")))?;
    let statics = StaticSystem::new(cfg);
    let mut qs = motion
        .iter()
        .map(|m| statics.loads(m.pose))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| IdentifyError(format!("quasi-static model: {e}")))?;
    // The samples from the window's start on.
    let lumped = lumped.split_off(w0);
    let lines = lumped.first().map_or(0, |l| l.tensions.len());
    let line = (0..lines)
        .max_by(|&a, &b| {
            let peak = |k: usize| lumped.iter().fold(0.0f64, |p, l| p.max(l.tensions[k]));
            peak(a).total_cmp(&peak(b))
        })
        .ok_or_else(|| IdentifyError("the system has no lines".into()))?;
    let equivalent = eq.split_off(w0);
    let quasi_static = qs.split_off(w0);
    Ok(Validation {
        equivalent_metrics: compare(&lumped, &equivalent, line)?,
        quasi_static_metrics: compare(&lumped, &quasi_static, line)?,
        t: t[w0..].to_vec(),
        lumped,
        equivalent,
        quasi_static,
        line,
    })
}
