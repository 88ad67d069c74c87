//! The remainder's monomials over the declared variables `x` [m], `v` [m/s], `a` [m/s2],
//! `z_1..z_m` [m/s] (the filtered velocities): a term is an exponent tuple of length `3 + m`,
//! `x^e0 v^e1 a^e2 z_1^e3 ...`, of total degree at most [`MAX_DEGREE`]; its coefficient has
//! units N over the monomial's units. Even terms (the constant, `x^2`, ...) are allowed: they
//! model an asymmetric system (`R_qs(x) + R_qs(-x) != 0`).

use crate::identification::basis::ORDER3;

/// Largest total degree of a memory-model term.
pub const MAX_DEGREE: u32 = 5;

/// Names of the variables for `m` filters: `x, v, a, z1..zm`.
pub fn variable_names(m: usize) -> Vec<String> {
    let mut v: Vec<String> = ["x", "v", "a"].iter().map(|s| s.to_string()).collect();
    v.extend((1..=m).map(|k| format!("z{k}")));
    v
}

/// Readable monomial, e.g. `z1 x^2`, `1` for the constant.
pub fn monomial(t: &[u8]) -> String {
    let names = variable_names(t.len().saturating_sub(3));
    let mut parts = Vec::new();
    // z's first, as the issue writes them (`z x`, `z x^2`).
    let order: Vec<usize> = (3..t.len()).chain(0..3.min(t.len())).collect();
    for i in order {
        match t[i] {
            0 => {}
            1 => parts.push(names[i].clone()),
            e => parts.push(format!("{}^{e}", names[i])),
        }
    }
    if parts.is_empty() {
        "1".into()
    } else {
        parts.join(" ")
    }
}

/// Check a term list for `m` filters: non-empty, every tuple of length `3 + m`, total degree at
/// most [`MAX_DEGREE`], no duplicates.
pub fn check_terms(terms: &[Vec<u8>], m: usize) -> Result<(), String> {
    if terms.is_empty() {
        return Err("the model has no terms".into());
    }
    for (n, t) in terms.iter().enumerate() {
        if t.len() != 3 + m {
            return Err(format!(
                "term {} has {} exponents; {} variables are declared",
                n + 1,
                t.len(),
                3 + m
            ));
        }
        let d: u32 = t.iter().map(|&e| e as u32).sum();
        if d > MAX_DEGREE {
            return Err(format!(
                "term {} ({}) has degree {d}; at most {MAX_DEGREE} is supported",
                n + 1,
                monomial(t)
            ));
        }
        if terms[..n].contains(t) {
            return Err(format!("term {} ({}) appears twice", n + 1, monomial(t)));
        }
    }
    Ok(())
}

/// The value of monomial `t` at the variables `vars` (same length).
#[inline]
pub fn eval_monomial(t: &[u8], vars: &[f64]) -> f64 {
    let mut p = 1.0;
    for (&e, &q) in t.iter().zip(vars) {
        for _ in 0..e {
            p *= q;
        }
    }
    p
}

/// Variables a [`Monomials`] program evaluates over.
pub const MONOMIAL_VARIABLES: usize = 16;

/// A term list compiled for evaluation: `sum_n c_n phi_n(vars)`, bit-identical to
/// `sum c_n eval_monomial(t_n, vars)` (the same products in the same order, the same sum).
///
/// A term's factor list is its variables in order, each repeated by its exponent
/// (`x^2 z1` = `x, x, z1`), the order of [`eval_monomial`]'s products `((1 x) x) z1`; the
/// product is written out for each degree (`1 x` is `x` exactly), so that no loop runs per
/// factor and the terms, independent of each other, overlap in the pipeline.
#[derive(Clone, Debug, PartialEq)]
pub struct Monomials {
    /// Each term's degree and factor list (the first `degree` entries).
    terms: Vec<(u8, [u8; MAX_DEGREE as usize])>,
}

impl Monomials {
    /// The program of `terms` ([`check_terms`]'s: each of degree at most [`MAX_DEGREE`], over
    /// at most [`MONOMIAL_VARIABLES`] variables; a memory model has at most 3 + 8).
    pub fn new(terms: &[Vec<u8>]) -> Result<Monomials, String> {
        if let Some(t) = terms.iter().find(|t| t.len() > MONOMIAL_VARIABLES) {
            return Err(format!(
                "a term over {} variables; at most {MONOMIAL_VARIABLES} are supported",
                t.len()
            ));
        }
        let terms = terms
            .iter()
            .map(|t| {
                let mut f = [0u8; MAX_DEGREE as usize];
                let mut d = 0;
                for (i, &e) in t.iter().enumerate() {
                    for _ in 0..e {
                        f[d] = i as u8;
                        d += 1;
                    }
                }
                (d as u8, f)
            })
            .collect();
        Ok(Monomials { terms })
    }

