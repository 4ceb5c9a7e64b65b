//! # s2c-verify
//!
//! The Tester of docs/method.md §4: independent checks of a designed closed loop.
//!
//! - [`hinf_norm`]: the H∞ norm ‖G‖∞ = sup_ω σ_max(G(jω)) (or G(e^{jωT})), by Hamiltonian
//!   bisection or the two-step level-set method, with the peak frequency;
//! - [`h2_norm`]: the H2 norm from a Lyapunov equation ([`lyapunov_continuous`],
//!   [`lyapunov_discrete`]);
//! - [`sigma_max_response`]: σ_max(G) on a frequency grid;
//! - [`Discretised`], [`initial_response`], [`step_response`], [`step_metrics`]:
//!   simulation with the exact (matrix-exponential) discretisation;
//! - [`monte_carlo`]: the Monte Carlo transient protocol of docs/method.md §4.
//!
//! # References
//! - S. Boyd, V. Balakrishnan, P. Kabamba, *Math. Control Signals Systems* 2, 1989.
//! - S. Boyd, V. Balakrishnan, *Systems & Control Letters* 15, 1990.
//! - N. A. Bruinsma, M. Steinbuch, *Systems & Control Letters* 14, 1990.
//! - R. H. Bartels, G. W. Stewart, *Communications of the ACM* 15(9), 1972.
//! - ControlSystems.jl, `hinfnorm`.
//! - docs/method.md §3–§4 of this project.
#![warn(missing_docs)]

pub mod error;
pub mod freq;
pub mod h2;
pub mod hinf;
pub mod lyapunov;
pub mod montecarlo;
mod schur;
pub mod sim;
mod square_reduced;
pub mod trajectories;

pub use error::{Result, VerifyError};
pub use freq::{sigma_max_at, sigma_max_response};
pub use h2::h2_norm;
pub use hinf::{hinf_norm, HinfMethod, HinfNorm, HinfNormOptions};
pub use lyapunov::{lyapunov_continuous, lyapunov_discrete, LYAPUNOV_MAX_STATES};
pub use montecarlo::{
    initial_conditions, monte_carlo, monte_carlo_trials, trial_metrics, MonteCarloOptions,
    MonteCarloReport, OvershootStats, SettlingStats, TrialMetrics,
};
pub use sim::{
    initial_response, step_metrics, step_response, Discretised, Response, SimulationOptions,
    StepMetrics, MAX_STEPS,
};
pub use trajectories::{monte_carlo_trajectories, MonteCarloTrajectories};
