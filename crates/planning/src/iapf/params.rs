//! Parameters of the local replanner (scenario section `[replanner]`, docs/design.md §3.4) and
//! the choice between the IAPF and the plain-APF baseline.
//!
//! Force units: every force is an acceleration of the virtual unit mass whose path the robot
//! follows (eq. 14 read as `v̇ = u`), µm/s². With the defaults the saturated attraction is
//! 200 µm/s², its terminal velocity under the damping (200 / 5 = 40 µm/s) exceeds the cruise
//! speed, so the local path runs at cruise speed until the target is within the tolerance
//! (k_att · tolerance / damping = 20 µm/s = cruise).

use helinav_core::params::{ParamError, check_positive, check_range};
use serde::{Deserialize, Serialize};

/// Which local planner: the paper's IAPF (eqs. 9–14) or the plain APF baseline (eqs. 9–12 and
/// the damping of eq. 14, no rotating force).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum LocalPlannerKind {
    /// Improved APF: adds the rotating force of eq. 13 when stuck.
    #[default]
    Iapf,
    /// Plain APF: the same forces without the rotating force; stops (Stuck / Oscillating)
    /// at the first local minimum it detects.
    Apf,
}

impl LocalPlannerKind {
    /// Both kinds, IAPF first.
    pub const ALL: [LocalPlannerKind; 2] = [LocalPlannerKind::Iapf, LocalPlannerKind::Apf];

    /// The spelling in scenario files and on the command line (`iapf`, `apf`).
    pub fn as_str(self) -> &'static str {
        match self {
            LocalPlannerKind::Iapf => "iapf",
            LocalPlannerKind::Apf => "apf",
        }
    }
}

impl std::fmt::Display for LocalPlannerKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl std::str::FromStr for LocalPlannerKind {
    type Err = IapfError;
    fn from_str(s: &str) -> Result<Self, IapfError> {
        match s {
            "iapf" => Ok(LocalPlannerKind::Iapf),
            "apf" => Ok(LocalPlannerKind::Apf),
            _ => Err(IapfError::UnknownKind(s.to_string())),
        }
    }
}

/// Why a replanner input is refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IapfError {
    /// A parameter is out of range; names the key (`replanner.KEY`) and the value.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// An unknown planner name.
    #[error("replanner.kind: unknown local planner `{0}` (expected iapf or apf)")]
    UnknownKind(String),
    /// A per-call input (position, velocity, time, target, an obstacle, a query answer) is not
    /// finite or not valid; names the argument and the value.
    #[error("{name}: {message}")]
    Input {
        /// The argument, e.g. `q_um` or `moving[2].radius_um`.
        name: String,
        /// What is wrong with it.
        message: String,
    },
}

impl IapfError {
    /// An [`IapfError::Input`] for argument `name`.
    pub fn input(name: impl Into<String>, message: impl Into<String>) -> Self {
        IapfError::Input {
            name: name.into(),
            message: message.into(),
        }
    }
}

/// Parameters of the local replanner. Every key is optional in a `[replanner]` TOML section;
/// missing ones take the defaults below (sized for the 75 × 31 µm robot cruising at 20 µm/s,
/// obstacles inflated by ≈ 45 µm, obstacle radii 50–150 µm).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct IapfParams {
    /// Which planner (`"iapf"` or `"apf"`); default `iapf`.
    pub kind: LocalPlannerKind,
    /// Cruise speed v_max, µm/s: the local path's speed bound (default 20, the robot's speed
    /// at its nominal 8 Hz, docs/physics.md).
    pub speed_um_s: f64,
    /// Attraction gain k_a of eq. 10, 1/s² (default 10: full cruise speed down to 10 µm from
    /// the target, see the module doc).
    pub k_att: f64,
    /// Distance beyond which the attraction's magnitude stops growing, µm (default 20):
    /// |F_a| ≤ k_att · attract_saturation_um (200 µm/s²), so a far local target pulls no
    /// harder than a near one and the repulsion's balance distance does not depend on how far
    /// the caller put the target (the potential becomes conic beyond it, C¹ at the joint).
    pub attract_saturation_um: f64,
    /// Repulsion gain k_r of eq. 11, µm⁴/s² (default 2·10⁶: a head-on obstacle balances the
    /// saturated attraction at ≈ 20 µm from its surface with the default λ_o).
    pub k_rep: f64,
    /// Influence range λ_o of eq. 11, µm beyond the (inflated) obstacle surface (default 80).
    pub influence_um: f64,
    /// Rotating-force gain k_s of eq. 13, µm/s² (default 300: 1.5× the saturated attraction,
    /// so the sideways push beats the attraction's pull back toward the axis).
    pub k_rot: f64,
    /// Rotation angle of T_R in eq. 13, degrees in (0, 90] (default 90: purely tangential to
    /// the obstacle; smaller angles add a back-off component k_s·cos θ).
    pub rotation_deg: f64,
    /// Damping gain k of eq. 14, 1/s (default 5: the path's velocity relaxes toward F/k with a
    /// 0.2 s time constant, about the robot's heading response).
    pub damping: f64,
    /// Integration step dt, s (default 1/30: one camera frame).
    pub step_s: f64,
    /// Look-ahead of [`crate::iapf::LocalPlanner::plan`], s (default 3).
    pub horizon_s: f64,
    /// The target counts as reached within this distance, µm (default 10).
    pub target_tolerance_um: f64,
    /// Window of the no-progress and oscillation tests, s (default 2).
    pub stuck_window_s: f64,
    /// Stuck when the progress toward the target over the window is below this fraction of
    /// v_max × window (default 0.2).
    pub stuck_progress_fraction: f64,
    /// Eq. 12's condition: stuck when |F_a + ΣF_r| < this fraction of |F_a| while ΣF_r ≠ 0
    /// and the path's speed is below `stuck_progress_fraction` · v_max (default 0.05).
    pub balance_fraction: f64,
    /// Oscillating when the path reverses direction (consecutive steps at > 90°) this many
    /// times within the window (default 3).
    pub oscillation_reversals: u32,
    /// Rotating-force attempts without progress before giving up as Stuck (default 3).
    pub max_attempts: u32,
    /// One attempt fails when it has not escaped after this long, s (default 40: enough to
    /// slide along a 600 µm wall and round its end at cruise speed).
    pub attempt_timeout_s: f64,
    /// Escaped once the distance to the target is this much below its value when stuck was
    /// detected, µm (default 20). A new stuck point this much closer than the previous one
    /// also counts as progress and restarts the attempt count.
    pub escape_margin_um: f64,
    /// How far the freer-side probes look, µm (default 200).
    pub probe_range_um: f64,
    /// Subtracted from the static query's distance to get the clearance ρ, µm (default 0: the
    /// query measures to the inflated boundary; set it to the inflation radius when the query
    /// measures to the true obstacles).
    pub clearance_offset_um: f64,
    /// Added to each moving obstacle's radius (the robot's own extent), µm (default 45, the
    /// default inflation radius).
    pub moving_inflation_um: f64,
}

