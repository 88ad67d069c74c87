//! Identification of the equivalent-force coefficients by linear least squares, and the fit
//! metrics shared by `identify`, `predict` and the reports.
//!
//! Method (method.md "Identification"):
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
use crate::identification::signal::Signal;
use crate::io::config::SystemConfig;
use crate::io::number::Num;
use crate::model::{ForceModel, ModelError, Surge};
use crate::physics::lumped::{simulate, Record};
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::path::Path;

/// Why an identification could not be done.
#[derive(Clone, Debug, PartialEq)]
pub struct IdentifyError(pub String);

impl fmt::Display for IdentifyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for IdentifyError {}

/// Comparison of a model's force history with a reference one (both in N, same samples).
/// Standard deviations are population values (divide by `n`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    /// Number of samples compared.
    pub samples: usize,
    /// Standard deviation of the reference `R` [N].
    pub std_reference: f64,
    /// Standard deviation of the model `R` [N].
    pub std_model: f64,
    /// `(std_model - std_reference) / std_reference` [-].
    pub relative_std_error: f64,
    /// `max |R|` of the reference [N].
    pub peak_reference: f64,
    /// `max |R|` of the model [N].
    pub peak_model: f64,
    /// `(peak_model - peak_reference) / peak_reference` [-] (phase not considered).
    pub relative_peak_error: f64,
    /// RMS of `R_model - R_reference` [N].
    pub rms_error: f64,
    /// `rms_error / std_reference` [-].
    pub nrmse: f64,
    /// Coefficient of determination `1 - SSE / SST` [-].
    pub r_squared: f64,
}

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

fn std_dev(x: &[f64]) -> f64 {
    let m = mean(x);
    (x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / x.len() as f64).sqrt()
}

fn peak(x: &[f64]) -> f64 {
    x.iter().fold(0.0, |p, v| p.max(v.abs()))
}

