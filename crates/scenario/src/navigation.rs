//! `[navigation]`: the navigation supervisor's own settings (docs/design.md §3.9, §3.10).

use helinav_core::params::ParamError;

/// How far the world model keeps its distance field exact, µm: the inflation radius, the local
/// planner's repulsion reach (`replanner.influence_um`) and half the body length, so that every
/// distance the IAPF queries is exact.
pub fn world_distance_cap_um(
    inflation_radius_um: f64,
    influence_um: f64,
    half_length_um: f64,
) -> f64 {
    inflation_radius_um + influence_um + half_length_um
}

helinav_core::param_table! {
    /// `[navigation]` in a scenario file. Every time is in s, every length in µm.
    #[derive(Debug, Clone, PartialEq)]
    pub struct NavigationSpec in "navigation" {
        /// Cell size of the world model's occupancy grid. The default makes a 1761 × 1321 µm
        /// view 353 × 265 cells. The planner's corridors and the blockage check work on it.
        pub map_cell_um: f64 = 5.0, "µm", range(1.0 <= x <= 100.0);
        /// Inflation radius: the clearance every planned point keeps from the obstacles. The
        /// default is half the 75 µm body length plus a 7.5 µm margin (docs/design.md §3.1).
        pub inflation_radius_um: f64 = 45.0, "µm", range(0.0 < x <= 1000.0);
        /// Full-view scans the survey waits for before the first plan.
        pub survey_scans: u32 = 3, "scans", range(1 <= x <= 100);
        /// A blockage reached within this time on the plan switches to the emergency (IAPF);
        /// further ahead it triggers a global replan (default 8 s ≈ 160 µm at 20 µm/s).
        pub emergency_horizon_s: f64 = 8.0, "s", range(x > 0.0);
        /// Moving obstacles are predicted at constant velocity over this horizon.
        pub prediction_horizon_s: f64 = 12.0, "s", range(x > 0.0);
        /// A global replan, started at frame k, is adopted at frame k + this. It runs beside the
        /// loop meanwhile; a fixed adoption frame keeps runs deterministic. The default is
        /// 0.1 s.
        pub replan_latency_frames: u32 = 3, "frames", range(1 <= x <= 300);
        /// The local target is the first free point of the global path at least this far
        /// beyond the blocked stretch.
        pub local_target_beyond_um: f64 = 40.0, "µm", range(x >= 0.0);
        /// A local target that stays blocked this long triggers a global replan.
        pub local_target_blocked_s: f64 = 1.0, "s", range(x > 0.0);
        /// The local path ends (past the obstacle) when the robot is this close to its end.
        pub local_end_tolerance_um: f64 = 10.0, "µm", range(x > 0.0);
        /// Back on the global path when |E_d| (estimated) stays below this for 10 frames.
        pub rejoin_band_um: f64 = 5.0, "µm", range(x > 0.0);
        /// The moving-obstacle part of the blockage check keeps this extra clearance. It covers
        /// the prediction's uncertainty.
        pub moving_margin_um: f64 = 10.0, "µm", range(x >= 0.0);
    }
}

impl NavigationSpec {
    /// Checks every value against its declared range (names the key).
    pub fn validate(&self) -> Result<(), ParamError> {
        self.check_ranges()?;
        Ok(())
    }
}
