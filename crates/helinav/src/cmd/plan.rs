//! `helinav plan` (docs/design.md §5): plan a path and a trajectory on a map.
//!
//! One function per stage: `parse_args` → `load_grid` → `trajectory_planner` → `plan` →
//! `output` → `draw`. `plan` is helinav-trajectory's whole pipeline
//! ([`TrajectoryPlanner::plan_stages`]: the endpoints checked, the grid search on the inflated
//! map, safe corridors, the minimum-jerk QP of eqs. 4–8, dense verification against the true
//! map); `output` turns its stages into the JSON document, and `draw` plots map, inflation,
//! corridors, path and trajectory (like the paper's Fig. 3).

use crate::error::CliError;
use helinav_planning::{
    DEFAULT_INFLATION_UM, GridError, OccupancyGrid, PlanError, PlannerKind, block_border,
    read_image_map, read_movingai_map,
};
use helinav_trajectory::{
    CorridorMode, GlobalSearch, Inflation, Limits, PlanStages, QpSolver, TrajectoryError,
    TrajectoryPlanner, TrajectorySettings,
};
use serde::Serialize;
use std::path::{Path, PathBuf};

/// Arguments of `helinav plan`.
#[derive(clap::Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// Map file: Moving AI `.map`, or a grayscale `.png` / `.pgm` (dark = obstacle).
    #[arg(long)]
    pub map: PathBuf,
    /// Size of one map cell or pixel, µm.
    #[arg(long, default_value_t = 1.0)]
    pub cell_um: f64,
    /// Start position `X,Y` in world µm (x right, y up, origin at the lower-left corner).
    #[arg(long, allow_hyphen_values = true)]
    pub start: String,
    /// Goal position `X,Y` in world µm.
    #[arg(long, allow_hyphen_values = true)]
    pub goal: String,
    /// Global planner: `jps-block` (block-based JPS, default), `jps` or `astar`. All are optimal.
    #[arg(long, default_value = "jps-block")]
    pub planner: String,
    /// Inflation radius, µm (default: half the 75 µm robot length plus 7.5 µm).
    #[arg(long, default_value_t = DEFAULT_INFLATION_UM, allow_hyphen_values = true)]
    pub inflate_um: f64,
    /// Image maps: pixels darker than this gray level (0–255) are obstacles.
    #[arg(long, default_value_t = 128)]
    pub threshold: u8,
    /// Write `plan.png` and `plan.svg` into this directory.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print one JSON document on stdout (docs/design.md §5).
    #[arg(long)]
    pub json: bool,
    /// Corridor boxes: `maximal` (grown until blocked, default) or `paper` (eq. 4).
    #[arg(long, default_value = "maximal")]
    pub corridor: String,
    /// QP solver: `banded` (helinav's banded interior-point method, default; Clarabel takes
    /// over any QP it reaches no verdict on) or `clarabel` (Clarabel alone).
    #[arg(long, default_value = "banded")]
    pub qp_solver: String,
    /// Weight λ of eq. 8's guidance term, s⁻⁶ (0 = pure minimum jerk, eq. 7).
    #[arg(long, allow_hyphen_values = true)]
    pub lambda: Option<f64>,
    /// Time step of the JSON's `samples`, s.
    #[arg(long, default_value_t = 0.1, allow_hyphen_values = true)]
    pub sample_dt: f64,
}

/// Validated inputs of a plan request.
#[derive(Debug, Clone)]
pub struct PlanRequest {
    /// Map file.
    pub map: PathBuf,
    /// Cell size, µm.
    pub cell_um: f64,
    /// Start, world µm.
    pub start_um: [f64; 2],
    /// Goal, world µm.
    pub goal_um: [f64; 2],
    /// Planner.
    pub planner: PlannerKind,
    /// Inflation radius, µm.
    pub inflate_um: f64,
    /// Image threshold.
    pub threshold: u8,
}

/// One polynomial segment of the trajectory.
#[derive(Debug, Clone, Serialize)]
pub struct SegmentOut {
    /// Segment start time, s.
    pub t0: f64,
    /// Segment end time, s.
    pub t1: f64,
    /// x(t) coefficients, µm, in powers of (t − t0).
    pub coef_x: Vec<f64>,
    /// y(t) coefficients, µm, in powers of (t − t0).
    pub coef_y: Vec<f64>,
}

