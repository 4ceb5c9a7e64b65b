//! # s2c-json
//!
//! The JSON conventions every s2c crate follows, so that a report written by the library,
//! by the `s2c` command-line tool or by another version reads back the same.
//!
//! JSON (RFC 8259) has no infinity and no NaN, and serde_json writes both as `null`, which
//! then fails to read back into an `f64`. Reports do carry such values: the H∞ norm of an
//! unstable loop is +∞, a trial that never settles has settling time +∞, the peak of
//! (s + 1)/(s + 2) is at ω = +∞. The convention is:
//!
//! | value | written as | read from |
//! |---|---|---|
//! | finite x | the number x (shortest round-trip form) | a number |
//! | +∞ | `"inf"` | `"inf"`, `"+inf"`, `"infinity"`, `"+infinity"` (any case) |
//! | −∞ | `"-inf"` | `"-inf"`, `"-infinity"` (any case) |
//! | NaN ("not defined") | `"nan"` | `"nan"` (any case), or `null` |
//!
//! `null` is read as NaN for a plain float only because files of s2c 0.1 wrote NaN that way;
//! nothing is written as `null` except an absent optional value. For `Option<f64>`,
//! `null` is `None`. Use the modules as field attributes:
//!
//! ```
//! use serde::{Deserialize, Serialize};
//! #[derive(Debug, PartialEq, Serialize, Deserialize)]
//! struct Norm {
//!     #[serde(with = "s2c_json::float")]
//!     value: f64,
//!     #[serde(with = "s2c_json::float_opt")]
//!     peak: Option<f64>,
//! }
//! let n = Norm { value: f64::INFINITY, peak: None };
//! let text = serde_json::to_string(&n).unwrap();
//! assert_eq!(text, r#"{"value":"inf","peak":null}"#);
//! assert_eq!(serde_json::from_str::<Norm>(&text).unwrap(), n);
//! ```
//!
//! [`SCHEMA_VERSION`] is the version of the report layout; each report type carries it in a
//! `schema_version` field.
//!
//! # References
//! - RFC 8259, *The JavaScript Object Notation (JSON) Data Interchange Format*, §6.
//! - serde, "Custom serialization: `#[serde(with = "module")]`".
#![warn(missing_docs)]

use std::fmt;

use serde::de::{self, DeserializeOwned, Visitor};
use serde::{Deserializer, Serialize, Serializer};

/// Version of the JSON layout of s2c's reports (design, verification, controller
/// artifact, batch results). Raised when a field changes meaning or is removed; adding a
/// field does not raise it.
pub const SCHEMA_VERSION: u32 = 1;

/// Serialises `x` to JSON, reads it back, and checks that the value read writes the same
/// text again (which also compares NaN fields, as `"nan"`, and every float bit for bit).
/// Returns the value read and the text, or what went wrong.
///
/// ```
/// let (back, text) = s2c_json::round_trip(&vec![1.5_f64, 2.0]).unwrap();
/// assert_eq!(back, vec![1.5, 2.0]);
/// assert_eq!(text, "[1.5,2.0]");
/// ```
pub fn round_trip<T: Serialize + DeserializeOwned>(x: &T) -> Result<(T, String), String> {
    let text = serde_json::to_string(x).map_err(|e| format!("cannot serialise: {e}"))?;
    let back: T = serde_json::from_str(&text).map_err(|e| format!("{e}: {text}"))?;
    let again = serde_json::to_string(&back).map_err(|e| format!("cannot serialise: {e}"))?;
    if again != text {
        return Err(format!("written again differently:\n{text}\n{again}"));
    }
    Ok((back, text))
}

/// The text form of a non-finite float, or `None` for a finite one.
pub fn non_finite_str(v: f64) -> Option<&'static str> {
    if v.is_nan() {
        Some("nan")
    } else if v == f64::INFINITY {
        Some("inf")
    } else if v == f64::NEG_INFINITY {
        Some("-inf")
    } else {
        None
    }
}

/// Parses the text forms of the table in the crate docs (`"inf"`, `"-infinity"`, `"NaN"`,
/// ...); any other text is `None`.
pub fn parse_non_finite(s: &str) -> Option<f64> {
    match s.trim().to_ascii_lowercase().as_str() {
        "inf" | "+inf" | "infinity" | "+infinity" => Some(f64::INFINITY),
        "-inf" | "-infinity" => Some(f64::NEG_INFINITY),
        "nan" => Some(f64::NAN),
        _ => None,
    }
}

