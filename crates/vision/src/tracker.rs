//! Tracking the robot across frames: predict (constant velocity), search a region of
//! interest around the prediction (the full frame when lost, and every `full_frame_every`
//! frames), reject outliers (a jump larger than the robot can make since the last accepted
//! measurement), report lost and corrupt frames without inventing a pose, estimate the
//! velocity (least squares over the last accepted positions) and resolve the body axis'
//! 180° ambiguity from the motion direction (the robot swims forward along its axis).
//!
//! # What the camera captures
//! [`Tracker::capture_request`] chooses the coming capture from the track alone (never from
//! the truth, `docs/design.md` §3.10), by the [`crate::params::CapturePolicy`]: a full frame
//! without a track, a window around the predicted position, and periodic binned full-frame
//! scans for obstacles. The tracker processes whatever frame arrives: with latency the
//! frame in hand was requested frames ago, so a window is searched around the prediction at
//! the frame's own capture time, clipped to what the window holds, and the whole window is
//! searched when the robot is not whole there.
//!
//! # Binned frames
//! A binned scan is processed whole at its own resolution ([`crate::binned`]) for the
//! obstacles. The robot's pose is **not** taken from it while the track is fresh (the last
//! frame gave a measurement): its blob (the robot-like blob nearest the prediction, within
//! the gate) is left out of the obstacles and the frame reports [`TrackStatus::Scan`]; the
//! controller coasts one frame. When the robot was missed in the previous frame, or no track
//! is held, the binned pose is accepted (nothing better: k× coarser, yet within the gate).
//!
//! # Obstacles
//! Every processed region yields world-frame obstacles ([`TrackResult::seen`], the robot's
//! blob excluded, window-edge clipping marked) that feed the owned [`ObstacleTracker`].

use std::collections::VecDeque;
use std::f64::consts::PI;

use helinav_core::{Calibration, CaptureRequest, Frame, FrameContent, ImageFrame, wrap_angle};

use crate::binned::Unbinned;
use crate::classify::Obstacle;
use crate::error::VisionError;
use crate::locate::{Detections, RobotBlob, detect, robot_blob};
use crate::obstacle_tracks::{ObstacleTracker, SeenObstacle, TrackEvents};
use crate::params::VisionParams;
use crate::region::PixelRect;
use crate::threshold::Levels;

/// What happened to the robot in one frame.
#[derive(Debug, Clone, PartialEq)]
pub enum TrackStatus {
    /// Found by a full-frame search without a prior track (first frame, or after a loss).
    Acquired,
    /// A measurement consistent with the track was accepted.
    Tracked,
    /// The frame was lost (no image): nothing measured.
    FrameLost,
    /// The frame is unusable (why): nothing measured.
    Corrupt(String),
    /// Robot-like blobs were seen, but the nearest is further from the prediction than the
    /// robot can move: rejected.
    Outlier {
        /// Distance from the prediction to the nearest candidate, µm.
        jump_um: f64,
        /// The gate it exceeded, µm.
        gate_um: f64,
    },
    /// The predicted position lies in a merged blob that could not be split (the robot
    /// touching an obstacle): no pose reported.
    Ambiguous,
    /// No robot-like blob anywhere in the frame.
    NotFound,
    /// A binned scan while the track is fresh: the robot's blob was seen near the prediction
    /// but not measured (the scan is for obstacles; see the module documentation).
    Scan,
}

/// The robot's estimated state after a frame with an accepted measurement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobotEstimate {
    /// Measured centroid, world µm.
    pub position_um: [f64; 2],
    /// Body heading, rad, (−π, π] (world; equal to the image heading, docs/design.md §2).
    pub heading_rad: f64,
    /// The 180° ambiguity is resolved (from the motion, or carried from an earlier frame).
    pub heading_resolved: bool,
    /// Body axis, rad, (−π/2, π/2], as measured.
    pub axis_rad: f64,
    /// Velocity over ground, µm/s (least squares over the recent accepted positions).
    pub velocity_um_s: [f64; 2],
    /// The velocity rests on at least three positions.
    pub velocity_valid: bool,
    /// Centroid u, px.
    pub u: f64,
    /// Centroid v, px.
    pub v: f64,
    /// Body length, px (0 for a pose-only measurement).
    pub length_px: f64,
    /// Body width, px (0 for a pose-only measurement).
    pub width_px: f64,
    /// It was separated from a blob it touched.
    pub separated: bool,
}

