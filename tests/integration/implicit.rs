//! The implicit integrator of the lumped-mass lines (`simulation.integrator =
//! {"implicit": {...}}`, src/physics/implicit_step.rs): at rest, energy, accuracy against the
//! 160-segment explicit reference, a step Newton cannot converge, state round trip and the
//! file field. Run with `cargo test --release --test integration implicit:: -- --nocapture`
//! to see the measured numbers.
use super::lumped::{
    continue_identically, last_minus_first_tenth, load, released_energy, std_dev, still,
    without_dissipation, Excitation,
};

use mooring_fmu::io::config::{ImplicitSettings, Integrator, SystemConfig};
use mooring_fmu::model::{ForceModel, ModelError, Surge, SurgeReaction};
use mooring_fmu::physics::lumped::LumpedMass;
use mooring_fmu::physics::statics::StaticSystem;

/// `cfg` with the implicit integrator at step `dt` [s] and spectral radius `rho_inf`.
fn implicit(mut cfg: SystemConfig, dt: f64, rho_inf: f64) -> SystemConfig {
    cfg.simulation.dt = Some(dt);
    cfg.simulation.integrator = Integrator::Implicit(ImplicitSettings {
        rho_inf,
        ..ImplicitSettings::default()
    });
    cfg
}

/// Held still for 60 s at 0.05 s steps, the fairlead force stays within 1e-5 of itself and
/// equals the explicit model's within 1e-5 (the same discrete static start), and the
/// horizontal force the catenary's within 1% (as the explicit model is tested, `lumped::`).
/// The bound is 1e-5, not the explicit model's 1e-6: Newton stops at a nodal force residual
/// of 1e-6 of the largest segment force (the default tolerance), and the nodes settle
/// within that band (measured: 4.0e-6 on the slack system, less on the others).
#[test]
fn held_still_matches_catenary() {
    for name in ["slack", "moderate", "taut"] {
        let st = StaticSystem::new(&load(name));
        for x0 in [0.0, 15.0] {
            let mut m = LumpedMass::new(&implicit(load(name), 0.05, 0.5)).unwrap();
            let mut e = LumpedMass::new(&load(name)).unwrap();
            m.initialize(&still(x0).motion()).unwrap();
            e.initialize(&still(x0).motion()).unwrap();
            let f0 = m.fairlead_forces();
            let mut worst: f64 = 0.0;
            for _ in 0..60 {
                m.advance(&still(x0).motion(), 1.0).unwrap();
                for (f, g) in m.fairlead_forces().iter().zip(&f0) {
                    worst = worst.max((f - g).norm() / g.norm());
                }
            }
            e.advance(&still(x0).motion(), 60.0).unwrap();
            for (i, (f, g)) in m
                .fairlead_forces()
                .iter()
                .zip(e.fairlead_forces())
                .enumerate()
            {
                let vs_explicit = (f - g).norm() / g.norm();
                let dh = f[0] / st.line_state(i, x0).unwrap().force[0] - 1.0;
                println!(
                    "{name} x0 = {x0:4} line {i}: moved {worst:.1e}, vs explicit {vs_explicit:.1e}, \
                     H vs catenary {:+.3}%",
                    100.0 * dh
                );
                assert!(worst < 1e-5, "{name} x0 = {x0}: force moved by {worst:e}");
                assert!(vs_explicit < 1e-5, "{name} x0 = {x0}: {vs_explicit:e}");
                assert!(dh.abs() < 0.01, "{name} x0 = {x0} line {i}: H off by {dh}");
            }
        }
    }
}

/// The taut system (no seabed contact, no slack segment) without dissipation (drag, internal
/// and seabed damping, added mass zero, as `lumped::energy_is_conserved_without_dissipation`)
/// perturbed by one period of a 1 m, 10 s fairlead motion and then held for 100 s, at 0.05 s
/// steps (6x the explicit scheme's stable step): the energy `1/2 v^T M v + U` relative to the
/// perturbation's, returned as (mean of the last 10 s - mean of the first 10 s, largest rise
/// above the value at release).
fn energy_change(rho_inf: f64) -> (f64, f64) {
    let cfg = implicit(without_dissipation(load("taut")), 0.05, rho_inf);
    let (e0, excess, series) = released_energy(&cfg);
    let change = last_minus_first_tenth(&series) / excess;
    let rise = series.iter().map(|e| e - e0).fold(f64::MIN, f64::max) / excess;
    println!(
        "taut, rho_inf {rho_inf}, 0.05 s: perturbation {excess:.0} J, change over 100 s \
         {:+.4}%, largest rise above release {:+.4}%",
        100.0 * change,
        100.0 * rise
    );
    (change, rise)
}

