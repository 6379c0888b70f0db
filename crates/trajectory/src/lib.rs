//! helinav-trajectory: Safe corridors and the minimum-jerk trajectory QP (eqs. 4-8), verified collision-free.
#![warn(missing_docs)]