/// The JSON document of `plan --json` (docs/design.md §5), world µm.
#[derive(Debug, Clone, Serialize)]
pub struct PlanOutput {
    /// Start, interior turning points (cell centres) and goal, µm.
    pub waypoints: Vec<[f64; 2]>,
    /// Safe boxes `[x_min, y_min, x_max, y_max]`, µm, one per segment.
    pub boxes: Vec<[f64; 4]>,
    /// Trajectory segments.
    pub segments: Vec<SegmentOut>,
    /// Samples `[t, x, y, vx, vy, ax, ay]` every `--sample-dt` s.
    pub samples: Vec<[f64; 7]>,
    /// The kinematic limits the trajectory obeys (docs/physics.md; the default robot at the
    /// default field: 25 µm/s, 25 µm/s²).
    pub limits: Limits,
}

/// Runs `helinav plan`.
pub fn run(args: Args) -> Result<(), CliError> {
    let req = parse_args(&args)?;
    let stage = args
        .out
        .as_deref()
        .map(crate::report::OutputDir::prepare)
        .transpose()?;
    let grid = load_grid(&req)?;
    let planner = trajectory_planner(&grid, &req, &args)?;
    let stages = plan(&planner, &req)?;
    let (planned, path, inflated) = (
        &stages.planned,
        &stages.global.grid_path,
        planner.inflated(),
    );
    let n_samples = planned.duration() / args.sample_dt;
    if n_samples > MAX_SAMPLES as f64 {
        return Err(CliError::bad(format!(
            "--sample-dt {} s gives {n_samples:.0} samples of the {:.1} s trajectory, more than \
             the limit of {MAX_SAMPLES}",
            args.sample_dt,
            planned.duration()
        )));
    }
    let out = output(&stages, args.sample_dt);
    if let Some(stage) = stage {
        draw(stage.path(), &grid, inflated, &out, &req)?;
        stage.commit()?;
    }
    if args.json {
        outln!(
            "{}",
            serde_json::to_string(&out).map_err(|e| CliError::failed(format!("JSON: {e}")))?
        );
    } else {
        outln!(
            "{}: {} planner, {} × {} cells of {} µm, inflation {} µm",
            req.map.display(),
            req.planner,
            grid.width,
            grid.height,
            req.cell_um,
            req.inflate_um
        );
        outln!(
            "path: {:.1} µm ({:.3} cells), {} waypoints, {} nodes expanded",
            path.length_um(inflated),
            path.cost,
            out.waypoints.len(),
            path.expanded
        );
        for w in &out.waypoints {
            outln!("  {:.1}, {:.1}", w[0], w[1]);
        }
        let rep = &planned.report;
        outln!(
            "trajectory: {} segments (degree {}), {:.1} s, {:.1} µm; max speed {:.2} µm/s, \
             max accel {:.2} µm/s², min clearance {:.2} µm (≥ {:.2} required); \
             verified at {} samples; {} QP solves, {} refinements, {} time lengthenings",
            planned.boxes.len(),
            planned.segments()[0].coef_x.len() - 1,
            planned.duration(),
            planned.trajectory.length_um(),
            rep.verification.max_speed_um_s,
            rep.verification.max_accel_um_s2,
            rep.verification.min_clearance_um,
            planned.required_clearance_um,
            rep.verification.samples,
            rep.solves,
            rep.refinements,
            rep.time_retries
        );
        if let Some(dir) = &args.out {
            outln!("wrote {0}/plan.png and {0}/plan.svg", dir.display());
        }
    }
    Ok(())
}

/// Parses `X,Y` (µm): two finite numbers.
pub fn parse_point(key: &str, s: &str) -> Result<[f64; 2], CliError> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != 2 {
        return Err(CliError::bad(format!(
            "--{key}: expected X,Y in µm, got `{s}`"
        )));
    }
    let mut p = [0.0; 2];
    for (i, t) in parts.iter().enumerate() {
        let v: f64 = t.parse().map_err(|_| {
            CliError::bad(format!(
                "--{key}: `{t}` is not a number (expected X,Y in µm)"
            ))
        })?;
        if !v.is_finite() {
            return Err(CliError::bad(format!("--{key}: `{t}` is not finite")));
        }
        p[i] = v;
    }
    Ok(p)
}

