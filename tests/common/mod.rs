//! Helpers shared by the integration tests of the `mooring_fmu` package.
//!
//! One policy for the programs under test: an environment variable names a built artefact
//! (`MOORING_BIN` for the CLI); without it, the artefact of this build's target directory is
//! used, and built with cargo when it is missing.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// The target directory of this build (`target/`), from the test executable's own path
/// (`target/<profile>/deps/<test>-<hash>`).
pub fn target_dir() -> PathBuf {
    let exe = std::env::current_exe().expect("the test executable's path");
    exe.parent() // deps
        .and_then(Path::parent) // <profile>
        .and_then(Path::parent) // target
        .expect("the test executable lies in target/<profile>/deps")
        .to_path_buf()
}

/// The build profile of this test executable (`release` or `debug`).
fn profile_dir() -> PathBuf {
    let exe = std::env::current_exe().expect("the test executable's path");
    exe.parent()
        .and_then(Path::parent)
        .expect("the test executable lies in target/<profile>/deps")
        .to_path_buf()
}

/// The `mooring` CLI: `$MOORING_BIN`, else `target/<profile>/mooring`, built (package
/// `mooring-cli`, same profile) when missing.
pub fn mooring_bin() -> &'static Path {
    static BIN: OnceLock<PathBuf> = OnceLock::new();
    BIN.get_or_init(|| {
        if let Some(p) = std::env::var_os("MOORING_BIN") {
            return PathBuf::from(p);
        }
        let dir = profile_dir();
        let exe = dir.join(format!("mooring{}", std::env::consts::EXE_SUFFIX));
        if !exe.exists() {
            let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
            let mut cmd = std::process::Command::new(cargo);
            cmd.current_dir(env!("CARGO_MANIFEST_DIR")).args([
                "build",
                "-q",
                "-p",
                "mooring-cli",
                "--bin",
                "mooring",
            ]);
            if dir.file_name().is_some_and(|n| n == "release") {
                cmd.arg("--release");
            }
            let st = cmd
                .status()
                .expect("cannot run cargo to build the mooring CLI");
            assert!(st.success(), "building the mooring CLI failed");
        }
        exe
    })
}
