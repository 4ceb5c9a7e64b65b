//! `--llm-timeout`, `--llm-budget`, the circuit breaker and key redaction through the
//! binary (issue "hardening"), against a tiny HTTP server on 127.0.0.1 started by each
//! test: it answers every request the same way (HTTP 500, silence, a fixed answer, or an
//! echo of the request, headers included, as the model's text) and counts requests.

use std::io::{Read, Write};
use std::net::{TcpListener, TcpStream};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use crate::common::{json_object, stderr, stdout};

#[derive(Clone, Copy)]
enum Mode {
    Fail500,
    Hang,
    Echo,
    /// This text as the model's answer to every request.
    Fixed(&'static str),
}

struct Server {
    port: u16,
    stop: Arc<AtomicBool>,
    hits: Arc<AtomicUsize>,
}

impl Server {
    fn start(mode: Mode) -> Self {
        let listener = TcpListener::bind("127.0.0.1:0").unwrap();
        listener.set_nonblocking(true).unwrap();
        let port = listener.local_addr().unwrap().port();
        let stop = Arc::new(AtomicBool::new(false));
        let hits = Arc::new(AtomicUsize::new(0));
        let (s, h) = (stop.clone(), hits.clone());
        std::thread::spawn(move || {
            let born = Instant::now();
            while !s.load(Ordering::SeqCst) && born.elapsed() < Duration::from_secs(120) {
                match listener.accept() {
                    Ok((stream, _)) => {
                        let (s2, h2) = (s.clone(), h.clone());
                        std::thread::spawn(move || serve(stream, mode, &s2, &h2));
                    }
                    Err(_) => std::thread::sleep(Duration::from_millis(2)),
                }
            }
        });
        Self { port, stop, hits }
    }

    fn url(&self) -> String {
        format!("http://127.0.0.1:{}", self.port)
    }

    fn hits(&self) -> usize {
        self.hits.load(Ordering::SeqCst)
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::SeqCst);
    }
}

fn serve(mut stream: TcpStream, mode: Mode, stop: &AtomicBool, hits: &AtomicUsize) {
    let _ = stream.set_nonblocking(false);
    let _ = stream.set_read_timeout(Some(Duration::from_secs(5)));
    let mut buf = Vec::new();
    let mut chunk = [0u8; 4096];
    let head_end = loop {
        match stream.read(&mut chunk) {
            Ok(0) | Err(_) => return,
            Ok(n) => buf.extend_from_slice(&chunk[..n]),
        }
        if let Some(p) = buf.windows(4).position(|w| w == b"\r\n\r\n") {
            break p + 4;
        }
    };
    let head = String::from_utf8_lossy(&buf[..head_end]).to_string();
    let len: usize = head
        .lines()
        .find_map(|l| {
            let (k, v) = l.split_once(':')?;
            k.eq_ignore_ascii_case("content-length")
                .then(|| v.trim().parse().ok())?
        })
        .unwrap_or(0);
    while buf.len() < head_end + len {
        match stream.read(&mut chunk) {
            Ok(0) | Err(_) => break,
            Ok(n) => buf.extend_from_slice(&chunk[..n]),
        }
    }
    hits.fetch_add(1, Ordering::SeqCst);
    let (status, body) = match mode {
        Mode::Hang => {
            let t = Instant::now();
            while t.elapsed() < Duration::from_secs(30) && !stop.load(Ordering::SeqCst) {
                std::thread::sleep(Duration::from_millis(5));
            }
            return;
        }
        Mode::Fail500 => (500, "internal error".to_string()),
        Mode::Fixed(text) => {
            let reply = serde_json::json!({
                "model": "fixed",
                "choices": [{"message": {"role": "assistant", "content": text}}],
            });
            (200, reply.to_string())
        }
        Mode::Echo => {
            let dump = String::from_utf8_lossy(&buf).to_string();
            let reply = serde_json::json!({
                "model": "echo",
                "choices": [{"message": {"role": "assistant", "content": dump}}],
            });
            (200, reply.to_string())
        }
    };
    let out = format!(
        "HTTP/1.1 {status} X\r\nContent-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n\r\n{body}",
        body.len()
    );
    let _ = stream.write_all(out.as_bytes());
    let _ = stream.flush();
}

