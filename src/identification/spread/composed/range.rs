//! The composed model's range watch: how far each line's own kinematics are outside the
//! range its model was identified on.
//!
//! Line `i` (model `k`) at the vessel motion `now` has the line-frame kinematics
//! `u_i = (x, u, a_u, w, a_w)` ([`crate::identification::spread::frame`]); its model's
//! identified bounds `b_k` ([`LineBounds`]: `max(|min|, |max|)` of each over the identified
//! range, x, u, a_u from the in-line model's and w, a_w from the transverse model's). The
//! ratio is `max_{i, j} |u_ij| / b_kj` (zero bounds skipped), the largest over lines and
//! variables; its gradient with respect to the nine motion columns is that of the largest
//! term, `sign(u_ij) / b_kj du_ij/dq` ([`crate::identification::spread::frame::LineFrame::partials`]),
//! the first of equal largest terms (0 where the ratio is 0).

use super::{check_motion, RunFrames, SpreadEquivalent, LANES};
use crate::model::ModelError;
use crate::physics::kinematics::VesselMotion;

/// A line model's identified bounds of `x` [m], `u` [m/s], `a_u` [m/s2], `w` [m/s],
/// `a_w` [m/s2] (module docs).
pub type LineBounds = [f64; 5];

/// The line-frame variables of [`LineBounds`]: name and unit.
pub const LINE_VARIABLES: [(&str, &str); 5] = [
    ("x", "m"),
    ("u", "m/s"),
    ("a_u", "m/s2"),
    ("w", "m/s"),
    ("a_w", "m/s2"),
];

/// The largest term of the ratio (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LineRange {
    /// `max |u_ij| / b_kj` [-] (0: no term).
    pub ratio: f64,
    /// The line `i` of the largest term.
    pub line: usize,
    /// Its variable `j` ([`LINE_VARIABLES`]).
    pub variable: usize,
    /// The value `u_ij`.
    pub value: f64,
    /// The bound `b_kj`.
    pub bound: f64,
}

impl SpreadEquivalent {
    /// The largest term of the range ratio at `now`, `bounds[k]` the bounds of model `k`
    /// (module docs).
    pub fn range(
        &self,
        bounds: &[LineBounds],
        now: &VesselMotion,
    ) -> Result<LineRange, ModelError> {
        Ok(self.range_with_gradient(bounds, now, false)?.0)
    }

    /// The gradient of the range ratio at `now` with respect to the nine motion columns
    /// ([`crate::model::jacobian::Input::ALL`] order; module docs).
    pub fn range_gradient(
        &self,
        bounds: &[LineBounds],
        now: &VesselMotion,
    ) -> Result<[f64; 9], ModelError> {
        Ok(self.range_with_gradient(bounds, now, true)?.1)
    }

    fn range_with_gradient(
        &self,
        bounds: &[LineBounds],
        now: &VesselMotion,
        gradient: bool,
    ) -> Result<(LineRange, [f64; 9]), ModelError> {
        check_motion(now)?;
        if bounds.len() != self.models.len() {
            return Err(ModelError::InvalidInput(format!(
                "{} bounds for {} line models",
                bounds.len(),
                self.models.len()
            )));
        }
        let map = now.rigid_map(self.origin);
        let mut best = LineRange {
            ratio: 0.0,
            line: 0,
            variable: 0,
            value: 0.0,
            bound: 0.0,
        };
        let mut frames = RunFrames::ROOM;
        for run in &self.runs {
            self.run_frames(run, &map, &mut frames)?;
            let f = &frames.frame;
            // Every term of the run, `|u_lj| / b_kj` by variable and lane (0 where the bound
            // is not positive: skipped, as the ratio is never below 0), ...
            let mut terms = [[0.0; LANES]; 5];
            for g in &run.groups {
                let b = &bounds[g.model];
                for (j, u) in [&f.x, &f.u, &f.au, &f.w, &f.aw].into_iter().enumerate() {
                    let t = &mut terms[j];
                    if run.groups.len() == 1 {
                        // The run's lanes are the group's: lane by lane, a vector division.
                        for l in 0..LANES {
                            t[l] = if b[j] > 0.0 { u[l].abs() / b[j] } else { 0.0 };
                        }
                    } else {
                        for &l in &g.lanes[..g.used] {
                            t[l] = if b[j] > 0.0 { u[l].abs() / b[j] } else { 0.0 };
                        }
                    }
                }
            }
            // ... then the largest of the lanes in use, the first of equal ones in line and
            // variable order (what a scan that keeps only a larger term finds).
            let top = terms.iter().fold(best.ratio, |m, t| {
                t[..run.len]
                    .iter()
                    .fold(m, |m, &t| if t > m { t } else { m })
            });
            if top > best.ratio {
                let (l, j) = (0..run.len)
                    .flat_map(|l| (0..5).map(move |j| (l, j)))
                    .find(|&(l, j)| terms[j][l] == top)
                    .unwrap_or((0, 0));
                let f = f.lane(l);
                best = LineRange {
                    ratio: top,
                    line: run.first + l,
                    variable: j,
                    value: [f.x, f.u, f.au, f.w, f.aw][j],
                    bound: bounds[self.lines[run.first + l].model][j],
                };
            }
        }
        best.ratio = best.ratio.min(f64::MAX);
        let mut g = [0.0; 9];
        if gradient && best.ratio > 0.0 {
            let l = &self.lines[best.line];
            let (f, _) = self.frame(&map, best.line)?;
            let p = f.partials(l.anchor, &map.point(l.body), map.rotate(l.body), now);
            let du = [p.x, p.u, p.au, p.w, p.aw][best.variable];
            let s = best.value.signum() / best.bound;
            for (gq, d) in g.iter_mut().zip(du) {
                *gq = s * d;
            }
        }
        Ok((best, g))
    }
}
