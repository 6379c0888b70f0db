//! What the robot hit first (docs/design.md §5, `first_contact`): the run harness, which knows
//! the twin's world, names the obstacle the true footprint overlapped at the first frame in
//! contact, or the wall (the workspace edge is an obstacle, docs/design.md §3.10).

use helinav_core::Shape;
use helinav_supervisor::metrics::{FirstContact, Metrics};
use helinav_twin::footprint::Footprint;
use helinav_twin::world::World;

/// A short description of a shape, µm.
pub fn describe_shape(s: &Shape) -> String {
    match s {
        Shape::Circle { center, radius } => format!(
            "circle at ({:.0}, {:.0}) µm, radius {:.0} µm",
            center[0], center[1], radius
        ),
        Shape::Rect { min, max } => format!(
            "rect ({:.0}, {:.0})–({:.0}, {:.0}) µm",
            min[0], min[1], max[0], max[1]
        ),
        Shape::Polygon { vertices } => format!("polygon of {} vertices", vertices.len()),
    }
}

/// The obstacle of `world` that footprint `fp` overlaps at `t_s`: the first static obstacle
/// (`world.obstacles[i]`), else the first event present at `t_s` (`world.events[i]`, in its
/// moved position), else the first blocked map cell (`map cell (column, row)`); `None` when
/// the footprint overlaps nothing.
pub fn obstacle_hit(world: &World, fp: &Footprint, t_s: f64) -> Option<String> {
    shape_hit(world, fp)
        .or_else(|| event_hit(world, fp, t_s))
        .or_else(|| map_hit(world, fp))
}

/// As [`obstacle_hit`] for the static world only: the obstacles, then the map's cells.
pub fn static_obstacle_hit(world: &World, fp: &Footprint) -> Option<String> {
    shape_hit(world, fp).or_else(|| map_hit(world, fp))
}

fn shape_hit(world: &World, fp: &Footprint) -> Option<String> {
    world
        .obstacles
        .iter()
        .position(|s| fp.overlaps(s))
        .map(|i| {
            format!(
                "world.obstacles[{i}] ({})",
                describe_shape(&world.obstacles[i])
            )
        })
}

fn event_hit(world: &World, fp: &Footprint, t_s: f64) -> Option<String> {
    world.events.iter().enumerate().find_map(|(i, e)| {
        e.shape_at(t_s)
            .filter(|s| fp.overlaps(s))
            .map(|s| format!("world.events[{i}] ({})", describe_shape(&s)))
    })
}

fn map_hit(world: &World, fp: &Footprint) -> Option<String> {
    let m = world.map.as_ref()?;
    let g = m.grid();
    let bb = fp.bbox();
    for (c, r) in g.blocked_cells() {
        let [x0, y0, x1, y1] = g.cell_bounds_world(c, r);
        if x1 < bb[0] || x0 > bb[2] || y1 < bb[1] || y0 > bb[3] {
            continue;
        }
        let cell = Shape::Rect {
            min: [x0, y0],
            max: [x1, y1],
        };
        if fp.overlaps(&cell) {
            return Some(format!(
                "map cell ({c}, {r}) at ({:.0}, {:.0}) µm",
                0.5 * (x0 + x1),
                0.5 * (y0 + y1)
            ));
        }
    }
    None
}

/// The wall nearest the footprint `fp`: `wall x = 0 µm`, `wall x = W µm`, `wall y = 0 µm` or
/// `wall y = H µm` (the workspace edge, `world.width_um` × `world.height_um`).
pub fn nearest_wall(world: &World, fp: &Footprint) -> String {
    let b = fp.bbox();
    let (w, h) = (world.width_um, world.height_um);
    let walls = [
        (b[0], "x = 0 µm".to_string()),
        (w - b[2], format!("x = {w:.0} µm")),
        (b[1], "y = 0 µm".to_string()),
        (h - b[3], format!("y = {h:.0} µm")),
    ];
    let (_, which) = walls
        .into_iter()
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .expect("four walls");
    format!("wall {which}")
}

/// Fills `metrics.first_contact.obstacle` from the world, the robot's footprint
/// (`length_um` × `width_um`) at the first contact's true pose: the obstacle it overlaps, else
/// the wall it touched (a collision frame that overlaps no obstacle is a wall contact: the twin
/// counts a frame in which its walls held the body, whose sampled pose may lie up to the
/// wobble amplitude off the edge).
pub fn name_first_contact(metrics: &mut Metrics, world: &World, length_um: f64, width_um: f64) {
    if let Some(FirstContact {
        t_s,
        x_um,
        y_um,
        heading_rad,
        obstacle,
    }) = metrics.first_contact.as_mut()
    {
        let fp = Footprint::new([*x_um, *y_um], *heading_rad, length_um, width_um);
        *obstacle =
            Some(obstacle_hit(world, &fp, *t_s).unwrap_or_else(|| nearest_wall(world, &fp)));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_the_overlapped_obstacle() {
        let mut w = World::empty(1000.0, 1000.0);
        w.obstacles.push(Shape::Circle {
            center: [100.0, 100.0],
            radius: 20.0,
        });
        w.obstacles.push(Shape::Rect {
            min: [500.0, 500.0],
            max: [600.0, 600.0],
        });
        // Body 80 × 30 µm along +x, its nose 5 µm into the rectangle's left side.
        let fp = Footprint::new([465.0, 550.0], 0.0, 80.0, 30.0);
        let hit = obstacle_hit(&w, &fp, 0.0).expect("overlap");
        assert!(hit.starts_with("world.obstacles[1] (rect"), "{hit}");
        // 5 µm short of it: nothing.
        let fp = Footprint::new([455.0, 550.0], 0.0, 80.0, 30.0);
        assert_eq!(obstacle_hit(&w, &fp, 0.0), None);
    }

    #[test]
    fn a_contact_that_overlaps_no_obstacle_names_the_nearest_wall() {
        let w = World::empty(1000.0, 1321.0);
        // Body 80 × 30 µm along +x, its top 1 µm below the edge y = 1321.
        let fp = Footprint::new([500.0, 1305.0], 0.0, 80.0, 30.0);
        assert_eq!(nearest_wall(&w, &fp), "wall y = 1321 µm");
        let fp = Footprint::new([42.0, 600.0], 0.0, 80.0, 30.0);
        assert_eq!(nearest_wall(&w, &fp), "wall x = 0 µm");
    }
}
