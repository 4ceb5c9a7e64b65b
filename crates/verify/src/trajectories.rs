//! The trajectories behind the Monte Carlo metrics: `‖x[k]‖₂` of every trial of
//! [`crate::monte_carlo`], for plotting them.
//!
//! Same protocol, same draws: the initial states are [`crate::initial_conditions`] for the
//! options' seed, the step and the number of samples are those of [`crate::monte_carlo`]
//! (one matrix exponential, `N` from the horizon as in [`crate::sim`]), and each trial's
//! metrics come from [`crate::trial_metrics`] on exactly the norms returned. So the worst
//! trial here is the worst trial of a Monte Carlo report made with the same options.
//!
//! # References
//! - docs/method.md §4 of this project.

use s2c_lti::StateSpace;
use serde::{Deserialize, Serialize};

use crate::error::Result;
use crate::montecarlo::{trial_metrics, MonteCarloOptions, TrialMetrics};
use crate::sim::{check_horizon, Discretised};

/// The sampled state norms of every Monte Carlo trial, with each trial's metrics.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct MonteCarloTrajectories {
    /// The step (the sample time for a discrete loop).
    #[serde(with = "s2c_json::float")]
    pub dt: f64,
    /// `norms[i][k] = ‖x_i[k]‖₂` at `t_k = k·dt`, `k = 0..=N`; `‖x_i[0]‖ = 1` (unit
    /// initial states), so these are also `‖x(t)‖/‖x(0)‖`. An overflowing trial is
    /// filled with +∞.
    pub norms: Vec<Vec<f64>>,
    /// The metrics of each trial, in the order of the draws.
    pub metrics: Vec<TrialMetrics>,
}

impl MonteCarloTrajectories {
    /// The sample times `k·dt`, `k = 0..=N`.
    pub fn time(&self) -> Vec<f64> {
        let n = self.norms.first().map_or(0, Vec::len);
        (0..n).map(|k| k as f64 * self.dt).collect()
    }
}

/// The free responses of the Monte Carlo protocol (module docs) with their metrics.
///
/// ```
/// use faer::mat;
/// use s2c_lti::{StateSpace, TimeDomain};
/// use s2c_verify::{monte_carlo, monte_carlo_trajectories, MonteCarloOptions};
/// let sys = StateSpace::new(mat![[-1.0, 5.0], [0.0, -2.0]], mat![[1.0], [0.0]],
///                           mat![[1.0, 0.0]], mat![[0.0]], TimeDomain::Continuous).unwrap();
/// let opts = MonteCarloOptions::default();
/// let t = monte_carlo_trajectories(&sys, &opts).unwrap();
/// let worst = t.metrics.iter().map(|m| m.overshoot).fold(0.0, f64::max);
/// assert_eq!(worst, monte_carlo(&sys, &opts).unwrap().overshoot.max);
/// assert_eq!(t.norms.len(), 50);
/// assert_eq!(t.norms[0].len(), 2001);
/// ```
pub fn monte_carlo_trajectories(
    sys: &StateSpace,
    opts: &MonteCarloOptions,
) -> Result<MonteCarloTrajectories> {
    opts.validate()?;
    let disc = Discretised::new(sys, opts.dt)?;
    let steps = check_horizon(opts.horizon, disc.dt())?;
    let (k, x0s) = crate::montecarlo::starts(disc.phi().nrows(), opts)?;
    let mut norms = Vec::with_capacity(opts.trials);
    let mut metrics = Vec::with_capacity(opts.trials);
    let mut buf = Vec::with_capacity(steps + 1);
    for x0 in x0s {
        disc.state_norms(&x0, k, steps, &mut buf);
        metrics.push(trial_metrics(&buf, disc.dt(), opts.band));
        norms.push(buf.clone());
    }
    Ok(MonteCarloTrajectories {
        dt: disc.dt(),
        norms,
        metrics,
    })
}