const SPEC: &str = "settling time below 16 s, overshoot below 10%, H-infinity norm less than 20, decay rate at least 0.25";
const KEY: &str = "sk-test-SECRET-0123456789abcdef";

fn s2c_env(args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_s2c"));
    c.args(args)
        .env_remove("S2C_LLM_TIMEOUT")
        .env_remove("S2C_LLM_BUDGET")
        .env_remove("S2C_LLM_CACHE");
    for (k, v) in env {
        c.env(k, v);
    }
    c.output().expect("run s2c")
}

#[test]
fn llm_timeout_and_budget_are_validated_naming_the_flag() {
    // Before: no such flags ("unexpected argument '--llm-timeout'").
    for flag in ["--llm-timeout", "--llm-budget"] {
        for bad in ["-1", "0", "nan", "inf", "soon"] {
            let o = s2c_env(
                &[
                    "spec",
                    "overshoot below 10%",
                    "--llm",
                    "ollama:m",
                    flag,
                    bad,
                ],
                &[],
            );
            assert_eq!(o.status.code(), Some(2), "{flag} {bad}");
            let e = stderr(&o);
            assert!(e.contains(flag), "{flag} {bad}: {e}");
            assert!(e.contains("seconds"), "{flag} {bad}: {e}");
        }
    }
    for var in ["S2C_LLM_TIMEOUT", "S2C_LLM_BUDGET"] {
        let o = s2c_env(
            &["spec", "overshoot below 10%", "--llm", "ollama:m"],
            &[(var, "-5")],
        );
        assert_eq!(o.status.code(), Some(2), "{var}");
        assert!(stderr(&o).contains(var), "{var}: {}", stderr(&o));
    }
}

#[test]
fn llm_timeout_bounds_a_silent_server() {
    // Before: a silent server held `s2c spec` for the fixed 120 s client timeout.
    let server = Server::start(Mode::Hang);
    let llm = format!("ollama:m@{}", server.url());
    for (args, env) in [
        (vec!["--llm-timeout", "0.5"], vec![]),
        (vec![], vec![("S2C_LLM_TIMEOUT", "0.5")]),
    ] {
        let mut a = vec!["spec", "overshoot below 10%", "--llm", &llm, "--json"];
        a.extend(args);
        let o = s2c_env(&a, &env);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let j = json_object(&o);
        let why = j["fallback"].as_str().unwrap();
        assert!(why.contains("timeout after 0.5 s"), "{why}");
        assert_eq!(j["provenance"], "rule-based");
    }
}

#[test]
fn design_against_an_always_failing_server_opens_the_circuit_breaker() {
    // Before: every SpecInt and Adapt call tried the server 4 times with backoff: 40
    // requests and 71 s for this design (main at 2026-12-21, release build).
    let server = Server::start(Mode::Fail500);
    let llm = format!("ollama:m@{}", server.url());
    let t = Instant::now();
    let o = s2c_env(
        &[
            "design",
            "--compleib",
            "NN1",
            "--spec",
            SPEC,
            "--llm",
            &llm,
            "--llm-timeout",
            "2",
            "--json",
        ],
        &[],
    );
    let took = t.elapsed();
    let j = json_object(&o);
    eprintln!(
        "always-500 design: {} requests, {:.1} s",
        server.hits(),
        took.as_secs_f64()
    );
    // Three failed calls of at most two attempts each (a second backoff would pass
    // the 2 s deadline), then none.
    assert!(server.hits() <= 6, "{} requests", server.hits());
    let iterations = j["iterations"].as_array().unwrap();
    let reasons: Vec<&str> = iterations
        .iter()
        .filter_map(|it| it["fallback"].as_str())
        .collect();
    assert!(!reasons.is_empty());
    assert!(
        reasons
            .iter()
            .any(|r| r.contains("circuit breaker open after 3 consecutive model failures")),
        "{reasons:?}"
    );
    // The progress lines say so too.
    assert!(
        stderr(&o).contains("circuit breaker open"),
        "{}",
        stderr(&o)
    );
}

