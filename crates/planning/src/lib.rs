//! helinav-planning: Occupancy grids, inflation and optimal grid planners (A*, JPS, block-based JPS).
#![warn(missing_docs)]
