//! Design memory: the last 20 designs and the choice of the best one.
//!
//! If no design meets the requirements, the loop returns the best design (paper Algorithm
//! "S2C Iterative Design Pipeline", `SelectBestDesign`; docs/method.md §5). Among the stored
//! records whose synthesis produced a gain, [`DesignMemory::best`] minimises
//!
//! ```text
//!   (unstable?, number of violations, Σ r over the violations, γ, iteration)
//! ```
//!
//! lexicographically, with `r` the relative excess of docs/method.md §4: fewest
//! violations, then the smallest sum of their severities, then the lowest certified γ,
//! then the earliest iteration as a deterministic tie-break. (Fewest violations then
//! lowest γ, the earlier rule, delivered NN1's 95 % overshoot design although the loop had
//! found a 25 % one with the same single violation.) A record without a gain (failed
//! synthesis) is never "best", since there is nothing to emit, and a stable loop is
//! preferred over an unstable one whatever the counts. Floats are compared with
//! `f64::total_cmp`, so the order is total even for odd values (a NaN excess sorts last).
//!
//! # References
//! - docs/method.md §5 (memory of 20, best design).
//! - S2C paper (`s2c-paper.tex`), §"Iterative Loop" and Algorithm "S2C Iterative Design
//!   Pipeline".

use std::collections::VecDeque;

use serde::{Deserialize, Serialize};

use crate::check::{check, Measurements, Violation};
use crate::error::{AdaptError, Result};
use crate::requirements::Requirements;
use crate::targets::DesignTargets;

/// How many designs the memory keeps (paper, docs/method.md §5).
pub const MEMORY_CAPACITY: usize = 20;

/// One design as the loop saw it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DesignRecord {
    /// Iteration that produced the design (the paper's table starts at 0).
    pub iteration: u32,
    /// The targets the design was synthesised with.
    pub targets: DesignTargets,
    /// What was measured.
    pub measurements: Measurements,
    /// Violations against the original requirements.
    pub violations: Vec<Violation>,
}

impl DesignRecord {
    /// A record whose violations are computed by [`check`] against the original
    /// requirements.
    pub fn checked(
        iteration: u32,
        targets: DesignTargets,
        measurements: Measurements,
        requirements: &Requirements,
    ) -> Self {
        let violations = check(requirements, &measurements);
        Self {
            iteration,
            targets,
            measurements,
            violations,
        }
    }

    /// True when synthesis produced a gain.
    pub fn has_design(&self) -> bool {
        self.measurements.synthesis.has_design()
    }

    /// Σ r over the violations: the second key of [`DesignMemory::best`]. A NaN excess
    /// counts as +∞ so that it never looks better than a number.
    pub fn excess_sum(&self) -> f64 {
        crate::check::excess_sum(&self.violations)
    }

    /// The delivery order of docs/method.md §5 without the iteration tie-break: an unstable
    /// loop (a record without a gain counts as one) after a stable one, then fewer
    /// violations, then a smaller [`Self::excess_sum`], then a lower γ.
    pub fn delivery_cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.measurements
            .is_unstable()
            .cmp(&other.measurements.is_unstable())
            .then(self.violations.len().cmp(&other.violations.len()))
            .then(self.excess_sum().total_cmp(&other.excess_sum()))
            .then(self.measurements.gamma.total_cmp(&other.measurements.gamma))
    }

    /// True when the design meets every requirement.
    pub fn meets_requirements(&self) -> bool {
        self.has_design() && self.violations.is_empty()
    }
}

/// A bounded history of designs, oldest first.
///
/// Deserialising checks what [`DesignMemory::push`] keeps: a capacity of at least 1, no
/// more records than it, and increasing iterations.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RawDesignMemory")]
pub struct DesignMemory {
    records: VecDeque<DesignRecord>,
    capacity: usize,
}

/// The serde shape of [`DesignMemory`] before its invariants are checked.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDesignMemory {
    records: VecDeque<DesignRecord>,
    capacity: usize,
}

impl TryFrom<RawDesignMemory> for DesignMemory {
    type Error = AdaptError;
    fn try_from(raw: RawDesignMemory) -> Result<Self> {
        if raw.capacity == 0 || raw.records.len() > raw.capacity {
            return Err(AdaptError::InvalidValue {
                field: "capacity".into(),
                value: raw.capacity as f64,
                reason: format!(
                    "a memory must keep at least 1 record and hold at most its capacity ({} records given)",
                    raw.records.len()
                ),
            });
        }
        let mut memory = DesignMemory {
            records: VecDeque::with_capacity(raw.capacity),
            capacity: raw.capacity,
        };
        for r in raw.records {
            memory.push(r)?;
        }
        Ok(memory)
    }
}

impl Default for DesignMemory {
    fn default() -> Self {
        Self::new()
    }
}

impl DesignMemory {
    /// An empty memory of [`MEMORY_CAPACITY`] records.
    pub fn new() -> Self {
        Self {
            records: VecDeque::with_capacity(MEMORY_CAPACITY),
            capacity: MEMORY_CAPACITY,
        }
    }

    /// The number of records kept at most.
    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// Adds a record, dropping the oldest when full.
    ///
    /// # Errors
    /// [`AdaptError::IterationOrder`] when the record's iteration is not larger than the
    /// last stored one (the tie-break of [`Self::best`] relies on it).
    pub fn push(&mut self, record: DesignRecord) -> Result<()> {
        if let Some(last) = self.records.back() {
            if record.iteration <= last.iteration {
                return Err(AdaptError::IterationOrder {
                    iteration: record.iteration,
                    last: last.iteration,
                });
            }
        }
        if self.records.len() == self.capacity {
            self.records.pop_front();
        }
        self.records.push_back(record);
        Ok(())
    }

    /// Number of stored records.
    pub fn len(&self) -> usize {
        self.records.len()
    }

    /// True when nothing is stored.
    pub fn is_empty(&self) -> bool {
        self.records.is_empty()
    }

    /// The records, oldest first.
    pub fn iter(&self) -> impl DoubleEndedIterator<Item = &DesignRecord> + ExactSizeIterator {
        self.records.iter()
    }

    /// The most recent record.
    pub fn last(&self) -> Option<&DesignRecord> {
        self.records.back()
    }

    /// The best design (see the module docs); `None` when no stored record has a gain.
    pub fn best(&self) -> Option<&DesignRecord> {
        self.records
            .iter()
            .filter(|r| r.has_design())
            .min_by(|a, b| a.delivery_cmp(b).then(a.iteration.cmp(&b.iteration)))
    }

    /// γ of the most recent design with a gain and a positive finite γ: the γ_last of the
    /// gamma floor.
    pub fn last_feasible_gamma(&self) -> Option<f64> {
        self.records
            .iter()
            .rev()
            .filter(|r| r.has_design())
            .map(|r| r.measurements.gamma)
            .find(|g| g.is_finite() && *g > 0.0)
    }

    /// How many of the most recent records in a row had no gain.
    pub fn consecutive_failures(&self) -> usize {
        self.records
            .iter()
            .rev()
            .take_while(|r| !r.has_design())
            .count()
    }
}