/// The tracker's answer for one frame.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackResult {
    /// The frame's index.
    pub index: u64,
    /// The frame's capture time, s.
    pub t_s: f64,
    /// The robot, when this frame measured it (never a prediction).
    pub robot: Option<RobotEstimate>,
    /// Obstacles seen in the processed region, full-frame px (binned frames mapped back).
    pub obstacles: Vec<Obstacle>,
    /// The same obstacles in the world frame, the robot's own blob (and any robot-like blob
    /// at the prediction) left out, window-edge clipping marked.
    pub seen: Vec<SeenObstacle>,
    /// The processed region in the world, `[x_min, y_min, x_max, y_max]` µm (`None` for lost,
    /// corrupt and pose-only frames): where an obstacle's absence means something.
    pub region_um: Option<[f64; 4]>,
    /// The frame's binning (1 = full resolution).
    pub binning: u32,
    /// What this frame changed in the obstacle tracks.
    pub obstacle_events: TrackEvents,
    /// What happened.
    pub status: TrackStatus,
    /// The processed region, full-frame px (`None` for lost and pose-only frames).
    pub region: Option<PixelRect>,
    /// The whole captured window was processed (fresh obstacles everywhere).
    pub full_frame: bool,
    /// Where the track predicted the robot, world µm (before this frame's measurement).
    pub predicted_um: Option<[f64; 2]>,
    /// Consecutive frames without an accepted measurement, this one included.
    pub missed: u32,
}

/// Counts over the tracker's life.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct TrackerStats {
    /// Frames processed.
    pub frames: u64,
    /// Frames with an accepted measurement.
    pub accepted: u64,
    /// Lost frames.
    pub lost: u64,
    /// Corrupt frames.
    pub corrupt: u64,
    /// Rejected outliers.
    pub outliers: u64,
    /// Frames where the robot was not found or was ambiguous.
    pub not_found: u64,
    /// Frames processed in full (not a region of interest).
    pub full_frames: u64,
    /// Tracks dropped after `max_missed` misses.
    pub tracks_dropped: u64,
    /// Binned frames processed.
    pub scans: u64,
}

#[derive(Debug, Clone)]
struct Track {
    history: VecDeque<(f64, [f64; 2])>,
    heading_rad: f64,
    heading_resolved: bool,
    velocity_um_s: [f64; 2],
    velocity_valid: bool,
}

impl Track {
    fn last(&self) -> (f64, [f64; 2]) {
        *self.history.back().expect("a track has a position")
    }

    fn predict(&self, t_s: f64) -> [f64; 2] {
        let (t0, p) = self.last();
        let dt = (t_s - t0).max(0.0);
        if self.velocity_valid {
            [
                p[0] + self.velocity_um_s[0] * dt,
                p[1] + self.velocity_um_s[1] * dt,
            ]
        } else {
            p
        }
    }
}

/// Least-squares slope of x(t) and y(t); `None` with fewer than two distinct times.
fn fit_velocity(h: &VecDeque<(f64, [f64; 2])>) -> Option<[f64; 2]> {
    let n = h.len() as f64;
    if h.len() < 2 {
        return None;
    }
    let tm = h.iter().map(|e| e.0).sum::<f64>() / n;
    let xm = h.iter().map(|e| e.1[0]).sum::<f64>() / n;
    let ym = h.iter().map(|e| e.1[1]).sum::<f64>() / n;
    let (mut stt, mut stx, mut sty) = (0.0, 0.0, 0.0);
    for (t, p) in h {
        let dt = t - tm;
        stt += dt * dt;
        stx += dt * (p[0] - xm);
        sty += dt * (p[1] - ym);
    }
    if stt <= 1e-12 {
        None
    } else {
        Some([stx / stt, sty / stt])
    }
}

/// Of the two headings of an axis (a and a + π), the one closest to `reference`.
fn closest_heading(axis_rad: f64, reference: f64) -> f64 {
    let a = wrap_angle(axis_rad);
    let b = wrap_angle(axis_rad + PI);
    if wrap_angle(a - reference).abs() <= wrap_angle(b - reference).abs() {
        a
    } else {
        b
    }
}

/// A measurement before acceptance: world position, axis and the image description.
#[derive(Debug, Clone, Copy)]
struct Measurement {
    position_um: [f64; 2],
    axis_rad: f64,
    /// Heading already resolved by the sensor (pose frames).
    heading_rad: Option<f64>,
    blob: Option<RobotBlob>,
}

/// The robot tracker (see the module documentation).
#[derive(Debug, Clone)]
pub struct Tracker {
    params: VisionParams,
    track: Option<Track>,
    missed: u32,
    since_full: u32,
    levels: Option<Levels>,
    stats: TrackerStats,
    obstacles: ObstacleTracker,
    /// Where the robot was put, and how far from there the first acquisition may look (see
    /// [`Tracker::set_start_hint`]).
    start_hint: Option<([f64; 2], f64)>,
}

