//! The generator's worlds against what they promise: reproducible, valid, feasible by the
//! oracle, pop-ups on the oracle path at their stated lead, concave groups really concave.

use helinav_core::Shape;
use helinav_worlds::oracle::{
    MAP_RESOLUTION_MARGIN_UM, ORACLE_CELL_UM, OracleQuery, clearance_um, solve,
};
use helinav_worlds::polyline::{distance_to, first_entry_um};
use helinav_worlds::world::{ConcaveKind, PopupKind};
use helinav_worlds::world_file::world_toml;
use helinav_worlds::{GeneratedWorld, MAX_GRADE, generate, grade_params};

fn worlds() -> Vec<GeneratedWorld> {
    (0..=MAX_GRADE)
        .flat_map(|g| (1..=2u64).map(move |s| generate(g, 100 + s).unwrap()))
        .collect()
}

#[test]
fn the_same_seed_gives_the_same_file() {
    for g in [0, MAX_GRADE] {
        let a = world_toml(&generate(g, 5).unwrap(), &generate(g, 5).unwrap().scenario).unwrap();
        let w = generate(g, 5).unwrap();
        let b = world_toml(&w, &w.scenario).unwrap();
        assert_eq!(a, b);
        let other = generate(g, 6).unwrap();
        assert_ne!(b, world_toml(&other, &other.scenario).unwrap());
    }
}

#[test]
fn every_world_is_feasible_valid_and_reloads() {
    for w in worlds() {
        let sc = &w.scenario;
        sc.validate().unwrap();
        assert!(w.oracle.feasible, "{}: {:?}", sc.name, w.oracle.why);
        // The oracle path keeps the clearance (the inflation and the map-resolution margin)
        // from the true shapes (less half a cell diagonal) and from the wall, checked here
        // against the shapes themselves.
        let shapes = helinav_worlds::oracle::oracle_shapes(sc);
        let r = sc.navigation.inflation_radius_um + MAP_RESOLUTION_MARGIN_UM;
        let floor = r - ORACLE_CELL_UM * std::f64::consts::FRAC_1_SQRT_2 - 1e-9;
        for win in w.oracle.path_um.windows(2) {
            for k in 0..=20 {
                let t = k as f64 / 20.0;
                let p = [
                    win[0][0] + t * (win[1][0] - win[0][0]),
                    win[0][1] + t * (win[1][1] - win[0][1]),
                ];
                let c = clearance_um(sc.workspace_um(), &shapes, p);
                assert!(c >= floor, "{}: clearance {c} at {p:?}", sc.name);
            }
        }
        // Time = length / cruise.
        let o = &w.oracle;
        assert!((o.time_s.unwrap() * o.cruise_um_s - o.length_um.unwrap()).abs() < 1e-6);
        // The file loads back to the same scenario (world_toml checks it) and says so.
        let text = world_toml(&w, sc).unwrap();
        assert!(text.contains(&format!("grade {}", w.grade)));
        // Movers move, pop-ups do not, and every event is one or the other.
        assert_eq!(w.popups.len() + w.movers.len(), sc.world.events.len());
        for m in &w.movers {
            let v = sc.world.events[m.event].velocity_um_s;
            assert!((v[0].hypot(v[1]) - m.speed_um_s).abs() < 1e-9);
        }
        let p = grade_params(w.grade).unwrap();
        assert_eq!(w.passages.len() as u32, p.passages);
        for ps in &w.passages {
            let slack = ps.gap_width_um - 2.0 * sc.navigation.inflation_radius_um;
            assert!(slack >= p.passage_slack_um[0] - 1e-9 && slack <= p.passage_slack_um[1]);
        }
        assert_eq!(w.concave_groups.len() as u32, p.concave_groups);
    }
}

