//! helinav-twin: The digital twin: robot dynamics, disturbances, world, camera renderer, behind the Plant boundary.
#![warn(missing_docs)]
