//! World model and blockage check against independent truth: every local update equals a
//! from-scratch rasterise + border wall + `DistanceField::compute`, with the inflation the
//! blocked cells, `inflate_true` of the wall and prior, and every centre within R of a shape by
//! its exact signed distance; clearance and the nearest
//! obstacle's direction equal a brute force over all blocked squares; the blockage check's
//! first static blockage equals a brute force over the samples and its time to collision
//! against a moving circle the closed-form root of the robot–circle quadratic; bad input gives
//! errors. Hand-computed cases of the blockage check are in `tests/blockage.rs`.

use helinav_core::Shape;
use helinav_planning::{
    BlockCause, DistanceField, MovingPrediction, OccupancyGrid, WorldConfig, WorldError,
    WorldModel, block_border, first_blocked_on_polyline, inflate_true, rasterize_shapes,
};
use proptest::prelude::*;
use std::collections::BTreeMap;

/// 60 × 45 cells of 5 µm; R = 12 µm, cap 27 µm (windows much smaller than the map).
const CFG: WorldConfig = WorldConfig {
    width_um: 300.0,
    height_um: 225.0,
    cell_um: 5.0,
    inflation_radius_um: 12.0,
    distance_cap_um: 27.0,
};

#[derive(Debug, Clone)]
enum Op {
    Add(u32, Shape),
    Remove(u32),
    Replace(u32, Shape),
}

/// Circles, rectangles and triangles anywhere over the map and up to 40 µm past its edges.
fn shape() -> impl Strategy<Value = Shape> {
    let pt = || (-40.0f64..340.0, -40.0f64..265.0);
    prop_oneof![
        (pt(), 1.0f64..40.0).prop_map(|((x, y), r)| Shape::Circle {
            center: [x, y],
            radius: r
        }),
        (pt(), 0.5f64..60.0, 0.5f64..60.0).prop_map(|((x, y), w, h)| Shape::Rect {
            min: [x, y],
            max: [x + w, y + h]
        }),
        (
            pt(),
            -50.0f64..50.0,
            -50.0f64..50.0,
            -50.0f64..50.0,
            -50.0f64..50.0
        )
            .prop_map(|((x, y), a, b, c, d)| Shape::Polygon {
                vertices: vec![[x, y], [x + a, y + b], [x + c, y + d]]
            }),
    ]
}

fn op() -> impl Strategy<Value = Op> {
    prop_oneof![
        2 => (0u32..6, shape()).prop_map(|(i, s)| Op::Add(i, s)),
        1 => (0u32..6).prop_map(Op::Remove),
        2 => (0u32..6, shape()).prop_map(|(i, s)| Op::Replace(i, s)),
    ]
}

/// From scratch: the shapes rasterised (with the prior and the border wall OR-ed in) and their
/// EDT; the inflation: the blocked cells, the wall and prior inflated by the square rule, and
/// every cell whose centre lies within R of a shape (exact signed distance).
fn check_against_scratch(
    m: &WorldModel,
    shapes: &BTreeMap<u32, Shape>,
    prior: Option<&OccupancyGrid>,
) -> Result<(), TestCaseError> {
    let list: Vec<Shape> = shapes.values().cloned().collect();
    let mut g = rasterize_shapes(CFG.width_um, CFG.height_um, CFG.cell_um, &list).unwrap();
    if let Some(p) = prior {
        g.union_with(p).unwrap();
    }
    block_border(&mut g);
    prop_assert_eq!(m.blocked(), &g);
    let mut fixed = rasterize_shapes(CFG.width_um, CFG.height_um, CFG.cell_um, &[]).unwrap();
    if let Some(p) = prior {
        fixed.union_with(p).unwrap();
    }
    block_border(&mut fixed);
    let mut interior = fixed.clone();
    let depth = CFG.cell_um * std::f64::consts::FRAC_1_SQRT_2 * (1.0 + 1e-9);
    for row in 0..g.height {
        for c in 0..g.width {
            let p = g.cell_center_world(c, row);
            if list.iter().any(|s| s.signed_distance(p) <= -depth) {
                interior.set_blocked(c, row, true);
            }
        }
    }
    prop_assert_eq!(m.interior_blocked(), &interior);
    let mut infl = inflate_true(&fixed, CFG.inflation_radius_um);
    infl.union_with(&g).unwrap();
    let r = CFG.inflation_radius_um * (1.0 + 5e-13);
    for row in 0..g.height {
        for c in 0..g.width {
            let p = g.cell_center_world(c, row);
            if list.iter().any(|s| s.signed_distance(p) <= r) {
                infl.set_blocked(c, row, true);
            }
        }
    }
    prop_assert_eq!(m.inflated(), &infl);
    let df = DistanceField::compute(&g);
    for r in 0..g.height {
        for c in 0..g.width {
            let d = df.distance_um(c, r);
            let want = (d <= CFG.distance_cap_um * (1.0 + 1e-12)).then_some(d);
            prop_assert_eq!(m.centre_distance_um(c, r), want, "cell ({}, {})", c, r);
        }
    }
    prop_assert_eq!(m.shapes(), list);
    Ok(())
}

