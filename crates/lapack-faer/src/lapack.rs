//! LAPACK: `dpotrf_`, `dpotrs_`, `dsyevr_`, `dgesdd_`, `dgesvd_`.
//!
//! * POTRF: A = L·Lᵀ (`uplo` = L) or A = Uᵀ·U (`uplo` = U) for symmetric positive definite A.
//! * POTRS: X = A⁻¹·B from that factor, overwriting B.
//! * SYEVR: A = Z·diag(w)·Zᵀ with w₁ ≤ … ≤ wₙ and ZᵀZ = I; all, an index range, or a value
//!   range (vl, vu] of the eigenpairs.
//! * GESDD / GESVD: A = U·diag(s)·Vᵀ, s₁ ≥ … ≥ s_min(m,n) ≥ 0, UᵀU = I, VᵀV = I; VT = Vᵀ.
//!
//! Each routine checks its arguments in LAPACK's order and reports the first illegal one as
//! `info = -position`; it then answers a workspace query (`lwork = -1`) with 1, or computes with
//! faer in scratch memory of its own. Only the parts of the arrays that LAPACK documents as
//! outputs are written (see the crate documentation for the small differences).
//!
//! # References
//!
//! * E. Anderson et al., *LAPACK Users' Guide*, 3rd ed., SIAM, 1999; reference LAPACK 3.x
//!   documentation of DPOTRF, DPOTRS, DSYEVR, DGESDD, DGESVD.
//! * faer 0.24: `linalg::cholesky::llt`, `linalg::triangular_solve`, `linalg::evd`,
//!   `linalg::svd`.

use core::ffi::c_char;

use faer::diag::Diag;
use faer::linalg::cholesky::llt::factor::{
    cholesky_in_place, cholesky_in_place_scratch, LltError, LltRegularization,
};
use faer::linalg::evd::{self_adjoint_evd, self_adjoint_evd_scratch, ComputeEigenvectors};
use faer::linalg::svd::{svd, svd_scratch, ComputeSvdVectors};
use faer::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_upper_triangular_in_place,
};
use faer::prelude::ReborrowMut;
use faer::{Mat, MatRef, Par};

use crate::util::{
    dim, guard_info, mat_mut, mat_ref, parse_uplo, read, read_char, usable, with_scratch,
    workspace_query, write,
};

/// `info` for a faer iteration that did not converge (LAPACK: "internal error" / "did not
/// converge", always positive).
const NO_CONVERGENCE: i32 = 1;

/// Copies `src` into the column-major array `dst` with leading dimension `ld ≥ src.nrows()`.
///
/// # Safety
/// `dst` is valid for writing that array (or the array is empty).
unsafe fn put(dst: *mut f64, ld: usize, src: MatRef<'_, f64>) {
    // SAFETY: by the caller's contract.
    let mut d = unsafe { mat_mut(dst, src.nrows(), src.ncols(), ld) };
    d.copy_from(src);
}

/// True when every entry of the lower triangle (`lower`) or of the whole matrix is finite.
fn all_finite(a: MatRef<'_, f64>, lower: bool) -> bool {
    (0..a.ncols()).all(|j| {
        let start = if lower { j } else { 0 };
        (start..a.nrows()).all(|i| a[(i, j)].is_finite())
    })
}

/// Cholesky factorisation of a symmetric positive definite matrix, one triangle in place.
///
/// Reference LAPACK DPOTRF: `uplo` = L computes A = L·Lᵀ and overwrites the lower triangle
/// with L; `uplo` = U computes A = Uᵀ·U into the upper triangle. Only that triangle is read or
/// written; the other is left bit-for-bit unchanged. `info`: 0 on success, `-i` for an illegal
/// argument i, `k > 0` if the leading minor of order k is not positive definite (also for NaN),
/// in which case A is left unchanged.
///
/// # Safety
/// Pointers valid as LAPACK requires: `a` holds an n×n column-major array with `lda ≥ n`.
#[no_mangle]
pub unsafe extern "C" fn dpotrf_(
    uplo: *const c_char,
    n: *const i32,
    a: *mut f64,
    lda: *const i32,
    info: *mut i32,
) {
    // SAFETY: forwarded caller contract.
    let code = guard_info(|| unsafe { potrf(uplo, n, a, lda) });
    // SAFETY: `info` is null or writable.
    unsafe { write(info, code) };
}

