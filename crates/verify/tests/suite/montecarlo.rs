//! The Monte Carlo protocol of docs/method.md §4 against closed-form transients.

use crate::common::ss;
use approx::assert_relative_eq;
use faer::mat;
use s2c_lti::{StateSpace, TimeDomain};
use s2c_verify::{
    initial_conditions, initial_response, monte_carlo, monte_carlo_trials, trial_metrics,
    MonteCarloOptions, SimulationOptions, VerifyError,
};

const C: TimeDomain = TimeDomain::Continuous;

#[test]
fn scalar_decay_settles_at_ln50_over_a() {
    // A = −aI: ‖x(t)‖ = e^{−at}‖x0‖ for every x0; the 2 % band is crossed at ln(50)/a, and
    // the settling time is the next sample: in [ln 50/a, ln 50/a + dt]. No overshoot.
    for a in [0.5, 1.3, 4.0] {
        let sys = ss(
            &[&[-a, 0.0, 0.0], &[0.0, -a, 0.0], &[0.0, 0.0, -a]],
            &[&[1.0], &[0.0], &[0.0]],
            &[&[1.0, 1.0, 1.0]],
            &[&[0.0]],
            C,
        );
        let r = monte_carlo(&sys, &MonteCarloOptions::default()).unwrap();
        assert_eq!(r.trials, 50);
        assert_eq!(r.settling_time.not_settled, 0);
        let exact = 50f64.ln() / a;
        for t in [
            r.settling_time.median.unwrap(),
            r.settling_time.max.unwrap(),
        ] {
            assert!(
                t >= exact - 1e-12 && t <= exact + 0.01 + 1e-12,
                "a = {a}: {t} vs {exact}"
            );
        }
        assert!(r.overshoot.max == 0.0 && r.overshoot.median == 0.0);
    }
}

/// sup over ‖x0‖ = 1 of ‖e^{At} x0‖ for A = [[−a, k], [0, −a]]:
/// e^{−at} σ_max([[1, kt], [0, 1]]) = e^{−at}(kt/2 + √(1 + (kt/2)²)).
fn jordan_gain(a: f64, k: f64, t: f64) -> f64 {
    let h = 0.5 * k * t;
    (-a * t).exp() * (h + (1.0 + h * h).sqrt())
}

