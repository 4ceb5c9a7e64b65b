//! The deterministic SpecInt: plain-language requirements → [`Requirements`].
//!
//! The text is split into clauses (at `;`, `.`, `:`, line breaks, and commas outside
//! parentheses). In each clause the parser looks for *mentions* of the four metrics it
//! can check, and cuts a clause that names several at the last `and`/`with`/`,` before
//! each new one. Each piece then gives one requirement
//!
//! ```text
//!   requirement = (kind, target t, slack s, priority p)
//!   upper bound (h_infinity_norm, settling_time, overshoot):  m ≤ t + s
//!   lower bound (decay_rate):                                  m ≥ t − s
//! ```
//!
//! from the numbers, units, comparison words and priority words of that piece:
//!
//! - **Numbers**: `16`, `0.25`, "ten percent", "three seconds", `1.2e+05`, `1.2×10^5`, `120,000`, `−0.5`; ranges `2–3 s`,
//!   `2 to 3 s`, `between 2 and 3 s` mean target 2 with slack 1 (anything in the range is
//!   accepted); `16 ± 2 s`, "with 2 s tolerance", "tolerance of 2 s", "2 s slack" set the
//!   slack.
//! - **Units**: time in `ns`, `µs`/`us`, `ms`, `s`, `min`, `h`/`hour(s)`, `day(s)` (→ seconds;
//!   a bare number is seconds; weeks, years, masses, lengths and the like are refused); overshoot
//!   in `%`, `percent` or `points` (→ a fraction; a bare number below 1 is a fraction,
//!   a bare number of 1 or more is refused as ambiguous); an overshoot tolerance in `%` or
//!   points is absolute (5 % → 0.05), other tolerances in `%` are relative to the target;
//!   H∞ in absolute units or `dB` (γ = 10^(dB/20)); decay rate in `1/s`, `s^-1`,
//!   `rad/s` or bare.
//! - **Metrics**: "H-infinity norm", "H∞", "γ", "gamma", "disturbance rejection";
//!   "settling time", "settle", "T_s"; "overshoot", "OS"; "decay rate", "α", "alpha", "convergence
//!   rate", and pole locations ("poles left of −0.5", "Re λ < −0.5", "real parts below
//!   -0.5", read as a decay rate of 0.5; the minus may be `-` or `−`). A pole bound at or
//!   right of the imaginary axis ("Re λ < 0.5") asks for no decay and a lower bound on the
//!   real parts ("Re λ > −0.5", "poles right of −0.5") is no decay requirement: both are
//!   refused, and the message states the bound on Re λ the text gives.
//! - **Comparisons** are checked against the metric's direction: "settling time above
//!   3 s" or "decay rate below 0.2" is refused, not flipped.
//! - **Priorities**: "critical", "crucial", "mandatory" → critical; "high priority",
//!   "top priority", "important" → high; "medium/moderate/normal priority" → medium;
//!   "low priority", "optional", "nice to have", "if possible" → low. A clause holding only
//!   a priority or a tolerance ("…, high priority") belongs to the requirement before it.
//! - **Qualitative words** (the rules of the paper's SpecInt prompt), used only when the
//!   requirement has no number: "fast"/"quick" → settling time 2–3 s (target 2, slack 1);
//!   "smooth" → overshoot 5–10 % (target 0.05, slack 0.05); "strongly reject
//!   (disturbances)" → H∞ 1.5–2.0 (target 1.5, slack 0.5). Explicit numbers always win.
//! - **Defaults** (docs/method.md §7) for a missing priority or slack come from
//!   [`Requirement::new`]: H∞ high / 10 % of the target, settling time medium / 0,
//!   overshoot high / 0.05, decay rate medium / 0.
//!
//! LaTeX as in the paper's source (`$\alpha \geq 0.25$`, `10\%`) reads like the
//! Unicode form.
//!
//! Nothing is guessed: a piece that names a metric but has no usable number, several
//! candidate numbers, a wrong unit or direction, a metric s2c cannot check (bandwidth,
//! phase margin, ...), two conflicting statements of one requirement, or text with no
//! requirement at all is an [`AgentError::Unreadable`] that quotes the phrase.
//!
//! # Example: the paper's NN1 sentence
//! ```
//! use s2c_agent::{PlantSummary, RuleBasedInterpreter, SpecInterpreter};
//! use s2c_adapt::{Priority, RequirementKind};
//! let text = "Design a robust H-infinity controller for the NN1 system with the following \
//!     requirements: Minimize overshoot (target less than 10%, high priority); Fast settling \
//!     time (target 16 seconds with 2s tolerance); Good disturbance rejection (H-infinity norm \
//!     less than 20); Ensure adequate stability margins with decay rate α ≥ 0.25.";
//! let r = RuleBasedInterpreter.interpret(text, &PlantSummary::default())?.requirements;
//! let ts = r.get(RequirementKind::SettlingTime).unwrap();
//! assert_eq!((ts.target(), ts.slack(), ts.priority()), (16.0, 2.0, Priority::Medium));
//! # Ok::<(), s2c_agent::AgentError>(())
//! ```
//!
//! # References
//! - S2C paper (`s2c-paper.tex`), Appendix "Agent Prompts" (SpecIntAgent interpretation
//!   rules) and Appendix "NN1 Showcase" (the NN1 sentence and the SpecInt output).
//! - docs/method.md §7 (defaults, units, refusals); docs/experiment.md (the template sentence).

use s2c_adapt::{Priority, Requirement, RequirementKind, Requirements};

use crate::error::AgentError;
use crate::traits::SpecInterpreter;
use crate::types::{Interpretation, PlantSummary, Provenance, Usage};

/// The deterministic requirement parser of the module docs (the default interpreter).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct RuleBasedInterpreter;

impl RuleBasedInterpreter {
    /// Parses `text` into requirements.
    ///
    /// # Errors
    /// [`AgentError::Unreadable`] quoting the phrase that cannot be read.
    pub fn parse(&self, text: &str) -> Result<Requirements, AgentError> {
        parse_requirements(text)
    }
}

impl SpecInterpreter for RuleBasedInterpreter {
    fn interpret(&self, text: &str, _plant: &PlantSummary) -> Result<Interpretation, AgentError> {
        Ok(Interpretation {
            requirements: parse_requirements(text)?,
            provenance: Provenance::RuleBased,
            raw_reply: None,
            fallback: None,
            usage: Usage::default(),
            controller: crate::structure::controller_request(text),
        })
    }

    fn name(&self) -> String {
        "rule-based".to_string()
    }
}

