//! Emergency local replanning: the improved artificial potential field (IAPF) of the paper's
//! Section III-B (eqs. 9–14, Fig. 4), with the plain APF as the baseline (docs/design.md §3.4,
//! §3.10).
//!
//! Inputs are plain data: the robot's position q and velocity v (µm, µm/s), a local target q_t
//! on the global path beyond the obstacle (the caller picks it), the static obstacles through a
//! query ([`StaticQuery`]: every obstacle within reach of a point, each as its nearest point's
//! distance and direction; the caller backs it by the world model's shapes and the workspace
//! edge), and moving obstacles predicted at constant velocity. The output is a local
//! path `(q, t)` at the step `step_s` and an outcome ([`LocalOutcome`]).
//!
//! # The forces (µm/s², per unit virtual mass)
//! - Attraction, eq. 10: F_a = −k_a (q − q_t), its magnitude capped at
//!   k_a·`attract_saturation_um` (the potential turns conic beyond that distance) so that a far
//!   target does not out-pull the repulsion.
//! - Repulsion, eq. 11: from every obstacle whose clearance ρ (distance from q to its surface —
//!   the inflated surface, or the true one minus `clearance_offset_um` — rather than eq. 11's
//!   distance to a centre point q_o) is below λ_o and which lies ahead (eq. 11's angle
//!   condition: in the half-plane of the target direction or of the motion; a moving obstacle
//!   also when it closes in): F_r = k_r (1/ρ − 1/λ_o)(1/ρ²)·away, summed over the obstacles
//!   (eq. 11's Σ): the static query answers one term per obstacle within reach (each shape and
//!   each wall of the dish), so that in clutter the pushes of neighbouring obstacles balance
//!   instead of the nearest one alone deciding.
//! - Rotating force, eq. 13, only while stuck (IAPF only).
//! - Damping, eq. 14: −k v.
//!
//! # Our reading of eq. 13
//! As printed, F_s = k_s T_R (q − q_t)/‖q − q_t‖ rotates the unit vector pointing *away* from
//! the target by θ ∈ (0°, 90°]. At the local minimum where eq. 12 says the robot is stuck,
//! F_a + ΣF_r ≈ 0, so ΣF_r points along (q − q_t): the printed base is the obstacle's outward
//! normal there. We therefore take the base as the direction of ΣF_r, which coincides with
//! eq. 13 at the stuck point and stays the outward normal while the robot slides around the
//! obstacle; F_s is zero while no obstacle pushes (with none in range, the printed base turned
//! by a small θ would only drive the robot away from its target). Turned by
//! θ = 90° it is tangential to the obstacle's surface; a smaller θ adds a back-off component
//! k_s cos θ that eases the pressure against the obstacle; θ is never beyond 90°, which would
//! push into the obstacle. The turn goes toward the freer side: the side whose probe points
//! (sideways and diagonally forward, up to `probe_range_um`) have the larger summed clearance.
//! The side is chosen once when stuck is detected and held until escaped (see [`stuck`]).
//!
//! # Our reading of eq. 14 for a kinematic robot
//! The helical robot has no inertia to speak of; its speed is commanded. The local path is the
//! path of a virtual unit mass driven by eq. 14, v̇ = u = F_a + ΣF_r + F_s − k v, with its
//! speed capped at the cruise speed v_max: the velocity relaxes toward the force's terminal
//! velocity F/k with the time constant 1/k (the damping is what smooths the path and
//! damps the APF's oscillation), integrated exactly over each step with F held, then
//! q ← q + v·dt. Without obstacles this is q̇ = clamp(F_a/k, v_max): the robot heads straight
//! for the target at v_max.
//!
//! # Outcomes
//! The rollout ends when the target is within `target_tolerance_um` ([`LocalOutcome::Reached`]),
//! at the horizon, on a collision (a path point with clearance ≤ 0 to any obstacle), or when
//! stuck: the APF at the first detected local minimum or oscillation, the IAPF after
//! `max_attempts` rotating-force attempts without progress.
//!
//! # Limits
//! A concave pocket facing the robot (a U deeper than it is wide) traps the IAPF too: in its
//! corners the nearest obstacle point jumps between the two walls, and the rotating force with
//! it. The planner then ends [`LocalOutcome::Stuck`] with
//! [`StuckReason::AttemptsExhausted`] after at most `max_attempts` × `attempt_timeout_s` of
//! trying (the caller replans globally), never in an endless oscillation.

pub mod forces;
pub mod params;
pub mod planner;
pub mod rollout;
pub mod stuck;

pub use forces::{Forces, Side};
pub use params::{IapfError, IapfParams, LocalPlannerKind};
pub use planner::LocalPlanner;
pub use rollout::rollout;
pub use stuck::{StuckDetector, StuckReason};

/// The static obstacles near a point: one [`Nearest`] per obstacle within reach (an empty
/// answer: none). The clearance used for the collision test is the smallest of them.
pub type StaticQuery<'a> = &'a dyn Fn([f64; 2]) -> Vec<Nearest>;

/// One static obstacle's nearest point as the caller's query reports it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Nearest {
    /// Distance from the query point to the obstacle boundary, µm (negative or zero inside).
    /// `IapfParams::clearance_offset_um` is subtracted from it.
    pub distance_um: f64,
    /// Unit vector from the nearest obstacle point to the query point (∇ of the distance).
    pub away: [f64; 2],
}

/// A moving obstacle: a disc moving at constant velocity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MovingObstacle {
    /// Centre at the plan's start time `t_s`, µm.
    pub center_um: [f64; 2],
    /// Radius of the obstacle itself, µm (`IapfParams::moving_inflation_um` is added).
    pub radius_um: f64,
    /// Velocity, µm/s.
    pub velocity_um_s: [f64; 2],
}

/// How a local path ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LocalOutcome {
    /// The last point is within `target_tolerance_um` of the target.
    Reached,
    /// The horizon ended first.
    Horizon,
    /// Stuck in a local minimum (APF), or out of rotating-force attempts (IAPF); the caller
    /// replans globally or stops safely.
    Stuck {
        /// Where, µm.
        at_um: [f64; 2],
        /// Which test.
        reason: StuckReason,
    },
    /// The APF path keeps reversing.
    Oscillating {
        /// Where, µm.
        at_um: [f64; 2],
    },
    /// A path point has no clearance (the start, or a step into an obstacle).
    Collision {
        /// Where, µm.
        at_um: [f64; 2],
    },
}

impl LocalOutcome {
    /// A short name for logs (`reached`, `horizon`, `stuck`, `oscillating`, `collision`).
    pub fn as_str(&self) -> &'static str {
        match self {
            LocalOutcome::Reached => "reached",
            LocalOutcome::Horizon => "horizon",
            LocalOutcome::Stuck { .. } => "stuck",
            LocalOutcome::Oscillating { .. } => "oscillating",
            LocalOutcome::Collision { .. } => "collision",
        }
    }
}

/// A local path and how it ended.
#[derive(Debug, Clone, PartialEq)]
pub struct LocalPlan {
    /// Points `(q µm, t s)` at the step `step_s`, starting at the robot's position and time.
    pub path: Vec<([f64; 2], f64)>,
    /// How it ended.
    pub outcome: LocalOutcome,
    /// Whether the rotating force is engaged at the start point.
    pub stuck_active: bool,
    /// Its side then, if engaged.
    pub side: Option<Side>,
    /// Rotating-force attempts counted at the start point.
    pub attempts: u32,
    /// The force terms at the start point, µm/s².
    pub forces: Forces,
}
