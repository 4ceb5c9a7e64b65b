//! The principal real matrix logarithm by inverse scaling and squaring.
//!
//! For a real `A` with no eigenvalue on the closed negative real axis `(−∞, 0]`, the
//! principal logarithm `log A` (the unique `X` with `e^X = A` and `|Im λ(X)| < π`) is real.
//! It is computed as
//!
//! ```text
//! A^(1/2^k) = I + Y  with ‖Y‖₁ ≤ 1/4      (k square roots),
//! log A = 2^k · log(I + Y),   log(I + Y) ≈ r_8(Y) = Σ_{j=1..8} w_j Y (I + x_j Y)⁻¹,
//! ```
//!
//! where `r_8` is the [8/8] Padé approximant of `log(1 + y)` in partial fractions
//! (`x_j`, `w_j` the 8-point Gauss–Legendre nodes and weights on [0, 1]). For scalars
//! `|y| ≤ 1/4` its error is below 1e-18, so the truncation error is negligible beside
//! rounding.
//!
//! Square roots use the product form of the Denman–Beavers iteration with determinant
//! scaling (switched off once close to convergence):
//!
//! ```text
//! M₀ = X₀ = A,  μ_k = |det M_k|^(−1/(2n)),
//! X_{k+1} = ½ μ_k X_k (I + μ_k⁻² M_k⁻¹),   M_{k+1} = ½ (I + (μ_k² M_k + μ_k⁻² M_k⁻¹) / 2),
//! ```
//!
//! `M_k → I`, `X_k → A^(1/2)`. It fails ([`LtiError::NoConvergence`]) if `M_k` does not
//! reach `I` within 100 steps.
//!
//! An eigenvalue `λ` counts as on the closed negative real axis, and gives
//! [`LtiError::NoRealLogarithm`], when `Re λ ≤ 0` and `|Im λ| ≤ 1e-8 |λ|`, or when
//! `|λ| ≤ 1e-14 max(1, ‖A‖₁)` (numerically singular).
//!
//! ```
//! use faer::mat;
//! // log of the rotation by w is [[0, w], [-w, 0]] for |w| < π.
//! let w = 2.0_f64;
//! let l = s2c_lti::logm(mat![[w.cos(), w.sin()], [-w.sin(), w.cos()]].as_ref()).unwrap();
//! assert!((l[(0, 1)] - w).abs() < 1e-13 && l[(0, 0)].abs() < 1e-13);
//! ```
//!
//! # References
//! - A. H. Al-Mohy and N. J. Higham, "Improved inverse scaling and squaring algorithms
//!   for the matrix logarithm", *SIAM J. Sci. Comput.* 34(4):C153–C169, 2012.
//! - N. J. Higham, *Functions of Matrices: Theory and Computation*, SIAM, 2008, §6.3
//!   (Denman–Beavers, product form and scaling), §11.4–11.5 (Padé approximants of the
//!   logarithm, inverse scaling and squaring).

use faer::linalg::solvers::Solve;
use faer::{Mat, MatRef};
use num_complex::Complex64;

use crate::analysis::eigenvalues;
use crate::error::{LtiError, Result};
use crate::linalg::{inverse_rcond, norm1};
use crate::model::check_finite;

/// Square roots are taken until `‖A^(1/2^k) − I‖₁` is at most this.
const LOG_THETA: f64 = 0.25;
/// Degree of the Padé approximant of `log(1 + y)`.
const LOG_PADE_DEGREE: usize = 8;
/// At most this many square roots (`2^60` covers any finite double spectrum).
const MAX_ROOTS: usize = 60;
/// Denman–Beavers steps per square root.
const MAX_DB_STEPS: usize = 100;

