//! The one policy for reading the numeric CSV files of the project (motion files, datasets).
//!
//! * The first line that is neither blank nor a comment is the header: it names the columns,
//!   in any order. A header is required.
//! * Every column must be one of the reader's known columns: an unknown or repeated column,
//!   and a missing required one, are refused (naming the file and the header's line).
//! * Blank lines and comment lines (first non-blank character `#`) are skipped anywhere.
//! * Every data row has exactly as many fields as the header, each a finite number
//!   (surrounding spaces allowed).
//! * At least two data rows.
//!
//! Errors name the file and, when there is one, the 1-based line of the text (the comments and
//! blank lines counted).
//!
//! Writing ([`push_row`]): a header line, then one row per sample, every number as Rust's `{}`
//! prints it (the shortest decimal that reads back to the same `f64`,
//! [`crate::io::number::push_decimal`]), so that a file read back gives the same bits.

use std::fmt;
use std::path::{Path, PathBuf};

/// Why a CSV file cannot be used.
#[derive(Clone, Debug, PartialEq)]
pub struct CsvError {
    /// The file (or a name for the text's origin).
    pub file: PathBuf,
    /// The 1-based line at fault, when there is one.
    pub line: Option<usize>,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for CsvError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(l) => write!(f, "{}: line {l}: {}", self.file.display(), self.message),
            None => write!(f, "{}: {}", self.file.display(), self.message),
        }
    }
}

impl std::error::Error for CsvError {}

/// A column a reader knows.
#[derive(Clone, Copy, Debug)]
pub struct Column {
    /// Its name in the header.
    pub name: &'static str,
    /// Whether the header must name it.
    pub required: bool,
}

/// A parsed table: one entry per known column (in the order the reader declared them),
/// `None` for an optional column the file does not have.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Table {
    /// The values of each known column, one per data row.
    pub columns: Vec<Option<Vec<f64>>>,
    /// The 1-based text line of each data row.
    pub lines: Vec<usize>,
    /// The 1-based text line of the header.
    pub header_line: usize,
}

impl Table {
    /// Number of data rows.
    pub fn rows(&self) -> usize {
        self.lines.len()
    }
}

/// `t, x, v and optionally a`: the known columns in words.
fn expected(known: &[Column]) -> String {
    let required: Vec<&str> = known
        .iter()
        .filter(|c| c.required)
        .map(|c| c.name)
        .collect();
    let optional: Vec<&str> = known
        .iter()
        .filter(|c| !c.required)
        .map(|c| c.name)
        .collect();
    let list = |v: &[&str]| match v {
        [] => String::new(),
        [one] => (*one).to_string(),
        [head @ .., last] => format!("{} and {last}", head.join(", ")),
    };
    match (required.is_empty(), optional.is_empty()) {
        (_, true) => list(&required),
        (true, false) => format!("optionally {}", list(&optional)),
        (false, false) => format!("{} and optionally {}", required.join(", "), list(&optional)),
    }
}

