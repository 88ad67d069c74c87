//! `mooring identify`: fit the equivalent-force coefficients and write the coefficient file.
use anyhow::{bail, Result};
use mooring_fmu::basis::{coefficient_unit, monomial, odd_terms};
use mooring_fmu::coefficients::{CoefficientFile, SignalRecord};
use mooring_fmu::config::SystemConfig;
use mooring_fmu::identify::{fit, fit_pruned, Dataset, Fit, Metrics};
use std::fmt::Write;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// System configuration (JSON), recorded in the coefficient file.
    #[arg(long)]
    system: PathBuf,
    /// Fit this `t,x,v,a,R` CSV (SI units) instead of simulating.
    #[arg(long)]
    data: Option<PathBuf>,
    /// Order of the odd polynomial basis: 3 (13 terms) or 5 (34 terms).
    #[arg(long, default_value_t = 3)]
    order: u8,
    /// Prune terms by backward elimination while the NRMSE stays within (1 + TOL) times the
    /// full model's.
    #[arg(long, value_name = "TOL")]
    prune: Option<f64>,
    /// Samples before this time are not fitted [s] (default: the signal's ramp; 0 for --data).
    #[arg(long)]
    fit_start: Option<f64>,
    /// Output coefficient file (JSON).
    #[arg(short, long)]
    output: PathBuf,
}

/// The fit and the metrics as a text table.
pub fn metrics_table(m: &Metrics) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "  samples                 {}", m.samples);
    let _ = writeln!(s, "  std R reference   [kN]  {:.3}", m.std_reference / 1e3);
    let _ = writeln!(s, "  std R model       [kN]  {:.3}", m.std_model / 1e3);
    let _ = writeln!(
        s,
        "  relative std error [%]  {:+.3}",
        100.0 * m.relative_std_error
    );
    let _ = writeln!(s, "  peak |R| reference[kN]  {:.3}", m.peak_reference / 1e3);
    let _ = writeln!(s, "  peak |R| model    [kN]  {:.3}", m.peak_model / 1e3);
    let _ = writeln!(
        s,
        "  relative peak error [%] {:+.3}",
        100.0 * m.relative_peak_error
    );
    let _ = writeln!(s, "  RMS error         [kN]  {:.3}", m.rms_error / 1e3);
    let _ = writeln!(s, "  NRMSE              [%]  {:.3}", 100.0 * m.nrmse);
    let _ = writeln!(s, "  R^2                     {:.6}", m.r_squared);
    s
}

/// The coefficient table and the fit report.
pub fn fit_table(f: &Fit) -> String {
    let mut s = String::from("coef  term        value            std error        unit\n");
    for (n, ((name, t), c)) in f
        .names
        .iter()
        .zip(&f.terms)
        .zip(&f.coefficients)
        .enumerate()
    {
        let _ = writeln!(
            s,
            "{name:<5} {:<11} {c:>+16.6e} {:>16.6e}  {}",
            monomial(*t),
            f.report.standard_errors[n],
            coefficient_unit(*t)
        );
    }
    if !f.report.pruned.is_empty() {
        let _ = writeln!(
            s,
            "pruned (tolerance {}): {}",
            f.report.prune_tolerance.unwrap_or(0.0),
            f.report.pruned.join(", ")
        );
    }
    let _ = writeln!(s, "fit:");
    s.push_str(&metrics_table(&f.report.metrics));
    let _ = writeln!(
        s,
        "  condition number (scaled) {:.3e}",
        f.report.condition_number
    );
    s
}

/// Fit `data` with the options of `a`.
pub fn fit_dataset(data: &Dataset, order: u8, prune: Option<f64>) -> Result<Fit> {
    let Some(terms) = odd_terms(order).filter(|_| order == 3 || order == 5) else {
        bail!("--order must be 3 or 5, got {order}");
    };
    let f = match prune {
        None => fit(&data.surge, &data.r, &terms),
        Some(tol) => fit_pruned(&data.surge, &data.r, &terms, tol),
    };
    f.map_err(anyhow::Error::msg)
}

pub fn run(a: Args) -> Result<()> {
    let cfg = SystemConfig::from_file(&a.system)?;
    let Some(data_path) = &a.data else {
        bail!(
            "--data is required: identification from a lumped-mass simulation is not in this \
             build"
        );
    };
    let data = Dataset::read_csv(data_path).map_err(anyhow::Error::msg)?;
    let start = a.fit_start.unwrap_or(data.t[0]);
    let kept = data.after(start);
    let f = fit_dataset(&kept, a.order, a.prune)
        .map_err(|e| anyhow::anyhow!("{}: {e}", data_path.display()))?;
    let record = SignalRecord::Data {
        file: data_path.display().to_string(),
        fit_start: start,
        description: format!(
            "{} samples of {} from t = {start} s",
            kept.t.len(),
            data_path.display()
        ),
    };
    let file = CoefficientFile::from_fit(&f, a.order, cfg, record);
    super::output::write_text(Some(&a.output), &file.to_json_string())?;
    print!("{}", fit_table(&f));
    println!("wrote {}", a.output.display());
    Ok(())
}
