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
//! ε‖H‖² (the error of forming the square, which for a non-normal H is far larger than
//! ε‖H²‖), so λ = √μ only to about ε‖H‖²/|λ| (Van Loan 1984), poor for |λ| ≪ ‖H‖.
//! [`HalfSpectrum::size`] is therefore √max(‖H²‖_F, ‖H‖_F²), and
//! [`hamiltonian_half_spectrum`] answers only when every |λ| > [`TRUSTED_MIN`]·size, or
//! for a real λ > [`REAL_TRUSTED_MIN`]·size ([`is_trusted`]). A real eigenvalue of N stays
//! real under small real perturbations, so an isolated crossing of the imaginary axis
//! (μ < 0) is not lost; μ near 0, and ill-conditioned eigenvalues, are what the
//! thresholds guard against. With the threshold at 1e-4 and the size √‖H²‖ a review's
//! replica lost crossings that the unstructured solver finds on strongly non-normal loops
//! (66 of 900 level tests); with the size above, 1 of 600 at 1e-4 and none of 1500 at
//! 1e-3, the value used.
//!
//! Before squaring, G and Q are balanced, `H ← diag(tI, I)⁻¹ H diag(tI, I) =
//! [A, G/t; tQ, −Aᵀ]` with t a power of two near √(‖G‖/‖Q‖) (a similarity that keeps H
//! Hamiltonian and the product GQ fixed, and equalises ‖G/t‖ and ‖tQ‖), and H is scaled
//! by a power of two to entries of order one. Both are exact.
//!
//! # References
//! - C. F. Van Loan, "A symplectic method for approximating all the eigenvalues of a
//!   Hamiltonian matrix", *Linear Algebra Appl.* 61, 1984.
//! - P. Benner, D. Kressner, V. Mehrmann, "Skew-Hamiltonian and Hamiltonian eigenvalue
//!   problems: theory, algorithms and applications", *Proc. Conference on Applied
//!   Mathematics and Scientific Computing*, Springer, 2005 (the PVL decomposition).
//! - SLICOT `MB04ZD` and `MB03SD` (the square-reduced form and its eigenvalues).

use num_complex::Complex64;

use crate::schur::{francis, Want};

/// One eigenvalue of each pair ±λ of a Hamiltonian matrix.
#[derive(Debug, Clone)]
pub(crate) struct HalfSpectrum {
    /// The principal square roots √μ (Re λ ≥ 0) of the eigenvalues μ of N, in the units of
    /// the input.
    pub lambda: Vec<Complex64>,
    /// √max(‖W‖_F, ‖H‖_F²) of the balanced H, in the units of the input: λ is accurate to
    /// about `ε·size²/|λ|` (times its condition number).
    pub size: f64,
}

