//! A world as a scenario file: the sections the generator sets (name, seed, duration, mode,
//! world, task, the camera's sensor and, when not the default, the local planner), every other
//! key left to its docs/physics.md default, under a comment header that says what the
//! generator made. `helinav simulate world.toml` re-runs it.

use crate::error::WorldError;
use crate::world::GeneratedWorld;
use helinav_core::rig_spec::SensorKind;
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
    world: &'a WorldSpec,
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
    for p in &w.popups {
        h.push_str(&format!(
            "# world.events[{}]: {} pop-up at {:.2} s, nominal lead {:.2} s\n",
            p.event,
            match p.kind {
                crate::world::PopupKind::First => "first",
                crate::world::PopupKind::Second => "second",
            },
            p.at_s,
            p.lead_s
        ));
    }
    for m in &w.movers {
        h.push_str(&format!(
            "# world.events[{}]: {} mover at {:.1} µm/s\n",
            m.event,
            match m.kind {
                crate::world::MoverKind::Crossing => "crossing",
                crate::world::MoverKind::Approaching => "approaching",
            },
            m.speed_um_s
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
        world: &sc.world,
    };
    let body = toml::to_string(&file).map_err(|e| WorldError::Toml(e.to_string()))?;
    let text = format!("{}{body}", header(w));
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
