//! Obstacle tracks from vision (`docs/design.md` §3.10): every obstacle the camera shows gets
//! an id, a shape estimate (world µm), a velocity estimate with its uncertainty, and its
//! first- and last-seen times.
//!
//! Per frame ([`ObstacleTracker::update`], from a [`TrackResult`]):
//! 1. **Association**: each detection (world shape, centre, enclosing radius) goes to the
//!    nearest track whose constant-velocity predicted centre lies within the gate
//!    `gate_um` + `max_speed_um_s`·Δt (Δt since the track was last seen) and whose size agrees
//!    (enclosing radii within `size_tol` relative, skipped for clipped detections); pairs are
//!    taken nearest first, each track and detection once.
//! 2. **Update**: an associated whole detection appends its centre to the track's history
//!    (velocity by least squares over the last `velocity_window` centres, its standard
//!    error from the residuals, with `position_sigma_um` as a floor on the per-point noise)
//!    and replaces the shape. A clipped detection (cut by the edge of a window inside the
//!    sensor, or ambiguous: possibly merged with the robot) only refreshes `last_seen_s`.
//!    A detection (whole, clipped or ambiguous) that holds two or more confirmed tracks is a
//!    **merged blob** (a mover passing over or against another obstacle: the camera's
//!    segmentation sees one region): it refreshes `last_seen_s` of each of them and changes
//!    nothing else, so that each coasts on its prediction (a static one keeps its shape, a
//!    mover its velocity) until they separate; it makes no track. A moving track is held when
//!    the detection's outline holds its predicted centre; a static one when the detection
//!    **explains its shape**: every point of the shape's outline inside the processed region
//!    lies within [`EXPLAIN_TOL_UM`] of the detection (a concave obstacle's centroid may lie
//!    outside its own outline, in its dock). A clipped or ambiguous detection refreshes a
//!    static track only where it explains the track's shape likewise. So a static track made
//!    while a mover was merged with an obstacle (its shape the union of both) is not kept
//!    alive by the obstacle's own blob once the mover has left, nor by a window's clipped view
//!    of the obstacle: it goes unseen and is dropped, instead of closing a passage for good.
//! 3. **New tracks** come only from whole, unambiguous detections; a track is confirmed after
//!    `confirm_detections` associated detections. A detection cut by the sensor's own edge
//!    is whole as far as the camera can tell: it makes a track marked `partial`.
//! 4. **Absence** counts only where the frame's processed region covered the track's
//!    predicted box (its centre ± its enclosing radius) or its predicted shape's bounding box
//!    entirely (the latter for elongated shapes along the dish's edge, whose enclosing box
//!    reaches beyond the sensor): there, an unconfirmed track is dropped at once (a speck), a
//!    confirmed one when it has not been seen for `drop_after_s`. A track outside every
//!    processed region (e.g. away from the robot's window, between scans) is kept.
//!
//! The robot's own blob never reaches this stage: the [`crate::Tracker`] leaves it out of
//! `TrackResult::seen` (the accepted robot blob, and any robot-like blob at the prediction).

use std::collections::VecDeque;

use helinav_core::Shape;

use crate::error::VisionError;
use crate::params::invalid;
use crate::tracker::TrackResult;

helinav_core::param_table! {
    /// Parameters of the obstacle tracks (the `[vision.obstacle_tracks]` table).
    #[derive(Debug, Clone, Copy, PartialEq)]
    pub struct ObstacleTrackParams in "vision.obstacle_tracks" {
        /// A track is confirmed after this many associated detections (M).
        pub confirm_detections: u32 = 2, "detections", range(1 <= x <= 1000);
        /// Constant part of the association gate (centroid noise, binning).
        pub gate_um: f64 = 15.0, "µm", range(x >= 0.0);
        /// Largest obstacle speed: the gate grows by this × the time since last seen.
        pub max_speed_um_s: f64 = 60.0, "µm/s", range(x >= 0.0);
        /// Relative tolerance on the enclosing radius for an association.
        pub size_tol: f64 = 0.5, "fraction", range(x > 0.0);
        /// A confirmed track is dropped when a processed region covered it and it has not been
        /// seen for this long.
        pub drop_after_s: f64 = 1.0, "s", range(x > 0.0);
        /// Number of recent centres in the velocity fit.
        pub velocity_window: usize = 15, "centres", range(2 <= x <= 1000);
        /// Floor of the per-detection centroid noise in the velocity's uncertainty.
        pub position_sigma_um: f64 = 0.5, "µm", range(x >= 0.0);
        /// A track is moving when its speed exceeds both this and 3 × its velocity σ.
        pub moving_speed_um_s: f64 = 2.0, "µm/s", range(x >= 0.0);
    }
}

impl ObstacleTrackParams {
    /// Checks every field; the error names the key (`obstacle_tracks.KEY`).
    pub fn validate(&self) -> Result<(), VisionError> {
        self.check_ranges().map_err(invalid)
    }
}

