//! Differential tests of `dpotrf_`, `dpotrs_`, `dsyevr_`, `dgesdd_`, `dgesvd_` against textbook
//! references written in `common` (Cholesky, substitution, cyclic Jacobi).
//!
//! Tolerances are backward-error style, c·n·ε·‖A‖ with c ≈ 450 (written 1e-13·n·‖A‖), the
//! normwise bounds of the LAPACK Users' Guide §4 (Cholesky, symmetric eigenproblem, SVD) with a
//! generous constant; ‖A‖ is the Frobenius norm, an upper bound on the 2-norm.

use crate::common::*;

fn frob(a: &ColMat) -> f64 {
    let mut s = 0.0;
    for j in 0..a.cols {
        for i in 0..a.rows {
            s += a.get(i, j).powi(2);
        }
    }
    s.sqrt()
}

fn in_tri(upper: bool, i: usize, j: usize) -> bool {
    if upper {
        i <= j
    } else {
        i >= j
    }
}

/// Poisons the strict triangle that `uplo` does not reference.
fn poison_other(a: &mut ColMat, upper: bool) {
    for j in 0..a.cols {
        for i in 0..a.rows {
            if !in_tri(upper, i, j) {
                a.set(i, j, poison());
            }
        }
    }
}

fn bits(a: &ColMat) -> Vec<u64> {
    a.data.iter().map(|x| x.to_bits()).collect()
}

/// The factor as a lower-triangular L (A = L·Lᵀ) from the referenced triangle of `a`.
fn factor_as_l(a: &ColMat, upper: bool) -> ColMat {
    let n = a.rows;
    ColMat::from_fn(n, n, n, |i, j| {
        if i < j {
            0.0
        } else if upper {
            a.get(j, i)
        } else {
            a.get(i, j)
        }
    })
}

/// Runs `f` with the small-order kernels on, then off: the crate's two paths for n ≤ 16.
fn both_kernels(f: fn()) {
    for on in [true, false] {
        s2c_lapack_faer::set_small_kernels(on);
        f();
    }
    s2c_lapack_faer::set_small_kernels(true);
}

// ---------------------------------------------------------------- potrf / potrs

#[test]
fn potrf_factors_and_leaves_other_triangle_bit_identical() {
    both_kernels(potrf_factors_and_leaves_other_triangle_bit_identical_on_this_path);
}

fn potrf_factors_and_leaves_other_triangle_bit_identical_on_this_path() {
    let mut seed = 10;
    for uplo in [b'U', b'L'] {
        let upper = uplo == b'U';
        for n in [1, 2, 3, 4, 7, 16, 17, 33] {
            for pad in [0, 3] {
                seed += 1;
                let full = random_spd(n, n + pad, &mut rng(seed));
                let mut a = full.clone();
                poison_other(&mut a, upper);
                let info = dpotrf(uplo, n as i32, &mut a.data, a.ld as i32);
                assert_eq!(info, 0, "uplo {uplo} n {n}");
                let l = factor_as_l(&a, upper);
                let lt = l.transpose();
                let tol = 1e-13 * n as f64 * frob(&full);
                assert!(max_diff(&matmul(&l, &lt), &full) <= tol, "residual n {n}");
                for i in 0..n {
                    assert!(l.get(i, i) > 0.0);
                }
                // Cholesky is unique with positive diagonal: compare with the textbook one;
                // cond(A) ≤ n + 1 here, so forward error ≲ cond·backward error.
                let lref = ref_cholesky(&full).unwrap();
                assert!(max_diff(&l, &lref) <= 1e-13 * (n as f64).powi(2) * frob(&full).sqrt());
                for j in 0..n {
                    for i in 0..n {
                        if !in_tri(upper, i, j) {
                            assert_eq!(a.get(i, j).to_bits(), POISON_BITS, "other triangle");
                        }
                    }
                }
                assert!(a.padding_intact());
            }
        }
    }
}

#[test]
fn potrf_reports_order_of_first_non_positive_leading_minor() {
    both_kernels(potrf_reports_order_of_first_non_positive_leading_minor_on_this_path);
}

fn potrf_reports_order_of_first_non_positive_leading_minor_on_this_path() {
    let mut seed = 50;
    for uplo in [b'U', b'L'] {
        for n in [1usize, 4, 9, 40] {
            for p in [0, n / 2, n - 1] {
                seed += 1;
                // SPD except a_pp = -1: leading minors of order ≤ p are positive definite, the
                // one of order p+1 has Schur complement -1 - sᵀS⁻¹s < 0.
                let mut a = random_spd(n, n, &mut rng(seed));
                a.set(p, p, -1.0);
                let before = bits(&a);
                let info = dpotrf(uplo, n as i32, &mut a.data, a.ld as i32);
                assert_eq!(info, p as i32 + 1, "uplo {uplo} n {n} p {p}");
                assert_eq!(bits(&a), before, "documented: A unchanged on failure");
                // NaN pivot is reported the same way (LAPACK checks DISNAN on the pivot).
                let mut a = random_spd(n, n, &mut rng(seed));
                a.set(p, p, f64::NAN);
                assert_eq!(
                    dpotrf(uplo, n as i32, &mut a.data, a.ld as i32),
                    p as i32 + 1
                );
            }
        }
    }
    let mut zero = vec![0.0; 25];
    assert_eq!(dpotrf(b'L', 5, &mut zero, 5), 1);
}

