//! A sampled vessel motion (surge only, or surge, sway and yaw), read from and written to CSV.
//!
//! The file has a header naming its columns, in any order, in one of two forms:
//! * surge only (every file written before the three-degree-of-freedom form existed):
//!   `t,x,v` and optionally `a`: time [s] (strictly increasing), surge offset [m], velocity
//!   [m/s], acceleration [m/s2];
//! * three degrees of freedom ([`crate::physics::kinematics`]): `t,x,y,psi` [s, m, m, rad],
//!   optionally the velocities `vx,vy,r` [m/s, m/s, rad/s] (all three or none) and the
//!   accelerations `ax,ay,r_dot` [m/s2, m/s2, rad/s2] (all three or none). The surge names `v`,
//!   `a` are refused in this form (they would be ambiguous next to `vx`, `ax`).
//!
//! Blank lines and `#` comment lines are skipped ([`crate::io::csv`], the project's one CSV
//! policy). Unknown or repeated columns, a missing required column, a row
//! with the wrong number of fields, a malformed or non-finite number, time not strictly
//! increasing or by less than [`csv::MIN_TIME_STEP`] (1 ns) from one row to the next, an
//! estimated derivative (below) that is not finite and fewer than two rows are refused with
//! an error naming the file and the line (1-based, the header is line 1).
//!
//! A missing derivative is estimated by finite differences of the one below it (velocities
//! from positions, accelerations from velocities): the second-order three-point formula for
//! unequal spacing at interior samples,
//! `a_i = [h1^2 v_{i+1} + (h2^2 - h1^2) v_i - h2^2 v_{i-1}] / (h1 h2 (h1 + h2))` with
//! `h1 = t_i - t_{i-1}`, `h2 = t_{i+1} - t_i` (the central difference
//! `(v_{i+1} - v_{i-1}) / (2h)` for equal spacing), and one-sided first differences at the
//! two ends.

use crate::io::csv::{self, Column, CsvError};
use crate::model::Surge;
use crate::physics::kinematics::{Pose, PoseAccel, PoseRate, VesselMotion};
use std::path::Path;

/// A sampled motion: equally long columns, `t` strictly increasing.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MotionSeries {
    /// Time [s].
    pub t: Vec<f64>,
    /// Surge offset [m].
    pub x: Vec<f64>,
    /// Surge velocity [m/s] (`vx`).
    pub v: Vec<f64>,
    /// Surge acceleration [m/s2] (`ax`).
    pub a: Vec<f64>,
    /// Sway and yaw, for a three-degree-of-freedom file (`None`: surge only).
    pub sway_yaw: Option<SwayYaw>,
}

/// The sway and yaw columns of a three-degree-of-freedom motion.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SwayYaw {
    /// Sway offset `y` [m].
    pub y: Vec<f64>,
    /// Yaw `psi` [rad].
    pub psi: Vec<f64>,
    /// `vy` [m/s].
    pub vy: Vec<f64>,
    /// `r` [rad/s].
    pub r: Vec<f64>,
    /// `ay` [m/s2].
    pub ay: Vec<f64>,
    /// `r_dot` [rad/s2].
    pub r_dot: Vec<f64>,
}

/// Why a motion file cannot be used (the project's one CSV error, [`crate::io::csv`]).
pub type MotionError = CsvError;

const NAMES: [&str; 12] = [
    "t", "x", "v", "a", "y", "psi", "vx", "vy", "r", "ax", "ay", "r_dot",
];

/// The columns of a motion file, in the order of [`crate::io::csv::Table::columns`]
/// (which of them a file needs depends on its form, checked after parsing).
const COLUMNS: [Column; 12] = {
    let mut c = [Column {
        name: "",
        required: false,
    }; 12];
    let mut k = 0;
    while k < 12 {
        c[k] = Column {
            name: NAMES[k],
            required: k < 2,
        };
        k += 1;
    }
    c
};

impl MotionSeries {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// True when there are no samples.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// True for a surge-only motion (no sway or yaw columns).
    pub fn is_surge_only(&self) -> bool {
        self.sway_yaw.is_none()
    }

