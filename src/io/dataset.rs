//! A record of fairlead kinematics and reaction, `t,x,v,a,R` (SI units: s, m, m/s, m/s2, N),
//! read from and written to CSV under the project's one CSV policy ([`crate::io::csv`]):
//! header required, columns in any order, unknown or repeated columns refused, `#` comment
//! and blank lines skipped, time strictly increasing by at least
//! [`csv::MIN_TIME_STEP`] from row to row, at least two rows.

use crate::io::csv::{self, Column, CsvError};
use crate::model::Surge;
use std::path::Path;

/// A record of fairlead kinematics and reaction.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Dataset {
    /// Time [s].
    pub t: Vec<f64>,
    /// Kinematics at each time.
    pub surge: Vec<Surge>,
    /// Reaction `R` [N] (positive restoring).
    pub r: Vec<f64>,
}

/// The columns of a dataset, in the order of [`crate::io::csv::Table::columns`].
const COLUMNS: [Column; 5] = [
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
        required: true,
    },
    Column {
        name: "R",
        required: true,
    },
];

impl Dataset {
    /// The samples with `t >= t0` [s] (drops a ramp-in or start-up transient).
    pub fn after(&self, t0: f64) -> Dataset {
        let k = self.t.partition_point(|&t| t < t0);
        Dataset {
            t: self.t[k..].to_vec(),
            surge: self.surge[k..].to_vec(),
            r: self.r[k..].to_vec(),
        }
    }

    /// The samples with `t0 <= t < t1` [s].
    pub fn window(&self, t0: f64, t1: f64) -> Dataset {
        let a = self.t.partition_point(|&t| t < t0);
        let b = self.t.partition_point(|&t| t < t1).max(a);
        Dataset {
            t: self.t[a..b].to_vec(),
            surge: self.surge[a..b].to_vec(),
            r: self.r[a..b].to_vec(),
        }
    }

    /// Parse a CSV with header `t,x,v,a,R` (see the module docs). `origin` names the file in
    /// errors.
    pub fn from_csv_str(text: &str, origin: &str) -> Result<Dataset, CsvError> {
        let file = Path::new(origin);
        let table = csv::parse(text, file, &COLUMNS)?;
        let cols: Vec<Vec<f64>> = table
            .columns
            .into_iter()
            .map(|c| c.expect("every column is required"))
            .collect();
        let [t, x, v, a, r] = <[Vec<f64>; 5]>::try_from(cols).expect("five columns");
        csv::check_time_steps(&t, &table.lines, file)?;
        let surge = (0..t.len())
            .map(|k| Surge {
                x: x[k],
                v: v[k],
                a: a[k],
            })
            .collect();
        Ok(Dataset { t, surge, r })
    }

    /// Read a `t,x,v,a,R` CSV file.
    pub fn read_csv(path: &Path) -> Result<Dataset, CsvError> {
        let text = crate::io::textfile::read(path).map_err(|e| CsvError {
            file: path.to_path_buf(),
            line: None,
            message: format!("cannot read the file: {e}"),
        })?;
        Dataset::from_csv_str(&text, &path.display().to_string())
    }

    /// CSV `t,x,v,a,R` (readable by [`Dataset::from_csv_str`]).
    pub fn to_csv_string(&self) -> String {
        let mut s = String::from("t,x,v,a,R\n");
        for k in 0..self.t.len() {
            let q = self.surge[k];
            crate::io::csv::push_row(&mut s, [self.t[k], q.x, q.v, q.a, self.r[k]]);
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_errors_name_file_and_line() {
        let e = Dataset::from_csv_str("t,x,v,a\n0,0,0,0\n", "run.csv").unwrap_err();
        let e = e.to_string();
        assert!(e.contains("run.csv") && e.contains("`R`"), "{e}");
        let e = Dataset::from_csv_str("t,x,v,a,R\n0,0,0,0,1\n1,0,zz,0,1\n", "run.csv").unwrap_err();
        let e = e.to_string();
        assert!(e.contains("line 3") && e.contains("zz"), "{e}");
        let d = Dataset::from_csv_str("R,t,x,v,a\n5,0,1,2,3\n6,1,1,2,3\n", "ok.csv").unwrap();
        assert_eq!(d.r, vec![5.0, 6.0]);
        assert_eq!(d.surge[0].a, 3.0);
    }

    #[test]
    fn comments_accepted_unknown_columns_refused() {
        let d = Dataset::from_csv_str(
            "# a record\nt,x,v,a,R\n0,1,2,3,4\n# half-way\n\n1,1,2,3,5\n",
            "c.csv",
        )
        .unwrap();
        assert_eq!(d.t, vec![0.0, 1.0]);
        assert_eq!(d.r, vec![4.0, 5.0]);
        let e = Dataset::from_csv_str("t,x,v,a,R,T_line1\n0,0,0,0,0,1\n1,0,0,0,0,1\n", "u.csv")
            .unwrap_err();
        assert_eq!(e.line, Some(1));
        assert!(
            e.to_string()
                .starts_with("u.csv: line 1: unknown column `T_line1`"),
            "{e}"
        );
        let e = Dataset::from_csv_str("t,x,v,a,R\n0,0,0,0,0\n0,0,0,0,0\n", "u.csv").unwrap_err();
        assert_eq!(e.line, Some(3));
        assert!(e.message.contains("time must increase strictly"), "{e}");
    }

    #[test]
    fn round_trip() {
        let d = Dataset::from_csv_str("t,x,v,a,R\n0,0.1,0.2,0.3,-4e5\n0.05,1e-3,-2,4,7\n", "r")
            .unwrap();
        assert_eq!(Dataset::from_csv_str(&d.to_csv_string(), "r").unwrap(), d);
    }
}
