//! The rule-based SpecInt against the paper's NN1 output, the experiment's frozen table,
//! phrasing variants, refusals and random junk.

use approx::assert_relative_eq;
use proptest::prelude::*;
use s2c_adapt::{Priority, RequirementKind, Requirements};
use s2c_agent::{experiment_sentence, AgentError, RuleBasedInterpreter};

use crate::common::{NN1, NN1_PAPER_REPLY};

fn parse(text: &str) -> Result<Requirements, AgentError> {
    RuleBasedInterpreter.parse(text)
}

/// (target, slack, priority) of one requirement, or a panic naming the text.
fn get(r: &Requirements, k: RequirementKind) -> (f64, f64, Priority) {
    let q = r.get(k).unwrap_or_else(|| panic!("no {k} in {r:?}"));
    (q.target(), q.slack(), q.priority())
}

#[test]
fn nn1_sentence_gives_the_papers_specint_values() {
    let got = parse(NN1).unwrap();
    let want = Requirements::from_json(NN1_PAPER_REPLY).unwrap();
    // Exact: the defaults of docs/method.md §7 are chosen to reproduce the paper's JSON.
    assert_eq!(got, want);
    let (t, s, p) = get(&got, RequirementKind::SettlingTime);
    assert_relative_eq!(t, 16.0);
    assert_relative_eq!(s, 2.0);
    assert_eq!(p, Priority::Medium);
    let (t, s, p) = get(&got, RequirementKind::Overshoot);
    assert_relative_eq!(t, 0.1);
    assert_relative_eq!(s, 0.05);
    assert_eq!(p, Priority::High);
    let (t, s, p) = get(&got, RequirementKind::HInfinityNorm);
    assert_relative_eq!(t, 20.0);
    assert_relative_eq!(s, 2.0);
    assert_eq!(p, Priority::High);
    let (t, s, p) = get(&got, RequirementKind::DecayRate);
    assert_relative_eq!(t, 0.25);
    assert_relative_eq!(s, 0.0);
    assert_eq!(p, Priority::Medium);
}

/// The frozen table of docs/experiment.md ("Requirements for each problem"), copied
/// verbatim; `frozen_table_copy_matches_experiment_md` checks the copy against the document.
const FROZEN: &str = "\
| as-stated | NN2 | 1.531 | 1.218 | 2.2 | 2.6 | 0.325 | 1.5 |
| as-stated | AC5 | 8.411e+04 | 0.8513 | 1.2e+05 | 3.7 | 0.4625 | 1.054 |
| as-stated | REA2 | 0.5736 | 4.092 | 0.81 | 0.76 | 0.095 | 5.132 |
| as-stated | NN1 | 14.32 | 0.1982 | 20 | 16 | 2 | 0.25 |
| as-stated | NN3 | 5.512 | 1.547 | 7.8 | 2 | 0.25 | 1.95 |
| as-stated | NN4 | 1.307 | 1.109 | 1.9 | 2.8 | 0.35 | 1.393 |
| as-stated | NN8 | 2.502 | 1.161 | 3.6 | 2.7 | 0.3375 | 1.444 |
| as-stated | HE1 | 0.07454 | 0.2979 | 0.11 | 10 | 1.25 | 0.39 |
| as-stated | HE2 | 2.576 | 0.9745 | 3.7 | 3.2 | 0.4 | 1.219 |
| as-stated | DIS2 | 0.9761 | 1.675 | 1.4 | 1.9 | 0.2375 | 2.053 |
| as-stated | DIS5 | 1.66 | 0.06749 | 2.4 | 46 | 5.75 | 0.08478 |
| as-stated | AC4 | 0.6622 | 7.725 | 0.93 | 0.4 | 0.05 | 9.75 |
| as-stated | AC15 | 18.02 | 0.4627 | 26 | 6.7 | 0.8375 | 0.5821 |
| as-stated | AC17 | 6.612 | 0.7339 | 9.3 | 4.3 | 0.5375 | 0.907 |
| as-stated | HF2D12 | 1.038e+06 | 0.9647 | 1.5e+06 | 3.2 | 0.4 | 1.219 |
| as-stated | HF2D13 | 1.015e+05 | 1.77 | 1.5e+05 | 1.8 | 0.225 | 2.167 |
| as-stated | HF2D14 | 5.271e+05 | 2.204 | 7.4e+05 | 1.4 | 0.175 | 2.786 |
| as-stated | HF2D18 | 93.15 | 0.1796 | 140 | 17 | 2.125 | 0.2294 |
| paper | NN2 | 1.68 | 2.084 | 2.4 | 1.5 | 0.1875 | 2.6 |
| paper | AC5 | 29.65 | 0.06168 | 42 | 51 | 6.375 | 0.07647 |
| paper | NN8 | — | — | — | — | — | — (Tustin undefined: eigenvalue at z = −1) |
| paper | DIS5 | 1.66 | 0.06749 | 2.4 | 46 | 5.75 | 0.08478 |
";

