//! The artificial forces of eqs. 10–14 as free functions over plain data (docs/design.md §3.4).
//!
//! Forces are accelerations of the virtual unit mass, µm/s² (see [`super::params`]).
//! Vectors are `[x, y]` in the world frame.

use super::{MovingObstacle, Nearest};

/// Clearance below which the repulsion is evaluated as if the clearance were this value, µm:
/// keeps the force finite (about 2·10¹⁵ µm/s² with the default gain) on or inside a surface.
pub const MIN_CLEARANCE_UM: f64 = 1e-3;

/// Which way the rotating force turns, as seen from the robot looking at its target.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Side {
    /// Escape to the robot's left (counter-clockwise of the target direction).
    Left,
    /// Escape to the robot's right (clockwise of the target direction).
    Right,
}

impl Side {
    /// The other side.
    pub fn flipped(self) -> Side {
        match self {
            Side::Left => Side::Right,
            Side::Right => Side::Left,
        }
    }
}

/// The force terms at one point, µm/s² (for logging and for the rollout).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Forces {
    /// F_a, eq. 10 (saturated).
    pub attraction: [f64; 2],
    /// ΣF_r over the obstacles in range and ahead, eq. 11.
    pub repulsion: [f64; 2],
    /// F_s, eq. 13 (zero unless the rotating mode is on).
    pub rotation: [f64; 2],
    /// −k v, eq. 14.
    pub damping: [f64; 2],
}

impl Forces {
    /// u of eq. 14: F_a + ΣF_r + F_s − k v.
    pub fn total(&self) -> [f64; 2] {
        add(
            add(self.attraction, self.repulsion),
            add(self.rotation, self.damping),
        )
    }
}

pub(crate) fn add(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] + b[0], a[1] + b[1]]
}

pub(crate) fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

pub(crate) fn scale(a: [f64; 2], s: f64) -> [f64; 2] {
    [a[0] * s, a[1] * s]
}

pub(crate) fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

pub(crate) fn norm(a: [f64; 2]) -> f64 {
    a[0].hypot(a[1])
}

/// `a / |a|`, or `None` for a (near-)zero vector.
pub(crate) fn unit(a: [f64; 2]) -> Option<[f64; 2]> {
    let n = norm(a);
    (n > 1e-12).then(|| [a[0] / n, a[1] / n])
}

/// `a` rotated counter-clockwise by `angle_rad`.
pub fn rotate(a: [f64; 2], angle_rad: f64) -> [f64; 2] {
    let (s, c) = angle_rad.sin_cos();
    [c * a[0] - s * a[1], s * a[0] + c * a[1]]
}

/// Attractive potential U_a of eq. 10, saturated: ½ k_a d² for d = ‖q − q_t‖ ≤ d_s, and the
/// conic k_a d_s (d − d_s/2) beyond (same value and slope at d_s), µm²/s².
pub fn attraction_potential(q: [f64; 2], q_t: [f64; 2], k_att: f64, saturation_um: f64) -> f64 {
    let d = norm(sub(q, q_t));
    if d <= saturation_um {
        0.5 * k_att * d * d
    } else {
        k_att * saturation_um * (d - 0.5 * saturation_um)
    }
}

/// Attractive force F_a = −∇U_a (eq. 10): −k_a (q − q_t), its magnitude capped at
/// k_a · saturation_um so that a far target does not dominate the repulsion, µm/s².
pub fn attraction(q: [f64; 2], q_t: [f64; 2], k_att: f64, saturation_um: f64) -> [f64; 2] {
    let e = sub(q, q_t);
    let d = norm(e);
    if d <= saturation_um {
        scale(e, -k_att)
    } else {
        scale(e, -k_att * saturation_um / d)
    }
}

