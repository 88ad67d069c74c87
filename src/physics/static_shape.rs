//! The static (discrete) equilibrium of one lumped-mass line: the shape a line is started
//! from, so that, held still, it stays still.
//!
//! Units SI (m, N, J); global frame of [`crate::io::config`]. The nodes are first placed on
//! the elastic catenary ([`Catenary::point_at`]) at their unstretched arc lengths `k l0`, in
//! the vertical plane through the anchor and the fairlead. That shape is not the discrete
//! equilibrium (a chord is shorter than its arc, so the segments are less stretched than the
//! continuous line: for the slack example at 20 segments one segment's tension is 24% off),
//! and started from it the line would ring. So the discrete static equilibrium is then
//! solved for, by Newton's method on the free node positions:
//! * residual: the static net force on each free node `F_i = f_i - f_{i-1} - w l0 z_hat +
//!   seabed(z_i)` [N], the segment forces `f` by the static law of
//!   [`crate::physics::segment`] (`T = EA max(0, e)`, the dynamic law at zero elongation
//!   rate, [`crate::physics::segment::SegmentLaw::force`] with `dv = 0`) and the seabed of
//!   [`crate::physics::seabed`] at zero velocity;
//! * merit: the potential energy `Pi = sum EA/(2 l0) max(0, l - l0)^2 + sum w l0 z_i +
//!   seabed` [J], whose gradient is `-F`;
//! * tangent stiffness `K = -dF/dr` (the Hessian of `Pi`), block tridiagonal (3x3 blocks), per
//!   taut segment `EA/l0 u u^T + T/l (I - u u^T)` (`u` the unit vector along it), none for a
//!   slack one (`l <= l0`, see "Slack segments"), plus the seabed's `k d l0` on `z` for a node
//!   below the seabed, solved by [`crate::physics::tridiagonal`];
//! * Levenberg damping `mu = lambda EA/l0`, steps accepted when they lower the largest force
//!   imbalance or the potential energy; converged when the imbalance is below `1e-9 w l0`.
//!
//! # Slack segments (why lines resting on the seabed did not start)
//! Each term of `Pi` is convex in the node positions (`max(0, |d| - l0)^2` is the square of a
//! non-negative convex function of the segment vector `d`; the weight is linear; the seabed
//! penalty is convex), so `Pi` is a convex, once continuously differentiable function and its
//! Hessian, `K` above, is positive semi-definite: with `mu > 0` every step is a descent
//! direction of `Pi`, and Levenberg's `mu` only shortens it (towards steepest descent). A
//! slack segment contributes no force and no stiffness; its Hessian is zero.
//!
//! The solve used to keep a slack segment's axial term `EA/l0 u u^T` in `K` ("so that Newton
//! finds where it tightens"). That makes the linear model of a slack segment a stiff bar with
//! zero force: a step then stretches it by only `|F| / (EA/l0)`, about a millimetre, although
//! its chord is metres short of `l0`, and the next step finds it still slack. The solve crept
//! by a millimetre per iteration and gave up after 500. It happens where the catenary's
//! touchdown bends through a large angle within one segment, which is where the catenary
//! parameter `H/w` is short compared with `l0`: a line partly resting on the seabed in
//! shallow water. For examples/slack.json moved to 100 m depth with 1150 m lines (`H/w` about
//! 19 m) at 20 segments (`l0` = 57.5 m) the catenary's points leave the three segments at the
//! touchdown slack, one chord 4.9% shorter than `l0`; with the old tangent the
//! largest imbalance went 1.97e4 N, 8.1e3 N at iteration 10, 7.87e3 N at 50, 6.10e3 N at 500
//! (error), one segment slack throughout (the same at 40 and 80 segments; only 10 started,
//! in about 54 iterations per line). With the true tangent the slack segments are free to
//! swing while the energy decreases; once every segment is taut the iteration is Newton's on
//! a smooth problem: 41 iterations, the last ones 2.7e3, 1.2e2, 1.6e1, 2.5e-1, 4.0e-4, 6.7e-7 N
//! (quadratic). The seabed spring was not the cause (so neither a softer seabed to continue
//! from nor a dynamic relaxation was needed): during the stall no node changed contact (18 on
//! the seabed from iteration 7 to 500), and the catenary's points only exposed the flaw by
//! leaving slack chords at the touchdown. (A lesser cost remains: the catenary puts the
//! grounded nodes exactly on the seabed plane, where the tangent has no contact stiffness, so
//! the first step sinks them and is damped, `lambda` from 1e-9 to about 1; starting them at
//! their resting penetration would save a few iterations but change the paper systems'
//! starts at round-off level, so it is left.)
//!
//! A solve that starts with every segment taut and never makes one slack (the paper's three
//! systems at 10 to 80 segments from their mean position) computes exactly what it computed
//! before this change: only a slack segment's tangent changed.

