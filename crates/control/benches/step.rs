//! One controller step (projection, errors, guidance, ESO, frequency mapping), on a short and a
//! 100× longer sine path: the cost must not grow with the path's length (O(1) per frame).

use criterion::{Criterion, criterion_group, criterion_main};
use helinav_control::{
    ControllerKind, ControllerParams, Observation, PathProgress, ReferencePath, make_controller,
};
use helinav_core::robot::RobotParams;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let robot = RobotParams::default();
    let short = ReferencePath::sine([0.0, 0.0], [1400.0, 0.0], 150.0, 2.0).unwrap();
    let long = ReferencePath::sine([0.0, 0.0], [140_000.0, 0.0], 150.0, 200.0).unwrap();
    for (label, path) in [("short", &short), ("long", &long)] {
        for kind in [ControllerKind::PlosPidEso, ControllerKind::Pid] {
            let params = ControllerParams {
                kind,
                ..Default::default()
            };
            let mut ctl = make_controller(&params, &robot, 10.0).unwrap();
            let mut prog = PathProgress::new(path.clone());
            // March along the path at 20 µm/s, 5 µm to its left.
            let mut k = 0u64;
            let mut s = 0.0;
            c.bench_function(
                &format!("step {kind} {label} ({} segments)", path.segment_count()),
                |b| {
                    b.iter(|| {
                        s += 20.0 / 30.0;
                        if s > path.length_um() - 100.0 {
                            s = 0.0;
                            prog.reset();
                            ctl.reset();
                        }
                        let p = path.point_at(s);
                        let obs = Observation {
                            t_s: k as f64 / 30.0,
                            position_um: [p[0], p[1] + 5.0],
                            heading_rad: None,
                        };
                        k += 1;
                        black_box(ctl.step(&mut prog, black_box(&obs), 1.0 / 30.0))
                    })
                },
            );
        }
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
