//! The quality gate of an identified model, one implementation for `mooring identify` and
//! `fmu-build`: the thresholds of a poor fit, the verdict on one fit ([`verdict`]) and the
//! fits a coefficient file records ([`recorded_fits`]); and the strain an identification
//! record may reach ([`MAX_IDENTIFICATION_STRAIN`], [`check_strains`]).
//!
//! A fit is
//! * [`Verdict::Unusable`]: its metrics or coefficients are not finite, its coefficients are
//!   all zero, or its metrics are not a fit's (NRMSE negative, R^2 above 1, fewer than 2
//!   samples, a reference without variation, or R^2 other than `1 - NRMSE^2`, which the two
//!   are by definition: [`crate::identification::metrics`]);
//! * [`Verdict::AboveMaximum`]: its NRMSE exceeds the caller's maximum (`--max-nrmse`);
//! * [`Verdict::Poor`]: NRMSE above [`POOR_NRMSE`] (50 %: R^2 below 0.75, the model explains
//!   less than three quarters of its own record's force variance);
//! * [`Verdict::Fair`]: NRMSE above [`FAIR_NRMSE`] (25 %: R^2 below 0.9375); the paper's
//!   order-3 polynomial on its slack system (28.4 %) is one;
//! * else [`Verdict::Good`].
//!
//! (R^2 is `1 - NRMSE^2`, so the thresholds are on NRMSE alone; both are reported.)
//!
//! What each does with a verdict: `mooring identify` refuses the first two (no file written)
//! and writes a poor or fair fit with a warning; `fmu-build` refuses the first three (no FMU
//! written; a poor fit is packaged with `--accept-poor-fit`, with a warning) and packages a
//! fair one with a warning.

use crate::identification::memory::file::ModelFile;
use crate::identification::metrics::Metrics;
use crate::identification::spread::file::{AnyModelFile, SpreadFile};
use crate::identification::IdentifyError;
use crate::physics::lumped::PeakStrain;
use std::fmt;

/// A fit with NRMSE above this (a fraction: 50 %) is poor.
pub const POOR_NRMSE: f64 = 0.5;
/// A fit with NRMSE above this (a fraction: 25 %) is fair, not good.
pub const FAIR_NRMSE: f64 = 0.25;
/// The largest relative difference between a recorded R^2 and `1 - NRMSE^2` (the two are one
/// number by definition; a fit's own rounding stays near 1e-16).
pub const R_SQUARED_CONSISTENCY: f64 = 1e-9;

/// The largest segment strain [-] a line may reach in an identification record (5 %, the
/// strain the system file accepts of a line, [`crate::io::config::MAX_CHORD_STRAIN`]): the
/// lines' elastic law is linear (`EA`) and the model's own limit,
/// [`crate::physics::lumped::MAX_STRAIN`] (50 %), only detects a run that blew up. The
/// defaults reach 0.4 % (slack, spread8) to 2.5 % (taut); the largest drift of the report's
/// cases, 40 m, 4.1 % on the taut system; `--drift-amplitude 500` on slack, 36 %.
pub const MAX_IDENTIFICATION_STRAIN: f64 = crate::io::config::MAX_CHORD_STRAIN;

/// The verdict on one fit (module docs), worst first.
#[derive(Clone, Debug, PartialEq)]
pub enum Verdict {
    /// Not a fit that can be used: why.
    Unusable(String),
    /// The NRMSE exceeds the caller's maximum.
    AboveMaximum {
        /// NRMSE [-].
        nrmse: f64,
        /// R^2 [-].
        r_squared: f64,
        /// The maximum [%] (`--max-nrmse`).
        max_percent: f64,
    },
    /// NRMSE above [`POOR_NRMSE`].
    Poor {
        /// NRMSE [-].
        nrmse: f64,
        /// R^2 [-].
        r_squared: f64,
    },
    /// NRMSE above [`FAIR_NRMSE`].
    Fair {
        /// NRMSE [-].
        nrmse: f64,
        /// R^2 [-].
        r_squared: f64,
    },
    /// Within the thresholds.
    Good,
}

