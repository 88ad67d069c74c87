//! The identification experiment: the set-up ([`Setup`]: imposed motion, sample interval,
//! fitted window) and the run of the lumped-mass model under it, from rest
//! ([`simulate_setup`], [`crate::physics::lumped::simulate`]), then the fit on the window
//! ([`identify_system`]).

use crate::identification::basis::Term;
use crate::identification::fit::{fit, fit_pruned, Fit};
use crate::identification::quality::check_strains;
use crate::identification::signal::Signal;
use crate::identification::IdentifyError;
use crate::io::config::SystemConfig;
use crate::io::dataset::Dataset;
use crate::model::Surge;
use crate::physics::lumped::{simulate, Record};

/// How the identification record is produced from the lumped-mass model: the motion, the
/// sample interval and the fitted window.
#[derive(Clone, Debug, PartialEq)]
pub struct Setup {
    /// The imposed fairlead motion.
    pub signal: Signal,
    /// Sample interval of the record [s].
    pub output_dt: f64,
    /// First fitted time [s] (the samples before it, the ramp-in, are dropped).
    pub fit_start: f64,
    /// End of the fitted window [s] (exclusive); also the simulated duration.
    pub fit_end: f64,
}

/// Default sample interval of the identification record [s]: 16 samples per period of the
/// highest multisine frequency (0.25 Hz), 16000 samples in the 800 s window.
pub const DEFAULT_OUTPUT_DT: f64 = 0.05;

impl Setup {
    /// The window `[ramp, ramp + P)` with `P` the multisine period (800 s for docs/method.md's
    /// multisine): exactly one period after the ramp-in, so the record is periodic and the
    /// periodogram has no leakage. Without a multisine, `P = record` [s].
    pub fn new(signal: Signal, output_dt: f64, record: f64) -> Setup {
        let fit_start = signal.ramp;
        let fit_end = fit_start + signal.multisine_period().unwrap_or(record);
        Setup {
            signal,
            output_dt,
            fit_start,
            fit_end,
        }
    }
}

/// The dataset of a lumped-mass record.
impl Dataset {
    /// The samples of a lumped-mass record.
    pub fn from_record(rec: &Record) -> Dataset {
        Dataset {
            t: rec.t.clone(),
            surge: (0..rec.t.len())
                .map(|k| Surge {
                    x: rec.x[k],
                    v: rec.v[k],
                    a: rec.a[k],
                })
                .collect(),
            r: rec.r.clone(),
        }
    }
}

/// Simulate the lumped-mass model of `cfg` under `setup` (from rest, [`simulate`]) and return
/// the whole record (ramp-in included); a record in which a line strains beyond
/// [`crate::identification::quality::MAX_IDENTIFICATION_STRAIN`] is refused
/// ([`check_strains`]).
pub fn simulate_setup(
    cfg: &SystemConfig,
    setup: &Setup,
    progress: &dyn Fn(f64),
) -> Result<Dataset, IdentifyError> {
    setup.signal.validate().map_err(IdentifyError)?;
    let signal = &setup.signal;
    let rec = simulate(
        cfg,
        &|t| signal.eval(t),
        setup.fit_end,
        setup.output_dt,
        progress,
    )
    .map_err(|e| IdentifyError(format!("lumped-mass simulation of `{}`: {e}", cfg.name)))?;
    check_strains(
        &format!("the identification record of `{}`", cfg.name),
        &rec.line_names,
        &rec.peak_strains,
    )?;
    Ok(Dataset::from_record(&rec))
}

/// Simulate and fit: the identification of docs/method.md. `prune` as in [`fit_pruned`].
/// Returns the fit and the whole simulated record.
pub fn identify_system(
    cfg: &SystemConfig,
    setup: &Setup,
    terms: &[Term],
    prune: Option<f64>,
    progress: &dyn Fn(f64),
) -> Result<(Fit, Dataset), IdentifyError> {
    let all = simulate_setup(cfg, setup, progress)?;
    let w = all.window(setup.fit_start, setup.fit_end);
    let f = match prune {
        None => fit(&w.surge, &w.r, terms)?,
        Some(tol) => fit_pruned(&w.surge, &w.r, terms, tol)?,
    };
    Ok((f, all))
}