/// Whether a shape touches a cell of the map (from scratch).
fn touches_map(s: &Shape) -> bool {
    rasterize_shapes(
        CFG.width_um,
        CFG.height_um,
        CFG.cell_um,
        std::slice::from_ref(s),
    )
    .unwrap()
    .count_blocked()
        > 0
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, rng_seed: proptest::test_runner::RngSeed::Fixed(0x5eed_0001), ..ProptestConfig::default() })]

    /// After every add / remove / replace (overlapping shapes, shapes over the map edge), the
    /// blocked grid, the inflated grid and the capped distances equal a from-scratch rebuild.
    #[test]
    fn local_updates_equal_full_recomputation(
        ops in prop::collection::vec(op(), 1..14),
        prior_cells in prop::collection::vec((0u32..60, 0u32..45), 0..30),
        use_prior in any::<bool>(),
    ) {
        let mut m = WorldModel::new(CFG).unwrap();
        let mut truth: BTreeMap<u32, Shape> = BTreeMap::new();
        let mut prior = None;
        if use_prior {
            let mut p = OccupancyGrid::new(60, 45, 5.0).unwrap();
            for &(c, r) in &prior_cells {
                p.set_blocked(c, r, true);
            }
            m.set_prior(&p).unwrap();
            prior = Some(p);
        }
        check_against_scratch(&m, &truth, prior.as_ref())?;
        for op in ops {
            let v = m.version();
            let res = match &op {
                Op::Add(id, s) => m.add_obstacle(*id, s).map(|_| ()),
                Op::Remove(id) => m.remove_obstacle(*id).map(|_| ()),
                Op::Replace(id, s) => m.replace_obstacle(*id, s),
            };
            // The reference's verdict.
            let want = match &op {
                Op::Add(id, _) if truth.contains_key(id) => Err("duplicate"),
                Op::Remove(id) | Op::Replace(id, _) if !truth.contains_key(id) => Err("unknown"),
                Op::Add(_, s) | Op::Replace(_, s) if !touches_map(s) => Err("outside"),
                _ => Ok(()),
            };
            match (&res, want) {
                (Ok(()), Ok(())) => {
                    match op {
                        Op::Add(id, s) | Op::Replace(id, s) => { truth.insert(id, s); }
                        Op::Remove(id) => { truth.remove(&id); }
                    }
                    prop_assert_eq!(m.version(), v + 1);
                }
                (Err(WorldError::DuplicateObstacle(_)), Err("duplicate"))
                | (Err(WorldError::UnknownObstacle(_)), Err("unknown"))
                | (Err(WorldError::OutsideMap { .. }), Err("outside")) => {
                    prop_assert_eq!(m.version(), v);
                }
                (got, want) => prop_assert!(false, "{:?}: got {:?}, want {:?}", op, got, want),
            }
            check_against_scratch(&m, &truth, prior.as_ref())?;
        }
        // Clearing the prior leaves exactly the shapes.
        m.clear_prior();
        check_against_scratch(&m, &truth, None)?;
    }
}