struct Row {
    reading: String,
    name: String,
    cells: Vec<String>, // γ*, α_BRL, γ_req, T_req, tol, α_req
}

fn rows(table: &str) -> Vec<Row> {
    table
        .lines()
        .filter(|l| l.starts_with("| as-stated |") || l.starts_with("| paper |"))
        .map(|l| {
            let c: Vec<String> = l
                .trim()
                .trim_matches('|')
                .split('|')
                .map(|s| s.trim().to_string())
                .collect();
            Row {
                reading: c[0].clone(),
                name: c[1].clone(),
                cells: c[2..].to_vec(),
            }
        })
        .collect()
}

#[test]
fn frozen_table_copy_matches_experiment_md() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/experiment.md");
    // The document is in the repository, so a missing file is a failure, not a skip.
    let doc = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let a: Vec<String> = rows(&doc).iter().map(|r| r.cells.join("|")).collect();
    let b: Vec<String> = rows(FROZEN).iter().map(|r| r.cells.join("|")).collect();
    assert_eq!(a, b, "the frozen table in docs/experiment.md changed");
}

/// Each row's template sentence (docs/experiment.md, numbers printed with up to 4 significant
/// digits) must give the row's numbers: γ_req (high, slack 10 %), T_req with slack tol
/// (medium), overshoot 0.10 (high, slack 0.05), α_req (medium, slack 0). Tolerance: the
/// table prints at most 4 significant digits, so the parsed values must equal the printed
/// numbers to 1e-12 relative.
#[test]
fn experiment_template_sentences_give_the_frozen_table() {
    let mut checked = 0;
    for row in rows(FROZEN) {
        let num = |i: usize| row.cells[i].parse::<f64>();
        let (Ok(g), Ok(t), Ok(tol), Ok(a)) = (num(2), num(3), num(4), num(5)) else {
            // The NN8 paper row has no numbers (Tustin undefined): nothing to parse.
            assert_eq!(row.name, "NN8");
            assert_eq!(row.reading, "paper");
            continue;
        };
        let text = experiment_sentence(&row.name, t, tol, g, a);
        let r = parse(&text).unwrap_or_else(|e| panic!("{}: {e}\n{text}", row.name));
        let (ht, hs, hp) = get(&r, RequirementKind::HInfinityNorm);
        assert_relative_eq!(ht, g, max_relative = 1e-12);
        assert_relative_eq!(hs, 0.1 * g, max_relative = 1e-12);
        assert_eq!(hp, Priority::High);
        let (tt, ts, tp) = get(&r, RequirementKind::SettlingTime);
        assert_relative_eq!(tt, t, max_relative = 1e-12);
        assert_relative_eq!(ts, tol, max_relative = 1e-12);
        assert_eq!(tp, Priority::Medium);
        let (ot, os, op) = get(&r, RequirementKind::Overshoot);
        assert_relative_eq!(ot, 0.1, max_relative = 1e-12);
        assert_relative_eq!(os, 0.05, max_relative = 1e-12);
        assert_eq!(op, Priority::High);
        let (at, as_, ap) = get(&r, RequirementKind::DecayRate);
        assert_relative_eq!(at, a, max_relative = 1e-12);
        assert_relative_eq!(as_, 0.0);
        assert_eq!(ap, Priority::Medium);
        // The same sentence with the table's own spelling of the numbers (1.2e+05).
        let literal = text.replace(
            &format!("less than {})", s2c_agent::format_significant(g, 4)),
            &format!("less than {})", row.cells[2]),
        );
        let r2 = parse(&literal).unwrap_or_else(|e| panic!("{}: {e}\n{literal}", row.name));
        assert_eq!(r2, r, "{}", row.name);
        checked += 1;
    }
    // 18 as-stated rows and 3 paper rows with numbers.
    assert_eq!(checked, 21);
}

