//! The lumped-mass model against the catenary, itself (segment convergence, energy,
//! stability, state) and its failure modes. Run with
//! `cargo test --release --test integration lumped:: -- --nocapture` to see the measured numbers.
use crate::common;

use mooring_fmu::io::config::SystemConfig;
use mooring_fmu::model::{ForceModel, ModelError, Surge, SurgeReaction};
use mooring_fmu::physics::lumped::{simulate, LumpedMass};
use mooring_fmu::physics::statics::StaticSystem;
use std::f64::consts::PI;

pub(super) fn load(name: &str) -> SystemConfig {
    SystemConfig::from_file(format!(
        "{}/examples/{name}.json",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

pub(super) fn still(x: f64) -> Surge {
    Surge { x, v: 0.0, a: 0.0 }
}

/// `a` and `b` advanced together by `n` communication steps of `h` [s] along `ex` from `a`'s
/// time: the same reaction, bit for bit, after every step, and the same state at the end.
pub(super) fn continue_identically(
    a: &mut LumpedMass,
    b: &mut LumpedMass,
    ex: &Excitation,
    h: f64,
    n: usize,
) {
    let t0 = a.time();
    for k in 0..n {
        let start = ex.at(t0 + h * k as f64);
        a.advance(&start.motion(), h).unwrap();
        b.advance(&start.motion(), h).unwrap();
        let now = ex.at(t0 + h * (k + 1) as f64);
        assert_eq!(
            a.reaction(now).unwrap().newtons().to_bits(),
            b.reaction(now).unwrap().newtons().to_bits(),
            "step {k}"
        );
    }
    assert_eq!(a.save_state(), b.save_state());
}

/// docs/method.md's Schroeder multisine (161 harmonics, 0.05-0.25 Hz, each 0.1769 m: peak ~3 m)
/// plus a slow drift `a_sd sin(2 pi t / t_sd)`, ramped in over `ramp` s by
/// `r(t) = (1 - cos(pi t / ramp)) / 2`. Exact x, v, a.
pub(super) struct Excitation {
    pub(super) a_sd: f64,
    pub(super) t_sd: f64,
    pub(super) ramp: f64,
}

impl Excitation {
    pub(super) fn at(&self, t: f64) -> Surge {
        let (mut x, mut v, mut a) = (0.0, 0.0, 0.0);
        let w = 2.0 * PI / self.t_sd;
        x += self.a_sd * (w * t).sin();
        v += self.a_sd * w * (w * t).cos();
        a -= self.a_sd * w * w * (w * t).sin();
        let amp = 0.1769;
        for k in 1..=161 {
            let kf = k as f64;
            let f = 0.05 + (kf - 1.0) * 0.00125;
            let wk = 2.0 * PI * f;
            let ph = -PI * kf * (kf - 1.0) / 161.0;
            let (s, c) = (wk * t + ph).sin_cos();
            x += amp * c;
            v -= amp * wk * s;
            a -= amp * wk * wk * c;
        }
        if t >= self.ramp {
            return Surge { x, v, a };
        }
        let q = PI / self.ramp;
        let r = 0.5 * (1.0 - (q * t).cos());
        let dr = 0.5 * q * (q * t).sin();
        let ddr = 0.5 * q * q * (q * t).cos();
        Surge {
            x: r * x,
            v: r * v + dr * x,
            a: r * a + 2.0 * dr * v + ddr * x,
        }
    }
}

pub(super) fn std_dev(v: &[f64]) -> f64 {
    let m = v.iter().sum::<f64>() / v.len() as f64;
    (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / v.len() as f64).sqrt()
}

/// (Test 1) Held still for 60 s, the dynamic fairlead force of each line equals the catenary's:
/// the horizontal force (which makes R) within 1%, at the mean position and at a 15 m
/// offset, and R at the offset within 1%. The vertical force is smaller by the fairlead
/// node's half-segment weight w l0 / 2 (not included by the fairlead-force convention);
/// with it added back it is within 1% too. And the start is quiet: the force moves by less
/// than 1e-6 of itself.
#[test]
fn held_still_matches_catenary() {
    for name in ["slack", "moderate", "taut"] {
        let cfg = load(name);
        let st = StaticSystem::new(&cfg);
        for x0 in [0.0, 15.0] {
            let mut m = LumpedMass::new(&cfg).unwrap();
            m.initialize(&(still(x0)).motion()).unwrap();
            let f0 = m.fairlead_forces();
            let mut worst_move: f64 = 0.0;
            for _ in 0..60 {
                m.advance(&(still(x0)).motion(), 1.0).unwrap();
                for (f, g) in m.fairlead_forces().iter().zip(&f0) {
                    let mv = (0..3).map(|c| (f[c] - g[c]).abs()).fold(0.0, f64::max);
                    worst_move = worst_move.max(mv / (g[0].hypot(g[2])));
                }
            }
            assert!((m.time() - 60.0).abs() < 1e-9);
            assert!(
                worst_move < 1e-6,
                "{name} x0 = {x0}: force moved by {worst_move:e}"
            );
            let f = m.fairlead_forces();
            for (i, fi) in f.iter().enumerate() {
                let s = st.line_state(i, x0).unwrap();
                let dh = fi[0] / s.force[0] - 1.0;
                let lt = cfg.line_type(i);
                let half = 0.5 * lt.weight_in_water(&cfg.environment) * cfg.lines[i].total_length()
                    / cfg.lines[i].total_segments() as f64;
                let dv_raw = fi[2] / s.force[2] - 1.0;
                let dv = (fi[2] - half) / s.force[2] - 1.0;
                let dt_ = fi[0].hypot(fi[2]) / s.catenary.fairlead_tension() - 1.0;
                println!(
                    "{name} x0 = {x0:4} line {i}: H {:+.3}%, V {:+.3}% ({:+.3}% with w l0/2), \
                     |T| {:+.3}%, quiet to {worst_move:.1e}",
                    100.0 * dh,
                    100.0 * dv_raw,
                    100.0 * dv,
                    100.0 * dt_
                );
                assert!(dh.abs() < 0.01, "{name} x0 = {x0} line {i}: H off by {dh}");
                assert!(dv.abs() < 0.01, "{name} x0 = {x0} line {i}: V off by {dv}");
            }
            if x0 != 0.0 {
                let r = m.reaction(still(x0)).unwrap().newtons();
                let rs = st.reaction(x0).unwrap();
                println!("{name} x0 = {x0}: R {r:.1} N, static {rs:.1} N");
                assert!((r / rs - 1.0).abs() < 0.01, "{name}: R {r} vs {rs}");
            }
        }
    }
}

/// (Test 2) Segment convergence: doubling the segments (20 -> 40) changes the standard deviation
/// of R under the 100 s / 20 m slow drift plus the multisine by less than 2%.
#[test]
fn segment_convergence() {
    let ex = Excitation {
        a_sd: 20.0,
        t_sd: 100.0,
        ramp: 30.0,
    };
    let motion = |t: f64| ex.at(t);
    let base = load("slack");
    let mut sd = Vec::new();
    for n in [20, 40] {
        let cfg = base.with_segments(n);
        let rec = simulate(&cfg, &motion, 250.0, 0.1, &|_| {}).unwrap();
        let r: Vec<f64> = rec
            .t
            .iter()
            .zip(&rec.r)
            .filter(|(t, _)| **t >= 50.0)
            .map(|(_, r)| *r)
            .collect();
        let s = std_dev(&r);
        println!(
            "segments {n}: dt {:.5} s, std(R) over 50-250 s = {s:.1} N",
            LumpedMass::stable_time_step(&cfg)
        );
        sd.push(s);
    }
    let change = (sd[1] / sd[0] - 1.0).abs();
    println!("std(R) change 20 -> 40 segments: {:.3}%", 100.0 * change);
    assert!(change < 0.02, "std(R) changed by {:.3}%", 100.0 * change);
}

/// `cfg` without dissipation (drag, internal and seabed damping and added mass set to zero;
/// its step as it then is).
pub(super) fn without_dissipation(mut cfg: SystemConfig) -> SystemConfig {
    for lt in cfg.line_types.values_mut() {
        lt.cdn = 0.0;
        lt.cdt = 0.0;
        lt.internal_damping = 0.0;
        lt.can = 0.0;
        lt.cat = 0.0;
    }
    cfg.seabed.damping = 0.0;
    cfg
}

/// The model of `cfg` perturbed by one period of a 1 m, 10 s fairlead motion (small enough
/// that no segment goes slack) and then held at x = 0 for 100 s (1000 steps of 0.1 s): the
/// total energy at release [J], the perturbation's energy (above the model at rest) [J] and
/// the total energy after each step [J].
pub(super) fn released_energy(cfg: &SystemConfig) -> (f64, f64, Vec<f64>) {
    let mut m = LumpedMass::new(cfg).unwrap();
    let w = 2.0 * PI / 10.0;
    m.advance_with(10.0, &|s| Surge {
        x: (w * s).sin() * (w * s / 2.0).sin(),
        v: w * ((w * s).cos() * (w * s / 2.0).sin() + 0.5 * (w * s).sin() * (w * s / 2.0).cos()),
        a: 0.0,
    })
    .unwrap();
    let e_eq = LumpedMass::new(cfg).unwrap().energy().total();
    let e0 = m.energy().total();
    let excess = e0 - e_eq;
    assert!(excess > 0.0);
    let series = (0..1000)
        .map(|_| {
            m.advance(&still(0.0).motion(), 0.1).unwrap();
            m.energy().total()
        })
        .collect();
    (e0, excess, series)
}

/// Mean of the last 100 of 1000 values minus the mean of the first 100.
pub(super) fn last_minus_first_tenth(series: &[f64]) -> f64 {
    let mean = |s: &[f64]| s.iter().sum::<f64>() / s.len() as f64;
    mean(&series[900..]) - mean(&series[..100])
}

/// Energy drift of [`released_energy`] without dissipation ([`without_dissipation`]) at
/// `step_factor` x the derived step: (mean of the last 10 s - mean of the first 10 s) /
/// (energy of the perturbation), and the largest excursion on the same scale.
fn energy_drift(name: &str, step_factor: f64) -> (f64, f64) {
    let mut cfg = without_dissipation(load(name));
    cfg.simulation.dt = Some(step_factor * LumpedMass::stable_time_step(&cfg));
    let (e0, excess, series) = released_energy(&cfg);
    let drift = last_minus_first_tenth(&series) / excess;
    let spread = series.iter().map(|e| (e - e0).abs()).fold(0.0, f64::max) / excess;
    println!(
        "{name}, {step_factor} x derived step: perturbation {excess:.0} J, drift over 100 s \
         {:+.4}%, largest excursion {:.4}%",
        100.0 * drift,
        100.0 * spread
    );
    (drift, spread)
}

/// (Test 3) Without dissipation the total mechanical energy does not drift.
///
/// Added mass is set to zero: with the normal/tangential added mass following the line's
/// mean tangent, the mass matrix depends on the positions and the equations
/// `M(x) a = F(x)` lack the `dM/dt v` terms of a Lagrangian system, so `1/2 v^T M v + U` is
/// not an invariant of the model equations themselves (MoorDyn has the same property).
/// (Measured: for the taut system's small motions the tangent hardly turns and the drift
/// with Can = 1 is as small as without, 2e-6 of the perturbation energy; the invariant is
/// tested where it holds by construction.)
///
/// * The taut system (fully suspended: no seabed contact, no slack segment) at the derived
///   step: the scheme is symplectic and the drift is below 1e-4 of the perturbation energy.
/// * The slack system (its touchdown nodes lift off and land on the undamped penalty
///   seabed every cycle) at a quarter of the derived step: below 1%. At the derived step the
///   undamped contact events pump energy in: between +0.2% and +13% of the perturbation over
///   100 s in our runs (printed; the piecewise-linear contact makes the number sensitive to
///   the exact sub-step and start), so it is not asserted: an explicit penalty contact needs
///   its contact oscillation resolved to conserve energy. With the configured seabed damping (40% of critical) this does not
///   matter; the test documents it rather than hiding it.
#[test]
fn energy_is_conserved_without_dissipation() {
    let (drift, spread) = energy_drift("taut", 1.0);
    assert!(
        drift.abs() < 1e-4 && spread < 1e-3,
        "taut: {drift} {spread}"
    );
    let (drift, spread) = energy_drift("slack", 0.25);
    assert!(
        drift.abs() < 0.01 && spread < 0.01,
        "slack: {drift} {spread}"
    );
    let (drift, _) = energy_drift("slack", 1.0);
    println!(
        "slack at the derived step, undamped seabed: drift {:+.2}%",
        100.0 * drift
    );
}

/// (Test 4a) A step far above the stable one blows up and returns `Diverged`, never a force; the
/// derived step runs the same excitation.
#[test]
fn too_large_step_diverges() {
    let cfg = load("slack");
    let dt = LumpedMass::stable_time_step(&cfg);
    let ex = Excitation {
        a_sd: 20.0,
        t_sd: 100.0,
        ramp: 10.0,
    };
    let mut ok = LumpedMass::new(&cfg).unwrap();
    ok.advance_with(60.0, &|s| ex.at(s)).unwrap();
    assert!(ok.reaction(ex.at(60.0)).unwrap().newtons().is_finite());

    let mut big = cfg.clone();
    big.simulation.dt = Some(3.0 * dt);
    let mut m = LumpedMass::new(&big).unwrap();
    let e = m.advance_with(60.0, &|s| ex.at(s)).unwrap_err();
    println!("3 x {dt:.5} s: {e}");
    assert!(matches!(e, ModelError::Diverged { .. }), "{e}");
    // Once diverged, no force and no stepping until initialised again.
    assert!(matches!(
        m.reaction(still(0.0)),
        Err(ModelError::Diverged { .. })
    ));
    assert!(matches!(
        m.advance(&(still(0.0)).motion(), 0.1),
        Err(ModelError::Diverged { .. })
    ));
    m.initialize(&(still(0.0)).motion()).unwrap();
    assert!(m.reaction(still(0.0)).is_ok());
}

/// A divergence puts the lines back as they were at the start of the failed call: the saved
/// state is finite and equal to the one saved before the call, and restoring it makes the
/// model usable again.
#[test]
fn divergence_rolls_back_to_the_start_of_the_call() {
    let cfg = load("slack");
    let mut m = LumpedMass::new(&cfg).unwrap();
    m.advance(&(still(1.0)).motion(), 5.0).unwrap();
    let before = m.save_state();
    let e = m.advance(&(still(1e6)).motion(), 0.01).unwrap_err();
    println!("fairlead jumped by 1e6 m: {e}");
    assert!(matches!(e, ModelError::Diverged { .. }), "{e}");
    let after = m.save_state();
    assert_eq!(after, before, "the failed call changed the state");
    assert!(after.iter().all(|v| v.is_finite()));
    assert!(m.reaction(still(1.0)).is_err());
    m.restore_state(&after).unwrap();
    m.advance(&(still(1.0)).motion(), 1.0).unwrap();
    assert!(m.reaction(still(1.0)).unwrap().newtons().is_finite());
}

/// Offsets the lines cannot reach are refused at initialisation (no stretch beyond the
/// strain limit), and the model refuses to go on until initialised at a reachable offset.
#[test]
fn unreachable_offset_is_refused_at_initialisation() {
    let cfg = load("slack");
    let mut m = LumpedMass::new(&cfg).unwrap();
    for x in [-1e12, -2000.0, 500.0, 1e6] {
        let e = m.initialize(&(still(x)).motion()).unwrap_err();
        println!("x = {x:e}: {e}");
        assert!(matches!(e, ModelError::OutOfRange(_)), "x = {x}: {e}");
        assert!(m.reaction(still(0.0)).is_err());
        assert!(m.advance(&(still(0.0)).motion(), 0.1).is_err());
    }
    m.initialize(&(still(20.0)).motion()).unwrap();
    assert!(m.reaction(still(20.0)).unwrap().newtons() > 0.0);
}

/// A step that needs more than MAX_SEGMENT_STEPS segment sub-steps is refused before any
/// work, and the model is still usable afterwards.
#[test]
fn too_long_step_is_refused_up_front() {
    let cfg = load("slack");
    let mut m = LumpedMass::new(&cfg).unwrap();
    let segments = cfg.lines.iter().map(|l| l.total_segments()).sum::<usize>() as f64;
    let most = mooring_fmu::physics::lumped::MAX_SEGMENT_STEPS / segments;
    let h = (most + 10.0) * m.time_step();
    let before = m.save_state();
    let e = m.advance(&(still(0.0)).motion(), h).unwrap_err();
    println!("{e}");
    assert!(matches!(e, ModelError::InvalidInput(_)), "{e}");
    assert_eq!(m.save_state(), before);
    m.advance(&(still(0.0)).motion(), 1.0).unwrap();
}

/// (Test 4a') The derived step has a margin, in accuracy and not only in divergence: 60 s of a
/// 40 m drift + multisine at 1.2 times the derived step (0.96 times the bound without the
/// safety factor) give the same R, sampled every 0.5 s, as the derived step (RMS difference
/// below 3% of std(R); measured 0.03-1.7%, the time-discretisation error) on the three
/// systems and on a 30x stiffer seabed, from 10 to 80 segments. (Measured on the 840 s comparison run, slack, 80 segments: at 1.22 times the
/// bound the run does not diverge, the law of then, without compression or
/// damping in a slack segment, bounded the unstable overdamped axial mode, but R is 66% of std(R) off: "does not diverge" alone would be a weak test.)
#[test]
fn derived_step_has_a_margin() {
    let ex = Excitation {
        a_sd: 40.0,
        t_sd: 100.0,
        ramp: 10.0,
    };
    let mut stiff = load("slack");
    stiff.seabed.stiffness = 1e8;
    let cases = [
        ("slack", load("slack")),
        ("moderate", load("moderate")),
        ("taut", load("taut")),
        ("slack, seabed 1e8 N/m3", stiff),
    ];
    let run = |c: &SystemConfig| -> Vec<f64> {
        let mut m = LumpedMass::new(c).unwrap();
        let mut r = Vec::new();
        for k in 0..120 {
            let t0 = 0.5 * k as f64;
            m.advance_with(0.5, &|s| ex.at(t0 + s)).unwrap();
            r.push(m.reaction(ex.at(t0 + 0.5)).unwrap().newtons());
        }
        r
    };
    for (name, cfg) in cases {
        for n in [10, 20, 80] {
            let c = cfg.with_segments(n);
            let dt = LumpedMass::stable_time_step(&c);
            let mut big = c.clone();
            big.simulation.dt = Some(1.2 * dt);
            let (a, b) = (run(&c), run(&big));
            let rms = (a.iter().zip(&b).map(|(x, y)| (x - y).powi(2)).sum::<f64>()
                / a.len() as f64)
                .sqrt();
            let rel = rms / std_dev(&a);
            println!("{name}, {n} segments: R at 1.2 x {dt:.3e} s vs at the derived step: {:.3}% of std(R)", 100.0 * rel);
            assert!(rel < 0.03, "{name}, {n} segments: {rel}");
        }
    }
}

/// (Test 4b) The seabed terms of the derived step matter. On a stiff seabed (1e8 N/m3) the step
/// that ignores the seabed (stable in the water column) blows up, the derived step does not
/// and keeps the grounded nodes quiet; at 3x the derived step the one-sided contact stays
/// bounded (nodes bounce off the seabed) but chatters with far more kinetic energy.
#[test]
fn seabed_limits_the_time_step() {
    let mut cfg = load("slack");
    cfg.seabed.stiffness = 1e8;
    let mut water_only = cfg.clone();
    water_only.seabed.stiffness = 0.0;
    water_only.seabed.damping = 0.0;
    let dt = LumpedMass::stable_time_step(&cfg);
    let dt_water = LumpedMass::stable_time_step(&water_only);
    println!("stiff seabed: derived dt {dt:.5} s, without the seabed terms {dt_water:.5} s");
    assert!(dt < 0.5 * dt_water);
    let pulse = |s: f64| {
        let w = 2.0 * PI / 10.0;
        if s < 10.0 {
            Surge {
                x: 2.0 * (w * s).sin(),
                v: 2.0 * w * (w * s).cos(),
                a: -2.0 * w * w * (w * s).sin(),
            }
        } else {
            Surge::default()
        }
    };
    let run = |step: f64| {
        let mut c = cfg.clone();
        c.simulation.dt = Some(step);
        let mut m = LumpedMass::new(&c).unwrap();
        m.advance_with(60.0, &pulse).map(|_| m.energy().kinetic)
    };
    let quiet = run(dt).unwrap();
    let e = run(dt_water).unwrap_err();
    println!("at the water-column step: {e}");
    assert!(matches!(e, ModelError::Diverged { .. }));
    let chatter = run(3.0 * dt).unwrap_or(f64::INFINITY);
    println!("kinetic energy 50 s after the pulse: {quiet:.1} J at dt, {chatter:.1} J at 3 dt");
    assert!(chatter > 100.0 * quiet);
}

/// (Test 5) save_state / restore_state continue bit-identically; reaction() changes nothing.
#[test]
fn state_round_trip_is_bit_identical() {
    let cfg = load("moderate");
    let ex = Excitation {
        a_sd: 20.0,
        t_sd: 100.0,
        ramp: 10.0,
    };
    let mut a = LumpedMass::new(&cfg).unwrap();
    a.advance_with(12.3, &|s| ex.at(s)).unwrap();
    let saved = a.save_state();
    let r_before = a.reaction(ex.at(12.3)).unwrap();
    // reaction() with other kinematics does not change the state.
    let _ = a
        .reaction(Surge {
            x: 5.0,
            v: -3.0,
            a: 1.0,
        })
        .unwrap();
    assert_eq!(a.save_state(), saved);
    assert_eq!(a.reaction(ex.at(12.3)).unwrap(), r_before);

    let mut b = LumpedMass::new(&cfg).unwrap();
    b.restore_state(&saved).unwrap();
    assert_eq!(b.time(), a.time());
    continue_identically(&mut a, &mut b, &ex, 0.1, 50);

    // Malformed states are refused.
    assert!(b.restore_state(&saved[1..]).is_err());
    let mut bad = saved.clone();
    bad[10] = f64::NAN;
    assert!(b.restore_state(&bad).is_err());
    let other = LumpedMass::new(&cfg.with_segments(21))
        .unwrap()
        .save_state();
    assert!(b.restore_state(&other).is_err());
}

/// Derived steps: shorter with more segments; the override is used as given.
#[test]
fn time_step_derivation_and_override() {
    let cfg = load("slack");
    let d20 = LumpedMass::stable_time_step(&cfg);
    let d40 = LumpedMass::stable_time_step(&cfg.with_segments(40));
    println!("stable dt: 20 segments {d20:.5} s, 40 segments {d40:.5} s");
    assert!(d40 < d20 && d20 > 1e-3 && d20 < 0.1);
    let mut c = cfg.clone();
    c.simulation.dt = Some(0.002);
    let m = LumpedMass::new(&c).unwrap();
    assert_eq!(m.time_step(), 0.002);
    assert_eq!(LumpedMass::new(&cfg).unwrap().time_step(), d20);
    assert_eq!(m.line_names(), vec!["west".to_string(), "east".to_string()]);
    let t = m.tensions();
    assert!(t.iter().all(|t| *t > 1e5), "{t:?}");
}

/// `mooring simulate` is the FMU host's calling pattern: initialize(sample 0), then per
/// sample R_i = reaction(sample_i) and advance(sample_i, t_{i+1} - t_i). Its output equals
/// that loop bit for bit (the numbers are written in shortest round-trip form).
#[test]
fn simulate_command_matches_the_host_loop() {
    let dir = tempfile::tempdir().unwrap();
    let motion = dir.path().join("motion.csv");
    let out = dir.path().join("out.csv");
    let ex = Excitation {
        a_sd: 20.0,
        t_sd: 100.0,
        ramp: 5.0,
    };
    // Unequal sample intervals, acceleration column absent (estimated by the reader).
    let mut text = String::from("x,t,v\n");
    let mut t = 0.0;
    for k in 0..150 {
        let s = ex.at(t);
        text.push_str(&format!("{},{t},{}\n", s.x, s.v));
        t += if k % 3 == 0 { 0.05 } else { 0.1 };
    }
    std::fs::write(&motion, &text).unwrap();
    let status = std::process::Command::new(common::mooring_bin())
        .args(["simulate", "--system"])
        .arg(format!(
            "{}/examples/slack.json",
            env!("CARGO_MANIFEST_DIR")
        ))
        .arg("--motion")
        .arg(&motion)
        .arg("-o")
        .arg(&out)
        .args(["--segments", "16"])
        .status()
        .unwrap();
    assert!(status.success());
    let csv = std::fs::read_to_string(&out).unwrap();
    let mut rows = csv.lines();
    assert_eq!(rows.next().unwrap(), "t,x,v,a,R,T_west,T_east");

    let series =
        mooring_fmu::io::motion::MotionSeries::from_csv_str(&text, std::path::Path::new("m"))
            .unwrap();
    let cfg = load("slack").with_segments(16);
    let mut m = LumpedMass::new(&cfg).unwrap();
    m.initialize(&(series.sample(0)).motion()).unwrap();
    for i in 0..series.len() {
        let now = series.sample(i);
        let r = m.reaction(now).unwrap().newtons();
        let tens = m.tensions_at(now);
        let row: Vec<f64> = rows
            .next()
            .unwrap()
            .split(',')
            .map(|f| f.parse().unwrap())
            .collect();
        assert_eq!(row.len(), 7);
        assert_eq!(row[0], series.t[i]);
        assert_eq!(row[3], now.a);
        assert_eq!(row[4].to_bits(), r.to_bits(), "R at sample {i}");
        assert_eq!(row[5], tens[0]);
        assert_eq!(row[6], tens[1]);
        if i + 1 < series.len() {
            m.advance(&now.motion(), series.t[i + 1] - series.t[i])
                .unwrap();
        }
    }
    assert!(rows.next().is_none());

    // A bad motion file: non-zero exit and a message naming the file and line.
    std::fs::write(&motion, "t,x,v\n0,0,0\n0,1,0\n").unwrap();
    let o = std::process::Command::new(common::mooring_bin())
        .args(["simulate", "--system"])
        .arg(format!(
            "{}/examples/slack.json",
            env!("CARGO_MANIFEST_DIR")
        ))
        .arg("--motion")
        .arg(&motion)
        .output()
        .unwrap();
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("motion.csv") && err.contains("line 3"),
        "{err}"
    );
}

/// From coarse to fine discretisations, at offsets both ways, the static relaxation finds
/// the discrete equilibrium (also when the catenary's nodes leave segments slack, as at 2-5
/// segments) and the derived step holds it: R moves by less than 1e-9 of itself in 2 s.
/// (Regression: with the internal damping term of the step wrong by a factor l0, 150+
/// segments blew up at rest.)
#[test]
fn rest_holds_from_coarse_to_fine() {
    for name in ["slack", "taut"] {
        for n in [2, 3, 5, 300] {
            for x in [-50.0, 50.0] {
                let cfg = load(name).with_segments(n);
                let mut m = LumpedMass::new(&cfg).unwrap();
                m.initialize(&(still(x)).motion()).unwrap();
                let r0 = m.reaction(still(x)).unwrap().newtons();
                m.advance(&(still(x)).motion(), 2.0)
                    .unwrap_or_else(|e| panic!("{name}, {n} segments, x = {x}: {e}"));
                let r1 = m.reaction(still(x)).unwrap().newtons();
                assert!(
                    (r1 - r0).abs() < 1e-9 * r0.abs(),
                    "{name}, {n} segments, x = {x}: R {r0} -> {r1}"
                );
            }
        }
    }
}

/// The error of the lumped-mass model against its own 160-segment reference, RMS of `R` over
/// [20, 120] s (sampled every 0.5 s) relative to the reference's std(R), at 20, 40 and 80
/// segments, on 120 s of the slack system under a 20 m / 100 s drift plus the multisine,
/// ramped in over 10 s: the shortened run of `benches/moordyn/compare.py`'s error.
fn error_against_160_segments() -> Vec<(usize, f64)> {
    let ex = Excitation {
        a_sd: 20.0,
        t_sd: 100.0,
        ramp: 10.0,
    };
    let run = |n: usize| -> Vec<f64> {
        let mut m = LumpedMass::new(&load("slack").with_segments(n)).unwrap();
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
    let reference = run(160);
    let sd = std_dev(&reference);
    [20, 40, 80]
        .into_iter()
        .map(|n| {
            let r = run(n);
            let rms = (r
                .iter()
                .zip(&reference)
                .map(|(a, b)| (a - b).powi(2))
                .sum::<f64>()
                / r.len() as f64)
                .sqrt();
            (n, rms / sd)
        })
        .collect()
}

/// The error against the 160-segment reference at each segment count is not larger
/// than the model's at its last change of physics (1% allowed above it), and not larger than
/// main's at 5a92d30, the "before" (`cargo test --release --test integration
/// lumped::accuracy_is_not_worse -- --nocapture` on that commit's `src/`, where the file was its
/// own test binary, printed [`BEFORE_20`]...: the explicit scheme at 0.8 x
/// `4 / (g + sqrt(g^2 + 4 w^2))`, the slack segments undamped). The last change is the segment
/// law of MoorDyn (the internal damping on slack segments too), [`NOW_20`]...,
/// measured by this test on that commit. It would fail for the seabed damper taken at the
/// new velocity with the step that allows (docs/performance.md: 2.502 / 1.596 /
/// 0.781% on the old law, 2-5% above its values).
#[test]
fn accuracy_is_not_worse() {
    let bounds = [
        (20, NOW_20, BEFORE_20),
        (40, NOW_40, BEFORE_40),
        (80, NOW_80, BEFORE_80),
    ];
    let now = error_against_160_segments();
    for ((n, e), (nb, en, eb)) in now.iter().zip(bounds) {
        assert_eq!(*n, nb);
        println!(
            "{n} segments: error against 160 segments {:.4}% (last physics change {:.4}%, \
             before the explicit step's rework {:.4}%)",
            100.0 * e,
            100.0 * en,
            100.0 * eb
        );
    }
    for ((n, e), (_, en, eb)) in now.iter().zip(bounds) {
        assert!(
            *e <= 1.01 * en && *e <= eb,
            "{n} segments: {e} > {en} or {eb}"
        );
    }
}
/// Main's errors at 5a92d30 (the command in [`accuracy_is_not_worse`]'s docs), 20 / 40 / 80
/// segments.
const BEFORE_20: f64 = 0.024585;
const BEFORE_40: f64 = 0.015401;
const BEFORE_80: f64 = 0.007408;
/// The errors with MoorDyn's segment law, 20 / 40 / 80 segments.
const NOW_20: f64 = 0.024269;
const NOW_40: f64 = 0.014344;
const NOW_80: f64 = 0.005259;
