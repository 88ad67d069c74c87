//! `fmu-build`: packages `Mooring.fmu`.
//!
//! ```sh
//! cargo run --release -p fmu-build -- --system examples/slack.json [--coefficients c.json] \
//!     -o target/fmu/Mooring.fmu
//! ```
//!
//! 1. Reads and validates the system (bounded, [`mooring_fmu::io::textfile`]) and the options
//!    (the identification's too, [`coefficients::experiment`]).
//! 2. Reads and checks the libraries: those given by `--library PLATFORM=PATH` (repeatable:
//!    `linux64`, `win64`; see [`library`]), else those of the installation
//!    (`DIR/lib/mooring-fmu/binaries/<platform>/`, beside `DIR/bin/fmu-build`), else, in the
//!    source tree, the host's cdylib (crate `mooring-fmu-binary`) built with cargo and
//!    packaged as `linux64`. Each a regular file of at most 64 MiB, the shared library of its
//!    platform exporting the 34 FMI 2.0 functions ([`binary`]).
//! 3. The coefficients: a given file, version 1 (polynomial), 2 (memory model) or 3 (a
//!    spread), read once (bounded; the bytes packaged are the bytes checked), refused when
//!    identified for another system, and checked: its recorded fits re-evaluated on the
//!    identification record the file describes and compared with what it records
//!    ([`coefficients::check_given`]); or, without `--coefficients`, identified (slow drift
//!    `--drift-period` / `--drift-amplitude` plus the multisine of `--multisine-peak`;
//!    `--segments` overrides the system's, as for `mooring identify`): `--model polynomial`
//!    (the default; order `--order`, pruned with `--prune`, a version-1 file) or `--model
//!    memory` (the memory model with its default options, a version-2 file), a spread line by
//!    line; the fit report of `mooring identify` printed on standard error. An excitation
//!    that strains a line beyond the identification's limit (5 %) is refused before fitting.
//! 4. The quality gate of `mooring identify` ([`coefficients::gate`],
//!    [`mooring_fmu::identification::quality`]): an unusable fit, one above `--max-nrmse`,
//!    and a poor one (NRMSE above 25 % or R^2 below 0.9) are refused, no FMU written;
//!    `--accept-poor-fit` packages a poor one with a warning.
//! 5. Writes the FMU (a zip, byte-reproducible: see [`archive`]): `modelDescription.xml` from
//!    `modelDescription/modelDescription.xml.in`, `binaries/<platform>/Mooring.<so|dll>`
//!    (sorted by platform), `resources/system.json`, `resources/coefficients.json`.
//!    `generationDateAndTime` is `SOURCE_DATE_EPOCH` when set, else omitted.
//! 6. Builds `Mooring_OspModelDescription.xml`, for beside the FMU ([`osp`]), and writes the
//!    two files together ([`mooring_fmu::io::output`]): each to a temporary file, then both
//!    renamed into place, so a failure leaves existing ones untouched and no partial file.
//!
//! The GUID is derived from the two resource files' bytes and the library version
//! ([`mooring_fmu::fmu::resources::guid`]); `fmi2Instantiate` recomputes it from the
//! resources it reads and refuses a mismatch.

use anyhow::{bail, Context, Result};
use clap::Parser;
use mooring_fmu::fmu::models::surge_only_refusal;
use mooring_fmu::fmu::resources::guid;
use mooring_fmu::fmu::variables::{ModelKind, VR_COEFFICIENT0, VR_TENSION0};
use mooring_fmu::fmu::MODEL_IDENTIFIER;
use mooring_fmu::identification::basis::coefficient_unit;
use mooring_fmu::identification::memory::file::ModelFile;
use mooring_fmu::identification::pipeline::{
    DEFAULT_DRIFT_AMPLITUDE, DEFAULT_DRIFT_PERIOD, DEFAULT_MULTISINE_PEAK, DEFAULT_ORDER,
};
use mooring_fmu::identification::quality;
use mooring_fmu::identification::spread::file::AnyModelFile;
use mooring_fmu::io::config::SystemConfig;
use mooring_fmu::io::output::Outputs;
use std::path::PathBuf;

mod archive;
mod binary;
mod coefficients;
mod library;
use coefficients::{unit_exponents, Entry};
mod osp;
use library::LibrarySpec;

