//! `mooring report`: the paper's study reproduced end to end.
//!
//! On the three example systems ([`cases::System`]) the report
//! 1. simulates, once each, every distinct (system, excitation) of the study with the
//!    lumped-mass model ([`mooring_fmu::physics::lumped::simulate`]), in parallel (rayon);
//! 2. identifies, on each of the nine identification records ([`cases::cases`]), the order-3,
//!    order-5 and pruned order-3 models ([`mooring_fmu::identification::fit`]) and the linear baseline
//!    (`a1 x + a3 v + a4 a`, fitted on the same record);
//! 3. fits the static coefficients: odd polynomials (x, x^3 and x, x^3, x^5) of the
//!    catenary's `R(x)` over the case's offset range (drift amplitude + multisine peak);
//! 4. compares, on the identification record and on every validation and cross-case
//!    record ([`cases::predictions`]), each model (order 3, order 5, pruned, quasi-static
//!    catenary `R(x(t))`, linear, and the memory model, identified on the same
//!    record with its time constants chosen on the held-out end of the window) with the
//!    lumped-mass reaction, by
//!    [`mooring_fmu::identification::metrics::metrics`] (the numbers of `mooring predict`);
//! 5. writes `index.md`, `index.html`, `results.json` and the PNG figures ([`write`](fn@write)).
//!
//! Every record starts from rest with the C2 ramp-in of [`mooring_fmu::identification::signal`]; the ramp is
//! dropped before fitting and comparing. Units: SI in the data and JSON (N, m, s); kN in the
//! figures and tables where marked.
//!
//! The module sits at the end of the data flow: nothing else in the library uses it.

pub mod cases;
mod document;
mod figures;
mod json;
mod residual;
mod results;

pub use results::{CaseModels, CaseResult, ModelKind, Report, Run, RunKind, SystemSummary};

use cases::{Case, Excitation, Prediction, System};
use mooring_fmu::identification::basis::{odd_terms, Term};
use mooring_fmu::identification::coefficients::SignalRecord;
use mooring_fmu::identification::equivalent::EquivalentModel;
use mooring_fmu::identification::experiment::{simulate_setup, Setup};
use mooring_fmu::identification::fit::{fit, fit_curve, fit_pruned, Fit};
use mooring_fmu::identification::memory::file::MemoryFile;
use mooring_fmu::identification::memory::identify::{identify_memory_record, MemoryOptions};
use mooring_fmu::identification::metrics::{metrics, Metrics};
use mooring_fmu::io::config::SystemConfig;
use mooring_fmu::io::dataset::Dataset;
use mooring_fmu::model::host::run_samples;
use mooring_fmu::physics::lumped;
use mooring_fmu::physics::statics::StaticSystem;
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Why the report could not be made.
#[derive(Clone, Debug, PartialEq)]
pub struct ReportError(pub String);

impl fmt::Display for ReportError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for ReportError {}

fn err(context: &str) -> impl Fn(&dyn fmt::Display) -> ReportError + '_ {
    move |e| ReportError(format!("{context}: {e}"))
}

/// Where progress goes (e.g. a progress bar). Called from several threads.
pub trait Progress: Sync {
    /// The total amount of work, in the units of [`Progress::advance`].
    fn set_total(&self, total: u64);
    /// `amount` more units are done.
    fn advance(&self, amount: u64);
}

/// Progress that goes nowhere.
pub struct NoProgress;

impl Progress for NoProgress {
    fn set_total(&self, _: u64) {}
    fn advance(&self, _: u64) {}
}

/// Progress units of one lumped-mass simulation.
const SIM_UNITS: u64 = 100;

