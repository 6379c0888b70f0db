//! The run plots, in the house style of [`super::style`] (a paper column, ≥ 8 pt text):
//! `trajectory.{png,svg,pdf}` (the map and its inflation under the reference path and the true
//! trajectories, start, end and the first collision marked: the paper's Figs. 3, 8(a), 9(a))
//! and `errors.{png,svg,pdf}` (E_d and E_θ over time, each with a zoom of the steady state in
//! its own panel below and the zoomed region marked on the main axes: Figs. 8(c, d), 9(c, d),
//! 11), for one run or several controllers overlaid (the paper's drawn on top), and
//! `replay.html` next to them.

use super::legend::{Entry, Swatch, draw_legend_box, draw_legend_strip, empty_corner, entry};
use super::legend::{legend_size_px, strip_height_px};
use super::outputs::create_dir;
use super::replay::write_replay;
use super::style::{Chart, FIG_W, FONT_PX, X_AREA_PX, Y_AREA_PX, axes};
use super::style::{controller_width, paper_last};
use crate::error::CliError;
use helinav_core::Shape;
use helinav_harness::RunResult;
use helinav_supervisor::log::LogRow;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

pub(crate) fn plot_err(e: impl std::fmt::Display) -> String {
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

/// Obstacle fill.
pub const OBSTACLE: RGBColor = RGBColor(120, 120, 120);
/// Inflation band fill.
pub const INFLATION: RGBColor = RGBColor(255, 214, 170);
/// Start marker.
pub const START: RGBColor = RGBColor(0, 150, 0);
/// Collision marker.
pub const COLLISION: RGBColor = RGBColor(200, 0, 200);

/// A rectangle in data units, [x0, y0, x1, y1].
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

/// Draws the shapes (filled) and, around them, their inflation by `inflate_um` (the band the
/// planner keeps clear; a circle grows, a rectangle or polygon gets a stroke of twice the
/// radius plus discs at its vertices: the Minkowski sum, drawn).
pub(crate) fn draw_obstacles<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    shapes: &[Shape],
    inflate_um: f64,
    fill: RGBColor,
) -> Result<(), String> {
    let px_per_um = {
        let (w, _) = chart.plotting_area().dim_in_pixel();
        let xr = chart.x_range();
        w as f64 / (xr.end - xr.start).max(1e-9)
    };
    let r_px = (inflate_um * px_per_um).round() as i32;
    if inflate_um > 0.0 {
        for s in shapes {
            match s {
                Shape::Circle { center, radius } => {
                    let grown = Shape::Circle {
                        center: *center,
                        radius: radius + inflate_um,
                    };
                    chart
                        .draw_series(std::iter::once(Polygon::new(
                            super::nav::outline(&grown),
                            INFLATION.filled(),
                        )))
                        .map_err(plot_err)?;
                }
                _ => {
                    let o = super::nav::outline(s);
                    chart
                        .draw_series(std::iter::once(PathElement::new(
                            o.clone(),
                            INFLATION.stroke_width((2 * r_px).max(1) as u32),
                        )))
                        .map_err(plot_err)?;
                    chart
                        .draw_series(
                            o.iter()
                                .map(|&p| Circle::new(p, r_px.max(1), INFLATION.filled())),
                        )
                        .map_err(plot_err)?;
                }
            }
        }
    }
    for s in shapes {
        chart
            .draw_series(std::iter::once(Polygon::new(
                super::nav::outline(s),
                fill.filled(),
            )))
            .map_err(plot_err)?;
    }
    Ok(())
}

/// The trajectory figure's layout: its size, px, the data range and where the legend goes.
struct TrajectoryLayout {
    size: (u32, u32),
    range: Range,
    /// Legend strip height below the axes, px (0: the legend sits in an empty corner).
    strip_px: u32,
    /// The corner's top-left, px of the chart's plotting area (when `strip_px` is 0).
    corner_px: Option<(i32, i32)>,
}

