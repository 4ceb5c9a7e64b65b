//! Artifact checks, the certificate text, the plant hash and the float literals.

use crate::common::*;
use proptest::prelude::*;
use s2c_codegen::*;

fn new_with(k: Vec<Vec<f64>>) -> Result<ControllerArtifact, CodegenError> {
    ControllerArtifact::new(
        "P",
        &hash(),
        k,
        SampleTime::Continuous,
        cert_continuous(),
        vec![],
        VERSION,
        DATE,
    )
}

fn new_cert(
    time: SampleTime,
    cert: CertificateSummary,
) -> Result<ControllerArtifact, CodegenError> {
    ControllerArtifact::new(
        "P",
        &hash(),
        vec![vec![1.0, 2.0]],
        time,
        cert,
        vec![],
        VERSION,
        DATE,
    )
}

// ------------------------------------------------------------ bad input

#[test]
fn malformed_gains_are_typed_errors() {
    assert!(matches!(
        new_with(vec![vec![1.0, 2.0], vec![3.0]]),
        Err(CodegenError::RaggedGain {
            row: 1,
            expected: 2,
            found: 1
        })
    ));
    assert!(matches!(
        new_with(vec![vec![1.0, f64::NAN]]),
        Err(CodegenError::NonFiniteGain { row: 0, col: 1, .. })
    ));
    assert!(matches!(
        new_with(vec![vec![1.0], vec![f64::NEG_INFINITY]]),
        Err(CodegenError::NonFiniteGain { row: 1, col: 0, .. })
    ));
    assert!(matches!(
        new_with(vec![]),
        Err(CodegenError::EmptyGain { .. })
    ));
    assert!(matches!(
        new_with(vec![vec![]]),
        Err(CodegenError::EmptyGain { .. })
    ));
    let msg = new_with(vec![vec![1.0, 2.0], vec![3.0]])
        .unwrap_err()
        .to_string();
    assert!(msg.contains("K") && msg.contains("row 1"), "{msg}");
}

#[test]
fn emit_rechecks_public_fields() {
    // Fields are public (and serde can fill them), so emit validates again.
    let good = artifact("P", vec![vec![1.0, 2.0]]);
    let mut a = good.clone();
    a.nx = 3;
    assert!(matches!(
        emit(&a, Language::C),
        Err(CodegenError::DimensionMismatch {
            field: "nx",
            expected: 2,
            found: 3
        })
    ));
    let mut a = good.clone();
    a.k[0][1] = f64::INFINITY;
    assert!(matches!(
        emit(&a, Language::Rust),
        Err(CodegenError::NonFiniteGain { .. })
    ));
    let mut a = good.clone();
    a.k.push(vec![1.0]);
    a.nu = 2;
    assert!(matches!(
        emit(&a, Language::Python),
        Err(CodegenError::RaggedGain { .. })
    ));
    let mut a = good.clone();
    a.plant_name = "*/\n".into();
    let h = &emit(&a, Language::C).expect("sanitised name")[0].contents;
    assert!(h.contains(" * Plant: _/\n"), "{h}");
    let mut a = good;
    a.plant_name = "\n\t".into();
    assert!(matches!(
        emit(&a, Language::C),
        Err(CodegenError::InvalidField {
            field: "plant_name",
            ..
        })
    ));
}

