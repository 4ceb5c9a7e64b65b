//! An unstabilisable plant (issue 18, "wrong or unclear results"): the PBH test runs
//! before the loop, so no iteration is spent and the reason names the uncontrollable
//! unstable eigenvalue. Before: "no synthesis produced a design in 5 iterations", after
//! the loop had lowered α along the way.

use faer::{mat, Mat};
use s2c_design::report::OutcomeReason;
use s2c_design::{Designer, Outcome};
use s2c_lti::{Plant, PlantMatrices, TimeDomain};

#[test]
fn an_unstabilisable_plant_fails_before_the_loop_naming_the_eigenvalue() {
    // x1' = 0.5 x1 + w is not reachable from u.
    let plant = Plant::new(
        "unstabilisable",
        PlantMatrices {
            a: mat![[0.5, 0.0], [0.0, -1.0]],
            b1: mat![[1.0], [1.0]],
            b: mat![[0.0], [1.0]],
            c1: mat![[1.0, 0.0], [0.0, 1.0], [0.0, 0.0]],
            c: Mat::identity(1, 2),
            d11: Mat::zeros(3, 1),
            d12: mat![[0.0], [0.0], [1.0]],
            d21: Mat::zeros(1, 1),
            d22: Mat::zeros(1, 1),
        },
        TimeDomain::Continuous,
    )
    .unwrap();
    let report = Designer::builder()
        .plant(plant)
        .requirements_text("H-infinity norm below 5, settling time below 10 s")
        .max_iterations(5)
        .build()
        .unwrap()
        .run()
        .unwrap();
    assert_eq!(report.outcome, Outcome::Failed);
    assert!(
        report.iterations.is_empty(),
        "{} iterations",
        report.iterations.len()
    );
    assert_eq!(report.lmi_solves, 0);
    assert!(
        matches!(report.outcome_reason, OutcomeReason::Unstabilisable { .. }),
        "{:?}",
        report.outcome_reason
    );
    let reason = report.outcome_reason.to_string();
    assert!(
        reason.contains("5.000000e-1") && reason.contains("PBH"),
        "{reason}"
    );
    // The report says it, and reads back.
    assert!(report.to_markdown().contains("PBH"));
    let json = serde_json::to_string(&report).unwrap();
    let back: s2c_design::DesignReport = serde_json::from_str(&json).unwrap();
    assert_eq!(back.outcome_reason, report.outcome_reason);
}
