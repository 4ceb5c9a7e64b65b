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
