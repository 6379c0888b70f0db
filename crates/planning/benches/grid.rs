//! Grid planner benchmark on the large Moving AI maps (docs/design.md §3.2): our A*, JPS and
//! block-based JPS against two peers on the same queries in the same run:
//! `pathfinding::directed::astar::astar` (same rules: 8-connected, √2 diagonals, no corner
//! cutting) and `grid_pathfinding`'s JPS (which allows corner cutting and costs moves 70/99, so
//! it solves an easier problem: its optimality count against the Moving AI optimum is printed).
//!
//! Part 1 prints a table of total times per map and the ratios between planners. Part 2 runs
//! criterion groups on a small fixed query set per map.
//!
//! Environment: `HELINAV_BENCH_MAPS` (comma-separated map names; default the large game,
//! street, room and maze maps), `HELINAV_BENCH_QUERIES` (queries per map, an even sample of the
//! scenario file; default 400, `0` = all), `HELINAV_BENCH_CRITERION=0` to skip part 2.
//!
//! Run: `cargo bench -p helinav-planning --bench grid` (data: `HELINAV_MOVINGAI_DIR`, default
//! `../shared/data/movingai`).

use criterion::Criterion;
use grid_pathfinding::PathingGrid;
use grid_util::grid::ValueGrid;
use grid_util::point::Point;
use helinav_core::grid8::NEIGHBOURS_8;
use helinav_planning::{
    OccupancyGrid, Scenario, SearchContext, read_movingai_map, read_movingai_scen,
};
use pathfinding::num_traits::Zero;
use std::hint::black_box;
use std::ops::Add;
use std::path::PathBuf;
use std::time::{Duration, Instant};

const DEFAULT_MAPS: &[&str] = &[
    "Cauldron",
    "TheFrozenSea",
    "Berlin_0_1024",
    "orz900d",
    "8room_000",
    "32room_000",
    "64room_000",
    "maze512-8-0",
    "maze512-32-0",
];

/// The Moving AI directory (`HELINAV_MOVINGAI_DIR`, default `../shared/data/movingai`);
/// `main` checks that it exists.
fn data_dir() -> PathBuf {
    helinav_planning::benchmark_data::movingai_dir()
}

/// A totally ordered f64 cost for `pathfinding`.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
struct Cost(f64);
impl Eq for Cost {}
impl PartialOrd for Cost {
    fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Cost {
    fn cmp(&self, o: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&o.0)
    }
}
impl Add for Cost {
    type Output = Cost;
    fn add(self, o: Cost) -> Cost {
        Cost(self.0 + o.0)
    }
}
impl Zero for Cost {
    fn zero() -> Self {
        Cost(0.0)
    }
    fn is_zero(&self) -> bool {
        self.0 == 0.0
    }
}

fn octile(a: (u32, u32), b: (u32, u32)) -> f64 {
    helinav_planning::octile(a, b)
}

/// `pathfinding`'s A* under the Moving AI rules.
fn peer_astar(grid: &OccupancyGrid, s: (u32, u32), g: (u32, u32)) -> Option<f64> {
    let free = |c: i64, r: i64| !grid.is_blocked_i(c, r);
    pathfinding::directed::astar::astar(
        &s,
        |&(c, r)| {
            let (c, r) = (c as i64, r as i64);
            let mut out: Vec<((u32, u32), Cost)> = Vec::with_capacity(8);
            for (dx, dy, diagonal) in NEIGHBOURS_8 {
                let (nc, nr) = (c + dx, r + dy);
                if !free(nc, nr) {
                    continue;
                }
                if diagonal {
                    if !free(c + dx, r) || !free(c, r + dy) {
                        continue;
                    }
                    out.push(((nc as u32, nr as u32), Cost(std::f64::consts::SQRT_2)));
                } else {
                    out.push(((nc as u32, nr as u32), Cost(1.0)));
                }
            }
            out
        },
        |&p| Cost(octile(p, g)),
        |&p| p == g,
    )
    .map(|(_, c)| c.0)
}

