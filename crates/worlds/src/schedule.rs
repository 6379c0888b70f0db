//! The nominal schedule the generator places pop-ups and movers by: the robot leaves the start
//! [`START_DELAY_S`] after the run begins (survey scans, the first plan, speeding up) and then
//! moves along the oracle's path at the cruise speed. The robot's real progress differs (its
//! trajectory is not the oracle's path, emergencies slow it), so the events are triggered by
//! the robot's true position, not by these times; `helinav bench` measures the lead each pop-up
//! really had from the true track.

use serde::Serialize;

/// Time from the run's start to the robot's nominal departure, s: the survey scans, the first
/// plan and the speeding up. On 20 benchmark worlds the robot met its first pop-up a median
/// 1 s later than a 3 s delay predicts, hence 4 s.
pub const START_DELAY_S: f64 = 4.0;

/// Departure time and speed of the nominal schedule.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Schedule {
    /// Departure, s.
    pub start_delay_s: f64,
    /// Cruise speed, µm/s.
    pub cruise_um_s: f64,
}

impl Schedule {
    /// Arc length reached at time `t_s` (0 before the departure), µm.
    pub fn arc_at(&self, t_s: f64) -> f64 {
        ((t_s - self.start_delay_s) * self.cruise_um_s).max(0.0)
    }

    /// Time at which arc length `s_um` is reached, s.
    pub fn time_at(&self, s_um: f64) -> f64 {
        self.start_delay_s + s_um / self.cruise_um_s
    }
}
