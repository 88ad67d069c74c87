//! MoorDyn v2 input files (`lines.dat`) converted into a system file
//! ([`crate::io::config::SystemConfig`]): `mooring import-moordyn lines.dat -o system.json`.
//!
//! The format as MoorDyn-C v2 reads it: free-form lines up to the first section header; a
//! section header is a line holding `---` and a key phrase (any case); a table section
//! (line types, points, lines) has two lines of column names and units after its header, then
//! one row per entry, fields separated by white space, up to the next header; `OPTIONS` rows
//! are `value name`. `#` starts a comment (to the end of the line). Recognised sections:
//! `LINE TYPES` (or `LINE DICTIONARY`), `POINTS` (`POINT LIST`, `POINT PROPERTIES`,
//! `CONNECTION PROPERTIES`, `NODE PROPERTIES`), `LINES` (`LINE LIST`, `LINE PROPERTIES`),
//! `OPTIONS`; `OUTPUTS` and unknown sections are ignored (MoorDyn ignores unknown ones too);
//! `BODIES`, `RODS`, `ROD TYPES`, `FAILURE`, `CONTROL`, `EXTERNAL LOADS` with entries are
//! refused. `END` ends the file.
//!
//! Mapping (SI units in both):
//!
//! | MoorDyn | system file |
//! |---|---|
//! | line type `Diam` (volume-equivalent diameter, also MoorDyn's drag and seabed-contact diameter) | `diameter` (no `buoyancy_diameter`: one diameter for everything, as in MoorDyn) |
//! | `Mass/m` | `mass_per_length` |
//! | `EA` | `axial_stiffness` (a curve file or `\|`-separated viscoelastic values are refused) |
//! | `BA/-zeta` >= 0 | `internal_damping` [N s] |
//! | `BA/-zeta` < 0 (damping ratio `zeta = -BA`) | `internal_damping = zeta (L / N) sqrt(EA m)`, MoorDyn's own conversion with the segment length `L / N` of the lines of that type (refused when they differ) |
//! | `EI` | must be 0 (no bending stiffness) |
//! | `Cd`, `Ca`, `CdAx`, `CaAx` | `cdn`, `can`, `cdt`, `cat` (same reference areas and volumes) |
//! | optional `Cl` (VIV) | must be 0 |
//! | point `Fixed` (`Anchor`, `Fix`) | the line's `anchor` (on the seabed) |
//! | point `Vessel`, `Coupled` (`Fairlead`, `Ves`, `Cpld`) | the line's `fairlead` (`z <= 0`), moved by the surge offset |
//! | point `Free` (`Connect`, `Point`), `Body<N>` | refused: the importer does not join lines at free points into a line of `sections` yet; clump weights, buoys and bodies are not in the system format |
//! | line `UnstrLen`, `NumSegs` | `length`, `segments` |
//! | `WtrDpth` | `environment.water_depth` (as in MoorDyn, at least the depth of the lowest point) |
//! | `rho` (`WtrDnsty`), `g` (`gravity`) | `environment.water_density`, `environment.gravity` (MoorDyn defaults 1025, 9.81) |
//! | `kBot`, `cBot` | `seabed.stiffness`, `seabed.damping` (MoorDyn defaults 3e6, 3e5) |
//! | `dtM` | `simulation.dt` when it is at most the lumped-mass model's derived stable step (MoorDyn's step is for its own scheme); left out with a note otherwise |
//!
//! Line names: the first word of a `#` comment on the line's row when it is a valid line name
//! ([`crate::io::config::line_name_problem`]), else `line<ID>`. The system name is the file's
//! stem. Options that only steer MoorDyn's own run (time scheme, `CFL`, initial-condition solver,
//! logging, outputs) are ignored and listed in the notes; options that change the physics
//! (`FrictionCoefficient`, `WaveKin`, `Currents`, `SeafloorFile`) are refused unless 0.

use crate::io::config::{Environment, Line, LineType, Seabed, Simulation, SystemConfig};
use std::collections::BTreeMap;
use std::fmt;
use std::path::{Path, PathBuf};

/// Why a MoorDyn file cannot be converted: the file, the 1-based line when there is one.
#[derive(Clone, Debug, PartialEq)]
pub struct MoorDynError {
    /// The input file.
    pub file: PathBuf,
    /// The 1-based line at fault.
    pub line: Option<usize>,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for MoorDynError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(l) => write!(f, "{}:{l}: {}", self.file.display(), self.message),
            None => write!(f, "{}: {}", self.file.display(), self.message),
        }
    }
}

