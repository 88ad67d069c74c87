//! Quasi-static elastic catenary of a line made of sections of different types (chain - wire -
//! chain), with frictionless seabed contact.
//!
//! Sections `k = 0..K-1` from the anchor to the fairlead, each of unstretched length `L_k`
//! [m], weight in water per length `w_k` [N/m] and axial stiffness `EA_k` [N]. As in
//! [`crate::physics::catenary`], the inputs are the horizontal span `X` [m] and the fairlead's
//! height `Z` [m] above the anchor; the unknowns are the fairlead forces `H` (horizontal, the
//! same all along the line without seabed friction) and `V` (vertical) [N], solved by Newton's
//! method with an analytic Jacobian.
//!
//! The vertical force at the top of section `k` is `V_k = V - sum_{j > k} w_j L_j`. A piece of
//! unstretched length `l` hanging between vertical forces `Vb` (bottom) and `Vt = Vb + w l`
//! (top) spans
//! `x = H/w [asinh(Vt/H) - asinh(Vb/H)] + H l / EA`,
//! `z = H/w [sqrt(1 + (Vt/H)^2) - sqrt(1 + (Vb/H)^2)] + (Vt^2 - Vb^2) / (2 w EA)`.
//! * Suspended (`V >= sum w_k L_k`): every section hangs, `Vb = V_k - w_k L_k`.
//! * Grounded (the standard assumption: the grounded part is on the bottom sections first):
//!   the touchdown is in the lowest section `k` with `V_k > 0` and `V_k - w_k L_k <= 0`.
//!   Sections below it lie on the seabed (`x = L_j (1 + H/EA_j)`, `z = 0`), section `k` lies
//!   on the seabed over `g = L_k - V_k / w_k` and hangs over `V_k / w_k` from `Vb = 0`.
//!
//! For one section these are exactly the equations of [`crate::physics::catenary`].

use crate::physics::catenary::{Catenary, CatenaryError, LineProps};
use crate::physics::newton2;

/// A line of sections (anchor end first).
#[derive(Clone, Debug, PartialEq)]
pub struct SectionedLine {
    /// The sections' properties (length, weight in water per length, EA), anchor end first.
    pub sections: Vec<LineProps>,
}

/// The static solution of a line of sections.
#[derive(Clone, Debug, PartialEq)]
pub struct SectionedCatenary {
    /// The line.
    pub line: SectionedLine,
    /// Horizontal span anchor to fairlead [m].
    pub span: f64,
    /// Height of the fairlead above the anchor [m].
    pub height: f64,
    /// Horizontal force at the fairlead [N].
    pub h: f64,
    /// Vertical force at the fairlead [N].
    pub v: f64,
}

/// `(x, z)` of a hanging piece and their partial derivatives with respect to `H`, `Vt`,
/// `Vb` and `l` (module docs).
struct Piece {
    x: f64,
    z: f64,
    dx: [f64; 4],
    dz: [f64; 4],
}

fn piece(h: f64, vt: f64, vb: f64, l: f64, w: f64, ea: f64) -> Piece {
    let (qt, qb) = (vt / h, vb / h);
    let (st, sb) = ((1.0 + qt * qt).sqrt(), (1.0 + qb * qb).sqrt());
    let (at, ab) = (qt.asinh(), qb.asinh());
    Piece {
        x: h / w * (at - ab) + h * l / ea,
        z: h / w * (st - sb) + (vt * vt - vb * vb) / (2.0 * w * ea),
        dx: [
            (at - ab - (qt / st - qb / sb)) / w + l / ea,
            1.0 / (w * st),
            -1.0 / (w * sb),
            h / ea,
        ],
        dz: [
            (1.0 / st - 1.0 / sb) / w,
            qt / st / w + vt / (w * ea),
            -qb / sb / w - vb / (w * ea),
            0.0,
        ],
    }
}

impl SectionedLine {
    /// Total unstretched length [m].
    pub fn length(&self) -> f64 {
        self.sections.iter().map(|s| s.length).sum()
    }

    /// Total weight in water [N].
    pub fn weight(&self) -> f64 {
        self.sections.iter().map(|s| s.weight * s.length).sum()
    }

