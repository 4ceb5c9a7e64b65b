//! Writing results: text or exactly one JSON object on stdout, or a file.

use std::io::Write;
use std::path::Path;

use crate::error::CliError;

/// Writes `text` to stdout as it is.
pub fn stdout(text: &str) -> Result<(), CliError> {
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())
        .and_then(|_| out.flush())
        .map_err(CliError::Stdout)
}

/// Writes one line to stderr (progress, notes, errors). A stderr that cannot be written
/// (closed pipe, full disk, closed descriptor) is ignored: these lines are commentary,
/// and losing them must neither panic, as `eprintln!` does, nor lose the result on
/// stdout.
pub fn stderr_line(line: &str) {
    let mut err = std::io::stderr().lock();
    let _ = writeln!(err, "{line}").and_then(|_| err.flush());
}

/// Writes one JSON value (an object) to stdout, pretty, with a final newline.
pub fn json(value: &impl serde::Serialize) -> Result<(), CliError> {
    let mut s = serde_json::to_string_pretty(value)
        .map_err(|e| CliError::Stdout(std::io::Error::other(e)))?;
    s.push('\n');
    stdout(&s)
}

/// Writes `text` to a file.
pub fn file(path: &Path, text: &str) -> Result<(), CliError> {
    std::fs::write(path, text).map_err(|source| CliError::WriteFile {
        path: path.display().to_string(),
        source,
    })
}

/// A float as JSON in the convention of `s2c-json`: finite values are numbers, `+∞` is the
/// string `"inf"`, `−∞` is `"-inf"` and NaN ("not defined", such as the peak frequency of
/// an unstable system) is `"nan"`, as the library's reports write them.
pub fn number(v: f64) -> serde_json::Value {
    match s2c_json::non_finite_str(v) {
        None => serde_json::Value::from(v),
        Some(t) => serde_json::Value::from(t),
    }
}
