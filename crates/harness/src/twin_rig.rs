//! The digital twin as the loops' [`Rig`] ([`TwinRig`]), its truth probe for the metrics
//! ([`TwinTruth`]), and the scenario → [`TwinConfig`] mapping.

use helinav_actuation::FieldProgram;
use helinav_core::params::ParamError;
use helinav_core::{CaptureRequest, Frame, Plant, PlantError, Vec2};
use helinav_scenario::Scenario;
use helinav_supervisor::metrics::{Metrics, SafetyReport};
use helinav_supervisor::{Rig, RunError, TruthProbe, TruthSample};
use helinav_twin::{Event, Trigger, Twin, TwinConfig, World, WorldMap};
use std::collections::VecDeque;

/// The twin as a [`Rig`]: every [`Plant`] call goes to the twin, and a field program is played
/// by the twin itself at its physics rate (a real rig's waveform generator).
#[derive(Debug)]
pub struct TwinRig(pub Twin);

impl std::ops::Deref for TwinRig {
    type Target = Twin;
    fn deref(&self) -> &Twin {
        &self.0
    }
}

impl std::ops::DerefMut for TwinRig {
    fn deref_mut(&mut self) -> &mut Twin {
        &mut self.0
    }
}

impl Plant for TwinRig {
    fn coil_count(&self) -> usize {
        self.0.coil_count()
    }
    fn command(&mut self, currents_a: &[f64]) -> Result<(), PlantError> {
        self.0.command(currents_a)
    }
    fn next_frame(&mut self) -> Result<Frame, PlantError> {
        self.0.next_frame()
    }
    fn time_s(&self) -> f64 {
        Plant::time_s(&self.0)
    }
    fn request_capture(&mut self, req: CaptureRequest) -> Result<(), PlantError> {
        self.0.request_capture(req)
    }
    fn measured_currents_a(&self) -> Option<Vec<f64>> {
        self.0.measured_currents_a()
    }
}

impl Rig for TwinRig {
    fn command_program(&mut self, p: &FieldProgram) -> Result<(), PlantError> {
        // The twin plays the program itself (its phase counted from `p.t0_s`).
        self.0.command_program(p)
    }
    /// The twin's clock moves only when the loop commands it.
    fn lockstep(&self) -> bool {
        true
    }
}

/// The twin's ground truth, reduced to what the metrics need. The course is the velocity of
/// the true centroid averaged over N whole rotations of the real field (docs/physics.md
/// "Metrics use ground truth"; N = `metrics.course_rotations`, and one rotation beside it): the
/// wobble is periodic in the rotation phase and cancels over whole rotations, so the average
/// equals the displacement of the wobble-free body centre over the window N/f (f the real
/// rotation rate now), the window's start interpolated linearly between camera-period samples.
#[derive(Debug, Clone)]
pub struct TwinTruth {
    history: VecDeque<(f64, Vec2)>,
    rotations: u32,
}

impl Default for TwinTruth {
    fn default() -> Self {
        TwinTruth::with_rotations(
            helinav_scenario::metrics_spec::MetricsSpec::default().course_rotations,
        )
    }
}

/// Below this real rotation rate the course is the last period's velocity, Hz.
const MIN_WINDOW_HZ: f64 = 0.5;

impl TwinTruth {
    /// A probe with the default window (8 rotations).
    pub fn new() -> Self {
        Self::default()
    }

    /// A probe whose main course window is `rotations` whole field rotations (≥ 1).
    pub fn with_rotations(rotations: u32) -> Self {
        TwinTruth {
            history: VecDeque::new(),
            rotations: rotations.max(1),
        }
    }

    fn centre_at(&self, t: f64) -> Option<Vec2> {
        let h = &self.history;
        if h.is_empty() || t < h[0].0 {
            return None;
        }
        // First sample at or after t.
        let i = h.partition_point(|x| x.0 < t);
        if i >= h.len() {
            return h.back().map(|x| x.1);
        }
        if i == 0 {
            return Some(h[0].1);
        }
        let ((t0, p0), (t1, p1)) = (h[i - 1], h[i]);
        let a = if t1 > t0 { (t - t0) / (t1 - t0) } else { 0.0 };
        Some([p0[0] + a * (p1[0] - p0[0]), p0[1] + a * (p1[1] - p0[1])])
    }

    /// The course over `window_s` ending now at `end`, and the window's ends.
    fn course(&self, now: f64, end: Vec2, window_s: f64) -> Option<(Vec2, [Vec2; 2])> {
        if window_s <= 0.0 {
            return None;
        }
        let p0 = self.centre_at(now - window_s)?;
        Some((
            [(end[0] - p0[0]) / window_s, (end[1] - p0[1]) / window_s],
            [p0, end],
        ))
    }
}