#[test]
fn non_normal_peak_matches_the_analytic_transient() {
    let (a, k) = (1.0, 10.0);
    let sys = ss(
        &[&[-a, k], &[0.0, -a]],
        &[&[1.0], &[0.0]],
        &[&[1.0, 0.0]],
        &[&[0.0]],
        C,
    );
    // The analytic worst case over x0 and t, maximised on a fine grid of the closed form.
    let sup = (0..=200_000)
        .map(|i| jordan_gain(a, k, i as f64 * 1e-5))
        .fold(0.0, f64::max);
    let r = monte_carlo(&sys, &MonteCarloOptions::default()).unwrap();
    // No sampled trial can exceed the supremum over all x0 and t ...
    assert!(
        r.overshoot.max <= sup - 1.0 + 1e-9,
        "{} > {}",
        r.overshoot.max,
        sup - 1.0
    );
    // ... and the best of 50 random directions in the plane comes close to it.
    assert!(
        r.overshoot.max >= 0.99 * (sup - 1.0),
        "{} vs {}",
        r.overshoot.max,
        sup - 1.0
    );

    // A single chosen x0 = (0, 1): ‖x(t)‖ = e^{−at}√(1 + k²t²), peak at
    // t* = (k + √(k² − 4a²))/(2ak) (k > 2a).
    let norm = |t: f64| (-a * t).exp() * (1.0 + k * k * t * t).sqrt();
    let t_star = (k + (k * k - 4.0 * a * a).sqrt()) / (2.0 * a * k);
    let peak = norm(t_star);
    let opts = SimulationOptions::default();
    let resp = initial_response(&sys, &[0.0, 1.0], &opts).unwrap();
    let norms: Vec<f64> = resp
        .values
        .iter()
        .map(|x| x.iter().map(|v| v * v).sum::<f64>().sqrt())
        .collect();
    let m = trial_metrics(&norms, 0.01, 0.02);
    // Sampling at dt = 0.01 loses at most (dt/2)²·|f''|/2 of the peak.
    assert!(m.overshoot <= peak - 1.0 + 1e-12);
    assert_relative_eq!(m.overshoot, peak - 1.0, max_relative = 1e-4);
    // Settling: the band 0.02·peak is crossed (downwards, for good) at the root t_s of
    // norm(t) = 0.02·peak beyond t*, found by bisection on the closed form.
    let target = 0.02 * peak;
    let (mut lo, mut hi) = (t_star, 20.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if norm(mid) > target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let ts = m.settling_time.unwrap();
    assert!(ts >= lo - 1e-9 && ts <= lo + 0.01 + 1e-9, "{ts} vs {lo}");
}

#[test]
fn fixed_seed_is_bit_identical() {
    let sys = ss(
        &[&[-0.3, 2.0, 0.0], &[-2.0, -0.3, 1.0], &[0.0, 0.0, -1.5]],
        &[&[1.0], &[0.0], &[0.5]],
        &[&[1.0, 0.0, 1.0]],
        &[&[0.1]],
        C,
    );
    let opts = MonteCarloOptions::default();
    let a = monte_carlo(&sys, &opts).unwrap();
    let b = monte_carlo(&sys, &opts).unwrap();
    assert_eq!(a, b);
    let ja = serde_json::to_string(&a).unwrap();
    assert_eq!(ja, serde_json::to_string(&b).unwrap());
    assert_eq!(
        monte_carlo_trials(&sys, &opts).unwrap(),
        monte_carlo_trials(&sys, &opts).unwrap()
    );
    // Another seed draws other initial conditions, hence other metrics.
    let c = monte_carlo(&sys, &MonteCarloOptions { seed: 7, ..opts }).unwrap();
    assert_ne!(ja, serde_json::to_string(&c).unwrap());
    // The JSON has the documented shape.
    let v: serde_json::Value = serde_json::from_str(&ja).unwrap();
    for key in ["median", "max", "not_settled"] {
        assert!(v["settling_time"].get(key).is_some());
    }
    assert!(v["overshoot"].get("median").is_some() && v["overshoot"].get("max").is_some());
    assert_eq!(v["step_response"].as_array().unwrap().len(), 1);
}

#[test]
fn initial_conditions_follow_the_documented_stream() {
    use rand::{Rng, SeedableRng};
    // Re-draw by hand: ChaCha8Rng::seed_from_u64(42), StandardNormal, trial by trial.
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(42);
    let x0 = initial_conditions(4, 50, 42);
    for x in &x0 {
        let g: Vec<f64> = (0..4)
            .map(|_| rng.sample::<f64, _>(rand_distr::StandardNormal))
            .collect();
        let n = g.iter().map(|v| v * v).sum::<f64>().sqrt();
        for (a, b) in x.iter().zip(&g) {
            assert_relative_eq!(*a, b / n, max_relative = 1e-15);
        }
    }
}

#[test]
fn slow_loop_is_not_settled_and_extension_fixes_it() {
    // ln(50)/0.1 ≈ 39.1 s > 20 s: no trial settles; it is not reported as 20 s.
    let sys = ss(
        &[&[-0.1, 0.0], &[0.0, -0.1]],
        &[&[1.0], &[0.0]],
        &[&[1.0, 0.0]],
        &[&[0.0]],
        C,
    );
    let r = monte_carlo(&sys, &MonteCarloOptions::default()).unwrap();
    assert_eq!(r.settling_time.not_settled, 50);
    assert!(r.settling_time.max.is_none() && r.settling_time.median.is_none());
    // A requirement of 20 s extends the horizon to 50 s (docs/method.md §4).
    let opts = MonteCarloOptions::default()
        .extended_for_settling(20.0)
        .unwrap();
    assert_relative_eq!(opts.horizon, 50.0);
    let r = monte_carlo(&sys, &opts).unwrap();
    assert_eq!(r.settling_time.not_settled, 0);
    let exact = 50f64.ln() / 0.1;
    assert!((r.settling_time.max.unwrap() - exact).abs() <= 0.01 + 1e-9);
}

#[test]
fn discrete_loop_uses_its_sample_time() {
    // x[k+1] = 0.9 x[k], T = 0.5: the last k with 0.9^k > 0.02 is ⌊ln 50 / ln(1/0.9)⌋ = 37,
    // so every trial settles at 38·T = 19 s.
    let sys = ss(
        &[&[0.9, 0.0], &[0.0, 0.9]],
        &[&[1.0], &[0.0]],
        &[&[1.0, 0.0]],
        &[&[0.0]],
        TimeDomain::discrete(0.5).unwrap(),
    );
    let r = monte_carlo(&sys, &MonteCarloOptions::default()).unwrap();
    assert_relative_eq!(r.dt, 0.5);
    let last = (50f64.ln() / (1.0 / 0.9f64).ln()).floor();
    assert_relative_eq!(last, 37.0);
    assert_relative_eq!(
        r.settling_time.max.unwrap(),
        (last + 1.0) * 0.5,
        max_relative = 1e-15
    );
    assert_relative_eq!(r.settling_time.median.unwrap(), 19.0, max_relative = 1e-15);
    // Step into channel 0 of 1/(z − 0.9): final value 10.
    assert_relative_eq!(
        r.step_response[0].final_value.unwrap(),
        10.0,
        max_relative = 1e-12
    );
}

#[test]
fn unstable_loop_is_not_settled() {
    for a in [1.0, 100.0] {
        let sys = ss(&[&[a]], &[&[1.0]], &[&[1.0]], &[&[0.0]], C);
        let r = monte_carlo(&sys, &MonteCarloOptions::default()).unwrap();
        assert_eq!(r.settling_time.not_settled, 50);
        assert!(r.settling_time.max.is_none());
        if a > 10.0 {
            // e^{100·20} overflows: overshoot +∞ rather than NaN or a panic.
            assert!(r.overshoot.max.is_infinite());
        } else {
            assert_relative_eq!(r.overshoot.max, 20f64.exp() - 1.0, max_relative = 1e-9);
        }
        assert!(r.step_response[0].settling_time.is_none());
    }
}

#[test]
fn invalid_options_are_typed_errors() {
    let sys = ss(&[&[-1.0]], &[&[1.0]], &[&[1.0]], &[&[0.0]], C);
    let o = MonteCarloOptions::default();
    for (field, opts) in [
        ("trials", MonteCarloOptions { trials: 0, ..o }),
        (
            "horizon",
            MonteCarloOptions {
                horizon: f64::NAN,
                ..o
            },
        ),
        ("horizon", MonteCarloOptions { horizon: 0.0, ..o }),
        ("dt", MonteCarloOptions { dt: -0.01, ..o }),
        ("band", MonteCarloOptions { band: 0.0, ..o }),
        ("band", MonteCarloOptions { band: 1.0, ..o }),
    ] {
        match monte_carlo(&sys, &opts) {
            Err(VerifyError::InvalidOption { option, .. }) => assert_eq!(option, field),
            other => panic!("{field}: {other:?}"),
        }
    }
    assert!(o.extended_for_settling(f64::NAN).is_err());
    assert!(o.extended_for_settling(-3.0).is_err());
}

/// `measured_states`: the first k states are drawn and measured, the rest start at 0. A
/// loop (x, x_k) with ẋ = −x + 5 x_k, ẋ_k = −2 x_k and x_k(0) = 0 is ẋ = −x: ‖x(t)‖ = e^{−t}
/// settles (2 %) at ln 50 without overshoot, although x_k would excite x if it were drawn.
#[test]
fn measured_states_start_the_rest_at_rest() {
    let sys = StateSpace::new(
        mat![[-1.0, 5.0], [0.0, -2.0]],
        mat![[1.0], [0.0]],
        mat![[1.0, 0.0]],
        mat![[0.0]],
        TimeDomain::Continuous,
    )
    .unwrap();
    let o = MonteCarloOptions {
        measured_states: Some(1),
        ..MonteCarloOptions::default()
    };
    let r = monte_carlo(&sys, &o).unwrap();
    assert!((r.settling_time.max.unwrap() - 50f64.ln()).abs() <= 0.01);
    assert!(r.overshoot.max <= 1e-12, "{}", r.overshoot.max);
    // Drawn on both states, x_k drives x up: overshoot.
    let all = monte_carlo(&sys, &MonteCarloOptions::default()).unwrap();
    assert!(all.overshoot.max > 0.1, "{}", all.overshoot.max);
    for k in [0, 3] {
        let e = monte_carlo(
            &sys,
            &MonteCarloOptions {
                measured_states: Some(k),
                ..MonteCarloOptions::default()
            },
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("measured_states"), "{e}");
    }
}
