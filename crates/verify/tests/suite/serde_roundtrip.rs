//! serde round trips of the reports and options, non-finite values included (the
//! `s2c_json` convention: "inf", "-inf", "nan").

use serde::de::DeserializeOwned;
use serde::Serialize;

use crate::common::ss;
use s2c_lti::TimeDomain;
use s2c_verify::{
    hinf_norm, initial_response, monte_carlo, monte_carlo_trials, HinfMethod, HinfNorm,
    HinfNormOptions, MonteCarloOptions, MonteCarloReport, Response, SimulationOptions,
    TrialMetrics,
};

const C: TimeDomain = TimeDomain::Continuous;

/// [`s2c_json::round_trip`], failing the test on any difference.
fn round_trip<T: Serialize + DeserializeOwned>(x: &T) -> (T, String) {
    s2c_json::round_trip(x).unwrap_or_else(|e| panic!("{e}"))
}

/// Bitwise equal, or both NaN.
fn same_or_nan(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

fn scalar(a: f64) -> s2c_lti::StateSpace {
    ss(&[&[a]], &[&[1.0]], &[&[1.0]], &[&[0.0]], C)
}

#[test]
fn hinf_norm_of_an_unstable_system_is_inf_with_a_nan_peak_and_reads_back() {
    let h = hinf_norm(&scalar(0.5), &HinfNormOptions::default()).unwrap();
    assert!(h.value.is_infinite() && h.peak_frequency.is_nan());
    let (back, text) = round_trip(&h);
    assert!(
        text.contains(r#""value":"inf","peak_frequency":"nan""#),
        "{text}"
    );
    assert!(same_or_nan(back.value, h.value));
    assert!(same_or_nan(back.peak_frequency, h.peak_frequency));
    assert_eq!((back.iterations, back.method), (h.iterations, h.method));
}

#[test]
fn hinf_norm_with_its_peak_at_infinite_frequency_reads_back_equal() {
    // (s + 1)/(s + 2) = 1 − 1/(s + 2): the supremum 1 is reached at ω = ∞.
    let sys = ss(&[&[-2.0]], &[&[1.0]], &[&[-1.0]], &[&[1.0]], C);
    for method in [HinfMethod::TwoStep, HinfMethod::Bisection] {
        let opts = HinfNormOptions {
            method,
            ..HinfNormOptions::default()
        };
        let h = hinf_norm(&sys, &opts).unwrap();
        assert!(h.peak_frequency.is_infinite());
        let (back, text) = round_trip(&h);
        assert!(text.contains(r#""peak_frequency":"inf""#), "{text}");
        assert_eq!(back, h);
    }
    // A finite peak: the numbers are written exactly.
    let h = hinf_norm(&scalar(-1.0), &HinfNormOptions::default()).unwrap();
    let (back, _) = round_trip(&h);
    assert_eq!(back, h);
    assert!(h.value.is_finite() && h.peak_frequency.is_finite());
}

#[test]
fn monte_carlo_report_with_trials_that_never_settle_reads_back() {
    // ẋ = −0.01 x: ‖x(20)‖ = e^{−0.2} ≈ 0.82 of the peak, outside the 2 % band.
    let slow = monte_carlo(&scalar(-0.01), &MonteCarloOptions::default()).unwrap();
    assert_eq!(slow.settling_time.not_settled, slow.trials);
    assert_eq!(slow.settling_time.max, None);
    let (back, text) = round_trip(&slow);
    assert_eq!(back, slow);
    assert!(text.contains(r#""max":null"#), "{text}");

    // ẋ = 1000 x overflows: overshoot +∞ in every trial, and the step response too.
    let opts = MonteCarloOptions {
        trials: 3,
        ..MonteCarloOptions::default()
    };
    let blown = monte_carlo(&scalar(1000.0), &opts).unwrap();
    assert!(blown.overshoot.max.is_infinite());
    assert!(blown.step_response[0].peak.is_infinite());
    let (back, text) = round_trip(&blown);
    assert!(text.contains(r#""max":"inf""#), "{text}");
    assert!(text.contains(r#""peak":"inf""#), "{text}");
    assert_eq!(back, blown);

    let trials: Vec<TrialMetrics> = monte_carlo_trials(&scalar(1000.0), &opts).unwrap();
    assert!(trials.iter().all(|t| t.overshoot.is_infinite()));
    let (back, _) = round_trip(&trials);
    assert_eq!(back, trials);
}

#[test]
fn a_monte_carlo_report_written_by_serde_json_alone_no_longer_fails_silently() {
    // What serde_json writes for +∞ without the convention: `null`. Read as NaN
    // ("not defined"), never as a number, so the loss is visible.
    let blown = monte_carlo(
        &scalar(1000.0),
        &MonteCarloOptions {
            trials: 2,
            ..MonteCarloOptions::default()
        },
    )
    .unwrap();
    let text = serde_json::to_string(&blown)
        .unwrap()
        .replace(r#""inf""#, "null");
    let read: MonteCarloReport = serde_json::from_str(&text).unwrap();
    assert!(read.overshoot.max.is_nan());
}

#[test]
fn responses_with_overflowing_values_round_trip() {
    let r = initial_response(
        &scalar(1000.0),
        &[1.0],
        &SimulationOptions {
            horizon: 1.0,
            dt: 0.1,
        },
    )
    .unwrap();
    assert!(r.values.last().unwrap()[0].is_infinite());
    let (back, text) = round_trip(&r);
    assert!(text.contains(r#"["inf"]"#), "{text}");
    assert_eq!(back, r);
    // NaN entries read as NaN.
    let read: Response = serde_json::from_str(
        r#"{"dt": 0.5, "time": [0, 0.5], "values": [["nan", 1], [2.0, "-inf"]]}"#,
    )
    .unwrap();
    assert!(read.values[0][0].is_nan());
    assert!(same_or_nan(read.values[1][1], f64::NEG_INFINITY));
    assert!(same_or_nan(read.time[1], 0.5));
}

#[test]
fn options_round_trip_and_missing_fields_take_their_defaults() {
    let h = HinfNormOptions {
        method: HinfMethod::Bisection,
        rel_tol: 1e-6,
        ..HinfNormOptions::default()
    };
    let (back, text) = round_trip(&h);
    assert_eq!(back, h);
    assert!(text.contains(r#""method":"bisection""#), "{text}");
    let partial: HinfNormOptions = serde_json::from_str(r#"{"rel_tol": 1e-6}"#).unwrap();
    assert_eq!(
        partial,
        HinfNormOptions {
            rel_tol: 1e-6,
            ..HinfNormOptions::default()
        }
    );

    let m = MonteCarloOptions {
        trials: 10,
        seed: 7,
        ..MonteCarloOptions::default()
    };
    let (back, _) = round_trip(&m);
    assert_eq!(back, m);
    let partial: MonteCarloOptions = serde_json::from_str(r#"{"trials": 10, "seed": 7}"#).unwrap();
    assert_eq!(partial, m);
    assert_eq!(
        serde_json::from_str::<MonteCarloOptions>("{}").unwrap(),
        MonteCarloOptions::default()
    );

    let s = SimulationOptions {
        horizon: 5.0,
        dt: 0.001,
    };
    let (back, _) = round_trip(&s);
    assert_eq!(back, s);
    assert_eq!(
        serde_json::from_str::<SimulationOptions>(r#"{"dt": 0.001}"#).unwrap(),
        SimulationOptions {
            dt: 0.001,
            ..SimulationOptions::default()
        }
    );
}

#[test]
fn hinf_norm_is_read_from_the_convention_text() {
    let h: HinfNorm = serde_json::from_str(
        r#"{"value": "inf", "peak_frequency": "nan", "iterations": 0, "method": "two_step"}"#,
    )
    .unwrap();
    assert!(h.value.is_infinite() && h.peak_frequency.is_nan());
    assert!(serde_json::from_str::<HinfNorm>(
        r#"{"value": "big", "peak_frequency": 1, "iterations": 0, "method": "two_step"}"#
    )
    .is_err());
}
