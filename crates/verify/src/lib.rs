//! Verification for s2c: H-infinity and H2 norms, simulation, Monte Carlo metrics
#![warn(missing_docs)]