unsafe fn potrf(uplo: *const c_char, n: *const i32, a: *mut f64, lda: *const i32) -> i32 {
    // SAFETY (all reads): scalar pointers are null or readable by the caller's contract.
    let Some(upper) = parse_uplo(unsafe { read_char(uplo) }) else {
        return -1;
    };
    let n = match unsafe { read(n) } {
        Some(n) if n >= 0 => n,
        _ => return -2,
    };
    match unsafe { read(lda) } {
        Some(lda) if lda >= n.max(1) => {}
        _ => return -4,
    }
    // SAFETY: checked non-null just above.
    let (n, lda) = (dim(n), dim(unsafe { *lda }));
    if n == 0 {
        return 0;
    }
    if a.is_null() {
        return -3;
    }
    if crate::small_kernels() && n <= SMALL {
        // SAFETY: A is an n×n column-major array with leading dimension lda ≥ n.
        return unsafe { small_potrf(upper, n, a, lda) };
    }
    // SAFETY: A is an n×n column-major array with leading dimension lda ≥ n, exclusively ours.
    let mut av = unsafe { mat_mut(a, n, n, lda) };
    // faer factors in place using the whole square, so work on a copy of the referenced
    // triangle (as L; for U, L = Uᵀ) and write back only that triangle.
    let mut l = Mat::<f64>::zeros(n, n);
    for j in 0..n {
        for i in j..n {
            l[(i, j)] = if upper { av[(j, i)] } else { av[(i, j)] };
        }
    }
    let req = cholesky_in_place_scratch::<f64>(n, Par::Seq, Default::default());
    let res = with_scratch(req, |stack| {
        cholesky_in_place(
            l.as_mut(),
            LltRegularization::default(), // no regularisation: report failure like LAPACK
            Par::Seq,
            stack,
            Default::default(),
        )
    });
    match res {
        Ok(_) => {
            for j in 0..n {
                for i in j..n {
                    if upper {
                        av[(j, i)] = l[(i, j)];
                    } else {
                        av[(i, j)] = l[(i, j)];
                    }
                }
            }
            0
        }
        Err(LltError::NonPositivePivot { index }) => i32::try_from(index + 1).unwrap_or(i32::MAX),
    }
}

/// Largest order handled by the plain loops of this module (Cholesky, eigenvalues only).
/// clarabel's PSD cones are mostly this small, and there faer's blocked algorithms and
/// their scratch allocations cost several times the arithmetic.
const SMALL: usize = 16;

/// Unblocked Cholesky (LAPACK's DPOTF2 order) of the referenced triangle into a stack copy,
/// written back only on success, so A is unchanged on failure.
///
/// # Safety
/// `a` is a readable and writable n×n column-major array, `lda ≥ n`, 1 ≤ n ≤ [`SMALL`].
unsafe fn small_potrf(upper: bool, n: usize, a: *mut f64, lda: usize) -> i32 {
    let mut l = [0.0_f64; SMALL * SMALL];
    // L(i, j) = l[i + j n], i ≥ j; for U, L = Uᵀ.
    for j in 0..n {
        for i in j..n {
            let (r, c) = if upper { (j, i) } else { (i, j) };
            // SAFETY: r, c < n, inside the caller's array.
            l[i + j * n] = unsafe { *a.add(r + c * lda) };
        }
    }
    for j in 0..n {
        let mut d = l[j + j * n];
        for k in 0..j {
            d -= l[j + k * n] * l[j + k * n];
        }
        // Not positive, or NaN (LAPACK's DISNAN test).
        if d <= 0.0 || d.is_nan() {
            return i32::try_from(j + 1).unwrap_or(i32::MAX);
        }
        let d = d.sqrt();
        l[j + j * n] = d;
        for i in j + 1..n {
            let mut t = l[i + j * n];
            for k in 0..j {
                t -= l[i + k * n] * l[j + k * n];
            }
            l[i + j * n] = t / d;
        }
    }
    for j in 0..n {
        for i in j..n {
            let (r, c) = if upper { (j, i) } else { (i, j) };
            // SAFETY: as above.
            unsafe { *a.add(r + c * lda) = l[i + j * n] };
        }
    }
    0
}

