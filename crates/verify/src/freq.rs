//! Frequency response: the largest singular value of the transfer matrix on a grid.
//!
//! For a model `(A, B, C, D)` this evaluates
//!
//! ```text
//! continuous:  σ_max(G(jω)),        G(s) = C (sI − A)⁻¹ B + D,   G(j∞) = D
//! discrete:    σ_max(G(e^{jωT})),   G(z) = C (zI − A)⁻¹ B + D,   T the sample time
//! ```
//!
//! with ω in rad/s. A is reduced once to upper Hessenberg form `H = Qᵀ A Q` by Householder
//! reflections (B̃ = QᵀB, C̃ = CQ), so that each frequency costs one Hessenberg solve,
//! `O(n² · nu)` operations (Gaussian elimination with partial pivoting only ever swaps
//! adjacent rows of a Hessenberg matrix), instead of an `O(n³)` LU factorisation.
//! σ_max is the 2-norm of the vector when G has one row or one column; otherwise the
//! square root of the largest eigenvalue of the smaller Gram matrix (GᴴG or GGᴴ, of G
//! scaled by its largest entry): in closed form for order 2, for orders 3 to 8 on the stack
//! by a Householder reduction to tridiagonal form and Newton's method on its characteristic
//! polynomial, by faer's Hermitian eigensolver above.
//!
//! A point that is exactly a pole (the shifted Hessenberg matrix has a zero pivot) gives
//! σ_max = +∞, the limit of |G| there. The reflectors are scaled by the largest entry of
//! their column and complex quotients use Smith's algorithm, so that no intermediate
//! square overflows for entries above 1e154; a NaN that still appears in G is an error,
//! never dropped.
//!
//! # References
//! - A. J. Laub, "Efficient multivariable frequency response computations", *IEEE Trans.
//!   Automatic Control* 26(2), 1981 (the Hessenberg method).
//! - G. H. Golub and C. F. Van Loan, *Matrix Computations*, 4th ed., §7.4 (Householder
//!   reduction to Hessenberg form), §8.3.1 (to tridiagonal form) and §8.4.1 (the
//!   characteristic polynomial of a symmetric tridiagonal matrix by its three-term
//!   recurrence).
//! - R. L. Smith, "Algorithm 116: Complex division", *Communications of the ACM* 5(8),
//!   1962.

use faer::{Mat, MatRef};
use num_complex::Complex64;
use s2c_lti::{StateSpace, TimeDomain};

use crate::error::{Result, VerifyError};

/// A realisation in upper Hessenberg form, ready for fast evaluation at many points.
#[derive(Debug, Clone)]
pub(crate) struct HessenbergRealisation {
    n: usize,
    nu: usize,
    ny: usize,
    /// H = Qᵀ A Q, **row-major** `n × n` (entries below the subdiagonal are zero): the
    /// elimination and the back substitution of [`Self::transfer`] run along rows, which
    /// are then contiguous (column-major made every access a new cache line: a third of
    /// the time of a 160-state evaluation).
    h: Vec<f64>,
    /// B̃ = Qᵀ B, column-major `n × nu`.
    b: Vec<f64>,
    /// C̃ = C Q, `ny × n`.
    c: Mat<f64>,
    /// D, `ny × nu`.
    d: Mat<f64>,
}

impl HessenbergRealisation {
    /// Reduces `(A, B, C, D)` to Hessenberg form.
    pub(crate) fn new(
        a: MatRef<'_, f64>,
        b: MatRef<'_, f64>,
        c: MatRef<'_, f64>,
        d: MatRef<'_, f64>,
    ) -> Self {
        let n = a.nrows();
        let (nu, ny) = (b.ncols(), c.nrows());
        let mut h = a.to_owned();
        let mut bt = b.to_owned();
        let mut ct = c.to_owned();
        let big = a.norm_max();
        let in_range = (crate::hinf::EIG_SAFE_MIN..=crate::hinf::EIG_SAFE_MAX).contains(&big);
        // faer's blocked reduction for large systems whose entries need no scaling (the
        // loop below scales each column against over- and underflow).
        let faer_path = n >= crate::schur::FAER_HESSENBERG_MIN && in_range;
        if faer_path {
            let householder = crate::schur::faer_hessenberg_reflectors(h.as_mut());
            crate::schur::apply_reflectors(
                h.as_ref(),
                householder.as_ref(),
                bt.as_mut(),
                ct.as_mut(),
            );
            crate::schur::clear_below_subdiagonal(h.as_mut());
        }
        let mut v = vec![0.0; n];
        // The column-scaled loop, when faer's reduction did not run.
        let steps = if faer_path { 0 } else { n.saturating_sub(2) };
        for k in 0..steps {
            // Householder vector v that maps h[k+1.., k] onto a multiple of e1. The column
            // is scaled by its largest magnitude first: Σh² overflows for entries ≳ 1e154
            // (and underflows for tiny ones), while the reflector I − τvvᵀ does not depend
            // on the scale of v.
            let big = (k + 1..n).map(|i| h[(i, k)].abs()).fold(0.0, f64::max);
            if big == 0.0 {
                continue;
            }
            for i in k + 1..n {
                v[i] = h[(i, k)] / big;
            }
            let norm = (k + 1..n).map(|i| v[i] * v[i]).sum::<f64>().sqrt();
            // alpha has the sign opposite to x0, so v[0] = x0 − alpha does not cancel.
            let alpha = if v[k + 1] > 0.0 { -norm } else { norm };
            v[k + 1] -= alpha;
            let alpha = alpha * big;
            let vv: f64 = (k + 1..n).map(|i| v[i] * v[i]).sum();
            if vv == 0.0 {
                continue;
            }
            let tau = 2.0 / vv;
            // Left: rows k+1.. of H (columns k..) and of B̃.
            for j in k..n {
                let s: f64 = (k + 1..n).map(|i| v[i] * h[(i, j)]).sum::<f64>() * tau;
                for i in k + 1..n {
                    h[(i, j)] -= s * v[i];
                }
            }
            for j in 0..nu {
                let s: f64 = (k + 1..n).map(|i| v[i] * bt[(i, j)]).sum::<f64>() * tau;
                for i in k + 1..n {
                    bt[(i, j)] -= s * v[i];
                }
            }
            // Right: columns k+1.. of H (all rows) and of C̃.
            for i in 0..n {
                let s: f64 = (k + 1..n).map(|j| h[(i, j)] * v[j]).sum::<f64>() * tau;
                for j in k + 1..n {
                    h[(i, j)] -= s * v[j];
                }
            }
            for i in 0..ny {
                let s: f64 = (k + 1..n).map(|j| ct[(i, j)] * v[j]).sum::<f64>() * tau;
                for j in k + 1..n {
                    ct[(i, j)] -= s * v[j];
                }
            }
            // The reflector maps the column onto alpha·e1 exactly; store that, not the
            // rounding residue.
            h[(k + 1, k)] = alpha;
            for i in k + 2..n {
                h[(i, k)] = 0.0;
            }
        }
        let mut hv = Vec::with_capacity(n * n);
        for i in 0..n {
            for j in 0..n {
                hv.push(h[(i, j)]);
            }
        }
        let mut bv = Vec::with_capacity(n * nu);
        for j in 0..nu {
            for i in 0..n {
                bv.push(bt[(i, j)]);
            }
        }
        Self {
            n,
            nu,
            ny,
            h: hv,
            b: bv,
            c: ct,
            d: d.to_owned(),
        }
    }

