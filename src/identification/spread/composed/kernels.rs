//! The composed model's work on one run of lines ([`super::runs`]), written once and compiled
//! twice: the portable code and, by the `multiversion` crate, the same code for AVX2 and FMA,
//! chosen by the model's [`Isa`] (the AVX-512 CPUs run the AVX2 one: eight lanes of `f64` are
//! two AVX2 registers). The same operations in the same order on both paths, so the same bits
//! (Rust contracts no `a * b + c` into a fused multiply-add).
//!
//! * the loads: a run's frames, its lines' forces `(R, T, V)` by model
//!   ([`crate::identification::spread::line_model::LineModel::forces_lanes`]), the forces on
//!   the fairleads and the tension estimates, by lanes;
//! * the advance: a run's frames, its range terms when the model watches its range
//!   ([`super::range`]), its lines' filter steps.

use super::range::{LineBounds, LineRange};
use super::runs::{Run, RunFrames, LANES};
use super::SpreadEquivalent;
use crate::identification::spread::frame::FrameLanes;
use crate::model::ModelError;
use crate::physics::kinematics::RigidMap;
use crate::physics::line_step::Isa;
use multiversion::multiversion;

/// The forces of a run's lines on their fairleads, by lanes: `f` [N] by component (earth
/// frame) and its magnitude, the line's tension estimate [N].
#[derive(Clone, Copy, Debug)]
pub(super) struct RunForces {
    pub f: [[f64; LANES]; 3],
    pub tension: [f64; LANES],
}

impl RunForces {
    /// Room for a run's forces (every number 0).
    pub const ROOM: RunForces = RunForces {
        f: [[0.0; LANES]; 3],
        tension: [0.0; LANES],
    };
}

/// The bounds of each line model and the largest range term so far, for a range watch.
pub(super) type Watch<'a> = Option<(&'a [LineBounds], &'a mut LineRange)>;

/// [`SpreadEquivalent::run_forces`] compiled for AVX2 and FMA (module docs; the portable
/// clone where they are missing).
#[multiversion(targets("x86_64+avx2+fma"), dispatcher = "direct")]
fn run_forces_wide(
    model: &SpreadEquivalent,
    run: &Run,
    map: &RigidMap,
    frames: &mut RunFrames,
    forces: &mut RunForces,
    watch: Watch,
) -> Result<(), ModelError> {
    model.run_forces(run, map, frames, forces, watch)
}

/// [`SpreadEquivalent::frames_and_range`] compiled as [`run_forces_wide`].
#[multiversion(targets("x86_64+avx2+fma"), dispatcher = "direct")]
fn run_frames_wide(
    model: &SpreadEquivalent,
    run: &Run,
    map: &RigidMap,
    out: &mut RunFrames,
    watch: Watch,
) -> Result<(), ModelError> {
    model.frames_and_range(run, map, out, watch)
}

/// [`SpreadEquivalent::advance_run`] compiled as [`run_forces_wide`].
#[multiversion(targets("x86_64+avx2+fma"), dispatcher = "direct")]
fn advance_run_wide(
    model: &SpreadEquivalent,
    run: &Run,
    map: &RigidMap,
    frames: &mut RunFrames,
    watch: Watch,
    next: &mut [f64],
    h: f64,
) -> Result<(), ModelError> {
    model.advance_run(run, map, frames, watch, next, h)
}

impl SpreadEquivalent {
    /// [`SpreadEquivalent::run_forces`] on this model's compiled path.
    #[inline]
    pub(super) fn forces_of(
        &self,
        run: &Run,
        map: &RigidMap,
        frames: &mut RunFrames,
        forces: &mut RunForces,
        watch: Watch,
    ) -> Result<(), ModelError> {
        match self.isa {
            Isa::Portable => self.run_forces(run, map, frames, forces, watch),
            Isa::Avx2Fma | Isa::Avx512 => run_forces_wide(self, run, map, frames, forces, watch),
        }
    }

    /// [`SpreadEquivalent::advance_run`] on this model's compiled path.
    #[inline]
    pub(super) fn advance_of(
        &self,
        run: &Run,
        map: &RigidMap,
        frames: &mut RunFrames,
        watch: Watch,
        next: &mut [f64],
        h: f64,
    ) -> Result<(), ModelError> {
        match self.isa {
            Isa::Portable => self.advance_run(run, map, frames, watch, next, h),
            Isa::Avx2Fma | Isa::Avx512 => advance_run_wide(self, run, map, frames, watch, next, h),
        }
    }

