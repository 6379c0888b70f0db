//! The replay's embedded data: the world (workspace, true obstacles and map, the obstacles that
//! appear and move), what the navigation recorded (plans from their adoption, IAPF local paths
//! while active, tracked obstacles while confirmed, the world model at the end) and, per run,
//! the log decimated to about 15 frames per second of simulated time, in columns, rounded.

use helinav_core::{Shape, Vec2};
use helinav_harness::RunResult;
use helinav_planning::OccupancyGrid;
use helinav_supervisor::log::LogRow;
use helinav_supervisor::navigate::record::TrackEventKind;
use helinav_supervisor::navigate::{NavMode, NavRecord};
use serde_json::{Value, json};

/// Frames per second of simulated time the replay keeps (every k-th frame).
pub const REPLAY_FPS: f64 = 15.0;

/// The modes, in the order of the page's mode indices.
pub const MODES: [NavMode; 12] = [
    NavMode::Survey,
    NavMode::Plan,
    NavMode::Track,
    NavMode::Emergency,
    NavMode::Rejoin,
    NavMode::Replan,
    NavMode::Yield,
    NavMode::Coast,
    NavMode::Watchdog,
    NavMode::Arrived,
    NavMode::SafeStop,
    NavMode::Failed,
];

fn mode_index(m: NavMode) -> usize {
    MODES.iter().position(|&x| x == m).unwrap_or(0)
}

/// `x` rounded to `d` decimals (non-finite → JSON null).
pub fn round(x: f64, d: i32) -> Value {
    if x.is_finite() {
        let k = 10f64.powi(d);
        json!((x * k).round() / k)
    } else {
        Value::Null
    }
}

fn pt(p: Vec2) -> Value {
    json!([round(p[0], 1), round(p[1], 1)])
}

/// A shape as the page draws it: `{c: [x, y], r}` for a disc, `{p: [[x, y], …]}` for a
/// polygon (a rectangle as its 4 corners), µm.
pub fn shape_json(s: &Shape) -> Value {
    match s {
        Shape::Circle { center, radius } => json!({"c": pt(*center), "r": round(*radius, 1)}),
        Shape::Rect { min, max } => json!({"p": [
            pt(*min), pt([max[0], min[1]]), pt(*max), pt([min[0], max[1]])
        ]}),
        Shape::Polygon { vertices } => {
            json!({"p": vertices.iter().map(|v| pt(*v)).collect::<Vec<_>>()})
        }
    }
}

/// The blocked cells of `g` as rectangles `[x_min, y_min, x_max, y_max]`, µm, each a run of
/// horizontally adjacent blocked cells of one row merged into one.
pub fn grid_runs(g: &OccupancyGrid) -> Vec<[f64; 4]> {
    let mut cells: Vec<(u32, u32)> = g.blocked_cells().collect();
    cells.sort_by_key(|&(c, r)| (r, c));
    let mut out: Vec<[f64; 4]> = Vec::new();
    let mut last: Option<(u32, u32)> = None;
    for (c, r) in cells {
        let b = g.cell_bounds_world(c, r);
        match (last, out.last_mut()) {
            (Some((lc, lr)), Some(run)) if lr == r && lc + 1 == c => run[2] = b[2],
            _ => out.push(b),
        }
        last = Some((c, r));
    }
    out
}

/// Minimum spacing of the points kept of a drawn path, µm (a path is redrawn every frame; the
/// robot is 75 µm long).
pub const PATH_SPACING_UM: f64 = 6.0;

/// `pts` thinned for drawing: the first and last point, and each point at least `spacing_um`
/// from the last one kept.
pub fn thin_path(pts: &[Vec2], spacing_um: f64) -> Vec<Vec2> {
    let mut out: Vec<Vec2> = Vec::new();
    for (k, p) in pts.iter().enumerate() {
        let keep = match out.last() {
            None => true,
            Some(q) => k + 1 == pts.len() || (p[0] - q[0]).hypot(p[1] - q[1]) >= spacing_um,
        };
        if keep {
            out.push(*p);
        }
    }
    out
}

fn path_json(pts: &[Vec2]) -> Value {
    Value::Array(
        thin_path(pts, PATH_SPACING_UM)
            .into_iter()
            .map(pt)
            .collect(),
    )
}

fn runs_json(g: &OccupancyGrid) -> Value {
    Value::Array(
        grid_runs(g)
            .iter()
            .map(|b| {
                json!([
                    round(b[0], 1),
                    round(b[1], 1),
                    round(b[2], 1),
                    round(b[3], 1)
                ])
            })
            .collect(),
    )
}

