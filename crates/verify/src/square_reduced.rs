//! The eigenvalues of a real Hamiltonian matrix by Van Loan's square-reduced method.
//!
//! ```text
//!     ┌ A    G  ┐                          ┌ A² + GQ     AG − GAᵀ   ┐
//! H = │         │,  G = Gᵀ,  Q = Qᵀ,   W = H² = │                         │
//!     └ Q   −Aᵀ ┘                          └ QA − AᵀQ    (A² + GQ)ᵀ ┘
//! ```
//!
//! The eigenvalues of H come in pairs ±λ. W is skew-Hamiltonian (its off-diagonal blocks
//! are skew-symmetric), and an orthogonal symplectic U, a product of reflectors
//! `diag(P, P)` and Givens rotations in the planes (k, n + k), brings it to the
//! Paige–Van Loan form
//!
//! ```text
//! UᵀWU = ┌ N   R  ┐ ,   N upper Hessenberg,
//!        └ 0   Nᵀ ┘
//! ```
//!
//! so the n eigenvalues μ of N are the squares λ², each once. Step k of the reduction
//! (Benner, Kressner, Mehrmann 2005) zeroes column k of the lower-left block below row
//! k + 1 by a reflector `diag(P, P)`, its entry k + 1 by a rotation in the plane
//! (k + 1, n + k + 1), and column k of N below its subdiagonal by a second reflector; the
//! rest of that column of the lower-left block vanishes by skew symmetry. N's eigenvalues
//! then come from the Francis iteration of `crate::schur`.
//!
//! **Why here.** Just above an H∞ peak the Hamiltonian of `crate::hinf` has a quartet
//! ±ε ± iω with ε tiny, a near-defective cluster on which the Francis iteration on H
//! converges linearly (on a 10 × 10 H, 23 of 36 sweeps went into that cluster). In N the
//! quartet is the single conjugate pair (ε ± iω)², which a double shift deflates in a few
//! sweeps, and N has order n instead of 2n.
//!
//! **Accuracy.** The method is backward stable for W, not for H: μ is correct to about
//! ε‖W‖ ≈ ε‖H‖², so λ = √μ only to about ε‖H‖²/|λ| (Van Loan 1984), which is poor for
//! |λ| ≪ ‖H‖. [`HalfSpectrum::size`] returns √‖W‖_F so that a caller can fall back to the
//! unstructured iteration when some |λ| is small against it. A real eigenvalue of N stays
//! real under small real perturbations, so an isolated crossing of the imaginary axis
//! (μ < 0) is not lost; only μ near 0 can change sign.
//!
//! Before squaring, G and Q are balanced, `H ← diag(tI, I)⁻¹ H diag(tI, I) =
//! [A, G/t; tQ, −Aᵀ]` with t a power of two near √(‖G‖/‖Q‖) (a similarity that keeps H
//! Hamiltonian and the product GQ fixed, and makes the off-diagonal blocks of W smallest),
//! and H is scaled by a power of two to entries of order one. Both are exact.
//!
//! # References
//! - C. F. Van Loan, "A symplectic method for approximating all the eigenvalues of a
//!   Hamiltonian matrix", *Linear Algebra Appl.* 61, 1984.
//! - P. Benner, D. Kressner, V. Mehrmann, "Skew-Hamiltonian and Hamiltonian eigenvalue
//!   problems: theory, algorithms and applications", *Proc. Conference on Applied
//!   Mathematics and Scientific Computing*, Springer, 2005 (the PVL decomposition).
//! - SLICOT `MB04ZD` and `MB03SD` (the square-reduced form and its eigenvalues).

use faer::MatRef;
use num_complex::Complex64;

use crate::schur::{francis, Want};

/// One eigenvalue of each pair ±λ of a Hamiltonian matrix.
#[derive(Debug, Clone)]
pub(crate) struct HalfSpectrum {
    /// The principal square roots √μ (Re λ ≥ 0) of the eigenvalues μ of N, in the units of
    /// the input.
    pub lambda: Vec<Complex64>,
    /// √‖W‖_F in the units of the input (about ‖H‖): λ is accurate to about
    /// `ε·size²/|λ|`.
    pub size: f64,
}

