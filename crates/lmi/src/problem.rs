//! An LMI problem and its lowering to clarabel's conic form.
//!
//! The problem is
//!
//! ```text
//! minimise  cᵀx
//! subject to  Fₖ(x) ⪰ 0          (each LMI, Fₖ affine and symmetric)
//!             aₗᵀx + bₗ ≥ 0       (scalar linear inequalities)
//! ```
//!
//! clarabel solves `min ½xᵀPx + qᵀx  s.t.  A x + s = b, s ∈ K`. Each LMI becomes one
//! `PSDTriangleConeT(m)` block whose slack is `s = svec(Fₖ(x))`: the upper triangle by
//! columns, `(0,0), (0,1), (1,1), (0,2), …`, with off-diagonal entries scaled by √2 so
//! that `⟨svec(U), svec(V)⟩ = tr(UV)` (clarabel's `mat_to_svec` in
//! `src/algebra/dense/matrix_math.rs`, and its `examples/rust/example_sdp.rs`). So for
//! `Fₖ(x) = F₀ + Σ xᵢ Fᵢ` the rows of `b` are `svec(F₀)` and column `i` of `A` is
//! `−svec(Fᵢ)`. Linear inequalities go to one `NonnegativeConeT`.
//!
//! A strict inequality `F ≻ 0` is imposed as `F ⪰ εI` with a caller-chosen margin ε.
//!
//! # References
//! - P. J. Goulart and Y. Chen, *Clarabel: An interior-point solver for conic programs
//!   with quadratic objectives*, arXiv:2405.12762, 2024.
//! - L. Vandenberghe and S. Boyd, *Semidefinite programming*, SIAM Review 38(1), 1996.

use std::time::Instant;

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use faer::Mat;
use serde::{Deserialize, Serialize};

use crate::error::{LmiError, Result};
use crate::expr::{FullVar, MatExpr, Scalar, SymmetricVar};

// Reference the Fortran-ABI BLAS/LAPACK so the linker keeps it (clarabel's SDP cones call
// dgemm_, dsyevr_, ... through it).
#[cfg(feature = "pure-rust-lapack")]
use s2c_lapack_faer as _;

/// Settings of the conic solver. Defaults follow clarabel's (tolerances 1e-8).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SolverSettings {
    /// Absolute duality-gap tolerance.
    pub tol_gap_abs: f64,
    /// Relative duality-gap tolerance.
    pub tol_gap_rel: f64,
    /// Feasibility tolerance.
    pub tol_feas: f64,
    /// Iteration limit.
    pub max_iter: u32,
    /// Time limit in seconds (`None`: no limit).
    pub time_limit: Option<f64>,
    /// Print clarabel's iteration log.
    pub verbose: bool,
    /// The factorisation of clarabel's KKT systems.
    pub kkt_solver: KktSolver,
    /// Threads for the supernodal factorisation (`0`: all of rayon's; `1`: sequential,
    /// the default, so that a design is bit-for-bit reproducible).
    pub threads: u32,
    /// The most memory, in bytes, a solve may need by [`kkt_memory_estimate`] (default
    /// [`DEFAULT_MEMORY_LIMIT`], 8 GiB); a larger problem is [`LmiError::TooLarge`] before
    /// anything is allocated, instead of an allocation abort inside clarabel.
    pub memory_limit: u64,
}

/// The default [`SolverSettings::memory_limit`]: 8 GiB. The largest single PSD cone it
/// admits has order about 180 (an nx ≈ 170 bounded-real lemma with small nw, nz).
pub const DEFAULT_MEMORY_LIMIT: u64 = 8 << 30;

/// Bytes per stored entry of clarabel's KKT matrix and of its LDLᵀ factor: an f64 value
/// and its row index.
const KKT_ENTRY_BYTES: u64 = 16;
/// Copies of the dense d × d upper triangle a PSD cone's block costs: the KKT matrix, its
/// permuted copy, the LDLᵀ factor and the ordering's workspace.
const KKT_COPIES: u64 = 4;

