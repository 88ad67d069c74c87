//! The self-describing coefficient file of an identified equivalent-force model (JSON).
//!
//! ```json
//! { "format": "mooring-fmu/equivalent-force", "version": 1, "order": 3,
//!   "terms": [[1,0,0], [3,0,0], ...], "names": ["a1", "a2", ...],
//!   "coefficients": [2.1e5, ...],            // N-m-s units, see crate::identification::basis
//!   "sign_convention": "...",                // R positive restoring, Fx = -R
//!   "system": { ... SystemConfig ... },
//!   "signal": { "source": "generated", ... } | { "source": "data", ... },
//!   "fit": { "std_reference": ..., "std_model": ..., ..., "standard_errors": [...] } }
//! ```
//!
//! Reading refuses, with a message naming the file: another format or version, unknown
//! fields, lengths of `terms`, `names`, `coefficients` (and `fit.standard_errors`) that
//! differ, non-finite coefficients, even-degree, duplicate or too-high-degree terms, terms of
//! higher degree than `order`, empty or duplicate names, and an invalid `system`.
//! Numbers are written by serde_json in their shortest round-trip form. serde_json's default
//! parser (without its `float_roundtrip` feature) may be one ulp off on some 17-digit numbers,
//! so the coefficients are re-parsed from their exact text with Rust's correctly rounded
//! `str::parse::<f64>` ([`raw_array_numbers`]): a written file reads back to bit-identical
//! coefficients.

use crate::identification::basis::{check_terms, degree, Term};
use crate::identification::equivalent::EquivalentModel;
use crate::identification::fit::{Fit, FitReport};
use crate::identification::signal::Signal;
use crate::io::config::SystemConfig;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::path::{Path, PathBuf};

/// The value of the `format` field.
pub const FORMAT: &str = "mooring-fmu/equivalent-force";
/// The supported `version`.
pub const VERSION: u32 = 1;
/// The text of the `sign_convention` field.
pub const SIGN_CONVENTION: &str = "R(x, v, a) [N] is the horizontal mooring reaction: the force \
    that must be applied at the fairlead to impose the surge motion, positive restoring (a1 > 0). \
    The force of the lines on the vessel is Fx = -R. x [m] is the fairlead offset from its mean \
    position, v [m/s] and a [m/s2] its velocity and acceleration.";

/// Where the identification data came from.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "source", rename_all = "snake_case", deny_unknown_fields)]
pub enum SignalRecord {
    /// The lumped-mass model of `system` driven by `signal`.
    Generated {
        /// The imposed motion.
        signal: Signal,
        /// Simulated duration [s].
        duration: f64,
        /// Sample interval of the record [s].
        output_dt: f64,
        /// Samples before this time were dropped (ramp-in) [s].
        fit_start: f64,
        /// Samples from this time on were dropped [s].
        fit_end: f64,
        /// Human-readable description.
        description: String,
    },
    /// A `t,x,v,a,R` CSV file given by the user.
    Data {
        /// The file as given.
        file: String,
        /// Samples before this time were dropped [s].
        fit_start: f64,
        /// Human-readable description.
        description: String,
    },
}

/// A coefficient file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CoefficientFile {
    /// Always [`FORMAT`].
    pub format: String,
    /// Always [`VERSION`].
    pub version: u32,
    /// The order of the basis the terms were drawn from (1, 3 or 5).
    pub order: u8,
    /// Exponent triples `[i, j, k]` of `x^i v^j a^k`.
    pub terms: Vec<Term>,
    /// User-facing names (`a1..a34`, crate::identification::basis numbering).
    pub names: Vec<String>,
    /// Coefficients, N-m-s units.
    pub coefficients: Vec<f64>,
    /// Always [`SIGN_CONVENTION`] (free text for the reader).
    pub sign_convention: String,
    /// The mooring system identified; absent for a fit of a record of unknown origin
    /// (`mooring identify --data` without `--system`, e.g. another cable code's run).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub system: Option<SystemConfig>,
    /// The identification signal.
    pub signal: SignalRecord,
    /// The fit report.
    pub fit: FitReport,
}

/// A coefficient file that cannot be used.
#[derive(Clone, Debug, PartialEq)]
pub struct CoefficientError {
    /// The file, when there is one.
    pub file: Option<PathBuf>,
    /// What is wrong.
    pub message: String,
}

