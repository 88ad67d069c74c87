//! The FMU's shared libraries: `binaries/<platform>/Mooring.<ext>`.
//!
//! `--library PLATFORM=PATH` (repeatable, one per platform) packages the given files, e.g.
//! `--library linux64=target/linux64/libmooring_fmu_binary.so --library
//! win64=target/x86_64-pc-windows-gnu/dist/mooring_fmu_binary.dll` (what `make fmu-package` passes).
//! Without any, [`default_libraries`]:
//! 1. installed (`make install PREFIX=DIR`): every `DIR/lib/mooring-fmu/binaries/<platform>/
//!    Mooring.<ext>`, `DIR` being the parent of the folder of the running executable
//!    (`DIR/bin/fmu-build`); no cargo, no source tree;
//! 2. else, when the running executable is a build of the source tree it was compiled from
//!    (inside that tree or `$CARGO_TARGET_DIR`), [`build_host_library`] builds the host's
//!    library with `cargo build --release` and packages it as `linux64`;
//! 3. else an error naming where it looked.
//!
//! Every library is read ([`read_checked`]) before anything else is done (the
//! identification included): a regular file only, its type checked before it is opened (a
//! named pipe, a device, a directory refused with what it is), at most [`MAX_LIBRARY_BYTES`],
//! and the shared library of its platform exporting the FMI 2.0 functions
//! ([`crate::binary::check`]).

use anyhow::{anyhow, bail, Context, Result};
use mooring_fmu::fmu::MODEL_IDENTIFIER;
use mooring_fmu::io::textfile::read_bytes;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::str::FromStr;

/// The platform folders of FMI 2.0 (section 2.1.1 of the standard) and their library suffix.
pub const PLATFORMS: [(&str, &str); 6] = [
    ("darwin32", "dylib"),
    ("darwin64", "dylib"),
    ("linux32", "so"),
    ("linux64", "so"),
    ("win32", "dll"),
    ("win64", "dll"),
];

/// One `--library PLATFORM=PATH`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LibrarySpec {
    pub platform: &'static str,
    pub path: PathBuf,
}

impl FromStr for LibrarySpec {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        let names = || {
            PLATFORMS
                .iter()
                .map(|(p, _)| *p)
                .collect::<Vec<_>>()
                .join(", ")
        };
        let Some((platform, path)) = s.split_once('=') else {
            return Err(format!(
                "`{s}`: expected PLATFORM=PATH, PLATFORM one of {}",
                names()
            ));
        };
        let Some(&(platform, _)) = PLATFORMS.iter().find(|(p, _)| *p == platform) else {
            return Err(format!(
                "unknown platform `{platform}` (FMI 2.0 platforms: {})",
                names()
            ));
        };
        if path.is_empty() {
            return Err(format!("`{s}`: empty path"));
        }
        Ok(LibrarySpec {
            platform,
            path: PathBuf::from(path),
        })
    }
}

/// The largest library read [bytes] (64 MiB; the shipped ones are under 3 MB, a host build
/// with its symbols some 10 MB).
pub const MAX_LIBRARY_BYTES: u64 = 64 << 20;

/// The bytes of the library `s`, checked (module docs): a regular file (its type checked
/// before it is opened, so a named pipe cannot block), at most [`MAX_LIBRARY_BYTES`], the
/// shared library of `s.platform` exporting the FMI 2.0 functions.
pub fn read_checked(s: &LibrarySpec) -> Result<Vec<u8>> {
    let at = format!("--library {}={}", s.platform, s.path.display());
    // read_bytes checks the file's kind before it opens it.
    let bytes = read_bytes(&s.path, MAX_LIBRARY_BYTES)
        .map_err(|e| anyhow!("{at}: cannot read it: {e}; not packaged"))?;
    crate::binary::check(s.platform, &bytes).map_err(|e| anyhow!("{at}: {e}; not packaged"))?;
    Ok(bytes)
}

/// The archive path of the library of `platform`: `binaries/linux64/Mooring.so`.
pub fn archive_name(platform: &str) -> String {
    let ext = PLATFORMS
        .iter()
        .find(|(p, _)| *p == platform)
        .map_or("so", |(_, e)| *e);
    format!("binaries/{platform}/{MODEL_IDENTIFIER}.{ext}")
}

/// The given libraries sorted by platform (the archive's fixed order); refuses a platform
/// given twice.
pub fn sorted(specs: &[LibrarySpec]) -> Result<Vec<LibrarySpec>> {
    let mut v = specs.to_vec();
    v.sort_by(|a, b| a.platform.cmp(b.platform));
    if let Some(w) = v.windows(2).find(|w| w[0].platform == w[1].platform) {
        bail!(
            "--library {} given twice ({} and {})",
            w[0].platform,
            w[0].path.display(),
            w[1].path.display()
        );
    }
    Ok(v)
}

/// The installation's library folder of the executable `exe`: `DIR/lib/mooring-fmu` for
/// `DIR/bin/fmu-build`.
pub fn installed_dir(exe: &Path) -> Option<PathBuf> {
    Some(exe.parent()?.parent()?.join("lib").join("mooring-fmu"))
}