impl Tracker {
    /// A tracker with validated parameters.
    pub fn new(params: VisionParams) -> Result<Tracker, VisionError> {
        params.validate()?;
        let obstacles = ObstacleTracker::new(params.obstacle_tracks)?;
        Ok(Tracker {
            params,
            track: None,
            missed: 0,
            since_full: 0,
            levels: None,
            stats: TrackerStats::default(),
            obstacles,
            start_hint: None,
        })
    }

    /// The robot was put at `at_um` (world µm, the task's start): until the first acquisition,
    /// only robot-like blobs within `radius_um` of it are taken for the robot, so that an
    /// obstacle that looks like the robot elsewhere in the dish is never acquired instead.
    /// Without a hint (or after the first acquisition) the best-scoring blob is taken.
    pub fn set_start_hint(&mut self, at_um: [f64; 2], radius_um: f64) {
        self.start_hint = Some((at_um, radius_um));
    }

    /// Is the world point `w` acceptable for a first acquisition (see [`Self::set_start_hint`])?
    fn near_start(&self, w: [f64; 2]) -> bool {
        self.start_hint
            .is_none_or(|(c, r)| (w[0] - c[0]).hypot(w[1] - c[1]) <= r)
    }

    /// The obstacle tracks built from the frames so far.
    pub fn obstacle_tracker(&self) -> &ObstacleTracker {
        &self.obstacles
    }

    /// The capture to request for the coming frame, captured at `next_t_s` (s; e.g. the
    /// plant's clock plus one camera period), by the [`crate::params::CapturePolicy`]:
    /// - no track, or no background calibration yet: [`CaptureRequest::Full`];
    /// - every `scan_every_frames`-th processed frame: a full frame binned `scan_binning`;
    /// - otherwise a window around the position predicted at `next_t_s`, half-size
    ///   robot_length/2 + `roi_margin_um` + the outlier gate at `next_t_s`
    ///   (`max_speed_um_s`·Δt + `gate_um`), stretched over the predicted boxes (+ margin) of
    ///   confirmed moving obstacle tracks within `moving_reach_um`.
    ///
    /// Only the track and the obstacle tracks are used (nothing from the plant's truth).
    pub fn capture_request(&self, next_t_s: f64) -> CaptureRequest {
        let p = &self.params;
        let c = &p.capture;
        let Some(tr) = &self.track else {
            return CaptureRequest::Full;
        };
        if self.levels.is_none() || !next_t_s.is_finite() {
            return CaptureRequest::Full;
        }
        if c.scan_every_frames > 0 && self.stats.frames.is_multiple_of(c.scan_every_frames as u64) {
            return match c.scan_binning {
                1 => CaptureRequest::Full,
                k => CaptureRequest::Binned { factor: k },
            };
        }
        let pred = tr.predict(next_t_s);
        let half = 0.5 * p.robot_length_um + c.roi_margin_um + self.gate_um(next_t_s);
        let mut b = [
            pred[0] - half,
            pred[1] - half,
            pred[0] + half,
            pred[1] + half,
        ];
        if c.moving_reach_um > 0.0 {
            let robot_box = b;
            for o in self.obstacles.confirmed().filter(|o| o.moving) {
                let sb = o.predicted_shape(next_t_s).bbox();
                let gap_x = (sb[0] - robot_box[2]).max(robot_box[0] - sb[2]).max(0.0);
                let gap_y = (sb[1] - robot_box[3]).max(robot_box[1] - sb[3]).max(0.0);
                if gap_x.hypot(gap_y) <= c.moving_reach_um {
                    let m = c.roi_margin_um;
                    b = [
                        b[0].min(sb[0] - m),
                        b[1].min(sb[1] - m),
                        b[2].max(sb[2] + m),
                        b[3].max(sb[3] + m),
                    ];
                }
            }
        }
        window_of_box(&p.calibration(p.sensor_height_px), b)
    }

    /// The parameters.
    pub fn params(&self) -> &VisionParams {
        &self.params
    }

    /// Counts so far.
    pub fn stats(&self) -> TrackerStats {
        self.stats
    }

    /// True while a track is held.
    pub fn is_tracking(&self) -> bool {
        self.track.is_some()
    }

    /// Forgets the track and the background calibration.
    pub fn reset(&mut self) {
        self.track = None;
        self.missed = 0;
        self.since_full = 0;
        self.levels = None;
    }

