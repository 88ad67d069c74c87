//! The factory of the shipped models, built from the FMU's resources: the equivalent model
//! from `coefficients.json` (version 1: the polynomial; version 2: the memory model; version 3:
//! the spread's composed model, read through the one reader of every version,
//! [`AnyModelFile`]), the lumped-mass and the quasi-static model from `system.json`.
//!
//! Version 3 ([`crate::identification::spread::composed::SpreadEquivalent`]) stands for its own
//! spread in three degrees of freedom: its identified system must equal `system.json`, the
//! surge-only refusal below does not apply, its coefficients (every line model's, in-line then
//! transverse) are the tunable parameters under [`spread_coefficient_names`], and its
//! `range_ratio` is per line ([`super::range`]).
//!
//! The equivalent model's coefficients are the FMU's tunable parameters. Their variable names
//! are the file's names (`a1`, ...) for version 1; for version 2, whose names carry the
//! monomial (`c3 (z1 x)`), the name's first word (`c3`), see [`fmu_variable_name`].
//!
//! The equivalent models of versions 1 and 2 are surge-only: built only for a *surge-only system*
//! ([`surge_only_refusal`]), every anchor and every fairlead (at the mean pose) in the vertical
//! plane `y = y_ref` through the vessel's reference point, as the paper's systems are. Such a
//! system under a pure surge motion has `Fy = Mz = 0` exactly (every line force lies in that
//! plane and every lever arm along x), which is what the identified model represents; for any
//! other system (spread8, turret3) the equivalent mode is refused with the reason.
//!
//! The identified bounds behind `range_ratio` ([`ModelFactory::identified_bounds`]): for
//! `u = x, v, a`, `bound_u = max(|min_u|, |max_u|)` over the file's identified range
//! (version 2: `identified_range`; version 1 from a generated signal: the recorded signal
//! sampled at `output_dt` over the fit window `[fit_start, fit_end)`, i.e. the samples the fit
//! used; version 1 fitted to a data file: none, `range_ratio` is 0 and never warns).

use super::range::{surge_excursion, surge_gradient, surge_ratio, SpreadRange};
use super::resources::{fingerprint, ModelFactory, ResourceFiles};
use super::validity::Validity;
use super::variables::ModelKind;
use crate::identification::basis::Term;
use crate::identification::coefficients::{CoefficientFile, SignalRecord};
use crate::identification::equivalent::EquivalentModel;
use crate::identification::memory::file::ModelFile;
use crate::identification::memory::model::MemoryModel;
use crate::identification::spread::file::{AnyModelFile, SpreadFile};
use crate::io::config::SystemConfig;
use crate::model::jacobian::Linearized;
use crate::physics::kinematics::VesselMotion;
use crate::physics::lumped::LumpedMass;
use crate::physics::statics::StaticSystem;

/// The equivalent model's structure (its coefficients are the tunable parameters).
enum Equivalent {
    /// Version 1: the terms of the polynomial.
    Polynomial(Vec<Term>),
    /// Version 2: the memory model as read (static part, filters, terms).
    Memory(Box<MemoryModel>),
    /// Version 3: the spread's composed model as read, and its range watch.
    Spread(Box<SpreadRange>),
}

/// The models of one FMU.
pub struct MooringFactory {
    system: SystemConfig,
    /// The coefficient file; `None` for an FMU packaged without one (no equivalent model).
    file: Option<AnyModelFile>,
    equivalent: Option<Equivalent>,
    names: Vec<String>,
    starts: Vec<f64>,
    bounds: Option<[f64; 3]>,
    fingerprint: u64,
    /// The lines' names (the `T_<name>` outputs).
    lines: Vec<String>,
    /// Why the equivalent model is refused for this system ([`surge_only_refusal`]).
    refusal: Option<String>,
    /// A lumped-mass model at rest, built once per instance on first use (its construction
    /// solves the static equilibrium; later builds clone it).
    lumped: std::sync::OnceLock<Result<LumpedMass, String>>,
    /// The system's validity domain.
    validity: Validity,
}

/// The FMU variable name of a coefficient named `label` in its file: the first word
/// (`c3 (z1 x)` is `c3`; `a13` stays `a13`).
pub fn fmu_variable_name(label: &str) -> String {
    label.split_whitespace().next().unwrap_or("").to_string()
}