/// The eigenvalues of `H = [a, g; q, −aᵀ]` (g and q symmetric, all n × n), one of each
/// pair ±λ. `None` when an entry is not finite or the Francis iteration on N does not
/// converge, so that the caller can use another solver.
pub(crate) fn half_spectrum(
    a: MatRef<'_, f64>,
    g: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
) -> Option<HalfSpectrum> {
    let n = a.nrows();
    if n == 0 {
        return Some(HalfSpectrum {
            lambda: Vec::new(),
            size: 0.0,
        });
    }
    let fro = |m: MatRef<'_, f64>| {
        let big = m.norm_max();
        if big == 0.0 || !big.is_finite() {
            return big;
        }
        let mut s = 0.0;
        for j in 0..n {
            for i in 0..n {
                let x = m[(i, j)] / big;
                s += x * x;
            }
        }
        big * s.sqrt()
    };
    let (gn, qn) = (fro(g), fro(q));
    if !(gn.is_finite() && qn.is_finite() && a.norm_max().is_finite()) {
        return None;
    }
    // t = 2^k ≈ √(‖G‖/‖Q‖); G/t and tQ.
    let k = if gn > 0.0 && qn > 0.0 {
        (0.5 * (gn.log2() - qn.log2())).round() as i32
    } else {
        0
    };
    let (gs, qs) = (pow2(-k), pow2(k));
    let big = a.norm_max().max(g.norm_max() * gs).max(q.norm_max() * qs);
    if big == 0.0 {
        return Some(HalfSpectrum {
            lambda: vec![Complex64::new(0.0, 0.0); n],
            size: 0.0,
        });
    }
    let e = big.log2().floor() as i32;
    // σ = 2^-e, kept as two factors so that neither under- nor overflows.
    let (s1, s2) = (pow2(-(e / 2)), pow2(-(e - e / 2)));
    let mut am = vec![0.0; n * n];
    let mut gm = vec![0.0; n * n];
    let mut qm = vec![0.0; n * n];
    for j in 0..n {
        for i in 0..n {
            am[i + j * n] = a[(i, j)] * s1 * s2;
            gm[i + j * n] = g[(i, j)] * gs * s1 * s2;
            qm[i + j * n] = q[(i, j)] * qs * s1 * s2;
        }
    }
    let mut w = square(&am, &gm, &qm, n);
    let w_norm = w.iter().map(|x| x * x).sum::<f64>().sqrt();
    pvl(&mut w, n);
    let mut nmat = vec![0.0; n * n];
    let m = 2 * n;
    for j in 0..n {
        for i in 0..=(j + 1).min(n - 1) {
            nmat[i + j * n] = w[i + j * m];
        }
    }
    let mu = francis(&mut nmat, n, Want::Eigenvalues).ok()?;
    // Back to the input's units: λ = √μ_scaled / σ.
    let unscale = 1.0 / (s1 * s2);
    let lambda: Vec<Complex64> = mu.iter().map(|z| z.sqrt() * unscale).collect();
    lambda
        .iter()
        .all(|l| l.re.is_finite() && l.im.is_finite())
        .then_some(HalfSpectrum {
            lambda,
            size: w_norm.sqrt() * unscale,
        })
}

/// Eigenvalues of `H = [a, g; q, −aᵀ]` below this multiple of [`HalfSpectrum::size`] are
/// not taken from H's square-reduced form: there λ's error ε‖H‖²/|λ| exceeds 1e-12‖H‖.
pub(crate) const TRUSTED_MIN: f64 = 1e-4;

/// The relative gap between the k-th and (k+1)-th largest |λ| of H⁻¹ that makes the split
/// between H's large and small eigenvalues unambiguous.
const SPLIT_GAP: f64 = 1e-3;

