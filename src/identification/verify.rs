//! The re-evaluation of a coefficient file's recorded fits: each fit's metrics computed again
//! from the file's own model on the identification record the file describes, for
//! `fmu-build --coefficients` to compare with what the file records ([`differences`]).
//!
//! The record:
//! * a generated signal (`signal.source = generated`; every version-3 file): the lumped-mass
//!   run of the file's system under the recorded signal, sample interval and window
//!   ([`simulate_setup`]; a spread's canonical lines under its recorded line experiment,
//!   [`line_record`]): the identification's own record, computed again (a fraction of a
//!   second to a few seconds), with the strain check of the identification;
//! * a data file (`signal.source = data`): the CSV the file names, read again (relative to the
//!   working directory, else to the coefficient file's folder).
//!
//! The metrics are computed as the identification computes them: version 1 the polynomial at
//! the window's samples; version 2 the memory model driven through the whole record as a host
//! drives it, its force compared on the window; version 3 each line model's in-line and
//! transverse models so, its vertical table, and the table plus the vertical remainder. So a
//! file as written reproduces its metrics to rounding (measured: exactly, on the machine that
//! wrote it), and an edited coefficient or metric does not.

use crate::identification::coefficients::{CoefficientFile, SignalRecord};
use crate::identification::experiment::{simulate_setup, Setup};
use crate::identification::memory::file::{MemoryFile, ModelFile};
use crate::identification::memory::quasistatic::Quantity;
use crate::identification::metrics::{metrics, Metrics};
use crate::identification::spread::file::{AnyModelFile, LineModelFile, SpreadFile};
use crate::identification::spread::identify::line_record;
use crate::identification::spread::lines::{DistinctLines, LineClass};
use crate::io::config::SystemConfig;
use crate::io::dataset::Dataset;
use crate::model::host::run_samples;
use crate::model::ForceModel;
use rayon::prelude::*;
use std::path::{Path, PathBuf};

/// The largest difference between a recorded metric and its re-evaluation, relative: to the
/// larger of the two and 1 for the dimensionless ones (NRMSE, R^2, the relative errors), to
/// the larger of the two and the reference's standard deviation for the forces.
pub const TOLERANCE: f64 = 1e-6;

/// One fit, recorded and re-evaluated.
#[derive(Clone, Debug, PartialEq)]
pub struct Reevaluated {
    /// Which fit (as [`crate::identification::quality::recorded_fits`] labels it; a spread's
    /// vertical table is `model K (lines ...) vertical table`).
    pub label: String,
    /// The metrics the file records.
    pub recorded: Metrics,
    /// The metrics computed again.
    pub reevaluated: Metrics,
}

/// What differs between `recorded` and `reevaluated` beyond [`TOLERANCE`], one item per
/// metric (empty when they agree).
pub fn differences(recorded: &Metrics, reevaluated: &Metrics) -> Vec<String> {
    let mut out = Vec::new();
    if recorded.samples != reevaluated.samples {
        out.push(format!(
            "samples: recorded {}, re-evaluated {}",
            recorded.samples, reevaluated.samples
        ));
    }
    let scale = reevaluated.std_reference.abs();
    let (r, e) = (recorded, reevaluated);
    let fields = [
        ("nrmse", r.nrmse, e.nrmse, 1.0),
        ("r_squared", r.r_squared, e.r_squared, 1.0),
        (
            "relative_std_error",
            r.relative_std_error,
            e.relative_std_error,
            1.0,
        ),
        (
            "relative_peak_error",
            r.relative_peak_error,
            e.relative_peak_error,
            1.0,
        ),
        ("std_reference", r.std_reference, e.std_reference, scale),
        ("std_model", r.std_model, e.std_model, scale),
        ("peak_reference", r.peak_reference, e.peak_reference, scale),
        ("peak_model", r.peak_model, e.peak_model, scale),
        ("rms_error", r.rms_error, e.rms_error, scale),
    ];
    for (name, a, b, floor) in fields {
        let tol = TOLERANCE * a.abs().max(b.abs()).max(floor);
        let same = a == b || (a.is_finite() && b.is_finite() && (a - b).abs() <= tol);
        if !same {
            out.push(format!("{name}: recorded {a:e}, re-evaluated {b:e}"));
        }
    }
    out
}

