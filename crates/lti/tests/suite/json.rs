//! JSON reading and writing: round trips and one test per kind of bad input.

use s2c_lti::{LtiError, Plant, PlantReadOptions};

fn data_dir() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/compleib")
}

/// A small valid plant; tests replace parts of it.
const BASE: &str = r#"{
  "name": "base",
  "source": "test",
  "description": "a two-state plant",
  "time": "continuous",
  "sample_time": null,
  "dims": {"nx": 2, "nw": 1, "nu": 1, "nz": 2, "ny": 1},
  "A": [
    [0.0, 1.0],
    [-2.0, -3.0]
  ],
  "B1": [[1.0], [0.0]],
  "B": [[0.0], [1.0]],
  "C1": [[1.0, 0.0], [0.0, 1.0]],
  "C": [[1.0, 0.0]],
  "D11": [[0.0], [0.0]],
  "D12": [[0.0], [1.0]],
  "D21": [[0.1]],
  "D22": [[0.0]]
}"#;

fn with(from: &str, to: &str) -> String {
    assert!(BASE.contains(from), "test bug: {from:?} not in BASE");
    BASE.replacen(from, to, 1)
}

fn json_field(text: &str) -> (Option<String>, String, usize, usize) {
    match Plant::from_json_str(text) {
        Err(LtiError::Json {
            field,
            message,
            line,
            column,
        }) => (field, message, line, column),
        other => panic!("expected a JSON error, got {other:?}"),
    }
}

#[test]
fn base_reads() {
    let p = Plant::from_json_str(BASE).unwrap();
    assert_eq!(p.name(), "base");
    assert_eq!(p.source(), Some("test"));
    assert_eq!(p.description(), Some("a two-state plant"));
    assert_eq!(p.dims().nz, 2);
    assert!((p.d21()[(0, 0)] - 0.1).abs() < 1e-300); // parsed exactly, float_roundtrip
}