    fn gate_um(&self, t_s: f64) -> f64 {
        let dt = match &self.track {
            Some(tr) => (t_s - tr.last().0).max(0.0),
            None => 0.0,
        };
        self.params.max_speed_um_s * dt + self.params.gate_um
    }

    /// Processes one frame: the robot's track, then the obstacle tracks.
    pub fn update(&mut self, frame: &Frame) -> TrackResult {
        let mut res = self.update_robot(frame);
        res.obstacle_events = self.obstacles.update(&res);
        res
    }

    fn update_robot(&mut self, frame: &Frame) -> TrackResult {
        self.stats.frames += 1;
        let predicted_um = self.track.as_ref().map(|tr| tr.predict(frame.t_s));
        let mut res = TrackResult {
            index: frame.index,
            t_s: frame.t_s,
            robot: None,
            obstacles: Vec::new(),
            seen: Vec::new(),
            region_um: None,
            binning: 1,
            obstacle_events: TrackEvents::default(),
            status: TrackStatus::NotFound,
            region: None,
            full_frame: false,
            predicted_um,
            missed: 0,
        };
        if !frame.t_s.is_finite() {
            res.status = TrackStatus::Corrupt("non-finite time stamp".into());
            self.stats.corrupt += 1;
            return self.miss(res);
        }
        if let Some(tr) = &self.track
            && frame.t_s <= tr.last().0
        {
            res.status = TrackStatus::Corrupt(format!(
                "time stamp {} s not after the last accepted frame's {} s",
                frame.t_s,
                tr.last().0
            ));
            self.stats.corrupt += 1;
            return self.miss(res);
        }
        match &frame.content {
            FrameContent::Lost => {
                res.status = TrackStatus::FrameLost;
                self.stats.lost += 1;
                self.miss(res)
            }
            FrameContent::Pose(pm) => {
                let finite =
                    pm.x_um.is_finite() && pm.y_um.is_finite() && pm.heading_rad.is_finite();
                if !finite {
                    res.status = TrackStatus::Corrupt("non-finite pose measurement".into());
                    self.stats.corrupt += 1;
                    return self.miss(res);
                }
                let m = Measurement {
                    position_um: [pm.x_um, pm.y_um],
                    axis_rad: axis_of(pm.heading_rad),
                    heading_rad: Some(wrap_angle(pm.heading_rad)),
                    blob: None,
                };
                self.gate_and_accept(frame.t_s, m, 1, res)
            }
            FrameContent::Image(img) => self.update_image(frame.t_s, img, res),
        }
    }

    fn update_image(&mut self, t_s: f64, img: &ImageFrame, res: TrackResult) -> TrackResult {
        if img.bin() > 1 {
            return self.update_binned(t_s, img, res);
        }
        self.update_unbinned(t_s, img, res)
    }

    fn update_unbinned(&mut self, t_s: f64, img: &ImageFrame, mut res: TrackResult) -> TrackResult {
        let p = &self.params;
        let roi = match (&self.track, self.levels, res.predicted_um) {
            (Some(_), Some(_), Some(pred))
                if p.full_frame_every == 0 || self.since_full + 1 < p.full_frame_every =>
            {
                let cal = p.calibration(img.height_px);
                let (pu, pv) = cal.world_to_image(pred);
                let jump_px = self.gate_um(t_s) / p.pixel_um;
                let half = 0.5 * p.robot_length_px() + p.roi_margin_px as f64 + jump_px;
                let window = PixelRect::new(
                    img.origin_px.0,
                    img.origin_px.1,
                    img.window.width(),
                    img.window.height(),
                );
                Some(PixelRect::around(pu, pv, half, half, &window))
            }
            _ => None,
        };
        let mut full = roi.is_none();
        let mut det = match roi {
            Some(r) => detect(img, Some(r), self.levels, &self.params),
            None => detect(img, None, None, &self.params),
        };
        // In a region of interest: fall back to the full frame when the robot is not there
        // whole (not found, or clipped by the region's edge).
        if let (Some(_), Ok(d)) = (roi, &det) {
            let whole = self
                .pick(d, res.predicted_um, t_s, img.height_px)
                .is_some_and(|(i, _)| !d.blobs[i].touches_border);
            if !whole {
                full = true;
                det = detect(img, None, None, &self.params);
            }
        }
        let det = match det {
            Ok(d) => d,
            Err(e) => {
                res.status = TrackStatus::Corrupt(e.to_string());
                self.stats.corrupt += 1;
                return self.miss(res);
            }
        };
        res.region = Some(det.region);
        res.full_frame = full;
        if full {
            self.levels = Some(det.levels);
            self.since_full = 0;
            self.stats.full_frames += 1;
        } else {
            self.since_full += 1;
        }
        let picked = self.pick(&det, res.predicted_um, t_s, img.height_px);
        let kept: Vec<(Obstacle, bool)> = det
            .blobs
            .iter()
            .enumerate()
            .filter(|(i, _)| picked.is_none_or(|(k, _)| k != *i))
            .map(|(i, b)| {
                (
                    Obstacle::from_blob(b, det.ambiguous[i]),
                    det.robot_scores[i].is_some(),
                )
            })
            .collect();
        self.fill_obstacles(&mut res, kept, det.region, img, t_s, 1);
        let Some((i, score)) = picked else {
            // Why nothing: candidates beyond the gate, an ambiguous merge, or nothing.
            res.status = self.explain_miss(&det, res.predicted_um, t_s, img.height_px);
            match res.status {
                TrackStatus::Outlier { .. } => self.stats.outliers += 1,
                _ => self.stats.not_found += 1,
            }
            return self.miss(res);
        };
        let rb = robot_blob(&det.blobs[i], score, img.height_px, &self.params);
        let m = Measurement {
            position_um: [rb.x_um, rb.y_um],
            axis_rad: rb.axis_rad,
            heading_rad: None,
            blob: Some(rb),
        };
        let acquired = self.track.is_none();
        let mut res = self.accept(t_s, m, res);
        if acquired {
            res.status = TrackStatus::Acquired;
        }
        res
    }