/// Formats `x` with at most `digits` significant digits, without trailing zeros or an
/// exponent (`0.4625`, `1.054`, `120000`), as the experiment's template prints numbers.
///
/// ```
/// assert_eq!(s2c_agent::format_significant(3.9 / 3.7, 4), "1.054");
/// assert_eq!(s2c_agent::format_significant(1.2e5, 4), "120000");
/// ```
pub fn format_significant(x: f64, digits: usize) -> String {
    if !x.is_finite() || x == 0.0 {
        return format!("{x}");
    }
    let digits = digits.max(1) as i32;
    let mag = x.abs().log10().floor() as i32;
    let decimals = digits - 1 - mag;
    if decimals > 0 {
        let d = decimals as usize;
        let s = format!("{x:.d$}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        // Keep only `digits` significant digits of a large integer part.
        let scale = 10f64.powi(-decimals);
        format!("{:.0}", (x / scale).round() * scale)
    }
}

/// The requirement sentence of docs/experiment.md for one problem:
///
/// > Design a robust H-infinity controller for the {name} system with the following
/// > requirements: Minimize overshoot (target less than 10%, high priority); Fast settling
/// > time (target {T_req} seconds with {tol}s tolerance); Good disturbance rejection
/// > (H-infinity norm less than {γ_req}); Ensure adequate stability margins with decay
/// > rate α ≥ {α_req}.
///
/// Numbers are printed with up to 4 significant digits ([`format_significant`]).
pub fn experiment_sentence(
    name: &str,
    t_req: f64,
    tol: f64,
    gamma_req: f64,
    alpha_req: f64,
) -> String {
    let f = |x| format_significant(x, 4);
    format!(
        "Design a robust H-infinity controller for the {name} system with the following requirements: \
         Minimize overshoot (target less than 10%, high priority); Fast settling time (target {} seconds \
         with {}s tolerance); Good disturbance rejection (H-infinity norm less than {}); Ensure adequate \
         stability margins with decay rate \u{3b1} \u{2265} {}.",
        f(t_req),
        f(tol),
        f(gamma_req),
        f(alpha_req)
    )
}

// ---------------------------------------------------------------------------------------
// Tokens

#[derive(Debug, Clone, PartialEq)]
enum T {
    Num(f64),
    Word(String),
    Sym(char),
}

#[derive(Debug, Clone)]
struct Tok {
    t: T,
    start: usize,
    end: usize,
}

impl Tok {
    fn word(&self) -> Option<&str> {
        match &self.t {
            T::Word(w) => Some(w),
            _ => None,
        }
    }
    fn is_word(&self, w: &str) -> bool {
        self.word() == Some(w)
    }
    fn num(&self) -> Option<f64> {
        match self.t {
            T::Num(v) => Some(v),
            _ => None,
        }
    }
    fn is_sym(&self, c: char) -> bool {
        self.t == T::Sym(c)
    }
}

fn is_word_start(c: char) -> bool {
    c.is_alphabetic() || c == '_' || c == '∞'
}

fn is_word_char(c: char) -> bool {
    c.is_alphanumeric() || c == '_' || c == '∞'
}

fn tokenize(text: &str) -> Vec<Tok> {
    let chars: Vec<(usize, char)> = text.char_indices().collect();
    let n = chars.len();
    let at = |i: usize| chars.get(i).map(|p| p.1);
    let pos = |i: usize| chars.get(i).map_or(text.len(), |p| p.0);
    let digit = |i: usize| at(i).is_some_and(|c| c.is_ascii_digit());
    let mut out: Vec<Tok> = Vec::new();
    let mut i = 0;
    while i < n {
        let c = chars[i].1;
        let start = chars[i].0;
        if c == '\n' {
            out.push(Tok {
                t: T::Sym('\n'),
                start,
                end: pos(i + 1),
            });
            i += 1;
            continue;
        }
        if c.is_whitespace() {
            i += 1;
            continue;
        }
        // "1/s" as a unit, not a number.
        if c == '1'
            && at(i + 1) == Some('/')
            && at(i + 2).is_some_and(|c| c == 's' || c == 'S')
            && !at(i + 3).is_some_and(is_word_char)
        {
            out.push(Tok {
                t: T::Word("per_s".into()),
                start,
                end: pos(i + 3),
            });
            i += 3;
            continue;
        }
        let prev_is_num = out.last().is_some_and(|t| t.num().is_some());
        let minus = (c == '-' || c == '−')
            && !prev_is_num
            && (digit(i + 1) || (at(i + 1) == Some('.') && digit(i + 2)));
        if c.is_ascii_digit() || (c == '.' && digit(i + 1)) || minus {
            let mut s = String::new();
            let mut j = i;
            if minus {
                s.push('-');
                j += 1;
            }
            while j < n {
                let d = chars[j].1;
                if d.is_ascii_digit() {
                    s.push(d);
                    j += 1;
                } else if d == ','
                    && digit(j + 1)
                    && digit(j + 2)
                    && digit(j + 3)
                    && !digit(j + 4)
                    && !s.contains('.')
                {
                    // Thousands separator: 120,000.
                    j += 1;
                } else {
                    break;
                }
            }
            if at(j) == Some('.') && digit(j + 1) {
                s.push('.');
                j += 1;
                while digit(j) {
                    s.push(chars[j].1);
                    j += 1;
                }
            }
            // Exponent: e+05, E-3, ×10^5, x10^5, *10^5, ·10^5.
            if matches!(at(j), Some('e' | 'E'))
                && (digit(j + 1) || (matches!(at(j + 1), Some('+' | '-')) && digit(j + 2)))
            {
                s.push('e');
                j += 1;
                if let Some(sign @ ('+' | '-')) = at(j) {
                    s.push(sign);
                    j += 1;
                }
                while digit(j) {
                    s.push(chars[j].1);
                    j += 1;
                }
            } else {
                let mut k = j;
                while at(k) == Some(' ') {
                    k += 1;
                }
                if matches!(at(k), Some('×' | 'x' | '*' | '·'))
                    && at(k + 1) == Some('1')
                    && at(k + 2) == Some('0')
                    && at(k + 3) == Some('^')
                {
                    let mut m = k + 4;
                    let mut e = String::new();
                    if let Some(sign @ ('+' | '-' | '−')) = at(m) {
                        e.push(if sign == '+' { '+' } else { '-' });
                        m += 1;
                    }
                    if digit(m) {
                        while digit(m) {
                            e.push(chars[m].1);
                            m += 1;
                        }
                        s.push('e');
                        s.push_str(&e);
                        j = m;
                    }
                }
            }
            let value = s.parse::<f64>().unwrap_or(f64::NAN);
            out.push(Tok {
                t: T::Num(value),
                start,
                end: pos(j),
            });
            i = j;
            continue;
        }
        if is_word_start(c) {
            let mut j = i;
            let mut w = String::new();
            while j < n && is_word_char(chars[j].1) {
                w.extend(chars[j].1.to_lowercase());
                j += 1;
            }
            // s^-1, s⁻¹ as a unit.
            if w == "s" {
                let rest: String = chars[j..n.min(j + 5)].iter().map(|p| p.1).collect();
                for pat in ["^-1", "^(-1)", "⁻¹", "^−1"] {
                    if rest.starts_with(pat) {
                        w = "per_s".into();
                        j += pat.chars().count();
                        break;
                    }
                }
            }
            out.push(Tok {
                t: T::Word(w),
                start,
                end: pos(j),
            });
            i = j;
            continue;
        }
        // LaTeX, as in the paper's source: $\alpha \geq 0.25$, 10\%.
        if c == '\\' {
            let mut j = i + 1;
            let mut name = String::new();
            while j < n && chars[j].1.is_ascii_alphabetic() {
                name.push(chars[j].1);
                j += 1;
            }
            let t = match name.as_str() {
                "" if at(j) == Some('%') => {
                    j += 1;
                    Some(T::Sym('%'))
                }
                "geq" | "ge" | "geqslant" => Some(T::Sym('≥')),
                "leq" | "le" | "leqslant" => Some(T::Sym('≤')),
                "lt" => Some(T::Sym('<')),
                "gt" => Some(T::Sym('>')),
                "pm" => Some(T::Sym('±')),
                "alpha" => Some(T::Word("α".into())),
                "gamma" => Some(T::Word("γ".into())),
                "lambda" => Some(T::Word("λ".into())),
                "zeta" => Some(T::Word("ζ".into())),
                "infty" => Some(T::Word("∞".into())),
                _ => None,
            };
            if let Some(t) = t {
                out.push(Tok {
                    t,
                    start,
                    end: pos(j),
                });
            }
            // Other commands (\textit, \,) carry no meaning here.
            i = j.max(i + 1);
            continue;
        }
        // Symbols, with the two-character forms folded.
        let next = at(i + 1);
        let next2 = at(i + 2);
        let (sym, len) = match (c, next, next2) {
            ('<', Some('='), _) | ('=', Some('<'), _) => ('≤', 2),
            ('>', Some('='), _) | ('=', Some('>'), _) => ('≥', 2),
            ('+', Some('/'), Some('-')) => ('±', 3),
            ('+', Some('-'), _) => ('±', 2),
            ('⩽', _, _) => ('≤', 1),
            ('⩾', _, _) => ('≥', 1),
            ('–' | '—', _, _) => ('–', 1),
            ('−', _, _) => ('-', 1),
            ('~' | '≈', _, _) => ('≈', 1),
            ('％', _, _) => ('%', 1),
            _ => (c, 1),
        };
        out.push(Tok {
            t: T::Sym(sym),
            start,
            end: pos(i + len),
        });
        i += len;
    }
    // Number words, only where a unit follows ("ten percent", "three seconds").
    for k in 0..out.len() {
        let unit_next = out.get(k + 1).is_some_and(|t| {
            t.is_sym('%')
                || t.word().is_some_and(|w| {
                    matches!(
                        w,
                        "percent"
                            | "per"
                            | "s"
                            | "sec"
                            | "secs"
                            | "second"
                            | "seconds"
                            | "ms"
                            | "millisecond"
                            | "milliseconds"
                            | "min"
                            | "minute"
                            | "minutes"
                    )
                })
        });
        if !unit_next {
            continue;
        }
        if let Some(v) = out[k].word().and_then(number_word) {
            out[k].t = T::Num(v);
        }
    }
    out
}

fn number_word(w: &str) -> Option<f64> {
    const SMALL: [&str; 21] = [
        "zero",
        "one",
        "two",
        "three",
        "four",
        "five",
        "six",
        "seven",
        "eight",
        "nine",
        "ten",
        "eleven",
        "twelve",
        "thirteen",
        "fourteen",
        "fifteen",
        "sixteen",
        "seventeen",
        "eighteen",
        "nineteen",
        "twenty",
    ];
    const TENS: [&str; 8] = [
        "thirty", "forty", "fifty", "sixty", "seventy", "eighty", "ninety", "hundred",
    ];
    if let Some(i) = SMALL.iter().position(|x| *x == w) {
        return Some(i as f64);
    }
    TENS.iter()
        .position(|x| *x == w)
        .map(|i| 30.0 + 10.0 * i as f64)
}

// ---------------------------------------------------------------------------------------
// Mentions of metrics

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum MKind {
    Req(RequirementKind),
    Unsupported(&'static str),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Qual {
    Fast,
    Smooth,
    StrongReject,
}

impl Qual {
    /// (target, slack) of the paper's qualitative ranges [lo, hi]: target lo, slack hi − lo.
    fn value(self) -> (f64, f64) {
        match self {
            Qual::Fast => (2.0, 1.0),
            Qual::Smooth => (0.05, 0.05),
            Qual::StrongReject => (1.5, 0.5),
        }
    }
}

struct Pattern {
    words: &'static [&'static str],
    kind: MKind,
    qual: Option<Qual>,
    negated: bool,
}

const fn p(words: &'static [&'static str], kind: MKind) -> Pattern {
    Pattern {
        words,
        kind,
        qual: None,
        negated: false,
    }
}