/// A rough estimate, in bytes, of what clarabel allocates for a problem with PSD cones of
/// the orders `psd_orders`, `linear` scalar inequalities, `nvars` variables and `nnz`
/// non-zeros in the constraint matrix.
///
/// A PSD cone of order m has d = m(m + 1)/2 slack entries and puts a dense d × d block
/// (its Nesterov–Todd scaling) into the KKT matrix. Its upper triangle, d²/2 entries of
/// 16 bytes, is held about four times (the KKT matrix, its permuted copy, the LDLᵀ
/// factor, the ordering's workspace), so the cone costs about 32 d² bytes. The sparse
/// part adds 16 bytes per entry of the constraint matrix (twice: the matrix and its
/// place in the KKT system), per variable and per scalar constraint. For an LMI of order
/// 400 (nx = 400) the cone alone is 32 · 80 200² ≈ 192 GiB; clarabel's first failed
/// allocation there was 52 GB.
pub fn kkt_memory_estimate(psd_orders: &[usize], linear: usize, nvars: usize, nnz: usize) -> u64 {
    let cones: u64 = psd_orders
        .iter()
        .map(|&m| {
            let d = (m as u64).saturating_mul(m as u64 + 1) / 2;
            d.saturating_mul(d)
                .saturating_mul(KKT_ENTRY_BYTES * KKT_COPIES / 2)
        })
        .fold(0u64, u64::saturating_add);
    let sparse = (nnz as u64)
        .saturating_mul(2)
        .saturating_add(nvars as u64)
        .saturating_add(linear as u64)
        .saturating_mul(KKT_ENTRY_BYTES);
    cones.saturating_add(sparse)
}

/// The sparse LDLᵀ factorisation clarabel uses for its KKT systems.
///
/// A PSD cone of order d puts a dense block of order d(d + 1)/2 into the KKT matrix, so an
/// LMI of order 68 (nx = 32 in the bounded-real lemma) gives a dense 2346 × 2346 block:
/// QDLDL factors it column by column, faer's supernodal LDLᵀ with blocked kernels.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum KktSolver {
    /// clarabel's rule: QDLDL when the factor is sparse (fewer than 40 flops per
    /// non-zero of L under an AMD ordering), faer's supernodal LDLᵀ otherwise.
    #[default]
    Auto,
    /// QDLDL (simplicial LDLᵀ).
    Qdldl,
    /// faer's supernodal LDLᵀ.
    Faer,
}

impl KktSolver {
    fn clarabel_name(self) -> &'static str {
        match self {
            KktSolver::Auto => "auto",
            KktSolver::Qdldl => "qdldl",
            KktSolver::Faer => "faer",
        }
    }
}

impl Default for SolverSettings {
    fn default() -> Self {
        Self {
            tol_gap_abs: 1e-8,
            tol_gap_rel: 1e-8,
            tol_feas: 1e-8,
            max_iter: 200,
            time_limit: None,
            verbose: false,
            kkt_solver: KktSolver::Auto,
            threads: 1,
            memory_limit: DEFAULT_MEMORY_LIMIT,
        }
    }
}

impl SolverSettings {
    pub(crate) fn validate(&self) -> Result<()> {
        for (option, v) in [
            ("tol_gap_abs", self.tol_gap_abs),
            ("tol_gap_rel", self.tol_gap_rel),
            ("tol_feas", self.tol_feas),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(LmiError::InvalidOption {
                    option,
                    reason: format!("must be positive and finite, got {v}"),
                });
            }
        }
        if self.max_iter == 0 {
            return Err(LmiError::InvalidOption {
                option: "max_iter",
                reason: "must be at least 1".into(),
            });
        }
        if let Some(t) = self.time_limit {
            if t.is_nan() || t <= 0.0 {
                return Err(LmiError::InvalidOption {
                    option: "time_limit",
                    reason: format!("must be positive, got {t}"),
                });
            }
        }
        Ok(())
    }

    fn to_clarabel(&self) -> DefaultSettings<f64> {
        DefaultSettings {
            tol_gap_abs: self.tol_gap_abs,
            tol_gap_rel: self.tol_gap_rel,
            tol_feas: self.tol_feas,
            max_iter: self.max_iter,
            time_limit: self.time_limit.unwrap_or(f64::INFINITY),
            verbose: self.verbose,
            direct_solve_method: self.kkt_solver.clarabel_name().to_owned(),
            max_threads: self.threads,
            ..DefaultSettings::default()
        }
    }
}

/// How the solver ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum SolveStatus {
    /// Solved to the requested tolerances.
    Optimal,
    /// Solved to clarabel's reduced tolerances.
    AlmostOptimal,
    /// The constraints cannot be met (clarabel found a certificate of infeasibility).
    PrimalInfeasible,
    /// The objective is unbounded below.
    DualInfeasible,
    /// The iteration or time limit was reached.
    IterationLimit,
    /// The solver stalled or failed numerically.
    NumericalError,
}

impl SolveStatus {
    /// `true` for [`Optimal`](Self::Optimal) and [`AlmostOptimal`](Self::AlmostOptimal):
    /// the point returned is meant as a solution.
    pub fn has_solution(&self) -> bool {
        matches!(self, SolveStatus::Optimal | SolveStatus::AlmostOptimal)
    }

