//! The equivalent model of a spread: every line's model ([`super::line_model`]) evaluated at
//! its own fairlead and in its actual direction, summed into the loads on the vessel.
//!
//! For line `i` with anchor `q_i` and body-frame fairlead `p_b,i`, at the vessel motion `now`:
//! the fairlead's kinematics by rigid-body motion ([`crate::physics::kinematics::RigidMap`]),
//! its line frame ([`super::frame::LineFrame`]: `e_i`, `x`, `u`, `a_u`, `w`, `a_w`), the
//! forces `(R, T, V)` of its model with its states, and the force on the fairlead
//! `f_i = -R e_i - T n_i - V e_z` [N]. Then, as the lumped-mass spread
//! ([`crate::physics::spread`]): `Fx, Fy, Fz = sum f_i` [N],
//! `Mz = sum (rho_x f_y - rho_y f_x)` [N m] (`rho_i = Rz(psi) p_b,i`), and the tension
//! estimate of line `i` `|f_i| = sqrt(R^2 + T^2 + V^2)` [N] (its horizontal and vertical force).
//!
//! State: the filter states of every line in line order (each line's in-line, then
//! transverse ones). `initialize(start)` sets each line's states to its `u`, `w` at `start`;
//! `advance(start, h)` steps every line's filters exactly along `u + a_u s`, `w + a_w s`
//! from the line frame at `start` (the projections at `start` held through the step).

mod jacobian;
mod kernels;
pub mod range;
mod runs;

use crate::identification::memory::filters::{restore_states, MAX_FILTERS};
use crate::identification::spread::frame::LineFrame;
use crate::identification::spread::line_model::{Decays, LineModel};
use crate::identification::spread::lines::SpreadLine;
use crate::io::number::Num;
use crate::model::Loads;
use crate::model::{check_step, host, ForceModel, ModelError};
use crate::physics::kinematics::{BodyPoint, RigidMap, VesselMotion};
use crate::physics::line_step::Isa;
use crate::physics::vector::Vec3;
use kernels::RunForces;
use range::{LineBounds, LineRange, LINE_VARIABLES, RANGE_LIMIT_RATIO};
use runs::{over_anchor, Run, RunFrames, RunLine};

/// One line of the composed model.
#[derive(Clone, Debug)]
struct Placed {
    model: usize,
    anchor: [f64; 3],
    body: BodyPoint,
    /// First state of the line.
    first: usize,
}

/// The equivalent model of a spread (module docs).
#[derive(Clone, Debug)]
pub struct SpreadEquivalent {
    models: Vec<LineModel>,
    lines: Vec<Placed>,
    /// The lines in runs of eight (`runs::LANES`).
    runs: Vec<Run>,
    origin: Vec3,
    z: Vec<f64>,
    scratch: Vec<f64>,
    /// Each model's filter decays for steps of `decays_h` [s] (NaN: none computed yet).
    decays: Vec<Decays>,
    decays_h: f64,
    /// The compiled version of the runs' frames and line forces ([`Isa::detect`] when
    /// built; the AVX-512 CPUs run the AVX2 one).
    isa: Isa,
    /// Each model's identified bounds, when the model watches its range
    /// ([`SpreadEquivalent::watching`]).
    watch: Option<Vec<LineBounds>>,
    /// The largest range term at the start of the last advance (watched models).
    start_range: Option<LineRange>,
}

fn check_motion(m: &VesselMotion) -> Result<(), ModelError> {
    if m.is_finite() {
        Ok(())
    } else {
        Err(ModelError::InvalidInput(format!(
            "non-finite vessel motion ({m})"
        )))
    }
}

impl SpreadEquivalent {
    /// The model of the lines `lines` (each naming its model in `models`) for a vessel
    /// whose reference point's mean position is `origin` [m].
    pub fn new(
        models: Vec<LineModel>,
        lines: &[SpreadLine],
        origin: [f64; 3],
    ) -> Result<SpreadEquivalent, String> {
        let mut placed = Vec::with_capacity(lines.len());
        let mut first = 0;
        for l in lines {
            let m = models.get(l.model).ok_or_else(|| {
                format!(
                    "line `{}` uses model {} of {}",
                    l.name,
                    l.model,
                    models.len()
                )
            })?;
            placed.push(Placed {
                model: l.model,
                anchor: l.anchor,
                body: BodyPoint(Vec3::from(l.fairlead)),
                first,
            });
            first += m.states();
        }
        let runs = Run::split(
            &placed
                .iter()
                .map(|p| RunLine {
                    model: p.model,
                    body: p.body,
                    anchor: p.anchor,
                    span0: models[p.model].span(),
                })
                .collect::<Vec<_>>(),
        );
        Ok(SpreadEquivalent {
            lines: placed,
            runs,
            origin: Vec3::from(origin),
            z: vec![0.0; first],
            scratch: vec![0.0; first],
            decays: vec![([0.0; MAX_FILTERS], [0.0; MAX_FILTERS]); models.len()],
            decays_h: f64::NAN,
            models,
            isa: Isa::detect(),
            watch: None,
            start_range: None,
        })
    }