impl TruthProbe<TwinRig> for TwinTruth {
    fn sample(&mut self, rig: &TwinRig) -> TruthSample {
        self.sample_twin(&rig.0)
    }
}

impl TwinTruth {
    /// The twin's truth now (and the course windows it closes).
    pub fn sample_twin(&mut self, twin: &Twin) -> TruthSample {
        let tr = twin.truth();
        self.history.push_back((tr.t_s, tr.body_center_um));
        // Keep what the longest window at the slowest rotation needs.
        let keep_s = self.rotations as f64 / MIN_WINDOW_HZ + 0.2;
        while self.history.len() > 2 && self.history[1].0 < tr.t_s - keep_s {
            self.history.pop_front();
        }
        let f = tr.field_rotation_hz.abs();
        let period = if f > MIN_WINDOW_HZ { 1.0 / f } else { 0.0 };
        let end = tr.body_center_um;
        let main = self.course(tr.t_s, end, self.rotations as f64 * period);
        let one = self.course(tr.t_s, end, period);
        TruthSample {
            t_s: tr.t_s,
            position_um: tr.position_um,
            heading_rad: tr.heading_rad,
            course_um_s: main.map_or(tr.velocity_um_s, |c| c.0),
            course_window_um: main.map(|c| c.1),
            course_1rot_um_s: one.map_or(tr.velocity_um_s, |c| c.0),
            course_1rot_window_um: one.map(|c| c.1),
            collision: tr.collision || tr.wall_contact,
            wall_contact: tr.wall_contact,
            clearance_um: tr.clearance_um,
        }
    }
}

/// Arms the twin for a scenario: its `[faults]` and the watchdog deadline its safety monitor
/// enforces.
pub fn arm_twin(twin: &mut Twin, sc: &Scenario) -> Result<(), ParamError> {
    twin.set_faults(sc.faults.clone(), sc.task.goal)?;
    twin.set_watchdog_deadline_s(sc.supervisor.watchdog_s);
    Ok(())
}

/// The rig's own reports into the metrics: the faults it injected (when the scenario has
/// any) and the safety monitor's verdict (a violation fails the run).
/// Then the obstacle a first contact touched is named (the twin's world is the truth).
pub fn rig_reports(twin: &Twin, sc: &Scenario, m: &mut Metrics) {
    if !sc.faults.is_empty() {
        m.faults = Some(twin.fault_counts());
    }
    SafetyReport::judge(twin.safety_counts(), m.reached_goal).apply(m);
    crate::contact::name_first_contact(
        m,
        &twin.config().world,
        sc.robot.length_um,
        sc.robot.width_um,
    );
}

/// The twin of a scenario as a rig, armed (`[faults]`, the watchdog deadline); errors name the
/// key.
pub fn twin_for(sc: &Scenario) -> Result<TwinRig, RunError> {
    let bad = |e: &dyn std::fmt::Display| RunError::BadInput(e.to_string());
    let cfg = twin_config(sc, sc.seed).map_err(|e| bad(&e))?;
    check_endpoints(sc, &cfg.world).map_err(|e| bad(&e))?;
    let mut twin = Twin::new(cfg).map_err(|e| bad(&e))?;
    arm_twin(&mut twin, sc).map_err(|e| bad(&e))?;
    Ok(TwinRig(twin))
}

/// When each of `sc.world.events` appeared in `twin` (`None`: a triggered one that has not;
/// the events the faults injected are left out).
pub fn scenario_event_times(twin: &TwinRig, sc: &Scenario) -> Vec<Option<f64>> {
    let mut t = twin.0.event_times_s();
    t.truncate(sc.world.events.len());
    t
}

/// The task's ends against the true world, before any run: the robot's body at the start
/// must not overlap a static obstacle or a blocked map cell (`task.start`), and a navigate
/// goal must not lie in a blocked map cell (`task.goal`; against the shapes the scenario's
/// own validation already keeps it out of their inflation). Events are not checked: they
/// appear later.
pub fn check_endpoints(sc: &Scenario, world: &World) -> Result<(), ParamError> {
    let fp = helinav_twin::Footprint::new(
        sc.task.start,
        sc.task.start_heading_rad,
        sc.robot.length_um,
        sc.robot.width_um,
    );
    if let Some(hit) = crate::contact::static_obstacle_hit(world, &fp) {
        return Err(ParamError::new(
            "task.start",
            format!(
                "the robot at [{:.1}, {:.1}] µm overlaps {hit}",
                sc.task.start[0], sc.task.start[1]
            ),
        ));
    }
    if sc.mode == helinav_scenario::scenario::Mode::Navigate
        && let Some(g) = sc.task.goal
    {
        let in_cell = world.map.as_ref().and_then(|m| {
            let grid = m.grid();
            grid.cell_of_world(g)
                .filter(|&(c, r)| grid.is_blocked(c, r))
        });
        if let Some((c, r)) = in_cell {
            return Err(ParamError::new(
                "task.goal",
                format!(
                    "[{:.1}, {:.1}] µm lies inside map cell ({c}, {r})",
                    g[0], g[1]
                ),
            ));
        }
    }
    Ok(())
}

