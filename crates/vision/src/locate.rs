//! One frame, no history: segment, label, split touching blobs, measure, classify
//! (`helinav locate`, docs/design.md §5).

use helinav_core::ImageFrame;

use crate::blob::{Blob, measure};
use crate::classify::{Obstacle, robot_score};
use crate::components::{Component, Run, dark_runs, group_runs, label};
use crate::error::VisionError;
use crate::hull::{polygon_area, runs_hull};
use crate::moments::Moments;
use crate::params::VisionParams;
use crate::region::{PixelRect, View};
use crate::split::split_at_necks;
use crate::threshold::{Levels, estimate_levels, histogram};

/// Everything found in (a region of) one frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Detections {
    /// The levels used.
    pub levels: Levels,
    /// The processed rectangle, full-frame px.
    pub region: PixelRect,
    /// Every measured blob (parts of split regions included).
    pub blobs: Vec<Blob>,
    /// Robot score of each blob (`None`: not robot-like), see [`robot_score`].
    pub robot_scores: Vec<Option<f64>>,
    /// For each blob: a merged region that could not be split and may hide the robot.
    pub ambiguous: Vec<bool>,
}

/// The robot as one frame shows it (image frame, px; world from the calibration).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobotBlob {
    /// Sub-pixel centroid u, px.
    pub u: f64,
    /// Sub-pixel centroid v, px.
    pub v: f64,
    /// Centroid x in the world, µm.
    pub x_um: f64,
    /// Centroid y in the world, µm.
    pub y_um: f64,
    /// Body axis, rad, from +u toward −v, in (−π/2, π/2] (180° ambiguous).
    pub axis_rad: f64,
    /// Body length from the second moments, px.
    pub length_px: f64,
    /// Body width from the second moments, px.
    pub width_px: f64,
    /// Weighted area, px².
    pub area_px: f64,
    /// Match score in [0, 1], 0 = perfect (see [`robot_score`]).
    pub score: f64,
    /// It was separated from a blob it touched.
    pub separated: bool,
    /// It reaches the edge of the processed region.
    pub clipped: bool,
}

/// The result of [`locate`].
#[derive(Debug, Clone, PartialEq)]
pub struct Locate {
    /// The best robot match, or `None`.
    pub robot: Option<RobotBlob>,
    /// The other dark blobs (robot-like ones that lost to a better match included).
    pub obstacles: Vec<Obstacle>,
    /// How many blobs matched the robot's size and elongation.
    pub robot_candidates: usize,
    /// Some blob could hide the robot (see [`Obstacle::ambiguous`]).
    pub ambiguous: bool,
    /// The levels used.
    pub levels: Levels,
}

/// One measured blob with its robot score and ambiguity flag (`None`: nothing to measure).
type Measured = Option<(Blob, Option<f64>, bool)>;

/// Regions smaller than this (px) are processed on the calling thread whatever
/// [`VisionParams::threads`] says (a thread costs more than scanning them).
pub const PARALLEL_MIN_PX: u64 = 1 << 18;

/// Checks that a frame's window lies inside its sensor and is not empty.
pub fn check_frame(frame: &ImageFrame) -> Result<(), VisionError> {
    let (ox, oy) = frame.origin_px;
    let (w, h) = (frame.window.width(), frame.window.height());
    if w == 0 || h == 0 {
        return Err(VisionError::Corrupt("empty image window".into()));
    }
    if frame.bin() > 1 {
        return Err(VisionError::Corrupt(format!(
            "binned frame (k = {}): detect works on full-resolution pixels; re-express it \
             with binned::Unbinned first",
            frame.bin()
        )));
    }
    if ox as u64 + w as u64 > frame.width_px as u64 || oy as u64 + h as u64 > frame.height_px as u64
    {
        return Err(VisionError::Corrupt(format!(
            "window {w}×{h} at ({ox}, {oy}) exceeds the {}×{} sensor",
            frame.width_px, frame.height_px
        )));
    }
    if frame.window.as_raw().len() < w as usize * h as usize {
        return Err(VisionError::Corrupt(
            "image buffer shorter than its size".into(),
        ));
    }
    Ok(())
}

