//! The fast obstacle queries, box growth and verification against their reference versions
//! as first written (tests/common/oracles.rs), bit for bit, and against brute force.

mod common;

use common::blocked_squares;
use common::oracles::{
    Lines, box_clearance_by_lines, box_is_clear_by_lines, grow_box_reference, side_limit_by_lines,
    verify_reference,
};
use helinav_core::Shape;
use helinav_trajectory::corridor::grow_box;
use helinav_trajectory::obstacles::{GrowthMemo, ObstacleIndex, Side, point_box_distance};
use helinav_trajectory::verify::verify_portable;
use helinav_trajectory::{
    Limits, OccupancyGrid, SafeBox, Segment, SegmentEval, Trajectory, ViolationKind, verify,
};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

#[test]
fn grow_box_equals_the_reference_growth_bit_for_bit() {
    let mut rng = Pcg64::seed_from_u64(21);
    let (mut grown, mut refused) = (0, 0);
    for m in 0..40 {
        let (w, h) = (rng.random_range(5..80u32), rng.random_range(5..60u32));
        let cell = [1.0, 5.0, 10.0, 40.0, 150.0][m % 5];
        let mut g = OccupancyGrid::new(w, h, cell).unwrap();
        for _ in 0..rng.random_range(0..25) {
            let (c0, r0) = (rng.random_range(0..w), rng.random_range(0..h));
            let (rw, rh) = (
                rng.random_range(1..w / 4 + 2),
                rng.random_range(1..h / 4 + 2),
            );
            for r in r0..(r0 + rh).min(h) {
                for c in c0..(c0 + rw).min(w) {
                    g.set_blocked(c, r, true);
                }
            }
        }
        let (wu, hu) = (w as f64 * cell, h as f64 * cell);
        let shapes = if m % 4 == 3 {
            vec![
                Shape::Circle {
                    center: [0.3 * wu, 0.6 * hu],
                    radius: 0.1 * wu.min(hu),
                },
                Shape::Polygon {
                    vertices: vec![
                        [0.6 * wu, 0.2 * hu],
                        [0.9 * wu, 0.3 * hu],
                        [0.7 * wu, 0.5 * hu],
                    ],
                },
            ]
        } else {
            vec![]
        };
        let idx = ObstacleIndex::new(&g, &shapes).unwrap();
        for _ in 0..40 {
            let p = [rng.random::<f64>() * wu, rng.random::<f64>() * hu];
            let init = if rng.random::<bool>() {
                SafeBox::point(p)
            } else {
                SafeBox {
                    x_min: p[0],
                    y_min: p[1],
                    x_max: (p[0] + rng.random::<f64>() * 2.0 * cell).min(wu),
                    y_max: (p[1] + rng.random::<f64>() * 0.5 * cell).min(hu),
                }
            };
            let c = rng.random::<f64>() * 60.0;
            let step = [0.0, 0.3, 1.0, 2.5][rng.random_range(0..4)] * cell + 0.7;
            let cap = if rng.random_range(0..3) == 0 {
                let r = rng.random::<f64>() * 10.0 * cell;
                SafeBox {
                    x_min: p[0] - r,
                    y_min: p[1] - r,
                    x_max: p[0] + r,
                    y_max: p[1] + r,
                }
            } else {
                SafeBox {
                    x_min: f64::NEG_INFINITY,
                    y_min: f64::NEG_INFINITY,
                    x_max: f64::INFINITY,
                    y_max: f64::INFINITY,
                }
            };
            let want = grow_box_reference(&idx, init, c, step, &cap);
            let got = grow_box(&idx, init, c, step, &cap);
            match (want, got) {
                (Some(a), Some(b)) => {
                    assert_eq!(
                        a.to_array().map(f64::to_bits),
                        b.to_array().map(f64::to_bits)
                    );
                    grown += 1;
                }
                (None, None) => refused += 1,
                _ => panic!("{init:?} c {c}: {want:?} vs {got:?}"),
            }
        }
    }
    assert!(
        grown > 600 && refused > 100,
        "{grown} grown, {refused} refused"
    );
}

