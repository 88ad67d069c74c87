//! The equivalent model of a spread: the paper's two-line systems line by line
//! against the vessel-level memory model, spread8's symmetries, synthetic recovery of a
//! transverse term, the vertical remainder, the version-3 file (and one written before the
//! vertical remainder) and the state round trip.

use mooring_fmu::identification::coefficients::CoefficientError;
use mooring_fmu::identification::memory::file::ModelFile;
use mooring_fmu::identification::memory::filters::{filter_record, FilterBank};
use mooring_fmu::identification::memory::identify::{identify_memory_record, MemoryOptions};
use mooring_fmu::identification::memory::model::MemoryModel;
use mooring_fmu::identification::metrics::metrics;
use mooring_fmu::identification::pipeline::{drift_setup, identify_memory};
use mooring_fmu::identification::signal::{Component, Multisine, Signal};
use mooring_fmu::identification::spread::composed::{run_motion, SpreadEquivalent};
use mooring_fmu::identification::spread::file::SpreadFile;
use mooring_fmu::identification::spread::identify::{LineSetup, DEFAULT_DRIFT, DEFAULT_PEAK};
use mooring_fmu::identification::spread::line_model::transverse_terms;
use mooring_fmu::identification::spread::lines::SpreadLine;
use mooring_fmu::identification::spread::record::PlanarSignal;
use mooring_fmu::identification::spread::system::{identify_spread, SpreadFit};
use mooring_fmu::identification::spread::validate::{
    validate, validate_samples, validation_motion,
};
use mooring_fmu::io::config::SystemConfig;
use mooring_fmu::io::dataset::Dataset;
use mooring_fmu::model::ForceModel;
use mooring_fmu::model::Surge;
use mooring_fmu::physics::kinematics::VesselMotion;
use mooring_fmu::physics::line_step::Isa;
use mooring_fmu::physics::statics::Loads;