/// Eigenvalues (unsorted) of the symmetric n×n matrix whose lower triangle is `av`, by
/// Householder reduction to tridiagonal form and the implicit QL iteration with
/// Wilkinson-type shifts (Golub & Van Loan §8.3; Wilkinson & Reinsch, *Handbook*, II/2-3).
/// `None` if the iteration does not converge. 1 ≤ n ≤ [`SMALL`].
fn small_eigvals(av: MatRef<'_, f64>, w: &mut [f64]) -> Option<()> {
    let n = av.nrows();
    // Scale by a power of two (exact) so that squares neither overflow nor underflow.
    let mut amax = 0.0_f64;
    for j in 0..n {
        for i in j..n {
            amax = amax.max(av[(i, j)].abs());
        }
    }
    if amax == 0.0 {
        w[..n].fill(0.0);
        return Some(());
    }
    let scale = 2.0_f64.powi(-(amax.log2().floor() as i32));
    // Full symmetric copy, column-major n×n.
    let mut s = [0.0_f64; SMALL * SMALL];
    for j in 0..n {
        for i in j..n {
            let v = av[(i, j)] * scale;
            s[i + j * n] = v;
            s[j + i * n] = v;
        }
    }
    let d = &mut w[..n];
    let mut e = [0.0_f64; SMALL];
    let (mut v, mut p) = ([0.0_f64; SMALL], [0.0_f64; SMALL]);
    // Householder: for column k, a reflector H = I − τ v vᵀ on rows k+1.. zeroes
    // s[k+2.., k]; the trailing block becomes H S H = S − v wᵀ − w vᵀ with p = τ S v,
    // w = p − (τ/2)(vᵀp) v.
    for k in 0..n.saturating_sub(2) {
        let m = n - k - 1;
        let x = &s[(k + 1) + k * n..n + k * n];
        let tail: f64 = x[1..].iter().map(|t| t * t).sum();
        if tail == 0.0 {
            e[k] = x[0];
            continue;
        }
        let norm = (x[0] * x[0] + tail).sqrt();
        let alpha = if x[0] > 0.0 { -norm } else { norm };
        v[..m].copy_from_slice(x);
        v[0] -= alpha;
        let vtv = v[0] * v[0] + tail;
        let tau = 2.0 / vtv;
        e[k] = alpha;
        let off = k + 1;
        let (v, p) = (&v[..m], &mut p[..m]);
        // p = τ S v, by columns of the symmetric trailing block.
        p.fill(0.0);
        for (jj, &vj) in v.iter().enumerate() {
            let col = &s[off + (off + jj) * n..][..m];
            for (pi, &sij) in p.iter_mut().zip(col) {
                *pi += sij * vj;
            }
        }
        p.iter_mut().for_each(|x| *x *= tau);
        let vp: f64 = v.iter().zip(p.iter()).map(|(a, b)| a * b).sum();
        let kk = 0.5 * tau * vp;
        for (pi, &vi) in p.iter_mut().zip(v) {
            *pi -= kk * vi;
        }
        for jj in 0..m {
            let (pj, vj) = (p[jj], v[jj]);
            let col = &mut s[off + (off + jj) * n..][..m];
            for ((x, &vi), &pi) in col.iter_mut().zip(v).zip(p.iter()) {
                *x -= vi * pj + pi * vj;
            }
        }
    }
    for i in 0..n {
        d[i] = s[i + i * n];
    }
    if n >= 2 {
        e[n - 2] = s[(n - 1) + (n - 2) * n];
    }
    e[n - 1] = 0.0;
    // Implicit QL on (d, e), e[i] coupling i and i + 1.
    for l in 0..n {
        let mut iter = 0;
        loop {
            let mut m = l;
            while m + 1 < n {
                let dd = d[m].abs() + d[m + 1].abs();
                if e[m].abs() <= f64::EPSILON * dd {
                    break;
                }
                m += 1;
            }
            if m == l {
                break;
            }
            iter += 1;
            if iter > 60 {
                return None;
            }
            let mut g = (d[l + 1] - d[l]) / (2.0 * e[l]);
            // No overflow in the squares: the matrix was scaled to entries below 2.
            let mut r = (g * g + 1.0).sqrt();
            g = d[m] - d[l] + e[l] / (g + r.copysign(g));
            let (mut sn, mut cs, mut pp) = (1.0_f64, 1.0_f64, 0.0_f64);
            let mut i = m;
            let mut underflow = false;
            while i > l {
                i -= 1;
                let f = sn * e[i];
                let b = cs * e[i];
                r = (f * f + g * g).sqrt();
                e[i + 1] = r;
                if r == 0.0 {
                    d[i + 1] -= pp;
                    e[m] = 0.0;
                    underflow = true;
                    break;
                }
                sn = f / r;
                cs = g / r;
                g = d[i + 1] - pp;
                r = (d[i] - g) * sn + 2.0 * cs * b;
                pp = sn * r;
                d[i + 1] = g + pp;
                g = cs * r - b;
            }
            if underflow {
                continue;
            }
            d[l] -= pp;
            e[l] = g;
            e[m] = 0.0;
        }
    }
    let inv = 1.0 / scale;
    for x in d.iter_mut() {
        *x *= inv;
    }
    Some(())
}

/// Solves A·X = B with the Cholesky factor computed by [`dpotrf_`], overwriting B with X.
///
/// Reference LAPACK DPOTRS: `uplo` names the triangle holding the factor (L with A = L·Lᵀ, or U
/// with A = Uᵀ·U); only that triangle of `a` is read. B is n×nrhs with `ldb ≥ max(1, n)`.
/// `info`: 0, or `-i` for an illegal argument i.
///
/// # Safety
/// Pointers valid as LAPACK requires; `b` does not overlap `a`.
#[no_mangle]
pub unsafe extern "C" fn dpotrs_(
    uplo: *const c_char,
    n: *const i32,
    nrhs: *const i32,
    a: *const f64,
    lda: *const i32,
    b: *mut f64,
    ldb: *const i32,
    info: *mut i32,
) {
    // SAFETY: forwarded caller contract.
    let code = guard_info(|| unsafe { potrs(uplo, n, nrhs, a, lda, b, ldb) });
    // SAFETY: `info` is null or writable.
    unsafe { write(info, code) };
}

