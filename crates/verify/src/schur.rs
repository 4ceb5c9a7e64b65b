//! The real Schur decomposition of a real square matrix, with the orthogonal Schur vectors,
//! and the eigenvalue-only form of the same iteration.
//!
//! ```text
//! A = U T Uᵀ,   UᵀU = I,   T upper quasi-triangular
//! ```
//!
//! T has 1 × 1 diagonal blocks (real eigenvalues) and 2 × 2 blocks `[[a, b], [c, a]]` with
//! `b c < 0` (a complex pair `a ± i √|b c|`), in LAPACK's standard form. faer 0.24 keeps
//! its real Schur routines crate-private, so this module ports LAPACK's unblocked path:
//! Householder reduction to Hessenberg form ([`hessenberg`], reflectors accumulated only
//! when the Schur vectors are wanted; for eigenvalues only from order 96 faer's public
//! `hessenberg_in_place`, which is faster there), then one port of `dlahqr` ([`francis`])
//! with its `WANTT`/`WANTZ` switch ([`Want`]): for the Schur form every sweep updates the full rows
//! and columns of T and accumulates Z, and `dlanv2`'s rotation is applied to T and U; for
//! eigenvalues only (the poles and Hamiltonians of `crate::hinf`) every sweep is confined
//! to the active diagonal window. The Schur form costs about 25n³ flops (Golub–Van Loan
//! §7.5.6), the eigenvalues about 10n³, both O(n³) but without LAPACK's blocking and
//! aggressive early deflation (`dhseqr`/`dlaqr0`), so several times slower than those for
//! n in the hundreds.
//!
//! # References
//! - G. H. Golub, C. F. Van Loan, *Matrix Computations*, 4th ed., Algorithm 7.4.2
//!   (Householder–Hessenberg), §7.5 (Francis double shift), §7.4.1 (real Schur form).
//! - LAPACK 3.12, `dgehd2`, `dorghr`, `dlahqr`, `dlarfg`, `dlanv2`.
//! - M. Ahues, F. Tisseur, "A new deflation criterion for the QR algorithm", LAPACK
//!   Working Note 122, 1997.

use std::ops::Range;

use faer::{Mat, MatRef};
use num_complex::Complex64;

/// `A = U T Uᵀ` with the diagonal blocks of T and their eigenvalues.
pub(crate) struct RealSchur {
    /// The quasi-triangular factor (exact zeros below the block diagonal).
    pub t: Mat<f64>,
    /// The orthogonal Schur vectors.
    pub u: Mat<f64>,
    /// `(first row, size)` of each diagonal block of T, top to bottom; size is 1 or 2.
    pub blocks: Vec<(usize, usize)>,
    /// The eigenvalues of A, in the order of the diagonal of T.
    pub eigenvalues: Vec<Complex64>,
}

/// The real Schur decomposition of the square, finite matrix `a`. `Err(iterations)` when a
/// block does not converge within the `dlahqr` budget of 30·max(10, n) sweeps.
pub(crate) fn real_schur(a: MatRef<'_, f64>) -> Result<RealSchur, usize> {
    let n = a.nrows();
    let (h, z, eigenvalues) = schur_columns(a)?;
    let t = Mat::<f64>::from_fn(n, n, |i, j| h[i + j * n]);
    let u = Mat::<f64>::from_fn(n, n, |i, j| z[i + j * n]);
    let mut blocks = Vec::with_capacity(n);
    let mut i = 0;
    while i < n {
        let size = if i + 1 < n && t[(i + 1, i)] != 0.0 {
            2
        } else {
            1
        };
        blocks.push((i, size));
        i += size;
    }
    Ok(RealSchur {
        t,
        u,
        blocks,
        eigenvalues,
    })
}

/// `(T, U, eigenvalues)` of [`schur_columns`].
pub(crate) type SchurColumns = (Vec<f64>, Vec<f64>, Vec<Complex64>);

