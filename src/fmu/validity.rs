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
use crate::physics::kinematics::VesselMotion;
use crate::physics::lumped::MAX_STRAIN;
use crate::physics::statics::StaticSystem;

pub use crate::identification::spread::composed::range::RANGE_LIMIT_RATIO;

/// The multiple of a line's elastic tension at the strain limit above which a load is refused.
pub const LOAD_LIMIT_FACTOR: f64 = 2.0;

/// The validity domain of a system's loads (module docs).
#[derive(Clone, Debug)]
pub struct Validity {
    /// The lines' geometry and reach ([`StaticSystem::beyond_reach`]).
    statics: StaticSystem,
    /// Each line's largest tension accepted [N].
    tension: Vec<f64>,
    /// The largest `|Fx|`, `|Fy|`, `|Fz|` accepted [N].
    force: f64,
    /// The largest `|Mz|` accepted [N m].
    moment: f64,
}

impl Validity {
    /// The domain of a validated system.
    pub fn of(system: &SystemConfig) -> Validity {
        let tension: Vec<f64> = system
            .lines
            .iter()
            .map(|l| {
                let ea = l
                    .sections()
                    .iter()
                    .map(|s| system.line_types[&s.line_type].ea())
                    .fold(0.0, f64::max);
                LOAD_LIMIT_FACTOR * ea * MAX_STRAIN
            })
            .collect();
        let moment = system
            .lines
            .iter()
            .zip(&tension)
            .map(|(l, t)| t * l.fairlead[0].hypot(l.fairlead[1]))
            .sum();
        Validity {
            statics: StaticSystem::new(system),
            force: tension.iter().sum(),
            tension,
            moment,
        }
    }

    /// Refuse a motion whose pose puts a fairlead beyond its line's reach; `what` names the
    /// motion in the reason (built only on a refusal) (e.g. "the end of the step").
    pub fn check_reach(&self, now: &VesselMotion, what: &dyn Fn() -> String) -> Result<(), String> {
        match self.statics.beyond_reach(now.pose) {
            None => Ok(()),
            Some((i, d)) => Err(format!(
                "at {} ({}) the fairlead of line `{}` is {} m from its anchor, beyond the \
                 {} m the line reaches at the strain limit {MAX_STRAIN}: outside every model's \
                 validity",
                what(),
                now.pose,
                self.statics.line_names()[i],
                Num(d),
                Num(self.statics.reach(i))
            )),
        }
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
        for (i, (t, limit)) in loads.tensions.iter().zip(&self.tension).enumerate() {
            if t.is_nan() || t.abs() > *limit {
                let name = &self.statics.line_names()[i];
                return beyond(format!("the tension of line `{name}` [N]"), *t, *limit);
            }
        }
        Ok(())
    }
}
