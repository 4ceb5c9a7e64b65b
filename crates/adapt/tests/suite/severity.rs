//! The severity rule of docs/method.md §4 at its boundaries, slack handling, and the special
//! critical cases.
//!
//! Boundary inputs are chosen so that r is computed exactly in binary floating point:
//! target 10 with integer measurements gives r = k/10 by one correctly rounded division,
//! which is the same double as the literal 0.1, 0.5 or 2.0.

use crate::common::*;
use approx::assert_relative_eq;
use s2c_adapt::*;

fn up(x: f64) -> f64 {
    f64::from_bits(x.to_bits() + 1)
}

fn req(kind: RequirementKind, target: f64, slack: f64) -> Requirements {
    Requirements::new([Requirement::new(kind, target, None, Some(slack)).unwrap()]).unwrap()
}

fn sev_settling(r: &Requirements, ts: f64) -> Option<Severity> {
    let m = Measurements {
        settling_time_worst: ts,
        ..good()
    };
    let v = check(r, &m);
    assert!(v.len() <= 1);
    v.first().map(|v| {
        assert_eq!(v.metric, Metric::SettlingTime);
        assert!(v.transient);
        v.severity
    })
}

#[test]
fn upper_bound_boundaries_without_slack() {
    let r = req(RequirementKind::SettlingTime, 10.0, 0.0);
    assert_eq!(sev_settling(&r, 10.0), None); // r = 0: met
    assert_eq!(sev_settling(&r, up(10.0)), Some(Severity::Low));
    assert_eq!(sev_settling(&r, 11.0), Some(Severity::Low)); // r = 0.1
    assert_eq!(sev_settling(&r, up(11.0)), Some(Severity::Medium));
    assert_eq!(sev_settling(&r, 15.0), Some(Severity::Medium)); // r = 0.5
    assert_eq!(sev_settling(&r, up(15.0)), Some(Severity::High));
    assert_eq!(sev_settling(&r, 30.0), Some(Severity::High)); // r = 2
    assert_eq!(sev_settling(&r, up(30.0)), Some(Severity::Critical));
}