    /// The same model on the compiled path `isa` (the default is [`Isa::detect`]'s; a path
    /// the CPU lacks falls back to the portable code).
    pub fn with_isa(mut self, isa: Isa) -> SpreadEquivalent {
        self.isa = isa;
        self
    }

    /// The line models.
    pub fn models(&self) -> &[LineModel] {
        &self.models
    }

    /// Number of lines.
    pub fn line_count(&self) -> usize {
        self.lines.len()
    }

    /// The model of line `i`'s index in [`SpreadEquivalent::models`].
    pub fn model_of(&self, i: usize) -> usize {
        self.lines[i].model
    }

    /// The same spread with other line-model coefficients, at rest (`z = 0`): `coefficients`
    /// holds, model after model, its coefficients in the order of
    /// [`LineModel::coefficients`] (the FMU's tunable parameters, in the order of
    /// [`SpreadEquivalent::coefficients`]).
    pub fn with_coefficients(&self, coefficients: &[f64]) -> Result<SpreadEquivalent, String> {
        let want: usize = self.models.iter().map(LineModel::coefficient_count).sum();
        if coefficients.len() != want {
            return Err(format!(
                "{} coefficients for line models with {want}",
                coefficients.len()
            ));
        }
        let mut rest = coefficients;
        let mut models = Vec::with_capacity(self.models.len());
        for m in &self.models {
            let (c, tail) = rest.split_at(m.coefficient_count());
            rest = tail;
            models.push(m.with_coefficients(c)?);
        }
        let mut out = self.clone();
        out.models = models;
        out.decays_h = f64::NAN;
        out.start_range = None;
        out.z.iter_mut().for_each(|z| *z = 0.0);
        Ok(out)
    }

    /// Every line model's coefficients, model after model ([`LineModel::coefficients`]; the
    /// order of [`SpreadEquivalent::with_coefficients`]).
    pub fn coefficients(&self) -> Vec<f64> {
        self.models
            .iter()
            .flat_map(LineModel::coefficients)
            .collect()
    }

    /// Line `i`'s frame under the vessel motion `now`.
    pub fn line_frame(&self, now: &VesselMotion, i: usize) -> Result<LineFrame, ModelError> {
        if i >= self.lines.len() {
            return Err(ModelError::InvalidInput(format!(
                "line {} of {}",
                i + 1,
                self.lines.len()
            )));
        }
        self.frame(&now.rigid_map(self.origin), i).map(|(f, _)| f)
    }

    fn frame(&self, map: &RigidMap, i: usize) -> Result<(LineFrame, &LineModel), ModelError> {
        let l = &self.lines[i];
        let m = &self.models[l.model];
        LineFrame::new(l.anchor, m.span(), &map.point(l.body))
            .map(|f| (f, m))
            .ok_or_else(|| over_anchor(i))
    }
}

/// The seam ([`ForceModel`]): every FMU host and [`crate::model::host`] drive it.
impl ForceModel for SpreadEquivalent {
    /// Set the states from `start` (module docs).
    fn initialize(&mut self, start: &VesselMotion) -> Result<(), ModelError> {
        check_motion(start)?;
        let map = start.rigid_map(self.origin);
        let mut z = std::mem::take(&mut self.z);
        let result = (0..self.lines.len()).try_for_each(|i| {
            let (f, m) = self.frame(&map, i)?;
            let first = self.lines[i].first;
            m.start(&f, &mut z[first..first + m.states()]);
            Ok(())
        });
        self.z = z;
        self.start_range = None;
        result
    }

