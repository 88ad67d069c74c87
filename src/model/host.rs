//! The host loop, written once: drive a [`ForceModel`] through sampled vessel motions as an
//! FMI importer (or `mooring simulate`, `mooring predict`, the identification run) does.
//!
//! With samples `q_0 .. q_{n-1}` ([`VesselMotion`]s) at times `t_0 < .. < t_{n-1}` [s]:
//! 1. `initialize(q_0)`;
//! 2. for each `i`: `L_i = loads(q_i)` (written into one [`Loads`] the loop owns and reuses),
//!    handed to the observer with the model, then, unless `i` is the last sample, the advance
//!    over `h_i = t_{i+1} - t_i` starting from `q_i`.
//!
//! The advance is the caller's choice: [`ForceModel::advance`] (constant-acceleration
//! extrapolation of `q_i` through the interval, [`VesselMotion::extrapolate`], what a host
//! that only knows the samples does; [`run_samples`], [`run_motion`]) or a model-specific one
//! that follows the exact imposed path (the lumped-mass record of
//! [`crate::physics::lumped::simulate`]).
//!
//! A surge-only host ([`run_samples`]) gives [`Surge`] samples: `q_i = VesselMotion::surge(x,
//! v, a)` and `R_i = -Fx_i`, bit for bit the surge model's numbers.

use crate::model::{ForceModel, Loads, ModelError, Surge, VesselMotion};
use std::fmt;

/// Where the host loop stopped, and why.
#[derive(Clone, Debug, PartialEq)]
pub enum HostError {
    /// `initialize` at the first sample failed.
    Initialize(ModelError),
    /// `loads` at sample `i` (0-based) failed.
    Reaction { i: usize, error: ModelError },
    /// The advance from sample `i` (0-based) to sample `i + 1` failed.
    Advance { i: usize, error: ModelError },
    /// There are no samples.
    NoSamples,
}

impl HostError {
    /// The model's error (an empty sample set is an invalid input).
    pub fn into_model_error(self) -> ModelError {
        match self {
            HostError::Initialize(e)
            | HostError::Reaction { error: e, .. }
            | HostError::Advance { error: e, .. } => e,
            HostError::NoSamples => ModelError::InvalidInput("there are no samples".into()),
        }
    }
}

impl fmt::Display for HostError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            HostError::Initialize(e) => write!(f, "at the first sample: {e}"),
            HostError::Reaction { i, error } => write!(f, "at sample {}: {error}", i + 1),
            HostError::Advance { i, error } => {
                write!(f, "advancing from sample {}: {error}", i + 1)
            }
            HostError::NoSamples => f.write_str("there are no samples"),
        }
    }
}

impl std::error::Error for HostError {}

/// The advance of a host loop: `(model, i, h)` moves the model from sample `i` over `h` [s].
pub type Advance<'a, M> = dyn FnMut(&mut M, usize, f64) -> Result<(), ModelError> + 'a;

/// What the host loop reports at each sample: `(model, i, q_i, L_i)`, after the loads and
/// before the advance.
pub type Observer<'a, M> = dyn FnMut(&M, usize, &VesselMotion, &Loads) + 'a;

/// The host loop of the module docs over the times `t` [s] and the motions `sample(i)`.
/// `progress(fraction)` is called at the start, now and then, and at the end.
pub fn drive<M: ForceModel + ?Sized>(
    model: &mut M,
    t: &[f64],
    sample: &dyn Fn(usize) -> VesselMotion,
    advance: &mut Advance<'_, M>,
    observe: &mut Observer<'_, M>,
    progress: &dyn Fn(f64),
) -> Result<(), HostError> {
    let n = t.len();
    if n == 0 {
        return Err(HostError::NoSamples);
    }
    model
        .initialize(&sample(0))
        .map_err(HostError::Initialize)?;
    let mut loads = Loads::default();
    let every = (n / 200).max(1);
    progress(0.0);
    for i in 0..n {
        let now = sample(i);
        model
            .loads(&now, &mut loads)
            .map_err(|error| HostError::Reaction { i, error })?;
        observe(model, i, &now, &loads);
        if i + 1 < n {
            advance(model, i, t[i + 1] - t[i]).map_err(|error| HostError::Advance { i, error })?;
        }
        if i % every == 0 {
            progress((i + 1) as f64 / n as f64);
        }
    }
    progress(1.0);
    Ok(())
}

