//! Whether every floating-point number in a serialisable value is finite: a serde
//! [`Serializer`] that visits the value and stops at the first NaN or infinity. Used on
//! deserialized FMU states, so that a model never restores a non-finite number, whatever its
//! state type.

use serde::ser::{self, Serialize, Serializer};
use std::fmt;

/// True when no `f32`/`f64` inside `value` is NaN or infinite.
pub fn all_finite<T: Serialize + ?Sized>(value: &T) -> bool {
    value.serialize(&mut Check).is_ok()
}

struct Check;

#[derive(Debug)]
struct NonFinite;

impl fmt::Display for NonFinite {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("non-finite number")
    }
}

impl std::error::Error for NonFinite {}

impl ser::Error for NonFinite {
    fn custom<T: fmt::Display>(_: T) -> Self {
        NonFinite
    }
}

type R = Result<(), NonFinite>;

/// Scalars other than floats: nothing to check.
macro_rules! ignore {
    ($($f:ident: $t:ty),*) => {
        $(fn $f(self, _: $t) -> R { Ok(()) })*
    };
}

impl Serializer for &mut Check {
    type Ok = ();
    type Error = NonFinite;
    type SerializeSeq = Self;
    type SerializeTuple = Self;
    type SerializeTupleStruct = Self;
    type SerializeTupleVariant = Self;
    type SerializeMap = Self;
    type SerializeStruct = Self;
    type SerializeStructVariant = Self;

    ignore!(serialize_bool: bool, serialize_i8: i8, serialize_i16: i16, serialize_i32: i32,
        serialize_i64: i64, serialize_u8: u8, serialize_u16: u16, serialize_u32: u32,
        serialize_u64: u64, serialize_char: char, serialize_str: &str, serialize_bytes: &[u8],
        serialize_unit_struct: &'static str);

    fn serialize_f32(self, v: f32) -> R {
        if v.is_finite() {
            Ok(())
        } else {
            Err(NonFinite)
        }
    }
    fn serialize_f64(self, v: f64) -> R {
        if v.is_finite() {
            Ok(())
        } else {
            Err(NonFinite)
        }
    }
    fn serialize_none(self) -> R {
        Ok(())
    }
    fn serialize_some<T: Serialize + ?Sized>(self, v: &T) -> R {
        v.serialize(self)
    }
    fn serialize_unit(self) -> R {
        Ok(())
    }
    fn serialize_unit_variant(self, _: &'static str, _: u32, _: &'static str) -> R {
        Ok(())
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(self, _: &'static str, v: &T) -> R {
        v.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        v: &T,
    ) -> R {
        v.serialize(self)
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Self, NonFinite> {
        Ok(self)
    }
    fn serialize_tuple(self, _: usize) -> Result<Self, NonFinite> {
        Ok(self)
    }
    fn serialize_tuple_struct(self, _: &'static str, _: usize) -> Result<Self, NonFinite> {
        Ok(self)
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self, NonFinite> {
        Ok(self)
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Self, NonFinite> {
        Ok(self)
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Self, NonFinite> {
        Ok(self)
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self, NonFinite> {
        Ok(self)
    }
}

/// The compound types: check every element.
macro_rules! elements {
    ($($tr:ident :: $f:ident),*) => {
        $(impl ser::$tr for &mut Check {
            type Ok = ();
            type Error = NonFinite;
            fn $f<T: Serialize + ?Sized>(&mut self, v: &T) -> R {
                v.serialize(&mut **self)
            }
            fn end(self) -> R {
                Ok(())
            }
        })*
    };
}

elements!(
    SerializeSeq::serialize_element,
    SerializeTuple::serialize_element,
    SerializeTupleStruct::serialize_field,
    SerializeTupleVariant::serialize_field
);

impl ser::SerializeMap for &mut Check {
    type Ok = ();
    type Error = NonFinite;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, k: &T) -> R {
        k.serialize(&mut **self)
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, v: &T) -> R {
        v.serialize(&mut **self)
    }
    fn end(self) -> R {
        Ok(())
    }
}

macro_rules! fields {
    ($($tr:ident),*) => {
        $(impl ser::$tr for &mut Check {
            type Ok = ();
            type Error = NonFinite;
            fn serialize_field<T: Serialize + ?Sized>(&mut self, _: &'static str, v: &T) -> R {
                v.serialize(&mut **self)
            }
            fn end(self) -> R {
                Ok(())
            }
        })*
    };
}

fields!(SerializeStruct, SerializeStructVariant);

#[cfg(test)]
mod tests {
    use super::all_finite;
    use serde::Serialize;

    #[derive(Serialize)]
    struct S {
        a: f64,
        v: Vec<(u8, Option<f64>)>,
        e: E,
    }
    #[derive(Serialize)]
    enum E {
        Unit,
        Tuple(f32, f64),
    }

    #[test]
    fn finds_a_nan_anywhere() {
        let ok = S {
            a: 1.0,
            v: vec![(1, Some(2.0)), (2, None)],
            e: E::Unit,
        };
        assert!(all_finite(&ok));
        assert!(!all_finite(&S { a: f64::NAN, ..ok }));
        let deep = S {
            a: 0.0,
            v: vec![(1, Some(f64::INFINITY))],
            e: E::Unit,
        };
        assert!(!all_finite(&deep));
        let var = S {
            a: 0.0,
            v: vec![],
            e: E::Tuple(1.0, f64::NEG_INFINITY),
        };
        assert!(!all_finite(&var));
        assert!(all_finite(&S {
            a: 0.0,
            v: vec![],
            e: E::Tuple(1.0, 2.0)
        }));
    }
}
