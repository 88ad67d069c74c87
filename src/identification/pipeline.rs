//! The identification pipeline, written once for `mooring identify` and the packager
//! (`fmu-build`): system -> identification signal -> lumped-mass record -> least-squares fit
//! -> coefficient file, with the defaults of docs/method.md declared here.
//!
//! The default experiment: the signal ramped in over [`DEFAULT_RAMP`] s (C2 smootherstep),
//! the Schroeder multisine of peak [`DEFAULT_MULTISINE_PEAK`] m (plus, for the packager, a
//! slow drift of [`DEFAULT_DRIFT_PERIOD`] s / [`DEFAULT_DRIFT_AMPLITUDE`] m), sampled every
//! [`DEFAULT_OUTPUT_DT`] s; the fitted window is one multisine period after the ramp (800 s,
//! 16000 samples; [`DEFAULT_RECORD`] s without a multisine), with the odd basis of order
//! [`DEFAULT_ORDER`].

use crate::identification::basis::{odd_terms, Term};
use crate::identification::coefficients::{CoefficientFile, SignalRecord};
use crate::identification::experiment::{identify_system, Setup};
use crate::identification::fit::Fit;
use crate::identification::signal::{Multisine, Signal};
use crate::identification::IdentifyError;
use crate::io::config::SystemConfig;
use crate::io::dataset::Dataset;

pub use crate::identification::experiment::DEFAULT_OUTPUT_DT;
pub use crate::identification::signal::DEFAULT_MULTISINE_PEAK;

/// Default ramp-in of the identification signal [s].
pub const DEFAULT_RAMP: f64 = 40.0;
/// Default record length after the ramp when the signal has no multisine [s] (with one, the
/// record is one multisine period).
pub const DEFAULT_RECORD: f64 = 800.0;
/// Default order of the odd polynomial basis.
pub const DEFAULT_ORDER: u8 = 3;
/// The packager's default slow-drift period [s] (docs/method.md's S10020).
pub const DEFAULT_DRIFT_PERIOD: f64 = 100.0;
/// The packager's default slow-drift amplitude [m] (docs/method.md's S10020).
pub const DEFAULT_DRIFT_AMPLITUDE: f64 = 20.0;

/// The odd basis of `order` (3: 13 terms, 5: 34 terms; no other order is identified).
pub fn terms(order: u8) -> Result<Vec<Term>, IdentifyError> {
    odd_terms(order)
        .filter(|_| order == 3 || order == 5)
        .ok_or_else(|| IdentifyError(format!("--order must be 3 or 5, got {order}")))
}

/// The default set-up with a slow drift `drift_period` [s] / `drift_amplitude` [m]: the
/// default multisine and ramp, sampled every [`DEFAULT_OUTPUT_DT`] s (module docs).
pub fn drift_setup(drift_period: f64, drift_amplitude: f64) -> Setup {
    drift_setup_with_peak(drift_period, drift_amplitude, DEFAULT_MULTISINE_PEAK)
}

/// [`drift_setup`] with a multisine of peak `multisine_peak` [m] (`--multisine-peak`).
pub fn drift_setup_with_peak(
    drift_period: f64,
    drift_amplitude: f64,
    multisine_peak: f64,
) -> Setup {
    let signal = Signal::identification(
        drift_period,
        drift_amplitude,
        Some(Multisine::with_peak(multisine_peak)),
        DEFAULT_RAMP,
    );
    Setup::new(signal, DEFAULT_OUTPUT_DT, DEFAULT_RECORD)
}

/// The result of [`identify`].
#[derive(Clone, Debug, PartialEq)]
pub struct Identified {
    /// The fit on the window.
    pub fit: Fit,
    /// The whole simulated record (ramp-in included).
    pub record: Dataset,
    /// The coefficient file (the system and the signal recorded in it).
    pub file: CoefficientFile,
}

/// Identify `system` under `setup` with the basis of `order`, pruned with tolerance `prune`
/// when given ([`crate::identification::fit::fit_pruned`]): the simulation, the fit on
/// `[setup.fit_start, setup.fit_end)` and the coefficient file recording both.
pub fn identify(
    system: &SystemConfig,
    setup: &Setup,
    order: u8,
    prune: Option<f64>,
    progress: &dyn Fn(f64),
) -> Result<Identified, IdentifyError> {
    let terms = terms(order)?;
    let (fit, record) = identify_system(system, setup, &terms, prune, progress)?;
    let signal = SignalRecord::Generated {
        description: setup.signal.describe(),
        signal: setup.signal.clone(),
        duration: setup.fit_end,
        output_dt: setup.output_dt,
        fit_start: setup.fit_start,
        fit_end: setup.fit_end,
    };
    let file = CoefficientFile::from_fit(&fit, order, Some(system.clone()), signal);
    Ok(Identified { fit, record, file })
}

/// The result of [`identify_memory`].
#[derive(Clone, Debug)]
pub struct IdentifiedMemory {
    /// The memory fit on the window.
    pub fit: crate::identification::memory::identify::MemoryFit,
    /// The whole simulated record (ramp-in included).
    pub record: Dataset,
    /// The version-2 coefficient file.
    pub file: crate::identification::memory::file::MemoryFile,
}

/// Identify the memory model of `system` under `setup`
/// ([`crate::identification::memory::identify`]): the lumped-mass record, the time constants
/// chosen on the held-out end of the window, the fit on the whole window and the version-2
/// file recording the system and the signal.
pub fn identify_memory(
    system: &SystemConfig,
    setup: &Setup,
    options: &crate::identification::memory::identify::MemoryOptions,
    progress: &dyn Fn(f64),
) -> Result<IdentifiedMemory, IdentifyError> {
    use crate::identification::memory::{file::MemoryFile, identify::identify_memory_record};
    let record = crate::identification::experiment::simulate_setup(system, setup, progress)?;
    let fit = identify_memory_record(
        Some(system),
        &record,
        setup.fit_start,
        setup.fit_end,
        options,
    )?;
    let signal = SignalRecord::Generated {
        description: setup.signal.describe(),
        signal: setup.signal.clone(),
        duration: setup.fit_end,
        output_dt: setup.output_dt,
        fit_start: setup.fit_start,
        fit_end: setup.fit_end,
    };
    let file = MemoryFile::from_fit(&fit, Some(system.clone()), signal);
    Ok(IdentifiedMemory { fit, record, file })
}
