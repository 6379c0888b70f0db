//! helinav-control: Path following: errors (eqs. 2-3), ESO (eq. 15), PLOS (eq. 18), PID (eq. 19), blend (eq. 20) and baselines.
#![warn(missing_docs)]
