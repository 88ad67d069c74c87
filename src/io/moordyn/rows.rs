//! The rows and sections of a MoorDyn v2 input file (the format: [`super`]).

use crate::io::config::LineType;

#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Section {
    Front,
    LineTypes,
    Points,
    Lines,
    Options,
    Ignored,
    Refused(&'static str),
    End,
}

pub(super) fn section_of(header: &str) -> Section {
    let u = header.to_uppercase();
    let has = |keys: &[&str]| keys.iter().any(|k| u.contains(k));
    if has(&["LINE DICTIONARY", "LINE TYPES"]) {
        Section::LineTypes
    } else if has(&["ROD DICTIONARY", "ROD TYPES"]) {
        Section::Refused("rod types")
    } else if has(&["BODIES", "BODY LIST", "BODY PROPERTIES"]) {
        Section::Refused("bodies")
    } else if has(&["RODS", "ROD LIST", "ROD PROPERTIES"]) {
        Section::Refused("rods")
    } else if has(&[
        "POINTS",
        "POINT LIST",
        "POINT PROPERTIES",
        "CONNECTION PROPERTIES",
        "NODE PROPERTIES",
    ]) {
        Section::Points
    } else if has(&["LINES", "LINE LIST", "LINE PROPERTIES"]) {
        Section::Lines
    } else if has(&["OPTIONS"]) {
        Section::Options
    } else if has(&["FAILURE"]) {
        Section::Refused("line failures")
    } else if has(&["CONTROL"]) {
        Section::Refused("line control")
    } else if has(&["EXTERNAL LOADS"]) {
        Section::Refused("external loads")
    } else if has(&["END"]) && !has(&["MOORDYN"]) {
        Section::End
    } else {
        Section::Ignored
    }
}

/// One data row: its 1-based line, its fields, its comment.
pub(super) struct Row<'a> {
    pub(super) line: usize,
    pub(super) fields: Vec<&'a str>,
    pub(super) comment: &'a str,
}

pub(super) struct TypeRow {
    pub(super) line: usize,
    pub(super) name: String,
    pub(super) lt: LineType,
    /// `BA/-zeta` as given (negative: damping ratio).
    pub(super) ba: f64,
}

#[derive(Clone, Copy, PartialEq)]
pub(super) enum PointKind {
    Fixed,
    Coupled,
}

pub(super) struct PointRow {
    pub(super) line: usize,
    pub(super) kind: PointKind,
    pub(super) r: [f64; 3],
}

pub(super) struct LineRow {
    pub(super) line: usize,
    pub(super) id: usize,
    pub(super) name: String,
    pub(super) line_type: String,
    pub(super) a: usize,
    pub(super) b: usize,
    pub(super) length: f64,
    pub(super) segments: usize,
}

/// Options that steer only MoorDyn's own run (lower case).
pub(super) const RUN_OPTIONS: [&str; 21] = [
    "writelog",
    "cfl",
    "tscheme",
    "dtic",
    "icdt",
    "tmaxic",
    "ictmax",
    "cdscaleic",
    "icdfac",
    "threshic",
    "icthresh",
    "gendynamicic",
    "icgendynamic",
    "fileic",
    "icfile",
    "dtout",
    "writeunits",
    "disableoutput",
    "disableouttime",
    "dtwave",
    "unifycurrentgrid",
];

/// Options that change the physics and have no counterpart: refused unless 0.
pub(super) const PHYSICS_OPTIONS: [&str; 7] = [
    "frictioncoefficient",
    "fricdamp",
    "statdynfricscale",
    "wavekin",
    "currents",
    "seafloorfile",
    "waterkin",
];

pub(super) fn num(row: &Row, i: usize, what: &str) -> Result<f64, String> {
    let s = row.fields[i];
    s.parse::<f64>()
        .ok()
        .filter(|x| x.is_finite())
        .ok_or_else(|| format!("{what} (column {}): `{s}` is not a number", i + 1))
}

