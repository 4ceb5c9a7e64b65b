//! Small dense helpers. `norm1` and `inverse_rcond` are public
//! for the other s2c crates (the CARE solver of `s2c-baselines` uses them); the block
//! helpers are internal.
//!
//! Operator 1-norm `‖M‖₁ = max_j Σ_i |m_ij|`, inverse with the exact 1-norm reciprocal
//! condition number `rcond(M) = 1 / (‖M‖₁ ‖M⁻¹‖₁)`, and block assembly.
//!
//! # References
//! - N. J. Higham, *Accuracy and Stability of Numerical Algorithms*, 2nd ed., SIAM, 2002,
//!   §15 (condition number estimation).

use faer::linalg::solvers::DenseSolveCore;
use faer::{Mat, MatRef};

use crate::error::{LtiError, Result};

/// Operator 1-norm (largest absolute column sum). faer's `norm_l1` is the entrywise sum,
/// which is not what the Padé and Tustin thresholds are stated in.
pub fn norm1(m: MatRef<'_, f64>) -> f64 {
    let mut best = 0.0_f64;
    for j in 0..m.ncols() {
        let mut s = 0.0;
        for i in 0..m.nrows() {
            s += m[(i, j)].abs();
        }
        // NaN propagates: a NaN column sum makes the norm NaN.
        if s.is_nan() {
            return f64::NAN;
        }
        best = best.max(s);
    }
    best
}

/// `M⁻¹` by LU with partial pivoting, and `rcond₁(M)`. A singular or numerically
/// singular `M` gives `rcond = 0` (the inverse then holds non-finite entries and must not
/// be used); a non-square one is an [`LtiError::Dimension`] error naming it `matrix`.
///
/// ```
/// use faer::mat;
/// use s2c_lti::linalg::inverse_rcond;
/// let (inv, rcond) = inverse_rcond(mat![[2.0, 0.0], [0.0, 4.0]].as_ref(), "M").unwrap();
/// assert!((inv[(1, 1)] - 0.25).abs() < 1e-15 && (rcond - 0.5).abs() < 1e-15);
/// assert!(inverse_rcond(faer::Mat::<f64>::zeros(2, 3).as_ref(), "M").is_err());
/// ```
pub fn inverse_rcond(m: MatRef<'_, f64>, matrix: &'static str) -> Result<(Mat<f64>, f64)> {
    if m.nrows() != m.ncols() {
        return Err(LtiError::Dimension {
            matrix,
            expected: (m.nrows(), m.nrows()),
            actual: (m.nrows(), m.ncols()),
        });
    }
    if m.nrows() == 0 {
        return Ok((Mat::zeros(0, 0), 1.0));
    }
    let inv = m.partial_piv_lu().inverse();
    let ni = norm1(inv.as_ref());
    let nm = norm1(m);
    let rcond = if ni.is_finite() && nm > 0.0 {
        1.0 / (nm * ni)
    } else {
        0.0
    };
    Ok((inv, rcond))
}

/// `[[a, b], [c, d]]` for blocks of compatible shapes.
pub(crate) fn block2(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    d: MatRef<'_, f64>,
) -> Mat<f64> {
    let (r1, c1) = (a.nrows(), a.ncols());
    let (r2, c2) = (c.nrows(), b.ncols());
    debug_assert!(b.nrows() == r1 && c.ncols() == c1 && d.nrows() == r2 && d.ncols() == c2);
    let mut out = Mat::zeros(r1 + r2, c1 + c2);
    out.as_mut().submatrix_mut(0, 0, r1, c1).copy_from(a);
    out.as_mut().submatrix_mut(0, c1, r1, c2).copy_from(b);
    out.as_mut().submatrix_mut(r1, 0, r2, c1).copy_from(c);
    out.as_mut().submatrix_mut(r1, c1, r2, c2).copy_from(d);
    out
}

/// `[a, b]` side by side.
pub(crate) fn hcat(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> Mat<f64> {
    debug_assert_eq!(a.nrows(), b.nrows());
    let mut out = Mat::zeros(a.nrows(), a.ncols() + b.ncols());
    out.as_mut()
        .submatrix_mut(0, 0, a.nrows(), a.ncols())
        .copy_from(a);
    out.as_mut()
        .submatrix_mut(0, a.ncols(), b.nrows(), b.ncols())
        .copy_from(b);
    out
}

/// `[a; b]` stacked.
pub(crate) fn vcat(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> Mat<f64> {
    debug_assert_eq!(a.ncols(), b.ncols());
    let mut out = Mat::zeros(a.nrows() + b.nrows(), a.ncols());
    out.as_mut()
        .submatrix_mut(0, 0, a.nrows(), a.ncols())
        .copy_from(a);
    out.as_mut()
        .submatrix_mut(a.nrows(), 0, b.nrows(), b.ncols())
        .copy_from(b);
    out
}

/// `true` when every entry is finite.
pub(crate) fn all_finite(m: MatRef<'_, f64>) -> bool {
    (0..m.ncols()).all(|j| (0..m.nrows()).all(|i| m[(i, j)].is_finite()))
}

/// An owned copy of the block `rows × cols` at `(r0, c0)`.
pub(crate) fn block(
    m: MatRef<'_, f64>,
    r0: usize,
    c0: usize,
    rows: usize,
    cols: usize,
) -> Mat<f64> {
    m.submatrix(r0, c0, rows, cols).to_owned()
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use faer::mat;

    /// A non-square matrix used to reach `.inverse()` past a debug_assert and panic in
    /// release builds; it is now a Dimension error naming the matrix (checked form) or
    /// `rcond = 0` with a NaN matrix (unchecked form).
    #[test]
    fn non_square_is_a_dimension_error_not_a_panic() {
        let m = Mat::<f64>::zeros(2, 3);
        match inverse_rcond(m.as_ref(), "I + A") {
            Err(LtiError::Dimension {
                matrix: "I + A",
                expected: (2, 2),
                actual: (2, 3),
            }) => {}
            other => panic!("expected a Dimension error, got {other:?}"),
        }
    }

    #[test]
    fn inverse_and_rcond_of_a_2x2() {
        // [[4, 7], [2, 6]]⁻¹ = [[0.6, −0.7], [−0.2, 0.4]] (det 10); ‖M‖₁ = 13,
        // ‖M⁻¹‖₁ = 1.1, so rcond = 1/14.3. Tolerance: a few ulps of an LU solve.
        let m = mat![[4.0, 7.0], [2.0, 6.0]];
        let (inv, rcond) = inverse_rcond(m.as_ref(), "M").unwrap();
        let exact = mat![[0.6, -0.7], [-0.2, 0.4]];
        for i in 0..2 {
            for j in 0..2 {
                assert_relative_eq!(inv[(i, j)], exact[(i, j)], max_relative = 1e-14);
            }
        }
        assert_relative_eq!(rcond, 1.0 / 14.3, max_relative = 1e-14);
    }
}
