//! Value references of the FMU's variables. These numbers are part of the FMU's interface:
//! they are stable across versions (new variables get new numbers, none is reused).
//!
//! | vr | type | name | causality | unit |
//! |----|------|------|-----------|------|
//! | 0 | Real | `x` | input | m |
//! | 1 | Real | `v` | input | m/s |
//! | 2 | Real | `a` | input | m/s2 |
//! | 3 | Real | `Fx` | output (= -R) | N |
//! | 4 | Real | `a_used` | output: the acceleration the model is driven with | m/s2 |
//! | 5 | Real | `range_ratio` | output: largest `\|u\| / bound_u` over `u = x, v, a_used`, `bound_u` the largest \|value\| of `u` in the coefficient file's identified range (0 when the file records none) | 1 |
//! | 10 | Integer | `model` | parameter, fixed: the [`ModelKind`] value (1 equivalent, 2 lumped_mass, 3 quasi_static) | |
//! | 11 | Boolean | `use_acceleration_input` | parameter, fixed | |
//! | 100 + i | Real | coefficient `i` of the coefficient file (`a1` is 100) | parameter, tunable | derived |
//!
//! Value references are unique across all types, so a reference of the wrong type is refused
//! as unknown.

/// Offset input `x` [m].
pub const VR_X: u32 = 0;
/// Velocity input `v` [m/s].
pub const VR_V: u32 = 1;
/// Acceleration input `a` [m/s2].
pub const VR_A: u32 = 2;
/// Output `Fx = -R` [N], the force of the lines on the vessel.
pub const VR_FX: u32 = 3;
/// Output `a_used` [m/s2]: the input `a`, or its estimate from `v` when
/// `use_acceleration_input` is false.
pub const VR_A_USED: u32 = 4;
/// Output `range_ratio` [-]: how far the inputs are outside the range the equivalent model
/// was identified on (`> 1`: outside; the FMU warns once per excursion above
/// [`RANGE_WARNING_RATIO`]).
pub const VR_RANGE_RATIO: u32 = 5;
/// `range_ratio` above which the FMU logs a warning (once per excursion: re-armed when the
/// ratio is back at or below 1).
pub const RANGE_WARNING_RATIO: f64 = 1.1;
/// Integer parameter `model`: a [`ModelKind`] value. Declared `Integer` (min/max and the
/// items in its description, from [`ModelKind::ALL`]) rather than `Enumeration`, which
/// libcosim ignores.
pub const VR_MODEL: u32 = 10;
/// Boolean parameter `use_acceleration_input`.
pub const VR_USE_ACCELERATION: u32 = 11;
/// Value reference of coefficient 0 (`a1`); coefficient `i` is `VR_COEFFICIENT0 + i`.
pub const VR_COEFFICIENT0: u32 = 100;

use serde::{Deserialize, Serialize};

/// Which model the FMU runs (the `model` enumeration parameter).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ModelKind {
    /// The identified equivalent-force model (the coefficient file: a memoryless polynomial,
    /// version 1, or the memory model, version 2), item 1.
    Equivalent,
    /// The lumped-mass cable-dynamics model, item 2.
    LumpedMass,
    /// The exact quasi-static catenary reaction at the offset (no dynamics), item 3.
    QuasiStatic,
}

impl ModelKind {
    /// Every kind, in value order: the packager writes `model`'s min, max and description
    /// from this list (a test checks it against [`ModelKind::from_int`]).
    pub const ALL: [ModelKind; 3] = [
        ModelKind::Equivalent,
        ModelKind::LumpedMass,
        ModelKind::QuasiStatic,
    ];

    /// The enumeration value (1, 2 or 3).
    pub fn to_int(self) -> i32 {
        match self {
            ModelKind::Equivalent => 1,
            ModelKind::LumpedMass => 2,
            ModelKind::QuasiStatic => 3,
        }
    }

    /// The kind of an enumeration value, `None` when it is not an item.
    pub fn from_int(v: i32) -> Option<ModelKind> {
        match v {
            1 => Some(ModelKind::Equivalent),
            2 => Some(ModelKind::LumpedMass),
            3 => Some(ModelKind::QuasiStatic),
            _ => None,
        }
    }

    /// The enumeration item's name.
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::Equivalent => "equivalent",
            ModelKind::LumpedMass => "lumped_mass",
            ModelKind::QuasiStatic => "quasi_static",
        }
    }

    /// What the kind runs, in plain text (the packaged `model` description).
    pub fn description(self) -> &'static str {
        match self {
            ModelKind::Equivalent => {
                "identified equivalent-force model of the coefficient file (the polynomial in x, v, a, or the memory model: exact quasi-static force plus an identified remainder with filtered velocities)"
            }
            ModelKind::LumpedMass => "lumped-mass cable dynamics of every line",
            ModelKind::QuasiStatic => "elastic catenary with seabed contact at the offset, no dynamics",
        }
    }
}

/// A Real variable as seen through `fmi2GetReal` / `fmi2SetReal`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RealVar {
    X,
    V,
    A,
    Fx,
    AUsed,
    RangeRatio,
    /// Coefficient `i` of the coefficient file.
    Coefficient(usize),
}

impl RealVar {
    /// The variable of a value reference, given the number of coefficients.
    pub fn from_vr(vr: u32, n_coefficients: usize) -> Option<RealVar> {
        match vr {
            VR_X => Some(RealVar::X),
            VR_V => Some(RealVar::V),
            VR_A => Some(RealVar::A),
            VR_FX => Some(RealVar::Fx),
            VR_A_USED => Some(RealVar::AUsed),
            VR_RANGE_RATIO => Some(RealVar::RangeRatio),
            _ if vr >= VR_COEFFICIENT0 && ((vr - VR_COEFFICIENT0) as usize) < n_coefficients => {
                Some(RealVar::Coefficient((vr - VR_COEFFICIENT0) as usize))
            }
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn all_kinds_listed_in_value_order() {
        let from_ints: Vec<ModelKind> = (-10..1000).filter_map(ModelKind::from_int).collect();
        assert_eq!(from_ints, ModelKind::ALL.to_vec());
        for (i, k) in ModelKind::ALL.iter().enumerate() {
            assert_eq!(k.to_int(), i as i32 + 1);
            assert_eq!(ModelKind::from_int(k.to_int()), Some(*k));
        }
    }
}