/// Parse `text` (from `file`, named in errors) under the policy of the module docs.
pub fn parse(text: &str, file: &Path, known: &[Column]) -> Result<Table, CsvError> {
    let err = |line: Option<usize>, message: String| CsvError {
        file: file.to_path_buf(),
        line,
        message,
    };
    let header_hint: Vec<&str> = known.iter().map(|c| c.name).collect();
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let (hline, header) = lines.next().ok_or_else(|| {
        err(
            None,
            format!(
                "the file is empty (expected a header naming {})",
                header_hint.join(",")
            ),
        )
    })?;
    // For each header field, the index of the known column.
    let mut order: Vec<usize> = Vec::new();
    for name in header.split(',').map(str::trim) {
        let Some(c) = known.iter().position(|k| k.name == name) else {
            return Err(err(
                Some(hline),
                format!("unknown column `{name}` (expected {})", expected(known)),
            ));
        };
        if order.contains(&c) {
            return Err(err(Some(hline), format!("column `{name}` appears twice")));
        }
        order.push(c);
    }
    for (c, k) in known.iter().enumerate() {
        if k.required && !order.contains(&c) {
            return Err(err(
                Some(hline),
                format!(
                    "missing column `{}` (the header must name {}; header: `{header}`)",
                    k.name,
                    expected(known)
                ),
            ));
        }
    }
    let mut table = Table {
        columns: (0..known.len())
            .map(|c| order.contains(&c).then(Vec::new))
            .collect(),
        lines: Vec::new(),
        header_line: hline,
    };
    for (ln, row) in lines {
        // One pass over the fields, without collecting them: a wrong field count is reported
        // before a bad number, as if the fields had been counted first.
        let mut fields = 0;
        let mut bad: Option<(usize, &str)> = None;
        for f in split_fields(row) {
            if let Some(&c) = order.get(fields) {
                match f.parse::<f64>() {
                    Ok(v) if v.is_finite() => {
                        if let Some(col) = table.columns[c].as_mut() {
                            col.push(v);
                        }
                    }
                    _ => {
                        bad = bad.or(Some((c, f)));
                    }
                }
            }
            fields += 1;
        }
        if fields != order.len() {
            return Err(err(
                Some(ln),
                format!("{fields} fields, the header has {}", order.len()),
            ));
        }
        if let Some((c, f)) = bad {
            return Err(err(
                Some(ln),
                format!("`{f}` in column `{}` is not a finite number", known[c].name),
            ));
        }
        table.lines.push(ln);
    }
    if table.rows() < 2 {
        return Err(err(
            None,
            format!("at least 2 samples are needed, found {}", table.rows()),
        ));
    }
    Ok(table)
}

/// The comma-separated fields of `row`, each trimmed ([`str::trim`]), in order: what
/// `row.split(',').map(str::trim)` gives, by one scan of the bytes (a comma is one byte in
/// UTF-8, so every cut is at a character boundary; `split`'s search per field cost several
/// times the number's parse).
fn split_fields(row: &str) -> impl Iterator<Item = &str> {
    let bytes = row.as_bytes();
    let mut start = Some(0);
    std::iter::from_fn(move || {
        let from = start?;
        let end = bytes[from..]
            .iter()
            .position(|&c| c == b',')
            .map_or(bytes.len(), |k| from + k);
        start = (end < bytes.len()).then_some(end + 1);
        Some(row[from..end].trim())
    })
}

/// Append one data row to `out`: `values` separated by commas (module docs), then a newline.
pub fn push_row(out: &mut String, values: impl IntoIterator<Item = f64>) {
    for (k, v) in values.into_iter().enumerate() {
        if k > 0 {
            out.push(',');
        }
        crate::io::number::push_decimal(out, v);
    }
    out.push('\n');
}

/// The smallest time step accepted between two rows [s] (1 ns): a smaller one (`1e-300`)
/// makes every rate estimated over it, and every step of a model driven through it,
/// meaningless or infinite.
pub const MIN_TIME_STEP: f64 = 1e-9;

/// The first row (0-based) of `t` at which it does not increase strictly, if any.
pub fn first_non_increasing(t: &[f64]) -> Option<usize> {
    (1..t.len()).find(|&i| t[i] <= t[i - 1])
}