unsafe fn potrs(
    uplo: *const c_char,
    n: *const i32,
    nrhs: *const i32,
    a: *const f64,
    lda: *const i32,
    b: *mut f64,
    ldb: *const i32,
) -> i32 {
    // SAFETY (all reads): scalar pointers are null or readable by the caller's contract.
    let Some(upper) = parse_uplo(unsafe { read_char(uplo) }) else {
        return -1;
    };
    let n = match unsafe { read(n) } {
        Some(n) if n >= 0 => n,
        _ => return -2,
    };
    let nrhs = match unsafe { read(nrhs) } {
        Some(v) if v >= 0 => v,
        _ => return -3,
    };
    let lda = match unsafe { read(lda) } {
        Some(v) if v >= n.max(1) => v,
        _ => return -5,
    };
    let ldb = match unsafe { read(ldb) } {
        Some(v) if v >= n.max(1) => v,
        _ => return -7,
    };
    let (n, nrhs, lda, ldb) = (dim(n), dim(nrhs), dim(lda), dim(ldb));
    if n == 0 || nrhs == 0 {
        return 0;
    }
    if a.is_null() {
        return -4;
    }
    if b.is_null() {
        return -6;
    }
    // SAFETY: checked shapes and leading dimensions; B is exclusively ours and disjoint from A.
    let (av, mut bv) = unsafe { (mat_ref(a, n, n, lda), mat_mut(b, n, nrhs, ldb)) };
    // The triangular solves read only the triangle they are given.
    let (lower, upper_t) = if upper {
        (av.transpose(), av)
    } else {
        (av, av.transpose())
    };
    solve_lower_triangular_in_place(lower, bv.rb_mut(), Par::Seq);
    solve_upper_triangular_in_place(upper_t, bv, Par::Seq);
    0
}

/// Which eigenpairs `dsyevr_` returns.
enum Range {
    All,
    /// Eigenvalues in the half-open interval (vl, vu].
    Value(f64, f64),
    /// 1-based indices il..=iu in ascending order.
    Index(usize, usize),
}

/// Symmetric eigendecomposition (selected eigenvalues and, optionally, eigenvectors).
///
/// Reference LAPACK DSYEVR: `jobz` ∈ {N, V}; `range` = A (all), V (eigenvalues in (vl, vu]) or
/// I (the il-th to iu-th smallest); `uplo` ∈ {U, L} names the triangle of A that is read. On
/// success `m` is the number of eigenvalues found, `w[0..m]` holds them in ascending order and,
/// for `jobz` = V, the columns of the n×m array `z` (leading dimension `ldz`) hold orthonormal
/// eigenvectors. `abstol` is ignored. `isuppz` (2·m entries, when `jobz` = V and non-null)
/// receives the 1-based first/last non-zero row of each eigenvector. `z` is not referenced for
/// `jobz` = N. `lwork = -1` or `liwork = -1` is a workspace query answered with 1 in `work[0]`
/// and `iwork[0]`. `info`: 0, `-i` for an illegal argument i (−5 for a non-finite entry in the
/// referenced triangle), or 1 if faer's iteration did not converge. A is not modified.
///
/// # Safety
/// Pointers valid as LAPACK requires for these arguments.
#[no_mangle]
pub unsafe extern "C" fn dsyevr_(
    jobz: *const c_char,
    range: *const c_char,
    uplo: *const c_char,
    n: *const i32,
    a: *mut f64,
    lda: *const i32,
    vl: *const f64,
    vu: *const f64,
    il: *const i32,
    iu: *const i32,
    abstol: *const f64,
    m: *mut i32,
    w: *mut f64,
    z: *mut f64,
    ldz: *const i32,
    isuppz: *mut i32,
    work: *mut f64,
    lwork: *const i32,
    iwork: *mut i32,
    liwork: *const i32,
    info: *mut i32,
) {
    let _ = abstol; // faer uses its own convergence criterion
                    // SAFETY: forwarded caller contract.
    let code = guard_info(|| unsafe {
        syevr(
            jobz, range, uplo, n, a, lda, vl, vu, il, iu, m, w, z, ldz, isuppz, work, lwork, iwork,
            liwork,
        )
    });
    // SAFETY: `info` is null or writable.
    unsafe { write(info, code) };
}

