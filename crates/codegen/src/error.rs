//! The error type of s2c-codegen.
//!
//! Every bad input is reported as a [`CodegenError`] that names the field or matrix and
//! what is wrong with it; nothing in this crate panics on user data.
//!
//! # References
//! - s2c developers' guide: "Bad input gets a typed error".

use std::path::PathBuf;

/// Everything that can go wrong while checking an artifact, emitting code or writing it.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CodegenError {
    /// The gain has no rows (nu = 0) or no columns (nx = 0).
    #[error("gain matrix K is empty: {what}")]
    EmptyGain {
        /// Which dimension is zero.
        what: &'static str,
    },
    /// A row of K has a different length from the first row.
    #[error("gain matrix K is ragged: row {row} has {found} entries, row 0 has {expected}")]
    RaggedGain {
        /// Index of the offending row.
        row: usize,
        /// Length of row 0 (nx).
        expected: usize,
        /// Length of the offending row.
        found: usize,
    },
    /// An entry of K is NaN or infinite.
    #[error("gain matrix K has a non-finite entry K[{row}][{col}] = {value}")]
    NonFiniteGain {
        /// Row index.
        row: usize,
        /// Column index.
        col: usize,
        /// The value found.
        value: f64,
    },
    /// A stored dimension disagrees with the shape of K.
    #[error("field `{field}` is {found} but K implies {expected}")]
    DimensionMismatch {
        /// `nx` or `nu`.
        field: &'static str,
        /// The value implied by K.
        expected: usize,
        /// The stored value.
        found: usize,
    },
    /// A field has a value that cannot be emitted honestly.
    #[error("invalid field `{field}`: {reason}")]
    InvalidField {
        /// The field's name.
        field: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// The certificate claims something its own numbers contradict.
    #[error("inconsistent certificate: {reason}")]
    InconsistentCertificate {
        /// What contradicts what.
        reason: String,
    },
    /// A language name that is not `rust`, `python` or `c`.
    #[error("unknown language `{given}`: expected one of rust, python, c")]
    UnknownLanguage {
        /// The text given.
        given: String,
    },
    /// A generated file name that is not a plain file name.
    #[error("invalid file name `{name}`: it must be a plain name without path separators")]
    InvalidFileName {
        /// The name.
        name: String,
    },
    /// An artifact's `schema_version` is not the one this version reads.
    #[error("artifact schema_version {found} is not supported: this s2c-codegen reads schema_version {supported}")]
    UnsupportedSchemaVersion {
        /// The version in the artifact.
        found: u32,
        /// The version this crate reads and writes ([`s2c_json::SCHEMA_VERSION`]).
        supported: u32,
    },
    /// Reading or parsing JSON failed.
    #[error("artifact JSON: {0}")]
    Json(#[from] serde_json::Error),
    /// Writing a file failed.
    #[error("cannot write `{}`: {source}", path.display())]
    Io {
        /// The path being written.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
}