impl Default for IapfParams {
    fn default() -> Self {
        IapfParams {
            kind: LocalPlannerKind::Iapf,
            speed_um_s: 20.0,
            k_att: 10.0,
            attract_saturation_um: 20.0,
            k_rep: 2.0e6,
            influence_um: 80.0,
            k_rot: 300.0,
            rotation_deg: 90.0,
            damping: 5.0,
            step_s: 1.0 / 30.0,
            horizon_s: 3.0,
            target_tolerance_um: 10.0,
            stuck_window_s: 2.0,
            stuck_progress_fraction: 0.2,
            balance_fraction: 0.05,
            oscillation_reversals: 3,
            max_attempts: 3,
            attempt_timeout_s: 40.0,
            escape_margin_um: 20.0,
            probe_range_um: 200.0,
            clearance_offset_um: 0.0,
            moving_inflation_um: 45.0,
        }
    }
}

impl IapfParams {
    /// Checks every value, naming the first bad key (`replanner.KEY`) and its value.
    pub fn validate(&self) -> Result<(), IapfError> {
        check_positive("replanner.speed_um_s", self.speed_um_s)?;
        check_positive("replanner.k_att", self.k_att)?;
        check_positive(
            "replanner.attract_saturation_um",
            self.attract_saturation_um,
        )?;
        check_positive("replanner.k_rep", self.k_rep)?;
        check_positive("replanner.influence_um", self.influence_um)?;
        check_positive("replanner.k_rot", self.k_rot)?;
        check_positive("replanner.rotation_deg", self.rotation_deg)?;
        check_range("replanner.rotation_deg", self.rotation_deg, 0.0, 90.0)?;
        check_positive("replanner.damping", self.damping)?;
        check_positive("replanner.step_s", self.step_s)?;
        check_positive("replanner.horizon_s", self.horizon_s)?;
        if self.horizon_s / self.step_s > 1.0e7 {
            return Err(ParamError::new(
                "replanner.horizon_s",
                format!(
                    "more than 10^7 steps of replanner.step_s ({} s), got {} s",
                    self.step_s, self.horizon_s
                ),
            )
            .into());
        }
        check_positive("replanner.target_tolerance_um", self.target_tolerance_um)?;
        check_positive("replanner.stuck_window_s", self.stuck_window_s)?;
        if self.stuck_window_s < 2.0 * self.step_s {
            return Err(ParamError::new(
                "replanner.stuck_window_s",
                format!(
                    "must span at least two steps (2 × replanner.step_s = {} s), got {}",
                    2.0 * self.step_s,
                    self.stuck_window_s
                ),
            )
            .into());
        }
        check_positive(
            "replanner.stuck_progress_fraction",
            self.stuck_progress_fraction,
        )?;
        check_range(
            "replanner.stuck_progress_fraction",
            self.stuck_progress_fraction,
            0.0,
            1.0,
        )?;
        check_positive("replanner.balance_fraction", self.balance_fraction)?;
        check_range(
            "replanner.balance_fraction",
            self.balance_fraction,
            0.0,
            1.0,
        )?;
        if self.oscillation_reversals == 0 {
            return Err(
                ParamError::new("replanner.oscillation_reversals", "must be ≥ 1, got 0").into(),
            );
        }
        if self.max_attempts == 0 {
            return Err(ParamError::new("replanner.max_attempts", "must be ≥ 1, got 0").into());
        }
        check_positive("replanner.attempt_timeout_s", self.attempt_timeout_s)?;
        check_positive("replanner.escape_margin_um", self.escape_margin_um)?;
        check_positive("replanner.probe_range_um", self.probe_range_um)?;
        check_range(
            "replanner.clearance_offset_um",
            self.clearance_offset_um,
            0.0,
            f64::INFINITY,
        )?;
        check_range(
            "replanner.moving_inflation_um",
            self.moving_inflation_um,
            0.0,
            f64::INFINITY,
        )?;
        Ok(())
    }

    /// The rotation angle θ of T_R, rad.
    pub fn rotation_rad(&self) -> f64 {
        self.rotation_deg.to_radians()
    }

    /// The bound on |F_a|, µm/s²: k_att · attract_saturation_um.
    pub fn attraction_max(&self) -> f64 {
        self.k_att * self.attract_saturation_um
    }
}