    /// The loads on the vessel at `now` (module docs) into `out`. Does not change the state.
    fn loads(&self, now: &VesselMotion, out: &mut Loads) -> Result<(), ModelError> {
        check_motion(now)?;
        let map = now.rigid_map(self.origin);
        out.clear();
        // The lines in runs of LANES, summed in line order.
        let mut frames = RunFrames::ROOM;
        let mut forces = RunForces::ROOM;
        let mut best = LineRange::NONE;
        for run in &self.runs {
            let watch = self.watch.as_deref().map(|b| (b, &mut best));
            self.forces_of(run, &map, &mut frames, &mut forces, watch)?;
            let (f, rho) = (&forces.f, &frames.rho);
            for l in 0..run.len {
                let fl = [f[0][l], f[1][l], f[2][l]];
                out.add_line(fl, [rho[0][l], rho[1][l]], forces.tension[l]);
            }
        }
        if best.ratio > RANGE_LIMIT_RATIO {
            let (name, unit) = LINE_VARIABLES[best.variable];
            return Err(ModelError::OutOfRange(format!(
                "line {}'s {name} = {} {unit} (its own frame) is outside the range its line \
                 model was identified on (|{name}| <= {} {unit}) by a factor {:.3} \
                 (range_ratio), beyond the {RANGE_LIMIT_RATIO} up to which the equivalent \
                 model is extrapolated; use model = lumped_mass (2) or quasi_static (3) there",
                best.line + 1,
                Num(best.value),
                Num(best.bound),
                best.ratio
            )));
        }
        if !out.is_finite() {
            return Err(ModelError::OutOfRange(format!(
                "the spread's equivalent model overflows: Fx {}, Fy {}, Fz {}, Mz {}",
                Num(out.fx),
                Num(out.fy),
                Num(out.fz),
                Num(out.mz)
            )));
        }
        Ok(())
    }

    /// Advance the states by `h` [s] from `start` (module docs).
    fn advance(&mut self, start: &VesselMotion, h: f64) -> Result<(), ModelError> {
        check_motion(start)?;
        check_step(h)?;
        let map = start.rigid_map(self.origin);
        let mut next = std::mem::take(&mut self.scratch);
        next.copy_from_slice(&self.z);
        if h.to_bits() != self.decays_h.to_bits() {
            for (d, m) in self.decays.iter_mut().zip(&self.models) {
                *d = m.decays(h);
            }
            self.decays_h = h;
        }
        let mut frames = RunFrames::ROOM;
        let mut best = LineRange::NONE;
        let result = self.runs.iter().try_for_each(|run| {
            let watch = self.watch.as_deref().map(|b| (b, &mut best));
            self.advance_of(run, &map, &mut frames, watch, &mut next, h)
        });
        if let Err(e) = result {
            self.scratch = next;
            return Err(e);
        }
        // A branch-free pass over the states first (it vectorises), the search on failure.
        let finite = next.iter().fold(true, |ok, v| ok & v.is_finite());
        if let Some(k) = (!finite)
            .then(|| next.iter().position(|v| !v.is_finite()))
            .flatten()
        {
            self.scratch = next;
            return Err(ModelError::Diverged {
                t: f64::NAN,
                reason: format!("filter state {} became non-finite", k + 1),
            });
        }
        self.scratch = std::mem::replace(&mut self.z, next);
        best.ratio = best.ratio.min(f64::MAX);
        self.start_range = self.watch.as_ref().map(|_| best);
        Ok(())
    }

    /// The filter states of every line (module docs).
    fn save_state(&self) -> Vec<f64> {
        self.z.clone()
    }

    /// Restore states saved by [`SpreadEquivalent::save_state`].
    fn restore_state(&mut self, state: &[f64]) -> Result<(), ModelError> {
        restore_states("spread's equivalent model", &mut self.z, state)?;
        self.start_range = None;
        Ok(())
    }

    /// The range ratio at the start of the last advance, when watched
    /// ([`SpreadEquivalent::watching`]).
    fn start_range_ratio(&self) -> Option<f64> {
        self.start_range.map(|r| r.ratio)
    }
}

/// The loads at every sample of `motion` (times `t` [s]) from the one host loop
/// ([`crate::model::host::run_motion`]: `initialize(q_0)`, then the loads at `q_i` and the
/// advance from `q_i` over `t_{i+1} - t_i`).
pub fn run_motion(
    model: &mut SpreadEquivalent,
    t: &[f64],
    motion: &[VesselMotion],
) -> Result<Vec<Loads>, ModelError> {
    let mut out = Vec::with_capacity(t.len());
    host::run_motion(model, t, motion, &mut |_, l| out.push(l.clone()), &|_| {})
        .map_err(host::HostError::into_model_error)?;
    Ok(out)
}
