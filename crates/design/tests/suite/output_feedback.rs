//! The emitted discrete controller of an output-feedback design, closed around the
//! plant's own ZOH discretisation at the same T (a second construction of the sampled
//! loop, built by s2c-lti, not by the artifact code): stable, and its discrete ‖T_zw‖∞
//! close to the continuous certified one when the sample is fast against the
//! controller. A near-optimal H∞ controller is fast: NN2's has poles at |λ| ≈ 790 rad/s,
//! so T = 1e-4 s (ω T ≈ 0.08) is used; at T = 0.01 s the ZOH loop's norm was 2.16 against
//! 1.76. Asserted within 5 %.

use faer::Mat;
use s2c_design::output_feedback::{dynamic_artifact, ControllerDiscretisation};
use s2c_lti::{Method, StateSpace, TimeDomain};

fn mat(rows: &[Vec<f64>]) -> Mat<f64> {
    Mat::from_fn(rows.len(), rows[0].len(), |i, j| rows[i][j])
}

#[test]
fn the_emitted_controller_stabilises_the_sampled_plant() {
    let nn2 = s2c_lti::compleib::plant("NN2").unwrap();
    let d = s2c_lmi::hinf_output_feedback(&nn2, &Default::default())
        .unwrap()
        .into_design()
        .unwrap();
    let r = s2c_design::verify_output_feedback(&nn2, &d, &Default::default()).unwrap();
    assert!(r.certified);
    for method in [
        ControllerDiscretisation::Tustin,
        ControllerDiscretisation::Zoh,
    ] {
        let a = dynamic_artifact(&nn2, &r, Some(1e-4), method, "2026-12-21").unwrap();
        let kd = StateSpace::new(
            mat(&a.a),
            mat(&a.b),
            mat(&a.c),
            mat(&a.d),
            TimeDomain::discrete(1e-4).unwrap(),
        )
        .unwrap();
        let pd = nn2.c2d(Method::Zoh, 1e-4).unwrap();
        let cl = pd.output_feedback_loop(&kd).unwrap();
        assert!(cl.spectral_radius().unwrap() < 1.0, "{method:?}");
        let h = s2c_verify::hinf_norm(&cl, &Default::default())
            .unwrap()
            .value;
        assert!(
            ((h - r.hinf_tzw) / r.hinf_tzw).abs() < 0.05,
            "{method:?}: sampled {h} vs continuous {}",
            r.hinf_tzw
        );
    }
    // A discrete plant's controller is emitted natively, at the plant's sample time only.
    let dis5 = s2c_lti::compleib::plant("DIS5").unwrap();
    let d = s2c_lmi::hinf_output_feedback(&dis5, &Default::default())
        .unwrap()
        .into_design()
        .unwrap();
    let r = s2c_design::verify_output_feedback(&dis5, &d, &Default::default()).unwrap();
    let ts = dis5.time().sample_time().unwrap();
    let a = dynamic_artifact(&dis5, &r, None, ControllerDiscretisation::Tustin, "x").unwrap();
    assert_eq!(a.discretisation, s2c_codegen::Discretisation::Native);
    approx::assert_relative_eq!(a.ts, ts);
    let e = dynamic_artifact(
        &dis5,
        &r,
        Some(2.0 * ts),
        ControllerDiscretisation::Tustin,
        "x",
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("sample_time"), "{e}");
}
