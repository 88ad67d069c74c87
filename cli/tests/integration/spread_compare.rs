//! `mooring predict --coefficients SPREAD --motion M --compare`: the lumped-mass spread under a
//! motion file of the user's beside the composed and the quasi-static model. Its lumped-mass
//! traces are `mooring simulate`'s under the same file bit for bit (one host loop), its
//! model traces those of `predict --motion` alone, and `--plots` without `--compare` is
//! refused instead of ignored.
use crate::common::{mooring, root};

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
    let ok = |args: &[&str]| {
        let o = mooring(args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8_lossy(&o.stdout).into_owned()
    };
    let (coefficients, motion) = (p("c.json"), p("m.csv"));
    let predict = |extra: &[&str]| {
        let mut args = vec![
            "predict",
            "--coefficients",
            &coefficients,
            "--motion",
            &motion,
        ];
        args.extend_from_slice(extra);
        mooring(&args)
    };
    ok(&["identify", "--system", system, "-o", &coefficients]);
    let o = predict(&["--compare", "--skip", "20", "-o", &p("cmp.csv")]);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        out.contains("equivalent model:") && out.contains("quasi-static model:"),
        "{out}"
    );
    ok(&[
        "simulate",
        "--system",
        system,
        "--motion",
        &motion,
        "-o",
        &p("lm.csv"),
    ]);
    assert!(predict(&["-o", &p("eq.csv")]).status.success());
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
    let o = predict(&["--plots", &p("plots")]);
    assert!(!o.status.success(), "--plots without --compare accepted");
    assert!(String::from_utf8_lossy(&o.stderr).contains("--compare"));
}
