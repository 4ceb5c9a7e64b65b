//! Helpers shared by the integration tests: artifacts, temp dirs, process runs.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use s2c_codegen::*;

pub const DATE: &str = "2026-12-14";
pub const VERSION: &str = "s2c-codegen test";

pub fn hash() -> String {
    plant_hash(br#"{"name": "test plant"}"#)
}

/// A certificate whose own numbers pass the docs/method.md section 4 checks.
pub fn cert_continuous() -> CertificateSummary {
    CertificateSummary {
        gamma: 1.5,
        gamma_certified: 1.5015,
        hinf_recomputed: 1.499,
        decay_rate: 0.25,
        max_re_eig: -0.3,
        psi_max_eig: -2.5e-7,
        x_min_eig: 0.1,
        certified: true,
        certified_image: true,
        discrete_spectral_radius: None,
        discrete_hinf: None,
        reason: None,
    }
}

/// A discrete design through Tustin: image certified, loop only verified.
pub fn cert_discrete() -> CertificateSummary {
    CertificateSummary {
        certified: false,
        discrete_spectral_radius: Some(0.8123),
        discrete_hinf: Some(3.25),
        reason: Some("discrete loop: verified, not LMI-certified".into()),
        ..cert_continuous()
    }
}

pub fn artifact(name: &str, k: Vec<Vec<f64>>) -> ControllerArtifact {
    ControllerArtifact::new(
        name,
        &hash(),
        k,
        SampleTime::Continuous,
        cert_continuous(),
        vec![
            Pole { re: -0.3, im: 1.25 },
            Pole {
                re: -0.3,
                im: -1.25,
            },
        ],
        VERSION,
        DATE,
    )
    .expect("valid artifact")
}

pub fn discrete_artifact(name: &str, k: Vec<Vec<f64>>) -> ControllerArtifact {
    ControllerArtifact::new(
        name,
        &hash(),
        k,
        SampleTime::Discrete { ts: 1.0 },
        cert_discrete(),
        vec![Pole {
            re: 0.8123,
            im: 0.0,
        }],
        VERSION,
        DATE,
    )
    .expect("valid discrete artifact")
}

/// A value with a random sign and a magnitude spread over 10^-2 .. 10^2.
pub fn spread(rng: &mut ChaCha8Rng) -> f64 {
    let m: f64 = rng.gen_range(-1.0..1.0);
    let e: f64 = rng.gen_range(-2.0..2.0);
    m * 10f64.powf(e)
}

pub fn random_gain(rng: &mut ChaCha8Rng, nu: usize, nx: usize) -> Vec<Vec<f64>> {
    (0..nu)
        .map(|_| (0..nx).map(|_| spread(rng)).collect())
        .collect()
}

/// A fresh directory under the system temp dir, removed on drop.
pub struct TempDir(pub PathBuf);

static COUNTER: AtomicUsize = AtomicUsize::new(0);

impl TempDir {
    pub fn new(tag: &str) -> Self {
        let n = COUNTER.fetch_add(1, Ordering::SeqCst);
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.as_nanos())
            .unwrap_or(0);
        let p = std::env::temp_dir().join(format!(
            "s2c-codegen-{tag}-{}-{n}-{nanos}",
            std::process::id()
        ));
        std::fs::create_dir_all(&p).expect("create temp dir");
        TempDir(p)
    }

    pub fn path(&self) -> &Path {
        &self.0
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        if std::env::var_os("S2C_CODEGEN_KEEP").is_none() {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}

/// Run a command to completion with optional stdin; panics with its output on failure
/// to start.
pub fn run(cmd: &mut Command, stdin: &str) -> Output {
    use std::io::Write;
    let mut child = cmd
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("cannot start {cmd:?}: {e}"));
    let mut input = child.stdin.take().expect("stdin");
    input.write_all(stdin.as_bytes()).expect("write stdin");
    drop(input);
    child.wait_with_output().expect("wait")
}

/// Run and require success.
pub fn run_ok(cmd: &mut Command, stdin: &str) -> String {
    let out = run(cmd, stdin);
    assert!(
        out.status.success(),
        "{cmd:?} failed ({}):\nstdout:\n{}\nstderr:\n{}",
        out.status,
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("utf-8 stdout")
}

/// Whether `prog --version` runs.
pub fn have(prog: &str) -> bool {
    Command::new(prog)
        .arg("--version")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

/// The first C compiler found: $CC, cc or gcc.
pub fn c_compiler() -> Option<String> {
    let mut candidates = Vec::new();
    if let Ok(cc) = std::env::var("CC") {
        candidates.push(cc);
    }
    candidates.push("cc".into());
    candidates.push("gcc".into());
    candidates.into_iter().find(|c| have(c))
}

/// rustc: $RUSTC (set by cargo for build scripts, sometimes for tests) or `rustc`.
pub fn rustc() -> String {
    std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into())
}

/// Rows of whitespace-separated numbers.
pub fn parse_rows(text: &str) -> Vec<Vec<f64>> {
    text.lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            l.split_whitespace()
                .map(|t| {
                    t.parse::<f64>()
                        .unwrap_or_else(|e| panic!("bad number `{t}`: {e}"))
                })
                .collect()
        })
        .collect()
}

/// x vectors as stdin text, one per line, in Rust's round-trip format.
pub fn states_text(xs: &[Vec<f64>]) -> String {
    let mut s = String::new();
    for x in xs {
        let line: Vec<String> = x.iter().map(|v| format!("{v:?}")).collect();
        s.push_str(&line.join(" "));
        s.push('\n');
    }
    s
}

/// |a - b| <= 1e-12 max(1, |b|) for every entry (the issue's acceptance tolerance).
pub fn assert_close_rows(got: &[Vec<f64>], want: &[Vec<f64>], what: &str) {
    assert_eq!(got.len(), want.len(), "{what}: row count");
    for (r, (g, w)) in got.iter().zip(want).enumerate() {
        assert_eq!(g.len(), w.len(), "{what}: row {r} length");
        for (i, (a, b)) in g.iter().zip(w).enumerate() {
            let tol = 1e-12 * b.abs().max(1.0);
            assert!(
                (a - b).abs() <= tol,
                "{what}: x #{r}, u[{i}] = {a} but K x = {b}"
            );
        }
    }
}

/// Bitwise equality (so -0.0 differs from 0.0).
pub fn assert_same_bits(got: &[Vec<f64>], want: &[Vec<f64>], what: &str) {
    assert_eq!(got.len(), want.len(), "{what}: row count");
    for (r, (g, w)) in got.iter().zip(want).enumerate() {
        assert_eq!(g.len(), w.len(), "{what}: row {r} length");
        for (j, (a, b)) in g.iter().zip(w).enumerate() {
            assert_eq!(
                a.to_bits(),
                b.to_bits(),
                "{what}: K[{r}][{j}] read back as {a:?}, emitted {b:?}"
            );
        }
    }
}
