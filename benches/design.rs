//! Criterion benchmarks of the whole S2C loop (issue 7): NN1 with the paper's sentence,
//! and all 18 bundled problems in sequence with docs/experiment.md's frozen requirements.
#![allow(missing_docs)]

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use s2c::{Designer, SearchAdvisor, SearchOptions};
use s2c_experiment::{
    experiment_plant, frozen_row, parsed_requirements, TimeReading, HF2D_PROBLEMS, PAPER_PROBLEMS,
};

fn nn1(c: &mut Criterion) {
    let mut g = c.benchmark_group("design_loop");
    g.sample_size(10);
    g.bench_function("NN1_paper_sentence", |b| {
        b.iter(|| {
            let r = Designer::builder()
                .compleib("NN1")
                .requirements_text(black_box(s2c::NN1_REQUIREMENTS))
                .build()
                .unwrap()
                .run()
                .unwrap();
            black_box(r.outcome)
        })
    });
    let jobs: Vec<_> = PAPER_PROBLEMS
        .iter()
        .chain(HF2D_PROBLEMS.iter())
        .map(|p| {
            let plant = experiment_plant(p, TimeReading::AsStated).unwrap();
            let row = frozen_row(p, TimeReading::AsStated).unwrap().unwrap();
            let summary = s2c::design::designer::plant_summary(&plant).unwrap();
            let req = parsed_requirements(&row, &summary).unwrap();
            (plant, req)
        })
        .collect();
    g.bench_function("all_18_in_sequence", |b| {
        b.iter(|| {
            for (plant, req) in &jobs {
                let r = Designer::builder()
                    .plant(plant.clone())
                    .requirements(req.clone())
                    .build()
                    .unwrap()
                    .run()
                    .unwrap();
                black_box(r.outcome);
            }
        })
    });
    g.finish();
}

/// One adaptation step of each advisor: iteration 0, the advisor's step (the search's
/// probes included), iteration 1 and the delivery (the fixed-gain certificates of the
/// delivered K); the conflict diagnosis is off so that only the loop is timed.
fn iteration(c: &mut Criterion) {
    let mut g = c.benchmark_group("design_iteration");
    g.sample_size(10);
    for name in ["NN1", "AC15"] {
        let plant = experiment_plant(name, TimeReading::AsStated).unwrap();
        let row = frozen_row(name, TimeReading::AsStated).unwrap().unwrap();
        let summary = s2c::design::designer::plant_summary(&plant).unwrap();
        let req = parsed_requirements(&row, &summary).unwrap();
        for advisor in ["rules", "search"] {
            g.bench_function(format!("{advisor}/{name}"), |b| {
                b.iter(|| {
                    let builder = Designer::builder()
                        .plant(plant.clone())
                        .requirements(black_box(req.clone()))
                        .max_iterations(2)
                        .diagnose(false);
                    let builder = if advisor == "search" {
                        let s =
                            SearchAdvisor::new(plant.clone(), SearchOptions::default()).unwrap();
                        builder.advisor(s)
                    } else {
                        builder.advisor(s2c::agent::HeuristicAdvisor::default())
                    };
                    black_box(builder.build().unwrap().run().unwrap().lmi_solves)
                })
            });
        }
    }
    g.finish();
}

criterion_group!(benches, nn1, iteration);
criterion_main!(benches);