/// Repulsive potential U_r of eq. 11 as a function of the clearance ρ to the obstacle's
/// surface: ½ k_r (1/ρ − 1/λ)² for ρ < λ, 0 beyond, µm²/s². ρ is clamped below at
/// [`MIN_CLEARANCE_UM`].
pub fn repulsion_potential(rho_um: f64, k_rep: f64, influence_um: f64) -> f64 {
    if rho_um >= influence_um {
        return 0.0;
    }
    let r = rho_um.max(MIN_CLEARANCE_UM);
    let g = 1.0 / r - 1.0 / influence_um;
    0.5 * k_rep * g * g
}

/// Repulsive force F_r = −∇U_r (eq. 11): k_r (1/ρ − 1/λ)(1/ρ²) · away for ρ < λ, 0 beyond,
/// µm/s². `away` is the unit vector from the nearest obstacle point to the robot (∇ρ).
pub fn repulsion(rho_um: f64, away: [f64; 2], k_rep: f64, influence_um: f64) -> [f64; 2] {
    if rho_um >= influence_um {
        return [0.0, 0.0];
    }
    let r = rho_um.max(MIN_CLEARANCE_UM);
    let m = k_rep * (1.0 / r - 1.0 / influence_um) / (r * r);
    scale(away, m)
}

/// Eq. 11's angle condition: the obstacle (seen along −`away` from the robot) lies in the
/// half-plane ahead of the target direction (q_t − q) or of the motion direction `v`. An
/// obstacle behind both cannot be approached by the next step, so it does not push.
pub fn is_ahead(away: [f64; 2], q: [f64; 2], q_t: [f64; 2], v: [f64; 2]) -> bool {
    let toward = scale(away, -1.0);
    dot(toward, sub(q_t, q)) > 0.0 || dot(toward, v) > 0.0
}

/// A moving obstacle predicted at constant velocity `dt_s` after the time its centre refers
/// to, seen from `q`: clearance to its surface grown by `inflation_um`, and the unit vector
/// from it to `q` (`None` when `q` is at its centre).
pub fn moving_nearest(
    ob: &MovingObstacle,
    q: [f64; 2],
    dt_s: f64,
    inflation_um: f64,
) -> Option<Nearest> {
    let c = add(ob.center_um, scale(ob.velocity_um_s, dt_s));
    let e = sub(q, c);
    let away = unit(e)?;
    Some(Nearest {
        distance_um: norm(e) - ob.radius_um - inflation_um,
        away,
    })
}

/// The rotating force F_s of eq. 13 (our reading, see the module doc of [`crate::iapf`]):
/// k_s · T_R(θ) · `base`, where `base` is the unit direction from the obstacles toward the robot
/// (the direction of ΣF_r, which at the stuck point is (q − q_t)/‖q − q_t‖ as printed) and T_R
/// turns it by θ ∈ (0, 90°] toward `side`: θ = 90° is tangential to the obstacle, smaller θ
/// adds a back-off component k_s cos θ, µm/s².
pub fn rotating_force(base: [f64; 2], k_rot: f64, rotation_rad: f64, side: Side) -> [f64; 2] {
    // base points back from the obstacle; turning it clockwise moves it to the robot's left.
    let angle = match side {
        Side::Left => -rotation_rad,
        Side::Right => rotation_rad,
    };
    scale(rotate(base, angle), k_rot)
}

/// The damping term −k v of eq. 14, µm/s².
pub fn damping(v: [f64; 2], k: f64) -> [f64; 2] {
    scale(v, -k)
}

/// Advances the velocity of the virtual mass over `dt_s` under v̇ = F − k v with F held
/// constant (exact solution, stable for any k·dt), then caps its magnitude at `v_max`, µm/s.
pub fn advance_velocity(v: [f64; 2], f: [f64; 2], k: f64, dt_s: f64, v_max: f64) -> [f64; 2] {
    let terminal = scale(f, 1.0 / k);
    let next = add(terminal, scale(sub(v, terminal), (-k * dt_s).exp()));
    let n = norm(next);
    if n > v_max {
        scale(next, v_max / n)
    } else {
        next
    }
}
