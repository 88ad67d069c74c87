//! The FMU's resources (`resources/system.json`, `resources/coefficients.json`), the GUID
//! derived from them, and the factory that builds the models an instance runs.

use super::variables::ModelKind;
use crate::io::textfile::{read_bytes, Accept};
use crate::model::ForceModel;
use std::path::{Path, PathBuf};

/// Builds the models of one FMU. An instance holds one factory (shared by nothing else), and
/// drives the models it builds only through [`ForceModel`].
pub trait ModelFactory: Send {
    /// Names of the equivalent model's coefficients (`a1`, ...), in file order.
    fn coefficient_names(&self) -> &[String];
    /// The coefficients' values in the coefficient file (the parameters' start values).
    fn coefficient_starts(&self) -> &[f64];
    /// A fingerprint of the configuration (system and coefficient file): FMU states carry it
    /// and a state with another fingerprint is refused.
    fn fingerprint(&self) -> u64;
    /// A new model of `kind`; `coefficients` (one per name) are used by the equivalent model.
    fn build(&self, kind: ModelKind, coefficients: &[f64]) -> Result<Box<dyn ForceModel>, String>;
}

/// 64-bit FNV-1a hash of `data`, continuing from `state`.
pub fn fnv1a(mut state: u64, data: &[u8]) -> u64 {
    for &b in data {
        state ^= u64::from(b);
        state = state.wrapping_mul(0x0000_0100_0000_01b3);
    }
    state
}

/// The FNV-1a 64-bit offset basis.
pub const FNV_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;

/// Fingerprint of the resource files' bytes (what [`ModelFactory::fingerprint`] returns for
/// the FMU's own factory, and the source of its GUID).
pub fn fingerprint(system_json: &[u8], coefficients_json: &[u8]) -> u64 {
    let mut h = fnv1a(FNV_OFFSET, b"mooring-fmu fmi2 resources\0");
    h = fnv1a(h, &(system_json.len() as u64).to_le_bytes());
    h = fnv1a(h, system_json);
    h = fnv1a(h, &(coefficients_json.len() as u64).to_le_bytes());
    fnv1a(h, coefficients_json)
}

/// The FMU's GUID, a name-based UUID (RFC 9562 version 8 layout) from the resource files'
/// bytes and this library's version. `fmu-build` writes it into `modelDescription.xml`;
/// `fmi2Instantiate` recomputes it from the resources it reads and refuses a host GUID that
/// differs (another FMU's description, or resources changed after packaging).
pub fn guid(system_json: &[u8], coefficients_json: &[u8]) -> String {
    let base = fingerprint(system_json, coefficients_json);
    let version = concat!("mooring_fmu ", env!("CARGO_PKG_VERSION"));
    let hi = fnv1a(fnv1a(base, version.as_bytes()), b"hi");
    let lo = fnv1a(
        fnv1a(base ^ 0x9e37_79b9_7f4a_7c15, version.as_bytes()),
        b"lo",
    );
    let mut b = [0u8; 16];
    b[..8].copy_from_slice(&hi.to_be_bytes());
    b[8..].copy_from_slice(&lo.to_be_bytes());
    b[6] = (b[6] & 0x0f) | 0x80; // version 8 (custom)
    b[8] = (b[8] & 0x3f) | 0x80; // RFC variant
    let h: String = b.iter().map(|x| format!("{x:02x}")).collect();
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &h[0..8],
        &h[8..12],
        &h[12..16],
        &h[16..20],
        &h[20..32]
    )
}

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

/// The two resource files' bytes.
pub struct ResourceFiles {
    pub system: Vec<u8>,
    pub coefficients: Vec<u8>,
    pub dir: PathBuf,
}

/// Largest accepted resource file (a hostile or broken FMU cannot make us read gigabytes).
pub const MAX_RESOURCE_BYTES: u64 = 16 << 20;

/// Read `system.json` and `coefficients.json` from the resource directory.
pub fn read_resources(dir: &Path) -> Result<ResourceFiles, String> {
    // Only a regular file, bounded: a device (/dev/zero), FIFO or /proc file reports length 0
    // and would be read without end (or block) in the host's process.
    let read = |name: &str| -> Result<Vec<u8>, String> {
        let p = dir.join(name);
        read_bytes(&p, MAX_RESOURCE_BYTES, Accept::RegularFiles)
            .map_err(|e| format!("cannot read resource {}: {e}", p.display()))
    };
    Ok(ResourceFiles {
        system: read("system.json")?,
        coefficients: read("coefficients.json")?,
        dir: dir.to_path_buf(),
    })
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

    #[test]
    fn guid_depends_on_content_and_is_uuid_shaped() {
        let g = guid(b"{}", b"{\"a\":1}");
        assert_eq!(g, guid(b"{}", b"{\"a\":1}"));
        assert_ne!(g, guid(b"{}", b"{\"a\":2}"));
        assert_ne!(g, guid(b"{\"a\":1}", b"{}"), "the file boundary matters");
        assert_eq!(g.len(), 38);
        assert_eq!(&g[15..16], "8");
    }
}
