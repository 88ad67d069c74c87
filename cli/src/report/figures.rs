//! The report's PNG figures (forces in kN, spectra in kN^2 s), drawn in parallel.

use super::{ModelKind, Progress, Report, ReportError, Run};
use crate::plot::{self, Figure, Panel, Series, Style};
use mooring_fmu::identification::spectrum::periodogram;
use mooring_fmu::io::output::Outputs as Staged;
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Paths of the figures, relative to the report directory.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Figures {
    /// Static force-offset curves of the three systems.
    pub static_curves: PathBuf,
    /// Imposed kinematics of the first identification signal.
    pub kinematics: PathBuf,
    /// The identification case whose kinematics are shown.
    pub kinematics_case: String,
    /// `(case, run key)` -> (time trace, spectrum).
    pub runs: BTreeMap<(String, String), (PathBuf, PathBuf)>,
}

impl Figures {
    /// Every figure path.
    pub fn all(&self) -> Vec<PathBuf> {
        let mut v = vec![self.static_curves.clone(), self.kinematics.clone()];
        for (a, b) in self.runs.values() {
            v.push(a.clone());
            v.push(b.clone());
        }
        v
    }
}

/// Relative path of a run's figure.
fn run_path(case: &str, key: &str, what: &str) -> PathBuf {
    PathBuf::from(format!("figures/{case}_{key}_{what}.png"))
}

fn kn(v: &[f64]) -> Vec<f64> {
    v.iter().map(|r| r / 1e3).collect()
}

/// Time trace over the first `trace_window` s after the ramp: lumped mass, order 3, the
/// quasi-static and the memory model.
fn trace(staged: &Staged, path: &Path, case: &str, run: &Run, window: f64) -> Result<(), String> {
    let t0 = run.data.t.first().copied().unwrap_or(0.0);
    let t1 = (t0 + window).min(run.data.t.last().copied().unwrap_or(t0));
    let reference = kn(&run.data.r);
    let order3 = kn(run.response(ModelKind::Order3));
    let quasi = kn(run.response(ModelKind::Static));
    let memory = kn(run.response(ModelKind::Memory));
    let title = format!(
        "{case}, {}: {} - horizontal reaction",
        run.label,
        run.excitation.describe()
    );
    plot::lines(
        staged,
        path,
        &Figure {
            title: &title,
            x_label: "Time t [s]",
            y_label: "Reaction R [kN]",
            x_range: Some((t0, t1)),
            size: (1100, 480),
        },
        &[
            Series {
                label: "lumped mass".into(),
                x: &run.data.t,
                y: &reference,
            },
            Series {
                label: ModelKind::Order3.label().into(),
                x: &run.data.t,
                y: &order3,
            },
            Series {
                label: ModelKind::Static.label().into(),
                x: &run.data.t,
                y: &quasi,
            },
            Series {
                label: ModelKind::Memory.label().into(),
                x: &run.data.t,
                y: &memory,
            },
        ],
    )
}

/// Unsmoothed periodograms over the whole record, 0 to `fmax` Hz, log scale: the lumped-mass,
/// order-3 and memory reactions and the memory model's residual `R_memory - R_lm` (where its
/// error is, report section "Where the error is"); the legend gives the standard deviations.
fn psd(
    staged: &Staged,
    path: &Path,
    case: &str,
    run: &Run,
    dt: f64,
    fmax: f64,
) -> Result<(), String> {
    let reference = periodogram(&kn(&run.data.r), dt);
    let model = periodogram(&kn(run.response(ModelKind::Order3)), dt);
    let memory = periodogram(&kn(run.response(ModelKind::Memory)), dt);
    let residual: Vec<f64> = run
        .response(ModelKind::Memory)
        .iter()
        .zip(&run.data.r)
        .map(|(m, r)| (m - r) / 1e3)
        .collect();
    let error = periodogram(&residual, dt);
    // Floor at 1e-8 of the peak: the bins between the tones of a pure sinusoid hold only
    // rounding noise, which would otherwise stretch the log axis over many empty decades.
    let top = reference
        .density
        .iter()
        .chain(&model.density)
        .zip(reference.frequency.iter().chain(&model.frequency))
        .filter(|(_, &f)| f <= fmax)
        .map(|(d, _)| *d)
        .fold(0.0, f64::max);
    let floor = top * 1e-8;
    let clamp = |d: &[f64]| -> Vec<f64> { d.iter().map(|v| v.max(floor)).collect() };
    let (dr, dm) = (clamp(&reference.density), clamp(&model.density));
    let (dmem, derr) = (clamp(&memory.density), clamp(&error.density));
    let m = run.metrics(ModelKind::Order3);
    let title = format!("{case}, {}: spectrum of R", run.label);
    plot::lines_styled(
        staged,
        path,
        &Figure {
            title: &title,
            x_label: "Frequency f [Hz]",
            y_label: "PSD of R [kN^2 s]",
            x_range: Some((0.0, fmax)),
            size: (1100, 480),
        },
        &[
            Series {
                label: format!("lumped mass (std {:.1} kN)", m.std_reference / 1e3),
                x: &reference.frequency,
                y: &dr,
            },
            Series {
                label: format!(
                    "{} (std {:.1} kN)",
                    ModelKind::Order3.label(),
                    m.std_model / 1e3
                ),
                x: &model.frequency,
                y: &dm,
            },
            Series {
                label: format!(
                    "{} (std {:.1} kN)",
                    ModelKind::Memory.label(),
                    run.metrics(ModelKind::Memory).std_model / 1e3
                ),
                x: &memory.frequency,
                y: &dmem,
            },
            Series {
                label: format!(
                    "{} residual (RMS {:.1} kN)",
                    ModelKind::Memory.label(),
                    run.metrics(ModelKind::Memory).rms_error / 1e3
                ),
                x: &error.frequency,
                y: &derr,
            },
        ],
        Style { log_y: true },
    )
}

