//! Requirements JSON: the paper's NN1 SpecInt output, defaults, and errors naming fields.

use crate::common::*;
use s2c_adapt::*;

fn err(json: &str) -> AdaptError {
    Requirements::from_json(json).expect_err("must be rejected")
}

#[test]
fn nn1_specint_json_deserialises_to_expected_requirements() {
    // Expected values read off the paper's Appendix "NN1 Showcase"; the decay-rate slack
    // is absent there and takes the docs/method.md §7 default 0.
    let expected = Requirements::new([
        Requirement::new(
            RequirementKind::SettlingTime,
            16.0,
            Some(Priority::Medium),
            Some(2.0),
        )
        .unwrap(),
        Requirement::new(
            RequirementKind::Overshoot,
            0.1,
            Some(Priority::High),
            Some(0.05),
        )
        .unwrap(),
        Requirement::new(
            RequirementKind::HInfinityNorm,
            20.0,
            Some(Priority::High),
            Some(2.0),
        )
        .unwrap(),
        Requirement::new(
            RequirementKind::DecayRate,
            0.25,
            Some(Priority::Medium),
            Some(0.0),
        )
        .unwrap(),
    ])
    .unwrap();
    assert_eq!(nn1(), expected);
    // The serde path (what an agent crate would call) gives the same.
    let via_serde: Requirements = serde_json::from_str(NN1_JSON).unwrap();
    assert_eq!(via_serde, expected);
    let d = expected.decay_rate().unwrap();
    assert!(same(d.slack(), 0.0));
    assert!(same(d.bound(), 0.25));
}

#[test]
fn defaults_of_method_md_section_7() {
    let r = Requirements::from_json(
        r#"{"h_infinity_norm": {"target": 20},
            "settling_time": {"target": 16, "priority": null},
            "overshoot": {"target": 0.1},
            "decay_rate": {"target": 0.25, "slack": null}}"#,
    )
    .unwrap();
    let h = r.h_infinity_norm().unwrap();
    assert_eq!(h.priority(), Priority::High);
    // 10 % of the target: 0.1 * 20 = 2 (exact in binary after rounding of 0.1 * 20).
    approx::assert_relative_eq!(h.slack(), 2.0, max_relative = 1e-15);
    let ts = r.settling_time().unwrap();
    assert_eq!(ts.priority(), Priority::Medium);
    assert!(same(ts.slack(), 0.0));
    let os = r.overshoot().unwrap();
    assert_eq!(os.priority(), Priority::High);
    assert!(same(os.slack(), 0.05));
    let d = r.decay_rate().unwrap();
    assert_eq!(d.priority(), Priority::Medium);
    assert!(same(d.slack(), 0.0));
}