use crate::model::ModelError;
use crate::physics::catenary::{Catenary, LineProps};
use crate::physics::line::LumpedLine;
use crate::physics::multisection::{SectionedCatenary, SectionedLine};
use crate::physics::statics::LineShape;
use crate::physics::tridiagonal::solve_block_tridiagonal;
use crate::physics::vector::Vec3;
use nalgebra::Matrix3;

/// What a static solve took.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct StaticSolve {
    /// Newton iterations.
    iterations: usize,
    /// Iterations whose tangent had at least one slack segment.
    slack_iterations: usize,
}

/// Newton iterations of the static solve before it gives up (measured: at most 41 for the
/// paper's systems and slack-at-100-m from 10 to 80 segments, see the tests below).
const MAX_ITERATIONS: usize = 500;

impl LumpedLine {
    /// Put the line at rest in static equilibrium with the fairlead at offset `x` [m]
    /// moving at `v` [m/s] (only the fairlead node moves; the others are at rest): the
    /// catenary's points, then Newton's method on the discrete equilibrium with the seabed
    /// contact (see [`crate::physics::static_shape`]).
    pub fn place_at_rest(&mut self, x: f64, v: f64) -> Result<(), ModelError> {
        self.place_at_rest_at(self.fairlead_at(x), Vec3::new(v, 0.0, 0.0))
    }

    /// [`LumpedLine::place_at_rest`] with the fairlead at `fair` [m] moving at `vf` [m/s]
    /// (any position: the vessel's rigid-body fairlead). A line of sections starts from its
    /// multi-section catenary ([`crate::physics::multisection`]).
    pub fn place_at_rest_at(&mut self, fair: Vec3, vf: Vec3) -> Result<(), ModelError> {
        let x = fair - self.fairlead_mean;
        let n = self.params.segments;
        let a = self.anchor;
        let dx = fair.x - a.x;
        let dy = fair.y - a.y;
        let span = dx.hypot(dy);
        let height = fair.z - a.z;
        let props = LineProps {
            length: self.params.l0 * n as f64,
            weight: self.params.weight / self.params.l0,
            ea: self.params.ea,
        };
        let shape = match &self.sections {
            None => Catenary::solve(props, span, height).map(LineShape::Uniform),
            Some(s) => SectionedCatenary::solve(
                SectionedLine {
                    sections: s
                        .sections
                        .iter()
                        .map(|p| LineProps {
                            length: p.l0 * p.segments as f64,
                            weight: p.weight / p.l0,
                            ea: p.ea,
                        })
                        .collect(),
                },
                span,
                height,
            )
            .map(LineShape::Sections),
        };
        let cat = shape.map_err(|e| {
            ModelError::OutOfRange(format!(
                "line `{}`: no static shape with the fairlead moved by ({:.6e}, {:.6e}, {:.6e}) m: {e}",
                self.name, x.x, x.y, x.z
            ))
        })?;
        let eh = if span > 0.0 {
            [dx / span, dy / span]
        } else {
            [1.0, 0.0]
        };
        for k in 0..=n {
            let (xc, zc, _) = cat.point_at(self.arc_length(k));
            self.pos
                .set(k, Vec3::new(a.x + xc * eh[0], a.y + xc * eh[1], a.z + zc));
            self.vel.set(k, Vec3::zeros());
        }
        self.pos.set(0, a);
        self.pos.set(n, fair);
        self.relax()?;
        self.vel.set(n, vf);
        Ok(())
    }