/// Read the coefficient file `path` (bounded, [`crate::io::textfile::read`]) and parse its
/// text with `parse` (a reader's `from_json_str`, given the path for its errors); a file that
/// cannot be read is an error naming it. Every coefficient-file reader's `from_file`.
pub fn read_file<T>(
    path: &Path,
    parse: impl FnOnce(&str, Option<&Path>) -> Result<T, CoefficientError>,
) -> Result<T, CoefficientError> {
    let text = crate::io::textfile::read(path).map_err(|e| CoefficientError {
        file: Some(path.to_path_buf()),
        message: format!("cannot read the file: {e}"),
    })?;
    parse(&text, Some(path))
}

impl fmt::Display for CoefficientError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.file {
            Some(p) => write!(f, "{}: {}", p.display(), self.message),
            None => write!(f, "coefficient file: {}", self.message),
        }
    }
}

impl std::error::Error for CoefficientError {}

impl CoefficientFile {
    /// A file from a fit.
    pub fn from_fit(
        fit: &Fit,
        order: u8,
        system: Option<SystemConfig>,
        signal: SignalRecord,
    ) -> CoefficientFile {
        CoefficientFile {
            format: FORMAT.into(),
            version: VERSION,
            order,
            terms: fit.terms.clone(),
            names: fit.names.clone(),
            coefficients: fit.coefficients.clone(),
            sign_convention: SIGN_CONVENTION.into(),
            system,
            signal,
            fit: fit.report.clone(),
        }
    }

    /// Read and validate a file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<CoefficientFile, CoefficientError> {
        read_file(path.as_ref(), Self::from_json_str)
    }

    /// Parse and validate JSON text; `origin` names the file in errors.
    pub fn from_json_str(
        text: &str,
        origin: Option<&Path>,
    ) -> Result<CoefficientFile, CoefficientError> {
        let err = |message: String| CoefficientError {
            file: origin.map(Path::to_path_buf),
            message,
        };
        let value: serde_json::Value =
            serde_json::from_str(text).map_err(|e| err(format!("not valid JSON: {e}")))?;
        // Check the format first, so that another kind of file gets a message saying so
        // rather than a list of missing fields.
        match value.get("format").and_then(|f| f.as_str()) {
            Some(FORMAT) => {}
            Some(other) => {
                return Err(err(format!(
                    "format `{other}` is not a coefficient file (expected `{FORMAT}`)"
                )))
            }
            None => {
                return Err(err(format!(
                    "no `format` field: not a coefficient file (expected format `{FORMAT}`)"
                )))
            }
        }
        match value.get("version").and_then(|v| v.as_u64()) {
            Some(v) if v == VERSION as u64 => {}
            _ => {
                return Err(err(format!(
                    "version {} is not supported (coefficient files are version {VERSION}, the \
                     polynomial; 2, the memory model; or 3, a spread's model)",
                    value
                        .get("version")
                        .map_or("(missing)".into(), |v| v.to_string())
                )))
            }
        }
        let mut file: CoefficientFile = serde_path_to_error::deserialize(value).map_err(|e| {
            let path = e.path().to_string();
            err(format!("field `{path}`: {}", e.into_inner()))
        })?;
        if let Some(raw) = raw_array_numbers(text, "coefficients") {
            if raw.len() == file.coefficients.len() {
                for (c, r) in file.coefficients.iter_mut().zip(raw) {
                    if let Ok(exact) = r.parse::<f64>() {
                        *c = exact;
                    }
                }
            }
        }
        file.validate().map_err(err)?;
        Ok(file)
    }

    /// Check the consistency of the fields (see the module documentation).
    pub fn validate(&self) -> Result<(), String> {
        let n = self.terms.len();
        if self.names.len() != n || self.coefficients.len() != n {
            return Err(format!(
                "inconsistent lengths: {n} terms, {} names, {} coefficients",
                self.names.len(),
                self.coefficients.len()
            ));
        }
        if self.fit.standard_errors.len() != n {
            return Err(format!(
                "inconsistent lengths: {n} terms but {} fit.standard_errors",
                self.fit.standard_errors.len()
            ));
        }
        if ![1, 3, 5].contains(&self.order) {
            return Err(format!("order must be 1, 3 or 5, got {}", self.order));
        }
        check_terms(&self.terms).map_err(|e| format!("terms: {e}"))?;
        if let Some((t, name)) = self
            .terms
            .iter()
            .zip(&self.names)
            .find(|(t, _)| degree(**t) > self.order)
        {
            return Err(format!(
                "term {name} {t:?} has degree {} above the file's order {}",
                degree(*t),
                self.order
            ));
        }
        for (i, name) in self.names.iter().enumerate() {
            if name.trim().is_empty() {
                return Err(format!("names[{i}] is empty"));
            }
            if self.names[..i].contains(name) {
                return Err(format!("name `{name}` appears twice"));
            }
        }
        if let Some(i) = self.coefficients.iter().position(|c| !c.is_finite()) {
            return Err(format!(
                "coefficient {} ({}) is not finite",
                self.names[i], self.coefficients[i]
            ));
        }
        if let Some(system) = &self.system {
            system.validate().map_err(|e| format!("system: {e}"))?;
        }
        Ok(())
    }

    /// Pretty-printed JSON.
    pub fn to_json_string(&self) -> String {
        serde_json::to_string_pretty(self).expect("a coefficient file always serialises")
    }

    /// The model described (the file is valid by construction or by reading).
    pub fn model(&self) -> EquivalentModel {
        EquivalentModel::new(self.terms.clone(), self.coefficients.clone())
            .expect("a validated coefficient file always makes a model")
    }
}

