//! The Mooring model on the slave, with a small test force model.

use super::*;
use crate::fmu::variables::{VR_A, VR_A_USED, VR_COEFFICIENT0, VR_FX, VR_V, VR_X};
use crate::model::{surge_loads, ForceModel, ModelError, Reaction, VesselMotion};
use fmi2_slave::{Logger, Mode, Snapshot, Status};

pub type Instance = fmi2_slave::Instance<Mooring>;

/// A tiny model for the state machine: R = k x + c v + m a + s, where `s` integrates
/// `x` over time (a memory, so state save/restore matters). Diverges when |x| > 1e6.
pub struct TestModel {
    k: [f64; 3],
    s: f64,
}

impl ForceModel for TestModel {
    fn initialize(&mut self, _start: &VesselMotion) -> Result<(), ModelError> {
        self.s = 0.0;
        Ok(())
    }
    fn loads(&self, m: &VesselMotion, out: &mut Loads) -> Result<(), ModelError> {
        let n = surge_of(m);
        surge_loads(
            Reaction(self.k[0] * n.x + self.k[1] * n.v + self.k[2] * n.a + self.s),
            out,
        );
        Ok(())
    }
    fn advance(&mut self, start: &VesselMotion, h: f64) -> Result<(), ModelError> {
        let start = surge_of(start);
        if start.x.abs() > 1e6 {
            return Err(ModelError::Diverged {
                t: 0.0,
                reason: "test blow-up".into(),
            });
        }
        let end = start.extrapolate(h);
        self.s += 0.5 * (start.x + end.x) * h;
        Ok(())
    }
    fn save_state(&self) -> Vec<f64> {
        vec![self.s]
    }
    fn restore_state(&mut self, st: &[f64]) -> Result<(), ModelError> {
        match st {
            [s] if s.is_finite() => {
                self.s = *s;
                Ok(())
            }
            _ => Err(ModelError::InvalidInput("bad state".into())),
        }
    }
}

impl Linearized for TestModel {
    fn jacobian(&self, _: &VesselMotion) -> Result<crate::model::jacobian::Jacobian, ModelError> {
        let [k, c, m] = self.k;
        Ok(crate::model::jacobian::Jacobian::surge(0, -k, -c, -m))
    }
}

pub struct TestFactory {
    pub names: Vec<String>,
    pub starts: Vec<f64>,
}

impl ModelFactory for TestFactory {
    fn coefficient_names(&self) -> &[String] {
        &self.names
    }
    fn coefficient_starts(&self) -> &[f64] {
        &self.starts
    }
    fn identified_bounds(&self) -> Option<[f64; 3]> {
        Some([2.0, 4.0, 10.0])
    }
    fn fingerprint(&self) -> u64 {
        42
    }
    fn build(&self, kind: ModelKind, c: &[f64]) -> Result<Box<dyn Linearized>, String> {
        let k = match kind {
            ModelKind::Equivalent => [c[0], c[1], c[2]],
            ModelKind::LumpedMass => [2.0 * c[0], 0.0, 0.0],
            ModelKind::QuasiStatic => [3.0 * c[0], 0.0, 0.0],
        };
        Ok(Box::new(TestModel { k, s: 0.0 }))
    }
}

pub fn instance() -> Instance {
    Instance::new(
        Mooring::new(Box::new(TestFactory {
            names: vec!["a1".into(), "a3".into(), "a4".into()],
            starts: vec![10.0, 2.0, 0.5],
        })),
        Logger::silent(),
    )
}

