//! Exact-discretisation simulation and step-response metrics against closed forms.

use crate::common::ss;
use approx::assert_relative_eq;
use s2c_lti::TimeDomain;
use s2c_verify::{
    initial_response, step_metrics, step_response, Discretised, SimulationOptions, VerifyError,
};

const C: TimeDomain = TimeDomain::Continuous;

#[test]
fn initial_response_is_exact_for_a_jordan_block() {
    // A = [[−a, k], [0, −a]]: e^{At} = e^{−at} [[1, kt], [0, 1]].
    let (a, k) = (0.7, 3.0);
    let sys = ss(
        &[&[-a, k], &[0.0, -a]],
        &[&[0.0], &[0.0]],
        &[&[1.0, 0.0]],
        &[&[0.0]],
        C,
    );
    let x0 = [0.3, -1.2];
    let r = initial_response(&sys, &x0, &SimulationOptions::default()).unwrap();
    assert_eq!(r.values.len(), 2001);
    for kk in [0usize, 1, 10, 500, 2000] {
        let t = kk as f64 * 0.01;
        let e = (-a * t).exp();
        let exact = [e * (x0[0] + k * t * x0[1]), e * x0[1]];
        for (got, want) in r.values[kk].iter().zip(exact) {
            // Φ^k accumulates about k rounding errors of size ε relative to ‖x‖.
            assert!((got - want).abs() <= 1e-12, "k = {kk}");
        }
        assert_relative_eq!(r.time[kk], t, max_relative = 1e-15);
    }
}

#[test]
fn zoh_step_is_exact_for_first_order() {
    // 1/(s + 2): y(t) = (1 − e^{−2t})/2 at every sample (a step is held exactly by ZOH).
    let sys = ss(&[&[-2.0]], &[&[1.0]], &[&[1.0]], &[&[0.0]], C);
    let opts = SimulationOptions {
        horizon: 5.0,
        dt: 0.05,
    };
    let r = step_response(&sys, 0, &opts).unwrap();
    for (t, y) in r.time.iter().zip(&r.values) {
        assert!((y[0] - 0.5 * (1.0 - (-2.0 * t).exp())).abs() <= 1e-14);
    }
    let m = step_metrics(&sys, 0, &opts, 0.02).unwrap();
    assert_relative_eq!(m.final_value.unwrap(), 0.5, max_relative = 1e-15);
    // Monotone rise: no overshoot; |y − y∞| = e^{−2t}/2 ≤ 0.02·0.5 from t = ln(50)/2 on.
    assert!(m.overshoot.unwrap() == 0.0);
    let ts = m.settling_time.unwrap();
    let exact = 50f64.ln() / 2.0;
    assert!(ts >= exact && ts <= exact + 0.05 + 1e-12, "{ts} vs {exact}");
}

#[test]
fn second_order_step_overshoot_and_peak_time() {
    // ω_n²/(s² + 2ζω_n s + ω_n²): overshoot e^{−πζ/√(1−ζ²)} at t_p = π/(ω_n√(1−ζ²)).
    let (zeta, wn) = (0.3f64, 2.0f64);
    let sys = ss(
        &[&[0.0, 1.0], &[-wn * wn, -2.0 * zeta * wn]],
        &[&[0.0], &[wn * wn]],
        &[&[1.0, 0.0]],
        &[&[0.0]],
        C,
    );
    let opts = SimulationOptions {
        horizon: 20.0,
        dt: 0.001,
    };
    let m = step_metrics(&sys, 0, &opts, 0.02).unwrap();
    let wd = wn * (1.0 - zeta * zeta).sqrt();
    let overshoot = (-std::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt()).exp();
    // The sampled peak is within O(dt²) below the continuous one.
    assert!(m.overshoot.unwrap() <= overshoot + 1e-12);
    assert_relative_eq!(m.overshoot.unwrap(), overshoot, max_relative = 1e-4);
    assert!((m.peak_time - std::f64::consts::PI / wd).abs() <= 0.001);
    // The error envelope e^{−ζω_n t}/√(1−ζ²) bounds |y − 1|, so settling happens no later
    // than the envelope's 2 % time.
    let envelope = ((0.02 * (1.0 - zeta * zeta).sqrt()).ln() / (-zeta * wn)) + 0.001;
    assert!(m.settling_time.unwrap() <= envelope);
}

#[test]
fn unstable_step_has_no_final_value() {
    let sys = ss(&[&[0.5]], &[&[1.0]], &[&[1.0]], &[&[0.0]], C);
    let m = step_metrics(&sys, 0, &SimulationOptions::default(), 0.02).unwrap();
    assert!(m.final_value.is_none() && m.overshoot.is_none() && m.settling_time.is_none());
}

