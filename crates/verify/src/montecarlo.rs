//! Monte Carlo transient metrics of a closed loop, exactly as docs/method.md §4.
//!
//! For `trials` initial conditions `x0 = g/‖g‖₂`, `g ~ N(0, I)`, the free response
//! `x[k+1] = Φ x[k]` (Φ = e^{A dt} from one matrix exponential, or A for a discrete loop
//! at its own sample time) is sampled at `t_k = k·dt`, `k = 0..=N`, over the horizon
//! (see [`crate::sim`] for N). For each trial, with `M = max_k ‖x[k]‖₂`:
//!
//! ```text
//! settling time = t_{L+1},  L = the last k with ‖x[k]‖₂ > band·M     (band = 0.02)
//! overshoot     = max(0, M/‖x[0]‖₂ − 1)
//! ```
//!
//! that is, the first sample time after which every remaining sample lies within 2 % of
//! the trial's peak. If the last sample is still outside the band (L = N), the trial is
//! **not settled**: it is counted in `not_settled` and never reported as the horizon. A
//! trial whose state overflows is not settled and has overshoot +∞.
//!
//! **Aggregation.** Specs are checked against the worst trial (docs/method.md §4), so
//! `settling_time.max` is `None` as soon as one trial is not settled; `settling_time.median`
//! treats unsettled trials as +∞ and is `None` when the median falls on one. For an even
//! number of trials the median is the mean of the two middle values.
//!
//! **Random initial conditions.** The generator is `rand_chacha::ChaCha8Rng::seed_from_u64
//! (seed)` (default seed 42) and each entry is one `rand_distr::StandardNormal` f64 sample
//! (rand 0.8 / rand_distr 0.4), drawn trial by trial and, within a trial, state by state
//! (`x0[0]` first). A draw with `‖g‖ = 0` (probability zero) would be drawn again. numpy's
//! stream cannot be reproduced, so the generator is ours and documented (docs/method.md §4);
//! [`initial_conditions`] returns the same vectors.
//!
//! **Step responses.** The report also carries, for every input channel of the model (the
//! disturbance channels of a closed loop `w → z`), the step-response metrics of
//! [`crate::sim`] on the same horizon, computed from the same matrix exponential.
//!
//! Serialised with serde, the types read back as they were: an infinite overshoot is
//! `"inf"` in JSON (the `s2c_json` convention; serde_json alone would write `null` and
//! fail to read it), and a `None` (not settled) is `null`.
//!
//! # References
//! - docs/method.md §4 of this project (protocol, definitions of settling and overshoot).
//! - The S2C paper's Monte Carlo protocol (50 trials, 20 s, dt = 0.01 s).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use s2c_lti::StateSpace;
use serde::{Deserialize, Serialize};

use crate::error::{Result, VerifyError};
use crate::sim::{argmax, check_band, check_horizon, norm2, Discretised, StepMetrics};

/// The most steps of `dt` that [`MonteCarloOptions::extended_for_settling`] lets a
/// settling requirement ask for (50 times the default 2000).
pub const SETTLING_STEP_BUDGET: usize = 100_000;

/// Settings of [`monte_carlo`] (docs/method.md §4 defaults).
///
/// Serde: every field is optional in JSON and takes its default when missing.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct MonteCarloOptions {
    /// Number of initial conditions (default 50).
    pub trials: usize,
    /// Seed of `ChaCha8Rng::seed_from_u64` (default 42).
    pub seed: u64,
    /// Horizon in seconds (default 20); see [`MonteCarloOptions::extended_for_settling`].
    #[serde(with = "s2c_json::float")]
    pub horizon: f64,
    /// Step in seconds for continuous loops (default 0.01); a discrete loop uses its
    /// sample time.
    #[serde(with = "s2c_json::float")]
    pub dt: f64,
    /// Settling band as a fraction of each trial's peak (default 0.02).
    #[serde(with = "s2c_json::float")]
    pub band: f64,
    /// Only the first k states are drawn and measured (`None`: all). A loop closed by a
    /// dynamic controller, state `(x, x_k)`, uses `Some(n_x)`: each trial starts the
    /// plant at a random unit `x0` and the controller at `x_k = 0`, and settling and
    /// overshoot are read from ‖x‖, the plant's state (docs/method.md §5c).
    pub measured_states: Option<usize>,
}

impl Default for MonteCarloOptions {
    fn default() -> Self {
        Self {
            trials: 50,
            seed: 42,
            horizon: 20.0,
            dt: 0.01,
            band: 0.02,
            measured_states: None,
        }
    }
}

