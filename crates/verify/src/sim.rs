//! Time-domain simulation with an exact discretisation.
//!
//! A continuous model `dx/dt = A x + B u, y = C x + D u` is sampled at step `dt` with the
//! input held constant over each step (zero-order hold), which is exact for an initial
//! condition (u = 0) and for a step input:
//!
//! ```text
//! exp([[A, B], [0, 0]] dt) = [[Φ, Γ], [0, I]],   x[k+1] = Φ x[k] + Γ u[k],   y[k] = C x[k] + D u[k]
//! ```
//!
//! (Φ = e^{A dt}, Γ = ∫₀^dt e^{Aτ} dτ B). One matrix exponential ([`s2c_lti::expm()`]) per
//! model and step gives both Φ and Γ; every step after that is a matrix–vector product. A
//! discrete model is already in this form (Φ = A, Γ = B) and is simulated at its own
//! sample time T, whatever `dt` says.
//!
//! Samples are taken at `t_k = k·dt`, `k = 0, …, N`, with `N = ⌈horizon/dt⌉` (rounded
//! instead when horizon/dt is within 1e-9 of an integer, so 20 s at 0.01 s is exactly 2000
//! steps).
//!
//! **Step-response metrics** of the output for a unit step into input j, x(0) = 0. With
//! `y_∞ = G(0) e_j` (continuous) or `G(1) e_j` (discrete), for a stable model:
//! - `peak = max_k ‖y[k]‖₂` and `peak_time` the first t_k attaining it;
//! - `overshoot = max(0, peak/‖y_∞‖ − 1)` (a fraction; `None` when y_∞ = 0);
//! - `settling_time` = the first sample time t_k such that `‖y[i] − y_∞‖₂ ≤ band·‖y_∞‖₂`
//!   for every i ≥ k (band 2 % by default; relative to `peak` when y_∞ = 0); `None` when
//!   the last sample is still outside the band ("not settled", never the horizon).
//!
//! For a single output these are the usual overshoot and 2 % settling time measured on the
//! samples, without interpolation. MATLAB's `stepinfo` and python-control's `step_info`
//! differ from each other in such details (the reference of the band, interpolation), so
//! the definition used here is stated exactly instead of borrowed. An unstable model has
//! no final value: overshoot and settling time are `None`.
//!
//! # References
//! - C. Van Loan, "Computing integrals involving the matrix exponential", *IEEE Trans.
//!   Automatic Control* 23(3), 1978 (the augmented exponential).
//! - docs/method.md §4 of this project.

use faer::{Mat, MatRef};
use num_complex::Complex64;
use s2c_lti::{StateSpace, TimeDomain};
use serde::{Deserialize, Serialize};

use crate::error::{Result, VerifyError};
use crate::freq::HessenbergRealisation;
use crate::hinf::eigenvalues;

/// Largest number of steps a simulation accepts (memory is one value per sample).
pub const MAX_STEPS: usize = 10_000_000;

/// Horizon and step of a simulation.
///
/// Serde: every field is optional in JSON and takes its default when missing.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SimulationOptions {
    /// Simulated time in seconds (default 20).
    #[serde(with = "s2c_json::float")]
    pub horizon: f64,
    /// Step in seconds for continuous models (default 0.01); a discrete model uses its
    /// sample time instead.
    #[serde(with = "s2c_json::float")]
    pub dt: f64,
}

impl Default for SimulationOptions {
    fn default() -> Self {
        Self {
            horizon: 20.0,
            dt: 0.01,
        }
    }
}

pub(crate) fn check_horizon(horizon: f64, dt: f64) -> Result<usize> {
    if !(horizon.is_finite() && horizon > 0.0) {
        return Err(VerifyError::InvalidOption {
            option: "horizon",
            value: horizon,
            expected: "positive and finite",
        });
    }
    if !(dt.is_finite() && dt > 0.0) {
        return Err(VerifyError::InvalidOption {
            option: "dt",
            value: dt,
            expected: "positive and finite",
        });
    }
    let r = horizon / dt;
    let steps = if (r - r.round()).abs() <= 1e-9 * r.max(1.0) {
        r.round()
    } else {
        r.ceil()
    };
    if steps > MAX_STEPS as f64 {
        return Err(VerifyError::InvalidOption {
            option: "horizon",
            value: horizon,
            expected: "at most 1e7 steps of dt",
        });
    }
    Ok((steps as usize).max(1))
}

