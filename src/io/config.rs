//! The mooring-system configuration file (JSON).
//!
//! Frame: global (earth), right-handed, `z` up, `z = 0` at the still-water surface, seabed at
//! `z = -water_depth`. Positions in m, forces in N, masses in kg, times in s.
//!
//! The vessel ([`Vessel`], optional) has a reference point, given in the earth frame at the
//! mean pose (default: the origin). Each fairlead is given in the vessel's body frame,
//! relative to the reference point; at the mean pose the body axes are the earth axes, so
//! the fairlead's earth position at the mean pose is `reference_point + fairlead`
//! ([`SystemConfig::fairlead_earth`]). Without a `vessel` (every file written before it
//! existed) the reference point is the origin and `fairlead` is the earth position at the mean
//! pose, as it always was. A vessel pose `x, y, psi` moves the fairleads rigidly
//! ([`crate::physics::kinematics`]); a surge offset `x` moves every fairlead by `x` along the
//! global x axis.
//!
//! A line is either one uniform piece (`line_type`, `length`, `segments`) or a list of
//! `sections` (each `line_type`, `length`, `segments`), anchor end first; exactly one of the
//! two forms ([`Line::sections`] gives both as sections).
//!
//! Every value is checked when the file is read; an error names the file and the field
//! (as a JSON path such as `lines[1].length`) and says what is wrong.
//!
//! A line's name labels CSV columns (`T_<name>`, `Fx_<name>`) and FMU variables (`T_<name>`),
//! so it follows one rule ([`line_name_problem`], the schema's `pattern`
//! [`line_name_pattern`]): 1 to [`MAX_LINE_NAME`] ASCII letters, digits, `_`, `-` or `.`,
//! starting with a letter or digit; no comma, quote, space or line break that would split or
//! shift a header.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fmt;
use std::path::{Path, PathBuf};

/// Largest accepted segment count per line (bounds memory and run time of a hostile file).
pub const MAX_SEGMENTS: usize = 2000;
/// Largest accepted number of lines.
pub const MAX_LINES: usize = 200;
/// Largest accepted number of segments of all lines together: with
/// [`crate::physics::lumped::MAX_SEGMENT_STEPS`], this bounds one communication step to at
/// least 2 500 sub-steps.
pub const MAX_TOTAL_SEGMENTS: usize = 20_000;
/// Longest accepted line name [characters] (module docs).
pub const MAX_LINE_NAME: usize = 64;
/// The characters a line name may hold besides ASCII letters and digits (not first).
pub const LINE_NAME_PUNCTUATION: [char; 3] = ['_', '-', '.'];
/// The rule of a line name in words, for messages (module docs).
pub fn line_name_rule() -> String {
    format!(
        "1 to {MAX_LINE_NAME} ASCII letters, digits, `_`, `-` or `.`, starting with a letter \
         or digit"
    )
}

/// What is wrong with `name` as a line name (module docs), `None` when it follows the rule.
pub fn line_name_problem(name: &str) -> Option<&'static str> {
    let mut chars = name.chars();
    match chars.next() {
        None => return Some("it is empty"),
        Some(c) if !c.is_ascii_alphanumeric() => {
            return Some("it does not start with a letter or digit")
        }
        Some(_) => {}
    }
    if !chars.all(|c| c.is_ascii_alphanumeric() || LINE_NAME_PUNCTUATION.contains(&c)) {
        return Some("it holds a character other than an ASCII letter, digit, `_`, `-` or `.`");
    }
    if name.len() > MAX_LINE_NAME {
        return Some("it is too long");
    }
    None
}

/// The rule of [`line_name_problem`] as a JSON Schema (ECMA 262) regular expression, built
/// from the same constants.
pub fn line_name_pattern() -> String {
    let extra: String = LINE_NAME_PUNCTUATION
        .iter()
        .map(|c| match c {
            '-' => "\\-".to_string(),
            c => c.to_string(),
        })
        .collect();
    format!("^[A-Za-z0-9][A-Za-z0-9{extra}]{{0,{}}}$", MAX_LINE_NAME - 1)
}

/// Largest accepted strain of the straight anchor-fairlead chord relative to the
/// unstretched length: a line that would need more is "too short to reach its anchor".
pub const MAX_CHORD_STRAIN: f64 = 0.05;