    /// Static net force on each free node (index `i - 1` for node `i`) [N]; returns the
    /// largest component.
    fn static_residual(&self, pos: &[Vec3], out: &mut [Vec3]) -> f64 {
        let p = &self.params;
        let n = p.segments;
        let law = p.segment_law();
        let seg: Vec<Vec3> = (0..n)
            .map(|j| {
                self.law_of(j, &law)
                    .force(pos[j + 1] - pos[j], Vec3::zeros())
            })
            .collect();
        let mut worst: f64 = 0.0;
        for i in 1..n {
            let q = self.node_params(i);
            let mut f = seg[i] - seg[i - 1];
            f.z += -q.weight + q.seabed.force(pos[i].z, 0.0, q.contact_area);
            worst = worst.max(f.amax());
            out[i - 1] = f;
        }
        worst
    }

    /// Static potential energy [J] of the free nodes and all segments: elastic, net weight
    /// and seabed (the merit function of the static solve).
    fn static_energy(&self, pos: &[Vec3]) -> f64 {
        let p = &self.params;
        let n = p.segments;
        let law = p.segment_law();
        let mut e = 0.0;
        for j in 0..n {
            e += self
                .law_of(j, &law)
                .elastic_energy((pos[j + 1] - pos[j]).norm());
        }
        for (i, r) in pos.iter().enumerate().take(n).skip(1) {
            let q = self.node_params(i);
            e += q.weight * r.z + q.seabed.energy(r.z, q.contact_area);
        }
        e
    }

    /// Solve the discrete static equilibrium from the current node positions (fairlead and
    /// anchor fixed). See [`crate::physics::static_shape`]. The iterates are arrays of
    /// 3-vectors (the block-tridiagonal solve's layout); the positions are written back to the
    /// line's node state after each accepted step.
    fn relax(&mut self) -> Result<StaticSolve, ModelError> {
        let p = self.params;
        let n = p.segments;
        let m = n - 1; // free nodes
        let mut solve = StaticSolve::default();
        if m == 0 {
            return Ok(solve);
        }
        let law = p.segment_law();
        let (bed_k, _) = p.seabed.node_coefficients(p.contact_area);
        // Converged when the largest nodal force imbalance is below 1e-9 of a node's weight.
        let tol = 1e-9 * p.weight;
        let mut f = vec![Vec3::zeros(); m];
        let mut f_trial = vec![Vec3::zeros(); m];
        let mut pos = self.pos.to_vec();
        let mut r = self.static_residual(&pos, &mut f);
        let mut pi = self.static_energy(&pos);
        let mut lambda = 1e-9; // Levenberg damping, relative to EA / l0
        let k_axial = law.axial_stiffness();
        let mut trial = pos.clone();
        let mut diag = vec![Matrix3::zeros(); m];
        let mut off = vec![Matrix3::zeros(); m]; // off[i]: coupling of free node i and i+1
        while solve.iterations < MAX_ITERATIONS {
            if r <= tol {
                return Ok(solve);
            }
            solve.iterations += 1;
            let mut slack = false;
            // Tangent stiffness K = -df/dr, block tridiagonal.
            for d in diag.iter_mut() {
                *d = Matrix3::zeros();
            }
            for j in 0..n {
                let d = pos[j + 1] - pos[j];
                let l = d.norm();
                // The true tangent of the no-compression law: a slack segment has none (see
                // the module docs, "Slack segments", for why it must not keep its axial term).
                let lj = self.law_of(j, &law);
                let t = lj.tension(l, 0.0);
                let kseg = if t > 0.0 {
                    let u = d / l;
                    let uu = u * u.transpose();
                    uu * lj.axial_stiffness() + (Matrix3::identity() - uu) * (t / l)
                } else {
                    slack = true;
                    Matrix3::zeros()
                };
                // Segment j joins nodes j and j+1, i.e. free nodes j-1 and j.
                if j >= 1 {
                    diag[j - 1] += kseg;
                }
                if j < m {
                    diag[j] += kseg;
                }
                if j >= 1 && j < m {
                    off[j - 1] = -kseg;
                }
            }
            solve.slack_iterations += usize::from(slack);
            for (i, (d, r)) in diag.iter_mut().zip(&pos[1..n]).enumerate() {
                if p.seabed.penetration(r.z) > 0.0 {
                    d[(2, 2)] += match &self.sections {
                        None => bed_k,
                        Some(_) => {
                            let q = self.node_params(i + 1);
                            q.seabed.node_coefficients(q.contact_area).0
                        }
                    };
                }
            }
            // Levenberg-damped Newton step with backtracking on the damping.
            let mut accepted = false;
            for _ in 0..30 {
                let mu = lambda * k_axial;
                let step = solve_block_tridiagonal(&diag, &off, &f, mu);
                if let Some(step) = step {
                    trial.copy_from_slice(&pos);
                    for (t, s) in trial[1..].iter_mut().zip(&step) {
                        *t += s;
                    }
                    let rt = self.static_residual(&trial, &mut f_trial);
                    let pit = self.static_energy(&trial);
                    // Accept when the force imbalance or the potential energy decreases:
                    // the imbalance is flat while segments are slack (only weight acts), the
                    // energy decreases along the (descent) direction there; near the solution
                    // the imbalance converges quadratically.
                    if rt < r || pit < pi {
                        pos.copy_from_slice(&trial);
                        self.pos.assign(&pos);
                        std::mem::swap(&mut f, &mut f_trial);
                        r = rt;
                        pi = pit;
                        lambda = (lambda * 0.1).max(1e-12);
                        accepted = true;
                        break;
                    }
                }
                lambda *= 10.0;
            }
            if !accepted {
                break;
            }
        }
        if r <= 1e-6 * p.weight {
            return Ok(solve);
        }
        // Where: the free node with the largest imbalance.
        let worst = f
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.amax().total_cmp(&b.1.amax()))
            .map_or(0, |(i, _)| i + 1);
        Err(ModelError::OutOfRange(format!(
            "line `{}`: the static equilibrium of the line discretised into {n} segments was \
             not found by Newton's method after {} iterations (largest nodal force \
             imbalance {r:.3e} N at node {worst} of {n}, {:.2e} times a node's net weight); \
             try another segment count (`segments` of the line in the configuration, \
             `--segments` on the command line: about twice or half {n}), or start nearer the \
             mean position if the offset is large",
            self.name,
            solve.iterations,
            r / p.weight
        )))
    }
}

