//! `mooring schema`: the JSON Schema of the system file (`docs/system.schema.json` is this
//! command's output; `tests/integration/schema.rs` checks that it is current).
use anyhow::Result;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Output file; standard output when absent.
    #[arg(short, long)]
    output: Option<PathBuf>,
}

pub fn run(a: Args) -> Result<()> {
    super::output::write_text(
        a.output.as_deref(),
        &mooring_fmu::io::schema::system_schema_text(),
    )
}
