//! Identification of the equivalent-force coefficients by linear least squares (the metrics
//! of the fit are [`crate::identification::metrics`]).
//!
//! Method (docs/method.md "Identification"):
//! 1. the regression matrix `A[n][m] = x_n^i_m v_n^j_m a_n^k_m` of the chosen terms at the
//!    retained samples (the caller drops the ramp-in, see [`Dataset::after`]);
//! 2. every column divided by its RMS value, so that the solution does not depend on the units
//!    (or magnitudes) of the columns: `x^5 ~ 1e8` and `a^3 ~ 1` become O(1) alike;
//! 3. Householder QR of the scaled matrix (`A_s = Q R`), then the SVD of the small `m x m`
//!    factor `R` gives the solution, the 2-norm condition number of `A_s` and the parameter
//!    covariance `sigma^2 V S^-2 V^T` (with `sigma^2 = RSS / (n - m)`). The normal equations are
//!    never formed.
//!
//! Term pruning ([`fit_pruned`]): backward elimination on the same QR factor. Starting from
//! all terms, repeatedly remove the term whose removal raises the NRMSE least, as long as the
//! NRMSE of the reduced model stays at most `(1 + tol)` times the NRMSE of the full model.
//! The bound is relative to the *full* model (not to the previous step), so the errors of
//! successive removals cannot accumulate beyond `tol`.

use crate::identification::basis::{
    canonical_name, check_terms, default_name, monomial, Basis, Term,
};
use crate::identification::metrics::{metrics, Metrics};
use crate::identification::IdentifyError;
use crate::io::number::Num;
use crate::model::Surge;
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// The fit report recorded in a coefficient file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FitReport {
    /// The model's fitted force against the reference on the identification record.
    #[serde(flatten)]
    pub metrics: Metrics,
    /// 2-norm condition number of the column-scaled regression matrix [-].
    pub condition_number: f64,
    /// Standard error of each coefficient (same units and order as the coefficients).
    pub standard_errors: Vec<f64>,
    /// The pruning tolerance used, when terms were pruned.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub prune_tolerance: Option<f64>,
    /// Names of the terms removed by pruning, in removal order.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub pruned: Vec<String>,
}

/// A fitted model.
#[derive(Clone, Debug, PartialEq)]
pub struct Fit {
    /// The terms kept.
    pub terms: Vec<Term>,
    /// Their names in the documented numbering ([`crate::identification::basis`]).
    pub names: Vec<String>,
    /// Coefficients in N-m-s units.
    pub coefficients: Vec<f64>,
    /// The report.
    pub report: FitReport,
}

/// Names of `terms` in the order-5 numbering (which contains the order-3 one).
pub fn term_names(terms: &[Term]) -> Vec<String> {
    terms
        .iter()
        .enumerate()
        .map(|(n, &t)| canonical_name(t).unwrap_or_else(|| default_name(n)))
        .collect()
}

/// The scaled regression problem: QR of the column-scaled matrix, kept for refits on
/// column subsets.
struct Problem {
    /// Column scales (RMS of each column).
    scale: Vec<f64>,
    /// `R` factor (m x m).
    r: DMatrix<f64>,
    /// First `m` entries of `Q^T b`.
    qtb: DVector<f64>,
    /// Squared norm of the part of `b` outside the column space [N^2].
    rss_outside: f64,
}

