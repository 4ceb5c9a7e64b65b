//! Output paths (issue 18, "lost or clobbered output"): every file a subcommand will
//! write is checked before any work starts, the message names the flag and the path,
//! and the exit code is 2 (usage / I/O); results are written through a temporary file in
//! the same directory and renamed, so nothing is truncated in place.

use std::path::{Path, PathBuf};

use crate::common::{s2c, stderr};

fn scratch(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("s2c-outputs-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn design_nn4(extra: &[&str]) -> std::process::Output {
    let mut args = vec![
        "design",
        "--compleib",
        "NN4",
        "--spec",
        "H-infinity norm below 2.5",
        "--advisor",
        "rules",
    ];
    args.extend_from_slice(extra);
    s2c(&args)
}

fn assert_refused(o: &std::process::Output, flag: &str, path: &str, needle: &str) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(2), "{flag} {path}: {err}");
    assert!(
        err.contains(flag) && err.contains(path) && err.contains(needle),
        "{flag} {path}: {err}"
    );
    assert!(!err.contains("iteration 0"), "ran before refusing: {err}");
}

/// Temporary files left behind in `dir` (names starting with `.s2c-tmp`).
fn leftovers(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".s2c-tmp"))
        .collect()
}

#[cfg(target_os = "linux")]
#[test]
fn a_report_onto_a_device_is_refused_before_the_loop() {
    // Before: the loop ran, then the write to /dev/full failed with exit 2 and nothing
    // on stdout.
    let o = design_nn4(&["--report", "/dev/full"]);
    assert_refused(&o, "--report", "/dev/full", "not a regular file");
}

#[test]
fn emit_out_onto_an_existing_file_is_refused_before_the_loop() {
    let dir = scratch("out-file");
    let file = dir.join("controller");
    std::fs::write(&file, "keep me").unwrap();
    let path = file.display().to_string();
    let o = design_nn4(&["--emit", "c", "--out", &path]);
    assert_refused(&o, "--out", &path, "not a directory");
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "keep me");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bench_suite_output_paths_are_refused_before_the_run() {
    let dir = scratch("suite");
    let missing = dir.join("no-such-dir").join("out.json");
    for (flag, path, needle) in [
        ("--json", missing.display().to_string(), "does not exist"),
        ("--markdown", dir.display().to_string(), "is a directory"),
    ] {
        let o = s2c(&[
            "bench-suite",
            "--problems",
            "NN4",
            "--methods",
            "brl",
            "--time-reading",
            "as-stated",
            flag,
            &path,
        ]);
        assert_refused(&o, flag, &path, needle);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn plant_convert_output_path_is_refused_naming_the_flag() {
    let dir = scratch("convert");
    let path = dir.display().to_string();
    let o = s2c(&[
        "plant",
        "convert",
        "--compleib",
        "NN4",
        "--to",
        "discrete",
        "--method",
        "zoh",
        "--ts",
        "0.1",
        "-o",
        &path,
    ]);
    assert_refused(&o, "--output", &path, "is a directory");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_existing_report_is_replaced_whole_and_no_temporary_file_is_left() {
    let dir = scratch("replace");
    let report = dir.join("report.md");
    std::fs::write(&report, "old report").unwrap();
    let o = design_nn4(&["--report", report.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = std::fs::read_to_string(&report).unwrap();
    assert!(text.starts_with("# s2c design report: NN4"), "{text}");
    assert!(leftovers(&dir).is_empty(), "{:?}", leftovers(&dir));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_failed_emit_replaces_neither_file_of_the_c_pair() {
    // The .c name is taken by a directory: before, nn4_controller.h was overwritten and
    // then the .c write failed, leaving a mismatched pair.
    let dir = scratch("pair");
    let h = dir.join("nn4_controller.h");
    std::fs::write(&h, "old header").unwrap();
    std::fs::create_dir_all(dir.join("nn4_controller.c")).unwrap();
    let o = design_nn4(&["--emit", "c", "--out", dir.to_str().unwrap(), "--json"]);
    assert_ne!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(&h).unwrap(), "old header");
    assert!(leftovers(&dir).is_empty(), "{:?}", leftovers(&dir));
    // The design itself is not lost: its JSON is still on stdout.
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("design JSON");
    assert_eq!(v["outcome"], "met");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Issue 18, "unbounded reads": /dev/zero as a plant or gain file is refused at the read
/// limit (64 MiB), exit 2, instead of growing to 4 GB first.
#[cfg(target_os = "linux")]
#[test]
fn an_endless_plant_or_gain_file_is_refused_at_the_read_limit() {
    let o = s2c(&["plant", "show", "/dev/zero"]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("/dev/zero") && err.contains("64 MiB"), "{err}");
    let o = s2c(&["norm", "--compleib", "NN4", "--gain", "/dev/zero"]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("/dev/zero") && err.contains("64 MiB"), "{err}");
}
