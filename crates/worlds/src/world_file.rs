//! A world as a scenario file: the sections the generator sets (name, seed, duration, mode,
//! task, the camera's sensor, when not the default the local planner, and the world with one
//! line per obstacle and event, each marked with what the generator made it for), every other
//! key left to its docs/physics.md default, under a comment header with the grade and the
//! oracle's verdict. `helinav simulate world.toml` re-runs it.

use crate::error::WorldError;
use crate::world::GeneratedWorld;
use helinav_core::rig_spec::SensorKind;
use helinav_core::{Shape, Vec2};
use helinav_planning::iapf::LocalPlannerKind;
use helinav_scenario::Scenario;
use helinav_scenario::scenario::{Mode, TaskSpec, WorldSpec};
use serde::Serialize;
use std::path::Path;

#[derive(Serialize)]
struct Camera {
    sensor: SensorKind,
}

#[derive(Serialize)]
struct Replanner {
    kind: LocalPlannerKind,
}

#[derive(Serialize)]
struct File<'a> {
    name: &'a str,
    seed: u64,
    duration_s: f64,
    mode: Mode,
    task: &'a TaskSpec,
    camera: Camera,
    #[serde(skip_serializing_if = "Option::is_none")]
    replanner: Option<Replanner>,
}

/// A number as TOML writes a float (always with a point or an exponent; shortest exact form).
fn num(x: f64) -> String {
    format!("{x:?}")
}

fn point(p: Vec2) -> String {
    format!("[{}, {}]", num(p[0]), num(p[1]))
}

/// A shape as the inline key of a scenario's obstacle or event.
fn shape_inline(s: &Shape) -> String {
    match s {
        Shape::Circle { center, radius } => format!(
            "circle = {{ center = {}, radius = {} }}",
            point(*center),
            num(*radius)
        ),
        Shape::Rect { min, max } => {
            format!("rect = {{ min = {}, max = {} }}", point(*min), point(*max))
        }
        Shape::Polygon { vertices } => format!(
            "polygon = {{ vertices = [{}] }}",
            vertices
                .iter()
                .map(|v| point(*v))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// What obstacle `i` is part of, as a trailing comment.
fn obstacle_role(w: &GeneratedWorld, i: usize) -> String {
    if let Some(g) = w.concave_groups.iter().find(|g| g.obstacles.contains(&i)) {
        let kind = match g.kind {
            crate::world::ConcaveKind::U => "U",
            crate::world::ConcaveKind::L => "L",
        };
        let dock = if g.goal_inside {
            ", the goal's dock"
        } else {
            ""
        };
        return format!("  # concave {kind}{dock}");
    }
    if w.passages.iter().any(|p| p.obstacles.contains(&i)) {
        return "  # passage wall".into();
    }
    String::new()
}

/// What event `i` is, as a comment line above it.
fn event_role(w: &GeneratedWorld, i: usize) -> String {
    if let Some(p) = w.popups.iter().find(|p| p.event == i) {
        let kind = match p.kind {
            crate::world::PopupKind::First => "first pop-up",
            crate::world::PopupKind::Second => "second pop-up",
        };
        return format!(
            "  # {kind}, lead {:.2} s (nominal time {:.1} s)\n",
            p.lead_s, p.at_s
        );
    }
    if let Some(m) = w.movers.iter().find(|m| m.event == i) {
        let kind = match m.kind {
            crate::world::MoverKind::Crossing => "crossing",
            crate::world::MoverKind::Approaching => "approaching",
        };
        return format!("  # {kind} mover, {:.1} µm/s\n", m.speed_um_s);
    }
    String::new()
}

/// The `[world]` section with one inline line per obstacle and event.
fn world_section(w: &GeneratedWorld, world: &WorldSpec) -> Result<String, WorldError> {
    if world.map.is_some() {
        return Err(WorldError::Toml(
            "world.map: a generated world has no map file".into(),
        ));
    }
    let mut t = String::from("\n[world]\n");
    if let Some(x) = world.width_um {
        t.push_str(&format!("width_um = {}\n", num(x)));
    }
    if let Some(x) = world.height_um {
        t.push_str(&format!("height_um = {}\n", num(x)));
    }
    t.push_str("obstacles = [\n");
    for (i, s) in world.obstacles.iter().enumerate() {
        t.push_str(&format!(
            "  {{ {} }},{}\n",
            shape_inline(s),
            obstacle_role(w, i)
        ));
    }
    t.push_str("]\nevents = [\n");
    for (i, e) in world.events.iter().enumerate() {
        let shape = e
            .shape()
            .ok_or_else(|| WorldError::Toml(format!("world.events[{i}] has no shape")))?;
        t.push_str(&event_role(w, i));
        let mut trigger = String::new();
        if let Some(d) = e.when_robot_within_um {
            trigger.push_str(&format!("when_robot_within_um = {}, ", num(d)));
        }
        if let Some(k) = e.after_event {
            trigger.push_str(&format!("after_event = {k}, "));
        }
        t.push_str(&format!(
            "  {{ at_s = {}, {trigger}{}, velocity_um_s = {} }},\n",
            num(e.at_s),
            shape_inline(&shape),
            point(e.velocity_um_s)
        ));
    }
    t.push_str("]\n");
    Ok(t)
}

/// The header comment: grade, seed, the oracle's verdict, the pop-ups and movers.
fn header(w: &GeneratedWorld) -> String {
    let o = &w.oracle;
    let mut h = format!(
        "# helinav bench world: grade {}, seed {} ({} draws rejected before it).\n",
        w.grade,
        w.seed,
        w.rejected.len()
    );
    if let (Some(len), Some(t)) = (o.length_um, o.time_s) {
        h.push_str(&format!(
            "# Oracle (true geometry, every pop-up in place, movers left out): feasible, \
             {len:.1} µm any-angle,\n# {t:.1} s at the cruise speed {:.1} µm/s.\n",
            o.cruise_um_s
        ));
    }
    h.push_str("# Re-run: helinav simulate THIS_FILE\n");
    h
}

/// `sc` (a generated world, possibly with another local planner) as scenario-file text under
/// the header of `w`. Errors when the text would not load back to `sc` exactly (a key the
/// generator does not write was changed).
pub fn world_toml(w: &GeneratedWorld, sc: &Scenario) -> Result<String, WorldError> {
    let file = File {
        name: &sc.name,
        seed: sc.seed,
        duration_s: sc.duration_s,
        mode: sc.mode,
        task: &sc.task,
        camera: Camera {
            sensor: sc.camera.sensor,
        },
        replanner: (sc.replanner.kind != LocalPlannerKind::default()).then_some(Replanner {
            kind: sc.replanner.kind,
        }),
    };
    let body = toml::to_string(&file).map_err(|e| WorldError::Toml(e.to_string()))?;
    let text = format!("{}{body}{}", header(w), world_section(w, &sc.world)?);
    let back = Scenario::parse(&text, "<generated world>", &sc.base_dir)
        .map_err(|e| WorldError::Toml(e.to_string()))?;
    if &back != sc {
        return Err(WorldError::Toml(
            "the file would not reproduce the scenario (a key the generator does not write \
             differs from its default)"
                .into(),
        ));
    }
    Ok(text)
}

/// Writes `world_toml(w, sc)` to `path`.
pub fn write_world(w: &GeneratedWorld, sc: &Scenario, path: &Path) -> Result<(), WorldError> {
    let text = world_toml(w, sc)?;
    std::fs::write(path, text)
        .map_err(|e| WorldError::Toml(format!("{}: cannot write: {e}", path.display())))
}