#[test]
fn template_numbers_keep_four_significant_digits() {
    // docs/experiment.md: "every number is printed with up to 4 significant digits".
    let s = experiment_sentence("AC5", 3.7, 0.4625, 1.2e5, 3.9 / 3.7);
    assert!(
        s.contains("target 3.7 seconds with 0.4625s tolerance"),
        "{s}"
    );
    assert!(s.contains("less than 120000)"), "{s}");
    assert!(s.contains("α ≥ 1.054."), "{s}");
}

/// Phrasing variants: (text, kind, target, slack, priority). Expected values follow the
/// module's documented rules (units to seconds/fractions, docs/method.md §7 defaults).
#[test]
fn phrasing_variants() {
    use Priority::*;
    use RequirementKind::*;
    let cases: &[(&str, RequirementKind, f64, f64, Priority)] = &[
        ("settling time under 3 s", SettlingTime, 3.0, 0.0, Medium),
        (
            "settle within 16 seconds with 2s tolerance",
            SettlingTime,
            16.0,
            2.0,
            Medium,
        ),
        ("Settling time ≤ 500 ms", SettlingTime, 0.5, 0.0, Medium),
        ("settling time <= 2 min", SettlingTime, 120.0, 0.0, Medium),
        (
            "The loop must settle in less than 4.5 sec (high priority)",
            SettlingTime,
            4.5,
            0.0,
            High,
        ),
        ("T_s < 3 s, critical", SettlingTime, 3.0, 0.0, Critical),
        (
            "settling time of 10 s ± 1 s",
            SettlingTime,
            10.0,
            1.0,
            Medium,
        ),
        ("settling time 2–3 s", SettlingTime, 2.0, 1.0, Medium),
        (
            "settling time between 2 and 4 seconds",
            SettlingTime,
            2.0,
            2.0,
            Medium,
        ),
        (
            "3 s or less settling time with a tolerance of 10%",
            SettlingTime,
            3.0,
            0.3,
            Medium,
        ),
        (
            "settling time (2% criterion) below 5 s",
            SettlingTime,
            5.0,
            0.0,
            Medium,
        ),
        ("overshoot less than 10%", Overshoot, 0.1, 0.05, High),
        ("Overshoot < 5 percent", Overshoot, 0.05, 0.05, High),
        ("overshoot must not exceed 0.2", Overshoot, 0.2, 0.05, High),
        (
            "max overshoot 15 % with 2 points of slack",
            Overshoot,
            0.15,
            0.02,
            High,
        ),
        ("overshoot ≤ 8%, low priority", Overshoot, 0.08, 0.05, Low),
        ("10% overshoot at most", Overshoot, 0.1, 0.05, High),
        ("H-infinity norm below 20", HInfinityNorm, 20.0, 2.0, High),
        ("γ < 20", HInfinityNorm, 20.0, 2.0, High),
        ("gamma <= 1.5e3", HInfinityNorm, 1500.0, 150.0, High),
        (
            "H∞ norm less than 2 with slack 0.1",
            HInfinityNorm,
            2.0,
            0.1,
            High,
        ),
        (
            "disturbance rejection: H-inf norm at most 120,000",
            HInfinityNorm,
            120_000.0,
            12_000.0,
            High,
        ),
        (
            "‖T_zw‖∞ < 1.2×10^5 (medium priority)",
            HInfinityNorm,
            1.2e5,
            1.2e4,
            Medium,
        ),
        (
            "H-infinity norm below 20 dB",
            HInfinityNorm,
            10.0,
            1.0,
            High,
        ),
        ("decay rate α ≥ 0.25", DecayRate, 0.25, 0.0, Medium),
        (
            "decay rate of at least 0.5 1/s",
            DecayRate,
            0.5,
            0.0,
            Medium,
        ),
        ("alpha >= 2 s^-1, high priority", DecayRate, 2.0, 0.0, High),
        (
            "all closed-loop poles with real part below −0.4",
            DecayRate,
            0.4,
            0.0,
            Medium,
        ),
        ("poles left of -1.5", DecayRate, 1.5, 0.0, Medium),
        ("a fast response", SettlingTime, 2.0, 1.0, Medium),
        ("smooth response, critical", Overshoot, 0.05, 0.05, Critical),
        (
            "strongly reject disturbances",
            HInfinityNorm,
            1.5,
            0.5,
            High,
        ),
        (
            "fast settling time (target 16 seconds)",
            SettlingTime,
            16.0,
            0.0,
            Medium,
        ),
    ];
    assert!(cases.len() >= 20);
    for (text, kind, t, s, p) in cases {
        let r = parse(text).unwrap_or_else(|e| panic!("{text:?}: {e}"));
        assert_eq!(r.iter().count(), 1, "{text:?} → {r:?}");
        let (gt, gs, gp) = get(&r, *kind);
        assert_relative_eq!(gt, *t, max_relative = 1e-12);
        assert_relative_eq!(gs, *s, max_relative = 1e-12, epsilon = 1e-15);
        assert_eq!(gp, *p, "{text:?}");
    }
}