/// The FMU variable names of a spread file's coefficients, in the order of
/// [`crate::identification::spread::composed::SpreadEquivalent::coefficients`]: line model
/// `k` (1-based) `m<k>_inline_<name>`, `m<k>_transverse_<name>`, then (when the file has a
/// vertical remainder) `m<k>_vertical_<name>`, `<name>` the first word of the file's name
/// (`m1_inline_c3`, `m1_transverse_c2`, `m1_vertical_c1`).
pub fn spread_coefficient_names(f: &SpreadFile) -> Vec<String> {
    let mut out = Vec::new();
    for (k, m) in f.models.iter().enumerate() {
        for (part, file) in m.remainders() {
            for n in &file.names {
                out.push(format!(
                    "m{}_{}_{}",
                    k + 1,
                    part.name(),
                    fmu_variable_name(n)
                ));
            }
        }
    }
    out
}

/// Why the surge-only equivalent model cannot stand for `system` (module docs), `None` for a
/// surge-only system: the first anchor or fairlead off the vertical plane `y = y_ref` through
/// the reference point.
pub fn surge_only_refusal(system: &SystemConfig) -> Option<String> {
    let (i, what, y) = system.off_plane_point()?;
    Some(format!(
        "the equivalent model is surge-only and the system `{}` is not: line `{}`'s {what} is \
         at y = {y} m, off the vertical plane y = {} m of the reference point (a surge of this \
         system has sway forces or a yaw moment the identified model does not represent); use \
         model = lumped_mass (2) or quasi_static (3)",
        system.name,
        system.lines[i].name,
        system.reference_point()[1]
    ))
}

/// `max(|min|, |max|)` per variable.
fn bounds_of(min: &[f64], max: &[f64]) -> [f64; 3] {
    let mut b = [0.0; 3];
    for (i, b) in b.iter_mut().enumerate() {
        *b = min[i].abs().max(max[i].abs());
    }
    b
}

/// Largest number of samples [`v1_bounds`] evaluates (the default window is 16000); a file
/// asking for more gets no bounds (`range_ratio` 0) rather than a slow instantiation.
const MAX_BOUND_SAMPLES: u64 = 200_000;

/// [`v1_bounds`], computed once per process for each coefficient file (by its bytes): the
/// signal's evaluation over the window costs tens of milliseconds, and a host instantiates
/// the same FMU many times.
fn v1_bounds_cached(c: &CoefficientFile, bytes: &[u8]) -> Option<[f64; 3]> {
    use std::collections::HashMap;
    use std::hash::{Hash, Hasher};
    use std::sync::{Mutex, OnceLock};
    type Bounds = Option<[f64; 3]>;
    static CACHE: OnceLock<Mutex<HashMap<(u64, usize), Bounds>>> = OnceLock::new();
    let mut h = std::collections::hash_map::DefaultHasher::new();
    bytes.hash(&mut h);
    let key = (h.finish(), bytes.len());
    let cache = CACHE.get_or_init(|| Mutex::new(HashMap::new()));
    if let Some(b) = cache.lock().ok().and_then(|m| m.get(&key).copied()) {
        return b;
    }
    let b = v1_bounds(c);
    if let Ok(mut m) = cache.lock() {
        m.insert(key, b);
    }
    b
}

/// The identified bounds of a version-1 file (module docs).
fn v1_bounds(c: &CoefficientFile) -> Option<[f64; 3]> {
    let SignalRecord::Generated {
        signal,
        output_dt,
        fit_start,
        fit_end,
        ..
    } = &c.signal
    else {
        return None;
    };
    if !(output_dt.is_finite() && *output_dt > 0.0) {
        return None;
    }
    let first = (fit_start / output_dt).ceil().max(0.0) as u64;
    let last = (fit_end / output_dt).ceil() as u64;
    if last <= first || last - first > MAX_BOUND_SAMPLES {
        return None;
    }
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for k in first..last {
        let t = k as f64 * output_dt;
        if t < *fit_start || t >= *fit_end {
            continue;
        }
        let s = signal.eval(t);
        for (i, u) in [s.x, s.v, s.a].into_iter().enumerate() {
            lo[i] = lo[i].min(u);
            hi[i] = hi[i].max(u);
        }
    }
    lo[0].is_finite().then(|| bounds_of(&lo, &hi))
}