fn build(surge: &[Surge], r: &[f64], terms: &[Term]) -> Result<Problem, IdentifyError> {
    check_terms(terms).map_err(|e| IdentifyError(e.0))?;
    let (n, m) = (surge.len(), terms.len());
    if r.len() != n {
        return Err(IdentifyError(format!(
            "{n} kinematic samples but {} force samples",
            r.len()
        )));
    }
    if n <= m {
        return Err(IdentifyError(format!(
            "{n} samples cannot determine {m} coefficients (more samples than terms are needed)"
        )));
    }
    if let Some(k) = (0..n).find(|&k| !surge[k].is_finite() || !r[k].is_finite()) {
        return Err(IdentifyError(format!("sample {} is not finite", k + 1)));
    }
    let basis = Basis::new(terms.to_vec()).map_err(|e| IdentifyError(e.0))?;
    let mut a = DMatrix::<f64>::zeros(n, m);
    let mut row = vec![0.0; m];
    for (k, &s) in surge.iter().enumerate() {
        basis.row(s, &mut row);
        for (c, v) in row.iter().enumerate() {
            a[(k, c)] = *v;
        }
    }
    let labels: Vec<String> = term_names(terms)
        .into_iter()
        .zip(terms)
        .map(|(name, &t)| format!("{name} ({})", monomial(t)))
        .collect();
    build_matrix(a, r, &labels)
}

/// The scaled problem of a regression matrix `a` (one column per term, labelled by `labels`
/// in errors) against `r`: the n-variable core shared by [`fit`] and [`fit_columns`].
fn build_matrix(
    mut a: DMatrix<f64>,
    r: &[f64],
    labels: &[String],
) -> Result<Problem, IdentifyError> {
    let (n, m) = (a.nrows(), a.ncols());
    let mut scale = Vec::with_capacity(m);
    for (c, label) in labels.iter().enumerate().take(m) {
        let rms = (a.column(c).iter().map(|v| v * v).sum::<f64>() / n as f64).sqrt();
        if !(rms.is_finite() && rms > 0.0) {
            return Err(IdentifyError(format!(
                "the column of {label} is {} over the record: the motion does not excite it",
                if rms == 0.0 {
                    "identically zero"
                } else {
                    "not finite"
                }
            )));
        }
        a.column_mut(c).scale_mut(1.0 / rms);
        scale.push(rms);
    }
    let mut b = DVector::from_column_slice(r);
    let qr = a.qr();
    qr.q_tr_mul(&mut b);
    // The tail of Q^T b is the part of b outside the column space.
    Ok(Problem {
        scale,
        r: qr.r(),
        qtb: b.rows(0, m).into_owned(),
        rss_outside: b.rows(m, n - m).norm_squared(),
    })
}

/// Least-squares solution on a subset of columns of a problem: scaled coefficients, RSS,
/// condition number, scaled standard errors.
struct SubFit {
    c: Vec<f64>,
    rss: f64,
    cond: f64,
    se: Vec<f64>,
}

fn solve_subset(p: &Problem, cols: &[usize], n: usize) -> Result<SubFit, IdentifyError> {
    let m = p.r.nrows();
    let rs = p.r.select_columns(cols);
    // Reduce the m x k subproblem again by QR (exact: R_S's column space lies in R^m).
    let qr = rs.qr();
    let mut rhs = p.qtb.clone();
    qr.q_tr_mul(&mut rhs);
    let k = cols.len();
    let rk = qr.r();
    let head = rhs.rows(0, k).into_owned();
    let rss = p.rss_outside + rhs.rows(k, m - k).norm_squared();
    let svd = rk.svd(true, true);
    let s = &svd.singular_values;
    let smax = s.max();
    let smin = s.min();
    if smin.is_nan() || smin <= smax * 1e-13 {
        return Err(IdentifyError(format!(
            "the regression matrix is rank-deficient (condition number {:.3e}): some terms are \
             linear combinations of others over this record; use a richer signal or fewer terms",
            smax / smin
        )));
    }
    let u = svd.u.as_ref().expect("u computed");
    let vt = svd.v_t.as_ref().expect("v_t computed");
    let utb = u.transpose() * head;
    let mut c = vec![0.0; k];
    for i in 0..k {
        let w = utb[i] / s[i];
        for (j, cj) in c.iter_mut().enumerate() {
            *cj += vt[(i, j)] * w;
        }
    }
    let sigma2 = rss / (n - k) as f64;
    let se = (0..k)
        .map(|j| {
            let v: f64 = (0..k).map(|i| (vt[(i, j)] / s[i]).powi(2)).sum();
            (sigma2 * v).sqrt()
        })
        .collect();
    Ok(SubFit {
        c,
        rss,
        cond: smax / smin,
        se,
    })
}