/// Stage 1: validate the arguments.
pub fn parse_args(args: &Args) -> Result<PlanRequest, CliError> {
    let [lo, hi] = helinav_planning::grid::CELL_UM_RANGE;
    if !(lo..=hi).contains(&args.cell_um) {
        return Err(CliError::bad(format!(
            "--cell-um must be {lo} to {hi} µm, got {}",
            args.cell_um
        )));
    }
    let half_width = robot_half_width_um();
    if !(args.inflate_um.is_finite() && args.inflate_um >= half_width) {
        return Err(CliError::bad(format!(
            "--inflate-um must be a finite number ≥ {half_width} µm (half the {} µm robot \
             width: with less, the robot's body would touch the obstacles wherever the \
             trajectory keeps only the inflation radius from them), got {}",
            2.0 * half_width,
            args.inflate_um
        )));
    }
    if args.cell_um * MAX_INFLATION_CELLS < args.inflate_um {
        return Err(CliError::bad(format!(
            "--inflate-um {} is more than {MAX_INFLATION_CELLS} cells of --cell-um {} \
             (the inflation stencil would not fit in memory)",
            args.inflate_um, args.cell_um
        )));
    }
    let planner: PlannerKind = args
        .planner
        .parse()
        .map_err(|e: String| CliError::bad(format!("--planner: {e}")))?;
    Ok(PlanRequest {
        map: args.map.clone(),
        cell_um: args.cell_um,
        start_um: parse_point("start", &args.start)?,
        goal_um: parse_point("goal", &args.goal)?,
        planner,
        inflate_um: args.inflate_um,
        threshold: args.threshold,
    })
}

/// Most trajectory samples `plan --json` writes (`--sample-dt` is checked against it).
pub const MAX_SAMPLES: usize = 1_000_000;

/// Largest inflation radius `plan` accepts, in cells: the stencil is (2·r + 1)² cells.
pub const MAX_INFLATION_CELLS: f64 = 1024.0;

/// Half the default robot's width, µm (docs/physics.md: 31 µm wide): the least clearance from
/// the true obstacles at which the body cannot touch them, so the least `--inflate-um` and the
/// least clearance the trajectory's verification accepts.
pub fn robot_half_width_um() -> f64 {
    helinav_core::robot::RobotParams::default().width_um / 2.0
}

fn grid_error(e: GridError) -> CliError {
    CliError::bad(e)
}

/// Stage 2: read the map (`.map` → Moving AI; `.png`/`.pgm` → image) and block its border
/// ring: the map's edge is a wall ([`helinav_planning::wall`]; the robot's body must stay on
/// the map, as in a dish), so no path or corridor comes within the inflation of it. (The pure
/// grid search of `gridbench` reads the map as given.)
pub fn load_grid(req: &PlanRequest) -> Result<OccupancyGrid, CliError> {
    let ext = req
        .map
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default();
    let mut grid = match ext.as_str() {
        "map" => read_movingai_map(&req.map, req.cell_um).map_err(grid_error),
        "png" | "pgm" => read_image_map(&req.map, req.threshold, req.cell_um).map_err(grid_error),
        _ => Err(CliError::bad(format!(
            "{}: unknown map format (expected .map, .png or .pgm)",
            req.map.display()
        ))),
    }?;
    block_border(&mut grid);
    Ok(grid)
}

