//! Random faults for a Monte Carlo batch (`helinav montecarlo --faults random`): per seed, a
//! `[faults]` section drawn from its own PCG-64 stream (independent of the layout draws of
//! `[randomize]` and of the twin's streams), so run N of a batch is reproduced by
//! `helinav simulate --randomize --faults random --seed N`.
//!
//! Each frame fault is present with probability ½: `drop_rate` U(0, 0.3), `corrupt_rate`
//! U(0, 0.1), `outlier_rate` U(0, 0.1), `latency_spike_rate` U(0, 0.02) (spikes of 1–5 extra
//! frames lasting 5–30 frames). Then one event fault, uniformly among none, a coil failing
//! open, a coil stuck at U(−1.5, 1.5) A (within the limit), an obstacle on the robot, the goal
//! walled in (navigate mode; none in follow mode) and the camera stopping, at a time
//! U(5 s, ½ `duration_s`), on a coil drawn uniformly from 1–8.

use helinav_core::rig_spec::FaultSpec;
use helinav_core::rig_spec::faults::{AtSpec, CoilFailSpec, CoilStuckSpec, ObstacleOnRobotSpec};
use helinav_scenario::Scenario;
use helinav_scenario::scenario::Mode;
use rand::RngExt;
use rand_pcg::Pcg64;

/// Stream id of the fault draws.
const STREAM: u64 = 0x6661_756c_7473;

/// The `[faults]` drawn for `seed` for scenario `sc`.
pub fn random_faults(sc: &Scenario, seed: u64) -> FaultSpec {
    let mut rng = Pcg64::new(
        seed as u128 ^ ((STREAM as u128) << 64),
        0x5851_f42d_4c95_7f2d_1405_7b7e_f767_814f,
    );
    let mut u = |lo: f64, hi: f64| lo + (hi - lo) * rng.random::<f64>();
    let mut f = FaultSpec::default();
    if u(0.0, 1.0) < 0.5 {
        f.drop_rate = u(0.0, 0.3);
    }
    if u(0.0, 1.0) < 0.5 {
        f.corrupt_rate = u(0.0, 0.1);
    }
    if u(0.0, 1.0) < 0.5 {
        f.outlier_rate = u(0.0, 0.1);
    }
    if u(0.0, 1.0) < 0.5 {
        f.latency_spike_rate = u(0.0, 0.02);
        f.latency_spike_frames = u(1.0, 5.999) as u32;
        f.latency_spike_length = u(5.0, 30.999) as u32;
    }
    let at_s = u(5.0, (0.5 * sc.duration_s).max(5.0));
    let coil = (u(0.0, 7.999) as usize) + 1;
    let limit = sc.actuation.max_current_a.min(1.5);
    let current_a = u(-limit, limit);
    match u(0.0, 5.999) as usize {
        1 => f.coil_fail = Some(CoilFailSpec { coil, at_s }),
        2 if !sc.actuation.failed_coils.contains(&coil) => {
            f.coil_stuck = Some(CoilStuckSpec {
                coil,
                at_s,
                current_a,
            })
        }
        3 => {
            f.obstacle_on_robot = Some(ObstacleOnRobotSpec {
                at_s,
                radius_um: 40.0,
            })
        }
        4 if sc.mode == Mode::Navigate => f.goal_unreachable = Some(AtSpec { at_s }),
        5 => f.camera_stop = Some(AtSpec { at_s }),
        _ => {}
    }
    f
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_are_valid_seeded_and_cover_every_fault() {
        let mut sc = Scenario {
            mode: Mode::Navigate,
            ..Scenario::default()
        };
        sc.duration_s = 160.0;
        let mut seen = [0usize; 9];
        for seed in 1..=300 {
            let f = random_faults(&sc, seed);
            assert_eq!(f, random_faults(&sc, seed), "seed {seed} not repeatable");
            f.validate(sc.actuation.max_current_a, helinav_actuation::COIL_COUNT)
                .unwrap_or_else(|e| panic!("seed {seed}: {e}"));
            let flags = [
                f.drop_rate > 0.0,
                f.corrupt_rate > 0.0,
                f.outlier_rate > 0.0,
                f.latency_spike_rate > 0.0,
                f.coil_fail.is_some(),
                f.coil_stuck.is_some(),
                f.obstacle_on_robot.is_some(),
                f.goal_unreachable.is_some(),
                f.camera_stop.is_some(),
            ];
            for (k, &b) in flags.iter().enumerate() {
                seen[k] += b as usize;
            }
            let events = flags[4..].iter().filter(|&&b| b).count();
            assert!(events <= 1, "seed {seed}: {events} event faults");
        }
        // ½ of 300 for each frame fault, 1/6 of 300 for each event (binomial, ±5 σ).
        for (k, &n) in seen.iter().enumerate() {
            let (p, lo): (f64, f64) = if k < 4 {
                (0.5, 150.0)
            } else {
                (1.0 / 6.0, 50.0)
            };
            let sd = (300.0 * p * (1.0 - p)).sqrt();
            assert!((n as f64 - lo).abs() < 5.0 * sd, "fault {k}: {n} of 300");
        }
    }
}
