//! fmu-build refuses bad inputs before building anything (no output file).

use crate::common::{fmu_build, linux64, root, stderr};

/// Runs fmu-build with `args` (and the real linux64 library); returns (success, stderr) and
/// checks no FMU was written on a refusal.
fn run(args: &[&str], name: &str) -> (bool, String) {
    let out = std::env::temp_dir().join(format!(
        "fmu-build-refuse-{}-{name}.fmu",
        std::process::id()
    ));
    let o = fmu_build()
        .args(args)
        .arg("-o")
        .arg(&out)
        .arg(linux64())
        .output()
        .unwrap();
    let ok = o.status.success();
    assert!(ok || !out.exists(), "{name}: no FMU may be written");
    let _ = std::fs::remove_file(&out);
    let _ = std::fs::remove_file(out.with_file_name("Mooring_OspModelDescription.xml"));
    (ok, stderr(&o))
}

#[test]
fn missing_system_file() {
    let (ok, err) = run(&["--system", "examples/nonexistent.json"], "missing");
    assert!(!ok);
    assert!(err.contains("cannot read the system file"), "{err}");
}

#[test]
fn invalid_system_file() {
    let p = std::env::temp_dir().join(format!("fmu-build-bad-system-{}.json", std::process::id()));
    let text = std::fs::read_to_string(root().join("examples/slack.json"))
        .unwrap()
        .replace("\"length\": 1200.0", "\"length\": -1.0");
    std::fs::write(&p, text).unwrap();
    let (ok, err) = run(&["--system", p.to_str().unwrap()], "invalid");
    assert!(!ok);
    assert!(err.contains("lines[0].length"), "{err}");
}

#[test]
fn coefficient_file_that_is_not_one() {
    let p = std::env::temp_dir().join(format!("fmu-build-bad-coef-{}.json", std::process::id()));
    std::fs::write(&p, "{\"format\": \"something else\"}").unwrap();
    let (ok, err) = run(
        &[
            "--system",
            "examples/slack.json",
            "--coefficients",
            p.to_str().unwrap(),
        ],
        "coef",
    );
    assert!(!ok);
    assert!(err.contains("not a coefficient file"), "{err}");
}

/// `--max-nrmse`: a file whose recorded fit NRMSE exceeds it is refused (no FMU); below it
/// the file is packaged (the order-3 fit is fair: with a warning). Version 1
/// (order 3) and version 2 (memory model) files of the slack system.
#[test]
fn max_nrmse_refuses_a_poor_fit() {
    use mooring_fmu::identification::memory::identify::MemoryOptions;
    use mooring_fmu::identification::pipeline::{drift_setup, identify, identify_memory};
    let system =
        mooring_fmu::io::config::SystemConfig::from_file(root().join("examples/slack.json"))
            .unwrap();
    let setup = drift_setup(100.0, 20.0);
    let dir = std::env::temp_dir();
    let v1 = identify(&system, &setup, 3, None, &|_| {}).unwrap();
    let v2 = identify_memory(&system, &setup, &MemoryOptions::default(), &|_| {}).unwrap();
    let files = [
        (
            "v1",
            v1.file.to_json_string(),
            100.0 * v1.file.fit.metrics.nrmse,
        ),
        (
            "v2",
            v2.file.to_json_string(),
            100.0 * v2.file.fit.metrics.nrmse,
        ),
    ];
    for (name, text, nrmse) in files {
        let p = dir.join(format!(
            "fmu-build-nrmse-{}-{name}.json",
            std::process::id()
        ));
        std::fs::write(&p, text).unwrap();
        let below = format!("{}", (nrmse - 1.0).floor());
        let above = format!("{}", (nrmse + 1.0).ceil());
        let base = [
            "--system",
            "examples/slack.json",
            "--coefficients",
            p.to_str().unwrap(),
            "--max-nrmse",
        ];
        let (ok, err) = run(&[&base[..], &[below.as_str()]].concat(), "nrmse-low");
        assert!(!ok);
        assert!(err.contains("exceeds --max-nrmse"), "{name}: {err}");
        let (ok, err) = run(&[&base[..], &[above.as_str()]].concat(), "nrmse-high");
        assert!(ok, "{name} ({nrmse:.2} %, --max-nrmse {above}): {err}");
        std::fs::remove_file(&p).unwrap();
    }
    let (ok, err) = run(
        &["--system", "examples/slack.json", "--max-nrmse=-1"],
        "nrmse-bad",
    );
    assert!(
        !ok && err.contains("--max-nrmse must be a non-negative percentage"),
        "{err}"
    );
}