fn trajectory_entries(runs: &[&RunResult], inflate_um: f64) -> Vec<Entry> {
    let mut e = Vec::new();
    if !runs[0].scenario.world.obstacles.is_empty() || runs[0].scenario.world.map.is_some() {
        e.push(entry("obstacle", Swatch::Fill(OBSTACLE)));
        if inflate_um > 0.0 {
            e.push(entry("inflation", Swatch::Fill(INFLATION)));
        }
    }
    e.push(entry("reference", Swatch::Dashed(BLACK)));
    let kinds: Vec<&str> = runs
        .iter()
        .map(|r| r.outcome.metrics.controller.as_str())
        .collect();
    for &i in paper_last(&kinds).iter().rev() {
        e.push(entry(
            kinds[i],
            Swatch::Line(colour(kinds[i]), controller_width(kinds[i])),
        ));
    }
    e.push(entry("start", Swatch::Dot(START)));
    if runs
        .iter()
        .any(|r| r.outcome.metrics.first_contact.is_some())
    {
        e.push(entry("first contact", Swatch::Cross(COLLISION)));
    }
    e
}

fn trajectory_points(runs: &[&RunResult]) -> Vec<[f64; 2]> {
    let mut pts: Vec<[f64; 2]> = runs[0].reference.clone();
    for r in runs {
        pts.extend(r.outcome.log.iter().map(|row| row.true_um));
    }
    pts
}

fn layout(runs: &[&RunResult], entries: &[Entry]) -> TrajectoryLayout {
    let sc = &runs[0].scenario;
    let mut pts = trajectory_points(runs);
    for s in &sc.world.obstacles {
        let b = s.bbox();
        pts.push([b[0], b[1]]);
        pts.push([b[2], b[3]]);
    }
    let r = bounds(pts.iter().copied(), 40.0);
    let (pw, ph0) = (
        (FIG_W - Y_AREA_PX - 20) as f64,
        (FIG_W - Y_AREA_PX - 20) as f64 * (r.3 - r.1) / (r.2 - r.0).max(1e-9),
    );
    let ph = ph0.clamp(300.0, 1000.0);
    // Equal aspect: widen whichever axis is short of the plot area's proportions.
    let s = ((r.2 - r.0) / pw).max((r.3 - r.1) / ph);
    let (cx, cy) = ((r.0 + r.2) / 2.0, (r.1 + r.3) / 2.0);
    let range = (
        cx - s * pw / 2.0,
        cy - s * ph / 2.0,
        cx + s * pw / 2.0,
        cy + s * ph / 2.0,
    );
    // An empty corner for the legend, in data units (the data: every plotted point and the
    // obstacles' interiors, sampled).
    let (lw, lh) = legend_size_px(entries, 1, FONT_PX);
    let mut data = trajectory_points(runs);
    for sh in &sc.world.obstacles {
        let b = sh.bbox();
        let step = (s * 20.0).max(1.0);
        let mut y = b[1];
        while y <= b[3] {
            let mut x = b[0];
            while x <= b[2] {
                if sh.signed_distance([x, y]) <= 0.0 {
                    data.push([x, y]);
                }
                x += step;
            }
            y += step;
        }
        data.extend(super::nav::outline(sh).into_iter().map(|p| [p.0, p.1]));
    }
    let corner = empty_corner(
        &[range.0, range.1, range.2, range.3],
        [lw as f64 * s, lh as f64 * s],
        10.0 * s,
        &data,
    );
    let plot_h = ph.round() as u32;
    match corner {
        Some(c) => TrajectoryLayout {
            size: (FIG_W, plot_h + X_AREA_PX + 10),
            range,
            strip_px: 0,
            corner_px: Some((
                ((c[0] - range.0) / s).round() as i32,
                ((range.3 - c[3]) / s).round() as i32,
            )),
        },
        None => {
            let strip = strip_height_px(entries, FIG_W);
            TrajectoryLayout {
                size: (FIG_W, plot_h + X_AREA_PX + 10 + strip),
                range,
                strip_px: strip,
                corner_px: None,
            }
        }
    }
}

