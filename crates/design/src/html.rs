//! The HTML certification report: one self-contained file (inline SVG and CSS, no
//! script, no external asset) with the header, the plots of [`crate::plots`] and the
//! tables of the Markdown report.
//!
//! The tables after the plots (iterations, the conflict diagnosis, relaxations, the
//! certificate) are [`DesignReport::to_markdown`]'s, converted, so the two reports can
//! never say different things; only the header (verdicts, gain, certificate summary) is
//! laid out here.

use std::fmt::Write as _;

use s2c_adapt::Verdict;
use s2c_lti::Plant;

use crate::error::Result;
use crate::plots::{figures, sig4, Figure};
use crate::report::{DesignReport, Outcome};

const STYLE: &str = "\
body{font-family:system-ui,-apple-system,'Segoe UI',Roboto,'Helvetica Neue',Arial,sans-serif;\
color:#1d1d1f;margin:0 auto;max-width:1100px;padding:24px 28px 48px;line-height:1.45}\
h1{font-size:1.7em;margin:0 0 .2em}h2{margin-top:1.8em;border-bottom:1px solid #ddd;padding-bottom:.2em}\
h3{margin-top:1.4em}h4{margin:1.2em 0 .4em}\
.meta{color:#555;margin:.2em 0}\
.outcome{display:inline-block;padding:.3em .8em;border-radius:6px;font-weight:600;margin:.6em 0}\
.outcome.met{background:#e3f5e3;color:#17601b;border:1px solid #9bd29e}\
.outcome.best-effort{background:#fff4d6;color:#7a5500;border:1px solid #f0cf73}\
.outcome.failed{background:#fde4e4;color:#8a1212;border:1px solid #ee9d9d}\
table{border-collapse:collapse;margin:.6em 0;font-size:.92em}\
th,td{border:1px solid #d6d6d6;padding:.3em .6em;text-align:left;vertical-align:top}\
th{background:#f3f4f6}tbody tr:nth-child(even){background:#fafafa}\
td.num{text-align:right;font-variant-numeric:tabular-nums}\
.ok{color:#17601b;font-weight:600}.bad{color:#a01010;font-weight:700}.meh{color:#7a5500;font-weight:600}\
.wide{overflow-x:auto}.wide table{font-size:.8em}\
figure{margin:1em 0}figure svg{width:100%;height:auto;border:1px solid #e2e2e2;border-radius:4px}\
figcaption{color:#444;font-size:.92em;margin-top:.4em}\
code,.mono{font-family:ui-monospace,SFMono-Regular,Menlo,Consolas,monospace;font-size:.9em}\
.hash{word-break:break-all}\
footer{margin-top:3em;color:#777;font-size:.85em;border-top:1px solid #ddd;padding-top:.6em}";

/// Escapes text for HTML element content and attribute values.
fn esc(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// Escapes, then renders `**bold**` and `` `code` `` (the only inline markup the
/// Markdown report uses).
fn inline(s: &str) -> String {
    let e = esc(s);
    let mut out = String::with_capacity(e.len());
    let mut bold = false;
    let mut code = false;
    let mut rest = e.as_str();
    while !rest.is_empty() {
        if let Some(r) = rest.strip_prefix("**") {
            out.push_str(if bold { "</strong>" } else { "<strong>" });
            bold = !bold;
            rest = r;
        } else if let Some(r) = rest.strip_prefix('`') {
            out.push_str(if code { "</code>" } else { "<code>" });
            code = !code;
            rest = r;
        } else {
            let c = rest.chars().next().unwrap_or(' ');
            out.push(c);
            rest = &rest[c.len_utf8()..];
        }
    }
    if code {
        out.push_str("</code>");
    }
    if bold {
        out.push_str("</strong>");
    }
    out
}

fn cells(line: &str) -> Vec<&str> {
    let t = line.trim();
    let t = t.strip_prefix('|').unwrap_or(t);
    let t = t.strip_suffix('|').unwrap_or(t);
    t.split('|').map(str::trim).collect()
}

fn cell_class(text: &str) -> &'static str {
    let t = text.trim_matches('*');
    if t.starts_with("met (certified)") {
        " class=\"ok\""
    } else if t.starts_with("met (measured)") {
        " class=\"meh\""
    } else if t.starts_with("not met") {
        " class=\"bad\""
    } else {
        ""
    }
}

