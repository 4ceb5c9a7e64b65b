//! Issue 19 "Must show" at the library level: the HTML certification report and its plots.
//! Every SVG is rendered to pixels by a real SVG renderer (resvg) and each plot area must
//! hold coloured (data) pixels; the HTML is parsed by a real HTML parser (scraper) and
//! must have its sections; the re-simulated worst Monte Carlo trial is the one the report
//! states.

use std::sync::OnceLock;

use s2c_adapt::RequirementKind;
use s2c_design::plots::{figures, transients};
use s2c_design::{DesignError, DesignReport, Designer, Figure, NN1_REQUIREMENTS};
use s2c_lti::Plant;

const DIS5: &str = "Design a robust H-infinity controller for the DIS5 system with the following requirements: Minimize overshoot (target less than 10%, high priority); Fast settling time (target 46 seconds with 5.75s tolerance); Good disturbance rejection (H-infinity norm less than 2.4); Ensure adequate stability margins with decay rate α ≥ 0.08478.";

/// NN1 (continuous, best effort with a conflict diagnosis; three iterations keep the test
/// fast) and DIS5 (discrete, met), each with its plant.
fn case(name: &str) -> &'static (Plant, DesignReport) {
    static NN1: OnceLock<(Plant, DesignReport)> = OnceLock::new();
    static DIS: OnceLock<(Plant, DesignReport)> = OnceLock::new();
    let (cell, text, iterations) = match name {
        "NN1" => (&NN1, NN1_REQUIREMENTS, 3),
        _ => (&DIS, DIS5, 10),
    };
    cell.get_or_init(|| {
        let plant = s2c_lti::compleib::plant(name).unwrap();
        let report = Designer::builder()
            .plant(plant.clone())
            .requirements_text(text)
            .max_iterations(iterations)
            .build()
            .unwrap()
            .run()
            .unwrap();
        (plant, report)
    })
}

fn measured(r: &DesignReport, kind: RequirementKind) -> f64 {
    r.requirements_met
        .iter()
        .find(|j| j.requirement == kind)
        .unwrap()
        .measured
}

#[test]
fn the_worst_resimulated_trial_is_the_one_the_report_states() {
    for name in ["NN1", "DIS5"] {
        let (plant, report) = case(name);
        let t = transients(report, plant).unwrap().unwrap();
        assert_eq!(t.trajectories.norms.len(), 50, "{name}");
        let worst = &t.trajectories.metrics[t.worst_overshoot];
        // Same seeded initial states, same loop, same samples: equal, not merely close.
        assert_eq!(
            worst.overshoot.to_bits(),
            measured(report, RequirementKind::Overshoot).to_bits(),
            "{name}"
        );
        let chosen = &report.iterations[report.chosen_iteration.unwrap() as usize];
        assert_eq!(Some(worst.overshoot), chosen.overshoot_worst, "{name}");
        let slowest = &t.trajectories.metrics[t.worst_settling.unwrap()];
        assert_eq!(
            slowest.settling_time,
            Some(measured(report, RequirementKind::SettlingTime)),
            "{name}"
        );
        // The plotted norms are those the metrics were computed from.
        let norms = &t.trajectories.norms[t.worst_overshoot];
        let peak = norms.iter().copied().fold(0.0, f64::max);
        assert_eq!(
            (peak / norms[0] - 1.0).to_bits(),
            worst.overshoot.to_bits(),
            "{name}"
        );
        // The certified envelope bounds every sample of every trial.
        assert!(!t.envelopes.is_empty(), "{name}: no certified envelope");
        let time = t.trajectories.time();
        for n in &t.trajectories.norms {
            for (k, v) in n.iter().enumerate() {
                let e = t.envelope_at(time[k]).unwrap();
                assert!(
                    *v <= e * (1.0 + 1e-9),
                    "{name}: {v} above the envelope {e} at t = {}",
                    time[k]
                );
            }
        }
    }
}