#[cfg(test)]
mod tests {
    use crate::io::config::SystemConfig;
    use crate::physics::catenary::{Catenary, LineProps};
    use crate::physics::line::LumpedLine;
    use crate::physics::vector::Vec3;

    fn slack() -> SystemConfig {
        SystemConfig::from_file(format!(
            "{}/examples/slack.json",
            env!("CARGO_MANIFEST_DIR")
        ))
        .unwrap()
    }

    #[test]
    fn relaxed_line_is_in_static_equilibrium() {
        let cfg = slack();
        let mut line = LumpedLine::new(&cfg, 0);
        line.place_at_rest(0.0, 0.0).unwrap();
        let mut f = vec![Vec3::zeros(); line.params.segments - 1];
        let r = line.static_residual(&line.pos.to_vec(), &mut f);
        assert!(r < 1e-6 * line.params.weight, "imbalance {r} N");
        // Accelerations at rest vanish (no damping or drag at rest).
        let n = line.params.segments;
        let (acc, _) = line.node_accelerations();
        for a in &acc[1..n] {
            assert!(a.norm() < 1e-6, "{a:?}");
        }
    }

    /// Why the relaxation is needed: on the continuous catenary's points the chords are
    /// shorter than the arcs, so the segment tensions are off and the line would ring.
    #[test]
    fn catenary_points_are_not_the_discrete_equilibrium() {
        let cfg = slack();
        let line = LumpedLine::new(&cfg, 0);
        let p = line.params;
        let props = LineProps {
            length: p.l0 * p.segments as f64,
            weight: p.weight / p.l0,
            ea: p.ea,
        };
        let a = line.anchor;
        let span = (line.fairlead_mean.x - a.x).abs();
        let cat = Catenary::solve(props, span, line.fairlead_mean.z - a.z).unwrap();
        let law = p.segment_law();
        let mut worst: f64 = 0.0;
        for j in 0..p.segments {
            let (x0, z0, _) = cat.point_at(j as f64 * p.l0);
            let (x1, z1, _) = cat.point_at((j + 1) as f64 * p.l0);
            let (_, _, t_mid) = cat.point_at((j as f64 + 0.5) * p.l0);
            let t = law.tension((x1 - x0).hypot(z1 - z0), 0.0);
            worst = worst.max((t / t_mid - 1.0).abs());
        }
        println!(
            "largest segment tension error on the catenary's points: {:.1}%",
            100.0 * worst
        );
        assert!(worst > 0.01, "{worst}");
    }

