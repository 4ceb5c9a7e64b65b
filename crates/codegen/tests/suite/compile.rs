//! Compile and run the generated controllers with the real toolchains (rustc, the system
//! C compiler, python3) and compare their u with K x computed here in Rust.
//!
//! Reference: u = K x evaluated in this test from the artifact's own K (the library's
//! value); tolerance 1e-12 max(1, |u|) as issue 7 asks. The read-back of K itself is
//! compared bit for bit, which tests that every emitted literal round-trips.

use std::path::Path;
use std::process::Command;

use crate::common::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use s2c_codegen::*;

/// Cases: (plant name, nu, nx, discrete). One name is hostile, to show that sanitising
/// keeps every file compilable; one case is discrete, to compile the TS constants.
const CASES: [(&str, usize, usize, bool); 4] = [
    ("NN1", 1, 1, false),
    ("AC4", 2, 5, false),
    ("DIS5", 3, 4, true),
    (
        "evil */ \"\"\" \\ ??/\n#define X 1 //! \u{3b3} \u{2016} \u{2066}bidi",
        4,
        13,
        false,
    ),
];

fn case_artifact(
    seed: u64,
    name: &str,
    nu: usize,
    nx: usize,
    discrete: bool,
) -> ControllerArtifact {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let k = random_gain(&mut rng, nu, nx);
    if discrete {
        discrete_artifact(name, k)
    } else {
        artifact(name, k)
    }
}

/// 50 seeded random states.
fn random_states(seed: u64, nx: usize) -> Vec<Vec<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x5eed);
    (0..50)
        .map(|_| (0..nx).map(|_| spread(&mut rng)).collect())
        .collect()
}

fn expected(a: &ControllerArtifact, xs: &[Vec<f64>]) -> Vec<Vec<f64>> {
    xs.iter()
        .map(|x| {
            a.k.iter()
                .map(|row| row.iter().zip(x).map(|(k, x)| k * x).sum())
                .collect()
        })
        .collect()
}

/// Extreme literals plus random bit patterns: every one must read back bit for bit.
fn extreme_gain() -> Vec<Vec<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(77);
    let mut random = Vec::new();
    while random.len() < 8 {
        let v = f64::from_bits(rng.gen::<u64>());
        if v.is_finite() {
            random.push(v);
        }
    }
    vec![
        vec![1e300, -0.0, 5e-324, f64::MAX],
        vec![f64::MIN_POSITIVE, -1.2345678901234567e-200, 0.1, 1.0 / 3.0],
        vec![
            -f64::MAX,
            1e16,
            123456789.0,
            f64::from_bits(0x000f_ffff_ffff_ffff),
        ],
        random[..4].to_vec(),
        random[4..].to_vec(),
    ]
}

fn file<'a>(files: &'a [GeneratedFile], ext: &str) -> &'a GeneratedFile {
    files
        .iter()
        .find(|f| f.name.ends_with(ext))
        .unwrap_or_else(|| panic!("no {ext} file"))
}

// ---------------------------------------------------------------- Rust

/// Build the driver binary for a generated Rust module; returns its path.
fn rust_driver(dir: &Path, module: &Path) -> std::path::PathBuf {
    let src = format!(
        r#"#[allow(dead_code)]
#[path = {module:?}]
mod controller;
use std::io::BufRead;
fn print(v: &[f64]) {{
    let s: Vec<String> = v.iter().map(|v| format!("{{v:?}}")).collect();
    println!("{{}}", s.join(" "));
}}
fn main() {{
    if std::env::args().nth(1).as_deref() == Some("k") {{
        for row in controller::K.iter() {{ print(row); }}
        return;
    }}
    for line in std::io::stdin().lock().lines() {{
        let line = line.expect("stdin");
        if line.trim().is_empty() {{ continue; }}
        let v: Vec<f64> = line.split_whitespace().map(|t| t.parse().expect("number")).collect();
        let x: [f64; controller::NX] = v.try_into().expect("NX values");
        print(&controller::control(&x));
    }}
}}
"#
    );
    let main = dir.join("driver.rs");
    std::fs::write(&main, src).expect("write driver");
    let exe = dir.join("rust_driver");
    run_ok(
        Command::new(rustc())
            .args(["--edition", "2021", "-o"])
            .arg(&exe)
            .arg(&main),
        "",
    );
    exe
}

fn rust_in_file_test(dir: &Path, module: &Path) -> std::process::Output {
    let exe = dir.join("rust_selftest");
    run_ok(
        Command::new(rustc())
            .args(["--edition", "2021", "--test", "-D", "warnings", "-o"])
            .arg(&exe)
            .arg(module),
        "",
    );
    run(&mut Command::new(&exe), "")
}

