//! The coefficient file an FMU packages: read (any version, [`AnyModelFile`]) and checked
//! against a re-evaluation of its fits ([`check_given`]), or identified by the one pipeline of
//! `mooring identify` ([`identify`]), its report printed; the quality gate both go through
//! ([`gate`]); and its coefficients as FMU parameters.
//!
//! Without `--coefficients`: a surge-only system gets `--model polynomial` (a version-1
//! file) or `--model memory` (version 2) from [`pipeline::identify`] /
//! [`pipeline::identify_memory`]; any other system (a spread: spread8, turret3) its composed
//! line-by-line model (version 3) from [`identify_spread`] as `mooring identify --per-line`
//! does ([`LineSetup::checked`] of `--drift-period`, `--drift-amplitude` and
//! `--multisine-peak`, whose defaults are the line experiment's; [`MemoryOptions::default`]).
//! An excitation that strains a line beyond [`quality::MAX_IDENTIFICATION_STRAIN`] is refused
//! before fitting (by the pipeline).

use crate::{Args, Identified};
use anyhow::{bail, Result};
use mooring_fmu::fmu::models::{fmu_variable_name, spread_coefficient_names, surge_only_refusal};
use mooring_fmu::identification::basis::{degree, monomial, Term};
use mooring_fmu::identification::experiment::Setup;
use mooring_fmu::identification::memory::file::{MemoryFile, ModelFile};
use mooring_fmu::identification::memory::identify::MemoryOptions;
use mooring_fmu::identification::pipeline::{self, DEFAULT_ORDER};
use mooring_fmu::identification::quality::{self, recorded_fits, Verdict};
use mooring_fmu::identification::report;
use mooring_fmu::identification::spread::file::{AnyModelFile, SpreadFile};
use mooring_fmu::identification::spread::identify::{LineSetup, LINE_DT, LINE_RAMP};
use mooring_fmu::identification::spread::system::identify_spread;
use mooring_fmu::identification::verify;
use mooring_fmu::io::config::SystemConfig;
use std::path::Path;

/// The identification experiment of the options (checked before anything is built).
pub enum Experiment {
    /// A surge-only system's: the slow drift and multisine of the options.
    Surge(Setup),
    /// A spread's: each line's experiment.
    Spread(LineSetup),
}

/// The experiment `fmu-build` identifies `system` under (module docs), every option checked:
/// for a surge-only system the slow drift and multisine peak of the options, the default
/// ramp, one multisine period fitted ([`pipeline::drift_setup_with_peak`]); for a spread,
/// each line's ([`LineSetup::checked`]).
pub fn experiment(system: &SystemConfig, a: &Args) -> Result<Experiment> {
    if surge_only_refusal(system).is_some() {
        if a.model != Identified::Polynomial || a.prune.is_some() || a.order != DEFAULT_ORDER {
            bail!(
                "`{}` is a spread: its equivalent model is identified line by line (as \
                 `mooring identify --per-line`); --model memory, --order and --prune apply \
                 to a surge-only system",
                system.name
            );
        }
        // Each line's experiment: the drift and multisine peak of the options (their defaults
        // are the line experiment's), the line experiment's ramp and sample interval.
        let setup = LineSetup::checked(
            (a.drift_period, a.drift_amplitude),
            a.multisine_peak,
            LINE_RAMP,
            LINE_DT,
        )
        .map_err(anyhow::Error::msg)?;
        return Ok(Experiment::Spread(setup));
    }
    if a.model == Identified::Polynomial {
        pipeline::terms(a.order).map_err(anyhow::Error::msg)?;
    }
    if !(a.multisine_peak.is_finite() && a.multisine_peak > 0.0) {
        bail!(
            "--multisine-peak must be a positive number of metres, got {}",
            a.multisine_peak
        );
    }
    if let Some(tol) = a.prune {
        if !(tol.is_finite() && tol >= 0.0) {
            bail!("--prune must be a non-negative tolerance, got {tol}");
        }
        if a.model == Identified::Memory {
            bail!("--prune applies to --model polynomial (the memory model is not pruned)");
        }
    }
    let setup =
        pipeline::drift_setup_with_peak(a.drift_period, a.drift_amplitude, a.multisine_peak);
    setup.signal.validate().map_err(anyhow::Error::msg)?;
    Ok(Experiment::Surge(setup))
}

