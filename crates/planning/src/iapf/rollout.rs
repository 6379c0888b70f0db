//! Integration of eq. 14 into a local path (docs/design.md §3.4): at each step, sense the
//! obstacles, run the stuck detector, sum the forces, advance the virtual mass's velocity
//! (capped at v_max) and position.

use super::forces::{
    Forces, Side, add, advance_velocity, attraction, damping, dot, is_ahead, moving_nearest, norm,
    repulsion, rotating_force, scale, sub, unit,
};
use super::params::{IapfError, IapfParams, LocalPlannerKind};
use super::stuck::{StuckDetector, StuckEvent, StuckReason};
use super::{LocalOutcome, LocalPlan, MovingObstacle, StaticQuery};

/// Probe points per direction when choosing the freer side.
const PROBES: usize = 4;

/// Everything a rollout reads, fixed for its duration.
pub(crate) struct World<'a> {
    pub p: &'a IapfParams,
    pub kind: LocalPlannerKind,
    pub q_t: [f64; 2],
    pub static_query: StaticQuery<'a>,
    pub moving: &'a [MovingObstacle],
    /// The time the moving obstacles' centres refer to, s.
    pub t_ref: f64,
}

/// What the obstacles do at one point.
struct Sensed {
    repulsion: [f64; 2],
    clearance_um: f64,
}

/// A static query answer: clearance ρ (µm) and the unit away vector (None on a ridge).
type StaticHit = (f64, Option<[f64; 2]>);

/// What one decision step found.
pub(crate) struct Decision {
    pub forces: Forces,
    pub end: Option<LocalOutcome>,
}

fn finite2(a: [f64; 2]) -> bool {
    a[0].is_finite() && a[1].is_finite()
}

pub(crate) fn check_point(name: &str, a: [f64; 2]) -> Result<(), IapfError> {
    if finite2(a) {
        Ok(())
    } else {
        Err(IapfError::input(
            name,
            format!("must be finite, got [{}, {}]", a[0], a[1]),
        ))
    }
}

pub(crate) fn check_moving(moving: &[MovingObstacle]) -> Result<(), IapfError> {
    for (i, m) in moving.iter().enumerate() {
        check_point(&format!("moving[{i}].center_um"), m.center_um)?;
        check_point(&format!("moving[{i}].velocity_um_s"), m.velocity_um_s)?;
        if !m.radius_um.is_finite() || m.radius_um < 0.0 {
            return Err(IapfError::input(
                format!("moving[{i}].radius_um"),
                format!("must be a finite number ≥ 0, got {}", m.radius_um),
            ));
        }
    }
    Ok(())
}