/// The eigenvalues of `H = [a, g; q, −aᵀ]` (g and q symmetric, all n × n and
/// column-major), one of each pair ±λ. `None` when an entry is not finite or the Francis
/// iteration on N does not converge, so that the caller can use another solver.
pub(crate) fn half_spectrum(a: &[f64], g: &[f64], q: &[f64], n: usize) -> Option<HalfSpectrum> {
    debug_assert!(a.len() == n * n && g.len() == n * n && q.len() == n * n);
    if n == 0 {
        return Some(HalfSpectrum {
            lambda: Vec::new(),
            size: 0.0,
        });
    }
    let finite = |m: &[f64]| m.iter().all(|x| x.is_finite());
    if !(finite(a) && finite(g) && finite(q)) {
        return None;
    }
    let max_abs = |m: &[f64]| m.iter().fold(0.0f64, |t, x| t.max(x.abs()));
    let (a_max, g_max, q_max) = (max_abs(a), max_abs(g), max_abs(q));
    // t = 2^k ≈ √(‖G‖/‖Q‖); G/t and tQ.
    let k = balancing_power(g, q);
    let (gs, qs) = (pow2(-k), pow2(k));
    let big = a_max.max(g_max * gs).max(q_max * qs);
    if big == 0.0 {
        return Some(HalfSpectrum {
            lambda: vec![Complex64::new(0.0, 0.0); n],
            size: 0.0,
        });
    }
    let e = big.log2().floor() as i32;
    // σ = 2^-e, kept as two factors so that neither under- nor overflows.
    let (s1, s2) = (pow2(-(e / 2)), pow2(-(e - e / 2)));
    let (nn, m) = (n * n, 2 * n);
    // One allocation: the scaled blocks, three products, W, N and the reduction's scratch.
    let mut buf = vec![0.0; 11 * nn + 3 * n];
    let (blocks, rest) = buf.split_at_mut(3 * nn);
    let (products, rest) = rest.split_at_mut(3 * nn);
    let (w, rest) = rest.split_at_mut(4 * nn);
    let (nmat, scratch) = rest.split_at_mut(nn);
    for (dst, (src, f)) in blocks
        .chunks_exact_mut(nn)
        .zip([(a, 1.0), (g, gs), (q, qs)])
    {
        for (x, y) in dst.iter_mut().zip(src) {
            *x = y * f * s1 * s2;
        }
    }
    let (sa, rest) = blocks.split_at(nn);
    let (sg, sq) = rest.split_at(nn);
    square(sa, sg, sq, n, products, w);
    // The error scale is ‖H‖², not ‖H²‖, which is far smaller for a non-normal H (an H⁻¹
    // next to a singular H is): max(‖H²‖_F, ‖H‖_F²) of the balanced, scaled H.
    let fro2 = |m: &[f64]| m.iter().map(|x| x * x).sum::<f64>();
    let h2 = 2.0 * fro2(sa) + fro2(sg) + fro2(sq);
    let w_norm = fro2(w).sqrt().max(h2);
    pvl(w, n, scratch);
    for j in 0..n {
        let top = (j + 2).min(n);
        nmat[j * n..j * n + top].copy_from_slice(&w[j * m..j * m + top]);
    }
    let mu = francis(nmat, n, Want::Eigenvalues).ok()?;
    // Back to the input's units: λ = √μ_scaled · 2^e, by two exact factors (1/σ would
    // overflow for entries below 2^-1023).
    let (u1, u2) = (pow2(e / 2), pow2(e - e / 2));
    let lambda: Vec<Complex64> = mu.iter().map(|&z| principal_sqrt(z) * u1 * u2).collect();
    lambda
        .iter()
        .all(|l| l.re.is_finite() && l.im.is_finite())
        .then_some(HalfSpectrum {
            lambda,
            size: w_norm.sqrt() * u1 * u2,
        })
}

/// The square root with Re ≥ 0, from |z| without the polar form (`Complex::sqrt` goes
/// through atan2, sin and cos); exactly imaginary for a real negative z.
fn principal_sqrt(z: Complex64) -> Complex64 {
    let (a, b) = (z.re, z.im);
    if a == 0.0 && b == 0.0 {
        return Complex64::new(0.0, 0.0);
    }
    let r = a.hypot(b);
    if a >= 0.0 {
        let t = (0.5 * (r + a)).sqrt();
        Complex64::new(t, b / (2.0 * t))
    } else {
        let t = (0.5 * (r - a)).sqrt();
        Complex64::new(b.abs() / (2.0 * t), t.copysign(b))
    }
}

/// Eigenvalues of `H = [a, g; q, −aᵀ]` below this multiple of [`HalfSpectrum::size`] are
/// not taken from H's square-reduced form: there λ's error ε‖H‖²/|λ| exceeds 1e-13‖H‖
/// (see the module docs for why not 1e-4).
pub(crate) const TRUSTED_MIN: f64 = 1e-3;

/// One eigenvalue λ (Re λ ≥ 0) of each pair ±λ of `H = [a, g; q, −aᵀ]` (column-major
/// n × n blocks) when every one has |λ| > [`TRUSTED_MIN`]·size, so that the square-reduced
/// method's error ε‖H‖²/|λ| stays within 1e3 times a backward stable solver's ε‖H‖;
/// `None` otherwise (then use a backward stable solver), or when the reduction fails.
///
/// An earlier version refined the few small pairs by inverse iteration on H from their
/// square-reduced estimates. A review found it accepted the Rayleigh quotient at the
/// estimate (a point of the pseudospectrum, 0.4 % from the eigenvalue next to two
/// coalescing crossings) and could return both members of one pair, so that a crossing
/// was lost and the norm came out up to 1e-5 low (test
/// `a_slow_peak_just_above_a_fast_one_is_not_missed` in `crate::hinf`); those cases now
/// go to the unstructured solver.
pub(crate) fn hamiltonian_half_spectrum(
    a: &[f64],
    g: &[f64],
    q: &[f64],
    n: usize,
) -> Option<Vec<Complex64>> {
    let half = half_spectrum(a, g, q, n)?;
    let lambda = &half.lambda;
    (0..lambda.len())
        .all(|i| is_trusted(lambda, i, half.size))
        .then_some(half.lambda)
}

