//! `verify_design` on the BRL design of every bundled problem: the certificate re-check
//! plus the independent H∞ norm must certify each design, DIS5 (discrete) natively, and
//! DIS5 designed on its Tustin image must be certified on the image only. A design whose gain
//! is corrupted after synthesis must be refused.

use s2c_design::{verify_design, VerifyOptions};
use s2c_lmi::{hinf_state_feedback, HinfOptions};
use s2c_verify::{hinf_norm, HinfNormOptions};

#[test]
fn every_bundled_brl_design_is_certified() {
    for name in s2c_lti::compleib::names() {
        let plant = s2c_lti::compleib::plant(name).unwrap();
        let d = hinf_state_feedback(&plant, &HinfOptions::default())
            .unwrap()
            .into_design()
            .unwrap();
        let r = verify_design(&plant, &d, &VerifyOptions::default()).unwrap();
        assert!(r.stable, "{name}: unstable");
        assert!(r.certified_image, "{name}: {:?}", r.certificate.reason);
        let gc = r.gamma_certified.unwrap();
        assert!(
            r.hinf_tzw <= gc * (1.0 + 1e-8),
            "{name}: {} > {gc}",
            r.hinf_tzw
        );
        // The paper's metric leaves out D12 K, so it cannot exceed the full norm by much;
        // it is a different quantity, checked here only for being finite.
        assert!(r.hinf_disturbance.is_finite(), "{name}");
        if *name == "DIS5" {
            // Native by default (docs/method.md §5b): the discrete loop is certified.
            assert!(r.certified, "{:?}", r.certificate.reason);
            let dl = r.discrete.as_ref().expect("discrete loop report");
            assert!(dl.stable && dl.spectral_radius < 1.0);
            assert!(dl.hinf_tzw <= gc * (1.0 + 1e-8));
            // On the Tustin path the certificate covers the image only.
            let tustin = HinfOptions {
                settings: s2c_lmi::SynthesisSettings {
                    discrete_method: s2c_lmi::DiscreteMethod::Tustin,
                    ..s2c_lmi::SynthesisSettings::default()
                },
                ..HinfOptions::default()
            };
            let dt = hinf_state_feedback(&plant, &tustin)
                .unwrap()
                .into_design()
                .unwrap();
            let rt = verify_design(&plant, &dt, &VerifyOptions::default()).unwrap();
            assert!(!rt.certified && rt.certified_image);
            let reason = rt.certificate.reason.as_deref().unwrap_or("");
            assert!(reason.contains("Tustin"), "{reason}");
            let dl = rt.discrete.as_ref().expect("discrete loop report");
            assert!(dl.stable && dl.spectral_radius < 1.0);
            assert!(dl.hinf_tzw.is_finite());
        } else {
            assert!(r.certified, "{name}: {:?}", r.certificate.reason);
            assert!(r.discrete.is_none());
        }
    }
}

#[test]
fn corrupted_gain_is_refused() {
    let plant = s2c_lti::compleib::plant("NN4").unwrap();
    let d = hinf_state_feedback(&plant, &HinfOptions::default())
        .unwrap()
        .into_design()
        .unwrap();
    // Scale K: the LMI re-check at (X, Y) still passes, so only the independent norm can
    // notice that the loop no longer meets γ.
    let mut found = false;
    for s in [0.2, 0.5, 2.0, 4.0] {
        let mut bad = d.clone();
        bad.k = &d.k * faer::Scale(s);
        let cl = plant.closed_loop(bad.k.as_ref()).unwrap();
        let stable = cl.spectral_abscissa().unwrap() < 0.0;
        let norm = hinf_norm(&cl, &HinfNormOptions::default()).unwrap().value;
        if stable && norm > d.gamma * (1.0 + 1e-6) {
            let r = verify_design(&plant, &bad, &VerifyOptions::default()).unwrap();
            assert!(r.certificate.lmi_checks_passed);
            assert!(!r.certified, "scale {s}: norm {norm} > γ {}", d.gamma);
            let reason = r.certificate.reason.unwrap();
            assert!(reason.contains("exceeds"), "{reason}");
            found = true;
            break;
        }
    }
    assert!(found, "no stable γ-violating perturbation found");
}

#[test]
fn settling_requirement_extends_the_horizon() {
    let plant = s2c_lti::compleib::plant("NN1").unwrap();
    let d = hinf_state_feedback(&plant, &HinfOptions::from_settling_time(16.0).unwrap())
        .unwrap()
        .into_design()
        .unwrap();
    let opts = VerifyOptions {
        settling_requirement: Some(16.0),
        ..VerifyOptions::default()
    };
    let r = verify_design(&plant, &d, &opts).unwrap();
    // max(20, 2.5 · 16) = 40 s.
    assert!((r.monte_carlo.horizon - 40.0).abs() < 1e-12);
    assert!(r.decay_rate >= 3.9 / 16.0 * (1.0 - 1e-6));
}