const HINF: MKind = MKind::Req(RequirementKind::HInfinityNorm);
const TS: MKind = MKind::Req(RequirementKind::SettlingTime);
const OS: MKind = MKind::Req(RequirementKind::Overshoot);
const DECAY: MKind = MKind::Req(RequirementKind::DecayRate);

const PATTERNS: &[Pattern] = &[
    // Qualitative forms first (longest match wins anyway).
    Pattern {
        words: &["strong", "disturbance", "rejection"],
        kind: HINF,
        qual: Some(Qual::StrongReject),
        negated: false,
    },
    Pattern {
        words: &["strongly", "reject", "disturbances"],
        kind: HINF,
        qual: Some(Qual::StrongReject),
        negated: false,
    },
    Pattern {
        words: &["strongly", "rejects", "disturbances"],
        kind: HINF,
        qual: Some(Qual::StrongReject),
        negated: false,
    },
    Pattern {
        words: &["strongly", "reject"],
        kind: HINF,
        qual: Some(Qual::StrongReject),
        negated: false,
    },
    Pattern {
        words: &["fast"],
        kind: TS,
        qual: Some(Qual::Fast),
        negated: false,
    },
    Pattern {
        words: &["quick"],
        kind: TS,
        qual: Some(Qual::Fast),
        negated: false,
    },
    Pattern {
        words: &["quickly"],
        kind: TS,
        qual: Some(Qual::Fast),
        negated: false,
    },
    Pattern {
        words: &["smooth"],
        kind: OS,
        qual: Some(Qual::Smooth),
        negated: false,
    },
    Pattern {
        words: &["smoothly"],
        kind: OS,
        qual: Some(Qual::Smooth),
        negated: false,
    },
    // H-infinity.
    p(&["h", "infinity", "norm"], HINF),
    p(&["h", "infinity"], HINF),
    p(&["h", "inf"], HINF),
    p(&["h", "∞"], HINF),
    p(&["h∞"], HINF),
    p(&["hinf"], HINF),
    p(&["h_inf"], HINF),
    p(&["h_infinity"], HINF),
    p(&["hinfinity"], HINF),
    p(&["γ"], HINF),
    p(&["gamma"], HINF),
    p(&["disturbance", "rejection"], HINF),
    p(&["disturbance", "attenuation"], HINF),
    p(&["rejection", "of", "disturbances"], HINF),
    p(&["reject", "disturbances"], HINF),
    p(&["rejects", "disturbances"], HINF),
    p(&["l2", "gain"], HINF),
    p(&["t_zw"], HINF),
    p(&["h_cl"], HINF),
    // Settling time.
    p(&["settling", "time"], TS),
    p(&["settling"], TS),
    p(&["settle"], TS),
    p(&["settles"], TS),
    p(&["settled"], TS),
    p(&["t_s"], TS),
    p(&["ts"], TS),
    // Overshoot.
    p(&["overshoot"], OS),
    p(&["os"], OS),
    p(&["overshoots"], OS),
    p(&["over", "shoot"], OS),
    // Decay rate.
    p(&["decay", "rate"], DECAY),
    p(&["decay"], DECAY),
    p(&["α"], DECAY),
    p(&["alpha"], DECAY),
    p(&["convergence", "rate"], DECAY),
    p(&["rate", "of", "convergence"], DECAY),
    p(&["degree", "of", "stability"], DECAY),
    p(&["stability", "degree"], DECAY),
    Pattern {
        words: &["real", "parts"],
        kind: DECAY,
        qual: None,
        negated: true,
    },
    Pattern {
        words: &["real", "part"],
        kind: DECAY,
        qual: None,
        negated: true,
    },
    Pattern {
        words: &["re", "λ"],
        kind: DECAY,
        qual: None,
        negated: true,
    },
    Pattern {
        words: &["poles"],
        kind: DECAY,
        qual: None,
        negated: true,
    },
    Pattern {
        words: &["pole"],
        kind: DECAY,
        qual: None,
        negated: true,
    },
    Pattern {
        words: &["eigenvalues"],
        kind: DECAY,
        qual: None,
        negated: true,
    },
    Pattern {
        words: &["spectral", "abscissa"],
        kind: DECAY,
        qual: None,
        negated: true,
    },
    // Metrics s2c cannot check.
    p(&["bandwidth"], MKind::Unsupported("bandwidth")),
    p(&["rise", "time"], MKind::Unsupported("rise time")),
    p(&["peak", "time"], MKind::Unsupported("peak time")),
    p(&["gain", "margin"], MKind::Unsupported("gain margin")),
    p(&["phase", "margin"], MKind::Unsupported("phase margin")),
    p(&["delay", "margin"], MKind::Unsupported("delay margin")),
    p(
        &["steady", "state", "error"],
        MKind::Unsupported("steady-state error"),
    ),
    p(&["tracking", "error"], MKind::Unsupported("tracking error")),
    p(&["damping", "ratio"], MKind::Unsupported("damping ratio")),
    p(&["ζ"], MKind::Unsupported("damping ratio")),
    p(&["h2", "norm"], MKind::Unsupported("H2 norm")),
    p(&["h_2", "norm"], MKind::Unsupported("H2 norm")),
    p(&["control", "effort"], MKind::Unsupported("control effort")),
    p(
        &["sensitivity", "peak"],
        MKind::Unsupported("sensitivity peak"),
    ),
    p(
        &["natural", "frequency"],
        MKind::Unsupported("natural frequency"),
    ),
];

