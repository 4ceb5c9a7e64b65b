//! Small dense helpers of this crate (not public): input checks, norms, symmetric
//! eigenvalue bounds and block assembly.
//!
//! # References
//! - N. J. Higham, *Accuracy and Stability of Numerical Algorithms*, 2nd ed., SIAM, 2002.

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

pub(crate) use s2c_lti::linalg::inverse_rcond;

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