fn peer_grid(grid: &OccupancyGrid) -> PathingGrid {
    let mut pg = PathingGrid::new(grid.width as usize, grid.height as usize, false);
    for (c, r) in grid.blocked_cells() {
        pg.set(c as i32, r as i32, true);
    }
    pg.generate_components();
    pg
}

/// `grid_pathfinding`'s JPS; returns the cost of its path in our units (1, √2).
fn peer_jps(pg: &PathingGrid, s: (u32, u32), g: (u32, u32)) -> Option<f64> {
    let path = pg.get_path_single_goal(
        Point::new(s.0 as i32, s.1 as i32),
        Point::new(g.0 as i32, g.1 as i32),
        false,
    )?;
    let mut cost = 0.0;
    for w in path.windows(2) {
        let d = ((w[1].x - w[0].x).abs(), (w[1].y - w[0].y).abs());
        cost += if d.0 == 1 && d.1 == 1 {
            std::f64::consts::SQRT_2
        } else {
            1.0
        };
    }
    Some(cost)
}

#[derive(Default, Clone, Copy)]
struct Tally {
    time: Duration,
    optimal: usize,
    expanded: usize,
    solved: usize,
}

fn sample(scen: &[Scenario], n: usize) -> Vec<Scenario> {
    if n == 0 || n >= scen.len() {
        return scen.to_vec();
    }
    let step = scen.len() as f64 / n as f64;
    (0..n)
        .map(|k| scen[(k as f64 * step) as usize].clone())
        .collect()
}

const NAMES: [&str; 5] = [
    "astar",
    "jps",
    "jps-block",
    "pathfinding::astar",
    "grid_pathfinding",
];

fn table(maps: &[String], queries: usize) {
    println!(
        "\n{:<14} {:>6}  {:<20} {:>11} {:>10} {:>12} {:>9}",
        "map", "n", "planner", "total ms", "µs/query", "expanded", "optimal"
    );
    let mut grand = [Duration::ZERO; 5];
    for name in maps {
        let dir = data_dir();
        let grid = read_movingai_map(dir.join(format!("{name}.map")), 1.0).expect("map");
        let scen = sample(
            &read_movingai_scen(dir.join(format!("{name}.map.scen"))).expect("scen"),
            queries,
        );
        let pg = peer_grid(&grid);
        let mut ctx = SearchContext::new();
        let mut t = [Tally::default(); 5];
        for s in &scen {
            for (k, tally) in t.iter_mut().enumerate() {
                let t0 = Instant::now();
                let (cost, expanded) = match k {
                    0 => ctx
                        .astar(&grid, s.start, s.goal)
                        .ok()
                        .map(|p| (p.cost, p.expanded))
                        .unzip(),
                    1 => ctx
                        .jps(&grid, s.start, s.goal)
                        .ok()
                        .map(|p| (p.cost, p.expanded))
                        .unzip(),
                    2 => ctx
                        .jps_block(&grid, s.start, s.goal)
                        .ok()
                        .map(|p| (p.cost, p.expanded))
                        .unzip(),
                    3 => (peer_astar(&grid, s.start, s.goal), None),
                    _ => (peer_jps(&pg, s.start, s.goal), None),
                };
                tally.time += t0.elapsed();
                black_box(cost);
                if let Some(c) = cost {
                    tally.solved += 1;
                    if s.is_optimal(c) {
                        tally.optimal += 1;
                    }
                }
                tally.expanded += expanded.unwrap_or(0);
            }
        }
        for (k, tally) in t.iter().enumerate() {
            grand[k] += tally.time;
            println!(
                "{:<14} {:>6}  {:<20} {:>11.1} {:>10.1} {:>12} {:>5}/{}",
                name,
                scen.len(),
                NAMES[k],
                tally.time.as_secs_f64() * 1e3,
                tally.time.as_secs_f64() * 1e6 / scen.len() as f64,
                if k < 3 {
                    tally.expanded.to_string()
                } else {
                    "-".into()
                },
                tally.optimal,
                scen.len()
            );
        }
        let r = |a: usize, b: usize| t[a].time.as_secs_f64() / t[b].time.as_secs_f64();
        println!(
            "{:<14} ratios: astar/jps {:.1}×  astar/jps-block {:.1}×  grid_pathfinding/jps-block {:.1}×  pathfinding::astar/jps-block {:.1}×",
            name,
            r(0, 1),
            r(0, 2),
            r(4, 2),
            r(3, 2)
        );
    }
    let rg = |a: usize, b: usize| grand[a].as_secs_f64() / grand[b].as_secs_f64();
    println!(
        "TOTAL ({} maps): astar {:.0} ms, jps {:.0} ms, jps-block {:.0} ms, pathfinding::astar {:.0} ms, grid_pathfinding {:.0} ms",
        maps.len(),
        grand[0].as_secs_f64() * 1e3,
        grand[1].as_secs_f64() * 1e3,
        grand[2].as_secs_f64() * 1e3,
        grand[3].as_secs_f64() * 1e3,
        grand[4].as_secs_f64() * 1e3
    );
    println!(
        "TOTAL ratios: astar/jps {:.1}×  astar/jps-block {:.1}×  grid_pathfinding/jps-block {:.1}×  pathfinding::astar/jps-block {:.1}×",
        rg(0, 1),
        rg(0, 2),
        rg(4, 2),
        rg(3, 2)
    );
}

