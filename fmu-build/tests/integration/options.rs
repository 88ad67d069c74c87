//! `--segments`, `--multisine-peak`, `--prune` and `--version` of the packager: the same
//! meaning as `mooring identify`'s (one pipeline, `identification::pipeline`; for a spread
//! the line experiment of `LineSetup::checked`), recorded in the packaged resources; and the
//! OSP description written beside the FMU.

use crate::common::{linux_library, root};
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::Command;

fn entry(fmu: &Path, name: &str) -> String {
    let f = std::fs::File::open(fmu).unwrap();
    let mut z = zip::ZipArchive::new(f).unwrap();
    let mut e = z.by_name(name).unwrap();
    let mut s = String::new();
    e.read_to_string(&mut s).unwrap();
    s
}

/// A scratch directory `fmu-build-NAME-PID` and the real linux64 library (without --library
/// the in-tree packager would build the host's with cargo): `(directory, library)`.
fn scratch(name: &str) -> (PathBuf, PathBuf) {
    let dir = std::env::temp_dir().join(format!("fmu-build-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    (dir, linux_library().to_path_buf())
}

#[test]
fn version_printed() {
    let o = Command::new(env!("CARGO_BIN_EXE_fmu-build"))
        .arg("--version")
        .output()
        .unwrap();
    assert!(o.status.success());
    assert_eq!(
        String::from_utf8(o.stdout).unwrap(),
        format!("fmu-build {}\n", env!("CARGO_PKG_VERSION"))
    );
}

#[test]
fn identification_options_recorded() {
    let (dir, lib) = scratch("options");
    let out = dir.join("o.fmu");
    let o = Command::new(env!("CARGO_BIN_EXE_fmu-build"))
        .current_dir(root())
        .args(["--system", "examples/slack.json", "--segments", "12"])
        .args(["--multisine-peak", "2.5", "--prune", "0.05"])
        .arg(format!("--library=linux64={}", lib.display()))
        .arg("-o")
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr).to_string();
    assert!(o.status.success(), "{stderr}");
    let system: serde_json::Value =
        serde_json::from_str(&entry(&out, "resources/system.json")).unwrap();
    let lines = system["lines"].as_array().unwrap();
    assert!(!lines.is_empty());
    assert!(lines.iter().all(|l| l["segments"] == 12), "{system}");
    let c: serde_json::Value =
        serde_json::from_str(&entry(&out, "resources/coefficients.json")).unwrap();
    // The coefficient file records the modified system, so the FMU accepts it.
    assert_eq!(c["system"], system);
    // The signal of `mooring identify --drift-period 100 --drift-amplitude 20
    // --multisine-peak 2.5`, by the same pipeline function.
    let want = mooring_fmu::identification::pipeline::drift_setup_with_peak(100.0, 20.0, 2.5);
    assert_eq!(
        c["signal"]["signal"],
        serde_json::to_value(&want.signal).unwrap()
    );
    let default = mooring_fmu::identification::pipeline::drift_setup(100.0, 20.0);
    assert_ne!(
        serde_json::to_value(&default.signal).unwrap(),
        serde_json::to_value(&want.signal).unwrap()
    );
    assert_eq!(c["fit"]["prune_tolerance"], 0.05, "{}", c["fit"]);
    let n = c["names"].as_array().unwrap().len();
    assert!(n < 13, "--prune 0.05 kept all {n} terms");
    let md = entry(&out, "modelDescription.xml");
    assert!(md.contains("(order 3)"));
    let osp = std::fs::read_to_string(dir.join("Mooring_OspModelDescription.xml")).unwrap();
    assert!(osp.contains("<Force name=\"force\">"), "{osp}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_identification_options_refused() {
    for args in [
        ["--multisine-peak", "0"],
        ["--multisine-peak", "nan"],
        ["--prune=-1", "--order=3"],
        ["--segments", "0"],
    ] {
        let o = Command::new(env!("CARGO_BIN_EXE_fmu-build"))
            .current_dir(root())
            .args([
                "--system",
                "examples/slack.json",
                "-o",
                "/nonexistent/x.fmu",
            ])
            .args(args)
            .output()
            .unwrap();
        assert!(!o.status.success(), "{args:?} accepted");
        let e = String::from_utf8_lossy(&o.stderr);
        // Refused by the packager's own check, naming the option (not by clap or a write).
        let flag = args[0].split('=').next().unwrap();
        assert!(
            e.contains(&format!("{flag} must")) || e.contains(&format!("with {flag} 0")),
            "{args:?}: {e}"
        );
    }
}

/// A spread (identified line by line) takes `--drift-period`, `--drift-amplitude` and
/// `--multisine-peak` as `mooring identify --per-line` does: the packaged file records the
/// experiment of [`LineSetup::checked`] (they were ignored before); the options of the
/// vessel-level fit are refused, as are bad values.
#[test]
fn spread_experiment_options_recorded_or_refused() {
    use mooring_fmu::identification::spread::identify::{LineSetup, LINE_DT, LINE_RAMP};
    let (dir, lib) = scratch("spread");
    let out = dir.join("s.fmu");
    let run = |args: &[&str], out: &Path| {
        Command::new(env!("CARGO_BIN_EXE_fmu-build"))
            .current_dir(root())
            .args(["--system", "examples/turret3.json"])
            .args(args)
            .arg(format!("--library=linux64={}", lib.display()))
            .arg("-o")
            .arg(out)
            .output()
            .unwrap()
    };
    let o = run(
        &[
            "--drift-period",
            "130",
            "--drift-amplitude",
            "12",
            "--multisine-peak",
            "2.5",
        ],
        &out,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let c: serde_json::Value =
        serde_json::from_str(&entry(&out, "resources/coefficients.json")).unwrap();
    let want = LineSetup::checked((130.0, 12.0), 2.5, LINE_RAMP, LINE_DT).unwrap();
    assert_eq!(c["setup"], serde_json::to_value(&want).unwrap());
    assert_ne!(
        c["setup"],
        serde_json::to_value(LineSetup::default()).unwrap()
    );
    let never = dir.join("never.fmu");
    for (args, says) in [
        (vec!["--order", "5"], "--order"),
        (vec!["--model", "memory"], "--model memory"),
        (vec!["--prune", "0.1"], "--prune"),
        (vec!["--multisine-peak", "0"], "--multisine-peak must"),
        (vec!["--drift-period", "0"], "--drift-period must"),
    ] {
        let o = run(&args, &never);
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{args:?} accepted");
        assert!(e.contains(says), "{args:?}: {e}");
        assert!(!never.exists(), "{args:?} wrote an FMU");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