    /// `sum_n coefficients[n] phi_n(vars)` for `N` points at once: `vars[i][l]` is variable
    /// `i` at point `l` (the variables in order, zero beyond the terms'). Each point's result
    /// is bit-identical to evaluating it alone (`N = 1`): the same products and sum per lane,
    /// which the compiler runs in vector registers for `N > 1`.
    #[inline(always)]
    pub fn eval<const N: usize>(
        &self,
        vars: &[[f64; N]; MONOMIAL_VARIABLES],
        coefficients: &[f64],
    ) -> [f64; N] {
        // `Iterator::sum`'s fold (from -0.0), so that one lane is the sum of its products.
        let mut sum = [-0.0; N];
        for (&(d, f), c) in self.terms.iter().zip(coefficients) {
            let p = product(vars, d, &f);
            for l in 0..N {
                sum[l] += c * p[l];
            }
        }
        sum
    }

    /// [`Monomials::eval`] with two coefficient lists at once (`(sum a_n phi_n, sum b_n
    /// phi_n)`), the products computed once; each sum bit-identical to its own `eval`.
    #[inline(always)]
    pub fn eval_pair<const N: usize>(
        &self,
        vars: &[[f64; N]; MONOMIAL_VARIABLES],
        a: &[f64],
        b: &[f64],
    ) -> ([f64; N], [f64; N]) {
        let (mut sa, mut sb) = ([-0.0; N], [-0.0; N]);
        for (&(d, f), (ca, cb)) in self.terms.iter().zip(a.iter().zip(b)) {
            let p = product(vars, d, &f);
            for l in 0..N {
                sa[l] += ca * p[l];
                sb[l] += cb * p[l];
            }
        }
        (sa, sb)
    }
}

/// One term's product at the `N` points: degree `d`, factor list `f` ([`Monomials`]).
#[inline(always)]
fn product<const N: usize>(
    vars: &[[f64; N]; MONOMIAL_VARIABLES],
    d: u8,
    f: &[u8; MAX_DEGREE as usize],
) -> [f64; N] {
    let mul = |a: [f64; N], b: &[f64; N]| -> [f64; N] { std::array::from_fn(|l| a[l] * b[l]) };
    // The mask keeps the index inside `vars` (no bounds check; `Monomials::new` refuses more
    // variables).
    let q = |k: usize| &vars[f[k] as usize % MONOMIAL_VARIABLES];
    match d {
        0 => [1.0; N],
        1 => *q(0),
        2 => mul(*q(0), q(1)),
        3 => mul(mul(*q(0), q(1)), q(2)),
        4 => mul(mul(mul(*q(0), q(1)), q(2)), q(3)),
        _ => mul(mul(mul(mul(*q(0), q(1)), q(2)), q(3)), q(4)),
    }
}

/// The partial derivative of monomial `t` at `vars` with respect to variable `k`:
/// `t_k q_k^(t_k - 1) prod_{l != k} q_l^(t_l)` (0 when `t_k = 0`).
pub fn monomial_partial(t: &[u8], vars: &[f64], k: usize) -> f64 {
    let Some(&ek) = t.get(k) else { return 0.0 };
    if ek == 0 {
        return 0.0;
    }
    let mut p = f64::from(ek);
    for (l, (&e, &q)) in t.iter().zip(vars).enumerate() {
        let e = if l == k { e - 1 } else { e };
        for _ in 0..e {
            p *= q;
        }
    }
    p
}

/// The identification's default term set for `m` filters: docs/method.md's order-3 odd terms in
/// `(x, v, a)` (a1..a13), then for each filter `z_k, z_k x, z_k x^2`, then, when `even`, the
/// constant and the even monomials of degree 2 in `(x, v, a)` (`x^2, v^2, a^2, x v, x a, v a`).
pub fn default_terms(m: usize, even: bool) -> Vec<Vec<u8>> {
    let pad = |t: [u8; 3]| {
        let mut v = t.to_vec();
        v.resize(3 + m, 0);
        v
    };
    let mut terms: Vec<Vec<u8>> = ORDER3.iter().map(|&t| pad(t)).collect();
    for k in 0..m {
        for xe in 0..=2u8 {
            let mut t = pad([xe, 0, 0]);
            t[3 + k] = 1;
            terms.push(t);
        }
    }
    if even {
        for t in [
            [0, 0, 0],
            [2, 0, 0],
            [0, 2, 0],
            [0, 0, 2],
            [1, 1, 0],
            [1, 0, 1],
            [0, 1, 1],
        ] {
            terms.push(pad(t));
        }
    }
    terms
}

