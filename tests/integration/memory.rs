//! The memory model: synthetic recovery, the nine report cases against order 3,
//! the one-line asymmetric system, the version-2 file, the filter step and the static table.

use mooring_fmu::identification::basis::ORDER3;
use mooring_fmu::identification::coefficients::CoefficientFile;
use mooring_fmu::identification::experiment::{simulate_setup, Setup};
use mooring_fmu::identification::fit::fit;
use mooring_fmu::identification::memory::file::{MemoryFile, ModelFile};
use mooring_fmu::identification::memory::filters::FilterBank;
use mooring_fmu::identification::memory::identify::{identify_memory_record, MemoryOptions};
use mooring_fmu::identification::memory::model::MemoryModel;
use mooring_fmu::identification::memory::quasistatic::QuasiStatic;
use mooring_fmu::identification::memory::terms::default_terms;
use mooring_fmu::identification::pipeline::{drift_setup, identify, identify_memory};
use mooring_fmu::io::config::SystemConfig;
use mooring_fmu::io::dataset::Dataset;
use mooring_fmu::model::host::run_samples;
use mooring_fmu::model::{ForceModel, Surge};

fn system(name: &str) -> SystemConfig {
    SystemConfig::from_file(format!(
        "{}/examples/{name}.json",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

/// examples/slack.json with only its west line (anchor at x = -1080 m).
fn west_only() -> SystemConfig {
    let mut cfg = system("slack");
    cfg.lines.retain(|l| l.name == "west");
    assert_eq!(cfg.lines.len(), 1);
    assert!(cfg.lines[0].anchor[0] < 0.0);
    cfg.name = "slack-west".into();
    cfg.validate().unwrap();
    cfg
}

/// Deterministic noise in [-1, 1).
fn lcg(state: &mut u64) -> f64 {
    *state = state
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    ((*state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
}

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

fn std(x: &[f64]) -> f64 {
    let m = mean(x);
    (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / x.len() as f64).sqrt()
}

/// The synthetic record of [`synthetic_recovery_with_two_filters_and_even_terms`]: its
/// experiment, the true model and the record (force with noise of 1e-3 of its std).
fn synthetic_record() -> (Setup, MemoryModel, Dataset) {
    let setup = drift_setup(100.0, 20.0);
    let t: Vec<f64> = (0..=(setup.fit_end / setup.output_dt).round() as usize)
        .map(|k| k as f64 * setup.output_dt)
        .filter(|&t| t < setup.fit_end)
        .collect();
    let surge: Vec<Surge> = t.iter().map(|&t| setup.signal.eval(t)).collect();
    // The truth: taus 1 and 6 s from the grid, odd and even terms, z-products.
    let terms = default_terms(2, true);
    let mut c = vec![0.0; terms.len()];
    c[0] = 2.0e4; // x
    c[1] = 3.0; // x^3
    c[2] = 5.0e4; // v
    c[11] = 1.0e4; // v^3
    c[13] = -3.0e4; // z1
    c[14] = 2.0e3; // z1 x
    c[16] = 4.0e4; // z2
    c[18] = 50.0; // z2 x^2
    c[19] = 1.0e5; // constant
    c[20] = 30.0; // x^2
    c[21] = 8.0e3; // v^2
    let truth = MemoryModel::new(None, FilterBank::new(vec![1.0, 6.0]).unwrap(), terms, c).unwrap();
    let mut run = truth.clone();
    let clean = run_samples(&mut run, &t, &surge, &|_| {}).unwrap();
    let window: Vec<f64> = clean[t.partition_point(|&s| s < setup.fit_start)..].to_vec();
    let noise_level = 1e-3 * std(&window);
    let mut seed = 7u64;
    let r: Vec<f64> = clean
        .iter()
        .map(|v| v + noise_level * 3f64.sqrt() * lcg(&mut seed))
        .collect();
    let rec = Dataset {
        t: t.clone(),
        surge,
        r,
    };
    (setup, truth, rec)
}

#[test]
fn synthetic_recovery_with_two_filters_and_even_terms() {
    let (setup, truth, rec) = synthetic_record();
    let opts = MemoryOptions {
        statics: false,
        even: Some(true),
        ..MemoryOptions::default()
    };
    let f = identify_memory_record(None, &rec, setup.fit_start, setup.fit_end, &opts).unwrap();
    assert_eq!(f.model.filters().taus(), &[1.0, 6.0]);
    let nrmse = f.report.metrics.nrmse;
    println!("synthetic: NRMSE {nrmse:.3e} (noise {:.3e})", 1e-3);
    assert!(nrmse < 1.2e-3, "NRMSE {nrmse} not at the noise level 1e-3");
    assert!(nrmse > 0.8e-3, "NRMSE {nrmse} below the noise: overfitted?");
    // The coefficients of the clean model are recovered.
    for (i, (got, want)) in f
        .model
        .coefficients()
        .iter()
        .zip(truth.coefficients())
        .enumerate()
    {
        let se = f.report.standard_errors[i];
        assert!(
            (got - want).abs() < 6.0 * se + 1e-9 * want.abs(),
            "c{} = {got}, truth {want}, se {se}",
            i + 1
        );
    }
}

/// `tau_tolerance`: the shortest memory among the sets within the tolerance of the best
/// held-out score. A clear winner (the true pair, at the noise level) stays chosen with a
/// small tolerance; with zero the choice is the best-scoring one; with a tolerance every
/// candidate meets, the grid's shortest pair; a negative or NaN tolerance is refused.
#[test]
fn time_constant_parsimony() {
    let (setup, _, rec) = synthetic_record();
    let run = |tol: Option<f64>| {
        let opts = MemoryOptions {
            statics: false,
            even: Some(true),
            tau_tolerance: tol,
            ..MemoryOptions::default()
        };
        identify_memory_record(None, &rec, setup.fit_start, setup.fit_end, &opts)
    };
    let best = run(None).unwrap();
    let scores: Vec<f64> = best.candidates.iter().map(|c| c.1).collect();
    let top = scores.iter().cloned().fold(f64::INFINITY, f64::min);
    let second = scores
        .iter()
        .cloned()
        .filter(|&s| s > top)
        .fold(f64::INFINITY, f64::min);
    assert!(second > 1.05 * top, "the true pair is not a clear winner");
    for tol in [0.0, 0.02] {
        let f = run(Some(tol)).unwrap();
        assert_eq!(f.model.filters().taus(), &[1.0, 6.0], "tolerance {tol}");
        assert_eq!(f.model.coefficients(), best.model.coefficients());
    }
    let all = run(Some(1e9)).unwrap();
    assert!(scores.iter().all(|s| s.is_finite()));
    assert_eq!(all.model.filters().taus(), &[0.3, 0.6]);
    for bad in [-0.01, f64::NAN] {
        let e = run(Some(bad)).unwrap_err().to_string();
        assert!(e.contains("tolerance"), "{e}");
    }
}

#[test]
fn memory_beats_order3_on_the_nine_report_cases() {
    let mut lines = Vec::new();
    for sys in ["slack", "moderate", "taut"] {
        let cfg = system(sys);
        for (period, amp) in [(100.0, 20.0), (100.0, 40.0), (200.0, 40.0)] {
            let setup = drift_setup(period, amp);
            let rec = simulate_setup(&cfg, &setup, &|_| {}).unwrap();
            let w = rec.window(setup.fit_start, setup.fit_end);
            let p3 = fit(&w.surge, &w.r, &ORDER3).unwrap().report.metrics.nrmse;
            let mem = identify_memory_record(
                Some(&cfg),
                &rec,
                setup.fit_start,
                setup.fit_end,
                &MemoryOptions::default(),
            )
            .unwrap();
            let nm = mem.report.metrics.nrmse;
            let line = format!(
                "{sys:9} {period:>3}/{amp:<3} order3 {:6.2}%  memory {:6.2}%  taus {:?}  even {}",
                100.0 * p3,
                100.0 * nm,
                mem.model.filters().taus(),
                mem.even
            );
            println!("{line}");
            lines.push((line, p3, nm));
        }
    }
    for (line, p3, nm) in &lines {
        assert!(nm < p3, "memory not better than order 3: {line}");
    }
}

#[test]
fn one_line_asymmetric_system() {
    let cfg = west_only();
    let setup = drift_setup(100.0, 20.0);
    let id = identify_memory(&cfg, &setup, &MemoryOptions::default(), &|_| {}).unwrap();
    assert!(id.fit.even, "the one-line system's static curve is not odd");
    let w = id.record.window(setup.fit_start, setup.fit_end);
    let p3 = fit(&w.surge, &w.r, &ORDER3).unwrap().report.metrics.nrmse;
    let mut model = id.file.model().unwrap();
    let out = run_samples(&mut model, &id.record.t, &id.record.surge, &|_| {}).unwrap();
    let k0 = id.record.t.partition_point(|&t| t < setup.fit_start);
    let fitted = &out[k0..];
    let (mr, mm) = (mean(&w.r), mean(fitted));
    let nm = id.fit.report.metrics.nrmse;
    println!(
        "one line: mean R {mr:.1} N, model {mm:.1} N, std R {:.1} N; NRMSE order3 {:.1}%, \
         memory {:.2}%, taus {:?}",
        std(&w.r),
        100.0 * p3,
        100.0 * nm,
        id.fit.model.filters().taus()
    );
    assert!(p3 > 1.0, "order 3 was expected to fail here, NRMSE {p3}");
    assert!(nm < 0.25, "memory NRMSE {nm}");
    assert!((mm - mr).abs() < 0.01 * std(&w.r), "mean {mm} vs {mr}");
}

#[test]
fn version2_round_trip_is_bit_identical_and_version1_unchanged() {
    let cfg = west_only();
    let setup = drift_setup(100.0, 20.0);
    let id = identify_memory(&cfg, &setup, &MemoryOptions::default(), &|_| {}).unwrap();
    let text = id.file.to_json_string();
    let back = MemoryFile::from_json_str(&text, None).unwrap();
    assert_eq!(back, id.file, "every field reads back equal");
    let any = ModelFile::from_json_str(&text, None).unwrap();
    let mut a = id.fit.model.clone();
    let mut b = any.model();
    let ra = run_samples(&mut a, &id.record.t, &id.record.surge, &|_| {}).unwrap();
    let rb = run_samples(b.as_mut(), &id.record.t, &id.record.surge, &|_| {}).unwrap();
    assert!(ra.iter().zip(&rb).all(|(x, y)| x.to_bits() == y.to_bits()));
    // Strictness: unknown field, wrong lengths, static part without system.
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["extra"] = serde_json::json!(1);
    assert!(MemoryFile::from_json_str(&v.to_string(), None).is_err());
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["coefficients"].as_array_mut().unwrap().pop();
    assert!(MemoryFile::from_json_str(&v.to_string(), None)
        .unwrap_err()
        .message
        .contains("lengths"));
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v.as_object_mut().unwrap().remove("system");
    assert!(MemoryFile::from_json_str(&v.to_string(), None)
        .unwrap_err()
        .message
        .contains("system"));
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["filters"]["time_constants"].as_array_mut().unwrap().pop();
    assert!(MemoryFile::from_json_str(&v.to_string(), None).is_err());

    // Version 1 through the either-version reader: the same model as before.
    let v1 = identify(&system("slack"), &setup, 3, None, &|_| {}).unwrap();
    let text1 = v1.file.to_json_string();
    let read1 = ModelFile::from_json_str(&text1, None).unwrap();
    let old = CoefficientFile::from_json_str(&text1, None).unwrap();
    assert!(matches!(read1, ModelFile::Equivalent(_)));
    let mut m_old = old.model();
    let mut m_new = read1.model();
    let r_old = run_samples(&mut m_old, &v1.record.t, &v1.record.surge, &|_| {}).unwrap();
    let r_new = run_samples(m_new.as_mut(), &v1.record.t, &v1.record.surge, &|_| {}).unwrap();
    assert!(r_old
        .iter()
        .zip(&r_new)
        .all(|(x, y)| x.to_bits() == y.to_bits()));
    assert_eq!(
        read1.equivalent().unwrap().coefficients(),
        v1.fit.coefficients
    );
}

#[test]
fn filter_step_and_state() {
    let bank = FilterBank::new(vec![0.3, 2.5, 10.0]).unwrap();
    let terms = vec![
        vec![0, 0, 0, 1, 0, 0],
        vec![0, 0, 0, 0, 1, 0],
        vec![0, 0, 0, 0, 0, 1],
    ];
    let mut one = MemoryModel::new(None, bank, terms, vec![1.0, 1.0, 1.0]).unwrap();
    let start = Surge {
        x: 1.0,
        v: 0.4,
        a: -0.3,
    };
    one.initialize(&start.motion()).unwrap();
    assert_eq!(one.save_state(), vec![0.4; 3]);
    let mut two = one.clone();
    for h in [0.05, 0.7, 4.0] {
        let s0 = one.save_state();
        one.advance(&start.motion(), h).unwrap();
        two.restore_state(&s0).unwrap();
        two.advance(&start.motion(), h / 2.0).unwrap();
        two.advance(&(start.extrapolate(h / 2.0)).motion(), h / 2.0)
            .unwrap();
        for (p, q) in one.save_state().iter().zip(two.save_state()) {
            assert!(
                (p - q).abs() <= 1e-12 * (1.0 + p.abs()),
                "h {h}: {p} vs {q}"
            );
        }
        one.restore_state(&s0).unwrap();
    }
    assert!(one.restore_state(&[1.0, 2.0]).is_err());
    assert!(one.restore_state(&[1.0, f64::NAN, 2.0]).is_err());
    assert!(one.advance(&start.motion(), 0.0).is_err());
}

#[test]
fn static_table_error_below_its_bound() {
    for cfg in [system("slack"), west_only(), system("taut")] {
        let q = QuasiStatic::build(&cfg, -26.0, 26.0).unwrap();
        let (lo, hi) = (q.table_x()[0], *q.table_x().last().unwrap());
        assert!(
            lo <= -31.0 && hi >= 31.0,
            "margin 5 m at least: [{lo}, {hi}]"
        );
        let mut seed = 11u64;
        let mut worst = 0.0f64;
        for _ in 0..1000 {
            let x = lo + (hi - lo) * 0.5 * (1.0 + lcg(&mut seed));
            worst = worst.max((q.eval(x).unwrap() - q.exact(x).unwrap()).abs());
        }
        let peak = q.table_r().iter().fold(0.0f64, |p, r| p.max(r.abs()));
        println!(
            "{}: table [{lo:.1}, {hi:.1}] m, stated bound {:.3e} N ({:.1e} of max |R_qs| {:.3e} N), \
             worst at 1000 random points {worst:.3e} N",
            cfg.name,
            q.error_bound(),
            q.error_bound() / peak,
            peak
        );
        assert!(worst <= q.error_bound(), "{worst} > {}", q.error_bound());
        assert!(q.error_bound() < 1e-4 * peak);
        // Beyond the table: the catenary itself.
        assert_eq!(q.eval(hi + 3.0).unwrap(), q.exact(hi + 3.0).unwrap());
    }
}