/// A whole mooring system.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SystemConfig {
    /// Short name, e.g. `slack`.
    #[schemars(regex(pattern = r"\S"))]
    pub name: String,
    /// Free text: where the numbers come from.
    #[serde(default)]
    pub description: String,
    /// Water depth, density and gravity.
    pub environment: Environment,
    /// Seabed contact.
    pub seabed: Seabed,
    /// Line types by name.
    #[schemars(extend("minProperties" = 1))]
    pub line_types: BTreeMap<String, LineType>,
    /// The lines, each from its anchor to its fairlead; names unique.
    #[schemars(length(min = 1))]
    pub lines: Vec<Line>,
    /// Numerical settings of the lumped-mass model.
    #[serde(default)]
    pub simulation: Simulation,
    /// The vessel's reference point (optional; the origin when absent).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vessel: Option<Vessel>,
}

/// The vessel the fairleads are fixed to.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Vessel {
    /// Mean (zero-pose) position of the reference point, earth frame [m]: the origin of the
    /// body frame, the point the pose `x, y` moves and the yaw `psi` turns about, and the
    /// point moments `Mz` are taken about.
    #[schemars(transform = crate::io::schema::coordinates)]
    pub reference_point: [f64; 3],
}

/// Water and gravity.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Environment {
    /// Water depth [m] (seabed at `z = -water_depth`).
    #[schemars(extend("exclusiveMinimum" = 0), range(max = 1.2e4))]
    pub water_depth: f64,
    /// Water density [kg/m3].
    #[schemars(extend("exclusiveMinimum" = 0), range(max = 2.0e4))]
    pub water_density: f64,
    /// Gravitational acceleration [m/s2].
    #[schemars(extend("exclusiveMinimum" = 0), range(max = 100.0))]
    pub gravity: f64,
}

/// Seabed contact: a vertical spring-damper per unit contact area, no friction
/// (the same parametrisation as MoorDyn's `kBot`, `cBot`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Seabed {
    /// Contact stiffness per unit area [N/m3]: pressure per metre of penetration.
    #[schemars(range(min = 0, max = 1e12))]
    pub stiffness: f64,
    /// Contact damping per unit area [N s/m3]: pressure per m/s of penetration rate.
    #[schemars(range(min = 0, max = 1e12))]
    pub damping: f64,
}

/// Properties of one kind of line. Give exactly one of `axial_stiffness` (EA) and
/// `youngs_modulus` (E, with EA = E pi d^2 / 4).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
#[schemars(transform = crate::io::schema::one_stiffness)]
pub struct LineType {
    /// Hydrodynamic diameter [m]: sets the drag area, and the cross-section of
    /// `youngs_modulus`.
    #[schemars(extend("exclusiveMinimum" = 0), range(max = 100.0))]
    pub diameter: f64,
    /// Volume-equivalent diameter [m] for buoyancy and added mass; `diameter` when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("exclusiveMinimum" = 0), range(max = 100.0))]
    pub buoyancy_diameter: Option<f64>,
    /// Mass per unit length in air [kg/m].
    #[schemars(extend("exclusiveMinimum" = 0), range(max = 1e6))]
    pub mass_per_length: f64,
    /// Axial stiffness EA [N].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("exclusiveMinimum" = 0), range(max = 1e14))]
    pub axial_stiffness: Option<f64>,
    /// Young's modulus E [N/m2].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("exclusiveMinimum" = 0), range(max = 1e15))]
    pub youngs_modulus: Option<f64>,
    /// Normal drag coefficient [-] (on `diameter` x length).
    #[schemars(range(min = 0, max = 100.0))]
    pub cdn: f64,
    /// Tangential drag coefficient [-] (on `pi diameter` x length, as in MoorDyn).
    #[schemars(range(min = 0, max = 100.0))]
    pub cdt: f64,
    /// Normal added-mass coefficient [-] (on the displaced volume).
    #[schemars(range(min = 0, max = 100.0))]
    pub can: f64,
    /// Tangential added-mass coefficient [-] (on the displaced volume).
    #[schemars(range(min = 0, max = 100.0))]
    pub cat: f64,
    /// Internal axial damping [N s]: axial force per unit strain rate (MoorDyn's `BA`).
    #[schemars(range(min = 0, max = 1e14))]
    pub internal_damping: f64,
}