/// Words after "H-infinity" that make it the name of a method, not of a norm bound.
const METHOD_WORDS: &[&str] = &[
    "controller",
    "controllers",
    "control",
    "synthesis",
    "design",
    "state",
    "feedback",
    "problem",
    "method",
    "methods",
    "framework",
    "optimal",
    "approach",
    "technique",
    "techniques",
    "theory",
    "loop",
];

#[derive(Debug, Clone)]
struct Mention {
    kind: MKind,
    qual: Option<Qual>,
    negated: bool,
    /// Token range (global indices) of the mention.
    first: usize,
    last: usize,
}

/// Mentions in tokens `[a, b)`; words are matched in sequence, ignoring symbols between
/// them (so "H-infinity" and "Re(λ)" match) but never across a number.
fn find_mentions(toks: &[Tok], a: usize, b: usize) -> Vec<Mention> {
    // Word positions, with a break marker at numbers.
    let mut words: Vec<Option<(usize, &str)>> = Vec::new();
    for (i, t) in toks.iter().enumerate().take(b).skip(a) {
        match &t.t {
            T::Word(w) => words.push(Some((i, w.as_str()))),
            T::Num(_) => words.push(None),
            T::Sym(_) => {}
        }
    }
    let mut out: Vec<Mention> = Vec::new();
    let mut k = 0;
    while k < words.len() {
        let mut best: Option<(&Pattern, usize)> = None;
        for pat in PATTERNS {
            let len = pat.words.len();
            if k + len > words.len() || best.is_some_and(|(bp, _)| bp.words.len() >= len) {
                continue;
            }
            let ok = pat
                .words
                .iter()
                .enumerate()
                .all(|(o, w)| words[k + o].is_some_and(|(_, x)| x == *w));
            if ok {
                best = Some((pat, len));
            }
        }
        let Some((pat, len)) = best else {
            k += 1;
            continue;
        };
        let next_word = words.get(k + len).copied().flatten().map(|(_, w)| w);
        let is_hinf_name = pat.kind == HINF
            && pat.qual.is_none()
            && pat.words[0].starts_with('h')
            && next_word.is_some_and(|w| METHOD_WORDS.contains(&w));
        if is_hinf_name {
            k += len;
            continue;
        }
        let first = words[k].map_or(a, |(i, _)| i);
        let last = words[k + len - 1].map_or(first, |(i, _)| i);
        out.push(Mention {
            kind: pat.kind,
            qual: pat.qual,
            negated: pat.negated,
            first,
            last,
        });
        k += len;
    }
    // "fast" directly before a mention of another metric ("fast disturbance rejection",
    // "fast decay") qualifies that metric, not the settling time.
    let mut keep = vec![true; out.len()];
    for i in 0..out.len().saturating_sub(1) {
        if out[i].qual == Some(Qual::Fast)
            && out[i + 1].kind != TS
            && out[i + 1].first == out[i].last + 1
        {
            keep[i] = false;
        }
    }
    out.into_iter()
        .zip(keep)
        .filter_map(|(m, k)| k.then_some(m))
        .collect()
}

// ---------------------------------------------------------------------------------------
// Clauses and segments

/// One piece of text about one metric (or an orphan piece about none).
#[derive(Debug, Clone)]
struct Segment {
    kind: Option<MKind>,
    qual: Option<Qual>,
    negated: bool,
    /// Global token indices, in order.
    toks: Vec<usize>,
}

fn is_list_marker(t: &Tok) -> bool {
    match &t.t {
        T::Num(v) => v.fract() == 0.0 && (0.0..100.0).contains(v),
        T::Word(w) => w.chars().count() == 1,
        T::Sym(_) => false,
    }
}

