//! `mooring predict --coefficients SPREAD --motion M --compare`: the lumped-mass spread under a
//! motion file of the user's beside the composed and the quasi-static model. Its lumped-mass
//! traces are `mooring simulate`'s under the same file bit for bit (one host loop), its
//! model traces those of `predict --motion` alone, and `--plots` without `--compare` is
//! refused instead of ignored.
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_mooring");

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

fn mooring(args: &[&str]) -> Output {
    let o = Command::new(BIN).args(args).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!err.contains("panicked"), "{err}");
    o
}

fn column(csv: &str, name: &str) -> Vec<f64> {
    let mut lines = csv.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let k = head.iter().position(|h| *h == name).unwrap_or_else(|| {
        panic!("no column {name} in {head:?}");
    });
    lines
        .map(|l| l.split(',').nth(k).unwrap().parse().unwrap())
        .collect()
}

#[test]
fn compare_runs_the_lumped_mass_spread_as_simulate_does() {
    let dir = tempfile::tempdir().unwrap();
    let p = |n: &str| dir.path().join(n).to_str().unwrap().to_string();
    // 150 s of surge, sway and yaw with their rates, every 0.1 s.
    let mut csv = String::from("t,x,y,psi,vx,vy,r\n");
    for k in 0..=1500 {
        let t = k as f64 * 0.1;
        let (w1, w2) = (
            2.0 * std::f64::consts::PI / 12.0,
            2.0 * std::f64::consts::PI / 9.0,
        );
        let ramp = (t / 20.0).min(1.0);
        csv.push_str(&format!(
            "{t},{},{},{},{},{},{}\n",
            ramp * 2.0 * (w1 * t).sin(),
            ramp * 1.5 * (w2 * t).sin(),
            ramp * 0.01 * (w1 * t).cos(),
            ramp * 2.0 * w1 * (w1 * t).cos(),
            ramp * 1.5 * w2 * (w2 * t).cos(),
            -ramp * 0.01 * w1 * (w1 * t).sin(),
        ));
    }
    std::fs::write(p("m.csv"), csv).unwrap();
    let system = root().join("examples/spread8.json");
    let system = system.to_str().unwrap();
    let o = mooring(&["identify", "--system", system, "-o", &p("c.json")]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = mooring(&[
        "predict",
        "--coefficients",
        &p("c.json"),
        "--motion",
        &p("m.csv"),
        "--compare",
        "--skip",
        "20",
        "-o",
        &p("cmp.csv"),
    ]);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        out.contains("equivalent model:") && out.contains("quasi-static model:"),
        "{out}"
    );
    let o = mooring(&[
        "simulate",
        "--system",
        system,
        "--motion",
        &p("m.csv"),
        "-o",
        &p("lm.csv"),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = mooring(&[
        "predict",
        "--coefficients",
        &p("c.json"),
        "--motion",
        &p("m.csv"),
        "-o",
        &p("eq.csv"),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (cmp, lm, eq) = (
        std::fs::read_to_string(p("cmp.csv")).unwrap(),
        std::fs::read_to_string(p("lm.csv")).unwrap(),
        std::fs::read_to_string(p("eq.csv")).unwrap(),
    );
    // From --skip 20 s on: sample 200 of the full traces.
    let t = column(&cmp, "t");
    assert_eq!(t[0], 20.0);
    assert_eq!(t.len(), 1301);
    for c in ["Fx", "Fy", "Mz"] {
        assert_eq!(
            column(&cmp, &format!("{c}_lumped")),
            column(&lm, c)[200..],
            "{c}"
        );
        assert_eq!(
            column(&cmp, &format!("{c}_equivalent")),
            column(&eq, c)[200..],
            "{c}"
        );
    }
    let o = mooring(&[
        "predict",
        "--coefficients",
        &p("c.json"),
        "--motion",
        &p("m.csv"),
        "--plots",
        &p("plots"),
    ]);
    assert!(!o.status.success(), "--plots without --compare accepted");
    assert!(String::from_utf8_lossy(&o.stderr).contains("--compare"));
}
