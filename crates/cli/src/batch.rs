//! `s2c batch`: many designs from one JSONL file, shardable by an existing cluster
//! scheduler (docs/scale-out.md).
//!
//! ```text
//! s2c batch JOBS.jsonl --out RESULTS.jsonl [--shard I/N] [--jobs K]
//! ```
//!
//! Each non-empty input line is one job, a JSON object:
//!
//! ```text
//! {"id": "nn1-a", "command": "design" | "synth",            (default "design")
//!  "compleib": "NN1" | "plant": "path/to/plant.json",
//!  "spec": "requirement text" | "requirements": {...},       (design)
//!  "options": {"max_iter": 5, "decay_rate": 0.3, "output_feedback": true, ...}}
//! ```
//!
//! `options` are the subcommand's own flags (`max_iter` → `--max-iter 5`; `true` gives the
//! bare flag, `false` leaves it out), so a job means exactly what the command line means.
//! Each job runs as a child process of this binary with `--json`, which isolates a job
//! that aborts (an allocation failure, say) from the rest of the batch. Each output line is
//! self-contained:
//!
//! ```text
//! {"id", "index", "command", "exit_code", "ok", "result": <the subcommand's --json>,
//!  "error": <its error line>, "seconds"}
//! ```
//!
//! `index` is the job's 0-based position among the non-empty lines; `--shard I/N` takes
//! the jobs with index ≡ I (mod N). A line that is not a job (bad JSON, a missing plant,
//! a duplicate id) gets an error result naming the line and never stops the batch.
//! Results are appended one whole line per `write` to a file opened for appending, and
//! a rerun skips the ids already in `--out` (a torn last line, from a kill mid-write, is
//! cut off first), so a killed shard resumes without losing or duplicating work. The
//! exit code is 0 when every job of the shard has a line, whatever its outcome.
//!
//! # References
//! - docs/scale-out.md of this project (Slurm array jobs, Kubernetes Indexed Jobs).

use std::collections::HashSet;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Mutex;
use std::time::Instant;

use clap::Args;
use serde_json::{json, Map, Value};

use crate::error::CliError;
use crate::output;

/// Arguments of `s2c batch`.
#[derive(Debug, Args)]
pub struct BatchArgs {
    /// The jobs, one JSON object per line.
    #[arg(value_name = "JOBS.jsonl")]
    jobs_file: PathBuf,
    /// The results, one JSON object per line, appended (a rerun skips ids already there).
    #[arg(long, value_name = "RESULTS.jsonl")]
    out: PathBuf,
    /// Run only the jobs whose index ≡ I (mod N), for a scheduler's array task I of N.
    #[arg(long, value_name = "I/N")]
    shard: Option<String>,
    /// Jobs run at once on this machine (default 1).
    #[arg(long = "jobs", value_name = "K", default_value_t = 1)]
    jobs_at_once: usize,
}

