//! The memory model `R(t) = R_qs(x) + sum_n c_n phi_n(x, v, a, z_1..z_m)` [N] as a
//! [`ForceModel`].
//!
//! State: the filter outputs `z_1..z_m` [m/s] ([`super::filters`]). `initialize(start)` sets
//! `z_k = start.v` (at rest: 0); `reaction(now)` evaluates the static part at `now.x` and the
//! remainder at `now` and the current `z`; `advance(start, h)` takes the exact filter step
//! over `h` along the fairlead path extrapolated at constant acceleration from `start` (as
//! [`Surge::extrapolate`]); the saved state is the `z`'s.

use crate::identification::memory::filters::{restore_states, FilterBank};
use crate::identification::memory::quasistatic::QuasiStatic;
use crate::identification::memory::terms::{check_terms, Monomials, MONOMIAL_VARIABLES};
use crate::model::{
    check_step, surge_loads, surge_only, ForceModel, Loads, ModelError, Reaction, Surge,
    VesselMotion,
};

/// `x` [m], `v` [m/s], `a` [m/s2] of `N` points by lanes: `s[0][l]`, `s[1][l]`, `s[2][l]`
/// those of point `l`.
pub type SurgeLanes<const N: usize> = [[f64; N]; 3];

/// The variables `x, v, a, z_1..z_m` of `N` points, by variable then point (as
/// [`Monomials::eval`] reads them): `s` holds `x`, `v`, `a` by lanes ([`SurgeLanes`]).
#[inline(always)]
fn variables<const N: usize>(s: &SurgeLanes<N>, z: &[&[f64]; N]) -> [[f64; N]; MONOMIAL_VARIABLES] {
    let mut vars = [[0.0f64; N]; MONOMIAL_VARIABLES];
    [vars[0], vars[1], vars[2]] = *s;
    for l in 0..N {
        for (k, &zk) in z[l].iter().take(MONOMIAL_VARIABLES - 3).enumerate() {
            vars[3 + k][l] = zk;
        }
    }
    vars
}

/// The model's name in refusals.
const WHAT: &str = "memory model";

/// The memory model.
#[derive(Clone, Debug)]
pub struct MemoryModel {
    statics: Option<QuasiStatic>,
    filters: FilterBank,
    terms: Vec<Vec<u8>>,
    coefficients: Vec<f64>,
    /// The terms compiled for evaluation ([`Monomials`]: bit-identical to
    /// [`crate::identification::memory::terms::eval_monomial`]'s products and their sum).
    program: Monomials,
    z: Vec<f64>,
}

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

impl MemoryModel {
    /// A model from its parts: the terms are exponent tuples over `x, v, a, z_1..z_m` with
    /// `m = filters.len()`, one finite coefficient each.
    pub fn new(
        statics: Option<QuasiStatic>,
        filters: FilterBank,
        terms: Vec<Vec<u8>>,
        coefficients: Vec<f64>,
    ) -> Result<MemoryModel, String> {
        check_terms(&terms, filters.len())?;
        if terms.len() != coefficients.len() {
            return Err(format!(
                "{} terms but {} coefficients",
                terms.len(),
                coefficients.len()
            ));
        }
        if let Some(n) = coefficients.iter().position(|c| !c.is_finite()) {
            return Err(format!("coefficient {} is not finite", n + 1));
        }
        let m = filters.len();
        let program = Monomials::new(&terms)?;
        Ok(MemoryModel {
            statics,
            filters,
            terms,
            coefficients,
            program,
            z: vec![0.0; m],
        })
    }

    /// The same model (static part, filters, terms) with other coefficients, at rest (`z = 0`):
    /// the FMU's tunable coefficients.
    pub fn with_coefficients(&self, coefficients: Vec<f64>) -> Result<MemoryModel, String> {
        MemoryModel::new(
            self.statics.clone(),
            self.filters.clone(),
            self.terms.clone(),
            coefficients,
        )
    }

    /// The remainder `sum_n c_n phi_n` [N] at `s` with filter states `z`.
    pub fn remainder(&self, s: Surge, z: &[f64]) -> f64 {
        self.remainder_lanes(&[[s.x], [s.v], [s.a]], &[z])[0]
    }

    /// [`MemoryModel::remainder`] at `N` points at once (lane `l` of `s` with the states
    /// `z[l]`), each bit-identical to its own evaluation ([`Monomials::eval`]).
    #[inline(always)]
    pub fn remainder_lanes<const N: usize>(&self, s: &SurgeLanes<N>, z: &[&[f64]; N]) -> [f64; N] {
        self.program.eval(&variables(s, z), &self.coefficients)
    }

