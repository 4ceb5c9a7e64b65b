//! # s2c-baselines
//!
//! The two non-LMI baselines of the experiment (docs/experiment.md, "Methods"):
//!
//! - [`mod@care`]: the stabilising solution of the continuous algebraic Riccati equation
//!   `AᵀX + XA − (XB + S)R⁻¹(BᵀX + Sᵀ) + Q = 0` by the matrix sign function of the
//!   Hamiltonian with Newton refinement and a residual check, and Newton–Kleinman as a
//!   second algorithm;
//! - [`mod@lqr`]: the LQR–H2 state feedback `K = −BᵀX` for `Q = C1ᵀC1`, `R = I`;
//! - [`mod@nelder_mead`]: a small deterministic Nelder–Mead minimiser;
//! - [`mod@pid`]: a SISO PID with filtered derivative from y₁ to u₁, tuned by
//!   Nelder–Mead on ITAE, with its closed loop (controller states included), its H∞ norms
//!   and the loop margins M_s, M_t, gain and phase margin ([`mod@margins`]).
//!
//! # References
//! - docs/experiment.md and docs/method.md of this project.
//! - See each module's references.
#![warn(missing_docs)]
// `!(x < y)` is used on purpose: it is true for NaN, so a NaN never passes a check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod care;
pub mod error;
mod linalg;
pub mod lqr;
pub mod margins;
pub mod nelder_mead;
pub mod pid;

pub use care::{
    bass_gain, care, care_newton_kleinman, care_residual, care_with, CareMethod, CareOptions,
    CareSolution, NewtonKleinmanOptions,
};
pub use error::{BaselineError, Result};
pub use lqr::{lqr_h2, lqr_h2_with, LqrDesign};
pub use margins::{loop_margins, LoopMargins};
pub use nelder_mead::{nelder_mead, NelderMeadOptions, NelderMeadResult};
pub use pid::{pid_closed_loop, pid_itae, tune_pid, PidDesign, PidGains, PidLoop, PidOptions};