/// [`drive`] with the extrapolating advance ([`ForceModel::advance`] from `samples[i]`), as a
/// host that only knows the samples does. Calls `observe(i, L_i)` at each sample.
pub fn run_motion(
    model: &mut dyn ForceModel,
    t: &[f64],
    samples: &[VesselMotion],
    observe: &mut dyn FnMut(usize, &Loads),
    progress: &dyn Fn(f64),
) -> Result<(), HostError> {
    let n = samples.len();
    if t.len() != n {
        return Err(HostError::Initialize(ModelError::InvalidInput(format!(
            "{} times but {n} samples",
            t.len()
        ))));
    }
    drive(
        model,
        t,
        &|i| samples[i],
        &mut |m, i, h| m.advance(&samples[i], h),
        &mut |_, i, _, l| observe(i, l),
        progress,
    )
}

/// [`run_motion`] for a surge-only host: the samples are [`Surge`]s (`y = psi = 0`); returns
/// `R_i = -Fx_i` [N].
pub fn run_samples(
    model: &mut dyn ForceModel,
    t: &[f64],
    samples: &[Surge],
    progress: &dyn Fn(f64),
) -> Result<Vec<f64>, ModelError> {
    let n = samples.len();
    if t.len() != n || n == 0 {
        return Err(ModelError::InvalidInput(format!(
            "{} times but {n} samples",
            t.len()
        )));
    }
    let motions: Vec<VesselMotion> = samples.iter().map(Surge::motion).collect();
    let mut out = Vec::with_capacity(n);
    run_motion(model, t, &motions, &mut |_, l| out.push(-l.fx), progress)
        .map_err(HostError::into_model_error)?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Reaction;

    /// A model that integrates `x` (its state) and reports it as the reaction, recording the
    /// calls it gets.
    #[derive(Default)]
    struct Probe {
        state: f64,
        calls: Vec<String>,
        fail_advance_at: Option<usize>,
    }

    impl ForceModel for Probe {
        fn initialize(&mut self, start: &VesselMotion) -> Result<(), ModelError> {
            self.state = start.pose.x;
            self.calls.push(format!("init {}", start.pose.x));
            Ok(())
        }
        fn loads(&self, now: &VesselMotion, out: &mut Loads) -> Result<(), ModelError> {
            crate::model::surge_loads(Reaction(self.state + now.rate.vx), out);
            Ok(())
        }
        fn advance(&mut self, start: &VesselMotion, h: f64) -> Result<(), ModelError> {
            if self.fail_advance_at == Some(self.calls.len()) {
                return Err(ModelError::InvalidInput("refused".into()));
            }
            self.state = start.extrapolate(h).pose.x;
            self.calls.push(format!("advance {} {h}", start.pose.x));
            Ok(())
        }
        fn save_state(&self) -> Vec<f64> {
            vec![self.state]
        }
        fn restore_state(&mut self, state: &[f64]) -> Result<(), ModelError> {
            self.state = state[0];
            Ok(())
        }
    }

    fn q(x: f64, v: f64) -> Surge {
        Surge { x, v, a: 0.0 }
    }

    #[test]
    fn initialize_then_reaction_and_advance_per_sample() {
        let mut m = Probe::default();
        let t = [0.0, 0.5, 1.5];
        let s = [q(1.0, 2.0), q(2.0, 2.0), q(4.0, 0.0)];
        let r = run_samples(&mut m, &t, &s, &|_| {}).unwrap();
        assert_eq!(m.calls, ["init 1", "advance 1 0.5", "advance 2 1"]);
        // R_i = state (the previous sample extrapolated) + v_i.
        assert_eq!(r, vec![1.0 + 2.0, 2.0 + 2.0, 4.0]);
    }

    #[test]
    fn errors_say_where() {
        let mut m = Probe {
            fail_advance_at: Some(2),
            ..Probe::default()
        };
        let t = [0.0, 1.0, 2.0];
        let s = [q(0.0, 1.0); 3];
        let e = drive(
            &mut m,
            &t,
            &|i| s[i].motion(),
            &mut |m, i, h| m.advance(&s[i].motion(), h),
            &mut |_, _, _, _| {},
            &|_| {},
        )
        .unwrap_err();
        assert!(matches!(e, HostError::Advance { i: 1, .. }), "{e:?}");
        assert!(e.to_string().starts_with("advancing from sample 2"), "{e}");
        assert_eq!(
            drive(
                &mut m,
                &[],
                &|i| s[i].motion(),
                &mut |m, i, h| m.advance(&s[i].motion(), h),
                &mut |_, _, _, _| {},
                &|_| {}
            ),
            Err(HostError::NoSamples)
        );
        assert!(run_samples(&mut m, &t[..2], &s, &|_| {}).is_err());
    }
}
