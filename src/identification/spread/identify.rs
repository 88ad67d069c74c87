//! Identification of one line's model ([`super::line_model`]) from its canonical one-line
//! system ([`super::lines`]):
//!
//! 1. the lumped-mass line driven at its fairlead ([`super::record::simulate_motion`]) by an
//!    in-line slow drift plus a Schroeder multisine (`x` of the canonical system) and a
//!    transverse Schroeder multisine (`y`) on a disjoint frequency set ([`LineSetup`]), the
//!    line's force recorded and split in the line's frame ([`super::frame`]);
//! 2. the in-line record `(x, u, a_u, R)` fitted by the memory model's identification
//!    ([`identify_memory_record`]: exact quasi-static part tabulated over the identified
//!    offsets plus margin, time constants chosen on the held-out end of the window with the
//!    parsimony of [`INLINE_TAU_TOLERANCE`], linear least squares), with the default terms and
//!    the filter products ([`crate::identification::memory::terms::filter_product_terms`]);
//! 3. the transverse record `(x, w, a_w, T)` fitted by the same identification without static
//!    part, with the odd terms of [`transverse_terms`];
//! 4. the vertical force tabulated over the same offsets ([`Quantity::Vertical`]), and the
//!    vertical remainder `V - V_qs(x)` fitted over the in-line variables with the in-line
//!    model's terms and time constants (its filter states are the in-line ones); the table
//!    alone and the table plus the remainder are compared with the recorded force.

use crate::identification::memory::identify::{identify_memory_record, MemoryFit, MemoryOptions};
use crate::identification::memory::quasistatic::{Quantity, QuasiStatic};
use crate::identification::metrics::{metrics, Metrics};
use crate::identification::pipeline::{
    DEFAULT_DRIFT_AMPLITUDE, DEFAULT_DRIFT_PERIOD, DEFAULT_MULTISINE_PEAK, DEFAULT_OUTPUT_DT,
    DEFAULT_RAMP,
};
use crate::identification::quality::check_strains;
use crate::identification::signal::{Component, Multisine, Signal};
use crate::identification::spread::frame::LineFrame;
use crate::identification::spread::line_model::{transverse_terms, LineModel};
use crate::identification::spread::lines::LineClass;
use crate::identification::spread::record::{simulate_motion, PlanarSignal};
use crate::identification::IdentifyError;
use crate::io::dataset::Dataset;
use crate::model::host::run_samples;
use crate::model::Surge;
use crate::physics::kinematics::BodyPoint;
use crate::physics::vector::Vec3;
use serde::{Deserialize, Serialize};

/// Default in-line slow drift: period [s] and amplitude [m] (the vessel-level
/// identification's).
pub const DEFAULT_DRIFT: (f64, f64) = (DEFAULT_DRIFT_PERIOD, DEFAULT_DRIFT_AMPLITUDE);
/// Default peak of the in-line and of the transverse multisine [m] (the vessel-level
/// identification's).
pub const DEFAULT_PEAK: f64 = DEFAULT_MULTISINE_PEAK;
/// Frequency spacing of each multisine [Hz]: in-line on `0.05 + k 0.0025`, transverse on
/// `0.05125 + k 0.0025` (disjoint, interleaved), so their sum repeats every 800 s.
pub const LINE_DF: f64 = 0.0025;
/// Ramp-in [s] (the vessel-level identification's).
pub const LINE_RAMP: f64 = DEFAULT_RAMP;
/// Sample interval [s] (the vessel-level identification's).
pub const LINE_DT: f64 = DEFAULT_OUTPUT_DT;
/// Length of the fitted window after the ramp [s] (one period of the pair of multisines).
pub const LINE_WINDOW: f64 = 800.0;

