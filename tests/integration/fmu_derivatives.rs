//! `fmi2GetDirectionalDerivative` of the packaged FMUs through the `fmi` crate's importer:
//! against central differences of the outputs (`fmi2SetReal` then `fmi2GetReal`) at several
//! states of a run, in every mode (equivalent with the version-1 file of `MOORING_FMU` and the
//! version-2 file of `MOORING_MEMORY_FMU`, quasi-static, lumped mass), with the acceleration
//! input and with the estimator; and the refusals.
//!
//! Difference steps `d` = 1e-4 (m, m/s, m/s2). The outputs are smooth in the inputs at these
//! states (the polynomial and the memory model's remainder are cubics, the catenary and the
//! lumped-mass fairlead segment smooth on the scale of metres), so the truncation error
//! `f''' d^2 / 6` is below 1e-8 of an entry; the rounding error is `eps |Fx| / d`, about
//! 2e-12 |Fx| per unit input. Tolerance: `1e-6 max(|analytic|, |difference|) + 1e-9 |Fx|`.

use crate::common;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use mooring_fmu::fmu::variables::{
    VR_A, VR_A_USED, VR_FX, VR_MODEL, VR_RANGE_RATIO, VR_USE_ACCELERATION, VR_V, VR_X,
};

fn import(which: common::Fmu) -> Fmi2Import {
    fmi::import::from_path::<Fmi2Import>(which.path()).expect("the FMU imports")
}

fn start(imp: &Fmi2Import, kind: i32, use_a: bool) -> InstanceCS {
    let mut inst = imp
        .instantiate_cs("derivatives", false, true)
        .expect("instantiate");
    inst.set_integer(&[VR_MODEL], &[kind]).unwrap();
    inst.set_boolean(&[VR_USE_ACCELERATION], &[i32::from(use_a)])
        .unwrap();
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    inst
}

const UNKNOWNS: [u32; 3] = [VR_FX, VR_A_USED, VR_RANGE_RATIO];
const KNOWNS: [u32; 3] = [VR_X, VR_V, VR_A];

/// The motion: a 12 m, 40 s surge oscillation on a 3 m offset.
fn inputs(t: f64) -> [f64; 3] {
    let w = 2.0 * std::f64::consts::PI / 40.0;
    [
        3.0 + 12.0 * (w * t).sin(),
        12.0 * w * (w * t).cos(),
        -12.0 * w * w * (w * t).sin(),
    ]
}

/// The worst `|analytic - difference| / tolerance` over the checked states (at most 1 passes).
fn check_run(imp: &Fmi2Import, kind: i32, use_a: bool) -> f64 {
    let mut inst = start(imp, kind, use_a);
    let h = 0.1;
    let mut worst = 0.0f64;
    let mut checked = 0;
    for k in 0..400 {
        let t = k as f64 * h;
        let now = inputs(t);
        inst.set_real(&KNOWNS, &now).unwrap();
        if k % 80 == 13 {
            let mut out = [0.0; 3];
            inst.get_real(&UNKNOWNS, &mut out).unwrap();
            let fx = out[0].abs();
            for c in 0..3 {
                let mut seed = [0.0; 3];
                seed[c] = 1.0;
                let mut an = [0.0; 3];
                inst.get_directional_derivative(&UNKNOWNS, &KNOWNS, &seed, &mut an)
                    .unwrap();
                let d = 1e-4;
                let mut probe = |delta: f64| {
                    let mut x = now;
                    x[c] += delta;
                    inst.set_real(&KNOWNS, &x).unwrap();
                    let mut o = [0.0; 3];
                    inst.get_real(&UNKNOWNS, &mut o).unwrap();
                    o
                };
                let (p, m) = (probe(d), probe(-d));
                inst.set_real(&KNOWNS, &now).unwrap();
                for r in 0..3 {
                    let fd = (p[r] - m[r]) / (2.0 * d);
                    let tol = 1e-6 * an[r].abs().max(fd.abs()) + 1e-9 * fx;
                    let ratio = (an[r] - fd).abs() / tol;
                    assert!(
                        ratio <= 1.0,
                        "model {kind}, use_a {use_a}, t = {t}: d{}/d{}: analytic {}, differences {fd}",
                        UNKNOWNS[r],
                        KNOWNS[c],
                        an[r]
                    );
                    worst = worst.max(ratio);
                }
                if c == 0 {
                    assert!(an[0] < 0.0, "restoring: dFx/dx < 0, got {}", an[0]);
                }
            }
            checked += 1;
        }
        inst.do_step(t, h, true).unwrap();
    }
    assert_eq!(checked, 5);
    worst
}

#[test]
fn matches_central_differences_in_every_mode() {
    let (v1, v2) = (import(common::Fmu::Mooring), import(common::Fmu::Memory));
    for (name, imp, kind, use_a) in [
        ("equivalent v1", &v1, 1, true),
        ("equivalent v1, estimator", &v1, 1, false),
        ("equivalent v2", &v2, 1, true),
        ("equivalent v2, estimator", &v2, 1, false),
        ("quasi_static", &v1, 3, true),
        ("lumped_mass", &v1, 2, true),
        ("lumped_mass, estimator", &v1, 2, false),
    ] {
        let worst = check_run(imp, kind, use_a);
        eprintln!("{name}: worst |analytic - difference| / tolerance {worst:.3e}");
    }
}

#[test]
fn bad_calls_are_errors() {
    let imp = import(common::Fmu::Mooring);
    let mut d = [0.0];
    // Before initialization mode.
    let inst = imp.instantiate_cs("instantiated", false, true).unwrap();
    assert!(inst
        .get_directional_derivative(&[VR_FX], &[VR_X], &[1.0], &mut d)
        .is_err());
    // An input as unknown, an output as known, a parameter, an unknown reference.
    for (u, k) in [
        (VR_X, VR_X),
        (VR_FX, VR_FX),
        (VR_FX, VR_MODEL),
        (VR_FX, 999),
        (999, VR_X),
    ] {
        let inst = start(&imp, 1, true);
        assert!(
            inst.get_directional_derivative(&[u], &[k], &[1.0], &mut d)
                .is_err(),
            "unknown {u}, known {k}"
        );
        assert!(
            inst.do_step(0.0, 0.1, true).is_err(),
            "the instance is in error"
        );
    }
    // A non-finite seed.
    let inst = start(&imp, 2, true);
    assert!(inst
        .get_directional_derivative(&[VR_FX], &[VR_X], &[f64::NAN], &mut d)
        .is_err());
    // After a terminate the outputs (and their derivatives) can still be read.
    let mut inst = start(&imp, 3, true);
    inst.terminate().unwrap();
    inst.get_directional_derivative(&[VR_FX], &[VR_X], &[1.0], &mut d)
        .unwrap();
    assert!(d[0] < 0.0);
}
