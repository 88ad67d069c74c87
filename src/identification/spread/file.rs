//! The coefficient file version 3: the equivalent model of a whole spread (JSON).
//!
//! ```json
//! { "format": "mooring-fmu/equivalent-force", "version": 3, "kind": "spread",
//!   "system": {...},                       // the spread
//!   "setup": { "motion": {...}, ... },     // the per-line identification experiment
//!   "lines": [{ "name": "bow_port_40", "model": 0 }, ...],
//!   "models": [{ "members": ["bow_port_40", ...], "span": 1067.4, "height": 400,
//!                "inline": <version-2 file of the canonical line, with its static part>,
//!                "transverse": <version-2 file without static part>,
//!                "vertical": <static part of kind "catenary_vertical_table">,
//!                "vertical_fit": {...},
//!                "vertical_remainder": { "remainder": <version-2 file without static
//!                                        part, the in-line time constants>,
//!                                        "fit": {...} } }],
//!   "sign_convention": "..." }
//! ```
//!
//! Each line model is written as version-2 files ([`MemoryFile`]) and read through them, so
//! their checks apply. On reading, the lines are grouped again from `system`
//! ([`DistinctLines::of`]) and must match `lines` and `models` (members, spans, heights and
//! each in-line file's canonical system, exactly). Numbers read back bit-identically
//! (serde_json `float_roundtrip`), and so do predictions. `vertical_remainder` is optional:
//! a file written before it existed reads as before (the vertical force is the table alone).

use crate::identification::coefficients::{read_file, CoefficientError, SignalRecord, FORMAT};
use crate::identification::memory::file::{MemoryFile, ModelFile, StaticPart};
use crate::identification::memory::quasistatic::Quantity;
use crate::identification::metrics::Metrics;
use crate::identification::spread::composed::range::LineBounds;
use crate::identification::spread::composed::SpreadEquivalent;
use crate::identification::spread::identify::LineSetup;
use crate::identification::spread::line_model::{LineModel, Part};
use crate::identification::spread::lines::DistinctLines;
use crate::identification::spread::system::SpreadFit;
use crate::io::config::SystemConfig;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The version of the spread file.
pub const VERSION3: u32 = 3;
/// `kind`.
pub const SPREAD_KIND: &str = "spread";
/// `models[].vertical.kind`.
pub const VERTICAL_KIND: &str = "catenary_vertical_table";
/// `sign_convention` of the spread file.
pub const SPREAD_SIGN_CONVENTION: &str = "loads of the mooring on the vessel, earth frame: Fx, \
    Fy, Fz [N] (Fz negative: the lines pull down), Mz [N m] about the reference point's \
    vertical, counter-clockwise positive; per line the in-line force R (positive towards the \
    anchor), transverse T and vertical V (positive downwards), f = -R e - T n - V e_z";

/// Which model a line uses.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LineUse {
    /// The line's name (as in `system`).
    pub name: String,
    /// Index into `models`.
    pub model: usize,
}

/// One line model as written.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LineModelFile {
    /// The lines that use it.
    pub members: Vec<String>,
    /// Mean-pose horizontal span `X0` [m].
    pub span: f64,
    /// Fairlead height above the anchor [m].
    pub height: f64,
    /// The in-line model (version 2, with the canonical system and its static part).
    pub inline: MemoryFile,
    /// The transverse model (version 2, no static part).
    pub transverse: MemoryFile,
    /// The vertical force table.
    pub vertical: StaticPart,
    /// The vertical table against the recorded vertical force.
    pub vertical_fit: Metrics,
    /// The vertical remainder (absent in files written before it: the table alone).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vertical_remainder: Option<VerticalRemainderFile>,
}

/// A line model's vertical remainder as written.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VerticalRemainderFile {
    /// The remainder `V - V_qs` over the in-line variables and filter states (version 2, no
    /// static part, the in-line model's time constants).
    pub remainder: MemoryFile,
    /// The table plus the remainder against the recorded vertical force.
    pub fit: Metrics,
}