/// The same [`MAX_STEPS`] bound for a step count given directly: memory is one vector per
/// sample, so a huge count would abort on allocation (and `usize::MAX + 1` overflow).
fn check_steps(steps: usize) -> Result<()> {
    if steps > MAX_STEPS {
        return Err(VerifyError::InvalidOption {
            option: "steps",
            value: steps as f64,
            expected: "at most 1e7 (MAX_STEPS)",
        });
    }
    Ok(())
}

/// A model sampled exactly: `x[k+1] = Φ x[k] + Γ u[k]`, `y[k] = C x[k] + D u[k]`.
#[derive(Debug, Clone)]
pub struct Discretised {
    dt: f64,
    n: usize,
    nu: usize,
    ny: usize,
    /// Φ, row-major.
    phi: Vec<f64>,
    /// Γ, row-major `n × nu`.
    gamma: Vec<f64>,
    c: Mat<f64>,
    d: Mat<f64>,
    stable: bool,
    /// Steady-state output per unit step input, column-major `ny × nu` (stable only).
    dc_gain: Option<Vec<f64>>,
}

impl Discretised {
    /// Samples `sys` at step `dt` (continuous; one matrix exponential) or takes it as it is
    /// (discrete; `dt` is then ignored and the sample time used).
    ///
    /// ```
    /// use faer::mat;
    /// use s2c_lti::{StateSpace, TimeDomain};
    /// let sys = StateSpace::new(mat![[-1.0]], mat![[1.0]], mat![[1.0]], mat![[0.0]],
    ///                           TimeDomain::Continuous).unwrap();
    /// let d = s2c_verify::Discretised::new(&sys, 0.1).unwrap();
    /// assert!((d.phi()[(0, 0)] - (-0.1f64).exp()).abs() < 1e-15);
    /// assert!((d.gamma()[(0, 0)] - (1.0 - (-0.1f64).exp())).abs() < 1e-15);
    /// ```
    pub fn new(sys: &StateSpace, dt: f64) -> Result<Self> {
        let (n, nu, ny) = (sys.nx(), sys.nu(), sys.ny());
        let (dt, phi, gamma) = match sys.time() {
            TimeDomain::Discrete { ts } => (ts, sys.a().to_owned(), sys.b().to_owned()),
            TimeDomain::Continuous => {
                if !(dt.is_finite() && dt > 0.0) {
                    return Err(VerifyError::InvalidOption {
                        option: "dt",
                        value: dt,
                        expected: "positive and finite",
                    });
                }
                let m = n + nu;
                let aug = Mat::<f64>::from_fn(m, m, |i, j| {
                    if i >= n {
                        0.0
                    } else if j < n {
                        sys.a()[(i, j)] * dt
                    } else {
                        sys.b()[(i, j - n)] * dt
                    }
                });
                let e = s2c_lti::expm(aug.as_ref())?;
                (
                    dt,
                    e.as_ref().submatrix(0, 0, n, n).to_owned(),
                    e.as_ref().submatrix(0, n, n, nu).to_owned(),
                )
            }
        };
        let poles = eigenvalues(sys.a(), "eigenvalues of A")?;
        let stable = match sys.time() {
            TimeDomain::Continuous => poles.iter().all(|p| p.re < 0.0),
            TimeDomain::Discrete { .. } => poles.iter().all(|p| p.norm() < 1.0),
        };
        let dc_gain = if stable && nu > 0 && ny > 0 {
            let z = match sys.time() {
                TimeDomain::Continuous => Complex64::new(0.0, 0.0),
                TimeDomain::Discrete { .. } => Complex64::new(1.0, 0.0),
            };
            HessenbergRealisation::new(sys.a(), sys.b(), sys.c(), sys.d())
                .transfer(z)
                .map(|g| g.iter().map(|x| x.re).collect())
        } else {
            None
        };
        Ok(Self {
            dt,
            n,
            nu,
            ny,
            phi: row_major(phi.as_ref()),
            gamma: row_major(gamma.as_ref()),
            c: sys.c().to_owned(),
            d: sys.d().to_owned(),
            stable,
            dc_gain,
        })
    }