/// The parameters of a report.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    /// Smoke-test mode (short records, coarse lines).
    pub quick: bool,
    /// Ramp-in duration [s], dropped before fitting and comparing.
    pub ramp: f64,
    /// Record length after the ramp of a signal with the multisine [s] (800 s: one period).
    pub multisine_record: f64,
    /// Least record length after the ramp of a pure-sinusoid signal [s] (rounded up to whole
    /// periods of its longest tone).
    pub sine_record: f64,
    /// Sample interval of the records [s].
    pub output_dt: f64,
    /// Segments per line (overrides the examples' 20), when set.
    pub segments: Option<usize>,
    /// Peak of the identification multisine [m].
    pub multisine_peak: f64,
    /// Pruning tolerance: the pruned model's NRMSE is at most `(1 + tol)` times the full
    /// order-3 model's [-].
    pub prune_tolerance: f64,
    /// Length of the time-trace window of the figures, from the end of the ramp [s].
    pub trace_window: f64,
    /// Upper frequency of the spectrum figures [Hz].
    pub psd_max_frequency: f64,
}

impl Settings {
    /// The full study: docs/method.md's records (one 800 s multisine period; sinusoids over at
    /// least 600 s), the examples' 20 segments per line.
    pub fn full() -> Settings {
        Settings {
            quick: false,
            ramp: 40.0,
            multisine_record: 800.0,
            sine_record: 600.0,
            output_dt: 0.05,
            segments: None,
            multisine_peak: mooring_fmu::identification::signal::DEFAULT_MULTISINE_PEAK,
            prune_tolerance: 0.05,
            trace_window: 200.0,
            psd_max_frequency: 0.3,
        }
    }

    /// The smoke test: 200 s records after the ramp, 10 segments per line, 0.1 s samples.
    pub fn quick() -> Settings {
        Settings {
            quick: true,
            multisine_record: 200.0,
            sine_record: 200.0,
            output_dt: 0.1,
            segments: Some(10),
            ..Settings::full()
        }
    }
}

/// A distinct lumped-mass simulation: system and excitation.
#[derive(Clone, Debug, PartialEq)]
struct SimKey {
    system: System,
    excitation: Excitation,
}

/// The distinct simulations of the study, in first-use order.
fn plan() -> Vec<SimKey> {
    let mut keys: Vec<SimKey> = Vec::new();
    let case_list = cases::cases();
    let system_of = |code: &str| {
        case_list
            .iter()
            .find(|c| c.code == code)
            .map(|c| c.system)
            .expect("predictions name known cases")
    };
    let wanted = case_list.iter().map(|c| (c.system, c.excitation())).chain(
        cases::predictions()
            .into_iter()
            .map(|p| (system_of(&p.case), p.excitation)),
    );
    for (system, excitation) in wanted {
        let k = SimKey { system, excitation };
        if !keys.contains(&k) {
            keys.push(k);
        }
    }
    keys
}

/// Number of figures [`write`] draws for a report with `runs` runs.
fn figure_count(runs: usize) -> u64 {
    2 * runs as u64 + 2
}

/// Total progress units of [`generate`].
fn total_units() -> u64 {
    let runs = cases::cases().len() + cases::predictions().len();
    plan().len() as u64 * SIM_UNITS + runs as u64 + figure_count(runs)
}

/// Run the whole study (in the current rayon pool) and write it to `out`; returns the report.
pub fn generate(
    settings: &Settings,
    out: &Path,
    progress: &dyn Progress,
) -> Result<Report, ReportError> {
    progress.set_total(total_units());
    let report = run(settings, progress)?;
    write(&report, out, progress)?;
    Ok(report)
}

fn load_systems(settings: &Settings) -> Result<BTreeMap<System, SystemConfig>, ReportError> {
    System::ALL
        .iter()
        .map(|&s| {
            let mut cfg = s
                .config()
                .map_err(|e| ReportError(format!("example {}: {e}", s.name())))?;
            if let Some(n) = settings.segments {
                cfg = cfg.with_segments(n);
                cfg.validate()
                    .map_err(|e| ReportError(format!("example {}: {e}", s.name())))?;
            }
            Ok((s, cfg))
        })
        .collect()
}

