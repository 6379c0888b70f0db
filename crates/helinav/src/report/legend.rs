//! Legends that never cover data: a box placed in an empty corner of the plot area
//! ([`empty_corner`]) or, when every corner holds data, in a strip outside the axes. The box
//! is drawn by hand ([`draw_legend_box`]) so that its size is known before it is placed.

use super::style::{FONT_PX, LINE_PX};
use plotters::coord::Shift;
use plotters::prelude::*;

/// An axis-aligned rectangle [x0, y0, x1, y1] (x0 ≤ x1, y0 ≤ y1), in whatever units the caller
/// uses (data units or pixels).
pub type Rect = [f64; 4];

/// True when `p` lies inside `r` (boundary included).
pub fn contains(r: &Rect, p: [f64; 2]) -> bool {
    p[0] >= r[0] && p[0] <= r[2] && p[1] >= r[1] && p[1] <= r[3]
}

/// The first of the four corners of `area` (upper right, upper left, lower right, lower left:
/// y up) where a `size` = [w, h] box, inset by `margin`, holds none of `points`; `None` when
/// the box does not fit or every corner holds a point.
pub fn empty_corner(area: &Rect, size: [f64; 2], margin: f64, points: &[[f64; 2]]) -> Option<Rect> {
    let [x0, y0, x1, y1] = *area;
    let [w, h] = size;
    if w + 2.0 * margin > x1 - x0 || h + 2.0 * margin > y1 - y0 {
        return None;
    }
    let (l, r) = (x0 + margin, x1 - margin - w);
    let (b, t) = (y0 + margin, y1 - margin - h);
    [(r, t), (l, t), (r, b), (l, b)]
        .into_iter()
        .map(|(x, y)| [x, y, x + w, y + h])
        .find(|c| !points.iter().any(|&p| contains(c, p)))
}

/// What a legend entry shows beside its label.
#[derive(Debug, Clone, Copy)]
pub enum Swatch {
    /// A line of this colour and width, px.
    Line(RGBColor, u32),
    /// A dashed line.
    Dashed(RGBColor),
    /// A filled square.
    Fill(RGBColor),
    /// A filled circle.
    Dot(RGBColor),
    /// A cross.
    Cross(RGBColor),
}

/// One legend entry.
#[derive(Debug, Clone)]
pub struct Entry {
    /// Its label.
    pub label: String,
    /// Its swatch.
    pub swatch: Swatch,
}

/// An entry.
pub fn entry(label: impl Into<String>, swatch: Swatch) -> Entry {
    Entry {
        label: label.into(),
        swatch,
    }
}

const SWATCH_PX: i32 = 60;

fn row_px(font: u32) -> i32 {
    (font as f64 * 1.3).round() as i32
}

/// The width of a label at `font` px (DejaVu Sans averages ≈ 0.56 em per character).
fn text_px(s: &str, font: u32) -> i32 {
    (s.chars().count() as f64 * 0.56 * font as f64).ceil() as i32
}

/// The size of a legend box of `entries` in `columns` columns, px.
pub fn legend_size_px(entries: &[Entry], columns: usize, font: u32) -> (i32, i32) {
    let columns = columns.max(1);
    let rows = entries.len().div_ceil(columns) as i32;
    let col_w = entries
        .iter()
        .map(|e| text_px(&e.label, font))
        .max()
        .unwrap_or(0)
        + SWATCH_PX
        + 24;
    (col_w * columns as i32 + 12, rows * row_px(font) + 12)
}

fn swatch<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    s: Swatch,
    x: i32,
    y: i32,
) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| format!("plot: {e}");
    let (a, b) = ((x, y), (x + SWATCH_PX - 10, y));
    match s {
        Swatch::Line(c, w) => area.draw(&PathElement::new(vec![a, b], c.stroke_width(w))),
        Swatch::Dashed(c) => {
            for k in 0..3 {
                let x0 = x + k * 18;
                area.draw(&PathElement::new(
                    vec![(x0, y), (x0 + 10, y)],
                    c.stroke_width(LINE_PX),
                ))
                .map_err(e)?;
            }
            Ok(())
        }
        Swatch::Fill(c) => area.draw(&Rectangle::new(
            [(x + 8, y - 12), (x + SWATCH_PX - 18, y + 12)],
            c.filled(),
        )),
        Swatch::Dot(c) => area.draw(&Circle::new((x + 25, y), 11, c.filled())),
        Swatch::Cross(c) => area.draw(&Cross::new((x + 25, y), 12, c.stroke_width(5))),
    }
    .map_err(e)
}

