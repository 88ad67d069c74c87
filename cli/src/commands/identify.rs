//! `mooring identify`: fit the equivalent-force coefficients and write the coefficient file.
//!
//! Without `--data`: the lumped-mass model of `--system` is driven from rest by the
//! identification signal (slow drift + Schroeder multisine, ramped in over `--ramp` s) for
//! `ramp + 800` s, sampled every `--output-dt` s (0.05 s); the samples of
//! `[ramp, ramp + 800)` (exactly one multisine period, 16000 samples) are fitted.
//!
//! `--model polynomial` (default) fits the odd polynomial of `--order` and writes a
//! version-1 file; `--model memory` identifies the memory model (exact quasi-static part when
//! the system is known, filtered velocities with time constants chosen on the held-out end of
//! the window, even terms when the static curve is not odd;
//! [`mooring_fmu::identification::memory`]) and writes a version-2 file.
//!
//! `--per-line` (the default for a system with a line out of the x-z plane) identifies every
//! distinct line on its own and writes the spread's file, version 3 ([`super::spread`]). Its
//! experiment ([`LineSetup`]) takes `--drift-period` / `--drift-amplitude` (the in-line drift;
//! neither: 100 s / 20 m), `--multisine-peak` (both multisines; 3 m), `--ramp` and
//! `--output-dt`; `--prune` and `--max-nrmse` act on each line's fits; any other experiment or
//! output option is refused (it has no meaning there), not ignored.
//!
//! Quality gate ([`quality`], the one `fmu-build` applies), on the fit window, before anything
//! is written: an unusable fit (non-finite or implausible metrics, non-finite or all-zero
//! coefficients) is an error (non-zero exit, no file); a poor or fair fit (NRMSE above
//! [`quality::POOR_NRMSE`] or [`quality::FAIR_NRMSE`]) is written with a warning on standard
//! error; `--max-nrmse X` refuses (non-zero exit, no file) a fit whose
//! NRMSE exceeds X %. An identification record in which a line strains beyond
//! [`quality::MAX_IDENTIFICATION_STRAIN`] is refused before fitting. The reports printed are
//! [`mooring_fmu::identification::report`]'s.
use super::signal::SignalArgs;
use anyhow::{bail, Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use mooring_fmu::identification::coefficients::{CoefficientFile, SignalRecord};
use mooring_fmu::identification::experiment::Setup;
use mooring_fmu::identification::fit::{fit, fit_pruned, Fit};
use mooring_fmu::identification::memory::file::MemoryFile;
use mooring_fmu::identification::memory::identify::{identify_memory_record, MemoryOptions};
use mooring_fmu::identification::metrics::Metrics;
use mooring_fmu::identification::pipeline::{
    self, DEFAULT_ORDER, DEFAULT_OUTPUT_DT, DEFAULT_RECORD,
};
use mooring_fmu::identification::quality::{self, Verdict};
pub use mooring_fmu::identification::report::{fit_table, memory_table, metrics_table};
use mooring_fmu::identification::spectrum::uniform_interval;
use mooring_fmu::identification::spread::identify::{LineSetup, DEFAULT_DRIFT, DEFAULT_PEAK};
use mooring_fmu::io::config::SystemConfig;
use mooring_fmu::io::dataset::Dataset;
use mooring_fmu::io::output::Outputs;
use std::fmt::Write;
use std::io::IsTerminal;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// System configuration (JSON), recorded in the coefficient file. Required unless
    /// `--data` is given (a record of unknown origin is identified without one).
    #[arg(long, required_unless_present = "data")]
    system: Option<PathBuf>,
    /// Fit this `t,x,v,a,R` CSV (SI units) instead of simulating.
    #[arg(long)]
    data: Option<PathBuf>,
    /// The model: `polynomial` (the odd polynomial of --order, a version-1 file; the
    /// default) or `memory` (quasi-static part + filtered-velocity memory, a version-2 file).
    /// The per-line identification always fits memory line models.
    #[arg(long, value_enum)]
    model: Option<ModelChoice>,
    /// Order of the odd polynomial basis: 3 (13 terms, the default) or 5 (34 terms).
    #[arg(long)]
    order: Option<u8>,
    /// Refuse (non-zero exit, no file written) a fit whose NRMSE exceeds this [%].
    #[arg(long, value_name = "PERCENT")]
    max_nrmse: Option<f64>,
    /// Prune terms by backward elimination while the NRMSE stays within (1 + TOL) times the
    /// full model's.
    #[arg(long, value_name = "TOL")]
    prune: Option<f64>,
    /// Samples before this time are not fitted [s] (default: the signal's ramp; 0 for --data).
    #[arg(long)]
    fit_start: Option<f64>,
    #[command(flatten)]
    signal: SignalArgs,
    /// Sample interval of the simulated record [s].
    #[arg(long, default_value_t = DEFAULT_OUTPUT_DT)]
    output_dt: f64,
    /// Record length without a multisine [s] (default 800 s; with a multisine, the record is
    /// one multisine period).
    #[arg(long)]
    record: Option<f64>,
    /// Segments per line (overrides the configuration).
    #[arg(long)]
    segments: Option<usize>,
    /// Also write the simulated record (CSV `t,x,v,a,R`, ramp-in included) here.
    #[arg(long)]
    save_record: Option<PathBuf>,
    /// Also write the periodograms of the reference and fitted force on the fitted window
    /// (CSV `f,PSD_reference,PSD_model`; Hz, N^2 s).
    #[arg(long)]
    psd: Option<PathBuf>,
    /// Identify line by line (the spread's equivalent model, a version-3 file): the default
    /// for a system with a line out of the x-z plane (spread8, turret3); the paper's
    /// two-line systems keep the vessel-level fit unless this is given. Its experiment takes
    /// --drift-period / --drift-amplitude (default 100 s / 20 m), --multisine-peak (both
    /// multisines), --ramp and --output-dt; other experiment options are refused.
    #[arg(long, conflicts_with = "data")]
    per_line: bool,
    /// Output coefficient file (JSON).
    #[arg(short, long)]
    output: PathBuf,
}

