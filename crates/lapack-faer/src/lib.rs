//! Fortran-ABI BLAS/LAPACK routines implemented on [faer], so that clarabel's SDP cones link
//! and solve with no native BLAS/LAPACK library.
//!
//! # Why this crate exists
//!
//! clarabel 0.11 (feature `sdp`) calls eight double-precision BLAS/LAPACK routines through the
//! `blas`/`lapack` crates, which declare them as `extern "C"` symbols with the Fortran calling
//! convention (`dgemm_`, …). Its own providers (`sdp-openblas`, `sdp-netlib`, …) either download
//! sources or need a Fortran compiler. Enabling clarabel with features
//! `["sdp", "blas-src", "lapack-src"]` and *no* provider feature links nothing, leaving the
//! symbols undefined; this crate defines them, computed by faer (single-threaded, `Par::Seq`).
//!
//! The operations are, column-major with leading dimensions `ld* ≥ rows`:
//!
//! | symbol | operation |
//! | --- | --- |
//! | [`dgemm_`] | C ← α·op(A)·op(B) + β·C |
//! | [`dsyrk_`] | C ← α·A·Aᵀ + β·C (or α·AᵀA + β·C), one triangle of C |
//! | [`dsyr2k_`] | C ← α·(A·Bᵀ + B·Aᵀ) + β·C (or α·(AᵀB + BᵀA) + β·C), one triangle |
//! | [`dpotrf_`] | A = L·Lᵀ or A = Uᵀ·U (Cholesky), in the referenced triangle |
//! | [`dpotrs_`] | solve A·X = B with the factor from `dpotrf_` |
//! | [`dsyevr_`] | A = Z·diag(w)·Zᵀ, w ascending (symmetric eigendecomposition) |
//! | [`dgesdd_`] | A = U·diag(s)·Vᵀ, s descending (SVD, divide-and-conquer interface) |
//! | [`dgesvd_`] | A = U·diag(s)·Vᵀ, s descending (SVD, QR-iteration interface) |
//!
//! # Usage
//!
//! Depend on this crate and *name it* somewhere in the final binary or library, otherwise rustc
//! does not link an otherwise unused crate and the symbols stay undefined at link time:
//!
//! ```
//! use s2c_lapack_faer as _; // defines dgemm_, dpotrf_, … for clarabel's `blas`/`lapack` crates
//!
//! use clarabel::algebra::CscMatrix;
//! use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
//!
//! // min t  s.t.  [[t, 1], [1, t]] ⪰ 0, optimum t = 1. clarabel's form is A·x + s = b with
//! // s = svec(X) = (X₀₀, √2·X₀₁, X₁₁) in the PSD triangle cone.
//! let p = CscMatrix::<f64>::zeros((1, 1));
//! let a = CscMatrix::new_from_triplets(3, 1, vec![0, 2], vec![0, 0], vec![-1.0, -1.0]);
//! let b = [0.0, std::f64::consts::SQRT_2, 0.0];
//! let cones = [SupportedConeT::PSDTriangleConeT(2)];
//! let settings = DefaultSettings { verbose: false, ..DefaultSettings::default() };
//! let mut solver = DefaultSolver::new(&p, &[1.0], &a, &b, &cones, settings).unwrap();
//! solver.solve();
//! assert_eq!(solver.solution.status, SolverStatus::Solved);
//! assert!((solver.solution.x[0] - 1.0).abs() < 1e-7);
//! ```
//!
//! with clarabel enabled as `clarabel = { version = "0.11.1", default-features = false,
//! features = ["sdp", "blas-src", "lapack-src"] }` (no provider feature on `blas-src` /
//! `lapack-src`, so they link nothing).
//!
//! The crate has no side effects beyond defining these symbols (no global state but a per-thread
//! scratch buffer, no threads, no output, no build script), so it can be an optional dependency.
//! A crate that offers a system BLAS instead would write, for example:
//!
//! ```toml
//! [dependencies]
//! s2c-lapack-faer = { workspace = true, optional = true }
//!
//! [features]
//! default = ["faer-blas"]
//! faer-blas = ["dep:s2c-lapack-faer"]
//! system-blas = ["clarabel/sdp-openblas"]   # mutually exclusive with faer-blas
//! ```
//!
//! and `#[cfg(feature = "faer-blas")] use s2c_lapack_faer as _;` in its `lib.rs`. Do not link
//! this crate together with a *static* native BLAS/LAPACK (duplicate symbols); with a shared one
//! the definitions here take precedence for the executable.
//!
//! ## Which symbols, and a linking caveat
//!
//! clarabel's compiled code *references* 22 routines (the eleven of its `BlasFloatT` trait —
//! also `dgemv_`, `dsymv_`, `dgesv_` — each in `s` and `d` precision), but an `f64` solver only
//! *reaches* the eight above: the linker's dead-section removal (`--gc-sections`, rustc's
//! default) drops the rest before resolving symbols. Building with `-C link-dead-code` (for
//! example cargo-tarpaulin's default) keeps them and the link fails with those 14 undefined.
//!
//! # Argument coverage
//!
//! Integers are LP64 `i32`; character arguments are single bytes, read case-insensitively; no
//! hidden Fortran string-length arguments (matching `blas-sys` 0.7 and `lapack-sys` 0.14).
//!
//! * `dgemm_`: `transa`, `transb` ∈ {N, T, C} (C = T for real data).
//! * `dsyrk_`, `dsyr2k_`: `uplo` ∈ {U, L}, `trans` ∈ {N, T, C}; the other triangle of C is never
//!   touched.
//! * `dpotrf_`, `dpotrs_`: `uplo` ∈ {U, L}.
//! * `dsyevr_`: `jobz` ∈ {N, V}, `range` ∈ {A, V, I}, `uplo` ∈ {U, L}. `abstol` is ignored
//!   (faer's own convergence criterion is used). `isuppz` is filled, when eigenvectors are
//!   requested and the pointer is non-null, with the 1-based first and last index of the non-zero
//!   entries of each returned eigenvector (LAPACK documents the same meaning).
//! * `dgesdd_`: `jobz` ∈ {A, S, O, N}. `dgesvd_`: `jobu`, `jobvt` ∈ {A, S, O, N}, not both O.
//!
//! Workspace: `work`/`iwork` are used only to answer a workspace query (`lwork = -1`, and for
//! `dsyevr_` also `liwork = -1`), which writes the value 1 (this implementation uses scratch
//! memory of its own: one buffer per thread, grown to the largest request and reused, since
//! clarabel calls these routines with the same small sizes every iteration), after argument
//! checking as in LAPACK. Any `lwork`/`liwork ≥ 1` is accepted.
//!
//! # Small-order kernels (on by default, per thread)
//!
//! For orders n ≤ 16, `dpotrf_` runs an unblocked Cholesky (LAPACK's DPOTF2 order) and
//! `dsyevr_` with `jobz` = N a Householder tridiagonalisation and implicit QL, instead of
//! faer. At the sizes of clarabel's PSD cones they take a fraction of the instructions of
//! faer's blocked algorithms, with the same backward-error bounds (tested against the same
//! references). They round differently, so clarabel's iterates differ in the last digits;
//! [`set_small_kernels`]`(false)` restores faer's path on the calling thread (the tests run
//! both).
//!
//! Differences from reference LAPACK that callers may notice: the input matrix `A` of
//! `dsyevr_`, `dgesdd_` and `dgesvd_` is left unchanged (LAPACK leaves it destroyed, so no caller
//! can rely on its content) except where `jobz`/`jobu`/`jobvt` = O asks for the output to be
//! written there; a non-finite entry in the referenced part of `A` is rejected with `info` = −(position
//! of `A`) (`dgesdd_` does the same for NaN in LAPACK); after a failed `dpotrf_` (`info > 0`) the
//! matrix is left unchanged rather than partially factored.
//!
//! # Errors and panics
//!
//! LAPACK routines report an illegal argument *i* as `info = -i` and numerical failure as
//! `info > 0`: `dpotrf_` returns the order of the leading minor that is not positive definite;
//! `dsyevr_`/`dgesdd_`/`dgesvd_` return a positive value when faer's iteration does not converge.
//! No routine panics across the FFI boundary: each body runs inside
//! [`std::panic::catch_unwind`] and a caught panic (which would indicate a bug here) is reported
//! as `info` = [`INTERNAL_ERROR`] (the default panic hook still prints its message). With
//! `panic = "abort"` such a bug would abort instead.
//!
//! BLAS routines have no `info`. Where reference BLAS would call `XERBLA` (illegal argument,
//! including a null pointer for a referenced argument) these return without touching `C`; a
//! caught panic likewise leaves `C` in an unspecified but memory-safe state.
//!
//! # The triangle pitfall
//!
//! LAPACK's `dpotrf_` reads and writes only the triangle named by `uplo`; clarabel stores other
//! data in the opposite triangle and relies on it surviving. faer's in-place Cholesky uses the
//! whole square as workspace, so [`dpotrf_`] copies the referenced triangle out, factors the
//! copy, and writes back only that triangle. `dsyrk_`/`dsyr2k_` write only their triangle of C.
//! When β = 0, C is never read (NaN in C does not propagate), as in reference BLAS; when α = 0,
//! A and B are never read.
//!
//! # References
//!
//! * E. Anderson et al., *LAPACK Users' Guide*, 3rd ed., SIAM, 1999 — argument conventions,
//!   `info` codes, workspace queries; the routine documentation of DGEMM, DSYRK, DSYR2K, DPOTRF,
//!   DPOTRS, DSYEVR, DGESDD, DGESVD in reference LAPACK 3.x.
//! * J. J. Dongarra, J. Du Croz, S. Hammarling, I. S. Duff, "A set of level 3 basic linear algebra
//!   subprograms", *ACM TOMS* 16(1), 1990.
//! * S. El Kazdadi, *faer* 0.24 — the dense linear algebra used for every computation here.
//! * P. J. Goulart, Y. Chen, *Clarabel: An interior-point solver for conic programs with
//!   quadratic objectives*, 2024 — the consumer of these routines.
#![warn(missing_docs)]