#[test]
fn bad_fields_are_typed_errors() {
    let e = |r: Result<ControllerArtifact, CodegenError>| match r {
        Err(CodegenError::InvalidField { field, .. }) => field,
        other => panic!("expected InvalidField, got {other:?}"),
    };
    let k = || vec![vec![1.0]];
    let c = SampleTime::Continuous;
    let cert = cert_continuous;
    assert_eq!(
        e(ControllerArtifact::new(
            "P",
            "abc",
            k(),
            c,
            cert(),
            vec![],
            VERSION,
            DATE
        )),
        "plant_hash"
    );
    assert_eq!(
        e(ControllerArtifact::new(
            "\n",
            &hash(),
            k(),
            c,
            cert(),
            vec![],
            VERSION,
            DATE
        )),
        "plant_name"
    );
    assert_eq!(
        e(ControllerArtifact::new(
            "P",
            &hash(),
            k(),
            c,
            cert(),
            vec![],
            "",
            DATE
        )),
        "generator_version"
    );
    assert_eq!(
        e(ControllerArtifact::new(
            "P",
            &hash(),
            k(),
            c,
            cert(),
            vec![],
            VERSION,
            " "
        )),
        "date"
    );
    let nan_pole = vec![Pole {
        re: f64::NAN,
        im: 0.0,
    }];
    assert_eq!(
        e(ControllerArtifact::new(
            "P",
            &hash(),
            k(),
            c,
            cert(),
            nan_pole,
            VERSION,
            DATE
        )),
        "poles"
    );
    for ts in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert_eq!(
            e(new_cert(SampleTime::Discrete { ts }, cert_discrete())),
            "time.ts"
        );
    }
    let no_rho = CertificateSummary {
        discrete_spectral_radius: None,
        ..cert_discrete()
    };
    assert_eq!(
        e(new_cert(SampleTime::Discrete { ts: 0.1 }, no_rho)),
        "certificate.discrete_spectral_radius"
    );
    let no_hd = CertificateSummary {
        discrete_hinf: None,
        ..cert_discrete()
    };
    assert_eq!(
        e(new_cert(SampleTime::Discrete { ts: 0.1 }, no_hd)),
        "certificate.discrete_hinf"
    );
    let neg_alpha = CertificateSummary {
        decay_rate: -1.0,
        ..cert_continuous()
    };
    assert_eq!(
        e(new_cert(SampleTime::Continuous, neg_alpha)),
        "certificate.decay_rate"
    );
}

#[test]
fn certificates_that_claim_too_much_are_refused() {
    let inconsistent = |cert: CertificateSummary, time: SampleTime| {
        assert!(
            matches!(
                new_cert(time, cert.clone()),
                Err(CodegenError::InconsistentCertificate { .. })
            ),
            "accepted {cert:?}"
        );
    };
    let c = SampleTime::Continuous;
    let d = SampleTime::Discrete { ts: 1.0 };
    // ||T_zw|| above gamma_c (1 + 1e-8): docs/method.md section 4 says not certified.
    inconsistent(
        CertificateSummary {
            hinf_recomputed: 1.5015 * (1.0 + 2e-8),
            ..cert_continuous()
        },
        c,
    );
    inconsistent(
        CertificateSummary {
            hinf_recomputed: f64::NAN,
            ..cert_continuous()
        },
        c,
    );
    inconsistent(
        CertificateSummary {
            gamma_certified: f64::INFINITY,
            ..cert_continuous()
        },
        c,
    );
    inconsistent(
        CertificateSummary {
            max_re_eig: 0.01,
            ..cert_continuous()
        },
        c,
    );
    inconsistent(
        CertificateSummary {
            x_min_eig: 0.0,
            ..cert_continuous()
        },
        c,
    );
    inconsistent(
        CertificateSummary {
            certified_image: false,
            ..cert_continuous()
        },
        c,
    );
    inconsistent(
        CertificateSummary {
            discrete_hinf: Some(1.0),
            ..cert_continuous()
        },
        c,
    );
    // A discrete design claimed certified (native synthesis, docs/method.md section 5b)
    // needs its discrete loop's norm within γ_c: 3.25 > 1.5015 is refused.
    inconsistent(
        CertificateSummary {
            certified: true,
            ..cert_discrete()
        },
        d,
    );
    inconsistent(
        CertificateSummary {
            hinf_recomputed: 2.0,
            ..cert_discrete()
        },
        d,
    );
    // At the edge of the slack it is accepted.
    let edge = CertificateSummary {
        hinf_recomputed: 1.5015 * (1.0 + 0.5e-8),
        ..cert_continuous()
    };
    assert!(new_cert(c, edge).is_ok());
    // A native discrete design whose loop norm is within γ_c is accepted as certified.
    let native = CertificateSummary {
        certified: true,
        discrete_hinf: Some(1.49),
        hinf_recomputed: 1.49,
        ..cert_discrete()
    };
    assert!(new_cert(d, native).is_ok());
    // An uncertified design may carry any numbers.
    let failed = CertificateSummary {
        certified: false,
        certified_image: false,
        hinf_recomputed: f64::INFINITY,
        max_re_eig: 0.5,
        reason: Some("unstable".into()),
        ..cert_continuous()
    };
    assert!(new_cert(c, failed).is_ok());
}

