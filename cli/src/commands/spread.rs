//! The spread's equivalent model on the command line
//! ([`mooring_fmu::identification::spread`]):
//!
//! * `mooring identify --system S --per-line` (the default for a system with a line out of
//!   the x-z plane): every distinct line identified on its canonical one-line system, in
//!   parallel ([`identify_spread`], what `fmu-build` runs), each fit through the quality gate
//!   of [`super::identify::gate`], the composed model's file (version 3) written;
//! * `mooring predict --coefficients F` for a version-3 file: the lumped-mass spread, the
//!   composed model and the quasi-static model under the validation motion
//!   ([`validation_motion`], not used for identification), or with `--motion M --compare`
//!   under the motion file `M`: NRMSE, std and peak errors of `Fx`,
//!   `Fy`, `Mz` and the most loaded line's tension; optionally the traces (CSV), and plots of
//!   the traces and spectra.
use anyhow::{anyhow, bail, Context, Result};
use mooring_cli::plot::{self, Figure, Panel, Series, Style};
use mooring_fmu::identification::memory::identify::MemoryOptions;
use mooring_fmu::identification::metrics::Metrics;
use mooring_fmu::identification::quality;
use mooring_fmu::identification::report::spread_table;
use mooring_fmu::identification::spectrum::{periodogram, uniform_interval};
use mooring_fmu::identification::spread::composed::SpreadEquivalent;
use mooring_fmu::identification::spread::file::SpreadFile;
use mooring_fmu::identification::spread::identify::LineSetup;
use mooring_fmu::identification::spread::lines::DistinctLines;
use mooring_fmu::identification::spread::system::identify_spread;
use mooring_fmu::identification::spread::validate::{
    validate, validate_samples, validation_motion, LoadMetrics, Validation, VALIDATION_RAMP,
};
use mooring_fmu::io::config::SystemConfig;
use mooring_fmu::io::motion::MotionSeries;
use mooring_fmu::io::output::Outputs;
use mooring_fmu::physics::kinematics::VesselMotion;
use mooring_fmu::physics::statics::Loads;
use std::fmt::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Validation record length after the ramp [s].
pub const VALIDATION_WINDOW: f64 = 800.0;
/// Validation sample interval [s].
pub const VALIDATION_DT: f64 = 0.05;

/// Identify `cfg` line by line and write the version-3 file to `output`.
pub fn identify(
    system: &Path,
    cfg: SystemConfig,
    setup: &LineSetup,
    options: &MemoryOptions,
    output: &Path,
    max_nrmse: Option<f64>,
) -> Result<()> {
    let t0 = Instant::now();
    let cpu0 = mooring_fmu::cputime::process();
    quality::check_max_nrmse(max_nrmse).map_err(anyhow::Error::msg)?;
    let n = DistinctLines::of(&cfg).models.len() as u64;
    let bar = super::identify::progress_bar(&format!("{n} distinct line(s)"));
    let done = std::sync::atomic::AtomicU64::new(0);
    // The one identification of a spread (`fmu-build` runs it too).
    let fit = identify_spread(&cfg, setup, options, &|_, f| {
        if f >= 1.0 {
            let k = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            if let Some(b) = &bar {
                b.set_position(k * 1000 / n);
            }
        }
    })
    .map_err(|e| anyhow!("{}: {e}", system.display()))?;
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    let file = SpreadFile::from_fit(&fit);
    for r in quality::spread_fits(&file) {
        super::identify::gate(Some(&r.label), r.metrics, r.coefficients, max_nrmse)
            .map_err(|e| anyhow!("{}: {e}", system.display()))?;
    }
    super::output::write_text(Some(output), &file.to_json_string())?;
    let wall = t0.elapsed().as_secs_f64();
    let cpu = cpu0.and_then(|c0| mooring_fmu::cputime::process().map(|c1| c1 - c0));
    print!("{}", spread_table(&fit, &file));
    println!(
        "identified {} line(s) as {} model(s) in {wall:.2} s wall, {} CPU on {} threads",
        fit.lines.lines.len(),
        fit.fits.len(),
        cpu.map_or("n/a".to_string(), |c| format!("{c:.2} s")),
        rayon::current_num_threads()
    );
    println!("wrote {}", output.display());
    Ok(())
}