/// Whether the square-reduced estimate `lambda[i]` = √μ is trusted, for
/// [`HalfSpectrum::size`] s: |λ| > [`TRUSTED_MIN`]·s, or λ real (μ > 0 a real eigenvalue
/// of N) with |λ| > [`REAL_TRUSTED_MIN`]·s and no other μ_j = λ_j² within |μ| of μ.
///
/// A real μ is an eigenvalue of the real N, so it moves along the real axis under N's
/// perturbation of about κ·ε·s² (κ its condition number in N); it can become a crossing
/// (μ < 0) only if that exceeds μ itself. At |λ| = 1e-4·s, μ = 1e-8·s² = 4.5e7·ε·s². The
/// level tests of the tests below met κ up to about 7e4: with the real floor at 1e-6 a
/// crossing at ω = 0.0035 came out as the real λ = 0.0038 = 2.8e-6·s, and at 3e-6 one
/// at ω ≈ 0 (levels at σ_max(G(0))); at 1e-5 and 1e-4 none was lost, and 1e-4 keeps a
/// margin of 30 over the first failure. A large κ comes from a near-defective cluster;
/// a review found κ up to 1e7 (κ·ε·s² up to 63 μ) on nearly defective chains of slow
/// real poles, which other gates happened to decline, hence the gap condition: no other
/// eigenvalue of N within |μ|. A slow real pole next to fast lightly damped modes in a
/// companion basis (‖H‖ ≈ ω², |λ| ≈ 1) is such an isolated pair. Complex and imaginary λ
/// near zero are pairs about to coalesce, whose error grows like the square root of the
/// perturbation: they keep the stricter [`TRUSTED_MIN`].
pub(crate) fn is_trusted(lambda: &[Complex64], i: usize, size: f64) -> bool {
    let l = lambda[i];
    if l.norm() > TRUSTED_MIN * size {
        return true;
    }
    if !above_floor(l, size) {
        return false;
    }
    let mu = l * l;
    lambda
        .iter()
        .enumerate()
        .all(|(j, x)| j == i || (x * x - mu).norm() > mu.norm())
}

/// Whether λ is above [`is_trusted`]'s floor for its kind: |λ| > [`TRUSTED_MIN`]·size, or
/// for a real λ |λ| > [`REAL_TRUSTED_MIN`]·size (the gap condition aside).
pub(crate) fn above_floor(lambda: Complex64, size: f64) -> bool {
    let floor = if lambda.im == 0.0 {
        REAL_TRUSTED_MIN
    } else {
        TRUSTED_MIN
    };
    lambda.norm() > floor * size
}

/// The trusted floor of [`is_trusted`] for a real λ.
pub(crate) const REAL_TRUSTED_MIN: f64 = 1e-4;

/// ‖H‖_F of `H = [a, g; q, −aᵀ]` after the balancing of G and Q that [`half_spectrum`]
/// applies, `√(2‖a‖² + 2‖g‖‖q‖)`: the scale of its error bound, known before the reduction.
pub(crate) fn balanced_norm(a: &[f64], g: &[f64], q: &[f64]) -> f64 {
    let fa = frobenius(a);
    (2.0 * fa * fa + 2.0 * frobenius(g) * frobenius(q)).sqrt()
}

/// The k of the balancing `[A, G/t; tQ, −Aᵀ]`, t = 2^k ≈ √(‖G‖_F/‖Q‖_F) (0 when either
/// block is zero or a norm is not finite), for column-major blocks.
pub(crate) fn balancing_power(g: &[f64], q: &[f64]) -> i32 {
    let (gn, qn) = (frobenius(g), frobenius(q));
    if gn > 0.0 && qn > 0.0 && gn.is_finite() && qn.is_finite() {
        // Clamped so that 2^±k stays representable.
        ((0.5 * (gn.log2() - qn.log2())).round() as i32).clamp(-1000, 1000)
    } else {
        0
    }
}