/// Estimates the levels of a view from a histogram of every k-th row (k ≤ 16, about 2·10⁵
/// samples or all rows of a small view) and
/// rejects unusable frames (mostly dark, no clear background).
pub fn frame_levels(view: &View, p: &VisionParams) -> Result<Levels, VisionError> {
    let r = view.rect();
    // Whole rows (contiguous, fast), every `step`-th: any blob ≥ `step` rows tall is sampled.
    let step = ((r.area() as f64 / 2.0e5).floor() as u32).clamp(1, 16);
    let h = histogram(view, step, 1);
    let levels = estimate_levels(&h, p.threshold, p.min_contrast, p.noise_sigmas);
    if levels.dark_fraction > p.max_dark_fraction {
        return Err(VisionError::Corrupt(format!(
            "{:.0} % of the frame is dark (limit max_dark_fraction = {:.0} %)",
            100.0 * levels.dark_fraction,
            100.0 * p.max_dark_fraction
        )));
    }
    if levels.background < p.min_contrast * 255.0 {
        return Err(VisionError::Corrupt(format!(
            "no bright background: level {:.1} is below min_contrast·255 = {:.1}",
            levels.background,
            p.min_contrast * 255.0
        )));
    }
    if levels.noise_sigma > p.max_noise * 255.0 {
        return Err(VisionError::Corrupt(format!(
            "no clear background: noise σ = {:.1} gray levels (limit max_noise = {:.1})",
            levels.noise_sigma,
            p.max_noise * 255.0
        )));
    }
    Ok(levels)
}

/// Segments and measures the blobs of `region` (full-frame px; `None` = the whole captured
/// window) of a frame. `levels`: reuse known levels (e.g. a calibration from the last full
/// frame) instead of estimating them from this region.
pub fn detect(
    frame: &ImageFrame,
    region: Option<PixelRect>,
    levels: Option<Levels>,
    p: &VisionParams,
) -> Result<Detections, VisionError> {
    check_frame(frame)?;
    let window = View::window(frame);
    let view = match region {
        Some(r) => window.sub(&r),
        None => window,
    };
    let rect = view.rect();
    let levels = match levels {
        Some(l) => l,
        None => frame_levels(&view, p)?,
    };
    let mut out = Detections {
        levels,
        region: rect,
        blobs: Vec::new(),
        robot_scores: Vec::new(),
        ambiguous: Vec::new(),
    };
    let Some(t) = levels.threshold else {
        return Ok(out);
    };
    if rect.is_empty() {
        return Ok(out);
    }
    let parts = split_touching(dark_components(&view, t, p), p);
    for (b, score, ambiguous) in measure_parts(&view, &parts, &levels, p)
        .into_iter()
        .flatten()
    {
        out.blobs.push(b);
        out.robot_scores.push(score);
        out.ambiguous.push(ambiguous);
    }
    Ok(out)
}

