//! Odd monomial bases `x^i v^j a^k` of the equivalent-force model.
//!
//! A term is an exponent triple `[i, j, k]` meaning `x^i v^j a^k` (x [m], v [m/s], a [m/s2]);
//! its coefficient has units N / (m^i (m/s)^j (m/s2)^k).
//!
//! Numbering (shown to users as `a1..aN`):
//! * order 3 ([`ORDER3`]): docs/method.md's a1..a13 exactly: a1 x, a2 x^3, a3 v, a4 a, a5 x^2 v,
//!   a6 x v^2, a7 x^2 a, a8 x a^2, a9 a^3, a10 v^2 a, a11 v a^2, a12 v^3, a13 x v a;
//! * order 5 ([`odd_terms`]`(5)`): a1..a13 as order 3, then a14..a34 the 21 fifth-degree
//!   monomials in lexicographic order of descending x exponent, then descending v exponent:
//!   a14 x^5, a15 x^4 v, a16 x^4 a, a17 x^3 v^2, a18 x^3 v a, a19 x^3 a^2, a20 x^2 v^3, ...,
//!   a33 v a^4, a34 a^5.
//!
//! Only odd total degrees 1, 3, 5 are accepted: the systems are symmetric (docs/method.md), so an
//! even term would model an asymmetry the identification cannot justify.

use crate::model::Surge;
use std::fmt;

/// An exponent triple `[i, j, k]`: the monomial `x^i v^j a^k`.
pub type Term = [u8; 3];

/// Largest accepted total degree.
pub const MAX_DEGREE: u8 = 5;

/// docs/method.md's third-order terms a1..a13, in its numbering.
pub const ORDER3: [Term; 13] = [
    [1, 0, 0], // a1  x
    [3, 0, 0], // a2  x^3
    [0, 1, 0], // a3  v
    [0, 0, 1], // a4  a
    [2, 1, 0], // a5  x^2 v
    [1, 2, 0], // a6  x v^2
    [2, 0, 1], // a7  x^2 a
    [1, 0, 2], // a8  x a^2
    [0, 0, 3], // a9  a^3
    [0, 2, 1], // a10 v^2 a
    [0, 1, 2], // a11 v a^2
    [0, 3, 0], // a12 v^3
    [1, 1, 1], // a13 x v a
];

/// The full odd basis of `order` 1, 3 or 5 in the documented numbering (3, 13 or 34 terms);
/// `None` for any other order.
pub fn odd_terms(order: u8) -> Option<Vec<Term>> {
    match order {
        1 => Some(vec![[1, 0, 0], [0, 1, 0], [0, 0, 1]]),
        3 => Some(ORDER3.to_vec()),
        5 => {
            let mut t = ORDER3.to_vec();
            for i in (0..=5u8).rev() {
                for j in (0..=5 - i).rev() {
                    t.push([i, j, 5 - i - j]);
                }
            }
            Some(t)
        }
        _ => None,
    }
}

/// Total degree `i + j + k`.
pub fn degree(t: Term) -> u8 {
    t[0] + t[1] + t[2]
}

/// Readable monomial, e.g. `x^2 v`, `x v a`, `a^3`.
pub fn monomial(t: Term) -> String {
    let mut parts = Vec::new();
    for (name, e) in ["x", "v", "a"].iter().zip(t) {
        match e {
            0 => {}
            1 => parts.push(name.to_string()),
            _ => parts.push(format!("{name}^{e}")),
        }
    }
    if parts.is_empty() {
        "1".into()
    } else {
        parts.join(" ")
    }
}

/// SI unit of the coefficient of `t`, e.g. `N/m`, `N s/m`, `kg`-like `N s2/m`.
pub fn coefficient_unit(t: Term) -> String {
    // x^i v^j a^k has unit m^(i+j+k) s^-(j+2k); the coefficient is N over that.
    let m = degree(t);
    let s = t[1] + 2 * t[2];
    let mut u = String::from("N");
    if s > 0 {
        u.push_str(&if s == 1 {
            " s".into()
        } else {
            format!(" s^{s}")
        });
    }
    if m > 0 {
        u.push_str(&if m == 1 {
            "/m".into()
        } else {
            format!("/m^{m}")
        });
    }
    u
}

/// The default name of the term at 0-based position `index`: `a{index + 1}`.
pub fn default_name(index: usize) -> String {
    format!("a{}", index + 1)
}

/// The name of `t` in the documented order-5 numbering (`a1..a34`).
pub fn canonical_name(t: Term) -> Option<String> {
    odd_terms(5)?.iter().position(|&u| u == t).map(default_name)
}

/// Why a term list cannot be used.
#[derive(Clone, Debug, PartialEq)]
pub struct BasisError(pub String);

impl fmt::Display for BasisError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for BasisError {}

/// Check a term list: non-empty, each term of odd total degree at most [`MAX_DEGREE`],
/// no duplicates.
pub fn check_terms(terms: &[Term]) -> Result<(), BasisError> {
    if terms.is_empty() {
        return Err(BasisError("the model has no terms".into()));
    }
    for (n, &t) in terms.iter().enumerate() {
        let d = degree(t);
        if d > MAX_DEGREE {
            return Err(BasisError(format!(
                "term {} ({}) has degree {d}; at most {MAX_DEGREE} is supported",
                n + 1,
                monomial(t)
            )));
        }
        if d.is_multiple_of(2) {
            return Err(BasisError(format!(
                "term {} ({}) has even degree {d}; only odd terms (degree 1, 3, 5) are \
                 allowed for a symmetric system",
                n + 1,
                monomial(t)
            )));
        }
        if terms[..n].contains(&t) {
            return Err(BasisError(format!(
                "term {} ({}) appears twice",
                n + 1,
                monomial(t)
            )));
        }
    }
    Ok(())
}

