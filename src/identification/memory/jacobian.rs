//! The memory model's [`Jacobian`]: with the filter states `z` held,
//! `R = R_qs(x) + sum_n c_n phi_n(x, v, a, z)` gives
//! `dR/dx = R_qs'(x) + sum_n c_n dphi_n/dx` ([`QuasiStatic::slope`], the interpolant's own
//! derivative), `dR/dv = sum_n c_n dphi_n/dv`, `dR/da = sum_n c_n dphi_n/da`, and `Fx = -R`.
//! A surge-only model: the `x`, `vx`, `ax` columns of `Fx`, no tension rows.
//!
//! (Across a step the filter states do depend on `v` and `a`; this is the derivative of the
//! output now, at the current state, which is what `fmi2GetDirectionalDerivative` asks.)
//!
//! [`QuasiStatic::slope`]: super::quasistatic::QuasiStatic::slope

use super::model::MemoryModel;
use super::terms::monomial_partial;
use crate::model::jacobian::{Jacobian, Linearized};
use crate::model::{ModelError, Surge};
use crate::physics::kinematics::VesselMotion;

impl MemoryModel {
    /// `d/dx`, `d/dv`, `d/da` of the remainder `sum_n c_n phi_n` at `s` with the filter
    /// states `z` held [N/m, N s/m, N s2/m].
    pub fn remainder_partials(&self, s: Surge, z: &[f64]) -> [f64; 3] {
        let mut vars = vec![s.x, s.v, s.a];
        vars.extend_from_slice(z);
        let mut d = [0.0; 3];
        for (t, c) in self.terms().iter().zip(self.coefficients()) {
            for (k, dk) in d.iter_mut().enumerate() {
                *dk += c * monomial_partial(t, &vars, k);
            }
        }
        d
    }

    /// The Jacobian at `now` (its `x`, `vx`, `ax`) with the current filter states (module
    /// docs).
    pub fn jacobian(&self, now: &VesselMotion) -> Result<Jacobian, ModelError> {
        let (x, v, a) = (now.pose.x, now.rate.vx, now.accel.ax);
        if !(x.is_finite() && v.is_finite() && a.is_finite()) {
            return Err(ModelError::InvalidInput(format!(
                "non-finite fairlead kinematics x = {x}, v = {v}, a = {a}"
            )));
        }
        let mut d = self.remainder_partials(Surge { x, v, a }, self.filter_states());
        if let Some(q) = self.statics() {
            d[0] += q.slope(x).map_err(ModelError::OutOfRange)?;
        }
        let j = Jacobian::surge(0, -d[0], -d[1], -d[2]);
        j.check_finite()?;
        Ok(j)
    }
}

impl Linearized for MemoryModel {
    fn jacobian(&self, now: &VesselMotion) -> Result<Jacobian, ModelError> {
        MemoryModel::jacobian(self, now)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::identification::memory::filters::FilterBank;
    use crate::identification::memory::quasistatic::QuasiStatic;
    use crate::identification::memory::terms::default_terms;
    use crate::io::config::SystemConfig;
    use crate::model::jacobian::{Input, Output};
    use crate::model::{ForceModel, SurgeReaction};

    /// Against central differences of [`ForceModel::reaction`] (the filter states held, as
    /// `reaction` holds them) at several states of a run: steps `d = 1e-5` in `x`, `v`, `a`.
    /// The polynomial part is a cubic (truncation `f''' d^2 / 6`, negligible); the
    /// interpolant is a cubic per table interval (a step of 1e-5 m rarely straddles a node,
    /// and it is C1 there); rounding `eps |R| / d` about 2e-11 |R|. Tolerance 1e-6 of
    /// `max(|entry|, |R| / 1 m)`.
    #[test]
    fn matches_central_differences_at_several_states() {
        let cfg = SystemConfig::from_file(format!(
            "{}/examples/moderate.json",
            env!("CARGO_MANIFEST_DIR")
        ))
        .unwrap();
        let statics = QuasiStatic::build(&cfg, -15.0, 15.0).unwrap();
        let filters = FilterBank::new(vec![2.0, 8.0]).unwrap();
        let terms = default_terms(2, false);
        let c: Vec<f64> = (0..terms.len())
            .map(|n| 3e3 * (n as f64 + 1.0) * if n % 2 == 0 { 1.0 } else { -0.5 })
            .collect();
        let mut m = MemoryModel::new(Some(statics), filters, terms, c).unwrap();
        m.initialize(&Surge::default().motion()).unwrap();
        let path = |t: f64| Surge {
            x: 10.0 * (0.1 * t).sin(),
            v: (0.1 * t).cos(),
            a: -0.1 * (0.1 * t).sin(),
        };
        let h = 0.1;
        let mut checked = 0;
        for k in 0..400 {
            let now = path(k as f64 * h);
            if k % 50 == 0 {
                assert!(k == 0 || m.filter_states().iter().any(|z| *z != 0.0));
                let j = m
                    .jacobian(&VesselMotion::surge(now.x, now.v, now.a))
                    .unwrap();
                let fx = |s: Surge| m.reaction(s).unwrap().on_vessel();
                let r = fx(now).abs();
                let d = 1e-5;
                let probes = [
                    (
                        Input::X,
                        Surge {
                            x: now.x + d,
                            ..now
                        },
                        Surge {
                            x: now.x - d,
                            ..now
                        },
                    ),
                    (
                        Input::Vx,
                        Surge {
                            v: now.v + d,
                            ..now
                        },
                        Surge {
                            v: now.v - d,
                            ..now
                        },
                    ),
                    (
                        Input::Ax,
                        Surge {
                            a: now.a + d,
                            ..now
                        },
                        Surge {
                            a: now.a - d,
                            ..now
                        },
                    ),
                ];
                for (q, p, n) in probes {
                    let fd = (fx(p) - fx(n)) / (2.0 * d);
                    let an = j.get(Output::Fx, q);
                    assert!(
                        (an - fd).abs() <= 1e-6 * an.abs().max(r),
                        "step {k} d/d{q:?}: {an} vs {fd}"
                    );
                }
                checked += 1;
            }
            m.advance(&now.motion(), h).unwrap();
        }
        assert_eq!(checked, 8);
    }
}
