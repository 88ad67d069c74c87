//! Quasi-static response of a whole mooring system to a vessel pose.
//!
//! Each line is an elastic catenary in the vertical plane through its anchor and its fairlead
//! at the pose: one uniform piece ([`crate::physics::catenary`]) or a line of sections
//! ([`crate::physics::multisection`]). The fairleads follow the vessel rigidly
//! ([`crate::physics::kinematics`]). Forces are in the earth frame of [`crate::io::config`].
//!
//! # Loads on the vessel
//! Line `i` with horizontal anchor-to-fairlead vector `d_i` (length `X_i`, unit `u_i`), solved
//! horizontal and vertical fairlead forces `H_i`, `V_i`, pulls the vessel with
//! `f_i = (-H_i u_i, -V_i)`. With `rho_i = Rz(psi) p_b,i` the fairlead's offset from the
//! reference point (earth axes): `Fx, Fy, Fz = sum f_i` [N], `Mz = sum (rho_x f_y - rho_y f_x)`
//! [N m] about the reference point's vertical, positive counter-clockwise. The fairlead tension
//! is `|(H_i, V_i)|` [N].
//!
//! # Validity
//! A pose at which a line's fairlead tension over the smallest `EA` of its sections (its
//! largest strain, for a line that sinks) exceeds the strain limit
//! [`crate::physics::lumped::MAX_STRAIN`] is refused, as the lumped-mass model refuses it.
//!
//! # Stiffness matrix
//! `K = -d(Fx, Fy, Mz)/d(x, y, psi)` (positive restoring), analytic: with
//! `K_i = k_i u u^T + H_i / X_i (I - u u^T)` (`k_i = dH/dX` of the catenary at fixed height,
//! 2x2) and `J_i = [[1, 0, -rho_y], [0, 1, rho_x]]` (the fairlead's horizontal displacement per
//! unit `x`, `y`, `psi`), `K = sum_i J_i^T K_i J_i + diag(0, 0, rho_i . f_i)` (the last term:
//! the rotation of the lever arm). It is symmetric by construction. Units: `K_xx`, `K_xy`,
//! `K_yy` N/m; `K_x psi`, `K_y psi` N/rad; `K_psi x`, `K_psi y` N m/m; `K_psi psi` N m/rad.

use crate::io::config::SystemConfig;
use crate::model::{check_step, restore_memoryless, ForceModel, ModelError};
use crate::physics::catenary::{Catenary, CatenaryError, LineProps};
use crate::physics::kinematics::{BodyPoint, Pose, RigidMap, VesselMotion};
use crate::physics::lumped::MAX_STRAIN;
use crate::physics::multisection::{SectionedCatenary, SectionedLine};
use crate::physics::vector::Vec3;

/// The static model of a mooring system.
#[derive(Clone, Debug)]
pub struct StaticSystem {
    lines: Vec<StaticLine>,
    origin: Vec3,
}

#[derive(Clone, Debug)]
enum Shape {
    Uniform(LineProps),
    Sections(SectionedLine),
}

#[derive(Clone, Debug)]
struct StaticLine {
    name: String,
    shape: Shape,
    anchor: [f64; 3],
    /// Earth position at the mean pose.
    fairlead: [f64; 3],
    /// Body-frame position relative to the reference point.
    body: BodyPoint,
    /// The smallest `EA` of the line's sections [N].
    min_ea: f64,
}

/// The solved catenary of one line: uniform or of sections.
#[derive(Clone, Debug)]
pub enum LineShape {
    /// A uniform line.
    Uniform(Catenary),
    /// A line of sections.
    Sections(SectionedCatenary),
}

