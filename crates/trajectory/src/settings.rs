//! Settings of the global search, the corridor builder and the trajectory optimiser, with
//! validated defaults.
//!
//! # Where the limits come from (docs/physics.md)
//! - **Speed** `max_speed_um_s = κ·f_so = 2.5 µm × 10 Hz = 25 µm/s`: above the step-out
//!   frequency the body's rotation falls behind the field and the forward speed drops (eq. 1),
//!   so κ·f_so is the robot's top speed at the default 10 mT field.
//! - **Acceleration** `max_accel_um_s2 = v_max·ω_max = 25 µm/s × 1 rad/s = 25 µm/s²`. The robot
//!   is overdamped (Re ≈ 2.5·10⁻³): its speed follows the field frequency within milliseconds,
//!   so the tangential acceleration is not what limits it. What does is the bounded yaw rate
//!   ω_max = 1 rad/s of the body turning toward the field axis: a path of curvature κ_p at speed
//!   v needs a yaw rate v·κ_p, i.e. a lateral acceleration a_n = v²κ_p ≤ v·ω_max. At top speed
//!   this is 25 µm/s². The same bound is applied to the whole acceleration vector (it also
//!   keeps the current changes gentle, the paper's argument for minimising jerk against coil
//!   hysteresis). It is a setting: below top speed the true yaw bound is tighter (a_n ≤ v·ω_max)
//!   and is not convex, so the path follower's look-ahead (L = 2·R_min, eq. 17) absorbs it.
//! - **Cruise** `cruise_speed_um_s = κ·f_nominal = 2.5 µm × 8 Hz = 20 µm/s` (planner.nominal_hz):
//!   time allocation plans for 80 % of top speed, leaving the follower headroom to correct.

use crate::error::TrajectoryError;
use helinav_core::robot::{DEFAULT_FIELD_MT, RobotParams, step_out_hz};
use helinav_planning::{OccupancyGrid, PlannerKind, inflate, inflate_true};

/// Which cells inflating the map by a radius blocks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Inflation {
    /// Every cell whose centre is within the radius of a blocked cell's centre
    /// ([`helinav_planning::inflate`]). The default.
    CellCentres,
    /// Every cell whose centre is within the radius of a blocked cell's square, the true
    /// obstacle geometry ([`helinav_planning::inflate_true`]): a path through free cell centres
    /// keeps the full radius from the obstacles.
    CellSquares,
}

impl Inflation {
    /// `grid` inflated by `radius_um` µm by this rule.
    pub fn apply(self, grid: &OccupancyGrid, radius_um: f64) -> OccupancyGrid {
        match self {
            Inflation::CellCentres => inflate(grid, radius_um),
            Inflation::CellSquares => inflate_true(grid, radius_um),
        }
    }
}

/// The global stage: how the map is inflated (by `inflation_radius_um`) and which optimal grid
/// search finds the path on it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GlobalSearch {
    /// The inflation rule. Default [`Inflation::CellCentres`].
    pub inflation: Inflation,
    /// The grid search. Default [`PlannerKind::Jps`].
    pub planner: PlannerKind,
}

impl Default for GlobalSearch {
    fn default() -> Self {
        GlobalSearch {
            inflation: Inflation::CellCentres,
            planner: PlannerKind::Jps,
        }
    }
}

/// How the corridor boxes are sized.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CorridorMode {
    /// Boxes grown from the path until blocked (Btraj-style cube inflation): few, large boxes.
    /// The default.
    Maximal,
    /// The paper's eq. 4: one box around each waypoint sampled every half robot length, sides
    /// at most 3/2 of the robot length (and at least 3/4 where the free space allows).
    Paper,
}

/// Which solver the QP goes to first.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum QpSolver {
    /// The banded interior-point method of [`crate::solver::ipm`] (default): the same problem,
    /// solved with the path's band structure; when it reaches no verdict (iteration limit,
    /// lost factorisation, or an infeasible problem, which it cannot certify) the same data
    /// go to Clarabel.
    Banded,
    /// Clarabel only.
    Clarabel,
}

/// Speed and acceleration limits the trajectory obeys.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Limits {
    /// Largest speed |v|, µm/s.
    pub speed_um_s: f64,
    /// Largest acceleration |a|, µm/s².
    pub accel_um_s2: f64,
}