#[allow(clippy::too_many_arguments)]
unsafe fn syevr(
    jobz: *const c_char,
    range: *const c_char,
    uplo: *const c_char,
    n: *const i32,
    a: *mut f64,
    lda: *const i32,
    vl: *const f64,
    vu: *const f64,
    il: *const i32,
    iu: *const i32,
    m: *mut i32,
    w: *mut f64,
    z: *mut f64,
    ldz: *const i32,
    isuppz: *mut i32,
    work: *mut f64,
    lwork: *const i32,
    iwork: *mut i32,
    liwork: *const i32,
) -> i32 {
    // SAFETY (all reads): scalar pointers are null or readable by the caller's contract.
    let wantz = match unsafe { read_char(jobz) } {
        Some(b'V') => true,
        Some(b'N') => false,
        _ => return -1,
    };
    let range_c = unsafe { read_char(range) };
    if !matches!(range_c, Some(b'A' | b'V' | b'I')) {
        return -2;
    }
    let Some(upper) = parse_uplo(unsafe { read_char(uplo) }) else {
        return -3;
    };
    let n = match unsafe { read(n) } {
        Some(v) if v >= 0 => v,
        _ => return -4,
    };
    let lda = match unsafe { read(lda) } {
        Some(v) if v >= n.max(1) => v,
        _ => return -6,
    };
    let sel = match range_c {
        Some(b'V') => {
            let Some(vl) = (unsafe { read(vl) }) else {
                return -7;
            };
            match unsafe { read(vu) } {
                Some(vu) if n == 0 || vu > vl => Range::Value(vl, vu),
                _ => return -8,
            }
        }
        Some(b'I') => {
            let il = match unsafe { read(il) } {
                Some(v) if v >= 1 && v <= n.max(1) => v,
                _ => return -9,
            };
            match unsafe { read(iu) } {
                Some(iu) if iu >= n.min(il) && iu <= n => Range::Index(dim(il), dim(iu)),
                _ => return -10,
            }
        }
        _ => Range::All,
    };
    let ldz = match unsafe { read(ldz) } {
        Some(v) if v >= 1 && (!wantz || v >= n) => v,
        _ => return -15,
    };
    let Some(lwork) = (unsafe { read(lwork) }) else {
        return -18;
    };
    let Some(liwork) = (unsafe { read(liwork) }) else {
        return -20;
    };
    let query = lwork == -1 || liwork == -1;
    if !query && lwork < 1 {
        return -18;
    }
    if !query && liwork < 1 {
        return -20;
    }
    if query {
        if work.is_null() {
            return -17;
        }
        if iwork.is_null() {
            return -19;
        }
        // SAFETY: both non-null, at least one element by LAPACK's contract.
        unsafe {
            *work = 1.0;
            *iwork = 1;
        }
        return 0;
    }
    let (n, lda, ldz) = (dim(n), dim(lda), dim(ldz));
    // SAFETY: `m` is null or writable.
    unsafe { write(m, 0) };
    if n == 0 {
        return 0;
    }
    if a.is_null() {
        return -5;
    }
    if w.is_null() {
        return -13;
    }
    if wantz && z.is_null() {
        return -14;
    }
    // faer's self-adjoint EVD reads the lower triangle of its argument; Aᵀ's lower triangle is
    // A's upper one.
    // SAFETY: A is an n×n column-major array with leading dimension lda ≥ n.
    let av = unsafe { mat_ref(a, n, n, lda) };
    let av = if upper { av.transpose() } else { av };
    if !all_finite(av, true) {
        return -5;
    }
    if crate::small_kernels() && !wantz && n <= SMALL {
        // Eigenvalues only (clarabel's step length and margins): plain loops.
        let mut ev = [0.0_f64; SMALL];
        if small_eigvals(av, &mut ev).is_none() {
            return NO_CONVERGENCE;
        }
        let ev = &mut ev[..n];
        ev.sort_by(f64::total_cmp);
        let chosen: &[f64] = match sel {
            Range::All => ev,
            Range::Index(il, iu) => &ev[il - 1..iu],
            Range::Value(vl, vu) => {
                let lo = ev.partition_point(|&x| x <= vl);
                let hi = ev.partition_point(|&x| x <= vu);
                &ev[lo..hi]
            }
        };
        for (t, &x) in chosen.iter().enumerate() {
            // SAFETY: w holds at least n ≥ m entries.
            unsafe { *w.add(t) = x };
        }
        // SAFETY: `m` is null or writable; m ≤ n ≤ i32::MAX.
        unsafe { write(m, chosen.len() as i32) };
        return 0;
    }
    let mut s = Diag::<f64>::zeros(n);
    let mut u = wantz.then(|| Mat::<f64>::zeros(n, n));
    let compute = if wantz {
        ComputeEigenvectors::Yes
    } else {
        ComputeEigenvectors::No
    };
    let req = self_adjoint_evd_scratch::<f64>(n, compute, Par::Seq, Default::default());
    let res = with_scratch(req, |stack| {
        self_adjoint_evd(
            av,
            s.as_mut(),
            u.as_mut().map(|u| u.as_mut()),
            Par::Seq,
            stack,
            Default::default(),
        )
    });
    if res.is_err() {
        return NO_CONVERGENCE;
    }
    let s = s.column_vector();
    // Sorted here rather than trusting the order of faer's output.
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| s[i].total_cmp(&s[j]));
    let chosen: Vec<usize> = match sel {
        Range::All => order,
        Range::Index(il, iu) => order[il - 1..iu].to_vec(),
        Range::Value(vl, vu) => order
            .into_iter()
            .filter(|&i| vl < s[i] && s[i] <= vu)
            .collect(),
    };
    for (t, &i) in chosen.iter().enumerate() {
        // SAFETY: w holds at least n ≥ m entries.
        unsafe { *w.add(t) = s[i] };
    }
    if let Some(u) = &u {
        // SAFETY: z is an n×m array (m ≤ n) with leading dimension ldz ≥ n.
        let mut zv = unsafe { mat_mut(z, n, chosen.len(), ldz) };
        for (t, &i) in chosen.iter().enumerate() {
            zv.rb_mut().col_mut(t).copy_from(u.col(i));
            if !isuppz.is_null() {
                let col = u.col(i);
                let first = (0..n).find(|&r| col[r] != 0.0).unwrap_or(0);
                let last = (0..n).rev().find(|&r| col[r] != 0.0).unwrap_or(0);
                // SAFETY: isuppz holds 2·max(1, m) entries by LAPACK's contract; n ≤ i32::MAX.
                unsafe {
                    *isuppz.add(2 * t) = first as i32 + 1;
                    *isuppz.add(2 * t + 1) = last as i32 + 1;
                }
            }
        }
    }
    // SAFETY: `m` is null or writable; m ≤ n ≤ i32::MAX.
    unsafe { write(m, chosen.len() as i32) };
    0
}

