//! Markdown rendering of a [`DesignReport`]: the inputs, the paper's NN1 iteration table
//! (with our numbers), the outcome, the gain and its certificate.

use std::fmt::Write as _;

use crate::report::DesignReport;

fn num(x: Option<f64>) -> String {
    match x {
        None => "—".into(),
        Some(v) if v.is_infinite() => "∞".into(),
        Some(v) if v.is_nan() => "NaN".into(),
        Some(v) => sig4(v),
    }
}

/// Up to four significant digits, the precision of the paper's tables.
fn sig4(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let a = v.abs();
    if !(1e-3..1e5).contains(&a) {
        return format!("{v:.3e}");
    }
    let digits = (3 - a.log10().floor() as i32).max(0) as usize;
    format!("{v:.digits$}")
}

fn mat_text(m: &[Vec<f64>]) -> String {
    m.iter()
        .map(|r| {
            r.iter()
                .map(|v| format!("{v:.6}"))
                .collect::<Vec<_>>()
                .join(", ")
        })
        .collect::<Vec<_>>()
        .join("; ")
}

impl DesignReport {
    /// Which synthesis path designed which iterations ("Synthesis path: the LMI
    /// (iterations 0–2), the Riccati path (iteration 3)."), with `auto`'s reasons; `None`
    /// when no iteration produced a design.
    pub fn synthesis_paths_text(&self) -> Option<String> {
        let mut groups: Vec<(s2c_lmi::SynthesisMethod, Vec<u32>)> = Vec::new();
        for it in &self.iterations {
            let Some(m) = it.synthesis_method else {
                continue;
            };
            match groups.iter_mut().find(|(g, _)| *g == m) {
                Some((_, its)) => its.push(it.iteration),
                None => groups.push((m, vec![it.iteration])),
            }
        }
        if groups.is_empty() {
            return None;
        }
        let parts: Vec<String> = groups
            .iter()
            .map(|(m, its)| {
                let name = match m {
                    s2c_lmi::SynthesisMethod::Riccati => "the Riccati path",
                    s2c_lmi::SynthesisMethod::Lmi => "the LMI",
                    s2c_lmi::SynthesisMethod::Auto => "auto",
                };
                let list = its
                    .iter()
                    .map(u32::to_string)
                    .collect::<Vec<_>>()
                    .join(", ");
                let word = if its.len() == 1 {
                    "iteration"
                } else {
                    "iterations"
                };
                format!("{name} ({word} {list})")
            })
            .collect();
        let mut notes: Vec<&str> = self
            .iterations
            .iter()
            .filter_map(|it| it.synthesis_method_note.as_deref())
            .collect();
        notes.dedup();
        let why = if notes.is_empty() {
            String::new()
        } else {
            format!(" Why: {}.", notes.join("; "))
        };
        Some(format!("Synthesis path: {}.{why}", parts.join(", ")))
    }