/// The connected regions of `view` darker than `t`. A large view (≥ [`PARALLEL_MIN_PX`]) has
/// its rows split between `p.threads` threads; the runs, concatenated in row order, are grouped
/// once.
fn dark_components(view: &View, t: u8, p: &VisionParams) -> Vec<Component> {
    let rect = view.rect();
    if !(p.threads > 1 && rect.area() >= PARALLEL_MIN_PX) {
        return label(view, t, p.min_blob_area_px);
    }
    let n = p.threads.min(rect.height as usize).max(1);
    let rows_per = (rect.height as usize).div_ceil(n) as u32;
    let chunks: Vec<Vec<Run>> = std::thread::scope(|sc| {
        let handles: Vec<_> = (0..n as u32)
            .map(|k| {
                let y0 = rect.y0 + k * rows_per;
                let y1 = (y0 + rows_per).min(rect.y1());
                let sub = view.sub(&PixelRect::new(
                    rect.x0,
                    y0,
                    rect.width,
                    y1.saturating_sub(y0),
                ));
                sc.spawn(move || {
                    if sub.rect().is_empty() {
                        Vec::new()
                    } else {
                        dark_runs(&sub, t)
                    }
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("run scan thread"))
            .collect()
    });
    let runs: Vec<Run> = chunks.concat();
    group_runs(&runs, &rect, p.min_blob_area_px)
}

/// One region to measure: a component, or a part of one split at its necks.
struct Part {
    /// Its dark pixels.
    runs: Vec<Run>,
    /// It was separated from a region it touched.
    separated: bool,
    /// Its component reaches the edge of the processed region.
    border: bool,
    /// A region that is not robot-like, large enough to contain the robot, and was not split
    /// (it may hide the robot: see [`Detections::ambiguous`]).
    unsplit_candidate: bool,
}

/// Splits the regions that are not robot-like but large enough to contain the robot at their
/// necks ([`split_at_necks`]); only a non-convex region can be two touching blobs, so a convex
/// one (a lone disc, a rectangle) skips the distance transform.
fn split_touching(comps: Vec<Component>, p: &VisionParams) -> Vec<Part> {
    let robot_area = p.robot_area_px();
    let neck = p.split_neck_frac * p.robot_width_px();
    let mut parts = Vec::new();
    for c in comps {
        let bm = Moments::of_runs(&c.runs);
        let robot_like = bm
            .axis_lengths(0.0)
            .and_then(|(l, w)| robot_score(bm.m00, l, w, p))
            .is_some();
        let whole = |runs, unsplit_candidate| Part {
            runs,
            separated: false,
            border: c.touches_border,
            unsplit_candidate,
        };
        if !robot_like && (c.pixel_count as f64) >= 0.5 * robot_area {
            let hull_area = polygon_area(&runs_hull(&c.runs));
            let solidity = if hull_area > 0.0 {
                c.pixel_count as f64 / hull_area
            } else {
                1.0
            };
            let split = if solidity < p.ambiguous_solidity {
                split_at_necks(&c.runs, neck, p.min_blob_area_px)
            } else {
                None
            };
            if let Some(split) = split {
                for s in split {
                    parts.push(Part {
                        runs: s,
                        separated: true,
                        border: c.touches_border,
                        unsplit_candidate: false,
                    });
                }
                continue;
            }
            parts.push(whole(c.runs, true));
        } else {
            parts.push(whole(c.runs, false));
        }
    }
    parts
}

/// The bounding box of each part, for the neighbour search.
fn part_boxes(parts: &[Part]) -> Vec<PixelRect> {
    parts
        .iter()
        .map(|part| {
            let runs = &part.runs;
            let x0 = runs.iter().map(|r| r.x0).min().unwrap_or(0);
            let x1 = runs.iter().map(|r| r.x1).max().unwrap_or(0);
            let y0 = runs.first().map(|r| r.y).unwrap_or(0);
            let y1 = runs.last().map(|r| r.y + 1).unwrap_or(0);
            PixelRect::new(x0, y0, x1 - x0, y1 - y0)
        })
        .collect()
}

/// Measures every part ([`measure`], with the parts within reach of its ring as neighbours)
/// and scores it, in part order. Many parts of a large view are dealt round-robin to
/// `p.threads` threads and the results put back in part order.
fn measure_parts(view: &View, parts: &[Part], levels: &Levels, p: &VisionParams) -> Vec<Measured> {
    let boxes = part_boxes(parts);
    let reach = 2 * p.ring_px;
    let blur_var = p.blur_sigma_px * p.blur_sigma_px;
    // Each blob's neighbours from a spatial hash of the grown boxes (near-linear in the blob
    // count; the same set, in the same order, as comparing every pair).
    let grown: Vec<PixelRect> = boxes.iter().map(|b| b.expand(1)).collect();
    let index = crate::box_index::BoxIndex::new(&grown);
    let measure_one = |i: usize| -> Measured {
        let zone = boxes[i].expand(reach + 1);
        let others: Vec<&[Run]> = index
            .overlapping(&zone)
            .into_iter()
            .filter(|&j| j != i)
            .map(|j| parts[j].runs.as_slice())
            .collect();
        let part = &parts[i];
        let mut b = measure(
            view,
            part.runs.clone(),
            &others,
            levels,
            p.ring_px,
            blur_var,
            part.border,
        )?;
        b.separated = part.separated;
        let score = robot_score(b.area_px, b.length_px, b.width_px, p);
        let ambiguous =
            score.is_none() && part.unsplit_candidate && b.solidity < p.ambiguous_solidity;
        Some((b, score, ambiguous))
    };
    if !(p.threads > 1 && parts.len() > 1 && view.rect().area() >= PARALLEL_MIN_PX) {
        return (0..parts.len()).map(measure_one).collect();
    }
    let n = p.threads.min(parts.len());
    let mut slots: Vec<Measured> = vec![None; parts.len()];
    let results: Vec<Vec<(usize, Measured)>> = std::thread::scope(|sc| {
        let handles: Vec<_> = (0..n)
            .map(|k| {
                let f = &measure_one;
                let len = parts.len();
                sc.spawn(move || (k..len).step_by(n).map(|i| (i, f(i))).collect::<Vec<_>>())
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("measure thread"))
            .collect()
    });
    for (i, r) in results.into_iter().flatten() {
        slots[i] = r;
    }
    slots
}

/// The robot's description from a blob and the calibration.
pub fn robot_blob(b: &Blob, score: f64, frame_height_px: u32, p: &VisionParams) -> RobotBlob {
    let cal = p.calibration(frame_height_px);
    let [x_um, y_um] = cal.image_to_world(b.u, b.v);
    RobotBlob {
        u: b.u,
        v: b.v,
        x_um,
        y_um,
        axis_rad: b.axis_rad,
        length_px: b.length_px,
        width_px: b.width_px,
        area_px: b.area_px,
        score,
        separated: b.separated,
        clipped: b.touches_border,
    }
}

/// Robot pose and obstacles in one frame, without history (docs/design.md §5 `locate`): the robot
/// is the blob that best matches its size and elongation; every other blob is an obstacle.
/// Errors: invalid parameters, or a corrupt frame.
///
/// A binned frame is processed at its own resolution ([`crate::binned`]) and reported in
/// full-frame pixels.
pub fn locate(frame: &ImageFrame, p: &VisionParams) -> Result<Locate, VisionError> {
    p.validate()?;
    if frame.bin() > 1 {
        let ub = crate::binned::Unbinned::of(frame, p);
        let mut l = locate(&ub.frame, &ub.params)?;
        let kf = ub.k as f64;
        if let Some(r) = &mut l.robot {
            (r.u, r.v) = ub.to_full_px(r.u, r.v);
            r.length_px *= kf;
            r.width_px *= kf;
            r.area_px *= kf * kf;
        }
        l.obstacles = l.obstacles.iter().map(|o| ub.obstacle_to_full(o)).collect();
        return Ok(l);
    }
    let d = detect(frame, None, None, p)?;
    let best = d
        .robot_scores
        .iter()
        .enumerate()
        .filter_map(|(i, s)| s.map(|s| (i, s)))
        .min_by(|a, b| a.1.total_cmp(&b.1));
    let robot = best.map(|(i, s)| robot_blob(&d.blobs[i], s, frame.height_px, p));
    let obstacles = d
        .blobs
        .iter()
        .enumerate()
        .filter(|(i, _)| best.is_none_or(|(k, _)| k != *i))
        .map(|(i, b)| Obstacle::from_blob(b, d.ambiguous[i]))
        .collect();
    Ok(Locate {
        robot,
        obstacles,
        robot_candidates: d.robot_scores.iter().filter(|s| s.is_some()).count(),
        ambiguous: d.ambiguous.iter().any(|&a| a),
        levels: d.levels,
    })
}