impl Args {
    fn model(&self) -> ModelChoice {
        self.model.unwrap_or(ModelChoice::Polynomial)
    }

    fn order(&self) -> u8 {
        self.order.unwrap_or(DEFAULT_ORDER)
    }
}

/// The per-line experiment and fit options of `a` ([`LineSetup`]: the in-line drift
/// `--drift-period` / `--drift-amplitude`, both multisines' peak `--multisine-peak`, `--ramp`,
/// `--output-dt`; `--prune`); an option that has no meaning there is refused, not ignored.
fn line_experiment(a: &Args) -> Result<(LineSetup, MemoryOptions)> {
    let s = &a.signal;
    let refused = [
        (
            a.model == Some(ModelChoice::Polynomial),
            "--model polynomial",
        ),
        (a.order.is_some(), "--order"),
        (a.record.is_some(), "--record"),
        (a.fit_start.is_some(), "--fit-start"),
        (s.multisine_rms.is_some(), "--multisine-rms"),
        (s.no_multisine, "--no-multisine"),
        (!s.tones.is_empty(), "--tone"),
        (a.save_record.is_some(), "--save-record"),
        (a.psd.is_some(), "--psd"),
    ];
    if let Some((_, name)) = refused.iter().find(|(given, _)| *given) {
        bail!(
            "{name} does not apply to the per-line identification (memory line models, each line \
             on a record of one multisine period after the ramp); its experiment takes \
             --drift-period with --drift-amplitude, --multisine-peak, --ramp and --output-dt \
             (and --prune, --max-nrmse for each line's fits)"
        );
    }
    let drift = s.drift()?.unwrap_or(DEFAULT_DRIFT);
    let peak = s.multisine_peak.unwrap_or(DEFAULT_PEAK);
    let setup = LineSetup::checked(drift, peak, s.ramp, a.output_dt).map_err(anyhow::Error::msg)?;
    Ok((setup, memory_options(a, true)))
}