/// The principal real logarithm of `a` (see the module docs).
///
/// Errors: not square or non-finite ([`LtiError::Dimension`], [`LtiError::NonFinite`]),
/// an eigenvalue on the closed negative real axis ([`LtiError::NoRealLogarithm`]), or a
/// square-root iteration that fails ([`LtiError::NoConvergence`]).
pub fn logm(a: MatRef<'_, f64>) -> Result<Mat<f64>> {
    logm_named(a, "A")
}

pub(crate) fn logm_named(a: MatRef<'_, f64>, name: &'static str) -> Result<Mat<f64>> {
    if a.nrows() != a.ncols() {
        return Err(LtiError::Dimension {
            matrix: name,
            expected: (a.nrows(), a.nrows()),
            actual: (a.nrows(), a.ncols()),
        });
    }
    check_finite(name, a)?;
    let n = a.nrows();
    if n == 0 {
        return Ok(Mat::zeros(0, 0));
    }
    check_no_negative_real_eigenvalue(a, name)?;

    let eye = Mat::<f64>::identity(n, n);
    let mut x = a.to_owned();
    let mut k = 0;
    while norm1((&x - &eye).as_ref()) > LOG_THETA {
        if k == MAX_ROOTS {
            return Err(LtiError::NoConvergence {
                method: "inverse scaling and squaring (square roots)",
                iterations: k,
            });
        }
        x = sqrtm_db(x.as_ref())?;
        k += 1;
    }
    let y = &x - &eye;
    let (nodes, weights) = gauss_legendre_01(LOG_PADE_DEGREE);
    let mut r = Mat::<f64>::zeros(n, n);
    for (xj, wj) in nodes.iter().zip(&weights) {
        // Y and I + x_j Y commute, so Y (I + x_j Y)⁻¹ = (I + x_j Y)⁻¹ Y.
        let den = &eye + *xj * &y;
        let term = den.partial_piv_lu().solve(&y);
        r += *wj * &term;
    }
    let out = 2f64.powi(k as i32) * &r;
    if !crate::linalg::all_finite(out.as_ref()) {
        return Err(LtiError::NoConvergence {
            method: "matrix logarithm (Padé stage)",
            iterations: k,
        });
    }
    Ok(out)
}

/// Refuses matrices with an eigenvalue on the closed negative real axis (tolerances in
/// the module docs).
pub(crate) fn check_no_negative_real_eigenvalue(
    a: MatRef<'_, f64>,
    name: &'static str,
) -> Result<()> {
    let scale = norm1(a).max(1.0);
    for l in eigenvalues(a)? {
        let on_axis = l.re <= 0.0 && l.im.abs() <= 1e-8 * l.norm();
        if on_axis || l.norm() <= 1e-14 * scale {
            return Err(LtiError::NoRealLogarithm {
                matrix: name,
                eigenvalue: l,
            });
        }
    }
    Ok(())
}

/// `A^(1/2)` by the scaled product Denman–Beavers iteration.
fn sqrtm_db(a: MatRef<'_, f64>) -> Result<Mat<f64>> {
    let n = a.nrows();
    let eye = Mat::<f64>::identity(n, n);
    let mut m = a.to_owned();
    let mut x = a.to_owned();
    let mut scaling = true;
    let mut prev = f64::INFINITY;
    for step in 0..MAX_DB_STEPS {
        let (minv, rcond) = inverse_rcond(m.as_ref(), "A")?;
        if rcond == 0.0 || !rcond.is_finite() {
            return Err(LtiError::NoConvergence {
                method: "Denman–Beavers square root",
                iterations: step,
            });
        }
        let mu = if scaling {
            let det = m.determinant();
            let mu = det.abs().powf(-1.0 / (2.0 * n as f64));
            if mu.is_finite() && mu > 0.0 {
                mu
            } else {
                1.0
            }
        } else {
            1.0
        };
        let mu2 = mu * mu;
        let minv_s = (1.0 / mu2) * &minv;
        x = (0.5 * mu) * (&x * (&eye + &minv_s));
        m = 0.5 * (&eye + 0.5 * (mu2 * &m + &minv_s));
        let res = norm1((&m - &eye).as_ref());
        if !res.is_finite() {
            break;
        }
        if res < 1e-2 {
            scaling = false;
        }
        // Converged, or stagnating at the rounding level after quadratic convergence.
        if res <= 1e-14 * n as f64 || (res <= 1e-8 && res >= 0.5 * prev) {
            return Ok(x);
        }
        prev = res;
    }
    Err(LtiError::NoConvergence {
        method: "Denman–Beavers square root",
        iterations: MAX_DB_STEPS,
    })
}