impl MonteCarloOptions {
    /// The same options with the horizon extended to `max(horizon, 2.5·t_req)`, so that a
    /// settling requirement `t_req` (seconds) can be checked (docs/method.md §4). Where
    /// that horizon would take more than [`SETTLING_STEP_BUDGET`] steps of `dt`, the step
    /// of a continuous loop grows to `horizon / SETTLING_STEP_BUDGET` instead, so that a
    /// loose target ("below 41000 s") is measured, on a coarser grid, rather than refused
    /// (a discrete loop is sampled at its own period whatever `dt` is).
    ///
    /// ```
    /// let o = s2c_verify::MonteCarloOptions::default().extended_for_settling(41_000.0).unwrap();
    /// assert_eq!(o.horizon, 102_500.0);
    /// assert!(o.horizon / o.dt <= s2c_verify::montecarlo::SETTLING_STEP_BUDGET as f64 + 1e-6);
    /// ```
    pub fn extended_for_settling(mut self, t_req: f64) -> Result<Self> {
        if !(t_req.is_finite() && t_req > 0.0) {
            return Err(VerifyError::InvalidOption {
                option: "settling requirement",
                value: t_req,
                expected: "positive and finite",
            });
        }
        self.horizon = self.horizon.max(2.5 * t_req);
        let budget = SETTLING_STEP_BUDGET as f64;
        if self.dt.is_finite() && self.dt > 0.0 && self.horizon / self.dt > budget {
            self.dt = self.horizon / budget;
        }
        Ok(self)
    }

    /// Checks every field, naming the first one out of range.
    pub fn validate(&self) -> Result<()> {
        if self.trials == 0 || self.trials > 1_000_000 {
            return Err(VerifyError::InvalidOption {
                option: "trials",
                value: self.trials as f64,
                expected: "between 1 and 1e6",
            });
        }
        check_band(self.band)?;
        check_horizon(self.horizon, self.dt)?;
        Ok(())
    }
}

/// Metrics of one trial.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct TrialMetrics {
    /// `max_k ‖x[k]‖₂`.
    #[serde(with = "s2c_json::float")]
    pub peak: f64,
    /// Settling time; `None` if not settled within the horizon.
    #[serde(with = "s2c_json::float_opt")]
    pub settling_time: Option<f64>,
    /// `max(0, peak/‖x[0]‖ − 1)`.
    #[serde(with = "s2c_json::float")]
    pub overshoot: f64,
}

/// Settling-time statistics over the trials.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct SettlingStats {
    /// Median, unsettled trials counted as +∞; `None` if the median is one of them.
    #[serde(with = "s2c_json::float_opt")]
    pub median: Option<f64>,
    /// Worst trial; `None` if any trial is not settled.
    #[serde(with = "s2c_json::float_opt")]
    pub max: Option<f64>,
    /// Number of trials not settled within the horizon.
    pub not_settled: usize,
}

/// Overshoot statistics over the trials (fractions, not percent).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct OvershootStats {
    /// Median.
    #[serde(with = "s2c_json::float")]
    pub median: f64,
    /// Worst trial.
    #[serde(with = "s2c_json::float")]
    pub max: f64,
}

/// The result of [`monte_carlo`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct MonteCarloReport {
    /// Number of trials.
    pub trials: usize,
    /// Seed used.
    pub seed: u64,
    /// Horizon in seconds.
    #[serde(with = "s2c_json::float")]
    pub horizon: f64,
    /// Step used (the sample time for a discrete loop).
    #[serde(with = "s2c_json::float")]
    pub dt: f64,
    /// Settling band (fraction of each trial's peak).
    #[serde(with = "s2c_json::float")]
    pub band: f64,
    /// Settling time over the trials.
    pub settling_time: SettlingStats,
    /// Overshoot over the trials.
    pub overshoot: OvershootStats,
    /// Step-response metrics for each input channel (empty without inputs).
    pub step_response: Vec<StepMetrics>,
}

/// The `trials` unit-norm initial conditions of dimension `n` for `seed` (see the module
/// docs for the generator and the order of the draws).
///
/// ```
/// let x0 = s2c_verify::initial_conditions(3, 50, 42);
/// assert_eq!(x0.len(), 50);
/// assert!(x0.iter().all(|x| (x.iter().map(|v| v * v).sum::<f64>() - 1.0).abs() < 1e-15));
/// assert_eq!(x0, s2c_verify::initial_conditions(3, 50, 42));
/// ```
pub fn initial_conditions(n: usize, trials: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..trials)
        .map(|_| loop {
            let g: Vec<f64> = (0..n)
                .map(|_| rng.sample::<f64, _>(StandardNormal))
                .collect();
            let norm = norm2(&g);
            if norm > 0.0 || n == 0 {
                break g.iter().map(|v| v / norm).collect();
            }
        })
        .collect()
}

/// Settling time and overshoot of one trial from its sampled norms `‖x[k]‖`, `k = 0..=N`,
/// at step `dt` (see the module docs).
///
/// ```
/// // ‖x‖ = 1, 0.5, 0.01, 0.01: the last sample above 2 % of the peak is k = 1.
/// let m = s2c_verify::trial_metrics(&[1.0, 0.5, 0.01, 0.01], 0.1, 0.02);
/// assert_eq!(m.settling_time, Some(0.2));
/// assert_eq!(m.overshoot, 0.0);
/// ```
pub fn trial_metrics(norms: &[f64], dt: f64, band: f64) -> TrialMetrics {
    let (_, peak) = argmax(norms);
    if norms.is_empty() || !peak.is_finite() {
        return TrialMetrics {
            peak: f64::INFINITY,
            settling_time: None,
            overshoot: f64::INFINITY,
        };
    }
    let limit = band * peak;
    let last_outside = norms.iter().rposition(|&v| v > limit);
    let settling_time = match last_outside {
        None => Some(0.0),
        Some(l) if l + 1 < norms.len() => Some((l + 1) as f64 * dt),
        Some(_) => None,
    };
    let overshoot = if norms[0] > 0.0 {
        (peak / norms[0] - 1.0).max(0.0)
    } else {
        f64::INFINITY
    };
    TrialMetrics {
        peak,
        settling_time,
        overshoot,
    }
}

