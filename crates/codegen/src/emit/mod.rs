//! The emitters: one function per language from a checked [`ControllerArtifact`] to files.
//!
//! Each emitted file computes u_i = Σ_j K_ij x_j (i < nu, j < nx), summed in index order
//! from 0.0, with K written as exact float literals, and carries the certificate text of
//! [`crate::doc`]. Nothing allocates at run time in the Rust and C output.
//!
//! # References
//! - Issue 7 of this project, "Build" item 3 (s2c-codegen).
//! - S2C paper, §"CodeGen" (the Python `HInfController` class).

mod c;
mod python;
mod rust;

use std::fmt;
use std::path::Path;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::artifact::ControllerArtifact;
use crate::error::CodegenError;
use crate::text::{clean_name, float_literal, ident_stem};

/// Target language of [`emit`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum Language {
    /// A `no_std`-compatible Rust module with an in-file test.
    Rust,
    /// A pure-Python module with the class `HInfController`.
    Python,
    /// A C99 header and source file.
    C,
}

impl Language {
    /// All languages, in a fixed order.
    pub const ALL: [Language; 3] = [Language::Rust, Language::Python, Language::C];

    /// The name accepted by [`FromStr`]: `rust`, `python` or `c`.
    pub fn name(self) -> &'static str {
        match self {
            Language::Rust => "rust",
            Language::Python => "python",
            Language::C => "c",
        }
    }
}

impl fmt::Display for Language {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Language {
    type Err = CodegenError;

    /// `rust`, `python` or `c`, ignoring ASCII case and surrounding spaces.
    ///
    /// ```
    /// use s2c_codegen::Language;
    /// assert_eq!("Python".parse::<Language>()?, Language::Python);
    /// assert!("fortran".parse::<Language>().is_err());
    /// # Ok::<(), s2c_codegen::CodegenError>(())
    /// ```
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "rust" | "rs" => Ok(Language::Rust),
            "python" | "py" => Ok(Language::Python),
            "c" => Ok(Language::C),
            _ => Err(CodegenError::UnknownLanguage {
                given: crate::text::comment_text(s),
            }),
        }
    }
}

/// One emitted file: a plain file name and its text.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct GeneratedFile {
    /// File name without directories, e.g. `nn1_controller.rs`.
    pub name: String,
    /// The file's contents.
    pub contents: String,
}

/// Emit the controller of `artifact` in `language` (after [`ControllerArtifact::validate`]).
///
/// Files: Rust `<stem>_controller.rs`; Python `<stem>_controller.py`; C
/// `<stem>_controller.h` and `<stem>_controller.c`, where `<stem>` is the plant name in
/// lowercase with every character outside `[a-z0-9]` replaced by `_`.
///
/// ```
/// use s2c_codegen::*;
/// let cert = CertificateSummary {
///     gamma: 1.5, gamma_certified: 1.5015, hinf_recomputed: 1.49, decay_rate: 0.25,
///     max_re_eig: -0.5, psi_max_eig: -1e-7, x_min_eig: 0.2, certified: true,
///     certified_image: true, discrete_spectral_radius: None, discrete_hinf: None,
///     reason: None,
/// };
/// let a = ControllerArtifact::new("NN1", &plant_hash(b"{}"), vec![vec![-1.0, -2.0]],
///     SampleTime::Continuous, cert, vec![], "s2c 0.1.0", "2026-12-14")?;
/// let files = emit(&a, Language::C)?;
/// assert_eq!(files[0].name, "nn1_controller.h");
/// assert!(files[1].contents.contains("-1.0, -2.0"));
/// # Ok::<(), CodegenError>(())
/// ```
pub fn emit(
    artifact: &ControllerArtifact,
    language: Language,
) -> Result<Vec<GeneratedFile>, CodegenError> {
    artifact.validate()?;
    let stem = format!(
        "{}_controller",
        ident_stem(&clean_name(&artifact.plant_name))
    );
    let lines = crate::doc::certificate_lines(artifact);
    Ok(match language {
        Language::Rust => vec![rust::emit(artifact, &stem, &lines)?],
        Language::Python => vec![python::emit(artifact, &stem, &lines)?],
        Language::C => c::emit(artifact, &stem, &lines)?,
    })
}

