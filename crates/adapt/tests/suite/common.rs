//! Shared fixtures.

use s2c_adapt::*;

/// The paper's NN1 SpecInt output, verbatim (Appendix "NN1 Showcase").
pub const NN1_JSON: &str = r#"{
  "settling_time": {"target": 16.0, "priority": "medium", "slack": 2.0},
  "overshoot": {"target": 0.1, "priority": "high", "slack": 0.05},
  "h_infinity_norm": {"target": 20.0, "priority": "high", "slack": 2.0},
  "decay_rate": {"target": 0.25, "priority": "medium"}
}"#;

pub fn nn1() -> Requirements {
    Requirements::from_json(NN1_JSON).expect("NN1 JSON parses")
}

/// NN1 without the decay-rate requirement, so that α can be lowered freely.
pub fn nn1_no_decay() -> Requirements {
    Requirements::from_json(
        r#"{
      "settling_time": {"target": 16.0, "priority": "medium", "slack": 2.0},
      "overshoot": {"target": 0.1, "priority": "high", "slack": 0.05},
      "h_infinity_norm": {"target": 20.0, "priority": "high", "slack": 2.0}}"#,
    )
    .unwrap()
}

/// A design that meets every NN1 requirement.
pub fn good() -> Measurements {
    Measurements {
        synthesis: SynthesisStatus::Optimal,
        stable: true,
        max_re_eig: -0.5,
        gamma: 15.0,
        hinf_tzw: 15.0,
        hinf_disturbance: 6.0,
        settling_time_worst: 10.0,
        settling_time_median: 8.0,
        overshoot_worst: 0.05,
        overshoot_median: 0.02,
        not_settled: 0,
    }
}

/// Exact floating-point equality, spelled so that clippy::float_cmp stays quiet and the
/// intent (bitwise identity) is explicit.
pub fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits()
}