/// The coefficients of `system` identified under `e` ([`experiment`]) by the one pipeline of
/// `mooring identify` (the polynomial pruned with `--prune` when given; for a spread its
/// lines, [`identify_spread`]), the fit report `mooring identify` prints written to standard
/// error.
pub fn identify(system: &SystemConfig, a: &Args, e: &Experiment) -> Result<AnyModelFile> {
    let id = |e: mooring_fmu::identification::IdentifyError| anyhow::anyhow!("identification: {e}");
    let setup = match e {
        Experiment::Spread(setup) => {
            eprintln!(
                "fmu-build: identifying `{}` line by line under {} (fit on [{}, {}) s)",
                system.name,
                setup.motion.describe(),
                setup.fit_start,
                setup.fit_end
            );
            let fit = identify_spread(system, setup, &MemoryOptions::default(), &|_, _| {})
                .map_err(id)?;
            let file = SpreadFile::from_fit(&fit);
            eprint!("{}", report::spread_table(&fit, &file));
            return Ok(AnyModelFile::Spread(Box::new(file)));
        }
        Experiment::Surge(setup) => setup,
    };
    let what = match a.model {
        Identified::Polynomial => format!("order-{} coefficients", a.order),
        Identified::Memory => "the memory model".to_string(),
    };
    eprintln!(
        "fmu-build: identifying {what} of `{}` under {} (fit on [{}, {}) s)",
        system.name,
        setup.signal.describe(),
        setup.fit_start,
        setup.fit_end
    );
    Ok(AnyModelFile::Surge(match a.model {
        Identified::Polynomial => {
            let id = pipeline::identify(system, setup, a.order, a.prune, &|_| {}).map_err(id)?;
            eprint!("{}", report::fit_table(&id.fit));
            ModelFile::Equivalent(Box::new(id.file))
        }
        Identified::Memory => {
            let id = pipeline::identify_memory(system, setup, &MemoryOptions::default(), &|_| {})
                .map_err(id)?;
            eprint!("{}", report::memory_table(&id.fit));
            ModelFile::Memory(Box::new(id.file))
        }
    }))
}

/// The quality gate of `mooring identify` ([`quality::verdict`], one implementation) on every
/// fit of `f` (`origin` names it): an unusable fit, one above `--max-nrmse` and, unless
/// `--accept-poor-fit`, a poor one are refused (no FMU written); a poor one accepted and a
/// fair one are packaged with a warning.
pub fn gate(f: &AnyModelFile, a: &Args, origin: &str) -> Result<()> {
    let verdicts: Vec<(String, Verdict)> = recorded_fits(f)
        .into_iter()
        .map(|r| {
            (
                r.label,
                quality::verdict(r.metrics, r.coefficients, a.max_nrmse),
            )
        })
        .collect();
    let worst = verdicts
        .iter()
        .map(|(_, v)| v.severity())
        .max()
        .unwrap_or(0);
    // A spread's fits are named; the one fit of versions 1 and 2 is the file's.
    let one = verdicts.len() == 1;
    let listed = |severity: u8| {
        verdicts
            .iter()
            .filter(|(_, v)| v.severity() == severity)
            .map(|(label, v)| match one {
                true => v.to_string(),
                false => format!("{label}: {v}"),
            })
            .collect::<Vec<_>>()
            .join("; ")
    };
    let hint = match f {
        AnyModelFile::Surge(ModelFile::Equivalent(_)) => {
            "; the memory model (--model memory) may fit it better"
        }
        _ => "",
    };
    match worst {
        0 => Ok(()),
        1 => {
            eprintln!("fmu-build: warning: {origin}: {}", listed(1));
            Ok(())
        }
        2 if a.accept_poor_fit => {
            eprintln!(
                "fmu-build: warning: {origin}: {} (packaged: --accept-poor-fit)",
                listed(2)
            );
            Ok(())
        }
        2 => bail!(
            "{origin}: {}; no FMU written (--accept-poor-fit packages a poor fit{hint})",
            listed(2)
        ),
        s => bail!("{origin}: {}; no FMU written", listed(s)),
    }
}

