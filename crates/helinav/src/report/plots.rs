//! The run plots: `trajectory.png` / `.svg` (the path, the true trajectory, obstacles, a
//! zoomed view of the convergence: the paper's Figs. 8(a, b) and 9(a, b)) and `errors.png` /
//! `.svg` (E_d and E_θ over time with a zoomed steady-state inset: Figs. 8(c, d), 9(c, d)),
//! for one run or several controllers overlaid, and `replay.html` next to them.

use super::outputs::create_dir;
use super::replay::write_replay;
use crate::error::CliError;
use helinav_core::Shape;
use helinav_supervisor::RunResult;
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
        let poly = super::nav::outline(s);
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

/// Draws one figure twice, as `STEM.svg` and `STEM.png`, into `dir`.
#[allow(clippy::type_complexity)]
pub(crate) fn save_both(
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
    if let [r] = runs
        && r.nav.is_some()
    {
        crate::report::plot_navigation(dir, r)?;
    }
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