/// Energy: at `rho_inf = 1` (the trapezoidal rule, no numerical damping) the perturbation's
/// energy is kept within the bound below; at `rho_inf = 0.5` and 0 it decays (the scheme's
/// numerical damping of the modes the 0.05 s step does not resolve) and never rises above
/// its value at release. Bounds from the measured values (printed; see docs/performance.md,
/// "The implicit integrator").
#[test]
fn energy_is_kept_or_numerically_damped_never_gained() {
    let (change, rise) = energy_change(1.0);
    assert!(
        change.abs() < 0.01 && rise < 0.01,
        "rho_inf 1: {change} {rise}"
    );
    let mut last = change;
    for rho in [0.5, 0.0] {
        let (change, rise) = energy_change(rho);
        assert!(rise <= 1e-3, "rho_inf {rho}: energy rose by {rise}");
        assert!(
            change < 0.0,
            "rho_inf {rho}: no numerical damping ({change})"
        );
        assert!(
            change <= last,
            "rho_inf {rho}: less damping than a larger rho_inf"
        );
        last = change;
    }
}

/// The error of R against the explicit 160-segment reference on the shortened run of
/// `lumped::accuracy_is_not_worse` (120 s, RMS over [20, 120] s every 0.5 s, relative to the
/// reference's std(R)), for the implicit integrator at 20 and 40 segments, `rho_inf = 0.5`,
/// at 0.01 and 0.05 s steps. Bounded by the measured values plus 1% (measured with the
/// segment law of MoorDyn; with the earlier law 2.548 / 3.171 / 1.638 / 2.017%); the
/// explicit scheme's errors on this run are 2.43% / 1.43% (`lumped::NOW_20`, `NOW_40`): the
/// implicit scheme is less accurate at both steps (the finding, docs/performance.md).
#[test]
fn error_against_the_explicit_160_segment_reference() {
    let ex = Excitation {
        a_sd: 20.0,
        t_sd: 100.0,
        ramp: 10.0,
    };
    let run = |cfg: SystemConfig| -> Vec<f64> {
        let mut m = LumpedMass::new(&cfg).unwrap();
        let mut r = Vec::new();
        for k in 0..240 {
            let t0 = 0.5 * k as f64;
            m.advance_with(0.5, &|s| ex.at(t0 + s)).unwrap();
            if t0 + 0.5 >= 20.0 {
                r.push(m.reaction(ex.at(t0 + 0.5)).unwrap().newtons());
            }
        }
        r
    };
    let reference = run(load("slack").with_segments(160));
    let sd = std_dev(&reference);
    let measured = [
        (20, 0.01, MEASURED_20_001),
        (20, 0.05, MEASURED_20_005),
        (40, 0.01, MEASURED_40_001),
        (40, 0.05, MEASURED_40_005),
    ];
    for (n, dt, bound) in measured {
        let r = run(implicit(load("slack").with_segments(n), dt, 0.5));
        let rms = (r
            .iter()
            .zip(&reference)
            .map(|(a, b)| (a - b).powi(2))
            .sum::<f64>()
            / r.len() as f64)
            .sqrt()
            / sd;
        println!(
            "implicit, {n} segments, dt {dt} s: error against 160 segments {:.4}%",
            100.0 * rms
        );
        assert!(
            rms <= 1.01 * bound,
            "{n} segments, dt {dt}: {rms} > {bound}"
        );
    }
}
/// Measured by [`error_against_the_explicit_160_segment_reference`] (relative to std(R)).
const MEASURED_20_001: f64 = 0.025771;
const MEASURED_20_005: f64 = 0.028250;
const MEASURED_40_001: f64 = 0.014728;
const MEASURED_40_005: f64 = 0.018497;