    /// G(z) = C (zI − A)⁻¹ B + D, as a column-major `ny × nu` vector, or `None` when
    /// `zI − A` is exactly singular.
    pub(crate) fn transfer(&self, z: Complex64) -> Option<Vec<Complex64>> {
        let mut buffers = Buffers::default();
        self.transfer_into(z, &mut buffers)
            .then(|| std::mem::take(&mut buffers.g))
    }

    /// [`Self::transfer`] into reusable buffers (`buffers.g` holds G); `false` when
    /// `zI − A` is exactly singular. The buffers only save allocations: a small system's
    /// norm evaluates G a few dozen times.
    fn transfer_into(&self, z: Complex64, buffers: &mut Buffers) -> bool {
        let (n, nu, ny) = (self.n, self.nu, self.ny);
        let zero = Complex64::new(0.0, 0.0);
        // M = zI − H (row-major) and X = B̃ (column-major), eliminated in place.
        let Buffers { m, x, g, inv } = buffers;
        inv.clear();
        m.clear();
        m.extend(self.h.iter().map(|&x| Complex64::new(-x, 0.0)));
        for i in 0..n {
            m[i * n + i] += z;
        }
        x.clear();
        x.extend(self.b.iter().map(|&x| Complex64::new(x, 0.0)));
        for k in 0..n {
            // Pivot by |re| + |im| (LAPACK's cabs1): no square to overflow for entries
            // ≳ 1e154, and no hypot, which was a tenth of a small system's norm.
            let cabs1 = |z: Complex64| z.re.abs() + z.im.abs();
            if k + 1 < n && cabs1(m[(k + 1) * n + k]) > cabs1(m[k * n + k]) {
                let (top, bottom) = m.split_at_mut((k + 1) * n);
                top[k * n + k..(k + 1) * n].swap_with_slice(&mut bottom[k..n]);
                for j in 0..nu {
                    x.swap(k + j * n, k + 1 + j * n);
                }
            }
            let pivot = m[k * n + k];
            if pivot == zero {
                return false;
            }
            let r = reciprocal(pivot);
            inv.push(r);
            if k + 1 < n {
                let l = quotient(m[(k + 1) * n + k], pivot, r);
                if l != zero {
                    let (top, bottom) = m.split_at_mut((k + 1) * n);
                    for (lower, upper) in bottom[k + 1..n]
                        .iter_mut()
                        .zip(&top[k * n + k + 1..(k + 1) * n])
                    {
                        *lower -= l * upper;
                    }
                    for j in 0..nu {
                        let u = x[k + j * n];
                        x[k + 1 + j * n] -= l * u;
                    }
                }
            }
        }
        if self.blocked(m) {
            self.finish_blocked(m, x, g);
            return true;
        }
        for j in 0..nu {
            let col = &mut x[j * n..(j + 1) * n];
            for k in (0..n).rev() {
                let row = &m[k * n + k + 1..(k + 1) * n];
                let mut s = col[k];
                for (u, xi) in row.iter().zip(&col[k + 1..]) {
                    s -= u * xi;
                }
                col[k] = quotient(s, m[k * n + k], inv[k]);
            }
        }
        g.clear();
        for j in 0..nu {
            for i in 0..ny {
                let mut s = Complex64::new(self.d[(i, j)], 0.0);
                for k in 0..n {
                    s += x[k + j * n] * self.c[(i, k)];
                }
                g.push(s);
            }
        }
        true
    }

    /// Whether the back substitution and the product with C̃ go through faer's blocked
    /// kernels: for many inputs (they are then O(n²·nu) matrix operations, worth 10–50×
    /// over the scalar loops at n = 160, nu = 160), and only when every entry of the
    /// eliminated factor lies in [2⁻³⁰⁰, 2³⁰⁰] in magnitude (or is zero off the diagonal),
    /// so that faer's complex division, which forms |b|², cannot overflow or underflow.
    /// Otherwise the scalar loops with Smith's division run.
    fn blocked(&self, m: &[Complex64]) -> bool {
        let (lo, hi) = (2f64.powi(-300), 2f64.powi(300));
        let n = self.n;
        if self.nu < BLOCKED_MIN_INPUTS || n < BLOCKED_MIN_INPUTS {
            return false;
        }
        (0..n).all(|j| {
            (0..=j).all(|i| {
                let v = m[i * n + j].re.abs().max(m[i * n + j].im.abs());
                v <= hi && (v >= lo || (i != j && v == 0.0))
            })
        })
    }

    /// The back substitution `U X = X` and `G = C̃ X + D` by faer's triangular solve and
    /// two real products (C̃ is real, so `C̃ (X_re + j X_im)` needs no complex product).
    fn finish_blocked(&self, m: &[Complex64], x: &mut [Complex64], g: &mut Vec<Complex64>) {
        let (n, nu, ny) = (self.n, self.nu, self.ny);
        let u = MatRef::from_row_major_slice(m, n, n);
        let xm = faer::MatMut::from_column_major_slice_mut(x, n, nu);
        faer::linalg::triangular_solve::solve_upper_triangular_in_place(u, xm, faer::Par::Seq);
        let re = Mat::<f64>::from_fn(n, nu, |i, j| x[i + j * n].re);
        let im = Mat::<f64>::from_fn(n, nu, |i, j| x[i + j * n].im);
        let g_re = &self.c * &re + &self.d;
        let g_im = &self.c * &im;
        g.clear();
        for j in 0..nu {
            for i in 0..ny {
                g.push(Complex64::new(g_re[(i, j)], g_im[(i, j)]));
            }
        }
    }

