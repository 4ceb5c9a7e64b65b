//! A small deterministic Nelder–Mead simplex minimiser.
//!
//! Minimise `f: ℝⁿ → ℝ` without derivatives. The simplex starts at `x₀` and
//! `x₀ + δ_i e_i` with `δ_i = relative_step·x₀,i` (or `zero_step` when `x₀,i = 0`), as
//! SciPy does by default. Each iteration orders the vertices, reflects the worst through the
//! centroid of the others (coefficient 1), then expands (2), contracts outside or inside
//! (½) or shrinks towards the best vertex (½), the standard rules of Lagarias et al.
//! (1998). It stops when `max_i |f_i − f_best| ≤ f_tol` and
//! `max_i ‖x_i − x_best‖_∞ ≤ x_tol` (SciPy's `fatol`/`xatol`), or after `max_evaluations`
//! function values. A NaN value counts as `+∞`. There is no randomness: the same input
//! gives the same iterates, bit for bit.
//!
//! ```
//! use s2c_baselines::{nelder_mead, NelderMeadOptions};
//! let r = nelder_mead(|x| (x[0] - 1.0).powi(2) + (x[1] + 2.0).powi(2), &[0.0, 0.0],
//!                     &NelderMeadOptions::default()).unwrap();
//! assert!(r.converged && (r.x[0] - 1.0).abs() < 1e-4 && (r.x[1] + 2.0).abs() < 1e-4);
//! ```
//!
//! # References
//! - J. A. Nelder, R. Mead, "A simplex method for function minimization", *The Computer
//!   Journal* 7(4), 1965.
//! - J. C. Lagarias, J. A. Reeds, M. H. Wright, P. E. Wright, "Convergence properties of
//!   the Nelder–Mead simplex method in low dimensions", *SIAM J. Optim.* 9(1), 1998.
//! - SciPy, `scipy.optimize.minimize(method='Nelder-Mead')` (initial simplex, stopping
//!   rule).

use serde::Serialize;

use crate::error::{BaselineError, Result};

/// Options of [`nelder_mead`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NelderMeadOptions {
    /// Cap on function evaluations (default 2000; at least n + 1).
    pub max_evaluations: usize,
    /// Absolute tolerance on the vertices (default 1e-8; ≥ 0).
    pub x_tol: f64,
    /// Absolute tolerance on the function values (default 1e-8; ≥ 0).
    pub f_tol: f64,
    /// Initial edge relative to a nonzero coordinate (default 0.05; nonzero, finite).
    pub relative_step: f64,
    /// Initial edge for a zero coordinate (default 0.00025; nonzero, finite).
    pub zero_step: f64,
}

impl Default for NelderMeadOptions {
    fn default() -> Self {
        Self {
            max_evaluations: 2000,
            x_tol: 1e-8,
            f_tol: 1e-8,
            relative_step: 0.05,
            zero_step: 0.00025,
        }
    }
}

/// The result of [`nelder_mead`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NelderMeadResult {
    /// The best vertex found.
    pub x: Vec<f64>,
    /// `f(x)`.
    pub f: f64,
    /// Function evaluations used.
    pub evaluations: usize,
    /// Simplex iterations.
    pub iterations: usize,
    /// Whether the tolerances were met (otherwise the evaluation cap stopped it).
    pub converged: bool,
}

fn invalid(option: &'static str, value: f64, expected: &'static str) -> BaselineError {
    BaselineError::InvalidOption {
        option,
        value,
        expected,
    }
}

