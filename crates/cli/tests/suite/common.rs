//! Helpers shared by the CLI integration tests: run the built binary and read its output.
#![allow(dead_code)] // each test file uses a different subset

use std::process::{Command, Output};

use faer::Mat;
use serde_json::{Map, Value};

/// Runs `s2c` with `args`.
pub fn s2c(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_s2c"))
        .args(args)
        .output()
        .expect("run s2c")
}

/// stdout as text.
pub fn stdout(o: &Output) -> String {
    String::from_utf8(o.stdout.clone()).unwrap()
}

/// stderr as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8(o.stderr.clone()).unwrap()
}

/// stdout is exactly one JSON object (whatever the exit code).
pub fn json_object(o: &Output) -> Map<String, Value> {
    match serde_json::from_str::<Value>(&stdout(o)) {
        Ok(Value::Object(m)) => m,
        other => panic!("not one JSON object: {other:?}; stderr: {}", stderr(o)),
    }
}

/// Runs `s2c` with `args`, asserts exit code 0 and returns its one JSON object.
pub fn ok_json(args: &[&str]) -> Map<String, Value> {
    let o = s2c(args);
    assert_eq!(o.status.code(), Some(0), "{args:?}: stderr {}", stderr(&o));
    json_object(&o)
}

/// A JSON number.
pub fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// A JSON array of rows as a matrix.
pub fn matrix(v: &Value) -> Mat<f64> {
    let rows = v.as_array().expect("matrix rows");
    let n = rows[0].as_array().unwrap().len();
    Mat::from_fn(rows.len(), n, |i, j| f(&rows[i][j]))
}