impl MooringFactory {
    /// Parse and cross-check the two resource files.
    pub fn from_json(system_json: &[u8], coefficients_json: &[u8]) -> Result<Self, String> {
        let system_text = std::str::from_utf8(system_json)
            .map_err(|e| format!("resources/system.json is not UTF-8: {e}"))?;
        let system = SystemConfig::from_json_str(
            system_text,
            Some(std::path::Path::new("resources/system.json")),
        )
        .map_err(|e| e.to_string())?;
        let lines = system.lines.iter().map(|l| l.name.clone()).collect();
        let refusal = surge_only_refusal(&system);
        if coefficients_json.is_empty() {
            // Packaged without an equivalent model.
            let refusal = match refusal {
                Some(_) => format!(
                    "this FMU was packaged without an equivalent model (no \
                     resources/coefficients.json; fmu-build identifies the spread `{}` line by \
                     line unless given --no-equivalent); use model = lumped_mass (2) or \
                     quasi_static (3)",
                    system.name
                ),
                None => "this FMU was packaged without an equivalent model (no \
                     resources/coefficients.json); use model = lumped_mass (2) or quasi_static (3)"
                    .into(),
            };
            return Ok(MooringFactory {
                lines,
                refusal: Some(refusal),
                file: None,
                equivalent: None,
                names: Vec::new(),
                starts: Vec::new(),
                bounds: None,
                fingerprint: fingerprint(system_json, coefficients_json),
                lumped: std::sync::OnceLock::new(),
                validity: Validity::of(&system),
                system,
            });
        }
        let coeff_text = std::str::from_utf8(coefficients_json)
            .map_err(|e| format!("resources/coefficients.json is not UTF-8: {e}"))?;
        let file = AnyModelFile::from_json_str(
            coeff_text,
            Some(std::path::Path::new("resources/coefficients.json")),
        )
        .map_err(|e| e.to_string())?;
        let (equivalent, names, starts, bounds) = match &file {
            AnyModelFile::Surge(ModelFile::Equivalent(c)) => (
                Equivalent::Polynomial(c.terms.clone()),
                c.names.clone(),
                c.coefficients.clone(),
                v1_bounds_cached(c, coefficients_json),
            ),
            AnyModelFile::Surge(ModelFile::Memory(f)) => {
                let r = &f.identified_range;
                (
                    Equivalent::Memory(Box::new(f.model()?)),
                    f.names.iter().map(|n| fmu_variable_name(n)).collect(),
                    f.coefficients.clone(),
                    Some(bounds_of(&r.minimum[..3], &r.maximum[..3])),
                )
            }
            AnyModelFile::Spread(f) => {
                let model = f.model()?;
                (
                    Equivalent::Spread(Box::new(SpreadRange {
                        starts: model.coefficients(),
                        model,
                        bounds: f.line_bounds(),
                        names: lines.clone(),
                    })),
                    spread_coefficient_names(f),
                    Vec::new(),
                    None,
                )
            }
        };
        let starts = match &equivalent {
            Equivalent::Spread(r) => r.starts.clone(),
            _ => starts,
        };
        let identified = file.system();
        // A composed model stands for its own spread in three degrees of freedom: the
        // surge-only refusal does not apply to it.
        let refusal = match &equivalent {
            Equivalent::Spread(_) => None,
            _ => refusal,
        };
        // A file fitted to a record of unknown origin carries no system; one that does must
        // describe the packaged system.
        if let Some(identified) = identified.filter(|s| **s != system) {
            return Err(format!(
                "resources/coefficients.json was identified for the system `{}`, which differs \
                 from resources/system.json (`{}`)",
                identified.name, system.name
            ));
        }
        if names.len() > super::variables::MAX_COEFFICIENTS {
            return Err(format!(
                "resources/coefficients.json has {} coefficients, more than the {} an FMU \
                 has value references for",
                names.len(),
                super::variables::MAX_COEFFICIENTS
            ));
        }
        for (i, n) in names.iter().enumerate() {
            if n.is_empty() || names[..i].contains(n) {
                return Err(format!(
                    "resources/coefficients.json: coefficient {} has an empty or repeated \
                     variable name `{n}`",
                    i + 1
                ));
            }
        }
        Ok(MooringFactory {
            lines,
            refusal,
            validity: Validity::of(&system),
            system,
            file: Some(file),
            equivalent: Some(equivalent),
            names,
            starts,
            bounds,
            fingerprint: fingerprint(system_json, coefficients_json),
            lumped: std::sync::OnceLock::new(),
        })
    }

