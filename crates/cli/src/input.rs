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
