//! `mooring static`: the quasi-static loads of a system, versus surge offset (`x,R`, as it
//! always was) or, with `--sweep` or `--pose`, in three degrees of freedom
//! (`x,y,psi,Fx,Fy,Fz,Mz,T_<line>...`); and `mooring stiffness`: the 3x3 horizontal stiffness
//! matrix at a pose.
use anyhow::{bail, Result};
use mooring_cli::plot;
use mooring_fmu::io::config::SystemConfig;
use mooring_fmu::io::csv::push_row;
use mooring_fmu::io::number::Num;
use mooring_fmu::io::output::Outputs;
use mooring_fmu::physics::kinematics::Pose;
use mooring_fmu::physics::lumped::MAX_STRAIN;
use mooring_fmu::physics::statics::StaticSystem;
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// The degree of freedom a sweep moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Sweep {
    /// `x` over `[-range, range]` m.
    Surge,
    /// `y` over `[-range, range]` m.
    Sway,
    /// `psi` over `[-range, range]` rad.
    Yaw,
}

#[derive(clap::Args)]
pub struct Args {
    /// System configuration (JSON).
    #[arg(long)]
    system: PathBuf,
    /// Largest offset of the sweep: m for surge and sway, rad for yaw; the sweep spans
    /// [-range, range] around the pose (default 40 m; 0.1 rad for yaw).
    #[arg(long)]
    range: Option<f64>,
    /// Number of offsets.
    #[arg(long, default_value_t = 81)]
    points: usize,
    /// Sweep one degree of freedom and write `x,y,psi,Fx,Fy,Fz,Mz,T_<line>...` (m, m, rad,
    /// N, N, N, N m, N). Without `--sweep` and `--pose`: the surge curve `x,R` (R = -Fx).
    #[arg(long, value_enum)]
    sweep: Option<Sweep>,
    /// The pose `x,y,psi` (m, m, rad): alone, one row of `x,y,psi,Fx,...`; with `--sweep`,
    /// the centre of the sweep.
    #[arg(long, value_parser = parse_pose, allow_hyphen_values = true)]
    pose: Option<Pose>,
    /// Output CSV; standard output when absent.
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Also draw the surge curve (R in kN) to this PNG (the `x,R` form only).
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Add each line's static force on its fairlead (global frame, N) as columns
    /// `Fx_<line>,Fy_<line>,Fz_<line>`.
    #[arg(long)]
    lines: bool,
}

/// `x,y,psi` (m, m, rad) as a [`Pose`].
pub fn parse_pose(s: &str) -> Result<Pose, String> {
    let v: Vec<f64> = s
        .split(',')
        .map(|f| f.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|e| format!("`{s}`: {e} (expected x,y,psi in m, m, rad)"))?;
    match v[..] {
        [x, y, psi] if v.iter().all(|q| q.is_finite()) => Ok(Pose { x, y, psi }),
        _ => Err(format!(
            "`{s}`: expected three finite numbers x,y,psi (m, m, rad)"
        )),
    }
}

fn check_points(points: usize) -> Result<()> {
    if points == 0 || points > 1_000_000 {
        bail!("--points must be between 1 and 1000000, got {points}");
    }
    Ok(())
}

/// Refuse a sweep (`dof` None: the pose alone) that takes a fairlead beyond its line's reach
/// ([`StaticSystem::reach`]): the catenary there is no state of the line (for `--range 1e308`
/// its span is not even a number). For surge and sway the message gives the largest range
/// that keeps every line within reach.
fn check_reach(
    sys: &StaticSystem,
    centre: Pose,
    dof: Option<Sweep>,
    range: f64,
    system: &Path,
) -> Result<()> {
    let moved = |d: f64| {
        let mut p = centre;
        match dof {
            Some(Sweep::Surge) => p.x += d,
            Some(Sweep::Sway) => p.y += d,
            Some(Sweep::Yaw) => p.psi += d,
            None => {}
        }
        p
    };
    // Surge and sway: the two ends (a fairlead's distance to its anchor is convex in the
    // offset); yaw: every 1/100 of the turn.
    let offsets: Vec<f64> = match dof {
        None => vec![0.0],
        Some(Sweep::Yaw) => (0..=200)
            .map(|k| range * (k as f64 / 100.0 - 1.0))
            .collect(),
        Some(_) => vec![-range, range],
    };
    for d in offsets {
        let pose = moved(d);
        let Some((i, dist)) = sys.beyond_reach(pose) else {
            continue;
        };
        let names = sys.line_names();
        let at = format!(
            "at {pose}, line `{}`'s fairlead is {} m from its anchor, beyond the {} m \
             it reaches (its unstretched length stretched by {}%, the lumped-mass model's strain \
             limit)",
            names[i],
            Num(dist),
            Num(sys.reach(i)),
            MAX_STRAIN * 100.0
        );
        let unit = if dof == Some(Sweep::Yaw) { "rad" } else { "m" };
        return Err(match dof {
            None => anyhow::anyhow!("{}: --pose: {at}", system.display()),
            Some(Sweep::Yaw) => {
                anyhow::anyhow!("{}: --range {} {unit}: {at}", system.display(), Num(range))
            }
            Some(d) => {
                let largest = sys.largest_offset(centre, d == Sweep::Sway);
                if largest > 0.0 {
                    anyhow::anyhow!(
                        "{}: --range {} {unit}: {at}; the largest --range keeping every line \
                         within reach is {} m",
                        system.display(),
                        Num(range),
                        Num((largest * 1e3).floor() / 1e3)
                    )
                } else {
                    anyhow::anyhow!("{}: --pose: {at}", system.display())
                }
            }
        });
    }
    Ok(())
}

