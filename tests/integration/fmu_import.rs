//! The packaged FMU, loaded with the `fmi` crate's importer (a real FMI 2.0 host).
//!
//! The FMU is `$MOORING_FMU` (set by `make test` to `target/fmu/Mooring.fmu`), else
//! `target/fmu/Mooring.fmu`, packaged when missing (tests/common, `Fmu`). A missing FMU is
//! never a skip.

use crate::common;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::fmi2::Fmi2Error;
use fmi::traits::FmiStatus;
use mooring_fmu::fmu::variables::{
    VR_A, VR_A_USED, VR_COEFFICIENT0, VR_FX, VR_MODEL, VR_USE_ACCELERATION, VR_V, VR_X,
};
use mooring_fmu::identification::coefficients::CoefficientFile;
use mooring_fmu::identification::signal::{Multisine, Signal};
use mooring_fmu::io::motion::MotionSeries;
use mooring_fmu::model::Surge;

fn import() -> Fmi2Import {
    fmi::import::from_path::<Fmi2Import>(common::Fmu::Mooring.path()).expect("the FMU imports")
}

/// The coefficient file baked into the FMU.
fn baked_coefficients(imp: &Fmi2Import) -> CoefficientFile {
    use fmi::traits::FmiImport;
    CoefficientFile::from_file(imp.archive_path().join("resources/coefficients.json"))
        .expect("the baked coefficient file reads")
}

/// Drift (100 s / 20 m) plus the default multisine (3 m peak), ramped in over 20 s, sampled
/// every `h` for `duration` s.
fn motion(duration: f64, h: f64) -> MotionSeries {
    let sig = Signal::identification(100.0, 20.0, Some(Multisine::with_peak(3.0)), 20.0);
    let n = (duration / h).round() as usize + 1;
    let mut m = MotionSeries::default();
    for i in 0..n {
        let t = i as f64 * h;
        let s = sig.eval(t);
        m.t.push(t);
        m.x.push(s.x);
        m.v.push(s.v);
        m.a.push(s.a);
    }
    m
}

fn start(imp: &Fmi2Import, kind: i32, use_a: bool) -> InstanceCS {
    let mut inst = imp
        .instantiate_cs("test", false, true)
        .expect("instantiate");
    inst.set_integer(&[VR_MODEL], &[kind]).unwrap();
    inst.set_boolean(&[VR_USE_ACCELERATION], &[i32::from(use_a)])
        .unwrap();
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    inst
}

fn set_inputs(inst: &mut InstanceCS, s: Surge) {
    inst.set_real(&[VR_X, VR_V, VR_A], &[s.x, s.v, s.a])
        .unwrap();
}

fn fx(inst: &mut InstanceCS) -> f64 {
    let mut o = [0.0];
    inst.get_real(&[VR_FX], &mut o).unwrap();
    o[0]
}

/// Run the host loop of `mooring simulate` through the FMU: at each sample set the inputs,
/// read Fx, step to the next sample.
fn run(inst: &mut InstanceCS, m: &MotionSeries, from: usize) -> Vec<f64> {
    let mut out = Vec::with_capacity(m.len());
    for i in from..m.len() {
        set_inputs(inst, m.sample(i));
        out.push(fx(inst));
        if i + 1 < m.len() {
            inst.do_step(m.t[i], m.t[i + 1] - m.t[i], true).unwrap();
        }
    }
    out
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1.0)
}

#[test]
fn equivalent_mode_equals_direct_evaluation() {
    let imp = import();
    let model = baked_coefficients(&imp).model();
    let m = motion(300.0, 0.1);
    let mut inst = start(&imp, 1, true);
    let got = run(&mut inst, &m, 0);
    let mut worst: f64 = 0.0;
    for (i, g) in got.iter().enumerate() {
        let want = -model.evaluate(m.sample(i)).0;
        worst = worst.max(rel(*g, want));
    }
    eprintln!("equivalent mode vs direct evaluation: worst relative difference {worst:e}");
    assert!(worst <= 1e-12, "worst relative difference {worst:e}");
    // The force is not trivial: it spans hundreds of kN.
    let span =
        got.iter().cloned().fold(f64::MIN, f64::max) - got.iter().cloned().fold(f64::MAX, f64::min);
    assert!(span > 1e5, "span {span}");
}

