//! What a scenario tells the rig beyond the robot and the coils, as plain data: the camera,
//! the disturbances and the faults (the `[camera]`, `[disturbance]` and `[faults]` sections),
//! and the counters the rig reports back (injected faults, safety). The digital twin
//! (`helinav-twin`) reads them; the scenario schema and the supervisor share them without
//! linking the simulator.

pub mod camera;
pub mod disturbance;
pub mod faults;
pub mod safety_counts;

pub use camera::{CameraParams, SensorKind};
pub use disturbance::{DisturbanceParams, KT_J, ScaledDisturbances};
pub use faults::{FaultCounts, FaultSpec};
pub use safety_counts::SafetyCounts;