/// Powers `[q^0, q^1, ..., q^5, 0, 0]` (length 8 so that an index masked with `& 7` needs no
/// bounds check).
#[inline(always)]
fn powers(q: f64) -> [f64; 8] {
    let q2 = q * q;
    let q3 = q2 * q;
    [1.0, q, q2, q3, q2 * q2, q3 * q2, 0.0, 0.0]
}

/// A validated term list, ready for fast evaluation.
#[derive(Clone, Debug, PartialEq)]
pub struct Basis {
    terms: Vec<Term>,
}

impl Basis {
    /// Validate `terms` ([`check_terms`]).
    pub fn new(terms: Vec<Term>) -> Result<Basis, BasisError> {
        check_terms(&terms)?;
        Ok(Basis { terms })
    }

    /// The terms.
    pub fn terms(&self) -> &[Term] {
        &self.terms
    }

    /// Number of terms.
    pub fn len(&self) -> usize {
        self.terms.len()
    }

    /// Always false (a basis has at least one term).
    pub fn is_empty(&self) -> bool {
        self.terms.is_empty()
    }

    /// Values of every monomial at `s`, written to `row` (length [`Basis::len`]).
    pub fn row(&self, s: Surge, row: &mut [f64]) {
        let (px, pv, pa) = (powers(s.x), powers(s.v), powers(s.a));
        for (r, t) in row.iter_mut().zip(&self.terms) {
            *r = px[(t[0] & 7) as usize] * pv[(t[1] & 7) as usize] * pa[(t[2] & 7) as usize];
        }
    }

    /// `sum_n c_n x^i_n v^j_n a^k_n`: the polynomial with coefficients `c` at `s`.
    /// No allocation, no branching on the terms: a powers table then a dot product, summed in
    /// four interleaved partial sums (term `n` into sum `n mod 4`, then
    /// `(s0 + s1) + (s2 + s3)`) to break the floating-point add dependency chain.
    #[inline]
    pub fn dot(&self, c: &[f64], s: Surge) -> f64 {
        let (px, pv, pa) = (powers(s.x), powers(s.v), powers(s.a));
        let term = |cn: f64, t: &Term| {
            cn * px[(t[0] & 7) as usize] * pv[(t[1] & 7) as usize] * pa[(t[2] & 7) as usize]
        };
        let n = c.len().min(self.terms.len());
        let (c, terms) = (&c[..n], &self.terms[..n]);
        let mut acc = [0.0f64; 4];
        let mut cc = c.chunks_exact(4);
        let mut tc = terms.chunks_exact(4);
        for (c4, t4) in (&mut cc).zip(&mut tc) {
            for q in 0..4 {
                acc[q] += term(c4[q], &t4[q]);
            }
        }
        for (q, (cn, t)) in cc.remainder().iter().zip(tc.remainder()).enumerate() {
            acc[q] += term(*cn, t);
        }
        (acc[0] + acc[1]) + (acc[2] + acc[3])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn order_counts_and_numbering() {
        assert_eq!(odd_terms(3).unwrap().len(), 13);
        let t5 = odd_terms(5).unwrap();
        assert_eq!(t5.len(), 34);
        check_terms(&t5).unwrap();
        assert_eq!(t5[13], [5, 0, 0]);
        assert_eq!(t5[14], [4, 1, 0]);
        assert_eq!(t5[33], [0, 0, 5]);
        assert_eq!(monomial(ORDER3[12]), "x v a");
        assert_eq!(monomial(ORDER3[9]), "v^2 a");
        assert_eq!(canonical_name([0, 3, 0]).unwrap(), "a12");
        assert_eq!(coefficient_unit([1, 0, 0]), "N/m");
        assert_eq!(coefficient_unit([0, 0, 1]), "N s^2/m");
    }

    #[test]
    fn bad_terms_refused() {
        assert!(check_terms(&[[2, 0, 0]]).unwrap_err().0.contains("even"));
        assert!(check_terms(&[[7, 0, 0]])
            .unwrap_err()
            .0
            .contains("degree 7"));
        assert!(check_terms(&[[1, 0, 0], [1, 0, 0]])
            .unwrap_err()
            .0
            .contains("twice"));
        assert!(check_terms(&[]).is_err());
    }

    #[test]
    fn dot_matches_direct_evaluation() {
        let b = Basis::new(odd_terms(5).unwrap()).unwrap();
        let c: Vec<f64> = (0..b.len()).map(|n| 1.0 + n as f64 * 0.37).collect();
        let s = Surge {
            x: 1.3,
            v: -0.7,
            a: 0.45,
        };
        let direct: f64 = b
            .terms()
            .iter()
            .zip(&c)
            .map(|(t, cn)| {
                cn * s.x.powi(t[0] as i32) * s.v.powi(t[1] as i32) * s.a.powi(t[2] as i32)
            })
            .sum();
        assert!((b.dot(&c, s) - direct).abs() < 1e-12 * direct.abs());
        let mut row = vec![0.0; b.len()];
        b.row(s, &mut row);
        let via_row: f64 = row.iter().zip(&c).map(|(r, c)| r * c).sum();
        assert!((via_row - direct).abs() < 1e-12 * direct.abs());
    }
}
