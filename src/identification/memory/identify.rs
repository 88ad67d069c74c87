//! Identification of the memory model from a record (`t, x, v, a, R`):
//! 1. the static part `R_qs` tabulated over the window's offsets ([`QuasiStatic::build`]),
//!    when a system is given; the target of the fit is the remainder `R - R_qs(x)`;
//! 2. even terms when the static curve is not odd ([`QuasiStatic::is_asymmetric`]) or when
//!    asked ([`MemoryOptions::even`]);
//! 3. the time constants: every set of `m` distinct values of the grid is fitted (linear least
//!    squares, [`fit_columns`]) on the first `1 - holdout` of the window and scored by the
//!    NRMSE of `R` on the rest (held out; the validation signals are never used); the filter
//!    columns are computed once per grid value, over the whole record from `z = v` at its
//!    first sample with the model's own exact step, so that they equal what the model
//!    computes when driven by the record; with [`MemoryOptions::tau_tolerance`] the set of
//!    shortest memory among those within the tolerance of the best score is taken instead
//!    (the scores of neighbouring sets often differ by less than the noise of one record);
//! 4. the chosen set refitted on the whole window (optionally pruned).

use crate::identification::fit::{fit_columns, FitReport};
use crate::identification::memory::filters::{filter_record, FilterBank};
use crate::identification::memory::model::MemoryModel;
use crate::identification::memory::quasistatic::QuasiStatic;
use crate::identification::memory::terms::{
    check_terms, default_terms, eval_monomial, filter_product_terms, monomial,
};
use crate::identification::metrics::metrics;
use crate::identification::IdentifyError;
use crate::io::config::SystemConfig;
use crate::io::dataset::Dataset;
use crate::model::host::run_samples;
use nalgebra::DMatrix;
use rayon::prelude::*;

/// The default grid of time constants [s].
pub const DEFAULT_TAU_GRID: [f64; 8] = [0.3, 0.6, 1.0, 1.5, 2.5, 4.0, 6.0, 10.0];
/// Default number of filters.
pub const DEFAULT_FILTERS: usize = 2;
/// Default held-out fraction of the window (its end).
pub const DEFAULT_HOLDOUT: f64 = 0.25;

/// Choices of the memory identification.
#[derive(Clone, Debug, PartialEq)]
pub struct MemoryOptions {
    /// Candidate time constants [s].
    pub tau_grid: Vec<f64>,
    /// Number of filters `m`.
    pub filters: usize,
    /// Even terms: `None` for automatic (when the static curve is not odd), or forced.
    pub even: Option<bool>,
    /// Use the exact quasi-static part (needs the system).
    pub statics: bool,
    /// Held-out fraction of the window for the time-constant choice, in (0, 0.5].
    pub holdout: f64,
    /// Pruning tolerance of the final fit (as [`crate::identification::fit::fit_pruned`]).
    pub prune: Option<f64>,
    /// The terms (exponent tuples over `x, v, a, z_1..z_m`, `m = filters`), when not the
    /// default ([`default_terms`]).
    pub terms: Option<Vec<Vec<u8>>>,
    /// Add the filter products ([`filter_product_terms`]) to the default terms.
    pub products: bool,
    /// Parsimony of the time-constant choice: `Some(tol)` takes, among the candidate sets
    /// whose held-out NRMSE is within `(1 + tol)` times the best, the one with the shortest
    /// memory (the smallest largest time constant, then the smallest sum); `None` takes the
    /// best held-out NRMSE.
    pub tau_tolerance: Option<f64>,
}

impl Default for MemoryOptions {
    fn default() -> Self {
        MemoryOptions {
            tau_grid: DEFAULT_TAU_GRID.to_vec(),
            filters: DEFAULT_FILTERS,
            even: None,
            statics: true,
            holdout: DEFAULT_HOLDOUT,
            prune: None,
            terms: None,
            products: false,
            tau_tolerance: None,
        }
    }
}

/// An identified memory model.
#[derive(Clone, Debug)]
pub struct MemoryFit {
    /// The model.
    pub model: MemoryModel,
    /// Term names (`c1..cN` with their monomial).
    pub names: Vec<String>,
    /// The fit report on the whole window (`R` against `R_qs + remainder`).
    pub report: FitReport,
    /// Whether even terms were included.
    pub even: bool,
    /// Held-out NRMSE of every candidate set of time constants, in grid order.
    pub candidates: Vec<(Vec<f64>, f64)>,
    /// The identified range `(min, max)` over the window of `x, v, a, z_1..z_m`.
    pub range: Vec<(f64, f64)>,
}