#[test]
fn popups_are_on_the_oracle_path_at_the_stated_lead() {
    for w in worlds() {
        let sc = &w.scenario;
        let p = grade_params(w.grade).unwrap();
        let half = 0.5 * sc.robot.length_um;
        let v = w.schedule.cruise_um_s;
        // The second pop-ups sit on the oracle path around the first ones.
        let mut around = sc.world.obstacles.clone();
        around.extend(
            w.popups
                .iter()
                .filter(|q| q.kind == PopupKind::First)
                .map(|q| sc.world.events[q.event].shape().unwrap()),
        );
        let path1 = solve(&OracleQuery {
            workspace_um: sc.workspace_um(),
            shapes: around,
            start: sc.task.start,
            goal: sc.task.goal.unwrap(),
            inflation_um: sc.navigation.inflation_radius_um + MAP_RESOLUTION_MARGIN_UM,
            cruise_um_s: v,
            cell_um: ORACLE_CELL_UM,
        })
        .unwrap()
        .path_um;
        for q in &w.popups {
            let ev = &sc.world.events[q.event];
            assert_eq!(ev.velocity_um_s, [0.0, 0.0]);
            // Triggered by the robot's approach: the reach is the nose's lead at cruise speed
            // (plus half the body), armed from the earliest event time; a second pop-up only
            // once its first has appeared.
            assert_eq!(ev.at_s, helinav_worlds::popup::EARLIEST_EVENT_S);
            let within = ev.when_robot_within_um.expect("a triggered pop-up");
            assert!(
                (within - (half + v * q.lead_s)).abs() < 1e-9,
                "{}: reach {within}",
                sc.name
            );
            match q.kind {
                PopupKind::First => assert_eq!(ev.after_event, None),
                PopupKind::Second => {
                    let first = w.popups[q.follows.unwrap()].event;
                    assert_eq!(ev.after_event, Some(first), "{}", sc.name);
                }
            }
            let shape = ev.shape().unwrap();
            let (path, range) = match q.kind {
                PopupKind::First => (&w.static_path_um, p.lead_s),
                PopupKind::Second => (&path1, p.second_lead_s),
            };
            let centre = shape.bbox_centre();
            assert!(
                distance_to(path, centre) < 1e-6,
                "{}: off the path",
                sc.name
            );
            let edge = first_entry_um(path, &shape, 1.0).unwrap();
            let robot = w.schedule.arc_at(q.at_s);
            let lead = (edge - robot - half) / v;
            assert!(
                (lead - q.lead_s).abs() < 1e-3,
                "{}: {lead} vs {}",
                sc.name,
                q.lead_s
            );
            assert!(q.lead_s >= range[0] && q.lead_s <= range[1]);
            // Never over the robot's scheduled place.
            let at = helinav_worlds::polyline::point_at(path, robot);
            assert!(
                shape.signed_distance(at) > half,
                "{}: on the robot",
                sc.name
            );
            if q.kind == PopupKind::Second {
                assert!(q.at_s > w.popups[q.follows.unwrap()].at_s);
            }
        }
        // Movers are triggered too, at least 150 µm from the robot's centre.
        for m in &w.movers {
            let ev = &sc.world.events[m.event];
            assert_ne!(ev.velocity_um_s, [0.0, 0.0]);
            let within = ev.when_robot_within_um.expect("a triggered mover");
            assert!(within >= 150.0 - 1e-9, "{}: mover reach {within}", sc.name);
        }
        assert_eq!(
            w.popups
                .iter()
                .filter(|q| q.kind == PopupKind::First)
                .count() as u32,
            p.popups
        );
        assert_eq!(
            w.popups
                .iter()
                .filter(|q| q.kind == PopupKind::Second)
                .count() as u32,
            p.second_popups
        );
    }
}