/// Brute force over every blocked square: (distance, nearest point, second-nearest distinct
/// point's distance).
fn brute_nearest(g: &OccupancyGrid, p: [f64; 2]) -> Option<(f64, [f64; 2], f64)> {
    let mut best: Option<(f64, [f64; 2])> = None;
    let mut second = f64::INFINITY;
    for (c, r) in g.blocked_cells() {
        let [x0, y0, x1, y1] = g.cell_bounds_world(c, r);
        let q = [p[0].clamp(x0, x1), p[1].clamp(y0, y1)];
        let d = (p[0] - q[0]).hypot(p[1] - q[1]);
        match best {
            Some((bd, bq)) if d < bd => {
                if (q[0] - bq[0]).hypot(q[1] - bq[1]) > 1e-9 {
                    second = bd;
                }
                best = Some((d, q));
            }
            Some((_, bq)) => {
                if (q[0] - bq[0]).hypot(q[1] - bq[1]) > 1e-9 {
                    second = second.min(d);
                }
            }
            None => best = Some((d, q)),
        }
    }
    best.map(|(d, q)| (d, q, second))
}

/// A fixed random scene of 12 obstacles (xorshift, seeded).
fn scene(seed: u64) -> WorldModel {
    let mut s = seed;
    let mut next = move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut m = WorldModel::new(CFG).unwrap();
    for id in 0..12 {
        let (x, y) = (next() * 300.0, next() * 225.0);
        let shape = match id % 3 {
            0 => Shape::Circle {
                center: [x, y],
                radius: 3.0 + next() * 15.0,
            },
            1 => Shape::Rect {
                min: [x, y],
                max: [x + 2.0 + next() * 20.0, y + 2.0 + next() * 20.0],
            },
            _ => Shape::Polygon {
                vertices: vec![
                    [x, y],
                    [x + 25.0 * next(), y + 3.0],
                    [x - 4.0, y + 20.0 * next() + 1.0],
                ],
            },
        };
        m.add_obstacle(id, &shape).unwrap();
    }
    m
}

#[test]
fn clearance_and_nearest_direction_match_brute_force() {
    let m = scene(0xC0FFEE);
    let g = m.blocked().clone();
    let mut s = 99u64;
    let mut next = move || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let (mut within, mut inside, mut compared) = (0, 0, 0);
    for _ in 0..3000 {
        let p = [next() * 300.0, next() * 225.0];
        let truth = brute_nearest(&g, p);
        let clear = m.clearance_um(p).unwrap();
        let near = m.nearest_obstacle(p).unwrap();
        match truth {
            Some((d, q, second)) if d <= CFG.distance_cap_um => {
                within += 1;
                assert!((clear - d).abs() < 1e-9, "{p:?}: clearance {clear} vs {d}");
                let (nd, dir) = near.expect("an obstacle within the cap");
                assert!((nd - d).abs() < 1e-9);
                assert!((dir[0].hypot(dir[1]) - 1.0).abs() < 1e-12, "unit vector");
                if d > 0.0 {
                    // Exact direction away from the nearest point, unless two distinct
                    // nearest points tie.
                    if second - d > 1e-6 {
                        compared += 1;
                        let want = [(p[0] - q[0]) / d, (p[1] - q[1]) / d];
                        let ang = (dir[0] * want[1] - dir[1] * want[0])
                            .atan2(dir[0] * want[0] + dir[1] * want[1]);
                        assert!(ang.abs() < 1e-9, "{p:?}: angle {ang}");
                    }
                } else {
                    // Inside: the direction leads out to a free cell.
                    inside += 1;
                    let mut t = 0.0;
                    let mut freed = false;
                    while t < CFG.distance_cap_um + 5.0 && !freed {
                        t += 0.01;
                        let x = [p[0] + dir[0] * t, p[1] + dir[1] * t];
                        freed = g.cell_of_world(x).is_some_and(|(c, r)| !g.is_blocked(c, r));
                    }
                    assert!(freed, "{p:?}: direction {dir:?} never leaves the obstacle");
                }
            }
            _ => {
                assert_eq!(clear, CFG.distance_cap_um, "{p:?}: saturates at the cap");
                assert!(near.is_none());
            }
        }
    }
    assert!(
        within > 500 && inside > 50 && compared > 400,
        "{within} {inside} {compared}"
    );
}