    /// Sample `i` as vessel motion (sway and yaw zero for a surge-only file).
    pub fn motion(&self, i: usize) -> VesselMotion {
        match &self.sway_yaw {
            None => VesselMotion::surge(self.x[i], self.v[i], self.a[i]),
            Some(s) => VesselMotion {
                pose: Pose {
                    x: self.x[i],
                    y: s.y[i],
                    psi: s.psi[i],
                },
                rate: PoseRate {
                    vx: self.v[i],
                    vy: s.vy[i],
                    r: s.r[i],
                },
                accel: PoseAccel {
                    ax: self.a[i],
                    ay: s.ay[i],
                    r_dot: s.r_dot[i],
                },
            },
        }
    }

    /// Sample `i` as fairlead surge kinematics (the surge part of a 3-DOF file).
    pub fn sample(&self, i: usize) -> Surge {
        Surge {
            x: self.x[i],
            v: self.v[i],
            a: self.a[i],
        }
    }

    /// Read a CSV file (see the module docs for the format).
    pub fn from_csv_file(path: impl AsRef<Path>) -> Result<MotionSeries, MotionError> {
        let path = path.as_ref();
        let text = crate::io::textfile::read(path).map_err(|e| MotionError {
            file: path.to_path_buf(),
            line: None,
            message: format!("cannot read the motion file: {e}"),
        })?;
        Self::from_csv_str(&text, path)
    }

    /// Parse CSV text; `file` names its origin in errors.
    pub fn from_csv_str(text: &str, file: &Path) -> Result<MotionSeries, MotionError> {
        let table = csv::parse(text, file, &COLUMNS)?;
        let header_err = |message: String| CsvError {
            file: file.to_path_buf(),
            line: Some(table.header_line),
            message,
        };
        let mut cols = table.columns.clone();
        let present: Vec<bool> = cols.iter().map(Option::is_some).collect();
        let has = |k: usize| present[k];
        let forms = "a surge file names `t,x,v` and optionally `a`; a three-degree-of-freedom \
                     file `t,x,y,psi`, optionally `vx,vy,r` and optionally `ax,ay,r_dot`";
        let spread = (4..12).any(has);
        let t = cols[0].take().expect("required");
        let x = cols[1].take().expect("required");
        csv::check_time_steps(&t, &table.lines, file)?;
        // A rate estimated by differences can still overflow (a huge jump over a short
        // step): refused at the row, not passed on to a model as an infinite motion.
        let finite = |c: Vec<f64>, name: &str, of: &str| -> Result<Vec<f64>, CsvError> {
            match c.iter().position(|v| !v.is_finite()) {
                None => Ok(c),
                Some(i) => Err(CsvError {
                    file: file.to_path_buf(),
                    line: Some(table.lines[i]),
                    message: format!(
                        "`{name}` estimated from `{of}` by differences is not finite ({}): \
                         `{of}` changes too fast for the time step",
                        crate::io::number::Num(c[i])
                    ),
                }),
            }
        };
        if !spread {
            let Some(v) = cols[2].take() else {
                return Err(header_err(format!("missing column `v` ({forms})")));
            };
            let a = match cols[3].take() {
                Some(a) => a,
                None => finite(estimate_acceleration(&t, &v), "a", "v")?,
            };
            return Ok(MotionSeries {
                t,
                x,
                v,
                a,
                sway_yaw: None,
            });
        }
        for (k, instead) in [(2, "vx"), (3, "ax")] {
            if has(k) {
                return Err(header_err(format!(
                    "column `{}` is a surge-file name: a three-degree-of-freedom file names \
                     `{instead}` ({forms})",
                    NAMES[k]
                )));
            }
        }
        for k in [4, 5] {
            if !has(k) {
                return Err(header_err(format!(
                    "missing column `{}` ({forms})",
                    NAMES[k]
                )));
            }
        }
        for group in [[6, 7, 8], [9, 10, 11]] {
            let n = group.iter().filter(|&&k| has(k)).count();
            if n != 0 && n != 3 {
                let missing: Vec<&str> = group
                    .iter()
                    .filter(|&&k| !has(k))
                    .map(|&k| NAMES[k])
                    .collect();
                return Err(header_err(format!(
                    "missing column `{}`: give all of `{}` or none ({forms})",
                    missing.join("`, `"),
                    group.map(|k| NAMES[k]).join(",")
                )));
            }
        }
        let y = cols[4].take().expect("checked");
        let psi = cols[5].take().expect("checked");
        let derive = |c: Option<Vec<f64>>, of: &[f64], names: (&str, &str)| match c {
            Some(c) => Ok(c),
            None => finite(estimate_acceleration(&t, of), names.0, names.1),
        };
        let vx = derive(cols[6].take(), &x, ("vx", "x"))?;
        let vy = derive(cols[7].take(), &y, ("vy", "y"))?;
        let r = derive(cols[8].take(), &psi, ("r", "psi"))?;
        let ax = derive(cols[9].take(), &vx, ("ax", "vx"))?;
        let ay = derive(cols[10].take(), &vy, ("ay", "vy"))?;
        let r_dot = derive(cols[11].take(), &r, ("r_dot", "r"))?;
        Ok(MotionSeries {
            t,
            x,
            v: vx,
            a: ax,
            sway_yaw: Some(SwayYaw {
                y,
                psi,
                vy,
                r,
                ay,
                r_dot,
            }),
        })
    }