    /// A binned frame: processed whole at its own resolution (see the module documentation).
    fn update_binned(&mut self, t_s: f64, img: &ImageFrame, mut res: TrackResult) -> TrackResult {
        let ub = Unbinned::of(img, &self.params);
        let k = ub.k;
        res.binning = k;
        self.stats.scans += 1;
        let det = match detect(&ub.frame, None, None, &ub.params) {
            Ok(d) => d,
            Err(e) => {
                res.status = TrackStatus::Corrupt(e.to_string());
                self.stats.corrupt += 1;
                return self.miss(res);
            }
        };
        let (cx, cy, cw, ch) = img.covered_px();
        let region = PixelRect::new(cx, cy, cw, ch);
        res.region = Some(region);
        res.full_frame = true;
        // The robot: the robot-like blob nearest the prediction within the gate (plus one
        // binned pixel), or the best match without a track.
        let cal_v = ub.params.calibration(ub.frame.height_px);
        let slop = k as f64 * self.params.pixel_um;
        let picked = match res.predicted_um {
            Some(pred) => {
                let gate = self.gate_um(t_s) + slop;
                det.robot_scores
                    .iter()
                    .enumerate()
                    .filter_map(|(i, s)| s.map(|s| (i, s)))
                    .map(|(i, s)| {
                        let w = cal_v.image_to_world(det.blobs[i].u, det.blobs[i].v);
                        (i, s, (w[0] - pred[0]).hypot(w[1] - pred[1]))
                    })
                    .filter(|c| c.2 <= gate)
                    .min_by(|a, b| a.2.total_cmp(&b.2))
                    .map(|(i, s, _)| (i, s))
            }
            None => det
                .robot_scores
                .iter()
                .enumerate()
                .filter_map(|(i, s)| s.map(|s| (i, s)))
                .filter(|&(i, _)| {
                    self.near_start(cal_v.image_to_world(det.blobs[i].u, det.blobs[i].v))
                })
                .min_by(|a, b| a.1.total_cmp(&b.1)),
        };
        let kept: Vec<(Obstacle, bool)> = det
            .blobs
            .iter()
            .enumerate()
            .filter(|(i, _)| picked.is_none_or(|(j, _)| j != *i))
            .map(|(i, b)| {
                (
                    ub.obstacle_to_full(&Obstacle::from_blob(b, det.ambiguous[i])),
                    det.robot_scores[i].is_some(),
                )
            })
            .collect();
        self.fill_obstacles(&mut res, kept, region, img, t_s, k);
        let Some((i, score)) = picked else {
            res.status = TrackStatus::NotFound;
            self.stats.not_found += 1;
            return self.miss(res);
        };
        let use_pose = self.track.is_none() || self.missed > 0;
        if !use_pose {
            res.status = TrackStatus::Scan;
            res.missed = self.missed;
            return res;
        }
        let mut rb = robot_blob(&det.blobs[i], score, ub.frame.height_px, &ub.params);
        let kf = k as f64;
        (rb.u, rb.v) = ub.to_full_px(rb.u, rb.v);
        rb.length_px *= kf;
        rb.width_px *= kf;
        rb.area_px *= kf * kf;
        let m = Measurement {
            position_um: [rb.x_um, rb.y_um],
            axis_rad: rb.axis_rad,
            heading_rad: None,
            blob: Some(rb),
        };
        let acquired = self.track.is_none();
        let mut res = self.accept(t_s, m, res);
        if acquired {
            res.status = TrackStatus::Acquired;
        }
        res
    }