impl Limits {
    /// Limits from the robot model (see the module docs): speed κ·f_so, acceleration
    /// speed·ω_max (κ in µm per revolution, f_so in Hz, ω_max in rad/s).
    pub fn from_robot(advance_per_rev_um: f64, step_out_hz: f64, max_yaw_rate_rad_s: f64) -> Self {
        let speed = advance_per_rev_um * step_out_hz;
        Limits {
            speed_um_s: speed,
            accel_um_s2: speed * max_yaw_rate_rad_s,
        }
    }

    /// Limits of `robot` driven by a field of `field_mt` (mT): [`Limits::from_robot`] with κ,
    /// f_so(|B|) ([`helinav_core::robot::step_out_hz`]) and ω_max from the robot model.
    pub fn for_robot(robot: &RobotParams, field_mt: f64) -> Self {
        Limits::from_robot(
            robot.advance_per_rev_um,
            step_out_hz(robot, field_mt),
            robot.max_yaw_rate_rad_s,
        )
    }
}

impl Default for Limits {
    /// The default robot at the default field (25 µm/s, 25 µm/s²).
    fn default() -> Self {
        Limits::for_robot(&RobotParams::default(), DEFAULT_FIELD_MT)
    }
}

/// Every setting of [`crate::plan_trajectory`]. Build with `TrajectorySettings::default()` and
/// change fields; [`TrajectorySettings::validate`] is called by every entry point.
#[derive(Debug, Clone, PartialEq)]
pub struct TrajectorySettings {
    /// Robot body length l_robot (eq. 4), µm. Default 75 (the paper).
    pub robot_length_um: f64,
    /// Clearance every trajectory point must keep from the true obstacles, µm: the radius the
    /// grid was inflated by. Default 45 (half the robot length plus 7.5 µm margin).
    pub inflation_radius_um: f64,
    /// The inflation rule and the grid search of the global stage
    /// ([`crate::TrajectoryPlanner::plan`]).
    pub global_search: GlobalSearch,
    /// Verification accepts clearance ≥ `inflation_radius_um − clearance_tolerance_um`. Boxes are
    /// grown with the full radius wherever the start, goal and path allow, and with at most this
    /// much less where the discretised inflation let the path come closer. Default 1 µm.
    pub clearance_tolerance_um: f64,
    /// Speed and acceleration limits.
    pub limits: Limits,
    /// Speed the time allocation plans for, µm/s (≤ `limits.speed_um_s`). Default 20.
    pub cruise_speed_um_s: f64,
    /// Acceleration the time allocation plans for, µm/s² (≤ `limits.accel_um_s2`).
    /// Default 12.5 (half the limit: the polynomial's peaks exceed the trapezoid's).
    pub alloc_accel_um_s2: f64,
    /// Corridor sizing rule. Default [`CorridorMode::Maximal`].
    pub corridor: CorridorMode,
    /// Box growth step per side per round, µm; 0 = automatic (max(cell, l_robot/4)).
    pub growth_step_um: f64,
    /// Polynomial degree N per axis and segment (eq. 5), 5..=9. Default 7.
    pub degree: usize,
    /// Weight λ of the guidance term of eq. 8, s⁻⁶ (the jerk term has units µm²/s⁵, the
    /// guidance term µm²·s). 0 gives eq. 7. Default 1e-6 (a guidance time constant of 10 s).
    pub lambda: f64,
    /// How |v| ≤ v_max and |a| ≤ a_max are imposed at the constraint points. 0 (default): the
    /// exact disc, as a second-order cone. n in 4..=64: the regular n-gon inscribed in the disc
    /// (n linear cuts; loses at most 1 − cos(π/n) of the limit, 1.9 % at 16).
    pub polygon_sides: usize,
    /// Interior points per segment where box, speed and acceleration constraints are imposed in
    /// the first solve (joints are always constrained). Default 3.
    pub constraint_points: usize,
    /// When a segment leaves its box (or a clearance check fails outside it), constrain that
    /// segment's Bernstein control points to its box (sufficient for the whole segment to stay
    /// in it, by the convex-hull property) instead of adding one more constraint point: one
    /// refinement fixes the segment for good. Falls back to constraint points if the QP with
    /// hull segments is infeasible. Default false (on the Moving AI corridors the hull condition
    /// often makes the QP infeasible and costs more solves than it saves).
    pub hull_boxes: bool,
    /// Whether a refinement also adds the midpoints between a violated τ and its neighbouring
    /// constraint points (brackets the moving peak: 4 solves instead of 5 on the benchmark).
    /// Default true; false adds the violated τ only.
    pub refine_bracket: bool,
    /// Lazy constraint generation (default true): the first QP constrains only the segment
    /// ends (every box side at τ = 0 and 1: the joints, which must lie in both boxes they
    /// join); after each solve a coarse scan ([`crate::verify::screen`]) adds box, speed and
    /// acceleration points where the solution comes within the screen band of a bound, and the
    /// QP is solved again while a bound is violated (points only near a bound are constraints
    /// the solution already meets: they stay for later rounds); then the dense verification
    /// decides (and adds points itself where it still fails). False: the fixed initial grid
    /// of `constraint_points` per segment, refined by verification only.
    pub lazy_constraints: bool,
    /// Samples per segment of the lazy-constraint scan. Default 64.
    pub screen_samples: usize,
    /// Band inside each box side within which the scan proposes a box point, µm (at most a
    /// quarter of the box). Default 0.5.
    pub screen_band_um: f64,
    /// Band below the speed and acceleration limits within which the scan proposes a point,
    /// relative. Default 0.01.
    pub screen_band_rel: f64,
    /// A proposed point that is not past its bound is skipped when a point of the same kind
    /// lies within this Δτ. Default 0.05.
    pub screen_dedup_tau: f64,
    /// Margin δ by which box rows are tightened, µm. Default 0.05.
    pub qp_box_margin_um: f64,
    /// Fraction by which speed and acceleration rows are tightened. Default 1e-4 (3e-3 saved
    /// no solve on the benchmark but made a few den520d plans need a time lengthening).
    pub qp_limit_margin_rel: f64,
    /// The QP solver's relative and absolute optimality-gap tolerance. Default 1e-10 (Clarabel's
    /// 1e-8 leaves λ's small share of the objective unresolved: the λ test needs 1e-10).
    pub qp_tol_gap: f64,
    /// Clarabel's iterative refinement of the KKT solves. Default true. Off, the solver time
    /// per iteration drops by ≈ 30 % and every test passes, but the less accurate iterates led
    /// Clarabel to certify a feasible benchmark QP infeasible (a fallback to the fixed grid, 3×
    /// slower): kept for experiments only.
    pub qp_iterative_refinement: bool,
    /// The QP solver ([`QpSolver`]). Default [`QpSolver::Banded`].
    pub qp_solver: QpSolver,
    /// Gap tolerance of the banded solver's exploratory lazy rounds (their solutions only
    /// choose constraint points); the last round is resumed from its iterate to `qp_tol_gap`.
    /// Default 1e-8 (never below `qp_tol_gap`; 1e-6 let more points through unnoticed and cost
    /// more rounds on the benchmark).
    pub qp_explore_tol_gap: f64,
    /// Rounds that add constraint points (scan or verification) before giving up at the
    /// current durations. Default 12.
    pub max_refinements: usize,
    /// How many times all durations may be lengthened after an infeasible QP. Default 5.
    pub max_time_retries: usize,
    /// Factor each lengthening applies. Default 1.4.
    pub retry_time_factor: f64,
    /// Largest travel between two verification samples, µm (≤ 1). Default 1.
    pub verify_step_um: f64,
    /// Shortest segment duration, s. Default 0.2.
    pub min_segment_s: f64,
}

