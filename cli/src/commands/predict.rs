//! `mooring predict`: the lumped-mass model and an identified model on the same motion.
//!
//! Both models are driven through the samples of the motion file exactly as `mooring
//! simulate` (and an FMU host) drives a model: initialise at sample 0, then per sample the
//! reaction, then an advance over the sample interval with constant-acceleration
//! extrapolation ([`mooring_fmu::model::host::run_samples`]).
//!
//! A version-3 (spread) file: [`super::spread::predict`].
use anyhow::{bail, Context, Result};
use mooring_fmu::identification::memory::file::ModelFile;
use mooring_fmu::identification::metrics::metrics;
use mooring_fmu::identification::spectrum::uniform_interval;
use mooring_fmu::identification::spread::file::SpreadFile;
use mooring_fmu::io::config::SystemConfig;
use mooring_fmu::io::motion::MotionSeries;
use mooring_fmu::model::host::run_samples;
use mooring_fmu::model::Surge;
use mooring_fmu::physics::lumped::LumpedMass;
use std::fmt::Write;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Coefficient file (JSON) written by `mooring identify`: version 1 (polynomial) or 2
    /// (memory model).
    #[arg(long)]
    coefficients: PathBuf,
    /// System configuration (JSON) of the reference lumped-mass model (default: the system
    /// recorded in the coefficient file).
    #[arg(long)]
    system: Option<PathBuf>,
    /// Fairlead motion (CSV `t,x,v[,a]`, e.g. from `mooring signal`); required for version 1
    /// and 2 files. A version-3 (spread) file runs under the built-in three-degree-of-freedom
    /// validation motion instead, or with this (any motion file of `mooring simulate`) only
    /// its composed model, written to --output as `t,x,y,psi,Fx,Fy,Fz,Mz,T_<line>...`, or
    /// with --compare beside the lumped-mass spread under this motion.
    #[arg(long)]
    motion: Option<PathBuf>,
    /// For a version-3 file with --motion: run the lumped-mass spread under the motion too and
    /// compare the composed and the quasi-static model with it (NRMSE, std and peak errors of
    /// `Fx`, `Fy`, `Mz` and the most loaded line's tension, from --skip on; --output and
    /// --plots as for the built-in validation).
    #[arg(long, requires = "motion")]
    compare: bool,
    /// For a version-3 file: write the trace and spectrum plots (PNG) into this directory.
    #[arg(long)]
    plots: Option<PathBuf>,
    /// Samples before this time are left out of the metrics [s] (default: 0).
    #[arg(long, default_value_t = 0.0)]
    skip: f64,
    /// Also write the periodograms of both forces over the compared samples (CSV
    /// `f,PSD_reference,PSD_model`; Hz, N^2 s; needs a uniformly sampled motion).
    #[arg(long)]
    psd: Option<PathBuf>,
    /// Output CSV `t,x,v,a,R_reference,R_model` (s, m, m/s, m/s2, N).
    #[arg(short, long)]
    output: Option<PathBuf>,
}

