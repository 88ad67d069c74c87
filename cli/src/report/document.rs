//! The report's text: built once as blocks, rendered as markdown and as a self-contained
//! HTML page (figures as `<img>` with paths relative to the page).

use super::figures::Figures;
use super::residual::{residual_bands, wave_band_bottom, wave_band_top};
use super::{CaseResult, ModelKind, Report, Run, RunKind};
use mooring_fmu::identification::basis::{coefficient_unit, monomial, ORDER3};
use mooring_fmu::identification::fit::Fit;
use std::fmt::Write;
use std::path::Path;

/// A piece of the document.
enum Block {
    Heading(u8, String),
    Paragraph(String),
    Table {
        header: Vec<String>,
        rows: Vec<Vec<String>>,
    },
    Image {
        path: String,
        alt: String,
    },
}

/// The document: a list of blocks.
pub struct Document {
    blocks: Vec<Block>,
}

fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

impl Document {
    /// GitHub-flavoured markdown.
    pub fn markdown(&self) -> String {
        let mut s = String::new();
        for b in &self.blocks {
            match b {
                Block::Heading(level, text) => {
                    let _ = writeln!(s, "{} {text}\n", "#".repeat(*level as usize));
                }
                Block::Paragraph(text) => {
                    let _ = writeln!(s, "{text}\n");
                }
                Block::Table { header, rows } => {
                    let _ = writeln!(s, "| {} |", header.join(" | "));
                    let _ = writeln!(
                        s,
                        "|{}|",
                        header.iter().map(|_| "---").collect::<Vec<_>>().join("|")
                    );
                    for r in rows {
                        let _ = writeln!(s, "| {} |", r.join(" | "));
                    }
                    s.push('\n');
                }
                Block::Image { path, alt } => {
                    let _ = writeln!(s, "![{alt}]({path})\n");
                }
            }
        }
        s
    }

