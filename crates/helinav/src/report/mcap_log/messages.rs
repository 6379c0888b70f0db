//! The ROS 2 topics of `run.mcap`: poses, plans, map, camera, currents, errors, mode.

use super::{Collector, Topic};
use helinav_harness::RunResult;
use helinav_planning::OccupancyGrid as Grid;
use helinav_rosmsg::convert::{camera_msgs, occupancy_grid, path, pose_stamped};
use helinav_rosmsg::*;

/// The world model as a `nav_msgs/OccupancyGrid`: 100 where the camera showed an obstacle,
/// 50 in its inflation only, 0 free; ROS row 0 is the grid's bottom row (smallest y), the
/// origin the workspace corner (0, 0).
pub(crate) fn occupancy(t_s: f64, blocked: &Grid, inflated: &Grid) -> OccupancyGrid {
    let (w, h) = (blocked.width, blocked.height);
    let same_size = inflated.width == w && inflated.height == h;
    occupancy_grid(t_s, w, h, blocked.cell_um, |c, r| {
        if blocked.is_blocked(c, r) {
            100
        } else if same_size && inflated.is_blocked(c, r) {
            50
        } else {
            0
        }
    })
}

/// Queues the ROS 2 topics of `r`.
pub(crate) fn collect(c: &mut Collector, r: &RunResult) {
    let pose = c.topic(Topic::ros("/helinav/pose", PoseStamped::DEF));
    let est = c.topic(Topic::ros("/helinav/pose_estimate", PoseStamped::DEF));
    let currents = c.topic(Topic::ros("/helinav/coil_currents", Float64MultiArray::DEF));
    let errors = c.topic(Topic::ros("/helinav/errors", Float64MultiArray::DEF));
    let command = c.topic(Topic::ros("/helinav/command", Float64MultiArray::DEF));
    let mode = c.topic(Topic::ros("/helinav/mode", StringMsg::DEF));
    let plan = c.topic(Topic::ros("/helinav/plan", Path::DEF));
    let log = &r.outcome.log;
    for row in log {
        let t = row.t_s;
        c.push(
            pose,
            t,
            pose_stamped(t, row.true_um, row.true_heading_rad).to_cdr(),
        );
        if let (Some(p), Some(h)) = (row.est_um, row.est_heading_rad) {
            c.push(est, t, pose_stamped(t, p, h).to_cdr());
        }
        c.push(
            currents,
            t,
            Float64MultiArray::vector("coil_current_a", row.currents_a.clone()).to_cdr(),
        );
        c.push(
            errors,
            t,
            Float64MultiArray::vector("e_d_um,e_theta_rad", vec![row.e_d_um, row.e_theta_rad])
                .to_cdr(),
        );
        c.push(
            command,
            t,
            Float64MultiArray::vector(
                "cmd_heading_rad,cmd_speed_um_s,cmd_frequency_hz,field_scale",
                vec![
                    row.cmd_heading_rad,
                    row.cmd_speed_um_s,
                    row.cmd_frequency_hz,
                    row.field_scale,
                ],
            )
            .to_cdr(),
        );
        c.push(
            mode,
            t,
            StringMsg {
                data: row.mode.as_str().to_string(),
            }
            .to_cdr(),
        );
    }
    let t_first = log.first().map_or(0.0, |row| row.t_s);
    let t_last = log.last().map_or(t_first, |row| row.t_s);
    match &r.nav {
        Some(nav) => {
            for p in &nav.plans {
                c.push(
                    plan,
                    p.adopted_s,
                    path(p.adopted_s, &p.trajectory_um).to_cdr(),
                );
            }
            if !nav.local_paths.is_empty() {
                let local = c.topic(Topic::ros("/helinav/local_path", Path::DEF));
                for (t, pts, _) in &nav.local_paths {
                    c.push(local, *t, path(*t, pts).to_cdr());
                }
            }
            if let Some((blocked, inflated)) = &nav.map {
                let map = c.topic(Topic::ros("/helinav/map", OccupancyGrid::DEF));
                // The record keeps the world model at the end only: logged at the first frame
                // (visible through the whole replay) and at the end.
                for t in [t_first, t_last] {
                    c.push(map, t, occupancy(t, blocked, inflated).to_cdr());
                }
            }
        }
        None => c.push(plan, t_first, path(t_first, &r.reference).to_cdr()),
    }
    let frames = r.outcome.captures.frames();
    if !frames.is_empty() {
        let image = c.topic(Topic::ros("/helinav/camera/image", Image::DEF));
        let info = c.topic(Topic::ros("/helinav/camera/camera_info", CameraInfo::DEF));
        for f in frames {
            let (im, ci) = camera_msgs(f.t_s, &f.image);
            c.push(image, f.t_s, im.to_cdr());
            c.push(info, f.t_s, ci.to_cdr());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use helinav_rosmsg::convert::um_to_m;

    #[test]
    fn occupancy_rows_are_flipped_to_start_at_the_smallest_y() {
        let mut blocked = Grid::new(3, 2, 10.0).unwrap();
        let mut inflated = Grid::new(3, 2, 10.0).unwrap();
        blocked.set_blocked(0, 0, true); // top-left cell (largest y)
        inflated.set_blocked(0, 0, true);
        inflated.set_blocked(2, 1, true); // bottom-right cell, inflation only
        let g = occupancy(1.0, &blocked, &inflated);
        assert_eq!((g.info.width, g.info.height), (3, 2));
        assert!((f64::from(g.info.resolution) - 1e-5).abs() < 1e-12);
        assert_eq!(g.data, vec![0, 0, 50, 100, 0, 0]);
        // Cell k of the ROS grid is centred where the planner's grid puts that cell.
        for (k, &v) in g.data.iter().enumerate() {
            let (c, ros_row) = ((k % 3) as u32, (k / 3) as u32);
            let res = f64::from(g.info.resolution);
            let ros_centre = [(c as f64 + 0.5) * res, (ros_row as f64 + 0.5) * res];
            let r = 1 - ros_row;
            let want = blocked.cell_center_world(c, r);
            assert!((ros_centre[0] - um_to_m(want[0])).abs() < 1e-9);
            assert!((ros_centre[1] - um_to_m(want[1])).abs() < 1e-9);
            let expect = if blocked.is_blocked(c, r) {
                100
            } else if inflated.is_blocked(c, r) {
                50
            } else {
                0
            };
            assert_eq!(v, expect);
        }
    }
}
