//! The navigation supervisor's state machine (docs/design.md §3.9): plan → track →
//! emergency (IAPF) → rejoin → track … → arrived, or a safe stop / failure with a reason.
//!
//! The machine is a pure function of the current state and what this frame established
//! ([`ModeInputs`]): it decides the mode and asks for actions (start a global replan, enter an
//! emergency); it never touches the plant, the map or the planners itself, so that every
//! transition can be tested on a scripted sequence of inputs.
//!
//! ```text
//!            map ready        plan arrives                 blocked within the horizon
//!   Survey ───────────► Plan ─────────────► Track ─────────────────────────────► Emergency
//!                        │ no path            │ ▲  blocked further ahead               │ │
//!                        ▼                    │ │  ──► Replan (keeps tracking) ─┐      │ │ past the obstacle
//!                      Failed                 │ └──── plan arrives ◄───────────┘      │ ▼
//!                                             │ ◄──────────── back on the path ───── Rejoin
//!                                             ▼ goal reached
//!                                          Arrived      local planner stuck / replan failed → SafeStop
//! ```
//! Any non-terminal mode drops to `Coast` on a frame without a pose and to `Watchdog` (coils
//! off) when no pose has arrived for the watchdog time; it resumes where it was when poses
//! return.

use serde::Serialize;

/// A navigation mode: what the loop does this frame (logged every frame).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum NavMode {
    /// Building the first map from full camera frames (coils off).
    Survey,
    /// Waiting for the first global plan (coils off).
    Plan,
    /// Following the global trajectory.
    Track,
    /// Following the IAPF local path around an obstacle that blocks the path near ahead.
    Emergency,
    /// Past the obstacle: back onto the global trajectory.
    Rejoin,
    /// Following the global trajectory while a global replan runs beside the loop.
    Replan,
    /// No pose this frame: the controller coasts on its prediction.
    Coast,
    /// No pose for the watchdog time: coils off until a pose arrives.
    Watchdog,
    /// At the goal: coils off (terminal).
    Arrived,
    /// Stopped safely (coils off) with a reason (terminal).
    SafeStop,
    /// The task could not be started or went wrong (terminal).
    Failed,
}

impl NavMode {
    /// The mode's name, as logged.
    pub fn as_str(self) -> &'static str {
        match self {
            NavMode::Survey => "survey",
            NavMode::Plan => "plan",
            NavMode::Track => "track",
            NavMode::Emergency => "emergency",
            NavMode::Rejoin => "rejoin",
            NavMode::Replan => "replan",
            NavMode::Coast => "coast",
            NavMode::Watchdog => "watchdog",
            NavMode::Arrived => "arrived",
            NavMode::SafeStop => "safe-stop",
            NavMode::Failed => "failed",
        }
    }

    /// Arrived, SafeStop and Failed end the run.
    pub fn is_terminal(self) -> bool {
        matches!(self, NavMode::Arrived | NavMode::SafeStop | NavMode::Failed)
    }

    /// Modes in which the coils are off.
    pub fn coils_off(self) -> bool {
        matches!(
            self,
            NavMode::Survey
                | NavMode::Plan
                | NavMode::Watchdog
                | NavMode::Arrived
                | NavMode::SafeStop
                | NavMode::Failed
        )
    }

    /// Modes that follow the global trajectory.
    pub fn follows_global(self) -> bool {
        matches!(self, NavMode::Track | NavMode::Rejoin | NavMode::Replan)
    }
}

/// The remaining trajectory is blocked (by the map or a moving obstacle's prediction).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlockAhead {
    /// Time until the robot, on its plan, reaches the blocked point, s.
    pub time_to_collision_s: f64,
    /// The blocked point lies within the emergency horizon.
    pub within_horizon: bool,
}

/// The local (IAPF) path's state, in an emergency.
#[derive(Debug, Clone, PartialEq)]
pub enum LocalStatus {
    /// Following the local path.
    Following,
    /// At the local path's end, past the obstacle.
    PastObstacle,
    /// The local target has stayed blocked: a global replan is needed.
    TargetBlocked,
    /// The local planner gave up (local minimum, oscillation, no free local target).
    Stuck(String),
}

