//! The lowering to clarabel's PSD-triangle convention, checked by hand on a 3×3 case,
//! and small SDPs with analytic optima.

use approx::assert_relative_eq;
use faer::{mat, Mat};
use s2c_lmi::{LmiProblem, MatExpr, SolveStatus, SolverSettings};

/// F(x) = [[x0, x1, 1], [x1, 2 x2, 0], [1, 0, 3 + x0]] ⪰ 0.
///
/// clarabel's svec order is (0,0), (0,1), (1,1), (0,2), (1,2), (2,2), with off-diagonal
/// entries times √2, and the slack is s = b − A x = svec(F(x)). So by hand:
/// b = [0, 0, 0, √2·1, 0, 3] and the columns of A are −svec(Fᵢ):
/// x0: F = E00 + E22 → −[1, 0, 0, 0, 0, 1]; x1: F = E01 + E10 → −[0, √2, 0, 0, 0, 0];
/// x2: F = 2 E11 → −[0, 0, 2, 0, 0, 0].
#[test]
fn svec_lowering_matches_hand_computation() {
    let mut p = LmiProblem::new();
    let x0 = p.scalar();
    let x1 = p.scalar();
    let x2 = p.scalar();
    let e = |i: usize, j: usize| {
        let mut m = Mat::<f64>::zeros(3, 3);
        m[(i, j)] = 1.0;
        m
    };
    let f = x0
        .times((&e(0, 0) + &e(2, 2)).as_ref())
        .add(&x1.times((&e(0, 1) + &e(1, 0)).as_ref()))
        .unwrap()
        .add(&x2.times(e(1, 1).as_ref()).scale(2.0))
        .unwrap()
        .add_constant(mat![[0.0, 0.0, 1.0], [0.0, 0.0, 0.0], [1.0, 0.0, 3.0]].as_ref())
        .unwrap();
    p.psd("F", &f, 0.0).unwrap();
    let (_, a, b, cones) = p.lower();
    let r2 = std::f64::consts::SQRT_2;
    let b_hand = [0.0, 0.0, 0.0, r2, 0.0, 3.0];
    assert_eq!(b.len(), 6);
    for (got, want) in b.iter().zip(b_hand) {
        assert_relative_eq!(*got, want, epsilon = 1e-15);
    }
    let a_hand = [
        [-1.0, 0.0, 0.0],
        [0.0, -r2, 0.0],
        [0.0, 0.0, -2.0],
        [0.0, 0.0, 0.0],
        [0.0, 0.0, 0.0],
        [-1.0, 0.0, 0.0],
    ];
    let mut dense = [[0.0; 3]; 6];
    for (col, w) in a.colptr.windows(2).enumerate() {
        for k in w[0]..w[1] {
            dense[a.rowval[k]][col] += a.nzval[k];
        }
    }
    for (row, want) in dense.iter().zip(a_hand) {
        for (g, w) in row.iter().zip(want) {
            assert_relative_eq!(*g, w, epsilon = 1e-15);
        }
    }
    assert_eq!(cones.len(), 1);
}

/// λ_max(M) = min t s.t. t I − M ⪰ 0; M's eigenvalues are known in closed form
/// (the symmetric tridiagonal Toeplitz matrix [−1, 2, −1] of order 3 has eigenvalues
/// 2 − 2 cos(kπ/4), k = 1..3, so λ_max = 2 + √2).
#[test]
fn max_eigenvalue_sdp() {
    let m = mat![[2.0, -1.0, 0.0], [-1.0, 2.0, -1.0], [0.0, -1.0, 2.0]];
    let mut p = LmiProblem::new();
    let t = p.scalar();
    let f = t
        .times_identity(3)
        .sub(&MatExpr::constant(m.as_ref()))
        .unwrap();
    p.psd("tI - M", &f, 0.0).unwrap();
    p.minimize(&t.expr()).unwrap();
    let sol = p.solve(&SolverSettings::default()).unwrap();
    assert_eq!(sol.info.status, SolveStatus::Optimal);
    // Tolerance: clarabel's default gap tolerance 1e-8.
    assert_relative_eq!(
        sol.scalar(t).unwrap(),
        2.0 + 2f64.sqrt(),
        max_relative = 1e-7
    );
}