/// The products of each filter state with the motion, for `m` filters: `z_k^3`, `z_k^2`,
/// `z_k v`, `z_k v^2`, `z_k^2 v`, `z_k a` (a line of a spread: the in-line remainder's
/// dependence on the filtered velocity is not linear; docs/validation.md, "Where spread8's
/// error comes from").
pub fn filter_product_terms(m: usize) -> Vec<Vec<u8>> {
    let mut terms = Vec::with_capacity(6 * m);
    for k in 0..m {
        for (z, v, a) in [
            (3, 0, 0),
            (2, 0, 0),
            (1, 1, 0),
            (1, 2, 0),
            (2, 1, 0),
            (1, 0, 1),
        ] {
            let mut t = vec![0u8; 3 + m];
            t[1] = v;
            t[2] = a;
            t[3 + k] = z;
            terms.push(t);
        }
    }
    terms
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every monomial of degree 1 to 3 in 8 variables (164 terms) and the degree-5 ones of
    /// 3 variables, in an order that mixes degrees: the same bits as the direct sum.
    #[test]
    fn monomial_program_is_bit_identical() {
        let mut terms = Vec::new();
        for a in 0..8 {
            for b in a..=8 {
                for c in b..=8 {
                    let mut t = vec![0u8; 8];
                    for i in [a, b, c] {
                        if i < 8 {
                            t[i] += 1;
                        }
                    }
                    if t.iter().any(|&e| e > 0) && !terms.contains(&t) {
                        terms.push(t);
                    }
                }
            }
        }
        for t in [[5, 0, 0], [0, 3, 2], [1, 2, 2], [2, 0, 3], [0, 0, 5]] {
            let mut t = t.to_vec();
            t.resize(8, 0);
            terms.push(t);
        }
        terms.reverse();
        check_terms(&terms, 5).unwrap();
        let p = Monomials::new(&terms).unwrap();
        let c: Vec<f64> = (0..terms.len())
            .map(|n| (n as f64 * 0.71).sin() * 1e3)
            .collect();
        for k in 0..100 {
            // Three points side by side, each against its direct sum.
            let mut vars = [[0.0; 3]; MONOMIAL_VARIABLES];
            for (i, v) in vars.iter_mut().take(8).enumerate() {
                *v = std::array::from_fn(|l| ((k * 8 + i + 31 * l) as f64 * 0.37).cos() * 3.0);
            }
            let got = p.eval(&vars, &c);
            for (l, got) in got.iter().enumerate() {
                let point: Vec<f64> = vars[..8].iter().map(|v| v[l]).collect();
                let direct: f64 = terms
                    .iter()
                    .zip(&c)
                    .map(|(t, c)| c * eval_monomial(t, &point))
                    .sum();
                assert_eq!(got.to_bits(), direct.to_bits());
            }
        }
        // The constant term.
        let one = Monomials::new(&[vec![0, 0, 0]]).unwrap();
        assert_eq!(one.eval(&[[2.0]; MONOMIAL_VARIABLES], &[5.0]), [5.0]);
        assert!(Monomials::new(&[vec![0; MONOMIAL_VARIABLES + 1]]).is_err());
    }

    #[test]
    fn default_set_and_names() {
        let t = default_terms(2, false);
        assert_eq!(t.len(), 13 + 6);
        check_terms(&t, 2).unwrap();
        assert_eq!(monomial(&t[13]), "z1");
        assert_eq!(monomial(&t[15]), "z1 x^2");
        assert_eq!(monomial(&t[18]), "z2 x^2");
        let e = default_terms(2, true);
        assert_eq!(e.len(), 26);
        assert_eq!(monomial(&e[19]), "1");
        assert!(check_terms(&[vec![1, 0, 0]], 2).is_err());
        assert!(check_terms(&[vec![6, 0, 0]], 0).is_err());
        assert!(check_terms(&[vec![1, 0, 0], vec![1, 0, 0]], 0).is_err());
        assert_eq!(eval_monomial(&[2, 0, 0, 1], &[3.0, 9.0, 9.0, 0.5]), 4.5);
    }
}
