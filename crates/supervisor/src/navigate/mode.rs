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
//!                                          Arrived
//! ```
//! Give-up rules hand over upward (SPEC §3.10): a stuck local planner, or a local target that
//! stays blocked, starts a global replan from the moving state (the loop holds or backs away
//! meanwhile); a replan that fails for any reason but "no path" is started again, up to
//! [`MAX_REPLAN_ATTEMPTS`] in a row; only a global planner that keeps finding no path in the
//! world model ([`ReplanStatus::NoPath`]) for [`NO_PATH_PATIENCE_S`], or that many failures,
//! ends in a safe stop.
//! Any non-terminal mode drops to `Coast` on a frame without a pose and to `Watchdog` (coils
//! off) when no pose has arrived for the watchdog time; it resumes where it was when poses
//! return.

use serde::Serialize;

/// Consecutive failed replans (other than "no path") before the machine stops safely.
pub const MAX_REPLAN_ATTEMPTS: u32 = 3;

/// How long the global planner may keep finding no path before the machine stops safely, s:
/// a mover passing through a narrow gap, or a shape estimate still settling, can close the map
/// for a while; replans are started again meanwhile.
pub const NO_PATH_PATIENCE_S: f64 = 20.0;

/// A yield ends once the mover has stayed clear of the path (and of the robot) this long, s:
/// a crossing mover's prediction grazes the path's time-stamped samples on and off while the
/// robot stands, and leaving at the first clear frame made it creep toward the mover, one
/// frame of tracking at a time.
pub const YIELD_CLEAR_S: f64 = 0.5;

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
    /// Holding position while a moving obstacle passes: its prediction blocks the path within
    /// the emergency horizon, or reaches the robot where it stands (the robot steps aside).
    Yield,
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
            NavMode::Yield => "yield",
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
    /// The blockage is a moving obstacle's prediction (on the path, or reaching the robot where
    /// it stands): the robot waits for it to pass.
    pub yield_to_mover: bool,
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
    /// One failed this frame for a reason other than the world having no path (why): the
    /// machine starts another, up to [`MAX_REPLAN_ATTEMPTS`] in a row.
    Failed(String),
    /// The global planner found no path to the goal in the world model (why): the task cannot
    /// go on.
    NoPath(String),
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
    /// The frame's time, s.
    pub t_s: f64,
    /// A moving obstacle's prediction reaches the robot where it stands within the threat
    /// horizon: it yields (and steps aside) before anything else.
    pub mover_threat: bool,
    /// The robot stands farther from the global plan than it may steer back across (after a
    /// step aside or a back-out): outside an emergency or a rejoin it replans from where it
    /// stands, holding meanwhile.
    pub off_plan: bool,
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
            t_s: 0.0,
            mover_threat: false,
            off_plan: false,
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
    /// Failed replans in a row (reset when a plan is adopted).
    failures: u32,
    /// Since when the global planner has found no path, s (reset when a plan is adopted).
    no_path_since: Option<f64>,
    /// Since when a yield's mover has been clear, s.
    clear_since: Option<f64>,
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
            failures: 0,
            no_path_since: None,
            clear_since: None,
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

    /// A failed replan: another is started, unless this was the last attempt (then `give_up`
    /// with the reason).
    fn replan_failed(
        &mut self,
        why: &str,
        stay: NavMode,
        give_up: NavMode,
        context: &str,
        act: &mut Actions,
    ) -> (NavMode, Option<String>) {
        self.failures += 1;
        if self.failures >= MAX_REPLAN_ATTEMPTS {
            return (
                give_up,
                Some(format!(
                    "{context}: replan failed {} times in a row: {why}",
                    self.failures
                )),
            );
        }
        act.start_replan = true;
        (
            stay,
            Some(format!("{context}: replan failed ({why}): replanning")),
        )
    }

    /// The global planner found no path: another replan is started, unless it has found none
    /// for [`NO_PATH_PATIENCE_S`] (then `give_up` with the reason).
    fn no_path(
        &mut self,
        why: &str,
        t_s: f64,
        stay: NavMode,
        give_up: (NavMode, &str),
        act: &mut Actions,
    ) -> (NavMode, Option<String>) {
        let since = *self.no_path_since.get_or_insert(t_s);
        if t_s - since >= NO_PATH_PATIENCE_S {
            return (give_up.0, Some(format!("{}{why}", give_up.1)));
        }
        act.start_replan = true;
        (stay, Some(format!("no path yet ({why}): replanning")))
    }

    /// Adopt the plan that arrived.
    fn adopt(&mut self, act: &mut Actions, why: &str) -> (NavMode, Option<String>) {
        self.failures = 0;
        self.no_path_since = None;
        act.adopt_plan = true;
        (NavMode::Track, Some(why.to_string()))
    }

    /// The underlying transition (poses aside).
    fn decide(&mut self, x: &ModeInputs, act: &mut Actions) -> (NavMode, Option<String>) {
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
                ReplanStatus::Arrived => self.adopt(act, "plan ready"),
                ReplanStatus::NoPath(w) => {
                    let w = w.clone();
                    self.no_path(&w, x.t_s, Plan, (Failed, "no plan: "), act)
                }
                ReplanStatus::Failed(w) => {
                    let w = w.clone();
                    let (m, why) = self.replan_failed(&w, Plan, Failed, "first plan", act);
                    if m == Failed {
                        (Failed, Some(format!("no plan: {w}")))
                    } else {
                        (m, why)
                    }
                }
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
                    return self.adopt(act, "replan adopted");
                }
                match x.blockage {
                    Some(b) if b.within_horizon && b.yield_to_mover => s(
                        Yield,
                        "a moving obstacle crosses the path ahead: waiting for it to pass",
                    ),
                    Some(b) if b.within_horizon => {
                        act.enter_emergency = true;
                        s(Emergency, "path blocked within the emergency horizon")
                    }
                    _ if x.blockage.is_some() || (x.off_plan && cur != Rejoin) => {
                        let what = if x.blockage.is_some() {
                            (
                                "path blocked ahead",
                                "path blocked further ahead: replanning",
                            )
                        } else {
                            ("off the path", "off the path: replanning from here")
                        };
                        match &x.replan {
                            ReplanStatus::NoPath(w) => {
                                let w = w.clone();
                                let stop = (SafeStop, "no path to the goal: ");
                                self.no_path(&w, x.t_s, Replan, stop, act)
                            }
                            ReplanStatus::Failed(w) => {
                                let w = w.clone();
                                self.replan_failed(&w, Replan, SafeStop, what.0, act)
                            }
                            ReplanStatus::Idle => {
                                act.start_replan = true;
                                s(Replan, what.1)
                            }
                            _ => (Replan, None),
                        }
                    }
                    _ => match (&x.replan, cur) {
                        // The blockage cleared before the replan arrived: carry on.
                        (ReplanStatus::Failed(_) | ReplanStatus::NoPath(_), Replan) => {
                            s(Track, "blockage cleared")
                        }
                        (_, Rejoin) if x.rejoined => s(Track, "back on the path"),
                        (_, Replan) if x.replan == ReplanStatus::Idle => {
                            s(Track, "blockage cleared")
                        }
                        _ => (cur, None),
                    },
                }
            }
            Yield => {
                if x.at_goal {
                    return s(Arrived, "at the goal");
                }
                if let ReplanStatus::Arrived = x.replan {
                    return self.adopt(act, "replan adopted");
                }
                if x.mover_threat {
                    self.clear_since = None;
                    return (Yield, None);
                }
                let clear = !matches!(x.blockage, Some(b) if b.within_horizon);
                if clear {
                    let since = *self.clear_since.get_or_insert(x.t_s);
                    if x.t_s - since < YIELD_CLEAR_S {
                        return (Yield, None);
                    }
                }
                self.clear_since = None;
                match x.blockage {
                    Some(b) if b.within_horizon && b.yield_to_mover => (Yield, None),
                    Some(b) if b.within_horizon => {
                        act.enter_emergency = true;
                        s(Emergency, "path blocked within the emergency horizon")
                    }
                    _ if x.off_plan => {
                        act.start_replan = x.replan == ReplanStatus::Idle;
                        s(
                            Replan,
                            "the moving obstacle has passed, off the path: replanning from here",
                        )
                    }
                    _ => s(Track, "the moving obstacle has passed"),
                }
            }
            Emergency => {
                if x.at_goal {
                    return s(Arrived, "at the goal");
                }
                if x.mover_threat {
                    return s(
                        Yield,
                        "a moving obstacle comes at the robot: stepping aside",
                    );
                }
                match &x.replan {
                    ReplanStatus::Arrived => return self.adopt(act, "replan adopted"),
                    ReplanStatus::NoPath(w) => {
                        let w = w.clone();
                        let stop = (SafeStop, "no path to the goal: ");
                        return self.no_path(&w, x.t_s, Emergency, stop, act);
                    }
                    ReplanStatus::Failed(w) => {
                        let w = w.clone();
                        return self.replan_failed(&w, Emergency, SafeStop, "emergency", act);
                    }
                    ReplanStatus::Idle | ReplanStatus::Pending => {}
                }
                let idle = x.replan == ReplanStatus::Idle;
                match &x.local {
                    LocalStatus::Stuck(w) if idle => {
                        act.start_replan = true;
                        (
                            Emergency,
                            Some(format!("local planner: {w}: replanning globally")),
                        )
                    }
                    LocalStatus::TargetBlocked if idle => {
                        act.start_replan = true;
                        (Emergency, Some("local target blocked: replanning".into()))
                    }
                    LocalStatus::PastObstacle => s(Rejoin, "past the obstacle"),
                    _ => (Emergency, None),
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

    fn no_path_at(t_s: f64, f: impl Fn(&mut ModeInputs)) -> ModeInputs {
        with(|x| {
            f(x);
            x.replan = ReplanStatus::NoPath("no path".into());
            x.t_s = t_s;
        })
    }

    #[test]
    fn no_plan_is_retried_for_the_patience_then_fails_with_the_reason() {
        let seq = [
            ready(),
            no_path_at(1.0, |_| {}),
            pending(),
            no_path_at(1.0 + NO_PATH_PATIENCE_S - 0.1, |_| {}),
            pending(),
            no_path_at(1.0 + NO_PATH_PATIENCE_S, |_| {}),
        ];
        let (modes, acts, m) = run(&seq);
        use NavMode::*;
        assert_eq!(modes, [Plan, Plan, Plan, Plan, Plan, Failed]);
        assert!(acts[1].start_replan && acts[3].start_replan && !acts[5].start_replan);
        assert_eq!(m.reason(), Some("no plan: no path"));
    }

    #[test]
    fn a_failed_first_plan_is_tried_again_then_fails() {
        let fail = || with(|x| x.replan = ReplanStatus::Failed("corridor".into()));
        let (modes, acts, m) = run(&[ready(), fail(), pending(), fail(), pending(), fail()]);
        use NavMode::*;
        assert_eq!(modes, [Plan, Plan, Plan, Plan, Plan, Failed]);
        assert!(acts[1].start_replan && acts[3].start_replan && !acts[5].start_replan);
        assert_eq!(m.reason(), Some("no plan: corridor"));
        // One success between failures resets the count.
        let (modes, _, _) = run(&[ready(), fail(), pending(), fail(), arrived()]);
        assert_eq!(modes.last(), Some(&Track));
    }

    fn to_track() -> Vec<ModeInputs> {
        vec![ready(), arrived()]
    }

    fn near() -> Option<BlockAhead> {
        Some(BlockAhead {
            time_to_collision_s: 2.0,
            within_horizon: true,
            yield_to_mover: false,
        })
    }

    fn far() -> Option<BlockAhead> {
        Some(BlockAhead {
            time_to_collision_s: 20.0,
            within_horizon: false,
            yield_to_mover: false,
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
    fn a_world_without_a_path_stops_safely_after_the_patience() {
        let mut seq = to_track();
        seq.push(with(|x| x.blockage = far()));
        seq.push(no_path_at(10.0, |x| x.blockage = far()));
        let (modes, acts, _) = run(&seq);
        assert_eq!(modes.last(), Some(&NavMode::Replan), "still trying");
        assert!(acts.last().unwrap().start_replan);
        seq.push(no_path_at(10.0 + NO_PATH_PATIENCE_S, |x| {
            x.blockage = far()
        }));
        let (modes, _, m) = run(&seq);
        assert_eq!(modes.last(), Some(&NavMode::SafeStop));
        assert_eq!(m.reason(), Some("no path to the goal: no path"));
        // A plan adopted in between starts the patience afresh.
        let mut seq = to_track();
        seq.push(with(|x| x.blockage = far()));
        seq.push(no_path_at(10.0, |x| x.blockage = far()));
        seq.push(arrived());
        seq.push(with(|x| x.blockage = far()));
        seq.push(no_path_at(10.0 + NO_PATH_PATIENCE_S, |x| {
            x.blockage = far()
        }));
        let (modes, _, _) = run(&seq);
        assert_eq!(modes.last(), Some(&NavMode::Replan));
    }

    #[test]
    fn failed_replans_with_far_blockage_are_retried_then_stop_safely() {
        let fail = || {
            with(|x| {
                x.blockage = far();
                x.replan = ReplanStatus::Failed("world changed".into())
            })
        };
        let busy = || {
            with(|x| {
                x.blockage = far();
                x.replan = ReplanStatus::Pending
            })
        };
        let mut seq = to_track();
        seq.extend([
            with(|x| x.blockage = far()),
            fail(),
            busy(),
            fail(),
            busy(),
            fail(),
        ]);
        let (modes, acts, m) = run(&seq);
        use NavMode::*;
        assert_eq!(
            modes[2..],
            [Replan, Replan, Replan, Replan, Replan, SafeStop]
        );
        assert!(acts[3].start_replan && acts[5].start_replan && !acts[7].start_replan);
        assert!(m.reason().unwrap().contains("3 times"), "{:?}", m.reason());
    }

    #[test]
    fn replan_returns_to_track_when_the_blockage_clears() {
        let mut seq = to_track();
        seq.push(with(|x| x.blockage = far()));
        seq.push(pending());
        seq.push(ready());
        let (modes, _, _) = run(&seq);
        use NavMode::*;
        // Blockage gone while pending: still Replan until the result; then idle → Track.
        assert_eq!(modes, [Plan, Track, Replan, Replan, Track]);
        let mut seq = to_track();
        seq.push(with(|x| x.blockage = far()));
        seq.push(with(|x| x.replan = ReplanStatus::Failed("stale".into())));
        let (modes, _, _) = run(&seq);
        assert_eq!(modes.last(), Some(&Track));
    }

    #[test]
    fn an_emergency_can_end_at_the_goal() {
        let mut seq = to_track();
        seq.push(with(|x| x.blockage = near()));
        seq.push(with(|x| x.at_goal = true));
        let (modes, _, m) = run(&seq);
        assert_eq!(modes.last(), Some(&NavMode::Arrived));
        assert_eq!(m.reason(), Some("at the goal"));
    }

    #[test]
    fn rejoin_can_turn_into_an_emergency_or_a_replan() {
        let mut base = to_track();
        base.push(with(|x| x.blockage = near()));
        base.push(with(|x| x.local = LocalStatus::PastObstacle));
        let mut seq = base.clone();
        seq.push(with(|x| x.blockage = near()));
        let (modes, acts, _) = run(&seq);
        use NavMode::*;
        assert_eq!(modes[2..], [Emergency, Rejoin, Emergency]);
        assert!(acts[4].enter_emergency);
        let mut seq = base;
        seq.push(with(|x| x.blockage = far()));
        let (modes, acts, _) = run(&seq);
        assert_eq!(modes[2..], [Emergency, Rejoin, Replan]);
        assert!(acts[4].start_replan);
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
    fn stuck_local_planner_hands_over_to_a_global_replan() {
        let mut seq = to_track();
        seq.push(with(|x| x.blockage = near()));
        seq.push(with(|x| {
            x.local = LocalStatus::Stuck("local minimum".into())
        }));
        seq.push(with(|x| {
            x.local = LocalStatus::Stuck("local minimum".into());
            x.replan = ReplanStatus::Pending
        }));
        seq.push(arrived());
        let (modes, acts, _) = run(&seq);
        use NavMode::*;
        assert_eq!(modes, [Plan, Track, Emergency, Emergency, Emergency, Track]);
        assert!(acts[3].start_replan && !acts[4].start_replan && acts[5].adopt_plan);
        // Only a world without a path stops it.
        let mut seq = to_track();
        seq.push(with(|x| x.blockage = near()));
        seq.push(with(|x| {
            x.local = LocalStatus::Stuck("local minimum".into())
        }));
        seq.push(no_path_at(0.0, |x| {
            x.local = LocalStatus::Stuck("local minimum".into())
        }));
        seq.push(no_path_at(NO_PATH_PATIENCE_S, |x| {
            x.local = LocalStatus::Stuck("local minimum".into())
        }));
        seq.push(with(|x| x.at_goal = true));
        let (modes, _, m) = run(&seq);
        assert_eq!(modes[4..], [Emergency, SafeStop, SafeStop]);
        assert_eq!(m.reason(), Some("no path to the goal: no path"));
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
    fn blocked_local_target_with_failed_replans() {
        let failed = |w: &str| {
            let w = w.to_string();
            with(move |x| {
                x.local = LocalStatus::TargetBlocked;
                x.replan = ReplanStatus::Failed(w)
            })
        };
        let mut seq = to_track();
        seq.push(with(|x| x.blockage = near()));
        seq.push(with(|x| x.local = LocalStatus::TargetBlocked));
        seq.push(failed("start too close"));
        let (modes, acts, _) = run(&seq);
        use NavMode::*;
        // A failure other than "no path" is retried at once.
        assert_eq!(modes.last(), Some(&Emergency));
        assert!(acts.last().unwrap().start_replan);
        seq.push(failed("again"));
        seq.push(failed("and again"));
        let (modes, _, m) = run(&seq);
        assert_eq!(modes.last(), Some(&SafeStop));
        assert!(
            m.reason()
                .unwrap()
                .starts_with("emergency: replan failed 3 times")
        );
    }

    #[test]
    fn a_mover_is_waited_for_and_a_static_blockage_during_the_wait_is_an_emergency() {
        let crossing = || {
            with(|x| {
                x.blockage = Some(BlockAhead {
                    time_to_collision_s: 3.0,
                    within_horizon: true,
                    yield_to_mover: true,
                })
            })
        };
        let at = |t: f64| with(|x| x.t_s = t);
        let mut seq = to_track();
        seq.extend([
            crossing(),
            crossing(),
            at(10.0),
            at(10.3),
            crossing(),
            at(11.0),
            at(11.6),
        ]);
        let (modes, acts, _) = run(&seq);
        use NavMode::*;
        // It leaves only after the mover has stayed clear for YIELD_CLEAR_S (a graze at
        // 10.3–11.0 s starts the count again).
        assert_eq!(
            modes[1..],
            [Track, Yield, Yield, Yield, Yield, Yield, Yield, Track]
        );
        assert!(
            acts[2..]
                .iter()
                .all(|a| !a.enter_emergency && !a.start_replan)
        );
        let mut seq = to_track();
        seq.extend([crossing(), with(|x| x.blockage = near())]);
        let (modes, acts, _) = run(&seq);
        assert_eq!(modes[2..], [Yield, Emergency]);
        assert!(acts[3].enter_emergency);
    }

    #[test]
    fn off_the_path_after_a_step_aside_the_robot_replans_from_where_it_stands() {
        let crossing = || {
            with(|x| {
                x.blockage = Some(BlockAhead {
                    time_to_collision_s: 3.0,
                    within_horizon: true,
                    yield_to_mover: true,
                })
            })
        };
        let off = || with(|x| x.off_plan = true);
        let off_at = |t: f64| {
            with(|x| {
                x.off_plan = true;
                x.t_s = t
            })
        };
        let pending = || {
            with(|x| {
                x.off_plan = true;
                x.replan = ReplanStatus::Pending
            })
        };
        let arrived = || with(|x| x.replan = ReplanStatus::Arrived);
        let mut seq = to_track();
        seq.extend([
            crossing(),
            off_at(5.0),
            off_at(5.5),
            pending(),
            arrived(),
            ready(),
        ]);
        let (modes, acts, _) = run(&seq);
        use NavMode::*;
        assert_eq!(
            modes[1..],
            [Track, Yield, Yield, Replan, Replan, Track, Track]
        );
        assert!(acts[4].start_replan && !acts[5].start_replan && acts[6].adopt_plan);
        // Off the path while tracking (a back-out): the same; on a rejoin path it is expected.
        let mut mm = ModeMachine::new();
        mm.step(&ready());
        mm.step(&arrived());
        let (mode, why, a) = mm.step(&off());
        assert_eq!(mode, Replan);
        assert!(a.start_replan);
        assert_eq!(why.as_deref(), Some("off the path: replanning from here"));
        // A failed replan from off the path is retried, not taken for "blockage cleared".
        let mut seq = to_track();
        seq.extend([
            off(),
            with(|x| {
                x.off_plan = true;
                x.replan = ReplanStatus::Failed("corridor".into())
            }),
        ]);
        let (modes, acts, _) = run(&seq);
        assert_eq!(modes[2..], [Replan, Replan]);
        assert!(acts[3].start_replan);
    }

    #[test]
    fn a_mover_coming_at_the_robot_in_an_emergency_is_stepped_aside_from_first() {
        let mut seq = to_track();
        seq.push(with(|x| x.blockage = near()));
        seq.push(with(|x| {
            x.blockage = near();
            x.mover_threat = true
        }));
        seq.push(with(|x| {
            x.blockage = near();
            x.mover_threat = true
        }));
        seq.push(with(|x| x.blockage = near()));
        let (modes, acts, _) = run(&seq);
        use NavMode::*;
        assert_eq!(modes[2..], [Emergency, Yield, Yield, Emergency]);
        assert!(acts[2].enter_emergency && acts[5].enter_emergency);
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
        for m in [Track, Emergency, Rejoin, Replan, Yield, Coast] {
            assert!(!m.coils_off(), "{m:?}");
        }
    }
}