/// One obstacle as a frame showed it, world frame.
#[derive(Debug, Clone, PartialEq)]
pub struct SeenObstacle {
    /// Shape estimate, world µm: a circle of the equal-area radius when round, else the blob's
    /// outline, a simple polygon, concave where the blob is ([`crate::outline`]).
    pub shape: Shape,
    /// Centroid, world µm.
    pub center_um: [f64; 2],
    /// Largest distance from the centroid to the hull, µm.
    pub radius_um: f64,
    /// Cut by the edge of a window inside the sensor: its true extent is unknown.
    pub clipped: bool,
    /// Cut by the sensor's own edge (the camera cannot see more of it).
    pub at_sensor_edge: bool,
    /// Possibly merged with the robot (see [`crate::Obstacle::ambiguous`]).
    pub ambiguous: bool,
}

/// One obstacle track.
#[derive(Debug, Clone, PartialEq)]
pub struct ObstacleTrack {
    /// Id, unique over the tracker's life, from 1.
    pub id: u32,
    /// Shape at `shape_t_s`, world µm.
    pub shape: Shape,
    /// Capture time of the detection the shape comes from, s.
    pub shape_t_s: f64,
    /// Velocity estimate, µm/s (least squares; 0 until two whole detections).
    pub velocity_um_s: [f64; 2],
    /// Standard error of each velocity component, µm/s (∞ until three whole detections).
    pub velocity_sigma_um_s: f64,
    /// Its speed exceeds `moving_speed_um_s` and 3 σ.
    pub moving: bool,
    /// First detection, s.
    pub first_seen_s: f64,
    /// Latest detection (clipped ones included), s.
    pub last_seen_s: f64,
    /// Confirmed (`confirm_detections` reached).
    pub confirmed: bool,
    /// Associated detections so far.
    pub detections: u32,
    /// Its latest whole detection touched the sensor's edge: the obstacle may extend beyond.
    pub partial: bool,
    /// Enclosing radius, µm.
    pub radius_um: f64,
    history: VecDeque<(f64, [f64; 2])>,
}

impl ObstacleTrack {
    /// The shape at time `t_s` under constant velocity (the shape itself for a track not
    /// `moving`), world µm.
    pub fn predicted_shape(&self, t_s: f64) -> Shape {
        if self.moving {
            let dt = t_s - self.shape_t_s;
            self.shape
                .translated([self.velocity_um_s[0] * dt, self.velocity_um_s[1] * dt])
        } else {
            self.shape.clone()
        }
    }

    /// Centre at `t_s` under constant velocity (the last centre when not `moving`), µm.
    pub fn predicted_center_um(&self, t_s: f64) -> [f64; 2] {
        let (t0, c) = *self.history.back().expect("a track has a centre");
        if self.moving {
            let dt = t_s - t0;
            [
                c[0] + self.velocity_um_s[0] * dt,
                c[1] + self.velocity_um_s[1] * dt,
            ]
        } else {
            c
        }
    }

    fn refit(&mut self, p: &ObstacleTrackParams) {
        let h = &self.history;
        let n = h.len();
        if n < 2 {
            return;
        }
        let nf = n as f64;
        let tm = h.iter().map(|e| e.0).sum::<f64>() / nf;
        let xm = h.iter().map(|e| e.1[0]).sum::<f64>() / nf;
        let ym = h.iter().map(|e| e.1[1]).sum::<f64>() / nf;
        let (mut stt, mut stx, mut sty) = (0.0, 0.0, 0.0);
        for (t, c) in h {
            let dt = t - tm;
            stt += dt * dt;
            stx += dt * (c[0] - xm);
            sty += dt * (c[1] - ym);
        }
        if stt <= 1e-12 {
            return;
        }
        let v = [stx / stt, sty / stt];
        self.velocity_um_s = v;
        self.velocity_sigma_um_s = if n >= 3 {
            let mut ss = 0.0;
            for (t, c) in h {
                let dt = t - tm;
                ss += (c[0] - xm - v[0] * dt).powi(2) + (c[1] - ym - v[1] * dt).powi(2);
            }
            // Per-axis residual variance (n − 2 dof per axis), floored by the centroid noise.
            let s2 = (ss / (2.0 * (nf - 2.0))).max(p.position_sigma_um.powi(2));
            (s2 / stt).sqrt()
        } else {
            f64::INFINITY
        };
        let speed = v[0].hypot(v[1]);
        self.moving =
            n >= 3 && speed > p.moving_speed_um_s && speed > 3.0 * self.velocity_sigma_um_s;
    }
}