/// One line from its anchor to its fairlead: one uniform piece (`line_type`, `length`,
/// `segments`) or `sections`, exactly one of the two forms.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Line {
    /// Name used in outputs (e.g. `west`): CSV columns `T_<name>` and FMU variables; 1 to 64
    /// ASCII letters, digits, `_`, `-` or `.`, starting with a letter or digit.
    #[schemars(transform = crate::io::schema::line_name)]
    pub name: String,
    /// Key into [`SystemConfig::line_types`] (uniform line).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub line_type: Option<String>,
    /// Anchor position [m], earth frame, on the seabed.
    #[schemars(transform = crate::io::schema::coordinates)]
    pub anchor: [f64; 3],
    /// Fairlead position [m] in the vessel's body frame relative to the reference point
    /// (without a `vessel`: the earth position at the mean pose).
    #[schemars(transform = crate::io::schema::fairlead)]
    pub fairlead: [f64; 3],
    /// Unstretched length [m] (uniform line).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("exclusiveMinimum" = 0), range(max = 1e5))]
    pub length: Option<f64>,
    /// Number of segments of the lumped-mass discretisation (uniform line).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(range(min = 1, max = MAX_SEGMENTS))]
    pub segments: Option<usize>,
    /// The line's sections, anchor end first (instead of `line_type`, `length`, `segments`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(length(min = 1))]
    pub sections: Option<Vec<Section>>,
}

/// One section of a line: a uniform piece of one line type.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Section {
    /// Key into [`SystemConfig::line_types`].
    pub line_type: String,
    /// Unstretched length [m].
    #[schemars(extend("exclusiveMinimum" = 0), range(max = 1e5))]
    pub length: f64,
    /// Number of segments of the lumped-mass discretisation of this section.
    #[schemars(range(min = 1, max = MAX_SEGMENTS))]
    pub segments: usize,
}

impl Line {
    /// The line as sections, anchor end first (one section for a uniform line; valid after
    /// validation).
    pub fn sections(&self) -> Vec<Section> {
        match &self.sections {
            Some(s) => s.clone(),
            None => vec![Section {
                line_type: self.line_type.clone().unwrap_or_default(),
                length: self.length.unwrap_or(f64::NAN),
                segments: self.segments.unwrap_or(0),
            }],
        }
    }

    /// Total unstretched length [m].
    pub fn total_length(&self) -> f64 {
        match &self.sections {
            Some(s) => s.iter().map(|s| s.length).sum(),
            None => self.length.unwrap_or(f64::NAN),
        }
    }

    /// Total number of segments.
    pub fn total_segments(&self) -> usize {
        match &self.sections {
            Some(s) => s.iter().map(|s| s.segments).sum(),
            None => self.segments.unwrap_or(0),
        }
    }
}

/// Numerical settings of the lumped-mass model.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Simulation {
    /// Integration time step [s]; when absent, the stable step derived from the discretisation.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("exclusiveMinimum" = 0), range(max = 10.0))]
    pub dt: Option<f64>,
    /// Time integration of the lumped-mass lines: `"explicit"` (the default: symplectic Euler
    /// at `dt` or the derived stable step) or `{"implicit": {...}}` (generalised-alpha with
    /// Newton iterations, `dt` then being the implicit step, required). See
    /// docs/file-formats.md and docs/performance.md ("The implicit integrator").
    #[serde(default, skip_serializing_if = "Integrator::is_explicit")]
    pub integrator: Integrator,
}

/// The time integrator of the lumped-mass model ([`Simulation::integrator`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Integrator {
    /// Symplectic Euler, one force evaluation per step, below the stability limit
    /// (crate::physics::lumped, "Time integration").
    #[default]
    Explicit,
    /// Generalised-alpha (Chung-Hulbert) with modified Newton iterations on each line's
    /// block-tridiagonal iteration matrix (crate::physics::implicit_step).
    Implicit(ImplicitSettings),
}

impl Integrator {
    /// Whether this is the explicit scheme (the default).
    pub fn is_explicit(&self) -> bool {
        matches!(self, Integrator::Explicit)
    }
}

