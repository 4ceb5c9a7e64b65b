//! Fortran-ABI BLAS/LAPACK routines implemented on faer, so clarabel's SDP cones link with no native library
#![warn(missing_docs)]