/// A least-squares fit of a given regression matrix (columns of any variables, e.g. the
/// memory model's monomials over `x, v, a, z_1..z_m`): the same scaling, QR/SVD, standard
/// errors and backward pruning as [`fit`] and [`fit_pruned`].
#[derive(Clone, Debug, PartialEq)]
pub struct ColumnFit {
    /// Indices of the columns kept (all of them without pruning), ascending.
    pub kept: Vec<usize>,
    /// Coefficients of the kept columns, in the columns' units.
    pub coefficients: Vec<f64>,
    /// Standard error of each kept coefficient.
    pub standard_errors: Vec<f64>,
    /// 2-norm condition number of the column-scaled kept matrix [-].
    pub condition_number: f64,
    /// Residual sum of squares [N^2].
    pub rss: f64,
    /// Labels of the columns removed by pruning, in removal order.
    pub pruned: Vec<String>,
}

/// Fit the columns of `a` (`n x m`, one row per sample) to `r` (length `n`), pruned with
/// tolerance `prune` when given (same rule as [`fit_pruned`]). `labels` (length `m`) name the
/// columns in errors and in [`ColumnFit::pruned`].
pub fn fit_columns(
    a: DMatrix<f64>,
    r: &[f64],
    labels: &[String],
    prune: Option<f64>,
) -> Result<ColumnFit, IdentifyError> {
    let (n, m) = (a.nrows(), a.ncols());
    if labels.len() != m || r.len() != n || m == 0 {
        return Err(IdentifyError(format!(
            "{n} x {m} regression matrix, {} labels, {} force samples",
            labels.len(),
            r.len()
        )));
    }
    if n <= m {
        return Err(IdentifyError(format!(
            "{n} samples cannot determine {m} coefficients (more samples than terms are needed)"
        )));
    }
    if let Some(k) = (0..n).find(|&k| !r[k].is_finite() || a.row(k).iter().any(|v| !v.is_finite()))
    {
        return Err(IdentifyError(format!("sample {} is not finite", k + 1)));
    }
    let p = build_matrix(a, r, labels)?;
    let mut cols: Vec<usize> = (0..m).collect();
    let mut pruned = Vec::new();
    if let Some(tol) = prune {
        if !(tol.is_finite() && tol >= 0.0) {
            return Err(IdentifyError(format!(
                "the pruning tolerance must be a non-negative number, got {}",
                Num(tol)
            )));
        }
        let names: Vec<String> = labels.to_vec();
        prune_columns(&p, &mut cols, n, tol, &names, &mut pruned)?;
    }
    let sub = solve_subset(&p, &cols, n)?;
    Ok(ColumnFit {
        coefficients: cols
            .iter()
            .zip(&sub.c)
            .map(|(&c, v)| v / p.scale[c])
            .collect(),
        standard_errors: cols
            .iter()
            .zip(&sub.se)
            .map(|(&c, v)| v / p.scale[c])
            .collect(),
        condition_number: sub.cond,
        rss: sub.rss,
        kept: cols,
        pruned,
    })
}

/// Backward elimination on `p` (module docs): removes columns from `cols` while the RSS stays
/// within `(1 + tol)^2` of the full model's, recording the removed names in `pruned`.
fn prune_columns(
    p: &Problem,
    cols: &mut Vec<usize>,
    n: usize,
    tol: f64,
    names: &[String],
    pruned: &mut Vec<String>,
) -> Result<(), IdentifyError> {
    let full = solve_subset(p, cols, n)?;
    let limit = full.rss * (1.0 + tol) * (1.0 + tol); // NRMSE bound as an RSS bound
    while cols.len() > 1 {
        let mut best: Option<(usize, f64)> = None;
        for drop in 0..cols.len() {
            let trial: Vec<usize> = cols
                .iter()
                .enumerate()
                .filter(|&(i, _)| i != drop)
                .map(|(_, &c)| c)
                .collect();
            if let Ok(s) = solve_subset(p, &trial, n) {
                if best.is_none_or(|(_, rss)| s.rss < rss) {
                    best = Some((drop, s.rss));
                }
            }
        }
        match best {
            Some((drop, rss)) if rss <= limit => {
                pruned.push(names[cols[drop]].clone());
                cols.remove(drop);
            }
            _ => break,
        }
    }
    Ok(())
}

