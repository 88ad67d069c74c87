//! A coefficient file given with `--coefficients`: its coefficients finite
//! and not all zero, its recorded metrics plausible and equal to a re-evaluation of its model
//! on the identification record it describes (the lumped-mass run of its signal, or its data
//! file), else refused with what differs; the quality gate as for an identification. Versions
//! 1, 2 and 3.

use crate::common::{fmu_build, linux64, root, stderr, Scratch};
use mooring_fmu::identification::coefficients::{CoefficientFile, SignalRecord};
use mooring_fmu::identification::experiment::simulate_setup;
use mooring_fmu::identification::fit::fit;
use mooring_fmu::identification::memory::identify::MemoryOptions;
use mooring_fmu::identification::pipeline::{drift_setup, identify, identify_memory, terms};
use mooring_fmu::identification::spread::file::SpreadFile;
use mooring_fmu::identification::spread::identify::LineSetup;
use mooring_fmu::identification::spread::system::identify_spread;
use mooring_fmu::io::config::SystemConfig;
use serde_json::Value;
use std::path::Path;

fn system(name: &str) -> SystemConfig {
    SystemConfig::from_file(root().join(format!("examples/{name}.json"))).unwrap()
}

/// Packages `system` with the coefficient file `c` (and `extra` options) into `out`:
/// (success, stderr); no FMU on a refusal.
fn package(system: &str, c: &Path, extra: &[&str], out: &Path) -> (bool, String) {
    let o = fmu_build()
        .args(["--system", &format!("examples/{system}.json")])
        .arg("--coefficients")
        .arg(c)
        .args(extra)
        .arg(linux64())
        .arg("-o")
        .arg(out)
        .output()
        .unwrap();
    let ok = o.status.success();
    if !ok {
        assert!(!out.exists(), "refused, yet an FMU was written");
    }
    let _ = std::fs::remove_file(out);
    (ok, stderr(&o))
}

/// `v` edited by `edit`, written to `dir/name.json`.
fn edited(dir: &Scratch, name: &str, v: &Value, edit: impl Fn(&mut Value)) -> std::path::PathBuf {
    let mut v = v.clone();
    edit(&mut v);
    let p = dir.join(&format!("{name}.json"));
    std::fs::write(&p, serde_json::to_string_pretty(&v).unwrap()).unwrap();
    p
}

/// An edit of a coefficient file's JSON.
type Edit = Box<dyn Fn(&mut Value)>;

/// Sets a fit's NRMSE and the metrics that follow from it (R^2, RMS error) consistently, so
/// that only a re-evaluation can tell.
fn set_nrmse(fit: &mut Value, nrmse: f64) {
    let std = fit["std_reference"].as_f64().unwrap();
    fit["nrmse"] = nrmse.into();
    fit["r_squared"] = (1.0 - nrmse * nrmse).into();
    fit["rms_error"] = (nrmse * std).into();
}

#[test]
fn polynomial_file_checked() {
    let dir = Scratch::new("given-v1");
    let out = dir.join("m.fmu");
    let setup = drift_setup(100.0, 20.0);
    let id = identify(&system("slack"), &setup, 3, None, &|_| {}).unwrap();
    let text = id.file.to_json_string();
    let v: Value = serde_json::from_str(&text).unwrap();
    let good = dir.join("good.json");
    std::fs::write(&good, &text).unwrap();
    // As written: re-evaluated to the recorded metrics; fair (28 %), packaged with a warning.
    let (ok, err) = package("slack", &good, &[], &out);
    assert!(ok, "{err}");
    assert!(
        err.contains("recorded NRMSE 28.402 %, R^2 0.919332; re-evaluated on its identification record: NRMSE 28.402 %, R^2 0.919332"),
        "{err}"
    );
    assert!(
        err.contains("warning") && err.contains("fair fit: NRMSE 28.40 %"),
        "{err}"
    );
    let refused: Vec<(&str, Edit, &str)> = vec![
        (
            "nrmse",
            Box::new(|v| set_nrmse(&mut v["fit"], 0.05)),
            "nrmse: recorded 5e-2, re-evaluated 2.84021801337",
        ),
        (
            "negative",
            Box::new(|v| v["fit"]["nrmse"] = (-0.05).into()),
            "NRMSE -0.05 is negative",
        ),
        (
            "r2",
            Box::new(|v| v["fit"]["r_squared"] = 1.2.into()),
            "R^2 1.2 is above 1",
        ),
        (
            "r2-nrmse",
            Box::new(|v| v["fit"]["r_squared"] = 0.99.into()),
            "contradicts NRMSE",
        ),
        (
            "zero",
            Box::new(|v| {
                for c in v["coefficients"].as_array_mut().unwrap() {
                    *c = 0.0.into();
                }
            }),
            "all 13 coefficients are zero",
        ),
        (
            "huge",
            Box::new(|v| v["coefficients"][0] = 1e300.into()),
            "differ from a re-evaluation",
        ),
        (
            "a1",
            Box::new(|v| {
                let a1 = v["coefficients"][0].as_f64().unwrap();
                v["coefficients"][0] = (a1 * 1.01).into();
            }),
            "std_model: recorded",
        ),
        (
            "signal",
            Box::new(|v| v["signal"]["signal"]["ramp"] = 30.0.into()),
            "differ from a re-evaluation",
        ),
    ];
    for (name, edit, says) in refused {
        let p = edited(&dir, name, &v, edit);
        let (ok, err) = package("slack", &p, &[], &out);
        assert!(!ok, "{name}: accepted: {err}");
        assert!(
            err.contains(says) && err.contains("no FMU written"),
            "{name}: {err}"
        );
    }
}