    /// The eigenvalues of A from H by the Francis iteration of `crate::schur` (no second
    /// Hessenberg reduction), for orders up to `crate::hinf`'s small-matrix limit and
    /// entries in [2⁻⁵⁰⁰, 2⁵⁰⁰] (the range in which that iteration needs no rescaling);
    /// `None` outside them, when it does not converge, or when an eigenvalue is not
    /// finite.
    pub(crate) fn eigenvalues(&self) -> Option<Vec<Complex64>> {
        let n = self.n;
        let big = self.h.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        let safe =
            big == 0.0 || (crate::hinf::EIG_SAFE_MIN..=crate::hinf::EIG_SAFE_MAX).contains(&big);
        if n > crate::hinf::SMALL_EIG_MAX || !safe || !big.is_finite() {
            return None;
        }
        // Column-major, as the iteration wants it.
        let mut h = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                h[i + j * n] = self.h[i * n + j];
            }
        }
        let ev = crate::schur::francis(&mut h, n, crate::schur::Want::Eigenvalues).ok()?;
        ev.iter()
            .all(|l| l.re.is_finite() && l.im.is_finite())
            .then_some(ev)
    }

    /// σ_max(G(z)); +∞ at an exact pole.
    pub(crate) fn sigma_max(&self, z: Complex64) -> Result<f64> {
        BUFFERS.with(|b| {
            let mut b = b.borrow_mut();
            if self.transfer_into(z, &mut b) {
                sigma_max_of(&b.g, self.ny, self.nu)
            } else {
                Ok(f64::INFINITY)
            }
        })
    }

    /// σ_max(D), the continuous-time value at ω = ∞.
    pub(crate) fn sigma_max_d(&self) -> Result<f64> {
        let g: Vec<Complex64> = (0..self.nu)
            .flat_map(|j| (0..self.ny).map(move |i| (i, j)))
            .map(|(i, j)| Complex64::new(self.d[(i, j)], 0.0))
            .collect();
        sigma_max_of(&g, self.ny, self.nu)
    }
}

/// The work arrays of one evaluation of G: M = zI − H, X and G.
#[derive(Debug, Default)]
struct Buffers {
    m: Vec<Complex64>,
    x: Vec<Complex64>,
    g: Vec<Complex64>,
    /// 1/pivot of each row of the eliminated factor, or NaN where the pivot is outside
    /// the range in which a reciprocal is safe ([`reciprocal`]).
    inv: Vec<Complex64>,
}

thread_local! {
    /// Each thread's [`Buffers`] for [`HessenbergRealisation::sigma_max`].
    static BUFFERS: std::cell::RefCell<Buffers> = std::cell::RefCell::new(Buffers::default());
}

/// `a / b` by Smith's algorithm. num-complex divides by `|b|²`, which overflows for
/// `|b| ≳ 1e154` and turns the quotient into 0 or NaN. `b` must be nonzero.
fn cdiv(a: Complex64, b: Complex64) -> Complex64 {
    if b.re.abs() >= b.im.abs() {
        let r = b.im / b.re;
        let den = b.re + b.im * r;
        Complex64::new((a.re + a.im * r) / den, (a.im - a.re * r) / den)
    } else {
        let r = b.re / b.im;
        let den = b.re * r + b.im;
        Complex64::new((a.re * r + a.im) / den, (a.im * r - a.re) / den)
    }
}

/// `1/b` (Smith's division) where `|re b| + |im b|` lies in [2⁻⁵⁰⁰, 2⁵⁰⁰], so that
/// `a·(1/b)` can neither overflow nor underflow where `a/b` would not; NaN outside it.
/// A small system's evaluation divides by each pivot once per input column: Smith's three
/// divisions each time were most of its cost.
fn reciprocal(b: Complex64) -> Complex64 {
    let size = b.re.abs() + b.im.abs();
    if (RECIPROCAL_MIN..=RECIPROCAL_MAX).contains(&size) {
        cdiv(Complex64::new(1.0, 0.0), b)
    } else {
        Complex64::new(f64::NAN, f64::NAN)
    }
}

/// `a / b` as `a·inv` with `inv` = [`reciprocal`]`(b)` (a few ulps from the quotient),
/// or by [`cdiv`] where that is NaN.
fn quotient(a: Complex64, b: Complex64, inv: Complex64) -> Complex64 {
    if inv.re.is_nan() {
        cdiv(a, b)
    } else {
        a * inv
    }
}

/// The range of [`reciprocal`].
const RECIPROCAL_MIN: f64 = 3.054936363499605e-151; // 2^-500
const RECIPROCAL_MAX: f64 = 3.273390607896142e150; // 2^500

