//! The memory model `R(t) = R_qs(x) + sum_n c_n phi_n(x, v, a, z_1..z_m)` [N] as a
//! [`ForceModel`].
//!
//! State: the filter outputs `z_1..z_m` [m/s] ([`super::filters`]). `initialize(start)` sets
//! `z_k = start.v` (at rest: 0); `reaction(now)` evaluates the static part at `now.x` and the
//! remainder at `now` and the current `z`; `advance(start, h)` takes the exact filter step
//! over `h` along the fairlead path extrapolated at constant acceleration from `start` (as
//! [`Surge::extrapolate`]); the saved state is the `z`'s.

use crate::identification::memory::filters::FilterBank;
use crate::identification::memory::quasistatic::QuasiStatic;
use crate::identification::memory::terms::{check_terms, eval_monomial};
use crate::model::{check_step, ForceModel, ModelError, Reaction, Surge};

/// The memory model.
#[derive(Clone, Debug)]
pub struct MemoryModel {
    statics: Option<QuasiStatic>,
    filters: FilterBank,
    terms: Vec<Vec<u8>>,
    coefficients: Vec<f64>,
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
        Ok(MemoryModel {
            statics,
            filters,
            terms,
            coefficients,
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
        let mut vars = [0.0f64; 16];
        let m = z.len().min(13);
        vars[0] = s.x;
        vars[1] = s.v;
        vars[2] = s.a;
        vars[3..3 + m].copy_from_slice(&z[..m]);
        let vars = &vars[..3 + m];
        self.terms
            .iter()
            .zip(&self.coefficients)
            .map(|(t, c)| c * eval_monomial(t, vars))
            .sum()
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

impl ForceModel for MemoryModel {
    fn initialize(&mut self, start: Surge) -> Result<(), ModelError> {
        check_surge(start)?;
        self.z.iter_mut().for_each(|z| *z = start.v);
        Ok(())
    }

    fn reaction(&self, now: Surge) -> Result<Reaction, ModelError> {
        check_surge(now)?;
        let qs = match &self.statics {
            Some(q) => q.eval(now.x).map_err(ModelError::OutOfRange)?,
            None => 0.0,
        };
        let r = qs + self.remainder(now, &self.z);
        if r.is_finite() {
            Ok(Reaction(r))
        } else {
            Err(ModelError::OutOfRange(format!(
                "the memory model overflows at x = {}, v = {}, a = {}",
                now.x, now.v, now.a
            )))
        }
    }

    fn advance(&mut self, start: Surge, h: f64) -> Result<(), ModelError> {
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
        if state.len() != self.z.len() {
            return Err(ModelError::InvalidInput(format!(
                "the memory model has {} filter states, got {} values",
                self.z.len(),
                state.len()
            )));
        }
        if let Some(k) = state.iter().position(|v| !v.is_finite()) {
            return Err(ModelError::InvalidInput(format!(
                "filter state z{} is not finite ({})",
                k + 1,
                state[k]
            )));
        }
        self.z.copy_from_slice(state);
        Ok(())
    }
}
