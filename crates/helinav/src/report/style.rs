//! The figures' house style: sized for a paper column (3.5 in at 300 dpi = 1050 px wide), text
//! at ≥ 8 pt at that size (36 px ≈ 8.6 pt), lines ≈ 1 pt, the paper's controller drawn last
//! and thickest, and the axis set-up every chart shares (units in the labels, plain decimal
//! ticks from [`super::ticks`]).

use super::ticks::tick_step;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

/// Figure width: 3.5 in at 300 dpi, px.
pub const FIG_W: u32 = 1050;
/// Text size: 36 px at 300 dpi ≈ 8.6 pt.
pub const FONT_PX: u32 = 36;
/// Tick-label size, px (≈ 8 pt).
pub const TICK_PX: u32 = 34;
/// Line width of an ordinary series, px (≈ 1 pt).
pub const LINE_PX: u32 = 4;
/// Line width of the paper's controller (drawn on top), px.
pub const PAPER_LINE_PX: u32 = 6;
/// The paper's controller, drawn on top of the others.
pub const PAPER_CONTROLLER: &str = "plos-pid-eso";
/// Space for the x-axis tick labels and title, px.
pub const X_AREA_PX: u32 = 100;
/// Space for the y-axis tick labels and title, px.
pub const Y_AREA_PX: u32 = 150;

/// A chart over f64 × f64.
pub type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Labels at most this many ticks per axis of `len_px`.
fn max_ticks(len_px: u32) -> usize {
    ((len_px / 170) as usize).clamp(3, 8)
}

/// Draws the axes of `chart`: titles (with units), plain decimal tick labels at 1/2/5 × 10^k
/// steps, no grid.
pub fn axes<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    x_desc: &str,
    y_desc: &str,
) -> Result<(), String> {
    let (xr, yr) = (chart.x_range(), chart.y_range());
    let (w, h) = chart.plotting_area().dim_in_pixel();
    let (nx, ny) = (max_ticks(w), max_ticks(h));
    let sx = tick_step(xr.start, xr.end, nx);
    let sy = tick_step(yr.start, yr.end, ny);
    // Plotters places the ticks; the labels are plain decimals whatever step it chose.
    let fx = |v: &f64| super::ticks::plain(*v);
    let fy = |v: &f64| super::ticks::plain(*v);
    let nx_labels = super::ticks::ticks(xr.start, xr.end, sx).len().max(2);
    let ny_labels = super::ticks::ticks(yr.start, yr.end, sy).len().max(2);
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .x_labels(nx_labels)
        .y_labels(ny_labels)
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .label_style(("sans-serif", TICK_PX))
        .axis_desc_style(("sans-serif", FONT_PX))
        .axis_style(BLACK.stroke_width(2))
        .draw()
        .map_err(|e| format!("plot: {e}"))
}

/// Line width of a controller's series: the paper's is thicker.
pub fn controller_width(kind: &str) -> u32 {
    if kind == PAPER_CONTROLLER {
        PAPER_LINE_PX
    } else {
        LINE_PX
    }
}

/// Indices of `kinds` in drawing order: every other controller first, the paper's last (on
/// top).
pub fn paper_last(kinds: &[&str]) -> Vec<usize> {
    let mut v: Vec<usize> = (0..kinds.len()).collect();
    v.sort_by_key(|&i| kinds[i] == PAPER_CONTROLLER);
    v
}
