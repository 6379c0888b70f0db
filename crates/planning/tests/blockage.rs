//! The world model's blockage check ([`WorldModel::first_blockage`]) on hand-computed cases: a
//! static circle on the samples (and the 2 µm of shape jitter the static check tolerates), a
//! moving circle crossing them inside and beyond the horizon, both at once (the earlier wins,
//! the static one on a tie), and the inputs only the moving half validates.

use helinav_core::Shape;
use helinav_planning::{BlockCause, MovingPrediction, WorldConfig, WorldModel};

/// 60 × 45 cells of 5 µm; R = 12 µm.
const CFG: WorldConfig = WorldConfig {
    width_um: 300.0,
    height_um: 225.0,
    cell_um: 5.0,
    inflation_radius_um: 12.0,
    distance_cap_um: 27.0,
};

/// A circle of radius 20 µm at (150, 100) µm. Its blocked cells in the row y ∈ [95, 100] start
/// at column 26 (x ≥ 130); inflated by 12 µm (centre to square) from column 24 (x ≥ 120).
fn world_with_circle() -> WorldModel {
    let mut m = WorldModel::new(CFG).unwrap();
    m.add_obstacle(
        1,
        &Shape::Circle {
            center: [150.0, 100.0],
            radius: 20.0,
        },
    )
    .unwrap();
    m
}

/// The robot along y = 100 from x = 50 µm at 10 µm/s: sample k at t = 0.1 k s, x = 50 + k µm.
fn samples() -> Vec<(f64, [f64; 2])> {
    (0..200)
        .map(|k| (k as f64 * 0.1, [50.0 + k as f64, 100.0]))
        .collect()
}

/// A circle of radius 5 µm moving down x = 100 at 10 µm/s, at (100, 150) µm at t = 0: it
/// meets the robot at (100, 100) at t = 5 s. Their distance is √2 |10 t − 50| µm, so with a
/// clearance of 10 µm (centre distance ≤ 15 µm) the robot is blocked from
/// t* = 5 − 1.5/√2 ≈ 3.939 s: first at sample 40 (t = 4.0 s, distance 14.14 µm; sample 39 is
/// 15.56 µm away).
fn crossing(id: u32, x_um: f64) -> MovingPrediction {
    let meet_s = (x_um - 50.0) / 10.0;
    MovingPrediction {
        id,
        shape: Shape::Circle {
            center: [x_um, 100.0 + 10.0 * meet_s],
            radius: 5.0,
        },
        velocity_um_s: [0.0, -10.0],
        t0_s: 0.0,
    }
}

#[test]
fn static_clearance_tolerates_two_micrometres_of_shape_jitter() {
    let m = world_with_circle();
    // x = 122: in an inflated cell, 28 − 20 = 8 µm from the shape: clear for 10 µm (8 ≥ 10 − 2).
    assert!(!m.is_free_inflated([122.0, 100.0]).unwrap());
    assert!(m.statically_clear([122.0, 100.0], 10.0));
    assert!(!m.statically_clear([122.0, 100.0], 10.5));
    // x = 123: 7 µm from the shape, not clear for 10 µm.
    assert!(!m.statically_clear([123.0, 100.0], 10.0));
    // x = 119: a free inflated cell answers, whatever the clearance asked for.
    assert!(m.is_free_inflated([119.0, 100.0]).unwrap());
    assert!(m.statically_clear([119.0, 100.0], 100.0));
    // Outside the map (or not finite): never clear; the map's far corner is the wall.
    assert!(!m.statically_clear([-0.5, 100.0], 0.0));
    assert!(!m.statically_clear([50.0, 225.5], 0.0));
    assert!(!m.statically_clear([f64::NAN, 100.0], 0.0));
    assert!(!m.statically_clear([300.0, 225.0], 0.0));
}

#[test]
fn the_wall_is_a_static_obstacle_with_the_same_jitter() {
    let m = WorldModel::new(CFG).unwrap();
    // The wall is the border ring of 5 µm cells: its inner side at x = 5. x = 14 lies in an
    // inflated cell (centre 12.5, 7.5 µm from the ring) and 9 µm from the wall: clear for
    // 10 µm (9 ≥ 10 − 2), not for 11.5 µm.
    assert!(!m.is_free_inflated([14.0, 100.0]).unwrap());
    assert!(m.statically_clear([14.0, 100.0], 10.0));
    assert!(!m.statically_clear([14.0, 100.0], 11.5));
    // The same by the far wall (inner side y = 220), and on the ring itself never.
    assert!(m.statically_clear([150.0, 211.0], 10.0));
    assert!(!m.statically_clear([150.0, 211.0], 11.5));
    assert!(!m.statically_clear([2.0, 100.0], 0.0));
    // A line of samples toward the wall is blocked at the first one within 12 − 2 µm of it.
    let s: Vec<(f64, [f64; 2])> = (0..120)
        .map(|k| (k as f64, [150.0, 100.0 + k as f64]))
        .collect();
    let b = m.first_static_blockage(&s, 0.0, 12.0).unwrap();
    assert_eq!(b.cause, BlockCause::Static);
    // y = 211 is 9 µm from the wall (blocked), y = 210 is 10 µm (clear).
    assert_eq!(b.point_um, [150.0, 211.0]);
}