fn system(name: &str) -> SystemConfig {
    SystemConfig::from_file(format!(
        "{}/examples/{name}.json",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

/// A shortened identification (200 s after the ramp) to keep the tests quick.
fn short_fit(name: &str) -> SpreadFit {
    let setup = LineSetup::new(DEFAULT_DRIFT, DEFAULT_PEAK, DEFAULT_PEAK, 200.0);
    identify_spread(&system(name), &setup, &MemoryOptions::default(), &|_, _| {}).unwrap()
}

/// Samples of `motion` every 0.1 s over `[0, duration]`.
fn samples(motion: &PlanarSignal, duration: f64) -> (Vec<f64>, Vec<VesselMotion>) {
    let t: Vec<f64> = (0..=(duration / 0.1) as usize)
        .map(|k| k as f64 * 0.1)
        .collect();
    let m = t.iter().map(|&t| motion.eval(t)).collect();
    (t, m)
}

fn drift_and_multisine(period: f64, amplitude: f64, f0: f64, peak: f64) -> Signal {
    let m = Multisine {
        harmonics: 40,
        f0,
        df: 0.005,
        amplitude: 1.0,
    };
    Signal {
        components: vec![
            Component::Sine {
                period,
                amplitude,
                phase: 0.3,
            },
            Component::Multisine(Multisine {
                amplitude: peak / m.unit_peak(),
                ..m
            }),
        ],
        ramp: 20.0,
    }
}

/// For the paper's two-line systems in pure surge, the line-by-line model (one line
/// identified alone, in-line and transverse) reproduces the vessel-level memory model's
/// identification accuracy: NRMSE of `Fx = -R` on the vessel-level identification record
/// within 5 points of the vessel-level model's own.
#[test]
fn paper_systems_line_by_line_match_the_vessel_level_model() {
    for name in ["slack", "moderate", "taut"] {
        let cfg = system(name);
        let setup = drift_setup(100.0, 20.0);
        let vessel = identify_memory(&cfg, &setup, &MemoryOptions::default(), &|_| {}).unwrap();
        let fit = identify_spread(
            &cfg,
            &LineSetup::default(),
            &MemoryOptions::default(),
            &|_, _| {},
        )
        .unwrap();
        assert_eq!(fit.fits.len(), 1, "{name}: the two lines are one model");
        let rec = &vessel.record;
        let motion: Vec<VesselMotion> = rec
            .surge
            .iter()
            .map(|s| VesselMotion::surge(s.x, s.v, s.a))
            .collect();
        let loads = run_motion(&mut fit.model(), &rec.t, &motion).unwrap();
        let w0 = rec.t.partition_point(|&t| t < setup.fit_start);
        let w1 = rec.t.partition_point(|&t| t < setup.fit_end);
        let composed: Vec<f64> = loads[w0..w1].iter().map(|l| -l.fx).collect();
        let line = metrics(&rec.r[w0..w1], &composed).unwrap().nrmse;
        let own = vessel.fit.report.metrics.nrmse;
        println!("{name}: vessel-level NRMSE {own:.4}, line by line {line:.4}");
        assert!(
            (line - own).abs() < 0.05,
            "{name}: line by line {line:.4} vs vessel-level {own:.4}"
        );
    }
}

fn force_scale(loads: &[Loads]) -> f64 {
    loads
        .iter()
        .map(|l| l.tensions.iter().sum::<f64>())
        .fold(0.0, f64::max)
}

/// spread8 is symmetric about the x axis and under a half turn: the composed model's `Fy` on
/// a pure surge motion is zero, and a pure yaw motion gives `Mz` with `Fx = Fy = 0`, to
/// rounding relative to the force scale (the sum of the tensions).
#[test]
fn spread8_symmetries() {
    let fit = short_fit("spread8");
    assert_eq!(fit.fits.len(), 1, "spread8's eight lines are one model");
    let surge = PlanarSignal {
        x: Some(drift_and_multisine(100.0, 15.0, 0.05, 2.0)),
        y: None,
        psi: None,
    };
    let (t, m) = samples(&surge, 300.0);
    let loads = run_motion(&mut fit.model(), &t, &m).unwrap();
    let scale = force_scale(&loads);
    let fx = loads.iter().fold(0.0f64, |p, l| p.max(l.fx.abs()));
    let fy = loads.iter().fold(0.0f64, |p, l| p.max(l.fy.abs()));
    println!("surge: max |Fx| {fx:.4e}, max |Fy| {fy:.4e}, scale {scale:.4e}");
    assert!(fx > 1e-3 * scale, "surge gives Fx");
    assert!(fy <= 1e-12 * scale, "surge: Fy {fy} of {scale}");
    let yaw = PlanarSignal {
        x: None,
        y: None,
        psi: Some(drift_and_multisine(150.0, 0.04, 0.05, 0.01)),
    };
    let (t, m) = samples(&yaw, 300.0);
    let loads = run_motion(&mut fit.model(), &t, &m).unwrap();
    let scale = force_scale(&loads);
    let fx = loads.iter().fold(0.0f64, |p, l| p.max(l.fx.abs()));
    let fy = loads.iter().fold(0.0f64, |p, l| p.max(l.fy.abs()));
    let mz = loads.iter().fold(0.0f64, |p, l| p.max(l.mz.abs()));
    println!("yaw: max |Fx| {fx:.4e}, |Fy| {fy:.4e}, |Mz| {mz:.4e}, scale {scale:.4e}");
    assert!(mz > 1e-3 * scale * 10.0, "yaw gives Mz");
    assert!(
        fx <= 1e-12 * scale && fy <= 1e-12 * scale,
        "yaw: Fx {fx}, Fy {fy}"
    );
}

/// Deterministic noise in [-1, 1).
fn lcg(state: &mut u64) -> f64 {
    *state = state
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    ((*state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
}

/// Forces from a known transverse model (filters of 1 and 6 s, drag, inertia, filtered and
/// offset-dependent terms) plus noise of 1e-3 of their standard deviation: the
/// identification finds the time constants and the coefficients.
#[test]
fn synthetic_recovery_of_a_transverse_model() {
    let setup = LineSetup::default();
    let (x_sig, w_sig) = (
        setup.motion.x.clone().unwrap(),
        setup.motion.y.clone().unwrap(),
    );
    let t: Vec<f64> = (0..(setup.fit_end / setup.output_dt) as usize)
        .map(|k| k as f64 * setup.output_dt)
        .collect();
    // Transverse variables: x the in-line offset, v, a the transverse velocity, acceleration.
    let surge: Vec<Surge> = t
        .iter()
        .map(|&t| {
            let (x, w) = (x_sig.eval(t), w_sig.eval(t));
            Surge {
                x: x.x,
                v: w.v,
                a: w.a,
            }
        })
        .collect();
    let terms = transverse_terms(2);
    let mut c = vec![0.0; terms.len()];
    c[0] = 4.0e4; // w
    c[1] = 2.0e4; // a_w
    c[2] = 3.0e4; // w^3
    c[3] = 500.0; // w x
    c[6] = -2.5e4; // y1
    c[7] = 300.0; // y1 x
    c[9] = 1.5e4; // y2
    let truth = MemoryModel::new(
        None,
        FilterBank::new(vec![1.0, 6.0]).unwrap(),
        terms.clone(),
        c.clone(),
    )
    .unwrap();
    let v: Vec<f64> = surge.iter().map(|s| s.v).collect();
    let a: Vec<f64> = surge.iter().map(|s| s.a).collect();
    let z1 = filter_record(1.0, &t, &v, &a);
    let z2 = filter_record(6.0, &t, &v, &a);
    let clean: Vec<f64> = (0..t.len())
        .map(|k| truth.remainder(surge[k], &[z1[k], z2[k]]))
        .collect();
    let m = clean.iter().sum::<f64>() / clean.len() as f64;
    let sd = (clean.iter().map(|r| (r - m).powi(2)).sum::<f64>() / clean.len() as f64).sqrt();
    let mut state = 7u64;
    let r: Vec<f64> = clean
        .iter()
        .map(|r| r + 1e-3 * sd * lcg(&mut state))
        .collect();
    let rec = Dataset { t, surge, r };
    let opts = MemoryOptions {
        statics: false,
        even: Some(false),
        terms: Some(terms),
        ..MemoryOptions::default()
    };
    let f = identify_memory_record(None, &rec, setup.fit_start, setup.fit_end, &opts).unwrap();
    assert_eq!(f.model.filters().taus(), &[1.0, 6.0]);
    let nrmse = f.report.metrics.nrmse;
    println!("transverse synthetic: NRMSE {nrmse:.3e}");
    // Uniform noise of half-width 1e-3 sd has an RMS of 1e-3 sd / sqrt(3) = 5.77e-4 sd.
    assert!(
        nrmse < 0.7e-3,
        "NRMSE {nrmse} not at the noise level 5.8e-4"
    );
    assert!(
        nrmse > 0.45e-3,
        "NRMSE {nrmse} below the noise: overfitted?"
    );
    for (k, (&got, &want)) in f.model.coefficients().iter().zip(&c).enumerate() {
        if want != 0.0 {
            assert!(
                (got - want).abs() < 0.02 * want.abs(),
                "coefficient {k}: {got} vs {want}"
            );
        }
    }
}

/// The loads evaluate the lines of one model together, in runs of eight lines: on twelve
/// lines of two models, interleaved, they are bit for bit the sums, in line order, of the
/// twelve one-line models' loads (the same states: the same motion history). The range
/// watch, which takes the frames of a run together too, finds the largest of the one-line
/// models' terms, the first line of equal ones (a zero bound skipped); a model watching its
/// range finds the same at the start of each advance, from the frames it advances with.
#[test]
fn lines_evaluated_together_equal_one_by_one() {
    let fit = short_fit("turret3");
    let whole = fit.model();
    let m0 = whole.models()[0].clone();
    let scale = |c: &[f64], f: f64| -> Vec<f64> { c.iter().map(|c| c * f).collect() };
    let m1 = m0
        .with_coefficients(&scale(&m0.coefficients(), 0.7))
        .unwrap();
    let span = m0.span();
    let lines: Vec<SpreadLine> = (0..12)
        .map(|i| {
            let a = 2.0 * std::f64::consts::PI * i as f64 / 12.0;
            let (s, c) = a.sin_cos();
            let fair = [20.0 * c, 20.0 * s, -10.0];
            let reach = span + 20.0 + 3.0 * (i % 5) as f64;
            SpreadLine {
                name: format!("l{i}"),
                model: usize::from(matches!(i % 5, 1 | 3)),
                anchor: [reach * c, reach * s, -135.0],
                fairlead: fair,
            }
        })
        .collect();
    let origin = [0.0, 0.0, 0.0];
    let models = vec![m0, m1];
    let mut together = SpreadEquivalent::new(models.clone(), &lines, origin).unwrap();
    let mut alone: Vec<SpreadEquivalent> = lines
        .iter()
        .map(|l| SpreadEquivalent::new(models.clone(), std::slice::from_ref(l), origin).unwrap())
        .collect();
    let (t, m) = samples(&validation_motion(), 100.0);
    together.initialize(&m[0]).unwrap();
    alone.iter_mut().for_each(|a| a.initialize(&m[0]).unwrap());
    let empty = || Loads {
        fx: 0.0,
        fy: 0.0,
        fz: 0.0,
        mz: 0.0,
        tensions: Vec::new(),
    };
    let bounds = [[9.0, 0.9, 0.4, 0.7, 0.3], [11.0, 0.0, 0.5, 1.1, 0.25]];
    assert!(together.clone().watching(bounds[..1].to_vec()).is_err());
    let mut watched = together.clone().watching(bounds.to_vec()).unwrap();
    assert_eq!(watched.start_range_ratio(), None, "no advance yet");
    assert_eq!(together.start_range_ratio(), None, "not watching");
    let mut winners = std::collections::BTreeSet::new();
    for i in 0..t.len() - 1 {
        let got = together.range(&bounds, &m[i]).unwrap();
        let mut want = (0.0, 0, 0, 0.0, 0.0);
        for (k, a) in alone.iter().enumerate() {
            let r = a.range(&bounds, &m[i]).unwrap();
            if r.ratio > want.0 {
                want = (r.ratio, k, r.variable, r.value, r.bound);
            }
        }
        let bits5 = |r: (f64, usize, usize, f64, f64)| {
            (r.0.to_bits(), r.1, r.2, r.3.to_bits(), r.4.to_bits())
        };
        assert_eq!(
            bits5((got.ratio, got.line, got.variable, got.value, got.bound)),
            bits5(want),
            "sample {i}"
        );
        winners.insert((got.line, got.variable));
        let mut got = empty();
        together.loads(&m[i], &mut got).unwrap();
        let mut want = empty();
        for a in &alone {
            let mut one = empty();
            a.loads(&m[i], &mut one).unwrap();
            want.fx += one.fx;
            want.fy += one.fy;
            want.fz += one.fz;
            want.mz += one.mz;
            want.tensions.extend(one.tensions);
        }
        assert_eq!(bits(&[got]), bits(&[want]), "sample {i}");
        together.advance(&m[i], t[i + 1] - t[i]).unwrap();
        // The watching model's advance finds the range at its start from its own frames:
        // what `range` finds, bit for bit, and the same states.
        watched.advance(&m[i], t[i + 1] - t[i]).unwrap();
        let (own, want) = (
            watched.start_range().unwrap(),
            together.range(&bounds, &m[i]).unwrap(),
        );
        assert_eq!(
            bits5((own.ratio, own.line, own.variable, own.value, own.bound)),
            bits5((want.ratio, want.line, want.variable, want.value, want.bound)),
            "sample {i}"
        );
        assert_eq!(watched.start_range_ratio(), Some(want.ratio));
        assert_eq!(watched.save_state(), together.save_state());
        alone
            .iter_mut()
            .for_each(|a| a.advance(&m[i], t[i + 1] - t[i]).unwrap());
    }
    // The largest term moved between lines of both runs and between variables.
    assert!(winners.iter().any(|w| w.0 < 8) && winners.iter().any(|w| w.0 >= 8));
    assert!(
        winners
            .iter()
            .map(|w| w.1)
            .collect::<std::collections::BTreeSet<_>>()
            .len()
            > 1
    );
    println!("largest terms (line, variable): {winners:?}");
}

fn bits(l: &[Loads]) -> Vec<u64> {
    l.iter()
        .flat_map(|l| {
            [l.fx, l.fy, l.fz, l.mz]
                .into_iter()
                .chain(l.tensions.iter().copied())
                .map(f64::to_bits)
                .collect::<Vec<_>>()
        })
        .collect()
}

/// The version-3 file reads back to bit-identical predictions; a bad file is refused with a
/// clear message; the surge-only reader refuses version 3 clearly; the state round trip
/// continues bit-identically.
#[test]
fn file_round_trip_and_state() {
    let fit = short_fit("turret3");
    let file = SpreadFile::from_fit(&fit);
    let text = file.to_json_string();
    let back = SpreadFile::from_json_str(&text, None).unwrap();
    assert_eq!(back, file);
    let (t, m) = samples(&validation_motion(), 200.0);
    let a = run_motion(&mut fit.model(), &t, &m).unwrap();
    let b = run_motion(&mut back.model().unwrap(), &t, &m).unwrap();
    assert_eq!(bits(&a), bits(&b));
    // Bad files.
    let err = |f: &SpreadFile| -> CoefficientError {
        SpreadFile::from_json_str(&f.to_json_string(), None).unwrap_err()
    };
    let mut bad = file.clone();
    bad.lines[1].model = 1;
    assert!(err(&bad).message.contains("lines"), "{}", err(&bad).message);
    let mut bad = file.clone();
    bad.models[0].span += 1.0;
    assert!(err(&bad).message.contains("span"), "{}", err(&bad).message);
    let mut bad = file.clone();
    bad.models[0].transverse.coefficients.pop();
    assert!(
        err(&bad).message.contains("transverse"),
        "{}",
        err(&bad).message
    );
    let mut bad = file.clone();
    let v = bad.models[0].vertical_remainder.as_mut().unwrap();
    v.remainder.filters.time_constants[0] *= 2.0;
    assert!(
        err(&bad).message.contains("in-line model's"),
        "{}",
        err(&bad).message
    );
    assert!(SpreadFile::from_json_str("{\"version\": 2}", None).is_err());
    let e = ModelFile::from_json_str(&text, None).unwrap_err();
    assert!(e.message.contains("version-3"), "{}", e.message);
    // State: save half way, continue; restore, continue: bit-identical.
    let mut model: SpreadEquivalent = back.model().unwrap();
    let half = t.len() / 2;
    model.initialize(&m[0]).unwrap();
    for i in 0..half {
        model.advance(&m[i], t[i + 1] - t[i]).unwrap();
    }
    let saved = model.save_state();
    assert_eq!(
        saved.len(),
        3 * 4,
        "two in-line and two transverse filters per line"
    );
    let go = |model: &mut SpreadEquivalent| {
        let mut out = Vec::new();
        for i in half..t.len() - 1 {
            let mut l = Loads {
                fx: 0.0,
                fy: 0.0,
                fz: 0.0,
                mz: 0.0,
                tensions: Vec::new(),
            };
            model.loads(&m[i], &mut l).unwrap();
            out.push(l);
            model.advance(&m[i], t[i + 1] - t[i]).unwrap();
        }
        out
    };
    let first = go(&mut model);
    model.restore_state(&saved).unwrap();
    let second = go(&mut model);
    assert_eq!(bits(&first), bits(&second));
    assert!(model.restore_state(&saved[1..]).is_err());
    let mut nan = saved.clone();
    nan[0] = f64::NAN;
    assert!(model.restore_state(&nan).is_err());
}

/// The vertical remainder: fitted with the in-line model's time constants (no state of its
/// own), it takes most of the error off the vertical force of the identification record
/// (turret3's table alone leaves about 70 %); a file written before it (no
/// `vertical_remainder`) still reads, with the vertical force the catenary table's alone:
/// the same `Fx, Fy, Mz` bit for bit, `Fz = -sum V_qs(x_i)`.
#[test]
fn vertical_remainder_and_files_without_it() {
    let fit = short_fit("turret3");
    let f = &fit.fits[0];
    assert_eq!(
        f.vertical_remainder.model.filters().taus(),
        f.inline.model.filters().taus()
    );
    println!(
        "vertical NRMSE: table {:.1} %, table + remainder {:.1} %",
        100.0 * f.vertical.nrmse,
        100.0 * f.vertical_model.nrmse
    );
    assert!(
        f.vertical.nrmse > 0.5,
        "the table alone: {}",
        f.vertical.nrmse
    );
    assert!(
        f.vertical_model.nrmse < 0.5 * f.vertical.nrmse,
        "table + remainder {} against the table {}",
        f.vertical_model.nrmse,
        f.vertical.nrmse
    );
    let file = SpreadFile::from_fit(&fit);
    let mut old: serde_json::Value = serde_json::from_str(&file.to_json_string()).unwrap();
    for m in old["models"].as_array_mut().unwrap() {
        assert!(m
            .as_object_mut()
            .unwrap()
            .remove("vertical_remainder")
            .is_some());
    }
    let old = SpreadFile::from_json_str(&old.to_string(), None).unwrap();
    assert!(old.models[0].vertical_remainder.is_none());
    let (t, m) = samples(&validation_motion(), 100.0);
    let new = run_motion(&mut file.model().unwrap(), &t, &m).unwrap();
    let was = run_motion(&mut old.model().unwrap(), &t, &m).unwrap();
    let table = fit.fits[0].model.vertical();
    let composed = old.model().unwrap();
    let mut moved = 0;
    for (k, (a, b)) in new.iter().zip(&was).enumerate() {
        assert_eq!(
            [a.fx, a.fy, a.mz].map(f64::to_bits),
            [b.fx, b.fy, b.mz].map(f64::to_bits)
        );
        let fz: f64 = (0..composed.line_count())
            .map(|i| {
                -table
                    .eval(composed.line_frame(&m[k], i).unwrap().x)
                    .unwrap()
            })
            .sum();
        assert!((b.fz - fz).abs() <= 1e-9 * fz.abs(), "{} vs {fz}", b.fz);
        moved += usize::from(a.fz != b.fz);
    }
    assert!(
        moved > t.len() / 2,
        "the remainder moves Fz: {moved} samples"
    );
}

/// The loads' line forces compiled for AVX2 and FMA give the portable code's bits (run on a
/// CPU with them; elsewhere both are the portable code).
#[test]
fn loads_on_both_compiled_paths_are_bit_identical() {
    let fit = short_fit("turret3");
    let (t, m) = samples(&validation_motion(), 200.0);
    let portable = run_motion(&mut fit.model().with_isa(Isa::Portable), &t, &m).unwrap();
    let wide = run_motion(&mut fit.model().with_isa(Isa::Avx2Fma), &t, &m).unwrap();
    println!("detected: {:?}", Isa::detect());
    assert_eq!(bits(&portable), bits(&wide));
}

/// `validate_samples` (a motion file's samples, the lumped-mass spread driven by the host loop
/// at constant acceleration between samples) against `validate` (the analytic motion at
/// every sub-step) under the same validation motion sampled every 0.05 s: the same lumped-mass
/// loads to within the sampling's difference, and the same metrics to within a few tenths of
/// a point; too short a window is an error.
#[test]
fn sampled_validation_matches_the_analytic_one() {
    let fit = short_fit("spread8");
    let model = fit.model();
    let cfg = system("spread8");
    let motion = validation_motion();
    let (duration, dt, start) = (240.0, 0.05, 40.0);
    let analytic = validate(&cfg, &model, &motion, duration, dt, start, &|_| {}).unwrap();
    // The record's samples (`i dt`, both ends included).
    let t: Vec<f64> = (0..=(duration / dt).round() as usize)
        .map(|k| k as f64 * dt)
        .collect();
    let m: Vec<VesselMotion> = t.iter().map(|&t| motion.eval(t)).collect();
    let sampled = validate_samples(&cfg, &model, &t, &m, start, &|_| {}).unwrap();
    assert_eq!(sampled.t, analytic.t);
    assert_eq!(sampled.line, analytic.line);
    // The composed and the quasi-static model see the same samples: identical.
    assert_eq!(sampled.equivalent, analytic.equivalent);
    assert_eq!(sampled.quasi_static, analytic.quasi_static);
    // The lumped-mass spread: the vessel between samples extrapolated, not exact.
    let std_fx = {
        let f: Vec<f64> = analytic.lumped.iter().map(|l| l.fx).collect();
        let mean = f.iter().sum::<f64>() / f.len() as f64;
        (f.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / f.len() as f64).sqrt()
    };
    let worst = sampled
        .lumped
        .iter()
        .zip(&analytic.lumped)
        .map(|(a, b)| (a.fx - b.fx).abs())
        .fold(0.0, f64::max);
    println!("sampled vs analytic lumped Fx: worst {worst:.3e} N, std {std_fx:.3e} N");
    assert!(worst > 0.0, "the two drives cannot be identical");
    assert!(
        worst < 0.01 * std_fx,
        "worst {worst} N against std {std_fx} N"
    );
    let (a, s) = (&analytic.equivalent_metrics, &sampled.equivalent_metrics);
    for (name, x, y) in [
        ("Fx", a.fx.nrmse, s.fx.nrmse),
        ("Fy", a.fy.nrmse, s.fy.nrmse),
        ("Mz", a.mz.nrmse, s.mz.nrmse),
    ] {
        assert!(
            (x - y).abs() < 0.003,
            "{name}: NRMSE {x} analytic, {y} sampled"
        );
    }
    let e = validate_samples(&cfg, &model, &t, &m, duration, &|_| {})
        .unwrap_err()
        .to_string();
    assert!(e.contains("fewer than two samples"), "{e}");
}
