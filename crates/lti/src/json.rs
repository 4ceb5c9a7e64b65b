//! Plants as JSON, in the schema of `data/compleib/README.md`.
//!
//! ```text
//! { "name": "NN1", "source": "COMPleib", "description": "...",
//!   "time": "continuous" | "discrete", "sample_time": null | T,
//!   "dims": {"nx": .., "nw": .., "nu": .., "nz": .., "ny": ..},
//!   "A": [[..], ..], "B1", "B", "C1", "C", "D11", "D12", "D21", "D22" }
//! ```
//!
//! Matrices are row-major nested arrays; `[]` is an empty matrix whose shape (`nx × 0`,
//! `0 × nu`, ...) comes from `dims`. `source`, `description` and `sample_time` may be left
//! out; every other field is required and unknown fields are refused.
//!
//! Reading checks, in order: JSON syntax and field types ([`LtiError::Json`], with the
//! field path such as `"A"` or `"dims.nx"` and serde's line and column), each matrix's
//! rows ([`LtiError::RaggedRow`]), each matrix against `dims` ([`LtiError::Dimension`]),
//! then the checks of [`Plant::new`]. A discrete plant needs a sample time, from the file
//! or from [`PlantReadOptions::sample_time`]; without one it is
//! [`LtiError::MissingSampleTime`].
//!
//! Writing uses the same layout as the bundled files (one matrix row per line) and
//! shortest round-trip number formatting, so save → load gives back an identical plant.
//!
//! [`Plant`] also implements serde's `Serialize` and `Deserialize` in this same schema
//! (matrices as nested row arrays, `[]` for an empty one), so a plant can be a field of
//! a larger serde type. Deserialising runs exactly the checks above, through the same
//! code (`sample_time` must then be in the data for a discrete plant), and reports the
//! [`LtiError`] text as serde's error message. Every entry is finite by construction
//! ([`Plant::new`] refuses NaN and ±∞), so matrices are plain JSON numbers.
//!
//! ```
//! use s2c_lti::{LtiError, Plant, PlantReadOptions};
//! let text = r#"{"name": "tiny", "time": "discrete", "sample_time": null,
//!   "dims": {"nx": 1, "nw": 0, "nu": 1, "nz": 1, "ny": 1},
//!   "A": [[0.5]], "B1": [], "B": [[1.0]], "C1": [[1.0]], "C": [[1.0]],
//!   "D11": [], "D12": [[0.0]], "D21": [], "D22": [[0.0]]}"#;
//! assert!(matches!(Plant::from_json_str(text), Err(LtiError::MissingSampleTime { .. })));
//! let p = Plant::from_json_str_with(text, &PlantReadOptions { sample_time: Some(0.1) }).unwrap();
//! assert_eq!(p.time().sample_time(), Some(0.1));
//! assert_eq!(Plant::from_json_str(&p.to_json_string()).unwrap(), p);
//! ```
//!
//! # References
//! - `data/compleib/README.md` of this project (the schema).
//! - RFC 8259, *The JavaScript Object Notation (JSON) Data Interchange Format*.

use std::fmt::Write as _;
use std::path::Path;

use faer::{Mat, MatRef};
use serde::ser::SerializeSeq;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::error::{LtiError, Result};
use crate::model::{Plant, PlantDims, PlantMatrices, TimeDomain};

/// Options for reading a plant file.
///
/// Serde: `{"sample_time": null | T}`; a missing field takes its default.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct PlantReadOptions {
    /// Sample time for a discrete plant whose file has `"sample_time": null`. Ignored for
    /// continuous plants. If the file gives a sample time as well, the two must agree
    /// (to 1e-12 relative), otherwise reading fails naming `sample_time`.
    #[serde(with = "s2c_json::float_opt")]
    pub sample_time: Option<f64>,
}

#[derive(Deserialize)]
#[serde(rename_all = "lowercase")]
enum RawTime {
    Continuous,
    Discrete,
}