fn draw_trajectory<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    runs: &[&RunResult],
    lay: &TrajectoryLayout,
    entries: &[Entry],
) -> Result<(), String> {
    root.fill(&WHITE).map_err(plot_err)?;
    let (top, strip) = root.split_vertically(lay.size.1 - lay.strip_px);
    let range = lay.range;
    let mut chart = ChartBuilder::on(&top)
        .margin_top(10)
        .margin_right(20)
        .margin_left(24)
        .x_label_area_size(X_AREA_PX)
        .y_label_area_size(Y_AREA_PX)
        .build_cartesian_2d(range.0..range.2, range.1..range.3)
        .map_err(plot_err)?;
    let sc = &runs[0].scenario;
    let inflate = sc.navigation.inflation_radius_um;
    draw_obstacles(&mut chart, &sc.world.obstacles, inflate, OBSTACLE)?;
    axes(&mut chart, "x (µm)", "y (µm)")?;
    let reference: Vec<(f64, f64)> = runs[0].reference.iter().map(|p| (p[0], p[1])).collect();
    dashed(&mut chart, &reference, BLACK, 3)?;
    let kinds: Vec<&str> = runs
        .iter()
        .map(|r| r.outcome.metrics.controller.as_str())
        .collect();
    for i in paper_last(&kinds) {
        let pts: Vec<(f64, f64)> = runs[i]
            .outcome
            .log
            .iter()
            .map(|row| (row.true_um[0], row.true_um[1]))
            .collect();
        let c = colour(kinds[i]);
        chart
            .draw_series(LineSeries::new(
                distinct(pts),
                c.stroke_width(controller_width(kinds[i])),
            ))
            .map_err(plot_err)?;
    }
    let s = sc.task.start;
    chart
        .draw_series(std::iter::once(Circle::new(
            (s[0], s[1]),
            12,
            START.filled(),
        )))
        .map_err(plot_err)?;
    for r in runs {
        if let Some(c) = &r.outcome.metrics.first_contact {
            chart
                .draw_series(std::iter::once(Cross::new(
                    (c.x_um, c.y_um),
                    14,
                    COLLISION.stroke_width(6),
                )))
                .map_err(plot_err)?;
        }
    }
    match lay.corner_px {
        Some((x, y)) => {
            let area = chart.plotting_area().strip_coord_spec();
            draw_legend_box(&area, (x, y), entries, 1, FONT_PX)?;
        }
        None => draw_legend_strip(&strip, entries)?,
    }
    Ok(())
}

/// A dashed polyline (dash length ≈ 12 px at the chart's scale).
pub(crate) fn dashed<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    pts: &[(f64, f64)],
    c: RGBColor,
    width: u32,
) -> Result<(), String> {
    let (w, _) = chart.plotting_area().dim_in_pixel();
    let xr = chart.x_range();
    let dash = 14.0 * (xr.end - xr.start) / w.max(1) as f64;
    let mut segs: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    let mut acc = 0.0;
    let mut on = true;
    for pair in pts.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        let len = (b.0 - a.0).hypot(b.1 - a.1);
        if on {
            if cur.is_empty() {
                cur.push(a);
            }
            cur.push(b);
        }
        acc += len;
        if acc >= dash {
            acc = 0.0;
            if on {
                segs.push(std::mem::take(&mut cur));
            }
            on = !on;
        }
    }
    if !cur.is_empty() {
        segs.push(cur);
    }
    chart
        .draw_series(
            segs.into_iter()
                .map(|s| PathElement::new(s, c.stroke_width(width))),
        )
        .map_err(plot_err)?;
    Ok(())
}

/// `pts` without consecutive repeats (a zero-length segment of a thick line breaks the bitmap
/// backend's stroke).
pub(crate) fn distinct(mut pts: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    pts.dedup();
    pts
}

/// What an error panel shows.
struct Series<'a> {
    value: &'a dyn Fn(&LogRow) -> f64,
    y_desc: &'a str,
}