fn clause_ranges(toks: &[Tok]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut depth = 0usize;
    let mut start = 0;
    for (i, t) in toks.iter().enumerate() {
        let sep = match t.t {
            T::Sym('(' | '[') => {
                depth += 1;
                false
            }
            T::Sym(')' | ']') if depth == 0 && i > 0 && is_list_marker(&toks[i - 1]) => {
                // "1) overshoot below 10% 2) settling time below 5 s": an unmatched ")"
                // after a small integer or a letter ends the item before it.
                if start + 1 < i {
                    out.push((start, i - 1));
                }
                start = i + 1;
                continue;
            }
            T::Sym(')' | ']') => {
                depth = depth.saturating_sub(1);
                false
            }
            T::Sym(';' | '.' | '!' | '?' | '\n' | '•') => {
                depth = 0;
                true
            }
            T::Sym(':') => depth == 0 && !(i > 0 && toks[i - 1].is_word("priority")),
            T::Sym(',') => depth == 0,
            _ => false,
        };
        if sep {
            if start < i {
                out.push((start, i));
            }
            start = i + 1;
        }
    }
    if start < toks.len() {
        out.push((start, toks.len()));
    }
    out
}

const CUT_WORDS: &[&str] = &["and", "with", "while", "but", "plus", "also", "whereas"];

fn segments(toks: &[Tok]) -> Vec<Segment> {
    let mut out: Vec<Segment> = Vec::new();
    for (a, b) in clause_ranges(toks) {
        // A list marker ("1)", "(a)") is not a number of the requirement.
        let mut a = a;
        while a < b && toks[a].is_sym('(') {
            a += 1;
        }
        if a + 1 < b && toks[a].num().is_some() && toks[a + 1].is_sym(')') {
            a += 2;
        }
        if a >= b {
            continue;
        }
        let mentions = find_mentions(toks, a, b);
        // Consecutive mentions of one metric form one group.
        let mut groups: Vec<Mention> = Vec::new();
        for m in mentions {
            match groups.last_mut() {
                Some(g) if g.kind == m.kind => {
                    g.last = m.last;
                    g.qual = g.qual.or(m.qual);
                    g.negated |= m.negated;
                }
                _ => groups.push(m),
            }
        }
        if groups.is_empty() {
            out.push(Segment {
                kind: None,
                qual: None,
                negated: false,
                toks: (a..b).collect(),
            });
            continue;
        }
        let mut bounds = vec![a];
        for k in 1..groups.len() {
            let (lo, hi) = (groups[k - 1].last + 1, groups[k].first);
            let cut = (lo..hi).rev().find(|&i| {
                toks[i].word().is_some_and(|w| CUT_WORDS.contains(&w))
                    || toks[i].is_sym(',')
                    || toks[i].is_sym('&')
            });
            bounds.push(cut.unwrap_or(hi));
        }
        bounds.push(b);
        for (k, g) in groups.iter().enumerate() {
            out.push(Segment {
                kind: Some(g.kind),
                qual: g.qual,
                negated: g.negated,
                toks: (bounds[k]..bounds[k + 1]).collect(),
            });
        }
    }
    out
}

// ---------------------------------------------------------------------------------------
// Reading one segment

#[derive(Debug, Clone, Copy, PartialEq)]
enum Unit {
    None,
    /// Time, with the factor to seconds.
    Time(f64),
    Percent,
    Points,
    Db,
    PerSecond,
    Other,
}

/// The unit after local position `i`, and the position after it.
fn unit_at(l: &[&Tok], i: usize) -> (Unit, usize) {
    let w = |k: usize| l.get(k).and_then(|t| t.word());
    let s = |k: usize, c: char| l.get(k).is_some_and(|t| t.is_sym(c));
    if s(i, '%') {
        return (Unit::Percent, i + 1);
    }
    if w(i) == Some("rad") && s(i + 1, '/') && w(i + 2) == Some("s") {
        return (Unit::PerSecond, i + 3);
    }
    if s(i, '/') && matches!(w(i + 1), Some("s" | "sec" | "second")) {
        return (Unit::PerSecond, i + 2);
    }
    match w(i) {
        Some("s" | "sec" | "secs" | "second" | "seconds") => (Unit::Time(1.0), i + 1),
        Some("ms" | "msec" | "msecs" | "millisecond" | "milliseconds") => (Unit::Time(1e-3), i + 1),
        Some("min" | "mins" | "minute" | "minutes") => (Unit::Time(60.0), i + 1),
        Some("ns" | "nsec" | "nanosecond" | "nanoseconds") => (Unit::Time(1e-9), i + 1),
        Some("us" | "µs" | "μs" | "usec" | "µsec" | "microsecond" | "microseconds") => {
            (Unit::Time(1e-6), i + 1)
        }
        Some("h" | "hr" | "hrs" | "hour" | "hours") => (Unit::Time(3600.0), i + 1),
        Some("day" | "days") => (Unit::Time(86_400.0), i + 1),
        Some("percent" | "pct") => (Unit::Percent, i + 1),
        Some("per") if w(i + 1) == Some("cent") => (Unit::Percent, i + 2),
        Some("per") if matches!(w(i + 1), Some("second" | "sec" | "s")) => (Unit::PerSecond, i + 2),
        Some("percentage") if matches!(w(i + 1), Some("points" | "point")) => (Unit::Points, i + 2),
        Some("points" | "point" | "pts" | "pp") => (Unit::Points, i + 1),
        Some("db" | "decibel" | "decibels") => (Unit::Db, i + 1),
        Some("per_s") => (Unit::PerSecond, i + 1),
        // Units s2c does not read where a time or a rate is expected: refused, quoted,
        // rather than taken for seconds ("3 weeks", "2 years", "3 kg").
        Some(
            "hz" | "khz" | "samples" | "sample" | "steps" | "cycles" | "rad" | "week" | "weeks"
            | "wk" | "month" | "months" | "year" | "years" | "yr" | "yrs" | "kg" | "km" | "cm"
            | "mm" | "mv" | "ma" | "kw" | "nm" | "lb" | "lbs" | "ft" | "deg" | "degrees",
        ) => (Unit::Other, i + 1),
        _ => (Unit::None, i),
    }
}

#[derive(Debug, Clone, Copy)]
struct NumItem {
    value: f64,
    unit: Unit,
    /// Upper end of a range, with its unit.
    hi: Option<(f64, Unit)>,
    pos: usize,
    end: usize,
}

fn numbers(l: &[&Tok]) -> Vec<NumItem> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < l.len() {
        let Some(v) = l[i].num() else {
            i += 1;
            continue;
        };
        let (unit, mut j) = unit_at(l, i + 1);
        let mut hi = None;
        let dash = l.get(j).is_some_and(|t| t.is_sym('–') || t.is_sym('-'));
        let to = l.get(j).is_some_and(|t| t.is_word("to"));
        let between =
            i > 0 && l[i - 1].is_word("between") && l.get(j).is_some_and(|t| t.is_word("and"));
        if dash || to || between {
            if let Some(h) = l.get(j + 1).and_then(|t| t.num()) {
                let (u2, j2) = unit_at(l, j + 2);
                hi = Some((h, u2));
                j = j2;
            }
        }
        out.push(NumItem {
            value: v,
            unit,
            hi,
            pos: i,
            end: j,
        });
        i = j.max(i + 1);
    }
    out
}

const TOL_WORDS: &[&str] = &["tolerance", "tol", "slack", "leeway", "allowance"];

