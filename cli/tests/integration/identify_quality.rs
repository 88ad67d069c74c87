//! `mooring identify --model memory` and the quality gates; `mooring predict` with a
//! version-2 file.
//!
//! The one-line asymmetric system is examples/slack.json's west line alone: its static curve
//! is not odd, so the odd-only order-3 polynomial cannot represent it (NRMSE about 168 %).
use mooring_fmu::identification::coefficients::SignalRecord;
use mooring_fmu::identification::memory::file::{MemoryFile, ModelFile};
use mooring_fmu::io::dataset::Dataset;
use mooring_fmu::io::motion::MotionSeries;
use mooring_fmu::model::host::run_samples;
use std::path::{Path, PathBuf};
use std::process::Output;

use crate::common::{mooring, root};

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// examples/slack.json with its west line only, written to `dir`.
fn west_only(dir: &Path) -> PathBuf {
    let text = std::fs::read_to_string(root().join("examples/slack.json")).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["lines"]
        .as_array_mut()
        .unwrap()
        .retain(|l| l["name"] == "west");
    assert_eq!(v["lines"].as_array().unwrap().len(), 1);
    v["name"] = "slack-west".into();
    let p = dir.join("west.json");
    std::fs::write(&p, v.to_string()).unwrap();
    p
}

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

fn std(x: &[f64]) -> f64 {
    let m = mean(x);
    (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / x.len() as f64).sqrt()
}

const DRIFT: [&str; 4] = ["--drift-period", "100", "--drift-amplitude", "20"];

#[test]
fn one_line_system_memory_model_has_the_mean_and_order3_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let sys = west_only(dir.path());
    let sys = sys.to_str().unwrap();
    let out = dir.path().join("memory.json");
    let rec = dir.path().join("record.csv");
    let mut args = vec!["identify", "--system", sys, "--model", "memory"];
    args.extend(DRIFT);
    args.extend(["--max-nrmse", "25", "--save-record", rec.to_str().unwrap()]);
    args.extend(["-o", out.to_str().unwrap()]);
    let o = mooring(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!stderr(&o).contains("warning"), "{}", stderr(&o));
    let file = MemoryFile::from_file(&out).unwrap();
    let nrmse = file.fit.metrics.nrmse;
    assert!(nrmse < 0.25, "memory NRMSE {nrmse}");
    // The mean force over the fit window: the model driven through the saved record.
    let record = Dataset::read_csv(&rec).unwrap();
    let SignalRecord::Generated { fit_start, .. } = file.signal else {
        panic!("a generated signal")
    };
    let mut model = file.model().unwrap();
    let r = run_samples(&mut model, &record.t, &record.surge, &|_| {}).unwrap();
    let k0 = record.t.partition_point(|&t| t < fit_start);
    let (want, got) = (mean(&record.r[k0..]), mean(&r[k0..]));
    println!(
        "one line: mean R {want:.1} N, memory model {got:.1} N (std {:.1} N), NRMSE {:.2} %",
        std(&record.r[k0..]),
        100.0 * nrmse
    );
    assert!(
        want.abs() > 1e5,
        "the one-line system has a large mean force"
    );
    assert!((got - want).abs() < 0.01 * std(&record.r[k0..]));

    // The odd-only order-3 polynomial: a warning without --max-nrmse, refused with it.
    let p3 = dir.path().join("p3.json");
    let mut args = vec!["identify", "--system", sys];
    args.extend(DRIFT);
    args.extend(["-o", p3.to_str().unwrap()]);
    let o = mooring(&args);
    assert!(o.status.success());
    assert!(stderr(&o).contains("warning: poor fit"), "{}", stderr(&o));
    assert!(p3.exists());
    std::fs::remove_file(&p3).unwrap();
    args.extend(["--max-nrmse", "25"]);
    let o = mooring(&args);
    assert!(!o.status.success(), "order 3 accepted: {}", stderr(&o));
    assert!(
        stderr(&o).contains("exceeds --max-nrmse 25"),
        "{}",
        stderr(&o)
    );
    assert!(!p3.exists(), "no file written");
}

#[test]
fn non_finite_fit_metrics_are_an_error() {
    let dir = tempfile::tempdir().unwrap();
    // R of order 1e170: the fit's squared residuals overflow.
    let mut csv = String::from("t,x,v,a,R\n");
    for k in 0..600 {
        let t = k as f64 * 0.1;
        let (w1, w2) = (0.5f64, 1.3f64);
        let x = 3.0 * (w1 * t).sin() + (w2 * t).sin();
        let v = 3.0 * w1 * (w1 * t).cos() + w2 * (w2 * t).cos();
        let a = -3.0 * w1 * w1 * (w1 * t).sin() - w2 * w2 * (w2 * t).sin();
        let r = 1e170 * (x + (2.9 * t).sin());
        csv.push_str(&format!("{t},{x},{v},{a},{r}\n"));
    }
    let data = dir.path().join("huge.csv");
    std::fs::write(&data, csv).unwrap();
    let out = dir.path().join("huge.json");
    let o = mooring(&[
        "identify",
        "--data",
        data.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(!o.status.success(), "exit 0 with a non-finite fit");
    assert!(stderr(&o).contains("non-finite"), "{}", stderr(&o));
    assert!(!out.exists());
}

#[test]
fn predict_runs_a_version2_file_as_the_library_does() {
    let dir = tempfile::tempdir().unwrap();
    let sys = west_only(dir.path());
    let coef = dir.path().join("memory.json");
    let mut args = vec!["identify", "--system", sys.to_str().unwrap()];
    args.extend(["--model", "memory", "-o", coef.to_str().unwrap()]);
    args.extend(DRIFT);
    assert!(mooring(&args).status.success());
    let motion = dir.path().join("sig4.csv");
    let o = mooring(&[
        "signal",
        "--drift-period",
        "100",
        "--drift-amplitude",
        "20",
        "--no-multisine",
        "--tone",
        "10:2",
        "--duration",
        "300",
        "-o",
        motion.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let both = dir.path().join("both.csv");
    let o = mooring(&[
        "predict",
        "--coefficients",
        coef.to_str().unwrap(),
        "--motion",
        motion.to_str().unwrap(),
        "-o",
        both.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let m = MotionSeries::from_csv_file(&motion).unwrap();
    let surge: Vec<_> = (0..m.len()).map(|i| m.sample(i)).collect();
    let mut model = ModelFile::from_file(&coef).unwrap().model();
    let want = run_samples(model.as_mut(), &m.t, &surge, &|_| {}).unwrap();
    let text = std::fs::read_to_string(&both).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = header.iter().position(|h| *h == "R_model").unwrap();
    let got: Vec<f64> = lines
        .map(|l| l.split(',').nth(col).unwrap().parse().unwrap())
        .collect();
    assert_eq!(got.len(), want.len());
    for (g, w) in got.iter().zip(&want) {
        assert_eq!(g.to_bits(), w.to_bits());
    }
}
