//! Quasi-static elastic catenary of one line, with frictionless seabed contact.
//!
//! The line hangs in the vertical plane through its anchor and fairlead. Inputs are the
//! horizontal span `X` [m] and the height `Z` [m] of the fairlead above the anchor (the
//! anchor lies on the seabed). Unknowns are the fairlead's horizontal and vertical force
//! components `H`, `V` [N] (the pull the line exerts on the fairlead, towards the anchor
//! and downwards). Three regimes share one Newton solve with an analytic Jacobian:
//! * fully suspended (`V > w L`, which includes taut lines),
//! * partly resting on the seabed (`V < w L`, grounded length `L - V / w`),
//! * vertical (`X = 0`), solved in closed form.
//!
//! Equations (Jonkman 2007, "Dynamics modeling and loads analysis of an offshore floating
//! wind turbine", App. B, with zero seabed friction): with `w` the weight in water per unit
//! length [N/m], `L` the unstretched length [m], `EA` the axial stiffness [N],
//! suspended: `X = H/w [asinh(V/H) - asinh((V-wL)/H)] + H L/EA`,
//!            `Z = H/w [sqrt(1+(V/H)^2) - sqrt(1+((V-wL)/H)^2)] + (V L - w L^2/2)/EA`;
//! grounded:  `X = L - V/w + H/w asinh(V/H) + H L/EA`,
//!            `Z = H/w [sqrt(1+(V/H)^2) - 1] + V^2/(2 EA w)`.

use crate::physics::newton2;
use std::fmt;

/// Properties of one line that fix its static shape.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LineProps {
    /// Unstretched length `L` [m].
    pub length: f64,
    /// Weight in water per unit length `w` [N/m], positive.
    pub weight: f64,
    /// Axial stiffness `EA` [N].
    pub ea: f64,
}

/// Why no static shape was found.
#[derive(Clone, Debug, PartialEq)]
pub enum CatenaryError {
    /// The geometry is not one this model represents (for instance a fairlead below its
    /// anchor, or a line so slack it would fold back on the seabed).
    Geometry(String),
    /// Newton's method did not converge.
    NoConvergence {
        span: f64,
        height: f64,
        residual: f64,
    },
}

impl fmt::Display for CatenaryError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CatenaryError::Geometry(s) => write!(f, "catenary: {s}"),
            CatenaryError::NoConvergence {
                span,
                height,
                residual,
            } => write!(
                f,
                "catenary: no convergence for span {span} m, height {height} m (residual {residual:e} m)"
            ),
        }
    }
}

impl std::error::Error for CatenaryError {}

/// The static solution of one line.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Catenary {
    /// The line.
    pub props: LineProps,
    /// Horizontal span anchor to fairlead [m].
    pub span: f64,
    /// Height of the fairlead above the anchor [m].
    pub height: f64,
    /// Horizontal force at the fairlead [N] (equal along the line).
    pub h: f64,
    /// Vertical force at the fairlead [N].
    pub v: f64,
    /// Newton iterations used.
    pub iterations: usize,
}

/// Residual `(X(H,V) - X, Z(H,V) - Z)` and Jacobian `d(X,Z)/d(H,V)`.
fn equations(p: &LineProps, h: f64, v: f64) -> ([f64; 2], [[f64; 2]; 2]) {
    let (w, l, ea) = (p.weight, p.length, p.ea);
    let qv = v / h;
    let sv = (1.0 + qv * qv).sqrt();
    if v >= w * l {
        // Fully suspended.
        let qa = (v - w * l) / h;
        let sa = (1.0 + qa * qa).sqrt();
        let x = h / w * (qv.asinh() - qa.asinh()) + h * l / ea;
        let z = h / w * (sv - sa) + (v * l - 0.5 * w * l * l) / ea;
        let dxdh = (qv.asinh() - qa.asinh() - (qv / sv - qa / sa)) / w + l / ea;
        let dxdv = (1.0 / sv - 1.0 / sa) / w;
        let dzdh = (1.0 / sv - 1.0 / sa) / w;
        let dzdv = (qv / sv - qa / sa) / w + l / ea;
        ([x, z], [[dxdh, dxdv], [dzdh, dzdv]])
    } else {
        // Partly on the seabed.
        let x = l - v / w + h / w * qv.asinh() + h * l / ea;
        let z = h / w * (sv - 1.0) + v * v / (2.0 * ea * w);
        let dxdh = (qv.asinh() - qv / sv) / w + l / ea;
        let dxdv = (1.0 / sv - 1.0) / w;
        let dzdh = (1.0 / sv - 1.0) / w;
        let dzdv = qv / sv / w + v / (ea * w);
        ([x, z], [[dxdh, dxdv], [dzdh, dzdv]])
    }
}

