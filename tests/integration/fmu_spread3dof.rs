//! Spread8.fmu (examples/spread8.json, eight lines, three degrees of freedom) loaded with the
//! `fmi` crate's importer, in its lumped-mass and quasi-static modes:
//!
//! * a surge + sway + yaw motion (with velocities and accelerations) through the FMU equals
//!   `mooring simulate` on the same motion file, `Fx, Fy, Fz, Mz` and every `T_<line>` bit for
//!   bit (the CLI and the FMU run the one host loop, `mooring_fmu::model::host`, on the same
//!   numbers: the FMU is fed the motion as the CLI read it back from the CSV);
//! * the quasi-static mode over the same motion equals `mooring static --pose` at the poses
//!   of the motion, bit for bit, with `use_acceleration_input` true and false;
//! * with `use_acceleration_input = false` the FMU's lumped-mass model is driven with its
//!   backward-difference estimates (`ax_used, ay_used, r_dot_used` = `(v_k - v_{k-1}) / h`,
//!   0 at the first point; src/fmu/estimator.rs), and equals `mooring simulate` on the motion
//!   file whose acceleration columns are those estimates;
//! * an FMU state taken at `t1` and set back after running on to `t2`, and its serialized
//!   bytes deserialized into a fresh instance, continue bit for bit.
//!
//! The FMU is `$MOORING_SPREAD8_FMU`, else `target/fmu/spread8/Spread8.fmu` (tests/common).
//! Every test sets `model` explicitly (the FMU's default may change).

use crate::common;

use common::Fmu;
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::traits::{FmiImport, FmiStatus};
use mooring_fmu::fmu::variables::{
    MOTION_INPUTS, VR_AY_USED, VR_A_USED, VR_FX, VR_FY, VR_FZ, VR_MODEL, VR_MZ, VR_R_DOT_USED,
    VR_TENSION0, VR_USE_ACCELERATION,
};
use mooring_fmu::io::motion::{MotionSeries, SwayYaw};
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

const LUMPED_MASS: i32 = 2;
const QUASI_STATIC: i32 = 3;

fn import() -> Fmi2Import {
    fmi::import::from_path::<Fmi2Import>(Fmu::Spread8.path()).expect("Spread8.fmu imports")
}

/// The FMU's system description (what `mooring simulate` is run on).
fn system(imp: &Fmi2Import) -> PathBuf {
    imp.archive_path().join("resources/system.json")
}

/// Names of the lines, from the modelDescription's `T_<line>` outputs, checked to be the value
/// references `VR_TENSION0 + i` in order.
fn line_names(imp: &Fmi2Import) -> Vec<String> {
    let mut t: Vec<(u32, String)> = imp
        .model_description()
        .model_variables
        .variables
        .iter()
        .filter_map(|v| {
            v.name
                .strip_prefix("T_")
                .map(|n| (v.value_reference, n.to_string()))
        })
        .collect();
    t.sort();
    for (i, (vr, n)) in t.iter().enumerate() {
        assert_eq!(*vr, VR_TENSION0 + i as u32, "T_{n}");
    }
    t.into_iter().map(|(_, n)| n).collect()
}

/// The outputs compared: `Fx, Fy, Fz, Mz, T_<line>...` (the columns `mooring simulate` and
/// `mooring static --pose` write after the pose).
fn output_vrs(n_lines: usize) -> Vec<u32> {
    let mut v = vec![VR_FX, VR_FY, VR_FZ, VR_MZ];
    v.extend((0..n_lines as u32).map(|i| VR_TENSION0 + i));
    v
}

/// Surge 6 m (period 70 s), sway 4 m (50 s), yaw 0.04 rad (90 s), each from rest with a
/// smooth start (`s(t) = A (1 - cos(w t))`, velocity and acceleration exact), every `h` s
/// for `duration` s.
fn motion(duration: f64, h: f64) -> MotionSeries {
    let dof = |amp: f64, period: f64, t: f64| {
        let w = 2.0 * PI / period;
        [
            amp * (1.0 - (w * t).cos()),
            amp * w * (w * t).sin(),
            amp * w * w * (w * t).cos(),
        ]
    };
    let n = (duration / h).round() as usize + 1;
    let mut m = MotionSeries {
        sway_yaw: Some(SwayYaw::default()),
        ..MotionSeries::default()
    };
    for i in 0..n {
        let t = i as f64 * h;
        let ([x, vx, ax], [y, vy, ay], [psi, r, rd]) =
            (dof(6.0, 70.0, t), dof(-4.0, 50.0, t), dof(0.04, 90.0, t));
        m.t.push(t);
        m.x.push(x);
        m.v.push(vx);
        m.a.push(ax);
        let q = m.sway_yaw.as_mut().unwrap();
        q.y.push(y);
        q.psi.push(psi);
        q.vy.push(vy);
        q.r.push(r);
        q.ay.push(ay);
        q.r_dot.push(rd);
    }
    m
}

