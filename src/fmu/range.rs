//! The `range_ratio` output of the equivalent mode, its gradient (for
//! `fmi2GetDirectionalDerivative`) and the range warning's text.
//!
//! * Surge-only models (coefficient files version 1, 2): `range_ratio = max_u |u| / b_u` over
//!   `u = x, v, a_used` (`b_u` from [`super::resources::ModelFactory::identified_bounds`]; a
//!   zero bound is skipped; 0 when the bounds are unknown); its gradient is that of the
//!   largest term, `sign(u) / b_u` in the column of `u` (the first of equal largest terms; 0
//!   where the ratio is 0). It is not differentiable where two terms tie or `u = 0`.
//! * The spread's composed model (version 3): the largest ratio over the lines and their own
//!   kinematics `x, u, a_u, w, a_w` against each line model's identified range
//!   ([`crate::identification::spread::composed::range`]); the warning names the line.
//!
//! The ratio is finite: an overflow reads `f64::MAX`.

use crate::identification::spread::composed::range::{LineBounds, LINE_VARIABLES};
use crate::identification::spread::composed::SpreadEquivalent;
use crate::model::jacobian::Input;
use crate::physics::kinematics::VesselMotion;

/// The surge kinematics `x, v, a` of `now` and their columns.
fn surge(now: &VesselMotion) -> [(f64, Input); 3] {
    [
        (now.pose.x, Input::X),
        (now.rate.vx, Input::Vx),
        (now.accel.ax, Input::Ax),
    ]
}

/// The largest term `(ratio, k)` of the surge ratio (module docs).
fn surge_best(bounds: Option<[f64; 3]>, now: &VesselMotion) -> Option<(f64, usize)> {
    let b = bounds?;
    let mut best: Option<(f64, usize)> = None;
    for (k, (u, _)) in surge(now).into_iter().enumerate() {
        if b[k] > 0.0 {
            let r = u.abs() / b[k];
            if best.is_none_or(|(m, _)| r > m) {
                best = Some((r, k));
            }
        }
    }
    best
}

/// `range_ratio` of a surge-only model (module docs).
pub fn surge_ratio(bounds: Option<[f64; 3]>, now: &VesselMotion) -> f64 {
    surge_best(bounds, now).map_or(0.0, |(r, _)| r.min(f64::MAX))
}

/// The gradient of [`surge_ratio`] with respect to the nine motion columns.
pub fn surge_gradient(bounds: Option<[f64; 3]>, now: &VesselMotion) -> [f64; 9] {
    let mut g = [0.0; 9];
    if let (Some((r, k)), Some(b)) = (surge_best(bounds, now), bounds) {
        if r > 0.0 {
            let (u, q) = surge(now)[k];
            g[q.index()] = u.signum() / b[k];
        }
    }
    g
}

/// The warning's description of an excursion of a surge-only model.
pub fn surge_excursion(bounds: Option<[f64; 3]>, now: &VesselMotion) -> String {
    let b = bounds.unwrap_or_default();
    format!(
        "the inputs x = {} m, v = {} m/s, a = {} m/s2 are outside the range the equivalent \
         model was identified on (|x| <= {}, |v| <= {}, |a| <= {})",
        now.pose.x, now.rate.vx, now.accel.ax, b[0], b[1], b[2]
    )
}

/// The spread's range watch: its composed model's geometry and each line model's bounds.
#[derive(Clone, Debug)]
pub struct SpreadRange {
    /// The composed model (its frames only: the geometry, no state is read).
    pub model: SpreadEquivalent,
    /// Bounds of each line model.
    pub bounds: Vec<LineBounds>,
    /// The lines' names.
    pub names: Vec<String>,
    /// The coefficients as read (the tunable parameters' start values).
    pub starts: Vec<f64>,
}

impl SpreadRange {
    /// `range_ratio` at `now` (module docs).
    pub fn ratio(&self, now: &VesselMotion) -> Result<f64, String> {
        self.model
            .range(&self.bounds, now)
            .map(|r| r.ratio)
            .map_err(|e| e.to_string())
    }

    /// Its gradient with respect to the nine motion columns.
    pub fn gradient(&self, now: &VesselMotion) -> Result<[f64; 9], String> {
        self.model
            .range_gradient(&self.bounds, now)
            .map_err(|e| e.to_string())
    }

    /// The warning's description of an excursion: the line and variable of the largest term.
    pub fn excursion(&self, now: &VesselMotion) -> String {
        match self.model.range(&self.bounds, now) {
            Ok(r) => {
                let (name, unit) = LINE_VARIABLES[r.variable];
                format!(
                    "line `{}`'s {name} = {} {unit} (its own frame) is outside the range its \
                     line model was identified on (|{name}| <= {} {unit})",
                    self.names.get(r.line).map_or("?", |s| s.as_str()),
                    r.value,
                    r.bound
                )
            }
            Err(e) => format!("the lines' kinematics cannot be evaluated: {e}"),
        }
    }
}
