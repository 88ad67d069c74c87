//! The fit reports `mooring identify` prints (standard output) and `fmu-build` prints when
//! it identifies (standard error): the coefficient table, the model's choices and the fit
//! metrics on the identification window, for each kind of model (the polynomial
//! [`fit_table`], the memory model [`memory_table`], a spread's line models [`spread_table`]).

use crate::identification::basis::{coefficient_unit, monomial};
use crate::identification::fit::Fit;
use crate::identification::memory::identify::MemoryFit;
use crate::identification::memory::terms::variable_names;
use crate::identification::metrics::Metrics;
use crate::identification::spread::file::SpreadFile;
use crate::identification::spread::system::SpreadFit;
use std::fmt::Write;

/// The fit and the metrics as a text table.
pub fn metrics_table(m: &Metrics) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "  samples                 {}", m.samples);
    let _ = writeln!(s, "  std R reference   [kN]  {:.3}", m.std_reference / 1e3);
    let _ = writeln!(s, "  std R model       [kN]  {:.3}", m.std_model / 1e3);
    let _ = writeln!(
        s,
        "  relative std error [%]  {:+.3}",
        100.0 * m.relative_std_error
    );
    let _ = writeln!(s, "  peak |R| reference[kN]  {:.3}", m.peak_reference / 1e3);
    let _ = writeln!(s, "  peak |R| model    [kN]  {:.3}", m.peak_model / 1e3);
    let _ = writeln!(
        s,
        "  relative peak error [%] {:+.3}",
        100.0 * m.relative_peak_error
    );
    let _ = writeln!(s, "  RMS error         [kN]  {:.3}", m.rms_error / 1e3);
    let _ = writeln!(s, "  NRMSE              [%]  {:.3}", 100.0 * m.nrmse);
    let _ = writeln!(s, "  R^2                     {:.6}", m.r_squared);
    s
}

/// The coefficient table and the fit report.
pub fn fit_table(f: &Fit) -> String {
    let mut s = String::from("coef  term        value            std error        unit\n");
    for (n, ((name, t), c)) in f
        .names
        .iter()
        .zip(&f.terms)
        .zip(&f.coefficients)
        .enumerate()
    {
        let _ = writeln!(
            s,
            "{name:<5} {:<11} {c:>+16.6e} {:>16.6e}  {}",
            monomial(*t),
            f.report.standard_errors[n],
            coefficient_unit(*t)
        );
    }
    if !f.report.pruned.is_empty() {
        let _ = writeln!(
            s,
            "pruned (tolerance {}): {}",
            f.report.prune_tolerance.unwrap_or(0.0),
            f.report.pruned.join(", ")
        );
    }
    let _ = writeln!(s, "fit:");
    s.push_str(&metrics_table(&f.report.metrics));
    let _ = writeln!(
        s,
        "  condition number (scaled) {:.3e}",
        f.report.condition_number
    );
    s
}

/// The memory model's coefficient table, time constants, identified range and fit report.
pub fn memory_table(f: &MemoryFit) -> String {
    let mut s = String::from("coef                 value            std error\n");
    for (n, (name, c)) in f.names.iter().zip(f.model.coefficients()).enumerate() {
        let _ = writeln!(
            s,
            "{name:<20} {c:>+16.6e} {:>16.6e}",
            f.report.standard_errors[n]
        );
    }
    let _ = writeln!(
        s,
        "static part: {}",
        if f.model.statics().is_some() {
            "exact catenary (tabulated)"
        } else {
            "none"
        }
    );
    let _ = writeln!(
        s,
        "filters: time constants {:?} s (held-out NRMSE of the best set {:.3} %); even terms: {}",
        f.model.filters().taus(),
        100.0
            * f.candidates
                .iter()
                .map(|c| c.1)
                .fold(f64::INFINITY, f64::min),
        f.even
    );
    let _ = writeln!(s, "identified range:");
    for (name, (lo, hi)) in variable_names(f.model.filters().len()).iter().zip(&f.range) {
        let _ = writeln!(s, "  {name:<3} [{lo:.4}, {hi:.4}]");
    }
    if !f.report.pruned.is_empty() {
        let _ = writeln!(s, "pruned: {}", f.report.pruned.join(", "));
    }
    let _ = writeln!(s, "fit:");
    s.push_str(&metrics_table(&f.report.metrics));
    let _ = writeln!(
        s,
        "  condition number (scaled) {:.3e}",
        f.report.condition_number
    );
    s
}

/// A spread's identification: each line model's members and geometry, its in-line and
/// transverse fits (time constants, terms, NRMSE, std error, offsets) and its vertical model.
pub fn spread_table(fit: &SpreadFit, file: &SpreadFile) -> String {
    let mut s = String::new();
    for (k, (m, f)) in file.models.iter().zip(&fit.fits).enumerate() {
        let _ = writeln!(
            s,
            "model {k}: lines {}; span {:.2} m, height {:.2} m",
            m.members.join(", "),
            m.span,
            m.height
        );
        for (label, mf) in [("in-line", &f.inline), ("transverse", &f.transverse)] {
            let r = &mf.report.metrics;
            let (lo, hi) = mf.range[0];
            let _ = writeln!(
                s,
                "  {label:<10} taus {:?} s, {} terms: NRMSE {:.2} %, std error {:+.2} %, \
                 x in [{lo:.2}, {hi:.2}] m",
                mf.model.filters().taus(),
                mf.model.terms().len(),
                100.0 * r.nrmse,
                100.0 * r.relative_std_error
            );
        }
        let v = &f.vertical_model;
        let _ = writeln!(
            s,
            "  vertical   quasi-static table (error bound {:.3e} N) + remainder of {} terms: \
             NRMSE {:.2} %, std error {:+.2} % (the table alone {:.2} %) against the \
             lumped-mass vertical force",
            f.model.vertical().error_bound(),
            f.vertical_remainder.model.terms().len(),
            100.0 * v.nrmse,
            100.0 * v.relative_std_error,
            100.0 * f.vertical.nrmse
        );
    }
    s
}