/// One eigenvalue λ (Re λ ≥ 0) of each pair ±λ of `H = [a, g; q, −aᵀ]`, each accurate to
/// about ε‖H‖ like a backward stable solver's, or `None` (then use one).
///
/// The eigenvalues with |λ| > [`TRUSTED_MIN`]·√‖H²‖ come from the square-reduced form of
/// H. The k others are the reciprocals of the k largest of H⁻¹, which is Hamiltonian too
/// and on whose large eigenvalues the same method is accurate: the k smallest |λ| of H are
/// the k largest of H⁻¹. `None` when H is numerically singular, when those k are not
/// clearly separated from the rest of H⁻¹'s spectrum, or when either reduction fails.
pub(crate) fn hamiltonian_half_spectrum(
    a: MatRef<'_, f64>,
    g: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
) -> Option<Vec<Complex64>> {
    let half = half_spectrum(a, g, q)?;
    let trusted = |l: &Complex64, size: f64| l.norm() > TRUSTED_MIN * size;
    let mut out: Vec<Complex64> = half
        .lambda
        .iter()
        .copied()
        .filter(|l| trusted(l, half.size))
        .collect();
    let k = half.lambda.len() - out.len();
    if k == 0 {
        return Some(out);
    }
    let n = a.nrows();
    let m = 2 * n;
    let mut h = vec![0.0; m * m];
    for j in 0..n {
        for i in 0..n {
            h[i + j * m] = a[(i, j)];
            h[i + (n + j) * m] = g[(i, j)];
            h[n + i + j * m] = q[(i, j)];
            h[n + i + (n + j) * m] = -a[(j, i)];
        }
    }
    let hi = invert(&h, m)?;
    // The Hamiltonian part of the computed inverse.
    let ai = faer::Mat::from_fn(n, n, |i, j| 0.5 * (hi[i + j * m] - hi[n + j + (n + i) * m]));
    let gi = faer::Mat::from_fn(n, n, |i, j| {
        0.5 * (hi[i + (n + j) * m] + hi[j + (n + i) * m])
    });
    let qi = faer::Mat::from_fn(n, n, |i, j| 0.5 * (hi[n + i + j * m] + hi[n + j + i * m]));
    let inv = half_spectrum(ai.as_ref(), gi.as_ref(), qi.as_ref())?;
    let mut big = inv.lambda.clone();
    big.sort_by(|x, y| y.norm().total_cmp(&x.norm()));
    if k < n && big[k - 1].norm() <= (1.0 + SPLIT_GAP) * big[k].norm() {
        return None;
    }
    for l in &big[..k] {
        if !trusted(l, inv.size) {
            return None;
        }
        out.push(l.inv());
    }
    Some(out)
}

/// The inverse of the column-major m × m matrix `h` by Gauss–Jordan elimination with
/// partial pivoting; `None` when a pivot is below ε·max|h| (numerically singular) or an
/// entry is not finite.
fn invert(h: &[f64], m: usize) -> Option<Vec<f64>> {
    let mut a = h.to_vec();
    let mut inv = vec![0.0; m * m];
    for i in 0..m {
        inv[i + i * m] = 1.0;
    }
    let big = a.iter().fold(0.0f64, |t, x| t.max(x.abs()));
    if !big.is_finite() || big == 0.0 {
        return None;
    }
    let tiny = f64::EPSILON * big;
    for col in 0..m {
        let (p, pv) = (col..m)
            .map(|r| (r, a[r + col * m].abs()))
            .fold((col, -1.0), |b, x| if x.1 > b.1 { x } else { b });
        if pv <= tiny {
            return None;
        }
        if p != col {
            for j in 0..m {
                a.swap(p + j * m, col + j * m);
                inv.swap(p + j * m, col + j * m);
            }
        }
        let d = 1.0 / a[col + col * m];
        for j in 0..m {
            a[col + j * m] *= d;
            inv[col + j * m] *= d;
        }
        for r in 0..m {
            let f = a[r + col * m];
            if r == col || f == 0.0 {
                continue;
            }
            for j in 0..m {
                a[r + j * m] -= f * a[col + j * m];
                inv[r + j * m] -= f * inv[col + j * m];
            }
        }
    }
    inv.iter().all(|x| x.is_finite()).then_some(inv)
}

/// 2^k for |k| ≤ 1023 (exact).
fn pow2(k: i32) -> f64 {
    2f64.powi(k)
}

/// W = H² (column-major, order 2n) for the column-major n × n blocks a, g, q.
fn square(a: &[f64], g: &[f64], q: &[f64], n: usize) -> Vec<f64> {
    let m = 2 * n;
    let mut w11 = vec![0.0; n * n];
    let mut ag = vec![0.0; n * n];
    let mut qa = vec![0.0; n * n];
    for j in 0..n {
        for k in 0..n {
            let (akj, gkj, qkj) = (a[k + j * n], g[k + j * n], q[k + j * n]);
            let (ak, gk, qk) = (
                &a[k * n..(k + 1) * n],
                &g[k * n..(k + 1) * n],
                &q[k * n..(k + 1) * n],
            );
            for i in 0..n {
                w11[i + j * n] += ak[i] * akj + gk[i] * qkj;
                ag[i + j * n] += ak[i] * gkj;
                qa[i + j * n] += qk[i] * akj;
            }
        }
    }
    let mut w = vec![0.0; m * m];
    for j in 0..n {
        for i in 0..n {
            w[i + j * m] = w11[i + j * n];
            w[n + i + (n + j) * m] = w11[j + i * n];
            // AG − GAᵀ = AG − (AG)ᵀ and QA − AᵀQ = QA − (QA)ᵀ: exactly skew.
            w[i + (n + j) * m] = ag[i + j * n] - ag[j + i * n];
            w[n + i + j * m] = qa[i + j * n] - qa[j + i * n];
        }
    }
    w
}

