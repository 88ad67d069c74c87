//! Where command output goes: a file given with `-o` (written whole or not at all, through
//! [`mooring_fmu::io::output`]), or standard output.
use anyhow::{Context, Result};
use mooring_fmu::io::output::Outputs;
use std::io::Write;
use std::path::Path;

/// Write `text` to `path`, or to standard output when `path` is `None`.
pub fn write_text(path: Option<&Path>, text: &str) -> Result<()> {
    match path {
        Some(p) => Ok(mooring_fmu::io::output::write(p, text.as_bytes())?),
        None => {
            let mut out = std::io::stdout().lock();
            out.write_all(text.as_bytes())
                .context("cannot write to standard output")
        }
    }
}

/// Commit `staged` (files of the same command, e.g. its figures) together with `text` for
/// `path`: every file is renamed into place only when all were written; with `path` `None`
/// the staged files are committed and `text` goes to standard output.
pub fn commit_with_text(staged: Outputs, path: Option<&Path>, text: &str) -> Result<()> {
    if let Some(p) = path {
        staged.add(p, text.as_bytes())?;
    }
    staged.commit()?;
    match path {
        Some(_) => Ok(()),
        None => write_text(None, text),
    }
}
