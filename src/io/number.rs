//! Numbers in messages: [`Num`] prints an `f64` as Rust's shortest round-trip decimal when that
//! is short (`0`, and magnitudes in `[1e-4, 1e9)`), else in scientific notation, so that an
//! error about `1e300` says `1e300` and not three hundred digits.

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
}