/// Check that `t` increases by at least [`MIN_TIME_STEP`] from row to row; the error names
/// the row's line (`lines`, 1-based text lines of the rows) and the values.
pub fn check_time_steps(t: &[f64], lines: &[usize], file: &Path) -> Result<(), CsvError> {
    use crate::io::number::Num;
    let at = |i: usize, message: String| CsvError {
        file: file.to_path_buf(),
        line: Some(lines[i]),
        message,
    };
    if let Some(i) = first_non_increasing(t) {
        return Err(at(
            i,
            format!(
                "time must increase strictly: t = {} after t = {}",
                Num(t[i]),
                Num(t[i - 1])
            ),
        ));
    }
    if let Some(i) = (1..t.len()).find(|&i| t[i] - t[i - 1] < MIN_TIME_STEP) {
        return Err(at(
            i,
            format!(
                "time step {} s (t = {} after t = {}) is below the smallest accepted, {} s",
                Num(t[i] - t[i - 1]),
                Num(t[i]),
                Num(t[i - 1]),
                Num(MIN_TIME_STEP)
            ),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The byte scan splits as `split(',')` and trims as `str::trim`.
    #[test]
    fn fields_are_split_and_trimmed() {
        for row in [
            "",
            ",",
            "a",
            " a , b ,c",
            "1,,2,",
            ",x",
            "  ",
            "é,ü ,\u{3000}z\u{3000}",
        ] {
            let want: Vec<&str> = row.split(',').map(str::trim).collect();
            assert_eq!(split_fields(row).collect::<Vec<_>>(), want, "{row:?}");
        }
    }

    const KNOWN: [Column; 3] = [
        Column {
            name: "t",
            required: true,
        },
        Column {
            name: "x",
            required: true,
        },
        Column {
            name: "a",
            required: false,
        },
    ];

    #[test]
    fn words_for_the_columns() {
        assert_eq!(expected(&KNOWN), "t, x and optionally a");
    }

    #[test]
    fn comments_and_blank_lines_skipped_lines_counted() {
        let t = parse(
            "# made by hand\n\nx , t\n# a comment between rows\n1,0\n\n2,0.5\n",
            Path::new("f.csv"),
            &KNOWN,
        )
        .unwrap();
        assert_eq!(t.columns[0], Some(vec![0.0, 0.5]));
        assert_eq!(t.columns[1], Some(vec![1.0, 2.0]));
        assert_eq!(t.columns[2], None);
        assert_eq!(t.lines, vec![5, 7]);
        let e = parse("# c\nt,x\n0,1\n0.1,zz\n", Path::new("f.csv"), &KNOWN).unwrap_err();
        assert_eq!(e.line, Some(4));
        assert!(e.to_string().contains("f.csv: line 4") && e.message.contains("`x`"));
    }

    #[test]
    fn refused() {
        for (text, line, what) in [
            ("", None, "empty"),
            ("# only a comment\n", None, "empty"),
            ("t,x,q\n0,0,0\n1,0,0\n", Some(1), "unknown column `q`"),
            ("t,x,t\n0,0,0\n1,0,0\n", Some(1), "appears twice"),
            ("\nt\n0\n1\n", Some(2), "missing column `x`"),
            ("t,x\n0,0\n1\n", Some(3), "1 fields"),
            ("t,x\n0,inf\n1,0\n", Some(2), "not a finite number"),
            // The field count is told before a bad number of the same row; the first bad
            // number of a row is the one named.
            ("t,x\n0,0\nzz,1,2\n", Some(3), "3 fields"),
            ("t,x\n0,0\nzz,yy\n", Some(3), "`zz` in column `t`"),
            ("t,x\n0,0\n1,yy\n", Some(3), "`yy` in column `x`"),
            ("t,x\n0,0\n", None, "found 1"),
        ] {
            let e = parse(text, Path::new("g.csv"), &KNOWN).unwrap_err();
            assert_eq!(e.line, line, "{text:?}: {e}");
            assert!(e.message.contains(what), "{text:?}: {e}");
            assert!(e.to_string().starts_with("g.csv: "), "{e}");
        }
    }

    #[test]
    fn increasing() {
        assert_eq!(first_non_increasing(&[0.0, 1.0, 2.0]), None);
        assert_eq!(first_non_increasing(&[0.0, 1.0, 1.0]), Some(2));
    }

    #[test]
    fn a_time_step_below_the_smallest_is_refused_with_its_line_and_value() {
        let f = Path::new("m.csv");
        assert!(check_time_steps(&[0.0, MIN_TIME_STEP, 1.0], &[2, 3, 4], f).is_ok());
        let e = check_time_steps(&[0.0, 1e-300, 1.0], &[2, 5, 6], f).unwrap_err();
        assert_eq!(e.line, Some(5));
        assert_eq!(
            e.message,
            "time step 1e-300 s (t = 1e-300 after t = 0) is below the smallest accepted, 1e-9 s"
        );
        let e = check_time_steps(&[0.0, 2.0, 1.0], &[2, 3, 4], f).unwrap_err();
        assert_eq!(e.line, Some(4));
        assert_eq!(e.message, "time must increase strictly: t = 1 after t = 2");
    }
}
