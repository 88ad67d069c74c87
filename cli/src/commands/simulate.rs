//! `mooring simulate`: the lumped-mass model driven by a motion file, exactly as an FMU host
//! drives it.
//!
//! A surge-only motion file (`t,x,v[,a]`) gives the columns it always gave (below). A
//! three-degree-of-freedom file (`t,x,y,psi,...`, [`MotionSeries`]), or any file with
//! `--spread`, drives every fairlead by rigid-body kinematics and writes
//! `t,x,y,psi,Fx,Fy,Fz,Mz,T_<line>...` (loads on the vessel, earth frame,
//! [`mooring_fmu::physics::spread`]). Both forms are the one host loop
//! ([`mooring_fmu::model::host::drive`]): `initialize(sample 0)`, then for each sample `i` the
//! loads `loads(sample_i)` and `advance(sample_i, t_{i+1} - t_i)` (constant-acceleration
//! extrapolation of all three degrees of freedom inside the interval,
//! [`VesselMotion::extrapolate`]). The surge form writes `t_i, x_i, v_i, a_i, R_i, T_line...`
//! with `R_i = -Fx_i`; for a surge file the two forms agree to the last bit.
use anyhow::{bail, Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use mooring_fmu::io::config::SystemConfig;
use mooring_fmu::io::config::{ImplicitSettings, Integrator};
use mooring_fmu::io::csv::push_row;
use mooring_fmu::io::motion::MotionSeries;
use mooring_fmu::model::host::{drive, HostError};
use mooring_fmu::model::{ForceModel, Loads, VesselMotion};
use mooring_fmu::physics::lumped::LumpedMass;
use std::fmt::Write;
use std::io::IsTerminal;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// System configuration (JSON).
    #[arg(long)]
    system: PathBuf,
    /// Vessel motion: CSV `t,x,v[,a]` (surge only; s, m, m/s, m/s2) or `t,x,y,psi` with
    /// optional `vx,vy,r` and `ax,ay,r_dot` (s, m, m, rad and their rates).
    #[arg(long)]
    motion: PathBuf,
    /// Write the three-degree-of-freedom columns `t,x,y,psi,Fx,Fy,Fz,Mz,T_<line>...` for a
    /// surge-only file too (always for a 3-DOF file).
    #[arg(long)]
    spread: bool,
    /// Output CSV (`t,x,v,a,R,T_<line>...`; s, m, m/s, m/s2, N); standard output when absent.
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Segments per line (overrides the configuration).
    #[arg(long)]
    segments: Option<usize>,
    /// Integration time step [s] (overrides the configuration and the derived stable step).
    #[arg(long)]
    dt: Option<f64>,
    /// Time integrator (overrides the configuration's `simulation.integrator`): `explicit`,
    /// `implicit` (generalised-alpha, default settings) or `implicit:RHO_INF`; the implicit
    /// one needs a step (`--dt` or `simulation.dt`).
    #[arg(long)]
    integrator: Option<String>,
    /// Print timings to standard error: set-up (configuration, motion file, initial static
    /// equilibrium), the time-stepping loop (`reaction`, tensions and `advance` of every
    /// sample, CSV formatting excluded) and output, as CPU time of the process's main thread
    /// (Linux `CLOCK_THREAD_CPUTIME_ID`; NaN elsewhere) and wall time, plus the
    /// integration step in use.
    #[arg(long)]
    timing: bool,
}

/// A point in time: thread CPU time (if available) and wall clock.
struct Stamp(Option<f64>, std::time::Instant);

impl Stamp {
    fn now() -> Stamp {
        Stamp(mooring_fmu::cputime::thread(), std::time::Instant::now())
    }
    /// `(cpu, wall)` [s] since `earlier` (cpu `NaN` when unavailable).
    fn since(&self, earlier: &Stamp) -> (f64, f64) {
        let cpu = match (self.0, earlier.0) {
            (Some(b), Some(a)) => b - a,
            _ => f64::NAN,
        };
        (cpu, (self.1 - earlier.1).as_secs_f64())
    }
}

