//! The composed model's lines in runs of [`LANES`]: each run's geometry laid out once, its
//! line frames computed together, and its lines grouped by model so that one model's lines
//! are evaluated together ([`crate::identification::spread::line_model::LineModel::forces_lanes`]).
//!
//! Lane `l` of a run is line `first + l`; a run's unused lanes (a spread of fewer than
//! [`LANES`] lines, or the last run's tail) repeat its lane 0, so that every lane computes
//! a valid frame whose results are never read. The frame of a lane is that of
//! [`crate::identification::spread::frame::LineFrame::new`] at the fairlead's kinematics
//! [`crate::physics::kinematics::RigidMap::point_at`] with `rho = Rz(psi) p_b`, the same
//! operations in the same order as line by line, so the same bits. The geometry and the
//! frames are laid out by lanes (one array per quantity), so that the lanes' arithmetic
//! compiles to vector instructions.

use crate::identification::spread::frame::FrameLanes;
use crate::model::ModelError;
use crate::physics::kinematics::{BodyPoint, RigidMap};

/// Lines of one run.
pub(super) const LANES: usize = 8;

/// The lanes of one run that use one model.
#[derive(Clone, Debug)]
pub(super) struct Group {
    /// The model's index.
    pub model: usize,
    /// The lanes using it, in line order; `lanes[used..]` repeat `lanes[0]`.
    pub lanes: [usize; LANES],
    /// How many lanes use it.
    pub used: usize,
}

/// Up to [`LANES`] consecutive lines (module docs).
#[derive(Clone, Debug)]
pub(super) struct Run {
    /// The run's first line.
    pub first: usize,
    /// Its number of lines, 1 to [`LANES`].
    pub len: usize,
    /// Each lane's fairlead in the body frame, `x` and `y` [m] (its `z` does not turn).
    body: [[f64; LANES]; 2],
    /// Each lane's anchor, `x` and `y` [m].
    anchor: [[f64; LANES]; 2],
    /// Each lane's model's mean-pose span [m].
    span0: [f64; LANES],
    /// The run's lines by model, in the order of each model's first line. A run of one
    /// model has one group, whose lanes are the run's own (0, 1, .., the padding lanes
    /// repeating lane 0 as the run's padding does).
    pub groups: Vec<Group>,
}

/// The line frames of a run and the fairleads' horizontal offsets `rho` [m] from the
/// reference point (`x`, `y`), by lanes.
#[derive(Clone, Copy, Debug)]
pub(super) struct RunFrames {
    pub frame: FrameLanes<LANES>,
    pub rho: [[f64; LANES]; 2],
}

impl RunFrames {
    /// Room for a run's frames, every number 0 (not a frame: [`Run::frames`] writes every
    /// lane before it is read; zeros are cheaper to lay out than a frame at rest).
    pub const ROOM: RunFrames = RunFrames {
        frame: FrameLanes::ZERO,
        rho: [[0.0; LANES]; 2],
    };
}

/// One line as a run sees it: its model, fairlead (body frame) [m], anchor [m] and the
/// model's mean-pose span [m].
pub(super) struct RunLine {
    pub model: usize,
    pub body: BodyPoint,
    pub anchor: [f64; 3],
    pub span0: f64,
}

impl Run {
    /// The runs of `lines` in line order.
    pub fn split(lines: &[RunLine]) -> Vec<Run> {
        lines
            .chunks(LANES)
            .enumerate()
            .map(|(k, chunk)| {
                let lane = |l: usize| &chunk[if l < chunk.len() { l } else { 0 }];
                let mut groups: Vec<Group> = Vec::new();
                for (l, line) in chunk.iter().enumerate() {
                    match groups.iter_mut().find(|g| g.model == line.model) {
                        Some(g) => {
                            g.lanes[g.used] = l;
                            g.used += 1;
                        }
                        None => groups.push(Group {
                            model: line.model,
                            lanes: [l; LANES],
                            used: 1,
                        }),
                    }
                }
                Run {
                    first: k * LANES,
                    len: chunk.len(),
                    body: [
                        std::array::from_fn(|l| lane(l).body.0.x),
                        std::array::from_fn(|l| lane(l).body.0.y),
                    ],
                    anchor: [
                        std::array::from_fn(|l| lane(l).anchor[0]),
                        std::array::from_fn(|l| lane(l).anchor[1]),
                    ],
                    span0: std::array::from_fn(|l| lane(l).span0),
                    groups,
                }
            })
            .collect()
    }

    /// The run's frames under `map` into `out`; an error names the first line whose
    /// fairlead is over its anchor.
    #[inline(always)]
    pub fn frames(&self, map: &RigidMap, out: &mut RunFrames) -> Result<(), ModelError> {
        out.rho = map.rotate_lanes(&self.body);
        let span =
            out.frame
                .set_unchecked(&self.anchor, &self.span0, &map.horizontal_lanes(&out.rho));
        match span[..self.len]
            .iter()
            .position(|&s| s.is_nan() || s <= 0.0)
        {
            None => Ok(()),
            Some(l) => Err(over_anchor(self.first + l)),
        }
    }
}

/// The error of line `i` (from 0) whose fairlead is over its anchor (no line frame).
pub(super) fn over_anchor(i: usize) -> ModelError {
    ModelError::OutOfRange(format!("the fairlead of line {} is over its anchor", i + 1))
}