/// Which singular vectors to compute.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Vecs {
    Skip,
    Thin,
    Full,
}

impl Vecs {
    fn faer(self) -> ComputeSvdVectors {
        match self {
            Vecs::Skip => ComputeSvdVectors::No,
            Vecs::Thin => ComputeSvdVectors::Thin,
            Vecs::Full => ComputeSvdVectors::Full,
        }
    }
}

/// The SVD of an m×n matrix with singular values in descending order: (s, U, V).
type Svd = (Vec<f64>, Option<Mat<f64>>, Option<Mat<f64>>);

/// SVD by faer, with the first min(m, n) singular triplets sorted by descending value.
fn svd_sorted(a: MatRef<'_, f64>, uk: Vecs, vk: Vecs) -> Result<Svd, i32> {
    let (m, n) = (a.nrows(), a.ncols());
    let k = m.min(n);
    let mut s = Diag::<f64>::zeros(k);
    let mut u = match uk {
        Vecs::Skip => None,
        Vecs::Thin => Some(Mat::<f64>::zeros(m, k)),
        Vecs::Full => Some(Mat::<f64>::zeros(m, m)),
    };
    let mut v = match vk {
        Vecs::Skip => None,
        Vecs::Thin => Some(Mat::<f64>::zeros(n, k)),
        Vecs::Full => Some(Mat::<f64>::zeros(n, n)),
    };
    let req = svd_scratch::<f64>(m, n, uk.faer(), vk.faer(), Par::Seq, Default::default());
    with_scratch(req, |stack| {
        svd(
            a,
            s.as_mut(),
            u.as_mut().map(|u| u.as_mut()),
            v.as_mut().map(|v| v.as_mut()),
            Par::Seq,
            stack,
            Default::default(),
        )
    })
    .map_err(|_| NO_CONVERGENCE)?;
    let s = s.column_vector();
    let mut order: Vec<usize> = (0..k).collect();
    order.sort_by(|&i, &j| s[j].total_cmp(&s[i]));
    let sorted: Vec<f64> = order.iter().map(|&i| s[i]).collect();
    let identity = order.iter().enumerate().all(|(t, &i)| t == i);
    let permute = |x: Option<Mat<f64>>| {
        if identity {
            // faer's usual output order: no copy.
            return x;
        }
        x.map(|x| {
            let mut y = x.clone();
            for (t, &i) in order.iter().enumerate() {
                y.col_mut(t).copy_from(x.col(i));
            }
            y
        })
    };
    Ok((sorted, permute(u), permute(v)))
}

/// Singular value decomposition, divide-and-conquer interface.
///
/// Reference LAPACK DGESDD: A (m×n, `lda ≥ max(1, m)`) = U·diag(s)·VT with s descending
/// (min(m, n) values). `jobz` = A: full U (m×m, `ldu`) and VT (n×n, `ldvt`); S: the first
/// min(m, n) columns of U and rows of VT; O: like S, but U is written over A when m ≥ n, VT over
/// A otherwise; N: s only. `lwork = -1` is a workspace query answered with 1 in `work[0]`;
/// `iwork` is not used. `info`: 0, `-i` for an illegal argument i (−4 for a non-finite entry of
/// A, as LAPACK does for NaN), or 1 if faer's iteration did not converge. A is not modified
/// except for `jobz` = O.
///
/// # Safety
/// Pointers valid as LAPACK requires for these arguments; outputs do not overlap A (except the
/// `jobz` = O target, which is A itself).
#[no_mangle]
pub unsafe extern "C" fn dgesdd_(
    jobz: *const c_char,
    m: *const i32,
    n: *const i32,
    a: *mut f64,
    lda: *const i32,
    s: *mut f64,
    u: *mut f64,
    ldu: *const i32,
    vt: *mut f64,
    ldvt: *const i32,
    work: *mut f64,
    lwork: *const i32,
    iwork: *mut i32,
    info: *mut i32,
) {
    let _ = iwork; // faer needs no integer workspace
                   // SAFETY: forwarded caller contract.
    let code =
        guard_info(|| unsafe { gesdd(jobz, m, n, a, lda, s, u, ldu, vt, ldvt, work, lwork) });
    // SAFETY: `info` is null or writable.
    unsafe { write(info, code) };
}

