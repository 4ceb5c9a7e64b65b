//! Differential tests of `dgemm_`, `dsyrk_`, `dsyr2k_` against naive triple loops.
//!
//! Tolerance: entrywise forward error bound of a length-k dot product, |ĉ − c| ≤ γ_{k+2}·(|α|·
//! Σ|a||b| + |β|·|c|) with γ_j ≈ j·ε (Higham, *Accuracy and Stability*, §3.1), times a safety
//! factor of 4; it grows with k as it must.

use crate::common::*;
use proptest::prelude::*;

const TRANS: [u8; 3] = [b'N', b'T', b'C'];
const SCALARS: [(f64, f64); 5] = [(1.0, 0.0), (-0.7, 1.0), (2.5, -0.5), (0.0, 0.3), (1.3, 0.0)];

fn op(x: &ColMat, t: u8) -> ColMat {
    if t == b'N' {
        x.clone()
    } else {
        x.transpose()
    }
}

/// Checks `got` (m×n) against α·opa·opb + β·c0 with the dot-product error bound.
fn check_product(got: &ColMat, opa: &ColMat, opb: &ColMat, alpha: f64, beta: f64, c0: &ColMat) {
    let k = opa.cols;
    for j in 0..got.cols {
        for i in 0..got.rows {
            let (mut exact, mut bound) = (0.0, 0.0);
            for l in 0..k {
                exact += opa.get(i, l) * opb.get(l, j);
                bound += (opa.get(i, l) * opb.get(l, j)).abs();
            }
            exact *= alpha;
            bound *= alpha.abs();
            if beta != 0.0 {
                exact += beta * c0.get(i, j);
                bound += (beta * c0.get(i, j)).abs();
            }
            let tol = 4.0 * EPS * (k as f64 + 2.0) * bound + f64::MIN_POSITIVE;
            let g = got.get(i, j);
            assert!(g.is_finite(), "entry ({i},{j}) not finite: {g}");
            assert!(
                (g - exact).abs() <= tol,
                "entry ({i},{j}): {g} vs {exact}, tol {tol}"
            );
        }
    }
}

fn run_gemm(ta: u8, tb: u8, dims: (usize, usize, usize), pad: usize, ab: (f64, f64), seed: u64) {
    let ((m, n, k), (alpha, beta)) = (dims, ab);
    let mut r = rng(seed);
    let (ar, ac) = if ta == b'N' { (m, k) } else { (k, m) };
    let (br, bc) = if tb == b'N' { (k, n) } else { (n, k) };
    let a = ColMat::random(ar, ac, ar.max(1) + pad, &mut r);
    let b = ColMat::random(br, bc, br.max(1) + pad, &mut r);
    // β = 0 must not read C: fill it with NaN.
    let c0 = if beta == 0.0 {
        ColMat::filled(m, n, m.max(1) + pad, f64::NAN)
    } else {
        ColMat::random(m, n, m.max(1) + pad, &mut r)
    };
    let mut c = c0.clone();
    let ldc = c.ld as i32;
    dgemm(
        ta,
        tb,
        m as i32,
        n as i32,
        k as i32,
        alpha,
        &a.data,
        a.ld as i32,
        &b.data,
        b.ld as i32,
        beta,
        &mut c.data,
        ldc,
    );
    check_product(&c, &op(&a, ta), &op(&b, tb), alpha, beta, &c0);
    assert!(c.padding_intact(), "dgemm wrote into the padding of C");
}

#[test]
fn gemm_all_transposes_sizes_and_leading_dimensions() {
    let dims = [
        (1, 1, 1),
        (1, 4, 3),
        (5, 1, 2),
        (4, 6, 1),
        (7, 5, 9),
        (16, 13, 11),
        (3, 3, 0),
        // Above the plain-loop threshold (16) of `dgemm_`: faer's kernels.
        (17, 20, 33),
        (2, 3, 40),
    ];
    let mut seed = 0;
    for ta in TRANS {
        for tb in TRANS {
            for d in dims {
                for pad in [0, 3] {
                    for ab in SCALARS {
                        seed += 1;
                        run_gemm(ta, tb, d, pad, ab, seed);
                    }
                }
            }
        }
    }
}