/// Samples of a straight line at constant speed: `p0 + v (t − t_start)` every `dt`.
fn line_samples(
    p0: [f64; 2],
    v: [f64; 2],
    t_start: f64,
    dt: f64,
    n: usize,
) -> Vec<(f64, [f64; 2])> {
    (0..n)
        .map(|i| {
            let t = t_start + i as f64 * dt;
            let u = t - t_start;
            (t, [p0[0] + v[0] * u, p0[1] + v[1] * u])
        })
        .collect()
}

#[test]
fn static_blockage_is_the_first_sample_not_statically_clear() {
    let m = scene(0xBEEF);
    // Diagonal sweeps across the scene; 2 µm steps (< half a 5 µm cell).
    for (p0, v) in [
        ([2.0, 2.0], [29.6, 22.1]),
        ([298.0, 3.0], [-29.5, 22.0]),
        ([1.0, 110.0], [30.0, 0.3]),
    ] {
        let now = 1.5;
        let samples = line_samples(p0, v, 1.0, 2.0 / v[0].hypot(v[1]), 140);
        for required in [0.0, 6.0, CFG.inflation_radius_um] {
            let b = m
                .first_blockage(&samples, &[], 0.0, f64::INFINITY, now, required)
                .unwrap();
            assert_eq!(b, m.first_static_blockage(&samples, now, required));
            // Brute force: a free inflated cell is clear; elsewhere (inside the map) every shape
            // and the wall's inner side (the border ring of 5 µm cells) must be at least
            // `required − 2` µm away. Samples before `now` count too.
            let inf = m.inflated();
            let shapes = m.shapes();
            let want = samples.iter().position(|&(_, p)| {
                let free_cell = inf
                    .cell_of_world(p)
                    .is_some_and(|(c, r)| !inf.is_blocked(c, r));
                let in_map = inf.cell_of_world(p).is_some();
                let wall = (p[0] - 5.0)
                    .min(295.0 - p[0])
                    .min(p[1] - 5.0)
                    .min(220.0 - p[1]);
                let far_from_shapes = wall >= required - 2.0
                    && shapes
                        .iter()
                        .all(|sh| sh.signed_distance(p) >= required - 2.0);
                !(free_cell || (in_map && far_from_shapes))
            });
            assert_eq!(b.map(|b| b.sample_index), want, "sweep from {p0:?}");
            let Some(b) = b else {
                assert!(
                    required < CFG.inflation_radius_um,
                    "the sweeps cross obstacles at R"
                );
                continue;
            };
            let i = b.sample_index;
            assert_eq!(b.cause, BlockCause::Static);
            assert_eq!((b.t_s, b.point_um), samples[i]);
            assert_eq!(b.time_to_collision_s, (samples[i].0 - now).max(0.0));
        }
    }
}

/// Smallest root ≥ 0 of |d + w t|² = ρ² (relative position d, relative velocity w).
fn first_contact(d: [f64; 2], w: [f64; 2], rho: f64) -> Option<f64> {
    let a = w[0] * w[0] + w[1] * w[1];
    let b = 2.0 * (d[0] * w[0] + d[1] * w[1]);
    let c = d[0] * d[0] + d[1] * d[1] - rho * rho;
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return None;
    }
    let t = (-b - disc.sqrt()) / (2.0 * a);
    (t >= 0.0).then_some(t)
}