impl World<'_> {
    /// The static query's answers at `q`, one per obstacle within reach, as (clearance ρ,
    /// unit away or None).
    fn query_static(&self, q: [f64; 2]) -> Result<Vec<StaticHit>, IapfError> {
        let hits = (self.static_query)(q);
        let mut out = Vec::with_capacity(hits.len());
        for n in hits {
            if !n.distance_um.is_finite() || !finite2(n.away) {
                return Err(IapfError::input(
                    "static_query",
                    format!(
                        "answered a non-finite Nearest {{ distance_um: {}, away: [{}, {}] }} at [{}, {}]",
                        n.distance_um, n.away[0], n.away[1], q[0], q[1]
                    ),
                ));
            }
            // A zero gradient (a ridge of the distance field) has no direction: clearance only.
            out.push((n.distance_um - self.p.clearance_offset_um, unit(n.away)));
        }
        Ok(out)
    }

    /// Repulsion (eq. 11, with the angle condition) and the smallest clearance at `q`, time `t`.
    fn sense(&self, q: [f64; 2], v: [f64; 2], t: f64) -> Result<Sensed, IapfError> {
        let p = self.p;
        let mut rep = [0.0, 0.0];
        let mut clearance = f64::INFINITY;
        // Eq. 11 as written: the sum over every obstacle within its range and ahead.
        for (rho, away) in self.query_static(q)? {
            clearance = clearance.min(rho);
            if let Some(away) = away
                && is_ahead(away, q, self.q_t, v)
            {
                rep = add(rep, repulsion(rho, away, p.k_rep, p.influence_um));
            }
        }
        for m in self.moving {
            let Some(n) = moving_nearest(m, q, t - self.t_ref, p.moving_inflation_um) else {
                clearance = clearance.min(-m.radius_um - p.moving_inflation_um);
                continue;
            };
            clearance = clearance.min(n.distance_um);
            let closing = dot(scale(n.away, -1.0), sub(v, m.velocity_um_s)) > 0.0;
            if closing || is_ahead(n.away, q, self.q_t, v) {
                rep = add(
                    rep,
                    repulsion(n.distance_um, n.away, p.k_rep, p.influence_um),
                );
            }
        }
        Ok(Sensed {
            repulsion: rep,
            clearance_um: clearance,
        })
    }

    /// The smallest clearance at `q`, time `t`, capped at λ_o (no obstacle: λ_o).
    fn clearance_capped(&self, q: [f64; 2], t: f64) -> Result<f64, IapfError> {
        let mut c = self.p.influence_um;
        for (rho, _) in self.query_static(q)? {
            c = c.min(rho);
        }
        for m in self.moving {
            let d = moving_nearest(m, q, t - self.t_ref, self.p.moving_inflation_um)
                .map_or(-m.radius_um - self.p.moving_inflation_um, |n| n.distance_um);
            c = c.min(d);
        }
        Ok(c)
    }

    /// The base direction of eq. 13 for the side probes: along ΣF_r, else (q − q_t).
    fn rotation_base(&self, q: [f64; 2], rep: [f64; 2]) -> [f64; 2] {
        unit(rep)
            .or_else(|| unit(sub(q, self.q_t)))
            .unwrap_or([-1.0, 0.0])
    }

    /// The freer side at `q`: summed capped clearance of probe points sideways and diagonally
    /// forward on each side; ties go left.
    fn freer_side(&self, q: [f64; 2], t: f64, base: [f64; 2]) -> Result<Side, IapfError> {
        let toward = unit(sub(self.q_t, q)).unwrap_or(scale(base, -1.0));
        let mut score = [0.0; 2];
        for (k, side) in [Side::Left, Side::Right].into_iter().enumerate() {
            let tangent = rotating_force(base, 1.0, std::f64::consts::FRAC_PI_2, side);
            let diagonal = unit(add(tangent, toward)).unwrap_or(tangent);
            for dir in [tangent, diagonal] {
                for i in 1..=PROBES {
                    let r = self.p.probe_range_um * i as f64 / PROBES as f64;
                    score[k] += self.clearance_capped(add(q, scale(dir, r)), t)?;
                }
            }
        }
        Ok(if score[1] > score[0] + 1e-9 {
            Side::Right
        } else {
            Side::Left
        })
    }

    /// One decision at `(q, v, t)`, step `i` of `n`: the end checks (collision, reached,
    /// horizon), the stuck detector, and the forces.
    pub(crate) fn decide(
        &self,
        det: &mut StuckDetector,
        q: [f64; 2],
        v: [f64; 2],
        t: f64,
        at_horizon: bool,
    ) -> Result<Decision, IapfError> {
        let p = self.p;
        let sensed = self.sense(q, v, t)?;
        let f_att = attraction(q, self.q_t, p.k_att, p.attract_saturation_um);
        let d = norm(sub(q, self.q_t));
        let mut end = None;
        if sensed.clearance_um <= 0.0 {
            end = Some(LocalOutcome::Collision { at_um: q });
        } else if d <= p.target_tolerance_um {
            end = Some(LocalOutcome::Reached);
        } else {
            let ev = det.observe(p, t, q, d, norm(v), f_att, sensed.repulsion);
            match ev {
                StuckEvent::Triggered(reason) => match self.kind {
                    LocalPlannerKind::Apf => {
                        end = Some(if reason == StuckReason::Oscillation {
                            LocalOutcome::Oscillating { at_um: q }
                        } else {
                            LocalOutcome::Stuck { at_um: q, reason }
                        });
                    }
                    LocalPlannerKind::Iapf => {
                        let base = self.rotation_base(q, sensed.repulsion);
                        let side = self.freer_side(q, t, base)?;
                        if !det.engage(p, side, t, d) {
                            end = Some(LocalOutcome::Stuck {
                                at_um: q,
                                reason: StuckReason::AttemptsExhausted,
                            });
                        }
                    }
                },
                StuckEvent::GaveUp => {
                    end = Some(LocalOutcome::Stuck {
                        at_um: q,
                        reason: StuckReason::AttemptsExhausted,
                    });
                }
                StuckEvent::None | StuckEvent::Escaped | StuckEvent::Retried => {}
            }
            if end.is_none() && at_horizon {
                end = Some(LocalOutcome::Horizon);
            }
        }
        // The rotating force acts only while an obstacle pushes: with none in range the
        // printed base (q − q_t) turned by a small θ would drive the robot away for good.
        let rotation = match (self.kind, det.engaged_side(), unit(sensed.repulsion)) {
            (LocalPlannerKind::Iapf, Some(side), Some(base)) => {
                rotating_force(base, p.k_rot, p.rotation_rad(), side)
            }
            _ => [0.0, 0.0],
        };
        Ok(Decision {
            forces: Forces {
                attraction: f_att,
                repulsion: sensed.repulsion,
                rotation,
                damping: damping(v, p.damping),
            },
            end,
        })
    }

    /// Integrates from `(q0, v0, t0)` for up to `n_steps` steps. `first` is the decision at the
    /// start when the caller already made it (the per-frame planner, on its own detector).
    pub(crate) fn run(
        &self,
        det: &mut StuckDetector,
        q0: [f64; 2],
        v0: [f64; 2],
        t0: f64,
        n_steps: usize,
        first: Option<Decision>,
    ) -> Result<LocalPlan, IapfError> {
        let p = self.p;
        let mut path = Vec::with_capacity(n_steps.min(1 << 16) + 1);
        path.push((q0, t0));
        let (mut q, mut v) = (q0, v0);
        let mut first = first;
        let mut start: Option<(Forces, bool, Option<Side>, u32)> = None;
        for i in 0..=n_steps {
            let t = t0 + i as f64 * p.step_s;
            let dec = match first.take() {
                Some(d) => d,
                None => self.decide(det, q, v, t, i == n_steps)?,
            };
            let snapshot = *start.get_or_insert((
                dec.forces,
                det.engaged_side().is_some() && self.kind == LocalPlannerKind::Iapf,
                det.engaged_side(),
                det.attempts(),
            ));
            if let Some(outcome) = dec.end {
                let (forces, stuck_active, side, attempts) = snapshot;
                return Ok(LocalPlan {
                    path,
                    outcome,
                    stuck_active,
                    side: if stuck_active { side } else { None },
                    attempts,
                    forces,
                });
            }
            let f = sub(dec.forces.total(), dec.forces.damping);
            v = advance_velocity(v, f, p.damping, p.step_s, p.speed_um_s);
            q = add(q, scale(v, p.step_s));
            path.push((q, t0 + (i + 1) as f64 * p.step_s));
        }
        // Not reached: the decision at step n_steps always ends the path.
        let (forces, stuck_active, side, attempts) = start.unwrap_or_default();
        Ok(LocalPlan {
            path,
            outcome: LocalOutcome::Horizon,
            stuck_active,
            side,
            attempts,
            forces,
        })
    }
}

