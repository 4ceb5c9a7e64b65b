//! Requirements, design targets, violations, the gamma-floor guardrail and design memory for s2c
#![warn(missing_docs)]