    fn from_clarabel(s: SolverStatus) -> Self {
        match s {
            SolverStatus::Solved => SolveStatus::Optimal,
            SolverStatus::AlmostSolved => SolveStatus::AlmostOptimal,
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                SolveStatus::PrimalInfeasible
            }
            SolverStatus::DualInfeasible | SolverStatus::AlmostDualInfeasible => {
                SolveStatus::DualInfeasible
            }
            SolverStatus::MaxIterations | SolverStatus::MaxTime => SolveStatus::IterationLimit,
            // Unsolved, NumericalError, InsufficientProgress, CallbackTerminated.
            _ => SolveStatus::NumericalError,
        }
    }
}

impl std::fmt::Display for SolveStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            SolveStatus::Optimal => "optimal",
            SolveStatus::AlmostOptimal => "almost_optimal",
            SolveStatus::PrimalInfeasible => "primal_infeasible",
            SolveStatus::DualInfeasible => "dual_infeasible",
            SolveStatus::IterationLimit => "iteration_limit",
            SolveStatus::NumericalError => "numerical_error",
        })
    }
}

/// Solver statistics.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SolveInfo {
    /// Final status.
    pub status: SolveStatus,
    /// Interior-point iterations.
    pub iterations: u32,
    /// Wall time of clarabel's setup and solve, seconds.
    pub seconds: f64,
}

/// The result of [`LmiProblem::solve`].
#[derive(Debug, Clone)]
pub struct Solution {
    /// The point returned by the solver (meaningful when `info.status.has_solution()`).
    pub x: Vec<f64>,
    /// Objective value `cᵀx` at `x`.
    pub objective: f64,
    /// Status, iterations and time.
    pub info: SolveInfo,
}

impl Solution {
    /// [`LmiError::UnknownVariable`] unless the `count` entries from `start` exist (a
    /// handle from another, larger problem).
    fn check(&self, start: usize, count: usize) -> Result<()> {
        let end = start.saturating_add(count);
        if end > self.x.len() {
            return Err(LmiError::UnknownVariable {
                index: end.saturating_sub(1),
                count: self.x.len(),
            });
        }
        Ok(())
    }
    /// Value of a scalar variable; an error for a handle of another problem.
    pub fn scalar(&self, v: Scalar) -> Result<f64> {
        self.check(v.index, 1)?;
        Ok(self.x[v.index])
    }
    /// Value of a symmetric matrix variable; an error for a handle of another problem.
    pub fn symmetric(&self, v: SymmetricVar) -> Result<Mat<f64>> {
        self.check(v.offset, v.n * (v.n + 1) / 2)?;
        Ok(Mat::from_fn(v.n, v.n, |i, j| self.x[v.index(i, j)]))
    }
    /// Value of a full matrix variable; an error for a handle of another problem.
    pub fn full(&self, v: FullVar) -> Result<Mat<f64>> {
        self.check(v.offset, v.rows * v.cols)?;
        Ok(Mat::from_fn(v.rows, v.cols, |i, j| self.x[v.index(i, j)]))
    }
}

#[derive(Debug, Clone)]
struct Lmi {
    name: String,
    /// Constraint `expr ⪰ 0` (any margin already folded into the constant).
    expr: MatExpr,
}

#[derive(Debug, Clone)]
struct LinearIneq {
    /// Constraint `expr ≥ 0`, `expr` 1×1.
    expr: MatExpr,
}

/// An LMI problem: variables, constraints and a linear objective (see the module docs).
///
/// ```
/// use faer::mat;
/// use s2c_lmi::{LmiProblem, MatExpr, SolverSettings};
/// // λ_max(M) = min t  s.t.  t I − M ⪰ 0.
/// let m = mat![[2.0, 1.0], [1.0, 2.0]];
/// let mut p = LmiProblem::new();
/// let t = p.scalar();
/// let f = t.times_identity(2).sub(&MatExpr::constant(m.as_ref())).unwrap();
/// p.psd("t I - M", &f, 0.0).unwrap();
/// p.minimize(&t.expr()).unwrap();
/// let sol = p.solve(&SolverSettings::default()).unwrap();
/// assert!((sol.scalar(t).unwrap() - 3.0).abs() < 1e-6);
/// ```
#[derive(Debug, Clone, Default)]
pub struct LmiProblem {
    nvars: usize,
    lmis: Vec<Lmi>,
    linear: Vec<LinearIneq>,
    objective: Vec<(usize, f64)>,
}

impl LmiProblem {
    /// An empty problem.
    pub fn new() -> Self {
        Self::default()
    }