/// Largest singular value of a column-major `ny × nu` complex matrix. An infinite entry
/// (overflow, or the limit at a pole) gives +∞; a NaN entry is an error, never dropped.
pub(crate) fn sigma_max_of(g: &[Complex64], ny: usize, nu: usize) -> Result<f64> {
    if ny == 0 || nu == 0 {
        return Ok(0.0);
    }
    if g.iter().any(|x| x.re.is_nan() || x.im.is_nan()) {
        return Err(VerifyError::Numerical {
            operation: "frequency response G",
            reason: "an entry of G is NaN (overflow in the evaluation)".into(),
        });
    }
    if ny == 1 || nu == 1 {
        // For a vector σ_max is its 2-norm; scaled to avoid overflow.
        let scale = g
            .iter()
            .map(|x| x.re.abs().max(x.im.abs()))
            .fold(0.0, f64::max);
        if scale == 0.0 || !scale.is_finite() {
            return Ok(scale);
        }
        let s: f64 = g.iter().map(|x| (x / scale).norm_sqr()).sum();
        return Ok(scale * s.sqrt());
    }
    if g.iter().any(|x| !x.re.is_finite() || !x.im.is_finite()) {
        return Ok(f64::INFINITY);
    }
    // σ_max² = λ_max of the smaller Gram matrix (GᴴG or GGᴴ), after scaling by the largest
    // entry. λ_max of a Hermitian matrix is computed with an error of ε·‖G‖², so σ_max keeps
    // full relative accuracy (only the small singular values, not needed here, would not).
    // max(|re|, |im|) is within √2 of |x| and needs no hypot: any scale near the
    // largest entry keeps the Gram matrix from overflowing.
    let scale = g
        .iter()
        .map(|x| x.re.abs().max(x.im.abs()))
        .fold(0.0, f64::max);
    if scale == 0.0 {
        return Ok(0.0);
    }
    let m = ny.min(nu);
    // Entry (p, q) of the Gram matrix of G / 2^e with 2^e ≤ scale < 2^(e+1): a power of two,
    // so the scaling is exact and a multiplication (a division by `scale` in the inner
    // products was a sixth of a norm with five inputs and seven outputs). A scale near the
    // ends of the exponent range, whose power of two might not be representable, divides.
    // e from the exponent bits (log2 and two exp2 were a tenth of a small norm's
    // evaluations); a subnormal scale (biased exponent 0) takes the dividing path.
    let biased = ((scale.to_bits() >> 52) & 0x7ff) as i32;
    let e = biased - 1023;
    let (inv, scale) = if biased > 0 && (-1000..=1000).contains(&e) {
        let pow2 = crate::square_reduced::pow2;
        (pow2(-e), pow2(e))
    } else {
        (0.0, scale)
    };
    let at = |i: usize, j: usize| {
        if inv > 0.0 {
            g[i + j * ny] * inv
        } else {
            g[i + j * ny] / scale
        }
    };
    let gram = |p: usize, q: usize| -> Complex64 {
        if nu <= ny {
            (0..ny).map(|k| at(k, p).conj() * at(k, q)).sum()
        } else {
            (0..nu).map(|k| at(p, k) * at(q, k).conj()).sum()
        }
    };
    let lambda = if m == 2 {
        // Closed form for a 2×2 Hermitian matrix [[a, b], [b̄, d]]: no cancellation. The
        // scaled Gram entries are at most 8 max(ny, nu) in modulus and a + d ≥ 1 (the
        // largest entry of the scaled G has modulus ≥ 1), so the squares neither overflow
        // nor matter where they underflow, and no hypot is needed (it was 5 % of a norm
        // with nw = nz = 2).
        let (a, d, b) = (gram(0, 0).re, gram(1, 1).re, gram(0, 1));
        let h = 0.5 * (a - d);
        0.5 * (a + d) + (h * h + b.norm_sqr()).sqrt()
    } else if m <= SMALL_GRAM_MAX {
        // A small Gram matrix on the stack: no allocation (faer's Hermitian eigensolver
        // and its allocations were half the time of a norm with three to five outputs
        // and inputs).
        let mut k = [Complex64::new(0.0, 0.0); SMALL_GRAM_MAX * SMALL_GRAM_MAX];
        for q in 0..m {
            for p in 0..=q {
                let v = gram(p, q);
                k[p + q * m] = v;
                k[q + p * m] = v.conj();
            }
        }
        hermitian_lambda_max(&mut k[..m * m], m)
    } else {
        // The Gram matrix by one (blocked) product of the scaled G.
        let gs = Mat::<faer::c64>::from_fn(ny, nu, at);
        let k = if nu <= ny {
            gs.adjoint() * &gs
        } else {
            &gs * gs.adjoint()
        };
        let eig =
            k.self_adjoint_eigenvalues(faer::Side::Lower)
                .map_err(|e| VerifyError::Numerical {
                    operation: "largest eigenvalue of the Gram matrix of G",
                    reason: format!("{e:?}"),
                })?;
        eig.last().copied().unwrap_or(0.0)
    };
    if lambda.is_nan() {
        return Err(VerifyError::Numerical {
            operation: "largest eigenvalue of the Gram matrix of G",
            reason: "the eigenvalue is NaN".into(),
        });
    }
    Ok(scale * lambda.max(0.0).sqrt())
}

/// Whether `crate::hinf` re-evaluates its reported peak by [`refined_sigma_max`]: always
/// up to 8 states (a fraction of a microsecond), and up to 32 while the solves and
/// products, about n²(3 nu) + n nu ny operations, stay below n³ (a few per cent of the
/// Hamiltonian eigenvalue problem, about 80 n³). Larger systems keep the Hessenberg value.
pub(crate) fn refine_pays(n: usize, nu: usize, ny: usize) -> bool {
    n <= 8 || (n <= 32 && nu * (3 * n + ny) <= n * n)
}

/// σ_max(G(z)) from a dense LU solve of `(zI − A) X = B` with partial pivoting (by
/// |re| + |im|, quotients by [`quotient`] as in the Hessenberg path) on the matrices
/// as given, and one step of iterative refinement with the residual in f64
/// (Skeel 1980), for the single frequency a norm reports. The Hessenberg path's error
/// grows with ‖A‖ ‖(zI − A)⁻¹‖ through the orthogonal reduction; on a graded A (the HF2D14
/// loop: entries of 1e7, eigenvalues −2 to −29) it is 2e-9 relative, this 2e-10.
/// `None` when the LU has a zero or non-finite pivot, or G is not finite.
pub(crate) fn refined_sigma_max(sys: &StateSpace, z: Complex64) -> Result<Option<f64>> {
    let (a, b, c, d) = (sys.a(), sys.b(), sys.c(), sys.d());
    let (n, nu, ny) = (a.nrows(), b.ncols(), c.nrows());
    let zero = Complex64::new(0.0, 0.0);
    let cabs1 = |v: Complex64| v.re.abs() + v.im.abs();
    // M = zI − A (row-major, kept for the residual) and its factors P M = L U (unit L below
    // the diagonal), in one buffer with the solve's scratch.
    let mut buf = vec![zero; 2 * n * n + 3 * n];
    let (m, rest) = buf.split_at_mut(n * n);
    let (lu, rest) = rest.split_at_mut(n * n);
    let (x, rest) = rest.split_at_mut(n);
    let (r, y) = rest.split_at_mut(n);
    for i in 0..n {
        for j in 0..n {
            m[i * n + j] = Complex64::new(-a[(i, j)], 0.0);
        }
        m[i * n + i] += z;
    }
    lu.copy_from_slice(m);
    let mut perm: Vec<usize> = (0..n).collect();
    let mut inv = vec![zero; n];
    for k in 0..n {
        let p = (k..n)
            .max_by(|&i, &j| cabs1(lu[i * n + k]).total_cmp(&cabs1(lu[j * n + k])))
            .unwrap_or(k);
        if !(cabs1(lu[p * n + k]) > 0.0 && cabs1(lu[p * n + k]).is_finite()) {
            return Ok(None);
        }
        if p != k {
            for j in 0..n {
                lu.swap(k * n + j, p * n + j);
            }
            perm.swap(k, p);
        }
        let pivot = lu[k * n + k];
        inv[k] = reciprocal(pivot);
        let (top, bottom) = lu.split_at_mut((k + 1) * n);
        let row_k = &top[k * n..];
        for row in bottom.chunks_exact_mut(n) {
            let l = quotient(row[k], pivot, inv[k]);
            row[k] = l;
            for (x, u) in row[k + 1..].iter_mut().zip(&row_k[k + 1..]) {
                *x -= l * u;
            }
        }
    }
    let lu = &*lu;
    // Solves M v = v in place, with `y` as scratch.
    let solve = |v: &mut [Complex64], y: &mut [Complex64]| {
        for (yi, &p) in y.iter_mut().zip(&perm) {
            *yi = v[p];
        }
        for i in 0..n {
            let s: Complex64 = (0..i).map(|k| lu[i * n + k] * y[k]).sum();
            y[i] -= s;
        }
        for i in (0..n).rev() {
            let s: Complex64 = (i + 1..n).map(|k| lu[i * n + k] * y[k]).sum();
            y[i] = quotient(y[i] - s, lu[i * n + i], inv[i]);
        }
        v.copy_from_slice(y);
    };
    let mut g = Vec::with_capacity(ny * nu);
    for j in 0..nu {
        for (i, xi) in x.iter_mut().enumerate() {
            *xi = Complex64::new(b[(i, j)], 0.0);
        }
        solve(x, y);
        // One refinement step: r = b − M x with the matrices as given.
        for (i, ri) in r.iter_mut().enumerate() {
            let mx: Complex64 = m[i * n..(i + 1) * n]
                .iter()
                .zip(&*x)
                .map(|(e, xk)| e * xk)
                .sum();
            *ri = Complex64::new(b[(i, j)], 0.0) - mx;
        }
        solve(r, y);
        for (xi, ri) in x.iter_mut().zip(&*r) {
            *xi += ri;
        }
        for i in 0..ny {
            let cx: Complex64 = x.iter().enumerate().map(|(k, xk)| xk * c[(i, k)]).sum();
            let gi = Complex64::new(d[(i, j)], 0.0) + cx;
            if !(gi.re.is_finite() && gi.im.is_finite()) {
                return Ok(None);
            }
            g.push(gi);
        }
    }
    sigma_max_of(&g, ny, nu).map(Some)
}

