//! The FMU's validity domain: where a load may be returned with `fmi2OK` (docs/fmu.md,
//! "Validity").
//!
//! Every model refuses what lies outside its own domain (the lumped-mass and quasi-static
//! models a line strained beyond [`MAX_STRAIN`], the catenary a shape it cannot solve); on
//! top of that, for every model:
//!
//! * **Reach.** A pose at which a fairlead is farther from its anchor than the line reaches at
//!   the strain limit, `|p_fair - p_anchor| > L (1 + MAX_STRAIN)` [m], is outside every model.
//!   `fmi2DoStep` checks the pose at the end of the step (the inputs extrapolated through it),
//!   so a step too long for the motion it extrapolates is refused before any work.
//! * **Equivalent range.** The equivalent model is extrapolated beyond the range it was
//!   identified on: between [`RANGE_WARNING_RATIO`] and [`RANGE_LIMIT_RATIO`] times that range
//!   it warns (once per excursion); beyond [`RANGE_LIMIT_RATIO`] its loads are refused.
//! * **Load capacity.** A load no line could apply within its strain limit is refused: a
//!   line's tension above `LOAD_LIMIT_FACTOR * EA_max * MAX_STRAIN` [N] (`EA_max` the largest
//!   of its sections), `|Fx|`, `|Fy|`, `|Fz|` above the sum of those [N], `|Mz|` above the sum
//!   of each line's limit times its fairlead's horizontal distance from the reference point
//!   [N m]. The factor leaves room for the lumped-mass model's damping and inertia above the
//!   elastic tension.
//!
//! [`RANGE_WARNING_RATIO`]: super::variables::RANGE_WARNING_RATIO

use crate::io::config::SystemConfig;
use crate::io::number::Num;
use crate::model::Loads;
use crate::physics::kinematics::{BodyPoint, VesselMotion};
use crate::physics::lumped::MAX_STRAIN;
use crate::physics::vector::Vec3;

/// Beyond this multiple of its identified range the equivalent model's loads are refused.
pub const RANGE_LIMIT_RATIO: f64 = 2.0;

/// The multiple of a line's elastic tension at the strain limit above which a load is refused.
pub const LOAD_LIMIT_FACTOR: f64 = 2.0;

/// One line's reach and load limit.
#[derive(Clone, Debug)]
struct LineLimit {
    name: String,
    anchor: Vec3,
    fairlead: BodyPoint,
    /// `L (1 + MAX_STRAIN)` [m].
    reach: f64,
    /// The largest tension accepted [N].
    tension: f64,
}

/// The validity domain of a system's loads (module docs).
#[derive(Clone, Debug)]
pub struct Validity {
    lines: Vec<LineLimit>,
    origin: Vec3,
    /// The largest `|Fx|`, `|Fy|`, `|Fz|` accepted [N].
    force: f64,
    /// The largest `|Mz|` accepted [N m].
    moment: f64,
}

impl Validity {
    /// The domain of a validated system.
    pub fn of(system: &SystemConfig) -> Validity {
        let lines: Vec<LineLimit> = system
            .lines
            .iter()
            .map(|l| {
                let sections = l.sections();
                let length: f64 = sections.iter().map(|s| s.length).sum();
                let ea = sections
                    .iter()
                    .map(|s| system.line_types[&s.line_type].ea())
                    .fold(0.0, f64::max);
                LineLimit {
                    name: l.name.clone(),
                    anchor: Vec3::from(l.anchor),
                    fairlead: BodyPoint(Vec3::from(l.fairlead)),
                    reach: length * (1.0 + MAX_STRAIN),
                    tension: LOAD_LIMIT_FACTOR * ea * MAX_STRAIN,
                }
            })
            .collect();
        let force = lines.iter().map(|l| l.tension).sum();
        let moment = lines
            .iter()
            .map(|l| l.tension * l.fairlead.0.x.hypot(l.fairlead.0.y))
            .sum();
        Validity {
            lines,
            origin: Vec3::from(system.reference_point()),
            force,
            moment,
        }
    }

    /// Refuse a motion whose pose puts a fairlead beyond its line's reach; `what` names the
    /// motion in the reason (e.g. "the end of the step").
    pub fn check_reach(&self, now: &VesselMotion, what: &str) -> Result<(), String> {
        let map = now.rigid_map(self.origin);
        for l in &self.lines {
            let d = (map.position(l.fairlead) - l.anchor).norm();
            if d.is_nan() || d > l.reach {
                let q = now.pose;
                return Err(format!(
                    "at {what} (x = {} m, y = {} m, psi = {} rad) the fairlead of line `{}` is \
                     {} m from its anchor, beyond the {} m the line reaches at the strain \
                     limit {MAX_STRAIN}: outside every model's validity",
                    Num(q.x),
                    Num(q.y),
                    Num(q.psi),
                    l.name,
                    Num(d),
                    Num(l.reach)
                ));
            }
        }
        Ok(())
    }

    /// Refuse loads beyond the lines' capacity (module docs); `model` names the model.
    pub fn check_loads(&self, loads: &Loads, model: &str) -> Result<(), String> {
        let beyond = |what: String, value: f64, limit: f64| {
            Err(format!(
                "the {model} model gave {what} = {}, beyond the {} no mooring of these lines \
                 can apply within the strain limit {MAX_STRAIN} (the coefficients or the \
                 inputs are outside the model's validity)",
                Num(value),
                Num(limit)
            ))
        };
        for (name, f) in [("Fx", loads.fx), ("Fy", loads.fy), ("Fz", loads.fz)] {
            if f.is_nan() || f.abs() > self.force {
                return beyond(format!("{name} [N]"), f, self.force);
            }
        }
        if loads.mz.is_nan() || loads.mz.abs() > self.moment {
            return beyond("Mz [N m]".into(), loads.mz, self.moment);
        }
        for (l, t) in self.lines.iter().zip(&loads.tensions) {
            if t.is_nan() || t.abs() > l.tension {
                return beyond(
                    format!("the tension of line `{}` [N]", l.name),
                    *t,
                    l.tension,
                );
            }
        }
        Ok(())
    }
}
