//! Round trips of the float convention (crate docs of s2c-json).

use proptest::prelude::*;
use serde::{Deserialize, Serialize};

#[derive(Debug, Serialize, Deserialize)]
struct Row {
    #[serde(with = "s2c_json::float")]
    x: f64,
    #[serde(with = "s2c_json::float_opt")]
    y: Option<f64>,
    #[serde(with = "s2c_json::float_vec")]
    v: Vec<f64>,
}

fn same(a: f64, b: f64) -> bool {
    (a.is_nan() && b.is_nan()) || a.to_bits() == b.to_bits()
}

fn special() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(f64::NAN),
        Just(0.0),
        Just(-0.0),
        Just(f64::MIN_POSITIVE),
        Just(f64::MAX),
        any::<f64>(),
    ]
}

proptest! {
    #[test]
    fn every_float_round_trips(x in special(), y in proptest::option::of(special()),
                               v in proptest::collection::vec(special(), 0..5)) {
        let r = Row { x, y, v: v.clone() };
        let text = serde_json::to_string(&r).unwrap();
        prop_assert!(!text.contains("null") || y.is_none(), "only None is null: {}", text);
        let back: Row = serde_json::from_str(&text).unwrap();
        prop_assert!(same(back.x, x));
        match (back.y, y) {
            (None, None) => {}
            (Some(a), Some(b)) => prop_assert!(same(a, b)),
            other => prop_assert!(false, "{:?}", other),
        }
        prop_assert_eq!(back.v.len(), v.len());
        for (a, b) in back.v.iter().zip(&v) {
            prop_assert!(same(*a, *b));
        }
    }
}

#[test]
fn written_forms_are_the_documented_ones() {
    let r = Row {
        x: f64::NEG_INFINITY,
        y: Some(f64::NAN),
        v: vec![1.5, f64::INFINITY],
    };
    assert_eq!(
        serde_json::to_string(&r).unwrap(),
        r#"{"x":"-inf","y":"nan","v":[1.5,"inf"]}"#
    );
}

#[test]
fn accepted_spellings_and_legacy_null() {
    let r: Row =
        serde_json::from_str(r#"{"x":null,"y":"Infinity","v":["-INF", 2, "+inf"]}"#).unwrap();
    assert!(r.x.is_nan());
    assert_eq!(r.y.map(f64::is_infinite), Some(true));
    assert!(r.v[0].is_infinite() && r.v[0] < 0.0);
    assert!((r.v[1] - 2.0).abs() < f64::EPSILON);
    assert!(r.v[2].is_infinite() && r.v[2] > 0.0);
}

#[test]
fn other_strings_are_refused_with_the_expected_forms() {
    let e = serde_json::from_str::<Row>(r#"{"x":"big","y":null,"v":[]}"#)
        .unwrap_err()
        .to_string();
    assert!(e.contains("big") && e.contains("\"inf\""), "{e}");
    let e = serde_json::from_str::<Row>(r#"{"x":1,"y":"huge","v":[]}"#)
        .unwrap_err()
        .to_string();
    assert!(e.contains("huge"), "{e}");
}