/// The subset of Markdown that [`DesignReport::to_markdown`] writes, as HTML: headings
/// (shifted down by `shift` levels), pipe tables, `- ` lists and paragraphs.
fn markdown_to_html(md: &str, shift: usize) -> String {
    let lines: Vec<&str> = md.lines().collect();
    let mut out = String::new();
    let mut i = 0;
    let mut para: Vec<&str> = Vec::new();
    let flush = |para: &mut Vec<&str>, out: &mut String| {
        if !para.is_empty() {
            let _ = writeln!(out, "<p>{}</p>", inline(&para.join(" ")));
            para.clear();
        }
    };
    while i < lines.len() {
        let line = lines[i];
        let t = line.trim();
        if t.is_empty() {
            flush(&mut para, &mut out);
            i += 1;
        } else if t.starts_with('#') {
            flush(&mut para, &mut out);
            let level = t.chars().take_while(|&c| c == '#').count();
            let h = (level + shift).min(6);
            let _ = writeln!(out, "<h{h}>{}</h{h}>", inline(t[level..].trim()));
            i += 1;
        } else if t.starts_with('|') {
            flush(&mut para, &mut out);
            let mut rows = Vec::new();
            while i < lines.len() && lines[i].trim().starts_with('|') {
                rows.push(lines[i]);
                i += 1;
            }
            let is_rule = |r: &str| {
                cells(r)
                    .iter()
                    .all(|c| !c.is_empty() && c.chars().all(|ch| ch == '-' || ch == ':'))
            };
            let wide = cells(rows[0]).len() > 8;
            out.push_str(if wide {
                "<div class=\"wide\"><table>\n"
            } else {
                "<table>\n"
            });
            let (head, body): (Vec<&str>, Vec<&str>) = match rows.get(1) {
                Some(r) if is_rule(r) => (vec![rows[0]], rows[2..].to_vec()),
                _ => (Vec::new(), rows.clone()),
            };
            for r in head {
                out.push_str("<thead><tr>");
                for c in cells(r) {
                    let _ = write!(out, "<th>{}</th>", inline(c));
                }
                out.push_str("</tr></thead>\n");
            }
            out.push_str("<tbody>\n");
            for r in body {
                out.push_str("<tr>");
                for c in cells(r) {
                    let _ = write!(out, "<td{}>{}</td>", cell_class(c), inline(c));
                }
                out.push_str("</tr>\n");
            }
            out.push_str("</tbody></table>");
            out.push_str(if wide { "</div>\n" } else { "\n" });
        } else if let Some(first) = t.strip_prefix("- ") {
            flush(&mut para, &mut out);
            out.push_str("<ul>\n");
            let _ = writeln!(out, "<li>{}</li>", inline(first));
            i += 1;
            while i < lines.len() {
                match lines[i].trim().strip_prefix("- ") {
                    Some(item) => {
                        let _ = writeln!(out, "<li>{}</li>", inline(item));
                        i += 1;
                    }
                    None => break,
                }
            }
            out.push_str("</ul>\n");
        } else {
            para.push(t);
            i += 1;
        }
    }
    flush(&mut para, &mut out);
    out
}

fn matrix_html(name: &str, m: &[Vec<f64>]) -> String {
    let mut s = format!(
        "<table class=\"mono\" aria-label=\"{}\"><tbody>\n",
        esc(name)
    );
    for row in m {
        s.push_str("<tr>");
        for v in row {
            let _ = write!(s, "<td class=\"num\">{v:.6}</td>");
        }
        s.push_str("</tr>\n");
    }
    s.push_str("</tbody></table>\n");
    s
}

