//! The summary figures `helinav figures` draws (the command and its runs: `cmd/figures.rs`),
//! in the house style of [`super::style`]: the controller comparison (E_d over time and the
//! mean |E_d| per controller), the Monte Carlo distribution of the mean error (histogram and
//! box plot), the disturbance-scale sweep and the speed–frequency curve of the open-loop twin
//! against the docs/physics.md step-out law.

use super::legend::{Entry, Swatch, draw_legend_strip, entry, strip_height_px};
use super::plots::{colour, controller_entries, dashed, distinct, plot_err, save_both};
use super::style::{
    FIG_W, FONT_PX, LINE_PX, PAPER_LINE_PX, TICK_PX, X_AREA_PX, Y_AREA_PX, axes, controller_width,
    paper_last,
};
use crate::error::CliError;
use helinav_harness::RunResult;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// One controller's value (e.g. its mean |E_d|, µm).
#[derive(Debug, Clone)]
pub struct Bar {
    /// Controller kind.
    pub controller: String,
    /// The value.
    pub value: f64,
}

fn nice_max(v: f64) -> f64 {
    let v = v.max(1e-9) * 1.1;
    let p = 10f64.powi(v.log10().floor() as i32);
    [1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0]
        .iter()
        .map(|m| m * p)
        .find(|&x| x >= v)
        .unwrap_or(10.0 * p)
}

fn draw_comparison<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    runs: &[&RunResult],
    bars: &[Bar],
) -> Result<(), String> {
    root.fill(&WHITE).map_err(plot_err)?;
    let kinds: Vec<&str> = runs
        .iter()
        .map(|r| r.outcome.metrics.controller.as_str())
        .collect();
    let entries: Vec<Entry> = controller_entries(&kinds);
    let h = root.dim_in_pixel().1;
    let strip = strip_height_px(&entries, FIG_W);
    let (top, rest) = root.split_vertically((h - strip) * 55 / 100);
    let (bottom, legend) = rest.split_vertically(h - strip - (h - strip) * 55 / 100);
    // E_d over time.
    let t_end = runs
        .iter()
        .map(|r| r.outcome.metrics.time_s)
        .fold(1e-3, f64::max);
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for r in runs {
        for row in &r.outcome.log {
            if row.e_d_um.is_finite() {
                lo = lo.min(row.e_d_um);
                hi = hi.max(row.e_d_um);
            }
        }
    }
    if !lo.is_finite() {
        (lo, hi) = (-1.0, 1.0);
    }
    let pad = (hi - lo) * 0.08 + 1e-3;
    let mut chart = ChartBuilder::on(&top)
        .margin_top(12)
        .margin_right(24)
        .margin_left(24)
        .x_label_area_size(X_AREA_PX)
        .y_label_area_size(Y_AREA_PX)
        .build_cartesian_2d(0.0..t_end, (lo - pad)..(hi + pad))
        .map_err(plot_err)?;
    axes(&mut chart, "t (s)", "E_d (µm)")?;
    for i in paper_last(&kinds) {
        let pts: Vec<(f64, f64)> = runs[i]
            .outcome
            .log
            .iter()
            .filter(|r| r.e_d_um.is_finite())
            .map(|r| (r.t_s, r.e_d_um))
            .collect();
        chart
            .draw_series(LineSeries::new(
                distinct(pts),
                colour(kinds[i]).stroke_width(controller_width(kinds[i]) - 1),
            ))
            .map_err(plot_err)?;
    }
    // Mean |E_d| per controller, bars.
    let top_v = nice_max(1.25 * bars.iter().map(|b| b.value).fold(0.0, f64::max));
    let n = bars.len().max(1) as f64;
    let mut bc = ChartBuilder::on(&bottom)
        .margin_top(12)
        .margin_right(24)
        .margin_left(24)
        .x_label_area_size(X_AREA_PX)
        .y_label_area_size(Y_AREA_PX)
        .build_cartesian_2d(0.0..n, 0.0..top_v)
        .map_err(plot_err)?;
    bc.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_desc("mean |E_d| (µm)")
        .y_labels(6)
        .y_label_formatter(&|v| super::ticks::plain(*v))
        .label_style(("sans-serif", TICK_PX))
        .axis_desc_style(("sans-serif", FONT_PX))
        .axis_style(BLACK.stroke_width(2))
        .draw()
        .map_err(plot_err)?;
    for (i, b) in bars.iter().enumerate() {
        let x = i as f64;
        bc.draw_series(std::iter::once(Rectangle::new(
            [(x + 0.15, 0.0), (x + 0.85, b.value)],
            colour(&b.controller).filled(),
        )))
        .map_err(plot_err)?;
        bc.draw_series(std::iter::once(Text::new(
            super::ticks::format_tick(b.value, 0.1),
            (x + 0.2, b.value + 0.12 * top_v),
            ("sans-serif", TICK_PX).into_font(),
        )))
        .map_err(plot_err)?;
    }
    draw_legend_strip(&legend, &entries)
}

