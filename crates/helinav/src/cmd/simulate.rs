//! `helinav simulate SCENARIO.toml [--controller KIND] [--seed N] [--out DIR] [--json]`
//! (SPEC.md §5): one scenario through the digital twin.
//!
//! Writes into `--out` (default `runs/NAME/`): `metrics.json`, `log.csv`, `trajectory.png` /
//! `.svg` (the path, the true trajectory, obstacles, a zoomed view of the convergence: the
//! paper's Figs. 8(a, b) and 9(a, b)) and `errors.png` / `.svg` (E_d and E_θ over time with a
//! zoomed steady-state inset: Figs. 8(c, d), 9(c, d)). The output helpers here are shared by
//! `compare` and `demo`.

use crate::error::CliError;
use helinav_control::ControllerKind;
use helinav_core::Shape;
use helinav_supervisor::log::write_csv;
use helinav_supervisor::{RunError, RunOptions, RunResult, Scenario, run_scenario};
use helinav_twin::SensorKind;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// Arguments of `helinav simulate`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The scenario file (TOML, SPEC.md §4).
    pub scenario: PathBuf,
    /// Controller instead of the scenario's `controller.kind` (plos, pid, plos-pid,
    /// plos-pid-eso, ilos).
    #[arg(long)]
    pub controller: Option<String>,
    /// Seed instead of the scenario's.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Sensor and disturbance overrides.
    #[command(flatten)]
    pub flags: RunFlags,
    /// Output folder (default `runs/NAME/`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print the metrics as one JSON document on stdout (nothing else there).
    #[arg(long)]
    pub json: bool,
}

/// Parses `--controller`.
pub fn parse_controller(s: &str) -> Result<ControllerKind, CliError> {
    s.parse::<ControllerKind>()
        .map_err(|e| CliError::bad(format!("--controller: {}", e.message)))
}

/// Parses `--sensor`.
pub fn parse_sensor(s: &str) -> Result<SensorKind, CliError> {
    match s {
        "vision" => Ok(SensorKind::Vision),
        "ideal" => Ok(SensorKind::Ideal),
        other => Err(CliError::bad(format!(
            "--sensor: unknown sensor `{other}`; expected vision or ideal"
        ))),
    }
}

/// The overrides `simulate`, `compare` and `montecarlo` share.
#[derive(clap::Args, Debug, Clone)]
pub struct RunFlags {
    /// Sensor instead of the scenario's `camera.sensor` (vision | ideal).
    #[arg(long)]
    pub sensor: Option<String>,
    /// Disturbance scale instead of the scenario's `disturbance.scale`.
    #[arg(long)]
    pub disturbance_scale: Option<f64>,
}

impl RunFlags {
    /// The run options these flags ask for, with `controller` and `seed`; exit 2 on a bad flag.
    pub fn options(
        &self,
        controller: Option<ControllerKind>,
        seed: Option<u64>,
        keep_log: bool,
    ) -> Result<RunOptions, CliError> {
        if let Some(x) = self.disturbance_scale
            && !(x.is_finite() && x >= 0.0)
        {
            return Err(CliError::bad(format!(
                "--disturbance-scale: must be a finite number ≥ 0, got {x}"
            )));
        }
        Ok(RunOptions {
            controller,
            seed,
            sensor: self.sensor.as_deref().map(parse_sensor).transpose()?,
            disturbance_scale: self.disturbance_scale,
            duration_s: None,
            keep_log,
        })
    }
}

/// Loads a scenario file (exit 2 on any problem, naming file, line and key).
pub fn load(path: &Path) -> Result<Scenario, CliError> {
    Scenario::load(path).map_err(CliError::bad)
}

/// Maps a run error to the CLI's exit codes.
pub fn run_err(e: RunError) -> CliError {
    match e {
        RunError::BadInput(m) => CliError::bad(m),
        RunError::Failed(m) => CliError::failed(m),
    }
}

