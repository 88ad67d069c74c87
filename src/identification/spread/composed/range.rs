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
//!
//! A model [`SpreadEquivalent::watching`] its range finds the largest term at the start of
//! each advance, from the frames it advances with (the FMU's range watch, without a second
//! evaluation of the frames), and in its loads, from the frames of the forces, where it
//! refuses a ratio above [`RANGE_LIMIT_RATIO`].

use super::runs::{Run, RunFrames, LANES};
use super::{check_motion, SpreadEquivalent};
use crate::model::ModelError;
use crate::physics::kinematics::VesselMotion;

/// A line model's identified bounds of `x` [m], `u` [m/s], `a_u` [m/s2], `w` [m/s],
/// `a_w` [m/s2] (module docs).
pub type LineBounds = [f64; 5];

/// Beyond this multiple of its identified range an equivalent model's loads are refused: a
/// watching composed model refuses them itself ([`crate::model::ForceModel::loads`]), the
/// FMU the surge-only models' (docs/fmu.md, "Validity").
pub const RANGE_LIMIT_RATIO: f64 = 2.0;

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

impl LineRange {
    /// No term yet (ratio 0).
    pub const NONE: LineRange = LineRange {
        ratio: 0.0,
        line: 0,
        variable: 0,
        value: 0.0,
        bound: 0.0,
    };
}

impl SpreadEquivalent {
    /// The same model watching its range: each [`ForceModel::advance`] also finds the
    /// largest term of the range ratio at its start (module docs), from the frames it
    /// advances with ([`ForceModel::start_range_ratio`]); `bounds[k]` the bounds of model
    /// `k`.
    ///
    /// [`ForceModel::advance`]: crate::model::ForceModel::advance
    /// [`ForceModel::start_range_ratio`]: crate::model::ForceModel::start_range_ratio
    pub fn watching(mut self, bounds: Vec<LineBounds>) -> Result<SpreadEquivalent, String> {
        if bounds.len() != self.models.len() {
            return Err(format!(
                "{} bounds for {} line models",
                bounds.len(),
                self.models.len()
            ));
        }
        self.watch = Some(bounds);
        self.start_range = None;
        Ok(self)
    }

    /// The largest term of the range ratio at the start of the last advance of a model
    /// [`SpreadEquivalent::watching`] its range (`None` before the first, or unwatched).
    pub fn start_range(&self) -> Option<LineRange> {
        self.start_range
    }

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
        let mut best = LineRange::NONE;
        let mut frames = RunFrames::ROOM;
        for run in &self.runs {
            self.run_frames(run, &map, &mut frames, Some((bounds, &mut best)))?;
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

    /// The largest term of `run` (frames `frames`) into `best` when it is larger (module
    /// docs; `bounds[k]` the bounds of model `k`).
    #[inline(always)]
    pub(super) fn run_range(
        &self,
        run: &Run,
        frames: &RunFrames,
        bounds: &[LineBounds],
        best: &mut LineRange,
    ) {
        let f = &frames.frame;
        // Every term of the run, `|u_lj| / b_kj` by variable and lane (0 where the bound is
        // not positive: skipped, as the ratio is never below 0), ...
        let mut terms = [[0.0; LANES]; 5];
        for g in &run.groups {
            let b = &bounds[g.model];
            for (j, u) in [&f.x, &f.u, &f.au, &f.w, &f.aw].into_iter().enumerate() {
                let term = |u: f64| if b[j] > 0.0 { u.abs() / b[j] } else { 0.0 };
                let t = &mut terms[j];
                if run.groups.len() == 1 {
                    // The run's lanes are the group's: lane by lane, a vector division.
                    *t = std::array::from_fn(|l| term(u[l]));
                } else {
                    for &l in &g.lanes[..g.used] {
                        t[l] = term(u[l]);
                    }
                }
            }
        }
        // ... then the largest of the lanes in use, the first of equal ones in line and
        // variable order (what a scan that keeps only a larger term finds): each lane's
        // largest, then the largest lane's.
        let lane: [f64; LANES] = std::array::from_fn(|l| {
            terms
                .iter()
                .fold(0.0, |m: f64, t| if t[l] > m { t[l] } else { m })
        });
        let top = lane[..run.len]
            .iter()
            .fold(best.ratio, |m, &t| if t > m { t } else { m });
        if top > best.ratio {
            let l = lane[..run.len].iter().position(|&t| t == top).unwrap_or(0);
            let j = terms.iter().position(|t| t[l] == top).unwrap_or(0);
            let f = f.lane(l);
            *best = LineRange {
                ratio: top,
                line: run.first + l,
                variable: j,
                value: [f.x, f.u, f.au, f.w, f.aw][j],
                bound: bounds[self.lines[run.first + l].model][j],
            };
        }
    }
}
