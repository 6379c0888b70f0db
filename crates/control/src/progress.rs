//! Monotone progress along a [`ReferencePath`] and the path-following errors against the
//! current segment: signed cross-track error E_d (eq. 2), the path direction γ, and the
//! look-ahead point at distance L along the path (eq. 17).
//!
//! Segment progress never runs backwards. Each projection looks only at the current segment
//! and the segments that start within a forward search window of it, so one update costs
//! O(window / segment length), independent of the path's length (amortised O(1) per frame).

use crate::path::{ReferencePath, dist};
use helinav_core::Vec2;

/// Default forward search window of a [`PathProgress`], µm (≈ 2.5 look-ahead distances at the
/// default 20 µm/s; a robot moves ≈ 0.7 µm per camera frame).
pub const DEFAULT_WINDOW_UM: f64 = 100.0;

/// The robot's position relative to the path at one instant. Lengths µm, angles rad.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Projection {
    /// Index K of the current segment P_K → P_K+1.
    pub segment: usize,
    /// Arc length of the projection D_K (clamped to the segment, except before the path's start
    /// and past its end, where the first and last segments are extended: then negative or
    /// beyond the length), µm.
    pub s_um: f64,
    /// The projection point D_K, µm.
    pub point_um: Vec2,
    /// Path direction γ of the current segment, rad.
    pub gamma_rad: f64,
    /// Signed cross-track error E_d (eq. 2): the perpendicular distance from the robot to the
    /// current segment's line, positive when the robot is left of the path direction, µm.
    /// Beside a vertex (projection clamped to the segment's end) the distance to the vertex,
    /// with the same sign rule.
    pub cross_track_um: f64,
    /// Distance from the robot to the path along the projection, µm (|E_d| on a segment's
    /// interior).
    pub distance_um: f64,
    /// The robot has passed the line through the path's last vertex perpendicular to the last
    /// segment.
    pub at_end: bool,
    /// Arc length still ahead of the projection, µm (0 at or past the end).
    pub remaining_um: f64,
}

/// The projection of `p` onto segment `k` of `path` (no progress bookkeeping).
///
/// Returns the projection with `s_um` clamped to the segment, except on the first segment
/// before its start and on the last segment past its end, where the segment's line is extended
/// so that E_d stays the perpendicular distance.
pub fn project_on_segment(path: &ReferencePath, k: usize, p: Vec2) -> Projection {
    let (a, b) = path.segment(k);
    let l = path.segment_length_um(k);
    let (ux, uy) = ((b[0] - a[0]) / l, (b[1] - a[1]) / l);
    let (rx, ry) = (p[0] - a[0], p[1] - a[1]);
    let along = rx * ux + ry * uy;
    // eq. 2: (P_K+1 − P_K) × (C_t − P_K) / |P_K+1 − P_K|, positive to the left.
    let cross = ux * ry - uy * rx;
    let last = k + 1 == path.segment_count();
    let at_end = last && along >= l;
    // Before the first vertex the first segment's line is extended backwards too: a robot that
    // starts behind the path sees its perpendicular offset, not its distance to the vertex.
    let before_start = k == 0 && along < 0.0;
    let t = if at_end || before_start {
        along
    } else {
        along.clamp(0.0, l)
    };
    let point = [a[0] + t * ux, a[1] + t * uy];
    let d = dist(point, p);
    let signed = if t > 0.0 && t < l || at_end || before_start {
        cross
    } else {
        // Beside a vertex: distance to the vertex, signed by the side of the segment's line.
        if cross >= 0.0 { d } else { -d }
    };
    let s = path.segment_start_um(k) + t;
    Projection {
        segment: k,
        s_um: s,
        point_um: point,
        gamma_rad: path.segment_heading_rad(k),
        cross_track_um: signed,
        distance_um: d,
        at_end,
        remaining_um: (path.length_um() - s).max(0.0),
    }
}

/// The projection lies at its segment's end vertex (not past the path's end).
fn clamped_at_end(path: &ReferencePath, pr: &Projection) -> bool {
    let k = pr.segment;
    !pr.at_end && pr.s_um >= path.segment_start_um(k) + path.segment_length_um(k) - 1e-9
}

/// A reference path together with the follower's monotone progress along it.
///
/// Replacing the path (a replan, an IAPF local path) means building a new `PathProgress`.
#[derive(Debug, Clone)]
pub struct PathProgress {
    path: ReferencePath,
    segment: usize,
    window_um: f64,
    last: Option<Projection>,
}