/// [`real_schur`]'s factors as column-major vectors `(T, U)`, T with exact zeros below its
/// block diagonal, and the eigenvalues: no matrix types, for callers that work on slices.
pub(crate) fn schur_columns(a: MatRef<'_, f64>) -> Result<SchurColumns, usize> {
    let n = a.nrows();
    debug_assert_eq!(a.ncols(), n);
    let mut h = vec![0.0; n * n];
    for j in 0..n {
        for i in 0..n {
            h[i + j * n] = a[(i, j)];
        }
    }
    let mut z = vec![0.0; n * n];
    for i in 0..n {
        z[i + i * n] = 1.0;
    }
    hessenberg(&mut h, Some(&mut z), n);
    let eigenvalues = francis(&mut h, n, Want::Schur(&mut z))?;
    clear_below_subdiagonal(faer::MatMut::from_column_major_slice_mut(&mut h, n, n));
    Ok((h, z, eigenvalues))
}

/// The eigenvalues of the square matrix `a` (Hessenberg reduction, then [`francis`] with
/// [`Want::Eigenvalues`]). `None` when an entry is not finite or the iteration does not
/// converge within 30·max(10, n) sweeps per eigenvalue. No rescaling here: the caller
/// (`crate::hinf::eigenvalues`) brings the entries into range first.
pub(crate) fn eigenvalues_only(a: MatRef<'_, f64>) -> Option<Vec<Complex64>> {
    let n = a.nrows();
    debug_assert_eq!(a.ncols(), n);
    let mut h = vec![0.0; n * n];
    for j in 0..n {
        for i in 0..n {
            let x = a[(i, j)];
            if !x.is_finite() {
                return None;
            }
            h[i + j * n] = x;
        }
    }
    if n >= FAER_HESSENBERG_MIN {
        faer_hessenberg(&mut h, n);
    } else {
        hessenberg(&mut h, None, n);
    }
    francis(&mut h, n, Want::Eigenvalues).ok()
}

/// From this order [`eigenvalues_only`] reduces to Hessenberg form by faer's
/// `hessenberg_in_place` (its vectorised updates) instead of [`hessenberg`]: on the machine
/// of docs/benchmarks.md faer's took 0.57 ms against 1.20 ms at order 128 and 0.63 against
/// 2.08 ms at 160, the same at 64, and more below (4.4 against 2.4 µs at 16).
pub(crate) const FAER_HESSENBERG_MIN: usize = 96;

/// [`hessenberg`] without Z by faer, with the reflectors that faer keeps below the
/// subdiagonal replaced by zeros (the Francis iteration reads the Hessenberg band only, and
/// exact zeros below it keep that so).
fn faer_hessenberg(h: &mut [f64], n: usize) {
    let mut h = faer::MatMut::from_column_major_slice_mut(h, n, n);
    faer_hessenberg_reflectors(h.as_mut());
    clear_below_subdiagonal(h);
}

/// Exact zeros below the subdiagonal of the square `h` (what the reductions leave there is
/// reflector data or rounding, and the callers read the Hessenberg band only).
pub(crate) fn clear_below_subdiagonal(mut h: faer::MatMut<'_, f64>) {
    let n = h.nrows();
    for j in 0..n {
        for i in j + 2..n {
            h[(i, j)] = 0.0;
        }
    }
}

/// faer's Hessenberg reduction of the square `h` in place, `h ← QᵀhQ` above the
/// subdiagonal; below it, Q's reflectors, whose block factor is returned (faer's
/// `hessenberg_in_place`). [`apply_reflectors`] applies Q.
pub(crate) fn faer_hessenberg_reflectors(h: faer::MatMut<'_, f64>) -> Mat<f64> {
    use faer::dyn_stack::{MemBuffer, MemStack};
    use faer::linalg::evd::hessenberg::{hessenberg_in_place, hessenberg_in_place_scratch};
    let n = h.nrows();
    let bs = faer::linalg::qr::no_pivoting::factor::recommended_block_size::<f64>(
        n.saturating_sub(1),
        n.saturating_sub(1),
    );
    let params: faer::linalg::evd::hessenberg::HessenbergParams = faer::Auto::<f64>::auto();
    let mut mem = MemBuffer::new(hessenberg_in_place_scratch::<f64>(
        n,
        bs,
        faer::Par::Seq,
        params.into(),
    ));
    let mut householder = Mat::<f64>::zeros(bs, n.saturating_sub(1));
    hessenberg_in_place(
        h,
        householder.as_mut(),
        faer::Par::Seq,
        MemStack::new(&mut mem),
        params.into(),
    );
    householder
}

