//! A tiny HTTP/1.1 server on 127.0.0.1 (port 0) for the backend tests: it speaks just
//! enough HTTP to answer one request per connection (`Connection: close`), records
//! what it received, counts requests, and stops when dropped. Every wait in it is
//! bounded, so a test can never hang on it.
#![allow(dead_code)]

use std::io::{Read, Write};
use std::net::{TcpListener, TcpStream};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// The paper's NN1 sentence (s2c-paper.tex, Appendix "NN1 Showcase", "Natural Language
/// Requirements"), with the LaTeX `$\alpha \geq 0.25$` written as Unicode.
pub const NN1: &str =
    "Design a robust H-infinity controller for the NN1 system with the following \
requirements: Minimize overshoot (target less than 10%, high priority); Fast settling time \
(target 16 seconds with 2s tolerance); Good disturbance rejection (H-infinity norm less than \
20); Ensure adequate stability margins with decay rate α ≥ 0.25.";

/// The paper's GPT-5 SpecInt output for NN1, verbatim (same appendix, "SpecIntAgent
/// Output").
pub const NN1_PAPER_REPLY: &str = r#"{
  "settling_time": {"target": 16.0, "priority": "medium", "slack": 2.0},
  "overshoot": {"target": 0.1, "priority": "high", "slack": 0.05},
  "h_infinity_norm": {"target": 20.0, "priority": "high", "slack": 2.0},
  "decay_rate": {"target": 0.25, "priority": "medium"}
}"#;

/// COMPleib NN1's summary (data/compleib/NN1.json dimensions; open-loop pole +3.606 per the
/// paper's Figure "Pole migration for NN1").
pub fn nn1_plant() -> s2c_agent::PlantSummary {
    s2c_agent::PlantSummary {
        name: "NN1".into(),
        nx: 3,
        nu: 1,
        nw: 3,
        nz: 3,
        discrete_ts: None,
        open_loop_stable: false,
        spectral_abscissa: 3.606,
    }
}

/// Longest lifetime of a server, whatever the test does.
const MAX_LIFETIME: Duration = Duration::from_secs(60);

/// What the server received.
#[derive(Debug, Clone)]
pub struct Received {
    pub method: String,
    pub path: String,
    pub headers: Vec<(String, String)>,
    pub body: String,
}

impl Received {
    pub fn header(&self, name: &str) -> Option<&str> {
        self.headers
            .iter()
            .find(|(k, _)| k.eq_ignore_ascii_case(name))
            .map(|(_, v)| v.as_str())
    }
    pub fn json(&self) -> serde_json::Value {
        serde_json::from_str(&self.body).expect("request body is JSON")
    }
}

/// What the server answers.
#[derive(Debug, Clone)]
pub enum Reply {
    /// Status, extra headers, body.
    Http(u16, Vec<(String, String)>, Vec<u8>),
    /// A body without Content-Length, delimited by closing the connection.
    Undeclared(u16, Vec<u8>),
    /// Read the request, then say nothing for this long (or until the server stops).
    Hang(Duration),
    /// Status and a declared body of `len` bytes sent one byte per `every` (a
    /// slow-trickle body), until done or the client goes away.
    Trickle(u16, usize, Duration),
    /// The request echoed back as the model's text: method, path, every header (the
    /// `Authorization` one included) and the body, in an OpenAI reply with this status.
    Echo(u16),
}

impl Reply {
    pub fn json(status: u16, v: &serde_json::Value) -> Self {
        Reply::Http(status, Vec::new(), v.to_string().into_bytes())
    }
    pub fn status(status: u16, body: &str) -> Self {
        Reply::Http(status, Vec::new(), body.as_bytes().to_vec())
    }
    pub fn with_header(self, k: &str, v: &str) -> Self {
        match self {
            Reply::Http(s, mut h, b) => {
                h.push((k.to_string(), v.to_string()));
                Reply::Http(s, h, b)
            }
            other => other,
        }
    }
}

type Script = dyn Fn(usize, &Received) -> Reply + Send + Sync;