#[test]
fn potrs_matches_reference_solve() {
    let mut seed = 200;
    for uplo in [b'U', b'L'] {
        let upper = uplo == b'U';
        for n in [1, 2, 5, 12, 30] {
            for nrhs in [1, 3] {
                for pad in [0, 2] {
                    seed += 1;
                    let mut r = rng(seed);
                    let full = random_spd(n, n + pad, &mut r);
                    let xt = ColMat::random(n, nrhs, n, &mut r);
                    let b0c = matmul(&full, &xt);
                    let b0 = ColMat::from_fn(n, nrhs, n + pad, |i, j| b0c.get(i, j));
                    let mut f = full.clone();
                    poison_other(&mut f, upper);
                    assert_eq!(dpotrf(uplo, n as i32, &mut f.data, f.ld as i32), 0);
                    let fbits = bits(&f);
                    let mut x = b0.clone();
                    let info = dpotrs(
                        uplo,
                        n as i32,
                        nrhs as i32,
                        &f.data,
                        f.ld as i32,
                        &mut x.data,
                        x.ld as i32,
                    );
                    assert_eq!(info, 0);
                    // The poisoned triangle is NaN: any read of it would make x NaN.
                    assert_eq!(bits(&f), fbits, "A must not be written");
                    assert!(x.padding_intact());
                    let xr = ref_spd_solve(&full, &b0);
                    let xmax = xr.max_abs();
                    // cond(A) ≤ n + 1, so the two solutions agree to ~cond·n·ε.
                    assert!(max_diff(&x, &xr) <= 1e-13 * (n as f64).powi(2) * xmax);
                    let res = max_diff(&matmul(&full, &x), &b0);
                    assert!(
                        res <= 1e-13 * n as f64 * frob(&full) * xmax,
                        "residual {res}"
                    );
                }
            }
        }
    }
}

// ---------------------------------------------------------------- syevr

struct Eig {
    w: Vec<f64>,
    z: ColMat,
    isuppz: Vec<i32>,
    m: usize,
}

/// Clarabel-style call: workspace query with lwork = liwork = -1, resize, then the real call.
#[allow(clippy::too_many_arguments)]
fn syevr(
    jobz: u8,
    range: u8,
    uplo: u8,
    a: &mut ColMat,
    vl: f64,
    vu: f64,
    il: i32,
    iu: i32,
    ldz_pad: usize,
) -> Eig {
    let n = a.rows;
    let mut w = vec![f64::NAN; n.max(1)];
    let mut z = if jobz == b'V' {
        ColMat::filled(n, n, n.max(1) + ldz_pad, poison())
    } else {
        ColMat::filled(1, 1, 1, poison()) // clarabel's placeholder: one element, ldz = n
    };
    let ldz = if jobz == b'V' {
        z.ld as i32
    } else {
        n.max(1) as i32
    };
    let mut isuppz = vec![0; 2 * n.max(1)];
    let (mut work, mut iwork) = (vec![0.0; 1], vec![0; 1]);
    let lda = a.ld as i32;
    let q = dsyevr(
        jobz,
        range,
        uplo,
        n as i32,
        &mut a.data,
        lda,
        vl,
        vu,
        il,
        iu,
        &mut w,
        &mut z.data,
        ldz,
        &mut isuppz,
        &mut work,
        -1,
        &mut iwork,
        -1,
    );
    assert_eq!(q.info, 0, "workspace query");
    let (lwork, liwork) = (work[0] as i32, iwork[0]);
    assert!(lwork >= 1 && liwork >= 1);
    work.resize(lwork as usize, 0.0);
    iwork.resize(liwork as usize, 0);
    let r = dsyevr(
        jobz,
        range,
        uplo,
        n as i32,
        &mut a.data,
        lda,
        vl,
        vu,
        il,
        iu,
        &mut w,
        &mut z.data,
        ldz,
        &mut isuppz,
        &mut work,
        lwork,
        &mut iwork,
        liwork,
    );
    assert_eq!(r.info, 0, "syevr info");
    Eig {
        w,
        z,
        isuppz,
        m: r.m as usize,
    }
}

/// Residual ‖A·z_j − w_j·z_j‖ and orthonormality of the first m columns of z.
fn check_eigenpairs(full: &ColMat, e: &Eig) {
    let n = full.rows;
    let tol = 1e-13 * n as f64 * frob(full).max(1.0);
    for t in 0..e.m {
        let mut res: f64 = 0.0;
        for i in 0..n {
            let az: f64 = (0..n).map(|p| full.get(i, p) * e.z.get(p, t)).sum();
            res = res.max((az - e.w[t] * e.z.get(i, t)).abs());
        }
        assert!(res <= tol, "eigenpair {t}: residual {res} > {tol}");
        for s in 0..e.m {
            let dot: f64 = (0..n).map(|p| e.z.get(p, t) * e.z.get(p, s)).sum();
            let target = if s == t { 1.0 } else { 0.0 };
            assert!(
                (dot - target).abs() <= 1e-13 * n as f64,
                "ZᵀZ ({t},{s}) = {dot}"
            );
        }
        let (first, last) = (e.isuppz[2 * t], e.isuppz[2 * t + 1]);
        assert!(
            1 <= first && first <= last && last <= n as i32,
            "isuppz {first} {last}"
        );
    }
    assert!(e.z.padding_intact());
}

