//! Random maps at three cell sizes (finer than, comparable to, and larger than the robot):
//! every plan passes independent verification; failures are only honest ones.

mod common;
use common::*;
use helinav_trajectory::{OccupancyGrid, TrajectoryError, TrajectoryPlanner, TrajectorySettings};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

fn random_map(rng: &mut Pcg64, w: u32, h: u32, cell: f64, n_rects: usize) -> OccupancyGrid {
    let mut g = OccupancyGrid::new(w, h, cell).unwrap();
    for _ in 0..n_rects {
        let (rw, rh) = (
            rng.random_range(1..w / 6 + 2),
            rng.random_range(1..h / 6 + 2),
        );
        let (c0, r0) = (rng.random_range(0..w), rng.random_range(0..h));
        for r in r0..(r0 + rh).min(h) {
            for c in c0..(c0 + rw).min(w) {
                g.set_blocked(c, r, true);
            }
        }
    }
    g
}

fn run(cell: f64, w: u32, h: u32, rects: usize, cases: usize, seed: u64) -> (usize, usize) {
    let mut rng = Pcg64::seed_from_u64(seed);
    let settings = TrajectorySettings::default();
    let radius = settings.inflation_radius_um;
    let required = settings.required_clearance_um();
    let (mut ok, mut tried) = (0, 0);
    let mut attempts = 0;
    while tried < cases && attempts < cases * 20 {
        attempts += 1;
        let g = random_map(&mut rng, w, h, cell, rects);
        let inflated = inflate_centres(&g, radius);
        let free: Vec<(u32, u32)> = (0..h)
            .flat_map(|r| (0..w).map(move |c| (c, r)))
            .filter(|&(c, r)| !inflated.is_blocked(c, r))
            .collect();
        if free.len() < 2 {
            continue;
        }
        let a = free[rng.random_range(0..free.len())];
        let b = free[rng.random_range(0..free.len())];
        if a == b {
            continue;
        }
        let Some(path) = grid_path(&inflated, a, b) else {
            continue;
        };
        tried += 1;
        let squares = blocked_squares(&g);
        let planner = TrajectoryPlanner::new(&g, &[], settings.clone()).unwrap();
        match planner.plan_path(&path) {
            Ok(plan) => {
                check_plan(&plan, &squares, required);
                ok += 1;
            }
            Err(TrajectoryError::TooClose { point, .. }) => {
                // Centre-based inflation admits cell centres within r − s/√2 of an obstacle.
                assert!(
                    clearance(&squares, point) < required,
                    "TooClose at {point:?} is wrong"
                );
            }
            Err(TrajectoryError::CorridorBlocked {
                at, clearance_um, ..
            }) => {
                assert!(
                    clearance_um < radius,
                    "blocked at {at:?} with clearance {clearance_um}"
                );
            }
            Err(e) => {
                let cor =
                    helinav_trajectory::build_corridor(planner.index(), &path, planner.settings())
                        .unwrap();
                for (k, b) in cor.boxes.iter().enumerate() {
                    let ov = if k > 0 {
                        b.intersection(&cor.boxes[k - 1])
                            .map(|x| (x.width(), x.height()))
                    } else {
                        None
                    };
                    eprintln!("box {k}: {:?} overlap {:?}", b.to_array(), ov);
                }
                eprintln!("path {path:?}");
                panic!("cell {cell}: unexpected failure {e}")
            }
        }
    }
    eprintln!("cell {cell} µm: {ok}/{tried} planned and verified");
    (ok, tried)
}

#[test]
fn random_maps_fine_cells() {
    let (ok, tried) = run(4.0, 150, 110, 25, 12, 1);
    assert!(tried >= 10 && ok * 10 >= tried * 7, "{ok}/{tried}");
}

#[test]
fn random_maps_medium_cells() {
    let (ok, tried) = run(20.0, 70, 50, 30, 12, 2);
    assert!(tried >= 10 && ok * 10 >= tried * 7, "{ok}/{tried}");
}

#[test]
fn random_maps_cells_larger_than_the_robot() {
    // 150 µm cells: inflation by 45 µm blocks no extra cell; the true geometry decides.
    let (ok, tried) = run(150.0, 40, 30, 25, 12, 3);
    assert!(tried >= 10 && ok == tried, "{ok}/{tried}");
}