/// The nine motion inputs of sample `i`, in the order of [`MOTION_INPUTS`].
fn inputs(m: &MotionSeries, i: usize) -> [f64; 9] {
    let q = m.sway_yaw.as_ref().expect("a 3-DOF motion");
    [
        m.x[i], m.v[i], m.a[i], q.y[i], q.psi[i], q.vy[i], q.r[i], q.ay[i], q.r_dot[i],
    ]
}

/// Write `m` to `dir/name` and read it back as `mooring simulate` reads it.
fn through_csv(m: &MotionSeries, dir: &Path, name: &str) -> (PathBuf, MotionSeries) {
    let p = dir.join(name);
    m.write_csv_file(&p).unwrap();
    let back = MotionSeries::from_csv_file(&p).unwrap();
    (p, back)
}

fn start(imp: &Fmi2Import, model: i32, use_a: bool, m: &MotionSeries) -> InstanceCS {
    let mut inst = imp
        .instantiate_cs("spread3dof", false, true)
        .expect("instantiate");
    inst.set_integer(&[VR_MODEL], &[model]).unwrap();
    inst.set_boolean(&[VR_USE_ACCELERATION], &[i32::from(use_a)])
        .unwrap();
    inst.setup_experiment(None, m.t[0], None).unwrap();
    inst.enter_initialization_mode().unwrap();
    set_inputs(&mut inst, m, 0);
    inst.exit_initialization_mode().unwrap();
    inst
}

fn set_inputs(inst: &mut InstanceCS, m: &MotionSeries, i: usize) {
    let vrs: Vec<u32> = MOTION_INPUTS.iter().map(|(vr, _, _)| *vr).collect();
    inst.set_real(&vrs, &inputs(m, i)).unwrap();
}

/// The host loop of `mooring simulate` through the FMU from sample `from` on: at each sample
/// set the nine inputs, read `vrs`, step to the next sample.
fn run(inst: &mut InstanceCS, m: &MotionSeries, vrs: &[u32], from: usize) -> Vec<Vec<f64>> {
    let mut out = Vec::with_capacity(m.len() - from);
    for i in from..m.len() {
        set_inputs(inst, m, i);
        let mut row = vec![f64::NAN; vrs.len()];
        inst.get_real(vrs, &mut row).unwrap();
        out.push(row);
        if i + 1 < m.len() {
            inst.do_step(m.t[i], m.t[i + 1] - m.t[i], true)
                .unwrap_or_else(|e| panic!("fmi2DoStep at t = {}: {e:?}", m.t[i]));
        }
    }
    out
}

/// A CLI CSV: the header and the rows.
fn read_csv(text: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|f| f.parse::<f64>().unwrap()).collect())
        .collect();
    (header, rows)
}

/// `mooring simulate --system S --motion m.csv`: the columns `Fx, Fy, Fz, Mz, T_<line>...` of
/// every row, after checking the header names them in that order after `t,x,y,psi`.
fn simulate(system: &Path, motion: &Path, lines: &[String]) -> Vec<Vec<f64>> {
    let out = std::process::Command::new(common::mooring_bin())
        .arg("simulate")
        .arg("--system")
        .arg(system)
        .arg("--motion")
        .arg(motion)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "mooring simulate failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (header, rows) = read_csv(&String::from_utf8(out.stdout).unwrap());
    let mut want: Vec<String> = ["t", "x", "y", "psi", "Fx", "Fy", "Fz", "Mz"]
        .map(String::from)
        .to_vec();
    want.extend(lines.iter().map(|n| format!("T_{n}")));
    assert_eq!(header, want);
    rows.into_iter().map(|r| r[4..].to_vec()).collect()
}

