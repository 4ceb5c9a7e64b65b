//! # s2c-verify
//!
//! The Tester of method.md §4: independent checks of a designed closed loop.
//!
//! - [`hinf_norm`]: the H∞ norm ‖G‖∞ = sup_ω σ_max(G(jω)) (or G(e^{jωT})), by Hamiltonian
//!   bisection or the two-step level-set method, with the peak frequency;
//! - [`h2_norm`]: the H2 norm from a Lyapunov equation ([`lyapunov_continuous`],
//!   [`lyapunov_discrete`]);
//! - [`sigma_max_response`]: σ_max(G) on a frequency grid.
//!
//! # References
//! - S. Boyd, V. Balakrishnan, P. Kabamba, *Math. Control Signals Systems* 2, 1989.
//! - S. Boyd, V. Balakrishnan, *Systems & Control Letters* 15, 1990.
//! - N. A. Bruinsma, M. Steinbuch, *Systems & Control Letters* 14, 1990.
//! - R. H. Bartels, G. W. Stewart, *Communications of the ACM* 15(9), 1972.
//! - ControlSystems.jl, `hinfnorm`.
//! - method.md §3–§4 of this project.
#![warn(missing_docs)]

pub mod error;
pub mod freq;
pub mod h2;
pub mod hinf;
pub mod lyapunov;

pub use error::{Result, VerifyError};
pub use freq::{sigma_max_at, sigma_max_response};
pub use h2::h2_norm;
pub use hinf::{hinf_norm, HinfMethod, HinfNorm, HinfNormOptions};
pub use lyapunov::{lyapunov_continuous, lyapunov_discrete, LYAPUNOV_MAX_STATES};
