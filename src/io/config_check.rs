//! The checks of a [`SystemConfig`] (every value in range, every reference resolved, every
//! line able to reach its anchor), applied when a file is read ([`SystemConfig::from_json_str`]).
//! An error names the field as a JSON path (`lines[1].length`) and says what is wrong.

use super::config::{
    ConfigError, SystemConfig, MAX_CHORD_STRAIN, MAX_LINES, MAX_SEGMENTS, MAX_TOTAL_SEGMENTS,
};
use crate::io::number::{Num, Vec3};

impl SystemConfig {
    /// Check every value; the returned error has no file set.
    pub fn validate(&self) -> Result<(), ConfigError> {
        let err = |field: String, message: String| ConfigError {
            file: None,
            field,
            message,
        };
        let positive = |field: &str, v: f64, max: f64| -> Result<(), ConfigError> {
            if !v.is_finite() || v <= 0.0 || v > max {
                Err(err(
                    field.to_string(),
                    format!("must be positive and at most {max:e}, got {}", Num(v)),
                ))
            } else {
                Ok(())
            }
        };
        let non_negative = |field: &str, v: f64, max: f64| -> Result<(), ConfigError> {
            if !v.is_finite() || v < 0.0 || v > max {
                Err(err(
                    field.to_string(),
                    format!("must be between 0 and {max:e}, got {}", Num(v)),
                ))
            } else {
                Ok(())
            }
        };

        if self.name.trim().is_empty() {
            return Err(err("name".into(), "must not be empty".into()));
        }
        let env = &self.environment;
        positive("environment.water_depth", env.water_depth, 1.2e4)?;
        positive("environment.water_density", env.water_density, 2.0e4)?;
        positive("environment.gravity", env.gravity, 100.0)?;
        non_negative("seabed.stiffness", self.seabed.stiffness, 1e12)?;
        non_negative("seabed.damping", self.seabed.damping, 1e12)?;
        if let Some(dt) = self.simulation.dt {
            positive("simulation.dt", dt, 10.0)?;
        }
        if let super::config::Integrator::Implicit(s) = &self.simulation.integrator {
            let f = |k: &str| format!("simulation.integrator.implicit.{k}");
            if !(0.0..=1.0).contains(&s.rho_inf) {
                return Err(err(
                    f("rho_inf"),
                    format!("must be within [0, 1], got {}", s.rho_inf),
                ));
            }
            positive(&f("tolerance"), s.tolerance, 0.1)?;
            if !(1..=1000).contains(&s.max_iterations) {
                return Err(err(
                    f("max_iterations"),
                    format!("must be within [1, 1000], got {}", s.max_iterations),
                ));
            }
            if self.simulation.dt.is_none() {
                return Err(err(
                    "simulation.dt".into(),
                    "the implicit integrator needs its step `dt` [s]".into(),
                ));
            }
        }
        if let Some(v) = &self.vessel {
            if v.reference_point
                .iter()
                .any(|c| !c.is_finite() || c.abs() > 1e6)
            {
                return Err(err(
                    "vessel.reference_point".into(),
                    format!(
                        "coordinates must be finite and within 1e6 m, got {}",
                        Vec3(v.reference_point)
                    ),
                ));
            }
        }

        if self.line_types.is_empty() {
            return Err(err(
                "line_types".into(),
                "at least one line type is needed".into(),
            ));
        }
        for (name, lt) in &self.line_types {
            let f = |s: &str| format!("line_types.{name}.{s}");
            positive(&f("diameter"), lt.diameter, 100.0)?;
            if let Some(db) = lt.buoyancy_diameter {
                positive(&f("buoyancy_diameter"), db, 100.0)?;
            }
            positive(&f("mass_per_length"), lt.mass_per_length, 1e6)?;
            match (lt.axial_stiffness, lt.youngs_modulus) {
                (Some(ea), None) => positive(&f("axial_stiffness"), ea, 1e14)?,
                (None, Some(e)) => positive(&f("youngs_modulus"), e, 1e15)?,
                (Some(_), Some(_)) => {
                    return Err(err(
                        f("axial_stiffness"),
                        "give either axial_stiffness (EA) or youngs_modulus (E), not both".into(),
                    ))
                }
                (None, None) => {
                    return Err(err(
                        f("axial_stiffness"),
                        "missing: give axial_stiffness (EA, N) or youngs_modulus (E, N/m2)".into(),
                    ))
                }
            }
            non_negative(&f("cdn"), lt.cdn, 100.0)?;
            non_negative(&f("cdt"), lt.cdt, 100.0)?;
            non_negative(&f("can"), lt.can, 100.0)?;
            non_negative(&f("cat"), lt.cat, 100.0)?;
            non_negative(&f("internal_damping"), lt.internal_damping, 1e14)?;
            let w = lt.weight_in_water(env);
            if w <= 0.0 {
                return Err(err(
                    f("mass_per_length"),
                    format!(
                        "the line must sink: weight in water is {w:.3} N/m (mass {} kg/m, \
                         displaced {:.3} kg/m)",
                        lt.mass_per_length,
                        env.water_density * lt.displaced_area()
                    ),
                ));
            }
        }

        if self.lines.is_empty() {
            return Err(err("lines".into(), "at least one line is needed".into()));
        }
        if self.lines.len() > MAX_LINES {
            return Err(err(
                "lines".into(),
                format!(
                    "{} lines, more than the {MAX_LINES} accepted",
                    self.lines.len()
                ),
            ));
        }
        let depth = env.water_depth;
        for (i, l) in self.lines.iter().enumerate() {
            let f = |s: &str| format!("lines[{i}].{s}");
            // Line names label CSV columns and FMU variables: one rule (config's module docs).
            if let Some(problem) = super::config::line_name_problem(&l.name) {
                return Err(err(
                    f("name"),
                    format!(
                        "`{}` is not a valid line name: {problem}; a line name is {} (it \
                         labels the CSV columns `T_<name>` and the FMU's outputs)",
                        l.name.escape_debug(),
                        super::config::line_name_rule()
                    ),
                ));
            }
            // Line names label the output columns (`T_<name>`) and FMU variables: one each.
            if let Some(j) = self.lines[..i].iter().position(|o| o.name == l.name) {
                return Err(err(
                    f("name"),
                    format!(
                        "`{}` is already the name of lines[{j}]; names must be unique",
                        l.name.escape_debug()
                    ),
                ));
            }
            let known_type = |field: String, t: &str| -> Result<(), ConfigError> {
                if self.line_types.contains_key(t) {
                    return Ok(());
                }
                let known: Vec<&str> = self.line_types.keys().map(String::as_str).collect();
                Err(err(
                    field,
                    format!("unknown line type `{t}` (known: {})", known.join(", ")),
                ))
            };
            let segments_ok = |field: String, n: usize| -> Result<(), ConfigError> {
                if n == 0 || n > MAX_SEGMENTS {
                    Err(err(
                        field,
                        format!("must be between 1 and {MAX_SEGMENTS}, got {n}"),
                    ))
                } else {
                    Ok(())
                }
            };
            match (&l.sections, &l.line_type, l.length, l.segments) {
                (None, Some(t), Some(length), Some(n)) => {
                    known_type(f("line_type"), t)?;
                    positive(&f("length"), length, 1e5)?;
                    segments_ok(f("segments"), n)?;
                }
                (None, ..) => {
                    let missing: Vec<&str> = [
                        ("line_type", l.line_type.is_none()),
                        ("length", l.length.is_none()),
                        ("segments", l.segments.is_none()),
                    ]
                    .iter()
                    .filter(|m| m.1)
                    .map(|m| m.0)
                    .collect();
                    return Err(err(
                        f(missing[0]),
                        format!(
                            "missing {}: give `line_type`, `length` and `segments`, or `sections` (a list \
                             of {{line_type, length, segments}}, anchor end first)",
                            missing.join(", ")
                        ),
                    ));
                }
                (Some(sections), None, None, None) => {
                    if sections.is_empty() {
                        return Err(err(f("sections"), "at least one section is needed".into()));
                    }
                    for (k, s) in sections.iter().enumerate() {
                        let g = |n: &str| format!("lines[{i}].sections[{k}].{n}");
                        known_type(g("line_type"), &s.line_type)?;
                        positive(&g("length"), s.length, 1e5)?;
                        segments_ok(g("segments"), s.segments)?;
                    }
                    let total = l.total_segments();
                    if total > MAX_SEGMENTS {
                        return Err(err(
                            f("sections"),
                            format!(
                                "the sections have {total} segments in all, more than                                  {MAX_SEGMENTS}"
                            ),
                        ));
                    }
                }
                (Some(_), ..) => {
                    let both: Vec<&str> = [
                        ("line_type", l.line_type.is_some()),
                        ("length", l.length.is_some()),
                        ("segments", l.segments.is_some()),
                    ]
                    .iter()
                    .filter(|m| m.1)
                    .map(|m| m.0)
                    .collect();
                    return Err(err(
                        f(both[0]),
                        format!(
                            "a line with `sections` takes its line type, length and segments from them: \
                             remove {}",
                            both.join(", ")
                        ),
                    ));
                }
            }
            let fair = self.fairlead_earth(i);
            for (k, p) in [("anchor", &l.anchor), ("fairlead", &l.fairlead)] {
                if p.iter().any(|c| !c.is_finite() || c.abs() > 1e6) {
                    return Err(err(
                        f(k),
                        format!(
                            "coordinates must be finite and within 1e6 m, got {}",
                            Vec3(*p)
                        ),
                    ));
                }
            }
            let tol = 1e-6 * depth.max(1.0);
            if (l.anchor[2] + depth).abs() > tol {
                let where_ = if l.anchor[2] > -depth {
                    "above"
                } else {
                    "below"
                };
                return Err(err(
                    f("anchor"),
                    format!(
                        "the anchor must lie on the seabed (z = {:.3} m); it is {where_} it, at z = {}",
                        -depth, l.anchor[2]
                    ),
                ));
            }
            if fair[2] > 0.0 || fair[2] <= -depth {
                return Err(err(
                    f("fairlead"),
                    format!(
                        "the fairlead must be in the water column (-{depth} < z <= 0), got z = {} \
                         (earth frame, at the mean pose)",
                        fair[2]
                    ),
                ));
            }
            let d = [
                fair[0] - l.anchor[0],
                fair[1] - l.anchor[1],
                fair[2] - l.anchor[2],
            ];
            let chord = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            let length = l.total_length();
            if chord > length * (1.0 + MAX_CHORD_STRAIN) {
                return Err(err(
                    f(if l.sections.is_some() {
                        "sections"
                    } else {
                        "length"
                    }),
                    format!(
                        "the line is too short to reach its anchor: unstretched length {} m, \
                         anchor-fairlead distance {chord:.3} m (more than {:.0}% strain)",
                        length,
                        100.0 * MAX_CHORD_STRAIN
                    ),
                ));
            }
        }
        let total: usize = self.lines.iter().map(|l| l.total_segments()).sum();
        if total > MAX_TOTAL_SEGMENTS {
            return Err(err(
                "lines".into(),
                format!(
                    "the lines have {total} segments in all, more than the \
                     {MAX_TOTAL_SEGMENTS} accepted (fewer segments per line, or fewer lines)"
                ),
            ));
        }
        Ok(())
    }
}