impl LineModelFile {
    /// The remainders' files, in the order of the line model's coefficients
    /// ([`LineModel::coefficients`]).
    pub fn remainders(&self) -> impl Iterator<Item = (Part, &MemoryFile)> {
        [
            (Part::Inline, Some(&self.inline)),
            (Part::Transverse, Some(&self.transverse)),
            (
                Part::Vertical,
                self.vertical_remainder.as_ref().map(|v| &v.remainder),
            ),
        ]
        .into_iter()
        .filter_map(|(p, f)| f.map(|f| (p, f)))
    }
}

/// A version-3 coefficient file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpreadFile {
    /// Always [`FORMAT`].
    pub format: String,
    /// Always [`VERSION3`].
    pub version: u32,
    /// Always [`SPREAD_KIND`].
    pub kind: String,
    /// The spread.
    pub system: SystemConfig,
    /// The per-line identification experiment.
    pub setup: LineSetup,
    /// Every line of `system`, in order, with its model.
    pub lines: Vec<LineUse>,
    /// The distinct line models.
    pub models: Vec<LineModelFile>,
    /// Always [`SPREAD_SIGN_CONVENTION`].
    pub sign_convention: String,
}

fn signal(setup: &LineSetup, s: &Option<crate::identification::signal::Signal>) -> SignalRecord {
    let signal = s.clone().expect("a line setup drives x and y");
    SignalRecord::Generated {
        description: format!("canonical line under {}", setup.motion.describe()),
        signal,
        duration: setup.fit_end,
        output_dt: setup.output_dt,
        fit_start: setup.fit_start,
        fit_end: setup.fit_end,
    }
}

impl SpreadFile {
    /// The file of an identified spread.
    pub fn from_fit(fit: &SpreadFit) -> SpreadFile {
        let models = fit
            .lines
            .models
            .iter()
            .zip(&fit.fits)
            .map(|(class, f)| {
                let v = f.model.vertical();
                LineModelFile {
                    members: class
                        .members
                        .iter()
                        .map(|&i| fit.system.lines[i].name.clone())
                        .collect(),
                    span: class.span,
                    height: class.height,
                    inline: MemoryFile::from_fit(
                        &f.inline,
                        Some(class.canonical.clone()),
                        signal(&fit.setup, &fit.setup.motion.x),
                    ),
                    transverse: MemoryFile::from_fit(
                        &f.transverse,
                        None,
                        signal(&fit.setup, &fit.setup.motion.y),
                    ),
                    vertical: StaticPart {
                        kind: VERTICAL_KIND.into(),
                        recompute: "the vertical fairlead force V (positive downwards) of the \
                            in-line file's system at table_x; table_slope its central \
                            differences over 1e-3 m"
                            .into(),
                        interpolation: "cubic Hermite on the evenly spaced table_x with the \
                            slopes table_slope"
                            .into(),
                        outside: "beyond the table the catenary is evaluated directly".into(),
                        max_interpolation_error: v.error_bound(),
                        table_x: v.table_x().to_vec(),
                        table_r: v.table_r().to_vec(),
                        table_slope: v.table_slope().to_vec(),
                    },
                    vertical_fit: f.vertical.clone(),
                    vertical_remainder: Some(VerticalRemainderFile {
                        remainder: MemoryFile::from_fit(
                            &f.vertical_remainder,
                            None,
                            signal(&fit.setup, &fit.setup.motion.x),
                        ),
                        fit: f.vertical_model.clone(),
                    }),
                }
            })
            .collect();
        SpreadFile {
            format: FORMAT.into(),
            version: VERSION3,
            kind: SPREAD_KIND.into(),
            system: fit.system.clone(),
            setup: fit.setup.clone(),
            lines: fit
                .lines
                .lines
                .iter()
                .map(|l| LineUse {
                    name: l.name.clone(),
                    model: l.model,
                })
                .collect(),
            models,
            sign_convention: SPREAD_SIGN_CONVENTION.into(),
        }
    }

