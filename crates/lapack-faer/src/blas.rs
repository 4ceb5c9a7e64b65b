//! Level-3 BLAS: `dgemm_`, `dsyrk_`, `dsyr2k_`.
//!
//! * GEMM: C ← α·op(A)·op(B) + β·C, C is m×n, op(A) m×k, op(B) k×n, op(X) ∈ {X, Xᵀ}.
//! * SYRK: C ← α·A·Aᵀ + β·C (`trans` = N, A n×k) or C ← α·Aᵀ·A + β·C (`trans` = T, A k×n).
//! * SYR2K: C ← α·(A·Bᵀ + B·Aᵀ) + β·C (N) or C ← α·(Aᵀ·B + Bᵀ·A) + β·C (T).
//!
//! SYRK/SYR2K update only the triangle of the symmetric n×n matrix C named by `uplo`.
//! Following reference BLAS, C is not read when β = 0, A and B are not read when α = 0, and the
//! call returns at once when m, n = 0 or (α = 0 or k = 0) and β = 1. An illegal argument (where
//! reference BLAS calls XERBLA) makes the call return with C untouched.
//!
//! # References
//!
//! * J. J. Dongarra, J. Du Croz, S. Hammarling, I. S. Duff, "A set of level 3 basic linear
//!   algebra subprograms", *ACM TOMS* 16(1):1–17, 1990; reference BLAS DGEMM/DSYRK/DSYR2K.
//! * faer 0.24, `linalg::matmul::{matmul, triangular::matmul}`.

use core::ffi::c_char;

use faer::linalg::matmul::matmul;
use faer::linalg::matmul::triangular::{matmul as tri_matmul, BlockStructure};
use faer::prelude::ReborrowMut;
use faer::{Accum, MatMut, Par};

use crate::util::{
    dim, guard_blas, mat_mut, mat_ref, parse_trans, parse_uplo, read, read_char, usable,
};

/// β = 1 exactly, the reference-BLAS shortcut (an exact comparison by definition).
#[allow(clippy::float_cmp)]
fn is_one(x: f64) -> bool {
    x == 1.0
}

/// Which entries of C a routine updates.
#[derive(Clone, Copy)]
enum Part {
    Full,
    Upper,
    Lower,
}

/// C ← β·C on `part`; β = 0 writes zeros without reading C.
fn scale(mut c: MatMut<'_, f64>, beta: f64, part: Part) {
    if is_one(beta) {
        return;
    }
    let (m, n) = (c.nrows(), c.ncols());
    for j in 0..n {
        let rows = match part {
            Part::Full => 0..m,
            Part::Upper => 0..(j + 1).min(m),
            Part::Lower => j.min(m)..m,
        };
        for i in rows {
            c[(i, j)] = if beta == 0.0 { 0.0 } else { beta * c[(i, j)] };
        }
    }
}

/// Prepares C for `C += α·(product)`: zero-fill or scale by β, returning the faer accumulation
/// mode. β = 0 uses `Accum::Replace`, which faer documents as not reading C.
fn prepare(c: MatMut<'_, f64>, beta: f64, part: Part) -> Accum {
    if beta == 0.0 {
        Accum::Replace
    } else {
        scale(c, beta, part);
        Accum::Add
    }
}

/// General matrix product, C ← α·op(A)·op(B) + β·C.
///
/// Reference BLAS DGEMM, column-major, all arguments by pointer:
/// `transa`, `transb` ∈ {N, T, C}; C is m×n with `ldc ≥ max(1, m)`; A is m×k (N) or k×m (T)
/// with `lda ≥ max(1, rows of A)`; B is k×n (N) or n×k (T) with `ldb ≥ max(1, rows of B)`.
/// An illegal argument leaves C untouched. No allocation beyond faer's internal packing.
///
/// # Safety
/// Every pointer is valid as reference BLAS requires for these dimensions, and C does not
/// overlap A or B.
#[no_mangle]
pub unsafe extern "C" fn dgemm_(
    transa: *const c_char,
    transb: *const c_char,
    m: *const i32,
    n: *const i32,
    k: *const i32,
    alpha: *const f64,
    a: *const f64,
    lda: *const i32,
    b: *const f64,
    ldb: *const i32,
    beta: *const f64,
    c: *mut f64,
    ldc: *const i32,
) {
    // SAFETY: forwarded caller contract.
    guard_blas(|| unsafe { gemm(transa, transb, m, n, k, alpha, a, lda, b, ldb, beta, c, ldc) });
}

