//! `s2c synth --output-feedback` and `s2c norm --controller` (docs/method.md §5c).
//!
//! The controller the binary prints is read back and its closed loop recomputed by the
//! library (s2c-lti's loop, s2c-verify's norm), never by the binary's own numbers alone;
//! NN2's optimum is compared with the LMI peer of shared/reference/output_feedback.json
//! (γ = 1.7648410, consistent).

use std::path::PathBuf;

use s2c_lti::{compleib, StateSpace, TimeDomain};
use s2c_verify::{hinf_norm, HinfNormOptions};

use crate::common::{f, matrix, ok_json, s2c, stderr};

fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("s2c-of-test-{}-{tag}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn synth_output_feedback_json_is_certified_and_reads_back() {
    let args = ["synth", "--compleib", "NN2", "--output-feedback", "--json"];
    let j = ok_json(&args);
    assert_eq!(j["controller_kind"], "output_feedback");
    assert_eq!(j["certified"], true);
    let ga = f(&j["gamma_a"]);
    let h = f(&j["hinf_tzw"]);
    // The peer's consistent optimum, 1e-3 relative.
    assert!(ga <= 1.7648410175375477 * (1.0 + 1e-3), "γ_a {ga}");
    assert!(h <= ga * (1.0 + 1e-6));
    let c = &j["controller"];
    let k = StateSpace::new(
        matrix(&c["A_k"]),
        matrix(&c["B_k"]),
        matrix(&c["C_k"]),
        matrix(&c["D_k"]),
        TimeDomain::Continuous,
    )
    .unwrap();
    let plant = compleib::plant("NN2").unwrap();
    let cl = plant.output_feedback_loop(&k).unwrap();
    let lib = hinf_norm(&cl, &HinfNormOptions::default()).unwrap().value;
    assert!(((lib - h) / h).abs() <= 1e-9, "{lib} vs {h}");
    assert_eq!(j["closed_loop_eigenvalues"].as_array().unwrap().len(), 4);

    // The same file through `s2c norm --controller`.
    let dir = temp_dir("readback");
    let path = dir.join("nn2-of.json");
    std::fs::write(&path, serde_json::to_string(&j).unwrap()).unwrap();
    let n = ok_json(&[
        "norm",
        "--compleib",
        "NN2",
        "--controller",
        path.to_str().unwrap(),
        "--hinf",
        "--json",
    ]);
    assert_eq!(n["system"], "closed_loop_output_feedback");
    let hn = f(&n["hinf"]);
    assert!(((hn - lib) / lib).abs() <= 1e-9, "{hn} vs {lib}");
}