    /// Sets the result's obstacles (full-frame px) and their world description: robot-like
    /// blobs near the prediction are the robot, not obstacles; a blob cut by an edge of the
    /// processed region that is not the sensor's edge is `clipped`.
    fn fill_obstacles(
        &self,
        res: &mut TrackResult,
        kept: Vec<(Obstacle, bool)>,
        region: PixelRect,
        img: &ImageFrame,
        t_s: f64,
        k: u32,
    ) {
        let cal = self.params.calibration(img.height_px);
        res.region_um = Some(region_box_um(&cal, &region));
        // Distance from the prediction to the blob's centre, minus the reach of the robot.
        let robot_gap = |o: &Obstacle| match res.predicted_um {
            Some(pred) => {
                let w = cal.image_to_world(o.u, o.v);
                (w[0] - pred[0]).hypot(w[1] - pred[1])
                    - self.gate_um(t_s)
                    - 0.5 * self.params.robot_length_um
            }
            None => f64::INFINITY,
        };
        let tol = 1.0 + k as f64;
        let (w, h) = (img.width_px as f64, img.height_px as f64);
        let (x0, y0) = (region.x0 as f64, region.y0 as f64);
        let (x1, y1) = (region.x1() as f64, region.y1() as f64);
        let mut seen = Vec::new();
        for (o, robot_like) in &kept {
            let gap = robot_gap(o);
            if *robot_like && gap <= 0.0 {
                continue;
            }
            let (mut interior, mut sensor) = (false, false);
            if o.clipped {
                let lo_u = o.hull_px.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min);
                let hi_u = o
                    .hull_px
                    .iter()
                    .map(|p| p[0])
                    .fold(f64::NEG_INFINITY, f64::max);
                let lo_v = o.hull_px.iter().map(|p| p[1]).fold(f64::INFINITY, f64::min);
                let hi_v = o
                    .hull_px
                    .iter()
                    .map(|p| p[1])
                    .fold(f64::NEG_INFINITY, f64::max);
                for (touch, at_sensor) in [
                    (lo_u <= x0 - 0.5 + tol, x0 <= 0.0),
                    (hi_u >= x1 - 0.5 - tol, x1 >= w),
                    (lo_v <= y0 - 0.5 + tol, y0 <= 0.0),
                    (hi_v >= y1 - 0.5 - tol, y1 >= h),
                ] {
                    if touch {
                        if at_sensor {
                            sensor = true;
                        } else {
                            interior = true;
                        }
                    }
                }
                // Clipped by the region but not traced to an edge: treat as cut.
                interior |= !sensor && !interior;
            }
            seen.push(SeenObstacle {
                shape: o.to_shape(&cal),
                center_um: o.center_um(&cal),
                radius_um: (o.max_radius_px + 0.5 * k as f64) * cal.pixel_um,
                clipped: interior,
                at_sensor_edge: sensor,
                // Only a blob the robot can reach may hide it (a lone non-convex blob far
                // from the robot, e.g. a small disc at scan resolution, is an obstacle).
                ambiguous: o.ambiguous && gap <= o.max_radius_px * cal.pixel_um,
            });
        }
        res.seen = seen;
        res.obstacles = kept.into_iter().map(|(o, _)| o).collect();
    }

    /// The candidate to accept: with a track, the robot-like blob nearest to the prediction
    /// within the gate; without one, the best match. Returns (blob index, score).
    fn pick(
        &self,
        d: &Detections,
        predicted_um: Option<[f64; 2]>,
        t_s: f64,
        height_px: u32,
    ) -> Option<(usize, f64)> {
        let cal = self.params.calibration(height_px);
        let cands = d
            .robot_scores
            .iter()
            .enumerate()
            .filter_map(|(i, s)| s.map(|s| (i, s)));
        match predicted_um {
            Some(pred) => {
                let gate = self.gate_um(t_s);
                cands
                    .map(|(i, s)| {
                        let w = cal.image_to_world(d.blobs[i].u, d.blobs[i].v);
                        (i, s, (w[0] - pred[0]).hypot(w[1] - pred[1]))
                    })
                    .filter(|c| c.2 <= gate)
                    .min_by(|a, b| a.2.total_cmp(&b.2))
                    .map(|(i, s, _)| (i, s))
            }
            None => cands
                .filter(|&(i, _)| self.near_start(cal.image_to_world(d.blobs[i].u, d.blobs[i].v)))
                .min_by(|a, b| a.1.total_cmp(&b.1)),
        }
    }

    fn explain_miss(
        &self,
        d: &Detections,
        predicted_um: Option<[f64; 2]>,
        t_s: f64,
        height_px: u32,
    ) -> TrackStatus {
        let cal = self.params.calibration(height_px);
        if let Some(pred) = predicted_um {
            let nearest = d
                .robot_scores
                .iter()
                .enumerate()
                .filter(|(_, s)| s.is_some())
                .map(|(i, _)| {
                    let w = cal.image_to_world(d.blobs[i].u, d.blobs[i].v);
                    (w[0] - pred[0]).hypot(w[1] - pred[1])
                })
                .fold(f64::INFINITY, f64::min);
            let (pu, pv) = cal.world_to_image(pred);
            let reach = 0.5 * self.params.robot_length_px();
            // Ambiguous: the prediction lies on a non-robot blob's dark pixels (the robot
            // merged into it, however convex the union), or near a blob flagged ambiguous.
            let in_merge = d.blobs.iter().zip(&d.ambiguous).any(|(b, &amb)| {
                crate::blob::contains_pixel(b, pu, pv)
                    || (amb && (b.u - pu).hypot(b.v - pv) <= b.length_px * 0.5 + reach)
            });
            if in_merge {
                return TrackStatus::Ambiguous;
            }
            if nearest.is_finite() {
                return TrackStatus::Outlier {
                    jump_um: nearest,
                    gate_um: self.gate_um(t_s),
                };
            }
        } else if d.ambiguous.iter().any(|&a| a) {
            return TrackStatus::Ambiguous;
        }
        TrackStatus::NotFound
    }

    fn gate_and_accept(
        &mut self,
        t_s: f64,
        m: Measurement,
        _n: usize,
        mut res: TrackResult,
    ) -> TrackResult {
        if let Some(pred) = res.predicted_um {
            let jump = (m.position_um[0] - pred[0]).hypot(m.position_um[1] - pred[1]);
            let gate = self.gate_um(t_s);
            if jump > gate {
                res.status = TrackStatus::Outlier {
                    jump_um: jump,
                    gate_um: gate,
                };
                self.stats.outliers += 1;
                return self.miss(res);
            }
        }
        let acquired = self.track.is_none();
        let mut res = self.accept(t_s, m, res);
        if acquired {
            res.status = TrackStatus::Acquired;
        }
        res
    }

    fn accept(&mut self, t_s: f64, m: Measurement, mut res: TrackResult) -> TrackResult {
        self.start_hint = None;
        let p = &self.params;
        let track = self.track.get_or_insert_with(|| Track {
            history: VecDeque::new(),
            heading_rad: m.heading_rad.unwrap_or(m.axis_rad),
            heading_resolved: m.heading_rad.is_some(),
            velocity_um_s: [0.0, 0.0],
            velocity_valid: false,
        });
        track.history.push_back((t_s, m.position_um));
        while track.history.len() > p.velocity_window {
            track.history.pop_front();
        }
        match fit_velocity(&track.history) {
            Some(v) => {
                track.velocity_um_s = v;
                track.velocity_valid = track.history.len() >= 3;
            }
            None => {
                track.velocity_um_s = [0.0, 0.0];
                track.velocity_valid = false;
            }
        }
        let speed = track.velocity_um_s[0].hypot(track.velocity_um_s[1]);
        let (heading, resolved) = match m.heading_rad {
            Some(h) => (h, true),
            None if track.velocity_valid && speed >= p.min_resolve_speed_um_s => {
                let course = track.velocity_um_s[1].atan2(track.velocity_um_s[0]);
                (closest_heading(m.axis_rad, course), true)
            }
            None => (
                closest_heading(m.axis_rad, track.heading_rad),
                track.heading_resolved,
            ),
        };
        track.heading_rad = heading;
        track.heading_resolved = resolved;
        let (u, v, length_px, width_px, separated) = match m.blob {
            Some(b) => (b.u, b.v, b.length_px, b.width_px, b.separated),
            None => {
                let (u, v) = p
                    .calibration(p.sensor_height_px)
                    .world_to_image(m.position_um);
                (u, v, 0.0, 0.0, false)
            }
        };
        res.robot = Some(RobotEstimate {
            position_um: m.position_um,
            heading_rad: heading,
            heading_resolved: resolved,
            axis_rad: m.axis_rad,
            velocity_um_s: track.velocity_um_s,
            velocity_valid: track.velocity_valid,
            u,
            v,
            length_px,
            width_px,
            separated,
        });
        res.status = TrackStatus::Tracked;
        self.missed = 0;
        self.stats.accepted += 1;
        res.missed = 0;
        res
    }

    fn miss(&mut self, mut res: TrackResult) -> TrackResult {
        self.missed += 1;
        res.missed = self.missed;
        if self.missed > self.params.max_missed && self.track.is_some() {
            self.track = None;
            self.stats.tracks_dropped += 1;
        }
        res
    }
}

