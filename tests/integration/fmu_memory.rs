//! The FMU with a version-2 coefficient file (the memory model) and the
//! `quasi_static` mode, loaded with the `fmi` crate's importer.
//!
//! The memory-model FMU is `$MOORING_MEMORY_FMU` (set by `make test` to
//! `target/fmu/MooringMemory.fmu`), the default FMU `$MOORING_FMU`; without them the target
//! directory's, packaged when missing (tests/common, `Fmu`). A missing FMU is never a skip.
//! The range warning's log line is checked through fmpy
//! (tests/python/test_fmu.py), whose logger callback is captured there.

use crate::common;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::traits::{FmiImport, FmiStatus};
use mooring_fmu::fmu::variables::{VR_A, VR_FX, VR_MODEL, VR_RANGE_RATIO, VR_V, VR_X};
use mooring_fmu::identification::memory::file::{MemoryFile, ModelFile};
use mooring_fmu::identification::signal::{Multisine, Signal};
use mooring_fmu::model::host::run_samples;
use mooring_fmu::model::Surge;

fn memory_fmu() -> Fmi2Import {
    fmi::import::from_path::<Fmi2Import>(common::Fmu::Memory.path()).expect("the FMU imports")
}

fn default_fmu() -> Fmi2Import {
    fmi::import::from_path::<Fmi2Import>(common::Fmu::Mooring.path()).expect("the FMU imports")
}

/// The version-2 file baked into the FMU.
fn baked(imp: &Fmi2Import) -> MemoryFile {
    match ModelFile::from_file(imp.archive_path().join("resources/coefficients.json")).unwrap() {
        ModelFile::Memory(f) => *f,
        ModelFile::Equivalent(_) => panic!("MOORING_MEMORY_FMU holds a version-1 file"),
    }
}

/// The identification motion (drift 100 s / 20 m plus the default multisine, ramped in over
/// 20 s).
fn signal() -> Signal {
    Signal::identification(100.0, 20.0, Some(Multisine::with_peak(3.0)), 20.0)
}

fn start(imp: &Fmi2Import, kind: i32, first: Surge) -> InstanceCS {
    start_at(imp, kind, first, 0.0)
}

