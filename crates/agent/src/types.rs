//! Plain data shared by the agents and the backends: provenance, usage, the plant
//! summary given to a model, the agents' outputs and the chat messages.
//!
//! Usage adds up componentwise, so a run's total is the sum of its calls:
//!
//! ```text
//!   U_run = Σ_calls U_call,   U = (calls, cache_hits, prompt_tokens, completion_tokens, latency_s)
//! ```
//!
//! # References
//! - S2C paper (`s2c-paper.tex`), §"Experimental Setup" and Appendix "Reproducibility"
//!   (LLM call counts logged per run; missing caching named as a cost problem).

use std::fmt;
use std::ops::{Add, AddAssign};
use std::str::FromStr;

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::error::AgentError;

/// Who produced an interpretation or a proposal.
///
/// Displays and serialises as its stable text: `rule-based`, `given` or `llm:<model>`
/// (a JSON string, e.g. `"llm:gpt-5-mini"`); [`FromStr`] and deserialisation read the
/// same text back, so every value round-trips. New variants may be added (the enum is
/// `#[non_exhaustive]`); [`Provenance::model`] reads the model without a `match`.
///
/// ```
/// use s2c_agent::Provenance;
/// let p: Provenance = "llm:gpt-5-mini".parse().unwrap();
/// assert_eq!(p, Provenance::Llm { model: "gpt-5-mini".into() });
/// assert_eq!(p.model(), Some("gpt-5-mini"));
/// assert_eq!(Provenance::RuleBased.to_string(), "rule-based");
/// assert_eq!(serde_json::to_string(&p).unwrap(), r#""llm:gpt-5-mini""#);
/// let back: Provenance = serde_json::from_str(r#""given""#).unwrap();
/// assert_eq!(back, Provenance::Given);
/// ```
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Provenance {
    /// The deterministic agents of this crate (the [`crate::RuleBasedInterpreter`] and the
    /// [`crate::HeuristicAdvisor`]).
    RuleBased,
    /// Given directly by the caller (requirements passed as data, not read from text); no
    /// agent of this crate returns it, it is there for reports.
    Given,
    /// A deterministic search over the design targets that solves LMIs to decide
    /// (`s2c_design::SearchAdvisor`).
    Search,
    /// A language model.
    Llm {
        /// The model name as the backend reports it.
        model: String,
    },
}

impl Provenance {
    /// The model's name, for [`Provenance::Llm`].
    pub fn model(&self) -> Option<&str> {
        match self {
            Provenance::Llm { model } => Some(model),
            Provenance::RuleBased | Provenance::Given | Provenance::Search => None,
        }
    }

    /// True when a language model produced it.
    pub fn is_llm(&self) -> bool {
        self.model().is_some()
    }
}

impl fmt::Display for Provenance {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Provenance::RuleBased => f.write_str("rule-based"),
            Provenance::Given => f.write_str("given"),
            Provenance::Search => f.write_str("search"),
            Provenance::Llm { model } => write!(f, "llm:{model}"),
        }
    }
}

/// The inverse of `Display`: `rule-based`, `given`, `search`, or `llm:` followed by the model name
/// verbatim (everything after the first `:`, possibly empty, so that every
/// [`Provenance`] round-trips).
impl FromStr for Provenance {
    type Err = AgentError;
    fn from_str(s: &str) -> Result<Self, AgentError> {
        match s {
            "rule-based" => Ok(Provenance::RuleBased),
            "given" => Ok(Provenance::Given),
            "search" => Ok(Provenance::Search),
            _ => match s.strip_prefix("llm:") {
                Some(model) => Ok(Provenance::Llm {
                    model: model.to_string(),
                }),
                None => Err(AgentError::config(
                    "provenance",
                    format!(
                        "{s:?} is none of \"rule-based\", \"given\", \"search\" and \"llm:<model>\""
                    ),
                )),
            },
        }
    }
}

impl Serialize for Provenance {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

impl<'de> Deserialize<'de> for Provenance {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = String::deserialize(d)?;
        s.parse().map_err(serde::de::Error::custom)
    }
}

/// Cost accounting of model calls; sums componentwise (the counts saturating).
///
/// `calls` counts HTTP requests actually sent (retries included); a reply served from the
/// on-disk cache counts as a `cache_hit` with no tokens, since it costs nothing.
#[derive(Default, Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
pub struct Usage {
    /// HTTP requests sent (retries included).
    pub calls: u64,
    /// Replies served from the response cache.
    pub cache_hits: u64,
    /// Prompt (input) tokens as the server reported them.
    pub prompt_tokens: u64,
    /// Completion (output) tokens as the server reported them.
    pub completion_tokens: u64,
    /// Wall time spent waiting for the server, seconds (backoff sleeps included).
    pub latency_seconds: f64,
}

impl Usage {
    /// Total tokens (saturating at `u64::MAX`).
    pub fn total_tokens(&self) -> u64 {
        self.prompt_tokens.saturating_add(self.completion_tokens)
    }
}

