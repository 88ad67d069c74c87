//! Writing output files without losing the ones they replace: the one writer of the CLI and
//! the packager.
//!
//! A file is written to a temporary file in the target's own directory
//! (`.<name>.<pid>.<n>.tmp`, created new: it never overwrites anything), flushed and synced to
//! the disk, then renamed over the target, which so changes in one step from its old content
//! to the complete new one. On any error the temporary is removed and the target is left as
//! it was: a full disk, a read-only directory or a directory standing in the target's place
//! leaves an existing output byte-identical.
//!
//! A command writing several files stages them all in one [`Outputs`] before renaming any
//! ([`Outputs::commit`]): every file is complete on disk and every target checked (not a
//! directory) before the first rename, so a failure leaves the old set whole. The renames
//! themselves, in one directory each, fail only when the file system changes under the
//! command.
//!
//! Conventions:
//! - The target's directory is created when missing (as `mkdir -p`).
//! - A target that is a symbolic link is written through: the file it points to is replaced
//!   and the link stays.
//! - A replaced file's permissions are kept; a new file gets the process's defaults.
//! - Errors name the target and say which step failed ([`WriteError`]).

use std::fmt;
use std::fs::{File, OpenOptions};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;

/// Why an output file could not be written; the target is unchanged.
#[derive(Debug)]
pub struct WriteError {
    /// The file that was to be written.
    pub path: PathBuf,
    /// What failed, e.g. `cannot write the temporary file ...: No space left on device`.
    pub message: String,
    /// The underlying error's kind.
    pub kind: io::ErrorKind,
}

impl fmt::Display for WriteError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "cannot write {}: {}", self.path.display(), self.message)
    }
}

impl std::error::Error for WriteError {}

/// Write `bytes` to `path`, replacing it in one step (module docs).
pub fn write(path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
    let out = Outputs::new();
    out.add(path, bytes)?;
    out.commit()
}

/// Files staged to be renamed into place together (module docs). Dropped without
/// [`Outputs::commit`], it removes its temporaries and changes no target. It can be shared
/// between threads (`add` takes `&self`).
#[derive(Debug, Default)]
pub struct Outputs {
    staged: Mutex<Vec<Staged>>,
}

/// One complete temporary file and the target it replaces.
#[derive(Debug)]
struct Staged {
    /// As given (for messages).
    target: PathBuf,
    /// Where the rename goes: the target, or the file its symbolic link points to.
    resolved: PathBuf,
    /// The temporary file; `None` once renamed.
    tmp: Option<PathBuf>,
}

impl Drop for Staged {
    fn drop(&mut self) {
        if let Some(tmp) = self.tmp.take() {
            // Best effort: the command is failing already, and its error says why.
            let _ = std::fs::remove_file(tmp);
        }
    }
}

/// The temporaries' numbers in this process (with the process id, a unique name).
static COUNTER: AtomicU64 = AtomicU64::new(0);

impl Outputs {
    /// No file staged.
    pub fn new() -> Outputs {
        Outputs::default()
    }

    /// Write `bytes` to a temporary file beside `path`, to be renamed over it by
    /// [`Outputs::commit`].
    pub fn add(&self, path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
        self.add_with(path, |f| f.write_all(bytes))
    }