/// The mode of each log row compressed to segments `[t_start_s, t_end_s, mode index]` (every
/// frame counted, before decimation).
pub fn mode_segments(log: &[LogRow]) -> Vec<(f64, f64, usize)> {
    let mut out: Vec<(f64, f64, usize)> = Vec::new();
    for (k, row) in log.iter().enumerate() {
        let end = log.get(k + 1).map_or(row.t_s, |n| n.t_s);
        let m = mode_index(row.mode);
        match out.last_mut() {
            Some(seg) if seg.2 == m => seg.1 = end,
            _ => out.push((row.t_s, end, m)),
        }
    }
    out
}

/// Where and when the robot's true footprint first touched an obstacle: (t_s, centroid µm),
/// and the number of frames in contact.
pub fn first_contact(log: &[LogRow]) -> (Option<(f64, Vec2)>, usize) {
    let first = log.iter().find(|x| x.collision).map(|x| (x.t_s, x.true_um));
    (first, log.iter().filter(|x| x.collision).count())
}

/// The intervals `[t_first_s, t_last_s]` of consecutive frames in contact.
pub fn contact_intervals(log: &[LogRow]) -> Vec<[f64; 2]> {
    let mut out: Vec<[f64; 2]> = Vec::new();
    let mut open = false;
    for row in log {
        match (row.collision, open, out.last_mut()) {
            (true, true, Some(iv)) => iv[1] = row.t_s,
            (true, _, _) => out.push([row.t_s, row.t_s]),
            _ => {}
        }
        open = row.collision;
    }
    out
}

/// The decimation step: every k-th frame keeps about [`REPLAY_FPS`] of simulated time.
pub fn decimation(log: &[LogRow]) -> usize {
    if log.len() < 2 {
        return 1;
    }
    let dt = (log[log.len() - 1].t_s - log[0].t_s) / (log.len() - 1) as f64;
    if dt > 0.0 {
        ((1.0 / (REPLAY_FPS * dt)).round() as usize).max(1)
    } else {
        1
    }
}

/// One run's columns: t (s), true x/y (µm) and heading (rad), estimated x/y/heading (null:
/// no pose), E_d (µm), E_θ (rad), mode index, commanded heading (rad) and frequency (Hz),
/// coil currents (A, to 0.01 A), the camera's capture window `[x_min, y_min, x_max, y_max]` (µm, null:
/// no image), plus the mode segments and the first contact.
fn run_json(r: &RunResult, colour: &str, pixel_um: f64, height_px: u32) -> Value {
    let log = &r.outcome.log;
    let k = decimation(log);
    let mut idx: Vec<usize> = (0..log.len()).step_by(k).collect();
    if let Some(&l) = idx.last()
        && l + 1 != log.len()
    {
        idx.push(log.len() - 1);
    }
    let col = |f: &dyn Fn(usize) -> Value| Value::Array(idx.iter().map(|&i| f(i)).collect());
    let cap = |i: usize| match log[i].capture_px {
        Some([c, row, w, h]) => {
            let x0 = c as f64 * pixel_um;
            let x1 = (c + w) as f64 * pixel_um;
            let y1 = (height_px as f64 - row as f64) * pixel_um;
            let y0 = y1 - h as f64 * pixel_um;
            json!([round(x0, 0), round(y0, 0), round(x1, 0), round(y1, 0)])
        }
        None => Value::Null,
    };
    let (contact, contact_frames) = first_contact(log);
    json!({
        "name": r.outcome.metrics.controller,
        "colour": colour,
        "t": col(&|i| round(log[i].t_s, 3)),
        "x": col(&|i| round(log[i].true_um[0], 1)),
        "y": col(&|i| round(log[i].true_um[1], 1)),
        "th": col(&|i| round(log[i].true_heading_rad, 3)),
        "ex": col(&|i| log[i].est_um.map_or(Value::Null, |p| round(p[0], 1))),
        "ey": col(&|i| log[i].est_um.map_or(Value::Null, |p| round(p[1], 1))),
        "eth": col(&|i| log[i].est_heading_rad.map_or(Value::Null, |h| round(h, 3))),
        "ed": col(&|i| round(log[i].e_d_um, 2)),
        "et": col(&|i| round(log[i].e_theta_rad, 4)),
        "m": col(&|i| json!(mode_index(log[i].mode))),
        "ch": col(&|i| round(log[i].cmd_heading_rad, 3)),
        "f": col(&|i| round(log[i].cmd_frequency_hz, 2)),
        "i": col(&|i| Value::Array(log[i].currents_a.iter().map(|&a| round(a, 2)).collect())),
        "cap": col(&cap),
        "seg": mode_segments(log).iter().map(|s| json!([round(s.0, 3), round(s.1, 3), s.2])).collect::<Vec<_>>(),
        "contact": contact.map(|(t, p)| json!({"t": round(t, 3), "p": pt(p)})),
        "contact_frames": contact_frames,
        "contacts": contact_intervals(log).iter().map(|iv| json!([round(iv[0], 3), round(iv[1], 3)])).collect::<Vec<_>>(),
    })
}