/// Every ascending choice of `m` indices out of `0..n`.
fn combinations(n: usize, m: usize) -> Vec<Vec<usize>> {
    let mut out = Vec::new();
    let mut cur = Vec::new();
    fn rec(start: usize, n: usize, m: usize, cur: &mut Vec<usize>, out: &mut Vec<Vec<usize>>) {
        if cur.len() == m {
            out.push(cur.clone());
            return;
        }
        for i in start..n {
            cur.push(i);
            rec(i + 1, n, m, cur, out);
            cur.pop();
        }
    }
    rec(0, n, m, &mut cur, &mut out);
    out
}

/// The regression matrix of `terms` at rows `rows` of the record, with filter columns `z`.
fn matrix(terms: &[Vec<u8>], rec: &Dataset, z: &[&Vec<f64>], rows: &[usize]) -> DMatrix<f64> {
    let m = z.len();
    let mut a = DMatrix::<f64>::zeros(rows.len(), terms.len());
    let mut vars = vec![0.0; 3 + m];
    for (r, &k) in rows.iter().enumerate() {
        let s = rec.surge[k];
        vars[0] = s.x;
        vars[1] = s.v;
        vars[2] = s.a;
        for (j, zj) in z.iter().enumerate() {
            vars[3 + j] = zj[k];
        }
        for (c, t) in terms.iter().enumerate() {
            a[(r, c)] = eval_monomial(t, &vars);
        }
    }
    a
}

fn err<E: std::fmt::Display>(e: E) -> IdentifyError {
    IdentifyError(e.to_string())
}