/// The NN1 sentence as it stands in the paper's LaTeX source (s2c-paper.tex, line 361).
#[test]
fn nn1_latex_source_reads_like_the_unicode_sentence() {
    let latex = r"\textit{``Design a robust H-infinity controller for the NN1 system with the following requirements: Minimize overshoot (target less than 10\%, high priority); Fast settling time (target 16 seconds with 2s tolerance); Good disturbance rejection (H-infinity norm less than 20); Ensure adequate stability margins with decay rate $\alpha \geq 0.25$.''}";
    assert_eq!(parse(latex).unwrap(), parse(NN1).unwrap());
}

#[test]
fn number_words_and_abbreviations() {
    let r = parse("overshoot under ten percent; settling within three seconds").unwrap();
    assert_relative_eq!(get(&r, RequirementKind::Overshoot).0, 0.1);
    assert_relative_eq!(get(&r, RequirementKind::SettlingTime).0, 3.0);
    let r = parse("OS < 5%, Ts < 2 s, Hinf norm < 4.5").unwrap();
    assert_relative_eq!(get(&r, RequirementKind::Overshoot).0, 0.05);
    assert_relative_eq!(get(&r, RequirementKind::SettlingTime).0, 2.0);
    assert_relative_eq!(get(&r, RequirementKind::HInfinityNorm).0, 4.5);
    // A number word without a unit is not a number ("the one with ...").
    let (_, reason) = unreadable("settling time of the one design");
    assert!(reason.contains("no number"), "{reason}");
}