/// Stage 3: the trajectory planner of the map. The obstacles are inflated by `--inflate-um`
/// exactly ([`Inflation::CellSquares`]: every cell whose centre lies within the radius of a
/// blocked cell's *square* is blocked), so a path through free cell centres keeps the full
/// radius from the true obstacle geometry, which the trajectory stage then verifies in
/// continuous coordinates with the inflation less its tolerance, never less than the robot's
/// half-width. The `--planner` search, `--corridor`, `--qp-solver` and `--lambda`. Exit 2 on
/// a bad `--sample-dt`, `--corridor`, `--qp-solver` or `--lambda`.
pub fn trajectory_planner(
    grid: &OccupancyGrid,
    req: &PlanRequest,
    args: &Args,
) -> Result<TrajectoryPlanner, CliError> {
    if !(args.sample_dt.is_finite() && args.sample_dt > 0.0) {
        return Err(CliError::bad(format!(
            "--sample-dt must be a positive finite number of seconds, got {}",
            args.sample_dt
        )));
    }
    let mut settings = TrajectorySettings {
        inflation_radius_um: req.inflate_um,
        global_search: GlobalSearch {
            inflation: Inflation::CellSquares,
            planner: req.planner,
        },
        ..Default::default()
    };
    // Verification demands inflation − tolerance, never less than the robot's half-width.
    settings.clearance_tolerance_um = settings
        .clearance_tolerance_um
        .min(req.inflate_um - robot_half_width_um())
        .max(0.0);
    settings.corridor = match args.corridor.as_str() {
        "maximal" => CorridorMode::Maximal,
        "paper" => CorridorMode::Paper,
        other => {
            return Err(CliError::bad(format!(
                "--corridor: expected `maximal` or `paper`, got `{other}`"
            )));
        }
    };
    settings.qp_solver = match args.qp_solver.as_str() {
        "banded" => QpSolver::Banded,
        "clarabel" => QpSolver::Clarabel,
        other => {
            return Err(CliError::bad(format!(
                "--qp-solver: expected `banded` or `clarabel`, got `{other}`"
            )));
        }
    };
    if let Some(l) = args.lambda {
        settings.lambda = l;
    }
    TrajectoryPlanner::new(grid, &[], settings).map_err(|e| match e {
        TrajectoryError::BadSetting { key: "lambda", why } => {
            CliError::bad(format!("--lambda: {why}"))
        }
        e => CliError::bad(e),
    })
}

/// Stage 4: the plan from `--start` to `--goal` ([`TrajectoryPlanner::plan_stages`]). Exit 2
/// naming which when off the map, in an obstacle or within the inflation radius of one, or
/// when the inputs are unusable (start/goal too close to an obstacle); exit 1 "no path" when
/// the goal cannot be reached on the inflated map, or when no verified trajectory exists.
pub fn plan(planner: &TrajectoryPlanner, req: &PlanRequest) -> Result<PlanStages, CliError> {
    planner
        .plan_stages(req.start_um, req.goal_um)
        .map_err(|e| plan_error(e, req))
}

/// The CLI's message and exit code for a failed plan.
fn plan_error(e: TrajectoryError, req: &PlanRequest) -> CliError {
    match e {
        TrajectoryError::OutsideMap {
            what,
            point: p,
            width_um,
            height_um,
        } => CliError::bad(format!(
            "--{what} ({}, {}) µm is outside the map {} (0..{width_um} × 0..{height_um} µm at \
             --cell-um {})",
            p[0],
            p[1],
            req.map.display(),
            req.cell_um
        )),
        TrajectoryError::InObstacle {
            what,
            point: p,
            cell,
        } => CliError::bad(format!(
            "--{what} ({}, {}) µm is inside an obstacle (cell {}, {} of {})",
            p[0],
            p[1],
            cell.0,
            cell.1,
            req.map.display()
        )),
        TrajectoryError::WithinInflation {
            what,
            point: p,
            radius_um,
        } => CliError::bad(format!(
            "--{what} ({}, {}) µm is within the inflation radius ({radius_um} µm) of an obstacle",
            p[0], p[1]
        )),
        TrajectoryError::Global(PlanError::NoPath { .. }) => CliError::failed(format!(
            "no path from ({}, {}) µm to ({}, {}) µm on the inflated map {}",
            req.start_um[0],
            req.start_um[1],
            req.goal_um[0],
            req.goal_um[1],
            req.map.display()
        )),
        TrajectoryError::Global(e) => CliError::bad(e),
        TrajectoryError::TooClose { .. }
        | TrajectoryError::BadInput(_)
        | TrajectoryError::BadSetting { .. } => {
            CliError::bad(format!("{}: {e}", req.map.display()))
        }
        e => CliError::failed(format!(
            "{}: no verified trajectory: {e}",
            req.map.display()
        )),
    }
}