/// The model description's template, compiled in: the packager needs no source tree.
/// Placeholders (each written as the name between two at-signs): GUID, DESCRIPTION, VERSION,
/// GENERATION_TOOL, GENERATION_DATE, MODEL_DESCRIPTION, MODEL_START, MODEL_MIN, MODEL_MAX (the `model`
/// parameter, from [`ModelKind::ALL`]), COEFFICIENT_UNITS (Unit elements), START_TIME,
/// STOP_TIME, STEP_SIZE, TENSION_VARIABLES (one `T_<line>` output per line, value references
/// 1000 + i, indices 20 + i), COEFFICIENT_VARIABLES (ScalarVariable elements, value references
/// 100 + i, indices 20 + lines + i), ALL_INPUTS (the dependencies of an output on the nine
/// motion inputs), TENSION_OUTPUTS and TENSION_INITIAL (the tensions' ModelStructure
/// entries). The fixed variables' value references are documented in src/fmu/variables.rs.
const TEMPLATE: &str = include_str!("../../modelDescription/modelDescription.xml.in");

#[derive(Parser)]
#[command(
    name = "fmu-build",
    version,
    about = "Package the Mooring FMI 2.0 Co-Simulation FMU"
)]
pub struct Args {
    /// System configuration (JSON).
    #[arg(long)]
    pub system: PathBuf,
    /// Coefficient file (JSON, from `mooring identify`); identified here when absent.
    #[arg(long)]
    coefficients: Option<PathBuf>,
    /// Output FMU.
    #[arg(short, long, default_value = "target/fmu/Mooring.fmu")]
    output: PathBuf,
    /// Slow-drift period of the identification signal [s] (without --coefficients).
    #[arg(long, default_value_t = DEFAULT_DRIFT_PERIOD)]
    pub drift_period: f64,
    /// Slow-drift amplitude of the identification signal [m] (without --coefficients).
    #[arg(long, default_value_t = DEFAULT_DRIFT_AMPLITUDE)]
    pub drift_amplitude: f64,
    /// The model identified without --coefficients: `polynomial` (order --order, a
    /// version-1 file) or `memory` (the memory model, a version-2 file).
    #[arg(long, value_enum, default_value_t = Identified::Polynomial)]
    pub model: Identified,
    /// Polynomial order of the identification (without --coefficients, `--model polynomial`):
    /// 3 or 5.
    #[arg(long, default_value_t = DEFAULT_ORDER)]
    pub order: u8,
    /// Peak of the identification's Schroeder multisine [m] (without --coefficients).
    #[arg(long, default_value_t = DEFAULT_MULTISINE_PEAK)]
    pub multisine_peak: f64,
    /// Prune terms by backward elimination while the NRMSE stays within (1 + TOL) times the
    /// full model's (without --coefficients), as `mooring identify --prune`.
    #[arg(long, value_name = "TOL")]
    pub prune: Option<f64>,
    /// Segments per line (overrides the system file; the packaged system.json records it).
    #[arg(long)]
    segments: Option<usize>,
    /// Refuse (no FMU written) a coefficient file whose recorded fit NRMSE [%] exceeds this
    /// (or is not finite); applies to an identified one too.
    #[arg(long, value_name = "PERCENT")]
    pub max_nrmse: Option<f64>,
    /// Package a poor fit (NRMSE above 25 % or R^2 below 0.9, the thresholds of `mooring
    /// identify`'s warning), with a warning; without it a poor fit is refused.
    #[arg(long)]
    pub accept_poor_fit: bool,
    /// DefaultExperiment stopTime [s].
    #[arg(long, default_value_t = 1000.0)]
    stop_time: f64,
    /// DefaultExperiment stepSize [s].
    #[arg(long, default_value_t = 0.1)]
    step_size: f64,
    /// Package this library for PLATFORM (linux64, win64, darwin64, ...; repeatable, once per
    /// platform), e.g. `--library linux64=libmooring_fmu_binary.so --library
    /// win64=mooring_fmu_binary.dll`. Without any: the installation's libraries
    /// (DIR/lib/mooring-fmu/binaries/, beside DIR/bin/fmu-build), or in the source tree
    /// `cargo build --release`, as linux64.
    #[arg(long, value_name = "PLATFORM=PATH")]
    library: Vec<LibrarySpec>,
    /// Package no equivalent model (no resources/coefficients.json; `model = equivalent` is
    /// refused, the default model is lumped_mass): skips the identification.
    #[arg(long)]
    no_equivalent: bool,
}

