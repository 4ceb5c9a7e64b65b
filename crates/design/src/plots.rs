//! The plots of a design report, as SVG text (plotters' SVG backend; the text is left to
//! the viewer's fonts, so no font or system library is involved).
//!
//! | function | shows |
//! |---|---|
//! | [`pole_map_svg`] | open- and closed-loop poles, the decay requirement Re s = −α_req (the circle \|z\| = e^(−α_req T) for a discrete plant) and the certified region |
//! | [`transients_svg`] | ‖x(t)‖/‖x(0)‖ of every Monte Carlo trial, the worst trial, the certified envelope, the 2 % band and T_req |
//! | [`sigma_svg`] | σ_max(T_zw(jω)) and σ_max(H_cl(jω)) on log axes, with γ_req, γ_a and the peak frequency |
//! | [`history_svg`] | γ_c, α, κ, overshoot and settling per iteration; met and unmet iterations, the delivered one highlighted |
//! | [`frontier_svg`] | the conflict diagnosis' sampled certified trade-offs, when the report has one |
//!
//! The report holds the plant's name and hash, not its matrices, so the plots that
//! simulate take the plant too and check it against the report's hash. They re-simulate
//! exactly the loop the report's verification measured: `A + B K` of a continuous plant,
//! `A_d + B_d K_d` of a discrete one, with the Monte Carlo options of that verification
//! ([`s2c_verify::monte_carlo_trajectories`]: the same seeded initial states), so the
//! worst trial drawn is the one whose overshoot and settling time the report states.
//!
//! # References
//! - docs/method.md §3 (the discrete loop), §4 (Monte Carlo protocol), §5a (certificates).

use plotters::coord::Shift;
use plotters::prelude::*;
use s2c_adapt::RequirementKind;
use s2c_lti::{Complex64, Plant, StateSpace, TimeDomain};
use s2c_verify::{
    hinf_norm, monte_carlo_trajectories, sigma_max_response, HinfNormOptions, MonteCarloOptions,
    MonteCarloTrajectories,
};

use crate::error::{DesignError, Result};
use crate::report::{ControllerGain, DesignReport};

/// One plot of a report: its file stem, its title and caption, and the SVG.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Figure {
    /// File stem and HTML section id: `poles`, `transients`, `sigma`, `history`,
    /// `frontier`.
    pub name: &'static str,
    /// The section title.
    pub title: &'static str,
    /// One sentence with the numbers the plot shows.
    pub caption: String,
    /// The plot as a standalone SVG document.
    pub svg: String,
}

/// The Monte Carlo free responses of the delivered loop, as [`transients_svg`] draws them.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Transients {
    /// The trajectories `‖x(t)‖/‖x(0)‖` and each trial's metrics.
    pub trajectories: MonteCarloTrajectories,
    /// The trial with the largest overshoot (the first of equals).
    pub worst_overshoot: usize,
    /// The trial that settles last (`None` when some trial does not settle).
    pub worst_settling: Option<usize>,
    /// The certified envelopes `(κ, α)`: ‖x(t)‖ ≤ √κ e^(−αt) ‖x(0)‖ for each.
    pub envelopes: Vec<(f64, f64)>,
    /// The settling band (fraction of each trial's peak).
    pub band: f64,
}

impl Transients {
    /// The tightest certified bound on ‖x(t)‖/‖x(0)‖ at time t: the smallest of the
    /// envelopes (`None` without a certified envelope).
    pub fn envelope_at(&self, t: f64) -> Option<f64> {
        self.envelopes
            .iter()
            .map(|&(k, a)| k.sqrt() * (-a * t).exp())
            .reduce(f64::min)
    }
}

/// σ_max of the delivered loop's channels on a frequency grid, as [`sigma_svg`] draws it.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct SigmaResponse {
    /// Frequencies, rad/s, increasing (up to the Nyquist frequency π/T when discrete).
    pub omega: Vec<f64>,
    /// σ_max(T_zw) at each frequency.
    pub tzw: Vec<f64>,
    /// σ_max(H_cl) at each frequency.
    pub hcl: Vec<f64>,
    /// ‖T_zw‖∞ as the report states it.
    pub hinf_tzw: f64,
    /// The frequency of its peak (may be 0 or ∞).
    pub peak_frequency: f64,
    /// ‖H_cl‖∞ as the report states it.
    pub hinf_hcl: f64,
}

/// The loop the report's verification measured, re-built from the plant and the gain.
struct Delivered {
    /// `w → z` with u = K x (or K_d).
    tzw: StateSpace,
    /// The paper's `H_cl` channel.
    hcl: StateSpace,
    /// The Monte Carlo options of that verification.
    mc: MonteCarloOptions,
    /// ‖T_zw‖∞ and ‖H_cl‖∞ as reported.
    hinf_tzw: f64,
    hinf_hcl: f64,
    /// The reported peak frequency (continuous only).
    peak_frequency: Option<f64>,
    /// Sample time of a discrete plant.
    ts: Option<f64>,
}

fn plot_error(plot: &'static str, e: impl std::fmt::Display) -> DesignError {
    DesignError::Plot {
        plot,
        message: e.to_string(),
    }
}

/// The plant must be the report's (same SHA-256 of its JSON text).
fn check_plant(report: &DesignReport, plant: &Plant) -> Result<()> {
    let hash = s2c_codegen::plant_hash(plant.to_json_string().as_bytes());
    if hash == report.plant.hash {
        Ok(())
    } else {
        Err(DesignError::PlantMismatch {
            given: plant.name().to_string(),
            given_hash: hash,
            report: report.plant.name.clone(),
            report_hash: report.plant.hash.clone(),
        })
    }
}

fn gain_matrix(rows: &[Vec<f64>]) -> faer::Mat<f64> {
    let n = rows.first().map_or(0, Vec::len);
    faer::Mat::from_fn(rows.len(), n, |i, j| {
        rows[i].get(j).copied().unwrap_or(f64::NAN)
    })
}

fn delivered(report: &DesignReport, plant: &Plant) -> Result<Option<Delivered>> {
    check_plant(report, plant)?;
    let (Some(gain), Some(v)) = (&report.controller, &report.verification) else {
        return Ok(None);
    };
    let ControllerGain { k, k_d, .. } = gain;
    let (rows, mc, hinf_tzw, hinf_hcl, peak) = match (plant.time(), k_d, &v.discrete) {
        (TimeDomain::Discrete { .. }, Some(kd), Some(d)) => {
            (kd, &d.monte_carlo, d.hinf_tzw, d.hinf_disturbance, None)
        }
        (TimeDomain::Continuous, _, _) => (
            k,
            &v.monte_carlo,
            v.hinf_tzw,
            v.hinf_disturbance,
            Some(v.hinf_peak_frequency),
        ),
        _ => {
            return Err(plot_error(
                "report",
                "a discrete plant's report has no discrete gain or loop report",
            ))
        }
    };
    let kmat = gain_matrix(rows);
    let mc = MonteCarloOptions {
        trials: mc.trials,
        seed: mc.seed,
        horizon: mc.horizon,
        dt: mc.dt,
        band: mc.band,
        measured_states: None,
    };
    Ok(Some(Delivered {
        tzw: plant.closed_loop(kmat.as_ref())?,
        hcl: plant.disturbance_channel(kmat.as_ref())?,
        mc,
        hinf_tzw,
        hinf_hcl,
        peak_frequency: peak,
        ts: plant.time().sample_time(),
    }))
}