/// A random grid: scattered cells and a few bars, `density` the chance of a scattered cell.
fn random_grid(rng: &mut Pcg64, w: u32, h: u32, cell: f64, density: f64) -> OccupancyGrid {
    let mut g = OccupancyGrid::new(w, h, cell).unwrap();
    for r in 0..h {
        for c in 0..w {
            if rng.random::<f64>() < density {
                g.set_blocked(c, r, true);
            }
        }
    }
    for _ in 0..4 {
        let (c0, r0) = (rng.random_range(0..w), rng.random_range(0..h));
        let (bw, bh) = (rng.random_range(1..w / 2 + 2), rng.random_range(1..3));
        let horizontal = rng.random::<bool>();
        for a in 0..bw {
            for t in 0..bh {
                let (c, r) = if horizontal {
                    (c0 + a, r0 + t)
                } else {
                    (c0 + t, r0 + a)
                };
                if c < w && r < h {
                    g.set_blocked(c, r, true);
                }
            }
        }
    }
    g
}

/// A random box inside the map; sides often on cell lines or tiny (the awkward cases).
fn random_box(rng: &mut Pcg64, g: &OccupancyGrid) -> SafeBox {
    let s = g.cell_um;
    let (wu, hu) = (g.width as f64 * s, g.height as f64 * s);
    let mut coord = |max: f64| -> f64 {
        match rng.random_range(0..4) {
            0 => (rng.random_range(0..=(max / s) as u32) as f64 * s).min(max),
            _ => rng.random::<f64>() * max,
        }
    };
    let (x0, x1, y0, y1) = (coord(wu), coord(wu), coord(hu), coord(hu));
    let mut b = SafeBox {
        x_min: x0.min(x1),
        x_max: x0.max(x1),
        y_min: y0.min(y1),
        y_max: y0.max(y1),
    };
    if rng.random_range(0..4) == 0 {
        // Thin or degenerate.
        b.x_max = b.x_min + rng.random::<f64>() * 0.3 * s;
        b.y_max = (b.y_min + rng.random::<f64>() * 5.0 * s).min(hu);
        b.x_max = b.x_max.min(wu);
    }
    b
}

#[test]
fn fast_side_limits_and_box_tests_equal_the_line_by_line_scans() {
    let mut rng = Pcg64::seed_from_u64(11);
    let mut compared = 0usize;
    let mut blocked_boxes = 0usize;
    let mut reach_claims = 0usize;
    for m in 0..60 {
        let (w, h) = (rng.random_range(1..60), rng.random_range(1..50));
        let cell = [0.5, 1.0, 3.0, 10.0, 150.0][m % 5];
        let density = [0.0, 0.01, 0.05, 0.2, 0.6][(m / 5) % 5];
        let g = random_grid(&mut rng, w, h, cell, density);
        let idx = ObstacleIndex::new(&g, &[]).unwrap();
        let lines = Lines::new(&g);
        for _ in 0..150 {
            let b = random_box(&mut rng, &g);
            let c = match rng.random_range(0..5) {
                0 => 0.0,
                1 => rng.random::<f64>() * cell,
                2 => cell * rng.random_range(1..6) as f64,
                _ => rng.random::<f64>() * 8.0 * cell,
            };
            for side in [Side::Right, Side::Top, Side::Left, Side::Bottom] {
                let want = side_limit_by_lines(&lines, &b, side, c);
                let got = idx.side_limit(&b, side, c);
                assert_eq!(got.to_bits(), want.to_bits(), "{b:?} {side:?} c {c}");
                let mut memo = GrowthMemo::default();
                let again = idx.side_limit_growing(&b, side, c, &mut memo);
                assert_eq!(again.to_bits(), want.to_bits(), "{b:?} {side:?} memo");
                // side_reaches never claims a target the limit does not reach, and claims
                // targets a little short of it.
                let forward = matches!(side, Side::Right | Side::Top);
                for f in [-2.0, -0.3, -1e-3, 0.0, 1e-9, 0.5] {
                    let target = if forward {
                        want - f * cell
                    } else {
                        want + f * cell
                    };
                    if idx.side_reaches(&b, side, c, target) {
                        reach_claims += 1;
                        assert!(
                            if forward {
                                want >= target
                            } else {
                                want <= target
                            },
                            "{b:?} {side:?} c {c}: claims {target}, limit {want}"
                        );
                    }
                }
            }
            let want = box_is_clear_by_lines(&lines, &b, c);
            assert_eq!(idx.box_is_clear(&b, c), want, "{b:?} c {c}");
            blocked_boxes += !want as usize;
            compared += 1;
        }
    }
    assert_eq!(compared, 9000);
    // Both outcomes of the box test occur often enough to be exercised.
    assert!(
        blocked_boxes > 2000 && blocked_boxes < 8000,
        "{blocked_boxes}"
    );
    assert!(reach_claims > 20_000, "{reach_claims}");
}

