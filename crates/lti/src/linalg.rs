//! Small dense helpers. `norm1`, `inverse_rcond` and the unblocked Cholesky
//! factorisation are public for the other s2c crates (the CARE solver of `s2c-baselines`,
//! the certificate of `s2c-lmi`, the H∞ Hamiltonian of `s2c-verify`); the block helpers
//! are internal.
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

/// Order up to which [`SmallLu`] inverts: below it faer's blocked LU and inverse spend
/// more on scratch allocation and dispatch than on flops (the sign iteration of a 2n = 8
/// Hamiltonian took 3 µs per inverse through faer).
pub(crate) const SMALL_INVERSE_MAX: usize = 48;

/// Unblocked LU with partial pivoting and the inverse from it, in buffers reused across
/// calls (column-major, order n).
#[derive(Debug, Default)]
pub(crate) struct SmallLu {
    lu: Vec<f64>,
    perm: Vec<usize>,
}

impl SmallLu {
    /// Writes `m⁻¹` into `inv` and returns `Σ ln|u_ii|` (`ln|det m|`); `None` on an exactly
    /// zero or non-finite pivot (the caller reads that as singular).
    pub(crate) fn inverse_into(
        &mut self,
        m: MatRef<'_, f64>,
        mut inv: faer::MatMut<'_, f64>,
    ) -> Option<f64> {
        let n = m.nrows();
        self.lu.clear();
        self.lu.extend((0..n * n).map(|idx| m[(idx % n, idx / n)]));
        self.perm.clear();
        self.perm.extend(0..n);
        let lu = &mut self.lu;
        let mut logdet = 0.0;
        for k in 0..n {
            let (mut p, mut best) = (k, lu[k + k * n].abs());
            for i in k + 1..n {
                let v = lu[i + k * n].abs();
                if v > best {
                    (p, best) = (i, v);
                }
            }
            if !(best > 0.0 && best.is_finite()) {
                return None;
            }
            if p != k {
                for j in 0..n {
                    lu.swap(k + j * n, p + j * n);
                }
                self.perm.swap(k, p);
            }
            let piv = lu[k + k * n];
            logdet += piv.abs().ln();
            for i in k + 1..n {
                lu[i + k * n] /= piv;
            }
            for j in k + 1..n {
                let f = lu[k + j * n];
                if f != 0.0 {
                    for i in k + 1..n {
                        lu[i + j * n] -= lu[i + k * n] * f;
                    }
                }
            }
        }
        // Column j of m⁻¹ solves L U x = P e_j.
        for j in 0..n {
            let mut col = inv.as_mut().col_mut(j);
            for i in 0..n {
                col[i] = if self.perm[i] == j { 1.0 } else { 0.0 };
            }
            for k in 0..n {
                let y = col[k];
                if y != 0.0 {
                    for i in k + 1..n {
                        col[i] -= lu[i + k * n] * y;
                    }
                }
            }
            for k in (0..n).rev() {
                col[k] /= lu[k + k * n];
                let y = col[k];
                if y != 0.0 {
                    for i in 0..k {
                        col[i] -= lu[i + k * n] * y;
                    }
                }
            }
        }
        Some(logdet)
    }
}

