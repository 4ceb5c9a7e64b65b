//! Shared test helpers: column-major arrays with padding, seeded random data, safe call wrappers
//! for the Fortran-ABI routines, and plain reference algorithms (triple loops, textbook
//! Cholesky, cyclic Jacobi) that share no code with faer.
//!
//! References: G. H. Golub, C. F. Van Loan, *Matrix Computations*, 4th ed., 2013 — Alg. 4.2.1
//! (Cholesky), §8.5 (cyclic Jacobi); N. J. Higham, *Accuracy and Stability of Numerical
//! Algorithms*, 2nd ed., 2002, §3.1 (dot-product error bound γₙ).
#![allow(dead_code)]

use core::ffi::c_char;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Unit roundoff-based machine epsilon.
pub const EPS: f64 = f64::EPSILON;

/// A recognisable NaN payload used to poison entries that must be neither read nor written.
pub const POISON_BITS: u64 = 0x7ff8_dead_beef_0001;

pub fn poison() -> f64 {
    f64::from_bits(POISON_BITS)
}

pub fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// Column-major `rows × cols` array with leading dimension `ld ≥ rows`; padding rows hold
/// [`poison`].
#[derive(Clone, Debug)]
pub struct ColMat {
    pub rows: usize,
    pub cols: usize,
    pub ld: usize,
    pub data: Vec<f64>,
}

impl ColMat {
    pub fn filled(rows: usize, cols: usize, ld: usize, v: f64) -> Self {
        assert!(ld >= rows.max(1));
        let mut data = vec![poison(); ld * cols.max(1)];
        for j in 0..cols {
            for i in 0..rows {
                data[i + j * ld] = v;
            }
        }
        Self {
            rows,
            cols,
            ld,
            data,
        }
    }

    pub fn random(rows: usize, cols: usize, ld: usize, r: &mut ChaCha8Rng) -> Self {
        let mut m = Self::filled(rows, cols, ld, 0.0);
        for j in 0..cols {
            for i in 0..rows {
                m.set(i, j, r.gen_range(-1.0..1.0));
            }
        }
        m
    }

    pub fn from_fn(rows: usize, cols: usize, ld: usize, f: impl Fn(usize, usize) -> f64) -> Self {
        let mut m = Self::filled(rows, cols, ld, 0.0);
        for j in 0..cols {
            for i in 0..rows {
                m.set(i, j, f(i, j));
            }
        }
        m
    }

    pub fn get(&self, i: usize, j: usize) -> f64 {
        assert!(i < self.rows && j < self.cols);
        self.data[i + j * self.ld]
    }

    pub fn set(&mut self, i: usize, j: usize, v: f64) {
        assert!(i < self.rows && j < self.cols);
        self.data[i + j * self.ld] = v;
    }

    /// Largest absolute entry (0 for an empty matrix).
    pub fn max_abs(&self) -> f64 {
        let mut m: f64 = 0.0;
        for j in 0..self.cols {
            for i in 0..self.rows {
                m = m.max(self.get(i, j).abs());
            }
        }
        m
    }

    /// True when every padding entry still holds the poison bit pattern.
    pub fn padding_intact(&self) -> bool {
        (0..self.cols.max(1)).all(|j| {
            (self.rows..self.ld).all(|i| self.data[i + j * self.ld].to_bits() == POISON_BITS)
        })
    }

    pub fn transpose(&self) -> ColMat {
        ColMat::from_fn(self.cols, self.rows, self.cols.max(1), |i, j| {
            self.get(j, i)
        })
    }
}

/// Naive triple-loop product.
pub fn matmul(a: &ColMat, b: &ColMat) -> ColMat {
    assert_eq!(a.cols, b.rows);
    ColMat::from_fn(a.rows, b.cols, a.rows.max(1), |i, j| {
        (0..a.cols).map(|l| a.get(i, l) * b.get(l, j)).sum()
    })
}

/// Max-abs norm of `a − b`.
pub fn max_diff(a: &ColMat, b: &ColMat) -> f64 {
    assert_eq!((a.rows, a.cols), (b.rows, b.cols));
    let mut m: f64 = 0.0;
    for j in 0..a.cols {
        for i in 0..a.rows {
            m = m.max((a.get(i, j) - b.get(i, j)).abs());
        }
    }
    m
}

/// Random symmetric positive definite matrix M·Mᵀ + n·I.
pub fn random_spd(n: usize, ld: usize, r: &mut ChaCha8Rng) -> ColMat {
    let m = ColMat::random(n, n, n.max(1), r);
    let mmt = matmul(&m, &m.transpose());
    ColMat::from_fn(n, n, ld, |i, j| {
        mmt.get(i, j) + if i == j { n as f64 } else { 0.0 }
    })
}

/// Random symmetric matrix with entries in (−1, 1).
pub fn random_sym(n: usize, ld: usize, r: &mut ChaCha8Rng) -> ColMat {
    let m = ColMat::random(n, n, n.max(1), r);
    ColMat::from_fn(n, n, ld, |i, j| 0.5 * (m.get(i, j) + m.get(j, i)))
}

