//! Navigation figures (the paper's Figs. 12 and 13): the map as the camera showed it, its
//! inflation, the corridors and the global trajectory of every plan, the IAPF local paths,
//! the robot's true track and the obstacles (true, and as the vision tracked them); and a
//! timeline of the errors and the supervisor's modes.

use super::legend::{Entry, Swatch, draw_legend_strip, entry, strip_height_px};
use super::plots::{COLLISION, save_both};
use super::style::{
    Chart, FIG_W, FONT_PX, LINE_PX, PAPER_LINE_PX, TICK_PX, X_AREA_PX, Y_AREA_PX, axes,
};
use super::ticks::plain;
use crate::error::CliError;
use helinav_core::Shape;
use helinav_harness::RunResult;
use helinav_planning::OccupancyGrid;
use helinav_supervisor::navigate::{NavMode, NavRecord};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

fn perr(e: impl std::fmt::Display) -> String {
    format!("plot: {e}")
}

/// A shape's closed outline (a circle as 64 chords), µm.
pub(crate) fn outline(s: &Shape) -> Vec<(f64, f64)> {
    match s {
        Shape::Circle { center, radius } => (0..=64)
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
            (min[0], min[1]),
        ],
        Shape::Polygon { vertices } => vertices
            .iter()
            .chain(vertices.first())
            .map(|v| (v[0], v[1]))
            .collect(),
    }
}

/// The colour of a mode in the timeline.
pub fn mode_colour(m: NavMode) -> RGBColor {
    match m {
        NavMode::Survey | NavMode::Plan => RGBColor(160, 160, 160),
        NavMode::Track => RGBColor(40, 120, 220),
        NavMode::Emergency => RGBColor(230, 60, 30),
        NavMode::Rejoin => RGBColor(240, 170, 0),
        NavMode::Replan => RGBColor(150, 60, 200),
        NavMode::Yield => RGBColor(200, 120, 200),
        NavMode::Coast => RGBColor(120, 200, 220),
        NavMode::Watchdog => RGBColor(0, 0, 0),
        NavMode::Arrived => RGBColor(0, 160, 70),
        NavMode::SafeStop | NavMode::Failed => RGBColor(120, 0, 0),
    }
}

fn cells<'a>(g: &'a OccupancyGrid) -> impl Iterator<Item = [f64; 4]> + 'a {
    g.blocked_cells().map(|(c, r)| g.cell_bounds_world(c, r))
}

/// The legend of the navigation map (drawn outside the axes).
fn map_entries(r: &RunResult) -> Vec<Entry> {
    let nav = r.nav.as_ref();
    let mut e = vec![
        entry("inflation", Swatch::Fill(RGBColor(255, 214, 170))),
        entry("map (camera)", Swatch::Fill(RGBColor(150, 150, 150))),
        entry("corridors", Swatch::Fill(RGBColor(170, 200, 240))),
        entry(
            "global trajectory",
            Swatch::Line(RGBColor(20, 80, 200), LINE_PX),
        ),
    ];
    if nav.is_some_and(|n| n.plans.len() > 1) {
        e.push(entry(
            "replanned",
            Swatch::Line(RGBColor(150, 60, 200), LINE_PX),
        ));
    }
    if nav.is_some_and(|n| !n.local_paths.is_empty()) {
        e.push(entry(
            "IAPF local path",
            Swatch::Line(RGBColor(0, 160, 70), LINE_PX),
        ));
    }
    if !r.scenario.world.events.is_empty() {
        e.push(entry(
            "pop-up / moving",
            Swatch::Line(RGBColor(200, 0, 120), LINE_PX),
        ));
    }
    e.push(entry(
        "robot (true)",
        Swatch::Line(RGBColor(220, 20, 40), PAPER_LINE_PX),
    ));
    e.push(entry("start", Swatch::Dot(RGBColor(0, 150, 0))));
    e.push(entry("goal", Swatch::Cross(BLACK)));
    if r.outcome.metrics.first_contact.is_some() {
        e.push(entry("first contact", Swatch::Cross(COLLISION)));
    }
    e
}

