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

#[cfg(test)]
mod tests {
    use super::*;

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
