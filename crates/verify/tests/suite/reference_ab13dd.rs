//! H∞ and H2 norms of the bundled COMPleib closed loops against SLICOT AB13DD
//! (tests/data/hinf.json, copied from /work/shared/reference; see tests/data/README.md).

use crate::common::json_mat;
use s2c_lti::{compleib, Method, StateSpace, TimeDomain};
use s2c_verify::{h2_norm, hinf_norm, sigma_max_at, HinfMethod, HinfNormOptions};

fn closed_loop(entry: &serde_json::Value) -> StateSpace {
    let name = entry["plant"].as_str().unwrap();
    let mut plant = compleib::plant(name).unwrap();
    if let TimeDomain::Discrete { .. } = plant.time() {
        // DIS5: the reference loops are on the exact Tustin image with T = 1 s.
        assert!(plant.time().sample_time().is_some());
        plant = plant.d2c(Method::TUSTIN).unwrap();
    }
    let k = json_mat(&entry["gain"], plant.dims().nu);
    plant.closed_loop(k.as_ref()).unwrap()
}

#[test]
fn hinf_and_h2_match_ab13dd() {
    let text = include_str!("../data/hinf.json");
    let doc: serde_json::Value = serde_json::from_str(text).unwrap();
    let systems = doc["systems"].as_array().unwrap();
    assert_eq!(systems.len(), 36);
    let (mut worst_hinf, mut worst_methods, mut worst_h2, mut worst_peak) =
        (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for entry in systems {
        let label = format!("{} {}", entry["plant"], entry["system"]);
        let sys = closed_loop(entry);
        let reference = entry["hinf"].as_f64().unwrap();
        let two = hinf_norm(&sys, &HinfNormOptions::default()).unwrap();
        let bis = hinf_norm(
            &sys,
            &HinfNormOptions {
                method: HinfMethod::Bisection,
                ..Default::default()
            },
        )
        .unwrap();
        for h in [two, bis] {
            // The reference is precise to about 1e-9 relative; compare at 1e-7.
            let rel = (h.value - reference).abs() / reference;
            worst_hinf = worst_hinf.max(rel);
            assert!(
                rel <= 1e-7,
                "{label}: {:?} {} vs AB13DD {reference}",
                h.method,
                h.value
            );
            // σ_max at our peak frequency reaches the norm (peaks themselves are not
            // compared: many are at ω = 0 or flat).
            let s = sigma_max_at(&sys, h.peak_frequency).unwrap();
            let short = 1.0 - s / h.value;
            worst_peak = worst_peak.max(short);
            assert!(
                s >= h.value * (1.0 - 1e-8),
                "{label}: σ(ω̂ = {}) = {s} < {}",
                h.peak_frequency,
                h.value
            );
        }
        // Each method is within 1e-9 of the truth, so they agree to 1e-8.
        let gap = (two.value - bis.value).abs() / two.value;
        worst_methods = worst_methods.max(gap);
        assert!(
            gap <= 1e-8,
            "{label}: two-step {} vs bisection {}",
            two.value,
            bis.value
        );

        let h2 = h2_norm(&sys).unwrap();
        match entry["h2"].as_f64() {
            Some(r) => {
                let rel = (h2 - r).abs() / r;
                worst_h2 = worst_h2.max(rel);
                assert!(rel <= 1e-8, "{label}: H2 {h2} vs reference {r}");
            }
            None => {
                assert_eq!(entry["h2"].as_str(), Some("inf"));
                assert!(h2.is_infinite(), "{label}: H2 {h2} should be infinite");
            }
        }
    }
    println!(
        "max relative error vs AB13DD: H∞ {worst_hinf:.3e}; two-step vs bisection {worst_methods:.3e}; \
         H2 {worst_h2:.3e}; max 1 − σ(ω̂)/value {worst_peak:.3e}"
    );
}