/// When each IAPF local path stops being followed: the next local path, or the first mode
/// change after it to a mode other than emergency and rejoin, or the end of the run, s.
fn local_until(nav: &NavRecord, k: usize, t_end: f64) -> f64 {
    let t = nav.local_paths[k].0;
    let next = nav.local_paths.get(k + 1).map_or(f64::INFINITY, |p| p.0);
    let leave = nav
        .mode_changes
        .iter()
        .find(|(tc, m, _)| *tc > t && !matches!(m, NavMode::Emergency | NavMode::Rejoin))
        .map_or(f64::INFINITY, |c| c.0);
    next.min(leave).min(t_end)
}

fn nav_json(nav: &NavRecord, t_end: f64) -> Value {
    let plans: Vec<Value> = nav
        .plans
        .iter()
        .map(|p| {
            json!({
                "t": round(p.adopted_s, 3),
                "boxes": p.boxes_um.iter().map(|b| json!([round(b[0], 1), round(b[1], 1), round(b[2], 1), round(b[3], 1)])).collect::<Vec<_>>(),
                "traj": path_json(&p.trajectory_um),
            })
        })
        .collect();
    let local: Vec<Value> = (0..nav.local_paths.len())
        .map(|k| {
            let (t, path, _) = &nav.local_paths[k];
            json!({
                "t": round(*t, 3),
                "until": round(local_until(nav, k, t_end), 3),
                "path": path_json(path),
            })
        })
        .collect();
    let mut tracks: Vec<Value> = Vec::new();
    for (k, te) in nav.track_events.iter().enumerate() {
        if te.kind != TrackEventKind::Confirmed {
            continue;
        }
        let Some(s) = &te.shape else { continue };
        let until = nav.track_events[k + 1..]
            .iter()
            .find(|o| o.id == te.id)
            .map_or(t_end, |o| o.t_s);
        tracks.push(json!({
            "t": round(te.t_s, 3),
            "until": round(until, 3),
            "s": shape_json(s),
            "moving": te.moving,
        }));
    }
    json!({
        "plans": plans,
        "local": local,
        "tracks": tracks,
        "model": nav.map.as_ref().map(|(b, i)| json!({"blocked": runs_json(b), "inflated": runs_json(i)})),
    })
}

/// Colour of a controller's robot (the figures' palette).
pub fn controller_colour(kind: &str) -> &'static str {
    match kind {
        "plos" => "rgb(230,120,0)",
        "pid" => "rgb(0,150,60)",
        "plos-pid" => "rgb(150,60,200)",
        "plos-pid-eso" => "rgb(220,20,40)",
        "ilos" => "rgb(0,110,220)",
        _ => "rgb(80,80,80)",
    }
}