#[test]
fn discrete_models_use_their_sample_time() {
    let sys = ss(
        &[&[0.5]],
        &[&[1.0]],
        &[&[1.0]],
        &[&[0.0]],
        TimeDomain::discrete(0.2).unwrap(),
    );
    let d = Discretised::new(&sys, 0.01).unwrap();
    assert_relative_eq!(d.dt(), 0.2);
    let r = initial_response(
        &sys,
        &[1.0],
        &SimulationOptions {
            horizon: 1.0,
            dt: 0.01,
        },
    )
    .unwrap();
    // 1 s at T = 0.2: five steps, x[k] = 0.5^k.
    assert_eq!(r.values.len(), 6);
    assert_relative_eq!(r.values[5][0], 0.5f64.powi(5), max_relative = 1e-15);
}

#[test]
fn bad_input_is_a_typed_error() {
    let sys = ss(&[&[-1.0]], &[&[1.0]], &[&[1.0]], &[&[0.0]], C);
    let o = SimulationOptions::default();
    assert!(matches!(
        initial_response(&sys, &[1.0, 2.0], &o),
        Err(VerifyError::Dimension { what: "x0", .. })
    ));
    assert!(matches!(
        initial_response(&sys, &[f64::NAN], &o),
        Err(VerifyError::NonFinite { what: "x0", .. })
    ));
    assert!(matches!(
        step_response(&sys, 1, &o),
        Err(VerifyError::InvalidChannel {
            channel: 1,
            inputs: 1
        })
    ));
    for (field, opts) in [
        ("dt", SimulationOptions { dt: 0.0, ..o }),
        ("dt", SimulationOptions { dt: f64::NAN, ..o }),
        ("horizon", SimulationOptions { horizon: -1.0, ..o }),
        ("horizon", SimulationOptions { horizon: 1e9, ..o }),
    ] {
        match initial_response(&sys, &[1.0], &opts) {
            Err(VerifyError::InvalidOption { option, .. }) => assert_eq!(option, field),
            other => panic!("{field}: {other:?}"),
        }
    }
    assert!(matches!(
        step_metrics(&sys, 0, &o, 1.5),
        Err(VerifyError::InvalidOption { option: "band", .. })
    ));
}

/// `Discretised::{initial_response, step_response, step_metrics}` take a raw step count:
/// 1 << 60 used to abort on the allocation and usize::MAX to overflow `steps + 1`. Both
/// are now the MAX_STEPS error, and MAX_STEPS itself is not refused by the check.
#[test]
fn raw_step_counts_above_max_steps_are_refused() {
    let sys = ss(&[&[-1.0]], &[&[1.0]], &[&[1.0]], &[&[0.0]], C);
    let d = Discretised::new(&sys, 0.1).unwrap();
    for steps in [1 << 60, usize::MAX, s2c_verify::MAX_STEPS + 1] {
        for result in [
            d.initial_response(&[1.0], steps).map(|_| ()),
            d.step_response(0, steps).map(|_| ()),
            d.step_metrics(0, steps, 0.02).map(|_| ()),
        ] {
            assert!(
                matches!(
                    result,
                    Err(VerifyError::InvalidOption {
                        option: "steps",
                        ..
                    })
                ),
                "steps = {steps}: {result:?}"
            );
        }
    }
    // A small count still works: x[3] = e^{-0.3} from x0 = 1 (closed form, 1e-15).
    let r = d.initial_response(&[1.0], 3).unwrap();
    assert_eq!(r.values.len(), 4);
    assert_relative_eq!(r.values[3][0], (-0.3f64).exp(), max_relative = 1e-14);
}

/// A = [[−1, −1], [−1, −1]] at dt = horizon = 1e308: A·dt is finite but its 1-norm
/// overflows, which sent the matrix exponential into about 2^31 squarings. Now a typed
/// Overflow error from s2c-lti, returned at once.
#[test]
fn step_response_with_overflowing_exponent_norm_is_an_error() {
    let sys = ss(
        &[&[-1.0, -1.0], &[-1.0, -1.0]],
        &[&[1.0], &[0.0]],
        &[&[1.0, 0.0]],
        &[&[0.0]],
        C,
    );
    let opts = SimulationOptions {
        horizon: 1e308,
        dt: 1e308,
    };
    let r = step_response(&sys, 0, &opts);
    assert!(
        matches!(r, Err(VerifyError::Lti(s2c_lti::LtiError::Overflow { .. }))),
        "{r:?}"
    );
}
