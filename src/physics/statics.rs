//! Quasi-static response of a whole mooring system to a fairlead surge offset.
//!
//! Each line is an elastic catenary ([`crate::physics::catenary`]) in the vertical plane through its
//! anchor and its (offset) fairlead. Forces are in the global frame of [`crate::io::config`].

use crate::io::config::SystemConfig;
use crate::model::{ForceModel, ModelError, Reaction, Surge};
use crate::physics::catenary::{Catenary, CatenaryError, LineProps};

/// The static model of a mooring system.
#[derive(Clone, Debug)]
pub struct StaticSystem {
    lines: Vec<StaticLine>,
}

#[derive(Clone, Debug)]
struct StaticLine {
    props: LineProps,
    anchor: [f64; 3],
    fairlead: [f64; 3],
}

/// The static state of one line for a given offset.
#[derive(Clone, Copy, Debug)]
pub struct LineState {
    /// The solved catenary.
    pub catenary: Catenary,
    /// Force of the line on the fairlead, global frame [N].
    pub force: [f64; 3],
    /// Horizontal unit vector from the anchor towards the fairlead.
    pub direction: [f64; 2],
}

impl StaticSystem {
    /// Build from a validated configuration.
    pub fn new(cfg: &SystemConfig) -> StaticSystem {
        let lines = cfg
            .lines
            .iter()
            .enumerate()
            .map(|(i, l)| {
                let lt = cfg.line_type(i);
                StaticLine {
                    props: LineProps {
                        length: l.length,
                        weight: lt.weight_in_water(&cfg.environment),
                        ea: lt.ea(),
                    },
                    anchor: l.anchor,
                    fairlead: l.fairlead,
                }
            })
            .collect();
        StaticSystem { lines }
    }

    /// Number of lines.
    pub fn line_count(&self) -> usize {
        self.lines.len()
    }

    /// Static state of line `i` with the fairlead moved by `offset` [m] along global x.
    pub fn line_state(&self, i: usize, offset: f64) -> Result<LineState, CatenaryError> {
        let l = &self.lines[i];
        let dx = l.fairlead[0] + offset - l.anchor[0];
        let dy = l.fairlead[1] - l.anchor[1];
        let span = dx.hypot(dy);
        let height = l.fairlead[2] - l.anchor[2];
        let catenary = Catenary::solve(l.props, span, height)?;
        let direction = if span > 0.0 {
            [dx / span, dy / span]
        } else {
            [0.0, 0.0]
        };
        let force = [
            -catenary.h * direction[0],
            -catenary.h * direction[1],
            -catenary.v,
        ];
        Ok(LineState {
            catenary,
            force,
            direction,
        })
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
            let span = s.catenary.span;
            let ux = s.direction[0];
            // R_i = H(X) ux with X = |d|, dX/dx = ux, d(ux)/dx = (1 - ux^2)/X.
            let geometric = if span > 0.0 {
                s.catenary.h * (1.0 - ux * ux) / span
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
/// `R = reaction(x)` at the fairlead offset, `v` and `a` ignored. Bit-identical to
/// [`StaticSystem::reaction`] (and so to `mooring static`).
impl ForceModel for StaticSystem {
    fn initialize(&mut self, start: Surge) -> Result<(), ModelError> {
        self.reaction(start.x)
            .map(|_| ())
            .map_err(|e| ModelError::OutOfRange(format!("x = {} m: {e}", start.x)))
    }

    fn reaction(&self, now: Surge) -> Result<Reaction, ModelError> {
        if !now.x.is_finite() {
            return Err(ModelError::InvalidInput(format!(
                "non-finite offset x = {}",
                now.x
            )));
        }
        StaticSystem::reaction(self, now.x)
            .map(Reaction)
            .map_err(|e| ModelError::OutOfRange(format!("x = {} m: {e}", now.x)))
    }

    fn advance(&mut self, _start: Surge, h: f64) -> Result<(), ModelError> {
        if h.is_finite() && h > 0.0 {
            Ok(())
        } else {
            Err(ModelError::InvalidInput(format!(
                "the step must be positive and finite, got {h} s"
            )))
        }
    }

    fn save_state(&self) -> Vec<f64> {
        Vec::new()
    }

    fn restore_state(&mut self, state: &[f64]) -> Result<(), ModelError> {
        if state.is_empty() {
            Ok(())
        } else {
            Err(ModelError::InvalidInput(format!(
                "the quasi-static model has no state, got {} values",
                state.len()
            )))
        }
    }
}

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
