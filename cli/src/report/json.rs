//! `results.json`: every number of the report's tables, for machines (schema in README,
//! "Report"). SI units throughout (N, m, s).

use super::residual::residual_bands;
use super::{CaseResult, ModelKind, Report, RunKind};
use mooring_fmu::identification::basis::{coefficient_unit, monomial};
use mooring_fmu::identification::fit::Fit;
use serde_json::{json, Map, Value};

fn coefficients(f: &Fit) -> Value {
    json!({
        "names": f.names,
        "terms": f.terms,
        "monomials": f.terms.iter().map(|&t| monomial(t)).collect::<Vec<_>>(),
        "units": f.terms.iter().map(|&t| coefficient_unit(t)).collect::<Vec<_>>(),
        "values": f.coefficients,
        "standard_errors": f.report.standard_errors,
        "condition_number": f.report.condition_number,
        "pruned": f.report.pruned,
        "fit": f.report.metrics,
    })
}

fn case(c: &CaseResult, dt: f64) -> Value {
    let m = &c.models;
    let mut signals = Map::new();
    for r in &c.runs {
        let models: Map<String, Value> = r
            .models
            .iter()
            .map(|(k, _, metrics)| (k.key().to_string(), json!(metrics)))
            .collect();
        let bands: Map<String, Value> = r
            .models
            .iter()
            .map(|(k, _, _)| (k.key().to_string(), json!(residual_bands(r, *k, dt))))
            .collect();
        let kind = match &r.kind {
            RunKind::Identification => "identification",
            RunKind::Prediction(k) => k.key(),
        };
        signals.insert(
            r.key.clone(),
            json!({
                "kind": kind,
                "label": r.label,
                "description": r.excitation.describe(),
                "signal": r.signal,
                "start": r.data.t.first(),
                "samples": r.data.t.len(),
                "models": models,
                "residual_bands": bands,
            }),
        );
    }
    json!({
        "system": c.case.system.name(),
        "drift_period": c.case.drift_period,
        "drift_amplitude": c.case.drift_amplitude,
        "offset_range": c.offset_range,
        "coefficients": {
            "order3": coefficients(&m.order3),
            "order5": coefficients(&m.order5),
            "pruned": coefficients(&m.pruned),
            "linear": coefficients(&m.linear),
            "static": coefficients(&m.static3),
            "static5": coefficients(&m.static5),
            "memory": {
                "names": m.memory.names,
                "terms": m.memory.terms,
                "values": m.memory.coefficients,
                "standard_errors": m.memory.fit.standard_errors,
                "condition_number": m.memory.fit.condition_number,
                "time_constants": m.memory.filters.time_constants,
                "identified_range": m.memory.identified_range,
                "fit": m.memory.fit.metrics,
            },
        },
        "signals": signals,
    })
}

/// The whole document.
pub fn results(report: &Report) -> Value {
    let s = &report.settings;
    let systems: Map<String, Value> = report
        .systems
        .iter()
        .map(|y| {
            (
                y.system.name().to_string(),
                json!({
                    "anchor_distance": y.anchor_distance,
                    "pretension": y.pretension,
                    "pretension_ratio": y.pretension_ratio,
                    "stiffness": y.stiffness,
                    "time_step": report.time_steps[&y.system],
                }),
            )
        })
        .collect();
    let cases: Map<String, Value> = report
        .cases
        .iter()
        .map(|c| (c.case.code.clone(), case(c, s.output_dt)))
        .collect();
    json!({
        "format": "mooring-fmu/report",
        "version": 1,
        "settings": {
            "quick": s.quick,
            "ramp": s.ramp,
            "multisine_record": s.multisine_record,
            "sine_record": s.sine_record,
            "output_dt": s.output_dt,
            "segments": s.segments,
            "multisine_peak": s.multisine_peak,
            "prune_tolerance": s.prune_tolerance,
        },
        "models": ModelKind::ALL.iter().map(|m| m.key()).collect::<Vec<_>>(),
        "simulations": report.simulations,
        "compute_seconds": report.compute_seconds,
        "systems": systems,
        "cases": cases,
    })
}