impl LineShape {
    /// Horizontal fairlead force `H` [N].
    pub fn h(&self) -> f64 {
        match self {
            LineShape::Uniform(c) => c.h,
            LineShape::Sections(c) => c.h,
        }
    }
    /// Vertical fairlead force `V` [N].
    pub fn v(&self) -> f64 {
        match self {
            LineShape::Uniform(c) => c.v,
            LineShape::Sections(c) => c.v,
        }
    }
    /// Horizontal anchor-fairlead span [m].
    pub fn span(&self) -> f64 {
        match self {
            LineShape::Uniform(c) => c.span,
            LineShape::Sections(c) => c.span,
        }
    }
    /// Fairlead tension `|(H, V)|` [N].
    pub fn fairlead_tension(&self) -> f64 {
        match self {
            LineShape::Uniform(c) => c.fairlead_tension(),
            LineShape::Sections(c) => c.fairlead_tension(),
        }
    }
    /// `dH/dX` at fixed height [N/m].
    pub fn horizontal_stiffness(&self) -> f64 {
        match self {
            LineShape::Uniform(c) => c.horizontal_stiffness(),
            LineShape::Sections(c) => c.horizontal_stiffness(),
        }
    }
    /// `dV/dX` at fixed height [N/m].
    pub fn vertical_stiffness(&self) -> f64 {
        match self {
            LineShape::Uniform(c) => c.vertical_stiffness(),
            LineShape::Sections(c) => c.vertical_stiffness(),
        }
    }
    /// Position `(x, z)` [m] along the span and above the anchor of the point at unstretched
    /// arc length `s` [m] from the anchor, and the tension [N] there.
    pub fn point_at(&self, s: f64) -> (f64, f64, f64) {
        match self {
            LineShape::Uniform(c) => c.point_at(s),
            LineShape::Sections(c) => c.point_at(s),
        }
    }
}

/// The static state of one line for a given offset or pose.
#[derive(Clone, Debug)]
pub struct LineState {
    /// The solved catenary.
    pub catenary: LineShape,
    /// Force of the line on the fairlead, global frame [N].
    pub force: [f64; 3],
    /// Horizontal unit vector from the anchor towards the fairlead.
    pub direction: [f64; 2],
}

/// The quasi-static loads of all lines on the vessel at a pose (the seam's type).
pub use crate::model::loads::Loads;

/// The catenary of a line of properties `shape` at `span`, `height`.
fn solve_shape(shape: &Shape, span: f64, height: f64) -> Result<LineShape, CatenaryError> {
    Ok(match shape {
        Shape::Uniform(p) => LineShape::Uniform(Catenary::solve(*p, span, height)?),
        Shape::Sections(s) => {
            LineShape::Sections(SectionedCatenary::solve(s.clone(), span, height)?)
        }
    })
}

impl StaticSystem {
    /// Build from a validated configuration.
    pub fn new(cfg: &SystemConfig) -> StaticSystem {
        let env = &cfg.environment;
        let lines = cfg
            .lines
            .iter()
            .enumerate()
            .map(|(i, l)| {
                let props: Vec<LineProps> = l
                    .sections()
                    .iter()
                    .map(|s| {
                        let lt = &cfg.line_types[&s.line_type];
                        LineProps {
                            length: s.length,
                            weight: lt.weight_in_water(env),
                            ea: lt.ea(),
                        }
                    })
                    .collect();
                let min_ea = props.iter().map(|p| p.ea).fold(f64::INFINITY, f64::min);
                let shape = if props.len() == 1 {
                    Shape::Uniform(props[0])
                } else {
                    Shape::Sections(SectionedLine { sections: props })
                };
                StaticLine {
                    name: l.name.clone(),
                    shape,
                    anchor: l.anchor,
                    fairlead: cfg.fairlead_earth(i),
                    body: BodyPoint(Vec3::from(l.fairlead)),
                    min_ea,
                }
            })
            .collect();
        StaticSystem {
            lines,
            origin: Vec3::from(cfg.reference_point()),
        }
    }

    /// Number of lines.
    pub fn line_count(&self) -> usize {
        self.lines.len()
    }

    /// The lines' names, in configuration order.
    pub fn line_names(&self) -> Vec<String> {
        self.lines.iter().map(|l| l.name.clone()).collect()
    }

    /// The farthest line `i` reaches from its anchor [m]: its unstretched length stretched by
    /// [`crate::physics::lumped::MAX_STRAIN`], as far as the lumped-mass model follows a line.
    pub fn reach(&self, i: usize) -> f64 {
        let length = match &self.lines[i].shape {
            Shape::Uniform(p) => p.length,
            Shape::Sections(s) => s.sections.iter().map(|p| p.length).sum(),
        };
        length * (1.0 + crate::physics::lumped::MAX_STRAIN)
    }