fn row(s: &mut String, name: &str, width: usize, m: &Metrics) {
    let _ = writeln!(
        s,
        "  {name:<width$} {:>8.2} {:>+9.2} {:>+9.2}",
        100.0 * m.nrmse,
        100.0 * m.relative_std_error,
        100.0 * m.relative_peak_error
    );
}

fn table(label: &str, m: &LoadMetrics, line: &str) -> String {
    let tension = format!("T {line}");
    let w = tension.len().max(12);
    let mut s = format!(
        "{label}:\n  {:<w$} {:>8} {:>9} {:>9}\n",
        "", "NRMSE %", "std %", "peak %"
    );
    row(&mut s, "Fx", w, &m.fx);
    row(&mut s, "Fy", w, &m.fy);
    row(&mut s, "Mz", w, &m.mz);
    row(&mut s, &tension, w, &m.tension);
    s
}

type Column = (&'static str, &'static str, f64, fn(&Loads, usize) -> f64);

const COLUMNS: [Column; 4] = [
    ("Fx", "Fx [kN]", 1e-3, |l, _| l.fx),
    ("Fy", "Fy [kN]", 1e-3, |l, _| l.fy),
    ("Mz", "Mz [MN m]", 1e-6, |l, _| l.mz),
    ("T", "T [kN]", 1e-3, |l, k| l.tensions[k]),
];

/// The axis label of the spectrum of a column labelled `name [unit]`: `PSD [unit^2 s]`, the
/// unit in parentheses when it has several words (`Mz [MN m]`: `PSD [(MN m)^2 s]`).
fn psd_label(column: &str) -> String {
    let unit = column
        .split_once('[')
        .map_or("", |(_, u)| u.trim_end_matches(']'));
    match unit.contains(' ') {
        true => format!("PSD [({unit})^2 s]"),
        false => format!("PSD [{unit}^2 s]"),
    }
}

/// The trace and spectrum plots of `v` (sampled every `dt` [s]) into `dir`, staged in
/// `staged`; their paths.
fn plots(
    staged: &Outputs,
    dir: &Path,
    v: &Validation,
    dt: f64,
    name: &str,
    under: &str,
) -> Result<Vec<PathBuf>> {
    let line = v.line;
    let col = |l: &[Loads], c: &Column| l.iter().map(|q| c.3(q, line) * c.2).collect::<Vec<f64>>();
    let traces: Vec<[Vec<f64>; 3]> = COLUMNS
        .iter()
        .map(|c| {
            [
                col(&v.lumped, c),
                col(&v.equivalent, c),
                col(&v.quasi_static, c),
            ]
        })
        .collect();
    let labels = ["lumped mass", "equivalent", "quasi-static"];
    let end = v.t[v.t.len() - 1];
    let panels: Vec<Panel> = COLUMNS
        .iter()
        .zip(&traces)
        .map(|(c, d)| Panel {
            y_label: c.1,
            series: (0..3)
                .map(|j| Series {
                    label: labels[j].into(),
                    x: &v.t,
                    y: &d[j],
                })
                .collect(),
        })
        .collect();
    let trace = dir.join(format!("{name}_trace.png"));
    plot::stacked(
        staged,
        &trace,
        &format!("{name}: loads under {under} (last 200 s)"),
        "Time t [s]",
        Some((end - 200.0, end)),
        &panels,
        (1100, 1000),
    )
    .map_err(anyhow::Error::msg)?;
    let mut paths = vec![trace];
    for (c, d) in COLUMNS.iter().zip(&traces) {
        let spectra: Vec<_> = d.iter().map(|y| periodogram(y, dt)).collect();
        let k = spectra[0].frequency.partition_point(|&f| f <= 0.4);
        let series: Vec<Series> = (0..3)
            .map(|j| Series {
                label: labels[j].into(),
                x: &spectra[j].frequency[1..k],
                y: &spectra[j].density[1..k],
            })
            .collect();
        let path = dir.join(format!("{name}_psd_{}.png", c.0));
        let psd_label = psd_label(c.1);
        plot::lines_styled(
            staged,
            &path,
            &Figure {
                title: &format!("{name}: spectrum of {}", c.0),
                x_label: "Frequency f [Hz]",
                y_label: &psd_label,
                x_range: None,
                size: (1000, 600),
            },
            &series,
            Style { log_y: true },
        )
        .map_err(anyhow::Error::msg)?;
        paths.push(path);
    }
    Ok(paths)
}

