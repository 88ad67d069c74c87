//! `fmu-build`: packages `Mooring.fmu`.
//!
//! ```sh
//! cargo run --release -p fmu-build -- --system examples/slack.json [--coefficients c.json] \
//!     -o target/fmu/Mooring.fmu
//! ```
//!
//! 1. Reads and validates the system and the coefficient file (refuses a missing or invalid
//!    file, and a coefficient file identified for another system) before building anything;
//!    without `--coefficients` it identifies them (slow drift `--drift-period` /
//!    `--drift-amplitude` plus the default multisine, order `--order`).
//! 2. Builds the cdylib (`cargo build --release -p mooring_fmu -p fmu-build`).
//! 3. Writes the FMU (a zip): `modelDescription.xml` from
//!    `modelDescription/modelDescription.xml.in`, `binaries/linux64/Mooring.so`,
//!    `resources/system.json`, `resources/coefficients.json`.
//!
//! The GUID is derived from the two resource files' bytes and the library version
//! ([`mooring_fmu::fmu::resources::guid`]); `fmi2Instantiate` recomputes it from the
//! resources it reads and refuses a mismatch.

use anyhow::{bail, Context, Result};
use clap::Parser;
use mooring_fmu::fmu::resources::guid;
use mooring_fmu::fmu::variables::VR_COEFFICIENT0;
use mooring_fmu::fmu::MODEL_IDENTIFIER;
use mooring_fmu::identification::basis::{coefficient_unit, degree, monomial, Term};
use mooring_fmu::identification::coefficients::CoefficientFile;
use mooring_fmu::identification::pipeline::{
    self, DEFAULT_DRIFT_AMPLITUDE, DEFAULT_DRIFT_PERIOD, DEFAULT_ORDER,
};
use mooring_fmu::io::config::SystemConfig;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

