//! Criterion benchmark of the HTML certification report (issue 19): what `--report
//! report.html` adds to an NN1 design with the paper's sentence. The design runs once,
//! outside the timing; timed are the five plots (the Monte Carlo re-simulation and the
//! frequency grid included) and the page, that is `DesignReport::to_html`.
#![allow(missing_docs)]

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use s2c::Designer;

fn report(c: &mut Criterion) {
    let plant = s2c::lti::compleib::plant("NN1").unwrap();
    let report = Designer::builder()
        .plant(plant.clone())
        .requirements_text(s2c::NN1_REQUIREMENTS)
        .build()
        .unwrap()
        .run()
        .unwrap();
    assert!(
        report.diagnosis.is_some(),
        "NN1 reports a conflict frontier"
    );
    let mut g = c.benchmark_group("report_html");
    g.sample_size(20);
    g.bench_function("NN1_to_html", |b| {
        b.iter(|| black_box(report.to_html(black_box(&plant)).unwrap().len()))
    });
    g.bench_function("NN1_figures", |b| {
        b.iter(|| {
            black_box(
                s2c::design::plots::figures(&report, black_box(&plant))
                    .unwrap()
                    .len(),
            )
        })
    });
    g.finish();
}

criterion_group!(benches, report);
criterion_main!(benches);