/// The metrics of `model` against `reference` (same length, at least 2 samples).
pub fn metrics(reference: &[f64], model: &[f64]) -> Result<Metrics, IdentifyError> {
    if reference.len() != model.len() {
        return Err(IdentifyError(format!(
            "{} reference samples but {} model samples",
            reference.len(),
            model.len()
        )));
    }
    if reference.len() < 2 {
        return Err(IdentifyError("at least 2 samples are needed".into()));
    }
    let n = reference.len() as f64;
    let std_reference = std_dev(reference);
    let std_model = std_dev(model);
    let peak_reference = peak(reference);
    let peak_model = peak(model);
    let sse: f64 = reference
        .iter()
        .zip(model)
        .map(|(r, m)| (m - r) * (m - r))
        .sum();
    let rms_error = (sse / n).sqrt();
    Ok(Metrics {
        samples: reference.len(),
        std_reference,
        std_model,
        relative_std_error: (std_model - std_reference) / std_reference,
        peak_reference,
        peak_model,
        relative_peak_error: (peak_model - peak_reference) / peak_reference,
        rms_error,
        nrmse: rms_error / std_reference,
        r_squared: 1.0 - sse / (n * std_reference * std_reference),
    })
}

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
    let mut scale = Vec::with_capacity(m);
    for c in 0..m {
        let rms = (a.column(c).iter().map(|v| v * v).sum::<f64>() / n as f64).sqrt();
        if !(rms.is_finite() && rms > 0.0) {
            return Err(IdentifyError(format!(
                "the column of {} ({}) is {} over the record: the motion does not excite it",
                term_names(terms)[c],
                monomial(terms[c]),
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

/// Fit all `terms` to the force `r` [N] at the kinematics `surge`.
pub fn fit(surge: &[Surge], r: &[f64], terms: &[Term]) -> Result<Fit, IdentifyError> {
    let p = build(surge, r, terms)?;
    let cols: Vec<usize> = (0..terms.len()).collect();
    finish(surge, r, terms, &p, &cols, None, Vec::new())
}

/// Fit `terms` (powers of `x` only, e.g. `[[1, 0, 0], [3, 0, 0]]`) to a force-offset curve
/// `(x [m], R [N])`, such as the catenary's [`crate::physics::statics::StaticSystem::curve`]: the
/// "static" coefficients of method.md, with `v = a = 0` at every point.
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
    let full = solve_subset(&p, &cols, n)?;
    let limit = full.rss * (1.0 + tol) * (1.0 + tol); // NRMSE bound as an RSS bound
    let names = term_names(terms);
    let mut pruned = Vec::new();
    while cols.len() > 1 {
        let mut best: Option<(usize, f64)> = None;
        for drop in 0..cols.len() {
            let trial: Vec<usize> = cols
                .iter()
                .enumerate()
                .filter(|&(i, _)| i != drop)
                .map(|(_, &c)| c)
                .collect();
            if let Ok(s) = solve_subset(&p, &trial, n) {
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
    finish(surge, r, terms, &p, &cols, Some(tol), pruned)
}

/// A record of fairlead kinematics and reaction.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Dataset {
    /// Time [s].
    pub t: Vec<f64>,
    /// Kinematics at each time.
    pub surge: Vec<Surge>,
    /// Reaction `R` [N] (positive restoring).
    pub r: Vec<f64>,
}

impl Dataset {
    /// The samples with `t >= t0` [s] (drops a ramp-in or start-up transient).
    pub fn after(&self, t0: f64) -> Dataset {
        let k = self.t.partition_point(|&t| t < t0);
        Dataset {
            t: self.t[k..].to_vec(),
            surge: self.surge[k..].to_vec(),
            r: self.r[k..].to_vec(),
        }
    }

    /// The samples with `t0 <= t < t1` [s].
    pub fn window(&self, t0: f64, t1: f64) -> Dataset {
        let a = self.t.partition_point(|&t| t < t0);
        let b = self.t.partition_point(|&t| t < t1).max(a);
        Dataset {
            t: self.t[a..b].to_vec(),
            surge: self.surge[a..b].to_vec(),
            r: self.r[a..b].to_vec(),
        }
    }

    /// Parse a CSV with header `t,x,v,a,R` (columns in any order, more columns ignored;
    /// SI units). `origin` names the file in errors.
    pub fn from_csv_str(text: &str, origin: &str) -> Result<Dataset, IdentifyError> {
        let err = |line: usize, msg: String| IdentifyError(format!("{origin}: line {line}: {msg}"));
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty());
        let (_, header) = lines
            .next()
            .ok_or_else(|| IdentifyError(format!("{origin}: the file is empty")))?;
        let cols: Vec<&str> = header.split(',').map(str::trim).collect();
        let find = |name: &str| {
            cols.iter().position(|c| *c == name).ok_or_else(|| {
                err(
                    1,
                    format!(
                        "the header must name the columns t,x,v,a,R; `{name}` is missing \
                         (header: `{header}`)"
                    ),
                )
            })
        };
        let idx = [find("t")?, find("x")?, find("v")?, find("a")?, find("R")?];
        let mut d = Dataset::default();
        for (ln, line) in lines {
            let f: Vec<&str> = line.split(',').map(str::trim).collect();
            let mut vals = [0.0; 5];
            for (q, &i) in idx.iter().enumerate() {
                let s = f.get(i).ok_or_else(|| {
                    err(
                        ln + 1,
                        format!("expected {} fields, got {}", cols.len(), f.len()),
                    )
                })?;
                vals[q] = s
                    .parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| {
                        err(
                            ln + 1,
                            format!("`{s}` in column `{}` is not a finite number", cols[i]),
                        )
                    })?;
            }
            if let Some(&last) = d.t.last() {
                if vals[0] <= last {
                    return Err(err(
                        ln + 1,
                        format!("time {} does not increase (previous {last})", vals[0]),
                    ));
                }
            }
            d.t.push(vals[0]);
            d.surge.push(Surge {
                x: vals[1],
                v: vals[2],
                a: vals[3],
            });
            d.r.push(vals[4]);
        }
        if d.t.len() < 2 {
            return Err(IdentifyError(format!("{origin}: fewer than 2 data rows")));
        }
        Ok(d)
    }

    /// Read a `t,x,v,a,R` CSV file.
    pub fn read_csv(path: &Path) -> Result<Dataset, IdentifyError> {
        let text = crate::io::textfile::read(path)
            .map_err(|e| IdentifyError(format!("{}: cannot read the file: {e}", path.display())))?;
        Dataset::from_csv_str(&text, &path.display().to_string())
    }
}

/// How the identification record is produced from the lumped-mass model: the motion, the
/// sample interval and the fitted window.
#[derive(Clone, Debug, PartialEq)]
pub struct Setup {
    /// The imposed fairlead motion.
    pub signal: Signal,
    /// Sample interval of the record [s].
    pub output_dt: f64,
    /// First fitted time [s] (the samples before it, the ramp-in, are dropped).
    pub fit_start: f64,
    /// End of the fitted window [s] (exclusive); also the simulated duration.
    pub fit_end: f64,
}

/// Default sample interval of the identification record [s]: 16 samples per period of the
/// highest multisine frequency (0.25 Hz), 16000 samples in the 800 s window.
pub const DEFAULT_OUTPUT_DT: f64 = 0.05;

impl Setup {
    /// The window `[ramp, ramp + P)` with `P` the multisine period (800 s for method.md's
    /// multisine): exactly one period after the ramp-in, so the record is periodic and the
    /// periodogram has no leakage. Without a multisine, `P = record` [s].
    pub fn new(signal: Signal, output_dt: f64, record: f64) -> Setup {
        let fit_start = signal.ramp;
        let fit_end = fit_start + signal.multisine_period().unwrap_or(record);
        Setup {
            signal,
            output_dt,
            fit_start,
            fit_end,
        }
    }
}

impl Dataset {
    /// The samples of a lumped-mass record.
    pub fn from_record(rec: &Record) -> Dataset {
        Dataset {
            t: rec.t.clone(),
            surge: (0..rec.t.len())
                .map(|k| Surge {
                    x: rec.x[k],
                    v: rec.v[k],
                    a: rec.a[k],
                })
                .collect(),
            r: rec.r.clone(),
        }
    }

    /// CSV `t,x,v,a,R` (readable by [`Dataset::from_csv_str`]).
    pub fn to_csv_string(&self) -> String {
        let mut s = String::from("t,x,v,a,R\n");
        for k in 0..self.t.len() {
            let q = self.surge[k];
            s.push_str(&format!(
                "{},{},{},{},{}\n",
                self.t[k], q.x, q.v, q.a, self.r[k]
            ));
        }
        s
    }
}

/// Simulate the lumped-mass model of `cfg` under `setup` (from rest, [`simulate`]) and return
/// the whole record (ramp-in included).
pub fn simulate_setup(
    cfg: &SystemConfig,
    setup: &Setup,
    progress: &dyn Fn(f64),
) -> Result<Dataset, IdentifyError> {
    setup.signal.validate().map_err(IdentifyError)?;
    let signal = &setup.signal;
    let rec = simulate(
        cfg,
        &|t| signal.eval(t),
        setup.fit_end,
        setup.output_dt,
        progress,
    )
    .map_err(|e| IdentifyError(format!("lumped-mass simulation of `{}`: {e}", cfg.name)))?;
    Ok(Dataset::from_record(&rec))
}

/// Simulate and fit: the identification of method.md. `prune` as in [`fit_pruned`].
/// Returns the fit and the whole simulated record.
pub fn identify_system(
    cfg: &SystemConfig,
    setup: &Setup,
    terms: &[Term],
    prune: Option<f64>,
    progress: &dyn Fn(f64),
) -> Result<(Fit, Dataset), IdentifyError> {
    let all = simulate_setup(cfg, setup, progress)?;
    let w = all.window(setup.fit_start, setup.fit_end);
    let f = match prune {
        None => fit(&w.surge, &w.r, terms)?,
        Some(tol) => fit_pruned(&w.surge, &w.r, terms, tol)?,
    };
    Ok((f, all))
}

/// Drive `model` through sampled kinematics as a host does (and as `mooring simulate` does):
/// `initialize(samples[0])`; then for each sample `R_i = reaction(samples[i])` and
/// `advance(samples[i], t[i+1] - t[i])` (constant-acceleration extrapolation inside the
/// interval). Returns `R_i` [N]. `progress(fraction)` is called now and then.
pub fn run_samples(
    model: &mut dyn ForceModel,
    t: &[f64],
    samples: &[Surge],
    progress: &dyn Fn(f64),
) -> Result<Vec<f64>, ModelError> {
    let n = samples.len();
    if t.len() != n || n == 0 {
        return Err(ModelError::InvalidInput(format!(
            "{} times but {n} samples",
            t.len()
        )));
    }
    model.initialize(samples[0])?;
    let every = (n / 200).max(1);
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        out.push(model.reaction(samples[i])?.newtons());
        if i + 1 < n {
            model.advance(samples[i], t[i + 1] - t[i])?;
        }
        if i % every == 0 {
            progress((i + 1) as f64 / n as f64);
        }
    }
    progress(1.0);
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn metrics_of_identical_and_scaled() {
        let r: Vec<f64> = (0..100)
            .map(|k| (2.0 * std::f64::consts::PI * k as f64 / 100.0).sin() * 1e5)
            .collect();
        let m = metrics(&r, &r).unwrap();
        assert_eq!(m.nrmse, 0.0);
        assert_eq!(m.r_squared, 1.0);
        let half: Vec<f64> = r.iter().map(|v| v * 0.5).collect();
        let m = metrics(&r, &half).unwrap();
        assert!((m.relative_std_error + 0.5).abs() < 1e-12);
        assert!((m.relative_peak_error + 0.5).abs() < 1e-12);
        assert!((m.nrmse - 0.5).abs() < 1e-12);
    }

    #[test]
    fn csv_errors_name_file_and_line() {
        let e = Dataset::from_csv_str("t,x,v,a\n0,0,0,0\n", "run.csv").unwrap_err();
        assert!(e.0.contains("run.csv") && e.0.contains("`R`"), "{e}");
        let e = Dataset::from_csv_str("t,x,v,a,R\n0,0,0,0,1\n1,0,zz,0,1\n", "run.csv").unwrap_err();
        assert!(e.0.contains("line 3") && e.0.contains("zz"), "{e}");
        let d = Dataset::from_csv_str("R,t,x,v,a\n5,0,1,2,3\n6,1,1,2,3\n", "ok.csv").unwrap();
        assert_eq!(d.r, vec![5.0, 6.0]);
        assert_eq!(d.surge[0].a, 3.0);
    }
}