/// Runs `helinav simulate`.
pub fn run(args: Args) -> Result<(), CliError> {
    let sc = load(&args.scenario)?;
    let controller = args
        .controller
        .as_deref()
        .map(parse_controller)
        .transpose()?;
    let opts = args.flags.options(controller, args.seed, true)?;
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("runs").join(&sc.name));
    eprintln!(
        "helinav simulate: {} ({} s max, {}, {} sensor) …",
        args.scenario.display(),
        sc.duration_s,
        opts.controller.unwrap_or(sc.controller.kind),
        match opts.sensor.unwrap_or(sc.camera.sensor) {
            SensorKind::Vision => "vision",
            SensorKind::Ideal => "ideal",
        }
    );
    let r = run_scenario(&sc, &opts).map_err(run_err)?;
    write_run(&out, &r)?;
    plot_runs(&out, &[&r], &r.scenario.name)?;
    let m = &r.outcome.metrics;
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(m).map_err(CliError::failed)?
        );
    } else {
        print_summary(&r);
        println!("outputs in {}/", out.display());
    }
    finish(&r)
}

/// Exit 1 when the task failed (collision, end not reached).
pub fn finish(r: &RunResult) -> Result<(), CliError> {
    match &r.outcome.metrics.failure {
        Some(f) => Err(CliError::failed(format!(
            "{} with {}: task failed: {f}",
            r.scenario.name, r.outcome.metrics.controller
        ))),
        None => Ok(()),
    }
}

/// A short human summary on stdout.
pub fn print_summary(r: &RunResult) {
    let m = &r.outcome.metrics;
    println!(
        "{} / {} / {} sensor / seed {}: {}",
        m.scenario,
        m.controller,
        m.sensor,
        m.seed,
        if m.reached_goal {
            "reached the end of the path"
        } else {
            "FAILED"
        }
    );
    println!(
        "  mean |E_d| {:.2} µm, steady |E_d| {:.2} µm, steady |E_θ| {:.4} rad, max |E_d| {:.1} µm",
        m.mean_error_um, m.steady_error_um, m.steady_heading_error_rad, m.max_error_um
    );
    println!(
        "  overshoot {:.2} µm, settling (|E_d| < 5 µm) {}, time {:.1} s, travelled {:.0} µm",
        m.overshoot_um,
        m.settling_time_s
            .map_or("never".to_string(), |t| format!("{t:.1} s")),
        m.time_s,
        m.path_length_um
    );
    println!(
        "  collisions {}, saturated frames {}, lost frames {}, outliers {}, watchdog trips {}, frame compute p50 {:.3} ms / p99 {:.3} ms",
        m.collisions,
        m.saturation_frames,
        m.lost_frames,
        m.outliers,
        m.watchdog_trips,
        m.frame_compute_p50_ms,
        m.frame_compute_p99_ms
    );
    if let Some(f) = &m.failure {
        println!("  failure: {f}");
    }
}

fn create_dir(dir: &Path) -> Result<(), CliError> {
    std::fs::create_dir_all(dir)
        .map_err(|e| CliError::failed(format!("{}: cannot create: {e}", dir.display())))
}

/// Writes `metrics.json` and `log.csv` of one run into `dir`.
pub fn write_run(dir: &Path, r: &RunResult) -> Result<(), CliError> {
    create_dir(dir)?;
    let mpath = dir.join("metrics.json");
    let text = serde_json::to_string_pretty(&r.outcome.metrics).map_err(CliError::failed)?;
    std::fs::write(&mpath, text + "\n")
        .map_err(|e| CliError::failed(format!("{}: cannot write: {e}", mpath.display())))?;
    let lpath = dir.join("log.csv");
    let f = std::fs::File::create(&lpath)
        .map_err(|e| CliError::failed(format!("{}: cannot write: {e}", lpath.display())))?;
    write_csv(&r.outcome.log, f)
        .map_err(|e| CliError::failed(format!("{}: cannot write: {e}", lpath.display())))?;
    Ok(())
}

fn plot_err(e: impl std::fmt::Display) -> String {
    format!("plot: {e}")
}

