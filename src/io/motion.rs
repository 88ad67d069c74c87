//! A sampled fairlead surge motion, read from and written to CSV.
//!
//! The file has a header naming its columns, `t,x,v` and optionally `a`, in any order:
//! time [s] (strictly increasing), surge offset [m], velocity [m/s], acceleration [m/s2].
//! Blank lines and `#` comment lines are skipped ([`crate::io::csv`], the project's one CSV
//! policy). Unknown or repeated columns, a missing required column, a row
//! with the wrong number of fields, a malformed or non-finite number, time not strictly
//! increasing and fewer than two rows are refused with an error naming the file and the
//! line (1-based, the header is line 1).
//!
//! When `a` is absent it is estimated from `v` by finite differences: the second-order
//! three-point formula for unequal spacing at interior samples,
//! `a_i = [h1^2 v_{i+1} + (h2^2 - h1^2) v_i - h2^2 v_{i-1}] / (h1 h2 (h1 + h2))` with
//! `h1 = t_i - t_{i-1}`, `h2 = t_{i+1} - t_i` (the central difference
//! `(v_{i+1} - v_{i-1}) / (2h)` for equal spacing), and one-sided first differences at the
//! two ends.

use crate::io::csv::{self, Column, CsvError};
use crate::model::Surge;
use std::path::Path;

/// A sampled motion: equally long columns, `t` strictly increasing.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MotionSeries {
    /// Time [s].
    pub t: Vec<f64>,
    /// Surge offset [m].
    pub x: Vec<f64>,
    /// Surge velocity [m/s].
    pub v: Vec<f64>,
    /// Surge acceleration [m/s2].
    pub a: Vec<f64>,
}

/// Why a motion file cannot be used (the project's one CSV error, [`crate::io::csv`]).
pub type MotionError = CsvError;

/// The columns of a motion file, in the order of [`crate::io::csv::Table::columns`].
const COLUMNS: [Column; 4] = [
    Column {
        name: "t",
        required: true,
    },
    Column {
        name: "x",
        required: true,
    },
    Column {
        name: "v",
        required: true,
    },
    Column {
        name: "a",
        required: false,
    },
];

impl MotionSeries {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// True when there are no samples.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// Sample `i` as fairlead kinematics.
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
        let [t, x, v, a] = <[Option<Vec<f64>>; 4]>::try_from(table.columns)
            .expect("one entry per declared column");
        let (t, x, v) = (
            t.expect("required"),
            x.expect("required"),
            v.expect("required"),
        );
        if let Some(i) = csv::first_non_increasing(&t) {
            return Err(CsvError {
                file: file.to_path_buf(),
                line: Some(table.lines[i]),
                message: format!(
                    "time must increase strictly: t = {} after t = {}",
                    t[i],
                    t[i - 1]
                ),
            });
        }
        let a = a.unwrap_or_else(|| estimate_acceleration(&t, &v));
        Ok(MotionSeries { t, x, v, a })
    }

    /// The motion as CSV text `t,x,v,a` (shortest round-trip number format).
    pub fn to_csv_string(&self) -> String {
        use std::fmt::Write;
        let mut s = String::from("t,x,v,a\n");
        for i in 0..self.len() {
            let _ = writeln!(s, "{},{},{},{}", self.t[i], self.x[i], self.v[i], self.a[i]);
        }
        s
    }

    /// Write the motion as CSV `t,x,v,a`.
    pub fn write_csv_file(&self, path: impl AsRef<Path>) -> std::io::Result<()> {
        std::fs::write(path, self.to_csv_string())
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