impl Catenary {
    /// Solve for the line's fairlead forces given the horizontal `span` [m] (>= 0) and
    /// the `height` [m] (> 0) of the fairlead above the anchor.
    pub fn solve(props: LineProps, span: f64, height: f64) -> Result<Catenary, CatenaryError> {
        let LineProps {
            length: l,
            weight: w,
            ea,
        } = props;
        if ![l, w, ea].iter().all(|q| q.is_finite() && *q > 0.0) {
            return Err(CatenaryError::Geometry(format!(
                "line properties must be positive and finite, got {props:?}"
            )));
        }
        if !(span.is_finite() && height.is_finite()) || span < 0.0 || height <= 0.0 {
            return Err(CatenaryError::Geometry(format!(
                "the fairlead must be above the anchor (span {span} m, height {height} m)"
            )));
        }
        if span <= 1e-9 * l {
            return Ok(Self::vertical(props, height));
        }
        if span + height <= l * (1.0 + 1e-9) {
            return Err(CatenaryError::Geometry(format!(
                "the line is slack: span {span} m plus height {height} m is less than its length {l} m, \
                 so without seabed friction it would fold back on the seabed"
            )));
        }

        // Initial guess (Peyrot & Goulois 1979, as used by MAP and FAST).
        let chord = (span * span + height * height).sqrt();
        let lambda = if chord >= l {
            0.2
        } else {
            (3.0 * ((l * l - height * height) / (span * span) - 1.0)).sqrt()
        };
        let h = (w * span / (2.0 * lambda)).abs().max(1e-6 * w * l);
        let v = 0.5 * w * (height / lambda.tanh() + l);
        let tol = 1e-10 * l.max(chord);
        match newton2::solve(|h, v| equations(&props, h, v), [span, height], (h, v), tol) {
            Ok((h, v, iterations)) => Ok(Catenary {
                props,
                span,
                height,
                h,
                v,
                iterations,
            }),
            Err(residual) => Err(CatenaryError::NoConvergence {
                span,
                height,
                residual,
            }),
        }
    }

    /// A vertical line (`span = 0`): closed form. A line longer than the height rests partly
    /// on the seabed: `Z = V/w + V^2/(2 EA w)`; otherwise it is stretched:
    /// `Z = L + (V L - w L^2/2)/EA`.
    fn vertical(props: LineProps, height: f64) -> Catenary {
        let LineProps {
            length: l,
            weight: w,
            ea,
        } = props;
        // Stretched length of a fully suspended vertical line with zero tension at the anchor.
        let z_free = l + w * l * l / (2.0 * ea);
        let v = if height >= z_free {
            (ea * (height - l) / l) + 0.5 * w * l
        } else {
            // V^2/(2 EA w) + V/w - Z = 0, positive root.
            let a = 1.0 / (2.0 * ea * w);
            let b = 1.0 / w;
            2.0 * height / (b + (b * b + 4.0 * a * height).sqrt())
        };
        Catenary {
            props,
            span: 0.0,
            height,
            h: 0.0,
            v,
            iterations: 0,
        }
    }

    /// Tension magnitude at the fairlead [N].
    pub fn fairlead_tension(&self) -> f64 {
        self.h.hypot(self.v)
    }

    /// Unstretched length resting on the seabed [m] (0 for a suspended line).
    pub fn grounded_length(&self) -> f64 {
        let w = self.props.weight;
        (self.props.length - self.v / w).max(0.0)
    }

    /// `dH/dX` [N/m] at fixed height: the line's horizontal stiffness.
    pub fn horizontal_stiffness(&self) -> f64 {
        if self.h <= 0.0 {
            return 0.0;
        }
        newton2::stiffness(&equations(&self.props, self.h, self.v).1).0
    }

    /// `dV/dX` [N/m] at fixed height (from the inverse of `d(X, Z)/d(H, V)`, as
    /// [`Catenary::horizontal_stiffness`]); 0 for a vertical line.
    pub fn vertical_stiffness(&self) -> f64 {
        if self.h <= 0.0 {
            return 0.0;
        }
        newton2::stiffness(&equations(&self.props, self.h, self.v).1).1
    }

