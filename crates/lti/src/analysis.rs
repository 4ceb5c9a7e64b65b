//! Eigenvalues, stability and frequency response.
//!
//! For a state matrix `A` with eigenvalues `λ_i`:
//!
//! ```text
//! spectral abscissa   α(A) = max_i Re λ_i      continuous-time stable  ⇔ α(A) < 0
//! spectral radius     ρ(A) = max_i |λ_i|       discrete-time stable    ⇔ ρ(A) < 1
//! ```
//!
//! and the transfer matrix of `(A, B, C, D)` at a complex point `s` (or `z` in discrete
//! time, with the same formula):
//!
//! ```text
//! G(s) = C (sI − A)⁻¹ B + D.
//! ```
//!
//! Eigenvalues come from faer's real Schur decomposition (`Mat::eigenvalues`).
//!
//! ```
//! use faer::mat;
//! use s2c_lti::{Complex64, StateSpace, TimeDomain};
//! let sys = StateSpace::new(
//!     mat![[-2.0]], mat![[1.0]], mat![[3.0]], mat![[0.5]], TimeDomain::Continuous,
//! ).unwrap();
//! // G(s) = 3 / (s + 2) + 0.5, so G(0) = 2.
//! let g = sys.evaluate(Complex64::new(0.0, 0.0)).unwrap();
//! assert!((g[(0, 0)].re - 2.0).abs() < 1e-15);
//! assert!(sys.is_stable().unwrap());
//! ```
//!
//! # References
//! - G. H. Golub and C. F. Van Loan, *Matrix Computations*, 4th ed., 2013, §7.5 (QR
//!   algorithm).
//! - K. Zhou, J. C. Doyle and K. Glover, *Robust and Optimal Control*, 1996, §3 (stability,
//!   transfer matrices).

use faer::linalg::solvers::DenseSolveCore;
use faer::{Mat, MatRef};
use num_complex::Complex64;

use crate::error::{LtiError, Result};
use crate::model::{check_finite, Plant, StateSpace, TimeDomain};

/// Eigenvalues of a square real matrix, sorted by decreasing real part and then by
/// decreasing imaginary part (so a conjugate pair appears as `+im` then `−im`).
///
/// Errors: not square ([`LtiError::Dimension`]), a non-finite entry
/// ([`LtiError::NonFinite`]), or the QR iteration failing ([`LtiError::NoConvergence`]).
///
/// ```
/// use faer::mat;
/// let ev = s2c_lti::eigenvalues(mat![[0.0, 1.0], [-1.0, 0.0]].as_ref()).unwrap();
/// assert!((ev[0].im - 1.0).abs() < 1e-15 && (ev[1].im + 1.0).abs() < 1e-15);
/// ```
pub fn eigenvalues(a: MatRef<'_, f64>) -> Result<Vec<Complex64>> {
    if a.nrows() != a.ncols() {
        return Err(LtiError::Dimension {
            matrix: "A",
            expected: (a.nrows(), a.nrows()),
            actual: (a.nrows(), a.ncols()),
        });
    }
    check_finite("A", a)?;
    if a.nrows() == 0 {
        return Ok(Vec::new());
    }
    let mut ev = a.eigenvalues().map_err(|_| LtiError::NoConvergence {
        method: "eigenvalue QR iteration",
        iterations: 0,
    })?;
    ev.sort_by(|x, y| y.re.total_cmp(&x.re).then(y.im.total_cmp(&x.im)));
    Ok(ev)
}

/// Spectral abscissa `max Re λ(A)` (−∞ for an empty matrix).
pub fn spectral_abscissa(a: MatRef<'_, f64>) -> Result<f64> {
    Ok(abscissa_of(&eigenvalues(a)?))
}

/// Spectral radius `max |λ(A)|` (0 for an empty matrix).
pub fn spectral_radius(a: MatRef<'_, f64>) -> Result<f64> {
    Ok(radius_of(&eigenvalues(a)?))
}

/// The decay rate of `x' = A x` or `x[k+1] = A x[k]` in its time domain: −max Re λ(A)
/// (continuous) or −ln ρ(A) / T (discrete, sample time T), so that ‖x(t)‖ decays like
/// e^(−rate·t) in both. Positive means stable; +∞ for an empty or (discrete) nilpotent A.
///
/// ```
/// use faer::mat;
/// use s2c_lti::{decay_rate, TimeDomain};
/// let a = mat![[-0.5, 1.0], [0.0, -2.0]];
/// assert!((decay_rate(a.as_ref(), TimeDomain::Continuous).unwrap() - 0.5).abs() < 1e-12);
/// let ad = mat![[0.5, 0.0], [0.0, 0.25]];
/// let r = decay_rate(ad.as_ref(), TimeDomain::discrete(0.1).unwrap()).unwrap();
/// assert!((r - 2.0_f64.ln() / 0.1).abs() < 1e-12);
/// ```
pub fn decay_rate(a: MatRef<'_, f64>, time: TimeDomain) -> Result<f64> {
    let ev = eigenvalues(a)?;
    Ok(match time {
        TimeDomain::Continuous => -abscissa_of(&ev),
        TimeDomain::Discrete { ts } => -radius_of(&ev).ln() / ts,
    })
}

fn abscissa_of(ev: &[Complex64]) -> f64 {
    ev.iter().map(|l| l.re).fold(f64::NEG_INFINITY, f64::max)
}