/// The settings of the implicit integrator.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ImplicitSettings {
    /// Spectral radius at infinite frequency `rho_inf` [-] in [0, 1]: 1 is the undamped
    /// trapezoidal rule (energy-conserving for a linear system), smaller values damp the
    /// modes the step does not resolve (0: asymptotic annihilation). Default 0.5.
    #[serde(default = "ImplicitSettings::default_rho_inf")]
    #[schemars(range(min = 0.0, max = 1.0))]
    pub rho_inf: f64,
    /// Newton tolerance [-]: the iterations stop when the largest nodal force residual is
    /// below this fraction of the line's largest segment tension. Default 1e-6.
    #[serde(default = "ImplicitSettings::default_tolerance")]
    #[schemars(extend("exclusiveMinimum" = 0), range(max = 0.1))]
    pub tolerance: f64,
    /// Most Newton iterations of one step before it is cut in half (at most four times:
    /// a step that does not converge at `dt/16` ends the run). Default 20.
    #[serde(default = "ImplicitSettings::default_max_iterations")]
    #[schemars(range(min = 1, max = 1000))]
    pub max_iterations: u32,
}

impl ImplicitSettings {
    fn default_rho_inf() -> f64 {
        0.5
    }
    fn default_tolerance() -> f64 {
        1e-6
    }
    fn default_max_iterations() -> u32 {
        20
    }
}

impl Default for ImplicitSettings {
    fn default() -> Self {
        ImplicitSettings {
            rho_inf: Self::default_rho_inf(),
            tolerance: Self::default_tolerance(),
            max_iterations: Self::default_max_iterations(),
        }
    }
}

/// A configuration that cannot be used, with the file and the field at fault.
#[derive(Clone, Debug, PartialEq)]
pub struct ConfigError {
    /// The file it came from, when there is one.
    pub file: Option<PathBuf>,
    /// The JSON path of the field at fault (empty when the whole document is at fault).
    pub field: String,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let origin = match &self.file {
            Some(p) => p.display().to_string(),
            None => "system config".to_string(),
        };
        if self.field.is_empty() {
            write!(f, "{origin}: {}", self.message)
        } else {
            write!(f, "{origin}: field `{}`: {}", self.field, self.message)
        }
    }
}

impl std::error::Error for ConfigError {}

impl LineType {
    /// Axial stiffness EA [N].
    pub fn ea(&self) -> f64 {
        match (self.axial_stiffness, self.youngs_modulus) {
            (Some(ea), _) => ea,
            (None, Some(e)) => e * self.area(),
            (None, None) => f64::NAN, // refused by validation
        }
    }

    /// Cross-section area pi d^2 / 4 [m2].
    pub fn area(&self) -> f64 {
        std::f64::consts::PI * self.diameter * self.diameter / 4.0
    }

    /// Displaced volume per unit length [m2]: pi d_b^2 / 4 with the buoyancy diameter.
    pub fn displaced_area(&self) -> f64 {
        let d = self.buoyancy_diameter.unwrap_or(self.diameter);
        std::f64::consts::PI * d * d / 4.0
    }

    /// Weight in water per unit length [N/m] (positive: the line sinks).
    pub fn weight_in_water(&self, env: &Environment) -> f64 {
        (self.mass_per_length - env.water_density * self.displaced_area()) * env.gravity
    }
}