    /// The step actually used (the sample time for a discrete model).
    pub fn dt(&self) -> f64 {
        self.dt
    }
    /// Φ = e^{A dt} (or A for a discrete model).
    pub fn phi(&self) -> Mat<f64> {
        Mat::from_fn(self.n, self.n, |i, j| self.phi[i * self.n + j])
    }
    /// Γ = ∫₀^dt e^{Aτ} dτ B (or B for a discrete model).
    pub fn gamma(&self) -> Mat<f64> {
        Mat::from_fn(self.n, self.nu, |i, j| self.gamma[i * self.nu + j])
    }
    /// Whether the model is asymptotically stable (continuous: all Re λ < 0; discrete:
    /// all |λ| < 1).
    pub fn is_stable(&self) -> bool {
        self.stable
    }

    /// `‖x[k]‖₂` for `k = 0..=steps` from `x0`. Stops early, filling with +∞, if the state
    /// overflows.
    /// ‖x[k][..measured]‖ along the free response from `x0`.
    pub(crate) fn state_norms(
        &self,
        x0: &[f64],
        measured: usize,
        steps: usize,
        out: &mut Vec<f64>,
    ) {
        // Callers pass a count from check_horizon, which enforces MAX_STEPS.
        out.clear();
        let mut x = x0.to_vec();
        let mut next = vec![0.0; self.n];
        out.push(norm2(&x[..measured]));
        for _ in 0..steps {
            self.step(&x, None, &mut next);
            std::mem::swap(&mut x, &mut next);
            let v = norm2(&x[..measured]);
            if !v.is_finite() {
                out.resize(steps + 1, f64::INFINITY);
                return;
            }
            out.push(v);
        }
    }

    /// `next = Φ x + Γ e_j` (input column j, if any).
    fn step(&self, x: &[f64], input: Option<usize>, next: &mut [f64]) {
        let n = self.n;
        for (i, slot) in next.iter_mut().enumerate() {
            let row = &self.phi[i * n..(i + 1) * n];
            let mut s: f64 = row.iter().zip(x).map(|(p, v)| p * v).sum();
            if let Some(j) = input {
                s += self.gamma[i * self.nu + j];
            }
            *slot = s;
        }
    }

    /// States `x[k]`, `k = 0..=steps`, from `x0` (validated: length n, finite).
    /// `steps > MAX_STEPS` is an [`VerifyError::InvalidOption`] error.
    pub fn initial_response(&self, x0: &[f64], steps: usize) -> Result<Response> {
        check_steps(steps)?;
        check_vector("x0", x0, self.n)?;
        let mut values = Vec::with_capacity(steps + 1);
        let mut x = x0.to_vec();
        let mut next = vec![0.0; self.n];
        values.push(x.clone());
        for _ in 0..steps {
            self.step(&x, None, &mut next);
            std::mem::swap(&mut x, &mut next);
            values.push(x.clone());
        }
        Ok(self.response(values))
    }

    /// Outputs `y[k]`, `k = 0..=steps`, for a unit step into input `input`, x(0) = 0.
    /// `steps > MAX_STEPS` is an [`VerifyError::InvalidOption`] error.
    pub fn step_response(&self, input: usize, steps: usize) -> Result<Response> {
        check_steps(steps)?;
        self.check_input(input)?;
        let mut values = Vec::with_capacity(steps + 1);
        let mut x = vec![0.0; self.n];
        let mut next = vec![0.0; self.n];
        values.push(self.output(&x, input));
        for _ in 0..steps {
            self.step(&x, Some(input), &mut next);
            std::mem::swap(&mut x, &mut next);
            values.push(self.output(&x, input));
        }
        Ok(self.response(values))
    }