/// A simulated record: the whole run from rest (the memory model's filters need it) and the
/// analysed window after the ramp.
struct Record {
    all: Dataset,
    window: Dataset,
    setup: Setup,
}

/// Simulate `excitation` on `cfg`; the record after the ramp and the whole run.
fn simulate(
    cfg: &SystemConfig,
    excitation: &Excitation,
    settings: &Settings,
    progress: &dyn Progress,
) -> Result<Record, ReportError> {
    let signal = excitation.signal(settings.ramp, settings.multisine_peak);
    signal.validate().map_err(|e| ReportError(e.to_string()))?;
    let length = excitation.record_length(settings.multisine_record, settings.sine_record);
    let duration = settings.ramp + length;
    let reported = AtomicU64::new(0);
    let on_progress = |f: f64| {
        let now = (f.clamp(0.0, 1.0) * SIM_UNITS as f64) as u64;
        let before = reported.fetch_max(now, Ordering::Relaxed);
        if now > before {
            progress.advance(now - before);
        }
    };
    // Exactly as `mooring identify` does it (experiment::identify_system, through identification::pipeline): the same run and
    // the same fitted window `[ramp, ramp + length)`.
    let setup = Setup {
        signal,
        output_dt: settings.output_dt,
        fit_start: settings.ramp,
        fit_end: duration,
    };
    let all = simulate_setup(cfg, &setup, &on_progress).map_err(|e| {
        ReportError(format!(
            "lumped-mass run of {} under {}: {e}",
            cfg.name,
            excitation.describe()
        ))
    })?;
    Ok(Record {
        window: all.window(setup.fit_start, setup.fit_end),
        all,
        setup,
    })
}

/// Odd polynomial fit of the catenary's R(x) over `[-range, range]` with `terms`.
fn static_fit(sys: &StaticSystem, range: f64, terms: &[Term]) -> Result<Fit, ReportError> {
    let curve = sys
        .curve(range, 401)
        .map_err(|e| ReportError(format!("static curve: {e}")))?;
    fit_curve(&curve, terms).map_err(|e| ReportError(format!("static fit: {e}")))
}

fn identify_case(
    rec: &Record,
    cfg: &SystemConfig,
    sys: &StaticSystem,
    case: &Case,
    settings: &Settings,
) -> Result<CaseModels, ReportError> {
    let data = &rec.window;
    let ctx = format!("identification of {}", case.code);
    let (fit_start, fit_end) = (rec.setup.fit_start, rec.setup.fit_end);
    let memory = identify_memory_record(
        Some(cfg),
        &rec.all,
        fit_start,
        fit_end,
        &MemoryOptions::default(),
    )
    .map_err(|e| err(&ctx)(&e))?;
    let signal = SignalRecord::Generated {
        description: rec.setup.signal.describe(),
        signal: rec.setup.signal.clone(),
        duration: fit_end,
        output_dt: rec.setup.output_dt,
        fit_start,
        fit_end,
    };
    let terms = |order: u8| odd_terms(order).expect("orders 1, 3 and 5 exist");
    let range = case.offset_range(settings.multisine_peak);
    Ok(CaseModels {
        order3: fit(&data.surge, &data.r, &terms(3)).map_err(|e| err(&ctx)(&e))?,
        order5: fit(&data.surge, &data.r, &terms(5)).map_err(|e| err(&ctx)(&e))?,
        pruned: fit_pruned(&data.surge, &data.r, &terms(3), settings.prune_tolerance)
            .map_err(|e| err(&ctx)(&e))?,
        linear: fit(&data.surge, &data.r, &terms(1)).map_err(|e| err(&ctx)(&e))?,
        static3: static_fit(sys, range, &[[1, 0, 0], [3, 0, 0]])?,
        static5: static_fit(sys, range, &[[1, 0, 0], [3, 0, 0], [5, 0, 0]])?,
        memory: Box::new(MemoryFile::from_fit(&memory, Some(cfg.clone()), signal)),
    })
}