#[test]
fn rust_module_passes_its_own_test_is_no_std_and_computes_k_x() {
    for (seed, &(name, nu, nx, discrete)) in CASES.iter().enumerate() {
        let a = case_artifact(seed as u64, name, nu, nx, discrete);
        let files = emit(&a, Language::Rust).expect("emit");
        let dir = TempDir::new("rust");
        write_files(&files, dir.path()).expect("write");
        let module = dir.path().join(&files[0].name);

        // The in-file test: two tests, both pass.
        let out = rust_in_file_test(dir.path(), &module);
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(
            out.status.success(),
            "{name}: in-file test failed:\n{stdout}"
        );
        assert!(
            stdout.contains("test result: ok. 2 passed"),
            "{name}: {stdout}"
        );

        // Included in a #![no_std] library: core only, no std, no alloc.
        let lib = dir.path().join("nostd.rs");
        std::fs::write(
            &lib,
            format!("#![no_std]\n#[path = {module:?}]\npub mod controller;\n"),
        )
        .expect("write lib");
        run_ok(
            Command::new(rustc())
                .args([
                    "--edition",
                    "2021",
                    "--crate-type",
                    "rlib",
                    "-D",
                    "warnings",
                ])
                .arg("--out-dir")
                .arg(dir.path())
                .arg(&lib),
            "",
        );

        // The driver: u for 50 random x equals K x.
        let exe = rust_driver(dir.path(), &module);
        let xs = random_states(seed as u64, nx);
        let got = parse_rows(&run_ok(&mut Command::new(&exe), &states_text(&xs)));
        assert_close_rows(&got, &expected(&a, &xs), &format!("Rust {name}"));
        let k = parse_rows(&run_ok(Command::new(&exe).arg("k"), ""));
        assert_same_bits(&k, &a.k, &format!("Rust {name} K"));
    }
}

#[test]
fn rust_in_file_test_fails_for_a_wrong_gain() {
    // The generated self-test must be able to fail: change one K entry after emission.
    let a = artifact("tamper", vec![vec![1.5, -2.25]]);
    let mut files = emit(&a, Language::Rust).expect("emit");
    let before = files[0].contents.clone();
    files[0].contents = before.replacen("1.5, -2.25", "1.5, -2.5", 1);
    assert_ne!(files[0].contents, before, "the K literal was not found");
    let dir = TempDir::new("tamper");
    write_files(&files, dir.path()).expect("write");
    let out = rust_in_file_test(dir.path(), &dir.path().join(&files[0].name));
    assert!(
        !out.status.success(),
        "the in-file test passed with a wrong K"
    );
}

#[test]
fn rust_literals_read_back_exactly() {
    let a = artifact("extreme", extreme_gain());
    let files = emit(&a, Language::Rust).expect("emit");
    let dir = TempDir::new("rust-extreme");
    write_files(&files, dir.path()).expect("write");
    let module = dir.path().join(&files[0].name);
    let exe = rust_driver(dir.path(), &module);
    let k = parse_rows(&run_ok(Command::new(&exe).arg("k"), ""));
    assert_same_bits(&k, &a.k, "Rust extreme K");
    // Its in-file column test also passes with these values.
    let out = rust_in_file_test(dir.path(), &module);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
}

// ---------------------------------------------------------------- C

const C_DRIVER: &str = r#"#include <stdio.h>
#include "HEADER"

int main(int argc, char **argv)
{
    double x[S2C_NX];
    double u[S2C_NU];
    int i;
    int j;
    (void)argv;
    if (argc > 1) {
        for (i = 0; i < S2C_NU; ++i) {
            for (j = 0; j < S2C_NX; ++j) {
                printf("%.17g%s", s2c_K[i][j], j + 1 < S2C_NX ? " " : "\n");
            }
        }
        return 0;
    }
    for (;;) {
        for (j = 0; j < S2C_NX; ++j) {
            if (scanf("%lf", &x[j]) != 1) {
                return 0;
            }
        }
        s2c_control(x, u);
        for (i = 0; i < S2C_NU; ++i) {
            printf("%.17g%s", u[i], i + 1 < S2C_NU ? " " : "\n");
        }
    }
}
"#;