/// The navigation map: the world model, the true and the tracked obstacles, the plans, the
/// local paths, the robot's track and the start and goal, with the legend strip below.
fn draw_map<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    r: &RunResult,
    size: (u32, u32),
) -> Result<(), String> {
    root.fill(&WHITE).map_err(perr)?;
    let nav = r.nav.as_ref().ok_or("not a navigation run")?;
    let [w, h] = r.scenario.workspace_um();
    let entries = map_entries(r);
    let strip_h = strip_height_px(&entries, size.0);
    let (top, strip) = root.split_vertically(size.1 - strip_h);
    let mut chart = ChartBuilder::on(&top)
        .margin_top(10)
        .margin_right(20)
        .margin_left(24)
        .x_label_area_size(X_AREA_PX)
        .y_label_area_size(Y_AREA_PX)
        .build_cartesian_2d(0.0..w, 0.0..h)
        .map_err(perr)?;
    axes(&mut chart, "x (µm)", "y (µm)")?;
    draw_world_model(&mut chart, nav)?;
    draw_true_obstacles(&mut chart, r)?;
    draw_plans(&mut chart, nav)?;
    draw_local_paths(&mut chart, nav)?;
    draw_tracked_obstacles(&mut chart, nav)?;
    draw_true_track(&mut chart, nav)?;
    draw_endpoints(&mut chart, r)?;
    draw_legend_strip(&strip, &entries)
}

/// The world model at the end: inflation, then the cells the camera showed.
fn draw_world_model<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    nav: &NavRecord,
) -> Result<(), String> {
    let Some((blocked, inflated)) = &nav.map else {
        return Ok(());
    };
    chart
        .draw_series(cells(inflated).map(|b| {
            Rectangle::new(
                [(b[0], b[1]), (b[2], b[3])],
                RGBColor(255, 214, 170).filled(),
            )
        }))
        .map_err(perr)?
        .label("inflation (world model)")
        .legend(|(x, y)| {
            Rectangle::new(
                [(x, y - 5), (x + 12, y + 5)],
                RGBColor(255, 214, 170).filled(),
            )
        });
    chart
        .draw_series(cells(blocked).map(|b| {
            Rectangle::new(
                [(b[0], b[1]), (b[2], b[3])],
                RGBColor(150, 150, 150).filled(),
            )
        }))
        .map_err(perr)?
        .label("obstacles in the map (from the camera)")
        .legend(|(x, y)| {
            Rectangle::new(
                [(x, y - 5), (x + 12, y + 5)],
                RGBColor(150, 150, 150).filled(),
            )
        });
    Ok(())
}

/// The true obstacles (outlines): static, and each event at its appearance, a moving one with
/// the distance it travelled by the end of the run.
fn draw_true_obstacles<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    r: &RunResult,
) -> Result<(), String> {
    let sc = &r.scenario;
    let dark = RGBColor(40, 40, 40);
    for s in &sc.world.obstacles {
        chart
            .draw_series(std::iter::once(PathElement::new(
                outline(s),
                dark.stroke_width(1),
            )))
            .map_err(perr)?;
    }
    for ev in &sc.world.events {
        if let Some(s) = ev.shape() {
            let col = RGBColor(200, 0, 120);
            chart
                .draw_series(std::iter::once(PathElement::new(
                    outline(&s),
                    col.stroke_width(LINE_PX),
                )))
                .map_err(perr)?;
            let v = ev.velocity_um_s;
            if v[0] != 0.0 || v[1] != 0.0 {
                let c = s.bbox_centre();
                let t = r.outcome.metrics.time_s - ev.at_s;
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        vec![(c[0], c[1]), (c[0] + v[0] * t, c[1] + v[1] * t)],
                        col.stroke_width(LINE_PX / 2),
                    )))
                    .map_err(perr)?;
            }
        }
    }
    Ok(())
}

