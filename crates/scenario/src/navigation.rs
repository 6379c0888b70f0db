//! `[navigation]`: the navigation supervisor's own settings (docs/design.md §3.9, §3.10).

use helinav_core::params::ParamError;
use serde::{Deserialize, Serialize};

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

/// `[navigation]` in a scenario file. Every time is in s, every length in µm.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct NavigationSpec {
    /// Cell size of the world model's occupancy grid, µm (default 5: a 1761 × 1321 µm view is
    /// 353 × 265 cells). The planner's corridors and the blockage check work on it.
    pub map_cell_um: f64,
    /// Inflation radius: the clearance every planned point keeps from the obstacles, µm
    /// (default 45 = half the 75 µm body length plus a 7.5 µm margin, docs/design.md §3.1).
    pub inflation_radius_um: f64,
    /// Full-view scans the survey waits for before the first plan (default 3).
    pub survey_scans: u32,
    /// A blockage reached within this time on the plan switches to the emergency (IAPF);
    /// further ahead it triggers a global replan (default 8 s ≈ 160 µm at 20 µm/s).
    pub emergency_horizon_s: f64,
    /// Moving obstacles are predicted at constant velocity over this horizon, s (default 12).
    pub prediction_horizon_s: f64,
    /// A global replan, started at frame k, is adopted at frame k + this (it runs beside the
    /// loop meanwhile; a fixed adoption frame keeps runs deterministic). Default 3 (0.1 s).
    pub replan_latency_frames: u32,
    /// The local target is the first free point of the global path at least this far beyond
    /// the blocked stretch, µm (default 40).
    pub local_target_beyond_um: f64,
    /// A local target that stays blocked this long triggers a global replan, s (default 1).
    pub local_target_blocked_s: f64,
    /// The local path ends (past the obstacle) when the robot is this close to its end, µm
    /// (default 10).
    pub local_end_tolerance_um: f64,
    /// Back on the global path when |E_d| (estimated) stays below this for 10 frames, µm
    /// (default 5).
    pub rejoin_band_um: f64,
    /// The moving-obstacle part of the blockage check keeps this extra clearance, µm (default
    /// 10: the prediction's uncertainty).
    pub moving_margin_um: f64,
}

impl Default for NavigationSpec {
    fn default() -> Self {
        NavigationSpec {
            map_cell_um: 5.0,
            inflation_radius_um: 45.0,
            survey_scans: 3,
            emergency_horizon_s: 8.0,
            prediction_horizon_s: 12.0,
            replan_latency_frames: 3,
            local_target_beyond_um: 40.0,
            local_target_blocked_s: 1.0,
            local_end_tolerance_um: 10.0,
            rejoin_band_um: 5.0,
            moving_margin_um: 10.0,
        }
    }
}

impl NavigationSpec {
    /// Checks every value (names the key).
    pub fn validate(&self) -> Result<(), ParamError> {
        let pos = |k: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(ParamError::new(
                    format!("navigation.{k}"),
                    format!("must be finite and > 0, got {v}"),
                ))
            }
        };
        let nonneg = |k: &str, v: f64| {
            if v.is_finite() && v >= 0.0 {
                Ok(())
            } else {
                Err(ParamError::new(
                    format!("navigation.{k}"),
                    format!("must be finite and ≥ 0, got {v}"),
                ))
            }
        };
        pos("map_cell_um", self.map_cell_um)?;
        if self.map_cell_um < 1.0 || self.map_cell_um > 100.0 {
            return Err(ParamError::new(
                "navigation.map_cell_um",
                format!("must lie in [1, 100] µm, got {}", self.map_cell_um),
            ));
        }
        pos("inflation_radius_um", self.inflation_radius_um)?;
        if self.inflation_radius_um > 1000.0 {
            return Err(ParamError::new(
                "navigation.inflation_radius_um",
                format!("must be ≤ 1000 µm, got {}", self.inflation_radius_um),
            ));
        }
        if self.survey_scans == 0 || self.survey_scans > 100 {
            return Err(ParamError::new(
                "navigation.survey_scans",
                format!("must lie in 1..=100, got {}", self.survey_scans),
            ));
        }
        pos("emergency_horizon_s", self.emergency_horizon_s)?;
        pos("prediction_horizon_s", self.prediction_horizon_s)?;
        if self.replan_latency_frames == 0 || self.replan_latency_frames > 300 {
            return Err(ParamError::new(
                "navigation.replan_latency_frames",
                format!("must lie in 1..=300, got {}", self.replan_latency_frames),
            ));
        }
        nonneg("local_target_beyond_um", self.local_target_beyond_um)?;
        pos("local_target_blocked_s", self.local_target_blocked_s)?;
        pos("local_end_tolerance_um", self.local_end_tolerance_um)?;
        pos("rejoin_band_um", self.rejoin_band_um)?;
        nonneg("moving_margin_um", self.moving_margin_um)?;
        Ok(())
    }
}