fn c_driver(cc: &str, dir: &Path, files: &[GeneratedFile]) -> std::path::PathBuf {
    let header = file(files, ".h");
    let source = file(files, ".c");
    let main = dir.join("driver.c");
    std::fs::write(&main, C_DRIVER.replace("HEADER", &header.name)).expect("write driver");
    let exe = dir.join("c_driver");
    run_ok(
        Command::new(cc)
            .args([
                "-std=c99",
                "-Wall",
                "-Wextra",
                "-Werror",
                "-pedantic",
                "-O2",
                "-o",
            ])
            .arg(&exe)
            .arg(dir.join(&source.name))
            .arg(&main),
        "",
    );
    exe
}

#[test]
fn c_files_compile_as_c99_and_compute_k_x() {
    let Some(cc) = c_compiler() else {
        println!("SKIPPED: no C compiler (cc, gcc or $CC) found");
        return;
    };
    for (seed, &(name, nu, nx, discrete)) in CASES.iter().enumerate() {
        let a = case_artifact(seed as u64, name, nu, nx, discrete);
        let files = emit(&a, Language::C).expect("emit");
        assert_eq!(files.len(), 2);
        let dir = TempDir::new("c");
        write_files(&files, dir.path()).expect("write");
        let exe = c_driver(&cc, dir.path(), &files);
        let xs = random_states(seed as u64, nx);
        let got = parse_rows(&run_ok(&mut Command::new(&exe), &states_text(&xs)));
        assert_close_rows(&got, &expected(&a, &xs), &format!("C {name}"));
        let k = parse_rows(&run_ok(Command::new(&exe).arg("k"), ""));
        assert_same_bits(&k, &a.k, &format!("C {name} K"));
    }
}

#[test]
fn c_header_links_from_cpp() {
    // The header's extern "C" block: a C++ driver links against the C object file.
    let (Some(cc), true) = (c_compiler(), have("c++")) else {
        println!("SKIPPED: no C and C++ compiler pair found");
        return;
    };
    let (name, nu, nx, discrete) = CASES[1];
    let a = case_artifact(1, name, nu, nx, discrete);
    let files = emit(&a, Language::C).expect("emit");
    let dir = TempDir::new("cpp");
    write_files(&files, dir.path()).expect("write");
    let obj = dir.path().join("controller.o");
    run_ok(
        Command::new(&cc)
            .args([
                "-std=c99",
                "-Wall",
                "-Wextra",
                "-Werror",
                "-pedantic",
                "-c",
                "-o",
            ])
            .arg(&obj)
            .arg(dir.path().join(&file(&files, ".c").name)),
        "",
    );
    let main = dir.path().join("driver.cpp");
    std::fs::write(&main, C_DRIVER.replace("HEADER", &file(&files, ".h").name)).expect("write");
    let exe = dir.path().join("cpp_driver");
    run_ok(
        Command::new("c++")
            .args(["-Wall", "-Wextra", "-Werror", "-pedantic", "-o"])
            .arg(&exe)
            .arg(&main)
            .arg(&obj),
        "",
    );
    let xs = random_states(1, nx);
    let got = parse_rows(&run_ok(&mut Command::new(&exe), &states_text(&xs)));
    assert_close_rows(&got, &expected(&a, &xs), "C++ driver");
}

#[test]
fn c_literals_read_back_exactly() {
    let Some(cc) = c_compiler() else {
        println!("SKIPPED: no C compiler (cc, gcc or $CC) found");
        return;
    };
    let a = artifact("extreme", extreme_gain());
    let files = emit(&a, Language::C).expect("emit");
    let dir = TempDir::new("c-extreme");
    write_files(&files, dir.path()).expect("write");
    let exe = c_driver(&cc, dir.path(), &files);
    let k = parse_rows(&run_ok(Command::new(&exe).arg("k"), ""));
    assert_same_bits(&k, &a.k, "C extreme K");
}

// ---------------------------------------------------------------- Python

const PY_DRIVER: &str = r#"import importlib
import sys

sys.path.insert(0, sys.argv[1])
mod = importlib.import_module(sys.argv[2])
c = mod.HInfController()
mode = sys.argv[3]
if mode == "k":
    for row in c.K:
        print(" ".join(repr(v) for v in row))
elif mode == "cert":
    cert = c.CERTIFICATE
    print(repr(cert["gamma_certified"]), repr(cert["hinf_recomputed"]), int(cert["certified"]))
elif mode == "badlen":
    for n in (c.NX - 1, c.NX + 1):
        try:
            c.control([0.0] * n)
            print("accepted", n)
        except ValueError:
            print("ValueError", n)
else:
    for line in sys.stdin:
        if line.strip():
            u = c.control([float(t) for t in line.split()])
            assert isinstance(u, list) and len(u) == c.NU
            print(" ".join(repr(v) for v in u))
