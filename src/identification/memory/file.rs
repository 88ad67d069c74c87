//! The coefficient file version 2: the memory model, self-describing (JSON).
//!
//! ```json
//! { "format": "mooring-fmu/equivalent-force", "version": 2,
//!   "variables": ["x", "v", "a", "z1", "z2"],
//!   "static_part": { "kind": "catenary_table", "recompute": "...", "interpolation": "...",
//!                    "outside": "...", "max_interpolation_error": 1.2e-3,
//!                    "table_x": [...], "table_r": [...], "table_slope": [...] } | null,
//!   "filters": { "input": "v", "kind": "first_order_low_pass", "time_constants": [1, 10] },
//!   "terms": [[1,0,0,0,0], ...], "names": ["c1 (x)", ...], "coefficients": [...],
//!   "sign_convention": "...", "system": {...}, "signal": {...}, "fit": {...},
//!   "identified_range": { "variables": [...], "minimum": [...], "maximum": [...] } }
//! ```
//!
//! Reading is as strict as version 1 ([`crate::identification::coefficients`]): unknown fields
//! refused, every length checked, terms checked against the declared variables, a static part
//! only with its system. serde_json parses numbers correctly rounded (its `float_roundtrip`
//! feature, enabled in Cargo.toml), so a written file reads back to bit-identical numbers (every f64 field) and predictions. [`ModelFile`] reads either
//! version and builds the right model.

use crate::identification::coefficients::{
    read_file, CoefficientError, CoefficientFile, SignalRecord, FORMAT, SIGN_CONVENTION,
};
use crate::identification::equivalent::EquivalentModel;
use crate::identification::fit::FitReport;
use crate::identification::memory::filters::FilterBank;
use crate::identification::memory::identify::MemoryFit;
use crate::identification::memory::model::MemoryModel;
use crate::identification::memory::quasistatic::{Quantity, QuasiStatic};
use crate::identification::memory::terms::{check_terms, variable_names};
use crate::io::config::SystemConfig;
use crate::model::ForceModel;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The version of the memory-model file.
pub const VERSION2: u32 = 2;
/// `static_part.kind`.
pub const STATIC_KIND: &str = "catenary_table";
/// `filters.input`.
pub const FILTER_INPUT: &str = "v";
/// `filters.kind`.
pub const FILTER_KIND: &str = "first_order_low_pass";

/// The quasi-static part as written.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StaticPart {
    /// Always [`STATIC_KIND`].
    pub kind: String,
    /// How to recompute the table (free text).
    pub recompute: String,
    /// The interpolant (free text).
    pub interpolation: String,
    /// What happens beyond the table (free text).
    pub outside: String,
    /// The stated bound of the interpolation error inside the table [N].
    pub max_interpolation_error: f64,
    /// Offsets [m] (evenly spaced).
    pub table_x: Vec<f64>,
    /// `R_qs` at the offsets [N].
    pub table_r: Vec<f64>,
    /// `dR_qs/dx` at the offsets [N/m].
    pub table_slope: Vec<f64>,
}

impl StaticPart {
    /// The tabulated `quantity` of the system `cfg` as written here (checked against it).
    pub fn table(&self, cfg: &SystemConfig, quantity: Quantity) -> Result<QuasiStatic, String> {
        QuasiStatic::from_table_quantity(
            cfg,
            quantity,
            self.table_x.clone(),
            self.table_r.clone(),
            self.table_slope.clone(),
            self.max_interpolation_error,
        )
    }
}

/// The filter bank as written.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Filters {
    /// Always [`FILTER_INPUT`] (the fairlead velocity).
    pub input: String,
    /// Always [`FILTER_KIND`]: `dz_k/dt = (v - z_k) / tau_k`.
    pub kind: String,
    /// `tau_k` [s].
    pub time_constants: Vec<f64>,
}

/// The identified range of every variable (min/max over the fit window).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IdentifiedRange {
    /// The variables, as [`MemoryFile::variables`].
    pub variables: Vec<String>,
    /// Minimum of each.
    pub minimum: Vec<f64>,
    /// Maximum of each.
    pub maximum: Vec<f64>,
}

/// A version-2 coefficient file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MemoryFile {
    /// Always [`FORMAT`].
    pub format: String,
    /// Always [`VERSION2`].
    pub version: u32,
    /// `x, v, a, z1..zm`.
    pub variables: Vec<String>,
    /// The quasi-static part, when used.
    pub static_part: Option<StaticPart>,
    /// The filters.
    pub filters: Filters,
    /// Exponent tuples over `variables`.
    pub terms: Vec<Vec<u8>>,
    /// Names of the terms.
    pub names: Vec<String>,
    /// Coefficients, N-m-s units.
    pub coefficients: Vec<f64>,
    /// Always [`SIGN_CONVENTION`].
    pub sign_convention: String,
    /// The system (required with a static part).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub system: Option<SystemConfig>,
    /// The identification signal.
    pub signal: SignalRecord,
    /// The fit report.
    pub fit: FitReport,
    /// The identified range.
    pub identified_range: IdentifiedRange,
}