/// Area of the convex hull of `pts` (Andrew's monotone chain).
fn hull_area(mut pts: Vec<[f64; 2]>) -> f64 {
    pts.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| {
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    let mut h: Vec<[f64; 2]> = Vec::new();
    for pass in 0..2 {
        let start = h.len();
        let it: Box<dyn Iterator<Item = &[f64; 2]>> = if pass == 0 {
            Box::new(pts.iter())
        } else {
            Box::new(pts.iter().rev())
        };
        for &p in it {
            while h.len() >= start + 2 && cross(h[h.len() - 2], h[h.len() - 1], p) <= 0.0 {
                h.pop();
            }
            h.push(p);
        }
        h.pop();
    }
    let n = h.len();
    0.5 * (0..n)
        .map(|i| h[i][0] * h[(i + 1) % n][1] - h[(i + 1) % n][0] * h[i][1])
        .sum::<f64>()
        .abs()
}

fn rect_area(s: &Shape) -> f64 {
    let [x0, y0, x1, y1] = s.bbox();
    (x1 - x0) * (y1 - y0)
}

#[test]
fn concave_groups_are_really_concave() {
    let mut seen = [false; 2];
    for seed in 1..=6 {
        for g in 1..=MAX_GRADE {
            let w = generate(g, seed).unwrap();
            for grp in &w.concave_groups {
                let rects: Vec<&Shape> = grp
                    .obstacles
                    .iter()
                    .map(|&i| &w.scenario.world.obstacles[i])
                    .collect();
                assert_eq!(rects.len(), if grp.kind == ConcaveKind::U { 3 } else { 2 });
                seen[(grp.kind == ConcaveKind::L) as usize] = true;
                // Connected: every rectangle overlaps another in a set of positive area.
                for (i, a) in rects.iter().enumerate() {
                    let touches = rects.iter().enumerate().any(|(j, b)| {
                        let (p, q) = (a.bbox(), b.bbox());
                        i != j && p[0] < q[2] && q[0] < p[2] && p[1] < q[3] && q[1] < p[3]
                    });
                    assert!(touches, "{}: a loose rectangle", w.scenario.name);
                }
                // The union (sampled on a 1 µm lattice) misses a large part of the hull.
                let corners: Vec<[f64; 2]> = rects
                    .iter()
                    .flat_map(|s| {
                        let [x0, y0, x1, y1] = s.bbox();
                        [[x0, y0], [x1, y0], [x1, y1], [x0, y1]]
                    })
                    .collect();
                let hull = hull_area(corners.clone());
                let (xs, ys) = (
                    corners.iter().map(|c| c[0]).fold(f64::INFINITY, f64::min),
                    corners.iter().map(|c| c[1]).fold(f64::INFINITY, f64::min),
                );
                let (xe, ye) = (
                    corners
                        .iter()
                        .map(|c| c[0])
                        .fold(f64::NEG_INFINITY, f64::max),
                    corners
                        .iter()
                        .map(|c| c[1])
                        .fold(f64::NEG_INFINITY, f64::max),
                );
                let mut union = 0.0;
                let mut y = ys + 0.5;
                while y < ye {
                    let mut x = xs + 0.5;
                    while x < xe {
                        if rects.iter().any(|s| s.contains([x, y])) {
                            union += 1.0;
                        }
                        x += 1.0;
                    }
                    y += 1.0;
                }
                let sum: f64 = rects.iter().map(|s| rect_area(s)).sum();
                assert!(union < 1.1 * sum && union > 0.9 * sum, "{union} {sum}");
                assert!(
                    hull - union > 0.25 * hull,
                    "{}: union {union} of hull {hull}",
                    w.scenario.name
                );
                if grp.goal_inside {
                    let goal = w.scenario.task.goal.unwrap();
                    assert!(rects.iter().all(|s| !s.contains(goal)));
                    let [x0, y0, x1, y1] = [xs, ys, xe, ye];
                    assert!(goal[0] > x0 && goal[0] < x1 && goal[1] > y0 && goal[1] < y1);
                }
            }
        }
    }
    assert!(seen[0] && seen[1], "both a U and an L were drawn");
}
