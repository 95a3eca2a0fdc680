//! BLAS/LAPACK shim on faer (placeholder).