/// Draws a legend box with its top-left corner at `at` (px of `area`), in `columns` columns.
pub fn draw_legend_box<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    at: (i32, i32),
    entries: &[Entry],
    columns: usize,
    font: u32,
) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| format!("plot: {e}");
    let columns = columns.max(1);
    let (w, h) = legend_size_px(entries, columns, font);
    area.draw(&Rectangle::new(
        [at, (at.0 + w, at.1 + h)],
        WHITE.mix(0.9).filled(),
    ))
    .map_err(e)?;
    area.draw(&Rectangle::new(
        [at, (at.0 + w, at.1 + h)],
        BLACK.mix(0.4).stroke_width(2),
    ))
    .map_err(e)?;
    let col_w = (w - 12) / columns as i32;
    for (i, en) in entries.iter().enumerate() {
        let (c, r) = ((i % columns) as i32, (i / columns) as i32);
        let x = at.0 + 8 + c * col_w;
        let y = at.1 + 6 + r * row_px(font) + row_px(font) / 2;
        swatch(area, en.swatch, x, y)?;
        area.draw(&Text::new(
            en.label.clone(),
            (x + SWATCH_PX, y - font as i32 / 2 - 2),
            ("sans-serif", font).into_font(),
        ))
        .map_err(e)?;
    }
    Ok(())
}

/// Draws `entries` as a strip filling `area` (outside the axes), in as many columns as fit.
pub fn draw_legend_strip<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[Entry],
) -> Result<(), String> {
    let (w, _) = area.dim_in_pixel();
    let mut columns = entries.len().max(1);
    while columns > 1 && legend_size_px(entries, columns, FONT_PX).0 > w as i32 - 10 {
        columns -= 1;
    }
    let (lw, _) = legend_size_px(entries, columns, FONT_PX);
    let x = ((w as i32 - lw) / 2).max(0);
    draw_legend_box(area, (x, 4), entries, columns, FONT_PX)
}

/// The strip height `entries` need across `width` px.
pub fn strip_height_px(entries: &[Entry], width: u32) -> u32 {
    let mut columns = entries.len().max(1);
    while columns > 1 && legend_size_px(entries, columns, FONT_PX).0 > width as i32 - 10 {
        columns -= 1;
    }
    legend_size_px(entries, columns, FONT_PX).1 as u32 + 10
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig { cases: 400, rng_seed: proptest::test_runner::RngSeed::Fixed(7), ..ProptestConfig::default() })]
        /// Whatever the data, a returned box lies inside the area and holds no data point;
        /// `None` only when every corner box holds a point (or the box cannot fit).
        #[test]
        fn the_legend_box_never_covers_a_data_point(
            pts in proptest::collection::vec((0.0f64..100.0, 0.0f64..60.0), 0..60),
            w in 5.0f64..60.0,
            h in 5.0f64..40.0,
        ) {
            let area = [0.0, 0.0, 100.0, 60.0];
            let points: Vec<[f64; 2]> = pts.iter().map(|&(x, y)| [x, y]).collect();
            match empty_corner(&area, [w, h], 2.0, &points) {
                Some(r) => {
                    prop_assert!(r[0] >= 0.0 && r[1] >= 0.0 && r[2] <= 100.0 && r[3] <= 60.0);
                    prop_assert!((r[2] - r[0] - w).abs() < 1e-9 && (r[3] - r[1] - h).abs() < 1e-9);
                    for p in &points {
                        prop_assert!(!contains(&r, *p), "{p:?} in {r:?}");
                    }
                }
                None => {
                    // Brute force over the four corners: each holds a point, or nothing fits.
                    let fits = w + 4.0 <= 100.0 && h + 4.0 <= 60.0;
                    if fits {
                        for (x, y) in [(2.0, 2.0), (98.0 - w, 2.0), (2.0, 58.0 - h), (98.0 - w, 58.0 - h)] {
                            let c = [x, y, x + w, y + h];
                            prop_assert!(points.iter().any(|p| contains(&c, *p)));
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn prefers_the_upper_right_and_moves_away_from_data() {
        let area = [0.0, 0.0, 10.0, 10.0];
        assert_eq!(
            empty_corner(&area, [2.0, 2.0], 0.5, &[]),
            Some([7.5, 7.5, 9.5, 9.5])
        );
        // A point in the upper right: the upper left is next.
        let r = empty_corner(&area, [2.0, 2.0], 0.5, &[[8.0, 8.0]]).unwrap();
        assert_eq!(r, [0.5, 7.5, 2.5, 9.5]);
    }
}