/// The region of each plot panel of a figure, as (x0, y0, x1, y1) pixels: the part left
/// of the legend column, split into its panels.
fn panels(f: &Figure, w: u32, h: u32, report: &DesignReport) -> Vec<(u32, u32, u32, u32)> {
    match f.name {
        "poles" => vec![(0, 0, 430, h), (430, 0, 860, h)],
        "history" => {
            let n = 5;
            let ph = (h - 30) / n;
            (0..n)
                .map(|i| (0, 30 + i * ph, 790, 30 + (i + 1) * ph))
                .collect()
        }
        "frontier" => {
            let n = report.diagnosis.as_ref().unwrap().frontiers.len() as u32;
            (0..n)
                .map(|i| (0, i * h / n, 800, (i + 1) * h / n))
                .collect()
        }
        _ => vec![(0, 0, 800.min(w), h)],
    }
}

/// The colours of the data series (blue, orange, green, red, gold).
const PALETTE: [(u8, u8, u8); 5] = [
    (31, 119, 180),
    (255, 127, 14),
    (44, 160, 44),
    (214, 39, 40),
    (242, 183, 5),
];

/// Rendered pixels in one of the series' colours: not white, black text, the grey grid,
/// nor the pale tints of shaded regions and highlights.
fn coloured_pixels(
    pixmap: &resvg::tiny_skia::Pixmap,
    (x0, y0, x1, y1): (u32, u32, u32, u32),
) -> usize {
    let w = pixmap.width();
    let data = pixmap.data();
    let mut n = 0;
    for y in y0..y1.min(pixmap.height()) {
        for x in x0..x1.min(w) {
            let i = 4 * (y * w + x) as usize;
            let p = (data[i], data[i + 1], data[i + 2]);
            let near = |c: &(u8, u8, u8)| {
                p.0.abs_diff(c.0) <= 40 && p.1.abs_diff(c.1) <= 40 && p.2.abs_diff(c.2) <= 40
            };
            if PALETTE.iter().any(near) {
                n += 1;
            }
        }
    }
    n
}

/// The fewest coloured pixels a plot panel must have: four pole markers make about 400.
const MIN_COLOURED: usize = 300;

fn render(svg: &str) -> resvg::tiny_skia::Pixmap {
    let tree = resvg::usvg::Tree::from_str(
        svg,
        &resvg::usvg::Options::default(),
        &resvg::usvg::Resolvers::default(),
    )
    .unwrap();
    let size = tree.size().to_int_size();
    let mut pixmap = resvg::tiny_skia::Pixmap::new(size.width(), size.height()).unwrap();
    resvg::render(
        &tree,
        resvg::tiny_skia::Transform::default(),
        &mut pixmap.as_mut(),
    );
    pixmap
}

#[test]
fn every_plot_renders_and_draws_data_in_each_plot_area() {
    for name in ["NN1", "DIS5"] {
        let (plant, report) = case(name);
        let figs = figures(report, plant).unwrap();
        let names: Vec<&str> = figs.iter().map(|f| f.name).collect();
        let mut want = vec!["poles", "transients", "sigma", "history"];
        if report.diagnosis.is_some() {
            want.push("frontier");
        }
        assert_eq!(names, want, "{name}");
        for f in &figs {
            let pixmap = render(&f.svg);
            // The canvas is painted (plotters fills it white): nothing transparent.
            assert!(
                pixmap.data().chunks(4).all(|p| p[3] == 255),
                "{name} {}",
                f.name
            );
            for (i, area) in panels(f, pixmap.width(), pixmap.height(), report)
                .into_iter()
                .enumerate()
            {
                let n = coloured_pixels(&pixmap, area);
                // The κ panel of a run without a κ bound has no data: the check sees
                // that (and so can fail).
                let no_kappa = report
                    .iterations
                    .iter()
                    .all(|it| it.targets.condition_bound.is_none());
                if f.name == "history" && i == 2 && no_kappa {
                    eprintln!(
                        "{name} {} panel {i} (no κ in this run): {n} coloured pixels",
                        f.name
                    );
                    assert!(
                        n < MIN_COLOURED / 10,
                        "{name}: {n} coloured pixels in an empty panel"
                    );
                    continue;
                }
                let size = ((area.2 - area.0) * (area.3 - area.1)) as usize;
                eprintln!("{name} {} panel {i}: {n} coloured pixels of {size}", f.name);
                // The axes, grid and text are grey or black (and text is not rendered
                // without fonts): an empty chart has no coloured pixel. A few markers
                // (a pole map) are a few hundred.
                assert!(
                    n >= MIN_COLOURED,
                    "{name} {} panel {i}: only {n} coloured pixels of {size}",
                    f.name
                );
            }
        }
    }
}

