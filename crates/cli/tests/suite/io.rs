//! Output streams that cannot be written (issue "hardening", item 1): the progress and
//! note lines on stderr are commentary, so losing them must neither panic (exit 101, as
//! `eprintln!` does) nor lose the result on stdout; a stdout that cannot be written is a
//! clear error with exit code 1.

use std::process::{Command, Stdio};

use serde_json::Value;

const SPEC: &str = "H-infinity norm below 2.5";

fn design() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_s2c"));
    c.args(["design", "--compleib", "NN4", "--spec", SPEC, "--json"]);
    c
}

#[cfg(target_os = "linux")]
#[test]
fn a_full_stderr_neither_panics_nor_loses_the_design() {
    // /dev/full: every write fails with ENOSPC. Before: exit 101, 0 bytes on stdout.
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .unwrap();
    let o = design().stderr(full).output().unwrap();
    assert_eq!(o.status.code(), Some(0), "{o:?}");
    let v: Value = serde_json::from_slice(&o.stdout).expect("the whole design JSON");
    assert_eq!(v["outcome"], "met");
}

#[test]
fn a_closed_progress_pipe_does_not_lose_the_design() {
    // The reader of stderr goes away before the first progress line: EPIPE on each
    // write (Rust ignores SIGPIPE), which must not end the run.
    let mut child = design()
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stderr.take());
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(0), "{o:?}");
    let v: Value = serde_json::from_slice(&o.stdout).expect("the whole design JSON");
    assert_eq!(v["outcome"], "met");
}

#[cfg(target_os = "linux")]
#[test]
fn a_full_stdout_is_a_clear_error_not_a_panic() {
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_s2c"))
        .args(["plant", "list"])
        .stdout(full)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1), "{o:?}");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("cannot write to stdout"), "{err}");
}

fn run(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_s2c"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn a_negative_sample_time_is_a_value_refused_by_the_library_not_an_unknown_flag() {
    // Before: clap read "-1" as a flag ("unexpected argument '-1'").
    for cmd in [
        vec!["design", "--compleib", "NN1", "--spec", SPEC, "--ts", "-1"],
        vec!["plant", "show", "--compleib", "NN1", "--ts", "-1"],
    ] {
        let o = run(&cmd);
        assert_eq!(o.status.code(), Some(2), "{cmd:?}: {o:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!err.contains("unexpected argument"), "{cmd:?}: {err}");
    }
}

#[test]
fn a_plant_file_with_a_utf8_byte_order_mark_reads() {
    // Before: "expected value (line 1, column 1)".
    let dir = std::env::temp_dir().join(format!("s2c-bom-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("nn1-bom.json");
    let text = s2c_lti::compleib::json_text("NN1").unwrap();
    std::fs::write(&file, format!("\u{feff}{text}")).unwrap();
    let o = run(&["plant", "show", file.to_str().unwrap(), "--json"]);
    assert_eq!(o.status.code(), Some(0), "{o:?}");
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["name"], "NN1");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_error_that_quotes_a_huge_input_stays_one_short_line() {
    // Before: a 120 KB value came back whole in the error line (here --advisor, whose
    // message quotes it; SpecInt already shortens the clauses it quotes).
    let huge = "zq".repeat(60_000);
    let o = run(&[
        "design",
        "--compleib",
        "NN1",
        "--spec",
        SPEC,
        "--advisor",
        &huge,
    ]);
    assert_eq!(o.status.code(), Some(2), "{:?}", o.status);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(err.lines().count(), 1, "{}", &err[..err.len().min(300)]);
    assert!(
        err.chars().count() < 600,
        "{} characters",
        err.chars().count()
    );
    assert!(err.contains("more characters)"), "{err}");
}

#[test]
fn a_very_loose_settling_target_is_measured_not_refused() {
    // Before: "settling time below 41000 s" asked the Monte Carlo for 1.025e7 steps of
    // 0.01 s, verification refused its own horizon, and the outcome was "no synthesis
    // produced a design" although every synthesis succeeded.
    let o = run(&[
        "design",
        "--compleib",
        "NN4",
        "--spec",
        "H-infinity norm below 2.5; settling time below 41000 s",
        "--max-iter",
        "2",
        "--json",
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["outcome"], "met");
    let mc = &v["verification"]["monte_carlo"];
    assert_eq!(mc["horizon"], 102_500.0, "{mc}");
    let steps = mc["horizon"].as_f64().unwrap() / mc["dt"].as_f64().unwrap();
    assert!(steps <= 100_000.0 * (1.0 + 1e-9), "{steps} steps");
}

/// `--spec-file FILE` and `-` (stdin) read long requirement texts under a 1 MiB limit; an
/// endless file (/dev/zero) is refused naming the flag and the limit, quickly.
#[test]
fn spec_files_and_stdin_are_read_under_a_limit() {
    let dir = std::env::temp_dir().join(format!("s2c-specfile-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("req.txt");
    std::fs::write(&path, "H-infinity norm below 20; settling time under 16 s").unwrap();
    let o = crate::common::s2c(&["spec", "--spec-file", path.to_str().unwrap(), "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", crate::common::stderr(&o));
    let j = crate::common::json_object(&o);
    assert_eq!(j["requirements"]["h_infinity_norm"]["target"], 20.0);
    assert_eq!(j["requirements"]["settling_time"]["target"], 16.0);

    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_s2c"))
        .args(["spec", "--spec-file", "-", "--json"])
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    use std::io::Write as _;
    child
        .stdin
        .take()
        .unwrap()
        .write_all(b"decay rate at least 0.5")
        .unwrap();
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(0));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(j["requirements"]["decay_rate"]["target"], 0.5);

    let o = crate::common::s2c(&["design", "--compleib", "NN2", "--spec-file", "/dev/zero"]);
    assert_eq!(o.status.code(), Some(2));
    let e = crate::common::stderr(&o);
    assert!(
        e.contains("--spec-file /dev/zero") && e.contains("1024 KiB"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