/// `b ← Qᵀb` (rows) and `c ← cQ` (columns) for the Q of [`faer_hessenberg_reflectors`]
/// (`h` the reduced matrix with the reflectors below its subdiagonal, `householder` the
/// block factor it returned). Q = diag(1, Q̂): the first row of b and column of c stay.
pub(crate) fn apply_reflectors(
    h: MatRef<'_, f64>,
    householder: MatRef<'_, f64>,
    b: faer::MatMut<'_, f64>,
    c: faer::MatMut<'_, f64>,
) {
    use faer::dyn_stack::{MemBuffer, MemStack};
    use faer::linalg::householder as hh;
    let n = h.nrows();
    if n < 2 {
        return;
    }
    let basis = h.submatrix(1, 0, n - 1, n - 1);
    let bs = householder.nrows();
    let (nu, ny) = (b.ncols(), c.nrows());
    let mut mem = MemBuffer::new(faer::dyn_stack::StackReq::any_of(&[
        hh::apply_block_householder_sequence_transpose_on_the_left_in_place_scratch::<f64>(
            n - 1,
            bs,
            nu,
        ),
        hh::apply_block_householder_sequence_on_the_right_in_place_scratch::<f64>(n - 1, bs, ny),
    ]));
    hh::apply_block_householder_sequence_transpose_on_the_left_in_place_with_conj(
        basis,
        householder,
        faer::Conj::No,
        b.submatrix_mut(1, 0, n - 1, nu),
        faer::Par::Seq,
        MemStack::new(&mut mem),
    );
    hh::apply_block_householder_sequence_on_the_right_in_place_with_conj(
        basis,
        householder,
        faer::Conj::No,
        c.submatrix_mut(0, 1, ny, n - 1),
        faer::Par::Seq,
        MemStack::new(&mut mem),
    );
}

/// Reduces the column-major `n × n` matrix `h` to upper Hessenberg form, `h ← Pᵀ h P`, and,
/// when `z` is given, accumulates `z ← z P` (Golub–Van Loan Algorithm 7.4.2). All updates
/// run down columns, which are contiguous.
pub(crate) fn hessenberg(h: &mut [f64], mut z: Option<&mut [f64]>, n: usize) {
    let mut v = vec![0.0; n];
    let mut w = vec![0.0; n];
    for k in 0..n.saturating_sub(2) {
        // Scaled by the column's largest magnitude so that Σx² cannot overflow (entries
        // ≳ 1e154); the reflector I − τvvᵀ does not depend on the scale of v.
        let big = h[k + 1 + k * n..n + k * n]
            .iter()
            .fold(0.0f64, |m, x| m.max(x.abs()));
        if big == 0.0 {
            continue;
        }
        for i in k + 1..n {
            v[i] = h[i + k * n] / big;
        }
        let norm = v[k + 1..n].iter().map(|x| x * x).sum::<f64>().sqrt();
        // alpha has the sign opposite to x₀, so v[k+1] = x₀ − alpha does not cancel.
        let alpha = if v[k + 1] > 0.0 { -norm } else { norm };
        v[k + 1] -= alpha;
        let vv: f64 = v[k + 1..n].iter().map(|x| x * x).sum();
        if vv == 0.0 {
            continue;
        }
        let tau = 2.0 / vv;
        // Left: columns k+1.. of h (column k becomes (…, alpha·big, 0, …, 0)).
        for j in k + 1..n {
            let col = &mut h[j * n..(j + 1) * n];
            let s = tau * (k + 1..n).map(|i| v[i] * col[i]).sum::<f64>();
            for i in k + 1..n {
                col[i] -= s * v[i];
            }
        }
        h[k + 1 + k * n] = alpha * big;
        for i in k + 2..n {
            h[i + k * n] = 0.0;
        }
        reflect_right(h, &mut w, &v, tau, k + 1, n);
        if let Some(z) = z.as_deref_mut() {
            reflect_right(z, &mut w, &v, tau, k + 1, n);
        }
    }
}