#[test]
fn language_names_and_file_names() {
    for l in Language::ALL {
        assert_eq!(l.name().parse::<Language>().expect("parse"), l);
        assert_eq!(l.to_string(), l.name());
    }
    assert_eq!(" RUST ".parse::<Language>().expect("parse"), Language::Rust);
    let err = "fortran".parse::<Language>().unwrap_err();
    assert!(matches!(&err, CodegenError::UnknownLanguage { given } if given == "fortran"));
    assert!(err.to_string().contains("rust, python, c"), "{err}");

    let dir = TempDir::new("names");
    for bad in ["", "..", "a/b", "../x", "a\\b"] {
        let f = GeneratedFile {
            name: bad.into(),
            contents: String::new(),
        };
        assert!(
            matches!(
                write_files(&[f], dir.path()),
                Err(CodegenError::InvalidFileName { .. })
            ),
            "accepted {bad:?}"
        );
    }
    let files = emit(&artifact("NN1", vec![vec![1.0]]), Language::C).expect("emit");
    let sub = dir.path().join("out");
    write_files(&files, &sub).expect("write");
    for f in &files {
        assert_eq!(
            std::fs::read_to_string(sub.join(&f.name)).expect("read"),
            f.contents
        );
    }
}

// ------------------------------------------------------------ the certificate text

fn all_files(a: &ControllerArtifact) -> Vec<GeneratedFile> {
    Language::ALL
        .iter()
        .flat_map(|&l| emit(a, l).expect("emit"))
        .collect()
}

#[test]
fn every_file_documents_the_certificate() {
    let a = artifact("NN1", vec![vec![-1.25, 0.5, 3.0]]);
    let files = all_files(&a);
    assert_eq!(files.len(), 4);
    for f in &files {
        let t = &f.contents;
        for needle in [
            "Sign convention: u = K x",
            "Plant: NN1",
            &a.plant_hash,
            "Generator: s2c-codegen test",
            "Date: 2026-12-14",
            "status: CERTIFIED: ||T_zw||_inf <= gamma_c = 1.5015",
            "gamma (LMI solver): 1.5",
            "recomputed ||T_zw||_inf (independent): 1.499; <= gamma_c (1 + 1e-8): yes",
            "decay rate alpha enforced in the LMI: 0.25; max Re lambda <= -alpha (1 - 1e-6): yes",
            "lambda_max(Psi) = -2.5e-7, lambda_min(X) = 0.1",
            "-0.3 + 1.25i",
            "-0.3 - 1.25i",
        ] {
            assert!(t.contains(needle), "{}: missing `{needle}`", f.name);
        }
        assert!(!t.contains(NOT_CERTIFIED_BANNER), "{}", f.name);
        assert!(t.is_ascii(), "{}", f.name);
    }
}

#[test]
fn uncertified_designs_say_so_first_and_never_claim_certification() {
    let cert = CertificateSummary {
        certified: false,
        certified_image: false,
        hinf_recomputed: 1.7,
        max_re_eig: -0.2,
        gamma_certified: f64::INFINITY,
        reason: Some("recomputed ‖T_zw‖∞ = 1.7 > γ_c".into()),
        ..cert_continuous()
    };
    let a = new_cert(SampleTime::Continuous, cert).expect("artifact");
    for f in all_files(&a) {
        let t = &f.contents;
        let first_text_line = t
            .lines()
            .map(|l| l.trim_start_matches(['/', '!', '*', '"', ' ']))
            .find(|l| !l.is_empty())
            .expect("text");
        assert_eq!(first_text_line, NOT_CERTIFIED_BANNER, "{}", f.name);
        assert!(t.contains("status: NOT CERTIFIED"), "{}", f.name);
        assert!(!t.contains("status: CERTIFIED"), "{}", f.name);
        assert!(
            t.contains("Reason: recomputed ||T_zw||_inf = 1.7 > gamma_c"),
            "{}",
            f.name
        );
        assert!(
            t.contains("(independent): 1.7; no certified level to compare with"),
            "{}",
            f.name
        );
        // Decay 0.25 needs max Re lambda <= -0.25 (1 - 1e-6); -0.2 does not meet it.
        assert!(
            t.contains("max Re lambda <= -alpha (1 - 1e-6): no"),
            "{}",
            f.name
        );
        assert!(
            t.contains("gamma_c (certified level, Cholesky-checked): none"),
            "{}",
            f.name
        );
    }
    let rust = &emit(&a, Language::Rust).expect("emit")[0].contents;
    assert!(rust.contains("pub const CERTIFIED: bool = false;"));
    let py = &emit(&a, Language::Python).expect("emit")[0].contents;
    assert!(py.contains("CERTIFIED = False"));
    let h = &emit(&a, Language::C).expect("emit")[0].contents;
    assert!(h.contains("#define S2C_CERTIFIED 0"));
}