/// `controllers.{png,svg,pdf}`: every controller's E_d over time on one scenario and its mean
/// |E_d| as a bar.
pub fn plot_comparison(dir: &Path, runs: &[&RunResult]) -> Result<(), CliError> {
    crate::plot::init_fonts();
    let bars: Vec<Bar> = runs
        .iter()
        .map(|r| Bar {
            controller: r.outcome.metrics.controller.clone(),
            value: r.outcome.metrics.mean_error_um,
        })
        .collect();
    let size = (FIG_W, 1300);
    save_both(
        dir,
        "controllers",
        size,
        &|a| draw_comparison(a, runs, &bars),
        &|a| draw_comparison(a, runs, &bars),
    )
}

/// Quartiles and whiskers of a sample (Tukey: whiskers at the furthest points within 1.5 IQR).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoxStats {
    /// Lower whisker.
    pub lo: f64,
    /// First quartile.
    pub q1: f64,
    /// Median.
    pub median: f64,
    /// Third quartile.
    pub q3: f64,
    /// Upper whisker.
    pub hi: f64,
}

/// Linear-interpolation quantile `q` ∈ [0, 1] of an ascending slice.
fn quantile(sorted: &[f64], q: f64) -> f64 {
    let n = sorted.len();
    if n == 0 {
        return f64::NAN;
    }
    let x = q * (n - 1) as f64;
    let (i, f) = (x.floor() as usize, x - x.floor());
    if i + 1 < n {
        sorted[i] * (1.0 - f) + sorted[i + 1] * f
    } else {
        sorted[n - 1]
    }
}

/// The box-plot statistics of `v`.
pub fn box_stats(v: &[f64]) -> BoxStats {
    let mut s: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    s.sort_by(f64::total_cmp);
    let (q1, median, q3) = (quantile(&s, 0.25), quantile(&s, 0.5), quantile(&s, 0.75));
    let iqr = q3 - q1;
    let lo = s
        .iter()
        .copied()
        .find(|&x| x >= q1 - 1.5 * iqr)
        .unwrap_or(q1);
    let hi = s
        .iter()
        .rev()
        .copied()
        .find(|&x| x <= q3 + 1.5 * iqr)
        .unwrap_or(q3);
    BoxStats {
        lo,
        q1,
        median,
        q3,
        hi,
    }
}

/// Histogram bins of width `width` from `start`: counts per bin.
pub fn histogram(v: &[f64], start: f64, width: f64, bins: usize) -> Vec<usize> {
    let mut c = vec![0; bins];
    for &x in v {
        if x.is_finite() {
            let k = ((x - start) / width).floor();
            if k >= 0.0 {
                let k = (k as usize).min(bins - 1);
                c[k] += 1;
            }
        }
    }
    c
}