fn radius_of(ev: &[Complex64]) -> f64 {
    ev.iter().map(|l| l.norm()).fold(0.0, f64::max)
}

fn stable_for(time: TimeDomain, a: MatRef<'_, f64>) -> Result<bool> {
    let ev = eigenvalues(a)?;
    Ok(match time {
        TimeDomain::Continuous => abscissa_of(&ev) < 0.0,
        TimeDomain::Discrete { .. } => radius_of(&ev) < 1.0,
    })
}

impl StateSpace {
    /// Poles: the eigenvalues of A (order as in [`eigenvalues`]).
    pub fn poles(&self) -> Result<Vec<Complex64>> {
        eigenvalues(self.a())
    }
    /// `max Re λ(A)`.
    pub fn spectral_abscissa(&self) -> Result<f64> {
        spectral_abscissa(self.a())
    }
    /// `max |λ(A)|`.
    pub fn spectral_radius(&self) -> Result<f64> {
        spectral_radius(self.a())
    }
    /// The decay rate in the model's own time domain ([`decay_rate`]).
    pub fn decay_rate(&self) -> Result<f64> {
        decay_rate(self.a(), self.time())
    }
    /// Stability in the model's own time domain: `max Re λ < 0` (continuous) or
    /// `ρ(A) < 1` (discrete). Marginal cases (on the boundary) are unstable.
    pub fn is_stable(&self) -> Result<bool> {
        stable_for(self.time(), self.a())
    }

    /// `G(s) = C (sI − A)⁻¹ B + D` at the complex point `s` (in discrete time the same
    /// formula at `z`).
    ///
    /// Errors with [`LtiError::Singular`] (matrix `"sI - A"` or `"zI - A"`) when `s` is an
    /// eigenvalue of A to working precision, that is when the 1-norm reciprocal condition
    /// number of `sI − A` is below `f64::EPSILON`, and with [`LtiError::NonFinite`]
    /// (matrix `"s"`) for a non-finite point.
    pub fn evaluate(&self, s: Complex64) -> Result<Mat<Complex64>> {
        let name = if self.time().is_continuous() {
            "sI - A"
        } else {
            "zI - A"
        };
        if !(s.re.is_finite() && s.im.is_finite()) {
            return Err(LtiError::NonFinite {
                matrix: "s",
                row: 0,
                col: 0,
                value: if s.re.is_finite() { s.im } else { s.re },
            });
        }
        let (a, b, c, d) = (self.a(), self.b(), self.c(), self.d());
        let n = a.nrows();
        let m = Mat::<Complex64>::from_fn(n, n, |i, j| {
            let diag = if i == j { s } else { Complex64::new(0.0, 0.0) };
            diag - Complex64::new(a[(i, j)], 0.0)
        });
        let inv = m.partial_piv_lu().inverse();
        let rcond = complex_rcond(m.as_ref(), inv.as_ref());
        if rcond.is_nan() || rcond < f64::EPSILON {
            return Err(LtiError::Singular {
                matrix: name,
                rcond: if rcond.is_nan() { 0.0 } else { rcond },
            });
        }
        let bc =
            Mat::<Complex64>::from_fn(b.nrows(), b.ncols(), |i, j| Complex64::new(b[(i, j)], 0.0));
        let cc =
            Mat::<Complex64>::from_fn(c.nrows(), c.ncols(), |i, j| Complex64::new(c[(i, j)], 0.0));
        let x = &inv * &bc;
        let mut g = &cc * &x;
        for j in 0..g.ncols() {
            for i in 0..g.nrows() {
                g[(i, j)] += Complex64::new(d[(i, j)], 0.0);
            }
        }
        Ok(g)
    }
}

fn complex_norm1(m: MatRef<'_, Complex64>) -> f64 {
    let mut best = 0.0_f64;
    for j in 0..m.ncols() {
        let s: f64 = (0..m.nrows()).map(|i| m[(i, j)].norm()).sum();
        if s.is_nan() {
            return f64::NAN;
        }
        best = best.max(s);
    }
    best
}

fn complex_rcond(m: MatRef<'_, Complex64>, inv: MatRef<'_, Complex64>) -> f64 {
    let ni = complex_norm1(inv);
    let nm = complex_norm1(m);
    if !ni.is_finite() || nm == 0.0 {
        return 0.0;
    }
    1.0 / (nm * ni)
}

impl Plant {
    /// Open-loop poles: the eigenvalues of A (order as in [`eigenvalues`]).
    pub fn poles(&self) -> Result<Vec<Complex64>> {
        eigenvalues(self.a())
    }
    /// `max Re λ(A)`.
    pub fn spectral_abscissa(&self) -> Result<f64> {
        spectral_abscissa(self.a())
    }
    /// `max |λ(A)|`.
    pub fn spectral_radius(&self) -> Result<f64> {
        spectral_radius(self.a())
    }
    /// The open-loop decay rate in the plant's own time domain ([`decay_rate`]; negative
    /// for an unstable plant).
    pub fn decay_rate(&self) -> Result<f64> {
        decay_rate(self.a(), self.time())
    }
    /// Open-loop stability in the plant's own time domain (see
    /// [`StateSpace::is_stable`]).
    pub fn is_stable(&self) -> Result<bool> {
        stable_for(self.time(), self.a())
    }
}