/// Symplectic balancing of `H = [a, g; q, −aᵀ]` in place: the similarity
/// `diag(D, D⁻¹)⁻¹ H diag(D, D⁻¹) = [D⁻¹AD, D⁻¹GD⁻¹; DQD, −(D⁻¹AD)ᵀ]`, D diagonal with
/// powers of two, so that H stays Hamiltonian, the blocks symmetric, and the eigenvalues
/// are those of the input exactly (scaling by 2^k commutes with rounding).
///
/// Parlett and Reinsch's iteration on the pairs (k, n + k) of indices (Benner 2001): d_k
/// multiplies column k of A and Q and divides row k of A and G, so the 1-norms c of
/// column k (A off the diagonal, and Q) and r of row k (A off the diagonal, and G) become
/// c·d_k and r/d_k; d_k = 2^j with c·2^j ≈ r/2^j, kept only where c + r falls by 5 %
/// (LAPACK's `dgebal` rule), and |j| ≤ [`BALANCE_MAX_POWER`] in all. States in very
/// different units (a graded A: on HF2D14's loop ‖H‖_F fell from 1.0·10⁷ to 4.2·10⁶) give a
/// smaller ‖H‖, and with it a smaller rounding error of either eigenvalue solver and a
/// lower trusted floor of the square-reduced method. A rotated basis is not diagonal
/// scaling; for that `crate::hinf` goes to the Schur basis first. SLICOT's
/// AB13DD does the same: it asks MB03XD for the Hamiltonian's eigenvalues with
/// `BALANC = 'Both'` (permutation and this scaling, MB04DD).
///
/// # References
/// - B. N. Parlett, C. Reinsch, "Balancing a matrix for calculation of eigenvalues and
///   eigenvectors", *Numer. Math.* 13, 1969.
/// - P. Benner, "Symplectic balancing of Hamiltonian matrices", *SIAM J. Sci. Comput.*
///   22(5), 2001 (SLICOT `MB04DD`).
pub(crate) fn symplectic_balance(a: &mut [f64], g: &mut [f64], q: &mut [f64], n: usize) {
    debug_assert!(a.len() == n * n && g.len() == n * n && q.len() == n * n);
    let mut power = vec![0i32; n];
    for _sweep in 0..BALANCE_SWEEPS {
        let mut changed = false;
        for k in 0..n {
            let (mut c, mut r) = (0.0f64, 0.0f64);
            for i in 0..n {
                if i != k {
                    c += a[i + k * n].abs();
                    r += a[k + i * n].abs();
                }
                c += q[i + k * n].abs();
                r += g[k + i * n].abs();
            }
            if !(c > 0.0 && r > 0.0 && c.is_finite() && r.is_finite()) {
                continue;
            }
            let Some(j) = balance_power(c, r, power[k], BALANCE_MAX_POWER) else {
                continue;
            };
            let f = pow2(j);
            power[k] += j;
            changed = true;
            let fi = pow2(-j);
            let (f2, fi2) = (pow2(2 * j), pow2(-2 * j));
            for i in 0..n {
                if i != k {
                    a[i + k * n] *= f;
                    a[k + i * n] *= fi;
                    q[i + k * n] *= f;
                    q[k + i * n] *= f;
                    g[i + k * n] *= fi;
                    g[k + i * n] *= fi;
                }
            }
            q[k + k * n] *= f2;
            g[k + k * n] *= fi2;
        }
        if !changed {
            break;
        }
    }
}

/// One step of Parlett and Reinsch's balancing for an index whose column and row norms
/// (1-norms, positive and finite) are `c` and `r`: the power j of the factor 2^j with
/// c·2^j ≈ r·2^-j, so that the index's total power `power + j` stays within ±`max`, or
/// `None` when j = 0 or c + r would not fall by 5 % (LAPACK's `dgebal` rule).
/// j = ⌊(e + 1)/2⌋ for r/c in [2^e, 2^(e+1)), from its exponent bits (log2 was a tenth of
/// the balancing's cost); an overflowing or vanishing quotient gives e = 1024 or −1023,
/// which the clamp bounds.
pub(crate) fn balance_power(c: f64, r: f64, power: i32, max: i32) -> Option<i32> {
    let e = ((((r / c).to_bits() >> 52) & 0x7ff) as i32) - 1023;
    let j = (e + 1).div_euclid(2).clamp(-max - power, max - power);
    if j == 0 {
        return None;
    }
    let f = pow2(j);
    (c * f + r / f < 0.95 * (c + r)).then_some(j)
}

/// Sweeps of [`symplectic_balance`] at most (it usually settles in two or three).
const BALANCE_SWEEPS: usize = 12;

/// The largest |j| of a factor 2^j of [`symplectic_balance`]: entries scale by at most
/// 2^(2j), far from over- or underflow for the finite blocks it is given.
const BALANCE_MAX_POWER: i32 = 64;

/// ‖m‖_F, scaled by the largest magnitude so that the squares cannot overflow.
fn frobenius(m: &[f64]) -> f64 {
    let big = m.iter().fold(0.0f64, |t, x| t.max(x.abs()));
    if big == 0.0 || !big.is_finite() {
        return big;
    }
    big * m.iter().map(|x| (x / big) * (x / big)).sum::<f64>().sqrt()
}

