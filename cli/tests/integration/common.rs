//! What the CLI's integration tests share: the binary under test, the repository's root (for
//! `examples/`), and a run of the binary that no test lets panic.
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The `mooring` binary of this build.
pub const BIN: &str = env!("CARGO_BIN_EXE_mooring");

/// The repository's root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("the CLI crate is a folder of the repository")
        .to_path_buf()
}

/// `mooring ARGS`, its output; a panic message on standard error fails the test.
pub fn mooring<S: AsRef<std::ffi::OsStr>>(args: &[S]) -> Output {
    let o = Command::new(BIN).args(args).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!err.contains("panicked"), "{err}");
    o
}