/// Minimises `f` from `x0` (see the module docs).
///
/// Errors: an empty or non-finite `x0` ([`BaselineError::Dimension`],
/// [`BaselineError::NonFinite`]) or an option out of range.
pub fn nelder_mead<F: FnMut(&[f64]) -> f64>(
    mut f: F,
    x0: &[f64],
    opts: &NelderMeadOptions,
) -> Result<NelderMeadResult> {
    let n = x0.len();
    if n == 0 {
        return Err(BaselineError::Dimension {
            matrix: "x0",
            expected: (1, 1),
            actual: (0, 1),
        });
    }
    if let Some((row, &value)) = x0.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(BaselineError::NonFinite {
            matrix: "x0",
            row,
            col: 0,
            value,
        });
    }
    if opts.max_evaluations < n + 1 {
        return Err(invalid(
            "max_evaluations",
            opts.max_evaluations as f64,
            "at least the number of simplex vertices, n + 1",
        ));
    }
    if !(opts.x_tol >= 0.0 && opts.x_tol.is_finite()) {
        return Err(invalid("x_tol", opts.x_tol, "finite and >= 0"));
    }
    if !(opts.f_tol >= 0.0 && opts.f_tol.is_finite()) {
        return Err(invalid("f_tol", opts.f_tol, "finite and >= 0"));
    }
    if !(opts.relative_step.is_finite() && opts.relative_step != 0.0) {
        return Err(invalid(
            "relative_step",
            opts.relative_step,
            "finite and nonzero",
        ));
    }
    if !(opts.zero_step.is_finite() && opts.zero_step != 0.0) {
        return Err(invalid("zero_step", opts.zero_step, "finite and nonzero"));
    }
    let mut evaluations = 0;
    let mut eval = |x: &[f64], evaluations: &mut usize| {
        *evaluations += 1;
        let v = f(x);
        if v.is_nan() {
            f64::INFINITY
        } else {
            v
        }
    };
    let mut simplex: Vec<Vec<f64>> = Vec::with_capacity(n + 1);
    simplex.push(x0.to_vec());
    for i in 0..n {
        let mut v = x0.to_vec();
        v[i] = if x0[i] != 0.0 {
            x0[i] * (1.0 + opts.relative_step)
        } else {
            opts.zero_step
        };
        simplex.push(v);
    }
    let mut values: Vec<f64> = simplex.iter().map(|v| eval(v, &mut evaluations)).collect();
    let mut iterations = 0;
    let mut converged = false;
    loop {
        // Order best → worst; the stable sort keeps ties in insertion order.
        let mut order: Vec<usize> = (0..=n).collect();
        order.sort_by(|&i, &j| values[i].total_cmp(&values[j]));
        simplex = order.iter().map(|&i| simplex[i].clone()).collect();
        values = order.iter().map(|&i| values[i]).collect();
        let f_spread = values[1..]
            .iter()
            .map(|v| (v - values[0]).abs())
            .fold(0.0_f64, f64::max);
        let x_spread = simplex[1..]
            .iter()
            .map(|v| {
                v.iter()
                    .zip(&simplex[0])
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0_f64, f64::max)
            })
            .fold(0.0_f64, f64::max);
        // An infinite best value has no meaningful spread: keep searching.
        if values[0].is_finite() && f_spread <= opts.f_tol && x_spread <= opts.x_tol {
            converged = true;
            break;
        }
        if evaluations >= opts.max_evaluations {
            break;
        }
        iterations += 1;
        let centroid: Vec<f64> = (0..n)
            .map(|k| simplex[..n].iter().map(|v| v[k]).sum::<f64>() / n as f64)
            .collect();
        let worst = simplex[n].clone();
        let point = |t: f64| -> Vec<f64> {
            centroid
                .iter()
                .zip(&worst)
                .map(|(c, w)| c + t * (c - w))
                .collect()
        };
        let xr = point(1.0);
        let fr = eval(&xr, &mut evaluations);
        if fr < values[0] {
            let xe = point(2.0);
            let fe = eval(&xe, &mut evaluations);
            if fe < fr {
                simplex[n] = xe;
                values[n] = fe;
            } else {
                simplex[n] = xr;
                values[n] = fr;
            }
            continue;
        }
        if fr < values[n - 1] {
            simplex[n] = xr;
            values[n] = fr;
            continue;
        }
        let (xc, fc, accept) = if fr < values[n] {
            let xc = point(0.5);
            let fc = eval(&xc, &mut evaluations);
            (xc, fc, fc <= fr)
        } else {
            let xc = point(-0.5);
            let fc = eval(&xc, &mut evaluations);
            (xc, fc, fc < values[n])
        };
        if accept {
            simplex[n] = xc;
            values[n] = fc;
            continue;
        }
        // Shrink towards the best vertex.
        for i in 1..=n {
            let v: Vec<f64> = simplex[i]
                .iter()
                .zip(&simplex[0])
                .map(|(x, b)| b + 0.5 * (x - b))
                .collect();
            values[i] = eval(&v, &mut evaluations);
            simplex[i] = v;
        }
    }
    Ok(NelderMeadResult {
        x: simplex[0].clone(),
        f: values[0],
        evaluations,
        iterations,
        converged,
    })
}
