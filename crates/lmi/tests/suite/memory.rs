//! Memory estimate before allocation (issue 18, "allocation aborts on large plants"): a
//! plant too large for the LMI path is refused with [`LmiError::TooLarge`], naming the
//! estimate and the limit, before the expression layer or clarabel allocate; the limit is
//! [`SolverSettings::memory_limit`].

use faer::Mat;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use s2c_lmi::{hinf_state_feedback, HinfOptions, LmiError, LmiProblem, MatExpr, SolverSettings};
use s2c_lti::{Plant, PlantMatrices, TimeDomain};

fn random_plant(nx: usize, nw: usize, nu: usize, nz: usize, seed: u64) -> Plant {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut m = |r: usize, c: usize| Mat::from_fn(r, c, |_, _| rng.gen_range(-1.0..1.0));
    let pm = PlantMatrices {
        a: m(nx, nx),
        b1: m(nx, nw),
        b: m(nx, nu),
        c1: m(nz, nx),
        c: m(1, nx),
        d11: Mat::zeros(nz, nw),
        d12: m(nz, nu),
        d21: Mat::zeros(1, nw),
        d22: Mat::zeros(1, nu),
    };
    Plant::new("big", pm, TimeDomain::Continuous).unwrap()
}

#[test]
fn a_400_state_plant_is_refused_with_the_estimate_before_any_large_allocation() {
    // Before: clarabel aborted the process allocating 52 GB in its PSD cone.
    let plant = random_plant(400, 2, 2, 2, 1);
    let err = hinf_state_feedback(&plant, &HinfOptions::default()).unwrap_err();
    match &err {
        LmiError::TooLarge {
            estimate_bytes,
            limit_bytes,
            ..
        } => {
            assert!(*estimate_bytes > 50 << 30, "{err}");
            assert_eq!(*limit_bytes, SolverSettings::default().memory_limit);
        }
        other => panic!("expected TooLarge, got {other}"),
    }
    let msg = err.to_string();
    assert!(msg.contains("GiB") && msg.contains("memory_limit"), "{msg}");
}

#[test]
fn a_wide_disturbance_channel_is_refused_too() {
    // nx = 100 with nw = 100: before, 1.3 GB in clarabel's AMD ordering and an abort.
    let plant = random_plant(100, 100, 2, 2, 2);
    let err = hinf_state_feedback(&plant, &HinfOptions::default()).unwrap_err();
    assert!(matches!(err, LmiError::TooLarge { .. }), "{err}");
}

#[test]
fn lmi_problem_solve_checks_the_limit_for_every_lmi_path() {
    // One PSD cone of order 300: (300·301/2)² KKT entries, about 16 GiB by the estimate.
    let mut p = LmiProblem::new();
    let t = p.scalar();
    p.psd("t I", &t.times_identity(300), 0.0).unwrap();
    p.minimize(&t.expr()).unwrap();
    assert!(p.memory_estimate() > 8 << 30);
    let err = p.solve(&SolverSettings::default()).unwrap_err();
    assert!(
        matches!(err, LmiError::TooLarge { ref largest, .. } if largest.contains("t I")),
        "{err}"
    );
    // A raised limit lets a small problem through, and a small problem is far below it.
    let mut small = LmiProblem::new();
    let s = small.scalar();
    let f = s.times_identity(2).sub(&MatExpr::identity(2, 1.0)).unwrap();
    small.psd("s I - I", &f, 0.0).unwrap();
    small.minimize(&s.expr()).unwrap();
    assert!(small.memory_estimate() < 1 << 20);
    let tight = SolverSettings {
        memory_limit: 16,
        ..SolverSettings::default()
    };
    assert!(matches!(
        small.solve(&tight),
        Err(LmiError::TooLarge { .. })
    ));
    assert!(small.solve(&SolverSettings::default()).is_ok());
}