#[test]
fn lumped_mode_equals_mooring_simulate() {
    let imp = import();
    let m = motion(200.0, 0.1);
    let dir = tempfile::tempdir().unwrap();
    let motion_csv = dir.path().join("motion.csv");
    let out_csv = dir.path().join("out.csv");
    m.write_csv_file(&motion_csv).unwrap();
    use fmi::traits::FmiImport;
    let system = imp.archive_path().join("resources/system.json");
    let st = std::process::Command::new(common::mooring_bin())
        .arg("simulate")
        .arg("--system")
        .arg(&system)
        .arg("--motion")
        .arg(&motion_csv)
        .arg("-o")
        .arg(&out_csv)
        .status()
        .unwrap();
    assert!(st.success(), "mooring simulate failed");
    let text = std::fs::read_to_string(&out_csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = header.iter().position(|h| *h == "R").unwrap();
    let want: Vec<f64> = lines
        .map(|l| -l.split(',').nth(col).unwrap().parse::<f64>().unwrap())
        .collect();
    // Feed the FMU the motion exactly as the CLI read it back from the CSV.
    let m = MotionSeries::from_csv_file(&motion_csv).unwrap();
    let mut inst = start(&imp, 2, true);
    let got = run(&mut inst, &m, 0);
    assert_eq!(got.len(), want.len());
    let worst = got
        .iter()
        .zip(&want)
        .map(|(g, w)| rel(*g, *w))
        .fold(0.0, f64::max);
    eprintln!("lumped mode vs `mooring simulate`: worst relative difference {worst:e}");
    assert!(worst <= 1e-9, "worst relative difference {worst:e}");
}

#[test]
fn state_round_trips_continue_bit_identically() {
    let imp = import();
    let m = motion(60.0, 0.1);
    for kind in [1, 2] {
        let mut inst = start(&imp, kind, false);
        let half = m.len() / 2;
        for i in 0..half {
            set_inputs(&mut inst, m.sample(i));
            inst.do_step(m.t[i], m.t[i + 1] - m.t[i], true).unwrap();
        }
        let saved = inst.get_fmu_state().unwrap();
        let bytes = inst.serialize_fmu_state(&saved).unwrap();
        let reference = run(&mut inst, &m, half);

        inst.set_fmu_state(&saved).ok().expect("set_fmu_state");
        let again = run(&mut inst, &m, half);

        let restored = inst.deserialize_fmu_state(&bytes).unwrap();
        inst.set_fmu_state(&restored).ok().expect("set_fmu_state");
        let from_bytes = run(&mut inst, &m, half);

        // A fresh instance takes the serialized state too.
        let mut other = start(&imp, 1, true);
        let st = other.deserialize_fmu_state(&bytes).unwrap();
        other.set_fmu_state(&st).ok().expect("set_fmu_state");
        let other_run = run(&mut other, &m, half);

        for (name, v) in [
            ("set", &again),
            ("deserialize", &from_bytes),
            ("other instance", &other_run),
        ] {
            assert_eq!(v.len(), reference.len());
            for (a, b) in v.iter().zip(&reference) {
                assert_eq!(a.to_bits(), b.to_bits(), "model {kind}, {name}");
            }
        }
        // Corrupt bytes are refused.
        let mut bad = bytes.clone();
        let k = bad.len() / 2;
        bad[k] ^= 0x55;
        assert!(inst.deserialize_fmu_state(&bad).is_err());
    }
}

#[test]
fn bad_calls_return_errors() {
    let imp = import();
    // Wrong state: a step before initialization.
    let inst = imp.instantiate_cs("wrong-state", false, false).unwrap();
    assert!(matches!(
        inst.do_step(0.0, 0.1, true),
        Err(Fmi2Error::Error)
    ));
    // Unknown value references.
    let mut inst = start(&imp, 1, true);
    assert!(inst.set_real(&[999], &[1.0]).is_err());
    let mut inst = start(&imp, 1, true);
    let mut o = [0.0];
    assert!(inst.get_real(&[VR_COEFFICIENT0 + 500], &mut o).is_err());
    // NaN input.
    let mut inst = start(&imp, 1, true);
    assert!(inst.set_real(&[VR_X], &[f64::NAN]).is_err());
    // Non-positive and non-finite steps.
    for h in [0.0, -0.1, f64::INFINITY] {
        let inst = start(&imp, 2, true);
        assert!(inst.do_step(0.0, h, true).is_err(), "h = {h}");
    }
    // The fixed parameter `model` cannot change after initialization.
    let mut inst = start(&imp, 1, true);
    assert!(inst.set_integer(&[VR_MODEL], &[2]).is_err());
    // An output cannot be set.
    let mut inst = start(&imp, 1, true);
    assert!(inst.set_real(&[VR_FX], &[1.0]).is_err());
    // After an error, reset brings the instance back to a usable state.
    let mut inst = start(&imp, 1, true);
    assert!(inst.set_real(&[999], &[1.0]).is_err());
    inst.reset().unwrap();
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    set_inputs(
        &mut inst,
        Surge {
            x: 1.0,
            v: 0.0,
            a: 0.0,
        },
    );
    assert!(fx(&mut inst) < 0.0, "restoring: Fx < 0 for x > 0");
    let mut a_used = [0.0];
    inst.get_real(&[VR_A_USED], &mut a_used).unwrap();
    assert_eq!(a_used[0], 0.0);
}

#[test]
fn tuned_coefficient_changes_the_force() {
    let imp = import();
    let file = baked_coefficients(&imp);
    let mut inst = start(&imp, 1, true);
    let s = Surge {
        x: 2.0,
        v: 0.5,
        a: 0.1,
    };
    set_inputs(&mut inst, s);
    let before = fx(&mut inst);
    let mut c = [0.0];
    inst.get_real(&[VR_COEFFICIENT0], &mut c).unwrap();
    assert_eq!(c[0], file.coefficients[0]);
    inst.set_real(&[VR_COEFFICIENT0], &[c[0] + 1000.0]).unwrap();
    let after = fx(&mut inst);
    // a1 multiplies x (first term of the order-3 basis): Fx changes by -1000 x.
    assert_eq!(file.terms[0], [1, 0, 0]);
    assert!(
        (after - (before - 2000.0)).abs() < 1e-6 * before.abs().max(1.0),
        "{before} {after}"
    );
}

/// The 34 functions of FMI 2.0 Co-Simulation, and no other exported function.
#[test]
fn library_exports_exactly_the_fmi2_functions() {
    use fmi::traits::FmiImport;
    let imp = import();
    let so = imp.archive_path().join("binaries/linux64/Mooring.so");
    let out = std::process::Command::new("nm")
        .args(["-D", "--defined-only"])
        .arg(&so)
        .output()
        .expect("nm (binutils) runs");
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let mut exported: Vec<&str> = text
        .lines()
        .filter_map(|l| {
            let f: Vec<&str> = l.split_whitespace().collect();
            (f.len() == 3 && f[1] == "T").then_some(f[2])
        })
        .collect();
    exported.sort_unstable();
    let mut want = vec![
        "fmi2GetTypesPlatform",
        "fmi2GetVersion",
        "fmi2SetDebugLogging",
        "fmi2Instantiate",
        "fmi2FreeInstance",
        "fmi2SetupExperiment",
        "fmi2EnterInitializationMode",
        "fmi2ExitInitializationMode",
        "fmi2Terminate",
        "fmi2Reset",
        "fmi2GetReal",
        "fmi2GetInteger",
        "fmi2GetBoolean",
        "fmi2GetString",
        "fmi2SetReal",
        "fmi2SetInteger",
        "fmi2SetBoolean",
        "fmi2SetString",
        "fmi2GetFMUstate",
        "fmi2SetFMUstate",
        "fmi2FreeFMUstate",
        "fmi2SerializedFMUstateSize",
        "fmi2SerializeFMUstate",
        "fmi2DeSerializeFMUstate",
        "fmi2GetDirectionalDerivative",
        "fmi2SetRealInputDerivatives",
        "fmi2GetRealOutputDerivatives",
        "fmi2DoStep",
        "fmi2CancelStep",
        "fmi2GetStatus",
        "fmi2GetRealStatus",
        "fmi2GetIntegerStatus",
        "fmi2GetBooleanStatus",
        "fmi2GetStringStatus",
    ];
    want.sort_unstable();
    assert_eq!(exported, want);
}