/// Which model `mooring identify` fits.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum ModelChoice {
    /// The odd polynomial in x, v, a (version-1 file).
    Polynomial,
    /// The memory model (version-2 file).
    Memory,
}

/// Apply the quality gate ([`quality::verdict`], the one `fmu-build` applies) to a fit
/// (`label` names it among several): an unusable fit or one above `--max-nrmse` is refused
/// (no file), a poor one printed as a warning.
pub fn gate(label: Option<&str>, m: &Metrics, c: &[f64], max_nrmse: Option<f64>) -> Result<()> {
    quality::check_max_nrmse(max_nrmse).map_err(anyhow::Error::msg)?;
    let at = label.map_or(String::new(), |l| format!("{l}: "));
    match quality::verdict(m, c, max_nrmse) {
        v @ (Verdict::Unusable(_) | Verdict::AboveMaximum { .. }) => {
            bail!("{at}{v}; no file written")
        }
        v @ (Verdict::Poor { .. } | Verdict::Fair { .. }) => {
            eprintln!("identify: warning: {at}{v}")
        }
        Verdict::Good => {}
    }
    Ok(())
}

fn memory_options(a: &Args, statics: bool) -> MemoryOptions {
    MemoryOptions {
        statics,
        prune: a.prune,
        ..MemoryOptions::default()
    }
}

/// Periodograms of `reference` and `model` (sampled every `dt` s) as CSV
/// `f,PSD_reference,PSD_model` (Hz, N^2 s), up to `fmax` Hz.
pub fn psd_csv(reference: &[f64], model: &[f64], dt: f64, fmax: f64) -> String {
    let (a, b) = (
        mooring_fmu::identification::spectrum::periodogram(reference, dt),
        mooring_fmu::identification::spectrum::periodogram(model, dt),
    );
    let mut s = String::from("f,PSD_reference,PSD_model\n");
    for k in 0..a.frequency.len() {
        if a.frequency[k] > fmax {
            break;
        }
        let _ = writeln!(s, "{},{},{}", a.frequency[k], a.density[k], b.density[k]);
    }
    s
}

/// The fitted model's force at the samples of `d`.
fn model_force(f: &Fit, d: &Dataset) -> Result<Vec<f64>> {
    let m = mooring_fmu::identification::equivalent::EquivalentModel::new(
        f.terms.clone(),
        f.coefficients.clone(),
    )
    .map_err(anyhow::Error::msg)?;
    Ok(d.surge.iter().map(|&s| m.evaluate(s).0).collect())
}

/// Stage the PSD CSV of the fitted window in `staged` when asked (renamed into place with
/// the coefficient file); the sample interval is taken from the data (which must then be
/// uniform).
fn write_psd(staged: &Outputs, path: Option<&std::path::Path>, f: &Fit, d: &Dataset) -> Result<()> {
    let Some(p) = path else { return Ok(()) };
    let Some(dt) = uniform_interval(&d.t) else {
        bail!("--psd needs uniformly sampled data");
    };
    let text = psd_csv(&d.r, &model_force(f, d)?, dt, 1.0);
    Ok(staged.add(p, text.as_bytes())?)
}

/// A progress bar on standard error when it is a terminal.
pub fn progress_bar(what: &str) -> Option<ProgressBar> {
    if !std::io::stderr().is_terminal() {
        return None;
    }
    let b = ProgressBar::new(1000);
    b.set_style(
        ProgressStyle::with_template(&format!("{what} {{bar:40}} {{percent}}%, ETA {{eta}}"))
            .expect("valid template"),
    );
    Some(b)
}

/// `run(progress)` under a progress bar of `what` on a terminal (none elsewhere):
/// `progress(f)` shows the fraction `f` in `[0, 1]`; the bar is cleared when `run` returns.
pub fn with_progress<T>(what: &str, run: impl FnOnce(&dyn Fn(f64)) -> T) -> T {
    let bar = progress_bar(what);
    let progress = |f: f64| {
        if let Some(b) = &bar {
            b.set_position((f * 1000.0) as u64);
        }
    };
    let out = run(&progress);
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    out
}