    /// The first line whose fairlead is beyond its [`StaticSystem::reach`] at `pose` (a
    /// non-finite distance counts as beyond): `(line, distance [m])`.
    pub fn beyond_reach(&self, pose: Pose) -> Option<(usize, f64)> {
        let map = VesselMotion::at_rest(pose).rigid_map(self.origin);
        (0..self.lines.len()).find_map(|i| {
            let l = &self.lines[i];
            let p = map.position(l.body);
            let w = p - Vec3::from(l.anchor);
            let reach = self.reach(i);
            // Squared, no root on the way (an FMU checks every step's end): a far pose's
            // square overflows to inf, which is beyond too; the distance reported is a
            // hypot, finite for a far pose (`1e308`).
            let d2 = w.norm_squared();
            (d2.is_nan() || d2 > reach * reach).then(|| (i, w.x.hypot(w.y).hypot(w.z)))
        })
    }

    /// The largest offset `s` [m] such that every fairlead stays within its reach at both
    /// `centre + s e` and `centre - s e`, `e` the unit vector along earth x (`along_y`
    /// false) or y; 0 when a fairlead is beyond reach at `centre`. The distance to an anchor
    /// is convex in the offset, so every pose between the two stays within reach too.
    pub fn largest_offset(&self, centre: Pose, along_y: bool) -> f64 {
        if self.beyond_reach(centre).is_some() {
            return 0.0;
        }
        let map = VesselMotion::at_rest(centre).rigid_map(self.origin);
        let mut best = f64::INFINITY;
        for (i, l) in self.lines.iter().enumerate() {
            // |w + s e| = reach: s = -(w.e) +- sqrt((w.e)^2 - |w|^2 + reach^2).
            let w = map.position(l.body) - Vec3::from(l.anchor);
            let we = if along_y { w.y } else { w.x };
            let root = (we * we - w.norm_squared() + self.reach(i).powi(2))
                .max(0.0)
                .sqrt();
            best = best.min(root - we).min(root + we);
        }
        best.max(0.0)
    }

    /// Static state of line `i` with the fairlead at `(dx, dy)` [m] from the anchor
    /// horizontally and `height` [m] above it.
    fn state_at(
        &self,
        i: usize,
        dx: f64,
        dy: f64,
        height: f64,
    ) -> Result<LineState, CatenaryError> {
        let l = &self.lines[i];
        let span = dx.hypot(dy);
        let catenary = solve_shape(&l.shape, span, height)?;
        let strain = catenary.fairlead_tension() / l.min_ea;
        if strain.is_nan() || strain > MAX_STRAIN {
            return Err(CatenaryError::Geometry(format!(
                "line `{}` would be strained {strain:.4} (fairlead tension / smallest EA), \
                 beyond the models' strain limit {MAX_STRAIN}",
                l.name
            )));
        }
        let direction = if span > 0.0 {
            [dx / span, dy / span]
        } else {
            [0.0, 0.0]
        };
        let force = [
            -catenary.h() * direction[0],
            -catenary.h() * direction[1],
            -catenary.v(),
        ];
        Ok(LineState {
            catenary,
            force,
            direction,
        })
    }

    /// Static state of line `i` with the fairlead moved by `offset` [m] along global x.
    pub fn line_state(&self, i: usize, offset: f64) -> Result<LineState, CatenaryError> {
        let l = &self.lines[i];
        let dx = l.fairlead[0] + offset - l.anchor[0];
        let dy = l.fairlead[1] - l.anchor[1];
        let height = l.fairlead[2] - l.anchor[2];
        self.state_at(i, dx, dy, height)
    }

    /// Static state of line `i` at the pose of `map`, and the fairlead's offset `rho` [m]
    /// from the reference point (earth axes).
    pub fn line_state_at(
        &self,
        i: usize,
        map: &RigidMap,
    ) -> Result<(LineState, Vec3), CatenaryError> {
        let l = &self.lines[i];
        let p = map.position(l.body);
        let s = self.state_at(i, p.x - l.anchor[0], p.y - l.anchor[1], p.z - l.anchor[2])?;
        Ok((s, map.rotate(l.body)))
    }

    /// The loads of all lines on the vessel at `pose` (module docs).
    pub fn loads(&self, pose: Pose) -> Result<Loads, CatenaryError> {
        let mut out = Loads::with_lines(self.lines.len());
        self.loads_into(pose, &mut out)?;
        Ok(out)
    }