/// Reduces the skew-Hamiltonian W (column-major, order 2n) in place by orthogonal
/// symplectic similarities until its leading n × n block is upper Hessenberg and its
/// lower-left block is (numerically) zero.
fn pvl(w: &mut [f64], n: usize) {
    let m = 2 * n;
    let mut v = vec![0.0; n];
    let mut tmp = vec![0.0; m];
    for j in 0..n.saturating_sub(1) {
        let first = j + 1;
        let len = n - first;
        // (a) W₂₁(first.., j) → multiple of e_first.
        if len > 1 {
            if let Some((tau, alpha)) = reflector(&w[n + first + j * m..n + n + j * m], &mut v) {
                reflect_both(w, n, first, &v[..len], tau, j, &mut tmp);
                w[n + first + j * m] = alpha;
                for i in first + 1..n {
                    w[n + i + j * m] = 0.0;
                }
            }
        }
        // (b) rotation in the plane (first, n + first) zeroing W₂₁(first, j).
        let (x, y) = (w[first + j * m], w[n + first + j * m]);
        if y != 0.0 {
            let r = x.hypot(y);
            let (c, s) = (x / r, y / r);
            let (p, q) = (first, n + first);
            for col in j..m {
                let (u, z) = (w[p + col * m], w[q + col * m]);
                w[p + col * m] = c * u + s * z;
                w[q + col * m] = c * z - s * u;
            }
            for row in 0..m {
                let (u, z) = (w[row + p * m], w[row + q * m]);
                w[row + p * m] = c * u + s * z;
                w[row + q * m] = c * z - s * u;
            }
            w[p + j * m] = r;
            w[q + j * m] = 0.0;
        }
        // (c) W₁₁(first.., j) → multiple of e_first.
        if len > 1 {
            if let Some((tau, alpha)) = reflector(&w[first + j * m..n + j * m], &mut v) {
                reflect_both(w, n, first, &v[..len], tau, j, &mut tmp);
                w[first + j * m] = alpha;
                for i in first + 1..n {
                    w[i + j * m] = 0.0;
                }
            }
        }
        // Column j of W₂₁ above `first` is zero by skew symmetry; make it exact.
        for i in 0..first {
            w[n + i + j * m] = 0.0;
        }
    }
}

/// A Householder reflector `I − τvvᵀ` (v₀ = 1) mapping x to α e₀; writes v into `v` and
/// returns (τ, α), or `None` when x is already a multiple of e₀.
fn reflector(x: &[f64], v: &mut [f64]) -> Option<(f64, f64)> {
    let len = x.len();
    let big = x[1..].iter().fold(0.0f64, |m, t| m.max(t.abs()));
    if big == 0.0 {
        return None;
    }
    let big = big.max(x[0].abs());
    // Scaled by the largest magnitude so that Σx² cannot overflow.
    let norm = x.iter().map(|t| (t / big) * (t / big)).sum::<f64>().sqrt();
    let x0 = x[0] / big;
    let alpha = if x0 > 0.0 { -norm } else { norm };
    let v0 = x0 - alpha;
    v[0] = 1.0;
    for i in 1..len {
        v[i] = x[i] / big / v0;
    }
    let tau = -v0 / alpha;
    Some((tau, alpha * big))
}

