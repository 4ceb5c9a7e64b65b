//! Design memory: capacity, ordering, and best() on constructed histories.

use crate::common::*;
use approx::assert_relative_eq;
use s2c_adapt::*;

fn v(metric: Metric) -> Violation {
    Violation {
        metric,
        measured: 1.0,
        target: 1.0,
        slack: 0.0,
        excess: 1.0,
        severity: Severity::Medium,
        transient: false,
        priority: Some(Priority::High),
    }
}

fn rec(iteration: u32, gamma: f64, n_viol: usize) -> DesignRecord {
    let t = DesignTargets::from_requirements(&nn1());
    DesignRecord {
        iteration,
        targets: t,
        measurements: Measurements { gamma, ..good() },
        violations: (0..n_viol).map(|_| v(Metric::Overshoot)).collect(),
    }
}

fn failed(iteration: u32) -> DesignRecord {
    let t = DesignTargets::from_requirements(&nn1());
    let m = Measurements::failed(SynthesisStatus::Infeasible);
    DesignRecord::checked(iteration, t, m, &nn1())
}

fn memory(records: Vec<DesignRecord>) -> DesignMemory {
    let mut m = DesignMemory::new();
    for r in records {
        m.push(r).unwrap();
    }
    m
}

#[test]
fn fewest_violations_then_lowest_gamma() {
    let m = memory(vec![
        rec(0, 10.0, 2),
        rec(1, 18.0, 1),
        rec(2, 15.0, 1),
        rec(3, 12.0, 3),
    ]);
    assert_eq!(m.best().unwrap().iteration, 2);
    // The paper's NN1 table: iterations 4 and 5 both have 1 violation and γ = 18: the
    // earliest (4) wins the tie.
    let m = memory(vec![
        rec(0, 14.64, 2),
        rec(1, 18.0, 2),
        rec(4, 18.0, 1),
        rec(5, 18.0, 1),
    ]);
    assert_eq!(m.best().unwrap().iteration, 4);
}

#[test]
fn failed_and_unstable_designs_are_not_preferred() {
    // A failed synthesis has 1 violation but no gain: never best.
    let m = memory(vec![failed(0), rec(1, 30.0, 3)]);
    assert_eq!(m.best().unwrap().iteration, 1);
    assert!(memory(vec![failed(0), failed(1)]).best().is_none());
    assert!(DesignMemory::new().best().is_none());
    // An unstable loop loses to a stable one even with fewer violations.
    let mut u = rec(0, 5.0, 0);
    u.measurements.stable = false;
    u.violations = vec![v(Metric::Stability)];
    let m = memory(vec![u, rec(1, 30.0, 2)]);
    assert_eq!(m.best().unwrap().iteration, 1);
    // A design meeting everything.
    let m = memory(vec![rec(0, 10.0, 1), rec(1, 19.0, 0)]);
    assert!(m.best().unwrap().meets_requirements());
}

#[test]
fn capacity_order_and_helpers() {
    let mut m = DesignMemory::new();
    for i in 0..25 {
        m.push(rec(i, 10.0 + f64::from(i), 1)).unwrap();
    }
    assert_eq!(m.len(), MEMORY_CAPACITY);
    assert_eq!(m.iter().next().unwrap().iteration, 5);
    // The oldest designs are gone, so best() is the earliest kept with the lowest γ.
    assert_eq!(m.best().unwrap().iteration, 5);
    assert!(matches!(
        m.push(rec(24, 1.0, 0)),
        Err(AdaptError::IterationOrder {
            iteration: 24,
            last: 24
        })
    ));
    let m = memory(vec![rec(0, 14.64, 2), failed(1), failed(2)]);
    assert_eq!(m.consecutive_failures(), 2);
    assert!(same(m.last_feasible_gamma().unwrap(), 14.64));
    assert_eq!(memory(vec![failed(0)]).last_feasible_gamma(), None);
}

#[test]
fn equal_counts_are_decided_by_the_severity_sum_before_gamma() {
    // NN1 before the rule change (issue 14): iteration 0 with overshoot 95 % and γ 14.6
    // was delivered over iteration 8 with 25 % and γ 18, both a single violation. The
    // overshoot target is 0.1 with slack 0.05: r = (0.95 − 0.15)/0.1 = 8 and
    // (0.25 − 0.15)/0.1 = 1.
    let with_overshoot = |iteration: u32, gamma: f64, os: f64| {
        DesignRecord::checked(
            iteration,
            DesignTargets::from_requirements(&nn1()),
            Measurements {
                gamma,
                overshoot_worst: os,
                ..good()
            },
            &nn1(),
        )
    };
    let a = with_overshoot(0, 14.64, 0.95);
    let b = with_overshoot(8, 18.0, 0.25);
    assert_eq!(a.violations.len(), 1);
    assert_relative_eq!(a.excess_sum(), 8.0, max_relative = 1e-12);
    assert_relative_eq!(b.excess_sum(), 1.0, max_relative = 1e-12);
    let m = memory(vec![a.clone(), b]);
    assert_eq!(m.best().unwrap().iteration, 8);
    // A NaN excess never wins over a number.
    let mut nan = with_overshoot(9, 1.0, 0.5);
    nan.violations[0].excess = f64::NAN;
    assert!(nan.excess_sum().is_infinite());
    let m = memory(vec![a, nan]);
    assert_eq!(m.best().unwrap().iteration, 0);
}