#[test]
fn slack_is_a_tolerance() {
    // H∞ target 10, slack 1: the bound is 11, r = (m − 11)/10.
    let r = req(RequirementKind::HInfinityNorm, 10.0, 1.0);
    let sev = |h: f64| {
        check(
            &r,
            &Measurements {
                hinf_tzw: h,
                ..good()
            },
        )
        .first()
        .map(|v| (v.metric, v.severity, v.excess))
    };
    assert_eq!(sev(11.0), None);
    assert_eq!(sev(up(11.0)).map(|s| s.1), Some(Severity::Low));
    assert_eq!(sev(12.0).map(|s| s.1), Some(Severity::Low)); // r = 0.1
    assert_eq!(sev(up(12.0)).map(|s| s.1), Some(Severity::Medium));
    assert_eq!(sev(16.0).map(|s| s.1), Some(Severity::Medium)); // r = 0.5
    assert_eq!(sev(31.0).map(|s| s.1), Some(Severity::High)); // r = 2
    assert_eq!(sev(up(31.0)).map(|s| s.1), Some(Severity::Critical));
    let (metric, _, r16) = sev(16.0).unwrap();
    assert_eq!(metric, Metric::HInfinityNorm);
    assert!(same(r16, 0.5));
    // The default H∞ slack is 10 % of the target: 20 → bound 22.
    let d = Requirements::from_json(r#"{"h_infinity_norm": {"target": 20}}"#).unwrap();
    assert!(check(
        &d,
        &Measurements {
            hinf_tzw: 21.9,
            ..good()
        }
    )
    .is_empty());
    assert!(!check(
        &d,
        &Measurements {
            hinf_tzw: 22.1,
            ..good()
        }
    )
    .is_empty());
}

#[test]
fn hinf_requirement_is_checked_on_tzw_and_the_paper_basis_on_hcl() {
    // AC4's case (docs/results.md, issue 14): ‖T_zw‖∞ = 0.819 meets γ_req = 0.93 while the
    // paper's ‖H_cl‖∞ = 1.758 does not.
    let r = req(RequirementKind::HInfinityNorm, 0.93, 0.0);
    let m = Measurements {
        gamma: 1.9,
        hinf_tzw: 0.819,
        hinf_disturbance: 1.758,
        ..good()
    };
    assert!(check(&r, &m).is_empty(), "γ_c is not what is judged");
    let paper = check_on(Basis::Paper, &r, &m);
    assert_eq!(paper.len(), 1);
    assert!(same(paper[0].measured, 1.758));
    // The reverse (AC17's): ‖H_cl‖∞ below, ‖T_zw‖∞ far above γ_req.
    let m = Measurements {
        hinf_tzw: 18.8,
        hinf_disturbance: 9.0,
        ..good()
    };
    let r = req(RequirementKind::HInfinityNorm, 9.3, 0.93);
    assert!(check_on(Basis::Paper, &r, &m).is_empty());
    let v = check(&r, &m);
    assert_eq!(v.len(), 1);
    // r = (18.8 − 10.23) / 9.3
    assert_relative_eq!(v[0].excess, (18.8 - 10.23) / 9.3, max_relative = 1e-12);
}

#[test]
fn judgement_is_certified_only_by_a_bound_within_target_and_slack() {
    let r = Requirements::from_json(
        r#"{"h_infinity_norm": {"target": 2.0, "slack": 0.1},
            "decay_rate": {"target": 0.5, "slack": 0.0},
            "settling_time": {"target": 10.0, "slack": 0.0},
            "overshoot": {"target": 0.1, "slack": 0.0}}"#,
    )
    .unwrap();
    let m = Measurements {
        hinf_tzw: 2.05,
        max_re_eig: -0.6,
        settling_time_worst: 8.0,
        overshoot_worst: 0.08,
        ..good()
    };
    let bounds = CertifiedBounds {
        hinf: Some(2.0500001),
        decay_rate: Some(0.55),
        settling_time: Some(12.0), // above T_req: measured only
        overshoot: None,
    };
    let j = judge(&r, &m, &bounds);
    let verdict = |k| j.iter().find(|q| q.requirement == k).unwrap().verdict;
    assert_eq!(
        verdict(RequirementKind::HInfinityNorm),
        Verdict::MetCertified
    );
    assert_eq!(verdict(RequirementKind::DecayRate), Verdict::MetCertified);
    assert_eq!(verdict(RequirementKind::SettlingTime), Verdict::MetMeasured);
    assert_eq!(verdict(RequirementKind::Overshoot), Verdict::MetMeasured);
    // A measurement over the requirement is "not met" whatever a bound says, and an
    // unstable loop meets nothing.
    let worse = Measurements {
        overshoot_worst: 0.2,
        ..m.clone()
    };
    let j = judge(&r, &worse, &bounds);
    assert_eq!(j.iter().filter(|q| q.verdict == Verdict::NotMet).count(), 1);
    let unstable = Measurements { stable: false, ..m };
    assert!(judge(&r, &unstable, &bounds)
        .iter()
        .all(|q| q.verdict == Verdict::NotMet && q.certified_bound.is_none()));
    assert_eq!(Verdict::MetCertified.to_string(), "met (certified)");
}

#[test]
fn lower_bound_decay_rate_has_the_sign_reversed() {
    // decay target 10, slack 1: bound 9; measured decay = −max Re λ; r = (9 − d)/10.
    let r = req(RequirementKind::DecayRate, 10.0, 1.0);
    let sev = |d: f64| {
        check(
            &r,
            &Measurements {
                max_re_eig: -d,
                ..good()
            },
        )
        .iter()
        .find(|v| v.metric == Metric::DecayRate)
        .map(|v| {
            assert!(!v.transient);
            v.severity
        })
    };
    assert_eq!(sev(9.0), None);
    assert_eq!(sev(20.0), None);
    assert_eq!(sev(8.0), Some(Severity::Low)); // r = 0.1
    assert_eq!(sev(4.0), Some(Severity::Medium)); // r = 0.5
                                                  // r = 2 needs a decay of −11, i.e. an unstable loop: check it on the requirement.
    let d = r.decay_rate().unwrap();
    assert!(same(d.excess(-11.0), 2.0));
    assert_eq!(Severity::from_excess(d.excess(-11.0)), Some(Severity::High));
    assert_eq!(
        Severity::from_excess(d.excess(-11.5)),
        Some(Severity::Critical)
    ); // r = 2.05
}

#[test]
fn overshoot_boundaries_with_exact_fractions() {
    // target 0.25 (exact), slack 0: r = (m − 0.25)/0.25.
    let r = req(RequirementKind::Overshoot, 0.25, 0.0);
    let sev = |o: f64| {
        check(
            &r,
            &Measurements {
                overshoot_worst: o,
                ..good()
            },
        )
        .first()
        .map(|v| v.severity)
    };
    assert_eq!(sev(0.25), None);
    assert_eq!(sev(0.375), Some(Severity::Medium)); // r = 0.5
    assert_eq!(sev(up(0.375)), Some(Severity::High));
    assert_eq!(sev(0.75), Some(Severity::High)); // r = 2
    assert_eq!(sev(up(0.75)), Some(Severity::Critical));
}

