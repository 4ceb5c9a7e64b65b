//! Guardrails: unit cases and a property test with adversarial proposals.

use crate::common::*;
use approx::assert_relative_eq;
use proptest::prelude::*;
use s2c_adapt::*;

fn upd(field: TargetField, value: f64) -> TargetUpdate {
    TargetUpdate {
        field,
        value,
        reason: "test".into(),
    }
}

fn relax(requirement: RequirementKind, target: f64) -> RelaxationRequest {
    RelaxationRequest {
        requirement,
        target,
        reason: "test".into(),
    }
}

fn prop(u: Vec<TargetUpdate>, r: Vec<RelaxationRequest>) -> Proposal {
    Proposal {
        target_updates: u,
        requirement_relaxations: r,
        ..Proposal::default()
    }
}

#[test]
fn values_are_checked_and_clamped_by_band() {
    let req = nn1();
    let t = DesignTargets::from_requirements(&req); // γ_t 20, α 0.25, x 0.1
    let a = apply(
        &t,
        &prop(
            vec![
                upd(TargetField::GammaTarget, f64::NAN),
                upd(TargetField::Alpha, -1.0),
                upd(TargetField::XMinEig, 0.0),
            ],
            vec![],
        ),
        &req,
        1,
    )
    .unwrap();
    let rules: Vec<_> = a.rejected.iter().map(|r| r.rule).collect();
    assert_eq!(
        rules,
        vec![Rule::NotFinite, Rule::NonPositive, Rule::NonPositive]
    );
    assert_eq!(a.targets.gamma_target(), t.gamma_target());
    // Band limits 10 %, 20 %, 40 % at iterations 3, 4 and 8.
    for (i, lim) in [(3, 0.1), (4, 0.2), (8, 0.4)] {
        let a = apply(
            &t,
            &prop(vec![upd(TargetField::Alpha, 1e6)], vec![]),
            &req,
            i,
        )
        .unwrap();
        assert_relative_eq!(a.targets.alpha(), 0.25 * (1.0 + lim), max_relative = 1e-15);
        assert_eq!(a.clamped[0].rule, Rule::ChangeLimit);
        let a = apply(
            &t,
            &prop(vec![upd(TargetField::Alpha, 1e-9)], vec![]),
            &req,
            i,
        )
        .unwrap();
        assert_relative_eq!(a.targets.alpha(), 0.25 * (1.0 - lim), max_relative = 1e-15);
    }
    // Within the band: applied as proposed, recorded with the reason.
    let a = apply(
        &t,
        &prop(vec![upd(TargetField::Alpha, 0.26)], vec![]),
        &req,
        2,
    )
    .unwrap();
    assert!(same(a.targets.alpha(), 0.26));
    assert!(a.clamped.is_empty() && a.rejected.is_empty());
    let c = a.targets.history().last().unwrap();
    assert_eq!((c.field, c.iteration), (TargetField::Alpha, 2));
    assert!(same(c.old.unwrap(), 0.25) && same(c.new.unwrap(), 0.26));
    assert!(matches!(
        apply(&t, &Proposal::default(), &req, 0),
        Err(AdaptError::InvalidIteration { .. })
    ));
}

