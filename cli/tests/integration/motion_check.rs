//! `mooring simulate`, `predict` and `identify --data` warn (standard error, naming the file,
//! the time and the size) when a motion's `x` and `v`, or `v` and `a`, disagree beyond the
//! tolerance of `mooring_fmu::io::motion_check` (1% of the range plus 1 mm or 1 mm/s), and
//! still run; a consistent motion gets no warning.
use std::path::{Path, PathBuf};
use std::process::Command;

use crate::common::{root, BIN};

fn run(args: &[&str]) -> (bool, String) {
    let out = Command::new(BIN).args(args).output().unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// 20 s of `x = 2 sin(0.5 t)` at 0.1 s with `v` and `a` from `f(t, x, v, a)`.
fn motion(dir: &Path, name: &str, f: impl Fn(f64, f64, f64, f64) -> (f64, f64)) -> PathBuf {
    let mut s = String::from("t,x,v,a\n");
    for k in 0..=200 {
        let t = k as f64 * 0.1;
        let (x, v, a) = (
            2.0 * (0.5 * t).sin(),
            (0.5 * t).cos(),
            -0.5 * (0.5 * t).sin(),
        );
        let (v, a) = f(t, x, v, a);
        s += &format!("{t},{x},{v},{a}\n");
    }
    let p = dir.join(name);
    std::fs::write(&p, s).unwrap();
    p
}

fn simulate(m: &Path, dir: &Path) -> (bool, String) {
    let system = root().join("examples/slack.json");
    let out = dir.join("out.csv");
    run(&[
        "simulate",
        "--system",
        system.to_str().unwrap(),
        "--motion",
        m.to_str().unwrap(),
        "--segments",
        "6",
        "-o",
        out.to_str().unwrap(),
    ])
}

#[test]
fn consistent_motion_has_no_warning() {
    let dir = tempfile::tempdir().unwrap();
    let m = motion(dir.path(), "good.csv", |_, _, v, a| (v, a));
    let (ok, err) = simulate(&m, dir.path());
    assert!(ok, "{err}");
    assert!(!err.contains("warning"), "{err}");
    // `mooring signal`'s own output is consistent too.
    let sig = dir.path().join("signal.csv");
    let (ok, err) = run(&[
        "signal",
        "--drift-period",
        "100",
        "--drift-amplitude",
        "20",
        "--duration",
        "200",
        "-o",
        sig.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let (ok, err) = simulate(&sig, dir.path());
    assert!(ok, "{err}");
    assert!(!err.contains("warning"), "{err}");
}

#[test]
fn zero_velocity_is_warned_about() {
    let dir = tempfile::tempdir().unwrap();
    let m = motion(dir.path(), "still_v.csv", |_, _, _, _| (0.0, 0.0));
    let (ok, err) = simulate(&m, dir.path());
    assert!(ok, "a warning, not an error: {err}");
    let w = err
        .lines()
        .find(|l| l.starts_with("warning:"))
        .unwrap_or_else(|| panic!("no warning: {err}"));
    // x = 2 sin(0.5 t), integral of v = 0 is 0: largest departure 2 m at t = pi (3.1 s here);
    // tolerance 0.01 * 4 m + 1 mm = 0.041 m.
    assert!(w.contains("still_v.csv"), "{w}");
    assert!(w.contains("`x` and `v` disagree"), "{w}");
    assert!(w.contains("by 2.0000 m") || w.contains("by 1.99"), "{w}");
    assert!(w.contains("tolerance 0.0410 m"), "{w}");
}

#[test]
fn wrong_acceleration_is_warned_about_and_estimate_is_not() {
    let dir = tempfile::tempdir().unwrap();
    let m = motion(dir.path(), "neg_a.csv", |_, _, v, a| (v, -a));
    let (ok, err) = simulate(&m, dir.path());
    assert!(ok, "{err}");
    assert!(
        err.contains("neg_a.csv") && err.contains("`v` and `a` disagree"),
        "{err}"
    );
    assert!(!err.contains("`x` and `v`"), "{err}");
    // Without an `a` column the reader's estimate from `v` is not checked against `v`.
    let text = std::fs::read_to_string(&m).unwrap();
    let no_a: String = text
        .lines()
        .map(|l| l.rsplit_once(',').unwrap().0.to_string() + "\n")
        .collect();
    let p = dir.path().join("no_a.csv");
    std::fs::write(&p, no_a).unwrap();
    let (ok, err) = simulate(&p, dir.path());
    assert!(ok, "{err}");
    assert!(!err.contains("warning"), "{err}");
}

#[test]
fn identify_data_is_checked() {
    let dir = tempfile::tempdir().unwrap();
    let mut s = String::from("t,x,v,a,R\n");
    for k in 0..600 {
        let t = k as f64 * 0.1;
        let x = 3.0 * (0.31 * t).sin() + (1.7 * t).sin();
        // v given in the wrong unit (cm/s): 100 times too large.
        let v = 100.0 * (0.93 * (0.31 * t).cos() + 1.7 * (1.7 * t).cos());
        let a = -0.2883 * (0.31 * t).sin() - 2.89 * (1.7 * t).sin();
        s += &format!("{t},{x},{v},{a},{}\n", 1.2e5 * x + 2e4 * v + 5e3 * a);
    }
    let data = dir.path().join("cm_per_s.csv");
    std::fs::write(&data, s).unwrap();
    let out = dir.path().join("c.json");
    let (ok, err) = run(&[
        "identify",
        "--data",
        data.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    assert!(
        err.contains("cm_per_s.csv") && err.contains("`x` and `v` disagree"),
        "{err}"
    );
}