#[test]
fn several_requirements_in_one_clause_and_word_order() {
    let r = parse("settling time under 3 s and overshoot below 5%, with H∞ norm < 4").unwrap();
    assert_relative_eq!(get(&r, RequirementKind::SettlingTime).0, 3.0);
    assert_relative_eq!(get(&r, RequirementKind::Overshoot).0, 0.05);
    assert_relative_eq!(get(&r, RequirementKind::HInfinityNorm).0, 4.0);
    let r = parse("Overshoot: below 10%. Settling time: 8 s, high priority.").unwrap();
    assert_relative_eq!(get(&r, RequirementKind::Overshoot).0, 0.1);
    let ts = get(&r, RequirementKind::SettlingTime);
    assert_relative_eq!(ts.0, 8.0);
    assert_eq!(ts.2, Priority::High);
    let r = parse("High priority: decay rate at least 0.3").unwrap();
    assert_eq!(get(&r, RequirementKind::DecayRate).2, Priority::High);
    let r = parse("1) overshoot below 10% 2) settling time below 5 s").unwrap();
    assert_relative_eq!(get(&r, RequirementKind::Overshoot).0, 0.1);
    assert_relative_eq!(get(&r, RequirementKind::SettlingTime).0, 5.0);
    let r = parse("- overshoot below 10%\n- settling time below 5 s\n- γ < 2").unwrap();
    assert_eq!(r.iter().count(), 3);
    // Two qualitative words: the paper's rules for both.
    let r = parse("fast and smooth").unwrap();
    assert_relative_eq!(get(&r, RequirementKind::SettlingTime).0, 2.0);
    assert_relative_eq!(get(&r, RequirementKind::Overshoot).0, 0.05);
    // "fast" before another metric qualifies that metric, not the settling time.
    let r = parse("fast decay rate of at least 2").unwrap();
    assert!(r.get(RequirementKind::SettlingTime).is_none());
    // Explicit numbers win over a qualitative word elsewhere in the text.
    let r = parse("Fast response. Settling time below 7 s.").unwrap();
    assert_relative_eq!(get(&r, RequirementKind::SettlingTime).0, 7.0);
    assert_relative_eq!(get(&r, RequirementKind::SettlingTime).1, 0.0);
}

fn unreadable(text: &str) -> (String, String) {
    match parse(text) {
        Err(AgentError::Unreadable { phrase, reason }) => (phrase, reason),
        other => panic!("{text:?}: expected Unreadable, got {other:?}"),
    }
}

#[test]
fn unreadable_text_is_an_error_quoting_the_phrase() {
    let (p, _) = unreadable("make it work nicely please");
    assert_eq!(p, "make it work nicely please");
    let (p, r) = unreadable("overshoot below 10%; bandwidth above 5 rad/s");
    assert_eq!(p, "bandwidth above 5 rad/s");
    assert!(r.contains("bandwidth"), "{r}");
    let (p, r) = unreadable("settling time under 3 s; overshoot should be small");
    assert_eq!(p, "overshoot should be small");
    assert!(r.contains("no number"), "{r}");
    let (p, r) = unreadable("overshoot below 10");
    assert_eq!(p, "overshoot below 10");
    assert!(r.contains("no unit"), "{r}");
    let (p, r) = unreadable("settling time above 3 s");
    assert_eq!(p, "settling time above 3 s");
    assert!(r.contains("lower bound"), "{r}");
    let (p, _) = unreadable("decay rate below 0.2");
    assert_eq!(p, "decay rate below 0.2");
    let (p, r) = unreadable("settling time between 3 or 4 or 5 s");
    assert!(p.contains("settling time"));
    assert!(r.contains("several numbers"), "{r}");
    let (_, r) = unreadable("overshoot below 150%");
    assert!(r.contains("fraction"), "{r}");
    let (p, r) = unreadable("settling time below 3 s. settling time below 5 s.");
    assert!(p.contains("3 s") && p.contains("5 s"), "{p}");
    assert!(r.contains("two different"), "{r}");
    let (p, _) = unreadable("phase margin of 45 degrees");
    assert_eq!(p, "phase margin of 45 degrees");
    let (p, _) = unreadable("H-infinity norm below 20 Hz");
    assert_eq!(p, "H-infinity norm below 20 Hz");
    let (_, r) = unreadable("settling time under 3 s (5% criterion)");
    assert!(r.contains("2 % criterion"), "{r}");
    let (p, _) = unreadable("   ");
    assert_eq!(p, "");
    // The error text quotes the phrase.
    let e = parse("rise time under 1 s").unwrap_err().to_string();
    assert!(e.contains("\"rise time under 1 s\""), "{e}");
}