#[allow(clippy::too_many_arguments)]
unsafe fn gemm(
    transa: *const c_char,
    transb: *const c_char,
    m: *const i32,
    n: *const i32,
    k: *const i32,
    alpha: *const f64,
    a: *const f64,
    lda: *const i32,
    b: *const f64,
    ldb: *const i32,
    beta: *const f64,
    c: *mut f64,
    ldc: *const i32,
) {
    // SAFETY (all reads): scalar pointers are null or readable by the caller's contract.
    let (Some(ta), Some(tb)) = (
        parse_trans(unsafe { read_char(transa) }),
        parse_trans(unsafe { read_char(transb) }),
    ) else {
        return;
    };
    let (Some(m), Some(n), Some(k)) = (unsafe { read(m) }, unsafe { read(n) }, unsafe { read(k) })
    else {
        return;
    };
    let (Some(lda), Some(ldb), Some(ldc)) = (unsafe { read(lda) }, unsafe { read(ldb) }, unsafe {
        read(ldc)
    }) else {
        return;
    };
    let (Some(alpha), Some(beta)) = (unsafe { read(alpha) }, unsafe { read(beta) }) else {
        return;
    };
    let nrowa = if ta { k } else { m };
    let nrowb = if tb { n } else { k };
    if m < 0 || n < 0 || k < 0 || lda < nrowa.max(1) || ldb < nrowb.max(1) || ldc < m.max(1) {
        return;
    }
    let (m, n, k) = (dim(m), dim(n), dim(k));
    let (lda, ldb, ldc) = (dim(lda), dim(ldb), dim(ldc));
    if m == 0 || n == 0 || ((alpha == 0.0 || k == 0) && is_one(beta)) || !usable(c, m, n) {
        return;
    }
    // SAFETY: C is m×n with leading dimension ldc ≥ m, exclusively ours for the call.
    let mut cv = unsafe { mat_mut(c, m, n, ldc) };
    if alpha == 0.0 || k == 0 {
        scale(cv, beta, Part::Full);
        return;
    }
    if !usable(a, m, k) || !usable(b, k, n) {
        return;
    }
    // SAFETY: A and B are readable column-major arrays of the checked shapes.
    let av = unsafe {
        if ta {
            mat_ref(a, k, m, lda).transpose()
        } else {
            mat_ref(a, m, k, lda)
        }
    };
    let bv = unsafe {
        if tb {
            mat_ref(b, n, k, ldb).transpose()
        } else {
            mat_ref(b, k, n, ldb)
        }
    };
    let acc = prepare(cv.rb_mut(), beta, Part::Full);
    matmul(cv, acc, av, bv, alpha, Par::Seq);
}

/// Symmetric rank-k update of one triangle, C ← α·A·Aᵀ + β·C (`trans` = N) or
/// C ← α·Aᵀ·A + β·C (`trans` = T or C).
///
/// Reference BLAS DSYRK: `uplo` ∈ {U, L} selects the triangle of the n×n matrix C that is read
/// and written (`ldc ≥ max(1, n)`); the other triangle is never accessed. A is n×k (N) or k×n
/// (T) with `lda ≥ max(1, rows of A)`. An illegal argument leaves C untouched.
///
/// # Safety
/// Every pointer is valid as reference BLAS requires for these dimensions, and C does not
/// overlap A.
#[no_mangle]
pub unsafe extern "C" fn dsyrk_(
    uplo: *const c_char,
    trans: *const c_char,
    n: *const i32,
    k: *const i32,
    alpha: *const f64,
    a: *const f64,
    lda: *const i32,
    beta: *const f64,
    c: *mut f64,
    ldc: *const i32,
) {
    // SAFETY: forwarded caller contract.
    guard_blas(|| unsafe {
        rank_2k(uplo, trans, n, k, alpha, a, lda, None, beta, c, ldc);
    });
}