    /// Number of scalar decision variables.
    pub fn num_vars(&self) -> usize {
        self.nvars
    }

    /// A new scalar variable.
    pub fn scalar(&mut self) -> Scalar {
        let index = self.nvars;
        self.nvars += 1;
        Scalar { index }
    }

    /// A new symmetric `n × n` variable.
    pub fn symmetric(&mut self, n: usize) -> SymmetricVar {
        let offset = self.nvars;
        self.nvars += n * (n + 1) / 2;
        SymmetricVar { n, offset }
    }

    /// A new full `rows × cols` variable.
    pub fn full(&mut self, rows: usize, cols: usize) -> FullVar {
        let offset = self.nvars;
        self.nvars += rows * cols;
        FullVar { rows, cols, offset }
    }

    fn check_vars(&self, e: &MatExpr) -> Result<()> {
        let bound = e.var_bound();
        if bound > self.nvars {
            return Err(LmiError::UnknownVariable {
                index: bound - 1,
                count: self.nvars,
            });
        }
        Ok(())
    }

    fn check_finite(name: &str, e: &MatExpr) -> Result<()> {
        let (r, c) = e.shape();
        for j in 0..c {
            for i in 0..r {
                let v = e.constant[(i, j)];
                if !v.is_finite() {
                    return Err(LmiError::NonFinite {
                        what: format!("constant entry ({i}, {j}) of {name:?}"),
                        value: v,
                    });
                }
            }
        }
        if let Some(t) = e.terms.iter().find(|t| !t.coef.is_finite()) {
            return Err(LmiError::NonFinite {
                what: format!("coefficient at ({}, {}) of {name:?}", t.row, t.col),
                value: t.coef,
            });
        }
        Ok(())
    }

    /// Adds `F(x) ⪰ ε I` (ε ≥ 0). `F` must be square and symmetric.
    pub fn psd(&mut self, name: &str, f: &MatExpr, eps: f64) -> Result<()> {
        self.add_lmi(name, f.clone(), eps)
    }

    /// Adds `F(x) ⪯ −ε I` (ε ≥ 0). `F` must be square and symmetric.
    pub fn nsd(&mut self, name: &str, f: &MatExpr, eps: f64) -> Result<()> {
        self.add_lmi(name, f.scale(-1.0), eps)
    }

    fn add_lmi(&mut self, name: &str, f: MatExpr, eps: f64) -> Result<()> {
        if !(eps.is_finite() && eps >= 0.0) {
            return Err(LmiError::InvalidOption {
                option: "eps",
                reason: format!("margin of {name:?} must be non-negative and finite, got {eps}"),
            });
        }
        Self::check_finite(name, &f)?;
        self.check_vars(&f)?;
        f.check_symmetric(name)?;
        let n = f.shape().0;
        let expr = if eps > 0.0 {
            f.add(&MatExpr::identity(n, -eps))?
        } else {
            f
        };
        self.lmis.push(Lmi {
            name: name.to_owned(),
            expr,
        });
        Ok(())
    }

    /// Adds the scalar constraint `e(x) ≥ bound` for a 1 × 1 expression `e`.
    pub fn scalar_ge(&mut self, e: &MatExpr, bound: f64) -> Result<()> {
        self.add_linear(e, bound, 1.0)
    }

    /// Adds the scalar constraint `e(x) ≤ bound` for a 1 × 1 expression `e`.
    pub fn scalar_le(&mut self, e: &MatExpr, bound: f64) -> Result<()> {
        self.add_linear(e, bound, -1.0)
    }

    fn add_linear(&mut self, e: &MatExpr, bound: f64, sign: f64) -> Result<()> {
        if e.shape() != (1, 1) {
            return Err(LmiError::Shape {
                operation: "scalar constraint",
                left: e.shape(),
                right: (1, 1),
            });
        }
        if !bound.is_finite() {
            return Err(LmiError::NonFinite {
                what: "scalar constraint bound".into(),
                value: bound,
            });
        }
        Self::check_finite("scalar constraint", e)?;
        self.check_vars(e)?;
        let expr = e.add(&MatExpr::identity(1, -bound))?.scale(sign);
        self.linear.push(LinearIneq { expr });
        Ok(())
    }

    /// Sets the objective to minimise the 1 × 1 expression `e` (its constant is ignored).
    pub fn minimize(&mut self, e: &MatExpr) -> Result<()> {
        if e.shape() != (1, 1) {
            return Err(LmiError::Shape {
                operation: "objective",
                left: e.shape(),
                right: (1, 1),
            });
        }
        Self::check_finite("objective", e)?;
        self.check_vars(e)?;
        self.objective = e.terms.iter().map(|t| (t.var, t.coef)).collect();
        Ok(())
    }