#[test]
fn gamma_floor_wins_and_cap_follows_target() {
    let req = nn1();
    let t0 = DesignTargets::new(Some(20.0), 18.0, 0.25, 0.1).unwrap();
    // Lowering the floor by proposal: rejected.
    let a = apply(
        &t0,
        &prop(vec![upd(TargetField::GammaMin, 1.0)], vec![]),
        &req,
        2,
    )
    .unwrap();
    assert_eq!(a.rejected[0].rule, Rule::GammaFloor);
    assert!(same(a.targets.gamma_min(), 18.0));
    // Raising it above the cap: the floor is already at the cap, nothing moves.
    let a = apply(
        &t0,
        &prop(vec![upd(TargetField::GammaMin, 19.0)], vec![]),
        &req,
        2,
    )
    .unwrap();
    assert_eq!(a.rejected[0].rule, Rule::GammaCap);
    // Lowering γ_target 10 % lowers the floor to the new cap 0.9 · 18 = 16.2.
    let a = apply(
        &t0,
        &prop(vec![upd(TargetField::GammaTarget, 18.0)], vec![]),
        &req,
        2,
    )
    .unwrap();
    assert!(same(a.targets.gamma_target().unwrap(), 18.0));
    assert!(same(a.targets.gamma_min(), GAMMA_CAP_FRACTION * 18.0));
    let h = a.targets.history();
    assert_eq!(h[h.len() - 1].field, TargetField::GammaMin);
    assert!(h[h.len() - 1].reason.contains("cap"));
    // γ_min raise from 0: limited to ℓ · γ_target per iteration, then to the cap.
    let t1 = DesignTargets::new(Some(20.0), 0.0, 0.25, 0.1).unwrap();
    let a = apply(
        &t1,
        &prop(vec![upd(TargetField::GammaMin, 15.0)], vec![]),
        &req,
        1,
    )
    .unwrap();
    assert_relative_eq!(a.targets.gamma_min(), 2.0, max_relative = 1e-15);
    assert_eq!(a.clamped[0].rule, Rule::ChangeLimit);
    let t2 = DesignTargets::new(Some(20.0), 15.0, 0.25, 0.1).unwrap();
    let a = apply(
        &t2,
        &prop(vec![upd(TargetField::GammaMin, 40.0)], vec![]),
        &req,
        9,
    )
    .unwrap();
    assert!(same(a.targets.gamma_min(), 18.0));
    assert_eq!(a.clamped[0].rule, Rule::GammaCap);
    // No γ_target: γ_target and γ_min cannot be switched on by a proposal.
    let r2 = Requirements::from_json(r#"{"overshoot": {"target": 0.1}}"#).unwrap();
    let t3 = DesignTargets::from_requirements(&r2);
    let a = apply(
        &t3,
        &prop(
            vec![
                upd(TargetField::GammaTarget, 5.0),
                upd(TargetField::GammaMin, 1.0),
                upd(TargetField::Alpha, 1.0),
            ],
            vec![],
        ),
        &r2,
        5,
    )
    .unwrap();
    assert!(a.rejected.iter().all(|r| r.rule == Rule::Inactive));
    assert_eq!(a.rejected.len(), 3);
    // Duplicates: the first wins.
    let a = apply(
        &t0,
        &prop(
            vec![upd(TargetField::Alpha, 0.26), upd(TargetField::Alpha, 0.24)],
            vec![],
        ),
        &req,
        2,
    )
    .unwrap();
    assert!(same(a.targets.alpha(), 0.26));
    assert_eq!(a.rejected[0].rule, Rule::Duplicate);
}

#[test]
fn relaxations_follow_priority() {
    let req = Requirements::from_json(
        r#"{"h_infinity_norm": {"target": 20, "priority": "critical"},
            "settling_time": {"target": 16, "priority": "medium", "slack": 2},
            "overshoot": {"target": 0.1, "priority": "low"},
            "decay_rate": {"target": 0.25, "priority": "high"}}"#,
    )
    .unwrap();
    let t = DesignTargets::from_requirements(&req);
    let a = apply(
        &t,
        &prop(
            vec![],
            vec![
                relax(RequirementKind::HInfinityNorm, 21.0),
                relax(RequirementKind::SettlingTime, 17.0),
                relax(RequirementKind::DecayRate, 0.3),
            ],
        ),
        &req,
        2,
    )
    .unwrap();
    assert_eq!(a.rejected.len(), 2);
    assert_eq!(a.rejected[0].rule, Rule::CriticalPriority);
    assert_eq!(a.rejected[1].rule, Rule::NotARelaxation); // 0.3 > 0.25 tightens a lower bound
    assert_eq!(a.relaxations.len(), 1);
    let r = &a.relaxations[0];
    assert_eq!(
        (r.requirement, r.priority),
        (RequirementKind::SettlingTime, Priority::Medium)
    );
    assert!(same(r.original, 16.0) && same(r.old, 16.0) && same(r.new, 17.0));
    assert_eq!(a.targets.relaxations(), &a.relaxations[..]);
    // Medium allows 25 % in total: 16 → at most 20, in band steps of 40 % (iteration 9).
    let mut t = a.targets;
    let mut news = Vec::new();
    for i in 8..=10 {
        let a = apply(
            &t,
            &prop(vec![], vec![relax(RequirementKind::SettlingTime, 100.0)]),
            &req,
            i,
        )
        .unwrap();
        news.push(a.relaxations.first().map(|r| r.new));
        if let Some(rj) = a.rejected.first() {
            assert_eq!(rj.rule, Rule::RelaxationLimit);
        }
        t = a.targets;
    }
    assert_eq!(news[0].map(|x| x.to_bits()), Some(20.0f64.to_bits()));
    assert_eq!(news[1], None); // allowance used up
                               // Decay rate (high): at most 10 % lower, 0.25 → 0.225.
    let a = apply(
        &t,
        &prop(vec![], vec![relax(RequirementKind::DecayRate, 0.01)]),
        &req,
        9,
    )
    .unwrap();
    assert_relative_eq!(a.relaxations[0].new, 0.225, max_relative = 1e-15);
    assert_eq!(a.clamped[0].rule, Rule::RelaxationLimit);
    // A relaxed overshoot must stay a fraction below 1; an unknown requirement is rejected.
    let r2 = Requirements::from_json(
        r#"{"overshoot": {"target": 0.8, "priority": "low", "slack": 0.0}}"#,
    )
    .unwrap();
    let t2 = DesignTargets::from_requirements(&r2);
    let a = apply(
        &t2,
        &prop(
            vec![],
            vec![
                relax(RequirementKind::Overshoot, 1.1),
                relax(RequirementKind::DecayRate, 0.1),
            ],
        ),
        &r2,
        9,
    )
    .unwrap();
    // 1.1 is within the band (0.8 · 1.4) and the low allowance (0.8 · 1.5) but ≥ 1.
    assert_eq!(a.rejected[0].rule, Rule::InvalidRequirement);
    assert_eq!(a.rejected[1].rule, Rule::UnknownRequirement);
    // The relaxed requirements are valid and reported; check stays on the originals.
    assert!(req.relaxed(t.relaxations()).is_ok());
}

