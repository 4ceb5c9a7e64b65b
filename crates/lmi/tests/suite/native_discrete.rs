//! Native discrete synthesis (docs/method.md §5b): certified designs of the discrete loop
//! itself, checked against independent computations of its discrete-time H∞ norm.

use faer::Mat;
use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use s2c_lmi::{
    check_certificate, hinf_state_feedback, DiscreteMethod, HinfConstraints, HinfOptions,
    SolveStatus, StateFeedbackDesign, Synthesis, SynthesisSettings,
};
use s2c_lti::{compleib, Plant, PlantMatrices, TimeDomain};
use s2c_verify::{hinf_norm, sigma_max_response, HinfNormOptions};

fn options(decay_rate: Option<f64>, method: DiscreteMethod) -> HinfOptions {
    HinfOptions {
        constraints: HinfConstraints {
            decay_rate,
            ..HinfConstraints::default()
        },
        settings: SynthesisSettings {
            discrete_method: method,
            ..SynthesisSettings::default()
        },
    }
}

fn design(p: &Plant, decay_rate: Option<f64>) -> StateFeedbackDesign {
    hinf_state_feedback(p, &options(decay_rate, DiscreteMethod::Native))
        .unwrap()
        .into_design()
        .unwrap_or_else(|| panic!("{}: no native design", p.name()))
}

/// The plants of the issue: DIS5 as stated (T = 1 s) and NN2, AC5, NN8 read as discrete
/// with T = 1 s (the paper's reading), with the decay rates of docs/experiment.md.
fn cases() -> Vec<(Plant, f64)> {
    let as_discrete = |n: &str| {
        compleib::plant(n)
            .unwrap()
            .with_time(TimeDomain::discrete(1.0).unwrap())
            .unwrap()
    };
    vec![
        (compleib::plant("DIS5").unwrap(), 0.08478),
        (as_discrete("NN2"), 2.6),
        (as_discrete("AC5"), 0.07647),
        (as_discrete("NN8"), 0.05),
    ]
}

/// σ_max over a dense grid of the unit circle θ ∈ [0, π], then a finer grid around the
/// best point, twice: an independent (sampling) lower bound of the discrete H∞ norm.
fn swept_norm(cl: &s2c_lti::StateSpace) -> f64 {
    let grid = |lo: f64, hi: f64, n: usize| -> Vec<f64> {
        (0..=n)
            .map(|i| lo + (hi - lo) * i as f64 / n as f64)
            .collect()
    };
    let mut w = grid(0.0, std::f64::consts::PI, 20_000);
    let mut best = (0.0, 0.0);
    for _ in 0..3 {
        let s = sigma_max_response(cl, &w).unwrap();
        let step = w[1] - w[0];
        for (wi, si) in w.iter().zip(&s) {
            if *si > best.1 {
                best = (*wi, *si);
            }
        }
        let lo = (best.0 - 2.0 * step).max(0.0);
        let hi = (best.0 + 2.0 * step).min(std::f64::consts::PI);
        w = grid(lo, hi, 2_000);
    }
    best.1
}

#[test]
fn native_designs_certify_the_discrete_loop_and_meet_the_decay_rate() {
    for (p, alpha) in cases() {
        let name = p.name().to_string();
        let ts = p.time().sample_time().unwrap();
        let d = design(&p, Some(alpha));
        assert!(d.is_native_discrete(), "{name}");
        // K is the gain of the discrete loop itself.
        let g = d.discrete.as_ref().unwrap();
        assert_eq!(g.k_d, d.k, "{name}");
        let cert = check_certificate(&d).unwrap();
        assert!(cert.lmi_checks_passed, "{name}: {:?}", cert.reason);
        let gc = cert.gamma_certified.unwrap();
        let cl = p.closed_loop(d.k.as_ref()).unwrap();
        assert!(cl.time() == p.time(), "{name}: the loop is discrete");
        let norm = hinf_norm(&cl, &HinfNormOptions::default()).unwrap().value;
        assert!(
            norm <= gc * (1.0 + 1e-8),
            "{name}: ‖T_zw‖∞ {norm} > γ_c {gc}"
        );
        let c = cert.with_hinf_norm(norm, false);
        assert!(c.certified, "{name}: {:?}", c.reason);
        // The disk region: ρ(A + BK) ≤ e^(−α T), i.e. a discrete decay rate ≥ α.
        let rho = cl.spectral_radius().unwrap();
        assert!(
            rho <= (-alpha * ts).exp() * (1.0 + 1e-9),
            "{name}: ρ = {rho} > e^(−αT) = {}",
            (-alpha * ts).exp()
        );
        // Reference: the Hamiltonian-free sweep agrees with the bisection norm to 1e-6
        // (relative) and never exceeds it.
        let swept = swept_norm(&cl);
        assert!(
            swept <= norm * (1.0 + 1e-9),
            "{name}: swept {swept} > {norm}"
        );
        assert!(
            (norm - swept) <= 1e-6 * norm,
            "{name}: norm {norm} vs sweep {swept}"
        );
    }
}

#[test]
fn nn8_read_as_discrete_has_no_tustin_image_but_a_native_design() {
    // An eigenvalue at −1 makes the Tustin map singular (docs/method.md §3).
    let (p, alpha) = cases().pop().unwrap();
    assert_eq!(p.name(), "NN8");
    let tustin = hinf_state_feedback(&p, &options(Some(alpha), DiscreteMethod::Tustin));
    assert!(tustin.is_err(), "{tustin:?}");
    let d = design(&p, Some(alpha));
    assert!(check_certificate(&d).unwrap().lmi_checks_passed);
}

