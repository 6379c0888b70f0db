//! helinav's data → ROS messages, for the live ROS 2 nodes (crates/ros) and the run log
//! (`run.mcap`) alike (docs/ros.md, "Conventions"): world frame `world` (x right, y up in the
//! dish plane, z out of it: docs/design.md §2), metres in messages (µm × 10⁻⁶), headings as a
//! yaw quaternion about +z, sim time in header stamps.

use crate::builtin::{Header, Time};
use crate::geometry::{Point, Pose, PoseStamped, Quaternion};
use crate::nav::{MapMetaData, OccupancyGrid, Path};
use crate::sensor::{CameraInfo, Image, RegionOfInterest};
use helinav_core::{ImageFrame, Vec2};

/// The world frame's `frame_id`.
pub const WORLD_FRAME: &str = "world";
/// The camera's `frame_id`.
pub const CAMERA_FRAME: &str = "camera";

/// µm → m.
pub fn um_to_m(um: f64) -> f64 {
    um * 1e-6
}

/// m → µm.
pub fn m_to_um(m: f64) -> f64 {
    m * 1e6
}

/// A header in the world frame at sim time `t_s` (s).
pub fn world_header(t_s: f64) -> Header {
    Header::new(t_s, WORLD_FRAME)
}

/// The pose at `p_um` (µm) with heading `heading_rad` (rad, from +x towards +y): metres and
/// the yaw quaternion (0, 0, sin(ψ/2), cos(ψ/2)).
pub fn pose(p_um: Vec2, heading_rad: f64) -> Pose {
    Pose {
        position: Point {
            x: um_to_m(p_um[0]),
            y: um_to_m(p_um[1]),
            z: 0.0,
        },
        orientation: Quaternion::from_yaw(heading_rad),
    }
}

/// A stamped pose in the world frame at sim time `t_s` (s).
pub fn pose_stamped(t_s: f64, p_um: Vec2, heading_rad: f64) -> PoseStamped {
    PoseStamped {
        header: world_header(t_s),
        pose: pose(p_um, heading_rad),
    }
}

/// The position (µm) and yaw (rad, (−π, π]) of a pose: the inverse of [`pose`] for a rotation
/// about z (any other rotation is projected onto its yaw).
pub fn pose_um(p: &Pose) -> (Vec2, f64) {
    let q = &p.orientation;
    let yaw = (2.0 * (q.w * q.z + q.x * q.y)).atan2(1.0 - 2.0 * (q.y * q.y + q.z * q.z));
    ([m_to_um(p.position.x), m_to_um(p.position.y)], yaw)
}

/// A path through `points_um` (µm) at sim time `t_s` (s): each pose's heading is the
/// direction to the next point (the last repeats its predecessor's).
pub fn path(t_s: f64, points_um: &[Vec2]) -> Path {
    let n = points_um.len();
    let poses = (0..n)
        .map(|i| {
            let (a, b) = if i + 1 < n {
                (points_um[i], points_um[i + 1])
            } else if n >= 2 {
                (points_um[n - 2], points_um[n - 1])
            } else {
                (points_um[i], points_um[i])
            };
            let h = (b[1] - a[1]).atan2(b[0] - a[0]);
            pose_stamped(t_s, points_um[i], h)
        })
        .collect();
    Path {
        header: world_header(t_s),
        poses,
    }
}

/// A `width × height` grid of `cell_um` (µm) cells as a ROS occupancy grid at sim time `t_s`
/// (s), `occupancy(column, row)` (0–100 %, −1 unknown) giving helinav's cell (column, row).
/// helinav's row 0 is the top one (docs/design.md §2), ROS row 0 the bottom one (at the
/// origin, the workspace corner (0, 0)), so ROS row j is helinav row `height − 1 − j`;
/// resolution in m/cell.
pub fn occupancy_grid(
    t_s: f64,
    width: u32,
    height: u32,
    cell_um: f64,
    occupancy: impl Fn(u32, u32) -> i8,
) -> OccupancyGrid {
    let mut data = Vec::with_capacity(width as usize * height as usize);
    for j in 0..height {
        let r = height - 1 - j;
        for c in 0..width {
            data.push(occupancy(c, r));
        }
    }
    OccupancyGrid {
        header: world_header(t_s),
        info: MapMetaData {
            map_load_time: Time::from_secs(t_s),
            resolution: um_to_m(cell_um) as f32,
            width,
            height,
            origin: pose([0.0, 0.0], 0.0),
        },
        data,
    }
}