#[derive(Parser)]
#[command(
    name = "fmu-build",
    about = "Package the Mooring FMI 2.0 Co-Simulation FMU"
)]
struct Args {
    /// System configuration (JSON).
    #[arg(long)]
    system: PathBuf,
    /// Coefficient file (JSON, from `mooring identify`); identified here when absent.
    #[arg(long)]
    coefficients: Option<PathBuf>,
    /// Output FMU.
    #[arg(short, long, default_value = "target/fmu/Mooring.fmu")]
    output: PathBuf,
    /// Slow-drift period of the identification signal [s] (without --coefficients).
    #[arg(long, default_value_t = DEFAULT_DRIFT_PERIOD)]
    drift_period: f64,
    /// Slow-drift amplitude of the identification signal [m] (without --coefficients).
    #[arg(long, default_value_t = DEFAULT_DRIFT_AMPLITUDE)]
    drift_amplitude: f64,
    /// Polynomial order of the identification (without --coefficients): 3 or 5.
    #[arg(long, default_value_t = DEFAULT_ORDER)]
    order: u8,
    /// DefaultExperiment stopTime [s].
    #[arg(long, default_value_t = 1000.0)]
    stop_time: f64,
    /// DefaultExperiment stepSize [s].
    #[arg(long, default_value_t = 0.1)]
    step_size: f64,
    /// Use this shared library instead of building one (tests).
    #[arg(long)]
    library: Option<PathBuf>,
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

/// The coefficients identified by the one pipeline of `mooring identify`
/// ([`pipeline::identify`]): the slow drift of the options plus the default multisine and
/// ramp, one multisine period fitted ([`pipeline::drift_setup`]), no pruning.
fn identify(system: &SystemConfig, a: &Args) -> Result<CoefficientFile> {
    pipeline::terms(a.order).map_err(anyhow::Error::msg)?;
    let setup = pipeline::drift_setup(a.drift_period, a.drift_amplitude);
    setup.signal.validate().map_err(anyhow::Error::msg)?;
    eprintln!(
        "fmu-build: identifying order-{} coefficients of `{}` under {} (fit on [{}, {}) s)",
        a.order,
        system.name,
        setup.signal.describe(),
        setup.fit_start,
        setup.fit_end
    );
    let identified = pipeline::identify(system, &setup, a.order, None, &|_| {})
        .map_err(|e| anyhow::anyhow!("identification: {e}"))?;
    Ok(identified.file)
}

fn run(a: Args) -> Result<()> {
    // 1. Inputs, validated before anything is built.
    let system_bytes = std::fs::read(&a.system)
        .with_context(|| format!("cannot read the system file {}", a.system.display()))?;
    let system = SystemConfig::from_json_str(
        std::str::from_utf8(&system_bytes).context("the system file is not UTF-8")?,
        Some(&a.system),
    )?;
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
    let coefficients = match &a.coefficients {
        Some(p) => {
            let c = CoefficientFile::from_file(p)?;
            match &c.system {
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
            c
        }
        None => identify(&system, &a)?,
    };
    check_names(&coefficients.names)?;
    let coefficient_bytes = match &a.coefficients {
        Some(p) => std::fs::read(p)?,
        None => coefficients.to_json_string().into_bytes(),
    };
    // The FMU reads exactly these bytes back: check they parse there too.
    mooring_fmu::fmu::models::MooringFactory::from_json(&system_bytes, &coefficient_bytes)
        .map_err(anyhow::Error::msg)?;

    // 2. The library.
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("fmu-build is inside the workspace")
        .to_path_buf();
    let library = match &a.library {
        Some(p) => p.clone(),
        None => build_library(&root)?,
    };
    let library_bytes = std::fs::read(&library)
        .with_context(|| format!("cannot read the library {}", library.display()))?;

    // 3. The description and the archive.
    let template_path = root.join("modelDescription/modelDescription.xml.in");
    let template = std::fs::read_to_string(&template_path)
        .with_context(|| format!("cannot read {}", template_path.display()))?;
    let xml = render(
        &template,
        &guid(&system_bytes, &coefficient_bytes),
        &system,
        &coefficients,
        &a,
    )?;
    if let Some(dir) = a.output.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)?;
    }
    let tmp = a.output.with_extension("fmu.partial");
    {
        let file = std::fs::File::create(&tmp)
            .with_context(|| format!("cannot create {}", tmp.display()))?;
        let mut zip = zip::ZipWriter::new(file);
        let opts = zip::write::SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Deflated);
        let entries: [(&str, &[u8]); 4] = [
            ("modelDescription.xml", xml.as_bytes()),
            ("binaries/linux64/Mooring.so", &library_bytes),
            ("resources/system.json", &system_bytes),
            ("resources/coefficients.json", &coefficient_bytes),
        ];
        for (name, bytes) in entries {
            zip.start_file(name, opts)?;
            zip.write_all(bytes)?;
        }
        zip.finish()?;
    }
    std::fs::rename(&tmp, &a.output)?;
    eprintln!(
        "fmu-build: wrote {} ({} coefficients, system `{}`, modelIdentifier {MODEL_IDENTIFIER})",
        a.output.display(),
        coefficients.names.len(),
        system.name
    );
    Ok(())
}

fn build_library(root: &Path) -> Result<PathBuf> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let status = Command::new(&cargo)
        // With fmu-build in the package set, the features of shared dependencies unify as
        // when fmu-build itself was built, so this is a no-op after `cargo run -p fmu-build`.
        .args(["build", "--release", "-p", "mooring_fmu", "-p", "fmu-build"])
        .current_dir(root)
        .status()
        .with_context(|| format!("cannot run {cargo}"))?;
    if !status.success() {
        bail!("building the FMU library failed ({status})");
    }
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"));
    let target = if target.is_absolute() {
        target
    } else {
        root.join(target)
    };
    let lib = target.join("release/libmooring_fmu.so");
    if !lib.is_file() {
        bail!("the build did not produce {}", lib.display());
    }
    Ok(lib)
}

const RESERVED: [&str; 7] = [
    "x",
    "v",
    "a",
    "Fx",
    "a_used",
    "model",
    "use_acceleration_input",
];

