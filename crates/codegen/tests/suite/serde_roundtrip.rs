//! serde round trips of the artifact and its parts, non-finite values included (the
//! `s2c_json` convention), the schema version, and validation on the way in.

use crate::common::*;
use s2c_codegen::*;
use serde_json::Value;

/// An uncertified continuous design: no certified level, so γ_c = +∞.
fn uncertified() -> ControllerArtifact {
    let cert = CertificateSummary {
        certified: false,
        certified_image: false,
        gamma_certified: f64::INFINITY,
        hinf_recomputed: 1.7,
        reason: Some("recomputed ‖T_zw‖∞ = 1.7 > γ_c".into()),
        ..cert_continuous()
    };
    ControllerArtifact::new(
        "uncertified",
        &hash(),
        vec![vec![-1.0, -2.5]],
        SampleTime::Continuous,
        cert,
        vec![Pole { re: -0.3, im: 0.0 }],
        VERSION,
        DATE,
    )
    .expect("an uncertified design is a valid artifact")
}

#[test]
fn an_uncertified_artifact_with_infinite_gamma_c_reads_back() {
    // This was the bug: serde_json wrote γ_c = ∞ as null and then could not read it.
    let a = uncertified();
    let json = serde_json::to_string(&a).unwrap();
    assert!(json.contains(r#""gamma_certified":"inf""#), "{json}");
    let b = ControllerArtifact::from_json(&json).expect("from_json");
    assert_eq!(b, a);
    assert!(b.certificate.gamma_certified.is_infinite());
    let c: ControllerArtifact = serde_json::from_str(&json).expect("serde");
    assert_eq!(c, a);
    assert_eq!(ControllerArtifact::from_json(&a.to_json()).unwrap(), a);
    // The emitted code is the same from the artifact read back.
    assert_eq!(
        emit(&b, Language::C).unwrap(),
        emit(&a, Language::C).unwrap()
    );
    // A file of s2c 0.1 with `null` there reads as NaN ("not defined"), still uncertified.
    let old = json.replace(r#""gamma_certified":"inf""#, r#""gamma_certified":null"#);
    let d = ControllerArtifact::from_json(&old).unwrap();
    assert!(d.certificate.gamma_certified.is_nan());
    assert!(!d.certificate.certified);
}

#[test]
fn the_certificate_summary_round_trips_with_every_non_finite_value() {
    let c = CertificateSummary {
        gamma: f64::INFINITY,
        gamma_certified: f64::INFINITY,
        hinf_recomputed: f64::INFINITY,
        max_re_eig: 0.25,
        psi_max_eig: f64::NAN,
        x_min_eig: f64::NEG_INFINITY,
        certified: false,
        certified_image: false,
        discrete_spectral_radius: Some(1.5),
        discrete_hinf: Some(f64::INFINITY),
        reason: Some("unstable".into()),
        ..cert_continuous()
    };
    let text = serde_json::to_string(&c).unwrap();
    for needle in [
        r#""gamma":"inf""#,
        r#""psi_max_eig":"nan""#,
        r#""x_min_eig":"-inf""#,
        r#""discrete_hinf":"inf""#,
    ] {
        assert!(text.contains(needle), "{needle} in {text}");
    }
    let back: CertificateSummary = serde_json::from_str(&text).unwrap();
    assert!(back.psi_max_eig.is_nan());
    assert_eq!(serde_json::to_string(&back).unwrap(), text);
    // Equal in everything but the NaN.
    assert_eq!(
        CertificateSummary {
            psi_max_eig: 0.0,
            ..back
        },
        CertificateSummary {
            psi_max_eig: 0.0,
            ..c
        }
    );
}

#[test]
fn a_discrete_artifact_with_an_unstable_loop_round_trips() {
    let cert = CertificateSummary {
        certified_image: false,
        hinf_recomputed: 9.0,
        discrete_spectral_radius: Some(1.25),
        discrete_hinf: Some(f64::INFINITY),
        ..cert_discrete()
    };
    let a = ControllerArtifact::new(
        "DIS5",
        &hash(),
        vec![vec![0.5, -0.25]],
        SampleTime::Discrete { ts: 0.5 },
        cert,
        vec![Pole { re: 1.25, im: 0.0 }],
        VERSION,
        DATE,
    )
    .unwrap();
    let json = serde_json::to_string(&a).unwrap();
    assert!(json.contains(r#""time":{"discrete":{"ts":0.5}}"#), "{json}");
    assert_eq!(ControllerArtifact::from_json(&json).unwrap(), a);
}

#[test]
fn schema_version_is_written_checked_and_defaults_to_1() {
    let a = artifact("NN1", vec![vec![-1.0, 2.0]]);
    assert_eq!(a.schema_version, s2c_json::SCHEMA_VERSION);
    let mut v: Value = serde_json::to_value(&a).unwrap();
    assert_eq!(v["schema_version"], Value::from(s2c_json::SCHEMA_VERSION));
    // A file written before the field existed.
    v.as_object_mut().unwrap().remove("schema_version");
    let old = ControllerArtifact::from_json(&v.to_string()).unwrap();
    assert_eq!(old.schema_version, 1);
    assert_eq!(old, a);
    // Another version is refused, naming it.
    v["schema_version"] = Value::from(99);
    match ControllerArtifact::from_json(&v.to_string()) {
        Err(e @ CodegenError::UnsupportedSchemaVersion { found: 99, .. }) => {
            assert!(e.to_string().contains("schema_version 99"), "{e}")
        }
        other => panic!("expected UnsupportedSchemaVersion, got {other:?}"),
    }
    let e = serde_json::from_value::<ControllerArtifact>(v)
        .unwrap_err()
        .to_string();
    assert!(e.contains("schema_version 99"), "{e}");
    // emit checks it too, since the field is public.
    let mut b = a.clone();
    b.schema_version = 2;
    assert!(matches!(
        emit(&b, Language::Rust),
        Err(CodegenError::UnsupportedSchemaVersion { found: 2, .. })
    ));
}

#[test]
fn serde_refuses_what_validate_refuses() {
    let a = artifact("NN1", vec![vec![-1.0, 2.0], vec![0.5, 0.25]]);
    let v: Value = serde_json::to_value(&a).unwrap();
    // Ragged K.
    let mut bad = v.clone();
    bad["k"][1] = serde_json::json!([0.5]);
    let e = serde_json::from_value::<ControllerArtifact>(bad)
        .unwrap_err()
        .to_string();
    assert!(e.contains("ragged"), "{e}");
    // A certified claim its numbers contradict: ‖T_zw‖∞ above γ_c.
    let mut bad = v.clone();
    bad["certificate"]["hinf_recomputed"] = Value::from(2.0);
    let e = serde_json::from_value::<ControllerArtifact>(bad.clone())
        .unwrap_err()
        .to_string();
    assert!(e.contains("inconsistent certificate"), "{e}");
    assert!(matches!(
        ControllerArtifact::from_json(&bad.to_string()),
        Err(CodegenError::InconsistentCertificate { .. })
    ));
    // A certified claim with γ_c = ∞.
    let mut bad = v.clone();
    bad["certificate"]["gamma_certified"] = Value::from("inf");
    assert!(matches!(
        ControllerArtifact::from_json(&bad.to_string()),
        Err(CodegenError::InconsistentCertificate { .. })
    ));
    // nx that disagrees with K.
    let mut bad = v;
    bad["nx"] = Value::from(3);
    assert!(matches!(
        ControllerArtifact::from_json(&bad.to_string()),
        Err(CodegenError::DimensionMismatch { field: "nx", .. })
    ));
}

#[test]
fn languages_poles_and_files_round_trip() {
    for l in Language::ALL {
        let text = serde_json::to_string(&l).unwrap();
        assert_eq!(text, format!("\"{}\"", l.name()));
        assert_eq!(serde_json::from_str::<Language>(&text).unwrap(), l);
    }
    let p = Pole {
        re: -0.5,
        im: f64::INFINITY,
    };
    let text = serde_json::to_string(&p).unwrap();
    assert_eq!(text, r#"{"re":-0.5,"im":"inf"}"#);
    assert_eq!(serde_json::from_str::<Pole>(&text).unwrap(), p);
    let files = emit(&artifact("NN1", vec![vec![-1.0, 2.0]]), Language::C).unwrap();
    let text = serde_json::to_string(&files).unwrap();
    assert_eq!(
        serde_json::from_str::<Vec<GeneratedFile>>(&text).unwrap(),
        files
    );
}
