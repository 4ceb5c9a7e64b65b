//! `s2c design --report` / `--plots` (issue 19): HTML by extension, SVG files, and output
//! paths refused before the loop runs.

use crate::common::{s2c, stderr};

fn design_nn4(extra: &[&str]) -> std::process::Output {
    let mut args = vec![
        "design",
        "--compleib",
        "NN4",
        "--spec",
        "H-infinity norm below 2.5",
        "--advisor",
        "rules",
    ];
    args.extend_from_slice(extra);
    s2c(&args)
}

#[test]
fn report_into_a_missing_directory_or_onto_a_directory_is_refused_before_the_loop() {
    let dir = std::env::temp_dir().join(format!("s2c-report-paths-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let missing = dir.join("no-such-dir").join("report.html");
    let file = dir.join("a-file.txt");
    std::fs::write(&file, "x").unwrap();
    let cases: [(&str, String, &str); 4] = [
        ("--report", missing.display().to_string(), "does not exist"),
        ("--report", dir.display().to_string(), "is a directory"),
        ("--plots", file.display().to_string(), "not a directory"),
        (
            "--plots",
            file.join("sub").display().to_string(),
            "is not a directory",
        ),
    ];
    for (flag, path, needle) in &cases {
        let o = design_nn4(&[flag, path]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{flag} {path}: {err}");
        assert!(
            err.contains(flag) && err.contains(needle),
            "{flag} {path}: {err}"
        );
        // Refused before the loop: no iteration ran.
        assert!(!err.contains("iteration 0"), "{flag} {path}: {err}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn report_html_and_plots_are_written_by_extension() {
    let dir = std::env::temp_dir().join(format!("s2c-report-html-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let html = dir.join("report.HTML");
    let md = dir.join("report.md");
    let plots = dir.join("plots").join("nn4");
    let o = design_nn4(&[
        "--report",
        html.to_str().unwrap(),
        "--plots",
        plots.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = std::fs::read_to_string(&html).unwrap();
    assert!(
        text.starts_with("<!DOCTYPE html>") && text.contains("<svg"),
        "{}",
        &text[..200.min(text.len())]
    );
    for name in ["poles", "transients", "sigma", "history"] {
        let svg = std::fs::read_to_string(plots.join(format!("{name}.svg"))).unwrap();
        assert!(
            svg.starts_with("<svg") && text.contains(svg.trim_end()),
            "{name}"
        );
    }
    // A met design has no conflict diagnosis, so no frontier plot.
    assert!(!plots.join("frontier.svg").exists());
    let o = design_nn4(&["--report", md.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = std::fs::read_to_string(&md).unwrap();
    assert!(text.starts_with("# s2c design report: NN4") && !text.contains("<svg"));
    std::fs::remove_dir_all(&dir).unwrap();
}