    /// A self-contained HTML page (inline CSS; images by relative path).
    pub fn html(&self, title: &str) -> String {
        let mut s = format!(
            "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
             <title>{}</title>\n<style>\n\
             body {{ font-family: sans-serif; max-width: 1180px; margin: 2em auto; \
             padding: 0 1em; color: #222; }}\n\
             table {{ border-collapse: collapse; margin: 1em 0; font-size: 0.9em; }}\n\
             th, td {{ border: 1px solid #bbb; padding: 0.25em 0.6em; text-align: right; }}\n\
             th {{ background: #eee; }}\n\
             td:first-child, th:first-child {{ text-align: left; }}\n\
             img {{ max-width: 100%; display: block; margin: 0.5em 0; }}\n\
             </style>\n</head>\n<body>\n",
            html_escape(title)
        );
        for b in &self.blocks {
            match b {
                Block::Heading(level, text) => {
                    let _ = writeln!(s, "<h{level}>{}</h{level}>", html_escape(text));
                }
                Block::Paragraph(text) => {
                    let _ = writeln!(s, "<p>{}</p>", html_escape(text));
                }
                Block::Table { header, rows } => {
                    s.push_str("<table>\n<tr>");
                    for h in header {
                        let _ = write!(s, "<th>{}</th>", html_escape(h));
                    }
                    s.push_str("</tr>\n");
                    for r in rows {
                        s.push_str("<tr>");
                        for c in r {
                            let _ = write!(s, "<td>{}</td>", html_escape(c));
                        }
                        s.push_str("</tr>\n");
                    }
                    s.push_str("</table>\n");
                }
                Block::Image { path, alt } => {
                    let _ = writeln!(
                        s,
                        "<img src=\"{}\" alt=\"{}\" loading=\"lazy\">",
                        html_escape(path),
                        html_escape(alt)
                    );
                }
            }
        }
        s.push_str("</body>\n</html>\n");
        s
    }
}

fn pct(v: f64) -> String {
    format!("{:+.1}", 100.0 * v)
}

fn pct_abs(v: f64) -> String {
    format!("{:.1}", 100.0 * v)
}

fn kn(v: f64) -> String {
    format!("{:.1}", v / 1e3)
}

fn sci(v: f64) -> String {
    format!("{v:.4e}")
}

fn image(path: &Path, alt: String) -> Block {
    Block::Image {
        // Forward slashes on every platform: the path is a URL.
        path: path
            .components()
            .map(|c| c.as_os_str().to_string_lossy().into_owned())
            .collect::<Vec<_>>()
            .join("/"),
        alt,
    }
}

/// The value of `term` in `fit`, formatted, or a dash when the fit lacks the term.
fn coef_cell(fit: &Fit, term: [u8; 3]) -> String {
    fit.terms
        .iter()
        .position(|&t| t == term)
        .map(|i| sci(fit.coefficients[i]))
        .unwrap_or_else(|| "-".into())
}

fn signal_label(r: &Run) -> String {
    match &r.kind {
        RunKind::Identification => format!("identification ({})", r.excitation.describe()),
        RunKind::Prediction(_) => format!("{} ({})", r.label, r.excitation.describe()),
    }
}

/// Rows of the headline table: every run, order-3 errors and the baselines' NRMSE.
fn headline(report: &Report) -> Block {
    let header = [
        "case",
        "signal",
        "kind",
        "std R ref [kN]",
        "order 3 std err [%]",
        "order 3 peak err [%]",
        "order 3 NRMSE [%]",
        "quasi-static NRMSE [%]",
        "linear NRMSE [%]",
        "memory std err [%]",
        "memory NRMSE [%]",
    ];
    let mut rows = Vec::new();
    for c in &report.cases {
        for r in &c.runs {
            let m = r.metrics(ModelKind::Order3);
            let kind = match &r.kind {
                RunKind::Identification => "identification".to_string(),
                RunKind::Prediction(k) => k.key().to_string(),
            };
            rows.push(vec![
                c.case.code.clone(),
                signal_label(r),
                kind,
                kn(m.std_reference),
                pct(m.relative_std_error),
                pct(m.relative_peak_error),
                pct_abs(m.nrmse),
                pct_abs(r.metrics(ModelKind::Static).nrmse),
                pct_abs(r.metrics(ModelKind::Linear).nrmse),
                pct(r.metrics(ModelKind::Memory).relative_std_error),
                pct_abs(r.metrics(ModelKind::Memory).nrmse),
            ]);
        }
    }
    Block::Table {
        header: header.iter().map(|s| s.to_string()).collect(),
        rows,
    }
}

/// Mean and worst NRMSE of each model over the identification records and over the
/// predictions (validation and cross-case).
fn model_summary(report: &Report) -> Block {
    let rows = ModelKind::ALL
        .iter()
        .map(|&k| {
            let (mut ident, mut pred) = (Vec::new(), Vec::new());
            for c in &report.cases {
                for r in &c.runs {
                    let v = r.metrics(k).nrmse;
                    match r.kind {
                        RunKind::Identification => ident.push(v),
                        RunKind::Prediction(_) => pred.push(v),
                    }
                }
            }
            let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
            let worst = |v: &[f64]| v.iter().copied().fold(0.0, f64::max);
            vec![
                k.label().to_string(),
                pct_abs(mean(&ident)),
                pct_abs(worst(&ident)),
                pct_abs(mean(&pred)),
                pct_abs(worst(&pred)),
            ]
        })
        .collect();
    Block::Table {
        header: [
            "model",
            "identification NRMSE mean [%]",
            "identification NRMSE worst [%]",
            "prediction NRMSE mean [%]",
            "prediction NRMSE worst [%]",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect(),
        rows,
    }
}

/// One sentence on the hardest and easiest identification (order-3 NRMSE).
fn findings(report: &Report) -> String {
    let nrmse = |c: &CaseResult| c.runs[0].metrics(ModelKind::Order3).nrmse;
    let hardest = report
        .cases
        .iter()
        .max_by(|a, b| nrmse(a).total_cmp(&nrmse(b)));
    let easiest = report
        .cases
        .iter()
        .min_by(|a, b| nrmse(a).total_cmp(&nrmse(b)));
    let mut s = String::new();
    if let (Some(h), Some(e)) = (hardest, easiest) {
        let _ = write!(
            s,
            "Order-3 identification NRMSE ranges from {:.1}% ({}, {}) to {:.1}% ({}, {}), the \
             hardest case.",
            100.0 * nrmse(e),
            e.case.code,
            e.case.system.name(),
            100.0 * nrmse(h),
            h.case.code,
            h.case.system.name()
        );
    }
    let per_system: Vec<String> = super::cases::System::ALL
        .iter()
        .map(|&sys| {
            let v: Vec<f64> = report
                .cases
                .iter()
                .filter(|c| c.case.system == sys)
                .map(nrmse)
                .collect();
            format!(
                "{} {:.1}%",
                sys.name(),
                100.0 * v.iter().sum::<f64>() / v.len().max(1) as f64
            )
        })
        .collect();
    let _ = write!(
        s,
        " Mean order-3 identification NRMSE per system: {}.",
        per_system.join(", ")
    );
    s
}

/// The memory model of a case: time constants chosen on the held-out end of the window, the
/// identified range of every variable, the fit.
fn memory_block(c: &CaseResult) -> Block {
    let f = &c.models.memory;
    let r = &f.identified_range;
    let ranges: Vec<String> = r
        .variables
        .iter()
        .zip(r.minimum.iter().zip(&r.maximum))
        .map(|(v, (lo, hi))| format!("{v} in [{lo:.3}, {hi:.3}]"))
        .collect();
    Block::Paragraph(format!(
        "Memory model: time constants {:?} s, {} terms{}, identification NRMSE {:.2}%, R^2 \
         {:.4}; identified range (m, m/s, m/s2): {}.",
        f.filters.time_constants,
        f.terms.len(),
        if f.static_part.is_some() {
            " plus the tabulated catenary"
        } else {
            ""
        },
        100.0 * f.fit.metrics.nrmse,
        f.fit.metrics.r_squared,
        ranges.join(", ")
    ))
}

fn coefficient_table(c: &CaseResult) -> Block {
    let m = &c.models;
    let header = [
        "coef",
        "term",
        "unit",
        "order 3",
        "order 5",
        "order 3 pruned",
        "linear",
        "static (x, x^3)",
        "static (x, x^3, x^5)",
    ];
    let rows = ORDER3
        .iter()
        .enumerate()
        .map(|(i, &t)| {
            vec![
                format!("a{}", i + 1),
                monomial(t),
                coefficient_unit(t),
                coef_cell(&m.order3, t),
                coef_cell(&m.order5, t),
                coef_cell(&m.pruned, t),
                coef_cell(&m.linear, t),
                coef_cell(&m.static3, t),
                coef_cell(&m.static5, t),
            ]
        })
        .collect();
    Block::Table {
        header: header.iter().map(|s| s.to_string()).collect(),
        rows,
    }
}

fn metrics_table(c: &CaseResult) -> Block {
    let header = [
        "signal",
        "model",
        "std R ref [kN]",
        "std R model [kN]",
        "std err [%]",
        "peak err [%]",
        "NRMSE [%]",
    ];
    let mut rows = Vec::new();
    for r in &c.runs {
        for &k in &ModelKind::ALL {
            let m = r.metrics(k);
            rows.push(vec![
                signal_label(r),
                k.label().to_string(),
                kn(m.std_reference),
                kn(m.std_model),
                pct(m.relative_std_error),
                pct(m.relative_peak_error),
                pct_abs(m.nrmse),
            ]);
        }
    }
    Block::Table {
        header: header.iter().map(|s| s.to_string()).collect(),
        rows,
    }
}

/// Where the memory model's and order 3's errors are in frequency ([`residual_bands`]).
fn residual_table(c: &CaseResult, dt: f64) -> Block {
    let header = [
        "signal".to_string(),
        "model".to_string(),
        "NRMSE [%]".to_string(),
        "mean [%]".to_string(),
        format!("below {:.4} Hz [%]", wave_band_bottom()),
        format!("{:.4}-{:.4} Hz [%]", wave_band_bottom(), wave_band_top()),
        format!("above {:.4} Hz [%]", wave_band_top()),
    ];
    let mut rows = Vec::new();
    for r in &c.runs {
        for k in [ModelKind::Memory, ModelKind::Order3] {
            let e = residual_bands(r, k, dt);
            rows.push(vec![
                signal_label(r),
                k.label().to_string(),
                pct_abs(r.metrics(k).nrmse),
                pct_abs(e.mean),
                pct_abs(e.low),
                pct_abs(e.wave),
                pct_abs(e.high),
            ]);
        }
    }
    Block::Table {
        header: header.to_vec(),
        rows,
    }
}

/// The whole report.
pub fn build(report: &Report, figs: &Figures) -> Document {
    let s = &report.settings;
    let mut b = Vec::new();
    b.push(Block::Heading(
        1,
        "The equivalent-force mooring model: the study of Pascoal et al. (2006)".into(),
    ));
    b.push(Block::Paragraph(format!(
        "{}Lumped-mass reference: {} segments per line, {} distinct simulations. Every record \
         starts from rest with a {} s C2 ramp-in, which is dropped; records then last {} s with \
         the multisine (peak {} m) and a whole number of periods of at least {} s for pure \
         sinusoids, sampled every {} s. Pruning tolerance {} (pruned NRMSE at most {:.0}% above \
         the full order-3 model's). Computed in {:.1} s on {} threads. The quasi-static model \
         is the catenary's R(x(t)); the linear model is a1 x + a3 v + a4 a fitted on the \
         identification record. Relative errors are (model - reference) / reference; NRMSE is \
         the RMS error over the reference's standard deviation.",
        if s.quick {
            "QUICK MODE (smoke test; numbers not representative). "
        } else {
            ""
        },
        s.segments
            .map_or("20 (as in the examples)".to_string(), |n| n.to_string()),
        report.simulations,
        s.ramp,
        s.multisine_record,
        s.multisine_peak,
        s.sine_record,
        s.output_dt,
        s.prune_tolerance,
        100.0 * s.prune_tolerance,
        report.compute_seconds,
        rayon::current_num_threads(),
    )));
    b.push(Block::Heading(2, "Summary: order-3 model".into()));
    b.push(Block::Paragraph(findings(report)));
    b.push(headline(report));
    b.push(Block::Paragraph(
        "All models, over the 9 identification records and the 15 predictions:".into(),
    ));
    b.push(model_summary(report));

    b.push(Block::Heading(2, "Systems".into()));
    b.push(Block::Table {
        header: [
            "system",
            "HD [m]",
            "T0 [kN]",
            "T0/(m g H)",
            "k(0) [kN/m]",
            "lumped-mass dt [s]",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect(),
        rows: report
            .systems
            .iter()
            .map(|y| {
                vec![
                    y.system.name().to_string(),
                    format!("{}", y.anchor_distance),
                    kn(y.pretension),
                    format!("{:.2}", y.pretension_ratio),
                    format!("{:.2}", y.stiffness / 1e3),
                    format!("{:.3e}", report.time_steps[&y.system]),
                ]
            })
            .collect(),
    });
    b.push(image(
        &figs.static_curves,
        "Static force-offset curves of the three systems".into(),
    ));
    b.push(image(
        &figs.kinematics,
        format!(
            "Imposed kinematics of the {} identification signal",
            figs.kinematics_case
        ),
    ));

    for c in &report.cases {
        b.push(Block::Heading(
            2,
            format!(
                "{}: {} system, slow drift {} s / {} m + multisine",
                c.case.code,
                c.case.system.name(),
                c.case.drift_period,
                c.case.drift_amplitude
            ),
        ));
        b.push(Block::Heading(3, "Coefficients (N-m-s units)".into()));
        let m = &c.models;
        b.push(Block::Paragraph(format!(
            "Order 5 shows its first 13 of 34 terms (all in results.json). Pruning removed: {}. \
             Condition numbers of the scaled regression: order 3 {:.3e}, order 5 {:.3e}. Static \
             fits over x in [-{r}, {r}] m.",
            if m.pruned.report.pruned.is_empty() {
                "nothing".to_string()
            } else {
                m.pruned.report.pruned.join(", ")
            },
            m.order3.report.condition_number,
            m.order5.report.condition_number,
            r = c.offset_range,
        )));
        b.push(coefficient_table(c));
        b.push(memory_block(c));
        b.push(Block::Heading(3, "Metrics".into()));
        b.push(metrics_table(c));
        b.push(Block::Heading(3, "Where the error is".into()));
        b.push(Block::Paragraph(
            "The residual R_model - R_lm split into its mean and three bands of its periodogram, \
             each as sqrt(variance) / std(R_lm), so NRMSE^2 is the sum of their squares: below \
             the multisine (slow drift, difference frequencies), the multisine band, above it."
                .into(),
        ));
        b.push(residual_table(c, s.output_dt));
        b.push(Block::Heading(3, "Figures".into()));
        for r in &c.runs {
            let (trace, psd) = &figs.runs[&(c.case.code.clone(), r.key.clone())];
            b.push(image(
                trace,
                format!("{} {}: time trace", c.case.code, r.label),
            ));
            b.push(image(psd, format!("{} {}: spectrum", c.case.code, r.label)));
        }
    }
    Document { blocks: b }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn doc() -> Document {
        Document {
            blocks: vec![
                Block::Heading(2, "a <b> & c".into()),
                Block::Table {
                    header: vec!["x".into(), "y".into()],
                    rows: vec![vec!["1".into(), "<2>".into()]],
                },
                image(Path::new("figures/p.png"), "alt \"q\"".into()),
            ],
        }
    }

    #[test]
    fn markdown_tables_and_images() {
        let md = doc().markdown();
        assert!(md.contains("## a <b> & c\n"));
        assert!(md.contains("| x | y |\n|---|---|\n| 1 | <2> |\n"));
        assert!(md.contains("![alt \"q\"](figures/p.png)"));
    }

    #[test]
    fn html_is_escaped_and_complete() {
        let h = doc().html("t & u");
        assert!(h.contains("<title>t &amp; u</title>"));
        assert!(h.contains("<h2>a &lt;b&gt; &amp; c</h2>"));
        assert!(h.contains("<td>&lt;2&gt;</td>"));
        assert!(h.contains("<img src=\"figures/p.png\" alt=\"alt &quot;q&quot;\""));
        assert!(h.trim_end().ends_with("</html>"));
    }
}