#[test]
fn a_static_obstacle_on_the_samples_blocks_the_first_sample_too_close_to_it() {
    let m = world_with_circle();
    let s = samples();
    let now = 2.0;
    let b = m
        .first_blockage(&s, &[], 10.0, f64::INFINITY, now, 10.0)
        .unwrap()
        .expect("the circle lies on the samples");
    assert_eq!(
        b.sample_index, 73,
        "x = 123 µm, the first sample 7 µm from the shape"
    );
    assert_eq!(b.cause, BlockCause::Static);
    assert_eq!((b.t_s, b.point_um), s[73]);
    assert_eq!(b.time_to_collision_s, s[73].0 - now);
    // Samples before `now` count for the static check, with a time to collision of 0.
    let b = m.first_static_blockage(&s, 9.0, 10.0).unwrap();
    assert_eq!((b.sample_index, b.time_to_collision_s), (73, 0.0));
    // A required clearance of 0 µm: x = 132 is 2 µm inside the shape, still tolerated; the
    // first sample more than 2 µm inside is x = 133.
    let b = m.first_static_blockage(&s, now, 0.0).unwrap();
    assert_eq!(b.sample_index, 83);
}

#[test]
fn a_mover_crossing_the_samples_blocks_inside_its_horizon_only() {
    let m = WorldModel::new(CFG).unwrap();
    let s = samples();
    let mv = [crossing(7, 100.0)];
    let t_star = 5.0 - 1.5 / 2f64.sqrt();
    for until in [f64::INFINITY, 10.0, 4.0] {
        let b = m
            .first_blockage(&s, &mv, 10.0, until, 0.0, 10.0)
            .unwrap()
            .expect("the mover crosses within the horizon");
        assert_eq!(b.cause, BlockCause::Moving(7));
        assert_eq!(b.sample_index, 40);
        assert_eq!((b.t_s, b.point_um), s[40]);
        assert!(
            (b.time_to_collision_s - t_star).abs() < 1e-6,
            "{} vs {t_star}",
            b.time_to_collision_s
        );
    }
    // From now = 1 s the time to collision is counted from now.
    let b = m.first_blockage(&s, &mv, 10.0, 10.0, 1.0, 10.0).unwrap();
    assert!((b.unwrap().time_to_collision_s - (t_star - 1.0)).abs() < 1e-6);
    // The horizon ends before sample 40 (t = 4.0 s): nothing blocks.
    assert_eq!(
        m.first_blockage(&s, &mv, 10.0, 3.95, 0.0, 10.0).unwrap(),
        None
    );
    // A smaller clearance: the centre distance must come down to 5 + 8 = 13 µm, √2 |10 t − 50|
    // ≤ 13 from t = 5 − 1.3/√2 ≈ 4.081 s, first at sample 41 (t = 4.1 s, 12.73 µm).
    let b = m
        .first_blockage(&s, &mv, 8.0, 10.0, 0.0, 10.0)
        .unwrap()
        .unwrap();
    assert_eq!(b.sample_index, 41);
    assert!((b.time_to_collision_s - (5.0 - 1.3 / 2f64.sqrt())).abs() < 1e-6);
}

#[test]
fn with_both_the_earlier_blockage_wins_and_the_static_one_on_a_tie() {
    let m = world_with_circle();
    let s = samples();
    // The mover meets the robot before the static circle (sample 40 before 73) ...
    let b = m
        .first_blockage(&s, &[crossing(7, 100.0)], 10.0, 10.0, 0.0, 10.0)
        .unwrap()
        .unwrap();
    assert_eq!((b.cause, b.sample_index), (BlockCause::Moving(7), 40));
    // ... or after it (x = 200, sample 140, time 14.0 s) ...
    let b = m
        .first_blockage(&s, &[crossing(8, 200.0)], 10.0, 20.0, 0.0, 10.0)
        .unwrap()
        .unwrap();
    assert_eq!((b.cause, b.sample_index), (BlockCause::Static, 73));
    // ... or before it but beyond the horizon: the static one.
    let b = m
        .first_blockage(&s, &[crossing(7, 100.0)], 10.0, 3.0, 0.0, 10.0)
        .unwrap()
        .unwrap();
    assert_eq!((b.cause, b.sample_index), (BlockCause::Static, 73));
    // A mover standing on the static circle, blocking from 27 µm off its centre (x = 123), the
    // same sample as the static check: a tie, the static blockage is reported.
    let standing = MovingPrediction {
        id: 9,
        shape: Shape::Circle {
            center: [150.0, 100.0],
            radius: 20.0,
        },
        velocity_um_s: [0.0, 0.0],
        t0_s: 0.0,
    };
    let b = m
        .first_blockage(&s, std::slice::from_ref(&standing), 7.0, 20.0, 0.0, 10.0)
        .unwrap()
        .unwrap();
    assert_eq!((b.cause, b.sample_index), (BlockCause::Static, 73));
    // With a larger clearance it blocks from 30 µm off (x = 120, sample 70): it wins.
    let b = m
        .first_blockage(&s, &[standing], 10.0, 20.0, 0.0, 10.0)
        .unwrap()
        .unwrap();
    assert_eq!((b.cause, b.sample_index), (BlockCause::Moving(9), 70));
}

#[test]
fn only_the_moving_half_validates_its_inputs() {
    let m = world_with_circle();
    let bad = [(0.0, [f64::NAN, 100.0]), (0.1, [51.0, 100.0])];
    // No mover: a non-finite point is simply not clear.
    let b = m
        .first_blockage(&bad, &[], 10.0, f64::INFINITY, 0.0, 10.0)
        .unwrap()
        .unwrap();
    assert_eq!((b.cause, b.sample_index), (BlockCause::Static, 0));
    // With a mover: an error naming the sample.
    let e = m
        .first_blockage(&bad, &[crossing(7, 100.0)], 10.0, 10.0, 0.0, 10.0)
        .unwrap_err();
    assert!(e.to_string().contains("samples[0]"), "{e}");
}