    /// Pretty-printed JSON.
    pub fn to_json_string(&self) -> String {
        serde_json::to_string_pretty(self).expect("a coefficient file always serialises")
    }

    /// True when `text` is JSON with `version` 3 (whatever else it holds).
    pub fn is_version3(text: &str) -> bool {
        serde_json::from_str::<serde_json::Value>(text)
            .ok()
            .and_then(|v| v.get("version").and_then(|v| v.as_u64()))
            == Some(VERSION3 as u64)
    }

    /// Parse and validate JSON text of version 3; `origin` names the file in errors.
    pub fn from_json_str(
        text: &str,
        origin: Option<&Path>,
    ) -> Result<SpreadFile, CoefficientError> {
        let err = |message: String| CoefficientError {
            file: origin.map(Path::to_path_buf),
            message,
        };
        let value: serde_json::Value =
            serde_json::from_str(text).map_err(|e| err(format!("not valid JSON: {e}")))?;
        if value.get("format").and_then(|f| f.as_str()) != Some(FORMAT)
            || value.get("version").and_then(|v| v.as_u64()) != Some(VERSION3 as u64)
            || value.get("kind").and_then(|v| v.as_str()) != Some(SPREAD_KIND)
        {
            return Err(err(format!(
                "not a version-{VERSION3} spread coefficient file (format `{FORMAT}`, kind \
                 `{SPREAD_KIND}`)"
            )));
        }
        let f: SpreadFile = serde_path_to_error::deserialize(value).map_err(|e| {
            let path = e.path().to_string();
            err(format!("field `{path}`: {}", e.into_inner()))
        })?;
        f.model().map_err(err)?;
        Ok(f)
    }

    /// Read and validate a file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<SpreadFile, CoefficientError> {
        read_file(path.as_ref(), Self::from_json_str)
    }

    /// Check the fields against the system and build the composed model.
    pub fn model(&self) -> Result<SpreadEquivalent, String> {
        if self.sign_convention != SPREAD_SIGN_CONVENTION {
            return Err("sign_convention: not this program's convention".into());
        }
        self.system.validate().map_err(|e| format!("system: {e}"))?;
        let grouped = DistinctLines::of(&self.system);
        let names: Vec<&str> = grouped.lines.iter().map(|l| l.name.as_str()).collect();
        let uses: Vec<(&str, usize)> = self
            .lines
            .iter()
            .map(|l| (l.name.as_str(), l.model))
            .collect();
        let expected: Vec<(&str, usize)> = names
            .iter()
            .zip(&grouped.lines)
            .map(|(n, l)| (*n, l.model))
            .collect();
        if uses != expected {
            let list = |v: &[(&str, usize)]| {
                v.iter()
                    .map(|(n, m)| format!("`{n}` model {m}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            return Err(format!(
                "lines: {} do not match the system's lines grouped by geometry: {}",
                list(&uses),
                list(&expected)
            ));
        }
        if self.models.len() != grouped.models.len() {
            return Err(format!(
                "{} models for {} distinct lines of the system",
                self.models.len(),
                grouped.models.len()
            ));
        }
        let mut models = Vec::with_capacity(self.models.len());
        for (k, (m, class)) in self.models.iter().zip(&grouped.models).enumerate() {
            let at = |e: String| format!("models[{k}]: {e}");
            let members: Vec<&str> = class
                .members
                .iter()
                .map(|&i| self.system.lines[i].name.as_str())
                .collect();
            if m.members != members || m.span != class.span || m.height != class.height {
                let list = |v: &[&str]| format!("`{}`", v.join("`, `"));
                let given: Vec<&str> = m.members.iter().map(String::as_str).collect();
                return Err(at(format!(
                    "members {}, span {} m, height {} m do not match the system's {}, {} m, {} m",
                    list(&given),
                    m.span,
                    m.height,
                    list(&members),
                    class.span,
                    class.height
                )));
            }
            if m.inline.system.as_ref() != Some(&class.canonical) {
                return Err(at(
                    "inline.system is not the canonical system of the line".into()
                ));
            }
            if m.inline.static_part.is_none() || m.transverse.static_part.is_some() {
                return Err(at(
                    "the in-line model needs a static part and the transverse one has none".into(),
                ));
            }
            if m.vertical.kind != VERTICAL_KIND {
                return Err(at(format!(
                    "vertical.kind `{}` (expected `{VERTICAL_KIND}`)",
                    m.vertical.kind
                )));
            }
            let inline = m.inline.model().map_err(|e| at(format!("inline: {e}")))?;
            let transverse = m
                .transverse
                .model()
                .map_err(|e| at(format!("transverse: {e}")))?;
            let vertical = m
                .vertical
                .table(&class.canonical, Quantity::Vertical)
                .map_err(|e| at(format!("vertical: {e}")))?;
            let vertical_remainder = match &m.vertical_remainder {
                None => None,
                Some(v) => {
                    if v.remainder.static_part.is_some() {
                        return Err(at("the vertical remainder has no static part".into()));
                    }
                    Some(
                        v.remainder
                            .model()
                            .map_err(|e| at(format!("vertical_remainder: {e}")))?,
                    )
                }
            };
            models.push(
                LineModel::new(m.span, inline, transverse, vertical, vertical_remainder)
                    .map_err(at)?,
            );
        }
        SpreadEquivalent::new(models, &grouped.lines, self.system.reference_point())
    }
}

