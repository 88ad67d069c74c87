//! No output lost: a packaging that fails leaves an existing FMU and its OSP description
//! byte-identical and no temporary or partial file beside them (`mooring_fmu::io::output`).
use crate::common::{linux_library, root};
use std::path::Path;
use std::process::{Command, Output};

/// `fmu-build` of examples/slack.json without an equivalent model (no identification), with
/// the library `lib`, the DefaultExperiment's stopTime `stop`, into `out`.
fn package(lib: &Path, stop: &str, out: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_fmu-build"))
        .current_dir(root())
        .args(["--system", "examples/slack.json", "--no-equivalent"])
        .args(["--stop-time", stop])
        .arg(format!("--library=linux64={}", lib.display()))
        .arg("-o")
        .arg(out)
        .output()
        .unwrap()
}

/// The names in `dir`, sorted.
fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn a_directory_in_the_osp_files_place_leaves_the_existing_fmu_untouched() {
    let tmp = std::env::temp_dir().join(format!("fmu-build-outputs-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&tmp);
    std::fs::create_dir_all(&tmp).unwrap();
    let lib = linux_library();
    let dir = tmp.join("out");
    let fmu = dir.join("Mooring.fmu");
    let first = package(lib, "1000", &fmu);
    assert!(
        first.status.success(),
        "{}",
        String::from_utf8_lossy(&first.stderr)
    );
    let before = std::fs::read(&fmu).unwrap();
    let osp = dir.join("Mooring_OspModelDescription.xml");
    std::fs::remove_file(&osp).unwrap();
    std::fs::create_dir(&osp).unwrap();
    // Another FMU (stopTime 500 s) whose OSP description has a directory in its place.
    let failed = package(lib, "500", &fmu);
    let err = String::from_utf8_lossy(&failed.stderr);
    assert!(
        !failed.status.success(),
        "exit 0 with a directory as the OSP file"
    );
    assert!(
        std::fs::read(&fmu).unwrap() == before,
        "Mooring.fmu replaced"
    );
    assert_eq!(
        names(&dir),
        ["Mooring.fmu", "Mooring_OspModelDescription.xml"],
        "a temporary or partial file is left"
    );
    assert!(
        err.contains("Mooring_OspModelDescription.xml")
            && err.contains("a directory stands in its place"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&tmp);
}