impl std::error::Error for MoorDynError {}

/// A converted system and what the conversion chose or ignored.
#[derive(Clone, Debug)]
pub struct Import {
    /// The system (validated).
    pub system: SystemConfig,
    /// One sentence per choice (damping ratios converted, options ignored), `file:line: ...`.
    pub notes: Vec<String>,
}

mod rows;
#[cfg(test)]
mod tests;

use rows::{
    line, line_type, point, section_of, LineRow, PointKind, PointRow, Row, Section, TypeRow,
    PHYSICS_OPTIONS, RUN_OPTIONS,
};

/// Read and convert a MoorDyn v2 input file.
pub fn import_file(path: impl AsRef<Path>) -> Result<Import, MoorDynError> {
    let path = path.as_ref();
    let text = crate::io::textfile::read(path).map_err(|e| MoorDynError {
        file: path.to_path_buf(),
        line: None,
        message: format!("cannot read the file: {e}"),
    })?;
    let name = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .filter(|s| !s.trim().is_empty())
        .unwrap_or_else(|| "moordyn".into());
    import_str(&text, path, &name)
}

/// Convert the text of a MoorDyn v2 input file; `file` names it in messages, `name` is the
/// system's name.
pub fn import_str(text: &str, file: &Path, name: &str) -> Result<Import, MoorDynError> {
    let err = |line: Option<usize>, message: String| MoorDynError {
        file: file.to_path_buf(),
        line,
        message,
    };
    let mut notes = Vec::new();
    let mut section = Section::Front;
    let mut skip = 0usize;
    let mut front = Vec::new();
    let mut types: Vec<TypeRow> = Vec::new();
    let mut points: Vec<PointRow> = Vec::new();
    let mut lines: Vec<LineRow> = Vec::new();
    let mut options: BTreeMap<String, (String, usize)> = BTreeMap::new();
    let mut seen = Vec::new();

    for (k, raw) in text.lines().enumerate() {
        let n = k + 1;
        if raw.contains("---") {
            let next = section_of(raw);
            if section == Section::Front && next == Section::Ignored {
                continue; // a title banner within the free-form front matter
            }
            section = next;
            if seen.contains(&section) && section != Section::Ignored {
                return Err(err(Some(n), "this section appears twice".into()));
            }
            seen.push(section);
            skip = match section {
                Section::LineTypes | Section::Points | Section::Lines | Section::Refused(_) => 2,
                _ => 0,
            };
            if section == Section::End {
                break;
            }
            continue;
        }
        let (body, comment) = match raw.find('#') {
            Some(i) => (&raw[..i], raw[i + 1..].trim()),
            None => (raw, ""),
        };
        if section == Section::Front {
            if !raw.trim().is_empty() {
                front.push(raw.trim().to_string());
            }
            continue;
        }
        if skip > 0 {
            skip -= 1;
            continue;
        }
        let fields: Vec<&str> = body.split_whitespace().collect();
        if fields.is_empty() {
            continue;
        }
        let row = Row {
            line: n,
            fields,
            comment,
        };
        match section {
            Section::LineTypes => types.push(line_type(&row).map_err(|m| err(Some(n), m))?),
            Section::Points => points.push(point(&row, points.len()).map_err(|m| err(Some(n), m))?),
            Section::Lines => lines.push(line(&row, lines.len()).map_err(|m| err(Some(n), m))?),
            Section::Options => {
                if row.fields.len() >= 2 {
                    options.insert(row.fields[1].to_lowercase(), (row.fields[0].to_string(), n));
                }
            }
            Section::Refused(what) => {
                return Err(err(
                    Some(n),
                    format!(
                        "{what} are not supported: the importer takes lines \
                         from a fixed anchor to a vessel fairlead"
                    ),
                ))
            }
            Section::Front | Section::Ignored | Section::End => {}
        }
    }
    if types.is_empty() {
        return Err(err(None, "no LINE TYPES section with entries".into()));
    }
    if lines.is_empty() {
        return Err(err(None, "no LINES section with entries".into()));
    }

    // Options.
    let number = |key: &str, default: f64| -> Result<(f64, Option<usize>), MoorDynError> {
        match options.get(key) {
            None => Ok((default, None)),
            Some((v, n)) => v
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .map(|x| (x, Some(*n)))
                .ok_or_else(|| err(Some(*n), format!("`{key}`: `{v}` is not a number"))),
        }
    };
    let alias = |a: &str, b: &str| {
        if options.contains_key(a) {
            a.to_string()
        } else {
            b.to_string()
        }
    };
    let (g, _) = number(&alias("g", "gravity"), 9.81)?;
    let (rho, _) = number(&alias("rho", "wtrdnsty"), 1025.0)?;
    let (kbot, _) = number(&alias("kbot", "kb"), 3.0e6)?;
    let (cbot, _) = number(&alias("cbot", "cb"), 3.0e5)?;
    let (mut depth, depth_line) = number("wtrdpth", 0.0)?;
    let dt = match options.get("dtm").or_else(|| options.get("dt")) {
        Some((v, n)) => Some(
            v.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite() && *x > 0.0)
                .ok_or_else(|| err(Some(*n), format!("dtM: `{v}` is not a positive number")))?,
        ),
        None => None,
    };
    for (key, (value, n)) in &options {
        let k = key.as_str();
        if PHYSICS_OPTIONS.contains(&k) {
            if value.parse::<f64>().ok() != Some(0.0) {
                return Err(err(
                    Some(*n),
                    format!(
                        "option `{k}` = {value} is not supported (no counterpart in the model)"
                    ),
                ));
            }
        } else if RUN_OPTIONS.contains(&k) {
            notes.push(format!(
                "{}:{n}: option `{k}` ignored (it steers MoorDyn's own run only)",
                file.display()
            ));
        } else if ![
            "g", "gravity", "rho", "wtrdnsty", "kbot", "kb", "cbot", "cb", "wtrdpth", "dtm", "dt",
        ]
        .contains(&k)
        {
            notes.push(format!(
                "{}:{n}: unknown option `{k}` ignored",
                file.display()
            ));
        }
    }
    // As MoorDyn: the water depth is at least the depth of the lowest point.
    let lowest = points
        .iter()
        .map(|p| -p.r[2])
        .fold(f64::NEG_INFINITY, f64::max);
    if lowest > depth {
        notes.push(format!(
            "{}: water depth {lowest} m from the lowest point (WtrDpth {})",
            file.display(),
            if depth_line.is_some() {
                format!("{depth} m is shallower")
            } else {
                "not given".into()
            }
        ));
        depth = lowest;
    }

    // Lines: one end fixed (anchor), the other coupled (fairlead).
    let mut out_lines = Vec::new();
    let mut type_rows: BTreeMap<String, usize> = BTreeMap::new();
    for (i, t) in types.iter().enumerate() {
        if type_rows.insert(t.name.clone(), i).is_some() {
            return Err(err(
                Some(t.line),
                format!("line type `{}` defined twice", t.name),
            ));
        }
    }
    let mut line_types: BTreeMap<String, LineType> = types
        .iter()
        .map(|t| (t.name.clone(), t.lt.clone()))
        .collect();
    let mut zeta_ba: BTreeMap<String, (f64, usize)> = BTreeMap::new();
    for l in &lines {
        let get = |id: usize| -> Result<&PointRow, MoorDynError> {
            points.get(id.wrapping_sub(1)).ok_or_else(|| {
                err(
                    Some(l.line),
                    format!("there is no point {id} (the file has {})", points.len()),
                )
            })
        };
        let (pa, pb) = (get(l.a)?, get(l.b)?);
        let (anchor, fairlead) =
            match (pa.kind, pb.kind) {
                (PointKind::Fixed, PointKind::Coupled) => (pa, pb),
                (PointKind::Coupled, PointKind::Fixed) => (pb, pa),
                _ => return Err(err(
                    Some(l.line),
                    "a line must run from a Fixed point (its anchor) to a Vessel/Coupled point \
                     (its fairlead)"
                        .into(),
                )),
            };
        let Some(&ti) = type_rows.get(&l.line_type) else {
            return Err(err(
                Some(l.line),
                format!("unknown line type `{}`", l.line_type),
            ));
        };
        if (anchor.r[2] + depth).abs() > 1e-6 * depth.max(1.0) {
            return Err(err(
                Some(anchor.line),
                format!(
                    "the anchor of line {} is at z = {} m, not on the seabed (z = {} m): \
                     anchors above the seabed are not supported",
                    l.id, anchor.r[2], -depth
                ),
            ));
        }
        if fairlead.r[2] > 0.0 {
            return Err(err(
                Some(fairlead.line),
                format!(
                    "the fairlead of line {} is above the water (z = {} m); the model's \
                     fairleads are in the water column (z <= 0)",
                    l.id, fairlead.r[2]
                ),
            ));
        }
        let t = &types[ti];
        if t.ba < 0.0 {
            let lt = &t.lt;
            let ea = lt.axial_stiffness.unwrap_or(f64::NAN);
            let ba = -t.ba * l.length / l.segments as f64 * (ea * lt.mass_per_length).sqrt();
            match zeta_ba.get(&t.name) {
                Some(&(b, first)) if (b - ba).abs() > 1e-9 * b.abs() => {
                    return Err(err(
                        Some(l.line),
                        format!(
                            "line type `{}` gives a damping ratio ({}), which MoorDyn turns into \
                             BA with each line's segment length: {b} N s for line row {first}, \
                             {ba} N s here; give BA in N s, or a line type per segment length",
                            t.name, -t.ba
                        ),
                    ))
                }
                Some(_) => {}
                None => {
                    zeta_ba.insert(t.name.clone(), (ba, l.line));
                    line_types
                        .get_mut(&t.name)
                        .expect("present")
                        .internal_damping = ba;
                    notes.push(format!(
                        "{}:{}: BA/-zeta = {} of line type `{}` is a damping ratio: \
                         internal_damping = zeta (L/N) sqrt(EA m) = {ba} N s",
                        file.display(),
                        t.line,
                        t.ba,
                        t.name
                    ));
                }
            }
        }
        out_lines.push(Line {
            name: l.name.clone(),
            line_type: Some(l.line_type.clone()),
            anchor: anchor.r,
            fairlead: fairlead.r,
            length: Some(l.length),
            segments: Some(l.segments),
            sections: None,
        });
    }
    for t in &types {
        if t.ba < 0.0 && !zeta_ba.contains_key(&t.name) {
            // An unused line type with a damping ratio has no segment length to convert with.
            line_types.remove(&t.name);
            notes.push(format!(
                "{}:{}: line type `{}` is used by no line and gives a damping ratio: left out",
                file.display(),
                t.line,
                t.name
            ));
        }
    }
    let description = format!(
        "Converted by `mooring import-moordyn` from {}{}",
        file.file_name()
            .map(|f| f.to_string_lossy().into_owned())
            .unwrap_or_default(),
        front
            .iter()
            .find(|l| !l.contains("---"))
            .map(|l| format!(": {l}"))
            .unwrap_or_default()
    );
    let system = SystemConfig {
        name: name.to_string(),
        description,
        environment: Environment {
            water_depth: depth,
            water_density: rho,
            gravity: g,
        },
        seabed: Seabed {
            stiffness: kbot,
            damping: cbot,
        },
        line_types,
        lines: out_lines,
        simulation: Simulation::default(),
        vessel: None,
    };
    let mut system = system;
    system.validate().map_err(|e| {
        // Point the message at the MoorDyn row the field came from.
        let row = if let Some(rest) = e.field.strip_prefix("lines[") {
            rest.split(']')
                .next()
                .and_then(|i| i.parse::<usize>().ok())
                .and_then(|i| lines.get(i))
                .map(|l| l.line)
        } else if let Some(rest) = e.field.strip_prefix("line_types.") {
            types
                .iter()
                .find(|t| rest.starts_with(&format!("{}.", t.name)))
                .map(|t| t.line)
        } else {
            None
        };
        err(
            row,
            format!(
                "the converted system is not valid: field `{}`: {}",
                e.field, e.message
            ),
        )
    })?;
    if let Some(dt) = dt {
        // dtM is MoorDyn's step for its own scheme (RK2 by default); the lumped-mass model
        // (symplectic Euler) has its own stability limit, so a larger dtM is left out.
        let stable = crate::physics::lumped::LumpedMass::stable_time_step(&system);
        if dt <= stable {
            system.simulation.dt = Some(dt);
        } else {
            notes.push(format!(
                "{}: dtM = {dt} s is above the lumped-mass model's derived stable step \
                 {stable:.4e} s: simulation.dt left out (the derived step is used)",
                file.display()
            ));
        }
    }
    Ok(Import { system, notes })
}