#[test]
fn the_html_parses_with_its_sections_and_no_external_resource() {
    use scraper::{Html, Selector};
    let sel = |s: &str| Selector::parse(s).unwrap();
    for name in ["NN1", "DIS5"] {
        let (plant, report) = case(name);
        let html = report.to_html(plant).unwrap();
        let doc = Html::parse_document(&html);
        assert!(doc.errors.is_empty(), "{name}: {:?}", doc.errors);
        let mut sections = vec![
            "summary",
            "poles",
            "transients",
            "sigma",
            "history",
            "details",
        ];
        if report.diagnosis.is_some() {
            sections.push("frontier");
        } else {
            assert_eq!(doc.select(&sel("#frontier")).count(), 0, "{name}");
        }
        for id in sections {
            assert_eq!(
                doc.select(&sel(&format!("#{id}"))).count(),
                1,
                "{name}: section {id}"
            );
        }
        for id in ["poles", "transients", "sigma", "history"] {
            assert_eq!(
                doc.select(&sel(&format!("section#{id} figure svg")))
                    .count(),
                1,
                "{name}: {id}"
            );
        }
        // The header: one verdict row per requirement, with the report's verdict text.
        let rows: Vec<_> = doc.select(&sel("#verdicts tbody tr")).collect();
        assert_eq!(rows.len(), report.requirements_met.len(), "{name}");
        for (row, j) in rows.iter().zip(&report.requirements_met) {
            let text: String = row.text().collect();
            assert!(
                text.contains(j.requirement.name()) && text.contains(j.verdict.as_str()),
                "{name}: {text}"
            );
        }
        let outcome: String = doc
            .select(&sel("#outcome"))
            .next()
            .unwrap()
            .text()
            .collect();
        assert!(
            outcome.contains(report.outcome.as_str()),
            "{name}: {outcome}"
        );
        let summary: String = doc
            .select(&sel("#summary"))
            .next()
            .unwrap()
            .text()
            .collect();
        assert!(
            summary.contains(&report.plant.hash) && summary.contains(&report.version),
            "{name}"
        );
        // The iteration table of the Markdown report: one body row per iteration.
        let table = doc.select(&sel("#details table")).next().unwrap();
        assert_eq!(
            table.select(&sel("tbody tr")).count(),
            report.iterations.len(),
            "{name}"
        );
        // Self-contained: no script, nothing loaded from elsewhere.
        assert_eq!(
            doc.select(&sel("script, link, img, iframe, object, embed"))
                .count(),
            0,
            "{name}"
        );
        assert_eq!(doc.select(&sel("[src]")).count(), 0, "{name}");
        assert_eq!(doc.select(&sel("[href]")).count(), 0, "{name}");
    }
}

#[test]
fn a_plant_that_is_not_the_reports_is_refused() {
    let (_, report) = case("DIS5");
    let other = s2c_lti::compleib::plant("NN4").unwrap();
    match report.to_html(&other) {
        Err(DesignError::PlantMismatch { given, report, .. }) => {
            assert_eq!((given.as_str(), report.as_str()), ("NN4", "DIS5"));
        }
        other => panic!("expected PlantMismatch, got {other:?}"),
    }
}
