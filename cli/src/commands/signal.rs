//! `mooring signal`: write an excitation motion as CSV `t,x,v,a` (m, m/s, m/s2).
use anyhow::{bail, Context, Result};
use mooring_fmu::identification::pipeline::{DEFAULT_OUTPUT_DT, DEFAULT_RAMP};
use mooring_fmu::identification::signal::{Component, Multisine, Signal, DEFAULT_MULTISINE_PEAK};
use mooring_fmu::io::csv::push_row;
use mooring_fmu::io::number::Num;
use std::path::PathBuf;

/// The signal options shared by `signal` and `identify`.
#[derive(clap::Args, Clone, Debug)]
pub struct SignalArgs {
    /// Slow-drift period [s].
    #[arg(long)]
    pub drift_period: Option<f64>,
    /// Slow-drift amplitude [m].
    #[arg(long)]
    pub drift_amplitude: Option<f64>,
    /// Peak of the Schroeder multisine [m] (default 3 m when neither peak nor RMS is given).
    #[arg(long, conflicts_with = "multisine_rms")]
    pub multisine_peak: Option<f64>,
    /// RMS of the Schroeder multisine [m] instead of its peak.
    #[arg(long)]
    pub multisine_rms: Option<f64>,
    /// Leave out the multisine.
    #[arg(long, conflicts_with_all = ["multisine_peak", "multisine_rms"])]
    pub no_multisine: bool,
    /// Extra tone `PERIOD:AMPLITUDE` (s:m), repeatable.
    #[arg(long = "tone", value_name = "PERIOD:AMPLITUDE")]
    pub tones: Vec<String>,
    /// Ramp-in duration [s].
    #[arg(long, default_value_t = DEFAULT_RAMP)]
    pub ramp: f64,
}

fn finite(name: &str, v: f64) -> Result<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        bail!("{name} must be a finite number, got {}", Num(v))
    }
}

impl SignalArgs {
    /// The slow drift `(period [s], amplitude [m])` of the options, if given (both or
    /// neither; the values are checked by their users).
    pub fn drift(&self) -> Result<Option<(f64, f64)>> {
        match (self.drift_period, self.drift_amplitude) {
            (Some(p), Some(a)) => Ok(Some((p, a))),
            (None, None) => Ok(None),
            _ => bail!("give both --drift-period and --drift-amplitude, or neither"),
        }
    }

    /// The signal described by the options.
    pub fn signal(&self) -> Result<Signal> {
        let mut components = Vec::new();
        if let Some((p, a)) = self.drift()? {
            if !(p.is_finite() && p > 0.0) {
                bail!(
                    "--drift-period must be a positive number of seconds, got {}",
                    Num(p)
                );
            }
            components.push(Component::Sine {
                period: p,
                amplitude: finite("--drift-amplitude", a)?,
                phase: 0.0,
            });
        }
        if !self.no_multisine {
            let m = match (self.multisine_peak, self.multisine_rms) {
                (_, Some(rms)) => Multisine::with_rms(finite("--multisine-rms", rms)?),
                (Some(p), None) => Multisine::with_peak(finite("--multisine-peak", p)?),
                (None, None) => Multisine::with_peak(DEFAULT_MULTISINE_PEAK),
            };
            components.push(Component::Multisine(m));
        }
        for t in &self.tones {
            let (p, a) = t
                .split_once(':')
                .with_context(|| format!("--tone `{t}`: expected PERIOD:AMPLITUDE, e.g. 10:2"))?;
            let parse = |s: &str, what: &str| -> Result<f64> {
                s.trim()
                    .parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .with_context(|| format!("--tone `{t}`: {what} `{s}` is not a number"))
            };
            let (period, amplitude) = (parse(p, "period")?, parse(a, "amplitude")?);
            if period <= 0.0 {
                bail!("--tone `{t}`: the period must be positive");
            }
            components.push(Component::Sine {
                period,
                amplitude,
                phase: 0.0,
            });
        }
        let s = Signal {
            components,
            ramp: self.ramp,
        };
        if s.components.is_empty() {
            bail!("the signal is empty: give a slow drift, a tone, or keep the multisine");
        }
        s.validate().map_err(anyhow::Error::msg)?;
        Ok(s)
    }
}

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    signal: SignalArgs,
    /// Duration [s] (default: ramp + one multisine period, 840 s with the defaults).
    #[arg(long)]
    duration: Option<f64>,
    /// Sample interval [s].
    #[arg(long, default_value_t = DEFAULT_OUTPUT_DT)]
    dt: f64,
    /// Output CSV `t,x,v,a`; standard output when absent.
    #[arg(short, long)]
    output: Option<PathBuf>,
}

/// Sample times `0, dt, ..., <= duration` (computed as `k dt`, no accumulated rounding).
pub fn sample_times(duration: f64, dt: f64) -> Result<Vec<f64>> {
    if !(dt.is_finite() && dt > 0.0) {
        bail!("--dt must be a positive number of seconds, got {}", Num(dt));
    }
    if !(duration.is_finite() && duration > 0.0) {
        bail!(
            "--duration must be a positive number of seconds, got {}",
            Num(duration)
        );
    }
    let n = (duration / dt + 1e-9).floor() as usize;
    if n > 50_000_000 {
        bail!("{n} samples is too many (duration {duration} s, dt {dt} s)");
    }
    Ok((0..=n).map(|k| k as f64 * dt).collect())
}

/// Default duration: ramp plus the multisine period (or ten of the longest sine periods).
pub fn default_duration(s: &Signal) -> f64 {
    let longest = s
        .components
        .iter()
        .filter_map(|c| match c {
            Component::Sine { period, .. } => Some(10.0 * period),
            _ => None,
        })
        .fold(0.0, f64::max);
    s.ramp + s.multisine_period().unwrap_or(longest)
}

pub fn run(a: Args) -> Result<()> {
    let s = a.signal.signal()?;
    let duration = a.duration.unwrap_or_else(|| default_duration(&s));
    let mut out = String::from("t,x,v,a\n");
    for t in sample_times(duration, a.dt)? {
        let q = s.eval(t);
        push_row(&mut out, [t, q.x, q.v, q.a]);
    }
    eprintln!("signal: {}; {duration} s at {} s", s.describe(), a.dt);
    super::output::write_text(a.output.as_deref(), &out)
}