/// What `fmu-build` identifies without `--coefficients`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Identified {
    /// The odd polynomial in x, v, a (version-1 file).
    Polynomial,
    /// The memory model (version-2 file).
    Memory,
}

fn main() -> std::process::ExitCode {
    match run(Args::parse()) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("fmu-build: error: {e:#}");
            std::process::ExitCode::FAILURE
        }
    }
}

fn run(a: Args) -> Result<()> {
    // 1. Inputs, validated before anything is built.
    let mut system_bytes = mooring_fmu::io::textfile::read(&a.system)
        .with_context(|| format!("cannot read the system file {}", a.system.display()))?
        .into_bytes();
    let mut system = SystemConfig::from_json_str(
        std::str::from_utf8(&system_bytes).context("the system file is not UTF-8")?,
        Some(&a.system),
    )?;
    if let Some(n) = a.segments {
        // As `mooring identify --segments`; the FMU's system.json is the modified system.
        system = system.with_segments(n);
        system.validate().map_err(|mut e| {
            e.file = Some(a.system.clone());
            anyhow::anyhow!("with --segments {n}: {e}")
        })?;
        system_bytes = serde_json::to_vec_pretty(&system)?;
        system_bytes.push(b'\n');
    }
    let times_ok = a.stop_time.is_finite()
        && a.stop_time > 0.0
        && a.step_size.is_finite()
        && a.step_size > 0.0
        && a.step_size <= a.stop_time;
    if !times_ok {
        bail!(
            "--stop-time and --step-size must be positive with step <= stop, got {} and {}",
            a.stop_time,
            a.step_size
        );
    }
    if a.no_equivalent && a.coefficients.is_some() {
        bail!("--no-equivalent and --coefficients exclude each other");
    }
    quality::check_max_nrmse(a.max_nrmse).map_err(anyhow::Error::msg)?;
    let experiment = match (&a.coefficients, a.no_equivalent) {
        (None, false) => Some(coefficients::experiment(&system, &a)?),
        _ => None,
    };

    // 2. The libraries, read and checked before the identification.
    let specs = if a.library.is_empty() {
        library::default_libraries()?
    } else {
        library::sorted(&a.library)?
    };
    let libraries = specs
        .iter()
        .map(|s| Ok((s.platform, library::read_checked(s)?)))
        .collect::<Result<Vec<_>>>()?;

    // 3. The coefficients, given (and checked) or identified (and reported).
    let (coefficients, coefficient_bytes, origin) = match &a.coefficients {
        Some(p) => {
            // Read once: the bytes packaged are the bytes checked.
            let text = mooring_fmu::io::textfile::read(p)
                .with_context(|| format!("cannot read the coefficient file {}", p.display()))?;
            let c = AnyModelFile::from_json_str(&text, Some(p))?;
            match c.system() {
                Some(identified) if *identified != system => bail!(
                    "{} was identified for the system `{}`, which differs from {} (`{}`)",
                    p.display(),
                    identified.name,
                    a.system.display(),
                    system.name
                ),
                Some(_) => {}
                None => eprintln!(
                    "fmu-build: note: {} records no system (fitted to a record of unknown \
                     origin); packaging it with {}",
                    p.display(),
                    a.system.display()
                ),
            }
            coefficients::check_given(&c, p)?;
            (c, text.into_bytes(), p.display().to_string())
        }
        None if a.no_equivalent => {
            eprintln!(
                "fmu-build: note: --no-equivalent: no equivalent model packaged; the FMU runs \
                 lumped_mass (the default) and quasi_static"
            );
            return package(&a, &system, &system_bytes, None, &[], &[], &libraries);
        }
        None => {
            let e = experiment.expect("the experiment of an identification");
            let c = coefficients::identify(&system, &a, &e)?;
            let bytes = coefficients::to_json_string(&c).into_bytes();
            (c, bytes, "the identified coefficients".to_string())
        }
    };

    // 4. The quality gate.
    coefficients::gate(&coefficients, &a, &origin)?;
    let parameters = coefficients::coefficient_entries(&coefficients);
    check_names(
        &parameters
            .iter()
            .map(|e| e.name.clone())
            .collect::<Vec<_>>(),
    )?;
    package(
        &a,
        &system,
        &system_bytes,
        Some(&coefficients),
        &parameters,
        &coefficient_bytes,
        &libraries,
    )
}