impl Verdict {
    /// Unusable 4, above the maximum 3, poor 2, fair 1, good 0.
    pub fn severity(&self) -> u8 {
        match self {
            Verdict::Unusable(_) => 4,
            Verdict::AboveMaximum { .. } => 3,
            Verdict::Poor { .. } => 2,
            Verdict::Fair { .. } => 1,
            Verdict::Good => 0,
        }
    }

    /// True for a poor fit.
    pub fn is_poor(&self) -> bool {
        matches!(self, Verdict::Poor { .. })
    }
}

impl fmt::Display for Verdict {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Verdict::Unusable(why) => write!(f, "the fit is not usable: {why}"),
            Verdict::AboveMaximum {
                nrmse,
                r_squared,
                max_percent,
            } => write!(
                f,
                "the fit's NRMSE {:.2} % exceeds --max-nrmse {max_percent} % (R^2 {r_squared:.4})",
                100.0 * nrmse
            ),
            Verdict::Poor { nrmse, r_squared } => write!(
                f,
                "poor fit: NRMSE {:.2} % (poor above {} %), R^2 {r_squared:.4}; the model does \
                 not reproduce the force of its own identification record",
                100.0 * nrmse,
                100.0 * POOR_NRMSE
            ),
            Verdict::Fair { nrmse, r_squared } => write!(
                f,
                "fair fit: NRMSE {:.2} % (good up to {} %), R^2 {r_squared:.4}; judge it by \
                 its validation on other motions (mooring predict)",
                100.0 * nrmse,
                100.0 * FAIR_NRMSE
            ),
            Verdict::Good => f.write_str("good fit"),
        }
    }
}

/// Check a `--max-nrmse` value [%]: non-negative and finite.
pub fn check_max_nrmse(max_percent: Option<f64>) -> Result<(), String> {
    match max_percent {
        Some(max) if !(max.is_finite() && max >= 0.0) => Err(format!(
            "--max-nrmse must be a non-negative percentage, got {max}"
        )),
        _ => Ok(()),
    }
}

/// Why the metrics `m` are not a fit's, if they are not (module docs).
pub fn implausible(m: &Metrics) -> Option<String> {
    let values = [
        ("std_reference", m.std_reference),
        ("std_model", m.std_model),
        ("relative_std_error", m.relative_std_error),
        ("peak_reference", m.peak_reference),
        ("peak_model", m.peak_model),
        ("relative_peak_error", m.relative_peak_error),
        ("rms_error", m.rms_error),
        ("nrmse", m.nrmse),
        ("r_squared", m.r_squared),
    ];
    if let Some((name, v)) = values.iter().find(|(_, v)| !v.is_finite()) {
        return Some(format!("non-finite fit metric {name} ({v})"));
    }
    if m.samples < 2 {
        return Some(format!("{} samples (at least 2)", m.samples));
    }
    if m.std_reference <= 0.0 {
        return Some(format!(
            "the reference force does not vary (std {} N)",
            m.std_reference
        ));
    }
    if let Some((name, v)) = values[..7].iter().find(|(n, v)| {
        // The standard deviations, peaks and RMS error are magnitudes.
        !n.starts_with("relative") && *v < 0.0
    }) {
        return Some(format!("{name} is {v}, negative"));
    }
    if m.nrmse < 0.0 {
        return Some(format!("NRMSE {} is negative", m.nrmse));
    }
    if m.r_squared > 1.0 {
        return Some(format!("R^2 {} is above 1", m.r_squared));
    }
    let r2 = 1.0 - m.nrmse * m.nrmse;
    if (m.r_squared - r2).abs() > R_SQUARED_CONSISTENCY * r2.abs().max(1.0) {
        return Some(format!(
            "R^2 {} contradicts NRMSE {} (R^2 = 1 - NRMSE^2 = {r2})",
            m.r_squared, m.nrmse
        ));
    }
    None
}