type RawMatrix = Vec<Vec<f64>>;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPlant {
    name: String,
    #[serde(default)]
    source: Option<String>,
    #[serde(default)]
    description: Option<String>,
    time: RawTime,
    #[serde(default, with = "s2c_json::float_opt")]
    sample_time: Option<f64>,
    dims: PlantDims,
    #[serde(rename = "A")]
    a: RawMatrix,
    #[serde(rename = "B1")]
    b1: RawMatrix,
    #[serde(rename = "B")]
    b: RawMatrix,
    #[serde(rename = "C1")]
    c1: RawMatrix,
    #[serde(rename = "C")]
    c: RawMatrix,
    #[serde(rename = "D11")]
    d11: RawMatrix,
    #[serde(rename = "D12")]
    d12: RawMatrix,
    #[serde(rename = "D21")]
    d21: RawMatrix,
    #[serde(rename = "D22")]
    d22: RawMatrix,
}

impl Plant {
    /// Reads a plant from JSON text (see the module docs for the schema and the checks).
    pub fn from_json_str(text: &str) -> Result<Self> {
        Self::from_json_str_with(text, &PlantReadOptions::default())
    }

    /// Reads a plant from JSON text, with a sample time for discrete plants that lack one.
    pub fn from_json_str_with(text: &str, options: &PlantReadOptions) -> Result<Self> {
        // A UTF-8 byte-order mark (as some Windows editors write) is not JSON, but it is
        // not an error of the plant either.
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let raw: RawPlant = serde_json::from_str(text).map_err(|e| json_error(text, &e))?;
        from_raw(raw, options)
    }

    /// Reads a plant from a JSON file.
    pub fn from_json_path(path: impl AsRef<Path>) -> Result<Self> {
        Self::from_json_path_with(path, &PlantReadOptions::default())
    }

    /// Reads a plant from a JSON file, with a sample time for discrete plants that lack
    /// one.
    pub fn from_json_path_with(path: impl AsRef<Path>, options: &PlantReadOptions) -> Result<Self> {
        let path = path.as_ref();
        let text = read_text_capped(path, MAX_INPUT_BYTES)?;
        Self::from_json_str_with(&text, options)
    }

    /// The plant as pretty JSON in the schema of the bundled files (one matrix row per
    /// line, numbers in shortest round-trip form).
    pub fn to_json_string(&self) -> String {
        let mut out = String::from("{\n");
        let q = |s: &str| serde_json::to_string(s).expect("a string always serialises");
        let _ = writeln!(out, "  \"name\": {},", q(self.name()));
        if let Some(s) = self.source() {
            let _ = writeln!(out, "  \"source\": {},", q(s));
        }
        if let Some(s) = self.description() {
            let _ = writeln!(out, "  \"description\": {},", q(s));
        }
        let _ = writeln!(out, "  \"time\": \"{}\",", self.time().label());
        match self.time().sample_time() {
            Some(ts) => {
                let _ = writeln!(out, "  \"sample_time\": {},", num(ts));
            }
            None => out.push_str("  \"sample_time\": null,\n"),
        }
        let d = self.dims();
        let _ = writeln!(
            out,
            "  \"dims\": {{\"nx\": {}, \"nw\": {}, \"nu\": {}, \"nz\": {}, \"ny\": {}}},",
            d.nx, d.nw, d.nu, d.nz, d.ny
        );
        let mats: [(&str, MatRef<'_, f64>); 9] = [
            ("A", self.a()),
            ("B1", self.b1()),
            ("B", self.b()),
            ("C1", self.c1()),
            ("C", self.c()),
            ("D11", self.d11()),
            ("D12", self.d12()),
            ("D21", self.d21()),
            ("D22", self.d22()),
        ];
        for (k, (name, m)) in mats.iter().enumerate() {
            let _ = write!(out, "  \"{name}\": ");
            write_matrix(&mut out, *m);
            out.push_str(if k + 1 < mats.len() { ",\n" } else { "\n" });
        }
        out.push_str("}\n");
        out
    }

    /// Writes [`Plant::to_json_string`] to a file.
    pub fn save_json(&self, path: impl AsRef<Path>) -> Result<()> {
        let path = path.as_ref();
        std::fs::write(path, self.to_json_string()).map_err(|source| LtiError::Io {
            path: path.display().to_string(),
            source,
        })
    }
}

/// A matrix as a nested row array, `[]` when it has no rows or no columns (as
/// [`Plant::to_json_string`] writes it).
struct Rows<'a>(MatRef<'a, f64>);