/// The full-resolution window covering the world box `b` = `[x_min, y_min, x_max, y_max]`
/// (µm), its origin clamped to the sensor's top-left (the plant clips the far side).
fn window_of_box(cal: &Calibration, b: [f64; 4]) -> CaptureRequest {
    let (ua, va) = cal.world_to_image([b[0], b[3]]);
    let (ub, vb) = cal.world_to_image([b[2], b[1]]);
    let u0 = ua.min(ub).floor().max(0.0);
    let v0 = va.min(vb).floor().max(0.0);
    let u1 = ua.max(ub).ceil().max(u0);
    let v1 = va.max(vb).ceil().max(v0);
    if !(u1.is_finite() && v1.is_finite()) {
        return CaptureRequest::Full;
    }
    // Sizes in f64 first: a box wider than u32 px (an absurd gate or margin) saturates to the
    // largest window, which the plant clips to the sensor, instead of wrapping to 0.
    let size = |lo: f64, hi: f64| (hi - lo + 1.0).min(u32::MAX as f64) as u32;
    CaptureRequest::Window {
        origin_px: (u0 as u32, v0 as u32),
        size_px: (size(u0, u1), size(v0, v1)),
    }
}

/// The world box `[x_min, y_min, x_max, y_max]` (µm) of a full-frame pixel rectangle.
fn region_box_um(cal: &Calibration, r: &PixelRect) -> [f64; 4] {
    let a = cal.image_to_world(r.x0 as f64 - 0.5, r.y1() as f64 - 0.5);
    let b = cal.image_to_world(r.x1() as f64 - 0.5, r.y0 as f64 - 0.5);
    [a[0], a[1], b[0], b[1]]
}