#[test]
fn discrete_designs_state_what_is_verified_not_certified() {
    let a = discrete_artifact("DIS5", vec![vec![0.5, -0.25]]);
    for f in all_files(&a) {
        let t = &f.contents;
        // The exact docs/method.md section 3 statement, on one line.
        assert!(
            t.lines().any(|l| l.ends_with(DISCRETE_STATEMENT)),
            "{}",
            f.name
        );
        assert_eq!(
            DISCRETE_STATEMENT,
            "The Tustin image is LMI-certified, while the discrete loop's spectral radius and H-infinity norm are verified, not certified."
        );
        for needle in [
            "spectral radius rho(A_d + B_d K_d): 0.8123 (verified, not certified",
            "discrete-time H-infinity norm of the loop: 3.25 (verified, not certified)",
            "K is the discrete gain K_d",
            "Ts = 1.0 s",
            "image LMI-certified (gamma_c = 1.5015); discrete loop NOT CERTIFIED",
            // -ln(0.8123) / 1 s = 0.2078855489... (closed form).
            "-ln(rho)/Ts: 0.2078855489",
            NOT_CERTIFIED_BANNER,
        ] {
            assert!(t.contains(needle), "{}: missing `{needle}`", f.name);
        }
        assert!(!t.contains("status: CERTIFIED"), "{}", f.name);
    }
    // Image not certified either: the other statement, never the first.
    let cert = CertificateSummary {
        certified_image: false,
        hinf_recomputed: 9.0,
        ..cert_discrete()
    };
    let b = new_cert(SampleTime::Discrete { ts: 0.5 }, cert).expect("artifact");
    for f in all_files(&b) {
        // 9 > 1.5015 (1 + 1e-8): the text says the image's check failed.
        assert!(
            f.contents
                .contains("(independent): 9.0; <= gamma_c (1 + 1e-8): no"),
            "{}",
            f.name
        );
        assert!(
            f.contents.contains(DISCRETE_STATEMENT_UNCERTIFIED),
            "{}",
            f.name
        );
        assert!(!f.contents.contains(DISCRETE_STATEMENT), "{}", f.name);
    }
}

#[test]
fn output_is_deterministic_and_json_round_trips() {
    let a = discrete_artifact("DIS5", vec![vec![0.5, -0.25], vec![1e-300, 7.0]]);
    assert_eq!(all_files(&a), all_files(&a.clone()));
    let json = serde_json::to_string(&a).expect("json");
    let b = ControllerArtifact::from_json(&json).expect("from_json");
    assert_eq!(a, b);
    // from_json validates too.
    let ragged = json.replace("[1e-300,7.0]", "[1e-300]");
    assert_ne!(ragged, json);
    assert!(matches!(
        ControllerArtifact::from_json(&ragged),
        Err(CodegenError::RaggedGain { .. })
    ));
    assert!(matches!(
        ControllerArtifact::from_json("{"),
        Err(CodegenError::Json(_))
    ));
}

// ------------------------------------------------------------ plant hash

#[test]
fn sha256_matches_the_fips_examples() {
    // FIPS 180-2 Appendix B.1-B.3, and the empty message (NIST example values).
    let cases: [(&[u8], &str); 3] = [
        (
            b"",
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855",
        ),
        (
            b"abc",
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad",
        ),
        (
            b"abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq",
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1",
        ),
    ];
    for (m, want) in cases {
        assert_eq!(plant_hash(m), want);
    }
    let million = vec![b'a'; 1_000_000];
    assert_eq!(
        plant_hash(&million),
        "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0"
    );
}

#[test]
fn sha256_matches_the_system_sha256sum() {
    // Second implementation: coreutils sha256sum, on every length around the padding edges.
    if !have("sha256sum") {
        println!("SKIPPED: sha256sum not found");
        return;
    }
    // ASCII (stdin is passed as text), pseudo-random letters.
    let data: String = (0..200u32)
        .map(|i| char::from(b'a' + ((i.wrapping_mul(2_654_435_761) >> 13) % 26) as u8))
        .collect();
    for len in [0, 1, 55, 56, 57, 63, 64, 65, 119, 120, 127, 128, 129, 200] {
        let text = &data[..len];
        let out = run_ok(&mut std::process::Command::new("sha256sum"), text);
        let want = out.split_whitespace().next().expect("digest");
        assert_eq!(plant_hash(text.as_bytes()), want, "length {len}");
    }
}