fn static_curves(staged: &Staged, path: &Path, report: &Report) -> Result<(), String> {
    let data: Vec<(String, Vec<f64>, Vec<f64>)> = report
        .systems
        .iter()
        .map(|s| {
            (
                format!(
                    "{} (HD {} m, T0/(m g H) {:.2})",
                    s.system.name(),
                    s.anchor_distance,
                    s.pretension_ratio
                ),
                s.curve.iter().map(|p| p.0).collect(),
                s.curve.iter().map(|p| p.1 / 1e3).collect(),
            )
        })
        .collect();
    let series: Vec<Series> = data
        .iter()
        .map(|(l, x, y)| Series {
            label: l.clone(),
            x,
            y,
        })
        .collect();
    plot::lines(
        staged,
        path,
        &Figure {
            title: "Static force-offset curves (elastic catenary, both lines)",
            x_label: "Surge offset x [m]",
            y_label: "Reaction R [kN]",
            x_range: None,
            size: (1000, 600),
        },
        &series,
    )
}

/// x, v, a of the identification signal of `case` over the ramp and the trace window.
fn kinematics(staged: &Staged, path: &Path, report: &Report, case: usize) -> Result<(), String> {
    let c = &report.cases[case];
    let run = &c.runs[0];
    let s = &report.settings;
    let end = s.ramp + s.trace_window;
    let n = (end / s.output_dt).round() as usize + 1;
    let t: Vec<f64> = (0..n).map(|k| k as f64 * s.output_dt).collect();
    let q: Vec<_> = t.iter().map(|&t| run.signal.eval(t)).collect();
    let x: Vec<f64> = q.iter().map(|q| q.x).collect();
    let v: Vec<f64> = q.iter().map(|q| q.v).collect();
    let a: Vec<f64> = q.iter().map(|q| q.a).collect();
    let title = format!(
        "Imposed fairlead motion, {} identification: {} (ramp-in {} s)",
        c.case.code,
        run.excitation.describe(),
        s.ramp
    );
    let one = |label: &str, y: &'static str, data| Panel {
        y_label: y,
        series: vec![Series {
            label: label.into(),
            x: &t,
            y: data,
        }],
    };
    plot::stacked(
        staged,
        path,
        &title,
        "Time t [s]",
        Some((0.0, end)),
        &[
            one("offset", "x [m]", &x),
            one("velocity", "v [m/s]", &v),
            one("acceleration", "a [m/s2]", &a),
        ],
        (1100, 800),
    )
}

/// Draw every figure for `out/figures/`, staged in `staged` (renamed into place with the
/// documents).
pub fn draw_all(
    report: &Report,
    out: &Path,
    staged: &Staged,
    progress: &dyn Progress,
) -> Result<Figures, ReportError> {
    let mut figs = Figures {
        static_curves: PathBuf::from("figures/static_curves.png"),
        kinematics_case: report.cases[0].case.code.clone(),
        ..Figures::default()
    };
    figs.kinematics = PathBuf::from(format!("figures/kinematics_{}.png", figs.kinematics_case));
    for c in &report.cases {
        for r in &c.runs {
            figs.runs.insert(
                (c.case.code.clone(), r.key.clone()),
                (
                    run_path(&c.case.code, &r.key, "trace"),
                    run_path(&c.case.code, &r.key, "psd"),
                ),
            );
        }
    }
    enum Job<'a> {
        Static,
        Kinematics,
        Trace(&'a str, &'a Run),
        Psd(&'a str, &'a Run),
    }
    let mut jobs = vec![(figs.static_curves.clone(), Job::Static)];
    jobs.push((figs.kinematics.clone(), Job::Kinematics));
    for c in &report.cases {
        for r in &c.runs {
            let (t, p) = &figs.runs[&(c.case.code.clone(), r.key.clone())];
            jobs.push((t.clone(), Job::Trace(&c.case.code, r)));
            jobs.push((p.clone(), Job::Psd(&c.case.code, r)));
        }
    }
    let s = &report.settings;
    jobs.par_iter()
        .map(|(rel, job)| {
            let path = out.join(rel);
            let res = match job {
                Job::Static => static_curves(staged, &path, report),
                Job::Kinematics => kinematics(staged, &path, report, 0),
                Job::Trace(case, run) => trace(staged, &path, case, run, s.trace_window),
                Job::Psd(case, run) => {
                    psd(staged, &path, case, run, s.output_dt, s.psd_max_frequency)
                }
            };
            progress.advance(1);
            res.map_err(ReportError)
        })
        .collect::<Result<Vec<()>, _>>()?;
    Ok(figs)
}