/// Fit `data` with the options of `a`.
pub fn fit_dataset(data: &Dataset, order: u8, prune: Option<f64>) -> Result<Fit> {
    let terms = pipeline::terms(order).map_err(anyhow::Error::msg)?;
    let f = match prune {
        None => fit(&data.surge, &data.r, &terms),
        Some(tol) => fit_pruned(&data.surge, &data.r, &terms, tol),
    };
    f.map_err(anyhow::Error::msg)
}

pub fn run(a: Args) -> Result<()> {
    let cfg = match &a.system {
        Some(path) => {
            let mut cfg = SystemConfig::from_file(path)?;
            if let Some(n) = a.segments {
                cfg = cfg.with_segments(n);
                cfg.validate().map_err(|mut e| {
                    e.file = Some(path.clone());
                    anyhow::anyhow!("with --segments {n}: {e}")
                })?;
            }
            Some((path.clone(), cfg))
        }
        None => None,
    };
    let Some(data_path) = &a.data else {
        let Some((path, cfg)) = cfg else {
            bail!("--system is required unless --data is given");
        };
        if a.per_line || cfg.is_spread() {
            let (setup, options) = line_experiment(&a)?;
            return super::spread::identify(&path, cfg, &setup, &options, &a.output, a.max_nrmse);
        }
        return run_simulated(&a, &path, cfg);
    };
    let data = Dataset::read_csv(data_path).map_err(anyhow::Error::msg)?;
    let (x, v, acc): (Vec<f64>, Vec<f64>, Vec<f64>) = (
        data.surge.iter().map(|s| s.x).collect(),
        data.surge.iter().map(|s| s.v).collect(),
        data.surge.iter().map(|s| s.a).collect(),
    );
    for d in mooring_fmu::io::motion_check::check(&data.t, &x, &v, Some(&acc)) {
        eprintln!("warning: {}: {d}", data_path.display());
    }
    let start = a.fit_start.unwrap_or(data.t[0]);
    let kept = data.after(start);
    let record = SignalRecord::Data {
        file: data_path.display().to_string(),
        fit_start: start,
        description: format!(
            "{} samples of {} from t = {start} s",
            kept.t.len(),
            data_path.display()
        ),
    };
    if a.model() == ModelChoice::Memory {
        if a.psd.is_some() {
            bail!("--psd is available with --model polynomial only (use `mooring predict --psd`)");
        }
        let system = cfg.map(|(_, c)| c);
        let end = data.t[data.t.len() - 1] + 1.0;
        let f = identify_memory_record(
            system.as_ref(),
            &data,
            start,
            end,
            &memory_options(&a, system.is_some()),
        )
        .map_err(|e| anyhow::anyhow!("{}: {e}", data_path.display()))?;
        gate(None, &f.report.metrics, f.model.coefficients(), a.max_nrmse)
            .map_err(|e| anyhow::anyhow!("{}: {e}", data_path.display()))?;
        let file = MemoryFile::from_fit(&f, system, record);
        super::output::write_text(Some(&a.output), &file.to_json_string())?;
        print!("{}", memory_table(&f));
        println!("wrote {}", a.output.display());
        return Ok(());
    }
    let f = fit_dataset(&kept, a.order(), a.prune)
        .map_err(|e| anyhow::anyhow!("{}: {e}", data_path.display()))?;
    gate(None, &f.report.metrics, &f.coefficients, a.max_nrmse)
        .map_err(|e| anyhow::anyhow!("{}: {e}", data_path.display()))?;
    let staged = Outputs::new();
    write_psd(&staged, a.psd.as_deref(), &f, &kept)
        .map_err(|e| anyhow::anyhow!("{}: {e}", data_path.display()))?;
    let file = CoefficientFile::from_fit(&f, a.order(), cfg.map(|(_, c)| c), record);
    super::output::commit_with_text(staged, Some(&a.output), &file.to_json_string())?;
    print!("{}", fit_table(&f));
    println!("wrote {}", a.output.display());
    Ok(())
}

