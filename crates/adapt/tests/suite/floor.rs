//! The gamma floor of docs/method.md §5: hand-computed cases and properties over random
//! sequences.

use crate::common::*;
use approx::assert_relative_eq;
use proptest::prelude::*;
use s2c_adapt::*;

/// Relative tolerance for hand-computed products like 10 · 1.2 · 1.5 = 18, which carry a
/// few ulps of rounding.
const TOL: f64 = 1e-12;

fn floor(gmin: f64, gt: f64, sev: Severity, last: Option<f64>, i: u32) -> f64 {
    gamma_floor(gmin, gt, sev, last, i).unwrap().value
}

#[test]
fn nn1_case_of_the_paper() {
    // γ_target 20, γ_last 14.64, high, i = 1: min(18, max(0, 4, 73.2)) = 18.
    let f = gamma_floor(0.0, 20.0, Severity::High, Some(14.64), 1).unwrap();
    assert_relative_eq!(f.base, 4.0, max_relative = TOL);
    assert_relative_eq!(f.hist.unwrap(), 73.2, max_relative = TOL);
    assert_relative_eq!(f.cap, 18.0, max_relative = TOL);
    assert_relative_eq!(f.value, 18.0, max_relative = TOL);
}

#[test]
fn every_severity_at_iterations_1_6_10() {
    // γ_target 100, γ_last 10, γ_min 0. Iteration factor 1 (i = 1), 1.5 (i = 6 and i = 10,
    // capped at min(i − 1, 5) = 5). γ_hist = 10 · m · factor, γ_base = fraction · 100.
    //   low:      base 5,  hist 12 / 18 / 18    → 12, 18, 18
    //   medium:   base 10, hist 20 / 30 / 30    → 20, 30, 30
    //   high:     base 20, hist 50 / 75 / 75    → 50, 75, 75
    //   critical: base 20, hist 100 / 150 / 150 → capped at 0.9 · 100 = 90
    let cases = [
        (Severity::Low, [12.0, 18.0, 18.0]),
        (Severity::Medium, [20.0, 30.0, 30.0]),
        (Severity::High, [50.0, 75.0, 75.0]),
        (Severity::Critical, [90.0, 90.0, 90.0]),
    ];
    for (sev, want) in cases {
        for (i, w) in [1, 6, 10].into_iter().zip(want) {
            assert_relative_eq!(floor(0.0, 100.0, sev, Some(10.0), i), w, max_relative = TOL);
        }
    }
    // Critical below the cap: γ_last 5 → hist 50 (i = 1), 75 (i = 6).
    assert_relative_eq!(
        floor(0.0, 100.0, Severity::Critical, Some(5.0), 1),
        50.0,
        max_relative = TOL
    );
    assert_relative_eq!(
        floor(0.0, 100.0, Severity::Critical, Some(5.0), 6),
        75.0,
        max_relative = TOL
    );
    // Iteration 4: factor 1.3; high, γ_last 10 → 65.
    let f = gamma_floor(0.0, 100.0, Severity::High, Some(10.0), 4).unwrap();
    assert_relative_eq!(f.iteration_factor, 1.3, max_relative = TOL);
    assert_relative_eq!(f.value, 65.0, max_relative = TOL);
}

#[test]
fn base_term_and_current_floor_can_dominate() {
    // γ_last 1: hist = 1.2, 2, 5, 10 < base = 5, 10, 20, 20.
    for (sev, base) in [
        (Severity::Low, 5.0),
        (Severity::Medium, 10.0),
        (Severity::High, 20.0),
        (Severity::Critical, 20.0),
    ] {
        assert_relative_eq!(
            floor(0.0, 100.0, sev, Some(1.0), 1),
            base,
            max_relative = TOL
        );
    }
    // The current floor 40 beats base 5 and hist 12.
    assert!(same(floor(40.0, 100.0, Severity::Low, Some(10.0), 1), 40.0));
    // No feasible design yet: only the base term.
    let f = gamma_floor(0.0, 100.0, Severity::High, None, 3).unwrap();
    assert!(f.hist.is_none());
    assert_relative_eq!(f.value, 20.0, max_relative = TOL);
}

#[test]
fn invalid_inputs_are_errors() {
    assert!(matches!(
        gamma_floor(0.0, 20.0, Severity::Low, None, 0),
        Err(AdaptError::InvalidIteration { iteration: 0 })
    ));
    for (gmin, gt, last) in [
        (0.0, 0.0, None),
        (0.0, f64::NAN, None),
        (-1.0, 20.0, None),
        (0.0, 20.0, Some(f64::INFINITY)),
        (0.0, 20.0, Some(-2.0)),
    ] {
        match gamma_floor(gmin, gt, Severity::Low, last, 1) {
            Err(AdaptError::InvalidValue { .. }) => {}
            other => panic!("({gmin}, {gt}, {last:?}) gave {other:?}"),
        }
    }
}