fn draw_distribution<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    values: &[f64],
    what: &str,
    caption: &str,
) -> Result<(), String> {
    root.fill(&WHITE).map_err(plot_err)?;
    let (lo, hi) = values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    let (lo, hi) = if lo.is_finite() { (lo, hi) } else { (0.0, 1.0) };
    let width = super::ticks::tick_step(lo, hi.max(lo + 1e-6), 12);
    let start = (lo / width).floor() * width;
    let bins = (((hi - start) / width).floor() as usize + 1).max(1);
    let counts = histogram(values, start, width, bins);
    let x1 = start + bins as f64 * width;
    let h = root.dim_in_pixel().1;
    let (top, bottom) = root.split_vertically(h * 68 / 100);
    let cmax = counts.iter().copied().max().unwrap_or(1) as f64;
    let mut chart = ChartBuilder::on(&top)
        .margin_top(12)
        .margin_right(24)
        .margin_left(24)
        .x_label_area_size(X_AREA_PX)
        .y_label_area_size(Y_AREA_PX)
        .build_cartesian_2d(start..x1, 0.0..nice_max(cmax))
        .map_err(plot_err)?;
    axes(&mut chart, what, "runs")?;
    let red = colour(super::style::PAPER_CONTROLLER);
    chart
        .draw_series(counts.iter().enumerate().map(|(k, &c)| {
            let x = start + k as f64 * width;
            Rectangle::new([(x, 0.0), (x + width, c as f64)], red.mix(0.75).filled())
        }))
        .map_err(plot_err)?;
    chart
        .draw_series(counts.iter().enumerate().map(|(k, &c)| {
            let x = start + k as f64 * width;
            Rectangle::new([(x, 0.0), (x + width, c as f64)], BLACK.stroke_width(2))
        }))
        .map_err(plot_err)?;
    // The box plot below, on the same x axis.
    let b = box_stats(values);
    let mut bc = ChartBuilder::on(&bottom)
        .margin_top(6)
        .margin_right(24)
        .margin_left(24)
        .x_label_area_size(X_AREA_PX)
        .y_label_area_size(Y_AREA_PX)
        .build_cartesian_2d(start..x1, 0.0..1.0)
        .map_err(plot_err)?;
    bc.configure_mesh()
        .disable_mesh()
        .disable_y_axis()
        .x_desc(caption)
        .x_labels(6)
        .x_label_formatter(&|v| super::ticks::plain(*v))
        .label_style(("sans-serif", TICK_PX))
        .axis_desc_style(("sans-serif", FONT_PX))
        .axis_style(BLACK.stroke_width(2))
        .draw()
        .map_err(plot_err)?;
    let s = BLACK.stroke_width(LINE_PX);
    bc.draw_series([
        PathElement::new(vec![(b.lo, 0.5), (b.q1, 0.5)], s),
        PathElement::new(vec![(b.q3, 0.5), (b.hi, 0.5)], s),
        PathElement::new(vec![(b.lo, 0.35), (b.lo, 0.65)], s),
        PathElement::new(vec![(b.hi, 0.35), (b.hi, 0.65)], s),
    ])
    .map_err(plot_err)?;
    bc.draw_series(std::iter::once(Rectangle::new(
        [(b.q1, 0.2), (b.q3, 0.8)],
        red.mix(0.35).filled(),
    )))
    .map_err(plot_err)?;
    bc.draw_series(std::iter::once(Rectangle::new(
        [(b.q1, 0.2), (b.q3, 0.8)],
        s,
    )))
    .map_err(plot_err)?;
    bc.draw_series(std::iter::once(PathElement::new(
        vec![(b.median, 0.2), (b.median, 0.8)],
        BLACK.stroke_width(PAPER_LINE_PX),
    )))
    .map_err(plot_err)?;
    bc.draw_series(
        values
            .iter()
            .filter(|&&x| x < b.lo || x > b.hi)
            .map(|&x| Circle::new((x, 0.5), 8, BLACK.stroke_width(3))),
    )
    .map_err(plot_err)?;
    Ok(())
}

/// `STEM.{png,svg,pdf}`: the distribution of `values` over the Monte Carlo runs, a histogram
/// above a box plot (box: quartiles; bar: median; whiskers: 1.5 IQR; circles: beyond).
pub fn plot_distribution(
    dir: &Path,
    stem: &str,
    values: &[f64],
    what: &str,
) -> Result<(), CliError> {
    crate::plot::init_fonts();
    let size = (FIG_W, 1000);
    let caption = format!("{what}, box: quartiles, {} runs", values.len());
    save_both(
        dir,
        stem,
        size,
        &|a| draw_distribution(a, values, what, &caption),
        &|a| draw_distribution(a, values, what, &caption),
    )
}

/// One controller's mean error at each disturbance scale: (scale, mean over seeds, µm).
#[derive(Debug, Clone)]
pub struct SweepLine {
    /// Controller kind.
    pub controller: String,
    /// (disturbance scale, mean |E_d| averaged over the seeds, µm).
    pub points: Vec<(f64, f64)>,
}

fn draw_sweep<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    lines: &[SweepLine],
) -> Result<(), String> {
    root.fill(&WHITE).map_err(plot_err)?;
    let kinds: Vec<&str> = lines.iter().map(|l| l.controller.as_str()).collect();
    let entries: Vec<Entry> = controller_entries(&kinds);
    let strip = strip_height_px(&entries, FIG_W);
    let h = root.dim_in_pixel().1;
    let (top, legend) = root.split_vertically(h - strip);
    let xmax = lines
        .iter()
        .flat_map(|l| l.points.iter().map(|p| p.0))
        .fold(1.0, f64::max);
    let ymax = nice_max(
        lines
            .iter()
            .flat_map(|l| l.points.iter().map(|p| p.1))
            .fold(0.0, f64::max),
    );
    let mut chart = ChartBuilder::on(&top)
        .margin_top(12)
        .margin_right(24)
        .margin_left(24)
        .x_label_area_size(X_AREA_PX)
        .y_label_area_size(Y_AREA_PX)
        .build_cartesian_2d(-0.1..(xmax * 1.05), 0.0..ymax)
        .map_err(plot_err)?;
    axes(&mut chart, "disturbance scale", "mean |E_d| (µm)")?;
    for i in paper_last(&kinds) {
        let c = colour(kinds[i]);
        let w = controller_width(kinds[i]);
        chart
            .draw_series(LineSeries::new(lines[i].points.clone(), c.stroke_width(w)))
            .map_err(plot_err)?;
        chart
            .draw_series(
                lines[i]
                    .points
                    .iter()
                    .map(|&p| Circle::new(p, 9, c.filled())),
            )
            .map_err(plot_err)?;
    }
    draw_legend_strip(&legend, &entries)
}