/// The twin's configuration for a scenario (and a seed).
pub fn twin_config(sc: &Scenario, seed: u64) -> Result<TwinConfig, ParamError> {
    let [w, h] = sc.workspace_um();
    let mut world = World::empty(w, h);
    world.obstacles = sc.world.obstacles.clone();
    for (i, ev) in sc.world.events.iter().enumerate() {
        let shape = ev.shape().ok_or_else(|| {
            ParamError::new(
                format!("world.events[{i}]"),
                "needs exactly one of `circle`, `rect`, `polygon`",
            )
        })?;
        let trigger = ev.is_triggered().then_some(Trigger {
            armed_s: ev.at_s,
            robot_within_um: ev.when_robot_within_um,
            after_event: ev.after_event,
        });
        world.events.push(Event {
            // A triggered event has not appeared until the twin fires it.
            at_s: if trigger.is_some() {
                f64::INFINITY
            } else {
                ev.at_s
            },
            shape,
            velocity_um_s: ev.velocity_um_s,
            trigger,
        });
    }
    if let (Some(spec), Some(path)) = (&sc.world.map, sc.map_path()) {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .unwrap_or("")
            .to_ascii_lowercase();
        let grid = if ext == "map" {
            helinav_planning::read_movingai_map(&path, spec.cell_um)
        } else {
            helinav_planning::read_image_map(&path, spec.threshold, spec.cell_um)
        }
        .map_err(|e| ParamError::new("world.map.file", e.to_string()))?;
        // The planner's grid itself, in the world frame (no copy into another grid type).
        world.map = Some(WorldMap::new(grid));
    }
    Ok(TwinConfig {
        robot: sc.robot,
        actuation: sc.actuation.clone(),
        disturbance: sc.disturbance,
        camera: sc.camera,
        world,
        start: sc.task.start,
        start_heading_rad: sc.task.start_heading_rad,
        seed,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use helinav_scenario::scenario::MapSpec;
    use helinav_twin::Footprint;

    #[test]
    fn the_twin_collides_with_the_planners_map_first_text_row_on_top() {
        // A Moving AI map whose only blocked cell is the first character of the first text
        // row: docs/design.md §2 puts it at the top-left of the world, x ∈ [0, 50],
        // y ∈ [150, 200] for 50-µm cells on 4 rows.
        let dir = std::env::temp_dir().join(format!("helinav_twin_rig_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("top_left.map");
        let text = "type octile\nheight 4\nwidth 6\nmap\n@.....\n......\n......\n......\n";
        std::fs::write(&path, text).unwrap();
        let mut sc = Scenario::default();
        sc.world.map = Some(MapSpec {
            file: path.clone(),
            cell_um: 50.0,
            threshold: 128,
        });
        let cfg = twin_config(&sc, 1).unwrap();
        let planner_grid = helinav_planning::read_movingai_map(&path, 50.0).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        let map = cfg.world.map.as_ref().expect("the scenario's map");
        assert_eq!(map.grid(), &planner_grid);
        // Body 75 × 31 µm along +x. Tail at x = 32.5 over the cell's row: collision.
        let over = Footprint::new([70.0, 175.0], 0.0, 75.0, 31.0);
        assert!(cfg.world.contact(&over, 0.0).collision);
        // Tail at x = 62.5: 12.5 µm right of the cell.
        let beside = Footprint::new([100.0, 175.0], 0.0, 75.0, 31.0);
        let c = cfg.world.contact(&beside, 0.0);
        assert!(
            !c.collision && (c.clearance_um - 12.5).abs() < 1e-9,
            "{c:?}"
        );
        // The same body mirrored to the bottom edge is far from it (the cell is not there).
        let mirrored = Footprint::new([70.0, 25.0], 0.0, 75.0, 31.0);
        let c = cfg.world.contact(&mirrored, 0.0);
        assert!(!c.collision && c.clearance_um > 100.0, "{c:?}");
    }
}