pub struct TestServer {
    port: u16,
    stop: Arc<AtomicBool>,
    hits: Arc<AtomicUsize>,
    received: Arc<Mutex<Vec<Received>>>,
    accept: Option<JoinHandle<()>>,
}

impl TestServer {
    /// Starts a server answering request number `k` (from 0) with `script(k, request)`.
    pub fn start(script: impl Fn(usize, &Received) -> Reply + Send + Sync + 'static) -> Self {
        let listener = TcpListener::bind("127.0.0.1:0").expect("bind 127.0.0.1:0");
        let port = listener.local_addr().unwrap().port();
        listener.set_nonblocking(true).unwrap();
        let stop = Arc::new(AtomicBool::new(false));
        let hits = Arc::new(AtomicUsize::new(0));
        let received = Arc::new(Mutex::new(Vec::new()));
        let script: Arc<Script> = Arc::new(script);
        let (s2, h2, r2) = (stop.clone(), hits.clone(), received.clone());
        let accept = std::thread::spawn(move || {
            let born = Instant::now();
            while !s2.load(Ordering::SeqCst) && born.elapsed() < MAX_LIFETIME {
                match listener.accept() {
                    Ok((stream, _)) => {
                        let (s3, h3, r3, sc) = (s2.clone(), h2.clone(), r2.clone(), script.clone());
                        std::thread::spawn(move || serve(stream, &s3, &h3, &r3, &*sc));
                    }
                    Err(_) => std::thread::sleep(Duration::from_millis(2)),
                }
            }
        });
        Self {
            port,
            stop,
            hits,
            received,
            accept: Some(accept),
        }
    }

    /// `http://127.0.0.1:PORT`.
    pub fn url(&self) -> String {
        format!("http://127.0.0.1:{}", self.port)
    }

    /// Requests received so far.
    pub fn hits(&self) -> usize {
        self.hits.load(Ordering::SeqCst)
    }

    pub fn received(&self) -> Vec<Received> {
        self.received.lock().unwrap().clone()
    }
}

impl Drop for TestServer {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::SeqCst);
        if let Some(h) = self.accept.take() {
            let _ = h.join();
        }
    }
}

fn read_request(stream: &mut TcpStream) -> Option<Received> {
    stream.set_read_timeout(Some(Duration::from_secs(5))).ok()?;
    let mut buf = Vec::new();
    let mut chunk = [0u8; 4096];
    let head_end = loop {
        let n = stream.read(&mut chunk).ok()?;
        if n == 0 {
            return None;
        }
        buf.extend_from_slice(&chunk[..n]);
        if let Some(p) = buf.windows(4).position(|w| w == b"\r\n\r\n") {
            break p + 4;
        }
        if buf.len() > 1 << 20 {
            return None;
        }
    };
    let head = String::from_utf8_lossy(&buf[..head_end]).to_string();
    let mut lines = head.split("\r\n");
    let mut first = lines.next()?.split(' ');
    let method = first.next()?.to_string();
    let path = first.next()?.to_string();
    let headers: Vec<(String, String)> = lines
        .filter_map(|l| l.split_once(':'))
        .map(|(k, v)| (k.trim().to_string(), v.trim().to_string()))
        .collect();
    let len: usize = headers
        .iter()
        .find(|(k, _)| k.eq_ignore_ascii_case("content-length"))
        .and_then(|(_, v)| v.parse().ok())
        .unwrap_or(0);
    let mut body = buf[head_end..].to_vec();
    while body.len() < len {
        let n = stream.read(&mut chunk).ok()?;
        if n == 0 {
            break;
        }
        body.extend_from_slice(&chunk[..n]);
    }
    Some(Received {
        method,
        path,
        headers,
        body: String::from_utf8_lossy(&body).to_string(),
    })
}

fn reason(status: u16) -> &'static str {
    match status {
        200 => "OK",
        400 => "Bad Request",
        401 => "Unauthorized",
        429 => "Too Many Requests",
        500 => "Internal Server Error",
        503 => "Service Unavailable",
        _ => "Status",
    }
}