/// Number of steps of `step_s` covering `horizon_s` (at least one).
pub(crate) fn steps_for(horizon_s: f64, step_s: f64) -> usize {
    ((horizon_s / step_s) - 1e-9).ceil().max(1.0) as usize
}

/// One-shot local plan (eqs. 9–14): integrates the chosen planner from the robot's position
/// `q0_um`, velocity `v0_um_s` and time `t0_s` toward the local target `q_t_um` for up to
/// `horizon_s`, with a fresh stuck detector. `moving` obstacles' centres refer to `t0_s`.
///
/// Errors name the bad parameter (`replanner.KEY`) or argument (non-finite position, velocity,
/// time, target or horizon, a bad moving obstacle, a non-finite query answer).
#[allow(clippy::too_many_arguments)]
pub fn rollout(
    params: &IapfParams,
    kind: LocalPlannerKind,
    q0_um: [f64; 2],
    v0_um_s: [f64; 2],
    t0_s: f64,
    q_t_um: [f64; 2],
    static_query: StaticQuery<'_>,
    moving: &[MovingObstacle],
    horizon_s: f64,
) -> Result<LocalPlan, IapfError> {
    params.validate()?;
    check_point("q0_um", q0_um)?;
    check_point("v0_um_s", v0_um_s)?;
    check_point("q_t_um", q_t_um)?;
    if !t0_s.is_finite() {
        return Err(IapfError::input(
            "t0_s",
            format!("must be finite, got {t0_s}"),
        ));
    }
    if !horizon_s.is_finite() || horizon_s <= 0.0 || horizon_s / params.step_s > 1.0e7 {
        return Err(IapfError::input(
            "horizon_s",
            format!(
                "must be finite, > 0 and at most 10^7 steps of replanner.step_s, got {horizon_s}"
            ),
        ));
    }
    check_moving(moving)?;
    let world = World {
        p: params,
        kind,
        q_t: q_t_um,
        static_query,
        moving,
        t_ref: t0_s,
    };
    let mut det = StuckDetector::new();
    world.run(
        &mut det,
        q0_um,
        v0_um_s,
        t0_s,
        steps_for(horizon_s, params.step_s),
        None,
    )
}