fn start_at(imp: &Fmi2Import, kind: i32, first: Surge, t0: f64) -> InstanceCS {
    let mut inst = imp
        .instantiate_cs("memory", false, true)
        .expect("instantiate");
    inst.set_integer(&[VR_MODEL], &[kind]).unwrap();
    inst.setup_experiment(None, t0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    set(&mut inst, first);
    inst.exit_initialization_mode().unwrap();
    inst
}

fn set(inst: &mut InstanceCS, s: Surge) {
    inst.set_real(&[VR_X, VR_V, VR_A], &[s.x, s.v, s.a])
        .unwrap();
}

fn get(inst: &mut InstanceCS, vr: u32) -> f64 {
    let mut o = [0.0];
    inst.get_real(&[vr], &mut o).unwrap();
    o[0]
}

/// The host loop over the communication points `t` (inputs from `sig`): set the inputs, read
/// Fx, step to the next point. From point `from` on.
fn run(inst: &mut InstanceCS, sig: &Signal, t: &[f64], from: usize) -> Vec<f64> {
    let mut out = Vec::with_capacity(t.len());
    for i in from..t.len() {
        set(inst, sig.eval(t[i]));
        out.push(get(inst, VR_FX));
        if i + 1 < t.len() {
            inst.do_step(t[i], t[i + 1] - t[i], true).unwrap();
        }
    }
    out
}

fn grid(duration: f64, h: f64) -> Vec<f64> {
    (0..=(duration / h).round() as usize)
        .map(|i| i as f64 * h)
        .collect()
}

#[test]
fn memory_equivalent_mode_equals_the_library_model() {
    let imp = memory_fmu();
    let file = baked(&imp);
    let sig = signal();
    let t = grid(300.0, 0.1);
    let surge: Vec<Surge> = t.iter().map(|&t| sig.eval(t)).collect();
    let mut model = file.model().unwrap();
    let want = run_samples(&mut model, &t, &surge, &|_| {}).unwrap();
    let mut inst = start(&imp, 1, surge[0]);
    let got = run(&mut inst, &sig, &t, 0);
    let worst = got
        .iter()
        .zip(&want)
        .map(|(g, w)| (g + w).abs() / w.abs().max(1.0))
        .fold(0.0, f64::max);
    eprintln!("memory FMU vs MemoryModel: worst relative difference {worst:e}");
    assert!(worst <= 1e-12, "worst relative difference {worst:e}");
    let span = want.iter().cloned().fold(f64::MIN, f64::max)
        - want.iter().cloned().fold(f64::MAX, f64::min);
    assert!(span > 1e5, "a non-trivial force: span {span} N");
    // The filters matter: the same file without them (z held at 0) differs.
    assert!(file.terms.iter().any(|t| t[3..].iter().any(|e| *e > 0)));
}

#[test]
fn memory_state_get_set_serialize_continue_bit_identically() {
    let imp = memory_fmu();
    let sig = signal();
    let t = grid(80.0, 0.1);
    let half = t.len() / 2;
    let mut inst = start(&imp, 1, sig.eval(0.0));
    run(&mut inst, &sig, &t[..=half], 0);
    let saved = inst.get_fmu_state().unwrap();
    let bytes = inst.serialize_fmu_state(&saved).unwrap();
    let reference = run(&mut inst, &sig, &t, half);
    inst.set_fmu_state(&saved).ok().expect("set_fmu_state");
    let again = run(&mut inst, &sig, &t, half);
    let st = inst.deserialize_fmu_state(&bytes).unwrap();
    inst.set_fmu_state(&st).ok().expect("set_fmu_state");
    let from_bytes = run(&mut inst, &sig, &t, half);
    let mut other = start(&imp, 1, Surge::default());
    let st = other.deserialize_fmu_state(&bytes).unwrap();
    other.set_fmu_state(&st).ok().expect("set_fmu_state");
    let other_run = run(&mut other, &sig, &t, half);
    // A fresh run from the start differs from the continuation if the state were lost:
    // an instance restarted at the half-way inputs (filters at rest at v) is not the same.
    let mut fresh = start_at(&imp, 1, sig.eval(t[half]), t[half]);
    let restarted = run(&mut fresh, &sig, &t, half);
    assert!(
        restarted
            .iter()
            .zip(&reference)
            .any(|(a, b)| (a - b).abs() > 1.0),
        "the filter states carry information"
    );
    for (name, v) in [
        ("set", &again),
        ("deserialize", &from_bytes),
        ("other instance", &other_run),
    ] {
        assert_eq!(v.len(), reference.len());
        for (a, b) in v.iter().zip(&reference) {
            assert_eq!(a.to_bits(), b.to_bits(), "{name}");
        }
    }
}

/// Variable communication steps against fixed ones. Within a step the model extrapolates the
/// fairlead at the step's constant acceleration, so its filter input differs from the true
/// velocity by at most `J h^2 / 2` (`J` the largest |jerk| of the motion, `h` the step); a
/// first-order low pass has unit gain and no overshoot, so its state errs by at most as much.
/// Two runs with largest steps `h1`, `h2` hence differ by at most `J (h1^2 + h2^2) / 2` in
/// each `z_k`, and `Fx` by at most `sum_k |dR/dz_k| J (h1^2 + h2^2) / 2` (the terms are
/// linear in each `z_k`: `dR/dz_k` is evaluated exactly at each compared point).
#[test]
fn variable_steps_agree_with_fixed_within_the_filter_discretisation_error() {
    let imp = memory_fmu();
    let file = baked(&imp);
    let model = file.model().unwrap();
    let m = file.filters.time_constants.len();
    let sig = signal();
    let duration = 200.0f64;
    // Both grids in blocks of 0.5 s with the same block ends (bit for bit): the fixed one
    // in steps of 0.1 s, the variable one in a varying pattern, largest step 0.3 s.
    let patterns: [&[f64]; 4] = [
        &[0.05, 0.15, 0.3],
        &[0.2, 0.2, 0.1],
        &[0.3, 0.05, 0.05, 0.1],
        &[0.01, 0.09, 0.25, 0.15],
    ];
    let blocks = (duration / 0.5).round() as usize;
    let build = |pattern: &dyn Fn(usize) -> &'static [f64]| {
        let (mut t, mut ends) = (vec![0.0], vec![0]);
        for b in 0..blocks {
            let p = pattern(b);
            let mut acc = 0.0;
            for h in &p[..p.len() - 1] {
                acc += h;
                t.push(0.5 * b as f64 + acc);
            }
            t.push(0.5 * (b + 1) as f64);
            ends.push(t.len() - 1);
        }
        (t, ends)
    };
    let (fixed, fixed_ends) = build(&|_| &[0.1, 0.1, 0.1, 0.1, 0.1]);
    let (variable, variable_ends) = build(&|b| patterns[b % patterns.len()]);
    let largest = |t: &[f64]| t.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max);
    let (h_fix, h_var) = (largest(&fixed), largest(&variable));
    assert!((h_var - 0.3).abs() < 1e-9 && (h_fix - 0.1).abs() < 1e-9);
    for t in &file.terms {
        assert!(t[3..].iter().sum::<u8>() <= 1, "terms linear in the z's");
    }
    let mut a = start(&imp, 1, sig.eval(0.0));
    let fx_fixed = run(&mut a, &sig, &fixed, 0);
    let mut b = start(&imp, 1, sig.eval(0.0));
    let fx_var = run(&mut b, &sig, &variable, 0);
    // Largest |jerk| by differences of the analytic acceleration (1 ms), 5% margin.
    let fine = grid(duration, 1e-3);
    let jerk = fine
        .windows(2)
        .map(|w| ((sig.eval(w[1]).a - sig.eval(w[0]).a) / (w[1] - w[0])).abs())
        .fold(0.0, f64::max)
        * 1.05;
    let dz = jerk * (h_fix.powi(2) + h_var.powi(2)) / 2.0;
    // The filter states of the fixed run, for dR/dz at each compared point.
    let surge: Vec<Surge> = fixed.iter().map(|&t| sig.eval(t)).collect();
    let mut probe = model.clone();
    use mooring_fmu::model::ForceModel;
    probe.initialize(&surge[0].motion()).unwrap();
    let (mut compared, mut worst_ratio, mut worst_diff) = (0, 0.0f64, 0.0f64);
    let mut next = 0;
    for (i, &t) in fixed.iter().enumerate() {
        let z = probe.save_state();
        if next < fixed_ends.len() && fixed_ends[next] == i {
            let j = variable_ends[next];
            next += 1;
            assert_eq!(variable[j].to_bits(), t.to_bits());
            let s = surge[i];
            let mut bound = 0.0;
            for k in 0..m {
                let mut up = z.clone();
                up[k] += 1.0;
                bound += (model.remainder(s, &up) - model.remainder(s, &z)).abs() * dz;
            }
            let diff = (fx_fixed[i] - fx_var[j]).abs();
            assert!(
                diff <= bound + 1e-9 * fx_fixed[i].abs(),
                "t = {t}: |dFx| = {diff} N > bound {bound} N"
            );
            worst_ratio = worst_ratio.max(diff / bound.max(1e-300));
            worst_diff = worst_diff.max(diff);
            compared += 1;
        }
        if i + 1 < fixed.len() {
            probe.advance(&surge[i].motion(), fixed[i + 1] - t).unwrap();
        }
    }
    eprintln!(
        "variable vs fixed steps: {compared} points, jerk {jerk:.3} m/s3, z bound {dz:.3e} m/s, \
         largest |dFx| {worst_diff:.3e} N, largest |dFx| / bound {worst_ratio:.3}"
    );
    assert_eq!(compared, blocks + 1);
    assert!(
        worst_diff > 0.0,
        "the step pattern changes the discretisation"
    );
}