/// The verdict on a fit with metrics `m` and coefficients `c` (module docs), with the
/// caller's maximum NRMSE `max_percent` [%] (checked with [`check_max_nrmse`]).
pub fn verdict(m: &Metrics, c: &[f64], max_percent: Option<f64>) -> Verdict {
    if let Err(e) = check_max_nrmse(max_percent) {
        return Verdict::Unusable(e);
    }
    if let Some(i) = c.iter().position(|v| !v.is_finite()) {
        return Verdict::Unusable(format!("non-finite coefficient {} ({})", i + 1, c[i]));
    }
    if !c.is_empty() && c.iter().all(|&v| v == 0.0) {
        return Verdict::Unusable(format!("all {} coefficients are zero", c.len()));
    }
    if let Some(why) = implausible(m) {
        return Verdict::Unusable(why);
    }
    if let Some(max) = max_percent {
        if 100.0 * m.nrmse > max {
            return Verdict::AboveMaximum {
                nrmse: m.nrmse,
                r_squared: m.r_squared,
                max_percent: max,
            };
        }
    }
    let (nrmse, r_squared) = (m.nrmse, m.r_squared);
    if nrmse > POOR_NRMSE {
        Verdict::Poor { nrmse, r_squared }
    } else if nrmse > FAIR_NRMSE {
        Verdict::Fair { nrmse, r_squared }
    } else {
        Verdict::Good
    }
}

/// One fit a coefficient file records.
#[derive(Clone, Debug, PartialEq)]
pub struct RecordedFit<'a> {
    /// Which fit: `fit` for versions 1 and 2, `model K (lines ...) in-line` etc. for a spread.
    pub label: String,
    /// Its recorded metrics.
    pub metrics: &'a Metrics,
    /// Its coefficients.
    pub coefficients: &'a [f64],
}

/// Every identified fit of a file: the one fit of versions 1 and 2; each line model's
/// in-line, transverse and (when there is one) vertical remainder fit of a spread (the
/// vertical model's metrics are the table plus the remainder against the recorded force).
pub fn recorded_fits(f: &AnyModelFile) -> Vec<RecordedFit<'_>> {
    match f {
        AnyModelFile::Surge(ModelFile::Equivalent(c)) => vec![RecordedFit {
            label: "fit".into(),
            metrics: &c.fit.metrics,
            coefficients: &c.coefficients,
        }],
        AnyModelFile::Surge(ModelFile::Memory(m)) => vec![RecordedFit {
            label: "fit".into(),
            metrics: &m.fit.metrics,
            coefficients: &m.coefficients,
        }],
        AnyModelFile::Spread(s) => spread_fits(s),
    }
}

/// A spread file's fits ([`recorded_fits`]).
pub fn spread_fits(s: &SpreadFile) -> Vec<RecordedFit<'_>> {
    let mut out = Vec::new();
    for (k, m) in s.models.iter().enumerate() {
        let at = |part: &str| format!("model {k} (lines {}) {part}", m.members.join(", "));
        out.push(RecordedFit {
            label: at("in-line"),
            metrics: &m.inline.fit.metrics,
            coefficients: &m.inline.coefficients,
        });
        out.push(RecordedFit {
            label: at("transverse"),
            metrics: &m.transverse.fit.metrics,
            coefficients: &m.transverse.coefficients,
        });
        if let Some(v) = &m.vertical_remainder {
            out.push(RecordedFit {
                label: at("vertical"),
                metrics: &v.fit,
                coefficients: &v.remainder.coefficients,
            });
        }
    }
    out
}