/// The colour of a controller in every plot.
pub fn colour(kind: &str) -> RGBColor {
    match kind {
        "plos" => RGBColor(230, 120, 0),
        "pid" => RGBColor(0, 150, 60),
        "plos-pid" => RGBColor(150, 60, 200),
        "plos-pid-eso" => RGBColor(220, 20, 40),
        "ilos" => RGBColor(0, 110, 220),
        _ => RGBColor(80, 80, 80),
    }
}

fn draw_shapes<DB: DrawingBackend>(
    chart: &mut ChartContext<
        '_,
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    shapes: &[Shape],
) -> Result<(), String> {
    let grey = RGBColor(90, 90, 90);
    for s in shapes {
        let poly: Vec<(f64, f64)> = match s {
            Shape::Circle { center, radius } => (0..64)
                .map(|i| {
                    let a = i as f64 / 64.0 * std::f64::consts::TAU;
                    (center[0] + radius * a.cos(), center[1] + radius * a.sin())
                })
                .collect(),
            Shape::Rect { min, max } => vec![
                (min[0], min[1]),
                (max[0], min[1]),
                (max[0], max[1]),
                (min[0], max[1]),
            ],
            Shape::Polygon { vertices } => vertices.iter().map(|v| (v[0], v[1])).collect(),
        };
        chart
            .draw_series(std::iter::once(Polygon::new(poly, grey.filled())))
            .map_err(plot_err)?;
    }
    Ok(())
}

type Range = (f64, f64, f64, f64);

fn bounds(points: impl Iterator<Item = [f64; 2]>, pad: f64) -> Range {
    let mut b = (
        f64::INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
    );
    for p in points {
        if p[0].is_finite() && p[1].is_finite() {
            b.0 = b.0.min(p[0]);
            b.1 = b.1.min(p[1]);
            b.2 = b.2.max(p[0]);
            b.3 = b.3.max(p[1]);
        }
    }
    if !b.0.is_finite() {
        return (0.0, 0.0, 1.0, 1.0);
    }
    (b.0 - pad, b.1 - pad, b.2 + pad, b.3 + pad)
}

/// Equalises the aspect of a range to a plot area of `w` × `h` px.
fn equal_aspect(r: Range, w: f64, h: f64) -> Range {
    let (dx, dy) = (r.2 - r.0, r.3 - r.1);
    let (cx, cy) = ((r.0 + r.2) / 2.0, (r.1 + r.3) / 2.0);
    let s = (dx / w).max(dy / h);
    (
        cx - s * w / 2.0,
        cy - s * h / 2.0,
        cx + s * w / 2.0,
        cy + s * h / 2.0,
    )
}

fn trajectory_chart<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    runs: &[&RunResult],
    range: Range,
    caption: Option<&str>,
    legend: bool,
    small: bool,
) -> Result<(), String> {
    let mut b = ChartBuilder::on(area);
    if let Some(c) = caption {
        b.caption(c, ("sans-serif", 18));
    }
    let mut chart = b
        .margin(if small { 4 } else { 10 })
        .x_label_area_size(if small { 22 } else { 40 })
        .y_label_area_size(if small { 36 } else { 55 })
        .build_cartesian_2d(range.0..range.2, range.1..range.3)
        .map_err(plot_err)?;
    let mut mesh = chart.configure_mesh();
    mesh.light_line_style(WHITE.mix(0.0))
        .label_style(("sans-serif", if small { 10 } else { 13 }));
    if !small {
        mesh.x_desc("x (µm)").y_desc("y (µm)");
    }
    mesh.draw().map_err(plot_err)?;
    let sc = &runs[0].scenario;
    draw_shapes(&mut chart, &sc.world.obstacles)?;
    let inside = |p: &(f64, f64)| {
        !small || (p.0 >= range.0 && p.0 <= range.2 && p.1 >= range.1 && p.1 <= range.3)
    };
    let reference: Vec<(f64, f64)> = runs[0]
        .reference
        .iter()
        .map(|p| (p[0], p[1]))
        .filter(inside)
        .collect();
    chart
        .draw_series(LineSeries::new(reference, BLACK.stroke_width(2)))
        .map_err(plot_err)?
        .label("reference path")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], BLACK.stroke_width(2)));
    for r in runs {
        let pts: Vec<(f64, f64)> = r
            .outcome
            .log
            .iter()
            .map(|row| (row.true_um[0], row.true_um[1]))
            .filter(inside)
            .collect();
        let width = if small { 1 } else { 2 };
        controller_line(&mut chart, &r.outcome.metrics.controller, pts, width)?;
    }
    let s = sc.task.start;
    chart
        .draw_series(std::iter::once(Circle::new(
            (s[0], s[1]),
            if small { 4 } else { 6 },
            RGBColor(0, 160, 0).filled(),
        )))
        .map_err(plot_err)?;
    if legend {
        draw_legend(&mut chart, SeriesLabelPosition::UpperRight, 13)?;
    }
    Ok(())
}