fn assert_no_key(what: &str, text: &str) {
    assert!(!text.contains(KEY), "{what} holds the key");
    assert!(
        !text.contains("SECRET-0123"),
        "{what} holds part of the key"
    );
}

#[test]
fn an_echoing_server_never_gets_the_key_into_output_reports_or_the_cache() {
    // Before: the echoed `Authorization: Bearer <key>` was in the JSON's raw reply and
    // fallback reason, the progress lines, the report and the cache.
    let dir = std::env::temp_dir().join(format!("s2c-cli-redact-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let cache = dir.join("cache");
    let report = dir.join("report.md");
    let server = Server::start(Mode::Echo);
    let cache_s = cache.display().to_string();
    let report_s = report.display().to_string();
    let env = [("OPENAI_API_KEY", KEY), ("S2C_LLM_CACHE", cache_s.as_str())];
    let plain = format!("openai:gpt-5-mini@{}/v1", server.url());
    // A key in the URL's user-info, too (port 1: nothing listens, a transport error).
    let userinfo = format!("openai:gpt-5-mini@http://user:{KEY}@127.0.0.1:1/v1");
    for llm in [&plain, &userinfo] {
        for json in [true, false] {
            let mut args = vec![
                "design",
                "--compleib",
                "NN1",
                "--spec",
                SPEC,
                "--llm",
                llm,
                "--max-iter",
                "3",
                "--llm-timeout",
                "5",
                "--report",
                &report_s,
            ];
            if json {
                args.push("--json");
            }
            let o = s2c_env(&args, &env);
            assert!(matches!(o.status.code(), Some(0 | 3)), "{}", stderr(&o));
            assert_no_key("stdout", &stdout(&o));
            assert_no_key("stderr", &stderr(&o));
            assert_no_key("the report", &std::fs::read_to_string(&report).unwrap());
        }
        let o = s2c_env(&["spec", SPEC, "--llm", llm, "--json"], &env);
        assert_no_key("spec stdout", &stdout(&o));
        assert_no_key("spec stderr", &stderr(&o));
        if llm == &plain {
            assert!(stdout(&o).contains("Bearer [redacted]"), "{}", stdout(&o));
        }
    }
    assert!(server.hits() > 0, "the key did go to the server");
    let mut entries = 0;
    for f in std::fs::read_dir(&cache).unwrap() {
        assert_no_key(
            "a cache entry",
            &std::fs::read_to_string(f.unwrap().path()).unwrap(),
        );
        entries += 1;
    }
    assert!(entries > 0);
    let _ = std::fs::remove_dir_all(&dir);
}

/// `design --controller auto` with a model (issue 16): the model reads a structure the
/// rule-based phrases do not know ("y alone"), its quote is in the text, and the run says
/// that the model chose output feedback. One SpecInt call, not one for the structure and
/// another for the design.
#[test]
fn design_auto_takes_the_structure_from_the_model_and_says_so() {
    const TEXT: &str = "H-infinity norm below 16; the controller sees y alone";
    assert!(s2c::agent::structure::controller_request(TEXT).is_none());
    let server = Server::start(Mode::Fixed(
        r#"{"h_infinity_norm": {"target": 16, "priority": "high", "slack": 1.6},
            "controller": {"kind": "output_feedback", "quote": "the controller sees y alone"}}"#,
    ));
    let llm = format!("openai:m@{}/v1", server.url());
    let o = s2c_env(
        &[
            "design",
            "--compleib",
            "AC15",
            "--spec",
            TEXT,
            "--llm",
            &llm,
            "--json",
        ],
        &[("OPENAI_API_KEY", "k")],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("the controller sees y alone") && err.contains("read by the model fixed"),
        "{err}"
    );
    assert_eq!(json_object(&o)["controller_kind"], "output_feedback");
    assert_eq!(server.hits(), 1, "SpecInt asked once");
    // The rules alone read nothing there: state feedback.
    let o = s2c_env(
        &[
            "design",
            "--compleib",
            "AC15",
            "--spec",
            TEXT,
            "--json",
            "--max-iter",
            "1",
        ],
        &[],
    );
    assert!(
        json_object(&o).get("controller_kind").is_none(),
        "{}",
        stderr(&o)
    );
}
