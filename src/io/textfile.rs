//! Reading an input file (system configuration, motion or data CSV, coefficient file, an
//! FMU's resources), bounded: [`read`] takes a regular file or a pipe, at most
//! [`MAX_TEXT_BYTES`], valid UTF-8; [`read_bytes`] any bound and kind. A device such as
//! `/dev/zero`, or a file that would fill the memory, is refused with an error instead of
//! being read without end.

use std::fs::File;
use std::io::{self, Read};
use std::path::Path;

/// The largest text input accepted [bytes] (1 GiB: some 15 million CSV rows).
pub const MAX_TEXT_BYTES: u64 = 1 << 30;

/// Which kinds of file a reader accepts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Accept {
    /// Regular files only: a reader inside someone else's process must not block on a pipe.
    RegularFiles,
    /// Regular files and pipes (a shell's `<(command)`), for the command line.
    FilesAndPipes,
}

/// The whole file as text; errors say what is wrong (not found, a directory or a device, too
/// large, not UTF-8), not which file: the caller names it.
pub fn read(path: &Path) -> io::Result<String> {
    let bytes = read_bytes(path, MAX_TEXT_BYTES, Accept::FilesAndPipes)?;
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

/// The whole file, at most `max` bytes (a larger one is refused, also if it grows while being
/// read), of a kind that `accept` allows (directories and devices never).
pub fn read_bytes(path: &Path, max: u64, accept: Accept) -> io::Result<Vec<u8>> {
    let meta = std::fs::metadata(path)?;
    let kind = meta.file_type();
    let refuse = |what: &str| {
        Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            what.to_string(),
        ))
    };
    if kind.is_dir() {
        return refuse("it is a directory, not a file");
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if kind.is_char_device() || kind.is_block_device() || kind.is_socket() {
            return refuse("it is a device or socket, not a file");
        }
    }
    if accept == Accept::RegularFiles && !kind.is_file() {
        return refuse("it is not a regular file");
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
        assert!(read(&dir).unwrap_err().to_string().contains("directory"));
        #[cfg(unix)]
        assert!(read(Path::new("/dev/zero"))
            .unwrap_err()
            .to_string()
            .contains("device"));
        let big = dir.join("big.csv");
        std::fs::write(&big, vec![b'1'; 101]).unwrap();
        for accept in [Accept::RegularFiles, Accept::FilesAndPipes] {
            assert!(read_bytes(&big, 100, accept)
                .unwrap_err()
                .to_string()
                .contains("larger than the 100 bytes"));
            assert_eq!(read_bytes(&big, 101, accept).unwrap().len(), 101);
        }
        // A pipe is refused where only regular files are accepted (before it is opened, so
        // nothing blocks).
        #[cfg(unix)]
        {
            let fifo = dir.join("fifo");
            let made = std::process::Command::new("mkfifo").arg(&fifo).status();
            if made.is_ok_and(|s| s.success()) {
                assert!(read_bytes(&fifo, 100, Accept::RegularFiles)
                    .unwrap_err()
                    .to_string()
                    .contains("not a regular file"));
            }
        }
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
}