/// A chart over f64 × f64, as every plot here uses.
type Chart<'a, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// One controller's line, labelled with its name and drawn in its colour.
fn controller_line<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    controller: &str,
    points: Vec<(f64, f64)>,
    width: u32,
) -> Result<(), String> {
    let c = colour(controller);
    chart
        .draw_series(LineSeries::new(points, c.stroke_width(width)))
        .map_err(plot_err)?
        .label(controller.to_string())
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2)));
    Ok(())
}

/// The legend box of a chart.
fn draw_legend<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    position: SeriesLabelPosition,
    font: u32,
) -> Result<(), String> {
    chart
        .configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", font))
        .draw()
        .map_err(plot_err)
}

fn draw_trajectory<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    runs: &[&RunResult],
    title: &str,
    size: (u32, u32),
) -> Result<(), String> {
    root.fill(&WHITE).map_err(plot_err)?;
    let all = runs[0].reference.iter().copied().chain(
        runs.iter()
            .flat_map(|r| r.outcome.log.iter().map(|row| row.true_um)),
    );
    let full = equal_aspect(
        bounds(all, 40.0),
        size.0 as f64 - 80.0,
        size.1 as f64 - 80.0,
    );
    trajectory_chart(root, runs, full, Some(title), true, false)?;
    // Zoomed view of the convergence from the start (Figs. 8(b), 9(b)).
    let sc = &runs[0].scenario;
    let s = sc.task.start;
    let near: Vec<[f64; 2]> = runs
        .iter()
        .flat_map(|r| r.outcome.log.iter().take_while(|row| row.t_s <= 12.0))
        .map(|row| row.true_um)
        .chain(std::iter::once(s))
        .collect();
    let zoom = bounds(near.into_iter(), 8.0);
    let (iw, ih) = (size.0 * 36 / 100, size.1 * 36 / 100);
    let zoom = equal_aspect(zoom, iw as f64 - 40.0, ih as f64 - 26.0);
    let inset = root
        .clone()
        .shrink((size.0 - iw - 20, size.1 - ih - 60), (iw, ih));
    inset.fill(&WHITE).map_err(plot_err)?;
    trajectory_chart(&inset, runs, zoom, None, false, true)?;
    Ok(())
}