#[test]
fn memory_file_checked() {
    let dir = Scratch::new("given-v2");
    let out = dir.join("m.fmu");
    let setup = drift_setup(100.0, 20.0);
    let id = identify_memory(&system("slack"), &setup, &MemoryOptions::default(), &|_| {}).unwrap();
    let text = id.file.to_json_string();
    let v: Value = serde_json::from_str(&text).unwrap();
    let good = dir.join("good.json");
    std::fs::write(&good, &text).unwrap();
    let (ok, err) = package("slack", &good, &[], &out);
    assert!(ok, "a good fit, as written: {err}");
    for (name, edit) in [
        (
            "nrmse",
            Box::new(|v: &mut Value| set_nrmse(&mut v["fit"], 0.01)) as Edit,
        ),
        (
            "c1",
            Box::new(|v: &mut Value| {
                let c = v["coefficients"][0].as_f64().unwrap();
                v["coefficients"][0] = (c * 1.5 + 1.0).into();
            }),
        ),
        (
            "table",
            Box::new(|v: &mut Value| {
                let table = v["static_part"]["table_r"].as_array_mut().unwrap();
                let mid = table.len() / 2;
                let r = table[mid].as_f64().unwrap();
                table[mid] = (r + 1e4).into();
            }),
        ),
    ] {
        let p = edited(&dir, name, &v, edit);
        let (ok, err) = package("slack", &p, &[], &out);
        assert!(!ok, "{name}: accepted: {err}");
        assert!(
            err.contains("differ from a re-evaluation") || err.contains("not usable"),
            "{name}: {err}"
        );
    }
}

/// A spread's file: each line model's fits re-evaluated on its canonical line's record.
#[test]
fn spread_file_checked() {
    let dir = Scratch::new("given-v3");
    let out = dir.join("m.fmu");
    let fit = identify_spread(
        &system("turret3"),
        &LineSetup::default(),
        &MemoryOptions::default(),
        &|_, _| {},
    )
    .unwrap();
    let text = SpreadFile::from_fit(&fit).to_json_string();
    let v: Value = serde_json::from_str(&text).unwrap();
    let good = dir.join("good.json");
    std::fs::write(&good, &text).unwrap();
    let (ok, err) = package("turret3", &good, &[], &out);
    assert!(ok, "{err}");
    assert!(err.contains("model 0 (lines"), "{err}");
    for (name, edit) in [
        (
            "transverse",
            Box::new(|v: &mut Value| set_nrmse(&mut v["models"][0]["transverse"]["fit"], 0.02))
                as Edit,
        ),
        (
            "vertical",
            Box::new(|v: &mut Value| {
                set_nrmse(&mut v["models"][0]["vertical_remainder"]["fit"], 0.02)
            }),
        ),
        (
            "inline-c",
            Box::new(|v: &mut Value| {
                let c = &mut v["models"][0]["inline"]["coefficients"][0];
                *c = (c.as_f64().unwrap() * 2.0).into();
            }),
        ),
    ] {
        let p = edited(&dir, name, &v, edit);
        let (ok, err) = package("turret3", &p, &[], &out);
        assert!(!ok, "{name}: accepted: {err}");
        assert!(err.contains("differ from a re-evaluation"), "{name}: {err}");
    }
}

/// A fit of a data file (`mooring identify --data`): re-evaluated on the file, found beside
/// the coefficient file; without it the file cannot be checked and is refused.
#[test]
fn data_fit_checked_on_its_data() {
    let dir = Scratch::new("given-data");
    let out = dir.join("m.fmu");
    let setup = drift_setup(100.0, 20.0);
    let rec = simulate_setup(&system("slack"), &setup, &|_| {}).unwrap();
    let data = dir.join("record.csv");
    std::fs::write(&data, rec.to_csv_string()).unwrap();
    let kept = rec.after(setup.fit_start);
    let f = fit(&kept.surge, &kept.r, &terms(3).unwrap()).unwrap();
    let file = CoefficientFile::from_fit(
        &f,
        3,
        None,
        SignalRecord::Data {
            file: "record.csv".into(),
            fit_start: setup.fit_start,
            description: "the slack system's identification record".into(),
        },
    );
    let c = dir.join("c.json");
    std::fs::write(&c, file.to_json_string()).unwrap();
    let (ok, err) = package("slack", &c, &[], &out);
    assert!(ok, "{err}");
    let mut v: Value = serde_json::from_str(&file.to_json_string()).unwrap();
    set_nrmse(&mut v["fit"], 0.05);
    let bad = dir.join("bad.json");
    std::fs::write(&bad, v.to_string()).unwrap();
    let (ok, err) = package("slack", &bad, &[], &out);
    assert!(!ok && err.contains("differ from a re-evaluation"), "{err}");
    std::fs::remove_file(&data).unwrap();
    let (ok, err) = package("slack", &c, &[], &out);
    assert!(!ok, "{err}");
    assert!(
        err.contains("cannot re-evaluate")
            && err.contains("record.csv")
            && err.contains("not found"),
        "{err}"
    );
}