    /// Position `(x, z)` [m] of the material point at unstretched arc length `s` [m] from the
    /// anchor, measured from the anchor along the span (x) and upwards (z); and the tension
    /// [N] there.
    pub fn point_at(&self, s: f64) -> (f64, f64, f64) {
        let LineProps {
            length: l,
            weight: w,
            ea,
        } = self.props;
        let s = s.clamp(0.0, l);
        let h = self.h;
        if h <= 0.0 {
            // Vertical: the part below the suspended length lies at the anchor.
            let suspended = (self.v / w).min(l);
            let lb = l - suspended;
            if s <= lb {
                return (0.0, 0.0, 0.0);
            }
            let sp = s - lb;
            let va = self.v - w * suspended; // >= 0 only for a stretched line
            let z = sp + (va * sp + 0.5 * w * sp * sp) / ea;
            return (0.0, z, va + w * sp);
        }
        if self.v >= w * l {
            let va = self.v - w * l;
            let vs = va + w * s;
            let x = h / w * ((vs / h).asinh() - (va / h).asinh()) + h * s / ea;
            let z = h / w * ((1.0 + (vs / h).powi(2)).sqrt() - (1.0 + (va / h).powi(2)).sqrt())
                + (va * s + 0.5 * w * s * s) / ea;
            (x, z, h.hypot(vs))
        } else {
            let lb = l - self.v / w;
            if s <= lb {
                return (s * (1.0 + h / ea), 0.0, h);
            }
            let sp = s - lb;
            let vs = w * sp;
            let x = lb + h / w * (vs / h).asinh() + h * s / ea;
            let z = h / w * ((1.0 + (vs / h).powi(2)).sqrt() - 1.0) + w * sp * sp / (2.0 * ea);
            (x, z, h.hypot(vs))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper_line() -> LineProps {
        let d: f64 = 0.103;
        let area = std::f64::consts::PI * d * d / 4.0;
        LineProps {
            length: 1200.0,
            weight: (44.0 - 1025.0 * area) * 9.81,
            ea: 4.0e10 * area,
        }
    }

    #[test]
    fn solution_satisfies_its_equations_in_every_regime() {
        let p = paper_line();
        // Slack with seabed contact, suspended, taut.
        for span in [950.0, 1080.0, 1110.0, 1140.0, 1150.0] {
            let c = Catenary::solve(p, span, 400.0).unwrap();
            let (x, z, t) = c.point_at(p.length);
            assert!((x - span).abs() < 1e-6, "span {span}: x {x}");
            assert!((z - 400.0).abs() < 1e-6, "span {span}: z {z}");
            assert!((t - c.fairlead_tension()).abs() < 1e-6 * t);
            let (x0, z0, _) = c.point_at(0.0);
            assert!(x0.abs() < 1e-9 && z0.abs() < 1e-9);
        }
    }

    #[test]
    fn vertical_line_matches_closed_form() {
        let p = paper_line();
        // Stretched vertical line: V = EA (Z - L)/L + w L / 2.
        let z = 1203.0;
        let c = Catenary::solve(p, 0.0, z).unwrap();
        let expected = p.ea * (z - p.length) / p.length + 0.5 * p.weight * p.length;
        assert!((c.v - expected).abs() < 1e-9 * expected);
        // A nearly vertical line solved by Newton agrees with the closed form.
        let n = Catenary::solve(p, 1e-3, z).unwrap();
        assert!(
            (n.v - expected).abs() < 1e-4 * expected,
            "{} vs {expected}",
            n.v
        );
        // Partly grounded vertical line: V solves Z = V/w + V^2/(2 EA w).
        let c = Catenary::solve(p, 0.0, 400.0).unwrap();
        let back = c.v / p.weight + c.v * c.v / (2.0 * p.ea * p.weight);
        assert!((back - 400.0).abs() < 1e-9);
        assert!((c.v - p.weight * 400.0).abs() < 1e-3 * c.v);
    }

    #[test]
    fn nearly_straight_taut_line_matches_elastic_bar() {
        // A line of negligible weight: tension = EA (chord - L) / L along the chord.
        // (0.01 N/m: light enough that sag is negligible, heavy enough that the suspended
        // equations keep full precision.)
        let p = LineProps {
            weight: 0.01,
            ..paper_line()
        };
        let (x, z): (f64, f64) = (1150.0, 400.0);
        let chord = (x * x + z * z).sqrt();
        let c = Catenary::solve(p, x, z).unwrap();
        let t = p.ea * (chord - p.length) / p.length;
        assert!(
            (c.fairlead_tension() - t).abs() < 1e-4 * t,
            "{} vs {t}",
            c.fairlead_tension()
        );
        assert!((c.h / c.v - x / z).abs() < 1e-4);
    }

    #[test]
    fn stiffness_matches_finite_difference() {
        let p = paper_line();
        for span in [1000.0, 1080.0, 1140.0] {
            let c = Catenary::solve(p, span, 400.0).unwrap();
            let e = 1e-3;
            let hp = Catenary::solve(p, span + e, 400.0).unwrap().h;
            let hm = Catenary::solve(p, span - e, 400.0).unwrap().h;
            let fd = (hp - hm) / (2.0 * e);
            let k = c.horizontal_stiffness();
            assert!((k - fd).abs() < 1e-4 * fd.abs(), "span {span}: {k} vs {fd}");
        }
    }

    #[test]
    fn slack_beyond_folding_is_refused() {
        assert!(matches!(
            Catenary::solve(paper_line(), 500.0, 400.0),
            Err(CatenaryError::Geometry(_))
        ));
        assert!(Catenary::solve(paper_line(), 100.0, -1.0).is_err());
    }
}