#[test]
fn syevr_all_eigenpairs_match_jacobi() {
    let mut seed = 300;
    for uplo in [b'U', b'L'] {
        let upper = uplo == b'U';
        for n in [1, 2, 4, 9, 20] {
            for pad in [0, 2] {
                seed += 1;
                let full = random_sym(n, n + pad, &mut rng(seed));
                let mut a = full.clone();
                poison_other(&mut a, upper);
                let before = bits(&a);
                let e = syevr(b'V', b'A', uplo, &mut a, 0.0, 0.0, 0, 0, pad);
                assert_eq!(bits(&a), before, "A (both triangles) unchanged");
                assert_eq!(e.m, n);
                assert!(e.w[..n].windows(2).all(|p| p[0] <= p[1]), "ascending");
                check_eigenpairs(&full, &e);
                let jac = jacobi_eigenvalues(&full);
                let tol = 1e-13 * n as f64 * frob(&full);
                for (x, y) in e.w.iter().zip(&jac) {
                    assert!((x - y).abs() <= tol, "eigenvalue {x} vs Jacobi {y}");
                }
                // jobz = N (clarabel's eigvals path): same values, z untouched.
                let en = syevr(b'N', b'A', uplo, &mut a, 0.0, 0.0, 0, 0, 0);
                assert_eq!(en.m, n);
                for (x, y) in en.w.iter().zip(&e.w) {
                    assert!((x - y).abs() <= tol);
                }
                assert_eq!(
                    en.z.data[0].to_bits(),
                    POISON_BITS,
                    "z referenced for jobz = N"
                );
            }
        }
    }
}

/// Scales every entry of `a` by `s`.
fn scaled(a: &ColMat, s: f64) -> ColMat {
    ColMat::from_fn(a.rows, a.cols, a.ld, |i, j| s * a.get(i, j))
}

#[test]
fn syevr_eigenvalues_only_all_orders_scales_and_ranges() {
    both_kernels(syevr_eigenvalues_only_all_orders_scales_and_ranges_on_this_path);
}

fn syevr_eigenvalues_only_all_orders_scales_and_ranges_on_this_path() {
    // jobz = N runs plain loops (tridiagonalisation + QL) up to n = 16 and faer above, so
    // orders 1..=19 cover both, against cyclic Jacobi with the backward-error tolerance of
    // the module docs. Scales 1e±150 check that squares neither overflow nor underflow.
    let mut seed = 5000;
    for n in 1..=19 {
        for s in [1.0, 1e-150, 1e150] {
            for uplo in [b'U', b'L'] {
                seed += 1;
                let full = scaled(&random_sym(n, n + 1, &mut rng(seed)), s);
                let mut a = full.clone();
                poison_other(&mut a, uplo == b'U');
                let before = bits(&a);
                let e = syevr(b'N', b'A', uplo, &mut a, 0.0, 0.0, 0, 0, 0);
                assert_eq!(bits(&a), before, "A unchanged");
                assert_eq!(e.m, n);
                assert!(e.w[..n].windows(2).all(|p| p[0] <= p[1]), "ascending");
                let jac = jacobi_eigenvalues(&full);
                let tol = 1e-13 * n as f64 * frob(&full);
                for (x, y) in e.w.iter().zip(&jac) {
                    assert!((x - y).abs() <= tol, "n {n} scale {s}: {x} vs Jacobi {y}");
                }
                // Index and value ranges select from the same sorted values.
                let (il, iu) = (1 + n as i32 / 3, n as i32);
                let ei = syevr(b'N', b'I', uplo, &mut a, 0.0, 0.0, il, iu, 0);
                assert_eq!(ei.m as i32, iu - il + 1);
                for t in 0..ei.m {
                    assert!((ei.w[t] - e.w[il as usize - 1 + t]).abs() <= tol);
                }
                if n >= 3 {
                    let vl = 0.5 * (e.w[0] + e.w[1]);
                    let vu = 0.5 * (e.w[n - 2] + e.w[n - 1]);
                    let ev = syevr(b'N', b'V', uplo, &mut a, vl, vu, 0, 0, 0);
                    assert_eq!(ev.m, n - 2, "(vl, vu] excludes the extreme eigenvalues");
                    for t in 0..ev.m {
                        assert!((ev.w[t] - e.w[1 + t]).abs() <= tol);
                    }
                }
            }
        }
    }
}

#[test]
fn syevr_eigenvalues_only_structured_cases() {
    both_kernels(syevr_eigenvalues_only_structured_cases_on_this_path);
}

fn syevr_eigenvalues_only_structured_cases_on_this_path() {
    // Zero, diagonal (already tridiagonal, no reflector), a graded matrix and repeated
    // eigenvalues: analytic values or Jacobi, same tolerance as above.
    for n in [4, 9, 16] {
        let mut zero = ColMat::filled(n, n, n, 0.0);
        let e = syevr(b'N', b'A', b'L', &mut zero, 0.0, 0.0, 0, 0, 0);
        assert!(e.w[..n].iter().all(|&x| x == 0.0));
        let mut diag = ColMat::from_fn(n, n, n, |i, j| if i == j { (n - i) as f64 } else { 0.0 });
        let e = syevr(b'N', b'A', b'U', &mut diag, 0.0, 0.0, 0, 0, 0);
        for (t, &x) in e.w[..n].iter().enumerate() {
            approx::assert_abs_diff_eq!(x, (t + 1) as f64, epsilon = 1e-13 * n as f64);
        }
        let graded = ColMat::from_fn(n, n, n, |i, j| 10f64.powi(-((i + j) as i32)));
        let mut a = graded.clone();
        let e = syevr(b'N', b'A', b'L', &mut a, 0.0, 0.0, 0, 0, 0);
        let jac = jacobi_eigenvalues(&graded);
        let tol = 1e-13 * n as f64 * frob(&graded);
        for (x, y) in e.w.iter().zip(&jac) {
            assert!((x - y).abs() <= tol, "graded: {x} vs {y}");
        }
    }
    let n = 6;
    let d = [1.0, 1.0, 1.0, 2.0, 2.0, 3.0];
    let mut a = reflected_diagonal(&d);
    let e = syevr(b'N', b'A', b'L', &mut a, 0.0, 0.0, 0, 0, 0);
    for (x, y) in e.w.iter().zip(d) {
        approx::assert_abs_diff_eq!(*x, y, epsilon = 1e-13 * n as f64 * 4.0);
    }
}