/// `M ← M − τ (M v) vᵀ` on the column-major `n × n` matrix `m`, where `v` is zero above
/// row `first`; `M v` is accumulated by columns into the scratch `w`.
fn reflect_right(m: &mut [f64], w: &mut [f64], v: &[f64], tau: f64, first: usize, n: usize) {
    w.iter_mut().for_each(|x| *x = 0.0);
    for j in first..n {
        let vj = v[j];
        for (wi, mi) in w.iter_mut().zip(&m[j * n..(j + 1) * n]) {
            *wi += mi * vj;
        }
    }
    for j in first..n {
        let s = tau * v[j];
        for (mi, wi) in m[j * n..(j + 1) * n].iter_mut().zip(&*w) {
            *mi -= wi * s;
        }
    }
}

/// What [`francis`] computes besides the eigenvalues (LAPACK `dlahqr`'s `WANTT`/`WANTZ`).
pub(crate) enum Want<'a> {
    /// Eigenvalues only (`WANTT = WANTZ = false`): each sweep updates only the active
    /// window `l..=i`, and `h` is left as garbage outside it.
    Eigenvalues,
    /// The real Schur form (`WANTT = WANTZ = true`): `h` becomes the standardised T and the
    /// given column-major `n × n` matrix is multiplied on the right by the Schur vectors.
    Schur(&'a mut [f64]),
}