/// Stage 5: the JSON document: the waypoints (the exact start, the interior turning points as
/// cell centres, the exact goal), the boxes, the segments (coefficients in ascending powers of
/// t − t0, µm/sʲ), samples every `dt` s and the limits.
pub fn output(stages: &PlanStages, dt: f64) -> PlanOutput {
    let planned = &stages.planned;
    PlanOutput {
        waypoints: stages.global.waypoints_um.clone(),
        boxes: planned.boxes.iter().map(|b| b.to_array()).collect(),
        segments: planned
            .segments()
            .iter()
            .map(|s| SegmentOut {
                t0: s.t0,
                t1: s.t1,
                coef_x: s.coef_x.clone(),
                coef_y: s.coef_y.clone(),
            })
            .collect(),
        samples: planned.samples(dt),
        limits: planned.limits,
    }
}

/// Axis-aligned rectangles (in cells: c0, r0, c1, r1 inclusive) covering the cells where `pred`
/// holds: horizontal runs merged with identical runs of the rows below.
fn cell_rects(w: u32, h: u32, pred: impl Fn(u32, u32) -> bool) -> Vec<(u32, u32, u32, u32)> {
    let mut open: std::collections::HashMap<(u32, u32), u32> = std::collections::HashMap::new();
    let mut out = Vec::new();
    for r in 0..=h {
        let mut runs = Vec::new();
        if r < h {
            let mut c = 0;
            while c < w {
                if pred(c, r) {
                    let c0 = c;
                    while c < w && pred(c, r) {
                        c += 1;
                    }
                    runs.push((c0, c - 1));
                } else {
                    c += 1;
                }
            }
        }
        let mut next = std::collections::HashMap::new();
        for run in &runs {
            let r0 = open.remove(run).unwrap_or(r);
            next.insert(*run, r0);
        }
        for ((c0, c1), r0) in open.drain() {
            out.push((c0, r0, c1, r - 1));
        }
        open = next;
    }
    out
}

