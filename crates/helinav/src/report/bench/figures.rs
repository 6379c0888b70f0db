//! `helinav bench`'s figures, in the house style of the other `helinav` figures (PNG, SVG and
//! PDF): the success rate against the grade, one series per local planner
//! (`success-vs-grade`), and each of the worst worlds drawn: static obstacles, pop-ups,
//! movers with the way they went, the oracle's path, the true track, start and goal.

use super::summary::{BenchRow, GradeSummary};
use crate::error::CliError;
use crate::report::legend::{Entry, Swatch, draw_legend_strip, entry, strip_height_px};
use crate::report::nav::outline;
use crate::report::plots::{COLLISION, OBSTACLE, START, plot_err, save_both};
use crate::report::style::{FIG_W, LINE_PX, PAPER_LINE_PX, X_AREA_PX, Y_AREA_PX, axes};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// The colour of a local planner's series.
fn planner_colour(k: usize) -> RGBColor {
    [
        RGBColor(220, 20, 40),
        RGBColor(0, 110, 220),
        RGBColor(0, 150, 60),
    ][k % 3]
}

fn draw_success<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    summaries: &[GradeSummary],
    planners: &[String],
) -> Result<(), String> {
    root.fill(&WHITE).map_err(plot_err)?;
    let entries: Vec<Entry> = planners
        .iter()
        .enumerate()
        .map(|(k, p)| entry(p.clone(), Swatch::Line(planner_colour(k), LINE_PX)))
        .collect();
    let strip = strip_height_px(&entries, FIG_W);
    let h = root.dim_in_pixel().1;
    let (top, legend) = root.split_vertically(h - strip);
    let grades: Vec<u8> = summaries.iter().filter_map(|s| s.grade).collect();
    let gmax = grades.iter().copied().max().unwrap_or(0) as f64;
    let gmin = grades.iter().copied().min().unwrap_or(0) as f64;
    let mut chart = ChartBuilder::on(&top)
        .margin_top(12)
        .margin_right(24)
        .margin_left(24)
        .x_label_area_size(X_AREA_PX)
        .y_label_area_size(Y_AREA_PX)
        .build_cartesian_2d((gmin - 0.3)..(gmax + 0.3), 0.0..105.0)
        .map_err(plot_err)?;
    axes(&mut chart, "grade", "reached of feasible (%)")?;
    for (k, p) in planners.iter().enumerate() {
        let pts: Vec<(f64, f64)> = summaries
            .iter()
            .filter(|s| &s.local_planner == p)
            .filter_map(|s| Some((s.grade? as f64, 100.0 * s.success_rate?)))
            .collect();
        let c = planner_colour(k);
        chart
            .draw_series(LineSeries::new(pts.clone(), c.stroke_width(LINE_PX)))
            .map_err(plot_err)?;
        chart
            .draw_series(pts.iter().map(|&q| Circle::new(q, 9, c.filled())))
            .map_err(plot_err)?;
    }
    draw_legend_strip(&legend, &entries)
}

/// `success-vs-grade.{png,svg,pdf}` in `dir`.
pub fn plot_success(
    dir: &Path,
    summaries: &[GradeSummary],
    planners: &[String],
) -> Result<(), CliError> {
    crate::plot::init_fonts();
    let size = (FIG_W, 900);
    save_both(
        dir,
        "success-vs-grade",
        size,
        &|a| draw_success(a, summaries, planners),
        &|a| draw_success(a, summaries, planners),
    )
}

const POPUP: RGBColor = RGBColor(200, 0, 120);
const MOVER: RGBColor = RGBColor(240, 140, 0);
const ORACLE: RGBColor = RGBColor(20, 80, 200);
const TRACK: RGBColor = RGBColor(220, 20, 40);

/// The legend of a world's figure: what it shows.
fn world_entries(row: &BenchRow) -> Vec<Entry> {
    let mut e = vec![entry("obstacle", Swatch::Fill(OBSTACLE))];
    if let Ok(w) = &row.world {
        if !w.popups.is_empty() {
            e.push(entry("pop-up", Swatch::Line(POPUP, LINE_PX)));
        }
        if !w.movers.is_empty() {
            e.push(entry("mover (and its way)", Swatch::Line(MOVER, LINE_PX)));
        }
    }
    e.extend([
        entry("oracle path", Swatch::Line(ORACLE, LINE_PX)),
        entry("robot (true track)", Swatch::Line(TRACK, PAPER_LINE_PX)),
        entry("start", Swatch::Dot(START)),
        entry("goal", Swatch::Cross(BLACK)),
    ]);
    if row
        .measures
        .as_ref()
        .is_ok_and(|m| m.first_contact_at_um.is_some())
    {
        e.push(entry("first contact", Swatch::Cross(COLLISION)));
    }
    e
}