/// The corridors of the first plan and every plan's trajectory.
fn draw_plans<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    nav: &NavRecord,
) -> Result<(), String> {
    if let Some(p) = nav.plans.first() {
        chart
            .draw_series(p.boxes_um.iter().map(|b| {
                Rectangle::new(
                    [(b[0], b[1]), (b[2], b[3])],
                    RGBColor(90, 150, 230).mix(0.5),
                )
            }))
            .map_err(perr)?
            .label("corridors (first plan)")
            .legend(|(x, y)| Rectangle::new([(x, y - 5), (x + 12, y + 5)], RGBColor(90, 150, 230)));
    }
    for (k, p) in nav.plans.iter().enumerate() {
        let col = if k == 0 {
            RGBColor(20, 80, 200)
        } else {
            RGBColor(150, 60, 200)
        };
        let s = chart
            .draw_series(std::iter::once(PathElement::new(
                p.trajectory_um
                    .iter()
                    .map(|q| (q[0], q[1]))
                    .collect::<Vec<_>>(),
                col.stroke_width(LINE_PX),
            )))
            .map_err(perr)?;
        if k <= 1 {
            s.label(if k == 0 {
                "global trajectory (min-jerk QP)"
            } else {
                "replanned trajectory"
            })
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 14, y)], col.stroke_width(2)));
        }
    }
    Ok(())
}

/// The IAPF local paths.
fn draw_local_paths<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    nav: &NavRecord,
) -> Result<(), String> {
    for (k, (_, pts, _)) in nav.local_paths.iter().enumerate() {
        let col = RGBColor(0, 160, 70);
        let s = chart
            .draw_series(std::iter::once(PathElement::new(
                pts.iter().map(|q| (q[0], q[1])).collect::<Vec<_>>(),
                col.stroke_width(LINE_PX),
            )))
            .map_err(perr)?;
        if k == 0 {
            s.label("IAPF local path").legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 14, y)], col.stroke_width(2))
            });
        }
    }
    Ok(())
}

/// Tracked obstacles as the vision confirmed them.
fn draw_tracked_obstacles<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    nav: &NavRecord,
) -> Result<(), String> {
    let blue = RGBColor(0, 90, 200);
    for te in &nav.track_events {
        if let Some(s) = &te.shape {
            chart
                .draw_series(std::iter::once(PathElement::new(
                    outline(s),
                    blue.mix(0.8).stroke_width(1),
                )))
                .map_err(perr)?;
        }
    }
    Ok(())
}

/// The robot's true track.
fn draw_true_track<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    nav: &NavRecord,
) -> Result<(), String> {
    let red = RGBColor(220, 20, 40);
    chart
        .draw_series(std::iter::once(PathElement::new(
            super::plots::distinct(
                nav.true_track
                    .iter()
                    .map(|(_, q)| (q[0], q[1]))
                    .collect::<Vec<_>>(),
            ),
            red.stroke_width(PAPER_LINE_PX),
        )))
        .map_err(perr)?
        .label("robot (true track)")
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 14, y)], red.stroke_width(2)));
    Ok(())
}

/// The start, the goal and the first contact, if any.
fn draw_endpoints<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    r: &RunResult,
) -> Result<(), String> {
    let sc = &r.scenario;
    let st = sc.task.start;
    chart
        .draw_series(std::iter::once(Circle::new(
            (st[0], st[1]),
            12,
            RGBColor(0, 150, 0).filled(),
        )))
        .map_err(perr)?
        .label("start")
        .legend(|(x, y)| Circle::new((x + 6, y), 5, RGBColor(0, 150, 0).filled()));
    if let Some(g) = sc.task.goal {
        chart
            .draw_series(std::iter::once(Cross::new(
                (g[0], g[1]),
                14,
                BLACK.stroke_width(6),
            )))
            .map_err(perr)?
            .label("goal")
            .legend(|(x, y)| Cross::new((x + 6, y), 5, BLACK.stroke_width(2)));
    }
    if let Some(c) = &r.outcome.metrics.first_contact {
        chart
            .draw_series(std::iter::once(Cross::new(
                (c.x_um, c.y_um),
                14,
                COLLISION.stroke_width(6),
            )))
            .map_err(perr)?;
    }
    Ok(())
}