    /// [`StaticSystem::loads`] written into `out` (no allocation when `out.tensions` has room
    /// for every line).
    pub fn loads_into(&self, pose: Pose, out: &mut Loads) -> Result<(), CatenaryError> {
        let map = VesselMotion::at_rest(pose).rigid_map(self.origin);
        out.clear();
        // Fx as `-R` with `R = 0 - f_1x - f_2x ...`, the sum of [`StaticSystem::reaction`]:
        // the same bits as the surge model's `-R` (a plain sum differs in the sign of a zero
        // total, at the symmetric position of a symmetric system).
        let mut r = 0.0;
        for i in 0..self.lines.len() {
            let (s, rho) = self.line_state_at(i, &map)?;
            let f = s.force;
            r -= f[0];
            out.fx = -r;
            out.fy += f[1];
            out.fz += f[2];
            out.mz += rho.x * f[1] - rho.y * f[0];
            out.tensions.push(s.catenary.fairlead_tension());
        }
        Ok(())
    }

    /// The 3x3 horizontal stiffness matrix `K = -d(Fx, Fy, Mz)/d(x, y, psi)` at `pose`
    /// (module docs; row/column order x, y, psi).
    pub fn stiffness_matrix(&self, pose: Pose) -> Result<[[f64; 3]; 3], CatenaryError> {
        let map = VesselMotion::at_rest(pose).rigid_map(self.origin);
        let mut k = [[0.0; 3]; 3];
        for i in 0..self.lines.len() {
            let (s, rho) = self.line_state_at(i, &map)?;
            let (h, span) = (s.catenary.h(), s.catenary.span());
            let [ux, uy] = s.direction;
            let kh = s.catenary.horizontal_stiffness();
            let g = if span > 0.0 { h / span } else { 0.0 };
            // K_i = kh u u^T + g (I - u u^T).
            let ki = [
                [kh * ux * ux + g * (1.0 - ux * ux), (kh - g) * ux * uy],
                [(kh - g) * ux * uy, kh * uy * uy + g * (1.0 - uy * uy)],
            ];
            let j = [[1.0, 0.0, -rho.y], [0.0, 1.0, rho.x]];
            for a in 0..3 {
                for b in 0..3 {
                    let mut sum = 0.0;
                    for (m, jm) in j.iter().enumerate() {
                        for (n, jn) in j.iter().enumerate() {
                            sum += jm[a] * ki[m][n] * jn[b];
                        }
                    }
                    k[a][b] += sum;
                }
            }
            k[2][2] += rho.x * s.force[0] + rho.y * s.force[1];
        }
        Ok(k)
    }

    /// Static horizontal reaction `R(x)` [N] at surge offset `x` [m] (positive restoring):
    /// minus the x-component of the lines' total force on the fairlead.
    pub fn reaction(&self, offset: f64) -> Result<f64, CatenaryError> {
        (0..self.lines.len()).try_fold(0.0, |r, i| Ok(r - self.line_state(i, offset)?.force[0]))
    }

    /// Static surge stiffness `dR/dx` [N/m] at offset `x` [m], from the catenary's
    /// analytic Jacobian.
    pub fn stiffness(&self, offset: f64) -> Result<f64, CatenaryError> {
        (0..self.lines.len()).try_fold(0.0, |k, i| {
            let s = self.line_state(i, offset)?;
            let span = s.catenary.span();
            let ux = s.direction[0];
            // R_i = H(X) ux with X = |d|, dX/dx = ux, d(ux)/dx = (1 - ux^2)/X.
            let geometric = if span > 0.0 {
                s.catenary.h() * (1.0 - ux * ux) / span
            } else {
                0.0
            };
            Ok(k + s.catenary.horizontal_stiffness() * ux * ux + geometric)
        })
    }
    /// Pretension (fairlead tension magnitude) of each line at zero offset [N].
    pub fn pretensions(&self) -> Result<Vec<f64>, CatenaryError> {
        (0..self.lines.len())
            .map(|i| Ok(self.line_state(i, 0.0)?.catenary.fairlead_tension()))
            .collect()
    }

    /// `R` at `points` evenly spaced offsets over `[-range, range]` [m]: `(x, R)` pairs.
    pub fn curve(&self, range: f64, points: usize) -> Result<Vec<(f64, f64)>, CatenaryError> {
        (0..points)
            .map(|k| {
                let x = if points > 1 {
                    -range + 2.0 * range * k as f64 / (points - 1) as f64
                } else {
                    0.0
                };
                Ok((x, self.reaction(x)?))
            })
            .collect()
    }
}

