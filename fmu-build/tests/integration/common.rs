//! What the packager's tests share: the source tree, the packager under test and the real FMU
//! libraries it packages (the packager checks that a library is one: no stand-in bytes).
//!
//! The libraries, as the root package's tests find their artefacts (tests/common/mod.rs): those
//! of `make fmu-package` (fmu-build/build-libs.sh) when they are there, else built with cargo
//! (a missing library is never a skip):
//! * linux64: `target/linux64/libmooring_fmu_binary.so`, else
//!   `target/release/libmooring_fmu_binary.so` (`cargo build --release -p mooring-fmu-binary
//!   -p fmu-build`, what the in-tree packager itself runs without `--library`);
//! * win64: `target/x86_64-pc-windows-gnu/dist/mooring_fmu_binary.dll` (`cargo build --profile
//!   dist -p mooring-fmu-binary --lib --target x86_64-pc-windows-gnu`, as build-libs.sh).
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

/// The source tree's root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

/// The packager under test: this build's `fmu-build`, or `$FMU_BUILD_UNDER_TEST` (another
/// build, e.g. one from before a refusal existed, to see the tests that it fails).
pub fn fmu_build() -> Command {
    let bin = std::env::var_os("FMU_BUILD_UNDER_TEST").map_or_else(
        || PathBuf::from(env!("CARGO_BIN_EXE_fmu-build")),
        PathBuf::from,
    );
    let mut c = Command::new(bin);
    c.current_dir(root());
    c
}

/// stderr of `o`, lossy.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The target directory of this build, from the test executable's path
/// (`target/<profile>/deps/<test>-<hash>`).
fn target_dir() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    exe.ancestors()
        .nth(3)
        .expect("the test executable lies in target/<profile>/deps")
        .to_path_buf()
}

fn cargo(args: &[&str]) {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let st = Command::new(&cargo)
        .current_dir(root())
        .args(args)
        .status()
        .unwrap_or_else(|e| panic!("cannot run {cargo}: {e}"));
    assert!(st.success(), "cargo {args:?} failed");
}

/// A real linux64 FMU library (module docs).
pub fn linux_library() -> &'static Path {
    static LIB: OnceLock<PathBuf> = OnceLock::new();
    LIB.get_or_init(|| {
        let t = target_dir();
        let shipped = t.join("linux64/libmooring_fmu_binary.so");
        if shipped.is_file() {
            return shipped;
        }
        let host = t.join("release/libmooring_fmu_binary.so");
        if !host.is_file() {
            cargo(&[
                "build",
                "--release",
                "-p",
                "mooring-fmu-binary",
                "-p",
                "fmu-build",
            ]);
        }
        host
    })
}

/// A real win64 FMU library (module docs).
pub fn windows_library() -> &'static Path {
    static LIB: OnceLock<PathBuf> = OnceLock::new();
    LIB.get_or_init(|| {
        let dll = target_dir().join("x86_64-pc-windows-gnu/dist/mooring_fmu_binary.dll");
        if !dll.is_file() {
            cargo(&[
                "build",
                "--profile",
                "dist",
                "-p",
                "mooring-fmu-binary",
                "--lib",
                "--target",
                "x86_64-pc-windows-gnu",
            ]);
        }
        dll
    })
}

/// `--library linux64=<the real library>`.
pub fn linux64() -> String {
    format!("--library=linux64={}", linux_library().display())
}

/// A scratch directory `fmu-build-NAME-PID`, removed when dropped.
pub struct Scratch(pub PathBuf);

impl Scratch {
    pub fn new(name: &str) -> Scratch {
        let d = std::env::temp_dir().join(format!("fmu-build-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        Scratch(d)
    }

    pub fn join(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}