fn criterion_groups(maps: &[String]) {
    let mut c = Criterion::default()
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .configure_from_args();
    for name in maps {
        let dir = data_dir();
        let grid = read_movingai_map(dir.join(format!("{name}.map")), 1.0).expect("map");
        let scen = sample(
            &read_movingai_scen(dir.join(format!("{name}.map.scen"))).expect("scen"),
            5,
        );
        let pg = peer_grid(&grid);
        let mut group = c.benchmark_group(format!("grid/{name}/5-queries"));
        let mut ctx = SearchContext::new();
        group.bench_function("astar", |b| {
            b.iter(|| {
                scen.iter()
                    .map(|s| ctx.astar(&grid, s.start, s.goal).unwrap().cost)
                    .sum::<f64>()
            })
        });
        group.bench_function("jps", |b| {
            b.iter(|| {
                scen.iter()
                    .map(|s| ctx.jps(&grid, s.start, s.goal).unwrap().cost)
                    .sum::<f64>()
            })
        });
        group.bench_function("jps-block", |b| {
            b.iter(|| {
                scen.iter()
                    .map(|s| ctx.jps_block(&grid, s.start, s.goal).unwrap().cost)
                    .sum::<f64>()
            })
        });
        group.bench_function("pathfinding::astar", |b| {
            b.iter(|| {
                scen.iter()
                    .map(|s| peer_astar(&grid, s.start, s.goal).unwrap())
                    .sum::<f64>()
            })
        });
        group.bench_function("grid_pathfinding", |b| {
            b.iter(|| {
                scen.iter()
                    .map(|s| peer_jps(&pg, s.start, s.goal).unwrap())
                    .sum::<f64>()
            })
        });
        group.finish();
    }
    c.final_summary();
}

fn main() {
    if helinav_planning::benchmark_data::movingai_dir_or_skip("the grid bench").is_none() {
        return;
    }
    let maps: Vec<String> = std::env::var("HELINAV_BENCH_MAPS")
        .map(|v| {
            v.split(',')
                .map(|s| s.trim().to_string())
                .filter(|s| !s.is_empty())
                .collect()
        })
        .unwrap_or_else(|_| DEFAULT_MAPS.iter().map(|s| s.to_string()).collect());
    let queries = std::env::var("HELINAV_BENCH_QUERIES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(400);
    table(&maps, queries);
    if std::env::var("HELINAV_BENCH_CRITERION").as_deref() != Ok("0") {
        criterion_groups(&maps);
    }
}
