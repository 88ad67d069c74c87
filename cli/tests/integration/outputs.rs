//! No output lost: a command that fails leaves the files it would have replaced
//! byte-identical and no temporary file behind (`mooring_fmu::io::output`): on a full disk (a
//! 64 KiB tmpfs, mounted when the tests run as root; skipped with the reason otherwise), and
//! when one of a command's two outputs cannot be written (a directory in its place).
use crate::common::{mooring, root};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The names in `dir`, sorted.
fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// A tmpfs of `size` mounted on a new directory, unmounted when dropped.
struct Tmpfs(PathBuf);

impl Tmpfs {
    /// The mount, or why there is none.
    fn mount(at: &Path, size: &str) -> Result<Tmpfs, String> {
        std::fs::create_dir_all(at).map_err(|e| e.to_string())?;
        let o = Command::new("mount")
            .args(["-t", "tmpfs", "-o", &format!("size={size}"), "tmpfs"])
            .arg(at)
            .output()
            .map_err(|e| format!("cannot run mount: {e}"))?;
        if !o.status.success() {
            return Err(String::from_utf8_lossy(&o.stderr).trim().to_string());
        }
        Ok(Tmpfs(at.to_path_buf()))
    }
}

impl Drop for Tmpfs {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(&self.0).status();
    }
}

#[test]
fn a_full_disk_leaves_the_existing_output_as_it_was() {
    let tmp = tempfile::tempdir().unwrap();
    let fs = match Tmpfs::mount(&tmp.path().join("small"), "64k") {
        Ok(fs) => fs,
        Err(why) => {
            eprintln!("skipped: no 64 KiB tmpfs could be mounted ({why})");
            return;
        }
    };
    let out = fs.0.join("static.csv");
    let system = root().join("examples/slack.json");
    let ok = mooring(&[
        "static".as_ref(),
        "--system".as_ref(),
        system.as_os_str(),
        "-o".as_ref(),
        out.as_os_str(),
    ]);
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    let before = std::fs::read(&out).unwrap();
    // 20000 rows, some 450 KB: more than the file system holds.
    let full = mooring(&[
        "static".as_ref(),
        "--system".as_ref(),
        system.as_os_str(),
        "--points".as_ref(),
        "20000".as_ref(),
        "-o".as_ref(),
        out.as_os_str(),
    ]);
    let err = String::from_utf8_lossy(&full.stderr);
    assert!(!full.status.success(), "a full disk gave exit 0");
    let after = std::fs::read(&out).unwrap();
    assert!(
        after == before,
        "static.csv changed: {} bytes before, {} after",
        before.len(),
        after.len()
    );
    assert_eq!(names(&fs.0), ["static.csv"], "a temporary file is left");
    assert!(
        err.contains("static.csv") && err.contains("No space left on device"),
        "{err}"
    );
}

#[test]
fn a_figure_is_not_replaced_when_the_curve_beside_it_cannot_be_written() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let (png, csv) = (dir.join("static.png"), dir.join("static.csv"));
    let system = root().join("examples/slack.json");
    let run = |range: &str| {
        mooring(&[
            "static".as_ref(),
            "--system".as_ref(),
            system.as_os_str(),
            "--range".as_ref(),
            range.as_ref(),
            "--plot".as_ref(),
            png.as_os_str(),
            "-o".as_ref(),
            csv.as_os_str(),
        ])
    };
    let ok = run("30");
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    let before = std::fs::read(&png).unwrap();
    std::fs::remove_file(&csv).unwrap();
    std::fs::create_dir(&csv).unwrap();
    // Another figure (range 40 m) whose curve has a directory in its place.
    let failed = run("40");
    let err = String::from_utf8_lossy(&failed.stderr);
    assert!(!failed.status.success(), "exit 0 with a directory as -o");
    assert!(
        std::fs::read(&png).unwrap() == before,
        "static.png replaced"
    );
    assert_eq!(
        names(dir),
        ["static.csv", "static.png"],
        "a temporary file is left"
    );
    assert!(
        err.contains("static.csv") && err.contains("a directory stands in its place"),
        "{err}"
    );
}