pub fn run(a: Args) -> Result<()> {
    let t_start = Stamp::now();
    let mut cfg = SystemConfig::from_file(&a.system)?;
    if let Some(n) = a.segments {
        cfg = cfg.with_segments(n);
    }
    if let Some(dt) = a.dt {
        cfg.simulation.dt = Some(dt);
    }
    if let Some(i) = &a.integrator {
        cfg.simulation.integrator = parse_integrator(i)?;
    }
    if a.segments.is_some() || a.dt.is_some() || a.integrator.is_some() {
        cfg.validate().map_err(|mut e| {
            e.file = Some(a.system.clone());
            anyhow::anyhow!("with the command-line overrides: {e}")
        })?;
    }
    let motion = MotionSeries::from_csv_file(&a.motion)?;
    for d in mooring_fmu::io::motion_check::check_motion(&motion) {
        eprintln!("warning: {}: {d}", a.motion.display());
    }
    let names: Vec<String> = cfg.lines.iter().map(|l| l.name.clone()).collect();
    for (i, n) in names.iter().enumerate() {
        if n.contains(',') || n.contains('"') || n.contains('\n') {
            bail!(
                "{}: lines[{i}].name `{n}` cannot be a CSV column name",
                a.system.display()
            );
        }
    }
    let mut model = LumpedMass::new(&cfg).with_context(|| {
        format!(
            "cannot set up the lumped-mass model of {}",
            a.system.display()
        )
    })?;
    let n = motion.len();

    let bar = if std::io::stderr().is_terminal() {
        let b = ProgressBar::new(n as u64);
        b.set_style(
            ProgressStyle::with_template(
                "{bar:40} {pos}/{len} samples, {elapsed} elapsed, ETA {eta}",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        b
    } else {
        ProgressBar::hidden()
    };

    // The one host loop (mooring_fmu::model::host::drive) records; the CSV is formatted
    // afterwards (so that `--timing` can tell the model's cost from the formatting's). The
    // stepping is timed from the first sample on (the initialisation, the static solve,
    // counts as set-up).
    let spread = a.spread || !motion.is_surge_only();
    let mut t_loop = None;
    let mut rows: Vec<(f64, VesselMotion, Loads)> = Vec::with_capacity(n);
    let driven = drive(
        &mut model,
        &motion.t,
        &|i| motion.motion(i),
        &mut |m: &mut LumpedMass, i, h| m.advance(&motion.motion(i), h),
        &mut |_: &LumpedMass, i, now, loads| {
            if i == 0 {
                t_loop = Some(Stamp::now());
            }
            rows.push((motion.t[i], *now, loads.clone()));
        },
        &|f| bar.set_position((f * n as f64).round() as u64),
    );
    let file = a.motion.display();
    driven.map_err(|e| match e {
        HostError::Initialize(error) => anyhow::Error::new(error)
            .context(format!("cannot initialise at the first sample of {file}")),
        HostError::Reaction { i, error } => anyhow::Error::new(error).context(format!(
            "{file}: at sample {} (t = {} s)",
            i + 1,
            motion.t[i]
        )),
        HostError::Advance { i, error } => anyhow::Error::new(error).context(format!(
            "{file}: advancing from sample {} (t = {} s) to t = {} s",
            i + 1,
            motion.t[i],
            motion.t[i + 1]
        )),
        HostError::NoSamples => anyhow::anyhow!("{file}: there are no samples"),
    })?;
    bar.finish_and_clear();
    let t_out = Stamp::now();
    let t_loop = t_loop.unwrap_or_else(Stamp::now);

    let mut out = String::from(if spread {
        "t,x,y,psi,Fx,Fy,Fz,Mz"
    } else {
        "t,x,v,a,R"
    });
    for name in &names {
        write!(out, ",T_{name}")?;
    }
    out.push('\n');
    for (t, now, l) in &rows {
        let (p, r, acc) = (&now.pose, &now.rate, &now.accel);
        let spread_head = [*t, p.x, p.y, p.psi, l.fx, l.fy, l.fz, l.mz];
        // R = -Fx (the surge form's reaction, positive restoring).
        let surge_head = [*t, p.x, r.vx, acc.ax, -l.fx];
        let head: &[f64] = if spread { &spread_head } else { &surge_head };
        push_row(&mut out, head.iter().chain(&l.tensions).copied());
    }
    super::output::write_text(a.output.as_deref(), &out)?;
    if a.timing {
        let t_end = Stamp::now();
        let (setup, stepping, output) = (
            t_loop.since(&t_start),
            t_out.since(&t_loop),
            t_end.since(&t_out),
        );
        // The sub-step actually used on the (first) sample interval.
        let dt = if n > 1 {
            let h = motion.t[1] - motion.t[0];
            h / (h / model.time_step()).ceil().max(1.0)
        } else {
            model.time_step()
        };
        let simulated = motion.t[n - 1] - motion.t[0];
        eprintln!(
            "timing: dt = {dt:.6e} s, {} segments/line, {simulated} s simulated; \
             cpu [s]: setup {:.4}, stepping {:.4}, output {:.4}; \
             wall [s]: setup {:.4}, stepping {:.4}, output {:.4}",
            cfg.lines.first().map_or(0, |l| l.total_segments()),
            setup.0,
            stepping.0,
            output.0,
            setup.1,
            stepping.1,
            output.1
        );
        if let Some(s) = model.newton_stats() {
            let per = |k: u64| k as f64 / s.steps.max(1) as f64;
            eprintln!(
                "implicit: {} line steps, Newton iterations {} ({:.3}/step), factorisations {} \
                 ({:.3}/step), force evaluations {} ({:.3}/step), step cuts {}",
                s.steps,
                s.iterations,
                per(s.iterations),
                s.factorizations,
                per(s.factorizations),
                s.evaluations,
                per(s.evaluations),
                s.cuts
            );
        }
    }
    Ok(())
}

/// `explicit`, `implicit` or `implicit:RHO_INF` (the `--integrator` option).
fn parse_integrator(s: &str) -> Result<Integrator> {
    let (kind, rho) = match s.split_once(':') {
        Some((k, r)) => (k, Some(r)),
        None => (s, None),
    };
    match (kind, rho) {
        ("explicit", None) => Ok(Integrator::Explicit),
        ("implicit", rho) => {
            let mut set = ImplicitSettings::default();
            if let Some(r) = rho {
                set.rho_inf = r
                    .parse()
                    .map_err(|e| anyhow::anyhow!("--integrator {s}: rho_inf `{r}`: {e}"))?;
            }
            Ok(Integrator::Implicit(set))
        }
        _ => bail!("--integrator {s}: expected `explicit`, `implicit` or `implicit:RHO_INF`"),
    }
}
