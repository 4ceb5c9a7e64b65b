//! The bundled COMPleib problems.
//!
//! The 18 problems that the S2C paper names, as JSON files in the schema of
//! [`crate::json`], compiled into the library from `data/compleib/` of the repository.
//! Each is the generalised plant
//!
//! ```text
//! dx/dt = A x + B1 w + B u,   z = C1 x + D11 w + D12 u,   y = C x + D21 w + D22 u
//! ```
//!
//! exactly as COMPleib 1.1 returns it (defaults included, D22 = 0). All are continuous
//! except DIS5, which is discrete with the paper's sample time 1 s.
//!
//! ```
//! let nn1 = s2c_lti::compleib::plant("nn1").unwrap(); // case-insensitive
//! assert_eq!(nn1.name(), "NN1");
//! assert_eq!(s2c_lti::compleib::names().len(), 18);
//! assert!(s2c_lti::compleib::plant("XYZ").is_err());
//! ```
//!
//! # References
//! - F. Leibfritz, *COMPleib: COnstrained Matrix-optimization Problem library – a
//!   collection of test examples for nonlinear semidefinite programs, control system
//!   design and related problems*, technical report, Universität Trier, 2004.
//! - `data/compleib/README.md` of this project (provenance, conventions, the table of
//!   dimensions and spectral abscissae).

use crate::error::{LtiError, Result};
use crate::model::Plant;

macro_rules! bundled {
    ($($name:literal),* $(,)?) => {
        const NAMES: &[&str] = &[$($name),*];
        // The repository's data folder through the symlink crates/lti/data → ../../data, so
        // that `cargo package` (which follows it) ships the files inside the crate.
        const FILES: &[&str] = &[$(include_str!(concat!("../data/compleib/", $name, ".json"))),*];
    };
}

bundled!(
    "NN2", "AC5", "REA2", "NN1", "NN3", "NN4", "NN8", "HE1", "HE2", "DIS2", "DIS5", "AC4", "AC15",
    "AC17", "HF2D12", "HF2D13", "HF2D14", "HF2D18",
);

/// The names of the bundled problems, in the order the S2C paper lists them.
pub fn names() -> &'static [&'static str] {
    NAMES
}

/// The JSON text of a bundled problem (name matched case-insensitively).
///
/// Errors with [`LtiError::UnknownPlant`], listing the valid names.
pub fn json_text(name: &str) -> Result<&'static str> {
    NAMES
        .iter()
        .position(|n| n.eq_ignore_ascii_case(name.trim()))
        .map(|i| FILES[i])
        .ok_or_else(|| LtiError::UnknownPlant {
            name: name.to_string(),
            valid: NAMES.to_vec(),
        })
}

/// A bundled problem as a [`Plant`] (name matched case-insensitively).
///
/// Errors with [`LtiError::UnknownPlant`], listing the valid names.
pub fn plant(name: &str) -> Result<Plant> {
    Plant::from_json_str(json_text(name)?)
}

/// All bundled problems, in the order of [`names`].
pub fn all() -> Result<Vec<Plant>> {
    NAMES.iter().map(|n| plant(n)).collect()
}