/// The in-line fit's time-constant choice ([`MemoryOptions::tau_tolerance`]): the shortest
/// memory among the candidate sets within 2 % of the best held-out NRMSE. The in-line terms
/// multiply the filter states (the filter products), and a long time constant makes its
/// state follow the slow drift's velocity, which the products then extrapolate: on spread8
/// the best-scoring set (often `1.5, 10 s`, within 1 % of sets of `0.3-1.5 s`) gave the
/// composed `Mz` 34-66 % NRMSE where the short sets give 21-31 % (docs/validation.md, "The
/// experiment of the line identification"). The transverse fit has no products and keeps the
/// best-scoring set (turret3's transverse force needs its 10 s).
pub const INLINE_TAU_TOLERANCE: f64 = 0.02;

/// The identification experiment of one line.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LineSetup {
    /// The fairlead motion of the canonical system (`x` in-line, `y` transverse).
    pub motion: PlanarSignal,
    /// Sample interval [s].
    pub output_dt: f64,
    /// First fitted time [s].
    pub fit_start: f64,
    /// End of the fitted window (exclusive), also the simulated duration [s].
    pub fit_end: f64,
}

/// A multisine of `harmonics` harmonics from `f0` every [`LINE_DF`] Hz with peak `peak` [m].
fn multisine(f0: f64, harmonics: usize, peak: f64) -> Multisine {
    let unit = Multisine {
        harmonics,
        f0,
        df: LINE_DF,
        amplitude: 1.0,
    };
    Multisine {
        amplitude: peak / unit.unit_peak(),
        ..unit
    }
}

impl LineSetup {
    /// The experiment with drift `(period, amplitude)`, multisine peaks `peak_inline`,
    /// `peak_transverse` [m], window `window` [s] after the ramp (module docs).
    pub fn new(drift: (f64, f64), peak_inline: f64, peak_transverse: f64, window: f64) -> Self {
        let inline = Signal {
            components: vec![
                Component::Sine {
                    period: drift.0,
                    amplitude: drift.1,
                    phase: 0.0,
                },
                Component::Multisine(multisine(0.05, 81, peak_inline)),
            ],
            ramp: LINE_RAMP,
        };
        let transverse = Signal {
            components: vec![Component::Multisine(multisine(
                0.05 + LINE_DF / 2.0,
                80,
                peak_transverse,
            ))],
            ramp: LINE_RAMP,
        };
        LineSetup {
            motion: PlanarSignal {
                x: Some(inline),
                y: Some(transverse),
                psi: None,
            },
            output_dt: LINE_DT,
            fit_start: LINE_RAMP,
            fit_end: LINE_RAMP + window,
        }
    }

    /// The experiment of the options of `mooring identify --per-line` and `fmu-build`: the
    /// in-line drift `(period [s], amplitude [m])`, the peak of both multisines [m], the ramp
    /// and the sample interval [s], each checked (a message naming the option otherwise).
    pub fn checked(
        drift: (f64, f64),
        peak: f64,
        ramp: f64,
        output_dt: f64,
    ) -> Result<LineSetup, String> {
        let (period, amplitude) = drift;
        if !(period.is_finite() && period > 0.0) {
            return Err(format!(
                "--drift-period must be a positive number of seconds, got {period}"
            ));
        }
        if !(amplitude.is_finite() && amplitude >= 0.0) {
            return Err(format!(
                "--drift-amplitude must be a non-negative number of metres, got {amplitude}"
            ));
        }
        if !(peak.is_finite() && peak > 0.0) {
            return Err(format!(
                "--multisine-peak must be a positive number of metres, got {peak}"
            ));
        }
        if !(ramp.is_finite() && ramp >= 0.0) {
            return Err(format!(
                "--ramp must be a non-negative number of seconds, got {ramp}"
            ));
        }
        if !(output_dt.is_finite() && output_dt > 0.0) {
            return Err(format!(
                "--output-dt must be a positive number of seconds, got {output_dt}"
            ));
        }
        Ok(LineSetup::new(drift, peak, peak, LINE_WINDOW)
            .with_ramp(ramp)
            .with_output_dt(output_dt))
    }