/// A Lyapunov LMI with a matrix variable: min tr(P) s.t. AᵀP + PA ⪯ −I, P ⪰ 0 has the
/// solution of the Lyapunov equation AᵀP + PA = −I (for Hurwitz A the minimum-trace
/// solution is that one). For A = −diag(1, 2): P = diag(1/2, 1/4).
#[test]
fn lyapunov_lmi_matches_lyapunov_equation() {
    let a = mat![[-1.0, 0.0], [0.0, -2.0]];
    let mut p = LmiProblem::new();
    let pv = p.symmetric(2);
    let pe = pv.expr();
    let lyap = pe.left_mul(a.transpose()).unwrap().he().unwrap();
    p.nsd(
        "A'P + PA + I",
        &lyap.add(&MatExpr::identity(2, 1.0)).unwrap(),
        0.0,
    )
    .unwrap();
    p.psd("P", &pe, 0.0).unwrap();
    // tr(P) = P00 + P11: build it as a 1×1 expression.
    let mut tr = MatExpr::zeros(1, 1);
    for i in 0..2 {
        let sel = Mat::from_fn(1, 2, |_, j| if j == i { 1.0 } else { 0.0 });
        let col = Mat::from_fn(2, 1, |j, _| if j == i { 1.0 } else { 0.0 });
        tr = tr
            .add(
                &pe.left_mul(sel.as_ref())
                    .unwrap()
                    .right_mul(col.as_ref())
                    .unwrap(),
            )
            .unwrap();
    }
    p.minimize(&tr).unwrap();
    let sol = p.solve(&SolverSettings::default()).unwrap();
    assert_eq!(sol.info.status, SolveStatus::Optimal);
    let pm = sol.symmetric(pv).unwrap();
    assert_relative_eq!(pm[(0, 0)], 0.5, max_relative = 1e-6);
    assert_relative_eq!(pm[(1, 1)], 0.25, max_relative = 1e-6);
    assert!(pm[(0, 1)].abs() < 1e-6);
}

#[test]
fn infeasible_lmi_is_a_status() {
    // x ⪰ 1 and x ⪯ −1 together.
    let mut p = LmiProblem::new();
    let x = p.scalar();
    p.psd("x >= 1", &x.expr(), 1.0).unwrap();
    p.nsd("x <= -1", &x.expr(), 1.0).unwrap();
    p.minimize(&x.expr()).unwrap();
    let sol = p.solve(&SolverSettings::default()).unwrap();
    assert_eq!(sol.info.status, SolveStatus::PrimalInfeasible);
}

#[test]
fn unbounded_objective_is_dual_infeasible() {
    let mut p = LmiProblem::new();
    let x = p.scalar();
    p.scalar_le(&x.expr(), 1.0).unwrap();
    p.minimize(&x.expr()).unwrap();
    let sol = p.solve(&SolverSettings::default()).unwrap();
    assert_eq!(sol.info.status, SolveStatus::DualInfeasible);
}

#[test]
fn iteration_limit_is_a_status() {
    let m = mat![[2.0, -1.0], [-1.0, 2.0]];
    let mut p = LmiProblem::new();
    let t = p.scalar();
    p.psd(
        "tI - M",
        &t.times_identity(2)
            .sub(&MatExpr::constant(m.as_ref()))
            .unwrap(),
        0.0,
    )
    .unwrap();
    p.minimize(&t.expr()).unwrap();
    let settings = SolverSettings {
        max_iter: 1,
        ..SolverSettings::default()
    };
    let sol = p.solve(&settings).unwrap();
    assert_eq!(sol.info.status, SolveStatus::IterationLimit);
}

#[test]
fn bad_input_is_a_typed_error() {
    let mut p = LmiProblem::new();
    let x = p.symmetric(2);
    // Not symmetric.
    let asym = x
        .expr()
        .left_mul(mat![[1.0, 2.0], [0.0, 1.0]].as_ref())
        .unwrap();
    let err = p.psd("asym", &asym, 0.0).unwrap_err();
    assert!(err.to_string().contains("not symmetric"), "{err}");
    // NaN constant.
    let nan = MatExpr::identity(2, f64::NAN);
    assert!(p
        .psd("nan", &nan, 0.0)
        .unwrap_err()
        .to_string()
        .contains("not finite"));
    // Shape mismatch.
    assert!(x.expr().add(&MatExpr::zeros(3, 3)).is_err());
    // Negative margin.
    assert!(p.psd("neg", &x.expr(), -1.0).is_err());
    // Invalid settings.
    let bad = SolverSettings {
        tol_feas: f64::NAN,
        ..SolverSettings::default()
    };
    assert!(p.solve(&bad).unwrap_err().to_string().contains("tol_feas"));
    // A variable of another problem.
    let mut other = LmiProblem::new();
    let _ = other.symmetric(5);
    let foreign = other.symmetric(1);
    assert!(p.psd("foreign", &foreign.expr(), 0.0).is_err());
}
