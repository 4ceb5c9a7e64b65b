//! Dynamic output-feedback controllers (docs/method.md §5c): the emitted Rust (`no_std`),
//! C99 and Python run a sequence of measurements and must give the u sequence of
//! [`DynamicControllerArtifact::step`], the library's own simulation of the same discrete
//! controller (tolerance 1e-12 max(1, |u|), as for the static gains).

use std::path::Path;
use std::process::Command;

use crate::common::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use s2c_codegen::*;

fn matrix(rng: &mut ChaCha8Rng, r: usize, c: usize, scale: f64) -> Vec<Vec<f64>> {
    (0..r)
        .map(|_| (0..c).map(|_| scale * (rng.gen::<f64>() - 0.5)).collect())
        .collect()
}

/// A random controller with a contracting A_d (entries below 0.5/n_k: ρ(A_d) < 0.5).
fn random_controller(
    seed: u64,
    name: &str,
    nk: usize,
    ny: usize,
    nu: usize,
) -> DynamicControllerArtifact {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    DynamicControllerArtifact {
        plant_name: name.into(),
        plant_hash: hash(),
        a: matrix(&mut rng, nk, nk, 1.0 / nk as f64),
        b: matrix(&mut rng, nk, ny, 3.0),
        c: matrix(&mut rng, nu, nk, 3.0),
        d: matrix(&mut rng, nu, ny, 1.0),
        ts: 0.05,
        discretisation: Discretisation::Tustin,
        fastest_pole: Some(40.0),
        certificate: DynamicCertificate {
            gamma_a: Some(2.5),
            hinf_recomputed: 2.4999,
            certified: true,
            decay_rate: 0.7,
        },
        generator: "s2c test".into(),
        date: "2026-12-21".into(),
    }
}

fn measurements(seed: u64, ny: usize) -> Vec<Vec<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0xabc);
    (0..40)
        .map(|_| (0..ny).map(|_| spread(&mut rng)).collect())
        .collect()
}

fn expected(a: &DynamicControllerArtifact, ys: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let mut x = vec![0.0; a.dims().0];
    ys.iter().map(|y| a.step(&mut x, y).unwrap()).collect()
}

const CASES: [(&str, usize, usize, usize); 3] = [
    ("AC15", 4, 3, 2),
    ("NN2", 2, 1, 1),
    ("evil */ \"\"\" ??/", 7, 2, 3),
];

fn rust_driver(dir: &Path, module: &Path) -> std::path::PathBuf {
    let src = format!(
        r#"#[allow(dead_code)]
#[path = {module:?}]
mod controller;
use std::io::BufRead;
fn main() {{
    let mut k = controller::Controller::new();
    for line in std::io::stdin().lock().lines() {{
        let line = line.expect("stdin");
        if line.trim().is_empty() {{ continue; }}
        let v: Vec<f64> = line.split_whitespace().map(|t| t.parse().expect("number")).collect();
        let y: [f64; controller::NY] = v.try_into().expect("NY values");
        let u = k.step(&y);
        let s: Vec<String> = u.iter().map(|v| format!("{{v:?}}")).collect();
        println!("{{}}", s.join(" "));
    }}
}}
"#
    );
    let main = dir.join("driver.rs");
    std::fs::write(&main, src).unwrap();
    let exe = dir.join("rust_dyn_driver");
    run_ok(
        Command::new(rustc())
            .args(["--edition", "2021", "-D", "warnings", "-o"])
            .arg(&exe)
            .arg(&main),
        "",
    );
    exe
}

#[test]
fn rust_module_is_no_std_and_runs_the_library_sequence() {
    for (seed, &(name, nk, ny, nu)) in CASES.iter().enumerate() {
        let a = random_controller(seed as u64, name, nk, ny, nu);
        let files = emit_dynamic(&a, Language::Rust).unwrap();
        let dir = TempDir::new("dyn-rust");
        write_files(&files, dir.path()).unwrap();
        let module = dir.path().join(&files[0].name);
        let lib = dir.path().join("nostd.rs");
        std::fs::write(
            &lib,
            format!("#![no_std]\n#[path = {module:?}]\npub mod controller;\n"),
        )
        .unwrap();
        run_ok(
            Command::new(rustc())
                .args([
                    "--edition",
                    "2021",
                    "--crate-type",
                    "rlib",
                    "-D",
                    "warnings",
                    "--out-dir",
                ])
                .arg(dir.path())
                .arg(&lib),
            "",
        );
        let exe = rust_driver(dir.path(), &module);
        let ys = measurements(seed as u64, ny);
        let got = parse_rows(&run_ok(&mut Command::new(&exe), &states_text(&ys)));
        assert_close_rows(&got, &expected(&a, &ys), &format!("Rust {name}"));
    }
}