#[test]
fn gemm_alpha_zero_reads_neither_a_nor_b() {
    // Reference BLAS: α = 0 ⇒ C ← β·C without referencing A or B (NaN there must not leak).
    let (m, n, k) = (4, 3, 5);
    let a = ColMat::filled(m, k, m, f64::NAN);
    let b = ColMat::filled(k, n, k, f64::NAN);
    let c0 = ColMat::from_fn(m, n, m, |i, j| (i + 2 * j) as f64);
    let mut c = c0.clone();
    dgemm(
        b'N',
        b'N',
        4,
        3,
        5,
        0.0,
        &a.data,
        4,
        &b.data,
        5,
        -2.0,
        &mut c.data,
        4,
    );
    for j in 0..n {
        for i in 0..m {
            approx::assert_abs_diff_eq!(c.get(i, j), -2.0 * c0.get(i, j));
        }
    }
}

#[test]
fn gemm_illegal_arguments_leave_c_untouched() {
    let a = vec![1.0; 64];
    let b = vec![1.0; 64];
    // (transa, transb, m, n, k, lda, ldb, ldc): each has exactly one illegal value.
    type Case = (u8, u8, i32, i32, i32, i32, i32, i32);
    let cases: [Case; 8] = [
        (b'X', b'N', 3, 3, 3, 3, 3, 3),
        (b'N', b'?', 3, 3, 3, 3, 3, 3),
        (b'N', b'N', -1, 3, 3, 3, 3, 3),
        (b'N', b'N', 3, -1, 3, 3, 3, 3),
        (b'N', b'N', 3, 3, -1, 3, 3, 3),
        (b'N', b'N', 3, 3, 3, 2, 3, 3), // lda < m
        (b'T', b'N', 3, 3, 4, 3, 4, 3), // lda < k for transposed A
        (b'N', b'N', 3, 3, 3, 3, 3, 2), // ldc < m
    ];
    for (ta, tb, m, n, k, lda, ldb, ldc) in cases {
        let mut c = vec![7.5; 64];
        dgemm(ta, tb, m, n, k, 1.0, &a, lda, &b, ldb, 0.0, &mut c, ldc);
        assert!(
            c.iter().all(|&x| x.to_bits() == 7.5f64.to_bits()),
            "case {ta} {tb} {m} {n} {k}"
        );
    }
}

fn in_tri(upper: bool, i: usize, j: usize) -> bool {
    if upper {
        i <= j
    } else {
        i >= j
    }
}

/// Runs SYRK (`with_b = false`) or SYR2K and checks the referenced triangle against the full
/// reference product, the other triangle and the padding against their poison.
fn run_rank_update(with_b: bool, uplo: u8, trans: u8, n: usize, k: usize, pad: usize, seed: u64) {
    let upper = uplo == b'U';
    for (alpha, beta) in SCALARS {
        let mut r = rng(seed);
        let (ar, ac) = if trans == b'N' { (n, k) } else { (k, n) };
        let a = ColMat::random(ar, ac, ar.max(1) + pad, &mut r);
        let b = ColMat::random(ar, ac, ar.max(1) + pad + 1, &mut r);
        let mut c0 = ColMat::random(n, n, n + pad, &mut r);
        for j in 0..n {
            for i in 0..n {
                if !in_tri(upper, i, j) {
                    c0.set(i, j, poison());
                } else if beta == 0.0 {
                    c0.set(i, j, f64::NAN);
                }
            }
        }
        let mut c = c0.clone();
        let ldc = c.ld as i32;
        let (opa, opb) = (op(&a, trans), op(&b, trans));
        if with_b {
            dsyr2k(
                uplo,
                trans,
                n as i32,
                k as i32,
                alpha,
                &a.data,
                a.ld as i32,
                &b.data,
                b.ld as i32,
                beta,
                &mut c.data,
                ldc,
            );
        } else {
            dsyrk(
                uplo,
                trans,
                n as i32,
                k as i32,
                alpha,
                &a.data,
                a.ld as i32,
                beta,
                &mut c.data,
                ldc,
            );
        }
        // Reference on the referenced triangle: SYR2K = two products, each with its own bound;
        // check against the sum with the summed bound by stacking [A B]·[B A]ᵀ.
        let (lhs, rhs) = if with_b {
            let lhs = ColMat::from_fn(n, 2 * k, n.max(1), |i, l| {
                if l < k {
                    opa.get(i, l)
                } else {
                    opb.get(i, l - k)
                }
            });
            let rhs = ColMat::from_fn(2 * k, n, (2 * k).max(1), |l, j| {
                if l < k {
                    opb.get(j, l)
                } else {
                    opa.get(j, l - k)
                }
            });
            (lhs, rhs)
        } else {
            (opa.clone(), opa.transpose())
        };
        let mut got_tri = c0.clone();
        let mut c0_tri = c0.clone();
        for j in 0..n {
            for i in 0..n {
                let (src_i, src_j) = if in_tri(upper, i, j) { (i, j) } else { (j, i) };
                got_tri.set(i, j, c.get(src_i, src_j));
                c0_tri.set(i, j, c0.get(src_i, src_j));
            }
        }
        check_product(&got_tri, &lhs, &rhs, alpha, beta, &c0_tri);
        for j in 0..n {
            for i in 0..n {
                if !in_tri(upper, i, j) {
                    assert_eq!(c.get(i, j).to_bits(), POISON_BITS, "other triangle touched");
                }
            }
        }
        assert!(c.padding_intact());
    }
}