impl MemoryFile {
    /// A file from an identified memory model.
    pub fn from_fit(fit: &MemoryFit, system: Option<SystemConfig>, signal: SignalRecord) -> Self {
        let m = &fit.model;
        let variables = variable_names(m.filters().len());
        MemoryFile {
            format: FORMAT.into(),
            version: VERSION2,
            static_part: m.statics().map(|q| StaticPart {
                kind: STATIC_KIND.into(),
                recompute: "StaticSystem::reaction of `system` (elastic catenary with seabed, \
                    every line) at table_x; table_slope its analytic stiffness"
                    .into(),
                interpolation: "cubic Hermite on the evenly spaced table_x with the slopes \
                    table_slope"
                    .into(),
                outside: "beyond the table the catenary of `system` is evaluated directly".into(),
                max_interpolation_error: q.error_bound(),
                table_x: q.table_x().to_vec(),
                table_r: q.table_r().to_vec(),
                table_slope: q.table_slope().to_vec(),
            }),
            filters: Filters {
                input: FILTER_INPUT.into(),
                kind: FILTER_KIND.into(),
                time_constants: m.filters().taus().to_vec(),
            },
            terms: m.terms().to_vec(),
            names: fit.names.clone(),
            coefficients: m.coefficients().to_vec(),
            sign_convention: SIGN_CONVENTION.into(),
            system,
            signal,
            fit: fit.report.clone(),
            identified_range: IdentifiedRange {
                minimum: fit.range.iter().map(|r| r.0).collect(),
                maximum: fit.range.iter().map(|r| r.1).collect(),
                variables: variables.clone(),
            },
            variables,
        }
    }

    /// Pretty-printed JSON.
    pub fn to_json_string(&self) -> String {
        serde_json::to_string_pretty(self).expect("a coefficient file always serialises")
    }

    /// Parse and validate JSON text of version 2; `origin` names the file in errors.
    pub fn from_json_str(
        text: &str,
        origin: Option<&Path>,
    ) -> Result<MemoryFile, CoefficientError> {
        let err = |message: String| CoefficientError {
            file: origin.map(Path::to_path_buf),
            message,
        };
        let value: serde_json::Value =
            serde_json::from_str(text).map_err(|e| err(format!("not valid JSON: {e}")))?;
        if value.get("format").and_then(|f| f.as_str()) != Some(FORMAT)
            || value.get("version").and_then(|v| v.as_u64()) != Some(VERSION2 as u64)
        {
            return Err(err(format!(
                "not a version-{VERSION2} coefficient file (format `{FORMAT}`)"
            )));
        }
        let f: MemoryFile = serde_path_to_error::deserialize(value).map_err(|e| {
            let path = e.path().to_string();
            err(format!("field `{path}`: {}", e.into_inner()))
        })?;
        f.model().map_err(err)?;
        f.check_identified_range().map_err(err)?;
        Ok(f)
    }

