//! The heuristic adapter: direction and size of change for each violation kind in each
//! iteration band, stopping, and agreement with the guardrails.

use crate::common::*;
use approx::assert_relative_eq;
use proptest::prelude::*;
use s2c_adapt::*;

struct Out {
    p: Proposal,
    before: DesignTargets,
    after: DesignTargets,
}

/// Records `history` (older designs) and `current` in a memory, then proposes for
/// adaptation iteration `i` and applies the proposal under the guardrails, which must
/// neither clamp nor reject anything the heuristic proposes.
fn run(
    req: &Requirements,
    t: &DesignTargets,
    history: &[Measurements],
    current: Measurements,
    i: u32,
) -> Out {
    let mut mem = DesignMemory::new();
    for (k, m) in history.iter().enumerate() {
        mem.push(DesignRecord::checked(k as u32, t.clone(), m.clone(), req))
            .unwrap();
    }
    mem.push(DesignRecord::checked(100, t.clone(), current, req))
        .unwrap();
    let v = mem.last().unwrap().violations.clone();
    let p = HeuristicAdapter::default()
        .propose(req, t, &v, &mem, i)
        .unwrap();
    let a = apply_with_floor(t, &p, req, &v, mem.last_feasible_gamma(), i).unwrap();
    assert!(a.rejected.is_empty(), "{:?}", a.rejected);
    assert!(a.clamped.is_empty(), "{:?}", a.clamped);
    Out {
        p,
        before: t.clone(),
        after: a.targets,
    }
}

fn ratio(o: &Out, f: TargetField) -> f64 {
    o.after.get(f).unwrap() / o.before.get(f).unwrap()
}

/// Representative iterations of the three bands, plus their edges.
const ITERS: [u32; 9] = [1, 2, 3, 4, 5, 7, 8, 9, 9];

fn step(i: u32, s: Severity) -> f64 {
    step_size(Band::of(i).unwrap(), s)
}

#[test]
fn step_sizes_span_the_bands() {
    // Paper AdaptAgent prompt: 5–10 %, 10–20 %, 20–40 %.
    for (band, lo, hi) in [
        (Band::Small, 0.05, 0.10),
        (Band::Medium, 0.10, 0.20),
        (Band::Large, 0.20, 0.40),
    ] {
        assert_relative_eq!(step_size(band, Severity::Low), lo, max_relative = 1e-15);
        assert_relative_eq!(
            step_size(band, Severity::Critical),
            hi,
            max_relative = 1e-15
        );
        let m = step_size(band, Severity::Medium);
        let h = step_size(band, Severity::High);
        assert!(lo < m && m < h && h < hi);
    }
}

#[test]
fn overshoot_trades_speed_for_damping() {
    let req = nn1_no_decay();
    let t = DesignTargets::from_requirements(&req);
    // OS 0.5: r = (0.5 − 0.15)/0.1 = 3.5 → critical → the top of the band.
    for i in ITERS {
        let o = run(
            &req,
            &t,
            &[],
            Measurements {
                overshoot_worst: 0.5,
                ..good()
            },
            i,
        );
        assert_relative_eq!(
            ratio(&o, TargetField::Alpha),
            1.0 - step(i, Severity::Critical),
            max_relative = 1e-12
        );
        assert!(same(ratio(&o, TargetField::GammaTarget), 1.0));
        assert!(
            o.after.gamma_min() > 0.0,
            "the floor rises on a transient violation"
        );
        assert!(o.p.stop.is_none());
    }
}

#[test]
fn settling_raises_alpha() {
    let req = nn1_no_decay();
    let t = DesignTargets::from_requirements(&req);
    // T_s 18.6: r = (18.6 − 18)/16 = 0.0375 → low → the bottom of the band.
    for i in ITERS {
        let o = run(
            &req,
            &t,
            &[],
            Measurements {
                settling_time_worst: 18.6,
                ..good()
            },
            i,
        );
        assert_relative_eq!(
            ratio(&o, TargetField::Alpha),
            1.0 + step(i, Severity::Low),
            max_relative = 1e-12
        );
        assert!(o.after.gamma_min() > 0.0);
    }
    // A trial that never settles: critical.
    let o = run(
        &req,
        &t,
        &[],
        Measurements {
            not_settled: 3,
            ..good()
        },
        5,
    );
    assert_relative_eq!(ratio(&o, TargetField::Alpha), 1.2, max_relative = 1e-12);
}