/// Fit all `terms` to the force `r` [N] at the kinematics `surge`.
pub fn fit(surge: &[Surge], r: &[f64], terms: &[Term]) -> Result<Fit, IdentifyError> {
    let p = build(surge, r, terms)?;
    let cols: Vec<usize> = (0..terms.len()).collect();
    finish(surge, r, terms, &p, &cols, None, Vec::new())
}

/// Fit `terms` (powers of `x` only, e.g. `[[1, 0, 0], [3, 0, 0]]`) to a force-offset curve
/// `(x [m], R [N])`, such as the catenary's [`crate::physics::statics::StaticSystem::curve`]: the
/// "static" coefficients of docs/method.md, with `v = a = 0` at every point.
pub fn fit_curve(curve: &[(f64, f64)], terms: &[Term]) -> Result<Fit, IdentifyError> {
    let surge: Vec<Surge> = curve
        .iter()
        .map(|&(x, _)| Surge {
            x,
            ..Surge::default()
        })
        .collect();
    let r: Vec<f64> = curve.iter().map(|p| p.1).collect();
    fit(&surge, &r, terms)
}

fn finish(
    surge: &[Surge],
    r: &[f64],
    terms: &[Term],
    p: &Problem,
    cols: &[usize],
    prune_tolerance: Option<f64>,
    pruned: Vec<String>,
) -> Result<Fit, IdentifyError> {
    let sub = solve_subset(p, cols, surge.len())?;
    let kept: Vec<Term> = cols.iter().map(|&c| terms[c]).collect();
    let coefficients: Vec<f64> = cols
        .iter()
        .zip(&sub.c)
        .map(|(&col, c)| c / p.scale[col])
        .collect();
    let standard_errors = cols
        .iter()
        .zip(&sub.se)
        .map(|(&col, s)| s / p.scale[col])
        .collect();
    let basis = Basis::new(kept.clone()).map_err(|e| IdentifyError(e.0))?;
    let model: Vec<f64> = surge.iter().map(|&s| basis.dot(&coefficients, s)).collect();
    Ok(Fit {
        names: term_names(&kept),
        terms: kept,
        coefficients,
        report: FitReport {
            metrics: metrics(r, &model)?,
            condition_number: sub.cond,
            standard_errors,
            prune_tolerance,
            pruned,
        },
    })
}

/// Fit `terms`, then prune by backward elimination with tolerance `tol` (see the module
/// documentation): the NRMSE of the returned model is at most `(1 + tol)` times that of the
/// full model. Returns the pruned fit (its report lists the removed terms).
pub fn fit_pruned(
    surge: &[Surge],
    r: &[f64],
    terms: &[Term],
    tol: f64,
) -> Result<Fit, IdentifyError> {
    if !(tol.is_finite() && tol >= 0.0) {
        return Err(IdentifyError(format!(
            "the pruning tolerance must be a non-negative number, got {}",
            Num(tol)
        )));
    }
    let p = build(surge, r, terms)?;
    let n = surge.len();
    let mut cols: Vec<usize> = (0..terms.len()).collect();
    let names = term_names(terms);
    let mut pruned = Vec::new();
    prune_columns(&p, &mut cols, n, tol, &names, &mut pruned)?;
    finish(surge, r, terms, &p, &cols, Some(tol), pruned)
}
