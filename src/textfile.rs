//! Reading a text input file (system configuration, motion or data CSV, coefficient file):
//! a regular file or a pipe, at most [`MAX_TEXT_BYTES`], valid UTF-8. A device such as
//! `/dev/zero`, or a file that would fill the memory, is refused with an error instead of
//! being read without end.

use std::fs::File;
use std::io::{self, Read};
use std::path::Path;

/// The largest text input accepted [bytes] (1 GiB: some 15 million CSV rows).
pub const MAX_TEXT_BYTES: u64 = 1 << 30;

/// The whole file as text; errors say what is wrong (not found, a directory or a device, too
/// large, not UTF-8), not which file: the caller names it.
pub fn read(path: &Path) -> io::Result<String> {
    read_at_most(path, MAX_TEXT_BYTES)
}

fn read_at_most(path: &Path, max: u64) -> io::Result<String> {
    let meta = std::fs::metadata(path)?;
    let kind = meta.file_type();
    if kind.is_dir() {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            "it is a directory, not a file",
        ));
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if kind.is_char_device() || kind.is_block_device() || kind.is_socket() {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                "it is a device or socket, not a file",
            ));
        }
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
        assert!(read_at_most(&big, 100)
            .unwrap_err()
            .to_string()
            .contains("larger than the 100 bytes"));
        assert_eq!(read_at_most(&big, 101).unwrap().len(), 101);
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
