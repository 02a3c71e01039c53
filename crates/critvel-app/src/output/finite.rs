//! The output layer's one check that every number written is finite: a NaN or an infinity
//! that reaches a CSV table ([`non_finite_text`], from `CsvFile::row`) or a summary
//! ([`first_non_finite`], from `emit_summary`) is a numerical failure ([`NumericalFailure`], exit
//! code 4), never a `NaN` cell or a `null` in place of a number. `None` stays an empty cell or
//! `null`: those mean "no value" by design (a stop band, no crossing).

use std::fmt;

use serde::ser;
use serde::Serialize;

/// A computed number that is not finite reached an output file: the run stops, and no output
/// folder is written. `main` maps it to exit code 4.
#[derive(Debug)]
pub struct NumericalFailure(pub String);

impl fmt::Display for NumericalFailure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "numerical failure: {} (the computation produced a number that is not finite; \
             nothing was written, the output folder is as it was)",
            self.0
        )
    }
}

impl std::error::Error for NumericalFailure {}

/// Whether a CSV field, as formatted, is a number that is not finite (`NaN`, `inf`, `-inf`:
/// how Rust writes them, whatever the precision).
pub fn non_finite_text(field: &[u8]) -> bool {
    std::str::from_utf8(field)
        .ok()
        .and_then(|s| s.parse::<f64>().ok())
        .is_some_and(|v| !v.is_finite())
}

/// The path (`critical.speed`, `daf[3].daf`) of the first number of `value` that is not
/// finite, if any.
pub fn first_non_finite(value: &impl Serialize) -> Option<String> {
    let mut checker = Checker {
        path: Vec::new(),
        found: None,
    };
    // The checker's only error is `Found`; other serialisation errors are left to serde_json.
    let _ = value.serialize(&mut checker);
    checker.found
}

/// Walks a value through serde, remembering where it is.
struct Checker {
    path: Vec<String>,
    found: Option<String>,
}

impl Checker {
    fn float(&mut self, v: f64) -> Result<(), Found> {
        if v.is_finite() {
            return Ok(());
        }
        let mut path = String::new();
        for part in &self.path {
            if !part.starts_with('[') && !path.is_empty() {
                path.push('.');
            }
            path.push_str(part);
        }
        self.found = Some(format!(
            "{} = {v}",
            if path.is_empty() { "value" } else { &path }
        ));
        Err(Found)
    }

    fn nested<T: Serialize + ?Sized>(&mut self, part: String, value: &T) -> Result<(), Found> {
        self.path.push(part);
        let r = value.serialize(&mut *self);
        self.path.pop();
        r
    }
}

/// The checker's error: a non-finite number was found (and recorded).
#[derive(Debug)]
struct Found;

impl fmt::Display for Found {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a number is not finite")
    }
}

impl std::error::Error for Found {}

impl ser::Error for Found {
    fn custom<T: fmt::Display>(_: T) -> Self {
        Found
    }
}

/// A map key as text, for the path (a string key as is, anything else `?`).
fn key_text<K: Serialize + ?Sized>(key: &K) -> String {
    match serde_json::to_value(key) {
        Ok(serde_json::Value::String(s)) => s,
        Ok(v) => v.to_string(),
        Err(_) => "?".to_string(),
    }
}

/// Index counters for sequences: pushed on `serialize_seq` and friends.
impl<'a> ser::Serializer for &'a mut Checker {
    type Ok = ();
    type Error = Found;
    type SerializeSeq = Seq<'a>;
    type SerializeTuple = Seq<'a>;
    type SerializeTupleStruct = Seq<'a>;
    type SerializeTupleVariant = Seq<'a>;
    type SerializeMap = Seq<'a>;
    type SerializeStruct = Seq<'a>;
    type SerializeStructVariant = Seq<'a>;

    fn serialize_f64(self, v: f64) -> Result<(), Found> {
        self.float(v)
    }
    fn serialize_f32(self, v: f32) -> Result<(), Found> {
        self.float(f64::from(v))
    }
    fn serialize_bool(self, _: bool) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_i8(self, _: i8) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_i16(self, _: i16) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_i32(self, _: i32) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_i64(self, _: i64) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_u8(self, _: u8) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_u16(self, _: u16) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_u32(self, _: u32) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_u64(self, _: u64) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_char(self, _: char) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_str(self, _: &str) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_bytes(self, _: &[u8]) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_none(self) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_some<T: Serialize + ?Sized>(self, value: &T) -> Result<(), Found> {
        value.serialize(self)
    }
    fn serialize_unit(self) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_unit_struct(self, _: &'static str) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_unit_variant(self, _: &'static str, _: u32, _: &'static str) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        value: &T,
    ) -> Result<(), Found> {
        value.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        value: &T,
    ) -> Result<(), Found> {
        self.nested(variant.to_string(), value)
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Seq<'a>, Found> {
        Ok(Seq::new(self))
    }
    fn serialize_tuple(self, _: usize) -> Result<Seq<'a>, Found> {
        Ok(Seq::new(self))
    }
    fn serialize_tuple_struct(self, _: &'static str, _: usize) -> Result<Seq<'a>, Found> {
        Ok(Seq::new(self))
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Seq<'a>, Found> {
        Ok(Seq::new(self))
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Seq<'a>, Found> {
        Ok(Seq::new(self))
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Seq<'a>, Found> {
        Ok(Seq::new(self))
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Seq<'a>, Found> {
        Ok(Seq::new(self))
    }
}

