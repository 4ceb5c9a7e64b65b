//! Memory estimate before allocation (issue 18, "allocation aborts on large plants"): a
//! plant too large for the LMI path is refused with [`LmiError::TooLarge`], naming the
//! estimate and the limit, before the expression layer or clarabel allocate; the limit is
//! [`SolverSettings::memory_limit`]. The error names the Riccati path (issue 17 part 2),
//! and `auto` takes that path where it applies.

/// The LMI path forced.
fn lmi() -> HinfOptions {
    let mut o = HinfOptions::default();
    o.settings.method = SynthesisMethod::Lmi;
    o
}

use faer::Mat;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use s2c_lmi::{
    hinf_state_feedback, HinfOptions, LmiError, LmiProblem, MatExpr, SolverSettings,
    SynthesisMethod,
};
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
    let err = hinf_state_feedback(&plant, &lmi()).unwrap_err();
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
    assert!(
        msg.contains("--method riccati") && msg.contains("O(n²) memory"),
        "{msg}"
    );
}

#[test]
fn auto_names_why_the_riccati_path_did_not_apply_when_the_lmi_is_too_large() {
    // A gain bound is LMI-only: auto goes to the LMI, which is too large, and says both.
    let plant = random_plant(400, 2, 2, 2, 1);
    let mut o = HinfOptions::default();
    o.constraints.gain_max = Some(10.0);
    let err = hinf_state_feedback(&plant, &o).unwrap_err();
    let msg = err.to_string();
    assert!(matches!(err, LmiError::TooLarge { .. }), "{msg}");
    assert!(
        msg.contains("Riccati path") && msg.contains("gain bound"),
        "{msg}"
    );
}

/// Release only (`cargo test --release -p s2c-lmi --test suite -- --ignored`): in debug the
/// 800 × 800 sign iterations take minutes. The plant is the bench's random family
/// (nu = nx/4 = 100, z = [x; u]; the 2-input plant above is numerically unstabilisable at
/// this size, and auto says so: "no stabilising solution ... R̄(γ) is singular at γ ≈ 1e48").
/// The LMI for it is estimated far above the memory limit (a cone of order 902), so forced
/// it is refused, while auto designs it by the Riccati path.
#[test]
#[ignore = "release only: nx = 400 Riccati solves"]
fn auto_designs_a_400_state_plant_by_the_riccati_path() {
    let plant = crate::riccati::random_plant(400, 7);
    let mut o = HinfOptions::default();
    o.constraints.x_min_eig = 1e-9;
    let mut forced = o.clone();
    forced.settings.method = SynthesisMethod::Lmi;
    let err = hinf_state_feedback(&plant, &forced).unwrap_err();
    assert!(matches!(err, LmiError::TooLarge { .. }), "{err}");
    let t = std::time::Instant::now();
    let d = hinf_state_feedback(&plant, &o)
        .unwrap()
        .into_design()
        .expect("a Riccati design");
    eprintln!(
        "nx = 400 by auto: γ = {:.9e} in {:.1} s",
        d.gamma,
        t.elapsed().as_secs_f64()
    );
    assert_eq!(d.method, SynthesisMethod::Riccati);
    let cert = s2c_lmi::check_certificate(&d).unwrap();
    assert!(cert.lmi_checks_passed, "{:?}", cert.reason);
}

#[test]
fn a_wide_disturbance_channel_is_refused_too() {
    // nx = 100 with nw = 100: before, 1.3 GB in clarabel's AMD ordering and an abort.
    let plant = random_plant(100, 100, 2, 2, 2);
    let err = hinf_state_feedback(&plant, &lmi()).unwrap_err();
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