/// The Monte Carlo trajectories of the report's delivered loop (`None` when the report
/// has no controller), with the certified envelopes of its verification.
///
/// # Errors
/// [`DesignError::PlantMismatch`] when `plant` is not the report's plant; errors of the
/// simulation otherwise.
pub fn transients(report: &DesignReport, plant: &Plant) -> Result<Option<Transients>> {
    let Some(d) = delivered(report, plant)? else {
        return Ok(None);
    };
    let trajectories = monte_carlo_trajectories(&d.tzw, &d.mc)?;
    let m = &trajectories.metrics;
    let worst_overshoot = (0..m.len())
        .reduce(|a, b| {
            if m[b].overshoot > m[a].overshoot {
                b
            } else {
                a
            }
        })
        .unwrap_or(0);
    let worst_settling = if m.iter().any(|t| t.settling_time.is_none()) {
        None
    } else {
        (0..m.len()).reduce(|a, b| {
            if m[b].settling_time > m[a].settling_time {
                b
            } else {
                a
            }
        })
    };
    let mut envelopes = Vec::new();
    if let Some(v) = &report.verification {
        let c = &v.certificate;
        if d.ts.is_none() && c.certified && c.lmi_checks_passed && c.x_min_eig > 0.0 {
            envelopes.push((
                c.x_max_eig / c.x_min_eig,
                v.certified_decay_rate.unwrap_or(0.0),
            ));
        }
        if let Some(g) = &v.gain_certificates {
            for e in [&g.overshoot, &g.settling] {
                if let Some(k) = e.kappa {
                    envelopes.push((k, e.alpha));
                }
            }
        }
    }
    envelopes.retain(|&(k, a)| k.is_finite() && k >= 1.0 && a.is_finite() && a >= 0.0);
    Ok(Some(Transients {
        trajectories,
        worst_overshoot,
        worst_settling,
        envelopes,
        band: d.mc.band,
    }))
}

/// σ_max(T_zw) and σ_max(H_cl) of the report's delivered loop on a log grid around its
/// poles (`None` when the report has no controller).
///
/// # Errors
/// As [`transients`].
pub fn sigma_response(report: &DesignReport, plant: &Plant) -> Result<Option<SigmaResponse>> {
    let Some(d) = delivered(report, plant)? else {
        return Ok(None);
    };
    let poles = d.tzw.poles()?;
    // Continuous-time rates of the poles: |λ|, or |ln z| / T.
    let rates: Vec<f64> = poles
        .iter()
        .map(|&z| match d.ts {
            None => z.norm(),
            Some(ts) => (z.ln() / ts).norm(),
        })
        .filter(|r| r.is_finite() && *r > 0.0)
        .collect();
    let lo_rate = rates.iter().copied().fold(f64::INFINITY, f64::min);
    let hi_rate = rates.iter().copied().fold(0.0, f64::max);
    let (mut lo, mut hi) = if lo_rate.is_finite() {
        (
            10f64.powf(lo_rate.log10().floor() - 2.0),
            10f64.powf(hi_rate.log10().ceil() + 2.0),
        )
    } else {
        (1e-3, 1e3)
    };
    let peak_frequency = match (d.peak_frequency, d.ts) {
        (Some(p), _) => p,
        (None, _) => hinf_norm(&d.tzw, &HinfNormOptions::default())?.peak_frequency,
    };
    if let Some(ts) = d.ts {
        hi = std::f64::consts::PI / ts;
        lo = lo.min(hi * 1e-3);
    }
    let n = 600;
    let mut omega: Vec<f64> = (0..n)
        .map(|i| lo * (hi / lo).powf(i as f64 / (n - 1) as f64))
        .collect();
    if peak_frequency.is_finite() && peak_frequency > lo && peak_frequency < hi {
        omega.push(peak_frequency);
        omega.sort_by(f64::total_cmp);
    }
    Ok(Some(SigmaResponse {
        tzw: sigma_max_response(&d.tzw, &omega)?,
        hcl: sigma_max_response(&d.hcl, &omega)?,
        omega,
        hinf_tzw: d.hinf_tzw,
        peak_frequency,
        hinf_hcl: d.hinf_hcl,
    }))
}

// ---------------------------------------------------------------------------------------
// Drawing helpers

type DrawResult = std::result::Result<(), Box<dyn std::error::Error>>;
type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

const FONT: &str = "sans-serif";
const BLUE_C: RGBColor = RGBColor(31, 119, 180);
const ORANGE_C: RGBColor = RGBColor(255, 127, 14);
const GREEN_C: RGBColor = RGBColor(44, 160, 44);
const RED_C: RGBColor = RGBColor(214, 39, 40);
const GREY_C: RGBColor = RGBColor(110, 110, 110);
const GOLD_C: RGBColor = RGBColor(242, 183, 5);

/// Renders with `draw` on a white `width × height` SVG canvas.
fn svg(
    plot: &'static str,
    size: (u32, u32),
    draw: impl FnOnce(&Area<'_>) -> DrawResult,
) -> Result<String> {
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| plot_error(plot, e))?;
        draw(&root).map_err(|e| plot_error(plot, e))?;
        root.present().map_err(|e| plot_error(plot, e))?;
    }
    Ok(out)
}

/// Up to four significant digits (the precision of the report's tables).
pub(crate) fn sig4(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return if v.is_infinite() {
            if v > 0.0 { "∞" } else { "−∞" }.to_string()
        } else {
            format!("{v}")
        };
    }
    let a = v.abs();
    if !(1e-3..1e5).contains(&a) {
        return format!("{v:.3e}");
    }
    let digits = (3 - a.log10().floor() as i32).max(0) as usize;
    format!("{v:.digits$}")
}

/// A tick label: short, without trailing zeros.
fn tick(v: f64) -> String {
    if v.abs() < 1e-12 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-3..1e5).contains(&a) {
        let e = a.log10().round();
        if (a / 10f64.powf(e) - 1.0).abs() < 1e-9 {
            return format!("{}1e{}", if v < 0.0 { "−" } else { "" }, e as i32);
        }
        return format!("{v:.1e}");
    }
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.replace('-', "−")
}

/// `[lo, hi]` padded by `pad` of its width, never empty.
fn padded(lo: f64, hi: f64, pad: f64) -> (f64, f64) {
    let (lo, hi) = if lo.is_finite() && hi.is_finite() {
        (lo.min(hi), lo.max(hi))
    } else {
        (0.0, 1.0)
    };
    let w = hi - lo;
    let w = if w > 0.0 { w } else { lo.abs().max(1.0) * 0.2 };
    (lo - pad * w, hi + pad * w)
}

fn finite_range(values: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((a, b)) => Some((a.min(v), b.max(v))),
        })
}