/// The per-trial metrics of the Monte Carlo protocol, in the order of the draws.
pub fn monte_carlo_trials(sys: &StateSpace, opts: &MonteCarloOptions) -> Result<Vec<TrialMetrics>> {
    opts.validate()?;
    let disc = Discretised::new(sys, opts.dt)?;
    trials_on(&disc, opts)
}

fn trials_on(disc: &Discretised, opts: &MonteCarloOptions) -> Result<Vec<TrialMetrics>> {
    let steps = check_horizon(opts.horizon, disc.dt())?;
    let (k, starts) = starts(disc.phi().nrows(), opts)?;
    let mut norms = Vec::with_capacity(steps + 1);
    Ok(starts
        .iter()
        .map(|x0| {
            disc.state_norms(x0, k, steps, &mut norms);
            trial_metrics(&norms, disc.dt(), opts.band)
        })
        .collect())
}

/// The measured state count and the trials' initial states of a loop of `n` states
/// ([`MonteCarloOptions::measured_states`]: drawn on the first k, zero on the rest).
pub(crate) fn starts(n: usize, opts: &MonteCarloOptions) -> Result<(usize, Vec<Vec<f64>>)> {
    let k = match opts.measured_states {
        Some(k) if k == 0 || k > n => {
            return Err(VerifyError::InvalidOption {
                option: "measured_states",
                value: k as f64,
                expected: "between 1 and the loop's state count",
            })
        }
        Some(k) => k,
        None => n,
    };
    let mut x0s = initial_conditions(k, opts.trials, opts.seed);
    for x0 in &mut x0s {
        x0.resize(n, 0.0);
    }
    Ok((k, x0s))
}

/// Runs the Monte Carlo protocol of docs/method.md §4 on `sys` (a closed loop; only A enters
/// the free responses, B, C, D the step responses).
///
/// ```
/// use faer::mat;
/// use s2c_lti::{StateSpace, TimeDomain};
/// use s2c_verify::{monte_carlo, MonteCarloOptions};
/// // ẋ = −x: ‖x(t)‖ = e^{−t}, settles (2 %) at ln 50 ≈ 3.912 s, no overshoot.
/// let sys = StateSpace::new(mat![[-1.0, 0.0], [0.0, -1.0]], mat![[1.0], [0.0]],
///                           mat![[1.0, 0.0]], mat![[0.0]], TimeDomain::Continuous).unwrap();
/// let r = monte_carlo(&sys, &MonteCarloOptions::default()).unwrap();
/// assert!((r.settling_time.max.unwrap() - 50f64.ln()).abs() <= 0.01);
/// assert_eq!(r.overshoot.max, 0.0);
/// ```
pub fn monte_carlo(sys: &StateSpace, opts: &MonteCarloOptions) -> Result<MonteCarloReport> {
    opts.validate()?;
    let disc = Discretised::new(sys, opts.dt)?;
    let trials = trials_on(&disc, opts)?;
    let steps = check_horizon(opts.horizon, disc.dt())?;
    let step_response = (0..sys.nu())
        .map(|j| disc.step_metrics(j, steps, opts.band))
        .collect::<Result<Vec<_>>>()?;

    let mut settle: Vec<f64> = trials
        .iter()
        .map(|t| t.settling_time.unwrap_or(f64::INFINITY))
        .collect();
    settle.sort_by(f64::total_cmp);
    let mut over: Vec<f64> = trials.iter().map(|t| t.overshoot).collect();
    over.sort_by(f64::total_cmp);
    let not_settled = trials.iter().filter(|t| t.settling_time.is_none()).count();
    let finite = |x: f64| x.is_finite().then_some(x);
    Ok(MonteCarloReport {
        trials: opts.trials,
        seed: opts.seed,
        horizon: opts.horizon,
        dt: disc.dt(),
        band: opts.band,
        settling_time: SettlingStats {
            median: finite(median(&settle)),
            max: if not_settled > 0 {
                None
            } else {
                settle.last().copied()
            },
            not_settled,
        },
        overshoot: OvershootStats {
            median: median(&over),
            max: over.last().copied().unwrap_or(0.0),
        },
        step_response,
    })
}

/// Median of a sorted, nonempty slice (mean of the middle two for an even length).
fn median(sorted: &[f64]) -> f64 {
    let n = sorted.len();
    if n % 2 == 1 {
        sorted[n / 2]
    } else {
        0.5 * (sorted[n / 2 - 1] + sorted[n / 2])
    }
}