/// A coefficient file of any version: the surge-only models (versions 1 and 2,
/// [`ModelFile`]) or a spread's composed model (version 3, [`SpreadFile`]). What the FMU's
/// factory and `fmu-build` read.
#[derive(Clone, Debug, PartialEq)]
pub enum AnyModelFile {
    /// Version 1 or 2.
    Surge(ModelFile),
    /// Version 3.
    Spread(Box<SpreadFile>),
}

impl AnyModelFile {
    /// Parse JSON text of any version (the version field decides); `origin` names the file
    /// in errors.
    pub fn from_json_str(text: &str, origin: Option<&Path>) -> Result<Self, CoefficientError> {
        if SpreadFile::is_version3(text) {
            SpreadFile::from_json_str(text, origin).map(|f| AnyModelFile::Spread(Box::new(f)))
        } else {
            ModelFile::from_json_str(text, origin).map(AnyModelFile::Surge)
        }
    }

    /// Read a file of any version.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, CoefficientError> {
        read_file(path.as_ref(), Self::from_json_str)
    }

    /// The system the file was identified for (`None`: fitted to a record of unknown
    /// origin).
    pub fn system(&self) -> Option<&SystemConfig> {
        match self {
            AnyModelFile::Surge(ModelFile::Equivalent(f)) => f.system.as_ref(),
            AnyModelFile::Surge(ModelFile::Memory(f)) => f.system.as_ref(),
            AnyModelFile::Spread(f) => Some(&f.system),
        }
    }
}

impl SpreadFile {
    /// Each line model's identified bounds ([`LineBounds`]): `max(|min|, |max|)` of `x`, `v`,
    /// `a` of the in-line model's identified range (`x`, `u`, `a_u`) and of `v`, `a` of the
    /// transverse model's (`w`, `a_w`).
    pub fn line_bounds(&self) -> Vec<LineBounds> {
        let b = |r: &crate::identification::memory::file::IdentifiedRange, k: usize| {
            r.minimum[k].abs().max(r.maximum[k].abs())
        };
        self.models
            .iter()
            .map(|m| {
                let (i, t) = (&m.inline.identified_range, &m.transverse.identified_range);
                [b(i, 0), b(i, 1), b(i, 2), b(t, 1), b(t, 2)]
            })
            .collect()
    }
}