/// Compare two tables bit for bit; the largest relative difference when they are not equal.
fn assert_bits(what: &str, got: &[Vec<f64>], want: &[Vec<f64>], names: &[String]) {
    assert_eq!(got.len(), want.len(), "{what}: row count");
    let mut worst = (0.0f64, 0, 0);
    let mut unequal = 0;
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert_eq!(g.len(), w.len());
        for (k, (a, b)) in g.iter().zip(w).enumerate() {
            if a.to_bits() != b.to_bits() {
                unequal += 1;
                let r = (a - b).abs() / b.abs().max(1.0);
                if r.is_nan() || r > worst.0 {
                    worst = (r, i, k);
                }
            }
        }
    }
    assert!(
        unequal == 0,
        "{what}: {unequal} values differ; largest relative difference {:e} at row {}, {}",
        worst.0,
        worst.1,
        names[worst.2]
    );
}

fn column_names(lines: &[String]) -> Vec<String> {
    let mut n: Vec<String> = ["Fx", "Fy", "Fz", "Mz"].map(String::from).to_vec();
    n.extend(lines.iter().map(|l| format!("T_{l}")));
    n
}

/// The outputs are not trivial: each of `Fx, Fy, Mz` spans at least `min_span`.
fn assert_moves(rows: &[Vec<f64>], min_span: [f64; 3]) {
    for (k, (c, s)) in [(0, min_span[0]), (1, min_span[1]), (3, min_span[2])]
        .into_iter()
        .enumerate()
    {
        let lo = rows.iter().map(|r| r[c]).fold(f64::INFINITY, f64::min);
        let hi = rows.iter().map(|r| r[c]).fold(f64::NEG_INFINITY, f64::max);
        assert!(hi - lo > s, "output {k}: span {} <= {s}", hi - lo);
    }
}

#[test]
fn lumped_mass_three_dof_equals_mooring_simulate() {
    let imp = import();
    let lines = line_names(&imp);
    assert_eq!(lines.len(), 8);
    let dir = tempfile::tempdir().unwrap();
    let (csv, m) = through_csv(&motion(300.0, 0.1), dir.path(), "motion.csv");
    let want = simulate(&system(&imp), &csv, &lines);
    let mut inst = start(&imp, LUMPED_MASS, true, &m);
    let got = run(&mut inst, &m, &output_vrs(lines.len()), 0);
    assert_bits(
        "lumped mass vs mooring simulate",
        &got,
        &want,
        &column_names(&lines),
    );
    assert_moves(&got, [1e4, 1e4, 1e5]);
    eprintln!(
        "lumped mass, 3 DOF: {} samples x {} outputs bit-identical to `mooring simulate`",
        got.len(),
        got[0].len()
    );
}

#[test]
fn lumped_mass_with_estimated_accelerations_equals_mooring_simulate_on_the_estimates() {
    let imp = import();
    let lines = line_names(&imp);
    let dir = tempfile::tempdir().unwrap();
    let (_, m) = through_csv(&motion(60.0, 0.1), dir.path(), "motion.csv");
    let mut vrs = output_vrs(lines.len());
    vrs.extend([VR_A_USED, VR_AY_USED, VR_R_DOT_USED]);
    let mut inst = start(&imp, LUMPED_MASS, false, &m);
    let got = run(&mut inst, &m, &vrs, 0);
    // The accelerations the FMU used are its backward differences of the velocities.
    let q = m.sway_yaw.as_ref().unwrap();
    let mut est = m.clone();
    let e = est.sway_yaw.as_mut().unwrap();
    for (i, row) in got.iter().enumerate() {
        let used = &row[row.len() - 3..];
        let want = if i == 0 {
            [0.0; 3]
        } else {
            let h = m.t[i] - m.t[i - 1];
            [
                (m.v[i] - m.v[i - 1]) / h,
                (q.vy[i] - q.vy[i - 1]) / h,
                (q.r[i] - q.r[i - 1]) / h,
            ]
        };
        for k in 0..3 {
            assert_eq!(used[k].to_bits(), want[k].to_bits(), "sample {i}, dof {k}");
        }
        est.a[i] = used[0];
        e.ay[i] = used[1];
        e.r_dot[i] = used[2];
    }
    // They differ from the exact accelerations of the file (the estimator path is exercised).
    assert!(got.iter().zip(&m.a).any(|(r, a)| r[r.len() - 3] != *a));
    let (csv, est) = through_csv(&est, dir.path(), "estimated.csv");
    let want = simulate(&system(&imp), &csv, &lines);
    let n = lines.len() + 4;
    let got: Vec<Vec<f64>> = got.iter().map(|r| r[..n].to_vec()).collect();
    assert_bits(
        "lumped mass, estimated accelerations, vs mooring simulate on them",
        &got,
        &want,
        &column_names(&lines),
    );
    // And the FMU driven with those accelerations as inputs gives the same.
    let mut inst = start(&imp, LUMPED_MASS, true, &est);
    let direct = run(&mut inst, &est, &output_vrs(lines.len()), 0);
    assert_bits("estimates as inputs", &direct, &got, &column_names(&lines));
}