/// The global replan beside the loop.
#[derive(Debug, Clone, PartialEq)]
pub enum ReplanStatus {
    /// None running.
    Idle,
    /// One is running.
    Pending,
    /// One arrived this frame and is valid from the robot's state now.
    Arrived,
    /// One failed this frame (why).
    Failed(String),
}

/// What this frame established, for the state machine.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeInputs {
    /// A valid pose was measured this frame.
    pub pose: bool,
    /// No valid pose for the watchdog time.
    pub watchdog: bool,
    /// The first map is complete.
    pub map_ready: bool,
    /// The remaining global trajectory is blocked.
    pub blockage: Option<BlockAhead>,
    /// The local path's state (only meaningful in an emergency).
    pub local: LocalStatus,
    /// The replan's state.
    pub replan: ReplanStatus,
    /// The estimated robot is at the goal (within the arrival tolerance, plan's end reached).
    pub at_goal: bool,
    /// Back on the global trajectory (within the rejoin band).
    pub rejoined: bool,
    /// The run's time is up.
    pub time_up: bool,
    /// A fault the supervisor must stop for (camera stopped, obstacle on the robot, coils
    /// that cannot make the field): safe stop with this reason.
    pub fault_stop: Option<String>,
}

impl Default for ModeInputs {
    fn default() -> Self {
        ModeInputs {
            pose: true,
            watchdog: false,
            map_ready: false,
            blockage: None,
            local: LocalStatus::Following,
            replan: ReplanStatus::Idle,
            at_goal: false,
            rejoined: false,
            time_up: false,
            fault_stop: None,
        }
    }
}

/// What the loop must do because of a transition.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Actions {
    /// Start a global replan from the robot's state (the initial plan included).
    pub start_replan: bool,
    /// A new emergency begins: plan the local path.
    pub enter_emergency: bool,
    /// Adopt the replan that arrived.
    pub adopt_plan: bool,
}

/// The machine's state: the mode and the mode to resume after Coast/Watchdog.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeMachine {
    mode: NavMode,
    resume: NavMode,
    reason: Option<String>,
}

impl Default for ModeMachine {
    fn default() -> Self {
        Self::new()
    }
}

impl ModeMachine {
    /// Starts in [`NavMode::Survey`].
    pub fn new() -> Self {
        ModeMachine {
            mode: NavMode::Survey,
            resume: NavMode::Survey,
            reason: None,
        }
    }

    /// The current mode.
    pub fn mode(&self) -> NavMode {
        self.mode
    }

    /// The mode that Coast/Watchdog will resume (the mode itself otherwise).
    pub fn underlying(&self) -> NavMode {
        self.resume
    }

    /// Why the machine ended in SafeStop or Failed.
    pub fn reason(&self) -> Option<&str> {
        self.reason.as_deref()
    }

    /// One frame: the new mode, why it changed (`None`: unchanged), and the actions.
    pub fn step(&mut self, x: &ModeInputs) -> (NavMode, Option<String>, Actions) {
        let before = self.mode;
        let mut act = Actions::default();
        if before.is_terminal() {
            return (before, None, act);
        }
        if x.time_up {
            return self.end(
                NavMode::Failed,
                "time up before the goal was reached".into(),
            );
        }
        if let Some(why) = &x.fault_stop {
            return self.end(NavMode::SafeStop, why.clone());
        }
        let (next, why) = self.decide(x, &mut act);
        if next.is_terminal() {
            return self.end(next, why.unwrap_or_default());
        }
        // Coast and watchdog overlay the underlying mode.
        let shown = if !x.pose && x.watchdog && !matches!(next, NavMode::Survey | NavMode::Plan) {
            NavMode::Watchdog
        } else if !x.pose && !matches!(next, NavMode::Survey | NavMode::Plan) {
            NavMode::Coast
        } else {
            next
        };
        self.resume = next;
        self.mode = shown;
        let why = if shown != before {
            Some(why.unwrap_or_else(|| match shown {
                NavMode::Watchdog => "no valid pose for the watchdog time".into(),
                NavMode::Coast => "no pose this frame".into(),
                _ => "pose back".into(),
            }))
        } else {
            None
        };
        (shown, why, act)
    }

