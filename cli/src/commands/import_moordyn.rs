//! `mooring import-moordyn lines.dat -o system.json`: a MoorDyn v2 input file converted into a
//! system file (`mooring_fmu::io::moordyn` has the mapping and what is refused).
use anyhow::Result;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// The MoorDyn v2 input file.
    input: PathBuf,
    /// Output system file (JSON); standard output when absent.
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Name of the system (default: the input file's stem).
    #[arg(long)]
    name: Option<String>,
}

pub fn run(a: Args) -> Result<()> {
    let mut im = mooring_fmu::io::moordyn::import_file(&a.input)?;
    if let Some(n) = a.name {
        im.system.name = n;
        im.system.validate()?;
    }
    for n in &im.notes {
        eprintln!("note: {n}");
    }
    let mut text = serde_json::to_string_pretty(&im.system)?;
    text.push('\n');
    super::output::write_text(a.output.as_deref(), &text)?;
    if let Some(o) = &a.output {
        eprintln!(
            "wrote {} ({} lines, {} line types)",
            o.display(),
            im.system.lines.len(),
            im.system.line_types.len()
        );
    }
    Ok(())
}