    /// `(X(H, V), Z(H, V))` and the Jacobian `d(X, Z)/d(H, V)` (module docs).
    fn equations(&self, h: f64, v: f64) -> ([f64; 2], [[f64; 2]; 2]) {
        let (mut x, mut z) = (0.0, 0.0);
        let (mut j, mut vt) = ([[0.0; 2]; 2], v);
        for s in self.sections.iter().rev() {
            let (w, l, ea) = (s.weight, s.length, s.ea);
            if vt <= 0.0 {
                // On the seabed.
                x += l * (1.0 + h / ea);
                j[0][0] += l / ea;
                continue;
            }
            let vb = vt - w * l;
            if vb >= 0.0 {
                let p = piece(h, vt, vb, l, w, ea);
                x += p.x;
                z += p.z;
                // dVt/dV = dVb/dV = 1.
                j[0][0] += p.dx[0];
                j[0][1] += p.dx[1] + p.dx[2];
                j[1][0] += p.dz[0];
                j[1][1] += p.dz[1] + p.dz[2];
            } else {
                // Touchdown in this section: hangs over ls = vt / w, grounded over l - ls.
                let ls = vt / w;
                let g = l - ls;
                let p = piece(h, vt, 0.0, ls, w, ea);
                x += p.x + g * (1.0 + h / ea);
                z += p.z;
                // dVt/dV = 1, dls/dV = 1/w, dg/dV = -1/w.
                j[0][0] += p.dx[0] + g / ea;
                j[0][1] += p.dx[1] + p.dx[3] / w - (1.0 + h / ea) / w;
                j[1][0] += p.dz[0];
                j[1][1] += p.dz[1];
            }
            vt = vb;
        }
        ([x, z], j)
    }

    /// The uniform line of the same total length, weight and compliance (the starting
    /// point of the Newton solve).
    fn equivalent(&self) -> LineProps {
        let length = self.length();
        let compliance: f64 = self.sections.iter().map(|s| s.length / s.ea).sum();
        LineProps {
            length,
            weight: self.weight() / length,
            ea: length / compliance,
        }
    }
}

impl SectionedCatenary {
    /// Solve for the fairlead forces at horizontal `span` [m] and `height` [m] (> 0) of the
    /// fairlead above the anchor.
    pub fn solve(
        line: SectionedLine,
        span: f64,
        height: f64,
    ) -> Result<SectionedCatenary, CatenaryError> {
        if line.sections.is_empty()
            || !line.sections.iter().all(|s| {
                [s.length, s.weight, s.ea]
                    .iter()
                    .all(|q| q.is_finite() && *q > 0.0)
            })
        {
            return Err(CatenaryError::Geometry(format!(
                "section properties must be positive and finite, got {:?}",
                line.sections
            )));
        }
        // The equivalent uniform line gives the regime checks and the starting point.
        let eq = Catenary::solve(line.equivalent(), span, height)?;
        let l = line.length();
        if span <= 1e-9 * l {
            return Err(CatenaryError::Geometry(
                "a vertical line of sections is not supported".into(),
            ));
        }
        let tol = 1e-10 * l.max(span.hypot(height));
        match newton2::solve(
            |h, v| line.equations(h, v),
            [span, height],
            (eq.h, eq.v),
            tol,
        ) {
            Ok((h, v, _)) => Ok(SectionedCatenary {
                line,
                span,
                height,
                h,
                v,
            }),
            Err(residual) => Err(CatenaryError::NoConvergence {
                span,
                height,
                residual,
            }),
        }
    }

    /// Tension magnitude at the fairlead [N].
    pub fn fairlead_tension(&self) -> f64 {
        self.h.hypot(self.v)
    }

    /// `dH/dX` [N/m] at fixed height.
    pub fn horizontal_stiffness(&self) -> f64 {
        newton2::stiffness(&self.line.equations(self.h, self.v).1).0
    }

    /// `dV/dX` [N/m] at fixed height.
    pub fn vertical_stiffness(&self) -> f64 {
        newton2::stiffness(&self.line.equations(self.h, self.v).1).1
    }