/// A captured window taken at `t_s` (s) as `sensor_msgs/Image` (mono8, the window's pixels)
/// and `sensor_msgs/CameraInfo` (full sensor size, binning, the window as `roi` in
/// full-resolution px; uncalibrated: no distortion model, zero matrices), both stamped `t_s`
/// in the camera frame.
pub fn camera_msgs(t_s: f64, im: &ImageFrame) -> (Image, CameraInfo) {
    let header = Header::new(t_s, CAMERA_FRAME);
    let (w, h) = (im.window.width(), im.window.height());
    let (cx, cy, cw, ch) = im.covered_px();
    let image = Image {
        header: header.clone(),
        height: h,
        width: w,
        encoding: "mono8".into(),
        is_bigendian: 0,
        step: w,
        data: im.window.as_raw().clone(),
    };
    let info = CameraInfo {
        header,
        height: im.height_px,
        width: im.width_px,
        distortion_model: String::new(),
        d: Vec::new(),
        k: [0.0; 9],
        r: [0.0; 9],
        p: [0.0; 12],
        binning_x: im.bin(),
        binning_y: im.bin(),
        roi: RegionOfInterest {
            x_offset: cx,
            y_offset: cy,
            height: ch,
            width: cw,
            do_rectify: false,
        },
    };
    (image, info)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn poses_round_trip_through_metres_and_the_yaw_quaternion() {
        for k in -7..=8 {
            let h = k as f64 * std::f64::consts::PI / 8.0;
            let p = pose([1234.5, -67.25], h);
            assert!((p.position.x - 1.2345e-3).abs() < 1e-18);
            let q = p.orientation;
            assert!((q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w - 1.0).abs() < 1e-15);
            let (xy, yaw) = pose_um(&p);
            assert!((xy[0] - 1234.5).abs() < 1e-9 && (xy[1] + 67.25).abs() < 1e-9);
            // (−π, π]: −π comes back as π.
            let want = if k == -8 { std::f64::consts::PI } else { h };
            assert!((yaw - want).abs() < 1e-12, "{h} → {yaw}");
        }
    }

    #[test]
    fn occupancy_rows_are_flipped_to_ros_bottom_first_order() {
        // helinav row 0 is the top: cell (0, 0) is the top-left one, x ∈ [0, 10], y ∈ [10, 20].
        let rows = ["#.", "..", ".#"];
        let m = occupancy_grid(1.5, 2, 3, 10.0, |c, r| {
            if rows[r as usize].as_bytes()[c as usize] == b'#' {
                100
            } else {
                0
            }
        });
        assert_eq!((m.info.width, m.info.height), (2, 3));
        // ROS row 0 (y ∈ [0, 10]) is helinav's bottom row ".#".
        assert_eq!(m.data, vec![0, 100, 0, 0, 100, 0]);
        assert!((m.info.resolution - 1e-5).abs() < 1e-12);
        assert_eq!(m.header.frame_id, WORLD_FRAME);
        let stamp = Time {
            sec: 1,
            nanosec: 500_000_000,
        };
        assert_eq!((m.header.stamp, m.info.map_load_time), (stamp, stamp));
        // The origin is the workspace corner, unrotated.
        assert_eq!(m.info.origin, pose([0.0, 0.0], 0.0));
        assert_eq!(m.info.origin.orientation.w, 1.0);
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
        // One point: heading 0.
        assert_eq!(path(0.0, &[[5.0, 5.0]]).poses[0].pose.orientation.w, 1.0);
    }

    #[test]
    fn camera_roi_is_the_window_in_full_resolution_pixels() {
        let im = ImageFrame {
            width_px: 100,
            height_px: 80,
            origin_px: (8, 4),
            window: image::GrayImage::from_fn(5, 3, |i, j| image::Luma([(10 * i + j) as u8])),
            fill: 255,
            binning: 4,
        };
        let (img, ci) = camera_msgs(0.1, &im);
        assert_eq!((img.width, img.height, img.step), (5, 3, 5));
        assert_eq!(img.encoding, "mono8");
        assert_eq!(img.data[5 + 2], 21); // row 1, column 2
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
        assert_eq!(img.header, ci.header);
        assert_eq!(img.header.frame_id, CAMERA_FRAME);
    }
}