/// `I/N` with `I < N`, `N ≥ 1`.
fn shard(s: &str) -> Result<(usize, usize), CliError> {
    let bad = || CliError::Usage(format!("--shard: expected I/N with 0 <= I < N, got {s:?}"));
    let (i, n) = s.split_once('/').ok_or_else(bad)?;
    let (i, n): (usize, usize) = (
        i.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if n == 0 || i >= n {
        return Err(bad());
    }
    Ok((i, n))
}

/// One job, ready to run, or the reason it cannot be.
struct Job {
    index: usize,
    line: usize,
    id: String,
    command: String,
    argv: std::result::Result<Vec<String>, String>,
    /// A requirements file written for the job (removed after it ran).
    temp: Option<PathBuf>,
}

fn flag(key: &str) -> String {
    format!("--{}", key.replace('_', "-"))
}

/// The command line of a job object (module docs).
fn argv_of(
    obj: &Map<String, Value>,
    command: &str,
    temp: &Path,
) -> std::result::Result<(Vec<String>, bool), String> {
    let mut argv = vec![command.to_string()];
    let mut wrote_temp = false;
    match (obj.get("compleib"), obj.get("plant")) {
        (Some(Value::String(n)), None) => argv.extend(["--compleib".into(), n.clone()]),
        (None, Some(Value::String(p))) => argv.push(p.clone()),
        (Some(_), Some(_)) => return Err("give either \"compleib\" or \"plant\", not both".into()),
        (None, None) => return Err("has no \"compleib\" name or \"plant\" file".into()),
        _ => return Err("\"compleib\" and \"plant\" must be strings".into()),
    }
    if command == "design" {
        match (obj.get("spec"), obj.get("requirements")) {
            (Some(Value::String(t)), None) => argv.extend(["--spec".into(), t.clone()]),
            (None, Some(r @ Value::Object(_))) => {
                std::fs::write(temp, r.to_string())
                    .map_err(|e| format!("cannot write its requirements file: {e}"))?;
                wrote_temp = true;
                argv.extend(["--requirements".into(), temp.display().to_string()]);
            }
            (Some(_), Some(_)) => {
                return Err("give either \"spec\" or \"requirements\", not both".into())
            }
            (None, None) => {
                return Err(
                    "a design job needs \"spec\" (text) or \"requirements\" (an object)".into(),
                )
            }
            _ => return Err("\"spec\" must be a string and \"requirements\" an object".into()),
        }
    }
    if let Some(opts) = obj.get("options") {
        let Value::Object(opts) = opts else {
            return Err("\"options\" must be an object".into());
        };
        for (k, v) in opts {
            if k == "json" {
                continue;
            }
            match v {
                Value::Bool(true) => argv.push(flag(k)),
                Value::Bool(false) | Value::Null => {}
                Value::Number(n) => argv.extend([flag(k), n.to_string()]),
                Value::String(s) => argv.extend([flag(k), s.clone()]),
                _ => return Err(format!("option {k:?} must be a number, string or boolean")),
            }
        }
    }
    argv.push("--json".into());
    Ok((argv, wrote_temp))
}

fn parse_jobs(text: &str, temp_dir: &Path) -> Vec<Job> {
    let mut out = Vec::new();
    let mut seen = HashSet::new();
    for (n, raw) in text.lines().enumerate() {
        let line = n + 1;
        if raw.trim().is_empty() {
            continue;
        }
        let index = out.len();
        let mut job = Job {
            index,
            line,
            id: format!("line-{line}"),
            command: "design".into(),
            argv: Err(String::new()),
            temp: None,
        };
        job.argv = match serde_json::from_str::<Value>(raw) {
            Err(e) => Err(format!("line {line}: not valid JSON: {e}")),
            Ok(Value::Object(obj)) => {
                if let Some(id) = obj.get("id") {
                    job.id = match id {
                        Value::String(s) => s.clone(),
                        other => other.to_string(),
                    };
                }
                match obj.get("command").map(Value::as_str) {
                    None => {}
                    Some(Some(c @ ("design" | "synth"))) => job.command = c.to_string(),
                    Some(_) => {
                        job.argv = Err(format!(
                            "line {line}: \"command\" must be \"design\" or \"synth\""
                        ));
                        out.push(job);
                        continue;
                    }
                }
                if !seen.insert(job.id.clone()) {
                    // The result keeps its own id, so the first job's line stays the one
                    // a rerun finds under the given id.
                    let dup = std::mem::replace(&mut job.id, format!("line-{line}"));
                    Err(format!("line {line}: duplicate id {dup:?}"))
                } else {
                    let temp =
                        temp_dir.join(format!("s2c-batch-{}-{index}.json", std::process::id()));
                    match argv_of(&obj, &job.command, &temp) {
                        Ok((argv, wrote)) => {
                            job.temp = wrote.then_some(temp);
                            Ok(argv)
                        }
                        Err(e) => Err(format!("line {line}: {e}")),
                    }
                }
            }
            Ok(_) => Err(format!("line {line}: a job must be a JSON object")),
        };
        out.push(job);
    }
    out
}

/// The ids already in the results file; a torn last line is cut off first.
fn done_ids(path: &Path) -> Result<HashSet<String>, CliError> {
    let io = |e: std::io::Error| CliError::OutputPath {
        flag: "--out",
        path: path.display().to_string(),
        reason: e.to_string(),
    };
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(HashSet::new()),
        Err(e) => return Err(io(e)),
    };
    let keep = match text.rfind('\n') {
        Some(i) => i + 1,
        None => 0,
    };
    if keep < text.len() {
        let f = std::fs::OpenOptions::new()
            .write(true)
            .open(path)
            .map_err(io)?;
        f.set_len(keep as u64).map_err(io)?;
    }
    Ok(text[..keep]
        .lines()
        .filter_map(|l| serde_json::from_str::<Value>(l).ok())
        .filter_map(|v| v.get("id").and_then(Value::as_str).map(str::to_string))
        .collect())
}