fn series_chart<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    runs: &[&RunResult],
    value: &dyn Fn(&helinav_supervisor::log::LogRow) -> f64,
    t_range: (f64, f64),
    y_desc: &str,
    small: bool,
    legend: bool,
) -> Result<(), String> {
    let pts: Vec<Vec<(f64, f64)>> = runs
        .iter()
        .map(|r| {
            r.outcome
                .log
                .iter()
                .filter(|row| row.t_s >= t_range.0 && row.t_s <= t_range.1)
                .map(|row| (row.t_s, value(row)))
                .filter(|p| p.1.is_finite())
                .collect()
        })
        .collect();
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for p in pts.iter().flatten() {
        lo = lo.min(p.1);
        hi = hi.max(p.1);
    }
    if !lo.is_finite() {
        lo = -1.0;
        hi = 1.0;
    }
    let pad = ((hi - lo) * 0.08).max(1e-3);
    let mut chart = ChartBuilder::on(area)
        .margin(if small { 4 } else { 10 })
        .x_label_area_size(if small { 20 } else { 35 })
        .y_label_area_size(if small { 40 } else { 60 })
        .build_cartesian_2d(t_range.0..t_range.1, (lo - pad)..(hi + pad))
        .map_err(plot_err)?;
    let mut mesh = chart.configure_mesh();
    mesh.light_line_style(WHITE.mix(0.0))
        .label_style(("sans-serif", if small { 10 } else { 13 }));
    if !small {
        mesh.x_desc("t (s)").y_desc(y_desc);
    }
    mesh.draw().map_err(plot_err)?;
    chart
        .draw_series(LineSeries::new(
            vec![(t_range.0, 0.0), (t_range.1, 0.0)],
            BLACK.mix(0.5),
        ))
        .map_err(plot_err)?;
    for (r, p) in runs.iter().zip(pts) {
        controller_line(&mut chart, &r.outcome.metrics.controller, p, 1)?;
    }
    if legend {
        draw_legend(&mut chart, SeriesLabelPosition::UpperLeft, 12)?;
    }
    Ok(())
}

fn draw_errors<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    runs: &[&RunResult],
    title: &str,
    size: (u32, u32),
) -> Result<(), String> {
    root.fill(&WHITE).map_err(plot_err)?;
    let root = root.titled(title, ("sans-serif", 18)).map_err(plot_err)?;
    let t_end = runs
        .iter()
        .map(|r| r.outcome.metrics.time_s)
        .fold(0.0, f64::max)
        .max(1e-3);
    let panels = root.split_evenly((2, 1));
    let half_h = (size.1 - 30) / 2;
    let e_d = |row: &helinav_supervisor::log::LogRow| row.e_d_um;
    let e_th = |row: &helinav_supervisor::log::LogRow| row.e_theta_rad;
    for (i, (panel, (f, desc))) in panels
        .iter()
        .zip([
            (
                &e_d as &dyn Fn(&helinav_supervisor::log::LogRow) -> f64,
                "E_d (µm)",
            ),
            (
                &e_th as &dyn Fn(&helinav_supervisor::log::LogRow) -> f64,
                "E_θ (rad)",
            ),
        ])
        .enumerate()
    {
        series_chart(panel, runs, f, (0.0, t_end), desc, false, i == 0)?;
        // Steady-state inset: the last quarter of the run, zoomed.
        let (iw, ih) = (size.0 * 42 / 100, half_h * 45 / 100);
        let inset = panel.clone().shrink((size.0 - iw - 25, 12), (iw, ih));
        inset.fill(&WHITE.mix(0.92)).map_err(plot_err)?;
        series_chart(&inset, runs, f, (0.75 * t_end, t_end), desc, true, false)?;
    }
    Ok(())
}

#[allow(clippy::type_complexity)]
fn save_both(
    dir: &Path,
    stem: &str,
    size: (u32, u32),
    draw: &dyn Fn(&DrawingArea<SVGBackend, Shift>) -> Result<(), String>,
    draw_bmp: &dyn Fn(&DrawingArea<BitMapBackend, Shift>) -> Result<(), String>,
) -> Result<(), CliError> {
    let svg = dir.join(format!("{stem}.svg"));
    {
        let root = SVGBackend::new(&svg, size).into_drawing_area();
        draw(&root).map_err(CliError::failed)?;
        root.present().map_err(|e| CliError::failed(plot_err(e)))?;
    }
    let mut buf = vec![0u8; (size.0 * size.1 * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, size).into_drawing_area();
        draw_bmp(&root).map_err(CliError::failed)?;
        root.present().map_err(|e| CliError::failed(plot_err(e)))?;
    }
    let img = image::RgbImage::from_raw(size.0, size.1, buf)
        .ok_or_else(|| CliError::failed("plot buffer has the wrong size"))?;
    let png = dir.join(format!("{stem}.png"));
    img.save(&png)
        .map_err(|e| CliError::failed(format!("{}: cannot write: {e}", png.display())))
}

