//! Generated code from real designs (issue 7): the NN1 design (continuous) and the DIS5
//! design (discrete, K_d) are emitted as C and Python, compiled or run with the system
//! tools, and their u is compared with the library's u = K x (faer's matrix product on
//! the report's gain) to 1e-12 · max(1, |u|). s2c-codegen's own tests cover the
//! emitters in depth (Rust with rustc, C, C++, Python; literals bit for bit).

use std::path::PathBuf;
use std::process::Command;

use s2c_codegen::{emit, write_files, Language};
use s2c_design::{controller_artifact, Designer};

fn report(name: &str, text: &str) -> s2c_design::DesignReport {
    Designer::builder()
        .compleib(name)
        .requirements_text(text)
        .build()
        .unwrap()
        .run()
        .unwrap()
}

fn states(nx: usize) -> Vec<Vec<f64>> {
    // A fixed, deterministic spread of states (no RNG needed): x_j = sin(7 i + 3 j) · 10^(j mod 3).
    (0..20)
        .map(|i| {
            (0..nx)
                .map(|j| ((7 * i + 3 * j) as f64).sin() * 10f64.powi((j % 3) as i32))
                .collect()
        })
        .collect()
}

fn library_u(k: &[Vec<f64>], x: &[f64]) -> Vec<f64> {
    let km = faer::Mat::from_fn(k.len(), k[0].len(), |i, j| k[i][j]);
    let xm = faer::Mat::from_fn(x.len(), 1, |i, _| x[i]);
    let u = &km * &xm;
    (0..u.nrows()).map(|i| u[(i, 0)]).collect()
}

fn tempdir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("s2c-root-codegen-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn compare(name: &str, k: &[Vec<f64>], xs: &[Vec<f64>], out: &str) {
    let rows: Vec<Vec<f64>> = out
        .lines()
        .map(|l| l.split_whitespace().map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), xs.len(), "{name}: {out}");
    for (x, got) in xs.iter().zip(&rows) {
        let want = library_u(k, x);
        assert_eq!(got.len(), want.len());
        for (g, w) in got.iter().zip(&want) {
            assert!(
                (g - w).abs() <= 1e-12 * w.abs().max(1.0),
                "{name}: u = {g}, library {w}"
            );
        }
    }
}

fn check_c(tag: &str, r: &s2c_design::DesignReport) {
    let a = controller_artifact(r, "2026-12-14").unwrap();
    let dir = tempdir(tag);
    let files = emit(&a, Language::C).unwrap();
    write_files(&files, &dir).unwrap();
    let header = files
        .iter()
        .find(|f| f.name.ends_with(".h"))
        .unwrap()
        .name
        .clone();
    let source = files
        .iter()
        .find(|f| f.name.ends_with(".c"))
        .unwrap()
        .name
        .clone();
    let xs = states(a.nx);
    let mut driver = format!("#include <stdio.h>\n#include \"{header}\"\nint main(void) {{\n");
    for x in &xs {
        let lits: Vec<String> = x.iter().map(|v| format!("{v:e}")).collect();
        driver.push_str(&format!(
            "  {{ const double x[S2C_NX] = {{{}}}; double u[S2C_NU]; s2c_control(x, u);\n    for (int i = 0; i < S2C_NU; i++) {{ printf(\"%.17g \", u[i]); }}\n    printf(\"\\n\"); }}\n",
            lits.join(", ")
        ));
    }
    driver.push_str("  return 0;\n}\n");
    std::fs::write(dir.join("driver.c"), driver).unwrap();
    let exe = dir.join("driver");
    let status = Command::new("cc")
        .args(["-std=c99", "-Wall", "-Werror", "-O2", "-o"])
        .arg(&exe)
        .arg(dir.join("driver.c"))
        .arg(dir.join(&source))
        .status()
        .expect("the system C compiler (cc) is assumed on every machine");
    assert!(status.success());
    let out = Command::new(&exe).output().unwrap();
    assert!(out.status.success());
    compare(tag, &a.k, &xs, &String::from_utf8(out.stdout).unwrap());
    if Command::new("python3").arg("--version").output().is_ok() {
        let files = emit(&a, Language::Python).unwrap();
        write_files(&files, &dir).unwrap();
        let module = files[0].name.trim_end_matches(".py").to_string();
        let xs_py: Vec<String> = xs
            .iter()
            .map(|x| {
                format!(
                    "[{}]",
                    x.iter()
                        .map(|v| format!("{v:e}"))
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            })
            .collect();
        let script = format!(
            "import {module}\nc = {module}.HInfController()\nfor x in [{}]:\n    print(' '.join(repr(v) for v in c.control(x)))\n",
            xs_py.join(", ")
        );
        let out = Command::new("python3")
            .arg("-c")
            .arg(script)
            .current_dir(&dir)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        compare(tag, &a.k, &xs, &String::from_utf8(out.stdout).unwrap());
    } else {
        println!("python3 not found: the Python controller was not run");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn nn1_design_emitted_as_c_and_python_computes_the_librarys_u() {
    let r = report("NN1", s2c_design::NN1_REQUIREMENTS);
    assert!(r.certified);
    check_c("nn1", &r);
}

#[test]
fn dis5_design_emits_k_d_with_the_discrete_statement() {
    let r = report(
        "DIS5",
        "H-infinity norm below 2.4; settling time under 46 s",
    );
    let a = controller_artifact(&r, "2026-12-14").unwrap();
    // The discrete plant's gain is K_d, not the image's K.
    assert_eq!(&a.k, r.controller.as_ref().unwrap().k_d.as_ref().unwrap());
    let files = emit(&a, Language::Rust).unwrap();
    // Native synthesis: the comments say the discrete loop itself is certified.
    assert!(
        files[0].contents.contains("itself is LMI-certified"),
        "{}",
        files[0].contents
    );
    check_c("dis5", &r);
}
