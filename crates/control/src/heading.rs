//! The yaw error E_θ (eq. 3): the angle between the path direction and the robot's course.
//!
//! Eq. 3 gives |E_θ| = arccos of the normalised dot product of the segment P_K → P_K+1 and the
//! displacement C_t−1 → C_t. helinav keeps the sign (positive when the course points left of
//! the path direction, like E_d), computed as atan2(cross, dot): its magnitude is eq. 3's angle
//! and it is well conditioned near 0 and π, where arccos is not.
//!
//! The course can come from consecutive positions (eq. 3 proper, [`CourseFromPositions`], over
//! a window of frames to average out the wobble at the field frequency), from the measured body
//! axis, or from a velocity estimate (the ESO's g + D̂).

use helinav_core::{Vec2, wrap_angle};
use std::collections::VecDeque;

/// Displacements shorter than this give no course, µm.
pub const MIN_DISPLACEMENT_UM: f64 = 1e-6;

/// Signed E_θ (eq. 3) between the segment `p_k → p_k1` and the displacement `c_prev → c_now`,
/// rad in (−π, π], positive when the displacement points left of the segment. `None` when either
/// vector is shorter than [`MIN_DISPLACEMENT_UM`].
pub fn heading_error_from_positions(
    p_k: Vec2,
    p_k1: Vec2,
    c_prev: Vec2,
    c_now: Vec2,
) -> Option<f64> {
    let s = [p_k1[0] - p_k[0], p_k1[1] - p_k[1]];
    let c = [c_now[0] - c_prev[0], c_now[1] - c_prev[1]];
    if s[0].hypot(s[1]) < MIN_DISPLACEMENT_UM || c[0].hypot(c[1]) < MIN_DISPLACEMENT_UM {
        return None;
    }
    let cross = s[0] * c[1] - s[1] * c[0];
    let dot = s[0] * c[0] + s[1] * c[1];
    Some(cross.atan2(dot))
}

/// Signed heading error of a course direction `course_rad` against the path direction
/// `gamma_rad`, wrapped to (−π, π], rad.
pub fn heading_error(gamma_rad: f64, course_rad: f64) -> f64 {
    wrap_angle(course_rad - gamma_rad)
}

/// The course over ground from the positions of the last `window` frames: the direction of
/// C_t − C_t−window (eq. 3 uses window = 1). Keeps `window + 1` positions; O(1) per frame.
#[derive(Debug, Clone)]
pub struct CourseFromPositions {
    window: usize,
    history: VecDeque<Vec2>,
}

impl CourseFromPositions {
    /// A course estimator over `window` frames (at least 1).
    pub fn new(window: usize) -> Self {
        let window = window.max(1);
        CourseFromPositions {
            window,
            history: VecDeque::with_capacity(window + 1),
        }
    }

    /// The window, frames.
    pub fn window(&self) -> usize {
        self.window
    }

    /// Forgets every position.
    pub fn reset(&mut self) {
        self.history.clear();
    }

    /// Adds the newest position (µm) and returns the course, rad, once there is a displacement
    /// (from the oldest kept position; `None` before the second position or when it is shorter
    /// than [`MIN_DISPLACEMENT_UM`]).
    pub fn push(&mut self, p: Vec2) -> Option<f64> {
        if self.history.len() == self.window + 1 {
            self.history.pop_front();
        }
        self.history.push_back(p);
        self.course()
    }

    /// The current course, rad (see [`CourseFromPositions::push`]).
    pub fn course(&self) -> Option<f64> {
        let a = *self.history.front()?;
        let b = *self.history.back()?;
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        if dx.hypot(dy) < MIN_DISPLACEMENT_UM {
            None
        } else {
            Some(dy.atan2(dx))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn magnitude_is_eq3_and_sign_is_left_positive() {
        let cases = [
            ([1.0, 1.0], PI / 4.0),
            ([1.0, -1.0], -PI / 4.0),
            ([-1.0, 0.0], PI),
            ([0.0, 2.0], PI / 2.0),
        ];
        for (c, expect) in cases {
            let e = heading_error_from_positions(
                [0.0, 0.0],
                [10.0, 0.0],
                [5.0, 5.0],
                [5.0 + c[0], 5.0 + c[1]],
            )
            .unwrap();
            assert!((e - expect).abs() < 1e-12, "{c:?}: {e}");
            // eq. 3 literally: arccos(s·c / |s||c|).
            let acos = ((10.0 * c[0]) / (10.0 * c[0].hypot(c[1]))).acos();
            assert!((e.abs() - acos).abs() < 1e-12);
        }
        assert!(
            heading_error_from_positions([0.0, 0.0], [1.0, 0.0], [2.0, 2.0], [2.0, 2.0]).is_none()
        );
    }

    #[test]
    fn wraps() {
        assert!((heading_error(PI - 0.1, -PI + 0.1) - 0.2).abs() < 1e-12);
        assert!((heading_error(0.3, 0.1) + 0.2).abs() < 1e-12);
    }

    #[test]
    fn course_over_a_window_cancels_a_periodic_wobble() {
        // Straight motion along +y at 0.5 µm/frame with a ±1 µm wobble in x of period 4 frames:
        // over a 4-frame window the wobble cancels exactly.
        let mut c = CourseFromPositions::new(4);
        let mut last = None;
        for k in 0..20 {
            let wob = [0.0, 1.0, 0.0, -1.0][k % 4];
            last = c.push([wob, 0.5 * k as f64]);
            if k < 1 {
                assert!(last.is_none());
            }
        }
        assert!((last.unwrap() - PI / 2.0).abs() < 1e-12);
    }
}
