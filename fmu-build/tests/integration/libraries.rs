//! `--library PLATFORM=PATH`: a regular file only (its type checked
//! before it is opened: a named pipe cannot block, a device cannot fill the memory), at most
//! 64 MiB, the shared library of the platform named exporting the 34 FMI 2.0 functions.
//! Refused before anything else is done (no identification, no FMU).

use crate::common::{fmu_build, linux_library, root, stderr, windows_library, Scratch};
use std::io::Read;
use std::path::Path;
use std::time::{Duration, Instant};

/// Packages examples/slack.json without its equivalent model (no identification) with
/// `libraries` into `out`: (success, stderr), within 60 s (a blocked read fails the test
/// instead of hanging it).
fn package(libraries: &[String], out: &Path) -> (bool, String) {
    let mut child = fmu_build()
        .args(["--system", "examples/slack.json", "--no-equivalent"])
        .args(libraries)
        .arg("-o")
        .arg(out)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let mut err = String::new();
            child
                .stderr
                .take()
                .unwrap()
                .read_to_string(&mut err)
                .unwrap();
            return (status.success(), err);
        }
        if start.elapsed() > Duration::from_secs(60) {
            let _ = child.kill();
            let _ = child.wait();
            panic!("fmu-build {libraries:?} did not finish in 60 s");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

fn lib(platform: &str, path: &Path) -> String {
    format!("--library={platform}={}", path.display())
}

/// `bytes` with the first `from` replaced by `to` (same length).
fn patched(bytes: &[u8], from: &[u8], to: &[u8]) -> Vec<u8> {
    assert_eq!(from.len(), to.len());
    let at = bytes
        .windows(from.len())
        .position(|w| w == from)
        .expect("the name is in the library");
    let mut b = bytes.to_vec();
    b[at..at + to.len()].copy_from_slice(to);
    b
}

/// The real libraries are packaged, byte for byte.
#[test]
fn real_libraries_packaged() {
    let dir = Scratch::new("lib-real");
    let out = dir.join("m.fmu");
    let (ok, err) = package(
        &[
            lib("linux64", linux_library()),
            lib("win64", windows_library()),
        ],
        &out,
    );
    assert!(ok, "{err}");
    let mut z = zip::ZipArchive::new(std::fs::File::open(&out).unwrap()).unwrap();
    for (name, path) in [
        ("binaries/linux64/Mooring.so", linux_library()),
        ("binaries/win64/Mooring.dll", windows_library()),
    ] {
        let mut b = Vec::new();
        z.by_name(name).unwrap().read_to_end(&mut b).unwrap();
        assert!(b == std::fs::read(path).unwrap(), "{name} differs");
    }
}

/// Each refusal names the library and why; no FMU is written.
#[test]
fn what_is_not_the_platforms_library_refused() {
    let dir = Scratch::new("lib-refused");
    let so = std::fs::read(linux_library()).unwrap();
    let dll = std::fs::read(windows_library()).unwrap();
    let text = dir.join("notes.txt");
    std::fs::write(&text, "an FMU library, honestly\n").unwrap();
    let short_so = dir.join("short.so");
    std::fs::write(&short_so, &so[..so.len() / 2]).unwrap();
    let short_dll = dir.join("short.dll");
    std::fs::write(&short_dll, &dll[..dll.len() / 2]).unwrap();
    let header_only = dir.join("header.so");
    std::fs::write(&header_only, &so[..40]).unwrap();
    let no_step_so = dir.join("nostep.so");
    std::fs::write(&no_step_so, patched(&so, b"fmi2DoStep\0", b"fmi2DoStop\0")).unwrap();
    let no_step_dll = dir.join("nostep.dll");
    std::fs::write(
        &no_step_dll,
        patched(&dll, b"fmi2DoStep\0", b"fmi2DoStop\0"),
    )
    .unwrap();
    let hostname = Path::new("/etc/hostname");
    let cases: Vec<(String, &str)> = vec![
        (lib("linux64", hostname), "not an ELF shared object"),
        (lib("linux64", &text), "neither ELF nor PE"),
        (lib("win64", &text), "not a Windows DLL"),
        (
            lib("linux64", windows_library()),
            "not an ELF shared object: a DOS/PE file",
        ),
        (
            lib("win64", linux_library()),
            "not a Windows DLL: an ELF file",
        ),
        (lib("linux64", &short_so), "truncated or damaged ELF file"),
        (lib("linux64", &header_only), "truncated ELF file (40 bytes"),
        (lib("win64", &short_dll), "truncated or damaged PE file"),
        (
            lib("linux64", &no_step_so),
            "it exports 33 of the 34 FMI 2.0 functions: missing fmi2DoStep",
        ),
        (
            lib("win64", &no_step_dll),
            "it exports 33 of the 34 FMI 2.0 functions: missing fmi2DoStep",
        ),
        (
            lib("linux64", &root().join("Cargo.toml")),
            "neither ELF nor PE",
        ),
        (
            lib("linux64", Path::new("/dev/zero")),
            "it is a character device, not a regular file",
        ),
        (
            lib("linux64", &dir.0),
            "it is a directory, not a regular file",
        ),
        (lib("darwin64", linux_library()), "not checked"),
    ];
    for (arg, says) in cases {
        let out = dir.join("never.fmu");
        let (ok, err) = package(std::slice::from_ref(&arg), &out);
        assert!(!ok, "{arg} accepted");
        assert!(
            err.contains(says) && err.contains("not packaged"),
            "{arg}: {err}"
        );
        assert!(!out.exists(), "{arg}: an FMU was written");
    }
}

/// A named pipe is refused at once with the reason (it was opened and read: blocked until a
/// writer came, forever).
#[cfg(unix)]
#[test]
fn named_pipe_refused_without_blocking() {
    let dir = Scratch::new("lib-fifo");
    let fifo = dir.join("lib.so");
    let made = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap();
    assert!(made.success());
    let out = dir.join("never.fmu");
    let start = Instant::now();
    let (ok, err) = package(&[lib("linux64", &fifo)], &out);
    assert!(!ok && !out.exists(), "{err}");
    assert!(
        err.contains("it is a named pipe, not a regular file"),
        "{err}"
    );
    assert!(start.elapsed() < Duration::from_secs(20));
}

/// A library is read before the identification: a bad one is refused at once, not after it.
#[test]
fn library_checked_before_the_identification() {
    let dir = Scratch::new("lib-first");
    let out = dir.join("never.fmu");
    let o = fmu_build()
        .args([
            "--system",
            "examples/slack.json",
            "--library=linux64=/etc/hostname",
        ])
        .arg("-o")
        .arg(&out)
        .output()
        .unwrap();
    let err = stderr(&o);
    assert!(!o.status.success() && !out.exists(), "{err}");
    assert!(!err.contains("identifying"), "{err}");
}