#[test]
fn decay_violation_raises_alpha() {
    let req = nn1();
    let t = DesignTargets::from_requirements(&req); // α = max(0.24375, 0.25)
                                                    // decay 0.2: r = (0.25 − 0.2)/0.25 = 0.2 → medium.
    for i in ITERS {
        let o = run(
            &req,
            &t,
            &[],
            Measurements {
                max_re_eig: -0.2,
                ..good()
            },
            i,
        );
        assert_relative_eq!(
            ratio(&o, TargetField::Alpha),
            1.0 + step(i, Severity::Medium),
            max_relative = 1e-12
        );
        assert!(
            same(o.after.gamma_min(), 0.0),
            "no transient violation, no floor"
        );
    }
}

#[test]
fn poor_disturbance_rejection_tightens_gamma() {
    let req = nn1_no_decay();
    let t = DesignTargets::from_requirements(&req);
    // ‖T_zw‖∞ 30: r = (30 − 22)/20 = 0.4 → medium.
    for i in ITERS {
        let o = run(
            &req,
            &t,
            &[],
            Measurements {
                hinf_tzw: 30.0,
                ..good()
            },
            i,
        );
        assert_relative_eq!(
            ratio(&o, TargetField::GammaTarget),
            1.0 - step(i, Severity::Medium),
            max_relative = 1e-12
        );
        assert!(same(ratio(&o, TargetField::Alpha), 1.0));
    }
    // A floor above the new cap is lowered with it.
    let t2 = DesignTargets::new(Some(20.0), 18.0, 3.9 / 16.0, 0.1).unwrap();
    let o = run(
        &req,
        &t2,
        &[],
        Measurements {
            hinf_tzw: 30.0,
            ..good()
        },
        5,
    );
    assert!(same(
        o.after.gamma_min(),
        GAMMA_CAP_FRACTION * o.after.gamma_target().unwrap()
    ));
    assert!(o.after.gamma_min() < 18.0);
}

#[test]
fn infeasible_at_the_decay_bound_moves_the_design_alpha_below_it_but_not_the_requirement() {
    // AC5 (docs/experiment.md): the decay region at α_req = 1.054 has no solution. With α
    // at the decay-rate bound, the second failure in a row lowers the *design* α below
    // it; the requirement keeps its value and stays checked.
    let req = Requirements::from_json(
        r#"{"h_infinity_norm": {"target": 1.2e5}, "decay_rate": {"target": 1.054}}"#,
    )
    .unwrap();
    let t = DesignTargets::from_requirements(&req);
    assert_relative_eq!(t.alpha(), 1.054, max_relative = 1e-12);
    let fail = Measurements::failed(SynthesisStatus::Infeasible);
    let i = 2;
    let lim = Band::of(i).unwrap().max_change();
    let o = run(&req, &t, std::slice::from_ref(&fail), fail.clone(), i);
    assert_relative_eq!(
        ratio(&o, TargetField::Alpha),
        1.0 - lim,
        max_relative = 1e-12
    );
    assert!(o.after.alpha() < req.decay_rate().unwrap().bound());
    assert!(o.after.relaxations().is_empty());
    assert!(o.p.requirement_relaxations.is_empty());
}