#[test]
fn a_controller_file_of_the_wrong_shape_is_refused_naming_the_matrix() {
    let dir = temp_dir("shape");
    let path = dir.join("bad.json");
    // NN2: ny = 1, nu = 1; B_k with two columns is wrong.
    std::fs::write(
        &path,
        r#"{"A_k": [[-1.0]], "B_k": [[1.0, 2.0]], "C_k": [[1.0]], "D_k": [[0.0]]}"#,
    )
    .unwrap();
    let o = s2c(&[
        "norm",
        "--compleib",
        "NN2",
        "--controller",
        path.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains("B_k") && e.contains("1x2"), "{e}");
    std::fs::write(
        &path,
        r#"{"A_k": [[-1.0]], "B_k": [[1.0]], "C_k": [[1.0]]}"#,
    )
    .unwrap();
    let o = s2c(&[
        "norm",
        "--compleib",
        "NN2",
        "--controller",
        path.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("D_k"), "{}", stderr(&o));
}

#[test]
fn strictly_proper_needs_output_feedback() {
    let o = s2c(&["synth", "--compleib", "NN2", "--strictly-proper"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--output-feedback"), "{}", stderr(&o));
}

#[test]
fn an_infeasible_bound_gives_exit_1_and_a_null_controller() {
    let o = s2c(&[
        "synth",
        "--compleib",
        "NN2",
        "--output-feedback",
        "--gamma-max",
        "1.0",
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let j = crate::common::json_object(&o);
    assert!(j["controller"].is_null());
}

#[test]
fn emit_writes_a_discrete_controller_and_refuses_a_missing_sample_time() {
    let dir = temp_dir("emit");
    let out = dir.join("code");
    let o = s2c(&[
        "synth",
        "--compleib",
        "NN2",
        "--output-feedback",
        "--emit",
        "c",
        "--out",
        out.to_str().unwrap(),
        "--sample-time",
        "0.01",
        "--discretise",
        "zoh",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let c = std::fs::read_to_string(out.join("nn2_dynamic_controller.c")).unwrap();
    assert!(c.contains("zero-order hold at T = 0.01 s"), "{c}");
    assert!(out.join("nn2_dynamic_controller.h").exists());
    // A continuous plant without --sample-time: refused before the synthesis, exit 2.
    let o = s2c(&[
        "synth",
        "--compleib",
        "NN2",
        "--output-feedback",
        "--emit",
        "rust",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--sample-time"), "{}", stderr(&o));
}

/// `s2c design` reads "only the outputs are measured" as a request for output feedback,
/// says so, and judges the requirements on the closed loop of plant and controller: the
/// H∞ verdict is certified by γ_a, which must bound the loop's norm recomputed here.
#[test]
fn design_reads_the_structure_from_the_text_and_judges_on_the_closed_loop() {
    let o = s2c(&[
        "design",
        "--compleib",
        "AC15",
        "--spec",
        "H-infinity norm below 16; only the outputs are measured",
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("only the outputs are measured"),
        "{}",
        stderr(&o)
    );
    let j = crate::common::json_object(&o);
    assert_eq!(j["controller_kind"], "output_feedback");
    assert_eq!(j["outcome"], "met");
    let judged = j["requirements_met"].as_array().unwrap();
    assert_eq!(judged[0]["requirement"], "h_infinity_norm");
    assert_eq!(judged[0]["verdict"], "met_certified");
    let c = &j["report"]["controller"];
    let k = StateSpace::new(
        matrix(&c["A_k"]),
        matrix(&c["B_k"]),
        matrix(&c["C_k"]),
        matrix(&c["D_k"]),
        TimeDomain::Continuous,
    )
    .unwrap();
    let cl = compleib::plant("AC15")
        .unwrap()
        .output_feedback_loop(&k)
        .unwrap();
    let h = hinf_norm(&cl, &HinfNormOptions::default()).unwrap().value;
    let bound = f(&judged[0]["certified_bound"]);
    assert!(
        h <= bound * (1.0 + 1e-6) && bound <= 16.0 * 1.1,
        "{h} vs {bound}"
    );

    // Without the phrase, the same text designs state feedback.
    let o = s2c(&[
        "design",
        "--compleib",
        "AC15",
        "--spec",
        "H-infinity norm below 25",
        "--json",
        "--max-iter",
        "1",
    ]);
    let j = crate::common::json_object(&o);
    assert!(
        j.get("controller_kind").is_none(),
        "state feedback has the DesignReport shape"
    );
    // A report file is not available for output feedback yet: refused before any solve.
    let o = s2c(&[
        "design",
        "--compleib",
        "AC15",
        "--spec",
        "H-infinity norm below 16",
        "--controller",
        "output-feedback",
        "--report",
        "/tmp/x.md",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

/// An unstable mode that y cannot see: `synth --output-feedback` finds no design (exit 1)
/// and says why, naming C and the mode; `design --controller output-feedback` fails before
/// any synthesis with the same reason.
#[test]
fn an_undetectable_plant_is_named_before_or_after_the_lmi() {
    let dir = temp_dir("undetectable");
    let path = dir.join("hidden.json");
    std::fs::write(
        &path,
        r#"{"name": "hidden", "time": "continuous",
            "dims": {"nx": 2, "nw": 1, "nu": 1, "nz": 1, "ny": 1},
            "A": [[1.0, 0.0], [0.0, -1.0]], "B1": [[1.0], [1.0]], "B": [[1.0], [1.0]],
            "C1": [[1.0, 1.0]], "C": [[0.0, 1.0]], "D11": [[0.0]], "D12": [[1.0]],
            "D21": [[1.0]], "D22": [[0.0]]}"#,
    )
    .unwrap();
    let p = path.to_str().unwrap();
    let o = s2c(&["synth", p, "--output-feedback"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("C: the eigenvalue 1.000000e0"),
        "{}",
        stderr(&o)
    );
    let o = s2c(&[
        "design",
        p,
        "--spec",
        "H-infinity norm below 10",
        "--controller",
        "output-feedback",
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("not seen in the measured output y"),
        "{}",
        stderr(&o)
    );
}