    /// `(this model's remainder, the remainder of the same terms with the coefficients
    /// `other`)` at `N` points at once, the term products computed once; each bit-identical
    /// to its own [`MemoryModel::remainder_lanes`].
    #[inline(always)]
    pub fn remainder_pair_lanes<const N: usize>(
        &self,
        other: &[f64],
        s: &SurgeLanes<N>,
        z: &[&[f64]; N],
    ) -> ([f64; N], [f64; N]) {
        self.program
            .eval_pair(&variables(s, z), &self.coefficients, other)
    }

    /// The static part, when the model has one.
    pub fn statics(&self) -> Option<&QuasiStatic> {
        self.statics.as_ref()
    }

    /// The filter bank.
    pub fn filters(&self) -> &FilterBank {
        &self.filters
    }

    /// The terms.
    pub fn terms(&self) -> &[Vec<u8>] {
        &self.terms
    }

    /// The coefficients.
    pub fn coefficients(&self) -> &[f64] {
        &self.coefficients
    }

    /// The filter states `z_1..z_m` [m/s] now.
    pub fn filter_states(&self) -> &[f64] {
        &self.z
    }
}

/// Surge-only ([`surge_only`]: a sway or yaw component is refused): `Fx = -R`,
/// `Fy = Fz = Mz = 0`, no tensions ([`crate::model::loads`]).
impl ForceModel for MemoryModel {
    fn initialize(&mut self, start: &VesselMotion) -> Result<(), ModelError> {
        let start = surge_only(WHAT, start)?;
        check_surge(start)?;
        self.z.iter_mut().for_each(|z| *z = start.v);
        Ok(())
    }

    fn loads(&self, now: &VesselMotion, out: &mut Loads) -> Result<(), ModelError> {
        let now = surge_only(WHAT, now)?;
        check_surge(now)?;
        let qs = match &self.statics {
            Some(q) => q.eval(now.x).map_err(ModelError::OutOfRange)?,
            None => 0.0,
        };
        let r = qs + self.remainder(now, &self.z);
        if r.is_finite() {
            surge_loads(Reaction(r), out);
            Ok(())
        } else {
            Err(ModelError::OutOfRange(format!(
                "the memory model overflows at x = {}, v = {}, a = {}",
                now.x, now.v, now.a
            )))
        }
    }

    fn advance(&mut self, start: &VesselMotion, h: f64) -> Result<(), ModelError> {
        let start = surge_only(WHAT, start)?;
        check_surge(start)?;
        check_step(h)?;
        let mut z = self.z.clone();
        self.filters.step(&mut z, start.v, start.a, h);
        if let Some(k) = z.iter().position(|v| !v.is_finite()) {
            return Err(ModelError::Diverged {
                t: f64::NAN,
                reason: format!("filter state z{} became non-finite", k + 1),
            });
        }
        self.z = z;
        Ok(())
    }

    fn save_state(&self) -> Vec<f64> {
        self.z.clone()
    }

    fn restore_state(&mut self, state: &[f64]) -> Result<(), ModelError> {
        restore_states(WHAT, &mut self.z, state)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::identification::memory::terms::{default_terms, eval_monomial};

    /// The remainder is `sum c_n eval_monomial(t_n, vars)` to the last bit.
    #[test]
    fn remainder_is_bit_identical_to_the_monomials() {
        let terms = default_terms(2, true);
        let c: Vec<f64> = (0..terms.len())
            .map(|n| 1.0e4 / (1.0 + n as f64) * if n % 3 == 0 { -1.0 } else { 1.0 })
            .collect();
        let m = MemoryModel::new(
            None,
            FilterBank::new(vec![1.0, 6.0]).unwrap(),
            terms.clone(),
            c.clone(),
        )
        .unwrap();
        for k in 0..200 {
            let q = k as f64 * 0.37;
            let s = Surge {
                x: 20.0 * q.sin(),
                v: 1.3 * (1.7 * q).cos(),
                a: -0.4 * (2.3 * q).sin(),
            };
            let z = [0.9 * (0.5 * q).cos(), -0.2 * q.sin()];
            let vars = [s.x, s.v, s.a, z[0], z[1]];
            let direct: f64 = terms
                .iter()
                .zip(&c)
                .map(|(t, c)| c * eval_monomial(t, &vars))
                .sum();
            assert_eq!(m.remainder(s, &z).to_bits(), direct.to_bits());
        }
    }
}
