//! `/helinav/scene`: obstacles (true, and as the vision tracked them), corridors, start and
//! goal as Foxglove scene entities (`foxglove.SceneUpdate`, JSON messages described by a JSON
//! Schema of the fields written here). Sizes and positions in metres, frame `world`;
//! obstacles drawn as 20 µm tall prisms from z = 0.

use super::{Collector, Topic};
use helinav_core::Shape;
use helinav_harness::RunResult;
use helinav_rosmsg::convert::{WORLD_FRAME, um_to_m as m};
use helinav_supervisor::navigate::record::TrackEventKind;
use serde_json::{Value, json};

/// Height of the drawn obstacles, µm.
const OBSTACLE_HEIGHT_UM: f64 = 20.0;

/// How often a moving obstacle's entity is updated, s.
const MOVING_UPDATE_S: f64 = 0.2;

fn stamp(t_s: f64) -> Value {
    let ns = helinav_rosmsg::secs_to_nanos(t_s);
    json!({"sec": ns / 1_000_000_000, "nsec": ns % 1_000_000_000})
}

fn colour(r: f64, g: f64, b: f64, a: f64) -> Value {
    json!({"r": r, "g": g, "b": b, "a": a})
}

fn pose_at(x_um: f64, y_um: f64, z_um: f64) -> Value {
    json!({"position": {"x": m(x_um), "y": m(y_um), "z": m(z_um)},
           "orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}})
}

/// An entity with no primitives yet.
fn entity(t_s: f64, id: &str, kind: &str) -> Value {
    json!({
        "timestamp": stamp(t_s),
        "frame_id": WORLD_FRAME,
        "id": id,
        "lifetime": {"sec": 0, "nsec": 0},
        "frame_locked": false,
        "metadata": [{"key": "kind", "value": kind}],
        "arrows": [], "cubes": [], "spheres": [], "cylinders": [], "lines": [],
        "triangles": [], "texts": [], "models": [],
    })
}

fn push_prim(e: &mut Value, key: &str, prim: Value) {
    if let Some(a) = e[key].as_array_mut() {
        a.push(prim);
    }
}

/// Adds `shape` to `e`: a disc as a cylinder, a rectangle as a cube, a polygon as its outline.
fn add_shape(e: &mut Value, s: &Shape, col: &Value, filled: bool) {
    let h = OBSTACLE_HEIGHT_UM;
    match s {
        Shape::Circle { center, radius } if filled => push_prim(
            e,
            "cylinders",
            json!({"pose": pose_at(center[0], center[1], 0.5 * h),
                   "size": {"x": m(2.0 * radius), "y": m(2.0 * radius), "z": m(h)},
                   "bottom_scale": 1.0, "top_scale": 1.0, "color": col}),
        ),
        Shape::Rect { min, max } if filled => push_prim(
            e,
            "cubes",
            json!({"pose": pose_at(0.5 * (min[0] + max[0]), 0.5 * (min[1] + max[1]), 0.5 * h),
                   "size": {"x": m(max[0] - min[0]), "y": m(max[1] - min[1]), "z": m(h)},
                   "color": col}),
        ),
        _ => {
            let pts: Vec<Value> = outline(s)
                .iter()
                .map(|p| json!({"x": m(p[0]), "y": m(p[1]), "z": m(h)}))
                .collect();
            push_prim(
                e,
                "lines",
                json!({"type": 1, "pose": pose_at(0.0, 0.0, 0.0), "thickness": 2.0,
                       "scale_invariant": true, "points": pts, "color": col,
                       "colors": [], "indices": []}),
            );
        }
    }
}

/// The outline of a shape, µm (a disc as a 32-gon).
fn outline(s: &Shape) -> Vec<[f64; 2]> {
    match s {
        Shape::Circle { center, radius } => (0..32)
            .map(|k| {
                let a = k as f64 / 32.0 * std::f64::consts::TAU;
                [center[0] + radius * a.cos(), center[1] + radius * a.sin()]
            })
            .collect(),
        Shape::Rect { min, max } => vec![
            [min[0], min[1]],
            [max[0], min[1]],
            [max[0], max[1]],
            [min[0], max[1]],
        ],
        Shape::Polygon { vertices } => vertices.clone(),
    }
}

fn update(entities: Vec<Value>, deletions: Vec<Value>) -> Vec<u8> {
    json!({"deletions": deletions, "entities": entities})
        .to_string()
        .into_bytes()
}

/// Queues the scene updates of `r`.
pub(crate) fn collect(c: &mut Collector, r: &RunResult) {
    let topic = c.topic(Topic {
        name: "/helinav/scene",
        schema_name: "foxglove.SceneUpdate".into(),
        schema_encoding: "jsonschema",
        schema: schema().to_string().into_bytes(),
        message_encoding: "json",
    });
    let log = &r.outcome.log;
    let t0 = log.first().map_or(0.0, |row| row.t_s);
    let t_end = log.last().map_or(t0, |row| row.t_s);
    let sc = &r.scenario;
    // Start: the static world, start and goal.
    let grey = colour(0.35, 0.35, 0.35, 1.0);
    let mut first = Vec::new();
    for (i, s) in sc.world.obstacles.iter().enumerate() {
        let mut e = entity(t0, &format!("obstacle/{i}"), "obstacle");
        add_shape(&mut e, s, &grey, true);
        first.push(e);
    }
    let marker = |t: f64, id: &str, p: [f64; 2], col: Value| {
        let mut e = entity(t, id, id);
        push_prim(
            &mut e,
            "spheres",
            json!({"pose": pose_at(p[0], p[1], 0.0),
                   "size": {"x": m(30.0), "y": m(30.0), "z": m(30.0)}, "color": col}),
        );
        e
    };
    first.push(marker(
        t0,
        "start",
        sc.task.start,
        colour(0.1, 0.6, 0.1, 1.0),
    ));
    let goal = sc
        .task
        .goal
        .or_else(|| r.reference.last().copied())
        .unwrap_or(sc.task.start);
    first.push(marker(t0, "goal", goal, colour(0.1, 0.3, 0.9, 1.0)));
    c.push(topic, t0, update(first, vec![]));
    // Obstacles that appear during the run (moving ones updated every MOVING_UPDATE_S).
    let red = colour(0.75, 0.15, 0.15, 1.0);
    for (i, ev) in sc.world.events.iter().enumerate() {
        let Some(shape) = ev.shape() else { continue };
        if ev.at_s > t_end {
            continue;
        }
        let id = format!("event/{i}");
        let moving = ev.velocity_um_s != [0.0, 0.0];
        let mut k = 0u32;
        loop {
            let t = ev.at_s + f64::from(k) * MOVING_UPDATE_S;
            if t > t_end || (k > 0 && !moving) {
                break;
            }
            let dt = t - ev.at_s;
            let s = shape.translated([ev.velocity_um_s[0] * dt, ev.velocity_um_s[1] * dt]);
            let mut e = entity(
                t,
                &id,
                if moving {
                    "moving obstacle"
                } else {
                    "pop-up obstacle"
                },
            );
            add_shape(&mut e, &s, &red, true);
            c.push(topic, t, update(vec![e], vec![]));
            k += 1;
        }
    }
    let Some(nav) = &r.nav else { return };
    // Corridors of each adopted plan (replacing the previous plan's).
    let corridor = colour(0.2, 0.6, 1.0, 0.15);
    for p in &nav.plans {
        let mut e = entity(p.adopted_s, "corridors", "corridors");
        for b in &p.boxes_um {
            push_prim(
                &mut e,
                "cubes",
                json!({"pose": pose_at(0.5 * (b[0] + b[2]), 0.5 * (b[1] + b[3]), 0.5),
                       "size": {"x": m(b[2] - b[0]), "y": m(b[3] - b[1]), "z": m(1.0)},
                       "color": corridor}),
            );
        }
        c.push(topic, p.adopted_s, update(vec![e], vec![]));
    }
    // Obstacle tracks: outlines while confirmed.
    let orange = colour(1.0, 0.55, 0.0, 1.0);
    for te in &nav.track_events {
        let id = format!("track/{}", te.id);
        match (te.kind, &te.shape) {
            (TrackEventKind::Confirmed, Some(s)) => {
                let kind = if te.moving {
                    "tracked moving obstacle"
                } else {
                    "tracked obstacle"
                };
                let mut e = entity(te.t_s, &id, kind);
                add_shape(&mut e, s, &orange, false);
                c.push(topic, te.t_s, update(vec![e], vec![]));
            }
            (TrackEventKind::Dropped, _) => c.push(
                topic,
                te.t_s,
                update(
                    vec![],
                    vec![json!({"timestamp": stamp(te.t_s), "type": 0, "id": id})],
                ),
            ),
            _ => {}
        }
    }
}

/// The JSON Schema of the `foxglove.SceneUpdate` messages written here (the fields used).
pub(crate) fn schema() -> Value {
    let num = json!({"type": "number"});
    let vec3 = json!({"type": "object", "properties": {"x": num, "y": num, "z": num}});
    let quat = json!({"type": "object", "properties": {"x": num, "y": num, "z": num, "w": num}});
    let pose = json!({"type": "object", "properties": {"position": vec3, "orientation": quat}});
    let color = json!({"type": "object", "properties": {"r": num, "g": num, "b": num, "a": num}});
    let time = json!({"type": "object", "properties": {
        "sec": {"type": "integer", "minimum": 0},
        "nsec": {"type": "integer", "minimum": 0, "maximum": 999_999_999}}});
    let arr = |items: Value| json!({"type": "array", "items": items});
    let sized =
        json!({"type": "object", "properties": {"pose": pose, "size": vec3, "color": color}});
    let cylinder = json!({"type": "object", "properties": {"pose": pose, "size": vec3,
        "bottom_scale": num, "top_scale": num, "color": color}});
    let line = json!({"type": "object", "properties": {
        "type": {"type": "integer", "description": "0 LINE_STRIP, 1 LINE_LOOP, 2 LINE_LIST"},
        "pose": pose, "thickness": num, "scale_invariant": {"type": "boolean"},
        "points": arr(vec3.clone()), "color": color, "colors": arr(color.clone()),
        "indices": arr(json!({"type": "integer"}))}});
    let any_arr = json!({"type": "array"});
    json!({
        "title": "foxglove.SceneUpdate",
        "description": "An update to the entities displayed in a 3D scene (the fields helinav writes)",
        "type": "object",
        "properties": {
            "deletions": arr(json!({"type": "object", "properties": {
                "timestamp": time, "type": {"type": "integer"}, "id": {"type": "string"}}})),
            "entities": arr(json!({"type": "object", "properties": {
                "timestamp": time,
                "frame_id": {"type": "string"},
                "id": {"type": "string"},
                "lifetime": time,
                "frame_locked": {"type": "boolean"},
                "metadata": arr(json!({"type": "object", "properties": {
                    "key": {"type": "string"}, "value": {"type": "string"}}})),
                "arrows": any_arr,
                "cubes": arr(sized.clone()),
                "spheres": arr(sized),
                "cylinders": arr(cylinder),
                "lines": arr(line),
                "triangles": any_arr,
                "texts": any_arr,
                "models": any_arr,
            }})),
        },
    })
}
