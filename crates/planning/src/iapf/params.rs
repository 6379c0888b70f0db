//! Parameters of the local replanner (scenario section `[replanner]`, docs/design.md §3.4) and
//! the choice between the IAPF and the plain-APF baseline.
//!
//! Force units: every force is an acceleration of the virtual unit mass whose path the robot
//! follows (eq. 14 read as `v̇ = u`), µm/s². With the defaults the saturated attraction is
//! 200 µm/s², its terminal velocity under the damping (200 / 5 = 40 µm/s) exceeds the cruise
//! speed, so the local path runs at cruise speed until the target is within the tolerance
//! (k_att · tolerance / damping = 20 µm/s = cruise).

use helinav_core::params::ParamError;

helinav_core::named_kinds! {
    /// Which local planner: the paper's IAPF (eqs. 9–14) or the plain APF baseline (eqs. 9–12
    /// and the damping of eq. 14, no rotating force). Scenario `replanner.kind`.
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
    pub enum LocalPlannerKind for "replanner.kind", "local planner" {
        /// Improved APF: adds the rotating force of eq. 13 when stuck.
        #[default]
        Iapf = "iapf",
        /// Plain APF: the same forces without the rotating force; stops (Stuck / Oscillating)
        /// at the first local minimum it detects.
        Apf = "apf",
    }
}

/// Why a replanner input is refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IapfError {
    /// A parameter is out of range; names the key (`replanner.KEY`) and the value.
    #[error(transparent)]
    Param(#[from] ParamError),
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

helinav_core::param_table! {
    /// Parameters of the local replanner. Every key is optional in a `[replanner]` TOML
    /// section; missing ones take the defaults below (sized for the 75 × 31 µm robot cruising
    /// at 20 µm/s, obstacles inflated by ≈ 45 µm, obstacle radii 50–150 µm).
    #[derive(Debug, Clone, Copy, PartialEq)]
    pub struct IapfParams in "replanner" {
        /// Emergency local planner: the paper's IAPF or the plain APF.
        pub kind: LocalPlannerKind = LocalPlannerKind::Iapf, "", choices(LocalPlannerKind::NAMES);
        /// Cruise speed v_max: the local path's speed bound. The default is the robot's speed
        /// at its nominal 8 Hz (docs/physics.md).
        pub speed_um_s: f64 = 20.0, "µm/s", range(x > 0.0);
        /// Attraction gain k_a of eq. 10. The default gives full cruise speed down to 10 µm
        /// from the target (see the module doc).
        pub k_att: f64 = 10.0, "1/s²", range(x > 0.0);
        /// Distance beyond which the attraction's magnitude stops growing: |F_a| ≤ k_att ·
        /// attract_saturation_um (200 µm/s²), so a far local target pulls no harder than a
        /// near one and the repulsion's balance distance does not depend on how far the caller
        /// put the target (the potential becomes conic beyond it, C¹ at the joint).
        pub attract_saturation_um: f64 = 20.0, "µm", range(x > 0.0);
        /// Repulsion gain k_r of eq. 11. With the default a head-on obstacle balances the
        /// saturated attraction at ≈ 20 µm from its surface with the default λ_o.
        pub k_rep: f64 = 2.0e6, "µm⁴/s²", range(x > 0.0);
        /// Influence range λ_o of eq. 11, µm beyond the (inflated) obstacle surface.
        pub influence_um: f64 = 80.0, "µm", range(x > 0.0);
        /// Rotating-force gain k_s of eq. 13. The default is 1.5× the saturated attraction, so
        /// the sideways push beats the attraction's pull back toward the axis.
        pub k_rot: f64 = 300.0, "µm/s²", range(x > 0.0);
        /// Rotation angle of T_R in eq. 13, in (0, 90]. The default 90 is purely tangential to
        /// the obstacle; smaller angles add a back-off component k_s·cos θ.
        pub rotation_deg: f64 = 90.0, "deg", range(0.0 < x <= 90.0);
        /// Damping gain k of eq. 14. With the default the path's velocity relaxes toward F/k
        /// with a 0.2 s time constant, about the robot's heading response.
        pub damping: f64 = 5.0, "1/s", range(x > 0.0);
        /// Integration step dt. The default is one camera frame.
        pub step_s: f64 = 1.0 / 30.0, "s", range(x > 0.0);
        /// Look-ahead of [`crate::iapf::LocalPlanner::plan`].
        pub horizon_s: f64 = 3.0, "s", range(x > 0.0);
        /// The target counts as reached within this distance.
        pub target_tolerance_um: f64 = 10.0, "µm", range(x > 0.0);
        /// Window of the no-progress and oscillation tests.
        pub stuck_window_s: f64 = 2.0, "s", range(x > 0.0);
        /// Stuck when the progress toward the target over the window is below this fraction of
        /// v_max × window.
        pub stuck_progress_fraction: f64 = 0.2, "fraction", range(0.0 < x <= 1.0);
        /// Eq. 12's condition: stuck when |F_a + ΣF_r| < this fraction of |F_a| while ΣF_r ≠ 0
        /// and the path's speed is below `stuck_progress_fraction` · v_max.
        pub balance_fraction: f64 = 0.05, "fraction", range(0.0 < x <= 1.0);
        /// Oscillating when the path reverses direction (consecutive steps at > 90°) this many
        /// times within the window.
        pub oscillation_reversals: u32 = 3, "count", range(x >= 1);
        /// Rotating-force attempts without progress before giving up as Stuck.
        pub max_attempts: u32 = 3, "count", range(x >= 1);
        /// One attempt fails when it has not escaped after this long. The default is enough to
        /// slide along a 600 µm wall and round its end at cruise speed.
        pub attempt_timeout_s: f64 = 40.0, "s", range(x > 0.0);
        /// Escaped once the target is this much closer than when stuck was detected. A new
        /// stuck point this much closer than the previous one also counts as
        /// progress and restarts the attempt count.
        pub escape_margin_um: f64 = 20.0, "µm", range(x > 0.0);
        /// How far the freer-side probes look.
        pub probe_range_um: f64 = 200.0, "µm", range(x > 0.0);
        /// Subtracted from the static query's distance to get the clearance ρ. The default 0 is
        /// for a query that measures to the inflated boundary; set it to the inflation radius
        /// when the query measures to the true obstacles.
        pub clearance_offset_um: f64 = 0.0, "µm", range(x >= 0.0);
        /// Added to each moving obstacle's radius (the robot's own extent). The default is the
        /// default inflation radius.
        pub moving_inflation_um: f64 = 45.0, "µm", range(x >= 0.0);
    }
}

impl IapfParams {
    /// Checks every value, naming the first bad key (`replanner.KEY`) and its value: each
    /// key's declared range, then the step counts of the horizon and the stuck window.
    pub fn validate(&self) -> Result<(), IapfError> {
        self.check_ranges().map_err(ParamError::from)?;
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
