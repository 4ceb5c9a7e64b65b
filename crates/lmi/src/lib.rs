//! LMI modelling over clarabel and certified H-infinity state-feedback synthesis for s2c
#![warn(missing_docs)]