fn started(kind: i32) -> Instance {
    let mut i = instance();
    assert_eq!(i.set_integer(&[VR_MODEL], &[kind]), Status::Ok);
    assert_eq!(i.setup_experiment(0.0, None), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    i
}

fn fx(i: &mut Instance) -> f64 {
    let mut o = [0.0];
    assert_eq!(i.get_real(&[VR_FX], &mut o), Status::Ok);
    o[0]
}

#[test]
fn feedthrough_and_stepping() {
    let mut i = started(1);
    assert_eq!(
        i.set_real(&[VR_X, VR_V, VR_A], &[1.0, 2.0, 4.0]),
        Status::Ok
    );
    assert_eq!(fx(&mut i), -(10.0 + 4.0 + 2.0));
    assert_eq!(i.do_step(0.0, 0.5), Status::Ok);
    assert_eq!(i.time(), 0.5);
    // s = integral of x over the step: x from 1 with v = 2, a = 4 over 0.5 s.
    let s = 0.5 * (1.0 + (1.0 + 0.5 * 2.0 + 0.125 * 4.0)) * 0.5;
    // Until new inputs are set, the fairlead is where the step left it:
    // x = 1 + 2 (0.5) + 4 (0.5^2)/2 = 2.5, v = 2 + 4 (0.5) = 4, a = 4.
    assert!((fx(&mut i) + (25.0 + 8.0 + 2.0) + s).abs() < 1e-12);
    let mut x = [0.0];
    i.get_real(&[VR_X], &mut x);
    assert_eq!(x[0], 1.0, "an input reads back as set");
    assert_eq!(i.set_real(&[VR_A], &[4.0]), Status::Ok);
    assert!((fx(&mut i) + 16.0 + s).abs() < 1e-12);
}

#[test]
fn wrong_state_calls_are_errors() {
    let mut i = instance();
    assert_eq!(i.do_step(0.0, 0.1), Status::Error);
    assert_eq!(i.mode(), Mode::Error);
    assert_eq!(i.reset(), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Error);
    i.reset();
    let mut o = [0.0];
    assert_eq!(
        i.get_real(&[VR_FX], &mut o),
        Status::Error,
        "no get before init mode"
    );
    let mut i = started(1);
    assert_eq!(
        i.set_integer(&[VR_MODEL], &[2]),
        Status::Error,
        "model is fixed"
    );
    let mut i = started(1);
    assert_eq!(i.terminate(), Status::Ok);
    assert_eq!(i.do_step(0.0, 0.1), Status::Error);
}

#[test]
fn bad_values_are_errors() {
    for (vr, v) in [
        (VR_X, f64::NAN),
        (VR_V, f64::INFINITY),
        (77, 1.0),
        (VR_FX, 1.0),
    ] {
        let mut i = started(1);
        assert_eq!(i.set_real(&[vr], &[v]), Status::Error, "vr {vr} = {v}");
    }
    for h in [0.0, -1.0, f64::NAN] {
        let mut i = started(1);
        assert_eq!(i.do_step(0.0, h), Status::Error, "h = {h}");
    }
    let mut i = started(1);
    assert_eq!(i.do_step(5.0, 0.1), Status::Error, "wrong time");
    let mut i = started(1);
    assert_eq!(i.set_integer(&[VR_MODEL], &[1]), Status::Error);
    let mut i = instance();
    assert_eq!(i.set_integer(&[VR_MODEL], &[4]), Status::Error);
    let mut i = started(1);
    assert_eq!(i.set_real(&[VR_X], &[2e6]), Status::Ok);
    assert_eq!(i.do_step(0.0, 0.1), Status::Error, "divergence");
    assert_eq!(i.mode(), Mode::Error);
    assert_eq!(i.last_step_status(), Status::Error);
}

#[test]
fn estimator_replaces_acceleration() {
    let mut i = instance();
    assert_eq!(i.set_boolean(&[VR_USE_ACCELERATION], &[false]), Status::Ok);
    i.enter_initialization_mode();
    i.exit_initialization_mode();
    i.set_real(&[VR_V, VR_A], &[1.0, 100.0]);
    let mut o = [0.0];
    i.get_real(&[VR_A_USED], &mut o);
    assert_eq!(o[0], 0.0, "first step uses 0");
    i.do_step(0.0, 0.25);
    i.set_real(&[VR_V], &[2.0]);
    i.get_real(&[VR_A_USED], &mut o);
    assert_eq!(o[0], 4.0);
}

#[test]
fn tuned_coefficient_is_used() {
    let mut i = started(1);
    i.set_real(&[VR_X], &[1.0]);
    assert_eq!(fx(&mut i), -10.0);
    i.set_real(&[VR_COEFFICIENT0], &[20.0]);
    i.do_step(0.0, 0.1);
    i.set_real(&[VR_X], &[0.0]);
    let s = 0.1 * (1.0 + 0.5 * 0.0); // x constant 1 over the step (v = a = 0)
    assert!((fx(&mut i) + s).abs() < 1e-12);
    i.set_real(&[VR_X], &[1.0]);
    assert!((fx(&mut i) + 20.0 + s).abs() < 1e-12);
}

#[test]
fn snapshot_restores_and_reset_restores_starts() {
    let mut i = started(2);
    i.set_real(&[VR_X, VR_V], &[1.0, 0.5]);
    i.do_step(0.0, 0.1);
    let snap = i.snapshot().unwrap();
    i.do_step(0.1, 0.1);
    let after = fx(&mut i);
    assert_eq!(i.restore(&snap), Status::Ok);
    assert_eq!(i.time(), 0.1);
    i.do_step(0.1, 0.1);
    assert_eq!(fx(&mut i).to_bits(), after.to_bits());
    i.set_real(&[VR_COEFFICIENT0], &[99.0]);
    i.reset();
    assert_eq!(i.mode(), Mode::Instantiated);
    i.enter_initialization_mode();
    let mut o = [0.0; 2];
    i.get_real(&[VR_COEFFICIENT0, VR_X], &mut o);
    assert_eq!(o, [10.0, 0.0]);
    let mut k = [0];
    i.get_integer(&[VR_MODEL], &mut k);
    assert_eq!(k, [1]);
}

#[test]
fn run_state_round_trips_through_bytes() {
    let mut i = started(2);
    i.set_real(&[VR_X, VR_V, VR_A], &[1.0, 0.5, -0.25]);
    i.do_step(0.0, 0.1);
    let snap = i.snapshot().unwrap();
    assert!(snap.model.run.held.is_some() && snap.model.model.is_some());
    let back = Snapshot::<Saved>::from_bytes(&snap.to_bytes(), 42).unwrap();
    assert_eq!(back, snap);
    let mut i = instance();
    assert_eq!(i.restore(&back), Status::Ok);
    assert_eq!(i.mode(), Mode::StepComplete);
    assert!(Snapshot::<Saved>::from_bytes(&snap.to_bytes(), 41).is_err());
    let mut fewer = snap.clone();
    fewer.model.run.coefficients.pop();
    assert_eq!(
        i.restore(&fewer),
        Status::Error,
        "another number of coefficients"
    );
}

#[test]
fn range_ratio_and_one_warning_per_excursion() {
    use crate::fmu::variables::VR_RANGE_RATIO;
    // TestFactory's identified bounds: |x| <= 2, |v| <= 4, |a| <= 10.
    let mut i = started(1);
    let ratio = |i: &mut Instance| {
        let mut o = [0.0];
        assert_eq!(i.get_real(&[VR_RANGE_RATIO], &mut o), Status::Ok);
        o[0]
    };
    let warned = |i: &mut Instance| i.snapshot().unwrap().model.run.range_warned;
    i.set_real(&[VR_X, VR_V, VR_A], &[1.0, -1.0, 2.0]);
    assert_eq!(ratio(&mut i), 0.5);
    let mut o = started(1);
    assert_eq!(
        o.set_real(&[VR_RANGE_RATIO], &[1.0]),
        Status::Error,
        "an output"
    );
    let mut t = 0.0;
    let mut step = |i: &mut Instance, x: f64, v: f64| {
        i.set_real(&[VR_X, VR_V, VR_A], &[x, v, 0.0]);
        assert_eq!(i.do_step(t, 0.1), Status::Ok);
        t += 0.1;
    };
    step(&mut i, 2.1, 0.0); // 1.05: outside, but within the 10% margin
    assert!(!warned(&mut i));
    step(&mut i, 0.0, -4.8); // 1.2: warned
    assert!(warned(&mut i));
    step(&mut i, 3.0, 0.0); // still the same excursion
    assert!(warned(&mut i));
    step(&mut i, 2.1, 0.0); // 1.05: not back inside, still armed off
    assert!(warned(&mut i));
    step(&mut i, 1.9, 0.0); // back inside: re-armed
    assert!(!warned(&mut i));
    i.set_real(&[VR_X, VR_V, VR_A], &[0.0, 0.0, 25.0]);
    assert_eq!(ratio(&mut i), 2.5);
    // Beyond RANGE_LIMIT_RATIO (2): the equivalent model's force is refused, and so is a step
    // that would end there; the ratio itself is still reported.
    let mut f = [0.0];
    assert_eq!(i.get_real(&[VR_FX], &mut f), Status::Error);
    assert_eq!(i.reset(), Status::Ok);
    let mut i = started(1);
    i.set_real(&[VR_X, VR_V, VR_A], &[3.9, 1.0, 0.0]);
    assert_eq!(
        i.get_real(&[VR_FX], &mut f),
        Status::Ok,
        "1.95: extrapolated"
    );
    assert_eq!(i.do_step(0.0, 0.2), Status::Error, "ends at x = 4.1: 2.05");
    // Other models: the ratio is reported, no warning (they hold at any offset).
    let mut q = started(3);
    q.set_real(&[VR_X], &[5.0]);
    assert_eq!(ratio(&mut q), 2.5);
    assert_eq!(q.do_step(0.0, 0.1), Status::Ok);
    assert!(!warned(&mut q));
}

/// `fmi2GetDirectionalDerivative` against central differences of the outputs through
/// `fmi2SetReal`/`fmi2GetReal` (the test model is linear in the inputs, so the differences are
/// exact up to rounding, 1e-12 relative), with the acceleration input and with the estimator
/// (`a_used` from `v`: `d Fx / d v` gains `dFx/da_used / (t - t_prev)`).
#[test]
fn directional_derivative_matches_differences_of_the_outputs() {
    use crate::fmu::variables::VR_USE_ACCELERATION;
    for use_a in [true, false] {
        let mut i = instance();
        assert_eq!(i.set_boolean(&[VR_USE_ACCELERATION], &[use_a]), Status::Ok);
        assert_eq!(i.setup_experiment(0.0, None), Status::Ok);
        assert_eq!(i.enter_initialization_mode(), Status::Ok);
        let (u, k) = ([VR_FX, VR_A_USED], [VR_X, VR_V, VR_A]);
        let mut out = [0.0; 2];
        assert_eq!(
            i.directional_derivative(&u, &k, &[1.0, 0.0, 0.0], &mut out),
            Status::Ok
        );
        assert_eq!(out, [-10.0, 0.0], "in initialization mode");
        assert_eq!(i.exit_initialization_mode(), Status::Ok);
        let mut t = 0.0;
        for step in 0..3 {
            let inputs = [0.3 * step as f64, 1.0 - 0.2 * step as f64, 0.7];
            assert_eq!(i.set_real(&k, &inputs), Status::Ok);
            for (c, _) in k.iter().enumerate() {
                let mut seed = [0.0; 3];
                seed[c] = 1.0;
                assert_eq!(
                    i.directional_derivative(&u, &k, &seed, &mut out),
                    Status::Ok
                );
                let d = 1e-3;
                let mut probe = |delta: f64| {
                    let mut x = inputs;
                    x[c] += delta;
                    assert_eq!(i.set_real(&k, &x), Status::Ok);
                    let mut o = [0.0; 2];
                    assert_eq!(i.get_real(&u, &mut o), Status::Ok);
                    o
                };
                let (p, m) = (probe(d), probe(-d));
                for r in 0..2 {
                    let fd = (p[r] - m[r]) / (2.0 * d);
                    assert!(
                        (out[r] - fd).abs() <= 1e-9 * fd.abs().max(1.0),
                        "use_a {use_a} step {step} d{}/d{}: {} vs {fd}",
                        u[r],
                        k[c],
                        out[r]
                    );
                }
                assert_eq!(i.set_real(&k, &inputs), Status::Ok);
            }
            if !use_a && step > 0 {
                let mut o = [0.0; 2];
                assert_eq!(
                    i.directional_derivative(&u, &k, &[0.0, 1.0, 0.0], &mut o),
                    Status::Ok
                );
                assert_eq!(o[1], 1.0 / 0.5, "d a_used / d v = 1 / h");
            }
            assert_eq!(i.do_step(t, 0.5), Status::Ok);
            t += 0.5;
        }
        // Refusals: an input as unknown, an output as known; the instance moves to error.
        let mut o = [0.0];
        assert_eq!(
            i.directional_derivative(&[VR_X], &[VR_X], &[1.0], &mut o),
            Status::Error
        );
        assert_eq!(i.do_step(t, 0.5), Status::Error, "in error");
        let mut i = started(1);
        assert_eq!(
            i.directional_derivative(&[VR_FX], &[VR_FX], &[1.0], &mut o),
            Status::Error
        );
    }
}
