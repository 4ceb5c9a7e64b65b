//! Helpers shared by the integration tests: reading the reference JSON files and
//! comparing matrices.
#![allow(dead_code)]

use faer::{Mat, MatRef};
use serde_json::Value;

/// Reads a test data file (see tests/data/README.md for the sources).
pub fn data(name: &str) -> Value {
    let path = format!("{}/tests/data/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    serde_json::from_str(&text).unwrap()
}

/// A row-major nested JSON array as a matrix.
pub fn mat(v: &Value) -> Mat<f64> {
    let rows = v.as_array().unwrap();
    let nr = rows.len();
    let nc = if nr == 0 {
        0
    } else {
        rows[0].as_array().unwrap().len()
    };
    Mat::from_fn(nr, nc, |i, j| rows[i][j].as_f64().unwrap())
}

/// Frobenius norm.
pub fn fro(m: MatRef<'_, f64>) -> f64 {
    let mut s = 0.0;
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            s += m[(i, j)] * m[(i, j)];
        }
    }
    s.sqrt()
}

/// Normwise relative difference `‖x − y‖_F / ‖y‖_F` (absolute when `y = 0`).
pub fn rel(x: MatRef<'_, f64>, y: MatRef<'_, f64>) -> f64 {
    assert_eq!(
        (x.nrows(), x.ncols()),
        (y.nrows(), y.ncols()),
        "shape mismatch"
    );
    let d = fro((x - y).as_ref());
    let n = fro(y);
    if n == 0.0 {
        d
    } else {
        d / n
    }
}

/// Largest entrywise absolute difference.
pub fn max_abs_diff(x: MatRef<'_, f64>, y: MatRef<'_, f64>) -> f64 {
    assert_eq!(
        (x.nrows(), x.ncols()),
        (y.nrows(), y.ncols()),
        "shape mismatch"
    );
    let mut m = 0.0_f64;
    for j in 0..x.ncols() {
        for i in 0..x.nrows() {
            m = m.max((x[(i, j)] - y[(i, j)]).abs());
        }
    }
    m
}
