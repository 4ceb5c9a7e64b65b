//! The exit-code table of README.md ("Exit codes"), one test per class and every
//! subcommand in the classes it can reach: 0 success, 1 no result (no design, an
//! unstabilisable plant, a stdout that cannot be written), 2 usage or input (arguments,
//! input files, plants, output paths, a problem too large), 3 best effort.

use std::path::PathBuf;

use faer::{mat, Mat};
use s2c_lti::{Plant, PlantMatrices, TimeDomain};

use crate::common::{s2c, stderr};

fn scratch(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("s2c-exit-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn code(args: &[&str]) -> (Option<i32>, String) {
    let o = s2c(args);
    (o.status.code(), stderr(&o))
}

fn assert_code(want: i32, args: &[&str]) -> String {
    let (got, err) = code(args);
    assert_eq!(got, Some(want), "{args:?}: {err}");
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    err
}

/// x1' = 0.5 x1 + w cannot be reached from u.
fn unstabilisable_file(dir: &std::path::Path) -> String {
    let p = Plant::new(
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
    let path = dir.join("unstabilisable.json");
    p.save_json(&path).unwrap();
    path.display().to_string()
}

#[test]
fn exit_0_on_success_for_every_subcommand() {
    assert_code(0, &["plant", "list"]);
    assert_code(0, &["plant", "show", "--compleib", "NN4"]);
    assert_code(0, &["spec", "H-infinity norm below 2.5"]);
    assert_code(0, &["synth", "--compleib", "NN4"]);
    assert_code(0, &["norm", "--compleib", "NN4"]);
    assert_code(
        0,
        &[
            "design",
            "--compleib",
            "NN4",
            "--spec",
            "H-infinity norm below 2.5",
            "--advisor",
            "rules",
        ],
    );
}

#[test]
fn exit_1_when_there_is_no_result() {
    let dir = scratch("one");
    let file = unstabilisable_file(&dir);
    // The design loop refuses before its first iteration, naming the eigenvalue.
    let err = assert_code(1, &["design", &file, "--spec", "H-infinity norm below 5"]);
    assert!(
        err.contains("not stabilisable") && err.contains("PBH"),
        "{err}"
    );
    assert!(!err.contains("iteration 0"), "{err}");
    // One synthesis: no design, and the note says why.
    let err = assert_code(1, &["synth", &file]);
    assert!(
        err.contains("not stabilisable") && err.contains("PBH"),
        "{err}"
    );
    assert_code(1, &["synth", "--compleib", "NN4", "--gamma-max", "0.5"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn exit_2_on_usage_and_input_errors_for_every_subcommand() {
    assert_code(2, &["--no-such-flag"]);
    assert_code(2, &["plant", "show", "/no/such/plant.json"]);
    assert_code(2, &["plant", "show", "--compleib", "NOPE"]);
    assert_code(2, &["spec", "make it purple"]);
    assert_code(2, &["synth", "--compleib", "NN4", "--decay-rate", "-1"]);
    assert_code(
        2,
        &["norm", "--compleib", "NN4", "--gain", "/no/such/K.json"],
    );
    assert_code(
        2,
        &[
            "design",
            "--compleib",
            "NN4",
            "--spec",
            "x",
            "--advisor",
            "bogus",
        ],
    );
    assert_code(2, &["bench-suite"]);
    // Eigenvalues that overflow: before, `plant show` of 1e308·ones printed 0, 0, 0.
    let dir = scratch("two");
    let p = Plant::new(
        "huge",
        PlantMatrices {
            a: Mat::from_fn(3, 3, |_, _| 1e308),
            b1: Mat::identity(3, 1),
            b: Mat::identity(3, 1),
            c1: Mat::identity(1, 3),
            c: Mat::identity(1, 3),
            d11: Mat::zeros(1, 1),
            d12: Mat::zeros(1, 1),
            d21: Mat::zeros(1, 1),
            d22: Mat::zeros(1, 1),
        },
        TimeDomain::Continuous,
    )
    .unwrap();
    let path = dir.join("huge.json");
    p.save_json(&path).unwrap();
    let err = assert_code(2, &["plant", "show", path.to_str().unwrap()]);
    assert!(err.contains("overflow"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn exit_2_for_a_plant_too_large_for_the_lmi_path_in_synth_and_design() {
    // nx = 400: before, clarabel aborted allocating 52 GB (synth) and design did the same.
    let dir = scratch("large");
    let n = 400;
    let a = Mat::from_fn(n, n, |i, j| {
        if i == j {
            -1.0
        } else {
            1e-3 * ((i * 7 + j * 3) % 11) as f64
        }
    });
    let p = Plant::new(
        "large",
        PlantMatrices {
            a,
            b1: Mat::from_fn(n, 1, |i, _| (i % 3) as f64),
            b: Mat::from_fn(n, 1, |i, _| 1.0 + (i % 2) as f64),
            c1: Mat::from_fn(1, n, |_, j| (j % 5) as f64),
            c: Mat::from_fn(1, n, |_, j| (j % 5) as f64),
            d11: Mat::zeros(1, 1),
            d12: Mat::zeros(1, 1),
            d21: Mat::zeros(1, 1),
            d22: Mat::zeros(1, 1),
        },
        TimeDomain::Continuous,
    )
    .unwrap();
    let path = dir.join("large.json");
    p.save_json(&path).unwrap();
    let file = path.display().to_string();
    for args in [
        vec!["synth", file.as_str()],
        vec!["design", file.as_str(), "--spec", "H-infinity norm below 5"],
    ] {
        let err = assert_code(2, &args);
        assert!(err.contains("GiB") && err.contains("memory_limit"), "{err}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn exit_3_for_a_best_effort_design() {
    // NN4's optimum γ* ≈ 1.307 is above 1.1: a design is delivered that misses it.
    let err = assert_code(
        3,
        &[
            "design",
            "--compleib",
            "NN4",
            "--spec",
            "H-infinity norm below 1.1",
            "--advisor",
            "rules",
            "--max-iter",
            "2",
        ],
    );
    assert!(err.contains("best effort (exit code 3)"), "{err}");
}
