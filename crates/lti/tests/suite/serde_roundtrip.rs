//! serde on the public types: `Plant` in the COMPleib schema, `TimeDomain` with its
//! sample-time check, `PlantReadOptions`.

use s2c_lti::{compleib, LtiError, Plant, PlantReadOptions, TimeDomain};
use serde_json::Value;

#[test]
fn every_bundled_plant_round_trips_through_serde_in_the_compleib_schema() {
    for name in compleib::names() {
        let p = compleib::plant(name).unwrap();
        let text = serde_json::to_string(&p).unwrap();
        let back: Plant = serde_json::from_str(&text).unwrap();
        assert_eq!(back, p, "{name}: serde round trip");
        // The same schema as the writer and the bundled file: equal as JSON values.
        let value = serde_json::to_value(&p).unwrap();
        let written: Value = serde_json::from_str(&p.to_json_string()).unwrap();
        assert_eq!(value, written, "{name}: serde and to_json_string differ");
        let bundled: Plant = serde_json::from_str(compleib::json_text(name).unwrap()).unwrap();
        assert_eq!(bundled, p, "{name}: serde reads the bundled file");
    }
}

#[test]
fn a_discrete_plant_keeps_its_sample_time_and_a_plant_nests_in_other_serde_types() {
    #[derive(serde::Serialize, serde::Deserialize, PartialEq, Debug)]
    struct Case {
        plant: Plant,
        time: TimeDomain,
    }
    let dis5 = compleib::plant("DIS5").unwrap();
    assert_eq!(dis5.time(), TimeDomain::Discrete { ts: 1.0 });
    let case = Case {
        time: dis5.time(),
        plant: dis5,
    };
    let text = serde_json::to_string(&case).unwrap();
    assert!(
        text.contains(r#""time":"discrete","sample_time":1.0"#),
        "{text}"
    );
    assert!(text.contains(r#""time":{"discrete":{"ts":1.0}}"#), "{text}");
    assert_eq!(serde_json::from_str::<Case>(&text).unwrap(), case);
}

#[test]
fn serde_runs_the_same_checks_with_the_same_messages() {
    let nn1 = compleib::json_text("NN1").unwrap();
    let v: Value = serde_json::from_str(nn1).unwrap();
    // A shape error found after parsing (A given as 1×1 where dims say 3×3).
    assert_eq!(v["dims"]["nx"], 3);
    let mut bad = v.clone();
    bad["A"] = serde_json::json!([[0.0]]);
    let text = bad.to_string();
    let typed = Plant::from_json_str(&text).unwrap_err();
    assert!(
        matches!(typed, LtiError::Dimension { matrix: "A", .. }),
        "{typed}"
    );
    let serde_err = serde_json::from_str::<Plant>(&text)
        .unwrap_err()
        .to_string();
    assert!(
        serde_err.contains(&typed.to_string()),
        "serde: {serde_err}; typed: {typed}"
    );
    // A discrete plant without a sample time.
    let mut bad = v.clone();
    bad["time"] = Value::from("discrete");
    let serde_err = serde_json::from_str::<Plant>(&bad.to_string())
        .unwrap_err()
        .to_string();
    assert!(serde_err.contains("no sample time"), "{serde_err}");
    // An unknown field.
    let mut bad = v;
    bad["E"] = serde_json::json!([]);
    let serde_err = serde_json::from_str::<Plant>(&bad.to_string())
        .unwrap_err()
        .to_string();
    assert!(serde_err.contains("unknown field `E`"), "{serde_err}");
}

#[test]
fn time_domain_round_trips_and_refuses_invalid_sample_times() {
    for t in [TimeDomain::Continuous, TimeDomain::Discrete { ts: 0.05 }] {
        let text = serde_json::to_string(&t).unwrap();
        assert_eq!(serde_json::from_str::<TimeDomain>(&text).unwrap(), t);
    }
    assert_eq!(
        serde_json::to_string(&TimeDomain::Continuous).unwrap(),
        r#""continuous""#
    );
    for bad in [
        r#"{"discrete":{"ts":0}}"#,
        r#"{"discrete":{"ts":-1.0}}"#,
        r#"{"discrete":{"ts":"inf"}}"#,
        r#"{"discrete":{"ts":"nan"}}"#,
        r#"{"discrete":{"ts":null}}"#,
    ] {
        let err = serde_json::from_str::<TimeDomain>(bad)
            .unwrap_err()
            .to_string();
        assert!(err.contains("sample time"), "{bad}: {err}");
    }
    assert!(serde_json::from_str::<TimeDomain>(r#""sampled""#).is_err());
}

#[test]
fn plant_read_options_round_trip_and_default_when_fields_are_missing() {
    for o in [
        PlantReadOptions::default(),
        PlantReadOptions {
            sample_time: Some(0.1),
        },
    ] {
        let text = serde_json::to_string(&o).unwrap();
        assert_eq!(serde_json::from_str::<PlantReadOptions>(&text).unwrap(), o);
    }
    assert_eq!(
        serde_json::from_str::<PlantReadOptions>("{}").unwrap(),
        PlantReadOptions::default()
    );
    assert_eq!(
        serde_json::to_string(&PlantReadOptions::default()).unwrap(),
        r#"{"sample_time":null}"#
    );
}