    /// Step-response metrics (see the module docs) for input `input` over `steps` steps,
    /// with settling band `band` (0.02 for 2 %).
    pub fn step_metrics(&self, input: usize, steps: usize, band: f64) -> Result<StepMetrics> {
        check_band(band)?;
        let r = self.step_response(input, steps)?;
        let final_value: Option<Vec<f64>> = self
            .dc_gain
            .as_ref()
            .map(|g| (0..self.ny).map(|i| g[i + input * self.ny]).collect());
        let norms: Vec<f64> = r.values.iter().map(|y| norm2(y)).collect();
        let (peak_index, peak) = argmax(&norms);
        let mut m = StepMetrics {
            input,
            final_value: final_value.as_ref().map(|y| norm2(y)),
            peak,
            peak_time: r.time[peak_index],
            overshoot: None,
            settling_time: None,
        };
        let Some(yf) = final_value else {
            return Ok(m);
        };
        let yf_norm = norm2(&yf);
        if yf_norm > 0.0 {
            m.overshoot = Some((peak / yf_norm - 1.0).max(0.0));
        }
        let reference = if yf_norm > 0.0 { yf_norm } else { peak };
        let limit = band * reference;
        let outside = r.values.iter().rposition(|y| {
            let e: Vec<f64> = y.iter().zip(&yf).map(|(a, b)| a - b).collect();
            norm2(&e) > limit || norm2(&e).is_nan()
        });
        m.settling_time = match outside {
            None => Some(0.0),
            Some(last) if last + 1 < r.time.len() => Some(r.time[last + 1]),
            Some(_) => None,
        };
        Ok(m)
    }

    fn output(&self, x: &[f64], input: usize) -> Vec<f64> {
        (0..self.ny)
            .map(|i| {
                let cx: f64 = (0..self.n).map(|k| self.c[(i, k)] * x[k]).sum();
                cx + self.d[(i, input)]
            })
            .collect()
    }

    fn check_input(&self, input: usize) -> Result<()> {
        if input < self.nu {
            Ok(())
        } else {
            Err(VerifyError::InvalidChannel {
                channel: input,
                inputs: self.nu,
            })
        }
    }

    fn response(&self, values: Vec<Vec<f64>>) -> Response {
        Response {
            dt: self.dt,
            time: (0..values.len()).map(|k| k as f64 * self.dt).collect(),
            values,
        }
    }
}

/// A sampled response: `values[k]` is the vector at `time[k] = k·dt`.
///
/// The values of an unstable model can overflow to ±∞ (or NaN); in JSON each entry
/// follows the `s2c_json` convention, so they read back as they were.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct Response {
    /// The step.
    #[serde(with = "s2c_json::float")]
    pub dt: f64,
    /// Sample times.
    #[serde(with = "s2c_json::float_vec")]
    pub time: Vec<f64>,
    /// The vector (state or output) at each sample time.
    #[serde(with = "float_rows")]
    pub values: Vec<Vec<f64>>,
}

/// Step-response metrics of the output for one input channel (see the module docs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct StepMetrics {
    /// The input channel (0-based).
    pub input: usize,
    /// `‖y_∞‖₂`, the norm of the steady-state output; `None` if the model is unstable.
    #[serde(with = "s2c_json::float_opt")]
    pub final_value: Option<f64>,
    /// `max_k ‖y[k]‖₂`.
    #[serde(with = "s2c_json::float")]
    pub peak: f64,
    /// First sample time at which the peak is reached.
    #[serde(with = "s2c_json::float")]
    pub peak_time: f64,
    /// `max(0, peak/‖y_∞‖ − 1)`; `None` if unstable or `y_∞ = 0`.
    #[serde(with = "s2c_json::float_opt")]
    pub overshoot: Option<f64>,
    /// The band settling time; `None` if not settled within the horizon or unstable.
    #[serde(with = "s2c_json::float_opt")]
    pub settling_time: Option<f64>,
}

/// serde for rows of floats that may be non-finite: each row as `s2c_json::float_vec`.
mod float_rows {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    #[derive(Serialize, Deserialize)]
    #[serde(transparent)]
    struct Row(#[serde(with = "s2c_json::float_vec")] Vec<f64>);

    #[derive(Serialize)]
    #[serde(transparent)]
    struct RowRef<'a>(#[serde(serialize_with = "s2c_json::float_vec::serialize")] &'a [f64]);

