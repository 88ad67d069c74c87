//! The identified equivalent-force model: `R(x, v, a) = sum_n c_n x^i_n v^j_n a^k_n` [N].
//!
//! Memoryless: [`ForceModel::reaction`] evaluates the polynomial at the given kinematics;
//! [`ForceModel::advance`] only validates its arguments; the saved state is empty.
//! Sign: `R` positive restoring (docs/method.md); the force on the vessel is `Fx = -R`.

use crate::identification::basis::{Basis, BasisError, Term};
use crate::io::number::Num;
use crate::model::{
    check_step, restore_memoryless, surge_loads, surge_only, ForceModel, Loads, ModelError,
    Reaction, Surge, VesselMotion,
};

/// The polynomial model (terms and coefficients in N-m-s units).
#[derive(Clone, Debug, PartialEq)]
pub struct EquivalentModel {
    basis: Basis,
    coefficients: Vec<f64>,
}

impl EquivalentModel {
    /// A model with the given terms (see [`crate::identification::basis`]) and coefficients (same length,
    /// finite, units N / (m^i (m/s)^j (m/s2)^k)).
    pub fn new(terms: Vec<Term>, coefficients: Vec<f64>) -> Result<EquivalentModel, BasisError> {
        if terms.len() != coefficients.len() {
            return Err(BasisError(format!(
                "{} terms but {} coefficients",
                terms.len(),
                coefficients.len()
            )));
        }
        if let Some(n) = coefficients.iter().position(|c| !c.is_finite()) {
            return Err(BasisError(format!(
                "coefficient {} is not finite ({})",
                n + 1,
                coefficients[n]
            )));
        }
        Ok(EquivalentModel {
            basis: Basis::new(terms)?,
            coefficients,
        })
    }

    /// `R` [N] at `s`: the hot path (a powers table and a dot product, no allocation, no
    /// checks). Non-finite input gives a non-finite result.
    #[inline]
    pub fn evaluate(&self, s: Surge) -> Reaction {
        Reaction(self.basis.dot(&self.coefficients, s))
    }

    /// The coefficients, in term order.
    pub fn coefficients(&self) -> &[f64] {
        &self.coefficients
    }

    /// The terms.
    pub fn terms(&self) -> &[Term] {
        self.basis.terms()
    }

    /// Set coefficient `i` (0-based) to `value` (finite), e.g. a tunable FMU parameter.
    pub fn set_coefficient(&mut self, i: usize, value: f64) -> Result<(), ModelError> {
        let n = self.coefficients.len();
        match self.coefficients.get_mut(i) {
            None => Err(ModelError::InvalidInput(format!(
                "coefficient index {i} out of range (the model has {n} terms)"
            ))),
            Some(_) if !value.is_finite() => Err(ModelError::InvalidInput(format!(
                "coefficient {} must be finite, got {}",
                i + 1,
                Num(value)
            ))),
            Some(c) => {
                *c = value;
                Ok(())
            }
        }
    }
}

/// The model's name in refusals.
const WHAT: &str = "equivalent-force model";

fn check_surge(s: Surge) -> Result<(), ModelError> {
    if s.is_finite() {
        Ok(())
    } else {
        Err(ModelError::InvalidInput(format!(
            "non-finite fairlead kinematics x = {}, v = {}, a = {}",
            s.x, s.v, s.a
        )))
    }
}

/// Surge-only ([`surge_only`]: a sway or yaw component is refused): `Fx = -R(x, v, a)`,
/// `Fy = Fz = Mz = 0`, no tensions ([`crate::model::loads`]).
impl ForceModel for EquivalentModel {
    fn initialize(&mut self, start: &VesselMotion) -> Result<(), ModelError> {
        check_surge(surge_only(WHAT, start)?)
    }

    fn loads(&self, now: &VesselMotion, out: &mut Loads) -> Result<(), ModelError> {
        let now = surge_only(WHAT, now)?;
        check_surge(now)?;
        let r = self.evaluate(now);
        if r.0.is_finite() {
            surge_loads(r, out);
            Ok(())
        } else {
            Err(ModelError::OutOfRange(format!(
                "the polynomial overflows at x = {}, v = {}, a = {}",
                now.x, now.v, now.a
            )))
        }
    }

    fn advance(&mut self, start: &VesselMotion, h: f64) -> Result<(), ModelError> {
        check_surge(surge_only(WHAT, start)?)?;
        check_step(h)
    }

    fn save_state(&self) -> Vec<f64> {
        Vec::new()
    }

    fn restore_state(&mut self, state: &[f64]) -> Result<(), ModelError> {
        restore_memoryless("equivalent-force model", state)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::identification::basis::ORDER3;
    use crate::model::SurgeReaction;

    #[test]
    fn evaluates_and_validates() {
        let mut c = vec![0.0; 13];
        c[0] = 1e5;
        c[2] = 2e4;
        let mut m = EquivalentModel::new(ORDER3.to_vec(), c).unwrap();
        let s = Surge {
            x: 2.0,
            v: 0.5,
            a: 0.0,
        };
        assert_eq!(m.reaction(s).unwrap().0, 2e5 + 1e4);
        m.set_coefficient(1, 10.0).unwrap();
        assert_eq!(m.evaluate(s).0, 2e5 + 1e4 + 80.0);
        assert!(m.set_coefficient(13, 1.0).is_err());
        assert!(m.set_coefficient(0, f64::NAN).is_err());
        assert!(m.advance(&s.motion(), 0.0).is_err());
        assert!(m.advance(&s.motion(), 0.1).is_ok());
        assert!(m.save_state().is_empty());
        assert!(m.restore_state(&[1.0]).is_err());
        assert!(m.reaction(Surge { x: f64::NAN, ..s }).is_err());
        assert!(EquivalentModel::new(ORDER3.to_vec(), vec![0.0; 12]).is_err());
    }
}