#[test]
fn moving_circle_time_to_collision_matches_the_quadratic() {
    let m = WorldModel::new(WorldConfig {
        width_um: 2000.0,
        height_um: 2000.0,
        ..CFG
    })
    .unwrap();
    let r_clear = 20.0;
    // Robot along +x at 30 µm/s from (100, 1000) at t = 2 s; circles on crossing courses.
    let (p0, v, t_start) = ([100.0, 1000.0], [30.0, 0.0], 2.0);
    let samples = line_samples(p0, v, t_start, 0.05, 2000);
    // Each circle is placed to reach the line at time `meet` (µm off the line by `miss` < ρ + R).
    for (meet, u, rho, miss) in [
        (13.0, [-10.0, 25.0], 30.0, 0.0),
        (20.0, [0.0, -35.0], 45.0, 40.0),
        (30.0, [-40.0, 0.0], 15.0, -25.0),
        (8.0, [12.0, 30.0], 10.0, 29.0),
    ] {
        let on_line = [p0[0] + v[0] * (meet - t_start), p0[1] + miss];
        let c0 = [
            on_line[0] - u[0] * (meet - 1.0),
            on_line[1] - u[1] * (meet - 1.0),
        ];
        let t0 = 1.0;
        let mv = MovingPrediction {
            id: 7,
            shape: Shape::Circle {
                center: c0,
                radius: rho,
            },
            velocity_um_s: u,
            t0_s: t0,
        };
        // Relative position at t_start and relative velocity.
        let c_start = [c0[0] + u[0] * (t_start - t0), c0[1] + u[1] * (t_start - t0)];
        let d = [p0[0] - c_start[0], p0[1] - c_start[1]];
        let w = [v[0] - u[0], v[1] - u[1]];
        let t_star = t_start + first_contact(d, w, rho + r_clear).expect("a collision course");
        let b = m
            .first_blockage(
                &samples,
                std::slice::from_ref(&mv),
                r_clear,
                f64::INFINITY,
                t_start,
                0.0,
            )
            .unwrap()
            .expect("blocked");
        assert_eq!(b.cause, BlockCause::Moving(7));
        assert!(
            (b.time_to_collision_s - (t_star - t_start)).abs() < 1e-6,
            "{} vs {}",
            b.time_to_collision_s,
            t_star - t_start
        );
        let want_i = samples.iter().position(|&(t, _)| t >= t_star).unwrap();
        assert!(b.sample_index == want_i || (samples[want_i].0 - t_star).abs() < 1e-9);
    }
}

#[test]
fn a_moving_obstacle_passing_behind_the_robot_is_not_a_blockage() {
    let m = WorldModel::new(WorldConfig {
        width_um: 2000.0,
        height_um: 2000.0,
        ..CFG
    })
    .unwrap();
    let (p0, v) = ([100.0, 1000.0], [30.0, 0.0]);
    let samples = line_samples(p0, v, 0.0, 0.05, 1000); // 50 s, to x = 1600
    // Crosses y = 1000 at x = 300 at t = 20 s, when the robot is at x = 700.
    let behind = MovingPrediction {
        id: 3,
        shape: Shape::Circle {
            center: [300.0, 1400.0],
            radius: 30.0,
        },
        velocity_um_s: [0.0, -20.0],
        t0_s: 0.0,
    };
    // Closed form: its least distance to the robot exceeds ρ + R ...
    let d = [p0[0] - 300.0, p0[1] - 1400.0];
    let w = [30.0, 20.0];
    assert!(first_contact(d, w, 30.0 + 20.0).is_none());
    assert_eq!(
        m.first_blockage(
            &samples,
            std::slice::from_ref(&behind),
            20.0,
            f64::INFINITY,
            0.0,
            0.0
        )
        .unwrap(),
        None
    );
    // ... while the same obstacle 20 s earlier on its course meets the robot.
    let ahead = MovingPrediction {
        t0_s: 200.0 / 30.0 - 20.0,
        ..behind.clone()
    };
    let b = m
        .first_blockage(&samples, &[behind, ahead], 20.0, f64::INFINITY, 0.0, 0.0)
        .unwrap()
        .unwrap();
    assert_eq!(b.cause, BlockCause::Moving(3));
    assert!(b.t_s > 0.0 && b.t_s < 20.0);
}

