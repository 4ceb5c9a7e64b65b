//! Which controller structure the text asks for (docs/method.md §5c): SpecInt's reading
//! of phrases such as "only the outputs are measured" or "using measurements y".
//!
//! The reading is rule-based and quoted: a request is returned with the phrase that made
//! it, so a report can say why output feedback was chosen. A phrase that says the state
//! *is* measured ("full state feedback", "all states are measured") asks for state
//! feedback; where the text says nothing, there is no request.
//!
//! # References
//! - docs/method.md §5c (output feedback) and §7 (SpecInt) of this project.

use serde::{Deserialize, Serialize};

/// The controller structure a text asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ControllerKind {
    /// Static state feedback u = K x (every state measured).
    StateFeedback,
    /// Dynamic output feedback from the measured outputs y.
    OutputFeedback,
}

impl ControllerKind {
    /// `state_feedback` or `output_feedback`.
    pub fn as_str(self) -> &'static str {
        match self {
            ControllerKind::StateFeedback => "state_feedback",
            ControllerKind::OutputFeedback => "output_feedback",
        }
    }
}

/// A structure request and the phrase it was read from.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ControllerRequest {
    /// What is asked for.
    pub kind: ControllerKind,
    /// The words of the text that ask for it.
    pub quote: String,
}

const OUTPUT_FEEDBACK: [&str; 12] = [
    "only the outputs are measured",
    "only outputs are measured",
    "only the output is measured",
    "only the measured outputs",
    "using measurements y",
    "using the measurements y",
    "from the measured outputs",
    "measured outputs only",
    "output feedback",
    "output-feedback",
    "states are not measured",
    "state is not measured",
];

const STATE_FEEDBACK: [&str; 6] = [
    "full state feedback",
    "full-state feedback",
    "state feedback",
    "state-feedback",
    "all states are measured",
    "the full state is measured",
];

/// The structure `text` asks for, with its quote; `None` when it says nothing.
/// Output-feedback phrases win over state-feedback ones ("not state feedback" contains
/// one of each).
///
/// ```
/// use s2c_agent::structure::{controller_request, ControllerKind};
/// let r = controller_request("H-infinity below 5; only the outputs are measured.").unwrap();
/// assert_eq!(r.kind, ControllerKind::OutputFeedback);
/// assert_eq!(r.quote, "only the outputs are measured");
/// assert_eq!(controller_request("full state feedback, settle in 4 s").unwrap().kind,
///            ControllerKind::StateFeedback);
/// assert!(controller_request("settle within 16 s").is_none());
/// ```
pub fn controller_request(text: &str) -> Option<ControllerRequest> {
    let lower = text.to_lowercase().replace(['\u{2010}', '\u{2011}'], "-");
    let find = |phrases: &[&str]| {
        phrases.iter().find_map(|p| {
            lower.find(p).map(|i| {
                // Quote the text's own words where lowercasing kept every byte offset.
                if lower.len() == text.len() {
                    text.get(i..i + p.len()).unwrap_or(p).to_string()
                } else {
                    (*p).to_string()
                }
            })
        })
    };
    if let Some(quote) = find(&OUTPUT_FEEDBACK) {
        return Some(ControllerRequest {
            kind: ControllerKind::OutputFeedback,
            quote,
        });
    }
    find(&STATE_FEEDBACK).map(|quote| ControllerRequest {
        kind: ControllerKind::StateFeedback,
        quote,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn phrasings() {
        let of = Some(ControllerKind::OutputFeedback);
        let sf = Some(ControllerKind::StateFeedback);
        for (text, want) in [
            ("Only the outputs are measured; H-inf below 3", of),
            ("design using measurements y with settling under 10 s", of),
            ("An OUTPUT-FEEDBACK controller, overshoot < 5 %", of),
            ("dynamic output feedback please", of),
            ("the states are not measured", of),
            ("not state feedback: output feedback", of),
            ("Full state feedback with decay rate 0.5", sf),
            ("all states are measured", sf),
            ("settle within 16 s, overshoot under 10 %", None),
            ("", None),
        ] {
            assert_eq!(controller_request(text).map(|r| r.kind), want, "{text:?}");
        }
    }

    #[test]
    fn quotes_keep_the_text_case() {
        let r = controller_request("Use Output Feedback.").unwrap();
        assert_eq!(r.quote, "Output Feedback");
    }
}