/// `H diag(d) H` for the symmetric orthogonal reflector `H = I − 2vvᵀ/vᵀv`,
/// `v = (1, 2, …, n)`: a full matrix with the eigenvalues `d`.
fn reflected_diagonal(d: &[f64]) -> ColMat {
    let n = d.len();
    let v: Vec<f64> = (0..n).map(|i| 1.0 + i as f64).collect();
    let vv: f64 = v.iter().map(|x| x * x).sum();
    let h = ColMat::from_fn(n, n, n, |i, j| {
        f64::from(u8::from(i == j)) - 2.0 * v[i] * v[j] / vv
    });
    let dm = ColMat::from_fn(n, n, n, |i, j| if i == j { d[i] } else { 0.0 });
    matmul(&matmul(&h, &dm), &h)
}

#[test]
fn syevr_repeated_eigenvalues() {
    both_kernels(syevr_repeated_eigenvalues_on_this_path);
}

fn syevr_repeated_eigenvalues_on_this_path() {
    // diag(1, 1, 1, 2, 2, 3) rotated by a symmetric orthogonal reflector H = I − 2vvᵀ/vᵀv.
    let n = 6;
    let d = [1.0, 1.0, 1.0, 2.0, 2.0, 3.0];
    let full = reflected_diagonal(&d);
    let mut a = full.clone();
    let e = syevr(b'V', b'A', b'L', &mut a, 0.0, 0.0, 0, 0, 0);
    assert_eq!(e.m, n);
    for (x, y) in e.w.iter().zip(d) {
        approx::assert_abs_diff_eq!(*x, y, epsilon = 1e-13 * n as f64 * 4.0);
    }
    check_eigenpairs(&full, &e);
}

#[test]
fn syevr_index_and_value_ranges() {
    let n = 12;
    let full = random_sym(n, n, &mut rng(77));
    let mut a = full.clone();
    let all = syevr(b'V', b'A', b'U', &mut a, 0.0, 0.0, 0, 0, 0);
    let tol = 1e-13 * n as f64 * frob(&full);
    for (il, iu) in [(1, 1), (3, 7), (n as i32, n as i32), (1, n as i32)] {
        let e = syevr(b'V', b'I', b'U', &mut a, 0.0, 0.0, il, iu, 1);
        assert_eq!(e.m as i32, iu - il + 1);
        for t in 0..e.m {
            assert!((e.w[t] - all.w[il as usize - 1 + t]).abs() <= tol);
        }
        check_eigenpairs(&full, &e);
    }
    // (vl, vu] between eigenvalues 2|3 and 8|9 (0-based) selects indices 3..=8.
    let vl = 0.5 * (all.w[2] + all.w[3]);
    let vu = 0.5 * (all.w[8] + all.w[9]);
    let e = syevr(b'V', b'V', b'L', &mut a, vl, vu, 0, 0, 0);
    assert_eq!(e.m, 6);
    for t in 0..6 {
        assert!((e.w[t] - all.w[3 + t]).abs() <= tol);
    }
    check_eigenpairs(&full, &e);
}

#[test]
fn syevr_identity_and_single_element() {
    both_kernels(syevr_identity_and_single_element_on_this_path);
}

fn syevr_identity_and_single_element_on_this_path() {
    let mut a = ColMat::from_fn(5, 5, 5, |i, j| f64::from(u8::from(i == j)));
    let e = syevr(b'V', b'A', b'U', &mut a, 0.0, 0.0, 0, 0, 0);
    assert!(e.w.iter().all(|&x| (x - 1.0).abs() <= 1e-15));
    check_eigenpairs(&a.clone(), &e);
    let mut one = ColMat::from_fn(1, 1, 3, |_, _| -4.25);
    let e = syevr(b'V', b'A', b'L', &mut one, 0.0, 0.0, 0, 0, 0);
    approx::assert_abs_diff_eq!(e.w[0], -4.25);
    approx::assert_abs_diff_eq!(e.z.get(0, 0).abs(), 1.0);
}

// ---------------------------------------------------------------- gesdd / gesvd

