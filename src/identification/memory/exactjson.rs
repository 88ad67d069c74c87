//! JSON text to a [`serde_json::Value`] with every number parsed by Rust's correctly rounded
//! `str::parse::<f64>` (integers that fit `u64`/`i64` kept as integers), so that each f64 that
//! serde_json wrote (shortest round-trip form) reads back bit-identical. serde_json's default
//! parser (without `float_roundtrip`) may be one ulp off on some 17-digit numbers. The text is
//! first validated by serde_json, so this parser only needs to handle valid JSON.

use serde_json::{Map, Number, Value};

/// Parse valid JSON `text` (errors are serde_json's).
pub fn parse(text: &str) -> Result<Value, serde_json::Error> {
    serde_json::from_str::<serde::de::IgnoredAny>(text)?;
    let mut p = Parser {
        b: text.as_bytes(),
        s: text,
        i: 0,
    };
    Ok(p.value())
}

struct Parser<'t> {
    b: &'t [u8],
    s: &'t str,
    i: usize,
}

impl Parser<'_> {
    fn ws(&mut self) {
        while self.i < self.b.len() && self.b[self.i].is_ascii_whitespace() {
            self.i += 1;
        }
    }

    fn string(&mut self) -> String {
        let start = self.i;
        self.i += 1;
        while self.b[self.i] != b'"' {
            self.i += if self.b[self.i] == b'\\' { 2 } else { 1 };
        }
        self.i += 1;
        serde_json::from_str(&self.s[start..self.i]).expect("a validated JSON string")
    }

    fn value(&mut self) -> Value {
        self.ws();
        match self.b[self.i] {
            b'{' => {
                self.i += 1;
                let mut map = Map::new();
                loop {
                    self.ws();
                    if self.b[self.i] == b'}' {
                        self.i += 1;
                        return Value::Object(map);
                    }
                    if self.b[self.i] == b',' {
                        self.i += 1;
                        self.ws();
                    }
                    let key = self.string();
                    self.ws();
                    self.i += 1; // ':'
                    let v = self.value();
                    map.insert(key, v);
                }
            }
            b'[' => {
                self.i += 1;
                let mut arr = Vec::new();
                loop {
                    self.ws();
                    match self.b[self.i] {
                        b']' => {
                            self.i += 1;
                            return Value::Array(arr);
                        }
                        b',' => self.i += 1,
                        _ => arr.push(self.value()),
                    }
                }
            }
            b'"' => Value::String(self.string()),
            b't' => {
                self.i += 4;
                Value::Bool(true)
            }
            b'f' => {
                self.i += 5;
                Value::Bool(false)
            }
            b'n' => {
                self.i += 4;
                Value::Null
            }
            _ => {
                let start = self.i;
                while self.i < self.b.len()
                    && matches!(
                        self.b[self.i],
                        b'-' | b'+' | b'.' | b'e' | b'E' | b'0'..=b'9'
                    )
                {
                    self.i += 1;
                }
                let t = &self.s[start..self.i];
                if let Ok(u) = t.parse::<u64>() {
                    Value::Number(u.into())
                } else if let Ok(i) = t.parse::<i64>() {
                    Value::Number(i.into())
                } else {
                    let f: f64 = t.parse().expect("a validated JSON number");
                    Number::from_f64(f).map_or(Value::Null, Value::Number)
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_exact_and_structure_kept() {
        let xs: [f64; 5] = [
            0.1 + 0.2,
            1.0 / 3.0,
            -2.2250738585072014e-308,
            9007199254740993.0,
            1e300,
        ];
        let text = serde_json::to_string(&serde_json::json!({
            "a": xs, "b": {"c": "q\"\\u00e9", "d": [true, false, null, 3, -4]}
        }))
        .unwrap();
        let v = parse(&text).unwrap();
        for (k, x) in xs.iter().enumerate() {
            assert_eq!(v["a"][k].as_f64().unwrap().to_bits(), x.to_bits());
        }
        assert_eq!(v["b"]["c"], "q\"\\u00e9");
        assert_eq!(v["b"]["d"], serde_json::json!([true, false, null, 3, -4]));
        assert!(parse("{").is_err());
    }
}
