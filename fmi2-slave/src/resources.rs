//! The `fmuResourceLocation` of `fmi2Instantiate`: the resource directory it names.

use std::path::{Path, PathBuf};

/// The directory named by `fmuResourceLocation`: a `file:` URI (`file:///p`,
/// `file://localhost/p`, `file:/p`, percent-encoded; on Windows `file:///C:/p`, the form
/// Windows hosts pass, names `C:/p`) or, as some hosts pass, a plain absolute path.
pub fn resource_dir(location: &str) -> Result<PathBuf, String> {
    let loc = location.trim();
    if loc.is_empty() {
        return Err("fmuResourceLocation is empty".into());
    }
    let path = if let Some(rest) = strip_prefix_ignore_case(loc, "file:") {
        let rest = if let Some(r) = rest.strip_prefix("//") {
            // authority: empty or localhost
            let (host, path) = match r.find('/') {
                Some(i) => (&r[..i], &r[i..]),
                None => (r, ""),
            };
            if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
                return Err(format!(
                    "fmuResourceLocation `{location}` names a remote host `{host}`"
                ));
            }
            path
        } else {
            rest
        };
        if !rest.starts_with('/') {
            return Err(format!(
                "fmuResourceLocation `{location}` is not an absolute file URI"
            ));
        }
        let path = percent_decode(rest).ok_or_else(|| {
            format!("fmuResourceLocation `{location}` has an invalid percent-encoding")
        })?;
        match drive_path(&path) {
            Some(p) if cfg!(windows) => p.to_string(),
            _ => path,
        }
    } else if Path::new(loc).is_absolute() {
        loc.to_string()
    } else {
        return Err(format!(
            "fmuResourceLocation `{location}` is neither a file: URI nor an absolute path"
        ));
    };
    Ok(PathBuf::from(path))
}

/// `C:/p` of the URI path `/C:/p` (or `/C:`): a drive letter after the first slash (RFC 8089,
/// appendix E.2); `None` for any other path.
fn drive_path(p: &str) -> Option<&str> {
    let b = p.as_bytes();
    let drive = b.len() >= 3
        && b[0] == b'/'
        && b[1].is_ascii_alphabetic()
        && b[2] == b':'
        && (b.len() == 3 || b[3] == b'/');
    drive.then(|| &p[1..])
}

fn strip_prefix_ignore_case<'a>(s: &'a str, prefix: &str) -> Option<&'a str> {
    if s.len() >= prefix.len() && s[..prefix.len()].eq_ignore_ascii_case(prefix) {
        Some(&s[prefix.len()..])
    } else {
        None
    }
}

fn percent_decode(s: &str) -> Option<String> {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            let hex = b.get(i + 1..i + 3)?;
            let v = u8::from_str_radix(std::str::from_utf8(hex).ok()?, 16).ok()?;
            out.push(v);
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uri_forms() {
        for (loc, want) in [
            ("file:///tmp/a%20b/resources", "/tmp/a b/resources"),
            ("file:///tmp/x/resources/", "/tmp/x/resources/"),
            ("file://localhost/tmp/x", "/tmp/x"),
            ("file:/tmp/x", "/tmp/x"),
            ("FILE:///tmp/%25x", "/tmp/%x"),
            ("/tmp/plain", "/tmp/plain"),
        ] {
            assert_eq!(resource_dir(loc).unwrap(), PathBuf::from(want), "{loc}");
        }
        for bad in [
            "",
            "http://x/y",
            "file://host/x",
            "file:relative",
            "file:///a%zz",
            "rel/p",
        ] {
            assert!(resource_dir(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn windows_drive_paths() {
        assert_eq!(drive_path("/C:/fmu/resources"), Some("C:/fmu/resources"));
        assert_eq!(drive_path("/z:"), Some("z:"));
        for other in ["/tmp/x", "/C:x", "/CC:/x", "C:/x", "/1:/x", ""] {
            assert_eq!(drive_path(other), None, "{other}");
        }
        // Windows: the drive; elsewhere the URI path as it is (a directory named `C:`).
        let want = if cfg!(windows) { "C:/a b" } else { "/C:/a b" };
        assert_eq!(
            resource_dir("file:///C:/a%20b").unwrap(),
            PathBuf::from(want)
        );
    }
}
