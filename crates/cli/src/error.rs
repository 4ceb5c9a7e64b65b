//! The CLI's error type and its mapping to exit codes and one-line messages.
//!
//! Exit codes (the table of README.md, "Exit codes", the same for every subcommand):
//! 0 success; 1 no result (a synthesis or design loop that ran and returned no design,
//! an unstabilisable plant, a verification that could not be computed, a stdout that
//! cannot be written; the report, where there is one, is printed first); 2 usage or input
//! (arguments, option values, input files, plants, an output path that cannot be
//! written, a problem too large for the LMI path, numeric failures on the given input);
//! 3 a best-effort design (`s2c design`).

use s2c_lmi::{LmiError, SolveStatus};
use s2c_lti::LtiError;
use s2c_verify::VerifyError;

/// Everything a subcommand can fail with.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CliError {
    /// An error from the LTI library (bad plant, file, or a conversion that cannot be
    /// done).
    #[error("{}", lti_message(.0))]
    Lti(#[from] LtiError),
    /// An error from the LMI library: an option out of range (named), or problem data
    /// the solver refuses.
    #[error("{}", lmi_message(.0))]
    Lmi(#[from] LmiError),
    /// An error from the verification library: an option out of range (named), or a
    /// numerical failure on the given system.
    #[error("{0}")]
    Verify(#[from] VerifyError),
    /// A gain file (`--gain K.json`) that cannot be read or does not fit the plant; the
    /// message names the field.
    #[error("gain file {path}: {message}")]
    Gain {
        /// The file.
        path: String,
        /// What is wrong, naming the field.
        message: String,
    },
    /// A design was found but its verification report could not be computed; the
    /// synthesis report (with the error in place of the verification) is already on stdout.
    #[error("verification failed: {0}")]
    VerificationFailed(String),
    /// The synthesis ran but returned no design; the report is already on stdout.
    #[error("no design: the solver ended with status {status}")]
    NoDesign {
        /// The solver's final status.
        status: SolveStatus,
    },
    /// Arguments that parse but do not make sense together.
    #[error("{0}")]
    Usage(String),
    /// An output path that cannot be written, refused before any work is done (the
    /// message names the flag).
    #[error("{flag} {path}: {reason}")]
    OutputPath {
        /// The flag that gave the path (`--report`, `--plots`).
        flag: &'static str,
        /// The path.
        path: String,
        /// What is wrong with it.
        reason: String,
    },
    /// Writing an output file failed.
    #[error("cannot write {path}: {source}")]
    WriteFile {
        /// The file.
        path: String,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// An error of the design loop (bad requirements text, a plant without a Tustin
    /// image, ...).
    #[error("{0}")]
    Design(#[from] s2c::DesignError),
    /// An error of the experiment (an unknown problem, method or reading, ...).
    #[error("{0}")]
    Experiment(#[from] s2c::experiment::ExperimentError),
    /// The requirements could not be read.
    #[error("{0}")]
    Agent(#[from] s2c::agent::AgentError),
    /// The design loop delivered a best-effort design (report already printed).
    #[error("best effort: {0}")]
    BestEffort(String),
    /// The design loop found no stabilising design (report already printed).
    #[error("design failed: {0}")]
    DesignFailed(String),
    /// Writing to stdout failed.
    #[error("cannot write to stdout: {0}")]
    Stdout(#[source] std::io::Error),
}

impl CliError {
    /// The process exit code for this error.
    pub fn exit_code(&self) -> i32 {
        match self {
            CliError::Lti(_)
            | CliError::Lmi(_)
            | CliError::Verify(_)
            | CliError::Gain { .. }
            | CliError::Usage(_)
            | CliError::Design(_)
            | CliError::Experiment(_)
            | CliError::Agent(_)
            | CliError::OutputPath { .. }
            | CliError::WriteFile { .. } => 2,
            CliError::BestEffort(_) => 3,
            CliError::DesignFailed(_) => 1,
            CliError::NoDesign { .. } | CliError::VerificationFailed(_) | CliError::Stdout(_) => 1,
        }
    }
}

fn lti_message(e: &LtiError) -> String {
    match e {
        LtiError::MissingSampleTime { .. } => format!("{e} with --ts"),
        _ => e.to_string(),
    }
}

/// The library names options by their field (`settling_time`); add the flag that sets it.
fn lmi_message(e: &LmiError) -> String {
    let flag = match e {
        LmiError::InvalidOption { option, .. } => match *option {
            "settling_time" => Some("--settling-time"),
            "decay_rate" => Some("--decay-rate"),
            "gamma_min" => Some("--gamma-min"),
            "gamma_max" => Some("--gamma-max"),
            "x_min_eig" => Some("--x-min-eig"),
            _ => None,
        },
        _ => None,
    };
    match flag {
        Some(flag) => format!("{e} (set by {flag})"),
        None => e.to_string(),
    }
}

/// The most characters of one error line: messages that quote the input (a requirement
/// clause, a JSON excerpt) are cut there, so a 120 KB input cannot make a 300 KB line.
pub const MAX_ERROR_CHARS: usize = 400;

/// Prints `error: <message>` as one line on stderr, at most [`MAX_ERROR_CHARS`] characters
/// of it, with the number of characters left out.
fn print_one_line(message: &str) {
    let line: String = message
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join(" ");
    let n = line.chars().count();
    let line = if n > MAX_ERROR_CHARS {
        let head: String = line.chars().take(MAX_ERROR_CHARS).collect();
        format!("{head}… ({} more characters)", n - MAX_ERROR_CHARS)
    } else {
        line
    };
    crate::output::stderr_line(&format!("error: {line}"));
}

/// Prints the error and exits with its code.
pub fn exit_with(e: &CliError) -> ! {
    // A best-effort design is a result, not an error: the report says what is missed.
    if let CliError::BestEffort(reason) = e {
        crate::output::stderr_line(&format!("note: best effort (exit code 3): {reason}"));
    } else {
        print_one_line(&e.to_string());
    }
    std::process::exit(e.exit_code());
}

/// Handles a clap parse failure: help and version go to stdout with code 0; every other
/// failure becomes one `error:` line on stderr with code 2.
pub fn exit_on_clap_error(e: clap::Error) -> ! {
    use clap::error::ErrorKind;
    match e.kind() {
        ErrorKind::DisplayHelp | ErrorKind::DisplayVersion => {
            let _ = e.print();
            std::process::exit(0);
        }
        ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
            print_one_line("a subcommand is missing; try `s2c --help`");
            std::process::exit(2);
        }
        _ => {
            // clap's message is "error: ..." plus possibly indented detail lines, then a
            // blank line, usage and a hint: keep the part before the blank line.
            let rendered = e.render().to_string();
            let head: Vec<&str> = rendered
                .trim_start()
                .lines()
                .take_while(|l| !l.trim().is_empty())
                .map(str::trim)
                .collect();
            let joined = head.join(" ");
            let msg = joined.trim_start_matches("error:").trim();
            let msg = if msg.is_empty() {
                "invalid arguments"
            } else {
                msg
            };
            print_one_line(&format!("{msg} (try --help)"));
            std::process::exit(2);
        }
    }
}
