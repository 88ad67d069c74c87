//! `fmu-build`: packages `Mooring.fmu` (filled in by the FMU issue).
fn main() {
    eprintln!("fmu-build: not built yet");
    std::process::exit(2);
}
