//! The equivalent polynomial's [`Jacobian`]: `R = sum_n c_n x^i_n v^j_n a^k_n` gives
//! `dR/dx = sum_n c_n i_n x^(i_n - 1) v^j_n a^k_n` (and likewise in `v`, `a`), `Fx = -R`.
//! A surge-only, memoryless model: the `x`, `vx`, `ax` columns of `Fx`, no tension rows.

use super::equivalent::EquivalentModel;
use super::memory::terms::monomial_partial;
use crate::model::jacobian::{Jacobian, Linearized};
use crate::model::ModelError;
use crate::physics::kinematics::VesselMotion;

impl EquivalentModel {
    /// The Jacobian at `now` (its `x`, `vx`, `ax`; module docs).
    pub fn jacobian(&self, now: &VesselMotion) -> Result<Jacobian, ModelError> {
        let vars = [now.pose.x, now.rate.vx, now.accel.ax];
        if !vars.iter().all(|q| q.is_finite()) {
            return Err(ModelError::InvalidInput(format!(
                "non-finite fairlead kinematics x = {}, v = {}, a = {}",
                vars[0], vars[1], vars[2]
            )));
        }
        let mut d = [0.0; 3];
        for (t, c) in self.terms().iter().zip(self.coefficients()) {
            for (k, dk) in d.iter_mut().enumerate() {
                *dk += c * monomial_partial(t, &vars, k);
            }
        }
        let j = Jacobian::surge(0, -d[0], -d[1], -d[2]);
        j.check_finite()?;
        Ok(j)
    }
}

impl Linearized for EquivalentModel {
    fn jacobian(&self, now: &VesselMotion) -> Result<Jacobian, ModelError> {
        EquivalentModel::jacobian(self, now)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::identification::basis::ORDER3;
    use crate::model::jacobian::{Input, Output};
    use crate::model::Surge;

    /// Against central differences of [`EquivalentModel::evaluate`] with a step `d = 1e-6` of
    /// each variable: a cubic's central difference is exact up to `f''' d^2 / 6` (about
    /// `1e-12` relative here) and rounding `eps |R| / d`, about `1e-10 |R|`; tolerance 1e-7
    /// relative to `max(|entry|, |R|)`.
    #[test]
    fn matches_central_differences() {
        let c: Vec<f64> = (0..13)
            .map(|n| (n as f64 + 1.0) * 1e4 * if n % 3 == 0 { -1.0 } else { 1.0 })
            .collect();
        let m = EquivalentModel::new(ORDER3.to_vec(), c).unwrap();
        for (x, v, a) in [(0.0, 0.0, 0.0), (3.0, -0.7, 0.2), (-12.0, 1.5, -0.4)] {
            let now = VesselMotion::surge(x, v, a);
            let j = m.jacobian(&now).unwrap();
            let fx = |s: Surge| -m.evaluate(s).0;
            let d = 1e-6;
            for (q, fd) in [
                (
                    Input::X,
                    (fx(Surge { x: x + d, v, a }) - fx(Surge { x: x - d, v, a })) / (2.0 * d),
                ),
                (
                    Input::Vx,
                    (fx(Surge { x, v: v + d, a }) - fx(Surge { x, v: v - d, a })) / (2.0 * d),
                ),
                (
                    Input::Ax,
                    (fx(Surge { x, v, a: a + d }) - fx(Surge { x, v, a: a - d })) / (2.0 * d),
                ),
            ] {
                let an = j.get(Output::Fx, q);
                let scale = an.abs().max(fx(Surge { x, v, a }).abs());
                assert!(
                    (an - fd).abs() <= 1e-7 * scale,
                    "{q:?} at {x} {v} {a}: {an} vs {fd}"
                );
            }
            for q in [
                Input::Y,
                Input::Psi,
                Input::Vy,
                Input::R,
                Input::Ay,
                Input::RDot,
            ] {
                assert_eq!(j.get(Output::Fx, q), 0.0);
            }
        }
    }
}