impl Default for TrajectorySettings {
    /// The settings for the default robot at the default field.
    fn default() -> Self {
        TrajectorySettings::for_robot(&RobotParams::default(), DEFAULT_FIELD_MT)
    }
}

impl TrajectorySettings {
    /// The default settings with the robot length and the limits of `robot` driven by a field
    /// of `field_mt` (mT) ([`Limits::for_robot`]).
    pub fn for_robot(robot: &RobotParams, field_mt: f64) -> Self {
        TrajectorySettings {
            robot_length_um: robot.length_um,
            inflation_radius_um: 45.0,
            global_search: GlobalSearch::default(),
            clearance_tolerance_um: 1.0,
            limits: Limits::for_robot(robot, field_mt),
            cruise_speed_um_s: 20.0,
            alloc_accel_um_s2: 12.5,
            corridor: CorridorMode::Maximal,
            growth_step_um: 0.0,
            degree: 7,
            lambda: 1e-6,
            polygon_sides: 0,
            constraint_points: 3,
            hull_boxes: false,
            refine_bracket: true,
            lazy_constraints: true,
            screen_samples: 64,
            screen_band_um: 0.5,
            screen_band_rel: 0.01,
            screen_dedup_tau: 0.05,
            qp_box_margin_um: 0.05,
            qp_limit_margin_rel: 1e-4,
            qp_tol_gap: 1e-10,
            qp_iterative_refinement: true,
            qp_solver: QpSolver::Banded,
            qp_explore_tol_gap: 1e-8,
            max_refinements: 12,
            max_time_retries: 5,
            retry_time_factor: 1.4,
            verify_step_um: 1.0,
            min_segment_s: 0.2,
        }
    }
}

