//! SpecInt as a table: phrase → the requirements read, or the refusal (issue
//! "hardening", at least 60 phrasings). Time units, percent, pole locations, H∞ and decay
//! wording, priorities and slack, and what is refused. One row per phrasing; a failure
//! names the row.

use approx::relative_eq;
use s2c_adapt::Priority::{self, Critical, High, Low, Medium};
use s2c_adapt::RequirementKind::{self, DecayRate, HInfinityNorm, Overshoot, SettlingTime};
use s2c_agent::RuleBasedInterpreter;

use crate::common::NN1;

/// What a phrase must give.
enum Expect {
    /// Exactly these requirements: (kind, target, slack, priority).
    Reads(&'static [(RequirementKind, f64, f64, Priority)]),
    /// A refusal whose message contains this text (and quotes the phrase).
    Refused(&'static str),
}
use Expect::{Reads, Refused};

const TABLE: &[(&str, Expect)] = &[
    // Time units (ns … days; others refused).
    (
        "settling time below 500 ns",
        Reads(&[(SettlingTime, 5e-7, 0.0, Medium)]),
    ),
    (
        "settling time below 20 µs",
        Reads(&[(SettlingTime, 2e-5, 0.0, Medium)]),
    ),
    (
        "settling time below 20 us",
        Reads(&[(SettlingTime, 2e-5, 0.0, Medium)]),
    ),
    (
        "settle within 250 ms",
        Reads(&[(SettlingTime, 0.25, 0.0, Medium)]),
    ),
    (
        "settling time under 3 s",
        Reads(&[(SettlingTime, 3.0, 0.0, Medium)]),
    ),
    (
        "settling time under 3 seconds",
        Reads(&[(SettlingTime, 3.0, 0.0, Medium)]),
    ),
    (
        "settling time at most 2 min",
        Reads(&[(SettlingTime, 120.0, 0.0, Medium)]),
    ),
    (
        "settling time at most 1.5 h",
        Reads(&[(SettlingTime, 5400.0, 0.0, Medium)]),
    ),
    (
        "settling time below 2 hours",
        Reads(&[(SettlingTime, 7200.0, 0.0, Medium)]),
    ),
    (
        "settling time below 1 hour",
        Reads(&[(SettlingTime, 3600.0, 0.0, Medium)]),
    ),
    (
        "settling time below 2 days",
        Reads(&[(SettlingTime, 172_800.0, 0.0, Medium)]),
    ),
    (
        "settling time below 1 day",
        Reads(&[(SettlingTime, 86_400.0, 0.0, Medium)]),
    ),
    ("settling time below 3 weeks", Refused("unknown unit")),
    ("settling time below 2 years", Refused("unknown unit")),
    ("settling time below 3 kg", Refused("unknown unit")),
    // Settling slack, ranges, direction, qualitative words.
    (
        "settling time 16 s with 2 s tolerance",
        Reads(&[(SettlingTime, 16.0, 2.0, Medium)]),
    ),
    (
        "settling time 16 ± 2 s",
        Reads(&[(SettlingTime, 16.0, 2.0, Medium)]),
    ),
    (
        "settling time between 2 and 3 s",
        Reads(&[(SettlingTime, 2.0, 1.0, Medium)]),
    ),
    (
        "settling time 2–3 s",
        Reads(&[(SettlingTime, 2.0, 1.0, Medium)]),
    ),
    ("settling time above 3 s", Refused("lower bound")),
    ("fast settling", Reads(&[(SettlingTime, 2.0, 1.0, Medium)])),
    (
        "fast settling time (target 16 seconds)",
        Reads(&[(SettlingTime, 16.0, 0.0, Medium)]),
    ),
    ("settling time", Refused("gives no number")),
    // Overshoot and percent.
    (
        "overshoot below 10%",
        Reads(&[(Overshoot, 0.1, 0.05, High)]),
    ),
    (
        "overshoot under ten percent",
        Reads(&[(Overshoot, 0.1, 0.05, High)]),
    ),
    (
        "overshoot at most 5 percent",
        Reads(&[(Overshoot, 0.05, 0.05, High)]),
    ),
    (
        "overshoot below 0.1",
        Reads(&[(Overshoot, 0.1, 0.05, High)]),
    ),
    ("overshoot below 10", Refused("has no unit")),
    (
        "overshoot below 10 % with 2 % tolerance",
        Reads(&[(Overshoot, 0.1, 0.02, High)]),
    ),
    ("smooth response", Reads(&[(Overshoot, 0.05, 0.05, High)])),
    (
        r"overshoot less than 10\%",
        Reads(&[(Overshoot, 0.1, 0.05, High)]),
    ),
    (
        "overshoot below 10%, critical",
        Reads(&[(Overshoot, 0.1, 0.05, Critical)]),
    ),
    (
        "overshoot below 10%, low priority",
        Reads(&[(Overshoot, 0.1, 0.05, Low)]),
    ),
    (
        "overshoot below 10% (nice to have)",
        Reads(&[(Overshoot, 0.1, 0.05, Low)]),
    ),
    // H∞ wording.
    (
        "H-infinity norm less than 20",
        Reads(&[(HInfinityNorm, 20.0, 2.0, High)]),
    ),
    (
        "H∞ norm below 20",
        Reads(&[(HInfinityNorm, 20.0, 2.0, High)]),
    ),
    (
        "‖T_zw‖∞ < 1.2×10^5",
        Reads(&[(HInfinityNorm, 1.2e5, 1.2e4, High)]),
    ),
    ("γ ≤ 5", Reads(&[(HInfinityNorm, 5.0, 0.5, High)])),
    ("gamma at most 5", Reads(&[(HInfinityNorm, 5.0, 0.5, High)])),
    (
        "disturbance rejection: H-inf norm at most 120,000",
        Reads(&[(HInfinityNorm, 120_000.0, 12_000.0, High)]),
    ),
    (
        "H-infinity norm below 20 dB",
        Reads(&[(HInfinityNorm, 10.0, 1.0, High)]),
    ),
    (
        "strongly reject disturbances",
        Reads(&[(HInfinityNorm, 1.5, 0.5, High)]),
    ),
    (
        "H-infinity norm below 20 (medium priority)",
        Reads(&[(HInfinityNorm, 20.0, 2.0, Medium)]),
    ),
    (
        "H-infinity norm below 20 with tolerance of 1",
        Reads(&[(HInfinityNorm, 20.0, 1.0, High)]),
    ),
    ("H-infinity norm above 20", Refused("lower bound")),
    ("L2 gain below 3", Reads(&[(HInfinityNorm, 3.0, 0.3, High)])),
    // Decay wording.
    (
        "decay rate α ≥ 0.25",
        Reads(&[(DecayRate, 0.25, 0.0, Medium)]),
    ),
    (
        "decay rate of at least 0.5 1/s",
        Reads(&[(DecayRate, 0.5, 0.0, Medium)]),
    ),
    (
        "alpha >= 2 s^-1, high priority",
        Reads(&[(DecayRate, 2.0, 0.0, High)]),
    ),
    (
        "convergence rate at least 0.3",
        Reads(&[(DecayRate, 0.3, 0.0, Medium)]),
    ),
    (
        r"$\alpha \geq 0.25$",
        Reads(&[(DecayRate, 0.25, 0.0, Medium)]),
    ),
    ("decay rate below 0.2", Refused("upper bound")),
    // Pole locations: '-' and '−' alike; "right of" and bounds at or right of the axis
    // refused with the direction stated on Re λ.
    (
        "poles left of −0.5",
        Reads(&[(DecayRate, 0.5, 0.0, Medium)]),
    ),
    ("poles left of -2", Reads(&[(DecayRate, 2.0, 0.0, Medium)])),
    (
        "all poles to the left of −1.5",
        Reads(&[(DecayRate, 1.5, 0.0, Medium)]),
    ),
    ("Re λ < −0.5", Reads(&[(DecayRate, 0.5, 0.0, Medium)])),
    ("Re λ ≤ -0.25", Reads(&[(DecayRate, 0.25, 0.0, Medium)])),
    (
        "real parts below -0.5",
        Reads(&[(DecayRate, 0.5, 0.0, Medium)]),
    ),
    (
        "all closed-loop poles with real part below −0.4",
        Reads(&[(DecayRate, 0.4, 0.0, Medium)]),
    ),
    (
        "spectral abscissa at most -0.1",
        Reads(&[(DecayRate, 0.1, 0.0, Medium)]),
    ),
    (
        "poles right of −0.5",
        Refused("lower bound on the real parts"),
    ),
    (
        "poles to the right of -0.5",
        Refused("lower bound on the real parts"),
    ),
    ("Re λ > −0.5", Refused("lower bound on the real parts")),
    ("Re λ < 0.5", Refused("does not require")),
    ("poles left of 0.5", Refused("does not require")),
    // Several requirements, priorities and slack.
    (
        NN1,
        Reads(&[
            (Overshoot, 0.1, 0.05, High),
            (SettlingTime, 16.0, 2.0, Medium),
            (HInfinityNorm, 20.0, 2.0, High),
            (DecayRate, 0.25, 0.0, Medium),
        ]),
    ),
    (
        "settle within 3 s, overshoot below 5 %",
        Reads(&[
            (SettlingTime, 3.0, 0.0, Medium),
            (Overshoot, 0.05, 0.05, High),
        ]),
    ),
    (
        "settling time below 10 s (critical); H∞ below 2 (low priority)",
        Reads(&[
            (SettlingTime, 10.0, 0.0, Critical),
            (HInfinityNorm, 2.0, 0.2, Low),
        ]),
    ),
    (
        "settling time below 8 s, top priority",
        Reads(&[(SettlingTime, 8.0, 0.0, High)]),
    ),
    // Refused: metrics s2c cannot check, no requirement at all.
    ("bandwidth above 10 rad/s", Refused("bandwidth")),
    ("phase margin at least 45 degrees", Refused("phase margin")),
    ("make it good", Refused("")),
    ("", Refused("")),
];

#[test]
fn specint_reads_every_phrasing_of_the_table() {
    assert!(TABLE.len() >= 60, "{} rows", TABLE.len());
    let mut failures = Vec::new();
    for (row, (text, expect)) in TABLE.iter().enumerate() {
        let got = RuleBasedInterpreter.parse(text);
        let ok = match (expect, &got) {
            (Reads(want), Ok(r)) => {
                r.iter().count() == want.len()
                    && want.iter().all(|(k, t, s, p)| {
                        r.get(*k).is_some_and(|q| {
                            relative_eq!(q.target(), *t, max_relative = 1e-12)
                                && relative_eq!(
                                    q.slack(),
                                    *s,
                                    max_relative = 1e-12,
                                    epsilon = 1e-15
                                )
                                && q.priority() == *p
                        })
                    })
            }
            (Refused(says), Err(e)) => {
                let m = e.to_string();
                m.contains(says) && (text.len() > 200 || m.contains(text))
            }
            _ => false,
        };
        if !ok {
            failures.push(format!("row {row} {text:?}: got {got:?}"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