fn is_tolerance(l: &[&Tok], item: &NumItem, prev_end: usize, next_pos: usize) -> bool {
    let before = (prev_end..item.pos).rev().take(4).any(|k| {
        l[k].is_sym('±')
            || l[k].word().is_some_and(|w| TOL_WORDS.contains(&w))
            || (l[k].is_word("take") && k > 0 && l[k - 1].is_word("or"))
            || (l[k].is_word("minus") && k > 0 && l[k - 1].is_word("or"))
    });
    // After the number only directly: "2 s tolerance", "5 points of slack".
    let mut k = item.end;
    if k < next_pos && l[k].is_word("of") {
        k += 1;
    }
    let after = k < next_pos && l[k].word().is_some_and(|w| TOL_WORDS.contains(&w));
    before || after
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Dir {
    Upper,
    Lower,
}

const COMPARATORS: &[(&[&str], Dir)] = &[
    (&["less", "than"], Dir::Upper),
    (&["lower", "than"], Dir::Upper),
    (&["smaller", "than"], Dir::Upper),
    (&["shorter", "than"], Dir::Upper),
    (&["faster", "than"], Dir::Upper),
    (&["fewer", "than"], Dir::Upper),
    (&["under"], Dir::Upper),
    (&["below"], Dir::Upper),
    (&["at", "most"], Dir::Upper),
    (&["no", "more", "than"], Dir::Upper),
    (&["not", "more", "than"], Dir::Upper),
    (&["no", "greater", "than"], Dir::Upper),
    (&["no", "larger", "than"], Dir::Upper),
    (&["no", "higher", "than"], Dir::Upper),
    (&["no", "longer", "than"], Dir::Upper),
    (&["not", "exceed"], Dir::Upper),
    (&["not", "exceeding"], Dir::Upper),
    (&["not", "to", "exceed"], Dir::Upper),
    (&["never", "exceed"], Dir::Upper),
    (&["never", "exceeds"], Dir::Upper),
    (&["max"], Dir::Upper),
    (&["maximum"], Dir::Upper),
    (&["up", "to"], Dir::Upper),
    (&["within"], Dir::Upper),
    (&["inside"], Dir::Upper),
    (&["left", "of"], Dir::Upper),
    (&["right", "of"], Dir::Lower),
    (&["more", "positive", "than"], Dir::Lower),
    (&["more", "negative", "than"], Dir::Upper),
    (&["limited", "to"], Dir::Upper),
    (&["capped", "at"], Dir::Upper),
    (&["bounded", "by"], Dir::Upper),
    (&["at", "least"], Dir::Lower),
    (&["greater", "than"], Dir::Lower),
    (&["more", "than"], Dir::Lower),
    (&["larger", "than"], Dir::Lower),
    (&["higher", "than"], Dir::Lower),
    (&["bigger", "than"], Dir::Lower),
    (&["longer", "than"], Dir::Lower),
    (&["above"], Dir::Lower),
    (&["over"], Dir::Lower),
    (&["exceed"], Dir::Lower),
    (&["exceeds"], Dir::Lower),
    (&["exceeding"], Dir::Lower),
    (&["no", "less", "than"], Dir::Lower),
    (&["not", "less", "than"], Dir::Lower),
    (&["no", "lower", "than"], Dir::Lower),
    (&["no", "slower", "than"], Dir::Upper),
    (&["minimum"], Dir::Lower),
];

/// The comparison governing a number at local position `pos` whose unit ends at `end`:
/// the last comparison word or symbol between `from` and `pos`, or a trailing "or less" /
/// "or more".
fn direction(l: &[&Tok], from: usize, pos: usize, end: usize) -> Option<Dir> {
    let mut found = None;
    let mut k = from;
    while k < pos {
        let t = l[k];
        if t.is_sym('<') || t.is_sym('≤') {
            found = Some(Dir::Upper);
            k += 1;
            continue;
        }
        if t.is_sym('>') || t.is_sym('≥') {
            found = Some(Dir::Lower);
            k += 1;
            continue;
        }
        let mut best: Option<(usize, Dir)> = None;
        for (words, dir) in COMPARATORS {
            let len = words.len();
            if k + len > pos || best.is_some_and(|(bl, _)| bl >= len) {
                continue;
            }
            if words.iter().enumerate().all(|(o, w)| l[k + o].is_word(w)) {
                // "over-shoot" is the metric, not "over".
                if *words == ["over"] && l.get(k + 1).is_some_and(|t| t.is_word("shoot")) {
                    continue;
                }
                best = Some((len, *dir));
            }
        }
        if let Some((len, dir)) = best {
            found = Some(dir);
            k += len;
        } else {
            k += 1;
        }
    }
    if l.get(end).is_some_and(|t| t.is_word("or")) {
        match l.get(end + 1).and_then(|t| t.word()) {
            Some("less" | "lower" | "fewer" | "below" | "shorter" | "faster") => {
                return Some(Dir::Upper)
            }
            Some("more" | "higher" | "greater" | "above" | "longer") => return Some(Dir::Lower),
            _ => {}
        }
    }
    found
}

const PRIORITIES: &[(&[&str], Priority)] = &[
    (&["not", "critical"], Priority::Low),
    (&["not", "important"], Priority::Low),
    (&["less", "important"], Priority::Low),
    (&["low", "priority"], Priority::Low),
    (&["priority", "low"], Priority::Low),
    (&["lowest", "priority"], Priority::Low),
    (&["nice", "to", "have"], Priority::Low),
    (&["optional"], Priority::Low),
    (&["if", "possible"], Priority::Low),
    (&["medium", "priority"], Priority::Medium),
    (&["priority", "medium"], Priority::Medium),
    (&["moderate", "priority"], Priority::Medium),
    (&["normal", "priority"], Priority::Medium),
    (&["mid", "priority"], Priority::Medium),
    (&["high", "priority"], Priority::High),
    (&["priority", "high"], Priority::High),
    (&["top", "priority"], Priority::High),
    (&["highest", "priority"], Priority::High),
    (&["important"], Priority::High),
    (&["critical"], Priority::Critical),
    (&["critical", "priority"], Priority::Critical),
    (&["priority", "critical"], Priority::Critical),
    (&["crucial"], Priority::Critical),
    (&["mandatory"], Priority::Critical),
    (&["hard", "constraint"], Priority::Critical),
    (&["hard", "requirement"], Priority::Critical),
];

/// The priorities stated in the words of `l` (longest phrase first, no overlaps).
fn priorities(l: &[&Tok]) -> Vec<Priority> {
    let words: Vec<&str> = l.iter().filter_map(|t| t.word()).collect();
    let mut out = Vec::new();
    let mut k = 0;
    while k < words.len() {
        let mut best: Option<(usize, Priority)> = None;
        for (ws, pr) in PRIORITIES {
            let len = ws.len();
            if k + len > words.len() || best.is_some_and(|(bl, _)| bl >= len) {
                continue;
            }
            if ws.iter().enumerate().all(|(o, w)| words[k + o] == *w) {
                best = Some((len, *pr));
            }
        }
        if let Some((len, pr)) = best {
            out.push(pr);
            k += len;
        } else {
            k += 1;
        }
    }
    out
}

/// What a segment contributes before it is tied to a metric.
fn has_content(l: &[&Tok]) -> bool {
    !numbers(l).is_empty() || !priorities(l).is_empty()
}

struct Finding {
    requirement: Requirement,
    explicit: bool,
    phrase: String,
}

fn phrase_of(text: &str, toks: &[Tok], idx: &[usize]) -> String {
    match (idx.first(), idx.last()) {
        (Some(&a), Some(&b)) => text[toks[a].start..toks[b].end].trim().to_string(),
        _ => String::new(),
    }
}

fn fmt_unit(u: Unit) -> &'static str {
    match u {
        Unit::None => "no unit",
        Unit::Time(_) => "a time unit",
        Unit::Percent => "%",
        Unit::Points => "points",
        Unit::Db => "dB",
        Unit::PerSecond => "1/s",
        Unit::Other => "an unknown unit",
    }
}