/// Check a given coefficient file `f` (read from `path`): its recorded fits through the
/// plausibility checks of the gate ([`quality::implausible`], finite and not all-zero
/// coefficients), then re-evaluated on the identification record the file describes
/// ([`verify::reevaluate`]) and compared with what it records ([`verify::differences`]):
/// a file whose recorded metrics are not those of its own model on its own record is refused,
/// with what differs. Prints each fit's recorded and re-evaluated NRMSE and R^2.
pub fn check_given(f: &AnyModelFile, path: &Path) -> Result<()> {
    let origin = path.display();
    let recorded = recorded_fits(f);
    let one = recorded.len() == 1;
    for r in recorded {
        if let v @ Verdict::Unusable(_) = quality::verdict(r.metrics, r.coefficients, None) {
            let label = if one {
                String::new()
            } else {
                format!("{}: ", r.label)
            };
            bail!("{origin}: {label}{v}; no FMU written");
        }
    }
    let fits = verify::reevaluate(f, path.parent()).map_err(|e| {
        anyhow::anyhow!(
            "{origin}: cannot re-evaluate its fits on the identification record it describes: \
             {e}; no FMU written"
        )
    })?;
    let mut differ = Vec::new();
    for r in &fits {
        let (m, e) = (&r.recorded, &r.reevaluated);
        let label = if one {
            String::new()
        } else {
            format!("{}: ", r.label)
        };
        eprintln!(
            "fmu-build: {origin}: {label}recorded NRMSE {:.3} %, R^2 {:.6}; re-evaluated on its \
             identification record: NRMSE {:.3} %, R^2 {:.6}",
            100.0 * m.nrmse,
            m.r_squared,
            100.0 * e.nrmse,
            e.r_squared
        );
        let d = verify::differences(m, e);
        if !d.is_empty() {
            differ.push(format!("{}: {}", r.label, d.join(", ")));
        }
    }
    if !differ.is_empty() {
        bail!(
            "{origin}: the recorded fit metrics differ from a re-evaluation of the file's model \
             on the identification record it describes (relative tolerance {:e}): {}; the file \
             was edited or is not this program's; no FMU written",
            verify::TOLERANCE,
            differ.join("; ")
        );
    }
    Ok(())
}

/// The file's JSON as packaged.
pub fn to_json_string(f: &AnyModelFile) -> String {
    match f {
        AnyModelFile::Surge(ModelFile::Equivalent(c)) => c.to_json_string(),
        AnyModelFile::Surge(ModelFile::Memory(m)) => m.to_json_string(),
        AnyModelFile::Spread(s) => s.to_json_string(),
    }
}

/// Base-unit exponents `(kg, m, s)` of the coefficient of `x^i v^j a^k`:
/// `N / (m^(i+j+k) s^-(j+2k))`.
pub fn unit_exponents(t: Term) -> (i32, i32, i32) {
    let m = 1 - i32::from(degree(t));
    let s = -2 + i32::from(t[1]) + 2 * i32::from(t[2]);
    (1, m, s)
}

/// One coefficient as an FMU parameter.
pub struct Entry {
    /// The FMU variable name.
    pub name: String,
    /// The monomial it multiplies.
    pub monomial: String,
    /// Its unit's `x^i v^j a^k` exponents (a filtered velocity `z_k` counts as `v`).
    pub units_of: Term,
    /// The start value.
    pub value: f64,
}

/// A version-2 (memory) model's coefficients as parameters named `names`: a filtered
/// velocity `z_k` counts as `v` in the unit.
fn memory_entries(m: &MemoryFile, names: impl Iterator<Item = String>) -> Vec<Entry> {
    names
        .zip(m.terms.iter().zip(&m.coefficients))
        .map(|(name, (t, &value))| {
            let z: u8 = t[3..].iter().sum();
            Entry {
                name,
                monomial: mooring_fmu::identification::memory::terms::monomial(t),
                units_of: [t[0], t[1] + z, t[2]],
                value,
            }
        })
        .collect()
}

/// The coefficients of a file as FMU parameters: version 1 under its names, version 2 under
/// the first word of its names (`c3 (z1 x)` is `c3`, [`fmu_variable_name`]), version 3 under
/// [`spread_coefficient_names`] (each line model's in-line then transverse coefficients;
/// their monomials are in the line's own variables `x, u, a_u` and `x, w, a_w`).
pub fn coefficient_entries(f: &AnyModelFile) -> Vec<Entry> {
    match f {
        AnyModelFile::Surge(ModelFile::Equivalent(c)) => c
            .names
            .iter()
            .zip(c.terms.iter().zip(&c.coefficients))
            .map(|(n, (&t, &value))| Entry {
                name: n.clone(),
                monomial: monomial(t),
                units_of: t,
                value,
            })
            .collect(),
        AnyModelFile::Surge(ModelFile::Memory(m)) => {
            memory_entries(m, m.names.iter().map(|n| fmu_variable_name(n)))
        }
        AnyModelFile::Spread(s) => {
            let mut names = spread_coefficient_names(s).into_iter();
            let mut out = Vec::new();
            for m in &s.models {
                for (_, f) in m.remainders() {
                    out.extend(memory_entries(f, names.by_ref().take(f.names.len())));
                }
            }
            out
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_of_terms() {
        assert_eq!(unit_exponents([1, 0, 0]), (1, 0, -2)); // N/m = kg s-2
        assert_eq!(unit_exponents([0, 1, 0]), (1, 0, -1)); // N s/m = kg/s
        assert_eq!(unit_exponents([0, 0, 1]), (1, 0, 0)); // kg
        assert_eq!(unit_exponents([3, 0, 0]), (1, -2, -2)); // N/m3
    }
}
