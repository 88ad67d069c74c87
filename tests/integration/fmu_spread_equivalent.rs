//! Spread8.fmu's equivalent mode (a version-3 coefficient file, the spread's composed model)
//! loaded with the `fmi` crate's importer: its outputs equal the library's
//! [`SpreadEquivalent`] driven by the one host loop, its FMU state round trips continue bit
//! for bit, its directional derivatives match central differences, and bad input is an
//! error.
//!
//! The FMU is `$MOORING_SPREAD8_FMU` (set by `make test` to `target/fmu/spread8/Spread8.fmu`),
//! else the target directory's, packaged when missing (tests/common, `Fmu`).

use crate::common;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::traits::{FmiImport, FmiStatus};
use mooring_fmu::fmu::variables::{
    VR_A, VR_AY, VR_FX, VR_FY, VR_FZ, VR_MODEL, VR_MZ, VR_PSI, VR_R, VR_RANGE_RATIO, VR_R_DOT,
    VR_TENSION0, VR_V, VR_VY, VR_X, VR_Y,
};
use mooring_fmu::identification::spread::composed::{run_motion, SpreadEquivalent};
use mooring_fmu::identification::spread::file::SpreadFile;
use mooring_fmu::identification::spread::validate::validation_motion;
use mooring_fmu::model::Loads;
use mooring_fmu::physics::kinematics::VesselMotion;
use std::path::PathBuf;

/// The nine motion inputs, in the order of [`inputs`].
const INPUTS: [u32; 9] = [VR_X, VR_Y, VR_PSI, VR_V, VR_VY, VR_R, VR_A, VR_AY, VR_R_DOT];

fn inputs(m: &VesselMotion) -> [f64; 9] {
    let (p, r, a) = (&m.pose, &m.rate, &m.accel);
    [p.x, p.y, p.psi, r.vx, r.vy, r.r, a.ax, a.ay, a.r_dot]
}

fn import() -> Fmi2Import {
    fmi::import::from_path::<Fmi2Import>(common::Fmu::Spread8.path()).expect("the FMU imports")
}

/// The version-3 file baked into the FMU.
fn baked(imp: &Fmi2Import) -> SpreadFile {
    SpreadFile::from_file(imp.archive_path().join("resources/coefficients.json"))
        .expect("Spread8.fmu holds a version-3 file")
}