#[test]
fn the_native_optimum_is_at_most_the_tustin_paths_discrete_loop_norm() {
    // The bounded-real lemma is exact for state feedback: with X free (x_min → 0) the
    // native LMI's infimum is the best discrete ‖T_zw‖∞ any static gain reaches, so it
    // cannot exceed the norm that the Tustin path's K_d gives the same discrete loop.
    // (With the paper's X ⪰ 0.1 I it may: DIS5 has γ_c 1.660 against 1.597.)
    let p = compleib::plant("DIS5").unwrap();
    let mut o = options(None, DiscreteMethod::Native);
    o.constraints.x_min_eig = 1e-6;
    let native = hinf_state_feedback(&p, &o).unwrap().into_design().unwrap();
    let gc = check_certificate(&native).unwrap().gamma_certified.unwrap();
    let t = hinf_state_feedback(&p, &options(None, DiscreteMethod::Tustin))
        .unwrap()
        .into_design()
        .unwrap();
    let kd = &t.discrete.as_ref().unwrap().k_d;
    let tustin_norm = hinf_norm(
        &p.closed_loop(kd.as_ref()).unwrap(),
        &HinfNormOptions::default(),
    )
    .unwrap()
    .value;
    assert!(gc <= tustin_norm * (1.0 + 1e-6), "{gc} vs {tustin_norm}");
}

#[test]
fn an_unstabilisable_discrete_plant_is_no_design_with_the_solver_status() {
    // x1[k+1] = 1.5 x1[k] is untouched by u: no gain makes the loop stable.
    let m = PlantMatrices {
        a: Mat::from_fn(2, 2, |i, j| match (i, j) {
            (0, 0) => 1.5,
            (1, 1) => 0.5,
            _ => 0.0,
        }),
        b1: Mat::from_fn(2, 1, |_, _| 1.0),
        b: Mat::from_fn(2, 1, |i, _| if i == 1 { 1.0 } else { 0.0 }),
        c1: Mat::from_fn(2, 2, |i, j| if i == j { 1.0 } else { 0.0 }),
        c: Mat::from_fn(1, 2, |_, j| if j == 0 { 1.0 } else { 0.0 }),
        d11: Mat::zeros(2, 1),
        d12: Mat::zeros(2, 1),
        d21: Mat::zeros(1, 1),
        d22: Mat::zeros(1, 1),
    };
    let p = Plant::new("unstabilisable", m, TimeDomain::discrete(0.1).unwrap()).unwrap();
    match hinf_state_feedback(&p, &options(None, DiscreteMethod::Native)).unwrap() {
        Synthesis::NoDesign(info) => {
            assert_eq!(info.status, SolveStatus::PrimalInfeasible, "{info:?}")
        }
        Synthesis::Design(d) => panic!("a design for an unstabilisable plant: {:?}", d.k),
    }
}

/// A random discrete plant: n states, one input, one disturbance, z = (x, u).
fn random_plant(n: usize, v: &[f64], radius: f64) -> Plant {
    let a = Mat::from_fn(n, n, |i, j| v[i * n + j]);
    // Scale A to the given spectral radius (may be unstable: the loop stabilises it).
    let rho = s2c_lti::spectral_radius(a.as_ref()).unwrap().max(1e-3);
    let a = &a * (radius / rho);
    let off = n * n;
    let m = PlantMatrices {
        a,
        b1: Mat::from_fn(n, 1, |i, _| v[off + i]),
        b: Mat::from_fn(n, 1, |i, _| v[off + n + i]),
        c1: Mat::from_fn(n + 1, n, |i, j| if i == j { 1.0 } else { 0.0 }),
        c: Mat::from_fn(1, n, |_, j| if j == 0 { 1.0 } else { 0.0 }),
        d11: Mat::zeros(n + 1, 1),
        d12: Mat::from_fn(n + 1, 1, |i, _| if i == n { 1.0 } else { 0.0 }),
        d21: Mat::zeros(1, 1),
        d22: Mat::zeros(1, 1),
    };
    Plant::new("random", m, TimeDomain::discrete(0.5).unwrap()).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 32,
        rng_seed: RngSeed::Fixed(20261221),
        ..ProptestConfig::default()
    })]

    /// No certified native design of a random discrete plant has a recomputed discrete
    /// ‖T_zw‖∞ above its γ_c.
    #[test]
    fn random_discrete_plants_never_certify_above_the_recomputed_norm(
        (n, v, radius) in (2usize..=4).prop_flat_map(|n| (
            Just(n),
            prop::collection::vec(-1.0f64..1.0, n * n + 2 * n),
            0.3f64..1.4,
        ))
    ) {
        let p = random_plant(n, &v, radius);
        let out = hinf_state_feedback(&p, &options(None, DiscreteMethod::Native)).unwrap();
        if let Synthesis::Design(d) = out {
            let cert = check_certificate(&d).unwrap();
            if let Some(gc) = cert.gamma_certified.filter(|_| cert.lmi_checks_passed) {
                let cl = p.closed_loop(d.k.as_ref()).unwrap();
                prop_assert!(cl.spectral_radius().unwrap() < 1.0);
                let norm = hinf_norm(&cl, &HinfNormOptions::default()).unwrap().value;
                prop_assert!(norm <= gc * (1.0 + 1e-8), "‖T_zw‖∞ {} > γ_c {}", norm, gc);
            }
        }
    }
}