/// The quasi-static model as a [`ForceModel`] (the FMU's `quasi_static` mode): memoryless,
/// the loads [`StaticSystem::loads`] at the pose, rates and accelerations ignored. For a surge
/// `x` its `Fx` is `-reaction(x)` bit for bit (the same forces summed in the same order, and
/// the fairlead `p_b + x` of [`crate::physics::kinematics`] is the surge offset's), so it
/// equals `mooring static` at every pose.
impl ForceModel for StaticSystem {
    fn initialize(&mut self, start: &VesselMotion) -> Result<(), ModelError> {
        let mut out = Loads::with_lines(self.lines.len());
        ForceModel::loads(self, start, &mut out)
    }

    fn loads(&self, now: &VesselMotion, out: &mut Loads) -> Result<(), ModelError> {
        let q = now.pose;
        if !q.is_finite() {
            return Err(ModelError::InvalidInput(format!(
                "non-finite pose x = {}, y = {}, psi = {}",
                q.x, q.y, q.psi
            )));
        }
        self.loads_into(q, out).map_err(|e| {
            ModelError::OutOfRange(format!(
                "pose x = {} m, y = {} m, psi = {} rad: {e}",
                q.x, q.y, q.psi
            ))
        })
    }

    fn advance(&mut self, _start: &VesselMotion, h: f64) -> Result<(), ModelError> {
        check_step(h)
    }

    fn save_state(&self) -> Vec<f64> {
        Vec::new()
    }

    fn restore_state(&mut self, state: &[f64]) -> Result<(), ModelError> {
        restore_memoryless("quasi-static model", state)
    }
}

#[path = "statics_jacobian.rs"]
mod jacobian;

#[cfg(test)]
mod tests {
    use super::*;

    fn system(name: &str) -> (SystemConfig, StaticSystem) {
        let cfg = SystemConfig::from_file(format!(
            "{}/examples/{name}.json",
            env!("CARGO_MANIFEST_DIR")
        ))
        .unwrap();
        let s = StaticSystem::new(&cfg);
        (cfg, s)
    }

    /// docs/method.md's Table 1: T0 / (m g H) within 3%.
    #[test]
    fn pretension_matches_paper_table() {
        for (name, paper) in [("slack", 2.44), ("moderate", 3.94), ("taut", 15.3)] {
            let (cfg, s) = system(name);
            let mgh = cfg.line_type(0).mass_per_length
                * cfg.environment.gravity
                * cfg.environment.water_depth;
            for t0 in s.pretensions().unwrap() {
                let ratio = t0 / mgh;
                assert!(
                    (ratio / paper - 1.0).abs() < 0.03,
                    "{name}: T0/(mgH) = {ratio:.3}, paper {paper}"
                );
            }
        }
    }

    #[test]
    fn reaction_is_odd_smooth_and_monotonic() {
        for name in ["slack", "moderate", "taut"] {
            let (_, s) = system(name);
            let curve = s.curve(60.0, 241).unwrap();
            assert!(s.reaction(0.0).unwrap().abs() < 1e-6 * s.pretensions().unwrap()[0]);
            let scale = curve.last().unwrap().1.abs();
            for (k, &(x, r)) in curve.iter().enumerate() {
                let (_, r_neg) = curve[curve.len() - 1 - k];
                assert!(
                    (r + r_neg).abs() < 1e-8 * scale,
                    "{name}: not odd at x = {x}"
                );
                let k_an = s.stiffness(x).unwrap();
                assert!(k_an > 0.0, "{name}: stiffness {k_an} at x = {x}");
            }
            for w in curve.windows(2) {
                assert!(w[1].1 > w[0].1, "{name}: not monotonic at x = {}", w[0].0);
            }
            // Smooth: the slope from differences follows the analytic stiffness.
            for w in curve.windows(3) {
                let (x, dx) = (w[1].0, w[2].0 - w[1].0);
                let fd = (w[2].1 - w[0].1) / (2.0 * dx);
                let k = s.stiffness(x).unwrap();
                assert!(
                    (fd - k).abs() < 0.02 * k,
                    "{name}: slope {fd} vs {k} at x = {x}"
                );
            }
        }
    }
}
