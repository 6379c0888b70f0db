//! The generator: `generate(grade, seed)` draws a world (endpoints, a dock, passages, concave
//! groups, clutter, pop-ups, second pop-ups, movers, in that order) and asks the oracle; a
//! draw the oracle calls infeasible, or whose parts do not fit, is rejected and the next draw
//! of the same seed is tried ([`MAX_DRAWS`] at most). Each draw has its own seeded stream, so
//! a world depends only on its grade and seed.

use crate::concave::{add_dock, add_group};
use crate::cruise::cruise_speed_um_s;
use crate::draw::Draws;
use crate::endpoints::draw_endpoints;
use crate::error::WorldError;
use crate::grade::{GradeParams, grade_params};
use crate::layout::Layout;
use crate::mover::place_mover;
use crate::oracle::{
    MAP_RESOLUTION_MARGIN_UM, ORACLE_CELL_UM, OracleQuery, OracleResult, oracle_for, solve,
};
use crate::passage::add_passages;
use crate::polyline::point_at;
use crate::popup::{
    EARLIEST_EVENT_S, PlacedPopup, PopupContext, event_of, place_first, place_second,
};
use crate::schedule::{START_DELAY_S, Schedule};
use crate::world::{GeneratedWorld, Mover, MoverKind, Popup, PopupKind};
use helinav_core::Shape;
use helinav_scenario::Scenario;
use helinav_scenario::scenario::{EventSpec, Mode};

/// Most draws per (grade, seed) before the generator gives up.
pub const MAX_DRAWS: u32 = 200;

/// Keep-out radius around the start and the goal beyond the inflation radius, µm.
const END_CLEAR_UM: f64 = 40.0;

/// The scenario every world starts from: navigate mode, the vision sensor, every other key at
/// its docs/physics.md default.
pub fn base_scenario() -> Scenario {
    let mut sc = Scenario {
        mode: Mode::Navigate,
        ..Scenario::default()
    };
    sc.camera.sensor = helinav_core::rig_spec::SensorKind::Vision;
    sc
}

/// The world of `grade` and `seed`: the first draw the oracle calls feasible.
pub fn generate(grade: u8, seed: u64) -> Result<GeneratedWorld, WorldError> {
    let params = grade_params(grade)?;
    let base = base_scenario();
    let mut rejected = Vec::new();
    for attempt in 0..MAX_DRAWS {
        match draw_world(&params, seed, attempt, &base)? {
            Ok(mut w) => {
                w.rejected = rejected;
                return Ok(w);
            }
            Err(why) => rejected.push(why),
        }
    }
    Err(WorldError::NoFeasibleWorld {
        grade,
        seed,
        draws: MAX_DRAWS,
        last: rejected.pop().unwrap_or_default(),
    })
}

/// The oracle on `shapes` for `sc`'s endpoints.
fn oracle_on(sc: &Scenario, shapes: Vec<Shape>, v: f64) -> Result<OracleResult, WorldError> {
    solve(&OracleQuery {
        workspace_um: sc.workspace_um(),
        shapes,
        start: sc.task.start,
        goal: sc.task.goal.unwrap_or(sc.task.start),
        inflation_um: sc.navigation.inflation_radius_um + MAP_RESOLUTION_MARGIN_UM,
        cruise_um_s: v,
        cell_um: ORACLE_CELL_UM,
    })
}

