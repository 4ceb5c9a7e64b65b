//! `s2c plant show | convert | list`.

use std::fmt::Write as _;
use std::path::PathBuf;

use clap::{Args, Subcommand, ValueEnum};
use s2c_lti::{compleib, Method, Plant, PlantDims, TimeDomain};
use serde::Serialize;

use crate::error::CliError;
use crate::input::PlantSource;
use crate::output;

/// Arguments of `s2c plant`.
#[derive(Debug, Args)]
pub struct PlantArgs {
    #[command(subcommand)]
    command: PlantCommand,
}

#[derive(Debug, Subcommand)]
enum PlantCommand {
    /// Dimensions, eigenvalues and open-loop stability of a plant.
    Show(ShowArgs),
    /// Convert a plant between continuous and discrete time (Tustin or ZOH).
    Convert(ConvertArgs),
    /// The bundled COMPleib problems and their dimensions.
    List(ListArgs),
}

#[derive(Debug, Args)]
struct ShowArgs {
    #[command(flatten)]
    source: PlantSource,
    /// Sample time (s) for a discrete plant file with `sample_time: null`.
    #[arg(long, value_name = "T", allow_negative_numbers = true)]
    ts: Option<f64>,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Target {
    Continuous,
    Discrete,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum MethodArg {
    Tustin,
    Zoh,
}

#[derive(Debug, Args)]
struct ConvertArgs {
    #[command(flatten)]
    source: PlantSource,
    /// Time domain to convert to.
    #[arg(long)]
    to: Target,
    /// Discretisation method.
    #[arg(long)]
    method: MethodArg,
    /// Sample time (s): required with `--to discrete`, and for reading a discrete file
    /// with `sample_time: null`.
    #[arg(long, value_name = "T", allow_negative_numbers = true)]
    ts: Option<f64>,
    /// Tustin prewarp frequency (rad/s), below π/T.
    #[arg(long, value_name = "W")]
    prewarp: Option<f64>,
    /// Write the converted plant to this file instead of stdout.
    #[arg(short = 'o', long = "output", value_name = "OUT.json")]
    output: Option<PathBuf>,
    /// With `-o`: print a one-object JSON summary instead of text.
    #[arg(long)]
    json: bool,
}

#[derive(Debug, Args)]
struct ListArgs {
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
}

/// Runs `s2c plant ...`.
pub fn run(args: PlantArgs) -> Result<(), CliError> {
    match args.command {
        PlantCommand::Show(a) => show(a),
        PlantCommand::Convert(a) => convert(a),
        PlantCommand::List(a) => list(a),
    }
}

#[derive(Serialize)]
struct ShowJson {
    name: String,
    time: &'static str,
    sample_time: Option<f64>,
    dims: PlantDims,
    eigenvalues: Vec<[f64; 2]>,
    spectral_abscissa: f64,
    spectral_radius: f64,
    stable: bool,
}

fn show(a: ShowArgs) -> Result<(), CliError> {
    let p = a.source.load(a.ts)?;
    let ev = p.poles()?;
    let abscissa = ev.iter().map(|l| l.re).fold(f64::NEG_INFINITY, f64::max);
    let radius = ev.iter().map(|l| l.norm()).fold(0.0, f64::max);
    let stable = p.is_stable()?;
    if a.json {
        return output::json(&ShowJson {
            name: p.name().to_string(),
            time: p.time().label(),
            sample_time: p.time().sample_time(),
            dims: p.dims(),
            eigenvalues: ev.iter().map(|l| [l.re, l.im]).collect(),
            spectral_abscissa: abscissa,
            spectral_radius: radius,
            stable,
        });
    }
    let d = p.dims();
    let mut s = String::new();
    let _ = writeln!(s, "plant {} ({})", p.name(), time_text(p.time()));
    if let Some(desc) = p.description() {
        let _ = writeln!(s, "  {desc}");
    }
    let _ = writeln!(
        s,
        "  dims: nx = {}, nw = {}, nu = {}, nz = {}, ny = {}",
        d.nx, d.nw, d.nu, d.nz, d.ny
    );
    let _ = writeln!(s, "  eigenvalues of A:");
    for l in &ev {
        let _ = writeln!(
            s,
            "    {:+.6} {} {:.6}j",
            l.re,
            if l.im < 0.0 { '-' } else { '+' },
            l.im.abs()
        );
    }
    let _ = writeln!(s, "  spectral abscissa (max Re): {abscissa:+.4}");
    let _ = writeln!(s, "  spectral radius (max |λ|):  {radius:.4}");
    let criterion = match p.time() {
        TimeDomain::Continuous => "max Re < 0",
        TimeDomain::Discrete { .. } => "max |λ| < 1",
    };
    let _ = writeln!(
        s,
        "  stable: {} (criterion: {criterion})",
        if stable { "yes" } else { "no" }
    );
    output::stdout(&s)
}

fn time_text(t: TimeDomain) -> String {
    match t {
        TimeDomain::Continuous => "continuous".into(),
        TimeDomain::Discrete { ts } => format!("discrete, T = {ts} s"),
    }
}

#[derive(Serialize)]
struct ConvertJson {
    output: String,
    name: String,
    time: &'static str,
    sample_time: Option<f64>,
    method: &'static str,
    prewarp: Option<f64>,
    dims: PlantDims,
}

fn convert(a: ConvertArgs) -> Result<(), CliError> {
    let method = match (a.method, a.prewarp) {
        (MethodArg::Tustin, prewarp) => Method::Tustin { prewarp },
        (MethodArg::Zoh, None) => Method::Zoh,
        (MethodArg::Zoh, Some(_)) => {
            return Err(CliError::Usage(
                "--prewarp applies to --method tustin only".into(),
            ))
        }
    };
    if a.json && a.output.is_none() {
        return Err(CliError::Usage(
            "--json needs -o: without it the converted plant itself is the JSON output".into(),
        ));
    }
    if let Some(path) = &a.output {
        output::check_file("--output", path)?;
    }
    let p = a.source.load(a.ts)?;
    let converted: Plant = match (a.to, p.time()) {
        (Target::Discrete, TimeDomain::Continuous) => {
            let ts =
                a.ts.ok_or_else(|| CliError::Usage("--to discrete needs --ts T".into()))?;
            p.c2d(method, ts)?
        }
        (Target::Continuous, TimeDomain::Discrete { .. }) => p.d2c(method)?,
        (Target::Discrete, TimeDomain::Discrete { .. }) => {
            return Err(CliError::Usage(format!(
                "plant {} is already discrete-time",
                p.name()
            )))
        }
        (Target::Continuous, TimeDomain::Continuous) => {
            return Err(CliError::Usage(format!(
                "plant {} is already continuous-time",
                p.name()
            )))
        }
    };
    let text = converted.to_json_string();
    let Some(path) = a.output else {
        return output::stdout(&text);
    };
    output::file(&path, &text)?;
    let method_name = match a.method {
        MethodArg::Tustin => "tustin",
        MethodArg::Zoh => "zoh",
    };
    if a.json {
        return output::json(&ConvertJson {
            output: path.display().to_string(),
            name: converted.name().to_string(),
            time: converted.time().label(),
            sample_time: converted.time().sample_time(),
            method: method_name,
            prewarp: a.prewarp,
            dims: converted.dims(),
        });
    }
    output::stdout(&format!(
        "wrote {} ({}, {}, by {method_name})\n",
        path.display(),
        converted.name(),
        time_text(converted.time())
    ))
}

#[derive(Serialize)]
struct ListEntry {
    name: &'static str,
    time: &'static str,
    sample_time: Option<f64>,
    dims: PlantDims,
}

#[derive(Serialize)]
struct ListJson {
    plants: Vec<ListEntry>,
}

fn list(a: ListArgs) -> Result<(), CliError> {
    let mut entries = Vec::new();
    for &name in compleib::names() {
        let p = compleib::plant(name)?;
        entries.push(ListEntry {
            name,
            time: p.time().label(),
            sample_time: p.time().sample_time(),
            dims: p.dims(),
        });
    }
    if a.json {
        return output::json(&ListJson { plants: entries });
    }
    let mut s = String::from("name     nx  nw  nu  nz  ny  time\n");
    for e in &entries {
        let d = e.dims;
        let time = match e.sample_time {
            Some(ts) => format!("{} (T = {ts} s)", e.time),
            None => e.time.to_string(),
        };
        let _ = writeln!(
            s,
            "{:<8} {:>2}  {:>2}  {:>2}  {:>2}  {:>2}  {time}",
            e.name, d.nx, d.nw, d.nu, d.nz, d.ny
        );
    }
    output::stdout(&s)
}
