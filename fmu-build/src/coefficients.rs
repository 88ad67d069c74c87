//! The coefficient file an FMU packages: read (any version, [`AnyModelFile`]) or identified
//! by the one pipeline of `mooring identify`, its quality gate, and its coefficients as FMU
//! parameters.
//!
//! Without `--coefficients`: a surge-only system gets `--model polynomial` (a version-1
//! file) or `--model memory` (version 2) from [`pipeline::identify`] /
//! [`pipeline::identify_memory`]; any other system (a spread: spread8, turret3) its composed
//! line-by-line model (version 3) from [`identify_spread`] as `mooring identify --per-line`
//! does ([`LineSetup::checked`] of `--drift-period`, `--drift-amplitude` and
//! `--multisine-peak`, whose defaults are the line experiment's; [`MemoryOptions::default`]).

use crate::{Args, Identified};
use anyhow::{bail, Result};
use mooring_fmu::fmu::models::{fmu_variable_name, spread_coefficient_names, surge_only_refusal};
use mooring_fmu::identification::basis::{degree, monomial, Term};
use mooring_fmu::identification::memory::file::{MemoryFile, ModelFile};
use mooring_fmu::identification::memory::identify::MemoryOptions;
use mooring_fmu::identification::pipeline::{self, DEFAULT_ORDER};
use mooring_fmu::identification::spread::file::{AnyModelFile, SpreadFile};
use mooring_fmu::identification::spread::identify::{LineSetup, LINE_DT, LINE_RAMP};
use mooring_fmu::identification::spread::system::identify_spread;
use mooring_fmu::io::config::SystemConfig;

/// The coefficients of `system` identified by the one pipeline of `mooring identify`
/// (module docs): for a surge-only system the slow drift and multisine peak of the options,
/// the default ramp, one multisine period fitted ([`pipeline::drift_setup_with_peak`]), the
/// polynomial pruned with `--prune` when given; for a spread, its lines.
pub fn identify(system: &SystemConfig, a: &Args) -> Result<AnyModelFile> {
    let id = |e: mooring_fmu::identification::IdentifyError| anyhow::anyhow!("identification: {e}");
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
        eprintln!(
            "fmu-build: identifying `{}` line by line under {} (fit on [{}, {}) s)",
            system.name,
            setup.motion.describe(),
            setup.fit_start,
            setup.fit_end
        );
        let fit =
            identify_spread(system, &setup, &MemoryOptions::default(), &|_, _| {}).map_err(id)?;
        return Ok(AnyModelFile::Spread(Box::new(SpreadFile::from_fit(&fit))));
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
        Identified::Polynomial => ModelFile::Equivalent(Box::new(
            pipeline::identify(system, &setup, a.order, a.prune, &|_| {})
                .map_err(id)?
                .file,
        )),
        Identified::Memory => ModelFile::Memory(Box::new(
            pipeline::identify_memory(system, &setup, &MemoryOptions::default(), &|_| {})
                .map_err(id)?
                .file,
        )),
    }))
}

/// The recorded fit NRMSEs [-] of a file: one, or for a spread every line model's in-line,
/// transverse and vertical fit ([`SpreadFile`]'s `identified_fits`).
fn nrmses(f: &AnyModelFile) -> Vec<f64> {
    match f {
        AnyModelFile::Surge(ModelFile::Equivalent(c)) => vec![c.fit.metrics.nrmse],
        AnyModelFile::Surge(ModelFile::Memory(m)) => vec![m.fit.metrics.nrmse],
        AnyModelFile::Spread(s) => s
            .models
            .iter()
            .flat_map(|m| m.identified_fits().into_iter().map(|f| f.nrmse))
            .collect(),
    }
}

/// `--max-nrmse`: refuse a file whose recorded fit NRMSE (any of a spread's) exceeds `max` %
/// or is not finite.
pub fn check_quality(f: &AnyModelFile, max: Option<f64>, origin: &str) -> Result<()> {
    let Some(max) = max else { return Ok(()) };
    if !(max.is_finite() && max >= 0.0) {
        bail!("--max-nrmse must be a non-negative percentage, got {max}");
    }
    for n in nrmses(f) {
        let nrmse = 100.0 * n;
        if !nrmse.is_finite() || nrmse > max {
            bail!(
                "{origin}: the recorded fit NRMSE {nrmse:.2} % exceeds --max-nrmse {max} %; \
                 no FMU written"
            );
        }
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