    /// The report as Markdown: inputs, the iteration table, the outcome, the gain and its
    /// certificate.
    pub fn to_markdown(&self) -> String {
        let mut s = String::new();
        let p = &self.plant;
        let _ = writeln!(s, "# s2c design report: {}\n", p.name);
        let _ = writeln!(
            s,
            "Plant {}: n_x = {}, n_u = {}, n_w = {}, n_z = {}, {}; hash {}.\n",
            p.name,
            p.nx,
            p.nu,
            p.nw,
            p.nz,
            match p.sample_time {
                Some(ts) => format!("discrete, T = {ts} s ({})", self.discrete_method_text()),
                None => "continuous".into(),
            },
            &p.hash[..p.hash.len().min(16)]
        );
        let r = &self.requirements;
        if let Some(t) = &r.text {
            let _ = writeln!(s, "Requirements text: \"{t}\"\n");
        }
        let _ = writeln!(
            s,
            "Read by: {}{}\n",
            r.provenance,
            r.fallback
                .as_ref()
                .map(|f| format!(" (fallback: {f})"))
                .unwrap_or_default()
        );
        let _ = writeln!(s, "| requirement | target | slack | priority |");
        let _ = writeln!(s, "|---|---|---|---|");
        for q in r.requirements.iter() {
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} |",
                q.kind().name(),
                sig4(q.target()),
                sig4(q.slack()),
                q.priority().as_str()
            );
        }
        let _ = writeln!(s, "\n## Iterations\n");
        let _ = writeln!(
            s,
            "| it | γ_target | γ_min | α | κ | γ | γ_c | max Re λ | ‖H_cl‖∞ | OS worst | T_s worst | cert | violations | next | changes |"
        );
        let _ = writeln!(
            s,
            "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
        );
        for it in &self.iterations {
            let viol = if it.violations.is_empty() {
                "none".to_string()
            } else {
                it.violations
                    .iter()
                    .map(|v| format!("{} ({})", v.metric.as_str(), v.severity.as_str()))
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            let ts = if it.not_settled > 0 {
                format!("not settled ({})", it.not_settled)
            } else {
                num(it.settling_worst)
            };
            let next = match (&it.proposer, &it.fallback, it.stop) {
                (_, _, Some(stop)) => format!("stop: {stop:?}"),
                (Some(p), Some(f), _) => format!("{p} (fallback: {f})"),
                (Some(p), None, _) => p.to_string(),
                (None, _, _) => "—".into(),
            };
            let changes = it
                .target_changes
                .iter()
                .map(|c| format!("{} {} → {}", c.field.name(), num(c.old), num(c.new)))
                .chain(it.relaxations.iter().map(|x| {
                    format!(
                        "RELAXED {} {} → {}",
                        x.requirement.name(),
                        sig4(x.old),
                        sig4(x.new)
                    )
                }))
                .collect::<Vec<_>>()
                .join("; ");
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
                it.iteration,
                num(it.targets.gamma_target),
                sig4(it.targets.gamma_min),
                sig4(it.targets.alpha),
                num(it.targets.condition_bound),
                num(it.gamma),
                num(it.gamma_certified),
                num(it.max_re_eig),
                num(it.hinf_disturbance),
                num(it.overshoot_worst.map(|o| 100.0 * o)).to_string() + " %",
                ts,
                if it.certified {
                    "yes"
                } else if it.certified_image {
                    "image"
                } else {
                    "no"
                },
                viol,
                next,
                if changes.is_empty() {
                    "—".into()
                } else {
                    changes
                },
            );
        }
        if let Some(line) = self.synthesis_paths_text() {
            let _ = writeln!(s, "\n{line}");
        }
        let _ = writeln!(s, "\n## Outcome: {}\n", self.outcome.as_str());
        let _ = writeln!(s, "{}\n", self.outcome_reason);
        if !self.requirements_met.is_empty() {
            let _ = writeln!(
                s,
                "| requirement | target | slack | measured | certified bound | verdict |"
            );
            let _ = writeln!(s, "|---|---|---|---|---|---|");
            for q in &self.requirements_met {
                let verdict = if q.met() {
                    q.verdict.to_string()
                } else {
                    format!("**{}**", q.verdict)
                };
                let _ = writeln!(
                    s,
                    "| {} | {} | {} | {} | {} | {} |",
                    q.requirement.name(),
                    sig4(q.target),
                    sig4(q.slack),
                    num(Some(q.measured)),
                    q.certified_bound.map_or("none".to_string(), |b| {
                        let rel = if q.requirement.is_lower_bound() {
                            "≥"
                        } else {
                            "≤"
                        };
                        format!("{rel} {}", sig4(b))
                    }),
                    verdict
                );
            }
        }
        if let Some(d) = &self.diagnosis {
            let _ = writeln!(s, "\n### Conflict diagnosis\n\n{}", d.statement);
            for f in &d.frontiers {
                let _ = writeln!(
                    s,
                    "\n{} ({} ↔ {}):\n\n| x | certified y | measured y | solver | certified |\n|---|---|---|---|---|",
                    f.description,
                    f.x_requirement.name(),
                    f.y_requirement.name()
                );
                for p in &f.points {
                    let _ = writeln!(
                        s,
                        "| {} | {} | {} | {:?} | {} |",
                        sig4(p.x),
                        p.y.map_or("—".to_string(), sig4),
                        p.measured.map_or("—".to_string(), sig4),
                        p.status,
                        if p.certified { "yes" } else { "no" }
                    );
                }
            }
        }
        if self.relaxations.is_empty() {
            let _ = writeln!(s, "\nNo requirement was relaxed.");
        } else {
            let _ = writeln!(s, "\nRequirement relaxations (reported, never hidden):");
            for x in &self.relaxations {
                let _ = writeln!(
                    s,
                    "- {} ({}): {} → {} (original {}): {}",
                    x.requirement.name(),
                    x.priority.as_str(),
                    sig4(x.old),
                    sig4(x.new),
                    sig4(x.original),
                    x.reason
                );
            }
        }
        if let Some(c) = &self.controller {
            let _ = writeln!(s, "\n## Controller (u = K x)\n");
            let _ = writeln!(s, "K = [{}]", mat_text(&c.k));
            if let (Some(kd), Some(ts)) = (&c.k_d, c.sample_time) {
                let _ = writeln!(s, "\nK_d (T = {ts} s) = [{}]", mat_text(kd));
            }
        }
        if let Some(v) = &self.verification {
            let c = &v.certificate;
            let _ = writeln!(s, "\n## Certificate\n");
            let _ = writeln!(
                s,
                "- γ (LMI) = {}, γ_c (Cholesky-certified) = {}",
                sig4(c.gamma),
                num(c.gamma_certified)
            );
            let _ = writeln!(
                s,
                "- λ_max(Ψ) = {:.3e}, λ_min(X) = {:.4}{}",
                c.psi_max_eig,
                c.x_min_eig,
                c.decay_max_eig
                    .map(|d| format!(", λ_max(He(A_cl X) + 2αX) = {d:.3e}"))
                    .unwrap_or_default()
            );
            if let Some(b) = c.overshoot_bound() {
                let _ = writeln!(
                    s,
                    "- cond(X) = {:.4}: every state trajectory obeys ‖x(t)‖ ≤ {:.4}·‖x(0)‖ (certified state-norm overshoot ≤ {:.1} %)",
                    c.x_max_eig / c.x_min_eig,
                    b + 1.0,
                    100.0 * b
                );
            }
            let _ = writeln!(
                s,
                "- recomputed ‖T_zw‖∞ = {} (peak at ω = {}), ‖H_cl‖∞ = {}, ‖T_zw‖₂ = {}",
                sig4(v.hinf_tzw),
                num(Some(v.hinf_peak_frequency)),
                sig4(v.hinf_disturbance),
                num(Some(v.h2))
            );
            if let Some(d) = &v.discrete {
                let _ = writeln!(
                    s,
                    "- discrete loop (T = {} s), verified, not LMI-certified: ρ = {:.6}, ‖T_zw‖∞ = {}, decay −ln ρ / T = {}",
                    d.ts,
                    d.spectral_radius,
                    sig4(d.hinf_tzw),
                    sig4(d.decay_rate)
                );
            }
            let _ = writeln!(
                s,
                "- certified: {}{}{}",
                if self.certified { "yes" } else { "no" },
                if self.is_native_discrete() {
                    " (the discrete loop itself: native discrete synthesis)".to_string()
                } else if self.plant.sample_time.is_some() {
                    format!(
                        " (Tustin image certified: {})",
                        if self.certified_image { "yes" } else { "no" }
                    )
                } else {
                    String::new()
                },
                c.reason
                    .as_ref()
                    .map(|r| format!(": {r}"))
                    .unwrap_or_default()
            );
        }
        if !self.poles.is_empty() {
            let poles = self
                .poles
                .iter()
                .map(|p| {
                    if p.im == 0.0 {
                        sig4(p.re)
                    } else {
                        format!(
                            "{} {} {}j",
                            sig4(p.re),
                            if p.im < 0.0 { "−" } else { "+" },
                            sig4(p.im.abs())
                        )
                    }
                })
                .collect::<Vec<_>>()
                .join(", ");
            let _ = writeln!(s, "- closed-loop poles: {poles}");
        }
        let u = &self.usage;
        let _ = writeln!(
            s,
            "\nLLM usage: {} calls ({} from cache), {} prompt + {} completion tokens, {:.2} s.",
            u.calls, u.cache_hits, u.prompt_tokens, u.completion_tokens, u.latency_seconds
        );
        let t = &self.timing;
        let _ = writeln!(
            s,
            "Wall time: {:.3} s (interpret {:.3}, synthesis {:.3}, verification {:.3}, adaptation {:.3}).",
            t.total, t.interpret, t.synthesis, t.verification, t.adaptation
        );
        s
    }
}
