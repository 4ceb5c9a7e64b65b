//! The CLI's error type and its mapping to exit codes and one-line messages.
//!
//! Exit codes: 0 success; 2 bad input (arguments, input files, plants, numeric failures
//! on the given input, an output file that cannot be written); 1 failure to write to
//! stdout.

use s2c_lti::LtiError;

/// Everything a subcommand can fail with.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CliError {
    /// An error from the LTI library (bad plant, file, or a conversion that cannot be
    /// done).
    #[error("{}", lti_message(.0))]
    Lti(#[from] LtiError),
    /// Arguments that parse but do not make sense together.
    #[error("{0}")]
    Usage(String),
    /// Writing an output file failed.
    #[error("cannot write {path}: {source}")]
    WriteFile {
        /// The file.
        path: String,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// Writing to stdout failed.
    #[error("cannot write to stdout: {0}")]
    Stdout(#[source] std::io::Error),
}

impl CliError {
    /// The process exit code for this error.
    pub fn exit_code(&self) -> i32 {
        match self {
            CliError::Lti(_) | CliError::Usage(_) | CliError::WriteFile { .. } => 2,
            CliError::Stdout(_) => 1,
        }
    }
}

fn lti_message(e: &LtiError) -> String {
    match e {
        LtiError::MissingSampleTime { .. } => format!("{e} with --ts"),
        _ => e.to_string(),
    }
}

/// Prints `error: <message>` as one line on stderr.
fn print_one_line(message: &str) {
    let line: String = message
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join(" ");
    eprintln!("error: {line}");
}

/// Prints the error and exits with its code.
pub fn exit_with(e: &CliError) -> ! {
    print_one_line(&e.to_string());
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