/// Componentwise; the counts saturate at `u64::MAX`, since token counts come from the
/// server and an absurd one must not overflow.
impl AddAssign for Usage {
    fn add_assign(&mut self, o: Usage) {
        self.calls = self.calls.saturating_add(o.calls);
        self.cache_hits = self.cache_hits.saturating_add(o.cache_hits);
        self.prompt_tokens = self.prompt_tokens.saturating_add(o.prompt_tokens);
        self.completion_tokens = self.completion_tokens.saturating_add(o.completion_tokens);
        self.latency_seconds += o.latency_seconds;
    }
}

impl Add for Usage {
    type Output = Usage;
    fn add(mut self, o: Usage) -> Usage {
        self += o;
        self
    }
}

impl std::iter::Sum for Usage {
    fn sum<I: Iterator<Item = Usage>>(iter: I) -> Usage {
        iter.fold(Usage::default(), Add::add)
    }
}

/// A short description of the plant, given to a model as context.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct PlantSummary {
    /// Problem name, e.g. `NN1`.
    pub name: String,
    /// Number of states.
    pub nx: usize,
    /// Number of control inputs.
    pub nu: usize,
    /// Number of disturbance inputs.
    pub nw: usize,
    /// Number of performance outputs.
    pub nz: usize,
    /// Sampling time for a discrete plant; `None` for a continuous one.
    pub discrete_ts: Option<f64>,
    /// Whether the open loop is stable.
    pub open_loop_stable: bool,
    /// max Re λ(A) of the (continuous image of the) open loop.
    pub spectral_abscissa: f64,
}

impl PlantSummary {
    /// A few lines of plain text for a prompt.
    ///
    /// ```
    /// let p = s2c_agent::PlantSummary { name: "NN1".into(), nx: 3, nu: 1, nw: 1, nz: 2,
    ///     discrete_ts: None, open_loop_stable: false, spectral_abscissa: 3.606 };
    /// assert!(p.to_prompt_text().contains("unstable"));
    /// ```
    pub fn to_prompt_text(&self) -> String {
        let time = match self.discrete_ts {
            Some(t) => {
                format!("discrete time, sampling period {t} s (synthesis runs on its Tustin image)")
            }
            None => "continuous time".to_string(),
        };
        let stab = if self.open_loop_stable {
            "stable"
        } else {
            "unstable"
        };
        format!(
            "Plant {}: {} states, {} control inputs, {} disturbance inputs, {} performance outputs; {}; open loop {} (max Re of the eigenvalues = {}).",
            if self.name.is_empty() { "(unnamed)" } else { &self.name },
            self.nx, self.nu, self.nw, self.nz, time, stab, self.spectral_abscissa
        )
    }
}

/// What a [`crate::SpecInterpreter`] returns.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Interpretation {
    /// The requirements read from the text.
    pub requirements: s2c_adapt::Requirements,
    /// Who produced them.
    pub provenance: Provenance,
    /// The model's raw reply, when a model was asked (also when its answer was not used).
    pub raw_reply: Option<String>,
    /// Why a model's answer was not used, when it was not.
    pub fallback: Option<String>,
    /// Usage of this call.
    pub usage: Usage,
    /// The controller structure the text asks for, with the words that ask for it: the
    /// model's reading when it answered with a quote that is in the text, else the
    /// rule-based one ([`crate::structure::controller_request`]); `None` when the text
    /// names no structure. Read with the requirements by the same provenance.
    #[serde(default)]
    pub controller: Option<crate::structure::ControllerRequest>,
}

/// What a [`crate::DesignAdvisor`] returns.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Advice {
    /// The proposal (still to go through `s2c_adapt::apply_with_floor`).
    pub proposal: s2c_adapt::Proposal,
    /// Who proposed it.
    pub proposer: Provenance,
    /// The model's raw reply, when a model was asked.
    pub raw_reply: Option<String>,
    /// Why a model's answer was not used, when it was not.
    pub fallback: Option<String>,
    /// Usage of this call.
    pub usage: Usage,
    /// The trial designs an advisor evaluated to decide (empty for advisors that do not
    /// solve anything).
    #[serde(default)]
    pub probes: Vec<Probe>,
}

/// One trial design an advisor evaluated: the targets it solved with and what came out.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Probe {
    /// What was tried, in words (e.g. `α × 0.9`).
    pub label: String,
    /// The design targets solved with.
    pub targets: s2c_adapt::DesignTargets,
    /// The synthesis outcome.
    pub synthesis: s2c_adapt::SynthesisStatus,
    /// The certified level γ_c of the trial design (`None` without a design).
    #[serde(with = "s2c_json::float_opt", default)]
    pub gamma: Option<f64>,
    /// Its violations of the original requirements.
    pub violations: usize,
    /// Σ r over them (docs/method.md §4).
    #[serde(with = "s2c_json::float")]
    pub excess_sum: f64,
    /// Conic solves the trial took (re-solves included).
    #[serde(default)]
    pub lmi_solves: u32,
    /// Whether this trial was the one chosen.
    pub chosen: bool,
}