/// The points inside `[ylo, yhi]`, split where the curve leaves it (for log axes and
/// clipped curves).
fn segments(
    points: impl IntoIterator<Item = (f64, f64)>,
    ylo: f64,
    yhi: f64,
) -> Vec<Vec<(f64, f64)>> {
    let mut out = Vec::new();
    let mut cur = Vec::new();
    for (x, y) in points {
        if y.is_finite() && y >= ylo && y <= yhi {
            cur.push((x, y));
        } else if !cur.is_empty() {
            out.push(std::mem::take(&mut cur));
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

/// At most about `2 · buckets` points of a sampled curve: the first and last sample, and
/// the smallest and largest of each bucket in time order (peaks survive).
fn decimate(time: &[f64], y: &[f64], buckets: usize) -> Vec<(f64, f64)> {
    let n = y.len().min(time.len());
    if n <= 2 * buckets.max(1) {
        return time
            .iter()
            .copied()
            .zip(y.iter().copied())
            .take(n)
            .collect();
    }
    let size = n.div_ceil(buckets);
    let mut out = Vec::with_capacity(2 * buckets + 2);
    out.push((time[0], y[0]));
    for start in (1..n).step_by(size) {
        let end = (start + size).min(n);
        let (mut imin, mut imax) = (start, start);
        for i in start..end {
            if y[i] < y[imin] {
                imin = i;
            }
            if y[i] > y[imax] {
                imax = i;
            }
        }
        let (a, b) = if imin <= imax {
            (imin, imax)
        } else {
            (imax, imin)
        };
        out.push((time[a], y[a]));
        if b != a {
            out.push((time[b], y[b]));
        }
    }
    if out.last().is_some_and(|p| p.0 < time[n - 1]) {
        out.push((time[n - 1], y[n - 1]));
    }
    out
}

fn requirement_bound(report: &DesignReport, kind: RequirementKind) -> Option<(f64, f64)> {
    report
        .requirements
        .requirements
        .get(kind)
        .map(|r| (r.target(), r.bound()))
}

// ---------------------------------------------------------------------------------------
// The pole map

/// Open-loop poles (eigenvalues of A) and the report's closed-loop poles.
fn pole_sets(report: &DesignReport, plant: &Plant) -> Result<(Vec<Complex64>, Vec<Complex64>)> {
    check_plant(report, plant)?;
    let open = s2c_lti::eigenvalues(plant.a())?;
    let closed = report
        .poles
        .iter()
        .map(|p| Complex64::new(p.re, p.im))
        .collect();
    Ok((open, closed))
}

/// The pole map of the report (module docs): a full view and a zoom on the dominant
/// poles, side by side; for a discrete plant the z-plane with the unit circle.
///
/// ```
/// # fn main() -> Result<(), s2c_design::DesignError> {
/// let plant = s2c_lti::compleib::plant("NN4")?;
/// let report = s2c_design::Designer::builder()
///     .plant(plant.clone())
///     .requirements_text("H-infinity norm below 2.5")
///     .build()?
///     .run()?;
/// let svg = s2c_design::plots::pole_map_svg(&report, &plant)?;
/// assert!(svg.starts_with("<svg"));
/// # Ok(()) }
/// ```
///
/// # Errors
/// [`DesignError::PlantMismatch`] when `plant` is not the report's plant,
/// [`DesignError::Plot`] when drawing fails.
pub fn pole_map_svg(report: &DesignReport, plant: &Plant) -> Result<String> {
    let (open, closed) = pole_sets(report, plant)?;
    let ts = report.plant.sample_time;
    let alpha_req = requirement_bound(report, RequirementKind::DecayRate).map(|b| b.1);
    let alpha_cert = report
        .verification
        .as_ref()
        .and_then(|v| v.bounds.decay_rate);
    svg("poles", (1100, 480), |root| {
        let (panels, legend_area) = root.split_horizontally(860);
        let (left, right) = panels.split_horizontally(430);
        let mut legend = Vec::new();
        let mut ignored = Vec::new();
        match ts {
            None => {
                let all: Vec<Complex64> = open.iter().chain(&closed).copied().collect();
                let (xr, yr) = finite_range(all.iter().map(|z| z.re))
                    .zip(finite_range(all.iter().map(|z| z.im)))
                    .unwrap_or(((-1.0, 0.0), (0.0, 0.0)));
                let xa = padded(xr.0.min(-alpha_req.unwrap_or(0.0)), xr.1.max(0.0), 0.08);
                let ym = yr.0.abs().max(yr.1.abs()).max(0.05 * (xa.1 - xa.0));
                s_plane(
                    &left,
                    "all poles",
                    xa,
                    (-1.15 * ym, 1.15 * ym),
                    &open,
                    &closed,
                    alpha_req,
                    alpha_cert,
                    &mut legend,
                )?;
                let slow = closed
                    .iter()
                    .map(|z| -z.re)
                    .filter(|r| r.is_finite())
                    .fold(f64::INFINITY, f64::min);
                let r = 2.5
                    * [
                        alpha_req.unwrap_or(0.0),
                        alpha_cert.unwrap_or(0.0),
                        if slow.is_finite() { slow.abs() } else { 0.0 },
                    ]
                    .into_iter()
                    .fold(0.0, f64::max)
                    .max(1e-3);
                s_plane(
                    &right,
                    "zoom near the imaginary axis",
                    (-r, 0.4 * r),
                    (-0.7 * r, 0.7 * r),
                    &open,
                    &closed,
                    alpha_req,
                    alpha_cert,
                    &mut ignored,
                )?;
            }
            Some(ts) => {
                let m = open
                    .iter()
                    .chain(&closed)
                    .map(|z| z.norm())
                    .filter(|v| v.is_finite())
                    .fold(1.0, f64::max)
                    * 1.12;
                let r_req = alpha_req.map(|a| (-a * ts).exp());
                let r_cert = alpha_cert.map(|a| (-a * ts).exp());
                z_plane(
                    &left,
                    "z-plane",
                    (-m, m),
                    (-m, m),
                    &open,
                    &closed,
                    r_req,
                    r_cert,
                    &mut legend,
                )?;
                let rho = closed.iter().map(|z| z.norm()).fold(0.0, f64::max);
                let near = [r_req.unwrap_or(1.0), r_cert.unwrap_or(1.0), rho]
                    .into_iter()
                    .fold(1.0, f64::min);
                let d = (2.5 * (1.0 - near)).clamp(0.02, 1.0);
                z_plane(
                    &right,
                    "zoom near z = 1",
                    (1.0 - d, 1.0 + 0.4 * d),
                    (-0.7 * d, 0.7 * d),
                    &open,
                    &closed,
                    r_req,
                    r_cert,
                    &mut ignored,
                )?;
            }
        }
        side_legend(&legend_area, 50, &legend)
    })
}

/// The axes and mesh of a pole map (s- or z-plane) with the given axis names.
fn plane_chart<'a, 'b>(
    area: &'a Area<'b>,
    title: &str,
    x: (f64, f64),
    y: (f64, f64),
    (x_desc, y_desc): (&str, &str),
) -> std::result::Result<
    ChartContext<
        'a,
        SVGBackend<'b>,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    Box<dyn std::error::Error>,
> {
    let mut chart = ChartBuilder::on(area)
        .caption(title, (FONT, 18))
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(58)
        .build_cartesian_2d(x.0..x.1, y.0..y.1)?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .x_labels(7)
        .y_labels(7)
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .label_style((FONT, 13))
        .axis_desc_style((FONT, 14))
        .light_line_style(RGBColor(238, 238, 238))
        .draw()?;
    Ok(chart)
}

#[allow(clippy::too_many_arguments)]
fn s_plane(
    area: &Area<'_>,
    title: &str,
    x: (f64, f64),
    y: (f64, f64),
    open: &[Complex64],
    closed: &[Complex64],
    alpha_req: Option<f64>,
    alpha_cert: Option<f64>,
    legend: &mut Vec<(String, Swatch)>,
) -> DrawResult {
    let mut chart = plane_chart(area, title, x, y, ("Re s (1/s)", "Im s (rad/s)"))?;
    if let Some(a) = alpha_cert {
        if -a > x.0 {
            chart.draw_series(std::iter::once(Rectangle::new(
                [(x.0, y.0), (-a, y.1)],
                GREEN_C.mix(0.10).filled(),
            )))?;
            legend.push((
                format!("certified: Re s ≤ −{}", sig4(a)),
                Swatch::Patch(GREEN_C),
            ));
        }
    }
    chart.draw_series(LineSeries::new(
        [(0.0, y.0), (0.0, y.1)],
        GREY_C.stroke_width(1),
    ))?;
    if let Some(a) = alpha_req {
        if -a > x.0 {
            chart.draw_series(DashedLineSeries::new(
                [(-a, y.0), (-a, y.1)],
                8,
                5,
                RED_C.stroke_width(2),
            ))?;
            legend.push((
                format!("required: Re s = −α_req = −{}", sig4(a)),
                Swatch::Dashed(RED_C, 2),
            ));
        }
    }
    let inside = |z: &&Complex64| z.re >= x.0 && z.re <= x.1 && z.im >= y.0 && z.im <= y.1;
    chart.draw_series(
        open.iter()
            .filter(inside)
            .map(|z| Cross::new((z.re, z.im), 7, BLUE_C.stroke_width(2))),
    )?;
    legend.push(("open loop (A)".into(), Swatch::Cross(BLUE_C)));
    chart.draw_series(
        closed
            .iter()
            .filter(inside)
            .map(|z| Circle::new((z.re, z.im), 6, RED_C.filled())),
    )?;
    legend.push(("closed loop (A + B K)".into(), Swatch::Dot(RED_C)));
    Ok(())
}

fn circle(r: f64) -> Vec<(f64, f64)> {
    (0..=180)
        .map(|i| {
            let t = i as f64 * std::f64::consts::TAU / 180.0;
            (r * t.cos(), r * t.sin())
        })
        .collect()
}

#[allow(clippy::too_many_arguments)]
fn z_plane(
    area: &Area<'_>,
    title: &str,
    x: (f64, f64),
    y: (f64, f64),
    open: &[Complex64],
    closed: &[Complex64],
    r_req: Option<f64>,
    r_cert: Option<f64>,
    legend: &mut Vec<(String, Swatch)>,
) -> DrawResult {
    let mut chart = plane_chart(area, title, x, y, ("Re z", "Im z"))?;
    let clip = |pts: Vec<(f64, f64)>| -> Vec<Vec<(f64, f64)>> {
        segments(
            pts.into_iter().map(|p| {
                if p.0 >= x.0 && p.0 <= x.1 {
                    p
                } else {
                    (p.0, f64::NAN)
                }
            }),
            y.0,
            y.1,
        )
    };
    if let Some(r) = r_cert {
        chart.draw_series(std::iter::once(Polygon::new(
            circle(r),
            GREEN_C.mix(0.10).filled(),
        )))?;
        legend.push((
            format!("certified: |z| ≤ {}", sig4(r)),
            Swatch::Patch(GREEN_C),
        ));
    }
    for s in clip(circle(1.0)) {
        chart.draw_series(LineSeries::new(s, GREY_C.stroke_width(1)))?;
    }
    if let Some(r) = r_req {
        let mut first = true;
        for s in clip(circle(r)) {
            chart.draw_series(DashedLineSeries::new(s, 8, 5, RED_C.stroke_width(2)))?;
            if first {
                legend.push((
                    format!("required: |z| = e^(−α_req T) = {}", sig4(r)),
                    Swatch::Dashed(RED_C, 2),
                ));
                first = false;
            }
        }
    }
    let inside = |z: &&Complex64| z.re >= x.0 && z.re <= x.1 && z.im >= y.0 && z.im <= y.1;
    chart.draw_series(
        open.iter()
            .filter(inside)
            .map(|z| Cross::new((z.re, z.im), 7, BLUE_C.stroke_width(2))),
    )?;
    legend.push(("open loop (A_d)".into(), Swatch::Cross(BLUE_C)));
    chart.draw_series(
        closed
            .iter()
            .filter(inside)
            .map(|z| Circle::new((z.re, z.im), 6, RED_C.filled())),
    )?;
    legend.push(("closed loop (A_d + B_d K_d)".into(), Swatch::Dot(RED_C)));
    Ok(())
}

// ---------------------------------------------------------------------------------------
// Transients

/// The Monte Carlo transients of the report's delivered loop (module docs) on a log
/// axis; `None` when the report has no controller.
///
/// # Errors
/// As [`pole_map_svg`].
pub fn transients_svg(report: &DesignReport, plant: &Plant) -> Result<Option<String>> {
    match transients(report, plant)? {
        Some(t) => draw_transients(report, &t).map(Some),
        None => Ok(None),
    }
}

fn draw_transients(report: &DesignReport, t: &Transients) -> Result<String> {
    let time = t.trajectories.time();
    let horizon = time.last().copied().unwrap_or(1.0).max(f64::MIN_POSITIVE);
    let worst = &t.trajectories.norms[t
        .worst_overshoot
        .min(t.trajectories.norms.len().saturating_sub(1))];
    let peak = t
        .trajectories
        .metrics
        .get(t.worst_overshoot)
        .map_or(1.0, |m| m.peak);
    let peak = if peak.is_finite() { peak.max(1.0) } else { 1.0 };
    let env0 = t.envelope_at(0.0).filter(|e| e.is_finite()).unwrap_or(peak);
    let yhi = 1.3 * peak.max(env0.min(4.0 * peak));
    let band = t.band * peak;
    let ylo = band * 0.05;
    let settling = requirement_bound(report, RequirementKind::SettlingTime);
    let cert_settling = report
        .verification
        .as_ref()
        .and_then(|v| v.bounds.settling_time);
    let unit = if report.plant.sample_time.is_some() {
        "t = k T (s)"
    } else {
        "t (s)"
    };
    svg("transients", (1100, 500), |root| {
        let (plot, legend_area) = root.split_horizontally(800);
        let mut legend: Vec<(String, Swatch)> = Vec::new();
        let mut chart = ChartBuilder::on(&plot)
            .caption("‖x(t)‖ / ‖x(0)‖ over the Monte Carlo trials", (FONT, 18))
            .margin(14)
            .x_label_area_size(44)
            .y_label_area_size(64)
            .build_cartesian_2d(0.0..horizon, (ylo..yhi).log_scale())?;
        chart
            .configure_mesh()
            .x_desc(unit)
            .y_desc("‖x(t)‖ / ‖x(0)‖")
            .x_label_formatter(&|v| tick(*v))
            .y_label_formatter(&|v| tick(*v))
            .label_style((FONT, 13))
            .axis_desc_style((FONT, 14))
            .light_line_style(RGBColor(238, 238, 238))
            .draw()?;
        let faint = BLUE_C.mix(0.22).stroke_width(1);
        let mut first = true;
        for (i, norms) in t.trajectories.norms.iter().enumerate() {
            if i == t.worst_overshoot || Some(i) == t.worst_settling {
                continue;
            }
            for s in segments(decimate(&time, norms, 150), ylo, yhi) {
                chart.draw_series(LineSeries::new(s, faint))?;
                if first {
                    legend.push((
                        format!(
                            "{} trials (seed {})",
                            t.trajectories.norms.len(),
                            report_seed(report)
                        ),
                        Swatch::Line(RGBColor(150, 185, 215), 1),
                    ));
                    first = false;
                }
            }
        }
        if let Some(ws) = t.worst_settling.filter(|&w| w != t.worst_overshoot) {
            let mut first = true;
            for s in segments(decimate(&time, &t.trajectories.norms[ws], 400), ylo, yhi) {
                chart.draw_series(LineSeries::new(s, ORANGE_C.stroke_width(2)))?;
                if first {
                    legend.push((
                        format!(
                            "slowest trial (T_s = {} s)",
                            t.trajectories.metrics[ws]
                                .settling_time
                                .map_or("—".into(), sig4)
                        ),
                        Swatch::Line(ORANGE_C, 2),
                    ));
                    first = false;
                }
            }
        }
        let wm = &t.trajectories.metrics[t
            .worst_overshoot
            .min(t.trajectories.metrics.len().saturating_sub(1))];
        let mut first = true;
        for s in segments(decimate(&time, worst, 400), ylo, yhi) {
            chart.draw_series(LineSeries::new(s, BLUE_C.stroke_width(3)))?;
            if first {
                legend.push((
                    format!(
                        "worst trial (overshoot {} %, T_s = {} s)",
                        sig4(100.0 * wm.overshoot),
                        wm.settling_time.map_or("not settled".into(), sig4)
                    ),
                    Swatch::Line(BLUE_C, 3),
                ));
                first = false;
            }
        }
        if !t.envelopes.is_empty() {
            let n = 400;
            let pts = (0..=n).filter_map(|i| {
                let x = horizon * i as f64 / n as f64;
                t.envelope_at(x).map(|y| (x, y))
            });
            let desc = t
                .envelopes
                .iter()
                .map(|(k, a)| format!("κ={} α={}", sig4(*k), sig4(*a)))
                .collect::<Vec<_>>()
                .join("; ");
            let mut first = true;
            for s in segments(pts, ylo, yhi) {
                chart.draw_series(LineSeries::new(s, GREEN_C.stroke_width(3)))?;
                if first {
                    legend.push((
                        format!("certified min √κ e^(−αt) ({desc})"),
                        Swatch::Line(GREEN_C, 3),
                    ));
                    first = false;
                }
            }
        }
        chart.draw_series(DashedLineSeries::new(
            [(0.0, band), (horizon, band)],
            6,
            4,
            GREY_C.stroke_width(2),
        ))?;
        legend.push((
            format!("2 % band of the worst peak ({})", sig4(band)),
            Swatch::Dashed(GREY_C, 2),
        ));
        if let Some((target, bound)) = settling {
            if target < horizon {
                chart.draw_series(LineSeries::new(
                    [(target, ylo), (target, yhi)],
                    RED_C.stroke_width(2),
                ))?;
                legend.push((
                    format!("T_req = {} s", sig4(target)),
                    Swatch::Line(RED_C, 2),
                ));
            }
            if bound > target && bound < horizon {
                chart.draw_series(DashedLineSeries::new(
                    [(bound, ylo), (bound, yhi)],
                    6,
                    4,
                    RED_C.stroke_width(1),
                ))?;
                legend.push((
                    format!("T_req + slack = {} s", sig4(bound)),
                    Swatch::Dashed(RED_C, 1),
                ));
            }
        }
        if let Some(c) = cert_settling.filter(|c| *c < horizon) {
            chart.draw_series(DashedLineSeries::new(
                [(c, ylo), (c, yhi)],
                3,
                3,
                GREEN_C.stroke_width(2),
            ))?;
            legend.push((
                format!("certified T_s ≤ {} s", sig4(c)),
                Swatch::Dashed(GREEN_C, 2),
            ));
        }
        side_legend(&legend_area, 40, &legend)?;
        Ok(())
    })
}

fn report_seed(report: &DesignReport) -> u64 {
    report
        .verification
        .as_ref()
        .map_or(0, |v| match &v.discrete {
            Some(d) => d.monte_carlo.seed,
            None => v.monte_carlo.seed,
        })
}

// ---------------------------------------------------------------------------------------
// σ_max(T_zw(jω))

/// σ_max(T_zw(jω)) of the report's delivered loop with σ_max(H_cl(jω)) beside it, γ_req,
/// γ_a and the peak frequency marked, on log axes; `None` when the report has no
/// controller.
///
/// # Errors
/// As [`pole_map_svg`].
pub fn sigma_svg(report: &DesignReport, plant: &Plant) -> Result<Option<String>> {
    match sigma_response(report, plant)? {
        Some(s) => draw_sigma(report, &s).map(Some),
        None => Ok(None),
    }
}

fn draw_sigma(report: &DesignReport, s: &SigmaResponse) -> Result<String> {
    let gamma_req = requirement_bound(report, RequirementKind::HInfinityNorm);
    let gamma_a = report
        .verification
        .as_ref()
        .and_then(|v| v.gain_certificates.as_ref())
        .and_then(|g| g.hinf.gamma_a);
    let lo = s.omega.first().copied().unwrap_or(1e-3);
    let hi = s.omega.last().copied().unwrap_or(1e3);
    let top = [
        s.hinf_tzw,
        s.hinf_hcl,
        gamma_req.map_or(0.0, |g| g.1),
        gamma_a.unwrap_or(0.0),
    ]
    .into_iter()
    .chain(s.tzw.iter().copied())
    .filter(|v| v.is_finite())
    .fold(0.0, f64::max);
    let top = if top > 0.0 { top * 1.6 } else { 1.0 };
    let bottom = top * 1e-4;
    let discrete = report.plant.sample_time.is_some();
    svg("sigma", (1100, 500), |root| {
        let (plot, legend_area) = root.split_horizontally(800);
        let mut legend: Vec<(String, Swatch)> = Vec::new();
        let mut chart = ChartBuilder::on(&plot)
            .caption(
                if discrete {
                    "σ_max(T_zw(e^{jωT})) and σ_max(H_cl(e^{jωT}))"
                } else {
                    "σ_max(T_zw(jω)) and σ_max(H_cl(jω))"
                },
                (FONT, 18),
            )
            .margin(14)
            .x_label_area_size(44)
            .y_label_area_size(64)
            .build_cartesian_2d((lo..hi).log_scale(), (bottom..top).log_scale())?;
        chart
            .configure_mesh()
            .x_desc(if discrete {
                "ω (rad/s), up to π/T"
            } else {
                "ω (rad/s)"
            })
            .y_desc("σ_max")
            .x_label_formatter(&|v| tick(*v))
            .y_label_formatter(&|v| tick(*v))
            .label_style((FONT, 13))
            .axis_desc_style((FONT, 14))
            .light_line_style(RGBColor(238, 238, 238))
            .draw()?;
        let pts = |y: &[f64]| -> Vec<Vec<(f64, f64)>> {
            segments(s.omega.iter().copied().zip(y.iter().copied()), bottom, top)
        };
        let mut first = true;
        for seg in pts(&s.hcl) {
            chart.draw_series(DashedLineSeries::new(seg, 7, 4, ORANGE_C.stroke_width(2)))?;
            if first {
                legend.push((
                    format!("σ_max(H_cl), ‖H_cl‖∞ = {}", sig4(s.hinf_hcl)),
                    Swatch::Dashed(ORANGE_C, 2),
                ));
                first = false;
            }
        }
        let mut first = true;
        for seg in pts(&s.tzw) {
            chart.draw_series(LineSeries::new(seg, BLUE_C.stroke_width(3)))?;
            if first {
                legend.push((
                    format!("σ_max(T_zw), ‖T_zw‖∞ = {}", sig4(s.hinf_tzw)),
                    Swatch::Line(BLUE_C, 3),
                ));
                first = false;
            }
        }
        if let Some((target, bound)) = gamma_req {
            chart.draw_series(LineSeries::new(
                [(lo, target), (hi, target)],
                RED_C.stroke_width(2),
            ))?;
            legend.push((format!("γ_req = {}", sig4(target)), Swatch::Line(RED_C, 2)));
            if bound > target {
                chart.draw_series(DashedLineSeries::new(
                    [(lo, bound), (hi, bound)],
                    6,
                    4,
                    RED_C.stroke_width(1),
                ))?;
                legend.push((
                    format!("γ_req + slack = {}", sig4(bound)),
                    Swatch::Dashed(RED_C, 1),
                ));
            }
        }
        if let Some(g) = gamma_a.filter(|g| g.is_finite() && *g > bottom && *g < top) {
            chart.draw_series(DashedLineSeries::new(
                [(lo, g), (hi, g)],
                3,
                3,
                GREEN_C.stroke_width(2),
            ))?;
            legend.push((
                format!("γ_a = {} (certified ‖T_zw‖∞ ≤ γ_a)", sig4(g)),
                Swatch::Dashed(GREEN_C, 2),
            ));
        }
        let (pw, where_) = if s.peak_frequency.is_nan() {
            (f64::NAN, String::new())
        } else if s.peak_frequency <= lo {
            (lo, format!("peak at ω = {}", tick(s.peak_frequency)))
        } else if s.peak_frequency >= hi {
            (
                hi,
                format!(
                    "peak at ω = {}",
                    if s.peak_frequency.is_infinite() {
                        "∞".into()
                    } else {
                        tick(s.peak_frequency)
                    }
                ),
            )
        } else {
            (
                s.peak_frequency,
                format!("peak at ω = {} rad/s", sig4(s.peak_frequency)),
            )
        };
        if pw.is_finite() && s.hinf_tzw.is_finite() && s.hinf_tzw > bottom {
            chart.draw_series(DashedLineSeries::new(
                [(pw, bottom), (pw, top)],
                4,
                4,
                GREY_C.stroke_width(1),
            ))?;
            legend.push((where_.clone(), Swatch::Dashed(GREY_C, 1)));
            chart.draw_series(std::iter::once(Circle::new(
                (pw, s.hinf_tzw.min(top)),
                6,
                BLUE_C.filled(),
            )))?;
        }
        side_legend(&legend_area, 40, &legend)?;
        Ok(())
    })
}

// ---------------------------------------------------------------------------------------
// The design history

/// γ_c (with ‖T_zw‖∞), the LMI region's α (with the loop's decay rate), the κ bound,
/// the worst overshoot and the worst settling time per iteration, in five panels over a
/// shared iteration axis; iterations that met every requirement are filled green circles,
/// the others red crosses, the delivered one is ringed and shaded.
///
/// ```
/// let report = s2c_design::Designer::builder()
///     .compleib("NN4")
///     .requirements_text("H-infinity norm below 2.5")
///     .build()?
///     .run()?;
/// let svg = s2c_design::plots::history_svg(&report)?;
/// assert!(svg.contains("iteration"));
/// # Ok::<(), s2c_design::DesignError>(())
/// ```
///
/// # Errors
/// [`DesignError::Plot`] when drawing fails.
pub fn history_svg(report: &DesignReport) -> Result<String> {
    struct Panel {
        title: &'static str,
        log: bool,
        main: Vec<Option<f64>>,
        main_label: &'static str,
        second: Vec<Option<f64>>,
        second_label: &'static str,
        req: Option<(f64, f64)>,
        req_label: &'static str,
    }
    let its = &report.iterations;
    let pct = |x: Option<f64>| x.map(|v| 100.0 * v);
    let os_req =
        requirement_bound(report, RequirementKind::Overshoot).map(|(t, b)| (100.0 * t, 100.0 * b));
    let panels = [
        Panel {
            title: "H∞ level",
            log: false,
            main: its.iter().map(|i| i.gamma_certified).collect(),
            main_label: "γ_c (certified)",
            second: its.iter().map(|i| i.hinf_tzw).collect(),
            second_label: "‖T_zw‖∞ (recomputed)",
            req: requirement_bound(report, RequirementKind::HInfinityNorm),
            req_label: "γ_req",
        },
        Panel {
            title: "decay rate (1/s)",
            log: false,
            main: its.iter().map(|i| Some(i.targets.alpha)).collect(),
            main_label: "α of the LMI region",
            second: its.iter().map(|i| i.decay_rate).collect(),
            second_label: "loop decay −max Re λ",
            req: requirement_bound(report, RequirementKind::DecayRate),
            req_label: "α_req",
        },
        Panel {
            title: "κ bound on cond(X)",
            log: true,
            main: its.iter().map(|i| i.targets.condition_bound).collect(),
            main_label: "κ (design target)",
            second: Vec::new(),
            second_label: "",
            req: None,
            req_label: "",
        },
        Panel {
            title: "worst overshoot (%)",
            log: false,
            main: its.iter().map(|i| pct(i.overshoot_worst)).collect(),
            main_label: "overshoot (Monte Carlo)",
            second: Vec::new(),
            second_label: "",
            req: os_req,
            req_label: "OS_req",
        },
        Panel {
            title: "worst settling time (s)",
            log: false,
            main: its.iter().map(|i| i.settling_worst).collect(),
            main_label: "T_s (Monte Carlo)",
            second: Vec::new(),
            second_label: "",
            req: requirement_bound(report, RequirementKind::SettlingTime),
            req_label: "T_req",
        },
    ];
    let met: Vec<bool> = its
        .iter()
        .map(|i| i.violations.is_empty() && i.gamma.is_some())
        .collect();
    let chosen = report.chosen_iteration;
    let n = its.len().max(1) as f64;
    let xr = (-0.5, n - 0.5);
    let panel_h = 190u32;
    svg(
        "history",
        (1000, 30 + panel_h * panels.len() as u32),
        |root| {
            let (head, body) = root.split_vertically(30);
            head.draw(&Text::new(
            format!(
                "design history: {} iteration(s); ● met every requirement, ✕ not; ringed: delivered{}",
                its.len(),
                chosen.map_or(String::new(), |c| format!(" (iteration {c})"))
            ),
            (14, 8),
            (FONT, 15).into_font(),
        ))?;
            let areas = body.split_evenly((panels.len(), 1));
            for (k, (p, panel)) in panels.iter().zip(areas.iter()).enumerate() {
                let (area, legend_area) = panel.split_horizontally(790);
                let area = &area;
                let vals = p
                    .main
                    .iter()
                    .chain(&p.second)
                    .flatten()
                    .copied()
                    .chain(p.req.iter().flat_map(|r| [r.0, r.1]));
                let range = finite_range(vals.filter(|v| !p.log || *v > 0.0));
                let xlabel = if std::ptr::eq(p, panels.last().unwrap_or(p)) {
                    "iteration"
                } else {
                    ""
                };
                if p.log {
                    let (lo, hi) = range.unwrap_or((1.0, 10.0));
                    let (lo, hi) = if hi > lo {
                        (lo / 1.5, hi * 1.5)
                    } else {
                        (lo / 2.0, hi * 2.0)
                    };
                    history_panel(
                        area,
                        p.title,
                        xr,
                        (lo..hi).log_scale(),
                        (xlabel, its.len().clamp(2, 12)),
                        (p.main.as_slice(), p.second.as_slice(), p.req),
                        &met,
                        chosen,
                        (lo, hi),
                    )?;
                } else {
                    let (lo, hi) = range.map_or((0.0, 1.0), |(a, b)| {
                        padded(a.min(0.0).max(a - (b - a)), b, 0.12)
                    });
                    history_panel(
                        area,
                        p.title,
                        xr,
                        lo..hi,
                        (xlabel, its.len().clamp(2, 12)),
                        (p.main.as_slice(), p.second.as_slice(), p.req),
                        &met,
                        chosen,
                        (lo, hi),
                    )?;
                }
                let mut entries: Vec<(String, Swatch)> = Vec::new();
                if let Some((target, bound)) = p.req {
                    entries.push((
                        format!("{} = {}", p.req_label, sig4(target)),
                        Swatch::Line(RED_C, 2),
                    ));
                    if (bound - target).abs() > 0.0 {
                        entries.push((
                            format!("{} with slack = {}", p.req_label, sig4(bound)),
                            Swatch::Dashed(RED_C, 1),
                        ));
                    }
                }
                entries.push((p.main_label.to_string(), Swatch::Line(BLUE_C, 2)));
                if !p.second.is_empty() {
                    entries.push((p.second_label.to_string(), Swatch::Dashed(ORANGE_C, 2)));
                }
                if k == 0 {
                    entries.push(("met every requirement".into(), Swatch::Dot(GREEN_C)));
                    entries.push(("violates a requirement".into(), Swatch::Cross(RED_C)));
                    entries.push(("delivered".into(), Swatch::Ring(GOLD_C)));
                }
                if p.main.iter().all(Option::is_none) {
                    entries.push(("(no value in this run)".into(), Swatch::Line(WHITE, 1)));
                }
                side_legend(&legend_area, 30, &entries)?;
            }
            Ok(())
        },
    )
}

fn iteration_tick(v: f64) -> String {
    if (v - v.round()).abs() < 1e-6 && v >= 0.0 {
        format!("{}", v.round() as i64)
    } else {
        String::new()
    }
}

/// The series of one history panel: the main values, the second ones, and the
/// requirement (target, target + slack).
type HistorySeries<'s> = (&'s [Option<f64>], &'s [Option<f64>], Option<(f64, f64)>);

/// One panel of the design history: the axes (linear or log y, as `y` says) and its
/// series ([`history_series`]).
#[allow(clippy::too_many_arguments)]
fn history_panel<Y>(
    area: &Area<'_>,
    title: &str,
    xr: (f64, f64),
    y: Y,
    (xlabel, x_labels): (&str, usize),
    (main, second, req): HistorySeries<'_>,
    met: &[bool],
    chosen: Option<u32>,
    lohi: (f64, f64),
) -> DrawResult
where
    Y: plotters::coord::ranged1d::AsRangedCoord<Value = f64>,
    Y::CoordDescType: Ranged<ValueType = f64> + plotters::coord::ranged1d::ValueFormatter<f64>,
{
    let mut chart = ChartBuilder::on(area)
        .caption(title, (FONT, 14))
        .margin(6)
        .x_label_area_size(if xlabel.is_empty() { 22 } else { 36 })
        .y_label_area_size(64)
        .build_cartesian_2d(xr.0..xr.1, y)?;
    chart
        .configure_mesh()
        .x_desc(xlabel)
        .x_labels(x_labels)
        .x_label_formatter(&|v| iteration_tick(*v))
        .y_labels(5)
        .y_label_formatter(&|v| tick(*v))
        .label_style((FONT, 12))
        .axis_desc_style((FONT, 13))
        .light_line_style(RGBColor(240, 240, 240))
        .draw()?;
    history_series(&mut chart, main, second, req, met, chosen, lohi)
}

#[allow(clippy::too_many_arguments)]
fn history_series<'a, 'b: 'a, Y>(
    chart: &mut ChartContext<
        'a,
        SVGBackend<'b>,
        Cartesian2d<plotters::coord::types::RangedCoordf64, Y>,
    >,
    main: &[Option<f64>],
    second: &[Option<f64>],
    req: Option<(f64, f64)>,
    met: &[bool],
    chosen: Option<u32>,
    (lo, hi): (f64, f64),
) -> DrawResult
where
    Y: Ranged<ValueType = f64>,
{
    let inside = |v: f64| v.is_finite() && v >= lo && v <= hi;
    if let Some(c) = chosen {
        let c = f64::from(c);
        chart.draw_series(std::iter::once(Rectangle::new(
            [(c - 0.4, lo), (c + 0.4, hi)],
            GOLD_C.mix(0.18).filled(),
        )))?;
    }
    if let Some((target, bound)) = req {
        if inside(target) {
            chart.draw_series(LineSeries::new(
                [(-0.5, target), (main.len() as f64 - 0.5, target)],
                RED_C.stroke_width(2),
            ))?;
        }
        if (bound - target).abs() > 0.0 && inside(bound) {
            chart.draw_series(DashedLineSeries::new(
                [(-0.5, bound), (main.len() as f64 - 0.5, bound)],
                6,
                4,
                RED_C.stroke_width(1),
            ))?;
        }
    }
    let pts = |v: &[Option<f64>]| -> Vec<Vec<(f64, f64)>> {
        let mut out = Vec::new();
        let mut cur = Vec::new();
        for (i, y) in v.iter().enumerate() {
            match y.filter(|y| inside(*y)) {
                Some(y) => cur.push((i as f64, y)),
                None if !cur.is_empty() => out.push(std::mem::take(&mut cur)),
                None => {}
            }
        }
        if !cur.is_empty() {
            out.push(cur);
        }
        out
    };
    if !second.is_empty() {
        let mut first = true;
        for s in pts(second) {
            chart.draw_series(DashedLineSeries::new(
                s.clone(),
                6,
                4,
                ORANGE_C.stroke_width(2),
            ))?;
            if first {
                first = false;
            }
            chart.draw_series(s.into_iter().map(|p| Circle::new(p, 3, ORANGE_C.filled())))?;
        }
    }
    let mut first = true;
    for s in pts(main) {
        chart.draw_series(LineSeries::new(s, BLUE_C.stroke_width(2)))?;
        if first {
            first = false;
        }
    }
    for (i, y) in main.iter().enumerate() {
        let Some(y) = y.filter(|y| inside(*y)) else {
            continue;
        };
        let x = i as f64;
        if chosen == Some(i as u32) {
            chart.draw_series(std::iter::once(Circle::new(
                (x, y),
                11,
                GOLD_C.stroke_width(3),
            )))?;
        }
        if met.get(i).copied().unwrap_or(false) {
            chart.draw_series(std::iter::once(Circle::new((x, y), 5, GREEN_C.filled())))?;
        } else {
            chart.draw_series(std::iter::once(Cross::new(
                (x, y),
                5,
                RED_C.stroke_width(2),
            )))?;
        }
    }
    Ok(())
}

/// A legend swatch drawn by [`side_legend`].
#[derive(Clone, Copy)]
enum Swatch {
    Line(RGBColor, u32),
    Dashed(RGBColor, u32),
    Dot(RGBColor),
    Hollow(RGBColor),
    Patch(RGBColor),
    Cross(RGBColor),
    Ring(RGBColor),
}

/// A legend beside a plot (in its own drawing area, so nothing overlaps the data).
fn side_legend(area: &Area<'_>, top: i32, entries: &[(String, Swatch)]) -> DrawResult {
    let font = (FONT, 12).into_font().color(&BLACK);
    let x = 10;
    let mut y = top;
    for (label, swatch) in entries {
        match *swatch {
            Swatch::Line(c, w) => area.draw(&PathElement::new(
                vec![(x, y), (x + 22, y)],
                c.stroke_width(w),
            ))?,
            Swatch::Dashed(c, w) => {
                area.draw(&PathElement::new(
                    vec![(x, y), (x + 9, y)],
                    c.stroke_width(w),
                ))?;
                area.draw(&PathElement::new(
                    vec![(x + 13, y), (x + 22, y)],
                    c.stroke_width(w),
                ))?;
            }
            Swatch::Dot(c) => area.draw(&Circle::new((x + 11, y), 5, c.filled()))?,
            Swatch::Hollow(c) => area.draw(&Circle::new((x + 11, y), 5, c.stroke_width(2)))?,
            Swatch::Patch(c) => area.draw(&Rectangle::new(
                [(x, y - 6), (x + 22, y + 6)],
                c.mix(0.25).filled(),
            ))?,
            Swatch::Cross(c) => area.draw(&Cross::new((x + 11, y), 5, c.stroke_width(2)))?,
            Swatch::Ring(c) => area.draw(&Circle::new((x + 11, y), 7, c.stroke_width(3)))?,
        }
        for line in wrap(label, 36) {
            area.draw(&Text::new(line, (x + 30, y - 7), font.clone()))?;
            y += 15;
        }
        y += 4;
    }
    Ok(())
}

/// Splits `text` at spaces into lines of at most `width` characters (a longer word stays
/// whole).
fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines = Vec::new();
    let mut cur = String::new();
    for word in text.split(' ') {
        if !cur.is_empty() && cur.chars().count() + 1 + word.chars().count() > width {
            lines.push(std::mem::take(&mut cur));
        }
        if !cur.is_empty() {
            cur.push(' ');
        }
        cur.push_str(word);
    }
    if !cur.is_empty() || lines.is_empty() {
        lines.push(cur);
    }
    lines
}

// ---------------------------------------------------------------------------------------
// The conflict frontier

/// The conflict diagnosis' sampled trade-offs, one panel per frontier: the certified
/// value against x (line and filled points), the measured value beside it (hollow), the
/// closest point ringed, and the two requirements as lines with the region that meets
/// both shaded; `None` when the report has no diagnosis.
///
/// # Errors
/// [`DesignError::Plot`] when drawing fails.
pub fn frontier_svg(report: &DesignReport) -> Result<Option<String>> {
    let Some(d) = &report.diagnosis else {
        return Ok(None);
    };
    if d.frontiers.is_empty() {
        return Ok(None);
    }
    let n = d.frontiers.len() as u32;
    Some(svg("frontier", (1100, 400 * n), |root| {
        let areas = root.split_evenly((d.frontiers.len(), 1));
        for (f, area) in d.frontiers.iter().zip(areas.iter()) {
            let xb = requirement_bound(report, f.x_requirement);
            let yb = requirement_bound(report, f.y_requirement);
            let xs = f.points.iter().map(|p| p.x).chain(xb.map(|b| b.1));
            let ys = f
                .points
                .iter()
                .flat_map(|p| [p.y, p.measured])
                .flatten()
                .chain(yb.map(|b| b.1));
            let (x0, x1) = finite_range(xs).map_or((0.0, 1.0), |(a, b)| padded(a, b, 0.08));
            let (y0, y1) = finite_range(ys).map_or((0.0, 1.0), |(a, b)| padded(a.min(0.0), b, 0.1));
            let title = format!(
                "{} ↔ {}{}",
                f.x_requirement.name(),
                f.y_requirement.name(),
                if f.joint_point_found {
                    ""
                } else {
                    ": no sampled point meets both"
                }
            );
            let (plot, legend_area) = area.split_horizontally(800);
            let mut legend: Vec<(String, Swatch)> = Vec::new();
            let mut chart = ChartBuilder::on(&plot)
                .caption(title, (FONT, 16))
                .margin(14)
                .x_label_area_size(44)
                .y_label_area_size(64)
                .build_cartesian_2d(x0..x1, y0..y1)?;
            chart
                .configure_mesh()
                .x_desc(axis_name(f.x_requirement, true))
                .y_desc(axis_name(f.y_requirement, false))
                .x_label_formatter(&|v| tick(*v))
                .y_label_formatter(&|v| tick(*v))
                .label_style((FONT, 13))
                .axis_desc_style((FONT, 14))
                .light_line_style(RGBColor(238, 238, 238))
                .draw()?;
            if let (Some((_, xbv)), Some((_, ybv))) = (xb, yb) {
                let (ax, bx) = if f.x_requirement.is_lower_bound() {
                    (xbv, x1)
                } else {
                    (x0, xbv)
                };
                let (ay, by) = if f.y_requirement.is_lower_bound() {
                    (ybv, y1)
                } else {
                    (y0, ybv)
                };
                if ax < bx && ay < by {
                    chart.draw_series(std::iter::once(Rectangle::new(
                        [(ax, ay), (bx, by)],
                        GREEN_C.mix(0.10).filled(),
                    )))?;
                    legend.push(("meets both (within slack)".into(), Swatch::Patch(GREEN_C)));
                }
            }
            if let Some((_, b)) = xb {
                chart.draw_series(DashedLineSeries::new(
                    [(b, y0), (b, y1)],
                    6,
                    4,
                    RED_C.stroke_width(2),
                ))?;
                legend.push((
                    format!(
                        "{} {} {}",
                        f.x_requirement.name(),
                        if f.x_requirement.is_lower_bound() {
                            "≥"
                        } else {
                            "≤"
                        },
                        sig4(b)
                    ),
                    Swatch::Dashed(RED_C, 2),
                ));
            }
            if let Some((_, b)) = yb {
                chart.draw_series(LineSeries::new([(x0, b), (x1, b)], RED_C.stroke_width(2)))?;
                legend.push((
                    format!(
                        "{} {} {}",
                        f.y_requirement.name(),
                        if f.y_requirement.is_lower_bound() {
                            "≥"
                        } else {
                            "≤"
                        },
                        sig4(b)
                    ),
                    Swatch::Line(RED_C, 2),
                ));
            }
            let cert: Vec<(f64, f64)> = f
                .points
                .iter()
                .filter_map(|p| p.y.map(|y| (p.x, y)))
                .collect();
            chart.draw_series(LineSeries::new(cert.clone(), BLUE_C.stroke_width(2)))?;
            legend.push(("certified (sampled)".into(), Swatch::Line(BLUE_C, 2)));
            chart.draw_series(cert.iter().map(|&p| Circle::new(p, 5, BLUE_C.filled())))?;
            let meas: Vec<(f64, f64)> = f
                .points
                .iter()
                .filter_map(|p| p.measured.map(|y| (p.x, y)))
                .collect();
            if !meas.is_empty() {
                chart.draw_series(
                    meas.iter()
                        .map(|&p| Circle::new(p, 5, ORANGE_C.stroke_width(2))),
                )?;
                legend.push(("measured (Monte Carlo)".into(), Swatch::Hollow(ORANGE_C)));
            }
            let failed: Vec<f64> = f
                .points
                .iter()
                .filter(|p| p.y.is_none())
                .map(|p| p.x)
                .collect();
            if !failed.is_empty() {
                chart.draw_series(
                    failed.iter().map(|&x| {
                        Cross::new((x, y0 + 0.03 * (y1 - y0)), 6, GREY_C.stroke_width(2))
                    }),
                )?;
                legend.push(("no certified point".into(), Swatch::Cross(GREY_C)));
            }
            if let Some(c) = f.closest.as_ref().and_then(|c| c.y.map(|y| (c.x, y))) {
                chart.draw_series(std::iter::once(Circle::new(c, 11, GOLD_C.stroke_width(3))))?;
                legend.push((
                    format!("closest: x = {}, y = {}", sig4(c.0), sig4(c.1)),
                    Swatch::Ring(GOLD_C),
                ));
            }
            side_legend(&legend_area, 40, &legend)?;
        }
        Ok(())
    }))
    .transpose()
}

fn axis_name(kind: RequirementKind, x: bool) -> &'static str {
    match (kind, x) {
        (RequirementKind::DecayRate, _) => "α of the LMI region (1/s)",
        (RequirementKind::HInfinityNorm, true) => "bound γ̄ on the analysis level γ_a",
        (RequirementKind::HInfinityNorm, false) => "minimal certified γ_c",
        (RequirementKind::Overshoot, _) => "overshoot (fraction): certified bound / measured",
        (RequirementKind::SettlingTime, _) => "settling time (s)",
    }
}