    /// The same experiment ramped in over `ramp` [s] instead of [`LINE_RAMP`]: the fitted
    /// window starts after the new ramp and keeps its length.
    pub fn with_ramp(mut self, ramp: f64) -> Self {
        let window = self.fit_end - self.fit_start;
        for s in [&mut self.motion.x, &mut self.motion.y]
            .into_iter()
            .flatten()
        {
            s.ramp = ramp;
        }
        self.fit_start = ramp;
        self.fit_end = ramp + window;
        self
    }

    /// The same experiment sampled every `dt` [s] instead of [`LINE_DT`].
    pub fn with_output_dt(mut self, dt: f64) -> Self {
        self.output_dt = dt;
        self
    }
}

impl Default for LineSetup {
    fn default() -> Self {
        LineSetup::new(DEFAULT_DRIFT, DEFAULT_PEAK, DEFAULT_PEAK, LINE_WINDOW)
    }
}

/// The line-frame record of a canonical line.
#[derive(Clone, Debug, PartialEq)]
pub struct LineRecord {
    /// In-line `(t, x, u, a_u, R)`.
    pub inline: Dataset,
    /// Transverse `(t, x, w, a_w, T)`.
    pub transverse: Dataset,
    /// Vertical force `V` [N] at each sample.
    pub vertical: Vec<f64>,
}

/// An identified line.
#[derive(Clone, Debug)]
pub struct LineFit {
    /// The model.
    pub model: LineModel,
    /// The in-line memory fit.
    pub inline: MemoryFit,
    /// The transverse fit.
    pub transverse: MemoryFit,
    /// The vertical table against the recorded vertical force on the window.
    pub vertical: Metrics,
    /// The vertical remainder's fit (to `V - V_qs`).
    pub vertical_remainder: MemoryFit,
    /// The table plus the remainder against the recorded vertical force on the window.
    pub vertical_model: Metrics,
}

fn err<E: std::fmt::Display>(e: E) -> IdentifyError {
    IdentifyError(e.to_string())
}

/// Simulate the canonical line of `class` under `setup` and split its force; a record in
/// which the line strains beyond the identification's limit is refused
/// ([`check_strains`]).
pub fn line_record(
    class: &LineClass,
    setup: &LineSetup,
    progress: &dyn Fn(f64),
) -> Result<LineRecord, IdentifyError> {
    let cfg = &class.canonical;
    let rec = simulate_motion(cfg, &setup.motion, setup.fit_end, setup.output_dt, progress)
        .map_err(|e| IdentifyError(format!("lumped-mass run of `{}`: {e}", cfg.name)))?;
    let names: Vec<String> = cfg.lines.iter().map(|l| l.name.clone()).collect();
    check_strains(
        &format!("the identification record of `{}`", cfg.name),
        &names,
        &rec.peak_strains,
    )?;
    let body = BodyPoint(Vec3::from(cfg.lines[0].fairlead));
    let anchor = cfg.lines[0].anchor;
    let mut out = LineRecord {
        inline: Dataset {
            t: rec.t.clone(),
            surge: Vec::with_capacity(rec.t.len()),
            r: Vec::with_capacity(rec.t.len()),
        },
        transverse: Dataset {
            t: rec.t.clone(),
            surge: Vec::with_capacity(rec.t.len()),
            r: Vec::with_capacity(rec.t.len()),
        },
        vertical: Vec::with_capacity(rec.t.len()),
    };
    for (m, l) in rec.motion.iter().zip(&rec.loads) {
        let k = m.rigid_map(Vec3::zeros()).point(body);
        let f = LineFrame::new(anchor, class.span, &k)
            .ok_or_else(|| IdentifyError("the fairlead passed over the anchor".into()))?;
        let (r, t, v) = f.split(Vec3::new(l.fx, l.fy, l.fz));
        out.inline.surge.push(Surge {
            x: f.x,
            v: f.u,
            a: f.au,
        });
        out.inline.r.push(r);
        out.transverse.surge.push(Surge {
            x: f.x,
            v: f.w,
            a: f.aw,
        });
        out.transverse.r.push(t);
        out.vertical.push(v);
    }
    Ok(out)
}