#[test]
fn plant_hash_of_the_bundled_plants_matches_sha256sum() {
    // The real use: hash a plant file's bytes; reference: coreutils sha256sum on the file.
    if !have("sha256sum") {
        println!("SKIPPED: sha256sum not found");
        return;
    }
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/compleib");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).expect("data/compleib") {
        let path = entry.expect("entry").path();
        if path.extension().is_some_and(|e| e == "json") {
            let bytes = std::fs::read(&path).expect("read plant");
            let out = run_ok(std::process::Command::new("sha256sum").arg(&path), "");
            let want = out.split_whitespace().next().expect("digest");
            assert_eq!(plant_hash(&bytes), want, "{}", path.display());
            n += 1;
        }
    }
    assert!(n >= 18, "only {n} plant files found");
}

// ------------------------------------------------------------ float literals

/// The literal grammar shared by Rust, Python and C99: -?D+(.D+)?(e-?D+)? with . or e.
fn is_common_float_literal(s: &str) -> bool {
    let s = s.strip_prefix('-').unwrap_or(s);
    let (mant, exp) = match s.split_once('e') {
        Some((m, e)) => (m, Some(e)),
        None => (s, None),
    };
    let digits = |t: &str| !t.is_empty() && t.bytes().all(|b| b.is_ascii_digit());
    let mant_ok = match mant.split_once('.') {
        Some((i, f)) => digits(i) && digits(f),
        None => digits(mant),
    };
    let exp_ok = match exp {
        Some(e) => digits(e.strip_prefix('-').unwrap_or(e)),
        None => true,
    };
    mant_ok && exp_ok && (mant.contains('.') || exp.is_some())
}

#[test]
fn named_extreme_literals() {
    for (v, lit) in [
        (1e300, "1e300"),
        (-0.0, "-0.0"),
        (0.0, "0.0"),
        (5e-324, "5e-324"),
        (1.0, "1.0"),
        (0.1, "0.1"),
        (1e16, "1e16"),
        (f64::MAX, "1.7976931348623157e308"),
    ] {
        assert_eq!(float_literal(v).as_deref(), Some(lit));
        assert!(is_common_float_literal(lit), "{lit}");
    }
    assert_eq!(float_literal(f64::INFINITY), None);
    assert_eq!(float_literal(f64::NAN), None);
}

proptest! {
    #[test]
    fn float_literals_round_trip_exactly(bits in any::<u64>()) {
        let v = f64::from_bits(bits);
        prop_assume!(v.is_finite());
        let s = float_literal(v).expect("finite");
        prop_assert!(is_common_float_literal(&s), "{s}");
        let back: f64 = s.parse().expect("parse");
        prop_assert_eq!(back.to_bits(), v.to_bits(), "{}", s);
    }

    #[test]
    fn float_literals_round_trip_for_ordinary_magnitudes(m in -1.0f64..1.0, e in -30i32..30) {
        let v = m * 10f64.powi(e);
        let s = float_literal(v).expect("finite");
        prop_assert!(is_common_float_literal(&s), "{s}");
        prop_assert_eq!(s.parse::<f64>().expect("parse").to_bits(), v.to_bits());
    }

    #[test]
    fn hostile_names_cannot_escape_comments(name in "\\PC{0,40}|[*/\"\\\\?\n#!]{0,40}") {
        let Ok(a) = ControllerArtifact::new(
            &name, &hash(), vec![vec![1.0]], SampleTime::Continuous, cert_continuous(),
            vec![], VERSION, DATE,
        ) else {
            // Only a name that is empty after sanitising may be refused.
            prop_assert!(name.trim().is_empty() || name.chars().all(|c| c.is_control() || c.is_whitespace()));
            return Ok(());
        };
        let rust = &emit(&a, Language::Rust).expect("emit")[0].contents;
        let doc_end = rust.find("\n// Generated literals").expect("end of module doc");
        prop_assert!(rust[..doc_end].lines().all(|l| l.is_empty() || l.starts_with("//!")));
        let py = &emit(&a, Language::Python).expect("emit")[0].contents;
        // Module, class and method docstrings: three pairs of quotes, no more.
        prop_assert_eq!(py.matches("\"\"\"").count(), 6);
        prop_assert!(!py.contains('\\'));
        for f in emit(&a, Language::C).expect("emit") {
            let c = &f.contents;
            let head_end = c.find(" */\n").expect("end of doc comment");
            prop_assert!(!c[..head_end].contains("*/"));
            prop_assert!(!c[2..head_end].contains("/*"));
            prop_assert!(!c.contains("??"));
        }
        prop_assert!(rust.is_ascii() && py.is_ascii());
    }
}
