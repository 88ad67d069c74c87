//! Reading an input file (system configuration, motion or data CSV, coefficient file, an
//! FMU's resources), bounded: [`read`] takes a regular file of at most [`MAX_TEXT_BYTES`],
//! valid UTF-8; [`read_bytes`] a regular file of any bound. Anything else is refused with the
//! reason before it is opened: a directory, a device such as `/dev/zero` (read without end), a
//! named pipe or socket (opening one for reading blocks until a writer comes, a shell's
//! `<(command)` included), or a file that would fill the memory. A symbolic link is followed
//! and judged by what it points to.

use std::fs::File;
use std::io::{self, Read};
use std::path::Path;

/// The largest text input accepted [bytes] (1 GiB: some 15 million CSV rows).
pub const MAX_TEXT_BYTES: u64 = 1 << 30;

/// The whole file as text; errors say what is wrong (not found, not a regular file, too
/// large, not UTF-8), not which file: the caller names it.
pub fn read(path: &Path) -> io::Result<String> {
    let bytes = read_bytes(path, MAX_TEXT_BYTES)?;
    String::from_utf8(bytes).map_err(|e| {
        io::Error::new(
            io::ErrorKind::InvalidData,
            format!(
                "it is not UTF-8 text (invalid byte at offset {})",
                e.utf8_error().valid_up_to()
            ),
        )
    })
}

/// What kind of file other than a regular one `kind` is, for a refusal (`a named pipe`).
fn not_regular(kind: std::fs::FileType) -> &'static str {
    if kind.is_dir() {
        return "a directory";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if kind.is_fifo() {
            return "a named pipe";
        }
        if kind.is_socket() {
            return "a socket";
        }
        if kind.is_char_device() {
            return "a character device";
        }
        if kind.is_block_device() {
            return "a block device";
        }
    }
    "not a file"
}

/// The whole regular file, at most `max` bytes (a larger one is refused, also if it grows
/// while being read).
pub fn read_bytes(path: &Path, max: u64) -> io::Result<Vec<u8>> {
    // The kind is checked before opening: opening a named pipe for reading blocks.
    let meta = std::fs::metadata(path)?;
    let kind = meta.file_type();
    if !kind.is_file() {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            format!("it is {}, not a regular file", not_regular(kind)),
        ));
    }
    let too_big = || {
        io::Error::new(
            io::ErrorKind::InvalidData,
            format!("it is larger than the {max} bytes accepted"),
        )
    };
    if meta.len() > max {
        return Err(too_big());
    }
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    File::open(path)?.take(max + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > max {
        return Err(too_big());
    }
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refuses_devices_directories_large_and_binary_files() {
        let dir = std::env::temp_dir().join(format!("mooring-textfile-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let ok = dir.join("ok.csv");
        std::fs::write(&ok, "t,x\n0,1\n").unwrap();
        assert_eq!(read(&ok).unwrap(), "t,x\n0,1\n");
        assert!(read(&dir)
            .unwrap_err()
            .to_string()
            .contains("it is a directory, not a regular file"));
        #[cfg(unix)]
        assert!(read(Path::new("/dev/zero"))
            .unwrap_err()
            .to_string()
            .contains("it is a character device, not a regular file"));
        let big = dir.join("big.csv");
        std::fs::write(&big, vec![b'1'; 101]).unwrap();
        assert!(read_bytes(&big, 100)
            .unwrap_err()
            .to_string()
            .contains("larger than the 100 bytes"));
        assert_eq!(read_bytes(&big, 101).unwrap().len(), 101);
        let bin = dir.join("bin.csv");
        std::fs::write(&bin, b"t,x\n\xff\xfe").unwrap();
        assert!(read(&bin)
            .unwrap_err()
            .to_string()
            .contains("not UTF-8 text (invalid byte at offset 4)"));
        assert_eq!(
            read(&dir.join("missing.csv")).unwrap_err().kind(),
            io::ErrorKind::NotFound
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// Refused before it is opened, so nothing blocks (a regression hangs: the CLI's test of
    /// the same, `cli_errors::a_named_pipe_is_refused_at_once`, runs under a time limit).
    #[cfg(unix)]
    #[test]
    fn a_named_pipe_is_refused_by_every_reader() {
        let dir = tempfile::tempdir().unwrap();
        let fifo = dir.path().join("fifo.json");
        let c = std::ffi::CString::new(fifo.as_os_str().as_encoded_bytes()).unwrap();
        // SAFETY: `c` is a valid NUL-terminated path that outlives the call.
        assert_eq!(
            unsafe { libc::mkfifo(c.as_ptr(), 0o600) },
            0,
            "mkfifo failed"
        );
        for e in [
            read(&fifo).unwrap_err(),
            read_bytes(&fifo, 100).unwrap_err(),
        ] {
            assert_eq!(e.kind(), io::ErrorKind::InvalidInput);
            assert_eq!(e.to_string(), "it is a named pipe, not a regular file");
        }
    }
}