const C_DRIVER: &str = r#"#include <stdio.h>
#include "HEADER"

int main(void)
{
    s2c_controller_state s;
    double y[S2C_NY];
    double u[S2C_NU];
    int i;
    int j;
    s2c_reset(&s);
    for (;;) {
        for (j = 0; j < S2C_NY; ++j) {
            if (scanf("%lf", &y[j]) != 1) {
                return 0;
            }
        }
        s2c_step(&s, y, u);
        for (i = 0; i < S2C_NU; ++i) {
            printf("%.17g%s", u[i], i + 1 < S2C_NU ? " " : "\n");
        }
    }
}
"#;

#[test]
fn c_files_compile_as_c99_and_run_the_library_sequence() {
    let Some(cc) = c_compiler() else {
        println!("SKIPPED: no C compiler (cc, gcc or $CC) found");
        return;
    };
    for (seed, &(name, nk, ny, nu)) in CASES.iter().enumerate() {
        let a = random_controller(seed as u64, name, nk, ny, nu);
        let files = emit_dynamic(&a, Language::C).unwrap();
        assert_eq!(files.len(), 2);
        let dir = TempDir::new("dyn-c");
        write_files(&files, dir.path()).unwrap();
        let main = dir.path().join("driver.c");
        std::fs::write(&main, C_DRIVER.replace("HEADER", &files[0].name)).unwrap();
        let exe = dir.path().join("c_dyn_driver");
        run_ok(
            Command::new(&cc)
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
                .arg(dir.path().join(&files[1].name))
                .arg(&main),
            "",
        );
        let ys = measurements(seed as u64, ny);
        let got = parse_rows(&run_ok(&mut Command::new(&exe), &states_text(&ys)));
        assert_close_rows(&got, &expected(&a, &ys), &format!("C {name}"));
    }
}

#[test]
fn python_class_runs_the_library_sequence() {
    if !have("python3") {
        println!("SKIPPED: no python3");
        return;
    }
    for (seed, &(name, nk, ny, nu)) in CASES.iter().enumerate() {
        let a = random_controller(seed as u64, name, nk, ny, nu);
        let files = emit_dynamic(&a, Language::Python).unwrap();
        let dir = TempDir::new("dyn-py");
        write_files(&files, dir.path()).unwrap();
        let module = files[0].name.trim_end_matches(".py");
        let script = format!(
            "import sys\nsys.path.insert(0, {dir:?})\nimport {module} as m\nk = m.HInfDynamicController()\n\
             for line in sys.stdin:\n    if line.strip():\n        u = k.step([float(t) for t in line.split()])\n        print(' '.join(repr(v) for v in u))\n",
            dir = dir.path().display().to_string()
        );
        let ys = measurements(seed as u64, ny);
        let got = parse_rows(&run_ok(
            Command::new("python3").args(["-c", &script]),
            &states_text(&ys),
        ));
        assert_close_rows(&got, &expected(&a, &ys), &format!("Python {name}"));
    }
}

#[test]
fn bad_artifacts_are_refused_naming_the_field() {
    let mut a = random_controller(1, "x", 2, 1, 1);
    a.b[1].push(1.0);
    let e = emit_dynamic(&a, Language::C).unwrap_err().to_string();
    assert!(e.contains("B_d"), "{e}");
    let mut a = random_controller(1, "x", 2, 1, 1);
    a.a[0][0] = f64::NAN;
    assert!(emit_dynamic(&a, Language::Rust)
        .unwrap_err()
        .to_string()
        .contains("A_d"));
    let mut a = random_controller(1, "x", 2, 1, 1);
    a.certificate.hinf_recomputed = 3.0; // above γ_a = 2.5 while claiming certified
    assert!(emit_dynamic(&a, Language::Python)
        .unwrap_err()
        .to_string()
        .contains("certified"));
    let mut a = random_controller(1, "x", 2, 1, 1);
    a.ts = 0.0;
    assert!(emit_dynamic(&a, Language::Python)
        .unwrap_err()
        .to_string()
        .contains("ts"));
}

#[test]
fn comments_state_the_discretisation_and_the_certificate() {
    let mut a = random_controller(2, "AC15", 4, 3, 2);
    let c = &emit_dynamic(&a, Language::C).unwrap()[1].contents;
    assert!(c.contains("discretised by Tustin"), "{c}");
    assert!(c.contains("gamma_a (certified level"));
    assert!(c.contains("CERTIFIED"));
    assert!(c.contains("omega T = 2.0 > 0.1"), "{c}");
    a.discretisation = Discretisation::Native;
    a.certificate.certified = false;
    let r = &emit_dynamic(&a, Language::Rust).unwrap()[0].contents;
    assert!(r.contains("designed natively in discrete time"));
    assert!(r.contains("NOT CERTIFIED"));
}