    pub fn serialize<S: Serializer>(rows: &[Vec<f64>], s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(rows.iter().map(|r| RowRef(r)))
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<Vec<f64>>, D::Error> {
        let rows: Vec<Row> = Vec::deserialize(d)?;
        Ok(rows.into_iter().map(|r| r.0).collect())
    }
}

/// States of `sys` from `x0` over the horizon (see the module docs).
///
/// ```
/// use faer::mat;
/// use s2c_lti::{StateSpace, TimeDomain};
/// use s2c_verify::{initial_response, SimulationOptions};
/// let sys = StateSpace::new(mat![[-1.0]], mat![[0.0]], mat![[1.0]], mat![[0.0]],
///                           TimeDomain::Continuous).unwrap();
/// let r = initial_response(&sys, &[2.0], &SimulationOptions { horizon: 1.0, dt: 0.5 }).unwrap();
/// assert_eq!(r.values.len(), 3);
/// assert!((r.values[2][0] - 2.0 * (-1.0f64).exp()).abs() < 1e-15);
/// ```
pub fn initial_response(
    sys: &StateSpace,
    x0: &[f64],
    opts: &SimulationOptions,
) -> Result<Response> {
    check_vector("x0", x0, sys.nx())?;
    let disc = Discretised::new(sys, opts.dt)?;
    let steps = check_horizon(opts.horizon, disc.dt())?;
    disc.initial_response(x0, steps)
}

/// Outputs of `sys` for a unit step into input `input` (x(0) = 0) over the horizon.
pub fn step_response(sys: &StateSpace, input: usize, opts: &SimulationOptions) -> Result<Response> {
    let disc = Discretised::new(sys, opts.dt)?;
    let steps = check_horizon(opts.horizon, disc.dt())?;
    disc.step_response(input, steps)
}

/// Step-response metrics of `sys` for input `input` with settling band `band` (0.02 for
/// 2 %); see the module docs for the definitions.
pub fn step_metrics(
    sys: &StateSpace,
    input: usize,
    opts: &SimulationOptions,
    band: f64,
) -> Result<StepMetrics> {
    let disc = Discretised::new(sys, opts.dt)?;
    let steps = check_horizon(opts.horizon, disc.dt())?;
    disc.step_metrics(input, steps, band)
}

pub(crate) fn check_band(band: f64) -> Result<()> {
    if band.is_finite() && band > 0.0 && band < 1.0 {
        Ok(())
    } else {
        Err(VerifyError::InvalidOption {
            option: "band",
            value: band,
            expected: "in (0, 1)",
        })
    }
}

fn check_vector(what: &'static str, v: &[f64], n: usize) -> Result<()> {
    if v.len() != n {
        return Err(VerifyError::Dimension {
            what,
            expected: (n, 1),
            actual: (v.len(), 1),
        });
    }
    if let Some((row, &value)) = v.iter().enumerate().find(|(_, x)| !x.is_finite()) {
        return Err(VerifyError::NonFinite {
            what,
            row,
            col: 0,
            value,
        });
    }
    Ok(())
}

fn row_major(m: MatRef<'_, f64>) -> Vec<f64> {
    let mut v = Vec::with_capacity(m.nrows() * m.ncols());
    for i in 0..m.nrows() {
        for j in 0..m.ncols() {
            v.push(m[(i, j)]);
        }
    }
    v
}

/// Euclidean norm, scaled against overflow.
pub(crate) fn norm2(x: &[f64]) -> f64 {
    let scale = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if scale == 0.0 || !scale.is_finite() {
        return if x.iter().any(|v| v.is_nan()) {
            f64::INFINITY
        } else {
            scale
        };
    }
    scale * x.iter().map(|v| (v / scale).powi(2)).sum::<f64>().sqrt()
}

/// Index and value of the first maximum.
pub(crate) fn argmax(v: &[f64]) -> (usize, f64) {
    let mut best = (0, f64::NEG_INFINITY);
    for (i, &x) in v.iter().enumerate() {
        if x > best.1 {
            best = (i, x);
        }
    }
    best
}