impl Serialize for Rows<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        let m = self.0;
        let nrows = if m.ncols() == 0 { 0 } else { m.nrows() };
        let mut seq = s.serialize_seq(Some(nrows))?;
        for i in 0..nrows {
            let row: Vec<f64> = (0..m.ncols()).map(|j| m[(i, j)]).collect();
            seq.serialize_element(&row)?;
        }
        seq.end()
    }
}

/// The serde shape of a plant on output: the fields of [`RawPlant`], in the order of the
/// bundled files.
#[derive(Serialize)]
struct PlantOut<'a> {
    name: &'a str,
    #[serde(skip_serializing_if = "Option::is_none")]
    source: Option<&'a str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    description: Option<&'a str>,
    time: &'static str,
    #[serde(with = "s2c_json::float_opt")]
    sample_time: Option<f64>,
    dims: PlantDims,
    #[serde(rename = "A")]
    a: Rows<'a>,
    #[serde(rename = "B1")]
    b1: Rows<'a>,
    #[serde(rename = "B")]
    b: Rows<'a>,
    #[serde(rename = "C1")]
    c1: Rows<'a>,
    #[serde(rename = "C")]
    c: Rows<'a>,
    #[serde(rename = "D11")]
    d11: Rows<'a>,
    #[serde(rename = "D12")]
    d12: Rows<'a>,
    #[serde(rename = "D21")]
    d21: Rows<'a>,
    #[serde(rename = "D22")]
    d22: Rows<'a>,
}

/// The COMPleib schema of the module docs, the same fields as
/// [`Plant::to_json_string`] writes.
impl Serialize for Plant {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        PlantOut {
            name: self.name(),
            source: self.source(),
            description: self.description(),
            time: self.time().label(),
            sample_time: self.time().sample_time(),
            dims: self.dims(),
            a: Rows(self.a()),
            b1: Rows(self.b1()),
            b: Rows(self.b()),
            c1: Rows(self.c1()),
            c: Rows(self.c()),
            d11: Rows(self.d11()),
            d12: Rows(self.d12()),
            d21: Rows(self.d21()),
            d22: Rows(self.d22()),
        }
        .serialize(s)
    }
}

/// The COMPleib schema of the module docs, with the checks of [`Plant::from_json_str`]
/// (the same code); a check that fails is a serde error with the [`LtiError`] text.
impl<'de> Deserialize<'de> for Plant {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        let raw = RawPlant::deserialize(d)?;
        from_raw(raw, &PlantReadOptions::default()).map_err(serde::de::Error::custom)
    }
}

/// Shortest representation that parses back to the same double (ryu via serde_json).
fn num(x: f64) -> String {
    serde_json::to_string(&x).expect("finite doubles serialise")
}

fn write_matrix(out: &mut String, m: MatRef<'_, f64>) {
    if m.nrows() == 0 || m.ncols() == 0 {
        out.push_str("[]");
        return;
    }
    out.push_str("[\n");
    for i in 0..m.nrows() {
        out.push_str("    [");
        for j in 0..m.ncols() {
            if j > 0 {
                out.push_str(", ");
            }
            out.push_str(&num(m[(i, j)]));
        }
        out.push(']');
        out.push_str(if i + 1 < m.nrows() { ",\n" } else { "\n" });
    }
    out.push_str("  ]");
}