impl PathProgress {
    /// Progress at the start of `path`, with the default search window [`DEFAULT_WINDOW_UM`].
    pub fn new(path: ReferencePath) -> Self {
        Self::with_window(path, DEFAULT_WINDOW_UM)
    }

    /// Progress at the start of `path`, searching forward up to `window_um` (µm) of arc length
    /// beyond the current projection each update. A non-finite or negative window is taken as 0
    /// (only the current and the next segment are examined).
    pub fn with_window(path: ReferencePath, window_um: f64) -> Self {
        let window_um = if window_um.is_finite() {
            window_um.max(0.0)
        } else {
            0.0
        };
        PathProgress {
            path,
            segment: 0,
            window_um,
            last: None,
        }
    }

    /// The path being followed.
    pub fn path(&self) -> &ReferencePath {
        &self.path
    }

    /// The current segment index K.
    pub fn segment(&self) -> usize {
        self.segment
    }

    /// The forward search window, µm.
    pub fn window_um(&self) -> f64 {
        self.window_um
    }

    /// The last projection computed by [`PathProgress::update`], if any.
    pub fn last(&self) -> Option<&Projection> {
        self.last.as_ref()
    }

    /// Back to the start of the path.
    pub fn reset(&mut self) {
        self.segment = 0;
        self.last = None;
    }

    /// Projects `p` (µm) onto the path and advances the current segment: among the current
    /// segment and every later segment that starts within the search window ahead of the
    /// current projection (and always the next one), the nearest wins; ties keep the earlier.
    /// The segment index never decreases.
    pub fn update(&mut self, p: Vec2) -> Projection {
        let best = self.peek(p);
        self.segment = best.segment;
        self.last = Some(best);
        best
    }

    /// What [`PathProgress::update`] would return, without advancing.
    pub fn peek(&self, p: Vec2) -> Projection {
        let path = &self.path;
        let mut best = project_on_segment(path, self.segment, p);
        let limit = best.s_um + self.window_um;
        let mut k = self.segment + 1;
        while k < path.segment_count() {
            if k > self.segment + 1 && path.segment_start_um(k) > limit {
                break;
            }
            let cand = project_on_segment(path, k, p);
            // Past a convex vertex the robot is beside both segments' ends: the current one's
            // projection is clamped at its end and the next one's at its start, the same point.
            // The tie goes forward, so that the path direction is the next segment's and the
            // follower turns (kept back, it would steer along the segment it has left).
            let tie_forward =
                clamped_at_end(path, &best) && cand.distance_um <= best.distance_um + 1e-9;
            if cand.distance_um < best.distance_um - 1e-12 || tie_forward {
                best = cand;
            }
            k += 1;
        }
        best
    }