/// 2^k, exact wherever it is a normal number (by its bits for −1022 ≤ k ≤ 1023).
pub(crate) fn pow2(k: i32) -> f64 {
    if (-1022..=1023).contains(&k) {
        // The normal number with a zero mantissa and exponent k, exact.
        f64::from_bits(((1023 + k) as u64) << 52)
    } else {
        2f64.powi(k)
    }
}

/// `w ← H²` (column-major, order 2n, zeroed on entry) for the column-major n × n blocks
/// a, g, q; `products` (3n², zeroed) is scratch.
fn square(a: &[f64], g: &[f64], q: &[f64], n: usize, products: &mut [f64], w: &mut [f64]) {
    let m = 2 * n;
    let (w11, rest) = products.split_at_mut(n * n);
    let (ag, qa) = rest.split_at_mut(n * n);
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
    for j in 0..n {
        for i in 0..n {
            w[i + j * m] = w11[i + j * n];
            w[n + i + (n + j) * m] = w11[j + i * n];
            // AG − GAᵀ = AG − (AG)ᵀ and QA − AᵀQ = QA − (QA)ᵀ: exactly skew.
            w[i + (n + j) * m] = ag[i + j * n] - ag[j + i * n];
            w[n + i + j * m] = qa[i + j * n] - qa[j + i * n];
        }
    }
}