fn y_range(runs: &[&RunResult], s: &Series, t: (f64, f64)) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for r in runs {
        for row in r
            .outcome
            .log
            .iter()
            .filter(|row| row.t_s >= t.0 && row.t_s <= t.1)
        {
            let v = (s.value)(row);
            if v.is_finite() {
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
    }
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let pad = ((hi - lo) * 0.08).max(1e-3);
    (lo - pad, hi + pad)
}

fn series_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    runs: &[&RunResult],
    s: &Series,
    t: (f64, f64),
    zoom: Option<((f64, f64), (f64, f64))>,
    x_desc: &str,
) -> Result<(), String> {
    let y = y_range(runs, s, t);
    let mut chart = ChartBuilder::on(area)
        .margin_top(12)
        .margin_right(24)
        .margin_left(24)
        .x_label_area_size(X_AREA_PX)
        .y_label_area_size(Y_AREA_PX)
        .build_cartesian_2d(t.0..t.1, y.0..y.1)
        .map_err(plot_err)?;
    axes(&mut chart, x_desc, s.y_desc)?;
    chart
        .draw_series(LineSeries::new(
            vec![(t.0, 0.0), (t.1, 0.0)],
            BLACK.mix(0.4).stroke_width(2),
        ))
        .map_err(plot_err)?;
    let kinds: Vec<&str> = runs
        .iter()
        .map(|r| r.outcome.metrics.controller.as_str())
        .collect();
    for i in paper_last(&kinds) {
        let pts: Vec<(f64, f64)> = runs[i]
            .outcome
            .log
            .iter()
            .filter(|row| row.t_s >= t.0 && row.t_s <= t.1)
            .map(|row| (row.t_s, (s.value)(row)))
            .filter(|p| p.1.is_finite())
            .collect();
        chart
            .draw_series(LineSeries::new(
                distinct(pts),
                colour(kinds[i]).stroke_width(controller_width(kinds[i]) - 1),
            ))
            .map_err(plot_err)?;
    }
    if let Some(((t0, t1), (y0, y1))) = zoom {
        // The zoomed region, marked on the main axes (dashed box).
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(t0, y0), (t1, y1)],
                BLACK.stroke_width(3),
            )))
            .map_err(plot_err)?;
    }
    Ok(())
}

/// The steady-state window of the zoom panels: the last quarter of the run, s.
pub fn steady_window(t_end: f64) -> (f64, f64) {
    (0.75 * t_end, t_end)
}

/// One legend entry per controller, the paper's controller last (drawn on top), each in its
/// colour and line width.
pub(crate) fn controller_entries(kinds: &[&str]) -> Vec<Entry> {
    paper_last(kinds)
        .iter()
        .rev()
        .map(|&i| {
            entry(
                kinds[i],
                Swatch::Line(colour(kinds[i]), controller_width(kinds[i])),
            )
        })
        .collect()
}

fn error_entries(runs: &[&RunResult]) -> Vec<Entry> {
    let kinds: Vec<&str> = runs
        .iter()
        .map(|r| r.outcome.metrics.controller.as_str())
        .collect();
    let mut e: Vec<Entry> = controller_entries(&kinds);
    e.push(entry("zoomed region (panel below)", Swatch::Line(BLACK, 3)));
    e
}

const PANEL_PX: u32 = 420;
const ZOOM_PX: u32 = 360;

fn errors_size(runs: &[&RunResult]) -> (u32, u32) {
    let strip = strip_height_px(&error_entries(runs), FIG_W);
    (FIG_W, 2 * (PANEL_PX + ZOOM_PX) + strip)
}