/// Every model's response to the record's window and its metrics. The memory model is driven
/// through the whole record from rest (as a host drives it) and compared on the window.
fn evaluate(
    models: &CaseModels,
    sys: &StaticSystem,
    rec: &Record,
    ctx: &str,
) -> Result<Vec<(ModelKind, Vec<f64>, Metrics)>, ReportError> {
    let data = &rec.window;
    ModelKind::ALL
        .iter()
        .map(|&kind| {
            let response: Vec<f64> = match models.identified(kind) {
                None if kind == ModelKind::Memory => {
                    let mut m = models.memory.model().map_err(|e| err(ctx)(&e))?;
                    let all = run_samples(&mut m, &rec.all.t, &rec.all.surge, &|_| {})
                        .map_err(|e| err(ctx)(&e))?;
                    let k0 = rec.all.t.partition_point(|&t| t < rec.setup.fit_start);
                    all[k0..k0 + data.t.len()].to_vec()
                }
                Some(f) => {
                    let m = EquivalentModel::new(f.terms.clone(), f.coefficients.clone())
                        .map_err(|e| err(ctx)(&e))?;
                    data.surge
                        .iter()
                        .map(|&s| m.evaluate(s).newtons())
                        .collect()
                }
                None => data
                    .surge
                    .iter()
                    .map(|s| sys.reaction(s.x))
                    .collect::<Result<_, _>>()
                    .map_err(|e| err(ctx)(&e))?,
            };
            let m = metrics(&data.r, &response).map_err(|e| err(ctx)(&e))?;
            Ok((kind, response, m))
        })
        .collect()
}

/// Run the study (simulations, fits, comparisons) in the current rayon pool.
pub fn run(settings: &Settings, progress: &dyn Progress) -> Result<Report, ReportError> {
    let start = std::time::Instant::now();
    let configs = load_systems(settings)?;
    let statics: BTreeMap<System, StaticSystem> = configs
        .iter()
        .map(|(&s, c)| (s, StaticSystem::new(c)))
        .collect();
    let keys = plan();
    let records: Vec<Record> = keys
        .par_iter()
        .map(|k| simulate(&configs[&k.system], &k.excitation, settings, progress))
        .collect::<Result<_, _>>()?;
    let record = |system: System, ex: &Excitation| -> &Record {
        let i = keys
            .iter()
            .position(|k| k.system == system && &k.excitation == ex)
            .expect("every record of the study is planned");
        &records[i]
    };

    let all_predictions = cases::predictions();
    let case_list = cases::cases();
    let results: Vec<CaseResult> = case_list
        .par_iter()
        .map(|case| {
            let sys = &statics[&case.system];
            let ex = case.excitation();
            let data = record(case.system, &ex);
            let models = identify_case(data, &configs[&case.system], sys, case, settings)?;
            let mut runs = Vec::new();
            let ident = Run {
                key: "identification".into(),
                label: "identification".into(),
                kind: RunKind::Identification,
                signal: ex.signal(settings.ramp, settings.multisine_peak),
                models: evaluate(&models, sys, data, &case.code)?,
                excitation: ex,
                data: data.window.clone(),
            };
            progress.advance(1);
            runs.push(ident);
            let mine: Vec<&Prediction> = all_predictions
                .iter()
                .filter(|p| p.case == case.code)
                .collect();
            let predicted: Vec<Run> = mine
                .par_iter()
                .map(|p| {
                    let data = record(case.system, &p.excitation);
                    let ctx = format!("{} predicting {}", case.code, p.key);
                    let r = Run {
                        key: p.key.clone(),
                        label: p.label.clone(),
                        kind: RunKind::Prediction(p.kind),
                        signal: p.excitation.signal(settings.ramp, settings.multisine_peak),
                        models: evaluate(&models, sys, data, &ctx)?,
                        excitation: p.excitation.clone(),
                        data: data.window.clone(),
                    };
                    progress.advance(1);
                    Ok(r)
                })
                .collect::<Result<_, ReportError>>()?;
            runs.extend(predicted);
            Ok(CaseResult {
                offset_range: case.offset_range(settings.multisine_peak),
                case: case.clone(),
                models,
                runs,
            })
        })
        .collect::<Result<_, ReportError>>()?;

    let largest = results.iter().map(|c| c.offset_range).fold(0.0, f64::max);
    let systems = System::ALL
        .iter()
        .map(|&s| {
            let cfg = &configs[&s];
            let st = &statics[&s];
            let ctx = format!("static properties of {}", s.name());
            let pretension = st.pretensions().map_err(|e| err(&ctx)(&e))?[0];
            let lt = cfg.line_type(0);
            let mgh = lt.mass_per_length * cfg.environment.gravity * cfg.environment.water_depth;
            let line = &cfg.lines[0];
            Ok(SystemSummary {
                system: s,
                anchor_distance: (line.fairlead[0] - line.anchor[0])
                    .hypot(line.fairlead[1] - line.anchor[1]),
                pretension,
                pretension_ratio: pretension / mgh,
                stiffness: st.stiffness(0.0).map_err(|e| err(&ctx)(&e))?,
                curve: st.curve(largest, 181).map_err(|e| err(&ctx)(&e))?,
            })
        })
        .collect::<Result<_, ReportError>>()?;
    Ok(Report {
        settings: settings.clone(),
        time_steps: configs
            .iter()
            .map(|(&s, c)| (s, lumped::LumpedMass::stable_time_step(c)))
            .collect(),
        systems,
        cases: results,
        simulations: keys.len(),
        compute_seconds: start.elapsed().as_secs_f64(),
    })
}