fn from_raw(raw: RawPlant, options: &PlantReadOptions) -> Result<Plant> {
    let d = raw.dims;
    let time = match raw.time {
        RawTime::Continuous => {
            if let Some(ts) = raw.sample_time {
                return Err(LtiError::Json {
                    field: Some("sample_time".into()),
                    message: format!("a continuous plant must have sample_time null, found {ts}"),
                    line: 0,
                    column: 0,
                });
            }
            TimeDomain::Continuous
        }
        RawTime::Discrete => {
            let ts = match (raw.sample_time, options.sample_time) {
                (Some(file), Some(given)) => {
                    if (file - given).abs() > 1e-12 * file.abs().max(given.abs()) {
                        return Err(LtiError::Json {
                            field: Some("sample_time".into()),
                            message: format!(
                                "the file gives sample time {file} but {given} was supplied"
                            ),
                            line: 0,
                            column: 0,
                        });
                    }
                    file
                }
                (Some(ts), None) | (None, Some(ts)) => ts,
                (None, None) => return Err(LtiError::MissingSampleTime { name: raw.name }),
            };
            TimeDomain::discrete(ts)?
        }
    };
    let m = PlantMatrices {
        a: to_mat("A", raw.a, (d.nx, d.nx))?,
        b1: to_mat("B1", raw.b1, (d.nx, d.nw))?,
        b: to_mat("B", raw.b, (d.nx, d.nu))?,
        c1: to_mat("C1", raw.c1, (d.nz, d.nx))?,
        c: to_mat("C", raw.c, (d.ny, d.nx))?,
        d11: to_mat("D11", raw.d11, (d.nz, d.nw))?,
        d12: to_mat("D12", raw.d12, (d.nz, d.nu))?,
        d21: to_mat("D21", raw.d21, (d.ny, d.nw))?,
        d22: to_mat("D22", raw.d22, (d.ny, d.nu))?,
    };
    Ok(Plant::new(raw.name, m, time)?
        .with_source(raw.source)
        .with_description(raw.description))
}

/// A nested row array as a matrix of the `expected` shape. `[]` stands for any empty
/// shape; rows of unequal length are [`LtiError::RaggedRow`].
fn to_mat(name: &'static str, rows: RawMatrix, expected: (usize, usize)) -> Result<Mat<f64>> {
    if rows.is_empty() {
        if expected.0 == 0 || expected.1 == 0 {
            return Ok(Mat::zeros(expected.0, expected.1));
        }
        return Err(LtiError::Dimension {
            matrix: name,
            expected,
            actual: (0, 0),
        });
    }
    let ncols = rows[0].len();
    for (i, r) in rows.iter().enumerate() {
        if r.len() != ncols {
            return Err(LtiError::RaggedRow {
                matrix: name.to_string(),
                row: i,
                expected: ncols,
                actual: r.len(),
            });
        }
    }
    if (rows.len(), ncols) != expected {
        return Err(LtiError::Dimension {
            matrix: name,
            expected,
            actual: (rows.len(), ncols),
        });
    }
    Ok(Mat::from_fn(rows.len(), ncols, |i, j| rows[i][j]))
}

/// Turns a serde error into [`LtiError::Json`], naming the field where the error sits.
fn json_error(text: &str, e: &serde_json::Error) -> LtiError {
    let (line, column) = (e.line(), e.column());
    let full = e.to_string();
    let suffix = format!(" at line {line} column {column}");
    let message = full.strip_suffix(&suffix).unwrap_or(&full).to_string();
    let frames = frames_at(text, line, column);
    // For "missing field `x`" / "unknown field `x`" the field is x inside the object that
    // encloses the position; otherwise it is the key path down to the position.
    let named = ["missing field `", "unknown field `", "duplicate field `"]
        .iter()
        .find_map(|p| message.strip_prefix(p))
        .and_then(|rest| rest.split('`').next())
        .map(str::to_string);
    let field = match named {
        Some(name) => {
            let mut path = enclosing_path(&frames);
            path.push(name);
            Some(path.join("."))
        }
        None => {
            let path = key_path(&frames);
            (!path.is_empty()).then(|| path.join("."))
        }
    };
    LtiError::Json {
        field,
        message,
        line,
        column,
    }
}