/// `m`-point Gauss–Legendre nodes and weights on [0, 1] (Newton on the Legendre
/// polynomial from Chebyshev-like starting points).
fn gauss_legendre_01(m: usize) -> (Vec<f64>, Vec<f64>) {
    let mut nodes = Vec::with_capacity(m);
    let mut weights = Vec::with_capacity(m);
    for i in 1..=m {
        let mut x = (std::f64::consts::PI * (i as f64 - 0.25) / (m as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            // Legendre recurrence for P_m(x) and its derivative.
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=m {
                let kf = k as f64;
                let p2 = ((2.0 * kf - 1.0) * x * p1 - (kf - 1.0) * p0) / kf;
                p0 = p1;
                p1 = p2;
            }
            dp = m as f64 * (x * p1 - p0) / (x * x - 1.0);
            let dx = p1 / dp;
            x -= dx;
            if dx.abs() <= 1e-16 {
                break;
            }
        }
        let w = 2.0 / ((1.0 - x * x) * dp * dp);
        nodes.push(0.5 * (x + 1.0));
        weights.push(0.5 * w);
    }
    (nodes, weights)
}

/// The eigenvalue of `a` nearest to `target` (NaN if the eigenvalues cannot be found).
pub(crate) fn nearest_eigenvalue(a: MatRef<'_, f64>, target: f64) -> Complex64 {
    let t = Complex64::new(target, 0.0);
    eigenvalues(a)
        .ok()
        .and_then(|ev| {
            ev.into_iter()
                .min_by(|x, y| (x - t).norm().total_cmp(&(y - t).norm()))
        })
        .unwrap_or(Complex64::new(f64::NAN, f64::NAN))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_legendre_integrates_polynomials_exactly() {
        // An m-point rule is exact up to degree 2m − 1: ∫₀¹ x^d dx = 1/(d + 1).
        let (x, w) = gauss_legendre_01(LOG_PADE_DEGREE);
        for d in 0..(2 * LOG_PADE_DEGREE) {
            let q: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(d as i32)).sum();
            assert!(
                (q - 1.0 / (d as f64 + 1.0)).abs() < 1e-15,
                "degree {d}: {q}"
            );
        }
    }

    #[test]
    fn pade_error_bound_at_theta() {
        // Scalar check of the module docs' claim that truncation is negligible at |y| ≤ θ:
        // r_8(y) agrees with the library ln_1p to a few units of rounding (8 terms summed).
        let (x, w) = gauss_legendre_01(LOG_PADE_DEGREE);
        for y in [-LOG_THETA, LOG_THETA, 0.1, -0.01] {
            let r: f64 = x.iter().zip(&w).map(|(x, w)| w * y / (1.0 + x * y)).sum();
            let exact = f64::ln_1p(y);
            let err = (r - exact).abs();
            assert!(err <= 8.0 * f64::EPSILON * exact.abs(), "y = {y}: {err:e}");
        }
    }

    #[test]
    fn db_square_root() {
        let a = faer::mat![[4.0, 1.0, 0.0], [0.0, 9.0, 2.0], [0.5, 0.0, 16.0]];
        let s = sqrtm_db(a.as_ref()).unwrap();
        let r = &s * &s - &a;
        assert!(norm1(r.as_ref()) <= 1e-13 * norm1(a.as_ref()));
    }
}
