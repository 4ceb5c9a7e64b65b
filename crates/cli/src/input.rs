//! Loading a plant from `(<FILE> | --compleib NAME)`, shared by all subcommands.

use std::path::PathBuf;

use clap::Args;
use s2c_lti::{compleib, Plant, PlantReadOptions};

use crate::error::CliError;

/// Where the plant comes from: a JSON file or a bundled COMPleib problem.
#[derive(Debug, Clone, Args)]
#[group(required = true, multiple = false)]
pub struct PlantSource {
    /// Plant JSON file (schema of data/compleib/README.md).
    pub file: Option<PathBuf>,
    /// A bundled COMPleib problem (see `s2c plant list`).
    #[arg(long, value_name = "NAME")]
    pub compleib: Option<String>,
}

impl PlantSource {
    /// Loads the plant; `ts` is the sample time for a discrete file with
    /// `sample_time: null` (it must agree with the file's when both are given).
    pub fn load(&self, ts: Option<f64>) -> Result<Plant, CliError> {
        if let Some(t) = ts.filter(|t| !(t.is_finite() && *t > 0.0)) {
            return Err(CliError::Usage(format!(
                "--ts: the sample time must be a positive, finite number of seconds, got {t}"
            )));
        }
        let options = PlantReadOptions { sample_time: ts };
        match (&self.file, &self.compleib) {
            (Some(path), None) => Ok(Plant::from_json_path_with(path, &options)?),
            (None, Some(name)) => {
                let text = compleib::json_text(name)?;
                Ok(Plant::from_json_str_with(text, &options)?)
            }
            // clap's argument group makes exactly one of them present.
            _ => Err(CliError::Usage(
                "give exactly one of <FILE> and --compleib NAME".into(),
            )),
        }
    }
}

/// The most bytes a requirements text may have (`--spec-file`, stdin): 1 MiB, far above
/// any sentence and far below what would make SpecInt or an LLM prompt unreasonable.
pub const SPEC_MAX_BYTES: u64 = 1 << 20;

/// The requirements text of `--spec TEXT` or `--spec-file FILE` (`-` for stdin), read
/// under [`SPEC_MAX_BYTES`]; errors name the flag, the path and the limit.
pub fn spec_text(
    text: Option<&str>,
    file: Option<&std::path::Path>,
) -> Result<String, crate::error::CliError> {
    use std::io::Read;
    let usage = crate::error::CliError::Usage;
    match (text, file) {
        (Some(t), _) => Ok(t.to_string()),
        (None, Some(p)) if p.as_os_str() == "-" => {
            let mut buf = Vec::new();
            std::io::stdin()
                .take(SPEC_MAX_BYTES + 1)
                .read_to_end(&mut buf)
                .map_err(|e| usage(format!("--spec-file -: cannot read stdin: {e}")))?;
            if buf.len() as u64 > SPEC_MAX_BYTES {
                return Err(usage(format!(
                    "--spec-file -: the text on stdin is larger than the limit of {} KiB",
                    SPEC_MAX_BYTES >> 10
                )));
            }
            String::from_utf8(buf)
                .map_err(|_| usage("--spec-file -: the text on stdin is not UTF-8".into()))
        }
        (None, Some(p)) => s2c_lti::json::read_text_capped(p, SPEC_MAX_BYTES).map_err(|e| {
            usage(format!(
                "--spec-file {}: {} (limit {} KiB)",
                p.display(),
                e,
                SPEC_MAX_BYTES >> 10
            ))
        }),
        (None, None) => Err(usage(
            "no requirements: give the text, --spec-file FILE (or - for stdin), or --requirements FILE".into(),
        )),
    }
}