/// The author of a chat message.
///
/// `#[non_exhaustive]`: chat APIs add roles (tools, developer messages), so a backend
/// outside this crate maps the roles it knows and needs an arm for the rest.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
#[non_exhaustive]
pub enum Role {
    /// Instructions.
    System,
    /// The question.
    User,
    /// A model's answer.
    Assistant,
}

impl Role {
    /// The lowercase wire name.
    pub fn as_str(self) -> &'static str {
        match self {
            Role::System => "system",
            Role::User => "user",
            Role::Assistant => "assistant",
        }
    }
}

/// One chat message.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Message {
    /// Author.
    pub role: Role,
    /// Text.
    pub content: String,
}

impl Message {
    /// A system message.
    pub fn system(content: impl Into<String>) -> Self {
        Self {
            role: Role::System,
            content: content.into(),
        }
    }

    /// A user message.
    pub fn user(content: impl Into<String>) -> Self {
        Self {
            role: Role::User,
            content: content.into(),
        }
    }
}

/// A chat request, independent of the provider.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ChatRequest {
    /// The conversation.
    pub messages: Vec<Message>,
    /// Ask for a JSON object (OpenAI `response_format`; ignored where unsupported).
    pub json_response: bool,
    /// Sampling temperature (default 0, as in the paper).
    pub temperature: f64,
    /// Completion token limit (`None`: the backend's default).
    pub max_tokens: Option<u32>,
}

impl Default for ChatRequest {
    fn default() -> Self {
        Self {
            messages: Vec::new(),
            json_response: false,
            temperature: 0.0,
            max_tokens: None,
        }
    }
}

/// A model's answer.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Completion {
    /// The text of the reply.
    pub text: String,
    /// Usage of this call (retries included).
    pub usage: Usage,
    /// The model that answered.
    pub model: String,
}

/// A completion result together with the usage it cost, also when it failed.
#[derive(Debug)]
pub struct Metered {
    /// The completion, or why there is none.
    pub result: Result<Completion, AgentError>,
    /// What the attempt cost (requests sent, latency), success or not.
    pub usage: Usage,
}

#[cfg(test)]
mod tests {
    use super::{Provenance, Usage};

    /// One value of each variant; the exhaustive `match` makes a new variant a compile
    /// error here until it is added (and so round-trip tested).
    fn one_of_each() -> Vec<Provenance> {
        let all = vec![
            Provenance::RuleBased,
            Provenance::Given,
            Provenance::Search,
            Provenance::Llm {
                model: "gpt-5-mini".into(),
            },
        ];
        for p in &all {
            match p {
                Provenance::RuleBased
                | Provenance::Given
                | Provenance::Search
                | Provenance::Llm { .. } => {}
            }
        }
        all
    }

    #[test]
    fn every_provenance_variant_round_trips_as_its_display_text() {
        for p in one_of_each() {
            let json = serde_json::to_string(&p).unwrap();
            assert_eq!(json, format!("\"{p}\""));
            assert_eq!(serde_json::from_str::<Provenance>(&json).unwrap(), p);
            assert_eq!(p.to_string().parse::<Provenance>().unwrap(), p);
        }
    }

    proptest::proptest! {
        #[test]
        fn any_model_name_round_trips(model in "\\PC{0,40}") {
            let p = Provenance::Llm { model };
            let json = serde_json::to_string(&p).unwrap();
            proptest::prop_assert_eq!(serde_json::from_str::<Provenance>(&json).unwrap(), p);
        }
    }

    fn tokens(prompt: u64, completion: u64) -> Usage {
        Usage {
            calls: prompt,
            cache_hits: completion,
            prompt_tokens: prompt,
            completion_tokens: completion,
            latency_seconds: 0.0,
        }
    }

    /// Token counts come from the server; absurd ones must saturate, not overflow.
    #[test]
    fn usage_sums_saturate_at_u64_max() {
        let mut u = tokens(u64::MAX, u64::MAX - 1);
        u += tokens(1, 5);
        assert_eq!(u, tokens(u64::MAX, u64::MAX));
        assert_eq!(
            tokens(u64::MAX, 0) + tokens(u64::MAX, 0),
            tokens(u64::MAX, 0)
        );
        let s: Usage = [tokens(u64::MAX, 1), tokens(2, 3)].into_iter().sum();
        assert_eq!(s, tokens(u64::MAX, 4));
        assert_eq!(tokens(u64::MAX, u64::MAX).total_tokens(), u64::MAX);
        // Ordinary counts still add exactly.
        assert_eq!((tokens(812, 96) + tokens(1, 2)).total_tokens(), 911);
    }
}
