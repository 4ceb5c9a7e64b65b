//! Small dense helpers. `norm1` and `inverse_rcond` are public for the other s2c crates
//! (the CARE solver of `s2c-baselines` uses them); the block helpers are internal.
//!
//! Operator 1-norm `‖M‖₁ = max_j Σ_i |m_ij|`, inverse with the exact 1-norm reciprocal
//! condition number `rcond(M) = 1 / (‖M‖₁ ‖M⁻¹‖₁)`, and block assembly.
//!
//! # References
//! - N. J. Higham, *Accuracy and Stability of Numerical Algorithms*, 2nd ed., SIAM, 2002,
//!   §15 (condition number estimation).

use faer::linalg::solvers::DenseSolveCore;
use faer::{Mat, MatRef};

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
/// be used).
pub fn inverse_rcond(m: MatRef<'_, f64>) -> (Mat<f64>, f64) {
    debug_assert_eq!(m.nrows(), m.ncols());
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