    /// As [`Outputs::add`], the content written by `write` into the temporary file (which it
    /// need not flush).
    pub fn add_with(
        &self,
        path: &Path,
        write: impl FnOnce(&mut io::BufWriter<File>) -> io::Result<()>,
    ) -> Result<(), WriteError> {
        let fail = |message: String, kind: io::ErrorKind| WriteError {
            path: path.to_path_buf(),
            message,
            kind,
        };
        let resolved = resolve(path).map_err(|(m, k)| fail(m, k))?;
        let dir = match resolved.parent().filter(|d| !d.as_os_str().is_empty()) {
            Some(d) => d.to_path_buf(),
            None => PathBuf::from("."),
        };
        std::fs::create_dir_all(&dir).map_err(|e| {
            fail(
                format!("cannot create its directory {}: {e}", dir.display()),
                e.kind(),
            )
        })?;
        let old = check_target(&resolved).map_err(|(m, k)| fail(m, k))?;
        let name = resolved
            .file_name()
            .ok_or_else(|| {
                fail(
                    "it names no file (it ends in `..` or `/`)".into(),
                    io::ErrorKind::InvalidInput,
                )
            })?
            .to_string_lossy()
            .into_owned();
        let (tmp, file) = create_temporary(&dir, &name).map_err(|(m, k)| fail(m, k))?;
        // From here on the temporary exists: `staged` removes it when dropped on an error.
        let staged = Staged {
            target: path.to_path_buf(),
            resolved,
            tmp: Some(tmp.clone()),
        };
        let written = (|| {
            if let Some(permissions) = old {
                file.set_permissions(permissions)?;
            }
            let mut w = io::BufWriter::new(file);
            write(&mut w)?;
            let file = w.into_inner().map_err(io::IntoInnerError::into_error)?;
            file.sync_all()
        })();
        written.map_err(|e| {
            fail(
                format!("cannot write the temporary file {}: {e}", tmp.display()),
                e.kind(),
            )
        })?;
        self.staged
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
            .push(staged);
        Ok(())
    }

    /// Rename every staged file into place, in the order added, once every target is checked
    /// again (a directory created in a target's place meanwhile refuses the whole set).
    pub fn commit(self) -> Result<(), WriteError> {
        let mut staged = self
            .staged
            .into_inner()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        for s in &staged {
            check_target(&s.resolved).map_err(|(message, kind)| WriteError {
                path: s.target.clone(),
                message,
                kind,
            })?;
        }
        for s in &mut staged {
            let tmp = s.tmp.as_ref().expect("not renamed yet");
            std::fs::rename(tmp, &s.resolved).map_err(|e| WriteError {
                path: s.target.clone(),
                message: format!(
                    "cannot rename the temporary file {} into place: {e}",
                    tmp.display()
                ),
                kind: e.kind(),
            })?;
            s.tmp = None;
            sync_directory(&s.resolved);
        }
        Ok(())
    }
}

/// The path a write of `path` replaces: `path` itself, or for a symbolic link the file it
/// points to (a link to a missing file is refused).
fn resolve(path: &Path) -> Result<PathBuf, (String, io::ErrorKind)> {
    match std::fs::symlink_metadata(path) {
        Ok(m) if m.file_type().is_symlink() => std::fs::canonicalize(path).map_err(|e| {
            (
                format!("it is a symbolic link that cannot be followed: {e}"),
                e.kind(),
            )
        }),
        _ => Ok(path.to_path_buf()),
    }
}

/// The permissions of the file at `path` when there is one; an error when something other
/// than a regular file stands there.
fn check_target(path: &Path) -> Result<Option<std::fs::Permissions>, (String, io::ErrorKind)> {
    match std::fs::metadata(path) {
        Ok(m) if m.is_file() => Ok(Some(m.permissions())),
        Ok(m) if m.is_dir() => Err((
            "a directory stands in its place".into(),
            io::ErrorKind::IsADirectory,
        )),
        Ok(_) => Err((
            "something other than a regular file (a device, pipe or socket) stands in its place"
                .into(),
            io::ErrorKind::InvalidInput,
        )),
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err((format!("cannot inspect it: {e}"), e.kind())),
    }
}

/// A new file `.<name>.<pid>.<n>.tmp` in `dir` (the first free `n`).
fn create_temporary(dir: &Path, name: &str) -> Result<(PathBuf, File), (String, io::ErrorKind)> {
    let pid = std::process::id();
    let mut last = None;
    for _ in 0..100 {
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let tmp = dir.join(format!(".{name}.{pid}.{n}.tmp"));
        match OpenOptions::new().write(true).create_new(true).open(&tmp) {
            Ok(f) => return Ok((tmp, f)),
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => last = Some(tmp),
            Err(e) => {
                return Err((
                    format!("cannot create a temporary file in {}: {e}", dir.display()),
                    e.kind(),
                ))
            }
        }
    }
    Err((
        format!(
            "cannot create a temporary file in {}: 100 names taken (the last {})",
            dir.display(),
            last.map(|p| p.display().to_string()).unwrap_or_default()
        ),
        io::ErrorKind::AlreadyExists,
    ))
}