impl DesignReport {
    /// The report as one self-contained HTML page: the header (plant, requirements with
    /// verdicts and certified bounds, outcome, gain, plant hash and version), the plots of
    /// [`crate::plots::figures`] inline, and the Markdown report's tables.
    ///
    /// The report holds the plant's hash, not its matrices: `plant` is the plant it was
    /// designed for (checked against that hash), used to re-simulate the delivered loop.
    ///
    /// ```
    /// let plant = s2c_lti::compleib::plant("NN4")?;
    /// let report = s2c_design::Designer::builder()
    ///     .plant(plant.clone())
    ///     .requirements_text("H-infinity norm below 2.5")
    ///     .build()?
    ///     .run()?;
    /// let html = report.to_html(&plant)?;
    /// assert!(html.starts_with("<!DOCTYPE html>") && html.contains("<svg"));
    /// # Ok::<(), s2c_design::DesignError>(())
    /// ```
    ///
    /// # Errors
    /// [`crate::DesignError::PlantMismatch`] when `plant` is not the report's plant;
    /// [`crate::DesignError::Plot`] or a simulation error when a plot cannot be made.
    pub fn to_html(&self, plant: &Plant) -> Result<String> {
        Ok(self.to_html_with(&figures(self, plant)?))
    }

    /// The HTML page of [`DesignReport::to_html`] with the given figures (for a caller
    /// that also writes them as files, so they are made once).
    pub fn to_html_with(&self, figures: &[Figure]) -> String {
        let p = &self.plant;
        let mut s =
            String::with_capacity(64 * 1024 + figures.iter().map(|f| f.svg.len()).sum::<usize>());
        let _ = write!(
            s,
            "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
             <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
             <title>s2c certification report: {}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n",
            esc(&p.name)
        );
        // Header.
        s.push_str("<header id=\"summary\">\n");
        let _ = writeln!(s, "<h1>s2c certification report: {}</h1>", esc(&p.name));
        let _ = writeln!(
            s,
            "<p class=\"meta\">Plant {}: n<sub>x</sub> = {}, n<sub>u</sub> = {}, n<sub>w</sub> = {}, n<sub>z</sub> = {}, {}; open-loop {} {}.</p>",
            esc(&p.name),
            p.nx,
            p.nu,
            p.nw,
            p.nz,
            match p.sample_time {
                Some(ts) => format!("discrete, T = {ts} s ({})", self.discrete_method_text()),
                None => "continuous".into(),
            },
            if p.sample_time.is_some() { "ln ρ / T" } else { "max Re λ" },
            sig4(p.open_loop_abscissa)
        );
        let _ = writeln!(
            s,
            "<p class=\"meta\">Plant hash (SHA-256 of its JSON) <code class=\"hash\">{}</code>; s2c {}.</p>",
            esc(&p.hash),
            esc(&self.version)
        );
        let class = match self.outcome {
            Outcome::Met => "met",
            Outcome::BestEffort => "best-effort",
            _ => "failed",
        };
        let _ = writeln!(
            s,
            "<p><span class=\"outcome {class}\" id=\"outcome\">outcome: {}</span> {}</p>",
            esc(self.outcome.as_str()),
            esc(&self.outcome_reason.to_string())
        );
        let r = &self.requirements;
        if let Some(t) = &r.text {
            let _ = writeln!(s, "<p class=\"meta\">Requirements: “{}”</p>", esc(t));
        }
        let _ = writeln!(
            s,
            "<p class=\"meta\">Read by: {}{}</p>",
            esc(&r.provenance.to_string()),
            r.fallback
                .as_ref()
                .map(|f| format!(" (fallback: {})", esc(f)))
                .unwrap_or_default()
        );
        if !self.requirements_met.is_empty() {
            s.push_str(
                "<table id=\"verdicts\">\n<thead><tr><th>requirement</th><th>target</th><th>slack</th><th>measured</th><th>certified bound</th><th>verdict</th></tr></thead>\n<tbody>\n",
            );
            for q in &self.requirements_met {
                let class = match q.verdict {
                    Verdict::MetCertified => "ok",
                    Verdict::MetMeasured => "meh",
                    _ => "bad",
                };
                let rel = if q.requirement.is_lower_bound() {
                    "≥"
                } else {
                    "≤"
                };
                let _ = writeln!(
                    s,
                    "<tr><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"{class}\">{}</td></tr>",
                    esc(q.requirement.name()),
                    sig4(q.target),
                    sig4(q.slack),
                    sig4(q.measured),
                    q.certified_bound.map_or("none".to_string(), |b| format!("{rel} {}", sig4(b))),
                    esc(q.verdict.as_str())
                );
            }
            s.push_str("</tbody></table>\n");
        }
        if let Some(c) = &self.controller {
            s.push_str("<h3>Controller u = K x</h3>\n");
            s.push_str(&matrix_html("K", &c.k));
            if let (Some(kd), Some(ts)) = (&c.k_d, c.sample_time) {
                let _ = writeln!(s, "<p>K<sub>d</sub> (u[k] = K<sub>d</sub> x[k], T = {ts} s), the gain to deploy:</p>");
                s.push_str(&matrix_html("K_d", kd));
            }
        }
        if let Some(v) = &self.verification {
            let g_a = v.gain_certificates.as_ref().and_then(|g| g.hinf.gamma_a);
            let (tzw, hcl) = match &v.discrete {
                Some(d) => (d.hinf_tzw, d.hinf_disturbance),
                None => (v.hinf_tzw, v.hinf_disturbance),
            };
            let _ = writeln!(
                s,
                "<p>Certificate: γ<sub>c</sub> = {} (synthesis LMI, Cholesky re-check), γ<sub>a</sub> = {} (analysis BRL of the delivered gain), recomputed ‖T<sub>zw</sub>‖<sub>∞</sub> = {}, ‖H<sub>cl</sub>‖<sub>∞</sub> = {}; certified: <strong>{}</strong>{}.</p>",
                v.gamma_certified.map_or("—".into(), sig4),
                g_a.map_or("—".into(), sig4),
                sig4(tzw),
                sig4(hcl),
                if self.certified { "yes" } else { "no" },
                if self.is_native_discrete() {
                    " (the discrete loop itself: native discrete synthesis)".to_string()
                } else if p.sample_time.is_some() {
                    format!(
                        " (Tustin image certified: {}; the discrete loop is verified)",
                        if self.certified_image { "yes" } else { "no" }
                    )
                } else {
                    String::new()
                }
            );
        }
        s.push_str("</header>\n");
        // Plots.
        for f in figures {
            let _ = write!(
                s,
                "<section id=\"{}\">\n<h2>{}</h2>\n<figure>\n{}\n<figcaption>{}</figcaption>\n</figure>\n</section>\n",
                f.name,
                esc(f.title),
                svg_body(&f.svg),
                esc(&f.caption)
            );
        }
        // The Markdown report's tables, from its iteration table on.
        let md = self.to_markdown();
        let details = md.find("\n## ").map_or(md.as_str(), |i| &md[i + 1..]);
        s.push_str("<section id=\"details\">\n<h2>Iterations, diagnosis, relaxations and certificate</h2>\n");
        s.push_str(&markdown_to_html(details, 1));
        s.push_str("</section>\n");
        let _ = writeln!(
            s,
            "<footer>Generated by s2c {} for plant {} (hash {}). Self-contained: no script, no external resource.</footer>\n</body>\n</html>",
            esc(&self.version),
            esc(&p.name),
            esc(&p.hash.chars().take(16).collect::<String>())
        );
        s
    }
}

/// An SVG document as an inline element: without an XML declaration, if any.
fn svg_body(svg: &str) -> &str {
    match svg.find("<svg") {
        Some(i) => &svg[i..],
        None => svg,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn markdown_tables_lists_and_bold_become_html() {
        let md = "## Title\n\ntext **bold** & <x>\n\n| a | b |\n|---|---|\n| 1 | **not met** |\n\n- one\n- two\n";
        let h = markdown_to_html(md, 1);
        assert!(h.contains("<h3>Title</h3>"), "{h}");
        assert!(
            h.contains("<p>text <strong>bold</strong> &amp; &lt;x&gt;</p>"),
            "{h}"
        );
        assert!(
            h.contains("<thead><tr><th>a</th><th>b</th></tr></thead>"),
            "{h}"
        );
        assert!(
            h.contains("<td class=\"bad\"><strong>not met</strong></td>"),
            "{h}"
        );
        assert!(h.contains("<ul>\n<li>one</li>\n<li>two</li>\n</ul>"), "{h}");
    }
}
