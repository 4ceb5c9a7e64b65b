//! Checked constructors: one test per class of bad input.

use faer::{mat, Mat};
use s2c_lti::{LtiError, Plant, PlantMatrices, StateSpace, TimeDomain};

fn matrices() -> PlantMatrices {
    PlantMatrices {
        a: mat![[0.0, 1.0], [-2.0, -3.0]],
        b1: mat![[1.0], [0.0]],
        b: mat![[0.0], [1.0]],
        c1: mat![[1.0, 0.0]],
        c: mat![[0.0, 1.0]],
        d11: mat![[0.0]],
        d12: mat![[1.0]],
        d21: mat![[0.0]],
        d22: mat![[0.0]],
    }
}

#[test]
fn nan_entry_names_matrix_and_index() {
    let mut m = matrices();
    m.c1[(0, 1)] = f64::NAN;
    match Plant::new("p", m, TimeDomain::Continuous).unwrap_err() {
        LtiError::NonFinite {
            matrix,
            row,
            col,
            value,
        } => {
            assert_eq!((matrix, row, col), ("C1", 0, 1));
            assert!(value.is_nan());
        }
        other => panic!("{other:?}"),
    }
    let err = StateSpace::new(
        mat![[f64::INFINITY]],
        mat![[1.0]],
        mat![[1.0]],
        mat![[0.0]],
        TimeDomain::Continuous,
    )
    .unwrap_err();
    assert!(matches!(err, LtiError::NonFinite { matrix: "A", .. }));
}

#[test]
fn b_with_wrong_row_count() {
    let mut m = matrices();
    m.b = mat![[0.0], [1.0], [2.0]];
    let err = Plant::new("p", m, TimeDomain::Continuous).unwrap_err();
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
    assert_eq!(err.to_string(), "matrix B has shape 3x1, expected 2x1");
}

#[test]
fn empty_state_and_bad_sample_time() {
    let mut m = matrices();
    m.a = Mat::zeros(0, 0);
    assert!(matches!(
        Plant::new("p", m, TimeDomain::Continuous),
        Err(LtiError::EmptyState)
    ));
    for ts in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            TimeDomain::discrete(ts),
            Err(LtiError::InvalidSampleTime { .. })
        ));
        assert!(Plant::new("p", matrices(), TimeDomain::Discrete { ts }).is_err());
    }
}

#[test]
fn metadata_round_trip() {
    let p = Plant::new("p", matrices(), TimeDomain::Continuous)
        .unwrap()
        .with_description(Some("d".into()))
        .with_source(Some("s".into()));
    assert_eq!((p.description(), p.source()), (Some("d"), Some("s")));
    let q = Plant::from_json_str(&p.to_json_string()).unwrap();
    assert_eq!(q, p);
}

#[test]
fn a_closed_loop_that_overflows_names_the_product() {
    let mut m = matrices();
    m.b = mat![[0.0], [2.0]];
    let p = Plant::new("p", m, TimeDomain::Continuous).unwrap();
    // K is finite, but B K = 2 · f64::MAX overflows: A + B K has an infinite entry.
    let k = mat![[f64::MAX, f64::MAX]];
    for result in [p.closed_loop(k.as_ref()), p.disturbance_channel(k.as_ref())] {
        match result.unwrap_err() {
            LtiError::NonFinite { matrix, .. } => assert_eq!(matrix, "A + B K"),
            other => panic!("expected NonFinite, got {other:?}"),
        }
    }
    // An ordinary K gives the closed loop by hand: A + B K = [[0, 1], [-4, -7]] (exact in
    // binary floating point).
    let cl = p.closed_loop(mat![[-1.0, -2.0]].as_ref()).unwrap();
    assert_eq!(cl.a()[(1, 0)].to_bits(), (-4.0f64).to_bits());
    assert_eq!(cl.a()[(1, 1)].to_bits(), (-7.0f64).to_bits());
}