/// Sync the directory of `path`, so that the rename survives a crash. Best effort: the new
/// content is in place whatever this returns, and some file systems refuse to sync a
/// directory.
fn sync_directory(path: &Path) {
    let dir = match path.parent().filter(|d| !d.as_os_str().is_empty()) {
        Some(d) => d,
        None => Path::new("."),
    };
    if let Ok(d) = File::open(dir) {
        let _ = d.sync_all();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The names in `dir`.
    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn a_write_replaces_the_file_and_leaves_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("sub/out.csv");
        write(&p, b"first\n").unwrap();
        write(&p, b"second\n").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"second\n");
        assert_eq!(names(&dir.path().join("sub")), ["out.csv"]);
    }

    #[cfg(unix)]
    #[test]
    fn a_replaced_file_keeps_its_permissions() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("out.csv");
        std::fs::write(&p, b"old").unwrap();
        std::fs::set_permissions(&p, std::fs::Permissions::from_mode(0o640)).unwrap();
        write(&p, b"new").unwrap();
        let mode = std::fs::metadata(&p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, 0o640);
    }

    #[cfg(unix)]
    #[test]
    fn a_symbolic_link_is_written_through() {
        let dir = tempfile::tempdir().unwrap();
        let real = dir.path().join("real.csv");
        let link = dir.path().join("link.csv");
        std::fs::write(&real, b"old").unwrap();
        std::os::unix::fs::symlink(&real, &link).unwrap();
        write(&link, b"new").unwrap();
        assert!(std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink());
        assert_eq!(std::fs::read(&real).unwrap(), b"new");
    }

    #[test]
    fn a_directory_in_the_targets_place_is_refused_and_nothing_is_left() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("out.csv");
        std::fs::create_dir(&p).unwrap();
        let e = write(&p, b"x").unwrap_err();
        assert_eq!(e.path, p);
        assert!(
            e.to_string().contains("a directory stands in its place"),
            "{e}"
        );
        assert_eq!(names(dir.path()), ["out.csv"]);
    }

    #[test]
    fn a_set_with_one_bad_target_changes_none() {
        let dir = tempfile::tempdir().unwrap();
        let good = dir.path().join("a.csv");
        let bad = dir.path().join("b.xml");
        std::fs::write(&good, b"old").unwrap();
        std::fs::create_dir(&bad).unwrap();
        let out = Outputs::new();
        out.add(&good, b"new").unwrap();
        let e = out.add(&bad, b"new").unwrap_err();
        assert!(e.to_string().contains("b.xml"), "{e}");
        drop(out);
        assert_eq!(std::fs::read(&good).unwrap(), b"old");
        assert_eq!(names(dir.path()), ["a.csv", "b.xml"]);
    }

    #[test]
    fn a_failed_content_write_removes_the_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("out.csv");
        std::fs::write(&p, b"old").unwrap();
        let out = Outputs::new();
        let e = out
            .add_with(&p, |w| {
                w.write_all(b"partial")?;
                Err(io::Error::new(io::ErrorKind::StorageFull, "disk full"))
            })
            .unwrap_err();
        assert!(e.to_string().contains("disk full"), "{e}");
        assert_eq!(e.kind, io::ErrorKind::StorageFull);
        drop(out);
        assert_eq!(std::fs::read(&p).unwrap(), b"old");
        assert_eq!(names(dir.path()), ["out.csv"]);
    }

    #[test]
    fn a_parent_that_is_a_file_is_refused_with_its_name() {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("plain");
        std::fs::write(&file, b"x").unwrap();
        let e = write(&file.join("out.csv"), b"x").unwrap_err();
        assert!(e.to_string().contains("cannot create its directory"), "{e}");
        assert_eq!(std::fs::read(&file).unwrap(), b"x");
    }
}