fn viol(metric: Metric, severity: Severity) -> Violation {
    Violation {
        metric,
        measured: 1.0,
        target: 1.0,
        slack: 0.0,
        excess: 1.0,
        severity,
        transient: matches!(metric, Metric::SettlingTime | Metric::Overshoot),
        priority: Some(Priority::High),
    }
}

#[test]
fn targets_raise_floor_only_with_transient_violation() {
    let req = nn1();
    let t = DesignTargets::from_requirements(&req);
    let h = [
        viol(Metric::HInfinityNorm, Severity::Critical),
        viol(Metric::DecayRate, Severity::High),
    ];
    let same_t = t.raise_gamma_floor(&h, Some(14.64), 1).unwrap();
    assert_eq!(same_t, t);
    let v = [
        viol(Metric::Overshoot, Severity::High),
        viol(Metric::DecayRate, Severity::Critical),
    ];
    let t1 = t.raise_gamma_floor(&v, Some(14.64), 1).unwrap();
    assert_relative_eq!(t1.gamma_min(), 18.0, max_relative = TOL);
    let last = t1.history().last().unwrap();
    assert_eq!(last.field, TargetField::GammaMin);
    assert_eq!(last.iteration, 1);
    assert!(
        last.reason.contains("high transient violation"),
        "{}",
        last.reason
    );
    // Without an H∞ requirement there is no γ_target and no floor.
    let r2 = Requirements::from_json(r#"{"overshoot": {"target": 0.1}}"#).unwrap();
    let t2 = DesignTargets::from_requirements(&r2);
    assert_eq!(t2.raise_gamma_floor(&v, Some(3.0), 2).unwrap(), t2);
}

#[derive(Debug, Clone)]
struct Step {
    gamma_factor: Option<f64>,
    transient: Option<Severity>,
    other: Option<Severity>,
    gamma_last: Option<f64>,
}

fn sev() -> impl Strategy<Value = Severity> {
    prop_oneof![
        Just(Severity::Low),
        Just(Severity::Medium),
        Just(Severity::High),
        Just(Severity::Critical)
    ]
}

fn step() -> impl Strategy<Value = Step> {
    (
        proptest::option::weighted(0.4, 0.5f64..1.5),
        proptest::option::weighted(0.6, sev()),
        proptest::option::of(sev()),
        proptest::option::weighted(0.8, 0.01f64..500.0),
    )
        .prop_map(|(gamma_factor, transient, other, gamma_last)| Step {
            gamma_factor,
            transient,
            other,
            gamma_last,
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Over random sequences of γ_target moves and violations: the floor never exceeds
    /// 0.9 × the current γ_target, never decreases while γ_target is unchanged, and is
    /// unchanged without a transient violation except when the cap lowers it.
    #[test]
    fn floor_properties(g0 in 0.5f64..200.0, steps in proptest::collection::vec(step(), 1..12)) {
        let req = Requirements::from_json(&format!(
            r#"{{"h_infinity_norm": {{"target": {g0}}}, "settling_time": {{"target": 5.0}},
                "overshoot": {{"target": 0.1}}}}"#
        )).unwrap();
        let mut t = DesignTargets::from_requirements(&req);
        for (k, s) in steps.iter().enumerate() {
            let i = k as u32 + 1;
            let mut violations = Vec::new();
            if let Some(sv) = s.transient {
                violations.push(viol(if k % 2 == 0 { Metric::Overshoot } else { Metric::SettlingTime }, sv));
            }
            if let Some(sv) = s.other {
                violations.push(viol(Metric::HInfinityNorm, sv));
            }
            let old_gt = t.gamma_target().unwrap();
            let old_min = t.gamma_min();
            let proposal = Proposal {
                target_updates: s.gamma_factor.map(|f| TargetUpdate {
                    field: TargetField::GammaTarget, value: old_gt * f, reason: "test".into(),
                }).into_iter().collect(),
                ..Proposal::default()
            };
            let a = apply_with_floor(&t, &proposal, &req, &violations, s.gamma_last, i).unwrap();
            let gt = a.targets.gamma_target().unwrap();
            let gmin = a.targets.gamma_min();
            let cap = GAMMA_CAP_FRACTION * gt;
            prop_assert!(gmin <= cap, "floor {gmin} above cap {cap}");
            prop_assert!(gmin >= 0.0);
            let gt_same = same(gt, old_gt);
            if gt_same {
                prop_assert!(gmin >= old_min, "floor fell {old_min} -> {gmin} with γ_target unchanged");
            }
            if s.transient.is_none() {
                // Unchanged, or lowered to the cap when γ_target dropped.
                let expect = if old_min > cap { cap } else { old_min };
                prop_assert!(same(gmin, expect), "floor {old_min} -> {gmin}, expected {expect}");
            } else if gt_same {
                // Exactly the formula.
                let f = gamma_floor(old_min, gt, s.transient.unwrap(), s.gamma_last, i).unwrap();
                prop_assert!(same(gmin, f.value));
            }
            t = a.targets;
        }
    }
}
