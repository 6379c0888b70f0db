//! The ROS 2 topics of `run.mcap`: poses, plans, map, camera, currents, errors, mode.

use super::{CAMERA_FRAME, Collector, Topic, WORLD_FRAME};
use helinav_harness::RunResult;
use helinav_planning::OccupancyGrid as Grid;
use helinav_rosmsg::*;
use helinav_supervisor::capture_log::CapturedFrame;

/// µm → m.
pub(crate) fn m(um: f64) -> f64 {
    um * 1e-6
}

fn pose_stamped(t_s: f64, p_um: [f64; 2], heading_rad: f64) -> PoseStamped {
    PoseStamped {
        header: Header::new(t_s, WORLD_FRAME),
        pose: Pose::planar(m(p_um[0]), m(p_um[1]), heading_rad),
    }
}

/// A path through `points_um` stamped `t_s`; each pose faces the next point.
pub(crate) fn path(t_s: f64, points_um: &[[f64; 2]]) -> Path {
    let n = points_um.len();
    let poses = (0..n)
        .map(|i| {
            let (a, b) = if i + 1 < n {
                (points_um[i], points_um[i + 1])
            } else if n > 1 {
                (points_um[n - 2], points_um[n - 1])
            } else {
                (points_um[i], points_um[i])
            };
            let yaw = (b[1] - a[1]).atan2(b[0] - a[0]);
            pose_stamped(t_s, points_um[i], yaw)
        })
        .collect();
    Path {
        header: Header::new(t_s, WORLD_FRAME),
        poses,
    }
}

/// The world model as a `nav_msgs/OccupancyGrid`: 100 where the camera showed an obstacle,
/// 50 in its inflation only, 0 free; ROS row 0 is the grid's bottom row (smallest y), the
/// origin the workspace corner (0, 0).
pub(crate) fn occupancy(t_s: f64, blocked: &Grid, inflated: &Grid) -> OccupancyGrid {
    let (w, h) = (blocked.width, blocked.height);
    let mut data = vec![0i8; (w as usize) * (h as usize)];
    for ros_row in 0..h {
        let r = h - 1 - ros_row;
        for c in 0..w {
            let v = if blocked.is_blocked(c, r) {
                100
            } else if inflated.width == w && inflated.height == h && inflated.is_blocked(c, r) {
                50
            } else {
                0
            };
            data[(ros_row * w + c) as usize] = v;
        }
    }
    OccupancyGrid {
        header: Header::new(t_s, WORLD_FRAME),
        info: MapMetaData {
            map_load_time: Time::from_secs(t_s),
            resolution: m(blocked.cell_um) as f32,
            width: w,
            height: h,
            origin: Pose::default(),
        },
        data,
    }
}

/// One captured window as `sensor_msgs/Image` (mono8) and its `sensor_msgs/CameraInfo`
/// (sensor size, binning, the window as the region of interest in full-resolution px).
pub(crate) fn camera(f: &CapturedFrame) -> (Image, CameraInfo) {
    let img = &f.image;
    let (w, h) = (img.window.width(), img.window.height());
    let (x0, y0, cw, ch) = img.covered_px();
    let k = img.bin();
    let image = Image {
        header: Header::new(f.t_s, CAMERA_FRAME),
        height: h,
        width: w,
        encoding: "mono8".into(),
        is_bigendian: 0,
        step: w,
        data: img.window.as_raw().clone(),
    };
    let info = CameraInfo {
        header: Header::new(f.t_s, CAMERA_FRAME),
        height: img.height_px,
        width: img.width_px,
        binning_x: k,
        binning_y: k,
        roi: RegionOfInterest {
            x_offset: x0,
            y_offset: y0,
            height: ch,
            width: cw,
            do_rectify: false,
        },
        ..Default::default()
    };
    (image, info)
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
            let (im, ci) = camera(f);
            c.push(image, f.t_s, im.to_cdr());
            c.push(info, f.t_s, ci.to_cdr());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
            assert!((ros_centre[0] - m(want[0])).abs() < 1e-9);
            assert!((ros_centre[1] - m(want[1])).abs() < 1e-9);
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

    #[test]
    fn path_poses_face_the_next_point_in_metres() {
        let p = path(2.0, &[[0.0, 0.0], [0.0, 10.0], [10.0, 10.0]]);
        assert_eq!(p.poses.len(), 3);
        let yaw = |k: usize| {
            let q = p.poses[k].pose.orientation;
            2.0 * q.z.atan2(q.w)
        };
        assert!((yaw(0) - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert!(yaw(1).abs() < 1e-12);
        assert!(yaw(2).abs() < 1e-12); // the last keeps the last segment's direction
        assert!((p.poses[1].pose.position.y - 1e-5).abs() < 1e-18);
        assert_eq!(p.header.stamp.sec, 2);
    }

    #[test]
    fn camera_roi_is_the_window_in_full_resolution_pixels() {
        let frame = CapturedFrame {
            index: 3,
            t_s: 0.1,
            image: helinav_core::ImageFrame {
                width_px: 100,
                height_px: 80,
                origin_px: (8, 4),
                window: image::GrayImage::from_fn(5, 3, |i, j| image::Luma([(10 * i + j) as u8])),
                fill: 255,
                binning: 4,
            },
        };
        let (im, ci) = camera(&frame);
        assert_eq!((im.width, im.height, im.step), (5, 3, 5));
        assert_eq!(im.data[5 + 2], 21); // row 1, column 2
        assert_eq!(
            (ci.width, ci.height, ci.binning_x, ci.binning_y),
            (100, 80, 4, 4)
        );
        assert_eq!(
            (
                ci.roi.x_offset,
                ci.roi.y_offset,
                ci.roi.width,
                ci.roi.height
            ),
            (8, 4, 20, 12)
        );
    }
}