/// Refuse an identification record in which a line's largest segment strain (`peaks`, in
/// the order of `names`) exceeds [`MAX_IDENTIFICATION_STRAIN`] (or is not a number): the
/// error names the line, the strain reached, when, and the limit. `what` names the record.
pub fn check_strains(
    what: &str,
    names: &[String],
    peaks: &[PeakStrain],
) -> Result<(), IdentifyError> {
    for (name, p) in names.iter().zip(peaks) {
        if p.strain.is_nan() || p.strain > MAX_IDENTIFICATION_STRAIN {
            return Err(IdentifyError(format!(
                "{what}: line `{name}` reaches a segment strain of {:.2} % at t = {:.2} s, beyond \
                 the {} % a line is identified to (the strain the system file accepts of a \
                 line); no fit: a smaller excitation (--drift-amplitude, --multisine-peak) \
                 keeps the lines in their range",
                100.0 * p.strain,
                p.t,
                100.0 * MAX_IDENTIFICATION_STRAIN
            )));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::identification::metrics::metrics;

    fn fit_metrics(nrmse: f64) -> Metrics {
        let r: Vec<f64> = (0..1000).map(|k| (k as f64 * 0.01).sin() * 1e5).collect();
        let m: Vec<f64> = r
            .iter()
            .enumerate()
            .map(|(k, v)| v + nrmse * 1e5 * std::f64::consts::SQRT_2 * (k as f64 * 0.37).cos())
            .collect();
        metrics(&r, &m).unwrap()
    }

    #[test]
    fn verdicts_in_order_of_severity() {
        let good = fit_metrics(0.05);
        assert_eq!(verdict(&good, &[1.0, 2.0], None), Verdict::Good);
        let poor = fit_metrics(0.8);
        assert!(poor.nrmse > POOR_NRMSE, "{}", poor.nrmse);
        let v = verdict(&poor, &[1.0], None);
        assert!(v.is_poor(), "{v:?}");
        let text = v.to_string();
        assert!(text.contains("poor above 50 %"), "{text}");
        let fair = fit_metrics(0.3);
        let v = verdict(&fair, &[1.0], None);
        assert!(matches!(v, Verdict::Fair { .. }), "{v:?}");
        assert!(v.to_string().contains("good up to 25 %"), "{v}");
        assert!(matches!(
            verdict(&poor, &[1.0], Some(10.0)),
            Verdict::AboveMaximum { .. }
        ));
        assert!(matches!(
            verdict(&good, &[1.0], Some(-1.0)),
            Verdict::Unusable(_)
        ));
        for c in [[0.0, 0.0], [f64::NAN, 1.0], [1.0, f64::INFINITY]] {
            let v = verdict(&good, &c, None);
            assert!(matches!(v, Verdict::Unusable(_)), "{c:?}: {v:?}");
        }
        assert!(
            verdict(&good, &[1e300], None) == Verdict::Good,
            "magnitude is not judged here"
        );
    }

    #[test]
    fn implausible_metrics_refused() {
        let good = fit_metrics(0.05);
        assert_eq!(implausible(&good), None);
        type Edit = fn(&mut Metrics);
        let edits: [(&str, Edit); 6] = [
            ("negative", |m| m.nrmse = -0.05),
            ("above 1", |m| m.r_squared = 1.5),
            ("contradicts", |m| m.nrmse = 0.01),
            ("non-finite fit metric rms_error", |m| {
                m.rms_error = f64::NAN
            }),
            ("does not vary", |m| m.std_reference = 0.0),
            ("samples", |m| m.samples = 1),
        ];
        for (says, edit) in edits {
            let mut m = good.clone();
            edit(&mut m);
            let why = implausible(&m).unwrap_or_default();
            assert!(why.contains(says), "{says}: {why}");
            assert!(matches!(verdict(&m, &[1.0], None), Verdict::Unusable(_)));
        }
    }

    #[test]
    fn strain_beyond_the_limit_refused() {
        let names = vec!["west".to_string(), "east".to_string()];
        let ok = [PeakStrain {
            strain: 0.004,
            t: 1.0,
        }; 2];
        assert!(check_strains("r", &names, &ok).is_ok());
        let over = [
            PeakStrain {
                strain: 0.004,
                t: 1.0,
            },
            PeakStrain {
                strain: 0.36,
                t: 124.9,
            },
        ];
        let e = check_strains("r", &names, &over).unwrap_err().to_string();
        assert!(
            e.contains("line `east`") && e.contains("36.00 %") && e.contains("124.90 s"),
            "{e}"
        );
        assert!(e.contains("beyond the 5 %"), "{e}");
        let nan = [PeakStrain {
            strain: f64::NAN,
            t: 0.0,
        }; 2];
        assert!(check_strains("r", &names, &nan).is_err());
    }
}
