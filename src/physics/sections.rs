//! The per-segment and per-node constants of a lumped-mass line made of sections
//! (chain - wire - chain), and the one interface the force evaluation reads them through.
//!
//! Units SI; the discretisation of [`crate::physics::line`]. Section `k` of unstretched length
//! `L_k` keeps its own segment count `N_k` (its segments are `l0_k = L_k / N_k` long, with the
//! section's EA, internal damping and, at the nodes, its mass, weight, buoyancy, added mass,
//! drag and seabed contact area, [`LineParams`] of that section). A node inside a section
//! carries that section's per-node constants, exactly as a uniform line's node; the node
//! joining sections `a` and `b` carries half of each neighbouring segment's constants
//! (`(m_a + m_b) / 2` and likewise for the added masses, weight, drag factors and contact
//! area), i.e. its tributary length is half of each adjacent segment.
//!
//! A uniform line is one section: [`UniformLaws`] gives the same constants to every segment
//! and node, so the hot loop of [`crate::physics::line`] compiles to what it was.

use crate::io::config::SystemConfig;
use crate::physics::line::LineParams;
use crate::physics::node::NodeLaw;
use crate::physics::segment::SegmentLaw;

/// The constants of segment `j` and free node `i` of a line.
pub(crate) trait LineLaws {
    /// The axial law of segment `j` (joining nodes `j` and `j + 1`).
    fn seg(&self, j: usize) -> &SegmentLaw;
    /// The force assembly of node `i`.
    fn node(&self, i: usize) -> &NodeLaw;
}

/// One law for all segments and nodes (a uniform line).
pub(crate) struct UniformLaws {
    pub(crate) seg: SegmentLaw,
    pub(crate) node: NodeLaw,
}

impl LineLaws for UniformLaws {
    #[inline(always)]
    fn seg(&self, _j: usize) -> &SegmentLaw {
        &self.seg
    }
    #[inline(always)]
    fn node(&self, _i: usize) -> &NodeLaw {
        &self.node
    }
}

/// The constants of a line of sections, segment by segment and node by node.
#[derive(Clone, Debug)]
pub struct SectionLaws {
    /// Each section's constants (`segments`, `l0` and the per-node values of that section).
    pub(crate) sections: Vec<LineParams>,
    /// The axial law of each segment (`N`, then copies of the last up to the padding of
    /// [`crate::physics::nodes::storage`], read by the step's padding lanes only).
    pub(crate) seg: Vec<SegmentLaw>,
    /// The per-node constants of each node (`N + 1`; the anchor's and the fairlead's are
    /// those of their one segment's section, unused by the dynamics).
    pub(crate) node_params: Vec<LineParams>,
    /// The force assembly of each node (`N + 1`, from `node_params`, then copies of the
    /// last up to the padding, as `seg`).
    pub(crate) node: Vec<NodeLaw>,
    /// Unstretched arc length from the anchor of each node [m] (`N + 1`).
    pub(crate) arc: Vec<f64>,
}

impl LineLaws for SectionLaws {
    #[inline(always)]
    fn seg(&self, j: usize) -> &SegmentLaw {
        &self.seg[j]
    }
    #[inline(always)]
    fn node(&self, i: usize) -> &NodeLaw {
        &self.node[i]
    }
}

impl SectionLaws {
    /// The constants of line `i` of a validated configuration when it has more than one
    /// section (`None` for a uniform line).
    pub fn new(cfg: &SystemConfig, i: usize) -> Option<SectionLaws> {
        let sections = cfg.lines[i].sections();
        if sections.len() < 2 {
            return None;
        }
        let params: Vec<LineParams> = sections
            .iter()
            .map(|s| {
                LineParams::of_section(cfg, &cfg.line_types[&s.line_type], s.length, s.segments)
            })
            .collect();
        let mut seg = Vec::new();
        let mut seg_section = Vec::new();
        let mut arc = vec![0.0];
        let mut start = 0.0;
        for (k, (p, s)) in params.iter().zip(&sections).enumerate() {
            for j in 0..p.segments {
                seg.push(p.segment_law());
                seg_section.push(k);
                arc.push(if j + 1 == p.segments {
                    start + s.length
                } else {
                    start + (j + 1) as f64 * p.l0
                });
            }
            start += s.length;
        }
        let n = seg.len();
        let half = |a: &LineParams, b: &LineParams| LineParams {
            segments: n,
            l0: 0.5 * (a.l0 + b.l0),
            ea: a.ea,
            ba: a.ba,
            mass: 0.5 * (a.mass + b.mass),
            added_normal: 0.5 * (a.added_normal + b.added_normal),
            added_tangential: 0.5 * (a.added_tangential + b.added_tangential),
            weight: 0.5 * (a.weight + b.weight),
            drag_normal: 0.5 * (a.drag_normal + b.drag_normal),
            drag_tangential: 0.5 * (a.drag_tangential + b.drag_tangential),
            contact_area: 0.5 * (a.contact_area + b.contact_area),
            seabed: a.seabed,
        };
        let node_params: Vec<LineParams> = (0..=n)
            .map(|i| {
                let before = seg_section[i.saturating_sub(1)];
                let after = seg_section[i.min(n - 1)];
                if before == after {
                    params[before]
                } else {
                    half(&params[before], &params[after])
                }
            })
            .collect();
        let mut node: Vec<NodeLaw> = node_params.iter().map(NodeLaw::new).collect();
        let storage = crate::physics::nodes::storage(n);
        seg.resize(storage - 1, seg[n - 1]);
        node.resize(storage, node[n]);
        Some(SectionLaws {
            sections: params,
            seg,
            node_params,
            node,
            arc,
        })
    }

    /// Critical time step [s] (no safety factor): the smallest of the sections'
    /// ([`LineParams::critical_time_step`]). A junction node's highest mode is bounded by its
    /// neighbours': `(k_a + k_b) / ((m_a + m_b)/2) <= 2 max(k_a/m_a, k_b/m_b)`, within the
    /// sections' `4 k / m`.
    pub fn critical_time_step(&self) -> f64 {
        self.sections
            .iter()
            .map(LineParams::critical_time_step)
            .fold(f64::INFINITY, f64::min)
    }
}