// ---- property test -------------------------------------------------------------------

#[derive(Debug, Clone)]
enum Val {
    Abs(f64),
    Rel(f64),
}

fn val() -> impl Strategy<Value = Val> {
    prop_oneof![
        Just(Val::Abs(f64::NAN)),
        Just(Val::Abs(f64::INFINITY)),
        Just(Val::Abs(f64::NEG_INFINITY)),
        Just(Val::Abs(0.0)),
        Just(Val::Abs(-0.0)),
        Just(Val::Abs(1e300)),
        Just(Val::Abs(1e-300)),
        Just(Val::Abs(f64::MAX)),
        Just(Val::Abs(f64::MIN_POSITIVE)),
        (-1e3f64..1e3).prop_map(Val::Abs),
        (0.0f64..3.0).prop_map(Val::Rel),
        (0.9f64..1.1).prop_map(Val::Rel),
    ]
}

fn field() -> impl Strategy<Value = TargetField> {
    prop_oneof![
        Just(TargetField::GammaTarget),
        Just(TargetField::GammaMin),
        Just(TargetField::Alpha),
        Just(TargetField::XMinEig)
    ]
}

fn kind() -> impl Strategy<Value = RequirementKind> {
    prop_oneof![
        Just(RequirementKind::HInfinityNorm),
        Just(RequirementKind::SettlingTime),
        Just(RequirementKind::Overshoot),
        Just(RequirementKind::DecayRate)
    ]
}

fn priority() -> impl Strategy<Value = Option<Priority>> {
    proptest::option::of(prop_oneof![
        Just(Priority::Low),
        Just(Priority::Medium),
        Just(Priority::High),
        Just(Priority::Critical)
    ])
}

type RawProposal = (Vec<(TargetField, Val)>, Vec<(RequirementKind, Val)>);

