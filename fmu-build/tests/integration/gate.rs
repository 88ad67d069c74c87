//! The quality gate of an identification: the fit report printed for every
//! kind of model, a poor fit refused unless `--accept-poor-fit`, an excitation beyond the
//! lines' valid strain refused before fitting; never an FMU where a refusal is.

use crate::common::{fmu_build, linux64, stderr, Scratch};
use std::path::Path;

/// Runs the packager on `args` into `out`: (success, stderr).
fn run(args: &[&str], out: &Path) -> (bool, String) {
    let o = fmu_build()
        .args(args)
        .arg(linux64())
        .arg("-o")
        .arg(out)
        .output()
        .unwrap();
    (o.status.success(), stderr(&o))
}

/// The poor fit (`--drift-amplitude 0.001 --multisine-peak 0.001`: NRMSE 79 %, R^2
/// 0.37) is refused with the report and the thresholds named, nothing written; with
/// `--accept-poor-fit` it is packaged with a warning.
#[test]
fn poor_fit_refused_unless_accepted() {
    let dir = Scratch::new("gate-poor");
    let out = dir.join("p.fmu");
    let poor = [
        "--system",
        "examples/slack.json",
        "--drift-amplitude",
        "0.001",
        "--multisine-peak",
        "0.001",
    ];
    let (ok, err) = run(&poor, &out);
    assert!(!ok, "a poor fit was packaged: {err}");
    assert!(!out.exists(), "an FMU was written");
    assert!(!dir.join("Mooring_OspModelDescription.xml").exists());
    // The report of `mooring identify`, then the refusal naming the thresholds and the flag.
    assert!(err.contains("NRMSE              [%]  79.229"), "{err}");
    assert!(err.contains("R^2                     0.372279"), "{err}");
    assert!(err.contains("coef  term"), "{err}");
    assert!(
        err.contains("poor fit: NRMSE 79.23 % (poor above 50 %), R^2 0.3723"),
        "{err}"
    );
    assert!(err.contains("no FMU written (--accept-poor-fit"), "{err}");
    let accepted = [&poor[..], &["--accept-poor-fit"]].concat();
    let (ok, err) = run(&accepted, &out);
    assert!(ok, "{err}");
    assert!(out.exists());
    assert!(
        err.contains("warning: the identified coefficients: poor fit: NRMSE 79.23 %"),
        "{err}"
    );
}

/// The fit report of each kind of model on standard error: the polynomial (order 3, the
/// default: a fair fit, packaged with a warning), the memory model (a good fit: no warning)
/// and a spread identified line by line (spread8: its transverse fit is fair, packaged with
/// a warning naming it).
#[test]
fn report_printed_for_every_kind() {
    let dir = Scratch::new("gate-report");
    let out = dir.join("r.fmu");
    let (ok, err) = run(&["--system", "examples/slack.json"], &out);
    assert!(ok, "{err}");
    assert!(
        err.contains("warning: the identified coefficients: fair fit: NRMSE 28.40 %"),
        "{err}"
    );
    for line in [
        "a1    x",
        "NRMSE              [%]  28.402",
        "condition number",
    ] {
        assert!(err.contains(line), "order 3: {line}: {err}");
    }
    let (ok, err) = run(
        &["--system", "examples/slack.json", "--model", "memory"],
        &out,
    );
    assert!(ok, "the memory model's fit is good: {err}");
    assert!(!err.contains("warning"), "{err}");
    for line in [
        "static part: exact catenary (tabulated)",
        "filters: time constants",
        "NRMSE              [%]  16.494",
    ] {
        assert!(err.contains(line), "memory: {line}: {err}");
    }
    std::fs::remove_file(&out).unwrap();
    let (ok, err) = run(&["--system", "examples/spread8.json"], &out);
    assert!(ok && out.exists(), "{err}");
    assert!(err.contains("model 0: lines bow_port_40"), "{err}");
    assert!(err.contains("transverse taus"), "{err}");
    assert!(err.contains("transverse: fair fit: NRMSE 37.36 %"), "{err}");
}

/// `--drift-amplitude 500` on slack strains its lines to 36 % (116 MN): refused before the
/// fit, with the line, the strain and the limit; a spread's line experiment too.
#[test]
fn excitation_beyond_the_valid_strain_refused() {
    let dir = Scratch::new("gate-strain");
    let out = dir.join("s.fmu");
    let (ok, err) = run(
        &[
            "--system",
            "examples/slack.json",
            "--drift-amplitude",
            "500",
            "--accept-poor-fit",
        ],
        &out,
    );
    assert!(!ok && !out.exists(), "{err}");
    assert!(
        err.contains("line `west` reaches a segment strain of 36.00 % at t = 124.90 s")
            && err.contains("beyond the 5 %"),
        "{err}"
    );
    assert!(!err.contains("NRMSE"), "refused before the fit: {err}");
    let (ok, err) = run(
        &[
            "--system",
            "examples/spread8.json",
            "--drift-amplitude",
            "500",
            "--accept-poor-fit",
        ],
        &out,
    );
    assert!(!ok && !out.exists(), "{err}");
    assert!(
        err.contains("line `bow_port_40` reaches a segment strain of") && err.contains("5 %"),
        "{err}"
    );
}