/// `disturbance-sweep.{png,svg,pdf}`: mean |E_d| per controller against the disturbance scale.
pub fn plot_sweep(dir: &Path, lines: &[SweepLine]) -> Result<(), CliError> {
    crate::plot::init_fonts();
    let size = (FIG_W, 900);
    save_both(
        dir,
        "disturbance-sweep",
        size,
        &|a| draw_sweep(a, lines),
        &|a| draw_sweep(a, lines),
    )
}

/// The speed–frequency data: measured points of the open-loop twin and the closed form.
#[derive(Debug, Clone)]
pub struct SpeedFrequency {
    /// (f, measured speed), Hz, µm/s.
    pub measured: Vec<(f64, f64)>,
    /// (f, closed-form speed F(f) at the real field), Hz, µm/s.
    pub closed_form: Vec<(f64, f64)>,
    /// Step-out frequency at the field used, Hz.
    pub step_out_hz: f64,
    /// The field, mT.
    pub field_mt: f64,
}

fn draw_speed_frequency<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    d: &SpeedFrequency,
) -> Result<(), String> {
    root.fill(&WHITE).map_err(plot_err)?;
    let shade = RGBColor(255, 225, 225);
    let entries = vec![
        entry(
            format!("step-out law (docs/physics.md), {:.0} mT", d.field_mt),
            Swatch::Line(BLACK, LINE_PX),
        ),
        entry(
            "open-loop twin (measured)",
            Swatch::Dot(colour(super::style::PAPER_CONTROLLER)),
        ),
        entry(
            format!("step-out (f > {:.0} Hz)", d.step_out_hz),
            Swatch::Fill(shade),
        ),
    ];
    let strip = strip_height_px(&entries, FIG_W);
    let h = root.dim_in_pixel().1;
    let (top, legend) = root.split_vertically(h - strip);
    let fmax = d
        .measured
        .iter()
        .chain(&d.closed_form)
        .map(|p| p.0)
        .fold(1.0, f64::max);
    let vmax = nice_max(
        d.measured
            .iter()
            .chain(&d.closed_form)
            .map(|p| p.1)
            .fold(0.0, f64::max),
    );
    let mut chart = ChartBuilder::on(&top)
        .margin_top(12)
        .margin_right(24)
        .margin_left(24)
        .x_label_area_size(X_AREA_PX)
        .y_label_area_size(Y_AREA_PX)
        .build_cartesian_2d(0.0..fmax, 0.0..vmax)
        .map_err(plot_err)?;
    chart
        .draw_series(std::iter::once(Rectangle::new(
            [(d.step_out_hz, 0.0), (fmax, vmax)],
            shade.filled(),
        )))
        .map_err(plot_err)?;
    axes(&mut chart, "field frequency f (Hz)", "speed (µm/s)")?;
    chart
        .draw_series(LineSeries::new(
            d.closed_form.clone(),
            BLACK.stroke_width(LINE_PX),
        ))
        .map_err(plot_err)?;
    dashed(
        &mut chart,
        &[(d.step_out_hz, 0.0), (d.step_out_hz, vmax)],
        RGBColor(100, 100, 100),
        2,
    )?;
    let red = colour(super::style::PAPER_CONTROLLER);
    chart
        .draw_series(d.measured.iter().map(|&p| Circle::new(p, 9, red.filled())))
        .map_err(plot_err)?;
    draw_legend_strip(&legend, &entries)
}

/// `speed-frequency.{png,svg,pdf}`: the open-loop twin's speed against the field frequency,
/// the closed form F(f) beside it and the step-out region shaded.
pub fn plot_speed_frequency(dir: &Path, d: &SpeedFrequency) -> Result<(), CliError> {
    crate::plot::init_fonts();
    let size = (FIG_W, 850);
    save_both(
        dir,
        "speed-frequency",
        size,
        &|a| draw_speed_frequency(a, d),
        &|a| draw_speed_frequency(a, d),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_stats_and_histogram_by_hand() {
        let v = [1.0, 2.0, 3.0, 4.0, 5.0, 100.0];
        let b = box_stats(&v);
        // Quantiles by linear interpolation at (n − 1)·q: 2.25, 3.5, 4.75; IQR 2.5 → fence
        // 8.5, so the upper whisker is 5 and 100 is an outlier.
        assert_eq!((b.q1, b.median, b.q3), (2.25, 3.5, 4.75));
        assert_eq!((b.lo, b.hi), (1.0, 5.0));
        assert_eq!(histogram(&v, 0.0, 2.0, 4), vec![1, 2, 2, 1]);
    }
}
