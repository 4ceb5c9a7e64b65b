//! serde round trips of every public serde type, non-finite values included (the
//! `s2c_json` convention: "inf", "-inf", "nan"), and validation on the way in.

use serde::de::DeserializeOwned;
use serde::Serialize;

use crate::common::*;
use s2c_adapt::*;

/// [`s2c_json::round_trip`], failing the test on any difference.
fn round_trip<T: Serialize + DeserializeOwned>(x: &T) -> (T, String) {
    s2c_json::round_trip(x).unwrap_or_else(|e| panic!("{e}"))
}

/// Bitwise equal, or both NaN.
fn same_or_nan(a: f64, b: f64) -> bool {
    same(a, b) || (a.is_nan() && b.is_nan())
}

fn serde_error<T: DeserializeOwned + std::fmt::Debug>(text: &str) -> String {
    serde_json::from_str::<T>(text)
        .expect_err("invalid JSON must be refused")
        .to_string()
}

#[test]
fn measurements_of_a_failed_synthesis_keep_their_infinities() {
    let m = Measurements::failed(SynthesisStatus::Infeasible);
    let (back, text) = round_trip(&m);
    assert_eq!(back, m);
    assert!(text.contains(r#""gamma":"inf""#), "{text}");
    assert!(!text.contains("null"), "{text}");
    // The violations of such a design: measured, target and excess are all +∞.
    let v = check(&nn1(), &m);
    assert_eq!(v[0].metric, Metric::Synthesis);
    assert!(v[0].excess.is_infinite());
    let (back, _) = round_trip(&v);
    assert_eq!(back, v);
}

#[test]
fn nan_and_negative_infinity_read_back_as_they_were() {
    let m = Measurements {
        max_re_eig: f64::NAN,
        hinf_tzw: f64::NEG_INFINITY,
        settling_time_median: f64::INFINITY,
        ..good()
    };
    let (back, text) = round_trip(&m);
    assert!(text.contains(r#""max_re_eig":"nan""#), "{text}");
    assert!(text.contains(r#""hinf_tzw":"-inf""#), "{text}");
    assert!(back.max_re_eig.is_nan());
    assert!(same_or_nan(back.hinf_tzw, f64::NEG_INFINITY));
    assert!(same_or_nan(back.settling_time_median, f64::INFINITY));
    assert_eq!(
        Measurements {
            max_re_eig: 0.0,
            ..back
        },
        Measurements {
            max_re_eig: 0.0,
            ..m
        }
    );
    // The stability violation of a NaN loop carries the NaN.
    let v = check(&nn1(), &m);
    assert_eq!(v[0].metric, Metric::Stability);
    let (back, _) = round_trip(&v[0]);
    assert!(back.measured.is_nan());
    assert_eq!(back.severity, Severity::Critical);
    // serde_json's own `null` for NaN, as files of s2c 0.1 have it, still reads.
    let old = serde_json::to_string(&good())
        .unwrap()
        .replace(r#""max_re_eig":-0.5"#, r#""max_re_eig":null"#);
    let read: Measurements = serde_json::from_str(&old).unwrap();
    assert!(read.max_re_eig.is_nan());
}

#[test]
fn records_and_memory_round_trip_and_keep_the_best_design() {
    let req = nn1();
    let t = DesignTargets::from_requirements(&req);
    let mut memory = DesignMemory::new();
    memory
        .push(DesignRecord::checked(0, t.clone(), good(), &req))
        .unwrap();
    memory
        .push(DesignRecord::checked(
            1,
            t.clone(),
            Measurements::failed(SynthesisStatus::Failed),
            &req,
        ))
        .unwrap();
    let overshooting = Measurements {
        overshoot_worst: 0.9,
        ..good()
    };
    memory
        .push(DesignRecord::checked(2, t, overshooting, &req))
        .unwrap();
    let (back, _) = round_trip(&memory);
    assert_eq!(back, memory);
    assert_eq!(back.best().unwrap().iteration, 0);
    assert_eq!(back.consecutive_failures(), 0);
    assert_eq!(back.capacity(), MEMORY_CAPACITY);
}

#[test]
fn a_memory_out_of_order_or_over_capacity_is_refused() {
    let req = nn1();
    let t = DesignTargets::from_requirements(&req);
    let mut memory = DesignMemory::new();
    memory
        .push(DesignRecord::checked(3, t.clone(), good(), &req))
        .unwrap();
    memory
        .push(DesignRecord::checked(5, t, good(), &req))
        .unwrap();
    let mut v = serde_json::to_value(&memory).unwrap();
    v["records"][1]["iteration"] = 2.into();
    let e = serde_error::<DesignMemory>(&v.to_string());
    assert!(e.contains("iteration 2 recorded after iteration 3"), "{e}");
    let mut v = serde_json::to_value(&memory).unwrap();
    v["capacity"] = 1.into();
    let e = serde_error::<DesignMemory>(&v.to_string());
    assert!(e.contains("`capacity`"), "{e}");
}

#[test]
fn a_single_requirement_round_trips_with_its_kind_and_is_validated() {
    let req = nn1();
    for r in req.iter() {
        let (back, text) = round_trip(r);
        assert_eq!(&back, r);
        assert!(
            text.contains(&format!(r#""kind":"{}""#, r.kind().name())),
            "{text}"
        );
    }
    // Defaults apply as in Requirement::new.
    let r: Requirement =
        serde_json::from_str(r#"{"kind": "h_infinity_norm", "target": 20}"#).unwrap();
    assert_eq!(r.priority(), Priority::High);
    assert!(same(r.slack(), 2.0));
    let e = serde_error::<Requirement>(r#"{"kind": "overshoot", "target": 10}"#);
    assert!(e.contains("overshoot.target"), "{e}");
    let e = serde_error::<Requirement>(r#"{"kind": "decay_rate", "target": 0.25, "slack": "inf"}"#);
    assert!(e.contains("decay_rate.slack"), "{e}");
}

#[test]
fn requirements_with_an_invalid_value_are_refused_naming_the_field() {
    let e = serde_error::<Requirements>(r#"{"settling_time": {"target": -16.0}}"#);
    assert!(e.contains("settling_time.target"), "{e}");
    let e = serde_error::<Requirements>(r#"{"overshoot": {"target": 0.1, "slack": 2}}"#);
    assert!(e.contains("overshoot.slack"), "{e}");
    let (back, _) = round_trip(&nn1());
    assert_eq!(back, nn1());
}

#[test]
fn design_targets_round_trip_with_history_and_relaxations() {
    let req = nn1();
    let t0 = DesignTargets::from_requirements(&req);
    let (back, _) = round_trip(&t0);
    assert_eq!(back, t0);
    let p = Proposal {
        target_updates: vec![
            TargetUpdate {
                field: TargetField::GammaTarget,
                value: 30.0,
                reason: "relax".into(),
            },
            TargetUpdate {
                field: TargetField::Alpha,
                value: f64::NAN,
                reason: "a broken model".into(),
            },
        ],
        requirement_relaxations: vec![RelaxationRequest {
            requirement: RequirementKind::SettlingTime,
            target: 17.0,
            reason: "more damping".into(),
        }],
        stop: None,
        rationale: "test".into(),
    };
    // The proposal itself, with its NaN.
    let (pb, text) = round_trip(&p);
    assert!(text.contains(r#""value":"nan""#), "{text}");
    assert!(pb.target_updates[1].value.is_nan());
    assert_eq!(pb.requirement_relaxations, p.requirement_relaxations);
    let applied = apply(&t0, &p, &req, 1).unwrap();
    assert_eq!(applied.clamped.len(), 1);
    assert_eq!(applied.rejected[0].rule, Rule::NotFinite);
    assert_eq!(applied.relaxations.len(), 1);
    let (back, _) = round_trip(&applied);
    assert_eq!(back.targets, applied.targets);
    assert_eq!(back.targets.relaxations(), applied.targets.relaxations());
    assert_eq!(back.targets.history(), applied.targets.history());
    assert_eq!(back.relaxations, applied.relaxations);
    assert_eq!(back.clamped, applied.clamped);
    match &back.rejected[0].update {
        ProposedUpdate::Target(u) => assert!(u.value.is_nan()),
        other => panic!("{other:?}"),
    }
}

#[test]
fn design_targets_that_break_an_invariant_are_refused_naming_the_field() {
    let t = DesignTargets::from_requirements(&nn1());
    let v = serde_json::to_value(&t).unwrap();
    let cases: [(&str, serde_json::Value, &str); 6] = [
        ("gamma_min", 19.0.into(), "gamma_min"), // above 0.9 · 20
        ("gamma_target", (-1.0).into(), "gamma_target"),
        ("alpha", "nan".into(), "alpha"),
        ("alpha", "inf".into(), "alpha"),
        ("x_min_eig", 0.0.into(), "x_min_eig"),
        ("condition_bound", 0.5.into(), "condition_bound"),
    ];
    for (key, value, field) in cases {
        let mut bad = v.clone();
        bad[key] = value.clone();
        let e = serde_error::<DesignTargets>(&bad.to_string());
        assert!(e.contains(&format!("`{field}`")), "{key} = {value}: {e}");
    }
    // Without a γ_target the floor must be 0.
    let mut bad = v;
    bad["gamma_target"] = serde_json::Value::Null;
    bad["gamma_min"] = 1.0.into();
    let e = serde_error::<DesignTargets>(&bad.to_string());
    assert!(e.contains("`gamma_min`"), "{e}");
}

#[test]
fn gamma_floor_and_heuristic_options_round_trip() {
    let f = gamma_floor(0.0, 20.0, Severity::High, Some(14.64), 1).unwrap();
    let (back, _) = round_trip(&f);
    assert_eq!(back, f);
    let f = gamma_floor(0.0, 20.0, Severity::Low, None, 2).unwrap();
    let (back, text) = round_trip(&f);
    assert_eq!(back, f);
    assert!(text.contains(r#""hist":null"#), "{text}");

    let o = HeuristicOptions {
        max_iterations: 7,
        min_improvement: 0.1,
        ..HeuristicOptions::default()
    };
    let (back, _) = round_trip(&o);
    assert_eq!(back, o);
    // Partial JSON: the other options take their defaults.
    let partial: HeuristicOptions = serde_json::from_str(r#"{"max_iterations": 5}"#).unwrap();
    assert_eq!(
        partial,
        HeuristicOptions {
            max_iterations: 5,
            ..HeuristicOptions::default()
        }
    );
    let adapter: HeuristicAdapter = serde_json::from_str("{}").unwrap();
    assert_eq!(adapter, HeuristicAdapter::default());
    let (back, _) = round_trip(&HeuristicAdapter { options: o.clone() });
    assert_eq!(back.options, o);
}
