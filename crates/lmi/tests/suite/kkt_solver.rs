//! The two KKT factorisations of `SolverSettings::kkt_solver` solve the same LMI.
//!
//! QDLDL and faer's supernodal LDLᵀ are independent codes; on a plant whose optimum is
//! attained (a random, well-posed nx = 12 plant, γ ≈ 3) both must end optimal with the same
//! γ to 1e-6 relative (clarabel's gap tolerance is 1e-8; the margin ε(1 + γ) is the same in
//! both) and pass the certificate check. The COMPleib comparison with each factorisation
//! forced is in `brl_reference.rs`.

use faer::Mat;
use s2c_lmi::{
    check_certificate, hinf_state_feedback, HinfOptions, KktSolver, SolverSettings,
    SynthesisSettings,
};
use s2c_lti::{Plant, PlantMatrices, TimeDomain};

/// A deterministic pseudo-random plant (a linear congruential sequence, so the test needs
/// no rand crate): A, B (nu = 3), B1 (nw = 2) with entries in [−1, 1), z = [x; u].
fn plant(nx: usize) -> Plant {
    let mut state: u64 = 0x2545_f491_4f6c_dd1d;
    let mut r = |rows: usize, cols: usize| {
        Mat::from_fn(rows, cols, |_, _| {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (state >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        })
    };
    let (nu, nw, nz) = (3, 2, nx + 3);
    let m = PlantMatrices {
        a: r(nx, nx),
        b: r(nx, nu),
        b1: r(nx, nw),
        c1: Mat::from_fn(nz, nx, |i, j| if i == j { 1.0 } else { 0.0 }),
        d12: Mat::from_fn(nz, nu, |i, j| if i == nx + j { 1.0 } else { 0.0 }),
        d11: Mat::zeros(nz, nw),
        c: r(1, nx),
        d21: Mat::zeros(1, nw),
        d22: Mat::zeros(1, nu),
    };
    Plant::new("lcg12", m, TimeDomain::Continuous).unwrap()
}

#[test]
fn qdldl_and_faer_agree_on_a_random_plant() {
    let p = plant(12);
    let mut gammas = Vec::new();
    for kkt in [KktSolver::Qdldl, KktSolver::Faer, KktSolver::Auto] {
        let o = HinfOptions {
            settings: SynthesisSettings {
                solver: SolverSettings {
                    kkt_solver: kkt,
                    ..SolverSettings::default()
                },
                recentrings: 0,
                ..SynthesisSettings::default()
            },
            ..HinfOptions::default()
        };
        let out = hinf_state_feedback(&p, &o).unwrap();
        let d = out
            .design()
            .unwrap_or_else(|| panic!("{kkt:?}: no design: {:?}", out.info()));
        assert_eq!(d.solve.status, s2c_lmi::SolveStatus::Optimal, "{kkt:?}");
        let c = check_certificate(d).unwrap();
        assert!(c.lmi_checks_passed, "{kkt:?}: {:?}", c.reason);
        println!(
            "{kkt:?}: γ = {:.12} in {} iterations",
            d.gamma, d.solve.iterations
        );
        gammas.push(d.gamma);
    }
    let (q, f) = (gammas[0], gammas[1]);
    assert!(((q - f) / q).abs() <= 1e-6, "QDLDL γ = {q}, faer γ = {f}");
}

#[test]
fn kkt_solver_reads_from_json_and_refuses_unknown_names() {
    let s: SolverSettings =
        serde_json::from_str(r#"{"kkt_solver": "faer", "threads": 2}"#).unwrap();
    assert_eq!(s.kkt_solver, KktSolver::Faer);
    assert_eq!(s.threads, 2);
    assert_eq!(SolverSettings::default().kkt_solver, KktSolver::Auto);
    let err = serde_json::from_str::<SolverSettings>(r#"{"kkt_solver": "mumps"}"#).unwrap_err();
    assert!(err.to_string().contains("mumps"), "{err}");
}
