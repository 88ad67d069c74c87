//! The FMU archive, byte-reproducible: the same inputs give the same bytes.
//!
//! - Entries in the order given (the caller's fixed order), deflated at the default level.
//! - Every entry's modification time is `SOURCE_DATE_EPOCH` (seconds since 1970-01-01 UTC,
//!   <https://reproducible-builds.org/specs/source-date-epoch/>) when set, else
//!   [`DEFAULT_EPOCH`], 1980-01-01T00:00:00Z (the earliest time a zip stores). Zip stores it
//!   in MS-DOS form: no time zone, 2-second resolution, years 1980..=2107; an epoch before
//!   1980 is stored as 1980-01-01, one past 2107 is refused.
//! - Every entry's Unix permissions are 0644; no extra fields (no extended timestamps, no
//!   owner ids).

use anyhow::{bail, Context, Result};
use std::io::Write;

/// The entries' time when `SOURCE_DATE_EPOCH` is not set: 1980-01-01T00:00:00Z.
pub const DEFAULT_EPOCH: i64 = 315_532_800;

/// `SOURCE_DATE_EPOCH`: `None` when unset or empty; an error when it is not an integer.
pub fn source_date_epoch() -> Result<Option<i64>> {
    match std::env::var("SOURCE_DATE_EPOCH") {
        Ok(s) if s.trim().is_empty() => Ok(None),
        Ok(s) => s.trim().parse::<i64>().map(Some).with_context(|| {
            format!("SOURCE_DATE_EPOCH must be an integer (seconds since 1970), got `{s}`")
        }),
        Err(std::env::VarError::NotPresent) => Ok(None),
        Err(e) => bail!("SOURCE_DATE_EPOCH: {e}"),
    }
}

/// UTC civil time `(year, month, day, hour, minute, second)` of `secs` since 1970-01-01
/// (Howard Hinnant's days-from-civil inverse).
pub fn civil(secs: i64) -> (i64, u8, u8, u8, u8, u8) {
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    // All of these are in range by construction (d in 1..=31, m in 1..=12, rem < 86400).
    (
        y,
        m as u8,
        d as u8,
        (rem / 3600) as u8,
        (rem % 3600 / 60) as u8,
        (rem % 60) as u8,
    )
}

/// `2000-02-29T00:00:00Z`.
pub fn rfc3339(secs: i64) -> String {
    let (y, m, d, hh, mm, ss) = civil(secs);
    format!("{y:04}-{m:02}-{d:02}T{hh:02}:{mm:02}:{ss:02}Z")
}

/// The zip time of `epoch` (see the module doc).
pub fn zip_time(epoch: i64) -> Result<zip::DateTime> {
    let (y, m, d, hh, mm, ss) = civil(epoch.max(DEFAULT_EPOCH));
    let year = u16::try_from(y)
        .ok()
        .filter(|y| *y <= 2107)
        .with_context(|| {
            format!("SOURCE_DATE_EPOCH {epoch} is past 2107, the last year a zip stores")
        })?;
    zip::DateTime::from_date_and_time(year, m, d, hh, mm, ss)
        .map_err(|e| anyhow::anyhow!("SOURCE_DATE_EPOCH {epoch}: {e}"))
}

/// The archive of `entries` (archive name, bytes), built in memory: the caller writes it
/// ([`mooring_fmu::io::output`], so an existing FMU is replaced only by a complete one).
pub fn zip_bytes(entries: &[(String, &[u8])], time: zip::DateTime) -> Result<Vec<u8>> {
    let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let opts = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .compression_level(None)
        .last_modified_time(time)
        .unix_permissions(0o644);
    for (name, bytes) in entries {
        zip.start_file(name.as_str(), opts)?;
        zip.write_all(bytes)?;
    }
    Ok(zip.finish()?.into_inner())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dates() {
        assert_eq!(rfc3339(0), "1970-01-01T00:00:00Z");
        assert_eq!(rfc3339(951_782_400), "2000-02-29T00:00:00Z");
        assert_eq!(rfc3339(1_798_761_600), "2027-01-01T00:00:00Z");
        assert_eq!(rfc3339(DEFAULT_EPOCH), "1980-01-01T00:00:00Z");
        assert_eq!(rfc3339(1_700_000_000), "2023-11-14T22:13:20Z");
    }

    #[test]
    fn zip_times() {
        let t = zip_time(1_700_000_000).unwrap();
        assert_eq!(
            (
                t.year(),
                t.month(),
                t.day(),
                t.hour(),
                t.minute(),
                t.second()
            ),
            (2023, 11, 14, 22, 13, 20)
        );
        let t = zip_time(0).unwrap(); // before 1980: the earliest zip time
        assert_eq!((t.year(), t.month(), t.day()), (1980, 1, 1));
        assert!(zip_time(4_354_819_200).is_err()); // 2108-01-01
        assert!(zip_time(4_354_819_199).is_ok()); // 2107-12-31T23:59:59
    }
}
