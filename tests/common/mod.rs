//! Helpers shared by the integration tests of the `mooring_fmu` package.
//!
//! One policy for the programs under test: an environment variable names a built artefact
//! (`MOORING_BIN` for the CLI; `MOORING_FMU`, `MOORING_MEMORY_FMU`, `MOORING_SPREAD8_FMU` for
//! the FMUs, [`Fmu`]); without it, the artefact of this build's target directory is used, and
//! built with cargo when it is missing (a missing artefact is never a skip).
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

/// The packaged FMUs under test, as `make fmu-package` writes them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Fmu {
    /// `target/fmu/Mooring.fmu`: examples/slack.json with its equivalent model.
    Mooring,
    /// `target/fmu/MooringMemory.fmu`: the same system with the memory model.
    Memory,
    /// `target/fmu/spread8/Spread8.fmu`: examples/spread8.json in three degrees of freedom,
    /// with its spread equivalent model (a version-3 coefficient file; the default model).
    Spread8,
}

impl Fmu {
    /// The environment variable naming the FMU (`make test` sets it).
    pub fn var(self) -> &'static str {
        match self {
            Fmu::Mooring => "MOORING_FMU",
            Fmu::Memory => "MOORING_MEMORY_FMU",
            Fmu::Spread8 => "MOORING_SPREAD8_FMU",
        }
    }

    /// The FMU's place under the target directory.
    fn default_path(self) -> PathBuf {
        let fmu = target_dir().join("fmu");
        match self {
            Fmu::Mooring => fmu.join("Mooring.fmu"),
            Fmu::Memory => fmu.join("MooringMemory.fmu"),
            Fmu::Spread8 => fmu.join("spread8").join("Spread8.fmu"),
        }
    }

    /// The packager's arguments before `-o` (as in `make fmu-package`).
    fn build_args(self) -> &'static [&'static str] {
        match self {
            Fmu::Mooring => &["--system", "examples/slack.json", "--accept-poor-fit"],
            Fmu::Memory => &["--system", "examples/slack.json", "--model", "memory"],
            Fmu::Spread8 => &["--system", "examples/spread8.json", "--accept-poor-fit"],
        }
    }

    /// The FMU file (or unzipped directory): `$VAR` (relative to the package root when not
    /// absolute), else [`Fmu::default_path`], packaged with
    /// `cargo run --release -p fmu-build -- <build_args> -o <path>` when missing. Resolved once
    /// per test process.
    pub fn path(self) -> &'static Path {
        static PATHS: std::sync::Mutex<Vec<(Fmu, &'static Path)>> =
            std::sync::Mutex::new(Vec::new());
        let mut known = PATHS.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((_, p)) = known.iter().find(|(f, _)| *f == self) {
            return p;
        }
        let p = match std::env::var_os(self.var()) {
            Some(p) => {
                let p = PathBuf::from(p);
                let p = if p.is_absolute() {
                    p
                } else {
                    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(p)
                };
                assert!(
                    p.exists(),
                    "{} = {} does not exist: build it with `make fmu-package`",
                    self.var(),
                    p.display()
                );
                p
            }
            None => {
                let p = self.default_path();
                if !p.exists() {
                    self.build(&p);
                }
                p
            }
        };
        let p: &'static Path = Box::leak(p.into_boxed_path());
        known.push((self, p));
        p
    }

    fn build(self, out: &Path) {
        if let Some(dir) = out.parent() {
            std::fs::create_dir_all(dir).expect("the FMU's directory");
        }
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        let st = std::process::Command::new(cargo)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .args(["run", "--release", "-q", "-p", "fmu-build", "--"])
            .args(self.build_args())
            .arg("-o")
            .arg(out)
            .status()
            .expect("cannot run cargo to package the FMU");
        assert!(
            st.success(),
            "packaging {} failed; set {} to a built FMU (`make fmu-package`)",
            out.display(),
            self.var()
        );
    }
}
