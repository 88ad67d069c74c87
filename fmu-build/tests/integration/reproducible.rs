//! Two packagings of the same inputs give byte-identical FMUs; `SOURCE_DATE_EPOCH` sets the
//! entries' times and `generationDateAndTime`, which is left out without it.

use crate::common::{linux_library, root, windows_library};
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::Command;

struct Dir(PathBuf);
impl Drop for Dir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Runs fmu-build with `args` into `out`, `SOURCE_DATE_EPOCH` set to `epoch` or removed.
fn package(args: &[&str], out: &Path, epoch: Option<&str>) -> Vec<u8> {
    let mut c = Command::new(env!("CARGO_BIN_EXE_fmu-build"));
    c.current_dir(root()).args(args).arg("-o").arg(out);
    match epoch {
        Some(e) => c.env("SOURCE_DATE_EPOCH", e),
        None => c.env_remove("SOURCE_DATE_EPOCH"),
    };
    let o = c.output().unwrap();
    assert!(
        o.status.success(),
        "fmu-build failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    std::fs::read(out).unwrap()
}

fn entry(fmu: &[u8], name: &str) -> Vec<u8> {
    let mut z = zip::ZipArchive::new(std::io::Cursor::new(fmu)).unwrap();
    let mut f = z.by_name(name).unwrap();
    let mut v = Vec::new();
    f.read_to_end(&mut v).unwrap();
    v
}

/// (year, month, day, hour, minute, second) of a zip entry.
type Time = (u16, u8, u8, u8, u8, u8);

/// (name, DOS time, unix mode) of every entry, in archive order.
fn listing(fmu: &[u8]) -> Vec<(String, Time, Option<u32>)> {
    let mut z = zip::ZipArchive::new(std::io::Cursor::new(fmu)).unwrap();
    (0..z.len())
        .map(|i| {
            let f = z.by_index(i).unwrap();
            let t = f.last_modified().unwrap();
            (
                f.name().to_string(),
                (
                    t.year(),
                    t.month(),
                    t.day(),
                    t.hour(),
                    t.minute(),
                    t.second(),
                ),
                f.unix_mode(),
            )
        })
        .collect()
}

#[test]
fn same_inputs_same_bytes() {
    let dir = Dir(std::env::temp_dir().join(format!("fmu-build-repro-{}", std::process::id())));
    std::fs::create_dir_all(&dir.0).unwrap();
    let p = |n: &str| dir.0.join(n);
    // The real libraries (the packager checks them; it copies their bytes).
    std::fs::copy(linux_library(), p("lib.so")).unwrap();
    std::fs::copy(windows_library(), p("lib.dll")).unwrap();
    let linux = format!("linux64={}", p("lib.so").display());
    let win = format!("win64={}", p("lib.dll").display());

    // First packaging identifies the coefficients; later ones package that file.
    let base = ["--system", "examples/slack.json"];
    let first = package(
        &[&base[..], &["--library", &win, "--library", &linux]].concat(),
        &p("0.fmu"),
        None,
    );
    std::fs::write(p("c.json"), entry(&first, "resources/coefficients.json")).unwrap();
    let c = p("c.json");
    let args = [
        &base[..],
        &["--coefficients", c.to_str().unwrap()],
        &["--library", &linux, "--library", &win],
    ]
    .concat();

    let a = package(&args, &p("a.fmu"), None);
    let b = package(&args, &p("b.fmu"), None);
    assert!(
        a == b,
        "two packagings differ ({} and {} bytes)",
        a.len(),
        b.len()
    );
    // The identified and the given coefficients, and the library order given, change nothing.
    assert!(
        first == a,
        "identified vs given coefficients, or --library order, differ"
    );

    let fixed = (1980, 1, 1, 0, 0, 0);
    let want: Vec<_> = [
        "modelDescription.xml",
        "binaries/linux64/Mooring.so",
        "binaries/win64/Mooring.dll",
        "resources/system.json",
        "resources/coefficients.json",
    ]
    .iter()
    .map(|n| (n.to_string(), fixed, Some(0o100644)))
    .collect();
    assert_eq!(listing(&a), want);
    assert_eq!(
        entry(&a, "binaries/win64/Mooring.dll"),
        std::fs::read(p("lib.dll")).unwrap()
    );
    let xml = String::from_utf8(entry(&a, "modelDescription.xml")).unwrap();
    assert!(!xml.contains("generationDateAndTime"), "{xml}");

    // SOURCE_DATE_EPOCH: the entries' time and generationDateAndTime, reproducibly.
    let e1 = package(&args, &p("e1.fmu"), Some("1700000000"));
    let e2 = package(&args, &p("e2.fmu"), Some("1700000000"));
    assert!(e1 == e2, "two packagings with SOURCE_DATE_EPOCH differ");
    assert!(e1 != a);
    let stamped: Vec<_> = want
        .iter()
        .map(|(n, _, m)| (n.clone(), (2023, 11, 14, 22, 13, 20), *m))
        .collect();
    assert_eq!(listing(&e1), stamped);
    let xml = String::from_utf8(entry(&e1, "modelDescription.xml")).unwrap();
    assert!(
        xml.contains("generationDateAndTime=\"2023-11-14T22:13:20Z\""),
        "{xml}"
    );
}

#[test]
fn bad_library_options_refused() {
    let out = std::env::temp_dir().join(format!("fmu-build-lib-opt-{}.fmu", std::process::id()));
    for (lib, msg) in [
        ("/tmp/libmooring_fmu_binary.so", "expected PLATFORM=PATH"),
        ("win65=/tmp/m.dll", "unknown platform `win65`"),
    ] {
        let o = Command::new(env!("CARGO_BIN_EXE_fmu-build"))
            .current_dir(root())
            .args(["--system", "examples/slack.json", "--library", lib, "-o"])
            .arg(&out)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success() && err.contains(msg), "{lib}: {err}");
        assert!(!out.exists());
    }
    let so = root().join("Cargo.toml"); // any readable file: refused before it is read
    let twice = format!("linux64={}", so.display());
    let o = Command::new(env!("CARGO_BIN_EXE_fmu-build"))
        .current_dir(root())
        .args(["--system", "examples/slack.json"])
        .args(["--library", &twice, "--library", &twice, "-o"])
        .arg(&out)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && err.contains("--library linux64 given twice"),
        "{err}"
    );
    assert!(!out.exists());
}