/// Steps 5 and 6 of the module docs: the description and the archive, with the checked
/// `libraries` (platform, bytes; sorted by platform); without a coefficient file (`c` None,
/// `coefficient_bytes` empty) no `resources/coefficients.json`.
fn package(
    a: &Args,
    system: &SystemConfig,
    system_bytes: &[u8],
    c: Option<&AnyModelFile>,
    parameters: &[Entry],
    coefficient_bytes: &[u8],
    libraries: &[(&str, Vec<u8>)],
) -> Result<()> {
    // The FMU reads exactly these bytes back: check they parse there too.
    mooring_fmu::fmu::models::MooringFactory::from_json(system_bytes, coefficient_bytes)
        .map_err(anyhow::Error::msg)?;

    // The description and the archive.
    let epoch = archive::source_date_epoch()?;
    let zip_time = archive::zip_time(epoch.unwrap_or(archive::DEFAULT_EPOCH))?;
    let xml = render(
        TEMPLATE,
        &guid(system_bytes, coefficient_bytes),
        system,
        c,
        parameters,
        a,
        epoch.map(archive::rfc3339).as_deref(),
    )?;
    let mut entries: Vec<(String, &[u8])> = vec![("modelDescription.xml".into(), xml.as_bytes())];
    entries.extend(
        libraries
            .iter()
            .map(|(p, b)| (library::archive_name(p), b.as_slice())),
    );
    entries.push(("resources/system.json".into(), system_bytes));
    if c.is_some() {
        entries.push(("resources/coefficients.json".into(), coefficient_bytes));
    }
    let fmu = archive::zip_bytes(&entries, zip_time)?;
    let osp_path = osp::path_beside(&a.output);
    let osp_xml = osp::describe(&xml)?;
    // Both files written to temporaries and checked, then renamed together: a failure (a
    // full disk, a directory in the OSP file's place) leaves an existing pair as it was.
    let staged = Outputs::new();
    staged.add(&a.output, &fmu)?;
    staged.add(&osp_path, osp_xml.as_bytes())?;
    staged.commit()?;
    let platforms: Vec<&str> = libraries.iter().map(|(p, _)| *p).collect();
    eprintln!(
        "fmu-build: wrote {} ({} coefficients, system `{}`, modelIdentifier {MODEL_IDENTIFIER}, \
         binaries {}) and {}",
        a.output.display(),
        parameters.len(),
        system.name,
        platforms.join(", "),
        osp_path.display()
    );
    Ok(())
}

const RESERVED: [&str; 19] = [
    "x",
    "v",
    "a",
    "Fx",
    "a_used",
    "range_ratio",
    "model",
    "use_acceleration_input",
    "y",
    "psi",
    "vy",
    "r",
    "ay",
    "r_dot",
    "Fy",
    "Fz",
    "Mz",
    "ay_used",
    "r_dot_used",
];

/// Index (1-based, in ModelVariables) of the first `T_<line>` variable: after the 19 fixed
/// variables of the template.
const FIRST_TENSION_INDEX: usize = 20;
/// The model-description indices of the nine motion inputs (x, v, a, y, psi, vy, r, ay,
/// r_dot).
const INPUT_INDICES: [usize; 9] = [1, 2, 3, 9, 10, 11, 12, 13, 14];

fn check_names(names: &[String]) -> Result<()> {
    for (i, n) in names.iter().enumerate() {
        if names[..i].contains(n) {
            bail!("coefficient name `{n}` appears twice");
        }
        let ok = !n.is_empty()
            && n.chars().next().is_some_and(|c| c.is_ascii_alphabetic())
            && n.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
        if !ok {
            bail!("coefficient name `{n}` is not a valid FMU variable name (letters, digits, _)");
        }
        if RESERVED.contains(&n.as_str()) || n.starts_with("T_") {
            bail!("coefficient name `{n}` clashes with a variable of the FMU");
        }
    }
    Ok(())
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
        .replace('\'', "&apos;")
}