/// The raw text of the numbers of the array under the top-level key `key` of a JSON document
/// (already known to be valid JSON), or `None` when there is no such array of numbers.
pub fn raw_array_numbers<'t>(text: &'t str, key: &str) -> Option<Vec<&'t str>> {
    let b = text.as_bytes();
    let mut i = 0;
    let mut depth = 0usize;
    let mut last_string: Option<&str> = None;
    let mut armed = false; // the key matched and a `:` followed, at depth 1
    let mut collecting = false;
    let mut out = Vec::new();
    while i < b.len() {
        match b[i] {
            b'"' => {
                let start = i + 1;
                i += 1;
                while i < b.len() && b[i] != b'"' {
                    i += if b[i] == b'\\' { 2 } else { 1 };
                }
                let s = text.get(start..i.min(b.len()))?;
                if collecting {
                    return None;
                }
                last_string = if depth == 1 { Some(s) } else { None };
                armed = false;
                i += 1;
            }
            b':' => {
                armed = depth == 1 && last_string == Some(key);
                last_string = None;
                i += 1;
            }
            b'{' | b'[' => {
                if armed && b[i] == b'[' {
                    collecting = true;
                } else if collecting {
                    return None;
                }
                armed = false;
                depth += 1;
                i += 1;
            }
            b'}' | b']' => {
                if collecting {
                    return Some(out);
                }
                depth = depth.saturating_sub(1);
                i += 1;
            }
            b'-' | b'0'..=b'9' => {
                let start = i;
                while i < b.len() && matches!(b[i], b'-' | b'+' | b'.' | b'e' | b'E' | b'0'..=b'9')
                {
                    i += 1;
                }
                if collecting {
                    out.push(&text[start..i]);
                }
                armed = false;
            }
            c if c.is_ascii_alphabetic() => {
                // true, false, null
                if collecting {
                    return None;
                }
                while i < b.len() && b[i].is_ascii_alphabetic() {
                    i += 1;
                }
                armed = false;
            }
            _ => i += 1,
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn raw_numbers_of_the_top_level_key_only() {
        let t = r#"{"x": {"coefficients": [9]}, "s": "coefficients", "coefficients" : [1.5, -2e-3 ,3], "y": [4]}"#;
        assert_eq!(
            raw_array_numbers(t, "coefficients").unwrap(),
            vec!["1.5", "-2e-3", "3"]
        );
        assert!(raw_array_numbers(r#"{"coefficients": [1, null]}"#, "coefficients").is_none());
        assert!(raw_array_numbers(r#"{"c": [1]}"#, "coefficients").is_none());
        let esc = r#"{"a\"coefficients": [7], "coefficients": [8]}"#;
        assert_eq!(raw_array_numbers(esc, "coefficients").unwrap(), vec!["8"]);
    }
}