/// Draws map, inflated cells, path, start and goal into `plan.png` and `plan.svg`.
fn draw(
    dir: &Path,
    grid: &OccupancyGrid,
    inflated: &OccupancyGrid,
    out: &PlanOutput,
    req: &PlanRequest,
) -> Result<(), CliError> {
    use plotters::prelude::*;
    crate::plot::init_fonts();
    std::fs::create_dir_all(dir)
        .map_err(|e| CliError::failed(format!("{}: cannot create: {e}", dir.display())))?;
    let (wu, hu) = (grid.width_um(), grid.height_um());
    let pw = 1000u32;
    let ph = ((pw as f64 - 90.0) * hu / wu + 110.0).clamp(200.0, 2400.0) as u32;
    let obstacle = cell_rects(grid.width, grid.height, |c, r| grid.is_blocked(c, r));
    let margin = cell_rects(grid.width, grid.height, |c, r| {
        inflated.is_blocked(c, r) && !grid.is_blocked(c, r)
    });
    let rect_um = |&(c0, r0, c1, r1): &(u32, u32, u32, u32)| {
        let a = grid.cell_bounds_world(c0, r1);
        let b = grid.cell_bounds_world(c1, r0);
        [(a[0], a[1]), (b[2], b[3])]
    };
    let title = format!(
        "{} — {} path {:.0} µm, inflation {} µm",
        req.map
            .file_name()
            .and_then(|s| s.to_str())
            .unwrap_or("map"),
        req.planner,
        path_length(&out.waypoints),
        req.inflate_um
    );
    macro_rules! render {
        ($root:expr) => {{
            let root = $root;
            root.fill(&WHITE).map_err(plot_err)?;
            let mut chart = ChartBuilder::on(&root)
                .caption(&title, ("sans-serif", 18))
                .margin(10)
                .x_label_area_size(40)
                .y_label_area_size(50)
                .build_cartesian_2d(0.0..wu, 0.0..hu)
                .map_err(plot_err)?;
            chart
                .configure_mesh()
                .disable_mesh()
                .x_desc("x (µm)")
                .y_desc("y (µm)")
                .draw()
                .map_err(plot_err)?;
            let margin_color = RGBColor(255, 200, 170);
            chart
                .draw_series(
                    margin
                        .iter()
                        .map(|r| Rectangle::new(rect_um(r), margin_color.filled())),
                )
                .map_err(plot_err)?
                .label("inflation margin")
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 5), (x + 10, y + 5)], margin_color.filled())
                });
            chart
                .draw_series(
                    obstacle
                        .iter()
                        .map(|r| Rectangle::new(rect_um(r), BLACK.filled())),
                )
                .map_err(plot_err)?
                .label("obstacle")
                .legend(|(x, y)| Rectangle::new([(x, y - 5), (x + 10, y + 5)], BLACK.filled()));
            // Corridors (Fig. 3's gray boxes) and the optimised trajectory.
            let box_fill = RGBColor(150, 150, 150).mix(0.18);
            let box_edge = RGBColor(90, 90, 90);
            chart
                .draw_series(
                    out.boxes
                        .iter()
                        .map(|b| Rectangle::new([(b[0], b[1]), (b[2], b[3])], box_fill.filled())),
                )
                .map_err(plot_err)?
                .label("safe corridors")
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 5), (x + 10, y + 5)], box_fill.filled())
                });
            chart
                .draw_series(out.boxes.iter().map(|b| {
                    Rectangle::new([(b[0], b[1]), (b[2], b[3])], box_edge.stroke_width(1))
                }))
                .map_err(plot_err)?;
            let traj: Vec<(f64, f64)> = out.samples.iter().map(|s| (s[1], s[2])).collect();
            let magenta = RGBColor(200, 0, 160);
            chart
                .draw_series(LineSeries::new(traj, magenta.stroke_width(2)))
                .map_err(plot_err)?
                .label("min-jerk trajectory")
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 15, y)], magenta.stroke_width(2))
                });
            let pts: Vec<(f64, f64)> = out.waypoints.iter().map(|p| (p[0], p[1])).collect();
            chart
                .draw_series(LineSeries::new(pts.clone(), BLUE.stroke_width(2)))
                .map_err(plot_err)?
                .label("path (waypoints)")
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 15, y)], BLUE.stroke_width(2)));
            chart
                .draw_series(pts.iter().map(|&p| Circle::new(p, 3, BLUE.filled())))
                .map_err(plot_err)?;
            let s = (req.start_um[0], req.start_um[1]);
            let g = (req.goal_um[0], req.goal_um[1]);
            let green = RGBColor(0, 160, 0);
            chart
                .draw_series(std::iter::once(Circle::new(s, 7, green.filled())))
                .map_err(plot_err)?
                .label("start")
                .legend(move |(x, y)| Circle::new((x + 5, y), 5, green.filled()));
            chart
                .draw_series(std::iter::once(Cross::new(g, 8, RED.stroke_width(3))))
                .map_err(plot_err)?
                .label("goal")
                .legend(|(x, y)| Cross::new((x + 5, y), 5, RED.stroke_width(2)));
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperLeft)
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .label_font(("sans-serif", 13))
                .draw()
                .map_err(plot_err)?;
            root.present().map_err(plot_err)?;
        }};
    }
    let svg_path = dir.join("plan.svg");
    render!(SVGBackend::new(&svg_path, (pw, ph)).into_drawing_area());
    let mut buf = vec![0u8; (pw * ph * 3) as usize];
    render!(BitMapBackend::with_buffer(&mut buf, (pw, ph)).into_drawing_area());
    let img = image::RgbImage::from_raw(pw, ph, buf)
        .ok_or_else(|| CliError::failed("plot buffer has the wrong size"))?;
    let png_path = dir.join("plan.png");
    img.save(&png_path)
        .map_err(|e| CliError::failed(format!("{}: cannot write: {e}", png_path.display())))?;
    Ok(())
}

fn path_length(w: &[[f64; 2]]) -> f64 {
    w.windows(2)
        .map(|p| ((p[1][0] - p[0][0]).powi(2) + (p[1][1] - p[0][1]).powi(2)).sqrt())
        .sum()
}

fn plot_err(e: impl std::fmt::Display) -> CliError {
    CliError::failed(format!("plot: {e}"))
}