/// Checks U·diag(s)·VT = A (first k columns/rows), orthonormal columns of U and rows of VT,
/// s descending and non-negative, and s² against Jacobi eigenvalues of the smaller Gram matrix.
fn check_svd(a0: &ColMat, s: &[f64], u: Option<&ColMat>, vt: Option<&ColMat>) {
    let (m, n) = (a0.rows, a0.cols);
    let k = m.min(n);
    let big = m.max(n) as f64;
    let an = frob(a0);
    assert!(s[..k].windows(2).all(|p| p[0] >= p[1]), "descending: {s:?}");
    assert!(s[..k].iter().all(|&x| x >= 0.0));
    let gram = if m <= n {
        matmul(a0, &a0.transpose())
    } else {
        matmul(&a0.transpose(), a0)
    };
    let mut jac = jacobi_eigenvalues(&gram);
    jac.reverse();
    for (x, l) in s.iter().zip(&jac) {
        assert!(
            (x * x - l).abs() <= 1e-13 * big * an * an,
            "s² {} vs λ {l}",
            x * x
        );
    }
    let orth = |q: &ColMat, cols: bool| {
        let cnt = if cols { q.cols } else { q.rows };
        for p in 0..cnt {
            for r in 0..cnt {
                let d: f64 = if cols {
                    (0..q.rows).map(|i| q.get(i, p) * q.get(i, r)).sum()
                } else {
                    (0..q.cols).map(|i| q.get(p, i) * q.get(r, i)).sum()
                };
                let target = if p == r { 1.0 } else { 0.0 };
                assert!((d - target).abs() <= 1e-13 * big, "orthonormality {d}");
            }
        }
    };
    if let Some(u) = u {
        assert_eq!(u.rows, m);
        orth(u, true);
    }
    if let Some(vt) = vt {
        assert_eq!(vt.cols, n);
        orth(vt, false);
    }
    if let (Some(u), Some(vt)) = (u, vt) {
        let rec = ColMat::from_fn(m, n, m, |i, j| {
            (0..k).map(|t| u.get(i, t) * s[t] * vt.get(t, j)).sum()
        });
        let res = max_diff(&rec, a0);
        assert!(res <= 1e-13 * big * an, "U Σ Vᵀ residual {res}");
    }
}

const SHAPES: [(usize, usize); 9] = [
    (1, 1),
    (1, 4),
    (4, 1),
    (5, 3),
    (3, 5),
    (8, 8),
    (12, 7),
    (7, 12),
    (20, 20),
];

/// Workspace query then call, as clarabel does.
#[allow(clippy::too_many_arguments)]
fn gesdd(jobz: u8, a: &mut ColMat, s: &mut [f64], u: &mut ColMat, vt: &mut ColMat) -> i32 {
    let (m, n) = (a.rows as i32, a.cols as i32);
    let mut work = vec![0.0; 1];
    let mut iwork = vec![0; 8 * a.rows.min(a.cols)];
    let (lda, ldu, ldvt) = (a.ld as i32, u.ld as i32, vt.ld as i32);
    let q = dgesdd(
        jobz,
        m,
        n,
        &mut a.data,
        lda,
        s,
        &mut u.data,
        ldu,
        &mut vt.data,
        ldvt,
        &mut work,
        -1,
        &mut iwork,
    );
    assert_eq!(q, 0);
    let lwork = work[0] as i32;
    assert!(lwork >= 1);
    work.resize(lwork as usize, 0.0);
    dgesdd(
        jobz,
        m,
        n,
        &mut a.data,
        lda,
        s,
        &mut u.data,
        ldu,
        &mut vt.data,
        ldvt,
        &mut work,
        lwork,
        &mut iwork,
    )
}

#[test]
fn gesdd_all_jobs_match_references() {
    let mut seed = 400;
    for (m, n) in SHAPES {
        let k = m.min(n);
        for pad in [0, 2] {
            seed += 1;
            let a0 = ColMat::random(m, n, m + pad, &mut rng(seed));
            let before = bits(&a0);
            // S: thin factors (clarabel's call).
            let mut a = a0.clone();
            let mut s = vec![f64::NAN; k];
            let mut u = ColMat::filled(m, k, m + pad, poison());
            let mut vt = ColMat::filled(k, n, k + pad, poison());
            assert_eq!(gesdd(b'S', &mut a, &mut s, &mut u, &mut vt), 0);
            assert_eq!(bits(&a), before, "A unchanged for jobz = S");
            assert!(u.padding_intact() && vt.padding_intact());
            check_svd(&a0, &s, Some(&u), Some(&vt));
            // A: full factors.
            let mut a = a0.clone();
            let mut sa = vec![f64::NAN; k];
            let mut uf = ColMat::filled(m, m, m + pad, poison());
            let mut vf = ColMat::filled(n, n, n + pad, poison());
            assert_eq!(gesdd(b'A', &mut a, &mut sa, &mut uf, &mut vf), 0);
            check_svd(&a0, &sa, Some(&uf), Some(&vf));
            // N: values only, equal to the S run.
            let mut a = a0.clone();
            let mut sn = vec![f64::NAN; k];
            let (mut du, mut dv) = (
                ColMat::filled(1, 1, 1, poison()),
                ColMat::filled(1, 1, 1, poison()),
            );
            assert_eq!(gesdd(b'N', &mut a, &mut sn, &mut du, &mut dv), 0);
            for (x, y) in sn.iter().zip(&s) {
                assert!((x - y).abs() <= 1e-13 * m.max(n) as f64 * frob(&a0));
            }
            assert_eq!(du.data[0].to_bits(), POISON_BITS);
            // O: U over A when m ≥ n, VT over A otherwise.
            let mut a = a0.clone();
            let mut so = vec![f64::NAN; k];
            if m >= n {
                let mut vto = ColMat::filled(n, n, n + pad, poison());
                assert_eq!(gesdd(b'O', &mut a, &mut so, &mut du, &mut vto), 0);
                let uo = ColMat::from_fn(m, k, m, |i, j| a.get(i, j));
                check_svd(&a0, &so, Some(&uo), Some(&vto));
            } else {
                let mut uo = ColMat::filled(m, m, m + pad, poison());
                assert_eq!(gesdd(b'O', &mut a, &mut so, &mut uo, &mut dv), 0);
                let vto = ColMat::from_fn(k, n, k, |i, j| a.get(i, j));
                check_svd(&a0, &so, Some(&uo), Some(&vto));
            }
        }
    }
}