fn render(
    template: &str,
    guid: &str,
    system: &SystemConfig,
    c: Option<&AnyModelFile>,
    entries: &[Entry],
    a: &Args,
    date: Option<&str>,
) -> Result<String> {
    let mut units = String::new();
    let mut declared = vec![
        "m".to_string(),
        "m/s".into(),
        "m/s2".into(),
        "N".into(),
        "rad".into(),
        "rad/s".into(),
        "rad/s2".into(),
        "N.m".into(),
    ];
    let lines = system.lines.len();
    let tension_note = match c {
        Some(AnyModelFile::Spread(_)) => "in the equivalent mode the composed model's estimate",
        _ => "in the equivalent mode the quasi-static value at the pose",
    };
    let all_inputs = format!(
        "dependencies=\"{}\" dependenciesKind=\"{}\"",
        INPUT_INDICES.map(|i| i.to_string()).join(" "),
        ["dependent"; 9].join(" ")
    );
    let (mut tensions, mut t_outputs, mut t_initial) =
        (String::new(), String::new(), String::new());
    for (i, l) in system.lines.iter().enumerate() {
        let index = FIRST_TENSION_INDEX + i;
        tensions.push_str(&format!(
            "    <!-- index {index} -->\n    <ScalarVariable name=\"T_{}\" valueReference=\"{}\" \
             causality=\"output\" variability=\"continuous\" initial=\"calculated\"\n      \
             description=\"Fairlead tension of line {} ({tension_note})\">\n      \
             <Real unit=\"N\"/>\n    </ScalarVariable>\n",
            xml_escape(&l.name),
            VR_TENSION0 as usize + i,
            xml_escape(&l.name),
        ));
        t_outputs.push_str(&format!(
            "      <Unknown index=\"{index}\" {all_inputs}/>\n"
        ));
        t_initial.push_str(&format!("      <Unknown index=\"{index}\"/>\n"));
    }
    let mut vars = String::new();
    for (i, e) in entries.iter().enumerate() {
        let (name, term, value) = (&e.name, e.units_of, e.value);
        let unit = coefficient_unit(term);
        if !declared.contains(&unit) {
            let (kg, m, s) = unit_exponents(term);
            let mut base = format!("kg=\"{kg}\"");
            if m != 0 {
                base.push_str(&format!(" m=\"{m}\""));
            }
            if s != 0 {
                base.push_str(&format!(" s=\"{s}\""));
            }
            units.push_str(&format!(
                "    <Unit name=\"{}\"><BaseUnit {base}/></Unit>\n",
                xml_escape(&unit)
            ));
            declared.push(unit.clone());
        }
        vars.push_str(&format!(
            "    <!-- index {} -->\n    <ScalarVariable name=\"{}\" valueReference=\"{}\" \
             causality=\"parameter\" variability=\"tunable\" initial=\"exact\"\n      \
             description=\"Equivalent-model coefficient of {} in R [{}] (identified; used when model = equivalent)\">\n      \
             <Real unit=\"{}\" start=\"{:?}\"/>\n    </ScalarVariable>\n",
            FIRST_TENSION_INDEX + lines + i,
            xml_escape(name),
            VR_COEFFICIENT0 as usize + i,
            xml_escape(&e.monomial),
            xml_escape(&unit),
            xml_escape(&unit),
            value
        ));
    }
    let equivalent = match c {
        Some(AnyModelFile::Surge(ModelFile::Equivalent(c))) => format!(
            "the identified equivalent-force model (order {}) (surge only)",
            c.order
        ),
        Some(AnyModelFile::Surge(ModelFile::Memory(m))) => format!(
            "the identified equivalent-force memory model (surge only; exact quasi-static \
             part, {} filtered velocities with time constants {:?} s)",
            m.filters.time_constants.len(),
            m.filters.time_constants
        ),
        Some(AnyModelFile::Spread(f)) => format!(
            "the identified equivalent model of the spread (three degrees of freedom; {} line \
             model(s), each an exact quasi-static part and identified in-line and transverse \
             remainders with filter states)",
            f.models.len()
        ),
        None => "no equivalent model (model = equivalent is refused)".to_string(),
    };
    let description = format!(
        "Mooring loads of the {} system ({} lines, depth {} m) on a vessel in surge, sway and \
         yaw: {equivalent}, the lumped-mass cable dynamics or the quasi-static catenary. Inputs x, v, a (surge), y, psi, vy, r, ay, \
         r_dot; outputs Fx, Fy, Fz, Mz and each line's fairlead tension T_<line>.",
        system.name,
        system.lines.len(),
        system.environment.water_depth,
    );
    // The FMU's default model (its factory's `default_kind`): equivalent when there is one.
    let start_kind = match (c, surge_only_refusal(system)) {
        (Some(AnyModelFile::Spread(_)), _) | (Some(_), None) => ModelKind::Equivalent,
        _ => ModelKind::LumpedMass,
    };
    // Without a date (no SOURCE_DATE_EPOCH) the optional attribute is left out.
    let template = match date {
        Some(_) => template.to_string(),
        None => drop_attribute(template, "generationDateAndTime"),
    };
    let out = template
        .replace("@GUID@", guid)
        .replace("@DESCRIPTION@", &xml_escape(&description))
        .replace("@VERSION@", env!("CARGO_PKG_VERSION"))
        .replace(
            "@GENERATION_TOOL@",
            concat!("mooring-fmu fmu-build ", env!("CARGO_PKG_VERSION")),
        )
        .replace("@GENERATION_DATE@", date.unwrap_or_default())
        .replace("@MODEL_DESCRIPTION@", &xml_escape(&model_description()))
        .replace("@MODEL_START@", &start_kind.to_int().to_string())
        .replace("@MODEL_MIN@", &ModelKind::ALL[0].to_int().to_string())
        .replace(
            "@MODEL_MAX@",
            &ModelKind::ALL[ModelKind::ALL.len() - 1]
                .to_int()
                .to_string(),
        )
        .replace("@COEFFICIENT_UNITS@", units.trim_end_matches('\n'))
        .replace("@TENSION_VARIABLES@", tensions.trim_end_matches('\n'))
        .replace("@COEFFICIENT_VARIABLES@", vars.trim_end_matches('\n'))
        .replace("@TENSION_OUTPUTS@", t_outputs.trim_end_matches('\n'))
        .replace("@TENSION_INITIAL@", t_initial.trim_end_matches('\n'))
        .replace("@ALL_INPUTS@", &all_inputs)
        .replace("@START_TIME@", "0.0")
        .replace("@STOP_TIME@", &format!("{:?}", a.stop_time))
        .replace("@STEP_SIZE@", &format!("{:?}", a.step_size));
    if let Some(p) = unfilled_placeholder(&out) {
        bail!("unfilled placeholder {p} in the template");
    }
    Ok(out)
}