/// Reduces the skew-Hamiltonian W (column-major, order 2n) in place by orthogonal
/// symplectic similarities until its leading n × n block is upper Hessenberg and its
/// lower-left block is (numerically) zero; `scratch` has length 3n.
fn pvl(w: &mut [f64], n: usize, scratch: &mut [f64]) {
    let m = 2 * n;
    let (v, tmp) = scratch.split_at_mut(n);
    for j in 0..n.saturating_sub(1) {
        let first = j + 1;
        let len = n - first;
        // (a) W₂₁(first.., j) → multiple of e_first.
        if len > 1 {
            if let Some((tau, alpha)) = reflector(&w[n + first + j * m..n + n + j * m], v) {
                reflect_both(w, n, first, &v[..len], tau, j, tmp);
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
            if let Some((tau, alpha)) = reflector(&w[first + j * m..n + j * m], v) {
                reflect_both(w, n, first, &v[..len], tau, j, tmp);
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

    fn cm(m: &Mat<f64>) -> Vec<f64> {
        let n = m.nrows();
        (0..n * n).map(|k| m[(k % n, k / n)]).collect()
    }

    fn half(a: &Mat<f64>, g: &Mat<f64>, q: &Mat<f64>) -> Option<HalfSpectrum> {
        half_spectrum(&cm(a), &cm(g), &cm(q), a.nrows())
    }

    fn trusted(a: &Mat<f64>, g: &Mat<f64>, q: &Mat<f64>) -> Option<Vec<Complex64>> {
        hamiltonian_half_spectrum(&cm(a), &cm(g), &cm(q), a.nrows())
    }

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

    fn faer_eigenvalues(h: &Mat<f64>) -> Vec<Complex64> {
        h.eigenvalues()
            .expect("faer eigenvalues")
            .iter()
            .map(|z| Complex64::new(z.re, z.im))
            .collect()
    }

    /// The computed ±λ are matched one to one with the eigenvalues of H from faer's
    /// general solver, each within the method's error bound ε‖H‖²/|λ| (with a factor for
    /// n and the eigenvalue's conditioning).
    #[test]
    fn half_spectrum_matches_the_unstructured_eigenvalues() {
        let mut seed = 11u64;
        for n in 1..=12 {
            for _ in 0..8 {
                let (a, g, q) = random_blocks(n, &mut seed);
                let mut full = faer_eigenvalues(&hamiltonian(&a, &g, &q));
                let half = half(&a, &g, &q).expect("converges");
                assert_eq!(half.lambda.len(), n);
                for l in &half.lambda {
                    assert!(l.re >= 0.0);
                    let tol = 1e-12 * n as f64 * half.size * half.size / l.norm().max(1e-3);
                    for target in [*l, -*l] {
                        let (k, d) = full
                            .iter()
                            .map(|f| (f - target).norm())
                            .enumerate()
                            .fold((0, f64::INFINITY), |b, x| if x.1 < b.1 { x } else { b });
                        assert!(d <= tol, "n = {n}: λ = {target}, distance {d:e} > {tol:e}");
                        full.swap_remove(k);
                    }
                }
                assert!(full.is_empty());
            }
        }
    }

    /// The imaginary-axis crossings ω ≥ 0 by the level-set test of `crate::hinf`
    /// (|Re λ| ≤ 1e-6·max(|λ|, ‖A‖_F)).
    fn crossings(eig: &[Complex64], a: &Mat<f64>) -> Vec<f64> {
        let scale = a.norm_l2();
        eig.iter()
            .filter(|l| l.re.abs() <= 1e-6 * l.norm().max(scale))
            .map(|l| l.im.abs())
            .collect()
    }

    /// Whether every crossing of `reference` has one of `ours` within 1e-3 relative.
    fn none_missed(reference: &[f64], ours: &[f64], size: f64) -> bool {
        reference.iter().all(|w| {
            ours.iter()
                .any(|x| (w - x).abs() <= 1e-3 * w.max(1e-3 * size))
        })
    }

    /// How [`level_tests`] went: level tests tried, declined by the method, with at least
    /// one crossing, and answered with a real λ below the complex floor
    /// (`REAL_TRUSTED_MIN`·size < |λ| ≤ `TRUSTED_MIN`·size).
    #[derive(Debug, Default)]
    struct Counts {
        tried: usize,
        declined: usize,
        with_crossings: usize,
        real_rule: usize,
    }

    /// Level tests of 120 loops A = Q(D + cN)Qᵀ (n = 2..5, D lightly damped modes and
    /// real poles, N strictly upper triangular, c from 1 to 1e4), one or two inputs and
    /// outputs, at 0.3, 0.7 and 0.95 of the peak of σ_max on a grid; with `slow_real`
    /// also at 0.999 and 1.001 of σ_max(G(0)), with real poles from 1e-4 to 0.1, every
    /// other loop with one real pole, and c from 1 to 100.
    /// Asserts that every crossing faer's unstructured solver finds is found, unless the
    /// method declines.
    fn level_tests(mut seed: u64, slow_real: bool) -> Counts {
        let mut counts = Counts::default();
        for case in 0..120 {
            let n = 2 + case % 4;
            let mut d = Mat::<f64>::zeros(n, n);
            for i in 0..n {
                let e = if slow_real {
                    -2.5 + 1.5 * lcg(&mut seed)
                } else {
                    -1.0 + 2.0 * lcg(&mut seed)
                };
                d[(i, i)] = -(10f64.powf(e));
            }
            // With slow real poles, every other loop keeps its last pole real.
            let complex_states = if slow_real && case % 2 == 0 { n - 1 } else { n };
            let mut i = 0;
            while i + 1 < complex_states {
                let w = 10f64.powf(lcg(&mut seed));
                let z = 10f64.powf(-1.75 + 1.25 * lcg(&mut seed));
                d[(i, i)] = -z * w;
                d[(i + 1, i + 1)] = -z * w;
                d[(i, i + 1)] = w;
                d[(i + 1, i)] = -w;
                i += 2;
            }
            let c = if slow_real {
                10f64.powf(1.0 + lcg(&mut seed))
            } else {
                10f64.powf(2.0 + 2.0 * lcg(&mut seed))
            };
            let up = Mat::from_fn(n, n, |i, j| if j > i { c * lcg(&mut seed) } else { 0.0 });
            let rot = Mat::from_fn(n, n, |_, _| lcg(&mut seed)).qr().compute_Q();
            let a = &rot * (&d + &up) * rot.transpose();
            let b = Mat::from_fn(n, 1 + case % 2, |_, _| lcg(&mut seed));
            let cm_ = Mat::from_fn(1 + case / 2 % 2, n, |_, _| lcg(&mut seed));
            let sys = s2c_lti::StateSpace::new(
                a.clone(),
                b.clone(),
                cm_.clone(),
                Mat::zeros(cm_.nrows(), b.ncols()),
                s2c_lti::TimeDomain::Continuous,
            )
            .unwrap();
            let grid: Vec<f64> = (0..400)
                .map(|k| 10f64.powf(-4.0 + 7.0 * k as f64 / 399.0))
                .collect();
            let (Ok(sigma), Ok(dc)) = (
                crate::freq::sigma_max_response(&sys, &grid),
                crate::freq::sigma_max_at(&sys, 0.0),
            ) else {
                continue;
            };
            let peak = sigma.iter().copied().fold(0.0, f64::max);
            let mut levels = vec![0.3 * peak, 0.7 * peak, 0.95 * peak];
            if slow_real {
                levels.extend([0.999 * dc, 1.001 * dc]);
            }
            for gamma in levels {
                let g = &b * b.transpose() * faer::Scale(1.0 / gamma);
                let q = cm_.transpose() * &cm_ * faer::Scale(-1.0 / gamma);
                let h = hamiltonian(&a, &g, &q);
                let reference = crossings(&faer_eigenvalues(&h), &a);
                counts.tried += 1;
                counts.with_crossings += usize::from(!reference.is_empty());
                match trusted(&a, &g, &q) {
                    None => counts.declined += 1,
                    Some(lambda) => {
                        let size = half(&a, &g, &q).expect("converges").size;
                        counts.real_rule += usize::from(
                            lambda
                                .iter()
                                .any(|l| l.im == 0.0 && l.norm() <= TRUSTED_MIN * size),
                        );
                        let all: Vec<Complex64> = lambda.iter().flat_map(|l| [*l, -*l]).collect();
                        let ours = crossings(&all, &a);
                        assert!(
                            none_missed(&reference, &ours, h.norm_l2()),
                            "case {case}, γ = {gamma}: faer {reference:?}, ours {ours:?}"
                        );
                    }
                }
            }
        }
        eprintln!("{counts:?}");
        counts
    }

    /// Level-set Hamiltonians of strongly non-normal loops ([`level_tests`]): ‖H‖² is far
    /// above ‖H²‖, and a trust threshold scaled by √‖H²‖ lost crossings that the
    /// unstructured solver finds (a review's numpy replica: 66 of 900 level tests). Now
    /// every crossing faer's solver finds is found, or the method declines (`None`) and the
    /// caller uses faer's. With the real floor at 1e-6 instead of `REAL_TRUSTED_MIN` = 1e-4
    /// this lost a crossing at ω = 0.0035 (a real λ = 0.0038 = 2.8e-6·size: μ's condition
    /// number in N was about 7e4), at 3e-6 none.
    #[test]
    fn non_normal_hamiltonians_lose_no_crossing() {
        let counts = level_tests(2024, false);
        // The method must also be used, not only decline.
        assert!(counts.declined < counts.tried * 3 / 4, "{counts:?}");
    }

    /// [`level_tests`] with slow real poles and levels just below and above σ_max(G(0)),
    /// where H has a real or imaginary pair ±λ → 0: the real floor `REAL_TRUSTED_MIN` must
    /// lose no crossing, and be what lets the method answer in some of them.
    #[test]
    fn slow_real_pairs_lose_no_crossing() {
        let counts = level_tests(77, true);
        assert!(
            counts.real_rule > 0 && counts.with_crossings > 0,
            "{counts:?}"
        );
    }

    /// The review's case (bits of A, G, Q row by row, n = 5, ‖H‖_F ≈ 550): the pair
    /// ±0.0074177i had been returned as the real ±0.00043, a lost crossing.
    #[test]
    fn the_reviewed_lost_crossing_is_found_or_declined() {
        let rows = |v: &[u64]| Mat::from_fn(5, 5, |i, j| f64::from_bits(v[i * 5 + j]));
        let a = rows(&REVIEW_A);
        let g = rows(&REVIEW_G);
        let q = rows(&REVIEW_Q);
        let h = hamiltonian(&a, &g, &q);
        let reference = crossings(&faer_eigenvalues(&h), &a);
        assert!(
            reference.iter().any(|w| (w - 0.0074177).abs() < 1e-6),
            "{reference:?}"
        );
        if let Some(half) = trusted(&a, &g, &q) {
            let all: Vec<Complex64> = half.iter().flat_map(|l| [*l, -*l]).collect();
            assert!(none_missed(&reference, &crossings(&all, &a), h.norm_l2()));
        }
    }

    const REVIEW_A: [u64; 25] = [
        0xc04b342e5fbc4dc6,
        0x4052e6cfb09ee88a,
        0x404e8ff902aa0beb,
        0x4061834b4af003a4,
        0x403c6a0324368a4f,
        0x4065670e5d869b28,
        0x403435f23e962d0b,
        0xc05cf61da4197b30,
        0xc05845484a893c8b,
        0xc0521f90ae31ba7d,
        0xc049a38c5cab1468,
        0xc03e675f53fa23a5,
        0x4032f678d3f2762b,
        0xc01e602a7ea4802a,
        0x40309a515abbab5b,
        0xc056e8bf05ae2d63,
        0xc027602e7a031d98,
        0x4050ada8d29c85eb,
        0x405235a786cf9001,
        0x404a3727acf7926d,
        0xc058af371a039b25,
        0x405cde76692254df,
        0x4054df73b5faa5c2,
        0x40473e1923499fea,
        0xc04d570a987a0ed0,
    ];
    const REVIEW_G: [u64; 25] = [
        0x3dd80c006b1f4c7a,
        0x3dcc524419005b8d,
        0xbdf5db5b4118dd0b,
        0x3e01ee9318ebee03,
        0x3e09ba17e16f18ef,
        0x3dcc524419005b8d,
        0x3dc0ad8563be8bac,
        0xbde9bdf6848561e5,
        0x3df51e934d0ce8b7,
        0x3dfe4ccf13e1d7d8,
        0xbdf5db5b4118dd0b,
        0xbde9bdf6848561e5,
        0x3e13ddc55951e063,
        0xbe204c7f5a363ac2,
        0xbe276247453592c0,
        0x3e01ee9318ebee03,
        0x3df51e934d0ce8b7,
        0xbe204c7f5a363ac2,
        0x3e2abe72e7b1af59,
        0x3e332f4c0a0d4579,
        0x3e09ba17e16f18ef,
        0x3dfe4ccf13e1d7d8,
        0xbe276247453592c0,
        0x3e332f4c0a0d4579,
        0x3e3b863bc47e2d01,
    ];
    const REVIEW_Q: [u64; 25] = [
        0xbe516a6cbc52e215,
        0x3e41277fd75e1022,
        0x3e00e5a3384b2a76,
        0x3e459c88e8c0a612,
        0xbdd0680528a8e371,
        0x3e41277fd75e1022,
        0xbe30e59420ed572d,
        0xbdf0a4b49a133687,
        0xbe35497c690b1eca,
        0x3dc028f943de7ddb,
        0x3e00e5a3384b2a76,
        0xbdf0a4b49a133687,
        0xbdb064ce25c72c7d,
        0xbdf4f7c1c794c87b,
        0x3d7fd5dbba421088,
        0x3e459c88e8c0a612,
        0xbe35497c690b1eca,
        0xbdf4f7c1c794c87b,
        0xbe3ad16a89a6d309,
        0x3dc45be04bfd7de9,
        0xbdd0680528a8e371,
        0x3dc028f943de7ddb,
        0x3d7fd5dbba421088,
        0x3dc45be04bfd7de9,
        0xbd4ee92f491e7da6,
    ];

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
        let half = half(&a, &g, &q).unwrap();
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
        let base = half(&a, &g, &q).unwrap();
        for s in [1e-200, 1e200] {
            let sc = |m: &Mat<f64>| Mat::from_fn(4, 4, |i, j| m[(i, j)] * s);
            let h = half(&sc(&a), &sc(&g), &sc(&q)).unwrap();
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

    /// A pair ±λ with |λ| ≈ 1e-7‖H‖: from H² alone it carries an error near
    /// ε‖H‖²/|λ| ≈ 1e-9‖H‖ (measured here against faer), so the method declines; so it
    /// does for a singular H (a pair ±0).
    #[test]
    fn small_eigenvalues_make_the_method_decline() {
        let mut seed = 23u64;
        let n = 5;
        let t = Mat::from_fn(n, n, |i, j| {
            f64::from(u8::from(i == j)) + 0.3 * lcg(&mut seed)
        });
        let ti = faer::linalg::solvers::DenseSolveCore::inverse(&t.as_ref().partial_piv_lu());
        let d = [1e-7, -2.0, 0.5, 3.0, -1.5];
        let a = &t * Mat::from_fn(n, n, |i, j| if i == j { d[i] } else { 0.0 }) * &ti;
        let (_, _, q0) = random_blocks(n, &mut seed);
        // With G = 0 the spectrum is exactly ±d.
        let g = Mat::<f64>::zeros(n, n);
        let q = Mat::from_fn(n, n, |i, j| 1e-4 * q0[(i, j)]);
        let plain = half(&a, &g, &q).unwrap();
        let small =
            plain
                .lambda
                .iter()
                .copied()
                .fold(Complex64::new(f64::INFINITY, 0.0), |m, l| {
                    if l.norm() < m.norm() {
                        l
                    } else {
                        m
                    }
                });
        assert!(small.norm() < TRUSTED_MIN * plain.size);
        // The squared estimate is off by far more than a backward stable solver's error.
        assert!((small.norm() - 1e-7).abs() > 1e-12 * plain.size, "{small}");
        assert!(trusted(&a, &g, &q).is_none());
        let a = Mat::from_fn(3, 3, |i, j| if i == j { i as f64 } else { 0.0 });
        let z = Mat::<f64>::zeros(3, 3);
        assert!(trusted(&a, &z, &z).is_none());
    }

    #[test]
    fn a_non_finite_entry_is_refused() {
        let mut g = Mat::<f64>::identity(2, 2);
        g[(0, 1)] = f64::NAN;
        let a = Mat::<f64>::zeros(2, 2);
        assert!(half(&a, &g, &g).is_none());
    }
}