/// The body axis (−π/2, π/2] of a heading.
fn axis_of(heading_rad: f64) -> f64 {
    let a = wrap_angle(heading_rad);
    if a > PI / 2.0 {
        a - PI
    } else if a <= -PI / 2.0 {
        a + PI
    } else {
        a
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_absurd_box_asks_for_the_largest_window_not_an_empty_one() {
        // A gate of 10³⁰ µm (vision.max_speed_um_s = 1e30) used to wrap the size to 0 × 0 and
        // stop the run with a plant error.
        let cal = Calibration::new(0.86, 1536);
        let r = window_of_box(&cal, [-1e30, -1e30, 1e30, 1e30]);
        assert_eq!(
            r,
            CaptureRequest::Window {
                origin_px: (0, 0),
                size_px: (u32::MAX, u32::MAX)
            }
        );
        assert_eq!(
            r.clipped(2048, 1536).unwrap(),
            CaptureRequest::Window {
                origin_px: (0, 0),
                size_px: (2048, 1536)
            }
        );
        assert_eq!(
            window_of_box(&cal, [0.0, 0.0, f64::INFINITY, 10.0]),
            CaptureRequest::Full
        );
        // An ordinary box: 100 µm = 116.3 px, one more for the closed pixel range.
        let w = window_of_box(&cal, [100.0, 100.0, 200.0, 200.0]);
        let CaptureRequest::Window { size_px, .. } = w else {
            panic!("{w:?}")
        };
        assert!((117..=119).contains(&size_px.0), "{size_px:?}");
    }

    #[test]
    fn velocity_fit_is_exact_on_a_line() {
        let h: VecDeque<_> = (0..6)
            .map(|k| {
                (
                    k as f64 / 30.0,
                    [1.0 + 20.0 * k as f64 / 30.0, 5.0 - 3.0 * k as f64 / 30.0],
                )
            })
            .collect();
        let v = fit_velocity(&h).unwrap();
        assert!((v[0] - 20.0).abs() < 1e-9 && (v[1] + 3.0).abs() < 1e-9);
    }

    #[test]
    fn heading_choice_and_axis() {
        assert!((closest_heading(0.2, 3.0) - (0.2 - PI)).abs() < 1e-12);
        assert!((closest_heading(0.2, 0.0) - 0.2).abs() < 1e-12);
        assert!((axis_of(3.0) - (3.0 - PI)).abs() < 1e-12);
        assert!((axis_of(-PI / 2.0) - PI / 2.0).abs() < 1e-12);
    }
}