#[test]
fn round_trip_all_bundled_files() {
    // save → load must give an identical plant, for every bundled problem and through
    // both the string and the file path.
    let dir = std::env::temp_dir().join(format!("s2c-lti-json-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut count = 0;
    for entry in std::fs::read_dir(data_dir()).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("json") {
            continue;
        }
        let p = Plant::from_json_path(&path).unwrap();
        let back = Plant::from_json_str(&p.to_json_string()).unwrap();
        assert_eq!(back, p, "{}", path.display());
        let out = dir.join(path.file_name().unwrap());
        p.save_json(&out).unwrap();
        assert_eq!(Plant::from_json_path(&out).unwrap(), p);
        count += 1;
    }
    assert_eq!(count, 18);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn round_trip_awkward_numbers_and_empty_matrices() {
    let text = with(
        r#""A": [
    [0.0, 1.0],
    [-2.0, -3.0]
  ]"#,
        r#""A": [[1e-300, 0.1], [-1.7976931348623157e308, 3.0000000000000004]]"#,
    );
    // nw = 0: B1, D11, D21 are written `[]`.
    let text = text
        .replace(r#""nw": 1"#, r#""nw": 0"#)
        .replace(r#""B1": [[1.0], [0.0]]"#, r#""B1": []"#)
        .replace(r#""D11": [[0.0], [0.0]]"#, r#""D11": []"#)
        .replace(r#""D21": [[0.1]]"#, r#""D21": []"#);
    let p = Plant::from_json_str(&text).unwrap();
    assert_eq!((p.b1().nrows(), p.b1().ncols()), (2, 0));
    assert_eq!((p.d11().nrows(), p.d11().ncols()), (2, 0));
    let s = p.to_json_string();
    assert!(s.contains(r#""B1": []"#));
    let back = Plant::from_json_str(&s).unwrap();
    assert_eq!(back, p);
    assert_eq!(back.a()[(1, 1)].to_bits(), 3.0000000000000004f64.to_bits());
}

#[test]
fn malformed_json() {
    // Missing comma between two rows of A.
    let (field, message, line, column) = json_field(&with("[0.0, 1.0],", "[0.0, 1.0]"));
    assert_eq!(field.as_deref(), Some("A"), "{message}");
    assert_eq!(line, 10);
    assert!(column > 0);
    // Truncated document.
    let (_, _, line, _) = json_field(&BASE[..BASE.len() / 2]);
    assert!(line > 0);
}

#[test]
fn nan_entry_is_refused() {
    // JSON has no NaN; a NaN token is a syntax error located in A.
    let (field, _, line, _) = json_field(&with("[-2.0, -3.0]", "[-2.0, NaN]"));
    assert_eq!(field.as_deref(), Some("A"));
    assert_eq!(line, 10);
    // A number that overflows a double is refused too (it would be infinite).
    let (field, message, _, _) = json_field(&with("[-2.0, -3.0]", "[-2.0, 1e999]"));
    assert_eq!(field.as_deref(), Some("A"), "{message}");
}

#[test]
fn unknown_field() {
    let (field, message, ..) = json_field(&with(r#""time""#, r#""colour": "red", "time""#));
    assert_eq!(field.as_deref(), Some("colour"), "{message}");
    let (field, ..) = json_field(&with(r#""ny": 1}"#, r#""ny": 1, "nq": 2}"#));
    assert_eq!(field.as_deref(), Some("dims.nq"));
}

#[test]
fn missing_field() {
    let (field, message, ..) = json_field(&with(r#""B1": [[1.0], [0.0]],"#, ""));
    assert_eq!(field.as_deref(), Some("B1"), "{message}");
    let (field, ..) = json_field(&with(r#", "ny": 1}"#, "}"));
    assert_eq!(field.as_deref(), Some("dims.ny"));
}

#[test]
fn wrong_type_names_the_field() {
    let (field, ..) = json_field(&with(r#""C": [[1.0, 0.0]]"#, r#""C": [[1.0, "x"]]"#));
    assert_eq!(field.as_deref(), Some("C"));
    let (field, ..) = json_field(&with(r#""nx": 2"#, r#""nx": 2.5"#));
    assert_eq!(field.as_deref(), Some("dims.nx"));
    let (field, ..) = json_field(&with(r#""continuous""#, r#""sampled""#));
    assert_eq!(field.as_deref(), Some("time"));
}

#[test]
fn ragged_row() {
    let err = Plant::from_json_str(&with(
        r#""C1": [[1.0, 0.0], [0.0, 1.0]]"#,
        r#""C1": [[1.0, 0.0], [0.0]]"#,
    ))
    .unwrap_err();
    match err {
        LtiError::RaggedRow {
            matrix,
            row,
            expected,
            actual,
        } => assert_eq!((matrix.as_str(), row, expected, actual), ("C1", 1, 2, 1)),
        other => panic!("{other:?}"),
    }
}

#[test]
fn b_with_wrong_row_count() {
    let err = Plant::from_json_str(&with(
        r#""B": [[0.0], [1.0]]"#,
        r#""B": [[0.0], [1.0], [2.0]]"#,
    ))
    .unwrap_err();
    assert!(
        matches!(
            err,
            LtiError::Dimension {
                matrix: "B",
                expected: (2, 1),
                actual: (3, 1)
            }
        ),
        "{err}"
    );
}

#[test]
fn dims_inconsistent_with_matrices() {
    let err = Plant::from_json_str(&with(r#""nx": 2"#, r#""nx": 3"#)).unwrap_err();
    assert!(
        matches!(err, LtiError::Dimension { matrix: "A", .. }),
        "{err}"
    );
    // `[]` where dims say the matrix is not empty.
    let err = Plant::from_json_str(&with(r#""D22": [[0.0]]"#, r#""D22": []"#)).unwrap_err();
    assert!(
        matches!(
            err,
            LtiError::Dimension {
                matrix: "D22",
                expected: (1, 1),
                ..
            }
        ),
        "{err}"
    );
}

#[test]
fn discrete_without_sample_time() {
    let text = with(r#""continuous""#, r#""discrete""#);
    let err = Plant::from_json_str(&text).unwrap_err();
    assert!(
        matches!(&err, LtiError::MissingSampleTime { name } if name == "base"),
        "{err}"
    );
    let p = Plant::from_json_str_with(
        &text,
        &PlantReadOptions {
            sample_time: Some(0.25),
        },
    )
    .unwrap();
    assert_eq!(p.time().sample_time(), Some(0.25));
    // A given sample time must be valid.
    assert!(matches!(
        Plant::from_json_str_with(
            &text,
            &PlantReadOptions {
                sample_time: Some(-1.0)
            }
        ),
        Err(LtiError::InvalidSampleTime { .. })
    ));
    // The file's sample time and a different supplied one conflict.
    let text2 = text.replace(r#""sample_time": null"#, r#""sample_time": 0.5"#);
    let err = Plant::from_json_str_with(
        &text2,
        &PlantReadOptions {
            sample_time: Some(0.25),
        },
    )
    .unwrap_err();
    assert!(matches!(err, LtiError::Json { field: Some(ref f), .. } if f == "sample_time"));
    // Continuous plants ignore the option but must not carry a sample time.
    assert!(Plant::from_json_str_with(
        BASE,
        &PlantReadOptions {
            sample_time: Some(1.0)
        }
    )
    .is_ok());
    let err =
        Plant::from_json_str(&BASE.replace(r#""sample_time": null"#, r#""sample_time": 1.0"#))
            .unwrap_err();
    assert!(matches!(err, LtiError::Json { field: Some(ref f), .. } if f == "sample_time"));
}

#[test]
fn missing_file_is_an_io_error() {
    let err = Plant::from_json_path("/nonexistent/plant.json").unwrap_err();
    assert!(matches!(err, LtiError::Io { .. }));
    assert!(err.to_string().contains("/nonexistent/plant.json"));
}

/// Issue 18, "unbounded reads": an endless file (/dev/zero) is refused at the read limit
/// with an error naming the path and the limit, instead of growing to gigabytes.
#[cfg(target_os = "linux")]
#[test]
fn an_endless_plant_file_is_refused_at_the_read_limit() {
    let err = Plant::from_json_path("/dev/zero").unwrap_err();
    match &err {
        LtiError::TooLarge { path, limit } => {
            assert_eq!(path, "/dev/zero");
            assert_eq!(*limit, s2c_lti::json::MAX_INPUT_BYTES);
        }
        other => panic!("expected TooLarge, got {other}"),
    }
    let msg = err.to_string();
    assert!(msg.contains("/dev/zero") && msg.contains("64 MiB"), "{msg}");
}

#[test]
fn a_file_just_below_the_read_limit_is_read_whole() {
    let dir = std::env::temp_dir().join(format!("s2c-lti-cap-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("small.json");
    std::fs::write(&path, b"0123456789").unwrap();
    let text = s2c_lti::json::read_text_capped(&path, 10).unwrap();
    assert_eq!(text, "0123456789");
    assert!(matches!(
        s2c_lti::json::read_text_capped(&path, 9),
        Err(LtiError::TooLarge { limit: 9, .. })
    ));
    std::fs::remove_dir_all(&dir).unwrap();
}