/// Paths of the files [`write`](fn@write) produces, relative to the output directory.
#[derive(Clone, Debug, PartialEq)]
pub struct Outputs {
    /// `index.md`, `index.html`, `results.json`.
    pub documents: Vec<PathBuf>,
    /// `figures/*.png`.
    pub figures: Vec<PathBuf>,
}

/// Write the figures, `index.md`, `index.html` and `results.json` into `out` (created): all
/// staged first, then renamed into place together, so a failure leaves an earlier report in
/// `out` whole ([`mooring_fmu::io::output`]).
pub fn write(report: &Report, out: &Path, progress: &dyn Progress) -> Result<Outputs, ReportError> {
    let staged = mooring_fmu::io::output::Outputs::new();
    let figs = figures::draw_all(report, out, &staged, progress)?;
    let doc = document::build(report, &figs);
    let files = [
        ("index.md", doc.markdown()),
        (
            "index.html",
            doc.html("mooring-fmu: equivalent-force model study"),
        ),
        ("results.json", json::results(report).to_string()),
    ];
    let failed = |e: mooring_fmu::io::output::WriteError| ReportError(e.to_string());
    for (name, text) in &files {
        staged
            .add(&out.join(name), text.as_bytes())
            .map_err(failed)?;
    }
    staged.commit().map_err(failed)?;
    Ok(Outputs {
        documents: files.iter().map(|f| PathBuf::from(f.0)).collect(),
        figures: figs.all(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 9 identification records plus the distinct validation signals: the slack system's
    /// three sinusoids and two-tone signal, the moderate system's two-tone signal; the other
    /// predictions reuse identification records.
    #[test]
    fn every_record_is_simulated_once() {
        let p = plan();
        assert_eq!(p.len(), 14);
        for (i, a) in p.iter().enumerate() {
            assert!(!p[i + 1..].contains(a), "{a:?} planned twice");
        }
        assert_eq!(total_units(), 14 * SIM_UNITS + 24 + 50);
    }

    #[test]
    fn model_keys_are_distinct() {
        let keys: std::collections::BTreeSet<_> = ModelKind::ALL.iter().map(|m| m.key()).collect();
        assert_eq!(keys.len(), 6);
    }
}