#[test]
fn gesdd_rank_deficient() {
    // Rank-2 5×4 matrix x·yᵀ + p·qᵀ: two zero singular values.
    let (x, y) = ([1.0, -2.0, 0.5, 3.0, 1.5], [2.0, 1.0, -1.0, 0.5]);
    let (p, q) = ([0.0, 1.0, 1.0, -1.0, 2.0], [1.0, 0.0, 3.0, -2.0]);
    let a0 = ColMat::from_fn(5, 4, 5, |i, j| x[i] * y[j] + p[i] * q[j]);
    let mut a = a0.clone();
    let mut s = vec![0.0; 4];
    let mut u = ColMat::filled(5, 4, 5, 0.0);
    let mut vt = ColMat::filled(4, 4, 4, 0.0);
    assert_eq!(gesdd(b'S', &mut a, &mut s, &mut u, &mut vt), 0);
    check_svd(&a0, &s, Some(&u), Some(&vt));
    assert!(s[2].abs() <= 1e-13 * 5.0 * frob(&a0) && s[3].abs() <= 1e-13 * 5.0 * frob(&a0));
}

#[test]
fn gesvd_all_job_combinations() {
    let jobs = [b'A', b'S', b'O', b'N'];
    let mut seed = 500;
    for (m, n) in [(5, 3), (3, 5), (4, 4), (1, 3), (6, 1)] {
        let k = m.min(n);
        for ju in jobs {
            for jv in jobs {
                if ju == b'O' && jv == b'O' {
                    continue;
                }
                seed += 1;
                let pad = (seed % 3) as usize;
                let a0 = ColMat::random(m, n, m + pad, &mut rng(seed));
                let mut a = a0.clone();
                let ucols = if ju == b'A' { m } else { k };
                let vrows = if jv == b'A' { n } else { k };
                let mut u = ColMat::filled(m, ucols, m + pad, poison());
                let mut vt = ColMat::filled(vrows, n, vrows + pad, poison());
                let mut s = vec![f64::NAN; k];
                let mut work = vec![0.0; 1];
                let (lda, ldu, ldvt) = (a.ld as i32, u.ld as i32, vt.ld as i32);
                let (mi, ni) = (m as i32, n as i32);
                let q = dgesvd(
                    ju,
                    jv,
                    mi,
                    ni,
                    &mut a.data,
                    lda,
                    &mut s,
                    &mut u.data,
                    ldu,
                    &mut vt.data,
                    ldvt,
                    &mut work,
                    -1,
                );
                assert_eq!(q, 0);
                let lwork = work[0] as i32;
                work.resize(lwork as usize, 0.0);
                let info = dgesvd(
                    ju,
                    jv,
                    mi,
                    ni,
                    &mut a.data,
                    lda,
                    &mut s,
                    &mut u.data,
                    ldu,
                    &mut vt.data,
                    ldvt,
                    &mut work,
                    lwork,
                );
                assert_eq!(info, 0, "jobu {ju} jobvt {jv}");
                let uo = match ju {
                    b'A' | b'S' => Some(u.clone()),
                    b'O' => Some(ColMat::from_fn(m, k, m, |i, j| a.get(i, j))),
                    _ => None,
                };
                let vo = match jv {
                    b'A' | b'S' => Some(vt.clone()),
                    b'O' => Some(ColMat::from_fn(k, n, k, |i, j| a.get(i, j))),
                    _ => None,
                };
                check_svd(&a0, &s, uo.as_ref(), vo.as_ref());
                if ju == b'N' {
                    assert!(
                        u.data.iter().all(|x| x.to_bits() == POISON_BITS),
                        "U written for N"
                    );
                }
                if ju != b'O' && jv != b'O' {
                    assert_eq!(bits(&a), bits(&a0), "A unchanged without an O job");
                }
            }
        }
    }
}

// ---------------------------------------------------------------- illegal arguments

#[test]
fn potrf_potrs_illegal_arguments() {
    let mut a = vec![1.0; 16];
    let mut b = vec![1.0; 16];
    assert_eq!(dpotrf(b'X', 3, &mut a, 3), -1);
    assert_eq!(dpotrf(b'L', -1, &mut a, 3), -2);
    assert_eq!(dpotrf(b'U', 3, &mut a, 2), -4);
    assert!(a.iter().all(|&x| x.to_bits() == 1f64.to_bits()));
    assert_eq!(dpotrs(b'?', 3, 1, &a, 3, &mut b, 3), -1);
    assert_eq!(dpotrs(b'L', -1, 1, &a, 3, &mut b, 3), -2);
    assert_eq!(dpotrs(b'L', 3, -1, &a, 3, &mut b, 3), -3);
    assert_eq!(dpotrs(b'L', 3, 1, &a, 2, &mut b, 3), -5);
    assert_eq!(dpotrs(b'L', 3, 1, &a, 3, &mut b, 2), -7);
    assert!(b.iter().all(|&x| x.to_bits() == 1f64.to_bits()));
    // n = 0 is legal and does nothing.
    assert_eq!(dpotrf(b'L', 0, &mut a, 1), 0);
    assert_eq!(dpotrs(b'L', 0, 1, &a, 1, &mut b, 1), 0);
}