pub fn run(a: Args) -> Result<()> {
    let text = mooring_fmu::io::textfile::read(&a.coefficients)
        .with_context(|| format!("cannot read {}", a.coefficients.display()))?;
    if SpreadFile::is_version3(&text) {
        if let (Some(motion), true, None, None) = (&a.motion, a.compare, &a.system, &a.psd) {
            return super::spread::predict_compare(
                &a.coefficients,
                &text,
                motion,
                a.skip,
                a.plots.as_deref(),
                a.output.as_deref(),
            );
        }
        if let (Some(motion), None, None, None) = (&a.motion, &a.system, &a.psd, &a.plots) {
            return super::spread::predict_motion(
                &a.coefficients,
                &text,
                motion,
                a.output.as_deref(),
            );
        }
        if a.motion.is_some() || a.system.is_some() || a.psd.is_some() {
            bail!(
                "{}: a spread (version-3) file is validated against its own system under the \
                 built-in 3-DOF motion, or under --motion with --compare (--plots needs it), \
                 or its model alone runs on --motion; --system and --psd do not apply to it",
                a.coefficients.display()
            );
        }
        return super::spread::predict(
            &a.coefficients,
            &text,
            a.plots.as_deref(),
            a.output.as_deref(),
        );
    }
    let Some(motion_path) = &a.motion else {
        bail!("--motion is required for a version-1 or version-2 file");
    };
    let file = ModelFile::from_json_str(&text, Some(&a.coefficients))?;
    let (recorded, n_terms) = match &file {
        ModelFile::Equivalent(f) => (&f.system, f.terms.len()),
        ModelFile::Memory(f) => (&f.system, f.terms.len()),
    };
    let cfg = match &a.system {
        Some(p) => SystemConfig::from_file(p)?,
        None => recorded.clone().ok_or_else(|| {
            anyhow::anyhow!(
                "{} records no system (it was fitted to a record of unknown origin): give --system",
                a.coefficients.display()
            )
        })?,
    };
    let motion = MotionSeries::from_csv_file(motion_path)?;
    if !motion.is_surge_only() {
        bail!(
            "{}: the equivalent-force model is surge-only; give a surge motion file `t,x,v[,a]` \
             (a `t,x,y,psi` file runs with `mooring simulate`)",
            motion_path.display()
        );
    }
    for d in mooring_fmu::io::motion_check::check_motion(&motion) {
        eprintln!("warning: {}: {d}", motion_path.display());
    }
    if motion.len() < 2 {
        bail!("{}: at least 2 samples are needed", motion_path.display());
    }
    if !(a.skip.is_finite() && a.skip >= 0.0) {
        bail!(
            "--skip must be a non-negative number of seconds, got {}",
            a.skip
        );
    }
    let samples: Vec<Surge> = (0..motion.len()).map(|i| motion.sample(i)).collect();
    let mut reference = LumpedMass::new(&cfg).context("cannot set up the lumped-mass model")?;
    let bar = super::identify::progress_bar("lumped-mass");
    let progress = |f: f64| {
        if let Some(b) = &bar {
            b.set_position((f * 1000.0) as u64);
        }
    };
    let r_ref = run_samples(&mut reference, &motion.t, &samples, &progress)
        .with_context(|| format!("lumped-mass model on {}", motion_path.display()))?;
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    let mut model = file.model();
    let r_mod = run_samples(model.as_mut(), &motion.t, &samples, &|_| {})
        .with_context(|| format!("identified model on {}", motion_path.display()))?;
    let k = motion.t.partition_point(|&t| t < a.skip);
    if motion.len() - k < 2 {
        bail!("--skip {} leaves fewer than 2 samples", a.skip);
    }
    let m = metrics(&r_ref[k..], &r_mod[k..]).map_err(anyhow::Error::msg)?;
    println!(
        "predict: {} ({} terms) against the lumped-mass model of `{}` on {} (t >= {} s):",
        a.coefficients.display(),
        n_terms,
        cfg.name,
        motion_path.display(),
        a.skip
    );
    print!("{}", super::identify::metrics_table(&m));
    let staged = mooring_fmu::io::output::Outputs::new();
    if let Some(p) = &a.psd {
        let Some(dt) = uniform_interval(&motion.t[k..]) else {
            bail!(
                "{}: --psd needs uniformly sampled motion",
                motion_path.display()
            );
        };
        let text = super::identify::psd_csv(&r_ref[k..], &r_mod[k..], dt, 1.0);
        staged.add(p, text.as_bytes())?;
    }
    if let Some(p) = &a.output {
        let mut out = String::from("t,x,v,a,R_reference,R_model\n");
        for i in 0..motion.len() {
            let s = samples[i];
            writeln!(
                out,
                "{},{},{},{},{},{}",
                motion.t[i], s.x, s.v, s.a, r_ref[i], r_mod[i]
            )?;
        }
        staged.add(p, out.as_bytes())?;
    }
    // The spectrum and the traces renamed into place together.
    staged.commit()?;
    for p in a.psd.iter().chain(&a.output) {
        println!("wrote {}", p.display());
    }
    Ok(())
}