    /// The motion as CSV text (shortest round-trip number format): `t,x,v,a` for a
    /// surge-only motion, `t,x,y,psi,vx,vy,r,ax,ay,r_dot` otherwise.
    pub fn to_csv_string(&self) -> String {
        use crate::io::csv::push_row;
        let Some(q) = &self.sway_yaw else {
            let mut s = String::from("t,x,v,a\n");
            for i in 0..self.len() {
                push_row(&mut s, [self.t[i], self.x[i], self.v[i], self.a[i]]);
            }
            return s;
        };
        let mut s = String::from("t,x,y,psi,vx,vy,r,ax,ay,r_dot\n");
        for i in 0..self.len() {
            push_row(
                &mut s,
                [
                    self.t[i], self.x[i], q.y[i], q.psi[i], self.v[i], q.vy[i], q.r[i], self.a[i],
                    q.ay[i], q.r_dot[i],
                ],
            );
        }
        s
    }

    /// Write the motion as CSV ([`MotionSeries::to_csv_string`]), whole or not at all
    /// ([`crate::io::output`]).
    pub fn write_csv_file(&self, path: impl AsRef<Path>) -> std::io::Result<()> {
        crate::io::output::write(path.as_ref(), self.to_csv_string().as_bytes())
            .map_err(|e| std::io::Error::new(e.kind, e.to_string()))
    }
}