#[test]
fn range_ratio_reports_the_excursion() {
    let imp = memory_fmu();
    let file = baked(&imp);
    let r = &file.identified_range;
    let bound = |i: usize| r.minimum[i].abs().max(r.maximum[i].abs());
    let mut inst = start(&imp, 1, Surge::default());
    let inside = Surge {
        x: 0.5 * bound(0),
        v: 0.2 * bound(1),
        a: -0.9 * bound(2),
    };
    set(&mut inst, inside);
    assert_eq!(get(&mut inst, VR_RANGE_RATIO), 0.9 * bound(2) / bound(2));
    let out = Surge {
        x: -1.3 * bound(0),
        v: 0.0,
        a: 0.0,
    };
    set(&mut inst, out);
    let want = (1.3 * bound(0)).abs() / bound(0);
    assert_eq!(get(&mut inst, VR_RANGE_RATIO), want);
    // Stepping outside the range works (the model extrapolates) and keeps reporting.
    inst.do_step(0.0, 0.1, true).unwrap();
    set(&mut inst, out);
    assert_eq!(get(&mut inst, VR_RANGE_RATIO), want);
    assert!(get(&mut inst, VR_FX).is_finite());
}

#[test]
fn quasi_static_mode_equals_mooring_static() {
    let imp = default_fmu();
    let system = imp.archive_path().join("resources/system.json");
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("static.csv");
    let st = std::process::Command::new(common::mooring_bin())
        .args(["static", "--range", "35", "--points", "71", "--system"])
        .arg(&system)
        .arg("-o")
        .arg(&csv)
        .status()
        .unwrap();
    assert!(st.success(), "mooring static failed");
    let text = std::fs::read_to_string(&csv).unwrap();
    let rows: Vec<(f64, f64)> = text
        .lines()
        .skip(1)
        .map(|l| {
            let (x, r) = l.split_once(',').unwrap();
            (x.parse().unwrap(), r.parse().unwrap())
        })
        .collect();
    assert_eq!(rows.len(), 71);
    let mut inst = start(&imp, 3, Surge::default());
    let mut t = 0.0;
    for (x, r) in &rows {
        // Velocity and acceleration do not enter the quasi-static force.
        set(
            &mut inst,
            Surge {
                x: *x,
                v: 0.7,
                a: -0.2,
            },
        );
        let fx = get(&mut inst, VR_FX);
        assert_eq!(fx.to_bits(), (-r).to_bits(), "x = {x}: Fx {fx}, R {r}");
        inst.do_step(t, 0.1, true).unwrap();
        t += 0.1;
    }
    // Not trivial: a stiffening restoring curve over hundreds of kN.
    assert!(rows[70].1 > 1e5 && rows[0].1 < -1e5);
}
