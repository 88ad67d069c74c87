//! `mooring static`: the quasi-static force-offset curve of a system.
use anyhow::{bail, Result};
use mooring_cli::plot;
use mooring_fmu::io::config::SystemConfig;
use mooring_fmu::physics::statics::StaticSystem;
use std::fmt::Write;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// System configuration (JSON).
    #[arg(long)]
    system: PathBuf,
    /// Largest surge offset [m]; the curve spans [-range, range].
    #[arg(long, default_value_t = 40.0)]
    range: f64,
    /// Number of offsets.
    #[arg(long, default_value_t = 81)]
    points: usize,
    /// Output CSV (`x,R`, m and N); standard output when absent.
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Also draw the curve (R in kN) to this PNG.
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Add each line's static force on its fairlead (global frame, N) as columns
    /// `Fx_<line>,Fy_<line>,Fz_<line>`.
    #[arg(long)]
    lines: bool,
}

pub fn run(a: Args) -> Result<()> {
    if !(a.range.is_finite() && a.range >= 0.0) {
        bail!(
            "--range must be a non-negative number of metres, got {}",
            a.range
        );
    }
    if a.points == 0 || a.points > 1_000_000 {
        bail!("--points must be between 1 and 1000000, got {}", a.points);
    }
    let cfg = SystemConfig::from_file(&a.system)?;
    let sys = StaticSystem::new(&cfg);
    let curve = sys
        .curve(a.range, a.points)
        .map_err(|e| anyhow::anyhow!("{}: {e}", a.system.display()))?;
    let mut out = String::from("x,R");
    if a.lines {
        for l in &cfg.lines {
            write!(out, ",Fx_{0},Fy_{0},Fz_{0}", l.name)?;
        }
    }
    out.push('\n');
    for &(x, r) in &curve {
        write!(out, "{x},{r}")?;
        if a.lines {
            for i in 0..sys.line_count() {
                let f = sys
                    .line_state(i, x)
                    .map_err(|e| anyhow::anyhow!("{}: {e}", a.system.display()))?
                    .force;
                write!(out, ",{},{},{}", f[0], f[1], f[2])?;
            }
        }
        out.push('\n');
    }
    if let Some(png) = &a.plot {
        let x: Vec<f64> = curve.iter().map(|p| p.0).collect();
        let r: Vec<f64> = curve.iter().map(|p| p.1 / 1e3).collect();
        let title = format!("Static force-offset curve: {}", cfg.name);
        plot::lines(
            png,
            &plot::Figure {
                title: &title,
                x_label: "Surge offset x [m]",
                y_label: "Horizontal reaction R [kN]",
                ..Default::default()
            },
            &[plot::Series {
                label: format!("{} (catenary)", cfg.name),
                x: &x,
                y: &r,
            }],
        )
        .map_err(anyhow::Error::msg)?;
    }
    super::output::write_text(a.output.as_deref(), &out)
}
