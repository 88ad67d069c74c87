//! The report's results: the models compared, each system's static summary, each record's
//! responses and metrics, each case's fits, and the whole study ([`Report`]).

use super::cases::{Case, Excitation, PredictionKind, System};
use super::Settings;
use mooring_fmu::identification::fit::Fit;
use mooring_fmu::identification::memory::file::MemoryFile;
use mooring_fmu::identification::metrics::Metrics;
use mooring_fmu::identification::signal::Signal;
use mooring_fmu::io::dataset::Dataset;
use std::collections::BTreeMap;

/// The six models compared.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ModelKind {
    /// Identified, all 13 odd terms up to degree 3.
    Order3,
    /// Identified, all 34 odd terms up to degree 5.
    Order5,
    /// Identified order 3, pruned by backward elimination.
    Pruned,
    /// Quasi-static: the catenary's `R(x(t))`.
    Static,
    /// `a1 x + a3 v + a4 a`, fitted on the identification record.
    Linear,
    /// The memory model: exact quasi-static part plus filtered-velocity memory,
    /// identified on the same record.
    Memory,
}

impl ModelKind {
    /// All six, in table order.
    pub const ALL: [ModelKind; 6] = [
        ModelKind::Order3,
        ModelKind::Order5,
        ModelKind::Pruned,
        ModelKind::Static,
        ModelKind::Linear,
        ModelKind::Memory,
    ];

    /// Key in `results.json`.
    pub fn key(self) -> &'static str {
        match self {
            ModelKind::Order3 => "order3",
            ModelKind::Order5 => "order5",
            ModelKind::Pruned => "pruned",
            ModelKind::Static => "static",
            ModelKind::Linear => "linear",
            ModelKind::Memory => "memory",
        }
    }

    /// Name in tables and legends.
    pub fn label(self) -> &'static str {
        match self {
            ModelKind::Order3 => "order 3",
            ModelKind::Order5 => "order 5",
            ModelKind::Pruned => "order 3 pruned",
            ModelKind::Static => "quasi-static",
            ModelKind::Linear => "linear",
            ModelKind::Memory => "memory",
        }
    }
}

/// A system's static properties.
#[derive(Clone, Debug, PartialEq)]
pub struct SystemSummary {
    /// The system.
    pub system: System,
    /// Horizontal anchor-fairlead distance of the first line, HD [m].
    pub anchor_distance: f64,
    /// Pretension of the first line at the mean position, T0 [N].
    pub pretension: f64,
    /// `T0 / (m g H)` with m the mass in air [-].
    pub pretension_ratio: f64,
    /// Static surge stiffness at the mean position [N/m].
    pub stiffness: f64,
    /// The static curve `(x [m], R [N])` over the largest offset range of the study.
    pub curve: Vec<(f64, f64)>,
}

/// What is compared on one record.
#[derive(Clone, Debug, PartialEq)]
pub enum RunKind {
    /// The case's identification record.
    Identification,
    /// A validation signal or a cross-case prediction.
    Prediction(PredictionKind),
}

/// One record and every model's response to it.
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    /// Key within the case: `identification`, `signal1`..., or a case code (cross-case).
    pub key: String,
    /// Label for tables.
    pub label: String,
    /// What it is.
    pub kind: RunKind,
    /// The excitation.
    pub excitation: Excitation,
    /// The imposed signal (with its ramp).
    pub signal: Signal,
    /// The analysed record after the ramp (lumped-mass reaction `r` [N]).
    pub data: Dataset,
    /// Each model's reaction [N] on the record's samples and its metrics against the
    /// lumped-mass reaction, in [`ModelKind::ALL`] order.
    pub models: Vec<(ModelKind, Vec<f64>, Metrics)>,
}

impl Run {
    /// The metrics of `model`.
    pub fn metrics(&self, model: ModelKind) -> &Metrics {
        &self
            .models
            .iter()
            .find(|m| m.0 == model)
            .expect("every model is evaluated on every run")
            .2
    }

    /// The reaction history of `model` [N].
    pub fn response(&self, model: ModelKind) -> &[f64] {
        &self
            .models
            .iter()
            .find(|m| m.0 == model)
            .expect("every model is evaluated on every run")
            .1
    }
}

/// The identified and static coefficients of a case.
#[derive(Clone, Debug, PartialEq)]
pub struct CaseModels {
    /// Order 3 (13 terms).
    pub order3: Fit,
    /// Order 5 (34 terms).
    pub order5: Fit,
    /// Order 3, pruned.
    pub pruned: Fit,
    /// Linear (a1, a3, a4).
    pub linear: Fit,
    /// Static cubic: x, x^3 fitted to the catenary's R(x).
    pub static3: Fit,
    /// Static quintic: x, x^3, x^5 fitted to the catenary's R(x).
    pub static5: Fit,
    /// The memory model identified on the same record, as its version-2 file
    /// (time constants, identified range, coefficients, fit report).
    pub memory: Box<MemoryFile>,
}

impl CaseModels {
    /// The fit behind an identified polynomial `model` (`None` for the quasi-static and the
    /// memory model).
    pub fn identified(&self, model: ModelKind) -> Option<&Fit> {
        match model {
            ModelKind::Order3 => Some(&self.order3),
            ModelKind::Order5 => Some(&self.order5),
            ModelKind::Pruned => Some(&self.pruned),
            ModelKind::Linear => Some(&self.linear),
            ModelKind::Static | ModelKind::Memory => None,
        }
    }
}

/// Everything about one identification case.
#[derive(Clone, Debug, PartialEq)]
pub struct CaseResult {
    /// The case.
    pub case: Case,
    /// Its offset range [m] (static fits are over `[-range, range]`).
    pub offset_range: f64,
    /// The coefficients.
    pub models: CaseModels,
    /// The identification run first, then the case's predictions.
    pub runs: Vec<Run>,
}

/// The whole study.
#[derive(Clone, Debug, PartialEq)]
pub struct Report {
    /// The parameters.
    pub settings: Settings,
    /// Lumped-mass time step used for each system [s].
    pub time_steps: BTreeMap<System, f64>,
    /// The systems' static properties.
    pub systems: Vec<SystemSummary>,
    /// The nine cases.
    pub cases: Vec<CaseResult>,
    /// Number of distinct lumped-mass simulations run.
    pub simulations: usize,
    /// Wall time of the computation (not of writing the files) [s].
    pub compute_seconds: f64,
}