/// Textbook Cholesky A = L·Lᵀ (Golub–Van Loan Alg. 4.2.1); `None` if not positive definite.
pub fn ref_cholesky(a: &ColMat) -> Option<ColMat> {
    let n = a.rows;
    let mut l = ColMat::filled(n, n, n.max(1), 0.0);
    for j in 0..n {
        let d = a.get(j, j) - (0..j).map(|p| l.get(j, p).powi(2)).sum::<f64>();
        if d.is_nan() || d <= 0.0 {
            return None;
        }
        let d = d.sqrt();
        l.set(j, j, d);
        for i in j + 1..n {
            let s = a.get(i, j) - (0..j).map(|p| l.get(i, p) * l.get(j, p)).sum::<f64>();
            l.set(i, j, s / d);
        }
    }
    Some(l)
}

/// Solves A·X = B by the reference Cholesky and forward/back substitution.
pub fn ref_spd_solve(a: &ColMat, b: &ColMat) -> ColMat {
    let n = a.rows;
    let l = ref_cholesky(a).expect("reference Cholesky needs an SPD matrix");
    let mut x = ColMat::from_fn(n, b.cols, n.max(1), |i, j| b.get(i, j));
    for c in 0..b.cols {
        for i in 0..n {
            let s = x.get(i, c) - (0..i).map(|p| l.get(i, p) * x.get(p, c)).sum::<f64>();
            x.set(i, c, s / l.get(i, i));
        }
        for i in (0..n).rev() {
            let s = x.get(i, c) - (i + 1..n).map(|p| l.get(p, i) * x.get(p, c)).sum::<f64>();
            x.set(i, c, s / l.get(i, i));
        }
    }
    x
}

/// Eigenvalues of a symmetric matrix by the cyclic Jacobi method (Golub–Van Loan §8.5.3),
/// ascending. Independent of faer and of LAPACK's tridiagonal algorithms.
// Index loops mirror the textbook rotation formulas.
#[allow(clippy::needless_range_loop)]
pub fn jacobi_eigenvalues(a: &ColMat) -> Vec<f64> {
    let n = a.rows;
    let mut m: Vec<Vec<f64>> = (0..n)
        .map(|i| (0..n).map(|j| a.get(i, j)).collect())
        .collect();
    let frob: f64 = m.iter().flatten().map(|x| x * x).sum::<f64>().sqrt();
    for _sweep in 0..100 {
        let off: f64 = (0..n)
            .flat_map(|i| (0..n).filter(move |&j| j != i).map(move |j| (i, j)))
            .map(|(i, j)| m[i][j] * m[i][j])
            .sum::<f64>()
            .sqrt();
        if off <= 1e-17 * frob.max(f64::MIN_POSITIVE) {
            break;
        }
        for p in 0..n {
            for q in p + 1..n {
                if m[p][q] == 0.0 {
                    continue;
                }
                // Symmetric Schur 2×2 rotation zeroing m[p][q].
                let tau = (m[q][q] - m[p][p]) / (2.0 * m[p][q]);
                // signum(+0) = 1, so tau = 0 gives the 45° rotation.
                let t = tau.signum() / (tau.abs() + (1.0 + tau * tau).sqrt());
                let c = 1.0 / (1.0 + t * t).sqrt();
                let s = t * c;
                for k in 0..n {
                    let (mkp, mkq) = (m[k][p], m[k][q]);
                    m[k][p] = c * mkp - s * mkq;
                    m[k][q] = s * mkp + c * mkq;
                }
                for k in 0..n {
                    let (mpk, mqk) = (m[p][k], m[q][k]);
                    m[p][k] = c * mpk - s * mqk;
                    m[q][k] = s * mpk + c * mqk;
                }
            }
        }
    }
    let mut e: Vec<f64> = (0..n).map(|i| m[i][i]).collect();
    e.sort_by(f64::total_cmp);
    e
}

// ---- safe wrappers around the extern "C" routines ----

fn ch(c: u8) -> c_char {
    c as c_char
}

#[allow(clippy::too_many_arguments)]
pub fn dgemm(
    ta: u8,
    tb: u8,
    m: i32,
    n: i32,
    k: i32,
    alpha: f64,
    a: &[f64],
    lda: i32,
    b: &[f64],
    ldb: i32,
    beta: f64,
    c: &mut [f64],
    ldc: i32,
) {
    // SAFETY: the tests size every array for its leading dimension and shape.
    unsafe {
        s2c_lapack_faer::dgemm_(
            &ch(ta),
            &ch(tb),
            &m,
            &n,
            &k,
            &alpha,
            a.as_ptr(),
            &lda,
            b.as_ptr(),
            &ldb,
            &beta,
            c.as_mut_ptr(),
            &ldc,
        )
    }
}

#[allow(clippy::too_many_arguments)]
pub fn dsyrk(
    uplo: u8,
    trans: u8,
    n: i32,
    k: i32,
    alpha: f64,
    a: &[f64],
    lda: i32,
    beta: f64,
    c: &mut [f64],
    ldc: i32,
) {
    // SAFETY: as for dgemm.
    unsafe {
        s2c_lapack_faer::dsyrk_(
            &ch(uplo),
            &ch(trans),
            &n,
            &k,
            &alpha,
            a.as_ptr(),
            &lda,
            &beta,
            c.as_mut_ptr(),
            &ldc,
        )
    }
}