fn err<E: std::fmt::Display>(what: &str) -> impl Fn(E) -> String + '_ {
    move |e| format!("{what}: {e}")
}

/// The rows `[fit_start, fit_end)` of the sample times `t`.
fn rows(t: &[f64], fit_start: f64, fit_end: f64) -> std::ops::Range<usize> {
    let a = t.partition_point(|&s| s < fit_start);
    a..t.partition_point(|&s| s < fit_end).max(a)
}

/// The record a version-1 or -2 file names, and its window `[start, end)`: the lumped-mass
/// run of a generated signal, or the data file (`base`: the coefficient file's folder).
fn record_of(
    system: Option<&SystemConfig>,
    signal: &SignalRecord,
    base: Option<&Path>,
) -> Result<(Dataset, f64, f64), String> {
    match signal {
        SignalRecord::Generated {
            signal,
            duration,
            output_dt,
            fit_start,
            fit_end,
            ..
        } => {
            let Some(system) = system else {
                return Err("a generated signal without its system: nothing to simulate".into());
            };
            if duration != fit_end {
                return Err(format!(
                    "signal.duration {duration} s differs from signal.fit_end {fit_end} s (the \
                     identification simulates to the window's end)"
                ));
            }
            let setup = Setup {
                signal: signal.clone(),
                output_dt: *output_dt,
                fit_start: *fit_start,
                fit_end: *fit_end,
            };
            let rec = simulate_setup(system, &setup, &|_| {}).map_err(|e| e.to_string())?;
            Ok((rec, *fit_start, *fit_end))
        }
        SignalRecord::Data {
            file, fit_start, ..
        } => {
            let given = PathBuf::from(file);
            let mut tried = vec![given.clone()];
            if given.is_relative() {
                if let Some(b) = base {
                    tried.push(b.join(&given));
                }
            }
            let Some(path) = tried.iter().find(|p| p.is_file()) else {
                return Err(format!(
                    "the data file it was fitted to is not found (looked for {})",
                    tried
                        .iter()
                        .map(|p| p.display().to_string())
                        .collect::<Vec<_>>()
                        .join(" and ")
                ));
            };
            let data = Dataset::read_csv(path).map_err(|e| e.to_string())?;
            Ok((data, *fit_start, f64::INFINITY))
        }
    }
}

/// A version-1 file's fit on its record.
fn polynomial(f: &CoefficientFile, base: Option<&Path>) -> Result<Metrics, String> {
    let (rec, start, end) = record_of(f.system.as_ref(), &f.signal, base)?;
    let w = rows(&rec.t, start, end);
    let model = f.model();
    let predicted: Vec<f64> = rec.surge[w.clone()]
        .iter()
        .map(|&s| model.evaluate(s).0)
        .collect();
    metrics(&rec.r[w], &predicted).map_err(|e| e.to_string())
}

/// `model` driven through the record `(t, surge)` from its first sample, its force on `w`.
fn driven(
    model: &mut dyn ForceModel,
    rec: &Dataset,
    w: std::ops::Range<usize>,
) -> Result<Vec<f64>, String> {
    let out = run_samples(model, &rec.t, &rec.surge, &|_| {}).map_err(|e| e.to_string())?;
    Ok(out[w].to_vec())
}

/// A version-2 file's fit on its record.
fn memory(f: &MemoryFile, base: Option<&Path>) -> Result<Metrics, String> {
    let (rec, start, end) = record_of(f.system.as_ref(), &f.signal, base)?;
    let w = rows(&rec.t, start, end);
    let mut model = f.model()?;
    let predicted = driven(&mut model, &rec, w.clone())?;
    metrics(&rec.r[w], &predicted).map_err(|e| e.to_string())
}