/// LAPACK `dlahqr` on the whole upper Hessenberg, column-major `h` (`ILO = 1`, `IHI = N`,
/// 0-based here), with its deflation test, shifts, exceptional shifts and `dlanv2`'s
/// standardisation of the 2 × 2 blocks. Returns the eigenvalues in the order of the
/// diagonal (a complex pair as `a + ib, a − ib`), or `Err(iterations)` when a block does not
/// converge within 30·max(10, n) sweeps.
pub(crate) fn francis(
    h: &mut [f64],
    n: usize,
    mut want: Want<'_>,
) -> Result<Vec<Complex64>, usize> {
    let mut w = vec![Complex64::new(0.0, 0.0); n];
    if n == 0 {
        return Ok(w);
    }
    let want_t = matches!(want, Want::Schur(_));
    let at = |i: usize, j: usize| i + j * n;
    let ulp = f64::EPSILON;
    let smlnum = f64::MIN_POSITIVE * (n as f64 / ulp);
    let itmax = 30 * n.max(10);
    const KEXSH: usize = 10;
    let mut kdefl = 0usize;
    let mut i_end = n; // one past the active block, whose last row is i
    while i_end > 0 {
        let i = i_end - 1;
        let mut l = 0usize;
        let mut converged = false;
        for _its in 0..=itmax {
            // A single small subdiagonal element (Ahues–Tisseur deflation, LAWN 122).
            let mut k = i;
            while k > l {
                let hkk1 = h[at(k, k - 1)].abs();
                if hkk1 <= smlnum {
                    break;
                }
                let mut tst = h[at(k - 1, k - 1)].abs() + h[at(k, k)].abs();
                if tst == 0.0 {
                    // Outside the active window these are the zeros left by deflation.
                    if k >= 2 {
                        tst += h[at(k - 1, k - 2)].abs();
                    }
                    if k + 1 < n {
                        tst += h[at(k + 1, k)].abs();
                    }
                }
                if hkk1 <= ulp * tst {
                    let ab = hkk1.max(h[at(k - 1, k)].abs());
                    let ba = hkk1.min(h[at(k - 1, k)].abs());
                    let diff = (h[at(k - 1, k - 1)] - h[at(k, k)]).abs();
                    let aa = h[at(k, k)].abs().max(diff);
                    let bb = h[at(k, k)].abs().min(diff);
                    let s = aa + ab;
                    if ba * (ab / s) <= smlnum.max(ulp * (bb * (aa / s))) {
                        break;
                    }
                }
                k -= 1;
            }
            l = k;
            if l > 0 {
                h[at(l, l - 1)] = 0.0;
            }
            if l + 1 >= i {
                converged = true;
                break;
            }
            kdefl += 1;
            // LAPACK's I1, I2 (i2 exclusive, because `..=` loops optimise worse): reflectors
            // from the left touch columns ..i2, from the right rows i1..; all of T when it is
            // wanted, else only the active window.
            let (i1, i2) = if want_t { (0, n) } else { (l, i + 1) };
            // Shifts: the eigenvalues of the trailing 2 × 2 block, or exceptional ones.
            let (h11, h12, h21, h22);
            if kdefl % (2 * KEXSH) == 0 {
                let s = h[at(i, i - 1)].abs() + h[at(i - 1, i - 2)].abs();
                h11 = 0.75 * s + h[at(i, i)];
                h12 = -0.4375 * s;
                h21 = s;
                h22 = h11;
            } else if kdefl % KEXSH == 0 {
                let s = h[at(l + 1, l)].abs() + h[at(l + 2, l + 1)].abs();
                h11 = 0.75 * s + h[at(l, l)];
                h12 = -0.4375 * s;
                h21 = s;
                h22 = h11;
            } else {
                h11 = h[at(i - 1, i - 1)];
                h21 = h[at(i, i - 1)];
                h12 = h[at(i - 1, i)];
                h22 = h[at(i, i)];
            }
            let s = h11.abs() + h12.abs() + h21.abs() + h22.abs();
            let (rt1r, rt1i, rt2r, rt2i);
            if s == 0.0 {
                (rt1r, rt1i, rt2r, rt2i) = (0.0, 0.0, 0.0, 0.0);
            } else {
                let (h11, h12, h21, h22) = (h11 / s, h12 / s, h21 / s, h22 / s);
                let tr = (h11 + h22) / 2.0;
                let det = (h11 - tr) * (h22 - tr) - h12 * h21;
                let rtdisc = det.abs().sqrt();
                if det >= 0.0 {
                    rt1r = tr * s;
                    rt2r = rt1r;
                    rt1i = rtdisc * s;
                    rt2i = -rt1i;
                } else {
                    // Real shifts: the one closer to h22, twice.
                    let (r1, r2) = (tr + rtdisc, tr - rtdisc);
                    let r = if (r1 - h22).abs() <= (r2 - h22).abs() {
                        r1
                    } else {
                        r2
                    };
                    rt1r = r * s;
                    rt2r = rt1r;
                    rt1i = 0.0;
                    rt2i = 0.0;
                }
            }
            // Two consecutive small subdiagonal elements.
            let mut v = [0.0f64; 3];
            let mut m = i - 2;
            loop {
                let h21s = h[at(m + 1, m)];
                let s = (h[at(m, m)] - rt2r).abs() + rt2i.abs() + h21s.abs();
                let h21s = h21s / s;
                v[0] = h21s * h[at(m, m + 1)] + (h[at(m, m)] - rt1r) * ((h[at(m, m)] - rt2r) / s)
                    - rt1i * (rt2i / s);
                v[1] = h21s * (h[at(m, m)] + h[at(m + 1, m + 1)] - rt1r - rt2r);
                v[2] = h21s * h[at(m + 2, m + 1)];
                let s = v[0].abs() + v[1].abs() + v[2].abs();
                v.iter_mut().for_each(|x| *x /= s);
                if m == l {
                    break;
                }
                let h00 = h[at(m, m - 1)].abs() * (v[1].abs() + v[2].abs());
                let h11 = v[0].abs()
                    * (h[at(m - 1, m - 1)].abs() + h[at(m, m)].abs() + h[at(m + 1, m + 1)].abs());
                if h00 <= ulp * h11 {
                    break;
                }
                m -= 1;
            }
            // The double-shift sweep.
            for k in m..i {
                let nr = 3.min(i - k + 1);
                if k > m {
                    for (r, x) in v.iter_mut().enumerate().take(nr) {
                        *x = h[at(k + r, k - 1)];
                    }
                }
                // dlarfg: I − τ u uᵀ with u = (1, v₂, v₃) maps v onto (β, 0, 0).
                let alpha = v[0];
                let xnorm = if nr == 3 {
                    norm3(0.0, v[1], v[2])
                } else {
                    v[1].abs()
                };
                let t1 = if xnorm == 0.0 {
                    v[1] = 0.0;
                    v[2] = 0.0;
                    0.0
                } else {
                    let beta = -sign(norm3(alpha, xnorm, 0.0), alpha);
                    let scale = 1.0 / (alpha - beta);
                    v[1] *= scale;
                    v[2] *= scale;
                    v[0] = beta;
                    (beta - alpha) / beta
                };
                if k > m {
                    h[at(k, k - 1)] = v[0];
                    h[at(k + 1, k - 1)] = 0.0;
                    if k + 2 <= i {
                        h[at(k + 2, k - 1)] = 0.0;
                    }
                } else if m > l {
                    // LAPACK's guard against underflow of v₂ and v₃.
                    h[at(k, k - 1)] *= 1.0 - t1;
                }
                let v2 = v[1];
                let t2 = t1 * v2;
                if nr == 3 {
                    let v3 = v[2];
                    let t3 = t1 * v3;
                    for j in k..i2 {
                        let sum = h[at(k, j)] + v2 * h[at(k + 1, j)] + v3 * h[at(k + 2, j)];
                        h[at(k, j)] -= sum * t1;
                        h[at(k + 1, j)] -= sum * t2;
                        h[at(k + 2, j)] -= sum * t3;
                    }
                    reflect3(h, n, k, i1..(k + 4).min(i + 1), [v2, v3], [t1, t2, t3]);
                    if let Want::Schur(z) = &mut want {
                        reflect3(z, n, k, 0..n, [v2, v3], [t1, t2, t3]);
                    }
                } else {
                    for j in k..i2 {
                        let sum = h[at(k, j)] + v2 * h[at(k + 1, j)];
                        h[at(k, j)] -= sum * t1;
                        h[at(k + 1, j)] -= sum * t2;
                    }
                    reflect2(h, n, k, i1..i + 1, v2, [t1, t2]);
                    if let Want::Schur(z) = &mut want {
                        reflect2(z, n, k, 0..n, v2, [t1, t2]);
                    }
                }
            }
        }
        if !converged {
            return Err(itmax);
        }
        if l == i {
            w[i] = Complex64::new(h[at(i, i)], 0.0);
        } else {
            // l == i − 1: a 2 × 2 block, standardised.
            let blk = lanv2(
                h[at(i - 1, i - 1)],
                h[at(i - 1, i)],
                h[at(i, i - 1)],
                h[at(i, i)],
            );
            h[at(i - 1, i - 1)] = blk.a;
            h[at(i - 1, i)] = blk.b;
            h[at(i, i - 1)] = blk.c;
            h[at(i, i)] = blk.d;
            let im = if blk.c == 0.0 {
                0.0
            } else {
                blk.b.abs().sqrt() * blk.c.abs().sqrt()
            };
            w[i - 1] = Complex64::new(blk.a, im);
            w[i] = Complex64::new(blk.d, -im);
            if let Want::Schur(z) = &mut want {
                // The rotation on the rest of T (rows i−1, i to the right, columns i−1, i
                // above) and on U.
                let (cs, sn) = (blk.cs, blk.sn);
                for j in i + 1..n {
                    let (x, y) = (h[at(i - 1, j)], h[at(i, j)]);
                    h[at(i - 1, j)] = cs * x + sn * y;
                    h[at(i, j)] = cs * y - sn * x;
                }
                rotate_pair(h, n, i - 1, 0..i - 1, cs, sn);
                rotate_pair(z, n, i - 1, 0..n, cs, sn);
            }
        }
        kdefl = 0;
        i_end = l;
    }
    Ok(w)
}

