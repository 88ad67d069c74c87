//! fmu-build refuses bad inputs before building anything (no library build, no output file).

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

/// Runs fmu-build with `args`; returns (success, stderr) and checks no FMU was written.
fn run(args: &[&str], name: &str) -> (bool, String) {
    let out = std::env::temp_dir().join(format!(
        "fmu-build-refuse-{}-{name}.fmu",
        std::process::id()
    ));
    let o = Command::new(env!("CARGO_BIN_EXE_fmu-build"))
        .current_dir(root())
        .args(args)
        .arg("-o")
        .arg(&out)
        // a library path that does not exist: reaching the packaging step would fail differently
        .args(["--library", "linux64=/nonexistent/libmooring_fmu_binary.so"])
        .output()
        .unwrap();
    assert!(!out.exists(), "{name}: no FMU may be written");
    (
        o.status.success(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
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
