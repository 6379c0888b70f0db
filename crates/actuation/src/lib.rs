//! helinav-actuation: Eight-coil electromagnetic actuation: dipole field model, rotating field (eq. 23), current allocation, coil dynamics.
#![warn(missing_docs)]