/// Up to this order the largest eigenvalue of the Gram matrix of [`sigma_max_of`] is found
/// on the stack by [`hermitian_lambda_max`].
const SMALL_GRAM_MAX: usize = 8;

/// The largest eigenvalue of the Hermitian `m × m` column-major matrix `a` (overwritten;
/// m ≤ [`SMALL_GRAM_MAX`]): Householder reduction to a Hermitian tridiagonal matrix
/// (Golub & Van Loan, *Matrix Computations*, 4th ed., §8.3.1, with complex reflectors),
/// which is unitarily similar to the real symmetric tridiagonal T with diagonal d and
/// off-diagonal |β_k|, split where an |β_k| is below 4ε(|d_k| + |d_{k+1}|) (an exactly
/// multiple eigenvalue shows as such a β); then on each block Newton's method on
/// det(T − λI), by its three-term recurrence, from the block's Gershgorin bound above its
/// λ_max. For a polynomial with real roots, Newton's method started right of the largest
/// root decreases monotonically to it (quadratically at a simple root, linearly with
/// ratio (r − 1)/r at a cluster of r); it stops when a step no longer decreases λ (rounding)
/// or is below 2ε|λ|. `a` is the Gram matrix of G scaled by its largest entry
/// ([`sigma_max_of`]), so its entries are of order one and ‖A‖_F ≥ 1; a column whose part
/// below the sub-diagonal is below ε‖A‖_F is taken as reduced, so no reflector is built
/// from subnormal numbers. The reflectors are unitary and the dropped parts are below
/// ε‖A‖, so λ_max keeps an absolute error of a few ε‖A‖, as the cyclic Jacobi method it
/// replaces did, at about a fifth of the work on the bundled loops. NaN in (or made
/// inside), NaN out.
fn hermitian_lambda_max(a: &mut [Complex64], m: usize) -> f64 {
    let zero = Complex64::new(0.0, 0.0);
    if a.iter().any(|x| x.re.is_nan() || x.im.is_nan()) {
        return f64::NAN;
    }
    if m == 0 {
        return 0.0;
    }
    let floor = f64::EPSILON * f64::EPSILON * a.iter().map(|x| x.norm_sqr()).sum::<f64>();
    let idx = |i: usize, j: usize| i + j * m;
    // e2[k] = |β_k|², the squared sub-diagonal entry (k + 1, k).
    let mut e2 = [0.0_f64; SMALL_GRAM_MAX];
    let (mut v, mut w) = ([zero; SMALL_GRAM_MAX], [zero; SMALL_GRAM_MAX]);
    for k in 0..m.saturating_sub(2) {
        let x0 = a[idx(k + 1, k)];
        let tail: f64 = (k + 2..m).map(|i| a[idx(i, k)].norm_sqr()).sum();
        let xn2 = x0.norm_sqr() + tail;
        if tail <= floor {
            e2[k] = xn2;
            continue;
        }
        let xn = xn2.sqrt();
        // α = −e^{i arg x0}‖x‖: v = x − α e₁ has no cancellation in its first entry.
        let r0 = x0.norm();
        let phase = if r0 > 0.0 {
            x0 / r0
        } else {
            Complex64::new(1.0, 0.0)
        };
        for i in k + 1..m {
            v[i] = a[idx(i, k)];
        }
        v[k + 1] += phase * xn;
        let vn2: f64 = (k + 1..m).map(|i| v[i].norm_sqr()).sum();
        let beta = 2.0 / vn2;
        // p = β A₂₂ v, K = (β/2) vᴴp (real: vᴴA₂₂v is), w = p − K v.
        for i in k + 1..m {
            w[i] = (k + 1..m).map(|j| a[idx(i, j)] * v[j]).sum::<Complex64>() * beta;
        }
        let kk = 0.5 * beta * (k + 1..m).map(|i| v[i].conj() * w[i]).sum::<Complex64>().re;
        for i in k + 1..m {
            w[i] -= v[i] * kk;
        }
        // A₂₂ ← A₂₂ − v wᴴ − w vᴴ.
        for j in k + 1..m {
            for i in k + 1..m {
                a[idx(i, j)] -= v[i] * w[j].conj() + w[i] * v[j].conj();
            }
        }
        e2[k] = xn2;
    }
    if m >= 2 {
        e2[m - 2] = a[idx(m - 1, m - 2)].norm_sqr();
    }
    let mut diag = [0.0_f64; SMALL_GRAM_MAX];
    for (i, x) in diag.iter_mut().enumerate().take(m) {
        *x = a[idx(i, i)].re;
    }
    let d = &diag[..m];
    if d.iter().any(|x| !x.is_finite()) || e2[..m - 1].iter().any(|x| !x.is_finite()) {
        return f64::NAN;
    }
    let mut best = f64::NEG_INFINITY;
    let mut start = 0;
    for end in 1..=m {
        // A block ends at m or before a negligible β.
        if end < m {
            let tol = 4.0 * f64::EPSILON * (d[end - 1].abs() + d[end].abs());
            if e2[end - 1] > tol * tol {
                continue;
            }
        }
        best = best.max(tridiagonal_lambda_max(start, end, d, &e2));
        start = end;
    }
    best
}

