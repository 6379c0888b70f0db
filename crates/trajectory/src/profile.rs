//! Time allocation: a trapezoidal speed profile along the path's arc length.
//!
//! The robot starts at speed `v_start` (0 for rest-to-rest, the current speed when replanning),
//! accelerates at `a` to the cruise speed `v_c`, cruises, and decelerates at `a` to rest at the
//! end of the path (a triangle when the path is too short to reach `v_c`). Segment durations are
//! the profile's times between the joints' arc lengths; the profile also parameterises the
//! guidance path f_d(t) of eq. 8 by time.

/// One phase of constant acceleration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Phase {
    /// Start time, s.
    pub t0: f64,
    /// End time, s.
    pub t1: f64,
    /// Arc length at the start, µm.
    pub s0: f64,
    /// Speed at the start, µm/s.
    pub v0: f64,
    /// Acceleration during the phase, µm/s².
    pub acc: f64,
}

impl Phase {
    fn s_at(&self, t: f64) -> f64 {
        let d = t - self.t0;
        self.s0 + self.v0 * d + 0.5 * self.acc * d * d
    }
}

/// A speed profile over arc length `[0, length_um]`.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedProfile {
    /// The phases in time order (1 to 3 of them; none for a zero-length path).
    pub phases: Vec<Phase>,
    /// Total arc length, µm.
    pub length_um: f64,
}

impl SpeedProfile {
    /// The trapezoid (or triangle) for a path of `length_um` µm, entered at `v_start` µm/s and
    /// left at rest, cruising at `v_c` µm/s with acceleration `a` µm/s² (all > 0 but `v_start`).
    pub fn trapezoid(length_um: f64, v_start: f64, v_c: f64, a: f64) -> Self {
        let len = length_um.max(0.0);
        let vs = v_start.clamp(0.0, v_c);
        let mut phases = Vec::new();
        if len <= 0.0 {
            return SpeedProfile {
                phases,
                length_um: 0.0,
            };
        }
        let stop = vs * vs / (2.0 * a);
        if stop >= len {
            // Only a braking phase, harder than `a` if it must be.
            let acc = -vs * vs / (2.0 * len);
            let t1 = vs / -acc;
            phases.push(Phase {
                t0: 0.0,
                t1,
                s0: 0.0,
                v0: vs,
                acc,
            });
        } else {
            let d_up = (v_c * v_c - vs * vs) / (2.0 * a);
            let d_down = v_c * v_c / (2.0 * a);
            let (vp, cruise) = if d_up + d_down <= len {
                (v_c, len - d_up - d_down)
            } else {
                (((2.0 * a * len + vs * vs) / 2.0).sqrt(), 0.0)
            };
            let t_up = (vp - vs) / a;
            let s_up = (vp * vp - vs * vs) / (2.0 * a);
            let mut t = 0.0;
            if t_up > 0.0 {
                phases.push(Phase {
                    t0: 0.0,
                    t1: t_up,
                    s0: 0.0,
                    v0: vs,
                    acc: a,
                });
                t = t_up;
            }
            if cruise > 0.0 {
                phases.push(Phase {
                    t0: t,
                    t1: t + cruise / vp,
                    s0: s_up,
                    v0: vp,
                    acc: 0.0,
                });
                t += cruise / vp;
            }
            phases.push(Phase {
                t0: t,
                t1: t + vp / a,
                s0: s_up + cruise,
                v0: vp,
                acc: -a,
            });
        }
        SpeedProfile {
            phases,
            length_um: len,
        }
    }

    /// Total time, s.
    pub fn duration(&self) -> f64 {
        self.phases.last().map_or(0.0, |p| p.t1)
    }

    /// Arc length reached at time `t` (clamped to the profile), µm.
    pub fn s_at(&self, t: f64) -> f64 {
        let Some(last) = self.phases.last() else {
            return 0.0;
        };
        if t >= last.t1 {
            return self.length_um;
        }
        for ph in &self.phases {
            if t <= ph.t1 {
                return ph.s_at(t.max(ph.t0)).min(self.length_um);
            }
        }
        self.length_um
    }

    /// Time at which arc length `s` is reached (clamped), s.
    pub fn t_at(&self, s: f64) -> f64 {
        if self.phases.is_empty() || s <= 0.0 {
            return 0.0;
        }
        if s >= self.length_um {
            return self.duration();
        }
        for ph in &self.phases {
            let s1 = ph.s_at(ph.t1);
            if s <= s1 || std::ptr::eq(ph, self.phases.last().unwrap()) {
                let ds = (s - ph.s0).max(0.0);
                let disc = (ph.v0 * ph.v0 + 2.0 * ph.acc * ds).max(0.0);
                let den = ph.v0 + disc.sqrt();
                let dt = if den > 0.0 { 2.0 * ds / den } else { 0.0 };
                return (ph.t0 + dt).min(ph.t1);
            }
        }
        self.duration()
    }

    /// The phase boundaries strictly inside `(t_a, t_b)`, s.
    pub fn breaks_in(&self, t_a: f64, t_b: f64) -> Vec<f64> {
        self.phases
            .iter()
            .map(|p| p.t1)
            .filter(|&t| t > t_a && t < t_b)
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trapezoid_times_are_closed_form() {
        // 1000 µm at 20 µm/s, a = 10: 2 s up (20 µm), 48 s cruise (960 µm), 2 s down.
        let p = SpeedProfile::trapezoid(1000.0, 0.0, 20.0, 10.0);
        assert!((p.duration() - 52.0).abs() < 1e-9);
        assert!((p.t_at(20.0) - 2.0).abs() < 1e-9);
        assert!((p.t_at(500.0) - (2.0 + 480.0 / 20.0)).abs() < 1e-9);
        assert!((p.t_at(995.0) - (52.0 - 1.0)).abs() < 1e-9);
        for k in 0..=100 {
            let s = k as f64 * 10.0;
            assert!((p.s_at(p.t_at(s)) - s).abs() < 1e-9);
        }
        // Triangle: 10 µm at a = 10 → peak 10 µm/s after 1 s, total 2 s.
        let q = SpeedProfile::trapezoid(10.0, 0.0, 20.0, 10.0);
        assert!((q.duration() - 2.0).abs() < 1e-9);
        // Entered at speed: 0 → no up-phase needed at cruise speed.
        let r = SpeedProfile::trapezoid(100.0, 20.0, 20.0, 10.0);
        assert!((r.duration() - (80.0 / 20.0 + 20.0 / 10.0)).abs() < 1e-9);
    }
}