fn start(imp: &Fmi2Import, kind: Option<i32>, first: &VesselMotion, t0: f64) -> InstanceCS {
    let mut inst = imp
        .instantiate_cs("spread", false, true)
        .expect("instantiate");
    if let Some(k) = kind {
        inst.set_integer(&[VR_MODEL], &[k]).unwrap();
    }
    inst.setup_experiment(None, t0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.set_real(&INPUTS, &inputs(first)).unwrap();
    inst.exit_initialization_mode().unwrap();
    inst
}

/// `Fx, Fy, Fz, Mz, T_1..T_8`.
fn outputs(inst: &mut InstanceCS, lines: usize) -> Vec<f64> {
    let vrs: Vec<u32> = [VR_FX, VR_FY, VR_FZ, VR_MZ]
        .into_iter()
        .chain((0..lines as u32).map(|i| VR_TENSION0 + i))
        .collect();
    let mut o = vec![0.0; vrs.len()];
    inst.get_real(&vrs, &mut o).unwrap();
    o
}

fn flat(l: &Loads) -> Vec<f64> {
    let mut o = vec![l.fx, l.fy, l.fz, l.mz];
    o.extend(&l.tensions);
    o
}

/// The validation motion (x, y, psi drifts and wave-frequency multisines, not used for
/// identification) every 0.1 s over `[0, duration]`.
fn motion(duration: f64) -> (Vec<f64>, Vec<VesselMotion>) {
    let sig = validation_motion();
    let t: Vec<f64> = (0..=(duration / 0.1).round() as usize)
        .map(|k| k as f64 * 0.1)
        .collect();
    let m = t.iter().map(|&t| sig.eval(t)).collect();
    (t, m)
}

/// The host loop: at each point set the inputs, read the outputs, step to the next point;
/// from point `from` on.
fn run(
    inst: &mut InstanceCS,
    t: &[f64],
    m: &[VesselMotion],
    from: usize,
    lines: usize,
) -> Vec<Vec<f64>> {
    let mut out = Vec::new();
    for i in from..t.len() {
        inst.set_real(&INPUTS, &inputs(&m[i])).unwrap();
        out.push(outputs(inst, lines));
        if i + 1 < t.len() {
            inst.do_step(t[i], t[i + 1] - t[i], true).unwrap();
        }
    }
    out
}

#[test]
fn equivalent_is_the_default_and_equals_the_library_composed_model() {
    let imp = import();
    let file = baked(&imp);
    let lines = file.system.lines.len();
    let (t, m) = motion(300.0);
    let mut model: SpreadEquivalent = file.model().unwrap();
    let want: Vec<Vec<f64>> = run_motion(&mut model, &t, &m)
        .unwrap()
        .iter()
        .map(flat)
        .collect();
    // No `model` set: the default of an FMU with a version-3 file is the equivalent mode.
    let mut inst = start(&imp, None, &m[0], 0.0);
    let mut kind = [0];
    inst.get_integer(&[VR_MODEL], &mut kind).unwrap();
    assert_eq!(kind, [1]);
    let got = run(&mut inst, &t, &m, 0, lines);
    let mut worst = 0.0f64;
    for (g, w) in got.iter().zip(&want) {
        for (a, b) in g.iter().zip(w) {
            worst = worst.max((a - b).abs() / b.abs().max(1.0));
        }
    }
    eprintln!("Spread8.fmu equivalent vs SpreadEquivalent: worst relative difference {worst:e}");
    assert!(worst <= 1e-12, "worst relative difference {worst:e}");
    // A genuine 3-DOF run: sway force and yaw moment of the order of the surge force.
    let span = |k: usize| {
        let v: Vec<f64> = want.iter().map(|w| w[k]).collect();
        v.iter().cloned().fold(f64::MIN, f64::max) - v.iter().cloned().fold(f64::MAX, f64::min)
    };
    assert!(
        span(0) > 1e5 && span(1) > 1e5 && span(3) > 1e6,
        "{} {} {}",
        span(0),
        span(1),
        span(3)
    );
}

#[test]
fn state_get_set_serialize_continue_bit_identically() {
    let imp = import();
    let lines = baked(&imp).system.lines.len();
    let (t, m) = motion(80.0);
    let half = t.len() / 2;
    let mut inst = start(&imp, Some(1), &m[0], 0.0);
    run(&mut inst, &t[..=half], &m[..=half], 0, lines);
    let saved = inst.get_fmu_state().unwrap();
    let bytes = inst.serialize_fmu_state(&saved).unwrap();
    let reference = run(&mut inst, &t, &m, half, lines);
    inst.set_fmu_state(&saved).ok().expect("set_fmu_state");
    let again = run(&mut inst, &t, &m, half, lines);
    let st = inst.deserialize_fmu_state(&bytes).unwrap();
    inst.set_fmu_state(&st).ok().expect("set_fmu_state");
    let from_bytes = run(&mut inst, &t, &m, half, lines);
    let mut other = start(&imp, Some(1), &VesselMotion::default(), 0.0);
    let st = other.deserialize_fmu_state(&bytes).unwrap();
    other.set_fmu_state(&st).ok().expect("set_fmu_state");
    let other_run = run(&mut other, &t, &m, half, lines);
    // The filter states carry information: a restart at the half-way motion differs.
    let mut fresh = start(&imp, Some(1), &m[half], t[half]);
    let restarted = run(&mut fresh, &t, &m, half, lines);
    assert!(
        restarted
            .iter()
            .zip(&reference)
            .any(|(a, b)| a.iter().zip(b).any(|(p, q)| (p - q).abs() > 1.0)),
        "the filter states carry information"
    );
    for (name, v) in [
        ("set", &again),
        ("deserialize", &from_bytes),
        ("other instance", &other_run),
    ] {
        assert_eq!(v.len(), reference.len());
        for (a, b) in v.iter().zip(&reference) {
            let (a, b): (Vec<u64>, Vec<u64>) = (
                a.iter().map(|q| q.to_bits()).collect(),
                b.iter().map(|q| q.to_bits()).collect(),
            );
            assert_eq!(a, b, "{name}");
        }
    }
}

/// Directional derivatives of `Fx, Fy, Fz, Mz, T_<line>` and `range_ratio` with respect to
/// every motion input, against central differences through set/get (steps 1e-4 in m, m/s,
/// m/s2 and 1e-6 in rad, rad/s, rad/s2) at states along the validation motion. The outputs
/// are polynomials in the line kinematics plus cubic-Hermite tables (C1), composed with the
/// smooth rigid-body kinematics: the truncation error `f''' d^2 / 6` is far below the
/// tolerance `1e-5 max(|analytic|, |difference|) + 1e-8 max|output|` (per unit of the
/// column), the rounding `eps |F| / d` about 2e-12 |F| / 1e-4.
#[test]
fn directional_derivatives_match_central_differences() {
    let imp = import();
    let lines = baked(&imp).system.lines.len();
    let (t, m) = motion(60.0);
    let mut inst = start(&imp, Some(1), &m[0], 0.0);
    let unknowns: Vec<u32> = [VR_FX, VR_FY, VR_FZ, VR_MZ, VR_RANGE_RATIO]
        .into_iter()
        .chain((0..lines as u32).map(|i| VR_TENSION0 + i))
        .collect();
    let steps = [1e-4, 1e-4, 1e-6, 1e-4, 1e-4, 1e-6, 1e-4, 1e-4, 1e-6];
    let (mut worst, mut checked) = (0.0f64, 0);
    for i in 0..t.len() - 1 {
        if i % 150 == 75 {
            // Off the mean in every degree of freedom, with rates and accelerations.
            let now = inputs(&m[i]);
            inst.set_real(&INPUTS, &now).unwrap();
            let mut base = vec![0.0; unknowns.len()];
            inst.get_real(&unknowns, &mut base).unwrap();
            let scale = base.iter().fold(0.0f64, |s, v| s.max(v.abs()));
            for (c, h) in steps.iter().enumerate() {
                let mut seed = [0.0; 9];
                seed[c] = 1.0;
                // (fmi 0.8 asserts as many unknowns as knowns: one unknown per call.)
                let mut an = vec![0.0; unknowns.len()];
                for (u, a) in unknowns.iter().zip(an.iter_mut()) {
                    let mut d = [0.0];
                    inst.get_directional_derivative(&[*u], &[INPUTS[c]], &[seed[c]], &mut d)
                        .unwrap();
                    *a = d[0];
                }
                let mut probe = |d: f64| {
                    let mut x = now;
                    x[c] += d;
                    inst.set_real(&INPUTS, &x).unwrap();
                    let mut o = vec![0.0; unknowns.len()];
                    inst.get_real(&unknowns, &mut o).unwrap();
                    o
                };
                let (p, q) = (probe(*h), probe(-h));
                inst.set_real(&INPUTS, &now).unwrap();
                for r in 0..unknowns.len() {
                    let fd = (p[r] - q[r]) / (2.0 * h);
                    let s = if unknowns[r] == VR_RANGE_RATIO {
                        base[r]
                    } else {
                        scale
                    };
                    let tol = 1e-5 * an[r].abs().max(fd.abs()) + 1e-8 * s;
                    assert!(
                        (an[r] - fd).abs() <= tol,
                        "t = {} vr {} column {c}: analytic {}, differences {fd}",
                        t[i],
                        unknowns[r],
                        an[r]
                    );
                    worst = worst.max((an[r] - fd).abs() / tol);
                }
                // The rates and accelerations matter (the remainders' terms).
                if c == 3 {
                    assert!(an[0] != 0.0 && an[1] != 0.0, "dFx/dvx, dFy/dvx");
                }
            }
            checked += 1;
        }
        inst.set_real(&INPUTS, &inputs(&m[i])).unwrap();
        inst.do_step(t[i], t[i + 1] - t[i], true).unwrap();
    }
    eprintln!(
        "equivalent mode: {checked} states, worst |analytic - difference| / tolerance {worst:.3e}"
    );
    assert_eq!(checked, 4);
}

#[test]
fn bad_input_is_an_error() {
    let imp = import();
    let (_, m) = motion(10.0);
    for vr in [VR_Y, VR_PSI, VR_R] {
        let mut inst = start(&imp, Some(1), &m[0], 0.0);
        // Sway and yaw inputs are the equivalent mode's own here (not refused as in the
        // surge-only one): a finite value is taken, NaN refused.
        inst.set_real(&[vr], &[1e-3]).unwrap();
        let st = inst.set_real(&[vr], &[f64::NAN]);
        assert!(st.is_err(), "NaN for vr {vr} refused");
    }
}

/// A version-3 file identified for another system (turret3, by `mooring identify`) in
/// Spread8.fmu's resources: the instantiation fails (the reason is logged: checked through
/// fmpy in tests/python/test_spread8_equivalent.py).
#[test]
fn a_spread_file_of_another_system_is_refused() {
    let imp = import();
    let dir = tempfile::tempdir().unwrap();
    let other = dir.path().join("turret3.json");
    let st = std::process::Command::new(common::mooring_bin())
        .args(["identify", "--system"])
        .arg(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("examples/turret3.json"))
        .arg("-o")
        .arg(&other)
        .output()
        .unwrap();
    assert!(st.status.success(), "mooring identify turret3: {st:?}");
    assert!(SpreadFile::from_file(&other).is_ok());
    std::fs::copy(
        &other,
        imp.archive_path().join("resources/coefficients.json"),
    )
    .unwrap();
    assert!(imp.instantiate_cs("other", false, true).is_err());
}