    /// The look-ahead point at arc length `distance_um` beyond `proj` along the path, across
    /// segment joints (eq. 17 sets the distance to L = 2·R_min), µm. Past the last vertex the
    /// last segment is extended in a straight line, so the look-ahead point always exists.
    /// Walks forward from the projection's segment: O(distance / segment length).
    pub fn lookahead(&self, proj: &Projection, distance_um: f64) -> Vec2 {
        self.path
            .point_at_from(proj.segment, proj.s_um + distance_um.max(0.0))
            .0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line() -> ReferencePath {
        ReferencePath::polyline(&[[0.0, 0.0], [100.0, 0.0]]).unwrap()
    }

    #[test]
    fn straight_path_left_and_right() {
        let mut pr = PathProgress::new(line());
        let left = pr.update([30.0, 5.0]);
        assert_eq!(left.cross_track_um, 5.0);
        assert_eq!(left.s_um, 30.0);
        assert_eq!(left.gamma_rad, 0.0);
        let right = pr.update([40.0, -7.0]);
        assert_eq!(right.cross_track_um, -7.0);
        assert!(!right.at_end);
        assert_eq!(right.remaining_um, 60.0);
        // The same line drawn the other way flips the sign (left of the direction of travel).
        let mut rev =
            PathProgress::new(ReferencePath::polyline(&[[100.0, 0.0], [0.0, 0.0]]).unwrap());
        assert_eq!(rev.update([30.0, 5.0]).cross_track_um, -5.0);
    }

    #[test]
    fn behind_the_start_the_first_line_is_extended() {
        let pr = PathProgress::new(line());
        let p = pr.peek([-20.0, -3.0]);
        assert_eq!(p.cross_track_um, -3.0);
        assert_eq!(p.s_um, -20.0);
        assert_eq!(p.point_um, [-20.0, 0.0]);
        assert!(!p.at_end);
        // The look-ahead point is then L ahead on the extended line.
        assert_eq!(pr.lookahead(&p, 30.0), [10.0, 0.0]);
    }

    #[test]
    fn end_detection() {
        let mut pr = PathProgress::new(line());
        let p = pr.update([101.0, 2.0]);
        assert!(p.at_end);
        assert_eq!(p.cross_track_um, 2.0);
        assert_eq!(p.remaining_um, 0.0);
        assert!(!pr.update([99.0, 2.0]).at_end);
    }

    #[test]
    fn progress_never_runs_backwards() {
        // An L-shaped path: along +x then up +y.
        let path = ReferencePath::polyline(&[[0.0, 0.0], [50.0, 0.0], [50.0, 50.0]]).unwrap();
        let mut pr = PathProgress::new(path);
        assert_eq!(pr.update([10.0, 1.0]).segment, 0);
        let p = pr.update([49.0, 20.0]);
        assert_eq!(p.segment, 1);
        // The robot is right of the upward segment (x < 50 is left of +y... check: direction
        // +y, left is −x): x = 49 is left, E_d = +1.
        assert!((p.cross_track_um - 1.0).abs() < 1e-12);
        // Back near the first segment: the index stays at 1.
        let back = pr.update([10.0, 1.0]);
        assert_eq!(back.segment, 1);
    }

    #[test]
    fn vertex_side_sign() {
        // At a convex corner the robot projects beyond the end of segment 0 and before the start
        // of segment 1: the nearest point is the vertex.
        let path = ReferencePath::polyline(&[[0.0, 0.0], [50.0, 0.0], [50.0, 50.0]]).unwrap();
        let pr = PathProgress::new(path);
        let p = pr.peek([53.0, -4.0]);
        assert!((p.distance_um - 5.0).abs() < 1e-12);
        assert!((p.cross_track_um + 5.0).abs() < 1e-12, "{p:?}");
        assert_eq!(p.point_um, [50.0, 0.0]);
    }

    #[test]
    fn past_a_right_angle_corner_progress_moves_to_the_next_segment() {
        // East, then south: a robot 3 µm past the corner on the first segment's line is as
        // far from both segments' ends (the corner); it must follow the southward segment.
        let path = ReferencePath::polyline(&[[0.0, 0.0], [100.0, 0.0], [100.0, -100.0]]).unwrap();
        let mut pp = PathProgress::new(path);
        let _ = pp.update([90.0, 0.5]);
        assert_eq!(pp.segment(), 0);
        let pr = pp.update([103.0, 0.0]);
        assert_eq!(pr.segment, 1, "{pr:?}");
        assert!((pr.gamma_rad + std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    }

    #[test]
    fn window_limits_the_search() {
        // A hairpin: the path comes back 10 µm above itself after 210 µm of arc length. A
        // robot near the far leg is not snapped there while it is still at the start.
        let path = ReferencePath::polyline(&[[0.0, 0.0], [100.0, 0.0], [100.0, 10.0], [0.0, 10.0]])
            .unwrap();
        let mut pr = PathProgress::with_window(path, 50.0);
        let p = pr.update([5.0, 8.0]);
        assert_eq!(p.segment, 0);
        assert_eq!(p.cross_track_um, 8.0);
    }

    #[test]
    fn lookahead_across_a_joint() {
        // Projection at s = 40 on a 50 µm first leg; L = 30 lands 20 µm up the second leg.
        let path = ReferencePath::polyline(&[[0.0, 0.0], [50.0, 0.0], [50.0, 50.0]]).unwrap();
        let mut pr = PathProgress::new(path);
        let p = pr.update([40.0, 3.0]);
        let la = pr.lookahead(&p, 30.0);
        assert!(
            (la[0] - 50.0).abs() < 1e-12 && (la[1] - 20.0).abs() < 1e-12,
            "{la:?}"
        );
        // Across two joints.
        let path = ReferencePath::polyline(&[[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [20.0, 10.0]])
            .unwrap();
        let mut pr = PathProgress::new(path);
        let p = pr.update([5.0, 0.0]);
        let la = pr.lookahead(&p, 20.0);
        assert!(
            (la[0] - 15.0).abs() < 1e-12 && (la[1] - 10.0).abs() < 1e-12,
            "{la:?}"
        );
        // Past the end: the last segment's line is extended.
        let la = pr.lookahead(&p, 40.0);
        assert!(
            (la[0] - 35.0).abs() < 1e-12 && (la[1] - 10.0).abs() < 1e-12,
            "{la:?}"
        );
    }
}