mod blas;
mod lapack;
mod util;

pub use blas::{dgemm_, dsyr2k_, dsyrk_};
pub use lapack::{dgesdd_, dgesvd_, dpotrf_, dpotrs_, dsyevr_};

thread_local! {
    static SMALL_KERNELS: std::cell::Cell<bool> = const { std::cell::Cell::new(true) };
}

/// Chooses, for the calling thread, between the small-order kernels (`true`, the default)
/// and faer for orders n ≤ 16 in `dpotrf_` and eigenvalue-only `dsyevr_` (crate docs).
///
/// ```
/// s2c_lapack_faer::set_small_kernels(false);
/// assert!(!s2c_lapack_faer::small_kernels());
/// s2c_lapack_faer::set_small_kernels(true);
/// ```
pub fn set_small_kernels(on: bool) {
    SMALL_KERNELS.with(|c| c.set(on));
}

/// Whether the calling thread uses the small-order kernels (see [`set_small_kernels`]).
pub fn small_kernels() -> bool {
    SMALL_KERNELS.with(std::cell::Cell::get)
}

/// `info` value reported by a LAPACK routine when its body panicked (a bug in this crate).
///
/// Positive, like LAPACK's numerical-failure codes, and larger than any valid matrix order.
pub const INTERNAL_ERROR: i32 = i32::MAX;