/// A line model's four fits on its canonical line's record under the file's experiment.
fn line(
    s: &SpreadFile,
    k: usize,
    m: &LineModelFile,
    class: &LineClass,
) -> Result<Vec<Reevaluated>, String> {
    let at = |part: &str| format!("model {k} (lines {}) {part}", m.members.join(", "));
    let rec = line_record(class, &s.setup, &|_| {}).map_err(|e| e.to_string())?;
    let w = rows(&rec.inline.t, s.setup.fit_start, s.setup.fit_end);
    let mut out = Vec::new();
    for (part, file, data) in [
        ("in-line", &m.inline, &rec.inline),
        ("transverse", &m.transverse, &rec.transverse),
    ] {
        let mut model = file.model().map_err(err(part))?;
        let predicted = driven(&mut model, data, w.clone())?;
        out.push(Reevaluated {
            label: at(part),
            recorded: file.fit.metrics.clone(),
            reevaluated: metrics(&data.r[w.clone()], &predicted).map_err(|e| e.to_string())?,
        });
    }
    let table = m
        .vertical
        .table(&class.canonical, Quantity::Vertical)
        .map_err(err("vertical"))?;
    let q: Vec<f64> = rec.inline.surge[w.clone()]
        .iter()
        .map(|s| table.eval(s.x))
        .collect::<Result<_, _>>()
        .map_err(err("vertical"))?;
    let reference = &rec.vertical[w.clone()];
    out.push(Reevaluated {
        label: at("vertical table"),
        recorded: m.vertical_fit.clone(),
        reevaluated: metrics(reference, &q).map_err(|e| e.to_string())?,
    });
    if let Some(vr) = &m.vertical_remainder {
        let mut model = vr.remainder.model().map_err(err("vertical remainder"))?;
        let remainder = driven(&mut model, &rec.inline, w)?;
        let modelled: Vec<f64> = q.iter().zip(&remainder).map(|(a, b)| a + b).collect();
        out.push(Reevaluated {
            label: at("vertical"),
            recorded: vr.fit.clone(),
            reevaluated: metrics(reference, &modelled).map_err(|e| e.to_string())?,
        });
    }
    Ok(out)
}

/// Every fit of `f` re-evaluated on the record it describes (module docs); `base` is the
/// coefficient file's folder (where a relative data file is looked for after the working
/// directory). An error says why the record cannot be had or the model not be run.
pub fn reevaluate(f: &AnyModelFile, base: Option<&Path>) -> Result<Vec<Reevaluated>, String> {
    let one = |recorded: &Metrics, e: Metrics| {
        vec![Reevaluated {
            label: "fit".into(),
            recorded: recorded.clone(),
            reevaluated: e,
        }]
    };
    match f {
        AnyModelFile::Surge(ModelFile::Equivalent(c)) => {
            Ok(one(&c.fit.metrics, polynomial(c, base)?))
        }
        AnyModelFile::Surge(ModelFile::Memory(m)) => Ok(one(&m.fit.metrics, memory(m, base)?)),
        AnyModelFile::Spread(s) => {
            let grouped = DistinctLines::of(&s.system);
            let parts = s
                .models
                .par_iter()
                .zip(&grouped.models)
                .enumerate()
                .map(|(k, (m, class))| line(s, k, m, class))
                .collect::<Result<Vec<_>, _>>()?;
            Ok(parts.into_iter().flatten().collect())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn m(nrmse: f64, std_model: f64) -> Metrics {
        Metrics {
            samples: 100,
            std_reference: 1e5,
            std_model,
            relative_std_error: (std_model - 1e5) / 1e5,
            peak_reference: 2e5,
            peak_model: 2e5,
            relative_peak_error: 0.0,
            rms_error: nrmse * 1e5,
            nrmse,
            r_squared: 1.0 - nrmse * nrmse,
        }
    }

    #[test]
    fn differences_beyond_the_tolerance_only() {
        let a = m(0.05, 1e5);
        assert!(differences(&a, &a).is_empty());
        let mut near = a.clone();
        near.nrmse *= 1.0 + 1e-9;
        near.std_model += 1e-3;
        assert!(
            differences(&a, &near).is_empty(),
            "{:?}",
            differences(&a, &near)
        );
        let b = m(0.79, 1e5);
        let d = differences(&a, &b);
        assert!(
            d.iter().any(|s| s.starts_with("nrmse: recorded 5e-2")),
            "{d:?}"
        );
        assert!(d.iter().any(|s| s.starts_with("r_squared")), "{d:?}");
        let mut nan = a.clone();
        nan.std_model = f64::NAN;
        assert_eq!(differences(&a, &nan).len(), 1);
        let mut inf = a.clone();
        inf.nrmse = f64::INFINITY;
        assert!(differences(&a, &inf)[0].starts_with("nrmse"));
        let mut fewer = a.clone();
        fewer.samples = 99;
        assert!(differences(&a, &fewer)[0].starts_with("samples"));
    }
}