#[allow(clippy::too_many_arguments)]
unsafe fn gesdd(
    jobz: *const c_char,
    m: *const i32,
    n: *const i32,
    a: *mut f64,
    lda: *const i32,
    s: *mut f64,
    u: *mut f64,
    ldu: *const i32,
    vt: *mut f64,
    ldvt: *const i32,
    work: *mut f64,
    lwork: *const i32,
) -> i32 {
    // SAFETY (all reads): scalar pointers are null or readable by the caller's contract.
    let job = unsafe { read_char(jobz) };
    if !matches!(job, Some(b'A' | b'S' | b'O' | b'N')) {
        return -1;
    }
    let (wa, ws, wo) = (job == Some(b'A'), job == Some(b'S'), job == Some(b'O'));
    let m = match unsafe { read(m) } {
        Some(v) if v >= 0 => v,
        _ => return -2,
    };
    let n = match unsafe { read(n) } {
        Some(v) if v >= 0 => v,
        _ => return -3,
    };
    let k = m.min(n);
    let lda = match unsafe { read(lda) } {
        Some(v) if v >= m.max(1) => v,
        _ => return -5,
    };
    let ldu = match unsafe { read(ldu) } {
        Some(v) if v >= 1 && !((wa || ws || (wo && m < n)) && v < m) => v,
        _ => return -8,
    };
    let ldvt = match unsafe { read(ldvt) } {
        Some(v) if v >= 1 && !((wa && v < n) || (ws && v < k) || (wo && m >= n && v < n)) => v,
        _ => return -10,
    };
    // SAFETY: pointers as the caller's LAPACK contract states.
    match unsafe { workspace_query(lwork, work, 12, 11) } {
        Err(info) => return info,
        Ok(true) => return 0,
        Ok(false) => {}
    }
    let (m, n, k, lda, ldu, ldvt) = (dim(m), dim(n), dim(k), dim(lda), dim(ldu), dim(ldvt));
    if m == 0 || n == 0 {
        return 0;
    }
    if a.is_null() {
        return -4;
    }
    if s.is_null() {
        return -6;
    }
    // Targets: (pointer, leading dimension, rows, cols) for U and for VT.
    let (ut, vtt) = if wa {
        (Some((u, ldu, m, m)), Some((vt, ldvt, n, n)))
    } else if ws {
        (Some((u, ldu, m, k)), Some((vt, ldvt, k, n)))
    } else if wo && m >= n {
        (Some((a, lda, m, k)), Some((vt, ldvt, k, n)))
    } else if wo {
        (Some((u, ldu, m, k)), Some((a, lda, k, n)))
    } else {
        (None, None)
    };
    if let Some((p, _, r, c)) = ut {
        if !usable(p, r, c) {
            return -7;
        }
    }
    if let Some((p, _, r, c)) = vtt {
        if !usable(p, r, c) {
            return -9;
        }
    }
    let kind = if wa {
        Vecs::Full
    } else if ws || wo {
        Vecs::Thin
    } else {
        Vecs::Skip
    };
    // SAFETY: pointers and shapes as checked; see `svd_out`.
    unsafe { svd_out(a, lda, m, n, s, ut, vtt, kind, kind, 4) }
}

/// Computes the SVD of the m×n array `a` and writes s, U and VT to their targets.
///
/// # Safety
/// `a` is a readable m×n array (`lda ≥ m`), `s` holds min(m, n) entries, each target is a
/// writable array of the given shape (possibly `a` itself, written only after the SVD).
#[allow(clippy::too_many_arguments)]
unsafe fn svd_out(
    a: *mut f64,
    lda: usize,
    m: usize,
    n: usize,
    s: *mut f64,
    ut: Option<(*mut f64, usize, usize, usize)>,
    vtt: Option<(*mut f64, usize, usize, usize)>,
    uk: Vecs,
    vk: Vecs,
    a_pos: i32,
) -> i32 {
    // `a_pos` is the 1-based position of A in the caller's argument list.
    let result = {
        // SAFETY: A is readable; this view is dropped before any target is written.
        let av = unsafe { mat_ref(a, m, n, lda) };
        if !all_finite(av, false) {
            return -a_pos;
        }
        svd_sorted(av, uk, vk)
    };
    let (sv, um, vm) = match result {
        Ok(r) => r,
        Err(code) => return code,
    };
    for (i, &x) in sv.iter().enumerate() {
        // SAFETY: s holds min(m, n) entries.
        unsafe { *s.add(i) = x };
    }
    if let (Some((p, ld, r, c)), Some(um)) = (ut, um.as_ref()) {
        // SAFETY: writable target of shape r×c with ld ≥ r.
        unsafe { put(p, ld, um.as_ref().submatrix(0, 0, r, c)) };
    }
    if let (Some((p, ld, r, c)), Some(vm)) = (vtt, vm.as_ref()) {
        // VT = Vᵀ: row t of VT is column t of V.
        // SAFETY: writable target of shape r×c with ld ≥ r.
        unsafe { put(p, ld, vm.as_ref().transpose().submatrix(0, 0, r, c)) };
    }
    0
}