fn serve(
    mut stream: TcpStream,
    stop: &AtomicBool,
    hits: &AtomicUsize,
    received: &Mutex<Vec<Received>>,
    script: &Script,
) {
    let _ = stream.set_nonblocking(false);
    let Some(req) = read_request(&mut stream) else {
        return;
    };
    let k = hits.fetch_add(1, Ordering::SeqCst);
    received.lock().unwrap().push(req.clone());
    let _ = stream.set_write_timeout(Some(Duration::from_secs(5)));
    match script(k, &req) {
        Reply::Hang(d) => {
            let t = Instant::now();
            while t.elapsed() < d && !stop.load(Ordering::SeqCst) {
                std::thread::sleep(Duration::from_millis(5));
            }
        }
        Reply::Http(status, headers, body) => {
            let mut head = format!(
                "HTTP/1.1 {status} {}\r\nContent-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n",
                reason(status),
                body.len()
            );
            for (k, v) in headers {
                head.push_str(&format!("{k}: {v}\r\n"));
            }
            head.push_str("\r\n");
            let _ = stream.write_all(head.as_bytes());
            let _ = stream.write_all(&body);
        }
        Reply::Trickle(status, len, every) => {
            let head = format!(
                "HTTP/1.1 {status} {}\r\nContent-Type: application/json\r\nContent-Length: {len}\r\nConnection: close\r\n\r\n",
                reason(status)
            );
            let _ = stream.write_all(head.as_bytes());
            for _ in 0..len {
                if stop.load(Ordering::SeqCst) || stream.write_all(b" ").is_err() {
                    break;
                }
                let _ = stream.flush();
                std::thread::sleep(every);
            }
        }
        Reply::Echo(status) => {
            let mut dump = format!("{} {}\n", req.method, req.path);
            for (k, v) in &req.headers {
                dump.push_str(&format!("{k}: {v}\n"));
            }
            dump.push_str(&req.body);
            let body = openai_reply("echo", &dump, 1, 1).to_string();
            let head = format!(
                "HTTP/1.1 {status} {}\r\nContent-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n\r\n",
                reason(status),
                body.len()
            );
            let _ = stream.write_all(head.as_bytes());
            let _ = stream.write_all(body.as_bytes());
        }
        Reply::Undeclared(status, body) => {
            let head = format!(
                "HTTP/1.1 {status} {}\r\nContent-Type: application/json\r\nConnection: close\r\n\r\n",
                reason(status)
            );
            let _ = stream.write_all(head.as_bytes());
            let _ = stream.write_all(&body);
        }
    }
    let _ = stream.flush();
    let _ = stream.shutdown(std::net::Shutdown::Both);
}

/// An OpenAI chat-completion response (documented shape, with `usage`).
pub fn openai_reply(
    model: &str,
    content: &str,
    prompt_tokens: u64,
    completion_tokens: u64,
) -> serde_json::Value {
    serde_json::json!({
        "id": "chatcmpl-test",
        "object": "chat.completion",
        "created": 1_700_000_000u64,
        "model": model,
        "choices": [{
            "index": 0,
            "message": {"role": "assistant", "content": content, "refusal": null},
            "logprobs": null,
            "finish_reason": "stop"
        }],
        "usage": {
            "prompt_tokens": prompt_tokens,
            "completion_tokens": completion_tokens,
            "total_tokens": prompt_tokens + completion_tokens
        }
    })
}

/// An Anthropic Messages response (documented shape, with `usage`).
pub fn anthropic_reply(
    model: &str,
    text: &str,
    input_tokens: u64,
    output_tokens: u64,
) -> serde_json::Value {
    serde_json::json!({
        "id": "msg_test",
        "type": "message",
        "role": "assistant",
        "model": model,
        "content": [{"type": "text", "text": text}],
        "stop_reason": "end_turn",
        "stop_sequence": null,
        "usage": {"input_tokens": input_tokens, "output_tokens": output_tokens}
    })
}

/// A fresh empty directory under the system temp dir.
pub fn temp_dir(tag: &str) -> std::path::PathBuf {
    static N: AtomicUsize = AtomicUsize::new(0);
    let d = std::env::temp_dir().join(format!(
        "s2c-agent-{tag}-{}-{}",
        std::process::id(),
        N.fetch_add(1, Ordering::SeqCst)
    ));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}