#[test]
fn infeasible_synthesis_relaxes_gamma_first_then_alpha_then_x() {
    let req = nn1_no_decay();
    let t = DesignTargets::from_requirements(&req);
    let fail = Measurements::failed(SynthesisStatus::Infeasible);
    for i in ITERS {
        let lim = Band::of(i).unwrap().max_change();
        let o = run(&req, &t, &[], fail.clone(), i);
        assert_relative_eq!(
            ratio(&o, TargetField::GammaTarget),
            1.0 + lim,
            max_relative = 1e-12
        );
        assert!(same(ratio(&o, TargetField::Alpha), 1.0));
        let o = run(&req, &t, std::slice::from_ref(&fail), fail.clone(), i);
        assert_relative_eq!(
            ratio(&o, TargetField::GammaTarget),
            1.0 + lim,
            max_relative = 1e-12
        );
        assert_relative_eq!(
            ratio(&o, TargetField::Alpha),
            1.0 - lim,
            max_relative = 1e-12
        );
        assert!(same(ratio(&o, TargetField::XMinEig), 1.0));
        let o = run(&req, &t, &[fail.clone(), fail.clone()], fail.clone(), i);
        assert_relative_eq!(
            ratio(&o, TargetField::XMinEig),
            1.0 - lim,
            max_relative = 1e-12
        );
    }
    // After max_consecutive_failures (4) failures in a row: stop.
    let o = run(
        &req,
        &t,
        &[fail.clone(), fail.clone(), fail.clone(), fail.clone()],
        fail.clone(),
        6,
    );
    assert_eq!(o.p.stop, Some(StopReason::NothingToAdjust));
    // Without γ_target, the first failure already lowers α.
    let r2 = Requirements::from_json(r#"{"settling_time": {"target": 5.0}}"#).unwrap();
    let t2 = DesignTargets::from_requirements(&r2);
    let o = run(&r2, &t2, &[], fail, 2);
    assert_relative_eq!(ratio(&o, TargetField::Alpha), 0.9, max_relative = 1e-12);
}

#[test]
fn unstable_loop_raises_alpha() {
    let req = nn1_no_decay();
    let t = DesignTargets::from_requirements(&req);
    for i in ITERS {
        let o = run(
            &req,
            &t,
            &[],
            Measurements {
                stable: false,
                max_re_eig: 0.1,
                ..good()
            },
            i,
        );
        assert_relative_eq!(
            ratio(&o, TargetField::Alpha),
            1.0 + Band::of(i).unwrap().max_change(),
            max_relative = 1e-12
        );
    }
}

#[test]
fn focus_in_band_1_trade_off_later() {
    let req = nn1_no_decay();
    let t = DesignTargets::from_requirements(&req);
    // Overshoot (high priority, critical) and H∞ (high, medium) and settling (medium, low).
    let m = Measurements {
        overshoot_worst: 0.5,
        hinf_tzw: 30.0,
        settling_time_worst: 18.6,
        ..good()
    };
    let o = run(&req, &t, &[], m.clone(), 2);
    assert_eq!(
        o.p.target_updates.len(),
        1,
        "iterations 1–3 act on the top violation only"
    );
    assert!(ratio(&o, TargetField::Alpha) < 1.0);
    for i in [5, 9] {
        let o = run(&req, &t, &[], m.clone(), i);
        assert!(
            ratio(&o, TargetField::Alpha) < 1.0,
            "overshoot outranks settling: damping"
        );
        assert!(
            ratio(&o, TargetField::GammaTarget) < 1.0,
            "and H∞ is addressed too"
        );
    }
    // When settling outranks overshoot, α rises.
    let r2 = Requirements::from_json(
        r#"{"settling_time": {"target": 16, "priority": "critical"},
            "overshoot": {"target": 0.1, "priority": "low"}}"#,
    )
    .unwrap();
    let t2 = DesignTargets::from_requirements(&r2);
    let o = run(
        &r2,
        &t2,
        &[],
        Measurements {
            overshoot_worst: 0.5,
            settling_time_worst: 17.0,
            ..good()
        },
        5,
    );
    assert!(ratio(&o, TargetField::Alpha) > 1.0);
}