/// Writes `replay.html`: one self-contained page (no network, no scripts from elsewhere) that
/// animates the run(s): the reference path, obstacles, each controller's true trajectory and
/// the robot's 75 × 31 µm body along its true heading, with time and E_d. Every 2nd frame is
/// kept (15 fps of simulated time) to keep the file small.
pub fn write_replay(dir: &Path, runs: &[&RunResult], name: &str) -> Result<(), CliError> {
    create_dir(dir)?;
    let sc = &runs[0].scenario;
    let shapes: Vec<serde_json::Value> = sc
        .world
        .obstacles
        .iter()
        .map(|s| match s {
            Shape::Circle { center, radius } => serde_json::json!({"c": center, "r": radius}),
            Shape::Rect { min, max } => serde_json::json!({"p": [[min[0], min[1]], [max[0], min[1]], [max[0], max[1]], [min[0], max[1]]]}),
            Shape::Polygon { vertices } => serde_json::json!({"p": vertices}),
        })
        .collect();
    let round = |x: f64| (x * 100.0).round() / 100.0;
    let tracks: Vec<serde_json::Value> = runs
        .iter()
        .map(|r| {
            let rows: Vec<[f64; 5]> = r
                .outcome
                .log
                .iter()
                .step_by(2)
                .map(|row| {
                    [
                        round(row.t_s),
                        round(row.true_um[0]),
                        round(row.true_um[1]),
                        (row.true_heading_rad * 1000.0).round() / 1000.0,
                        round(row.e_d_um),
                    ]
                })
                .collect();
            let c = colour(&r.outcome.metrics.controller);
            serde_json::json!({
                "name": r.outcome.metrics.controller,
                "colour": format!("rgb({},{},{})", c.0, c.1, c.2),
                "rows": rows,
            })
        })
        .collect();
    let reference: Vec<[f64; 2]> = runs[0]
        .reference
        .iter()
        .map(|p| [round(p[0]), round(p[1])])
        .collect();
    let [w, h] = sc.workspace_um();
    let data = serde_json::json!({
        "name": name,
        "width": w,
        "height": h,
        "robot": [sc.robot.length_um, sc.robot.width_um],
        "reference": reference,
        "obstacles": shapes,
        "tracks": tracks,
    });
    let html = REPLAY_TEMPLATE
        .replace("__TITLE__", &html_escape(name))
        .replace("__DATA__", &data.to_string().replace("</", "<\\/"));
    let path = dir.join("replay.html");
    std::fs::write(&path, html)
        .map_err(|e| CliError::failed(format!("{}: cannot write: {e}", path.display())))
}

fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