fn raw_proposal() -> impl Strategy<Value = RawProposal> {
    (
        proptest::collection::vec((field(), val()), 0..6),
        proptest::collection::vec((kind(), val()), 0..4),
    )
}

fn requirements() -> impl Strategy<Value = Requirements> {
    (
        proptest::option::weighted(0.8, (1.0f64..100.0, priority())),
        proptest::option::of((1.0f64..30.0, priority())),
        proptest::option::of((0.01f64..0.5, priority())),
        proptest::option::of((0.05f64..2.0, priority())),
    )
        .prop_filter_map("at least one requirement", |(h, s, o, d)| {
            let mut v = Vec::new();
            if let Some((t, p)) = h {
                v.push(Requirement::new(RequirementKind::HInfinityNorm, t, p, None).unwrap());
            }
            if let Some((t, p)) = s {
                v.push(Requirement::new(RequirementKind::SettlingTime, t, p, None).unwrap());
            }
            if let Some((t, p)) = o {
                v.push(Requirement::new(RequirementKind::Overshoot, t, p, None).unwrap());
            }
            if let Some((t, p)) = d {
                v.push(Requirement::new(RequirementKind::DecayRate, t, p, None).unwrap());
            }
            Requirements::new(v).ok()
        })
}

fn materialise(raw: &RawProposal, t: &DesignTargets, req: &Requirements) -> Proposal {
    let base_t = |f: TargetField| {
        t.get(f)
            .filter(|x| *x > 0.0)
            .or(t.gamma_target())
            .unwrap_or(1.0)
    };
    let base_r = |k: RequirementKind| t.relaxed_target(k, req).unwrap_or(1.0);
    let v = |x: &Val, b: f64| match x {
        Val::Abs(a) => *a,
        Val::Rel(r) => b * r,
    };
    Proposal {
        target_updates: raw
            .0
            .iter()
            .map(|(f, x)| upd(*f, v(x, base_t(*f))))
            .collect(),
        requirement_relaxations: raw
            .1
            .iter()
            .map(|(k, x)| relax(*k, v(x, base_r(*k))))
            .collect(),
        ..Proposal::default()
    }
}

fn check_invariants(t: &DesignTargets) -> std::result::Result<(), TestCaseError> {
    if let Some(g) = t.gamma_target() {
        prop_assert!(g.is_finite() && g > 0.0, "gamma_target {g}");
        prop_assert!(
            t.gamma_min() <= GAMMA_CAP_FRACTION * g,
            "gamma_min {} > cap",
            t.gamma_min()
        );
    } else {
        prop_assert!(same(t.gamma_min(), 0.0));
    }
    prop_assert!(t.gamma_min().is_finite() && t.gamma_min() >= 0.0);
    prop_assert!(t.alpha().is_finite() && t.alpha() >= 0.0);
    prop_assert!(t.x_min_eig().is_finite() && t.x_min_eig() > 0.0);
    // Deserialising checks these invariants too, so whatever the guardrails produce must
    // read back, equal (history and relaxations included).
    let text = serde_json::to_string(t).unwrap();
    let back: DesignTargets =
        serde_json::from_str(&text).map_err(|e| TestCaseError::fail(format!("{e}: {text}")))?;
    prop_assert_eq!(&back, t);
    Ok(())
}

/// Identity of a proposal item, with NaN equal to itself (derived `==` is not).
fn is_item(p: &ProposedUpdate, q: &ProposedUpdate) -> bool {
    match (p, q) {
        (ProposedUpdate::Target(a), ProposedUpdate::Target(b)) => {
            a.field == b.field && same(a.value, b.value)
        }
        (ProposedUpdate::Relaxation(a), ProposedUpdate::Relaxation(b)) => {
            a.requirement == b.requirement && same(a.target, b.target)
        }
        _ => false,
    }
}