/// The version-3 file `coefficients` (its text `text`) and its composed model.
fn spread_model(coefficients: &Path, text: &str) -> Result<(SpreadFile, SpreadEquivalent)> {
    let file = SpreadFile::from_json_str(text, Some(coefficients))?;
    let model = file.model().map_err(anyhow::Error::msg)?;
    Ok((file, model))
}

/// The motion file `motion` and its samples.
fn motion_samples(motion: &Path) -> Result<(MotionSeries, Vec<VesselMotion>)> {
    let series = MotionSeries::from_csv_file(motion)?;
    let samples = (0..series.len()).map(|i| series.motion(i)).collect();
    Ok((series, samples))
}

/// `mooring predict --coefficients F --motion M` for a version-3 file: the composed model
/// alone, driven through the samples of `M` by the one host loop
/// ([`mooring_fmu::identification::spread::composed::run_motion`]), written as
/// `t,x,y,psi,Fx,Fy,Fz,Mz,T_<line>...` (s, m, m, rad, N, N m; every number with Rust's
/// shortest round-trip format) to `output` or standard output.
pub fn predict_motion(
    coefficients: &Path,
    text: &str,
    motion: &Path,
    output: Option<&Path>,
) -> Result<()> {
    let (file, mut model) = spread_model(coefficients, text)?;
    let (series, samples) = motion_samples(motion)?;
    let loads =
        mooring_fmu::identification::spread::composed::run_motion(&mut model, &series.t, &samples)
            .with_context(|| format!("{} under {}", coefficients.display(), motion.display()))?;
    let mut out = String::from("t,x,y,psi,Fx,Fy,Fz,Mz");
    for l in &file.system.lines {
        let _ = write!(out, ",T_{}", l.name);
    }
    out.push('\n');
    for ((t, m), l) in series.t.iter().zip(&samples).zip(&loads) {
        let p = &m.pose;
        let head = [*t, p.x, p.y, p.psi, l.fx, l.fy, l.fz, l.mz];
        mooring_fmu::io::csv::push_row(
            &mut out,
            head.into_iter().chain(l.tensions.iter().copied()),
        );
    }
    super::output::write_text(output, &out)
}

/// `mooring predict --coefficients F` of a version-3 file: the built-in validation (module
/// docs).
pub fn predict(
    coefficients: &Path,
    text: &str,
    plot_dir: Option<&Path>,
    output: Option<&Path>,
) -> Result<()> {
    let (file, model) = spread_model(coefficients, text)?;
    let cfg = &file.system;
    let motion = validation_motion();
    let t0 = Instant::now();
    let v = super::identify::with_progress("lumped-mass spread", |progress| {
        validate(
            cfg,
            &model,
            &motion,
            VALIDATION_RAMP + VALIDATION_WINDOW,
            VALIDATION_DT,
            VALIDATION_RAMP,
            progress,
        )
    })
    .with_context(|| format!("validation of {}", coefficients.display()))?;
    let what = format!(
        "the validation motion ({}; {} samples from t = {VALIDATION_RAMP} s; {:.2} s)",
        motion.describe(),
        v.t.len(),
        t0.elapsed().as_secs_f64()
    );
    report(
        coefficients,
        cfg,
        &v,
        &what,
        "the validation motion",
        plot_dir.map(|d| (d, VALIDATION_DT)),
        output,
    )
}