/// Identify the memory model on the samples of `record` with `fit_start <= t < fit_end`
/// (module docs). `system` is needed for the static part.
pub fn identify_memory_record(
    system: Option<&SystemConfig>,
    record: &Dataset,
    fit_start: f64,
    fit_end: f64,
    opts: &MemoryOptions,
) -> Result<MemoryFit, IdentifyError> {
    if let Some(tol) = opts.tau_tolerance {
        if !(tol.is_finite() && tol >= 0.0) {
            return Err(IdentifyError(format!(
                "the time-constant tolerance must be a non-negative number, got {tol}"
            )));
        }
    }
    if !(opts.holdout > 0.0 && opts.holdout <= 0.5) {
        return Err(IdentifyError(format!(
            "the held-out fraction must be in (0, 0.5], got {}",
            opts.holdout
        )));
    }
    if opts.tau_grid.len() < opts.filters {
        return Err(IdentifyError(format!(
            "{} filters cannot be chosen from a grid of {} time constants",
            opts.filters,
            opts.tau_grid.len()
        )));
    }
    FilterBank::new(opts.tau_grid.clone()).map_err(|e| IdentifyError(format!("tau grid: {e}")))?;
    let n_all = record.t.len();
    let w0 = record.t.partition_point(|&t| t < fit_start);
    let w1 = record.t.partition_point(|&t| t < fit_end).max(w0);
    let rows: Vec<usize> = (w0..w1).collect();
    if rows.len() < 100 {
        return Err(IdentifyError(format!(
            "the fit window has {} samples; at least 100 are needed",
            rows.len()
        )));
    }
    if let Some(k) = (0..n_all).find(|&k| !record.surge[k].is_finite() || !record.r[k].is_finite())
    {
        return Err(IdentifyError(format!("sample {} is not finite", k + 1)));
    }
    let (x_min, x_max) = rows
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &k| {
            (lo.min(record.surge[k].x), hi.max(record.surge[k].x))
        });
    let statics = match (opts.statics, system) {
        (false, _) => None,
        (true, Some(cfg)) => Some(QuasiStatic::build(cfg, x_min, x_max).map_err(err)?),
        (true, None) => {
            return Err(IdentifyError(
                "the quasi-static part needs the system (or switch it off)".into(),
            ))
        }
    };
    let even = match (opts.even, &statics) {
        (Some(e), _) => e,
        (None, Some(q)) => q.is_asymmetric(x_min.abs().max(x_max.abs())).map_err(err)?,
        (None, None) => false,
    };
    let qs: Vec<f64> = match &statics {
        Some(q) => (0..n_all)
            .map(|k| q.eval(record.surge[k].x))
            .collect::<Result<_, _>>()
            .map_err(err)?,
        None => vec![0.0; n_all],
    };
    let target: Vec<f64> = (0..n_all).map(|k| record.r[k] - qs[k]).collect();
    let m = opts.filters;
    let terms = match &opts.terms {
        Some(t) => {
            check_terms(t, m).map_err(|e| IdentifyError(format!("terms: {e}")))?;
            t.clone()
        }
        None if opts.products => {
            let mut t = default_terms(m, even);
            t.extend(filter_product_terms(m));
            t
        }
        None => default_terms(m, even),
    };
    let labels: Vec<String> = terms
        .iter()
        .enumerate()
        .map(|(n, t)| format!("c{} ({})", n + 1, monomial(t)))
        .collect();
    let v: Vec<f64> = record.surge.iter().map(|s| s.v).collect();
    let a: Vec<f64> = record.surge.iter().map(|s| s.a).collect();
    let zcols: Vec<Vec<f64>> = opts
        .tau_grid
        .iter()
        .map(|&tau| filter_record(tau, &record.t, &v, &a))
        .collect();
    // Time-constant choice on the held-out end of the window.
    let split = rows.len() - (opts.holdout * rows.len() as f64).round() as usize;
    let (train, test) = rows.split_at(split);
    let held_r: Vec<f64> = test.iter().map(|&k| record.r[k]).collect();
    // The candidates are independent fits: scored in parallel, chosen in their order.
    let scored = combinations(opts.tau_grid.len(), m)
        .into_par_iter()
        .map(|combo| {
            let z: Vec<&Vec<f64>> = combo.iter().map(|&i| &zcols[i]).collect();
            let a_train = matrix(&terms, record, &z, train);
            let b: Vec<f64> = train.iter().map(|&k| target[k]).collect();
            let score = match fit_columns(a_train, &b, &labels, None) {
                Ok(f) => {
                    let a_test = matrix(&terms, record, &z, test);
                    let pred: Vec<f64> = (0..test.len())
                        .map(|r| {
                            qs[test[r]]
                                + f.kept
                                    .iter()
                                    .zip(&f.coefficients)
                                    .map(|(&c, w)| a_test[(r, c)] * w)
                                    .sum::<f64>()
                        })
                        .collect();
                    metrics(&held_r, &pred)?.nrmse
                }
                Err(_) => f64::INFINITY,
            };
            Ok((combo, score))
        })
        .collect::<Result<Vec<_>, IdentifyError>>()?;
    let candidates: Vec<(Vec<f64>, f64)> = scored
        .iter()
        .map(|(combo, score)| (combo.iter().map(|&i| opts.tau_grid[i]).collect(), *score))
        .collect();
    let mut best: Option<&(Vec<usize>, f64)> = None;
    for c in &scored {
        if best.is_none_or(|(_, s)| c.1 < *s) {
            best = Some(c);
        }
    }
    let (mut combo, score) = best.cloned().expect("at least one candidate");
    if let Some(tol) = opts.tau_tolerance {
        // The shortest memory among the near-best (module docs, step 3).
        let memory = |c: &[usize]| {
            let taus = c.iter().map(|&i| opts.tau_grid[i]);
            (taus.clone().fold(0.0, f64::max), taus.sum::<f64>())
        };
        let limit = score * (1.0 + tol);
        for (c, s) in &scored {
            if *s <= limit && memory(c) < memory(&combo) {
                combo = c.clone();
            }
        }
    }
    if !score.is_finite() {
        return Err(IdentifyError(
            "no set of time constants gives a well-posed fit on this record".into(),
        ));
    }
    // Refit on the whole window.
    let z: Vec<&Vec<f64>> = combo.iter().map(|&i| &zcols[i]).collect();
    let b: Vec<f64> = rows.iter().map(|&k| target[k]).collect();
    let f = fit_columns(matrix(&terms, record, &z, &rows), &b, &labels, opts.prune)?;
    let taus: Vec<f64> = combo.iter().map(|&i| opts.tau_grid[i]).collect();
    let kept_terms: Vec<Vec<u8>> = f.kept.iter().map(|&c| terms[c].clone()).collect();
    let names: Vec<String> = f.kept.iter().map(|&c| labels[c].clone()).collect();
    let model = MemoryModel::new(
        statics,
        FilterBank::new(taus).map_err(err)?,
        kept_terms,
        f.coefficients.clone(),
    )
    .map_err(err)?;
    // The report from the model itself, driven by the record as a host drives it.
    let mut run = model.clone();
    let out = run_samples(&mut run, &record.t, &record.surge, &|_| {}).map_err(err)?;
    let fitted: Vec<f64> = rows.iter().map(|&k| out[k]).collect();
    let reference: Vec<f64> = rows.iter().map(|&k| record.r[k]).collect();
    let mut range = Vec::with_capacity(3 + m);
    let span = |f: &dyn Fn(usize) -> f64| {
        rows.iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &k| {
                (lo.min(f(k)), hi.max(f(k)))
            })
    };
    range.push(span(&|k| record.surge[k].x));
    range.push(span(&|k| record.surge[k].v));
    range.push(span(&|k| record.surge[k].a));
    for zj in &z {
        range.push(span(&|k| zj[k]));
    }
    Ok(MemoryFit {
        model,
        names,
        report: FitReport {
            metrics: metrics(&reference, &fitted)?,
            condition_number: f.condition_number,
            standard_errors: f.standard_errors,
            prune_tolerance: opts.prune,
            pruned: f.pruned,
        },
        even,
        candidates,
        range,
    })
}