fn draw_world<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    row: &BenchRow,
    size: (u32, u32),
) -> Result<(), String> {
    root.fill(&WHITE).map_err(plot_err)?;
    let w = row.world.as_ref().map_err(|e| e.clone())?;
    let sc = &w.scenario;
    let [ww, hh] = sc.workspace_um();
    let entries = world_entries(row);
    let strip = strip_height_px(&entries, size.0);
    let (top, legend) = root.split_vertically(size.1 - strip);
    let mut chart = ChartBuilder::on(&top)
        .margin_top(10)
        .margin_right(20)
        .margin_left(24)
        .x_label_area_size(X_AREA_PX)
        .y_label_area_size(Y_AREA_PX)
        .build_cartesian_2d(0.0..ww, 0.0..hh)
        .map_err(plot_err)?;
    axes(&mut chart, "x (µm)", "y (µm)")?;
    for s in &sc.world.obstacles {
        chart
            .draw_series(std::iter::once(Polygon::new(outline(s), OBSTACLE.filled())))
            .map_err(plot_err)?;
    }
    let end_s = row.measures.as_ref().map_or(sc.duration_s, |m| m.time_s);
    let appeared = |i: usize| match &row.measures {
        Ok(m) => m.event_appeared_s.get(i).copied().flatten(),
        Err(_) => None,
    };
    for (i, ev) in sc.world.events.iter().enumerate() {
        // A triggered event that never appeared in the run is not drawn.
        let Some(at_s) = appeared(i) else { continue };
        let Some(s) = ev.shape() else { continue };
        let v = ev.velocity_um_s;
        let moving = v != [0.0, 0.0];
        let col = if moving { MOVER } else { POPUP };
        chart
            .draw_series(std::iter::once(PathElement::new(
                outline(&s),
                col.stroke_width(LINE_PX),
            )))
            .map_err(plot_err)?;
        if moving {
            let c = s.bbox_centre();
            let t = (end_s - at_s).max(0.0);
            chart
                .draw_series(std::iter::once(PathElement::new(
                    vec![(c[0], c[1]), (c[0] + v[0] * t, c[1] + v[1] * t)],
                    col.stroke_width(LINE_PX / 2),
                )))
                .map_err(plot_err)?;
        }
    }
    chart
        .draw_series(std::iter::once(PathElement::new(
            w.oracle
                .path_um
                .iter()
                .map(|p| (p[0], p[1]))
                .collect::<Vec<_>>(),
            ORACLE.stroke_width(LINE_PX),
        )))
        .map_err(plot_err)?;
    chart
        .draw_series(std::iter::once(PathElement::new(
            row.track.iter().map(|p| (p[0], p[1])).collect::<Vec<_>>(),
            TRACK.stroke_width(PAPER_LINE_PX),
        )))
        .map_err(plot_err)?;
    let st = sc.task.start;
    chart
        .draw_series(std::iter::once(Circle::new(
            (st[0], st[1]),
            12,
            START.filled(),
        )))
        .map_err(plot_err)?;
    if let Some(g) = sc.task.goal {
        chart
            .draw_series(std::iter::once(Cross::new(
                (g[0], g[1]),
                14,
                BLACK.stroke_width(6),
            )))
            .map_err(plot_err)?;
    }
    if let Some(p) = row
        .measures
        .as_ref()
        .ok()
        .and_then(|m| m.first_contact_at_um)
    {
        chart
            .draw_series(std::iter::once(Cross::new(
                (p[0], p[1]),
                14,
                COLLISION.stroke_width(6),
            )))
            .map_err(plot_err)?;
    }
    draw_legend_strip(&legend, &entries)
}

/// `STEM.{png,svg,pdf}` in `dir`: one world drawn.
pub fn plot_world(dir: &Path, stem: &str, row: &BenchRow) -> Result<(), CliError> {
    crate::plot::init_fonts();
    let Ok(w) = &row.world else {
        return Ok(());
    };
    let [ww, hh] = w.scenario.workspace_um();
    let plot_w = (FIG_W - Y_AREA_PX - 20) as f64;
    let strip = strip_height_px(&world_entries(row), FIG_W);
    let size = (FIG_W, (plot_w * hh / ww) as u32 + X_AREA_PX + 10 + strip);
    save_both(dir, stem, size, &|a| draw_world(a, row, size), &|a| {
        draw_world(a, row, size)
    })
}