#[test]
fn polyline_check_finds_the_first_point_below_the_clearance() {
    let m = scene(0xBEEF);
    let g = m.blocked().clone();
    let brute_clear = |p: [f64; 2]| brute_nearest(&g, p).map_or(f64::INFINITY, |b| b.0);
    // Through the centres of two circles of the scene (ids 3 and 9), so every clearance is hit.
    let centre = |id| match m.shape(id) {
        Some(Shape::Circle { center, .. }) => {
            [center[0].clamp(1.0, 299.0), center[1].clamp(1.0, 224.0)]
        }
        s => panic!("{s:?}"),
    };
    let poly = [[2.0, 2.0], centre(3), centre(9), [290.0, 120.0]];
    for req in [0.0, 5.0, 12.0, 27.0] {
        let got = first_blocked_on_polyline(&m, &poly, req).unwrap();
        // Brute force: march at 0.01 µm.
        let mut along = 0.0;
        let mut want = None;
        'seg: for k in 0..poly.len() - 1 {
            let (a, b) = (poly[k], poly[k + 1]);
            let len = (b[0] - a[0]).hypot(b[1] - a[1]);
            let n = (len / 0.01).ceil() as usize;
            for i in 0..=n {
                let u = i as f64 / n as f64;
                let p = [a[0] + u * (b[0] - a[0]), a[1] + u * (b[1] - a[1])];
                if brute_clear(p) < req {
                    want = Some(along + u * len);
                    break 'seg;
                }
            }
            along += len;
        }
        match (got, want) {
            (Some(g), Some(w)) => {
                assert!(
                    g.distance_along_um >= w - 0.011
                        && g.distance_along_um <= w + CFG.cell_um / 16.0 + 1e-9,
                    "clearance {req}: {} vs {w}",
                    g.distance_along_um
                );
                assert!(m.clearance_um(g.point_um).unwrap() < req);
            }
            (None, None) => {}
            (g, w) => panic!("clearance {req}: {g:?} vs {w:?}"),
        }
        if req > 0.0 {
            assert!(
                want.is_some(),
                "the test polyline should meet the scene at {req}"
            );
        }
    }
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let bad_cfgs = [
        WorldConfig {
            cell_um: 0.0,
            ..CFG
        },
        WorldConfig {
            cell_um: -5.0,
            ..CFG
        },
        WorldConfig {
            width_um: f64::NAN,
            ..CFG
        },
        WorldConfig {
            inflation_radius_um: -1.0,
            ..CFG
        },
        WorldConfig {
            distance_cap_um: 10.0,
            ..CFG
        },
    ];
    for c in bad_cfgs {
        let e = WorldModel::new(c).unwrap_err();
        assert!(matches!(e, WorldError::BadArgument(_)), "{c:?}: {e}");
    }
    let e = WorldModel::new(WorldConfig {
        cell_um: 0.0,
        ..CFG
    })
    .unwrap_err();
    assert!(e.to_string().contains("cell_um"), "{e}");

    let mut m = scene(1);
    let v = m.version();
    let nan = [f64::NAN, 3.0];
    assert!(m.is_free_inflated(nan).is_err());
    assert!(m.clearance_um(nan).is_err());
    assert!(m.nearest_obstacle([1.0, f64::INFINITY]).is_err());
    assert!(matches!(
        m.clearance_um([301.0, 3.0]),
        Err(WorldError::PointOutsideMap { .. })
    ));
    assert!(!m.is_free_inflated([-1.0, 3.0]).unwrap());
    let far = Shape::Circle {
        center: [1000.0, 1000.0],
        radius: 10.0,
    };
    let e = m.add_obstacle(50, &far).unwrap_err();
    assert!(matches!(e, WorldError::OutsideMap { id: 50, .. }), "{e}");
    assert!(m.replace_obstacle(0, &far).is_err());
    assert!(
        m.add_obstacle(
            51,
            &Shape::Circle {
                center: [10.0, 10.0],
                radius: -1.0
            }
        )
        .is_err()
    );
    assert!(matches!(
        m.add_obstacle(0, &far),
        Err(WorldError::DuplicateObstacle(0))
    ));
    assert!(matches!(
        m.remove_obstacle(99),
        Err(WorldError::UnknownObstacle(99))
    ));
    assert!(
        m.set_prior(&OccupancyGrid::new(10, 10, 5.0).unwrap())
            .is_err()
    );
    assert_eq!(m.version(), v, "refused updates change nothing");

    let ok = [(0.0, [10.0, 10.0]), (0.1, [11.0, 10.0])];
    // The moving half validates its inputs (a valid obstacle far away, so nothing blocks).
    let away = [MovingPrediction {
        id: 2,
        shape: Shape::Circle {
            center: [250.0, 200.0],
            radius: 1.0,
        },
        velocity_um_s: [0.0, 0.0],
        t0_s: 0.0,
    }];
    let check = |samples: &[(f64, [f64; 2])], clearance: f64, now: f64| {
        m.first_blockage(samples, &away, clearance, f64::INFINITY, now, 0.0)
    };
    assert!(check(&[(0.0, nan)], 12.0, 0.0).is_err());
    assert!(check(&[(0.2, [1.0, 1.0]), (0.1, [1.0, 1.0])], 12.0, 0.0).is_err());
    assert!(check(&ok, -1.0, 0.0).is_err());
    assert!(check(&ok, 12.0, f64::NAN).is_err());
    // Beyond `moving_until_s` the samples are not the moving half's: no error.
    assert!(
        m.first_blockage(&[(0.0, [1.0, 1.0]), (0.2, nan)], &away, 12.0, 0.1, 0.0, 0.0)
            .is_ok()
    );
    let mv = MovingPrediction {
        id: 1,
        shape: Shape::Circle {
            center: [0.0, 0.0],
            radius: 1.0,
        },
        velocity_um_s: [f64::NAN, 0.0],
        t0_s: 0.0,
    };
    let e = m
        .first_blockage(&ok, &[mv], 12.0, f64::INFINITY, 0.0, 0.0)
        .unwrap_err();
    assert!(e.to_string().contains("velocity_um_s"), "{e}");
    assert!(first_blocked_on_polyline(&m, &[[1.0, 1.0], nan], 5.0).is_err());
    assert!(first_blocked_on_polyline(&m, &[[1.0, 1.0]], 28.0).is_err());
    assert_eq!(first_blocked_on_polyline(&m, &[], 5.0).unwrap(), None);
}