#[test]
fn fast_box_clearance_equals_the_row_by_row_scan() {
    let mut rng = Pcg64::seed_from_u64(13);
    for m in 0..50 {
        let (w, h) = (rng.random_range(1..60), rng.random_range(1..50));
        let cell = [0.5, 2.0, 10.0, 150.0][m % 4];
        let density = [0.0, 0.01, 0.05, 0.3][(m / 4) % 4];
        let g = random_grid(&mut rng, w, h, cell, density);
        let idx = ObstacleIndex::new(&g, &[]).unwrap();
        let lines = Lines::new(&g);
        for _ in 0..150 {
            let b = random_box(&mut rng, &g);
            let cap = rng.random::<f64>() * 10.0 * cell;
            let want = box_clearance_by_lines(&lines, &b, cap);
            let got = idx.box_clearance_um(&b, cap);
            assert_eq!(got.to_bits(), want.to_bits(), "{b:?} cap {cap}");
        }
    }
}

#[test]
fn side_limits_are_exact_against_brute_force_distances() {
    // The limit keeps the clearance (brute force over every blocked square), and 1e-6 cell
    // further it is lost, unless the side reached the map's edge.
    let mut rng = Pcg64::seed_from_u64(12);
    let mut checked = 0;
    for m in 0..30 {
        let cell = [1.0, 4.0, 25.0][m % 3];
        let g = random_grid(&mut rng, 30, 24, cell, 0.04);
        let idx = ObstacleIndex::new(&g, &[]).unwrap();
        let squares = blocked_squares(&g);
        let dist = |b: &SafeBox| {
            squares
                .iter()
                .map(|q| {
                    let dx = (b.x_min - q.x_max).max(q.x_min - b.x_max).max(0.0);
                    let dy = (b.y_min - q.y_max).max(q.y_min - b.y_max).max(0.0);
                    dx.hypot(dy)
                })
                .fold(f64::INFINITY, f64::min)
        };
        let map = idx.bounds();
        for k in 0..120 {
            let b = if k % 2 == 0 {
                random_box(&mut rng, &g)
            } else {
                // A small box somewhere: mostly clear.
                let (x, y) = (
                    rng.random::<f64>() * map.x_max,
                    rng.random::<f64>() * map.y_max,
                );
                SafeBox {
                    x_min: x,
                    y_min: y,
                    x_max: (x + rng.random::<f64>() * 3.0 * cell).min(map.x_max),
                    y_max: (y + rng.random::<f64>() * 3.0 * cell).min(map.y_max),
                }
            };
            let c = rng.random::<f64>() * 3.0 * cell;
            if dist(&b) < c {
                continue;
            }
            for side in [Side::Right, Side::Top, Side::Left, Side::Bottom] {
                let lim = idx.side_limit(&b, side, c);
                let mut at = b;
                let (edge, dir) = match side {
                    Side::Right => (map.x_max, 1.0),
                    Side::Top => (map.y_max, 1.0),
                    Side::Left => (map.x_min, -1.0),
                    Side::Bottom => (map.y_min, -1.0),
                };
                let set = |bb: &mut SafeBox, v: f64| match side {
                    Side::Right => bb.x_max = v,
                    Side::Top => bb.y_max = v,
                    Side::Left => bb.x_min = v,
                    Side::Bottom => bb.y_min = v,
                };
                set(&mut at, lim);
                assert!(dist(&at) >= c - 1e-9 * cell, "{b:?} {side:?}: {lim}");
                if (lim - edge).abs() > 1e-9 {
                    let mut past = b;
                    set(&mut past, lim + dir * 1e-6 * cell);
                    assert!(dist(&past) < c, "{b:?} {side:?}: {lim} not tight");
                }
                checked += 1;
            }
        }
    }
    assert!(checked > 2000, "{checked}");
}