/// The Cholesky factor `L` (`M = L Lᵀ`) of the symmetric n × n column-major matrix in `l`,
/// in place in its lower triangle (the strict upper triangle is left as it was, and read
/// nowhere): unblocked and right-looking, for the small orders where faer's blocked `llt`
/// spends more on scratch allocation than on flops (the certificate's Ψ, the γ²I − DᵀD of
/// the H∞ Hamiltonian). `false` when a pivot is not positive (or NaN): M is not
/// numerically positive definite.
///
/// ```
/// // [[4, 2], [2, 5]] = L Lᵀ with L = [[2, 0], [1, 2]].
/// let mut l = vec![4.0, 2.0, 2.0, 5.0];
/// assert!(s2c_lti::linalg::cholesky_in_place(&mut l, 2));
/// assert_eq!([l[0], l[1], l[3]], [2.0, 1.0, 2.0]);
/// let mut x = vec![8.0, 9.0]; // M⁻¹ [8, 9] = [22, 20] / 16
/// s2c_lti::linalg::cholesky_solve_in_place(&l, 2, &mut x);
/// assert!((x[0] - 1.375).abs() < 1e-15 && (x[1] - 1.25).abs() < 1e-15);
/// assert!(!s2c_lti::linalg::cholesky_in_place(&mut vec![1.0, 2.0, 2.0, 1.0], 2));
/// ```
pub fn cholesky_in_place(l: &mut [f64], n: usize) -> bool {
    debug_assert_eq!(l.len(), n * n);
    for k in 0..n {
        let d = l[k + k * n];
        // NaN fails too.
        if d.is_nan() || d <= 0.0 {
            return false;
        }
        let r = d.sqrt();
        l[k + k * n] = r;
        for i in k + 1..n {
            l[i + k * n] /= r;
        }
        for j in k + 1..n {
            let f = l[j + k * n];
            if f != 0.0 {
                for i in j..n {
                    l[i + j * n] -= l[i + k * n] * f;
                }
            }
        }
    }
    true
}

/// `X ← (L Lᵀ)⁻¹ X` for the factor of [`cholesky_in_place`] (order n) and the column-major
/// n × r matrix `x` (r = `x.len() / n`).
pub fn cholesky_solve_in_place(l: &[f64], n: usize, x: &mut [f64]) {
    for col in x.chunks_exact_mut(n) {
        for i in 0..n {
            let s = col[i] - (0..i).map(|t| l[i + t * n] * col[t]).sum::<f64>();
            col[i] = s / l[i + i * n];
        }
        for i in (0..n).rev() {
            let s = col[i] - (i + 1..n).map(|t| l[t + i * n] * col[t]).sum::<f64>();
            col[i] = s / l[i + i * n];
        }
    }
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

    /// The unblocked inverse of the sign iteration against faer's: the residual
    /// ‖M M⁻¹ − I‖₁ within 10 n u ‖M‖₁ ‖M⁻¹‖₁ (the first-order bound of an LU inverse with
    /// room), ln|det M| against faer's LU pivots, on seeded random matrices of order 1–48
    /// with rows of very different scale; a singular matrix is `None`.
    #[test]
    fn small_inverse_matches_faer() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(17);
        let mut lu = SmallLu::default();
        for n in (1..=SMALL_INVERSE_MAX)
            .step_by(3)
            .chain([SMALL_INVERSE_MAX])
        {
            let m = Mat::from_fn(n, n, |i, _| {
                rng.gen_range(-1.0..1.0) * if i % 4 == 0 { 1e3 } else { 1.0 }
            });
            let mut inv = Mat::zeros(n, n);
            let logdet = lu.inverse_into(m.as_ref(), inv.as_mut()).unwrap();
            let res = &m * &inv - Mat::<f64>::identity(n, n);
            let bound = 10.0 * n as f64 * f64::EPSILON * norm1(m.as_ref()) * norm1(inv.as_ref());
            assert!(
                norm1(res.as_ref()) <= bound,
                "n = {n}: residual {:e} above {bound:e}",
                norm1(res.as_ref())
            );
            let f = m.partial_piv_lu();
            let faer_logdet: f64 = (0..n).map(|i| f.U()[(i, i)].abs().ln()).sum();
            assert_relative_eq!(
                logdet,
                faer_logdet,
                epsilon = 1e-10 * n as f64,
                max_relative = 1e-12
            );
        }
        let singular = mat![[1.0, 2.0], [2.0, 4.0]];
        let mut inv = Mat::zeros(2, 2);
        assert!(lu.inverse_into(singular.as_ref(), inv.as_mut()).is_none());
    }
}