/// A compound value being walked: its elements are numbered, its fields named.
struct Seq<'a> {
    checker: &'a mut Checker,
    index: usize,
    key: String,
}

impl<'a> Seq<'a> {
    fn new(checker: &'a mut Checker) -> Self {
        Self {
            checker,
            index: 0,
            key: String::new(),
        }
    }

    fn element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Found> {
        let part = format!("[{}]", self.index);
        self.index += 1;
        self.checker.nested(part, value)
    }
}

impl ser::SerializeSeq for Seq<'_> {
    type Ok = ();
    type Error = Found;
    fn serialize_element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Found> {
        self.element(value)
    }
    fn end(self) -> Result<(), Found> {
        Ok(())
    }
}

impl ser::SerializeTuple for Seq<'_> {
    type Ok = ();
    type Error = Found;
    fn serialize_element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Found> {
        self.element(value)
    }
    fn end(self) -> Result<(), Found> {
        Ok(())
    }
}

impl ser::SerializeTupleStruct for Seq<'_> {
    type Ok = ();
    type Error = Found;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Found> {
        self.element(value)
    }
    fn end(self) -> Result<(), Found> {
        Ok(())
    }
}

impl ser::SerializeTupleVariant for Seq<'_> {
    type Ok = ();
    type Error = Found;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Found> {
        self.element(value)
    }
    fn end(self) -> Result<(), Found> {
        Ok(())
    }
}

impl ser::SerializeMap for Seq<'_> {
    type Ok = ();
    type Error = Found;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, key: &T) -> Result<(), Found> {
        self.key = key_text(key);
        Ok(())
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Found> {
        let part = std::mem::take(&mut self.key);
        self.checker.nested(part, value)
    }
    fn end(self) -> Result<(), Found> {
        Ok(())
    }
}

impl ser::SerializeStruct for Seq<'_> {
    type Ok = ();
    type Error = Found;
    fn serialize_field<T: Serialize + ?Sized>(
        &mut self,
        key: &'static str,
        value: &T,
    ) -> Result<(), Found> {
        self.checker.nested(key.to_string(), value)
    }
    fn end(self) -> Result<(), Found> {
        Ok(())
    }
}

impl ser::SerializeStructVariant for Seq<'_> {
    type Ok = ();
    type Error = Found;
    fn serialize_field<T: Serialize + ?Sized>(
        &mut self,
        key: &'static str,
        value: &T,
    ) -> Result<(), Found> {
        self.checker.nested(key.to_string(), value)
    }
    fn end(self) -> Result<(), Found> {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Serialize)]
    struct Row {
        speed: f64,
        note: Option<f64>,
    }

    #[derive(Serialize)]
    struct Summary {
        title: &'static str,
        rows: Vec<Row>,
        map: std::collections::BTreeMap<String, f64>,
    }

    #[test]
    fn finds_the_first_non_finite_number_and_its_path_but_not_none() {
        let mut s = Summary {
            title: "t",
            rows: vec![
                Row {
                    speed: 1.0,
                    note: None,
                },
                Row {
                    speed: 2.0,
                    note: Some(f64::NAN),
                },
            ],
            map: [("a".to_string(), 1.0)].into_iter().collect(),
        };
        assert_eq!(first_non_finite(&s).as_deref(), Some("rows[1].note = NaN"));
        s.rows[1].note = None;
        assert_eq!(first_non_finite(&s), None);
        s.map.insert("b".to_string(), f64::NEG_INFINITY);
        assert_eq!(first_non_finite(&s).as_deref(), Some("map.b = -inf"));
    }

    #[test]
    fn non_finite_text_is_what_rust_writes_for_nan_and_infinity() {
        for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for text in [v.to_string(), format!("{v:.6e}"), format!("{v:.3}")] {
                assert!(non_finite_text(text.as_bytes()), "{text}");
            }
        }
        for text in ["", "0.5", "1e-7", "-3.0e2", "x", "true", "site 7"] {
            assert!(!non_finite_text(text.as_bytes()), "{text}");
        }
    }
}