/// λ_max of the unreduced block `start..end` of the symmetric tridiagonal matrix with
/// diagonal `d` and squared off-diagonal `e2` ([`hermitian_lambda_max`]), by Newton's
/// method from the Gershgorin bound.
fn tridiagonal_lambda_max(start: usize, end: usize, d: &[f64], e2: &[f64]) -> f64 {
    let mut lambda = (start..end)
        .map(|i| {
            let lo = if i > start { e2[i - 1].sqrt() } else { 0.0 };
            let hi = if i + 1 < end { e2[i].sqrt() } else { 0.0 };
            d[i] + lo + hi
        })
        .fold(f64::NEG_INFINITY, f64::max);
    for _ in 0..200 {
        // det(T − λI) and its derivative by the three-term recurrence.
        let (mut p0, mut p1) = (1.0, d[start] - lambda);
        let (mut q0, mut q1) = (0.0, -1.0);
        for k in start + 1..end {
            let t = d[k] - lambda;
            let p2 = t * p1 - e2[k - 1] * p0;
            let q2 = t * q1 - p1 - e2[k - 1] * q0;
            (p0, p1, q0, q1) = (p1, p2, q1, q2);
        }
        let next = lambda - p1 / q1;
        // Right of the largest root the step is to the left; a step that is not (or not
        // finite: a zero derivative) is rounding at the root.
        if !next.is_finite() || next >= lambda {
            break;
        }
        let done = lambda - next <= 2.0 * f64::EPSILON * next.abs();
        lambda = next;
        if done {
            break;
        }
    }
    lambda
}

/// Below this many inputs (or states), [`HessenbergRealisation::transfer`] stays with its
/// scalar loops, whose fixed costs are lower.
const BLOCKED_MIN_INPUTS: usize = 8;

/// The point of the complex plane at which a frequency ω (rad/s) is evaluated:
/// `jω` in continuous time, `e^{jωT}` in discrete time. `None` for ω = ±∞ in continuous
/// time (G(j∞) = D).
fn point(time: TimeDomain, omega: f64) -> Option<Complex64> {
    match time {
        TimeDomain::Continuous => omega.is_finite().then(|| Complex64::new(0.0, omega)),
        TimeDomain::Discrete { ts } => {
            let theta = omega * ts;
            Some(Complex64::new(theta.cos(), theta.sin()))
        }
    }
}

fn check_frequency(time: TimeDomain, index: usize, omega: f64) -> Result<()> {
    if omega.is_nan() {
        return Err(VerifyError::InvalidFrequency {
            index,
            value: omega,
            reason: "NaN is not a frequency",
        });
    }
    if !omega.is_finite() && !time.is_continuous() {
        return Err(VerifyError::InvalidFrequency {
            index,
            value: omega,
            reason: "a discrete-time frequency must be finite (e^{jωT} is undefined at ∞)",
        });
    }
    Ok(())
}

/// σ_max of the transfer matrix at each frequency of `frequencies` (rad/s): `G(jω)` in
/// continuous time (ω = ±∞ gives σ_max(D)), `G(e^{jωT})` in discrete time.
///
/// A model without inputs or outputs gives zeros; a frequency at an exact pole gives +∞.
/// A NaN frequency, or an infinite one in discrete time, is an
/// [`VerifyError::InvalidFrequency`] error naming its position; a NaN in the evaluated
/// G (an overflow that no scaling avoids) is a [`VerifyError::Numerical`] error.
///
/// ```
/// use faer::mat;
/// use s2c_lti::{StateSpace, TimeDomain};
/// // 1/(s + 2): |G(j2)| = 1/√8.
/// let sys = StateSpace::new(mat![[-2.0]], mat![[1.0]], mat![[1.0]], mat![[0.0]],
///                           TimeDomain::Continuous).unwrap();
/// let s = s2c_verify::sigma_max_response(&sys, &[0.0, 2.0, f64::INFINITY]).unwrap();
/// assert!((s[0] - 0.5).abs() < 1e-15);
/// assert!((s[1] - 1.0 / 8f64.sqrt()).abs() < 1e-15);
/// assert_eq!(s[2], 0.0);
/// assert!(s2c_verify::sigma_max_response(&sys, &[f64::NAN]).is_err());
/// ```
pub fn sigma_max_response(sys: &StateSpace, frequencies: &[f64]) -> Result<Vec<f64>> {
    for (index, &omega) in frequencies.iter().enumerate() {
        check_frequency(sys.time(), index, omega)?;
    }
    if sys.nu() == 0 || sys.ny() == 0 {
        return Ok(vec![0.0; frequencies.len()]);
    }
    let real = HessenbergRealisation::new(sys.a(), sys.b(), sys.c(), sys.d());
    frequencies
        .iter()
        .map(|&omega| match point(sys.time(), omega) {
            Some(z) => real.sigma_max(z),
            None => real.sigma_max_d(),
        })
        .collect()
}