/// A step Newton cannot converge (one iteration allowed, a tolerance no single iteration
/// meets under a moving fairlead, even after four cuts) is refused as a divergence, the state
/// put back as it was at the start of the call; the model refuses to go on until restored.
#[test]
fn non_converging_step_is_refused_and_rolled_back() {
    let mut cfg = implicit(load("slack"), 0.05, 0.5);
    if let Integrator::Implicit(s) = &mut cfg.simulation.integrator {
        s.max_iterations = 1;
        s.tolerance = 1e-12;
    }
    let mut m = LumpedMass::new(&cfg).unwrap();
    m.advance(&still(0.0).motion(), 1.0).unwrap();
    let before = m.save_state();
    let moving = Surge {
        x: 0.0,
        v: 2.0,
        a: 0.0,
    };
    let e = m.advance(&moving.motion(), 0.05).unwrap_err();
    println!("{e}");
    match &e {
        ModelError::Diverged { reason, .. } => {
            assert!(reason.contains("Newton did not converge"), "{reason}")
        }
        other => panic!("{other}"),
    }
    assert_eq!(m.save_state(), before, "the failed call changed the state");
    assert!(m.reaction(still(0.0)).is_err());
    m.restore_state(&before).unwrap();
    m.advance(&still(0.0).motion(), 0.5).unwrap();
    assert!(m.reaction(still(0.0)).unwrap().newtons().is_finite());
}

/// save_state / restore_state continue bit-identically (the accelerations are part of the
/// state); an explicit model's state is refused by an implicit one and the other way round.
#[test]
fn state_round_trip_is_bit_identical() {
    let cfg = implicit(load("slack"), 0.02, 0.5);
    let ex = Excitation {
        a_sd: 20.0,
        t_sd: 100.0,
        ramp: 10.0,
    };
    let mut a = LumpedMass::new(&cfg).unwrap();
    a.advance_with(30.0, &|s| ex.at(s)).unwrap();
    let saved = a.save_state();
    let mut b = LumpedMass::new(&cfg).unwrap();
    b.restore_state(&saved).unwrap();
    continue_identically(&mut a, &mut b, &ex, 0.05, 100);
    let explicit = LumpedMass::new(&load("slack")).unwrap().save_state();
    assert!(b.restore_state(&explicit).is_err());
    assert!(LumpedMass::new(&load("slack"))
        .unwrap()
        .restore_state(&saved)
        .is_err());
}

/// The file field: absent or `"explicit"` is the explicit scheme; `{"implicit": {}}` takes
/// the documented defaults and needs `dt`; out-of-range settings name the field.
#[test]
fn integrator_field_parses_and_is_checked() {
    let base = std::fs::read_to_string(format!(
        "{}/examples/slack.json",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    let with = |sim: &str| base.replacen('{', &format!("{{\"simulation\": {sim},"), 1);
    let c = SystemConfig::from_json_str(&with(r#"{"integrator": "explicit"}"#), None).unwrap();
    assert_eq!(c.simulation.integrator, Integrator::Explicit);
    assert_eq!(c, load("slack"));
    let c = SystemConfig::from_json_str(
        &with(r#"{"dt": 0.05, "integrator": {"implicit": {}}}"#),
        None,
    )
    .unwrap();
    assert_eq!(
        c.simulation.integrator,
        Integrator::Implicit(ImplicitSettings::default())
    );
    for (sim, field) in [
        (r#"{"integrator": {"implicit": {}}}"#, "simulation.dt"),
        (
            r#"{"dt": 0.05, "integrator": {"implicit": {"rho_inf": 1.5}}}"#,
            "simulation.integrator.implicit.rho_inf",
        ),
        (
            r#"{"dt": 0.05, "integrator": {"implicit": {"tolerance": 0}}}"#,
            "simulation.integrator.implicit.tolerance",
        ),
    ] {
        let e = SystemConfig::from_json_str(&with(sim), None).unwrap_err();
        assert_eq!(e.field, field, "{sim}: {e}");
    }
}