fn draw_errors<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    runs: &[&RunResult],
) -> Result<(), String> {
    root.fill(&WHITE).map_err(plot_err)?;
    let t_end = runs
        .iter()
        .map(|r| r.outcome.metrics.time_s)
        .fold(0.0, f64::max)
        .max(1e-3);
    let e_d = |row: &LogRow| row.e_d_um;
    let e_th = |row: &LogRow| row.e_theta_rad;
    let series = [
        Series {
            value: &e_d,
            y_desc: "E_d (µm)",
        },
        Series {
            value: &e_th,
            y_desc: "E_θ (rad)",
        },
    ];
    let mut rest = root.clone();
    let win = steady_window(t_end);
    for s in &series {
        let (main, r) = rest.split_vertically(PANEL_PX);
        let (zoom, r) = r.split_vertically(ZOOM_PX);
        rest = r;
        let zy = y_range(runs, s, win);
        series_panel(&main, runs, s, (0.0, t_end), Some((win, zy)), "t (s)")?;
        series_panel(&zoom, runs, s, win, None, "t (s), steady state (zoom)")?;
    }
    draw_legend_strip(&rest, &error_entries(runs))
}

/// Draws one figure as `STEM.svg`, `STEM.png` and `STEM.pdf` into `dir` (the PDF from the SVG,
/// 3.5 in wide at 300 dpi).
#[allow(clippy::type_complexity)]
pub(crate) fn save_both(
    dir: &Path,
    stem: &str,
    size: (u32, u32),
    draw: &dyn Fn(&DrawingArea<SVGBackend, Shift>) -> Result<(), String>,
    draw_bmp: &dyn Fn(&DrawingArea<BitMapBackend, Shift>) -> Result<(), String>,
) -> Result<(), CliError> {
    let mut svg_text = String::new();
    {
        let root = SVGBackend::with_string(&mut svg_text, size).into_drawing_area();
        draw(&root).map_err(CliError::failed)?;
        root.present().map_err(|e| CliError::failed(plot_err(e)))?;
    }
    let svg = dir.join(format!("{stem}.svg"));
    std::fs::write(&svg, &svg_text)
        .map_err(|e| CliError::failed(format!("{}: cannot write: {e}", svg.display())))?;
    let pdf = dir.join(format!("{stem}.pdf"));
    let bytes = super::pdf::svg_to_pdf(&svg_text).map_err(CliError::failed)?;
    std::fs::write(&pdf, bytes)
        .map_err(|e| CliError::failed(format!("{}: cannot write: {e}", pdf.display())))?;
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

/// Writes the trajectory figure of `runs` (one scenario, one or several controllers) as
/// `STEM.{png,svg,pdf}` into `dir`.
pub fn plot_trajectory(dir: &Path, stem: &str, runs: &[&RunResult]) -> Result<(), CliError> {
    crate::plot::init_fonts();
    let entries = trajectory_entries(runs, runs[0].scenario.navigation.inflation_radius_um);
    let lay = layout(runs, &entries);
    save_both(
        dir,
        stem,
        lay.size,
        &|a| draw_trajectory(a, runs, &lay, &entries),
        &|a| draw_trajectory(a, runs, &lay, &entries),
    )
}

/// Writes the errors figure of `runs` as `STEM.{png,svg,pdf}` into `dir`.
pub fn plot_errors(dir: &Path, stem: &str, runs: &[&RunResult]) -> Result<(), CliError> {
    crate::plot::init_fonts();
    let size = errors_size(runs);
    save_both(dir, stem, size, &|a| draw_errors(a, runs), &|a| {
        draw_errors(a, runs)
    })
}

/// Writes `trajectory.*` and `errors.*` for one or several runs of a scenario (several: one
/// curve per controller, overlaid), the navigation figures of a navigation run, and
/// `replay.html`.
pub fn plot_runs(dir: &Path, runs: &[&RunResult], name: &str) -> Result<(), CliError> {
    crate::plot::init_fonts();
    create_dir(dir)?;
    plot_trajectory(dir, "trajectory", runs)?;
    if let [r] = runs
        && r.nav.is_some()
    {
        crate::report::plot_navigation(dir, r)?;
    }
    write_replay(dir, runs, name)?;
    plot_errors(dir, "errors", runs)
}