pub(super) fn line_type(row: &Row) -> Result<TypeRow, String> {
    let f = &row.fields;
    if !matches!(f.len(), 10 | 11 | 13) {
        return Err(format!(
            "a line type has 10 columns (TypeName Diam Mass/m EA BA/-zeta EI Cd Ca CdAx CaAx, \
             MoorDyn v2; optionally Cl, dF, cF), this row has {}{}",
            f.len(),
            if f.len() == 9 {
                ": a MoorDyn v1 file? (v1 has no EI column and orders Can Cat Cdn Cdt)"
            } else {
                ""
            }
        ));
    }
    for (i, what) in [(3, "EA"), (4, "BA/-zeta"), (5, "EI")] {
        if f[i].contains('|') || f[i].parse::<f64>().is_err() {
            return Err(format!(
                "{what} `{}`: nonlinear (curve file) and viscoelastic (`|`) properties are not \
                 supported; give a number",
                f[i]
            ));
        }
    }
    let ei = num(row, 5, "EI")?;
    if ei != 0.0 {
        return Err(format!(
            "EI = {ei}: bending stiffness is not supported (give 0)"
        ));
    }
    if f.len() > 10 && num(row, 10, "Cl")? != 0.0 {
        return Err("Cl: vortex-induced vibration is not supported (give 0)".into());
    }
    let ba = num(row, 4, "BA/-zeta")?;
    Ok(TypeRow {
        line: row.line,
        name: f[0].to_string(),
        ba,
        lt: LineType {
            diameter: num(row, 1, "Diam")?,
            buoyancy_diameter: None,
            mass_per_length: num(row, 2, "Mass/m")?,
            axial_stiffness: Some(num(row, 3, "EA")?),
            youngs_modulus: None,
            cdn: num(row, 6, "Cd")?,
            can: num(row, 7, "Ca")?,
            cdt: num(row, 8, "CdAx")?,
            cat: num(row, 9, "CaAx")?,
            internal_damping: ba.max(0.0),
        },
    })
}

pub(super) fn point(row: &Row, before: usize) -> Result<PointRow, String> {
    let f = &row.fields;
    if f.len() != 9 && f.len() != 12 {
        return Err(format!(
            "a point has 9 columns (ID Attachment X Y Z Mass Volume CdA Ca; 12 with FX FY FZ), \
             this row has {}",
            f.len()
        ));
    }
    if f[0].parse::<usize>().ok() != Some(before + 1) {
        return Err(format!(
            "point ID `{}`: IDs must run 1, 2, 3, ... (expected {})",
            f[0],
            before + 1
        ));
    }
    let word: String = f[1]
        .chars()
        .take_while(|c| c.is_ascii_alphabetic())
        .collect();
    let kind = match word.to_uppercase().as_str() {
        "ANCHOR" | "FIXED" | "FIX" => PointKind::Fixed,
        "FAIRLEAD" | "VESSEL" | "VES" | "COUPLED" | "CPLD" => PointKind::Coupled,
        "POINT" | "CONNECT" | "CON" | "FREE" => {
            return Err(format!(
                "`{}` point: free connection points are not imported yet (a line of sections \
                 can be written as `sections` in the system file; clump weights and buoys are \
                 not in the format): every line must run from a Fixed anchor to a \
                 Vessel/Coupled fairlead",
                f[1]
            ))
        }
        "BODY" => return Err(format!("`{}`: points on bodies are not supported", f[1])),
        _ => return Err(format!("unknown point attachment `{}`", f[1])),
    };
    let r = [num(row, 2, "X")?, num(row, 3, "Y")?, num(row, 4, "Z")?];
    if kind == PointKind::Coupled {
        let extra: Vec<usize> = (5..f.len()).collect();
        for i in extra {
            if num(row, i, "point property")? != 0.0 {
                return Err(format!(
                    "column {} = {}: mass, volume, force and drag of a fairlead point are not \
                     supported (give 0)",
                    i + 1,
                    f[i]
                ));
            }
        }
    }
    Ok(PointRow {
        line: row.line,
        kind,
        r,
    })
}

pub(super) fn line(row: &Row, before: usize) -> Result<LineRow, String> {
    let f = &row.fields;
    if f.len() < 7 {
        return Err(format!(
            "a line has 7 columns (ID LineType AttachA AttachB UnstrLen NumSegs LineOutputs), \
             this row has {}",
            f.len()
        ));
    }
    let id = before + 1;
    if f[0].parse::<usize>().ok() != Some(id) {
        return Err(format!(
            "line ID `{}`: IDs must run 1, 2, 3, ... (expected {id})",
            f[0]
        ));
    }
    let attach = |i: usize| -> Result<usize, String> {
        f[i].parse::<usize>().map_err(|_| {
            format!(
                "attachment `{}`: only point IDs are supported (rod ends are not)",
                f[i]
            )
        })
    };
    let segments = f[5]
        .parse::<usize>()
        .map_err(|_| format!("NumSegs `{}` is not a whole number", f[5]))?;
    let word = row.comment.split_whitespace().next().unwrap_or("");
    let name = if crate::io::config::line_name_problem(word).is_none() {
        word.to_string()
    } else {
        format!("line{id}")
    };
    Ok(LineRow {
        line: row.line,
        id,
        name,
        line_type: f[1].to_string(),
        a: attach(2)?,
        b: attach(3)?,
        length: num(row, 4, "UnstrLen")?,
        segments,
    })
}