    /// examples/slack.json moved to 100 m depth with 1150 m lines (anchors at +-1080 m on the
    /// seabed): a line partly resting on the seabed with a short catenary parameter.
    fn slack_at_100m(segments: usize) -> SystemConfig {
        let mut cfg = slack().with_segments(segments);
        cfg.environment.water_depth = 100.0;
        for l in &mut cfg.lines {
            l.anchor[2] = -100.0;
            l.length = Some(1150.0);
        }
        cfg.validate().unwrap();
        cfg
    }

    /// The nodes on the catenary's points (the start of the solve in `place_at_rest`).
    fn on_catenary(line: &mut LumpedLine) {
        let p = line.params;
        let props = LineProps {
            length: p.l0 * p.segments as f64,
            weight: p.weight / p.l0,
            ea: p.ea,
        };
        let (a, f) = (line.anchor, line.fairlead_mean);
        let span = (f.x - a.x).hypot(f.y - a.y);
        let cat = Catenary::solve(props, span, f.z - a.z).unwrap();
        let eh = [(f.x - a.x) / span, (f.y - a.y) / span];
        for k in 0..=p.segments {
            let (xc, zc, _) = cat.point_at(k as f64 * p.l0);
            line.pos
                .set(k, Vec3::new(a.x + xc * eh[0], a.y + xc * eh[1], a.z + zc));
        }
        line.pos.set(0, a);
        line.pos.set(p.segments, f);
    }

    /// Why the start is solved this way: on the catenary's points the touchdown segments of a line
    /// resting on the seabed in shallow water are slack; with the true (zero) tangent of a
    /// slack segment Newton converges in a few dozen iterations (measured 41 at 20 segments;
    /// keeping the axial term it crept by a millimetre per iteration and failed after 500).
    #[test]
    fn slack_touchdown_segments_converge() {
        for n in [10, 20, 40, 80] {
            let cfg = slack_at_100m(n);
            let mut line = LumpedLine::new(&cfg, 0);
            on_catenary(&mut line);
            let law = line.params.segment_law();
            let slack = line
                .pos
                .to_vec()
                .windows(2)
                .filter(|w| law.tension((w[1] - w[0]).norm(), 0.0) == 0.0)
                .count();
            let solve = line.relax().unwrap();
            let mut f = vec![Vec3::zeros(); n - 1];
            let r = line.static_residual(&line.pos.to_vec(), &mut f);
            println!(
                "slack at 100 m, {n} segments: {slack} slack on the catenary's points, \
                 {} iterations ({} with a slack segment), imbalance {r:.1e} N",
                solve.iterations, solve.slack_iterations
            );
            assert!(slack > 0, "{n}: the case no longer tests slack segments");
            assert!(solve.slack_iterations > 0);
            assert!(r <= 1e-9 * line.params.weight, "{n}: {r}");
            assert!(solve.iterations <= 60, "{n}: {solve:?}");
        }
    }

    /// The paper's systems from 10 to 80 segments, at the mean position: no
    /// iterate has a slack segment, so the only branch this change touched is not taken and
    /// the start is the one computed before it (to the last bit).
    #[test]
    fn paper_systems_never_meet_a_slack_segment() {
        for name in ["slack", "moderate", "taut"] {
            let cfg = SystemConfig::from_file(format!(
                "{}/examples/{name}.json",
                env!("CARGO_MANIFEST_DIR")
            ))
            .unwrap();
            for n in [10, 20, 40, 80] {
                let cfg = cfg.with_segments(n);
                for i in 0..cfg.lines.len() {
                    let mut line = LumpedLine::new(&cfg, i);
                    on_catenary(&mut line);
                    let solve = line.relax().unwrap();
                    assert_eq!(solve.slack_iterations, 0, "{name}, {n} segments, line {i}");
                    assert!(solve.iterations > 0 && solve.iterations <= 60, "{solve:?}");
                }
            }
        }
    }

    /// A start that is not found says what to try (forced here by a non-finite node weight,
    /// which no step can improve).
    #[test]
    fn failed_start_says_what_to_try() {
        let cfg = slack();
        let mut line = LumpedLine::new(&cfg, 0);
        on_catenary(&mut line);
        line.params.weight = f64::NAN;
        let e = line.relax().unwrap_err().to_string();
        assert!(
            e.contains("line `west`") && e.contains("20 segments") && e.contains("--segments"),
            "{e}"
        );
    }
}