fn within(old: f64, new: f64, lim: f64) -> bool {
    (new - old).abs() <= lim * old * (1.0 + 2.0 * CHANGE_TOLERANCE)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    /// Random, adversarial proposals (NaN, ±∞, 0, negative, huge, tiny, duplicates) over
    /// a few iterations: the result always satisfies the invariants; every rejection names
    /// the rule that a bad value breaks; relaxations respect priorities.
    #[test]
    fn guardrails_hold_under_adversarial_proposals(
        req in requirements(),
        start in 1u32..9,
        raws in proptest::collection::vec(raw_proposal(), 1..5),
    ) {
        let mut t = DesignTargets::from_requirements(&req);
        check_invariants(&t)?;
        for (k, raw) in raws.iter().enumerate() {
            let i = start + k as u32;
            let lim = Band::of(i).unwrap().max_change();
            let p = materialise(raw, &t, &req);
            let a = apply(&t, &p, &req, i).unwrap();
            let n = a.targets.clone();
            check_invariants(&n)?;
            // Change limits by band.
            for f in [TargetField::GammaTarget, TargetField::Alpha, TargetField::XMinEig] {
                match (t.get(f), n.get(f)) {
                    (Some(o), Some(x)) if o > 0.0 => prop_assert!(within(o, x, lim), "{f}: {o} -> {x} beyond {lim}"),
                    (o, x) => prop_assert_eq!(o.map(f64::to_bits), x.map(f64::to_bits), "inactive {} moved", f),
                }
            }
            if let Some(gt) = n.gamma_target() {
                let (o, x) = (t.gamma_min(), n.gamma_min());
                if x < o {
                    // Only the cap lowers the floor.
                    prop_assert!(same(x, GAMMA_CAP_FRACTION * gt), "floor lowered {o} -> {x} without the cap");
                } else {
                    prop_assert!(x - o <= lim * gt * (1.0 + 2.0 * CHANGE_TOLERANCE), "floor raised {o} -> {x} beyond {lim}·{gt}");
                }
            }
            // Every item is accounted for; bad values are rejected with the right rule.
            for u in &p.target_updates {
                let rej = a.rejected.iter().find(|r| is_item(&r.update, &ProposedUpdate::Target(u.clone())));
                if !u.value.is_finite() {
                    prop_assert!(rej.is_some_and(|r| r.rule == Rule::NotFinite || r.rule == Rule::Duplicate), "{u:?} not rejected as not finite");
                } else if u.value <= 0.0 {
                    prop_assert!(rej.is_some_and(|r| r.rule == Rule::NonPositive || r.rule == Rule::Duplicate), "{u:?} not rejected as non-positive");
                }
            }
            for r in &p.requirement_relaxations {
                let rej = a.rejected.iter().find(|x| is_item(&x.update, &ProposedUpdate::Relaxation(r.clone())));
                let critical = req.get(r.requirement).is_some_and(|q| q.priority() == Priority::Critical);
                if req.get(r.requirement).is_none() {
                    prop_assert!(rej.is_some_and(|x| x.rule == Rule::UnknownRequirement || x.rule == Rule::Duplicate));
                } else if !r.target.is_finite() {
                    prop_assert!(rej.is_some_and(|x| x.rule == Rule::NotFinite || x.rule == Rule::Duplicate));
                } else if r.target <= 0.0 {
                    prop_assert!(rej.is_some_and(|x| x.rule == Rule::NonPositive || x.rule == Rule::Duplicate));
                } else if critical {
                    prop_assert!(rej.is_some_and(|x| x.rule == Rule::CriticalPriority || x.rule == Rule::Duplicate));
                }
            }
            prop_assert!(a.rejected.len() + a.clamped.len() <= p.target_updates.len() + p.requirement_relaxations.len());
            // Relaxations: never critical, within the per-step band and the priority's total.
            for r in &a.relaxations {
                let q = req.get(r.requirement).unwrap();
                prop_assert!(q.priority() != Priority::Critical);
                prop_assert!(within(r.old, r.new, lim));
                let total = (r.new - r.original).abs() / r.original;
                prop_assert!(total <= q.priority().max_relaxation() * (1.0 + 1e-12), "{r:?}");
                if r.requirement.is_lower_bound() {
                    prop_assert!(r.new < r.old);
                } else {
                    prop_assert!(r.new > r.old);
                }
            }
            prop_assert!(req.relaxed(n.relaxations()).is_ok());
            t = n;
        }
    }
}