#[test]
fn preamble_words_alone_are_not_requirements() {
    // "H-infinity controller" names the method, not a bound.
    let (p, r) = unreadable("Design a robust H-infinity controller for the NN1 system.");
    assert!(p.starts_with("Design a robust"), "{p}");
    assert!(r.contains("no requirement"), "{r}");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    /// The template sentence gives back the numbers it prints, for any magnitudes
    /// (reference: the printed 4-significant-digit decimal, parsed by Rust's `f64` parser).
    #[test]
    fn template_round_trip(t in 0.01f64..500.0, g_exp in -3i32..7, g_m in 1.0f64..9.99,
                           a in 0.001f64..50.0) {
        let g = g_m * 10f64.powi(g_exp);
        let tol = 0.125 * t;
        let text = experiment_sentence("X", t, tol, g, a);
        let r = parse(&text).unwrap();
        let printed = |x: f64| s2c_agent::format_significant(x, 4).parse::<f64>().unwrap();
        prop_assert_eq!(get(&r, RequirementKind::SettlingTime).0.to_bits(), printed(t).to_bits());
        prop_assert_eq!(get(&r, RequirementKind::SettlingTime).1.to_bits(), printed(tol).to_bits());
        prop_assert_eq!(get(&r, RequirementKind::HInfinityNorm).0.to_bits(), printed(g).to_bits());
        prop_assert_eq!(get(&r, RequirementKind::DecayRate).0.to_bits(), printed(a).to_bits());
        // Four significant digits: the printed value is within 5e-4 relative of x.
        for x in [t, tol, g, a] {
            prop_assert!((printed(x) - x).abs() <= 5e-4 * x, "{} → {}", x, printed(x));
        }
    }

    /// Junk never panics; it parses or gives an error.
    #[test]
    fn junk_never_panics(s in "\\PC{0,80}") {
        let _ = parse(&s);
    }

    /// Junk built from the parser's own vocabulary never panics either, and every
    /// success has valid requirements.
    #[test]
    fn vocabulary_junk_never_panics(words in proptest::collection::vec(prop_oneof![
        Just("settling"), Just("time"), Just("overshoot"), Just("H-infinity"), Just("norm"),
        Just("γ"), Just("α"), Just("≥"), Just("<"), Just("below"), Just("at least"),
        Just("%"), Just("s"), Just("ms"), Just("dB"), Just("±"), Just("tolerance"),
        Just("high priority"), Just("critical"), Just("fast"), Just("smooth"), Just(","),
        Just(";"), Just("("), Just(")"), Just("-"), Just("–"), Just("between"), Just("and"),
        Just("to"), Just("poles"), Just("left of"), Just("1e999"), Just("-0"), Just("0"),
        Just("3"), Just("0.25"), Just("10"), Just("120,000"), Just("1.2×10^5"), Just("1/s"),
    ], 0..16)) {
        let text = words.join(" ");
        if let Ok(r) = parse(&text) {
            for q in r.iter() {
                prop_assert!(q.target().is_finite() && q.target() > 0.0, "{text:?}");
                prop_assert!(q.slack().is_finite() && q.slack() >= 0.0, "{text:?}");
            }
        }
    }
}

/// An advisor that declares a change limit, to check that every pointer forwards it.
struct Declares(f64);

impl s2c_agent::DesignAdvisor for Declares {
    fn advise(&self, r: &s2c_agent::AdviceRequest<'_>) -> Result<s2c_agent::Advice, AgentError> {
        s2c_agent::HeuristicAdvisor::default().advise(r)
    }

    fn name(&self) -> String {
        "declares".into()
    }

    fn change_limit(&self, _iteration: u32) -> Option<f64> {
        Some(self.0)
    }
}