fn read_segment(
    kind: RequirementKind,
    seg: &Segment,
    l: &[&Tok],
    phrase: &str,
) -> Result<Finding, AgentError> {
    let bad = |reason: String| AgentError::unreadable(phrase, reason);
    let name = kind.name();
    let mut items = numbers(l);
    // The settling criterion ("2 % criterion") is not a number of the requirement.
    if kind == RequirementKind::SettlingTime {
        let mut kept = Vec::new();
        for it in items {
            let crit = matches!(it.unit, Unit::Percent)
                && l.get(it.end).and_then(|t| t.word()).is_some_and(|w| {
                    matches!(w, "criterion" | "criteria" | "band" | "settling" | "rule")
                });
            if crit {
                if (it.value - 2.0).abs() > 1e-12 {
                    return Err(bad(format!(
                        "s2c checks the settling time with the 2 % criterion only, not {} %",
                        it.value
                    )));
                }
            } else {
                kept.push(it);
            }
        }
        items = kept;
    }
    let mut targets = Vec::new();
    let mut tols = Vec::new();
    for (k, it) in items.iter().enumerate() {
        let prev_end = if k == 0 { 0 } else { items[k - 1].end };
        let next_pos = items.get(k + 1).map_or(l.len(), |n| n.pos);
        if is_tolerance(l, it, prev_end, next_pos) {
            tols.push(*it);
        } else {
            targets.push(*it);
        }
    }
    let list = |v: &[NumItem]| {
        v.iter()
            .map(|i| format!("{}", i.value))
            .collect::<Vec<_>>()
            .join(", ")
    };
    if targets.len() > 1 {
        return Err(bad(format!(
            "several numbers ({}) for {name}; state one target",
            list(&targets)
        )));
    }
    if tols.len() > 1 {
        return Err(bad(format!(
            "several tolerances ({}) for {name}",
            list(&tols)
        )));
    }
    let pr = priorities(l);
    let priority = match pr.as_slice() {
        [] => None,
        [p0, rest @ ..] if rest.iter().all(|p| p == p0) => Some(*p0),
        _ => {
            return Err(bad(format!(
                "conflicting priorities for {name}: {}",
                pr.iter().map(|p| p.as_str()).collect::<Vec<_>>().join(", ")
            )))
        }
    };
    let tol = tols.first().copied();
    let (target, range_slack, explicit) = match targets.first() {
        Some(it) => {
            let (t, s) = read_target(kind, seg.negated, l, it, tol, &bad)?;
            (t, s, true)
        }
        None => match seg.qual {
            Some(q) => {
                let (t, s) = q.value();
                (t, Some(s), false)
            }
            None => {
                return Err(bad(format!(
                    "names {name} but gives no number (and no qualitative rule applies)"
                )))
            }
        },
    };
    let slack = match tol {
        Some(it) => Some(read_tolerance(kind, target, targets.first(), &it, &bad)?),
        None => range_slack,
    };
    let requirement =
        Requirement::new(kind, target, priority, slack).map_err(|e| bad(format!("{name}: {e}")))?;
    Ok(Finding {
        requirement,
        explicit,
        phrase: phrase.to_string(),
    })
}

/// Reads the target number: (target, slack from a range).
fn read_target(
    kind: RequirementKind,
    negated: bool,
    l: &[&Tok],
    it: &NumItem,
    tol: Option<NumItem>,
    bad: &dyn Fn(String) -> AgentError,
) -> Result<(f64, Option<f64>), AgentError> {
    let name = kind.name();
    // A missing unit is taken from the range's upper end or the tolerance where that is
    // the same kind of quantity ("2–3 s", "16 ± 2 s", "10 ± 2 %").
    let mut unit = it.unit;
    if unit == Unit::None {
        let other = it.hi.map(|h| h.1).or(tol.map(|t| t.unit));
        if let Some(u) = other {
            let same = match kind {
                RequirementKind::SettlingTime => matches!(u, Unit::Time(_)),
                RequirementKind::Overshoot => matches!(u, Unit::Percent | Unit::Points),
                _ => it.hi.is_some(),
            };
            if same {
                unit = u;
            }
        }
    }
    let conv = |v: f64| -> Result<f64, AgentError> {
        match (kind, unit) {
            (RequirementKind::SettlingTime, Unit::None) => Ok(v),
            (RequirementKind::SettlingTime, Unit::Time(f)) => Ok(v * f),
            (RequirementKind::Overshoot, Unit::Percent | Unit::Points) => Ok(v / 100.0),
            (RequirementKind::Overshoot, Unit::None) if v.abs() < 1.0 => Ok(v),
            (RequirementKind::Overshoot, Unit::None) => Err(bad(format!(
                "overshoot {v} has no unit: write {v} % or {} as a fraction",
                v / 100.0
            ))),
            (RequirementKind::HInfinityNorm, Unit::None) => Ok(v),
            (RequirementKind::HInfinityNorm, Unit::Db) => Ok(10f64.powf(v / 20.0)),
            (RequirementKind::DecayRate, Unit::None | Unit::PerSecond) => Ok(v),
            _ => Err(bad(format!("{name} cannot be given in {}", fmt_unit(unit)))),
        }
    };
    let mut lo = conv(it.value)?;
    let mut hi = match it.hi {
        Some((h, _)) => Some(conv(h)?),
        None => None,
    };
    if negated {
        check_pole_bound(l, it, lo, hi, bad)?;
        // A pole location: Re λ ≤ −x means a decay rate of at least x.
        lo = lo.abs();
        hi = hi.map(f64::abs);
    }
    if let Some(h) = hi {
        if !(h.is_finite() && lo.is_finite()) || h <= lo && !negated {
            return Err(bad(format!(
                "the range {} to {} for {name} is empty",
                it.value,
                it.hi.map_or(0.0, |x| x.0)
            )));
        }
        let (a, b) = if lo <= h { (lo, h) } else { (h, lo) };
        // Upper bounds: target a, slack b − a; the decay rate: target b, slack b − a.
        return Ok(if kind.is_lower_bound() {
            (b, Some(b - a))
        } else {
            (a, Some(b - a))
        });
    }
    let expected = if kind.is_lower_bound() && !negated {
        Dir::Lower
    } else {
        Dir::Upper
    };
    if let Some(d) = direction(l, 0, it.pos, it.end) {
        if d != expected {
            let (got, want) = match expected {
                Dir::Upper => ("a lower bound", "an upper bound (e.g. \"below\", \"<\")"),
                Dir::Lower => ("an upper bound", "a lower bound (e.g. \"at least\", \"≥\")"),
            };
            return Err(bad(format!(
                "the text asks for {got} on {name}, which s2c reads as {want}"
            )));
        }
    }
    Ok((lo, None))
}