fn positive(key: &'static str, v: f64) -> Result<(), TrajectoryError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(TrajectoryError::BadSetting {
            key,
            why: format!("must be a positive finite number, got {v}"),
        })
    }
}

fn non_negative(key: &'static str, v: f64) -> Result<(), TrajectoryError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(TrajectoryError::BadSetting {
            key,
            why: format!("must be a finite number ≥ 0, got {v}"),
        })
    }
}

impl TrajectorySettings {
    /// Checks every field; the error names the offending one.
    pub fn validate(&self) -> Result<(), TrajectoryError> {
        positive("robot_length_um", self.robot_length_um)?;
        non_negative("inflation_radius_um", self.inflation_radius_um)?;
        non_negative("clearance_tolerance_um", self.clearance_tolerance_um)?;
        if self.clearance_tolerance_um > self.inflation_radius_um {
            return Err(TrajectoryError::BadSetting {
                key: "clearance_tolerance_um",
                why: format!(
                    "{} exceeds the inflation radius {}",
                    self.clearance_tolerance_um, self.inflation_radius_um
                ),
            });
        }
        positive("limits.speed_um_s", self.limits.speed_um_s)?;
        positive("limits.accel_um_s2", self.limits.accel_um_s2)?;
        positive("cruise_speed_um_s", self.cruise_speed_um_s)?;
        positive("qp_explore_tol_gap", self.qp_explore_tol_gap)?;
        positive("alloc_accel_um_s2", self.alloc_accel_um_s2)?;
        if self.cruise_speed_um_s > self.limits.speed_um_s {
            return Err(TrajectoryError::BadSetting {
                key: "cruise_speed_um_s",
                why: format!(
                    "{} exceeds the speed limit {}",
                    self.cruise_speed_um_s, self.limits.speed_um_s
                ),
            });
        }
        if self.alloc_accel_um_s2 > self.limits.accel_um_s2 {
            return Err(TrajectoryError::BadSetting {
                key: "alloc_accel_um_s2",
                why: format!(
                    "{} exceeds the acceleration limit {}",
                    self.alloc_accel_um_s2, self.limits.accel_um_s2
                ),
            });
        }
        non_negative("growth_step_um", self.growth_step_um)?;
        if !(5..=9).contains(&self.degree) {
            return Err(TrajectoryError::BadSetting {
                key: "degree",
                why: format!("must be in 5..=9, got {}", self.degree),
            });
        }
        non_negative("lambda", self.lambda)?;
        if self.polygon_sides != 0 && !(4..=64).contains(&self.polygon_sides) {
            return Err(TrajectoryError::BadSetting {
                key: "polygon_sides",
                why: format!(
                    "must be 0 (exact cone) or in 4..=64, got {}",
                    self.polygon_sides
                ),
            });
        }
        if self.constraint_points > 64 {
            return Err(TrajectoryError::BadSetting {
                key: "constraint_points",
                why: format!("must be ≤ 64, got {}", self.constraint_points),
            });
        }
        if !(self.retry_time_factor.is_finite() && self.retry_time_factor > 1.0) {
            return Err(TrajectoryError::BadSetting {
                key: "retry_time_factor",
                why: format!(
                    "must be a finite number > 1, got {}",
                    self.retry_time_factor
                ),
            });
        }
        positive("verify_step_um", self.verify_step_um)?;
        if self.verify_step_um > 1.0 {
            return Err(TrajectoryError::BadSetting {
                key: "verify_step_um",
                why: format!(
                    "must be ≤ 1 µm (verification samples at least every 1 µm), got {}",
                    self.verify_step_um
                ),
            });
        }
        positive("min_segment_s", self.min_segment_s)?;
        if !(4..=4096).contains(&self.screen_samples) {
            return Err(TrajectoryError::BadSetting {
                key: "screen_samples",
                why: format!("must be in 4..=4096, got {}", self.screen_samples),
            });
        }
        non_negative("screen_band_um", self.screen_band_um)?;
        non_negative("screen_band_rel", self.screen_band_rel)?;
        if self.screen_band_rel >= 1.0 {
            return Err(TrajectoryError::BadSetting {
                key: "screen_band_rel",
                why: format!("must be below 1, got {}", self.screen_band_rel),
            });
        }
        non_negative("screen_dedup_tau", self.screen_dedup_tau)?;
        non_negative("qp_box_margin_um", self.qp_box_margin_um)?;
        non_negative("qp_limit_margin_rel", self.qp_limit_margin_rel)?;
        if self.qp_limit_margin_rel >= 0.5 {
            return Err(TrajectoryError::BadSetting {
                key: "qp_limit_margin_rel",
                why: format!("must be below 0.5, got {}", self.qp_limit_margin_rel),
            });
        }
        positive("qp_tol_gap", self.qp_tol_gap)?;
        Ok(())
    }