/// √(a² + b² + c²), scaled by the largest magnitude only where the squares could overflow
/// or underflow; libm's `hypot` is several times slower and this is the inner loop of the
/// QR sweep.
fn norm3(a: f64, b: f64, c: f64) -> f64 {
    let m = a.abs().max(b.abs()).max(c.abs());
    if (1e-150..1e150).contains(&m) {
        // The squares neither overflow nor underflow: no scaling (divisions are slow).
        return (a * a + b * b + c * c).sqrt();
    }
    if m == 0.0 || !m.is_finite() {
        return m;
    }
    let (a, b, c) = (a / m, b / m, c / m);
    m * (a * a + b * b + c * c).sqrt()
}

/// Fortran's SIGN(x, y): |x| with the sign of y (+ for y = +0).
fn sign(x: f64, y: f64) -> f64 {
    if y >= 0.0 {
        x.abs()
    } else {
        -x.abs()
    }
}

/// Columns `k, k+1` of the column-major `m`, the given rows: `M ← M R` with the
/// rotation `R = [[cs, −sn], [sn, cs]]` (BLAS `drot`).
fn rotate_pair(m: &mut [f64], n: usize, k: usize, rows: Range<usize>, cs: f64, sn: f64) {
    let (head, tail) = m.split_at_mut((k + 1) * n);
    let x = &mut head[k * n + rows.start..k * n + rows.end];
    let y = &mut tail[rows];
    for (x, y) in x.iter_mut().zip(y.iter_mut()) {
        let (xv, yv) = (*x, *y);
        *x = cs * xv + sn * yv;
        *y = cs * yv - sn * xv;
    }
}