const REPLAY_TEMPLATE: &str = r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>helinav replay: __TITLE__</title>
<style>body{font-family:sans-serif;margin:12px}canvas{border:1px solid #888}#info{margin:6px 0}</style>
</head><body>
<h3>helinav replay: __TITLE__</h3>
<div><button id="play">pause</button> speed <select id="speed"><option>1</option><option>4</option><option selected>10</option><option>30</option></select>
<input id="seek" type="range" min="0" max="1000" value="0" style="width:400px"> <span id="info"></span></div>
<canvas id="c" width="1000" height="750"></canvas>
<div id="legend"></div>
<script>
const D = __DATA__;
const cv = document.getElementById('c'), g = cv.getContext('2d');
const s = Math.min(cv.width / D.width, cv.height / D.height);
const X = x => x * s, Y = y => cv.height - y * s;
const T = Math.max(...D.tracks.map(t => t.rows.length ? t.rows[t.rows.length - 1][0] : 0));
let t = 0, playing = true, last = null;
document.getElementById('legend').innerHTML = D.tracks.map(k => `<span style="color:${k.colour}">&#9632; ${k.name}</span>`).join(' &nbsp; ') + ' &nbsp; <span>&#9632; reference</span>';
function at(rows, t) { let lo = 0, hi = rows.length - 1; if (hi < 0) return null; while (lo < hi) { const m = (lo + hi + 1) >> 1; if (rows[m][0] <= t) lo = m; else hi = m - 1; } return lo; }
function draw() {
  g.fillStyle = '#fff'; g.fillRect(0, 0, cv.width, cv.height);
  g.fillStyle = '#666';
  for (const o of D.obstacles) { g.beginPath(); if (o.c) g.arc(X(o.c[0]), Y(o.c[1]), o.r * s, 0, 2 * Math.PI); else { o.p.forEach((p, i) => i ? g.lineTo(X(p[0]), Y(p[1])) : g.moveTo(X(p[0]), Y(p[1]))); g.closePath(); } g.fill(); }
  g.strokeStyle = '#000'; g.lineWidth = 1.5; g.beginPath(); D.reference.forEach((p, i) => i ? g.lineTo(X(p[0]), Y(p[1])) : g.moveTo(X(p[0]), Y(p[1]))); g.stroke();
  let info = `t = ${t.toFixed(1)} s`;
  for (const k of D.tracks) {
    const i = at(k.rows, t); if (i === null) continue;
    g.strokeStyle = k.colour; g.lineWidth = 1; g.beginPath();
    for (let j = 0; j <= i; j++) { const r = k.rows[j]; j ? g.lineTo(X(r[1]), Y(r[2])) : g.moveTo(X(r[1]), Y(r[2])); } g.stroke();
    const r = k.rows[i];
    g.save(); g.translate(X(r[1]), Y(r[2])); g.rotate(-r[3]); g.fillStyle = k.colour; g.globalAlpha = 0.6;
    g.beginPath(); g.ellipse(0, 0, D.robot[0] / 2 * s, D.robot[1] / 2 * s, 0, 0, 2 * Math.PI); g.fill(); g.restore();
    info += ` &nbsp; ${k.name}: E_d = ${r[4].toFixed(2)} µm`;
  }
  document.getElementById('info').innerHTML = info;
  document.getElementById('seek').value = Math.round(1000 * t / Math.max(T, 1e-9));
}
function tick(now) { if (last !== null && playing) { t += (now - last) / 1000 * Number(document.getElementById('speed').value); if (t > T) t = 0; } last = now; draw(); requestAnimationFrame(tick); }
document.getElementById('play').onclick = e => { playing = !playing; e.target.textContent = playing ? 'pause' : 'play'; };
document.getElementById('seek').oninput = e => { t = T * e.target.value / 1000; draw(); };
requestAnimationFrame(tick);
</script></body></html>
"#;

/// Writes `trajectory.{png,svg}` and `errors.{png,svg}` for one or several runs of a scenario
/// (several: one curve per controller, overlaid).
pub fn plot_runs(dir: &Path, runs: &[&RunResult], name: &str) -> Result<(), CliError> {
    crate::plot::init_fonts();
    create_dir(dir)?;
    let m = &runs[0].outcome.metrics;
    let title = if runs.len() == 1 {
        format!(
            "{name}: {} ({} sensor), mean |E_d| {:.2} µm",
            m.controller, m.sensor, m.mean_error_um
        )
    } else {
        format!("{name}: {} controllers ({} sensor)", runs.len(), m.sensor)
    };
    let size = (1100u32, 760u32);
    save_both(
        dir,
        "trajectory",
        size,
        &|a| draw_trajectory(a, runs, &title, size),
        &|a| draw_trajectory(a, runs, &title, size),
    )?;
    write_replay(dir, runs, name)?;
    let etitle = format!("{name}: position error E_d and steering error E_θ (true course)");
    let esize = (1100u32, 800u32);
    save_both(
        dir,
        "errors",
        esize,
        &|a| draw_errors(a, runs, &etitle, esize),
        &|a| draw_errors(a, runs, &etitle, esize),
    )
}