fn check_names(names: &[String]) -> Result<()> {
    for n in names {
        let ok = !n.is_empty()
            && n.chars().next().is_some_and(|c| c.is_ascii_alphabetic())
            && n.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
        if !ok {
            bail!("coefficient name `{n}` is not a valid FMU variable name (letters, digits, _)");
        }
        if RESERVED.contains(&n.as_str()) {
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

/// Base-unit exponents `(kg, m, s)` of the coefficient of `x^i v^j a^k`:
/// `N / (m^(i+j+k) s^-(j+2k))`.
fn unit_exponents(t: Term) -> (i32, i32, i32) {
    let m = 1 - i32::from(degree(t));
    let s = -2 + i32::from(t[1]) + 2 * i32::from(t[2]);
    (1, m, s)
}

fn render(
    template: &str,
    guid: &str,
    system: &SystemConfig,
    c: &CoefficientFile,
    a: &Args,
) -> Result<String> {
    let mut units = String::new();
    let mut declared = vec!["m".to_string(), "m/s".into(), "m/s2".into(), "N".into()];
    let mut vars = String::new();
    for (i, (name, (&term, &value))) in c
        .names
        .iter()
        .zip(c.terms.iter().zip(&c.coefficients))
        .enumerate()
    {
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
            8 + i,
            xml_escape(name),
            VR_COEFFICIENT0 as usize + i,
            xml_escape(&monomial(term)),
            xml_escape(&unit),
            xml_escape(&unit),
            value
        ));
    }
    let date = generation_date();
    let description = format!(
        "Mooring force of the `{}` system ({} lines, depth {} m) for a vessel's surge: the \
         identified equivalent-force model (order {}) or the lumped-mass cable dynamics. \
         Inputs x, v, a of the fairlead; output Fx = -R.",
        system.name,
        system.lines.len(),
        system.environment.water_depth,
        c.order
    );
    let out = template
        .replace("@GUID@", guid)
        .replace("@DESCRIPTION@", &xml_escape(&description))
        .replace("@VERSION@", env!("CARGO_PKG_VERSION"))
        .replace(
            "@GENERATION_TOOL@",
            concat!("mooring-fmu fmu-build ", env!("CARGO_PKG_VERSION")),
        )
        .replace("@GENERATION_DATE@", &date)
        .replace("@COEFFICIENT_UNITS@", units.trim_end_matches('\n'))
        .replace("@COEFFICIENT_VARIABLES@", vars.trim_end_matches('\n'))
        .replace("@START_TIME@", "0.0")
        .replace("@STOP_TIME@", &format!("{:?}", a.stop_time))
        .replace("@STEP_SIZE@", &format!("{:?}", a.step_size));
    if let Some(p) = unfilled_placeholder(&out) {
        bail!("unfilled placeholder {p} in the template");
    }
    Ok(out)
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

/// `generationDateAndTime`: `SOURCE_DATE_EPOCH` when set (reproducible builds), else now.
fn generation_date() -> String {
    let secs = std::env::var("SOURCE_DATE_EPOCH")
        .ok()
        .and_then(|s| s.parse::<i64>().ok())
        .unwrap_or_else(|| {
            std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0, |d| d.as_secs() as i64)
        });
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    // Civil date from days since 1970-01-01 (Howard Hinnant's algorithm).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        rem % 3600 / 60,
        rem % 60
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dates() {
        std::env::set_var("SOURCE_DATE_EPOCH", "951782400"); // 2000-02-29
        assert_eq!(generation_date(), "2000-02-29T00:00:00Z");
        std::env::set_var("SOURCE_DATE_EPOCH", "1798761600");
        assert_eq!(generation_date(), "2027-01-01T00:00:00Z");
        std::env::remove_var("SOURCE_DATE_EPOCH");
    }

    #[test]
    fn units_of_terms() {
        assert_eq!(unit_exponents([1, 0, 0]), (1, 0, -2)); // N/m = kg s-2
        assert_eq!(unit_exponents([0, 1, 0]), (1, 0, -1)); // N s/m = kg/s
        assert_eq!(unit_exponents([0, 0, 1]), (1, 0, 0)); // kg
        assert_eq!(unit_exponents([3, 0, 0]), (1, -2, -2)); // N/m3
    }

    #[test]
    fn names_checked() {
        assert!(check_names(&["a1".into(), "a13".into()]).is_ok());
        assert!(check_names(&["x".into()]).is_err());
        assert!(check_names(&["a 1".into()]).is_err());
        assert!(check_names(&["<a>".into()]).is_err());
    }
}