/// `W ← D W D` with `D = diag(P, P)`, `P = I − τvvᵀ` acting on indices `first..n` of each
/// half; the left product skips the columns before `col0`, which are zero in those rows.
fn reflect_both(
    w: &mut [f64],
    n: usize,
    first: usize,
    v: &[f64],
    tau: f64,
    col0: usize,
    tmp: &mut [f64],
) {
    let m = 2 * n;
    for off in [0, n] {
        let r0 = off + first;
        for col in col0..m {
            let c = &mut w[r0 + col * m..r0 + v.len() + col * m];
            let s = tau * c.iter().zip(v).map(|(a, b)| a * b).sum::<f64>();
            for (ci, vi) in c.iter_mut().zip(v) {
                *ci -= s * vi;
            }
        }
    }
    for off in [0, n] {
        let c0 = off + first;
        tmp.iter_mut().for_each(|t| *t = 0.0);
        for (k, vk) in v.iter().enumerate() {
            let col = &w[(c0 + k) * m..(c0 + k + 1) * m];
            for (t, x) in tmp.iter_mut().zip(col) {
                *t += x * vk;
            }
        }
        for (k, vk) in v.iter().enumerate() {
            let s = tau * vk;
            let col = &mut w[(c0 + k) * m..(c0 + k + 1) * m];
            for (x, t) in col.iter_mut().zip(tmp.iter()) {
                *x -= t * s;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::Mat;

    fn lcg(seed: &mut u64) -> f64 {
        *seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((*seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }

    fn random_blocks(n: usize, seed: &mut u64) -> (Mat<f64>, Mat<f64>, Mat<f64>) {
        let a = Mat::from_fn(n, n, |_, _| lcg(seed));
        let g0 = Mat::from_fn(n, n, |_, _| lcg(seed));
        let q0 = Mat::from_fn(n, n, |_, _| lcg(seed));
        let g = Mat::from_fn(n, n, |i, j| g0[(i, j)] + g0[(j, i)]);
        let q = Mat::from_fn(n, n, |i, j| q0[(i, j)] + q0[(j, i)]);
        (a, g, q)
    }

    fn hamiltonian(a: &Mat<f64>, g: &Mat<f64>, q: &Mat<f64>) -> Mat<f64> {
        let n = a.nrows();
        Mat::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
            (true, true) => a[(i, j)],
            (true, false) => g[(i, j - n)],
            (false, true) => q[(i - n, j)],
            (false, false) => -a[(j - n, i - n)],
        })
    }

    /// Every computed λ and −λ is within the method's error bound of an eigenvalue of H
    /// from faer's general solver, and the multiset {±λ} matches H's spectrum in size.
    #[test]
    fn half_spectrum_matches_the_unstructured_eigenvalues() {
        let mut seed = 11u64;
        for n in 1..=12 {
            for _ in 0..8 {
                let (a, g, q) = random_blocks(n, &mut seed);
                let h = hamiltonian(&a, &g, &q);
                let full: Vec<Complex64> = h
                    .eigenvalues()
                    .expect("faer eigenvalues")
                    .iter()
                    .map(|z| Complex64::new(z.re, z.im))
                    .collect();
                let half = half_spectrum(a.as_ref(), g.as_ref(), q.as_ref()).expect("converges");
                assert_eq!(half.lambda.len(), n);
                for l in &half.lambda {
                    assert!(l.re >= 0.0);
                    // ε‖H‖²/|λ| with a factor for n and the eigenvalue's conditioning.
                    let tol = 1e-12 * n as f64 * half.size * half.size / l.norm().max(1e-3);
                    for target in [*l, -*l] {
                        let d = full
                            .iter()
                            .map(|f| (f - target).norm())
                            .fold(f64::INFINITY, f64::min);
                        assert!(d <= tol, "n = {n}: λ = {target}, distance {d:e} > {tol:e}");
                    }
                }
            }
        }
    }

    /// H = [0, 1; −ω², 0] ⊕ … has the eigenvalues ±iω exactly; N's are −ω², real, so the
    /// crossings come out exactly imaginary.
    #[test]
    fn an_undamped_oscillator_has_exactly_imaginary_roots() {
        // A = 0, G = I, Q = −diag(ω²): H² = diag(−ω², …) ⊕ same.
        let om = [0.5, 3.0, 40.0];
        let n = om.len();
        let a = Mat::<f64>::zeros(n, n);
        let g = Mat::<f64>::identity(n, n);
        let q = Mat::from_fn(n, n, |i, j| if i == j { -om[i] * om[i] } else { 0.0 });
        let half = half_spectrum(a.as_ref(), g.as_ref(), q.as_ref()).unwrap();
        let mut got: Vec<f64> = half
            .lambda
            .iter()
            .map(|l| {
                assert!(l.re.abs() < f64::MIN_POSITIVE, "{l}");
                l.im
            })
            .collect();
        got.sort_by(f64::total_cmp);
        for (x, w) in got.iter().zip(om) {
            approx::assert_relative_eq!(*x, w, max_relative = 1e-14);
        }
    }

    /// Entries near the ends of the exponent range are scaled, not overflowed.
    #[test]
    fn extreme_scales_are_exact_powers_of_two() {
        let mut seed = 5u64;
        let (a, g, q) = random_blocks(4, &mut seed);
        let base = half_spectrum(a.as_ref(), g.as_ref(), q.as_ref()).unwrap();
        for s in [1e-200, 1e200] {
            let sc = |m: &Mat<f64>| Mat::from_fn(4, 4, |i, j| m[(i, j)] * s);
            let h = half_spectrum(sc(&a).as_ref(), sc(&g).as_ref(), sc(&q).as_ref()).unwrap();
            for (x, y) in h.lambda.iter().zip(&base.lambda) {
                approx::assert_relative_eq!(
                    (x / s).re,
                    y.re,
                    epsilon = 1e-12,
                    max_relative = 1e-12
                );
                approx::assert_relative_eq!(
                    (x / s).im,
                    y.im,
                    epsilon = 1e-12,
                    max_relative = 1e-12
                );
            }
        }
    }

    /// A pair ±λ with |λ| ≈ 1e-7‖H‖: from H² alone it would carry an error near
    /// ε‖H‖²/|λ| ≈ 1e-9‖H‖; through H⁻¹ every eigenvalue is within 1e-12‖H‖ of faer's.
    #[test]
    fn small_eigenvalues_come_from_the_inverse() {
        let mut seed = 23u64;
        let n = 5;
        let t = Mat::from_fn(n, n, |i, j| {
            f64::from(u8::from(i == j)) + 0.3 * lcg(&mut seed)
        });
        let ti = faer::linalg::solvers::DenseSolveCore::inverse(&t.as_ref().partial_piv_lu());
        let d = [1e-7, -2.0, 0.5, 3.0, -1.5];
        let a = &t * Mat::from_fn(n, n, |i, j| if i == j { d[i] } else { 0.0 }) * &ti;
        let (_, _, q0) = random_blocks(n, &mut seed);
        // With G = 0 the spectrum is exactly ±d. Q is small so that the pair ±1e-7 is
        // well conditioned: a perturbation δ of the G block moves it by about δ‖Q‖/2e-7.
        let g = Mat::<f64>::zeros(n, n);
        let q = Mat::from_fn(n, n, |i, j| 1e-4 * q0[(i, j)]);
        let h = hamiltonian(&a, &g, &q);
        let full: Vec<Complex64> = h
            .eigenvalues()
            .unwrap()
            .iter()
            .map(|z| Complex64::new(z.re, z.im))
            .collect();
        let plain = half_spectrum(a.as_ref(), g.as_ref(), q.as_ref()).unwrap();
        let smallest = plain
            .lambda
            .iter()
            .map(|l| l.norm())
            .fold(f64::INFINITY, f64::min);
        assert!(
            smallest < TRUSTED_MIN * plain.size,
            "the test needs a small pair"
        );
        let half = hamiltonian_half_spectrum(a.as_ref(), g.as_ref(), q.as_ref()).unwrap();
        assert_eq!(half.len(), n);
        let hn = h.norm_l2();
        for l in &half {
            for target in [*l, -*l] {
                let dist = full
                    .iter()
                    .map(|f| (f - target).norm())
                    .fold(f64::INFINITY, f64::min);
                assert!(dist <= 1e-12 * hn, "λ = {target}: distance {dist:e}");
            }
        }
    }

    #[test]
    fn a_singular_hamiltonian_is_left_to_the_general_solver() {
        let a = Mat::from_fn(3, 3, |i, j| if i == j { i as f64 } else { 0.0 });
        let z = Mat::<f64>::zeros(3, 3);
        assert!(hamiltonian_half_spectrum(a.as_ref(), z.as_ref(), z.as_ref()).is_none());
    }

    #[test]
    fn a_non_finite_entry_is_refused() {
        let mut g = Mat::<f64>::identity(2, 2);
        g[(0, 1)] = f64::NAN;
        let a = Mat::<f64>::zeros(2, 2);
        assert!(half_spectrum(a.as_ref(), g.as_ref(), g.as_ref()).is_none());
    }
}