#[test]
fn an_empty_world_reports_the_wall_distance_and_its_inward_normal() {
    // 300 × 225 µm of 5 µm cells: the wall is the border ring, its inner side the rectangle
    // [5, 295] × [5, 220]. No obstacle: the nearest "obstacle" is the wall.
    let m = WorldModel::new(CFG).unwrap();
    let cases = [
        ([20.0, 100.0], 15.0, [1.0, 0.0]),
        ([290.0, 100.0], 5.0, [-1.0, 0.0]),
        ([150.0, 210.0], 10.0, [0.0, -1.0]),
        ([150.0, 12.0], 7.0, [0.0, 1.0]),
    ];
    for (p, d, dir) in cases {
        assert!((m.clearance_um(p).unwrap() - d).abs() < 1e-9, "{p:?}");
        let (nd, ndir) = m
            .nearest_obstacle(p)
            .unwrap()
            .expect("the wall is within the cap");
        assert!((nd - d).abs() < 1e-9, "{p:?}: {nd}");
        assert!(
            (ndir[0] - dir[0]).abs() < 1e-12 && (ndir[1] - dir[1]).abs() < 1e-12,
            "{p:?}: {ndir:?}"
        );
        assert!((m.wall_gap_um(p) - d).abs() < 1e-9);
    }
    // Beyond the cap (27 µm) from every wall: nothing near.
    assert_eq!(m.nearest_obstacle([150.0, 100.0]).unwrap(), None);
    assert_eq!(m.clearance_um([150.0, 100.0]).unwrap(), CFG.distance_cap_um);
    // The wall's cells are blocked and inflated by R = 12 µm from its inner side: the cell
    // centred 12.5 µm from x = 5 is free, the one centred 7.5 µm from it is not.
    assert!(m.blocked().is_blocked(0, 20) && !m.blocked().is_blocked(1, 20));
    assert!(m.inflated().is_blocked(2, 20) && !m.inflated().is_blocked(3, 20));
    // An obstacle nearer than the wall wins.
    let mut m = m;
    m.add_obstacle(
        1,
        &Shape::Circle {
            center: [40.0, 100.0],
            radius: 5.0,
        },
    )
    .unwrap();
    let (nd, ndir) = m.nearest_obstacle([28.0, 100.0]).unwrap().unwrap();
    assert!(nd < 23.0 - 5.0 && ndir[0] < 0.0, "{nd} {ndir:?}");
}