/// Symmetric rank-2k update of one triangle, C ← α·(A·Bᵀ + B·Aᵀ) + β·C (`trans` = N) or
/// C ← α·(Aᵀ·B + Bᵀ·A) + β·C (`trans` = T or C).
///
/// Reference BLAS DSYR2K: `uplo` ∈ {U, L} selects the triangle of the n×n matrix C that is read
/// and written (`ldc ≥ max(1, n)`); the other triangle is never accessed. A and B are n×k (N)
/// or k×n (T) with `lda`, `ldb ≥ max(1, rows)`. An illegal argument leaves C untouched.
///
/// # Safety
/// Every pointer is valid as reference BLAS requires for these dimensions, and C does not
/// overlap A or B.
#[no_mangle]
pub unsafe extern "C" fn dsyr2k_(
    uplo: *const c_char,
    trans: *const c_char,
    n: *const i32,
    k: *const i32,
    alpha: *const f64,
    a: *const f64,
    lda: *const i32,
    b: *const f64,
    ldb: *const i32,
    beta: *const f64,
    c: *mut f64,
    ldc: *const i32,
) {
    // SAFETY: forwarded caller contract.
    guard_blas(|| unsafe {
        rank_2k(
            uplo,
            trans,
            n,
            k,
            alpha,
            a,
            lda,
            Some((b, ldb)),
            beta,
            c,
            ldc,
        );
    });
}

/// Shared body of SYRK (`second = None`) and SYR2K (`second = Some((b, ldb))`).
#[allow(clippy::too_many_arguments)]
unsafe fn rank_2k(
    uplo: *const c_char,
    trans: *const c_char,
    n: *const i32,
    k: *const i32,
    alpha: *const f64,
    a: *const f64,
    lda: *const i32,
    second: Option<(*const f64, *const i32)>,
    beta: *const f64,
    c: *mut f64,
    ldc: *const i32,
) {
    // SAFETY (all reads): scalar pointers are null or readable by the caller's contract.
    let (Some(upper), Some(tr)) = (
        parse_uplo(unsafe { read_char(uplo) }),
        parse_trans(unsafe { read_char(trans) }),
    ) else {
        return;
    };
    let (Some(n), Some(k), Some(lda), Some(ldc)) = (
        unsafe { read(n) },
        unsafe { read(k) },
        unsafe { read(lda) },
        unsafe { read(ldc) },
    ) else {
        return;
    };
    let ldb = match second {
        Some((_, ldb)) => match unsafe { read(ldb) } {
            Some(v) => v,
            None => return,
        },
        None => lda,
    };
    let (Some(alpha), Some(beta)) = (unsafe { read(alpha) }, unsafe { read(beta) }) else {
        return;
    };
    let nrowa = if tr { k } else { n };
    if n < 0 || k < 0 || lda < nrowa.max(1) || ldb < nrowa.max(1) || ldc < n.max(1) {
        return;
    }
    let (n, k, lda, ldb, ldc) = (dim(n), dim(k), dim(lda), dim(ldb), dim(ldc));
    if n == 0 || ((alpha == 0.0 || k == 0) && is_one(beta)) || !usable(c, n, n) {
        return;
    }
    let (part, structure) = if upper {
        (Part::Upper, BlockStructure::TriangularUpper)
    } else {
        (Part::Lower, BlockStructure::TriangularLower)
    };
    // SAFETY: C is n×n with leading dimension ldc ≥ n; only `part` is accessed below.
    let mut cv = unsafe { mat_mut(c, n, n, ldc) };
    if alpha == 0.0 || k == 0 {
        scale(cv, beta, part);
        return;
    }
    let (rows, cols) = if tr { (k, n) } else { (n, k) };
    if !usable(a, rows, cols) {
        return;
    }
    // op(X) is the n×k matrix whose product with its transpose gives the update.
    // SAFETY: A is a readable column-major array of the checked shape.
    let av = unsafe { mat_ref(a, rows, cols, lda) };
    let av = if tr { av.transpose() } else { av };
    let bv = match second {
        Some((b, _)) => {
            if !usable(b, rows, cols) {
                return;
            }
            // SAFETY: B is a readable column-major array of the checked shape.
            let bv = unsafe { mat_ref(b, rows, cols, ldb) };
            Some(if tr { bv.transpose() } else { bv })
        }
        None => None,
    };
    let acc = prepare(cv.rb_mut(), beta, part);
    let rect = BlockStructure::Rectangular;
    match bv {
        None => tri_matmul(
            cv,
            structure,
            acc,
            av,
            rect,
            av.transpose(),
            rect,
            alpha,
            Par::Seq,
        ),
        Some(bv) => {
            tri_matmul(
                cv.rb_mut(),
                structure,
                acc,
                av,
                rect,
                bv.transpose(),
                rect,
                alpha,
                Par::Seq,
            );
            tri_matmul(
                cv,
                structure,
                Accum::Add,
                bv,
                rect,
                av.transpose(),
                rect,
                alpha,
                Par::Seq,
            );
        }
    }
}