#[test]
fn never_settled_unstable_failed_and_nan_are_critical() {
    let r = nn1();
    // A trial that never settles: critical, measured ∞, even though the settled trials
    // were fast.
    let m = Measurements {
        not_settled: 1,
        settling_time_worst: 1.0,
        ..good()
    };
    let v = check(&r, &m);
    assert_eq!(v.len(), 1);
    assert_eq!(v[0].metric, Metric::SettlingTime);
    assert_eq!(v[0].severity, Severity::Critical);
    assert!(v[0].measured.is_infinite());
    // Unstable: a critical stability violation first, then the requirements.
    let m = Measurements {
        stable: false,
        max_re_eig: 0.3,
        ..good()
    };
    let v = check(&r, &m);
    assert_eq!(v[0].metric, Metric::Stability);
    assert_eq!(v[0].severity, Severity::Critical);
    assert!(!v[0].transient);
    assert!(v.iter().any(|v| v.metric == Metric::DecayRate));
    // A verifier flag "stable" with max Re λ ≥ 0 still counts as unstable.
    assert_eq!(
        check(
            &r,
            &Measurements {
                max_re_eig: 0.0,
                ..good()
            }
        )[0]
        .metric,
        Metric::Stability
    );
    // Failed synthesis: exactly one critical violation.
    for s in [SynthesisStatus::Infeasible, SynthesisStatus::Failed] {
        let v = check(&r, &Measurements::failed(s));
        assert_eq!(v.len(), 1);
        assert_eq!(v[0].metric, Metric::Synthesis);
        assert_eq!(v[0].severity, Severity::Critical);
    }
    // Inaccurate synthesis still has a design and is checked normally.
    assert!(check(
        &r,
        &Measurements {
            synthesis: SynthesisStatus::Inaccurate,
            ..good()
        }
    )
    .is_empty());
    // NaN cannot show a requirement met.
    let v = check(
        &r,
        &Measurements {
            overshoot_worst: f64::NAN,
            ..good()
        },
    );
    assert_eq!(v.len(), 1);
    assert_eq!(v[0].severity, Severity::Critical);
}

#[test]
fn nn1_iteration_0_of_the_paper() {
    // Paper Table "NN1 detailed design history", iteration 0: γ 14.64, max Re λ −0.21,
    // ‖H_cl‖∞ 6.57, OS 93.9 %, T_s 18.6 s. Hand-computed excesses:
    //   overshoot (0.939 − 0.15)/0.1 = 7.89 → critical
    //   settling  (18.6 − 18)/16   = 0.0375 → low
    //   decay     (0.25 − 0.21)/0.25 = 0.16 → medium
    //   H∞        6.57 ≤ 22 → met.
    // The paper counts 2 violations; it did not check the decay rate as a requirement
    // (its table shows α = 3.9/16 = 0.244), s2c does (docs/method.md §4).
    let m = Measurements {
        max_re_eig: -0.21,
        gamma: 14.64,
        hinf_disturbance: 6.57,
        overshoot_worst: 0.939,
        settling_time_worst: 18.6,
        ..good()
    };
    let v = check(&nn1(), &m);
    let got: Vec<_> = v.iter().map(|v| (v.metric, v.severity)).collect();
    assert_eq!(
        got,
        vec![
            (Metric::SettlingTime, Severity::Low),
            (Metric::Overshoot, Severity::Critical),
            (Metric::DecayRate, Severity::Medium),
        ]
    );
    approx::assert_relative_eq!(v[0].excess, 0.0375, max_relative = 1e-12);
    approx::assert_relative_eq!(v[1].excess, 7.89, max_relative = 1e-12);
    approx::assert_relative_eq!(v[2].excess, 0.16, max_relative = 1e-12);
    assert_eq!(transient_severity(&v), Some(Severity::Critical));
}

#[test]
fn check_uses_the_original_requirements_not_relaxed_ones() {
    let r = nn1();
    let relax = Relaxation {
        requirement: RequirementKind::SettlingTime,
        priority: Priority::Medium,
        original: 16.0,
        old: 16.0,
        new: 17.0,
        reason: "test".into(),
        iteration: 3,
    };
    let relaxed = r.relaxed(&[relax]).unwrap();
    let m = Measurements {
        settling_time_worst: 18.5,
        ..good()
    };
    assert!(check(&relaxed, &m).is_empty()); // 18.5 ≤ 17 + 2
    assert_eq!(check(&r, &m).len(), 1); // but 18.5 > 16 + 2
}