#[test]
fn null_requirement_counts_as_absent_and_round_trip_keeps_everything() {
    let r =
        Requirements::from_json(r#"{"overshoot": {"target": 0.2}, "decay_rate": null}"#).unwrap();
    assert!(r.decay_rate().is_none());
    assert_eq!(r.iter().count(), 1);
    let full = nn1();
    let text = serde_json::to_string(&full).unwrap();
    let back: Requirements = serde_json::from_str(&text).unwrap();
    assert_eq!(back, full);
    // Serialisation writes the defaults explicitly.
    assert!(
        text.contains(r#""decay_rate":{"target":0.25,"priority":"medium","slack":0.0}"#),
        "{text}"
    );
}

#[test]
fn unknown_fields_are_named() {
    match err(r#"{"rise_time": {"target": 1.0}}"#) {
        AdaptError::UnknownField { field, .. } => assert_eq!(field, "rise_time"),
        e => panic!("wrong error {e:?}"),
    }
    let e = err(r#"{"overshoot": {"target": 0.1, "tolerance": 0.05}}"#);
    match &e {
        AdaptError::UnknownField { field, .. } => assert_eq!(field, "overshoot.tolerance"),
        e => panic!("wrong error {e:?}"),
    }
    assert!(e.to_string().contains("overshoot.tolerance"), "{e}");
    // Through serde as well: the message names the field.
    let se = serde_json::from_str::<Requirements>(
        r#"{"overshoot": {"target": 0.1, "tolerance": 0.05}}"#,
    )
    .unwrap_err();
    assert!(se.to_string().contains("overshoot.tolerance"), "{se}");
}

#[test]
fn wrong_types_are_named() {
    let cases = [
        (
            r#"{"settling_time": {"target": "16"}}"#,
            "settling_time.target",
        ),
        (
            r#"{"settling_time": {"target": 16, "priority": 3}}"#,
            "settling_time.priority",
        ),
        (
            r#"{"h_infinity_norm": {"target": 20, "slack": true}}"#,
            "h_infinity_norm.slack",
        ),
        (r#"{"overshoot": 0.1}"#, "overshoot"),
        (r#"[1, 2]"#, "(top level)"),
    ];
    for (json, name) in cases {
        match err(json) {
            AdaptError::WrongType { field, .. } => assert_eq!(field, name, "{json}"),
            e => panic!("{json}: wrong error {e:?}"),
        }
        let se = serde_json::from_str::<Requirements>(json).unwrap_err();
        assert!(se.to_string().contains(name), "{json}: {se}");
    }
}

#[test]
fn bad_priority_missing_target_and_syntax() {
    match err(r#"{"overshoot": {"target": 0.1, "priority": "urgent"}}"#) {
        AdaptError::UnknownPriority { field, found } => {
            assert_eq!(field, "overshoot.priority");
            assert_eq!(found, "urgent");
        }
        e => panic!("wrong error {e:?}"),
    }
    // Priorities are lowercase, as in the paper's prompt.
    assert!(matches!(
        err(r#"{"overshoot": {"target": 0.1, "priority": "High"}}"#),
        AdaptError::UnknownPriority { .. }
    ));
    match err(r#"{"overshoot": {"priority": "high"}}"#) {
        AdaptError::MissingField { field } => assert_eq!(field, "overshoot.target"),
        e => panic!("wrong error {e:?}"),
    }
    assert!(matches!(
        err(r#"{"overshoot": {"target": 0.1"#),
        AdaptError::Json(_)
    ));
}

#[test]
fn validation_names_the_field() {
    let invalid = |json: &str, name: &str| match err(json) {
        AdaptError::InvalidValue { field, .. } => assert_eq!(field, name, "{json}"),
        e => panic!("{json}: wrong error {e:?}"),
    };
    invalid(
        r#"{"settling_time": {"target": 0}}"#,
        "settling_time.target",
    );
    invalid(
        r#"{"settling_time": {"target": -3}}"#,
        "settling_time.target",
    );
    invalid(
        r#"{"h_infinity_norm": {"target": 20, "slack": -1}}"#,
        "h_infinity_norm.slack",
    );
    invalid(
        r#"{"decay_rate": {"target": 0.25, "slack": 0.25}}"#,
        "decay_rate.slack",
    );
    invalid(
        r#"{"overshoot": {"target": 0.1, "slack": 5}}"#,
        "overshoot.slack",
    );
    // The overshoot hint: 10 means 1000 %, write 0.10.
    let e = err(r#"{"overshoot": {"target": 10}}"#);
    let msg = e.to_string();
    assert!(
        msg.contains("overshoot.target") && msg.contains("1000") && msg.contains("0.10"),
        "{msg}"
    );
    invalid(r#"{"overshoot": {"target": 1.0}}"#, "overshoot.target");
    // Non-finite values cannot come from JSON but can from code.
    assert!(Requirement::new(RequirementKind::SettlingTime, f64::NAN, None, None).is_err());
    assert!(Requirement::new(RequirementKind::SettlingTime, f64::INFINITY, None, None).is_err());
    assert!(Requirement::new(RequirementKind::SettlingTime, 3.0, None, Some(f64::NAN)).is_err());
}

#[test]
fn at_least_one_requirement_and_no_duplicates() {
    assert!(matches!(err("{}"), AdaptError::NoRequirement));
    assert!(matches!(
        err(r#"{"overshoot": null}"#),
        AdaptError::NoRequirement
    ));
    let a = Requirement::new(RequirementKind::Overshoot, 0.1, None, None).unwrap();
    assert!(matches!(
        Requirements::new([a.clone(), a]),
        Err(AdaptError::DuplicateRequirement { field: "overshoot" })
    ));
}

#[test]
fn proposal_json_is_strict() {
    let p: Proposal = serde_json::from_str(
        r#"{"target_updates": [{"field": "alpha", "value": 0.23, "reason": "damping"}],
            "requirement_relaxations": [{"requirement": "settling_time", "target": 17.0}],
            "stop": null, "rationale": "r"}"#,
    )
    .unwrap();
    assert_eq!(p.target_updates[0].field, TargetField::Alpha);
    assert_eq!(
        p.requirement_relaxations[0].requirement,
        RequirementKind::SettlingTime
    );
    let e = serde_json::from_str::<Proposal>(r#"{"updates": []}"#).unwrap_err();
    assert!(e.to_string().contains("updates"), "{e}");
    let e = serde_json::from_str::<Proposal>(r#"{"stop": "accept_best"}"#).unwrap_err();
    assert!(e.to_string().contains("accept_best"), "{e}");
}