/// What one update changed (track ids).
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct TrackEvents {
    /// Tracks created by this frame.
    pub new: Vec<u32>,
    /// Tracks updated by a detection.
    pub updated: Vec<u32>,
    /// Tracks that became confirmed.
    pub confirmed: Vec<u32>,
    /// Tracks dropped.
    pub dropped: Vec<u32>,
}

/// The obstacle tracker (see the module documentation).
#[derive(Debug, Clone)]
pub struct ObstacleTracker {
    params: ObstacleTrackParams,
    tracks: Vec<ObstacleTrack>,
    next_id: u32,
}

/// True when the box `b` lies inside the box `r` (both `[x_min, y_min, x_max, y_max]`).
fn box_inside(b: [f64; 4], r: [f64; 4]) -> bool {
    b[0] >= r[0] && b[1] >= r[1] && b[2] <= r[2] && b[3] <= r[3]
}

/// How far, µm, a point of a static track's outline may lie outside a detection that explains
/// it: the outlines of one obstacle from a ×4-binned scan and from a full-resolution window
/// differ by up to about 5 µm; the part of a mover merged into a stale shape lies a mover's
/// radius (30–60 µm) outside the obstacle's own blob.
pub const EXPLAIN_TOL_UM: f64 = 10.0;

/// Largest spacing, µm, of the outline points [`explains`] tests.
const EXPLAIN_STEP_UM: f64 = 5.0;

/// Does detection `det` explain the (static) shape `shape` within the processed region
/// `region`: does every point of `shape`'s outline inside `region` lie within
/// [`EXPLAIN_TOL_UM`] of `det` (its signed distance)? Points outside the region were not looked
/// at and do not count. A shape with no outline point in the region is not explained.
fn explains(det: &Shape, shape: &Shape, region: [f64; 4]) -> bool {
    let (sb, db) = (shape.bbox(), det.bbox());
    // Cheap rejection: the part of the shape's box inside the region must lie within the
    // detection's box grown by the tolerance.
    let clip = [
        sb[0].max(region[0]),
        sb[1].max(region[1]),
        sb[2].min(region[2]),
        sb[3].min(region[3]),
    ];
    if clip[0] > clip[2] || clip[1] > clip[3] {
        return false;
    }
    let t = EXPLAIN_TOL_UM;
    if clip[0] < db[0] - t || clip[1] < db[1] - t || clip[2] > db[2] + t || clip[3] > db[3] + t {
        return false;
    }
    let inside = |p: [f64; 2]| {
        p[0] >= region[0] && p[1] >= region[1] && p[0] <= region[2] && p[1] <= region[3]
    };
    let mut any = false;
    let mut check = |p: [f64; 2]| {
        if inside(p) {
            any = true;
            det.signed_distance(p) <= t
        } else {
            true
        }
    };
    let ok = match shape {
        Shape::Circle { center, radius } => {
            let n = ((std::f64::consts::TAU * radius / EXPLAIN_STEP_UM).ceil() as usize).max(8);
            (0..n).all(|k| {
                let a = std::f64::consts::TAU * k as f64 / n as f64;
                check([center[0] + radius * a.cos(), center[1] + radius * a.sin()])
            })
        }
        Shape::Rect { min, max } => {
            let v = [*min, [max[0], min[1]], *max, [min[0], max[1]]];
            outline_points(&v).all(&mut check)
        }
        Shape::Polygon { vertices } => outline_points(vertices).all(&mut check),
    };
    ok && any
}

/// Points along a closed polygon's edges, at most [`EXPLAIN_STEP_UM`] apart, vertices included.
fn outline_points(v: &[[f64; 2]]) -> impl Iterator<Item = [f64; 2]> + '_ {
    (0..v.len()).flat_map(move |i| {
        let (a, b) = (v[i], v[(i + 1) % v.len()]);
        let n = (((b[0] - a[0]).hypot(b[1] - a[1]) / EXPLAIN_STEP_UM).ceil() as usize).max(1);
        (0..n).map(move |k| {
            let f = k as f64 / n as f64;
            [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])]
        })
    })
}

/// Does detection `det`, seen over `region` at `t_s`, hold track `tr` (see the module docs):
/// a moving track by its predicted centre, a static one by its shape.
fn holds(det: &SeenObstacle, tr: &ObstacleTrack, t_s: f64, region: [f64; 4]) -> bool {
    if tr.moving {
        det.shape.contains(tr.predicted_center_um(t_s))
    } else {
        explains(&det.shape, &tr.shape, region)
    }
}

impl ObstacleTracker {
    /// A tracker with validated parameters.
    pub fn new(params: ObstacleTrackParams) -> Result<ObstacleTracker, VisionError> {
        params.validate()?;
        Ok(ObstacleTracker {
            params,
            tracks: Vec::new(),
            next_id: 1,
        })
    }

    /// The tracks held, in order of creation.
    pub fn tracks(&self) -> &[ObstacleTrack] {
        &self.tracks
    }

