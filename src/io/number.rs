//! Numbers as text.
//!
//! * In messages, [`Num`] prints an `f64` as Rust's shortest round-trip decimal when that is
//!   short (`0`, and magnitudes in `[1e-4, 1e9)`), else in scientific notation, so that an
//!   error about `1e300` says `1e300` and not three hundred digits.
//! * In data files, [`push_decimal`] appends exactly the text of Rust's `{}` (the shortest
//!   decimal that reads back to the same `f64`, never an exponent) several times faster than
//!   `write!`: the digits come from the `zmij` crate (Schubfach: the shortest digits that read
//!   back to the same `f64`, the closest of them to the exact value, which are the digits `{}`
//!   prints), laid out here as `{}` lays them out. The two differ only where two candidates are
//!   equally close (a tie: `zmij` takes the even digit, `{}` the one away from zero), which
//!   needs an exact binary value with at most 18 significant decimal digits (`0.5`, `1080`,
//!   `2^-25`, `1658206780088562.25`); those few take `write!`'s path
//!   ([`exact_digits_at_most_18`]).

use std::fmt;

/// An `f64` for a message (see the module docs). Non-finite values print as `NaN`, `inf`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Num(pub f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let v = self.0;
        let a = v.abs();
        if !v.is_finite() || v == 0.0 || (1e-4..1e9).contains(&a) {
            write!(f, "{v}")
        } else {
            write!(f, "{v:e}")
        }
    }
}

/// A point or vector `[x, y, z]` for a message, each component as [`Num`].
pub struct Vec3(pub [f64; 3]);

impl fmt::Display for Vec3 {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let [x, y, z] = self.0;
        write!(f, "[{}, {}, {}]", Num(x), Num(y), Num(z))
    }
}

/// Append `v` to `out` as `format!("{v}")` would (see the module docs): `-0`, `1080`,
/// `0.00025`, `1000...0` (no exponent), `NaN`, `inf`.
pub fn push_decimal(out: &mut String, v: f64) {
    if !v.is_finite() || exact_digits_at_most_18(v) {
        use std::fmt::Write;
        let _ = write!(out, "{v}");
        return;
    }
    let mut buf = zmij::Buffer::new();
    let text = buf.format_finite(v);
    // `text` is `[-]int[.frac]` (as `{}` writes it, but for a `.0` suffix) or, outside
    // zmij's plain range, `[-]d[.frac]e[+-]exp` with one nonzero digit `d` before the point.
    let Some((mantissa, exp)) = text.split_once('e') else {
        out.push_str(text.strip_suffix(".0").unwrap_or(text));
        return;
    };
    let exp: i32 = exp.trim_start_matches('+').parse().unwrap_or(0);
    let (negative, mantissa) = match mantissa.strip_prefix('-') {
        Some(m) => (true, m),
        None => (false, mantissa),
    };
    let (lead, frac) = mantissa.split_once('.').unwrap_or((mantissa, ""));
    if negative {
        out.push('-');
    }
    if exp < 0 {
        out.push_str("0.");
        push_zeros(out, (-exp - 1) as usize);
        out.push_str(lead);
        out.push_str(frac);
    } else if exp as usize >= frac.len() {
        out.push_str(lead);
        out.push_str(frac);
        push_zeros(out, exp as usize - frac.len());
    } else {
        let (a, b) = frac.split_at(exp as usize);
        out.push_str(lead);
        out.push_str(a);
        out.push('.');
        out.push_str(b);
    }
}

/// Append `n` zeros.
fn push_zeros(out: &mut String, mut n: usize) {
    const ZEROS: &str = "0000000000000000000000000000000000000000000000000000000000000000";
    while n > 0 {
        let k = n.min(ZEROS.len());
        out.push_str(&ZEROS[..k]);
        n -= k;
    }
}