    /// The frames of `run` under `map` into `out` and, with `watch`, the run's largest
    /// range term into its best ([`SpreadEquivalent::run_range`]), on this model's compiled
    /// path.
    #[inline]
    pub(super) fn run_frames(
        &self,
        run: &Run,
        map: &RigidMap,
        out: &mut RunFrames,
        watch: Watch,
    ) -> Result<(), ModelError> {
        match self.isa {
            Isa::Portable => self.frames_and_range(run, map, out, watch),
            Isa::Avx2Fma | Isa::Avx512 => run_frames_wide(self, run, map, out, watch),
        }
    }

    /// [`SpreadEquivalent::run_frames`] on the path it is compiled in.
    #[inline(always)]
    fn frames_and_range(
        &self,
        run: &Run,
        map: &RigidMap,
        out: &mut RunFrames,
        watch: Watch,
    ) -> Result<(), ModelError> {
        run.frames(map, out)?;
        if let Some((bounds, best)) = watch {
            self.run_range(run, out, bounds, best);
        }
        Ok(())
    }

    /// The advance of `run`'s filter states in `next` over `h` [s] from the vessel at `map`
    /// (frames into `frames`, with the range watch `watch`), on the path it is compiled in.
    #[inline(always)]
    fn advance_run(
        &self,
        run: &Run,
        map: &RigidMap,
        frames: &mut RunFrames,
        watch: Watch,
        next: &mut [f64],
        h: f64,
    ) -> Result<(), ModelError> {
        self.frames_and_range(run, map, frames, watch)?;
        if let [g] = run.groups.as_slice() {
            // One model: the run's states are consecutive, line after line.
            let m = &self.models[g.model];
            let first = self.lines[run.first].first;
            let z = &mut next[first..first + run.len * m.states()];
            m.step_lanes(&frames.frame, run.len, z, h, &self.decays[g.model]);
            return Ok(());
        }
        for l in 0..run.len {
            let line = &self.lines[run.first + l];
            let m = &self.models[line.model];
            m.step(
                &frames.frame.lane(l),
                &mut next[line.first..line.first + m.states()],
                h,
                &self.decays[line.model],
            );
        }
        Ok(())
    }

    /// The frames of `run` under `map` and its lines' forces on the fairleads (lane by lane,
    /// from each line's `(R, T, V)` [N]) into `frames` and `forces`, each model's lines
    /// evaluated together (bit-identical to one by one).
    #[inline(always)]
    fn run_forces(
        &self,
        run: &Run,
        map: &RigidMap,
        frames: &mut RunFrames,
        forces: &mut RunForces,
        watch: Watch,
    ) -> Result<(), ModelError> {
        self.frames_and_range(run, map, frames, watch)?;
        let mut rtv = [[0.0; LANES]; 3];
        let whole = run.groups.len() == 1;
        for g in &run.groups {
            let m = &self.models[g.model];
            let z: [&[f64]; LANES] = std::array::from_fn(|q| {
                let first = self.lines[run.first + g.lanes[q]].first;
                &self.z[first..first + m.states()]
            });
            if whole {
                // The group's lanes are the run's: its frames as they are.
                rtv = m
                    .forces_lanes(&frames.frame, &z, g.used)
                    .map_err(ModelError::OutOfRange)?;
            } else {
                let f = FrameLanes::of(|q| frames.frame.lane(g.lanes[q]));
                let r = m
                    .forces_lanes(&f, &z, g.used)
                    .map_err(ModelError::OutOfRange)?;
                for q in 0..g.used {
                    for (k, r) in r.iter().enumerate() {
                        rtv[k][g.lanes[q]] = r[q];
                    }
                }
            }
        }
        forces.f = frames.frame.forces(&rtv);
        let f = &forces.f;
        // `|f|`, as `Vec3::norm` (`sqrt((x x + y y) + z z)`).
        forces.tension = std::array::from_fn(|l| {
            (f[0][l] * f[0][l] + f[1][l] * f[1][l] + f[2][l] * f[2][l]).sqrt()
        });
        Ok(())
    }
}