pub fn run(a: Args) -> Result<()> {
    let range = a.range.unwrap_or(if a.sweep == Some(Sweep::Yaw) {
        0.1
    } else {
        40.0
    });
    if !(range.is_finite() && range >= 0.0) {
        bail!("--range must be a non-negative number (m, or rad for yaw), got {range}");
    }
    check_points(a.points)?;
    if a.sweep == Some(Sweep::Yaw) && range > std::f64::consts::PI {
        bail!(
            "--range {} rad: a yaw sweep goes at most half a turn each way (--range <= pi = \
             3.14159 rad)",
            Num(range)
        );
    }
    let cfg = SystemConfig::from_file(&a.system)?;
    let sys = StaticSystem::new(&cfg);
    let dof = match (a.sweep, a.pose) {
        (Some(d), _) => Some(d),
        (None, Some(_)) => None,
        (None, None) => Some(Sweep::Surge),
    };
    check_reach(&sys, a.pose.unwrap_or_default(), dof, range, &a.system)?;
    let at = |e: mooring_fmu::physics::catenary::CatenaryError| {
        anyhow::anyhow!("{}: {e}", a.system.display())
    };
    if a.sweep.is_some() || a.pose.is_some() {
        if a.plot.is_some() {
            bail!("--plot draws the surge curve `x,R` only (without --sweep and --pose)");
        }
        if a.lines {
            bail!("--lines adds per-line columns to the surge curve `x,R` only (without --sweep and --pose)");
        }
        let centre = a.pose.unwrap_or_default();
        let poses: Vec<Pose> = match a.sweep {
            None => vec![centre],
            Some(dof) => (0..a.points)
                .map(|k| {
                    let d = if a.points > 1 {
                        -range + 2.0 * range * k as f64 / (a.points - 1) as f64
                    } else {
                        0.0
                    };
                    let mut p = centre;
                    match dof {
                        Sweep::Surge => p.x += d,
                        Sweep::Sway => p.y += d,
                        Sweep::Yaw => p.psi += d,
                    }
                    p
                })
                .collect(),
        };
        let mut out = String::from("x,y,psi,Fx,Fy,Fz,Mz");
        for name in sys.line_names() {
            write!(out, ",T_{name}")?;
        }
        out.push('\n');
        for p in poses {
            let l = sys.loads(p).map_err(at)?;
            let head = [p.x, p.y, p.psi, l.fx, l.fy, l.fz, l.mz];
            push_row(&mut out, head.into_iter().chain(l.tensions.iter().copied()));
        }
        return super::output::write_text(a.output.as_deref(), &out);
    }
    let curve = sys.curve(range, a.points).map_err(at)?;
    let mut out = String::from("x,R");
    if a.lines {
        for l in &cfg.lines {
            write!(out, ",Fx_{0},Fy_{0},Fz_{0}", l.name)?;
        }
    }
    out.push('\n');
    for &(x, r) in &curve {
        let mut row = vec![x, r];
        if a.lines {
            for i in 0..sys.line_count() {
                row.extend(sys.line_state(i, x).map_err(at)?.force);
            }
        }
        push_row(&mut out, row);
    }
    let staged = Outputs::new();
    if let Some(png) = &a.plot {
        let x: Vec<f64> = curve.iter().map(|p| p.0).collect();
        let r: Vec<f64> = curve.iter().map(|p| p.1 / 1e3).collect();
        let title = format!("Static force-offset curve: {}", cfg.name);
        plot::lines(
            &staged,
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
    // The figure and the curve renamed into place together.
    super::output::commit_with_text(staged, a.output.as_deref(), &out)
}

#[derive(clap::Args)]
pub struct StiffnessArgs {
    /// System configuration (JSON).
    #[arg(long)]
    system: PathBuf,
    /// The pose `x,y,psi` (m, m, rad); the mean pose when absent.
    #[arg(long, value_parser = parse_pose, allow_hyphen_values = true)]
    pose: Option<Pose>,
    /// Output file; standard output when absent.
    #[arg(short, long)]
    output: Option<PathBuf>,
}

/// `mooring stiffness`: `K = -d(Fx, Fy, Mz)/d(x, y, psi)` at the pose, with units.
pub fn run_stiffness(a: StiffnessArgs) -> Result<()> {
    let cfg = SystemConfig::from_file(&a.system)?;
    let sys = StaticSystem::new(&cfg);
    let p = a.pose.unwrap_or_default();
    let k = sys
        .stiffness_matrix(p)
        .map_err(|e| anyhow::anyhow!("{}: {e}", a.system.display()))?;
    let mut out = format!(
        "# horizontal stiffness K = -d(Fx, Fy, Mz)/d(x, y, psi) of `{}` at x = {} m, y = {} m, \
         psi = {} rad\n# rows: Fx [N], Fy [N], Mz [N m]; columns: x [m], y [m], psi [rad]\n\
         # units: N/m N/m N/rad | N/m N/m N/rad | N m/m N m/m N m/rad\n",
        cfg.name, p.x, p.y, p.psi
    );
    let names = ["Fx", "Fy", "Mz"];
    writeln!(out, "{:>4} {:>16} {:>16} {:>16}", "", "x", "y", "psi")?;
    for (name, row) in names.iter().zip(&k) {
        writeln!(
            out,
            "{name:>4} {:>16.6e} {:>16.6e} {:>16.6e}",
            row[0], row[1], row[2]
        )?;
    }
    super::output::write_text(a.output.as_deref(), &out)
}
