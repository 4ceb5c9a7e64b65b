//! # s2c-baselines (stub)
#![warn(missing_docs)]