#[test]
fn syrk_both_triangles_all_trans() {
    let mut seed = 100;
    for uplo in [b'U', b'L'] {
        for trans in TRANS {
            for n in [1, 2, 5, 17] {
                for k in [0, 1, 3, 8] {
                    for pad in [0, 2] {
                        seed += 1;
                        run_rank_update(false, uplo, trans, n, k, pad, seed);
                    }
                }
            }
        }
    }
}

#[test]
fn syr2k_both_triangles_all_trans() {
    let mut seed = 1000;
    for uplo in [b'U', b'L'] {
        for trans in TRANS {
            for n in [1, 2, 5, 17] {
                for k in [0, 1, 3, 8] {
                    for pad in [0, 2] {
                        seed += 1;
                        run_rank_update(true, uplo, trans, n, k, pad, seed);
                    }
                }
            }
        }
    }
}

#[test]
fn syrk_syr2k_illegal_arguments_leave_c_untouched() {
    let a = vec![1.0; 64];
    // (uplo, trans, n, k, lda, ldc), one illegal value each.
    let cases: [(u8, u8, i32, i32, i32, i32); 6] = [
        (b'X', b'N', 3, 3, 3, 3),
        (b'U', b'Q', 3, 3, 3, 3),
        (b'U', b'N', -1, 3, 3, 3),
        (b'U', b'N', 3, -2, 3, 3),
        (b'U', b'N', 3, 3, 2, 3), // lda < n
        (b'L', b'N', 3, 3, 3, 2), // ldc < n
    ];
    for (uplo, trans, n, k, lda, ldc) in cases {
        let mut c = vec![7.5; 64];
        dsyrk(uplo, trans, n, k, 1.0, &a, lda, 0.0, &mut c, ldc);
        assert!(c.iter().all(|&x| x.to_bits() == 7.5f64.to_bits()));
        dsyr2k(uplo, trans, n, k, 1.0, &a, lda, &a, lda, 0.0, &mut c, ldc);
        assert!(c.iter().all(|&x| x.to_bits() == 7.5f64.to_bits()));
    }
    // ldb < n for SYR2K only.
    let mut c = vec![7.5; 64];
    dsyr2k(b'U', b'N', 3, 3, 1.0, &a, 3, &a, 2, 0.0, &mut c, 3);
    assert!(c.iter().all(|&x| x.to_bits() == 7.5f64.to_bits()));
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// Random shapes, paddings, transposes and scalars agree with the triple loop.
    #[test]
    fn gemm_property(
        ta in 0usize..3, tb in 0usize..3,
        m in 0usize..9, n in 0usize..9, k in 0usize..9,
        pad in 0usize..3, s in 0usize..5, seed in any::<u64>(),
    ) {
        run_gemm(TRANS[ta], TRANS[tb], (m, n, k), pad, SCALARS[s], seed);
    }
}