    /// The memory clarabel would need for this problem, by [`kkt_memory_estimate`].
    pub fn memory_estimate(&self) -> u64 {
        let orders: Vec<usize> = self.lmis.iter().map(|l| l.expr.shape().0).collect();
        let nnz = self.lmis.iter().map(|l| l.expr.terms.len()).sum::<usize>()
            + self
                .linear
                .iter()
                .map(|l| l.expr.terms.len())
                .sum::<usize>();
        kkt_memory_estimate(&orders, self.linear.len(), self.nvars, nnz)
    }

    /// [`LmiError::TooLarge`] when [`Self::memory_estimate`] is above `limit`.
    fn check_memory(&self, limit: u64) -> Result<()> {
        let estimate = self.memory_estimate();
        if estimate <= limit {
            return Ok(());
        }
        let largest = self
            .lmis
            .iter()
            .max_by_key(|l| l.expr.shape().0)
            .map_or("scalar constraints".to_string(), |l| {
                format!("largest LMI {:?} of order {}", l.name, l.expr.shape().0)
            });
        Err(LmiError::TooLarge {
            estimate_bytes: estimate,
            limit_bytes: limit,
            largest,
            alternative: "or, for state-feedback synthesis, use the Riccati path \
                          (--method riccati), which needs O(n²) memory"
                .into(),
        })
    }

    /// Names of the LMI constraints, in order.
    pub fn lmi_names(&self) -> impl Iterator<Item = &str> {
        self.lmis.iter().map(|l| l.name.as_str())
    }

    /// The conic data `(q, A, b, cones)` clarabel receives (`P = 0`).
    pub fn lower(&self) -> (Vec<f64>, CscMatrix<f64>, Vec<f64>, Vec<SupportedConeT<f64>>) {
        let n = self.nvars;
        let mut q = vec![0.0; n];
        for &(v, c) in &self.objective {
            q[v] += c;
        }
        let (mut ri, mut ci, mut vals) = (Vec::new(), Vec::new(), Vec::new());
        let mut b = Vec::new();
        let mut cones = Vec::new();
        let sqrt2 = std::f64::consts::SQRT_2;
        for lmi in &self.lmis {
            let m = lmi.expr.shape().0;
            let off = b.len();
            for col in 0..m {
                for row in 0..=col {
                    let s = if row == col { 1.0 } else { sqrt2 };
                    b.push(s * lmi.expr.constant[(row, col)]);
                }
            }
            for t in lmi.expr.terms.iter().filter(|t| t.row <= t.col) {
                let s = if t.row == t.col { 1.0 } else { sqrt2 };
                ri.push(off + t.col * (t.col + 1) / 2 + t.row);
                ci.push(t.var);
                vals.push(-s * t.coef);
            }
            cones.push(SupportedConeT::PSDTriangleConeT(m));
        }
        if !self.linear.is_empty() {
            let off = b.len();
            for (k, l) in self.linear.iter().enumerate() {
                b.push(l.expr.constant[(0, 0)]);
                for t in &l.expr.terms {
                    ri.push(off + k);
                    ci.push(t.var);
                    vals.push(-t.coef);
                }
            }
            cones.push(SupportedConeT::NonnegativeConeT(self.linear.len()));
        }
        let a = CscMatrix::new_from_triplets(b.len(), n, ri, ci, vals);
        (q, a, b, cones)
    }

    /// Solves the problem with clarabel. Infeasibility and early stops are statuses in
    /// the returned [`Solution`], not errors; a problem whose [`Self::memory_estimate`]
    /// exceeds [`SolverSettings::memory_limit`] is [`LmiError::TooLarge`].
    pub fn solve(&self, settings: &SolverSettings) -> Result<Solution> {
        settings.validate()?;
        // Before lowering: clarabel aborts the process when an allocation fails.
        self.check_memory(settings.memory_limit)?;
        let start = Instant::now();
        let n = self.nvars;
        let (q, a, b, cones) = self.lower();
        let p = CscMatrix::zeros((n, n));
        let mut solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings.to_clarabel())
            .map_err(|e| LmiError::Solver(e.to_string()))?;
        solver.solve();
        let sol = &solver.solution;
        let x = sol.x.clone();
        let objective = q.iter().zip(&x).map(|(c, v)| c * v).sum();
        Ok(Solution {
            x,
            objective,
            info: SolveInfo {
                status: SolveStatus::from_clarabel(sol.status),
                iterations: sol.iterations,
                seconds: start.elapsed().as_secs_f64(),
            },
        })
    }
}
