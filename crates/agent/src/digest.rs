//! The stable request key shared by the HTTP response cache and the replay backend.
//!
//! ```text
//!   key = hex(SHA-256("s2c-agent cache v1\n" ‖ provider ‖ "\n" ‖ url ‖ "\n" ‖ body JSON))
//! ```
//!
//! SHA-256 because the key must be stable across Rust releases, which `std`'s
//! `DefaultHasher` is not. It lives outside the HTTP module since a replay miss reports
//! it too, with or without the `http` feature.

use sha2::{Digest, Sha256};

/// The hex SHA-256 key of a request.
pub(crate) fn cache_key(provider: &str, url: &str, body: &serde_json::Value) -> String {
    let mut h = Sha256::new();
    h.update(b"s2c-agent cache v1\n");
    h.update(provider.as_bytes());
    h.update(b"\n");
    h.update(url.as_bytes());
    h.update(b"\n");
    h.update(body.to_string().as_bytes());
    h.finalize().iter().map(|b| format!("{b:02x}")).collect()
}
