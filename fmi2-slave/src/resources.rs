//! The `fmuResourceLocation` of `fmi2Instantiate`: the resource directory it names.

use std::path::PathBuf;

/// The directory named by `fmuResourceLocation`: a `file:` URI (`file:///p`,
/// `file://localhost/p`, `file:/p`, percent-encoded) or, as some hosts pass, a plain
/// absolute path.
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
        percent_decode(rest).ok_or_else(|| {
            format!("fmuResourceLocation `{location}` has an invalid percent-encoding")
        })?
    } else if loc.starts_with('/') {
        loc.to_string()
    } else {
        return Err(format!(
            "fmuResourceLocation `{location}` is neither a file: URI nor an absolute path"
        ));
    };
    Ok(PathBuf::from(path))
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
}
