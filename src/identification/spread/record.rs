//! Analytic vessel motions in three degrees of freedom and the lumped-mass spread's record
//! under one.
//!
//! A [`PlanarSignal`] gives each of `x` [m], `y` [m] and `psi` [rad] as a
//! [`crate::identification::signal::Signal`] (or zero): the pose, its rates and accelerations
//! at `t` are the signals' exact values and derivatives. [`simulate_motion`] runs the
//! lumped-mass model ([`crate::physics::spread`]) from rest in static equilibrium at the
//! motion at `t = 0`, recording the loads on the vessel every `output_dt` s; between samples
//! every fairlead follows the analytic motion exactly (evaluated at every sub-step,
//! [`LumpedMass::advance_motion`]), as the surge record of
//! [`crate::physics::lumped::simulate`] does.

use crate::identification::signal::Signal;
use crate::io::config::SystemConfig;
use crate::model::{ModelError, Surge};
use crate::physics::kinematics::{Pose, PoseAccel, PoseRate, VesselMotion};
use crate::physics::lumped::{LumpedMass, PeakStrain};
use crate::physics::statics::Loads;
use serde::{Deserialize, Serialize};

/// A vessel motion in three degrees of freedom, each a signal (module docs).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanarSignal {
    /// Surge offset `x` [m], or none.
    pub x: Option<Signal>,
    /// Sway offset `y` [m], or none.
    pub y: Option<Signal>,
    /// Yaw `psi` [rad], or none.
    pub psi: Option<Signal>,
}

fn eval(s: &Option<Signal>, t: f64) -> Surge {
    s.as_ref().map_or(Surge::default(), |s| s.eval(t))
}

impl PlanarSignal {
    /// The motion at `t` [s].
    pub fn eval(&self, t: f64) -> VesselMotion {
        let (x, y, p) = (eval(&self.x, t), eval(&self.y, t), eval(&self.psi, t));
        VesselMotion {
            pose: Pose {
                x: x.x,
                y: y.x,
                psi: p.x,
            },
            rate: PoseRate {
                vx: x.v,
                vy: y.v,
                r: p.v,
            },
            accel: PoseAccel {
                ax: x.a,
                ay: y.a,
                r_dot: p.a,
            },
        }
    }

    /// Check every signal.
    pub fn validate(&self) -> Result<(), String> {
        for (name, s) in [("x", &self.x), ("y", &self.y), ("psi", &self.psi)] {
            if let Some(s) = s {
                s.validate().map_err(|e| format!("{name}: {e}"))?;
            }
        }
        Ok(())
    }

    /// One-line description.
    pub fn describe(&self) -> String {
        [
            ("x", &self.x, "m"),
            ("y", &self.y, "m"),
            ("psi", &self.psi, "rad"),
        ]
        .iter()
        .filter_map(|(n, s, unit)| s.as_ref().map(|s| format!("{n}: {}", s.describe_in(unit))))
        .collect::<Vec<_>>()
        .join("; ")
    }
}

/// The lumped-mass spread's record under a [`PlanarSignal`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SpreadRecord {
    /// Sample times [s].
    pub t: Vec<f64>,
    /// The motion at each sample.
    pub motion: Vec<VesselMotion>,
    /// The loads on the vessel at each sample.
    pub loads: Vec<Loads>,
    /// Each line's largest segment strain over the samples (the order of `cfg.lines`).
    pub peak_strains: Vec<PeakStrain>,
}

/// Run the lumped-mass model of `cfg` under `motion` (module docs) from `t = 0` to
/// `duration` [s], a sample every `output_dt` [s].
pub fn simulate_motion(
    cfg: &SystemConfig,
    motion: &PlanarSignal,
    duration: f64,
    output_dt: f64,
    progress: &dyn Fn(f64),
) -> Result<SpreadRecord, ModelError> {
    motion.validate().map_err(ModelError::InvalidInput)?;
    if !(duration.is_finite() && duration >= 0.0 && output_dt.is_finite() && output_dt > 0.0) {
        return Err(ModelError::InvalidInput(format!(
            "bad duration {duration} s or output interval {output_dt} s"
        )));
    }
    let samples = (duration / output_dt * (1.0 + 1e-12)).floor() as usize + 1;
    let mut model = LumpedMass::new(cfg)?;
    let mut rec = SpreadRecord {
        t: Vec::with_capacity(samples),
        motion: Vec::with_capacity(samples),
        loads: Vec::with_capacity(samples),
        peak_strains: vec![PeakStrain::default(); cfg.lines.len()],
    };
    model.initialize_motion(&motion.eval(0.0))?;
    let every = (samples / 100).max(1);
    for i in 0..samples {
        let t = i as f64 * output_dt;
        let now = motion.eval(t);
        rec.loads.push(model.loads_at(&now)?);
        PeakStrain::update(&mut rec.peak_strains, &model, t);
        rec.t.push(t);
        rec.motion.push(now);
        if i + 1 < samples {
            model.advance_motion(output_dt, &|s| motion.eval(t + s))?;
        }
        if i % every == 0 {
            progress(i as f64 / samples as f64);
        }
    }
    progress(1.0);
    Ok(rec)
}
