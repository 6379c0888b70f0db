//! Every obstacle within reach of a point, one answer each (docs/design.md §3.4): what IAPF's
//! repulsion sums (eq. 11's Σ over obstacles), from the same world model the planner and the
//! blockage check read. The known shapes answer with their exact signed distance, the four
//! walls of the workspace with theirs (SPEC §3.10: the dish wall is an obstacle for every
//! stage), and a prior map with its nearest blocked cell.

use super::clearance::nearest_square;
use super::error::{WorldError, check_point};
use super::model::WorldModel;

/// Step of the central differences that give a shape's distance gradient, µm.
const GRADIENT_STEP_UM: f64 = 0.05;

/// Which obstacle an answer is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NearSource {
    /// A known obstacle shape (track id).
    Shape(u32),
    /// The workspace edge: 0 = x = 0, 1 = x = width, 2 = y = 0, 3 = y = height.
    Wall(u8),
    /// The nearest blocked cell of the prior map.
    Prior,
}

/// One obstacle near a point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NearObstacle {
    /// Signed distance from the point to the obstacle's boundary, µm (negative inside).
    pub distance_um: f64,
    /// Unit vector in which the distance grows (from the obstacle toward the point); `[0, 0]`
    /// where it has no direction (a ridge inside a shape, the inside of a prior cell).
    pub away: [f64; 2],
    /// Which obstacle.
    pub source: NearSource,
}

fn unit_or_zero(v: [f64; 2]) -> [f64; 2] {
    let n = v[0].hypot(v[1]);
    if n > 1e-12 {
        [v[0] / n, v[1] / n]
    } else {
        [0.0, 0.0]
    }
}

impl WorldModel {
    /// The obstacles whose boundary lies within `reach_um` of `p_um` (signed distance ≤ reach):
    /// each known shape (exact distance, gradient by central differences), each workspace wall,
    /// and, with a prior map, its nearest blocked cell within `min(reach, cap)`. Errors on a
    /// non-finite point or a negative or non-finite reach.
    pub fn obstacles_near(
        &self,
        p_um: [f64; 2],
        reach_um: f64,
    ) -> Result<Vec<NearObstacle>, WorldError> {
        check_point("p_um", p_um)?;
        if !(reach_um.is_finite() && reach_um >= 0.0) {
            return Err(WorldError::BadArgument(format!(
                "reach_um must be a finite number ≥ 0, got {reach_um}"
            )));
        }
        let mut out = Vec::new();
        let [x, y] = p_um;
        for (id, sh) in self.obstacles() {
            let b = sh.bbox();
            let dx = (b[0] - x).max(x - b[2]).max(0.0);
            let dy = (b[1] - y).max(y - b[3]).max(0.0);
            if dx.hypot(dy) > reach_um {
                continue;
            }
            let d = sh.signed_distance(p_um);
            if d > reach_um {
                continue;
            }
            let e = GRADIENT_STEP_UM;
            let g = [
                sh.signed_distance([x + e, y]) - sh.signed_distance([x - e, y]),
                sh.signed_distance([x, y + e]) - sh.signed_distance([x, y - e]),
            ];
            out.push(NearObstacle {
                distance_um: d,
                away: unit_or_zero(g),
                source: NearSource::Shape(id),
            });
        }
        let (w, h) = (self.config().width_um, self.config().height_um);
        for (k, d, away) in [
            (0u8, x, [1.0, 0.0]),
            (1, w - x, [-1.0, 0.0]),
            (2, y, [0.0, 1.0]),
            (3, h - y, [0.0, -1.0]),
        ] {
            if d <= reach_um {
                out.push(NearObstacle {
                    distance_um: d,
                    away,
                    source: NearSource::Wall(k),
                });
            }
        }
        if let Some(prior) = self.prior()
            && let Some(n) = nearest_square(prior, p_um, reach_um.min(self.cap_um()), false)
        {
            out.push(NearObstacle {
                distance_um: n.dist_um,
                away: unit_or_zero([x - n.point_um[0], y - n.point_um[1]]),
                source: NearSource::Prior,
            });
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world_model::WorldConfig;
    use helinav_core::Shape;

    fn world() -> WorldModel {
        WorldModel::new(WorldConfig {
            width_um: 400.0,
            height_um: 300.0,
            cell_um: 5.0,
            inflation_radius_um: 20.0,
            distance_cap_um: 100.0,
        })
        .unwrap()
    }

    #[test]
    fn each_shape_and_wall_within_reach_answers_once_with_its_exact_distance() {
        let mut w = world();
        w.add_obstacle(
            1,
            &Shape::Circle {
                center: [100.0, 100.0],
                radius: 20.0,
            },
        )
        .unwrap();
        w.add_obstacle(
            2,
            &Shape::Rect {
                min: [150.0, 80.0],
                max: [170.0, 120.0],
            },
        )
        .unwrap();
        w.add_obstacle(
            3,
            &Shape::Circle {
                center: [350.0, 250.0],
                radius: 10.0,
            },
        )
        .unwrap();
        let near = w.obstacles_near([130.0, 100.0], 40.0).unwrap();
        // The circle (10 µm to its surface, pushing +x) and the rectangle (20 µm, pushing −x);
        // the far circle and every wall (≥ 100 µm) are out of reach.
        assert_eq!(near.len(), 2, "{near:?}");
        let c = near
            .iter()
            .find(|n| n.source == NearSource::Shape(1))
            .unwrap();
        assert!((c.distance_um - 10.0).abs() < 1e-9);
        assert!((c.away[0] - 1.0).abs() < 1e-6 && c.away[1].abs() < 1e-6);
        let r = near
            .iter()
            .find(|n| n.source == NearSource::Shape(2))
            .unwrap();
        assert!((r.distance_um - 20.0).abs() < 1e-9);
        assert!((r.away[0] + 1.0).abs() < 1e-6);
    }

    #[test]
    fn the_walls_are_obstacles_pushing_inward() {
        let w = world();
        let near = w.obstacles_near([10.0, 290.0], 30.0).unwrap();
        let mut walls: Vec<_> = near
            .iter()
            .map(|n| (n.source, n.distance_um, n.away))
            .collect();
        walls.sort_by(|a, b| a.1.total_cmp(&b.1));
        assert_eq!(
            walls,
            vec![
                (NearSource::Wall(0), 10.0, [1.0, 0.0]),
                (NearSource::Wall(3), 10.0, [0.0, -1.0]),
            ]
        );
        assert!(w.obstacles_near([200.0, 150.0], 100.0).unwrap().is_empty());
        assert!(w.obstacles_near([f64::NAN, 1.0], 1.0).is_err());
        assert!(w.obstacles_near([1.0, 1.0], -1.0).is_err());
    }
}
