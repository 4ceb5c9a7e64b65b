//! Reading a state-feedback gain `u = K x` from a JSON file (`--gain K.json`).
//!
//! The file is one JSON object with a field `"K"`: a row-major `nu × nx` array of finite
//! numbers (`K ∈ ℝ^{nu×nx}` for the plant it is applied to). The object printed by
//! `s2c synth --json` is accepted as it is: its `"K"` is the gain of the synthesis plant.
//! For a discrete plant that object also has `"K_discrete"`, the gain of the discrete
//! loop (docs/method.md §3), and that field is used instead. Other fields are ignored.
//!
//! # References
//! - docs/method.md §1 (the closed loop `(A + BK, B1, C1 + D12 K, D11)`) and §3 (K_d) of this
//!   project.

use std::path::Path;

use faer::Mat;
use s2c_lti::{Plant, TimeDomain};
use serde_json::Value;

use crate::error::CliError;

/// A gain read from a file, with the field it came from.
#[derive(Debug)]
pub struct Gain {
    /// `K`, `nu × nx`.
    pub k: Mat<f64>,
    /// `"K"` or `"K_discrete"`.
    pub field: &'static str,
}

/// Reads the gain for `plant` from `path`, checking its shape against the plant's
/// `nu × nx` and every entry for finiteness.
pub fn read(path: &Path, plant: &Plant) -> Result<Gain, CliError> {
    let err = |message: String| CliError::Gain {
        path: path.display().to_string(),
        message,
    };
    let obj = read_object(path, "a gain file is {\"K\": [[...], ...]}")?;
    let discrete = matches!(plant.time(), TimeDomain::Discrete { .. });
    // synth's report for a discrete plant: K is the Tustin image's gain, K_discrete the
    // plant's own.
    let field = match obj.get("K_discrete") {
        Some(v) if discrete && !v.is_null() => "K_discrete",
        _ => "K",
    };
    let value = obj.get(field).ok_or_else(|| {
        err("has no field `K` (a gain file is {\"K\": [[...], ...]})".to_string())
    })?;
    let k = matrix(field, value).map_err(err)?;
    let d = plant.dims();
    if (k.nrows(), k.ncols()) != (d.nu, d.nx) {
        return Err(err(format!(
            "field `{field}` is {}x{}, expected nu x nx = {}x{} for plant {}",
            k.nrows(),
            k.ncols(),
            d.nu,
            d.nx,
            plant.name()
        )));
    }
    Ok(Gain { k, field })
}

/// Reads a JSON object from a file under the plant files' read limit (/dev/zero is
/// refused after 64 MiB); `shape` tells the user what the file should look like.
pub(crate) fn read_object(
    path: &Path,
    shape: &str,
) -> Result<serde_json::Map<String, Value>, CliError> {
    let err = |message: String| CliError::Gain {
        path: path.display().to_string(),
        message,
    };
    let text = s2c_lti::json::read_text_capped(path, s2c_lti::json::MAX_INPUT_BYTES).map_err(
        |e| match e {
            s2c_lti::LtiError::Io { source, .. } => err(format!("cannot read it: {source}")),
            other => err(other.to_string()),
        },
    )?;
    let doc: Value =
        serde_json::from_str(&text).map_err(|e| err(format!("not valid JSON: {e} ({shape})")))?;
    match doc {
        Value::Object(obj) => Ok(obj),
        _ => Err(err(format!("not a JSON object ({shape})"))),
    }
}

/// Parses a row-major matrix of finite numbers; the message names `field` and the entry.
pub(crate) fn matrix(field: &str, value: &Value) -> Result<Mat<f64>, String> {
    let rows = match value {
        Value::Array(rows) => rows,
        Value::Null => {
            return Err(format!(
                "field `{field}` is null (the synth run that wrote it found no design)"
            ))
        }
        _ => return Err(format!("field `{field}` is not an array of rows")),
    };
    if rows.is_empty() {
        return Err(format!("field `{field}` has no rows"));
    }
    let mut cells: Vec<Vec<f64>> = Vec::with_capacity(rows.len());
    for (i, row) in rows.iter().enumerate() {
        let Value::Array(row) = row else {
            return Err(format!("field `{field}` row {i} is not an array"));
        };
        let mut r = Vec::with_capacity(row.len());
        for (j, v) in row.iter().enumerate() {
            r.push(entry(v).ok_or_else(|| {
                format!("field `{field}` entry ({i}, {j}) = {v} is not a finite number")
            })?);
        }
        if let Some(first) = cells.first() {
            if r.len() != first.len() {
                return Err(format!(
                    "field `{field}` row {i} has {} entries, row 0 has {}",
                    r.len(),
                    first.len()
                ));
            }
        }
        cells.push(r);
    }
    let (m, n) = (cells.len(), cells[0].len());
    if n == 0 {
        return Err(format!("field `{field}` has empty rows"));
    }
    Ok(Mat::from_fn(m, n, |i, j| cells[i][j]))
}

/// A finite JSON number; strings such as `"nan"` or `"inf"` and other types are refused.
fn entry(v: &Value) -> Option<f64> {
    v.as_f64().filter(|x| x.is_finite())
}