/// Singular value decomposition, QR-iteration interface.
///
/// Reference LAPACK DGESVD: A (m×n, `lda ≥ max(1, m)`) = U·diag(s)·VT with s descending.
/// `jobu` = A: full U (m×m, `ldu`); S: first min(m, n) columns of U; O: those columns written
/// over A; N: no U. `jobvt` likewise for VT (n×n, or the first min(m, n) rows, `ldvt`); `jobu`
/// and `jobvt` are not both O. `lwork = -1` is a workspace query answered with 1 in `work[0]`.
/// `info`: 0, `-i` for an illegal argument i (−5 for a non-finite entry of A), or 1 if faer's
/// iteration did not converge. A is not modified except for an O job.
///
/// # Safety
/// Pointers valid as LAPACK requires for these arguments; outputs do not overlap A (except an
/// O target, which is A itself).
#[no_mangle]
pub unsafe extern "C" fn dgesvd_(
    jobu: *const c_char,
    jobvt: *const c_char,
    m: *const i32,
    n: *const i32,
    a: *mut f64,
    lda: *const i32,
    s: *mut f64,
    u: *mut f64,
    ldu: *const i32,
    vt: *mut f64,
    ldvt: *const i32,
    work: *mut f64,
    lwork: *const i32,
    info: *mut i32,
) {
    // SAFETY: forwarded caller contract.
    let code = guard_info(|| unsafe {
        gesvd(jobu, jobvt, m, n, a, lda, s, u, ldu, vt, ldvt, work, lwork)
    });
    // SAFETY: `info` is null or writable.
    unsafe { write(info, code) };
}

#[allow(clippy::too_many_arguments)]
unsafe fn gesvd(
    jobu: *const c_char,
    jobvt: *const c_char,
    m: *const i32,
    n: *const i32,
    a: *mut f64,
    lda: *const i32,
    s: *mut f64,
    u: *mut f64,
    ldu: *const i32,
    vt: *mut f64,
    ldvt: *const i32,
    work: *mut f64,
    lwork: *const i32,
) -> i32 {
    // SAFETY (all reads): scalar pointers are null or readable by the caller's contract.
    let ju = unsafe { read_char(jobu) };
    if !matches!(ju, Some(b'A' | b'S' | b'O' | b'N')) {
        return -1;
    }
    let jv = unsafe { read_char(jobvt) };
    if !matches!(jv, Some(b'A' | b'S' | b'O' | b'N')) || (ju == Some(b'O') && jv == Some(b'O')) {
        return -2;
    }
    let m = match unsafe { read(m) } {
        Some(v) if v >= 0 => v,
        _ => return -3,
    };
    let n = match unsafe { read(n) } {
        Some(v) if v >= 0 => v,
        _ => return -4,
    };
    let k = m.min(n);
    let lda = match unsafe { read(lda) } {
        Some(v) if v >= m.max(1) => v,
        _ => return -6,
    };
    let ldu = match unsafe { read(ldu) } {
        Some(v) if v >= 1 && !(matches!(ju, Some(b'A' | b'S')) && v < m) => v,
        _ => return -9,
    };
    let ldvt = match unsafe { read(ldvt) } {
        Some(v) if v >= 1 && !((jv == Some(b'A') && v < n) || (jv == Some(b'S') && v < k)) => v,
        _ => return -11,
    };
    // SAFETY: pointers as the caller's LAPACK contract states.
    match unsafe { workspace_query(lwork, work, 13, 12) } {
        Err(info) => return info,
        Ok(true) => return 0,
        Ok(false) => {}
    }
    let (m, n, k, lda, ldu, ldvt) = (dim(m), dim(n), dim(k), dim(lda), dim(ldu), dim(ldvt));
    if m == 0 || n == 0 {
        return 0;
    }
    if a.is_null() {
        return -5;
    }
    if s.is_null() {
        return -7;
    }
    let (ut, uk) = match ju {
        Some(b'A') => (Some((u, ldu, m, m)), Vecs::Full),
        Some(b'S') => (Some((u, ldu, m, k)), Vecs::Thin),
        Some(b'O') => (Some((a, lda, m, k)), Vecs::Thin),
        _ => (None, Vecs::Skip),
    };
    let (vtt, vk) = match jv {
        Some(b'A') => (Some((vt, ldvt, n, n)), Vecs::Full),
        Some(b'S') => (Some((vt, ldvt, k, n)), Vecs::Thin),
        Some(b'O') => (Some((a, lda, k, n)), Vecs::Thin),
        _ => (None, Vecs::Skip),
    };
    if let Some((p, _, r, c)) = ut {
        if !usable(p, r, c) {
            return -8;
        }
    }
    if let Some((p, _, r, c)) = vtt {
        if !usable(p, r, c) {
            return -10;
        }
    }
    // SAFETY: pointers and shapes as checked; see `svd_out`.
    unsafe { svd_out(a, lda, m, n, s, ut, vtt, uk, vk, 5) }
}