/// The libraries installed under `dir` (`binaries/<platform>/Mooring.<ext>`), by platform.
pub fn installed_libraries(dir: &Path) -> Vec<LibrarySpec> {
    PLATFORMS
        .iter()
        .map(|(p, _)| LibrarySpec {
            platform: p,
            path: dir.join(archive_name(p)),
        })
        .filter(|s| s.path.is_file())
        .collect()
}

/// The libraries packaged without `--library` (module docs): installed, or built in the
/// source tree, or an error saying where they were looked for.
pub fn default_libraries() -> Result<Vec<LibrarySpec>> {
    let exe = std::env::current_exe().context("cannot locate the running fmu-build")?;
    let exe = exe.canonicalize().unwrap_or(exe);
    let dir = installed_dir(&exe);
    if let Some(d) = &dir {
        let found = installed_libraries(d);
        if !found.is_empty() {
            return Ok(found);
        }
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("fmu-build is inside the workspace")
        .to_path_buf();
    let in_tree = root.join("Cargo.toml").is_file()
        && (exe.starts_with(&root)
            || std::env::var_os("CARGO_TARGET_DIR")
                .map(PathBuf::from)
                .is_some_and(|t| exe.starts_with(t)));
    if in_tree {
        return Ok(vec![LibrarySpec {
            platform: "linux64",
            path: build_host_library(&root)?,
        }]);
    }
    let looked = dir.map_or_else(
        || "(no installation folder above the executable)".to_string(),
        |d| {
            format!(
                "{}/binaries/<platform>/{MODEL_IDENTIFIER}.<so|dll|dylib>",
                d.display()
            )
        },
    );
    bail!(
        "no FMU library found: {} is neither an installation (looked for {looked}; \
         `make install PREFIX=DIR` puts them there) nor a build in the source tree {}; \
         give the libraries with --library PLATFORM=PATH",
        exe.display(),
        root.display()
    )
}

/// Builds the host's cdylib (`cargo build --release -p mooring-fmu-binary -p fmu-build`) and
/// returns its path (`target/release/libmooring_fmu_binary.so`).
pub fn build_host_library(root: &Path) -> Result<PathBuf> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let status = Command::new(&cargo)
        // With fmu-build in the package set, the features of shared dependencies unify as
        // when fmu-build itself was built.
        .args([
            "build",
            "--release",
            "-p",
            "mooring-fmu-binary",
            "-p",
            "fmu-build",
        ])
        .current_dir(root)
        .status()
        .with_context(|| format!("cannot run {cargo}"))?;
    if !status.success() {
        bail!("building the FMU library failed ({status})");
    }
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"));
    let target = if target.is_absolute() {
        target
    } else {
        root.join(target)
    };
    let lib = target.join("release/libmooring_fmu_binary.so");
    if !lib.is_file() {
        bail!("the build did not produce {}", lib.display());
    }
    Ok(lib)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn specs_parse() {
        let s: LibrarySpec = "win64=a/b=c.dll".parse().unwrap();
        assert_eq!(s.platform, "win64");
        assert_eq!(s.path, PathBuf::from("a/b=c.dll"));
        assert!("linux64".parse::<LibrarySpec>().is_err());
        assert!("/tmp/x.so".parse::<LibrarySpec>().is_err());
        assert!("win65=x.dll".parse::<LibrarySpec>().is_err());
        assert!("linux64=".parse::<LibrarySpec>().is_err());
    }

    #[test]
    fn names_and_order() {
        assert_eq!(archive_name("linux64"), "binaries/linux64/Mooring.so");
        assert_eq!(archive_name("win64"), "binaries/win64/Mooring.dll");
        assert_eq!(archive_name("darwin64"), "binaries/darwin64/Mooring.dylib");
        let w: LibrarySpec = "win64=m.dll".parse().unwrap();
        let l: LibrarySpec = "linux64=m.so".parse().unwrap();
        let v = sorted(&[w.clone(), l.clone()]).unwrap();
        assert_eq!(v, vec![l.clone(), w]);
        assert!(sorted(&[l.clone(), l]).is_err());
    }

    #[test]
    fn installed_layout() {
        let exe = Path::new("/opt/m/bin/fmu-build");
        let dir = installed_dir(exe).unwrap();
        assert_eq!(dir, PathBuf::from("/opt/m/lib/mooring-fmu"));
        let tmp = std::env::temp_dir().join(format!("fmu-build-lib-{}", std::process::id()));
        std::fs::create_dir_all(tmp.join("binaries/win64")).unwrap();
        std::fs::create_dir_all(tmp.join("binaries/linux64")).unwrap();
        assert!(installed_libraries(&tmp).is_empty());
        std::fs::write(tmp.join("binaries/win64/Mooring.dll"), b"x").unwrap();
        std::fs::write(tmp.join("binaries/linux64/Mooring.so"), b"x").unwrap();
        let found = installed_libraries(&tmp);
        let _ = std::fs::remove_dir_all(&tmp);
        let platforms: Vec<_> = found.iter().map(|s| s.platform).collect();
        assert_eq!(platforms, ["linux64", "win64"]);
    }
}