    /// The confirmed tracks.
    pub fn confirmed(&self) -> impl Iterator<Item = &ObstacleTrack> {
        self.tracks.iter().filter(|t| t.confirmed)
    }

    /// Folds one frame's detections in: `result.seen` (world shapes), seen over the processed
    /// region `result.region_um` at `result.t_s`. Frames without a processed region (lost,
    /// pose-only, corrupt) change nothing.
    pub fn update(&mut self, result: &TrackResult) -> TrackEvents {
        let mut ev = TrackEvents::default();
        let Some(region) = result.region_um else {
            return ev;
        };
        let t = result.t_s;
        let p = self.params;
        // Candidate pairs (distance, track, detection), nearest first.
        let mut pairs = Vec::new();
        for (ti, tr) in self.tracks.iter().enumerate() {
            let c = tr.predicted_center_um(t);
            let gate = p.gate_um + p.max_speed_um_s * (t - tr.last_seen_s).max(0.0);
            for (di, d) in result.seen.iter().enumerate() {
                let dist = (d.center_um[0] - c[0]).hypot(d.center_um[1] - c[1]);
                let whole = !d.clipped && !d.ambiguous;
                let size_ok = !whole
                    || (d.radius_um - tr.radius_um).abs()
                        <= p.size_tol * tr.radius_um.max(d.radius_um) + p.gate_um;
                // A clipped detection's centroid lies inside the true blob: gate on reach.
                let reach = if whole { gate } else { gate + tr.radius_um };
                if dist <= reach && size_ok {
                    pairs.push((dist, ti, di));
                }
            }
        }
        pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut track_used = vec![false; self.tracks.len()];
        let mut det_used = vec![false; result.seen.len()];
        // Merged blobs: a detection (whole, clipped or ambiguous) that holds two confirmed
        // tracks (a mover's predicted centre, a static track's shape).
        for (di, d) in result.seen.iter().enumerate() {
            let inside: Vec<usize> = (0..self.tracks.len())
                .filter(|&ti| {
                    let tr = &self.tracks[ti];
                    tr.confirmed && !track_used[ti] && holds(d, tr, t, region)
                })
                .collect();
            if inside.len() >= 2 {
                det_used[di] = true;
                for ti in inside {
                    track_used[ti] = true;
                    let tr = &mut self.tracks[ti];
                    tr.last_seen_s = tr.last_seen_s.max(t);
                    ev.updated.push(tr.id);
                }
            }
        }
        for (_, ti, di) in pairs {
            if track_used[ti] || det_used[di] {
                continue;
            }
            let d = &result.seen[di];
            // A partial view refreshes a static track only where it shows the track's shape.
            let tr = &self.tracks[ti];
            if (d.clipped || d.ambiguous) && !tr.moving && !explains(&d.shape, &tr.shape, region) {
                continue;
            }
            track_used[ti] = true;
            det_used[di] = true;
            let tr = &mut self.tracks[ti];
            tr.last_seen_s = tr.last_seen_s.max(t);
            tr.detections += 1;
            if !d.clipped && !d.ambiguous {
                tr.shape = d.shape.clone();
                tr.shape_t_s = t;
                tr.radius_um = d.radius_um;
                tr.partial = d.at_sensor_edge;
                tr.history.push_back((t, d.center_um));
                while tr.history.len() > p.velocity_window {
                    tr.history.pop_front();
                }
                tr.refit(&p);
            }
            ev.updated.push(tr.id);
            if !tr.confirmed && tr.detections >= p.confirm_detections {
                tr.confirmed = true;
                ev.confirmed.push(tr.id);
            }
        }
        // Absence, where the processed region covered the track.
        let mut keep = Vec::with_capacity(self.tracks.len());
        for (ti, tr) in self.tracks.drain(..).enumerate() {
            let covered = !track_used[ti] && {
                let c = tr.predicted_center_um(t);
                let r = tr.radius_um;
                box_inside([c[0] - r, c[1] - r, c[0] + r, c[1] + r], region)
                    || box_inside(tr.predicted_shape(t).bbox(), region)
            };
            let drop = covered && (!tr.confirmed || t - tr.last_seen_s > p.drop_after_s);
            if drop {
                ev.dropped.push(tr.id);
            } else {
                keep.push(tr);
            }
        }
        self.tracks = keep;
        // New tracks from whole, unassociated detections.
        for (di, d) in result.seen.iter().enumerate() {
            if det_used[di] || d.clipped || d.ambiguous {
                continue;
            }
            let id = self.next_id;
            self.next_id += 1;
            let mut history = VecDeque::new();
            history.push_back((t, d.center_um));
            let confirmed = p.confirm_detections <= 1;
            self.tracks.push(ObstacleTrack {
                id,
                shape: d.shape.clone(),
                shape_t_s: t,
                velocity_um_s: [0.0, 0.0],
                velocity_sigma_um_s: f64::INFINITY,
                moving: false,
                first_seen_s: t,
                last_seen_s: t,
                confirmed,
                detections: 1,
                partial: d.at_sensor_edge,
                radius_um: d.radius_um,
                history,
            });
            ev.new.push(id);
            if confirmed {
                ev.confirmed.push(id);
            }
        }
        ev
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tracker::TrackStatus;

    fn disc(c: [f64; 2], r: f64) -> SeenObstacle {
        SeenObstacle {
            shape: Shape::Circle {
                center: c,
                radius: r,
            },
            center_um: c,
            radius_um: r,
            clipped: false,
            at_sensor_edge: false,
            ambiguous: false,
        }
    }

    fn result(t_s: f64, seen: Vec<SeenObstacle>, region_um: [f64; 4]) -> TrackResult {
        TrackResult {
            index: (t_s * 30.0).round() as u64,
            t_s,
            robot: None,
            obstacles: Vec::new(),
            seen,
            region_um: Some(region_um),
            binning: 1,
            obstacle_events: TrackEvents::default(),
            status: TrackStatus::NotFound,
            region: None,
            full_frame: false,
            predicted_um: None,
            missed: 0,
        }
    }

    const VIEW: [f64; 4] = [0.0, 0.0, 1000.0, 800.0];

    #[test]
    fn scanned_absence_drops_after_the_drop_time_unscanned_absence_keeps() {
        let p = ObstacleTrackParams::default();
        let mut ot = ObstacleTracker::new(p).unwrap();
        let a = [300.0, 300.0];
        let b = [800.0, 600.0];
        // Seen in two scans: confirmed.
        for t in [0.0, 0.2] {
            ot.update(&result(t, vec![disc(a, 20.0)], VIEW));
        }
        assert!(ot.tracks().iter().all(|t| t.confirmed && t.detections == 2));
        // It vanishes. Scans every 6 frames cover the whole view, windows around (100, 100)
        // in between do not: it is dropped at the first scan more than `drop_after_s` after
        // its last sighting, and not before.
        let mut dropped_at = None;
        for k in 1..100 {
            let t = 0.2 + k as f64 / 30.0;
            let region = if k % 6 == 0 {
                VIEW
            } else {
                [40.0, 40.0, 160.0, 160.0]
            };
            let ev = ot.update(&result(t, vec![], region));
            if ev.dropped.contains(&1) {
                dropped_at = Some(t);
                break;
            }
        }
        let t_drop = dropped_at.expect("dropped");
        assert!(
            t_drop - 0.2 > p.drop_after_s && t_drop - 0.2 <= p.drop_after_s + 0.2 + 1e-9,
            "dropped {} s after the last sighting",
            t_drop - 0.2
        );
        assert!(ot.tracks().is_empty());
        // An unconfirmed track (one sighting) is dropped at the first scan that misses it.
        let ev = ot.update(&result(5.0, vec![disc(a, 20.0)], VIEW));
        assert_eq!(ev.new, vec![2]);
        let ev = ot.update(&result(5.2, vec![], VIEW));
        assert_eq!(ev.dropped, vec![2]);

        // Never scanned: a track outside every processed region is kept however long.
        let mut ot = ObstacleTracker::new(p).unwrap();
        for t in [0.0, 0.2] {
            ot.update(&result(t, vec![disc(b, 20.0)], VIEW));
        }
        for k in 1..150 {
            let t = 0.2 + k as f64 / 30.0;
            let ev = ot.update(&result(t, vec![], [40.0, 40.0, 160.0, 160.0]));
            assert!(ev.dropped.is_empty(), "dropped at {t}");
        }
        assert_eq!(ot.tracks().len(), 1);
        // A window covering it counts: it is dropped now (unseen for > 1 s).
        let ev = ot.update(&result(6.0, vec![], [700.0, 500.0, 900.0, 700.0]));
        assert_eq!(ev.dropped, vec![1]);
    }

    #[test]
    fn clipped_blobs_make_no_track_but_refresh_one() {
        let p = ObstacleTrackParams::default();
        let mut ot = ObstacleTracker::new(p).unwrap();
        let mut cut = disc([150.0, 100.0], 8.0);
        cut.clipped = true;
        let ev = ot.update(&result(0.0, vec![cut.clone()], [100.0, 0.0, 200.0, 200.0]));
        assert!(ev.new.is_empty() && ot.tracks().is_empty());
        // At the sensor's edge it is a (partial) track.
        let mut edge = disc([5.0, 100.0], 20.0);
        edge.at_sensor_edge = true;
        let ev = ot.update(&result(0.1, vec![edge], VIEW));
        assert_eq!(ev.new, vec![1]);
        assert!(ot.tracks()[0].partial);
        // A clipped view of a known obstacle (the part of it inside the window x ≥ 8 µm)
        // refreshes its last sighting, not its shape.
        let region = [8.0, 0.0, 300.0, 300.0];
        let mut seen_cut = clipped_disc([5.0, 100.0], 20.0, 8.0);
        let ev = ot.update(&result(0.2, vec![seen_cut.clone()], region));
        assert_eq!(ev.updated, vec![1]);
        let t = &ot.tracks()[0];
        assert_eq!(t.last_seen_s, 0.2);
        assert_eq!(t.radius_um, 20.0);
        assert!(t.confirmed);
        // A clipped view that does not show the part of the shape the window covers (a
        // speck inside it) refreshes nothing.
        seen_cut = disc([10.0, 100.0], 6.0);
        seen_cut.clipped = true;
        let ev = ot.update(&result(0.3, vec![seen_cut], region));
        assert!(ev.updated.is_empty(), "{ev:?}");
        assert_eq!(ot.tracks()[0].last_seen_s, 0.2);
    }

    /// The part x ≥ `x0` of the disc (`c`, `r`), as a window cutting it at `x0` sees it.
    fn clipped_disc(c: [f64; 2], r: f64, x0: f64) -> SeenObstacle {
        let a0 = ((x0 - c[0]) / r).acos();
        let n = 16;
        let mut vertices: Vec<[f64; 2]> = (0..=n)
            .map(|k| {
                let a = -a0 + 2.0 * a0 * k as f64 / n as f64;
                [c[0] + r * a.cos(), c[1] + r * a.sin()]
            })
            .collect();
        vertices.push([x0, c[1]]);
        SeenObstacle {
            shape: Shape::Polygon { vertices },
            center_um: [x0 + 0.5 * (c[0] + r - x0), c[1]],
            radius_um: 0.5 * (c[0] + r - x0),
            clipped: true,
            at_sensor_edge: false,
            ambiguous: false,
        }
    }

    #[test]
    fn velocity_is_the_least_squares_slope_and_static_is_not_moving() {
        let p = ObstacleTrackParams::default();
        let mut ot = ObstacleTracker::new(p).unwrap();
        let v = [12.0, -5.0];
        // Moving disc with ±0.3 µm alternating centroid error; static disc exact.
        for k in 0..10 {
            let t = 0.2 * k as f64;
            let e = if k % 2 == 0 { 0.3 } else { -0.3 };
            let c = [400.0 + v[0] * t + e, 400.0 + v[1] * t];
            ot.update(&result(
                t,
                vec![disc(c, 20.0), disc([100.0, 700.0], 30.0)],
                VIEW,
            ));
        }
        let m = &ot.tracks()[0];
        // Brute-force least squares slope of the same points.
        let pts: Vec<(f64, f64)> = (0..10)
            .map(|k| {
                let t = 0.2 * k as f64;
                (t, 400.0 + v[0] * t + if k % 2 == 0 { 0.3 } else { -0.3 })
            })
            .collect();
        let tm = pts.iter().map(|p| p.0).sum::<f64>() / 10.0;
        let xm = pts.iter().map(|p| p.1).sum::<f64>() / 10.0;
        let num: f64 = pts.iter().map(|p| (p.0 - tm) * (p.1 - xm)).sum();
        let den: f64 = pts.iter().map(|p| (p.0 - tm).powi(2)).sum();
        assert!((m.velocity_um_s[0] - num / den).abs() < 1e-9);
        assert!((m.velocity_um_s[1] - v[1]).abs() < 1e-9);
        assert!(m.moving && m.velocity_sigma_um_s.is_finite() && m.velocity_sigma_um_s < 0.5);
        // Constant-velocity prediction.
        let c = m.predicted_center_um(2.8);
        assert!((c[1] - (400.0 + v[1] * 2.8)).abs() < 1e-9);
        let s = &ot.tracks()[1];
        assert_eq!(s.velocity_um_s, [0.0, 0.0]);
        assert!(!s.moving);
        // σ floor: exact static centres give σ = position_sigma / sqrt(Σ(t − t̄)²).
        let want = p.position_sigma_um / den.sqrt();
        assert!((s.velocity_sigma_um_s - want).abs() < 1e-12);
        assert_eq!(s.predicted_shape(99.0), s.shape);
    }

    #[test]
    fn a_mover_merged_with_a_static_obstacle_coasts_and_both_keep_their_ids() {
        let p = ObstacleTrackParams::default();
        let mut ot = ObstacleTracker::new(p).unwrap();
        let v = [-20.0, 0.0];
        let still: [f64; 2] = [300.0, 400.0];
        let mover = |t: f64| [500.0 + v[0] * t, 400.0];
        let mut merged_frames = 0;
        // Apart, then one blob over both while they are closer than 70 µm (6.5–13.5 s), then
        // apart again on the far side.
        for k in 0..=100 {
            let t = 0.2 * k as f64;
            let m = mover(t);
            let merged = (m[0] - still[0]).abs() < 70.0;
            let seen = if merged {
                merged_frames += 1;
                let (x0, x1) = (still[0].min(m[0]) - 40.0, still[0].max(m[0]) + 40.0);
                let blob = Shape::Polygon {
                    vertices: vec![[x0, 360.0], [x1, 360.0], [x1, 440.0], [x0, 440.0]],
                };
                vec![SeenObstacle {
                    shape: blob,
                    center_um: [(x0 + x1) / 2.0, 400.0],
                    radius_um: (x1 - x0) / 2.0,
                    clipped: false,
                    at_sensor_edge: false,
                    ambiguous: false,
                }]
            } else {
                vec![disc(still, 30.0), disc(m, 20.0)]
            };
            let ev = ot.update(&result(t, seen, VIEW));
            assert!(ev.new.is_empty() || k == 0, "no new track at {t} s: {ev:?}");
            assert!(ev.dropped.is_empty(), "nothing dropped at {t} s: {ev:?}");
            if merged {
                let s = &ot.tracks()[0];
                let want = Shape::Circle {
                    center: still,
                    radius: 30.0,
                };
                assert_eq!(s.shape, want);
                assert!(
                    !s.moving,
                    "the static track does not take the blob's motion"
                );
                let mv = &ot.tracks()[1];
                assert!(mv.moving && (mv.predicted_center_um(t)[0] - m[0]).abs() < 1e-6);
            }
        }
        assert!(merged_frames >= 30);
        assert_eq!(ot.tracks().len(), 2);
        let mv = &ot.tracks()[1];
        assert!(
            mv.moving && (mv.velocity_um_s[0] - v[0]).abs() < 1e-9,
            "{mv:?}"
        );
        assert!(
            (mv.shape_t_s - 20.0).abs() < 1e-9,
            "re-associated after the blob split"
        );
    }

    /// The U of `u-dock` (three touching 40 µm bars) as its outline, moved by `d`.
    fn u_outline(d: [f64; 2]) -> SeenObstacle {
        let v = [
            [900.0, 300.0],
            [1300.0, 300.0],
            [1300.0, 900.0],
            [1260.0, 900.0],
            [1260.0, 340.0],
            [940.0, 340.0],
            [940.0, 900.0],
            [900.0, 900.0],
        ];
        let shape = Shape::Polygon {
            vertices: v.iter().map(|p| [p[0] + d[0], p[1] + d[1]]).collect(),
        };
        // Area-weighted centroid of the three bars (24 000, 12 800 and 24 000 µm²), and the
        // farthest vertex from it.
        let c = [
            1100.0 + d[0],
            (2.0 * 24_000.0 * 600.0 + 12_800.0 * 320.0) / 60_800.0 + d[1],
        ];
        let radius_um = v
            .iter()
            .map(|p| (p[0] + d[0] - c[0]).hypot(p[1] + d[1] - c[1]))
            .fold(0.0, f64::max);
        SeenObstacle {
            shape,
            center_um: c,
            radius_um,
            clipped: false,
            at_sensor_edge: false,
            ambiguous: false,
        }
    }

    #[test]
    fn concave_outlines_associate_by_centroid_and_move_by_translation() {
        let p = ObstacleTrackParams::default();
        let view = [0.0, 0.0, 1800.0, 1400.0];
        // A static U seen with ±0.4 µm of jitter beside a disc: one track each, confirmed,
        // not moving, its shape the latest outline (the dock stays open).
        let mut ot = ObstacleTracker::new(p).unwrap();
        for k in 0..12 {
            let e = if k % 2 == 0 { 0.4 } else { -0.4 };
            let seen = vec![u_outline([e, -e]), disc([300.0, 300.0], 30.0)];
            ot.update(&result(0.2 * k as f64, seen, view));
        }
        assert_eq!(ot.tracks().len(), 2);
        let u = &ot.tracks()[0];
        assert!(u.confirmed && !u.moving && u.detections == 12, "{u:?}");
        assert_eq!(u.shape, u_outline([-0.4, 0.4]).shape);
        assert!(!u.predicted_shape(10.0).contains([1100.0, 600.0]));
        // A U crossing at 20 µm/s is one moving track; its prediction is the outline
        // translated by the velocity, concave as seen.
        let mut ot = ObstacleTracker::new(p).unwrap();
        let v = [20.0, 0.0];
        for k in 0..10 {
            let t = 0.2 * k as f64;
            ot.update(&result(t, vec![u_outline([v[0] * t, 0.0])], view));
        }
        assert_eq!(ot.tracks().len(), 1);
        let m = &ot.tracks()[0];
        assert!(
            m.moving && (m.velocity_um_s[0] - 20.0).abs() < 1e-9,
            "{m:?}"
        );
        let ahead = m.predicted_shape(2.8);
        let (Shape::Polygon { vertices: got }, Shape::Polygon { vertices: want }) =
            (&ahead, &u_outline([20.0 * 2.8, 0.0]).shape)
        else {
            panic!("a polygon predicts a polygon: {ahead:?}");
        };
        for (g, w) in got.iter().zip(want) {
            assert!(
                (g[0] - w[0]).abs() < 1e-9 && (g[1] - w[1]).abs() < 1e-9,
                "{g:?} {w:?}"
            );
        }
        assert!(!ahead.contains([1100.0 + 56.0, 600.0]) && ahead.contains([1100.0 + 56.0, 320.0]));
    }

    /// A whole detection of the polygon `v`: its area centroid and enclosing radius.
    fn polygon_seen(v: Vec<[f64; 2]>) -> SeenObstacle {
        let (mut a, mut cx, mut cy) = (0.0, 0.0, 0.0);
        for i in 0..v.len() {
            let (p, q) = (v[i], v[(i + 1) % v.len()]);
            let c = p[0] * q[1] - q[0] * p[1];
            a += c;
            cx += (p[0] + q[0]) * c;
            cy += (p[1] + q[1]) * c;
        }
        let c = [cx / (3.0 * a), cy / (3.0 * a)];
        let r = v
            .iter()
            .map(|p| (p[0] - c[0]).hypot(p[1] - c[1]))
            .fold(0.0, f64::max);
        SeenObstacle {
            shape: Shape::Polygon { vertices: v },
            center_um: c,
            radius_um: r,
            clipped: false,
            at_sensor_edge: false,
            ambiguous: false,
        }
    }

    /// bench-g2-s2027000422: a mover appeared against the end of a passage wall, so the camera
    /// saw one blob, whose centroid lay 108 µm from the wall's: it became a new static track
    /// with the union's shape. Its centroid lay inside the wall, so once the mover had left,
    /// every sighting of the wall alone held the predicted centres of both tracks and was
    /// taken for a merge: the stale union was refreshed, never updated nor dropped, and closed
    /// the passage for the rest of the run ("no path to the goal"). A static track is now held
    /// only by a detection that explains its shape: the union goes unseen and is dropped.
    #[test]
    fn a_stale_union_of_an_obstacle_and_a_mover_is_dropped_once_they_separate() {
        let p = ObstacleTrackParams::default();
        let mut ot = ObstacleTracker::new(p).unwrap();
        let wall = vec![
            [280.0, 100.0],
            [320.0, 100.0],
            [320.0, 500.0],
            [280.0, 500.0],
        ];
        // The mover, an 80 µm square at x ∈ [x0, x0 + 80], y ∈ [480, 560], going −x at 5 µm/s:
        // over the wall's corner until 4 s.
        let x0 = |t: f64| 220.0 - 5.0 * t;
        let square = |t: f64| {
            let x = x0(t);
            vec![[x, 480.0], [x + 80.0, 480.0], [x + 80.0, 560.0], [x, 560.0]]
        };
        for t in [-0.4, -0.2] {
            ot.update(&result(t, vec![polygon_seen(wall.clone())], VIEW));
        }
        let mut union_ids = Vec::new();
        for k in 0..=50 {
            let t = 0.2 * k as f64;
            let x = x0(t);
            let seen = if x + 80.0 > 280.0 {
                vec![polygon_seen(vec![
                    [280.0, 100.0],
                    [320.0, 100.0],
                    [320.0, 500.0],
                    [x + 80.0, 500.0],
                    [x + 80.0, 560.0],
                    [x, 560.0],
                    [x, 480.0],
                    [280.0, 480.0],
                ])]
            } else {
                vec![polygon_seen(wall.clone()), polygon_seen(square(t))]
            };
            let ev = ot.update(&result(t, seen, VIEW));
            if x + 80.0 > 280.0 {
                union_ids.extend(ev.new);
            }
        }
        assert!(!union_ids.is_empty(), "the union made a track");
        // 6 s after they separated: the wall's track has the wall's shape, the union's is gone,
        // and no static track reaches beyond the wall.
        for tr in ot.confirmed().filter(|tr| !tr.moving) {
            let b = tr.shape.bbox();
            assert!(
                b[0] >= 270.0 && b[1] >= 90.0 && b[2] <= 330.0 && b[3] <= 510.0,
                "a static track beyond the wall: {tr:?}"
            );
        }
        assert!(
            ot.tracks().iter().all(|tr| !union_ids.contains(&tr.id)),
            "the union's track is dropped"
        );
        assert!(ot.confirmed().any(|tr| tr.shape
            == Shape::Polygon {
                vertices: wall.clone()
            }));
        let mv = ot
            .confirmed()
            .find(|tr| tr.moving)
            .expect("the mover's track");
        assert!((mv.velocity_um_s[0] + 5.0).abs() < 0.5, "{mv:?}");
    }
}