#[test]
fn syevr_illegal_arguments() {
    let n = 3;
    let call = |jobz: u8,
                range: u8,
                uplo: u8,
                n: i32,
                lda: i32,
                vl: f64,
                vu: f64,
                il: i32,
                iu: i32,
                ldz: i32,
                lwork: i32,
                liwork: i32| {
        let mut a = vec![1.0; 16];
        a[4] = 2.0;
        let (mut w, mut z, mut isuppz) = (vec![0.0; 4], vec![0.0; 16], vec![0; 8]);
        let (mut work, mut iwork) = (vec![0.0; 100], vec![0; 100]);
        dsyevr(
            jobz,
            range,
            uplo,
            n,
            &mut a,
            lda,
            vl,
            vu,
            il,
            iu,
            &mut w,
            &mut z,
            ldz,
            &mut isuppz,
            &mut work,
            lwork,
            &mut iwork,
            liwork,
        )
        .info
    };
    assert_eq!(
        call(b'X', b'A', b'U', n, 3, 0.0, 0.0, 0, 0, 3, 100, 100),
        -1
    );
    assert_eq!(
        call(b'V', b'X', b'U', n, 3, 0.0, 0.0, 0, 0, 3, 100, 100),
        -2
    );
    assert_eq!(
        call(b'V', b'A', b'X', n, 3, 0.0, 0.0, 0, 0, 3, 100, 100),
        -3
    );
    assert_eq!(
        call(b'V', b'A', b'U', -1, 3, 0.0, 0.0, 0, 0, 3, 100, 100),
        -4
    );
    assert_eq!(
        call(b'V', b'A', b'U', n, 2, 0.0, 0.0, 0, 0, 3, 100, 100),
        -6
    );
    assert_eq!(
        call(b'V', b'V', b'U', n, 3, 1.0, 1.0, 0, 0, 3, 100, 100),
        -8
    );
    assert_eq!(
        call(b'V', b'I', b'U', n, 3, 0.0, 0.0, 0, 2, 3, 100, 100),
        -9
    );
    assert_eq!(
        call(b'V', b'I', b'U', n, 3, 0.0, 0.0, 2, 4, 3, 100, 100),
        -10
    );
    assert_eq!(
        call(b'V', b'A', b'U', n, 3, 0.0, 0.0, 0, 0, 2, 100, 100),
        -15
    );
    assert_eq!(call(b'V', b'A', b'U', n, 3, 0.0, 0.0, 0, 0, 3, 0, 100), -18);
    assert_eq!(call(b'V', b'A', b'U', n, 3, 0.0, 0.0, 0, 0, 3, 100, 0), -20);
    // jobz = N allows ldz = 1.
    assert_eq!(call(b'N', b'A', b'U', n, 3, 0.0, 0.0, 0, 0, 1, 100, 100), 0);
    // Non-finite entry in the referenced triangle.
    let mut a = vec![1.0, 0.0, 0.0, f64::INFINITY];
    let (mut w, mut z, mut isuppz) = (vec![0.0; 2], vec![0.0; 4], vec![0; 4]);
    let (mut work, mut iwork) = (vec![0.0; 1], vec![0; 1]);
    let r = dsyevr(
        b'V',
        b'A',
        b'U',
        2,
        &mut a,
        2,
        0.0,
        0.0,
        0,
        0,
        &mut w,
        &mut z,
        2,
        &mut isuppz,
        &mut work,
        1,
        &mut iwork,
        1,
    );
    assert_eq!(r.info, -5);
}

#[test]
fn svd_illegal_arguments() {
    let run_sdd = |jobz: u8, m: i32, n: i32, lda: i32, ldu: i32, ldvt: i32, lwork: i32| {
        let mut a = vec![1.0; 64];
        let (mut s, mut u, mut vt) = (vec![0.0; 8], vec![0.0; 64], vec![0.0; 64]);
        let (mut work, mut iwork) = (vec![0.0; 8], vec![0; 64]);
        dgesdd(
            jobz, m, n, &mut a, lda, &mut s, &mut u, ldu, &mut vt, ldvt, &mut work, lwork,
            &mut iwork,
        )
    };
    assert_eq!(run_sdd(b'X', 4, 3, 4, 4, 3, 8), -1);
    assert_eq!(run_sdd(b'S', -1, 3, 4, 4, 3, 8), -2);
    assert_eq!(run_sdd(b'S', 4, -1, 4, 4, 3, 8), -3);
    assert_eq!(run_sdd(b'S', 4, 3, 3, 4, 3, 8), -5);
    assert_eq!(run_sdd(b'S', 4, 3, 4, 3, 3, 8), -8);
    assert_eq!(run_sdd(b'S', 4, 3, 4, 4, 2, 8), -10);
    assert_eq!(run_sdd(b'A', 3, 4, 3, 3, 3, 8), -10); // full VT needs ldvt ≥ n
    assert_eq!(run_sdd(b'S', 4, 3, 4, 4, 3, 0), -12);
    assert_eq!(run_sdd(b'N', 4, 3, 4, 1, 1, 8), 0);
    let mut a = vec![1.0, f64::NAN, 0.0, 1.0];
    let (mut s, mut u, mut vt, mut work, mut iwork) = (
        vec![0.0; 2],
        vec![0.0; 4],
        vec![0.0; 4],
        vec![0.0; 1],
        vec![0; 16],
    );
    assert_eq!(
        dgesdd(b'S', 2, 2, &mut a, 2, &mut s, &mut u, 2, &mut vt, 2, &mut work, 1, &mut iwork),
        -4
    );

    let run_svd = |ju: u8, jv: u8, m: i32, n: i32, lda: i32, ldu: i32, ldvt: i32, lwork: i32| {
        let mut a = vec![1.0; 64];
        let (mut s, mut u, mut vt, mut work) =
            (vec![0.0; 8], vec![0.0; 64], vec![0.0; 64], vec![0.0; 8]);
        dgesvd(
            ju, jv, m, n, &mut a, lda, &mut s, &mut u, ldu, &mut vt, ldvt, &mut work, lwork,
        )
    };
    assert_eq!(run_svd(b'X', b'S', 4, 3, 4, 4, 3, 8), -1);
    assert_eq!(run_svd(b'S', b'X', 4, 3, 4, 4, 3, 8), -2);
    assert_eq!(run_svd(b'O', b'O', 4, 3, 4, 4, 3, 8), -2);
    assert_eq!(run_svd(b'S', b'S', -1, 3, 4, 4, 3, 8), -3);
    assert_eq!(run_svd(b'S', b'S', 4, -1, 4, 4, 3, 8), -4);
    assert_eq!(run_svd(b'S', b'S', 4, 3, 3, 4, 3, 8), -6);
    assert_eq!(run_svd(b'S', b'S', 4, 3, 4, 3, 3, 8), -9);
    assert_eq!(run_svd(b'S', b'S', 4, 3, 4, 4, 2, 8), -11);
    assert_eq!(run_svd(b'S', b'S', 4, 3, 4, 4, 3, 0), -13);
    let mut a = vec![1.0, 0.0, f64::NEG_INFINITY, 1.0];
    let (mut s, mut u, mut vt, mut work) = (vec![0.0; 2], vec![0.0; 4], vec![0.0; 4], vec![0.0; 1]);
    assert_eq!(
        dgesvd(b'S', b'S', 2, 2, &mut a, 2, &mut s, &mut u, 2, &mut vt, 2, &mut work, 1),
        -5
    );
}