/// `mooring predict --coefficients F --motion M --compare`: the lumped-mass spread, the
/// composed model and the quasi-static model under the motion file `motion` (any motion file
/// of `mooring simulate`), compared from `skip` [s] on, reported as the built-in validation.
pub fn predict_compare(
    coefficients: &Path,
    text: &str,
    motion: &Path,
    skip: f64,
    plot_dir: Option<&Path>,
    output: Option<&Path>,
) -> Result<()> {
    let (file, model) = spread_model(coefficients, text)?;
    let cfg = &file.system;
    let (series, samples) = motion_samples(motion)?;
    for d in mooring_fmu::io::motion_check::check_motion(&series) {
        eprintln!("warning: {}: {d}", motion.display());
    }
    if !(skip.is_finite() && skip >= 0.0) {
        bail!("--skip must be a non-negative number of seconds, got {skip}");
    }
    // The spectra of --plots at the motion's own sample interval.
    let plot = match plot_dir {
        None => None,
        Some(d) => match uniform_interval(&series.t) {
            Some(dt) => Some((d, dt)),
            None => bail!(
                "--plots draws spectra, which need a uniformly sampled motion; {} is not",
                motion.display()
            ),
        },
    };
    let t0 = Instant::now();
    let v = super::identify::with_progress("lumped-mass spread", |progress| {
        validate_samples(cfg, &model, &series.t, &samples, skip, progress)
    })
    .with_context(|| format!("{} under {}", coefficients.display(), motion.display()))?;
    let what = format!(
        "{} ({} samples from t = {} s; {:.2} s)",
        motion.display(),
        v.t.len(),
        v.t[0],
        t0.elapsed().as_secs_f64()
    );
    let under = motion.file_name().map_or_else(
        || motion.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    );
    report(coefficients, cfg, &v, &what, &under, plot, output)
}

/// The tables, the traces (`output`) and the plots (`plot`: the directory and the sample
/// interval [s] of `v`) of a validation `v` of the spread `cfg` under `what` (the plots' title:
/// under `under`).
fn report(
    coefficients: &Path,
    cfg: &SystemConfig,
    v: &Validation,
    what: &str,
    under: &str,
    plot: Option<(&Path, f64)>,
    output: Option<&Path>,
) -> Result<()> {
    let line = &cfg.lines[v.line].name;
    println!(
        "predict: {} against the lumped-mass spread `{}` under {what}",
        coefficients.display(),
        cfg.name,
    );
    print!("{}", table("equivalent model", &v.equivalent_metrics, line));
    print!(
        "{}",
        table("quasi-static model", &v.quasi_static_metrics, line)
    );
    let (staged, mut wrote) = (Outputs::new(), Vec::new());
    if let Some(p) = output {
        let mut out = String::from("t");
        for m in ["lumped", "equivalent", "quasi_static"] {
            for c in ["Fx", "Fy", "Mz", "T"] {
                let _ = write!(out, ",{c}_{m}");
            }
        }
        out.push('\n');
        for i in 0..v.t.len() {
            let models = [&v.lumped[i], &v.equivalent[i], &v.quasi_static[i]];
            let values = models
                .into_iter()
                .flat_map(|l| [l.fx, l.fy, l.mz, l.tensions[v.line]]);
            mooring_fmu::io::csv::push_row(&mut out, std::iter::once(v.t[i]).chain(values));
        }
        staged.add(p, out.as_bytes())?;
        wrote.push(p.to_path_buf());
    }
    if let Some((d, dt)) = plot {
        if d.exists() && !d.is_dir() {
            bail!("--plots {}: not a directory", d.display());
        }
        wrote.extend(plots(&staged, d, v, dt, &cfg.name, under)?);
    }
    // The traces and the plots renamed into place together.
    staged.commit()?;
    for p in wrote {
        println!("wrote {}", p.display());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spectrum_axes_carry_the_columns_units_squared() {
        let labels: Vec<String> = COLUMNS.iter().map(|c| psd_label(c.1)).collect();
        assert_eq!(
            labels,
            [
                "PSD [kN^2 s]",
                "PSD [kN^2 s]",
                "PSD [(MN m)^2 s]",
                "PSD [kN^2 s]"
            ]
        );
    }
}