"#;

fn python_run(dir: &Path, module: &str, mode: &str, stdin: &str) -> String {
    let driver = dir.join("driver.py");
    std::fs::write(&driver, PY_DRIVER).expect("write driver");
    run_ok(
        Command::new("python3")
            .args(["-B", "-W", "error"])
            .arg(&driver)
            .arg(dir)
            .args([module, mode]),
        stdin,
    )
}

#[test]
fn python_class_computes_k_x_and_checks_the_length() {
    if !have("python3") {
        println!("SKIPPED: python3 not found");
        return;
    }
    for (seed, &(name, nu, nx, discrete)) in CASES.iter().enumerate() {
        let a = case_artifact(seed as u64, name, nu, nx, discrete);
        let files = emit(&a, Language::Python).expect("emit");
        let dir = TempDir::new("py");
        write_files(&files, dir.path()).expect("write");
        let module = files[0].name.trim_end_matches(".py");
        let xs = random_states(seed as u64, nx);
        let got = parse_rows(&python_run(dir.path(), module, "x", &states_text(&xs)));
        assert_close_rows(&got, &expected(&a, &xs), &format!("Python {name}"));
        let k = parse_rows(&python_run(dir.path(), module, "k", ""));
        assert_same_bits(&k, &a.k, &format!("Python {name} K"));
        let cert = parse_rows(&python_run(dir.path(), module, "cert", ""));
        let c = &a.certificate;
        let want = vec![vec![
            c.gamma_certified,
            c.hinf_recomputed,
            f64::from(u8::from(c.certified)),
        ]];
        assert_same_bits(&cert, &want, &format!("Python {name} CERTIFICATE"));
        let bad = python_run(dir.path(), module, "badlen", "");
        assert_eq!(
            bad.lines().collect::<Vec<_>>(),
            vec![
                format!("ValueError {}", nx - 1),
                format!("ValueError {}", nx + 1)
            ],
            "Python {name}: wrong lengths must raise ValueError"
        );
    }
}

#[test]
fn python_literals_read_back_exactly() {
    if !have("python3") {
        println!("SKIPPED: python3 not found");
        return;
    }
    let a = artifact("extreme", extreme_gain());
    let files = emit(&a, Language::Python).expect("emit");
    let dir = TempDir::new("py-extreme");
    write_files(&files, dir.path()).expect("write");
    let k = parse_rows(&python_run(
        dir.path(),
        files[0].name.trim_end_matches(".py"),
        "k",
        "",
    ));
    assert_same_bits(&k, &a.k, "Python extreme K");
}

#[test]
fn rust_module_is_clippy_clean_when_clippy_is_installed() {
    // Users include the module in their own crates; it should not add lint noise there.
    if !have("clippy-driver") {
        println!("SKIPPED: clippy-driver not found");
        return;
    }
    let (name, nu, nx, discrete) = CASES[2];
    let a = case_artifact(2, name, nu, nx, discrete);
    let files = emit(&a, Language::Rust).expect("emit");
    let dir = TempDir::new("clippy");
    write_files(&files, dir.path()).expect("write");
    run_ok(
        Command::new("clippy-driver")
            .args([
                "--edition",
                "2021",
                "--test",
                "-D",
                "warnings",
                "-W",
                "clippy::pedantic",
                "-o",
            ])
            .arg(dir.path().join("selftest"))
            .arg(dir.path().join(&files[0].name)),
        "",
    );
}

#[test]
fn python_module_with_an_infinite_norm_imports() {
    // An unstable, uncertified design: ||T_zw|| = inf must still be valid Python.
    if !have("python3") {
        println!("SKIPPED: python3 not found");
        return;
    }
    let cert = CertificateSummary {
        certified: false,
        certified_image: false,
        hinf_recomputed: f64::INFINITY,
        max_re_eig: 0.5,
        psi_max_eig: f64::NAN,
        reason: Some("closed loop unstable".into()),
        ..cert_continuous()
    };
    let a = ControllerArtifact::new(
        "unstable",
        &hash(),
        vec![vec![2.0, -1.0]],
        SampleTime::Continuous,
        cert,
        vec![],
        VERSION,
        DATE,
    )
    .expect("artifact");
    let files = emit(&a, Language::Python).expect("emit");
    let dir = TempDir::new("py-inf");
    write_files(&files, dir.path()).expect("write");
    let out = python_run(dir.path(), "unstable_controller", "cert", "");
    assert_eq!(
        out.split_whitespace().collect::<Vec<_>>(),
        ["1.5015", "inf", "0"]
    );
}