/// σ_max of the transfer matrix at one frequency ω (rad/s); see [`sigma_max_response`].
pub fn sigma_max_at(sys: &StateSpace, omega: f64) -> Result<f64> {
    Ok(sigma_max_response(sys, &[omega])?[0])
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use faer::mat;

    /// Direct evaluation by a dense complex LU (faer), independent of the Hessenberg path.
    fn direct(sys: &StateSpace, z: Complex64) -> Mat<faer::c64> {
        use faer::prelude::Solve;
        let n = sys.nx();
        let m = Mat::<faer::c64>::from_fn(n, n, |i, j| {
            let diag = if i == j { z } else { Complex64::new(0.0, 0.0) };
            diag - Complex64::new(sys.a()[(i, j)], 0.0)
        });
        let b = Mat::<faer::c64>::from_fn(n, sys.nu(), |i, j| Complex64::new(sys.b()[(i, j)], 0.0));
        let x = m.partial_piv_lu().solve(&b);
        let c = Mat::<faer::c64>::from_fn(sys.ny(), n, |i, j| Complex64::new(sys.c()[(i, j)], 0.0));
        let d = Mat::<faer::c64>::from_fn(sys.ny(), sys.nu(), |i, j| {
            Complex64::new(sys.d()[(i, j)], 0.0)
        });
        &c * &x + &d
    }

    /// σ_max by the small-Gram path (order 3 … 8: tridiagonal reduction and Newton) against
    /// faer's SVD of the same complex matrix, on seeded random shapes, some with a dominant
    /// entry, some nearly rank one, some with all singular values equal and some with all
    /// but the smallest equal (a second algorithm; relative tolerance 1e-13).
    #[test]
    fn small_gram_sigma_max_matches_faer_svd() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(17);
        let shapes = [
            (3, 3),
            (3, 5),
            (5, 3),
            (4, 7),
            (5, 9),
            (6, 6),
            (7, 7),
            (8, 8),
            (8, 12),
            (11, 8),
        ];
        for (trial, &(ny, nu)) in shapes.iter().cycle().take(100).enumerate() {
            let mut g: Vec<Complex64> = (0..ny * nu)
                .map(|_| Complex64::new(rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0)))
                .collect();
            match trial % 5 {
                1 => g[0] *= 1e6,
                4 => {
                    // U diag(1, …, 1, 0.1) Vᴴ with U, V unitary (faer QR of random
                    // matrices): all singular values but the last equal, the Gershgorin start
                    // well above them (Newton's slow case).
                    let mut unitary = |k: usize| {
                        Mat::<faer::c64>::from_fn(k, k, |_, _| {
                            Complex64::new(rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0))
                        })
                        .qr()
                        .compute_Q()
                    };
                    let (u, v) = (unitary(ny), unitary(nu));
                    let r = ny.min(nu);
                    for j in 0..nu {
                        for i in 0..ny {
                            g[i + j * ny] = (0..r)
                                .map(|l| {
                                    let s = if l + 1 == r { 0.1 } else { 1.0 };
                                    u[(i, l)] * v[(j, l)].conj() * s
                                })
                                .sum();
                        }
                    }
                }
                3 => {
                    // Unit phases on the diagonal: every singular value 1 (a root of
                    // multiplicity min(ny, nu), where Newton converges only linearly).
                    for j in 0..nu {
                        for i in 0..ny {
                            let z = g[i + j * ny];
                            g[i + j * ny] = if i == j { z / z.norm() } else { z * 1e-12 };
                        }
                    }
                }
                2 => {
                    // u vᴴ plus a 1e-9 perturbation: nearly rank one.
                    let u: Vec<Complex64> = (0..ny).map(|i| g[i]).collect();
                    let v: Vec<Complex64> = (0..nu).map(|j| g[j * ny]).collect();
                    for j in 0..nu {
                        for i in 0..ny {
                            g[i + j * ny] = u[i] * v[j].conj() + g[i + j * ny] * 1e-9;
                        }
                    }
                }
                _ => {}
            }
            let ours = sigma_max_of(&g, ny, nu).unwrap();
            let m = Mat::<faer::c64>::from_fn(ny, nu, |i, j| g[i + j * ny]);
            let svd = m.singular_values().unwrap();
            let reference = svd.iter().copied().fold(0.0, f64::max);
            assert_relative_eq!(ours, reference, max_relative = 1e-13);
        }
    }

    /// A G with one column near underflow (1e-155 against order one): its Gram matrix has a
    /// sub-column of about 1e-310, which a reflector built from it would turn into NaN; the
    /// column is taken as reduced, and σ_max matches faer's SVD (the review's case).
    #[test]
    fn a_gram_column_near_underflow() {
        for (ny, nu) in [(5, 4), (4, 5), (7, 3)] {
            let mut g: Vec<Complex64> = (0..ny * nu)
                .map(|k| Complex64::new(((k * 7 % 11) as f64) - 5.0, ((k * 3 % 5) as f64) - 2.0))
                .collect();
            for i in 0..ny {
                g[i + (nu - 1) * ny] *= 1e-155;
            }
            let ours = sigma_max_of(&g, ny, nu).unwrap();
            let m = Mat::<faer::c64>::from_fn(ny, nu, |i, j| g[i + j * ny]);
            let reference = m.singular_values().unwrap()[0];
            assert_relative_eq!(ours, reference, max_relative = 1e-13);
        }
    }

    /// A G whose largest entry is subnormal (its inverse overflows): σ_max is that of the
    /// unscaled matrix times the factor, to the precision subnormals keep, never 0 or NaN;
    /// a NaN entry is an error.
    #[test]
    fn sigma_max_of_a_subnormal_matrix() {
        let base: Vec<Complex64> = (0..9)
            .map(|k| Complex64::new(1.0 + k as f64, (k % 3) as f64 - 1.0))
            .collect();
        let reference = sigma_max_of(&base, 3, 3).unwrap();
        let tiny: Vec<Complex64> = base.iter().map(|x| x * 1e-310).collect();
        let ours = sigma_max_of(&tiny, 3, 3).unwrap();
        assert_relative_eq!(ours / 1e-310, reference, max_relative = 1e-3);
        let mut bad = base.clone();
        bad[4] = Complex64::new(f64::NAN, 0.0);
        assert!(sigma_max_of(&bad, 3, 3).is_err());
    }

    /// The blocked path (nu ≥ 8: faer's triangular solve and the real products with C̃)
    /// and the scalar one against a dense LU solve of (zI − A) X = B, on a random stable
    /// system with 20 states, 9 inputs and 11 outputs, and σ_max against faer's SVD.
    #[test]
    fn blocked_evaluation_matches_dense_lu() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let (n, nu, ny) = (20, 9, 11);
        let mut r = |rows: usize, cols: usize| {
            Mat::<f64>::from_fn(rows, cols, |_, _| rng.gen_range(-1.0..1.0))
        };
        let mut a = r(n, n);
        for i in 0..n {
            a[(i, i)] -= 4.0;
        }
        let sys =
            StateSpace::new(a, r(n, nu), r(ny, n), r(ny, nu), TimeDomain::Continuous).unwrap();
        let real = HessenbergRealisation::new(sys.a(), sys.b(), sys.c(), sys.d());
        for &w in &[0.0, 0.7, 3.0, 40.0] {
            let z = Complex64::new(0.0, w);
            let mut buffers = Buffers::default();
            assert!(real.transfer_into(z, &mut buffers));
            assert!(
                real.blocked(&buffers.m),
                "the blocked path is the one tested"
            );
            let m = &buffers.g;
            let e = direct(&sys, z);
            let scale = e.norm_max();
            for j in 0..nu {
                for i in 0..ny {
                    assert!((m[i + j * ny] - e[(i, j)]).norm() <= 1e-12 * scale, "ω {w}");
                }
            }
            let s = e.singular_values().unwrap()[0];
            assert_relative_eq!(real.sigma_max(z).unwrap(), s, max_relative = 1e-12);
        }
    }

    #[test]
    fn hessenberg_matches_dense_lu() {
        let sys = StateSpace::new(
            mat![
                [-1.0, 2.0, 0.5, 0.3],
                [0.1, -3.0, 1.0, -0.7],
                [0.4, 0.2, -0.5, 1.5],
                [-0.9, 0.6, 0.8, -2.0]
            ],
            mat![[1.0, 0.0], [0.5, 1.0], [0.0, -1.0], [2.0, 0.3]],
            mat![
                [1.0, 0.0, 2.0, 0.1],
                [0.0, 1.0, -1.0, 0.4],
                [0.3, 0.3, 0.3, 0.3]
            ],
            mat![[0.0, 0.1], [0.2, 0.0], [0.0, 0.0]],
            TimeDomain::Continuous,
        )
        .unwrap();
        let real = HessenbergRealisation::new(sys.a(), sys.b(), sys.c(), sys.d());
        for &w in &[0.0, 0.3, 1.0, 7.5, 100.0] {
            let z = Complex64::new(0.0, w);
            let g = real.transfer(z).unwrap();
            let e = direct(&sys, z);
            for j in 0..2 {
                for i in 0..3 {
                    // Both are backward-stable solves; A is nearly singular (|G(0)| ≈ 700),
                    // so agreement is to cond·ε relative to the largest entry.
                    let scale = e.norm_max();
                    assert!((g[i + j * 3] - e[(i, j)]).norm() <= 1e-12 * scale);
                }
            }
            let s = e.singular_values().unwrap()[0];
            assert_relative_eq!(real.sigma_max(z).unwrap(), s, max_relative = 1e-12);
        }
    }

    /// Both reductions to Hessenberg form, the column-scaled loop (n < 96) and faer's
    /// (n ≥ 96, `schur::FAER_HESSENBERG_MIN`), give G(jω) of a random stable system to
    /// 1e-11 of its largest entry against the dense LU solve, and the same poles.
    #[test]
    fn both_hessenberg_reductions_match_dense_lu() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        for n in [40, 95, 96, 130] {
            let mut a =
                Mat::<f64>::from_fn(n, n, |_, _| rng.gen_range(-1.0..1.0) / (n as f64).sqrt());
            for i in 0..n {
                a[(i, i)] -= 2.0;
            }
            let b = Mat::<f64>::from_fn(n, 3, |_, _| rng.gen_range(-1.0..1.0));
            let c = Mat::<f64>::from_fn(2, n, |_, _| rng.gen_range(-1.0..1.0));
            let d = Mat::<f64>::from_fn(2, 3, |_, _| rng.gen_range(-1.0..1.0));
            let sys = StateSpace::new(a, b, c, d, TimeDomain::Continuous).unwrap();
            let real = HessenbergRealisation::new(sys.a(), sys.b(), sys.c(), sys.d());
            for &w in &[0.0, 0.5, 2.0, 30.0] {
                let z = Complex64::new(0.0, w);
                let g = real.transfer(z).unwrap();
                let e = direct(&sys, z);
                let scale = e.norm_max();
                for j in 0..3 {
                    for i in 0..2 {
                        assert!(
                            (g[i + j * 2] - e[(i, j)]).norm() <= 1e-11 * scale,
                            "n = {n}, ω = {w}"
                        );
                    }
                }
            }
            // The poles from H against faer's eigenvalues of A, matched one to one.
            let ours = real.eigenvalues().unwrap();
            let mut theirs: Vec<Complex64> = sys
                .a()
                .eigenvalues()
                .unwrap()
                .iter()
                .map(|z| Complex64::new(z.re, z.im))
                .collect();
            assert_eq!(ours.len(), n);
            for x in &ours {
                let (k, dist) = theirs
                    .iter()
                    .map(|y| (x - y).norm())
                    .enumerate()
                    .fold((0, f64::INFINITY), |b, t| if t.1 < b.1 { t } else { b });
                assert!(dist <= 1e-9, "n = {n}: pole {x} unmatched ({dist:e})");
                theirs.swap_remove(k);
            }
        }
    }

    #[test]
    fn sigma_max_matches_faer_svd() {
        // 2×2, 3×4 and 5×3 complex matrices: the Gram route against faer's SVD.
        for (ny, nu) in [(2, 2), (3, 4), (5, 3), (4, 4)] {
            let g: Vec<Complex64> = (0..ny * nu)
                .map(|k| Complex64::new(((k * 7) % 11) as f64 - 5.0, ((k * 3) % 5) as f64 * 0.3))
                .collect();
            let m = Mat::<faer::c64>::from_fn(ny, nu, |i, j| g[i + j * ny]);
            let s = m.singular_values().unwrap()[0];
            assert_relative_eq!(sigma_max_of(&g, ny, nu).unwrap(), s, max_relative = 1e-14);
        }
    }

    /// A NaN in G used to be dropped by the max-fold (SISO: σ_max = 0) or reported as +∞
    /// (MIMO); it is now an error. An infinite entry still gives +∞.
    #[test]
    fn nan_in_g_is_an_error() {
        let nan = Complex64::new(f64::NAN, 0.0);
        let one = Complex64::new(1.0, 0.0);
        for (g, ny, nu) in [
            (vec![nan, one], 2, 1),
            (vec![one, nan], 1, 2),
            (vec![one, one, nan, one], 2, 2),
        ] {
            assert!(matches!(
                sigma_max_of(&g, ny, nu),
                Err(VerifyError::Numerical { .. })
            ));
        }
        let inf = Complex64::new(f64::INFINITY, 0.0);
        assert!(sigma_max_of(&[inf, one], 2, 1).unwrap().is_infinite());
    }

    /// Smith's division against closed forms where num-complex's |b|² overflows (its
    /// quotient is 0 or NaN there) or underflows.
    #[test]
    fn complex_division_does_not_overflow() {
        // (1 + 0j)·1e200 / ((1 + 1j)·1e200) = (1 − j)/2.
        let q = cdiv(Complex64::new(1e200, 0.0), Complex64::new(1e200, 1e200));
        assert_relative_eq!(q.re, 0.5, max_relative = 1e-15);
        assert_relative_eq!(q.im, -0.5, max_relative = 1e-15);
        // 1e-200j / (1e-200 + 2e-200j) = j/(1 + 2j) = (2 + j)/5.
        let q = cdiv(Complex64::new(0.0, 1e-200), Complex64::new(1e-200, 2e-200));
        assert_relative_eq!(q.re, 0.4, max_relative = 1e-15);
        assert_relative_eq!(q.im, 0.2, max_relative = 1e-15);
    }

    #[test]
    fn exact_pole_gives_infinity() {
        let sys = StateSpace::new(
            mat![[0.0, 1.0], [-4.0, 0.0]],
            mat![[0.0], [1.0]],
            mat![[1.0, 0.0]],
            mat![[0.0]],
            TimeDomain::Continuous,
        )
        .unwrap();
        // Poles ±2j.
        let s = sigma_max_response(&sys, &[2.0, -2.0]).unwrap();
        assert!(s.iter().all(|x| x.is_infinite()));
    }

    #[test]
    fn discrete_infinite_frequency_is_an_error() {
        let sys = StateSpace::new(
            mat![[0.5]],
            mat![[1.0]],
            mat![[1.0]],
            mat![[0.0]],
            TimeDomain::discrete(0.1).unwrap(),
        )
        .unwrap();
        let err = sigma_max_response(&sys, &[0.0, f64::INFINITY]).unwrap_err();
        assert!(matches!(
            err,
            VerifyError::InvalidFrequency { index: 1, .. }
        ));
        // |1/(e^{j0} − 0.5)| = 2.
        assert_relative_eq!(sigma_max_at(&sys, 0.0).unwrap(), 2.0, max_relative = 1e-15);
    }
}