fn draw_timeline<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    r: &RunResult,
) -> Result<(), String> {
    root.fill(&WHITE).map_err(perr)?;
    let log = &r.outcome.log;
    let t_end = log.last().map(|x| x.t_s).unwrap_or(1.0).max(1.0);
    let (top, bottom) = root.split_vertically(root.dim_in_pixel().1 * 70 / 100);
    let e: Vec<(f64, f64)> = log
        .iter()
        .filter(|x| !x.mode.coils_off() && x.e_d_um.is_finite())
        .map(|x| (x.t_s, x.e_d_um))
        .collect();
    let hi = e.iter().map(|p| p.1.abs()).fold(1.0, f64::max) * 1.1;
    let mut chart = ChartBuilder::on(&top)
        .margin(10)
        .margin_right(24)
        .margin_left(24)
        .x_label_area_size(X_AREA_PX / 2)
        .y_label_area_size(Y_AREA_PX)
        .build_cartesian_2d(0.0..t_end, -hi..hi)
        .map_err(perr)?;
    chart
        .configure_mesh()
        .light_line_style(WHITE.mix(0.0))
        .y_desc("E_d (µm)")
        .label_style(("sans-serif", TICK_PX))
        .axis_desc_style(("sans-serif", FONT_PX))
        .x_label_formatter(&|v| plain(*v))
        .y_label_formatter(&|v| plain(*v))
        .draw()
        .map_err(perr)?;
    chart
        .draw_series(LineSeries::new(e, RGBColor(220, 20, 40).stroke_width(1)))
        .map_err(perr)?;
    let mut lane = ChartBuilder::on(&bottom)
        .margin(10)
        .margin_right(24)
        .margin_left(24)
        .x_label_area_size(X_AREA_PX)
        .y_label_area_size(Y_AREA_PX)
        .build_cartesian_2d(0.0..t_end, 0.0..1.0)
        .map_err(perr)?;
    lane.configure_mesh()
        .disable_y_mesh()
        .disable_y_axis()
        .light_line_style(WHITE.mix(0.0))
        .x_desc("t (s)")
        .label_style(("sans-serif", TICK_PX))
        .axis_desc_style(("sans-serif", FONT_PX))
        .x_label_formatter(&|v| plain(*v))
        .draw()
        .map_err(perr)?;
    let mut seen = Vec::new();
    for w in log.windows(2) {
        let m = w[0].mode;
        lane.draw_series(std::iter::once(Rectangle::new(
            [(w[0].t_s, 0.15), (w[1].t_s, 0.85)],
            mode_colour(m).filled(),
        )))
        .map_err(perr)?;
        if !seen.contains(&m) {
            seen.push(m);
        }
    }
    for (k, m) in seen.iter().enumerate() {
        let x = t_end * (0.01 + 0.2 * (k % 5) as f64);
        lane.draw_series(std::iter::once(Text::new(
            m.as_str().to_string(),
            (x, if k < 5 { 1.0 } else { 0.12 }),
            ("sans-serif", TICK_PX).into_font().color(&mode_colour(*m)),
        )))
        .map_err(perr)?;
    }
    Ok(())
}

/// Writes `navigation.{png,svg,pdf}` and `timeline.{png,svg,pdf}` into `dir`.
pub fn plot_navigation(dir: &Path, r: &RunResult) -> Result<(), CliError> {
    plot_map(dir, "navigation", r)?;
    plot_timeline(dir, "timeline", r)
}

/// Writes the navigation map of `r` (Figs. 12, 13) as `STEM.{png,svg,pdf}` into `dir`.
pub fn plot_map(dir: &Path, stem: &str, r: &RunResult) -> Result<(), CliError> {
    crate::plot::init_fonts();
    let [w, h] = r.scenario.workspace_um();
    let plot_w = (FIG_W - Y_AREA_PX - 20) as f64;
    let strip = strip_height_px(&map_entries(r), FIG_W);
    let size = (FIG_W, (plot_w * h / w) as u32 + X_AREA_PX + 10 + strip);
    save_both(dir, stem, size, &|a| draw_map(a, r, size), &|a| {
        draw_map(a, r, size)
    })
}

/// Writes the errors-and-modes timeline of `r` as `STEM.{png,svg,pdf}` into `dir`.
pub fn plot_timeline(dir: &Path, stem: &str, r: &RunResult) -> Result<(), CliError> {
    crate::plot::init_fonts();
    let tsize = (FIG_W, 760u32);
    save_both(dir, stem, tsize, &|a| draw_timeline(a, r), &|a| {
        draw_timeline(a, r)
    })
}