    /// The coefficient file as read (`None`: packaged without one).
    pub fn file(&self) -> Option<&AnyModelFile> {
        self.file.as_ref()
    }

    /// The spread's range watch, when the equivalent model is a composed one.
    fn spread(&self) -> Option<&SpreadRange> {
        match &self.equivalent {
            Some(Equivalent::Spread(r)) => Some(r),
            _ => None,
        }
    }
}

impl ModelFactory for MooringFactory {
    fn coefficient_names(&self) -> &[String] {
        &self.names
    }

    fn coefficient_starts(&self) -> &[f64] {
        &self.starts
    }

    fn identified_bounds(&self) -> Option<[f64; 3]> {
        self.bounds
    }

    fn fingerprint(&self) -> u64 {
        self.fingerprint
    }

    fn line_names(&self) -> &[String] {
        &self.lines
    }

    fn equivalent_surge_only(&self) -> bool {
        self.spread().is_none()
    }

    fn range_ratio(&self, now: &VesselMotion) -> Result<f64, String> {
        match self.spread() {
            Some(r) => r.ratio(now),
            None => Ok(surge_ratio(self.bounds, now)),
        }
    }

    fn range_gradient(&self, now: &VesselMotion) -> Result<[f64; 9], String> {
        match self.spread() {
            Some(r) => r.gradient(now),
            None => Ok(surge_gradient(self.bounds, now)),
        }
    }

    fn range_excursion(&self, now: &VesselMotion) -> String {
        match self.spread() {
            Some(r) => r.excursion(now),
            None => surge_excursion(self.bounds, now),
        }
    }

    /// `equivalent` when the FMU has a usable equivalent model, else `lumped_mass`.
    fn default_kind(&self) -> ModelKind {
        if self.refusal.is_none() {
            ModelKind::Equivalent
        } else {
            ModelKind::LumpedMass
        }
    }

    fn validity(&self) -> Option<&Validity> {
        Some(&self.validity)
    }

    fn build(&self, kind: ModelKind, coefficients: &[f64]) -> Result<Box<dyn Linearized>, String> {
        match kind {
            ModelKind::Equivalent if self.refusal.is_some() => {
                Err(self.refusal.clone().unwrap_or_default())
            }
            ModelKind::Equivalent => match self.equivalent.as_ref().ok_or("no equivalent model")? {
                Equivalent::Polynomial(terms) => {
                    let m = EquivalentModel::new(terms.clone(), coefficients.to_vec())
                        .map_err(|e| e.to_string())?;
                    Ok(Box::new(m))
                }
                Equivalent::Memory(proto) => {
                    Ok(Box::new(proto.with_coefficients(coefficients.to_vec())?))
                }
                Equivalent::Spread(r) => Ok(Box::new(
                    r.model
                        .with_coefficients(coefficients)?
                        .watching(r.bounds.clone())?,
                )),
            },
            ModelKind::LumpedMass => {
                let proto = self
                    .lumped
                    .get_or_init(|| LumpedMass::new(&self.system).map_err(|e| e.to_string()));
                match proto {
                    Ok(m) => Ok(Box::new(m.clone())),
                    Err(e) => Err(e.clone()),
                }
            }
            ModelKind::QuasiStatic => Ok(Box::new(StaticSystem::new(&self.system))),
        }
    }
}

/// The factory for the resources of an FMU.
pub fn factory(files: &ResourceFiles) -> Result<Box<dyn ModelFactory>, String> {
    Ok(Box::new(MooringFactory::from_json(
        &files.system,
        &files.coefficients,
    )?))
}