    /// Position `(x, z)` [m] of the material point at unstretched arc length `s` [m] from the
    /// anchor (along the span and upwards from the anchor) and the tension [N] there.
    pub fn point_at(&self, s: f64) -> (f64, f64, f64) {
        let h = self.h;
        let s = s.clamp(0.0, self.line.length());
        // Vertical force at the bottom of the whole line (negative: grounded weight).
        let v0 = self.v - self.line.weight();
        let (mut x, mut z, mut vb, mut start) = (0.0, 0.0, v0, 0.0);
        for p in &self.line.sections {
            let (w, l, ea) = (p.weight, p.length, p.ea);
            let take = (s - start).min(l);
            let vt = vb + w * take;
            if vt <= 0.0 {
                x += take * (1.0 + h / ea);
            } else if vb >= 0.0 {
                let q = piece(h, vt, vb, take, w, ea);
                x += q.x;
                z += q.z;
            } else {
                let ls = vt / w;
                let q = piece(h, vt, 0.0, ls, w, ea);
                x += (take - ls) * (1.0 + h / ea) + q.x;
                z += q.z;
            }
            start += l;
            if s <= start {
                return (x, z, h.hypot(vt.max(0.0)));
            }
            vb += w * l;
        }
        (x, z, h.hypot(vb.max(0.0)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn chain() -> LineProps {
        LineProps {
            length: 200.0,
            weight: 1500.0,
            ea: 7.7e8,
        }
    }

    fn wire() -> LineProps {
        LineProps {
            length: 800.0,
            weight: 300.0,
            ea: 6.0e8,
        }
    }

    #[test]
    fn one_section_equals_the_uniform_catenary() {
        let p = chain();
        for (span, height) in [(150.0, 100.0), (180.0, 60.0), (190.0, 80.0)] {
            let a = Catenary::solve(p, span, height).unwrap();
            let b = SectionedCatenary::solve(SectionedLine { sections: vec![p] }, span, height)
                .unwrap();
            assert!((a.h - b.h).abs() < 1e-8 * a.h, "{} vs {}", a.h, b.h);
            assert!((a.v - b.v).abs() < 1e-8 * a.v);
            // Splitting a uniform line into pieces changes nothing.
            let half = LineProps {
                length: p.length / 2.0,
                ..p
            };
            let c = SectionedCatenary::solve(
                SectionedLine {
                    sections: vec![half, half],
                },
                span,
                height,
            )
            .unwrap();
            assert!((a.h - c.h).abs() < 1e-8 * a.h, "{} vs {}", a.h, c.h);
            assert!((a.v - c.v).abs() < 1e-8 * a.v);
        }
    }

    #[test]
    fn chain_wire_chain_satisfies_its_equations_and_stiffness() {
        let line = SectionedLine {
            sections: vec![chain(), wire(), chain()],
        };
        // Grounded in the bottom chain, grounded into the wire, and suspended.
        for span in [950.0, 1050.0, 1150.0] {
            let c = SectionedCatenary::solve(line.clone(), span, 300.0).unwrap();
            let (x, z, t) = c.point_at(line.length());
            assert!(
                (x - span).abs() < 1e-6 && (z - 300.0).abs() < 1e-6,
                "{x} {z}"
            );
            assert!((t - c.fairlead_tension()).abs() < 1e-6 * t);
            let e = 1e-3;
            let hp = SectionedCatenary::solve(line.clone(), span + e, 300.0)
                .unwrap()
                .h;
            let hm = SectionedCatenary::solve(line.clone(), span - e, 300.0)
                .unwrap()
                .h;
            let fd = (hp - hm) / (2.0 * e);
            let k = c.horizontal_stiffness();
            assert!((k - fd).abs() < 1e-4 * fd, "span {span}: {k} vs {fd}");
            // The arc is monotonic in x.
            let mut last = -1.0;
            for i in 0..=100 {
                let (x, _, _) = c.point_at(line.length() * i as f64 / 100.0);
                assert!(x >= last);
                last = x;
            }
        }
    }
}