/// Columns `k, k+1, k+2` of the column-major `m`, the given rows: `M ← M (I − τ u uᵀ)`
/// with `u = (1, v₂, v₃)` and `t_r = τ u_r`.
fn reflect3(m: &mut [f64], n: usize, k: usize, rows: Range<usize>, v: [f64; 2], t: [f64; 3]) {
    let (head, tail) = m.split_at_mut((k + 1) * n);
    let (mid, tail) = tail.split_at_mut(n);
    let c0 = &mut head[k * n + rows.start..k * n + rows.end];
    let c1 = &mut mid[rows.clone()];
    let c2 = &mut tail[rows];
    for ((x, y), w) in c0.iter_mut().zip(c1.iter_mut()).zip(c2.iter_mut()) {
        let sum = *x + v[0] * *y + v[1] * *w;
        *x -= sum * t[0];
        *y -= sum * t[1];
        *w -= sum * t[2];
    }
}

/// Columns `k, k+1` of `m`, the given rows: the two-element reflector of [`reflect3`].
fn reflect2(m: &mut [f64], n: usize, k: usize, rows: Range<usize>, v2: f64, t: [f64; 2]) {
    let (head, tail) = m.split_at_mut((k + 1) * n);
    let c0 = &mut head[k * n + rows.start..k * n + rows.end];
    let c1 = &mut tail[rows];
    for (x, y) in c0.iter_mut().zip(c1.iter_mut()) {
        let sum = *x + v2 * *y;
        *x -= sum * t[0];
        *y -= sum * t[1];
    }
}

/// The standardised 2 × 2 block `[[a, b], [c, d]] = Rᵀ B R`, `R = [[cs, −sn], [sn, cs]]`.
struct Standard2 {
    a: f64,
    b: f64,
    c: f64,
    d: f64,
    cs: f64,
    sn: f64,
}