/// The replay's data for `runs` (all on one scenario; the first gives the world).
pub fn replay_data(runs: &[&RunResult], name: &str) -> Value {
    let r0 = runs[0];
    let sc = &r0.scenario;
    let [w, h] = sc.workspace_um();
    let t_end = runs
        .iter()
        .filter_map(|r| r.outcome.log.last().map(|x| x.t_s))
        .fold(0.0, f64::max);
    let true_map = helinav_harness::twin_rig::twin_config(sc, sc.seed)
        .ok()
        .and_then(|c| c.world.map.map(|m| runs_json(m.grid())));
    let events: Vec<Value> = sc
        .world
        .events
        .iter()
        .filter_map(|e| {
            e.shape().map(|s| {
                json!({"t": round(e.at_s, 3), "s": shape_json(&s), "v": [round(e.velocity_um_s[0], 3), round(e.velocity_um_s[1], 3)]})
            })
        })
        .collect();
    json!({
        "name": name,
        "w": round(w, 1),
        "h": round(h, 1),
        "t_end": round(t_end, 3),
        "robot": [sc.robot.length_um, sc.robot.width_um],
        "start": pt(sc.task.start),
        "goal": sc.task.goal.map(pt),
        "reference": r0.reference.iter().map(|p| pt(*p)).collect::<Vec<_>>(),
        "obstacles": sc.world.obstacles.iter().map(shape_json).collect::<Vec<_>>(),
        "events": events,
        "true_map": true_map,
        "nav": r0.nav.as_ref().filter(|_| runs.len() == 1).map(|n| nav_json(n, t_end)),
        "imax": sc.actuation.max_current_a,
        "modes": MODES.iter().map(|m| m.as_str()).collect::<Vec<_>>(),
        "runs": runs.iter().map(|r| run_json(r, controller_colour(&r.outcome.metrics.controller), sc.camera.pixel_um, sc.camera.height_px)).collect::<Vec<_>>(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(t_s: f64, mode: NavMode, collision: bool) -> LogRow {
        LogRow {
            t_s,
            true_um: [t_s, 2.0 * t_s],
            true_heading_rad: 0.0,
            true_course_rad: f64::NAN,
            est_um: None,
            est_heading_rad: None,
            ref_um: [0.0, 0.0],
            e_d_um: 0.0,
            e_theta_rad: f64::NAN,
            mode,
            cmd_heading_rad: 0.0,
            cmd_speed_um_s: 0.0,
            cmd_frequency_hz: 0.0,
            field_scale: 1.0,
            currents_a: vec![0.0; 8],
            compute_ms: 0.0,
            capture_px: None,
            collision,
        }
    }

    #[test]
    fn grid_runs_cover_exactly_the_blocked_cells() {
        // A seeded pseudo-random 23 × 17 grid: every cell centre lies in exactly one run when
        // blocked and in none when free; no run is longer than the row's blocked stretch.
        let (w, h, cell) = (23usize, 17usize, 12.5);
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let rows: Vec<String> = (0..h)
            .map(|_| {
                (0..w)
                    .map(|_| {
                        state ^= state << 13;
                        state ^= state >> 7;
                        state ^= state << 17;
                        if state.is_multiple_of(3) { '#' } else { '.' }
                    })
                    .collect()
            })
            .collect();
        let refs: Vec<&str> = rows.iter().map(|s| s.as_str()).collect();
        let g = OccupancyGrid::from_rows(&refs, cell).unwrap();
        let runs = grid_runs(&g);
        let mut blocked = 0;
        for (r, text) in rows.iter().enumerate() {
            for (c, ch) in text.chars().enumerate() {
                // Row 0 is the top row: its cells span y ∈ [(h − 1)·cell, h·cell].
                let x = (c as f64 + 0.5) * cell;
                let y = (h as f64 - 1.0 - r as f64 + 0.5) * cell;
                let n = runs
                    .iter()
                    .filter(|b| b[0] < x && x < b[2] && b[1] < y && y < b[3])
                    .count();
                let want = usize::from(ch == '#');
                blocked += want;
                assert_eq!(n, want, "cell ({c}, {r}) '{ch}' in {n} runs");
            }
        }
        // Merged: fewer rectangles than cells, each one cell tall.
        assert!(runs.len() < blocked);
        assert!(runs.iter().all(|b| (b[3] - b[1] - cell).abs() < 1e-9));
    }

    #[test]
    fn thin_path_keeps_ends_and_spacing() {
        // 0, 1, …, 100 µm along a line: kept 0, 6, …, 96 and the end, 100.
        let pts: Vec<Vec2> = (0..=100).map(|k| [k as f64, 0.0]).collect();
        let thin = thin_path(&pts, 6.0);
        let mut want: Vec<Vec2> = (0..=16).map(|k| [6.0 * k as f64, 0.0]).collect();
        want.push([100.0, 0.0]);
        assert_eq!(thin, want);
        assert_eq!(thin_path(&pts[..1], 6.0), vec![[0.0, 0.0]]);
        assert!(thin_path(&[], 6.0).is_empty());
    }

    #[test]
    fn contacts_modes_and_decimation_from_the_log() {
        // 30 fps: frames 0..=9; contact in frames 3–4 and 7; modes track ×5, emergency ×3,
        // track ×2.
        let modes = [0, 0, 0, 0, 0, 1, 1, 1, 0, 0].map(|k| [NavMode::Track, NavMode::Emergency][k]);
        let contact = [3, 4, 7];
        let log: Vec<LogRow> = (0..10)
            .map(|k| row(k as f64 / 30.0, modes[k], contact.contains(&k)))
            .collect();
        let t = |k: usize| k as f64 / 30.0;
        assert_eq!(contact_intervals(&log), vec![[t(3), t(4)], [t(7), t(7)]]);
        let (first, n) = first_contact(&log);
        assert_eq!(first, Some((t(3), [t(3), 2.0 * t(3)])));
        assert_eq!(n, 3);
        let (tr, em) = (mode_index(NavMode::Track), mode_index(NavMode::Emergency));
        assert_eq!(
            mode_segments(&log),
            vec![(t(0), t(5), tr), (t(5), t(8), em), (t(8), t(9), tr)]
        );
        assert_eq!(decimation(&log), 2, "30 fps kept at 15");
        assert_eq!(decimation(&log[..1]), 1);
        assert_eq!(MODES[mode_index(NavMode::Failed)], NavMode::Failed);
    }
}
