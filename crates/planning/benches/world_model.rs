//! World-model update cost (docs/design.md §3.10): a pop-up obstacle's local update against
//! the full recomputation (`inflate` of the whole map: its EDT and threshold) in the same run,
//! and the cost of a snapshot (`Clone`).
//!
//! Workspace: a 2048 × 1536-px frame at 0.86 µm/px (1761 × 1321 µm), 5 µm cells (353 × 265),
//! R = 45 µm, 24 static obstacles; distance caps 45 µm (= R) and 120 µm.
//!
//! Part 1 prints mean times and the full/local ratio; part 2 runs criterion groups
//! (`HELINAV_BENCH_CRITERION=0` skips it). Run: `cargo bench -p helinav-planning --bench world_model`.

use criterion::Criterion;
use helinav_core::Shape;
use helinav_planning::{DEFAULT_INFLATION_UM, WorldConfig, WorldModel, inflate};
use std::hint::black_box;
use std::time::Instant;

fn model(cap_um: f64) -> WorldModel {
    let mut m = WorldModel::new(WorldConfig {
        width_um: 2048.0 * 0.86,
        height_um: 1536.0 * 0.86,
        cell_um: 5.0,
        inflation_radius_um: DEFAULT_INFLATION_UM,
        distance_cap_um: cap_um,
    })
    .unwrap();
    // A fixed scatter of static circles and rectangles.
    let mut s = 0x2545_F491_4F6C_DD1Du64;
    let mut next = move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    for id in 0..24 {
        let (x, y) = (next() * 1700.0 + 30.0, next() * 1260.0 + 30.0);
        let shape = if id % 2 == 0 {
            Shape::Circle {
                center: [x, y],
                radius: 20.0 + 60.0 * next(),
            }
        } else {
            Shape::Rect {
                min: [x, y],
                max: [x + 20.0 + 80.0 * next(), y + 20.0 + 80.0 * next()],
            }
        };
        m.add_obstacle(id, &shape).unwrap();
    }
    m
}

/// A 40 µm-radius pop-up obstacle at `x` µm.
fn popup(x: f64) -> Shape {
    Shape::Circle {
        center: [x, 660.0],
        radius: 40.0,
    }
}

fn mean_us(reps: usize, mut f: impl FnMut()) -> f64 {
    f();
    let t = Instant::now();
    for _ in 0..reps {
        f();
    }
    t.elapsed().as_secs_f64() * 1e6 / reps as f64
}

fn main() {
    println!("world model on 353 × 265 cells of 5 µm, R = 45 µm (mean of repeated runs):");
    println!(
        "{:>8} {:>14} {:>16} {:>14} {:>10} {:>10}",
        "cap µm", "add pop-up µs", "move 5 µm µs", "full inflate µs", "full/add", "clone µs"
    );
    for cap in [45.0, 120.0] {
        let mut m = model(cap);
        let add = mean_us(400, || {
            m.add_obstacle(1000, &popup(880.0)).unwrap();
            m.remove_obstacle(1000).unwrap();
        }) / 2.0;
        m.add_obstacle(1000, &popup(880.0)).unwrap();
        let mut x = 880.0;
        let mv = mean_us(400, || {
            x = if x > 1200.0 { 880.0 } else { x + 5.0 };
            m.replace_obstacle(1000, &popup(x)).unwrap();
        });
        let full = mean_us(40, || {
            black_box(inflate(black_box(m.blocked()), DEFAULT_INFLATION_UM));
        });
        let clone = mean_us(200, || {
            black_box(black_box(&m).clone());
        });
        println!(
            "{cap:>8.0} {add:>14.1} {mv:>16.1} {full:>14.1} {:>10.1} {clone:>10.1}",
            full / add
        );
    }
    if std::env::var("HELINAV_BENCH_CRITERION").as_deref() == Ok("0") {
        return;
    }
    let mut c = Criterion::default().configure_from_args();
    let mut g = c.benchmark_group("world_model");
    let mut m = model(120.0);
    g.bench_function("local_add_remove_popup_cap120", |b| {
        b.iter(|| {
            m.add_obstacle(1000, &popup(880.0)).unwrap();
            m.remove_obstacle(1000).unwrap();
        })
    });
    g.bench_function("full_inflate", |b| {
        b.iter(|| black_box(inflate(black_box(m.blocked()), DEFAULT_INFLATION_UM)))
    });
    g.bench_function("clone", |b| b.iter(|| black_box(black_box(&m).clone())));
    g.finish();
    c.final_summary();
}