#[test]
fn quasi_static_three_dof_equals_mooring_static_at_every_pose() {
    let imp = import();
    let lines = line_names(&imp);
    let dir = tempfile::tempdir().unwrap();
    let (_, m) = through_csv(&motion(120.0, 2.0), dir.path(), "motion.csv");
    let vrs = output_vrs(lines.len());
    let q = m.sway_yaw.as_ref().unwrap();
    let mut want = Vec::with_capacity(m.len());
    for i in 0..m.len() {
        let pose = format!("{},{},{}", m.x[i], q.y[i], q.psi[i]);
        let out = std::process::Command::new(common::mooring_bin())
            .args(["static", "--system"])
            .arg(system(&imp))
            .args(["--pose", &pose])
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let (header, rows) = read_csv(&String::from_utf8(out.stdout).unwrap());
        assert_eq!(&header[3..], &column_names(&lines)[..]);
        want.push(rows[0][3..].to_vec());
    }
    for use_a in [true, false] {
        let mut inst = start(&imp, QUASI_STATIC, use_a, &m);
        let got = run(&mut inst, &m, &vrs, 0);
        assert_bits(
            &format!("quasi-static (use_acceleration_input {use_a}) vs mooring static --pose"),
            &got,
            &want,
            &column_names(&lines),
        );
        assert_moves(&got, [1e4, 1e4, 1e5]);
    }
}

/// Run to `t1`, save; run to `t2` (the reference); set the state back and run again; serialize
/// the state, deserialize it into the same and into a fresh instance, run again: every output
/// (and the accelerations used) bit for bit the reference.
#[test]
fn state_get_set_serialize_continue_bit_identically_in_three_dof() {
    let imp = import();
    let lines = line_names(&imp);
    let dir = tempfile::tempdir().unwrap();
    let (_, m) = through_csv(&motion(40.0, 0.1), dir.path(), "motion.csv");
    let mut vrs = output_vrs(lines.len());
    vrs.extend([VR_A_USED, VR_AY_USED, VR_R_DOT_USED]);
    let mut names = column_names(&lines);
    names.extend(["a_used", "ay_used", "r_dot_used"].map(String::from));
    for model in [LUMPED_MASS, QUASI_STATIC] {
        for use_a in [true, false] {
            let mut inst = start(&imp, model, use_a, &m);
            let t1 = m.len() / 3;
            for i in 0..t1 {
                set_inputs(&mut inst, &m, i);
                inst.do_step(m.t[i], m.t[i + 1] - m.t[i], true).unwrap();
            }
            let saved = inst.get_fmu_state().unwrap();
            let bytes = inst.serialize_fmu_state(&saved).unwrap();
            let reference = run(&mut inst, &m, &vrs, t1);

            inst.set_fmu_state(&saved).ok().expect("fmi2SetFMUstate");
            let again = run(&mut inst, &m, &vrs, t1);

            let back = inst.deserialize_fmu_state(&bytes).unwrap();
            inst.set_fmu_state(&back).ok().expect("fmi2SetFMUstate");
            let from_bytes = run(&mut inst, &m, &vrs, t1);

            // A fresh instance (instantiated, nothing else) takes the serialized state.
            let mut fresh = imp
                .instantiate_cs("fresh", false, true)
                .expect("instantiate");
            let st = fresh.deserialize_fmu_state(&bytes).unwrap();
            fresh.set_fmu_state(&st).ok().expect("fmi2SetFMUstate");
            let fresh_run = run(&mut fresh, &m, &vrs, t1);

            for (what, v) in [
                ("set", &again),
                ("deserialize", &from_bytes),
                ("fresh instance", &fresh_run),
            ] {
                assert_bits(
                    &format!("model {model}, use_acceleration_input {use_a}, {what}"),
                    v,
                    &reference,
                    &names,
                );
            }
            // The outputs depend on the state: the reference is not a constant.
            assert!(reference.windows(2).any(|w| w[0][0] != w[1][0]));
        }
    }
}
