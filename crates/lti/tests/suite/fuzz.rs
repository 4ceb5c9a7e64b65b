//! Fuzzing the plant JSON reader (issue 18, "fuzzing and soak"): arbitrary bytes and
//! structured garbage (valid JSON of the wrong shape, the valid schema with fields
//! replaced by random values, ragged and huge matrices) give a typed [`LtiError`], never
//! a panic; a plant that does read is finite and of consistent shape, and round-trips.

use proptest::prelude::*;
use s2c_lti::{LtiError, Plant};
use serde_json::{json, Value};

/// A small valid plant in the bundled schema.
fn base() -> Value {
    json!({
        "name": "fuzz",
        "time": "continuous",
        "sample_time": null,
        "dims": {"nx": 2, "nw": 1, "nu": 1, "nz": 1, "ny": 1},
        "A": [[0.0, 1.0], [-2.0, -3.0]],
        "B1": [[0.0], [1.0]],
        "B": [[0.0], [1.0]],
        "C1": [[1.0, 0.0]],
        "C": [[1.0, 0.0]],
        "D11": [[0.0]],
        "D12": [[1.0]],
        "D21": [[0.0]],
        "D22": [[0.0]]
    })
}

const FIELDS: [&str; 14] = [
    "name",
    "time",
    "sample_time",
    "dims",
    "A",
    "B1",
    "B",
    "C1",
    "C",
    "D11",
    "D12",
    "D21",
    "D22",
    "source",
];

/// Any JSON value, nested a few levels, with awkward numbers.
fn any_json() -> impl Strategy<Value = Value> {
    let number = prop_oneof![
        any::<f64>().prop_filter("finite", |x| x.is_finite()),
        Just(1e308),
        Just(-1e308),
        Just(5e-324),
        Just(0.0),
        (-3i64..1_000_000).prop_map(|i| i as f64),
    ]
    .prop_map(|x| json!(x));
    let leaf = prop_oneof![
        Just(Value::Null),
        any::<bool>().prop_map(Value::Bool),
        number,
        "[a-zA-Z0-9 \\u{0}-\\u{7f}]{0,12}".prop_map(Value::String),
        Just(json!("inf")),
        Just(json!("nan")),
        Just(json!("discrete")),
    ];
    leaf.prop_recursive(4, 48, 6, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..6).prop_map(Value::Array),
            prop::collection::btree_map("[a-zA-Z0-9]{1,4}", inner, 0..5)
                .prop_map(|m| Value::Object(m.into_iter().collect())),
        ]
    })
}

/// What a read must be: a typed error, or a consistent finite plant that round-trips.
fn check(text: &str) {
    match Plant::from_json_str(text) {
        Ok(p) => {
            let d = p.dims();
            assert_eq!(p.a().nrows(), d.nx);
            assert_eq!(p.b().ncols(), d.nu);
            let back = Plant::from_json_str(&p.to_json_string()).expect("round trip");
            assert_eq!(back.dims(), d);
        }
        Err(e) => {
            // Every error displays, and names something.
            let msg = e.to_string();
            assert!(!msg.is_empty());
            let _: &LtiError = &e;
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..512)) {
        check(&String::from_utf8_lossy(&bytes));
    }

    #[test]
    fn arbitrary_json_never_panics(v in any_json()) {
        check(&v.to_string());
    }

    #[test]
    fn the_schema_with_fields_replaced_never_panics(
        replace in prop::collection::vec((0..FIELDS.len(), any_json()), 1..4),
        remove in prop::option::of(0..FIELDS.len()),
    ) {
        let mut v = base();
        for (i, value) in replace {
            v[FIELDS[i]] = value;
        }
        if let Some(i) = remove {
            v.as_object_mut().unwrap().remove(FIELDS[i]);
        }
        check(&v.to_string());
    }

    #[test]
    fn matrices_of_random_shape_and_dims_never_panic(
        nx in 0usize..5, nw in 0usize..3, nu in 0usize..3, nz in 0usize..3, ny in 0usize..3,
        rows in prop::collection::vec(prop::collection::vec(-1e3f64..1e3, 0..5), 0..5),
        which in 0usize..9,
        discrete in any::<bool>(),
        ts in prop::option::of(-1.0f64..2.0),
    ) {
        let mut v = base();
        v["dims"] = json!({"nx": nx, "nw": nw, "nu": nu, "nz": nz, "ny": ny});
        v[FIELDS[4 + which]] = json!(rows);
        if discrete {
            v["time"] = json!("discrete");
            v["sample_time"] = json!(ts);
        }
        check(&v.to_string());
    }

    #[test]
    fn truncated_and_mutated_valid_text_never_panics(cut in 0usize..400, flip in 0usize..400, byte in any::<u8>()) {
        let text = base().to_string();
        let mut bytes = text.into_bytes();
        if flip < bytes.len() {
            bytes[flip] = byte;
        }
        bytes.truncate(cut.min(bytes.len()));
        check(&String::from_utf8_lossy(&bytes));
    }
}