impl SystemConfig {
    /// Read and validate a configuration file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<SystemConfig, ConfigError> {
        let path = path.as_ref();
        let text = crate::io::textfile::read(path).map_err(|e| ConfigError {
            file: Some(path.to_path_buf()),
            field: String::new(),
            message: format!("cannot read the file: {e}"),
        })?;
        Self::from_json_str(&text, Some(path))
    }

    /// Parse and validate a configuration from JSON text; `file` names its origin in errors.
    pub fn from_json_str(text: &str, file: Option<&Path>) -> Result<SystemConfig, ConfigError> {
        let de = &mut serde_json::Deserializer::from_str(text);
        let cfg: SystemConfig = serde_path_to_error::deserialize(&mut *de).map_err(|e| {
            let field = e.path().to_string();
            ConfigError {
                file: file.map(Path::to_path_buf),
                field: if field == "." { String::new() } else { field },
                message: e.into_inner().to_string(),
            }
        })?;
        // Nothing but whitespace may follow the configuration (a second document, or the
        // rest of a file that was overwritten in place, is refused rather than ignored).
        de.end().map_err(|e| ConfigError {
            file: file.map(Path::to_path_buf),
            field: String::new(),
            message: e.to_string(),
        })?;
        cfg.validate().map_err(|mut e| {
            e.file = file.map(Path::to_path_buf);
            e
        })?;
        Ok(cfg)
    }

    /// Parse and validate a configuration from an already parsed JSON value.
    pub fn from_json_value(
        value: serde_json::Value,
        file: Option<&Path>,
    ) -> Result<SystemConfig, ConfigError> {
        let cfg: SystemConfig =
            serde_path_to_error::deserialize(value).map_err(|e| ConfigError {
                file: file.map(Path::to_path_buf),
                field: e.path().to_string(),
                message: e.into_inner().to_string(),
            })?;
        cfg.validate().map_err(|mut e| {
            e.file = file.map(Path::to_path_buf);
            e
        })?;
        Ok(cfg)
    }

    /// The line type of line `i`, of its first (anchor-end) section for a line of sections
    /// (valid after validation).
    pub fn line_type(&self, i: usize) -> &LineType {
        let l = &self.lines[i];
        match (&l.sections, &l.line_type) {
            (Some(s), _) => &self.line_types[&s[0].line_type],
            (None, Some(t)) => &self.line_types[t],
            (None, None) => panic!("lines[{i}] has neither line_type nor sections"),
        }
    }

    /// Mean (zero-pose) position of the vessel's reference point, earth frame [m].
    pub fn reference_point(&self) -> [f64; 3] {
        self.vessel.as_ref().map_or([0.0; 3], |v| v.reference_point)
    }

    /// Earth-frame position of line `i`'s fairlead at the mean pose [m]:
    /// `reference_point + fairlead` (body axes are earth axes at the mean pose).
    pub fn fairlead_earth(&self, i: usize) -> [f64; 3] {
        let (o, f) = (self.reference_point(), self.lines[i].fairlead);
        [o[0] + f[0], o[1] + f[1], o[2] + f[2]]
    }

    /// The first line point off the vertical plane `y = y_ref` through the reference point:
    /// `(line, "anchor" or "fairlead", y [m])` of an anchor or a fairlead (at the mean pose).
    /// A system with one is a spread: a surge of it has sway forces or a yaw moment, so the
    /// surge-only models (the paper's) do not represent it.
    pub fn off_plane_point(&self) -> Option<(usize, &'static str, f64)> {
        let y_ref = self.reference_point()[1];
        (0..self.lines.len()).find_map(|i| {
            [
                ("anchor", self.lines[i].anchor[1]),
                ("fairlead", self.fairlead_earth(i)[1]),
            ]
            .into_iter()
            .find(|(_, y)| *y != y_ref)
            .map(|(what, y)| (i, what, y))
        })
    }

    /// True for a spread ([`SystemConfig::off_plane_point`]).
    pub fn is_spread(&self) -> bool {
        self.off_plane_point().is_some()
    }

    /// A copy with every line discretised into `segments` segments; a line of sections
    /// shares them among its sections in proportion to their lengths (largest remainders,
    /// at least one each, so a line of `k` sections gets at least `k`).
    pub fn with_segments(&self, segments: usize) -> SystemConfig {
        let mut c = self.clone();
        for l in &mut c.lines {
            match &mut l.sections {
                None => l.segments = Some(segments),
                Some(sections) => {
                    let total: f64 = sections.iter().map(|s| s.length).sum();
                    let exact: Vec<f64> = sections
                        .iter()
                        .map(|s| segments as f64 * s.length / total)
                        .collect();
                    let mut n: Vec<usize> = exact.iter().map(|e| e.floor() as usize).collect();
                    let mut order: Vec<usize> = (0..n.len()).collect();
                    order.sort_by(|&a, &b| {
                        (exact[b] - exact[b].floor()).total_cmp(&(exact[a] - exact[a].floor()))
                    });
                    let mut left = segments.saturating_sub(n.iter().sum());
                    for &k in order.iter().cycle().take(n.len() * 2) {
                        if left == 0 {
                            break;
                        }
                        n[k] += 1;
                        left -= 1;
                    }
                    for (s, k) in sections.iter_mut().zip(n) {
                        s.segments = k.max(1);
                    }
                }
            }
        }
        c
    }
}

#[cfg(test)]
#[path = "config_tests.rs"]
mod tests;