fn run_job(exe: &Path, job: &Job) -> Value {
    let t = Instant::now();
    let base = |exit: Option<i32>, result: Value, error: Value| {
        json!({
            "id": job.id,
            "index": job.index,
            "command": job.command,
            "exit_code": exit,
            "ok": matches!(exit, Some(0) | Some(3)),
            "result": result,
            "error": error,
            "seconds": t.elapsed().as_secs_f64(),
        })
    };
    let argv = match &job.argv {
        Ok(a) => a,
        Err(e) => return base(None, Value::Null, Value::String(e.clone())),
    };
    let out = Command::new(exe).args(argv).output();
    if let Some(p) = &job.temp {
        let _ = std::fs::remove_file(p);
    }
    match out {
        Err(e) => base(
            None,
            Value::Null,
            Value::String(format!("cannot start {}: {e}", exe.display())),
        ),
        Ok(o) => {
            let result = serde_json::from_slice::<Value>(&o.stdout).unwrap_or(Value::Null);
            let stderr = String::from_utf8_lossy(&o.stderr);
            let error = stderr
                .lines()
                .rev()
                .find(|l| l.starts_with("error:") || l.starts_with("note:"))
                .map_or(Value::Null, |l| Value::String(l.to_string()));
            base(o.status.code(), result, error)
        }
    }
}

/// Runs `s2c batch`.
pub fn run(a: BatchArgs) -> Result<(), CliError> {
    let (si, sn) = match &a.shard {
        Some(s) => shard(s)?,
        None => (0, 1),
    };
    if a.jobs_at_once == 0 || a.jobs_at_once > 256 {
        return Err(CliError::Usage(format!(
            "--jobs must be between 1 and 256, got {}",
            a.jobs_at_once
        )));
    }
    let text = std::fs::read_to_string(&a.jobs_file).map_err(|e| {
        CliError::Usage(format!(
            "cannot read the jobs file {}: {e}",
            a.jobs_file.display()
        ))
    })?;
    let temp_dir = std::env::temp_dir();
    let jobs = parse_jobs(&text, &temp_dir);
    let done = done_ids(&a.out)?;
    let todo: Vec<&Job> = jobs
        .iter()
        .filter(|j| j.index % sn == si && !done.contains(&j.id))
        .collect();
    let io = |e: std::io::Error| CliError::OutputPath {
        flag: "--out",
        path: a.out.display().to_string(),
        reason: e.to_string(),
    };
    let file = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&a.out)
        .map_err(io)?;
    let file = Mutex::new(file);
    let exe = std::env::current_exe()
        .map_err(|e| CliError::Usage(format!("cannot find this binary: {e}")))?;
    let failures = Mutex::new(Vec::new());
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(a.jobs_at_once)
        .build()
        .map_err(|e| CliError::Usage(format!("--jobs: {e}")))?;
    pool.install(|| {
        use rayon::prelude::*;
        todo.par_iter().for_each(|job| {
            let v = run_job(&exe, job);
            let mut line = v.to_string();
            line.push('\n');
            // One write of the whole line on an O_APPEND file: lines never interleave.
            let res = file.lock().map(|mut f| f.write_all(line.as_bytes()));
            if !matches!(res, Ok(Ok(()))) {
                failures.lock().map(|mut f| f.push(job.id.clone())).ok();
            }
            output::stderr_line(&format!(
                "{} (line {}): exit {}",
                job.id, job.line, v["exit_code"]
            ));
        });
    });
    let failures = failures.into_inner().unwrap_or_default();
    if failures.is_empty() {
        output::stderr_line(&format!(
            "batch: {} job(s) run, {} already done, shard {si}/{sn} of {} job(s)",
            todo.len(),
            jobs.iter().filter(|j| j.index % sn == si).count() - todo.len(),
            jobs.len()
        ));
        Ok(())
    } else {
        Err(CliError::OutputPath {
            flag: "--out",
            path: a.out.display().to_string(),
            reason: format!("could not write the results of {}", failures.join(", ")),
        })
    }
}