#[test]
fn boxed_and_borrowed_advisors_forward_the_declared_change_limit() {
    use s2c_agent::DesignAdvisor;
    let d = Declares(0.8);
    let boxed: Box<dyn DesignAdvisor> = Box::new(Declares(0.8));
    let by_ref: &dyn DesignAdvisor = &d;
    // The default trait method would answer None (the band limit) for a pointer that
    // does not forward, and the loop would silently clamp a search's measured steps.
    assert_eq!(boxed.change_limit(1), Some(0.8));
    assert_eq!(by_ref.change_limit(1), Some(0.8));
    let nested: Box<&dyn DesignAdvisor> = Box::new(&d);
    assert_eq!(nested.change_limit(2), Some(0.8));
    assert_eq!(s2c_agent::HeuristicAdvisor::default().change_limit(1), None);
}

#[test]
fn time_units_are_converted_and_other_units_refused() {
    // Before: "1 hour", "1 day" were read as 1 s, "500 ns" and "50 µs" as 500 s and 50 s,
    // and "3 weeks", "2 years", "3 kg" as seconds too (issue "hardening", SpecInt).
    for (text, seconds) in [
        ("settling time 1 hour", 3600.0),
        ("settling time under 2 h", 7200.0),
        ("settling time below 1.5 hours", 5400.0),
        ("settling time 1 day", 86_400.0),
        ("settling time 500 ns", 5e-7),
        ("settling time 500 us", 5e-4),
        ("settling time 50 µs", 5e-5),
        ("settling time 250 ms", 0.25),
        ("settling time 2 min", 120.0),
        ("settling time below 16 s", 16.0),
    ] {
        let r = parse(text).unwrap_or_else(|e| panic!("{text}: {e}"));
        let (t, _, _) = get(&r, RequirementKind::SettlingTime);
        assert_relative_eq!(t, seconds, max_relative = 1e-12);
    }
    for text in [
        "settling time 3 weeks",
        "settling time 2 years",
        "settling time 3 kg",
    ] {
        let e = parse(text).unwrap_err().to_string();
        assert!(e.contains("unknown unit"), "{text}: {e}");
        assert!(e.contains(text), "the refusal quotes the clause: {e}");
    }
}

#[test]
fn pole_locations_are_read_with_their_direction() {
    // Before: "Re λ < 0.5" and "poles right of −0.5" became a decay rate of 0.5, and the
    // refusal of "Re λ > −0.5" called it a lower bound on the decay rate (issue
    // "hardening", SpecInt). ASCII '-' and Unicode '−' are the same minus.
    for (text, a) in [
        ("poles left of −0.5", 0.5),
        ("poles left of -2", 2.0),
        ("all poles to the left of −1.5", 1.5),
        ("Re λ < −0.5", 0.5),
        ("Re λ <= -0.25", 0.25),
        ("real parts below -0.5", 0.5),
        ("closed-loop eigenvalues with real parts less than −3", 3.0),
        ("spectral abscissa at most -0.1", 0.1),
    ] {
        let r = parse(text).unwrap_or_else(|e| panic!("{text}: {e}"));
        let (t, s, _) = get(&r, RequirementKind::DecayRate);
        assert_relative_eq!(t, a, max_relative = 1e-12);
        assert_relative_eq!(s, 0.0);
    }
    // Not a decay requirement: a bound at or right of the imaginary axis, or a lower
    // bound on the real parts. Each refusal says which way the text bounds Re λ.
    for (text, says) in [
        ("Re λ < 0.5", "does not require"),
        ("poles left of 0.5", "does not require"),
        ("real parts below 0", "does not require"),
        ("poles right of −0.5", "lower bound on the real parts"),
        (
            "poles to the right of -0.5",
            "lower bound on the real parts",
        ),
        ("Re λ > −0.5", "lower bound on the real parts"),
        ("real parts above -1", "lower bound on the real parts"),
    ] {
        let e = parse(text).unwrap_err().to_string();
        assert!(e.contains(says), "{text}: {e}");
        assert!(e.contains(text), "the refusal quotes the clause: {e}");
        // The refusal never calls a bound on Re λ one on the decay rate the other way.
        assert!(!e.contains("lower bound on decay_rate"), "{text}: {e}");
    }
}
