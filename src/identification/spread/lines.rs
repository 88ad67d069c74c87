//! The distinct lines of a spread and each one's canonical one-line system.
//!
//! Two lines are one model when they have the same sections (line type names, lengths and
//! segment counts), the same fairlead height above the anchor and the same horizontal
//! anchor-fairlead span at the mean pose (relative difference at most [`SAME_GEOMETRY`]): the
//! same line up to a rotation about `z`, so the same force in its own vertical plane.
//!
//! The canonical system of a model: the line alone, its anchor at `(-X0, 0, z_a)` and its
//! fairlead at `(0, 0, z_f)` (body frame = earth frame, reference point at the origin), with
//! `X0` [m] the mean-pose span and `z_a`, `z_f` the original heights [m]: a surge offset `x` of
//! the canonical system is the in-line offset `X - X0` of the line (its
//! [`crate::physics::statics::StaticSystem::reaction`] is the horizontal force `H(X0 + x)`).

use crate::io::config::{Section, SystemConfig};

/// Largest relative difference of spans and heights of lines that share a model.
pub const SAME_GEOMETRY: f64 = 1e-9;

/// One line of the spread as the composed model sees it.
#[derive(Clone, Debug, PartialEq)]
pub struct SpreadLine {
    /// The line's name.
    pub name: String,
    /// Index of its model in [`DistinctLines::models`].
    pub model: usize,
    /// Anchor, earth frame [m].
    pub anchor: [f64; 3],
    /// Fairlead, body frame relative to the reference point [m].
    pub fairlead: [f64; 3],
}

/// One distinct line: its canonical system and mean-pose geometry.
#[derive(Clone, Debug, PartialEq)]
pub struct LineClass {
    /// The canonical one-line system (module docs).
    pub canonical: SystemConfig,
    /// Mean-pose horizontal span `X0` [m].
    pub span: f64,
    /// Fairlead height above the anchor [m].
    pub height: f64,
    /// The lines of the spread that use it (indices into the configuration's lines).
    pub members: Vec<usize>,
}

/// The spread's lines grouped into models.
#[derive(Clone, Debug, PartialEq)]
pub struct DistinctLines {
    /// The distinct lines.
    pub models: Vec<LineClass>,
    /// Every line of the configuration, in order.
    pub lines: Vec<SpreadLine>,
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= SAME_GEOMETRY * a.abs().max(b.abs()).max(1.0)
}

fn same_sections(a: &[Section], b: &[Section]) -> bool {
    a.len() == b.len()
        && a.iter().zip(b).all(|(p, q)| {
            p.line_type == q.line_type && close(p.length, q.length) && p.segments == q.segments
        })
}

/// The canonical system of line `i` of `cfg` (module docs).
pub fn canonical(cfg: &SystemConfig, i: usize, span: f64) -> SystemConfig {
    let f = cfg.fairlead_earth(i);
    let mut line = cfg.lines[i].clone();
    line.anchor = [-span, 0.0, line.anchor[2]];
    line.fairlead = [0.0, 0.0, f[2]];
    let mut c = cfg.clone();
    c.name = format!("{}-{}", cfg.name, line.name);
    c.description = format!(
        "canonical one-line system of line `{}` of `{}`: anchor at (-{span}, 0, {}) m, \
         fairlead at (0, 0, {}) m",
        line.name, cfg.name, line.anchor[2], f[2]
    );
    c.vessel = None;
    c.lines = vec![line];
    c
}

impl DistinctLines {
    /// Group the lines of a validated `cfg` (module docs); models in order of first use.
    pub fn of(cfg: &SystemConfig) -> DistinctLines {
        let mut models: Vec<LineClass> = Vec::new();
        let mut lines = Vec::with_capacity(cfg.lines.len());
        for (i, l) in cfg.lines.iter().enumerate() {
            let f = cfg.fairlead_earth(i);
            let span = (f[0] - l.anchor[0]).hypot(f[1] - l.anchor[1]);
            let height = f[2] - l.anchor[2];
            let sections = l.sections();
            let found = models.iter().position(|m| {
                let k = m.members[0];
                close(m.span, span)
                    && close(m.height, height)
                    && same_sections(&cfg.lines[k].sections(), &sections)
            });
            let model = match found {
                Some(k) => {
                    models[k].members.push(i);
                    k
                }
                None => {
                    models.push(LineClass {
                        canonical: canonical(cfg, i, span),
                        span,
                        height,
                        members: vec![i],
                    });
                    models.len() - 1
                }
            };
            lines.push(SpreadLine {
                name: l.name.clone(),
                model,
                anchor: l.anchor,
                fairlead: l.fairlead,
            });
        }
        DistinctLines { models, lines }
    }
}