/// Acceleration [m/s2] from velocity samples (module docs: second-order three-point
/// differences inside, one-sided at the ends). Needs at least two samples.
pub fn estimate_acceleration(t: &[f64], v: &[f64]) -> Vec<f64> {
    let n = t.len();
    let mut a = vec![0.0; n];
    if n < 2 {
        return a;
    }
    a[0] = (v[1] - v[0]) / (t[1] - t[0]);
    a[n - 1] = (v[n - 1] - v[n - 2]) / (t[n - 1] - t[n - 2]);
    for i in 1..n - 1 {
        let h1 = t[i] - t[i - 1];
        let h2 = t[i + 1] - t[i];
        a[i] = (h1 * h1 * v[i + 1] + (h2 * h2 - h1 * h1) * v[i] - h2 * h2 * v[i - 1])
            / (h1 * h2 * (h1 + h2));
    }
    a
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<MotionSeries, MotionError> {
        MotionSeries::from_csv_str(text, Path::new("m.csv"))
    }

    #[test]
    fn any_column_order_and_estimated_acceleration() {
        let m = parse("v, t ,x\n0,0,0\n1,1,0.5\n\n2,2,2\n").unwrap();
        assert_eq!(m.t, vec![0.0, 1.0, 2.0]);
        assert_eq!(m.x, vec![0.0, 0.5, 2.0]);
        assert_eq!(m.a, vec![1.0, 1.0, 1.0]);
        let m = parse("a,x,v,t\n9,1,2,0\n8,1,2,0.1\n").unwrap();
        assert_eq!(m.a, vec![9.0, 8.0]);
        assert_eq!(
            m.sample(1),
            Surge {
                x: 1.0,
                v: 2.0,
                a: 8.0
            }
        );
    }

    #[test]
    fn unequal_spacing_is_second_order() {
        // v = t^2 => a = 2 t, exact for the three-point formula.
        let t = [0.0, 0.3, 1.0, 1.2, 2.0];
        let v: Vec<f64> = t.iter().map(|t| t * t).collect();
        let a = estimate_acceleration(&t, &v);
        for i in 1..4 {
            assert!((a[i] - 2.0 * t[i]).abs() < 1e-12, "{i}: {}", a[i]);
        }
    }

    #[test]
    fn round_trip() {
        let m = parse("t,x,v,a\n0,0.1,0.2,0.3\n0.5,1e-3,-2,4\n").unwrap();
        let back = parse(&m.to_csv_string()).unwrap();
        assert_eq!(m, back);
    }

    #[test]
    fn errors_name_file_and_line() {
        let e = parse("t,x,v,q\n0,0,0,0\n").unwrap_err();
        assert_eq!(e.line, Some(1));
        assert!(
            e.to_string().contains("m.csv") && e.message.contains("`q`"),
            "{e}"
        );

        let e = parse("t,x,v\n0,0,0\n1,abc,0\n").unwrap_err();
        assert_eq!(e.line, Some(3));
        assert!(
            e.to_string().contains("line 3") && e.message.contains("abc"),
            "{e}"
        );

        let e = parse("t,x,v\n0,0,0\n1,NaN,0\n").unwrap_err();
        assert_eq!(e.line, Some(3));

        let e = parse("t,x,v\n0,0,0\n1,0,0\n1,0,0\n").unwrap_err();
        assert_eq!(e.line, Some(4));
        assert!(e.message.contains("increase"), "{e}");

        let e = parse("t,x,v\n0,0,0\n").unwrap_err();
        assert!(e.message.contains("at least 2"), "{e}");

        let e = parse("t,x\n0,0\n1,1\n").unwrap_err();
        assert!(e.message.contains("missing column `v`"), "{e}");

        let e = parse("t,x,v,x\n").unwrap_err();
        assert!(e.message.contains("twice"), "{e}");

        let e = parse("t,x,v\n0,0\n").unwrap_err();
        assert_eq!(e.line, Some(2));

        let e = parse("").unwrap_err();
        assert!(e.message.contains("empty"), "{e}");

        let e = MotionSeries::from_csv_file("/nonexistent/motion.csv").unwrap_err();
        assert!(e.to_string().contains("/nonexistent/motion.csv"), "{e}");
    }

    #[test]
    fn three_dof_files() {
        // Positions only: velocities and accelerations estimated (exact for quadratics).
        let m = parse("t,x,y,psi\n0,0,0,0\n1,1,2,0.5\n2,4,8,2\n3,9,18,4.5\n").unwrap();
        let q = m.sway_yaw.as_ref().unwrap();
        assert_eq!(m.v[1], 2.0);
        assert_eq!(q.vy[1], 4.0);
        assert_eq!(q.r[2], 2.0);
        let k = m.motion(1);
        assert_eq!((k.pose.x, k.pose.y, k.pose.psi), (1.0, 2.0, 0.5));
        // Everything given; round trip.
        let text = "psi,t,x,y,vx,vy,r,ax,ay,r_dot\n0.1,0,1,2,3,4,5,6,7,8\n0.2,1,1,2,3,4,5,6,7,9\n";
        let m = parse(text).unwrap();
        assert_eq!(m.motion(1).accel.r_dot, 9.0);
        assert_eq!(parse(&m.to_csv_string()).unwrap(), m);
        // A surge file reads as before, with no sway or yaw.
        assert!(parse("t,x,v\n0,0,0\n1,1,1\n").unwrap().is_surge_only());
        // Mixed or incomplete forms are refused, naming the header line.
        for (bad, what) in [
            (
                "t,x,y,psi,v\n0,0,0,0,0\n1,0,0,0,0\n",
                "`v` is a surge-file name",
            ),
            ("t,x,y\n0,0,0\n1,0,0\n", "missing column `psi`"),
            (
                "t,x,y,psi,vx\n0,0,0,0,0\n1,0,0,0,0\n",
                "missing column `vy`, `r`",
            ),
        ] {
            let e = parse(bad).unwrap_err();
            assert_eq!(e.line, Some(1), "{e}");
            assert!(e.message.contains(what), "{e}");
        }
    }

    #[test]
    fn comments_accepted_unknown_columns_refused() {
        let m = parse(
            "# exported by hand
t,x,v
# first sample
0,0,0
1,1,1
",
        )
        .unwrap();
        assert_eq!(m.t, vec![0.0, 1.0]);
        let e = parse(
            "# header next
t,x,v,R
0,0,0,0
1,1,1,1
",
        )
        .unwrap_err();
        assert_eq!(e.line, Some(2));
        assert!(e.message.contains("unknown column `R`"), "{e}");
        let e = MotionSeries::from_csv_file("/nonexistent/motion.csv").unwrap_err();
        assert!(e.to_string().contains("/nonexistent/motion.csv"), "{e}");
    }
}