    /// `identified_range` usable by the FMU's range watch ([`crate::fmu::range`]): every
    /// minimum and maximum finite, minimum <= maximum, and for `x`, `v`, `a` (the inputs it
    /// watches) not both 0: a zero range would be skipped and silently turn the range warning
    /// off for that input.
    pub fn check_identified_range(&self) -> Result<(), String> {
        use crate::io::number::Num;
        let r = &self.identified_range;
        for (k, name) in r.variables.iter().enumerate() {
            let (lo, hi) = (r.minimum[k], r.maximum[k]);
            if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                return Err(format!(
                    "identified_range: `{name}` has minimum {} above maximum {} (fields \
                     identified_range.minimum[{k}], identified_range.maximum[{k}])",
                    Num(lo),
                    Num(hi)
                ));
            }
            if k < 3 && lo == 0.0 && hi == 0.0 {
                return Err(format!(
                    "identified_range: `{name}` has minimum 0 and maximum 0 (fields \
                     identified_range.minimum[{k}], identified_range.maximum[{k}]): a zero range \
                     would turn the FMU's range warning off for `{name}`; give the range of `{name}` \
                     over the identification record"
                ));
            }
        }
        Ok(())
    }

    /// Read and validate a file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<MemoryFile, CoefficientError> {
        read_file(path.as_ref(), Self::from_json_str)
    }

    /// Check the fields and build the model.
    pub fn model(&self) -> Result<MemoryModel, String> {
        let m = self.filters.time_constants.len();
        let vars = variable_names(m);
        if self.variables != vars {
            return Err(format!(
                "variables `{}` do not match {m} filters (expected `{}`)",
                self.variables.join(","),
                vars.join(",")
            ));
        }
        if self.filters.input != FILTER_INPUT || self.filters.kind != FILTER_KIND {
            return Err(format!(
                "filters: input `{}` kind `{}` not supported (expected `{FILTER_INPUT}`, \
                 `{FILTER_KIND}`)",
                self.filters.input, self.filters.kind
            ));
        }
        let n = self.terms.len();
        if self.names.len() != n
            || self.coefficients.len() != n
            || self.fit.standard_errors.len() != n
        {
            return Err(format!(
                "inconsistent lengths: {n} terms, {} names, {} coefficients, {} \
                 fit.standard_errors",
                self.names.len(),
                self.coefficients.len(),
                self.fit.standard_errors.len()
            ));
        }
        check_terms(&self.terms, m).map_err(|e| format!("terms: {e}"))?;
        for (i, name) in self.names.iter().enumerate() {
            if name.trim().is_empty() {
                return Err(format!("names[{i}] is empty"));
            }
            if self.names[..i].contains(name) {
                return Err(format!("name `{name}` appears twice"));
            }
        }
        let r = &self.identified_range;
        if r.variables != vars || r.minimum.len() != vars.len() || r.maximum.len() != vars.len() {
            return Err("identified_range: one minimum and maximum per variable needed".into());
        }
        if let Some(system) = &self.system {
            system.validate().map_err(|e| format!("system: {e}"))?;
        }
        let statics = match (&self.static_part, &self.system) {
            (None, _) => None,
            (Some(_), None) => return Err("a static_part needs its system".into()),
            (Some(s), Some(cfg)) => {
                if s.kind != STATIC_KIND {
                    return Err(format!(
                        "static_part.kind `{}` not supported (expected `{STATIC_KIND}`)",
                        s.kind
                    ));
                }
                Some(s.table(cfg, Quantity::Reaction)?)
            }
        };
        let bank = FilterBank::new(self.filters.time_constants.clone())
            .map_err(|e| format!("filters: {e}"))?;
        MemoryModel::new(statics, bank, self.terms.clone(), self.coefficients.clone())
    }
}

/// A coefficient file of either version.
#[derive(Clone, Debug, PartialEq)]
pub enum ModelFile {
    /// Version 1: the memoryless polynomial.
    Equivalent(Box<CoefficientFile>),
    /// Version 2: the memory model.
    Memory(Box<MemoryFile>),
}

impl ModelFile {
    /// Parse JSON text of either version (the version field decides).
    pub fn from_json_str(text: &str, origin: Option<&Path>) -> Result<ModelFile, CoefficientError> {
        let version = serde_json::from_str::<serde_json::Value>(text)
            .ok()
            .and_then(|v| v.get("version").and_then(|v| v.as_u64()));
        if version == Some(VERSION2 as u64) {
            MemoryFile::from_json_str(text, origin).map(|f| ModelFile::Memory(Box::new(f)))
        } else if version == Some(crate::identification::spread::file::VERSION3 as u64) {
            Err(CoefficientError {
                file: origin.map(Path::to_path_buf),
                message: "a version-3 file is the equivalent model of a whole spread (three \
                          degrees of freedom); this surge-only reader takes versions 1 and 2 \
                          (read it with `SpreadFile`, e.g. `mooring predict`)"
                    .into(),
            })
        } else {
            CoefficientFile::from_json_str(text, origin).map(|f| ModelFile::Equivalent(Box::new(f)))
        }
    }

    /// Read a file of either version.
    pub fn from_file(path: impl AsRef<Path>) -> Result<ModelFile, CoefficientError> {
        read_file(path.as_ref(), Self::from_json_str)
    }

    /// The model the file describes (validated on reading).
    pub fn model(&self) -> Box<dyn ForceModel> {
        match self {
            ModelFile::Equivalent(f) => Box::new(f.model()),
            ModelFile::Memory(f) => Box::new(
                f.model()
                    .expect("a validated version-2 file always makes a model"),
            ),
        }
    }

    /// The version-1 model, when the file is version 1.
    pub fn equivalent(&self) -> Option<EquivalentModel> {
        match self {
            ModelFile::Equivalent(f) => Some(f.model()),
            ModelFile::Memory(_) => None,
        }
    }
}