#[allow(clippy::too_many_arguments)]
pub fn dsyr2k(
    uplo: u8,
    trans: u8,
    n: i32,
    k: i32,
    alpha: f64,
    a: &[f64],
    lda: i32,
    b: &[f64],
    ldb: i32,
    beta: f64,
    c: &mut [f64],
    ldc: i32,
) {
    // SAFETY: as for dgemm.
    unsafe {
        s2c_lapack_faer::dsyr2k_(
            &ch(uplo),
            &ch(trans),
            &n,
            &k,
            &alpha,
            a.as_ptr(),
            &lda,
            b.as_ptr(),
            &ldb,
            &beta,
            c.as_mut_ptr(),
            &ldc,
        )
    }
}

pub fn dpotrf(uplo: u8, n: i32, a: &mut [f64], lda: i32) -> i32 {
    let mut info = -12345;
    // SAFETY: as for dgemm.
    unsafe { s2c_lapack_faer::dpotrf_(&ch(uplo), &n, a.as_mut_ptr(), &lda, &mut info) };
    info
}

#[allow(clippy::too_many_arguments)]
pub fn dpotrs(uplo: u8, n: i32, nrhs: i32, a: &[f64], lda: i32, b: &mut [f64], ldb: i32) -> i32 {
    let mut info = -12345;
    // SAFETY: as for dgemm.
    unsafe {
        s2c_lapack_faer::dpotrs_(
            &ch(uplo),
            &n,
            &nrhs,
            a.as_ptr(),
            &lda,
            b.as_mut_ptr(),
            &ldb,
            &mut info,
        )
    };
    info
}

/// Output of [`dsyevr`].
pub struct Syevr {
    pub info: i32,
    pub m: i32,
}

/// Calls `dsyevr_` with explicit workspace slices (callers do the query themselves).
#[allow(clippy::too_many_arguments)]
pub fn dsyevr(
    jobz: u8,
    range: u8,
    uplo: u8,
    n: i32,
    a: &mut [f64],
    lda: i32,
    vl: f64,
    vu: f64,
    il: i32,
    iu: i32,
    w: &mut [f64],
    z: &mut [f64],
    ldz: i32,
    isuppz: &mut [i32],
    work: &mut [f64],
    lwork: i32,
    iwork: &mut [i32],
    liwork: i32,
) -> Syevr {
    let mut info = -12345;
    let mut m = -1;
    let abstol = -1.0;
    // SAFETY: as for dgemm.
    unsafe {
        s2c_lapack_faer::dsyevr_(
            &ch(jobz),
            &ch(range),
            &ch(uplo),
            &n,
            a.as_mut_ptr(),
            &lda,
            &vl,
            &vu,
            &il,
            &iu,
            &abstol,
            &mut m,
            w.as_mut_ptr(),
            z.as_mut_ptr(),
            &ldz,
            isuppz.as_mut_ptr(),
            work.as_mut_ptr(),
            &lwork,
            iwork.as_mut_ptr(),
            &liwork,
            &mut info,
        )
    };
    Syevr { info, m }
}

#[allow(clippy::too_many_arguments)]
pub fn dgesdd(
    jobz: u8,
    m: i32,
    n: i32,
    a: &mut [f64],
    lda: i32,
    s: &mut [f64],
    u: &mut [f64],
    ldu: i32,
    vt: &mut [f64],
    ldvt: i32,
    work: &mut [f64],
    lwork: i32,
    iwork: &mut [i32],
) -> i32 {
    let mut info = -12345;
    // SAFETY: as for dgemm.
    unsafe {
        s2c_lapack_faer::dgesdd_(
            &ch(jobz),
            &m,
            &n,
            a.as_mut_ptr(),
            &lda,
            s.as_mut_ptr(),
            u.as_mut_ptr(),
            &ldu,
            vt.as_mut_ptr(),
            &ldvt,
            work.as_mut_ptr(),
            &lwork,
            iwork.as_mut_ptr(),
            &mut info,
        )
    };
    info
}

#[allow(clippy::too_many_arguments)]
pub fn dgesvd(
    jobu: u8,
    jobvt: u8,
    m: i32,
    n: i32,
    a: &mut [f64],
    lda: i32,
    s: &mut [f64],
    u: &mut [f64],
    ldu: i32,
    vt: &mut [f64],
    ldvt: i32,
    work: &mut [f64],
    lwork: i32,
) -> i32 {
    let mut info = -12345;
    // SAFETY: as for dgemm.
    unsafe {
        s2c_lapack_faer::dgesvd_(
            &ch(jobu),
            &ch(jobvt),
            &m,
            &n,
            a.as_mut_ptr(),
            &lda,
            s.as_mut_ptr(),
            u.as_mut_ptr(),
            &ldu,
            vt.as_mut_ptr(),
            &ldvt,
            work.as_mut_ptr(),
            &lwork,
            &mut info,
        )
    };
    info
}