// ---------------------------------------------------------------------------------------
// All of them

/// Every plot of the report, in the order of the HTML report: pole map, transients and
/// σ_max (when the report has a controller), design history, and the conflict frontier
/// (when the report has a diagnosis).
///
/// # Errors
/// As [`pole_map_svg`].
pub fn figures(report: &DesignReport, plant: &Plant) -> Result<Vec<Figure>> {
    let mut out = Vec::new();
    let v = report.verification.as_ref();
    let bounds = v.map(|v| v.bounds).unwrap_or_default();
    let alpha_req = requirement_bound(report, RequirementKind::DecayRate);
    let rate = v.map(|v| v.discrete.as_ref().map_or(v.decay_rate, |d| d.decay_rate));
    out.push(Figure {
        name: "poles",
        title: "Pole map",
        caption: format!(
            "Open-loop poles (×) and closed-loop poles (●) of the delivered loop{}; decay rate of the loop {}{}{}.",
            if report.plant.sample_time.is_some() { " in the z-plane (unit circle grey)" } else { "" },
            rate.map_or("—".into(), sig4),
            alpha_req.map_or(String::new(), |a| format!(", required α ≥ {} (dashed red)", sig4(a.1))),
            bounds.decay_rate.map_or(", no decay rate certified".to_string(), |a| format!(", certified α ≥ {} (green region)", sig4(a))),
        ),
        svg: pole_map_svg(report, plant)?,
    });
    if let Some(t) = transients(report, plant)? {
        let m = &t.trajectories.metrics[t
            .worst_overshoot
            .min(t.trajectories.metrics.len().saturating_sub(1))];
        out.push(Figure {
            name: "transients",
            title: "Transients",
            caption: format!(
                "‖x(t)‖/‖x(0)‖ of the {} seeded Monte Carlo trials of the verification (faint), the worst trial (overshoot {} %), the certified envelope{} and the 2 % band; certified overshoot ≤ {}, settling ≤ {} s.",
                t.trajectories.norms.len(),
                sig4(100.0 * m.overshoot),
                if t.envelopes.is_empty() { " (none certified)" } else { "" },
                bounds.overshoot.map_or("—".into(), |o| format!("{} %", sig4(100.0 * o))),
                bounds.settling_time.map_or("—".into(), sig4),
            ),
            svg: draw_transients(report, &t)?,
        });
    }
    if let Some(s) = sigma_response(report, plant)? {
        out.push(Figure {
            name: "sigma",
            title: "Frequency response",
            caption: format!(
                "σ_max of T_zw (the channel the LMI certifies) and of the paper's H_cl: ‖T_zw‖∞ = {} at ω = {} rad/s, certified ≤ {}; ‖H_cl‖∞ = {}.",
                sig4(s.hinf_tzw),
                sig4(s.peak_frequency),
                bounds.hinf.map_or("—".into(), sig4),
                sig4(s.hinf_hcl),
            ),
            svg: draw_sigma(report, &s)?,
        });
    }
    out.push(Figure {
        name: "history",
        title: "Design history",
        caption: format!(
            "The targets and measurements of each of the {} iterations{}.",
            report.iterations.len(),
            report
                .chosen_iteration
                .map_or(String::new(), |c| format!("; iteration {c} is delivered"))
        ),
        svg: history_svg(report)?,
    });
    if let (Some(svg), Some(d)) = (frontier_svg(report)?, &report.diagnosis) {
        out.push(Figure {
            name: "frontier",
            title: "Conflict frontier",
            caption: d.statement.clone(),
            svg,
        });
    }
    Ok(out)
}