fn run_simulated(a: &Args, system: &std::path::Path, cfg: SystemConfig) -> Result<()> {
    if a.model() == ModelChoice::Polynomial {
        pipeline::terms(a.order()).map_err(anyhow::Error::msg)?;
    } else if a.psd.is_some() {
        bail!("--psd is available with --model polynomial only (use `mooring predict --psd`)");
    }
    if !(a.output_dt.is_finite() && a.output_dt > 0.0) {
        bail!(
            "--output-dt must be a positive number of seconds, got {}",
            a.output_dt
        );
    }
    let record = a.record.unwrap_or(DEFAULT_RECORD);
    if !(record.is_finite() && record > 0.0) {
        bail!("--record must be a positive number of seconds, got {record}");
    }
    let signal = a.signal.signal()?;
    let mut setup = Setup::new(signal, a.output_dt, record);
    if let Some(s) = a.fit_start {
        if !(s.is_finite() && s >= 0.0 && s < setup.fit_end) {
            bail!("--fit-start must be in [0, {}) s, got {s}", setup.fit_end);
        }
        setup.fit_start = s;
    }
    eprintln!(
        "identify: {} under {}; {} s simulated, fit on [{}, {}) s every {} s",
        system.display(),
        setup.signal.describe(),
        setup.fit_end,
        setup.fit_start,
        setup.fit_end,
        setup.output_dt
    );
    let bar = progress_bar("lumped-mass");
    let progress = |f: f64| {
        if let Some(b) = &bar {
            b.set_position((f * 1000.0) as u64);
        }
    };
    let started = std::time::Instant::now();
    if a.model() == ModelChoice::Memory {
        let id = pipeline::identify_memory(&cfg, &setup, &memory_options(a, true), &progress)
            .map_err(|e| anyhow::anyhow!("{}: {e}", system.display()))?;
        if let Some(b) = &bar {
            b.finish_and_clear();
        }
        eprintln!(
            "identify: simulation and fit took {:.1} s",
            started.elapsed().as_secs_f64()
        );
        if let Some(p) = &a.save_record {
            super::output::write_text(Some(p), &id.record.to_csv_string())
                .with_context(|| format!("cannot save the record to {}", p.display()))?;
        }
        gate(
            None,
            &id.fit.report.metrics,
            id.fit.model.coefficients(),
            a.max_nrmse,
        )
        .map_err(|e| anyhow::anyhow!("{}: {e}", system.display()))?;
        super::output::write_text(Some(&a.output), &id.file.to_json_string())?;
        print!("{}", memory_table(&id.fit));
        println!("wrote {}", a.output.display());
        return Ok(());
    }
    let pipeline::Identified {
        fit: f,
        record: all,
        file,
    } = pipeline::identify(&cfg, &setup, a.order(), a.prune, &progress)
        .map_err(|e| anyhow::anyhow!("{}: {e}", system.display()))?;
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    eprintln!(
        "identify: simulation and fit took {:.1} s",
        started.elapsed().as_secs_f64()
    );
    if let Some(p) = &a.save_record {
        super::output::write_text(Some(p), &all.to_csv_string())
            .with_context(|| format!("cannot save the record to {}", p.display()))?;
    }
    gate(None, &f.report.metrics, &f.coefficients, a.max_nrmse)
        .map_err(|e| anyhow::anyhow!("{}: {e}", system.display()))?;
    let staged = Outputs::new();
    write_psd(
        &staged,
        a.psd.as_deref(),
        &f,
        &all.window(setup.fit_start, setup.fit_end),
    )?;
    super::output::commit_with_text(staged, Some(&a.output), &file.to_json_string())?;
    print!("{}", fit_table(&f));
    println!("wrote {}", a.output.display());
    Ok(())
}