/// A float as a `serde_json::Value`-like choice for callers that build JSON by hand: the
/// number itself when finite, else its text form (crate docs).
pub fn float_value<S: Serializer>(v: f64, s: S) -> Result<S::Ok, S::Error> {
    match non_finite_str(v) {
        None => s.serialize_f64(v),
        Some(t) => s.serialize_str(t),
    }
}

struct FloatVisitor {
    null_is_nan: bool,
}

impl<'de> Visitor<'de> for FloatVisitor {
    type Value = f64;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(r#"a number, or one of "inf", "-inf", "nan""#)
    }

    fn visit_f64<E: de::Error>(self, v: f64) -> Result<f64, E> {
        Ok(v)
    }

    fn visit_i64<E: de::Error>(self, v: i64) -> Result<f64, E> {
        Ok(v as f64)
    }

    fn visit_u64<E: de::Error>(self, v: u64) -> Result<f64, E> {
        Ok(v as f64)
    }

    fn visit_str<E: de::Error>(self, v: &str) -> Result<f64, E> {
        parse_non_finite(v).ok_or_else(|| {
            let shown: String = v.chars().take(40).collect();
            E::invalid_value(de::Unexpected::Str(&shown), &self)
        })
    }

    fn visit_unit<E: de::Error>(self) -> Result<f64, E> {
        if self.null_is_nan {
            Ok(f64::NAN)
        } else {
            Err(E::invalid_type(de::Unexpected::Unit, &self))
        }
    }
}

/// `#[serde(with = "s2c_json::float")]` for an `f64` field (crate docs).
pub mod float {
    use super::*;

    /// Writes the number, or `"inf"`, `"-inf"`, `"nan"`.
    pub fn serialize<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        float_value(*v, s)
    }

    /// Reads a number, a text form of the crate docs, or `null` as NaN.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        d.deserialize_any(FloatVisitor { null_is_nan: true })
    }
}

/// `#[serde(with = "s2c_json::float_opt")]` for an `Option<f64>` field: `null` is `None`.
pub mod float_opt {
    use super::*;

    /// Writes `null` for `None`, else as [`float`](super::float).
    pub fn serialize<S: Serializer>(v: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
        match v {
            None => s.serialize_none(),
            Some(x) => float_value(*x, s),
        }
    }

    /// Reads `null` as `None`, else as [`float`](super::float) (so `"nan"` is `Some(NaN)`).
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
        struct OptVisitor;
        impl<'de> Visitor<'de> for OptVisitor {
            type Value = Option<f64>;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(r#"null, a number, or one of "inf", "-inf", "nan""#)
            }
            fn visit_none<E: de::Error>(self) -> Result<Self::Value, E> {
                Ok(None)
            }
            fn visit_unit<E: de::Error>(self) -> Result<Self::Value, E> {
                Ok(None)
            }
            fn visit_some<D: Deserializer<'de>>(self, d: D) -> Result<Self::Value, D::Error> {
                d.deserialize_any(FloatVisitor { null_is_nan: false })
                    .map(Some)
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Self::Value, E> {
                Ok(Some(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Self::Value, E> {
                Ok(Some(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Self::Value, E> {
                Ok(Some(v as f64))
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<Self::Value, E> {
                FloatVisitor { null_is_nan: false }.visit_str(v).map(Some)
            }
        }
        d.deserialize_option(OptVisitor)
    }
}

/// `#[serde(with = "s2c_json::float_vec")]` for a `Vec<f64>` field whose entries may be
/// non-finite.
pub mod float_vec {
    use super::*;
    use serde::ser::SerializeSeq;

    struct One(f64);
    impl serde::Serialize for One {
        fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            float_value(self.0, s)
        }
    }
    struct OneDe(f64);
    impl<'de> serde::Deserialize<'de> for OneDe {
        fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
            super::float::deserialize(d).map(OneDe)
        }
    }

    /// Writes each entry as [`float`](super::float).
    pub fn serialize<S: Serializer>(v: &[f64], s: S) -> Result<S::Ok, S::Error> {
        let mut seq = s.serialize_seq(Some(v.len()))?;
        for x in v {
            seq.serialize_element(&One(*x))?;
        }
        seq.end()
    }

    /// Reads each entry as [`float`](super::float).
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
        let v: Vec<OneDe> = serde::Deserialize::deserialize(d)?;
        Ok(v.into_iter().map(|x| x.0).collect())
    }
}