#[test]
fn blocked_direction_falls_back() {
    // NN1 with its decay requirement: α = 0.25 is already at the decay bound, so the
    // overshoot cannot lower it; the next violation (decay, medium) raises it instead.
    let req = nn1();
    let t = DesignTargets::from_requirements(&req);
    let m = Measurements {
        overshoot_worst: 0.939,
        settling_time_worst: 18.6,
        max_re_eig: -0.21,
        gamma: 14.64,
        ..good()
    };
    for i in [2, 5] {
        let o = run(&req, &t, &[], m.clone(), i);
        // Overshoot (high priority) ranks first; with α blocked it bounds cond(X) instead.
        assert_eq!(o.after.condition_bound(), Some(CONDITION_START));
        assert!(same(ratio(&o, TargetField::Alpha), 1.0));
        assert!(
            o.p.rationale.contains("decay-rate bound"),
            "{}",
            o.p.rationale
        );
        // And the paper's γ_min = 18 (critical overshoot: hist 146.4, capped at 18).
        assert_relative_eq!(o.after.gamma_min(), 18.0, max_relative = 1e-12);
    }
}

#[test]
fn relaxation_of_persistent_violations_from_iteration_8() {
    let req = nn1_no_decay();
    let t = DesignTargets::from_requirements(&req);
    let m = Measurements {
        settling_time_worst: 18.6,
        overshoot_worst: 0.2,
        ..good()
    };
    let mut excess_fall = Vec::new();
    // Keep the excess falling so the no-improvement stop does not trigger.
    for (k, ts) in [25.0, 22.0, 20.0].into_iter().enumerate() {
        excess_fall.push(Measurements {
            settling_time_worst: ts,
            overshoot_worst: 0.2 + 0.1 * (2 - k) as f64,
            ..good()
        });
    }
    let o = run(&req, &t, &excess_fall, m.clone(), 9);
    let rel = &o.p.requirement_relaxations;
    // Overshoot (high priority): any band-3 step (≥ 20 %) is capped by the 10 % total
    // allowance: 0.1 → 0.11. Settling (medium): r = 0.0375 → low, s = 0.2: 16 → 19.2,
    // below the 25 % allowance 20.
    let ts = rel
        .iter()
        .find(|r| r.requirement == RequirementKind::SettlingTime)
        .unwrap();
    assert_relative_eq!(ts.target, 19.2, max_relative = 1e-12);
    let os = rel
        .iter()
        .find(|r| r.requirement == RequirementKind::Overshoot)
        .unwrap();
    assert_relative_eq!(os.target, 0.11, max_relative = 1e-12);
    assert_eq!(o.after.relaxations().len(), 2);
    // Not before iteration 8, and never for a critical requirement.
    assert!(run(&req, &t, &excess_fall, m.clone(), 7)
        .p
        .requirement_relaxations
        .is_empty());
    let rc =
        Requirements::from_json(r#"{"settling_time": {"target": 16, "priority": "critical"}}"#)
            .unwrap();
    let tc = DesignTargets::from_requirements(&rc);
    assert!(run(&rc, &tc, &excess_fall, m, 9)
        .p
        .requirement_relaxations
        .is_empty());
}

#[test]
fn stops() {
    let req = nn1();
    let t = DesignTargets::from_requirements(&req);
    assert_eq!(
        run(&req, &t, &[], good(), 3).p.stop,
        Some(StopReason::RequirementsMet)
    );
    let o = run(
        &req,
        &t,
        &[],
        Measurements {
            overshoot_worst: 0.5,
            ..good()
        },
        10,
    );
    assert_eq!(o.p.stop, Some(StopReason::IterationLimit));
    assert!(o.p.target_updates.is_empty());
    // The paper's NN1 iteration 5: only overshoot left (34.2 %), settling 15.9 s and decay
    // 0.31 met, α at the decay bound 0.25, floor at its cap 18: nothing can help.
    // With cond(X) not yet bounded, the overshoot first bounds it, then tightens it by
    // a factor 3 per step; at κ = CONDITION_MIN nothing is left.
    let t5 = DesignTargets::new(Some(20.0), 18.0, 0.25, 0.1).unwrap();
    let m5_ = Measurements {
        overshoot_worst: 0.342,
        settling_time_worst: 15.9,
        max_re_eig: -0.31,
        gamma: 18.0,
        ..good()
    };
    let o = run(&req, &t5, &[], m5_.clone(), 5);
    assert_eq!(o.after.condition_bound(), Some(CONDITION_START));
    let o2 = run(&req, &o.after, &[], m5_, 5);
    assert_relative_eq!(
        o2.after.condition_bound().unwrap(),
        CONDITION_START / 3.0,
        max_relative = 1e-12
    );
    let set_kappa = Proposal {
        target_updates: vec![TargetUpdate {
            field: TargetField::ConditionBound,
            value: CONDITION_MIN,
            reason: "test".into(),
        }],
        ..Proposal::default()
    };
    let t5 = apply(&t5, &set_kappa, &req, 5).unwrap().targets;
    let m5 = Measurements {
        overshoot_worst: 0.342,
        settling_time_worst: 15.9,
        max_re_eig: -0.31,
        gamma: 18.0,
        ..good()
    };
    let o = run(&req, &t5, &[], m5, 5);
    assert_eq!(o.p.stop, Some(StopReason::NothingToAdjust));
    assert!(o.p.stop.unwrap().accepts_best_design());
    // No improvement over 3 designs: the same overshoot four times.
    let r = nn1_no_decay();
    let tr = DesignTargets::from_requirements(&r);
    let os = Measurements {
        overshoot_worst: 0.5,
        ..good()
    };
    let o = run(
        &r,
        &tr,
        &[os.clone(), os.clone(), os.clone()],
        os.clone(),
        5,
    );
    assert_eq!(o.p.stop, Some(StopReason::NoImprovement));
    // Improving overshoot (NN1-like 93.9 → 58.3 %): keep going.
    let hist: Vec<_> = [0.939, 0.842, 0.721]
        .iter()
        .map(|&x| Measurements {
            overshoot_worst: x,
            ..good()
        })
        .collect();
    let o = run(
        &r,
        &tr,
        &hist,
        Measurements {
            overshoot_worst: 0.583,
            ..good()
        },
        4,
    );
    assert_eq!(o.p.stop, None);
}

#[test]
fn bad_iteration_and_options_are_errors() {
    let req = nn1();
    let t = DesignTargets::from_requirements(&req);
    let mem = DesignMemory::new();
    let h = HeuristicAdapter::default();
    assert!(matches!(
        h.propose(&req, &t, &[], &mem, 0),
        Err(AdaptError::InvalidIteration { .. })
    ));
    let bad = HeuristicOptions {
        min_improvement: 1.5,
        ..HeuristicOptions::default()
    };
    assert!(matches!(
        HeuristicAdapter::new(bad),
        Err(AdaptError::InvalidOption {
            option: "min_improvement",
            ..
        })
    ));
}

/// A window longer than the memory can hold could never fire; `usize::MAX` used to pass
/// validation and overflow `w + 1` in the stagnation test.
#[test]
fn stagnation_window_beyond_the_memory_is_refused() {
    for w in [MEMORY_CAPACITY, usize::MAX] {
        let bad = HeuristicOptions {
            stagnation_window: w,
            ..HeuristicOptions::default()
        };
        let e = HeuristicAdapter::new(bad.clone()).unwrap_err();
        assert!(
            matches!(
                e,
                AdaptError::InvalidOption {
                    option: "stagnation_window",
                    ..
                }
            ),
            "{e:?}"
        );
        assert!(e.to_string().contains("`stagnation_window`"), "{e}");
        // `propose` validates too, for options set after construction.
        let req = nn1();
        let t = DesignTargets::from_requirements(&req);
        let h = HeuristicAdapter { options: bad };
        assert!(matches!(
            h.propose(&req, &t, &[], &DesignMemory::new(), 1),
            Err(AdaptError::InvalidOption {
                option: "stagnation_window",
                ..
            })
        ));
    }
}

/// The largest valid window, with a settling violation at iteration 1 and one design in
/// memory: no stop for stagnation, and the usual settling step (α up by the band-1 low
/// step, as in `settling_raises_alpha`).
#[test]
fn largest_stagnation_window_proposes_without_stopping() {
    let req = nn1_no_decay();
    let t = DesignTargets::from_requirements(&req);
    let mut mem = DesignMemory::new();
    let m = Measurements {
        settling_time_worst: 18.6,
        ..good()
    };
    mem.push(DesignRecord::checked(1, t.clone(), m, &req))
        .unwrap();
    let v = mem.last().unwrap().violations.clone();
    assert_eq!(v.len(), 1);
    let h = HeuristicAdapter::new(HeuristicOptions {
        stagnation_window: MEMORY_CAPACITY - 1,
        ..HeuristicOptions::default()
    })
    .unwrap();
    let p = h.propose(&req, &t, &v, &mem, 1).unwrap();
    assert_eq!(p.stop, None);
    let a = apply_with_floor(&t, &p, &req, &v, mem.last_feasible_gamma(), 1).unwrap();
    assert_relative_eq!(
        a.targets.alpha() / t.alpha(),
        1.0 + step(1, Severity::Low),
        max_relative = 1e-12
    );
}

fn meas() -> impl Strategy<Value = Measurements> {
    (
        prop_oneof![
            16 => Just(SynthesisStatus::Optimal),
            1 => Just(SynthesisStatus::Inaccurate),
            2 => Just(SynthesisStatus::Infeasible),
            1 => Just(SynthesisStatus::Failed)
        ],
        proptest::bool::weighted(0.95),
        0.01f64..2.0,
        1.0f64..50.0,
        1.0f64..60.0,
        1.0f64..40.0,
        0.0f64..2.0,
        prop_oneof![9 => Just(0usize), 1 => 1usize..5],
    )
        .prop_map(|(s, stable, decay, g, h, ts, os, ns)| {
            if !s.has_design() {
                return Measurements::failed(s);
            }
            Measurements {
                synthesis: s,
                stable,
                max_re_eig: if stable { -decay } else { decay },
                gamma: g,
                hinf_tzw: g,
                hinf_disturbance: h,
                settling_time_worst: ts,
                settling_time_median: ts / 2.0,
                overshoot_worst: os,
                overshoot_median: os / 2.0,
                not_settled: ns,
            }
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// The whole deterministic loop on random measurements: every heuristic proposal
    /// passes the guardrails untouched and the targets keep their invariants.
    #[test]
    fn heuristic_proposals_pass_the_guardrails(ms in proptest::collection::vec(meas(), 1..10), nn in proptest::bool::ANY) {
        let req = if nn { nn1() } else { nn1_no_decay() };
        let h = HeuristicAdapter::default();
        let mut t = DesignTargets::from_requirements(&req);
        let mut mem = DesignMemory::new();
        for (k, m) in ms.into_iter().enumerate() {
            let i = k as u32 + 1;
            mem.push(DesignRecord::checked(k as u32, t.clone(), m, &req)).unwrap();
            let v = mem.last().unwrap().violations.clone();
            let p = h.propose(&req, &t, &v, &mem, i).unwrap();
            if p.stop.is_some() {
                prop_assert!(p.target_updates.is_empty() && p.requirement_relaxations.is_empty());
                break;
            }
            let a = apply_with_floor(&t, &p, &req, &v, mem.last_feasible_gamma(), i).unwrap();
            prop_assert!(a.rejected.is_empty(), "{:?}", a.rejected);
            prop_assert!(a.clamped.is_empty(), "{:?}", a.clamped);
            let n = &a.targets;
            let gt = n.gamma_target().unwrap();
            prop_assert!(n.gamma_min() <= GAMMA_CAP_FRACTION * gt);
            prop_assert!(n.alpha() > 0.0 && n.alpha().is_finite());
            prop_assert!(n.x_min_eig() > 0.0);
            t = a.targets;
        }
    }
}
