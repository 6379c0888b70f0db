//! Cost of the local replanner per call (docs/design.md §3.4: it runs every camera frame, 33 ms):
//! a 3 s look-ahead at dt = 1/30 s against a static query backed by the map's distance field
//! (4 µm cells, the away vector by central differences), as the supervisor would call it.
//!
//! Run: `cargo bench -p helinav-planning --bench iapf`.

use criterion::Criterion;
use helinav_core::Shape;
use helinav_planning::iapf::{
    IapfParams, LocalOutcome, LocalPlanner, LocalPlannerKind, Nearest, rollout,
};
use helinav_planning::{DistanceField, rasterize_shapes};
use std::hint::black_box;
use std::time::Duration;

fn main() {
    let shapes = [
        Shape::Rect {
            min: [880.0, 360.0],
            max: [920.0, 960.0],
        },
        Shape::Circle {
            center: [1300.0, 400.0],
            radius: 100.0,
        },
    ];
    let grid = rasterize_shapes(1761.0, 1321.0, 4.0, &shapes).expect("grid");
    let field = DistanceField::compute(&grid);
    let h = field.cell_um;
    let field_nearest = |q: [f64; 2]| -> Option<Nearest> {
        let d = field.distance_at_world_um(q)?;
        let gx = field.distance_at_world_um([q[0] + h, q[1]])?
            - field.distance_at_world_um([q[0] - h, q[1]])?;
        let gy = field.distance_at_world_um([q[0], q[1] + h])?
            - field.distance_at_world_um([q[0], q[1] - h])?;
        let n = gx.hypot(gy);
        let away = if n > 0.0 {
            [gx / n, gy / n]
        } else {
            [0.0, 0.0]
        };
        Some(Nearest {
            distance_um: d,
            away,
        })
    };
    let query = |q: [f64; 2]| field_nearest(q).into_iter().collect::<Vec<_>>();
    let params = IapfParams {
        clearance_offset_um: 45.0,
        ..IapfParams::default()
    };
    let target = [1400.0, 660.0];
    let mut c = Criterion::default()
        .sample_size(20)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .configure_from_args();
    let mut group = c.benchmark_group("iapf/3s-horizon");
    for kind in LocalPlannerKind::ALL {
        group.bench_function(format!("rollout/{kind}/approach"), |b| {
            b.iter(|| {
                rollout(
                    &params,
                    kind,
                    black_box([600.0, 660.0]),
                    [0.0, 0.0],
                    0.0,
                    target,
                    &query,
                    &[],
                    params.horizon_s,
                )
                .unwrap()
                .path
                .len()
            })
        });
    }
    // The per-frame call at the wall's local minimum (engaged after a few frames).
    let mut planner = LocalPlanner::new(params).expect("params");
    let mut t = 0.0;
    group.bench_function("plan/iapf/at-minimum", |b| {
        b.iter(|| {
            t += params.step_s;
            let plan = planner
                .plan(
                    black_box([815.0, 660.0]),
                    [0.0, 0.0],
                    t,
                    target,
                    &query,
                    &[],
                )
                .unwrap();
            // The parked robot eventually uses up its attempts: start a new emergency.
            if matches!(plan.outcome, LocalOutcome::Stuck { .. }) {
                planner.reset();
            }
            plan.path.len()
        })
    });
    group.finish();
    c.final_summary();
}