/// The `model` parameter's description: its values, from [`ModelKind::ALL`].
fn model_description() -> String {
    let items: Vec<String> = ModelKind::ALL
        .iter()
        .map(|k| format!("{} = {} ({})", k.to_int(), k.name(), k.description()))
        .collect();
    format!("Which model runs: {}", items.join("; "))
}

/// The first `@NAME@` (upper case, digits, `_`) left in `s`.
fn unfilled_placeholder(s: &str) -> Option<&str> {
    let b = s.as_bytes();
    let mut i = 0;
    while let Some(off) = s[i..].find('@') {
        let start = i + off;
        let mut j = start + 1;
        while j < b.len() && (b[j].is_ascii_uppercase() || b[j].is_ascii_digit() || b[j] == b'_') {
            j += 1;
        }
        if j > start + 1 && j < b.len() && b[j] == b'@' {
            return Some(&s[start..=j]);
        }
        i = start + 1;
    }
    None
}

/// `s` without the attribute `name="..."` and the white space before it.
fn drop_attribute(s: &str, name: &str) -> String {
    let key = format!("{name}=\"");
    let Some(at) = s.find(&key) else {
        return s.to_string();
    };
    let Some(len) = s[at + key.len()..].find('"') else {
        return s.to_string();
    };
    let start = s[..at].trim_end().len();
    format!("{}{}", &s[..start], &s[at + key.len() + len + 1..])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn attribute_dropped() {
        let t = "<fmi\n  a=\"1\"\n  generationDateAndTime=\"@GENERATION_DATE@\"\n  b=\"2\">";
        assert_eq!(
            drop_attribute(t, "generationDateAndTime"),
            "<fmi\n  a=\"1\"\n  b=\"2\">"
        );
        assert_eq!(drop_attribute(t, "other"), t);
    }

    #[test]
    fn names_checked() {
        assert!(check_names(&["a1".into(), "a13".into()]).is_ok());
        assert!(check_names(&["x".into()]).is_err());
        assert!(check_names(&["a 1".into()]).is_err());
        assert!(check_names(&["<a>".into()]).is_err());
    }
}