/// A pole location bounds the real parts from above, at a negative number: "Re λ < −a",
/// "poles left of −a" (a decay rate of at least a). A bound at or right of the imaginary
/// axis ("Re λ < 0.5") does not ask for any decay, and a lower bound on the real parts
/// ("Re λ > −0.5", "poles right of −0.5") is not a decay requirement at all: both are
/// refused, saying which way the text bounds Re λ (before, both read as a decay rate of
/// 0.5, and the refusal of the second called it a lower bound on the decay rate).
fn check_pole_bound(
    l: &[&Tok],
    it: &NumItem,
    lo: f64,
    hi: Option<f64>,
    bad: &dyn Fn(String) -> AgentError,
) -> Result<(), AgentError> {
    let shown = |v: f64| format_significant(v, 6).replace('-', "−");
    if direction(l, 0, it.pos, it.end) == Some(Dir::Lower) {
        return Err(bad(format!(
            "the text asks for a lower bound on the real parts of the poles (Re λ > {v}, \
             poles right of {v}), which allows slow and unstable poles and is not a decay \
             requirement; s2c bounds the real parts from above: write Re λ < −a (poles left \
             of −a) for a decay rate of at least a",
            v = shown(lo)
        )));
    }
    let worst = hi.map_or(lo, |h| h.max(lo));
    if worst >= 0.0 {
        return Err(bad(format!(
            "Re λ < {} does not require the poles to be left of the imaginary axis, so it \
             does not require a decay rate; write Re λ < −a (poles left of −a, a negative \
             number) for a decay rate of at least a",
            shown(worst)
        )));
    }
    Ok(())
}

fn read_tolerance(
    kind: RequirementKind,
    target: f64,
    target_item: Option<&NumItem>,
    it: &NumItem,
    bad: &dyn Fn(String) -> AgentError,
) -> Result<f64, AgentError> {
    let name = kind.name();
    let v = it.value;
    let unit = match it.unit {
        Unit::None => target_item.map_or(Unit::None, |t| t.unit),
        u => u,
    };
    match (kind, unit) {
        (RequirementKind::Overshoot, Unit::Percent | Unit::Points) => Ok(v / 100.0),
        (RequirementKind::Overshoot, Unit::None) if v.abs() < 1.0 => Ok(v),
        (RequirementKind::Overshoot, _) => Err(bad(format!(
            "overshoot tolerance {v} needs % or points, or a fraction below 1"
        ))),
        (_, Unit::Percent) => Ok(v / 100.0 * target),
        (RequirementKind::SettlingTime, Unit::None) => Ok(v),
        (RequirementKind::SettlingTime, Unit::Time(f)) => Ok(v * f),
        (RequirementKind::HInfinityNorm, Unit::None) => Ok(v),
        (RequirementKind::DecayRate, Unit::None | Unit::PerSecond) => Ok(v),
        _ => Err(bad(format!(
            "a {name} tolerance cannot be given in {}",
            fmt_unit(unit)
        ))),
    }
}

fn parse_requirements(text: &str) -> Result<Requirements, AgentError> {
    let toks = tokenize(text);
    let mut segs = segments(&toks);
    // Orphan pieces (no metric) with a number or a priority belong to the requirement
    // before them, or, at the start, to the one after.
    let mut merged: Vec<Segment> = Vec::new();
    let mut pending: Vec<usize> = Vec::new();
    for seg in segs.drain(..) {
        if seg.kind.is_none() {
            let l: Vec<&Tok> = seg.toks.iter().map(|&i| &toks[i]).collect();
            if !has_content(&l) {
                continue;
            }
            match merged.last_mut() {
                Some(prev) => prev.toks.extend(seg.toks),
                None => pending.extend(seg.toks),
            }
            continue;
        }
        let mut seg = seg;
        // "Disturbance rejection: H-inf norm at most 20": a heading naming the metric
        // without a number joins the piece after it about the same metric.
        if let Some(prev) = merged.last_mut() {
            let l: Vec<&Tok> = prev.toks.iter().map(|&i| &toks[i]).collect();
            if prev.kind == seg.kind && prev.qual.is_none() && numbers(&l).is_empty() {
                prev.toks.extend(seg.toks);
                prev.qual = seg.qual;
                prev.negated |= seg.negated;
                continue;
            }
        }
        if !pending.is_empty() {
            let mut t = std::mem::take(&mut pending);
            t.extend(seg.toks);
            seg.toks = t;
        }
        merged.push(seg);
    }
    if !pending.is_empty() {
        let phrase = phrase_of(text, &toks, &pending);
        return Err(AgentError::unreadable(
            phrase,
            "no metric is named: s2c reads H-infinity norm, settling time, overshoot and decay rate",
        ));
    }
    if merged.is_empty() {
        let mut phrase: String = text.trim().chars().take(200).collect();
        if text.trim().chars().count() > 200 {
            phrase.push('…');
        }
        return Err(AgentError::unreadable(
            phrase,
            "no requirement found: s2c reads H-infinity norm, settling time, overshoot and decay rate",
        ));
    }
    let mut findings: Vec<(RequirementKind, Finding)> = Vec::new();
    for seg in &merged {
        let phrase = phrase_of(text, &toks, &seg.toks);
        let l: Vec<&Tok> = seg.toks.iter().map(|&i| &toks[i]).collect();
        match seg.kind {
            Some(MKind::Unsupported(what)) => {
                return Err(AgentError::unreadable(
                    phrase,
                    format!("s2c cannot check the {what}; it reads H-infinity norm, settling time, overshoot and decay rate"),
                ))
            }
            Some(MKind::Req(kind)) => {
                let f = read_segment(kind, seg, &l, &phrase)?;
                findings.push((kind, f));
            }
            None => {}
        }
    }
    let mut reqs = Vec::new();
    for kind in RequirementKind::ALL {
        let all: Vec<&Finding> = findings
            .iter()
            .filter(|(k, _)| *k == kind)
            .map(|(_, f)| f)
            .collect();
        let explicit: Vec<&&Finding> = all.iter().filter(|f| f.explicit).collect();
        let chosen = match explicit.as_slice() {
            [] => all.first().copied(),
            [one, rest @ ..] => {
                if let Some(other) = rest.iter().find(|f| f.requirement != one.requirement) {
                    return Err(AgentError::unreadable(
                        format!("{}; {}", one.phrase, other.phrase),
                        format!("two different {} requirements", kind.name()),
                    ));
                }
                Some(**one)
            }
        };
        if let Some(f) = chosen {
            reqs.push(f.requirement.clone());
        }
    }
    Ok(Requirements::new(reqs)?)
}