/// Write `files` into `dir` (created if missing), all-or-nothing: every file goes to a
/// temporary file in `dir` first and is then renamed over its target, so a failure leaves
/// every old file as it was and no temporary file behind (see [`crate::write`]). Names
/// must be plain file names.
pub fn write_files(files: &[GeneratedFile], dir: &Path) -> Result<(), CodegenError> {
    for f in files {
        let plain = !f.name.is_empty()
            && f.name != "."
            && f.name != ".."
            && !f.name.contains(['/', '\\', '\0'])
            && Path::new(&f.name)
                .file_name()
                .is_some_and(|n| n == f.name.as_str());
        if !plain {
            return Err(CodegenError::InvalidFileName {
                name: crate::text::comment_text(&f.name),
            });
        }
    }
    std::fs::create_dir_all(dir).map_err(|source| CodegenError::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    // All-or-nothing: a C pair is never left with a new header and an old source.
    let paths: Vec<_> = files.iter().map(|f| dir.join(&f.name)).collect();
    let items: Vec<(&Path, &[u8])> = paths
        .iter()
        .zip(files)
        .map(|(p, f)| (p.as_path(), f.contents.as_bytes()))
        .collect();
    crate::write::write_all_atomic(&items)
        .map_err(|(path, source)| CodegenError::Io { path, source })
}

/// Exact literals of K, row by row.
fn gain_literals(a: &ControllerArtifact) -> Result<Vec<Vec<String>>, CodegenError> {
    a.k.iter()
        .enumerate()
        .map(|(row, r)| {
            r.iter()
                .enumerate()
                .map(|(col, &value)| {
                    float_literal(value).ok_or(CodegenError::NonFiniteGain { row, col, value })
                })
                .collect()
        })
        .collect()
}

/// The documentation lines as a Rust inner doc comment (`//!`), one line each.
pub(crate) fn rust_doc(doc: &[String]) -> String {
    let mut s = String::new();
    for line in doc {
        if line.is_empty() {
            s.push_str("//!\n");
        } else {
            s.push_str("//! ");
            s.push_str(line);
            s.push('\n');
        }
    }
    s
}

/// The documentation lines as a C block comment.
pub(crate) fn c_block_comment(doc: &[String]) -> String {
    let mut s = String::from("/*\n");
    for line in doc {
        if line.is_empty() {
            s.push_str(" *\n");
        } else {
            s.push_str(" * ");
            s.push_str(line);
            s.push('\n');
        }
    }
    s.push_str(" */\n");
    s
}

/// A list of literals as lines of at most `per_line` items separated by `, `, each line
/// prefixed by `indent`; the last item has no trailing comma.
fn literal_lines(items: &[String], per_line: usize, indent: &str) -> Vec<String> {
    let chunks: Vec<&[String]> = items.chunks(per_line.max(1)).collect();
    let n = chunks.len();
    chunks
        .iter()
        .enumerate()
        .map(|(i, chunk)| {
            let mut s = format!("{indent}{}", chunk.join(", "));
            if i + 1 < n {
                s.push(',');
            }
            s
        })
        .collect()
}

/// Deterministic test states x_r (exactly representable: multiples of 1/8) for the
/// reference check inside the generated Rust file.
fn reference_states(nx: usize) -> Vec<Vec<f64>> {
    (0..3)
        .map(|r| {
            (0..nx)
                .map(|j| (((r * 5 + j * 3) % 11) as f64 - 5.0) * 0.125 + r as f64 * 0.5)
                .collect()
        })
        .collect()
}