    fn end(&mut self, mode: NavMode, why: String) -> (NavMode, Option<String>, Actions) {
        self.mode = mode;
        self.resume = mode;
        self.reason = Some(why.clone());
        (mode, Some(why), Actions::default())
    }

    /// The underlying transition (poses aside).
    fn decide(&self, x: &ModeInputs, act: &mut Actions) -> (NavMode, Option<String>) {
        use NavMode::*;
        let cur = self.resume;
        let s = |m: NavMode, w: &str| (m, Some(w.to_string()));
        match cur {
            Survey => {
                if x.map_ready {
                    act.start_replan = true;
                    s(Plan, "map ready: planning")
                } else {
                    (Survey, None)
                }
            }
            Plan => match &x.replan {
                ReplanStatus::Arrived => {
                    act.adopt_plan = true;
                    s(Track, "plan ready")
                }
                ReplanStatus::Failed(w) => (Failed, Some(format!("no plan: {w}"))),
                ReplanStatus::Idle => {
                    act.start_replan = true;
                    (Plan, None)
                }
                ReplanStatus::Pending => (Plan, None),
            },
            Track | Rejoin | Replan => {
                if x.at_goal {
                    return s(Arrived, "at the goal");
                }
                if let ReplanStatus::Arrived = x.replan {
                    act.adopt_plan = true;
                    return s(Track, "replan adopted");
                }
                match x.blockage {
                    Some(b) if b.within_horizon => {
                        act.enter_emergency = true;
                        s(Emergency, "path blocked within the emergency horizon")
                    }
                    Some(_) => match &x.replan {
                        ReplanStatus::Failed(w) => (SafeStop, Some(format!("replan failed: {w}"))),
                        ReplanStatus::Idle => {
                            act.start_replan = true;
                            s(Replan, "path blocked further ahead: replanning")
                        }
                        _ => (Replan, None),
                    },
                    None => match (&x.replan, cur) {
                        // The blockage cleared before the replan arrived: carry on.
                        (ReplanStatus::Failed(_), Replan) => s(Track, "blockage cleared"),
                        (_, Rejoin) if x.rejoined => s(Track, "back on the path"),
                        (_, Replan) if x.replan == ReplanStatus::Idle => {
                            s(Track, "blockage cleared")
                        }
                        _ => (cur, None),
                    },
                }
            }
            Emergency => {
                if x.at_goal {
                    return s(Arrived, "at the goal");
                }
                if let ReplanStatus::Arrived = x.replan {
                    act.adopt_plan = true;
                    return s(Track, "replan adopted");
                }
                match &x.local {
                    LocalStatus::Stuck(w) => (SafeStop, Some(format!("local planner: {w}"))),
                    LocalStatus::PastObstacle => s(Rejoin, "past the obstacle"),
                    LocalStatus::TargetBlocked => match &x.replan {
                        ReplanStatus::Idle => {
                            act.start_replan = true;
                            (Emergency, Some("local target blocked: replanning".into()))
                        }
                        ReplanStatus::Failed(w) => (
                            SafeStop,
                            Some(format!("local target blocked, replan failed: {w}")),
                        ),
                        _ => (Emergency, None),
                    },
                    LocalStatus::Following => (Emergency, None),
                }
            }
            Coast | Watchdog | Arrived | SafeStop | Failed => (cur, None),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(seq: &[ModeInputs]) -> (Vec<NavMode>, Vec<Actions>, ModeMachine) {
        let mut m = ModeMachine::new();
        let mut modes = vec![];
        let mut acts = vec![];
        for x in seq {
            let (mode, _, a) = m.step(x);
            modes.push(mode);
            acts.push(a);
        }
        (modes, acts, m)
    }

    fn ready() -> ModeInputs {
        ModeInputs {
            map_ready: true,
            ..Default::default()
        }
    }

    fn with(f: impl FnOnce(&mut ModeInputs)) -> ModeInputs {
        let mut x = ready();
        f(&mut x);
        x
    }

    fn pending() -> ModeInputs {
        with(|x| x.replan = ReplanStatus::Pending)
    }

    fn arrived() -> ModeInputs {
        with(|x| x.replan = ReplanStatus::Arrived)
    }

    #[test]
    fn survey_plan_track_arrive() {
        let seq = [
            ModeInputs::default(),
            ready(),
            pending(),
            arrived(),
            ready(),
            with(|x| x.at_goal = true),
            ready(),
        ];
        let (modes, acts, m) = run(&seq);
        use NavMode::*;
        assert_eq!(modes, [Survey, Plan, Plan, Track, Track, Arrived, Arrived]);
        assert!(acts[1].start_replan && !acts[2].start_replan);
        assert!(acts[3].adopt_plan);
        assert_eq!(m.reason(), Some("at the goal"));
    }

    #[test]
    fn no_plan_fails_with_the_reason() {
        let seq = [
            ready(),
            with(|x| x.replan = ReplanStatus::Failed("no path".into())),
        ];
        let (modes, _, m) = run(&seq);
        assert_eq!(modes, [NavMode::Plan, NavMode::Failed]);
        assert_eq!(m.reason(), Some("no plan: no path"));
    }

    fn to_track() -> Vec<ModeInputs> {
        vec![ready(), arrived()]
    }

    fn near() -> Option<BlockAhead> {
        Some(BlockAhead {
            time_to_collision_s: 2.0,
            within_horizon: true,
        })
    }

    fn far() -> Option<BlockAhead> {
        Some(BlockAhead {
            time_to_collision_s: 20.0,
            within_horizon: false,
        })
    }

    #[test]
    fn popup_emergency_rejoin_track() {
        let mut seq = to_track();
        seq.push(with(|x| x.blockage = near()));
        seq.push(with(|x| x.blockage = near()));
        seq.push(ready());
        seq.push(with(|x| x.local = LocalStatus::PastObstacle));
        seq.push(ready());
        seq.push(with(|x| x.rejoined = true));
        let (modes, acts, _) = run(&seq);
        use NavMode::*;
        assert_eq!(
            modes,
            [
                Plan, Track, Emergency, Emergency, Emergency, Rejoin, Rejoin, Track
            ]
        );
        // One emergency entered, not one per blocked frame.
        assert_eq!(acts.iter().filter(|a| a.enter_emergency).count(), 1);
        assert!(acts[2].enter_emergency);
    }

    #[test]
    fn blockage_far_ahead_replans_while_tracking() {
        let mut seq = to_track();
        seq.push(with(|x| x.blockage = far()));
        seq.push(with(|x| {
            x.blockage = far();
            x.replan = ReplanStatus::Pending
        }));
        seq.push(arrived());
        let (modes, acts, _) = run(&seq);
        use NavMode::*;
        assert_eq!(modes, [Plan, Track, Replan, Replan, Track]);
        assert!(acts[2].start_replan && !acts[3].start_replan && acts[4].adopt_plan);
    }

    #[test]
    fn blockage_coming_near_during_a_replan_is_an_emergency_and_the_replan_is_adopted() {
        let mut seq = to_track();
        seq.push(with(|x| x.blockage = far()));
        seq.push(with(|x| {
            x.blockage = near();
            x.replan = ReplanStatus::Pending
        }));
        seq.push(arrived());
        let (modes, acts, _) = run(&seq);
        use NavMode::*;
        assert_eq!(modes, [Plan, Track, Replan, Emergency, Track]);
        assert!(acts[3].enter_emergency && acts[4].adopt_plan);
    }

    #[test]
    fn failed_replan_with_far_blockage_stops_safely() {
        let mut seq = to_track();
        seq.push(with(|x| x.blockage = far()));
        seq.push(with(|x| {
            x.blockage = far();
            x.replan = ReplanStatus::Failed("goal enclosed".into())
        }));
        let (modes, _, m) = run(&seq);
        assert_eq!(modes.last(), Some(&NavMode::SafeStop));
        assert_eq!(m.reason(), Some("replan failed: goal enclosed"));
    }

    #[test]
    fn a_fault_stop_ends_any_live_mode_in_a_safe_stop_with_its_reason() {
        for live in [ready(), pending(), arrived()] {
            let stop = with(|x| x.fault_stop = Some("camera: gone".into()));
            let (modes, acts, m) = run(&[ModeInputs::default(), live.clone(), stop, ready()]);
            assert_eq!(modes[2], NavMode::SafeStop, "{modes:?}");
            assert_eq!(modes[3], NavMode::SafeStop, "stays stopped");
            assert_eq!(acts[2], Actions::default(), "no action at the stop");
            assert_eq!(m.reason(), Some("camera: gone"));
            assert!(NavMode::SafeStop.coils_off());
        }
    }

    #[test]
    fn stuck_local_planner_stops_safely_and_stays_stopped() {
        let mut seq = to_track();
        seq.push(with(|x| x.blockage = near()));
        seq.push(with(|x| {
            x.local = LocalStatus::Stuck("local minimum".into())
        }));
        seq.push(arrived());
        seq.push(with(|x| x.at_goal = true));
        let (modes, _, m) = run(&seq);
        use NavMode::*;
        assert_eq!(
            modes,
            [Plan, Track, Emergency, SafeStop, SafeStop, SafeStop]
        );
        assert_eq!(m.reason(), Some("local planner: local minimum"));
    }

    #[test]
    fn blocked_local_target_replans_and_adopts() {
        let mut seq = to_track();
        seq.push(with(|x| x.blockage = near()));
        seq.push(with(|x| x.local = LocalStatus::TargetBlocked));
        seq.push(with(|x| {
            x.local = LocalStatus::TargetBlocked;
            x.replan = ReplanStatus::Pending
        }));
        seq.push(arrived());
        let (modes, acts, _) = run(&seq);
        use NavMode::*;
        assert_eq!(modes, [Plan, Track, Emergency, Emergency, Emergency, Track]);
        assert!(acts[3].start_replan && !acts[4].start_replan && acts[5].adopt_plan);
    }

    #[test]
    fn lost_poses_coast_then_watchdog_then_resume() {
        let mut seq = to_track();
        seq.push(with(|x| x.pose = false));
        seq.push(with(|x| {
            x.pose = false;
            x.watchdog = true
        }));
        seq.push(ready());
        let (modes, _, m) = run(&seq);
        use NavMode::*;
        assert_eq!(modes, [Plan, Track, Coast, Watchdog, Track]);
        assert_eq!(m.underlying(), Track);
        // In an emergency the machine resumes the emergency.
        let mut seq = to_track();
        seq.push(with(|x| x.blockage = near()));
        seq.push(with(|x| x.pose = false));
        seq.push(ready());
        let (modes, _, _) = run(&seq);
        assert_eq!(modes[2..], [Emergency, Coast, Emergency]);
    }

    #[test]
    fn time_up_fails_from_any_live_mode() {
        for prefix in [vec![], to_track()] {
            let mut seq = prefix;
            seq.push(with(|x| x.time_up = true));
            let (modes, _, m) = run(&seq);
            assert_eq!(modes.last(), Some(&NavMode::Failed));
            assert!(m.reason().unwrap().contains("time up"));
        }
    }

    #[test]
    fn coils_are_off_exactly_in_the_passive_modes() {
        use NavMode::*;
        for m in [Survey, Plan, Watchdog, Arrived, SafeStop, Failed] {
            assert!(m.coils_off(), "{m:?}");
        }
        for m in [Track, Emergency, Rejoin, Replan, Coast] {
            assert!(!m.coils_off(), "{m:?}");
        }
    }
}