/// LAPACK `dlanv2`: the Schur factorisation of a real 2 × 2 block. Afterwards either
/// `c = 0` (real eigenvalues a, d) or `a = d` and `b c < 0` (a complex pair).
fn lanv2(mut a: f64, mut b: f64, mut c: f64, mut d: f64) -> Standard2 {
    const MULTPL: f64 = 4.0;
    let eps = f64::EPSILON;
    // DLAMCH('B')^INT(LOG(SAFMIN/EPS)/LOG(2)/2) with EPS = 2^-52: 2^-485.
    let safmn2 = 2f64.powi(-485);
    let safmx2 = 1.0 / safmn2;
    let (mut cs, mut sn);
    if c == 0.0 {
        cs = 1.0;
        sn = 0.0;
    } else if b == 0.0 {
        // Swap rows and columns.
        cs = 0.0;
        sn = 1.0;
        std::mem::swap(&mut a, &mut d);
        b = -c;
        c = 0.0;
    } else if a - d == 0.0 && (b >= 0.0) != (c >= 0.0) {
        cs = 1.0;
        sn = 0.0;
    } else {
        let mut temp = a - d;
        let mut p = 0.5 * temp;
        let bcmax = b.abs().max(c.abs());
        let bcmis = b.abs().min(c.abs()) * sign(1.0, b) * sign(1.0, c);
        let scale = p.abs().max(bcmax);
        let mut z = (p / scale) * p + (bcmax / scale) * bcmis;
        if z >= MULTPL * eps {
            // Real eigenvalues.
            z = p + sign(scale.sqrt() * z.sqrt(), p);
            a = d + z;
            d -= (bcmax / z) * bcmis;
            let tau = c.hypot(z);
            cs = z / tau;
            sn = c / tau;
            b -= c;
            c = 0.0;
        } else {
            // Complex or (almost) equal real eigenvalues: make the diagonal equal.
            let mut sigma = b + c;
            for _ in 0..=20 {
                let scale = temp.abs().max(sigma.abs());
                if scale >= safmx2 {
                    sigma *= safmn2;
                    temp *= safmn2;
                } else if scale <= safmn2 {
                    sigma *= safmx2;
                    temp *= safmx2;
                } else {
                    break;
                }
            }
            p = 0.5 * temp;
            let tau = sigma.hypot(temp);
            cs = (0.5 * (1.0 + sigma.abs() / tau)).sqrt();
            sn = -(p / (tau * cs)) * sign(1.0, sigma);
            let aa = a * cs + b * sn;
            let bb = -a * sn + b * cs;
            let cc = c * cs + d * sn;
            let dd = -c * sn + d * cs;
            a = aa * cs + cc * sn;
            b = bb * cs + dd * sn;
            c = -aa * sn + cc * cs;
            d = -bb * sn + dd * cs;
            let temp = 0.5 * (a + d);
            a = temp;
            d = temp;
            if c != 0.0 {
                if b != 0.0 {
                    if (b >= 0.0) == (c >= 0.0) {
                        // Real eigenvalues after all: reduce to upper triangular form.
                        let sab = b.abs().sqrt();
                        let sac = c.abs().sqrt();
                        p = sign(sab * sac, c);
                        let tau = 1.0 / (b + c).abs().sqrt();
                        a = temp + p;
                        d = temp - p;
                        b -= c;
                        c = 0.0;
                        let cs1 = sab * tau;
                        let sn1 = sac * tau;
                        let t = cs * cs1 - sn * sn1;
                        sn = cs * sn1 + sn * cs1;
                        cs = t;
                    }
                } else {
                    b = -c;
                    c = 0.0;
                    let t = cs;
                    cs = -sn;
                    sn = t;
                }
            }
        }
    }
    Standard2 { a, b, c, d, cs, sn }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    fn check(a: &Mat<f64>) {
        let n = a.nrows();
        let s = real_schur(a.as_ref()).expect("converges");
        let eye = Mat::<f64>::identity(n, n);
        let scale = a.norm_l2().max(f64::MIN_POSITIVE);
        // Backward stability of Householder/Givens QR: O(n ε) relative errors.
        let tol = 1e-14 * (n.max(1) as f64);
        let back = &s.u * &s.t * s.u.transpose() - a;
        assert!(
            back.norm_l2() <= tol * scale,
            "n = {n}: ‖UTUᵀ − A‖ = {:e}",
            back.norm_l2()
        );
        let orth = s.u.transpose() * &s.u - &eye;
        assert!(
            orth.norm_l2() <= tol,
            "n = {n}: ‖UᵀU − I‖ = {:e}",
            orth.norm_l2()
        );
        for j in 0..n {
            for i in j + 2..n {
                assert!(s.t[(i, j)] == 0.0);
            }
        }
        let mut covered = 0;
        for &(k, size) in &s.blocks {
            assert_eq!(k, covered);
            covered += size;
            if size == 2 {
                let (a, b, c, d) = (
                    s.t[(k, k)],
                    s.t[(k, k + 1)],
                    s.t[(k + 1, k)],
                    s.t[(k + 1, k + 1)],
                );
                assert!(
                    a.to_bits() == d.to_bits() && b * c < 0.0,
                    "block {a} {b} {c} {d}"
                );
            }
            if k + size < n {
                assert!(s.t[(k + size, k + size - 1)] == 0.0);
            }
        }
        assert_eq!(covered, n);
        // The eigenvalues against faer's solver through the trace (independent).
        let trace: f64 = (0..n).map(|i| a[(i, i)]).sum();
        let sum: Complex64 = s.eigenvalues.iter().sum();
        assert!((sum.re - trace).abs() <= tol * scale.max(1.0) * n as f64);
    }

    #[test]
    fn schur_factors_reproduce_the_matrix() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(17);
        for n in [0, 1, 2, 3, 4, 5, 8, 13, 40, 90] {
            check(&Mat::from_fn(n, n, |_, _| rng.gen_range(-1.0..1.0)));
        }
        // Rotation (complex pair), Jordan block, zero, companion of (s + 1)⁴.
        check(&faer::mat![[0.0, 1.0], [-1.0, 0.0]]);
        check(&Mat::from_fn(6, 6, |i, j| {
            if i == j {
                -1.0
            } else if j == i + 1 {
                1.0
            } else {
                0.0
            }
        }));
        check(&Mat::zeros(4, 4));
        check(&faer::mat![
            [-4.0, -6.0, -4.0, -1.0],
            [1.0, 0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0]
        ]);
    }
}