/// Whether the exact value of `v` (`m 2^e`, `m` odd) written in decimal has at most 18
/// significant digits, or is too large to tell cheaply (`e > 74`): only such values can be a
/// tie between two shortest decimals (module docs). For `e < 0` the digits are those of
/// `m 5^-e` (odd, so no trailing zero); for `e >= 0` those of the integer `m 2^e` without its
/// trailing zeros. Zero is not (it has no tie).
fn exact_digits_at_most_18(v: f64) -> bool {
    const LIMIT: u64 = 1_000_000_000_000_000_000;
    let bits = v.to_bits() & !(1 << 63);
    let (biased, fraction) = ((bits >> 52) as i32, bits & ((1 << 52) - 1));
    let (mut m, mut e) = if biased == 0 {
        (fraction, -1074)
    } else {
        (fraction | 1 << 52, biased - 1075)
    };
    if m == 0 {
        return false;
    }
    let zeros = m.trailing_zeros();
    m >>= zeros;
    e += zeros as i32;
    if e < -26 {
        // 5^26 > 1e18: most measured values (magnitudes under 1e7) end here.
        return false;
    }
    if e < 0 {
        let mut digits = m;
        for _ in 0..-e {
            digits *= 5;
            if digits >= LIMIT {
                return false;
            }
        }
        return true;
    }
    if e > 74 {
        return true;
    }
    // At most 2^127 (`m < 2^53`, `e <= 74`); its trailing zeros are at most `e` (each needs a
    // factor 2 of 2^e and a 5 of `m`).
    let mut n = u128::from(m) << e;
    while n % 10 == 0 {
        n /= 10;
    }
    n < u128::from(LIMIT)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_and_exact() {
        let cases = [
            (0.0, "0"),
            (-0.0, "-0"),
            (1.5, "1.5"),
            (-1080.0, "-1080"),
            (0.0001, "0.0001"),
            (123456789.0, "123456789"),
            (1e9, "1e9"),
            (1e300, "1e300"),
            (-2.5e-7, "-2.5e-7"),
            (f64::NAN, "NaN"),
            (f64::NEG_INFINITY, "-inf"),
        ];
        for (v, want) in cases {
            assert_eq!(Num(v).to_string(), want, "{v:?}");
        }
        // Scientific notation is still the exact shortest round-trip value.
        let v = 1.234_567_890_123_456_7e300;
        assert_eq!(Num(v).to_string().parse::<f64>().unwrap(), v);
        assert_eq!(Vec3([1.0, -1e12, 0.5]).to_string(), "[1, -1e12, 0.5]");
    }

    fn decimal(v: f64) -> String {
        let mut s = String::new();
        push_decimal(&mut s, v);
        s
    }

    #[test]
    fn decimal_is_the_text_of_display_at_the_edges() {
        let mut cases = vec![
            0.0,
            -0.0,
            1.0,
            -1080.0,
            0.1,
            0.3,
            2.0 / 3.0,
            1e-4,
            2.5e-7,
            1e15,
            1e16,
            1e17,
            1e21,
            1e22,
            1e23,
            123_456_789.0,
            8.333_333_333_333_333e-3,
            f64::MAX,
            f64::MIN,
            f64::MIN_POSITIVE,
            f64::EPSILON,
            5e-324,
            -5e-324,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        // Powers of two (the rounding interval is asymmetric there) and their neighbours.
        for e in -1074..=1023 {
            let p = 2f64.powi(e);
            cases.extend([
                p,
                f64::from_bits(p.to_bits() + 1),
                f64::from_bits(p.to_bits() - 1),
            ]);
        }
        // Powers of ten and their neighbours.
        for e in -323..=308 {
            let p: f64 = format!("1e{e}").parse().unwrap();
            cases.extend([
                p,
                f64::from_bits(p.to_bits() + 1),
                f64::from_bits(p.to_bits() - 1),
            ]);
        }
        for v in cases {
            assert_eq!(decimal(v), format!("{v}"), "{:#x}", v.to_bits());
        }
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(20_000))]
        #[test]
        fn decimal_is_the_text_of_display(bits in proptest::prelude::any::<u64>()) {
            let v = f64::from_bits(bits);
            proptest::prop_assert_eq!(decimal(v), format!("{v}"));
        }

        #[test]
        fn decimal_of_a_measured_value_is_the_text_of_display(v in -1e7f64..1e7) {
            proptest::prop_assert_eq!(decimal(v), format!("{v}"));
        }
    }
}