/// A passage whose walls keep the radius plus less than a cell from the gap's middle row
/// (bench-g4-s2026000254: a 99.8 µm gap between the camera's outlines of two passage walls,
/// 45 µm inflation). The walls' cells reach up to a cell beyond their shapes (here 4 µm on
/// each side); inflating those cells by the square rule left no free centre in the gap, and
/// the global planner found no path the oracle called open. The inflation comes from the
/// shapes: the passage stays open, and every free centre still keeps more than R from every
/// shape.
#[test]
fn a_passage_a_cell_wider_than_the_inflation_stays_open() {
    let cfg = WorldConfig {
        width_um: 600.0,
        height_um: 400.0,
        cell_um: 5.0,
        inflation_radius_um: 45.0,
        distance_cap_um: 60.0,
    };
    let mut m = WorldModel::new(cfg).unwrap();
    // Gap y ∈ [201, 299]: 98 µm, 8 µm wider than twice the radius; its cells [205, 295].
    let walls = [
        Shape::Rect {
            min: [280.0, 0.0],
            max: [320.0, 201.0],
        },
        Shape::Rect {
            min: [280.0, 299.0],
            max: [320.0, 400.0],
        },
    ];
    for (i, w) in walls.iter().enumerate() {
        m.add_obstacle(i as u32, w).unwrap();
    }
    let g = m.inflated();
    // The old rule, for the record: the walls' cells inflated by the square rule close it.
    let mut cells = rasterize_shapes(600.0, 400.0, 5.0, &walls).unwrap();
    block_border(&mut cells);
    let square_rule = inflate_true(&cells, 45.0);
    let (a, b) = (
        g.cell_of_world([100.0, 250.0]).unwrap(),
        g.cell_of_world([500.0, 250.0]).unwrap(),
    );
    assert!(helinav_planning::jps(&square_rule, a, b).is_err());
    let path = helinav_planning::jps(g, a, b).expect("the passage is open");
    assert!(path.cells.len() > 2);
    for r in 0..g.height {
        for c in 0..g.width {
            if !g.is_blocked(c, r) {
                let p = g.cell_center_world(c, r);
                for w in &walls {
                    assert!(w.signed_distance(p) > 45.0, "free centre {p:?}");
                }
                assert!(m.wall_gap_um(p) > 45.0, "free centre {p:?} near the wall");
            }
        }
    }
}