    /// Clearance verification demands, µm: `inflation_radius_um − clearance_tolerance_um`.
    pub fn required_clearance_um(&self) -> f64 {
        self.inflation_radius_um - self.clearance_tolerance_um
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_validate_and_limits_follow_the_robot_model() {
        let s = TrajectorySettings::default();
        s.validate().unwrap();
        assert!((s.limits.speed_um_s - 25.0).abs() < 1e-12);
        assert!((s.limits.accel_um_s2 - 25.0).abs() < 1e-12);
        let l = Limits::from_robot(2.5, 20.0, 0.5);
        assert!((l.speed_um_s - 50.0).abs() < 1e-12 && (l.accel_um_s2 - 25.0).abs() < 1e-12);
    }

    #[test]
    fn settings_for_a_robot_take_its_length_and_its_limits_at_the_field() {
        // κ = 3 µm, f_so = 12 Hz at 10 mT with f_so ∝ B²: at 5 mT f_so = 3 Hz, so the top speed
        // is 9 µm/s and the acceleration bound 9 µm/s × 0.5 rad/s = 4.5 µm/s².
        let robot = RobotParams {
            length_um: 100.0,
            advance_per_rev_um: 3.0,
            step_out_hz: 12.0,
            max_yaw_rate_rad_s: 0.5,
            ..RobotParams::default()
        };
        let s = TrajectorySettings::for_robot(&robot, 5.0);
        assert_eq!(s.robot_length_um, 100.0);
        assert!((s.limits.speed_um_s - 9.0).abs() < 1e-12);
        assert!((s.limits.accel_um_s2 - 4.5).abs() < 1e-12);
        // The default is the default robot at the default field: 75 µm, 25 µm/s, 25 µm/s².
        let d = TrajectorySettings::default();
        assert_eq!(d.robot_length_um, 75.0);
        assert_eq!((d.limits.speed_um_s, d.limits.accel_um_s2), (25.0, 25.0));
    }

    #[test]
    fn bad_settings_name_their_key() {
        let s = TrajectorySettings {
            lambda: f64::NAN,
            ..Default::default()
        };
        match s.validate() {
            Err(TrajectoryError::BadSetting { key, .. }) => assert_eq!(key, "lambda"),
            other => panic!("{other:?}"),
        }
        let s = TrajectorySettings {
            degree: 4,
            ..Default::default()
        };
        assert!(matches!(
            s.validate(),
            Err(TrajectoryError::BadSetting { key: "degree", .. })
        ));
        let s = TrajectorySettings {
            cruise_speed_um_s: 30.0,
            ..Default::default()
        };
        assert!(s.validate().is_err());
    }
}