/// One open JSON container while scanning: an object with the key whose value is being
/// read (if any), or an array.
#[derive(Debug)]
enum Frame {
    Object(Option<String>),
    Array,
}

/// The containers open just before the byte at (line, column) (both 1-based, as serde
/// reports them). A tiny scanner: only strings, `{}[]:,` matter.
fn frames_at(text: &str, line: usize, column: usize) -> Vec<Frame> {
    let bytes = text.as_bytes();
    let mut limit = bytes.len();
    if line >= 1 {
        let mut start = 0;
        let mut l = 1;
        for (i, &b) in bytes.iter().enumerate() {
            if l == line {
                break;
            }
            if b == b'\n' {
                l += 1;
                start = i + 1;
            }
        }
        limit = (start + column.saturating_sub(1)).min(bytes.len());
    }
    let mut stack: Vec<Frame> = Vec::new();
    let mut in_string = false;
    let mut escape = false;
    let mut is_key = false;
    let mut buf: Vec<u8> = Vec::new();
    let mut pending_key: Option<String> = None;
    for &b in &bytes[..limit] {
        if in_string {
            if escape {
                escape = false;
                buf.push(b);
            } else if b == b'\\' {
                escape = true;
            } else if b == b'"' {
                in_string = false;
                if is_key {
                    pending_key = Some(String::from_utf8_lossy(&buf).into_owned());
                }
            } else {
                buf.push(b);
            }
            continue;
        }
        match b {
            b'"' => {
                in_string = true;
                buf.clear();
                is_key = matches!(stack.last(), Some(Frame::Object(None)));
            }
            b':' => {
                if let Some(Frame::Object(key)) = stack.last_mut() {
                    *key = pending_key.take();
                }
            }
            b',' => {
                if let Some(Frame::Object(key)) = stack.last_mut() {
                    *key = None;
                }
            }
            b'{' => stack.push(Frame::Object(None)),
            b'[' => stack.push(Frame::Array),
            b'}' | b']' => {
                stack.pop();
            }
            _ => {}
        }
    }
    // A key read but not yet followed by ':' (e.g. an unknown field) still names the
    // position.
    if let (Some(k), Some(Frame::Object(key @ None))) = (pending_key, stack.last_mut()) {
        *key = Some(k);
    }
    stack
}

fn key_path(frames: &[Frame]) -> Vec<String> {
    frames
        .iter()
        .filter_map(|f| match f {
            Frame::Object(Some(k)) => Some(k.clone()),
            _ => None,
        })
        .collect()
}

fn enclosing_path(frames: &[Frame]) -> Vec<String> {
    let inner = match frames.last() {
        Some(Frame::Object(_)) => &frames[..frames.len() - 1],
        _ => frames,
    };
    key_path(inner)
}

/// The most bytes read from a plant, gain or controller JSON file: 64 MiB. The largest
/// plant the LMI path can take (a few hundred states) is a few MB of JSON, so a larger
/// file is not a plant; an endless one (/dev/zero) is refused here after reading 64 MiB
/// instead of growing to gigabytes.
pub const MAX_INPUT_BYTES: u64 = 64 << 20;

/// Reads a UTF-8 text file of at most `limit` bytes; a longer file (or an endless one) is
/// [`LtiError::TooLarge`] after `limit + 1` bytes have been read, and unreadable bytes are
/// [`LtiError::Io`] naming the path.
pub fn read_text_capped(path: &Path, limit: u64) -> Result<String> {
    use std::io::Read;
    let io = |source: std::io::Error| LtiError::Io {
        path: path.display().to_string(),
        source,
    };
    let file = std::fs::File::open(path).map_err(io)?;
    let mut bytes = Vec::new();
    file.take(limit.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > limit {
        return Err(LtiError::TooLarge {
            path: path.display().to_string(),
            limit,
        });
    }
    String::from_utf8(bytes).map_err(|e| {
        io(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("not UTF-8 text: {e}"),
        ))
    })
}
