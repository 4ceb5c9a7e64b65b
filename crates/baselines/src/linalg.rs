//! Small dense helpers of this crate (not public): input checks, norms, symmetric
//! eigenvalue bounds and block assembly.
//!
//! # References
//! - N. J. Higham, *Accuracy and Stability of Numerical Algorithms*, 2nd ed., SIAM, 2002.

use faer::linalg::solvers::DenseSolveCore;
use faer::{Mat, MatRef, Side};

use crate::error::{BaselineError, Result};

/// `m` must be `rows × cols`.
pub(crate) fn check_shape(
    matrix: &'static str,
    m: MatRef<'_, f64>,
    rows: usize,
    cols: usize,
) -> Result<()> {
    if m.nrows() == rows && m.ncols() == cols {
        Ok(())
    } else {
        Err(BaselineError::Dimension {
            matrix,
            expected: (rows, cols),
            actual: (m.nrows(), m.ncols()),
        })
    }
}

/// Every entry of `m` must be finite (first offender in row-major order).
pub(crate) fn check_finite(matrix: &'static str, m: MatRef<'_, f64>) -> Result<()> {
    for row in 0..m.nrows() {
        for col in 0..m.ncols() {
            let value = m[(row, col)];
            if !value.is_finite() {
                return Err(BaselineError::NonFinite {
                    matrix,
                    row,
                    col,
                    value,
                });
            }
        }
    }
    Ok(())
}

/// Largest absolute entry.
pub(crate) fn max_abs(m: MatRef<'_, f64>) -> f64 {
    let mut best = 0.0_f64;
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            best = best.max(m[(i, j)].abs());
        }
    }
    best
}

/// Frobenius norm.
pub(crate) fn fro(m: MatRef<'_, f64>) -> f64 {
    m.norm_l2()
}

/// Operator 1-norm (largest absolute column sum).
pub(crate) fn norm1(m: MatRef<'_, f64>) -> f64 {
    let mut best = 0.0_f64;
    for j in 0..m.ncols() {
        let s: f64 = (0..m.nrows()).map(|i| m[(i, j)].abs()).sum();
        if s.is_nan() {
            return f64::NAN;
        }
        best = best.max(s);
    }
    best
}

/// `M⁻¹` by LU with partial pivoting and the 1-norm reciprocal condition number
/// (0 when singular; the inverse must then not be used).
pub(crate) fn inverse_rcond(m: MatRef<'_, f64>) -> (Mat<f64>, f64) {
    if m.nrows() == 0 {
        return (Mat::zeros(0, 0), 1.0);
    }
    let inv = m.partial_piv_lu().inverse();
    let ni = norm1(inv.as_ref());
    let nm = norm1(m);
    let rcond = if ni.is_finite() && nm > 0.0 {
        1.0 / (nm * ni)
    } else {
        0.0
    };
    (inv, rcond)
}

/// `(M + Mᵀ)/2`.
pub(crate) fn symmetrise(m: MatRef<'_, f64>) -> Mat<f64> {
    Mat::from_fn(m.nrows(), m.ncols(), |i, j| 0.5 * (m[(i, j)] + m[(j, i)]))
}

/// Checks that the square matrix `m` is symmetric to `1e-10` relative to its largest
/// entry; returns its symmetric part.
pub(crate) fn check_symmetric(matrix: &'static str, m: MatRef<'_, f64>) -> Result<Mat<f64>> {
    let mut asym = 0.0_f64;
    for j in 0..m.ncols() {
        for i in 0..j {
            asym = asym.max((m[(i, j)] - m[(j, i)]).abs());
        }
    }
    // Products such as C1ᵀC1 are symmetric only up to rounding; anything beyond a few
    // hundred ulps of the largest entry is a real asymmetry.
    let tolerance = 1e-10 * max_abs(m);
    if asym > tolerance {
        return Err(BaselineError::NotSymmetric {
            matrix,
            asymmetry: asym,
            tolerance,
        });
    }
    Ok(symmetrise(m))
}

/// Smallest eigenvalue of a symmetric matrix.
pub(crate) fn min_eigenvalue(matrix: &'static str, m: MatRef<'_, f64>) -> Result<f64> {
    if m.nrows() == 0 {
        return Ok(f64::INFINITY);
    }
    let ev = m
        .self_adjoint_eigenvalues(Side::Lower)
        .map_err(|_| BaselineError::NoConvergence {
            method: if matrix == "R" {
                "symmetric eigenvalues of R"
            } else {
                "symmetric eigenvalues"
            },
            iterations: 0,
        })?;
    Ok(ev.iter().copied().fold(f64::INFINITY, f64::min))
}