/// One draw: `Ok(Ok(world))`, `Ok(Err(why it was rejected))`, or an error of the settings.
fn draw_world(
    p: &GradeParams,
    seed: u64,
    attempt: u32,
    base: &Scenario,
) -> Result<Result<GeneratedWorld, String>, WorldError> {
    let mut d = Draws::new(seed, p.grade, attempt);
    let mut sc = base.clone();
    let ws = sc.workspace_um();
    let r = sc.navigation.inflation_radius_um;
    let half_length = 0.5 * sc.robot.length_um;
    let v = cruise_speed_um_s(&sc)?;
    let schedule = Schedule {
        start_delay_s: START_DELAY_S,
        cruise_um_s: v,
    };
    let (start, goal, heading, axis) = draw_endpoints(&mut d, ws);
    let mut lay = Layout {
        workspace_um: ws,
        start,
        goal,
        axis,
        obstacles: Vec::new(),
        keep_out: vec![(start, r + END_CLEAR_UM), (goal, r + END_CLEAR_UM)],
    };
    let mut groups = Vec::new();
    let mut free_groups = p.concave_groups;
    if p.concave_groups > 0 && d.chance(p.goal_in_dock) {
        let Some(g) = add_dock(&mut d, &mut lay, r) else {
            return Ok(Err("the goal's dock does not fit".into()));
        };
        groups.push(g);
        free_groups -= 1;
    }
    let Some(passages) = add_passages(&mut d, &mut lay, p.passages, r, p.passage_slack_um) else {
        return Ok(Err("the passages do not fit between start and goal".into()));
    };
    for _ in 0..free_groups {
        let Some(g) = add_group(&mut d, &mut lay, r) else {
            return Ok(Err("a concave group does not fit".into()));
        };
        groups.push(g);
    }
    let wanted = d.count(p.clutter);
    let placed = crate::clutter::add_clutter(&mut d, &mut lay, wanted, p.clutter_size_um);
    if placed < p.clutter[0] {
        return Ok(Err(format!(
            "only {placed} of {wanted} single obstacles fit"
        )));
    }
    sc.world.obstacles = lay.obstacles;
    sc.task.start = start;
    sc.task.goal = Some(goal);
    sc.task.start_heading_rad = heading;

    let static_oracle = oracle_on(&sc, sc.world.obstacles.clone(), v)?;
    if !static_oracle.feasible {
        return Ok(Err(format!(
            "static world: {}",
            static_oracle.why.unwrap_or_default()
        )));
    }
    let static_path = static_oracle.path_um;
    let ctx = PopupContext {
        path: &static_path,
        schedule,
        half_length_um: half_length,
        inflation_um: r,
    };
    let Some(firsts) = place_first(&mut d, &ctx, p.popups, p.lead_s, p.popup_size_um) else {
        return Ok(Err("a pop-up does not fit on the path".into()));
    };
    let mut seconds: Vec<(usize, PlacedPopup)> = Vec::new();
    if p.second_popups > 0 {
        let mut shapes = sc.world.obstacles.clone();
        shapes.extend(firsts.iter().map(|f| f.shape.clone()));
        let around = oracle_on(&sc, shapes, v)?;
        if !around.feasible {
            return Ok(Err(format!(
                "the first pop-ups: {}",
                around.why.unwrap_or_default()
            )));
        }
        let ctx1 = PopupContext {
            path: &around.path_um,
            ..ctx
        };
        for (k, first) in firsts.iter().enumerate().take(p.second_popups as usize) {
            let Some(s) = place_second(&mut d, &ctx1, first, p.second_lead_s, p.popup_size_um)
            else {
                return Ok(Err("a second pop-up does not fit".into()));
            };
            seconds.push((k, s));
        }
    }
    // Pop-ups and movers are triggered by the robot's approach (armed from
    // EARLIEST_EVENT_S): each appears when the robot's true centre is as far from it as the
    // nominal schedule puts it at the nominal time, so its lead holds however late the robot is.
    let trigger_at = |mut e: EventSpec, within_um: f64, after: Option<usize>| {
        e.at_s = EARLIEST_EVENT_S;
        e.when_robot_within_um = Some(within_um);
        e.after_event = after;
        e
    };
    let lead_distance = |lead_s: f64| half_length + v * lead_s;
    let mut popups = Vec::new();
    for (k, f) in firsts.iter().enumerate() {
        sc.world.events.push(trigger_at(
            event_of(&f.shape, f.at_s, [0.0, 0.0]),
            lead_distance(f.lead_s),
            None,
        ));
        popups.push(Popup {
            event: k,
            kind: PopupKind::First,
            follows: None,
            at_s: f.at_s,
            lead_s: f.lead_s,
            edge_arc_um: f.edge_arc_um,
        });
    }
    for (k, s) in &seconds {
        popups.push(Popup {
            event: sc.world.events.len(),
            kind: PopupKind::Second,
            follows: Some(*k),
            at_s: s.at_s,
            lead_s: s.lead_s,
            edge_arc_um: s.edge_arc_um,
        });
        sc.world.events.push(trigger_at(
            event_of(&s.shape, s.at_s, [0.0, 0.0]),
            lead_distance(s.lead_s),
            Some(*k),
        ));
    }
    let oracle = oracle_for(&sc)?;
    if !oracle.feasible {
        return Ok(Err(format!(
            "with the pop-ups: {}",
            oracle.why.unwrap_or_default()
        )));
    }
    let optimal_s = oracle.time_s.unwrap_or(0.0);
    sc.duration_s = (START_DELAY_S + 2.0 * optimal_s + 30.0 + 10.0 * popups.len() as f64).ceil();
    let mut movers = Vec::new();
    for _ in 0..p.movers {
        let kind = if d.chance(0.5) {
            MoverKind::Crossing
        } else {
            MoverKind::Approaching
        };
        let speed = d.uniform(p.mover_speed_um_s);
        let Some(m) = place_mover(&mut d, &oracle.path_um, schedule, ws, kind, speed) else {
            return Ok(Err("a mover does not fit".into()));
        };
        movers.push(Mover {
            event: sc.world.events.len(),
            kind,
            speed_um_s: speed,
        });
        let robot = point_at(&oracle.path_um, schedule.arc_at(m.at_s));
        sc.world.events.push(trigger_at(
            event_of(&m.shape, m.at_s, m.velocity_um_s),
            m.shape.signed_distance(robot),
            None,
        ));
    }
    sc.name = format!("bench-g{}-s{seed}", p.grade);
    sc.seed = seed;
    if let Err(e) = sc.validate() {
        return Ok(Err(format!("invalid scenario: {e}")));
    }
    Ok(Ok(GeneratedWorld {
        grade: p.grade,
        seed,
        scenario: sc,
        oracle,
        static_path_um: static_path,
        schedule,
        concave_groups: groups,
        passages,
        popups,
        movers,
        rejected: Vec::new(),
    }))
}