/// Fit a line's model to its record on `[fit_start, fit_end)` (module docs); `options` are
/// the memory identification's choices for both fits (the in-line one with the filter
/// products and, unless `options` sets one, the tolerance [`INLINE_TAU_TOLERANCE`]; the
/// transverse one has no static part, no even terms, the terms of [`transverse_terms`] and
/// the best-scoring time constants).
pub fn fit_line(
    class: &LineClass,
    rec: &LineRecord,
    fit_start: f64,
    fit_end: f64,
    options: &MemoryOptions,
) -> Result<LineFit, IdentifyError> {
    let cfg = &class.canonical;
    let inline_opts = MemoryOptions {
        statics: true,
        products: true,
        tau_tolerance: options.tau_tolerance.or(Some(INLINE_TAU_TOLERANCE)),
        ..options.clone()
    };
    let inline = identify_memory_record(Some(cfg), &rec.inline, fit_start, fit_end, &inline_opts)
        .map_err(|e| IdentifyError(format!("in-line fit: {e}")))?;
    let transverse_opts = MemoryOptions {
        statics: false,
        even: Some(false),
        terms: Some(transverse_terms(options.filters)),
        // The best-scoring set ([`INLINE_TAU_TOLERANCE`]'s docs).
        tau_tolerance: None,
        ..options.clone()
    };
    let transverse =
        identify_memory_record(None, &rec.transverse, fit_start, fit_end, &transverse_opts)
            .map_err(|e| IdentifyError(format!("transverse fit: {e}")))?;
    let (lo, hi) = inline.range[0];
    let vertical = QuasiStatic::build_quantity(cfg, Quantity::Vertical, lo, hi).map_err(err)?;
    let table: Vec<f64> = rec
        .inline
        .surge
        .iter()
        .map(|s| vertical.eval(s.x))
        .collect::<Result<_, _>>()
        .map_err(err)?;
    // The vertical remainder: the in-line record's variables against V - V_qs, with the
    // in-line model's terms (even ones as there) and its chosen time constants only.
    let vertical_record = Dataset {
        t: rec.inline.t.clone(),
        surge: rec.inline.surge.clone(),
        r: rec
            .vertical
            .iter()
            .zip(&table)
            .map(|(v, q)| v - q)
            .collect(),
    };
    let taus = inline.model.filters().taus().to_vec();
    let vertical_opts = MemoryOptions {
        statics: false,
        even: Some(inline.even),
        products: true,
        filters: taus.len(),
        tau_grid: taus,
        ..options.clone()
    };
    let vertical_remainder =
        identify_memory_record(None, &vertical_record, fit_start, fit_end, &vertical_opts)
            .map_err(|e| IdentifyError(format!("vertical fit: {e}")))?;
    let w0 = rec.inline.t.partition_point(|&t| t < fit_start);
    let w1 = rec.inline.t.partition_point(|&t| t < fit_end);
    let vertical_metrics = metrics(&rec.vertical[w0..w1], &table[w0..w1])?;
    // The remainder as a host runs it (its filters from the record's start), plus the table.
    let mut run = vertical_remainder.model.clone();
    let remainder =
        run_samples(&mut run, &rec.inline.t, &rec.inline.surge, &|_| {}).map_err(err)?;
    let modelled: Vec<f64> = (w0..w1).map(|k| table[k] + remainder[k]).collect();
    let vertical_model = metrics(&rec.vertical[w0..w1], &modelled)?;
    let model = LineModel::new(
        class.span,
        inline.model.clone(),
        transverse.model.clone(),
        vertical,
        Some(vertical_remainder.model.clone()),
    )
    .map_err(err)?;
    Ok(LineFit {
        model,
        inline,
        transverse,
        vertical: vertical_metrics,
        vertical_remainder,
        vertical_model,
    })
}

/// Simulate and fit one line.
pub fn identify_line(
    class: &LineClass,
    setup: &LineSetup,
    options: &MemoryOptions,
    progress: &dyn Fn(f64),
) -> Result<LineFit, IdentifyError> {
    let rec = line_record(class, setup, progress)?;
    fit_line(class, &rec, setup.fit_start, setup.fit_end, options)
}