#[test]
fn null_pointers_are_illegal_arguments_not_crashes() {
    use core::ffi::c_char;
    use core::ptr::{null, null_mut};
    let (l, n, lda) = (b'L' as c_char, 3i32, 3i32);
    let mut info = 0;
    // SAFETY: the routines must check these pointers before dereferencing them.
    unsafe {
        s2c_lapack_faer::dpotrf_(&l, &n, null_mut(), &lda, &mut info);
        assert_eq!(info, -3);
        s2c_lapack_faer::dpotrf_(null(), &n, null_mut(), &lda, &mut info);
        assert_eq!(info, -1);
        let b = [1.0; 9];
        s2c_lapack_faer::dpotrs_(&l, &n, &n, b.as_ptr(), &lda, null_mut(), &lda, &mut info);
        assert_eq!(info, -6);
        // BLAS: a null C with work to do is an illegal argument; nothing happens.
        let (t, one, zero) = (b'N' as c_char, 1.0, 0.0);
        s2c_lapack_faer::dgemm_(
            &t,
            &t,
            &n,
            &n,
            &n,
            &one,
            b.as_ptr(),
            &lda,
            b.as_ptr(),
            &lda,
            &zero,
            null_mut(),
            &lda,
        );
        s2c_lapack_faer::dsyrk_(&l, &t, &n, &n, &one, null(), &lda, &zero, null_mut(), &lda);
    }
}

/// The SVD drivers' workspace argument, as LAPACK defines it: `lwork = −1` is a query
/// that writes a size into `work[0]` and leaves A untouched; `lwork = 0` is argument
/// 12 (dgesdd) or 13 (dgesvd) in error.
#[test]
fn svd_workspace_query_and_bad_lwork() {
    let (m, n) = (3, 2);
    let a0 = vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
    let mut a = a0.clone();
    let (mut s, mut u, mut vt) = (vec![0.0; 2], vec![0.0; 6], vec![0.0; 4]);
    let mut work = vec![f64::NAN; 1];
    let mut iwork = vec![0; 16];
    let info = dgesdd(
        b'S', m, n, &mut a, m, &mut s, &mut u, m, &mut vt, n, &mut work, -1, &mut iwork,
    );
    assert_eq!(info, 0);
    assert!(work[0] >= 1.0);
    assert_eq!(a, a0);
    let info = dgesdd(
        b'S', m, n, &mut a, m, &mut s, &mut u, m, &mut vt, n, &mut work, 0, &mut iwork,
    );
    assert_eq!(info, -12);
    let mut work = vec![f64::NAN; 1];
    let info = dgesvd(
        b'S', b'S', m, n, &mut a, m, &mut s, &mut u, m, &mut vt, n, &mut work, -1,
    );
    assert_eq!(info, 0);
    assert!(work[0] >= 1.0);
    assert_eq!(a, a0);
    let info = dgesvd(
        b'S', b'S', m, n, &mut a, m, &mut s, &mut u, m, &mut vt, n, &mut work, 0,
    );
    assert_eq!(info, -13);
}

#[test]
fn the_switch_selects_another_path() {
    // Same input on both paths: the eigenvalues agree to the backward-error tolerance of
    // the module docs, and their bits differ somewhere, so the switch is not ignored
    // (the two algorithms round differently; seed chosen once, deterministic).
    let full = random_sym(12, 12, &mut rng(77));
    let run = |on: bool| {
        s2c_lapack_faer::set_small_kernels(on);
        let mut a = full.clone();
        let e = syevr(b'N', b'A', b'L', &mut a, 0.0, 0.0, 0, 0, 0);
        s2c_lapack_faer::set_small_kernels(true);
        e.w[..12].to_vec()
    };
    let (small, faer) = (run(true), run(false));
    let tol = 1e-13 * 12.0 * frob(&full);
    assert!(small.iter().zip(&faer).all(|(x, y)| (x - y).abs() <= tol));
    assert!(
        small
            .iter()
            .zip(&faer)
            .any(|(x, y)| x.to_bits() != y.to_bits()),
        "both settings gave bit-identical eigenvalues: {small:?}"
    );
}
