//! The lumped-mass model of a spread mooring in three degrees of freedom: start, time step and
//! loads with every fairlead driven by the vessel's rigid-body motion
//! ([`crate::physics::kinematics`]); these are the lumped-mass model's
//! [`crate::model::ForceModel`] (in [`crate::physics::lumped`]), of which the surge motion is
//! the special case `y = psi = 0`.
//!
//! Loads on the vessel, earth frame (docs/method.md): the force of line `i` on its fairlead
//! `f_i` [N] is its last segment's tension ([`crate::physics::line`]); `Fx, Fy, Fz = sum f_i`
//! [N]; `Mz = sum (rho_x f_y - rho_y f_x)` [N m] about the reference point's vertical
//! (`rho_i = Rz(psi) p_b,i` the fairlead's offset from the reference point), positive
//! counter-clockwise; the fairlead tension is `|f_i|` [N]. For a surge-only motion
//! `Fx = -R` exactly (the same sum, negated).
//!
//! The loads at a pose where a fairlead's segment, from the other nodes as they are in the
//! state, is strained beyond [`MAX_STRAIN`] are refused ([`crate::model::ModelError::OutOfRange`]):
//! the lines could not follow there within the model's validity.

use crate::io::number::Num;
use crate::model::Loads;
use crate::model::ModelError;
use crate::physics::kinematics::VesselMotion;
use crate::physics::lumped::{LumpedMass, MAX_STRAIN};

impl LumpedMass {
    /// At rest in discrete static equilibrium with the fairleads at the vessel motion
    /// `start` (pose, and the fairleads' velocities for the force); time 0.
    pub fn initialize_motion(&mut self, start: &VesselMotion) -> Result<(), ModelError> {
        if !start.is_finite() {
            return Err(ModelError::InvalidInput(format!(
                "non-finite initial vessel motion ({start})"
            )));
        }
        let placed = self.place_lines_at(start);
        match &placed {
            Ok(()) => {
                self.diverged = None;
                if let Some(imp) = &mut self.implicit {
                    imp.restart(&self.lines);
                }
            }
            Err(e) => self.diverged = Some((0.0, format!("initialisation failed: {e}"))),
        }
        self.t = 0.0;
        placed
    }

    /// The loads on the vessel (module docs) with the fairleads at `now`, the other nodes as
    /// in the state. Does not change the state.
    pub fn loads_at(&self, now: &VesselMotion) -> Result<Loads, ModelError> {
        let mut out = Loads::with_lines(self.lines.len());
        self.loads_into(now, &mut out)?;
        Ok(out)
    }

    /// [`LumpedMass::loads_at`] written into `out` (no allocation when `out.tensions` has
    /// room for every line): the lumped-mass model's [`crate::model::ForceModel::loads`].
    pub fn loads_into(&self, now: &VesselMotion, out: &mut Loads) -> Result<(), ModelError> {
        if let Some((t, reason)) = &self.diverged {
            return Err(ModelError::Diverged {
                t: *t,
                reason: format!("{reason} (the model must be initialised again)"),
            });
        }
        if !now.is_finite() {
            return Err(ModelError::InvalidInput(format!(
                "non-finite vessel motion ({now})"
            )));
        }
        let map = now.rigid_map(self.origin);
        out.clear();
        for l in &self.lines {
            let (p, v) = l.fairlead_kinematics(&map);
            let strain = l.fairlead_strain_with(p);
            if strain.is_nan() || strain > MAX_STRAIN {
                let q = now.pose;
                return Err(ModelError::OutOfRange(format!(
                    "line `{}`: with the fairlead at the pose x = {} m, y = {} m, psi = {} rad \
                     its last segment is strained {strain:.4}, beyond the strain limit \
                     {MAX_STRAIN} (the line's state is of t = {} s)",
                    l.name,
                    Num(q.x),
                    Num(q.y),
                    Num(q.psi),
                    Num(self.t)
                )));
            }
            let f = l.fairlead_force_with(p, v);
            let rho = map.rotate(l.fairlead_body);
            out.add_line([f.x, f.y, f.z], [rho.x, rho.y], f.norm());
        }
        if !out.is_finite() {
            return Err(ModelError::Diverged {
                t: self.t,
                reason: format!(
                    "non-finite loads Fx {}, Fy {}, Fz {}, Mz {}",
                    Num(out.fx),
                    Num(out.fy),
                    Num(out.fz),
                    Num(out.mz)
                ),
            });
        }
        Ok(())
    }

    /// Advance by `h` [s] from `start`, the vessel following [`VesselMotion::extrapolate`]
    /// (constant accelerations) through the step.
    pub fn advance_from(&mut self, start: &VesselMotion, h: f64) -> Result<(), ModelError> {
        let start = *start;
        self.advance_motion(h, &|s| start.extrapolate(s))
    }
}