#[test]
fn condition_bound_moves_by_a_factor_three_and_stays_at_least_one() {
    let req = nn1();
    let t = DesignTargets::from_requirements(&req);
    let set = |t: &DesignTargets, v: f64| {
        let p = Proposal {
            target_updates: vec![TargetUpdate {
                field: TargetField::ConditionBound,
                value: v,
                reason: "test".into(),
            }],
            ..Proposal::default()
        };
        apply(t, &p, &req, 2).unwrap()
    };
    // The first bound may be any κ ≥ 1.
    let a = set(&t, 50.0);
    assert_eq!(a.targets.condition_bound(), Some(50.0));
    assert!(a.clamped.is_empty() && a.rejected.is_empty());
    // Then a factor CONDITION_STEP = 3 per iteration, either way.
    let b = set(&a.targets, 2.0);
    assert_relative_eq!(
        b.targets.condition_bound().unwrap(),
        50.0 / 3.0,
        max_relative = 1e-12
    );
    assert_eq!(b.clamped[0].rule, Rule::ChangeLimit);
    let c = set(&a.targets, 1000.0);
    assert_relative_eq!(
        c.targets.condition_bound().unwrap(),
        150.0,
        max_relative = 1e-12
    );
    // cond(X) < 1 is impossible: rejected, naming the field.
    let d = set(&t, 0.5);
    assert_eq!(d.targets.condition_bound(), None);
    assert_eq!(d.rejected[0].rule, Rule::NonPositive);
    assert!(d.rejected[0].detail.contains("condition_bound"));
}

#[test]
fn a_declared_change_limit_widens_targets_only() {
    let req = nn1();
    let t = DesignTargets::from_requirements(&req); // α 0.25
                                                    // ℓ = 0.8 lets α go to 0.2× in iteration 1, where the band allows 10 %.
    let p = prop(
        vec![upd(TargetField::Alpha, 0.01)],
        vec![relax(RequirementKind::Overshoot, 0.2)],
    );
    let a = apply_within(&t, &p, &req, 1, Some(0.8)).unwrap();
    assert_relative_eq!(a.targets.alpha(), 0.25 * 0.2, max_relative = 1e-12);
    assert_eq!(
        a.clamped
            .iter()
            .filter(|c| c.rule == Rule::ChangeLimit)
            .count(),
        2
    );
    // Upward, a declared limit is the same factor on a log scale: 1 / (1 − 0.8) = 5×
    // (the band's rule would stop at 1.8×).
    let up = prop(vec![upd(TargetField::GammaTarget, 1000.0)], vec![]);
    let b = apply_within(&t, &up, &req, 1, Some(0.8)).unwrap();
    assert_relative_eq!(
        b.targets.gamma_target().unwrap(),
        20.0 * 5.0,
        max_relative = 1e-12
    );
    assert_eq!(b.clamped[0].rule, Rule::ChangeLimit);
    let c = apply(&t, &up, &req, 1).unwrap();
    assert_relative_eq!(
        c.targets.gamma_target().unwrap(),
        20.0 * 1.1,
        max_relative = 1e-12
    );
    // The relaxation keeps the band's 10 %: 0.1 → 0.11, whatever the declared limit.
    assert_eq!(a.relaxations.len(), 1);
    assert_relative_eq!(a.relaxations[0].new, 0.11, max_relative = 1e-12);
    // Without a declared limit it is `apply`.
    assert_eq!(
        apply_within(&t, &p, &req, 1, None).unwrap(),
        apply(&t, &p, &req, 1).unwrap()
    );
    // A limit that could step a knob to zero or below is refused, naming it.
    for bad in [0.0, 0.96, f64::NAN, -0.1] {
        let e = apply_within(&t, &p, &req, 1, Some(bad)).unwrap_err();
        assert!(e.to_string().contains("change_limit"), "{e}");
    }
}
