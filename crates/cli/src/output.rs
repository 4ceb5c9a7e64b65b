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

/// Writes `text` to a file atomically: a temporary file in the same directory, renamed
/// over the target, so a failed write leaves the old file (if any) whole and no fragment.
pub fn file(path: &Path, text: &str) -> Result<(), CliError> {
    s2c::codegen::write_atomic(path, text.as_bytes()).map_err(|source| CliError::WriteFile {
        path: path.display().to_string(),
        source,
    })
}

/// The directory a file `path` is written into (`.` for a bare file name).
fn parent_dir(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// Whether a file can be created in `dir`: a probe file is created and removed again,
/// which is what the atomic write itself will need (permission bits alone do not say it,
/// e.g. for root or on a read-only mount).
fn probe_writable(dir: &Path) -> Result<(), String> {
    let probe = dir.join(format!(".s2c-tmp-probe-{}", std::process::id()));
    match std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&probe)
    {
        Ok(_) => {
            let _ = std::fs::remove_file(&probe);
            Ok(())
        }
        Err(e) => Err(format!(
            "cannot create a file in the directory {}: {e}",
            dir.display()
        )),
    }
}

/// Checks, before any work, that `path` (given by `flag`) can be written as a result
/// file: it is not a directory nor a device, pipe or socket (a file is replaced by a
/// rename, which must not replace such a node), and its directory exists and accepts a
/// new file.
pub fn check_file(flag: &'static str, path: &Path) -> Result<(), CliError> {
    let refuse = |reason: String| CliError::OutputPath {
        flag,
        path: path.display().to_string(),
        reason,
    };
    match std::fs::metadata(path) {
        Ok(m) if m.is_dir() => {
            return Err(refuse(
                "is a directory; give a file name such as out.md".into(),
            ))
        }
        Ok(m) if !m.is_file() => {
            return Err(refuse(
                "is not a regular file (a device, pipe or socket); give a file path".into(),
            ))
        }
        _ => {}
    }
    let parent = parent_dir(path);
    if !parent.is_dir() {
        return Err(refuse(if parent.exists() {
            format!("{} is not a directory", parent.display())
        } else {
            format!("the directory {} does not exist", parent.display())
        }));
    }
    probe_writable(parent).map_err(refuse)
}

/// Checks, before any work, that `dir` (given by `flag`) can hold result files: an
/// existing directory that accepts a new file, or a path whose nearest existing ancestor
/// is such a directory (it is created later).
pub fn check_dir(flag: &'static str, dir: &Path) -> Result<(), CliError> {
    let refuse = |reason: String| CliError::OutputPath {
        flag,
        path: dir.display().to_string(),
        reason,
    };
    if dir.exists() {
        return if dir.is_dir() {
            probe_writable(dir).map_err(refuse)
        } else {
            Err(refuse("exists and is not a directory".into()))
        };
    }
    let ancestor = dir
        .ancestors()
        .skip(1)
        .find(|a| !a.as_os_str().is_empty() && a.exists())
        .unwrap_or(Path::new("."));
    if !ancestor.is_dir() {
        return Err(refuse(format!("{} is not a directory", ancestor.display())));
    }
    probe_writable(ancestor).map_err(refuse)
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