/// A random trajectory wandering over the map: continuous segments of random durations
/// with random velocities (some above the limits), and boxes around each segment that are
/// sometimes too small.
fn random_case(rng: &mut Pcg64, wu: f64, hu: f64) -> (Trajectory, Vec<SafeBox>) {
    let mut segs = Vec::new();
    let mut boxes = Vec::new();
    let mut p = [rng.random::<f64>() * wu, rng.random::<f64>() * hu];
    let mut t0 = 0.0;
    for _ in 0..rng.random_range(1..8) {
        let t: f64 = rng.random_range(0.3..6.0);
        let fast = if rng.random_range(0..4) == 0 {
            2.0
        } else {
            1.0
        };
        let mut cx = vec![p[0]];
        let mut cy = vec![p[1]];
        for j in 1..8i32 {
            let sc = fast * 14.0 / (t.powi(j - 1) * (j * j) as f64);
            cx.push((rng.random::<f64>() - 0.5) * sc);
            cy.push((rng.random::<f64>() - 0.5) * sc);
        }
        let seg = Segment {
            t0,
            t1: t0 + t,
            coef_x: cx,
            coef_y: cy,
        };
        let ev = SegmentEval::new(&seg);
        let mut bb = SafeBox::point(p);
        for i in 0..=200 {
            let q = ev.eval(t * i as f64 / 200.0).0;
            bb.x_min = bb.x_min.min(q[0]);
            bb.x_max = bb.x_max.max(q[0]);
            bb.y_min = bb.y_min.min(q[1]);
            bb.y_max = bb.y_max.max(q[1]);
        }
        let m = rng.random_range(-0.4..3.0);
        boxes.push(SafeBox {
            x_min: bb.x_min - m,
            y_min: bb.y_min - m,
            x_max: bb.x_max + m,
            y_max: bb.y_max + m,
        });
        p = seg.eval(seg.t1).p;
        t0 = seg.t1;
        segs.push(seg);
    }
    (Trajectory { segments: segs }, boxes)
}

#[test]
fn batched_verification_equals_the_sample_by_sample_pass_and_brute_force() {
    let mut rng = Pcg64::seed_from_u64(31);
    let (mut cases, mut with_violation, mut clearance_hits) = (0, 0, 0);
    let mut certified = 0;
    for m in 0..24 {
        let cell = [2.0, 10.0, 40.0][m % 3];
        let (w, h) = (120.0 / cell * 2.0, 90.0 / cell * 2.0);
        let mut g = OccupancyGrid::new(w as u32, h as u32, cell).unwrap();
        for _ in 0..rng.random_range(0..12) {
            let (c0, r0) = (rng.random_range(0..g.width), rng.random_range(0..g.height));
            for r in r0..(r0 + rng.random_range(1..4)).min(g.height) {
                for c in c0..(c0 + rng.random_range(1..4)).min(g.width) {
                    g.set_blocked(c, r, true);
                }
            }
        }
        let idx = ObstacleIndex::new(&g, &[]).unwrap();
        let squares = blocked_squares(&g);
        let map = idx.bounds();
        for _ in 0..8 {
            let (traj, boxes) = random_case(&mut rng, map.x_max, map.y_max);
            let limits = Limits::default();
            let required = rng.random_range(0.0..25.0);
            let step = [1.0, 0.5, 0.2][rng.random_range(0..3)];
            let got = verify(&traj, &boxes, &idx, &limits, required, step);
            let mut pts = Vec::new();
            let want = verify_reference(&mut pts, &traj, &boxes, &idx, &limits, required, step);
            assert_eq!(got, want);
            // The portable build of the same pass (the one without AVX2) too.
            let portable = verify_portable(&traj, &boxes, &idx, &limits, required, step);
            assert_eq!(portable, want);
            assert_eq!(
                got.min_clearance_um.to_bits(),
                want.min_clearance_um.to_bits()
            );
            // Brute force at every sample: the exact minimum clearance (capped) and no
            // clearance failure missed.
            assert_eq!(pts.len(), got.samples);
            let cap = required + cell;
            let mut min_cl = cap;
            for &(k, p) in &pts {
                let d = squares
                    .iter()
                    .map(|q| point_box_distance(p, q))
                    .fold(cap, f64::min);
                min_cl = min_cl.min(d);
                if d < required - 1e-9 {
                    assert!(
                        got.violations
                            .iter()
                            .any(|v| v.segment == k && v.kind == ViolationKind::Clearance),
                        "missed a clearance failure in segment {k} at {p:?}"
                    );
                }
            }
            assert!(
                (got.min_clearance_um - min_cl).abs() < 1e-9,
                "{} vs {min_cl}",
                got.min_clearance_um
            );
            cases += 1;
            // Segments whose box is certified take the batched path.
            certified += boxes
                .iter()
                .filter(|b| idx.box_clearance_um(b, cap) >= required)
                .count();
            with_violation += !got.passed() as usize;
            clearance_hits += (min_cl < cap) as usize;
        }
    }
    assert_eq!(cases, 192);
    assert!(
        with_violation > 30 && with_violation < 180,
        "{with_violation}"
    );
    assert!(clearance_hits > 30, "{clearance_hits}");
    assert!(certified > 200, "{certified}");
}
